//! Software in the loop: the fuzzy-PID rows of Table 3 with generated gain schedulers
//! equal the interpreted ones. Runs are shortened to 4 s (transient included) to keep the
//! test fast; the comparison is paired (same roads, same seeds), so it needs no
//! statistical margin.
//!
//! The exact `f64` module computes the engine's sampled centroid at the same points; only
//! the order of its sums differs (a few ulps per call), so its Table 3 equals the
//! interpreted one to 1e-9 relative. Q16.16 differs from the engine by its measured bound (about
//! 1e-4 on a gain increment scaled by α), which must move no RMS by more than 1 %; so must
//! the table strategy (65×65, bound about 0.1 on an increment, but only near the few
//! places where the sampled centroid jumps).

use fcl_firmware_controller::{Firmware, Row, table3};

const DURATION: f64 = 4.0;

/// Asserts the relative bound and returns the largest relative difference seen.
fn compare(firmware: Firmware, relative: f64) -> f64 {
    let mut largest = 0.0f64;
    let reference = table3(Firmware::Interpreted, Some(DURATION));
    let generated = table3(firmware, Some(DURATION));
    assert_eq!(reference.len(), 6, "three inputs × two speeds");
    assert_eq!(generated.len(), reference.len());
    for (want, got) in reference.iter().zip(&generated) {
        let Row { label, rms } = want;
        assert_eq!(label, &got.label);
        for (k, (&g, &w)) in got.rms.iter().zip(rms).enumerate() {
            let err = (g - w).abs() / w.abs();
            largest = largest.max(err);
            assert!(
                err <= relative,
                "{firmware:?} {} {} m/s metric {k}: {g} vs interpreted {w} (relative {err:e})",
                label.input.name(),
                label.speed,
            );
        }
    }
    largest
}

#[test]
fn exact_f64_equals_the_interpreted_table3() {
    compare(Firmware::ExactF64, 1e-9);
}

#[test]
fn fixed_point_is_within_one_percent_of_the_interpreted_table3() {
    let largest = compare(Firmware::ExactQ16, 0.01);
    // Not bit-identical: the fixed-point module, not the engine, was in the loop.
    assert!(largest > 0.0, "q16.16 run identical to the interpreted one");
    eprintln!("q16.16: largest relative difference {largest:e}");
}

#[test]
fn table_strategy_is_within_one_percent_of_the_interpreted_table3() {
    let largest = compare(Firmware::Table65, 0.01);
    assert!(largest > 0.0, "table run identical to the interpreted one");
    eprintln!("table 65: largest relative difference {largest:e}");
}

#[test]
fn generated_module_agrees_with_the_engine_at_a_point() {
    use fcl_compiler::lower::compile_source;
    use fcl_runtime::fuzzy::Engine;
    let path = fcl_firmware_controller::models_dir().join("paper-fuzzy-pid.fcl");
    let source = std::fs::read_to_string(path).unwrap();
    let system = compile_source("paper-fuzzy-pid.fcl", &source)
        .unwrap()
        .systems
        .remove(0);
    let mut engine = Engine::new(system);
    let mut y = [0.0; 3];
    for x in [[0.3, -1.7], [-3.0, 3.0], [2.2, 0.05]] {
        engine.evaluate(&x, &mut y);
        let got = fcl_firmware_controller::exact_f64::evaluate(&x);
        for (g, w) in got.iter().zip(&y) {
            assert!(
                (g - w).abs() <= 1e-14,
                "at {x:?}: generated {got:?}, engine {y:?}"
            );
        }
    }
}

#[test]
fn generated_analytic_centroid_agrees_with_the_engine_on_a_grid() {
    use fcl_compiler::lower::compile_source;
    use fcl_runtime::fuzzy::Engine;
    let path = fcl_firmware_controller::models_dir().join("paper-fuzzy-pid-exact.fcl");
    let source = std::fs::read_to_string(path).unwrap();
    let system = compile_source("paper-fuzzy-pid-exact.fcl", &source)
        .unwrap()
        .systems
        .remove(0);
    let mut engine = Engine::new(system);
    let mut y = [0.0; 3];
    let mut worst = 0.0f64;
    // 61 x 61 points over the input box, term corners (multiples of 1) included.
    for i in 0..=60 {
        for j in 0..=60 {
            let x = [-3.0 + 0.1 * i as f64, -3.0 + 0.1 * j as f64];
            engine.evaluate(&x, &mut y);
            let got = fcl_firmware_controller::cog_exact_f64::evaluate(&x);
            for (g, w) in got.iter().zip(&y) {
                worst = worst.max((g - w).abs());
                assert!(
                    (g - w).abs() <= 1e-14,
                    "at {x:?}: generated {got:?}, engine {y:?}"
                );
            }
        }
    }
    eprintln!("COG_EXACT f64: worst difference from the engine on the grid {worst:e}");
}
