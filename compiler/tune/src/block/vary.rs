//! `VARY path [FROM start] IN (low .. high);`: what is varied, its bounds and start, and
//! which controller is tuned.

use fcl_lang::ast::{Expr, Path, Span, Statement, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};

use super::controller::{Found, controller_block, error_sign, locate};
use super::function_block::{self, VariedNumber};
use super::rule_table::{Cells, check_unused_search_keys};
use super::runs::controller_index;
use super::{FunctionBlockEdit, InFile, TunedParameter, Varied, missing_statement, path_text};
use crate::ruletable::TableTune;
use crate::ruletable::locate::is_table_path;
use crate::term;
use fcl_compiler::units::Dimension;
use fcl_experiment::Experiment;
use fcl_experiment::block::{Keys, ok};
use fcl_experiment::overrides::Tunable;
use fcl_experiment::values::quantity;

/// What the VARY statements resolve to.
pub(super) struct Parameters {
    /// Index of the tuned controller in the experiment's controllers.
    pub(super) controller: usize,
    /// The tuned controller's `ERROR` sign.
    pub(super) error_sign: f64,
    /// The varied values, in VARY order.
    pub(super) parameters: Vec<TunedParameter>,
    /// The tuned controller's function block, when a VARY names one of its numbers.
    pub(super) function_block: Option<FunctionBlockEdit>,
    /// The rule-table search, when the VARY statements name rule-table cells.
    pub(super) rule_table: Option<TableTune>,
}

/// The controller whose settings a VARY names: the one a TUNE block tunes.
#[derive(Clone, Copy)]
pub(super) struct TunedController {
    /// Its index in the experiment's controllers.
    pub(super) index: usize,
    /// Where the first VARY names it.
    pub(super) at: Span,
    /// Its `ERROR` sign.
    pub(super) error_sign: f64,
}

/// What a VARY path names, before its bounds are read.
struct Named {
    /// Which setting or function-block number.
    setting: Varied,
    /// The span of its value in the CONTROLLER or FUNCTION_BLOCK.
    value_span: Span,
    /// The span of its unit and the unit's SI factor, when written as `number unit`.
    unit: Option<(Span, f64)>,
    /// Its current value (SI), the default start.
    current: f64,
    /// The dimension its bounds and start are written in.
    dimension: Dimension,
}

/// The VARY statements, read one by one.
struct Reader<'f> {
    file: &'f InFile<'f>,
    experiment: &'f Experiment,
    /// The file's CONTROLLER names, for a hint when a function-block path names one.
    controller_names: Vec<&'f str>,
    /// The number of diagnostics before the first VARY.
    before: usize,
    /// The parameters so far, with the span of each VARY path.
    out: Vec<(TunedParameter, Span)>,
    /// The varied function-block numbers so far.
    numbers: Vec<VariedNumber>,
    /// The controller whose settings are varied, once a VARY names one.
    tuned: Option<TunedController>,
    /// The rule-table cells varied so far.
    tables: Cells,
}

/// The VARY statements: the tuned controller, the parameters and the function-block edit.
pub(super) fn parameters(
    keys: &Keys<'_>,
    file: &InFile<'_>,
    experiment: &Experiment,
    diags: &mut Vec<Diagnostic>,
) -> Option<Parameters> {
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
    let mut reader = Reader {
        file,
        experiment,
        controller_names: file
            .blocks
            .iter()
            .filter(|b| b.kind.name.eq_ignore_ascii_case("CONTROLLER"))
            .map(|b| b.name.name.as_str())
            .collect(),
        before: diags.len(),
        out: Vec::new(),
        numbers: Vec::new(),
        tuned: None,
        tables: Cells::default(),
    };
    for s in varies {
        reader.statement(s, diags);
    }
    reader.finish(keys, diags)
}

