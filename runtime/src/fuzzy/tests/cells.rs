//! The per-cell plan ([`crate::fuzzy::cells`]): which systems get one, and that it gives
//! the same bits as the general fast path and the reference path (a sampled centroid:
//! within [`SAMPLED_SUMS_BOUND`]), on seeded points and on every edge (breakpoints and
//! their margins, range ends, out of range, ±inf, NaN).

use super::agree::assert_outputs_agree;
use super::build::*;
use crate::fuzzy::op::MACHEPS;
use crate::fuzzy::*;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// Values of one input worth testing: every finite end of its terms' zero intervals and
/// of its terms' parameters, each nudged by one ulp both ways, the range ends, values
/// beyond them, the infinities and NaN.
fn edges(v: &InputVariable) -> Vec<f64> {
    let mut xs = vec![
        v.min,
        v.max,
        v.min - 1.0,
        v.max + 1.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        0.0,
    ];
    for t in &v.terms {
        let (lo, hi) = t.zero_outside();
        xs.extend([lo, hi]);
        match &t.term {
            Term::Triangle { a, b, c } => xs.extend([*a, *b, *c]),
            Term::Trapezoid { a, b, c, d } => xs.extend([*a, *b, *c, *d]),
            Term::Discrete { points } => xs.extend(points.iter().map(|p| p.0)),
            _ => {}
        }
    }
    let finite: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
    for x in finite {
        // fuzzylite's `is_eq` tolerance, where a term's branch changes (the plan's
        // pieces, cells/piece.rs, are proved to keep one branch up to it).
        for y in [x, x - MACHEPS, x + MACHEPS] {
            xs.extend([y, y.next_up(), y.next_down()]);
        }
    }
    xs
}

/// Evaluates the plan, the general fast path and the reference path on `n` seeded
/// points (a tenth beyond the ranges) and on every pair of edge values, and asserts
/// the same bits, output by output, including `lock_previous` state along the way.
fn assert_plan_agrees(system: FuzzySystem, n: usize, seed: u64) {
    let mut plan = Engine::new(system.clone());
    assert!(plan.has_cell_plan(), "{} should qualify", system.name);
    let mut general = Engine::new(system.clone()).without_cell_plan();
    let mut reference = Engine::new(system.clone());
    let (e0, e1) = (edges(&system.inputs[0]), edges(&system.inputs[1]));
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let mut points: Vec<[f64; 2]> = (0..n)
        .map(|_| {
            let mut x = |v: &InputVariable| {
                let span = v.max - v.min;
                v.min - 0.05 * span + 1.1 * span * rng.random::<f64>()
            };
            [x(&system.inputs[0]), x(&system.inputs[1])]
        })
        .collect();
    for &a in &e0 {
        for &b in &e1 {
            points.push([a, b]);
        }
    }
    let k = system.outputs.len();
    let (mut a, mut b, mut c) = (vec![0.0; k], vec![0.0; k], vec![0.0; k]);
    let mut inputs = vec![0.0; system.inputs.len()];
    for p in &points {
        inputs[..2].copy_from_slice(p);
        plan.evaluate(&inputs, &mut a);
        general.evaluate(&inputs, &mut b);
        reference.evaluate_reference(&inputs, &mut c);
        assert_outputs_agree(&system, &a, &b, &format!("plan vs general at {p:?}"));
        assert_outputs_agree(&system, &a, &c, &format!("plan vs reference at {p:?}"));
    }
}

#[test]
fn paper_system_agrees_bit_for_bit_on_seeded_and_edge_points() {
    assert_plan_agrees(
        lowered_paper_system(Defuzzifier::ExactCentroid),
        20_000,
        2018,
    );
}

