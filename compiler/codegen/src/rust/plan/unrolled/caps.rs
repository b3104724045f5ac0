//! Which clips of the unrolled slot sums can leave out their cap.
//!
//! A slot's clip degree is its degree capped at the term's top, `min(w, top)`
//! ([`super::arm::exact_sums`], as the engine's `clip_sums`). Where no input of any
//! unrolled pair can raise `w` above `top`, the cap is the identity and the arm computes
//! with `w` itself: one operation less per slot, on the chain from the inputs to the
//! output, for the same bits.
//!
//! The bound is proved from the arithmetic the arms perform, in `f64`, whose pieces
//! ([`Piece`]) the arms compute: each piece is a composition of operations that are
//! monotone in `x` (a subtraction of or from a constant, a product with or a quotient by
//! a constant), and rounding keeps monotone operations monotone, so over a cell the
//! piece's value lies between its values at the cell's two ends, which this module
//! computes with the same operations ([`Piece::at`]). From there: the minimum of two
//! memberships is at most the smaller upper bound; a product of two non-negative ones at
//! most the rounded product of their upper bounds; a non-negative weight's product and the
//! firing test (the degree or `+0`) keep an upper bound; a slot's degree, the largest of
//! its firings', is at most the largest of their bounds. A cell with an infinite end gives
//! a constant piece or no bound; any bound that is not a number leaves the cap in place.

use fcl_runtime::fuzzy::TNorm;
use fcl_runtime::fuzzy::cells::Piece;

use super::UnrolledPair;
use crate::rust::plan::cells::{Axis, CellPlan};
use crate::rust::plan::{Method, Plan};

/// The range of a membership over a cell: `[lower, upper]`, either end possibly `NaN`
/// (no bound).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Range {
    lower: f64,
    upper: f64,
}

/// The ends of cell `c` of `axis` (the open interval below break `c / 2` for even `c`,
/// the break itself for odd `c`), with infinite ends beyond the first and last breaks.
fn cell_ends<T: Copy>(axis: &Axis<T>, c: usize, real: impl Fn(T) -> f64) -> (f64, f64) {
    let at = |j: usize| axis.breaks.get(j).map(|&b| real(b));
    let j = c / 2;
    if c % 2 == 1 {
        let b = at(j).unwrap_or(f64::NAN);
        return (b, b);
    }
    let lo = j.checked_sub(1).and_then(at).unwrap_or(f64::NEG_INFINITY);
    (lo, at(j).unwrap_or(f64::INFINITY))
}

/// The range of `piece` over the cell `(lo, hi)` (see the module documentation).
fn piece_range(piece: Piece, lo: f64, hi: f64) -> Range {
    if let Piece::Constant(v) = piece {
        return Range { lower: v, upper: v };
    }
    let (a, b) = (piece.at(lo), piece.at(hi));
    if a.is_nan() || b.is_nan() {
        return Range {
            lower: f64::NAN,
            upper: f64::NAN,
        };
    }
    Range {
        lower: a.min(b),
        upper: a.max(b),
    }
}

/// An upper bound of the degree a firing of memberships `a` and `b` contributes under
/// `conjunction`, times `weight` (`NaN` when none is proved).
fn firing_bound(conjunction: TNorm, a: Range, b: Range, weight: Option<f64>) -> f64 {
    let degree = match conjunction {
        TNorm::AlgebraicProduct if a.lower >= 0.0 && b.lower >= 0.0 => a.upper * b.upper,
        TNorm::AlgebraicProduct => f64::NAN,
        // The minimum of two values is at most either; the unrolled arms conjoin by the
        // minimum or the product only.
        _ => {
            if a.upper.is_nan() || b.upper.is_nan() {
                f64::NAN
            } else {
                a.upper.min(b.upper)
            }
        }
    };
    let weighted = match weight {
        None => degree,
        Some(w) if w >= 0.0 => w * degree,
        Some(_) => f64::NAN,
    };
    // The firing test gives the degree or `+0`.
    if weighted.is_nan() {
        f64::NAN
    } else {
        weighted.max(0.0)
    }
}

