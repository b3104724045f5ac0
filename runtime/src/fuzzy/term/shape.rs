//! The shapes' formulas at unit height, one function per shape, each with its engine's
//! operations in its order and its edge cases (the module documentation of
//! [`super`] says which engine each follows). [`super::Term::membership`] dispatches
//! here after it has mapped a NaN argument to NaN, so these see a NaN only where they
//! say so.

use crate::fuzzy::op;

/// fuzzylite's `Sigmoid::membership` at unit height.
#[inline]
pub(super) fn sigmoid(x: f64, slope: f64, inflection: f64) -> f64 {
    1.0 / (1.0 + (-slope * (x - inflection)).exp())
}

/// `exp(-(x - mean)² / 2sd²)`. A zero `sd` is the limit of narrowing Gaussians, a spike:
/// 1 at the mean and 0 elsewhere, as a triangle `m m m` (the formula alone gives `0/0`
/// at the mean, which would leave the term unable to fire at all).
#[inline]
pub(super) fn gaussian(x: f64, mean: f64, sd: f64) -> f64 {
    if sd == 0.0 && !x.is_nan() {
        return if x == mean { 1.0 } else { 0.0 };
    }
    ((-(x - mean) * (x - mean)) / (2.0 * sd * sd)).exp()
}

/// fuzzylite's `Bell::membership` at unit height.
#[inline]
pub(super) fn bell(center: f64, width: f64, slope: f64, x: f64) -> f64 {
    1.0 / (1.0 + ((x - center) / width).abs().powf(2.0 * slope))
}

/// fuzzylite's `Binary::membership` at unit height: 1 from `start` on towards
/// `direction`, 0 elsewhere (and 0 for `direction == start`).
#[inline]
pub(super) fn binary(start: f64, direction: f64, x: f64) -> f64 {
    if (direction > start && op::is_ge(x, start)) || (direction < start && op::is_le(x, start)) {
        1.0
    } else {
        0.0
    }
}

/// fuzzylite's `Concave::membership` at unit height: rising to 1 at `end` when
/// `inflection <= end`, falling from 1 at `end` otherwise.
#[inline]
pub(super) fn concave(inflection: f64, end: f64, x: f64) -> f64 {
    if op::is_le(inflection, end) {
        if op::is_lt(x, end) {
            return (end - inflection) / (2.0 * end - inflection - x);
        }
    } else if op::is_gt(x, end) {
        return (inflection - end) / (inflection - 2.0 * end + x);
    }
    1.0
}

/// fuzzylite's `Cosine::membership` at unit height: one raised cosine period of
/// `width` around `center` (fuzzylite's `pi` is `4 atan(1)`).
#[inline]
pub(super) fn cosine(center: f64, width: f64, x: f64) -> f64 {
    if op::is_lt(x, center - 0.5 * width) || op::is_gt(x, center + 0.5 * width) {
        0.0
    } else {
        let pi = 4.0 * 1.0f64.atan();
        0.5 * (1.0 + (2.0 / width * pi * (x - center)).cos())
    }
}

/// fuzzylite's `GaussianProduct::membership` at unit height: the left Gaussian below
/// `mean_a`, the right one above `mean_b`, their product (1 between the means).
#[inline]
pub(super) fn gaussian_product(
    mean_a: f64,
    std_dev_a: f64,
    mean_b: f64,
    std_dev_b: f64,
    x: f64,
) -> f64 {
    let a = if op::is_lt(x, mean_a) {
        gaussian(x, mean_a, std_dev_a)
    } else {
        1.0
    };
    let b = if op::is_gt(x, mean_b) {
        gaussian(x, mean_b, std_dev_b)
    } else {
        1.0
    };
    a * b
}

/// fuzzylite's `PiShape::membership` at unit height: an S-shape up from `bottom_left`
/// to `top_left` times a Z-shape down from `top_right` to `bottom_right`.
#[inline]
pub(super) fn pi_shape(
    bottom_left: f64,
    top_left: f64,
    top_right: f64,
    bottom_right: f64,
    x: f64,
) -> f64 {
    let s = if op::is_le(x, bottom_left) {
        0.0
    } else if op::is_le(x, 0.5 * (bottom_left + top_left)) {
        2.0 * ((x - bottom_left) / (top_left - bottom_left)).powi(2)
    } else if op::is_lt(x, top_left) {
        1.0 - 2.0 * ((x - top_left) / (top_left - bottom_left)).powi(2)
    } else {
        1.0
    };
    let z = if op::is_le(x, top_right) {
        1.0
    } else if op::is_le(x, 0.5 * (top_right + bottom_right)) {
        1.0 - 2.0 * ((x - top_right) / (bottom_right - top_right)).powi(2)
    } else if op::is_lt(x, bottom_right) {
        2.0 * ((x - bottom_right) / (bottom_right - top_right)).powi(2)
    } else {
        0.0
    };
    s * z
}

