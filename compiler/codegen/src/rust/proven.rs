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

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64Mcg;

    use super::sums_bound;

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
