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

// Diagnostics are the cold path and are returned by value throughout the compiler (see
// lower/experiment.rs).
#![allow(clippy::result_large_err)]

use fcl_lang::ast::{
    BinaryOp, DataBlock, Expr, File, FunctionBlock, Ident, Item, Span, UnaryOp, Value,
};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_runtime::control::ControllerSpec;

use super::metric::{Metric, SIGNALS, STATISTICS, Signal, Statistic};
use super::sqp::Settings;
use super::term::{self, Domain, FunctionBlockEdit, Located};
use fcl_compiler::units::{self, Dimension};
use fcl_experiment::Experiment;
use fcl_experiment::block::{Keys, ok};
use fcl_experiment::overrides::{TUNABLES, Tunable};
use fcl_experiment::values::{
    choice, eval, expr_span, ident, list, positive, quantity, value_span, whole_number,
};
use fcl_lang::suggest::closest;

/// Keys and statement keywords of a TUNE block (`""` is a bare-expression statement, the
/// continuation of the TARGET or SUBJECT_TO before it).
const KEYS: &[&str] = &[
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
    let blocks: Vec<&DataBlock> = file
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Data(b) => Some(b),
            _ => None,
        })
        .collect();
    let function_blocks: Vec<&FunctionBlock> = file
        .items
        .iter()
        .filter_map(|i| match i {
            Item::FunctionBlock(b) => Some(b),
            _ => None,
        })
        .collect();
    let file = InFile {
        source,
        blocks: &blocks,
        function_blocks: &function_blocks,
    };
    let mut out = Vec::new();
    for b in blocks
        .iter()
        .filter(|b| b.kind.name.eq_ignore_ascii_case("TUNE"))
    {
        if let Some(t) = lower_one(b, &file, experiments, &mut diags) {
            out.push(t);
        }
    }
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
    source: &'a str,
    blocks: &'a [&'a DataBlock],
    function_blocks: &'a [&'a FunctionBlock],
}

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
        .and_then(|v| resolve_experiment(v, file.blocks, experiments, diags))?;
    let settings = settings(&keys, diags);
    let seeds = match keys.get("SEEDS") {
        None => Some(vec![experiment.settings.seed]),
        Some(v) => {
            let items = list(v);
            let seeds: Vec<u64> = items
                .iter()
                .filter_map(|s| ok(whole_number(s), diags))
                .collect();
            if items.is_empty() {
                diags.push(
                    Diagnostic::error(Code::MissingKey, "`SEEDS` is empty", value_span(v))
                        .with_label("give at least one seed"),
                );
            }
            (seeds.len() == items.len() && !seeds.is_empty()).then_some(seeds)
        }
    };
    let reference = match keys.get("REFERENCE") {
        Some(v) => {
            ok(ident(v), diags).and_then(|n| controller_index(&experiment, n, diags).map(Some))
        }
        None => Some(
            experiment
                .controllers
                .iter()
                .position(|c| matches!(c.value, ControllerSpec::Passive)),
        ),
    };
    let params = parameters(&keys, file, &experiment, diags);
    let mut targets = Vec::new();
    let mut terms: Option<(Vec<Term>, Span)> = None;
    let mut limits = Vec::new();
    let mut uses_passive: Option<Span> = None;
    let mut uses_lq: Option<Span> = None;
    let mut last = "";
    for s in keys.statements() {
        let kw = s.keyword.name.to_ascii_uppercase();
        let kind = if kw.is_empty() { last } else { kw.as_str() };
        match kind {
            "TARGET" => {
                last = "TARGET";
                if let Some(t) = target(&s.args, s.span, diags) {
                    if t.bound.passive != 0.0 {
                        uses_passive.get_or_insert(s.span);
                    }
                    if t.bound.lq != 0.0 {
                        uses_lq.get_or_insert(s.span);
                    }
                    targets.push((t, s.span));
                }
            }
            "SUBJECT_TO" => {
                last = "SUBJECT_TO";
                if let Some((metric, bound, two_sided)) = comparison(&s.args, s.span, diags) {
                    if two_sided {
                        diags.push(
                            Diagnostic::error(
                                Code::TuneBound,
                                "a constraint is an upper limit",
                                s.span,
                            )
                            .with_label("write `metric <= bound`"),
                        );
                        continue;
                    }
                    if bound.passive != 0.0 {
                        uses_passive.get_or_insert(s.span);
                    }
                    if bound.lq != 0.0 {
                        uses_lq.get_or_insert(s.span);
                    }
                    limits.push(Limit { metric, bound });
                }
            }
            "MINIMIZE" => {
                last = "MINIMIZE";
                if let Some((_, first)) = &terms {
                    diags.push(
                        Diagnostic::error(
                            Code::ConflictingKeys,
                            "a TUNE block minimises one sum",
                            s.span,
                        )
                        .with_label("second MINIMIZE")
                        .with_secondary(*first, "first MINIMIZE"),
                    );
                    continue;
                }
                let t = match s.args.as_slice() {
                    [Value::Expr(e)] => ok(sum_terms(e), diags),
                    _ => {
                        diags.push(
                            Diagnostic::error(
                                Code::TypeMismatch,
                                "expected one expression",
                                s.span,
                            )
                            .with_label("write `MINIMIZE RMS(vertical) / PASSIVE + ...;`"),
                        );
                        None
                    }
                };
                if let Some(t) = t {
                    if t.iter().any(|t| t.relative) {
                        uses_passive.get_or_insert(s.span);
                    }
                    terms = Some((t, s.span));
                }
            }
            "" => diags.push(
                Diagnostic::error(
                    Code::UnknownKey,
                    "a bare expression must follow TARGET or SUBJECT_TO",
                    s.span,
                )
                .with_label("start the statement with TARGET, MINIMIZE or SUBJECT_TO"),
            ),
            _ => {}
        }
    }
    let goal = match (targets.is_empty(), terms) {
        (false, Some((_, m))) => {
            diags.push(
                Diagnostic::error(
                    Code::ConflictingKeys,
                    "TARGET and MINIMIZE cannot be combined",
                    m,
                )
                .with_label("MINIMIZE here")
                .with_secondary(targets[0].1, "TARGET here")
                .with_note("targets are met by least squares; a sum is minimised: choose one"),
            );
            None
        }
        (false, None) => Some(Goal::Targets(targets.into_iter().map(|(t, _)| t).collect())),
        (true, Some((t, _))) => Some(Goal::Minimize(t)),
        (true, None) => {
            // An objective statement that failed to lower was reported already.
            let written = keys.statements().iter().any(|s| {
                ["TARGET", "MINIMIZE"]
                    .iter()
                    .any(|k| k.eq_ignore_ascii_case(&s.keyword.name))
            });
            if !written {
                diags.push(missing_statement(
                    b,
                    "no objective",
                    "add `TARGET RMS(vertical) <= 0.7 * PASSIVE;` or `MINIMIZE RMS(vertical) / PASSIVE;`",
                ));
            }
            None
        }
    };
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
    let reference = reference?;
    if let (Some(at), None) = (uses_passive, reference) {
        diags.push(
            Diagnostic::error(
                Code::TuneReference,
                format!(
                    "experiment `{}` has no passive controller to compare with",
                    experiment.name
                ),
                at,
            )
            .with_label("PASSIVE used here")
            .with_note("add a PASSIVE controller to the experiment or set `REFERENCE := name;`"),
        );
    }
    if diags[before..].iter().any(Diagnostic::is_error) {
        return None;
    }
    let (controller, error_sign, parameters, function_block) = params?;
    if reference == Some(controller) {
        diags.push(
            Diagnostic::error(
                Code::TuneReference,
                "the reference is the tuned controller",
                keys.get("REFERENCE").map_or(b.name.span, value_span),
            )
            .with_label("the tuned controller")
            .with_note("PASSIVE must name a controller the tuner does not change"),
        );
        return None;
    }
    if let (Some(edit), Some(r)) = (&function_block, reference)
        && let Some(used) = controller_block(file.blocks, &experiment.controllers[r].name)
            .and_then(term::used_block)
            .filter(|u| u.name == edit.block)
    {
        diags.push(
            Diagnostic::error(
                Code::TuneReference,
                format!(
                    "the reference `{}` uses FUNCTION_BLOCK `{}`, whose numbers are tuned",
                    experiment.controllers[r].name, edit.block
                ),
                keys.get("REFERENCE").map_or(b.name.span, value_span),
            )
            .with_label("the reference")
            .with_secondary(used.span, "uses the tuned function block")
            .with_note("PASSIVE would change with the tuned numbers: compare with a controller that does not use it"),
        );
        return None;
    }
    Some(TuneSpec {
        name: b.name.name.clone(),
        experiment,
        controller,
        reference,
        error_sign,
        seeds: seeds?,
        parameters,
        function_block,
        goal: goal?,
        constraints: limits,
        settings: settings?,
        lq_force_rms,
    })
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

