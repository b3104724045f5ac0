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
/// between neighbours; two vertices with the same `x` make a jump. The first vertex is at
/// `lo`, the last at `hi`.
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
        // A jump exactly at lo or hi does not change an integral; interior jumps were kept.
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
    xs: Vec<f64>,
    cursors: Vec<usize>,
    lines: Vec<(f64, f64)>,
    cuts: Vec<f64>,
}

/// Whether the exact centroid supports an implication operator.
pub fn supports_implication(t: TNorm) -> bool {
    matches!(t, TNorm::Minimum | TNorm::AlgebraicProduct)
}

/// The centroid of `max_k implication(term_k(x), degree_k)` over the polylines' range,
/// integrated exactly. NaN when the aggregate has zero area (as fuzzylite's `0 / 0`).
pub fn centroid(polylines: &[Polyline], active: &[ActiveTerm], s: &mut ExactScratch) -> f64 {
    s.xs.clear();
    for a in active {
        let pts = &polylines[a.term].points;
        for (k, &(x, y)) in pts.iter().enumerate() {
            s.xs.push(x);
            if a.implication == TNorm::Minimum
                && let Some(&(x1, y1)) = pts.get(k + 1)
                && x1 > x
                && (y - a.degree) * (y1 - a.degree) < 0.0
            {
                s.xs.push(x + (a.degree - y) / (y1 - y) * (x1 - x));
            }
        }
    }
    s.xs.sort_unstable_by(f64::total_cmp);
    s.xs.dedup();
    s.cursors.clear();
    s.cursors.resize(active.len(), 0);

    let (mut area, mut moment) = (0.0, 0.0);
    for w in 1..s.xs.len() {
        let (xa, xb) = (s.xs[w - 1], s.xs[w]);
        if xb <= xa {
            continue;
        }
        s.lines.clear();
        for (k, a) in active.iter().enumerate() {
            let pts = &polylines[a.term].points;
            let c = &mut s.cursors[k];
            while *c + 2 < pts.len() && pts[*c + 1].0 <= xa {
                *c += 1;
            }
            let (p0, p1) = (pts[*c], pts[*c + 1]);
            if p1.0 <= p0.0 {
                continue;
            }
            let slope = (p1.1 - p0.1) / (p1.0 - p0.0);
            let (mut ya, mut yb) = (p0.1 + slope * (xa - p0.0), p0.1 + slope * (xb - p0.0));
            match a.implication {
                TNorm::AlgebraicProduct => {
                    ya *= a.degree;
                    yb *= a.degree;
                }
                _ => {
                    ya = op::min(ya, a.degree);
                    yb = op::min(yb, a.degree);
                }
            }
            if ya > 0.0 || yb > 0.0 {
                s.lines.push((ya, yb));
            }
        }
        if s.lines.is_empty() {
            continue;
        }
        s.cuts.clear();
        s.cuts.push(xa);
        s.cuts.push(xb);
        for i in 0..s.lines.len() {
            for j in i + 1..s.lines.len() {
                let d0 = s.lines[i].0 - s.lines[j].0;
                let d1 = s.lines[i].1 - s.lines[j].1;
                if d0 * d1 < 0.0 {
                    s.cuts.push(xa + (xb - xa) * d0 / (d0 - d1));
                }
            }
        }
        s.cuts.sort_unstable_by(f64::total_cmp);
        let envelope = |u: f64, lines: &[(f64, f64)]| {
            let t = (u - xa) / (xb - xa);
            lines
                .iter()
                .fold(0.0, |m: f64, &(ya, yb)| m.max(ya + (yb - ya) * t))
        };
        let mut u0 = s.cuts[0];
        let mut v0 = envelope(u0, &s.lines);
        for &u1 in &s.cuts[1..] {
            let v1 = envelope(u1, &s.lines);
            let du = u1 - u0;
            area += 0.5 * du * (v0 + v1);
            moment += du * (u0 * (2.0 * v0 + v1) + u1 * (v0 + 2.0 * v1)) / 6.0;
            (u0, v0) = (u1, v1);
        }
    }
    moment / area
}
