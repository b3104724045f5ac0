//! The exact centroid of a piecewise-linear aggregate, free of any sampling resolution.
//!
//! Each piecewise-linear term becomes a polyline over the output range at engine build
//! time. At evaluation the activated terms are clipped (min implication) or scaled
//! (product implication) and combined by maximum; the upper envelope is again
//! piecewise linear, so its area and first moment integrate exactly, interval by
//! interval, between the breakpoints of the terms, their clipping points and the points
//! where two terms cross. This is the general path: an output whose terms overlap only
//! pairwise, as a partition's do, takes the merge-free closed form of
//! [`super::exact_pairwise`] instead.

use super::norm::TNorm;
use super::op;
use super::term::{NamedTerm, Term};

/// A piecewise-linear membership function on `[lo, hi]`: vertices sorted by `x`, linear
/// between neighbours; two vertices with the same `x` make a jump. Only the support is
/// kept (with its bounding zeros); the function is 0 elsewhere in `[lo, hi]`, and an
/// empty list is a term that is 0 throughout.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline {
    /// The vertices `(x, y)`.
    pub points: Vec<(f64, f64)>,
}

/// A piecewise-linear term at unit height on the whole line: its vertices, and its
/// values left of the first and right of the last one.
struct LineShape {
    vertices: Vec<(f64, f64)>,
    left: f64,
    right: f64,
}

impl LineShape {
    /// A triangle (`tops` = its peak) or trapezoid (`tops` = its plateau's ends) rising
    /// from `a` and falling to `d`: an infinite `a` or `d` is a shoulder, 1 out to that
    /// side, as fuzzylite's formulas give.
    fn peaked(a: f64, tops: &[f64], d: f64) -> LineShape {
        let mut vertices = Vec::with_capacity(tops.len() + 2);
        let left = if a == f64::NEG_INFINITY {
            1.0
        } else {
            vertices.push((a, 0.0));
            0.0
        };
        vertices.extend(tops.iter().map(|&t| (t, 1.0)));
        let right = if d == f64::INFINITY {
            1.0
        } else {
            vertices.push((d, 0.0));
            0.0
        };
        LineShape {
            vertices,
            left,
            right,
        }
    }
}

impl Polyline {
    /// The polyline of a piecewise-linear term over `[lo, hi]` (finite, `lo < hi`), or
    /// `None` when the term is not piecewise linear.
    pub fn of_term(term: &NamedTerm, lo: f64, hi: f64) -> Option<Polyline> {
        let h = term.height;
        let LineShape {
            vertices,
            left,
            right,
        } = match term.term {
            Term::Triangle { a, b, c } => LineShape::peaked(a, &[b], c),
            Term::Trapezoid { a, b, c, d } => LineShape::peaked(a, &[b, c], d),
            Term::Rectangle { start, end } => LineShape {
                vertices: vec![(start, 0.0), (start, 1.0), (end, 1.0), (end, 0.0)],
                left: 0.0,
                right: 0.0,
            },
            Term::Ramp { start, end } => {
                let (vertices, left, right) = if start == end {
                    (vec![], 0.0, 0.0)
                } else if start < end {
                    (vec![(start, 0.0), (end, 1.0)], 0.0, 1.0)
                } else {
                    (vec![(end, 1.0), (start, 0.0)], 1.0, 0.0)
                };
                LineShape {
                    vertices,
                    left,
                    right,
                }
            }
            Term::Discrete { ref points } => LineShape {
                left: points.first()?.1,
                right: points.last()?.1,
                vertices: points.clone(),
            },
            _ => return None,
        };
        if vertices.iter().any(|p| !p.0.is_finite()) {
            return None;
        }
        let at = |x: f64| value_at(&vertices, left, right, x);
        let mut points = vec![(lo, h * at(lo))];
        for &(x, y) in &vertices {
            if x > lo && x < hi {
                points.push((x, h * y));
            }
        }
        points.push((hi, h * at(hi)));
        // Keep only the support and its bounding zeros: outside, the term is 0, and a
        // jump exactly at lo or hi does not change an integral.
        let first = points.iter().position(|p| p.1 != 0.0);
        let last = points.iter().rposition(|p| p.1 != 0.0);
        let points = match (first, last) {
            (Some(f), Some(l)) => points[f.saturating_sub(1)..(l + 2).min(points.len())].to_vec(),
            _ => Vec::new(),
        };
        Some(Polyline { points })
    }
}

/// Value of an extended polyline at `x`; at a jump, the value after it (right limit).
fn value_at(v: &[(f64, f64)], left: f64, right: f64, x: f64) -> f64 {
    let Some(first) = v.first() else {
        return left;
    };
    if x < first.0 {
        return left;
    }
    let last = v[v.len() - 1];
    if x >= last.0 {
        return if x == last.0 { last.1 } else { right };
    }
    let j = v.partition_point(|p| p.0 <= x); // first vertex strictly right of x
    let (p0, p1) = (v[j - 1], v[j]);
    p0.1 + (p1.1 - p0.1) * (x - p0.0) / (p1.0 - p0.0)
}

