//! The shared vocabulary of the fuzzy-logic dialects we read and write: names, aliases and
//! parameter orders of membership functions, norms, activation methods, defuzzifiers and
//! hedges.
//!
//! One table per concept keeps the checker, the lowering, the importers and the exporters
//! agreeing on spelling. Every lookup is case-insensitive (FCL keywords are; fuzzylite's and
//! MATLAB's names are unambiguous without case). The only numbers here are arities and
//! parameter positions: what a name *means* numerically lives in `fcl-runtime`.
//!
//! Canonical names are fuzzylite's class names (`Triangle`, `AlgebraicProduct`,
//! `WeightedAverage`), because fuzzylite has the largest vocabulary of the three engines;
//! `fcl_name` is the keyword our FCL superset writes, `fis_name` MATLAB's spelling.

/// Generates a vocabulary enum with canonical, FCL, FIS and alias names and a
/// case-insensitive `lookup`.
macro_rules! vocabulary {
    (
        $(#[$meta:meta])*
        pub enum $name:ident {
            $(
                $(#[$vmeta:meta])*
                $variant:ident => ($canon:literal, $fcl:literal, $fis:expr, [$($alias:literal),*])
            ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum $name {
            $( $(#[$vmeta])* $variant, )*
        }

        impl $name {
            /// Every member, in declaration order (for "did you mean" hints and tests).
            pub const ALL: &'static [$name] = &[$($name::$variant),*];

            /// The canonical name (fuzzylite's class name), as the FLL exporter writes it.
            pub fn name(self) -> &'static str {
                match self { $($name::$variant => $canon,)* }
            }

            /// The keyword our FCL superset writes (fuzzylite's FCL spelling where it has one).
            pub fn fcl_name(self) -> &'static str {
                match self { $($name::$variant => $fcl,)* }
            }

            /// MATLAB's FIS spelling as fuzzylite reads and writes it; `None` where FIS has
            /// no name for it.
            pub fn fis_name(self) -> Option<&'static str> {
                match self { $($name::$variant => $fis,)* }
            }

            /// Other spellings accepted on input (jFuzzyLogic's, older fuzzylite's).
            pub fn aliases(self) -> &'static [&'static str] {
                match self { $($name::$variant => &[$($alias),*],)* }
            }

            /// Finds a member by any of its names, ignoring ASCII case.
            pub fn lookup(name: &str) -> Option<$name> {
                Self::ALL.iter().copied().find(|m| {
                    m.name().eq_ignore_ascii_case(name)
                        || m.fcl_name().eq_ignore_ascii_case(name)
                        || m.fis_name().is_some_and(|f| f.eq_ignore_ascii_case(name))
                        || m.aliases().iter().any(|a| a.eq_ignore_ascii_case(name))
                })
            }
        }
    };
}

vocabulary! {
    /// A conjunction (AND) or implication (ACT) operator.
    pub enum TNorm {
        /// `min(a, b)`.
        Minimum => ("Minimum", "MIN", Some("min"), []),
        /// `a * b`.
        AlgebraicProduct => ("AlgebraicProduct", "PROD", Some("prod"), []),
        /// `max(0, a + b - 1)` (Łukasiewicz).
        BoundedDifference => ("BoundedDifference", "BDIF", Some("bounded_difference"), []),
        /// `b` if `a == 1`, `a` if `b == 1`, else 0.
        DrasticProduct => ("DrasticProduct", "DPROD", Some("drastic_product"), ["DMIN"]),
        /// `ab / (2 - (a + b - ab))`.
        EinsteinProduct => ("EinsteinProduct", "EPROD", Some("einstein_product"), ["EINSTEIN"]),
        /// `ab / (a + b - ab)`.
        HamacherProduct => ("HamacherProduct", "HPROD", Some("hamacher_product"), ["HAMACHER"]),
        /// `min(a, b)` if `a + b > 1`, else 0.
        NilpotentMinimum => ("NilpotentMinimum", "NMIN", Some("nilpotent_minimum"), ["NIPMIN"]),
    }
}

vocabulary! {
    /// A disjunction (OR) or aggregation (ACCU) operator.
    pub enum SNorm {
        /// `max(a, b)`.
        Maximum => ("Maximum", "MAX", Some("max"), []),
        /// `a + b - ab` (probabilistic OR).
        AlgebraicSum => ("AlgebraicSum", "ASUM", Some("probor"), ["PROBOR"]),
        /// `min(1, a + b)`.
        BoundedSum => ("BoundedSum", "BSUM", Some("bounded_sum"), []),
        /// `b` if `a == 0`, `a` if `b == 0`, else 1.
        DrasticSum => ("DrasticSum", "DSUM", Some("drastic_sum"), ["DMAX"]),
        /// `(a + b) / (1 + ab)`.
        EinsteinSum => ("EinsteinSum", "ESUM", Some("einstein_sum"), ["EINSTEIN"]),
        /// `(a + b - 2ab) / (1 - ab)`.
        HamacherSum => ("HamacherSum", "HSUM", Some("hamacher_sum"), ["HAMACHER"]),
        /// `max(a, b)` if `a + b < 1`, else 1.
        NilpotentMaximum => ("NilpotentMaximum", "NMAX", Some("nilpotent_maximum"), ["NIPMAX"]),
        /// `(a + b) / max(1, max(a, b))`.
        NormalizedSum => ("NormalizedSum", "NSUM", Some("normalized_sum"), []),
        /// `a + b`, unbounded.
        UnboundedSum => ("UnboundedSum", "SUM", Some("sum"), []),
    }
}

vocabulary! {
    /// fuzzylite's rule-activation method: which rules fire and how their degrees are
    /// treated. IEC FCL has no such notion (its `ACT` is the implication [`TNorm`]); our
    /// FCL writes it as `ACTIVATION : General;` in a `RULEBLOCK`.
    pub enum Activation {
        /// Every rule fires with its own degree (fuzzylite's default).
        General => ("General", "GENERAL", None, []),
        /// pyfuzzylite 8's `General`: every rule whose degree is above 0 fires, compared
        /// exactly (fuzzylite 6 drops degrees within its 1e-6 tolerance of 0).
        GeneralExact => ("GeneralExact", "GENERAL_EXACT", None, []),
        /// Degrees are normalised to sum to one.
        Proportional => ("Proportional", "PROPORTIONAL", None, []),
        /// Only rules whose degree passes a comparison with a threshold fire.
        Threshold => ("Threshold", "THRESHOLD", None, []),
        /// The first n rules (in order) above a threshold fire.
        First => ("First", "FIRST", None, []),
        /// The last n rules (in order) above a threshold fire.
        Last => ("Last", "LAST", None, []),
        /// The n rules with the lowest degrees fire.
        Lowest => ("Lowest", "LOWEST", None, []),
        /// The n rules with the highest degrees fire.
        Highest => ("Highest", "HIGHEST", None, []),
    }
}

impl Activation {
    /// The method pyfuzzylite 8 computes under this fuzzylite class name, where it differs
    /// from fuzzylite 6's: its `General` compares degrees with 0 exactly. The FLL importer
    /// reads the names so in fuzzylite 8 mode.
    pub fn as_fuzzylite8(self) -> Activation {
        match self {
            Activation::General => Activation::GeneralExact,
            other => other,
        }
    }

    /// The fuzzylite class name under which pyfuzzylite 8 (but not fuzzylite 6) computes
    /// this method: the inverse of [`Activation::as_fuzzylite8`].
    pub fn fuzzylite8_class(self) -> Option<&'static str> {
        match self {
            Activation::GeneralExact => Some(Activation::General.name()),
            _ => None,
        }
    }

    /// The names of the parameters the method takes after its name, in order; all are
    /// optional in fuzzylite (defaults: one rule, threshold 0, comparison `>`).
    pub fn params(self) -> &'static [&'static str] {
        match self {
            Activation::General | Activation::GeneralExact | Activation::Proportional => &[],
            Activation::Threshold => &["comparison", "threshold"],
            Activation::First | Activation::Last => &["rules", "threshold"],
            Activation::Lowest | Activation::Highest => &["rules"],
        }
    }
}

