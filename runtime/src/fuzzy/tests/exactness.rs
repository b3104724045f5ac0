//! The fast path agrees with the reference path bit for bit (a sampled centroid that the
//! cell plan sums by runs: within `SAMPLED_SUMS_BOUND`); the exact centroid agrees with a
//! very fine sampled centroid.

use super::agree::assert_outputs_agree;
use super::build::*;
use crate::fuzzy::*;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// Evaluates both paths on `n` seeded random inputs (some beyond the ranges, a few NaN
/// and infinite) and asserts identical outputs ([`assert_outputs_agree`]).
fn assert_paths_agree(system: FuzzySystem, n: usize, seed: u64) {
    let mut fast = Engine::new(system.clone());
    let mut reference = Engine::new(system);
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let n_in = fast.system().inputs.len();
    let n_out = fast.system().outputs.len();
    let (mut a, mut b) = (vec![0.0; n_out], vec![0.0; n_out]);
    for k in 0..n {
        let x: Vec<f64> = (0..n_in)
            .map(|i| {
                let v = &fast.system().inputs[i];
                match k % 50 {
                    0 => f64::NAN,
                    1 => f64::INFINITY,
                    2 => v.min,
                    _ => {
                        let span = v.max - v.min;
                        v.min - 0.2 * span + 1.4 * span * rng.random::<f64>()
                    }
                }
            })
            .collect();
        fast.evaluate(&x, &mut a);
        reference.evaluate_reference(&x, &mut b);
        assert_outputs_agree(fast.system(), &a, &b, &format!("at {x:?}"));
    }
}

#[test]
fn fast_path_matches_reference_for_every_integral_defuzzifier() {
    for d in [
        Defuzzifier::Centroid { resolution: 100 },
        Defuzzifier::Bisector { resolution: 100 },
        Defuzzifier::SmallestOfMaximum { resolution: 101 },
        Defuzzifier::LargestOfMaximum { resolution: 100 },
        Defuzzifier::MeanOfMaximum { resolution: 500 },
        Defuzzifier::ExactCentroid,
    ] {
        assert_paths_agree(paper_system(d), 2000, 1);
    }
}

#[test]
fn fast_path_matches_reference_under_other_operators() {
    let centroid = Defuzzifier::Centroid { resolution: 100 };
    let mut product = paper_system(centroid);
    product.rule_blocks[0].conjunction = Some(TNorm::AlgebraicProduct);
    product.rule_blocks[0].implication = Some(TNorm::AlgebraicProduct);
    assert_paths_agree(product, 2000, 2);
    let mut sum = paper_system(centroid);
    for o in &mut sum.outputs {
        o.aggregation = Some(SNorm::AlgebraicSum);
    }
    sum.rule_blocks[0].implication = Some(TNorm::EinsteinProduct);
    assert_paths_agree(sum, 2000, 3);
    let mut hedged = paper_system(centroid);
    for (r, rule) in hedged.rule_blocks[0].rules.iter_mut().enumerate() {
        rule.weight = 0.5 + (r % 3) as f64 * 0.25;
        if let Antecedent::And(l, _) = &mut rule.antecedent
            && let Antecedent::Proposition(p) = l.as_mut()
        {
            p.hedges = vec![[Hedge::Very, Hedge::Somewhat, Hedge::Seldom][r % 3]];
        }
    }
    assert_paths_agree(hedged, 2000, 4);
    let mut weighted = paper_system(centroid);
    for o in &mut weighted.outputs {
        o.defuzzifier = Defuzzifier::WeightedAverage {
            kind: WeightedKind::Tsukamoto,
        };
    }
    assert_paths_agree(weighted, 2000, 5);
}

#[test]
fn rule_tables_fire_in_rule_order_or_fall_back() {
    // Cell firings need every output's rules in cell order and no consequent hedges;
    // out of order (the weighted average's sums depend on it) or hedged, the fast path
    // falls back to collecting and sorting the rules. The paper system's rules (one per
    // cell, a consequent for each output), with weights, exercise the firings themselves.
    let weighted = Defuzzifier::WeightedAverage {
        kind: WeightedKind::Tsukamoto,
    };
    let mut reversed = paper_system(weighted);
    reversed.rule_blocks[0].rules.reverse();
    assert_paths_agree(reversed, 2000, 8);
    let mut hedged = paper_system(weighted);
    for (r, rule) in hedged.rule_blocks[0].rules.iter_mut().enumerate() {
        rule.consequents[0].hedges = vec![[Hedge::Very, Hedge::Somewhat][r % 2]];
    }
    assert_paths_agree(hedged, 2000, 9);
    let mut merged = paper_system(Defuzzifier::ExactCentroid);
    for (r, rule) in merged.rule_blocks[0].rules.iter_mut().enumerate() {
        rule.weight = 0.25 + (r % 4) as f64 * 0.25;
    }
    assert_paths_agree(merged, 2000, 10);
}

