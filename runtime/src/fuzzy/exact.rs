//! The exact centroid of a piecewise-linear aggregate, free of any sampling resolution.
//!
//! Each piecewise-linear term becomes a polyline over the output range at engine build
//! time. At evaluation the activated terms are clipped (min implication) or scaled
//! (product implication) and combined by maximum; the upper envelope is again
//! piecewise linear, so its area and first moment integrate exactly, interval by
//! interval, between the breakpoints of the terms, their clipping points and the points
//! where two terms cross.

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

impl Polyline {
    /// The polyline of a piecewise-linear term over `[lo, hi]` (finite, `lo < hi`), or
    /// `None` when the term is not piecewise linear.
    pub fn of_term(term: &NamedTerm, lo: f64, hi: f64) -> Option<Polyline> {
        let h = term.height;
        // Vertices on the whole line, with the values to the left of the first and to
        // the right of the last vertex.
        let (vertices, left, right): (Vec<(f64, f64)>, f64, f64) = match term.term {
            Term::Triangle { a, b, c } => {
                let mut v = Vec::new();
                let left = if a == f64::NEG_INFINITY {
                    1.0
                } else {
                    v.push((a, 0.0));
                    0.0
                };
                v.push((b, 1.0));
                let right = if c == f64::INFINITY {
                    1.0
                } else {
                    v.push((c, 0.0));
                    0.0
                };
                (v, left, right)
            }
            Term::Trapezoid { a, b, c, d } => {
                let mut v = Vec::new();
                let left = if a == f64::NEG_INFINITY {
                    1.0
                } else {
                    v.push((a, 0.0));
                    0.0
                };
                v.push((b, 1.0));
                v.push((c, 1.0));
                let right = if d == f64::INFINITY {
                    1.0
                } else {
                    v.push((d, 0.0));
                    0.0
                };
                (v, left, right)
            }
            Term::Rectangle { start, end } => (
                vec![(start, 0.0), (start, 1.0), (end, 1.0), (end, 0.0)],
                0.0,
                0.0,
            ),
            Term::Ramp { start, end } => {
                if start == end {
                    (vec![], 0.0, 0.0)
                } else if start < end {
                    (vec![(start, 0.0), (end, 1.0)], 0.0, 1.0)
                } else {
                    (vec![(end, 1.0), (start, 0.0)], 1.0, 0.0)
                }
            }
            Term::Discrete { ref points } => {
                let (first, last) = (points.first()?.1, points.last()?.1);
                (points.clone(), first, last)
            }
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
    /// Implied (clipped or scaled) polylines, flat; `spans[k]` is term `k`'s range.
    points: Vec<(f64, f64)>,
    spans: Vec<(usize, usize)>,
    xs: Vec<f64>,
    lines: Vec<(f64, f64)>,
    cuts: Vec<f64>,
}

impl ExactScratch {
    /// Buffers large enough for any evaluation over these outputs' polylines with at most
    /// `max_active` activated terms per output, so that evaluation never allocates.
    pub fn with_capacity<'a>(
        outputs: impl Iterator<Item = &'a Vec<Polyline>>,
        max_active: usize,
    ) -> ExactScratch {
        // Each implied term has at most twice its vertices (one crossing per segment).
        let longest = outputs
            .flat_map(|o| o.iter().map(|p| p.points.len()))
            .max()
            .unwrap_or(0);
        let points = 2 * longest * max_active;
        ExactScratch {
            points: Vec::with_capacity(points),
            spans: Vec::with_capacity(max_active),
            xs: Vec::with_capacity(points),
            lines: Vec::with_capacity(max_active),
            cuts: Vec::with_capacity(2 + max_active * max_active),
        }
    }
}

/// Whether the exact centroid supports an implication operator.
pub fn supports_implication(t: TNorm) -> bool {
    matches!(t, TNorm::Minimum | TNorm::AlgebraicProduct)
}

/// Sorts a short, mostly ordered list (runs of sorted vertices) in place.
fn insertion_sort(v: &mut [f64]) {
    for i in 1..v.len() {
        let x = v[i];
        let mut j = i;
        while j > 0 && v[j - 1] > x {
            v[j] = v[j - 1];
            j -= 1;
        }
        v[j] = x;
    }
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
    for (j, &(x, y)) in pts.iter().enumerate() {
        if j > 0 {
            let (x0, y0) = pts[j - 1];
            if x > x0 && (y0 - w) * (y - w) < 0.0 {
                out.push((x0 + (w - y0) / (y - y0) * (x - x0), w));
            }
        }
        out.push((x, op::min(y, w)));
    }
}

/// The centroid of `max_k implication(term_k(x), degree_k)` over the polylines' range,
/// integrated exactly. NaN when the aggregate has zero area (as fuzzylite's `0 / 0`).
pub fn centroid(polylines: &[Polyline], active: &[ActiveTerm], s: &mut ExactScratch) -> f64 {
    s.points.clear();
    s.spans.clear();
    s.xs.clear();
    for a in active {
        let start = s.points.len();
        imply(&polylines[a.term].points, a, &mut s.points);
        if s.points.len() - start >= 2 {
            s.spans.push((start, s.points.len()));
            s.xs.extend(s.points[start..].iter().map(|p| p.0));
        } else {
            s.points.truncate(start);
        }
    }
    insertion_sort(&mut s.xs);
    s.xs.dedup();

    let (mut area2, mut moment6) = (0.0, 0.0);
    for w in 1..s.xs.len() {
        let (xa, xb) = (s.xs[w - 1], s.xs[w]);
        if xb <= xa {
            continue;
        }
        s.lines.clear();
        for span in s.spans.iter_mut() {
            let (c, end) = *span;
            if xb <= s.points[c].0 || xa >= s.points[end - 1].0 {
                continue;
            }
            // Advance to the segment [p0, p1] with p0.x <= xa < p1.x (the last vertex
            // of a jump at xa, so the right limit).
            let mut c = c;
            while c + 2 < end && s.points[c + 1].0 <= xa {
                c += 1;
            }
            span.0 = c;
            let (p0, p1) = (s.points[c], s.points[c + 1]);
            // Interpolate at both ends; the segment spans the interval.
            let line = if p0.0 == xa && p1.0 == xb {
                (p0.1, p1.1)
            } else {
                let slope = (p1.1 - p0.1) / (p1.0 - p0.0);
                (p0.1 + slope * (xa - p0.0), p0.1 + slope * (xb - p0.0))
            };
            if line.0 > 0.0 || line.1 > 0.0 {
                s.lines.push(line);
            }
        }
        match s.lines.len() {
            0 => {}
            1 => integrate(
                &mut area2,
                &mut moment6,
                (xa, s.lines[0].0),
                (xb, s.lines[0].1),
            ),
            _ => {
                // The envelope bends where two lines cross inside the interval.
                s.cuts.clear();
                s.cuts.push(xa);
                for i in 0..s.lines.len() {
                    for j in i + 1..s.lines.len() {
                        let d0 = s.lines[i].0 - s.lines[j].0;
                        let d1 = s.lines[i].1 - s.lines[j].1;
                        if d0 * d1 < 0.0 {
                            s.cuts.push(xa + (xb - xa) * d0 / (d0 - d1));
                        }
                    }
                }
                s.cuts.push(xb);
                insertion_sort(&mut s.cuts);
                let inv = 1.0 / (xb - xa);
                let lines = &s.lines;
                let envelope = |u: f64| {
                    let t = (u - xa) * inv;
                    lines
                        .iter()
                        .fold(0.0, |m: f64, &(ya, yb)| m.max(ya + (yb - ya) * t))
                };
                let mut p0 = (xa, lines.iter().fold(0.0, |m: f64, l| m.max(l.0)));
                for &u1 in &s.cuts[1..] {
                    let p1 = if u1 == xb {
                        (xb, lines.iter().fold(0.0, |m: f64, l| m.max(l.1)))
                    } else {
                        (u1, envelope(u1))
                    };
                    integrate(&mut area2, &mut moment6, p0, p1);
                    p0 = p1;
                }
            }
        }
    }
    // moment / area = (moment6 / 6) / (area2 / 2).
    moment6 / (3.0 * area2)
}
