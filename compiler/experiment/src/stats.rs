//! How far a random-road RMS is from its long-run value: batch means.
//!
//! An RMS from a finite run of a random road is itself random. Splitting the run into `b`
//! consecutive batches much longer than the signal's correlation time makes the batch
//! mean squares nearly independent, so the standard error of the overall mean square is
//! their standard deviation over `sqrt(b)`. The RMS's relative error is half the mean
//! square's (first-order propagation through the square root).

/// The relative standard error of an RMS from the mean squares of its batches (as a run
/// accumulates them, [`fcl_runtime::sim::History::batch_mean_squares`], so that no history
/// is stored). `None` with fewer than two batches or an all-zero signal.
pub fn rms_relative_error_of_batches(means: &[f64]) -> Option<f64> {
    if means.len() < 2 {
        return None;
    }
    let b = means.len() as f64;
    let mean = means.iter().sum::<f64>() / b;
    if mean <= 0.0 {
        return None;
    }
    let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (b - 1.0);
    Some(0.5 * (var / b).sqrt() / mean)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The relative error from `batches` equal batches of `samples` (the remainder left
    /// out), as a run accumulates them; `None` with fewer than two samples per batch.
    fn rms_relative_error(samples: &[f64], batches: usize) -> Option<f64> {
        if batches == 0 || samples.len() < 2 * batches {
            return None;
        }
        let per = samples.len() / batches;
        let means: Vec<f64> = samples
            .chunks_exact(per)
            .take(batches)
            .map(|c| c.iter().map(|x| x * x).sum::<f64>() / per as f64)
            .collect();
        rms_relative_error_of_batches(&means)
    }

    #[test]
    fn a_steady_sine_has_no_batch_spread() {
        // Each batch holds whole periods, so every batch mean square is the same.
        let x: Vec<f64> = (0..20_000)
            .map(|i| (std::f64::consts::TAU * i as f64 / 100.0).sin())
            .collect();
        assert!(rms_relative_error(&x, 20).unwrap() < 1e-9);
    }

    #[test]
    fn independent_noise_error_shrinks_like_one_over_sqrt_n() {
        // A deterministic pseudo-random ±1 sequence with mean square exactly 1 per sample
        // would have no spread, so use values whose squares vary: uniform on [0, 1).
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let x: Vec<f64> = (0..400_000).map(|_| next()).collect();
        let err = rms_relative_error(&x, 40).unwrap();
        // var(u^2) = 1/5 - 1/9 = 4/45; mean(u^2) = 1/3; n = 4e5:
        // rel. SE of the mean square = sqrt(4/45 / n) / (1/3) ≈ 1.41e-3, RMS half that.
        let expected = 0.5 * (4.0f64 / 45.0 / 4e5).sqrt() * 3.0;
        assert!((err / expected - 1.0).abs() < 0.4, "{err} vs {expected}");
        assert_eq!(rms_relative_error(&x[..10], 20), None);
    }
}
