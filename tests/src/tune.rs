//! The tuner: the SQP solver on analytic problems with known optima, PID Kp against the
//! Lyapunov analysis, the paper's fuzzy-PID re-simulated after tuning, and `fcl tune`.

use fcl_compiler::render::render_plain;
use fcl_experiment::{Cell, SourceLoader};
use fcl_runtime::analysis::stationary_rms;
use fcl_runtime::control::{ControllerSpec, PidGains};
use fcl_tune::experiment::ExperimentProblem;
use fcl_tune::problem::{Evaluation, EvaluationError, Objective, Parameter, Problem, Residual};
use fcl_tune::sqp::{Settings, Stop, solve};

/// `(x − 2)² + (y − 1)²` subject to `x² + y² ≤ 2`, `0 ≤ x ≤ 1.2`, `0 ≤ y ≤ 2`. The
/// unconstrained minimum (2, 1) is outside the disc; the optimum is at the corner of the
/// circle and the bound `x = 1.2`: `(1.2, √0.56)`, with the circle's multiplier
/// 0.504/1.496 > 0 and the bound's 1.6 − 2.4 · 0.337 > 0 (both active).
struct Circle {
    params: Vec<Parameter>,
    least_squares: bool,
}

impl Circle {
    fn new(least_squares: bool) -> Self {
        let p = |name: &str, upper: f64, start: f64| Parameter {
            name: name.into(),
            lower: 0.0,
            upper,
            start,
        };
        Circle {
            params: vec![p("x", 1.2, 0.1), p("y", 2.0, 1.9)],
            least_squares,
        }
    }
}

