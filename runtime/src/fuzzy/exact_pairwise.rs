//! The exact centroid in closed form for terms that overlap only pairwise, as the
//! terms of a fuzzy partition do (triangles between two-point shoulders).
//!
//! When every term of an output is a trapezoid (a triangle, a shoulder with a jump at
//! the range's end) and only position neighbours overlap, each over an interval where
//! the left one falls and the right one rises, the aggregate of clipped terms is
//! `max(A, B) = A + B - min(A, B)` pair by pair: the area and first moment of each
//! clipped term, less those of the clipped lens `min` of each activated neighbour pair,
//! which is a triangle fixed at build time clipped at the smaller degree. That is exact
//! (no sampling), like the envelope merge, and needs no merge at all; the sums are in
//! another order, so the last bits differ from [`super::exact::centroid`].

use super::exact::{self, ActiveTerm, ExactScratch, Polyline};
use super::norm::TNorm;
use super::op;
use std::cmp::Ordering;

/// A trapezoid `(l, 0) (b, h) (c, h) (r, 0)` with `l <= b <= c <= r` and `l < r`;
/// `l == b` or `c == r` is a vertical side (a jump at the range's end). Generic over the
/// number type so that generated code (fcl-codegen) can hold the same shape quantised.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trapezoid<T = f64> {
    /// Where the support starts.
    pub l: T,
    /// Where the top starts.
    pub b: T,
    /// Where the top ends.
    pub c: T,
    /// Where the support ends.
    pub r: T,
    /// The top's height.
    pub h: T,
}

impl Trapezoid {
    /// The trapezoid a polyline is, if it is one: positive values only on one or two
    /// vertices of one height, zeros only at the ends, abscissas strictly increasing.
    fn of(p: &Polyline) -> Option<Trapezoid> {
        let pts = &p.points;
        if pts.len() < 2
            || pts
                .windows(2)
                .any(|w| w[0].0.partial_cmp(&w[1].0) != Some(Ordering::Less))
        {
            return None;
        }
        let first = usize::from(pts[0].1 == 0.0);
        let last = pts.len() - 1 - usize::from(pts[pts.len() - 1].1 == 0.0);
        if first > last || last - first > 1 {
            return None;
        }
        let h = pts[first].1;
        if !(h > 0.0 && h.is_finite()) || pts[last].1 != h {
            return None;
        }
        Some(Trapezoid {
            l: pts[0].0,
            b: pts[first].0,
            c: pts[last].0,
            r: pts[pts.len() - 1].0,
            h,
        })
    }
}

/// The lens of two neighbours: `min` of the left term's falling edge and the right
/// term's rising edge, the triangle `(l, 0) (x, y) (r, 0)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lens<T = f64> {
    /// Where it starts (the right term's `l`).
    pub l: T,
    /// The edges' crossing's abscissa.
    pub x: T,
    /// The edges' crossing's height.
    pub y: T,
    /// Where it ends (the left term's `r`).
    pub r: T,
    /// The left term's `(r - c) / h`, for the lens's right side.
    pub fall: T,
}

/// One term in position order, with what clipping it needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slot<T = f64> {
    /// The term's trapezoid.
    pub shape: Trapezoid<T>,
    /// `(b - l) / h`: a clip at `w` cuts the rising side at `l + w rise`.
    pub rise: T,
    /// `(r - c) / h`: a clip at `w` cuts the falling side at `r - w fall`.
    pub fall: T,
    /// The lens with the previous slot, if their supports overlap.
    pub lens: Option<Lens<T>>,
}

impl<T: Copy> Slot<T> {
    /// The same slot with every number converted by `f` (e.g. printed as a literal).
    pub fn map<U>(&self, mut f: impl FnMut(T) -> U) -> Slot<U> {
        match self.try_map(|v| Ok::<U, std::convert::Infallible>(f(v))) {
            Ok(slot) => slot,
            Err(never) => match never {},
        }
    }

