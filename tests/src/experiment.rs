//! Data blocks (VEHICLE, ROAD, CONTROLLER, SIMULATION, EXPERIMENT): lowering results,
//! one rendered snapshot per diagnostic class, and seeded determinism of `fcl simulate`'s
//! pipeline.
//!
//! Every case is a small source built from [`BASE`], a complete valid file, with one
//! line changed; imports and CSV files come from an in-memory [`MapLoader`].

use std::collections::BTreeMap;

use fcl_compiler::render::render_plain;
use fcl_experiment::program::{self, FileDiagnostics, Program};
use fcl_experiment::run::run_all;
use fcl_experiment::{SourceLoader, report};
use fcl_runtime::control::ControllerSpec;
use fcl_runtime::road::{BumpShape, LateralModel, RearModel, RoadSpec, Roughness, TrackRelation};
use fcl_runtime::vehicle::VehicleParams;

/// Files an in-memory source may import or read.
struct MapLoader(BTreeMap<&'static str, &'static str>);

impl SourceLoader for MapLoader {
    fn load(&self, path: &str) -> std::io::Result<String> {
        self.0.get(path).map(|s| s.to_string()).ok_or_else(|| {
            std::io::Error::new(
                std::io::ErrorKind::NotFound,
                "No such file or directory (os error 2)",
            )
        })
    }
}

/// A two-input, three-output rule base in an imported file, standing in for the paper's.
const GAINS_FCL: &str = "
FUNCTION_BLOCK gains
VAR_INPUT e : REAL; ec : REAL; END_VAR
VAR_OUTPUT dKp : REAL; dKi : REAL; dKd : REAL; END_VAR
FUZZIFY e RANGE := (-3 .. 3); PARTITION := (N, Z, P); END_FUZZIFY
FUZZIFY ec RANGE := (-3 .. 3); PARTITION := (N, Z, P); END_FUZZIFY
DEFUZZIFY dKp RANGE := (-1 .. 1); PARTITION := (N, Z, P); METHOD : COG; DEFAULT := 0; END_DEFUZZIFY
DEFUZZIFY dKi RANGE := (-1 .. 1); PARTITION := (N, Z, P); METHOD : COG; DEFAULT := 0; END_DEFUZZIFY
DEFUZZIFY dKd RANGE := (-1 .. 1); PARTITION := (N, Z, P); METHOD : COG; DEFAULT := 0; END_DEFUZZIFY
RULEBLOCK r
  AND : MIN; ACT : MIN; ACCU : MAX;
  RULETABLE (dKp, dKi, dKd) (e \\ ec)
        N      Z      P
    N:  P/N/P  P/N/Z  Z/Z/Z;
    Z:  P/Z/Z  Z/Z/Z  N/Z/Z;
    P:  Z/Z/Z  N/P/Z  N/P/N;
  END_RULETABLE
END_RULEBLOCK
END_FUNCTION_BLOCK
";

const PROFILE_CSV: &str = "distance_m,height_m\n0,0\n10,0.01\n20,0\n";

/// A profile whose third line lacks its height.
const SHORT_ROW_CSV: &str = "distance_m,height_m\n0,0\n10\n20,0\n";

/// A complete, valid experiment file.
const BASE: &str = r#"IMPORT "gains.fcl";

VEHICLE car
  SPRUNG_MASS := 770 kg;
  PITCH_INERTIA := 830 kg*m^2;
  ROLL_INERTIA := 235 kg*m^2;
  CG_TO_FRONT_AXLE := 958 mm;
  CG_TO_REAR_AXLE := 1.377 m;
  TRACK := 1.36 m;
  FRONT := (UNSPRUNG 35 kg, SPRING 20.6 kN/m, DAMPER 1570 N*s/m, TYRE 138 kN/m);
  REAR := (UNSPRUNG 30 kg, SPRING 15.2 kN/m, DAMPER 1.76 kN*s/m, TYRE 138 kN/m);
  REAR_LEFT := (SPRING 16 kN/m);
  FORCE_LIMIT := 2 kN;
END_VEHICLE

ROAD rough
  PROFILE := FILTERED_WHITE_NOISE (CLASS D, N0 0.1 1/m, N00 0.011 1/m);
  REAR := EXACT_DELAY;
  LEFT_RIGHT := COHERENCE (0.5);
