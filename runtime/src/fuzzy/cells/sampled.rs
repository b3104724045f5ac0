//! The sampled centroid (`COG` with a resolution) of one output in a cell plan.
//!
//! Two ways to the sums `Σ y_i x_i` and `Σ y_i`, over the same samples `y_i`:
//! - by runs ([`runs`]): when the fired terms are unimodal and overlap only as a
//!   partition's neighbours, the samples split into runs of one formula each (a term's
//!   row, or its clip level), summed from build-time cumulative sums or in closed form, at
//!   a cost independent of the resolution. The samples are the sequential code's numbers;
//!   only the rounding of the sums differs, within [`crate::fuzzy::SAMPLED_SUMS_BOUND`]
//!   of the general path's sequential sums;
//! - sample by sample otherwise: only the samples where some fired term is non-zero are
//!   aggregated and summed, bit for bit as the engine's general path
//!   (`integral_from_table`, `fused_centroids`) and so the reference path: the samples
//!   and their positions `min + (i + 0.5) * dx` are the build-time table's, each sample
//!   is `max_t min(term_t(x_i), degree_t)` in the same branch-free forms, and the sums run
//!   in sample order. A skipped sample has `y_i = ±0`: both accumulators start at +0 and a
//!   round-to-nearest sum is -0 only when both operands are, so neither is ever -0 and
//!   adding `±0` (or `±0 · x_i`) leaves it as it is. The sign of a zero sample, which the
//!   order of the maxima can flip, therefore changes nothing either.

use super::super::defuzzifier::Defuzzifier;
use super::super::engine::SampleTable;
use super::super::system::OutputVariable;

mod runs;
use runs::RunSums;
pub(super) use runs::Sums;

/// Most outputs whose sums run interleaved (the general path's `MAX_FUSED`).
pub(super) const MAX_INTERLEAVED: usize = 4;

/// An output's sample table, its sample positions and its terms' non-zero sample ranges.
#[derive(Clone, Debug)]
pub(super) struct SampledTerms {
    resolution: usize,
    /// `rows[t * resolution + i]`: term `t` at sample `i`.
    rows: Vec<f64>,
    /// Per term, the samples `start..end` outside which it is exactly 0.
    nonzero: Vec<(u32, u32)>,
    /// Sample `i`'s position, as the general path computes it.
    xs: Vec<f64>,
    /// The sums by runs, when some term is unimodal ([`runs`]).
    runs: Option<RunSums>,
}

impl SampledTerms {
    /// The plan of a `COG` output from the engine's table of it, or `None` when it has
    /// another defuzzifier, no table, or more than 64 terms (the fired mask's bits).
    pub(super) fn build(out: &OutputVariable, table: Option<&SampleTable>) -> Option<SampledTerms> {
        let Defuzzifier::Centroid { resolution } = out.defuzzifier else {
            return None;
        };
        let table = table?;
        if out.terms.len() > 64 || resolution > u32::MAX as usize {
            return None;
        }
        let dx = (out.max - out.min) / resolution as f64;
        let xs: Vec<f64> = (0..resolution)
            .map(|i| out.min + (i as f64 + 0.5) * dx)
            .collect();
        Some(SampledTerms {
            resolution,
            runs: RunSums::build(&table.values, &table.nonzero, &xs, (out.min, dx)),
            rows: table.values.clone(),
            nonzero: table
                .nonzero
                .iter()
                .map(|&(s, e)| (s as u32, e as u32))
                .collect(),
            xs,
        })
    }

    /// Samples per evaluation.
    pub(super) fn resolution(&self) -> usize {
        self.resolution
    }

    /// How many terms the output has (its degree slots).
    pub(super) fn terms(&self) -> usize {
        self.nonzero.len()
    }

    /// Bytes of the tables.
    pub(super) fn bytes(&self) -> usize {
        (self.rows.len() + self.xs.len()) * 8
            + self.nonzero.len() * 8
            + self.runs.as_ref().map_or(0, RunSums::bytes)
    }

    /// The centroid sums of the fired terms (bit `t` of `fired`, degree `degrees[t]`,
    /// which it sets back to 0) by runs ([`runs`]), or `None`, touching nothing, when
    /// the fired set is not of the shape they need: then [`SampledTerms::aggregate`] and
    /// the sequential sums apply.
    #[inline]
    pub(super) fn run_sums(&self, degrees: &mut [f64], fired: u64) -> Option<Sums> {
        self.runs.as_ref()?.sums(&self.rows, degrees, fired)
    }

    /// Writes the aggregate of the fired terms (bit `t` of `fired`, degree `degrees[t]`,
    /// which it sets back to 0) to `y` over the union of their non-zero ranges, and
    /// returns that range (empty when every fired term is 0 at every sample).
    #[inline]
    pub(super) fn aggregate(
        &self,
        degrees: &mut [f64],
        fired: u64,
        y: &mut [f64],
    ) -> (usize, usize) {
        let (mut lo, mut hi) = (self.resolution, 0);
        let mut mask = fired;
        while mask != 0 {
            let (s, e) = self.nonzero[mask.trailing_zeros() as usize];
            mask &= mask - 1;
            if s < e {
                lo = lo.min(s as usize);
                hi = hi.max(e as usize);
            }
        }
        if lo < hi {
            y[lo..hi].fill(0.0);
        }
        let mut mask = fired;
        while mask != 0 {
            let t = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            let w = std::mem::take(&mut degrees[t]);
            let (s, e) = (self.nonzero[t].0 as usize, self.nonzero[t].1 as usize);
            let row = &self.rows[t * self.resolution + s..t * self.resolution + e];
            // The general path's `max_implied` under the minimum (w is positive).
            for (yi, &m) in y[s..e].iter_mut().zip(row) {
                let v = if m < w { m } else { w };
                *yi = if *yi > v { *yi } else { v };
            }
        }
        if lo < hi { (lo, hi) } else { (0, 0) }
    }

    /// The centroid of `y` over `lo..hi` (NaN for zero area).
    #[inline]
    pub(super) fn centroid(&self, y: &[f64], (lo, hi): (usize, usize)) -> f64 {
        let (mut xc, mut area) = (0.0, 0.0);
        for (&yi, &x) in y[lo..hi].iter().zip(&self.xs[lo..hi]) {
            xc += yi * x;
            area += yi;
        }
        xc / area
    }
}

/// The centroid sums `(Σ y x, Σ y)` of `N` outputs of the same resolution over samples
/// `lo..hi`, each in sample order, interleaved so that the `N` chains of dependent
/// additions overlap. `rows` holds one row of samples per output, zero outside the
/// output's own range.
#[inline]
pub(super) fn interleaved_sums<const N: usize>(
    rows: &[f64],
    terms: [&SampledTerms; N],
    (lo, hi): (usize, usize),
) -> ([f64; N], [f64; N]) {
    let resolution = terms[0].resolution;
    let (mut xc, mut area) = ([0.0; N], [0.0; N]);
    for i in lo..hi {
        for o in 0..N {
            let yi = rows[o * resolution + i];
            xc[o] += yi * terms[o].xs[i];
            area[o] += yi;
        }
    }
    (xc, area)
}

#[cfg(test)]
mod tests;
