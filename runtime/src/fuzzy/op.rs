//! fuzzylite's numeric comparisons: equality within `MACHEPS`, NaN-skipping min/max.
//!
//! fuzzylite compares floating-point values with a tolerance of 1e-6 almost everywhere
//! (term edges, rule firing, maxima in defuzzifiers). Reproducing its outputs digit for
//! digit needs the same comparisons, so they live here in one place.

/// fuzzylite's default tolerance under which two values count as equal.
pub const MACHEPS: f64 = 1e-6;

/// `a == b` within [`MACHEPS`]; two NaNs are equal.
#[inline]
pub fn is_eq(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() < MACHEPS || (a.is_nan() && b.is_nan())
}

/// `a < b` and not [`is_eq`].
#[inline]
pub fn is_lt(a: f64, b: f64) -> bool {
    !is_eq(a, b) && a < b
}

/// `a <= b` or [`is_eq`].
#[inline]
pub fn is_le(a: f64, b: f64) -> bool {
    is_eq(a, b) || a < b
}

/// `a > b` and not [`is_eq`].
#[inline]
pub fn is_gt(a: f64, b: f64) -> bool {
    !is_eq(a, b) && a > b
}

/// `a >= b` or [`is_eq`].
#[inline]
pub fn is_ge(a: f64, b: f64) -> bool {
    is_eq(a, b) || a > b
}

/// The smaller of two values, ignoring a NaN operand (fuzzylite's `Op::min`).
#[inline]
pub fn min(a: f64, b: f64) -> f64 {
    if a.is_nan() {
        b
    } else if b.is_nan() || a < b {
        a
    } else {
        b
    }
}

/// The larger of two values, ignoring a NaN operand (fuzzylite's `Op::max`).
#[inline]
pub fn max(a: f64, b: f64) -> f64 {
    if a.is_nan() {
        b
    } else if b.is_nan() || a > b {
        a
    } else {
        b
    }
}

/// `x` clamped to `[lo, hi]`; NaN stays NaN (fuzzylite's `Op::bound`).
#[inline]
pub fn bound(x: f64, lo: f64, hi: f64) -> f64 {
    if x > hi {
        hi
    } else if x < lo {
        lo
    } else {
        x
    }
}

/// Linear interpolation of `x` from `[from_lo, from_hi]` onto `[to_lo, to_hi]`
/// (fuzzylite's `Op::scale`, same operation order).
#[inline]
pub fn scale(x: f64, from_lo: f64, from_hi: f64, to_lo: f64, to_hi: f64) -> f64 {
    (to_hi - to_lo) / (from_hi - from_lo) * (x - from_lo) + to_lo
}