vocabulary! {
    /// How an output's fuzzy set (or its weighted terms) becomes a number.
    pub enum DefuzzifierKind {
        /// Centre of gravity, integrated numerically over the range at a resolution.
        Centroid => ("Centroid", "COG", Some("centroid"), []),
        /// The abscissa that splits the area in two halves.
        Bisector => ("Bisector", "COA", Some("bisector"), []),
        /// Smallest abscissa of the maximum (IEC "left-most maximum").
        SmallestOfMaximum => ("SmallestOfMaximum", "LM", Some("som"), []),
        /// Largest abscissa of the maximum (IEC "right-most maximum").
        LargestOfMaximum => ("LargestOfMaximum", "RM", Some("lom"), []),
        /// Mean of the smallest and largest abscissae of the maximum.
        MeanOfMaximum => ("MeanOfMaximum", "MM", Some("mom"), []),
        /// Weighted average of term values (Takagi-Sugeno, Tsukamoto; IEC "COGS";
        /// jFuzzyLogic's `COGF` is the same average over `FUNCTION` terms).
        WeightedAverage => ("WeightedAverage", "COGS", Some("wtaver"), ["COGF"]),
        /// Weighted sum of term values.
        WeightedSum => ("WeightedSum", "COGSS", Some("wtsum"), []),
        /// Centre of gravity computed analytically from the piecewise shapes (our
        /// extension): no resolution, no sampling error.
        ExactCentroid => ("ExactCentroid", "COG_EXACT", None, []),
        /// pyfuzzylite 8's `MeanOfMaximum`: the mean of every sampled abscissa at the
        /// maximum, plateaus apart included (fuzzylite 6's `MM` takes the middle of the
        /// first plateau only).
        MeanOfAllMaxima => ("MeanOfAllMaxima", "MM_ALL", None, []),
        /// pyfuzzylite 8's `Bisector`: the mean of the sampled abscissae whose cumulative
        /// area is nearest half the total (fuzzylite 6's `COA` sweeps from both ends).
        NearestBisector => ("NearestBisector", "COA_NEAREST", None, []),
        /// pyfuzzylite 8's `WeightedAverage`: the activations of one term first combined
        /// by the aggregation operator (sum without one), the Takagi-Sugeno or Tsukamoto
        /// reading inferred from every activated term, and its height-scaled Tsukamoto
        /// inversions (fuzzylite 6's `COGS` weights each activation apart and decides from
        /// the first term).
        GroupedWeightedAverage => ("GroupedWeightedAverage", "COGS_GROUPED", None, []),
        /// pyfuzzylite 8's `WeightedSum`, grouped as [`DefuzzifierKind::GroupedWeightedAverage`].
        GroupedWeightedSum => ("GroupedWeightedSum", "COGSS_GROUPED", None, []),
    }
}

