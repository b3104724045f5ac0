//! The continuous Lyapunov equation `A X + X Aᵀ + W = 0` by the matrix sign function.
//!
//! For Hurwitz `A` the Newton iteration `Z ← (c Z + (c Z)⁻¹)/2` converges quadratically to
//! `sign(A) = −I`, and the companion `Y ← (c Y + Z⁻¹ Y Z⁻ᵀ / c)/2` to `2X` (Roberts 1971;
//! `c = |det Z|^(−1/n)` is Byers' determinant scaling, which cuts the iterations to about
//! ten). Each step is one dense inversion (faer's partial-pivoting LU) and two products:
//! O(n³) for the car's n ≤ 19, against O(n⁶) for the Kronecker form the runtime uses. A
//! single Newton–Kleinman step of the Riccati solver and each dual-ascent step need one,
//! so this is what makes the constrained optimum fast.

use faer::linalg::solvers::DenseSolveCore;
use nalgebra::DMatrix;

use super::LqError;

/// Most sign-function steps: quadratic convergence needs about ten; more means `A` has an
/// eigenvalue on or near the imaginary axis.
const MAX_STEPS: usize = 60;

/// Solves `A X + X Aᵀ + W = 0` for symmetric `W`. Fails with [`LqError::Unstable`] if `A`
/// is not Hurwitz, because then no stationary covariance (or cost) exists.
pub fn solve_lyapunov(a: &DMatrix<f64>, w: &DMatrix<f64>) -> Result<DMatrix<f64>, LqError> {
    let n = a.nrows();
    let mut z = a.clone();
    let mut y = w.clone();
    for _ in 0..MAX_STEPS {
        let (inv, det) = invert(&z).ok_or(LqError::Unstable)?;
        let c = det.abs().powf(-1.0 / n as f64);
        if !c.is_finite() || c == 0.0 {
            return Err(LqError::Unstable);
        }
        let next = (&z * c + &inv / c) * 0.5;
        y = (&y * c + &inv * &y * inv.transpose() / c) * 0.5;
        let change = (&next - &z).abs().max();
        let size = next.abs().max();
        z = next;
        // Quadratic convergence: a change of 1e-7 means the remaining error is about
        // its square, at the rounding level, so no confirming step is needed.
        if change <= 1e-7 * size {
            // Converged: Hurwitz iff sign(A) = −I.
            let off = (&z + DMatrix::<f64>::identity(n, n)).abs().max();
            if off > 1e-6 {
                return Err(LqError::Unstable);
            }
            let x = &y * 0.5;
            return Ok((&x + x.transpose()) * 0.5);
        }
    }
    Err(LqError::Unstable)
}

/// `(Z⁻¹, det Z)` by faer's partial-pivoting LU; `None` if singular or not finite.
fn invert(z: &DMatrix<f64>) -> Option<(DMatrix<f64>, f64)> {
    let n = z.nrows();
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| z[(i, j)]);
    let lu = m.partial_piv_lu();
    // det = ± Π U_ii; the sign does not matter for the scaling.
    let u = lu.U();
    let mut log_det = 0.0;
    for i in 0..n {
        let d = u[(i, i)].abs();
        if d == 0.0 || !d.is_finite() {
            return None;
        }
        log_det += d.ln();
    }
    let inv = lu.inverse();
    let out = DMatrix::from_fn(n, n, |i, j| inv[(i, j)]);
    out.iter()
        .all(|v| v.is_finite())
        .then_some((out, log_det.exp()))
}

/// The relative residual `‖A X + X Aᵀ + W‖ / (2‖A‖‖X‖ + ‖W‖)` (Frobenius), for tests and
/// reports.
pub fn lyapunov_residual(a: &DMatrix<f64>, x: &DMatrix<f64>, w: &DMatrix<f64>) -> f64 {
    let r = a * x + x * a.transpose() + w;
    r.norm() / (2.0 * a.norm() * x.norm() + w.norm())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_damped_oscillator_and_rejects_unstable_systems() {
        // ẍ + 0.4 ẋ + 4 x = w with intensity 2: var(x) = 2/(2·0.4·4), var(v) = 2/0.8.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -0.4]);
        let w = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 2.0]);
        let x = solve_lyapunov(&a, &w).unwrap();
        assert!((x[(0, 0)] - 0.625).abs() < 1e-12, "{x}");
        assert!((x[(1, 1)] - 2.5).abs() < 1e-12, "{x}");
        assert!(x[(0, 1)].abs() < 1e-12);
        assert!(lyapunov_residual(&a, &x, &w) < 1e-14);
        let unstable = DMatrix::from_row_slice(2, 2, &[0.1, 1.0, 0.0, -1.0]);
        assert_eq!(
            solve_lyapunov(&unstable, &DMatrix::identity(2, 2)),
            Err(LqError::Unstable)
        );
        let marginal = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        assert_eq!(
            solve_lyapunov(&marginal, &DMatrix::identity(2, 2)),
            Err(LqError::Unstable)
        );
    }
}
