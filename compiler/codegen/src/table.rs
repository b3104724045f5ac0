//! The lookup-table backend: samples a lowered system on a grid over its input box into a
//! runtime [`Table`], and measures how far the table lies from the exact engine.
//!
//! [`build`] either takes a grid size ([`GridSize::Points`]) or searches the smallest grid
//! whose measured error meets a bound ([`GridSize::MaxError`]). Either way the result
//! carries the measured [`ErrorBound`] (see [`measure`] for what is checked and what that
//! guarantees). [`artifact`] turns a result into the files the CLI writes, and [`q15`]
//! quantises the values for cores without an FPU.

pub mod artifact;
pub mod grid;
pub mod measure;
pub mod q15;

#[cfg(test)]
mod tests;

use std::fmt;

use fcl_runtime::evaluator::Evaluator;
use fcl_runtime::fuzzy::{Engine, FuzzySystem, SystemError};
use fcl_runtime::table::{Axis, Table};

pub use measure::ErrorBound;

/// The seed of the random check points when none is given.
pub const DEFAULT_SEED: u64 = 0x5EED_7AB1E;
/// Sub-cells per table cell and axis on the dense check grid: the issue asks for a grid
/// at least 4× denser than the table.
pub const MIN_DENSITY: usize = 4;

/// How the grid's points are placed on each input.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GridKind {
    /// Evenly spaced from the input's min to its max.
    Uniform,
    /// Through every corner of every piecewise-linear term of the input (and the range
    /// ends), each interval split evenly (see [`grid::axes`]).
    Breakpoints,
}

/// How big the grid is.
#[derive(Clone, Debug, PartialEq)]
pub enum GridSize {
    /// Points per input: one count for all inputs, or one per input.
    Points(Vec<usize>),
    /// The smallest grid (the same count on every input) whose measured error is at most
    /// this, searched up to [`TableOptions::max_points`].
    MaxError(f64),
}

/// Everything that decides a table and its check.
#[derive(Clone, Debug, PartialEq)]
pub struct TableOptions {
    /// Node placement.
    pub kind: GridKind,
    /// Grid size or error bound.
    pub size: GridSize,
    /// Sub-cells per cell and axis on the dense check grid (at least [`MIN_DENSITY`]).
    pub density: usize,
    /// Number of seeded random check points.
    pub random_points: usize,
    /// Seed of the random check points (`Pcg64Mcg`); print it with the result.
    pub seed: u64,
    /// Largest count per input that a [`GridSize::MaxError`] search tries.
    pub max_points: usize,
}

impl Default for TableOptions {
    /// A uniform 33-point grid per input, checked 4× denser and on 10 000 random points.
    fn default() -> Self {
        TableOptions {
            kind: GridKind::Uniform,
            size: GridSize::Points(vec![33]),
            density: MIN_DENSITY,
            random_points: 10_000,
            seed: DEFAULT_SEED,
            max_points: 257,
        }
    }
}

/// Why no table was built.
#[derive(Clone, Debug, PartialEq)]
pub enum TableBuildError {
    /// The system cannot be evaluated (it fails validation).
    System(SystemError),
    /// The options or the input ranges do not make a grid.
    Grid(String),
    /// No grid up to the size limit meets the bound; the best one found is stated.
    BoundNotMet {
        /// The requested bound.
        bound: f64,
        /// The largest count per input tried.
        limit: usize,
        /// The count per input with the smallest measured error.
        best_points: usize,
        /// Its measured error.
        best_error: f64,
        /// The output where that grid's error is largest.
        worst_output: String,
        /// The input point where it is largest.
        worst_input: Vec<f64>,
    },
    /// The measured error is infinite: at `input` the exact engine and the table disagree
    /// on whether `output` is NaN (a region where the exact map is NaN, which a table
    /// cannot follow). A table there would carry no bound at all, so none is built.
    Unbounded {
        /// The output where it was found.
        output: String,
        /// The input where it was found.
        input: Vec<f64>,
    },
}