impl Problem for Circle {
    fn parameters(&self) -> &[Parameter] {
        &self.params
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, EvaluationError> {
        let (a, b) = (x[0] - 2.0, x[1] - 1.0);
        let objective = if self.least_squares {
            // ½ Σ r² with r = √2 (x − 2), √2 (y − 1): the same function.
            let r = |v: f64| Residual {
                value: std::f64::consts::SQRT_2 * v,
                one_sided: false,
            };
            Objective::LeastSquares(vec![r(a), r(b)])
        } else {
            Objective::Sum(a * a + b * b)
        };
        Ok(Evaluation {
            objective,
            constraints: vec![(x[0] * x[0] + x[1] * x[1]) / 2.0 - 1.0],
        })
    }
}

#[test]
fn sqp_finds_the_constrained_optimum_of_an_analytic_function() {
    let optimum = [1.2, 0.56f64.sqrt()];
    for least_squares in [false, true] {
        let problem = Circle::new(least_squares);
        let mut seen = 0;
        let outcome = solve(&problem, &Settings::default(), &mut |_| seen += 1).unwrap();
        // Tolerance: forward differences with h = 0.01 (scaled) on a quadratic give a
        // gradient error of h/2 times the curvature; the solution is pinned by the two
        // active sets, so it is far more accurate than that.
        for (got, want) in outcome.x.iter().zip(optimum) {
            assert!(
                (got - want).abs() < 1e-3,
                "least squares {least_squares}: {:?} after {:?}",
                outcome.x,
                outcome.stop
            );
        }
        assert!(outcome.evaluation.max_violation() < 1e-4);
        assert!(outcome.feasible(1e-4));
        assert_ne!(outcome.stop, Stop::MaxIterations);
        assert_eq!(seen, outcome.history.len());
        assert!(outcome.multipliers[0] > 0.0, "the circle binds");
    }
}

/// A one-sided target that cannot be met under a constraint: minimise `max(0, x − 0)`²
/// style residual `x ≥ 3` wanted (`3 − x ≤ 0`) while `x ≤ 1` is a constraint.
struct Unreachable {
    params: Vec<Parameter>,
}

impl Problem for Unreachable {
    fn parameters(&self) -> &[Parameter] {
        &self.params
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, EvaluationError> {
        Ok(Evaluation {
            objective: Objective::LeastSquares(vec![Residual {
                value: 3.0 / x[0].max(1e-9) - 1.0,
                one_sided: true,
            }]),
            constraints: vec![x[0] - 1.0],
        })
    }
}

#[test]
fn sqp_reports_an_unreachable_target_as_infeasible_with_the_best_compromise() {
    let problem = Unreachable {
        params: vec![Parameter {
            name: "x".into(),
            lower: 0.1,
            upper: 5.0,
            start: 0.5,
        }],
    };
    let outcome = solve(&problem, &Settings::default(), &mut |_| {}).unwrap();
    assert!(!outcome.feasible(1e-4));
    // The compromise sits on the constraint x = 1, where the target misses by 3/1 − 1.
    assert!((outcome.x[0] - 1.0).abs() < 1e-3, "{:?}", outcome.x);
}

#[test]
fn sqp_is_deterministic() {
    let a = solve(&Circle::new(false), &Settings::default(), &mut |_| {}).unwrap();
    let b = solve(&Circle::new(false), &Settings::default(), &mut |_| {}).unwrap();
    // Debug output compares NaN (the start's step ratio) as text.
    assert_eq!(format!("{:?}", a.history), format!("{:?}", b.history));
}

/// `(x − 2)²` on [0, 2], whose evaluation fails above x = 1.5 (as a trial point with
/// varied function-block numbers out of order does).
struct FailsAbove {
    params: Vec<Parameter>,
}

impl Problem for FailsAbove {
    fn parameters(&self) -> &[Parameter] {
        &self.params
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, EvaluationError> {
        if x[0] > 1.5 {
            return Err(format!("x = {} is above 1.5", x[0]).into());
        }
        Ok(Evaluation {
            objective: Objective::Sum((x[0] - 2.0).powi(2)),
            constraints: Vec::new(),
        })
    }
}

#[test]
fn sqp_rejects_a_trial_that_cannot_be_evaluated_and_records_why() {
    let problem = FailsAbove {
        params: vec![Parameter {
            name: "x".into(),
            lower: 0.0,
            upper: 2.0,
            start: 0.1,
        }],
    };
    let outcome = solve(&problem, &Settings::default(), &mut |_| {}).unwrap();
    let failed: Vec<_> = outcome
        .history
        .iter()
        .filter(|i| i.failure.is_some())
        .collect();
    assert!(!failed.is_empty(), "{:?}", outcome.history);
    for i in &failed {
        assert!(!i.accepted);
        assert!(i.failure.as_ref().unwrap().contains("is above 1.5"));
    }
    // The best point stays where the problem can be evaluated, near its edge.
    assert!(outcome.x[0] <= 1.5 && outcome.x[0] > 1.2, "{:?}", outcome.x);
}

/// Reads sources from the workspace's models/ folder.
pub(crate) struct Models;

impl SourceLoader for Models {
    fn load(&self, path: &str) -> std::io::Result<String> {
        std::fs::read_to_string(crate::shared::workspace_root().join("models").join(path))
    }
}

fn model_text() -> String {
    Models
        .load("paper2018-tune.fcl")
        .expect("models/paper2018-tune.fcl")
}

/// `text` with each `(from, to)` replaced once (each `from` must occur).
pub(crate) fn edited(text: &str, edits: &[(&str, &str)]) -> String {
    let mut out = text.to_string();
    for (from, to) in edits {
        assert!(out.contains(from), "no {from:?} in the model");
        out = out.replacen(from, to, 1);
    }
    out
}

/// The paper's car with a PID whose KP is tuned: minimise the vertical RMS with every
/// corner's deflection RMS at most 1.1 × passive. Runs are long (PID runs are cheap) so the
/// sampled optimum is close to the stationary one.
fn pid_source(duration: &str) -> String {
    edited(
        &model_text(),
        &[
            (
                "CONTROLLER tuned_fuzzy_pid",
                "CONTROLLER pid_kp\n  PID;\n  KP := 500 N*s/m;  KI := 0 N/m;  KD := 0 kg;\nEND_CONTROLLER\n\nCONTROLLER tuned_fuzzy_pid",
            ),
            (
                "CONTROLLERS := (passive, tuned_fuzzy_pid);",
                "CONTROLLERS := (passive, pid_kp);",
            ),
            ("DURATION := 30 s;", duration),
            (
                "  VARY tuned_fuzzy_pid.KP IN (0 N*s/m .. 8000 N*s/m);
  VARY tuned_fuzzy_pid.ALPHA.P IN (0 N*s/m .. 3000 N*s/m);
  VARY tuned_fuzzy_pid.ALPHA.D IN (0 kg .. 30 kg);
  VARY tuned_fuzzy_pid.SCALE.E IN (1 s/m .. 30 s/m);
  VARY tuned_fuzzy_pid.SCALE.EC IN (0.1 s^2/m .. 3 s^2/m);",
                "  VARY pid_kp.KP IN (0 N*s/m .. 10000 N*s/m);",
            ),
            ("  RATIO(tyre_load) <= 1.1 * PASSIVE;\n", ""),
            ("DIFFERENCES := FORWARD;", "DIFFERENCES := CENTRAL;"),
        ],
    )
}

#[test]
fn pid_kp_matches_the_lyapunov_optimum() {
    // One seed, 600 s (595 s measured): the sampled RMS ratios are then within about 1 %
    // of the stationary ones.
    // 20 m/s only, where the constraint binds hardest. The optimum is pinned by the active
    // constraint's value, not its gradient, so forward differences do.
    let source = edited(
        &pid_source("DURATION := 600 s;"),
        &[
            ("SEEDS := (2018, 2019);", "SEEDS := (2018);"),
            ("SPEEDS := (20 m/s, 30 m/s);", "SPEEDS := (20 m/s);"),
            ("DIFFERENCES := CENTRAL;", "DIFFERENCES := FORWARD;"),
        ],
    );
    let (program, tunes) =
        fcl_tune::load("pid.fcl", &source, &Models).unwrap_or_else(|f| panic!("{}", rendered(&f)));
    let spec = &tunes[0];
    // The analytic optimum: the vertical RMS falls with KP over the range (checked below),
    // so the optimum is where the largest corner deflection RMS reaches 1.1 × passive.
    // At each speed, the vertical RMS falls with KP (checked), so the optimum is where the
    // largest corner deflection RMS reaches 1.1 × passive; the tuner must respect the
    // constraint at both speeds, so its optimum is the smaller of the two.
    let e = &program.experiments[0];
    let analytic = (0..e.speeds.len())
        .map(|speed| {
            let cell = |controller| Cell {
                road: 0,
                speed,
                controller,
            };
            let passive = stationary_rms(&e.scenario(cell(0))).unwrap();
            let at = |kp: f64| {
                let mut s = e.scenario(cell(1));
                s.controller = ControllerSpec::Pid(PidGains {
                    kp,
                    ki: 0.0,
                    kd: 0.0,
                });
                stationary_rms(&s).unwrap()
            };
            let ratio = |kp: f64| {
                let r = at(kp);
                (0..4)
                    .map(|i| r.deflection[i] / passive.deflection[i])
                    .fold(0.0, f64::max)
            };
            assert!(at(2000.0).vertical_accel < at(1000.0).vertical_accel);
            let (mut lo, mut hi) = (0.0, 10000.0);
            assert!(ratio(lo) < 1.1 && ratio(hi) > 1.1);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if ratio(mid) > 1.1 { hi = mid } else { lo = mid }
            }
            0.5 * (lo + hi)
        })
        .fold(f64::INFINITY, f64::min);
    let problem = ExperimentProblem::new(spec).unwrap();
    let outcome = solve(&problem, &spec.settings, &mut |_| {}).unwrap();
    // Tolerance 5 %: the sampled deflection ratio differs from the stationary one by the
    // sampling error of one 595 s run, which moves the KP where it binds by a few per
    // cent (2.2 % when this test was written: 1816 against 1776 N*s/m).
    assert!(
        (outcome.x[0] - analytic).abs() < 0.05 * analytic,
        "tuned KP {} after {:?}, analytic {analytic}",
        outcome.x[0],
        outcome.stop
    );
}

pub(crate) fn rendered(files: &[fcl_experiment::program::FileDiagnostics]) -> String {
    files
        .iter()
        .map(|f| render_plain(&f.name, &f.source, &f.diagnostics))
        .collect()
}

/// A short copy of models/paper2018-tune.fcl (10 s runs, KP and ALPHA.P only, 6 iterations) and the
/// files it imports, in a fresh directory.
pub(crate) fn short_model(dir: &std::path::Path, edits: &[(&str, &str)]) -> std::path::PathBuf {
    for imported in ["paper2018.fcl", "paper-fuzzy-pid.fcl", "paper-fuzzy.fcl"] {
        std::fs::write(dir.join(imported), Models.load(imported).unwrap()).unwrap();
    }
    let mut all = vec![
        (
            "DURATION := 30 s;  DISCARD := 5 s;",
            "DURATION := 10 s;  DISCARD := 2 s;",
        ),
        ("  VARY tuned_fuzzy_pid.ALPHA.D IN (0 kg .. 30 kg);\n", ""),
        ("  VARY tuned_fuzzy_pid.SCALE.E IN (1 s/m .. 30 s/m);\n", ""),
        (
            "  VARY tuned_fuzzy_pid.SCALE.EC IN (0.1 s^2/m .. 3 s^2/m);\n",
            "",
        ),
        ("MAX_ITERATIONS := 12;", "MAX_ITERATIONS := 6;"),
    ];
    all.extend_from_slice(edits);
    let path = dir.join("short.fcl");
    std::fs::write(&path, edited(&model_text(), &all)).unwrap();
    path
}

/// `fcl simulate FILE --format json` as (mode, speed) → metrics.
fn simulated(dir: &std::path::Path, file: &str) -> Vec<(String, f64, serde_json::Value)> {
    let out = crate::cli::fcl(dir, &["simulate", file, "--format", "json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cells: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    cells
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["mode"].as_str().unwrap().to_string(),
                c["speed"].as_f64().unwrap(),
                c["metrics"].clone(),
            )
        })
        .collect()
}

#[test]
fn tuned_fuzzy_pid_beats_its_start_when_resimulated() {
    let dir = tempfile::tempdir().unwrap();
    short_model(dir.path(), &[]);
    let original = std::fs::read_to_string(dir.path().join("short.fcl")).unwrap();
    let out = crate::cli::fcl(
        dir.path(),
        &[
            "tune",
            "short.fcl",
            "-o",
            "tuned.fcl",
            "--report",
            "report.json",
        ],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("short.fcl")).unwrap(),
        original
    );
    assert!(dir.path().join("tuned-objective.svg").is_file());
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("report.json")).unwrap()).unwrap();
    assert_eq!(report["feasible"], true);
    // The comments of the source survive in the tuned file.
    let tuned = std::fs::read_to_string(dir.path().join("tuned.fcl")).unwrap();
    assert!(tuned.contains("(* Tuning the paper's fuzzy-PID"));
    // Re-simulate both files the way `fcl simulate` does (seed 2018 is one of the tuner's).
    let before = simulated(dir.path(), "short.fcl");
    let after = simulated(dir.path(), "tuned.fcl");
    for speed in [20.0, 30.0] {
        let pick = |cells: &[(String, f64, serde_json::Value)], mode: &str| {
            cells
                .iter()
                .find(|(m, s, _)| m == mode && *s == speed)
                .map(|(_, _, v)| v.clone())
                .unwrap()
        };
        let (start, end, passive) = (
            pick(&before, "tuned_fuzzy_pid"),
            pick(&after, "tuned_fuzzy_pid"),
            pick(&after, "passive"),
        );
        let v = |m: &serde_json::Value, k: &str| m[k].as_f64().unwrap();
        assert!(
            v(&end, "vertical") < v(&start, "vertical"),
            "{speed} m/s: tuned {} against start {}",
            v(&end, "vertical"),
            v(&start, "vertical")
        );
        for corner in 1..=4 {
            for key in ["deflection_rms", "tyre_load_ratio"] {
                let k = format!("{key}_{corner}");
                // 1e-3 over the limit: the tuner's constraint tolerance (1e-4) plus the
                // six-digit rounding of the values written to the file.
                assert!(
                    v(&end, &k) <= 1.1 * v(&passive, &k) * (1.0 + 1e-3),
                    "{speed} m/s {k}: {} against passive {}",
                    v(&end, &k),
                    v(&passive, &k)
                );
            }
        }
    }
}

