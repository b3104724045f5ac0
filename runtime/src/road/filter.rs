//! The random road as a linear system `ṙ = A r + B w`, `z_q = C r` (plus a delay line).

use nalgebra::{DMatrix, DVector};

use super::{LateralModel, NoiseConvention, RandomRoad, RearModel};

/// The linear shaping filter of a random road at one speed.
///
/// Wheel outputs are `z_q = C r` for the wheels the filter produces. With
/// [`RearModel::ExactDelay`] the rear rows of `C` are zero and the rear wheels take the
/// front wheels' heights `delay` seconds earlier (wheel 4 from wheel 1, wheel 3 from 2).
#[derive(Debug, Clone, PartialEq)]
pub struct RoadFilter {
    /// State matrix (nr×nr).
    pub a: DMatrix<f64>,
    /// Noise input matrix (nr×nw).
    pub b_noise: DMatrix<f64>,
    /// Output matrix (4×nr): road height under wheels 1..4.
    pub c: DMatrix<f64>,
    /// Two-sided spectral intensity of each (independent) noise channel:
    /// `E[w(t) w(s)] = intensity · δ(t − s)`.
    pub intensity: f64,
    /// `Some(L/v)` when the rear wheels come from a delay line of the front wheels.
    pub delay: Option<f64>,
}

impl RoadFilter {
    /// Builds the filter for speed `v` (m/s), wheelbase `L` and track width `B` (m).
    pub fn new(road: &RandomRoad, v: f64, wheelbase: f64, track: f64) -> Self {
        let gq = road.roughness.gq();
        let tau = std::f64::consts::TAU;
        let a_ou = tau * road.n00 * v;
        let (b, intensity) = match road.noise {
            NoiseConvention::UnitOneSided => (tau * road.n0 * (gq * v).sqrt(), 0.5),
            NoiseConvention::SimulinkBandLimited { noise_power } => {
                (tau * road.n0 * gq.sqrt() * v, noise_power)
            }
        };
        let (right_states, n_noise) = match road.lateral {
            LateralModel::PaperFilter => (2, 1),
            LateralModel::Identical => (0, 1),
            LateralModel::Independent | LateralModel::Coherence(_) => (1, 2),
        };
        let rear_states = match road.rear {
            RearModel::Pade1 => 2,
            RearModel::ExactDelay => 0,
        };
        let n = 1 + right_states + rear_states;
        let mut a = DMatrix::zeros(n, n);
        let mut bw = DMatrix::zeros(n, n_noise);
        let mut c = DMatrix::zeros(4, n);
        // Front left (eq. 9).
        a[(0, 0)] = -a_ou;
        bw[(0, 0)] = b;
        c[(0, 0)] = 1.0;
        // Front right.
        match road.lateral {
            LateralModel::PaperFilter => {
                // Eq. 13 (x1 = index 1, x2 = index 2) and z_q2 = z_q1 + x1 (eq. 11).
                let (vb, vb2) = (v / track, (v / track).powi(2));
                a[(1, 0)] = -12.0 * vb;
                a[(1, 2)] = 1.0;
                a[(2, 0)] = 72.0 * vb2;
                a[(2, 1)] = -12.0 * vb2;
                a[(2, 2)] = -6.0 * vb;
                c[(1, 0)] = 1.0;
                c[(1, 1)] = 1.0;
            }
            LateralModel::Identical => c[(1, 0)] = 1.0,
            LateralModel::Independent | LateralModel::Coherence(_) => {
                let gamma = match road.lateral {
                    LateralModel::Coherence(g2) => g2.sqrt(),
                    _ => 0.0,
                };
                a[(1, 1)] = -a_ou;
                bw[(1, 0)] = b * gamma;
                bw[(1, 1)] = b * (1.0 - gamma * gamma).sqrt();
                c[(1, 1)] = 1.0;
            }
        }
        let delay = wheelbase / v;
        if road.rear == RearModel::Pade1 {
            // Eqs. 10 and 12: ż_rear = −ż_front + (2v/L)(z_front − z_rear).
            let k = 2.0 / delay;
            for (front, rear) in [(0usize, 3usize), (1, 2)] {
                let idx = 1 + right_states + usize::from(front == 1);
                let cf: DVector<f64> = c.row(front).transpose();
                let cf_a = a.transpose() * &cf;
                let cf_b = bw.transpose() * &cf;
                for j in 0..n {
                    a[(idx, j)] = -cf_a[j] + k * cf[j];
                }
                a[(idx, idx)] -= k;
                for j in 0..n_noise {
                    bw[(idx, j)] = -cf_b[j];
                }
                c[(rear, idx)] = 1.0;
            }
        }
        RoadFilter {
            a,
            b_noise: bw,
            c,
            intensity,
            delay: (road.rear == RearModel::ExactDelay).then_some(delay),
        }
    }

    /// Number of filter states.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }

    /// Number of independent noise channels.
    pub fn n_noise(&self) -> usize {
        self.b_noise.ncols()
    }
}
