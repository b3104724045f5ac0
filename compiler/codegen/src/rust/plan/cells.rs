//! The per-cell plan of a generated module: which terms can be non-zero where, and which
//! rule firings can be non-zero in each pair of input cells, as const tables, so that the
//! generated `evaluate` finds the two cells (a binary search each), computes only the
//! listed memberships and runs only the pair's firings.
//!
//! The cells are the engine's (its cell plan's cuts, [`branch_breaks`], widened as the
//! zero intervals are) and carry its [`Piece`]s: in `f64`, a cell's listed memberships
//! are computed by the one branch of their formulas that holds throughout the cell.
//!
//! It changes which operations run, not the operations: a membership that is not listed
//! is `+0.0` there, so a rule it gates has degree 0 and does not fire, and the maximum
//! aggregation is order-free; every listed membership, conjunction, weight product and
//! maximum is the general path's call on the same operands. So the activation degrees,
//! and therefore the outputs, are the same bits as the general path's (tests check the
//! compiled modules against the engine on seeded and edge points).
//!
//! Which systems qualify ([`CellPlan::build`], else the module keeps the general path
//! alone):
//! - every rule is `a IS s AND b IS t` over the same two distinct inputs, without hedges,
//!   all under one conjunction, minimum or product (both map a zero membership to 0),
//!   and one firing test ([`FiringTest`]: tolerant or exact, both false for 0, so an
//!   unlisted membership fires nothing under either);
//! - every output is a centroid (`COG` sampled or `COG_EXACT`) aggregated by maximum, with
//!   at most 64 terms;
//! - as tables ([`CellForm::Tables`]) the indices must fit the tables' integer types
//!   (`CellPlan::fits`) and the tables [`MAX_PLAN_BYTES`] (`rust::prepare` drops the
//!   plan otherwise); unrolled it must stay under
//!   [`super::unrolled::MAX_UNROLLED_OPS`] (else `--unroll` is refused);
//! - the number type is `f32` or `f64` (the emitters' `per_cell`: fixed point keeps the
//!   general path).
//!
//! A NaN input the rules read is left to the general path (the minimum ignores a NaN
//! membership, so every rule then reads the other input), which stays in the module.

use fcl_runtime::fuzzy::cells::{Piece, branch_breaks};
use fcl_runtime::fuzzy::{FuzzySystem, TNorm};

use super::{Cond, FiringTest, Method, Output, PlanRule};

/// Largest plan tables (breaks, listings, pair starts, firings) in bytes: 128 KiB, so
/// that a module for a microcontroller does not grow without bound. The paper's 147
/// rules over two partitions of 7 take about 80 kB: 33 cells per input (the zero
/// intervals' ends and the vertices' tolerance margins, where the engine's cell plan
/// cuts), about 20 000 firings of 4 bytes; that is what the per-cell path costs in flash.
pub const MAX_PLAN_BYTES: usize = 1 << 17;

/// One input's cells: its sorted distinct breaks cut the line into open intervals and
/// the breaks themselves: cell `2j` lies below break `j` (above break `j - 1`), cell
/// `2j + 1` is break `j`; the last cell, above every break, also holds `+inf`.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis<T> {
    /// Which input of the system.
    pub input: usize,
    /// The breaks, ascending: ends of the terms' zero intervals.
    pub breaks: Vec<T>,
    /// Per cell, the terms that can be non-zero in it, ascending.
    pub listed: Vec<Vec<usize>>,
    /// Per cell, when each listed term takes one branch of its formula throughout it (in
    /// `f64`), that branch ([`Piece`], the engine's cell plan's own), aligned with
    /// `listed`; `None` where the general formulas stay. Only `f64` code may use them:
    /// the proofs are of `f64` arithmetic.
    pub pieces: Vec<Option<Vec<Piece>>>,
}

impl<T> Axis<T> {
    /// Most terms listed in one cell: the width of the membership buffer.
    pub fn width(&self) -> usize {
        self.listed.iter().map(Vec::len).max().unwrap_or(0)
    }
}

/// One rule consequent in a pair of cells: `conjunction(mu0[a], mu1[b])`, times the
/// rule's weight, raises the degree of `term` of `output` when it fires.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Firing<T> {
    /// Position in the first input's listed memberships.
    pub a: usize,
    /// Position in the second input's listed memberships.
    pub b: usize,
    /// The output.
    pub output: usize,
    /// The output's term.
    pub term: usize,
    /// The rule's weight, `None` for 1.
    pub weight: Option<T>,
    /// The rule, as an index into the plan's rules (for comments).
    pub rule: usize,
}

/// The per-cell plan of a qualifying system (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct CellPlan<T> {
    /// The conjunction of every rule.
    pub conjunction: TNorm,
    /// The firing test of every rule, the general path's.
    pub firing: FiringTest,
    /// The two inputs the rules read, in the order of the first rule.
    pub axes: [Axis<T>; 2],
    /// Per pair of cells `(c0, c1)`, at `c0 * cells1 + c1`, its firings.
    pub pairs: Vec<Vec<Firing<T>>>,
    /// Most terms of one output: the width of the degree matrix.
    pub terms: usize,
    /// How the module prints the plan.
    pub form: CellForm,
}

