//! Function terms (`TERM fx := Function sin(inputX)/inputX;`) as runtime expressions.
//!
//! The parser gives a Function term's formula as an [`ast::Expr`]; the runtime evaluates
//! an index-based [`fcl_runtime::fuzzy::expr::Expr`]. This module converts one into the
//! other, resolving variable names through a caller-supplied lookup, so the checker (to
//! report bad formulas) and the lowering (to build them) share one definition of what a
//! formula may contain: numbers, the block's variables, `x` (the term's argument), the
//! constants `pi` and `e` (a variable of that name wins), `+ - * / % ^`, and fuzzylite's
//! one- and two-argument functions (`sin`, `fabs`, `pow`, `atan2`, `min`, ...).

use fcl_lang::ast::{self, BinaryOp, UnaryOp};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_runtime::fuzzy::expr::{self as rt, Function1, Function2};

/// What a variable name in a formula refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarRef {
    /// The `i`-th input variable.
    Input(usize),
    /// The `i`-th output variable.
    Output(usize),
}

/// A variable lookup: what a formula's name refers to, if it is one of the block's
/// variables.
pub type Lookup<'a> = &'a dyn Fn(&str) -> Option<VarRef>;

/// Converts a formula, resolving variable names with `lookup`.
pub fn to_runtime(expr: &ast::Expr, lookup: Lookup<'_>) -> Result<rt::Expr, Box<Diagnostic>> {
    Ok(match expr {
        ast::Expr::Number {
            value, unit: None, ..
        } => rt::Expr::Number(*value),
        ast::Expr::Number {
            unit: Some(unit), ..
        } => {
            return Err(invalid(
                unit.span,
                "a formula cannot carry units",
                "expected a plain number",
            ));
        }
        ast::Expr::Path(path) => name_to_runtime(path, lookup)?,
        ast::Expr::Unary {
            op,
            expr: inner,
            span,
        } => match op {
            UnaryOp::Neg => rt::Expr::Neg(Box::new(to_runtime(inner, lookup)?)),
            UnaryOp::Plus => to_runtime(inner, lookup)?,
            UnaryOp::Not => {
                return Err(invalid(
                    *span,
                    "logical `not` has no meaning in a formula",
                    "expected arithmetic",
                ));
            }
        },
        ast::Expr::Binary { op, lhs, rhs, span } => rt::Expr::Binary(
            arithmetic(*op, *span)?,
            Box::new(to_runtime(lhs, lookup)?),
            Box::new(to_runtime(rhs, lookup)?),
        ),
        ast::Expr::Call { name, args, span } => call_to_runtime(name, args, *span, lookup)?,
    })
}

/// A name in a formula: one of the block's variables, else `x`, `pi` or `e`.
fn name_to_runtime(path: &ast::Path, lookup: Lookup<'_>) -> Result<rt::Expr, Box<Diagnostic>> {
    let [name] = path.segments.as_slice() else {
        return Err(invalid(
            path.span,
            "dotted names have no meaning in a formula",
            "expected a variable",
        ));
    };
    Ok(match lookup(&name.name) {
        Some(VarRef::Input(i)) => rt::Expr::Input(i),
        Some(VarRef::Output(i)) => rt::Expr::Output(i),
        None => match name.name.as_str() {
            "x" => rt::Expr::X,
            "pi" => rt::Expr::Number(std::f64::consts::PI),
            "e" => rt::Expr::Number(std::f64::consts::E),
            _ => {
                return Err(Box::new(
                    Diagnostic::error(
                        Code::UnresolvedVariable,
                        format!("no variable `{}` in this function block", name.name),
                        name.span,
                    )
                    .with_label("expected a variable, `x`, `pi` or `e`"),
                ));
            }
        },
    })
}

/// The runtime's arithmetic operator for `op`; comparisons and logic are errors.
fn arithmetic(op: BinaryOp, span: ast::Span) -> Result<rt::BinaryOp, Box<Diagnostic>> {
    Ok(match op {
        BinaryOp::Add => rt::BinaryOp::Add,
        BinaryOp::Sub => rt::BinaryOp::Sub,
        BinaryOp::Mul => rt::BinaryOp::Mul,
        BinaryOp::Div => rt::BinaryOp::Div,
        BinaryOp::Rem => rt::BinaryOp::Rem,
        BinaryOp::Pow => rt::BinaryOp::Pow,
        _ => {
            return Err(invalid(
                span,
                "comparisons and logic have no meaning in a formula",
                "expected arithmetic (+ - * / % ^)",
            ));
        }
    })
}