impl DefuzzifierKind {
    /// Whether the method integrates over the output range (and so takes a resolution),
    /// as opposed to weighting term values.
    pub fn is_integral(self) -> bool {
        !matches!(
            self,
            DefuzzifierKind::WeightedAverage
                | DefuzzifierKind::WeightedSum
                | DefuzzifierKind::GroupedWeightedAverage
                | DefuzzifierKind::GroupedWeightedSum
                | DefuzzifierKind::ExactCentroid
        )
    }

    /// The method pyfuzzylite 8 computes under this fuzzylite class name, where it differs
    /// from fuzzylite 6's: `MeanOfMaximum` and `Bisector` changed their rules in
    /// fuzzylite 7. The FLL importer reads the names so in fuzzylite 8 mode.
    pub fn as_fuzzylite8(self) -> DefuzzifierKind {
        match self {
            DefuzzifierKind::MeanOfMaximum => DefuzzifierKind::MeanOfAllMaxima,
            DefuzzifierKind::Bisector => DefuzzifierKind::NearestBisector,
            DefuzzifierKind::WeightedAverage => DefuzzifierKind::GroupedWeightedAverage,
            DefuzzifierKind::WeightedSum => DefuzzifierKind::GroupedWeightedSum,
            other => other,
        }
    }

    /// The fuzzylite class name under which pyfuzzylite 8 (but not fuzzylite 6) computes
    /// this method, for the methods only fuzzylite 8 has: the inverse of
    /// [`DefuzzifierKind::as_fuzzylite8`].
    pub fn fuzzylite8_class(self) -> Option<&'static str> {
        match self {
            DefuzzifierKind::MeanOfAllMaxima => Some(DefuzzifierKind::MeanOfMaximum.name()),
            DefuzzifierKind::NearestBisector => Some(DefuzzifierKind::Bisector.name()),
            DefuzzifierKind::GroupedWeightedAverage => {
                Some(DefuzzifierKind::WeightedAverage.name())
            }
            DefuzzifierKind::GroupedWeightedSum => Some(DefuzzifierKind::WeightedSum.name()),
            _ => None,
        }
    }

    /// Whether the method weights term values (and so takes a [`WeightedType`]).
    pub fn is_weighted(self) -> bool {
        matches!(
            self,
            DefuzzifierKind::WeightedAverage
                | DefuzzifierKind::WeightedSum
                | DefuzzifierKind::GroupedWeightedAverage
                | DefuzzifierKind::GroupedWeightedSum
        )
    }
}

