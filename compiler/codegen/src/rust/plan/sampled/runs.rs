//! Closed-form sums over a stretch that one slot alone covers (`--unroll`'s sampled
//! centroid): there each sample is `min(row[i], w)` of one unimodal row, so the stretch
//! splits at run time into the row below the clip (a difference of the row's cumulative
//! sums, built here), the clip level (`n w` and `w Σ x_i`, the positions' sum an
//! arithmetic series) and the row below the clip again, at two indices found from `w`
//! with one multiply-add and a clamp on a straight line through the edge's samples
//! (the engine's sums by runs, `runtime/src/fuzzy/cells/sampled/runs.rs`, without its
//! search: the line's index may put a sample within [`RunTerm::error`] of `w` on the
//! wrong side, which the proven bound counts, `rust/proven.rs`).
//!
//! A row takes this form only where the line predicts it well: finite, non-negative,
//! unimodal samples, each edge so close to its line that a misplaced sample changes the
//! area by a tiny fraction ([`RunTerm::misassignment`]); other rows keep the lane-wise
//! sums ([`super::stretches`]). A stretch two slots cover ends one run and starts the next
//! at its crossing ([`super::crossing`]) when the two rows allow it.

use std::ops::Range;

use super::super::cells::CellForm;
use super::super::unrolled::unrolled_pairs;
use super::super::{Method, Plan};
use super::crossing::{Crossing, crossing};
use super::{SampledOutput, Stretch, sampled_output, stretches};
use crate::rust::arith::{Arith, F64};
use crate::rust::proven::RunsProof;

/// Shortest stretch summed in closed form: below it the lane-wise sums of its one or two
/// groups cost about what the two indices and four table reads do.
pub const MIN_RUN_SAMPLES: usize = 8;

/// Largest [`RunTerm::misassignment`] a row may have to be summed in closed form, in units
/// of the number type's unit roundoff (about 1.2e-10 in `f64`, 0.06 in `f32`).
const MAX_MISASSIGNMENT_UNITS: f64 = (1u64 << 20) as f64;

/// The unit roundoff of `A`'s number type: the largest power of two `u` for which `1 + u`
/// rounds to 1 (`2^-53` in `f64`, `2^-24` in `f32`).
fn unit_roundoff<A: Arith>() -> f64 {
    let mut u = 0.5;
    while u > f64::EPSILON / 4.0 && A::constant(1.0 + u).is_ok_and(|v| A::real(v) != 1.0) {
        u /= 2.0;
    }
    u
}

/// An edge's straight line read backwards: the first sample at or beyond the clip level
/// `v` is `origin + (v - base) * inverse_slope`, truncated, within the clamp the piece
/// adds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge<T> {
    /// The line's value at the sample `origin - 1`.
    pub base: T,
    /// Samples per unit of membership (negative on a falling edge).
    pub inverse_slope: T,
    /// One past the sample where the line takes `base`.
    pub origin: T,
}

/// A unimodal row as the closed form reads it: rising on `start..peak_first`, at its
/// maximum `peak` on `peak_first..=peak_last`, falling on `peak_last + 1..end`.
#[derive(Clone, Debug, PartialEq)]
pub struct RunTerm<T> {
    /// First non-zero sample.
    pub start: usize,
    /// One past the last non-zero sample.
    pub end: usize,
    /// First sample at the maximum.
    pub peak_first: usize,
    /// Last sample at the maximum.
    pub peak_last: usize,
    /// The maximum.
    pub peak: T,
    /// The rising edge's line (`None` when the row starts at its maximum).
    pub rise: Option<Edge<T>>,
    /// The falling edge's line (`None` when the row ends at its maximum).
    pub fall: Option<Edge<T>>,
    /// Per boundary `j` in `start..=end` (index `j - start`): `[Σ row[i], Σ row[i] x_i]`
    /// over `start..j` for `j <= peak_first`, over `j..end` for `j > peak_last`, zeros
    /// on the plateau between (never read), summed in sample order in `f64`.
    pub cumulative: Vec<[T; 2]>,
    /// Per edge, the most samples within [`RunTerm::error`] of one level, times that
    /// error, over the least area of the row clipped at a level such a sample can have
    /// (its value less the error), summed over both edges: a bound on the relative change
    /// of the aggregate's area from samples the line puts on the wrong side of the clip
    /// (see `rust/proven.rs`).
    pub misassignment: f64,
    /// The largest distance from a sample to the level at which the line's index puts it
    /// on the other side of the clip, in membership.
    pub error: f64,
    /// Samples of the longer edge, plus one (the sums the cumulative entries are).
    pub longest_edge: usize,
}

