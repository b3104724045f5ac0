//! The right-hand side of a TARGET or SUBJECT_TO: a [`Bound`], linear in `PASSIVE` and
//! `LQ`.

use fcl_lang::ast::{BinaryOp, Expr, UnaryOp};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::suggest::closest;

use super::{Bound, path_text};
use fcl_compiler::units::Dimension;
use fcl_experiment::values::eval;

/// A bound: constants (in the metric's unit, or bare SI), `PASSIVE`, `+ - *` and `/` by a
/// number.
pub(super) fn bound(e: &Expr, dim: Dimension) -> Result<Bound, Diagnostic> {
    if !mentions_symbol(e) {
        return constant(e, dim);
    }
    let number = |x: &Expr| -> Result<f64, Diagnostic> {
        let q = eval(x)?;
        if q.dim != Dimension::NONE {
            return Err(
                Diagnostic::error(Code::WrongUnit, "expected a plain number", q.span)
                    .with_label("a factor on PASSIVE or LQ has no unit"),
            );
        }
        factor(q.value, q.span, false)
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
                let divisor = number(rhs)?;
                let k = factor(divisor, rhs.span(), true)?;
                Ok(scale(bound(lhs, dim)?, k))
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

/// A bound without symbols: a finite constant in the metric's unit, or bare SI.
fn constant(e: &Expr, dim: Dimension) -> Result<Bound, Diagnostic> {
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
    Ok(Bound {
        constant: q.value,
        passive: 0.0,
        lq: 0.0,
    })
}

/// A constant factor `value` (written at `span`) of a bound or an objective, as the
/// multiplier it stands for: itself, or its reciprocal when it is a `divisor`. Refused
/// unless the multiplier is finite, so that the solver never sees an infinite or NaN
/// coefficient (`RMS(vertical) / 0` once ended in "QP subproblem was not solved").
pub(super) fn factor(
    value: f64,
    span: fcl_lang::ast::Span,
    divisor: bool,
) -> Result<f64, Diagnostic> {
    if !value.is_finite() {
        return Err(
            Diagnostic::error(Code::InvalidNumber, "value must be finite", span)
                .with_label("NaN and infinity are not allowed here"),
        );
    }
    if divisor && value == 0.0 {
        return Err(
            Diagnostic::error(Code::DivisionByZero, "division by zero", span)
                .with_label("this divisor is 0")
                .with_note("the weight of what it divides would be infinite; see docs/numbers.md"),
        );
    }
    let k = if divisor { 1.0 / value } else { value };
    if !k.is_finite() {
        return Err(Diagnostic::error(
            Code::DivisionByZero,
            "division by a number too small",
            span,
        )
        .with_label(format!("1 / {value:e} overflows"))
        .with_note("the weight of what it divides would be infinite; see docs/numbers.md"));
    }
    Ok(k)
}

/// `b` times `k`.
fn scale(b: Bound, k: f64) -> Bound {
    Bound {
        constant: k * b.constant,
        passive: k * b.passive,
        lq: k * b.lq,
    }
}

/// `PASSIVE` or `LQ` (case-insensitive), the two symbols a bound may use.
pub(super) fn symbol(p: &fcl_lang::ast::Path) -> Option<&'static str> {
    match p.segments.as_slice() {
        [one] => ["PASSIVE", "LQ"]
            .into_iter()
            .find(|s| s.eq_ignore_ascii_case(&one.name)),
        _ => None,
    }
}

/// Whether `e` mentions `PASSIVE` or `LQ` anywhere.
fn mentions_symbol(e: &Expr) -> bool {
    match e {
        Expr::Path(p) => symbol(p).is_some(),
        Expr::Unary { expr, .. } => mentions_symbol(expr),
        Expr::Binary { lhs, rhs, .. } => mentions_symbol(lhs) || mentions_symbol(rhs),
        Expr::Number { .. } | Expr::Call { .. } => false,
    }
}

/// `e` is neither a number nor a symbol a bound may use.
fn unknown_in_bound(e: &Expr) -> Diagnostic {
    let d = Diagnostic::error(
        Code::TuneBound,
        "expected a number, PASSIVE or LQ",
        e.span(),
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