/// One activated term for the exact centroid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActiveTerm {
    /// Index of the term's polyline.
    pub term: usize,
    /// Activation degree.
    pub degree: f64,
    /// `Minimum` clips, `AlgebraicProduct` scales.
    pub implication: TNorm,
}

/// Reusable buffers, so that evaluation does not allocate once they have grown.
#[derive(Clone, Debug, Default)]
pub struct ExactScratch {
    /// The implied (clipped or scaled) polylines, flat; `spans[k]` is term `k`'s range.
    implied: Vec<(f64, f64)>,
    spans: Vec<(usize, usize)>,
    /// The upper envelope of the terms merged so far, and the next one being built:
    /// storage written through a local count (see [`merge_into`]), whose length is only
    /// ever grown.
    envelope: Vec<(f64, f64)>,
    next: Vec<(f64, f64)>,
    /// One degree per term for the closed form of pairwise-overlapping terms
    /// ([`super::exact_pairwise`]), all zero between evaluations.
    pub(super) degrees: Vec<f64>,
}

impl ExactScratch {
    /// Buffers large enough for any evaluation over these outputs' polylines with at most
    /// `max_active` activated terms per output, so that evaluation never allocates.
    ///
    /// The envelope of `k` implied polylines with `v` vertices in all has at most one
    /// distinct abscissa per vertex plus, inside each of the `v - 1` intervals between
    /// them where all `k` are linear, the `k - 1` bends of an upper envelope of lines;
    /// each abscissa holds at most two points (a jump).
    pub fn with_capacity<'a>(
        outputs: impl Iterator<Item = &'a Vec<Polyline>>,
        max_active: usize,
    ) -> ExactScratch {
        // Each implied term has at most twice its vertices (one crossing per segment).
        // Active terms are distinct `(term, implication)` pairs of the two supported
        // implications, so an output has at most twice as many as it has terms.
        let (mut implied, mut envelope, mut terms) = (0, 0, 0);
        for o in outputs {
            terms = terms.max(o.len());
            let longest = o.iter().map(|p| 2 * p.points.len()).max().unwrap_or(0);
            let k = max_active.min(2 * o.len());
            let vertices = longest * k;
            implied = implied.max(vertices);
            let merged = 2 * (vertices + vertices * k.saturating_sub(1)) + 2;
            envelope = envelope.max(merge_bound(merged, longest));
        }
        ExactScratch {
            implied: Vec::with_capacity(implied),
            spans: Vec::with_capacity(max_active),
            envelope: vec![(0.0, 0.0); envelope],
            next: vec![(0.0, 0.0); envelope],
            degrees: vec![0.0; terms],
        }
    }
}

#[cfg(test)]
impl ExactScratch {
    /// Whether every degree slot of the closed form is back at zero.
    pub(super) fn degrees_are_clear(&self) -> bool {
        self.degrees.iter().all(|&d| d == 0.0)
    }
}

/// Whether the exact centroid supports an implication operator.
pub fn supports_implication(t: TNorm) -> bool {
    matches!(t, TNorm::Minimum | TNorm::AlgebraicProduct)
}

/// Adds twice the exact area and six times the first moment of the segment
/// `(u0, v0)`-`(u1, v1)`: the constant factors are applied once, in [`centroid`], so that
/// no division sits in the loop.
#[inline]
fn integrate(area2: &mut f64, moment6: &mut f64, (u0, v0): (f64, f64), (u1, v1): (f64, f64)) {
    let du = u1 - u0;
    *area2 += du * (v0 + v1);
    *moment6 += du * (u0 * (2.0 * v0 + v1) + u1 * (v0 + 2.0 * v1));
}

/// Appends `implication(term(x), w)` as a polyline: scaled vertices for the product;
/// for the minimum, vertices capped at `w` plus the points where the term crosses `w`.
/// A NaN degree behaves as fuzzylite's NaN-ignoring operators make it: no cap under
/// the minimum, no contribution under the product.
fn imply(pts: &[(f64, f64)], a: &ActiveTerm, out: &mut Vec<(f64, f64)>) {
    let w = a.degree;
    if a.implication == TNorm::AlgebraicProduct {
        if !w.is_nan() {
            out.extend(pts.iter().map(|&(x, y)| (x, y * w)));
        }
        return;
    }
    let start = out.len();
    for (j, &(x, y)) in pts.iter().enumerate() {
        if j > 0 {
            let (x0, y0) = pts[j - 1];
            if x > x0 && (y0 - w) * (y - w) < 0.0 {
                out.push((x0 + (w - y0) / (y - y0) * (x - x0), w));
            }
            // A vertex above the cap, between a point at the cap and a next vertex
            // further right (itself at the cap, or preceded by a crossing), lies inside
            // a flat run: leave it out.
            if y > w
                && out.len() > start
                && out[out.len() - 1].1 == w
                && pts.get(j + 1).is_some_and(|p| p.0 > x)
            {
                continue;
            }
        }
        out.push((x, op::min(y, w)));
    }
}

