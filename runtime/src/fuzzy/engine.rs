//! The inference engine: fuzzylite 6.0's `Engine::process`, with precomputed scratch so
//! that evaluation does not allocate.
//!
//! Two paths compute the same numbers. [`Engine::evaluate_reference`] is a straight port
//! of fuzzylite's algorithm. [`Engine::evaluate`] adds exact shortcuts: input memberships
//! are computed once per term, rules that cannot fire (a zero membership under a
//! minimum or product conjunction) are never visited, and integral defuzzifiers read
//! membership tables sampled at build time, only over the support of the activated terms.
//! Each shortcut only skips operations whose result is known to be 0 or reorders
//! exact operations (`max`), so both paths agree bit for bit; a test checks it. The one
//! exception: a sampled centroid (`COG`) that a [`CellPlan`] sums by runs adds the same
//! samples in another order, within [`super::SAMPLED_SUMS_BOUND`] of its scale.
//!
//! Numeric inputs: values are used as given, even beyond the variable's range (fuzzylite
//! does not clamp), unless the input has `lock_range`, which clamps. A NaN input gives NaN
//! memberships, which fuzzylite's minimum and maximum then ignore; an infinite input lies
//! outside every bounded term. Outputs whose rules did not fire take their `default`
//! (NaN allowed), or with `lock_previous` their last finite value.

use super::cells::CellPlan;
use super::defuzzifier::{Defuzzifier, WeightedKind};
use super::exact::{ActiveTerm, ExactScratch, Polyline};
use super::exact_pairwise::{self, PairwiseTerms};
use super::norm::{SNorm, TNorm};
use super::op;
use super::system::{FuzzySystem, OutputVariable, SystemError};
use super::term::{Term, TermContext};
use crate::evaluator::Evaluator;

mod activation;
mod build;
mod explain;
mod rule_index;
mod weighted8;
use explain::TraceEvent;
pub use explain::{
    AGGREGATE_SAMPLES, ActivatedTerm, Aggregate, AggregateSource, Breakpoint, Cell, DefaultReason,
    DefaultTaken, Explanation, OutputExplanation, PropositionDegree, RuleExplanation,
};
use rule_index::RuleIndex;

/// Largest number of table entries (terms × resolution) sampled at build time per output.
const MAX_TABLE_ENTRIES: usize = 1 << 20;

/// Most outputs whose centroid sums [`Engine::fused_centroids`] interleaves.
const MAX_FUSED: usize = 4;

/// An activated consequent term: fuzzylite's `Activated`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Activated {
    term: usize,
    degree: f64,
    implication: Option<TNorm>,
}

/// Memberships of one output's terms at the defuzzifier's sample points.
#[derive(Clone, Debug)]
pub(super) struct SampleTable {
    /// `values[t * resolution + i]`: term `t` at sample `i`.
    pub(super) values: Vec<f64>,
    /// Per term, the sample range outside which it is exactly 0.
    pub(super) nonzero: Vec<(usize, usize)>,
}

/// Which of the engine's two algorithms evaluates the system. They agree bit for bit
/// (a sampled centroid summed by runs in a cell plan: within
/// [`super::SAMPLED_SUMS_BOUND`]); the reference exists so that the shortcuts can be tested (and measured) against it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EvaluationPath {
    /// The exact shortcuts: cached input memberships, only the rules that can fire, the
    /// build-time membership tables ([`Engine::evaluate`]).
    Fast,
    /// The straight port of fuzzylite's algorithm ([`Engine::evaluate_reference`]).
    Reference,
}

