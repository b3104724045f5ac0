//! The linear state-space form of eqs. 1–6, built once from [`VehicleParams`].

use nalgebra::{DMatrix, Matrix4, SMatrix, SVector, SymmetricEigen};

use super::{N_STATES, VehicleParams};

/// `ẋ = A x + B_f f + B_q z_q` for the 14-state full car, with the helper output maps a
/// controller and the metrics need. All matrices are fixed-size so the hot loop never
/// allocates.
#[derive(Debug, Clone)]
pub struct FullCarModel {
    /// State matrix (14×14).
    pub a: SMatrix<f64, N_STATES, N_STATES>,
    /// Actuator force input matrix (14×4), forces `f_1..f_4` in eq. 5's sign.
    pub b_force: SMatrix<f64, N_STATES, 4>,
    /// Road displacement input matrix (14×4), `z_q1..z_q4`.
    pub b_road: SMatrix<f64, N_STATES, 4>,
    /// Corner body vertical velocity `ż_si = C_v x` (4×14).
    pub corner_velocity: SMatrix<f64, 4, N_STATES>,
    /// Force-free part of the corner body vertical acceleration: `z̈_si = C_a x + H f`.
    pub corner_accel_state: SMatrix<f64, 4, N_STATES>,
    /// Direct feedthrough of the forces into the corner body accelerations (4×4, symmetric,
    /// positive semidefinite, rank 3): the reason a `K_d` term is an algebraic loop.
    pub corner_accel_force: Matrix4<f64>,
    /// Body accelerations `(z̈_s, θ̈, φ̈) = C_b x + D_b f`: the state part.
    pub body_accel_state: SMatrix<f64, 3, N_STATES>,
    /// Body accelerations: the force part.
    pub body_accel_force: SMatrix<f64, 3, 4>,
    /// Suspension deflection `z_si − z_i` (4×14).
    pub deflection: SMatrix<f64, 4, N_STATES>,
    /// Tyre stiffnesses, for the dynamic tyre load `k_ti (z_qi − z_i)`.
    pub tyre_stiffness: [f64; 4],
}

/// Natural frequencies of the passive car.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalFrequencies {
    /// Undamped natural frequencies (Hz) of `M q̈ + K q = 0`, ascending: the three body
    /// modes (heave, pitch, roll, coupled) come first, then the four wheel-hop modes.
    pub undamped_hz: [f64; 7],
    /// Damped modes from the eigenvalues of `A`: `(|λ|/2π in Hz, damping ratio)`, one entry
    /// per complex-conjugate pair (and per real eigenvalue), ascending in frequency.
    pub damped: Vec<(f64, f64)>,
}

impl FullCarModel {
    /// Builds the state space. Call [`VehicleParams::validate`] first: non-positive masses
    /// give non-finite matrices.
    pub fn new(p: &VehicleParams) -> Self {
        let g = p.corner_geometry();
        let body_mass = [p.sprung_mass, p.pitch_inertia, p.roll_inertia];
        let mut a = SMatrix::<f64, N_STATES, N_STATES>::zeros();
        let mut b_force = SMatrix::<f64, N_STATES, 4>::zeros();
        let mut b_road = SMatrix::<f64, N_STATES, 4>::zeros();
        for j in 0..7 {
            a[(j, 7 + j)] = 1.0;
        }
        for (i, corner) in p.corners.iter().enumerate() {
            // Coefficients of F_i (eq. 5) over the state.
            let mut f_row = SVector::<f64, N_STATES>::zeros();
            for j in 0..3 {
                f_row[j] = corner.spring * g[i][j];
                f_row[7 + j] = corner.damper * g[i][j];
            }
            f_row[3 + i] = -corner.spring;
            f_row[10 + i] = -corner.damper;
            // Body: M_b b̈ = −Gᵀ F (eqs. 1–3).
            for j in 0..3 {
                for k in 0..N_STATES {
                    a[(7 + j, k)] -= g[i][j] * f_row[k] / body_mass[j];
                }
                b_force[(7 + j, i)] = g[i][j] / body_mass[j];
            }
            // Wheel: M_i z̈_i = F_i − k_ti (z_i − z_qi) (eq. 4).
            let m = corner.unsprung_mass;
            for k in 0..N_STATES {
                a[(10 + i, k)] += f_row[k] / m;
            }
            a[(10 + i, 3 + i)] -= corner.tyre / m;
            b_force[(10 + i, i)] = -1.0 / m;
            b_road[(10 + i, i)] = corner.tyre / m;
        }
        let mut corner_velocity = SMatrix::<f64, 4, N_STATES>::zeros();
        let mut deflection = SMatrix::<f64, 4, N_STATES>::zeros();
        let mut corner_accel_state = SMatrix::<f64, 4, N_STATES>::zeros();
        let mut corner_accel_force = Matrix4::<f64>::zeros();
        for i in 0..4 {
            for j in 0..3 {
                corner_velocity[(i, 7 + j)] = g[i][j];
                deflection[(i, j)] = g[i][j];
                for k in 0..N_STATES {
                    corner_accel_state[(i, k)] += g[i][j] * a[(7 + j, k)];
                }
                for k in 0..4 {
                    corner_accel_force[(i, k)] += g[i][j] * b_force[(7 + j, k)];
                }
            }
            deflection[(i, 3 + i)] = -1.0;
        }
        let body_accel_state = a.fixed_view::<3, N_STATES>(7, 0).into_owned();
        let body_accel_force = b_force.fixed_view::<3, 4>(7, 0).into_owned();
        FullCarModel {
            a,
            b_force,
            b_road,
            corner_velocity,
            corner_accel_state,
            corner_accel_force,
            body_accel_state,
            body_accel_force,
            deflection,
            tyre_stiffness: std::array::from_fn(|i| p.corners[i].tyre),
        }
    }

    /// The passive car's natural frequencies, undamped and damped.
    pub fn modal_frequencies(&self, p: &VehicleParams) -> ModalFrequencies {
        let masses = [
            p.sprung_mass,
            p.pitch_inertia,
            p.roll_inertia,
            p.corners[0].unsprung_mass,
            p.corners[1].unsprung_mass,
            p.corners[2].unsprung_mass,
            p.corners[3].unsprung_mass,
        ];
        // Stiffness K = −M A[7.., ..7]; symmetric form M^-1/2 K M^-1/2 = −M^1/2 A M^-1/2.
        let mut sym = SMatrix::<f64, 7, 7>::zeros();
        for r in 0..7 {
            for c in 0..7 {
                sym[(r, c)] = -masses[r].sqrt() * self.a[(7 + r, c)] / masses[c].sqrt();
            }
        }
        let sym = (sym + sym.transpose()) * 0.5;
        let eig = SymmetricEigen::new(sym);
        let mut undamped_hz: [f64; 7] =
            std::array::from_fn(|i| eig.eigenvalues[i].max(0.0).sqrt() / std::f64::consts::TAU);
        undamped_hz.sort_by(f64::total_cmp);
        let a_dyn = DMatrix::from_fn(N_STATES, N_STATES, |r, c| self.a[(r, c)]);
        let mut damped: Vec<(f64, f64)> = a_dyn
            .complex_eigenvalues()
            .iter()
            .filter(|l| l.im >= 0.0)
            .map(|l| {
                let w = l.norm();
                (
                    w / std::f64::consts::TAU,
                    if w > 0.0 { -l.re / w } else { 1.0 },
                )
            })
            .collect();
        damped.sort_by(|x, y| x.0.total_cmp(&y.0));
        ModalFrequencies {
            undamped_hz,
            damped,
        }
    }
}