vocabulary! {
    /// How fuzzylite's weighted defuzzifiers read the terms: as Takagi-Sugeno values, as
    /// Tsukamoto monotonic functions, or decided from the terms. Our FCL writes it as
    /// `WEIGHTED : TAKAGI_SUGENO;` in a `DEFUZZIFY` section.
    pub enum WeightedType {
        /// Tsukamoto if every term is monotonic, else Takagi-Sugeno (fuzzylite's default).
        Automatic => ("Automatic", "AUTOMATIC", None, []),
        /// Term values are evaluated at the inputs (Constant, Linear, Function).
        TakagiSugeno => ("TakagiSugeno", "TAKAGI_SUGENO", None, []),
        /// Term values are the inverse of a monotonic membership at the rule's degree.
        Tsukamoto => ("Tsukamoto", "TSUKAMOTO", None, []),
    }
}

vocabulary! {
    /// A linguistic hedge, applied to a term's membership inside a rule.
    pub enum Hedge {
        /// `μ²`.
        Very => ("very", "VERY", None, []),
        /// `√μ`.
        Somewhat => ("somewhat", "SOMEWHAT", None, []),
        /// fuzzylite's extremely: `2μ²` below one half, `1 - 2(1-μ)²` above.
        Extremely => ("extremely", "EXTREMELY", None, []),
        /// fuzzylite's seldom: `√(μ/2)` below one half, `1 - √((1-μ)/2)` above.
        Seldom => ("seldom", "SELDOM", None, []),
        /// Always 1: the proposition holds whatever the value.
        Any => ("any", "ANY", None, []),
        /// `1 - μ`.
        Not => ("not", "NOT", None, []),
    }
}

/// How many parameters a [`TermKind`] takes, in its canonical order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arity {
    /// Exactly `params` numbers; when `height` is true fuzzylite also accepts one more, the
    /// term's height (default 1).
    Fixed {
        /// The number of shape parameters.
        params: usize,
        /// Whether an optional trailing height is accepted.
        height: bool,
    },
    /// `x y` pairs, at least `min_pairs` of them; when `height` is true an odd trailing
    /// number is the height.
    Pairs {
        /// The least number of pairs.
        min_pairs: usize,
        /// Whether an optional trailing height is accepted.
        height: bool,
    },
    /// One coefficient per input variable, optionally followed by a constant
    /// (fuzzylite's `Linear`); the count is checked against the engine's inputs.
    Coefficients,
    /// A formula rather than numbers (`Function sin(x)/x`).
    Formula,
}