/// The closed-form tables of one sampled output: per term, its [`RunTerm`] when its row
/// qualifies, and the positions as the runs read them.
#[derive(Clone, Debug, PartialEq)]
pub struct RunTables<T> {
    /// Per term (`None`: summed lane-wise).
    pub terms: Vec<Option<RunTerm<T>>>,
    /// The output's `n` positions shifted by one, the first and the last repeated
    /// (`[x_0, x_0, x_1, …, x_{n-1}, x_{n-1}]`): a run's clip `p..q` reads `x_p` at
    /// `p + 1` and `x_{q-1}` at `q`, with no bound to check for an empty clip (`p == q`,
    /// either end of the samples), whose positions are then times `n = 0`. Empty when no
    /// term has a run.
    pub positions: Vec<T>,
}

impl<T> RunTables<T> {
    /// Elements of the cumulative tables and the positions, for the footprint.
    pub fn elements(&self) -> usize {
        let cumulative: usize = self
            .terms
            .iter()
            .flatten()
            .map(|t| 2 * t.cumulative.len())
            .sum();
        cumulative + self.positions.len()
    }
}

/// The closed-form tables of `out` (rows at positions `xs`).
pub fn run_tables<A: Arith>(out: &SampledOutput<A::T>, xs: &[A::T]) -> RunTables<A::T> {
    let terms: Vec<_> = out
        .rows
        .iter()
        .map(|row| {
            let row = row.as_ref()?;
            let values: Vec<f64> = row.values.iter().map(|&v| A::real(v)).collect();
            let positions: Vec<f64> = (row.start..row.start + values.len())
                .map(|i| xs.get(i).map_or(0.0, |&x| A::real(x)))
                .collect();
            run_term::<A>(row.start, &values, &positions)
        })
        .collect();
    let positions = match (xs.first(), xs.last()) {
        (Some(&first), Some(&last)) if terms.iter().any(Option::is_some) => std::iter::once(first)
            .chain(xs.iter().copied())
            .chain(std::iter::once(last))
            .collect(),
        _ => Vec::new(),
    };
    RunTables { terms, positions }
}

