//! Software in the loop: the paper's fuzzy gain scheduler (models/paper-fuzzy-pid.fcl)
//! compiled to `no_std` Rust by `build.rs`, wrapped as an [`Evaluator`] and flown in the
//! 7-DOF car on the paper's Table 3 experiments (models/paper2018.fcl), so that the
//! firmware's code is tested against the same experiment as the interpreted model.
//!
//! The generated modules are the ones `fcl compile --target rust` writes; see README.md.

use std::path::PathBuf;

use fcl_experiment::program;
use fcl_experiment::run::{CellLabel, run_all};
use fcl_experiment::{Experiment, SourceLoader};
use fcl_runtime::control::ControllerSpec;
use fcl_runtime::evaluator::Evaluator;

/// The exact strategy in `f64`: the engine's numbers to a few ulps.
#[allow(clippy::all, clippy::pedantic, dead_code)]
pub mod exact_f64 {
    include!(concat!(env!("OUT_DIR"), "/exact_f64.rs"));
}

/// The exact strategy in Q16.16 fixed point, for cores without an FPU.
#[allow(clippy::all, clippy::pedantic, dead_code)]
pub mod exact_q16_16 {
    include!(concat!(env!("OUT_DIR"), "/exact_q16_16.rs"));
}

/// The table strategy in `f64`: a uniform 65×65 grid, interpolated bilinearly.
#[allow(clippy::all, clippy::pedantic, dead_code)]
pub mod table65_f64 {
    include!(concat!(env!("OUT_DIR"), "/table65_f64.rs"));
}

/// The paper's controller with the analytic centroid (models/paper-fuzzy-pid-exact.fcl,
/// `COG_EXACT`), exact strategy in `f64`: the engine's exact centroid to a few ulps.
#[allow(clippy::all, clippy::pedantic, dead_code)]
pub mod cog_exact_f64 {
    include!(concat!(env!("OUT_DIR"), "/cog_exact_f64.rs"));
}

/// [`exact_f64`] with the per-cell plan (`fcl compile --cell-plan`): the same numbers,
/// faster, about 78 kB more tables.
#[allow(clippy::all, clippy::pedantic, dead_code)]
pub mod exact_f64_cells {
    include!(concat!(env!("OUT_DIR"), "/exact_f64_cells.rs"));
}

/// [`cog_exact_f64`] with the per-cell plan (`fcl compile --cell-plan`).
#[allow(clippy::all, clippy::pedantic, dead_code)]
pub mod cog_exact_f64_cells {
    include!(concat!(env!("OUT_DIR"), "/cog_exact_f64_cells.rs"));
}

/// [`exact_f64`] with the per-cell plan unrolled (`fcl compile --unroll`): the same
/// numbers, straight-line code per pair of wide cells instead of the tables.
#[allow(clippy::all, clippy::pedantic, dead_code)]
pub mod exact_f64_unrolled {
    include!(concat!(env!("OUT_DIR"), "/exact_f64_unrolled.rs"));
}

/// [`cog_exact_f64`] with the per-cell plan unrolled (`fcl compile --unroll`).
#[allow(clippy::all, clippy::pedantic, dead_code)]
pub mod cog_exact_f64_unrolled {
    include!(concat!(env!("OUT_DIR"), "/cog_exact_f64_unrolled.rs"));
}

/// Which generated controller stands in for the interpreted `corner_gains`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Firmware {
    /// The exact engine itself (the reference).
    Interpreted,
    /// [`exact_f64`].
    ExactF64,
    /// [`exact_q16_16`], converted at the boundary (inputs rounded to 2^-16).
    ExactQ16,
    /// [`table65_f64`].
    Table65,
}

/// A generated `evaluate` behind the runtime's evaluator trait.
#[derive(Clone, Copy, Debug)]
pub struct GeneratedGains {
    firmware: Firmware,
}

impl GeneratedGains {
    /// The evaluator of a generated module (not [`Firmware::Interpreted`]).
    pub fn new(firmware: Firmware) -> Self {
        assert_ne!(
            firmware,
            Firmware::Interpreted,
            "the engine is not generated"
        );
        GeneratedGains { firmware }
    }
}

impl Evaluator for GeneratedGains {
    fn n_inputs(&self) -> usize {
        exact_f64::INPUTS.len()
    }

    fn n_outputs(&self) -> usize {
        exact_f64::OUTPUTS.len()
    }

    fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        let x = [inputs[0], inputs[1]];
        let y = match self.firmware {
            Firmware::ExactF64 | Firmware::Interpreted => exact_f64::evaluate(&x),
            Firmware::Table65 => table65_f64::evaluate(&x),
            Firmware::ExactQ16 => {
                let q = x.map(|v| (v * 65536.0).round() as i32);
                exact_q16_16::evaluate(&q).map(|v| f64::from(v) / 65536.0)
            }
        };
        outputs.copy_from_slice(&y);
    }

    fn boxed_clone(&self) -> Box<dyn Evaluator> {
        Box::new(*self)
    }
}

struct ModelsDir(PathBuf);

impl SourceLoader for ModelsDir {
    fn load(&self, path: &str) -> std::io::Result<String> {
        std::fs::read_to_string(self.0.join(path))
    }
}

/// The workspace's `models/` folder.
pub fn models_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models")
}

/// The Table 3 experiments of models/paper2018.fcl with only the fuzzy-PID controller,
/// each run shortened to `duration` seconds (`None` keeps the model's), and the
/// fuzzy-PID's gain scheduler replaced by `firmware` on every corner.
pub fn experiments(firmware: Firmware, duration: Option<f64>) -> Vec<Experiment> {
    let dir = models_dir();
    let source = std::fs::read_to_string(dir.join("paper2018.fcl")).expect("models/paper2018.fcl");
    let mut program = program::load("paper2018.fcl", &source, &ModelsDir(dir))
        .unwrap_or_else(|files| panic!("paper2018.fcl does not load: {files:?}"));
    for e in &mut program.experiments {
        if let Some(d) = duration {
            e.settings.duration = d;
            e.settings.discard = e.settings.discard.min(d / 2.0);
        }
        e.controllers
            .retain(|c| matches!(c.value, ControllerSpec::FuzzyPid(_)));
        if firmware != Firmware::Interpreted {
            for c in &mut e.controllers {
                if let ControllerSpec::FuzzyPid(pid) = &mut c.value {
                    pid.evaluator = Box::new(GeneratedGains::new(firmware));
                }
            }
        }
    }
    program.experiments
}

/// One Table 3 row: which cell, and its (vertical, pitch, roll) acceleration RMS.
#[derive(Clone, Debug)]
pub struct Row {
    /// The cell.
    pub label: CellLabel,
    /// `(z̈_s, θ̈, φ̈)` RMS.
    pub rms: [f64; 3],
}

/// Runs the fuzzy-PID cells of Table 3 with `firmware` on each corner.
pub fn table3(firmware: Firmware, duration: Option<f64>) -> Vec<Row> {
    run_all(&experiments(firmware, duration), None, &|_, _| {})
        .into_iter()
        .map(|r| {
            let m = r
                .outcome
                .unwrap_or_else(|e| panic!("{:?} failed: {e:?}", r.label))
                .0;
            Row {
                label: r.label,
                rms: [m.vertical_accel_rms, m.pitch_accel_rms, m.roll_accel_rms],
            }
        })
        .collect()
}
