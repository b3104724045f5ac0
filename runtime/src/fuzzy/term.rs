//! Membership functions: fuzzylite 6.0's 21 term types, pyfuzzylite 8's two new ones (Arc,
//! SemiEllipse), and the jFuzzyLogic shapes whose formulas differ, each with its engine's
//! exact formula and edge cases.
//!
//! A [`Term`] is the shape at unit height; a [`NamedTerm`] adds the name and fuzzylite's
//! height factor. Every shape maps a NaN argument to NaN. Degenerate parameters (zero
//! widths, equal vertices, infinite vertices) behave as in fuzzylite: for instance a
//! triangle whose first vertex is `-inf` is a left shoulder.

use super::expr::Expr;
use super::op;

mod parameters;
mod shape;

pub use parameters::{ParameterSlot, VariableParameter};
pub use shape::{trapezoid, triangle};

/// The values a term may read besides its argument: `Linear` and `Function` terms read the
/// current input and output values.
#[derive(Clone, Copy, Debug)]
pub struct TermContext<'a> {
    /// Current input values, in declaration order.
    pub inputs: &'a [f64],
    /// Current output values (last defuzzified), in declaration order.
    pub outputs: &'a [f64],
}

impl TermContext<'_> {
    /// A context without variables, for shapes that read none.
    pub const EMPTY: TermContext<'static> = TermContext {
        inputs: &[],
        outputs: &[],
    };
}