#[test]
fn interleaved_centroids_match_reference_with_mixed_ranges_locks_and_gaps() {
    // Every output a tabled Centroid of the same resolution under maximum aggregation:
    // the fast path sums the outputs' centroids in one interleaved loop.
    let mut system = paper_system(Defuzzifier::Centroid { resolution: 100 });
    system.outputs[1].min = -2.0;
    system.outputs[1].max = 5.0;
    system.outputs[1].lock_range = true;
    system.outputs[2].lock_previous = true;
    system.outputs[2].default = f64::NAN;
    for (r, rule) in system.rule_blocks[0].rules.iter_mut().enumerate() {
        // Holes in the rule base, so that some inputs fire no rule for some outputs.
        if r % 4 == 0 {
            rule.enabled = false;
        }
        if r % 5 == 0 {
            rule.consequents.retain(|c| c.output != 0);
        }
    }
    assert_paths_agree(system.clone(), 3000, 6);
    let mut two = system;
    two.outputs.truncate(2);
    for rule in &mut two.rule_blocks[0].rules {
        rule.consequents.retain(|c| c.output < 2);
    }
    assert_paths_agree(two, 3000, 7);
}

/// Random piecewise-linear terms on [0, 10]: triangles, trapezoids, ramps, point lists.
fn random_terms(rng: &mut Pcg64Mcg, n: usize) -> Vec<NamedTerm> {
    (0..n)
        .map(|k| {
            let mut v: Vec<f64> = (0..4).map(|_| rng.random::<f64>() * 12.0 - 1.0).collect();
            v.sort_by(f64::total_cmp);
            let term = match k % 4 {
                0 => Term::Triangle {
                    a: v[0],
                    b: v[1],
                    c: v[3],
                },
                1 => Term::Trapezoid {
                    a: v[0],
                    b: v[1],
                    c: v[2],
                    d: v[3],
                },
                2 => Term::Ramp {
                    start: v[3],
                    end: v[1],
                },
                _ => Term::Discrete {
                    points: vec![(v[0], 0.0), (v[1], 0.7), (v[2], 0.3), (v[3], 1.0)],
                },
            };
            let mut t = NamedTerm::new(format!("t{k}"), term);
            t.height = 0.5 + 0.5 * rng.random::<f64>();
            t
        })
        .collect()
}

#[test]
fn exact_centroid_matches_a_million_samples() {
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    for case in 0..12 {
        let terms = random_terms(&mut rng, 5);
        let input_terms: Vec<NamedTerm> = (0..5)
            .map(|k| tri(&format!("i{k}"), k as f64 - 1.5, k as f64, k as f64 + 1.5))
            .collect();
        let implication = if case % 2 == 0 {
            TNorm::Minimum
        } else {
            TNorm::AlgebraicProduct
        };
        let rules: Vec<Rule> = (0..5)
            .map(|k| rule(is(0, k), vec![then(0, (k + case) % 5)]))
            .collect();
        let sys = |d| FuzzySystem {
            name: "random".into(),
            inputs: vec![input("x", 0.0, 4.0, input_terms.clone())],
            outputs: vec![output(
                "y",
                0.0,
                10.0,
                terms.clone(),
                Some(SNorm::Maximum),
                d,
            )],
            rule_blocks: vec![block(Some(implication), rules.clone())],
        };
        let mut exact = Engine::new(sys(Defuzzifier::ExactCentroid));
        let mut sampled = Engine::new(sys(Defuzzifier::Centroid {
            resolution: 1_000_000,
        }));
        for _ in 0..3 {
            let x = [rng.random::<f64>() * 4.0];
            let (mut a, mut b) = ([0.0], [0.0]);
            exact.evaluate(&x, &mut a);
            sampled.evaluate(&x, &mut b);
            assert!(
                (a[0] - b[0]).abs() < 1e-6,
                "case {case} at {x:?}: exact {} vs sampled {}",
                a[0],
                b[0]
            );
        }
    }
}

#[test]
fn exact_centroid_of_the_paper_system_matches_a_million_samples() {
    let mut exact = Engine::new(paper_system(Defuzzifier::ExactCentroid));
    let mut sampled = Engine::new(paper_system(Defuzzifier::Centroid {
        resolution: 1_000_000,
    }));
    let mut rng = Pcg64Mcg::seed_from_u64(11);
    for _ in 0..5 {
        let x = [
            rng.random::<f64>() * 6.0 - 3.0,
            rng.random::<f64>() * 6.0 - 3.0,
        ];
        let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
        exact.evaluate(&x, &mut a);
        sampled.evaluate(&x, &mut b);
        for o in 0..3 {
            assert!((a[o] - b[o]).abs() < 1e-6, "at {x:?}: {a:?} vs {b:?}");
        }
    }
}

