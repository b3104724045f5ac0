//! The sampled centroid's sums `(Σ y_i x_i, Σ y_i)` sample by sample, lane-wise: only the
//! samples some fired term covers are visited, each aggregated in registers
//! (`y_i = max_t min(row_t[i], w_t)`, the general path's branch-free forms) and added into
//! one of [`LANES`] independent accumulators, so that the chains of dependent additions
//! overlap and the compiler can keep a group of samples in vector registers.
//!
//! Sample `i` always goes to accumulator `i % LANES` (the rows are padded to whole groups
//! and a visited range is widened to whole groups), so the order of the additions is a
//! function of the samples alone: the same bits whatever the fired set's range. Samples
//! outside every fired term's range are zeros (`±0` in the rows and their padding), which
//! change no accumulator: each starts at +0, and a round-to-nearest sum is -0 only when
//! both operands are. Only the rounding of the sums differs from the general path's
//! sequential order, within [`crate::fuzzy::SAMPLED_SUMS_BOUND`].

use std::ops::Range;

use super::Sums;

mod group;
use group::Group;
#[cfg(target_arch = "x86_64")]
use group::GroupAvx;

/// Independent accumulators (and samples per group).
pub(super) const LANES: usize = 4;

/// An output's sample rows padded to whole groups of [`LANES`], with each term's range of
/// groups.
#[derive(Clone, Debug)]
pub(super) struct LaneRows {
    /// Samples per row: the resolution rounded up to a multiple of [`LANES`].
    stride: usize,
    /// `rows[t * stride + i]`: term `t` at sample `i`, zero at the padding.
    rows: Vec<f64>,
    /// Sample `i`'s position (the general path's), zero at the padding.
    xs: Vec<f64>,
    /// Per term, the groups `start..end` that hold its non-zero samples (empty when it has
    /// none).
    groups: Vec<(u32, u32)>,
    /// Whether this processor has AVX (detected at build): the sums of up to four fired
    /// terms then run in AVX registers.
    #[cfg(target_arch = "x86_64")]
    avx: bool,
}

impl LaneRows {
    /// The padded rows of `rows` (`rows[t * xs.len() + i]`), with the terms' non-zero
    /// ranges `nonzero` and the sample positions `xs`.
    pub(super) fn build(rows: &[f64], nonzero: &[(usize, usize)], xs: &[f64]) -> LaneRows {
        let resolution = xs.len();
        let stride = resolution.div_ceil(LANES) * LANES;
        let mut padded = vec![0.0; stride * nonzero.len()];
        for (to, from) in padded
            .chunks_exact_mut(stride)
            .zip(rows.chunks_exact(resolution))
        {
            to[..resolution].copy_from_slice(from);
        }
        let mut positions = vec![0.0; stride];
        positions[..resolution].copy_from_slice(xs);
        LaneRows {
            #[cfg(target_arch = "x86_64")]
            avx: std::arch::is_x86_feature_detected!("avx"),
            stride,
            rows: padded,
            xs: positions,
            groups: nonzero
                .iter()
                .map(|&(s, e)| {
                    if s < e {
                        ((s / LANES) as u32, e.div_ceil(LANES) as u32)
                    } else {
                        (0, 0)
                    }
                })
                .collect(),
        }
    }

    /// The padded rows, `stride` samples each (zero beyond the resolution): the runs
    /// read them too.
    pub(super) fn rows(&self) -> &[f64] {
        &self.rows
    }

    /// Bytes of the tables.
    pub(super) fn bytes(&self) -> usize {
        (self.rows.len() + self.xs.len()) * 8 + self.groups.len() * 8
    }

    /// The sums over every sample of the fired terms (bit `t` of `fired`, degree
    /// `degrees[t]`, which it sets back to 0).
    #[inline]
    pub(super) fn sums(&self, degrees: &mut [f64], fired: u64) -> Sums {
        let range = self.visited(fired);
        let xs = &self.xs[range.clone()];
        let mut bits = fired;
        let mut fixed = || self.take(degrees, &mut bits, &range);
        match fired.count_ones() {
            1 => self.fixed::<1>(std::array::from_fn(|_| fixed()), xs),
            2 => self.fixed::<2>(std::array::from_fn(|_| fixed()), xs),
            3 => self.fixed::<3>(std::array::from_fn(|_| fixed()), xs),
            4 => self.fixed::<4>(std::array::from_fn(|_| fixed()), xs),
            _ => self.many_sums(degrees, fired, range),
        }
    }

