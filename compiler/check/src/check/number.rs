//! Constant numbers in fuzzy blocks: term parameters, ranges, weights, defaults.
//!
//! Fuzzy blocks carry plain numbers: no units, no names. A parameter may still be written
//! as a small constant expression (`-0.5`, `2*0.25`), which is folded here. What a
//! non-finite value means depends on where it is written, so folding returns the value
//! and leaves the NaN/inf policy to the caller ([`require_finite`]).

use fcl_lang::ast::{BinaryOp, Expr, UnaryOp};
use fcl_lang::diagnostic::{Code, Diagnostic};

/// Folds a constant expression to a number, or says why it is not one.
pub fn eval(expr: &Expr) -> Result<f64, Box<Diagnostic>> {
    match expr {
        Expr::Number { value, unit, span } => match unit {
            None => Ok(*value),
            Some(unit) => Err(Box::new(Diagnostic::error(
                Code::InvalidNumber,
                "units are not allowed in a fuzzy block",
                unit.span,
            )
            .with_label("expected a plain number")
            .with_note(format!(
                "fuzzy variables are unitless; write `{value}` and scale the signal where it is produced"
            ))
            .with_secondary(*span, "in this number"))),
        },
        Expr::Unary { op, expr: inner, span } => {
            let value = eval(inner)?;
            match op {
                UnaryOp::Neg => Ok(-value),
                UnaryOp::Plus => Ok(value),
                UnaryOp::Not => Err(Box::new(not_a_number(*span))),
            }
        }
        Expr::Binary { op, lhs, rhs, span } => {
            let (a, b) = (eval(lhs)?, eval(rhs)?);
            match op {
                BinaryOp::Add => Ok(a + b),
                BinaryOp::Sub => Ok(a - b),
                BinaryOp::Mul => Ok(a * b),
                BinaryOp::Div => Ok(a / b),
                BinaryOp::Rem => Ok(a % b),
                BinaryOp::Pow => Ok(a.powf(b)),
                _ => Err(Box::new(not_a_number(*span))),
            }
        }
        Expr::Path(path) => Err(Box::new(not_a_number(path.span))),
        Expr::Call { span, .. } => Err(Box::new(not_a_number(*span))),
    }
}

/// Folds `expr` and rejects NaN and infinities, naming `what` the number is for.
pub fn require_finite(expr: &Expr, what: &str) -> Result<f64, Box<Diagnostic>> {
    let value = eval(expr)?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Box::new(non_finite(expr, value, what)))
    }
}

/// The diagnostic for a NaN or infinite `value` where `what` must be finite.
pub fn non_finite(expr: &Expr, value: f64, what: &str) -> Diagnostic {
    let shown = if value.is_nan() {
        "NaN"
    } else if value > 0.0 {
        "+inf"
    } else {
        "-inf"
    };
    Diagnostic::error(
        Code::InvalidNumber,
        format!("{what} must be a finite number, not {shown}"),
        expr.span(),
    )
    .with_label("expected a finite number")
    .with_note(
        "non-finite values are allowed only in DEFAULT (`nan`, `inf`), as Triangle and \
         Trapezoid feet (shoulders) and as Binary's direction",
    )
}

fn not_a_number(span: fcl_lang::ast::Span) -> Diagnostic {
    Diagnostic::error(Code::InvalidNumber, "expected a number here", span)
        .with_label("expected a constant number")
}

#[cfg(test)]
mod tests {
    use super::*;
    use fcl_lang::ast::Span;

    fn num(value: f64) -> Expr {
        Expr::Number {
            value,
            unit: None,
            span: Span::new(0, 1),
        }
    }

    #[test]
    fn folds_negation_and_arithmetic() {
        let e = Expr::Binary {
            op: BinaryOp::Mul,
            lhs: Box::new(Expr::Unary {
                op: UnaryOp::Neg,
                expr: Box::new(num(2.0)),
                span: Span::new(0, 2),
            }),
            rhs: Box::new(num(0.25)),
            span: Span::new(0, 6),
        };
        assert_eq!(eval(&e).unwrap(), -0.5);
    }

    #[test]
    fn non_finite_values_are_named() {
        let d = require_finite(&num(f64::NAN), "a term parameter").unwrap_err();
        assert_eq!(d.code, Code::InvalidNumber);
        assert!(d.message.contains("not NaN"), "{}", d.message);
        let d = require_finite(&num(f64::NEG_INFINITY), "x").unwrap_err();
        assert!(d.message.contains("-inf"));
    }
}
