// The run-time helpers of generated fixed-point code: every value is an `i32` in Q16.16
// (`ONE` = 1.0), products and sums widen to `i64`.
//
// This file is both compiled into the compiler (as the in-process model that measures the
// stated error bound) and copied verbatim into every generated module, so the model and
// the firmware run the same integer operations. Integer arithmetic is exact, so the model
// and the firmware agree bit for bit. Divisions go through `div_round`, which returns 0
// instead of dividing by zero; shifts are by constants; products of two Q16.16 values
// are formed in `i64` and saturated back, so no operation can panic or overflow.

/// 1.0 in Q16.16.
pub const ONE: i32 = 1 << 16;

/// `n / d` rounded to the nearest integer (ties away from zero), saturated to `i32`; 0
/// when `d` is 0.
#[inline(always)]
pub fn div_round(n: i64, d: i64) -> i32 {
    let half = d / 2;
    let biased = if (n < 0) == (d < 0) {
        n.saturating_add(half)
    } else {
        n.saturating_sub(half)
    };
    match biased.checked_div(d) {
        Some(q) => sat(q),
        None => 0,
    }
}

/// An `i64` saturated into `i32`.
#[inline(always)]
pub fn sat(v: i64) -> i32 {
    if v > i32::MAX as i64 {
        i32::MAX
    } else if v < i32::MIN as i64 {
        i32::MIN
    } else {
        v as i32
    }
}

/// The product of two Q16.16 values, rounded to nearest and saturated.
#[inline(always)]
pub fn t_prod(a: i32, b: i32) -> i32 {
    sat((a as i64 * b as i64 + (1 << 15)) >> 16)
}

/// The minimum t-norm.
#[inline(always)]
pub fn t_min(a: i32, b: i32) -> i32 {
    if a < b { a } else { b }
}

/// The maximum s-norm.
#[inline(always)]
pub fn s_max(a: i32, b: i32) -> i32 {
    if a > b { a } else { b }
}

/// The algebraic sum s-norm `a + b - a b`.
#[inline(always)]
pub fn s_asum(a: i32, b: i32) -> i32 {
    sat(a as i64 + b as i64 - t_prod(a, b) as i64)
}

/// The `not` hedge and negation `1 - x`.
#[inline(always)]
pub fn h_not(x: i32) -> i32 {
    sat(ONE as i64 - x as i64)
}

/// The `very` hedge `x²`.
#[inline(always)]
pub fn h_very(x: i32) -> i32 {
    t_prod(x, x)
}

/// Whether a rule with activation degree `d` fires, under either firing test: the least
/// positive Q16.16 degree, 2^-16 (about 1.5e-5), is beyond fuzzylite 6's 1e-6 tolerance,
/// so `d > 0` on the integer is both the tolerant test (`GENERAL`) and the exact one
/// (`GENERAL_EXACT`, pyfuzzylite 8's `General`): one definition for both.
#[inline(always)]
pub fn fires(d: i32) -> bool {
    d > 0
}

/// `x` clamped to `[lo, hi]`.
#[inline(always)]
pub fn bound(x: i32, lo: i32, hi: i32) -> i32 {
    if x > hi {
        hi
    } else if x < lo {
        lo
    } else {
        x
    }
}

/// Linear interpolation of `x` from `[fa, fb]` onto `[ta, tb]`, rounded (`ta` when the
/// source interval is empty).
#[inline(always)]
pub fn scale(x: i32, fa: i32, fb: i32, ta: i32, tb: i32) -> i32 {
    let n = (tb as i64 - ta as i64).saturating_mul(x as i64 - fa as i64);
    sat(ta as i64 + div_round(n, fb as i64 - fa as i64) as i64)
}

/// Triangle `a b c` (shoulders are written as `Discrete` point lists, or with `a == b`).
#[inline(always)]
pub fn triangle(x: i32, a: i32, b: i32, c: i32) -> i32 {
    if x < a || x > c {
        0
    } else if x == b {
        ONE
    } else if x < b {
        scale(x, a, b, 0, ONE)
    } else {
        scale(x, b, c, ONE, 0)
    }
}

/// Trapezoid `a b c d`.
#[inline(always)]
pub fn trapezoid(x: i32, a: i32, b: i32, c: i32, d: i32) -> i32 {
    if x < a || x > d {
        0
    } else if x < b {
        scale(x, a, b, 0, ONE)
    } else if x <= c {
        ONE
    } else if x < d {
        scale(x, c, d, ONE, 0)
    } else {
        0
    }
}