#[test]
fn an_infeasible_target_exits_with_2_and_names_the_compromise() {
    let dir = tempfile::tempdir().unwrap();
    // Cheap on purpose (one 4 s scenario, about 8 evaluations): infeasibility and the
    // binding deflection limit show on a single run as on many.
    short_model(
        dir.path(),
        &[
            (
                "DURATION := 10 s;  DISCARD := 2 s;",
                "DURATION := 4 s;  DISCARD := 1 s;",
            ),
            ("SPEEDS := (20 m/s, 30 m/s);", "SPEEDS := (20 m/s);"),
            ("SEEDS := (2018, 2019);", "SEEDS := (2018);"),
            (
                "MINIMIZE RMS(vertical) / PASSIVE;",
                "TARGET RMS(vertical) <= 0.2 * PASSIVE;",
            ),
            ("MAX_ITERATIONS := 6;", "MAX_ITERATIONS := 5;"),
            (
                "  VARY tuned_fuzzy_pid.ALPHA.P IN (0 N*s/m .. 3000 N*s/m);\n",
                "",
            ),
        ],
    );
    let out = crate::cli::fcl(dir.path(), &["tune", "short.fcl", "-o", "tuned.fcl"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stdout}\n{stderr}");
    assert!(stderr.contains("infeasible"), "{stderr}");
    assert!(stdout.contains("best compromise"), "{stdout}");
    assert!(
        stdout.contains("binding"),
        "the deflection limit binds: {stdout}"
    );
}

#[test]
fn each_tune_diagnostic_renders() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "tune-parameter",
            "VARY tuned_fuzzy_pid.ALPHA.P IN",
            "VARY tuned_fuzzy_pid.ALPHA.Q IN",
        ),
        (
            "tune-metric",
            "MINIMIZE RMS(vertical)",
            "MINIMIZE RMS(vertcal)",
        ),
        (
            "tune-bound",
            "RMS(deflection) <= 1.1",
            "RMS(deflection) >= 1.1",
        ),
        (
            "tune-reference",
            "REFERENCE := passive;",
            "REFERENCE := tuned_fuzzy_pid;",
        ),
        (
            "unresolved-name",
            "EXPERIMENT := tune_runs;",
            "EXPERIMENT := tune_run;",
        ),
        (
            "conflicting-keys",
            "MINIMIZE RMS(vertical) / PASSIVE;",
            "MINIMIZE RMS(vertical) / PASSIVE;\n  TARGET RMS(pitch) <= 0.5 * PASSIVE;",
        ),
        (
            "out-of-range",
            "VARY tuned_fuzzy_pid.KP IN (0 N*s/m .. 8000 N*s/m);",
            "VARY tuned_fuzzy_pid.KP FROM 9000 N*s/m IN (0 N*s/m .. 8000 N*s/m);",
        ),
        (
            "wrong-unit",
            "VARY tuned_fuzzy_pid.ALPHA.D IN (0 kg .. 30 kg);",
            "VARY tuned_fuzzy_pid.ALPHA.D IN (0 N .. 30 kg);",
        ),
        (
            "missing-key",
            "MINIMIZE RMS(vertical) / PASSIVE;",
            "TARGET RMS(vertical) <= PASSIVE - 0.8 * (PASSIVE - LQ);",
        ),
        (
            "division-by-zero",
            "MINIMIZE RMS(vertical) / PASSIVE;",
            "MINIMIZE RMS(vertical) / 0;",
        ),
        (
            "lq-metric",
            "RMS(deflection) <= 1.1 * PASSIVE;",
            "RMS(deflection) <= LQ;",
        ),
    ];
    for (class, from, to) in cases {
        let source = edited(&model_text(), &[(from, to)]);
        let files = match fcl_tune::load("paper2018-tune.fcl", &source, &Models) {
            Ok(_) => panic!("{class}: no error"),
            Err(f) => f,
        };
        let text = rendered(&files);
        let code = if *class == "lq-metric" {
            "tune-bound"
        } else {
            class
        };
        assert!(text.contains(&format!("[{code}]")), "{class}:\n{text}");
        insta::assert_snapshot!(format!("tune_{class}"), text);
    }
}

