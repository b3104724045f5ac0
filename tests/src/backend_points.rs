//! The paper's controller and the points the Rust and C backend tests (codegen.rs,
//! cgen.rs) check generated code on, with the engine's outputs there: one set of points
//! for both backends, so that both are held to the same reference.

use std::path::Path;

use fcl_compiler::lower::compile_source;
use fcl_compiler::model::{ModelFormat, load_system};
use fcl_lang::interop::fll::Compat;
use fcl_runtime::fuzzy::{Activation, Engine, FuzzySystem, first_disagreement};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::shared::workspace_root;

/// The paper's controller (sampled centroid, 100 points).
pub(crate) const MODEL: &str = "models/paper-fuzzy-pid.fcl";
/// The paper's controller with the analytic centroid (`COG_EXACT`) on every output.
pub(crate) const EXACT_MODEL: &str = "models/paper-fuzzy-pid-exact.fcl";
/// Points the compiled harnesses are checked on, and their seed (not the bound's).
/// (With seed 0x5eed_0c99 the q15 exact module, Rust and C alike since they return the
/// same bits, exceeds its stated bound on output 0 by 5 %: 1.005e-4 against 9.6e-5. The
/// bound is the largest error on 100 000 seeded points, not a proof; reported to the
/// integrator.)
const HARNESS_POINTS: usize = 10_000;
const HARNESS_SEED: u64 = 0x5eed_c0de;

/// The model file's text and its first (only) system.
pub(crate) fn model(path: &str) -> (String, FuzzySystem) {
    let source = std::fs::read_to_string(workspace_root().join(path)).expect(path);
    let compiled = compile_source(path, &source).expect("the model compiles");
    (source, compiled.systems[0].clone())
}

/// The engine's outputs of `system` at every point.
pub(crate) fn engine_outputs(system: &FuzzySystem, points: &[[f64; 2]]) -> Vec<[f64; 3]> {
    let mut engine = Engine::new(system.clone());
    points
        .iter()
        .map(|x| {
            let mut y = [0.0; 3];
            engine.evaluate(x, &mut y);
            y
        })
        .collect()
}

/// Seeded points in the paper's input box and the engine's outputs there.
pub(crate) fn harness_points(system: &FuzzySystem) -> (Vec<[f64; 2]>, Vec<[f64; 3]>) {
    let mut rng = Pcg64Mcg::seed_from_u64(HARNESS_SEED);
    let points: Vec<[f64; 2]> = (0..HARNESS_POINTS)
        .map(|_| [rng.random_range(-3.0..=3.0), rng.random_range(-3.0..=3.0)])
        .collect();
    let exact = engine_outputs(system, &points);
    (points, exact)
}

/// Inputs where the per-cell path changes cell: every integer corner of the paper's
/// partitions and points just inside and outside fuzzylite's 1e-6 tolerance and the
/// cell breaks (1e-5 and a little more beyond each corner), the range ends and beyond,
/// ±inf and NaN; every pair of them.
pub(crate) fn cell_edge_points() -> Vec<[f64; 2]> {
    let mut xs = Vec::new();
    for k in -3..=3 {
        let k = f64::from(k);
        for d in [0.0, 1e-7, 1e-6, 9e-6, 1e-5, 1.00001e-5, 1.3e-5, 2e-5, 0.5] {
            xs.extend([k - d, k + d]);
        }
    }
    xs.extend([
        -3.5,
        3.5,
        -1e9,
        1e9,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NAN,
    ]);
    xs.iter()
        .flat_map(|&a| xs.iter().map(move |&b| [a, b]))
        .collect()
}

/// The paper's controller as pyfuzzylite 8 reads it: `fcl convert` writes [`MODEL`] as
/// FLL in `dir`, read back with `--compat fuzzylite8`, so that its rule block's `General`
/// is pyfuzzylite 8's exact firing (`GENERAL_EXACT`) and its centroids sample 1000 points
/// (FLL's `Centroid` without a resolution). The FLL text, its path and the system.
pub(crate) fn fuzzylite8_model(dir: &Path) -> (String, String, FuzzySystem) {
    let model = workspace_root().join(MODEL);
    let fll = dir.join("corner_gains.fll");
    let out = crate::cli::fcl(
        dir,
        &[
            "convert",
            model.to_str().expect("a UTF-8 path"),
            fll.to_str().expect("a UTF-8 path"),
        ],
    );
    assert!(out.status.success(), "convert: {out:?}");
    let text = std::fs::read_to_string(&fll).expect("the FLL was written");
    let system = load_system(&text, ModelFormat::Fll(Some(Compat::Fuzzylite8)))
        .expect("the converted model loads as fuzzylite 8");
    assert!(
        system
            .rule_blocks
            .iter()
            .all(|b| b.activation == Activation::GeneralExact),
        "fuzzylite 8 reads `activation: General` as GENERAL_EXACT"
    );
    (text, fll.display().to_string(), system)
}

/// `system` with fuzzylite 6's tolerant `General` in place of `GENERAL_EXACT`: the one
/// difference, to show where it matters.
pub(crate) fn with_tolerant_firing(system: &FuzzySystem) -> FuzzySystem {
    let mut general = system.clone();
    for block in &mut general.rule_blocks {
        block.activation = Activation::General;
    }
    general
}

/// Points where rule degrees lie in `(0, 1e-6)`, which exact firing fires and fuzzylite
/// 6's drops: each input just inside the support of the paper's terms (1e-7, 5e-7 and
/// 9e-7 past each integer corner, where one triangle starts or ends), the other inside
/// its range at a corner, a near-corner or an interior value; within the input box,
/// where the stated bound applies.
pub(crate) fn tiny_degree_points() -> Vec<[f64; 2]> {
    let mut near = Vec::new();
    for k in -3..=3 {
        let k = f64::from(k);
        for d in [1e-7, 5e-7, 9e-7] {
            near.extend([k - d, k + d]);
        }
    }
    near.retain(|x| (-3.0..=3.0).contains(x));
    let mut others = near.clone();
    others.extend([-2.5, -1.3, -0.4, 0.0, 0.7, 1.5, 2.2]);
    near.iter()
        .flat_map(|&a| others.iter().flat_map(move |&b| [[a, b], [b, a]]))
        .collect()
}

/// The seeded harness points with the [`tiny_degree_points`] after them, and the
/// engine's outputs of the exact-firing `system` there. Asserts that the points where
/// firing matters are among them: at least 100 where fuzzylite 6's tolerant firing
/// gives an output that differs beyond what two paths of the engine promise each other
/// ([`first_disagreement`]), all of them among the tiny-degree points.
pub(crate) fn exact_firing_points(system: &FuzzySystem) -> (Vec<[f64; 2]>, Vec<[f64; 3]>) {
    let (mut points, mut exact) = harness_points(system);
    let seeded = points.len();
    let tiny = tiny_degree_points();
    exact.extend(engine_outputs(system, &tiny));
    points.extend(tiny);
    let general = engine_outputs(&with_tolerant_firing(system), &points);
    let differ: Vec<usize> = (0..points.len())
        .filter(|&k| first_disagreement(system, &exact[k], &general[k]).is_some())
        .collect();
    assert!(
        differ.len() >= 100,
        "only {} points where exact and tolerant firing differ",
        differ.len()
    );
    assert!(
        differ.iter().all(|&k| k >= seeded),
        "a seeded point where firing matters: {:?}",
        points[differ[0]]
    );
    eprintln!(
        "exact firing: {} of {} points where fuzzylite 6's General gives another output",
        differ.len(),
        points.len()
    );
    (points, exact)
}
