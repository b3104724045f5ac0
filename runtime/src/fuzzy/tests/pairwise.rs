//! The closed form for pairwise-overlapping terms (exact_pairwise.rs) against the
//! envelope merge (exact.rs): both are exact, so they agree up to rounding.

use crate::fuzzy::exact::{self, ActiveTerm, ExactScratch, Polyline};
use crate::fuzzy::exact_pairwise::{self, PairwiseTerms};
use crate::fuzzy::*;
use num_rational::BigRational;
use num_traits::ToPrimitive;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// A random partition of `[lo, hi]`: sorted peaks, triangles between neighbours'
/// peaks, two-point shoulders at the ends, random heights; with `gaps`, every term
/// ends before its neighbour's peak and some neighbours do not meet at all.
fn partition(rng: &mut Pcg64Mcg, lo: f64, hi: f64, gaps: bool) -> Vec<Polyline> {
    let n = 2 + (rng.random::<u32>() % 7) as usize;
    let mut peaks: Vec<f64> = (0..n - 2)
        .map(|_| lo + (hi - lo) * rng.random::<f64>())
        .collect();
    peaks.sort_by(f64::total_cmp);
    peaks.insert(0, lo);
    peaks.push(hi);
    peaks.dedup();
    let n = peaks.len();
    let shrink = |rng: &mut Pcg64Mcg, from: f64, to: f64| {
        let f = 0.2 + rng.random::<f64>();
        if gaps && f < 1.0 {
            from + (to - from) * f
        } else {
            to
        }
    };
    (0..n)
        .map(|k| {
            let term = if k == 0 {
                Term::Discrete {
                    points: vec![(lo, 1.0), (shrink(rng, lo, peaks[1]), 0.0)],
                }
            } else if k == n - 1 {
                Term::Discrete {
                    points: vec![(shrink(rng, hi, peaks[k - 1]), 0.0), (hi, 1.0)],
                }
            } else {
                Term::Triangle {
                    a: shrink(rng, peaks[k], peaks[k - 1]),
                    b: peaks[k],
                    c: shrink(rng, peaks[k], peaks[k + 1]),
                }
            };
            let mut t = NamedTerm::new(format!("t{k}"), term);
            t.height = if rng.random::<u32>() % 3 == 0 {
                0.3 + 0.7 * rng.random::<f64>()
            } else {
                1.0
            };
            Polyline::of_term(&t, lo, hi).expect("piecewise linear")
        })
        .collect()
}

#[test]
fn closed_form_agrees_with_the_envelope_merge_to_a_few_ulps() {
    let mut rng = Pcg64Mcg::seed_from_u64(2026);
    let mut scratch = ExactScratch::default();
    let (mut worst, mut same, mut cases) = (0.0f64, 0, 0);
    for case in 0..20_000 {
        let (lo, hi) = match case % 3 {
            0 => (-1.0, 1.0),
            1 => (-3.0, 3.0),
            _ => (100.0, 100.0 + 50.0 * rng.random::<f64>() + 0.1),
        };
        let polylines = partition(&mut rng, lo, hi, case % 4 == 3);
        let Some(pw) = PairwiseTerms::build(&polylines) else {
            panic!("{polylines:?}")
        };
        let chosen: Vec<usize> = (0..polylines.len())
            .filter(|_| rng.random::<u32>() % 3 != 0)
            .collect();
        let mut active: Vec<ActiveTerm> = chosen
            .into_iter()
            .map(|term| ActiveTerm {
                term,
                degree: match rng.random::<u32>() % 8 {
                    0 => 1.0,
                    1 => 1.0 + rng.random::<f64>(),
                    _ => rng.random::<f64>() + 1e-9,
                },
                implication: TNorm::Minimum,
            })
            .collect();
        if active.is_empty() {
            continue;
        }
        // Activation order is arbitrary.
        for k in (1..active.len()).rev() {
            active.swap(k, rng.random::<u32>() as usize % (k + 1));
        }
        let merged = exact::centroid(&polylines, &active, &mut scratch);
        let closed = exact_pairwise::centroid(Some(&pw), &polylines, &active, &mut scratch);
        // Both are exact; each rounds a few dozen operations on abscissas of magnitude
        // up to max(|lo|, |hi|), so they differ by a few ulps of that magnitude (at
        // most 3.7 epsilons of it over these cases when this test was written with the
        // corner form, 4.4 with the polynomial form; ranges far from 0 cancel most).
        // Each one's distance to the exact integral is bounded below.
        let ulps = (closed - merged).abs() / (f64::EPSILON * lo.abs().max(hi.abs()));
        assert!(
            ulps <= 8.0,
            "case {case}: closed {closed} vs merge {merged} ({ulps} ulps), {polylines:?} {active:?}"
        );
        worst = worst.max(ulps);
        same += usize::from(closed == merged);
        cases += 1;
    }
    eprintln!("closed form vs merge: worst {worst} ulps, {same} of {cases} identical");
    // The degree slots are left zeroed: a second call sees no stale degrees.
    assert!(scratch.degrees_are_clear());
}