#[test]
fn lq_fraction_targets_resolve_against_the_lq_optimum() {
    let source = edited(
        &model_text(),
        &[
            (
                "MINIMIZE RMS(vertical) / PASSIVE;",
                "TARGET RMS(vertical) <= PASSIVE - 0.5 * (PASSIVE - LQ);\n  LQ_FORCE_RMS := 500 N;",
            ),
            (
                "DURATION := 30 s;  DISCARD := 5 s;",
                "DURATION := 3 s;  DISCARD := 1 s;",
            ),
        ],
    );
    let (_, tunes) =
        fcl_tune::load("t.fcl", &source, &Models).unwrap_or_else(|f| panic!("{}", rendered(&f)));
    let spec = &tunes[0];
    let problem = ExperimentProblem::new(spec).unwrap();
    let e = &spec.experiment;
    let fcl_runtime::road::RoadSpec::Random(road) = &e.roads[0].value else {
        panic!("white noise is random")
    };
    let start: Vec<f64> = spec.parameters.iter().map(|p| p.start).collect();
    let metrics = problem.metrics(&start).unwrap();
    let eval = problem.evaluation(&metrics).unwrap();
    let Objective::LeastSquares(r) = &eval.objective else {
        panic!("targets are least squares")
    };
    // Residual k is RMS / (passive − ½ (passive − lq)) − 1, the passive value simulated
    // and lq from lq::equal_constraints at the scenario's speed.
    for (k, residual) in r.iter().enumerate() {
        let speed = problem.scenarios()[k].speed;
        let lq = fcl_lq::equal_constraints(&e.vehicle.value, road, speed, 500.0)
            .unwrap()
            .optimum
            .vertical();
        let passive = problem.reference().unwrap()[k].vertical_accel_rms;
        let want = metrics[k].vertical_accel_rms / (passive - 0.5 * (passive - lq)) - 1.0;
        assert!(
            (residual.value - want).abs() < 1e-12,
            "{} against {want}",
            residual.value
        );
        assert!(lq < passive);
    }
}

#[test]
fn experiment_tuning_is_deterministic_and_batch_independent() {
    let source = edited(
        &model_text(),
        &[
            (
                "DURATION := 30 s;  DISCARD := 5 s;",
                "DURATION := 3 s;  DISCARD := 1 s;",
            ),
            ("MAX_ITERATIONS := 12;", "MAX_ITERATIONS := 2;"),
        ],
    );
    let (_, tunes) =
        fcl_tune::load("t.fcl", &source, &Models).unwrap_or_else(|f| panic!("{}", rendered(&f)));
    let spec = &tunes[0];
    let problem = ExperimentProblem::new(spec).unwrap();
    let x: Vec<f64> = spec.parameters.iter().map(|p| p.start).collect();
    let mut y = x.clone();
    y[0] *= 1.5;
    // One point alone, or in a batch with others, in either order: the same numbers.
    let alone = problem.evaluate(&x).unwrap();
    let batch = problem.evaluate_many(&[y.clone(), x.clone(), y]);
    assert_eq!(batch[1].as_ref().unwrap(), &alone);
    assert_eq!(batch[0].as_ref().unwrap(), batch[2].as_ref().unwrap());
    assert_ne!(batch[0].as_ref().unwrap(), &alone);
    let a = solve(&problem, &spec.settings, &mut |_| {}).unwrap();
    let b = solve(&problem, &spec.settings, &mut |_| {}).unwrap();
    assert_eq!(format!("{:?}", a.history), format!("{:?}", b.history));
}