impl Reader<'_> {
    /// Reads one VARY statement; `None` when it is in error (reported).
    fn statement(&mut self, s: &Statement, diags: &mut Vec<Diagnostic>) -> Option<()> {
        let Some(Value::Expr(Expr::Path(path))) = s.args.first() else {
            diags.push(
                Diagnostic::error(Code::TypeMismatch, "expected a setting path", s.span)
                    .with_label("write `VARY controller.KEY FROM start IN (lo .. hi);`"),
            );
            return None;
        };
        if is_table_path(path) {
            return self.tables.read(s, path, self.file, diags);
        }
        let named = self.named(path, diags)?;
        let (start, range) = start_and_range(s, named.current, named.dimension, diags);
        let Some((lower, upper, range_span)) = range else {
            if !diags[self.before..].iter().any(Diagnostic::is_error) {
                diags.push(
                    Diagnostic::error(
                        Code::MissingKey,
                        format!("`{}` has no bounds", path_text(path)),
                        s.span,
                    )
                    .with_label("add `IN (low .. high)`"),
                );
            }
            return None;
        };
        let start = start?;
        check_start(named.setting, start, lower, upper, range_span, diags)?;
        if let Varied::FunctionBlock(k) = named.setting {
            self.numbers[k].range = range_span;
        }
        let text = path_text(path);
        if let Some((_, first)) = self
            .out
            .iter()
            .find(|(p, _)| p.value_span == named.value_span)
        {
            diags.push(
                Diagnostic::error(
                    Code::DuplicateKey,
                    format!("`{text}` is varied twice"),
                    path.span,
                )
                .with_label("varied again here")
                .with_secondary(*first, "first varied here"),
            );
            return None;
        }
        self.out.push((
            TunedParameter {
                path: text,
                setting: named.setting,
                lower,
                upper,
                start,
                value_span: named.value_span,
                unit: named.unit,
            },
            path.span,
        ));
        Some(())
    }

    /// What a path names: a function-block number (four segments) or a CONTROLLER
    /// setting (two or three).
    fn named(&mut self, path: &Path, diags: &mut Vec<Diagnostic>) -> Option<Named> {
        let segs = &path.segments;
        if segs.len() == 4 {
            let l = term::locate(
                self.file.function_blocks,
                &self.controller_names,
                path,
                diags,
            )?;
            let (value_span, current) = (l.span, l.value);
            self.numbers.push(VariedNumber {
                located: l,
                path: path.span,
                range: path.span,
            });
            Some(Named {
                setting: Varied::FunctionBlock(self.numbers.len() - 1),
                value_span,
                unit: None,
                current,
                dimension: Dimension::NONE,
            })
        } else if (2..=3).contains(&segs.len()) {
            let found = self.controller_setting(path, diags)?;
            Some(Named {
                setting: Varied::Controller(found.setting),
                value_span: found.value_span,
                unit: found.unit,
                current: found.current,
                dimension: found.setting.dimension(),
            })
        } else {
            diags.push(
                Diagnostic::error(
                    Code::TuneParameter,
                    "expected `controller.KEY`, `controller.KEY.TAG` or `block.variable.TERM.Pn`",
                    path.span,
                )
                .with_label("not a controller setting or function-block number"),
            );
            None
        }
    }

    /// The CONTROLLER setting `controller.KEY[.TAG]`, whose controller must be defined in
    /// this file and be the one every VARY tunes.
    fn controller_setting(&mut self, path: &Path, diags: &mut Vec<Diagnostic>) -> Option<Found> {
        let segs = &path.segments;
        let index = controller_index(self.experiment, &segs[0], diags)?;
        let Some(block) = controller_block(self.file.blocks, &segs[0].name) else {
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
            return None;
        };
        let sign = error_sign(block);
        match self.tuned {
            Some(first) if first.index != index => {
                diags.push(
                    Diagnostic::error(
                        Code::TuneParameter,
                        "a TUNE block tunes one controller",
                        segs[0].span,
                    )
                    .with_label("another controller")
                    .with_secondary(first.at, "the tuned controller"),
                );
                return None;
            }
            None => {
                self.tuned = Some(TunedController {
                    index,
                    at: segs[0].span,
                    error_sign: sign,
                })
            }
            _ => {}
        }
        locate(block, &segs[1..], path.span, diags)
    }

    /// The parameters, once every VARY is read; `None` when any was in error.
    fn finish(self, keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> Option<Parameters> {
        if diags[self.before..].iter().any(Diagnostic::is_error) {
            return None;
        }
        if !self.tables.is_empty() {
            return self.finish_tables(keys, diags);
        }
        check_unused_search_keys(keys, diags);
        if diags[self.before..].iter().any(Diagnostic::is_error) {
            return None;
        }
        let parameters: Vec<TunedParameter> = self.out.into_iter().map(|(p, _)| p).collect();
        if self.numbers.is_empty() {
            let tuned = self.tuned?;
            return Some(Parameters {
                controller: tuned.index,
                error_sign: tuned.error_sign,
                parameters,
                function_block: None,
                rule_table: None,
            });
        }
        function_block::parameters(
            self.file,
            self.experiment,
            parameters,
            &self.numbers,
            self.tuned,
            diags,
        )
    }
}

