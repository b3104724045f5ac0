//! The one comparison of two paths' outputs that the tests share.

use crate::fuzzy::*;

/// Asserts outputs `a` against another path's `b` of `system`: the same bits, except that a
/// sampled centroid (`COG`) may lie within [`SAMPLED_SUMS_BOUND`] of its scale, as the
/// cell plan sums its samples by runs (cells/sampled/runs.rs) when the fired terms allow.
pub fn assert_outputs_agree(system: &FuzzySystem, a: &[f64], b: &[f64], what: &str) {
    if let Some(o) = first_disagreement(system, a, b) {
        panic!("{what}: output {o}: {a:?} vs {b:?}");
    }
}
