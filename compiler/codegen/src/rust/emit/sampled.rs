//! Prints the unrolled path's sampled centroids ([`crate::rust::plan::sampled`]) as Rust:
//! each output's padded rows (`Z{k}_{t}`, and `ZX{k}`, the positions padded, when the
//! resolution is not a multiple of four) and the cumulative sums of the rows that runs
//! read (`C{k}_{t}`), and per pair and output one piece per stretch of samples
//! ([`crate::rust::plan::sampled::runs::pieces`]): an `rt::lanes_min` call with the
//! stretch's rows and degrees, a closed-form run (`rt::run_level`, `rt::run_index`,
//! `rt::run_sums`, bounded by the crossings it starts or ends at), or a crossing (a local
//! `cross{j}` from `rt::crossing`), then `rt::lanes_runs_centroid`. (The per-cell path, hence this, exists
//! for the float types only.)

use std::fmt::Write;

use super::{Footprint, array_body};
use crate::rust::arith::Arith;
use crate::rust::plan::sampled::crossing::Crossing;
use crate::rust::plan::sampled::runs::{Edge, Piece, Run, RunIndex, RunTables, pieces, run_tables};
use crate::rust::plan::sampled::{SampledOutput, sampled_output};
use crate::rust::plan::unrolled::UnrolledPair;
use crate::rust::plan::{Method, Plan};

/// The padded tables of every output the lane-wise sums serve; adds their bytes to
/// `footprint` (as const tables).
pub fn tables<A: Arith>(plan: &Plan<A::T>, size: usize, footprint: &mut Footprint) -> String {
    let mut o = String::new();
    for (k, out) in plan.outputs.iter().enumerate() {
        let Some(s) = sampled_output(&out.method, A::zero()) else {
            continue;
        };
        footprint.const_bytes += s.elements() * size;
        footprint.lane_bytes += s.elements() * size;
        if let Some(p) = &s.padded_positions {
            let _ = writeln!(
                o,
                "/// `{}`: the sample points, zeros to a whole group of four.",
                out.name
            );
            let _ = writeln!(o, "const ZX{k}: [F; {}] = [", p.len());
            array_body::<A>(&mut o, p);
            let _ = writeln!(o, "];");
        }
        for (t, row) in s.rows.iter().enumerate() {
            let Some(row) = row else { continue };
            let samples = row.samples();
            let _ = writeln!(
                o,
                "/// `{}` term {t}: memberships at samples {}..{} (whole groups of four).",
                out.name, samples.start, samples.end
            );
            let _ = writeln!(o, "const Z{k}_{t}: [F; {}] = [", row.values.len());
            array_body::<A>(&mut o, &row.values);
            let _ = writeln!(o, "];");
        }
        let Method::Centroid { xs, .. } = &out.method else {
            continue;
        };
        let runs = run_tables::<A>(&s, xs);
        footprint.const_bytes += runs.elements() * size;
        footprint.run_bytes += runs.elements() * size;
        for (t, term) in runs.terms.iter().enumerate() {
            let Some(term) = term else { continue };
            let _ = writeln!(
                o,
                "/// `{}` term {t}: `[area, moment]` of its row before each sample {}..={} up to its \
                 peak, after it beyond the peak.",
                out.name, term.start, term.end
            );
            let _ = writeln!(o, "const C{k}_{t}: [[F; 2]; {}] = [", term.cumulative.len());
            for c in &term.cumulative {
                let _ = writeln!(o, "    [{}, {}],", A::literal(c[0]), A::literal(c[1]));
            }
            let _ = writeln!(o, "];");
        }
    }
    o
}

/// Output `k`'s centroid in `pair` from the slot locals `w{k}_{t}`, lane-wise over the
/// samples the pair's slots cover; `None` when the output's method has no lane-wise form.
pub fn slot_sums<A: Arith>(k: usize, method: &Method<A::T>, pair: &UnrolledPair) -> Option<String> {
    let out = sampled_output(method, A::zero())?;
    let Method::Centroid { xs, .. } = method else {
        return None;
    };
    let runs = run_tables::<A>(&out, xs);
    Some(sums::<A>(k, &out, &runs, pair))
}