    /// The sums of `K` fired terms ([`grouped_sums`]), in AVX registers where the
    /// processor has them: the same operations lane for lane, so the same bits.
    #[inline(always)]
    fn fixed<const K: usize>(&self, terms: [(&[f64], f64); K], xs: &[f64]) -> Sums {
        #[cfg(target_arch = "x86_64")]
        if self.avx {
            // SAFETY: `avx` is set only where the processor has AVX.
            return unsafe { grouped_sums_avx(terms, xs) };
        }
        grouped_sums(terms, xs)
    }

    /// The samples the fired terms cover, widened to whole groups (empty when none has a
    /// non-zero sample).
    #[inline(always)]
    fn visited(&self, fired: u64) -> Range<usize> {
        let (mut lo, mut hi) = (u32::MAX, 0);
        let mut mask = fired;
        while mask != 0 {
            let (s, e) = self.groups[mask.trailing_zeros() as usize];
            mask &= mask - 1;
            if s < e {
                lo = lo.min(s);
                hi = hi.max(e);
            }
        }
        if lo < hi {
            lo as usize * LANES..hi as usize * LANES
        } else {
            0..0
        }
    }

    /// The next fired term of `bits` (which it clears): its row over `range` and its
    /// degree, which it sets back to 0.
    #[inline(always)]
    fn take(&self, degrees: &mut [f64], bits: &mut u64, range: &Range<usize>) -> (&[f64], f64) {
        let t = bits.trailing_zeros() as usize;
        *bits &= *bits - 1;
        (
            &self.rows[t * self.stride..][range.clone()],
            std::mem::take(&mut degrees[t]),
        )
    }

    /// [`LaneRows::sums`] for more fired terms than it writes out: the fired set is walked
    /// at each group.
    fn many_sums(&self, degrees: &mut [f64], fired: u64, range: Range<usize>) -> Sums {
        let mut sums = Accumulators::default();
        for start in range.clone().step_by(LANES) {
            let mut y = Group::zero();
            let mut mask = fired;
            while mask != 0 {
                let t = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let row = Group::load(&self.rows, t * self.stride + start);
                y = aggregate(y, row, Group::splat(degrees[t]));
            }
            sums.add(y, Group::load(&self.xs, start));
        }
        let mut mask = fired;
        while mask != 0 {
            degrees[mask.trailing_zeros() as usize] = 0.0;
            mask &= mask - 1;
        }
        sums.total()
    }
}

