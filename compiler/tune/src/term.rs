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

use fcl_lang::ast::{
    DataBlock, Expr, FbMember, FunctionBlock, Ident, Path, Shape, Span, UnaryOp, Value, VarItem,
    VarKind, VarSection,
};
use fcl_lang::diagnostic::Diagnostic;
use fcl_lang::vocab::{self, Arity, Dialect, TermKind};
use fcl_runtime::control::ControllerSpec;
use fcl_runtime::fuzzy::Engine;

use fcl_experiment::{FunctionBlockRef, FunctionBlocks};
use fcl_lang::suggest::closest;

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
        /// The engine's message.
        message: String,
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
        let file = fcl_lang::parse(&text).map_err(|d| EditError::Parse {
            at: at(),
            message: d.message,
        })?;
        let compiled = fcl_compiler::lower::lower_file(&file).map_err(|d| EditError::Lower {
            at: at(),
            messages: error_messages(&d),
        })?;
        let system = compiled
            .systems
            .into_iter()
            .find(|s| s.name == self.block)
            .ok_or_else(|| EditError::Vanished(self.block.clone()))?;
        let engine =
            Engine::try_new(system).map_err(|message| EditError::Engine { at: at(), message })?;
        let mut blocks = FunctionBlocks::new();
        blocks.insert(
            self.block.clone(),
            FunctionBlockRef {
                evaluator: Box::new(engine),
                defined_at: None,
            },
        );
        let mut diags = Vec::new();
        fcl_experiment::controller::lower(&self.controller, &blocks, &mut diags).ok_or_else(|| {
            EditError::Controller {
                at: at(),
                messages: error_messages(&diags),
            }
        })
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

/// A declared variable: its name, kind and inline range.
type Declared<'a> = (&'a Ident, VarKind, Option<&'a (Expr, Expr)>);

