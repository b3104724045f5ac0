//! [`ast::File`] to FIS text.

use std::fmt::Write;

use super::super::read::{self, Engine, TermShape, Variable};
use super::super::text::format_number;
use super::super::{formula, literal_value};
use super::HEDGE_CODES;
use crate::ast::{self, Condition, Ident, Rule, Span};
use crate::diagnostic::{Code, Diagnostic};
use crate::vocab::{self, DefuzzifierKind, Hedge, SNorm, TNorm};

fn unsupported(what: impl Into<String>, span: Span) -> Diagnostic {
    Diagnostic::error(
        Code::ExportUnsupported,
        format!("FIS cannot express {}", what.into()),
        span,
    )
}

/// The one value every item agrees on, `None` if none sets it, an error if two differ.
fn shared<T: Copy + PartialEq>(
    values: impl Iterator<Item = (Option<T>, Span)>,
    what: &str,
) -> Result<Option<T>, Diagnostic> {
    let mut found: Option<(T, Span)> = None;
    for (v, span) in values {
        match (v, found) {
            (Some(v), None) => found = Some((v, span)),
            (Some(v), Some((f, first))) if v != f => {
                return Err(unsupported(format!("different {what} in one system"), span)
                    .with_secondary(first, "differs from this one")
                    .with_note("FIS has one setting for the whole system"));
            }
            _ => {}
        }
    }
    Ok(found.map(|f| f.0))
}

/// Writes the tree's one function block as FIS. The tree must be desugared. FIS has one
/// set of operators for the whole system, so all rule blocks must agree on AND, OR and ACT
/// and all outputs on METHOD and ACCU; absent ones are written as MATLAB's defaults (min,
/// max, min, max, centroid). Descriptions, rule-block names, resolutions and weighted
/// types are not written (FIS has no place for them).
pub fn export(file: &ast::File) -> Result<String, Diagnostic> {
    let engine = read::engine(file, "FIS")?;
    let operators = SystemOperators::of(&engine)?;
    let rules: Vec<&Rule> = engine
        .blocks
        .iter()
        .flat_map(|b| b.rules.iter().copied())
        .collect();
    let mut out = String::new();
    let w = &mut out;
    write_system(w, &engine, &operators, rules.len());
    for (i, v) in engine.inputs.iter().enumerate() {
        if v.lock_range {
            return Err(unsupported(
                "a locked input range (fuzzylite reads LockRange only for outputs)",
                v.name.span,
            ));
        }
        writeln!(w, "\n[Input{}]", i + 1).expect("write to String");
        variable(w, v, false)?;
    }
    for (i, v) in engine.outputs.iter().enumerate() {
        writeln!(w, "\n[Output{}]", i + 1).expect("write to String");
        variable(w, v, true)?;
    }
    writeln!(w, "\n[Rules]").expect("write to String");
    for r in rules {
        writeln!(w, "{}", rule(&engine, r)?).expect("write to String");
    }
    Ok(out)
}

/// The operators FIS holds once for the whole system, agreed by every rule block (AND,
/// OR, ACT) and every output (ACCU, METHOD); `None` where none states one (MATLAB's
/// default is then written).
struct SystemOperators {
    and: Option<TNorm>,
    or: Option<SNorm>,
    implication: Option<TNorm>,
    aggregation: Option<SNorm>,
    /// The defuzzifier's FIS name.
    defuzzifier: &'static str,
}

impl SystemOperators {
    /// The system's operators, or the first disagreement (or what FIS cannot hold: an
    /// activation other than General, a disabled rule block, a defuzzifier without a FIS
    /// name) as an error at the block or output that differs.
    fn of(engine: &Engine<'_>) -> Result<SystemOperators, Diagnostic> {
        let name_span = engine.name.map_or(Span::default(), |n| n.span);
        let block_span = |i: usize| engine.blocks[i].rules.first().map_or(name_span, |r| r.span);
        let blocks = || engine.blocks.iter().enumerate();
        let and = shared(
            blocks().map(|(i, b)| (b.conjunction, block_span(i))),
            "AND operators",
        )?;
        let or = shared(
            blocks().map(|(i, b)| (b.disjunction, block_span(i))),
            "OR operators",
        )?;
        let implication = shared(
            blocks().map(|(i, b)| (b.implication, block_span(i))),
            "ACT operators",
        )?;
        let aggregation = shared(
            engine.outputs.iter().map(|v| (v.aggregation, v.name.span)),
            "ACCU operators",
        )?;
        let defuzz = shared(
            engine.outputs.iter().map(|v| (v.defuzzifier, v.name.span)),
            "defuzzifiers",
        )?;
        for (i, b) in engine.blocks.iter().enumerate() {
            if let Some((act, _)) = &b.activation
                && *act != vocab::Activation::General
            {
                return Err(unsupported(
                    format!("the {} activation", act.name()),
                    block_span(i),
                ));
            }
            if !b.enabled {
                return Err(unsupported("a disabled rule block", block_span(i)));
            }
        }
        let defuzz = defuzz.unwrap_or(DefuzzifierKind::Centroid);
        let defuzzifier = defuzz
            .fis_name()
            .ok_or_else(|| unsupported(format!("the {} defuzzifier", defuzz.name()), name_span))?;
        Ok(SystemOperators {
            and,
            or,
            implication,
            aggregation,
            defuzzifier,
        })
    }
}

