//! [`ast::File`] to FLL text.

use std::fmt::Write;

use super::super::read::{self, Engine, TermShape, Variable};
use super::super::text::format_number;
use super::super::{formula, rules};
use super::Compat;
use crate::ast::{self, Span};
use crate::diagnostic::{Code, Diagnostic};
use crate::vocab::{Activation, DefuzzifierKind, SNorm, TNorm, WeightedType};

/// Writes the tree's one function block as FLL. The tree must be desugared. Settings that
/// are absent get fuzzylite's reading of IEC defaults: `Minimum`/`Maximum` for AND/OR when a
/// rule uses them, `Minimum` implication and `Maximum` aggregation for outputs with an
/// integral defuzzifier, `none` otherwise; `default: nan`; `activation: General`.
///
/// An output with a method only pyfuzzylite 8 computes (`MM_ALL`, `COA_NEAREST`) is written
/// under pyfuzzylite 8's class name, and the file then starts with `# fcl: compat
/// fuzzylite8` and states every integral resolution, so that fcl and pyfuzzylite 8 read it
/// back as written; fuzzylite 6's `MM` or `COA` in the same file cannot be told apart from
/// them in FLL and is refused.
pub fn export(file: &ast::File) -> Result<String, Diagnostic> {
    let engine = read::engine(file, "FLL")?;
    let mut out = String::new();
    let dialect = Dialect::of(&engine)?;
    if dialect == Dialect::Fuzzylite8 {
        writeln!(out, "# fcl: compat {}", Compat::Fuzzylite8.name()).expect("write to String");
    }
    let name = engine.name.map_or("", |n| n.name.as_str());
    writeln!(out, "Engine: {name}").expect("write to String");
    if let Some(d) = engine.description {
        writeln!(out, "description: {}", one_line(d)).expect("write to String");
    }
    for v in &engine.inputs {
        variable(&mut out, v, false, dialect)?;
    }
    for v in &engine.outputs {
        variable(&mut out, v, true, dialect)?;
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
        let name = activation.fuzzylite8_class().unwrap_or(activation.name());
        write!(out, "  activation: {name}").expect("write to String");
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

/// Which fuzzylite the exported file is for: fuzzylite 6 unless a method only pyfuzzylite
/// 8 computes is used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Dialect {
    Fuzzylite6,
    Fuzzylite8,
}

impl Dialect {
    /// The dialect the engine's outputs and rule blocks need; an error when they need
    /// both.
    fn of(engine: &Engine<'_>) -> Result<Dialect, Diagnostic> {
        let method = |v: &&Variable<'_>| v.defuzzifier;
        let eight = engine.outputs.iter().find(|v| {
            method(v)
                .and_then(DefuzzifierKind::fuzzylite8_class)
                .is_some()
        });
        let exact = |b: &read::Block<'_>| {
            b.activation
                .as_ref()
                .is_some_and(|(a, _)| a.fuzzylite8_class().is_some())
        };
        let general = |b: &read::Block<'_>| {
            b.activation
                .as_ref()
                .is_none_or(|(a, _)| *a == Activation::General)
        };
        let blocks_eight = engine.blocks.iter().any(exact);
        if eight.is_none() && !blocks_eight {
            return Ok(Dialect::Fuzzylite6);
        }
        if let Some(six) = engine.blocks.iter().find(|b| general(b)) {
            let span = six.name.map_or(Span::new(0, 0), |n| n.span);
            return Err(Diagnostic::error(
                Code::ExportUnsupported,
                "FLL cannot hold fuzzylite 6's GENERAL activation beside pyfuzzylite 8's \
                 methods in one file",
                span,
            )
            .with_note(
                "a file is read as one fuzzylite: write ACTIVATION : GENERAL_EXACT \
                 (pyfuzzylite 8's General) or use fuzzylite 6's methods throughout",
            ));
        }
        let Some(eight) = eight else {
            return Ok(Dialect::Fuzzylite8);
        };
        let clash = engine
            .outputs
            .iter()
            .find(|v| method(v).is_some_and(|d| d != d.as_fuzzylite8()));
        match clash {
            None => Ok(Dialect::Fuzzylite8),
            Some(six) => {
                let (d6, d8) = (six.defuzzifier, eight.defuzzifier);
                let name = |d: Option<DefuzzifierKind>| d.map_or("", DefuzzifierKind::fcl_name);
                Err(Diagnostic::error(
                    Code::ExportUnsupported,
                    format!(
                        "FLL cannot hold fuzzylite 6's {} and pyfuzzylite 8's {} in one file",
                        name(d6),
                        name(d8)
                    ),
                    six.name.span,
                )
                .with_note(format!(
                    "both are written `{}`; a file is read as one fuzzylite",
                    d6.map_or("", DefuzzifierKind::name)
                )))
            }
        }
    }
}

/// The resolution fcl's lowering gives an integral method that states none: fuzzylite's
/// 100 where the variable has a range, jFuzzyLogic's 1000 where it has not.
fn implied_resolution(v: &Variable<'_>) -> f64 {
    if v.range.is_some() { 100.0 } else { 1000.0 }
}

fn variable(
    out: &mut String,
    v: &Variable<'_>,
    output: bool,
    dialect: Dialect,
) -> Result<(), Diagnostic> {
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
                let name = d.fuzzylite8_class().unwrap_or(d.name());
                write!(out, "  defuzzifier: {name}").expect("write to String");
                let resolution = match dialect {
                    Dialect::Fuzzylite8 => Some(v.resolution.unwrap_or(implied_resolution(v))),
                    Dialect::Fuzzylite6 => v.resolution,
                };
                if let (true, Some(res)) = (d.is_integral(), resolution) {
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
