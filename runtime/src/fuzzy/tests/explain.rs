//! `Engine::explain`: the degrees against hand computations from the triangle formulas,
//! the values against `evaluate`, the aggregate against the terms, the default reason.

use super::agree::assert_outputs_agree;
use super::build::*;
use crate::fuzzy::engine::{AggregateSource, DefaultTaken, Explanation};
use crate::fuzzy::*;

/// The triangle `(a, b, c)` at `x`, written out.
fn triangle(a: f64, b: f64, c: f64, x: f64) -> f64 {
    if x <= a || x >= c {
        0.0
    } else if x <= b {
        (x - a) / (b - a)
    } else {
        (c - x) / (c - b)
    }
}

fn fired(explanation: &Explanation) -> Vec<(usize, f64)> {
    explanation
        .rules
        .iter()
        .enumerate()
        .filter_map(|(k, r)| Some((k, r.fired?)))
        .collect()
}

#[test]
fn four_cells_fire_with_the_triangles_degrees() {
    let (e, ec) = (0.3, -1.6);
    // Peaks at -3..3 in steps of 1: e lies between ZE (0) and PS (1), ec between NM
    // (-2) and NS (-1).
    let mu_e = [triangle(-1.0, 0.0, 1.0, e), triangle(0.0, 1.0, 2.0, e)];
    let mu_ec = [
        triangle(-3.0, -2.0, -1.0, ec),
        triangle(-2.0, -1.0, 0.0, ec),
    ];
    let expected = [
        (3 * 7 + 1, mu_e[0].min(mu_ec[0])),
        (3 * 7 + 2, mu_e[0].min(mu_ec[1])),
        (4 * 7 + 1, mu_e[1].min(mu_ec[0])),
        (4 * 7 + 2, mu_e[1].min(mu_ec[1])),
    ];
    let mut engine = Engine::new(paper_system(Defuzzifier::Centroid { resolution: 100 }));
    let explanation = engine.explain(&[e, ec]);
    let got = fired(&explanation);
    assert_eq!(got.len(), 4, "{got:?}");
    for ((rule, degree), (want_rule, want)) in got.iter().zip(expected) {
        assert_eq!(*rule, want_rule);
        assert!(
            (degree - want).abs() < 1e-12,
            "rule {rule}: {degree} vs {want}"
        );
    }
    // 0.6, 0.4, 0.3, 0.3 by hand.
    assert!((expected[0].1 - 0.6).abs() < 1e-12 && (expected[3].1 - 0.3).abs() < 1e-12);
    // Every other rule was computed and is 0.
    for (k, r) in explanation.rules.iter().enumerate() {
        if !expected.iter().any(|&(e, _)| e == k) {
            assert_eq!(r.degree, Some(0.0), "rule {k}");
        }
    }
    // The propositions of cell (ZE, NM) are the two memberships.
    let props = &explanation.rules[22].propositions;
    assert!((props[0].degree - mu_e[0]).abs() < 1e-12);
    assert!((props[1].degree - mu_ec[0]).abs() < 1e-12);
    // Each output got one activated term per fired rule, from that rule.
    for out in &explanation.outputs {
        let rules: Vec<usize> = out.activated.iter().map(|a| a.rule).collect();
        assert_eq!(rules, [22, 23, 29, 30]);
        assert!(out.default.is_none());
    }
}

#[test]
fn explained_values_are_the_evaluated_values() {
    for d in [
        Defuzzifier::Centroid { resolution: 100 },
        Defuzzifier::ExactCentroid,
        Defuzzifier::MeanOfMaximum { resolution: 200 },
    ] {
        let mut fast = Engine::new(paper_system(d));
        let mut explaining = Engine::new(paper_system(d));
        for k in 0..200 {
            let x = [-3.5 + 0.037 * k as f64, 3.2 - 0.031 * k as f64];
            let mut want = [0.0; 3];
            fast.evaluate(&x, &mut want);
            let got: Vec<f64> = explaining
                .explain(&x)
                .outputs
                .iter()
                .map(|o| o.value)
                .collect();
            assert_outputs_agree(fast.system(), &got, &want, &format!("{d:?} at {x:?}"));
        }
    }
}

/// The exact centroid of a piecewise-linear function given by its breakpoints.
fn centroid(points: &[engine::Breakpoint]) -> f64 {
    let (mut area, mut moment) = (0.0, 0.0);
    for w in points.windows(2) {
        let (x0, y0, x1, y1) = (w[0].x, w[0].mu, w[1].x, w[1].mu);
        let dx = x1 - x0;
        area += 0.5 * (y0 + y1) * dx;
        moment += dx / 6.0 * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1));
    }
    moment / area
}