    /// The same slot with every number converted by `f` (e.g. quantised for generated
    /// code), in field order; the first error stops it.
    pub fn try_map<U, E>(&self, mut f: impl FnMut(T) -> Result<U, E>) -> Result<Slot<U>, E> {
        let t = self.shape;
        Ok(Slot {
            shape: Trapezoid {
                l: f(t.l)?,
                b: f(t.b)?,
                c: f(t.c)?,
                r: f(t.r)?,
                h: f(t.h)?,
            },
            rise: f(self.rise)?,
            fall: f(self.fall)?,
            lens: match self.lens {
                Some(lens) => Some(Lens {
                    l: f(lens.l)?,
                    x: f(lens.x)?,
                    y: f(lens.y)?,
                    r: f(lens.r)?,
                    fall: f(lens.fall)?,
                }),
                None => None,
            },
        })
    }
}

/// An output's terms, checked at build time to overlap only pairwise (see the module
/// documentation), so that [`centroid`] can integrate without a merge.
#[derive(Clone, Debug, PartialEq)]
pub struct PairwiseTerms {
    slots: Vec<Slot>,
    /// Per term index, its slot (position order).
    slot_of: Vec<usize>,
}

impl PairwiseTerms {
    /// The pairwise structure of an output's polylines, or `None` when a term is not a
    /// trapezoid or two terms overlap other than as position neighbours whose falling
    /// and rising edges meet.
    pub fn build(polylines: &[Polyline]) -> Option<PairwiseTerms> {
        let shapes: Vec<Trapezoid> = polylines.iter().map(Trapezoid::of).collect::<Option<_>>()?;
        let mut order: Vec<usize> = (0..shapes.len()).collect();
        order.sort_by(|&i, &j| {
            (shapes[i].l, shapes[i].r)
                .partial_cmp(&(shapes[j].l, shapes[j].r))
                .expect("finite")
        });
        let mut slots: Vec<Slot> = Vec::with_capacity(order.len());
        for (k, &t) in order.iter().enumerate() {
            let s = shapes[t];
            // Terms two or more positions apart meet at most in a point.
            if k >= 2 && order[..k - 1].iter().any(|&u| shapes[u].r > s.l) {
                return None;
            }
            let lens = match k.checked_sub(1).map(|p| slots[p].shape) {
                Some(p) if p.r > s.l => {
                    // The overlap [s.l, p.r] lies on p's falling and s's rising edge.
                    if !(p.c <= s.l && p.r <= s.b) {
                        return None;
                    }
                    let (sp, ss) = (p.h / (p.r - p.c), s.h / (s.b - s.l));
                    let t = sp / (sp + ss) * (p.r - s.l);
                    Some(Lens {
                        l: s.l,
                        x: s.l + t,
                        y: ss * t,
                        r: p.r,
                        fall: (p.r - p.c) / p.h,
                    })
                }
                _ => None,
            };
            slots.push(Slot {
                shape: s,
                rise: (s.b - s.l) / s.h,
                fall: (s.r - s.c) / s.h,
                lens,
            });
        }
        let mut slot_of = vec![0; shapes.len()];
        for (k, &t) in order.iter().enumerate() {
            slot_of[t] = k;
        }
        Some(PairwiseTerms { slots, slot_of })
    }

    /// How many terms the output has (the scratch's degree slots).
    pub(super) fn len(&self) -> usize {
        self.slots.len()
    }

    /// The slot (position order) of term `t`.
    pub(super) fn slot_of(&self, t: usize) -> usize {
        self.slot_of[t]
    }

    /// The slots in term order, when the terms are already in position order (as a
    /// partition declares them), else `None`: what generated code, which visits the
    /// terms in order, integrates.
    pub fn in_term_order(&self) -> Option<&[Slot]> {
        self.slot_of
            .iter()
            .enumerate()
            .all(|(t, &k)| t == k)
            .then_some(&self.slots[..])
    }
}