/// Resolves a four-segment VARY path against the function blocks defined in the file
/// (`controllers` are the file's CONTROLLER names, for a hint when the path names one).
pub fn locate(
    blocks: &[&FunctionBlock],
    controllers: &[&str],
    path: &Path,
    diags: &mut Vec<Diagnostic>,
) -> Option<Located> {
    let [fb, var, term, param] = path.segments.as_slice() else {
        return None;
    };
    let Some(block) = blocks
        .iter()
        .find(|b| b.name.as_ref().is_some_and(|n| n.name == fb.name))
    else {
        let d = Diagnostic::error(
            "tune-parameter",
            format!("no FUNCTION_BLOCK named `{}` in this file", fb.name),
            fb.span,
        )
        .with_label("not a function block of this file");
        let names = blocks
            .iter()
            .filter_map(|b| b.name.as_ref())
            .map(|n| n.name.as_str());
        let d = match closest(&fb.name, names) {
            Some(s) => d.with_note(format!("did you mean `{s}`?")),
            None if controllers.contains(&fb.name.as_str()) => d.with_note(format!(
                "`{}` is a CONTROLLER: its settings are `controller.KEY` or `controller.KEY.TAG`",
                fb.name
            )),
            None => d,
        };
        diags.push(d.with_note(
            "`fcl tune` writes the tuned numbers into this file: a FUNCTION_BLOCK tuned by \
             `block.variable.TERM.Pn` must be defined here (copy an imported one under a new name)",
        ));
        return None;
    };
    let block_name = fb.name.as_str();
    let decls: Vec<Declared<'_>> = block
        .members
        .iter()
        .filter_map(|m| match m {
            FbMember::Vars(v) => Some(v),
            _ => None,
        })
        .flat_map(|v| v.decls.iter().map(|d| (&d.name, v.kind, d.range.as_ref())))
        .collect();
    let Some(&(_, kind, decl_range)) = decls.iter().find(|(n, _, _)| n.name == var.name) else {
        let d = Diagnostic::error(
            "tune-parameter",
            format!(
                "FUNCTION_BLOCK `{block_name}` has no variable `{}`",
                var.name
            ),
            var.span,
        )
        .with_label("no such variable")
        .with_secondary(fb.span, "in this function block");
        diags.push(
            match closest(&var.name, decls.iter().map(|(n, _, _)| n.name.as_str())) {
                Some(s) => d.with_note(format!("did you mean `{s}`?")),
                None => d.with_note(format!(
                    "its variables: {}",
                    decls
                        .iter()
                        .map(|(n, _, _)| n.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )),
            },
        );
        return None;
    };
    let section = block.members.iter().find_map(|m| match m {
        FbMember::Fuzzify(s) | FbMember::Defuzzify(s) if s.var.name == var.name => Some(s),
        _ => None,
    });
    let prefix = format!("{block_name}.{}.{}", var.name, term.name);
    if term.name.eq_ignore_ascii_case("RANGE") {
        return range(
            section, kind, decl_range, &prefix, var, param, path.span, diags,
        )
        .map(|l| Located {
            block: block_name.to_string(),
            ..l
        });
    }
    let terms: Vec<&fcl_lang::ast::Term> = section
        .into_iter()
        .flat_map(|s| s.items.iter())
        .filter_map(|i| match i {
            VarItem::Term(t) => Some(t),
            VarItem::Setting(_) => None,
        })
        .collect();
    let Some(t) = terms.iter().find(|t| t.name.name == term.name) else {
        if let Some(p) = section.and_then(|s| setting(s, "PARTITION"))
            && partition_names(&p.value).contains(&term.name.as_str())
        {
            diags.push(
                Diagnostic::error(
                    "tune-parameter",
                    format!("term `{}` is generated by PARTITION", term.name),
                    term.span,
                )
                .with_label("no numbers of its own")
                .with_secondary(p.span, "generated here")
                .with_note(
                    "a PARTITION places its terms evenly over the RANGE, so there is no literal to \
                     tune: vary the RANGE (`.RANGE.LO`, `.RANGE.HI`), or write the terms out with TERM",
                ),
            );
            return None;
        }
        let d = Diagnostic::error(
            "tune-parameter",
            format!("variable `{}` has no term `{}`", var.name, term.name),
            term.span,
        )
        .with_label("no such term")
        .with_secondary(var.span, "of this variable");
        diags.push(
            match closest(
                &term.name,
                terms.iter().map(|t| t.name.name.as_str()).chain(["RANGE"]),
            ) {
                Some(s) => d.with_note(format!("did you mean `{s}`?")),
                None => d.with_note(format!(
                    "its terms: {}; or RANGE",
                    terms
                        .iter()
                        .map(|t| t.name.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )),
            },
        );
        return None;
    };
    shape_literal(t, &prefix, param, path.span, diags).map(|l| Located {
        block: block_name.to_string(),
        ..l
    })
}

/// The last setting `key` of a section.
fn setting<'a>(section: &'a VarSection, key: &str) -> Option<&'a fcl_lang::ast::Setting> {
    section.items.iter().rev().find_map(|i| match i {
        VarItem::Setting(s)
            if s.key.segments.len() == 1 && s.key.segments[0].name.eq_ignore_ascii_case(key) =>
        {
            Some(s)
        }
        _ => None,
    })
}

/// The names a PARTITION lists.
fn partition_names(v: &Value) -> Vec<&str> {
    match v {
        Value::List { items, .. } => items
            .iter()
            .filter_map(|i| match i {
                Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => {
                    Some(p.segments[0].name.as_str())
                }
                _ => None,
            })
            .collect(),
        _ => Vec::new(),
    }
}

/// A literal number: `3`, `-0.5`, `- 2`. `None` for expressions and numbers with units.
fn literal(e: &Expr) -> Option<(f64, Span)> {
    match e {
        Expr::Number {
            value,
            unit: None,
            span,
        } => Some((*value, *span)),
        Expr::Unary {
            op: UnaryOp::Neg,
            expr,
            span,
        } => match &**expr {
            Expr::Number {
                value, unit: None, ..
            } => Some((-value, *span)),
            _ => None,
        },
        _ => None,
    }
}

fn expr_span(e: &Expr) -> Span {
    fcl_experiment::values::expr_span(e)
}

