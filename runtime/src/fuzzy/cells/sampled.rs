//! The sampled centroid (`COG` with a resolution) of one output in a cell plan.
//!
//! Two ways to the sums `Σ y_i x_i` and `Σ y_i`, over the same samples `y_i` (the
//! build-time table's, each `max_t min(term_t(x_i), degree_t)` in the general path's
//! branch-free forms, at the table's positions `min + (i + 0.5) * dx`), in an order other
//! than the general path's sequential one, so that only the rounding of the sums differs,
//! within [`crate::fuzzy::SAMPLED_SUMS_BOUND`]:
//! - lane-wise ([`lanes`]): only the samples some fired term covers are visited, in
//!   groups of four, each aggregated in registers and added into one of four
//!   accumulators. Its cost grows with the resolution: the way at resolutions up to
//!   [`LANES_MAX_RESOLUTION`], and for every fired set the runs leave;
//! - by runs ([`runs`]), above that resolution: when the fired terms are unimodal and
//!   overlap only as a partition's neighbours, the samples split into runs of one
//!   formula each (a term's row, or its clip level), summed from build-time cumulative
//!   sums or in closed form, at a cost independent of the resolution, but with a search
//!   for each run's ends whose branches a processor mispredicts.
//!
//! On the paper's controller (three outputs, seven triangles each), criterion
//! (BENCHMARKS.md) measured the lane-wise sums 1.7× faster than the runs at resolution
//! 100, and the runs 5× faster at 1000.

use super::super::defuzzifier::Defuzzifier;
use super::super::engine::SampleTable;
use super::super::system::OutputVariable;

mod lanes;
mod runs;
use lanes::LaneRows;
use runs::RunSums;
pub(super) use runs::Sums;

/// Highest resolution whose sums are lane-wise whatever the fired set; above it the runs
/// are tried first (see the module documentation: a resolution between the two measured,
/// 100 and 1000).
const LANES_MAX_RESOLUTION: usize = 256;

/// An output's sample table and its terms' non-zero sample ranges, as the sums need them.
#[derive(Clone, Debug)]
pub(super) struct SampledTerms {
    /// How many terms the output has.
    terms: usize,
    /// The rows and positions padded for the lane-wise sums ([`lanes`]).
    lanes: LaneRows,
    /// The sums by runs, above [`LANES_MAX_RESOLUTION`] when some term is unimodal
    /// ([`runs`]).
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
        let lanes = LaneRows::build(&table.values, &table.nonzero, &xs);
        let runs = (resolution > LANES_MAX_RESOLUTION)
            .then(|| RunSums::build(&table.values, &table.nonzero, &xs, (out.min, dx)))
            .flatten();
        Some(SampledTerms {
            terms: out.terms.len(),
            lanes,
            runs,
        })
    }

    /// How many terms the output has (its degree slots).
    pub(super) fn terms(&self) -> usize {
        self.terms
    }

    /// Bytes of the tables.
    pub(super) fn bytes(&self) -> usize {
        self.lanes.bytes() + self.runs.as_ref().map_or(0, RunSums::bytes)
    }

    /// The centroid sums of the fired terms (bit `t` of `fired`, degree `degrees[t]`,
    /// which it sets back to 0): by runs where they apply, else lane-wise.
    #[inline]
    pub(super) fn sums(&self, degrees: &mut [f64], fired: u64) -> Sums {
        if let Some(runs) = &self.runs
            && let Some(sums) = runs.sums(self.lanes.rows(), degrees, fired)
        {
            return sums;
        }
        self.lanes.sums(degrees, fired)
    }
}

#[cfg(test)]
mod tests;
