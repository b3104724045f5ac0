// The run-time helpers of generated floating-point code, over the number type `F`.
//
// This file is both compiled into the compiler (as the in-process model that measures the
// stated error bound) and copied verbatim into every generated module, so the model and
// the firmware run the same operations in the same order. The formulas are the exact
// engine's (fuzzylite 6.0's, with its 1e-6 tolerance and NaN-ignoring min/max); inlined
// with constant arguments they specialise to straight-line code. Nothing here indexes,
// unwraps or divides integers, so no panic path exists.

/// fuzzylite's tolerance under which two values count as equal.
pub const MACHEPS: F = 1e-6;

/// `a == b` within [`MACHEPS`]; two NaNs are equal.
#[inline(always)]
pub fn is_eq(a: F, b: F) -> bool {
    let d = a - b;
    a == b || (if d < 0.0 { -d } else { d }) < MACHEPS || (a.is_nan() && b.is_nan())
}

/// `a < b` and not [`is_eq`].
#[inline(always)]
pub fn is_lt(a: F, b: F) -> bool {
    !is_eq(a, b) && a < b
}

/// `a <= b` or [`is_eq`].
#[inline(always)]
pub fn is_le(a: F, b: F) -> bool {
    is_eq(a, b) || a < b
}

/// `a > b` and not [`is_eq`].
#[inline(always)]
pub fn is_gt(a: F, b: F) -> bool {
    !is_eq(a, b) && a > b
}

/// `a >= b` or [`is_eq`].
#[inline(always)]
pub fn is_ge(a: F, b: F) -> bool {
    is_eq(a, b) || a > b
}

/// The smaller value, ignoring a NaN operand (the minimum t-norm).
#[inline(always)]
pub fn t_min(a: F, b: F) -> F {
    if a.is_nan() {
        b
    } else if b.is_nan() || a < b {
        a
    } else {
        b
    }
}

/// The larger value, ignoring a NaN operand (the maximum s-norm).
#[inline(always)]
pub fn s_max(a: F, b: F) -> F {
    if a.is_nan() {
        b
    } else if b.is_nan() || a > b {
        a
    } else {
        b
    }
}

/// The algebraic product t-norm (also a rule weight times its degree).
#[inline(always)]
pub fn t_prod(a: F, b: F) -> F {
    a * b
}

/// The algebraic sum s-norm `a + b - a b`.
#[inline(always)]
pub fn s_asum(a: F, b: F) -> F {
    a + b - (a * b)
}

/// The `not` hedge and negation `1 - x`.
#[inline(always)]
pub fn h_not(x: F) -> F {
    1.0 - x
}

/// The `very` hedge `x²`.
#[inline(always)]
pub fn h_very(x: F) -> F {
    x * x
}

/// Whether a rule with activation degree `d` fires (`d > 0` beyond the tolerance).
#[inline(always)]
pub fn fires(d: F) -> bool {
    is_gt(d, 0.0)
}

/// Whether a rule with activation degree `d` fires under pyfuzzylite 8's `General`
/// (`GENERAL_EXACT`): `d > 0` compared exactly, so a degree in `(0, 1e-6)` fires too.
#[inline(always)]
pub fn fires_exact(d: F) -> bool {
    d > 0.0
}

/// `x` clamped to `[lo, hi]`; NaN stays NaN.
#[inline(always)]
pub fn bound(x: F, lo: F, hi: F) -> F {
    if x > hi {
        hi
    } else if x < lo {
        lo
    } else {
        x
    }
}

/// Linear interpolation of `x` from `[fa, fb]` onto `[ta, tb]`.
#[inline(always)]
pub fn scale(x: F, fa: F, fb: F, ta: F, tb: F) -> F {
    (tb - ta) / (fb - fa) * (x - fa) + ta
}

/// Triangle `a b c`; an infinite `a` or `c` makes a shoulder.
#[inline(always)]
pub fn triangle(x: F, a: F, b: F, c: F) -> F {
    if x.is_nan() {
        return F::NAN;
    }
    if is_lt(x, a) || is_gt(x, c) {
        return 0.0;
    }
    if is_eq(x, b) {
        return 1.0;
    }
    if is_lt(x, b) {
        if a == F::NEG_INFINITY {
            return 1.0;
        }
        return (x - a) / (b - a);
    }
    if c == F::INFINITY {
        return 1.0;
    }
    (c - x) / (c - b)
}

/// Trapezoid `a b c d`; an infinite `a` or `d` makes a shoulder.
#[inline(always)]
pub fn trapezoid(x: F, a: F, b: F, c: F, d: F) -> F {
    if x.is_nan() {
        return F::NAN;
    }
    if is_lt(x, a) || is_gt(x, d) {
        return 0.0;
    }
    if is_lt(x, b) {
        if a == F::NEG_INFINITY {
            return 1.0;
        }
        return t_min(1.0, (x - a) / (b - a));
    }
    if is_le(x, c) {
        return 1.0;
    }
    if is_lt(x, d) {
        if d == F::INFINITY {
            return 1.0;
        }
        return (d - x) / (d - c);
    }
    if d == F::INFINITY {
        return 1.0;
    }
    0.0
}

/// Rectangle: 1 on `[start, end]`, else 0.
#[inline(always)]
pub fn rectangle(x: F, start: F, end: F) -> F {
    if x.is_nan() {
        return F::NAN;
    }
    if is_ge(x, start) && is_le(x, end) {
        1.0
    } else {
        0.0
    }
}

/// Ramp from 0 at `start` to 1 at `end` (falling when `end < start`).
#[inline(always)]
pub fn ramp(x: F, start: F, end: F) -> F {
    if x.is_nan() {
        return F::NAN;
    }
    if is_eq(start, end) {
        0.0
    } else if is_lt(start, end) {
        if is_le(x, start) {
            0.0
        } else if is_ge(x, end) {
            1.0
        } else {
            (x - start) / (end - start)
        }
    } else if is_ge(x, start) {
        0.0
    } else if is_le(x, end) {
        1.0
    } else {
        (start - x) / (start - end)
    }
}

/// A point list, interpolated linearly and constant beyond its ends.
#[inline(always)]
pub fn discrete(x: F, points: &[(F, F)]) -> F {
    if x.is_nan() {
        return F::NAN;
    }
    let (Some(&first), Some(&last)) = (points.first(), points.last()) else {
        return F::NAN;
    };
    if is_le(x, first.0) {
        return first.1;
    }
    if is_ge(x, last.0) {
        return last.1;
    }
    let mut previous = first;
    for &p in points {
        if p.0 >= x {
            if is_eq(x, p.0) {
                return p.1;
            }
            return scale(x, previous.0, p.0, previous.1, p.1);
        }
        previous = p;
    }
    last.1
}