/// The [`RunTerm`] of a padded row `values` from sample `first` (positions `xs`), or
/// `None` when it does not qualify (see the module documentation).
fn run_term<A: Arith>(first: usize, values: &[f64], xs: &[f64]) -> Option<RunTerm<A::T>> {
    if values.iter().any(|v| !v.is_finite() || *v < 0.0) {
        return None;
    }
    let lo = values.iter().position(|&v| v > 0.0)?;
    let hi = values.iter().rposition(|&v| v > 0.0)? + 1;
    let v = &values[lo..hi];
    let peak = v.iter().copied().fold(0.0, f64::max);
    let k = v.iter().position(|&x| x == peak)?;
    let k2 = v.iter().rposition(|&x| x == peak)?;
    let rising = v[..=k].windows(2).all(|w| w[0] < w[1]);
    let plateau = v[k..=k2].iter().all(|&x| x == peak);
    let falling = v[k2..].windows(2).all(|w| w[0] > w[1]);
    if !(rising && plateau && falling) {
        return None;
    }
    let (start, end) = (first + lo, first + hi);
    let rise_samples: Vec<(usize, f64)> = (0..k).map(|j| (start + j, v[j])).collect();
    let fall_samples: Vec<(usize, f64)> = (k2 + 1..v.len()).map(|j| (start + j, v[j])).collect();
    let unit = unit_roundoff::<A>();
    let rise = edge::<A>(&rise_samples, v, (start + k, peak), true, unit)?;
    let fall = edge::<A>(&fall_samples, v, (start + k2, peak), false, unit)?;
    let misassignment = rise.map_or(0.0, |e| e.1) + fall.map_or(0.0, |e| e.1);
    let error = rise.map_or(0.0, |e| e.2).max(fall.map_or(0.0, |e| e.2));
    if misassignment > MAX_MISASSIGNMENT_UNITS * unit {
        return None;
    }
    let mut cumulative = vec![[0.0f64; 2]; v.len() + 1];
    for j in 0..k {
        let c = cumulative[j];
        cumulative[j + 1] = [c[0] + v[j], c[1] + v[j] * xs[lo + j]];
    }
    for j in (k2 + 1..v.len()).rev() {
        let c = cumulative[j + 1];
        cumulative[j] = [c[0] + v[j], c[1] + v[j] * xs[lo + j]];
    }
    let number = |x: f64| A::constant(x).ok();
    Some(RunTerm {
        start,
        end,
        peak_first: start + k,
        peak_last: start + k2,
        peak: number(peak)?,
        rise: rise.map(|e| e.0),
        fall: fall.map(|e| e.0),
        cumulative: cumulative
            .iter()
            .map(|c| Some([number(c[0])?, number(c[1])?]))
            .collect::<Option<_>>()?,
        misassignment,
        error,
        longest_edge: k.max(v.len() - 1 - k2) + 1,
    })
}

/// An edge's line (through its end samples, or through its one sample and the peak),
/// its misassignment term and its error (see [`RunTerm`]) with the number type's unit
/// roundoff `unit`: `Some(None)` for an edge without samples, `None` when the line cannot
/// serve.
#[allow(
    clippy::type_complexity,
    reason = "a private triple, named at its one use"
)]
fn edge<A: Arith>(
    samples: &[(usize, f64)],
    row: &[f64],
    peak: (usize, f64),
    rising: bool,
    unit: f64,
) -> Option<Option<(Edge<A::T>, f64, f64)>> {
    let (Some(&first), Some(&last)) = (samples.first(), samples.last()) else {
        return Some(None);
    };
    let (a, b) = if samples.len() >= 2 {
        (first, last)
    } else if rising {
        (first, peak)
    } else {
        (peak, first)
    };
    let kappa = A::constant((b.0 as f64 - a.0 as f64) / (b.1 - a.1)).ok()?;
    let base = A::constant(a.1).ok()?;
    let origin = A::constant(a.0 as f64 + 1.0).ok()?;
    let (kf, bf) = (A::real(kappa), A::real(base));
    if !kf.is_finite() || kf == 0.0 {
        return None;
    }
    // The level at which the line's index reaches sample i: base + (i - a) / kappa.
    let fit = samples
        .iter()
        .map(|&(i, v)| {
            let l = bf + (i as f64 - a.0 as f64) / kf;
            (v - l).abs() + 4.0 * unit * (v.abs() + l.abs() + bf.abs())
        })
        .fold(0.0, f64::max);
    // The index's own rounding, as a level: 3u (V |κ| + i + 2) / |κ|.
    let index = 3.0 * unit * (peak.1 + (peak.0.max(last.0) as f64 + 2.0) / kf.abs());
    let error = fit + index;
    let smallest = samples.iter().map(|s| s.1).fold(f64::INFINITY, f64::min);
    if smallest <= 2.0 * error {
        return None;
    }
    // Most samples within `error` of one level: the edge is monotone, so a window.
    let mut sorted: Vec<f64> = samples.iter().map(|s| s.1).collect();
    sorted.sort_by(f64::total_cmp);
    let (mut most, mut j) = (0, 0);
    for i in 0..sorted.len() {
        while sorted[i] - sorted[j] > 2.0 * error {
            j += 1;
        }
        most = most.max(i - j + 1);
    }
    // A sample put on the wrong side lies within `error` of the level `v`, so `v` is at
    // least its value less the error, and the aggregate's area at least the slot's row
    // clipped there: `Σ_j min(row[j], v)`, smallest at the edge's smallest candidate.
    let area = |level: f64| row.iter().map(|&r| r.min(level)).sum::<f64>();
    let least = samples
        .iter()
        .map(|s| area(s.1 - error))
        .fold(f64::INFINITY, f64::min);
    let misassignment = most as f64 * error / (least * (1.0 - 2.0 * row.len() as f64 * unit));
    Some(Some((
        Edge {
            base,
            inverse_slope: kappa,
            origin,
        },
        misassignment,
        error,
    )))
}

