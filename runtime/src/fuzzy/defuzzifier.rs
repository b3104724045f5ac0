//! Defuzzifiers: fuzzylite 6.0's integral (sampling) and weighted ones, pyfuzzylite 8's
//! two integral ones whose rules changed (mean of maximum, bisector), plus an exact
//! centroid for piecewise-linear aggregates.

/// How an output's aggregate becomes a number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Defuzzifier {
    /// Centre of gravity, sampled at `resolution` midpoints of `[min, max]`.
    Centroid {
        /// Number of samples.
        resolution: usize,
    },
    /// The point splitting the sampled area in two halves (fuzzylite's two-sided sweep).
    Bisector {
        /// Number of samples.
        resolution: usize,
    },
    /// The first sample reaching the maximum.
    SmallestOfMaximum {
        /// Number of samples.
        resolution: usize,
    },
    /// The last sample reaching the maximum.
    LargestOfMaximum {
        /// Number of samples.
        resolution: usize,
    },
    /// The middle of the first plateau at the maximum.
    MeanOfMaximum {
        /// Number of samples.
        resolution: usize,
    },
    /// pyfuzzylite 8's `MeanOfMaximum`: the mean abscissa of every sample at the maximum
    /// (compared exactly, and above 0), however many plateaus reach it; NaN when none
    /// does.
    MeanOfAllMaxima {
        /// Number of samples.
        resolution: usize,
    },
    /// pyfuzzylite 8's `Bisector`: the mean abscissa of the samples whose cumulative area
    /// (from the left, divided by the total) is nearest one half; NaN for an empty area.
    NearestBisector {
        /// Number of samples.
        resolution: usize,
    },
    /// `sum w z / sum w` over the activated terms.
    WeightedAverage {
        /// How `z` is obtained from each term.
        kind: WeightedKind,
    },
    /// `sum w z` over the activated terms.
    WeightedSum {
        /// How `z` is obtained from each term.
        kind: WeightedKind,
    },
    /// pyfuzzylite 8's `WeightedAverage`: `sum w z / sum w` over the activated *terms*,
    /// each term's activations combined by the output's aggregation (a sum without one),
    /// `Automatic` inferred from every such term (Takagi-Sugeno if all are
    /// `Constant`/`Linear`/`Function`, Tsukamoto if all are monotonic, the membership at
    /// `w` if none is monotonic, NaN for a mixture, which pyfuzzylite refuses), and
    /// pyfuzzylite 8's Tsukamoto inversions ([`super::NamedTerm::tsukamoto_fuzzylite8`]).
    GroupedWeightedAverage {
        /// How `z` is obtained from each term.
        kind: WeightedKind,
    },
    /// pyfuzzylite 8's `WeightedSum`, grouped as
    /// [`Defuzzifier::GroupedWeightedAverage`]; NaN when the weights sum to 0, as
    /// pyfuzzylite's `(sum / weights) * weights`.
    GroupedWeightedSum {
        /// How `z` is obtained from each term.
        kind: WeightedKind,
    },
    /// The centroid of the aggregate computed exactly by integrating its piecewise-linear
    /// pieces; needs piecewise-linear terms, min or product implication and max
    /// aggregation (checked when the engine is built).
    ExactCentroid,
}

/// How a weighted defuzzifier turns an activated term into a value `z`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WeightedKind {
    /// Decided from the first activated term, as fuzzylite does: Takagi-Sugeno for
    /// `Constant`, `Linear` and `Function` terms, Tsukamoto otherwise.
    Automatic,
    /// `z = membership(w)`: the term's value (Takagi-Sugeno).
    TakagiSugeno,
    /// `z = tsukamoto(w)`: the inverse of a monotonic term.
    Tsukamoto,
}

impl Defuzzifier {
    /// Whether the defuzzifier integrates (samples) the aggregate rather than weighting
    /// terms.
    pub fn is_integral(&self) -> bool {
        !matches!(
            self,
            Defuzzifier::WeightedAverage { .. }
                | Defuzzifier::WeightedSum { .. }
                | Defuzzifier::GroupedWeightedAverage { .. }
                | Defuzzifier::GroupedWeightedSum { .. }
        )
    }

    /// The sampling resolution of an integral defuzzifier.
    pub fn resolution(&self) -> Option<usize> {
        match *self {
            Defuzzifier::Centroid { resolution }
            | Defuzzifier::Bisector { resolution }
            | Defuzzifier::SmallestOfMaximum { resolution }
            | Defuzzifier::LargestOfMaximum { resolution }
            | Defuzzifier::MeanOfMaximum { resolution }
            | Defuzzifier::MeanOfAllMaxima { resolution }
            | Defuzzifier::NearestBisector { resolution } => Some(resolution),
            _ => None,
        }
    }

    /// The kind of a weighted defuzzifier.
    pub fn weighted_kind(&self) -> Option<WeightedKind> {
        match *self {
            Defuzzifier::WeightedAverage { kind }
            | Defuzzifier::WeightedSum { kind }
            | Defuzzifier::GroupedWeightedAverage { kind }
            | Defuzzifier::GroupedWeightedSum { kind } => Some(kind),
            _ => None,
        }
    }

    /// Rejects a zero resolution.
    pub fn validate(&self) -> Result<(), DefuzzifierError> {
        match self.resolution() {
            Some(0) => Err(DefuzzifierError::ZeroResolution),
            _ => Ok(()),
        }
    }
}

/// Why a [`Defuzzifier`] cannot run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DefuzzifierError {
    /// An integral defuzzifier sampling its aggregate at no point.
    #[error("resolution must be at least 1")]
    ZeroResolution,
}
