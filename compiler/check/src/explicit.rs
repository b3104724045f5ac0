//! Writing out the settings a model leaves to its dialect, for `fcl convert` to FLL and FIS.
//!
//! Our lowering reads a `DEFUZZIFY` without `RANGE` the jFuzzyLogic way (range from the
//! terms' universe, 1000 samples, `ACCU : SUM`) and one with a `RANGE` the fuzzylite way
//! (100 samples, `MAX`); an input without `RANGE` gets its terms' universe. FLL and FIS
//! always state a range, so a converted model would be read the fuzzylite way and evaluate
//! differently, or, with `range: -inf inf`, not load at all. [`spell_out`] writes the
//! values the lowering chose (range, method, resolution, accumulation) into every section
//! that left them out, so the converted file states them and evaluates the same.

use fcl_lang::ast::{self, Expr, FbMember, File, Item, Setting, Span, Value, VarItem, VarSection};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::vocab::{self, DefuzzifierKind};
use fcl_runtime::fuzzy::{Defuzzifier, OutputVariable, SNorm};

use crate::check::scope::is_key;
use crate::lower::Compiled;

/// The desugared `file` with every range, integral resolution and accumulation the
/// lowering derived written into the sections that left them out. `compiled` is
/// `lower_file(file)`: one system per function block, in order. A variable whose terms
/// give no range of positive width (and whose range is read: an input, or an output with
/// an integral defuzzifier or a locked range) is refused with `underivable-range`.
pub fn spell_out(file: &File, compiled: &Compiled) -> Result<File, Vec<Diagnostic>> {
    let mut out = file.clone();
    let mut errors = Vec::new();
    let blocks = out.items.iter_mut().filter_map(|item| match item {
        Item::FunctionBlock(b) => Some(b),
        _ => None,
    });
    for (block, system) in blocks.zip(&compiled.systems) {
        errors.extend(without_section(block));
        for member in &mut block.members {
            match member {
                FbMember::Fuzzify(section) => {
                    let Some(v) = system.inputs.iter().find(|v| v.name == section.var.name) else {
                        continue;
                    };
                    if !has(section, "RANGE") {
                        match range(section, v.min, v.max, true) {
                            Ok(s) => section.items.insert(0, VarItem::Setting(s)),
                            Err(d) => errors.push(d),
                        }
                    }
                }
                FbMember::Defuzzify(section) => {
                    let Some(v) = system.outputs.iter().find(|v| v.name == section.var.name) else {
                        continue;
                    };
                    if let Err(d) = output(section, v) {
                        errors.push(d);
                    }
                }
                _ => {}
            }
        }
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(errors)
    }
}

/// The refusals for inputs and outputs declared without a range and without a section to
/// derive one from (no terms: fuzzylite would need a range, and FLL/FIS have no other
/// place for one).
fn without_section(block: &ast::FunctionBlock) -> Vec<Diagnostic> {
    let sectioned: Vec<&str> = block
        .members
        .iter()
        .filter_map(|m| match m {
            FbMember::Fuzzify(s) | FbMember::Defuzzify(s) => Some(s.var.name.as_str()),
            _ => None,
        })
        .collect();
    block
        .members
        .iter()
        .filter_map(|m| match m {
            FbMember::Vars(v) if v.kind != ast::VarKind::Local => Some(&v.decls),
            _ => None,
        })
        .flatten()
        .filter(|d| d.range.is_none() && !sectioned.contains(&d.name.name.as_str()))
        .map(|d| {
            Diagnostic::error(
                Code::UnderivableRange,
                format!(
                    "`{}` has no RANGE and no terms to derive one from",
                    d.name.name
                ),
                d.name.span,
            )
            .with_label("needs a RANGE to be converted")
            .with_note(format!(
                "FLL and FIS state every range: add a FUZZIFY or DEFUZZIFY section for `{}` \
                 with `RANGE := (lo .. hi);`",
                d.name.name
            ))
        })
        .collect()
}

/// Writes the range, resolution and accumulation of an output that leaves them out.
fn output(section: &mut VarSection, v: &OutputVariable) -> Result<(), Diagnostic> {
    if has(section, "RANGE") {
        return Ok(());
    }
    let read = v.defuzzifier.is_integral() || v.lock_range;
    let at = section.var.span;
    let mut settings = vec![range(section, v.min, v.max, read)?];
    if !has(section, "METHOD") {
        settings.push(setting(
            "METHOD",
            true,
            word(method(&v.defuzzifier).fcl_name(), at),
            at,
        ));
    }
    if let Some(resolution) = v.defuzzifier.resolution()
        && !has(section, "RESOLUTION")
    {
        settings.push(setting(
            "RESOLUTION",
            false,
            number(resolution as f64, at),
            at,
        ));
    }
    if let Some(norm) = v.aggregation
        && !has(section, "ACCU")
    {
        settings.push(setting(
            "ACCU",
            true,
            word(fcl_norm(norm).fcl_name(), at),
            at,
        ));
    }
    for (i, s) in settings.into_iter().enumerate() {
        section.items.insert(i, VarItem::Setting(s));
    }
    Ok(())
}