/// Rectangle: 1 on `[start, end]`, else 0.
#[inline(always)]
pub fn rectangle(x: i32, start: i32, end: i32) -> i32 {
    if x >= start && x <= end { ONE } else { 0 }
}

/// Ramp from 0 at `start` to 1 at `end` (falling when `end < start`).
#[inline(always)]
pub fn ramp(x: i32, start: i32, end: i32) -> i32 {
    if start == end {
        0
    } else if start < end {
        if x <= start {
            0
        } else if x >= end {
            ONE
        } else {
            scale(x, start, end, 0, ONE)
        }
    } else if x >= start {
        0
    } else if x <= end {
        ONE
    } else {
        scale(x, end, start, ONE, 0)
    }
}

/// A point list, interpolated linearly and constant beyond its ends.
#[inline(always)]
pub fn discrete(x: i32, points: &[(i32, i32)]) -> i32 {
    let (Some(&first), Some(&last)) = (points.first(), points.last()) else {
        return 0;
    };
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    let mut previous = first;
    for &p in points {
        if p.0 >= x {
            if p.0 == x {
                return p.1;
            }
            return scale(x, previous.0, p.0, previous.1, p.1);
        }
        previous = p;
    }
    last.1
}

/// `y[i] = max(y[i], min(mu[i], w))` over a term's non-zero samples.
#[inline(always)]
pub fn imply_min(y: &mut [i32], mu: &[i32], w: i32) {
    for (yi, &m) in y.iter_mut().zip(mu) {
        *yi = s_max(*yi, t_min(m, w));
    }
}

/// `y[i] = max(y[i], mu[i] w)` over a term's non-zero samples.
#[inline(always)]
pub fn imply_prod(y: &mut [i32], mu: &[i32], w: i32) {
    for (yi, &m) in y.iter_mut().zip(mu) {
        *yi = s_max(*yi, t_prod(m, w));
    }
}

/// The sampled centre of gravity over samples `lo..hi`, rounded; `fallback` for zero
/// area.
#[inline(always)]
pub fn centroid(y: &[i32], x: &[i32], lo: usize, hi: usize, fallback: i32) -> i32 {
    let (mut moment, mut area) = (0i64, 0i64);
    for (&yi, &xi) in y.iter().zip(x).take(hi).skip(lo) {
        moment = moment.saturating_add(yi as i64 * xi as i64);
        area = area.saturating_add(yi as i64);
    }
    if area == 0 {
        fallback
    } else {
        div_round(moment, area)
    }
}

/// One step of a linear Takagi-Sugeno term: `acc + c x`.
#[inline(always)]
pub fn linear(acc: i32, c: i32, x: i32) -> i32 {
    sat(acc as i64 + t_prod(c, x) as i64)
}

/// Adds a fired rule's `(degree, value)` to a weighted output's running sums
/// (`sum w z` in Q32.32, `sum w` in Q16.16).
#[inline(always)]
pub fn weigh(sums: &mut (i64, i64), w: i32, z: i32) {
    sums.0 = sums.0.saturating_add(w as i64 * z as i64);
    sums.1 = sums.1.saturating_add(w as i64);
}

/// The weighted average `sum w z / sum w`.
#[inline(always)]
pub fn weighted_average(sums: (i64, i64)) -> i32 {
    div_round(sums.0, sums.1)
}

/// The weighted sum `sum w z`.
#[inline(always)]
pub fn weighted_sum(sums: (i64, i64)) -> i32 {
    div_round(sums.0, 1 << 16)
}

/// The cell of `x` on a strictly increasing table axis and the fraction of the way
/// through it (Q16.16); `x` saturates to the axis's ends.
#[inline(always)]
pub fn cell(x: i32, axis: &[i32]) -> (usize, i32) {
    let (Some(&first), Some(&last)) = (axis.first(), axis.last()) else {
        return (0, 0);
    };
    let x = bound(x, first, last);
    let (mut k, mut lo, mut hi) = (0usize, first, last);
    for (i, (&a, &b)) in axis.iter().zip(axis.iter().skip(1)).enumerate() {
        if x >= a {
            (k, lo, hi) = (i, a, b);
        }
    }
    (
        k,
        div_round((x as i64 - lo as i64) << 16, hi as i64 - lo as i64),
    )
}

