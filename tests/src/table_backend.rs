//! The table backend's stated error bound, checked independently of the code that
//! measures it: other points (a different seed, and a lattice offset by a third of a cell,
//! which the builder's quarter-cell check grid never visits), the table read back from its
//! `.fclt` bytes, and fuzzylite's reference algorithm instead of the engine's fast path.

use fcl_codegen::table::{
    self, CompiledTable, GridKind, GridSize, TableBuildError, TableOptions, artifact, q15,
};
use fcl_compiler::lower::compile_source;
use fcl_compiler::render::render_plain;
use fcl_experiment::SourceLoader;
use fcl_experiment::program::{self, Program};
use fcl_experiment::run::run_all;
use fcl_runtime::control::ControllerSpec;
use fcl_runtime::evaluator::Evaluator;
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
    let mut want = [0.0; 3];
    let mut got = [0.0; 3];
    for x in [[-3.0, -3.0], [0.75, -1.5], [3.0, 3.0]] {
        // The nodes are `Engine::evaluate`'s (its cell plan sums a sampled centroid by
        // runs, a few ulps from the reference path), from a fresh engine each.
        Engine::new(paper()).evaluate(&x, &mut want);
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
    let mut tried = Vec::new();
    let err =
        table::build_observed(&paper(), &options, &mut |c| tried.push(c.clone())).unwrap_err();
    let TableBuildError::BoundNotMet {
        best_points,
        best_error,
        worst_output,
        worst_input,
        ..
    } = &err
    else {
        panic!("expected BoundNotMet, got {err:?}");
    };
    // The best is the smallest error among the grids tried (the error is not monotone
    // in the grid, so it need not be the largest grid).
    let best = tried
        .iter()
        .min_by(|a, b| a.max_abs.total_cmp(&b.max_abs))
        .expect("grids were tried");
    assert_eq!(
        (vec![*best_points], *best_error),
        (best.counts.clone(), best.max_abs)
    );
    assert!(tried.iter().any(|c| c.counts == vec![33]), "{tried:?}");
    let msg = err.to_string();
    assert!(
        msg.starts_with(&format!(
            "no table grid up to 33 points per input meets the error bound 1e-6; the best was \
             {best_points} points per input with a measured error of {best_error:e}, largest in \
             output `{worst_output}` at input {worst_input:?}"
        )),
        "{msg}"
    );
    assert!(["dKp", "dKi", "dKd"].contains(&worst_output.as_str()));
}

/// The figures of BENCHMARKS.md's "Lookup tables" section: grid size against measured
/// error and bytes, float and q15. Run with
/// `cargo test --release -p fcl-tests table_backend::grid_sizes -- --ignored --nocapture`.
#[test]
#[ignore = "prints the BENCHMARKS.md figures; about 10 s"]
fn grid_sizes_against_error_and_bytes() {
    let system = paper();
    println!(
        "| grid | nodes | .fclt bytes | f64 max abs error | per output (dKp, dKi, dKd) | worst at (e, ec) | q15 value bytes | q15 max abs error |"
    );
    println!("|---|---|---|---|---|---|---|---|");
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
        let b = &compiled.bound;
        println!(
            "| {kind:?} {} | {} | {} | {:.3e} | {:.2e}, {:.2e}, {:.2e} | ({:.3}, {:.3}) | {} | {:.3e} |",
            shape.join("×"),
            compiled.table.nodes(),
            compiled.table.byte_len(),
            b.max_abs,
            b.per_output[0],
            b.per_output[1],
            b.per_output[2],
            b.worst_input[0],
            b.worst_input[1],
            q.value_bytes(),
            q.bound.max_abs,
        );
    }
}

/// Reads IMPORTed files from models/.
struct ModelsLoader;

impl SourceLoader for ModelsLoader {
    fn load(&self, path: &str) -> std::io::Result<String> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
        std::fs::read_to_string(dir.join(path))
    }
}

