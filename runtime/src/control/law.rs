//! The running state of the four corner controllers.

mod loop_solve;

use nalgebra::{Matrix4, SVector, Vector4};

use super::lq::LqLaw;
use super::{ControllerSpec, GainIncrementScale, InputScaling, PidGains};
use crate::evaluator::Evaluator;
use crate::vehicle::{FullCarModel, N_STATES};
use loop_solve::LoopSolver;

/// Four corner controllers with their integrators and (for fuzzy laws) their own
/// evaluator clones. Built once per run; [`CornerControllers::update`] never allocates.
pub struct CornerControllers {
    law: Law,
    integral: [f64; 4],
    /// `[corner_velocity; corner_accel_state]`: both corner signals in one pass over the
    /// state.
    corner_rates: CornerRates,
    force_limit: Option<f64>,
}

enum Law {
    Passive,
    Skyhook(f64),
    Pid {
        gains: PidGains,
        /// `(I + K_d H)⁻¹`, constant for fixed gains.
        loop_inverse: Matrix4<f64>,
    },
    Fuzzy {
        maps: CornerMaps,
        scaling: InputScaling,
        output_scale: f64,
    },
    FuzzyPid {
        maps: CornerMaps,
        gains: PidGains,
        alpha: GainIncrementScale,
        scaling: InputScaling,
        solver: Box<LoopSolver>,
    },
    Lq(Box<LqLaw>),
}

/// The PID loop matrix `I + D H` could not be inverted (a negative effective `K_d`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularLoop {
    /// The effective derivative gains that made it singular.
    pub kd: [f64; 4],
}

impl CornerControllers {
    /// Prepares the controllers of `spec` for `model`; forces are clamped to
    /// `±force_limit` if given. `spec` must have passed [`ControllerSpec::validate`].
    pub fn new(spec: &ControllerSpec, model: &FullCarModel, force_limit: Option<f64>) -> Self {
        let h = model.corner_accel_force;
        let law = match spec {
            ControllerSpec::Passive => Law::Passive,
            ControllerSpec::Skyhook { c_sky } => Law::Skyhook(*c_sky),
            ControllerSpec::Pid(g) => Law::Pid {
                gains: *g,
                loop_inverse: (Matrix4::identity() + h * g.kd)
                    .try_inverse()
                    .expect("I + K_d H is invertible for K_d >= 0 (validated)"),
            },
            ControllerSpec::Fuzzy(z) => Law::Fuzzy {
                maps: CornerMaps::new(z.evaluator.as_ref()),
                scaling: z.scaling,
                output_scale: z.output_scale,
            },
            ControllerSpec::FuzzyPid(z) => Law::FuzzyPid {
                maps: CornerMaps::new(z.evaluator.as_ref()),
                gains: z.gains,
                alpha: z.alpha,
                scaling: z.scaling,
                solver: Box::new(LoopSolver::new(model)),
            },
            ControllerSpec::Lq(c) => Law::Lq(Box::new(LqLaw::new(c))),
        };
        CornerControllers {
            law,
            integral: [0.0; 4],
            corner_rates: CornerRates::new(model),
            force_limit,
        }
    }

    /// One control step at the vehicle state `x` (the 14 states), with `road` the
    /// road-filter states (empty on deterministic roads; only LQ laws read them), `f_prev`
    /// the force held until now and `period` the control period (s). Writes the new,
    /// saturated forces.
    pub fn update(
        &mut self,
        x: &SVector<f64, N_STATES>,
        road: &[f64],
        f_prev: &[f64; 4],
        period: f64,
        forces: &mut [f64; 4],
    ) -> Result<(), SingularLoop> {
        let CornerSignals {
            error: e,
            accel_free,
            accel_measured: measured,
        } = self.corner_rates.apply(x, f_prev);
        for (i, acc) in self.integral.iter_mut().enumerate() {
            *acc += e[i] * period;
        }
        let integral = Vector4::from(self.integral);
        let f = match &mut self.law {
            Law::Passive => Vector4::zeros(),
            Law::Skyhook(c) => -e * *c,
            Law::Lq(lq) => lq.force(x, road),
            Law::Pid {
                gains,
                loop_inverse,
            } => {
                let rhs = e * gains.kp + integral * gains.ki + accel_free * gains.kd;
                -mat4_vec(loop_inverse.as_slice(), &rhs)
            }
            Law::Fuzzy {
                maps,
                scaling,
                output_scale,
            } => {
                let mut y = [[0.0]; 4];
                maps.evaluate(&scaled_inputs(scaling, &e, &measured), &mut y);
                Vector4::from(y.map(|y| -*output_scale * y[0]))
            }
            Law::FuzzyPid {
                maps,
                gains,
                alpha,
                scaling,
                solver,
            } => {
                let mut dk = [[0.0; 3]; 4];
                maps.evaluate(&scaled_inputs(scaling, &e, &measured), &mut dk);
                let dk = scalar_reads(&dk);
                let kp = dk.map(|d| gains.kp + alpha.p * d[0]);
                let ki = dk.map(|d| gains.ki + alpha.i * d[1]);
                let kd = dk.map(|d| gains.kd + alpha.d * d[2]);
                let rhs: [f64; 4] = std::array::from_fn(|i| {
                    e[i] * kp[i] + integral[i] * ki[i] + accel_free[i] * kd[i]
                });
                match solver.solve(&kd, &rhs) {
                    Some(f) if f.iter().all(|v| v.is_finite()) => -Vector4::from(f),
                    _ => return Err(SingularLoop { kd }),
                }
            }
        };
        for i in 0..4 {
            forces[i] = match self.force_limit {
                Some(limit) => f[i].clamp(-limit, limit),
                None => f[i],
            };
        }
        Ok(())
    }
}

