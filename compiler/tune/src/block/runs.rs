//! `EXPERIMENT`, `SEEDS` and `REFERENCE`: what the tuner runs, and the checks that the
//! reference stays fixed while the tuned controller changes.

use fcl_lang::ast::{DataBlock, Ident, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::suggest::closest;
use fcl_runtime::control::ControllerSpec;

use super::controller::controller_block;
use super::vary::Parameters;
use super::{InFile, term};
use fcl_experiment::Experiment;
use fcl_experiment::block::{Keys, ok};
use fcl_experiment::values::{ident, list, whole_number};

/// The experiment `EXPERIMENT := name;` names, among the lowered `experiments` (other
/// blocks of the file are named in the error when `name` is one of them).
pub(super) fn resolve_experiment(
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

/// The index of the controller `name` in the experiment's CONTROLLERS.
pub(super) fn controller_index(
    e: &Experiment,
    name: &Ident,
    diags: &mut Vec<Diagnostic>,
) -> Option<usize> {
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

/// `SEEDS := (1, 2);`, by default the experiment's own seed.
pub(super) fn seeds(
    keys: &Keys<'_>,
    experiment: &Experiment,
    diags: &mut Vec<Diagnostic>,
) -> Option<Vec<u64>> {
    let Some(v) = keys.get("SEEDS") else {
        return Some(vec![experiment.settings.seed]);
    };
    let items = list(v);
    let seeds: Vec<u64> = items
        .iter()
        .filter_map(|s| ok(whole_number(s), diags))
        .collect();
    if items.is_empty() {
        diags.push(
            Diagnostic::error(Code::MissingKey, "`SEEDS` is empty", v.span())
                .with_label("give at least one seed"),
        );
    }
    (seeds.len() == items.len() && !seeds.is_empty()).then_some(seeds)
}

/// The reference controller's index: `REFERENCE := name;`, by default the experiment's
/// PASSIVE controller if it runs one. The outer `None` is an error (reported).
pub(super) fn reference(
    keys: &Keys<'_>,
    experiment: &Experiment,
    diags: &mut Vec<Diagnostic>,
) -> Option<Option<usize>> {
    match keys.get("REFERENCE") {
        Some(v) => {
            ok(ident(v), diags).and_then(|n| controller_index(experiment, n, diags).map(Some))
        }
        None => Some(
            experiment
                .controllers
                .iter()
                .position(|c| matches!(c.value, ControllerSpec::Passive)),
        ),
    }
}

/// `None` (reported) when the reference would change with the parameters: it is the
/// tuned controller, or it uses the tuned function block.
pub(super) fn check_reference(
    keys: &Keys<'_>,
    file: &InFile<'_>,
    experiment: &Experiment,
    reference: Option<usize>,
    params: &Parameters,
    diags: &mut Vec<Diagnostic>,
) -> Option<()> {
    let b = keys.block();
    if reference == Some(params.controller) {
        diags.push(
            Diagnostic::error(
                Code::TuneReference,
                "the reference is the tuned controller",
                keys.get("REFERENCE").map_or(b.name.span, Value::span),
            )
            .with_label("the tuned controller")
            .with_note("PASSIVE must name a controller the tuner does not change"),
        );
        return None;
    }
    let tuned_block = (params.function_block.as_ref().map(|e| e.block.as_str()))
        .or_else(|| params.rule_table.as_ref().map(|t| t.edit.block.as_str()));
    if let (Some(tuned_block), Some(r)) = (tuned_block, reference)
        && let Some(used) = controller_block(file.blocks, &experiment.controllers[r].name)
            .and_then(term::used_block)
            .filter(|u| u.name == tuned_block)
    {
        diags.push(
            Diagnostic::error(
                Code::TuneReference,
                format!(
                    "the reference `{}` uses FUNCTION_BLOCK `{}`, whose numbers are tuned",
                    experiment.controllers[r].name, tuned_block
                ),
                keys.get("REFERENCE").map_or(b.name.span, Value::span),
            )
            .with_label("the reference")
            .with_secondary(used.span, "uses the tuned function block")
            .with_note("PASSIVE would change with the tuned numbers: compare with a controller that does not use it"),
        );
        return None;
    }
    Some(())
}
