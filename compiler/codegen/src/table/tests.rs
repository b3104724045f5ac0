//! Grid placement, the measured bound, the search and the artifacts, on small systems
//! lowered from source.

use super::*;
use fcl_compiler::lower::compile_source;

const PAPER: &str = include_str!("../../../../models/paper-fuzzy-pid.fcl");

fn paper() -> FuzzySystem {
    compile_source("paper-fuzzy-pid.fcl", PAPER)
        .unwrap()
        .systems
        .remove(0)
}

fn options(size: GridSize) -> TableOptions {
    TableOptions {
        size,
        random_points: 500,
        ..TableOptions::default()
    }
}

#[test]
fn breakpoint_grids_hold_every_term_corner_and_are_at_least_as_fine_as_uniform() {
    let system = paper();
    let axes = grid::axes(&system, GridKind::Breakpoints, &[17]).unwrap();
    let points = axes[0].points();
    for corner in [-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0] {
        assert!(points.contains(&corner), "{corner} missing from {points:?}");
    }
    let widest = points.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    assert!(widest <= 6.0 / 16.0 + 1e-12, "{widest}");
    assert_eq!(points.len(), 19, "3 parts per unit interval: {points:?}");
    let uniform = grid::axes(&system, GridKind::Uniform, &[17, 5]).unwrap();
    assert_eq!(
        (uniform[0].points().len(), uniform[1].points().len()),
        (17, 5)
    );
    assert!(grid::axes(&system, GridKind::Uniform, &[17, 5, 3]).is_err());
    assert!(grid::axes(&system, GridKind::Uniform, &[1]).is_err());
}

#[test]
fn the_table_agrees_with_the_engine_at_its_nodes_and_the_bound_is_the_worst_checked_point() {
    let system = paper();
    let compiled = build(&system, &options(GridSize::Points(vec![9]))).unwrap();
    let mut engine = Engine::new(system.clone());
    let mut want = [0.0; 3];
    let mut got = [0.0; 3];
    for &e in compiled.table.axes()[0].points() {
        for &ec in compiled.table.axes()[1].points() {
            engine.evaluate(&[e, ec], &mut want);
            compiled.table.evaluate(&[e, ec], &mut got);
            assert_eq!(want, got, "node ({e}, {ec})");
        }
    }
    let b = &compiled.bound;
    assert_eq!(b.dense_points, 33 * 33);
    assert!(b.max_abs > 0.0 && b.max_abs == b.per_output[b.worst_output]);
    compiled.table.evaluate(&b.worst_input, &mut got);
    engine.evaluate(&b.worst_input, &mut want);
    assert_eq!(
        (got[b.worst_output] - want[b.worst_output]).abs(),
        b.max_abs
    );
}

#[test]
fn finer_grids_measure_smaller_errors() {
    let system = paper();
    let coarse = build(&system, &options(GridSize::Points(vec![5]))).unwrap();
    let fine = build(&system, &options(GridSize::Points(vec![33]))).unwrap();
    assert!(
        fine.bound.max_abs < coarse.bound.max_abs / 2.0,
        "{} vs {}",
        fine.bound.max_abs,
        coarse.bound.max_abs
    );
}

#[test]
fn the_max_error_search_returns_a_grid_that_meets_the_bound_and_a_smaller_one_that_does_not() {
    let system = paper();
    let bound = 0.1;
    let compiled = build(&system, &options(GridSize::MaxError(bound))).unwrap();
    assert!(compiled.bound.meets(bound));
    let n = compiled.table.axes()[0].points().len();
    let failed: Vec<_> = compiled
        .candidates
        .iter()
        .filter(|c| c.max_abs > bound)
        .collect();
    assert!(
        failed.iter().any(|c| c.counts == vec![n - 1]),
        "{:?}",
        compiled.candidates
    );
}