/// The four corners' fuzzy maps: one shared instance evaluated in one batch when the map
/// keeps no state between calls (a table, an engine without `LOCK : PREVIOUS` or terms
/// that read outputs), otherwise one clone per corner, so that each corner keeps its own
/// history.
enum CornerMaps {
    Shared(Box<dyn Evaluator>),
    PerCorner([Box<dyn Evaluator>; 4]),
}

impl CornerMaps {
    fn new(evaluator: &dyn Evaluator) -> Self {
        if evaluator.is_stateless() {
            CornerMaps::Shared(evaluator.boxed_clone())
        } else {
            CornerMaps::PerCorner(std::array::from_fn(|_| evaluator.boxed_clone()))
        }
    }

    /// The `M` outputs of each corner's map at its two inputs (`inputs[2 i..2 i + 2]`).
    #[inline]
    fn evaluate<const M: usize>(&mut self, inputs: &[f64; 8], outputs: &mut [[f64; M]; 4]) {
        match self {
            CornerMaps::Shared(map) => map.evaluate_batch(inputs, outputs.as_flattened_mut()),
            CornerMaps::PerCorner(maps) => {
                for ((map, x), y) in maps.iter_mut().zip(inputs.chunks_exact(2)).zip(outputs) {
                    map.evaluate(x, y);
                }
            }
        }
    }
}

/// The corner velocities and the force-free corner accelerations as one product: columns
/// of `[corner_velocity; corner_accel_state]`, 8 rows, one per state.
struct CornerRates {
    columns: [[f64; 8]; N_STATES],
    /// Columns of `H`, the forces' share of the corner accelerations.
    h: [[f64; 4]; 4],
    /// Whether the CPU has AVX and FMA.
    fma: bool,
}

// The state pairs up for the two partial sums of `CornerRates::apply`.
const _: () = assert!(N_STATES.is_multiple_of(2));

impl CornerRates {
    fn new(model: &FullCarModel) -> Self {
        CornerRates {
            columns: std::array::from_fn(|j| {
                std::array::from_fn(|i| {
                    if i < 4 {
                        model.corner_velocity[(i, j)]
                    } else {
                        model.corner_accel_state[(i - 4, j)]
                    }
                })
            }),
            h: std::array::from_fn(|j| std::array::from_fn(|i| model.corner_accel_force[(i, j)])),
            fma: has_fma(),
        }
    }

