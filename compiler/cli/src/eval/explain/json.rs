//! The explanation as one JSON array of points: per point the inputs, the non-zero
//! memberships, every rule (`index`, `block`, `origin`, `text`, `degree`, `fired`) and
//! every output (`name`, `value`, `activated`, `aggregate` as `[x, mu]` breakpoints,
//! `aggregate_exact`, `default_reason`).

use serde_json::{Map, Value, json};

use fcl_compiler::sources::RuleOrigin;
use fcl_runtime::fuzzy::engine::{AggregateSource, DefaultReason, DefaultTaken, OutputExplanation};

use super::Point;
use crate::eval::json_number;

/// The whole document, pretty-printed, with a final newline.
pub fn render(points: &[Point<'_>]) -> String {
    let doc = Value::Array(points.iter().map(point).collect());
    let mut text = serde_json::to_string_pretty(&doc).expect("a JSON value always serialises");
    text.push('\n');
    text
}

fn point(p: &Point<'_>) -> Value {
    let e = &p.explanation;
    let inputs: Map<String, Value> = p
        .system
        .inputs
        .iter()
        .zip(&e.inputs)
        .map(|(v, &x)| (v.name.clone(), json_number(x)))
        .collect();
    let memberships: Map<String, Value> = p
        .system
        .inputs
        .iter()
        .zip(&e.memberships)
        .map(|(v, mu)| {
            let live: Map<String, Value> = v
                .terms
                .iter()
                .zip(mu)
                .filter(|(_, m)| **m > 0.0)
                .map(|(t, &m)| (t.name.clone(), json_number(m)))
                .collect();
            (v.name.clone(), Value::Object(live))
        })
        .collect();
    let rules: Vec<Value> = e
        .rules
        .iter()
        .enumerate()
        .map(|(k, r)| {
            json!({
                "index": k + 1,
                "block": p.block_name(r.block),
                "origin": origin(p, k),
                "text": p.sources[k].text,
                "degree": r.degree.map_or(Value::Null, json_number),
                "fired": r.fired.is_some(),
            })
        })
        .collect();
    let outputs: Vec<Value> = e
        .outputs
        .iter()
        .enumerate()
        .map(|(o, x)| output(p, o, x))
        .collect();
    json!({
        "point": p.number,
        "inputs": inputs,
        "memberships": memberships,
        "rules": rules,
        "outputs": outputs,
    })
}

/// Where rule `k` was written: `{"kind": "cell", ...}` or `{"kind": "rule", ...}`.
fn origin(p: &Point<'_>, k: usize) -> Value {
    let at = |span: fcl_lang::ast::Span| p.line_col(span.start);
    let (mut value, span) = match &p.sources[k].origin {
        RuleOrigin::Written {
            number,
            label,
            span,
        } => (
            json!({"kind": "rule", "number": number, "label": label}),
            *span,
        ),
        RuleOrigin::TableCell {
            table,
            outputs,
            row_var,
            row_term,
            column_var,
            column_term,
            row,
            column,
            span,
        } => (
            json!({
                "kind": "cell",
                "table": table,
                "outputs": outputs,
                "row_var": row_var,
                "row_term": row_term,
                "column_var": column_var,
                "column_term": column_term,
                "row": row,
                "column": column,
            }),
            *span,
        ),
    };
    if let (Some((line, col)), Value::Object(map)) = (at(span), &mut value) {
        map.insert("line".into(), json!(line));
        map.insert("line_column".into(), json!(col));
    }
    value
}

fn output(p: &Point<'_>, o: usize, x: &OutputExplanation) -> Value {
    let var = &p.system.outputs[o];
    let activated: Vec<Value> = x
        .activated
        .iter()
        .map(|a| {
            json!({
                "term": var.terms[a.term].name,
                "degree": json_number(a.degree),
                "rule": a.rule + 1,
            })
        })
        .collect();
    let aggregate = x.aggregate.as_ref().map_or(Value::Null, |a| {
        Value::Array(
            a.points
                .iter()
                .map(|b| json!([json_number(b.x), json_number(b.mu)]))
                .collect(),
        )
    });
    let exact = x
        .aggregate
        .as_ref()
        .map_or(Value::Null, |a| json!(a.source == AggregateSource::Exact));
    json!({
        "name": var.name,
        "value": json_number(x.value),
        "activated": activated,
        "aggregate": aggregate,
        "aggregate_exact": exact,
        "default_reason": x.default.as_ref().map_or(Value::Null, |r| default_reason(p, r)),
    })
}

fn default_reason(p: &Point<'_>, r: &DefaultReason) -> Value {
    let name = |i: usize| p.system.inputs[i].name.clone();
    let cells: Vec<Value> = r
        .uncovered
        .iter()
        .map(|c| {
            let cell: Map<String, Value> = r
                .dimensions
                .iter()
                .zip(&c.terms)
                .map(|(&i, &t)| (name(i), json!(p.system.inputs[i].terms[t].name)))
                .collect();
            Value::Object(cell)
        })
        .collect();
    json!({
        "taken": match r.taken {
            DefaultTaken::Default => "default",
            DefaultTaken::Previous => "previous",
        },
        "rules": r.rules.iter().map(|k| k + 1).collect::<Vec<_>>(),
        "cells_without_rule": cells,
        "inputs_in_no_term": r.outside.iter().map(|&i| name(i)).collect::<Vec<_>>(),
        "truncated": r.truncated,
    })
}
