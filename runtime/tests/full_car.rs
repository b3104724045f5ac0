//! Physics and numerics of the full-car simulation: modes, roads, controllers, metrics.

use fcl_runtime::control::{ControllerSpec, FuzzyPid, GainIncrementScale, InputScaling, PidGains};
use fcl_runtime::evaluator::Evaluator;
use fcl_runtime::road::{
    BumpRoad, BumpShape, RandomRoad, RearModel, RoadSpec, SinePeriod, SineRoad, TrackRelation,
};
use fcl_runtime::sim::{
    HistoryPlan, Integrator, Scenario, SimError, SimResult, SimSettings, simulate,
};
use fcl_runtime::vehicle::{FullCarModel, VehicleParams};

fn scenario(road: RoadSpec, controller: ControllerSpec, duration: f64) -> Scenario {
    Scenario {
        vehicle: VehicleParams::paper2018(),
        road,
        speed: 20.0,
        controller,
        settings: SimSettings {
            duration,
            ..SimSettings::default()
        },
    }
}

fn run(s: &Scenario) -> SimResult {
    simulate(s, &mut |_| {}).expect("run completes")
}

fn paper_road() -> RoadSpec {
    RoadSpec::Random(RandomRoad::paper2018())
}

fn sine_road(frequency: f64) -> RoadSpec {
    RoadSpec::Sine(SineRoad {
        amplitude: 0.01,
        period: SinePeriod::Frequency(frequency),
        tracks: TrackRelation::LeftOnly,
    })
}

/// An evaluator that always answers zero: isolates the fuzzy-PID loop from any inference.
#[derive(Clone)]
struct Zero(usize);

