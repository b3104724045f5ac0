//! `METHOD := SIMULATION | STATIONARY;`: where the objective and constraints come from,
//! and the checks that the exact stationary analysis can serve a block that asks for it.

use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_runtime::control::ControllerSpec;
use fcl_runtime::road::{RearModel, RoadSpec};

use super::Method;
use super::vary::Parameters;
use crate::metric::{Metric, Statistic};
use fcl_experiment::Experiment;
use fcl_experiment::block::{Keys, ok};
use fcl_experiment::values::{choice, ident};

/// The block's method (default [`Method::Simulation`]); `None` (reported) when it is not a
/// method, or when `STATIONARY` is asked of a block the analysis cannot serve.
pub(super) fn method(
    keys: &Keys<'_>,
    experiment: &Experiment,
    reference: Option<usize>,
    params: &Parameters,
    metrics: &[Metric],
    diags: &mut Vec<Diagnostic>,
) -> Option<Method> {
    let Some(v) = keys.get("METHOD") else {
        return Some(Method::Simulation);
    };
    let name = ok(ident(v), diags)?;
    let i = ok(
        choice(name, "tuning method", &["SIMULATION", "STATIONARY"]),
        diags,
    )?;
    if i == 0 {
        return Some(Method::Simulation);
    }
    let at = v.span();
    let refusal = refusal(experiment, reference, params, metrics);
    match refusal {
        None => Some(Method::Stationary),
        Some((why, fix)) => {
            diags.push(
                Diagnostic::error(
                    Code::TuneMethod,
                    format!("no exact stationary analysis: {why}"),
                    at,
                )
                .with_label("the stationary analysis asked for here")
                .with_note(fix),
            );
            None
        }
    }
}

/// Why the stationary analysis cannot evaluate this block, and what to do instead; `None`
/// when it can: every controller it runs is linear, every road is random with the Padé
/// rear model, the actuator is unlimited and every metric is an RMS or a ratio.
fn refusal(
    experiment: &Experiment,
    reference: Option<usize>,
    params: &Parameters,
    metrics: &[Metric],
) -> Option<(String, String)> {
    let simulate = "use `METHOD := SIMULATION;` (the default)";
    if params.rule_table.is_some() {
        return Some((
            "a rule-table search tunes a fuzzy controller, which is nonlinear".into(),
            simulate.into(),
        ));
    }
    let controllers = std::iter::once(params.controller).chain(reference);
    for c in controllers {
        let named = &experiment.controllers[c];
        if matches!(
            named.value,
            ControllerSpec::Fuzzy(_) | ControllerSpec::FuzzyPid(_)
        ) {
            return Some((
                format!("controller `{}` is fuzzy, which is nonlinear", named.name),
                format!("the analysis covers PASSIVE, PID, SKYHOOK and LQ controllers; {simulate}"),
            ));
        }
    }
    for r in &experiment.roads {
        let why = match &r.value {
            RoadSpec::Random(road) if road.rear == RearModel::ExactDelay => {
                "has an exact rear-wheel delay, which has no finite state"
            }
            RoadSpec::Random(_) => continue,
            _ => "is not a random road",
        };
        return Some((
            format!("road `{}` {why}", r.name),
            format!("the analysis needs a random road with `REAR := PADE1;`; {simulate}"),
        ));
    }
    if experiment.vehicle.value.actuator_force_limit.is_some() {
        return Some((
            format!(
                "vehicle `{}` limits the actuator force, which is nonlinear",
                experiment.vehicle.name
            ),
            simulate.into(),
        ));
    }
    if let Some(m) = metrics.iter().find(|m| m.statistic == Statistic::Peak) {
        return Some((
            format!("{} has no stationary value", m.label()),
            format!("constrain an RMS instead; {simulate}"),
        ));
    }
    None
}