/// `y[i] = max(y[i], min(mu[i], w))` over a term's non-zero samples (`w` is a fired,
/// hence finite and positive, degree).
#[inline(always)]
pub fn imply_min(y: &mut [F], mu: &[F], w: F) {
    for (yi, &m) in y.iter_mut().zip(mu) {
        let v = if m < w { m } else { w };
        *yi = if *yi > v { *yi } else { v };
    }
}

/// `y[i] = max(y[i], mu[i] w)` over a term's non-zero samples.
#[inline(always)]
pub fn imply_prod(y: &mut [F], mu: &[F], w: F) {
    for (yi, &m) in y.iter_mut().zip(mu) {
        let v = m * w;
        *yi = if *yi > v || v.is_nan() { *yi } else { v };
    }
}

/// The sampled centre of gravity over samples `lo..hi` (NaN for zero area, as `0 / 0`).
///
/// The sums run in four interleaved lanes (samples `lo + 4k + j` in lane `j`), added
/// pairwise at the end: four independent chains instead of one, so the loop is not bound
/// by the latency of one addition. That is the one place the generated code reorders the
/// engine's arithmetic (which sums in sample order); the difference is a few ulps.
#[inline(always)]
pub fn centroid(y: &[F], x: &[F], lo: usize, hi: usize) -> F {
    let (Some(y), Some(x)) = (y.get(lo..hi), x.get(lo..hi)) else {
        return F::NAN;
    };
    let mut moment: [F; 4] = [0.0; 4];
    let mut area: [F; 4] = [0.0; 4];
    let (yc, xc) = (y.chunks_exact(4), x.chunks_exact(4));
    let (yr, xr) = (yc.remainder(), xc.remainder());
    for (ys, xs) in yc.zip(xc) {
        for (((m, a), &yi), &xi) in moment.iter_mut().zip(area.iter_mut()).zip(ys).zip(xs) {
            *m += yi * xi;
            *a += yi;
        }
    }
    for (((m, a), &yi), &xi) in moment.iter_mut().zip(area.iter_mut()).zip(yr).zip(xr) {
        *m += yi * xi;
        *a += yi;
    }
    let [m0, m1, m2, m3] = moment;
    let [a0, a1, a2, a3] = area;
    ((m0 + m1) + (m2 + m3)) / ((a0 + a1) + (a2 + a3))
}

/// Adds a stretch of a sampled centroid's samples to its lane sums `sums` (`[moment,
/// area]`, four lanes each), the unrolled path's form: sample `j` of the stretch is
/// `max_k min(rows[k][j], w[k])` (`imply_min`'s forms; the maximum with the `+0` a sample
/// starts from changes no bit of the first term's clip, so it starts there) at position
/// `x[j]`, into lane `j % 4`. The stretch starts on a whole group of four, and `x` and
/// every row hold the same whole number of groups (the generator's stretches; a row too
/// short ends the sums there), so a sample always lands in the lane the engine's lane-wise
/// sums give it. Plain index loops and local accumulators: the iterator adapters of a
/// first version were not folded inside the large unrolled `evaluate` (BENCHMARKS.md,
/// "Generated Centroid 100").
#[inline(always)]
pub fn lanes_min<const K: usize>(sums: &mut [[F; 4]; 2], rows: [&[F]; K], w: [F; K], x: &[F]) {
    const { assert!(K > 0, "a stretch has a term") };
    let [mut m, mut a] = *sums;
    for (g, xs) in x.chunks_exact(4).enumerate() {
        let i = 4 * g;
        let mut y: [F; 4] = [0.0; 4];
        for (k, row) in rows.iter().enumerate() {
            let Some(r) = row.get(i..i + 4) else {
                break;
            };
            for l in 0..4 {
                let v = clip(r[l], w[k]);
                // `if y > v { y } else { v }`, the first term's clip as it is.
                y[l] = if k == 0 || y[l] <= v { v } else { y[l] };
            }
        }
        for l in 0..4 {
            m[l] += y[l] * xs[l];
            a[l] += y[l];
        }
    }
    *sums = [m, a];
}

/// `imply_min`'s clip of a membership `m` at a degree `w`.
#[inline(always)]
fn clip(m: F, w: F) -> F {
    if m < w { m } else { w }
}

/// The centre of gravity from [`lanes_min`]'s sums, the lanes added pairwise (NaN for
/// zero area, as `0 / 0`).
#[inline(always)]
pub fn lanes_centroid(sums: &[[F; 4]; 2]) -> F {
    let [m, a] = sums;
    ((m[0] + m[1]) + (m[2] + m[3])) / ((a[0] + a[1]) + (a[2] + a[3]))
}

/// [`lanes_centroid`] with the sums of closed-form runs (`runs`, `[moment, area]`, from
/// [`closed_run`]) added after the lanes.
#[inline(always)]
pub fn lanes_runs_centroid(sums: &[[F; 4]; 2], runs: &[F; 2]) -> F {
    let [m, a] = sums;
    (((m[0] + m[1]) + (m[2] + m[3])) + runs[0]) / (((a[0] + a[1]) + (a[2] + a[3])) + runs[1])
}

/// The centre of gravity of a pair's output that closed-form runs alone sum
/// (`runs`, `[moment, area]`): [`lanes_runs_centroid`] without the lanes, the same bits,
/// since its lanes are then `+0` and `+0 + r` is `r` for every `r` but `-0`, which a sum
/// that starts at `+0` never is.
#[inline(always)]
pub fn runs_centroid(runs: &[F; 2]) -> F {
    runs[0] / runs[1]
}

/// A run's clip level: its slot's degree `w`, at most the row's maximum `peak` (so that
/// the plateau at the maximum is the clip level whatever `w`).
#[inline(always)]
pub fn run_level(w: F, peak: F) -> F {
    if w < peak { w } else { peak }
}

/// Where a run's clip starts (ends) at level `v`: the edge's line read backwards,
/// `origin + (v - base) * inverse_slope`, truncated and clamped to `range` (`lo..=hi`; a
/// NaN gives `lo`). `as u32` saturates (a NaN and anything below 0 to 0, anything from
/// 2^32 up to `u32::MAX`), so clamping the integer gives what clamping the value to
/// `lo..=hi` before truncating it does (C's `rt_run_index`, where the conversion of an
/// out-of-range value is undefined), with two float comparisons fewer: the integer bounds
/// are needed anyway, to tell the compiler the index's range so that the table reads need
/// no bounds check (as the float clamps, 885 instructions an evaluation of the paper's
/// system instead of 807). `edge` is `[base, inverse_slope, origin, lo, hi]`, its `lo`
/// and `hi` being `range` as numbers (C's clamps).
#[inline(always)]
pub fn run_index(v: F, edge: [F; 5], range: [usize; 2]) -> usize {
    let [base, inverse_slope, origin, _, _] = edge;
    let z = origin + (v - base) * inverse_slope;
    bounded(z as u32 as usize, range)
}

