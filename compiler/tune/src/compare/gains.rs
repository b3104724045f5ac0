//! What a nested start means for a rule-table search: `START table_tune FROM pid_tune;`
//! runs the table search at the other block's tuned gains. Each CONTROLLER setting the
//! other block varies is located in the table's own controller (which must write it), so
//! that the search's controller takes those values and the tuned file records them.

use fcl_lang::ast::{File, Span};
use fcl_lang::diagnostic::{Code, Diagnostic};

use crate::block::{TuneSpec, TunedParameter, Varied, same_setting};

/// Per entry of `indices` (into `tunes`), the gains its rule-table search runs at: the
/// CONTROLLER settings of the entry it starts from (`start_from`), located in its own
/// controller; empty for a block over numbers or a table searched at its written gains.
/// `None` when a nested start cannot be made (reported at the entry's span in `spans`).
pub(super) fn table_gains(
    file: &File,
    tunes: &[TuneSpec],
    indices: &[usize],
    start_from: &[Option<usize>],
    spans: &[Span],
    diags: &mut Vec<Diagnostic>,
) -> Option<Vec<Vec<TunedParameter>>> {
    let before = diags.len();
    let mut out = Vec::new();
    for (k, from) in start_from.iter().enumerate() {
        let spec = &tunes[indices[k]];
        let Some(from) = from.map(|f| &tunes[indices[f]]) else {
            out.push(Vec::new());
            continue;
        };
        if from.rule_table.is_some() {
            diags.push(from_a_table(spec, from, spans[k]));
            out.push(Vec::new());
            continue;
        }
        if spec.rule_table.is_none() {
            out.push(Vec::new());
            continue;
        }
        let controller = &spec.experiment.controllers[spec.controller].name;
        let gains = from
            .parameters
            .iter()
            .filter(|p| matches!(p.setting, Varied::Controller(_)))
            .filter_map(|p| same_setting(file, controller, p, p.start, spans[k], diags))
            .collect();
        out.push(gains);
    }
    (diags.len() == before).then_some(out)
}

/// A nested start from a rule-table search, which has no numbers to hand on.
fn from_a_table(spec: &TuneSpec, from: &TuneSpec, at: Span) -> Diagnostic {
    Diagnostic::error(
        Code::CompareStart,
        format!(
            "`{}` cannot start from `{}`, a rule-table search",
            spec.name, from.name
        ),
        at,
    )
    .with_label("started from a block that tunes no numbers")
    .with_note(
        "a nested start hands on tuned CONTROLLER settings; start the table search from a \
         block over numbers (`START table_tune FROM pid_tune;`)",
    )
}