/// [`cell`] on an evenly spaced axis, found with one multiply: `scale` is the axis's
/// cells per unit of input in Q16.16, and the guess moves at most a step either way for
/// rounding, so the cell and the fraction are exactly [`cell`]'s.
#[inline(always)]
pub fn cell_uniform(x: i32, axis: &[i32], scale: i32) -> (usize, i32) {
    let (Some(&first), Some(&last)) = (axis.first(), axis.last()) else {
        return (0, 0);
    };
    let x = bound(x, first, last);
    let top = axis.len().saturating_sub(2);
    // Q16.16 times Q16.16 is cells in Q32.32; `x >= first`, so the guess is not negative.
    let guess = ((x as i64 - first as i64).saturating_mul(scale as i64) >> 32).max(0);
    let mut k = core::cmp::min(guess as usize, top);
    while k > 0 && axis.get(k).is_some_and(|&a| x < a) {
        k -= 1;
    }
    while k < top && axis.get(k + 1).is_some_and(|&a| x >= a) {
        k += 1;
    }
    let (lo, hi) = match (axis.get(k), axis.get(k + 1)) {
        (Some(&lo), Some(&hi)) => (lo, hi),
        _ => (first, last),
    };
    (
        k,
        div_round((x as i64 - lo as i64) << 16, hi as i64 - lo as i64),
    )
}

/// Multilinear interpolation of a table (row-major nodes, input 0 slowest, outputs
/// adjacent) at the given cells, added into `out` (which starts at zero).
#[inline(always)]
pub fn interpolate(values: &[i32], strides: &[usize], cells: &[(usize, i32)], out: &mut [i32]) {
    let m = out.len();
    let base = cells
        .iter()
        .zip(strides)
        .fold(0usize, |acc, (c, &s)| acc.wrapping_add(c.0.wrapping_mul(s)));
    let corners = 1usize.checked_shl(cells.len() as u32).unwrap_or(0);
    for corner in 0..corners {
        let (mut w, mut idx) = (ONE, base);
        for (k, (c, &s)) in cells.iter().zip(strides).enumerate() {
            if (corner >> k) & 1 == 1 {
                w = t_prod(w, c.1);
                idx = idx.wrapping_add(s);
            } else {
                w = t_prod(w, h_not(c.1));
            }
        }
        for (o, y) in out.iter_mut().enumerate() {
            if let Some(&v) = values.get(idx.wrapping_mul(m).wrapping_add(o)) {
                *y = sat(*y as i64 + t_prod(w, v) as i64);
            }
        }
    }
}

/// An output term of the fixed-point analytic centroid: the trapezoid `(l, 0) (b, h)
/// (c, h) (r, 0)` of an output whose terms overlap only their neighbours (a fuzzy
/// partition). Positions are in the output's position units, `u = (x - origin) 2^frac`
/// with `origin` the leftmost support start, so every position lies in `0..=U`; `h` is
/// Q16.16; `rise = (b - l) / h` and `fall = (r - c) / h` are the edges' runs per unit of
/// degree in position units. Generation chose `frac` so that the sums of [`fx_term`]
/// provably fit `i64` (the bound is stated beside the generated constants).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trap {
    /// Where the support starts.
    pub l: i64,
    /// Where the top starts.
    pub b: i64,
    /// Where the top ends.
    pub c: i64,
    /// Where the support ends.
    pub r: i64,
    /// The top's height (Q16.16).
    pub h: i32,
    /// The rising edge's run per unit of degree.
    pub rise: i64,
    /// The falling edge's run per unit of degree.
    pub fall: i64,
    /// The lens with the left neighbour, when their supports overlap.
    pub lens: Option<TrapLens>,
}

/// The lens `min` of a term and its left neighbour: the triangle `(l, 0) (x, y) (r, 0)`
/// (positions in position units, `y` in Q16.16); `fall` is the neighbour's run per unit
/// of degree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrapLens {
    /// Where it starts (the term's `l`).
    pub l: i64,
    /// The edges' crossing.
    pub x: i64,
    /// The crossing's height (Q16.16).
    pub y: i32,
    /// Where it ends (the neighbour's `r`).
    pub r: i64,
    /// The neighbour's falling edge per unit of degree.
    pub fall: i64,
}

