//! The CONTROLLER side of a VARY path: the block a controller is defined by, its `ERROR`
//! sign, and the setting `controller.KEY[.TAG]` names in it.

use fcl_lang::ast::{DataBlock, DataItem, Expr, Ident, Setting, Span, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::suggest::closest;

use fcl_compiler::units;
use fcl_experiment::block::ok;
use fcl_experiment::overrides::{TUNABLES, Tunable};
use fcl_experiment::values::{list, quantity};

/// A setting found in a CONTROLLER block, ready to become a tuned parameter.
pub(super) struct Found {
    /// Which setting.
    pub(super) setting: Tunable,
    /// The span of its value, replaced when writing the tuned file.
    pub(super) value_span: Span,
    /// The span of its unit and the unit's SI factor, when written as `number unit`.
    pub(super) unit: Option<(Span, f64)>,
    /// Its current value (SI), the default start.
    pub(super) current: f64,
}

/// The CONTROLLER block called `name` in this file.
pub(super) fn controller_block<'a>(blocks: &[&'a DataBlock], name: &str) -> Option<&'a DataBlock> {
    blocks
        .iter()
        .copied()
        .find(|b| b.kind.name.eq_ignore_ascii_case("CONTROLLER") && b.name.name == name)
}

/// The controller block's `ERROR` sign, as lowering reads it.
pub(super) fn error_sign(block: &DataBlock) -> f64 {
    let measured = block.items.iter().any(|i| match i {
        DataItem::Setting(s) => {
            s.key.segments.len() == 1
                && s.key.segments[0].name.eq_ignore_ascii_case("ERROR")
                && matches!(&s.value, Value::Expr(Expr::Path(p)) if p.segments.len() == 1
                    && p.segments[0].name.eq_ignore_ascii_case("MEASURED_MINUS_SETPOINT"))
        }
        _ => false,
    });
    if measured { 1.0 } else { -1.0 }
}

/// Finds `KEY[.TAG]` (`rest`, written at `span`) in a CONTROLLER block.
pub(super) fn locate(
    block: &DataBlock,
    rest: &[Ident],
    span: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<Found> {
    let (setting, k, t) = tunable(rest, span, diags)?;
    let setting_item = written_setting(block, k, span, diags)?;
    let value = match t {
        None => &setting_item.value,
        Some(t) => tagged_value(setting_item, k, t, span, diags)?,
    };
    let current = ok(quantity(value, setting.dimension()), diags)?;
    let unit = match value {
        Value::Expr(Expr::Number { unit: Some(u), .. }) => {
            units::to_si(u).ok().map(|(s, _)| (u.span, s.apply(1.0)))
        }
        _ => None,
    };
    Some(Found {
        setting,
        value_span: value.span(),
        unit,
        current,
    })
}

/// The tunable setting `KEY[.TAG]` names: the setting, its key and its tag.
fn tunable(
    rest: &[Ident],
    span: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<(Tunable, &'static str, Option<&'static str>)> {
    let key = &rest[0];
    let tag = rest.get(1);
    let found = TUNABLES.iter().find(|(_, k, t)| {
        k.eq_ignore_ascii_case(&key.name)
            && match (t, tag) {
                (Some(t), Some(g)) => t.eq_ignore_ascii_case(&g.name),
                (None, None) => true,
                _ => false,
            }
    });
    if let Some(&found) = found {
        return Some(found);
    }
    let names: Vec<String> = TUNABLES
        .iter()
        .map(|(_, k, t)| t.map_or_else(|| k.to_string(), |t| format!("{k}.{t}")))
        .collect();
    let written = rest
        .iter()
        .map(|s| s.name.as_str())
        .collect::<Vec<_>>()
        .join(".");
    let d = Diagnostic::error(
        Code::TuneParameter,
        format!("`{written}` is not a tunable setting"),
        span,
    )
    .with_label("not a numeric controller setting");
    diags.push(match closest(&written, names.iter().map(String::as_str)) {
        Some(s) => d.with_note(format!("did you mean `{s}`?")),
        None => d.with_note(format!("tunable settings: {}", names.join(", "))),
    });
    None
}

/// The setting `k` as written in the CONTROLLER block.
fn written_setting<'a>(
    block: &'a DataBlock,
    k: &str,
    span: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<&'a Setting> {
    let setting_item = block.items.iter().find_map(|i| match i {
        DataItem::Setting(s)
            if s.key.segments.len() == 1 && s.key.segments[0].name.eq_ignore_ascii_case(k) =>
        {
            Some(s)
        }
        _ => None,
    });
    if setting_item.is_none() {
        diags.push(
            Diagnostic::error(
                Code::TuneParameter,
                format!("CONTROLLER `{}` does not set `{k}`", block.name.name),
                span,
            )
            .with_label("nothing to tune here")
            .with_secondary(block.name.span, "the controller")
            .with_note(
                "only settings written in the CONTROLLER block (and used by its law) can be tuned",
            ),
        );
    }
    setting_item
}

/// The value tagged `t` in the setting `k`'s list (`ALPHA := (P: 1000 N*s/m, ...)`).
fn tagged_value<'a>(
    setting_item: &'a Setting,
    k: &str,
    t: &str,
    span: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<&'a Value> {
    let inner = list(&setting_item.value).iter().find_map(|v| match v {
        Value::Tagged { tag, value, .. } if tag.name.eq_ignore_ascii_case(t) => Some(&**value),
        _ => None,
    });
    if inner.is_none() {
        diags.push(
            Diagnostic::error(Code::TuneParameter, format!("`{k}` has no `{t}`"), span)
                .with_label("nothing to tune here")
                .with_secondary(setting_item.value.span(), "the setting"),
        );
    }
    inner
}