/// `i` within `range` (`[lo, hi]`), by comparisons that need no call: `usize::clamp` is
/// not always inlined into a large unrolled function, and its bounds are then lost (a
/// bounds check, and a panic path, at every table read).
#[inline(always)]
fn bounded(i: usize, range: [usize; 2]) -> usize {
    let i = if i > range[1] { range[1] } else { i };
    if i < range[0] { range[0] } else { i }
}

/// A crossing's constants (the generator's `Crossing`; one `static` per distinct
/// crossing of a module, shared by the arms that find it, as in C, where the helpers are
/// not inlined): the two rows' samples on `range`, the estimate's `guess` (the first
/// sample where the rows cross, then the left row's falling and the right row's rising
/// line as `[base, inverse_slope, origin]`) and `range` (`lo..hi`).
pub struct Crossing<'a> {
    /// The left and the right slot's row on `range`.
    pub rows: [&'a [F]; 2],
    /// The estimate's constants.
    pub guess: [F; 7],
    /// The samples `lo..hi`; the crossing is one of `lo..=hi`.
    pub range: [usize; 2],
}

/// The crossing of a stretch that two slots cover at their degrees `w`: the first sample
/// `c` of `range` (`lo..hi`, or `hi`) at which the right slot's clip
/// `min(rows[1][c - lo], w[1])` exceeds the left one's. The estimate from the two lines
/// is moved a sample at a time until it is that sample, which the rows' order on the
/// range (the left one non-increasing, the right one non-decreasing) makes the only one:
/// the crossing is exact whatever the estimate. Inlined, so that the compiler reads the
/// static's constants at compile time (not inlined, the Rust module took 1 516
/// instructions an evaluation instead of 902 on the paper's system, and 30 % more time).
#[inline(always)]
pub fn crossing(w: [F; 2], at: &Crossing) -> usize {
    let (rows, range) = (at.rows, at.range);
    let [x, fall_base, fall_slope, fall_origin, rise_base, rise_slope, rise_origin] = at.guess;
    let falls = fall_origin + (w[1] - fall_base) * fall_slope;
    let rises = rise_origin + (w[0] - rise_base) * rise_slope;
    let z = if falls > x { falls } else { x };
    let z = if w[0] < w[1] && rises < z { rises } else { z };
    // Truncated and clamped to `range` as an integer, as in `run_index`.
    let mut c = bounded(z as u32 as usize, range);
    let right_above = |i: usize| match (rows[0].get(i - range[0]), rows[1].get(i - range[0])) {
        (Some(&l), Some(&r)) => clip(l, w[0]) < clip(r, w[1]),
        _ => true,
    };
    while c > range[0] && right_above(c - 1) {
        c -= 1;
    }
    while c < range[1] && !right_above(c) {
        c += 1;
    }
    bounded(c, range)
}

/// A closed-form run's constants (the generator's `RunConsts`; one `static` per distinct
/// run of a module, shared by the arms that sum it): where its clip starts and ends as
/// lines `[base, inverse_slope, origin, lo, hi]` for [`run_index`] (a fixed index `s` as
/// `[0, 0, s, s, s]`), the row's maximum, its cumulative entries from its first non-zero
/// sample `start` (see the generator's `RunTerm`) and the output's positions.
pub struct ClosedRun<'a> {
    /// The row's maximum, the clip level's ceiling.
    pub peak: F,
    /// The clip's start.
    pub rise: [F; 5],
    /// `rise`'s clamp as indices.
    pub rise_range: [usize; 2],
    /// The clip's end.
    pub fall: [F; 5],
    /// `fall`'s clamp as indices.
    pub fall_range: [usize; 2],
    /// `[area, moment]` of the row before (up to the peak) or after (beyond it) each
    /// sample from `start`.
    pub cumulative: &'a [[F; 2]],
    /// The row's first non-zero sample.
    pub start: usize,
    /// The output's sample positions shifted by one, the first and the last repeated
    /// (`x[j + 1]` is sample `j`'s; the generator's `RunTables::positions`).
    pub x: &'a [F],
    /// The cumulative entries at the run's default bounds (`rise_range[0]` and
    /// `fall_range[1]`), so that a run that no crossing bounds reads them as constants.
    pub outer: [[F; 2]; 2],
}

/// Adds a closed-form run's `[moment, area]` to `runs` at its slot's degree `w`: its
/// samples `p..q` at the clip level `v = min(w, peak)` (their positions' sum the
/// arithmetic series `n (x[p] + x[q - 1]) / 2`), the others its row, from the row's
/// cumulative entries at the two indices less those at the stretch's ends `bounds`
/// (`[from, to]`: a crossing the run starts or ends at, else the first sample its clip can
/// start at and one past the last it can end at; the indices are bounded by them).
/// Inlined, as [`crossing`]. The indices lie in the tables by construction (the
/// generator's clamps); a read out of them would give 0, not a panic.
#[inline(always)]
pub fn closed_run(runs: &mut [F; 2], w: F, run: &ClosedRun, bounds: [usize; 2]) {
    let outer = [run_entry(run, bounds[0]), run_entry(run, bounds[1])];
    run_between(runs, w, run, bounds, outer);
}

/// A run's cumulative entry at sample `j` (0 out of its table, which the generator's
/// clamps never reach).
#[inline(always)]
fn run_entry(run: &ClosedRun, j: usize) -> [F; 2] {
    run.cumulative
        .get(j.wrapping_sub(run.start))
        .copied()
        .unwrap_or([0.0; 2])
}

/// [`closed_run`] with the cumulative entries at the stretch's ends given (`outer`, at
/// `bounds`): the static's own at a default bound, the table's at a crossing.
#[inline(always)]
fn run_between(runs: &mut [F; 2], w: F, run: &ClosedRun, bounds: [usize; 2], outer: [[F; 2]; 2]) {
    let v = run_level(w, run.peak);
    let p = run_index(v, run.rise, run.rise_range);
    let q = run_index(v, run.fall, run.fall_range);
    let p = if p > bounds[0] { p } else { bounds[0] };
    let q = if q < bounds[1] { q } else { bounds[1] };
    let position = |j: usize| run.x.get(j).copied().unwrap_or(0.0);
    let (before, after) = (run_entry(run, p), run_entry(run, q));
    let [outer_start, outer_end] = outer;
    // Samples `p` and `q - 1` at `p + 1` and `q` of the shifted positions. An empty clip
    // (`p == q`, a run that a crossing leaves empty may have `p` at the end of the
    // samples) reads two finite positions there, times `n = 0`: a zero, which leaves the
    // sum as it is (its other terms are never `-0`).
    let n = q.saturating_sub(p) as F;
    let clip_x = 0.5 * n * (position(p + 1) + position(q));
    runs[0] += ((before[1] - outer_start[1]) + v * clip_x) + (after[1] - outer_end[1]);
    runs[1] += ((before[0] - outer_start[0]) + v * n) + (after[0] - outer_end[0]);
}

