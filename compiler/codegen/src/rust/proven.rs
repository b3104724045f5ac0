//! The bound the header proves, beside the one it measures, for a sampled centroid
//! (`COG`) in `f64`.
//!
//! In `f64` the generated code and the engine compute the same samples `y_i ≥ 0` (the
//! same degrees, rows and positions `x_i`: the firings are the engine's bits, as the
//! analytic centroid's tests show) and differ only in the order in which they sum
//! `M = Σ y_i x_i` and `A = Σ y_i`: the general path four lanes from its first visited
//! sample, the unrolled path and the engine's cell plan four lanes by sample index, the
//! engine's general path in sample order. Any order of `n` sums of non-negative terms
//! gives `|Â − A| ≤ γ_{n−1} A`, and of the rounded products `|M̂ − M| ≤ γ_n Σ |y_i x_i| ≤
//! γ_n X A` (`X = max |x_i|`, `γ_k = k u / (1 − k u)`, `u = 2^−53`; Higham, *Accuracy
//! and Stability of Numerical Algorithms*, §4.2), so with `|M / A| ≤ X`:
//! `|fl(M̂ / Â) − M / A| ≤ X ((1 + u) 2 γ_n / (1 − γ_n) + u)`, whatever `A`; two such
//! computations lie within twice that of each other. [`sums_bound`] is that figure with
//! `X` the output's scale `max(|min|, |max|)`; clamping to the range can only bring two
//! values closer. The engine's sums by runs (high resolutions, `cells/sampled/runs.rs`)
//! are not sums of the samples, so there only its contract, `SAMPLED_SUMS_BOUND` of the
//! scale (tested, not proven), covers them; the header states both.
//!
//! The unrolled path's closed-form runs (`plan/sampled/runs.rs`) are not sums of the
//! samples either, and [`runs_bound`] is their figure. Against the exact sums of the
//! engine's samples the generated `Â` and `M̂` differ by, relative to `A` and to `X A`:
//! - the samples the line's index puts on the wrong side of the clip: each within the
//!   row's `error` of the level, which is then at least the sample less that error, so
//!   that the aggregate's area is at least the slot's row clipped there; together at
//!   most `μ A` (`μ` the output's terms' `misassignment`, summed), `μ X A` in the moment;
//! - the lane-wise pieces' sums: `γ_n`, as above;
//! - per run, two differences of cumulative sums (built in sample order, `γ_L` each,
//!   `L` the longest edge plus one), each over samples `i` of the slot's edge below the
//!   level, where the aggregate is at least `row[i]` (less a misassigned sample's error):
//!   `(2 γ_L + u)(1 + μ) A` each, `R` runs a pair at most (`X` times that in the moment);
//!   a run that starts or ends at the crossing of a stretch two slots cover
//!   (`plan/sampled/crossing.rs`) is one of them: the crossing is found exactly on the
//!   samples, so each of the run's samples is the slot's clip there, as in a stretch the
//!   slot alone covers, and the crossing adds no term of its own;
//! - the clip level's `v n` (`u`) and `v n (x[p] + x[q-1]) / 2` against `v Σ x_i`
//!   (positions within `3.01 u (|min| + (max - min)) ≤ 9.03 u X` of the exact grid, the
//!   series' own rounding `2.01 u X`: `21.2 u X v n` with the product, `v n ≤ (1 + μ) A`);
//! - adding the `3 R + 1` non-negative pieces: `γ_{3R+2}`.
//!
//! So `η_A = μ + γ_n + (1 + μ)(2 R (2 γ_L + u) + u + γ_{3R+2})` and `η_M` the same with
//! `21.2 u` for `u`, and the centroid lies within `X ((1 + u)(η_A + η_M) / (1 − η_A) + u)`
//! of the exact one (as above); the engine's lane-wise sums within `X ((1 + u) 2 γ_n /
//! (1 − γ_n) + u)` of it: [`runs_bound`] is the sum, widened by `2^−20` for the
//! second-order terms the derivation drops.

/// The unit roundoff of `f64`.
const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// `γ_k = k u / (1 − k u)`, the relative error bound of `k` rounded operations.
fn gamma(k: usize) -> f64 {
    let ku = k as f64 * UNIT_ROUNDOFF;
    ku / (1.0 - ku)
}

/// The proven bound on `|a − b|` for two `f64` sampled centroids of the same `resolution`
/// samples summed in any two orders, on an output whose scale is `max(|min|, |max|)`
/// (see the module documentation).
pub fn sums_bound(resolution: usize, scale: f64) -> f64 {
    let g = gamma(resolution);
    2.0 * scale * ((1.0 + UNIT_ROUNDOFF) * 2.0 * g / (1.0 - g) + UNIT_ROUNDOFF)
}

