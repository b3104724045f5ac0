//! Where a stretch that two slots cover changes hands (`--unroll`'s sampled centroid):
//! where the left slot's row falls and the right slot's rises, each sample `max(min(r_t,
//! w_t), min(r_u, w_u))` is the left clip up to a sample `c` and the right clip from it,
//! because `min(r_t, w_t) − min(r_u, w_u)` cannot grow with the sample. The generated code
//! finds `c` at run time (the prelude's `crossing`): an estimate from the two edges'
//! lines (`run_index`'s form), then a search on the two rows' samples themselves, one
//! sample at a time, to the first one whose right clip is the larger. The crossing is so
//! exact, not estimated: every sample is summed in the run of the slot whose clip is its
//! value, and the stretch becomes the end of one closed-form run and the start of the
//! next ([`super::runs::pieces`]), with no term in the proven bound of its own.

use std::ops::Range;

use super::runs::{Edge, RunTerm};
use super::{PaddedRow, SampledOutput, Stretch};
use crate::rust::arith::Arith;

/// The crossing of a stretch that two slots cover (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Crossing<T> {
    /// The left slot (its clip is the sample before the crossing), then the right one.
    pub slots: [usize; 2],
    /// The samples `lo..hi`: the crossing is one of `lo..=hi` (the right row is zero
    /// before `lo`, the left row from `hi` to the stretch's end).
    pub samples: Range<usize>,
    /// Per slot, its padded row's first sample (to slice the row's table at `samples`).
    pub row_starts: [usize; 2],
    /// Per slot, its row's samples at `samples`.
    pub rows: [Vec<T>; 2],
    /// The estimate's constants: the first sample of `samples` where the left row is
    /// below the right one (or `hi`), then the left row's falling edge and the right
    /// row's rising edge as `[base, inverse_slope, origin]` (`[0, 0, lo]` and `[0, 0,
    /// hi]` for an edge the row lacks, which leave the estimate as it is).
    pub guess: [T; 7],
}

/// The crossing of `stretch` when it has one: two slots, both with closed-form tables
/// (`terms`), one slot's row non-increasing and the other's non-decreasing from the first
/// sample where the latter is not zero to the end of the former, the first past its peak
/// and the second not yet past its maximum there, so that the runs on either side read
/// their tables with the crossing as a bound. `None` otherwise (the stretch stays
/// lane-wise).
pub fn crossing<A: Arith>(
    out: &SampledOutput<A::T>,
    terms: &[Option<RunTerm<A::T>>],
    stretch: &Stretch,
) -> Option<Crossing<A::T>> {
    let &[a, b] = stretch.slots.as_slice() else {
        return None;
    };
    [[a, b], [b, a]]
        .into_iter()
        .find_map(|slots| oriented::<A>(out, terms, stretch, slots))
}

/// [`crossing`] with `slots` as left and right.
fn oriented<A: Arith>(
    out: &SampledOutput<A::T>,
    terms: &[Option<RunTerm<A::T>>],
    stretch: &Stretch,
    slots: [usize; 2],
) -> Option<Crossing<A::T>> {
    let number = |x: f64| A::constant(x).ok();
    let [t, u] = slots;
    let (left, right) = (terms.get(t)?.as_ref()?, terms.get(u)?.as_ref()?);
    let (row_t, row_u) = (out.rows.get(t)?.as_ref()?, out.rows.get(u)?.as_ref()?);
    let value = |row: &PaddedRow<A::T>, i: usize| {
        i.checked_sub(row.start)
            .and_then(|j| row.values.get(j))
            .map_or(0.0, |&v| A::real(v))
    };
    let (lo, hi) = (stretch.samples.start, stretch.samples.end);
    let z = (lo..hi).find(|&i| value(row_u, i) > 0.0)?;
    if z < left.peak_first || z > left.end {
        return None;
    }
    // From `e` on the left row is zero, so the right clip is the sample there.
    let e = hi.min(left.end);
    let monotone = (z..e.saturating_sub(1))
        .all(|i| value(row_t, i) >= value(row_t, i + 1) && value(row_u, i) <= value(row_u, i + 1));
    if !monotone || e > right.peak_last + 1 {
        return None;
    }
    let below = (z..e)
        .find(|&i| value(row_t, i) < value(row_u, i))
        .unwrap_or(e);
    let edge = |edge: Option<Edge<A::T>>, absent: usize| match edge {
        Some(edge) => Some([edge.base, edge.inverse_slope, edge.origin]),
        None => Some([number(0.0)?, number(0.0)?, number(absent as f64)?]),
    };
    let [fb, fk, fo] = edge(left.fall, z)?;
    let [rb, rk, ro] = edge(right.rise, e)?;
    let slice = |row: &PaddedRow<A::T>| row.values[z - row.start..e - row.start].to_vec();
    Some(Crossing {
        slots,
        samples: z..e,
        row_starts: [row_t.start, row_u.start],
        rows: [slice(row_t), slice(row_u)],
        guess: [number(below as f64)?, fb, fk, fo, rb, rk, ro],
    })
}

