//! `SIMULATION name ... END_SIMULATION` (or the same keys inline in an EXPERIMENT) →
//! [`SimSettings`]. Keys not given keep [`SimSettings::default`]'s values (0.5 ms plant
//! step, 1 kHz control, 5 s discarded, seed 2018, exact ZOH), except `DURATION`, which
//! every experiment must state.

use fcl_lang::ast::{Span, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_runtime::sim::{Integrator, SimSettings};

use super::block::{Keys, ok};
use super::values::{choice, ident, non_negative, positive, whole_number};
use fcl_compiler::units::Dimension;

/// The keys that describe a run, in a SIMULATION block or inline in an EXPERIMENT.
pub const KEYS: &[&str] = &[
    "DURATION",
    "STEP",
    "CONTROL_RATE",
    "CONTROL_STEP",
    "DISCARD",
    "SEED",
    "INTEGRATOR",
];

/// The control period when neither `CONTROL_RATE` nor `CONTROL_STEP` is given (s): the
/// paper's controllers are continuous-time, and 1 kHz is a typical actuator update rate.
pub const DEFAULT_CONTROL_PERIOD: f64 = 1e-3;

/// Reads the run settings from `keys`; `DURATION` is required, the rest have defaults.
/// `at` is where a missing `DURATION` is reported.
pub fn lower(keys: &Keys<'_>, at: Span, diags: &mut Vec<Diagnostic>) -> Option<SimSettings> {
    let before = diags.len();
    let defaults = SimSettings::default();
    let duration = duration(keys, at, diags);
    let step = keys.get("STEP").map_or(Some(defaults.step), |v| {
        ok(positive(v, Dimension::TIME), diags)
    });
    let control_step = control_period(keys, step, diags);
    let discard = keys.get("DISCARD").map_or(Some(defaults.discard), |v| {
        ok(non_negative(v, Dimension::TIME), diags)
    });
    let seed = keys
        .get("SEED")
        .map_or(Some(defaults.seed), |v| ok(whole_number(v), diags));
    let integrator = match keys.get("INTEGRATOR") {
        None => Some(defaults.integrator),
        Some(v) => ok(ident(v), diags)
            .and_then(|n| ok(choice(n, "integrator", &["ZOH", "RK4"]), diags))
            .map(|i| [Integrator::ExactZoh, Integrator::Rk4][i]),
    };
    if diags[before..].iter().any(Diagnostic::is_error) {
        return None;
    }
    let settings = SimSettings {
        duration: duration?,
        step: step?,
        control_period: control_step?,
        discard: discard?,
        seed: seed?,
        integrator: integrator?,
        ..defaults
    };
    consistent(&settings, keys, at, diags).then_some(settings)
}

/// `DURATION`, which every run states: `None` (with an error at `at`) when it is missing
/// or not a positive time.
fn duration(keys: &Keys<'_>, at: Span, diags: &mut Vec<Diagnostic>) -> Option<f64> {
    match keys.get("DURATION") {
        Some(v) => ok(positive(v, Dimension::TIME), diags),
        None => {
            diags.push(
                Diagnostic::error(
                    Code::MissingKey,
                    format!(
                        "{} `{}` has no `DURATION`",
                        keys.block().kind.name,
                        keys.block().name.name
                    ),
                    at,
                )
                .with_label("`DURATION` (simulated time) is required here")
                .with_note("add `DURATION := 60 s;` or name a SIMULATION block"),
            );
            None
        }
    }
}

/// The control period from `CONTROL_RATE` or `CONTROL_STEP` (not both), else the whole
/// number of plant steps `step` nearest [`DEFAULT_CONTROL_PERIOD`] (at least one).
fn control_period(keys: &Keys<'_>, step: Option<f64>, diags: &mut Vec<Diagnostic>) -> Option<f64> {
    match (keys.setting("CONTROL_RATE"), keys.setting("CONTROL_STEP")) {
        (Some(rate), Some(period)) => {
            diags.push(
                Diagnostic::error(
                    Code::ConflictingKeys,
                    "give either `CONTROL_RATE` or `CONTROL_STEP`",
                    period.key.span,
                )
                .with_label("the control period is already set")
                .with_secondary(rate.key.span, "by the control rate here"),
            );
            None
        }
        (Some(rate), None) => {
            ok(positive(&rate.value, Dimension::FREQUENCY), diags).map(|hz| 1.0 / hz)
        }
        (None, Some(period)) => ok(positive(&period.value, Dimension::TIME), diags),
        (None, None) => step.map(|h| h * (DEFAULT_CONTROL_PERIOD / h).round().max(1.0)),
    }
}

/// Whether the settings fit together: the control period a whole multiple of the plant
/// step, the discarded transient shorter than the run, the step no longer than the run.
/// The first misfit is an error at its key (at `at` when the key was not given).
fn consistent(
    settings: &SimSettings,
    keys: &Keys<'_>,
    at: Span,
    diags: &mut Vec<Diagnostic>,
) -> bool {
    let ratio = settings.control_period / settings.step;
    if ratio < 1.0 - 1e-9 || (ratio - ratio.round()).abs() > 1e-6 * ratio {
        let span = keys
            .setting("CONTROL_RATE")
            .or(keys.setting("CONTROL_STEP"))
            .map_or(at, |s| s.value.span());
        diags.push(
            Diagnostic::error(
                Code::OutOfRange,
                "the control period must be a whole multiple of the plant step",
                span,
            )
            .with_label(format!(
                "{} s is {ratio:.3} plant steps of {} s",
                settings.control_period, settings.step
            )),
        );
        return false;
    }
    if settings.discard >= settings.duration {
        let span = keys.get("DISCARD").map_or(at, Value::span);
        diags.push(
            Diagnostic::error(
                Code::OutOfRange,
                "the discarded transient is as long as the whole run",
                span,
            )
            .with_label(format!(
                "must be shorter than DURATION = {} s",
                settings.duration
            )),
        );
        return false;
    }
    if settings.step > settings.duration {
        diags.push(Diagnostic::error(
            Code::OutOfRange,
            "the plant step is longer than the run",
            keys.get("STEP").map_or(at, Value::span),
        ));
        return false;
    }
    true
}