/// The paper's partitions get a fixed formula ([`crate::fuzzy::cells::Piece`]) in every cell but those within
/// fuzzylite's tolerance of a vertex, and each piece is the general formula's value at
/// seeded points of its cell, bit for bit.
#[test]
fn pieces_cover_every_cell_away_from_the_vertices_and_match_the_formulas() {
    for system in [
        lowered_paper_system(Defuzzifier::ExactCentroid),
        paper_system(Defuzzifier::Centroid { resolution: 100 }),
    ] {
        let engine = Engine::new(system.clone());
        let layout = engine.cell_plan().expect("qualifies").layout();
        let mut rng = Pcg64Mcg::seed_from_u64(11);
        for input in &layout.inputs {
            let v = &system.inputs[input.input];
            let b = &input.breaks;
            for (c, pieces) in input.pieces.iter().enumerate() {
                let (lo, hi) = if c % 2 == 1 {
                    (b[c / 2], b[c / 2])
                } else {
                    (
                        c.checked_sub(2).map_or(f64::NEG_INFINITY, |k| b[k / 2]),
                        b.get(c / 2).copied().unwrap_or(f64::INFINITY),
                    )
                };
                let wide = hi - lo > 1e-4;
                let Some(pieces) = pieces else {
                    assert!(
                        !wide && lo != hi,
                        "{}: cell {c} ({lo}, {hi}) has no pieces",
                        v.name
                    );
                    continue;
                };
                let (from, to) = (lo.max(v.min - 1.0), hi.min(v.max + 1.0));
                for _ in 0..50 {
                    let x = if lo == hi {
                        lo
                    } else {
                        from + (to - from) * rng.random::<f64>()
                    };
                    if !(x > lo && x < hi) && lo != hi {
                        continue;
                    }
                    for (&t, piece) in input.cells[c].iter().zip(pieces) {
                        let general = v.terms[t].membership(x, TermContext::EMPTY);
                        assert_eq!(
                            piece.at(x).to_bits(),
                            general.to_bits(),
                            "{} term {t} at {x} in cell {c}: {piece:?}",
                            v.name
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn sampled_paper_systems_agree_within_the_bound_on_seeded_and_edge_points() {
    let cog = Defuzzifier::Centroid { resolution: 100 };
    assert_plan_agrees(lowered_paper_system(cog), 20_000, 2018);
    // The benchmark's system: peaks `b ± step` that miss their neighbours' by an ulp.
    assert_plan_agrees(paper_system(cog), 20_000, 2019);
}

#[test]
fn variants_agree_bit_for_bit() {
    variants_agree(Defuzzifier::ExactCentroid);
}

#[test]
fn sampled_variants_agree_within_the_bound() {
    variants_agree(Defuzzifier::Centroid { resolution: 100 });
    variants_agree(Defuzzifier::Centroid { resolution: 37 });
}

/// Outputs of both kinds in one plan (not interleaved), a single output, and an
/// output range off centre.
#[test]
fn mixed_and_single_sampled_outputs_agree_within_the_bound() {
    let mut mixed = lowered_paper_system(Defuzzifier::Centroid { resolution: 100 });
    mixed.outputs[1].defuzzifier = Defuzzifier::ExactCentroid;
    mixed.outputs[2].defuzzifier = Defuzzifier::Centroid { resolution: 51 };
    assert_plan_agrees(mixed, 5_000, 4);
    let mut single = lowered_paper_system(Defuzzifier::Centroid { resolution: 200 });
    single.outputs.truncate(1);
    single.outputs[0].min = -2.5;
    single.outputs[0].max = 4.0;
    for rule in &mut single.rule_blocks[0].rules {
        rule.consequents.retain(|c| c.output == 0);
    }
    single.rule_blocks[0]
        .rules
        .retain(|r| !r.consequents.is_empty());
    assert_plan_agrees(single, 5_000, 5);
    // More than 64 slots in all (unreferenced extra terms): per-output fired masks
    // instead of one word.
    let mut wide = lowered_paper_system(Defuzzifier::Centroid { resolution: 100 });
    for out in &mut wide.outputs {
        for k in 0..20 {
            let c = -3.0 + 0.3 * k as f64;
            out.terms.push(tri(&format!("X{k}"), c - 0.5, c, c + 0.5));
        }
    }
    assert_plan_agrees(wide, 5_000, 7);
}

/// Output terms that are -0.0 over some samples: the aggregate there is a zero of
/// either sign, depending on the order of the maxima; the plan skips those samples,
/// which must still give the same bits as the general path's sums over them.
#[test]
fn negative_zero_memberships_are_skipped_without_changing_a_bit() {
    let mut system = lowered_paper_system(Defuzzifier::Centroid { resolution: 100 });
    for out in &mut system.outputs {
        let (lo, step) = (out.min, (out.max - out.min) / 6.0);
        // A -0.0 plateau between the humps, and -0.0 ends.
        out.terms[3] = NamedTerm::new(
            "ZE",
            Term::Discrete {
                points: vec![
                    (lo + 2.0 * step, -0.0),
                    (lo + 2.5 * step, 1.0),
                    (lo + 2.8 * step, -0.0),
                    (lo + 3.2 * step, -0.0),
                    (lo + 3.5 * step, 0.7),
                    (lo + 4.0 * step, -0.0),
                ],
            },
        );
    }
    // Outside its points a discrete term takes its end values: -0.0 at most samples.
    let out = &system.outputs[0];
    let dx = (out.max - out.min) / 100.0;
    let negative_zeros = (0..100)
        .map(|i| out.terms[3].membership(out.min + (i as f64 + 0.5) * dx, TermContext::EMPTY))
        .filter(|m| m.to_bits() == (-0.0f64).to_bits())
        .count();
    assert!(negative_zeros > 50, "{negative_zeros} samples are -0.0");
    assert_plan_agrees(system, 5_000, 6);
}

fn variants_agree(defuzzifier: Defuzzifier) {
    let exact = || lowered_paper_system(defuzzifier);
    let mut product = exact();
    product.rule_blocks[0].conjunction = Some(TNorm::AlgebraicProduct);
    assert_plan_agrees(product, 5_000, 1);

    // Rules naming `ec` first, weights below 1, a disabled rule, and a hole in the table
    // (cells where nothing fires for an output: its DEFAULT, or its previous value).
    let mut mixed = exact();
    for (r, rule) in mixed.rule_blocks[0].rules.iter_mut().enumerate() {
        if r % 3 == 0
            && let Antecedent::And(l, rr) = &mut rule.antecedent
        {
            std::mem::swap(l, rr);
        }
        rule.weight = [1.0, 0.75, 0.5, 0.9][r % 4];
    }
    mixed.rule_blocks[0].rules[24].enabled = false;
    mixed.rule_blocks[0].rules.retain(|r| {
        let c = &r.consequents[0];
        !(c.output == 1 && c.term >= 5)
    });
    mixed.outputs[1].default = 0.25;
    mixed.outputs[2].lock_previous = true;
    mixed.outputs[2].lock_range = true;
    mixed.rule_blocks[0].rules.retain(|r| {
        let c = &r.consequents[0];
        !(c.output == 2 && c.term == 3)
    });
    mixed.inputs[1].lock_range = true;
    assert_plan_agrees(mixed, 5_000, 2);

    // Input terms of other shapes: a Gaussian (no bounded zero interval, listed in every
    // cell), a trapezoid and a rectangle (a jump) among triangles.
    let mut shapes = exact();
    shapes.inputs[0].terms[3] = NamedTerm::new(
        "ZE",
        Term::Gaussian {
            mean: 0.0,
            std_dev: 0.4,
        },
    );
    shapes.inputs[1].terms[2] = NamedTerm::new(
        "NS",
        Term::Trapezoid {
            a: -2.0,
            b: -1.2,
            c: -0.8,
            d: 0.0,
        },
    );
    shapes.inputs[1].terms[4] = NamedTerm::new(
        "PS",
        Term::Rectangle {
            start: 0.5,
            end: 1.5,
        },
    );
    assert_plan_agrees(shapes, 5_000, 3);
}

#[test]
fn systems_outside_the_plan_take_the_general_path() {
    let qualifies = |s: FuzzySystem| Engine::new(s).has_cell_plan();
    let exact = || lowered_paper_system(Defuzzifier::ExactCentroid);
    assert!(qualifies(exact()));
    assert!(qualifies(lowered_paper_system(Defuzzifier::Centroid {
        resolution: 100
    })));
    for other in [
        Defuzzifier::Bisector { resolution: 100 },
        Defuzzifier::MeanOfMaximum { resolution: 100 },
        Defuzzifier::WeightedAverage {
            kind: WeightedKind::Automatic,
        },
    ] {
        assert!(!qualifies(lowered_paper_system(other)), "{other:?}");
    }
    let mut summed = lowered_paper_system(Defuzzifier::Centroid { resolution: 100 });
    summed.outputs[0].aggregation = Some(SNorm::AlgebraicSum);
    assert!(!qualifies(summed));
    // Output peaks computed per term (`b ± step`) miss their neighbours' by an ulp: a
    // three-deep overlap, no pairwise closed form, so no plan.
    assert!(!qualifies(paper_system(Defuzzifier::ExactCentroid)));
    let mut bounded = exact();
    bounded.rule_blocks[0].conjunction = Some(TNorm::BoundedDifference);
    assert!(!qualifies(bounded));
    let mut product = exact();
    product.rule_blocks[0].implication = Some(TNorm::AlgebraicProduct);
    assert!(!qualifies(product));
    let mut two_blocks = exact();
    two_blocks
        .rule_blocks
        .push(two_blocks.rule_blocks[0].clone());
    assert!(!qualifies(two_blocks.clone()));
    two_blocks.rule_blocks[1].enabled = false;
    assert!(qualifies(two_blocks));
    let mut hedged = exact();
    hedged.rule_blocks[0].rules[5].consequents[0]
        .hedges
        .push(Hedge::Very);
    assert!(!qualifies(hedged));
    let mut single = exact();
    single.rule_blocks[0].rules[7].antecedent = is(0, 1);
    assert!(!qualifies(single));
    let mut same_input = exact();
    same_input.rule_blocks[0].rules[7].antecedent = and(is(0, 1), is(0, 2));
    assert!(!qualifies(same_input));
    // Overlapping output terms (not a partition): no closed form, no plan.
    let mut overlapping = exact();
    overlapping.outputs[0].terms[3] = tri("ZE", -0.9, 0.0, 0.9);
    assert!(!qualifies(overlapping));
}

/// The layout describes the plan: every rule whose two terms are non-zero at a point is
/// among the firings of the point's cell pair, with its own terms, weight, output term
/// and operand order, in rule order; and every listed term outside a cell is 0 in it.
#[test]
fn layout_lists_every_rule_that_can_fire_in_each_cell_pair() {
    let mut system = lowered_paper_system(Defuzzifier::ExactCentroid);
    for (r, rule) in system.rule_blocks[0].rules.iter_mut().enumerate() {
        if r % 5 == 0
            && let Antecedent::And(l, rr) = &mut rule.antecedent
        {
            std::mem::swap(l, rr);
        }
    }
    let engine = Engine::new(system.clone());
    let layout = engine.cell_plan().expect("qualifies").layout();
    let block = &system.rule_blocks[0];
    let operands = |r: usize| match &block.rules[r].antecedent {
        Antecedent::And(l, rr) => [l, rr].map(|p| match &**p {
            Antecedent::Proposition(p) => (p.variable, p.term.expect("a term")),
            _ => unreachable!("a rule table"),
        }),
        _ => unreachable!("a rule table"),
    };
    let cell_of = |k: usize, x: f64| {
        let b = &layout.inputs[k].breaks;
        let j = b.partition_point(|&v| v < x);
        2 * j + usize::from(b.get(j) == Some(&x))
    };
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    let mut points: Vec<[f64; 2]> = (0..2_000)
        .map(|_| {
            [
                rng.random::<f64>() * 7.0 - 3.5,
                rng.random::<f64>() * 7.0 - 3.5,
            ]
        })
        .collect();
    points.extend(
        layout.inputs[0]
            .breaks
            .iter()
            .zip(&layout.inputs[1].breaks)
            .map(|(&a, &b)| [a, b]),
    );
    let ctx = TermContext::EMPTY;
    for p in points {
        let (c0, c1) = (cell_of(0, p[0]), cell_of(1, p[1]));
        let mu = |k: usize, t: usize| {
            system.inputs[layout.inputs[k].input].terms[t].membership(p[k], ctx)
        };
        for k in 0..2 {
            let listed = &layout.inputs[k].cells[[c0, c1][k]];
            for t in 0..system.inputs[layout.inputs[k].input].terms.len() {
                assert!(
                    listed.contains(&t) || mu(k, t) == 0.0,
                    "{p:?}: term {t} of input {k}"
                );
            }
        }
        let firings = &layout.pairs[c0 * layout.inputs[1].cells.len() + c1];
        assert!(
            firings.windows(2).all(|w| w[0].rule <= w[1].rule),
            "rule order"
        );
        for f in firings {
            let rule = &block.rules[f.rule];
            let [l, r] = operands(f.rule);
            assert_eq!(f.swapped, l.0 == VariableRef::Input(layout.inputs[1].input));
            let (first, second) = if f.swapped { (r, l) } else { (l, r) };
            assert_eq!([first.1, second.1], f.terms);
            assert_eq!(f.weight, rule.weight);
            assert!(
                rule.consequents
                    .iter()
                    .any(|c| (c.output, c.term) == (f.output, f.term)),
                "rule {}'s consequent",
                f.rule
            );
        }
        for (r, rule) in block.rules.iter().enumerate() {
            let [l, rr] = operands(r);
            let (first, second) = if l.0 == VariableRef::Input(layout.inputs[0].input) {
                (l, rr)
            } else {
                (rr, l)
            };
            if rule.enabled && mu(0, first.1) != 0.0 && mu(1, second.1) != 0.0 {
                assert!(
                    firings.iter().any(|f| f.rule == r),
                    "{p:?}: rule {r} missing"
                );
            }
        }
    }
}

/// The uniform-grid index ([`crate::fuzzy::cells::grid`]) finds the bisection's cell for
/// every input: on the paper systems' breaks (which must get a grid), on seeded break
/// sets with clusters closer than a bucket and gaps wider than many, at every break, its
/// tolerance margins and their neighbours by one ulp, far outside, ±0, ±inf, the
/// largest finite values and random points.
#[test]
fn grid_cells_are_the_bisections_cells() {
    use crate::fuzzy::cells::grid::{CellGrid, search};
    let mut sets: Vec<Vec<f64>> = Vec::new();
    for system in [
        lowered_paper_system(Defuzzifier::ExactCentroid),
        paper_system(Defuzzifier::Centroid { resolution: 100 }),
    ] {
        let layout = Engine::new(system).cell_plan().expect("qualifies").layout();
        for input in layout.inputs {
            assert!(
                CellGrid::build(&input.breaks).is_some(),
                "the paper's breaks get a grid: {:?}",
                input.breaks
            );
            sets.push(input.breaks);
        }
    }
    let mut rng = Pcg64Mcg::seed_from_u64(12);
    for n in 1..60 {
        let scale = [1e-3, 1.0, 1e3, 1e12][n % 4];
        let mut breaks: Vec<f64> = Vec::new();
        while breaks.len() < n {
            let b = scale * (rng.random::<f64>() * 20.0 - 10.0);
            // Clusters: a break's margins, or its neighbours by an ulp.
            match rng.random_range(0..4) {
                0 => breaks.extend([b - MACHEPS, b, b + MACHEPS]),
                1 => breaks.extend([b.next_down(), b, b.next_up()]),
                _ => breaks.push(b),
            }
        }
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        sets.push(breaks);
    }
    sets.push(vec![0.0]);
    sets.push(vec![-f64::MAX, f64::MAX]);
    let mut built = 0;
    for breaks in &sets {
        let Some(grid) = CellGrid::build(breaks) else {
            continue;
        };
        built += 1;
        let (lo, hi) = (breaks[0], breaks[breaks.len() - 1]);
        let span = (hi - lo).max(1.0);
        let mut xs = vec![
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            -f64::MAX,
            lo - span,
            hi + span,
        ];
        for &b in breaks {
            for y in [b, b - MACHEPS, b + MACHEPS] {
                xs.extend([y, y.next_up(), y.next_down()]);
            }
        }
        xs.extend((0..2000).map(|_| lo - 0.1 * span + 1.2 * span * rng.random::<f64>()));
        for x in xs {
            assert_eq!(
                grid.cell(x),
                search(breaks, x),
                "x = {x:e} in breaks {breaks:?}"
            );
        }
    }
    assert!(
        built > sets.len() / 2,
        "{built} of {} sets got a grid",
        sets.len()
    );
}

/// An input whose breaks crowd more than [`crate::fuzzy::cells::grid::SCAN`] into a
/// bucket at every bucket count (a triangle narrower than its vertices' tolerance
/// margins: six breaks within 2e-5, off the span's midpoints) gets no grid, and its
/// plan, searching the breaks by bisection, still agrees bit for bit.
#[test]
fn plans_without_a_grid_search_by_bisection_and_agree() {
    use crate::fuzzy::cells::grid::CellGrid;
    let mut system = lowered_paper_system(Defuzzifier::ExactCentroid);
    system.inputs[0].terms[3] = tri("ZE", 0.3 - 1e-7, 0.3, 0.3 + 1e-7);
    let layout = Engine::new(system.clone())
        .cell_plan()
        .expect("qualifies")
        .layout();
    assert!(CellGrid::build(&layout.inputs[0].breaks).is_none());
    assert!(CellGrid::build(&layout.inputs[1].breaks).is_some());
    assert_plan_agrees(system, 5_000, 7);
}

/// Triangles with the given peaks, each from the previous peak to the next (the ends'
/// feet one step beyond): a partition with uneven spacing.
fn uneven_partition(peaks: &[f64]) -> Vec<NamedTerm> {
    (0..peaks.len())
        .map(|k| {
            let a = if k == 0 { peaks[0] - 1.0 } else { peaks[k - 1] };
            let c = peaks.get(k + 1).copied().unwrap_or(peaks[k] + 1.0);
            tri(&format!("T{k}"), a, peaks[k], c)
        })
        .collect()
}

/// A rule table over uneven partitions: 3 and 5 input terms, 4 and 6 output terms, holes
/// (input pairs without a rule for an output), rules with several consequents and
/// weights below 1, and a rule naming the second input first.
fn uneven_system() -> FuzzySystem {
    let e = input("e", -2.0, 2.0, uneven_partition(&[-2.0, -0.3, 2.0]));
    let ec = input(
        "ec",
        -1.0,
        3.0,
        uneven_partition(&[-1.0, 0.1, 0.5, 1.7, 3.0]),
    );
    let exact = Defuzzifier::ExactCentroid;
    let max = Some(SNorm::Maximum);
    let mut u = output(
        "u",
        -1.0,
        1.0,
        uneven_partition(&[-1.0, -0.2, 0.4, 1.0]),
        max,
        exact,
    );
    u.default = 0.0;
    let mut v = output(
        "v",
        0.0,
        5.0,
        uneven_partition(&[0.0, 1.0, 1.5, 2.0, 4.0, 5.0]),
        max,
        exact,
    );
    v.lock_previous = true;
    let mut rules = Vec::new();
    for i in 0..3 {
        for j in 0..5 {
            let mut consequents = vec![then(0, (i + j) % 4)];
            if (i * 5 + j) % 4 != 1 {
                consequents.push(then(1, (2 * i + 3 * j) % 6));
            }
            if (i, j) == (1, 2) {
                continue;
            }
            let antecedent = if (i + j) % 5 == 0 {
                and(is(1, j), is(0, i))
            } else {
                and(is(0, i), is(1, j))
            };
            let mut r = rule(antecedent, consequents);
            r.weight = [1.0, 0.8, 0.55][(i + j) % 3];
            rules.push(r);
        }
    }
    FuzzySystem {
        name: "uneven".into(),
        inputs: vec![e, ec],
        outputs: vec![u, v],
        rule_blocks: vec![block(Some(TNorm::Minimum), rules)],
    }
}

/// The padded bytes of a system's plan (`None`: no plan, or the general plan only).
fn padded_bytes(system: FuzzySystem) -> Option<usize> {
    Engine::new(system).cell_plan()?.padded_bytes()
}

#[test]
fn the_paper_systems_exact_centroid_takes_padded_pairs_that_fit_in_l1() {
    let bytes = padded_bytes(lowered_paper_system(Defuzzifier::ExactCentroid));
    let bytes = bytes.expect("the paper's exact system has padded pairs");
    // 64 pairs × 3 outputs × 48 bytes, the memberships and the slot sums.
    eprintln!("padded pairs of the paper's system: {bytes} bytes");
    assert!(bytes <= 16 << 10, "{bytes} bytes");
    let mut product = lowered_paper_system(Defuzzifier::ExactCentroid);
    product.rule_blocks[0].conjunction = Some(TNorm::AlgebraicProduct);
    assert!(padded_bytes(product).is_some());
    // The sampled centroid keeps the general plan.
    let sampled = lowered_paper_system(Defuzzifier::Centroid { resolution: 100 });
    assert_eq!(padded_bytes(sampled), None);
}

#[test]
fn uneven_partitions_take_padded_pairs_and_agree_bit_for_bit() {
    assert!(padded_bytes(uneven_system()).is_some());
    assert_plan_agrees(uneven_system(), 20_000, 11);
    let mut product = uneven_system();
    product.rule_blocks[0].conjunction = Some(TNorm::AlgebraicProduct);
    assert_plan_agrees(product, 20_000, 12);
}

#[test]
fn systems_the_padded_pairs_cannot_hold_keep_the_general_plan_and_agree() {
    // Two rules of one output reading the same pair of terms: one weight per
    // conjunction cannot hold them.
    let mut twice = uneven_system();
    let mut extra = rule(and(is(0, 0), is(1, 0)), vec![then(0, 3)]);
    extra.weight = 0.6;
    twice.rule_blocks[0].rules.push(extra);
    assert_eq!(padded_bytes(twice.clone()), None);
    assert_plan_agrees(twice, 5_000, 13);
    // Gaussian input terms: every cell lists all of them, more than a padded pair holds.
    let mut gaussians = uneven_system();
    for (k, t) in gaussians.inputs[1].terms.iter_mut().enumerate() {
        t.term = Term::Gaussian {
            mean: -1.0 + k as f64,
            std_dev: 0.5,
        };
    }
    assert_eq!(padded_bytes(gaussians.clone()), None);
    assert_plan_agrees(gaussians, 5_000, 14);
    // A sampled output next to an exact one.
    let mut mixed = uneven_system();
    mixed.outputs[1].defuzzifier = Defuzzifier::Centroid { resolution: 200 };
    assert_eq!(padded_bytes(mixed), None);
}