/// A membership-function shape at unit height.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    /// Generalised bell `1 / (1 + |(x - center) / width|^(2 slope))` (also jFuzzyLogic's
    /// `gbell a b mean` with `width = a`, `slope = b`, `center = mean`).
    Bell {
        /// Centre.
        center: f64,
        /// Half-width at 0.5.
        width: f64,
        /// Slope exponent.
        slope: f64,
    },
    /// A step: 1 from `start` in the direction of `direction`, else 0.
    Binary {
        /// Where the step is.
        start: f64,
        /// A point on the side that is 1.
        direction: f64,
    },
    /// `(end - inflection) / (2 end - inflection - x)` before `end` (increasing when
    /// `inflection <= end`), mirrored when decreasing; 1 beyond.
    Concave {
        /// Where the membership is 0.5.
        inflection: f64,
        /// Where it reaches 1.
        end: f64,
    },
    /// A constant value whatever `x` (a Takagi-Sugeno consequent).
    Constant {
        /// The value.
        value: f64,
    },
    /// A raised cosine of `width` around `center`, 0 outside.
    Cosine {
        /// Centre.
        center: f64,
        /// Total width of the support.
        width: f64,
    },
    /// Linear interpolation between points sorted by `x`; constant beyond the ends.
    Discrete {
        /// `(x, y)` points, sorted by `x`.
        points: Vec<(f64, f64)>,
    },
    /// An expression of `x` and the current variable values.
    Function {
        /// The expression.
        expr: Expr,
    },
    /// `exp(-(x - mean)² / (2 sd²))`.
    Gaussian {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        std_dev: f64,
    },
    /// fuzzylite's product of a left Gaussian (for `x < mean_a`) and a right one (for
    /// `x > mean_b`).
    GaussianProduct {
        /// Mean of the left half.
        mean_a: f64,
        /// Standard deviation of the left half.
        std_dev_a: f64,
        /// Mean of the right half.
        mean_b: f64,
        /// Standard deviation of the right half.
        std_dev_b: f64,
    },
    /// `sum_i c_i input_i (+ c_n)`: a Takagi-Sugeno consequent; one coefficient per input,
    /// optionally followed by a constant.
    Linear {
        /// Coefficients in input order, then the optional constant.
        coefficients: Vec<f64>,
    },
    /// Product of an S-shape rising from `bottom_left` to `top_left` and a Z-shape falling
    /// from `top_right` to `bottom_right`.
    PiShape {
        /// Start of the rise.
        bottom_left: f64,
        /// End of the rise.
        top_left: f64,
        /// Start of the fall.
        top_right: f64,
        /// End of the fall.
        bottom_right: f64,
    },
    /// 0 at `start`, 1 at `end`, linear between (either direction).
    Ramp {
        /// Where the membership is 0.
        start: f64,
        /// Where it is 1.
        end: f64,
    },
    /// 1 on `[start, end]`, else 0.
    Rectangle {
        /// Left edge.
        start: f64,
        /// Right edge.
        end: f64,
    },
    /// Smooth (quadratic spline) rise from 0 at `start` to 1 at `end`.
    SShape {
        /// Where the rise starts.
        start: f64,
        /// Where it ends.
        end: f64,
    },
    /// `1 / (1 + exp(-slope (x - inflection)))`.
    Sigmoid {
        /// Where the membership is 0.5.
        inflection: f64,
        /// Slope; negative for a falling sigmoid.
        slope: f64,
    },
    /// `|s(rising, left) - s(falling, right)|` of two sigmoids.
    SigmoidDifference {
        /// Inflection of the first sigmoid.
        left: f64,
        /// Slope of the first sigmoid.
        rising: f64,
        /// Slope of the second sigmoid.
        falling: f64,
        /// Inflection of the second sigmoid.
        right: f64,
    },
    /// `s(rising, left) * s(falling, right)` of two sigmoids.
    SigmoidProduct {
        /// Inflection of the first sigmoid.
        left: f64,
        /// Slope of the first sigmoid.
        rising: f64,
        /// Slope of the second sigmoid.
        falling: f64,
        /// Inflection of the second sigmoid.
        right: f64,
    },
    /// `exp(-|10 / width (x - center)|)`.
    Spike {
        /// Centre.
        center: f64,
        /// Width.
        width: f64,
    },
    /// Trapezoid with vertices `a <= b <= c <= d`; infinite `a`/`d` make shoulders.
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Left shoulder.
        b: f64,
        /// Right shoulder.
        c: f64,
        /// Right foot.
        d: f64,
    },
    /// Triangle with vertices `a <= b <= c`; infinite `a`/`c` make shoulders.
    Triangle {
        /// Left foot.
        a: f64,
        /// Peak.
        b: f64,
        /// Right foot.
        c: f64,
    },
    /// Smooth fall from 1 at `start` to 0 at `end` (mirror of [`Term::SShape`]).
    ZShape {
        /// Where the fall starts.
        start: f64,
        /// Where it ends.
        end: f64,
    },
    /// pyfuzzylite 8's `Arc`: a quarter circle of radius `r = end - start` centred on
    /// `end`, `sqrt(r² - (x - end)²) / |r|` between `start` and `end`, 1 beyond `end`,
    /// 0 before `start` (compared exactly, as pyfuzzylite does); 0 everywhere when
    /// `start == end`.
    Arc {
        /// Where the membership is 0.
        start: f64,
        /// Where it reaches 1.
        end: f64,
    },
    /// pyfuzzylite 8's `SemiEllipse`: `sqrt(r² - (x - c)²) / r` on `[s, e]` (the
    /// parameters in either order, `r` half the width, `c` the middle), 0 outside; NaN at
    /// the point of a zero-width one, as pyfuzzylite's `0 / 0`.
    SemiEllipse {
        /// One end of the support.
        start: f64,
        /// The other end.
        end: f64,
    },
    /// jFuzzyLogic's `gauss2`: left Gaussian below `mean1`, right Gaussian above `mean2`,
    /// 1 between. Differs from `GaussianProduct` when `mean1 > mean2`.
    Gauss2 {
        /// Mean of the left half.
        mean1: f64,
        /// Standard deviation of the left half.
        std_dev1: f64,
        /// Mean of the right half.
        mean2: f64,
        /// Standard deviation of the right half.
        std_dev2: f64,
    },
    /// jFuzzyLogic's `DSIGM`: `max(0, s(gain1, center1) - s(gain2, center2))`, as its
    /// `MembershipFunctionDifferenceSigmoidal` computes it: clamped at 0 where the second
    /// sigmoid is the higher, where fuzzylite's `SigmoidDifference` takes `|s1 - s2|`.
    DifferenceSigmoidal {
        /// Slope of the first sigmoid.
        gain1: f64,
        /// Inflection of the first sigmoid.
        center1: f64,
        /// Slope of the second sigmoid.
        gain2: f64,
        /// Inflection of the second sigmoid.
        center2: f64,
    },
    /// IEC/jFuzzyLogic singletons: `y_i` exactly at `x_i`, 0 elsewhere. Sampling
    /// defuzzifiers see them as 0 almost everywhere; use a weighted defuzzifier.
    Singletons {
        /// `(x, y)` pairs.
        points: Vec<(f64, f64)>,
    },
}