END_ROAD

ROAD bump
  PROFILE := PULSE (HEIGHT 3 cm, LENGTH 2 m, START 5 m);
  LEFT_RIGHT := OPPOSITE;
END_ROAD

ROAD measured
  PROFILE := CSV ("profile.csv");
END_ROAD

CONTROLLER off
  PASSIVE;
END_CONTROLLER

CONTROLLER tuned
  FUZZY_PID USING gains;
  KP := 3000;  KI := 20 N/m;  KD := 30 kg;
  ALPHA := (P 1000, I 10, D 10);
  SCALE := (E 10 s/m, EC 1 s^2/m);
END_CONTROLLER

SIMULATION quick
  DURATION := 2 s;  DISCARD := 0.5 s;  STEP := 1 ms;  CONTROL_RATE := 500 Hz;  SEED := 7;
END_SIMULATION

EXPERIMENT grid
  VEHICLE := car;  SIMULATION := quick;
  ROADS := (rough, bump, measured);  SPEEDS := (72 km/h, 30 m/s);
  CONTROLLERS := (off, tuned);
END_EXPERIMENT
"#;

fn loader() -> MapLoader {
    MapLoader(BTreeMap::from([
        ("gains.fcl", GAINS_FCL),
        ("profile.csv", PROFILE_CSV),
        ("short_row.csv", SHORT_ROW_CSV),
        ("cycle/a.fcl", "IMPORT \"b.fcl\";\n"),
        ("cycle/b.fcl", "IMPORT \"./a.fcl\";\n"),
    ]))
}

fn load(source: &str) -> Result<Program, Vec<FileDiagnostics>> {
    program::load("test.fcl", source, &loader())
}

/// `BASE` with the first occurrence of `from` replaced by `to` (which must exist).
fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "BASE has no {from:?}");
    BASE.replacen(from, to, 1)
}

/// Every diagnostic of a failed load, rendered as the binary prints it.
fn rendered(source: &str) -> String {
    match load(source) {
        Ok(_) => panic!("expected errors, but the source loaded"),
        Err(files) => files
            .iter()
            .map(|f| render_plain(&f.name, &f.source, &f.diagnostics))
            .collect(),
    }
}

fn codes(source: &str) -> Vec<&'static str> {
    match load(source) {
        Ok(_) => Vec::new(),
        Err(files) => files
            .iter()
            .flat_map(|f| f.diagnostics.iter().map(|d| d.code.as_str()))
            .collect(),
    }
}

#[test]
fn base_lowers_with_units_converted_to_si() {
    let program = load(BASE).unwrap_or_else(|files| {
        panic!(
            "{}",
            files
                .iter()
                .map(|f| render_plain(&f.name, &f.source, &f.diagnostics))
                .collect::<String>()
        )
    });
    let [e] = program.experiments.as_slice() else {
        panic!("one experiment expected")
    };
    let v = &e.vehicle.value;
    let mut want = VehicleParams::paper2018();
    want.corners[3].spring = 16_000.0;
    want.actuator_force_limit = Some(2000.0);
    assert_eq!(*v, want);
    assert_eq!(e.speeds, vec![20.0, 30.0]);
    assert_eq!(e.settings.control_period, 2e-3);
    assert_eq!(
        (e.settings.duration, e.settings.discard, e.settings.seed),
        (2.0, 0.5, 7)
    );
    let RoadSpec::Random(r) = &e.roads[0].value else {
        panic!("rough is random")
    };
    assert_eq!(
        r.roughness,
        Roughness::Class(fcl_runtime::road::IsoClass::D)
    );
    assert_eq!((r.n0, r.n00), (0.1, 0.011));
    assert_eq!(r.rear, RearModel::ExactDelay);
    assert_eq!(r.lateral, LateralModel::Coherence(0.5));
    let RoadSpec::Bump(b) = &e.roads[1].value else {
        panic!("bump is a bump")
    };
    assert_eq!((b.height, b.length, b.start), (0.03, 2.0, 5.0));
    assert_eq!(
        (b.shape, b.tracks),
        (BumpShape::Rectangular, TrackRelation::Opposite)
    );
    let RoadSpec::Profile(p) = &e.roads[2].value else {
        panic!("measured is a profile")
    };
    assert_eq!(p.left, vec![(0.0, 0.0), (10.0, 0.01), (20.0, 0.0)]);
    let ControllerSpec::FuzzyPid(f) = &e.controllers[1].value else {
        panic!("tuned is fuzzy-PID")
    };
    assert_eq!((f.gains.kp, f.gains.ki, f.gains.kd), (3000.0, 20.0, 30.0));
    assert_eq!((f.alpha.p, f.alpha.i, f.alpha.d), (1000.0, 10.0, 10.0));
    // ERROR defaults to SETPOINT_MINUS_MEASURED: the runtime's e = dz_si is negated.
    assert_eq!((f.scaling.k_e, f.scaling.k_ec), (-10.0, -1.0));
    assert_eq!(f.scaling.input_range, (-3.0, 3.0));
    assert_eq!(e.cells().len(), 3 * 2 * 2);
}