fn resolve_experiment(
    v: &Value,
    blocks: &[&DataBlock],
    experiments: &[Experiment],
    diags: &mut Vec<Diagnostic>,
) -> Option<Experiment> {
    let name = ok(ident(v), diags)?;
    if let Some(e) = experiments.iter().find(|e| e.name == name.name) {
        return Some(e.clone());
    }
    if let Some(b) = blocks.iter().find(|b| b.name.name == name.name) {
        diags.push(
            Diagnostic::error(
                Code::WrongKind,
                format!("`{}` is a {}, not an EXPERIMENT", name.name, b.kind.name),
                name.span,
            )
            .with_label("expected an EXPERIMENT")
            .with_secondary(b.name.span, format!("`{}` is defined here", name.name)),
        );
        return None;
    }
    let d = Diagnostic::error(
        Code::UnresolvedName,
        format!("no EXPERIMENT named `{}`", name.name),
        name.span,
    )
    .with_label("no such EXPERIMENT");
    diags.push(
        match closest(&name.name, experiments.iter().map(|e| e.name.as_str())) {
            Some(s) => d.with_note(format!("did you mean `{s}`?")),
            None => d,
        },
    );
    None
}

fn controller_index(e: &Experiment, name: &Ident, diags: &mut Vec<Diagnostic>) -> Option<usize> {
    if let Some(i) = e.controllers.iter().position(|c| c.name == name.name) {
        return Some(i);
    }
    let d = Diagnostic::error(
        Code::UnresolvedName,
        format!("experiment `{}` runs no controller `{}`", e.name, name.name),
        name.span,
    )
    .with_label("not in the experiment's CONTROLLERS");
    diags.push(
        match closest(&name.name, e.controllers.iter().map(|c| c.name.as_str())) {
            Some(s) => d.with_note(format!("did you mean `{s}`?")),
            None => d.with_note("add it to the experiment's CONTROLLERS"),
        },
    );
    None
}