/// The envelope merge as a plain sweep over every interval (exact.rs before its
/// one-sided runs): the oracle whose points `exact::max_merge` must emit, bit for bit.
fn plain_max_merge(a: &[(f64, f64)], b: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let piece = |p: &[(f64, f64)], c: &mut usize, xa: f64, xb: f64| {
        if xb <= p[0].0 || xa >= p[p.len() - 1].0 {
            return (0.0, 0.0);
        }
        while *c + 2 < p.len() && p[*c + 1].0 <= xa {
            *c += 1;
        }
        let (p0, p1): ((f64, f64), (f64, f64)) = (p[*c], p[*c + 1]);
        if p0.0 == xa && p1.0 == xb {
            (p0.1, p1.1)
        } else {
            let slope = (p1.1 - p0.1) / (p1.0 - p0.0);
            (p0.1 + slope * (xa - p0.0), p0.1 + slope * (xb - p0.0))
        }
    };
    let mut out = Vec::new();
    let (mut ia, mut ib, mut ca, mut cb) = (0, 0, 0, 0);
    let mut xa = a[0].0.min(b[0].0);
    let mut last = None;
    loop {
        while ia < a.len() && a[ia].0 <= xa {
            ia += 1;
        }
        while ib < b.len() && b[ib].0 <= xa {
            ib += 1;
        }
        let xb = match (a.get(ia), b.get(ib)) {
            (Some(p), Some(q)) => p.0.min(q.0),
            (Some(p), None) => p.0,
            (None, Some(q)) => q.0,
            (None, None) => break,
        };
        let la = piece(a, &mut ca, xa, xb);
        let lb = piece(b, &mut cb, xa, xb);
        let start = la.0.max(lb.0);
        if last != Some(start) {
            out.push((xa, start));
        }
        let (d0, d1) = (la.0 - lb.0, la.1 - lb.1);
        if d0 * d1 < 0.0 {
            let t = d0 / (d0 - d1);
            out.push((xa + (xb - xa) * t, la.0 + (la.1 - la.0) * t));
        }
        let end = la.1.max(lb.1);
        out.push((xb, end));
        last = Some(end);
        xa = xb;
    }
    out
}

#[test]
fn envelope_merge_emits_the_plain_sweeps_points() {
    // Random polylines on a coarse grid, so that the two often share abscissas, start or
    // end together, are disjoint or nested, jump (repeated abscissas, up to three) and
    // go negative; the merge must emit exactly the plain sweep's points.
    let mut rng = Pcg64Mcg::seed_from_u64(12);
    let polyline = |rng: &mut Pcg64Mcg| {
        let n = 2 + (rng.random::<u32>() % 6) as usize;
        let offset = (rng.random::<u32>() % 12) as f64 * 0.25;
        let mut x = offset;
        (0..n)
            .map(|k| {
                if k > 0 && rng.random::<u32>() % 5 != 0 {
                    x += (1 + rng.random::<u32>() % 4) as f64 * 0.25 * rng.random::<f64>();
                }
                let y = match rng.random::<u32>() % 6 {
                    0 => 0.0,
                    1 => -0.3 * rng.random::<f64>(),
                    2 => 0.5,
                    _ => rng.random::<f64>(),
                };
                (x, y)
            })
            .collect::<Vec<_>>()
    };
    let mut lone = 0;
    for _ in 0..20_000 {
        let (a, b) = (polyline(&mut rng), polyline(&mut rng));
        let mut merged = Vec::new();
        crate::fuzzy::exact::max_merge(&a, &b, |p| merged.push(p));
        let expected = plain_max_merge(&a, &b);
        let bits = |v: &[(f64, f64)]| -> Vec<(u64, u64)> {
            v.iter().map(|p| (p.0.to_bits(), p.1.to_bits())).collect()
        };
        assert_eq!(bits(&merged), bits(&expected), "{a:?} and {b:?}");
        lone += usize::from(a[0].0 != b[0].0 || a[a.len() - 1].0 != b[b.len() - 1].0);
    }
    // Most cases have one-sided runs.
    assert!(lone > 10_000, "{lone}");
}

