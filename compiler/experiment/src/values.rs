//! Reading values of data-block settings: quantities with units, names, tagged lists.
//!
//! Each reader turns one [`Value`] into what a key needs, or a [`Diagnostic`] that points
//! at the offending text and says what was expected. Bare numbers are taken to be in SI
//! units already (`KP := 3000;`); written units are converted by [`fcl_compiler::units`] and
//! checked against the dimension the key wants.

use std::borrow::Cow;

use fcl_lang::ast::{BinaryOp, Expr, Ident, Span, UnaryOp, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};

use fcl_compiler::units::{self, Dimension, UnitError};
use fcl_lang::suggest::closest;

/// A number converted to SI, with its dimension and where it was written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantity {
    /// The value in SI units.
    pub value: f64,
    /// Its dimension.
    pub dim: Dimension,
    /// Where it was written.
    pub span: Span,
}

/// Evaluates a constant expression with units: numbers, `+ - * /`, and `^` with an
/// integer exponent. Names are not constants here.
pub fn eval(expr: &Expr) -> Result<Quantity, Diagnostic> {
    match expr {
        Expr::Number { value, unit, span } => {
            let (scale, dim) = match unit {
                None => (units::Scale { num: 1.0, den: 1.0 }, Dimension::NONE),
                Some(u) => units::to_si(u).map_err(|e| unit_error(&e, u.span))?,
            };
            Ok(Quantity {
                value: scale.apply(*value),
                dim,
                span: *span,
            })
        }
        Expr::Unary { op, expr, span } => {
            let q = eval(expr)?;
            match op {
                UnaryOp::Neg => Ok(Quantity {
                    value: -q.value,
                    span: *span,
                    ..q
                }),
                UnaryOp::Plus => Ok(Quantity { span: *span, ..q }),
                UnaryOp::Not => Err(not_a_number(*span)),
            }
        }
        Expr::Binary { op, lhs, rhs, span } => {
            let (a, b) = (eval(lhs)?, eval(rhs)?);
            let combined = |value: f64, dim: Dimension| Quantity {
                value,
                dim,
                span: *span,
            };
            match op {
                BinaryOp::Add | BinaryOp::Sub => {
                    if a.dim != b.dim {
                        return Err(Diagnostic::error(
                            Code::WrongUnit,
                            format!("cannot add {} and {}", a.dim, b.dim),
                            *span,
                        )
                        .with_label("both sides must have the same dimension"));
                    }
                    let v = if *op == BinaryOp::Add {
                        a.value + b.value
                    } else {
                        a.value - b.value
                    };
                    Ok(combined(v, a.dim))
                }
                BinaryOp::Mul => Ok(combined(a.value * b.value, product(a, b, 1, *span)?)),
                BinaryOp::Div => Ok(combined(a.value / b.value, product(a, b, -1, *span)?)),
                BinaryOp::Pow => {
                    if b.dim != Dimension::NONE || b.value.fract() != 0.0 || b.value.abs() > 8.0 {
                        return Err(Diagnostic::error(
                            Code::InvalidNumber,
                            "exponent must be a small whole number",
                            b.span,
                        )
                        .with_label("expected an integer between -8 and 8"));
                    }
                    let n = b.value as i32;
                    let mut dim = Dimension::NONE;
                    for _ in 0..n.unsigned_abs() {
                        let q = Quantity { dim, ..a };
                        dim = product(q, a, n.signum(), *span)?;
                    }
                    Ok(combined(a.value.powi(n), dim))
                }
                _ => Err(not_a_number(*span)),
            }
        }
        Expr::Path(p) => Err(not_a_number(p.span)),
        Expr::Call { span, .. } => Err(not_a_number(*span)),
    }
}

fn product(a: Quantity, b: Quantity, sign: i32, span: Span) -> Result<Dimension, Diagnostic> {
    let exp = |x: i8, y: i8| i8::try_from(i32::from(x) + sign * i32::from(y)).ok();
    match (
        exp(a.dim.mass, b.dim.mass),
        exp(a.dim.length, b.dim.length),
        exp(a.dim.time, b.dim.time),
    ) {
        (Some(m), Some(l), Some(t)) => Ok(Dimension::new(m, l, t)),
        _ => Err(Diagnostic::error(
            Code::WrongUnit,
            "unit power too large",
            span,
        )),
    }
}

