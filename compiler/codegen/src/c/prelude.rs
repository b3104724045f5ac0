//! The C run-time helpers: the Rust preludes (`rust/prelude_float.rs`,
//! `rust/prelude_fixed.rs`) operation for operation in C99, one `static` function per
//! helper, so that a C module computes what the in-process model computes, bit for bit.
//!
//! Each helper names the helpers it calls; a module gets the closure of the ones its code
//! uses and nothing else (an unused `static` function is a warning under `-Wall`). The
//! float helpers are written once over `F` with `@` as the literal suffix (`f` for
//! `float`, none for `double`). No helper shifts a negative value, converts an
//! out-of-range float to an integer or overflows a signed integer: products are formed
//! in `int64_t` and saturated, right shifts of signed values go through `rt_asr`; the
//! analytic centroid's `rt_fx_*` sums are plain `int64_t`, which the generation-time
//! analysis (`rust/plan/fixed_exact.rs`) proves cannot overflow.

use std::collections::BTreeSet;

/// One helper: its name, the helpers it calls, and its C source.
pub struct Helper {
    /// The function's name (without the `rt_` prefix of the C name).
    pub name: &'static str,
    /// Helpers it calls.
    pub deps: &'static [&'static str],
    /// The C source.
    pub code: &'static str,
}

/// The source of the helpers in `set` that `used` names, with everything they call, in
/// `set`'s order (which lists every helper after the ones it calls); `suffix` replaces
/// `@` (the float literal suffix).
pub fn source(set: &[Helper], used: &BTreeSet<&'static str>, suffix: &str) -> String {
    let mut need: BTreeSet<&str> = used.clone();
    // The table is ordered callee first, so one backward pass closes the set.
    for h in set.iter().rev() {
        if need.contains(h.name) {
            need.extend(h.deps.iter().copied());
        }
    }
    let mut out = String::new();
    for h in set.iter().filter(|h| need.contains(h.name)) {
        out.push_str(&h.code.replace('@', suffix));
        out.push('\n');
    }
    out
}

