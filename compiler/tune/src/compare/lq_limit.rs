//! The LQ limit under the comparison's own constraints: the smallest body vertical RMS any
//! linear full-information controller reaches while respecting the TUNE block's
//! `SUBJECT_TO` lines, so that a controller's *LQ fraction* is the share it attains of the
//! reduction attainable under the same constraints.
//!
//! `fcl_lq::constrained_optimum` constrains the RMS of pitch, roll, and every corner's
//! deflection, tyre load and force. A `SUBJECT_TO` line maps onto these when its metric is
//! `RMS(pitch)`, `RMS(roll)`, `RMS(deflection)`, `RMS(tyre_load)`, `RATIO(tyre_load)` (the
//! tyre load RMS over the fixed static load) or `RMS(force)`; its bound is evaluated with
//! `PASSIVE` the passive car's stationary value at the same corner (the LQ plant's
//! analysis), and two lines on one quantity keep the tighter. A quantity no line
//! constrains gets no effective limit ([`UNCONSTRAINED`] times passive), except the force,
//! whose allowance is `LQ_FORCE_RMS` (and any `RMS(force)` line, the tighter): without a
//! force limit the optimum is not bounded. Any other line (`RMS(vertical)`, `RMS(weighted)`,
//! `PEAK`) has no counterpart, and then there is no LQ limit and no fraction, with that
//! reason.

use fcl_lq::{DEFAULT_TOLERANCE, Limits, LoopRms, LqPlant, closed_loop_rms, constrained_optimum};
use fcl_runtime::road::RandomRoad;
use fcl_runtime::vehicle::VehicleParams;
use nalgebra::DMatrix;

use crate::block::{Limit, TuneSpec};
use crate::metric::{Signal, Statistic};

/// A limit this many times the passive value constrains nothing in practice (the optimum
/// stays far below it), and keeps the dual ascent's normalisation finite.
pub const UNCONSTRAINED: f64 = 1e3;

/// Which of the LQ's constrained quantities the comparison's constraints set.
#[derive(Clone, Debug, PartialEq)]
pub struct Mapping {
    /// The SUBJECT_TO lines mapped, as `RMS(deflection) -> deflection RMS at every corner`.
    pub mapped: Vec<String>,
    /// The LQ quantities left without an effective limit (`pitch`, `roll`).
    pub unconstrained: Vec<String>,
    /// Where the force limit comes from.
    pub force: String,
}

/// Why a comparison has no LQ limit under its own constraints.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NoLimit {
    /// A constraint has no counterpart among the LQ's constrained quantities.
    #[error("{0} has no counterpart among the LQ's constrained RMS values")]
    Unmapped(String),
    /// Neither an `RMS(force)` constraint nor `LQ_FORCE_RMS` bounds the force.
    #[error("no force limit: add `LQ_FORCE_RMS` or constrain RMS(force)")]
    NoForce,
    /// A road is not a random road (or cannot be analysed).
    #[error("road `{0}` has no stationary LQ problem")]
    Road(String),
    /// A bound came out zero or negative at a corner.
    #[error("the bound on {0} is not positive")]
    Bound(String),
    /// The LQ problem failed.
    #[error("LQ optimum at {speed} m/s: {error}")]
    Optimum {
        /// The speed (m/s).
        speed: f64,
        /// What failed.
        error: String,
    },
}

/// Which LQ constraints the TUNE block's SUBJECT_TO lines set; `Err` when one cannot be
/// mapped or the force is unbounded.
pub fn mapping(spec: &TuneSpec) -> Result<Mapping, NoLimit> {
    let mut mapped = Vec::new();
    let mut set = [false; 3];
    let mut force = spec
        .lq_force_rms
        .map(|f| format!("LQ_FORCE_RMS = {f} N per corner"));
    for l in &spec.constraints {
        let label = l.metric.label();
        let (what, slot) = match target(l).ok_or_else(|| NoLimit::Unmapped(label.clone()))? {
            Quantity::Pitch => ("pitch RMS", Some(0)),
            Quantity::Roll => ("roll RMS", Some(1)),
            Quantity::Deflection => ("deflection RMS at every corner", None),
            Quantity::TyreLoad => ("tyre load RMS at every corner", None),
            Quantity::Force => {
                force = Some(match force {
                    Some(f) => format!("{f} and {label}, the tighter"),
                    None => label.clone(),
                });
                ("force RMS at every corner", None)
            }
        };
        if let Some(s) = slot {
            set[s] = true;
        }
        mapped.push(format!("{label} -> {what}"));
    }
    let unconstrained = [(set[0], "pitch RMS"), (set[1], "roll RMS")]
        .iter()
        .filter(|(s, _)| !s)
        .map(|(_, n)| n.to_string())
        .collect();
    Ok(Mapping {
        mapped,
        unconstrained,
        force: force.ok_or(NoLimit::NoForce)?,
    })
}

