//! `TUNE name ... END_TUNE` → [`TuneSpec`]: what to vary, what to achieve, what to respect.
//!
//! ```text
//! TUNE comfort
//!   EXPERIMENT := tune_runs;            (* vehicle, roads, speeds, run settings *)
//!   REFERENCE := passive;               (* what PASSIVE means (default: the passive law) *)
//!   SEEDS := (1, 2);                    (* scenarios: roads x speeds x seeds *)
//!   VARY fuzzy_pid.ALPHA.P FROM 1000 N*s/m IN (0 .. 4000 N*s/m);
//!   TARGET RMS(vertical) <= 0.6 * PASSIVE WEIGHT 2;   (* or MINIMIZE a weighted sum *)
//!   SUBJECT_TO RMS(deflection) <= 1.1 * PASSIVE;  RATIO(tyre_load) <= 1.1 * PASSIVE;
//!   MAX_ITERATIONS := 20;
//! END_TUNE
//! ```
//!
//! The experiment is lowered first (by [`fcl_experiment`]); this module resolves
//! the names a TUNE block uses against it and the file's CONTROLLER blocks, whose value
//! spans it records so that `fcl tune` can write the tuned values back into the text.
//! Four-segment VARY paths name a number of a FUNCTION_BLOCK of the file
//! ([`super::term`]).
//!
//! One private submodule per part of the block: `runs` (EXPERIMENT, REFERENCE, SEEDS),
//! `settings` (the solver's keys), `vary` (VARY statements, against CONTROLLER blocks in
//! `controller` and into a FUNCTION_BLOCK in `function_block`), `objective` (TARGET,
//! MINIMIZE, SUBJECT_TO) and `bound` (their right-hand sides).

// Diagnostics are the cold path and are returned by value throughout the compiler (see
// lower/experiment.rs).
#![allow(clippy::result_large_err)]

mod bound;
mod controller;
mod function_block;
mod method;
mod objective;
mod rule_table;
mod runs;
mod settings;
mod vary;

use fcl_lang::ast::{DataBlock, File, FunctionBlock, Item, Span};
use fcl_lang::diagnostic::{Code, Diagnostic};

use super::metric::Metric;
use super::sqp::Settings;
use super::term::{self, FunctionBlockEdit};
use fcl_compiler::units::Dimension;
use fcl_experiment::Experiment;
use fcl_experiment::block::{Keys, ok};
use fcl_experiment::overrides::Tunable;
use fcl_experiment::values::positive;

/// Keys and statement keywords of a TUNE block (`""` is a bare-expression statement, the
/// continuation of the TARGET or SUBJECT_TO before it).
pub const KEYS: &[&str] = &[
    "EXPERIMENT",
    "REFERENCE",
    "SEEDS",
    "VARY",
    "TARGET",
    "MINIMIZE",
    "SUBJECT_TO",
    "",
    "MAX_ITERATIONS",
    "STEP_TOLERANCE",
    "OBJECTIVE_TOLERANCE",
    "KKT_TOLERANCE",
    "CONSTRAINT_TOLERANCE",
    "TRUST_RADIUS",
    "FD_STEP",
    "DIFFERENCES",
    "LQ_FORCE_RMS",
    "EVALUATIONS",
    "SEARCH_SEED",
    "METHOD",
];

