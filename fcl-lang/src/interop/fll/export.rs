//! [`ast::File`] to FLL text.

use std::fmt::Write;

use super::super::read::{self, Engine, TermShape, Variable};
use super::super::text::format_number;
use super::super::{formula, rules};
use crate::ast;
use crate::diagnostic::{Code, Diagnostic};
use crate::vocab::{Activation, DefuzzifierKind, SNorm, TNorm, WeightedType};

/// Writes the tree's one function block as FLL. The tree must be desugared. Settings that
/// are absent get fuzzylite's reading of IEC defaults: `Minimum`/`Maximum` for AND/OR when a
/// rule uses them, `Minimum` implication and `Maximum` aggregation for outputs with an
/// integral defuzzifier, `none` otherwise; `default: nan`; `activation: General`.
pub fn export(file: &ast::File) -> Result<String, Diagnostic> {
    let engine = read::engine(file, "FLL")?;
    let mut out = String::new();
    let name = engine.name.map_or("", |n| n.name.as_str());
    writeln!(out, "Engine: {name}").expect("write to String");
    if let Some(d) = engine.description {
        writeln!(out, "description: {}", one_line(d)).expect("write to String");
    }
    for v in &engine.inputs {
        variable(&mut out, v, false)?;
    }
    for v in &engine.outputs {
        variable(&mut out, v, true)?;
    }
    for b in &engine.blocks {
        let name = b.name.map_or("", |n| n.name.as_str());
        writeln!(out, "RuleBlock: {name}").expect("write to String");
        if let Some(d) = b.description {
            writeln!(out, "  description: {}", one_line(d)).expect("write to String");
        }
        writeln!(out, "  enabled: {}", b.enabled).expect("write to String");
        let and = b.conjunction.or(b.uses(false).then_some(TNorm::Minimum));
        let or = b.disjunction.or(b.uses(true).then_some(SNorm::Maximum));
        let act = b
            .implication
            .or_else(|| mamdani(&engine, b).then_some(TNorm::Minimum));
        writeln!(out, "  conjunction: {}", and.map_or("none", TNorm::name))
            .expect("write to String");
        writeln!(out, "  disjunction: {}", or.map_or("none", SNorm::name))
            .expect("write to String");
        writeln!(out, "  implication: {}", act.map_or("none", TNorm::name))
            .expect("write to String");
        let (activation, params) = b
            .activation
            .clone()
            .unwrap_or((Activation::General, Vec::new()));
        write!(out, "  activation: {}", activation.name()).expect("write to String");
        for p in params {
            write!(out, " {p}").expect("write to String");
        }
        out.push('\n');
        for r in &b.rules {
            writeln!(out, "  rule: {}", rules::write(r)?).expect("write to String");
        }
    }
    Ok(out)
}

/// Whether a rule block concludes on an output with an integral (Mamdani) defuzzifier.
fn mamdani(engine: &Engine<'_>, block: &read::Block<'_>) -> bool {
    block.rules.iter().flat_map(|r| &r.conclusions).any(|c| {
        engine
            .outputs
            .iter()
            .find(|o| o.name.name == c.var.name)
            .and_then(|o| o.defuzzifier)
            .is_some_and(DefuzzifierKind::is_integral)
    })
}

/// FLL is line-based: a description must stay on one line.
fn one_line(text: &str) -> String {
    text.replace(['\n', '\r'], " ")
}

fn variable(out: &mut String, v: &Variable<'_>, output: bool) -> Result<(), Diagnostic> {
    let header = if output {
        "OutputVariable"
    } else {
        "InputVariable"
    };
    writeln!(out, "{header}: {}", v.name.name).expect("write to String");
    if let Some(d) = v.description {
        writeln!(out, "  description: {}", one_line(d)).expect("write to String");
    }
    writeln!(out, "  enabled: {}", v.enabled).expect("write to String");
    let (lo, hi) = v.range.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    writeln!(out, "  range: {} {}", format_number(lo), format_number(hi)).expect("write to String");
    writeln!(out, "  lock-range: {}", v.lock_range).expect("write to String");
    if output {
        let integral = v.defuzzifier.is_some_and(DefuzzifierKind::is_integral);
        let aggregation = v.aggregation.or(integral.then_some(SNorm::Maximum));
        writeln!(
            out,
            "  aggregation: {}",
            aggregation.map_or("none", SNorm::name)
        )
        .expect("write to String");
        match v.defuzzifier {
            None => out.push_str("  defuzzifier: none\n"),
            Some(DefuzzifierKind::ExactCentroid) => {
                return Err(Diagnostic::error(
                    Code::ExportUnsupported,
                    "fuzzylite has no exact centroid (COG_EXACT)",
                    v.name.span,
                )
                .with_note("use COG with a RESOLUTION"));
            }
            Some(d) => {
                write!(out, "  defuzzifier: {}", d.name()).expect("write to String");
                if let (true, Some(res)) = (d.is_integral(), v.resolution) {
                    write!(out, " {}", format_number(res)).expect("write to String");
                }
                if d.is_weighted() {
                    write!(
                        out,
                        " {}",
                        v.weighted.unwrap_or(WeightedType::Automatic).name()
                    )
                    .expect("write to String");
                }
                out.push('\n');
            }
        }
        writeln!(
            out,
            "  default: {}",
            format_number(v.default.unwrap_or(f64::NAN))
        )
        .expect("write to String");
        writeln!(out, "  lock-previous: {}", v.lock_previous).expect("write to String");
    }
    for t in &v.terms {
        write!(out, "  term: {} ", t.name.name).expect("write to String");
        match &t.shape {
            TermShape::Formula(e) => {
                writeln!(out, "Function {}", formula::write(e)?).expect("write to String");
            }
            TermShape::Params { kind, params } => {
                if !kind.in_fuzzylite() {
                    return Err(Diagnostic::error(
                        Code::ExportUnsupported,
                        format!("fuzzylite has no {} term", kind.name()),
                        t.span,
                    ));
                }
                out.push_str(kind.name());
                for p in params {
                    write!(out, " {}", format_number(*p)).expect("write to String");
                }
                out.push('\n');
            }
        }
    }
    Ok(())
}
