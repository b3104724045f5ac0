//! VARY paths into a FUNCTION_BLOCK: one literal number of a term or of a RANGE.
//!
//! ```text
//! VARY damper.u.PB.P2 IN (0.2 .. 0.95);      (* the 2nd number of `TERM PB := TRIAN 0 0.5 1;` *)
//! VARY damper.e.NB.X2 IN (-0.9 .. -0.1);     (* point 2's x of `TERM NB := (-1, 1) (-0.5, 0);` *)
//! VARY damper.u.RANGE.HI IN (1 .. 2);        (* the upper end of `RANGE := (-1 .. 1);` *)
//! ```
//!
//! A path is `block.variable.TERM.Pn` (the n-th number written in a named shape such as
//! `TRIAN a b c`, its optional height included, or of a singleton), `block.variable.TERM.Xn`
//! / `.Yn` (point n of a point list or `SINGLETONS` list), or `block.variable.RANGE.LO` /
//! `.HI`. Numbers count as written, from 1. Controller paths have two or three segments, so
//! four segments always name a function block.
//!
//! The tuner does not patch the lowered [`fcl_runtime::fuzzy::FuzzySystem`]: at every
//! evaluation [`FunctionBlockEdit::controller`] replaces the literals in the block's source
//! text, parses, checks and lowers it, and lowers the tuned CONTROLLER block against it.
//! That is exactly what `fcl simulate` does with the tuned file, so every shape, written
//! parameter order, height, PARTITION placed by a varied RANGE and `EVALUATOR := TABLE`
//! (rebuilt) behaves as it will after tuning, and the checker validates every point.
//! It costs 0.4 ms per evaluated point for a small block and 2.6 ms for the paper's
//! 147-rule one (BENCHMARKS.md; a table rebuild more), against about 0.1 s of CPU per
//! simulated run.

// Diagnostics are the cold path and are returned by value throughout the compiler.
#![allow(clippy::result_large_err)]

pub(crate) mod path;

pub use path::locate;
pub(crate) use path::{partition_names, setting};

use fcl_lang::ast::{DataBlock, Expr, FunctionBlock, Ident, Span, Value};
use fcl_lang::diagnostic::Diagnostic;
use fcl_runtime::control::ControllerSpec;
use fcl_runtime::fuzzy::{Engine, FuzzySystem, SystemError};

use fcl_experiment::{FunctionBlockRef, FunctionBlocks};

/// What values a varied number may take, whatever its neighbours.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// Any finite number.
    Any,
    /// A width or standard deviation: strictly positive.
    Positive,
    /// A membership degree or height: in [0, 1].
    Degree,
}

/// A number that must stay on one side of the varied one.
#[derive(Clone, Debug, PartialEq)]
pub struct Neighbour {
    /// Its path, e.g. `damper.u.PB.P3`.
    pub path: String,
    /// Where it is written.
    pub span: Span,
    /// Its value as written.
    pub value: f64,
}

/// One literal number of a function block that a VARY path names.
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    /// The function block's name.
    pub block: String,
    /// The literal's span in the file (a leading `-` included).
    pub span: Span,
    /// Its value as written.
    pub value: f64,
    /// The number it must not be below (a vertex or point before it, a RANGE's LO).
    pub before: Option<Neighbour>,
    /// The number it must not exceed.
    pub after: Option<Neighbour>,
    /// Whether the order is strict (a RANGE's ends) rather than `<=`.
    pub strict: bool,
    /// Why the order holds, for messages ("the vertices of a triangle are written a <= b <= c").
    pub order_note: &'static str,
    /// Its own domain.
    pub domain: Domain,
}

/// `values[first] <= values[second]` (`<` when strict) must hold at every evaluation: two
/// neighbouring numbers that are both varied.
#[derive(Clone, Debug, PartialEq)]
struct Order {
    first: usize,
    second: usize,
    strict: bool,
    note: &'static str,
}