/// `fcl check` on the short model with `edits`: exit code and stderr (plain, no colour).
fn checked(edits: &[(&str, &str)]) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    short_model(dir.path(), edits);
    let out = crate::cli::fcl(dir.path(), &["check", "short.fcl", "--color", "never"]);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn fcl_check_reports_a_misspelt_tune_key_with_a_caret() {
    let (code, stderr) = checked(&[("MAX_ITERATIONS := 6;", "MAX_ITERATIONZ := 6;")]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("unknown key `MAX_ITERATIONZ` in TUNE"),
        "{stderr}"
    );
    assert!(
        stderr.contains("did you mean `MAX_ITERATIONS`?"),
        "{stderr}"
    );
    let caret = stderr
        .lines()
        .skip_while(|l| !l.contains("MAX_ITERATIONZ :="))
        .nth(1)
        .unwrap_or_default();
    assert!(caret.contains("^^^^^^^^^^^^^^"), "{stderr}");
    let clean = checked(&[]);
    assert_eq!(clean.0, Some(0), "{}", clean.1);
}

#[test]
fn fcl_check_reports_tune_keys_in_the_same_pass_as_other_block_errors() {
    let (code, stderr) = checked(&[
        (
            "ERROR := SETPOINT_MINUS_MEASURED;",
            "EROR := SETPOINT_MINUS_MEASURED;",
        ),
        (
            "REFERENCE := passive;",
            "REFERENCE := passive;  REFERENCE := passive;",
        ),
    ]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("unknown key `EROR`"), "{stderr}");
    assert!(stderr.contains("`REFERENCE` is set twice"), "{stderr}");
}

#[test]
fn a_dotted_key_in_a_tune_block_points_at_vary() {
    let source = edited(
        &model_text(),
        &[(
            "REFERENCE := passive;",
            "REFERENCE := passive;\n  tuned_fuzzy_pid.KP := 900 N*s/m;",
        )],
    );
    let files = match fcl_tune::load("paper2018-tune.fcl", &source, &Models) {
        Ok(_) => panic!("a dotted key was accepted"),
        Err(f) => f,
    };
    let text = rendered(&files);
    assert!(text.contains("VARY controller.KEY"), "{text}");
    insta::assert_snapshot!("tune_dotted-key", text);
}

#[test]
fn fcl_tune_checks_the_output_directory_before_tuning() {
    let dir = tempfile::tempdir().unwrap();
    short_model(dir.path(), &[]);
    for args in [
        &["tune", "short.fcl", "-o", "missing_dir/x.fcl"][..],
        &[
            "tune",
            "short.fcl",
            "-o",
            "x.fcl",
            "--report",
            "missing_dir/r.json",
        ][..],
    ] {
        let started = std::time::Instant::now();
        let out = crate::cli::fcl(dir.path(), args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains("missing_dir does not exist"), "{stderr}");
        // No scenario was simulated: the tune never started.
        assert!(!stderr.contains("scenarios"), "{stderr}");
        assert!(started.elapsed().as_secs() < 5, "{stderr}");
        assert!(!dir.path().join("x.fcl").exists());
    }
}

#[test]
fn an_import_brings_in_data_blocks_but_runs_only_the_importers_experiments() {
    let program = fcl_experiment::program::load("paper2018-tune.fcl", &model_text(), &Models)
        .unwrap_or_else(|f| panic!("{}", rendered(&f)));
    let names =
        |e: &[fcl_experiment::Experiment]| e.iter().map(|e| e.name.clone()).collect::<Vec<_>>();
    assert_eq!(names(&program.experiments), ["tune_runs"]);
    assert_eq!(
        names(&program.imported),
        ["table3_pulse", "table3_sinusoidal", "table3_white_noise"]
    );
    // The imported car and controller are paper2018.fcl's.
    let table3 = &program.imported[2];
    let run = &program.experiments[0];
    assert_eq!(
        format!("{:?}", run.vehicle.value),
        format!("{:?}", table3.vehicle.value)
    );
    assert_eq!(run.controllers[0].name, "passive");
    assert_eq!(run.roads[0].name, "white_noise");
}

#[test]
fn a_block_defined_here_and_in_an_import_is_a_duplicate_naming_both_files() {
    let source = edited(
        &model_text(),
        &[(
            "CONTROLLER tuned_fuzzy_pid",
            "CONTROLLER passive\n  PASSIVE;\nEND_CONTROLLER\n\nCONTROLLER tuned_fuzzy_pid",
        )],
    );
    let files = match fcl_tune::load("paper2018-tune.fcl", &source, &Models) {
        Ok(_) => panic!("a duplicate was accepted"),
        Err(f) => f,
    };
    let text = rendered(&files);
    assert!(text.contains("[duplicate-definition]"), "{text}");
    assert!(text.contains("paper2018-tune.fcl:20:12"), "{text}");
    assert!(text.contains("paper2018.fcl:49:12"), "{text}");
    insta::assert_snapshot!("import_duplicate-definition", text);
}

#[test]
fn a_tune_may_name_an_imported_experiment_but_not_tune_an_imported_controller() {
    let source = edited(
        &model_text(),
        &[
            (
                "EXPERIMENT := tune_runs;",
                "EXPERIMENT := table3_white_noise;",
            ),
            ("VARY tuned_fuzzy_pid.KP IN", "VARY fuzzy_pid.KP IN"),
            (
                "  VARY tuned_fuzzy_pid.ALPHA.P IN (0 N*s/m .. 3000 N*s/m);\n",
                "",
            ),
            ("  VARY tuned_fuzzy_pid.ALPHA.D IN (0 kg .. 30 kg);\n", ""),
            ("  VARY tuned_fuzzy_pid.SCALE.E IN (1 s/m .. 30 s/m);\n", ""),
            (
                "  VARY tuned_fuzzy_pid.SCALE.EC IN (0.1 s^2/m .. 3 s^2/m);\n",
                "",
            ),
        ],
    );
    let files = match fcl_tune::load("paper2018-tune.fcl", &source, &Models) {
        Ok(_) => panic!("an imported controller was tuned"),
        Err(f) => f,
    };
    let text = rendered(&files);
    assert!(
        text.contains("CONTROLLER `fuzzy_pid` is not defined in this file"),
        "{text}"
    );
    insta::assert_snapshot!("tune_imported-controller", text);
}

