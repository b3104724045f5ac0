//! The LQ reference (issue 6): Riccati solutions, closed-loop stability, simulation
//! against the Lyapunov RMS, the two information sets, the constrained optimum by dual
//! ascent, the `CONTROLLER ... LQ` language with its diagnostics, and `fcl frontier`.

use crate::cli::fcl;

use fcl_compiler::render::render_plain;
use fcl_experiment::program::{self, FileDiagnostics, Program};
use fcl_experiment::{Cell, SourceLoader};
use fcl_lq::constrained::{Limits, constrained_optimum};
use fcl_lq::frontier::dominance;
use fcl_lq::riccati::care_residual;
use fcl_lq::synthesis::{OutputWeights, cost_matrices, optimal_gain, plant_gain};
use fcl_lq::{
    DEFAULT_TOLERANCE, LqPlant, closed_loop_rms, equal_constraints, equal_constraints_on,
};
use fcl_runtime::analysis::stationary_rms;
use fcl_runtime::control::{ControllerSpec, Information, LqController, LqWeights};
use fcl_runtime::road::RandomRoad;
use fcl_runtime::sim::simulate;
use fcl_runtime::vehicle::VehicleParams;

/// Weights that give a well-damped, moderately active design.
fn weights() -> LqWeights {
    LqWeights {
        vertical: 1.0,
        pitch: 0.5,
        roll: 0.5,
        deflection: 1e4,
        tyre: 1e5,
        force: 1e-7,
    }
}

fn paper_plant(speed: f64) -> LqPlant {
    LqPlant::on_road(&VehicleParams::paper2018(), &RandomRoad::paper2018(), speed).unwrap()
}

#[test]
fn riccati_residual_is_small_and_the_closed_loop_is_stable() {
    for plant in [paper_plant(20.0), paper_plant(30.0)] {
        let w = OutputWeights::from_lq(&weights(), &plant.tyre_stiffness);
        let care = optimal_gain(&plant, &w, None, 200).unwrap();
        let (q, n, r) = cost_matrices(&plant, &w);
        // Relative residual: ‖AᵀP + PA − (PB + N)R⁻¹(BᵀP + Nᵀ) + Q‖ over the sum of the
        // terms' norms.
        let residual = care_residual(&plant.a, &plant.b, &q, &n, &r, &care.p);
        assert!(residual < 1e-10, "relative Riccati residual {residual:e}");
        let closed = &plant.a - &plant.b * &care.k;
        let worst = closed
            .complex_eigenvalues()
            .iter()
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            worst < -0.1,
            "closed-loop eigenvalue with real part {worst}"
        );
        // P is symmetric positive semidefinite.
        assert!((&care.p - care.p.transpose()).norm() < 1e-9 * care.p.norm());
        assert!(care.p.symmetric_eigenvalues().min() > -1e-9 * care.p.norm());
    }
}

#[test]
fn the_vehicle_gain_is_the_vehicle_block_of_the_full_information_gain() {
    let vehicle = VehicleParams::paper2018();
    let full_plant = paper_plant(20.0);
    let w = weights();
    let full = optimal_gain(
        &full_plant,
        &OutputWeights::from_lq(&w, &full_plant.tyre_stiffness),
        None,
        200,
    )
    .unwrap();
    let alone = LqPlant::vehicle(&vehicle).unwrap();
    let own = optimal_gain(
        &alone,
        &OutputWeights::from_lq(&w, &alone.tyre_stiffness),
        None,
        200,
    )
    .unwrap();
    let block = full.k.columns(0, 14).into_owned();
    let diff = (&block - &own.k).norm() / own.k.norm();
    assert!(diff < 1e-8, "vehicle block differs by {diff:e}");
    // And the road part is not zero: full information uses the road ahead.
    assert!(full.k.columns(14, full_plant.road_states).norm() > 1e-3 * own.k.norm());
}

/// A random road, a Padé rear, passive, PID and both LQ information sets.
const SOURCE: &str = r#"
VEHICLE car
  SPRUNG_MASS := 770 kg;  PITCH_INERTIA := 830 kg*m^2;  ROLL_INERTIA := 235 kg*m^2;
  CG_TO_FRONT_AXLE := 0.958 m;  CG_TO_REAR_AXLE := 1.377 m;  TRACK := 1.36 m;
  FRONT := (UNSPRUNG 35 kg, SPRING 20.6 kN/m, DAMPER 1570 N*s/m, TYRE 138 kN/m);
  REAR := (UNSPRUNG 30 kg, SPRING 15.2 kN/m, DAMPER 1760 N*s/m, TYRE 138 kN/m);
END_VEHICLE

