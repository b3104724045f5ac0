//! Prints the unrolled path's sampled centroids ([`crate::rust::plan::sampled`]) as C,
//! call for call the Rust emitter's (`rust/emit/sampled.rs`): each output's padded rows
//! (`Z{k}_{t}`, and `ZX{k}` when the resolution is not a multiple of four), and per pair
//! and output one `rt_lanes1` / `rt_lanes2` / `rt_lanes_n` call per stretch (by how many terms cover
//! it: C has no const generics, and gcc 12 `-O2` neither inlines nor unrolls the general one,
//! which executed 2.3x the instructions of the fixed ones on the paper's system) of samples,
//! or a closed-form run (`rt_run`) or crossing (`rt_crossing`) over its static
//! (`rt_run_consts`, `rt_crossing_consts`: [`crate::rust::plan::sampled::statics`]) as the
//! Rust emitter prints them, then `rt_lanes_runs_centroid`, or `rt_runs_centroid` when no
//! piece is lane-wise.

use std::fmt::Write;

use super::{CArith, Emitter, array_body};
use crate::rust::plan::Method;
use crate::rust::plan::sampled::forms::{Crossed, Form, Step, form};
use crate::rust::plan::sampled::runs::{Piece, Run, RunTables, pieces, run_tables};
use crate::rust::plan::sampled::sampled_output;
use crate::rust::plan::sampled::statics::{
    crossing_name, default_bounds, module_statics, run_consts,
};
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
            if !runs.positions.is_empty() {
                let _ = writeln!(
                    o,
                    "/* `{}`: the sample points shifted by one, the first and the last repeated \
                     (the runs' x). */",
                    out.name
                );
                let _ = writeln!(o, "static const F XR{k}[{}] = {{", runs.positions.len());
                array_body::<A>(o, &runs.positions);
                let _ = writeln!(o, "}};");
            }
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
        self.statics();
    }

    /// The statics of the module's runs and crossings (see
    /// [`crate::rust::plan::sampled::statics`]), into the consts; adds their numbers'
    /// bytes to the footprint.
    fn statics(&mut self) {
        let plan = self.plan;
        let statics = module_statics::<A>(plan);
        let bytes = statics.numbers() * super::size::<A>();
        self.footprint.const_bytes += bytes;
        self.footprint.run_bytes += bytes;
        if !statics.runs.is_empty() {
            self.used.insert("run_consts");
        }
        if !statics.crossings.is_empty() {
            self.used.insert("crossing");
        }
        let list = |v: &[A::T]| {
            v.iter()
                .map(|&x| Self::lit(x))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let o = &mut self.consts;
        for (name, r) in &statics.runs {
            let (k, t) = (r.output, r.slot);
            let _ = writeln!(
                o,
                "/* `{}` is `{}`: a closed-form run, its clip from samples {}..={} to {}..={}. */",
                plan.outputs[k].name,
                plan.outputs[k].terms[t].replace("*/", "* /"),
                r.rise_range[0],
                r.rise_range[1],
                r.fall_range[0],
                r.fall_range[1]
            );
            let [lo, hi] = default_bounds(r);
            let _ = writeln!(
                o,
                "static const rt_run_consts {name} = {{{}, {{{}}}, {{{}}}, C{k}_{t}, {}u, XR{k}, {lo}u, {hi}u, {{{}, {}}}}};",
                Self::lit(r.peak),
                list(&r.rise),
                list(&r.fall),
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
                "/* `{}`: where `{}` hands over to `{}`, one of samples {lo}..={hi}. */",
                plan.outputs[k].name,
                plan.outputs[k].terms[t].replace("*/", "* /"),
                plan.outputs[k].terms[u].replace("*/", "* /")
            );
            let _ = writeln!(
                o,
                "static const rt_crossing_consts {name} = {{&Z{k}_{t}[{}], &Z{k}_{u}[{}], {{{}}}, {lo}u, {hi}u}};",
                lo - st,
                lo - su,
                list(&x.guess)
            );
        }
    }

    /// The statements that set `y[k]` in `pair` from the slot locals `w{k}_{t}`,
    /// lane-wise over the samples the pair's slots cover, in the pieces' form
    /// ([`crate::rust::plan::sampled::forms`]: one `rt_run_centroid` or
    /// `rt_crossed_centroid` call, or step by step); `None` when the output's method has
    /// no lane-wise form.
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
        let pieces = pieces::<A>(&out, &runs, &pair.slots[k]);
        let steps = match form(&pieces) {
            Form::Run(run) => {
                let name = run_consts::<A>(k, run, &runs)?.name();
                let call = self.call("run_centroid");
                return Some(format!("y[{k}] = {call}(w{k}_{}, &{name});", run.slot));
            }
            Form::Crossed(c) => {
                let args = Self::crossed_args(k, &c, &runs)?;
                let call = self.call("crossed_centroid");
                return Some(format!("y[{k}] = {call}({args});"));
            }
            Form::Steps(steps) => steps,
        };
        let lanes = steps
            .iter()
            .any(|s| matches!(s, Step::Piece(Piece::Lanes(_))));
        let zero = Self::lit(A::zero());
        // The lanes only when a piece is lane-wise (else `rt_runs_centroid` needs none).
        let mut s = if lanes {
            format!("F l[8] = {{{zero}}}; ")
        } else {
            String::new()
        };
        let _ = write!(s, "F c[2] = {{{zero}}};");
        let mut crossings = 0;
        for step in steps {
            let piece = match step {
                Step::Piece(piece) => piece,
                Step::Crossed(c) => {
                    let args = Self::crossed_args(k, &c, &runs)?;
                    let call = self.call("crossed_runs");
                    let _ = write!(s, " {call}(c, {args});");
                    crossings += 1;
                    continue;
                }
            };
            let stretch = match piece {
                Piece::Lanes(stretch) => stretch,
                Piece::Run(run) => {
                    let statement = Self::run_statement(k, run, &runs, crossings)?;
                    self.used.insert("run");
                    s.push_str(&statement);
                    continue;
                }
                Piece::Crossing(crossing) => {
                    let [t, u] = crossing.slots;
                    let call = self.call("crossing");
                    let _ = write!(
                        s,
                        " const uint32_t cross{crossings} = {call}(w{k}_{t}, w{k}_{u}, &{});",
                        crossing_name(k, crossing)
                    );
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
        if lanes {
            let finish = self.call("lanes_runs_centroid");
            let _ = write!(s, " y[{k}] = {finish}(l, c);");
        } else {
            let finish = self.call("runs_centroid");
            let _ = write!(s, " y[{k}] = {finish}(c);");
        }
        Some(s)
    }

    /// The arguments of `rt_crossed_runs` and `rt_crossed_centroid` after the sums (the
    /// Rust emitter's `crossed_args`): the two degrees, the crossing's static and the two
    /// runs'.
    fn crossed_args(k: usize, c: &Crossed<A::T>, runs: &RunTables<A::T>) -> Option<String> {
        let [t, u] = c.crossing.slots;
        Some(format!(
            "w{k}_{t}, w{k}_{u}, &{}, &{}, &{}",
            crossing_name(k, c.crossing),
            run_consts::<A>(k, c.left, runs)?.name(),
            run_consts::<A>(k, c.right, runs)?.name()
        ))
    }

    /// A run's statement (the Rust emitter's `run_statement`): `rt_run` over its static at
    /// its term's degree, bounded by the crossings (`cross{j}`, `j` below `crossings`) it
    /// starts or ends at; `None` when a bound has no value in the number type.
    fn run_statement(
        k: usize,
        run: &Run<A::T>,
        runs: &RunTables<A::T>,
        crossings: usize,
    ) -> Option<String> {
        let consts = run_consts::<A>(k, run, runs)?;
        let [from, to] = default_bounds(&consts);
        let bound = |j: Option<usize>, default: usize| {
            j.filter(|&j| j < crossings)
                .map_or_else(|| format!("{default}u"), |j| format!("cross{j}"))
        };
        Some(format!(
            " rt_run(c, w{k}_{}, &{}, {}, {});",
            run.slot,
            consts.name(),
            bound(run.from, from),
            bound(run.to, to)
        ))
    }
}