/// fuzzylite's `Ramp::membership` at unit height: 0 at `start`, 1 at `end`, rising or
/// falling as `end` lies above or below `start` (0 everywhere when they are equal).
#[inline]
pub(super) fn ramp(start: f64, end: f64, x: f64) -> f64 {
    if op::is_eq(start, end) {
        0.0
    } else if op::is_lt(start, end) {
        if op::is_le(x, start) {
            0.0
        } else if op::is_ge(x, end) {
            1.0
        } else {
            (x - start) / (end - start)
        }
    } else if op::is_ge(x, start) {
        0.0
    } else if op::is_le(x, end) {
        1.0
    } else {
        (start - x) / (start - end)
    }
}

/// fuzzylite's `Rectangle::membership` at unit height: 1 on the closed interval.
#[inline]
pub(super) fn rectangle(start: f64, end: f64, x: f64) -> f64 {
    if op::is_ge(x, start) && op::is_le(x, end) {
        1.0
    } else {
        0.0
    }
}

/// fuzzylite's `SShape::membership` at unit height: two parabolas from 0 at `start` to
/// 1 at `end`, meeting at the midpoint.
#[inline]
pub(super) fn s_shape(start: f64, end: f64, x: f64) -> f64 {
    if op::is_le(x, start) {
        0.0
    } else if op::is_le(x, 0.5 * (start + end)) {
        2.0 * ((x - start) / (end - start)).powi(2)
    } else if op::is_lt(x, end) {
        1.0 - 2.0 * ((x - end) / (end - start)).powi(2)
    } else {
        1.0
    }
}

/// fuzzylite's `ZShape::membership` at unit height: the mirror of [`s_shape`], from 1 at
/// `start` to 0 at `end`.
#[inline]
pub(super) fn z_shape(start: f64, end: f64, x: f64) -> f64 {
    if op::is_le(x, start) {
        1.0
    } else if op::is_le(x, 0.5 * (start + end)) {
        1.0 - 2.0 * ((x - start) / (end - start)).powi(2)
    } else if op::is_lt(x, end) {
        2.0 * ((x - end) / (end - start)).powi(2)
    } else {
        0.0
    }
}

/// fuzzylite's `SigmoidProduct::membership` at unit height, in its order: both
/// denominators first, then one division.
#[inline]
pub(super) fn sigmoid_product(left: f64, rising: f64, falling: f64, right: f64, x: f64) -> f64 {
    let a = 1.0 + (-rising * (x - left)).exp();
    let b = 1.0 + (-falling * (x - right)).exp();
    1.0 / (a * b)
}

/// fuzzylite's `Spike::membership` at unit height: `exp(-|10 (x - center) / width|)`.
#[inline]
pub(super) fn spike(center: f64, width: f64, x: f64) -> f64 {
    (-(10.0 / width * (x - center)).abs()).exp()
}

/// jFuzzyLogic's `gauss2`: the left Gaussian below `mean1`, the right one above `mean2`,
/// 1 between (unlike [`gaussian_product`] when `mean1 > mean2`).
#[inline]
pub(super) fn gauss2(mean1: f64, std_dev1: f64, mean2: f64, std_dev2: f64, x: f64) -> f64 {
    if x < mean1 {
        gaussian(x, mean1, std_dev1)
    } else if x > mean2 {
        gaussian(x, mean2, std_dev2)
    } else {
        1.0
    }
}

/// jFuzzyLogic's `dsigm`: the difference of two sigmoids clamped at 0, where
/// fuzzylite's `SigmoidDifference` takes its absolute value.
#[inline]
pub(super) fn difference_sigmoidal(
    gain1: f64,
    center1: f64,
    gain2: f64,
    center2: f64,
    x: f64,
) -> f64 {
    // Not `f64::max`, which turns a NaN into 0; Java's `Math.max` keeps NaN.
    let difference = sigmoid(x, gain1, center1) - sigmoid(x, gain2, center2);
    if difference < 0.0 { 0.0 } else { difference }
}