fn not_a_number(span: Span) -> Diagnostic {
    Diagnostic::error(Code::TypeMismatch, "expected a number", span)
        .with_label("expected a number, optionally with a unit")
}

fn unit_error(err: &UnitError, span: Span) -> Diagnostic {
    let d = Diagnostic::error(Code::UnknownUnit, err.to_string(), span).with_label("unknown unit");
    match err {
        UnitError::UnknownSymbol {
            suggestion: Some(s),
            ..
        } => d.with_note(format!("did you mean `{s}`?")),
        _ => d.with_note(format!(
            "known units: {}",
            units::known_symbols().collect::<Vec<_>>().join(", ")
        )),
    }
}

/// A finite quantity of dimension `dim`, e.g. a stiffness in N/m.
pub fn quantity(value: &Value, dim: Dimension) -> Result<f64, Diagnostic> {
    let Value::Expr(expr) = value else {
        return Err(not_a_number(value.span()));
    };
    let q = eval(expr)?;
    // A number written without any unit is taken to be in SI units of the wanted
    // dimension (`KP := 3000;`).
    if q.dim != dim && (q.dim != Dimension::NONE || has_unit(expr)) {
        let written = if q.dim == Dimension::NONE {
            "a plain number".to_string()
        } else {
            q.dim.to_string()
        };
        return Err(Diagnostic::error(
            Code::WrongUnit,
            format!("expected a quantity in {dim}, found {written}"),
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
    Ok(q.value)
}

/// Whether a unit is written anywhere in `expr`.
fn has_unit(expr: &Expr) -> bool {
    match expr {
        Expr::Number { unit, .. } => unit.is_some(),
        Expr::Unary { expr, .. } => has_unit(expr),
        Expr::Binary { lhs, rhs, .. } => has_unit(lhs) || has_unit(rhs),
        Expr::Path(_) | Expr::Call { .. } => false,
    }
}

/// A finite quantity that must be strictly positive (masses, stiffnesses, durations).
pub fn positive(value: &Value, dim: Dimension) -> Result<f64, Diagnostic> {
    let v = quantity(value, dim)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(
            Diagnostic::error(Code::OutOfRange, "value must be positive", value.span())
                .with_label("expected a value greater than zero"),
        )
    }
}

/// A finite quantity that must not be negative (damping, gains, transient length).
pub fn non_negative(value: &Value, dim: Dimension) -> Result<f64, Diagnostic> {
    let v = quantity(value, dim)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(
            Diagnostic::error(Code::OutOfRange, "value must not be negative", value.span())
                .with_label("expected zero or more"),
        )
    }
}

/// A non-negative whole number that fits in a `u64` (seeds).
pub fn whole_number(value: &Value) -> Result<u64, Diagnostic> {
    let v = quantity(value, Dimension::NONE)?;
    if v >= 0.0 && v.fract() == 0.0 && v < 2f64.powi(53) {
        Ok(v as u64)
    } else {
        Err(
            Diagnostic::error(Code::InvalidNumber, "expected a whole number", value.span())
                .with_label("expected a non-negative integer below 2^53"),
        )
    }
}

/// A bare name (`paper2018`, `PADE1`).
pub fn ident(value: &Value) -> Result<&Ident, Diagnostic> {
    match value {
        Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => Ok(&p.segments[0]),
        _ => Err(
            Diagnostic::error(Code::TypeMismatch, "expected a name", value.span())
                .with_label("expected a name"),
        ),
    }
}

/// A string literal (file paths).
pub fn string(value: &Value) -> Result<&str, Diagnostic> {
    match value {
        Value::Str { text, .. } => Ok(text),
        _ => Err(Diagnostic::error(
            Code::TypeMismatch,
            "expected a string in double quotes",
            value.span(),
        )
        .with_label("expected \"...\"")),
    }
}

/// The elements of `(a, b, c)`; a single value counts as a one-element list.
pub fn list(value: &Value) -> &[Value] {
    match value {
        Value::List { items, .. } => items,
        other => std::slice::from_ref(other),
    }
}

/// A keyword-like name out of a fixed set, matched case-insensitively; returns its index.
pub fn choice(name: &Ident, what: &str, options: &[&'static str]) -> Result<usize, Diagnostic> {
    if let Some(i) = options
        .iter()
        .position(|o| o.eq_ignore_ascii_case(&name.name))
    {
        return Ok(i);
    }
    let d = Diagnostic::error(
        Code::UnknownName,
        format!("unknown {what} `{}`", name.name),
        name.span,
    )
    .with_label(format!("not a {what}"));
    Err(match closest(&name.name, options.iter().copied()) {
        Some(s) => d.with_note(format!("did you mean `{s}`?")),
        None => d.with_note(format!("expected one of: {}", options.join(", "))),
    })
}

/// One `TAG value` pair of a tagged list, with the tag spelt as declared.
#[derive(Clone, Debug)]
pub struct Tagged<'a> {
    /// The tag as the caller declared it (the source may spell it in another case).
    pub tag: &'static str,
    /// The value: borrowed from the tree, or rebuilt when the grammar read a negative
    /// value as a difference (see [`tagged`]).
    pub value: Cow<'a, Value>,
    /// The whole pair, for diagnostics.
    pub span: Span,
}

/// The `TAG value` pairs of a tagged list such as `(UNSPRUNG 35 kg, SPRING 20.6 kN/m)`,
/// checked against the allowed tags (unknown tags and duplicates are errors).
///
/// `DAMPER -15700 N*s/m` reads as the difference `DAMPER - 15700 N*s/m` to the grammar,
/// and `PITCH (-0.5)` as a constructor call; a tag is neither a value nor a constructor,
/// so both are the tag with its (negative) value, and the key's own range check says
/// what is wrong with it.
pub fn tagged<'a>(
    value: &'a Value,
    allowed: &[&'static str],
) -> Result<Vec<Tagged<'a>>, Diagnostic> {
    let mut out: Vec<Tagged<'a>> = Vec::new();
    for item in list(value) {
        let (tag, value, span) = match item {
            Value::Tagged {
                tag, value, span, ..
            } => (tag, Cow::Borrowed(&**value), *span),
            _ => match misread_tagged(item, allowed) {
                Some(found) => found,
                None => {
                    return Err(Diagnostic::error(
                        Code::TypeMismatch,
                        "expected `TAG value`",
                        item.span(),
                    )
                    .with_label(format!(
                        "expected one of {} and a value",
                        allowed.join(", ")
                    )));
                }
            },
        };
        let i = choice(tag, "field", allowed)?;
        if let Some(first) = out.iter().find(|t| t.tag == allowed[i]).map(|t| t.span) {
            return Err(Diagnostic::error(
                Code::DuplicateKey,
                format!("`{}` given twice", allowed[i]),
                tag.span,
            )
            .with_label("given again here")
            .with_secondary(first, "first given here"));
        }
        out.push(Tagged {
            tag: allowed[i],
            value,
            span,
        });
    }
    Ok(out)
}

