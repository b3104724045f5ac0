//! fuzzylite's rule-activation methods as our FCL writes them:
//! `ACTIVATION : General;`, `ACTIVATION : Threshold (">=", 0.5);`, `ACTIVATION : Highest 2;`
//! (a tag with a value or a list, as the FLL importer writes it, or a call).
//!
//! Parameters follow fuzzylite's order and defaults: Threshold takes a comparison
//! (`<`, `<=`, `==`, `!=`, `>=`, `>`; default `>=`) and a threshold (default 0); First and
//! Last take a number of rules (default 1) and a threshold (default 0); Lowest and
//! Highest take a number of rules (default 1). The checker and the lowering both read
//! the setting through [`activation`], so they cannot disagree.

use fcl_lang::ast::{Expr, Span, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::vocab::Activation as Method;
use fcl_runtime::fuzzy::{Activation, Comparison};

use super::number;
use super::suggest::did_you_mean;

/// Reads an `ACTIVATION` value.
pub fn activation(value: &Value) -> Result<Activation, Box<Diagnostic>> {
    let (name, params): (_, Vec<&Value>) = match value {
        Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => (&p.segments[0], Vec::new()),
        Value::Tagged { tag, value, .. } => match value.as_ref() {
            Value::List { items, .. } => (tag, items.iter().collect()),
            single => (tag, vec![single]),
        },
        Value::Call { name, args, .. } => (name, args.iter().collect()),
        other => {
            return Err(bad(
                other.span(),
                "expected an activation method, e.g. `General` or `Highest 2`",
            ));
        }
    };
    let Some(method) = Method::lookup(&name.name) else {
        let known: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        let d = Diagnostic::error(
            Code::UnresolvedMethod,
            format!("`{}` is not an activation method", name.name),
            name.span,
        )
        .with_label("expected an activation method");
        let d = did_you_mean(d, &name.name, known.iter().copied());
        return Err(Box::new(
            d.with_note(format!("known: {}", known.join(", "))),
        ));
    };
    let wanted = method.params();
    if params.len() > wanted.len() {
        return Err(bad(
            params[wanted.len()].span(),
            &format!(
                "{} takes at most {} parameter(s): {}",
                method.name(),
                wanted.len(),
                wanted.join(", ")
            ),
        ));
    }
    let number_at = |i: usize, default: f64| -> Result<f64, Box<Diagnostic>> {
        match params.get(i) {
            None => Ok(default),
            Some(Value::Expr(e)) => number::require_finite(e, "an activation parameter"),
            Some(other) => Err(bad(other.span(), "expected a number")),
        }
    };
    let rules_at = |i: usize| -> Result<usize, Box<Diagnostic>> {
        let n = number_at(i, 1.0)?;
        if n >= 0.0 && n.fract() == 0.0 {
            Ok(n as usize)
        } else {
            Err(bad(params[i].span(), "expected a whole number of rules"))
        }
    };
    Ok(match method {
        Method::General => Activation::General,
        Method::GeneralExact => Activation::GeneralExact,
        Method::Proportional => Activation::Proportional,
        Method::Threshold => {
            // A single parameter is the threshold; two are comparison then threshold.
            let (comparison, value) = match params.as_slice() {
                [] => (Comparison::GreaterThanOrEqual, 0.0),
                [_] => (Comparison::GreaterThanOrEqual, number_at(0, 0.0)?),
                [c, _] => (comparison(c)?, number_at(1, 0.0)?),
                _ => unreachable!("at most two parameters"),
            };
            Activation::Threshold { comparison, value }
        }
        Method::First => Activation::First {
            n: rules_at(0)?,
            threshold: number_at(1, 0.0)?,
        },
        Method::Last => Activation::Last {
            n: rules_at(0)?,
            threshold: number_at(1, 0.0)?,
        },
        Method::Lowest => Activation::Lowest {
            n: rules_at(0)?,
            threshold: 0.0,
        },
        Method::Highest => Activation::Highest {
            n: rules_at(0)?,
            threshold: 0.0,
        },
    })
}

fn comparison(value: &Value) -> Result<Comparison, Box<Diagnostic>> {
    let text = match value {
        Value::Str { text, .. } => text.as_str(),
        other => {
            return Err(bad(
                other.span(),
                "expected a comparison: <, <=, ==, !=, >= or >",
            ));
        }
    };
    Ok(match text {
        "<" => Comparison::LessThan,
        "<=" => Comparison::LessThanOrEqual,
        "==" => Comparison::Equal,
        "!=" => Comparison::NotEqual,
        ">=" => Comparison::GreaterThanOrEqual,
        ">" => Comparison::GreaterThan,
        _ => {
            return Err(bad(
                value.span(),
                "expected a comparison: <, <=, ==, !=, >= or >",
            ));
        }
    })
}

fn bad(span: Span, label: &str) -> Box<Diagnostic> {
    Box::new(
        Diagnostic::error(Code::InvalidSetting, "invalid value for ACTIVATION", span)
            .with_label(label),
    )
}
