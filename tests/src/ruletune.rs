//! Tuning rule-table consequents: the coordinate descent on problems whose best table is
//! known, feasibility first, reproducibility and the evaluation budget, the VARY
//! diagnostics, the edit round trip and `fcl tune` on a rule table.

use std::sync::atomic::{AtomicUsize, Ordering};

use fcl_compiler::render::render_plain;
use fcl_experiment::SourceLoader;
use fcl_runtime::fuzzy::Engine;
use fcl_tune::problem::{Evaluation, EvaluationError, Objective};
use fcl_tune::ruletable::TableTune;
use fcl_tune::ruletable::search::{DiscreteProblem, SearchSettings, Stop, search};

/// Reads models/ (for the imported car and road).
struct Models;

impl SourceLoader for Models {
    fn load(&self, path: &str) -> std::io::Result<String> {
        std::fs::read_to_string(crate::shared::workspace_root().join("models").join(path))
    }
}

/// A fuzzy damper on a 3 × 3 rule table over five output terms, whose cells are written
/// deliberately wrong: in the true table the term in row i and column j (each -1, 0, 1) is
/// the (3 + i + j)-th of NB, NS, ZE, PS, PB; five cells are off, (N, N) and (N, P) by two
/// terms and (P, P) by four.
const MODEL: &str = r#"IMPORT "paper2018.fcl";

FUNCTION_BLOCK grid
VAR_INPUT
  e : REAL;
  ec : REAL;
END_VAR
VAR_OUTPUT
  u : REAL;
END_VAR
FUZZIFY e
  RANGE := (-1 .. 1);
  PARTITION := (N, Z, P);
END_FUZZIFY
FUZZIFY ec
  RANGE := (-1 .. 1);
  PARTITION := (N, Z, P);
END_FUZZIFY
DEFUZZIFY u
  RANGE := (-1 .. 1);
  PARTITION := (NB, NS, ZE, PS, PB);
  METHOD : COG;
  DEFAULT := 0;
END_DEFUZZIFY
RULEBLOCK rules
  AND : MIN;
  ACT : MIN;
  ACCU : MAX;
  RULETABLE u (e \ ec)
        N   Z   P
    N:  ZE  NB  PB;   (* true: NB NS ZE *)
    Z:  NS  PS  PS;   (* true: NS ZE PS *)
    P:  ZE  PS  NB;   (* true: ZE PS PB *)
  END_RULETABLE
  RULE 10 : IF e IS Z THEN u IS ZE WITH 0.1;
END_RULEBLOCK
END_FUNCTION_BLOCK

CONTROLLER grid_damper
  FUZZY USING grid;
  SCALE := (E 3 s/m, EC 0.03 s^2/m);
  OUTPUT_SCALE := 500 N;
  ERROR := SETPOINT_MINUS_MEASURED;
END_CONTROLLER

EXPERIMENT grid_runs
  VEHICLE := paper2018;
  ROADS := (white_noise);  SPEEDS := (20 m/s);
  CONTROLLERS := (passive, grid_damper);
  DURATION := 1 s;  DISCARD := 0.25 s;  STEP := 0.5 ms;  CONTROL_RATE := 1 kHz;  SEED := 2018;
END_EXPERIMENT

TUNE table
  EXPERIMENT := grid_runs;
  REFERENCE := passive;
  VARY grid.u.TABLE;
  MINIMIZE RMS(vertical) / PASSIVE;
  SUBJECT_TO RATIO(tyre_load) <= 2 * PASSIVE;
  EVALUATIONS := 5;  SEARCH_SEED := 3;
END_TUNE
"#;

/// The true table, row by row, as indices into (NB, NS, ZE, PS, PB).
const TRUE_TABLE: [usize; 9] = [0, 1, 2, 1, 2, 3, 2, 3, 4];

fn edited(text: &str, edits: &[(&str, &str)]) -> String {
    let mut out = text.to_string();
    for (from, to) in edits {
        assert!(out.contains(from), "no {from:?} in the model");
        out = out.replacen(from, to, 1);
    }
    out
}

fn rendered(files: &[fcl_experiment::program::FileDiagnostics]) -> String {
    files
        .iter()
        .map(|f| render_plain(&f.name, &f.source, &f.diagnostics))
        .collect()
}

