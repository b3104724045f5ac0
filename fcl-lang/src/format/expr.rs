//! Expressions, values, conditions and shapes → canonical text.
//!
//! The tree has no parenthesis nodes, so parentheses are put back from precedence: just
//! where the parser needs them to rebuild the same tree, and nowhere else.

use crate::ast::*;

/// Binding strength of an expression's outermost operator; higher binds tighter.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    Compare,
    Sum,
    Product,
    Prefix,
    Power,
    Atom,
}

fn prec(e: &Expr) -> Prec {
    match e {
        Expr::Binary { op, .. } => match op {
            BinaryOp::Add | BinaryOp::Sub => Prec::Sum,
            BinaryOp::Mul | BinaryOp::Div | BinaryOp::Rem => Prec::Product,
            BinaryOp::Pow => Prec::Power,
            // The grammar has no logical operators in expressions; print them at the
            // loosest level so that they are at least parenthesised when nested.
            _ => Prec::Compare,
        },
        Expr::Unary { .. } => Prec::Prefix,
        Expr::Number { .. } | Expr::Path(_) | Expr::Call { .. } => Prec::Atom,
    }
}

/// `e` printed, parenthesised unless it binds at least as tightly as `min`.
fn expr_at(e: &Expr, min: Prec) -> String {
    if prec(e) >= min {
        expr(e)
    } else {
        format!("({})", expr(e))
    }
}

/// An expression in canonical form.
pub(crate) fn expr(e: &Expr) -> String {
    match e {
        Expr::Number { value, unit, .. } => match unit {
            Some(u) if !u.factors.is_empty() => format!("{} {}", number(*value), unit_text(u)),
            _ => number(*value),
        },
        Expr::Path(p) => path(p),
        Expr::Call { name, args, .. } => {
            let args: Vec<String> = args.iter().map(expr).collect();
            format!("{}({})", name.name, args.join(", "))
        }
        Expr::Unary {
            op, expr: inner, ..
        } => {
            let sign = match op {
                UnaryOp::Neg => "-",
                UnaryOp::Plus => "+",
                UnaryOp::Not => "!",
            };
            // Prefix operators stack without parentheses (`- -x`), so that a chain of
            // them never becomes a tower of parentheses past the nesting bound.
            let text = match &**inner {
                Expr::Unary { .. } => expr(inner),
                _ => expr_at(inner, Prec::Power),
            };
            // `-5`, `-5 kg ^ 2` and `-inf` would read back with the sign in the literal,
            // not as negation: a blank keeps the sign an operator.
            if *op != UnaryOp::Not && starts_a_literal(&text) {
                format!("{sign} {text}")
            } else {
                format!("{sign}{text}")
            }
        }
        Expr::Binary { op, lhs, rhs, .. } => {
            let (sym, l, r) = match op {
                BinaryOp::Add => ("+", Prec::Sum, Prec::Product),
                BinaryOp::Sub => ("-", Prec::Sum, Prec::Product),
                BinaryOp::Mul => ("*", Prec::Product, Prec::Prefix),
                BinaryOp::Div => ("/", Prec::Product, Prec::Prefix),
                BinaryOp::Rem => ("%", Prec::Product, Prec::Prefix),
                BinaryOp::Pow => ("^", Prec::Atom, Prec::Prefix),
                BinaryOp::Lt => ("<", Prec::Sum, Prec::Sum),
                BinaryOp::Le => ("<=", Prec::Sum, Prec::Sum),
                BinaryOp::Gt => (">", Prec::Sum, Prec::Sum),
                BinaryOp::Ge => (">=", Prec::Sum, Prec::Sum),
                BinaryOp::Eq => ("==", Prec::Sum, Prec::Sum),
                BinaryOp::Ne => ("!=", Prec::Sum, Prec::Sum),
                BinaryOp::And => ("&&", Prec::Sum, Prec::Sum),
                BinaryOp::Or => ("||", Prec::Sum, Prec::Sum),
            };
            format!("{} {sym} {}", expr_at(lhs, l), expr_at(rhs, r))
        }
    }
}