/// A tuned controller's function block, re-lowered with new numbers at each evaluation.
#[derive(Clone, Debug)]
pub struct FunctionBlockEdit {
    /// The function block's name.
    pub block: String,
    /// The block's source text.
    text: String,
    /// Where the text starts in the file.
    offset: usize,
    /// The varied literals' spans (file offsets) and paths, in the order of their values.
    literals: Vec<(Span, String)>,
    /// Orders between varied literals.
    orders: Vec<Order>,
    /// The tuned CONTROLLER block, lowered against the edited block.
    controller: DataBlock,
}

/// Why a point's function-block numbers give no controller; the point is rejected.
/// Every message but [`EditError::ValueCount`] names the point's numbers.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EditError {
    /// The caller passed the wrong number of values (a tuner bug, not the user's).
    #[error("expected {expected} function-block values, got {got}")]
    ValueCount {
        /// How many literals are varied.
        expected: usize,
        /// How many values came.
        got: usize,
    },
    /// Two varied neighbours out of order, e.g. "`b.u.P.P1` = 0.4 is above `b.u.P.P2` = 0.3".
    #[error("{first} is {relation} {second}: {note}")]
    OutOfOrder {
        /// The number that must come first, as "`path` = value".
        first: String,
        /// "above", or "not below" for a strict order with equal values.
        relation: &'static str,
        /// The number that must come second, as "`path` = value".
        second: String,
        /// Why the order holds.
        note: &'static str,
    },
    /// The edited block does not parse.
    #[error("at {at}: {message}")]
    Parse {
        /// Every varied number, as "`path` = value, ...".
        at: String,
        /// The parser's message.
        message: String,
    },
    /// The edited block does not check or lower.
    #[error("at {at}: {messages}")]
    Lower {
        /// Every varied number, as "`path` = value, ...".
        at: String,
        /// The errors' messages, joined by "; ".
        messages: String,
    },
    /// The lowered block was not found under its name (a tuner bug).
    #[error("function block `{0}` vanished")]
    Vanished(String),
    /// The lowered block makes no engine.
    #[error("at {at}: {message}")]
    Engine {
        /// Every varied number, as "`path` = value, ...".
        at: String,
        /// Why the engine refused the system.
        message: SystemError,
    },
    /// The tuned CONTROLLER block does not lower against the edited block.
    #[error("at {at}: {messages}")]
    Controller {
        /// Every varied number, as "`path` = value, ...".
        at: String,
        /// The errors' messages, joined by "; ".
        messages: String,
    },
}

impl FunctionBlockEdit {
    /// The tuned controller with the varied literals set to `values` (in the order of
    /// [`edit`]'s `literals`). `Err` names the numbers when the values put two neighbours
    /// out of order or the edited block or controller does not lower.
    pub fn controller(&self, values: &[f64]) -> Result<ControllerSpec, EditError> {
        if values.len() != self.literals.len() {
            return Err(EditError::ValueCount {
                expected: self.literals.len(),
                got: values.len(),
            });
        }
        self.check_orders(values)?;
        let text = self.edited_text(values);
        let at = || {
            (0..values.len())
                .map(|i| self.value_of(values, i))
                .collect::<Vec<_>>()
                .join(", ")
        };
        relower(&self.block, &text, &self.controller, &at)
    }

    /// "`path` = value" of the `i`-th varied literal, for messages.
    fn value_of(&self, values: &[f64], i: usize) -> String {
        format!("`{}` = {}", self.literals[i].1, values[i])
    }

    /// `Err` on the first order between varied neighbours that `values` break.
    fn check_orders(&self, values: &[f64]) -> Result<(), EditError> {
        for o in &self.orders {
            let (a, b) = (values[o.first], values[o.second]);
            if a > b || (o.strict && a == b) {
                return Err(EditError::OutOfOrder {
                    first: self.value_of(values, o.first),
                    relation: if a > b { "above" } else { "not below" },
                    second: self.value_of(values, o.second),
                    note: o.note,
                });
            }
        }
        Ok(())
    }

    /// The block's text with the varied literals replaced by `values`.
    fn edited_text(&self, values: &[f64]) -> String {
        let mut edits: Vec<(Span, f64)> = self
            .literals
            .iter()
            .map(|(s, _)| *s)
            .zip(values.iter().copied())
            .collect();
        edits.sort_by_key(|(s, _)| std::cmp::Reverse(s.start));
        let mut text = self.text.clone();
        for (span, v) in edits {
            text.replace_range(
                span.start - self.offset..span.end - self.offset,
                &v.to_string(),
            );
        }
        text
    }
}