/// Where a run's clip starts or ends: a sample known at generation time, or the edge's
/// index clamped to `lo..=hi`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunIndex<T> {
    /// Always this sample.
    Fixed(usize),
    /// `edge`'s index at the clip level, clamped.
    Edge {
        /// The line.
        edge: Edge<T>,
        /// Lowest sample.
        lo: usize,
        /// Highest sample.
        hi: usize,
    },
}

/// A stretch one slot covers, in closed form: its samples `clip_start..clip_end` (the
/// two indices) are the clip level, the others the row. A run may start or end at a
/// crossing found at run time ([`Crossing`]): then its index there is the larger (the
/// smaller) of the clip's index and the crossing, and the cumulative entry at that end is
/// read at the crossing.
#[derive(Clone, Debug, PartialEq)]
pub struct Run<T> {
    /// The slot (term).
    pub slot: usize,
    /// The stretch (from the first sample a crossing at its start can be, to the last
    /// one a crossing at its end can be).
    pub samples: Range<usize>,
    /// First clipped sample.
    pub clip_start: RunIndex<T>,
    /// One past the last clipped sample.
    pub clip_end: RunIndex<T>,
    /// The cumulative entries at the stretch's ends as the run reads them: `[area,
    /// moment]` at `max(lo, start)` and at `min(hi, end)`, subtracted from the entries at
    /// the two indices (an end at a crossing reads its entry at the crossing instead).
    pub outer: [T; 4],
    /// The pair's crossing (its number among the pair's crossings) the run starts at.
    pub from: Option<usize>,
    /// The pair's crossing the run ends at.
    pub to: Option<usize>,
}

/// One part of a pair's sums: lane-wise samples, a closed-form run, or the crossing two
/// runs around it start and end at (before them).
#[derive(Clone, Debug, PartialEq)]
pub enum Piece<T> {
    /// Summed sample by sample, lane-wise.
    Lanes(Stretch),
    /// Summed in closed form.
    Run(Run<T>),
    /// Found at run time, for the runs after it.
    Crossing(Crossing<T>),
}

/// A run being gathered by [`pieces`]: its slot, first sample, crossing at its start, and
/// the end of the samples gathered so far.
struct OpenRun<'a, T> {
    slot: usize,
    term: &'a RunTerm<T>,
    start: usize,
    from: Option<usize>,
    end: usize,
}