#[test]
fn error_convention_flips_fuzzy_signs() {
    let src = edit(
        "SCALE := (E 10 s/m, EC 1 s^2/m);",
        "SCALE := (E 10 s/m, EC 1 s^2/m); ERROR := MEASURED_MINUS_SETPOINT;",
    );
    let program = load(&src).ok().unwrap();
    let ControllerSpec::FuzzyPid(f) = &program.experiments[0].controllers[1].value else {
        panic!()
    };
    assert_eq!((f.scaling.k_e, f.scaling.k_ec), (10.0, 1.0));
}

/// One snapshot per diagnostic class of the data blocks; each case must produce a
/// diagnostic of its class.
#[test]
fn each_diagnostic_class_renders() {
    let cases: Vec<(&str, String)> = vec![
        ("unknown-key", edit("SPRUNG_MASS :=", "SPRUNG_MAS :=")),
        ("wrong-unit", edit("SPRING 20.6 kN/m", "SPRING 20.6 kg")),
        (
            "unknown-unit",
            edit("TRACK := 1.36 m;", "TRACK := 1.36 mtr;"),
        ),
        ("missing-key", edit("  ROLL_INERTIA := 235 kg*m^2;\n", "")),
        (
            "duplicate-key",
            edit("TRACK := 1.36 m;", "TRACK := 1.36 m; TRACK := 1.4 m;"),
        ),
        (
            "unresolved-name",
            edit("VEHICLE := car;", "VEHICLE := cars;"),
        ),
        (
            "unresolved-name-function-block",
            edit("USING gains;", "USING gain;"),
        ),
        ("wrong-kind", edit("VEHICLE := car;", "VEHICLE := rough;")),
        ("duplicate-definition", edit("ROAD measured", "ROAD bump")),
        (
            "conflicting-keys",
            edit("TRACK := 1.36 m;", "TRACK := 1.36 m; REAR_TRACK := 1.3 m;"),
        ),
        ("out-of-range", edit("DISCARD := 0.5 s;", "DISCARD := 3 s;")),
        ("invalid-number", edit("SEED := 7;", "SEED := 7.5;")),
        (
            "type-mismatch",
            edit("SPRUNG_MASS := 770 kg;", "SPRUNG_MASS := heavy;"),
        ),
        (
            "unknown-name",
            edit("REAR := EXACT_DELAY;", "REAR := PADE2;"),
        ),
        ("unexpected-argument", edit("PASSIVE;", "PASSIVE gains;")),
        // A controller without a law, and one with two.
        (
            "missing-key-no-control-law",
            edit("CONTROLLER off\n  PASSIVE;", "CONTROLLER off\n"),
        ),
        (
            "conflicting-keys-two-control-laws",
            edit("  PASSIVE;", "  PASSIVE;\n  SKYHOOK;"),
        ),
        ("io", edit("\"profile.csv\"", "\"missing.csv\"")),
        (
            "invalid-profile",
            edit("\"profile.csv\"", "\"short_row.csv\""),
        ),
        (
            "import",
            edit("IMPORT \"gains.fcl\";", "IMPORT \"gain.fcl\";"),
        ),
        // A negative value in a tagged list is the key's range error, not a form error.
        (
            "out-of-range-negative-tagged",
            edit("DAMPER 1570 N*s/m", "DAMPER -1570 N*s/m"),
        ),
        // An empty speed list runs nothing: an error, as an empty road list is.
        (
            "missing-key-empty-speeds",
            edit("SPEEDS := (72 km/h, 30 m/s);", "SPEEDS := ();"),
        ),
        (
            "import-cycle",
            edit(
                "IMPORT \"gains.fcl\";",
                "IMPORT \"gains.fcl\"; IMPORT \"cycle/a.fcl\";",
            ),
        ),
    ];
    for (class, source) in &cases {
        let code = [
            "-function-block",
            "-negative-tagged",
            "-empty-speeds",
            "-no-control-law",
            "-two-control-laws",
        ]
        .iter()
        .fold(*class, |c, suffix| c.split(suffix).next().unwrap_or(c));
        let got = codes(source);
        assert!(
            got.contains(&code),
            "{class}: expected a `{code}` diagnostic, got {got:?}"
        );
        insta::assert_snapshot!(format!("experiment_{class}"), rendered(source));
    }
}

