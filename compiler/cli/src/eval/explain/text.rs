//! The explanation in words: per point, the inputs' non-zero terms, the rules that fired
//! (degree, where written, text), and per output its activated terms, aggregate, value
//! and, for a DEFAULT, why.

use std::fmt::Write as _;

use fcl_compiler::data::format_fld_number;
use fcl_compiler::sources::RuleOrigin;
use fcl_runtime::fuzzy::VariableRef;
use fcl_runtime::fuzzy::engine::{AggregateSource, DefaultReason, DefaultTaken, OutputExplanation};

use super::{Point, short};

/// Most rules of degree 0 listed for an output that took its default.
const SILENT_RULES: usize = 5;

/// All points, separated by blank lines.
pub fn render(points: &[Point<'_>]) -> String {
    let mut out = String::new();
    for (k, p) in points.iter().enumerate() {
        if k > 0 {
            out.push('\n');
        }
        point(&mut out, p);
    }
    out
}

/// Where rule `k` was written, in words: `RULETABLE 1 (dKp) cell (e ZE, ec NM), line 90`.
pub fn origin(p: &Point<'_>, k: usize) -> String {
    let line = |span: fcl_lang::ast::Span| {
        p.line_col(span.start)
            .map_or_else(String::new, |(l, c)| format!(", line {l}:{c}"))
    };
    match &p.sources[k].origin {
        RuleOrigin::Written {
            number,
            label,
            span,
        } => {
            let label = label
                .as_ref()
                .map_or_else(String::new, |l| format!(" `RULE {l}`"));
            format!("written rule {number}{label}{}", line(*span))
        }
        RuleOrigin::TableCell {
            table,
            outputs,
            row_var,
            row_term,
            column_var,
            column_term,
            span,
            ..
        } => format!(
            "RULETABLE {table} ({}) cell ({row_var} {row_term}, {column_var} {column_term}){}",
            outputs.join(", "),
            line(*span)
        ),
    }
}

fn point(out: &mut String, p: &Point<'_>) {
    let e = &p.explanation;
    let inputs: Vec<String> = p
        .system
        .inputs
        .iter()
        .zip(&e.inputs)
        .map(|(v, &x)| format!("{} = {}", v.name, short(x)))
        .collect();
    let _ = writeln!(out, "point {}: {}", p.number, inputs.join(", "));
    for (v, mu) in p.system.inputs.iter().zip(&e.memberships) {
        let _ = writeln!(out, "  {} is {}", v.name, live_terms(&v.terms, mu));
    }
    let fired: Vec<usize> = (0..e.rules.len())
        .filter(|&k| e.rules[k].fired.is_some())
        .collect();
    let _ = writeln!(
        out,
        "rules fired: {} of {}{}",
        fired.len(),
        e.rules.len(),
        if fired.len() < e.rules.len() {
            " (the others have degree 0 or did not pass the activation)"
        } else {
            ""
        }
    );
    for &k in &fired {
        let r = &e.rules[k];
        let degree = r.degree.unwrap_or(f64::NAN);
        let fired = r.fired.unwrap_or(f64::NAN);
        let activation = if fired == degree {
            String::new()
        } else {
            format!(", fired with {}", short(fired))
        };
        let _ = writeln!(
            out,
            "  rule {:>3}  degree {}{activation}  {}\n            {}",
            k + 1,
            short(degree),
            origin(p, k),
            p.sources[k].text
        );
    }
    for (o, x) in e.outputs.iter().enumerate() {
        output(out, p, o, x);
    }
}

/// `ZE (0.7) or PS (0.3)`, or `in no term` when every membership is 0.
fn live_terms(terms: &[fcl_runtime::fuzzy::NamedTerm], mu: &[f64]) -> String {
    let live: Vec<String> = terms
        .iter()
        .zip(mu)
        .filter(|(_, m)| **m > 0.0)
        .map(|(t, &m)| format!("{} ({})", t.name, short(m)))
        .collect();
    if live.is_empty() {
        "in no term".into()
    } else {
        live.join(" or ")
    }
}

fn output(out: &mut String, p: &Point<'_>, o: usize, x: &OutputExplanation) {
    let var = &p.system.outputs[o];
    let _ = write!(out, "{} = {}", var.name, format_fld_number(x.value));
    if let Some(reason) = &x.default {
        let _ = writeln!(
            out,
            "  ({}: no rule fired)",
            match reason.taken {
                DefaultTaken::Default => "its DEFAULT",
                DefaultTaken::Previous => "its previous value",
            }
        );
        default_reason(out, p, o, reason);
        return;
    }
    out.push('\n');
    let activated: Vec<String> = x
        .activated
        .iter()
        .map(|a| {
            format!(
                "{} {} (rule {})",
                var.terms[a.term].name,
                short(a.degree),
                a.rule + 1
            )
        })
        .collect();
    if !activated.is_empty() {
        let _ = writeln!(out, "  activated: {}", activated.join(", "));
    }
    if let Some(aggregate) = &x.aggregate {
        let points: Vec<String> = aggregate
            .points
            .iter()
            .map(|b| format!("({}, {})", short(b.x), short(b.mu)))
            .collect();
        match aggregate.source {
            AggregateSource::Exact => {
                let _ = writeln!(
                    out,
                    "  aggregate (exact, {} breakpoints): {}",
                    points.len(),
                    points.join(" ")
                );
            }
            AggregateSource::Sampled => {
                let _ = writeln!(
                    out,
                    "  aggregate (sampled at {} points: curved terms or operators that are not \
                     piecewise linear; --format json lists them)",
                    points.len()
                );
            }
        }
    }
}

fn default_reason(out: &mut String, p: &Point<'_>, o: usize, reason: &DefaultReason) {
    let e = &p.explanation;
    if reason.rules.is_empty() {
        let _ = writeln!(
            out,
            "  no enabled rule concludes {}",
            p.system.outputs[o].name
        );
        return;
    }
    for &i in &reason.outside {
        let v = &p.system.inputs[i];
        let _ = writeln!(
            out,
            "  {} = {} lies in none of its terms",
            v.name,
            short(e.inputs[i])
        );
    }
    if !reason.uncovered.is_empty() {
        let cells: Vec<String> = reason
            .uncovered
            .iter()
            .map(|c| {
                let terms: Vec<String> = reason
                    .dimensions
                    .iter()
                    .zip(&c.terms)
                    .map(|(&i, &t)| {
                        let v = &p.system.inputs[i];
                        format!("{} {}", v.name, v.terms[t].name)
                    })
                    .collect();
                format!("({})", terms.join(", "))
            })
            .collect();
        let _ = writeln!(
            out,
            "  no rule for the cell{} at this point: {}{}",
            if cells.len() == 1 { "" } else { "s" },
            cells.join(", "),
            if reason.truncated { " (and more)" } else { "" }
        );
    }
    let silent: Vec<usize> = reason
        .rules
        .iter()
        .copied()
        .filter(|&k| {
            let r = &e.rules[k];
            r.degree.is_some_and(|d| d > 0.0) || r.propositions.iter().all(|q| q.degree > 0.0)
        })
        .collect();
    for &k in silent.iter().take(SILENT_RULES) {
        let r = &e.rules[k];
        let _ = writeln!(
            out,
            "  rule {} did not fire: degree {} (weight {}), {}\n            {}",
            k + 1,
            short(r.degree.unwrap_or(f64::NAN)),
            short(p.system.rule_blocks[r.block].rules[r.rule].weight),
            origin(p, k),
            p.sources[k].text
        );
    }
    if silent.is_empty() && reason.uncovered.is_empty() && reason.outside.is_empty() {
        let zero: Vec<String> = reason
            .rules
            .iter()
            .take(SILENT_RULES)
            .map(|&k| format!("rule {} ({})", k + 1, zero_propositions(p, k)))
            .collect();
        let _ = writeln!(
            out,
            "  every concluding rule has degree 0: {}",
            zero.join(", ")
        );
    }
}

/// The propositions of rule `k` that are 0 at this point, as `e IS NB = 0`.
fn zero_propositions(p: &Point<'_>, k: usize) -> String {
    let zero: Vec<String> = p.explanation.rules[k]
        .propositions
        .iter()
        .filter(|q| q.degree.is_nan() || q.degree <= 0.0)
        .map(|q| {
            let (name, terms) = match q.variable {
                VariableRef::Input(i) => (&p.system.inputs[i].name, &p.system.inputs[i].terms),
                VariableRef::Output(i) => (&p.system.outputs[i].name, &p.system.outputs[i].terms),
            };
            let term = q.term.map_or("any", |t| terms[t].name.as_str());
            format!("{name} IS {term} = {}", short(q.degree))
        })
        .collect();
    if zero.is_empty() {
        "no proposition is 0".into()
    } else {
        zero.join(", ")
    }
}
