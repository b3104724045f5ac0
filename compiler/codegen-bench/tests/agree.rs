//! The forms the comparison bench times compute the same system, on the bench's own
//! points, so that the bench cannot silently compare different controllers:
//!
//! - exact centroid: generated C in `double` (every path: general, tables, unrolled) and
//!   the generated Rust equal the engine bit for bit (the backends' stated bound is 0);
//! - Centroid 100: generated C in `double` equals the generated Rust bit for bit (one plan,
//!   docs/backends.md), and both lie within the generator's stated bound of the engine;
//!   unrolled, within the engine's sampled sums' contract (`SAMPLED_SUMS_BOUND`);
//! - `float` C: within its stated bound of the engine;
//! - fuzzylite 6.0 on the FLL `fcl convert` writes: within the conformance suite's
//!   tolerance for FLL models (`fcl_compiler::conformance::FLD_TOLERANCE`) of the engine.

use fcl_codegen_bench::{Centroid, c, engine, points, points_f32};
use fcl_firmware_controller::{
    cog_exact_f64, cog_exact_f64_cells, cog_exact_f64_unrolled, exact_f64, exact_f64_cells,
    exact_f64_unrolled,
};
use fcl_runtime::fuzzy::Engine;

/// The engine's outputs at every point.
fn reference(engine: &mut Engine, pts: &[[f64; 2]]) -> Vec<[f64; 3]> {
    pts.iter()
        .map(|p| {
            let mut y = [0.0; 3];
            engine.evaluate(p, &mut y);
            y
        })
        .collect()
}

/// `form`'s outputs equal `want`'s bit for bit at every point.
fn assert_bits(
    name: &str,
    pts: &[[f64; 2]],
    want: &[[f64; 3]],
    form: impl Fn(&[f64; 2]) -> [f64; 3],
) {
    for (p, want) in pts.iter().zip(want) {
        let got = form(p);
        for o in 0..3 {
            assert_eq!(
                got[o].to_bits(),
                want[o].to_bits(),
                "{name}: output {o} at {p:?}: {} against {}",
                got[o],
                want[o]
            );
        }
    }
}

/// `got` lies within `bound` of `want` per output at every point, and is finite.
fn assert_within(
    name: &str,
    pts: &[[f64; 2]],
    want: &[[f64; 3]],
    got: &[[f64; 3]],
    bound: &[f64; 3],
) {
    for ((p, want), got) in pts.iter().zip(want).zip(got) {
        for o in 0..3 {
            assert!(
                got[o].is_finite() && (got[o] - want[o]).abs() <= bound[o],
                "{name}: output {o} at {p:?}: {} against the engine's {} (bound {:e})",
                got[o],
                want[o],
                bound[o]
            );
        }
    }
}

#[test]
fn exact_centroid_forms_equal_the_engine_bit_for_bit() {
    let pts = points();
    let want = reference(&mut engine(Centroid::Exact), &pts);
    assert_eq!(
        c::cog_exact_f64::BOUND,
        [0.0; 3],
        "the stated bound of f64 COG_EXACT"
    );
    assert_bits("c f64", &pts, &want, c::cog_exact_f64::evaluate);
    assert_bits(
        "c f64 cell plan",
        &pts,
        &want,
        c::cog_exact_f64_cells::evaluate,
    );
    assert_bits("rust f64", &pts, &want, cog_exact_f64::evaluate);
    assert_bits(
        "rust f64 cell plan",
        &pts,
        &want,
        cog_exact_f64_cells::evaluate,
    );
    assert_bits(
        "c f64 unrolled",
        &pts,
        &want,
        c::cog_exact_f64_unrolled::evaluate,
    );
    assert_bits(
        "rust f64 unrolled",
        &pts,
        &want,
        cog_exact_f64_unrolled::evaluate,
    );
}