/// The helpers of `float` and `double` modules (the Rust float prelude's formulas).
pub const FLOAT: &[Helper] = &[
    Helper {
        name: "is_eq",
        deps: &[],
        code: "/* a == b within fuzzylite's tolerance 1e-6; two NaNs are equal. */
static int rt_is_eq(F a, F b) {
    F d = a - b;
    return a == b || (d < 0.0@ ? -d : d) < 1e-6@ || (a != a && b != b);
}
",
    },
    Helper {
        name: "is_lt",
        deps: &["is_eq"],
        code: "static int rt_is_lt(F a, F b) { return !rt_is_eq(a, b) && a < b; }
",
    },
    Helper {
        name: "is_le",
        deps: &["is_eq"],
        code: "static int rt_is_le(F a, F b) { return rt_is_eq(a, b) || a < b; }
",
    },
    Helper {
        name: "is_gt",
        deps: &["is_eq"],
        code: "static int rt_is_gt(F a, F b) { return !rt_is_eq(a, b) && a > b; }
",
    },
    Helper {
        name: "is_ge",
        deps: &["is_eq"],
        code: "static int rt_is_ge(F a, F b) { return rt_is_eq(a, b) || a > b; }
",
    },
    Helper {
        name: "t_min",
        deps: &[],
        code: "/* The minimum t-norm, ignoring a NaN operand. */
static F rt_t_min(F a, F b) {
    if (a != a) { return b; }
    if (b != b || a < b) { return a; }
    return b;
}
",
    },
    Helper {
        name: "s_max",
        deps: &[],
        code: "/* The maximum s-norm, ignoring a NaN operand. */
static F rt_s_max(F a, F b) {
    if (a != a) { return b; }
    if (b != b || a > b) { return a; }
    return b;
}
",
    },
    Helper {
        name: "t_prod",
        deps: &[],
        code: "static F rt_t_prod(F a, F b) { return a * b; }
",
    },
    Helper {
        name: "s_asum",
        deps: &[],
        code: "static F rt_s_asum(F a, F b) { return a + b - (a * b); }
",
    },
    Helper {
        name: "h_not",
        deps: &[],
        code: "static F rt_h_not(F x) { return 1.0@ - x; }
",
    },
    Helper {
        name: "h_very",
        deps: &[],
        code: "static F rt_h_very(F x) { return x * x; }
",
    },
    Helper {
        name: "fires",
        deps: &["is_gt"],
        code: "/* Whether a rule with degree d fires (d > 0 beyond the tolerance). */
static int rt_fires(F d) { return rt_is_gt(d, 0.0@); }
",
    },
    Helper {
        name: "fires_exact",
        deps: &[],
        code: "/* Whether a rule with degree d fires under pyfuzzylite 8's General (GENERAL_EXACT):
   d > 0 compared exactly. */
static int rt_fires_exact(F d) { return d > 0.0@; }
",
    },
    Helper {
        name: "bound",
        deps: &[],
        code: "/* x clamped to [lo, hi]; NaN stays NaN. */
static F rt_bound(F x, F lo, F hi) {
    if (x > hi) { return hi; }
    if (x < lo) { return lo; }
    return x;
}
",
    },
    Helper {
        name: "scale",
        deps: &[],
        code: "static F rt_scale(F x, F fa, F fb, F ta, F tb) { return (tb - ta) / (fb - fa) * (x - fa) + ta; }
",
    },
    Helper {
        name: "triangle",
        deps: &["is_lt", "is_gt", "is_eq"],
        code: "static F rt_triangle(F x, F a, F b, F c) {
    if (x != x) { return NAN; }
    if (rt_is_lt(x, a) || rt_is_gt(x, c)) { return 0.0@; }
    if (rt_is_eq(x, b)) { return 1.0@; }
    if (rt_is_lt(x, b)) {
        if (a == -INFINITY) { return 1.0@; }
        return (x - a) / (b - a);
    }
    if (c == INFINITY) { return 1.0@; }
    return (c - x) / (c - b);
}
",
    },
    Helper {
        name: "trapezoid",
        deps: &["is_lt", "is_gt", "is_le", "t_min"],
        code: "static F rt_trapezoid(F x, F a, F b, F c, F d) {
    if (x != x) { return NAN; }
    if (rt_is_lt(x, a) || rt_is_gt(x, d)) { return 0.0@; }
    if (rt_is_lt(x, b)) {
        if (a == -INFINITY) { return 1.0@; }
        return rt_t_min(1.0@, (x - a) / (b - a));
    }
    if (rt_is_le(x, c)) { return 1.0@; }
    if (rt_is_lt(x, d)) {
        if (d == INFINITY) { return 1.0@; }
        return (d - x) / (d - c);
    }
    if (d == INFINITY) { return 1.0@; }
    return 0.0@;
}
",
    },
    Helper {
        name: "rectangle",
        deps: &["is_ge", "is_le"],
        code: "static F rt_rectangle(F x, F start, F end) {
    if (x != x) { return NAN; }
    return (rt_is_ge(x, start) && rt_is_le(x, end)) ? 1.0@ : 0.0@;
}
",
    },
    Helper {
        name: "ramp",
        deps: &["is_eq", "is_lt", "is_le", "is_ge"],
        code: "static F rt_ramp(F x, F start, F end) {
    if (x != x) { return NAN; }
    if (rt_is_eq(start, end)) { return 0.0@; }
    if (rt_is_lt(start, end)) {
        if (rt_is_le(x, start)) { return 0.0@; }
        if (rt_is_ge(x, end)) { return 1.0@; }
        return (x - start) / (end - start);
    }
    if (rt_is_ge(x, start)) { return 0.0@; }
    if (rt_is_le(x, end)) { return 1.0@; }
    return (start - x) / (start - end);
}
",
    },
    Helper {
        name: "discrete",
        deps: &["is_le", "is_ge", "is_eq", "scale"],
        code: "/* A point list (x0, y0, x1, y1, ...), interpolated, constant beyond its ends. */
static F rt_discrete(F x, const F *p, uint32_t n) {
    uint32_t i;
    F px, py;
    if (x != x || n == 0u) { return NAN; }
    if (rt_is_le(x, p[0])) { return p[1]; }
    if (rt_is_ge(x, p[2u * n - 2u])) { return p[2u * n - 1u]; }
    px = p[0];
    py = p[1];
    for (i = 0u; i < n; ++i) {
        F qx = p[2u * i];
        F qy = p[2u * i + 1u];
        if (qx >= x) {
            if (rt_is_eq(x, qx)) { return qy; }
            return rt_scale(x, px, qx, py, qy);
        }
        px = qx;
        py = qy;
    }
    return p[2u * n - 1u];
}
",
    },
    Helper {
        name: "imply_min",
        deps: &[],
        code: "/* y[i] = max(y[i], min(mu[i], w)) over a term's non-zero samples. */
static void rt_imply_min(F *y, const F *mu, uint32_t n, F w) {
    uint32_t i;
    for (i = 0u; i < n; ++i) {
        F v = mu[i] < w ? mu[i] : w;
        y[i] = y[i] > v ? y[i] : v;
    }
}
",
    },
    Helper {
        name: "imply_prod",
        deps: &[],
        code: "/* y[i] = max(y[i], mu[i] w) over a term's non-zero samples. */
static void rt_imply_prod(F *y, const F *mu, uint32_t n, F w) {
    uint32_t i;
    for (i = 0u; i < n; ++i) {
        F v = mu[i] * w;
        y[i] = (y[i] > v || v != v) ? y[i] : v;
    }
}
",
    },
    Helper {
        name: "centroid",
        deps: &[],
        code: "/* The sampled centre of gravity over samples lo..hi (NaN for zero area), summed in
   four interleaved lanes added pairwise at the end, as the Rust module does. */
static F rt_centroid(const F *y, const F *x, uint32_t lo, uint32_t hi) {
    F m[4] = {0.0@, 0.0@, 0.0@, 0.0@};
    F a[4] = {0.0@, 0.0@, 0.0@, 0.0@};
    uint32_t i, j;
    if (lo > hi) { return NAN; }
    for (i = lo; hi - i >= 4u; i += 4u) {
        for (j = 0u; j < 4u; ++j) {
            m[j] += y[i + j] * x[i + j];
            a[j] += y[i + j];
        }
    }
    for (j = 0u; i < hi; ++i, ++j) {
        m[j] += y[i] * x[i];
        a[j] += y[i];
    }
    return ((m[0] + m[1]) + (m[2] + m[3])) / ((a[0] + a[1]) + (a[2] + a[3]));
}
",
    },
    Helper {
        name: "lanes1",
        deps: &[],
        code: "/* Adds a stretch of a sampled centroid's samples that one term covers to its lane
   sums (s[0..4] the moment, s[4..8] the area): sample j is min(r0[j], w0) (rt_imply_min's
   form; the maximum with the +0 the sample starts from changes no bit) at position x[j],
   into lane j % 4; n is a whole number of groups of four and the stretch starts on one,
   as the Rust module's rt::lanes_min. */
static inline void rt_lanes1(F s[8], const F *r0, F w0, const F *x, uint32_t n) {
    F m0 = s[0], m1 = s[1], m2 = s[2], m3 = s[3], a0 = s[4], a1 = s[5], a2 = s[6], a3 = s[7];
    uint32_t i;
    for (i = 0u; i + 4u <= n; i += 4u) {
        const F y0 = r0[i] < w0 ? r0[i] : w0;
        const F y1 = r0[i + 1u] < w0 ? r0[i + 1u] : w0;
        const F y2 = r0[i + 2u] < w0 ? r0[i + 2u] : w0;
        const F y3 = r0[i + 3u] < w0 ? r0[i + 3u] : w0;
        m0 += y0 * x[i]; a0 += y0;
        m1 += y1 * x[i + 1u]; a1 += y1;
        m2 += y2 * x[i + 2u]; a2 += y2;
        m3 += y3 * x[i + 3u]; a3 += y3;
    }
    s[0] = m0; s[1] = m1; s[2] = m2; s[3] = m3; s[4] = a0; s[5] = a1; s[6] = a2; s[7] = a3;
}
",
    },
    Helper {
        name: "lanes2",
        deps: &[],
        code: "/* rt_lanes1 for a stretch two terms cover: sample j is
   max(min(r0[j], w0), min(r1[j], w1)), in that order. */
static inline void rt_lanes2(F s[8], const F *r0, F w0, const F *r1, F w1, const F *x, uint32_t n) {
    F m0 = s[0], m1 = s[1], m2 = s[2], m3 = s[3], a0 = s[4], a1 = s[5], a2 = s[6], a3 = s[7];
    uint32_t i;
    for (i = 0u; i + 4u <= n; i += 4u) {
        const F u0 = r0[i] < w0 ? r0[i] : w0, v0 = r1[i] < w1 ? r1[i] : w1;
        const F u1 = r0[i + 1u] < w0 ? r0[i + 1u] : w0, v1 = r1[i + 1u] < w1 ? r1[i + 1u] : w1;
        const F u2 = r0[i + 2u] < w0 ? r0[i + 2u] : w0, v2 = r1[i + 2u] < w1 ? r1[i + 2u] : w1;
        const F u3 = r0[i + 3u] < w0 ? r0[i + 3u] : w0, v3 = r1[i + 3u] < w1 ? r1[i + 3u] : w1;
        const F y0 = u0 > v0 ? u0 : v0, y1 = u1 > v1 ? u1 : v1;
        const F y2 = u2 > v2 ? u2 : v2, y3 = u3 > v3 ? u3 : v3;
        m0 += y0 * x[i]; a0 += y0;
        m1 += y1 * x[i + 1u]; a1 += y1;
        m2 += y2 * x[i + 2u]; a2 += y2;
        m3 += y3 * x[i + 3u]; a3 += y3;
    }
    s[0] = m0; s[1] = m1; s[2] = m2; s[3] = m3; s[4] = a0; s[5] = a1; s[6] = a2; s[7] = a3;
}
",
    },
    Helper {
        name: "lanes_n",
        deps: &[],
        code: "/* rt_lanes1 for a stretch k terms cover (rows[t], degrees w[t]): sample j is the
   maximum over t < k of min(rows[t][j], w[t]), in that order. */
static inline void rt_lanes_n(F s[8], const F *const *rows, const F *w, uint32_t k, const F *x,
                       uint32_t n) {
    uint32_t i, j, t;
    for (i = 0u; i + 4u <= n; i += 4u) {
        for (j = 0u; j < 4u; ++j) {
            F y = rows[0][i + j] < w[0] ? rows[0][i + j] : w[0];
            for (t = 1u; t < k; ++t) {
                const F v = rows[t][i + j] < w[t] ? rows[t][i + j] : w[t];
                y = y > v ? y : v;
            }
            s[j] += y * x[i + j];
            s[4u + j] += y;
        }
    }
}
",
    },
    Helper {
        name: "lanes_centroid",
        deps: &[],
        code: "/* The centre of gravity from rt_lanes1's (rt_lanes2's, rt_lanes_n's) sums, the lanes added pairwise (NaN for
   zero area). */
