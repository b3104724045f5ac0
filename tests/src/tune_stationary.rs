//! `METHOD := STATIONARY`: the PID of models/paper2018-compare.fcl tuned on the exact
//! stationary analysis lands within 1 % of its problem's true constrained optimum (found
//! here independently, by a grid and a pattern search on `stationary_rms` itself), it is
//! still validated by simulation, and a block the analysis cannot serve is refused. The
//! comparison's LQ limit under its own constraints (the same analysis, the LQ plant).

use fcl_experiment::{Cell, Experiment, SourceLoader};
use fcl_runtime::analysis::{StationaryRms, stationary_rms};
use fcl_runtime::control::{ControllerSpec, PidGains};
use fcl_runtime::road::RoadSpec;
use fcl_tune::block::Method;
use fcl_tune::compare::lq_limit::{self, NoLimit};

use crate::tune::{Models, edited, rendered};

/// models/paper2018-compare.fcl, whose `pid_tune` and `skyhook_tune` are
/// `METHOD := STATIONARY;`.
fn stationary_compare() -> String {
    let text = Models
        .load("paper2018-compare.fcl")
        .expect("models/paper2018-compare.fcl");
    assert!(text.contains("TUNE pid_tune\n  METHOD := STATIONARY;\n"));
    text
}

/// The limit of the problem's constraints: every corner's deflection RMS and tyre-load
/// ratio at most 1.1 × passive at every speed.
const LIMIT: f64 = 1.1;

/// The objective of models/paper2018-compare.fcl's problem at PID gains `k` (KP, KI, KD),
/// straight from the stationary analysis: the mean over speeds of RMS(vertical) over
/// passive, and the largest constraint value over its limit minus 1 (positive when
/// violated); `None` when the loop is unstable.
fn evaluate(
    e: &Experiment,
    passive: &[StationaryRms],
    pid: usize,
    k: [f64; 3],
) -> Option<(f64, f64)> {
    let (mut sum, mut violation) = (0.0, f64::NEG_INFINITY);
    for (speed, p) in passive.iter().enumerate() {
        let mut s = e.scenario(Cell {
            road: 0,
            speed,
            controller: pid,
        });
        s.controller = ControllerSpec::Pid(PidGains {
            kp: k[0],
            ki: k[1],
            kd: k[2],
        });
        let c = stationary_rms(&s).ok()?;
        for i in 0..4 {
            // The static loads are the same for both, so the tyre-load ratio's ratio is the
            // tyre load RMS's.
            violation = violation
                .max(c.deflection[i] / (LIMIT * p.deflection[i]) - 1.0)
                .max(c.tyre_load[i] / (LIMIT * p.tyre_load[i]) - 1.0);
        }
        sum += c.vertical_accel / p.vertical_accel;
    }
    Some((sum / e.speeds.len() as f64, violation))
}

/// The constrained optimum over the box `upper` (lower bounds 0), independently of the
/// tuner. `at(k)` gives the objective and the largest constraint value (feasible at ≤ 0) at
/// gains `k` = (KP, KI, KD). A larger KP lowers the objective and raises the constraints
/// (checked at the optimum by the caller), so for given (KI, KD) the best KP is the
/// largest feasible one, found by a scan from the top and bisection; what remains is the minimum of a continuous
/// function of (KI, KD) alone, with no constraint left but with kinks where the binding
/// constraint changes: an 11² grid, then from each of its three best points a zooming
/// grid (5 × 5 points over ± the window, the window halved around the best each round),
/// which a kink cannot stall as it stalls a search along fixed directions.
fn independent_optimum(
    at: &dyn Fn([f64; 3]) -> Option<(f64, f64)>,
    upper: [f64; 3],
) -> (f64, [f64; 3]) {
    let feasible = |k: [f64; 3]| at(k).is_some_and(|(_, c)| c <= 0.0);
    // The best objective over KP at (KI, KD) = `g`, `None` when no KP is feasible.
    let best_kp = |g: [f64; 2]| -> Option<(f64, [f64; 3])> {
        let k = |kp: f64| [kp, g[0], g[1]];
        // The largest feasible KP of a scan from the top (the feasible KP need not reach
        // down to 0), refined by bisection.
        const SCAN: usize = 16;
        let top = (0..=SCAN)
            .rev()
            .find(|&j| feasible(k(j as f64 / SCAN as f64 * upper[0])))?;
        let kp = if top == SCAN {
            upper[0]
        } else {
            let at_scan = |j: usize| j as f64 / SCAN as f64 * upper[0];
            let (mut lo, mut hi) = (at_scan(top), at_scan(top + 1));
            for _ in 0..20 {
                let mid = 0.5 * (lo + hi);
                if feasible(k(mid)) { lo = mid } else { hi = mid }
            }
            lo
        };
        at(k(kp)).map(|(v, _)| (v, k(kp)))
    };
    const N: usize = 10;
    let mut grid: Vec<(f64, [f64; 2])> = (0..(N + 1).pow(2))
        .map(|c| [c / (N + 1), c % (N + 1)].map(|i| i as f64 / N as f64))
        .filter_map(|u| {
            let g = [u[0] * upper[1], u[1] * upper[2]];
            best_kp(g).map(|(v, _)| (v, g))
        })
        .collect();
    grid.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert!(!grid.is_empty(), "no feasible grid point");
    let mut best = (f64::INFINITY, [0.0; 3]);
    for &(mut value, mut g) in grid.iter().take(3) {
        let mut window = 1.0 / N as f64;
        for _ in 0..10 {
            let centre = g;
            for c in 0..25 {
                let offset = [c / 5, c % 5].map(|i| (i as f64 - 2.0) / 2.0 * window);
                let trial: [f64; 2] = std::array::from_fn(|i| {
                    (centre[i] + offset[i] * upper[i + 1]).clamp(0.0, upper[i + 1])
                });
                if let Some((v, _)) = best_kp(trial)
                    && v < value
                {
                    (value, g) = (v, trial);
                }
            }
            window *= 0.5;
        }
        let (v, k) = best_kp(g).expect("a feasible point");
        if v < best.0 {
            best = (v, k);
        }
    }
    best
}