/// Evaluates a [`FuzzySystem`] with fuzzylite's semantics.
#[derive(Clone, Debug)]
pub struct Engine {
    system: FuzzySystem,
    inputs: Vec<f64>,
    values: Vec<f64>,
    previous: Vec<f64>,
    activated: Vec<Vec<Activated>>,
    /// Input memberships, flat: `membership[input_offset[i] + t]`.
    membership: Vec<f64>,
    input_offset: Vec<usize>,
    /// Per input term (flat as `membership`), the interval outside which its membership
    /// is exactly 0 ([`super::term::NamedTerm::zero_outside`]): the fast path computes
    /// only the terms whose interval holds the input (2 of 7 in a partition).
    zero_outside: Vec<(f64, f64)>,
    /// The input terms (variable, term) with parameters that follow inputs, rewritten
    /// from the inputs before every evaluation (jFuzzyLogic's on-line parameters).
    variable_terms: Vec<(usize, usize)>,
    /// Per input, whether both ends of its terms' zero intervals are nondecreasing in
    /// term order (a partition): the terms whose interval holds a (non-NaN) input are
    /// then one contiguous run, found by a scan that stops at its end.
    ordered_terms: Vec<bool>,
    /// Per input, the terms with a non-zero membership (bit `t`), for the rule index.
    nonzero_terms: Vec<u64>,
    degrees: Vec<f64>,
    order: Vec<usize>,
    rule_index: Vec<Option<RuleIndex>>,
    tables: Vec<Option<SampleTable>>,
    polylines: Vec<Option<Vec<Polyline>>>,
    /// Per exact output, its terms' pairwise structure when they overlap only as a
    /// partition's neighbours: the centroid then needs no envelope merge.
    pairwise: Vec<Option<PairwiseTerms>>,
    /// Sample buffer: one row of the defuzzifier's resolution, or one row per output when
    /// `fused` is set.
    samples: Vec<f64>,
    /// Every output is an enabled tabled Centroid under maximum aggregation with the same
    /// resolution (at most [`MAX_FUSED`] outputs): the fast path then sums all centroids
    /// in one interleaved loop (see [`Engine::fused_centroids`]).
    fused: bool,
    merged: Vec<Activated>,
    /// The exact centroid's activated terms, one per `(term, implication)`: storage of
    /// the longest list, filled to a local count.
    active: Vec<ActiveTerm>,
    /// Per output term, the index in `active` of its first entry (`u32::MAX`: none), so
    /// that a repeated term is found without a search; reset after each output.
    active_slot: Vec<u32>,
    exact: ExactScratch,
    /// While [`Engine::explain`] runs: every rule degree and firing of the evaluation.
    trace: Option<Vec<TraceEvent>>,
    /// The per-cell plan of a two-input rule table with `COG_EXACT` or `COG` outputs
    /// ([`CellPlan`]), which the fast path then takes instead of activation lists.
    cells: Option<CellPlan>,
}

impl Engine {
    /// Builds an engine for a valid system.
    ///
    /// # Panics
    /// If [`FuzzySystem::validate`] fails: lowering must validate first; use
    /// [`Engine::try_new`] to get the message as an error instead.
    pub fn new(system: FuzzySystem) -> Engine {
        match Engine::try_new(system) {
            Ok(engine) => engine,
            Err(e) => panic!("invalid fuzzy system: {e}"),
        }
    }

    /// Builds an engine, or says why the system is invalid.
    pub fn try_new(system: FuzzySystem) -> Result<Engine, SystemError> {
        system.validate()?;
        let input_offset = build::input_offsets(&system);
        let n: usize = system.inputs.iter().map(|v| v.terms.len()).sum();
        let max_rules = system.rule_blocks.iter().map(|b| b.rules.len()).max();
        let consequents = build::consequents_per_output(&system);
        let longest_list = consequents.iter().copied().max().unwrap_or(0);
        let max_resolution = system
            .outputs
            .iter()
            .filter_map(|o| o.defuzzifier.resolution())
            .max();
        let rule_index = system
            .rule_blocks
            .iter()
            .map(|b| RuleIndex::build(&system, b))
            .collect();
        let tables: Vec<Option<SampleTable>> =
            system.outputs.iter().map(SampleTable::build).collect();
        let fused = build::fused_centroids(&system, &tables);
        let polylines = build::exact_polylines(&system);
        let pairwise: Vec<Option<PairwiseTerms>> = polylines
            .iter()
            .map(|p| p.as_deref().and_then(PairwiseTerms::build))
            .collect();
        let cells = CellPlan::build(&system, &pairwise, &tables);
        let exact = ExactScratch::with_capacity(polylines.iter().flatten(), longest_list);
        Ok(Engine {
            inputs: vec![f64::NAN; system.inputs.len()],
            values: vec![f64::NAN; system.outputs.len()],
            previous: vec![f64::NAN; system.outputs.len()],
            activated: consequents.iter().map(|&c| Vec::with_capacity(c)).collect(),
            membership: vec![0.0; n],
            input_offset,
            zero_outside: system
                .inputs
                .iter()
                .flat_map(|v| v.terms.iter().map(|t| t.zero_outside()))
                .collect(),
            variable_terms: build::variable_terms(&system),
            ordered_terms: build::ordered_terms(&system),
            nonzero_terms: vec![0; system.inputs.len()],
            degrees: vec![0.0; max_rules.unwrap_or(0)],
            order: Vec::with_capacity(max_rules.unwrap_or(0)),
            rule_index,
            tables,
            polylines,
            pairwise,
            samples: vec![
                0.0;
                max_resolution.unwrap_or(0) * if fused { system.outputs.len() } else { 1 }
            ],
            fused,
            merged: Vec::with_capacity(longest_list),
            active: vec![
                ActiveTerm {
                    term: 0,
                    degree: 0.0,
                    implication: TNorm::Minimum,
                };
                longest_list
            ],
            active_slot: vec![
                u32::MAX;
                system
                    .outputs
                    .iter()
                    .map(|o| o.terms.len())
                    .max()
                    .unwrap_or(0)
            ],
            exact,
            trace: None,
            cells,
            system,
        })
    }