static F rt_lanes_centroid(const F s[8]) {
    return ((s[0] + s[1]) + (s[2] + s[3])) / ((s[4] + s[5]) + (s[6] + s[7]));
}
",
    },
    Helper {
        name: "lanes_runs_centroid",
        deps: &[],
        code: "/* rt_lanes_centroid with the sums of closed-form runs (r[0] the moment, r[1] the
   area, from rt_run) added after the lanes, as the Rust module's
   rt::lanes_runs_centroid. */
static inline F rt_lanes_runs_centroid(const F s[8], const F r[2]) {
    return (((s[0] + s[1]) + (s[2] + s[3])) + r[0]) / (((s[4] + s[5]) + (s[6] + s[7])) + r[1]);
}
",
    },
    Helper {
        name: "run_index",
        deps: &[],
        code: "/* Where a run's clip starts (ends) at level v: origin + (v - base) * inverse_slope,
   clamped to lo..hi (NaN to lo) before it is truncated, so the conversion is defined
   (the Rust module's rt::run_index truncates first, saturating, then clamps the
   integer: the same index). */
static inline uint32_t rt_run_index(F v, F base, F inverse_slope, F origin, F lo, F hi) {
    F z = origin + (v - base) * inverse_slope;
    z = z > lo ? z : lo;
    z = z < hi ? z : hi;
    return (uint32_t)z;
}
",
    },
    Helper {
        name: "runs_centroid",
        deps: &[],
        code: "/* The centre of gravity of a pair's output that closed-form runs alone sum (r[0] the
   moment, r[1] the area): rt_lanes_runs_centroid without the lanes, the same bits (its
   lanes are then +0, and +0 + r is r for every r but -0, which a sum from +0 never is),
   as the Rust module's rt::runs_centroid. */
static inline F rt_runs_centroid(const F r[2]) { return r[0] / r[1]; }
",
    },
    Helper {
        name: "crossing",
        deps: &[],
        code: "/* A crossing's constants, one per distinct crossing of the module, shared by the arms
   that find it (the Rust module's rt::Crossing): the left and the right row from sample
   lo, the estimate's g (the rows' own crossing, then the left row's falling line and the
   right row's rising line as base, inverse slope, origin), and the samples lo..hi. */
typedef struct {
    const F *r0;
    const F *r1;
    F g[7];
    uint32_t lo;
    uint32_t hi;
} rt_crossing_consts;

/* The crossing of a stretch two terms cover at their degrees w0, w1, as the Rust
   module's rt::crossing: the first sample c of lo..hi (or hi) at which
   min(r1[c - lo], w1) exceeds min(r0[c - lo], w0), from an estimate on the two lines
   moved a sample at a time to it: exact, the left row being non-increasing and the right
   one non-decreasing there. One copy serves every arm, the constants read from d. */
static uint32_t rt_crossing(F w0, F w1, const rt_crossing_consts *d) {
    const F *r0 = d->r0, *r1 = d->r1;
    const uint32_t lo = d->lo, hi = d->hi;
    const F falls = d->g[3] + (w1 - d->g[1]) * d->g[2];
    const F rises = d->g[6] + (w0 - d->g[4]) * d->g[5];
    F z = falls > d->g[0] ? falls : d->g[0];
    uint32_t c;
    z = (w0 < w1 && rises < z) ? rises : z;
    z = z > (F)lo ? z : (F)lo;
    z = z < (F)hi ? z : (F)hi;
    /* Within lo..=hi already (a NaN estimate is lo): the Rust module's second bound
       only tells its compiler so. */
    c = (uint32_t)z;
    while (c > lo && (r0[c - 1u - lo] < w0 ? r0[c - 1u - lo] : w0) < (r1[c - 1u - lo] < w1 ? r1[c - 1u - lo] : w1)) {
        --c;
    }
    while (c < hi && !((r0[c - lo] < w0 ? r0[c - lo] : w0) < (r1[c - lo] < w1 ? r1[c - lo] : w1))) {
        ++c;
    }
    return c;
}
",
    },
    Helper {
        name: "run_consts",
        deps: &["run_index"],
        code: "/* A closed-form run's constants, one per distinct run of the module, shared by the arms
   that sum it (the Rust module's rt::ClosedRun): the row's maximum, where the clip
   starts and ends as lines (base, inverse slope, origin, lo, hi for rt_run_index; a
   fixed index s as 0, 0, s, s, s), the row's cumulative entries c[j - start] (area,
   moment), the output's positions shifted by one (x[j + 1] is sample j's, the first and
   the last repeated), and the run's default bounds lo, hi (the first
   sample its clip can start at, one past the last it can end at) with the cumulative
   entries there, outer (area and moment at lo, then at hi). */
typedef struct {
    F peak;
    F rise[5];
    F fall[5];
    const F (*c)[2];
    uint32_t start;
    const F *x;
    uint32_t lo;
    uint32_t hi;
    F outer[4];
} rt_run_consts;

/* Adds a closed-form run's moment and area to r at its term's degree w, as the Rust
   module's rt::closed_run: samples p..q at level v = min(w, peak) (their positions' sum
   n (x[p] + x[q - 1]) / 2), the others the row, from its cumulative entries at p and q
   less those at the stretch's ends from, to (outer_start, outer_end: a crossing the run
   starts or ends at, else its default bound; p and q are bounded by them). Samples p and
   q - 1 are at x[p + 1] and x[q]; an empty clip (p == q) reads two finite positions
   there, times n = 0: a zero, which leaves the sums as they are. */