#[test]
fn an_import_cycle_is_reported_once_with_its_chain() {
    let src = edit(
        "IMPORT \"gains.fcl\";",
        "IMPORT \"gains.fcl\"; IMPORT \"cycle/a.fcl\";",
    );
    let got = codes(&src);
    let cycles = got.iter().filter(|c| **c == "import-cycle").count();
    assert_eq!(cycles, 1, "{got:?}");
    // The cycle once, and one "has errors" at each import leading to it: not one error per
    // level of a depth limit.
    assert_eq!(got, ["import-cycle", "import", "import"], "{got:?}");
    let text = rendered(&src);
    assert!(
        text.contains("import cycle: cycle/a.fcl -> cycle/b.fcl -> cycle/a.fcl"),
        "{text}"
    );
    let own = edit(
        "IMPORT \"gains.fcl\";",
        "IMPORT \"gains.fcl\"; IMPORT \"./test.fcl\";",
    );
    let text = rendered(&own);
    assert!(
        text.contains("import cycle: test.fcl -> test.fcl"),
        "{text}"
    );
}

#[test]
fn unknown_road_profile_suggests_the_closest() {
    let src = edit("PULSE (", "PULS (");
    let text = rendered(&src);
    assert!(text.contains("did you mean `PULSE`?"), "{text}");
}

#[test]
fn simulate_is_deterministic_for_a_seed_and_changes_with_it() {
    let csv = |source: &str| {
        let Ok(program) = load(source) else {
            panic!("the model loads")
        };
        let results = run_all(&program.experiments, None, &|_, _| {});
        assert!(results.iter().all(|r| r.outcome.is_ok()));
        report::csv(&results)
    };
    let first = csv(BASE);
    assert_eq!(first, csv(BASE), "same seed, same numbers");
    assert_ne!(
        first,
        csv(&edit("SEED := 7;", "SEED := 8;")),
        "the seed matters"
    );
    // 12 cells, a header, and every RMS finite.
    assert_eq!(first.lines().count(), 13);
    assert!(!first.contains("NaN") && !first.contains("inf"));
    // The road kind leads (as Table 3 names its rows); the blocks' names close each row.
    let header = first.lines().next().unwrap_or_default();
    assert!(
        header.starts_with("input,speed,mode,vertical,pitch,roll,"),
        "{header}"
    );
    assert!(header.ends_with(",experiment,road"), "{header}");
    for road in ["rough", "bump", "measured"] {
        assert!(
            first
                .lines()
                .any(|row| row.ends_with(&format!(",grid,{road}"))),
            "no row names ROAD {road}:\n{first}"
        );
    }
}

#[test]
fn cell_seeds_pair_controllers_and_separate_roads() {
    let program = load(BASE).ok().unwrap();
    let e = &program.experiments[0];
    let cells = e.cells();
    let seed = |road, speed, controller| {
        let c = cells
            .iter()
            .find(|c| c.road == road && c.speed == speed && c.controller == controller)
            .copied()
            .unwrap();
        e.cell_seed(c)
    };
    assert_eq!(
        seed(0, 0, 0),
        seed(0, 0, 1),
        "controllers see the same road"
    );
    assert_ne!(seed(0, 0, 0), seed(0, 1, 0));
    assert_ne!(seed(0, 0, 0), seed(1, 0, 0));
}