    /// The system this engine evaluates.
    pub fn system(&self) -> &FuzzySystem {
        &self.system
    }

    /// Whether the fast path evaluates by a per-cell plan ([`CellPlan`]): the system
    /// qualifies and [`Engine::without_cell_plan`] was not called.
    pub fn has_cell_plan(&self) -> bool {
        self.cells.is_some()
    }

    /// The per-cell plan the fast path evaluates by, if any: read its
    /// [`CellPlan::layout`] to emit the same evaluation elsewhere.
    pub fn cell_plan(&self) -> Option<&CellPlan> {
        self.cells.as_ref()
    }

    /// The same engine with its fast path on the general activation lists even where a
    /// cell plan applies: what the plan is tested and measured against.
    pub fn without_cell_plan(mut self) -> Engine {
        self.cells = None;
        self
    }

    /// Forgets the previous output values that `lock_previous` keeps, as if the engine
    /// were new.
    pub fn reset(&mut self) {
        self.values.fill(f64::NAN);
        self.previous.fill(f64::NAN);
        for a in &mut self.activated {
            a.clear();
        }
    }

    /// Evaluates the system: reads one value per input, writes one per output.
    ///
    /// # Panics
    /// If the slice lengths differ from the numbers of inputs and outputs.
    #[inline]
    pub fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        self.evaluate_by(EvaluationPath::Fast, inputs, outputs);
    }

    /// The same as [`Engine::evaluate`], by the straight port of fuzzylite's algorithm
    /// without shortcuts: the reference the fast path is tested against.
    #[inline]
    pub fn evaluate_reference(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        self.evaluate_by(EvaluationPath::Reference, inputs, outputs);
    }

    /// [`Engine::evaluate`] or [`Engine::evaluate_reference`], as `path` says: for
    /// callers that compare the two.
    ///
    /// # Panics
    /// If the slice lengths differ from the numbers of inputs and outputs.
    #[inline]
    pub fn evaluate_by(&mut self, path: EvaluationPath, inputs: &[f64], outputs: &mut [f64]) {
        assert_eq!(inputs.len(), self.system.inputs.len(), "number of inputs");
        assert_eq!(
            outputs.len(),
            self.system.outputs.len(),
            "number of outputs"
        );
        for ((slot, &x), v) in self.inputs.iter_mut().zip(inputs).zip(&self.system.inputs) {
            *slot = if v.lock_range {
                op::bound(x, v.min, v.max)
            } else {
                x
            };
        }
        for &(v, t) in &self.variable_terms {
            self.system.inputs[v].terms[t].read_variable_parameters(&self.inputs);
        }
        // The plan reads no activation lists, so they are cleared only for the general
        // path (and stay as the last general evaluation left them after a plan's).
        if path == EvaluationPath::Fast
            && let Some(plan) = &mut self.cells
            && plan.evaluate(
                &self.system,
                &self.inputs,
                &mut self.values,
                &mut self.previous,
            )
        {
            outputs.copy_from_slice(&self.values);
            return;
        }
        for a in &mut self.activated {
            a.clear();
        }
        if path == EvaluationPath::Fast {
            self.cache_memberships();
        }
        for b in 0..self.system.rule_blocks.len() {
            if self.system.rule_blocks[b].enabled {
                self.activate_block(b, path);
            }
        }
        if path == EvaluationPath::Fast && self.fused {
            self.fused_centroids();
        } else {
            for o in 0..self.system.outputs.len() {
                self.defuzzify(o, path);
            }
        }
        outputs.copy_from_slice(&self.values);
    }

    fn cache_memberships(&mut self) {
        let ctx = TermContext {
            inputs: &self.inputs,
            outputs: &self.values,
        };
        for (i, v) in self.system.inputs.iter().enumerate() {
            let base = self.input_offset[i];
            let x = self.inputs[i];
            let mut mask = 0u64;
            if self.ordered_terms[i] && !x.is_nan() {
                // Skip the terms that end before `x`, compute those that start at or
                // before it; the rest start after it.
                let n = v.terms.len();
                let bounds = &self.zero_outside[base..base + n];
                let slots = &mut self.membership[base..base + n];
                let mut t = 0;
                while t < n && bounds[t].1 < x {
                    slots[t] = 0.0;
                    t += 1;
                }
                while t < n && bounds[t].0 <= x {
                    let mu = v.terms[t].membership(x, ctx);
                    slots[t] = mu;
                    if mu != 0.0 {
                        mask |= 1 << t;
                    }
                    t += 1;
                }
                slots[t..].fill(0.0);
            } else {
                for (t, term) in v.terms.iter().enumerate() {
                    // False for a NaN input, whose memberships are NaN.
                    let (lo, hi) = self.zero_outside[base + t];
                    let mu = if x < lo || x > hi {
                        0.0
                    } else {
                        term.membership(x, ctx)
                    };
                    self.membership[base + t] = mu;
                    if mu != 0.0 && t < 64 {
                        mask |= 1 << t;
                    }
                }
            }
            self.nonzero_terms[i] = if v.enabled { mask } else { 0 };
        }
    }

    /// fuzzylite's `OutputVariable::defuzzify`.
    fn defuzzify(&mut self, o: usize, path: EvaluationPath) {
        let out = &self.system.outputs[o];
        if !out.enabled {
            return;
        }
        if self.values[o].is_finite() {
            self.previous[o] = self.values[o];
        }
        let result = if self.activated[o].is_empty() {
            if out.lock_previous && !self.previous[o].is_nan() {
                self.previous[o]
            } else {
                out.default
            }
        } else {
            match out.defuzzifier {
                Defuzzifier::WeightedAverage { kind } => self.weighted(o, kind, true),
                Defuzzifier::WeightedSum { kind } => self.weighted(o, kind, false),
                Defuzzifier::GroupedWeightedAverage { kind } => {
                    weighted8::defuzzify(out, &self.activated[o], kind, true, self.ctx())
                }
                Defuzzifier::GroupedWeightedSum { kind } => {
                    weighted8::defuzzify(out, &self.activated[o], kind, false, self.ctx())
                }
                Defuzzifier::ExactCentroid => self.exact_centroid(o),
                d if path == EvaluationPath::Fast && self.tables[o].is_some() => {
                    self.integral_from_table(o, d)
                }
                d => self.integral(o, d),
            }
        };
        let out = &self.system.outputs[o];
        self.values[o] = if out.lock_range {
            op::bound(result, out.min, out.max)
        } else {
            result
        };
    }

    fn ctx(&self) -> TermContext<'_> {
        TermContext {
            inputs: &self.inputs,
            outputs: &self.values,
        }
    }

    fn weighted(&self, o: usize, kind: WeightedKind, average: bool) -> f64 {
        let out = &self.system.outputs[o];
        let list = &self.activated[o];
        let kind = match kind {
            WeightedKind::Automatic => match out.terms[list[0].term].term {
                Term::Constant { .. } | Term::Linear { .. } | Term::Function { .. } => {
                    WeightedKind::TakagiSugeno
                }
                _ => WeightedKind::Tsukamoto,
            },
            k => k,
        };
        let ctx = self.ctx();
        let (mut sum, mut weights) = (0.0, 0.0);
        for a in list {
            let w = a.degree;
            let term = &out.terms[a.term];
            let z = match kind {
                WeightedKind::TakagiSugeno => term.membership(w, ctx),
                _ => term.tsukamoto(w, out.min, out.max, ctx),
            };
            sum += w * z;
            weights += w;
        }
        if average { sum / weights } else { sum }
    }

    /// The aggregate at `x`: fuzzylite's `Aggregated::membership` over `Activated` terms.
    fn aggregate_at(&self, out: &OutputVariable, list: &[Activated], x: f64) -> f64 {
        if x.is_nan() {
            return f64::NAN;
        }
        let ctx = self.ctx();
        let aggregation = out
            .aggregation
            .expect("validated: integral outputs aggregate");
        let mut mu = 0.0;
        for a in list {
            let imp = a
                .implication
                .expect("validated: integral outputs have implication");
            mu = aggregation.compute(
                mu,
                imp.compute(out.terms[a.term].membership(x, ctx), a.degree),
            );
        }
        mu
    }

    /// fuzzylite's integral defuzzifiers, sampling the aggregate directly.
    fn integral(&self, o: usize, d: Defuzzifier) -> f64 {
        let out = &self.system.outputs[o];
        let list = &self.activated[o];
        let (min, max) = (out.min, out.max);
        if !(min + max).is_finite() {
            return f64::NAN;
        }
        let resolution = d.resolution().expect("integral defuzzifier");
        let dx = (max - min) / resolution as f64;
        let at = |i: usize| min + (i as f64 + 0.5) * dx;
        match d {
            Defuzzifier::Bisector { .. } => {
                let (mut left, mut right) = (0usize, 0usize);
                let (mut left_area, mut right_area) = (0.0, 0.0);
                let (mut x_left, mut x_right) = (min, max);
                for _ in 0..resolution {
                    if op::is_le(left_area, right_area) {
                        x_left = min + (left as f64 + 0.5) * dx;
                        left_area += self.aggregate_at(out, list, x_left);
                        left += 1;
                    } else {
                        x_right = max - (right as f64 + 0.5) * dx;
                        right_area += self.aggregate_at(out, list, x_right);
                        right += 1;
                    }
                }
                (left_area * x_right + right_area * x_left) / (left_area + right_area)
            }
            _ => samples_defuzzify(d, resolution, (min, max), at, |i| {
                self.aggregate_at(out, list, at(i))
            }),
        }
    }

    /// The integral defuzzifiers over the build-time membership tables. Under maximum
    /// aggregation, repeated terms merge (exact for min and product implication) and the
    /// centroid visits only the support of the activated terms.
    fn integral_from_table(&mut self, o: usize, d: Defuzzifier) -> f64 {
        let out = &self.system.outputs[o];
        let table = self.tables[o].as_ref().expect("checked by caller");
        let resolution = d.resolution().expect("integral defuzzifier");
        let (min, max) = (out.min, out.max);
        let dx = (max - min) / resolution as f64;
        let aggregation = out
            .aggregation
            .expect("validated: integral outputs aggregate");
        let centroid = matches!(d, Defuzzifier::Centroid { .. });
        let y = &mut self.samples[..resolution];
        let (mut lo, mut hi) = (0, resolution);
        if aggregation == SNorm::Maximum {
            (lo, hi) = fill_max_implied(table, &self.activated[o], &mut self.merged, y, centroid);
        } else {
            y.fill(0.0);
            for a in &self.activated[o] {
                let imp = a
                    .implication
                    .expect("validated: integral outputs have implication");
                let row = &table.values[a.term * resolution..(a.term + 1) * resolution];
                for (yi, &m) in y.iter_mut().zip(row) {
                    *yi = aggregation.compute(*yi, imp.compute(m, a.degree));
                }
            }
        }
        let at = |i: usize| min + (i as f64 + 0.5) * dx;
        if centroid {
            let (mut xc, mut area) = (0.0, 0.0);
            for (i, &yi) in y.iter().enumerate().take(hi).skip(lo) {
                xc += yi * at(i);
                area += yi;
            }
            return xc / area;
        }
        samples_defuzzify(d, resolution, (min, max), at, |i| y[i])
    }

    /// [`Engine::defuzzify`] for every output at once when `fused` is set. Each output's
    /// aggregate is sampled into its own row as in [`Engine::integral_from_table`]; the
    /// centroid sums, a chain of dependent additions per output, then run interleaved over
    /// the union of the supports, so that the chains of different outputs overlap. Every
    /// output still adds its samples in fuzzylite's order; the samples outside its own
    /// support are zeros, whose addition changes nothing, so the results are the same bits.
    fn fused_centroids(&mut self) {
        let n = self.system.outputs.len();
        let resolution = self.system.outputs[0]
            .defuzzifier
            .resolution()
            .expect("fused outputs are centroids");
        let mut ranges = [(0usize, 0usize); MAX_FUSED];
        let mut live = [false; MAX_FUSED];
        let (mut lo, mut hi) = (resolution, 0);
        for o in 0..n {
            if self.values[o].is_finite() {
                self.previous[o] = self.values[o];
            }
            let out = &self.system.outputs[o];
            if self.activated[o].is_empty() {
                let result = if out.lock_previous && !self.previous[o].is_nan() {
                    self.previous[o]
                } else {
                    out.default
                };
                self.values[o] = if out.lock_range {
                    op::bound(result, out.min, out.max)
                } else {
                    result
                };
                continue;
            }
            let table = self.tables[o].as_ref().expect("fused outputs have tables");
            let row = &mut self.samples[o * resolution..(o + 1) * resolution];
            ranges[o] = fill_max_implied(table, &self.activated[o], &mut self.merged, row, true);
            live[o] = true;
            if ranges[o].0 < ranges[o].1 {
                lo = lo.min(ranges[o].0);
                hi = hi.max(ranges[o].1);
            }
        }
        if lo >= hi {
            (lo, hi) = (0, 0);
        }
        // Zeros outside each live output's support, and whole zero rows for the others.
        for o in 0..n {
            let row = &mut self.samples[o * resolution..(o + 1) * resolution];
            let (s, e) = if live[o] && ranges[o].0 < ranges[o].1 {
                ranges[o]
            } else {
                (hi, hi)
            };
            row[lo..s.max(lo)].fill(0.0);
            row[e.max(lo).min(hi)..hi].fill(0.0);
        }
        let mut grid = [(0.0, 0.0); MAX_FUSED];
        for (o, g) in grid.iter_mut().enumerate().take(n) {
            let out = &self.system.outputs[o];
            *g = (out.min, (out.max - out.min) / resolution as f64);
        }
        let rows = &self.samples[..n * resolution];
        let (xc, area) = match n {
            2 => interleaved_centroid_sums::<2>(rows, resolution, &grid, lo, hi),
            3 => interleaved_centroid_sums::<3>(rows, resolution, &grid, lo, hi),
            _ => interleaved_centroid_sums::<4>(rows, resolution, &grid, lo, hi),
        };
        for o in 0..n {
            if live[o] {
                let out = &self.system.outputs[o];
                let result = xc[o] / area[o];
                self.values[o] = if out.lock_range {
                    op::bound(result, out.min, out.max)
                } else {
                    result
                };
            }
        }
    }

    fn exact_centroid(&mut self, o: usize) -> f64 {
        let polylines = self.polylines[o].as_ref().expect("built for exact outputs");
        // Repeated `(term, implication)` pairs merge into their first entry by maximum,
        // in activation order, as a search of the list would find them. The slot of a
        // term names its first entry; only a term repeated under another implication
        // (rule blocks with different implications) needs the search.
        let mut len = 0;
        for a in &self.activated[o] {
            let implication = a
                .implication
                .expect("validated: exact outputs have implication");
            let first = self.active_slot[a.term] as usize;
            let k = if first >= len {
                self.active_slot[a.term] = len as u32;
                first.min(len)
            } else if self.active[first].implication == implication {
                first
            } else {
                (first..len)
                    .find(|&k| {
                        self.active[k].term == a.term && self.active[k].implication == implication
                    })
                    .unwrap_or(len)
            };
            if k == len {
                self.active[len] = ActiveTerm {
                    term: a.term,
                    degree: a.degree,
                    implication,
                };
                len += 1;
            } else {
                self.active[k].degree = op::max(self.active[k].degree, a.degree);
            }
        }
        for m in &self.active[..len] {
            self.active_slot[m.term] = u32::MAX;
        }
        exact_pairwise::centroid(
            self.pairwise[o].as_ref(),
            polylines,
            &self.active[..len],
            &mut self.exact,
        )
    }
}