/// A lowered TUNE block.
#[derive(Clone, Debug)]
pub struct TuneSpec {
    /// The block's name.
    pub name: String,
    /// The experiment whose vehicle, roads, speeds and settings the scenarios use.
    pub experiment: Experiment,
    /// Index of the tuned controller in the experiment's controllers.
    pub controller: usize,
    /// Index of the reference controller (`PASSIVE` in bounds), if any.
    pub reference: Option<usize>,
    /// The tuned controller's `ERROR` sign (see [`fcl_experiment::overrides`]).
    pub error_sign: f64,
    /// Base seeds: one scenario per road × speed × seed.
    pub seeds: Vec<u64>,
    /// What is varied.
    pub parameters: Vec<TunedParameter>,
    /// The tuned controller's function block, re-lowered at every evaluation, when a VARY
    /// names one of its numbers.
    pub function_block: Option<FunctionBlockEdit>,
    /// What is achieved.
    pub goal: Goal,
    /// What is respected.
    pub constraints: Vec<Limit>,
    /// Solver settings.
    pub settings: Settings,
    /// The force RMS allowance (N) of the LQ optimum, when a bound uses `LQ`.
    pub lq_force_rms: Option<f64>,
    /// The search over rule-table cells, when the VARY statements name them (then
    /// `parameters` is empty).
    pub rule_table: Option<crate::ruletable::TableTune>,
    /// Where the objective and constraints come from.
    pub method: Method,
}

/// Where a TUNE block's objective and constraints come from (`METHOD := ...;`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Method {
    /// Simulated runs of every scenario (the default): any controller, road and metric.
    #[default]
    Simulation,
    /// The exact stationary (Lyapunov) analysis of each road and speed, for linear
    /// controllers on random roads: no sampling noise, and thousands of times faster.
    Stationary,
}

/// One varied setting.
#[derive(Clone, Debug, PartialEq)]
pub struct TunedParameter {
    /// `fuzzy_pid.ALPHA.P`, as written.
    pub path: String,
    /// Which setting.
    pub setting: Varied,
    /// Lower bound (SI, as written in the controller).
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Start value.
    pub start: f64,
    /// The span of the value in the CONTROLLER or FUNCTION_BLOCK, replaced when writing
    /// the tuned file.
    pub value_span: Span,
    /// The span of its unit and the unit's SI factor, when written as `number unit`.
    pub unit: Option<(Span, f64)>,
}

/// What a VARY statement changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Varied {
    /// A CONTROLLER setting, overridden in the lowered controller.
    Controller(Tunable),
    /// The k-th varied number of the tuned controller's function block (in VARY order),
    /// set by [`FunctionBlockEdit::controller`].
    FunctionBlock(usize),
}

/// A bound `constant + passive × (the reference's value of the same metric)
/// + lq × (the equal-constraints LQ optimum of RMS(vertical))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    /// SI part.
    pub constant: f64,
    /// Coefficient of `PASSIVE`.
    pub passive: f64,
    /// Coefficient of `LQ` (only on `RMS(vertical)`).
    pub lq: f64,
}

/// An RMS target, one normalised residual per scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// The metric.
    pub metric: Metric,
    /// Its bound.
    pub bound: Bound,
    /// `==` (both sides count) rather than `<=`.
    pub two_sided: bool,
    /// Weight in the least-squares sum.
    pub weight: f64,
}

/// One term of a weighted sum to minimise: `coefficient × metric [/ PASSIVE]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Term {
    /// Its coefficient.
    pub coefficient: f64,
    /// The metric.
    pub metric: Metric,
    /// Divided by the reference's value.
    pub relative: bool,
}

/// The objective.
#[derive(Clone, Debug, PartialEq)]
pub enum Goal {
    /// Least squares of normalised target residuals.
    Targets(Vec<Target>),
    /// A weighted sum, averaged over scenarios.
    Minimize(Vec<Term>),
}

/// A constraint `metric <= bound`, at every scenario (and every corner).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    /// The metric.
    pub metric: Metric,
    /// Its bound.
    pub bound: Bound,
}

impl Bound {
    /// The bound's value given the reference's value of the metric and the LQ optimum.
    pub fn value(self, reference: f64, lq: f64) -> f64 {
        self.constant + self.passive * reference + self.lq * lq
    }
}