/// The centre of gravity of a pair's output that one run alone sums, at its default
/// bounds: [`closed_run`] then [`runs_centroid`], the same bits, with the run's outer
/// entries its static's constants. Inlined, as [`crossing`] (one copy over the statics,
/// as in C, measured slower: BENCHMARKS.md, "Generated Centroid 100: whole-output
/// helpers").
#[inline(always)]
pub fn run_centroid(w: F, run: &ClosedRun) -> F {
    let mut c = [0.0; 2];
    run_between(&mut c, w, run, [run.rise_range[0], run.fall_range[1]], run.outer);
    runs_centroid(&c)
}

/// A crossing of two slots at degrees `w` and the two runs it bounds, `left` from its
/// default start to the crossing and `right` from the crossing to its default end, added
/// to `runs` in that order: [`crossing`] and two [`closed_run`]s, the same bits.
#[inline(always)]
fn crossed(runs: &mut [F; 2], w: [F; 2], at: &Crossing, left: &ClosedRun, right: &ClosedRun) {
    let c = crossing(w, at);
    let into_left = [left.outer[0], run_entry(left, c)];
    run_between(runs, w[0], left, [left.rise_range[0], c], into_left);
    let into_right = [run_entry(right, c), right.outer[1]];
    run_between(runs, w[1], right, [c, right.fall_range[1]], into_right);
}

/// [`crossed`] as one call among a pair's pieces (inlined, as [`run_centroid`]).
#[inline(always)]
pub fn crossed_runs(runs: &mut [F; 2], w: [F; 2], at: &Crossing, left: &ClosedRun, right: &ClosedRun) {
    crossed(runs, w, at, left, right);
}

/// The centre of gravity of a pair's output that a crossing and its two runs alone sum:
/// [`crossed`] then [`runs_centroid`], the same bits (inlined, as [`run_centroid`]).
#[inline(always)]
pub fn crossed_centroid(w: [F; 2], at: &Crossing, left: &ClosedRun, right: &ClosedRun) -> F {
    let mut c = [0.0; 2];
    crossed(&mut c, w, at, left, right);
    runs_centroid(&c)
}

/// One step of a linear Takagi-Sugeno term: `acc + c x`.
#[inline(always)]
pub fn linear(acc: F, c: F, x: F) -> F {
    acc + c * x
}

/// Adds a fired rule's `(degree, value)` to a weighted output's running sums.
#[inline(always)]
pub fn weigh(sums: &mut (F, F), w: F, z: F) {
    sums.0 += w * z;
    sums.1 += w;
}

/// The weighted average `sum w z / sum w`.
#[inline(always)]
pub fn weighted_average(sums: (F, F)) -> F {
    sums.0 / sums.1
}

/// The weighted sum `sum w z`.
#[inline(always)]
pub fn weighted_sum(sums: (F, F)) -> F {
    sums.0
}

/// The cell of `x` on a strictly increasing table axis and the fraction of the way
/// through it; `x` saturates to the axis's ends, and NaN gives a NaN fraction.
#[inline(always)]
pub fn cell(x: F, axis: &[F]) -> (usize, F) {
    let (Some(&first), Some(&last)) = (axis.first(), axis.last()) else {
        return (0, F::NAN);
    };
    if x.is_nan() {
        return (0, F::NAN);
    }
    let x = bound(x, first, last);
    let (mut k, mut lo, mut hi) = (0usize, first, last);
    for (i, (&a, &b)) in axis.iter().zip(axis.iter().skip(1)).enumerate() {
        if x >= a {
            (k, lo, hi) = (i, a, b);
        }
    }
    (k, (x - lo) / (hi - lo))
}

/// [`cell`] on an evenly spaced axis, found with one multiply: `scale` is the axis's
/// cells per unit of input, and the guess moves at most a step either way for rounding,
/// so the cell and the fraction are exactly [`cell`]'s.
#[inline(always)]
pub fn cell_uniform(x: F, axis: &[F], scale: F) -> (usize, F) {
    let (Some(&first), Some(&last)) = (axis.first(), axis.last()) else {
        return (0, F::NAN);
    };
    if x.is_nan() {
        return (0, F::NAN);
    }
    let x = bound(x, first, last);
    let top = axis.len().saturating_sub(2);
    // `x >= first`, so the saturating cast truncates towards the cell.
    let mut k = core::cmp::min(((x - first) * scale) as usize, top);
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
    (k, (x - lo) / (hi - lo))
}

/// Multilinear interpolation of a table (row-major nodes, input 0 slowest, outputs
/// adjacent) at the given cells, added into `out` (which starts at zero).
#[inline(always)]
pub fn interpolate(values: &[F], strides: &[usize], cells: &[(usize, F)], out: &mut [F]) {
    let m = out.len();
    let base = cells
        .iter()
        .zip(strides)
        .fold(0usize, |acc, (c, &s)| acc.wrapping_add(c.0.wrapping_mul(s)));
    let corners = 1usize.checked_shl(cells.len() as u32).unwrap_or(0);
    for corner in 0..corners {
        let (mut w, mut idx): (F, usize) = (1.0, base);
        for (k, (c, &s)) in cells.iter().zip(strides).enumerate() {
            if (corner >> k) & 1 == 1 {
                w *= c.1;
                idx = idx.wrapping_add(s);
            } else {
                w *= 1.0 - c.1;
            }
        }
        for (o, y) in out.iter_mut().enumerate() {
            if let Some(&v) = values.get(idx.wrapping_mul(m).wrapping_add(o)) {
                *y += w * v;
            }
        }
    }
}