#[test]
fn a_stationary_tuned_pid_lands_within_1_percent_of_the_constrained_optimum() {
    let loaded = fcl_tune::load_all("paper2018-compare.fcl", &stationary_compare(), &Models)
        .unwrap_or_else(|f| panic!("{}", rendered(&f)));
    let t = (loaded.tunes.iter())
        .position(|t| t.name == "pid_tune")
        .expect("pid_tune");
    let spec = &loaded.tunes[t];
    assert_eq!(spec.method, Method::Stationary);
    // The comparison's own rules for this controller: its multi-start, then validation.
    let mut compare = loaded.comparisons[0].clone();
    compare.tunes = vec![t];
    compare.start_from = vec![None];
    compare.validation_duration = 60.0;
    let tuned = fcl_tune::compare::run::run(&compare, &loaded.tunes, &mut |_| {})
        .unwrap_or_else(|e| panic!("{e}"));
    let outcome = tuned[0].outcome().expect("tuned over numbers");
    assert!(outcome.feasible(spec.settings.constraint_tolerance));

    let e = &spec.experiment;
    let passive = spec.reference.expect("a reference");
    let passive: Vec<StationaryRms> = (0..e.speeds.len())
        .map(|speed| {
            stationary_rms(&e.scenario(Cell {
                road: 0,
                speed,
                controller: passive,
            }))
            .expect("the passive car's analysis")
        })
        .collect();
    let at_gains = |k: [f64; 3]| evaluate(e, &passive, spec.controller, k);
    let f = |k: [f64; 3]| at_gains(k).and_then(|(v, c)| (c <= 0.0).then_some(v));
    let upper: Vec<f64> = spec.parameters.iter().map(|p| p.upper).collect();
    assert!(spec.parameters.iter().all(|p| p.lower == 0.0));
    let (optimum, at) = independent_optimum(&at_gains, [upper[0], upper[1], upper[2]]);
    // The premise of the search: KP is stopped by a constraint, not by the objective.
    let lower_kp = f([0.9 * at[0], at[1], at[2]]).expect("feasible below the optimum's KP");
    assert!(
        lower_kp > optimum,
        "{lower_kp} at 0.9 KP, {optimum} at {at:?}"
    );
    // The tuner's objective is the same function, computed through its own path.
    let x = &outcome.x;
    let (tuned_value, violation) = at_gains([x[0], x[1], x[2]]).expect("a stable tuned loop");
    assert!(
        violation <= spec.settings.constraint_tolerance,
        "{violation}"
    );
    assert!(
        (tuned_value - outcome.objective).abs() < 1e-9,
        "the tuner's objective {} against the analysis' {tuned_value}",
        outcome.objective
    );
    eprintln!(
        "stationary PID: tuned {} at {x:?}, independent optimum {optimum} at {at:?}",
        outcome.objective
    );
    assert!(
        (outcome.objective - optimum).abs() <= 0.01 * optimum,
        "tuned {} at {x:?} ({:?}), optimum {optimum} at {at:?}",
        outcome.objective,
        outcome.stop
    );
    // Validation is re-simulation on fresh roads: close to the stationary value, not it.
    let v = tuned[0].validation.objective();
    assert!(v.std_error > 0.0);
    assert!(
        (v.mean - outcome.objective).abs() < 4.0 * v.std_error + 0.01,
        "validation {v:?} against the stationary {}",
        outcome.objective
    );
}