static inline void rt_run_between(F r[2], F w, const rt_run_consts *d, uint32_t from,
                                  const F *outer_start, uint32_t to, const F *outer_end) {
    const F v = w < d->peak ? w : d->peak;
    uint32_t p = rt_run_index(v, d->rise[0], d->rise[1], d->rise[2], d->rise[3], d->rise[4]);
    uint32_t q = rt_run_index(v, d->fall[0], d->fall[1], d->fall[2], d->fall[3], d->fall[4]);
    p = p > from ? p : from;
    q = q < to ? q : to;
    {
        const F n = (F)(q - p);
        const F *before = d->c[p - d->start];
        const F *after = d->c[q - d->start];
        const F clip_x = (F)0.5 * n * (d->x[p + 1u] + d->x[q]);
        r[0] += ((before[1] - outer_start[1]) + v * clip_x) + (after[1] - outer_end[1]);
        r[1] += ((before[0] - outer_start[0]) + v * n) + (after[0] - outer_end[0]);
    }
}
",
    },
    Helper {
        name: "run",
        deps: &["run_consts"],
        code: "/* rt_run_between from sample from to sample to, their cumulative entries read from the
   run's table. One copy serves every arm, the constants read from d. */
static void rt_run(F r[2], F w, const rt_run_consts *d, uint32_t from, uint32_t to) {
    rt_run_between(r, w, d, from, d->c[from - d->start], to, d->c[to - d->start]);
}
",
    },
    Helper {
        name: "run_centroid",
        deps: &["run_consts"],
        code: "/* The centre of gravity of a pair's output that one run alone sums, at its default
   bounds (their entries the static's outer), as the Rust module's rt::run_centroid: the
   bits of rt_run then rt_runs_centroid. */
static F rt_run_centroid(F w, const rt_run_consts *d) {
    F r[2] = {0.0@, 0.0@};
    rt_run_between(r, w, d, d->lo, &d->outer[0], d->hi, &d->outer[2]);
    return r[0] / r[1];
}
",
    },
    Helper {
        name: "crossed_sums",
        deps: &["crossing", "run_consts"],
        code: "/* A crossing of two terms at degrees w0, w1 and the two runs it bounds, left from its
   default start to the crossing and right from the crossing to its default end, added
   to s in that order: the bits of rt_crossing and two rt_run calls. s is the caller's
   local (so that the sums stay in registers between the two runs). */
static inline void rt_crossed_sums(F s[2], F w0, F w1, const rt_crossing_consts *x,
                                   const rt_run_consts *left, const rt_run_consts *right) {
    const uint32_t c = rt_crossing(w0, w1, x);
    rt_run_between(s, w0, left, left->lo, &left->outer[0], c, left->c[c - left->start]);
    rt_run_between(s, w1, right, c, right->c[c - right->start], right->hi, &right->outer[2]);
}
",
    },
    Helper {
        name: "crossed_runs",
        deps: &["crossed_sums"],
        code: "/* rt_crossed_sums into a pair's sums r among its other pieces, as the Rust module's
   rt::crossed_runs, in one call. */
static void rt_crossed_runs(F r[2], F w0, F w1, const rt_crossing_consts *x,
                            const rt_run_consts *left, const rt_run_consts *right) {
    F s[2];
    s[0] = r[0];
    s[1] = r[1];
    rt_crossed_sums(s, w0, w1, x, left, right);
    r[0] = s[0];
    r[1] = s[1];
}
",
    },
    Helper {
        name: "crossed_centroid",
        deps: &["crossed_sums"],
        code: "/* The centre of gravity of a pair's output that a crossing and its two runs alone sum,
   as the Rust module's rt::crossed_centroid: rt_crossed_sums from zero, then
   rt_runs_centroid. */
static F rt_crossed_centroid(F w0, F w1, const rt_crossing_consts *x,
                             const rt_run_consts *left, const rt_run_consts *right) {
    F r[2] = {0.0@, 0.0@};
    rt_crossed_sums(r, w0, w1, x, left, right);
    return r[0] / r[1];
}
",
    },
    Helper {
        name: "linear",
        deps: &[],
        code: "static F rt_linear(F acc, F c, F x) { return acc + c * x; }
",
    },
    Helper {
        name: "sums",
        deps: &[],
        code: "/* The running sums of a weighted output: sum w z and sum w. */
typedef struct { F wz; F w; } rt_sums;
",
    },
    Helper {
        name: "weigh",
        deps: &["sums"],
        code: "static void rt_weigh(rt_sums *s, F w, F z) {
    s->wz += w * z;
    s->w += w;
}
",
    },
    Helper {
        name: "weighted_average",
        deps: &["sums"],
        code: "static F rt_weighted_average(rt_sums s) { return s.wz / s.w; }
",
    },
    Helper {
        name: "weighted_sum",
        deps: &["sums"],
        code: "static F rt_weighted_sum(rt_sums s) { return s.wz; }
",
    },
    Helper {
        name: "cell",
        deps: &["bound"],
        code: "/* The cell of x on a strictly increasing axis and the fraction through it; x
   saturates to the axis's ends, NaN gives a NaN fraction. */
static uint32_t rt_cell(F x, const F *axis, uint32_t len, F *frac) {
    uint32_t i, k = 0u;
    F lo, hi;
    if (len == 0u || x != x) { *frac = NAN; return 0u; }
    lo = axis[0];
    hi = axis[len - 1u];
    x = rt_bound(x, axis[0], axis[len - 1u]);
    for (i = 0u; i + 1u < len; ++i) {
        if (x >= axis[i]) { k = i; lo = axis[i]; hi = axis[i + 1u]; }
    }
    *frac = (x - lo) / (hi - lo);
    return k;
}
",
    },
    Helper {
        name: "cell_uniform",
        deps: &["bound"],
        code: "/* rt_cell on an evenly spaced axis, found with one multiply (scale: cells per unit
   of input), the guess corrected by at most a step either way: rt_cell's answer. */
static uint32_t rt_cell_uniform(F x, const F *axis, uint32_t len, F scale, F *frac) {
    uint32_t k, top;
    F g, lo, hi;
    if (len == 0u || x != x) { *frac = NAN; return 0u; }
    x = rt_bound(x, axis[0], axis[len - 1u]);
    top = len >= 2u ? len - 2u : 0u;
    g = (x - axis[0]) * scale;
    k = g >= (F)top ? top : (g > 0.0@ ? (uint32_t)g : 0u);
    while (k > 0u && x < axis[k]) { --k; }
    while (k < top && x >= axis[k + 1u]) { ++k; }
    if (k + 1u < len) { lo = axis[k]; hi = axis[k + 1u]; } else { lo = axis[0]; hi = axis[len - 1u]; }
    *frac = (x - lo) / (hi - lo);
    return k;
}
",
    },
    Helper {
        name: "interpolate",
        deps: &[],
        code: "/* Multilinear interpolation of a table (row-major nodes, input 0 slowest, outputs
   adjacent) at the given cells, added into out (which starts at zero). */