/// One activated term of an analytic centroid: the range of its implied polyline in the
/// caller's vertex buffer, and the sweep's state over it.
#[derive(Clone, Copy, Debug)]
pub struct Span {
    /// First vertex in the buffer.
    start: usize,
    /// One past the last vertex.
    end: usize,
    /// The first vertex (relative to `start`) strictly right of the sweep.
    next: usize,
    /// The segment cursor of [`piece`] (relative to `start`).
    segment: usize,
    /// The segment whose slope is in `slope` (`usize::MAX` for none yet): a segment cut
    /// by other terms' vertices into several intervals divides once.
    slope_of: usize,
    /// That segment's slope.
    slope: F,
    /// Whether the polyline covers the sweep's current interval.
    live: bool,
    /// The polyline's values at the two ends of the sweep's current interval.
    ends: (F, F),
}

impl Span {
    /// An unused slot, to initialise a fixed-size array of spans.
    pub const EMPTY: Span = Span {
        start: 0,
        end: 0,
        next: 0,
        segment: 0,
        slope_of: usize::MAX,
        slope: 0.0,
        live: false,
        ends: (0.0, 0.0),
    };
}

/// Writes `p` at `*len` and advances `len`; the buffers are sized at generation time for
/// the most vertices the implication can produce, so a full buffer is never reached.
#[inline(always)]
fn push_vertex(buf: &mut [(F, F)], len: &mut usize, p: (F, F)) {
    if let Some(slot) = buf.get_mut(*len) {
        *slot = p;
        *len += 1;
    }
}

/// Records the implied polyline `buf[start..len]` as the `n`-th span when it has at
/// least two vertices (a shorter one has no area), else drops it.
#[inline(always)]
fn close_span(start: usize, len: &mut usize, spans: &mut [Span], n: &mut usize) {
    let slot = if *len - start >= 2 {
        spans.get_mut(*n)
    } else {
        None
    };
    match slot {
        Some(s) => {
            *s = Span {
                start,
                end: *len,
                ..Span::EMPTY
            };
            *n += 1;
        }
        None => *len = start,
    }
}

/// Appends `min(term(x), w)` to `buf[*len..]` as a polyline and records it as a span:
/// the term's vertices capped at `w`, plus the points where it crosses `w`; a vertex
/// above the cap inside a flat run at the cap is left out. At most `2 pts.len() - 1`
/// vertices. `w` is a fired degree (finite, positive). The engine's `imply`
/// (runtime/src/fuzzy/exact.rs), with `get` instead of indexing.
#[inline(always)]
pub fn imply_min_exact(
    pts: &[(F, F)],
    w: F,
    buf: &mut [(F, F)],
    len: &mut usize,
    spans: &mut [Span],
    n: &mut usize,
) {
    let start = *len;
    let mut previous: Option<(F, F)> = None;
    for (j, &(x, y)) in pts.iter().enumerate() {
        if let Some((x0, y0)) = previous {
            if x > x0 && (y0 - w) * (y - w) < 0.0 {
                push_vertex(buf, len, (x0 + (w - y0) / (y - y0) * (x - x0), w));
            }
            let capped_before =
                *len > start && buf.get(*len - 1).is_some_and(|p: &(F, F)| p.1 == w);
            if y > w && capped_before && pts.get(j + 1).is_some_and(|p| p.0 > x) {
                previous = Some((x, y));
                continue;
            }
        }
        push_vertex(buf, len, (x, t_min(y, w)));
        previous = Some((x, y));
    }
    close_span(start, len, spans, n);
}

/// Appends `term(x) · w` to `buf[*len..]` (the scaled vertices) and records it as a span.
#[inline(always)]
pub fn imply_prod_exact(
    pts: &[(F, F)],
    w: F,
    buf: &mut [(F, F)],
    len: &mut usize,
    spans: &mut [Span],
    n: &mut usize,
) {
    let start = *len;
    for &(x, y) in pts {
        push_vertex(buf, len, (x, y * w));
    }
    close_span(start, len, spans, n);
}

/// Adds twice the exact area and six times the first moment of the segment
/// `(u0, v0)`-`(u1, v1)` (the constant factors are applied once, at the end).
#[inline(always)]
fn integrate(area2: &mut F, moment6: &mut F, (u0, v0): (F, F), (u1, v1): (F, F)) {
    let du = u1 - u0;
    *area2 += du * (v0 + v1);
    *moment6 += du * (u0 * (2.0 * v0 + v1) + u1 * (v0 + 2.0 * v1));
}

/// The two ends `(y(xa+), y(xb-))` of a polyline over `[xa, xb]`, an interval between
/// consecutive distinct abscissas of a sweep that includes all of the polyline's
/// vertices (so the polyline is linear on it); 0 outside the polyline. `c` is the
/// current segment, advanced monotonically over increasing intervals; `slope` caches
/// the slope of segment `slope.0` (the same quotient the engine computes on each call).
/// The engine's `piece`, with `get` instead of indexing.
#[inline(always)]
fn piece(p: &[(F, F)], c: &mut usize, slope: &mut (usize, F), xa: F, xb: F) -> (F, F) {
    let (Some(&first), Some(&last)) = (p.first(), p.last()) else {
        return (0.0, 0.0);
    };
    if xb <= first.0 || xa >= last.0 {
        return (0.0, 0.0);
    }
    while *c + 2 < p.len() && p.get(*c + 1).is_some_and(|q| q.0 <= xa) {
        *c += 1;
    }
    let (Some(&p0), Some(&p1)) = (p.get(*c), p.get(*c + 1)) else {
        return (0.0, 0.0);
    };
    if p0.0 == xa && p1.0 == xb {
        (p0.1, p1.1)
    } else {
        if slope.0 != *c {
            *slope = (*c, (p1.1 - p0.1) / (p1.0 - p0.0));
        }
        let k = slope.1;
        (p0.1 + k * (xa - p0.0), p0.1 + k * (xb - p0.0))
    }
}

/// Integrates the upper envelope of the live spans' lines over `[xa, xb]` (their values
/// at the ends are in `ends`): from the highest line at `xa`, switching at each earliest
/// point where a steeper line overtakes it. Each switch goes to a line that gains on the
/// current one, so there are fewer switches than lines; with two lines it is the
/// engine's `max_merge` step (start, crossing, end).
#[inline(always)]
fn envelope(spans: &[Span], xa: F, xb: F, area2: &mut F, moment6: &mut F) {
    let mut current = (F::NEG_INFINITY, F::NEG_INFINITY);
    let mut end = F::NEG_INFINITY;
    for s in spans.iter().filter(|s| s.live) {
        let e = s.ends;
        if e.0 > current.0 || (e.0 == current.0 && e.1 > current.1) {
            current = e;
        }
        end = s_max(end, e.1);
    }
    let (mut t, mut from) = (0.0, (xa, current.0));
    for _ in 0..spans.len() {
        let mut overtaker: Option<(F, (F, F))> = None;
        for s in spans.iter().filter(|s| s.live) {
            let (d0, d1) = (current.0 - s.ends.0, current.1 - s.ends.1);
            if d1 < 0.0 && d0 - d1 > 0.0 {
                let tc = d0 / (d0 - d1);
                let earlier = match overtaker {
                    None => true,
                    Some((best, b)) => tc < best || (tc == best && s.ends.1 - s.ends.0 > b.1 - b.0),
                };
                if tc >= t && tc < 1.0 && earlier {
                    overtaker = Some((tc, s.ends));
                }
            }
        }
        let Some((tc, line)) = overtaker else {
            break;
        };
        let p = (
            xa + (xb - xa) * tc,
            current.0 + (current.1 - current.0) * tc,
        );
        integrate(area2, moment6, from, p);
        (t, from, current) = (tc, p, line);
    }
    integrate(area2, moment6, from, (xb, end));
}

