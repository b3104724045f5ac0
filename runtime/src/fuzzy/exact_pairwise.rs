//! The exact centroid in closed form for terms that overlap only pairwise, as the
//! terms of a fuzzy partition do (triangles between two-point shoulders).
//!
//! When every term of an output is a trapezoid (a triangle, a shoulder with a jump at
//! the range's end) and only position neighbours overlap, each over an interval where
//! the left one falls and the right one rises, the aggregate of clipped terms is
//! `max(A, B) = A + B - min(A, B)` pair by pair: the area and first moment of each
//! clipped term, less those of the clipped lens `min` of each activated neighbour pair,
//! which is a triangle fixed at build time clipped at the smaller degree. That is exact
//! (no sampling), like the envelope merge, and needs no merge at all.
//!
//! A clipped trapezoid's twice-area and six-times first moment are polynomials in the
//! clip degree (quadratic and cubic, [`ClipSums`]), and so are a clipped lens's; their
//! coefficients are set up per slot at build time, so that [`slot_sums`] takes per slot
//! two minimums and two Horner evaluations, without a branch. The sums are in another
//! order and form than the envelope merge's, so the last bits differ from
//! [`super::exact::centroid`]: both lie within a few epsilons of `max(|lo|, |hi|)` of
//! the exact integral (the rational reference of `tests/pairwise.rs`, 4 000 random
//! partitions: at most 3.1 for this form and for the merge, 2.6 for the corner form this
//! replaced, each worst on ranges far from 0, where the moments about 0 cancel). The
//! polynomial's own cancellation, `m0 + w m1` at a clip near the top, loses at most one
//! bit, since `w (rise + fall) <= r - l`; correctly rounded coefficients were tried and
//! gain nothing, the rounding is in the evaluation. Moments about a point of the range
//! instead of 0 would remove it, at the price of an origin in every caller's API.

use super::exact::{self, ActiveTerm, ExactScratch, Polyline};
use super::norm::TNorm;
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

/// Twice the area and six times the first moment of a shape from `l` to `r` whose sides
/// run `rise` and `fall` per unit of height, clipped at a degree `w` in `[0, top]`, as
/// polynomials in `w`: `area2 = w (a0 + w a1)`, `moment6 = w (m0 + w (m1 + w m2))`, where
/// the clip is the trapezoid `(l, 0) (l + w rise, w) (r - w fall, w) (r, 0)`. Above `top`
/// the clip is the whole shape, so the degree is first capped at `top`. All zero (with
/// `top` zero) for a lens that does not exist: its sums are then zero at every degree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipSums<T = f64> {
    /// The degree at which the clip is the whole shape (its height).
    pub top: T,
    /// `2 (r - l)`.
    pub a0: T,
    /// `-(rise + fall)`.
    pub a1: T,
    /// `3 (r - l) (r + l)`, i.e. `3 (r² - l²)` without its cancellation.
    pub m0: T,
    /// `-3 (l rise + r fall)`.
    pub m1: T,
    /// `(fall - rise) (fall + rise)`, i.e. `fall² - rise²`.
    pub m2: T,
}

impl ClipSums {
    /// No shape: zero sums at every degree.
    pub const NONE: ClipSums = ClipSums {
        top: 0.0,
        a0: 0.0,
        a1: 0.0,
        m0: 0.0,
        m1: 0.0,
        m2: 0.0,
    };

    /// The coefficients of the shape from `l` to `r` with sides `rise` and `fall` per
    /// unit of height, whole at `top`. (Expanding the trapezoid's segment sums
    /// `m (du0 + 2 du1 + du2)` and `m (du0 (l + 2p) + 3 du1 (p + q) + du2 (2q + r))` with
    /// `p = l + w rise`, `q = r - w fall`, `m = w` gives these.)
    fn of(l: f64, r: f64, rise: f64, fall: f64, top: f64) -> ClipSums {
        ClipSums {
            top,
            a0: 2.0 * (r - l),
            a1: -(rise + fall),
            m0: 3.0 * (r - l) * (r + l),
            m1: -3.0 * (l * rise + r * fall),
            m2: (fall - rise) * (fall + rise),
        }
    }

    /// Twice the area and six times the moment of the clip at `w` (not NaN, at least 0,
    /// at most `top`), in Horner form.
    #[inline(always)]
    pub(super) fn at(&self, w: f64) -> [f64; 2] {
        [
            w * (self.a0 + w * self.a1),
            w * (self.m0 + w * (self.m1 + w * self.m2)),
        ]
    }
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
    /// The term's clipped sums as polynomials in its degree (capped at `h`): what
    /// [`slot_sums`] and generated floating-point code evaluate.
    pub term_sums: ClipSums<T>,
    /// The lens's clipped sums as polynomials in `min(previous degree, degree)` (capped
    /// at the lens's `y`), [`ClipSums::NONE`] without a lens.
    pub lens_sums: ClipSums<T>,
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
            term_sums: self.term_sums.try_map(&mut f)?,
            lens_sums: self.lens_sums.try_map(&mut f)?,
        })
    }
}