/// The rule-table search of `source`'s TUNE block.
fn table_of(source: &str) -> TableTune {
    let (_, tunes) =
        fcl_tune::load("grid.fcl", source, &Models).unwrap_or_else(|f| panic!("{}", rendered(&f)));
    tunes[0].rule_table.clone().expect("a rule-table tune")
}

/// The grid's squared error against the true table at the 3 × 3 peaks of the input terms,
/// where exactly one table rule fires fully (and rule 10 a little in the middle row): a
/// problem whose best table is the true one, evaluated on the engine directly.
struct Fit {
    table: TableTune,
    target: Vec<f64>,
    calls: AtomicUsize,
}

impl Fit {
    fn new() -> Self {
        let table = table_of(MODEL);
        let target = outputs(&table, &TRUE_TABLE).expect("the true table lowers");
        Fit {
            table,
            target,
            calls: AtomicUsize::new(0),
        }
    }
}

/// The grid's output at the input peaks (-1, 0, 1)² with the table `choice`.
fn outputs(table: &TableTune, choice: &[usize]) -> Result<Vec<f64>, EvaluationError> {
    let mut engine = Engine::try_new(table.edit.system(choice)?)?;
    let mut out = Vec::new();
    for e in [-1.0, 0.0, 1.0] {
        for ec in [-1.0, 0.0, 1.0] {
            let mut u = [0.0];
            engine.evaluate(&[e, ec], &mut u);
            out.push(u[0]);
        }
    }
    Ok(out)
}

impl DiscreteProblem for Fit {
    fn choices(&self) -> Vec<usize> {
        self.table
            .edit
            .cells
            .iter()
            .map(|c| c.choices.len())
            .collect()
    }

    fn start(&self) -> Vec<usize> {
        self.table.edit.start()
    }

    fn evaluate_many(&self, candidates: &[Vec<usize>]) -> Vec<Result<Evaluation, EvaluationError>> {
        candidates
            .iter()
            .map(|c| {
                self.calls.fetch_add(1, Ordering::SeqCst);
                let u = outputs(&self.table, c)?;
                let error: f64 = u
                    .iter()
                    .zip(&self.target)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum();
                Ok(Evaluation {
                    objective: Objective::Sum(error),
                    constraints: Vec::new(),
                })
            })
            .collect()
    }
}

fn settings(evaluations: usize, seed: u64) -> SearchSettings {
    SearchSettings {
        evaluations,
        seed,
        constraint_tolerance: 1e-4,
    }
}

#[test]
fn coordinate_descent_recovers_the_true_table_of_a_fuzzy_system() {
    let fit = Fit::new();
    assert_eq!(fit.table.edit.cells.len(), 9, "every cell of the table");
    assert_eq!(
        fit.table.edit.cells[1].path, "grid.u.CELL(N, Z)",
        "row-major paths"
    );
    let start = fit.table.edit.start();
    assert_ne!(start, TRUE_TABLE);
    let out = search(&fit, &settings(200, 1), &mut |_| {}).unwrap();
    assert_eq!(out.best, TRUE_TABLE, "{:?}", out.history);
    assert!(out.evaluation.objective.value() < 1e-20);
    assert!(out.start.objective.value() > 0.1);
    assert_eq!(out.stop, Stop::LocalOptimum);
    // Two of the wrong cells are two terms off: reached by continuing in the direction
    // that improved, within the sweep.
    assert!(
        out.history
            .iter()
            .any(|s| s.accepted && s.cell == 8 && s.choice == 4)
    );
}

#[test]
fn the_search_is_reproducible_and_the_seed_orders_the_cells() {
    let fit = Fit::new();
    let a = search(&fit, &settings(200, 5), &mut |_| {}).unwrap();
    let b = search(&fit, &settings(200, 5), &mut |_| {}).unwrap();
    assert_eq!(a.best, b.best);
    assert_eq!(a.history, b.history);
    let c = search(&fit, &settings(200, 6), &mut |_| {}).unwrap();
    let order = |o: &fcl_tune::ruletable::search::SearchOutcome| {
        o.history.iter().map(|s| s.cell).collect::<Vec<_>>()
    };
    assert_ne!(order(&a), order(&c), "another seed, another order");
    assert_eq!(c.best, TRUE_TABLE, "the same optimum either way");
}