/// The `[System]` section: name, type, counts and the system's operators (MATLAB's
/// defaults min, max, min, max where none is stated).
fn write_system(w: &mut String, engine: &Engine<'_>, ops: &SystemOperators, n_rules: usize) {
    let t = |n: Option<TNorm>, d| {
        n.unwrap_or(d)
            .fis_name()
            .expect("every T-norm has a FIS name")
    };
    let s = |n: Option<SNorm>, d| {
        n.unwrap_or(d)
            .fis_name()
            .expect("every S-norm has a FIS name")
    };
    writeln!(w, "[System]").expect("write to String");
    writeln!(w, "Name='{}'", engine.name.map_or("", |n| n.name.as_str())).expect("write to String");
    writeln!(w, "Type='{}'", system_type(engine)).expect("write to String");
    writeln!(w, "Version=2.0").expect("write to String");
    writeln!(w, "NumInputs={}", engine.inputs.len()).expect("write to String");
    writeln!(w, "NumOutputs={}", engine.outputs.len()).expect("write to String");
    writeln!(w, "NumRules={n_rules}").expect("write to String");
    writeln!(w, "AndMethod='{}'", t(ops.and, TNorm::Minimum)).expect("write to String");
    writeln!(w, "OrMethod='{}'", s(ops.or, SNorm::Maximum)).expect("write to String");
    writeln!(w, "ImpMethod='{}'", t(ops.implication, TNorm::Minimum)).expect("write to String");
    writeln!(w, "AggMethod='{}'", s(ops.aggregation, SNorm::Maximum)).expect("write to String");
    writeln!(w, "DefuzzMethod='{}'", ops.defuzzifier).expect("write to String");
}