/// In-memory files for the import tests, by path relative to the main file.
struct Files(&'static [(&'static str, &'static str)]);

impl SourceLoader for Files {
    fn load(&self, path: &str) -> std::io::Result<String> {
        self.0
            .iter()
            .find(|(p, _)| *p == path)
            .map(|(_, t)| t.to_string())
            .ok_or_else(|| {
                std::io::Error::new(std::io::ErrorKind::NotFound, format!("no file `{path}`"))
            })
    }
}

const IMPORTED_CAR: &str = "VEHICLE car
  SPRUNG_MASS := 770 kg;  PITCH_INERTIA := 830 kg*m^2;  ROLL_INERTIA := 235 kg*m^2;
  CG_TO_FRONT_AXLE := 0.958 m;  CG_TO_REAR_AXLE := 1.377 m;  TRACK := 1.36 m;
  FRONT := (UNSPRUNG 35 kg, SPRING 20.6 kN/m, DAMPER 1570 N*s/m, TYRE 138 kN/m);
  REAR := (UNSPRUNG 30 kg, SPRING 15.2 kN/m, DAMPER 1760 N*s/m, TYRE 138 kN/m);
END_VEHICLE
";

#[test]
fn an_imported_files_csv_profile_is_read_beside_it() {
    let main = r#"IMPORT "sub/roads.fcl";
CONTROLLER off
  PASSIVE;
END_CONTROLLER
EXPERIMENT run
  VEHICLE := car;  ROADS := (measured);  SPEEDS := (10 m/s);  CONTROLLERS := (off);
  DURATION := 1 s;  DISCARD := 0 s;
END_EXPERIMENT
"#;
    const ROADS: &str = r#"IMPORT "car.fcl";
ROAD measured
  PROFILE := CSV ("profile.csv");
END_ROAD
"#;
    let files = Files(&[
        ("sub/roads.fcl", ROADS),
        ("sub/car.fcl", IMPORTED_CAR),
        (
            "sub/profile.csv",
            "distance_m,height_m\n0,0\n10,0.01\n20,0\n",
        ),
    ]);
    let program = fcl_experiment::program::load("main.fcl", main, &files)
        .unwrap_or_else(|f| panic!("{}", rendered(&f)));
    assert_eq!(program.experiments.len(), 1);
    assert_eq!(program.experiments[0].roads[0].name, "measured");
    assert_eq!(program.experiments[0].vehicle.name, "car");
}

#[test]
fn two_imports_defining_one_name_are_a_duplicate_at_the_second_import() {
    let main = "IMPORT \"a.fcl\";\nIMPORT \"b.fcl\";\n";
    let files = Files(&[
        ("a.fcl", IMPORTED_CAR),
        ("b.fcl", "\nCONTROLLER car\n  PASSIVE;\nEND_CONTROLLER\n"),
    ]);
    let text = match fcl_experiment::program::load("main.fcl", main, &files) {
        Ok(_) => panic!("two `car`s were accepted"),
        Err(f) => rendered(&f),
    };
    assert!(text.contains("main.fcl:2:1"), "{text}");
    assert!(
        text.contains(
            "first defined as a VEHICLE at a.fcl:1:9; again as a CONTROLLER at b.fcl:2:12"
        ),
        "{text}"
    );
}

/// models/damper-tune.fcl and the files it imports, with `edits`, in `dir` as `damper.fcl`.
fn damper_model(dir: &std::path::Path, edits: &[(&str, &str)]) -> std::path::PathBuf {
    for imported in ["paper2018.fcl", "paper-fuzzy-pid.fcl", "paper-fuzzy.fcl"] {
        std::fs::write(dir.join(imported), Models.load(imported).unwrap()).unwrap();
    }
    let text = Models
        .load("damper-tune.fcl")
        .expect("models/damper-tune.fcl");
    let path = dir.join("damper.fcl");
    std::fs::write(&path, edited(&text, edits)).unwrap();
    path
}

/// The short tune of the damper's two output peaks: one 20 m/s scenario of 5 s, no
/// OUTPUT_SCALE, six iterations.
const SHORT_DAMPER: &[(&str, &str)] = &[
    (
        "DURATION := 20 s;  DISCARD := 2 s;",
        "DURATION := 5 s;  DISCARD := 1 s;",
    ),
    ("SPEEDS := (20 m/s, 30 m/s);", "SPEEDS := (20 m/s);"),
    ("SEEDS := (2018, 2019);", "SEEDS := (2018);"),
    (
        "  VARY fuzzy_damper.OUTPUT_SCALE IN (200 N .. 3000 N);\n",
        "",
    ),
    ("MAX_ITERATIONS := 12;", "MAX_ITERATIONS := 6;"),
];

#[test]
fn tuned_membership_function_peaks_beat_the_start_when_resimulated() {
    let dir = tempfile::tempdir().unwrap();
    damper_model(dir.path(), SHORT_DAMPER);
    let out = crate::cli::fcl(
        dir.path(),
        &[
            "tune",
            "damper.fcl",
            "-o",
            "tuned.fcl",
            "--report",
            "report.json",
        ],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("report.json")).unwrap()).unwrap();
    let end = |path: &str| {
        report["parameters"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["path"] == path)
            .unwrap_or_else(|| panic!("{path} in the report"))["end"]
            .as_f64()
            .unwrap()
    };
    let (n, p) = (end("damper.u.N.P2"), end("damper.u.P.P2"));
    assert!(n != -0.2 && p != 0.2, "the peaks moved: {n}, {p}");
    // The tuned numbers stand where the start's were, the other vertices, the comments
    // and their spacing untouched, and the tuned file checks clean.
    let tuned = std::fs::read_to_string(dir.path().join("tuned.fcl")).unwrap();
    assert!(
        tuned.contains(&format!(
            "TERM N := TRIAN -1 {n} 0;   (* the peaks -0.2 and 0.2 are tuned *)"
        )),
        "{tuned}"
    );
    assert!(
        tuned.contains(&format!("TERM P := TRIAN 0 {p} 1;")),
        "{tuned}"
    );
    assert!(tuned.contains("TERM Z := TRIAN -0.2 0 0.2;"), "{tuned}");
    assert!(tuned.contains("(* Tuning the membership functions"));
    let check = crate::cli::fcl(dir.path(), &["check", "tuned.fcl"]);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    // Re-simulated as `fcl simulate` runs it (seed 2018 is the tuner's), the tuned damper
    // beats its start.
    let vertical = |file: &str| {
        simulated(dir.path(), file)
            .iter()
            .find(|(m, s, _)| m == "fuzzy_damper" && *s == 20.0)
            .map(|(_, _, v)| v["vertical"].as_f64().unwrap())
            .unwrap()
    };
    let (start, after) = (vertical("damper.fcl"), vertical("tuned.fcl"));
    assert!(after < start, "tuned {after} against start {start}");
    // The report's objective is the re-simulated RMS over passive, to the six-digit
    // rounding of the written numbers.
    let passive = simulated(dir.path(), "tuned.fcl")
        .iter()
        .find(|(m, _, _)| m == "passive")
        .map(|(_, _, v)| v["vertical"].as_f64().unwrap())
        .unwrap();
    let objective = report["objective"]["end"].as_f64().unwrap();
    assert!(
        (after / passive - objective).abs() < 1e-4 * objective,
        "re-simulated {} against the tuner's {objective}",
        after / passive
    );
}