/// `RANGE := (min .. max);`, refused when `read` and the range is empty or infinite.
fn range(section: &VarSection, min: f64, max: f64, read: bool) -> Result<Setting, Diagnostic> {
    let at = section.var.span;
    if read && !(min.is_finite() && max.is_finite() && min < max) {
        return Err(Diagnostic::error(
            Code::UnderivableRange,
            format!(
                "`{}` has no RANGE, and its terms give none ({min} .. {max})",
                section.var.name
            ),
            at,
        )
        .with_label("needs a RANGE to be converted")
        .with_note(format!(
            "FLL and FIS state every range: add `RANGE := (lo .. hi);` to the section of `{}`",
            section.var.name
        )));
    }
    let value = Value::Range {
        lo: Expr::Number {
            value: min,
            unit: None,
            span: at,
        },
        hi: Expr::Number {
            value: max,
            unit: None,
            span: at,
        },
        span: at,
    };
    Ok(setting("RANGE", false, value, at))
}

/// A bare word as a setting value (`COG`, `SUM`).
fn word(name: &str, span: Span) -> Value {
    Value::Expr(Expr::Path(ast::Path {
        segments: vec![ast::Ident {
            name: name.to_string(),
            span,
        }],
        span,
    }))
}

/// The vocabulary's name for a runtime defuzzifier.
fn method(d: &Defuzzifier) -> DefuzzifierKind {
    match d {
        Defuzzifier::Centroid { .. } => DefuzzifierKind::Centroid,
        Defuzzifier::Bisector { .. } => DefuzzifierKind::Bisector,
        Defuzzifier::SmallestOfMaximum { .. } => DefuzzifierKind::SmallestOfMaximum,
        Defuzzifier::LargestOfMaximum { .. } => DefuzzifierKind::LargestOfMaximum,
        Defuzzifier::MeanOfMaximum { .. } => DefuzzifierKind::MeanOfMaximum,
        Defuzzifier::MeanOfAllMaxima { .. } => DefuzzifierKind::MeanOfAllMaxima,
        Defuzzifier::NearestBisector { .. } => DefuzzifierKind::NearestBisector,
        Defuzzifier::WeightedAverage { .. } => DefuzzifierKind::WeightedAverage,
        Defuzzifier::GroupedWeightedAverage { .. } => DefuzzifierKind::GroupedWeightedAverage,
        Defuzzifier::GroupedWeightedSum { .. } => DefuzzifierKind::GroupedWeightedSum,
        Defuzzifier::WeightedSum { .. } => DefuzzifierKind::WeightedSum,
        Defuzzifier::ExactCentroid => DefuzzifierKind::ExactCentroid,
    }
}

fn has(section: &VarSection, key: &str) -> bool {
    section
        .items
        .iter()
        .any(|item| matches!(item, VarItem::Setting(s) if is_key(&s.key.segments, key)))
}

fn number(value: f64, span: Span) -> Value {
    Value::Expr(Expr::Number {
        value,
        unit: None,
        span,
    })
}

fn setting(key: &str, colon: bool, value: Value, span: Span) -> Setting {
    Setting {
        key: ast::Path {
            segments: vec![ast::Ident {
                name: key.to_string(),
                span,
            }],
            span,
        },
        colon,
        value,
        span,
    }
}

/// The vocabulary's name for a runtime S-norm (the inverse of the lowering's mapping).
fn fcl_norm(norm: SNorm) -> vocab::SNorm {
    match norm {
        SNorm::Maximum => vocab::SNorm::Maximum,
        SNorm::AlgebraicSum => vocab::SNorm::AlgebraicSum,
        SNorm::BoundedSum => vocab::SNorm::BoundedSum,
        SNorm::DrasticSum => vocab::SNorm::DrasticSum,
        SNorm::EinsteinSum => vocab::SNorm::EinsteinSum,
        SNorm::HamacherSum => vocab::SNorm::HamacherSum,
        SNorm::NilpotentMaximum => vocab::SNorm::NilpotentMaximum,
        SNorm::NormalizedSum => vocab::SNorm::NormalizedSum,
        SNorm::UnboundedSum => vocab::SNorm::UnboundedSum,
    }
}