impl fmt::Display for TableBuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TableBuildError::System(m) => write!(f, "cannot evaluate the system: {m}"),
            TableBuildError::Grid(m) => write!(f, "{m}"),
            TableBuildError::BoundNotMet {
                bound,
                limit,
                best_points,
                best_error,
                worst_output,
                worst_input,
            } => write!(
                f,
                "no table grid up to {limit} points per input meets the error bound {bound:e}; \
                 the best was {best_points} points per input with a measured error of \
                 {best_error:e}, largest in output `{worst_output}` at input {worst_input:?}"
            ),
            TableBuildError::Unbounded { output, input } => write!(
                f,
                "the table's error cannot be bounded: at input {input:?} output `{output}` is \
                 NaN on one side (the exact engine or the table) and a number on the other; \
                 the exact map is NaN there (see docs/numbers.md for where the engine gives NaN)"
            ),
        }
    }
}

impl std::error::Error for TableBuildError {}

/// One grid tried and its measured error: what a search reports as it goes.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// Points per input.
    pub counts: Vec<usize>,
    /// Its measured error.
    pub max_abs: f64,
}

/// A built table with its measured bound.
#[derive(Clone, Debug)]
pub struct CompiledTable {
    /// The table, ready to evaluate or save.
    pub table: Table,
    /// How far it lies from the exact engine.
    pub bound: ErrorBound,
    /// The options it was built with.
    pub options: TableOptions,
    /// Every grid measured, in order (one for [`GridSize::Points`]).
    pub candidates: Vec<Candidate>,
}

/// Builds a table for `system` as `options` say, and measures its error.
///
/// # Errors
/// An invalid system, an unusable grid, or (with [`GridSize::MaxError`]) no grid up to the
/// limit that meets the bound.
pub fn build(
    system: &FuzzySystem,
    options: &TableOptions,
) -> Result<CompiledTable, TableBuildError> {
    build_observed(system, options, &mut |_| {})
}

/// [`build`], calling `observe` after each grid is measured, so that a front end can show
/// the progress of a long [`GridSize::MaxError`] search.
///
/// # Errors
/// As [`build`].
pub fn build_observed(
    system: &FuzzySystem,
    options: &TableOptions,
    observe: &mut dyn FnMut(&Candidate),
) -> Result<CompiledTable, TableBuildError> {
    let mut exact = exact_map(system)?;
    let source = Source {
        inputs: system.inputs.iter().map(|v| v.name.clone()).collect(),
        outputs: system.outputs.iter().map(|v| v.name.clone()).collect(),
        axes: &|counts| grid::axes(system, options.kind, counts),
    };
    run(&source, &mut exact, options, observe)
}

/// Tabulates any [`Evaluator`] (a function block already behind the trait, as an
/// experiment's controller holds it) over the box `ranges`, one `(min, max)` per input.
/// Only [`GridKind::Uniform`] applies: breakpoint grids need the system's terms. The
/// evaluator is sampled as it is; one with memory (`lock_previous`) should be fresh.
///
/// # Errors
/// As [`build`], and for a [`GridKind::Breakpoints`] grid or ranges that do not match the
/// evaluator.
pub fn build_for_evaluator(
    evaluator: &mut dyn Evaluator,
    input_names: Vec<String>,
    output_names: Vec<String>,
    ranges: &[(f64, f64)],
    options: &TableOptions,
) -> Result<CompiledTable, TableBuildError> {
    if options.kind != GridKind::Uniform {
        return Err(TableBuildError::Grid(
            "a breakpoint grid needs the fuzzy system's terms; tabulate the system instead".into(),
        ));
    }
    if ranges.len() != evaluator.n_inputs()
        || input_names.len() != evaluator.n_inputs()
        || output_names.len() != evaluator.n_outputs()
    {
        return Err(TableBuildError::Grid(format!(
            "the evaluator maps {} inputs to {} outputs; got {} ranges, {} input and {} output names",
            evaluator.n_inputs(),
            evaluator.n_outputs(),
            ranges.len(),
            input_names.len(),
            output_names.len()
        )));
    }
    let source = Source {
        inputs: input_names,
        outputs: output_names,
        axes: &|counts| grid::uniform_axes(ranges, counts),
    };
    run(
        &source,
        &mut |x, out| evaluator.evaluate(x, out),
        options,
        &mut |_| {},
    )
}

