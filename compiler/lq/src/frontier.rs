//! The `fcl frontier` report for one road and speed: the equal-constraints headline,
//! every controller's frontier value by dominance, and the trade-off curve.
//!
//! All limits are over linear full-information state feedback with RMS values from the
//! closed-loop covariance ([`super::constrained`]). A controller's own values come from
//! the caller (the Lyapunov analysis for linear laws, a simulation for fuzzy ones).

use rayon::prelude::*;

use super::constrained::{DEFAULT_TOLERANCE, Limits, Optimum, constrained_optimum};
use super::plant::LqPlant;
use super::synthesis::{LoopRms, closed_loop_rms};
use super::{EqualConstraints, LqError, equal_constraints_on};

/// Where a controller's own values come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// Exact, from the closed loop's Lyapunov equation (linear laws).
    Lyapunov,
    /// Estimated from a simulation (nonlinear laws); carries sampling error.
    Simulation,
}

impl Source {
    /// `lyapunov` or `simulation`, for tables and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Source::Lyapunov => "lyapunov",
            Source::Simulation => "simulation",
        }
    }
}

/// One controller's place relative to the frontier.
#[derive(Debug, Clone)]
pub struct ControllerReport {
    /// The CONTROLLER block's name.
    pub name: String,
    /// Its own RMS values.
    pub values: LoopRms,
    /// Where they come from.
    pub source: Source,
    /// Largest corner suspension deflection RMS over the passive one.
    pub travel_ratio_max: f64,
    /// Largest corner dynamic tyre load RMS over the passive one.
    pub tyre_ratio_max: f64,
    /// The smallest body vertical RMS of an LQ controller no worse on any other metric
    /// (m/s²), with the optimum it comes from; `Err` says why there is none.
    pub frontier: Result<Frontier, LqError>,
}

/// A controller's frontier value.
#[derive(Debug, Clone)]
pub struct Frontier {
    /// Body vertical RMS (m/s²).
    pub vertical: f64,
    /// The constrained optimum behind it; `None` for a controller without any force,
    /// which only the passive car (zero gain) matches.
    pub optimum: Option<Optimum>,
}

impl ControllerReport {
    /// `(passive − own) / (passive − frontier)`: the share of the attainable reduction the
    /// controller achieves; `None` when nothing is attainable (no frontier, or a frontier
    /// equal to passive).
    pub fn fraction_of_attainable(&self, passive_vertical: f64) -> Option<f64> {
        let f = self.frontier.as_ref().ok()?;
        let attainable = passive_vertical - f.vertical;
        (attainable > 1e-12 * passive_vertical)
            .then(|| (passive_vertical - self.values.body[0]) / attainable)
    }
}

/// Which allowance a trade-off curve point varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sweep {
    /// Suspension travel allowance, as a factor on every corner's passive RMS; force at
    /// the headline allowance.
    Travel,
    /// Force RMS allowance; travel at passive.
    Force,
}

impl Sweep {
    /// `travel` or `force`, for CSV.
    pub fn name(self) -> &'static str {
        match self {
            Sweep::Travel => "travel",
            Sweep::Force => "force",
        }
    }
}

/// One point of the trade-off curve.
#[derive(Debug, Clone)]
pub struct CurvePoint {
    /// Which allowance varies.
    pub sweep: Sweep,
    /// Travel allowance as a factor on passive.
    pub travel_factor: f64,
    /// Force RMS allowance (N).
    pub force_rms: f64,
    /// The optimum, or why there is none (e.g. infeasible).
    pub optimum: Result<Optimum, LqError>,
}

/// One point of the sweep that traces the trade-off curve: the allowances of one
/// constrained LQ problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    /// Which allowance varies along this part of the sweep.
    pub sweep: Sweep,
    /// Travel allowance as a factor on passive.
    pub travel_factor: f64,
    /// Force RMS allowance (N).
    pub force_rms: f64,
}

/// A controller's own RMS values on one road and speed, to be placed against the LQ
/// limit, and how they were found.
#[derive(Debug, Clone)]
pub struct OwnValues {
    /// The controller's name.
    pub name: String,
    /// Its RMS values.
    pub values: LoopRms,
    /// Lyapunov analysis or simulation.
    pub source: Source,
}

/// The report of one road and speed.
#[derive(Debug, Clone)]
pub struct CellReport {
    /// The equal-constraints headline (with the passive values).
    pub equal: EqualConstraints,
    /// One entry per controller, in the order given.
    pub controllers: Vec<ControllerReport>,
    /// The trade-off curve: the travel sweep, then the force sweep.
    pub curve: Vec<CurvePoint>,
}

/// The default sweep: travel 0.6×..1.5× passive, force 250..3000 N, ten points each.
pub fn default_sweep(force_rms: f64) -> Vec<SweepPoint> {
    let n = 10;
    let lerp = |a: f64, b: f64, i: usize| a + (b - a) * i as f64 / (n - 1) as f64;
    (0..n)
        .map(|i| SweepPoint {
            sweep: Sweep::Travel,
            travel_factor: lerp(0.6, 1.5, i),
            force_rms,
        })
        .chain((0..n).map(|i| force_point(lerp(250.0, 3000.0, i))))
        .collect()
}