/// The aggregate at `x` from the explanation's activated terms, by the term formulas.
fn aggregate_at(out: &OutputVariable, activated: &[engine::ActivatedTerm], x: f64) -> f64 {
    activated.iter().fold(0.0, |mu: f64, a| {
        let m = out.terms[a.term].membership(x, TermContext::EMPTY);
        mu.max(m.min(a.degree))
    })
}

/// The breakpoints' linear interpolation at `x` (right value at a jump).
fn interpolate(points: &[engine::Breakpoint], x: f64) -> f64 {
    let j = points
        .partition_point(|p| p.x <= x)
        .clamp(1, points.len() - 1);
    let (a, b) = (points[j - 1], points[j]);
    a.mu + (b.mu - a.mu) * (x - a.x) / (b.x - a.x)
}

#[test]
fn the_aggregate_is_exact_for_triangles_and_integrates_to_the_exact_centroid() {
    let system = paper_system(Defuzzifier::ExactCentroid);
    let mut engine = Engine::new(system.clone());
    for k in 0..100 {
        let x = [-2.9 + 0.058 * k as f64, 2.95 - 0.0593 * k as f64];
        let explanation = engine.explain(&x);
        for (o, out) in explanation.outputs.iter().enumerate() {
            let aggregate = out.aggregate.as_ref().expect("an integral output");
            assert_eq!(aggregate.source, AggregateSource::Exact);
            let points = &aggregate.points;
            assert_eq!((points[0].x, points[points.len() - 1].x), (-1.0, 1.0));
            assert!(points.windows(2).all(|w| w[0].x <= w[1].x));
            let c = centroid(points);
            assert!(
                (c - out.value).abs() < 1e-9,
                "{c} vs {} at {x:?}",
                out.value
            );
            for s in 0..=400 {
                let at = -1.0 + s as f64 * 0.005;
                let want = aggregate_at(&system.outputs[o], &out.activated, at);
                let got = interpolate(points, at);
                assert!((got - want).abs() < 1e-12, "{got} vs {want} at {at}");
            }
        }
    }
}

#[test]
fn curved_terms_are_sampled_and_say_so() {
    let mut system = paper_system(Defuzzifier::Centroid { resolution: 100 });
    system.outputs[0].terms[3] = NamedTerm::new(
        "ZE",
        Term::Gaussian {
            mean: 0.0,
            std_dev: 0.2,
        },
    );
    let mut engine = Engine::new(system);
    let explanation = engine.explain(&[0.0, 0.0]);
    let aggregate = explanation.outputs[0].aggregate.as_ref().unwrap();
    assert_eq!(aggregate.source, AggregateSource::Sampled);
    assert_eq!(aggregate.points.len(), engine::AGGREGATE_SAMPLES);
    let top = aggregate.points.iter().map(|p| p.mu).fold(0.0, f64::max);
    assert!(
        (top - 1.0).abs() < 1e-12,
        "the Gaussian at its mean, clipped at 1"
    );
    assert_eq!(
        explanation.outputs[1].aggregate.as_ref().unwrap().source,
        AggregateSource::Exact
    );
}

#[test]
fn the_default_names_the_uncovered_cells() {
    let mut system = paper_system(Defuzzifier::Centroid { resolution: 100 });
    // Only the rule of cell (ZE, ZE) is left: at (0.3, -1.6) none of the four cells
    // there has a rule.
    let keep = system.rule_blocks[0].rules[3 * 7 + 3].clone();
    system.rule_blocks[0].rules = vec![keep];
    system.outputs[0].default = 0.25;
    let mut engine = Engine::new(system);
    let explanation = engine.explain(&[0.3, -1.6]);
    let out = &explanation.outputs[0];
    assert_eq!(out.value, 0.25);
    assert!(out.activated.is_empty());
    let reason = out.default.as_ref().expect("the default was taken");
    assert_eq!(reason.taken, DefaultTaken::Default);
    assert_eq!(reason.rules, [0]);
    assert_eq!(explanation.rules[0].degree, Some(0.0));
    assert_eq!(reason.dimensions, [0, 1]);
    let cells: Vec<Vec<usize>> = reason.uncovered.iter().map(|c| c.terms.clone()).collect();
    assert_eq!(cells, [[3, 1], [3, 2], [4, 1], [4, 2]]);
    assert!(reason.outside.is_empty() && !reason.truncated);
    // At (0, 0) the remaining cell fires: no default.
    assert!(engine.explain(&[0.0, 0.0]).outputs[0].default.is_none());
}