vocabulary! {
    /// A membership-function (term) shape. The canonical parameter order is fuzzylite's;
    /// look names up with [`lookup_term`], which also gives the written parameter order
    /// (`lookup` alone knows nothing of MATLAB's and jFuzzyLogic's orders).
    pub enum TermKind {
        /// `1 / (1 + |(x - center) / width|^(2 slope))`: center, width, slope.
        Bell => ("Bell", "BELL", Some("gbellmf"), []),
        /// 1 on one side of `start`: start, direction (+inf rightwards, -inf leftwards).
        Binary => ("Binary", "BINARY", Some("binarymf"), []),
        /// Concave curve reaching one half at `inflection`: inflection, end.
        Concave => ("Concave", "CONCAVE", Some("concavemf"), []),
        /// A constant value (Takagi-Sugeno consequent): value.
        Constant => ("Constant", "CONSTANT", Some("constant"), []),
        /// Raised cosine: center, width.
        Cosine => ("Cosine", "COSINE", Some("cosinemf"), []),
        /// Piecewise-linear through `x y` pairs, constant beyond the ends (IEC point
        /// lists and jFuzzyLogic's piece-wise linear are this function).
        Discrete => ("Discrete", "DISCRETE", Some("discretemf"), ["PIECEWISE_LINEAR"]),
        /// A formula of the input variables (Takagi-Sugeno consequent).
        Function => ("Function", "FUNCTION", Some("function"), []),
        /// `exp(-(x - mean)² / (2 stdev²))`: mean, stdev.
        Gaussian => ("Gaussian", "GAUSSIAN", Some("gaussmf"), ["gauss"]),
        /// Left half of one Gaussian times right half of another: meanA, stdevA, meanB,
        /// stdevB.
        GaussianProduct => ("GaussianProduct", "GAUSSIAN_PRODUCT", Some("gauss2mf"), ["gauss2"]),
        /// `Σ cᵢ xᵢ + k` over the input variables (Takagi-Sugeno consequent).
        Linear => ("Linear", "LINEAR", Some("linear"), []),
        /// S-shape rising then Z-shape falling: bottomLeft, topLeft, topRight, bottomRight.
        PiShape => ("PiShape", "PI_SHAPE", Some("pimf"), []),
        /// Linear from 0 at `start` to 1 at `end` (either direction), saturated: start, end.
        Ramp => ("Ramp", "RAMP", Some("rampmf"), []),
        /// 1 on `[start, end]`, else 0: start, end.
        Rectangle => ("Rectangle", "RECTANGLE", Some("rectmf"), []),
        /// Smooth step from 0 at `start` to 1 at `end`: start, end.
        SShape => ("SShape", "S_SHAPE", Some("smf"), []),
        /// `1 / (1 + exp(-slope (x - inflection)))`: inflection, slope.
        Sigmoid => ("Sigmoid", "SIGMOID", Some("sigmf"), []),
        /// `|sig(left, rising) - sig(right, falling)|`: left, rising, falling, right.
        SigmoidDifference => ("SigmoidDifference", "SIGMOID_DIFFERENCE", Some("dsigmf"), []),
        /// `sig(left, rising) · sig(right, falling)`: left, rising, falling, right.
        SigmoidProduct => ("SigmoidProduct", "SIGMOID_PRODUCT", Some("psigmf"), []),
        /// `exp(-|10 (x - center) / width|)`: center, width.
        Spike => ("Spike", "SPIKE", Some("spikemf"), []),
        /// a, b, c, d.
        Trapezoid => ("Trapezoid", "TRAPEZOID", Some("trapmf"), ["trape"]),
        /// a, b, c.
        Triangle => ("Triangle", "TRIANGLE", Some("trimf"), ["trian", "triang"]),
        /// Smooth step from 1 at `start` to 0 at `end`: start, end.
        ZShape => ("ZShape", "Z_SHAPE", Some("zmf"), []),
        /// pyfuzzylite 8's quarter circle from 0 at `start` to 1 at `end` (either
        /// direction), 1 beyond `end`: start, end.
        Arc => ("Arc", "ARC", None, []),
        /// pyfuzzylite 8's half ellipse over `[start, end]` (in either order), peaking at
        /// the middle: start, end.
        SemiEllipse => ("SemiEllipse", "SEMI_ELLIPSE", None, []),
        /// jFuzzyLogic's `COSINE`: raised cosine written as half-width then center,
        /// i.e. `Cosine(center, 2·halfWidth)`. Only a jFuzzyLogic-dialect lookup reads
        /// `COSINE` this way; our FCL writes `HALF_WIDTH_COSINE`.
        HalfWidthCosine => ("HalfWidthCosine", "HALF_WIDTH_COSINE", None, []),
        /// jFuzzyLogic's `DSIGM`: `max(0, sig(c1, a1) - sig(c2, a2))` (clamped, not the
        /// absolute difference fuzzylite computes): a1, c1, a2, c2.
        ClampedSigmoidDifference => ("ClampedSigmoidDifference", "DSIGM", None, []),
        /// jFuzzyLogic's `SINGLETONS (x1, y1) ...`: singletons of weight `yᵢ` at `xᵢ`.
        Singletons => ("Singletons", "SINGLETONS", None, []),
    }
}

