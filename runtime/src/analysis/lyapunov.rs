//! The continuous Lyapunov equation `A X + X Aᵀ + W = 0` by the matrix sign function: the
//! workspace's one solver, used by the stationary analysis here and by the LQ synthesis
//! (Riccati's Newton–Kleinman steps, the constrained optimum's dual ascent).
//!
//! For Hurwitz `A` the Newton iteration `Z ← (c Z + (c Z)⁻¹)/2` converges quadratically to
//! `sign(A) = −I`, and the companion `Y ← (c Y + Z⁻¹ Y Z⁻ᵀ / c)/2` to `2X` (Roberts 1971;
//! `c = |det Z|^(−1/n)` is Byers' determinant scaling, which cuts the iterations to about
//! ten). Each step is one dense inversion (Gauss–Jordan, partial pivoting) and two products:
//! O(n³) for the car's n ≤ 25, against O(n⁶) for the Kronecker (vectorised) form.

use nalgebra::DMatrix;

/// Most sign-function steps: quadratic convergence needs about ten; more means `A` has an
/// eigenvalue on or near the imaginary axis.
const MAX_STEPS: usize = 60;

/// Solves `A X + X Aᵀ + W = 0` for symmetric `W`; `None` if `A` is not Hurwitz (some
/// eigenvalue has a non-negative real part), because then no stationary covariance (or
/// finite cost) exists.
pub fn solve_lyapunov(a: &DMatrix<f64>, w: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let mut z = a.clone();
    let mut y = w.clone();
    for _ in 0..MAX_STEPS {
        let (inv, det) = invert(&z)?;
        let c = det.abs().powf(-1.0 / n as f64);
        if !c.is_finite() || c == 0.0 {
            return None;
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
                return None;
            }
            let x = &y * 0.5;
            return Some((&x + x.transpose()) * 0.5);
        }
    }
    None
}

/// `(Z⁻¹, |det Z|)` by Gauss–Jordan elimination with partial pivoting; `None` if singular
/// or not finite. Written out rather than taken from a library's LU because this is the
/// inner loop of every LQ computation: one pass on column-major storage, no copies of the
/// factors, and the determinant from the pivots for free (summed in logarithms, so a
/// large-scaled matrix, tyre stiffness 2e5 on the diagonal, does not overflow on the way).
fn invert(z: &DMatrix<f64>) -> Option<(DMatrix<f64>, f64)> {
    let n = z.nrows();
    let mut a = z.clone();
    let mut inv = DMatrix::<f64>::identity(n, n);
    let mut factors = vec![0.0; n];
    let mut log_det = 0.0;
    for k in 0..n {
        let (mut pivot_row, mut pivot) = (k, a[(k, k)].abs());
        for i in k + 1..n {
            if a[(i, k)].abs() > pivot {
                (pivot_row, pivot) = (i, a[(i, k)].abs());
            }
        }
        if pivot == 0.0 || !pivot.is_finite() {
            return None;
        }
        if pivot_row != k {
            a.swap_rows(k, pivot_row);
            inv.swap_rows(k, pivot_row);
        }
        log_det += pivot.ln();
        let scale = 1.0 / a[(k, k)];
        for i in 0..n {
            factors[i] = if i == k { 0.0 } else { a[(i, k)] };
        }
        // Row k scaled, then subtracted from every other row, one column at a time (the
        // storage is column-major, so each inner loop runs over contiguous memory).
        for m in [&mut a, &mut inv] {
            let data = m.as_mut_slice();
            for column in data.chunks_exact_mut(n) {
                column[k] *= scale;
                let top = column[k];
                if top != 0.0 {
                    for (x, f) in column.iter_mut().zip(&factors) {
                        *x -= f * top;
                    }
                }
            }
        }
    }
    inv.iter()
        .all(|v| v.is_finite())
        .then_some((inv, log_det.exp()))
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
        assert!(solve_lyapunov(&unstable, &DMatrix::identity(2, 2)).is_none());
        let marginal = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        assert!(solve_lyapunov(&marginal, &DMatrix::identity(2, 2)).is_none());
        let growing = DMatrix::from_row_slice(1, 1, &[0.1]);
        assert!(solve_lyapunov(&growing, &DMatrix::identity(1, 1)).is_none());
    }

    #[test]
    fn agrees_with_the_kronecker_form_on_a_random_stable_system() {
        // A = M − (‖M‖ + 1) I is Hurwitz; the vectorised equation
        // (I ⊗ A + A ⊗ I) vec X = −vec W checks the sign-function answer independently.
        let n = 7;
        let m = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 / 5.0 - 1.0);
        let a = &m - DMatrix::identity(n, n) * (m.norm() + 1.0);
        let b = DMatrix::from_fn(n, 2, |i, j| (i + 2 * j) as f64 / 4.0);
        let w = &b * b.transpose();
        let x = solve_lyapunov(&a, &w).unwrap();
        let eye = DMatrix::<f64>::identity(n, n);
        let op = eye.kronecker(&a) + a.kronecker(&eye);
        let vec_w = nalgebra::DVector::from_column_slice(w.as_slice());
        let vec_x = op.lu().solve(&(-vec_w)).unwrap();
        let reference = DMatrix::from_column_slice(n, n, vec_x.as_slice());
        assert!(
            (&x - &reference).norm() <= 1e-12 * reference.norm(),
            "{x} {reference}"
        );
    }
}