/// Adds twice the area and six times the first moment of the trapezoid `(l, 0) (p, m)
/// (q, m) (r, 0)`, segment by segment as [`exact`]'s integration does.
#[inline(always)]
fn trapezoid(sums: &mut (f64, f64), l: f64, p: f64, q: f64, r: f64, m: f64) {
    let (du0, du1, du2) = (p - l, q - p, r - q);
    sums.0 += m * (du0 + 2.0 * du1 + du2);
    sums.1 += m * (du0 * (l + 2.0 * p) + 3.0 * du1 * (p + q) + du2 * (2.0 * q + r));
}

/// The exact centroid of `max_k min(term_k, degree_k)` when every activated term is
/// under the minimum with a positive, non-NaN degree and appears once; otherwise (and
/// for outputs without a pairwise structure) [`exact::centroid`]'s envelope merge. NaN
/// for zero area.
pub fn centroid(
    pairwise: Option<&PairwiseTerms>,
    polylines: &[Polyline],
    active: &[ActiveTerm],
    s: &mut ExactScratch,
) -> f64 {
    match pairwise {
        Some(pw) if !active.is_empty() => match closed_form(pw, active, &mut s.degrees) {
            Some(c) => c,
            None => exact::centroid(polylines, active, s),
        },
        _ => exact::centroid(polylines, active, s),
    }
}

/// The closed-form centroid over `degrees` (one zeroed slot per term, left zeroed), or
/// `None` when an activated term does not qualify.
fn closed_form(pw: &PairwiseTerms, active: &[ActiveTerm], degrees: &mut Vec<f64>) -> Option<f64> {
    if degrees.len() < pw.len() {
        degrees.resize(pw.len(), 0.0);
    }
    let (mut lo, mut hi) = (usize::MAX, 0);
    let mut ok = true;
    for a in active {
        let k = pw.slot_of[a.term];
        if a.implication != TNorm::Minimum
            || a.degree.partial_cmp(&0.0) != Some(Ordering::Greater)
            || degrees[k] != 0.0
        {
            ok = false;
            break;
        }
        degrees[k] = a.degree;
        lo = lo.min(k);
        hi = hi.max(k);
    }
    if !ok {
        for a in active {
            degrees[pw.slot_of[a.term]] = 0.0;
        }
        return None;
    }
    Some(slot_sums(pw, &mut degrees[lo..=hi], lo))
}

/// The closed-form centroid of the slots `first..first + degrees.len()` clipped at
/// `degrees` (in slot order; zero: not activated, every other degree positive and not
/// NaN), which it sets back to zero. NaN for zero area.
pub(super) fn slot_sums(pw: &PairwiseTerms, degrees: &mut [f64], first: usize) -> f64 {
    let mut sums = (0.0, 0.0);
    let mut previous = 0.0;
    for (slot, degree) in pw.slots[first..first + degrees.len()].iter().zip(degrees) {
        let d = std::mem::take(degree);
        if d > 0.0 {
            let t = slot.shape;
            if d >= t.h {
                trapezoid(&mut sums, t.l, t.b, t.c, t.r, t.h);
            } else {
                trapezoid(
                    &mut sums,
                    t.l,
                    t.l + d * slot.rise,
                    t.r - d * slot.fall,
                    t.r,
                    d,
                );
            }
            if let Some(lens) = slot.lens.filter(|_| previous > 0.0) {
                // max(A, B) = A + B - min(A, B): take the clipped lens off again.
                let m = op::min(previous, d);
                let mut cut = (0.0, 0.0);
                if m >= lens.y {
                    trapezoid(&mut cut, lens.l, lens.x, lens.x, lens.r, lens.y);
                } else {
                    // The lens's sides are the neighbours' edges: cut where they reach m.
                    let (left, right) = (lens.l + m * slot.rise, lens.r - m * lens.fall);
                    trapezoid(&mut cut, lens.l, left, right, lens.r, m);
                }
                sums.0 -= cut.0;
                sums.1 -= cut.1;
            }
        }
        previous = d;
    }
    // moment / area = (moment6 / 6) / (area2 / 2).
    sums.1 / (3.0 * sums.0)
}