#[test]
fn the_evaluation_budget_is_never_exceeded() {
    for budget in [1, 2, 7, 12] {
        let fit = Fit::new();
        let out = search(&fit, &settings(budget, 1), &mut |p| {
            assert!(p.evaluations <= budget)
        })
        .unwrap();
        assert_eq!(out.stop, Stop::Budget, "budget {budget}");
        assert!(out.evaluations <= budget);
        assert_eq!(fit.calls.load(Ordering::SeqCst), out.evaluations);
        assert_eq!(out.history.len() + 1, out.evaluations);
    }
}

/// `Σ (x_i − 4)²` over four cells of seven choices, with `x_0 ≤ 2`: the constrained best
/// is (2, 4, 4, 4).
struct Separable {
    start: Vec<usize>,
}

impl DiscreteProblem for Separable {
    fn choices(&self) -> Vec<usize> {
        vec![7; 4]
    }

    fn start(&self) -> Vec<usize> {
        self.start.clone()
    }

    fn evaluate_many(&self, candidates: &[Vec<usize>]) -> Vec<Result<Evaluation, EvaluationError>> {
        candidates
            .iter()
            .map(|x| {
                Ok(Evaluation {
                    objective: Objective::Sum(x.iter().map(|&v| (v as f64 - 4.0).powi(2)).sum()),
                    constraints: vec![(x[0] as f64 - 2.0) / 10.0],
                })
            })
            .collect()
    }
}

#[test]
fn feasibility_comes_first_then_the_objective() {
    // From a feasible start the constraint stops x_0 at 2; from an infeasible one the
    // search first walks back into the feasible set, whatever the objective says.
    for start in [vec![0, 0, 6, 1], vec![6, 4, 4, 4]] {
        let out = search(&Separable { start }, &settings(500, 2), &mut |_| {}).unwrap();
        assert_eq!(out.best, vec![2, 4, 4, 4]);
        assert_eq!(out.evaluation.max_violation(), 0.0);
    }
}

#[test]
fn each_rule_table_vary_diagnostic_renders() {
    let vary = "VARY grid.u.TABLE;";
    let one = |to: &'static str| vec![(vary, to)];
    let cases: Vec<(&str, Vec<(&str, &str)>)> = vec![
        ("unknown-block", one("VARY gird.u.TABLE;")),
        ("unknown-output", one("VARY grid.ux.TABLE;")),
        ("input-is-not-an-output", one("VARY grid.e.TABLE;")),
        ("unknown-row", one("VARY grid.u.CELL (ZZ, N);")),
        ("unknown-column", one("VARY grid.u.CELL (N, PP);")),
        (
            "dash-cell",
            vec![
                ("    N:  ZE  NB  PB;", "    N:  ZE  -  PB;"),
                (vary, "VARY grid.u.CELL (N, Z);"),
            ],
        ),
        ("cell-arguments", one("VARY grid.u.CELL;")),
        ("unknown-choice", one("VARY grid.u.TABLE IN (NB, NX, ZE);")),
        ("one-choice", one("VARY grid.u.CELL (Z, Z) IN (PS);")),
        (
            "repeated-choice",
            one("VARY grid.u.CELL (Z, Z) IN (PS, ZE, PS);"),
        ),
        (
            "start-not-a-choice",
            one("VARY grid.u.CELL (N, Z) IN (NS, ZE);"),
        ),
        (
            "varied-twice",
            one("VARY grid.u.TABLE;\n  VARY grid.u.CELL (Z, N) IN (NB, NS);"),
        ),
        (
            "mixed-with-numbers",
            one("VARY grid.u.TABLE;\n  VARY grid_damper.OUTPUT_SCALE IN (100 N .. 900 N);"),
        ),
        ("budget", vec![("EVALUATIONS := 5;", "EVALUATIONS := 0;")]),
        (
            "search-keys-without-table",
            one("VARY grid_damper.OUTPUT_SCALE IN (100 N .. 900 N);"),
        ),
    ];
    for (class, edits) in &cases {
        let source = edited(MODEL, edits);
        let files = match fcl_tune::load("grid.fcl", &source, &Models) {
            Ok(_) => panic!("{class}: no error"),
            Err(f) => f,
        };
        let text = rendered(&files);
        assert!(text.contains("error["), "{class}:\n{text}");
        insta::assert_snapshot!(format!("ruletune_{class}"), text);
    }
}