#[test]
fn other_shapes_and_deep_overlaps_have_no_pairwise_structure() {
    let poly = |term: Term| Polyline::of_term(&NamedTerm::new("t", term), 0.0, 10.0).unwrap();
    let tri = |a, b, c| poly(Term::Triangle { a, b, c });
    // Three deep: the first and third overlap.
    assert!(
        PairwiseTerms::build(&[tri(0.0, 2.0, 6.0), tri(1.0, 3.0, 5.0), tri(4.0, 6.0, 8.0)])
            .is_none()
    );
    // Neighbours overlapping past a peak.
    assert!(PairwiseTerms::build(&[tri(0.0, 4.0, 6.0), tri(3.0, 5.0, 8.0)]).is_none());
    // A rectangle (vertical sides inside the range) and a multi-vertex list.
    assert!(
        PairwiseTerms::build(&[poly(Term::Rectangle {
            start: 2.0,
            end: 4.0
        })])
        .is_none()
    );
    assert!(
        PairwiseTerms::build(&[poly(Term::Discrete {
            points: vec![(0.0, 0.0), (2.0, 0.8), (5.0, 0.3), (7.0, 0.9), (10.0, 0.0)]
        })])
        .is_none()
    );
    // A partition with trapezoids and a disjoint term is pairwise.
    let trap = poly(Term::Trapezoid {
        a: 0.0,
        b: 1.0,
        c: 2.0,
        d: 4.0,
    });
    assert!(PairwiseTerms::build(&[tri(3.0, 5.0, 6.0), trap, tri(7.0, 8.0, 9.0)]).is_some());
}

#[test]
fn product_implication_nan_and_repeated_terms_take_the_merge_bit_for_bit() {
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    let mut scratch = ExactScratch::default();
    for case in 0..2_000 {
        let polylines = partition(&mut rng, -1.0, 1.0, false);
        let pw = PairwiseTerms::build(&polylines).unwrap();
        let n = polylines.len();
        let mut active: Vec<ActiveTerm> = (0..n)
            .map(|term| ActiveTerm {
                term,
                degree: rng.random::<f64>(),
                implication: TNorm::Minimum,
            })
            .collect();
        let k = rng.random::<u32>() as usize % n;
        match case % 4 {
            0 => active[k].implication = TNorm::AlgebraicProduct,
            1 => active[k].degree = f64::NAN,
            2 => active[k].degree = 0.0,
            _ => active.push(ActiveTerm {
                implication: TNorm::AlgebraicProduct,
                ..active[k]
            }),
        }
        let merged = exact::centroid(&polylines, &active, &mut scratch);
        let closed = exact_pairwise::centroid(Some(&pw), &polylines, &active, &mut scratch);
        assert_eq!(closed.to_bits(), merged.to_bits(), "case {case}");
        assert!(scratch.degrees_are_clear(), "case {case}");
    }
}