/// A parameter name `P3` / `X2` / `Y2` as (letter, 1-based index).
fn parameter_name(param: &Ident) -> Option<(char, usize)> {
    let mut chars = param.name.chars();
    let letter = chars.next()?.to_ascii_uppercase();
    let n: usize = chars.as_str().parse().ok()?;
    (n >= 1 && chars.as_str().chars().all(|c| c.is_ascii_digit())).then_some((letter, n))
}

/// The literal a parameter names, with its neighbours and domain.
struct Slot<'a> {
    expr: &'a Expr,
    before: Option<(&'a Expr, String)>,
    after: Option<(&'a Expr, String)>,
    note: &'static str,
    domain: Domain,
}

/// Resolves `.Pn` / `.Xn` / `.Yn` in one term.
fn shape_literal(
    t: &fcl_lang::ast::Term,
    prefix: &str,
    param: &Ident,
    whole: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<Located> {
    let parsed = parameter_name(param);
    let (slot, valid): (Option<Slot<'_>>, Vec<String>) = match &t.shape {
        Shape::Points(points) | Shape::Singletons(points) => {
            let n = points.len();
            let ordered = matches!(t.shape, Shape::Points(_));
            let valid: Vec<String> = (1..=n)
                .flat_map(|k| [format!("X{k}"), format!("Y{k}")])
                .collect();
            let slot = match parsed {
                Some(('X', k)) if k <= n => Some(Slot {
                    expr: &points[k - 1].x,
                    before: (k > 1).then(|| (&points[k - 2].x, format!("{prefix}.X{}", k - 1))),
                    after: (k < n).then(|| (&points[k].x, format!("{prefix}.X{}", k + 1))),
                    note: "the points of a membership function are ordered by x",
                    domain: Domain::Any,
                }),
                Some(('Y', k)) if k <= n => Some(Slot {
                    expr: &points[k - 1].y,
                    before: None,
                    after: None,
                    note: "",
                    domain: if ordered { Domain::Degree } else { Domain::Any },
                }),
                _ => None,
            };
            let slot = slot.map(|s| if ordered { s } else { unordered(s) });
            (slot, valid)
        }
        Shape::Singleton(e) => (
            (parsed == Some(('P', 1))).then_some(Slot {
                expr: e,
                before: None,
                after: None,
                note: "",
                domain: Domain::Any,
            }),
            vec!["P1".to_string()],
        ),
        Shape::Named { kind, args } => {
            let n = args.len();
            let valid: Vec<String> = (1..=n).map(|k| format!("P{k}")).collect();
            let slot = match (parsed, vocab::lookup_term(&kind.name, Dialect::Fcl)) {
                (Some(('P', k)), Some(spelling)) if k <= n => {
                    Some(named_slot(spelling, args, k - 1, prefix))
                }
                _ => None,
            };
            (slot, valid)
        }
        Shape::Function(_) => {
            diags.push(
                Diagnostic::error(
                    "tune-parameter",
                    format!("term `{}` is a formula", t.name.name),
                    t.name.span,
                )
                .with_label("a FUNCTION term")
                .with_secondary(whole, "varied here")
                .with_note("only the literal numbers of shapes and point lists can be tuned"),
            );
            return None;
        }
    };
    let Some(slot) = slot else {
        let d = Diagnostic::error(
            "tune-parameter",
            format!("term `{}` has no parameter `{}`", t.name.name, param.name),
            param.span,
        )
        .with_label("not a number of this term")
        .with_secondary(t.span, "the term");
        let what = match &t.shape {
            Shape::Points(_) | Shape::Singletons(_) => {
                "a point list: Xn and Yn are point n's x and y"
            }
            _ => "a shape: Pn is the n-th number as written",
        };
        let d = d.with_note(format!(
            "`{}` is {what}; its parameters: {}",
            t.name.name,
            valid.join(", ")
        ));
        // `P4` of a triangle is a count too far, not a misspelling of `P1`.
        let letter_fits = parsed.is_some_and(|(l, _)| valid.iter().any(|v| v.starts_with(l)));
        diags.push(
            match closest(&param.name, valid.iter().map(String::as_str)) {
                Some(s) if !letter_fits => d.with_note(format!("did you mean `{s}`?")),
                _ => d,
            },
        );
        return None;
    };
    resolved(slot, param, whole, diags)
}

/// Singletons keep no order.
fn unordered(s: Slot<'_>) -> Slot<'_> {
    Slot {
        before: None,
        after: None,
        ..s
    }
}

/// The slot of written parameter `i` of a named shape: triangle and trapezoid vertices
/// are ordered, widths positive, heights degrees, the x values of a `DISCRETE` pair list
/// ordered; the rest (slopes, centres, coefficients) free.
fn named_slot<'a>(spelling: vocab::TermName, args: &'a [Expr], i: usize, prefix: &str) -> Slot<'a> {
    let n = args.len();
    // written index of each canonical position
    let written: Vec<usize> = spelling.to_canonical(&(0..n).collect::<Vec<_>>());
    let canonical = written.iter().position(|&w| w == i).unwrap_or(i);
    let at = |c: usize| (&args[written[c]], format!("{prefix}.P{}", written[c] + 1));
    let free = Slot {
        expr: &args[i],
        before: None,
        after: None,
        note: "",
        domain: Domain::Any,
    };
    let kind = spelling.kind;
    match kind.arity() {
        Arity::Fixed { params, .. } if canonical >= params => Slot {
            domain: Domain::Degree,
            ..free
        },
        Arity::Fixed { .. } => {
            let (vertices, note) = match kind {
                TermKind::Triangle => (3, "the vertices of a triangle are written a <= b <= c"),
                TermKind::Trapezoid => (
                    4,
                    "the vertices of a trapezoid are written a <= b <= c <= d",
                ),
                _ => (0, ""),
            };
            let widths: &[usize] = match kind {
                TermKind::Gaussian
                | TermKind::Bell
                | TermKind::Cosine
                | TermKind::Spike
                | TermKind::HalfWidthCosine => &[1],
                TermKind::GaussianProduct => &[1, 3],
                _ => &[],
            };
            if canonical < vertices {
                Slot {
                    before: (canonical > 0).then(|| at(canonical - 1)),
                    after: (canonical + 1 < vertices).then(|| at(canonical + 1)),
                    note,
                    ..free
                }
            } else if widths.contains(&canonical) {
                Slot {
                    domain: Domain::Positive,
                    ..free
                }
            } else {
                free
            }
        }
        Arity::Pairs { .. } if kind == TermKind::Discrete && i < n - n % 2 => {
            if i.is_multiple_of(2) {
                let pairs = n / 2;
                let k = i / 2;
                Slot {
                    before: (k > 0).then(|| at(i - 2)),
                    after: (k + 1 < pairs).then(|| at(i + 2)),
                    note: "the points of a membership function are ordered by x",
                    ..free
                }
            } else {
                Slot {
                    domain: Domain::Degree,
                    ..free
                }
            }
        }
        Arity::Pairs { height: true, .. } if n % 2 == 1 && i == n - 1 => Slot {
            domain: Domain::Degree,
            ..free
        },
        _ => free,
    }
}

/// Checks that a slot is a finite literal and builds its [`Located`] (block name left empty).
fn resolved(
    slot: Slot<'_>,
    param: &Ident,
    whole: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<Located> {
    let Some((value, span)) = literal(slot.expr) else {
        diags.push(
            Diagnostic::error(
                "tune-parameter",
                format!("`{}` is not a literal number", param.name),
                expr_span(slot.expr),
            )
            .with_label("an expression")
            .with_secondary(whole, "varied here")
            .with_note("write the number itself (e.g. `0.5`) to tune it"),
        );
        return None;
    };
    if !value.is_finite() {
        diags.push(
            Diagnostic::error(
                "tune-parameter",
                format!("`{}` is {value}", param.name),
                span,
            )
            .with_label("not a finite number")
            .with_secondary(whole, "varied here")
            .with_note("an infinite shoulder stays infinite; vary a finite vertex"),
        );
        return None;
    }
    let neighbour = |n: Option<(&Expr, String)>| {
        n.and_then(|(e, path)| literal(e).map(|(value, span)| Neighbour { path, span, value }))
    };
    Some(Located {
        block: String::new(),
        span,
        value,
        before: neighbour(slot.before),
        after: neighbour(slot.after),
        strict: false,
        order_note: slot.note,
        domain: slot.domain,
    })
}

/// `.RANGE.LO` / `.RANGE.HI`: the section's RANGE setting (the last one), else the
/// declaration's. Refused for an input whose terms are written out and that is not
/// `LOCK : RANGE`: its range has no effect on inference.
#[allow(clippy::too_many_arguments)]
fn range(
    section: Option<&VarSection>,
    kind: VarKind,
    decl: Option<&(Expr, Expr)>,
    prefix: &str,
    var: &Ident,
    param: &Ident,
    whole: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<Located> {
    let written = section
        .and_then(|s| setting(s, "RANGE"))
        .and_then(|s| match &s.value {
            Value::Range { lo, hi, .. } => Some((lo, hi)),
            _ => None,
        })
        .or(decl.map(|(lo, hi)| (lo, hi)));
    let Some((lo, hi)) = written else {
        diags.push(
            Diagnostic::error(
                "tune-parameter",
                format!("variable `{}` has no RANGE written", var.name),
                var.span,
            )
            .with_label("no RANGE to tune")
            .with_secondary(whole, "varied here")
            .with_note("write `RANGE := (lo .. hi);` in its section"),
        );
        return None;
    };
    let upper = param.name.to_ascii_uppercase();
    let (expr, other, other_name) = match upper.as_str() {
        "LO" => (lo, hi, "HI"),
        "HI" => (hi, lo, "LO"),
        _ => {
            let d = Diagnostic::error(
                "tune-parameter",
                format!("a RANGE has no `{}`", param.name),
                param.span,
            )
            .with_label("expected LO or HI")
            .with_note("`.RANGE.LO` is the lower end, `.RANGE.HI` the upper end");
            diags.push(match closest(&param.name, ["LO", "HI"]) {
                Some(s) => d.with_note(format!("did you mean `{s}`?")),
                None => d,
            });
            return None;
        }
    };
    let has = |key: &str, word: Option<&str>| {
        section
            .and_then(|s| setting(s, key))
            .is_some_and(|s| match word {
                None => true,
                Some(w) => setting_names(&s.value)
                    .iter()
                    .any(|n| n.eq_ignore_ascii_case(w)),
            })
    };
    let partition = has("PARTITION", None);
    let locked = has("LOCK", Some("RANGE"));
    // An output's range bounds the defuzzifier's integration (and Tsukamoto's inverse).
    if !(partition || locked || kind == VarKind::Output) {
        diags.push(
            Diagnostic::error(
                "tune-parameter",
                format!("the RANGE of `{}` has no effect here", var.name),
                whole,
            )
            .with_label("tuning it would change nothing")
            .with_secondary(expr_span(expr), "this end")
            .with_note(
                "an input's range does not enter inference unless it places a PARTITION or is `LOCK : RANGE`",
            ),
        );
        return None;
    }
    let slot = Slot {
        expr,
        before: None,
        after: None,
        note: "a RANGE is written (lo .. hi) with lo < hi",
        domain: Domain::Any,
    };
    let other = Some((other, format!("{prefix}.{other_name}")));
    let slot = if upper == "LO" {
        Slot {
            after: other,
            ..slot
        }
    } else {
        Slot {
            before: other,
            ..slot
        }
    };
    resolved(slot, param, whole, diags).map(|l| Located { strict: true, ..l })
}

/// The names in a setting's value (`LOCK : RANGE`, `(RANGE, PREVIOUS)`, `METHOD : COG`).
fn setting_names(v: &Value) -> Vec<&str> {
    fn one(v: &Value) -> Option<&str> {
        match v {
            Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => {
                Some(p.segments[0].name.as_str())
            }
            _ => None,
        }
    }
    match v {
        Value::List { items, .. } | Value::Alternatives { items, .. } => {
            items.iter().filter_map(one).collect()
        }
        other => one(other).into_iter().collect(),
    }
}