/// The pieces' statements and the centroid (see [`slot_sums`]).
fn sums<A: Arith>(
    k: usize,
    out: &SampledOutput<A::T>,
    runs: &RunTables<A::T>,
    pair: &UnrolledPair,
) -> String {
    let positions = if out.padded_positions.is_some() {
        format!("ZX{k}")
    } else {
        format!("X{k}")
    };
    let pieces = pieces::<A>(out, runs, &pair.slots[k]);
    let is_run = |p: &Piece<A::T>| matches!(p, Piece::Run(_));
    let is_lanes = |p: &Piece<A::T>| matches!(p, Piece::Lanes(_));
    // Only the sums a piece adds to are mutable (no `unused_mut` in the module).
    let mutable = |m: bool| if m { "mut " } else { "" };
    let mut s = format!(
        "let {}l: [[F; 4]; 2] = [[0.0; 4]; 2]; let {}c: [F; 2] = [0.0; 2];",
        mutable(pieces.iter().any(is_lanes)),
        mutable(pieces.iter().any(is_run))
    );
    let mut crossings = 0;
    for piece in pieces {
        let stretch = match piece {
            Piece::Lanes(stretch) => stretch,
            Piece::Run(run) => {
                s.push_str(&run_statement::<A>(k, &run, runs, &positions));
                continue;
            }
            Piece::Crossing(crossing) => {
                s.push_str(&crossing_statement::<A>(k, crossings, &crossing));
                crossings += 1;
                continue;
            }
        };
        let (lo, hi) = (stretch.samples.start, stretch.samples.end);
        let mut rows = Vec::new();
        let mut degrees = Vec::new();
        for &t in &stretch.slots {
            let start = out.rows[t].as_ref().map_or(0, |r| r.start);
            rows.push(format!("&Z{k}_{t}[{}..{}]", lo - start, hi - start));
            degrees.push(format!("w{k}_{t}"));
        }
        let _ = write!(
            s,
            " rt::lanes_min(&mut l, [{}], [{}], &{positions}[{lo}..{hi}]);",
            rows.join(", "),
            degrees.join(", ")
        );
    }
    s.push_str(" rt::lanes_runs_centroid(&l, &c)");
    s
}

/// A crossing's statement: the local `cross{j}` (`j` its number in the pair) from
/// `rt::crossing`.
fn crossing_statement<A: Arith>(k: usize, j: usize, crossing: &Crossing<A::T>) -> String {
    let (lo, hi) = (crossing.samples.start, crossing.samples.end);
    let [t, u] = crossing.slots;
    let [st, su] = crossing.row_starts;
    let guess: Vec<String> = crossing.guess.iter().map(|&v| A::literal(v)).collect();
    format!(
        " let cross{j} = rt::crossing([w{k}_{t}, w{k}_{u}], [&Z{k}_{t}[{}..{}], &Z{k}_{u}[{}..{}]], [{}], [{lo}, {hi}]);",
        lo - st,
        hi - st,
        lo - su,
        hi - su,
        guess.join(", ")
    )
}

/// A run's statements: its clip level, its two indices (bounded by the crossings it
/// starts or ends at) and its sums into `c`.
fn run_statement<A: Arith>(
    k: usize,
    run: &Run<A::T>,
    runs: &RunTables<A::T>,
    positions: &str,
) -> String {
    let t = run.slot;
    let term = runs.terms[t].as_ref().expect("a run's slot has its tables");
    let index = |i: &RunIndex<A::T>| match *i {
        RunIndex::Fixed(j) => j.to_string(),
        RunIndex::Edge { edge, lo, hi } => {
            format!(
                "rt::run_index(v, {}, [{lo}, {hi}])",
                edge_literal::<A>(edge, lo, hi)
            )
        }
    };
    let mut outer: Vec<String> = run.outer.iter().map(|&v| A::literal(v)).collect();
    let (mut p, mut q) = (index(&run.clip_start), index(&run.clip_end));
    let mut entries = String::new();
    if let Some(j) = run.from {
        p = format!("{{ let p = {p}; if p > cross{j} {{ p }} else {{ cross{j} }} }}");
        let _ = write!(entries, " let a = C{k}_{t}[cross{j} - {}];", term.start);
        outer[0] = "a[0]".into();
        outer[1] = "a[1]".into();
    }
    if let Some(j) = run.to {
        q = format!("{{ let q = {q}; if q < cross{j} {{ q }} else {{ cross{j} }} }}");
        let _ = write!(entries, " let b = C{k}_{t}[cross{j} - {}];", term.start);
        outer[2] = "b[0]".into();
        outer[3] = "b[1]".into();
    }
    format!(
        " {{ let v = rt::run_level(w{k}_{t}, {}); let p = {p}; let q = {q};{entries} rt::run_sums(&mut c, v, p, q, &C{k}_{t}, {}, [{}], &{positions}); }}",
        A::literal(term.peak),
        term.start,
        outer.join(", ")
    )
}

/// An edge and its clamp as `rt::run_index`'s array.
fn edge_literal<A: Arith>(edge: Edge<A::T>, lo: usize, hi: usize) -> String {
    let bound = |j: usize| A::constant(j as f64).map_or_else(|_| j.to_string(), A::literal);
    format!(
        "[{}, {}, {}, {}, {}]",
        A::literal(edge.base),
        A::literal(edge.inverse_slope),
        A::literal(edge.origin),
        bound(lo),
        bound(hi)
    )
}
