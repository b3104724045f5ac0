//! Prints the unrolled path's sampled centroids ([`crate::rust::plan::sampled`]) as Rust:
//! each output's padded rows (`Z{k}_{t}`, and `ZX{k}`, the positions padded, when the
//! resolution is not a multiple of four) and the cumulative sums of the rows that runs
//! read (`C{k}_{t}`), and per pair and output one piece per stretch of samples
//! ([`crate::rust::plan::sampled::runs::pieces`]): an `rt::lanes_min` call with the
//! stretch's rows and degrees, a closed-form run (`rt::closed_run` over the run's static,
//! bounded by the crossings it starts or ends at), or a crossing (a local `cross{j}` from
//! `rt::crossing` over the crossing's static), then `rt::lanes_runs_centroid`, or
//! `rt::runs_centroid` when no piece is lane-wise; in the pieces' form
//! ([`crate::rust::plan::sampled::forms`]), an output that one run or one crossing and its
//! two runs alone sum is one `rt::run_centroid` / `rt::crossed_centroid` call, and a
//! crossing with its two runs among other pieces one `rt::crossed_runs`. The statics
//! ([`crate::rust::plan::sampled::statics`]) follow the tables, one per distinct run and
//! crossing of the module. (The per-cell path, hence this, exists for the float types
//! only.)

use std::fmt::Write;

use super::{Footprint, array_body};
use crate::rust::arith::Arith;
use crate::rust::plan::sampled::forms::{Crossed, Form, Step, form};
use crate::rust::plan::sampled::runs::{Piece, Run, RunTables, pieces, run_tables};
use crate::rust::plan::sampled::statics::{
    crossing_name, default_bounds, module_statics, run_consts,
};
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
        if !runs.positions.is_empty() {
            let _ = writeln!(
                o,
                "/// `{}`: the sample points shifted by one, the first and the last repeated (the \
                 runs' `x`).",
                out.name
            );
            let _ = writeln!(o, "const XR{k}: [F; {}] = [", runs.positions.len());
            array_body::<A>(&mut o, &runs.positions);
            let _ = writeln!(o, "];");
        }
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
    o.push_str(&statics::<A>(plan, size, footprint));
    o
}

