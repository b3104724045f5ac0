//! The continuous Lyapunov equation by the Kronecker (vectorised) form.

use nalgebra::{DMatrix, DVector};

/// Solves `A P + P Aᵀ + Q = 0` for symmetric `Q`; `None` if `A` is not Hurwitz (some
/// eigenvalue has a non-negative real part), because then no stationary covariance exists.
///
/// Vectorised: `(I ⊗ A + A ⊗ I) vec(P) = −vec(Q)`, one dense LU of size n². That is
/// about 0.1 s for n = 25 and plenty for the car (n ≤ 19); Bartels–Stewart would be O(n³).
pub fn solve_lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    if a.clone().complex_eigenvalues().iter().any(|l| l.re >= 0.0) {
        return None;
    }
    let nn = n * n;
    let mut op = DMatrix::zeros(nn, nn);
    // vec is column-major: index (i, j) ↦ i + j n. (A P)_{ij} = Σ_k A_ik P_kj and
    // (P Aᵀ)_{ij} = Σ_k P_ik A_jk.
    for j in 0..n {
        for i in 0..n {
            let row = i + j * n;
            for k in 0..n {
                op[(row, k + j * n)] += a[(i, k)];
                op[(row, i + k * n)] += a[(j, k)];
            }
        }
    }
    let rhs = DVector::from_fn(nn, |r, _| -q[(r % n, r / n)]);
    let vec_p = op.lu().solve(&rhs)?;
    let p = DMatrix::from_fn(n, n, |i, j| vec_p[i + j * n]);
    Some((&p + p.transpose()) * 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_known_case_and_rejects_unstable_systems() {
        // A damped oscillator ẍ + 0.4 ẋ + 4 x = w, white noise of intensity 2.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -0.4]);
        let q = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 2.0]);
        let p = solve_lyapunov(&a, &q).unwrap();
        let residual = &a * &p + &p * a.transpose() + &q;
        assert!(residual.norm() < 1e-12);
        // Known: var(x) = q/(2 c k) = 2/(2·0.4·4), var(v) = q/(2c) = 2/0.8.
        assert!((p[(0, 0)] - 0.625).abs() < 1e-12);
        assert!((p[(1, 1)] - 2.5).abs() < 1e-12);
        let unstable = DMatrix::from_row_slice(1, 1, &[0.1]);
        assert!(solve_lyapunov(&unstable, &DMatrix::identity(1, 1)).is_none());
    }
}
