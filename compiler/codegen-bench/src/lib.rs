//! The paper's controller (models/paper-fuzzy-pid.fcl) in every form fcl produces or
//! compares with, behind one interface per form, for `benches/compare.rs` and the
//! agreement test (`tests/agree.rs`): the exact engine ([`engine`]), the generated C
//! ([`c`], compiled by build.rs), and fuzzylite 6.0 through a C++ shim ([`fuzzylite`],
//! only when build.rs found libfuzzylite). The generated Rust is the firmware example's
//! (`fcl_firmware_controller`), so this crate measures the modules that example flies.
//!
//! Every case is run on the same [`points`].

use std::path::PathBuf;

use fcl_runtime::fuzzy::Engine;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

#[cfg(fuzzylite)]
pub mod fuzzylite;

/// How many input points each bench iteration evaluates.
pub const POINTS: usize = 1024;

/// The seed of [`points`] (the runtime's engine bench, runtime/benches/fuzzy.rs, uses it
/// too).
pub const SEED: u64 = 2018;

/// [`POINTS`] seeded random points of the input box [-3, 3]² (`e`, `ec`).
pub fn points() -> Vec<[f64; 2]> {
    let mut rng = Pcg64Mcg::seed_from_u64(SEED);
    (0..POINTS)
        .map(|_| {
            [
                rng.random::<f64>() * 6.0 - 3.0,
                rng.random::<f64>() * 6.0 - 3.0,
            ]
        })
        .collect()
}

/// [`POINTS`] points of a slowly varying trajectory through the input box: a Lissajous
/// curve (`e = 2.9 sin(3 u)`, `ec = 2.9 sin(2 u + 1)`, `u` one turn over the points), so
/// that consecutive points mostly share their pair of cells, as a controller's inputs do
/// from one sample to the next; the unrolled path's dispatch is then predicted, where on
/// the random [`points`] it is not.
pub fn trajectory() -> Vec<[f64; 2]> {
    (0..POINTS)
        .map(|i| {
            let u = std::f64::consts::TAU * i as f64 / POINTS as f64;
            [2.9 * (3.0 * u).sin(), 2.9 * (2.0 * u + 1.0).sin()]
        })
        .collect()
}

/// The two model files the forms are built from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Centroid {
    /// models/paper-fuzzy-pid-exact.fcl: the analytic centroid (`COG_EXACT`).
    Exact,
    /// models/paper-fuzzy-pid.fcl: the paper's sampled centroid, 100 points (`COG`).
    Sampled100,
}

impl Centroid {
    /// The model file under models/.
    pub fn model_file(self) -> &'static str {
        match self {
            Centroid::Exact => "paper-fuzzy-pid-exact.fcl",
            Centroid::Sampled100 => "paper-fuzzy-pid.fcl",
        }
    }
}

/// The workspace's models/ folder.
pub fn models_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models")
}

/// The exact engine of the model, lowered from its file as `fcl eval` lowers it (with its
/// per-cell plan when the system qualifies, as `Engine::new` builds it).
///
/// # Panics
/// If the model file cannot be read or does not compile (a broken checkout).
pub fn engine(centroid: Centroid) -> Engine {
    let file = centroid.model_file();
    let path = models_dir().join(file);
    let source =
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let system = fcl_compiler::lower::compile_source(file, &source)
        .unwrap_or_else(|d| panic!("{file} does not compile: {d:?}"))
        .systems
        .remove(0);
    Engine::new(system)
}

/// models/paper-fuzzy-pid.fcl as FLL, written by build.rs as `fcl convert` writes it. Its
/// outputs say `defuzzifier: Centroid` with no resolution, which fuzzylite reads as its
/// default, 100: the model's (tests/agree.rs would see another resolution's error).
pub const PAPER_FLL: &str = include_str!(concat!(env!("OUT_DIR"), "/paper-fuzzy-pid.fll"));

/// The generated C modules (build.rs): `cog_exact_*` from models/paper-fuzzy-pid-exact.fcl,
/// `cog100_*` from models/paper-fuzzy-pid.fcl, in `f64` and `f32`, `*_cells` with the
/// per-cell plan. Each has `evaluate` and the generator's stated `BOUND`.
pub mod c {
    include!(concat!(env!("OUT_DIR"), "/c_modules.rs"));
}

/// The points in `f32`, for the `float` modules.
pub fn points_f32(points: &[[f64; 2]]) -> Vec<[f32; 2]> {
    points.iter().map(|p| p.map(|v| v as f32)).collect()
}
