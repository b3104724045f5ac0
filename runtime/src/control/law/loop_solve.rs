//! The fuzzy-PID derivative loop `(I + diag(K_d') H) a = r`, solved through the structure
//! of `H`.
//!
//! The forces reach the corner accelerations only through the three body accelerations:
//! `H = G B`, with `G` (4×3) the corner geometry (`z̈_si = G (z̈_s, θ̈, φ̈)`, the body columns
//! of [`FullCarModel::corner_velocity`]) and `B` (3×4) the body accelerations per unit force
//! ([`FullCarModel::body_accel_force`]); this is how the model builds
//! [`FullCarModel::corner_accel_force`]. By the Woodbury identity
//! `(I₄ + D G B)⁻¹ = I₄ − D G (I₃ + B D G)⁻¹ B`, one 3×3 solve replaces the 4×4 inverse
//! that the gains, new at every control step, would otherwise need: about 100 operations
//! instead of about 250, in a shorter chain of dependent ones. By Sylvester's determinant
//! identity `det(I₄ + D G B) = det(I₃ + B D G)`, so the loop is singular exactly when the
//! 3×3 system is.

use crate::vehicle::FullCarModel;

/// The two factors of `H = G B`.
pub(super) struct LoopSolver {
    g: [[f64; 3]; 4],
    b: [[f64; 4]; 3],
}

impl LoopSolver {
    /// The factors of `model`'s `H`.
    pub fn new(model: &FullCarModel) -> Self {
        LoopSolver {
            g: std::array::from_fn(|i| std::array::from_fn(|k| model.corner_velocity[(i, 7 + k)])),
            b: std::array::from_fn(|j| std::array::from_fn(|i| model.body_accel_force[(j, i)])),
        }
    }

    /// `(I + diag(kd) H)⁻¹ r`, or `None` if the loop matrix is singular (its determinant is
    /// exactly zero).
    #[inline]
    pub fn solve(&self, kd: &[f64; 4], r: &[f64; 4]) -> Option<[f64; 4]> {
        let (g, b) = (&self.g, &self.b);
        let dg: [[f64; 3]; 4] = std::array::from_fn(|i| g[i].map(|v| kd[i] * v));
        let sum4 =
            |w: &[f64; 4], v: [f64; 4]| (w[0] * v[0] + w[1] * v[1]) + (w[2] * v[2] + w[3] * v[3]);
        // S = I₃ + B D G by rows, and q = B r.
        let s: [[f64; 3]; 3] = std::array::from_fn(|j| {
            std::array::from_fn(|k| {
                let v = sum4(&b[j], [dg[0][k], dg[1][k], dg[2][k], dg[3][k]]);
                if j == k { 1.0 + v } else { v }
            })
        });
        let q: [f64; 3] = std::array::from_fn(|j| sum4(&b[j], *r));
        // S⁻¹ has the columns s1 × s2, s2 × s0 and s0 × s1 over det S = s0 · (s1 × s2).
        let c = [
            cross(&s[1], &s[2]),
            cross(&s[2], &s[0]),
            cross(&s[0], &s[1]),
        ];
        let det = s[0][0] * c[0][0] + s[0][1] * c[0][1] + s[0][2] * c[0][2];
        if det == 0.0 {
            return None;
        }
        let inv_det = 1.0 / det;
        let p: [f64; 3] =
            std::array::from_fn(|k| (c[0][k] * q[0] + c[1][k] * q[1] + c[2][k] * q[2]) * inv_det);
        Some(std::array::from_fn(|i| {
            r[i] - (dg[i][0] * p[0] + dg[i][1] * p[1] + dg[i][2] * p[2])
        }))
    }
}

fn cross(u: &[f64; 3], v: &[f64; 3]) -> [f64; 3] {
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::VehicleParams;
    use nalgebra::{Matrix4, Vector4};
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64Mcg;

    #[test]
    fn the_factors_multiply_to_the_models_feedthrough() {
        let model = FullCarModel::new(&VehicleParams::paper2018());
        let solver = LoopSolver::new(&model);
        let h = model.corner_accel_force;
        for i in 0..4 {
            for k in 0..4 {
                let gb: f64 = (0..3).map(|j| solver.g[i][j] * solver.b[j][k]).sum();
                assert!(
                    (gb - h[(i, k)]).abs() <= 1e-15 * h.abs().max(),
                    "H[{i}, {k}]"
                );
            }
        }
    }

    #[test]
    fn agrees_with_a_4x4_lu_solve_over_the_gain_range() {
        let model = FullCarModel::new(&VehicleParams::paper2018());
        let solver = LoopSolver::new(&model);
        let h = model.corner_accel_force;
        let mut rng = Pcg64Mcg::seed_from_u64(3);
        for case in 0..2000 {
            // Effective K_d' from slightly negative to far beyond the paper's 0..60 kg.
            let kd: [f64; 4] = std::array::from_fn(|_| rng.random_range(-5.0..500.0));
            let r: [f64; 4] = std::array::from_fn(|_| rng.random_range(-1e4..1e4));
            let system = Matrix4::identity() + Matrix4::from_diagonal(&Vector4::from(kd)) * h;
            let want = system.lu().solve(&Vector4::from(r)).expect("regular");
            let got = solver.solve(&kd, &r).expect("regular");
            let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..4 {
                assert!(
                    (got[i] - want[i]).abs() <= 1e-12 * scale,
                    "case {case}: {got:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn an_exactly_singular_loop_is_none() {
        // H = diag(1, 1, 1, 0) and K_d' = -1 on the first corner: I + D H has a zero row.
        let solver = LoopSolver {
            g: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0; 3]],
            b: [
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0],
            ],
        };
        assert_eq!(solver.solve(&[-1.0, 0.0, 0.0, 0.0], &[1.0; 4]), None);
        assert_eq!(
            solver.solve(&[1.0, 0.0, 3.0, 0.0], &[2.0, 1.0, 4.0, 5.0]),
            Some([1.0, 1.0, 1.0, 5.0])
        );
    }
}