/// A tagged pair the grammar read as something else, with a known tag: `TAG - value`
/// (as it reads `TAG -value`) is the tag and the negated value, `TAG (value)` the tag and
/// the value.
fn misread_tagged<'a>(
    item: &'a Value,
    allowed: &[&'static str],
) -> Option<(&'a Ident, Cow<'a, Value>, Span)> {
    let known = |tag: &Ident| allowed.iter().any(|a| a.eq_ignore_ascii_case(&tag.name));
    let (lhs, rhs, span) = match item {
        Value::Call { name, args, span } => {
            return match args.as_slice() {
                [one] if known(name) => Some((name, Cow::Borrowed(one), *span)),
                _ => None,
            };
        }
        Value::Expr(Expr::Binary {
            op: BinaryOp::Sub,
            lhs,
            rhs,
            span,
        }) => (lhs, rhs, span),
        _ => return None,
    };
    let Expr::Path(path) = &**lhs else {
        return None;
    };
    let [tag] = path.segments.as_slice() else {
        return None;
    };
    known(tag).then_some(())?;
    // The caret of a later range error goes under the value, where the sign was meant.
    let span_of_value = rhs.span();
    let negated = match &**rhs {
        // A number keeps its unit: `-15700 N*s/m`.
        Expr::Number { value, unit, .. } => Expr::Number {
            value: -value,
            unit: unit.clone(),
            span: span_of_value,
        },
        other => Expr::Unary {
            op: UnaryOp::Neg,
            expr: Box::new(other.clone()),
            span: span_of_value,
        },
    };
    Some((tag, Cow::Owned(Value::Expr(negated)), *span))
}