impl Term {
    /// fuzzylite's name for the term type (jFuzzyLogic's for the jFuzzyLogic-only ones).
    pub fn kind_name(&self) -> &'static str {
        match self {
            Term::Bell { .. } => "Bell",
            Term::Binary { .. } => "Binary",
            Term::Concave { .. } => "Concave",
            Term::Constant { .. } => "Constant",
            Term::Cosine { .. } => "Cosine",
            Term::Discrete { .. } => "Discrete",
            Term::Function { .. } => "Function",
            Term::Gaussian { .. } => "Gaussian",
            Term::GaussianProduct { .. } => "GaussianProduct",
            Term::Linear { .. } => "Linear",
            Term::PiShape { .. } => "PiShape",
            Term::Ramp { .. } => "Ramp",
            Term::Rectangle { .. } => "Rectangle",
            Term::SShape { .. } => "SShape",
            Term::Sigmoid { .. } => "Sigmoid",
            Term::SigmoidDifference { .. } => "SigmoidDifference",
            Term::SigmoidProduct { .. } => "SigmoidProduct",
            Term::Spike { .. } => "Spike",
            Term::Trapezoid { .. } => "Trapezoid",
            Term::Triangle { .. } => "Triangle",
            Term::ZShape { .. } => "ZShape",
            Term::Arc { .. } => "Arc",
            Term::SemiEllipse { .. } => "SemiEllipse",
            Term::Gauss2 { .. } => "gauss2",
            Term::DifferenceSigmoidal { .. } => "dsigm",
            Term::Singletons { .. } => "singletons",
        }
    }

    /// Whether fuzzylite multiplies this shape by the term's height. Takagi-Sugeno
    /// consequents (`Constant`, `Linear`, `Function`) are values, not degrees, and are not.
    pub fn uses_height(&self) -> bool {
        !matches!(
            self,
            Term::Constant { .. } | Term::Linear { .. } | Term::Function { .. }
        )
    }

    /// Whether the membership is piecewise linear in `x` (a polyline, possibly with
    /// jumps), so that the exact analytic centroid applies.
    pub fn is_piecewise_linear(&self) -> bool {
        matches!(
            self,
            Term::Triangle { .. }
                | Term::Trapezoid { .. }
                | Term::Rectangle { .. }
                | Term::Ramp { .. }
                | Term::Discrete { .. }
        )
    }

    /// Whether fuzzylite treats the shape as monotonic, so that Tsukamoto inference may
    /// invert it.
    pub fn is_monotonic(&self) -> bool {
        matches!(
            self,
            Term::Arc { .. }
                | Term::Concave { .. }
                | Term::Ramp { .. }
                | Term::Sigmoid { .. }
                | Term::SShape { .. }
                | Term::ZShape { .. }
        )
    }

    /// The membership degree at `x`, at unit height.
    pub fn membership(&self, x: f64, ctx: TermContext<'_>) -> f64 {
        match self {
            Term::Constant { value } => return *value,
            Term::Linear { coefficients } => return shape::linear(coefficients, ctx.inputs),
            Term::Function { expr } => return expr.eval(x, ctx.inputs, ctx.outputs),
            _ => {}
        }
        if x.is_nan() {
            return f64::NAN;
        }
        match *self {
            Term::Bell {
                center,
                width,
                slope,
            } => shape::bell(center, width, slope, x),
            Term::Binary { start, direction } => shape::binary(start, direction, x),
            Term::Concave { inflection, end } => shape::concave(inflection, end, x),
            Term::Cosine { center, width } => shape::cosine(center, width, x),
            Term::Discrete { ref points } => shape::discrete(points, x),
            Term::Gaussian { mean, std_dev } => shape::gaussian(x, mean, std_dev),
            Term::GaussianProduct {
                mean_a,
                std_dev_a,
                mean_b,
                std_dev_b,
            } => shape::gaussian_product(mean_a, std_dev_a, mean_b, std_dev_b, x),
            Term::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => shape::pi_shape(bottom_left, top_left, top_right, bottom_right, x),
            Term::Ramp { start, end } => shape::ramp(start, end, x),
            Term::Rectangle { start, end } => shape::rectangle(start, end, x),
            Term::SShape { start, end } => shape::s_shape(start, end, x),
            Term::Sigmoid { inflection, slope } => shape::sigmoid(x, slope, inflection),
            Term::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            } => (shape::sigmoid(x, rising, left) - shape::sigmoid(x, falling, right)).abs(),
            Term::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => shape::sigmoid_product(left, rising, falling, right, x),
            Term::Spike { center, width } => shape::spike(center, width, x),
            Term::Trapezoid { a, b, c, d } => trapezoid(a, b, c, d, x),
            Term::Triangle { a, b, c } => triangle(a, b, c, x),
            Term::ZShape { start, end } => shape::z_shape(start, end, x),
            Term::Arc { start, end } => shape::arc(start, end, x),
            Term::SemiEllipse { start, end } => shape::semi_ellipse(start, end, x),
            Term::Gauss2 {
                mean1,
                std_dev1,
                mean2,
                std_dev2,
            } => shape::gauss2(mean1, std_dev1, mean2, std_dev2, x),
            Term::DifferenceSigmoidal {
                gain1,
                center1,
                gain2,
                center2,
            } => shape::difference_sigmoidal(gain1, center1, gain2, center2, x),
            Term::Singletons { ref points } => shape::singletons(points, x),
            Term::Constant { .. } | Term::Linear { .. } | Term::Function { .. } => {
                unreachable!("handled above")
            }
        }
    }

    /// An interval outside which the membership is exactly 0, if the shape has one.
    /// It is conservative (widened by fuzzylite's tolerance), so that skipping samples
    /// outside it changes no sum.
    pub fn support(&self) -> Option<(f64, f64)> {
        let widen = |lo: f64, hi: f64| Some((lo - 4.0 * op::MACHEPS, hi + 4.0 * op::MACHEPS));
        match *self {
            Term::Triangle { a, c, .. } => widen(a, c),
            Term::Trapezoid { a, d, .. } => widen(a, d),
            Term::Rectangle { start, end } => widen(start, end),
            Term::Cosine { center, width } => {
                widen(center - 0.5 * width.abs(), center + 0.5 * width.abs())
            }
            Term::SemiEllipse { start, end } => widen(start.min(end), start.max(end)),
            Term::Discrete { ref points } => {
                let (first, last) = (points.first()?, points.last()?);
                (first.1 == 0.0 && last.1 == 0.0)
                    .then_some(())
                    .and_then(|_| widen(first.0, last.0))
            }
            _ => None,
        }
    }
}

