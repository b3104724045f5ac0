//! The one comparison of two paths' outputs that the tests share.

use crate::fuzzy::*;

/// Asserts outputs `a` against another path's `b` of `system`: the same bits, except that a
/// sampled centroid (`COG`) may lie within [`SAMPLED_SUMS_BOUND`] of its scale, as the
/// cell plan sums its samples by runs (cells/sampled/runs.rs) when the fired terms allow.
pub fn assert_outputs_agree(system: &FuzzySystem, a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: output counts");
    for (o, out) in system.outputs.iter().enumerate() {
        let same = a[o].to_bits() == b[o].to_bits();
        let scale = out.min.abs().max(out.max.abs());
        let near = matches!(out.defuzzifier, Defuzzifier::Centroid { .. })
            && (a[o] - b[o]).abs() <= SAMPLED_SUMS_BOUND * scale;
        assert!(same || near, "{what}: output {o}: {a:?} vs {b:?}");
    }
}