fn settings(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> Option<Settings> {
    let mut s = Settings::default();
    let before = diags.len();
    if let Some(v) = keys.get("MAX_ITERATIONS")
        && let Some(n) = ok(whole_number(v), diags)
    {
        s.max_iterations = n as usize;
    }
    let mut real = |key: &str, slot: &mut f64, max: f64| {
        if let Some(v) = keys.get(key)
            && let Some(x) = ok(positive(v, Dimension::NONE), diags)
        {
            if x > max {
                diags.push(
                    Diagnostic::error(
                        Code::OutOfRange,
                        format!("`{key}` must be at most {max}"),
                        value_span(v),
                    )
                    .with_label("in scaled units: the bounds map to [0, 1]"),
                );
            } else {
                *slot = x;
            }
        }
    };
    real("STEP_TOLERANCE", &mut s.step_tolerance, 1.0);
    real("OBJECTIVE_TOLERANCE", &mut s.objective_tolerance, 1.0);
    real("KKT_TOLERANCE", &mut s.kkt_tolerance, f64::INFINITY);
    real("CONSTRAINT_TOLERANCE", &mut s.constraint_tolerance, 1.0);
    real("TRUST_RADIUS", &mut s.trust_radius, 1.0);
    real("FD_STEP", &mut s.fd_step, 0.25);
    if let Some(v) = keys.get("DIFFERENCES")
        && let Some(i) = ok(ident(v), diags).and_then(|n| {
            ok(
                choice(n, "difference scheme", &["CENTRAL", "FORWARD"]),
                diags,
            )
        })
    {
        s.central = i == 0;
    }
    (diags.len() == before).then_some(s)
}

/// The tuned controller's index, its error sign, the parameters and the function-block
/// edit, if any number of a function block is varied.
type Parameters = (usize, f64, Vec<TunedParameter>, Option<FunctionBlockEdit>);

/// The CONTROLLER block called `name` in this file.
fn controller_block<'a>(blocks: &[&'a DataBlock], name: &str) -> Option<&'a DataBlock> {
    blocks
        .iter()
        .copied()
        .find(|b| b.kind.name.eq_ignore_ascii_case("CONTROLLER") && b.name.name == name)
}

