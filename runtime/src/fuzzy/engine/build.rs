//! What [`super::Engine::try_new`] works out once from a validated system, so that an
//! evaluation allocates nothing and the fast path skips what cannot change: where each
//! input's memberships sit in the flat list, how long the activation lists can grow,
//! which terms follow inputs, which inputs are partitions, whether the centroids can be
//! summed in one loop, and the exact centroid's polylines.

use super::super::defuzzifier::Defuzzifier;
use super::super::exact::Polyline;
use super::super::norm::SNorm;
use super::super::system::FuzzySystem;
use super::{MAX_FUSED, SampleTable};

/// Per input, the index of its first term in the flat membership list
/// (`membership[offset[i] + t]`).
pub(super) fn input_offsets(system: &FuzzySystem) -> Vec<usize> {
    system
        .inputs
        .iter()
        .scan(0, |next, v| {
            let first = *next;
            *next += v.terms.len();
            Some(first)
        })
        .collect()
}

/// Per output, how many rule consequents name it: the most activations its list holds.
pub(super) fn consequents_per_output(system: &FuzzySystem) -> Vec<usize> {
    let mut consequents = vec![0; system.outputs.len()];
    for rule in system.rule_blocks.iter().flat_map(|b| &b.rules) {
        for c in &rule.consequents {
            consequents[c.output] += 1;
        }
    }
    consequents
}

/// Whether every output is an enabled tabled Centroid under maximum aggregation with
/// the first output's resolution, with 2 to [`MAX_FUSED`] outputs: the fast path then
/// sums all centroids in one interleaved loop.
pub(super) fn fused_centroids(system: &FuzzySystem, tables: &[Option<SampleTable>]) -> bool {
    let first_resolution = system
        .outputs
        .first()
        .and_then(|o| o.defuzzifier.resolution());
    (2..=MAX_FUSED).contains(&system.outputs.len())
        && system.outputs.iter().zip(tables).all(|(o, t)| {
            o.enabled
                && t.is_some()
                && matches!(o.defuzzifier, Defuzzifier::Centroid { .. })
                && o.defuzzifier.resolution() == first_resolution
                && o.aggregation == Some(SNorm::Maximum)
        })
}

/// Per output with the exact centroid, its terms as polylines over its range.
///
/// # Panics
/// If such an output has a term that is not piecewise linear, which
/// [`FuzzySystem::validate`] refuses.
pub(super) fn exact_polylines(system: &FuzzySystem) -> Vec<Option<Vec<Polyline>>> {
    system
        .outputs
        .iter()
        .map(|o| {
            (o.defuzzifier == Defuzzifier::ExactCentroid).then(|| {
                o.terms
                    .iter()
                    .map(|t| {
                        Polyline::of_term(t, o.min, o.max)
                            .expect("validated: exact centroid terms are piecewise linear")
                    })
                    .collect()
            })
        })
        .collect()
}

/// The input terms `(variable, term)` whose parameters follow inputs (jFuzzyLogic's
/// on-line parameters), rewritten before every evaluation.
pub(super) fn variable_terms(system: &FuzzySystem) -> Vec<(usize, usize)> {
    (system.inputs.iter().enumerate())
        .flat_map(|(v, var)| {
            (var.terms.iter().enumerate())
                .filter(|(_, t)| t.has_variable_parameters())
                .map(move |(t, _)| (v, t))
        })
        .collect()
}

/// Per input, whether it has at most 64 terms and both ends of their zero intervals are
/// nondecreasing in term order (a partition), so that the terms whose interval holds an
/// input are one contiguous run.
pub(super) fn ordered_terms(system: &FuzzySystem) -> Vec<bool> {
    system
        .inputs
        .iter()
        .map(|v| {
            v.terms.len() <= 64
                && v.terms.windows(2).all(|w| {
                    let (l, r) = (w[0].zero_outside(), w[1].zero_outside());
                    l.0 <= r.0 && l.1 <= r.1
                })
        })
        .collect()
}