static void rt_interpolate(const F *values, uint32_t nvalues, const uint32_t *strides,
                           const uint32_t *cells, const F *fracs, uint32_t n, F *out, uint32_t m) {
    uint32_t base = 0u, corner, corners, k, o;
    for (k = 0u; k < n; ++k) { base += cells[k] * strides[k]; }
    corners = n < 32u ? (1u << n) : 0u;
    for (corner = 0u; corner < corners; ++corner) {
        F w = 1.0@;
        uint32_t idx = base;
        for (k = 0u; k < n; ++k) {
            if (((corner >> k) & 1u) == 1u) {
                w *= fracs[k];
                idx += strides[k];
            } else {
                w *= 1.0@ - fracs[k];
            }
        }
        for (o = 0u; o < m; ++o) {
            uint32_t at = idx * m + o;
            if (at < nvalues) { out[o] += w * values[at]; }
        }
    }
}
",
    },
    Helper {
        name: "shape",
        deps: &[],
        code: "/* Twice the area and six times the first moment of a shape clipped at a degree w in
   [0, top], as polynomials in w: area2 = w (a0 + w a1), moment6 = w (m0 + w (m1 + w m2));
   all zero for a lens that does not exist. */
typedef struct { F top; F a0; F a1; F m0; F m1; F m2; } rt_clip;
/* A trapezoid term of a fuzzy partition: its clipped sums, and those of the lens under it
   and its left neighbour. */
typedef struct { rt_clip term; rt_clip lens; } rt_shape;
",
    },
    Helper {
        name: "clip_sums",
        deps: &["shape"],
        code: "/* Adds twice the area and six times the moment of c clipped at w (capped at its top),
   less those of l clipped at v (capped at its top). */
static void rt_clip_sums(F *area2, F *moment6, const rt_clip *c, F w, const rt_clip *l, F v) {
    F cw = w < c->top ? w : c->top, lv = v < l->top ? v : l->top;
    F term_area = cw * (c->a0 + cw * c->a1), term_moment = cw * (c->m0 + cw * (c->m1 + cw * c->m2));
    F lens_area = lv * (l->a0 + lv * l->a1), lens_moment = lv * (l->m0 + lv * (l->m1 + lv * l->m2));
    *area2 += term_area - lens_area;
    *moment6 += term_moment - lens_moment;
}
",
    },
    Helper {
        name: "pairwise_term",
        deps: &["shape", "clip_sums"],
        code: "/* Adds term t clipped at degree d, less the clipped lens it shares with the previous
   term (max(A, B) = A + B - min(A, B)); d becomes the previous degree. A degree that is not
   positive, or NaN, counts as 0. The engine's exact_pairwise slot_sums, one term at a time. */
static void rt_pairwise_term(F *area2, F *moment6, F *previous, F d, const rt_shape *t) {
    F w = d > 0.0@ ? d : 0.0@;
    rt_clip_sums(area2, moment6, &t->term, w, &t->lens, *previous < w ? *previous : w);
    *previous = w;
}
",
    },
    Helper {
        name: "pairwise_centroid",
        deps: &[],
        code: "static F rt_pairwise_centroid(F area2, F moment6) { return moment6 / (3.0@ * area2); }
",
    },
    Helper {
        name: "cell_of",
        deps: &[],
        code: "/* The cell of x (not NaN) among the n ascending breaks of the per-cell plan: 2j for
   the open interval below break j, 2j + 1 for break j itself (a binary search). */
static unsigned rt_cell_of(F x, const F *breaks, unsigned n) {
    unsigned lo = 0u, len = n;
    while (len > 0u) {
        const unsigned half = len / 2u;
        if (breaks[lo + half] < x) {
            lo += half + 1u;
            len -= half + 1u;
        } else {
            len = half;
        }
    }
    return 2u * lo + (lo < n && breaks[lo] == x ? 1u : 0u);
}
",
    },
    Helper {
        name: "grid_bin",
        deps: &[],
        code: "/* The bin of x (not NaN) in a uniform grid from lo with inv_h bins per unit:
   floor((x - lo) * inv_h) within [0, last], non-decreasing in x (capped in the float
   first, so the conversion is one truncation of a value in range). */
static inline unsigned rt_grid_bin(F x, F lo, F inv_h, unsigned last) {
    const F top = (F)last;
    F t = (x - lo) * inv_h;
    t = t > 0.0@ ? t : 0.0@;
    t = t < top ? t : top;
    return (unsigned)t;
}
",
    },
    Helper {
        name: "wide_cell",
        deps: &["cell_of", "grid_bin"],
        code: "/* The wide number of x's cell (x not NaN; the unrolled path's dispatch): the entry
   of x's bin, rt_grid_bin within [0, nbins - 1], which the generator proved is the
   number of every input of the bin, or, in a bin that holds a break (entry 255),
   numbers[] of the cell rt_cell_of finds among the n breaks
   (rust/plan/unrolled/grid.rs). */
static inline unsigned rt_wide_cell(F x, const F *breaks, unsigned n, F lo, F inv_h,
                                    const unsigned char *bins, unsigned nbins,
                                    const unsigned char *numbers) {
    const unsigned q = bins[rt_grid_bin(x, lo, inv_h, nbins - 1u)];
    return q != 255u ? q : numbers[rt_cell_of(x, breaks, n)];
}
",
    },
    Helper {
        name: "direct_bin64",
        deps: &[],
        code: "/* The direct bin of x (the unrolled dispatch's first key; double): floor((x - lo) *
   inv_h) masked to the table (mask + 1 entries, a power of two), as the bits of the sum
   x * inv_h + shift (read through a union, C99 6.5.2.3) shifted right by fraction: the
   generator's shift keeps the sum in one binade, whose rounding to a multiple of
   2^-fraction places the bins' edges. Beyond 2^(51 - fraction) bins from the grid, and for
   an infinite or NaN x, some entry, which rt_in_bin refuses unless x lies in that entry's
   cell (rust/plan/unrolled/direct.rs). With fraction lowered by s and mask raised by s, the
   bin shifted left by s: how the dispatch reads its first axis's bin, in the key's high
   bits. */