#[test]
fn the_lowered_paper_partition_takes_the_closed_form() {
    // Seven terms on [-1, 1] as `PARTITION` lowers them (runtime/benches/common): shared
    // peaks, triangles inside, two-point shoulders. Were they refused, COG_EXACT would
    // fall back to the merge silently and only get slower. (Peaks computed separately
    // per term, as `b - step` and `b + step`, can miss a neighbour's by an ulp: a real
    // three-deep overlap, which is refused.)
    let (lo, hi) = (-1.0, 1.0);
    let step = (hi - lo) / 6.0;
    let peak = |k: usize| if k == 6 { hi } else { lo + k as f64 * step };
    let polylines: Vec<Polyline> = (0..7)
        .map(|k| {
            let term = match k {
                0 => Term::Discrete {
                    points: vec![(lo, 1.0), (peak(1), 0.0)],
                },
                6 => Term::Discrete {
                    points: vec![(peak(5), 0.0), (hi, 1.0)],
                },
                _ => Term::Triangle {
                    a: peak(k - 1),
                    b: peak(k),
                    c: peak(k + 1),
                },
            };
            Polyline::of_term(&NamedTerm::new("t", term), lo, hi).expect("piecewise linear")
        })
        .collect();
    assert!(PairwiseTerms::build(&polylines).is_some());
}

/// A polyline's value at `x` (0 outside its vertices), by search: the sampling oracle.
fn value(points: &[(f64, f64)], x: f64) -> f64 {
    match points.windows(2).find(|w| w[0].0 <= x && x <= w[1].0) {
        Some(w) if w[1].0 > w[0].0 => w[0].1 + (w[1].1 - w[0].1) * (x - w[0].0) / (w[1].0 - w[0].0),
        _ => 0.0,
    }
}

#[test]
fn closed_form_matches_a_million_samples() {
    // Independent of the merge: the midpoint rule over 10^6 cells, whose error for a
    // piecewise-linear aggregate with a few dozen kinks is far below 1e-7 of the range.
    let mut rng = Pcg64Mcg::seed_from_u64(99);
    let mut scratch = ExactScratch::default();
    for case in 0..12 {
        let (lo, hi) = (-3.0, 3.0);
        let polylines = partition(&mut rng, lo, hi, case % 2 == 1);
        let pw = PairwiseTerms::build(&polylines).expect("pairwise");
        let active: Vec<ActiveTerm> = (0..polylines.len())
            .map(|term| ActiveTerm {
                term,
                degree: 0.05 + rng.random::<f64>(),
                implication: TNorm::Minimum,
            })
            .collect();
        let closed = exact_pairwise::centroid(Some(&pw), &polylines, &active, &mut scratch);
        let n = 1_000_000;
        let (mut area, mut moment) = (0.0, 0.0);
        for i in 0..n {
            let x = lo + (hi - lo) * (i as f64 + 0.5) / n as f64;
            let y = active
                .iter()
                .map(|a| value(&polylines[a.term].points, x).min(a.degree))
                .fold(0.0, f64::max);
            area += y;
            moment += x * y;
        }
        let sampled = moment / area;
        assert!(
            (closed - sampled).abs() < 1e-7 * (hi - lo),
            "case {case}: closed {closed} vs sampled {sampled}"
        );
    }
}

/// Twice the area and six times the first moment of the trapezoid `(l, 0) (p, m) (q, m)
/// (r, 0)`, exactly: the rational reference's one formula.
fn exact_trapezoid(
    l: &BigRational,
    p: &BigRational,
    q: &BigRational,
    r: &BigRational,
    m: &BigRational,
) -> [BigRational; 2] {
    let (two, three) = (
        BigRational::from_integer(2.into()),
        BigRational::from_integer(3.into()),
    );
    let (du0, du1, du2) = (p - l, q - p, r - q);
    let area2 = m * (&du0 + &two * &du1 + &du2);
    let moment6 = m * (&du0 * (l + &two * p) + &three * &du1 * (p + q) + &du2 * (&two * q + r));
    [area2, moment6]
}

