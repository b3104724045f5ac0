//! The LQ ride-comfort limit of every random road and speed of some experiments, as the
//! lines `fcl reproduce` prints beside Table 3 (`fcl frontier` places each controller).
//!
//! Here rather than in `fcl-lq`: the computation is already the library's
//! ([`fcl_lq::equal_constraints`]); what is left is presentation (the lines, their number
//! format) and gathering the cells from `fcl_experiment::Experiment`s, a type `fcl-lq`
//! does not depend on and should not (it works on a vehicle, a road and a speed).

use fcl_experiment::Experiment;
use fcl_runtime::road::{RandomRoad, RoadSpec};
use fcl_runtime::vehicle::VehicleParams;
use rayon::prelude::*;

/// One random road and speed of an experiment, with owned copies of what its LQ limit
/// needs, so that it can be solved on another thread while the simulations run.
pub struct LqCell {
    road: String,
    vehicle: VehicleParams,
    random: RandomRoad,
    speed: f64,
}

/// Every random road and speed of `experiments`, in grid order.
pub fn lq_cells(experiments: &[Experiment]) -> Vec<LqCell> {
    let mut cells = Vec::new();
    for e in experiments {
        for road in &e.roads {
            let RoadSpec::Random(r) = &road.value else {
                continue;
            };
            for &speed in &e.speeds {
                cells.push(LqCell {
                    road: road.name.clone(),
                    vehicle: e.vehicle.value.clone(),
                    random: *r,
                    speed,
                });
            }
        }
    }
    cells
}

/// The LQ limit of each cell, as lines for `fcl reproduce` to print beside Table 3 (the
/// equal-constraints headline only; see `fcl frontier` for each controller's distance to
/// it). The optima are independent: they are solved in parallel and printed in order.
pub fn lq_limit_summary(cells: &[LqCell], force_rms: f64) -> String {
    let out: String = cells
        .par_iter()
        .map(|c| {
            let LqCell {
                road,
                vehicle,
                random,
                speed,
            } = c;
            match fcl_lq::equal_constraints(vehicle, random, *speed, force_rms) {
                Ok(eq) => format!(
                    "  {road} at {speed} m/s: vertical {:.4} m/s^2 ({:+.1}% vs passive {:.4}); \
                     duality gap {:.1e}, max constraint violation {:+.1e}\n",
                    eq.optimum.vertical(),
                    100.0 * -eq.vertical_reduction(),
                    eq.passive.body[0],
                    eq.optimum.duality_gap,
                    eq.optimum.max_violation,
                ),
                Err(err) => format!("  {road} at {speed} m/s: no LQ limit ({err})\n"),
            }
        })
        .collect::<Vec<_>>()
        .concat();
    if out.is_empty() {
        return out;
    }
    format!(
        "LQ limit (linear full-information feedback; pitch, roll, every travel and tyre load \
         <= passive, every force RMS <= {force_rms} N; `fcl frontier` places each controller):\n{out}"
    )
}