/// How a module prints its per-cell plan.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CellForm {
    /// Const tables (listings, pair offsets, firings) read by one loop (`--cell-plan`).
    #[default]
    Tables,
    /// Straight-line code per pair of wide cells, the other pairs on the general path
    /// (`--unroll`, [`super::unrolled`]).
    Unrolled,
}

impl CellPlan<f64> {
    /// The plan of `system` whose plan has these `rules` and `outputs`, or `None` when
    /// it does not qualify. `widen` maps a zero interval's end away from the interval's
    /// inside (the identity for `f64`; outward by more than the rounding of a narrower
    /// number type), so that the listing stays true after quantisation.
    pub fn build(
        system: &FuzzySystem,
        rules: &[PlanRule<f64>],
        outputs: &[Output<f64>],
        widen: impl Fn(f64, bool) -> f64,
    ) -> Option<CellPlan<f64>> {
        let terms = outputs.iter().map(|o| o.terms.len()).max()?;
        let centroids = outputs.iter().all(|o| {
            matches!(
                o.method,
                Method::Centroid { .. } | Method::ExactCentroid { .. }
            )
        });
        if !centroids || terms > 64 {
            return None;
        }
        let (mut conjunction, mut firing) = (None, None);
        let mut pairs_of_rules = Vec::with_capacity(rules.len());
        for rule in rules {
            let Operands { norm, left, right } = operands(&rule.cond)?;
            if *conjunction.get_or_insert(norm) != norm
                || *firing.get_or_insert(rule.firing) != rule.firing
            {
                return None;
            }
            pairs_of_rules.push((left, right));
        }
        let &((i0, _), (i1, _)) = pairs_of_rules.first()?;
        if i0 == i1 {
            return None;
        }
        // In the first rule's input order; min and product are commutative, so a rule
        // naming the inputs the other way round conjoins the same value.
        let mut oriented = Vec::with_capacity(rules.len());
        for &(l, r) in &pairs_of_rules {
            oriented.push(match (l.0, r.0) {
                (a, b) if a == i0 && b == i1 => (l.1, r.1),
                (a, b) if a == i1 && b == i0 => (r.1, l.1),
                _ => return None,
            });
        }
        let axes = [axis(system, i0, &widen)?, axis(system, i1, &widen)?];
        let mut plan = CellPlan {
            conjunction: conjunction?,
            firing: firing?,
            pairs: Vec::new(),
            terms,
            axes,
            form: CellForm::Tables,
        };
        for c0 in 0..plan.axes[0].listed.len() {
            for c1 in 0..plan.axes[1].listed.len() {
                let firings = plan.firings(rules, &oriented, c0, c1);
                plan.pairs.push(firings);
            }
        }
        let any = plan.pairs.iter().any(|p| !p.is_empty());
        any.then_some(plan)
    }

    /// The firings of cell pair `(c0, c1)`, in rule order.
    fn firings(
        &self,
        rules: &[PlanRule<f64>],
        oriented: &[(usize, usize)],
        c0: usize,
        c1: usize,
    ) -> Vec<Firing<f64>> {
        let position =
            |k: usize, c: usize, t: usize| self.axes[k].listed[c].iter().position(|&u| u == t);
        let mut out = Vec::new();
        for (index, (rule, &(t0, t1))) in rules.iter().zip(oriented).enumerate() {
            let (Some(a), Some(b)) = (position(0, c0, t0), position(1, c1, t1)) else {
                continue;
            };
            for &(output, term) in &rule.consequents {
                out.push(Firing {
                    a,
                    b,
                    output,
                    term,
                    weight: rule.weight,
                    rule: index,
                });
            }
        }
        out
    }

    /// The same plan with every break and weight mapped by `q`, or `None` when `q`
    /// cannot represent one (the module then keeps the general path alone).
    pub fn map<U, E>(&self, q: impl Fn(f64) -> Result<U, E>) -> Option<CellPlan<U>> {
        let axis = |a: &Axis<f64>| {
            Some(Axis {
                input: a.input,
                breaks: a.breaks.iter().map(|&b| q(b).ok()).collect::<Option<_>>()?,
                listed: a.listed.clone(),
                pieces: a.pieces.clone(),
            })
        };
        let pairs = self
            .pairs
            .iter()
            .map(|fs| {
                fs.iter()
                    .map(|f| {
                        Some(Firing {
                            a: f.a,
                            b: f.b,
                            output: f.output,
                            term: f.term,
                            weight: match f.weight {
                                Some(w) => Some(q(w).ok()?),
                                None => None,
                            },
                            rule: f.rule,
                        })
                    })
                    .collect::<Option<Vec<_>>>()
            })
            .collect::<Option<_>>()?;
        Some(CellPlan {
            conjunction: self.conjunction,
            firing: self.firing,
            axes: [axis(&self.axes[0])?, axis(&self.axes[1])?],
            pairs,
            terms: self.terms,
            form: self.form,
        })
    }
}

