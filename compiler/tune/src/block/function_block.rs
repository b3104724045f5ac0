//! VARY statements into a FUNCTION_BLOCK: the varied numbers checked against their
//! neighbours and domains, the controller that runs the block, and the edit that
//! re-lowers it at each evaluation ([`crate::term`]).

use fcl_lang::ast::Span;
use fcl_lang::diagnostic::{Code, Diagnostic};

use super::controller::{controller_block, error_sign};
use super::vary::{Parameters, TunedController};
use super::{InFile, TunedParameter, Varied};
use crate::term::{self, Domain, Located};
use fcl_experiment::Experiment;

/// A varied function-block number: where it is, and the spans of its VARY path and range.
pub(super) struct VariedNumber {
    /// The number in its block, with its neighbours and domain.
    pub(super) located: Located,
    /// The span of the VARY path.
    pub(super) path: Span,
    /// The span of the VARY range, where bound errors point.
    pub(super) range: Span,
}

/// The parameters of VARY statements that include function-block `numbers` (in VARY
/// order, as [`Varied::FunctionBlock`] indexes them): checks the numbers against their
/// neighbours and domains, finds the controller that runs the block (`tuned`, whose
/// settings are varied, or the only one of the experiment that uses it) and builds the
/// edit.
pub(super) fn parameters(
    file: &InFile<'_>,
    experiment: &Experiment,
    parameters: Vec<TunedParameter>,
    numbers: &[VariedNumber],
    tuned: Option<TunedController>,
    diags: &mut Vec<Diagnostic>,
) -> Option<Parameters> {
    let before = diags.len();
    let fb_params: Vec<&TunedParameter> = parameters
        .iter()
        .filter(|p| matches!(p.setting, Varied::FunctionBlock(_)))
        .collect();
    check_one_block(numbers, diags);
    for (number, p) in numbers.iter().zip(&fb_params) {
        check_bounds(number, p, numbers, diags);
    }
    if diags.len() > before {
        return None;
    }
    let first = &numbers[0];
    let block_name = first.located.block.as_str();
    let (index, sign) = running_controller(file, experiment, block_name, first.path, tuned, diags)?;
    let fb = file
        .function_blocks
        .iter()
        .find(|b| b.name.as_ref().is_some_and(|n| n.name == block_name))?;
    let controller = controller_block(file.blocks, &experiment.controllers[index].name)?;
    let literals: Vec<Located> = numbers.iter().map(|n| n.located.clone()).collect();
    let paths: Vec<String> = fb_params.iter().map(|p| p.path.clone()).collect();
    let edit = term::edit(file.source, fb, &literals, &paths, controller);
    Some(Parameters {
        controller: index,
        error_sign: sign,
        parameters,
        function_block: Some(edit),
        rule_table: None,
    })
}

/// Every varied number must be of the first one's block.
fn check_one_block(numbers: &[VariedNumber], diags: &mut Vec<Diagnostic>) {
    let first = &numbers[0];
    for n in &numbers[1..] {
        if n.located.block != first.located.block {
            diags.push(
                Diagnostic::error(
                    Code::TuneParameter,
                    "a TUNE block tunes one controller and its one function block",
                    n.path,
                )
                .with_label(format!("a number of `{}`", n.located.block))
                .with_secondary(first.path, format!("a number of `{}`", first.located.block)),
            );
        }
    }
}

/// The bounds of parameter `p` (the varied `number`) must lie in its domain and not
/// cross a neighbour that is not varied too (one that is, among `numbers`, is checked
/// at each evaluation).
fn check_bounds(
    number: &VariedNumber,
    p: &TunedParameter,
    numbers: &[VariedNumber],
    diags: &mut Vec<Diagnostic>,
) {
    let l = &number.located;
    let varied = |span: Span| numbers.iter().any(|o| o.located.span == span);
    let fail = |message: String, label: String| {
        Diagnostic::error(Code::OutOfRange, message, number.range).with_label(label)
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

/// The controller that runs `block_name` (whose first number is varied at `first`),
/// index and error sign: the `tuned` one, which must use the block, or else the only one
/// of the experiment that does.
pub(super) fn running_controller(
    file: &InFile<'_>,
    experiment: &Experiment,
    block_name: &str,
    first: Span,
    tuned: Option<TunedController>,
    diags: &mut Vec<Diagnostic>,
) -> Option<(usize, f64)> {
    let uses = |name: &str| {
        controller_block(file.blocks, name)
            .and_then(term::used_block)
            .is_some_and(|u| u.name == block_name)
    };
    if let Some(tuned) = tuned {
        let name = &experiment.controllers[tuned.index].name;
        if !uses(name) {
            diags.push(
                Diagnostic::error(
                    Code::TuneParameter,
                    format!("controller `{name}` does not use FUNCTION_BLOCK `{block_name}`"),
                    first,
                )
                .with_label("a number of another function block")
                .with_secondary(tuned.at, "the tuned controller")
                .with_note("a TUNE block tunes one controller and the function block it uses"),
            );
            return None;
        }
        return Some((tuned.index, tuned.error_sign));
    }
    let users: Vec<usize> = (0..experiment.controllers.len())
        .filter(|&i| uses(&experiment.controllers[i].name))
        .collect();
    match users.as_slice() {
        [one] => {
            let block = controller_block(file.blocks, &experiment.controllers[*one].name)?;
            Some((*one, error_sign(block)))
        }
        [] => {
            diags.push(
                Diagnostic::error(
                    Code::TuneParameter,
                    format!(
                        "no controller of experiment `{}` uses FUNCTION_BLOCK `{block_name}`",
                        experiment.name
                    ),
                    first,
                )
                .with_label("nothing would change")
                .with_note(
                    "add a controller defined in this file with `FUZZY USING` or `FUZZY_PID USING` it to the experiment's CONTROLLERS",
                ),
            );
            None
        }
        [a, b, ..] => {
            diags.push(
                Diagnostic::error(
                    Code::TuneParameter,
                    format!(
                        "controllers `{}` and `{}` both use FUNCTION_BLOCK `{block_name}`",
                        experiment.controllers[*a].name, experiment.controllers[*b].name
                    ),
                    first,
                )
                .with_label("which controller is tuned?")
                .with_note(
                    "a TUNE block tunes one controller: vary one of its settings too, or run only one of them in the experiment",
                ),
            );
            None
        }
    }
}