/// Samples the maximum-aggregated activated terms of one output into `y` from its table:
/// repeated terms merge (exact for min and product implication); for the centroid only
/// the support of the activated terms is written (and returned), else all of `y`.
fn fill_max_implied(
    table: &SampleTable,
    activated: &[Activated],
    merged: &mut Vec<Activated>,
    y: &mut [f64],
    centroid: bool,
) -> (usize, usize) {
    let resolution = y.len();
    merged.clear();
    for a in activated {
        let mergeable = matches!(
            a.implication,
            Some(TNorm::Minimum | TNorm::AlgebraicProduct)
        );
        match merged
            .iter_mut()
            .find(|m| mergeable && m.term == a.term && m.implication == a.implication)
        {
            Some(m) => m.degree = op::max(m.degree, a.degree),
            None => merged.push(*a),
        }
    }
    let (mut lo, mut hi) = (0, resolution);
    if centroid {
        (lo, hi) = (resolution, 0);
        for a in merged.iter() {
            let (s, e) = table.nonzero[a.term];
            if s < e {
                lo = lo.min(s);
                hi = hi.max(e);
            }
        }
        if lo < hi {
            y[lo..hi].fill(0.0);
        }
    } else {
        y.fill(0.0);
    }
    for a in merged.iter() {
        let imp = a
            .implication
            .expect("validated: integral outputs have implication");
        let (s, e) = table.nonzero[a.term];
        let row = a.term * resolution;
        max_implied(&mut y[s..e], &table.values[row + s..row + e], imp, a.degree);
    }
    (lo, hi)
}

