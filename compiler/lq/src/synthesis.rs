//! From output weights to a gain, and from a gain to the closed loop's RMS values.

use nalgebra::{DMatrix, SMatrix};

use fcl_runtime::control::{Information, LqController, LqGain, LqWeights};
use fcl_runtime::vehicle::N_STATES;

use super::LqError;
use super::plant::LqPlant;
use super::riccati::{Care, MAX_STEPS, solve_care};
use fcl_runtime::analysis::solve_lyapunov;

/// Weights of `E[zᵀ Q_z z + fᵀ R_f f]` on every output separately: the dual ascent gives
/// each constraint its own multiplier.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputWeights {
    /// `z̈_s, θ̈, φ̈`, per (m/s²)² and (rad/s²)².
    pub body: [f64; 3],
    /// Suspension deflection per corner, per m².
    pub deflection: [f64; 4],
    /// Dynamic tyre load per corner, per N².
    pub tyre_load: [f64; 4],
    /// Actuator force per corner, per N² (positive).
    pub force: [f64; 4],
}

impl OutputWeights {
    /// The language's weights (the same at every corner; tyre deflection turned into
    /// tyre load by the tyre stiffness).
    pub fn from_lq(w: &LqWeights, tyre_stiffness: &[f64; 4]) -> Self {
        OutputWeights {
            body: [w.vertical, w.pitch, w.roll],
            deflection: [w.deflection; 4],
            tyre_load: std::array::from_fn(|i| w.tyre / tyre_stiffness[i].powi(2)),
            force: [w.force; 4],
        }
    }
}

/// `(Q, N, R)` of the cost over `z = C x + D f`: `Q = CᵀQ_zC`, `N = CᵀQ_zD`,
/// `R = DᵀQ_zD + R_f`. Only the body accelerations feed the force through.
pub fn cost_matrices(
    plant: &LqPlant,
    w: &OutputWeights,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let n = plant.n_states();
    let mut q = DMatrix::zeros(n, n);
    let mut cross = DMatrix::zeros(n, 4);
    let mut r = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&w.force));
    for (i, &wi) in w.body.iter().enumerate() {
        let c = plant.body_state.row(i);
        let d = plant.body_force.row(i);
        q += c.transpose() * c * wi;
        cross += c.transpose() * d * wi;
        r += d.transpose() * d * wi;
    }
    for i in 0..4 {
        let c = plant.deflection.row(i);
        q += c.transpose() * c * w.deflection[i];
        let t = plant.tyre_deflection.row(i);
        q += t.transpose() * t * (w.tyre_load[i] * plant.tyre_stiffness[i].powi(2));
    }
    (q, cross, r)
}

/// The LQ-optimal gain `K` (`f = −K x`) for `w`, warm-started from a stabilising `warm`,
/// in at most `max_steps` Newton–Kleinman steps.
pub fn optimal_gain(
    plant: &LqPlant,
    w: &OutputWeights,
    warm: Option<&DMatrix<f64>>,
    max_steps: usize,
) -> Result<Care, LqError> {
    let (q, n, r) = cost_matrices(plant, w);
    solve_care(&plant.a, &plant.b, &q, &n, &r, warm, max_steps)
}

/// Stationary RMS values of the closed loop `f = −K x` on the plant's road.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoopRms {
    /// `z̈_s` (m/s²), `θ̈`, `φ̈` (rad/s²).
    pub body: [f64; 3],
    /// Suspension deflection per corner (m).
    pub deflection: [f64; 4],
    /// Dynamic tyre load per corner (N).
    pub tyre_load: [f64; 4],
    /// Actuator force per corner (N).
    pub force: [f64; 4],
}

/// The closed loop's stationary covariance and the RMS of every output, from one
/// Lyapunov solve. Fails if `K` does not stabilise.
pub fn closed_loop_rms(plant: &LqPlant, k: &DMatrix<f64>) -> Result<LoopRms, LqError> {
    let closed = &plant.a - &plant.b * k;
    let x = solve_lyapunov(&closed, &plant.noise).ok_or(LqError::Unstable)?;
    let rms = |row: &DMatrix<f64>| (row * &x * row.transpose())[(0, 0)].max(0.0).sqrt();
    let body_rows = &plant.body_state - &plant.body_force * k;
    Ok(LoopRms {
        body: std::array::from_fn(|i| rms(&body_rows.rows(i, 1).into_owned())),
        deflection: std::array::from_fn(|i| rms(&plant.deflection.rows(i, 1).into_owned())),
        tyre_load: std::array::from_fn(|i| {
            plant.tyre_stiffness[i] * rms(&plant.tyre_deflection.rows(i, 1).into_owned())
        }),
        force: std::array::from_fn(|i| rms(&k.rows(i, 1).into_owned())),
    })
}