/// How far past a vertex `v` fuzzylite's 1e-6 edge tolerance (and the rounding of `x - v`)
/// can still change a triangle's or trapezoid's branch: [`NamedTerm::zero_outside`]
/// widens by it, and the per-cell plan cuts its cells there (`cells/piece.rs`).
pub(crate) fn edge_margin(v: f64) -> f64 {
    1e-5 + 1e-12 * v.abs()
}

/// A term as declared in a variable: its name, shape and fuzzylite's height factor.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedTerm {
    /// The term's name, for messages and exports.
    pub name: String,
    /// The shape.
    pub term: Term,
    /// fuzzylite's height: the shape's degrees are multiplied by it (1 by default; ignored
    /// by `Constant`, `Linear` and `Function`, as in fuzzylite).
    pub height: f64,
    /// The parameters that take an input variable's current value at every evaluation
    /// (jFuzzyLogic's on-line parameters; empty for a constant term, as almost all are).
    /// Only input terms have them: output terms are tabulated once.
    pub variable_parameters: Vec<VariableParameter>,
}

impl NamedTerm {
    /// A term of height 1.
    pub fn new(name: impl Into<String>, term: Term) -> Self {
        NamedTerm {
            name: name.into(),
            term,
            height: 1.0,
            variable_parameters: Vec::new(),
        }
    }