/// One polyline's side of a merge sweep: `next` counts the vertices at or left of the
/// current interval's start `xa`, so that on `[xa, xb]` the polyline is the segment
/// `points[next - 1]`-`points[next]` (0 before the first and after the last vertex).
/// The segment's slope is kept while the sweep stays on it: it is the same division
/// whichever interval asks, so computing it once gives the same bits.
struct Sweep<'a> {
    points: &'a [(f64, f64)],
    next: usize,
    /// `next` for which `slope` holds (`usize::MAX`: none yet).
    slope_of: usize,
    slope: f64,
}

impl<'a> Sweep<'a> {
    #[inline(always)]
    fn new(points: &'a [(f64, f64)]) -> Self {
        Sweep {
            points,
            next: 0,
            slope_of: usize::MAX,
            slope: 0.0,
        }
    }

    /// Moves past the vertices at or left of `xa` and returns the next abscissa
    /// (infinite when there is none).
    #[inline(always)]
    fn advance(&mut self, xa: f64) -> f64 {
        while self.next < self.points.len() && self.points[self.next].0 <= xa {
            self.next += 1;
        }
        match self.points.get(self.next) {
            Some(p) => p.0,
            None => f64::INFINITY,
        }
    }

    /// The two ends `(y(xa+), y(xb-))` of the polyline's piece over `[xa, xb]`, an
    /// interval between consecutive distinct abscissas of the merge, after
    /// [`Sweep::advance`] to `xa`: the segment's own vertex values when the interval is
    /// the whole segment, else the segment interpolated at `xa` and `xb`.
    #[inline(always)]
    fn piece(&mut self, xa: f64, xb: f64) -> (f64, f64) {
        let n = self.next;
        if n == 0 || n == self.points.len() {
            return (0.0, 0.0);
        }
        let (p0, p1) = (self.points[n - 1], self.points[n]);
        if p0.0 == xa && p1.0 == xb {
            (p0.1, p1.1)
        } else {
            if self.slope_of != n {
                self.slope = (p1.1 - p0.1) / (p1.0 - p0.0);
                self.slope_of = n;
            }
            (
                p0.1 + self.slope * (xa - p0.0),
                p0.1 + self.slope * (xb - p0.0),
            )
        }
    }
}

/// Emits the pointwise maximum of two polylines (each sorted by `x`, 0 outside) point
/// by point: one sweep over the merged abscissas, with both polylines linear between
/// neighbours, plus the point where they cross inside an interval; a jump in the maximum
/// becomes two points at the same `x`.
///
/// Where only one polyline has vertices (before the other starts, after the other
/// ends), each interval is a whole segment of it and the other is 0 there: those runs
/// go through [`lone_run`], which emits what the sweep would, without sweeping.
/// Always inlined, so that the caller's point count stays in a register.
#[inline(always)]
pub(super) fn max_merge(a: &[(f64, f64)], b: &[(f64, f64)], mut emit: impl FnMut((f64, f64))) {
    // The last emitted value (NaN: none yet; values are never NaN).
    let mut last = f64::NAN;
    let (a0, b0) = (a[0].0, b[0].0);
    let mut xa = a0.min(b0);
    let (mut sa, mut sb) = (Sweep::new(a), Sweep::new(b));
    // The segments of the polyline that starts first, up to the other's first vertex.
    if a0 < b0 {
        let end = lone_run(a, 1, b0, true, &mut last, &mut emit);
        xa = a[end - 1].0;
    } else if b0 < a0 {
        let end = lone_run(b, 1, a0, false, &mut last, &mut emit);
        xa = b[end - 1].0;
    }
    loop {
        let (na, nb) = (sa.advance(xa), sb.advance(xa));
        // One polyline is done and `xa` is a vertex of the other: the rest is its own.
        if na == f64::INFINITY && sb.next > 0 && b[sb.next - 1].0 == xa {
            lone_run(b, sb.next, f64::INFINITY, false, &mut last, &mut emit);
            return;
        }
        if nb == f64::INFINITY && sa.next > 0 && a[sa.next - 1].0 == xa {
            lone_run(a, sa.next, f64::INFINITY, true, &mut last, &mut emit);
            return;
        }
        let xb = na.min(nb);
        if xb == f64::INFINITY {
            return;
        }
        let (la, lb) = (sa.piece(xa, xb), sb.piece(xa, xb));
        merge_step(xa, xb, la, lb, &mut last, &mut emit);
        xa = xb;
    }
}