/// The messages of the errors among `diags`, joined by "; ".
fn error_messages(diags: &[Diagnostic]) -> String {
    diags
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.message.clone())
        .collect::<Vec<_>>()
        .join("; ")
}

/// Function block `block` parsed, checked and lowered from its edited `text` (`at` names
/// the edited values in messages).
pub(crate) fn lower_system(
    block: &str,
    text: &str,
    at: &dyn Fn() -> String,
) -> Result<FuzzySystem, EditError> {
    let file = fcl_compiler::model::parse_fcl(text).map_err(|d| EditError::Parse {
        at: at(),
        message: d.message,
    })?;
    let compiled = fcl_compiler::lower::lower_file(&file).map_err(|d| EditError::Lower {
        at: at(),
        messages: error_messages(&d),
    })?;
    compiled
        .systems
        .into_iter()
        .find(|s| s.name == block)
        .ok_or_else(|| EditError::Vanished(block.to_string()))
}

/// The CONTROLLER block `controller` lowered against function block `block`, parsed,
/// checked and lowered from its edited `text`: what `fcl simulate` does with the tuned
/// file. `at` names the edited values in messages. Shared by the number edits here and the
/// rule-table edits ([`crate::ruletable`]).
pub(crate) fn relower(
    block: &str,
    text: &str,
    controller: &DataBlock,
    at: &dyn Fn() -> String,
) -> Result<ControllerSpec, EditError> {
    let system = lower_system(block, text, at)?;
    let engine =
        Engine::try_new(system).map_err(|message| EditError::Engine { at: at(), message })?;
    let mut blocks = FunctionBlocks::new();
    blocks.insert(
        block.to_string(),
        FunctionBlockRef {
            evaluator: Box::new(engine),
            defined_at: None,
        },
    );
    let mut diags = Vec::new();
    fcl_experiment::controller::lower(controller, &blocks, &mut diags).ok_or_else(|| {
        EditError::Controller {
            at: at(),
            messages: error_messages(&diags),
        }
    })
}

/// Builds the edit of `block` (defined in `source`) for the varied `literals` (in value
/// order), run by `controller`. Neighbours that are both varied are checked at each
/// evaluation; the caller has checked the others against the VARY bounds.
pub fn edit(
    source: &str,
    block: &FunctionBlock,
    literals: &[Located],
    paths: &[String],
    controller: &DataBlock,
) -> FunctionBlockEdit {
    let index = |span: Span| literals.iter().position(|l| l.span == span);
    let mut orders = Vec::new();
    for (i, l) in literals.iter().enumerate() {
        if let Some(j) = l.after.as_ref().and_then(|n| index(n.span)) {
            orders.push(Order {
                first: i,
                second: j,
                strict: l.strict,
                note: l.order_note,
            });
        }
    }
    FunctionBlockEdit {
        block: block
            .name
            .as_ref()
            .map_or_else(String::new, |n| n.name.clone()),
        text: source[block.span.start..block.span.end].to_string(),
        offset: block.span.start,
        literals: literals
            .iter()
            .map(|l| l.span)
            .zip(paths.iter().cloned())
            .collect(),
        orders,
        controller: controller.clone(),
    }
}

/// The function block a CONTROLLER block's `FUZZY USING fb;` or `FUZZY_PID USING fb;` names.
pub fn used_block(controller: &DataBlock) -> Option<&Ident> {
    controller.items.iter().find_map(|i| match i {
        fcl_lang::ast::DataItem::Statement(s)
            if ["FUZZY", "FUZZY_PID"]
                .iter()
                .any(|l| l.eq_ignore_ascii_case(&s.keyword.name)) =>
        {
            match s.args.as_slice() {
                [Value::Expr(Expr::Path(p)), Value::Expr(Expr::Path(name))]
                    if p.segments.len() == 1
                        && p.segments[0].name.eq_ignore_ascii_case("USING")
                        && name.segments.len() == 1 =>
                {
                    Some(&name.segments[0])
                }
                _ => None,
            }
        }
        _ => None,
    })
}
