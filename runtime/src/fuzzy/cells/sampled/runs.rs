//! The sampled centroid's sums `(Σ y_i x_i, Σ y_i)` without visiting the samples.
//!
//! Under maximum aggregation and minimum implication each sample is
//! `y_i = max_t min(row_t[i], w_t)` over the fired terms `t` (degree `w_t`). When the fired
//! terms are unimodal in their rows (non-decreasing up to their maximum, non-increasing
//! after it: triangles, trapezoids, shoulders, Gaussians, bells…) and, in position order,
//! each overlaps only its neighbours, with the overlap on the left one's falling side and
//! the right one's rising side (as in a partition), the samples split into runs on each
//! of which one formula gives every `y_i`:
//! - `row_t[i]` itself: the sums are differences of the term's cumulative sums, kept at
//!   build time (prefix sums on the rising side, suffix sums on the falling side, so that a
//!   run near a zero of the term subtracts small numbers);
//! - the clip level `w_t`: `n w_t` and `w_t Σ x_i`, with `Σ x_i` in closed form.
//!
//! The run boundaries are decided by the very comparisons the sequential code makes at each
//! sample: `row < w` for the clip (the minimum's `m < w`), `max(a, b)` between neighbours.
//! Each boundary is first estimated from a straight line through the edge's end samples
//! and then corrected by evaluating the predicate at the neighbouring samples until it
//! changes (the predicates are monotone on the side they are used on), so that every
//! sample is assigned to the formula whose value the sequential maximum takes there: the
//! samples summed are the same numbers, and only the rounding of the sums changes. The cost
//! is a few table reads per fired term, whatever the resolution.
//!
//! A fired set outside this shape (a term not unimodal, three terms overlapping, a term
//! inside another) is left to the lane-wise sums ([`RunSums::sums`] returns `None`).

/// A straight line `at_zero + slope · i` in the sample index `i`, through an edge's end
/// samples: only a guess of where a value is reached (NaN for an edge of one sample,
/// which the search then starts from its low end).
#[derive(Clone, Copy, Debug)]
struct Line {
    at_zero: f64,
    slope: f64,
}

impl Line {
    fn through(i0: usize, v0: f64, i1: usize, v1: f64) -> Line {
        let slope = (v1 - v0) / (i1 as f64 - i0 as f64);
        Line {
            at_zero: v0 - slope * i0 as f64,
            slope,
        }
    }

    /// The (fractional) index where the line takes `v`.
    fn index_of(self, v: f64) -> f64 {
        (v - self.at_zero) / self.slope
    }
}

/// A unimodal term's non-zero samples `start..end`: non-decreasing on
/// `start..=peak_first`, at its maximum on `peak_first..=peak_last`, non-increasing on
/// `peak_last..end`.
#[derive(Clone, Copy, Debug)]
struct Shape {
    start: usize,
    end: usize,
    peak_first: usize,
    peak_last: usize,
    /// The rising edge `start..=peak_first` and the falling edge `peak_last..end`, for
    /// guesses.
    rise: Line,
    fall: Line,
    /// The term's first entry in [`RunSums::cumulative`] (`end - start + 1` entries, one per
    /// boundary between samples).
    offset: usize,
}

/// The cumulative sums of a term's row at the boundary before sample `start + j`.
#[derive(Clone, Copy, Debug)]
struct Cumulative {
    /// `Σ row[i]` and `Σ row[i] x_i` over `start..start + j`.
    area_before: f64,
    moment_before: f64,
    /// The same over `start + j..end`.
    area_after: f64,
    moment_after: f64,
}

/// The centroid sums of some samples: `Σ y_i x_i` and `Σ y_i`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(in super::super) struct Sums {
    /// `Σ y_i x_i`.
    pub(in super::super) moment: f64,
    /// `Σ y_i`.
    pub(in super::super) area: f64,
}

impl Sums {
    fn add(&mut self, other: Sums) {
        self.moment += other.moment;
        self.area += other.area;
    }

