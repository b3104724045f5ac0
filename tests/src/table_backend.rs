//! The table backend's stated error bound, checked independently of the code that
//! measures it: other points (a different seed, and a lattice offset by a third of a cell,
//! which the builder's quarter-cell check grid never visits), the table read back from its
//! `.fclt` bytes, and fuzzylite's reference algorithm instead of the engine's fast path.

use fcl_compiler::backend::table::{
    self, CompiledTable, GridKind, GridSize, TableBuildError, TableOptions, artifact, q15,
};
use fcl_compiler::lower::fuzzy::compile_source;
use fcl_runtime::fuzzy::{Engine, FuzzySystem};
use fcl_runtime::table::Table;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

const PAPER: &str = include_str!("../../models/paper-fuzzy-pid.fcl");

/// Not the builder's default seed.
const SEED: u64 = 0xC0FFEE;

fn paper() -> FuzzySystem {
    compile_source("paper-fuzzy-pid.fcl", PAPER)
        .expect("the paper's model compiles")
        .systems
        .remove(0)
}

fn compile(kind: GridKind, n: usize) -> CompiledTable {
    let options = TableOptions {
        kind,
        size: GridSize::Points(vec![n]),
        ..TableOptions::default()
    };
    table::build(&paper(), &options).expect("a table")
}

/// The largest |table - engine| over `points`, by the reference inference path.
fn max_error(table: &Table, engine: &mut Engine, points: &[[f64; 2]]) -> f64 {
    let mut got = [0.0; 3];
    let mut want = [0.0; 3];
    let mut worst: f64 = 0.0;
    for x in points {
        table.evaluate(x, &mut got);
        engine.reset();
        engine.evaluate_reference(x, &mut want);
        for (g, w) in got.iter().zip(&want) {
            assert!(g.is_finite() && w.is_finite(), "{x:?}: {got:?} vs {want:?}");
            worst = worst.max((g - w).abs());
        }
    }
    worst
}

/// Seeded random points of the box, and every cell's points at a third and two thirds
/// of the way through it on each axis.
fn independent_points(table: &Table) -> Vec<[f64; 2]> {
    let mut rng = Pcg64Mcg::seed_from_u64(SEED);
    let mut points: Vec<[f64; 2]> = (0..20_000)
        .map(|_| [rng.random_range(-3.0..=3.0), rng.random_range(-3.0..=3.0)])
        .collect();
    let thirds = |k: usize| -> Vec<f64> {
        let p = table.axes()[k].points();
        p.windows(2)
            .flat_map(|w| [1.0, 2.0].map(|j| w[0] + (w[1] - w[0]) * j / 3.0))
            .collect()
    };
    for &e in &thirds(0) {
        for &ec in &thirds(1) {
            points.push([e, ec]);
        }
    }
    points
}

#[test]
fn the_stated_bound_holds_on_independent_points_and_is_not_inflated() {
    println!("independent check seed: {SEED}");
    for (kind, n) in [
        (GridKind::Uniform, 17),
        (GridKind::Uniform, 33),
        (GridKind::Breakpoints, 17),
    ] {
        let compiled = compile(kind, n);
        let stated = compiled.bound.max_abs;
        let header = artifact::header("paper-fuzzy-pid.fcl", PAPER, &compiled);
        assert!(
            header.contains(&format!("max abs error {stated:e}")),
            "{header}"
        );
        let table = Table::from_bytes(&artifact::table_bytes(&compiled)).expect("loads");
        let mut engine = Engine::new(paper());
        let found = max_error(&table, &mut engine, &independent_points(&table));
        println!("{kind:?} {n}: stated {stated:e}, independently found {found:e}");
        assert!(
            found <= stated,
            "{kind:?} {n}: found {found:e} > stated {stated:e}"
        );
        assert!(
            found >= 0.5 * stated,
            "{kind:?} {n}: stated {stated:e} but at most {found:e} found"
        );
    }
}

#[test]
fn the_table_reads_the_engine_at_its_nodes_and_saturates_outside_the_box() {
    let compiled = compile(GridKind::Uniform, 9);
    let mut engine = Engine::new(paper());
    let mut want = [0.0; 3];
    let mut got = [0.0; 3];
    for x in [[-3.0, -3.0], [0.75, -1.5], [3.0, 3.0]] {
        engine.evaluate_reference(&x, &mut want);
        compiled.table.evaluate(&x, &mut got);
        assert_eq!(got, want, "node {x:?}");
    }
    let mut edge = [0.0; 3];
    compiled.table.evaluate(&[3.0, -1.2], &mut edge);
    compiled.table.evaluate(&[40.0, -1.2], &mut got);
    assert_eq!(got, edge);
    compiled.table.evaluate(&[f64::NAN, 0.0], &mut got);
    assert!(got.iter().all(|v| v.is_nan()));
}

#[test]
fn an_impossible_bound_fails_clearly_and_names_the_best_grid() {
    let options = TableOptions {
        size: GridSize::MaxError(1e-6),
        max_points: 33,
        random_points: 1000,
        ..TableOptions::default()
    };
    let err = table::build(&paper(), &options).unwrap_err();
    let TableBuildError::BoundNotMet {
        best_points,
        best_error,
        ..
    } = &err
    else {
        panic!("expected BoundNotMet, got {err:?}");
    };
    assert_eq!(*best_points, 33);
    let msg = err.to_string();
    assert!(
        msg.starts_with("no table grid up to 33 points per input meets the error bound 1e-6; the best was 33 points per input with a measured error of "),
        "{msg}"
    );
    assert!(msg.ends_with(&format!("{best_error:e}")), "{msg}");
}

/// The figures of BENCHMARKS.md's "Lookup tables" section: grid size against measured
/// error and bytes, float and q15. Run with
/// `cargo test --release -p fcl-tests table_backend::grid_sizes -- --ignored --nocapture`.
#[test]
#[ignore = "prints the BENCHMARKS.md figures; about 10 s"]
fn grid_sizes_against_error_and_bytes() {
    let system = paper();
    println!(
        "| grid | nodes | .fclt bytes | f64 max abs error | q15 value bytes | q15 max abs error |"
    );
    println!("|---|---|---|---|---|---|");
    for (kind, n) in [
        (GridKind::Uniform, 17),
        (GridKind::Uniform, 33),
        (GridKind::Uniform, 65),
        (GridKind::Breakpoints, 17),
        (GridKind::Breakpoints, 33),
        (GridKind::Breakpoints, 65),
    ] {
        let compiled = compile(kind, n);
        let q = q15::quantise(&system, &compiled).expect("finite outputs");
        let shape: Vec<String> = compiled
            .table
            .axes()
            .iter()
            .map(|a| a.points().len().to_string())
            .collect();
        println!(
            "| {kind:?} {} | {} | {} | {:.3e} | {} | {:.3e} |",
            shape.join("×"),
            compiled.table.nodes(),
            compiled.table.byte_len(),
            compiled.bound.max_abs,
            q.value_bytes(),
            q.bound.max_abs,
        );
    }
}