/// The VARY statements: the tuned controller's index, its error sign, the parameters and
/// the function-block edit.
fn parameters(
    keys: &Keys<'_>,
    file: &InFile<'_>,
    experiment: &Experiment,
    diags: &mut Vec<Diagnostic>,
) -> Option<Parameters> {
    let blocks = file.blocks;
    let before = diags.len();
    let mut out: Vec<(TunedParameter, Span)> = Vec::new();
    // Function-block numbers: where each is, and the spans of its VARY path and range.
    let mut located: Vec<(Located, Span, Span)> = Vec::new();
    let mut tuned: Option<(usize, Span, f64)> = None;
    let varies: Vec<_> = keys
        .statements()
        .iter()
        .filter(|s| s.keyword.name.eq_ignore_ascii_case("VARY"))
        .collect();
    if varies.is_empty() {
        diags.push(missing_statement(
            keys.block(),
            "nothing to vary",
            "add `VARY controller.KEY IN (low .. high);`",
        ));
        return None;
    }
    let controller_names: Vec<&str> = blocks
        .iter()
        .filter(|b| b.kind.name.eq_ignore_ascii_case("CONTROLLER"))
        .map(|b| b.name.name.as_str())
        .collect();
    for s in varies {
        let Some(Value::Expr(Expr::Path(path))) = s.args.first() else {
            diags.push(
                Diagnostic::error(Code::TypeMismatch, "expected a setting path", s.span)
                    .with_label("write `VARY controller.KEY FROM start IN (lo .. hi);`"),
            );
            continue;
        };
        let segs = &path.segments;
        let (setting, at, unit, current, dim) = if segs.len() == 4 {
            let Some(l) = term::locate(file.function_blocks, &controller_names, path, diags) else {
                continue;
            };
            let (at, current) = (l.span, l.value);
            located.push((l, path.span, path.span));
            (
                Varied::FunctionBlock(located.len() - 1),
                at,
                None,
                current,
                Dimension::NONE,
            )
        } else if (2..=3).contains(&segs.len()) {
            let Some(index) = controller_index(experiment, &segs[0], diags) else {
                continue;
            };
            let Some(block) = controller_block(blocks, &segs[0].name) else {
                diags.push(
                    Diagnostic::error(
                        Code::TuneParameter,
                        format!("CONTROLLER `{}` is not defined in this file", segs[0].name),
                        segs[0].span,
                    )
                    .with_label("imported controller")
                    .with_note(
                        "the tuned values are written into this file: define the controller here (under a new name)",
                    ),
                );
                continue;
            };
            let sign = error_sign(block);
            match tuned {
                Some((i, first, _)) if i != index => {
                    diags.push(
                        Diagnostic::error(
                            Code::TuneParameter,
                            "a TUNE block tunes one controller",
                            segs[0].span,
                        )
                        .with_label("another controller")
                        .with_secondary(first, "the tuned controller"),
                    );
                    continue;
                }
                None => tuned = Some((index, segs[0].span, sign)),
                _ => {}
            }
            let Some((setting, at, unit, current)) = locate(block, &segs[1..], path.span, diags)
            else {
                continue;
            };
            (
                Varied::Controller(setting),
                at,
                unit,
                current,
                setting.dimension(),
            )
        } else {
            diags.push(
                Diagnostic::error(
                    Code::TuneParameter,
                    "expected `controller.KEY`, `controller.KEY.TAG` or `block.variable.TERM.Pn`",
                    path.span,
                )
                .with_label("not a controller setting or function-block number"),
            );
            continue;
        };
        let (mut start, mut range) = (Some(current), None);
        let mut args = s.args[1..].iter();
        while let Some(a) = args.next() {
            match a {
                Value::Expr(Expr::Path(p))
                    if p.segments.len() == 1 && p.segments[0].name.eq_ignore_ascii_case("FROM") =>
                {
                    start = args.next().and_then(|v| ok(quantity(v, dim), diags));
                }
                Value::Expr(Expr::Path(p))
                    if p.segments.len() == 1 && p.segments[0].name.eq_ignore_ascii_case("IN") =>
                {
                    range = match args.next() {
                        Some(Value::Range { lo, hi, span }) => {
                            let lo = ok(quantity(&Value::Expr(lo.clone()), dim), diags);
                            let hi = ok(quantity(&Value::Expr(hi.clone()), dim), diags);
                            match (lo, hi) {
                                (Some(l), Some(h)) if l < h => Some((l, h, *span)),
                                (Some(_), Some(_)) => {
                                    diags.push(
                                        Diagnostic::error(
                                            Code::OutOfRange,
                                            "empty or reversed bounds",
                                            *span,
                                        )
                                        .with_label("expected `(low .. high)` with low < high"),
                                    );
                                    None
                                }
                                _ => None,
                            }
                        }
                        other => {
                            diags.push(
                                Diagnostic::error(
                                    Code::TypeMismatch,
                                    "expected a range after IN",
                                    other.map_or(s.span, value_span),
                                )
                                .with_label("expected `(low .. high)`"),
                            );
                            None
                        }
                    };
                }
                other => {
                    diags.push(
                        Diagnostic::error(
                            Code::UnexpectedArgument,
                            "unexpected argument",
                            value_span(other),
                        )
                        .with_label("expected `FROM value` or `IN (low .. high)`"),
                    );
                }
            }
        }
        let Some((lower, upper, range_span)) = range else {
            if !diags[before..].iter().any(Diagnostic::is_error) {
                diags.push(
                    Diagnostic::error(
                        Code::MissingKey,
                        format!("`{}` has no bounds", path_text(path)),
                        s.span,
                    )
                    .with_label("add `IN (low .. high)`"),
                );
            }
            continue;
        };
        let Some(start) = start else { continue };
        if !(lower..=upper).contains(&start) {
            diags.push(
                Diagnostic::error(
                    Code::OutOfRange,
                    format!("start value {start} lies outside the bounds"),
                    range_span,
                )
                .with_label(format!("does not contain {start}")),
            );
            continue;
        }
        if setting == Varied::Controller(Tunable::Kd) && lower < 0.0 {
            diags.push(
                Diagnostic::error(Code::OutOfRange, "KD must not be negative", range_span)
                    .with_label("a negative KD can make the corner loop singular"),
            );
            continue;
        }
        if let Varied::FunctionBlock(k) = setting {
            located[k].2 = range_span;
        }
        let text = path_text(path);
        if let Some((_, first)) = out.iter().find(|(p, _)| p.value_span == at) {
            diags.push(
                Diagnostic::error(
                    Code::DuplicateKey,
                    format!("`{text}` is varied twice"),
                    path.span,
                )
                .with_label("varied again here")
                .with_secondary(*first, "first varied here"),
            );
            continue;
        }
        out.push((
            TunedParameter {
                path: text,
                setting,
                lower,
                upper,
                start,
                value_span: at,
                unit,
            },
            path.span,
        ));
    }
    if diags[before..].iter().any(Diagnostic::is_error) {
        return None;
    }
    let params: Vec<TunedParameter> = out.into_iter().map(|(p, _)| p).collect();
    if located.is_empty() {
        let (index, _, sign) = tuned?;
        return Some((index, sign, params, None));
    }
    let (index, sign, edit) =
        function_block_edit(file, experiment, &params, &located, tuned, diags)?;
    Some((index, sign, params, Some(edit)))
}

