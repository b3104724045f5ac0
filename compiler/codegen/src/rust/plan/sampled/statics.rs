//! The constants of a module's closed-form runs and crossings (`--unroll`'s sampled
//! centroid) as one static each, shared by every arm that sums the same run or finds the
//! same crossing: an arm then passes the slot's degree, the static's address and the run's
//! two bounds, instead of a dozen constants per call (the C helpers are not inlined into
//! the large unrolled function, so each constant was an instruction and code in each of
//! the arms). The prelude's `ClosedRun` and `Crossing` (Rust; C `rt_run_consts`,
//! `rt_crossing_consts`) hold them; the in-process model builds the same values from the
//! plan ([`run_consts`]) and calls the same helpers.
//!
//! A run's index that is fixed at generation time (`RunIndex::Fixed(s)`) is the line
//! `[0, 0, s, s, s]`: clamped to `s..=s`, it is `s` whatever the level (a NaN included),
//! so one helper serves both. A run's bounds default to the first and last samples its
//! clip can reach (the clamps' own ends), where the maximum and minimum with the index
//! change nothing, and the cumulative entries read there are the `outer` entries a run
//! without crossings had as literals: the same values, so the same bits.

use std::collections::BTreeMap;

use super::crossing::Crossing;
use super::runs::{Piece, Run, RunIndex, RunTables, pieces, run_tables};
use super::sampled_output;
use crate::rust::arith::Arith;
use crate::rust::plan::cells::CellForm;
use crate::rust::plan::unrolled::unrolled_pairs;
use crate::rust::plan::{Method, Plan};

/// A run's constants as the prelude's `ClosedRun` holds them (its row's tables named
/// apart: `C{k}_{t}` and the output's positions).
#[derive(Clone, Debug, PartialEq)]
pub struct RunConsts<T> {
    /// The output.
    pub output: usize,
    /// The slot (term).
    pub slot: usize,
    /// The row's maximum, the clip level's ceiling.
    pub peak: T,
    /// Where the clip starts: `[base, inverse_slope, origin, lo, hi]` of the rising edge's
    /// line, or `[0, 0, s, s, s]` for a start fixed at `s`.
    pub rise: [T; 5],
    /// `rise`'s `lo` and `hi` as indices.
    pub rise_range: [usize; 2],
    /// Where the clip ends, as `rise`.
    pub fall: [T; 5],
    /// `fall`'s `lo` and `hi` as indices.
    pub fall_range: [usize; 2],
    /// The row's first non-zero sample, at which its cumulative table starts.
    pub start: usize,
    /// The cumulative entries (`[area, moment]`) at the default bounds
    /// ([`default_bounds`]), which a run that no crossing bounds there reads from its
    /// static: the run's `outer`, the same values as its table's there.
    pub outer: [[T; 2]; 2],
}

impl<T> RunConsts<T> {
    /// The static's name: its output, slot and the two indices' ranges, which (with the
    /// slot's row) determine every constant.
    pub fn name(&self) -> String {
        let [a, b] = self.rise_range;
        let [c, d] = self.fall_range;
        format!("RUN{}_{}_{a}_{b}_{c}_{d}", self.output, self.slot)
    }
}

/// `run`'s constants (output `k`, its slot's tables in `runs`); `None` when a bound has no
/// value in the number type.
pub fn run_consts<A: Arith>(
    k: usize,
    run: &Run<A::T>,
    runs: &RunTables<A::T>,
) -> Option<RunConsts<A::T>> {
    let term = runs.terms.get(run.slot)?.as_ref()?;
    let number = |x: usize| A::constant(x as f64).ok();
    let line = |i: &RunIndex<A::T>| -> Option<([A::T; 5], [usize; 2])> {
        Some(match *i {
            RunIndex::Fixed(s) => {
                let (zero, s_t) = (number(0)?, number(s)?);
                ([zero, zero, s_t, s_t, s_t], [s, s])
            }
            RunIndex::Edge { edge, lo, hi } => (
                [
                    edge.base,
                    edge.inverse_slope,
                    edge.origin,
                    number(lo)?,
                    number(hi)?,
                ],
                [lo, hi],
            ),
        })
    };
    let (rise, rise_range) = line(&run.clip_start)?;
    let (fall, fall_range) = line(&run.clip_end)?;
    Some(RunConsts {
        output: k,
        slot: run.slot,
        peak: term.peak,
        rise,
        rise_range,
        fall,
        fall_range,
        start: term.start,
        outer: [[run.outer[0], run.outer[1]], [run.outer[2], run.outer[3]]],
    })
}

/// `run`'s bounds when no crossing bounds it: the first sample its clip can start at and
/// one past the last it can end at (see the module documentation).
pub fn default_bounds<T>(consts: &RunConsts<T>) -> [usize; 2] {
    [consts.rise_range[0], consts.fall_range[1]]
}

/// A crossing's static's name: its output, slots and samples, which (with the slots'
/// rows) determine every constant.
pub fn crossing_name<T>(k: usize, crossing: &Crossing<T>) -> String {
    let [t, u] = crossing.slots;
    let (lo, hi) = (crossing.samples.start, crossing.samples.end);
    format!("CROSS{k}_{t}_{u}_{lo}_{hi}")
}

/// A crossing of output `output`, for its static.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputCrossing<T> {
    /// The output.
    pub output: usize,
    /// The crossing.
    pub crossing: Crossing<T>,
}

/// The distinct runs and crossings of `plan`'s unrolled pairs, by static name (empty for
/// a plan without the unrolled form).
#[derive(Clone, Debug, PartialEq)]
pub struct ModuleStatics<T> {
    /// The runs.
    pub runs: BTreeMap<String, RunConsts<T>>,
    /// The crossings.
    pub crossings: BTreeMap<String, OutputCrossing<T>>,
}

impl<T> ModuleStatics<T> {
    /// The numbers the statics hold (a run's 15, a crossing's 7), for the footprint; their
    /// addresses and indices are not counted.
    pub fn numbers(&self) -> usize {
        15 * self.runs.len() + 7 * self.crossings.len()
    }
}

/// [`ModuleStatics`] of `plan` in `A`'s number type.
pub fn module_statics<A: Arith>(plan: &Plan<A::T>) -> ModuleStatics<A::T> {
    let mut statics = ModuleStatics {
        runs: BTreeMap::new(),
        crossings: BTreeMap::new(),
    };
    let Some(cells) = plan
        .cells
        .as_deref()
        .filter(|c| c.form == CellForm::Unrolled)
    else {
        return statics;
    };
    let pairs = unrolled_pairs(cells, plan.outputs.len());
    for (k, out) in plan.outputs.iter().enumerate() {
        let Some(s) = sampled_output(&out.method, A::zero()) else {
            continue;
        };
        let Method::Centroid { xs, .. } = &out.method else {
            continue;
        };
        let runs = run_tables::<A>(&s, xs);
        for pair in &pairs {
            for piece in pieces::<A>(&s, &runs, &pair.slots[k]) {
                match piece {
                    Piece::Run(run) => {
                        if let Some(c) = run_consts::<A>(k, &run, &runs) {
                            statics.runs.insert(c.name(), c);
                        }
                    }
                    Piece::Crossing(crossing) => {
                        statics.crossings.insert(
                            crossing_name(k, &crossing),
                            OutputCrossing {
                                output: k,
                                crossing,
                            },
                        );
                    }
                    Piece::Lanes(_) => {}
                }
            }
        }
    }
    statics
}