/// A point of the force sweep: travel at passive, force allowance `force_rms`.
fn force_point(force_rms: f64) -> SweepPoint {
    SweepPoint {
        sweep: Sweep::Force,
        travel_factor: 1.0,
        force_rms,
    }
}

/// The default sweep with the force range widened to cover `forces` (each controller's
/// largest actuator force RMS, N): from 0.8× the smallest non-zero one (if below 250 N) to
/// 1.1× the largest (if above 3000 N), so that a plot of the curve spans every controller
/// placed on it.
pub fn sweep_covering(force_rms: f64, forces: &[f64]) -> Vec<SweepPoint> {
    let active = forces.iter().copied().filter(|f| f.is_finite() && *f > 0.0);
    let lo = active.clone().fold(250.0, |lo: f64, f| lo.min(0.8 * f));
    let hi = active.fold(3000.0, |hi: f64, f| hi.max(1.1 * f));
    let n = 10;
    let lerp = |a: f64, b: f64, i: usize| a + (b - a) * i as f64 / (n - 1) as f64;
    default_sweep(force_rms)
        .into_iter()
        .filter(|p| p.sweep == Sweep::Travel)
        .chain((0..n).map(|i| force_point(lerp(lo, hi, i))))
        .collect()
}

/// The smallest body vertical RMS of an LQ controller no worse than `values` on pitch,
/// roll, every corner's travel and tyre load and every force RMS.
pub fn dominance(
    plant: &LqPlant,
    values: &LoopRms,
    start: Option<&Optimum>,
) -> Result<Frontier, LqError> {
    if values.force.iter().all(|f| *f == 0.0) {
        // Zero force RMS at every corner: only the zero gain, i.e. the passive car.
        let passive = closed_loop_rms(plant, &nalgebra::DMatrix::zeros(4, plant.n_states()))?;
        return Ok(Frontier {
            vertical: passive.body[0],
            optimum: None,
        });
    }
    let limits = Limits {
        pitch: values.body[1],
        roll: values.body[2],
        deflection: values.deflection,
        tyre_load: values.tyre_load,
        force: values.force,
    };
    let optimum = constrained_optimum(plant, &limits, DEFAULT_TOLERANCE, start)?;
    Ok(Frontier {
        vertical: optimum.vertical(),
        optimum: Some(optimum),
    })
}

/// The whole report for one plant (road and speed): headline, controllers, curve. The
/// controllers' dominance problems and the curve points run in parallel.
pub fn cell_report(
    plant: &LqPlant,
    force_rms: f64,
    controllers: Vec<OwnValues>,
    sweep: &[SweepPoint],
) -> Result<CellReport, LqError> {
    let equal = equal_constraints_on(plant, force_rms)?;
    let passive = equal.passive;
    let ratio = |own: &[f64; 4], base: &[f64; 4]| {
        own.iter()
            .zip(base)
            .map(|(o, b)| o / b)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let controllers = controllers
        .into_par_iter()
        .map(
            |OwnValues {
                 name,
                 values,
                 source,
             }| ControllerReport {
                travel_ratio_max: ratio(&values.deflection, &passive.deflection),
                tyre_ratio_max: ratio(&values.tyre_load, &passive.tyre_load),
                frontier: dominance(plant, &values, Some(&equal.optimum)),
                name,
                values,
                source,
            },
        )
        .collect();
    let curve = sweep
        .par_iter()
        .map(|point| {
            let mut limits = Limits::equal_to_passive(&passive, point.force_rms);
            limits.deflection = passive.deflection.map(|d| d * point.travel_factor);
            CurvePoint {
                sweep: point.sweep,
                travel_factor: point.travel_factor,
                force_rms: point.force_rms,
                optimum: constrained_optimum(
                    plant,
                    &limits,
                    DEFAULT_TOLERANCE,
                    Some(&equal.optimum),
                ),
            }
        })
        .collect();
    Ok(CellReport {
        equal,
        controllers,
        curve,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_force_sweep_covers_every_controller() {
        let force = |sweep: &[SweepPoint]| -> Vec<f64> {
            sweep
                .iter()
                .filter(|p| p.sweep == Sweep::Force)
                .map(|p| p.force_rms)
                .collect()
        };
        let default = force(&sweep_covering(2000.0, &[0.0, 900.0]));
        assert_eq!((default[0], default[9]), (250.0, 3000.0));
        let wide = force(&sweep_covering(2000.0, &[0.0, 100.0, 5000.0]));
        assert_eq!(wide.len(), 10);
        assert!(
            (wide[0] - 80.0).abs() < 1e-9 && (wide[9] - 5500.0).abs() < 1e-9,
            "{wide:?}"
        );
        let travel = sweep_covering(2000.0, &[100.0]);
        assert_eq!(
            travel.iter().filter(|p| p.sweep == Sweep::Travel).count(),
            10
        );
    }
}