/// Checks the varied function-block numbers against their neighbours and domains, finds
/// the controller that runs the block (the one whose settings are varied, or the only
/// one of the experiment that uses it) and builds the edit.
fn function_block_edit(
    file: &InFile<'_>,
    experiment: &Experiment,
    params: &[TunedParameter],
    located: &[(Located, Span, Span)],
    tuned: Option<(usize, Span, f64)>,
    diags: &mut Vec<Diagnostic>,
) -> Option<(usize, f64, FunctionBlockEdit)> {
    let before = diags.len();
    let fb_params: Vec<&TunedParameter> = params
        .iter()
        .filter(|p| matches!(p.setting, Varied::FunctionBlock(_)))
        .collect();
    let (first, first_span, _) = &located[0];
    for (l, path_span, _) in &located[1..] {
        if l.block != first.block {
            diags.push(
                Diagnostic::error(
                    Code::TuneParameter,
                    "a TUNE block tunes one controller and its one function block",
                    *path_span,
                )
                .with_label(format!("a number of `{}`", l.block))
                .with_secondary(*first_span, format!("a number of `{}`", first.block)),
            );
        }
    }
    for ((l, _, range_span), p) in located.iter().zip(&fb_params) {
        let varied = |span: Span| located.iter().any(|(o, _, _)| o.span == span);
        let fail = |message: String, label: String| {
            Diagnostic::error(Code::OutOfRange, message, *range_span).with_label(label)
        };
        match l.domain {
            Domain::Positive if p.lower <= 0.0 => diags.push(
                fail(
                    format!("`{}` is a width: its lower bound must be positive", p.path),
                    format!("{} is not positive", p.lower),
                )
                .with_note("a width or standard deviation of zero or less has no shape"),
            ),
            Domain::Degree if p.lower < 0.0 || p.upper > 1.0 => diags.push(fail(
                format!(
                    "`{}` is a membership degree: its bounds must lie in [0, 1]",
                    p.path
                ),
                "outside [0, 1]".into(),
            )),
            _ => {}
        }
        if let Some(n) = l.before.as_ref().filter(|n| !varied(n.span))
            && (p.lower < n.value || (l.strict && p.lower == n.value))
        {
            diags.push(
                fail(
                    format!(
                        "the lower bound {} of `{}` is below `{}` = {}",
                        p.lower, p.path, n.path, n.value
                    ),
                    "reaches below its neighbour".into(),
                )
                .with_secondary(n.span, format!("`{}`", n.path))
                .with_note(format!(
                    "{}: raise the lower bound, or vary `{}` too",
                    l.order_note, n.path
                )),
            );
        }
        if let Some(n) = l.after.as_ref().filter(|n| !varied(n.span))
            && (p.upper > n.value || (l.strict && p.upper == n.value))
        {
            diags.push(
                fail(
                    format!(
                        "the upper bound {} of `{}` is above `{}` = {}",
                        p.upper, p.path, n.path, n.value
                    ),
                    "reaches above its neighbour".into(),
                )
                .with_secondary(n.span, format!("`{}`", n.path))
                .with_note(format!(
                    "{}: lower the upper bound, or vary `{}` too",
                    l.order_note, n.path
                )),
            );
        }
    }
    if diags.len() > before {
        return None;
    }
    let block_name = first.block.as_str();
    let uses = |name: &str| {
        controller_block(file.blocks, name)
            .and_then(term::used_block)
            .is_some_and(|u| u.name == block_name)
    };
    let (index, sign) = match tuned {
        Some((index, at, sign)) => {
            let name = &experiment.controllers[index].name;
            if !uses(name) {
                diags.push(
                    Diagnostic::error(
                        Code::TuneParameter,
                        format!("controller `{name}` does not use FUNCTION_BLOCK `{block_name}`"),
                        *first_span,
                    )
                    .with_label("a number of another function block")
                    .with_secondary(at, "the tuned controller")
                    .with_note("a TUNE block tunes one controller and the function block it uses"),
                );
                return None;
            }
            (index, sign)
        }
        None => {
            let users: Vec<usize> = (0..experiment.controllers.len())
                .filter(|&i| uses(&experiment.controllers[i].name))
                .collect();
            match users.as_slice() {
                [one] => {
                    let block = controller_block(file.blocks, &experiment.controllers[*one].name)?;
                    (*one, error_sign(block))
                }
                [] => {
                    diags.push(
                        Diagnostic::error(
                            Code::TuneParameter,
                            format!(
                                "no controller of experiment `{}` uses FUNCTION_BLOCK `{block_name}`",
                                experiment.name
                            ),
                            *first_span,
                        )
                        .with_label("nothing would change")
                        .with_note(
                            "add a controller defined in this file with `FUZZY USING` or `FUZZY_PID USING` it to the experiment's CONTROLLERS",
                        ),
                    );
                    return None;
                }
                [a, b, ..] => {
                    diags.push(
                        Diagnostic::error(
                            Code::TuneParameter,
                            format!(
                                "controllers `{}` and `{}` both use FUNCTION_BLOCK `{block_name}`",
                                experiment.controllers[*a].name, experiment.controllers[*b].name
                            ),
                            *first_span,
                        )
                        .with_label("which controller is tuned?")
                        .with_note(
                            "a TUNE block tunes one controller: vary one of its settings too, or run only one of them in the experiment",
                        ),
                    );
                    return None;
                }
            }
        }
    };
    let fb = file
        .function_blocks
        .iter()
        .find(|b| b.name.as_ref().is_some_and(|n| n.name == block_name))?;
    let controller = controller_block(file.blocks, &experiment.controllers[index].name)?;
    let literals: Vec<Located> = located.iter().map(|(l, _, _)| l.clone()).collect();
    let paths: Vec<String> = fb_params.iter().map(|p| p.path.clone()).collect();
    Some((
        index,
        sign,
        term::edit(file.source, fb, &literals, &paths, controller),
    ))
}