/// Writes a function that sums `K` fired terms' aggregate over samples at positions `xs`
/// (whole groups), each term a row over the same samples and its degree, with one group
/// type (and the attributes that compile it for that type's instructions).
macro_rules! grouped_sums {
    ($(#[$attr:meta])* $name:ident, $group:ident) => {
        $(#[$attr])*
        fn $name<const K: usize>(terms: [(&[f64], f64); K], xs: &[f64]) -> Sums {
            let n = xs.len() / LANES * LANES;
            let xs = &xs[..n];
            let mut rows: [&[f64]; K] = [&[]; K];
            let mut degrees = [$group::zero(); K];
            for k in 0..K {
                rows[k] = &terms[k].0[..n];
                degrees[k] = $group::splat(terms[k].1);
            }
            let (mut moment, mut area) = ($group::zero(), $group::zero());
            for g in 0..n / LANES {
                let i = g * LANES;
                let mut y = $group::zero();
                for k in 0..K {
                    // The general path's `max_implied` under the minimum.
                    y = y.max($group::load(rows[k], i).min(degrees[k]));
                }
                moment = moment.add(y.mul($group::load(xs, i)));
                area = area.add(y);
            }
            Sums {
                moment: pairwise(moment.lanes()),
                area: pairwise(area.lanes()),
            }
        }
    };
}

grouped_sums!(
    #[inline(always)]
    grouped_sums,
    Group
);

#[cfg(target_arch = "x86_64")]
grouped_sums!(
    #[inline]
    #[target_feature(enable = "avx")]
    grouped_sums_avx,
    GroupAvx
);

/// The lanes of a sum added pairwise.
#[inline(always)]
fn pairwise(a: [f64; LANES]) -> f64 {
    (a[0] + a[1]) + (a[2] + a[3])
}

/// A group's aggregate `y` raised by a term's clipped samples `min(row, w)`, in the
/// general path's forms (`max_implied` under the minimum).
#[inline(always)]
fn aggregate(y: Group, row: Group, w: Group) -> Group {
    y.max(row.min(w))
}

/// The [`LANES`] accumulators of `Σ y_i x_i` and `Σ y_i`.
struct Accumulators {
    moment: Group,
    area: Group,
}

impl Default for Accumulators {
    fn default() -> Accumulators {
        Accumulators {
            moment: Group::zero(),
            area: Group::zero(),
        }
    }
}

impl Accumulators {
    /// Adds a group of samples `y` at positions `xs`, sample `l` into accumulator `l`.
    #[inline(always)]
    fn add(&mut self, y: Group, xs: Group) {
        self.moment = self.moment.add(y.mul(xs));
        self.area = self.area.add(y);
    }

    /// The sums, lanes added pairwise.
    #[inline(always)]
    fn total(&self) -> Sums {
        Sums {
            moment: pairwise(self.moment.lanes()),
            area: pairwise(self.area.lanes()),
        }
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64Mcg;

    use super::{LANES, grouped_sums, grouped_sums_avx};

    /// The AVX sums are the SSE2 sums, bit for bit (so results do not depend on the
    /// processor), on seeded random rows with zeros, ties with the degree and both signs
    /// of positions.
    #[test]
    fn avx_and_sse2_sums_are_the_same_bits() {
        if !std::arch::is_x86_feature_detected!("avx") {
            eprintln!("no AVX on this processor: only SSE2 runs here");
            return;
        }
        let mut rng = Pcg64Mcg::seed_from_u64(0x1a9e5);
        for case in 0..2000 {
            let n = LANES * rng.random_range(0..30);
            let w: [f64; 4] = std::array::from_fn(|_| rng.random::<f64>());
            let rows: Vec<Vec<f64>> = (0..4)
                .map(|k| {
                    (0..n)
                        .map(|_| match rng.random_range(0..4) {
                            0 => 0.0,
                            1 => w[k],
                            _ => rng.random::<f64>(),
                        })
                        .collect()
                })
                .collect();
            let xs: Vec<f64> = (0..n).map(|_| rng.random::<f64>() * 4.0 - 2.0).collect();
            let term = |k: usize| (rows[k].as_slice(), w[k]);
            // SAFETY (each `unsafe`): AVX was detected above.
            let pairs = [
                (grouped_sums::<1>([term(0)], &xs), unsafe {
                    grouped_sums_avx::<1>([term(0)], &xs)
                }),
                (grouped_sums::<2>([term(0), term(1)], &xs), unsafe {
                    grouped_sums_avx::<2>([term(0), term(1)], &xs)
                }),
                (
                    grouped_sums::<3>([term(0), term(1), term(2)], &xs),
                    unsafe { grouped_sums_avx::<3>([term(0), term(1), term(2)], &xs) },
                ),
                (
                    grouped_sums::<4>([term(0), term(1), term(2), term(3)], &xs),
                    unsafe { grouped_sums_avx::<4>([term(0), term(1), term(2), term(3)], &xs) },
                ),
            ];
            for (k, (sse2, avx)) in pairs.into_iter().enumerate() {
                assert_eq!(
                    (sse2.moment.to_bits(), sse2.area.to_bits()),
                    (avx.moment.to_bits(), avx.area.to_bits()),
                    "case {case}, {} terms over {n} samples",
                    k + 1
                );
            }
        }
    }
}
