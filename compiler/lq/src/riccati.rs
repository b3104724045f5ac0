//! The continuous algebraic Riccati equation with a cross term, by Newton–Kleinman.
//!
//! Minimise `∫ xᵀQx + 2xᵀNu + uᵀRu dt` over `ẋ = A x + B u`, `u = −K x`. The stabilising
//! solution of `AᵀP + PA − (PB + N)R⁻¹(BᵀP + Nᵀ) + Q = 0` gives `K = R⁻¹(BᵀP + Nᵀ)`.
//! Newton–Kleinman (Kleinman 1968) starts from any stabilising `K₀` and solves one
//! Lyapunov equation per step,
//! `(A − BK)ᵀP + P(A − BK) + Q − NK − KᵀNᵀ + KᵀRK = 0`, then updates `K`; every iterate
//! stabilises and the convergence is quadratic. For the car `K₀ = 0` works (the passive
//! car and the road filter are stable); in the dual ascent the previous step's gain is a
//! much better start (the plant does not change, only the weights), which brings the
//! count down to two or three steps.

use nalgebra::DMatrix;

use super::LqError;
use fcl_runtime::analysis::solve_lyapunov;

/// Most Newton–Kleinman steps by default. Near the solution two or three suffice; from
/// far away each step about halves the distance (a gain a thousand times the start takes
/// ten).
pub const MAX_STEPS: usize = 200;

/// The solution of a Riccati equation.
#[derive(Debug, Clone)]
pub struct Care {
    /// The stabilising solution `P` (symmetric, positive semidefinite).
    pub p: DMatrix<f64>,
    /// The optimal gain `K` of `u = −K x`.
    pub k: DMatrix<f64>,
    /// Newton–Kleinman steps taken.
    pub steps: usize,
}

/// Solves the Riccati equation for `(A, B, Q, N, R)` from the stabilising gain `k0`
/// (`None` means `K₀ = 0`, which needs a Hurwitz `A`) in at most `max_steps` steps
/// ([`MAX_STEPS`] is a safe default). Stops when `K` changes by less
/// than `1e-11` relative (the Lyapunov solves are accurate to about `1e-13`), or below
/// `1e-6` once the change stops shrinking (the rounding floor of an ill-conditioned
/// problem).
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    n: &DMatrix<f64>,
    r: &DMatrix<f64>,
    k0: Option<&DMatrix<f64>>,
    max_steps: usize,
) -> Result<Care, LqError> {
    let r_inv = r
        .clone()
        .cholesky()
        .ok_or_else(|| LqError::InvalidInput("R is not positive definite".into()))?
        .inverse();
    let mut k = k0
        .cloned()
        .unwrap_or_else(|| DMatrix::zeros(b.ncols(), a.nrows()));
    let mut previous = f64::INFINITY;
    for step in 1..=max_steps {
        let closed = a - b * &k;
        let nk = n * &k;
        let rhs = q - &nk - nk.transpose() + k.transpose() * r * &k;
        let p = solve_lyapunov(&closed.transpose(), &rhs).ok_or(LqError::Unstable)?;
        let next = &r_inv * (b.transpose() * &p + n.transpose());
        let change = (&next - &k).norm();
        let size = next.norm();
        k = next;
        let relative = change / size.max(1e-300);
        // Converged; or, for ill-conditioned problems (very fast closed-loop poles),
        // stalled at the Lyapunov solver's rounding level after quadratic convergence.
        if relative <= 1e-11 || (relative <= 1e-6 && relative >= 0.5 * previous) {
            return Ok(Care { p, k, steps: step });
        }
        previous = relative;
    }
    Err(LqError::NoConvergence("Newton–Kleinman iteration"))
}

/// The relative residual of the Riccati equation at `P`: the Frobenius norm of the left
/// side over the sum of its terms' norms.
pub fn care_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    n: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let pb_n = p * b + n;
    let quad = &pb_n * r.clone().try_inverse().unwrap_or_else(|| r.clone()) * pb_n.transpose();
    let ap = a.transpose() * p;
    let res = &ap + ap.transpose() - &quad + q;
    res.norm() / (2.0 * ap.norm() + quad.norm() + q.norm())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_riccati_has_the_closed_form_solution() {
        // ẋ = a x + u, cost q x² + r u²: p = r (a + sqrt(a² + q/r)), k = p / r.
        let (a, q, r) = (-0.5, 3.0, 0.2);
        let m = |v: f64| DMatrix::from_element(1, 1, v);
        let care = solve_care(&m(a), &m(1.0), &m(q), &m(0.0), &m(r), None, MAX_STEPS).unwrap();
        let p = r * (a + (a * a + q / r).sqrt());
        assert!(
            (care.p[(0, 0)] - p).abs() < 1e-12 * p,
            "{} vs {p}",
            care.p[(0, 0)]
        );
        assert!((care.k[(0, 0)] - p / r).abs() < 1e-12 * p / r);
        let res = care_residual(&m(a), &m(1.0), &m(q), &m(0.0), &m(r), &care.p);
        assert!(res < 1e-14, "{res}");
    }

    #[test]
    fn a_cross_term_equals_the_completed_square() {
        // x'Qx + 2x'Nu + u'Ru = x'(Q − N R⁻¹ Nᵀ)x + (u + R⁻¹Nᵀx)ᵀR(…): the same P with
        // A − B R⁻¹ Nᵀ and Q − N R⁻¹ Nᵀ, and K = K̃ + R⁻¹ Nᵀ.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -2.0, -0.3]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let q = DMatrix::from_row_slice(2, 2, &[2.0, 0.1, 0.1, 1.0]);
        let n = DMatrix::from_row_slice(2, 1, &[0.2, -0.1]);
        let r = DMatrix::from_element(1, 1, 0.5);
        let with = solve_care(&a, &b, &q, &n, &r, None, MAX_STEPS).unwrap();
        let shift = &n.transpose() / 0.5;
        let plain = solve_care(
            &(&a - &b * &shift),
            &b,
            &(&q - &n * &shift),
            &DMatrix::zeros(2, 1),
            &r,
            None,
            MAX_STEPS,
        )
        .unwrap();
        assert!((&with.p - &plain.p).norm() < 1e-10);
        assert!((&with.k - (&plain.k + &shift)).norm() < 1e-10);
        assert!(care_residual(&a, &b, &q, &n, &r, &with.p) < 1e-13);
    }
}