#[test]
fn centroid_100_c_equals_the_generated_rust_and_both_are_within_the_bound() {
    let pts = points();
    let rust: Vec<[f64; 3]> = pts.iter().map(exact_f64::evaluate).collect();
    assert_bits("c f64", &pts, &rust, c::cog100_f64::evaluate);
    assert_bits(
        "c f64 cell plan",
        &pts,
        &rust,
        c::cog100_f64_cells::evaluate,
    );
    assert_bits("rust f64 cell plan", &pts, &rust, exact_f64_cells::evaluate);
    // The unrolled code sums its samples lane-wise (the engine's order), not as the
    // general path: C and Rust agree with each other, and with the engine within the sums'
    // contract.
    let unrolled: Vec<[f64; 3]> = pts.iter().map(exact_f64_unrolled::evaluate).collect();
    assert_bits(
        "c f64 unrolled",
        &pts,
        &unrolled,
        c::cog100_f64_unrolled::evaluate,
    );
    let want = reference(&mut engine(Centroid::Sampled100), &pts);
    assert_within("rust f64", &pts, &want, &rust, &c::cog100_f64::BOUND);
    // The outputs' range is [-1, 1], so the contract's scale is 1.
    let contract = [fcl_runtime::fuzzy::SAMPLED_SUMS_BOUND; 3];
    assert_within("rust f64 unrolled", &pts, &want, &unrolled, &contract);
}

#[test]
fn float_c_is_within_its_stated_bound_of_the_engine() {
    let pts = points();
    let pts32 = points_f32(&pts);
    let widen = |y: [f32; 3]| y.map(f64::from);
    // The engine at the points the float modules see (the f32-rounded inputs).
    let seen: Vec<[f64; 2]> = pts32.iter().map(|p| p.map(f64::from)).collect();
    for (centroid, name, evaluate, bound) in [
        (
            Centroid::Exact,
            "c f32 COG_EXACT",
            c::cog_exact_f32::evaluate as fn(&[f32; 2]) -> [f32; 3],
            c::cog_exact_f32::BOUND,
        ),
        (
            Centroid::Exact,
            "c f32 COG_EXACT cell plan",
            c::cog_exact_f32_cells::evaluate,
            c::cog_exact_f32_cells::BOUND,
        ),
        (
            Centroid::Sampled100,
            "c f32 COG",
            c::cog100_f32::evaluate,
            c::cog100_f32::BOUND,
        ),
        (
            Centroid::Sampled100,
            "c f32 COG cell plan",
            c::cog100_f32_cells::evaluate,
            c::cog100_f32_cells::BOUND,
        ),
        (
            Centroid::Exact,
            "c f32 COG_EXACT unrolled",
            c::cog_exact_f32_unrolled::evaluate,
            c::cog_exact_f32_unrolled::BOUND,
        ),
        (
            Centroid::Sampled100,
            "c f32 COG unrolled",
            c::cog100_f32_unrolled::evaluate,
            c::cog100_f32_unrolled::BOUND,
        ),
    ] {
        let want = reference(&mut engine(centroid), &seen);
        let got: Vec<[f64; 3]> = pts32.iter().map(|p| widen(evaluate(p))).collect();
        assert_within(name, &seen, &want, &got, &bound);
    }
}

#[cfg(fuzzylite)]
#[test]
fn fuzzylite_centroid_100_is_within_the_conformance_tolerance_of_the_engine() {
    use fcl_codegen_bench::PAPER_FLL;
    use fcl_codegen_bench::fuzzylite::Fuzzylite;
    use fcl_compiler::conformance::FLD_TOLERANCE;
    let pts = points();
    let want = reference(&mut engine(Centroid::Sampled100), &pts);
    let mut fl = Fuzzylite::<2, 3>::load(PAPER_FLL).expect("fuzzylite loads the paper's FLL");
    let got: Vec<[f64; 3]> = pts
        .iter()
        .map(|p| fl.evaluate(p).expect("fuzzylite evaluates"))
        .collect();
    assert_within("fuzzylite 6.0", &pts, &want, &got, &[FLD_TOLERANCE; 3]);
}

/// Without libfuzzylite the comparison is skipped (build.rs warned); under `CI=true`
/// build.rs fails instead, so this never passes silently there.
#[cfg(not(fuzzylite))]
#[test]
fn fuzzylite_centroid_100_is_within_the_conformance_tolerance_of_the_engine() {
    assert!(
        std::env::var("CI").map_or(true, |v| v != "true"),
        "libfuzzylite is missing, and CI=true"
    );
    eprintln!("fuzzylite comparison skipped: libfuzzylite was not found when this crate was built");
}