/// Lowers every TUNE block of `file` (whose text is `source`) against its lowered
/// `experiments`.
pub fn lower(
    file: &File,
    source: &str,
    experiments: &[Experiment],
) -> Result<Vec<TuneSpec>, Vec<Diagnostic>> {
    let mut diags = Vec::new();
    let blocks: Vec<&DataBlock> = file.data_blocks().collect();
    let function_blocks: Vec<&FunctionBlock> = file.function_blocks().collect();
    let file = InFile {
        source_file: file,
        source,
        blocks: &blocks,
        function_blocks: &function_blocks,
    };
    let shared = super::compare::shared_items(file.source_file);
    let mut out = Vec::new();
    for b in blocks
        .iter()
        .filter(|b| b.kind.name.eq_ignore_ascii_case("TUNE"))
    {
        // A TUNE block listed in a COMPARE block is lowered with the COMPARE's shared
        // items first (a key it sets again is a duplicate).
        let merged = shared
            .iter()
            .find(|(n, _)| *n == b.name.name)
            .map(|(_, items)| {
                let mut m = (*b).clone();
                m.items = items
                    .iter()
                    .cloned()
                    .chain(b.items.iter().cloned())
                    .collect();
                m
            });
        if let Some(t) = lower_one(merged.as_ref().unwrap_or(b), &file, experiments, &mut diags) {
            out.push(t);
        }
    }
    // The shared items' errors are found once per TUNE block that shares them.
    let mut seen = Vec::new();
    diags.retain(|d| {
        let key = (d.code, d.span, d.message.clone());
        let new = !seen.contains(&key);
        seen.push(key);
        new
    });
    if diags.iter().any(Diagnostic::is_error) {
        Err(diags)
    } else {
        Ok(out)
    }
}

/// The key checks of every TUNE block of `file` (unknown, duplicate and dotted keys), which
/// need no experiment: what [`lower`] reports first, for files whose other blocks fail.
pub fn check_keys(file: &File) -> Vec<Diagnostic> {
    let mut diags = Vec::new();
    for item in &file.items {
        if let Item::Data(b) = item
            && b.kind.name.eq_ignore_ascii_case("TUNE")
        {
            Keys::new(b, KEYS, &mut diags).report_unknown(&mut diags);
        }
    }
    diags
}

/// What a TUNE block can see of its own file.
struct InFile<'a> {
    source_file: &'a File,
    source: &'a str,
    blocks: &'a [&'a DataBlock],
    function_blocks: &'a [&'a FunctionBlock],
}

/// Lowers one TUNE block; `None` when it has errors (in `diags`). Every part is read
/// before the first error stops it, so that one pass reports as much as it can.
fn lower_one(
    b: &DataBlock,
    file: &InFile<'_>,
    experiments: &[Experiment],
    diags: &mut Vec<Diagnostic>,
) -> Option<TuneSpec> {
    let before = diags.len();
    let keys = Keys::new(b, KEYS, diags);
    keys.report_unknown(diags);
    let experiment = keys
        .require("EXPERIMENT", "the experiment to tune on", diags)
        .and_then(|v| runs::resolve_experiment(v, file.blocks, experiments, diags))?;
    let settings = settings::settings(&keys, diags);
    let seeds = runs::seeds(&keys, &experiment, diags);
    let reference = runs::reference(&keys, &experiment, diags);
    let params = vary::parameters(&keys, file, &experiment, diags);
    let objective::Statements {
        targets,
        terms,
        limits,
        uses_passive,
        uses_lq,
    } = objective::Statements::read(&keys, diags);
    let metrics: Vec<Metric> = (targets.iter().map(|(t, _)| t.metric))
        .chain(terms.iter().flat_map(|(t, _)| t.iter().map(|t| t.metric)))
        .chain(limits.iter().map(|l| l.metric))
        .collect();
    let goal = objective::goal(targets, terms, &keys, diags);
    let lq_force_rms = lq_force_rms(&keys, uses_lq, diags);
    let reference = reference?;
    if let (Some(at), None) = (uses_passive, reference) {
        diags.push(no_passive(&experiment, at));
    }
    if diags[before..].iter().any(Diagnostic::is_error) {
        return None;
    }
    let params = params?;
    runs::check_reference(&keys, file, &experiment, reference, &params, diags)?;
    let method = method::method(&keys, &experiment, reference, &params, &metrics, diags)?;
    Some(TuneSpec {
        name: b.name.name.clone(),
        experiment,
        controller: params.controller,
        reference,
        error_sign: params.error_sign,
        seeds: seeds?,
        parameters: params.parameters,
        function_block: params.function_block,
        rule_table: params.rule_table,
        goal: goal?,
        constraints: limits,
        settings: settings?,
        lq_force_rms,
        method,
    })
}