ROAD random
  PROFILE := FILTERED_WHITE_NOISE (CLASS C, N0 0.1 1/m, N00 0.01 1/m);
  REAR := PADE1;  LEFT_RIGHT := PAPER_FILTER;
END_ROAD

ROAD wave
  PROFILE := SINE (AMPLITUDE 10 mm, WAVELENGTH 15 m);
END_ROAD

CONTROLLER passive
  PASSIVE;
END_CONTROLLER

CONTROLLER pid
  PID;  KP := 3000 N*s/m;  KI := 20 N/m;  KD := 30 kg;
END_CONTROLLER

CONTROLLER lq_full
  LQ;
  WEIGHTS := (VERTICAL 1, PITCH 0.5, ROLL 0.5, DEFLECTION 1e4, TYRE 1e5, FORCE 1e-7);
  INFORMATION := FULL;
END_CONTROLLER

CONTROLLER lq_vehicle
  LQ;
  WEIGHTS := (VERTICAL 1, PITCH 0.5, ROLL 0.5, DEFLECTION 1e4, TYRE 1e5, FORCE 1e-7);
  INFORMATION := VEHICLE;
END_CONTROLLER

SIMULATION long
  DURATION := 65 s;  DISCARD := 5 s;  STEP := 0.05 ms;  CONTROL_RATE := 20 kHz;  SEED := 11;
END_SIMULATION

EXPERIMENT lq
  VEHICLE := car;  SIMULATION := long;
  ROADS := (random, wave);  SPEEDS := (20 m/s);
  CONTROLLERS := (passive, pid, lq_full, lq_vehicle);
END_EXPERIMENT
"#;

struct NoFiles;

impl SourceLoader for NoFiles {
    fn load(&self, path: &str) -> std::io::Result<String> {
        Err(std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!("{path}: no such file"),
        ))
    }
}

fn load(source: &str) -> Result<Program, Vec<FileDiagnostics>> {
    program::load("test.fcl", source, &NoFiles)
}

fn rendered(source: &str) -> String {
    match load(source) {
        Ok(_) => panic!("expected errors, but the source loaded"),
        Err(files) => files
            .iter()
            .map(|f| render_plain(&f.name, &f.source, &f.diagnostics))
            .collect(),
    }
}

#[test]
fn lq_controllers_lower_and_get_a_gain_per_cell() {
    let program = load(SOURCE).unwrap();
    let e = &program.experiments[0];
    let ControllerSpec::Lq(c) = &e.controllers[2].value else {
        panic!("lq_full is not an LQ controller");
    };
    assert_eq!(c.information, Information::Full);
    assert_eq!(c.weights, weights());
    assert!(
        c.gain.is_none(),
        "the gain is synthesised per cell, not at lowering"
    );
    let random = e.scenario(Cell {
        road: 0,
        speed: 0,
        controller: 2,
    });
    let ControllerSpec::Lq(c) = &random.controller else {
        unreachable!()
    };
    let gain = c.gain.as_ref().expect("synthesised for the random road");
    assert_eq!(gain.road.ncols(), 5, "paper road filter: 5 states");
    // On the sine road there is no road model: the vehicle part only.
    let wave = e.scenario(Cell {
        road: 1,
        speed: 0,
        controller: 2,
    });
    let ControllerSpec::Lq(c) = &wave.controller else {
        unreachable!()
    };
    assert_eq!(c.gain.as_ref().unwrap().road.ncols(), 0);
    let vehicle_only = e.scenario(Cell {
        road: 0,
        speed: 0,
        controller: 3,
    });
    let ControllerSpec::Lq(v) = &vehicle_only.controller else {
        unreachable!()
    };
    assert_eq!(v.gain.as_ref().unwrap().road.ncols(), 0);
    // The sine-road run works (the law runs on the vehicle states).
    let mut short = wave.clone();
    short.settings.duration = 2.0;
    short.settings.discard = 0.5;
    assert!(simulate(&short, &mut |_| {}).is_ok());
    // An unsynthesised gain is refused, never run as zero.
    let unsynthesised = ControllerSpec::Lq(Box::new(LqController {
        weights: weights(),
        information: Information::Full,
        gain: None,
    }));
    assert!(
        unsynthesised
            .validate()
            .unwrap_err()
            .to_string()
            .contains("synthesised")
    );
}