static unsigned rt_direct_bin64(F x, F inv_h, F shift, unsigned fraction, unsigned mask) {
    union { F f; uint64_t u; } y;
    y.f = x * inv_h + shift;
    return (unsigned)(y.u >> fraction) & mask;
}
",
    },
    Helper {
        name: "direct_bin32",
        deps: &[],
        code: "/* rt_direct_bin64 for float: beyond 2^(22 - fraction) bins, some entry. */
static unsigned rt_direct_bin32(F x, F inv_h, F shift, unsigned fraction, unsigned mask) {
    union { F f; uint32_t u; } y;
    y.f = x * inv_h + shift;
    return (unsigned)(y.u >> fraction) & mask;
}
",
    },
    Helper {
        name: "in_bin",
        deps: &[],
        code: "/* Whether x lies strictly inside edges, the open interval of the cell a direct bin
   names (0 for NaN, and for an empty interval): the unrolled dispatch's check that the
   bin's cell is x's, so that the pair of bins is the arm's key
   (rust/plan/unrolled/direct.rs). */
static int rt_in_bin(F x, const F edges[2]) { return edges[0] < x && x < edges[1]; }
",
    },
    Helper {
        name: "min_num",
        deps: &[],
        code: "/* The smaller of two numbers that are not NaN: rt_t_min's value on an unrolled
   arm's finite memberships. */
static F rt_min_num(F a, F b) { return a < b ? a : b; }
",
    },
    Helper {
        name: "max_num",
        deps: &[],
        code: "/* The larger of two numbers that are not NaN: rt_s_max's value on an unrolled
   arm's degrees. */
static F rt_max_num(F a, F b) { return a > b ? a : b; }
",
    },
    Helper {
        name: "fired_or_zero",
        deps: &[],
        code: "/* A rule's contribution from its degree d (not NaN, >= 0) under the General test:
   d when it fires (rt_fires, which for such a d is d >= 1e-6), else 0. */
static F rt_fired_or_zero(F d) { return d >= 1e-6@ ? d : 0.0@; }
",
    },
    Helper {
        name: "fired_or_zero_exact",
        deps: &[],
        code: "/* rt_fired_or_zero under GENERAL_EXACT (rt_fires_exact: d > 0). */
static F rt_fired_or_zero_exact(F d) { return d > 0.0@ ? d : 0.0@; }
",
    },
    Helper {
        name: "if_fired",
        deps: &[],
        code: "/* value when m, the largest degree of an output's slots in an unrolled arm (each 0
   or a fired degree), is positive, i.e. some rule fired on the output; else its default. */
static F rt_if_fired(F m, F value, F dflt) { return m > 0.0@ ? value : dflt; }
",
    },
];