/// [`envelope`] of two lines, `a` before `b` in span order, written out (the same
/// operations): the higher at `xa`, and the crossing where the other overtakes it.
#[inline(always)]
fn two_lines(a: (F, F), b: (F, F), xa: F, xb: F, area2: &mut F, moment6: &mut F) {
    let (high, low) = if b.0 > a.0 || (b.0 == a.0 && b.1 > a.1) {
        (b, a)
    } else {
        (a, b)
    };
    let end = s_max(a.1, b.1);
    let (d0, d1) = (high.0 - low.0, high.1 - low.1);
    if d1 < 0.0 && d0 - d1 > 0.0 {
        let tc = d0 / (d0 - d1);
        if (0.0..1.0).contains(&tc) {
            let p = (xa + (xb - xa) * tc, high.0 + (high.1 - high.0) * tc);
            integrate(area2, moment6, (xa, high.0), p);
            integrate(area2, moment6, p, (xb, end));
            return;
        }
    }
    integrate(area2, moment6, (xa, high.0), (xb, end));
}

/// The exact centroid of the maximum of the first `n` spans' implied polylines in `buf`
/// (0 outside each): one sweep over the distinct abscissas of all their vertices, the
/// upper envelope integrated interval by interval over the polylines that cover the
/// interval (the others are 0 there). NaN when the aggregate has zero area (fuzzylite's
/// `0 / 0`). The sweep visits each vertex once; it stops after as many steps as there
/// are vertices, whatever the input.
#[inline(never)]
pub fn exact_centroid(buf: &[(F, F)], spans: &mut [Span], n: usize) -> F {
    let spans = match spans.get_mut(..n) {
        Some(s) => s,
        None => return F::NAN,
    };
    let (mut area2, mut moment6): (F, F) = (0.0, 0.0);
    if let [only] = spans {
        // One term: its polyline is the aggregate, integrated vertex to vertex.
        let p = buf.get(only.start..only.end).unwrap_or(&[]);
        for (&a, &b) in p.iter().zip(p.iter().skip(1)) {
            integrate(&mut area2, &mut moment6, a, b);
        }
        return moment6 / (3.0 * area2);
    }
    let mut xa = F::INFINITY;
    let mut vertices = 0;
    for s in spans.iter_mut() {
        (s.next, s.segment, s.slope_of) = (0, 0, usize::MAX);
        if let Some(p) = buf.get(s.start) {
            xa = if p.0 < xa { p.0 } else { xa };
        }
        vertices += s.end - s.start;
    }
    // The first interval's right end: the first vertex right of `xa`. Each span's `next`
    // is the first of its vertices right of the current `xa`.
    let mut xb = F::INFINITY;
    for s in spans.iter_mut() {
        let p = buf.get(s.start..s.end).unwrap_or(&[]);
        while p.get(s.next).is_some_and(|q| q.0 <= xa) {
            s.next += 1;
        }
        if let Some(q) = p.get(s.next) {
            xb = if q.0 < xb { q.0 } else { xb };
        }
    }
    for _ in 0..vertices {
        if xb == F::INFINITY {
            break;
        }
        // One pass per interval: each span's piece on [xa, xb] (a span covers it when a
        // vertex lies at or left of xa and one at or right of xb: it has passed its first
        // vertex and not its last), then its advance past xb for the next interval.
        let mut live = 0;
        let (mut single, mut other) = ((0.0, 0.0), (0.0, 0.0));
        let mut next_xb = F::INFINITY;
        for s in spans.iter_mut() {
            let p = buf.get(s.start..s.end).unwrap_or(&[]);
            s.live = s.next > 0 && s.next < p.len();
            if s.live {
                let mut slope = (s.slope_of, s.slope);
                s.ends = piece(p, &mut s.segment, &mut slope, xa, xb);
                (s.slope_of, s.slope) = slope;
                live += 1;
                other = single;
                single = s.ends;
            }
            while p.get(s.next).is_some_and(|q| q.0 <= xb) {
                s.next += 1;
            }
            if let Some(q) = p.get(s.next) {
                next_xb = if q.0 < next_xb { q.0 } else { next_xb };
            }
        }
        match live {
            0 => {}
            1 => integrate(&mut area2, &mut moment6, (xa, single.0), (xb, single.1)),
            2 => two_lines(other, single, xa, xb, &mut area2, &mut moment6),
            _ => envelope(spans, xa, xb, &mut area2, &mut moment6),
        }
        (xa, xb) = (xb, next_xb);
    }
    // moment / area = (moment6 / 6) / (area2 / 2).
    moment6 / (3.0 * area2)
}

/// Integrates the polyline `p` over `[lo, hi]`, where no other polyline is live: its
/// segments inside whole (vertex to vertex, as the engine does), the ones cut by `lo` or
/// `hi` through their slope ([`piece`]'s operations); vertical segments have no area.
#[inline(always)]
fn alone(p: &[(F, F)], lo: F, hi: F, area2: &mut F, moment6: &mut F) {
    for (&a, &b) in p.iter().zip(p.iter().skip(1)) {
        if b.0 <= lo || a.0 >= hi || b.0 <= a.0 {
            continue;
        }
        if a.0 >= lo && b.0 <= hi {
            integrate(area2, moment6, a, b);
            continue;
        }
        let k = (b.1 - a.1) / (b.0 - a.0);
        let u0 = if a.0 > lo { a.0 } else { lo };
        let u1 = if b.0 < hi { b.0 } else { hi };
        integrate(
            area2,
            moment6,
            (u0, a.1 + k * (u0 - a.0)),
            (u1, a.1 + k * (u1 - a.0)),
        );
    }
}

