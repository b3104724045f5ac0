//! The sampled centroid (`COG`) of the unrolled per-cell path ([`super::unrolled`]),
//! shared by the Rust and the C emitters (`rust/emit/sampled.rs`, `c/emit/sampled.rs`):
//! per pair of cells and output, which samples the pair's slots can cover and, stretch by
//! stretch, which slots cover them, all known at generation time, so that the code visits
//! only those samples and only those rows.
//!
//! The sums are the engine's lane-wise ones (`runtime/src/fuzzy/cells/sampled/lanes.rs`):
//! each sample is `y_i = max_t min(row_t[i], w_t)` over the slots that cover it (the
//! general path's branch-free forms, starting from `+0`), added into one of [`LANES`]
//! accumulators, sample `i` always into lane `i % LANES`, the lanes added pairwise at the
//! end. The rows are padded with zeros to whole groups of [`LANES`] samples
//! ([`PaddedRow`]), and a stretch starts and ends on a group boundary, so the order of the
//! additions depends on the samples alone: a slot that does not fire (degree `+0`), a
//! sample no slot covers and a padding sample each add `±0`, which changes no
//! accumulator (each starts at `+0` and only non-negative samples are added). Only the
//! rounding of `Σ y_i x_i` and `Σ y_i` differs from the general path's order, within
//! the bound the header states (see `docs/backends.md`, "Error bounds").

use std::ops::Range;

pub mod crossing;
pub mod forms;
pub mod runs;
pub mod statics;

use super::Method;
use fcl_runtime::fuzzy::TNorm;

/// Independent accumulators, and samples per group: the engine's lane count.
pub const LANES: usize = 4;

/// A term's samples from the group that holds its first non-zero one to the end of the
/// group that holds its last, zeros in the padding.
#[derive(Clone, Debug, PartialEq)]
pub struct PaddedRow<T> {
    /// First sample, a multiple of [`LANES`].
    pub start: usize,
    /// The memberships, a whole number of groups.
    pub values: Vec<T>,
}

impl<T> PaddedRow<T> {
    /// The samples the row holds.
    pub fn samples(&self) -> Range<usize> {
        self.start..self.start + self.values.len()
    }
}

/// One output's tables for the lane-wise sums.
#[derive(Clone, Debug, PartialEq)]
pub struct SampledOutput<T> {
    /// Per term, its padded row (`None` when it is zero at every sample).
    pub rows: Vec<Option<PaddedRow<T>>>,
    /// The sample positions padded with zeros to a whole group, when the resolution is
    /// not a multiple of [`LANES`] (else the general path's positions serve as they are).
    pub padded_positions: Option<Vec<T>>,
}

impl<T> SampledOutput<T> {
    /// Elements of the tables (rows and padded positions), for the footprint.
    pub fn elements(&self) -> usize {
        self.rows
            .iter()
            .flatten()
            .map(|r| r.values.len())
            .sum::<usize>()
            + self.padded_positions.as_ref().map_or(0, Vec::len)
    }
}

/// The lane-wise tables of an output whose method is a sampled centroid under minimum
/// implication; `None` for any other method (product implication keeps the output's own
/// centroid function, whose `imply_prod` treats a NaN product as the engine does).
pub fn sampled_output<T: Copy>(method: &Method<T>, zero: T) -> Option<SampledOutput<T>> {
    let Method::Centroid {
        implication: TNorm::Minimum,
        xs,
        rows,
    } = method
    else {
        return None;
    };
    let rows = rows
        .iter()
        .map(|row| {
            row.as_ref().filter(|r| !r.values.is_empty()).map(|r| {
                let start = r.start / LANES * LANES;
                let end = (r.start + r.values.len()).div_ceil(LANES) * LANES;
                let mut values = vec![zero; end - start];
                values[r.start - start..][..r.values.len()].copy_from_slice(&r.values);
                PaddedRow { start, values }
            })
        })
        .collect();
    let padded_positions = (!xs.len().is_multiple_of(LANES)).then(|| {
        let mut p = xs.clone();
        p.resize(xs.len().div_ceil(LANES) * LANES, zero);
        p
    });
    Some(SampledOutput {
        rows,
        padded_positions,
    })
}