/// The centroid sums `(Σ y x, Σ y)` of `N` outputs over samples `lo..hi`, each in sample
/// order as fuzzylite adds them, interleaved so that the `N` dependency chains overlap.
/// `rows` holds one row of `resolution` samples per output; `grid[o]` is `(min, dx)`.
fn interleaved_centroid_sums<const N: usize>(
    rows: &[f64],
    resolution: usize,
    grid: &[(f64, f64); MAX_FUSED],
    lo: usize,
    hi: usize,
) -> ([f64; MAX_FUSED], [f64; MAX_FUSED]) {
    let mut xc = [0.0; MAX_FUSED];
    let mut area = [0.0; MAX_FUSED];
    for i in lo..hi {
        for o in 0..N {
            let yi = rows[o * resolution + i];
            let (min, dx) = grid[o];
            xc[o] += yi * (min + (i as f64 + 0.5) * dx);
            area[o] += yi;
        }
    }
    (xc, area)
}

/// `y[i] = max(y[i], implication(mu[i], w))` with fuzzylite's NaN-ignoring `max` and
/// `min`, in branch-free forms for min and product that compute the same values (`y` is
/// never NaN: it starts at 0 and `max` ignores NaN operands; `w` is checked).
fn max_implied(y: &mut [f64], mu: &[f64], implication: TNorm, w: f64) {
    match implication {
        TNorm::Minimum if !w.is_nan() => {
            for (yi, &m) in y.iter_mut().zip(mu) {
                let v = if m < w { m } else { w };
                *yi = if *yi > v { *yi } else { v };
            }
        }
        TNorm::AlgebraicProduct => {
            for (yi, &m) in y.iter_mut().zip(mu) {
                let v = m * w;
                *yi = if *yi > v || v.is_nan() { *yi } else { v };
            }
        }
        _ => {
            for (yi, &m) in y.iter_mut().zip(mu) {
                *yi = op::max(*yi, implication.compute(m, w));
            }
        }
    }
}