/// What the merge emits for the interval `[xa, xb]` on which the polylines are the
/// lines with ends `la` and `lb`: the start of the maximum unless it continues the last
/// point, the crossing if the lines cross inside, and the end.
#[inline(always)]
fn merge_step(
    xa: f64,
    xb: f64,
    la: (f64, f64),
    lb: (f64, f64),
    last: &mut f64,
    emit: &mut impl FnMut((f64, f64)),
) {
    let start = la.0.max(lb.0);
    if *last != start {
        emit((xa, start));
    }
    let (d0, d1) = (la.0 - lb.0, la.1 - lb.1);
    if d0 * d1 < 0.0 {
        let t = d0 / (d0 - d1);
        emit((xa + (xb - xa) * t, la.0 + (la.1 - la.0) * t));
    }
    let end = la.1.max(lb.1);
    emit((xb, end));
    *last = end;
}

/// The merge's steps over the segments `p[j - 1]`-`p[j]` of one polyline, from `j =
/// from` while `p[j].x <= until`, where the other polyline (`p` is the merge's first
/// when `first`) is 0 and has no vertex. Each segment of positive width is then an
/// interval of the sweep, on which this polyline's piece is the segment's own vertex
/// values; zero-width segments (jumps) are intervals of no sweep. Returns the `j` it
/// stopped at.
#[inline(always)]
fn lone_run(
    p: &[(f64, f64)],
    from: usize,
    until: f64,
    first: bool,
    last: &mut f64,
    emit: &mut impl FnMut((f64, f64)),
) -> usize {
    let mut j = from;
    while j < p.len() && p[j].0 <= until {
        let (q0, q1) = (p[j - 1], p[j]);
        if q1.0 > q0.0 {
            let (own, zero) = ((q0.1, q1.1), (0.0, 0.0));
            let (la, lb) = if first { (own, zero) } else { (zero, own) };
            merge_step(q0.0, q1.0, la, lb, last, emit);
        }
        j += 1;
    }
    j
}

/// The centroid of `max_k implication(term_k(x), degree_k)` over the polylines' range,
/// integrated exactly: the implied polylines are merged into their upper envelope one
/// by one (in activation order, which fixes the rounding), and the envelope, piecewise
/// linear, is integrated segment by segment. NaN when the aggregate has zero area (as
/// fuzzylite's `0 / 0`).
pub fn centroid(polylines: &[Polyline], active: &[ActiveTerm], s: &mut ExactScratch) -> f64 {
    s.implied.clear();
    s.spans.clear();
    for a in active {
        let start = s.implied.len();
        imply(&polylines[a.term].points, a, &mut s.implied);
        if s.implied.len() - start >= 2 {
            s.spans.push((start, s.implied.len()));
        } else {
            s.implied.truncate(start);
        }
    }
    match s.spans.len() {
        0 => f64::NAN,
        1 => integral(&s.implied),
        n => {
            let span = |k: usize| &s.implied[s.spans[k].0..s.spans[k].1];
            let mut len = merge_into(span(0), span(1), &mut s.envelope);
            for k in 2..n {
                len = merge_into(&s.envelope[..len], span(k), &mut s.next);
                std::mem::swap(&mut s.envelope, &mut s.next);
            }
            integral(&s.envelope[..len])
        }
    }
}

/// Most points [`max_merge`] emits for polylines of `a` and `b` vertices: up to three
/// (start, crossing, end) per interval between distinct abscissas.
fn merge_bound(a: usize, b: usize) -> usize {
    3 * (a + b)
}

/// Writes the [`max_merge`] of `a` and `b` to the start of `out` and returns how many
/// points it wrote, through a local count rather than `Vec::push` (no length stored
/// and reloaded per point). `out` grows first if it could be too short, which
/// [`ExactScratch::with_capacity`] sizes it never to be.
fn merge_into(a: &[(f64, f64)], b: &[(f64, f64)], out: &mut Vec<(f64, f64)>) -> usize {
    let bound = merge_bound(a.len(), b.len());
    if out.len() < bound {
        out.resize(bound, (0.0, 0.0));
    }
    let mut len = 0;
    max_merge(a, b, |p| {
        out[len] = p;
        len += 1;
    });
    len
}

/// The centroid of a polyline, integrated exactly segment by segment from left to
/// right. NaN for zero area (as fuzzylite's `0 / 0`).
fn integral(points: &[(f64, f64)]) -> f64 {
    let (mut area2, mut moment6) = (0.0, 0.0);
    for w in points.windows(2) {
        integrate(&mut area2, &mut moment6, w[0], w[1]);
    }
    // moment / area = (moment6 / 6) / (area2 / 2).
    moment6 / (3.0 * area2)
}