/// What [`runs_bound`] needs of an output's closed-form runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunsProof {
    /// `μ`: the terms' `misassignment`, summed.
    pub misassignment: f64,
    /// `L`: the longest edge of a run's row, plus one.
    pub longest_edge: usize,
    /// `R`: the most runs one pair sums for the output.
    pub runs_per_pair: usize,
}

/// The proven bound on `|a − b|` between the unrolled code's sampled centroid with
/// closed-form runs and the engine's lane-wise one, `resolution` samples on an output of
/// scale `max(|min|, |max|)` (see the module documentation).
pub fn runs_bound(resolution: usize, scale: f64, runs: RunsProof) -> f64 {
    let u = UNIT_ROUNDOFF;
    let (mu, r) = (runs.misassignment, runs.runs_per_pair as f64);
    let per_run = 2.0 * r * (2.0 * gamma(runs.longest_edge) + u);
    let adds = gamma(3 * runs.runs_per_pair + 2);
    let gn = gamma(resolution);
    let area = mu + gn + (1.0 + mu) * (per_run + u + adds);
    let moment = mu + gn + (1.0 + mu) * (per_run + 21.2 * u + adds);
    let generated = scale * ((1.0 + u) * (area + moment) / (1.0 - area) + u);
    let engine = scale * ((1.0 + u) * 2.0 * gn / (1.0 - gn) + u);
    (generated + engine) * (1.0 + f64::powi(2.0, -20))
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64Mcg;

    use super::{RunsProof, runs_bound, sums_bound};

    /// Without runs the figure is about the lane-wise one (the clip part's `21.2 u` adds
    /// 5 %); each run and the misassignment widen it.
    #[test]
    fn the_runs_bound_grows_with_runs_and_misassignment() {
        let none = RunsProof {
            misassignment: 0.0,
            longest_edge: 1,
            runs_per_pair: 0,
        };
        let b0 = runs_bound(100, 1.0, none);
        assert!(
            b0 >= sums_bound(100, 1.0) && b0 < 1.1 * sums_bound(100, 1.0),
            "{b0:e}"
        );
        let two = RunsProof {
            runs_per_pair: 2,
            longest_edge: 20,
            ..none
        };
        assert!(runs_bound(100, 1.0, two) > b0);
        let mis = RunsProof {
            misassignment: 1e-12,
            ..two
        };
        assert!(runs_bound(100, 1.0, mis) > runs_bound(100, 1.0, two) + 1e-12);
    }

    /// The figure for the paper's outputs (100 samples on [-1, 1]) is about 4.5e-14, and it
    /// grows with the resolution and the scale.
    #[test]
    fn the_bound_grows_with_resolution_and_scale() {
        let b = sums_bound(100, 1.0);
        assert!(4.4e-14 < b && b < 4.5e-14, "{b:e}");
        assert!(sums_bound(1000, 1.0) > 9.0 * b);
        assert_eq!(sums_bound(100, 2.0), 2.0 * b);
    }

    /// Seeded random samples summed sequentially and in four lanes by index (the two
    /// orders the engine and the generated code use) never differ by more than the bound,
    /// including clipped aggregates with tiny areas.
    #[test]
    fn two_orders_of_the_sums_stay_within_the_bound() {
        let mut rng = Pcg64Mcg::seed_from_u64(0x5a3d);
        for case in 0..3000 {
            let n = rng.random_range(1..400usize);
            let scale = [1.0, 3.0, 100.0][case % 3];
            let tiny = rng.random_range(0..3) == 0;
            let y: Vec<f64> = (0..n)
                .map(|_| {
                    let v: f64 = rng.random();
                    if tiny { v * 1e-12 } else { v }
                })
                .collect();
            let x: Vec<f64> = (0..n)
                .map(|i| -scale + (i as f64 + 0.5) * 2.0 * scale / n as f64)
                .collect();
            let (mut m, mut a) = (0.0, 0.0);
            for (yi, xi) in y.iter().zip(&x) {
                m += yi * xi;
                a += yi;
            }
            let sequential = m / a;
            let (mut ml, mut al) = ([0.0f64; 4], [0.0f64; 4]);
            for (i, (yi, xi)) in y.iter().zip(&x).enumerate() {
                ml[i % 4] += yi * xi;
                al[i % 4] += yi;
            }
            let lanes = ((ml[0] + ml[1]) + (ml[2] + ml[3])) / ((al[0] + al[1]) + (al[2] + al[3]));
            assert!(
                (sequential - lanes).abs() <= sums_bound(n, scale),
                "case {case}: {sequential} against {lanes} over {n} samples"
            );
        }
    }
}