/// The statics of the module's runs and crossings (see
/// [`crate::rust::plan::sampled::statics`]); adds their numbers' bytes to `footprint`.
fn statics<A: Arith>(plan: &Plan<A::T>, size: usize, footprint: &mut Footprint) -> String {
    let mut o = String::new();
    let statics = module_statics::<A>(plan);
    footprint.const_bytes += statics.numbers() * size;
    footprint.run_bytes += statics.numbers() * size;
    let list = |v: &[A::T]| {
        v.iter()
            .map(|&x| A::literal(x))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for (name, r) in &statics.runs {
        let (k, t) = (r.output, r.slot);
        let _ = writeln!(
            o,
            "/// `{}` term {t}: a closed-form run, its clip from samples {}..={} to {}..={}.",
            plan.outputs[k].name,
            r.rise_range[0],
            r.rise_range[1],
            r.fall_range[0],
            r.fall_range[1]
        );
        let _ = writeln!(
            o,
            "static {name}: rt::ClosedRun<'static> = rt::ClosedRun {{ peak: {}, rise: [{}], rise_range: [{}, {}], fall: [{}], fall_range: [{}, {}], cumulative: &C{k}_{t}, start: {}, x: &XR{k}, outer: [[{}], [{}]] }};",
            A::literal(r.peak),
            list(&r.rise),
            r.rise_range[0],
            r.rise_range[1],
            list(&r.fall),
            r.fall_range[0],
            r.fall_range[1],
            r.start,
            list(&r.outer[0]),
            list(&r.outer[1])
        );
    }
    for (name, c) in &statics.crossings {
        let (k, x) = (c.output, &c.crossing);
        let [t, u] = x.slots;
        let [st, su] = x.row_starts;
        let (lo, hi) = (x.samples.start, x.samples.end);
        let _ = writeln!(
            o,
            "/// `{}`: where term {t} hands over to term {u}, one of samples {lo}..={hi}.",
            plan.outputs[k].name
        );
        let _ = writeln!(
            o,
            "static {name}: rt::Crossing<'static> = rt::Crossing {{ rows: [Z{k}_{t}.split_at({}).1, Z{k}_{u}.split_at({}).1], guess: [{}], range: [{lo}, {hi}] }};",
            lo - st,
            lo - su,
            list(&x.guess)
        );
    }
    o
}

/// Output `k`'s centroid in `pair` from the slot locals `w{k}_{t}`, lane-wise over the
/// samples the pair's slots cover, as one expression (a call or a block); `None` when the
/// output's method has no lane-wise form.
pub fn slot_sums<A: Arith>(k: usize, method: &Method<A::T>, pair: &UnrolledPair) -> Option<String> {
    let out = sampled_output(method, A::zero())?;
    let Method::Centroid { xs, .. } = method else {
        return None;
    };
    let runs = run_tables::<A>(&out, xs);
    sums::<A>(k, &out, &runs, pair)
}

/// The pieces' statements and the centroid (see [`slot_sums`]), in their
/// [`Form`]: one call for an output that one run, or one crossing and its two runs, alone
/// sum; else step by step.
fn sums<A: Arith>(
    k: usize,
    out: &SampledOutput<A::T>,
    runs: &RunTables<A::T>,
    pair: &UnrolledPair,
) -> Option<String> {
    let pieces = pieces::<A>(out, runs, &pair.slots[k]);
    match form(&pieces) {
        Form::Run(run) => {
            let name = run_consts::<A>(k, run, runs)?.name();
            Some(format!("rt::run_centroid(w{k}_{}, &{name})", run.slot))
        }
        Form::Crossed(c) => Some(format!(
            "rt::crossed_centroid({})",
            crossed_args::<A>(k, &c, runs)?
        )),
        Form::Steps(steps) => step_sums::<A>(k, out, runs, &steps),
    }
}

/// The arguments of `rt::crossed_runs` and `rt::crossed_centroid` after the sums: the two
/// degrees, the crossing's static and the two runs'.
fn crossed_args<A: Arith>(k: usize, c: &Crossed<A::T>, runs: &RunTables<A::T>) -> Option<String> {
    let [t, u] = c.crossing.slots;
    Some(format!(
        "[w{k}_{t}, w{k}_{u}], &{}, &{}, &{}",
        crossing_name(k, c.crossing),
        run_consts::<A>(k, c.left, runs)?.name(),
        run_consts::<A>(k, c.right, runs)?.name()
    ))
}

/// [`sums`] step by step: the lanes, the runs and the crossings into `l` and `c`, then
/// the centroid.
fn step_sums<A: Arith>(
    k: usize,
    out: &SampledOutput<A::T>,
    runs: &RunTables<A::T>,
    steps: &[Step<A::T>],
) -> Option<String> {
    let positions = if out.padded_positions.is_some() {
        format!("ZX{k}")
    } else {
        format!("X{k}")
    };
    let is_lanes = |s: &Step<A::T>| matches!(s, Step::Piece(Piece::Lanes(_)));
    let adds = |s: &Step<A::T>| matches!(s, Step::Piece(Piece::Run(_)) | Step::Crossed(_));
    // Only the sums a piece adds to are mutable (no `unused_mut` in the module).
    let mutable = |m: bool| if m { "mut " } else { "" };
    // The lanes only when a piece is lane-wise (else `runs_centroid` needs none).
    let mut s = if steps.iter().any(is_lanes) {
        "let mut l: [[F; 4]; 2] = [[0.0; 4]; 2]; ".to_string()
    } else {
        String::new()
    };
    let _ = write!(
        s,
        "let {}c: [F; 2] = [0.0; 2];",
        mutable(steps.iter().any(adds))
    );
    let mut crossings = Vec::new();
    let mut numbered = 0;
    for step in steps {
        let piece = match step {
            Step::Piece(piece) => piece,
            Step::Crossed(c) => {
                let _ = write!(
                    s,
                    " rt::crossed_runs(&mut c, {});",
                    crossed_args::<A>(k, c, runs)?
                );
                numbered += 1;
                continue;
            }
        };
        let stretch = match piece {
            Piece::Lanes(stretch) => stretch,
            Piece::Run(run) => {
                s.push_str(&run_statement::<A>(k, run, runs, &crossings)?);
                continue;
            }
            Piece::Crossing(crossing) => {
                let [t, u] = crossing.slots;
                let j = numbered;
                let _ = write!(
                    s,
                    " let cross{j} = rt::crossing([w{k}_{t}, w{k}_{u}], &{});",
                    crossing_name(k, crossing)
                );
                crossings.push(j);
                numbered += 1;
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
    if steps.iter().any(is_lanes) {
        s.push_str(" rt::lanes_runs_centroid(&l, &c)");
    } else {
        s.push_str(" rt::runs_centroid(&c)");
    }
    Some(format!("{{ {s} }}"))
}

/// A run's statement: `rt::closed_run` over its static at its slot's degree, bounded by
/// the crossings (`cross{j}`, `j` among `crossings`) it starts or ends at; `None` when a
/// bound has no value in the number type.
fn run_statement<A: Arith>(
    k: usize,
    run: &Run<A::T>,
    runs: &RunTables<A::T>,
    crossings: &[usize],
) -> Option<String> {
    let consts = run_consts::<A>(k, run, runs)?;
    let [from, to] = default_bounds(&consts);
    let bound = |j: Option<usize>, default: usize| {
        j.filter(|j| crossings.contains(j))
            .map_or_else(|| default.to_string(), |j| format!("cross{j}"))
    };
    Some(format!(
        " rt::closed_run(&mut c, w{k}_{}, &{}, [{}, {}]);",
        run.slot,
        consts.name(),
        bound(run.from, from),
        bound(run.to, to)
    ))
}
