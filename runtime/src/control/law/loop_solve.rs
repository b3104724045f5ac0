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

/// The factors of `H = G B`, laid out for four-lane products over the corners.
pub(super) struct LoopSolver {
    /// `B D G = Σ_i d_i P_i` with `P_i[3 j + k] = B_ji G_ik` (9 entries, padded to 12).
    p: [[f64; 12]; 4],
    /// Column `i` of `B` (3 entries, padded to 4).
    b: [[f64; 4]; 4],
    /// Column `k` of `G`: `G_ik` for the four corners `i`.
    g: [[f64; 4]; 3],
    /// Whether the CPU has AVX and FMA.
    fma: bool,
}

/// `I₃` in the layout of [`LoopSolver::p`].
const IDENTITY: [f64; 12] = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];

impl LoopSolver {
    /// The factors of `model`'s `H`.
    pub fn new(model: &FullCarModel) -> Self {
        let g = |i: usize, k: usize| model.corner_velocity[(i, 7 + k)];
        let b = |j: usize, i: usize| model.body_accel_force[(j, i)];
        Self::from_factors(
            std::array::from_fn(|i| std::array::from_fn(|k| g(i, k))),
            std::array::from_fn(|j| std::array::from_fn(|i| b(j, i))),
            super::has_fma(),
        )
    }

    fn from_factors(g: [[f64; 3]; 4], b: [[f64; 4]; 3], fma: bool) -> Self {
        LoopSolver {
            p: std::array::from_fn(|i| {
                std::array::from_fn(|e| {
                    if e < 9 {
                        b[e / 3][i] * g[i][e % 3]
                    } else {
                        0.0
                    }
                })
            }),
            b: std::array::from_fn(|i| std::array::from_fn(|j| if j < 3 { b[j][i] } else { 0.0 })),
            g: std::array::from_fn(|k| std::array::from_fn(|i| g[i][k])),
            fma,
        }
    }

    /// `(I + diag(kd) H)⁻¹ r`, or `None` if the loop matrix is singular (its determinant is
    /// exactly zero). Fused multiply-adds throughout, compiled for AVX and FMA where the CPU
    /// has them; `f64::mul_add` is correctly rounded everywhere, so both give the same bits.
    #[inline]
    pub fn solve(&self, kd: &[f64; 4], r: &[f64; 4]) -> Option<[f64; 4]> {
        #[cfg(target_arch = "x86_64")]
        if self.fma {
            // SAFETY: `fma` is true only if the CPU reported AVX and FMA.
            return unsafe { self.solve_fma(kd, r) };
        }
        self.solve_any(kd, r)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,fma")]
    fn solve_fma(&self, kd: &[f64; 4], r: &[f64; 4]) -> Option<[f64; 4]> {
        self.solve_any(kd, r)
    }

    #[inline(always)]
    fn solve_any(&self, kd: &[f64; 4], r: &[f64; 4]) -> Option<[f64; 4]> {
        let fma4 = |acc: [f64; 4], col: &[f64; 4], v: f64| -> [f64; 4] {
            std::array::from_fn(|e| col[e].mul_add(v, acc[e]))
        };
        // S = I₃ + B D G (rows of three), in two partial sums over the corners, and q = B r.
        let p = &self.p;
        let s01: [f64; 12] =
            std::array::from_fn(|e| p[1][e].mul_add(kd[1], p[0][e].mul_add(kd[0], IDENTITY[e])));
        let s23: [f64; 12] = std::array::from_fn(|e| p[3][e].mul_add(kd[3], p[2][e] * kd[2]));
        let s: [[f64; 3]; 3] =
            std::array::from_fn(|j| std::array::from_fn(|k| s01[3 * j + k] + s23[3 * j + k]));
        let q = (1..4).fold(self.b[0].map(|v| v * r[0]), |q, i| {
            fma4(q, &self.b[i], r[i])
        });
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
        let adj_q: [f64; 3] =
            std::array::from_fn(|k| c[2][k].mul_add(q[2], c[1][k].mul_add(q[1], c[0][k] * q[0])));
        let pv = adj_q.map(|v| v * inv_det);
        // a = r − D (G p).
        let gp = fma4(
            fma4(self.g[0].map(|v| v * pv[0]), &self.g[1], pv[1]),
            &self.g[2],
            pv[2],
        );
        Some(std::array::from_fn(|i| (-kd[i]).mul_add(gp[i], r[i])))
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
                let gb: f64 = (0..3).map(|j| solver.g[j][i] * solver.b[k][j]).sum();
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
            let generic = solver.solve_any(&kd, &r).expect("regular");
            assert_eq!(
                got.map(f64::to_bits),
                generic.map(f64::to_bits),
                "case {case}"
            );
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
        for fma in [false, super::super::has_fma()] {
            let solver = LoopSolver::from_factors(
                [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0; 3]],
                [
                    [1.0, 0.0, 0.0, 0.0],
                    [0.0, 1.0, 0.0, 0.0],
                    [0.0, 0.0, 1.0, 0.0],
                ],
                fma,
            );
            assert_eq!(solver.solve(&[-1.0, 0.0, 0.0, 0.0], &[1.0; 4]), None);
            assert_eq!(
                solver.solve(&[1.0, 0.0, 3.0, 0.0], &[2.0, 1.0, 4.0, 5.0]),
                Some([1.0, 1.0, 1.0, 5.0])
            );
        }
    }
}