/// A search over a made-up error profile: the tipper with trapezoid inputs of issue 12,
/// where 241 points per input measured 0.098, 249 measured 0.187 and 257 measured 0.119,
/// and every other count stays above 0.1. The search must find 241 for a bound of 0.1
/// although the error does not fall with the grid (the limit, 257, fails).
#[test]
fn the_max_error_search_finds_a_passing_grid_below_a_failing_limit_when_the_error_is_not_monotone()
{
    let tiny = build(&paper(), &options(GridSize::Points(vec![2]))).unwrap();
    let profile = |n: usize| match n {
        241 => 0.098,
        249 => 0.187,
        257 => 0.119,
        _ => 0.1 + 10.0 / n as f64,
    };
    let mut tried = Vec::new();
    let mut measure = |n: usize| {
        tried.push(n);
        let bound = ErrorBound {
            max_abs: profile(n),
            ..tiny.bound.clone()
        };
        Ok((tiny.table.clone(), bound))
    };
    let pass = search(0.1, 257, &mut measure).expect("241 meets the bound");
    assert_eq!(pass.n, 241, "tried {tried:?}");
    assert_eq!(pass.bound.max_abs, 0.098);
    assert!(tried.contains(&257) && tried.contains(&240), "{tried:?}");
    // With a passing count at the limit as well, the answer is still the smallest tried.
    let mut tried = Vec::new();
    let mut measure = |n: usize| {
        tried.push(n);
        let e = if n == 257 || n == 241 {
            0.05
        } else {
            profile(n)
        };
        let bound = ErrorBound {
            max_abs: e,
            ..tiny.bound.clone()
        };
        Ok((tiny.table.clone(), bound))
    };
    let pass = search(0.1, 257, &mut measure).expect("257 meets the bound");
    let smallest = tried
        .iter()
        .filter(|&&n| n == 241 || n == 257)
        .min()
        .copied();
    assert_eq!(Some(pass.n), smallest, "tried {tried:?}");
}

#[test]
fn an_impossible_bound_fails_and_states_the_best_grid() {
    let system = paper();
    let o = TableOptions {
        max_points: 9,
        ..options(GridSize::MaxError(1e-9))
    };
    let mut tried = Vec::new();
    let err = build_observed(&system, &o, &mut |c| tried.push(c.clone())).unwrap_err();
    let TableBuildError::BoundNotMet {
        best_points,
        best_error,
        limit,
        ..
    } = &err
    else {
        panic!("{err:?}");
    };
    // The best is the smallest error tried, wherever it is: for the paper's system 8
    // points per input measured less than the limit, 9.
    let best = tried
        .iter()
        .min_by(|a, b| a.max_abs.total_cmp(&b.max_abs))
        .expect("grids were tried");
    assert_eq!(*limit, 9);
    assert_eq!(
        (vec![*best_points], *best_error),
        (best.counts.clone(), best.max_abs)
    );
    assert!(tried.iter().any(|c| c.counts == vec![9]), "{tried:?}");
    assert!(*best_error > 1e-9);
    assert!(
        err.to_string()
            .starts_with("no table grid up to 9 points per input meets the error bound 1e-9"),
        "{err}"
    );
    for bad in [0.0, -1.0, f64::NAN] {
        assert!(matches!(
            build(&system, &options(GridSize::MaxError(bad))),
            Err(TableBuildError::Grid(_))
        ));
    }
    let sparse = TableOptions {
        density: 3,
        ..options(GridSize::Points(vec![5]))
    };
    assert!(build(&system, &sparse).is_err());
}

#[test]
fn the_seed_decides_the_random_points() {
    let system = paper();
    let a = build(
        &system,
        &TableOptions {
            density: 4,
            ..options(GridSize::Points(vec![5]))
        },
    )
    .unwrap();
    let b = build(
        &system,
        &TableOptions {
            seed: 7,
            ..options(GridSize::Points(vec![5]))
        },
    )
    .unwrap();
    let again = build(&system, &options(GridSize::Points(vec![5]))).unwrap();
    assert_eq!(a.bound, again.bound);
    assert_eq!(b.bound.seed, 7);
}