    /// `(corner_velocity x, corner_accel_state x, corner_accel_state x + H f_prev)`: the
    /// velocity error, the force-free corner acceleration, and the acceleration the sensor
    /// measures while `f_prev` is still held. The state products are two partial sums of
    /// fused multiply-adds over the even and the odd states (half the chain of dependent
    /// operations of one sum, on the path from the state to the forces), added at the end.
    /// `f64::mul_add` is correctly rounded everywhere, so the AVX + FMA build and the
    /// generic one give the same bits.
    #[inline]
    fn apply(&self, x: &SVector<f64, N_STATES>, f_prev: &[f64; 4]) -> CornerSignals {
        #[cfg(target_arch = "x86_64")]
        if self.fma {
            // SAFETY: `fma` is true only if the CPU reported AVX and FMA.
            return unsafe { self.apply_fma(x, f_prev) };
        }
        self.apply_any(x, f_prev)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,fma")]
    fn apply_fma(&self, x: &SVector<f64, N_STATES>, f_prev: &[f64; 4]) -> CornerSignals {
        self.apply_any(x, f_prev)
    }

    #[inline(always)]
    fn apply_any(&self, x: &SVector<f64, N_STATES>, f_prev: &[f64; 4]) -> CornerSignals {
        let (mut even, mut odd) = ([0.0; 8], [0.0; 8]);
        for j in (0..N_STATES).step_by(2) {
            let (a, b) = (&self.columns[j], &self.columns[j + 1]);
            even = std::array::from_fn(|i| a[i].mul_add(x[j], even[i]));
            odd = std::array::from_fn(|i| b[i].mul_add(x[j + 1], odd[i]));
        }
        let y: [f64; 8] = std::array::from_fn(|i| even[i] + odd[i]);
        let free = [y[4], y[5], y[6], y[7]];
        let measured = self.h.iter().zip(f_prev).fold(free, |m, (col, &f)| {
            std::array::from_fn(|i| col[i].mul_add(f, m[i]))
        });
        CornerSignals {
            error: Vector4::new(y[0], y[1], y[2], y[3]),
            accel_free: Vector4::from(free),
            accel_measured: Vector4::from(measured),
        }
    }
}

/// What a control step reads at the four corners, from [`CornerRates::apply`].
#[derive(Clone, Copy, Debug)]
struct CornerSignals {
    /// The velocity error `e = ż_si` (the body's corner velocities; the setpoint is 0).
    error: Vector4<f64>,
    /// The force-free corner accelerations `C_a x`: the PID laws' derivative term, whose
    /// force share the algebraic loop solves exactly.
    accel_free: Vector4<f64>,
    /// The accelerations the sensor measures while `f_prev` is still held,
    /// `C_a x + H f_prev`: the fuzzy laws' input `ec`.
    accel_measured: Vector4<f64>,
}

/// Whether the CPU has AVX and FMA, for the fused products.
pub(super) fn has_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// `values` read back one element at a time, just after the evaluator stored them.
///
/// Left to itself the compiler gathers these with overlapping 16-byte loads, each spanning
/// two of the evaluator's stores (three outputs per corner, written as 16 + 8 bytes by the
/// table), which the CPU cannot forward from its store buffer: every such load waits for
/// the stores to reach the cache. Single-element (volatile) loads each lie inside one
/// store and are forwarded.
#[inline(always)]
fn scalar_reads<const M: usize>(values: &[[f64; M]; 4]) -> [[f64; M]; 4] {
    std::array::from_fn(|i| {
        std::array::from_fn(|o| {
            // SAFETY: a reference to an initialised `f64` is valid for reads and aligned.
            unsafe { std::ptr::read_volatile(&values[i][o]) }
        })
    })
}

/// `M v` for a column-major 4×4 `m`, summed over the columns in order.
#[inline]
fn mat4_vec(m: &[f64], v: &Vector4<f64>) -> Vector4<f64> {
    let y = (1..4).fold(
        [m[0] * v[0], m[1] * v[0], m[2] * v[0], m[3] * v[0]],
        |y, j| std::array::from_fn(|i| y[i] + m[4 * j + i] * v[j]),
    );
    Vector4::from(y)
}

/// The four corners' scaled and clamped `(e, ec)`, back to back.
fn scaled_inputs(s: &InputScaling, e: &Vector4<f64>, ec: &Vector4<f64>) -> [f64; 8] {
    let (lo, hi) = s.input_range;
    std::array::from_fn(|k| {
        let (i, rate) = (k / 2, k % 2 == 1);
        if rate {
            (s.k_ec * ec[i]).clamp(lo, hi)
        } else {
            (s.k_e * e[i]).clamp(lo, hi)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::VehicleParams;

    #[test]
    fn the_fused_corner_rates_have_the_same_bits_with_and_without_fma_hardware() {
        let model = FullCarModel::new(&VehicleParams::paper2018());
        let rates = CornerRates::new(&model);
        for case in 0..50 {
            let x = SVector::<f64, N_STATES>::from_fn(|i, _| {
                ((i * 5 + case * 11) as f64 * 0.29).cos() * 0.08
            });
            let f_prev = [300.0, -150.0, 20.0, 999.0];
            let generic = rates.apply_any(&x, &f_prev);
            #[cfg(target_arch = "x86_64")]
            if has_fma() {
                // SAFETY: AVX and FMA support were just checked.
                let fast = unsafe { rates.apply_fma(&x, &f_prev) };
                let bits = |s: &CornerSignals| {
                    [s.error, s.accel_free, s.accel_measured].map(|v| v.map(f64::to_bits))
                };
                assert_eq!(bits(&generic), bits(&fast));
            }
            let (velocity, accel) = (model.corner_velocity * x, model.corner_accel_state * x);
            let measured = accel + model.corner_accel_force * nalgebra::Vector4::from(f_prev);
            for i in 0..4 {
                let g = &generic;
                assert!(
                    (g.accel_measured[i] - measured[i]).abs() <= 1e-12 * (1.0 + measured[i].abs())
                );
                assert!((g.error[i] - velocity[i]).abs() <= 1e-13 * (1.0 + velocity[i].abs()));
                assert!((g.accel_free[i] - accel[i]).abs() <= 1e-12 * (1.0 + accel[i].abs()));
            }
        }
    }
}