/// How far an edge of `per` position units per unit of degree runs at degree `d`
/// (Q16.16), rounded to nearest. Both are non-negative and `d` is below the edge's
/// height, for which generation checked that `h per + 2^15` fits `i64`: nothing wraps.
#[inline(always)]
fn fx_run(d: i32, per: i64) -> i64 {
    (d as i64).wrapping_mul(per).wrapping_add(1 << 15) >> 16
}

/// Adds twice the area and six times the first moment (about the origin, in Q16.16 times
/// position units) of the trapezoid `(l, 0) (p, m) (q, m) (r, 0)`, with `0 <= l <= p <= q
/// <= r` and `0 < m <= h`. Proof that nothing wraps: the area term is at most `2 h (r -
/// l)`, the moment term at most `6 h (r - l) r` (each position is at most `r`, and the
/// bracket's three products sum to at most `6 r (r - l)`), and generation checked that
/// the sum of these over all terms and lenses of the output fits `i64`.
#[inline(always)]
fn fx_add(sums: &mut (i64, i64), l: i64, p: i64, q: i64, r: i64, m: i32) {
    use core::num::Wrapping as W;
    let (l, p, q, r, m) = (W(l), W(p), W(q), W(r), W(m as i64));
    let (du0, du1, du2) = (p - l, q - p, r - q);
    let (two, three) = (W(2i64), W(3i64));
    let area2 = m * (du0 + two * du1 + du2);
    let moment6 = m * (du0 * (l + two * p) + three * du1 * (p + q) + du2 * (two * q + r));
    sums.0 = (W(sums.0) + area2).0;
    sums.1 = (W(sums.1) + moment6).0;
}

/// Adds term `t` clipped at its degree `d` to `sums` (twice the area, six times the
/// moment), less the clipped lens it shares with the previous term (`max(A, B) = A + B -
/// min(A, B)`), and makes `d` the previous degree; called for every term in order, `d = 0`
/// for the inactive ones. The float prelude's `pairwise_term` in integers; the clipped
/// edges are clamped to the top so that rounding keeps `p <= q`. The partial sums stay
/// within the bounds [`fx_add`] states (the lenses' terms are counted there too).
#[inline(always)]
pub fn fx_term(sums: &mut (i64, i64), previous: &mut i32, d: i32, t: &Trap) {
    if d > 0 {
        if d >= t.h {
            fx_add(sums, t.l, t.b, t.c, t.r, t.h);
        } else {
            let p = core::cmp::min(t.l.wrapping_add(fx_run(d, t.rise)), t.b);
            let q = core::cmp::max(t.r.wrapping_sub(fx_run(d, t.fall)), t.c);
            fx_add(sums, t.l, p, q, t.r, d);
        }
        if let (Some(lens), true) = (t.lens, *previous > 0) {
            let m = t_min(*previous, d);
            let mut cut = (0i64, 0i64);
            if m >= lens.y {
                fx_add(&mut cut, lens.l, lens.x, lens.x, lens.r, lens.y);
            } else {
                let left = core::cmp::min(lens.l.wrapping_add(fx_run(m, t.rise)), lens.x);
                let right = core::cmp::max(lens.r.wrapping_sub(fx_run(m, lens.fall)), lens.x);
                fx_add(&mut cut, lens.l, left, right, lens.r, m);
            }
            sums.0 = sums.0.wrapping_sub(cut.0);
            sums.1 = sums.1.wrapping_sub(cut.1);
        }
    }
    *previous = d;
}

/// The centroid from [`fx_term`]'s sums in Q16.16: `origin + num moment6 / (3 area2
/// den)` with the division rounded to nearest once (`num / den = 2^(16 - frac)` turns
/// position units into Q16.16; generation checked that the divisor fits `i64`, and the
/// quotient is at most the span, which fits Q16.16, so the product does not wrap);
/// `fallback` when the area is not positive (no term fired, or rounding ate a sliver).
#[inline(always)]
pub fn fx_centroid(sums: (i64, i64), origin: i32, num: i64, den: i64, fallback: i32) -> i32 {
    if sums.0 <= 0 {
        return fallback;
    }
    let offset = div_round(sums.1, sums.0.wrapping_mul(3 * den)) as i64;
    sat((origin as i64).wrapping_add(offset.wrapping_mul(num)))
}