#[test]
fn simulation_agrees_with_the_lyapunov_rms_within_3_percent() {
    let program = load(SOURCE).unwrap();
    let e = &program.experiments[0];
    for controller in [2, 3] {
        let scenario = e.scenario(Cell {
            road: 0,
            speed: 0,
            controller,
        });
        let exact = stationary_rms(&scenario).unwrap();
        // fcl-lq's covariance (its own assembly of the car and road filter, `LqPlant`)
        // agrees with the runtime's analysis (assembled apart, from the scenario) to
        // solver precision; both use the one Lyapunov solver, whose answer is checked
        // against the Kronecker form in fcl_runtime::analysis::lyapunov's tests.
        let plant = paper_plant(20.0);
        let ControllerSpec::Lq(c) = &scenario.controller else {
            unreachable!()
        };
        let k = plant_gain(c.gain.as_ref().unwrap(), plant.road_states);
        let mine = closed_loop_rms(&plant, &k).unwrap();
        assert!((mine.body[0] / exact.vertical_accel - 1.0).abs() < 1e-8);
        assert!((mine.force[2] / exact.force[2] - 1.0).abs() < 1e-8);
        let sim = simulate(&scenario, &mut |_| {}).unwrap().metrics;
        let pairs = [
            ("vertical", sim.vertical_accel_rms, exact.vertical_accel),
            ("pitch", sim.pitch_accel_rms, exact.pitch_accel),
            ("roll", sim.roll_accel_rms, exact.roll_accel),
            (
                "deflection 1",
                sim.corners[0].deflection_rms,
                exact.deflection[0],
            ),
            (
                "tyre load 3",
                sim.corners[2].tyre_load_rms,
                exact.tyre_load[2],
            ),
            ("force 4", sim.corners[3].force_rms, exact.force[3]),
        ];
        for (name, s, x) in pairs {
            let err = s / x - 1.0;
            assert!(
                err.abs() < 0.03,
                "controller {controller} {name}: simulated {s} vs exact {x} ({:+.1} %)",
                100.0 * err
            );
        }
    }
}

#[test]
fn the_equal_constraints_optimum_is_feasible_to_the_stated_tolerance() {
    let result = equal_constraints(
        &VehicleParams::paper2018(),
        &RandomRoad::paper2018(),
        20.0,
        2000.0,
    )
    .unwrap();
    let o = &result.optimum;
    let p = &result.passive;
    assert!(o.max_violation <= 0.0, "violation {:e}", o.max_violation);
    assert!(
        o.duality_gap.abs() <= DEFAULT_TOLERANCE,
        "gap {:e}",
        o.duality_gap
    );
    assert!(o.lower_bound <= o.vertical());
    // Feasibility, checked from an independent covariance of the returned gain.
    let plant = paper_plant(20.0);
    let check = closed_loop_rms(&plant, &o.gain).unwrap();
    assert!(check.body[1] <= p.body[1] && check.body[2] <= p.body[2]);
    for i in 0..4 {
        assert!(check.deflection[i] <= p.deflection[i], "travel {i}");
        assert!(check.tyre_load[i] <= p.tyre_load[i], "tyre {i}");
        assert!(check.force[i] <= 2000.0, "force {i}");
    }
    // The limit is well below passive and the tuner's target interpolates.
    assert!(result.vertical_reduction() > 0.3);
    let half = result.target_vertical(0.5);
    assert!((half - 0.5 * (p.body[0] + o.vertical())).abs() < 1e-12);
}

#[test]
fn dominance_frontiers_bound_linear_controllers_and_an_lq_design_is_its_own_frontier() {
    let program = load(SOURCE).unwrap();
    let e = &program.experiments[0];
    let plant = paper_plant(20.0);
    let own = |controller: usize| {
        let r = stationary_rms(&e.scenario(Cell {
            road: 0,
            speed: 0,
            controller,
        }))
        .unwrap();
        fcl_lq::LoopRms {
            body: [r.vertical_accel, r.pitch_accel, r.roll_accel],
            deflection: r.deflection,
            tyre_load: r.tyre_load,
            force: r.force,
        }
    };
    // PID is a linear state feedback, so it is itself a candidate: its frontier value
    // cannot be above its own.
    let pid = own(1);
    let f = dominance(&plant, &pid, None).unwrap();
    assert!(f.vertical <= pid.body[0] * (1.0 + 1e-6));
    assert!(
        f.vertical < 0.9 * pid.body[0],
        "PID is far from the frontier"
    );
    // An LQ design minimises a weighted sum, so it is Pareto-optimal: no controller is
    // better on vertical without being worse elsewhere. The dual ascent must land on it.
    let lq = own(2);
    let f = dominance(&plant, &lq, None).unwrap();
    let rel = f.vertical / lq.body[0] - 1.0;
    assert!(rel.abs() < 1e-4, "LQ design vs its frontier: {rel:e}");
    // The passive car (no force at all) is only matched by the zero gain.
    let passive = own(0);
    let f = dominance(&plant, &passive, None).unwrap();
    assert!((f.vertical / passive.body[0] - 1.0).abs() < 1e-12);
    assert!(f.optimum.is_none());
}