/// The exact centroid of `max_k min(term_k, d_k)` over the slots of a pairwise
/// partition, in rational arithmetic from the slots' corners and heights (not from their
/// rounded edge slopes or lenses): `Σ clipped terms − Σ clipped lenses`, as `max(A, B) = A +
/// B − min(A, B)` holds exactly for neighbours that overlap on one falling and one rising
/// edge.
fn exact_centroid(slots: &[exact_pairwise::Slot], degrees: &[f64]) -> f64 {
    let q = |v: f64| BigRational::from_float(v).expect("finite");
    let zero = BigRational::from_integer(0.into());
    let (mut area2, mut moment6) = (zero.clone(), zero.clone());
    for (k, (slot, &d)) in slots.iter().zip(degrees).enumerate() {
        if d <= 0.0 {
            continue;
        }
        let t = slot.shape;
        let (l, b, c, r, h) = (q(t.l), q(t.b), q(t.c), q(t.r), q(t.h));
        let m = q(d.min(t.h));
        let p = &l + &m * (&b - &l) / &h;
        let pr = &r - &m * (&r - &c) / &h;
        let [a, mo] = exact_trapezoid(&l, &p, &pr, &r, &m);
        area2 += a;
        moment6 += mo;
        if slot.lens.is_none() || degrees[k - 1] <= 0.0 {
            continue;
        }
        // The lens under the previous term's falling and this term's rising edge.
        let n = slots[k - 1].shape;
        let (nc, nr, nh) = (q(n.c), q(n.r), q(n.h));
        let m = q(degrees[k - 1].min(d).min(n.h).min(t.h));
        // Rising: y = h (x − l) / (b − l); falling: y = nh (nr − x) / (nr − nc).
        let (sr, sf) = (&h / (&b - &l), &nh / (&nr - &nc));
        let x = (&sr * &l + &sf * &nr) / (&sr + &sf);
        let y = &sr * (&x - &l);
        let [a, mo] = if m >= y {
            exact_trapezoid(&l, &x, &x, &nr, &y)
        } else {
            exact_trapezoid(&l, &(&l + &m / &sr), &(&nr - &m / &sf), &nr, &m)
        };
        area2 -= a;
        moment6 -= mo;
    }
    (moment6 / (BigRational::from_integer(3.into()) * area2))
        .to_f64()
        .expect("finite")
}

#[test]
fn closed_form_is_within_a_few_ulps_of_the_exact_integral() {
    // Rational reference on random partitions, ranges near 0 and far from it (where the
    // moments about 0 cancel most), degrees below, at and above the terms' heights. The
    // error is measured in epsilons of max(|lo|, |hi|): the centroid's own rounding unit
    // for an abscissa of that size.
    let mut rng = Pcg64Mcg::seed_from_u64(11);
    let mut scratch = ExactScratch::default();
    let (mut worst_closed, mut worst_merge) = ([0.0f64; 4], [0.0f64; 4]);
    for case in 0..4_000 {
        let (lo, hi) = match case % 4 {
            0 => (-1.0, 1.0),
            1 => (-3.0, 7.0),
            2 => (100.0, 100.0 + 50.0 * rng.random::<f64>() + 0.1),
            _ => (1000.0, 1000.0 + rng.random::<f64>() + 0.01),
        };
        let polylines = partition(&mut rng, lo, hi, case % 3 == 2);
        let pw = PairwiseTerms::build(&polylines).expect("pairwise");
        let slots = pw
            .in_term_order()
            .expect("a partition is in position order");
        let degrees: Vec<f64> = (0..polylines.len())
            .map(|_| match rng.random::<u32>() % 8 {
                0 => 0.0,
                1 => 1.0,
                2 => 1.0 + rng.random::<f64>(),
                _ => rng.random::<f64>() + 1e-9,
            })
            .collect();
        let active: Vec<ActiveTerm> = (0..polylines.len())
            .filter(|&t| degrees[t] > 0.0)
            .map(|term| ActiveTerm {
                term,
                degree: degrees[term],
                implication: TNorm::Minimum,
            })
            .collect();
        if active.is_empty() {
            continue;
        }
        let exact = exact_centroid(slots, &degrees);
        let closed = exact_pairwise::centroid(Some(&pw), &polylines, &active, &mut scratch);
        let merged = exact::centroid(&polylines, &active, &mut scratch);
        let unit = f64::EPSILON * lo.abs().max(hi.abs());
        let (e_closed, e_merge) = ((closed - exact).abs() / unit, (merged - exact).abs() / unit);
        assert!(
            e_closed <= 4.0,
            "case {case}: closed {closed} vs exact {exact} ({e_closed} eps), {polylines:?} {degrees:?}"
        );
        let range = case % 4;
        worst_closed[range] = worst_closed[range].max(e_closed);
        worst_merge[range] = worst_merge[range].max(e_merge);
    }
    eprintln!(
        "worst error in eps of max(|lo|, |hi|) per range kind: closed form {worst_closed:?}, merge {worst_merge:?}"
    );
}