/// The LQ quantity a constraint limits.
#[derive(Clone, Copy, PartialEq)]
enum Quantity {
    Pitch,
    Roll,
    Deflection,
    TyreLoad,
    Force,
}

/// The LQ quantity `l` limits, if any.
fn target(l: &Limit) -> Option<Quantity> {
    match (l.metric.statistic, l.metric.signal) {
        (Statistic::Rms, Signal::Pitch) => Some(Quantity::Pitch),
        (Statistic::Rms, Signal::Roll) => Some(Quantity::Roll),
        (Statistic::Rms, Signal::Deflection) => Some(Quantity::Deflection),
        (Statistic::Rms | Statistic::Ratio, Signal::TyreLoad) => Some(Quantity::TyreLoad),
        (Statistic::Rms, Signal::Force) => Some(Quantity::Force),
        _ => None,
    }
}

/// The smallest body vertical RMS (m/s²) of any linear full-information controller of
/// `vehicle` on `road` at `speed` under the constraints of `spec`.
pub fn optimum(
    spec: &TuneSpec,
    vehicle: &VehicleParams,
    road: &RandomRoad,
    speed: f64,
) -> Result<f64, NoLimit> {
    mapping(spec)?;
    let failed = |e: fcl_lq::LqError| NoLimit::Optimum {
        speed,
        error: e.to_string(),
    };
    let plant = LqPlant::on_road(vehicle, road, speed).map_err(failed)?;
    let passive = closed_loop_rms(&plant, &DMatrix::zeros(4, plant.n_states())).map_err(failed)?;
    let limits = limits(spec, vehicle, &passive)?;
    let o = constrained_optimum(&plant, &limits, DEFAULT_TOLERANCE, None).map_err(failed)?;
    Ok(o.vertical())
}

/// The LQ limits of `spec`'s constraints, `PASSIVE` being the `passive` loop's values.
fn limits(spec: &TuneSpec, vehicle: &VehicleParams, passive: &LoopRms) -> Result<Limits, NoLimit> {
    let statics = vehicle.static_tyre_loads();
    let force = spec.lq_force_rms.unwrap_or(f64::INFINITY);
    let mut out = Limits {
        pitch: UNCONSTRAINED * passive.body[1],
        roll: UNCONSTRAINED * passive.body[2],
        deflection: passive.deflection.map(|d| UNCONSTRAINED * d),
        tyre_load: passive.tyre_load.map(|t| UNCONSTRAINED * t),
        force: [force; 4],
    };
    for l in &spec.constraints {
        let label = l.metric.label();
        let positive = |v: f64| {
            if v > 0.0 && v.is_finite() {
                Ok(v)
            } else {
                Err(NoLimit::Bound(label.clone()))
            }
        };
        // The bound at a value `p` of the passive car (`LQ` is not allowed off RMS(vertical)).
        let at = |p: f64| positive(l.bound.value(p, 0.0));
        let corners = |out: &mut [f64; 4], passive: [f64; 4], scale: [f64; 4]| {
            for i in 0..4 {
                out[i] = out[i].min(at(passive[i] / scale[i])? * scale[i]);
            }
            Ok::<(), NoLimit>(())
        };
        match (target(l), l.metric.statistic) {
            (Some(Quantity::Pitch), _) => out.pitch = out.pitch.min(at(passive.body[1])?),
            (Some(Quantity::Roll), _) => out.roll = out.roll.min(at(passive.body[2])?),
            (Some(Quantity::Deflection), _) => {
                corners(&mut out.deflection, passive.deflection, [1.0; 4])?
            }
            (Some(Quantity::TyreLoad), Statistic::Ratio) => {
                corners(&mut out.tyre_load, passive.tyre_load, statics)?
            }
            (Some(Quantity::TyreLoad), _) => {
                corners(&mut out.tyre_load, passive.tyre_load, [1.0; 4])?
            }
            (Some(Quantity::Force), _) => corners(&mut out.force, passive.force, [1.0; 4])?,
            (None, _) => return Err(NoLimit::Unmapped(label)),
        }
    }
    if out.force.iter().any(|f| !f.is_finite()) {
        return Err(NoLimit::NoForce);
    }
    Ok(out)
}