/// `LQ_FORCE_RMS`, which a bound using `LQ` (first at `uses_lq`) requires.
fn lq_force_rms(
    keys: &Keys<'_>,
    uses_lq: Option<Span>,
    diags: &mut Vec<Diagnostic>,
) -> Option<f64> {
    let lq_force_rms = keys
        .get("LQ_FORCE_RMS")
        .and_then(|v| ok(positive(v, Dimension::FORCE), diags));
    if let (Some(at), None) = (uses_lq, keys.get("LQ_FORCE_RMS")) {
        diags.push(
            Diagnostic::error(Code::MissingKey, "LQ needs a force allowance", at)
                .with_label("LQ used here")
                .with_note(
                    "add `LQ_FORCE_RMS := 500 N;`: the LQ optimum's RMS force limit per corner",
                ),
        );
    }
    lq_force_rms
}

/// `PASSIVE` used (first at `at`) on an experiment without a reference.
fn no_passive(experiment: &Experiment, at: Span) -> Diagnostic {
    Diagnostic::error(
        Code::TuneReference,
        format!(
            "experiment `{}` has no passive controller to compare with",
            experiment.name
        ),
        at,
    )
    .with_label("PASSIVE used here")
    .with_note("add a PASSIVE controller to the experiment or set `REFERENCE := name;`")
}

/// A TUNE block without a required statement.
fn missing_statement(b: &DataBlock, what: &str, fix: &str) -> Diagnostic {
    Diagnostic::error(
        Code::MissingKey,
        format!("TUNE `{}` has {what}", b.name.name),
        b.name.span,
    )
    .with_label(format!("{what} in this block"))
    .with_note(fix.to_string())
}

/// A path as written, `fuzzy_pid.ALPHA.P`.
fn path_text(p: &fcl_lang::ast::Path) -> String {
    p.segments
        .iter()
        .map(|s| s.name.as_str())
        .collect::<Vec<_>>()
        .join(".")
}

/// The CONTROLLER setting of `controller` (a CONTROLLER block of `file`) that `like` (a
/// varied CONTROLLER setting of another block, e.g. `cmp_fuzzy_pid.KP`) names, as a tuned
/// parameter of `controller` starting (and bounded) at `value`: the gains a COMPARE's
/// nested start hands a rule-table search, written back into that controller. `None`
/// (reported at `at`) when `controller` does not write that setting.
pub(crate) fn same_setting(
    file: &File,
    controller: &str,
    like: &TunedParameter,
    value: f64,
    at: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<TunedParameter> {
    let blocks: Vec<&DataBlock> = file.data_blocks().collect();
    let block = controller::controller_block(&blocks, controller)?;
    let rest: Vec<fcl_lang::ast::Ident> = like
        .path
        .split('.')
        .skip(1)
        .map(|s| fcl_lang::ast::Ident {
            name: s.to_string(),
            span: at,
        })
        .collect();
    let found = controller::locate(block, &rest, at, diags)?;
    let path = std::iter::once(controller)
        .chain(like.path.split('.').skip(1))
        .collect::<Vec<_>>()
        .join(".");
    Some(TunedParameter {
        path,
        setting: Varied::Controller(found.setting),
        lower: value,
        upper: value,
        start: value,
        value_span: found.value_span,
        unit: found.unit,
    })
}