#[test]
fn the_tuned_file_keeps_every_byte_but_the_tuned_cells() {
    let table = table_of(MODEL);
    let choice: Vec<usize> = TRUE_TABLE.to_vec();
    let tuned = fcl_tune::ruletable::edit::tuned_source(MODEL, &table.edit.cells, &choice).unwrap();
    assert!(
        tuned.contains("    N:  NB  NS  ZE;   (* true: NB NS ZE *)"),
        "{tuned}"
    );
    assert!(
        tuned.contains("    P:  ZE  PS  PB;   (* true: ZE PS PB *)"),
        "{tuned}"
    );
    // Loaded again, the cells stand at the same spans (every term has two letters) and
    // start at the tuned terms; outside them the text is the source's, byte for byte.
    let again = table_of(&tuned);
    assert_eq!(again.edit.start(), choice);
    let mut at = 0;
    for c in &table.edit.cells {
        assert_eq!(tuned[at..c.span.start], MODEL[at..c.span.start]);
        at = c.span.end;
    }
    assert_eq!(tuned[at..], MODEL[at..]);
    // A term of another length moves the rest of the line but nothing else.
    let mut cells = table.edit.cells.clone();
    let first = cells[0].start;
    cells[0].choices[first] = "ZERO".into();
    let longer =
        fcl_tune::ruletable::edit::tuned_source(MODEL, &cells, &table.edit.start()).unwrap();
    assert!(
        longer.contains("    N:  ZERO  NB  PB;   (* true"),
        "{longer}"
    );
    assert_eq!(longer.len(), MODEL.len() + 2);
}

#[test]
fn fcl_tune_searches_a_rule_table_within_its_budget_and_writes_only_the_cells() {
    let dir = tempfile::tempdir().unwrap();
    for imported in ["paper2018.fcl", "paper-fuzzy-pid.fcl", "paper-fuzzy.fcl"] {
        std::fs::write(dir.path().join(imported), Models.load(imported).unwrap()).unwrap();
    }
    std::fs::write(dir.path().join("grid.fcl"), MODEL).unwrap();
    let run = |seed: &str, out: &str| {
        crate::cli::fcl(
            dir.path(),
            &[
                "tune",
                "grid.fcl",
                "-o",
                out,
                "--report",
                "report.json",
                "--search-seed",
                seed,
            ],
        )
    };
    let out = run("3", "tuned.fcl");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        matches!(out.status.code(), Some(0 | 2)),
        "{stdout}\n{stderr}"
    );
    assert!(stderr.contains("search seed 3"), "{stderr}");
    assert!(
        stdout.contains("evaluation budget spent after 5 evaluations"),
        "{stdout}"
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("report.json")).unwrap()).unwrap();
    assert_eq!(report["evaluations"], 5);
    assert_eq!(report["search_seed"], 3);
    assert_eq!(report["history"].as_array().unwrap().len(), 4);
    let (start, end) = (
        report["objective"]["start"].as_f64().unwrap(),
        report["objective"]["end"].as_f64().unwrap(),
    );
    assert!(end <= start, "{end} against {start}");
    // The written file is the model with the changed cells' terms, which load again as
    // the report's end table; `fcl check` accepts it.
    let tuned = std::fs::read_to_string(dir.path().join("tuned.fcl")).unwrap();
    let again = table_of(&tuned);
    let ends: Vec<String> = report["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["end"].as_str().unwrap().to_string())
        .collect();
    let written: Vec<String> = again
        .edit
        .cells
        .iter()
        .map(|c| c.choices[c.start].clone())
        .collect();
    assert_eq!(written, ends);
    let check = crate::cli::fcl(dir.path(), &["check", "tuned.fcl"]);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    assert!(dir.path().join("tuned-objective.svg").exists());
}