#[test]
fn input_memberships_skip_only_exact_zeros() {
    // The fast path computes only the input terms whose zero interval holds the input:
    // by a scan for ordered partitions (triangles with point-list shoulders, as
    // PARTITION lowers them), by a check per term otherwise (terms out of order,
    // overlapping three at a time, gaussians without a zero interval, point lists with
    // non-zero ends, heights). Both must agree with the reference, also for NaN and
    // infinite inputs and with a disabled input.
    let partition = |lo: f64, hi: f64| {
        let step = (hi - lo) / 6.0;
        let peak = |k: usize| if k == 6 { hi } else { lo + k as f64 * step };
        (0..7)
            .map(|k| match k {
                0 => NamedTerm::new(
                    "s0",
                    Term::Discrete {
                        points: vec![(lo, 1.0), (peak(1), 0.0)],
                    },
                ),
                6 => NamedTerm::new(
                    "s6",
                    Term::Discrete {
                        points: vec![(peak(5), 0.0), (hi, 1.0)],
                    },
                ),
                _ => tri(&format!("t{k}"), peak(k - 1), peak(k), peak(k + 1)),
            })
            .collect::<Vec<_>>()
    };
    let mut rng = Pcg64Mcg::seed_from_u64(13);
    for case in 0..8 {
        let mut scattered = random_terms(&mut rng, 6);
        scattered.swap(0, 5);
        scattered.push(NamedTerm::new(
            "g",
            Term::Gaussian {
                mean: 5.0,
                std_dev: 1.5,
            },
        ));
        let first = if case % 2 == 0 {
            partition(0.0, 10.0)
        } else {
            scattered.clone()
        };
        let second = if case % 4 < 2 {
            partition(0.0, 10.0)
        } else {
            scattered
        };
        let (n0, n1) = (first.len(), second.len());
        let rules: Vec<Rule> = (0..n0 * n1)
            .map(|k| {
                rule(
                    and(is(0, k / n1), is(1, k % n1)),
                    vec![then(0, k % 5), then(1, (k / 3) % 5)],
                )
            })
            .collect();
        let out_terms = random_terms(&mut rng, 5);
        let mut system = FuzzySystem {
            name: "memberships".into(),
            inputs: vec![input("a", 0.0, 10.0, first), input("b", 0.0, 10.0, second)],
            outputs: vec![
                output(
                    "y",
                    0.0,
                    10.0,
                    out_terms.clone(),
                    Some(SNorm::Maximum),
                    Defuzzifier::Centroid { resolution: 100 },
                ),
                output(
                    "z",
                    0.0,
                    10.0,
                    out_terms,
                    Some(SNorm::Maximum),
                    Defuzzifier::ExactCentroid,
                ),
            ],
            rule_blocks: vec![block(Some(TNorm::Minimum), rules)],
        };
        assert_paths_agree(system.clone(), 1000, 20 + case);
        system.inputs[case as usize % 2].enabled = false;
        assert_paths_agree(system, 300, 30 + case);
    }
}

#[test]
fn exact_centroid_merges_repeated_terms_per_implication() {
    // Two rule blocks fire the same terms of one output, one clipping and one scaling:
    // a term repeated under the same implication merges into its first entry, under the
    // other it is a separate polyline. The reference path's sampled centroid, which
    // merges nothing, checks the result.
    let input_terms: Vec<NamedTerm> = (0..5)
        .map(|k| tri(&format!("i{k}"), k as f64 - 1.5, k as f64, k as f64 + 1.5))
        .collect();
    let mut rng = Pcg64Mcg::seed_from_u64(14);
    let terms = random_terms(&mut rng, 4);
    let rules = |shift: usize| -> Vec<Rule> {
        (0..5)
            .map(|k| rule(is(0, k), vec![then(0, (k + shift) % 4)]))
            .collect()
    };
    let sys = |d| FuzzySystem {
        name: "two implications".into(),
        inputs: vec![input("x", 0.0, 4.0, input_terms.clone())],
        outputs: vec![output(
            "y",
            0.0,
            10.0,
            terms.clone(),
            Some(SNorm::Maximum),
            d,
        )],
        rule_blocks: vec![
            block(Some(TNorm::Minimum), rules(0)),
            block(Some(TNorm::AlgebraicProduct), rules(1)),
        ],
    };
    let mut exact = Engine::new(sys(Defuzzifier::ExactCentroid));
    let mut sampled = Engine::new(sys(Defuzzifier::Centroid {
        resolution: 1_000_000,
    }));
    for k in 0..12 {
        let x = [k as f64 / 3.0 + 0.05];
        let (mut a, mut b) = ([0.0], [0.0]);
        exact.evaluate(&x, &mut a);
        sampled.evaluate_reference(&x, &mut b);
        assert!(
            (a[0] - b[0]).abs() < 1e-6,
            "at {x:?}: exact {} vs sampled {}",
            a[0],
            b[0]
        );
    }
}
