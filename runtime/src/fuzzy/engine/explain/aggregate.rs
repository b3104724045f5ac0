//! An output's aggregated fuzzy set as breakpoints `(x, μ)`.
//!
//! Exact when it can be: under maximum aggregation with min (clip) or product (scale)
//! implication, the aggregate of piecewise-linear terms is piecewise linear, with
//! breakpoints at the terms' vertices, the clipping points and the points where two
//! implied terms cross; between two of those every implied term is linear, so the
//! maximum is too. Otherwise (curved terms, another aggregation or implication, terms
//! that read the inputs) the aggregate is sampled at [`AGGREGATE_SAMPLES`] evenly spaced points
//! with the engine's own aggregate, and says so.

use super::super::{Activated, Engine};
use crate::fuzzy::exact::Polyline;
use crate::fuzzy::norm::{SNorm, TNorm};

/// Points of a sampled aggregate, ends included.
pub const AGGREGATE_SAMPLES: usize = 201;

/// An output's aggregated fuzzy set over its range.
#[derive(Clone, Debug, PartialEq)]
pub struct Aggregate {
    /// The breakpoints, by increasing `x` (two with the same `x` are a jump), linear in
    /// between, from the range's lower end to its upper end.
    pub points: Vec<Breakpoint>,
    /// Whether the points are the exact aggregate or samples of it.
    pub source: AggregateSource,
}

/// One point of an aggregate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Breakpoint {
    /// Where on the output's range.
    pub x: f64,
    /// The aggregate's membership there.
    pub mu: f64,
}

/// How an [`Aggregate`]'s points were found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AggregateSource {
    /// The exact piecewise-linear aggregate: linear between the points.
    Exact,
    /// The engine's aggregate at evenly spaced points (curved terms, or operators under
    /// which the aggregate is not piecewise linear): an approximation between them.
    Sampled,
}

/// The aggregate of output `o` after an evaluation, or `None` for a weighted
/// defuzzifier or an unbounded range.
pub(super) fn aggregate(engine: &Engine, o: usize) -> Option<Aggregate> {
    let out = &engine.system.outputs[o];
    let (lo, hi) = (out.min, out.max);
    if !(out.defuzzifier.is_integral() && lo.is_finite() && hi.is_finite() && lo < hi) {
        return None;
    }
    let list = &engine.activated[o];
    if let Some(points) = exact(engine, o, list) {
        return Some(Aggregate {
            points,
            source: AggregateSource::Exact,
        });
    }
    let points = (0..AGGREGATE_SAMPLES)
        .map(|i| {
            let x = if i == AGGREGATE_SAMPLES - 1 {
                hi
            } else {
                lo + (hi - lo) * i as f64 / (AGGREGATE_SAMPLES - 1) as f64
            };
            Breakpoint {
                x,
                mu: engine.aggregate_at(out, list, x),
            }
        })
        .collect();
    Some(Aggregate {
        points,
        source: AggregateSource::Sampled,
    })
}

/// The exact aggregate, or `None` when it is not piecewise linear.
fn exact(engine: &Engine, o: usize, list: &[Activated]) -> Option<Vec<Breakpoint>> {
    let out = &engine.system.outputs[o];
    if !list.is_empty() && out.aggregation != Some(SNorm::Maximum) {
        return None;
    }
    let mut implied = Vec::with_capacity(list.len());
    for a in list {
        let polyline = Polyline::of_term(&out.terms[a.term], out.min, out.max)?;
        implied.push(imply(&polyline.points, a.implication?, a.degree)?);
    }
    Some(envelope(&implied, out.min, out.max))
}

/// A polyline clipped at (minimum) or scaled by (product) `w`; `None` for other
/// implications, whose result is not piecewise linear.
fn imply(points: &[(f64, f64)], implication: TNorm, w: f64) -> Option<Vec<(f64, f64)>> {
    match implication {
        TNorm::AlgebraicProduct => Some(points.iter().map(|&(x, y)| (x, y * w)).collect()),
        TNorm::Minimum => {
            let mut clipped = Vec::with_capacity(2 * points.len());
            for (k, &(x, y)) in points.iter().enumerate() {
                if k > 0 {
                    let (x0, y0) = points[k - 1];
                    if x > x0 && (y0 - w) * (y - w) < 0.0 {
                        clipped.push((x0 + (w - y0) * (x - x0) / (y - y0), w));
                    }
                }
                clipped.push((x, y.min(w)));
            }
            Some(clipped)
        }
        _ => None,
    }
}

/// The value of a polyline (0 outside its points) just left and just right of `x`.
fn limits(points: &[(f64, f64)], x: f64) -> (f64, f64) {
    let interpolate = |j: usize| {
        let ((x0, y0), (x1, y1)) = (points[j - 1], points[j]);
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    };
    let (Some(first), Some(last)) = (points.first(), points.last()) else {
        return (0.0, 0.0);
    };
    let left = if x <= first.0 || x > last.0 {
        0.0
    } else {
        interpolate(points.partition_point(|p| p.0 < x))
    };
    let right = if x < first.0 || x >= last.0 {
        0.0
    } else {
        interpolate(points.partition_point(|p| p.0 <= x))
    };
    (left, right)
}