impl Reader<'_> {
    /// The parameters of a block whose VARY statements name rule-table cells, which must
    /// be all of them: the search over cells and the SQP over numbers are not mixed.
    fn finish_tables(self, keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> Option<Parameters> {
        if let Some((p, at)) = self.out.first() {
            diags.push(
                Diagnostic::error(
                    Code::TuneParameter,
                    "a TUNE block varies rule-table cells or numbers, not both",
                    *at,
                )
                .with_label(format!("`{}` is a number", p.path))
                .with_secondary(self.tables.first().unwrap_or(*at), "a rule-table cell")
                .with_note(
                    "tune the numbers in one TUNE block and the table in another, one after the other",
                ),
            );
            return None;
        }
        let (controller, error_sign, table) =
            self.tables
                .finish(keys, self.file, self.experiment, diags)?;
        Some(Parameters {
            controller,
            error_sign,
            parameters: Vec::new(),
            function_block: None,
            rule_table: Some(table),
        })
    }
}

/// The `FROM start` (by default `current`) and `IN (low .. high)` of a VARY statement,
/// each `None` when missing or in error (reported).
fn start_and_range(
    s: &Statement,
    current: f64,
    dim: Dimension,
    diags: &mut Vec<Diagnostic>,
) -> (Option<f64>, Option<(f64, f64, Span)>) {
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
                range = range_arg(args.next(), s.span, dim, diags);
            }
            other => {
                diags.push(
                    Diagnostic::error(
                        Code::UnexpectedArgument,
                        "unexpected argument",
                        other.span(),
                    )
                    .with_label("expected `FROM value` or `IN (low .. high)`"),
                );
            }
        }
    }
    (start, range)
}

/// The range after `IN`: `(low, high, span)` with low < high.
fn range_arg(
    arg: Option<&Value>,
    statement: Span,
    dim: Dimension,
    diags: &mut Vec<Diagnostic>,
) -> Option<(f64, f64, Span)> {
    let Some(Value::Range { lo, hi, span }) = arg else {
        diags.push(
            Diagnostic::error(
                Code::TypeMismatch,
                "expected a range after IN",
                arg.map_or(statement, Value::span),
            )
            .with_label("expected `(low .. high)`"),
        );
        return None;
    };
    let lo = ok(quantity(&Value::Expr(lo.clone()), dim), diags);
    let hi = ok(quantity(&Value::Expr(hi.clone()), dim), diags);
    match (lo, hi) {
        (Some(l), Some(h)) if l < h => Some((l, h, *span)),
        (Some(_), Some(_)) => {
            diags.push(
                Diagnostic::error(Code::OutOfRange, "empty or reversed bounds", *span)
                    .with_label("expected `(low .. high)` with low < high"),
            );
            None
        }
        _ => None,
    }
}

/// `None` (reported) when the start lies outside the bounds, or the bounds allow a
/// negative KD.
fn check_start(
    setting: Varied,
    start: f64,
    lower: f64,
    upper: f64,
    range_span: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<()> {
    if !(lower..=upper).contains(&start) {
        diags.push(
            Diagnostic::error(
                Code::OutOfRange,
                format!("start value {start} lies outside the bounds"),
                range_span,
            )
            .with_label(format!("does not contain {start}")),
        );
        return None;
    }
    if setting == Varied::Controller(Tunable::Kd) && lower < 0.0 {
        diags.push(
            Diagnostic::error(Code::OutOfRange, "KD must not be negative", range_span)
                .with_label("a negative KD can make the corner loop singular"),
        );
        return None;
    }
    Some(())
}