/// Centroid, smallest, largest and mean of maximum over samples `y(i)` at `x(i)`, as
/// fuzzylite 6.0 computes them; `min` and `max` are its initial answers.
fn samples_defuzzify(
    d: Defuzzifier,
    resolution: usize,
    (min, max): (f64, f64),
    x: impl Fn(usize) -> f64,
    y: impl Fn(usize) -> f64,
) -> f64 {
    match d {
        Defuzzifier::Centroid { .. } => {
            let (mut xc, mut area) = (0.0, 0.0);
            for i in 0..resolution {
                let yi = y(i);
                xc += yi * x(i);
                area += yi;
            }
            xc / area
        }
        Defuzzifier::SmallestOfMaximum { .. } => {
            let (mut ymax, mut smallest) = (-1.0, min);
            for i in 0..resolution {
                let yi = y(i);
                if op::is_gt(yi, ymax) {
                    smallest = x(i);
                    ymax = yi;
                }
            }
            smallest
        }
        Defuzzifier::LargestOfMaximum { .. } => {
            let (mut ymax, mut largest) = (-1.0, max);
            for i in 0..resolution {
                let yi = y(i);
                if op::is_ge(yi, ymax) {
                    ymax = yi;
                    largest = x(i);
                }
            }
            largest
        }
        Defuzzifier::MeanOfMaximum { .. } => {
            let (mut ymax, mut smallest, mut largest) = (-1.0, min, max);
            let mut same_plateau = false;
            for i in 0..resolution {
                let yi = y(i);
                if op::is_gt(yi, ymax) {
                    ymax = yi;
                    smallest = x(i);
                    largest = x(i);
                    same_plateau = true;
                } else if same_plateau && op::is_eq(yi, ymax) {
                    largest = x(i);
                } else if op::is_lt(yi, ymax) {
                    same_plateau = false;
                }
            }
            0.5 * (largest + smallest)
        }
        Defuzzifier::MeanOfAllMaxima { .. } => mean_of_all_maxima(resolution, x, y),
        Defuzzifier::NearestBisector { .. } => nearest_bisector(resolution, x, y),
        _ => unreachable!("sampling defuzzifiers only"),
    }
}