/// Converts `f = −K x` into the runtime's `f = G_x x + G_r r`.
pub fn runtime_gain(k: &DMatrix<f64>) -> LqGain {
    let nr = k.ncols() - N_STATES;
    LqGain {
        vehicle: SMatrix::<f64, 4, N_STATES>::from_fn(|i, j| -k[(i, j)]),
        road: DMatrix::from_fn(4, nr, |i, j| -k[(i, N_STATES + j)]),
    }
}

/// The inverse of [`runtime_gain`]: `K` of `f = −K x` over a plant with `road_states`
/// road-filter states (a gain without road columns, e.g. [`Information::Vehicle`], gets
/// zeros there).
pub fn plant_gain(g: &LqGain, road_states: usize) -> DMatrix<f64> {
    DMatrix::from_fn(4, N_STATES + road_states, |i, j| {
        if j < N_STATES {
            -g.vehicle[(i, j)]
        } else if j - N_STATES < g.road.ncols() {
            -g.road[(i, j - N_STATES)]
        } else {
            0.0
        }
    })
}

/// Fills in the gain of an LQ controller for its car and, with full information, its
/// road and speed (`road = None` on deterministic roads: there is no road model, and
/// the law runs on the vehicle states, see `fcl_runtime::control`).
pub fn synthesise(
    controller: &mut LqController,
    vehicle: &fcl_runtime::vehicle::VehicleParams,
    road: Option<(&fcl_runtime::road::RandomRoad, f64)>,
) -> Result<(), LqError> {
    controller
        .weights
        .validate()
        .map_err(|e| LqError::InvalidInput(e.to_string()))?;
    let plant = match (controller.information, road) {
        (Information::Full, Some((r, speed))) => LqPlant::on_road(vehicle, r, speed)?,
        _ => LqPlant::vehicle(vehicle)?,
    };
    let w = OutputWeights::from_lq(&controller.weights, &plant.tyre_stiffness);
    let weights_error = |cause: LqError| LqError::Weights {
        weights: weights_text(&controller.weights),
        cause: Box::new(cause),
    };
    let care = optimal_gain(&plant, &w, None, MAX_STEPS).map_err(weights_error)?;
    let gain = runtime_gain(&care.k);
    // Rounding can leave a "converged" gain with non-finite entries; that is no gain.
    if care.k.iter().any(|v| !v.is_finite()) {
        return Err(weights_error(LqError::NoConvergence(
            "the gain (not finite)",
        )));
    }
    controller.gain = Some(gain);
    Ok(())
}

/// `VERTICAL 1, PITCH 0.5, ...`: the weights as a `WEIGHTS :=` list writes them.
fn weights_text(w: &LqWeights) -> String {
    format!(
        "VERTICAL {:e}, PITCH {:e}, ROLL {:e}, DEFLECTION {:e}, TYRE {:e}, FORCE {:e}",
        w.vertical, w.pitch, w.roll, w.deflection, w.tyre, w.force
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use fcl_runtime::vehicle::VehicleParams;

    fn controller(weights: LqWeights) -> LqController {
        LqController {
            weights,
            information: Information::Vehicle,
            gain: None,
        }
    }

    const USUAL: LqWeights = LqWeights {
        vertical: 1.0,
        pitch: 0.5,
        roll: 0.5,
        deflection: 1e4,
        tyre: 1e5,
        force: 1e-7,
    };

    #[test]
    fn extreme_weights_give_a_finite_gain_or_the_weights_error() {
        let car = VehicleParams::paper2018();
        let mut usual = controller(USUAL);
        synthesise(&mut usual, &car, None).unwrap();
        let extremes = [
            LqWeights {
                vertical: 1e300,
                ..USUAL
            },
            LqWeights {
                force: 1e-300,
                ..USUAL
            },
            LqWeights {
                force: 1e300,
                ..USUAL
            },
            LqWeights {
                deflection: 1e250,
                tyre: 1e250,
                ..USUAL
            },
            LqWeights {
                vertical: f64::MAX,
                pitch: f64::MAX,
                roll: f64::MAX,
                ..USUAL
            },
        ];
        let mut refused = 0;
        for w in extremes {
            let mut c = controller(w);
            match synthesise(&mut c, &car, None) {
                Ok(()) => assert!(c.validate().is_ok(), "{w:?}: {:?}", c.gain),
                Err(e @ LqError::Weights { .. }) => {
                    refused += 1;
                    let text = e.to_string();
                    assert!(
                        text.starts_with("no LQ gain for the weights (VERTICAL"),
                        "{text}"
                    );
                    assert!(text.contains("double precision"), "{text}");
                }
                Err(e) => panic!("{w:?}: untyped failure {e:?}"),
            }
        }
        assert!(refused > 0, "no extreme weight was refused");
    }
}