#[test]
fn csv_and_header_describe_the_table() {
    let system = paper();
    let compiled = build(&system, &options(GridSize::Points(vec![3, 2]))).unwrap();
    let csv = artifact::csv(&compiled.table);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "e,ec,dKp,dKi,dKd");
    assert_eq!(lines.len(), 1 + 6);
    assert!(lines[1].starts_with("-3,-3,"), "{}", lines[1]);
    assert!(lines[2].starts_with("-3,3,"), "{}", lines[2]);
    let row: Vec<f64> = lines[6].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(&row[2..], &compiled.table.values()[15..18]);
    let header = artifact::header("models/paper-fuzzy-pid.fcl", PAPER, &compiled);
    assert!(
        header.starts_with("# fcl table: source models/paper-fuzzy-pid.fcl sha256 "),
        "{header}"
    );
    assert!(header.contains(&artifact::source_hash(PAPER)));
    assert!(
        header.contains("grid uniform 3x2 (from grid 3,2)"),
        "{header}"
    );
    assert!(header.contains(&format!("seed {DEFAULT_SEED}")), "{header}");
    assert!(
        header.ends_with(&format!("{} bytes", artifact::table_bytes(&compiled).len())),
        "{header}"
    );
    assert_eq!(
        artifact::source_hash("abc"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
}

#[test]
fn q15_codes_decode_to_within_half_a_step_and_their_error_is_measured() {
    let system = paper();
    let compiled = build(&system, &options(GridSize::Points(vec![17]))).unwrap();
    let q = q15::quantise(&system, &compiled).unwrap();
    assert_eq!(q.codes.len(), compiled.table.values().len());
    assert_eq!(q.value_bytes(), 2 * 17 * 17 * 3);
    let step = 1.0 / 32768.0;
    for (d, v) in q.table.values().iter().zip(compiled.table.values()) {
        assert!((d - v).abs() <= step / 2.0 + 1e-15, "{d} vs {v}");
    }
    assert!((q.bound.max_abs - compiled.bound.max_abs).abs() <= step);
}

/// An output term that lies outside its range (a warning, not an error) has no area there,
/// so the exact centroid is NaN wherever only it fires: a table cannot carry a bound.
const NAN_REGION: &str = "
FUNCTION_BLOCK f
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY x
  RANGE := (0 .. 1);
  TERM lo := TRIAN 0 0 0.6;
  TERM hi := TRIAN 0.4 1 1;
END_FUZZIFY
DEFUZZIFY y
  RANGE := (0 .. 1);
  TERM a := TRIAN 0 0.5 1;
  TERM far := TRIAN 5 6 7;
  METHOD : COG;
  DEFAULT := 0;
END_DEFUZZIFY
RULEBLOCK r
  RULE 1 : IF x IS lo THEN y IS a;
  RULE 2 : IF x IS hi THEN y IS far;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

#[test]
fn a_nan_region_is_an_error_not_an_infinite_bound() {
    let system = compile_source("nan.fcl", NAN_REGION)
        .unwrap()
        .systems
        .remove(0);
    for size in [GridSize::Points(vec![9]), GridSize::MaxError(1e-3)] {
        let err = build(&system, &options(size)).unwrap_err();
        let TableBuildError::Unbounded { output, input } = &err else {
            panic!("{err:?}");
        };
        assert_eq!(output, "y");
        assert_eq!(input.len(), 1, "{input:?}");
        assert!(err.to_string().contains("cannot be bounded"), "{err}");
    }
}

#[test]
fn grids_above_the_size_limit_are_refused_before_allocating() {
    use super::grid::{MAX_TABLE_VALUES, check_size};
    // A million points per axis of two inputs: 10^12 values.
    let err = check_size(&[1_000_000, 1_000_000], 1, 4).expect_err("too big");
    assert!(err.to_string().contains("above the limit"), "{err}");
    // A count whose product overflows usize is refused, not wrapped.
    assert!(check_size(&[usize::MAX, 3], 2, 4).is_err());
    assert!(check_size(&[4_294_967_297], 1, 1).is_err());
    // At the limit it passes; one more value does not.
    assert!(check_size(&[MAX_TABLE_VALUES], 1, 1).is_ok());
    assert!(check_size(&[MAX_TABLE_VALUES + 1], 1, 1).is_err());
    assert!(check_size(&[257, 257], 3, 4).is_ok());
}