/// The helpers of fixed-point modules: `int32_t` Q16.16 (the Rust fixed prelude's
/// operations; integer arithmetic is exact, so C and model agree bit for bit).
pub const FIXED: &[Helper] = &[
    Helper {
        name: "sat",
        deps: &[],
        code: "/* An int64_t saturated into int32_t. */
static int32_t rt_sat(int64_t v) {
    if (v > (int64_t)INT32_MAX) { return INT32_MAX; }
    if (v < (int64_t)INT32_MIN) { return INT32_MIN; }
    return (int32_t)v;
}
",
    },
    Helper {
        name: "add64",
        deps: &[],
        code: "/* Saturating int64_t addition and subtraction. */
static int64_t rt_add64(int64_t a, int64_t b) {
    if (b > 0 && a > INT64_MAX - b) { return INT64_MAX; }
    if (b < 0 && a < INT64_MIN - b) { return INT64_MIN; }
    return a + b;
}
static int64_t rt_sub64(int64_t a, int64_t b) {
    if (b < 0 && a > INT64_MAX + b) { return INT64_MAX; }
    if (b > 0 && a < INT64_MIN + b) { return INT64_MIN; }
    return a - b;
}
",
    },
    Helper {
        name: "mul64",
        deps: &[],
        code: "/* Saturating int64_t multiplication. */
static int64_t rt_mul64(int64_t a, int64_t b) {
    if (a > 0) {
        if (b > 0) { if (a > INT64_MAX / b) { return INT64_MAX; } }
        else if (b < INT64_MIN / a) { return INT64_MIN; }
    } else if (b > 0) {
        if (a < INT64_MIN / b) { return INT64_MIN; }
    } else if (a != 0 && b < INT64_MAX / a) {
        return INT64_MAX;
    }
    return a * b;
}
",
    },
    Helper {
        name: "asr",
        deps: &[],
        code: "/* v >> s rounded towards minus infinity, without shifting a negative value. */
static int64_t rt_asr(int64_t v, int s) {
    return v >= 0 ? v >> s : -((-(v + 1)) >> s) - 1;
}
",
    },
    Helper {
        name: "div_round",
        deps: &["sat", "add64"],
        code: "/* n / d rounded to nearest (ties away from zero), saturated; 0 when d is 0. */
static int32_t rt_div_round(int64_t n, int64_t d) {
    int64_t half = d / 2;
    int64_t biased = ((n < 0) == (d < 0)) ? rt_add64(n, half) : rt_sub64(n, half);
    if (d == 0 || (biased == INT64_MIN && d == -1)) { return 0; }
    return rt_sat(biased / d);
}
",
    },
    Helper {
        name: "t_prod",
        deps: &["sat", "asr"],
        code: "/* The product of two Q16.16 values, rounded to nearest and saturated. */
static int32_t rt_t_prod(int32_t a, int32_t b) {
    return rt_sat(rt_asr((int64_t)a * (int64_t)b + 32768, 16));
}
",
    },
    Helper {
        name: "t_min",
        deps: &[],
        code: "static int32_t rt_t_min(int32_t a, int32_t b) { return a < b ? a : b; }
",
    },
    Helper {
        name: "s_max",
        deps: &[],
        code: "static int32_t rt_s_max(int32_t a, int32_t b) { return a > b ? a : b; }
",
    },
    Helper {
        name: "s_asum",
        deps: &["sat", "t_prod"],
        code: "static int32_t rt_s_asum(int32_t a, int32_t b) {
    return rt_sat((int64_t)a + (int64_t)b - (int64_t)rt_t_prod(a, b));
}
",
    },
    Helper {
        name: "h_not",
        deps: &["sat"],
        code: "static int32_t rt_h_not(int32_t x) { return rt_sat((int64_t)65536 - (int64_t)x); }
",
    },
    Helper {
        name: "h_very",
        deps: &["t_prod"],
        code: "static int32_t rt_h_very(int32_t x) { return rt_t_prod(x, x); }
",
    },
    Helper {
        name: "fires",
        deps: &[],
        code: "/* Whether a rule with degree d fires, under either test: the least positive
   Q16.16 degree (2^-16) is beyond the 1e-6 tolerance, so d > 0 is exact and tolerant. */
static int rt_fires(int32_t d) { return d > 0; }
",
    },
    Helper {
        name: "bound",
        deps: &[],
        code: "static int32_t rt_bound(int32_t x, int32_t lo, int32_t hi) {
    if (x > hi) { return hi; }
    if (x < lo) { return lo; }
    return x;
}
",
    },
    Helper {
        name: "scale",
        deps: &["sat", "mul64", "div_round"],
        code: "/* Linear interpolation of x from [fa, fb] onto [ta, tb], rounded. */
static int32_t rt_scale(int32_t x, int32_t fa, int32_t fb, int32_t ta, int32_t tb) {
    int64_t n = rt_mul64((int64_t)tb - (int64_t)ta, (int64_t)x - (int64_t)fa);
    return rt_sat((int64_t)ta + (int64_t)rt_div_round(n, (int64_t)fb - (int64_t)fa));
}
",
    },
    Helper {
        name: "triangle",
        deps: &["scale"],
        code: "static int32_t rt_triangle(int32_t x, int32_t a, int32_t b, int32_t c) {
    if (x < a || x > c) { return 0; }
    if (x == b) { return 65536; }
    if (x < b) { return rt_scale(x, a, b, 0, 65536); }
    return rt_scale(x, b, c, 65536, 0);
}
",
    },
    Helper {
        name: "trapezoid",
        deps: &["scale"],
        code: "static int32_t rt_trapezoid(int32_t x, int32_t a, int32_t b, int32_t c, int32_t d) {
    if (x < a || x > d) { return 0; }
    if (x < b) { return rt_scale(x, a, b, 0, 65536); }
    if (x <= c) { return 65536; }
    if (x < d) { return rt_scale(x, c, d, 65536, 0); }
    return 0;
}
",
    },
    Helper {
        name: "rectangle",
        deps: &[],
        code: "static int32_t rt_rectangle(int32_t x, int32_t start, int32_t end) {
    return (x >= start && x <= end) ? 65536 : 0;
}
",
    },
    Helper {
        name: "ramp",
        deps: &["scale"],
        code: "static int32_t rt_ramp(int32_t x, int32_t start, int32_t end) {
    if (start == end) { return 0; }
    if (start < end) {
        if (x <= start) { return 0; }
        if (x >= end) { return 65536; }
        return rt_scale(x, start, end, 0, 65536);
    }
    if (x >= start) { return 0; }
    if (x <= end) { return 65536; }
    return rt_scale(x, end, start, 65536, 0);
}
",
    },
    Helper {
        name: "discrete",
        deps: &["scale"],
        code: "/* A point list (x0, y0, x1, y1, ...), interpolated, constant beyond its ends. */
static int32_t rt_discrete(int32_t x, const int32_t *p, uint32_t n) {
    uint32_t i;
    int32_t px, py;
    if (n == 0u) { return 0; }
    if (x <= p[0]) { return p[1]; }
    if (x >= p[2u * n - 2u]) { return p[2u * n - 1u]; }
    px = p[0];
    py = p[1];
    for (i = 0u; i < n; ++i) {
        int32_t qx = p[2u * i];
        int32_t qy = p[2u * i + 1u];
        if (qx >= x) {
            if (qx == x) { return qy; }
            return rt_scale(x, px, qx, py, qy);
        }
        px = qx;
        py = qy;
    }
    return p[2u * n - 1u];
}
",
    },
    Helper {
        name: "imply_min",
        deps: &["s_max", "t_min"],
        code: "static void rt_imply_min(int32_t *y, const int32_t *mu, uint32_t n, int32_t w) {
    uint32_t i;
    for (i = 0u; i < n; ++i) { y[i] = rt_s_max(y[i], rt_t_min(mu[i], w)); }
}
",
    },
    Helper {
        name: "imply_prod",
        deps: &["s_max", "t_prod"],
        code: "static void rt_imply_prod(int32_t *y, const int32_t *mu, uint32_t n, int32_t w) {
    uint32_t i;
    for (i = 0u; i < n; ++i) { y[i] = rt_s_max(y[i], rt_t_prod(mu[i], w)); }
}
",
    },
    Helper {
        name: "centroid",
        deps: &["add64", "div_round"],
        code: "/* The sampled centre of gravity over samples lo..hi, rounded; fallback for zero area. */
static int32_t rt_centroid(const int32_t *y, const int32_t *x, uint32_t lo, uint32_t hi,
                           int32_t fallback) {
    int64_t moment = 0, area = 0;
    uint32_t i;
    for (i = lo; i < hi; ++i) {
        moment = rt_add64(moment, (int64_t)y[i] * (int64_t)x[i]);
        area = rt_add64(area, (int64_t)y[i]);
    }
    return area == 0 ? fallback : rt_div_round(moment, area);
}
",
    },
    Helper {
        name: "linear",
        deps: &["sat", "t_prod"],
        code: "static int32_t rt_linear(int32_t acc, int32_t c, int32_t x) {
    return rt_sat((int64_t)acc + (int64_t)rt_t_prod(c, x));
}
",
    },
    Helper {
        name: "sums",
        deps: &[],
        code: "/* The running sums of a weighted output: sum w z (Q32.32) and sum w (Q16.16). */
typedef struct { int64_t wz; int64_t w; } rt_sums;
",
    },
    Helper {
        name: "weigh",
        deps: &["sums", "add64"],
        code: "static void rt_weigh(rt_sums *s, int32_t w, int32_t z) {
    s->wz = rt_add64(s->wz, (int64_t)w * (int64_t)z);
    s->w = rt_add64(s->w, (int64_t)w);
}
",
    },
    Helper {
        name: "weighted_average",
        deps: &["sums", "div_round"],
        code: "static int32_t rt_weighted_average(rt_sums s) { return rt_div_round(s.wz, s.w); }
",
    },
    Helper {
        name: "weighted_sum",
        deps: &["sums", "div_round"],
        code: "static int32_t rt_weighted_sum(rt_sums s) { return rt_div_round(s.wz, 65536); }
",
    },
    Helper {
        name: "cell",
        deps: &["bound", "div_round"],
        code: "/* The cell of x on a strictly increasing axis and the Q16.16 fraction through it. */
static uint32_t rt_cell(int32_t x, const int32_t *axis, uint32_t len, int32_t *frac) {
    uint32_t i, k = 0u;
    int32_t lo, hi;
    if (len == 0u) { *frac = 0; return 0u; }
    lo = axis[0];
    hi = axis[len - 1u];
    x = rt_bound(x, axis[0], axis[len - 1u]);
    for (i = 0u; i + 1u < len; ++i) {
        if (x >= axis[i]) { k = i; lo = axis[i]; hi = axis[i + 1u]; }
    }
    *frac = rt_div_round(((int64_t)x - (int64_t)lo) * 65536, (int64_t)hi - (int64_t)lo);
    return k;
}
",
    },
    Helper {
        name: "cell_uniform",
        deps: &["bound", "div_round", "mul64", "asr"],
        code: "/* rt_cell on an evenly spaced axis, found with one multiply (scale: cells per unit
   of input in Q16.16), corrected by at most a step either way: rt_cell's answer. */