/// The pieces of the samples that `slots` cover, in sample order: a stretch two slots
/// cover whose [`crossing`] exists splits there into the end of the left slot's run and
/// the start of the right one's; a stretch of one slot whose row has a [`RunTerm`] is (part
/// of) a run when the run reaches a crossing or has at least [`MIN_RUN_SAMPLES`] samples;
/// any other stretch is lane-wise. A crossing precedes the runs it bounds.
pub fn pieces<A: Arith>(
    out: &SampledOutput<A::T>,
    runs: &RunTables<A::T>,
    slots: &[usize],
) -> Vec<Piece<A::T>> {
    let mut pieces = Vec::new();
    let mut open: Option<OpenRun<A::T>> = None;
    let mut crossings = 0;
    let close =
        |pieces: &mut Vec<Piece<A::T>>, open: Option<OpenRun<A::T>>, to: Option<(usize, usize)>| {
            let Some(o) = open else { return };
            let end = to.map_or(o.end, |(_, hi)| hi);
            if o.from.is_none() && to.is_none() && o.end - o.start < MIN_RUN_SAMPLES {
                pieces.push(Piece::Lanes(Stretch {
                    samples: o.start..o.end,
                    slots: vec![o.slot],
                }));
                return;
            }
            let mut r = run(o.slot, o.term, o.start..end);
            r.from = o.from;
            r.to = to.map(|(j, _)| j);
            pieces.push(Piece::Run(r));
        };
    for s in stretches(out, slots) {
        let continues = |o: &Option<OpenRun<A::T>>, t: usize| {
            o.as_ref()
                .is_some_and(|o| o.slot == t && o.end == s.samples.start)
        };
        if let &[t] = s.slots.as_slice()
            && let Some(Some(term)) = runs.terms.get(t)
        {
            if continues(&open, t) {
                if let Some(o) = open.as_mut() {
                    o.end = s.samples.end;
                }
            } else {
                close(&mut pieces, open.take(), None);
                open = Some(OpenRun {
                    slot: t,
                    term,
                    start: s.samples.start,
                    from: None,
                    end: s.samples.end,
                });
            }
            continue;
        }
        let Some(c) = crossing::<A>(out, &runs.terms, &s) else {
            close(&mut pieces, open.take(), None);
            pieces.push(Piece::Lanes(s));
            continue;
        };
        let [t, u] = c.slots;
        let (Some(Some(left_term)), Some(Some(right_term))) =
            (runs.terms.get(t), runs.terms.get(u))
        else {
            close(&mut pieces, open.take(), None);
            pieces.push(Piece::Lanes(s));
            continue;
        };
        let left = if continues(&open, t) {
            open.take()
        } else {
            close(&mut pieces, open.take(), None);
            Some(OpenRun {
                slot: t,
                term: left_term,
                start: s.samples.start,
                from: None,
                end: s.samples.start,
            })
        };
        let (j, samples) = (crossings, c.samples.clone());
        crossings += 1;
        pieces.push(Piece::Crossing(c));
        close(&mut pieces, left, Some((j, samples.end)));
        open = Some(OpenRun {
            slot: u,
            term: right_term,
            start: samples.start,
            from: Some(j),
            end: s.samples.end,
        });
    }
    close(&mut pieces, open, None);
    pieces
}

/// The run of `term` (slot `slot`) over `samples`, without crossings.
fn run<T: Copy>(slot: usize, term: &RunTerm<T>, samples: Range<usize>) -> Run<T> {
    let (lo, hi) = (samples.start, samples.end);
    // The clip starts on the rising edge or at the peak, and ends after the plateau.
    let (p_lo, p_hi) = (lo.max(term.start), hi.min(term.peak_first));
    let clip_start = match term.rise {
        Some(edge) if p_lo < p_hi => RunIndex::Edge {
            edge,
            lo: p_lo,
            hi: p_hi,
        },
        _ => RunIndex::Fixed(p_lo),
    };
    let (q_lo, q_hi) = (lo.max(term.peak_last + 1), hi.min(term.end));
    let clip_end = match term.fall {
        Some(edge) if q_lo < q_hi => RunIndex::Edge {
            edge,
            lo: q_lo,
            hi: q_hi,
        },
        _ => RunIndex::Fixed(q_hi),
    };
    let a = term.cumulative[p_lo - term.start];
    let b = term.cumulative[q_hi - term.start];
    Run {
        slot,
        samples,
        clip_start,
        clip_end,
        outer: [a[0], a[1], b[0], b[1]],
        from: None,
        to: None,
    }
}