/// The ends `(y(xa), y(xb))` of the segment `p0`-`p1` (segment `at` of its polyline) over
/// `[xa, xb]` inside it: [`piece`]'s operations, its slope computed once per segment.
#[inline(always)]
fn line(p0: (F, F), p1: (F, F), slope: &mut (usize, F), at: usize, xa: F, xb: F) -> (F, F) {
    if p0.0 == xa && p1.0 == xb {
        (p0.1, p1.1)
    } else {
        if slope.0 != at {
            *slope = (at, (p1.1 - p0.1) / (p1.0 - p0.0));
        }
        let k = slope.1;
        (p0.1 + k * (xa - p0.0), p0.1 + k * (xb - p0.0))
    }
}

/// Advances the segment cursor `i` of `p` to the segment that holds `x` on its left
/// (its last vertex at or left of `x`, the last segment at most), as [`piece`] does.
#[inline(always)]
fn segment_at(p: &[(F, F)], i: &mut usize, x: F) {
    while *i + 2 < p.len() && p.get(*i + 1).is_some_and(|v| v.0 <= x) {
        *i += 1;
    }
}

/// Integrates the maximum of the polylines `p` and `q` over `[a, b]`, which both cover:
/// interval by interval between their vertices, each polyline's line on it, and
/// [`two_lines`]. The same intervals and operations as the sweep; at most one step per
/// vertex plus one, whatever the input.
#[inline(always)]
fn overlap(p: &[(F, F)], q: &[(F, F)], a: F, b: F, area2: &mut F, moment6: &mut F) {
    let (mut i, mut j) = (0usize, 0usize);
    segment_at(p, &mut i, a);
    segment_at(q, &mut j, a);
    let (mut sp, mut sq) = ((usize::MAX, 0.0), (usize::MAX, 0.0));
    let mut xa = a;
    for _ in 0..=(p.len() + q.len()) {
        let (Some(&p0), Some(&p1), Some(&q0), Some(&q1)) =
            (p.get(i), p.get(i + 1), q.get(j), q.get(j + 1))
        else {
            break;
        };
        let xb = if p1.0 < q1.0 { p1.0 } else { q1.0 };
        let xb = if b < xb { b } else { xb };
        if xb <= xa {
            break;
        }
        let lp = line(p0, p1, &mut sp, i, xa, xb);
        let lq = line(q0, q1, &mut sq, j, xa, xb);
        two_lines(lp, lq, xa, xb, area2, moment6);
        xa = xb;
        segment_at(p, &mut i, xa);
        segment_at(q, &mut j, xa);
    }
}

/// [`exact_centroid`] for terms that generation proved overlap only their neighbours:
/// in term order their supports' starts and ends do not decrease, and each term ends
/// where the term after next starts or before. Then the spans, in order, cover the output
/// in stretches where one polyline is alone and stretches where two consecutive ones
/// overlap, and each is integrated over just those vertices (no sweep over all spans per
/// interval). NaN when the aggregate has zero area.
#[inline(never)]
pub fn exact_centroid_chain(buf: &[(F, F)], spans: &[Span], n: usize) -> F {
    let spans = spans.get(..n).unwrap_or(&[]);
    let polyline = |k: usize| {
        spans
            .get(k)
            .and_then(|s| buf.get(s.start..s.end))
            .unwrap_or(&[])
    };
    let (mut area2, mut moment6): (F, F) = (0.0, 0.0);
    // Where the previous polyline ends (its overlap with this one is integrated already).
    let mut previous_end = F::NEG_INFINITY;
    for k in 0..spans.len() {
        let p = polyline(k);
        let (Some(&first), Some(&last)) = (p.first(), p.last()) else {
            continue;
        };
        let q = polyline(k + 1);
        let next_start = q.first().map_or(F::INFINITY, |v| v.0);
        let lo = if previous_end > first.0 {
            previous_end
        } else {
            first.0
        };
        let hi = if next_start < last.0 {
            next_start
        } else {
            last.0
        };
        if hi > lo {
            alone(p, lo, hi, &mut area2, &mut moment6);
        }
        if next_start < last.0 {
            overlap(p, q, next_start, last.0, &mut area2, &mut moment6);
        }
        previous_end = last.0;
    }
    // moment / area = (moment6 / 6) / (area2 / 2).
    moment6 / (3.0 * area2)
}

/// Twice the area and six times the first moment of a shape clipped at a degree `w` in
/// `[0, top]`, as polynomials in `w`: `area2 = w (a0 + w a1)`, `moment6 = w (m0 + w (m1 +
/// w m2))` (the engine's exact_pairwise `ClipSums`, computed at generation time); all
/// zero for a lens that does not exist.
#[derive(Clone, Copy, Debug)]
pub struct Clip {
    /// The degree at which the clip is the whole shape.
    pub top: F,
    /// The area's constant coefficient.
    pub a0: F,
    /// The area's linear coefficient.
    pub a1: F,
    /// The moment's constant coefficient.
    pub m0: F,
    /// The moment's linear coefficient.
    pub m1: F,
    /// The moment's quadratic coefficient.
    pub m2: F,
}

/// A trapezoid term of an output whose terms overlap only their neighbours, each over
/// its left neighbour's falling and its own rising edge (a fuzzy partition): its clipped
/// sums, and those of the lens `min` of it and its left neighbour.
#[derive(Clone, Copy, Debug)]
pub struct Shape {
    /// The term clipped at its degree.
    pub term: Clip,
    /// The lens clipped at the smaller of the two degrees.
    pub lens: Clip,
}

/// Twice the area and six times the moment of `c` clipped at `w` (capped at its top).
#[inline(always)]
fn clip_sums(c: &Clip, w: F) -> (F, F) {
    let w = if w < c.top { w } else { c.top };
    (
        w * (c.a0 + w * c.a1),
        w * (c.m0 + w * (c.m1 + w * c.m2)),
    )
}

/// Adds term `t` clipped at its degree `d` to `sums`, less the clipped lens it shares
/// with the previous term (`max(A, B) = A + B - min(A, B)`), and makes `d` the previous
/// degree; called for every term in order, `d = 0` for the inactive ones (a degree that
/// is not positive, or NaN, counts as 0). The engine's exact_pairwise `slot_sums`, one
/// term at a time, with the same operations in the same order.
#[inline(always)]
pub fn pairwise_term(sums: &mut (F, F), previous: &mut F, d: F, t: &Shape) {
    let d = if d > 0.0 { d } else { 0.0 };
    let (term_area, term_moment) = clip_sums(&t.term, d);
    let (lens_area, lens_moment) = clip_sums(&t.lens, if *previous < d { *previous } else { d });
    sums.0 += term_area - lens_area;
    sums.1 += term_moment - lens_moment;
    *previous = d;
}