/// The exact engine of `system` as a map, reset before every point so that
/// `lock_previous` outputs do not depend on the order of the points (a table has no
/// memory).
fn exact_map(system: &FuzzySystem) -> Result<impl FnMut(&[f64], &mut [f64]), TableBuildError> {
    let mut engine = Engine::try_new(system.clone()).map_err(TableBuildError::System)?;
    Ok(move |x: &[f64], out: &mut [f64]| {
        engine.reset();
        engine.evaluate(x, out);
    })
}

/// The axes of a grid of given counts per input.
type AxesOf<'a> = &'a dyn Fn(&[usize]) -> Result<Vec<Axis>, TableBuildError>;

/// What is tabulated: names, and where the grid's nodes go.
struct Source<'a> {
    inputs: Vec<String>,
    outputs: Vec<String>,
    axes: AxesOf<'a>,
}

fn run(
    source: &Source<'_>,
    exact: &mut dyn FnMut(&[f64], &mut [f64]),
    options: &TableOptions,
    observe: &mut dyn FnMut(&Candidate),
) -> Result<CompiledTable, TableBuildError> {
    if options.density < MIN_DENSITY {
        return Err(TableBuildError::Grid(format!(
            "the check grid must be at least {MIN_DENSITY}× denser than the table, got {}×",
            options.density
        )));
    }
    let mut candidates = Vec::new();
    let mut try_counts = |counts: Vec<usize>| {
        let (table, bound) = sample_and_measure(source, exact, options, &counts)?;
        let candidate = Candidate {
            counts,
            max_abs: bound.max_abs,
        };
        observe(&candidate);
        candidates.push(candidate);
        Ok::<_, TableBuildError>((table, bound))
    };
    let (table, bound) = match &options.size {
        GridSize::Points(counts) => try_counts(counts.clone())?,
        GridSize::MaxError(bound) => {
            if !(bound.is_finite() && *bound > 0.0) {
                return Err(TableBuildError::Grid(format!(
                    "the error bound must be a positive number, got {bound}"
                )));
            }
            let limit = options.max_points;
            let pass =
                search(*bound, limit, &mut |n| try_counts(vec![n])).map_err(|e| match e {
                    SearchError::Build(e) => e,
                    SearchError::NotMet(best) => TableBuildError::BoundNotMet {
                        bound: *bound,
                        limit,
                        best_points: best.n,
                        best_error: best.bound.max_abs,
                        worst_output: source.outputs[best.bound.worst_output].clone(),
                        worst_input: best.bound.worst_input,
                    },
                })?;
            (pass.table, pass.bound)
        }
    };
    Ok(CompiledTable {
        table,
        bound,
        options: options.clone(),
        candidates,
    })
}

/// Samples the exact map at the grid's nodes and measures the result.
fn sample_and_measure(
    source: &Source<'_>,
    exact: &mut dyn FnMut(&[f64], &mut [f64]),
    options: &TableOptions,
    counts: &[usize],
) -> Result<(Table, ErrorBound), TableBuildError> {
    let axes = (source.axes)(counts)?;
    let lens: Vec<usize> = axes.iter().map(|a| a.points().len()).collect();
    grid::check_size(&lens, source.outputs.len(), options.density)?;
    let table = Table::from_fn(
        source.inputs.clone(),
        source.outputs.clone(),
        axes,
        &mut *exact,
    )
    .map_err(|e| TableBuildError::Grid(e.to_string()))?;
    let bound = measure::measure(
        &table,
        exact,
        options.density,
        options.random_points,
        options.seed,
    );
    if !bound.max_abs.is_finite() {
        return Err(TableBuildError::Unbounded {
            output: source.outputs[bound.worst_output].clone(),
            input: bound.worst_input.clone(),
        });
    }
    Ok((table, bound))
}

/// Levels of the breadth-first probe of the last octave when no count `2^k + 1` up to the
/// limit meets the bound: level `l` tries the `2^(l-1)` odd multiples of `1/2^l` of the
/// octave, so three levels try 7 counts.
const PROBE_LEVELS: u32 = 3;