impl Evaluator for Zero {
    fn n_inputs(&self) -> usize {
        2
    }
    fn n_outputs(&self) -> usize {
        self.0
    }
    fn evaluate(&mut self, _inputs: &[f64], outputs: &mut [f64]) {
        outputs.fill(0.0);
    }
    fn boxed_clone(&self) -> Box<dyn Evaluator> {
        Box::new(self.clone())
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn passive_natural_frequencies() {
    let p = VehicleParams::paper2018();
    let modes = FullCarModel::new(&p).modal_frequencies(&p);
    println!("undamped (Hz): {:?}", modes.undamped_hz);
    println!("damped (Hz, zeta): {:?}", modes.damped);
    // |λ|/2π of the damped eigenvalues: three body modes, four wheel-hop modes.
    assert_eq!(modes.damped.len(), 7);
    for &(f, zeta) in &modes.damped[..3] {
        assert!((1.45..1.95).contains(&f), "body mode {f} Hz");
        assert!((0.2..0.7).contains(&zeta));
    }
    for &(f, _) in &modes.damped[3..] {
        assert!((10.35..10.85).contains(&f), "wheel hop {f} Hz");
    }
    // Undamped rear wheel hop: sqrt((k + k_t)/m) = sqrt(153.2e3/30)/2π = 11.37 Hz.
    let rear = (153_200.0f64 / 30.0).sqrt() / std::f64::consts::TAU;
    assert!(rel(modes.undamped_hz[6], rear) < 0.005);
}

#[test]
fn same_seed_same_numbers_other_seed_other_numbers() {
    let mut s = scenario(
        paper_road(),
        ControllerSpec::Pid(PidGains::paper2018()),
        20.0,
    );
    let a = run(&s);
    let b = run(&s);
    assert_eq!(a, b);
    s.settings.seed += 1;
    let c = run(&s);
    assert_ne!(a.metrics.vertical_accel_rms, c.metrics.vertical_accel_rms);
}

#[test]
fn skyhook_and_pid_reduce_body_acceleration() {
    let passive = run(&scenario(paper_road(), ControllerSpec::Passive, 200.0)).metrics;
    let sky = run(&scenario(
        paper_road(),
        ControllerSpec::Skyhook { c_sky: 3000.0 },
        200.0,
    ))
    .metrics;
    let pid = run(&scenario(
        paper_road(),
        ControllerSpec::Pid(PidGains::paper2018()),
        200.0,
    ))
    .metrics;
    println!("passive {passive:?}\nskyhook {sky:?}\npid {pid:?}");
    for m in [&sky, &pid] {
        assert!(m.vertical_accel_rms < 0.9 * passive.vertical_accel_rms);
        assert!(m.pitch_accel_rms < passive.pitch_accel_rms);
        assert!(m.roll_accel_rms < passive.roll_accel_rms);
        assert!(m.weighted_vertical_accel_rms < passive.weighted_vertical_accel_rms);
    }
    assert!(passive.corners.iter().all(|c| c.force_rms == 0.0));
    assert!(pid.corners.iter().all(|c| c.force_rms > 0.0));
}

#[test]
fn fuzzy_pid_with_zero_increments_is_the_pid() {
    let pid = run(&scenario(
        paper_road(),
        ControllerSpec::Pid(PidGains::paper2018()),
        20.0,
    ))
    .metrics;
    let fuzzy = ControllerSpec::FuzzyPid(FuzzyPid {
        evaluator: Box::new(Zero(3)),
        gains: PidGains::paper2018(),
        alpha: GainIncrementScale {
            p: 1000.0,
            i: 10.0,
            d: 10.0,
        },
        scaling: InputScaling {
            k_e: 30.0,
            k_ec: 0.5,
            input_range: (-3.0, 3.0),
        },
    });
    let fpid = run(&scenario(paper_road(), fuzzy, 20.0)).metrics;
    assert!(rel(fpid.vertical_accel_rms, pid.vertical_accel_rms) < 1e-9);
    assert!(rel(fpid.corners[2].force_rms, pid.corners[2].force_rms) < 1e-9);
}

#[test]
fn bump_response_decays() {
    let bump = RoadSpec::Bump(BumpRoad {
        height: 0.05,
        length: 0.5,
        start: 1.0,
        shape: BumpShape::OneMinusCos,
        tracks: TrackRelation::LeftOnly,
    });
    for controller in [
        ControllerSpec::Passive,
        ControllerSpec::Pid(PidGains::paper2018()),
    ] {
        let mut s = scenario(bump.clone(), controller, 6.0);
        s.settings.discard = 0.0;
        s.settings.history = Some(HistoryPlan::whole_run(1));
        let h = run(&s).history.unwrap();
        let peak = |from: f64, to: f64| {
            h.time
                .iter()
                .zip(&h.body_accel)
                .filter(|(t, _)| (from..to).contains(*t))
                .map(|(_, a)| a[0].abs())
                .fold(0.0, f64::max)
        };
        let early = peak(0.0, 1.0);
        let late = peak(5.0, 6.0);
        assert!(early > 0.5, "the bump excites the body: {early}");
        assert!(late < 1e-3 * early, "response decays: {late} vs {early}");
    }
}

#[test]
fn halving_the_plant_step_changes_rms_by_less_than_half_a_percent() {
    for road in [sine_road(1.5), sine_road(10.0)] {
        let mut s = scenario(road, ControllerSpec::Pid(PidGains::paper2018()), 20.0);
        let coarse = run(&s).metrics;
        // Default: 0.5 ms plant step, 1 kHz control. The plant step halves; the controller
        // stays a 1 kHz digital controller (its sample-and-hold is part of the model).
        assert_eq!(s.settings.step, 0.5e-3);
        s.settings.step /= 2.0;
        let fine = run(&s).metrics;
        s.settings.integrator = Integrator::Rk4;
        let rk4 = run(&s).metrics;
        for (a, b) in [
            (coarse.vertical_accel_rms, fine.vertical_accel_rms),
            (coarse.roll_accel_rms, fine.roll_accel_rms),
            (
                coarse.corners[0].tyre_load_rms,
                fine.corners[0].tyre_load_rms,
            ),
        ] {
            assert!(rel(a, b) < 0.005, "{a} vs {b}");
        }
        assert!(rel(rk4.vertical_accel_rms, fine.vertical_accel_rms) < 1e-6);
    }
}

/// Pitch and roll are not compared: the first-order Padé rear is a poor delay at the
/// frequencies that drive them (roll RMS about 70 % apart, docs/paper2018.md §6.1).
#[test]
fn exact_delay_and_pade_rear_roads_agree_on_vertical_and_tyre_load() {
    let mut road = RandomRoad::paper2018();
    let pade = run(&scenario(
        RoadSpec::Random(road),
        ControllerSpec::Passive,
        200.0,
    ))
    .metrics;
    road.rear = RearModel::ExactDelay;
    let exact = run(&scenario(
        RoadSpec::Random(road),
        ControllerSpec::Passive,
        200.0,
    ))
    .metrics;
    println!("pade {pade:?}\nexact {exact:?}");
    // Same front road (same seed): the rear road differs only in phase.
    assert!(
        rel(
            pade.corners[0].tyre_load_rms,
            exact.corners[0].tyre_load_rms
        ) < 0.02
    );
    assert!(rel(pade.vertical_accel_rms, exact.vertical_accel_rms) < 0.1);
}

#[test]
fn divergence_is_an_error_naming_time_and_state() {
    let s = scenario(
        paper_road(),
        ControllerSpec::Skyhook { c_sky: -50_000.0 },
        20.0,
    );
    match simulate(&s, &mut |_| {}) {
        Err(SimError::Diverged { time, variable, .. }) => {
            assert!(time > 0.0 && time < 20.0);
            assert!(!variable.is_empty());
        }
        other => panic!("expected divergence, got {other:?}"),
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let mut s = scenario(paper_road(), ControllerSpec::Passive, 10.0);
    s.speed = f64::NAN;
    assert!(matches!(
        simulate(&s, &mut |_| {}),
        Err(SimError::InvalidConfig(_))
    ));
    let mut s = scenario(paper_road(), ControllerSpec::Passive, 10.0);
    s.settings.discard = 10.0;
    assert!(matches!(
        simulate(&s, &mut |_| {}),
        Err(SimError::InvalidConfig(_))
    ));
    let mut s = scenario(paper_road(), ControllerSpec::Passive, 10.0);
    s.vehicle.corners[3].tyre = -1.0;
    let err = simulate(&s, &mut |_| {}).unwrap_err();
    assert!(err.to_string().contains("corners[3].tyre"), "{err}");
    let s = scenario(
        paper_road(),
        ControllerSpec::FuzzyPid(FuzzyPid {
            evaluator: Box::new(Zero(1)),
            gains: PidGains::paper2018(),
            alpha: GainIncrementScale {
                p: 1.0,
                i: 1.0,
                d: 1.0,
            },
            scaling: InputScaling {
                k_e: 1.0,
                k_ec: 1.0,
                input_range: (-3.0, 3.0),
            },
        }),
        10.0,
    );
    assert!(matches!(
        simulate(&s, &mut |_| {}),
        Err(SimError::InvalidConfig(_))
    ));
}

#[test]
fn actuator_limit_bounds_the_force() {
    let mut s = scenario(
        paper_road(),
        ControllerSpec::Pid(PidGains::paper2018()),
        30.0,
    );
    s.vehicle.actuator_force_limit = Some(100.0);
    let m = run(&s).metrics;
    for c in &m.corners {
        assert!(c.force_peak <= 100.0 && c.force_peak > 99.0, "{c:?}");
    }
}

/// Averaged Hann-windowed periodogram of `x` (step `dt`) at frequency `f`, segments of `n`.
fn psd_at(x: &[f64], dt: f64, f: f64, n: usize) -> f64 {
    let window: Vec<f64> = (0..n)
        .map(|k| 0.5 - 0.5 * (std::f64::consts::TAU * k as f64 / n as f64).cos())
        .collect();
    let norm: f64 = window.iter().map(|w| w * w).sum();
    let mut total = 0.0;
    let mut segments = 0;
    for seg in x.chunks_exact(n) {
        let (mut re, mut im) = (0.0, 0.0);
        for (k, (&v, &w)) in seg.iter().zip(&window).enumerate() {
            let phase = std::f64::consts::TAU * f * k as f64 * dt;
            re += v * w * phase.cos();
            im -= v * w * phase.sin();
        }
        total += (re * re + im * im) * dt / norm;
        segments += 1;
    }
    2.0 * total / segments as f64 // one-sided
}

#[test]
fn random_road_has_the_iso_variance_and_slope() {
    use fcl_runtime::road::RandomRoadGenerator;
    let road = RandomRoad::paper2018();
    let p = VehicleParams::paper2018();
    let (v, dt) = (30.0, 1e-3);
    let mut generator = RandomRoadGenerator::new(&road, v, p.wheelbase(), p.front_track, dt, 7);
    let n = 10_000_000; // 10 000 s
    let skip = 20_000;
    let mut sum_sq = [0.0; 4];
    let mut left = Vec::with_capacity(n / 10);
    for k in 0..n {
        generator.advance();
        let z = generator.heights();
        if k >= skip {
            for i in 0..4 {
                sum_sq[i] += z[i] * z[i];
            }
        }
        if k % 10 == 0 {
            left.push(z[0]);
        }
    }
    // π G_q n0² / (2 n00) = 4.021e-4 m² for class C.
    let want = std::f64::consts::PI * 256e-6 * 0.01 / 0.02;
    assert!(rel(road.displacement_variance(v), want) < 1e-12);
    for (i, s) in sum_sq.iter().enumerate() {
        let var = s / (n - skip) as f64;
        println!("wheel {}: variance {var:.4e}, theory {want:.4e}", i + 1);
        assert!(rel(var, want) < 0.03, "wheel {}: {var} vs {want}", i + 1);
    }
    // Slope of the PSD in 2–10 Hz (well above n00 v = 0.3 Hz), fitted in log-log.
    let freqs = [2.0, 2.8, 4.0, 5.6, 8.0, 10.0];
    let pts: Vec<(f64, f64)> = freqs
        .iter()
        .map(|&f| (f64::ln(f), psd_at(&left, 10.0 * dt, f, 2048).ln()))
        .collect();
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / pts.len() as f64;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / pts.len() as f64;
    let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    println!("PSD slope {slope}");
    assert!((slope + 2.0).abs() < 0.1, "slope {slope}");
}

#[test]
fn the_simulation_drives_on_the_generators_road() {
    use fcl_runtime::road::RandomRoadGenerator;
    for rear in [RearModel::Pade1, RearModel::ExactDelay] {
        let mut road = RandomRoad::paper2018();
        road.rear = rear;
        let mut s = scenario(RoadSpec::Random(road), ControllerSpec::Passive, 2.0);
        s.settings.discard = 0.0;
        s.settings.history = Some(HistoryPlan::whole_run(1));
        let h = run(&s).history.unwrap();
        let p = &s.vehicle;
        let mut generator = RandomRoadGenerator::new(
            &road,
            s.speed,
            p.wheelbase(),
            p.front_track,
            s.settings.step,
            s.settings.seed,
        );
        for z in &h.road {
            let g = generator.heights();
            for i in 0..4 {
                assert!(
                    (z[i] - g[i]).abs() <= 1e-12 * (1.0 + g[i].abs()),
                    "{z:?} vs {g:?}"
                );
            }
            generator.advance();
        }
        assert!(h.road.last().unwrap()[2].abs() > 0.0);
    }
}

#[test]
fn long_simulations_agree_with_the_lyapunov_solution() {
    use fcl_runtime::analysis::stationary_rms;
    for controller in [
        ControllerSpec::Passive,
        ControllerSpec::Skyhook { c_sky: 3000.0 },
        ControllerSpec::Pid(PidGains::paper2018()),
    ] {
        let s = scenario(paper_road(), controller, 1000.0);
        let exact = stationary_rms(&s).expect("linear scenario");
        let sim = run(&s).metrics;
        println!("{}: exact {exact:?}\n  sim {sim:?}", s.controller.name());
        let pairs = [
            (sim.vertical_accel_rms, exact.vertical_accel),
            (sim.pitch_accel_rms, exact.pitch_accel),
            (sim.roll_accel_rms, exact.roll_accel),
            (
                sim.weighted_vertical_accel_rms,
                exact.weighted_vertical_accel,
            ),
            (sim.corners[0].deflection_rms, exact.deflection[0]),
            (sim.corners[2].tyre_load_rms, exact.tyre_load[2]),
        ];
        for (got, want) in pairs {
            assert!(
                rel(got, want) < 0.03,
                "{}: sim {got} vs exact {want}",
                s.controller.name()
            );
        }
        if s.controller.name() != "passive" {
            assert!(rel(sim.corners[3].force_rms, exact.force[3]) < 0.03);
        }
    }
}

#[test]
fn iso_classes_and_noise_conventions() {
    use fcl_runtime::road::{IsoClass, NoiseConvention, Roughness};
    let classes = [
        IsoClass::A,
        IsoClass::B,
        IsoClass::C,
        IsoClass::D,
        IsoClass::E,
        IsoClass::F,
        IsoClass::G,
        IsoClass::H,
    ];
    for (k, c) in classes.iter().enumerate() {
        assert!(rel(c.gq(), 16e-6 * 4f64.powi(k as i32)) < 1e-15);
    }
    assert_eq!(Roughness::Class(IsoClass::C).gq(), 256e-6);
    // The Simulink convention equals the ISO one when the noise power is 1/(2v).
    let mut road = RandomRoad::paper2018();
    let iso = road.displacement_variance(20.0);
    road.noise = NoiseConvention::SimulinkBandLimited {
        noise_power: 1.0 / 40.0,
    };
    assert!(rel(road.displacement_variance(20.0), iso) < 1e-12);
    let p = VehicleParams::paper2018();
    let mut s = scenario(RoadSpec::Random(road), ControllerSpec::Passive, 1.0);
    s.settings.discard = 0.0;
    s.settings.history = Some(HistoryPlan::whole_run(1));
    let simulink = run(&s).history.unwrap();
    // Same seed, same filter: the two conventions give the same road at that noise power.
    let mut generator = fcl_runtime::road::RandomRoadGenerator::new(
        &RandomRoad::paper2018(),
        20.0,
        p.wheelbase(),
        p.front_track,
        s.settings.step,
        s.settings.seed,
    );
    for z in &simulink.road {
        let g = generator.heights();
        assert!((z[0] - g[0]).abs() <= 1e-12 * (1.0 + g[0].abs()));
        generator.advance();
    }
}

#[test]
fn lateral_models_set_the_track_correlation() {
    use fcl_runtime::road::{LateralModel, RandomRoadGenerator};
    let p = VehicleParams::paper2018();
    for (lateral, want) in [
        (LateralModel::Identical, 1.0),
        (LateralModel::Independent, 0.0),
        (LateralModel::Coherence(0.36), 0.6),
    ] {
        let mut road = RandomRoad::paper2018();
        road.lateral = lateral;
        // 8000 s: the correlation estimate's standard error is about 0.01.
        let mut g = RandomRoadGenerator::new(&road, 20.0, p.wheelbase(), p.front_track, 2e-3, 3);
        let (mut ll, mut rr, mut lr) = (0.0, 0.0, 0.0);
        for _ in 0..4_000_000 {
            g.advance();
            let z = g.heights();
            ll += z[0] * z[0];
            rr += z[1] * z[1];
            lr += z[0] * z[1];
        }
        let corr = lr / (ll * rr).sqrt();
        println!("{lateral:?}: correlation {corr}");
        assert!((corr - want).abs() < 0.05, "{lateral:?}: {corr}");
    }
}

#[test]
fn sine_road_and_history_and_progress() {
    let mut s = scenario(sine_road(2.0), ControllerSpec::Passive, 2.0);
    s.settings.discard = 0.0;
    s.settings.history = Some(HistoryPlan::whole_run(4));
    let mut calls = Vec::new();
    let result = simulate(&s, &mut |p| calls.push(p.fraction)).unwrap();
    let h = result.history.unwrap();
    assert_eq!(h.time.len(), 1000);
    assert!((h.time[1] - 4.0 * s.settings.step).abs() < 1e-15);
    let peak = h.road.iter().map(|z| z[0].abs()).fold(0.0, f64::max);
    assert!(rel(peak, 0.01) < 1e-3, "amplitude {peak}");
    // Left only: the right track is flat; the rear left lags by L/v.
    assert!(h.road.iter().all(|z| z[1] == 0.0 && z[2] == 0.0));
    assert!(calls.len() >= 99 && calls.len() <= 101);
    assert!(calls.windows(2).all(|w| w[0] < w[1]));
    assert!((calls.last().unwrap() - 1.0).abs() < 1e-12);
}

/// `y = k · input[0]`: a fuzzy "controller" that is really a proportional one.
#[derive(Clone)]
struct Linear(f64);

impl Evaluator for Linear {
    fn n_inputs(&self) -> usize {
        2
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        outputs[0] = self.0 * inputs[0];
    }
    fn boxed_clone(&self) -> Box<dyn Evaluator> {
        Box::new(self.clone())
    }
}

#[test]
fn fuzzy_force_with_a_linear_map_is_skyhook_and_clamps_its_inputs() {
    use fcl_runtime::control::FuzzyForce;
    let fuzzy = |range: f64| {
        ControllerSpec::Fuzzy(FuzzyForce {
            evaluator: Box::new(Linear(1.0)),
            scaling: InputScaling {
                k_e: 10.0,
                k_ec: 1.0,
                input_range: (-range, range),
            },
            output_scale: 300.0,
        })
    };
    let sky = run(&scenario(
        paper_road(),
        ControllerSpec::Skyhook { c_sky: 3000.0 },
        20.0,
    ));
    let wide = run(&scenario(paper_road(), fuzzy(1e9), 20.0));
    assert!(
        rel(
            wide.metrics.vertical_accel_rms,
            sky.metrics.vertical_accel_rms
        ) < 1e-12
    );
    // Inputs clamped to ±0.3: the force never exceeds 300 · 0.3 = 90 N.
    let narrow = run(&scenario(paper_road(), fuzzy(0.3), 20.0));
    for c in &narrow.metrics.corners {
        assert!(c.force_peak <= 90.0 + 1e-9 && c.force_peak > 89.0, "{c:?}");
    }
}