/// Samples (whole groups) that the same slots cover.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Stretch {
    /// The samples, starting and ending on a group boundary.
    pub samples: Range<usize>,
    /// The slots (terms) whose rows cover them, ascending.
    pub slots: Vec<usize>,
}

/// The stretches of the samples that `slots` (a pair's slots of one output) cover, in
/// sample order; samples no slot covers are left out.
pub fn stretches<T>(out: &SampledOutput<T>, slots: &[usize]) -> Vec<Stretch> {
    let rows: Vec<(usize, Range<usize>)> = slots
        .iter()
        .filter_map(|&t| out.rows.get(t)?.as_ref().map(|r| (t, r.samples())))
        .collect();
    let mut bounds: Vec<usize> = rows.iter().flat_map(|(_, r)| [r.start, r.end]).collect();
    bounds.sort_unstable();
    bounds.dedup();
    bounds
        .windows(2)
        .filter_map(|w| {
            let covering: Vec<usize> = rows
                .iter()
                .filter(|(_, r)| r.start <= w[0] && w[1] <= r.end)
                .map(|&(t, _)| t)
                .collect();
            (!covering.is_empty()).then(|| Stretch {
                samples: w[0]..w[1],
                slots: covering,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::Row;
    use super::*;

    fn output(rows: Vec<Option<Row<f64>>>, resolution: usize) -> SampledOutput<f64> {
        let method = Method::Centroid {
            implication: TNorm::Minimum,
            xs: (0..resolution).map(|i| i as f64).collect(),
            rows,
        };
        sampled_output(&method, 0.0).expect("a minimum-implied sampled centroid")
    }

    /// Rows are padded to whole groups with zeros around the same values, and the
    /// positions only when the resolution is not a multiple of the lanes.
    #[test]
    fn rows_are_padded_to_whole_groups() {
        let out = output(
            vec![
                Some(Row {
                    start: 5,
                    values: vec![0.25, 0.5, 1.0],
                }),
                None,
            ],
            10,
        );
        let row = out.rows[0].as_ref().expect("a row");
        assert_eq!(row.start, 4);
        assert_eq!(row.values, vec![0.0, 0.25, 0.5, 1.0]);
        assert_eq!(out.rows[1], None);
        let positions = out.padded_positions.as_ref().expect("10 samples pad");
        assert_eq!(positions.len(), 12);
        assert_eq!(&positions[10..], &[0.0, 0.0]);
        assert_eq!(out.elements(), 4 + 12);
        assert_eq!(output(vec![None], 8).padded_positions, None);
    }

    /// Overlapping rows split into stretches of one covering set each; a gap between two
    /// rows is left out; a slot without a row covers nothing.
    #[test]
    fn stretches_follow_the_covering_sets() {
        let row = |start: usize, len: usize| {
            Some(Row {
                start,
                values: vec![0.5; len],
            })
        };
        let out = output(vec![row(0, 10), row(8, 8), row(24, 4), None], 28);
        let got = stretches(&out, &[0, 1, 2, 3]);
        let want = vec![
            Stretch {
                samples: 0..8,
                slots: vec![0],
            },
            Stretch {
                samples: 8..12,
                slots: vec![0, 1],
            },
            Stretch {
                samples: 12..16,
                slots: vec![1],
            },
            Stretch {
                samples: 24..28,
                slots: vec![2],
            },
        ];
        assert_eq!(got, want);
        assert_eq!(stretches(&out, &[3]), vec![]);
        assert_eq!(
            stretches(&out, &[1]),
            vec![Stretch {
                samples: 8..16,
                slots: vec![1]
            }]
        );
    }
}
