//! A listed membership as one fixed formula on a cell, chosen at build time.
//!
//! Within most cells of an input each listed term's membership takes one branch of its
//! formula for every `x` in the cell: a triangle's rising or falling edge, a two-point
//! `Discrete`'s interpolation or one of its end values. The plan then computes that
//! branch alone, with the general formula's operations on the same operands, so the same
//! bits, without the NaN test, the tolerance comparisons and the branches that pick it
//! (which, for random inputs, the processor mispredicts). A cell where a branch could
//! change inside it (the cells within fuzzylite's 1e-6 `is_eq` tolerance of a vertex, a
//! shape other than those) keeps the general formula.
//!
//! The cells are cut at each vertex's margin as well ([`branch_breaks`]), so that only
//! those narrow cells around the vertices keep the general formulas.
//!
//! The branch is proved from the cell's ends alone: fuzzylite's tests compare `x - v`
//! with `MACHEPS`, and rounding is monotone, so `|x - v| >= MACHEPS` holds for every `x`
//! beyond an end `e` when it holds for `e` itself.

use super::super::op::MACHEPS;
use super::super::term::{NamedTerm, Term, TermContext, edge_margin};

/// One listed term's membership on a cell, height included (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Piece {
    /// `height * ((x - a) / span)`: a triangle's rising edge, `span = b - a`.
    Rise {
        /// The edge's foot `a`.
        a: f64,
        /// `b - a`.
        span: f64,
        /// The term's height.
        height: f64,
    },
    /// `height * ((c - x) / span)`: a triangle's falling edge, `span = c - b`.
    Fall {
        /// The edge's foot `c`.
        c: f64,
        /// `c - b`.
        span: f64,
        /// The term's height.
        height: f64,
    },
    /// `height * (slope * (x - x0) + y0)`: a two-point `Discrete` between its points, as
    /// fuzzylite's `scale` computes it (`slope = (y1 - y0) / (x1 - x0)`).
    Scale {
        /// The slope, computed as the general formula computes it.
        slope: f64,
        /// The first point's abscissa.
        x0: f64,
        /// The first point's value.
        y0: f64,
        /// The term's height.
        height: f64,
    },
    /// The same value throughout the cell (height applied).
    Constant(f64),
}

impl Piece {
    /// The membership at `x` (in the cell the piece was built for, not NaN).
    #[inline(always)]
    pub fn at(self, x: f64) -> f64 {
        match self {
            Piece::Rise { a, span, height } => height * ((x - a) / span),
            Piece::Fall { c, span, height } => height * ((c - x) / span),
            Piece::Scale {
                slope,
                x0,
                y0,
                height,
            } => height * (slope * (x - x0) + y0),
            Piece::Constant(v) => v,
        }
    }

    /// The piece of `term` on the cell `(lo, hi)` (open; an infinite end includes the
    /// infinity), or on the single point `lo` when `lo == hi`; `None` when no single
    /// branch of the formula is proved to hold throughout.
    pub fn of(term: &NamedTerm, lo: f64, hi: f64) -> Option<Piece> {
        // Parameters that follow inputs (jFuzzyLogic's on-line variables) change at every
        // evaluation: no branch is proved at build time.
        if term.has_variable_parameters() {
            return None;
        }
        let h = term.height;
        if lo == hi {
            // A break: one point, whose membership is a constant (for the shapes that
            // read no other variable).
            return matches!(term.term, Term::Triangle { .. } | Term::Discrete { .. })
                .then(|| Piece::Constant(term.membership(lo, TermContext::EMPTY)));
        }
        let cell = Cell { lo, hi };
        match term.term {
            Term::Triangle { a, b, c } => {
                if cell.below(a) || cell.above(c) {
                    return Some(Piece::Constant(h * 0.0));
                }
                if !(cell.not_below(a) && cell.not_above(c) && cell.apart(b)) {
                    return None;
                }
                if hi <= b {
                    Some(if a == f64::NEG_INFINITY {
                        Piece::Constant(h * 1.0)
                    } else {
                        Piece::Rise {
                            a,
                            span: b - a,
                            height: h,
                        }
                    })
                } else if c == f64::INFINITY {
                    Some(Piece::Constant(h * 1.0))
                } else {
                    Some(Piece::Fall {
                        c,
                        span: c - b,
                        height: h,
                    })
                }
            }
            Term::Discrete { ref points } if points.len() == 2 && points[0].0 < points[1].0 => {
                let ((x0, y0), (x1, y1)) = (points[0], points[1]);
                // fuzzylite: `is_le(x, x0)` gives y0, `is_ge(x, x1)` gives y1, else the
                // interpolation.
                if hi <= x0 {
                    Some(Piece::Constant(h * y0))
                } else if !(lo >= x0 && cell.apart(x0)) {
                    None
                } else if lo >= x1 {
                    Some(Piece::Constant(h * y1))
                } else if hi <= x1 && cell.apart(x1) {
                    Some(Piece::Scale {
                        slope: (y1 - y0) / (x1 - x0),
                        x0,
                        y0,
                        height: h,
                    })
                } else {
                    None
                }
            }
            _ => None,
        }
    }
}