static uint32_t rt_cell_uniform(int32_t x, const int32_t *axis, uint32_t len, int32_t scale,
                                int32_t *frac) {
    uint32_t k, top;
    int64_t guess;
    int32_t lo, hi;
    if (len == 0u) { *frac = 0; return 0u; }
    x = rt_bound(x, axis[0], axis[len - 1u]);
    top = len >= 2u ? len - 2u : 0u;
    guess = rt_asr(rt_mul64((int64_t)x - (int64_t)axis[0], (int64_t)scale), 32);
    k = guess > (int64_t)top ? top : (guess > 0 ? (uint32_t)guess : 0u);
    while (k > 0u && x < axis[k]) { --k; }
    while (k < top && x >= axis[k + 1u]) { ++k; }
    if (k + 1u < len) { lo = axis[k]; hi = axis[k + 1u]; } else { lo = axis[0]; hi = axis[len - 1u]; }
    *frac = rt_div_round(((int64_t)x - (int64_t)lo) * 65536, (int64_t)hi - (int64_t)lo);
    return k;
}
",
    },
    Helper {
        name: "interpolate",
        deps: &["sat", "t_prod", "h_not"],
        code: "/* Multilinear interpolation of a table (row-major nodes, input 0 slowest, outputs
   adjacent) at the given cells, added into out (which starts at zero). */
static void rt_interpolate(const int32_t *values, uint32_t nvalues, const uint32_t *strides,
                           const uint32_t *cells, const int32_t *fracs, uint32_t n, int32_t *out,
                           uint32_t m) {
    uint32_t base = 0u, corner, corners, k, o;
    for (k = 0u; k < n; ++k) { base += cells[k] * strides[k]; }
    corners = n < 32u ? (1u << n) : 0u;
    for (corner = 0u; corner < corners; ++corner) {
        int32_t w = 65536;
        uint32_t idx = base;
        for (k = 0u; k < n; ++k) {
            if (((corner >> k) & 1u) == 1u) {
                w = rt_t_prod(w, fracs[k]);
                idx += strides[k];
            } else {
                w = rt_t_prod(w, rt_h_not(fracs[k]));
            }
        }
        for (o = 0u; o < m; ++o) {
            uint32_t at = idx * m + o;
            if (at < nvalues) { out[o] = rt_sat((int64_t)out[o] + (int64_t)rt_t_prod(w, values[at])); }
        }
    }
}
",
    },
    Helper {
        name: "trap",
        deps: &[],
        code: "/* An output term of the fixed-point analytic centroid: the trapezoid (l, 0) (b, h)
   (c, h) (r, 0) in the output's position units, h in Q16.16, the edges' runs per unit of
   degree, and the lens (l, 0) (x, y) (r, 0) with the previous term when they overlap. */
typedef struct { int64_t l, x; int32_t y; int64_t r, fall; } rt_trap_lens;
typedef struct {
    int64_t l, b, c, r;
    int32_t h;
    int64_t rise, fall;
    int has_lens;
    rt_trap_lens lens;
} rt_trap;
",
    },
    Helper {
        name: "fx_add",
        deps: &[],
        code: "/* How far an edge of per position units per unit of degree runs at degree d,
   rounded; d and per are non-negative and d is below the edge's height, for which
   generation checked that the product fits. */
static int64_t rt_fx_run(int32_t d, int64_t per) { return ((int64_t)d * per + 32768) >> 16; }
/* Adds twice the area and six times the first moment of (l, 0) (p, m) (q, m) (r, 0),
   0 <= l <= p <= q <= r, 0 < m <= h: at most 2 h (r - l) and 6 h (r - l) r, whose sums
   over the output's terms and lenses generation checked to fit int64_t. */
static void rt_fx_add(int64_t *area2, int64_t *moment6, int64_t l, int64_t p, int64_t q,
                      int64_t r, int32_t m) {
    int64_t du0 = p - l, du1 = q - p, du2 = r - q, mm = (int64_t)m;
    *area2 += mm * (du0 + 2 * du1 + du2);
    *moment6 += mm * (du0 * (l + 2 * p) + 3 * du1 * (p + q) + du2 * (2 * q + r));
}
",
    },
    Helper {
        name: "fx_term",
        deps: &["trap", "fx_add", "t_min"],
        code: "/* Adds term t clipped at degree d, less the clipped lens it shares with the previous
   term (max(A, B) = A + B - min(A, B)); d becomes the previous degree. The clipped edges
   are clamped to the top, so that rounding keeps p <= q. */
static void rt_fx_term(int64_t *area2, int64_t *moment6, int32_t *previous, int32_t d,
                       const rt_trap *t) {
    if (d > 0) {
        if (d >= t->h) {
            rt_fx_add(area2, moment6, t->l, t->b, t->c, t->r, t->h);
        } else {
            int64_t p = t->l + rt_fx_run(d, t->rise), q = t->r - rt_fx_run(d, t->fall);
            if (p > t->b) { p = t->b; }
            if (q < t->c) { q = t->c; }
            rt_fx_add(area2, moment6, t->l, p, q, t->r, d);
        }
        if (t->has_lens && *previous > 0) {
            int32_t m = rt_t_min(*previous, d);
            int64_t cut_a = 0, cut_m = 0;
            if (m >= t->lens.y) {
                rt_fx_add(&cut_a, &cut_m, t->lens.l, t->lens.x, t->lens.x, t->lens.r, t->lens.y);
            } else {
                int64_t left = t->lens.l + rt_fx_run(m, t->rise);
                int64_t right = t->lens.r - rt_fx_run(m, t->lens.fall);
                if (left > t->lens.x) { left = t->lens.x; }
                if (right < t->lens.x) { right = t->lens.x; }
                rt_fx_add(&cut_a, &cut_m, t->lens.l, left, right, t->lens.r, m);
            }
            *area2 -= cut_a;
            *moment6 -= cut_m;
        }
    }
    *previous = d;
}
",
    },
    Helper {
        name: "fx_centroid",
        deps: &["sat", "div_round"],
        code: "/* The centroid from rt_fx_term's sums in Q16.16: origin + num moment6 / (3 area2 den),
   the division rounded once (num / den = 2^(16 - frac); the divisor checked at generation
   to fit, the quotient at most the span); fallback when the area is not positive. */
static int32_t rt_fx_centroid(int64_t area2, int64_t moment6, int32_t origin, int64_t num,
                              int64_t den, int32_t fallback) {
    if (area2 <= 0) { return fallback; }
    return rt_sat((int64_t)origin + (int64_t)rt_div_round(moment6, area2 * (3 * den)) * num);
}
",
    },
    Helper {
        name: "to_q15",
        deps: &["div_round"],
        code: "/* A Q16.16 value as q15 at 2^shift Q16.16 units per q15 unit, rounded, saturated. */
static int16_t rt_to_q15(int32_t v, int shift) {
    int32_t r = rt_div_round((int64_t)v, (int64_t)1 << shift);
    if (r > 32767) { return (int16_t)32767; }
    if (r < -32768) { return (int16_t)-32768; }
    return (int16_t)r;
}
",
    },
];