    /// An interval `(lo, hi)` outside which the membership is exactly `+0.0` for every
    /// non-NaN `x`, so that the engine's fast path may skip computing it there;
    /// `(-inf, inf)` when the shape gives no such guarantee. Triangle and trapezoid
    /// bounds are widened well past fuzzylite's 1e-6 edge tolerance (and the rounding of
    /// `x - a`), under which the formula still runs and may give a tiny non-zero value.
    pub fn zero_outside(&self) -> (f64, f64) {
        const EVERYWHERE: (f64, f64) = (f64::NEG_INFINITY, f64::INFINITY);
        // Parameters that follow inputs move the interval at every evaluation.
        if self.has_variable_parameters() || !self.height.is_finite() || self.height < 0.0 {
            return EVERYWHERE;
        }
        let margin = edge_margin;
        let widened = |a: f64, d: f64| {
            if a.is_nan() || d.is_nan() {
                EVERYWHERE
            } else {
                (a - margin(a), d + margin(d))
            }
        };
        // `Discrete` returns its end values exactly beyond its first and last points.
        let plus_zero = |y: f64| y.to_bits() == 0;
        match self.term {
            Term::Triangle { a, c, .. } => widened(a, c),
            Term::Trapezoid { a, d, .. } => widened(a, d),
            // pyfuzzylite compares exactly: 0 strictly outside the sorted ends.
            Term::SemiEllipse { start, end } if !start.is_nan() && !end.is_nan() => {
                (start.min(end), start.max(end))
            }
            // 0 before `start` (on the side away from `end`) only.
            Term::Arc { start, end } if start < end => (start, f64::INFINITY),
            Term::Arc { start, end } if start > end => (f64::NEG_INFINITY, start),
            Term::Discrete { ref points } => match (points.first(), points.last()) {
                (Some(first), Some(last)) if !first.0.is_nan() && !last.0.is_nan() => (
                    if plus_zero(first.1) {
                        first.0
                    } else {
                        f64::NEG_INFINITY
                    },
                    if plus_zero(last.1) {
                        last.0
                    } else {
                        f64::INFINITY
                    },
                ),
                _ => EVERYWHERE,
            },
            _ => EVERYWHERE,
        }
    }

    /// The membership degree at `x`, height included.
    #[inline]
    pub fn membership(&self, x: f64, ctx: TermContext<'_>) -> f64 {
        // The commonest shape first, inlined (the same formula as through
        // `Term::membership`, whose dispatch costs as much as the triangle itself).
        if let Term::Triangle { a, b, c } = self.term {
            return self.height * triangle(a, b, c, x);
        }
        let mu = self.term.membership(x, ctx);
        if self.term.uses_height() {
            self.height * mu
        } else {
            mu
        }
    }