#[cfg(test)]
mod tests {
    use super::super::super::{Method, Row};
    use super::super::runs::{Piece, pieces, run_tables};
    use super::super::sampled_output;
    use crate::rust::arith::F64;
    use crate::rust::arith::float64::{Crossing, crossing};
    use fcl_runtime::fuzzy::TNorm;

    /// Two triangles that overlap, the right one peaking after the left one ends: their
    /// two-slot stretch has a crossing,
    /// and at seeded degrees (zero, equal, one above the other, beyond the peaks) the
    /// prelude's crossing is the first sample whose right clip is the larger, searched by
    /// brute force, and the clips are so ordered around it.
    #[test]
    fn the_crossing_is_the_first_sample_the_right_clip_wins() {
        let n = 80;
        let xs: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) / n as f64).collect();
        let tri = |a: f64, b: f64, c: f64| {
            move |x: f64| {
                if x <= a || x >= c {
                    0.0
                } else if x <= b {
                    (x - a) / (b - a)
                } else {
                    (c - x) / (c - b)
                }
            }
        };
        let row = |f: &dyn Fn(f64) -> f64| {
            let v: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
            let start = v.iter().position(|&m| m > 0.0).unwrap();
            let end = v.iter().rposition(|&m| m > 0.0).unwrap() + 1;
            Some(Row {
                start,
                values: v[start..end].to_vec(),
            })
        };
        let method = Method::Centroid {
            implication: TNorm::Minimum,
            xs: xs.clone(),
            rows: vec![row(&tri(0.0, 0.3, 0.6)), row(&tri(0.4, 0.7, 1.0))],
        };
        let out = sampled_output(&method, 0.0).unwrap();
        let tables = run_tables::<F64>(&out, &xs);
        let all = pieces::<F64>(&out, &tables, &[0, 1]);
        let Some(Piece::Crossing(c)) = all.iter().find(|p| matches!(p, Piece::Crossing(_))) else {
            panic!("a crossing in {all:?}")
        };
        assert_eq!(c.slots, [0, 1]);
        let (lo, hi) = (c.samples.start, c.samples.end);
        let clip = |m: f64, w: f64| if m < w { m } else { w };
        for (w0, w1) in [
            (0.0, 0.0),
            (0.5, 0.5),
            (0.2, 0.9),
            (0.9, 0.2),
            (1.0, 1.0),
            (0.0, 0.7),
            (0.6, 0.0),
            (0.33, 0.34),
            (2.0, 0.1),
        ] {
            let at = Crossing {
                rows: [&c.rows[0], &c.rows[1]],
                guess: c.guess,
                range: [lo, hi],
            };
            let got = crossing([w0, w1], &at);
            let want = (lo..hi)
                .find(|&i| clip(c.rows[0][i - lo], w0) < clip(c.rows[1][i - lo], w1))
                .unwrap_or(hi);
            assert_eq!(got, want, "degrees {w0}, {w1}");
            for i in lo..hi {
                let (l, r) = (clip(c.rows[0][i - lo], w0), clip(c.rows[1][i - lo], w1));
                assert!((i < got) == (l >= r), "sample {i} at {w0}, {w1}: {l} {r}");
            }
        }
    }
}