/// The centroid from [`pairwise_term`]'s sums: `moment / area = (moment6 / 6) / (area2 /
/// 2)`, NaN for zero area.
#[inline(always)]
pub fn pairwise_centroid(sums: (F, F)) -> F {
    sums.1 / (3.0 * sums.0)
}

/// The cell of `x` (not NaN) among the ascending `breaks` of the per-cell plan: `2j` for
/// the open interval below break `j`, `2j + 1` for break `j` itself (the last cell, above
/// every break, also holds `+inf`).
#[inline(always)]
pub fn cell_of(x: F, breaks: &[F]) -> usize {
    let j = breaks.partition_point(|&b| b < x);
    2 * j + usize::from(breaks.get(j).is_some_and(|&b| b == x))
}

/// The bin of `x` in a uniform grid from `lo` with `inv_h` bins per unit:
/// `floor((x - lo) * inv_h)` within `[0, last]`, non-decreasing in `x` (the
/// precondition of [`wide_cell`]); the generator computes every break's bin with it.
#[inline(always)]
pub fn grid_bin(x: F, lo: F, inv_h: F, last: usize) -> usize {
    // The saturating conversion floors a non-negative value and takes a negative one
    // (or NaN, which `x` is not) to 0, and the cap is on the integer, so the chain from
    // `x` to the bin is a subtraction, a multiplication, the conversion's clamps and a
    // conditional move: the dispatch's chain to the arm's jump. (Capping in the float
    // instead made LLVM select the cap by a packed compare and a mask move, several
    // cycles longer on that chain; BENCHMARKS.md.)
    (((x - lo) * inv_h) as u32 as usize).min(last)
}

/// The wide number of `x`'s cell (`x` not NaN; the unrolled path's dispatch): the entry
/// of `x`'s [`grid_bin`] in `bins`, which the generator proved is the number of every
/// input of the bin, or, in a bin that holds a break (entry 255), `numbers` of the cell
/// [`cell_of`] finds (module rust/plan/unrolled/grid.rs).
#[inline(always)]
pub fn wide_cell(x: F, breaks: &[F], lo: F, inv_h: F, bins: &[u8], numbers: &[u8]) -> usize {
    match bins.get(grid_bin(x, lo, inv_h, bins.len().saturating_sub(1))) {
        Some(&q) if q != u8::MAX => usize::from(q),
        _ => usize::from(numbers.get(cell_of(x, breaks)).copied().unwrap_or(u8::MAX)),
    }
}

/// The direct bin of `x` (the unrolled dispatch's first key): `floor((x - lo) * inv_h)`
/// masked to the table (`mask + 1` entries, a power of two), computed as one
/// multiply-add, `x * inv_h + shift`, whose rounding to a multiple of `2^-fraction`
/// places the bin's edges and whose bits, shifted right by `fraction` and masked, are the
/// bin. The generator's `shift`, `1.5 · 2^(p - 1 - fraction) - lo * inv_h -
/// 2^-(fraction + 1)` (`p` the significand's bits), keeps the sum in one binade for every
/// input within `2^(p - 2 - fraction)` bins of `lo`; beyond, and for an infinite or NaN
/// `x`, the bin is some entry, which [`in_bin`] refuses unless `x` lies in that entry's
/// cell (module rust/plan/unrolled/direct.rs). No caps, no conversion, and (with `inv_h`
/// = 1, which the compilers drop) one addition: the shortest chain from the input to the
/// arm's jump. With `fraction` lowered by `s` and `mask` raised by `s`, the bin shifted left
/// by `s`: how the dispatch reads its first axis's bin, already in the key's high bits.
#[inline(always)]
pub fn direct_bin(x: F, inv_h: F, shift: F, fraction: u32, mask: usize) -> usize {
    (x * inv_h + shift).to_bits().wrapping_shr(fraction) as usize & mask
}

/// Whether `x` lies strictly inside `edges[k]`, the open interval of the cell that direct
/// bin `k` names (false for NaN, and for an empty interval): the unrolled dispatch's check
/// that the bin's cell is `x`'s, so that the pair of bins is the arm's key (module
/// rust/plan/unrolled/direct.rs).
#[inline(always)]
pub fn in_bin(x: F, edges: &[[F; 2]], k: usize) -> bool {
    edges.get(k).is_some_and(|e| e[0] < x && x < e[1])
}

/// The smaller of two numbers that are not NaN (`a < b ? a : b`): [`t_min`]'s value
/// where neither operand is NaN, as in an unrolled arm, whose memberships are finite.
#[inline(always)]
pub fn min_num(a: F, b: F) -> F {
    if a < b { a } else { b }
}

/// The larger of two numbers that are not NaN (`a > b ? a : b`): [`s_max`]'s value where
/// neither operand is NaN, as for an unrolled arm's degrees.
#[inline(always)]
pub fn max_num(a: F, b: F) -> F {
    if a > b { a } else { b }
}

/// A rule's contribution from its degree `d` (not NaN, `>= 0`) under the `General`
/// firing test: `d` when it fires ([`fires`]: `d > 0` beyond the tolerance, which for
/// such a `d` is `d >= MACHEPS`), else `0`.
#[inline(always)]
pub fn fired_or_zero(d: F) -> F {
    if d >= MACHEPS { d } else { 0.0 }
}

/// [`fired_or_zero`] under `GENERAL_EXACT` ([`fires_exact`]: `d > 0`).
#[inline(always)]
pub fn fired_or_zero_exact(d: F) -> F {
    if d > 0.0 { d } else { 0.0 }
}

/// `value` when `m`, the largest degree of an output's slots in an unrolled arm (each
/// `0` or a fired degree), is positive, i.e. some rule fired on the output; else its
/// `default`.
#[inline(always)]
pub fn if_fired(m: F, value: F, default: F) -> F {
    if m > 0.0 { value } else { default }
}

/// [`pairwise_centroid`] of the terms whose degrees are `w` (in order, with `shapes`),
/// running [`pairwise_term`] only from the lowest to the highest term set in `fired`:
/// the terms outside are inactive, and an inactive term adds nothing and leaves a zero
/// previous degree, so the sums are the same bits as over every term.
#[inline(always)]
pub fn pairwise_fired(w: &[F], fired: u64, shapes: &[Shape]) -> F {
    let lo = fired.trailing_zeros() as usize;
    let hi = 64 - fired.leading_zeros() as usize;
    let (mut sums, mut previous): ((F, F), F) = ((0.0, 0.0), 0.0);
    for (&d, t) in w.iter().zip(shapes).take(hi).skip(lo) {
        pairwise_term(&mut sums, &mut previous, d, t);
    }
    pairwise_centroid(sums)
}