/// Whether a sign written directly before `text` would be read as part of a number
/// literal (the grammar's `prefix_op` rule, mirrored): a digit, a `.` or a whole `inf`.
fn starts_a_literal(text: &str) -> bool {
    let lower = text.to_ascii_lowercase();
    text.starts_with(|c: char| c.is_ascii_digit() || c == '.')
        || (lower.starts_with("inf")
            && !lower[3..].starts_with(|c: char| c.is_ascii_alphanumeric() || c == '_'))
}

/// An expression where only an atom may stand (a named shape's argument).
pub(crate) fn atom(e: &Expr) -> String {
    expr_at(e, Prec::Atom)
}

/// The shortest text that reads back as the same `f64`.
pub(crate) fn number(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.to_string()
    } else if v != 0.0 && !(1e-4..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn unit_text(u: &Unit) -> String {
    let mut out = String::new();
    for (i, f) in u.factors.iter().enumerate() {
        let (sep, power) = if f.power < 0 {
            ("/", -(f.power as i64))
        } else {
            ("*", f.power as i64)
        };
        if i == 0 {
            if f.power < 0 {
                out.push_str("1/");
            }
        } else {
            out.push_str(sep);
        }
        out.push_str(&f.symbol);
        if power != 1 {
            out.push_str(&format!("^{power}"));
        }
    }
    out
}

/// A dotted name.
pub(crate) fn path(p: &Path) -> String {
    let segs: Vec<&str> = p.segments.iter().map(|s| s.name.as_str()).collect();
    segs.join(".")
}

/// A setting's or a list element's value.
pub(crate) fn value(v: &Value) -> String {
    match v {
        Value::Expr(e) => expr(e),
        Value::Range { lo, hi, .. } => format!("({} .. {})", expr(lo), expr(hi)),
        Value::List { items, .. } => match items.as_slice() {
            // `(x)` would read back as a parenthesised expression.
            [one @ Value::Expr(_)] => format!("({},)", value(one)),
            _ => format!("({})", list(items)),
        },
        Value::Tagged { tag, value: v, .. } => format!("{} {}", tag.name, value(v)),
        // The space keeps it a constructor call, not a function call expression.
        Value::Call { name, args, .. } => format!("{} ({})", name.name, list(args)),
        Value::Alternatives { items, .. } => {
            let parts: Vec<String> = items.iter().map(value).collect();
            parts.join(" | ")
        }
        Value::Str { text, .. } => format!("\"{text}\""),
    }
}

fn list(items: &[Value]) -> String {
    let parts: Vec<String> = items.iter().map(value).collect();
    parts.join(", ")
}

/// A membership function.
pub(crate) fn shape(s: &Shape) -> String {
    match s {
        Shape::Points(ps) => points(ps),
        Shape::Singletons(ps) => format!("SINGLETONS {}", points(ps)),
        // `f(x)` alone would read back as the named shape `f` with argument `x`.
        Shape::Singleton(e @ Expr::Call { .. }) => format!("({})", expr(e)),
        Shape::Singleton(e) => expr(e),
        Shape::Named { kind, args } => {
            let mut out = kind.name.clone();
            let mut prev = String::new();
            for a in args {
                let mut text = atom(a);
                if would_read_as_unit(&prev, &text) {
                    text = format!("({text})");
                }
                out.push(' ');
                out.push_str(&text);
                prev = text;
            }
            out
        }
        Shape::Function(e) => format!("FUNCTION {}", expr(e)),
    }
}

/// Whether `next`, written after `prev` with a blank between, would be read as the unit of
/// a number that `prev` ends with (`Cosine 3 u` is the unit `u`, not the argument `u`).
/// The caller then parenthesises `next`.
pub(crate) fn would_read_as_unit(prev: &str, next: &str) -> bool {
    let lower = prev.to_ascii_lowercase();
    let ends_with_number = prev.ends_with(|c: char| c.is_ascii_digit())
        || lower.ends_with("nan")
        || lower.ends_with("inf");
    if !ends_with_number {
        return false;
    }
    let word_len = next
        .find(|c: char| !c.is_ascii_alphabetic())
        .unwrap_or(next.len());
    let word = &next[..word_len];
    let ends_word = !next[word_len..].starts_with(|c: char| c.is_ascii_alphanumeric() || c == '_');
    const NEVER_UNITS: [&str; 19] = [
        "INF",
        "NAN",
        "FROM",
        "IN",
        "TO",
        "BY",
        "USING",
        "STEP",
        "IF",
        "THEN",
        "IS",
        "AND",
        "OR",
        "NOT",
        "WITH",
        "RULE",
        "RULETABLE",
        "END_RULEBLOCK",
        "END_RULETABLE",
    ];
    word_len > 0 && ends_word && !NEVER_UNITS.iter().any(|w| w.eq_ignore_ascii_case(word))
}

fn points(ps: &[Point]) -> String {
    let parts: Vec<String> = ps
        .iter()
        .map(|p| format!("({}, {})", expr(&p.x), expr(&p.y)))
        .collect();
    parts.join(" ")
}

/// A rule antecedent.
///
/// Only the parentheses the parser needs are written, and one pair more for the reader:
/// around an AND inside an OR, when neither needs any of its own. So the output never
/// nests deeper than the input did (or one level, for a flat condition), and formatting
/// cannot push a valid rule past the nesting bound.
pub(crate) fn condition(c: &Condition) -> String {
    condition_in(c, true)
}

/// `c` printed; `top` says whether no parentheses enclose it yet.
fn condition_in(c: &Condition, top: bool) -> String {
    match c {
        Condition::Is {
            var,
            negated,
            hedges,
            term,
            ..
        } => {
            let mut out = format!("{} IS ", var.name);
            if *negated {
                out.push_str("NOT ");
            }
            for h in hedges {
                out.push_str(&h.name);
                out.push(' ');
            }
            out.push_str(&term.name);
            out
        }
        // OR and AND associate to the left; AND binds tighter.
        Condition::Or(a, b, _) => {
            let lhs = match **a {
                Condition::And(..) if top && flat(a) => format!("({})", condition_in(a, false)),
                _ => condition_in(a, top),
            };
            let rhs = match **b {
                Condition::Or(..) => format!("({})", condition_in(b, false)),
                Condition::And(..) if top && flat(b) => format!("({})", condition_in(b, false)),
                _ => condition_in(b, top),
            };
            format!("{lhs} OR {rhs}")
        }
        Condition::And(a, b, _) => {
            let lhs = match **a {
                Condition::Or(..) => format!("({})", condition_in(a, false)),
                _ => condition_in(a, top),
            };
            let rhs = match **b {
                Condition::Or(..) | Condition::And(..) => format!("({})", condition_in(b, false)),
                _ => condition_in(b, top),
            };
            format!("{lhs} AND {rhs}")
        }
        Condition::Not(a, _) => match **a {
            Condition::Is { .. } | Condition::Not(..) => format!("NOT {}", condition_in(a, top)),
            _ => format!("NOT ({})", condition_in(a, false)),
        },
    }
}

/// Whether `c` prints without parentheses of its own: a left-leaning chain of ANDs over
/// clauses and NOT clauses.
fn flat(c: &Condition) -> bool {
    match c {
        Condition::Is { .. } => true,
        Condition::And(a, b, _) => {
            flat(a) && matches!(**b, Condition::Is { .. } | Condition::Not(..)) && flat(b)
        }
        Condition::Not(a, _) => matches!(**a, Condition::Is { .. } | Condition::Not(..)) && flat(a),
        Condition::Or(..) => false,
    }
}

/// One consequent.
pub(crate) fn conclusion(c: &Conclusion) -> String {
    let mut out = format!("{} IS ", c.var.name);
    for h in &c.hedges {
        out.push_str(&h.name);
        out.push(' ');
    }
    out.push_str(&c.term.name);
    if let Some(w) = &c.weight {
        out.push_str(" WITH ");
        out.push_str(&weight(w));
    }
    out
}

/// A weight after `WITH`, which the grammar reads as a prefixed power.
pub(crate) fn weight(w: &Expr) -> String {
    expr_at(w, Prec::Prefix)
}