impl TermKind {
    /// How many parameters the shape takes in canonical order.
    pub fn arity(self) -> Arity {
        use TermKind::*;
        let fixed = |params| Arity::Fixed {
            params,
            height: true,
        };
        match self {
            Constant => Arity::Fixed {
                params: 1,
                height: false,
            },
            Arc | Binary | Concave | Cosine | Gaussian | Ramp | Rectangle | SemiEllipse
            | SShape | Sigmoid | Spike | ZShape => fixed(2),
            Bell | Triangle => fixed(3),
            GaussianProduct | PiShape | SigmoidDifference | SigmoidProduct | Trapezoid => fixed(4),
            HalfWidthCosine => Arity::Fixed {
                params: 2,
                height: false,
            },
            ClampedSigmoidDifference => Arity::Fixed {
                params: 4,
                height: false,
            },
            Discrete => Arity::Pairs {
                min_pairs: 1,
                height: true,
            },
            Singletons => Arity::Pairs {
                min_pairs: 1,
                height: false,
            },
            Linear => Arity::Coefficients,
            Function => Arity::Formula,
        }
    }

    /// Whether fuzzylite has this kind (all but jFuzzyLogic's own shapes), so that FLL and
    /// FIS can express it.
    pub fn in_fuzzylite(self) -> bool {
        !matches!(
            self,
            TermKind::HalfWidthCosine | TermKind::ClampedSigmoidDifference | TermKind::Singletons
        )
    }

    /// Whether terms of this kind are Takagi-Sugeno consequents (values computed from the
    /// inputs) rather than membership functions.
    pub fn is_takagi_sugeno(self) -> bool {
        matches!(
            self,
            TermKind::Constant | TermKind::Linear | TermKind::Function
        )
    }
}

/// The dialect a name was written in, for the few names whose meaning differs between
/// engines (jFuzzyLogic's `COSINE`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dialect {
    /// Our FCL superset (fuzzylite's meaning wherever names clash).
    Fcl,
    /// fuzzylite's FLL.
    Fll,
    /// MATLAB FIS as fuzzylite reads it.
    Fis,
    /// jFuzzyLogic's FCL.
    JFuzzyLogic,
}

/// A spelling of a term kind and how its written parameters map onto the canonical order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TermName {
    /// The shape the name denotes.
    pub kind: TermKind,
    /// `order[i]` is the written position of canonical parameter `i`; empty when the
    /// written order is canonical. Parameters past `order.len()` (a height) keep their place.
    pub order: &'static [usize],
}

impl TermName {
    /// Reorders written parameters into canonical order. Lists too short for the
    /// reordering are returned as written: the checker reports their arity.
    pub fn to_canonical<T: Clone>(&self, written: &[T]) -> Vec<T> {
        permute(written, self.order, false)
    }

    /// Reorders canonical parameters into this spelling's written order.
    pub fn from_canonical<T: Clone>(&self, canonical: &[T]) -> Vec<T> {
        permute(canonical, self.order, true)
    }
}

fn permute<T: Clone>(args: &[T], order: &'static [usize], inverse: bool) -> Vec<T> {
    if order.is_empty() || args.len() < order.len() {
        return args.to_vec();
    }
    let mut out = args.to_vec();
    for (canonical, &written) in order.iter().enumerate() {
        if inverse {
            out[written] = args[canonical].clone();
        } else {
            out[canonical] = args[written].clone();
        }
    }
    out
}

/// Spellings whose written order differs from the canonical one.
const REORDERED: &[(&str, TermKind, &[usize])] = &[
    // MATLAB gaussmf [sigma c], gauss2mf [sig1 c1 sig2 c2], gbellmf [a b c], sigmf [a c],
    // dsigmf/psigmf [a1 c1 a2 c2]; jFuzzyLogic gbell a b mean, sigm gain center.
    ("gaussmf", TermKind::Gaussian, &[1, 0]),
    ("gauss2mf", TermKind::GaussianProduct, &[1, 0, 3, 2]),
    ("gbellmf", TermKind::Bell, &[2, 0, 1]),
    ("gbell", TermKind::Bell, &[2, 0, 1]),
    ("sigmf", TermKind::Sigmoid, &[1, 0]),
    ("sigm", TermKind::Sigmoid, &[1, 0]),
    ("dsigmf", TermKind::SigmoidDifference, &[1, 0, 2, 3]),
    ("psigmf", TermKind::SigmoidProduct, &[1, 0, 2, 3]),
];