/// The damper's `ec` terms are placed by a PARTITION over its RANGE, whose upper end is
/// varied here (with OUTPUT_SCALE).
#[test]
fn a_varied_partition_range_moves_the_generated_terms_and_the_start_is_bit_identical() {
    // With the exact engine, and with a lookup table rebuilt from the edited block.
    for evaluator in ["", "  EVALUATOR := TABLE (GRID 33);\n"] {
        let source = edited(
            &Models.load("damper-tune.fcl").unwrap(),
            &[
                (
                    "DURATION := 20 s;  DISCARD := 2 s;",
                    "DURATION := 2 s;  DISCARD := 0.5 s;",
                ),
                ("SPEEDS := (20 m/s, 30 m/s);", "SPEEDS := (20 m/s);"),
                (
                    "  VARY damper.u.N.P2 IN (-0.95 .. -0.05);\n",
                    "  VARY damper.ec.RANGE.HI IN (1 .. 5);\n",
                ),
                ("  VARY damper.u.P.P2 IN (0.05 .. 0.95);\n", ""),
                (
                    "  OUTPUT_SCALE := 600 N;\n",
                    &format!("  OUTPUT_SCALE := 600 N;\n{evaluator}"),
                ),
            ],
        );
        let (program, tunes) = fcl_tune::load("damper.fcl", &source, &Models)
            .unwrap_or_else(|f| panic!("{}", rendered(&f)));
        let spec = &tunes[0];
        assert!(spec.function_block.is_some());
        let problem = ExperimentProblem::new(spec).unwrap();
        let start: Vec<f64> = spec.parameters.iter().map(|p| p.start).collect();
        assert_eq!(start, vec![3.0, 600.0]);
        // At the start, re-lowering the edited block reproduces the ordinary runs exactly.
        let e = &program.experiments[0];
        let controller = e
            .controllers
            .iter()
            .position(|c| c.name == "fuzzy_damper")
            .unwrap();
        let at_start = problem.metrics(&start).unwrap();
        for (k, seed) in spec.seeds.iter().enumerate() {
            let mut seeded = e.clone();
            seeded.settings.seed = *seed;
            let ordinary = fcl_runtime::sim::simulate(
                &seeded.scenario(Cell {
                    road: 0,
                    speed: 0,
                    controller,
                }),
                &mut |_| {},
            )
            .unwrap()
            .metrics;
            assert_eq!(
                format!("{:?}", at_start[k]),
                format!("{:?}", ordinary),
                "{evaluator:?} seed {seed}"
            );
        }
        // A wider ec range spreads the generated terms: the runs change.
        let wider = problem.metrics(&[4.0, 600.0]).unwrap();
        assert_ne!(
            wider[0].vertical_accel_rms, at_start[0].vertical_accel_rms,
            "{evaluator:?}"
        );
        // Written back, the RANGE end changes in ec's section only, beside its comment.
        let tuned =
            fcl_tune::edit::tuned_source(&source, &spec.parameters, &[4.0, 700.0], &[]).unwrap();
        assert!(
            tuned.contains(
                "RANGE := (-3 .. 4);\n  PARTITION := (N, Z, P);   (* generated terms: tune the RANGE, not the terms *)"
            ),
            "{tuned}"
        );
        assert_eq!(tuned.matches("RANGE := (-3 .. 3);").count(), 1, "{tuned}");
        assert!(tuned.contains("OUTPUT_SCALE := 700 N;"), "{tuned}");
    }
}

#[test]
fn neighbours_varied_together_are_checked_at_each_evaluation() {
    let source = edited(
        &Models.load("damper-tune.fcl").unwrap(),
        &[(
            "  VARY damper.u.P.P2 IN (0.05 .. 0.95);\n",
            "  VARY damper.u.P.P2 IN (0.05 .. 0.95);\n  VARY damper.u.P.P1 IN (0 .. 0.5);\n",
        )],
    );
    let (_, tunes) = fcl_tune::load("damper.fcl", &source, &Models)
        .unwrap_or_else(|f| panic!("{}", rendered(&f)));
    let edit = tunes[0].function_block.as_ref().unwrap();
    // Values in VARY order of the block's numbers: N.P2, P.P2, P.P1.
    let err = edit.controller(&[-0.2, 0.3, 0.4]).err().unwrap();
    assert_eq!(
        err.to_string(),
        "`damper.u.P.P1` = 0.4 is above `damper.u.P.P2` = 0.3: \
         the vertices of a triangle are written a <= b <= c"
    );
    assert!(edit.controller(&[-0.2, 0.3, 0.3]).is_ok());
}