/// The maximum of the implied polylines on `[lo, hi]` as breakpoints.
fn envelope(implied: &[Vec<(f64, f64)>], lo: f64, hi: f64) -> Vec<Breakpoint> {
    let mut xs: Vec<f64> = implied
        .iter()
        .flatten()
        .map(|p| p.0)
        .filter(|&x| x > lo && x < hi)
        .chain([lo, hi])
        .collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    // Between two neighbouring abscissae every implied term is linear: add where two
    // of them cross.
    let mut crossings = Vec::new();
    for w in xs.windows(2) {
        let (a, b) = (w[0], w[1]);
        let ends: Vec<(f64, f64)> = implied
            .iter()
            .map(|p| (limits(p, a).1, limits(p, b).0))
            .collect();
        for (i, &(ai, bi)) in ends.iter().enumerate() {
            for &(aj, bj) in &ends[i + 1..] {
                let (da, db) = (ai - aj, bi - bj);
                if da * db < 0.0 {
                    crossings.push(a + (b - a) * da / (da - db));
                }
            }
        }
    }
    xs.extend(crossings);
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let max_of = |x: f64| {
        implied.iter().fold((0.0f64, 0.0f64), |(l, r), p| {
            let (pl, pr) = limits(p, x);
            (l.max(pl), r.max(pr))
        })
    };
    let mut points = Vec::with_capacity(xs.len() + 4);
    for &x in &xs {
        let (left, right) = max_of(x);
        if x == lo {
            points.push(Breakpoint { x, mu: right });
        } else if x == hi {
            points.push(Breakpoint { x, mu: left });
        } else {
            points.push(Breakpoint { x, mu: left });
            if right != left {
                points.push(Breakpoint { x, mu: right });
            }
        }
    }
    simplify(points)
}

/// Drops the points that lie on the line through their neighbours.
fn simplify(points: Vec<Breakpoint>) -> Vec<Breakpoint> {
    let mut kept: Vec<Breakpoint> = Vec::with_capacity(points.len());
    for (k, &p) in points.iter().enumerate() {
        if let (Some(&a), Some(&b)) = (kept.last(), points.get(k + 1))
            && a.x < p.x
            && p.x < b.x
        {
            let cross = (p.mu - a.mu) * (b.x - a.x) - (b.mu - a.mu) * (p.x - a.x);
            let scale = (b.x - a.x) * (1.0 + a.mu.abs().max(b.mu.abs()));
            if cross.abs() <= 1e-12 * scale {
                continue;
            }
        }
        kept.push(p);
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_adds_the_crossings_and_keeps_jumps() {
        let tri = [(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)];
        assert_eq!(
            imply(&tri, TNorm::Minimum, 0.5).unwrap(),
            [(0.0, 0.0), (0.5, 0.5), (1.0, 0.5), (1.5, 0.5), (2.0, 0.0)]
        );
        let rect = [(1.0, 0.0), (1.0, 1.0), (2.0, 1.0), (2.0, 0.0)];
        assert_eq!(limits(&rect, 1.0), (0.0, 1.0));
        assert_eq!(limits(&rect, 2.0), (1.0, 0.0));
        assert_eq!(limits(&rect, 1.5), (1.0, 1.0));
    }

    #[test]
    fn the_envelope_of_two_clipped_triangles_has_their_crossing() {
        // Triangles (0,1,2) clipped at 0.6 and (1,2,3) clipped at 0.3.
        let a = imply(&[(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)], TNorm::Minimum, 0.6).unwrap();
        let b = imply(&[(1.0, 0.0), (2.0, 1.0), (3.0, 0.0)], TNorm::Minimum, 0.3).unwrap();
        let env = envelope(&[a, b], 0.0, 3.0);
        let xy: Vec<(f64, f64)> = env.iter().map(|p| (p.x, p.mu)).collect();
        // Up to 0.6 at x = 0.6, flat to x = 1.4, down to 0.3 at x = 1.7 (the first
        // triangle's falling side meets the second's clip), flat to 2.7, down to 0 at 3.
        let expected = [
            (0.0, 0.0),
            (0.6, 0.6),
            (1.4, 0.6),
            (1.7, 0.3),
            (2.7, 0.3),
            (3.0, 0.0),
        ];
        assert_eq!(xy.len(), expected.len(), "{xy:?}");
        for ((x, y), (ex, ey)) in xy.iter().zip(expected) {
            assert!((x - ex).abs() < 1e-12 && (y - ey).abs() < 1e-12, "{xy:?}");
        }
    }
}