impl<T> CellPlan<T> {
    /// Whether the indices fit the generated tables' integer types: positions and terms
    /// in `u8`, firing offsets in `u16`.
    pub(crate) fn fits(&self) -> bool {
        let firings: usize = self.pairs.iter().map(Vec::len).sum();
        self.axes
            .iter()
            .all(|a| a.width() < 256 && a.listed.len() < 1 << 16)
            && self.pairs.iter().flatten().all(|f| f.output < 256)
            && firings < 1 << 16
    }

    /// The per-cell path's stack scratch for `outputs` outputs with `size` bytes per
    /// number: the degree matrix, the two membership buffers and the fired masks.
    pub fn scratch_bytes(&self, outputs: usize, size: usize) -> usize {
        (outputs * self.terms + self.axes[0].width() + self.axes[1].width()) * size + 8 * outputs
    }

    /// Whether any firing carries a weight (the module then stores one per firing).
    pub fn weighted(&self) -> bool {
        self.pairs.iter().flatten().any(|f| f.weight.is_some())
    }

    /// The bytes of the generated tables, with `size` bytes per number: the breaks, the
    /// listings (one byte per position), the pair offsets (`u16`), the firings (four
    /// bytes, plus a weight each when any rule has one).
    pub fn bytes(&self, size: usize) -> usize {
        let firings: usize = self.pairs.iter().map(Vec::len).sum();
        let per_firing = 4 + if self.weighted() { size } else { 0 };
        self.axes
            .iter()
            .map(|a| a.breaks.len() * size + a.listed.len() * a.width())
            .sum::<usize>()
            + 2 * (self.pairs.len() + 1)
            + per_firing * firings
    }
}

/// An unhedged `a AND b` of input propositions: its conjunction and, in operand order,
/// each proposition's `(input, term)`.
struct Operands {
    norm: TNorm,
    left: (usize, usize),
    right: (usize, usize),
}

/// The [`Operands`] of a rule's condition, if it has that form.
fn operands(c: &Cond) -> Option<Operands> {
    let plain = |c: &Cond| match c {
        Cond::Is {
            input,
            term,
            hedges,
        } if hedges.is_empty() => Some((*input, *term)),
        _ => None,
    };
    match c {
        Cond::And(norm @ (TNorm::Minimum | TNorm::AlgebraicProduct), l, r) => Some(Operands {
            norm: *norm,
            left: plain(l)?,
            right: plain(r)?,
        }),
        _ => None,
    }
}

/// Input `i`'s cells: the breaks are the finite ends of its terms' zero intervals
/// ([`fcl_runtime::fuzzy::NamedTerm::zero_outside`], each end moved outward by `widen`);
/// a cell lists every term whose closed zero interval meets it.
fn axis(system: &FuzzySystem, i: usize, widen: &impl Fn(f64, bool) -> f64) -> Option<Axis<f64>> {
    let v = system.inputs.get(i)?;
    let bounds: Vec<(f64, f64)> = v
        .terms
        .iter()
        .map(|t| {
            let (lo, hi) = t.zero_outside();
            (widen(lo, false), widen(hi, true))
        })
        .collect();
    // The engine's cells ([`branch_breaks`]: a vertex's tolerance margins) widened as the
    // zero intervals are, so that a margin that is also a zero interval's end stays one
    // break.
    let margins = v
        .terms
        .iter()
        .flat_map(branch_breaks)
        .flat_map(|(lo, hi)| [widen(lo, false), widen(hi, true)]);
    let mut breaks: Vec<f64> = bounds
        .iter()
        .flat_map(|&(lo, hi)| [lo, hi])
        .chain(margins)
        .filter(|b| b.is_finite())
        .collect();
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let (inf, neg_inf) = (f64::INFINITY, f64::NEG_INFINITY);
    let listed: Vec<Vec<usize>> = (0..2 * breaks.len() + 1)
        .map(|c| {
            let j = c / 2;
            let meets = |&(a, b): &(f64, f64)| {
                if c % 2 == 1 {
                    a <= breaks[j] && b >= breaks[j]
                } else {
                    let lo = j.checked_sub(1).map_or(neg_inf, |k| breaks[k]);
                    let hi = breaks.get(j).copied().unwrap_or(inf);
                    (a < hi || (hi == inf && a <= hi)) && (b > lo || (lo == neg_inf && b >= lo))
                }
            };
            (0..bounds.len()).filter(|&t| meets(&bounds[t])).collect()
        })
        .collect();
    let pieces = listed
        .iter()
        .enumerate()
        .map(|(c, terms)| {
            let j = c / 2;
            let (lo, hi) = if c % 2 == 1 {
                (breaks[j], breaks[j])
            } else {
                (
                    j.checked_sub(1).map_or(neg_inf, |k| breaks[k]),
                    breaks.get(j).copied().unwrap_or(inf),
                )
            };
            let pieces: Option<Vec<Piece>> = terms
                .iter()
                .map(|&t| Piece::of(&v.terms[t], lo, hi))
                .collect();
            pieces.filter(|p| {
                p.iter()
                    .all(|p| !matches!(p, Piece::Constant(v) if !v.is_finite()))
            })
        })
        .collect();
    Some(Axis {
        input: i,
        breaks,
        listed,
        pieces,
    })
}