/// Per output of `plan`, per term: whether an unrolled arm of `pairs` must cap the clip
/// degree of the term's slot at the term's top (`true`), or can prove the degree never
/// exceeds it (`false`; see the module documentation). `real` gives the value of the
/// module's numbers, and `pieces_in_code` whether the arms compute a cell's memberships by
/// its pieces, in `f64` (as the emitters decide): the only arithmetic the proof covers, so
/// a slot that some other cell's firing raises keeps its cap, as does every slot of an
/// output that does not sum its slots in closed form.
pub fn capped<T: Copy>(
    plan: &Plan<T>,
    cells: &CellPlan<T>,
    pairs: &[UnrolledPair],
    pieces_in_code: impl Fn(&[Piece]) -> bool,
    real: impl Fn(T) -> f64 + Copy,
) -> Vec<Vec<bool>> {
    let mut bounds: Vec<Vec<f64>> = plan
        .outputs
        .iter()
        .map(|o| vec![0.0; o.terms.len()])
        .collect();
    for pair in pairs {
        let ranges: Vec<Vec<Range>> = (0..2)
            .map(|k| {
                let axis = &cells.axes[k];
                let c = pair.cells[k];
                let (lo, hi) = cell_ends(axis, c, real);
                let pieces = axis.pieces[c].as_deref().unwrap_or(&[]);
                let printed = pieces_in_code(pieces);
                (0..axis.listed[c].len())
                    .map(|p| match pieces.get(p) {
                        Some(&piece) if printed => piece_range(piece, lo, hi),
                        _ => Range {
                            lower: f64::NAN,
                            upper: f64::NAN,
                        },
                    })
                    .collect()
            })
            .collect();
        for f in &cells.pairs[pair.index] {
            let nan = Range {
                lower: f64::NAN,
                upper: f64::NAN,
            };
            let a = ranges[0].get(f.a).copied().unwrap_or(nan);
            let b = ranges[1].get(f.b).copied().unwrap_or(nan);
            let bound = firing_bound(cells.conjunction, a, b, f.weight.map(real));
            if let Some(slot) = bounds.get_mut(f.output).and_then(|o| o.get_mut(f.term)) {
                // A NaN bound stays NaN: the cap stays.
                *slot = if bound.is_nan() || slot.is_nan() {
                    f64::NAN
                } else {
                    slot.max(bound)
                };
            }
        }
    }
    plan.outputs
        .iter()
        .zip(&bounds)
        .map(|(out, bounds)| match &out.method {
            Method::ExactCentroid {
                pairwise: Some(shapes),
                ..
            } => shapes
                .iter()
                .zip(bounds)
                // A NaN bound (none proved) keeps the cap.
                .map(|(shape, &bound)| bound.is_nan() || bound > real(shape.term_sums.top))
                .collect(),
            _ => vec![true; out.terms.len()],
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rust::plan::unrolled::unrolled_pairs;
    use fcl_compiler::lower::compile_source;

    /// The plan of the first function block of `source`, with its per-cell plan.
    fn plan(source: &str) -> (Plan<f64>, CellPlan<f64>) {
        let system = compile_source("caps.fcl", source)
            .unwrap()
            .systems
            .remove(0);
        let plan = Plan::lower(&system).unwrap();
        let cells = *plan.cells.clone().expect("a per-cell plan");
        (plan, cells)
    }

    fn caps(plan: &Plan<f64>, cells: &CellPlan<f64>, printed: bool) -> Vec<Vec<bool>> {
        let pairs = unrolled_pairs(cells, plan.outputs.len());
        assert!(!pairs.is_empty());
        capped(plan, cells, &pairs, |_| printed, |v| v)
    }

    /// The paper's memberships are at most 1, every output term's top: no clip keeps its
    /// cap, unless the arms compute the memberships by other formulas than the pieces.
    #[test]
    fn the_paper_needs_no_cap_where_the_arms_compute_the_pieces() {
        let (plan, cells) = plan(include_str!(
            "../../../../../../models/paper-fuzzy-pid-exact.fcl"
        ));
        for (k, caps) in caps(&plan, &cells, true).iter().enumerate() {
            assert_eq!(caps, &vec![false; 7], "output {k}");
        }
        for caps in caps(&plan, &cells, false) {
            assert_eq!(caps, vec![true; 7]);
        }
    }

    /// A term of height 0.5 keeps its cap (its rule's degrees reach 1); a weight of 0.4
    /// bounds its rule's degrees, so the other terms need none.
    #[test]
    fn a_term_lower_than_its_rules_degrees_keeps_its_cap() {
        let source = |height: &str, weight: &str| {
            format!(
                "FUNCTION_BLOCK caps
VAR_INPUT a : REAL; b : REAL; END_VAR
VAR_OUTPUT z : REAL; END_VAR
FUZZIFY a RANGE := (0 .. 10); TERM low := Triangle 0 0 5; TERM mid := Triangle 0 5 10;
  TERM high := Triangle 5 10 10; END_FUZZIFY
FUZZIFY b RANGE := (0 .. 10); TERM low := Triangle 0 0 10; TERM high := Triangle 0 10 10;
  END_FUZZIFY
DEFUZZIFY z RANGE := (0 .. 10); TERM s := Ramp 5 0; TERM c := Triangle 0 5 10 {height};
  TERM d := Ramp 5 10; METHOD : COG_EXACT; ACCU : MAX; DEFAULT := 0; END_DEFUZZIFY
RULEBLOCK r AND : MIN; ACT : MIN;
  RULE 1 : IF a IS low AND b IS low THEN z IS s;
  RULE 2 : IF a IS mid AND b IS high THEN z IS c{weight};
  RULE 3 : IF a IS high AND b IS high THEN z IS d;
  RULE 4 : IF a IS mid AND b IS low THEN z IS d WITH 0.4;
END_RULEBLOCK
END_FUNCTION_BLOCK
"
            )
        };
        let (p, c) = plan(&source("0.5", ""));
        assert_eq!(caps(&p, &c, true), vec![vec![false, true, false]]);
        let (p, c) = plan(&source("0.5", " WITH 0.4"));
        assert_eq!(caps(&p, &c, true), vec![vec![false, false, false]]);
        let (p, c) = plan(&source("1", ""));
        assert_eq!(caps(&p, &c, true), vec![vec![false, false, false]]);
    }

    /// A piece's values at points of a cell lie in the range computed from its ends,
    /// for rising, falling and interpolating pieces, heights and slopes of either sign.
    #[test]
    fn a_pieces_values_lie_in_its_range_over_the_cell() {
        let mut state: u64 = 2018;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            let (lo, hi) = {
                let a = next() * 20.0 - 10.0;
                (a, a + 0.001 + next() * 5.0)
            };
            let height = next() * 2.0 - 0.5;
            let pieces = [
                Piece::Rise {
                    a: lo - next(),
                    span: hi - lo + next() * 3.0 + 1e-3,
                    height,
                },
                Piece::Fall {
                    c: hi + next(),
                    span: hi - lo + next() * 3.0 + 1e-3,
                    height,
                },
                Piece::Scale {
                    slope: next() * 4.0 - 2.0,
                    x0: lo - next(),
                    y0: next(),
                    height,
                },
            ];
            for piece in pieces {
                let r = piece_range(piece, lo, hi);
                for _ in 0..200 {
                    let x = lo + (hi - lo) * next();
                    let v = piece.at(x);
                    assert!(
                        r.lower <= v && v <= r.upper,
                        "{piece:?} at {x}: {v} not in {r:?}"
                    );
                }
            }
        }
        // An infinite end gives an infinite (or no) bound on that side, never a wrong one.
        let r = piece_range(
            Piece::Rise {
                a: 0.0,
                span: 1.0,
                height: 1.0,
            },
            f64::NEG_INFINITY,
            0.5,
        );
        assert_eq!((r.lower, r.upper), (f64::NEG_INFINITY, 0.5));
    }
}