impl<T: Copy> ClipSums<T> {
    /// The same coefficients converted by `f`, in field order; the first error stops it.
    fn try_map<U, E>(&self, f: &mut impl FnMut(T) -> Result<U, E>) -> Result<ClipSums<U>, E> {
        Ok(ClipSums {
            top: f(self.top)?,
            a0: f(self.a0)?,
            a1: f(self.a1)?,
            m0: f(self.m0)?,
            m1: f(self.m1)?,
            m2: f(self.m2)?,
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
    /// Whether every lens coefficient is finite, so that a lens clipped at degree 0 has
    /// sums of zero (of either sign), which [`slot_sums`] then skips for the first slot.
    zero_lenses_vanish: bool,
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
            let (rise, fall) = ((s.b - s.l) / s.h, (s.r - s.c) / s.h);
            slots.push(Slot {
                shape: s,
                rise,
                fall,
                lens,
                term_sums: ClipSums::of(s.l, s.r, rise, fall, s.h),
                // The lens's sides are the neighbours' edges: this term's rising one and
                // the previous term's falling one.
                lens_sums: lens.map_or(ClipSums::NONE, |lens| {
                    ClipSums::of(lens.l, lens.r, rise, lens.fall, lens.y)
                }),
            });
        }
        let mut slot_of = vec![0; shapes.len()];
        for (k, &t) in order.iter().enumerate() {
            slot_of[t] = k;
        }
        let zero_lenses_vanish = slots.iter().all(|s| {
            let c = s.lens_sums;
            [c.top, c.a0, c.a1, c.m0, c.m1, c.m2]
                .iter()
                .all(|v| v.is_finite())
        });
        Some(PairwiseTerms {
            slots,
            slot_of,
            zero_lenses_vanish,
        })
    }

    /// How many terms the output has (the scratch's degree slots).
    pub(super) fn len(&self) -> usize {
        self.slots.len()
    }

    /// The slot (position order) of term `t`.
    pub(super) fn slot_of(&self, t: usize) -> usize {
        self.slot_of[t]
    }

    /// Per slot (position order) its term's and its lens's clipped sums, when every
    /// coefficient of both is finite (so that either, clipped at degree 0, sums to a zero
    /// of either sign), else `None`: what the cell plan's padded pairs
    /// (`cells/padded.rs`) evaluate, which clip slots that did not fire as well.
    pub(super) fn finite_clip_sums(&self) -> Option<Vec<[ClipSums; 2]>> {
        let finite = |c: &ClipSums| {
            [c.top, c.a0, c.a1, c.m0, c.m1, c.m2]
                .iter()
                .all(|v| v.is_finite())
        };
        self.slots
            .iter()
            .map(|s| {
                (finite(&s.term_sums) && finite(&s.lens_sums)).then_some([s.term_sums, s.lens_sums])
            })
            .collect()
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
///
/// Per slot: the term clipped at its degree, less the lens clipped at the smaller of its
/// and the previous slot's degree (`max(A, B) = A + B - min(A, B)`). A zero degree gives
/// zero sums and so needs no test, nor does a missing lens ([`ClipSums::NONE`]).
/// Generated floating-point code runs the same operations in the same order (the
/// codegen preludes' `pairwise_term`), so its `f64` results are these bits; except that
/// here the first slot's lens is skipped when its coefficients are finite: it is clipped
/// at `min(0, d) = 0`, so its sums are zeros, and `0 + (t - ±0)` is `0 + t` (`+0` for
/// a zero `t` of either sign), the same bits.
#[inline(always)]
pub(super) fn slot_sums(pw: &PairwiseTerms, degrees: &mut [f64], first: usize) -> f64 {
    // Degrees are not NaN here, so the plain minimum is `op::min`.
    let min = |a: f64, b: f64| if a < b { a } else { b };
    let (mut area2, mut moment6) = (0.0, 0.0);
    let mut previous = 0.0;
    let mut slots = pw.slots[first..first + degrees.len()].iter().zip(degrees);
    if pw.zero_lenses_vanish
        && let Some((slot, degree)) = slots.next()
    {
        let d = std::mem::take(degree);
        let [term_area, term_moment] = slot.term_sums.at(min(d, slot.term_sums.top));
        area2 += term_area;
        moment6 += term_moment;
        previous = d;
    }
    for (slot, degree) in slots {
        let d = std::mem::take(degree);
        let [term_area, term_moment] = slot.term_sums.at(min(d, slot.term_sums.top));
        let lens_degree = min(min(previous, d), slot.lens_sums.top);
        let [lens_area, lens_moment] = slot.lens_sums.at(lens_degree);
        area2 += term_area - lens_area;
        moment6 += term_moment - lens_moment;
        previous = d;
    }
    // moment / area = (moment6 / 6) / (area2 / 2).
    moment6 / (3.0 * area2)
}
