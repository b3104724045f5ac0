//! Prints the unrolled path's sampled centroids ([`crate::rust::plan::sampled`]) as C,
//! call for call the Rust emitter's (`rust/emit/sampled.rs`): each output's padded rows
//! (`Z{k}_{t}`, and `ZX{k}` when the resolution is not a multiple of four), and per pair
//! and output one `rt_lanes1` / `rt_lanes2` / `rt_lanes_n` call per stretch (by how many terms cover
//! it: C has no const generics, and gcc 12 `-O2` neither inlines nor unrolls the general one,
//! which executed 2.3x the instructions of the fixed ones on the paper's system) of samples,
//! or a closed-form run (`rt_run_sums`) or crossing (`rt_crossing`) as the Rust emitter
//! prints them, then `rt_lanes_runs_centroid`.

use std::fmt::Write;

use super::{CArith, Emitter, array_body};
use crate::rust::plan::Method;
use crate::rust::plan::sampled::crossing::Crossing;
use crate::rust::plan::sampled::runs::{Piece, Run, RunIndex, RunTables, pieces, run_tables};
use crate::rust::plan::sampled::sampled_output;
use crate::rust::plan::unrolled::UnrolledPair;

impl<A: CArith> Emitter<'_, A> {
    /// The padded tables of every output the lane-wise sums serve, into the consts; adds
    /// their bytes to the footprint.
    pub(super) fn lane_tables(&mut self) {
        let size = super::size::<A>();
        let plan = self.plan;
        let o = &mut self.consts;
        for (k, out) in plan.outputs.iter().enumerate() {
            let Some(s) = sampled_output(&out.method, A::zero()) else {
                continue;
            };
            self.footprint.const_bytes += s.elements() * size;
            self.footprint.lane_bytes += s.elements() * size;
            if let Some(p) = &s.padded_positions {
                let _ = writeln!(
                    o,
                    "/* `{}`: the sample points, zeros to a whole group of four. */",
                    out.name
                );
                let _ = writeln!(o, "static const F ZX{k}[{}] = {{", p.len());
                array_body::<A>(o, p);
                let _ = writeln!(o, "}};");
            }
            for (t, row) in s.rows.iter().enumerate() {
                let Some(row) = row else { continue };
                let samples = row.samples();
                let _ = writeln!(
                    o,
                    "/* `{}` is `{}`: memberships at samples {}..{} (whole groups of four). */",
                    out.name, out.terms[t], samples.start, samples.end
                );
                let _ = writeln!(o, "static const F Z{k}_{t}[{}] = {{", row.values.len());
                array_body::<A>(o, &row.values);
                let _ = writeln!(o, "}};");
            }
            let Method::Centroid { xs, .. } = &out.method else {
                continue;
            };
            let runs = run_tables::<A>(&s, xs);
            self.footprint.const_bytes += runs.elements() * size;
            self.footprint.run_bytes += runs.elements() * size;
            for (t, term) in runs.terms.iter().enumerate() {
                let Some(term) = term else { continue };
                let _ = writeln!(
                    o,
                    "/* `{}` is `{}`: area and moment of its row before each sample {}..={} up to \
                     its peak, after it beyond the peak. */",
                    out.name,
                    out.terms[t].replace("*/", "* /"),
                    term.start,
                    term.end
                );
                let _ = writeln!(
                    o,
                    "static const F C{k}_{t}[{}][2] = {{",
                    term.cumulative.len()
                );
                for c in &term.cumulative {
                    let _ = writeln!(o, "    {{{}, {}}},", Self::lit(c[0]), Self::lit(c[1]));
                }
                let _ = writeln!(o, "}};");
            }
        }
    }

    /// The statements that set `y[k]` in `pair` from the slot locals `w{k}_{t}`,
    /// lane-wise over the samples the pair's slots cover; `None` when the output's method
    /// has no lane-wise form.
    pub(super) fn lane_sums(
        &mut self,
        k: usize,
        method: &Method<A::T>,
        pair: &UnrolledPair,
    ) -> Option<String> {
        let out = sampled_output(method, A::zero())?;
        let Method::Centroid { xs, .. } = method else {
            return None;
        };
        let runs = run_tables::<A>(&out, xs);
        let positions = if out.padded_positions.is_some() {
            format!("ZX{k}")
        } else {
            format!("X{k}")
        };
        let mut s = format!("F l[8] = {{{0}}}; F c[2] = {{{0}}};", Self::lit(A::zero()));
        let mut crossings = 0;
        for piece in pieces::<A>(&out, &runs, &pair.slots[k]) {
            let stretch = match piece {
                Piece::Lanes(stretch) => stretch,
                Piece::Run(run) => {
                    let statement = self.run_statement(k, &run, &runs, &positions);
                    s.push_str(&statement);
                    continue;
                }
                Piece::Crossing(crossing) => {
                    let statement = self.crossing_statement(k, crossings, &crossing);
                    s.push_str(&statement);
                    crossings += 1;
                    continue;
                }
            };
            let (lo, hi) = (stretch.samples.start, stretch.samples.end);
            let terms: Vec<(String, String)> = stretch
                .slots
                .iter()
                .map(|&t| {
                    let start = out.rows[t].as_ref().map_or(0, |r| r.start);
                    (format!("&Z{k}_{t}[{}]", lo - start), format!("w{k}_{t}"))
                })
                .collect();
            let call = match terms.len() {
                1 | 2 => {
                    let add = self.call(if terms.len() == 1 { "lanes1" } else { "lanes2" });
                    let args: Vec<String> =
                        terms.iter().map(|(r, w)| format!("{r}, {w}")).collect();
                    format!("{add}(l, {}", args.join(", "))
                }
                n => {
                    let add = self.call("lanes_n");
                    let (rows, degrees): (Vec<String>, Vec<String>) = terms.into_iter().unzip();
                    format!(
                        "{add}(l, (const F *const[]){{{}}}, (const F[]){{{}}}, {n}u",
                        rows.join(", "),
                        degrees.join(", ")
                    )
                }
            };
            let _ = write!(s, " {call}, &{positions}[{lo}], {}u);", hi - lo);
        }
        let finish = self.call("lanes_runs_centroid");
        let _ = write!(s, " y[{k}] = {finish}(l, c);");
        Some(s)
    }

    /// A crossing's statement (the Rust emitter's `crossing_statement`): the local
    /// `cross{j}` from `rt_crossing`.
    fn crossing_statement(&mut self, k: usize, j: usize, crossing: &Crossing<A::T>) -> String {
        let (lo, hi) = (crossing.samples.start, crossing.samples.end);
        let [t, u] = crossing.slots;
        let [st, su] = crossing.row_starts;
        let guess: Vec<String> = crossing.guess.iter().map(|&v| Self::lit(v)).collect();
        format!(
            " const uint32_t cross{j} = {}(w{k}_{t}, w{k}_{u}, &Z{k}_{t}[{}], &Z{k}_{u}[{}], {}, {lo}u, {hi}u);",
            self.call("crossing"),
            lo - st,
            lo - su,
            guess.join(", ")
        )
    }

    /// A run's statements (the Rust emitter's `run_statement`): its clip level, its two
    /// indices (bounded by the crossings it starts or ends at) and its sums into `c`.
    fn run_statement(
        &mut self,
        k: usize,
        run: &Run<A::T>,
        runs: &RunTables<A::T>,
        positions: &str,
    ) -> String {
        let t = run.slot;
        let term = runs.terms[t].as_ref().expect("a run's slot has its tables");
        let bound = |j: usize| A::constant(j as f64).map_or_else(|_| format!("{j}"), Self::lit);
        let mut index = |i: &RunIndex<A::T>| match *i {
            RunIndex::Fixed(j) => format!("{j}u"),
            RunIndex::Edge { edge, lo, hi } => format!(
                "{}(v, {}, {}, {}, {}, {})",
                self.call("run_index"),
                Self::lit(edge.base),
                Self::lit(edge.inverse_slope),
                Self::lit(edge.origin),
                bound(lo),
                bound(hi)
            ),
        };
        let (mut p, mut q) = (index(&run.clip_start), index(&run.clip_end));
        let mut outer: Vec<String> = run.outer.iter().map(|&v| Self::lit(v)).collect();
        let mut bounds = String::new();
        if let Some(j) = run.from {
            let _ = write!(bounds, " const uint32_t p0 = {p};");
            p = format!("p0 > cross{j} ? p0 : cross{j}");
            outer[0] = format!("C{k}_{t}[cross{j} - {}u][0]", term.start);
            outer[1] = format!("C{k}_{t}[cross{j} - {}u][1]", term.start);
        }
        if let Some(j) = run.to {
            let _ = write!(bounds, " const uint32_t q0 = {q};");
            q = format!("q0 < cross{j} ? q0 : cross{j}");
            outer[2] = format!("C{k}_{t}[cross{j} - {}u][0]", term.start);
            outer[3] = format!("C{k}_{t}[cross{j} - {}u][1]", term.start);
        }
        let level = self.call("run_level");
        let sums = self.call("run_sums");
        format!(
            " {{ const F v = {level}(w{k}_{t}, {});{bounds} const F o[4] = {{{}}}; {sums}(c, v, {p}, {q}, C{k}_{t}, {}u, o, {positions}); }}",
            Self::lit(term.peak),
            outer.join(", "),
            term.start
        )
    }
}