/// pyfuzzylite 8's `MeanOfMaximum` over samples `y(i)` at `x(i)`: the maximum compared
/// exactly (numpy's `y == y.max()`, a NaN sample making it NaN), samples at 0 excluded.
fn mean_of_all_maxima(
    resolution: usize,
    x: impl Fn(usize) -> f64,
    y: impl Fn(usize) -> f64,
) -> f64 {
    let mut ymax = f64::NEG_INFINITY;
    for i in 0..resolution {
        let yi = y(i);
        if yi.is_nan() {
            return f64::NAN;
        }
        ymax = ymax.max(yi);
    }
    let (mut sum, mut count) = (0.0, 0usize);
    for i in 0..resolution {
        let yi = y(i);
        if yi > 0.0 && yi == ymax {
            sum += x(i);
            count += 1;
        }
    }
    sum / count as f64
}

/// pyfuzzylite 8's `Bisector` over samples `y(i)` at `x(i)`: the running sum (NaN samples
/// counted as 0, as `nancumsum` does) divided by the total, its distance to one half, and
/// the mean abscissa of the samples at the least distance (exact ties). An empty area
/// divides 0 by 0 and gives NaN, as pyfuzzylite does.
fn nearest_bisector(resolution: usize, x: impl Fn(usize) -> f64, y: impl Fn(usize) -> f64) -> f64 {
    let summand = |i: usize| {
        let yi = y(i);
        if yi.is_nan() { 0.0 } else { yi }
    };
    let total = (0..resolution).fold(0.0, |area, i| area + summand(i));
    let (mut area, mut nearest) = (0.0, f64::INFINITY);
    let (mut sum, mut count) = (0.0, 0usize);
    for i in 0..resolution {
        area += summand(i);
        let distance = (area / total - 0.5).abs();
        if distance < nearest {
            (nearest, sum, count) = (distance, x(i), 1);
        } else if distance == nearest {
            sum += x(i);
            count += 1;
        }
    }
    sum / count as f64
}