/// models/paper2018.fcl with `setting` added to the fuzzy-PID controller.
fn paper2018_with(setting: &str) -> Result<Program, String> {
    let source = include_str!("../../models/paper2018.fcl").replacen(
        "  FUZZY_PID USING corner_gains;\n",
        &format!("  FUZZY_PID USING corner_gains;\n  {setting}\n"),
        1,
    );
    program::load("paper2018.fcl", &source, &ModelsLoader).map_err(|files| {
        files
            .iter()
            .map(|f| render_plain(&f.name, &f.source, &f.diagnostics))
            .collect()
    })
}

fn fuzzy_pid_evaluator(program: &mut Program) -> &mut dyn Evaluator {
    let c = &mut program.experiments[1].controllers[3];
    assert_eq!(c.name, "fuzzy_pid");
    let ControllerSpec::FuzzyPid(f) = &mut c.value else {
        panic!("fuzzy_pid is not a FUZZY_PID controller");
    };
    f.evaluator.as_mut()
}

#[test]
fn a_fuzzy_pid_controller_runs_on_a_table_and_stays_close_to_the_exact_one() {
    let mut exact = paper2018_with("EVALUATOR := EXACT;").unwrap();
    let mut tabled = paper2018_with("EVALUATOR := TABLE (GRID 65);").unwrap();
    let mut by_max_error = paper2018_with("EVALUATOR := TABLE (MAX_ERROR 0.2);").unwrap();
    let stated = compile(GridKind::Uniform, 65).bound.max_abs;
    let (mut a, mut b, mut c) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let mut rng = Pcg64Mcg::seed_from_u64(SEED);
    let mut largest: f64 = 0.0;
    for _ in 0..2000 {
        let x = [rng.random_range(-3.0..=3.0), rng.random_range(-3.0..=3.0)];
        fuzzy_pid_evaluator(&mut exact).evaluate(&x, &mut a);
        fuzzy_pid_evaluator(&mut tabled).evaluate(&x, &mut b);
        fuzzy_pid_evaluator(&mut by_max_error).evaluate(&x, &mut c);
        for o in 0..3 {
            largest = largest.max((a[o] - b[o]).abs());
            assert!((a[o] - c[o]).abs() <= 0.2, "{x:?}: {a:?} vs {c:?}");
        }
    }
    assert!(
        largest > 0.0 && largest <= stated,
        "{largest:e} vs {stated:e}"
    );
    // The sinusoidal Table 3 cells, both speeds: the comfort figures of the table-driven
    // controller against the interpreted one.
    let rms = |p: &Program| -> Vec<f64> {
        run_all(&p.experiments[1..2], None, &|_, _| {})
            .into_iter()
            .filter(|r| r.label.mode == "fuzzy_pid")
            .map(|r| r.outcome.expect("the run succeeds").0.vertical_accel_rms)
            .collect()
    };
    let (want, got) = (rms(&exact), rms(&tabled));
    println!("sinusoidal fuzzy-PID vertical RMS, exact {want:?}, table 65x65 {got:?}");
    for (w, g) in want.iter().zip(&got) {
        assert!((g - w).abs() <= 0.01 * w, "exact {w} vs table {g}");
    }
}

#[test]
fn bad_table_settings_are_reported_at_the_setting() {
    let mut rendered = String::new();
    for (setting, expected) in [
        (
            "EVALUATOR := TABLE (GRID 1);",
            "GRID must be 2 to 257 points",
        ),
        ("EVALUATOR := TABLE;", "TABLE needs one grid setting"),
        (
            "EVALUATOR := TABLE (MAX_ERROR 0);",
            "value must be positive",
        ),
        ("EVALUATOR := TABEL (GRID 9);", "unknown evaluator `TABEL`"),
        (
            "EVALUATOR := TABLE (MAX_ERROR 1e-3);",
            "no table grid up to 257 points per input meets the error bound 1e-3",
        ),
    ] {
        let Err(err) = paper2018_with(setting) else {
            panic!("{setting}: expected an error");
        };
        assert!(err.contains(expected), "{setting}: {err}");
        assert!(err.contains("paper2018.fcl:"), "{err}");
        rendered.push_str(&err);
    }
    insta::assert_snapshot!("table_backend_bad_settings", rendered);
}