    /// The centroid `moment / area` (NaN for zero area).
    pub(in super::super) fn centroid(self) -> f64 {
        self.moment / self.area
    }
}

/// Largest cumulative tables of one output, in bytes (256 kB): beyond, the output keeps
/// the lane-wise sums only, so that the plan's budget is not spent on them.
const MAX_RUN_TABLE_BYTES: usize = 1 << 18;

/// An output's terms as runs sum them (see the module documentation).
#[derive(Clone, Debug)]
pub(in super::super) struct RunSums {
    /// Per term: its shape, or `None` when it is zero everywhere (`Some` of an empty
    /// range is never stored) or not unimodal.
    shapes: Vec<Option<Shape>>,
    /// Whether term `t` is zero at every sample (skipped when fired).
    empty: Vec<bool>,
    cumulative: Vec<Cumulative>,
    /// The output's lower end and the sample step: `x_i = min + (i + ½) dx`.
    min: f64,
    dx: f64,
}

impl RunSums {
    /// The run tables of an output's sample `rows` (`rows[t * xs.len() + i]`), with its
    /// terms' non-zero ranges and its sample positions `xs`, or `None` when no term is
    /// unimodal or the tables would exceed [`MAX_RUN_TABLE_BYTES`].
    pub(in super::super) fn build(
        rows: &[f64],
        nonzero: &[(usize, usize)],
        xs: &[f64],
        (min, dx): (f64, f64),
    ) -> Option<RunSums> {
        let resolution = xs.len();
        let entries: usize = nonzero.iter().map(|&(s, e)| e - s + 1).sum();
        if entries * size_of::<Cumulative>() > MAX_RUN_TABLE_BYTES {
            return None;
        }
        let mut cumulative = Vec::with_capacity(entries);
        let mut shapes = Vec::with_capacity(nonzero.len());
        for (t, &(start, end)) in nonzero.iter().enumerate() {
            let row = &rows[t * resolution..(t + 1) * resolution];
            let shape = (start < end)
                .then(|| unimodal(row, start, end, cumulative.len()))
                .flatten();
            if shape.is_some() {
                cumulative.extend(cumulative_sums(&row[start..end], &xs[start..end]));
            }
            shapes.push(shape);
        }
        shapes.iter().any(Option::is_some).then(|| RunSums {
            empty: nonzero.iter().map(|&(s, e)| s >= e).collect(),
            shapes,
            cumulative,
            min,
            dx,
        })
    }

    /// Bytes of the tables.
    pub(in super::super) fn bytes(&self) -> usize {
        self.cumulative.len() * size_of::<Cumulative>()
            + self.shapes.len() * (size_of::<Option<Shape>>() + 1)
    }

    /// The sums over every sample of the fired terms (bit `t` of `fired`, degree
    /// `degrees[t]`, which it sets back to 0), or `None`, touching nothing, when the fired
    /// set is not of the shape the runs need (the caller then sums sample by sample).
    /// `rows` holds one row per term, all of one length (the lane-wise sums' padded
    /// rows).
    #[inline]
    pub(in super::super) fn sums(
        &self,
        rows: &[f64],
        degrees: &mut [f64],
        fired: u64,
    ) -> Option<Sums> {
        let resolution = rows.len() / self.shapes.len();
        let mut sums = Sums::default();
        // The previous fired term: where its own samples began, and the end of the one
        // before it (which the current one must not reach into).
        let mut previous: Option<Fired> = None;
        let mut before_end = 0;
        let mut mask = fired;
        while mask != 0 {
            let t = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            if self.empty[t] {
                continue;
            }
            let shape = self.shapes[t].as_ref()?;
            let row = &rows[t * resolution..(t + 1) * resolution];
            let w = degrees[t];
            let mut own_start = shape.start;
            if let Some(p) = previous {
                if shape.start < p.shape.start
                    || shape.end < p.shape.end
                    || shape.start < before_end
                {
                    return None;
                }
                if shape.start < p.shape.end {
                    // The overlap must be on p's falling and this term's rising side.
                    if shape.start < p.shape.peak_first || p.shape.end > shape.peak_last + 1 {
                        return None;
                    }
                    own_start = crossing(&p, row, w, shape);
                    sums.add(self.own_sums(&p, p.own_start, own_start));
                } else {
                    sums.add(self.own_sums(&p, p.own_start, p.shape.end));
                }
                before_end = p.shape.end;
            }
            previous = Some(Fired {
                shape,
                row,
                w,
                clip: clip(row, w, shape),
                own_start,
            });
        }
        if let Some(p) = previous {
            sums.add(self.own_sums(&p, p.own_start, p.shape.end));
        }
        let mut mask = fired;
        while mask != 0 {
            degrees[mask.trailing_zeros() as usize] = 0.0;
            mask &= mask - 1;
        }
        Some(sums)
    }