/// Why a search found no grid.
#[derive(Debug)]
enum SearchError {
    /// A grid could not be built or measured.
    Build(TableBuildError),
    /// No count tried met the bound; the one with the smallest error (boxed: a table).
    NotMet(Box<Pass>),
}

impl From<TableBuildError> for SearchError {
    fn from(e: TableBuildError) -> Self {
        SearchError::Build(e)
    }
}

/// A count per input with its table and measured error: the search's answer (or, when
/// nothing met the bound, its best).
#[derive(Debug)]
struct Pass {
    n: usize,
    table: Table,
    bound: ErrorBound,
}

/// The smallest count `n` in `2..=limit` among those tried whose table meets `bound`.
///
/// The error does not fall monotonically as the grid grows (nodes that land on a term's
/// corner remove a kink's error, nodes beside it do not: a tipper with trapezoid inputs
/// measured 0.098 at 241 points, 0.187 at 249 and 0.119 at 257), so no step assumes it
/// does. Counts `2, 3, 5, …, 2^k + 1` and the limit are tried until one passes; when
/// none does, the last octave (between the last two of them) is probed breadth-first,
/// [`PROBE_LEVELS`] levels deep. From the first passing count, the gap down to the
/// largest failing count tried below it is bisected; a passing midpoint replaces the
/// answer. The answer is the smallest passing count tried, and it has been measured.
fn search(
    bound: f64,
    limit: usize,
    measure: &mut dyn FnMut(usize) -> Result<(Table, ErrorBound), TableBuildError>,
) -> Result<Pass, SearchError> {
    // Every count tried: its measured error and whether it met the bound.
    let mut tried: Vec<(usize, f64, bool)> = Vec::new();
    let mut best: Option<Pass> = None;
    let mut try_n = |n: usize, tried: &mut Vec<(usize, f64, bool)>, best: &mut Option<Pass>| {
        let (table, b) = measure(n)?;
        let met = b.meets(bound);
        tried.push((n, b.max_abs, met));
        let p = Pass { n, table, bound: b };
        if met {
            return Ok::<_, SearchError>(Some(p));
        }
        if best
            .as_ref()
            .is_none_or(|q| p.bound.max_abs < q.bound.max_abs)
        {
            *best = Some(p);
        }
        Ok(None)
    };
    let mut pass = None;
    let mut n = 2;
    while pass.is_none() {
        pass = try_n(n, &mut tried, &mut best)?;
        if n >= limit {
            break;
        }
        n = (2 * n - 1).min(limit);
    }
    if pass.is_none() {
        let below: Vec<usize> = tried.iter().map(|t| t.0).filter(|&t| t < limit).collect();
        let lo = below.last().copied().unwrap_or(limit);
        'probe: for level in 1..=PROBE_LEVELS {
            let parts = 1usize << level;
            for k in (1..parts).step_by(2) {
                let m = lo + (limit - lo) * k / parts;
                if tried.iter().any(|t| t.0 == m) {
                    continue;
                }
                if let Some(p) = try_n(m, &mut tried, &mut best)? {
                    pass = Some(p);
                    break 'probe;
                }
            }
        }
    }
    let Some(mut pass) = pass else {
        // At least the first count was tried and failed, so there is a best.
        return Err(best.map_or(
            SearchError::Build(TableBuildError::Grid("no grid was tried".into())),
            |b| SearchError::NotMet(Box::new(b)),
        ));
    };
    let largest_fail_below = |n: usize, tried: &[(usize, f64, bool)]| {
        tried
            .iter()
            .filter(|t| t.0 < n && !t.2)
            .map(|t| t.0)
            .max()
            .unwrap_or(1)
    };
    let mut fail = largest_fail_below(pass.n, &tried);
    while pass.n - fail > 1 {
        let mid = fail + (pass.n - fail) / 2;
        match try_n(mid, &mut tried, &mut best)? {
            Some(p) => {
                pass = p;
                fail = largest_fail_below(pass.n, &tried);
            }
            None => fail = mid,
        }
    }
    Ok(pass)
}