/// Looks a term kind up by any of its spellings (case-insensitive), with the parameter
/// order that spelling uses. In [`Dialect::JFuzzyLogic`] `COSINE` is
/// [`TermKind::HalfWidthCosine`]; everywhere else it is fuzzylite's [`TermKind::Cosine`].
pub fn lookup_term(name: &str, dialect: Dialect) -> Option<TermName> {
    if dialect == Dialect::JFuzzyLogic && name.eq_ignore_ascii_case("cosine") {
        return Some(TermName {
            kind: TermKind::HalfWidthCosine,
            order: &[1, 0],
        });
    }
    if let Some(&(_, kind, order)) = REORDERED
        .iter()
        .find(|(spelling, _, _)| spelling.eq_ignore_ascii_case(name))
    {
        return Some(TermName { kind, order });
    }
    TermKind::lookup(name).map(|kind| TermName { kind, order: &[] })
}

/// The FIS spelling of `kind` with its written order, for the FIS exporter.
pub fn fis_term_name(kind: TermKind) -> Option<(&'static str, TermName)> {
    let fis = kind.fis_name()?;
    let name = lookup_term(fis, Dialect::Fis)?;
    Some((fis, name))
}

/// Every keyword of the grammar, in one list for the parser's "did you mean" and the
/// language server's completion, so the two cannot disagree on what a keyword is.
pub const KEYWORDS: &[&str] = &[
    "IMPORT",
    "FUNCTION_BLOCK",
    "END_FUNCTION_BLOCK",
    "VAR_INPUT",
    "VAR_OUTPUT",
    "VAR",
    "END_VAR",
    "REAL",
    "RANGE",
    "FUZZIFY",
    "END_FUZZIFY",
    "DEFUZZIFY",
    "END_DEFUZZIFY",
    "TERM",
    "SINGLETONS",
    "FUNCTION",
    "RULEBLOCK",
    "END_RULEBLOCK",
    "RULE",
    "IF",
    "THEN",
    "IS",
    "AND",
    "OR",
    "NOT",
    "WITH",
    "RULETABLE",
    "END_RULETABLE",
    "OPTION",
    "END_OPTION",
    "VEHICLE",
    "END_VEHICLE",
    "ROAD",
    "END_ROAD",
    "CONTROLLER",
    "END_CONTROLLER",
    "SIMULATION",
    "END_SIMULATION",
    "EXPERIMENT",
    "END_EXPERIMENT",
    "TUNE",
    "END_TUNE",
    "COMPARE",
    "END_COMPARE",
    "USING",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn norms_resolve_from_every_dialect() {
        assert_eq!(TNorm::lookup("prod"), Some(TNorm::AlgebraicProduct));
        assert_eq!(
            TNorm::lookup("AlgebraicProduct"),
            Some(TNorm::AlgebraicProduct)
        );
        assert_eq!(TNorm::lookup("NIPMIN"), Some(TNorm::NilpotentMinimum));
        assert_eq!(SNorm::lookup("PROBOR"), Some(SNorm::AlgebraicSum));
        assert_eq!(SNorm::lookup("asum"), Some(SNorm::AlgebraicSum));
        assert_eq!(SNorm::lookup("einstein_sum"), Some(SNorm::EinsteinSum));
        assert_eq!(SNorm::lookup("SUM"), Some(SNorm::UnboundedSum));
        assert_eq!(SNorm::lookup("MIN"), None);
        assert_eq!(
            DefuzzifierKind::lookup("cog_exact"),
            Some(DefuzzifierKind::ExactCentroid)
        );
        assert_eq!(
            DefuzzifierKind::lookup("wtaver"),
            Some(DefuzzifierKind::WeightedAverage)
        );
        assert_eq!(Hedge::lookup("Very"), Some(Hedge::Very));
        assert_eq!(Activation::lookup("highest"), Some(Activation::Highest));
    }

    #[test]
    fn names_are_unambiguous_within_each_vocabulary() {
        fn check<T: Copy + PartialEq + std::fmt::Debug>(
            all: &[T],
            names: impl Fn(T) -> Vec<&'static str>,
        ) {
            for &a in all {
                for &b in all {
                    if a == b {
                        continue;
                    }
                    for na in names(a) {
                        for nb in names(b) {
                            assert!(!na.eq_ignore_ascii_case(nb), "{a:?} and {b:?} share {na}");
                        }
                    }
                }
            }
        }
        fn all_names<T: Copy>(
            name: fn(T) -> &'static str,
            fcl: fn(T) -> &'static str,
            fis: fn(T) -> Option<&'static str>,
            aliases: fn(T) -> &'static [&'static str],
        ) -> impl Fn(T) -> Vec<&'static str> {
            move |m| {
                let mut v = vec![name(m), fcl(m)];
                v.extend(fis(m));
                v.extend(aliases(m));
                v
            }
        }
        check(
            TNorm::ALL,
            all_names(
                TNorm::name,
                TNorm::fcl_name,
                TNorm::fis_name,
                TNorm::aliases,
            ),
        );
        check(
            SNorm::ALL,
            all_names(
                SNorm::name,
                SNorm::fcl_name,
                SNorm::fis_name,
                SNorm::aliases,
            ),
        );
        check(
            TermKind::ALL,
            all_names(
                TermKind::name,
                TermKind::fcl_name,
                TermKind::fis_name,
                TermKind::aliases,
            ),
        );
        check(
            DefuzzifierKind::ALL,
            all_names(
                DefuzzifierKind::name,
                DefuzzifierKind::fcl_name,
                DefuzzifierKind::fis_name,
                DefuzzifierKind::aliases,
            ),
        );
    }

    #[test]
    fn term_parameter_orders_map_onto_fuzzylite() {
        // MATLAB gbellmf [a b c] = jFuzzyLogic gbell a b mean = Bell(center, width, slope).
        let gbell = lookup_term("GBELL", Dialect::JFuzzyLogic).unwrap();
        assert_eq!(gbell.kind, TermKind::Bell);
        assert_eq!(gbell.to_canonical(&["a", "b", "c"]), ["c", "a", "b"]);
        assert_eq!(gbell.from_canonical(&["c", "a", "b"]), ["a", "b", "c"]);
        // jFuzzyLogic gauss mean stdev is already fuzzylite's order; MATLAB's is reversed.
        let gauss = lookup_term("gauss", Dialect::JFuzzyLogic).unwrap();
        assert_eq!(gauss.kind, TermKind::Gaussian);
        assert_eq!(gauss.to_canonical(&[5, 2]), [5, 2]);
        let gaussmf = lookup_term("gaussmf", Dialect::Fis).unwrap();
        assert_eq!(gaussmf.to_canonical(&[2, 5]), [5, 2]);
        // A trailing height stays at the end.
        assert_eq!(gaussmf.to_canonical(&[2, 5, 9]), [5, 2, 9]);
        let dsigmf = lookup_term("dsigmf", Dialect::Fis).unwrap();
        assert_eq!(dsigmf.to_canonical(&[10, 4, 30, 5]), [4, 10, 30, 5]);
        assert_eq!(
            lookup_term("trian", Dialect::Fcl).unwrap().kind,
            TermKind::Triangle
        );
        assert_eq!(
            lookup_term("Cosine", Dialect::Fll).unwrap().kind,
            TermKind::Cosine
        );
        assert_eq!(
            lookup_term("COSINE", Dialect::JFuzzyLogic).unwrap().kind,
            TermKind::HalfWidthCosine
        );
        assert_eq!(
            lookup_term("dsigm", Dialect::JFuzzyLogic).unwrap().kind,
            TermKind::ClampedSigmoidDifference
        );
        assert!(lookup_term("Trianglee", Dialect::Fcl).is_none());
    }

    #[test]
    fn every_fis_spelling_round_trips() {
        for &kind in TermKind::ALL {
            if let Some((fis, name)) = fis_term_name(kind) {
                assert_eq!(name.kind, kind, "{fis}");
                let canonical: Vec<usize> = (0..6).collect();
                assert_eq!(
                    name.to_canonical(&name.from_canonical(&canonical)),
                    canonical
                );
            }
        }
    }
}