/// A [`Piece`] as one formula for every shape, `height * ((x - at) * by / over + plus)`,
/// so that a cell's memberships are computed without a `match` per listed term (whose
/// branch, for random inputs, the processor mispredicts). For a finite `x` it gives the
/// piece's bits, except that a zero may come out as `+0` where the piece gives `-0`:
/// - `Rise`: `(x - a) * 1 / span + 0` is `(x - a) / span`;
/// - `Fall`: `(x - c) * -1` is `c - x` (rounding is symmetric), then `/ span + 0`;
/// - `Scale`: `(x - x0) * slope / 1 + y0` is `slope * (x - x0) + y0`;
/// - `Constant(v)`: `(x - 0) * 0 / 1 + v` is `v` (`±0 + v`), height 1.
///
/// A zero membership of either sign gives a rule degree of zero or below, under the
/// minimum as under the product, which fires nothing, so the plan's outputs keep their
/// bits. An infinite `x` (where `x * 0` is NaN) takes [`Piece::at`] instead.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine {
    at: f64,
    by: f64,
    over: f64,
    plus: f64,
    height: f64,
}

impl Affine {
    /// The formula of `piece`.
    pub fn of(piece: Piece) -> Affine {
        let (at, by, over, plus, height) = match piece {
            Piece::Rise { a, span, height } => (a, 1.0, span, 0.0, height),
            Piece::Fall { c, span, height } => (c, -1.0, span, 0.0, height),
            Piece::Scale {
                slope,
                x0,
                y0,
                height,
            } => (x0, slope, 1.0, y0, height),
            Piece::Constant(v) => (0.0, 0.0, 1.0, v, 1.0),
        };
        Affine {
            at,
            by,
            over,
            plus,
            height,
        }
    }

    /// A membership of 0: what pads a cell's row to the input's widest cell.
    pub const ZERO: Affine = Affine {
        at: 0.0,
        by: 0.0,
        over: 1.0,
        plus: 0.0,
        height: 1.0,
    };

    /// The membership at a finite `x` of the piece's cell.
    #[inline(always)]
    pub fn at(&self, x: f64) -> f64 {
        self.height * ((x - self.at) * self.by / self.over + self.plus)
    }
}

/// Where `term`'s formula may change branch: per finite vertex `v`, `(v - margin, v +
/// margin)` with [`edge_margin`] (past fuzzylite's tolerance). Cutting the cells there
/// too leaves the changes in cells of that width around the vertices, so that
/// [`Piece::of`] finds a piece everywhere else. Empty for the shapes it has no pieces for.
pub fn branch_breaks(term: &NamedTerm) -> Vec<(f64, f64)> {
    let vertices: Vec<f64> = match term.term {
        Term::Triangle { a, b, c } => vec![a, b, c],
        Term::Discrete { ref points } if points.len() == 2 => vec![points[0].0, points[1].0],
        _ => Vec::new(),
    };
    vertices
        .into_iter()
        .filter(|v| v.is_finite())
        .map(|v| (v - edge_margin(v), v + edge_margin(v)))
        .collect()
}

/// An open cell `(lo, hi)`, `lo < hi`, for proving which branch fuzzylite's tolerant
/// comparisons take in it.
struct Cell {
    lo: f64,
    hi: f64,
}

impl Cell {
    /// `is_eq(x, v)` is false for every `x` in the cell.
    fn apart(&self, v: f64) -> bool {
        if v.is_nan() {
            return false;
        }
        if v.is_infinite() {
            // Only the infinity itself is equal to it.
            return if v > 0.0 { self.hi < v } else { self.lo > v };
        }
        (self.hi <= v && v - self.hi >= MACHEPS) || (self.lo >= v && self.lo - v >= MACHEPS)
    }

    /// `is_lt(x, v)` (below and not within the tolerance) holds throughout.
    fn below(&self, v: f64) -> bool {
        self.hi <= v && self.apart(v)
    }

    /// `is_gt(x, v)` holds throughout.
    fn above(&self, v: f64) -> bool {
        self.lo >= v && self.apart(v)
    }

    /// `is_lt(x, v)` is false throughout (every `x` is at least `v`).
    fn not_below(&self, v: f64) -> bool {
        self.lo >= v
    }

    /// `is_gt(x, v)` is false throughout.
    fn not_above(&self, v: f64) -> bool {
        self.hi <= v
    }
}