/// A call of one of fuzzylite's one- or two-argument functions (names case-insensitive).
fn call_to_runtime(
    name: &ast::Ident,
    args: &[ast::Expr],
    span: ast::Span,
    lookup: Lookup<'_>,
) -> Result<rt::Expr, Box<Diagnostic>> {
    let lower = name.name.to_ascii_lowercase();
    Ok(
        match (
            Function1::from_name(&lower),
            Function2::from_name(&lower),
            args,
        ) {
            (Some(f), _, [a]) => rt::Expr::Call1(f, Box::new(to_runtime(a, lookup)?)),
            (_, Some(f), [a, b]) => rt::Expr::Call2(
                f,
                Box::new(to_runtime(a, lookup)?),
                Box::new(to_runtime(b, lookup)?),
            ),
            (f1, Some(_), _) | (f1 @ Some(_), _, _) => {
                let wanted = if f1.is_some() { 1 } else { 2 };
                return Err(invalid(
                    span,
                    format!(
                        "`{}` takes {wanted} argument(s), not {}",
                        name.name,
                        args.len()
                    ),
                    format!("expected {wanted} argument(s)"),
                ));
            }
            (None, None, _) => {
                let d = invalid(
                    name.span,
                    format!("unknown function `{}`", name.name),
                    "expected a known function",
                );
                return Err(Box::new(d.with_note(KNOWN_FUNCTIONS)));
            }
        },
    )
}

/// The note of an unknown function: the functions a formula may call.
const KNOWN_FUNCTIONS: &str = "known: abs fabs sin cos tan asin acos atan sinh cosh tanh exp \
    log log10 sqrt floor ceil round, and atan2 pow fmod min max";

fn invalid(
    span: ast::Span,
    message: impl Into<String>,
    label: impl Into<String>,
) -> Box<Diagnostic> {
    Box::new(Diagnostic::error(Code::InvalidFunction, message, span).with_label(label))
}

/// The span of the formula, for callers reporting about it as a whole.
pub fn span(expr: &ast::Expr) -> ast::Span {
    expr.span()
}

#[cfg(test)]
mod tests {
    use super::*;
    use ast::{Expr, Ident, Path, Span};

    fn name(n: &str) -> Expr {
        let ident = Ident {
            name: n.to_string(),
            span: Span::new(0, n.len()),
        };
        Expr::Path(Path {
            segments: vec![ident],
            span: Span::new(0, n.len()),
        })
    }

    fn lookup(n: &str) -> Option<VarRef> {
        match n {
            "inputX" => Some(VarRef::Input(0)),
            "y" => Some(VarRef::Output(1)),
            _ => None,
        }
    }

    #[test]
    fn sin_x_over_x_evaluates() {
        let call = Expr::Call {
            name: Ident {
                name: "sin".into(),
                span: Span::new(0, 3),
            },
            args: vec![name("inputX")],
            span: Span::new(0, 10),
        };
        let e = Expr::Binary {
            op: BinaryOp::Div,
            lhs: Box::new(call),
            rhs: Box::new(name("inputX")),
            span: Span::new(0, 17),
        };
        let rt = to_runtime(&e, &lookup).unwrap();
        let v = rt.eval(0.0, &[2.0], &[]);
        assert!((v - 2f64.sin() / 2.0).abs() < 1e-15);
    }

    #[test]
    fn outputs_constants_and_unknowns() {
        assert_eq!(
            to_runtime(&name("y"), &lookup).unwrap(),
            rt::Expr::Output(1)
        );
        assert_eq!(to_runtime(&name("x"), &lookup).unwrap(), rt::Expr::X);
        assert_eq!(
            to_runtime(&name("pi"), &lookup).unwrap(),
            rt::Expr::Number(std::f64::consts::PI)
        );
        let d = to_runtime(&name("nope"), &lookup).unwrap_err();
        assert_eq!(d.code, Code::UnresolvedVariable);
        let bad = Expr::Call {
            name: Ident {
                name: "sinx".into(),
                span: Span::new(0, 4),
            },
            args: vec![],
            span: Span::new(0, 6),
        };
        assert_eq!(
            to_runtime(&bad, &lookup).unwrap_err().code,
            Code::InvalidFunction
        );
    }
}