    /// The sums of a fired term's samples `a..b`, where it is the maximum: its row below
    /// the clip, the clip level on `clip`.
    #[inline(always)]
    fn own_sums(&self, f: &Fired, a: usize, b: usize) -> Sums {
        let (p, q) = (f.clip.0.clamp(a, b), f.clip.1.clamp(a, b));
        let mut sums = self.row_sums(f.shape, a, p);
        let n = (q - p) as f64;
        // Σ x_i over p..q: n (min + dx (p + q) / 2).
        let xs = n * (self.min + self.dx * (0.5 * (p + q) as f64));
        sums.add(Sums {
            moment: f.w * xs,
            area: f.w * n,
        });
        sums.add(self.row_sums(f.shape, q, b));
        sums
    }

    /// `Σ row[i] x_i` and `Σ row[i]` over `a..b` (`a <= b`) from the cumulative sums:
    /// prefix sums up to the first peak sample, suffix sums from it. Without branches: the
    /// part on the other side of the peak is then an exact zero (`c - c`).
    #[inline(always)]
    fn row_sums(&self, shape: &Shape, a: usize, b: usize) -> Sums {
        let c = &self.cumulative[shape.offset..=shape.offset + (shape.end - shape.start)];
        let (ja, jb) = (a - shape.start, b - shape.start);
        let jm = (shape.peak_first - shape.start).clamp(ja, jb);
        Sums {
            moment: (c[jm].moment_before - c[ja].moment_before)
                + (c[jm].moment_after - c[jb].moment_after),
            area: (c[jm].area_before - c[ja].area_before) + (c[jm].area_after - c[jb].area_after),
        }
    }
}

/// A fired term during [`RunSums::sums`].
#[derive(Clone, Copy)]
struct Fired<'a> {
    shape: &'a Shape,
    row: &'a [f64],
    w: f64,
    /// The samples `clip.0..clip.1` where the minimum takes `w` (`row >= w`).
    clip: (usize, usize),
    /// The first sample where this term is the maximum.
    own_start: usize,
}

/// The minimum under the implication, as the sequential code computes it.
#[inline(always)]
fn clipped(m: f64, w: f64) -> f64 {
    if m < w { m } else { w }
}

/// The samples where `min(row, w)` is `w` (`row >= w`): an interval around the peak,
/// empty (at the first peak sample) when the maximum is below `w`.
#[inline(always)]
fn clip(row: &[f64], w: f64, shape: &Shape) -> (usize, usize) {
    let peak = shape.peak_first;
    if row[peak] < w {
        return (peak, peak);
    }
    let p = first_true(
        shape.start,
        peak,
        shape.rise.index_of(w),
        // `!(row < w)`, the minimum's choice of `w`: the rows are finite (checked at
        // build) and `w` a fired degree, so no NaN makes the two differ.
        |i| row[i] >= w,
    );
    let q = first_true(
        shape.peak_last,
        shape.end,
        shape.fall.index_of(w) + 1.0,
        |i| row[i] < w,
    );
    (p, q)
}