    /// pyfuzzylite 8's Tsukamoto inversion (`Term.tsukamoto` in its term.py): the `x` at
    /// which this monotonic term, height included, reaches `y`. Its formulas differ from
    /// fuzzylite 6's ([`NamedTerm::tsukamoto`]): they divide by the height, `Concave`
    /// divides by the degree, and `SShape`/`ZShape` pick their branch by `y ≤ h/2`.
    /// pyfuzzylite raises for a term that is not monotonic; here that is NaN.
    pub fn tsukamoto_fuzzylite8(&self, y: f64) -> f64 {
        let h = self.height;
        match self.term {
            Term::Arc { .. } => self.tsukamoto(y, f64::NAN, f64::NAN, TermContext::EMPTY),
            Term::Concave { inflection, end } => {
                h * (inflection - end) / y + 2.0 * end - inflection
            }
            Term::Ramp { start, end } => start + (end - start) * y / h,
            Term::Sigmoid { inflection, slope } => inflection + (h / y - 1.0).ln() / -slope,
            Term::SShape { start, end } => {
                if y <= h / 2.0 {
                    start + (end - start) * (y / (2.0 * h)).sqrt()
                } else {
                    end - (end - start) * ((h - y) / (2.0 * h)).sqrt()
                }
            }
            Term::ZShape { start, end } => {
                if y <= h / 2.0 {
                    end - (end - start) * (y / (2.0 * h)).sqrt()
                } else {
                    start + (end - start) * ((h - y) / (2.0 * h)).sqrt()
                }
            }
            _ => f64::NAN,
        }
    }

    /// fuzzylite 6.0's Tsukamoto inversion: the `x` at which this (monotonic) term reaches
    /// `degree`. Non-monotonic terms fall back to `membership(degree)`, as in fuzzylite.
    pub fn tsukamoto(&self, degree: f64, minimum: f64, maximum: f64, ctx: TermContext<'_>) -> f64 {
        let w = degree;
        match self.term {
            Term::Concave { inflection, end } => {
                // fuzzylite 6.0 divides by membership(degree), not by the degree.
                (inflection - end) / self.membership(w, ctx) + 2.0 * end - inflection
            }
            Term::Ramp { start, end } => op::scale(w, 0.0, 1.0, start, end),
            Term::Sigmoid { inflection, slope } => {
                if op::is_eq(w, 1.0) {
                    if op::is_ge(slope, 0.0) {
                        maximum
                    } else {
                        minimum
                    }
                } else if op::is_eq(w, 0.0) {
                    if op::is_ge(slope, 0.0) {
                        minimum
                    } else {
                        maximum
                    }
                } else {
                    inflection + ((1.0 / w - 1.0).ln() / -slope)
                }
            }
            Term::SShape { start, end } => {
                let d = end - start;
                let a = start + (0.5 * w * d * d).sqrt();
                let b = end + (-0.5 * (w - 1.0) * d * d).sqrt();
                if (w - self.membership(a, ctx)).abs() < (w - self.membership(b, ctx)).abs() {
                    a
                } else {
                    b
                }
            }
            Term::ZShape { start, end } => {
                let d = end - start;
                let a = start + (-0.5 * (w - 1.0) * d * d).sqrt();
                let b = end + (0.5 * w * d * d).sqrt();
                if (w - self.membership(a, ctx)).abs() < (w - self.membership(b, ctx)).abs() {
                    a
                } else {
                    b
                }
            }
            Term::Arc { start, end } => {
                // pyfuzzylite 8's `Arc::tsukamoto` (fuzzylite 6 has no Arc): the abscissa
                // `c ± sqrt(r² - (w r / h)²)` on the arc, toward `start`.
                let r = end - start;
                let c = start + r;
                let sign = if start < end { -1.0 } else { 1.0 };
                let scaled = w * r / self.height;
                c + sign * (r * r - scaled * scaled).sqrt()
            }
            _ => self.membership(w, ctx),
        }
    }
}
