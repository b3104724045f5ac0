//! The padded kernel's arithmetic claims (see `padded.rs`): a slot that did not fire, a
//! lens clipped at 0 and a padding entry add zeros, which change no bit of a partial sum
//! that starts from `0.0 +`; and the two-lane polynomials give [`ClipSums::at`]'s bits.

use super::super::super::exact::Polyline;
use super::super::super::exact_pairwise::{ClipSums, PairwiseTerms};
use super::super::super::term::{NamedTerm, Term};
use super::two::{ClipPoly, Two};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// Triangles peaking at `peaks`, each from the previous peak to the next (the ends' feet
/// beyond `[-1, 1]`): a partition of `[-1, 1]`.
fn partition(peaks: &[f64]) -> Vec<NamedTerm> {
    (0..peaks.len())
        .map(|k| {
            let a = if k == 0 { -2.0 } else { peaks[k - 1] };
            let c = peaks.get(k + 1).copied().unwrap_or(2.0);
            NamedTerm::new(format!("T{k}"), Term::Triangle { a, b: peaks[k], c })
        })
        .collect()
}

/// The slots' `[term, lens]` sums of the paper's output partition (seven evenly spaced
/// terms on `[-1, 1]`) and of an uneven one, and the padding slot.
fn slot_sums() -> Vec<[ClipSums; 2]> {
    let even: Vec<f64> = (0..7).map(|k| -1.0 + f64::from(k) / 3.0).collect();
    let mut sums = Vec::new();
    for terms in [partition(&even), partition(&[-1.0, -0.7, 0.05, 0.3, 1.0])] {
        let polylines: Vec<Polyline> = terms
            .iter()
            .map(|t| Polyline::of_term(t, -1.0, 1.0).expect("piecewise linear"))
            .collect();
        let pw = PairwiseTerms::build(&polylines).expect("a partition");
        sums.extend(pw.finite_clip_sums().expect("finite coefficients"));
    }
    sums.push([ClipSums::NONE; 2]);
    sums
}

#[test]
fn a_slot_clipped_at_zero_adds_zeros_that_change_no_bit() {
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    // Partial sums as the kernel can hold them: `0.0 +` a term's sums, never `-0`.
    let mut partial: Vec<f64> = (0..200)
        .map(|_| 0.0 + (rng.random::<f64>() - 0.5) * 10f64.powi(rng.random_range(-300..300)))
        .collect();
    partial.extend([0.0, 0.0 + -0.0, 1e-310, -1e-310, 1.0, -1.0]);
    assert!(partial.iter().all(|s| s.to_bits() != (-0.0f64).to_bits()));
    for [term, lens] in slot_sums() {
        for sums in [term, lens] {
            let zeros = ClipPoly::of(&sums).at(0.0).lanes();
            assert!(zeros.iter().all(|z| *z == 0.0), "{sums:?}: {zeros:?}");
            for &s in &partial {
                for z in zeros {
                    assert_eq!((s + z).to_bits(), s.to_bits(), "{s:e} + {z:e}");
                    // A fired slot's term `t` less a zero lens is `t` (or a zero).
                    assert_eq!((s + (s - z)).to_bits(), (s + s).to_bits());
                }
            }
        }
    }
}

#[test]
fn two_lane_polynomials_give_the_scalar_polynomials_bits() {
    let mut rng = Pcg64Mcg::seed_from_u64(8);
    for [term, lens] in slot_sums() {
        for sums in [term, lens] {
            let poly = ClipPoly::of(&sums);
            let mut degrees = vec![0.0, sums.top, 1e-6, 0.5 * sums.top];
            degrees.extend((0..500).map(|_| rng.random::<f64>() * sums.top));
            for w in degrees {
                let scalar = sums.at(w);
                let lanes = poly.at(w).lanes();
                assert_eq!(
                    lanes.map(f64::to_bits),
                    scalar.map(f64::to_bits),
                    "{sums:?} at {w}"
                );
            }
        }
    }
    let sum = Two::new(1.0, 2.0)
        .add(Two::new(0.5, -4.0))
        .sub(Two::splat(0.25));
    assert_eq!(sum.mul(Two::splat(2.0)).lanes(), [2.5, -4.5]);
}