/// IEC/jFuzzyLogic singletons: the first point's `y` exactly at its `x`, 0 elsewhere.
#[inline]
pub(super) fn singletons(points: &[(f64, f64)], x: f64) -> f64 {
    points
        .iter()
        .find(|(px, _)| *px == x)
        .map_or(0.0, |(_, py)| *py)
}

/// pyfuzzylite 8's `Arc::membership` at unit height, with its operations in its order:
/// `r = e - s`, `c = s + r`, the root on the closed arc, 1 past `end`, else 0.
#[inline]
pub(super) fn arc(start: f64, end: f64, x: f64) -> f64 {
    let r = end - start;
    let c = start + r;
    let (left, right) = (start > end, start < end);
    if (left && c <= x && x <= start) || (right && start <= x && x <= c) {
        (r * r - (x - c) * (x - c)).sqrt() / r.abs()
    } else if (left && x < end) || (right && x > end) {
        1.0
    } else {
        0.0
    }
}

/// pyfuzzylite 8's `SemiEllipse::membership` at unit height: `r = (e - s) / 2`,
/// `c = s + r` over the sorted ends.
#[inline]
pub(super) fn semi_ellipse(start: f64, end: f64, x: f64) -> f64 {
    // Python's min and max: the first argument when they compare equal (or either is NaN).
    let (s, e) = if end < start {
        (end, start)
    } else {
        (start, end)
    };
    let r = (e - s) / 2.0;
    let c = s + r;
    if x >= s && x <= e {
        (r * r - (x - c) * (x - c)).sqrt() / r
    } else {
        0.0
    }
}

/// fuzzylite's `Triangle::membership` at unit height.
#[inline]
pub fn triangle(a: f64, b: f64, c: f64, x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if op::is_lt(x, a) || op::is_gt(x, c) {
        return 0.0;
    }
    if op::is_eq(x, b) {
        return 1.0;
    }
    if op::is_lt(x, b) {
        if a == f64::NEG_INFINITY {
            return 1.0;
        }
        return (x - a) / (b - a);
    }
    if c == f64::INFINITY {
        return 1.0;
    }
    (c - x) / (c - b)
}

/// fuzzylite's `Trapezoid::membership` at unit height.
#[inline]
pub fn trapezoid(a: f64, b: f64, c: f64, d: f64, x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if op::is_lt(x, a) || op::is_gt(x, d) {
        return 0.0;
    }
    if op::is_lt(x, b) {
        if a == f64::NEG_INFINITY {
            return 1.0;
        }
        return op::min(1.0, (x - a) / (b - a));
    }
    if op::is_le(x, c) {
        return 1.0;
    }
    if op::is_lt(x, d) {
        if d == f64::INFINITY {
            return 1.0;
        }
        return (d - x) / (d - c);
    }
    if d == f64::INFINITY {
        return 1.0;
    }
    0.0
}

#[inline]
pub(super) fn discrete(points: &[(f64, f64)], x: f64) -> f64 {
    let (Some(first), Some(last)) = (points.first(), points.last()) else {
        return f64::NAN;
    };
    if op::is_le(x, first.0) {
        return first.1;
    }
    if op::is_ge(x, last.0) {
        return last.1;
    }
    if points.len() == 2 {
        // Strictly between the two points: both searches below would give 1.
        return op::scale(x, first.0, last.0, first.1, last.1);
    }
    // First point with px >= x (std::lower_bound), then first with px > x.
    let lower = points.partition_point(|p| p.0 < x);
    if op::is_eq(x, points[lower].0) {
        return points[lower].1;
    }
    let upper = points.partition_point(|p| p.0 <= x);
    let (lo, hi) = (points[lower - 1], points[upper]);
    op::scale(x, lo.0, hi.0, lo.1, hi.1)
}

#[inline]
pub(super) fn linear(coefficients: &[f64], inputs: &[f64]) -> f64 {
    let mut result = 0.0;
    for (c, v) in coefficients.iter().zip(inputs) {
        result += c * v;
    }
    if coefficients.len() > inputs.len() {
        result += coefficients[coefficients.len() - 1];
    }
    result
}
