//! Where a table's nodes go: uniform grids, or grids through every corner of every
//! piecewise-linear input term.
//!
//! A Mamdani system over triangles and trapezoids is smooth between the terms' corners
//! and kinks at them, so a grid through the corners avoids the largest interpolation
//! errors of a uniform grid of the same size.

use fcl_runtime::fuzzy::{FuzzySystem, InputVariable, Term};
use fcl_runtime::table::Axis;

use super::{GridKind, TableBuildError};

/// The most values (nodes times outputs) a table may hold: 2^22 = 4 194 304, 32 MiB of
/// `f64`. Above it `build` refuses before allocating anything (a million points per
/// axis of a two-input system would need 8 TB); the check grid, `density`× denser per
/// axis, is bounded by [`MAX_CHECK_POINTS`].
pub const MAX_TABLE_VALUES: usize = 1 << 22;

/// The most points of the dense check grid: 2^28, about 268 million engine evaluations.
pub const MAX_CHECK_POINTS: usize = 1 << 28;

/// Refuses a grid of `lens` points per axis (and `outputs` outputs, checked `density`×
/// denser) above [`MAX_TABLE_VALUES`] or [`MAX_CHECK_POINTS`]; the products are checked,
/// so no count overflows. The one place table sizes are computed before allocating.
pub fn check_size(lens: &[usize], outputs: usize, density: usize) -> Result<(), TableBuildError> {
    let too_big = || {
        TableBuildError::Grid(format!(
            "a grid of {} points per input with {outputs} outputs is above the limit of \
             {MAX_TABLE_VALUES} table values (nodes times outputs) or {MAX_CHECK_POINTS} check \
             points ({density}× denser per input); use fewer points",
            lens.iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join("x")
        ))
    };
    lens.iter()
        .try_fold(outputs.max(1), |acc, &n| acc.checked_mul(n))
        .filter(|&v| v <= MAX_TABLE_VALUES)
        .ok_or_else(too_big)?;
    lens.iter()
        .try_fold(1usize, |acc, &n| {
            n.checked_sub(1)?
                .checked_mul(density)?
                .checked_add(1)
                .and_then(|d| acc.checked_mul(d))
        })
        .filter(|&v| v <= MAX_CHECK_POINTS)
        .ok_or_else(too_big)?;
    Ok(())
}

/// The axes of a grid of `counts[k]` points on input `k` (one count for all inputs when
/// `counts` has one element). For [`GridKind::Breakpoints`] the count sets the spacing:
/// each interval between consecutive corners is split into the fewest equal parts no
/// longer than a uniform grid's of that count, so the axis has at least `count` points.
pub fn axes(
    system: &FuzzySystem,
    kind: GridKind,
    counts: &[usize],
) -> Result<Vec<Axis>, TableBuildError> {
    let n = system.inputs.len();
    if counts.len() != 1 && counts.len() != n {
        return Err(TableBuildError::Grid(format!(
            "{} grid sizes given for {n} inputs (give one for all, or one per input)",
            counts.len()
        )));
    }
    system
        .inputs
        .iter()
        .enumerate()
        .map(|(k, input)| {
            let count = counts[if counts.len() == 1 { 0 } else { k }];
            if count < 2 {
                return Err(TableBuildError::Grid(format!(
                    "input `{}` needs at least 2 grid points, got {count}",
                    input.name
                )));
            }
            check_range(input)?;
            check_size(&[count], 1, 1)?;
            let axis = match kind {
                GridKind::Uniform => Axis::uniform(input.min, input.max, count),
                GridKind::Breakpoints => Axis::new(aligned_points(input, count)),
            };
            axis.map_err(|e| TableBuildError::Grid(format!("input `{}`: {e}", input.name)))
        })
        .collect()
}

/// Uniform axes over explicit ranges, one `(min, max)` per input: tables of evaluators
/// whose box is given by their user (a controller's input range) rather than a system.
pub fn uniform_axes(ranges: &[(f64, f64)], counts: &[usize]) -> Result<Vec<Axis>, TableBuildError> {
    let n = ranges.len();
    if counts.len() != 1 && counts.len() != n {
        return Err(TableBuildError::Grid(format!(
            "{} grid sizes given for {n} inputs (give one for all, or one per input)",
            counts.len()
        )));
    }
    ranges
        .iter()
        .enumerate()
        .map(|(k, &(min, max))| {
            let count = counts[if counts.len() == 1 { 0 } else { k }];
            check_size(&[count], 1, 1)?;
            Axis::uniform(min, max, count)
                .map_err(|e| TableBuildError::Grid(format!("input {k}: {e}")))
        })
        .collect()
}

fn check_range(input: &InputVariable) -> Result<(), TableBuildError> {
    if input.min.is_finite() && input.max.is_finite() && input.min < input.max {
        Ok(())
    } else {
        Err(TableBuildError::Grid(format!(
            "input `{}` has range [{}, {}]; a table needs a finite range with min < max",
            input.name, input.min, input.max
        )))
    }
}

/// The range ends and every term corner strictly inside, each interval refined.
fn aligned_points(input: &InputVariable, count: usize) -> Vec<f64> {
    let (min, max) = (input.min, input.max);
    let mut corners = vec![min, max];
    for t in &input.terms {
        corners.extend(
            term_corners(&t.term)
                .into_iter()
                .filter(|&x| min < x && x < max),
        );
    }
    corners.sort_by(f64::total_cmp);
    corners.dedup();
    let spacing = (max - min) / (count - 1) as f64;
    let mut points = vec![min];
    for w in corners.windows(2) {
        let parts = ((w[1] - w[0]) / spacing * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        for j in 1..parts {
            points.push(w[0] + (w[1] - w[0]) * (j as f64 / parts as f64));
        }
        points.push(w[1]);
    }
    points
}

/// Where a term's membership has a kink or a jump (finite values only).
pub fn term_corners(term: &Term) -> Vec<f64> {
    let xs = match term {
        Term::Triangle { a, b, c } => vec![*a, *b, *c],
        Term::Trapezoid { a, b, c, d } => vec![*a, *b, *c, *d],
        Term::Ramp { start, end } | Term::Rectangle { start, end } => vec![*start, *end],
        Term::Binary { start, .. } => vec![*start],
        Term::Discrete { points } | Term::Singletons { points } => {
            points.iter().map(|p| p.0).collect()
        }
        _ => Vec::new(),
    };
    xs.into_iter().filter(|x| x.is_finite()).collect()
}