/// What the proven bound needs of output `k`'s runs in `plan`'s unrolled pairs
/// ([`crate::rust::proven::runs_bound`]); `None` when no pair sums a run for it.
pub fn runs_proof(plan: &Plan<f64>, k: usize) -> Option<RunsProof> {
    let cells = plan.cells.as_deref()?;
    if cells.form != CellForm::Unrolled {
        return None;
    }
    let out = &plan.outputs.get(k)?.method;
    let s = sampled_output(out, 0.0)?;
    let Method::Centroid { xs, .. } = out else {
        return None;
    };
    let tables = run_tables::<F64>(&s, xs);
    let runs_per_pair = unrolled_pairs(cells, plan.outputs.len())
        .iter()
        .map(|p| {
            pieces::<F64>(&s, &tables, &p.slots[k])
                .iter()
                .filter(|piece| matches!(piece, Piece::Run(_)))
                .count()
        })
        .max()
        .filter(|&r| r > 0)?;
    let terms = tables.terms.iter().flatten();
    Some(RunsProof {
        misassignment: terms.clone().map(|t| t.misassignment).sum(),
        longest_edge: terms.map(|t| t.longest_edge).max().unwrap_or(1),
        runs_per_pair,
    })
}

/// Every run of `out`'s pieces over the pairs' slot sets, for tests.
#[cfg(test)]
fn all_runs(out: &SampledOutput<f64>, runs: &RunTables<f64>, slots: &[usize]) -> usize {
    pieces::<F64>(out, runs, slots)
        .iter()
        .filter(|p| matches!(p, Piece::Run(_)))
        .count()
}

#[cfg(test)]
mod tests {
    use super::super::super::{Method, Row};
    use super::super::sampled_output;
    use super::*;
    use crate::rust::arith::F64;
    use fcl_runtime::fuzzy::TNorm;

    /// A triangle sampled at midpoints: rising, one peak, falling; the runs split where
    /// one slot alone covers, and the index lands on the sample the comparison picks but
    /// within the row's error of the level.
    #[test]
    fn a_triangle_row_is_a_run_with_exact_indices() {
        let n = 40;
        let xs: Vec<f64> = (0..n).map(|i| -1.0 + (i as f64 + 0.5) * 0.05).collect();
        let tri = |x: f64| (1.0 - (x + 0.3).abs() / 0.5).max(0.0);
        let values: Vec<f64> = xs.iter().map(|&x| tri(x)).collect();
        let start = values.iter().position(|&v| v > 0.0).unwrap();
        let end = values.iter().rposition(|&v| v > 0.0).unwrap() + 1;
        let method = Method::Centroid {
            implication: TNorm::Minimum,
            xs: xs.clone(),
            rows: vec![Some(Row {
                start,
                values: values[start..end].to_vec(),
            })],
        };
        let out = sampled_output(&method, 0.0).unwrap();
        let tables = run_tables::<F64>(&out, &xs);
        let term = tables.terms[0].as_ref().expect("a triangle qualifies");
        assert!(term.misassignment < 1e-12, "{}", term.misassignment);
        assert_eq!(all_runs(&out, &tables, &[0]), 1);
        let Piece::Run(run) = &pieces::<F64>(&out, &tables, &[0])[0] else {
            panic!("a run")
        };
        for degree in [0.05f64, 0.3, 0.5, 0.77, 0.999, 0.0, 2.0] {
            // The level: at most the maximum, whose samples it then leaves as they are.
            let w = degree.min(term.peak);
            let at = |i: &RunIndex<f64>| match *i {
                RunIndex::Fixed(s) => s,
                RunIndex::Edge { edge, lo, hi } => {
                    let z = edge.origin + (w - edge.base) * edge.inverse_slope;
                    z.clamp(lo as f64, hi as f64) as usize
                }
            };
            let (p, q) = (at(&run.clip_start), at(&run.clip_end));
            for (i, &v) in values.iter().enumerate().take(end).skip(start) {
                // The line may put a sample on the wrong side only within the row's
                // error of the level.
                let clipped = (p..q).contains(&i);
                assert!(
                    clipped == (v >= w) || (v - w).abs() <= term.error,
                    "sample {i} ({v}) at {w}: clip {p}..{q}, error {:e}",
                    term.error
                );
            }
        }
    }
}