#[test]
fn a_block_the_stationary_analysis_cannot_serve_is_refused_naming_why() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "fuzzy",
            "TUNE fuzzy_pid_tune\n",
            "TUNE fuzzy_pid_tune\n  METHOD := STATIONARY;\n",
        ),
        (
            "road",
            "ROADS := (white_noise);",
            "ROADS := (white_noise, sinusoidal);",
        ),
        (
            "peak",
            "RATIO(tyre_load) <= 1.1 * PASSIVE;",
            "RATIO(tyre_load) <= 1.1 * PASSIVE;\n  PEAK(deflection) <= 1.5 * PASSIVE;",
        ),
    ];
    for (case, from, to) in cases {
        let source = edited(&stationary_compare(), &[(from, to)]);
        let files = match fcl_tune::load_all("paper2018-compare.fcl", &source, &Models) {
            Ok(_) => panic!("{case}: no error"),
            Err(f) => f,
        };
        let text = rendered(&files);
        assert!(text.contains("[tune-method]"), "{case}:\n{text}");
        let named = match *case {
            "fuzzy" => "`cmp_fuzzy_pid`",
            "road" => "`sinusoidal`",
            _ => "PEAK(deflection)",
        };
        assert!(text.contains(named), "{case} names {named}:\n{text}");
        insta::assert_snapshot!(format!("tune_method_{case}"), text);
    }
}

#[test]
fn the_method_must_be_one_of_the_two() {
    let source = edited(
        &stationary_compare(),
        &[("METHOD := STATIONARY;", "METHOD := STATIONARI;")],
    );
    let text = match fcl_tune::load_all("paper2018-compare.fcl", &source, &Models) {
        Ok(_) => panic!("no error"),
        Err(f) => rendered(&f),
    };
    assert!(text.contains("STATIONARY"), "did you mean: {text}");
}

/// models/paper2018-compare.fcl as written, lowered.
fn compare_loaded(edits: &[(&str, &str)]) -> fcl_tune::Loaded {
    let text = Models
        .load("paper2018-compare.fcl")
        .expect("models/paper2018-compare.fcl");
    fcl_tune::load_all("paper2018-compare.fcl", &edited(&text, edits), &Models)
        .unwrap_or_else(|f| panic!("{}", rendered(&f)))
}

#[test]
fn the_lq_limit_takes_the_comparisons_own_constraints() {
    let loaded = compare_loaded(&[]);
    let spec = &loaded.tunes[loaded.comparisons[0].tunes[0]];
    let m = lq_limit::mapping(spec).expect("every constraint maps");
    assert_eq!(
        m.mapped,
        [
            "RMS(deflection) -> deflection RMS at every corner",
            "RATIO(tyre_load) -> tyre load RMS at every corner"
        ]
    );
    assert_eq!(m.unconstrained, ["pitch RMS", "roll RMS"]);
    assert!(m.force.contains("LQ_FORCE_RMS"), "{}", m.force);
    // Deflection and tyre load at most 1.1 × passive, pitch and roll free: a looser set
    // than `fcl frontier`'s equal constraints (all at most passive) at the same force, so
    // its optimum is lower.
    let e = &spec.experiment;
    let RoadSpec::Random(road) = &e.roads[0].value else {
        panic!("a random road")
    };
    for &speed in &e.speeds {
        let same = lq_limit::optimum(spec, &e.vehicle.value, road, speed).unwrap();
        let force = spec.lq_force_rms.unwrap();
        let equal = fcl_lq::equal_constraints(&e.vehicle.value, road, speed, force).unwrap();
        let passive = equal.passive.body[0];
        assert!(
            same < equal.optimum.vertical() && same > 0.0,
            "{speed} m/s: same constraints {same}, equal {}, passive {passive}",
            equal.optimum.vertical()
        );
    }
}

#[test]
fn a_constraint_the_lq_cannot_take_leaves_no_lq_limit_and_says_why() {
    // Simulated (a PEAK has no stationary value).
    let stationary = "  METHOD := STATIONARY;\n";
    let loaded = compare_loaded(&[
        (stationary, ""),
        (stationary, ""),
        (
            "RATIO(tyre_load) <= 1.1 * PASSIVE;",
            "RATIO(tyre_load) <= 1.1 * PASSIVE;\n  PEAK(deflection) <= 1.5 * PASSIVE;",
        ),
    ]);
    let spec = &loaded.tunes[loaded.comparisons[0].tunes[0]];
    let why = lq_limit::mapping(spec).unwrap_err();
    assert_eq!(why, NoLimit::Unmapped("PEAK(deflection)".into()));
    assert!(why.to_string().contains("no counterpart"), "{why}");
    let loaded = compare_loaded(&[("  LQ_FORCE_RMS := 2000 N;\n", "")]);
    let spec = &loaded.tunes[loaded.comparisons[0].tunes[0]];
    assert_eq!(lq_limit::mapping(spec).unwrap_err(), NoLimit::NoForce);
}