/// MATLAB's system type: mamdani when every output integrates, sugeno when every output
/// weights Takagi-Sugeno terms, tsukamoto when every output weights other terms, else hybrid.
fn system_type(engine: &Engine<'_>) -> &'static str {
    let kinds: Vec<&str> = engine
        .outputs
        .iter()
        .map(|v| {
            if v.defuzzifier.is_none_or(DefuzzifierKind::is_integral) {
                "mamdani"
            } else if v.terms.iter().all(|t| match &t.shape {
                TermShape::Formula(_) => true,
                TermShape::Params { kind, .. } => kind.is_takagi_sugeno(),
            }) {
                "sugeno"
            } else {
                "tsukamoto"
            }
        })
        .collect();
    match kinds.first() {
        Some(first) if kinds.iter().all(|k| k == first) => first,
        Some(_) => "hybrid",
        None => "mamdani",
    }
}

fn variable(w: &mut String, v: &Variable<'_>, output: bool) -> Result<(), Diagnostic> {
    writeln!(w, "Name='{}'", v.name.name).expect("write to String");
    if !v.enabled {
        writeln!(w, "Enabled=0").expect("write to String");
    }
    let (lo, hi) = v.range.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    writeln!(w, "Range=[{} {}]", format_number(lo), format_number(hi)).expect("write to String");
    if output {
        if let Some(d) = v.default.filter(|d| !d.is_nan()) {
            writeln!(w, "Default={}", format_number(d)).expect("write to String");
        }
        if v.lock_previous {
            writeln!(w, "LockPrevious=1").expect("write to String");
        }
        if v.lock_range {
            writeln!(w, "LockRange=1").expect("write to String");
        }
    }
    writeln!(w, "NumMFs={}", v.terms.len()).expect("write to String");
    for (i, t) in v.terms.iter().enumerate() {
        write!(w, "MF{}='{}':", i + 1, t.name.name).expect("write to String");
        match &t.shape {
            TermShape::Formula(e) => {
                writeln!(w, "'function',[{}]", formula::write(e)?).expect("write to String")
            }
            TermShape::Params { kind, params } => {
                let (fis, spelling) = vocab::fis_term_name(*kind)
                    .filter(|_| kind.in_fuzzylite())
                    .ok_or_else(|| unsupported(format!("{} terms", kind.name()), t.span))?;
                let written: Vec<String> = spelling
                    .from_canonical(params)
                    .into_iter()
                    .map(format_number)
                    .collect();
                writeln!(w, "'{fis}',[{}]", written.join(" ")).expect("write to String");
            }
        }
    }
    Ok(())
}

/// The FIS code of a proposition: term index plus hedge fraction, negative for `not`.
fn code(
    var: &Variable<'_>,
    negated: bool,
    hedges: &[Ident],
    term: &Ident,
    span: Span,
) -> Result<String, Diagnostic> {
    let parsed: Vec<Hedge> = hedges
        .iter()
        .map(|h| {
            Hedge::lookup(&h.name)
                .ok_or_else(|| unsupported(format!("the hedge `{}`", h.name), h.span))
        })
        .collect::<Result<_, _>>()?;
    let (negated, parsed) = match parsed.split_first() {
        Some((Hedge::Not, rest)) if !negated => (true, rest.to_vec()),
        _ => (negated, parsed),
    };
    let index = var.terms.iter().position(|t| t.name.name == term.name);
    let body = match index {
        None if term.name == "any" && parsed.is_empty() => "0.99".to_string(),
        None => {
            return Err(Diagnostic::error(
                Code::ExportUnsupported,
                format!("`{}` has no term `{}`", var.name.name, term.name),
                term.span,
            ));
        }
        Some(i) => {
            let suffix = if parsed.is_empty() {
                ""
            } else {
                HEDGE_CODES
                    .iter()
                    .find(|(h, _)| *h == parsed.as_slice())
                    .map(|(_, s)| *s)
                    .ok_or_else(|| unsupported("this combination of hedges (FIS codes only seldom, somewhat, very, extremely and very very)", span))?
            };
            format!("{}{suffix}", i + 1)
        }
    };
    Ok(if negated { format!("-{body}") } else { body })
}

fn flatten<'a>(
    c: &'a Condition,
    out: &mut Vec<(bool, &'a Condition)>,
    op: &mut Option<bool>,
) -> Result<(), Diagnostic> {
    match c {
        Condition::Is { .. } => out.push((false, c)),
        Condition::Not(inner, span) => match inner.as_ref() {
            Condition::Is { .. } => out.push((true, inner)),
            _ => return Err(unsupported("a negated compound condition", *span)),
        },
        Condition::And(a, b, span) | Condition::Or(a, b, span) => {
            let is_or = matches!(c, Condition::Or(..));
            if op.is_some_and(|o| o != is_or) {
                return Err(unsupported("a rule that mixes AND and OR", *span));
            }
            *op = Some(is_or);
            flatten(a, out, op)?;
            flatten(b, out, op)?;
        }
    }
    Ok(())
}

fn rule(engine: &Engine<'_>, r: &Rule) -> Result<String, Diagnostic> {
    let mut props = Vec::new();
    let mut op = None;
    flatten(&r.condition, &mut props, &mut op)?;
    let mut ins = vec!["0".to_string(); engine.inputs.len()];
    for (outer_not, p) in props {
        let Condition::Is {
            var,
            negated,
            hedges,
            term,
            span,
        } = p
        else {
            unreachable!("flatten yields propositions")
        };
        let i = engine
            .inputs
            .iter()
            .position(|v| v.name.name == var.name)
            .ok_or_else(|| {
                unsupported(
                    format!(
                        "a condition on `{}`, which is not an input variable",
                        var.name
                    ),
                    var.span,
                )
            })?;
        if ins[i] != "0" {
            return Err(unsupported(
                format!("two conditions on `{}` in one rule", var.name),
                *span,
            ));
        }
        let negated = *negated != outer_not;
        ins[i] = code(&engine.inputs[i], negated, hedges, term, *span)?;
    }
    let mut outs = vec!["0".to_string(); engine.outputs.len()];
    for c in &r.conclusions {
        let i = engine
            .outputs
            .iter()
            .position(|v| v.name.name == c.var.name)
            .ok_or_else(|| {
                unsupported(
                    format!(
                        "a conclusion on `{}`, which is not an output variable",
                        c.var.name
                    ),
                    c.var.span,
                )
            })?;
        if outs[i] != "0" {
            return Err(unsupported(
                format!("two conclusions on `{}` in one rule", c.var.name),
                c.span,
            ));
        }
        if c.weight.is_some() {
            return Err(unsupported("per-conclusion weights", c.span));
        }
        outs[i] = code(&engine.outputs[i], false, &c.hedges, &c.term, c.span)?;
    }
    let weight = match &r.weight {
        None => 1.0,
        Some(w) => literal_value(w)
            .ok_or_else(|| unsupported("a weight that is not a number literal", r.span))?,
    };
    let connector = if op == Some(true) { 2 } else { 1 };
    Ok(format!(
        "{} , {} ({}) : {connector}",
        ins.join(" "),
        outs.join(" "),
        format_number(weight)
    ))
}
