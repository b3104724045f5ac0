//! Start points of a multi-start: a seeded Latin hypercube in the scaled box `[0, 1]ⁿ`,
//! so that every run of a comparison with the same `START_SEED` starts from the same points.

/// `count` points of a Latin hypercube in `[0, 1]^dimension`: each coordinate's `count`
/// strata are each hit once, at a random place inside, in a random order. Deterministic in
/// `seed`.
pub fn latin_hypercube(count: usize, dimension: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = SplitMix(seed);
    let mut points = vec![vec![0.0; dimension]; count];
    for d in 0..dimension {
        let mut strata: Vec<usize> = (0..count).collect();
        // Fisher-Yates.
        for i in (1..count).rev() {
            let j = (rng.next() % (i as u64 + 1)) as usize;
            strata.swap(i, j);
        }
        for (point, stratum) in points.iter_mut().zip(strata) {
            point[d] = (stratum as f64 + rng.unit()) / count as f64;
        }
    }
    points
}

/// SplitMix64: a small, well-mixing generator, enough for placing start points.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut x = self.0;
        x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        x ^ (x >> 31)
    }

    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stratum_of_every_coordinate_is_hit_once() {
        let points = latin_hypercube(7, 3, 42);
        for d in 0..3 {
            let mut strata: Vec<usize> = points.iter().map(|p| (p[d] * 7.0) as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..7).collect::<Vec<_>>());
        }
        assert_eq!(points, latin_hypercube(7, 3, 42));
        assert_ne!(points, latin_hypercube(7, 3, 43));
    }
}