#[test]
fn each_function_block_vary_diagnostic_renders() {
    let vary = "VARY damper.u.P.P2 IN (0.05 .. 0.95);";
    let one = |to: &'static str| vec![(vary, to)];
    let cases: Vec<(&str, Vec<(&str, &str)>)> = vec![
        ("unknown-block", one("VARY dampr.u.P.P2 IN (0.05 .. 0.95);")),
        (
            "imported-block",
            one("VARY corner_force.u.PB.P1 IN (0.05 .. 0.95);"),
        ),
        (
            "unknown-variable",
            one("VARY damper.v.P.P2 IN (0.05 .. 0.95);"),
        ),
        (
            "unknown-term",
            one("VARY damper.u.PB.P2 IN (0.05 .. 0.95);"),
        ),
        (
            "unknown-index",
            one("VARY damper.u.P.P4 IN (0.05 .. 0.95);"),
        ),
        (
            "point-parameter",
            one("VARY damper.e.N.P1 IN (0.05 .. 0.95);"),
        ),
        (
            "partition-term",
            one("VARY damper.ec.Z.P1 IN (0.05 .. 0.95);"),
        ),
        ("neighbour", one("VARY damper.u.P.P2 IN (0.05 .. 1.5);")),
        ("degree", one("VARY damper.e.N.Y1 IN (0.5 .. 1.5);")),
        (
            "width",
            vec![
                ("TERM Z := TRIAN -3 0 3;", "TERM Z := GAUSSIAN 0 1;"),
                (vary, "VARY damper.e.Z.P2 IN (-1 .. 2);"),
            ],
        ),
        (
            "range-without-effect",
            one("VARY damper.e.RANGE.HI IN (2 .. 4);"),
        ),
        (
            "not-a-literal",
            vec![("TERM P := TRIAN 0 0.2 1;", "TERM P := TRIAN 0 (0.1 * 2) 1;")],
        ),
        (
            "unused-block",
            vec![
                (
                    "CONTROLLERS := (passive, fuzzy_damper);",
                    "CONTROLLERS := (passive, fuzzy);",
                ),
                (
                    "  VARY fuzzy_damper.OUTPUT_SCALE IN (200 N .. 3000 N);\n",
                    "",
                ),
            ],
        ),
        (
            "two-users",
            vec![
                (
                    "CONTROLLERS := (passive, fuzzy_damper);",
                    "CONTROLLERS := (passive, fuzzy_damper, other_damper);",
                ),
                (
                    "  VARY fuzzy_damper.OUTPUT_SCALE IN (200 N .. 3000 N);\n",
                    "",
                ),
                ("EXPERIMENT damper_runs", OTHER_DAMPER),
            ],
        ),
        (
            "reference-uses-block",
            vec![
                (
                    "CONTROLLERS := (passive, fuzzy_damper);",
                    "CONTROLLERS := (passive, fuzzy_damper, other_damper);",
                ),
                ("REFERENCE := passive;", "REFERENCE := other_damper;"),
                ("EXPERIMENT damper_runs", OTHER_DAMPER),
            ],
        ),
    ];
    let model = Models.load("damper-tune.fcl").unwrap();
    for (class, edits) in &cases {
        let source = edited(&model, edits);
        let files = match fcl_tune::load("damper-tune.fcl", &source, &Models) {
            Ok(_) => panic!("{class}: no error"),
            Err(f) => f,
        };
        let text = rendered(&files);
        assert!(text.contains("error["), "{class}:\n{text}");
        insta::assert_snapshot!(format!("tune_fb_{class}"), text);
    }
}

/// A second controller on the damper's function block, placed before the experiment.
const OTHER_DAMPER: &str = "CONTROLLER other_damper
  FUZZY USING damper;
  SCALE := (E 5 s/m, EC 0.1 s^2/m);
  OUTPUT_SCALE := 300 N;
END_CONTROLLER

EXPERIMENT damper_runs";

#[test]
fn the_tuned_file_keeps_every_byte_but_the_tuned_numbers() {
    // Odd layout the formatter would change: lower-case keywords, a comment inside the
    // setting, extra blanks, two settings on one line, a trailing comment.
    let source = edited(
        &Models.load("damper-tune.fcl").unwrap(),
        &[
            (
                "  OUTPUT_SCALE := 600 N;\n",
                "  output_scale   :=   600 N ;   // tuned\n",
            ),
            (
                "  TERM N := TRIAN -1 -0.2 0;   (* the peaks -0.2 and 0.2 are tuned *)\n",
                "  TERM N := TRIAN -1 (* peak: *) -0.2 0;   (* the peaks -0.2 and 0.2 are tuned *)\n\n\n",
            ),
        ],
    );
    let (_, tunes) = fcl_tune::load("damper.fcl", &source, &Models)
        .unwrap_or_else(|f| panic!("{}", rendered(&f)));
    let spec = &tunes[0];
    let values: Vec<f64> = spec
        .parameters
        .iter()
        .map(|p| p.start * 1.5 + 0.125)
        .collect();
    let tuned = fcl_tune::edit::tuned_source(&source, &spec.parameters, &values, &[]).unwrap();
    // Outside the value spans (found again in the tuned text), the text is the
    // source's, byte for byte.
    let (_, again) = fcl_tune::load("damper.fcl", &tuned, &Models)
        .unwrap_or_else(|f| panic!("{}", rendered(&f)));
    let outside = |text: &str, params: &[fcl_tune::block::TunedParameter]| {
        let mut spans: Vec<_> = params.iter().map(|p| p.value_span).collect();
        spans.sort_by_key(|s| s.start);
        let mut pieces = Vec::new();
        let mut at = 0;
        for span in spans {
            pieces.push(text[at..span.start].to_string());
            at = span.end;
        }
        pieces.push(text[at..].to_string());
        pieces
    };
    assert_eq!(
        outside(&tuned, &again[0].parameters),
        outside(&source, &spec.parameters)
    );
    assert!(
        tuned.contains("  output_scale   :=   900.125 N ;   // tuned\n"),
        "{tuned}"
    );
    assert!(
        tuned.contains("TRIAN -1 (* peak: *) -0.175 0;   (* the peaks"),
        "{tuned}"
    );
    assert_ne!(tuned, source, "the numbers changed");
}