/// The first sample of the overlap `next.start..left.shape.end` where the right term's
/// clipped row exceeds the left one's (`max` then takes the right one): the left one is
/// non-increasing and the right one non-decreasing there, so the comparison changes once.
#[inline(always)]
fn crossing(left: &Fired, row: &[f64], w: f64, next: &Shape) -> usize {
    let (l, r) = (left.shape.fall, next.rise);
    let at = (r.at_zero - l.at_zero) / (l.slope - r.slope);
    let level = r.at_zero + r.slope * at;
    let guess = if level <= w.min(left.w) {
        at
    } else if w <= left.w {
        l.index_of(w) + 1.0
    } else {
        r.index_of(left.w)
    };
    first_true(next.start, left.shape.end, guess, |i| {
        clipped(row[i], w) > clipped(left.row[i], left.w)
    })
}

/// The first `i` in `lo..hi` where `pred` holds (`hi` if none), for a `pred` that is false
/// and then true on `lo..hi`: from `guess` (truncated and clamped, NaN to `lo`: only a
/// start, so no `floor` or `ceil`, which baseline x86-64 calls out of line for), stepping
/// while the predicate says the boundary lies further.
#[inline(always)]
fn first_true(lo: usize, hi: usize, guess: f64, pred: impl Fn(usize) -> bool) -> usize {
    let mut i = ((guess as isize).max(lo as isize) as usize).min(hi);
    // One step each way without a branch (the guess is mostly within a sample of the
    // boundary), at indices clamped into `lo..hi` (or `lo`, which every caller's row has);
    // the loops then rarely run.
    let last = hi.saturating_sub(1).max(lo);
    i -= usize::from((i > lo) & pred(i.max(lo + 1) - 1));
    i += usize::from((i < hi) & !pred(i.min(last)));
    while i > lo && pred(i - 1) {
        i -= 1;
    }
    while i < hi && !pred(i) {
        i += 1;
    }
    i
}

/// The shape of `row`'s non-zero samples `start..end` (with `start < end`), or `None` when
/// they are not finite, non-negative and unimodal.
fn unimodal(row: &[f64], start: usize, end: usize, offset: usize) -> Option<Shape> {
    let values = &row[start..end];
    if values.iter().any(|v| !v.is_finite() || *v < 0.0) {
        return None;
    }
    let max = values.iter().copied().fold(0.0, f64::max);
    let peak_first = start + values.iter().position(|&v| v == max)?;
    let peak_last = start + values.iter().rposition(|&v| v == max)?;
    let rising = row[start..=peak_first].windows(2).all(|w| w[0] <= w[1]);
    let plateau = row[peak_first..=peak_last].iter().all(|&v| v == max);
    let falling = row[peak_last..end].windows(2).all(|w| w[0] >= w[1]);
    (rising && plateau && falling).then(|| Shape {
        start,
        end,
        peak_first,
        peak_last,
        rise: Line::through(start, row[start], peak_first, row[peak_first]),
        fall: Line::through(peak_last, row[peak_last], end - 1, row[end - 1]),
        offset,
    })
}

/// The cumulative sums at each boundary of `values` (at positions `xs`): prefix sums in
/// sample order, suffix sums in reverse order.
fn cumulative_sums(values: &[f64], xs: &[f64]) -> Vec<Cumulative> {
    let n = values.len();
    let mut c = vec![
        Cumulative {
            area_before: 0.0,
            moment_before: 0.0,
            area_after: 0.0,
            moment_after: 0.0,
        };
        n + 1
    ];
    for j in 0..n {
        c[j + 1].area_before = c[j].area_before + values[j];
        c[j + 1].moment_before = c[j].moment_before + values[j] * xs[j];
    }
    for j in (0..n).rev() {
        c[j].area_after = c[j + 1].area_after + values[j];
        c[j].moment_after = c[j + 1].moment_after + values[j] * xs[j];
    }
    c
}