fn path_text(p: &fcl_lang::ast::Path) -> String {
    p.segments
        .iter()
        .map(|s| s.name.as_str())
        .collect::<Vec<_>>()
        .join(".")
}

/// The controller block's `ERROR` sign, as lowering reads it.
fn error_sign(block: &DataBlock) -> f64 {
    let measured = block.items.iter().any(|i| match i {
        fcl_lang::ast::DataItem::Setting(s) => {
            s.key.segments.len() == 1
                && s.key.segments[0].name.eq_ignore_ascii_case("ERROR")
                && matches!(&s.value, Value::Expr(Expr::Path(p)) if p.segments.len() == 1
                    && p.segments[0].name.eq_ignore_ascii_case("MEASURED_MINUS_SETPOINT"))
        }
        _ => false,
    });
    if measured { 1.0 } else { -1.0 }
}

/// A setting found in a CONTROLLER block: which, its value's span, its unit (span and SI
/// factor), and its current value.
type Found = (Tunable, Span, Option<(Span, f64)>, f64);

/// Finds `KEY[.TAG]` in a CONTROLLER block: the setting, the value's span, its unit, and
/// its current value.
fn locate(
    block: &DataBlock,
    rest: &[Ident],
    span: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<Found> {
    let key = &rest[0];
    let tag = rest.get(1);
    let found = TUNABLES.iter().find(|(_, k, t)| {
        k.eq_ignore_ascii_case(&key.name)
            && match (t, tag) {
                (Some(t), Some(g)) => t.eq_ignore_ascii_case(&g.name),
                (None, None) => true,
                _ => false,
            }
    });
    let Some(&(setting, k, t)) = found else {
        let names: Vec<String> = TUNABLES
            .iter()
            .map(|(_, k, t)| t.map_or_else(|| k.to_string(), |t| format!("{k}.{t}")))
            .collect();
        let written = rest
            .iter()
            .map(|s| s.name.as_str())
            .collect::<Vec<_>>()
            .join(".");
        let d = Diagnostic::error(
            Code::TuneParameter,
            format!("`{written}` is not a tunable setting"),
            span,
        )
        .with_label("not a numeric controller setting");
        diags.push(match closest(&written, names.iter().map(String::as_str)) {
            Some(s) => d.with_note(format!("did you mean `{s}`?")),
            None => d.with_note(format!("tunable settings: {}", names.join(", "))),
        });
        return None;
    };
    let setting_item = block.items.iter().find_map(|i| match i {
        fcl_lang::ast::DataItem::Setting(s)
            if s.key.segments.len() == 1 && s.key.segments[0].name.eq_ignore_ascii_case(k) =>
        {
            Some(s)
        }
        _ => None,
    });
    let Some(setting_item) = setting_item else {
        diags.push(
            Diagnostic::error(
                Code::TuneParameter,
                format!("CONTROLLER `{}` does not set `{k}`", block.name.name),
                span,
            )
            .with_label("nothing to tune here")
            .with_secondary(block.name.span, "the controller")
            .with_note(
                "only settings written in the CONTROLLER block (and used by its law) can be tuned",
            ),
        );
        return None;
    };
    let value = match t {
        None => &setting_item.value,
        Some(t) => {
            let inner = list(&setting_item.value).iter().find_map(|v| match v {
                Value::Tagged { tag, value, .. } if tag.name.eq_ignore_ascii_case(t) => {
                    Some(&**value)
                }
                _ => None,
            });
            let Some(inner) = inner else {
                diags.push(
                    Diagnostic::error(Code::TuneParameter, format!("`{k}` has no `{t}`"), span)
                        .with_label("nothing to tune here")
                        .with_secondary(value_span(&setting_item.value), "the setting"),
                );
                return None;
            };
            inner
        }
    };
    let current = ok(quantity(value, setting.dimension()), diags)?;
    let unit = match value {
        Value::Expr(Expr::Number { unit: Some(u), .. }) => {
            units::to_si(u).ok().map(|(s, _)| (u.span, s.apply(1.0)))
        }
        _ => None,
    };
    Some((setting, value_span(value), unit, current))
}

/// A metric call `RMS(vertical)`.
fn metric(e: &Expr) -> Result<Metric, Diagnostic> {
    let Expr::Call { name, args, span } = e else {
        return Err(
            Diagnostic::error(Code::TuneMetric, "expected a metric", expr_span(e))
                .with_label("expected `RMS(signal)`, `PEAK(signal)` or `RATIO(tyre_load)`"),
        );
    };
    let statistic = choice(name, "statistic", STATISTICS).map_err(|d| Diagnostic {
        code: Code::TuneMetric,
        ..d
    })?;
    let signal = match args.as_slice() {
        [Expr::Path(p)] if p.segments.len() == 1 => choice(&p.segments[0], "signal", SIGNALS)
            .map_err(|d| Diagnostic {
                code: Code::TuneMetric,
                ..d
            })?,
        _ => {
            return Err(
                Diagnostic::error(Code::TuneMetric, "expected one signal name", *span)
                    .with_label(format!("signals: {}", SIGNALS.join(", "))),
            );
        }
    };
    Metric::new(statistic, signal)
        .map_err(|why| Diagnostic::error(Code::TuneMetric, why, *span).with_label("no such metric"))
}

/// `metric <= bound` or `metric == bound`: the metric, the bound, and whether two-sided.
fn comparison(
    args: &[Value],
    span: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<(Metric, Bound, bool)> {
    let Some(Value::Expr(Expr::Binary {
        op,
        lhs,
        rhs,
        span: cmp,
    })) = args.first()
    else {
        diags.push(
            Diagnostic::error(Code::TypeMismatch, "expected a comparison", span)
                .with_label("write `RMS(signal) <= bound`"),
        );
        return None;
    };
    let two_sided = match op {
        BinaryOp::Le | BinaryOp::Lt => false,
        BinaryOp::Eq => true,
        _ => {
            diags.push(
                Diagnostic::error(Code::TuneBound, "expected `<=` or `==`", *cmp).with_label(
                    "targets and constraints are upper bounds (`<=`) or equalities (`==`)",
                ),
            );
            return None;
        }
    };
    let m = ok(metric(lhs), diags)?;
    let b = ok(bound(rhs, m.dimension()), diags)?;
    if b.lq != 0.0 && (m.statistic != Statistic::Rms || m.signal != Signal::Vertical) {
        diags.push(
            Diagnostic::error(
                Code::TuneBound,
                "LQ is defined for RMS(vertical) only",
                expr_span(rhs),
            )
            .with_label("LQ used here")
            .with_note("LQ is the equal-constraints LQ optimum of the body vertical RMS"),
        );
        return None;
    }
    Some((m, b, two_sided))
}

/// `TARGET metric <= bound [WEIGHT w];`
fn target(args: &[Value], span: Span, diags: &mut Vec<Diagnostic>) -> Option<Target> {
    let (metric, bound, two_sided) = comparison(args, span, diags)?;
    let weight = match &args[1..] {
        [] => 1.0,
        [Value::Expr(Expr::Path(p)), w]
            if p.segments.len() == 1 && p.segments[0].name.eq_ignore_ascii_case("WEIGHT") =>
        {
            ok(positive(w, Dimension::NONE), diags)?
        }
        [other, ..] => {
            diags.push(
                Diagnostic::error(
                    Code::UnexpectedArgument,
                    "unexpected argument",
                    value_span(other),
                )
                .with_label("expected `WEIGHT w` or the end of the target"),
            );
            return None;
        }
    };
    Some(Target {
        metric,
        bound,
        two_sided,
        weight,
    })
}

/// A bound: constants (in the metric's unit, or bare SI), `PASSIVE`, `+ - *` and `/` by a
/// number.
fn bound(e: &Expr, dim: Dimension) -> Result<Bound, Diagnostic> {
    if !mentions_symbol(e) {
        let q = eval(e).map_err(|d| weight_hint(d, e))?;
        if q.dim != dim && q.dim != Dimension::NONE {
            return Err(Diagnostic::error(
                Code::WrongUnit,
                format!("expected a bound in {dim}, found {}", q.dim),
                q.span,
            )
            .with_label(format!("expected {dim}")));
        }
        if !q.value.is_finite() {
            return Err(
                Diagnostic::error(Code::InvalidNumber, "value must be finite", q.span)
                    .with_label("NaN and infinity are not allowed here"),
            );
        }
        return Ok(Bound {
            constant: q.value,
            passive: 0.0,
            lq: 0.0,
        });
    }
    let number = |x: &Expr| -> Result<f64, Diagnostic> {
        let q = eval(x)?;
        if q.dim != Dimension::NONE {
            return Err(
                Diagnostic::error(Code::WrongUnit, "expected a plain number", q.span)
                    .with_label("a factor on PASSIVE or LQ has no unit"),
            );
        }
        Ok(q.value)
    };
    match e {
        Expr::Path(p) if symbol(p) == Some("PASSIVE") => Ok(Bound {
            constant: 0.0,
            passive: 1.0,
            lq: 0.0,
        }),
        Expr::Path(p) if symbol(p) == Some("LQ") => Ok(Bound {
            constant: 0.0,
            passive: 0.0,
            lq: 1.0,
        }),
        Expr::Unary {
            op: UnaryOp::Neg,
            expr,
            ..
        } => {
            let b = bound(expr, dim)?;
            Ok(scale(b, -1.0))
        }
        Expr::Unary {
            op: UnaryOp::Plus,
            expr,
            ..
        } => bound(expr, dim),
        Expr::Binary { op, lhs, rhs, span } => match op {
            BinaryOp::Add | BinaryOp::Sub => {
                let (a, b) = (bound(lhs, dim)?, bound(rhs, dim)?);
                let s = if *op == BinaryOp::Add { 1.0 } else { -1.0 };
                Ok(Bound {
                    constant: a.constant + s * b.constant,
                    passive: a.passive + s * b.passive,
                    lq: a.lq + s * b.lq,
                })
            }
            BinaryOp::Mul if !mentions_symbol(lhs) => Ok(scale(bound(rhs, dim)?, number(lhs)?)),
            BinaryOp::Mul if !mentions_symbol(rhs) => Ok(scale(bound(lhs, dim)?, number(rhs)?)),
            BinaryOp::Div if !mentions_symbol(rhs) => {
                Ok(scale(bound(lhs, dim)?, 1.0 / number(rhs)?))
            }
            _ => Err(Diagnostic::error(
                Code::TuneBound,
                "a bound must be linear in PASSIVE and LQ",
                *span,
            )
            .with_label("expected sums of numbers, `c * PASSIVE` and `c * LQ`")),
        },
        other => Err(unknown_in_bound(other)),
    }
}

fn scale(b: Bound, k: f64) -> Bound {
    Bound {
        constant: k * b.constant,
        passive: k * b.passive,
        lq: k * b.lq,
    }
}

/// `PASSIVE` or `LQ` (case-insensitive), the two symbols a bound may use.
fn symbol(p: &fcl_lang::ast::Path) -> Option<&'static str> {
    match p.segments.as_slice() {
        [one] => ["PASSIVE", "LQ"]
            .into_iter()
            .find(|s| s.eq_ignore_ascii_case(&one.name)),
        _ => None,
    }
}

fn mentions_symbol(e: &Expr) -> bool {
    match e {
        Expr::Path(p) => symbol(p).is_some(),
        Expr::Unary { expr, .. } => mentions_symbol(expr),
        Expr::Binary { lhs, rhs, .. } => mentions_symbol(lhs) || mentions_symbol(rhs),
        Expr::Number { .. } | Expr::Call { .. } => false,
    }
}

fn unknown_in_bound(e: &Expr) -> Diagnostic {
    let d = Diagnostic::error(
        Code::TuneBound,
        "expected a number, PASSIVE or LQ",
        expr_span(e),
    )
    .with_label("not allowed in a bound");
    match e {
        Expr::Path(p) => match closest(&path_text(p), ["PASSIVE", "LQ"]) {
            Some(s) => d.with_note(format!("did you mean `{s}`?")),
            None => d,
        },
        _ => d,
    }
}

/// A bound written `0.8 WEIGHT 2` reads `WEIGHT` as the unit of 0.8: say so.
fn weight_hint(d: Diagnostic, e: &Expr) -> Diagnostic {
    let weight_unit = matches!(e, Expr::Number { unit: Some(u), .. }
        if u.factors.iter().any(|f| f.symbol.eq_ignore_ascii_case("WEIGHT")));
    let d = if d.code == Code::TypeMismatch {
        unknown_in_bound(e)
    } else {
        d
    };
    if weight_unit {
        d.with_note("a number reads the word after it as its unit: write the bound's unit (`0.8 m/s^2 WEIGHT 2`)")
    } else {
        d
    }
}

/// The terms of a weighted sum: `RMS(vertical) / PASSIVE + 0.5 * RMS(pitch) / PASSIVE`.
fn sum_terms(e: &Expr) -> Result<Vec<Term>, Diagnostic> {
    let constant = |x: &Expr| -> Result<f64, Diagnostic> { eval(x).map(|q| q.value) };
    let scaled = |terms: Vec<Term>, k: f64| -> Vec<Term> {
        terms
            .into_iter()
            .map(|t| Term {
                coefficient: k * t.coefficient,
                ..t
            })
            .collect()
    };
    let has_metric = |x: &Expr| eval(x).is_err() && !matches!(x, Expr::Path(_));
    match e {
        Expr::Call { .. } => Ok(vec![Term {
            coefficient: 1.0,
            metric: metric(e)?,
            relative: false,
        }]),
        Expr::Unary {
            op: UnaryOp::Neg,
            expr,
            ..
        } => Ok(scaled(sum_terms(expr)?, -1.0)),
        Expr::Unary {
            op: UnaryOp::Plus,
            expr,
            ..
        } => sum_terms(expr),
        Expr::Binary { op, lhs, rhs, span } => match op {
            BinaryOp::Add => Ok([sum_terms(lhs)?, sum_terms(rhs)?].concat()),
            BinaryOp::Sub => Ok([sum_terms(lhs)?, scaled(sum_terms(rhs)?, -1.0)].concat()),
            BinaryOp::Mul if !has_metric(lhs) => Ok(scaled(sum_terms(rhs)?, constant(lhs)?)),
            BinaryOp::Mul if !has_metric(rhs) => Ok(scaled(sum_terms(lhs)?, constant(rhs)?)),
            BinaryOp::Div if matches!(&**rhs, Expr::Path(p) if symbol(p) == Some("PASSIVE")) => {
                let terms = sum_terms(lhs)?;
                if terms.iter().any(|t| t.relative) {
                    return Err(Diagnostic::error(
                        Code::TuneBound,
                        "divided by PASSIVE twice",
                        *span,
                    )
                    .with_label("each metric is divided by PASSIVE at most once"));
                }
                Ok(terms
                    .into_iter()
                    .map(|t| Term {
                        relative: true,
                        ..t
                    })
                    .collect())
            }
            BinaryOp::Div if !has_metric(rhs) => Ok(scaled(sum_terms(lhs)?, 1.0 / constant(rhs)?)),
            _ => Err(Diagnostic::error(
                Code::TuneBound,
                "a sum to minimise must be linear in the metrics",
                *span,
            )
            .with_label("expected `w * METRIC`, `METRIC / PASSIVE` and sums of them")),
        },
        _ => Err(
            Diagnostic::error(Code::TuneMetric, "expected a metric", expr_span(e))
                .with_label("expected `RMS(signal)`, `PEAK(signal)` or `RATIO(tyre_load)`"),
        ),
    }
}
