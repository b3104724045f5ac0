//! pyfuzzylite 8's weighted defuzzifiers (`WeightedAverage`, `WeightedSum` in
//! `defuzzifier.py`), for [`Defuzzifier::GroupedWeightedAverage`] and
//! [`Defuzzifier::GroupedWeightedSum`]: the activations of one term are combined first
//! (`Aggregated.grouped_terms`: the aggregation operator, or a plain sum without one), the
//! `Automatic` reading is inferred from every grouped term, and Tsukamoto terms are
//! inverted by pyfuzzylite 8's formulas.
//!
//! [`Defuzzifier::GroupedWeightedAverage`]: crate::fuzzy::Defuzzifier::GroupedWeightedAverage
//! [`Defuzzifier::GroupedWeightedSum`]: crate::fuzzy::Defuzzifier::GroupedWeightedSum

use super::Activated;
use crate::fuzzy::defuzzifier::WeightedKind;
use crate::fuzzy::norm::SNorm;
use crate::fuzzy::system::OutputVariable;
use crate::fuzzy::term::{Term, TermContext};

/// How pyfuzzylite 8 reads one grouped term under `Automatic` (`infer_type`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reading {
    /// `Constant`, `Linear`, `Function`: the term's value.
    TakagiSugeno,
    /// Monotonic: the inverse at the degree.
    Tsukamoto,
    /// Neither: the membership at the degree ("inverse Tsukamoto").
    Membership,
}

fn reading(term: &Term) -> Reading {
    match term {
        Term::Constant { .. } | Term::Linear { .. } | Term::Function { .. } => {
            Reading::TakagiSugeno
        }
        t if t.is_monotonic() => Reading::Tsukamoto,
        _ => Reading::Membership,
    }
}

/// The weighted average (`average`) or sum of `out`'s activated terms `list`, as
/// pyfuzzylite 8 computes it. No allocation: the groups are found by scanning `list`
/// (a term's group is its first activation and every later one of the same term).
pub(super) fn defuzzify(
    out: &OutputVariable,
    list: &[Activated],
    kind: WeightedKind,
    average: bool,
    ctx: TermContext<'_>,
) -> f64 {
    let aggregation = out.aggregation.unwrap_or(SNorm::UnboundedSum);
    let first_of_group = |k: usize| list[..k].iter().all(|a| a.term != list[k].term);
    let groups = || (0..list.len()).filter(|&k| first_of_group(k));
    let read = match kind {
        WeightedKind::TakagiSugeno => Reading::TakagiSugeno,
        WeightedKind::Tsukamoto => Reading::Tsukamoto,
        WeightedKind::Automatic => {
            let mut readings = groups().map(|k| reading(&out.terms[list[k].term].term));
            let Some(first) = readings.next() else {
                return f64::NAN;
            };
            if readings.any(|r| r != first) {
                // pyfuzzylite raises "cannot infer type"; the output has no value.
                return f64::NAN;
            }
            first
        }
    };
    let (mut sum, mut weights) = (0.0, 0.0);
    for k in groups() {
        let term = &out.terms[list[k].term];
        let w = list[k + 1..]
            .iter()
            .filter(|a| a.term == list[k].term)
            .fold(list[k].degree, |w, a| aggregation.compute(w, a.degree));
        let z = match read {
            Reading::Tsukamoto => term.tsukamoto_fuzzylite8(w),
            Reading::TakagiSugeno | Reading::Membership => term.membership(w, ctx),
        };
        sum += w * z;
        weights += w;
    }
    let y = sum / weights;
    if average { y } else { y * weights }
}
