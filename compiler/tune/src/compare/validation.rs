//! Statistics of the validation runs: means across seeds with their standard errors, and
//! paired differences between controllers on the same roads.
//!
//! Each validation seed gives one independent road per road × speed; a controller's value
//! for a seed is the mean over that seed's scenarios. The standard error is the sample
//! standard deviation across seeds over √(seeds) (independent replications, not batch
//! means). Two controllers run on the same roads, so the difference of their per-seed
//! values cancels the road-to-road variation and is far more precise than either value.

/// A mean with its standard error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The mean across seeds.
    pub mean: f64,
    /// Its standard error (sample standard deviation / √n); NaN for one seed.
    pub std_error: f64,
}

/// The mean and standard error of independent replications `values`.
pub fn estimate(values: &[f64]) -> Estimate {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    Estimate {
        mean,
        std_error: (variance / n).sqrt(),
    }
}

/// The paired difference `a − b` of two controllers' per-seed values on the same seeds.
pub fn paired(a: &[f64], b: &[f64]) -> Estimate {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    estimate(&d)
}

/// Per-seed means of per-scenario `values` laid out seed-major... in the order scenarios
/// are built (roads, then speeds, then seeds innermost): `values[k]` belongs to seed
/// `k % seeds`.
pub fn per_seed(values: &[f64], seeds: usize) -> Vec<f64> {
    let mut sums = vec![0.0; seeds];
    let mut counts = vec![0usize; seeds];
    for (k, v) in values.iter().enumerate() {
        sums[k % seeds] += v;
        counts[k % seeds] += 1;
    }
    sums.iter().zip(counts).map(|(s, c)| s / c as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paired_differences_cancel_what_both_share() {
        let road = [1.0, 3.0, 2.0, 5.0];
        let a: Vec<f64> = road.iter().map(|r| r + 0.1).collect();
        let e = estimate(&a);
        assert!((e.mean - 2.85).abs() < 1e-12);
        assert!(e.std_error > 0.5);
        let d = paired(&a, &road);
        assert!((d.mean - 0.1).abs() < 1e-12 && d.std_error < 1e-12);
    }
}