#[test]
fn tighter_allowances_never_improve_the_limit() {
    let plant = paper_plant(20.0);
    let eq = equal_constraints_on(&plant, 2000.0).unwrap();
    let mut previous = f64::INFINITY;
    for force in [500.0, 1000.0, 2000.0, 3000.0] {
        let limits = Limits::equal_to_passive(&eq.passive, force);
        let o = constrained_optimum(&plant, &limits, DEFAULT_TOLERANCE, Some(&eq.optimum)).unwrap();
        assert!(
            o.max_violation <= 0.0,
            "{force} N: violation {:e}",
            o.max_violation
        );
        assert!(o.vertical() < previous, "{force} N: {}", o.vertical());
        previous = o.vertical();
    }
}

#[test]
fn each_lq_diagnostic_renders() {
    let edit = |from: &str, to: &str| {
        assert!(SOURCE.contains(from), "SOURCE has no {from:?}");
        SOURCE.replacen(from, to, 1)
    };
    let cases = [
        (
            "lq_force_zero",
            edit("TYRE 1e5, FORCE 1e-7", "TYRE 1e5, FORCE 0"),
        ),
        ("lq_force_missing", edit("TYRE 1e5, FORCE 1e-7", "TYRE 1e5")),
        ("lq_negative_weight", edit("PITCH 0.5", "PITCH (-0.5)")),
        ("lq_unknown_tag", edit("ROLL 0.5,", "YAW 0.5,")),
        (
            "lq_information",
            edit("INFORMATION := FULL;", "INFORMATION := PARTIAL;"),
        ),
        (
            "lq_weights_missing",
            edit(
                "  WEIGHTS := (VERTICAL 1, PITCH 0.5, ROLL 0.5, DEFLECTION 1e4, TYRE 1e5, FORCE 1e-7);\n  INFORMATION := FULL;",
                "  INFORMATION := FULL;",
            ),
        ),
        (
            "lq_foreign_key",
            edit("INFORMATION := FULL;", "KP := 3000;"),
        ),
    ];
    for (name, source) in &cases {
        insta::assert_snapshot!(*name, rendered(source));
    }
}

#[test]
fn fcl_frontier_reports_json_csv_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    // Without the vehicle-states design, whose dominance problem is the slow, loose kind
    // (docs/lq.md, known limitation), to keep the test short.
    let source = SOURCE.replace(
        "CONTROLLERS := (passive, pid, lq_full, lq_vehicle);",
        "CONTROLLERS := (passive, pid, lq_full);",
    );
    std::fs::write(dir.path().join("lq.fcl"), source).unwrap();
    let help = fcl(dir.path(), &["frontier", "--help"]);
    let help_text = String::from_utf8_lossy(&help.stdout);
    assert!(
        help_text.contains("Examples:\n  fcl frontier"),
        "{help_text}"
    );
    let out = fcl(
        dir.path(),
        &["frontier", "lq.fcl", "--format", "json", "--out", "report"],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("skipping road `wave`"),
        "no notice for the sine road: {stderr}"
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let cells = json.as_array().unwrap();
    assert_eq!(cells.len(), 1, "one random road at one speed");
    let cell = &cells[0];
    assert_eq!(cell["road"], "random");
    assert_eq!(cell["speed"], 20.0);
    let eq = &cell["lq_equal_constraints"];
    for key in ["vertical_reduction", "pitch_reduction", "roll_reduction"] {
        assert!(eq[key].is_f64(), "{key}");
    }
    assert_eq!(eq["force_rms"].as_array().unwrap().len(), 4);
    let controllers = cell["controllers"].as_array().unwrap();
    assert_eq!(controllers.len(), 3);
    for c in controllers {
        for key in [
            "name",
            "vertical",
            "travel_ratio_max",
            "tyre_ratio_max",
            "frontier_vertical",
            "fraction_of_attainable",
        ] {
            assert!(c.get(key).is_some(), "{key} missing in {c}");
        }
    }
    let pid = &controllers[1];
    let fraction = pid["fraction_of_attainable"].as_f64().unwrap();
    assert!(fraction > 0.0 && fraction < 1.0, "{fraction}");
    let curve = std::fs::read_to_string(dir.path().join("report/frontier_curve.csv")).unwrap();
    assert_eq!(curve.lines().count(), 21, "header and 20 points");
    let svg = std::fs::read_to_string(dir.path().join("report/frontier_lq_random_20.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("lq_full"));
    assert!(dir.path().join("report/frontier.json").is_file());
    // A bad allowance is an error, not a panic, and writes nothing.
    let bad = fcl(
        dir.path(),
        &["frontier", "lq.fcl", "--force-rms", "-1", "--out", "bad"],
    );
    assert!(!bad.status.success());
    assert!(!dir.path().join("bad").exists());
}