impl SampleTable {
    /// The table of `out`, or `None` when it has no resolution, non-static terms, an
    /// infinite range or too many entries.
    pub(super) fn build(out: &OutputVariable) -> Option<SampleTable> {
        let resolution = out.defuzzifier.resolution()?;
        let sampled = matches!(
            out.defuzzifier,
            Defuzzifier::Centroid { .. }
                | Defuzzifier::SmallestOfMaximum { .. }
                | Defuzzifier::LargestOfMaximum { .. }
                | Defuzzifier::MeanOfMaximum { .. }
                | Defuzzifier::MeanOfAllMaxima { .. }
                | Defuzzifier::NearestBisector { .. }
        );
        let static_terms = out.terms.iter().all(|t| {
            !matches!(
                t.term,
                Term::Constant { .. } | Term::Linear { .. } | Term::Function { .. }
            )
        });
        if !sampled
            || !static_terms
            || !(out.min + out.max).is_finite()
            || out.terms.len().saturating_mul(resolution) > MAX_TABLE_ENTRIES
        {
            return None;
        }
        let dx = (out.max - out.min) / resolution as f64;
        let mut values = Vec::with_capacity(out.terms.len() * resolution);
        let mut nonzero = Vec::with_capacity(out.terms.len());
        for t in &out.terms {
            let start = values.len();
            values.extend(
                (0..resolution)
                    .map(|i| t.membership(out.min + (i as f64 + 0.5) * dx, TermContext::EMPTY)),
            );
            let row = &values[start..];
            let first = row.iter().position(|&m| m != 0.0);
            let last = row.iter().rposition(|&m| m != 0.0);
            nonzero.push(match (first, last) {
                (Some(f), Some(l)) => (f, l + 1),
                _ => (0, 0),
            });
        }
        Some(SampleTable { values, nonzero })
    }
}

impl Evaluator for Engine {
    fn n_inputs(&self) -> usize {
        self.system.inputs.len()
    }

    fn n_outputs(&self) -> usize {
        self.system.outputs.len()
    }

    fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        Engine::evaluate(self, inputs, outputs);
    }

    fn boxed_clone(&self) -> Box<dyn Evaluator> {
        Box::new(self.clone())
    }

    /// Stateless unless an output keeps its previous value (`LOCK : PREVIOUS`, fuzzylite's
    /// lock-previous) or a `Function` term reads an output (the value the output had after
    /// the previous evaluation, until it is defuzzified again): everything else an
    /// evaluation reads is set from its inputs first (the clamped inputs, the on-line
    /// parameters, the activation lists, the outputs' aggregates). So the four corners of
    /// a car share one engine, and its tables stay in cache once instead of four times.
    fn is_stateless(&self) -> bool {
        let reads_outputs = |t: &super::term::NamedTerm| match &t.term {
            Term::Function { expr } => {
                let mut reads = false;
                expr.for_each_reference(&mut |e| {
                    reads |= matches!(e, super::expr::Expr::Output(_));
                });
                reads
            }
            _ => false,
        };
        let outputs = &self.system.outputs;
        !outputs.iter().any(|o| o.lock_previous)
            && !self
                .system
                .inputs
                .iter()
                .flat_map(|v| &v.terms)
                .chain(outputs.iter().flat_map(|v| &v.terms))
                .any(reads_outputs)
    }
}
