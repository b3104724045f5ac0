//! The SQP subproblem, a convex QP solved by clarabel.
//!
//! Variables `z = [d; s; t]`: the step `d` in scaled parameters, one slack `s_i ≥ 0` per
//! one-sided residual (`s_i ≥ r_i + J_i d` models `max(0, r_i + J_i d)`), and one elastic
//! slack `t_j ≥ 0` per constraint (`c_j + G_j d ≤ t_j`, charged `ρ t_j`). The elastic form
//! (Fletcher's Sℓ1QP) keeps the QP feasible when the linearised constraints cannot all be
//! met inside the trust region, which is exactly the case of an infeasible target. The
//! trust region and the parameter bounds together are one box on `d`.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};

/// Why clarabel gave no step. The elastic form should make these impossible short of
/// numerical trouble, so the solver stops on them rather than shrinking the region.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum QpError {
    /// clarabel rejected its settings (clarabel's message, as `Debug`).
    #[error("clarabel settings: {0}")]
    Settings(String),
    /// clarabel rejected the problem data (clarabel's message, as `Debug`).
    #[error("clarabel set-up: {0}")]
    SetUp(String),
    /// clarabel ran but found no solution.
    #[error("the QP subproblem was not solved ({0:?})")]
    NotSolved(SolverStatus),
}

/// The local model at the current point.
pub struct Model<'a> {
    /// Number of step variables.
    pub n: usize,
    /// Hessian of the smooth part (row-major `n × n`, symmetric).
    pub hessian: &'a [f64],
    /// Gradient of the smooth part.
    pub gradient: &'a [f64],
    /// One-sided residuals `r_i` with their gradient rows `J_i` (row-major `p × n`).
    pub one_sided: (&'a [f64], &'a [f64]),
    /// Constraint values `c_j` and gradient rows `G_j` (row-major `m × n`).
    pub constraints: (&'a [f64], &'a [f64]),
    /// The ℓ1 penalty on constraint violation.
    pub penalty: f64,
    /// Lower bounds of `d` (trust region ∩ parameter bounds).
    pub lower: &'a [f64],
    /// Upper bounds of `d`.
    pub upper: &'a [f64],
}

/// The subproblem's solution.
#[derive(Clone, Debug)]
pub struct Step {
    /// The step.
    pub d: Vec<f64>,
    /// Multipliers of the linearised constraints (≥ 0), for the KKT test and BFGS.
    pub multipliers: Vec<f64>,
}

impl Model<'_> {
    /// The model's value at step `d`, without the constant part of the smooth term:
    /// `½ dᵀHd + gᵀd + ½ Σ max(0, r + J d)² + ρ Σ max(0, c + G d)`.
    pub fn value(&self, d: &[f64]) -> f64 {
        let n = self.n;
        let dot = |row: &[f64]| row.iter().zip(d).map(|(a, b)| a * b).sum::<f64>();
        let mut v = 0.0;
        for (i, di) in d.iter().enumerate() {
            v += self.gradient[i] * di + 0.5 * di * dot(&self.hessian[i * n..(i + 1) * n]);
        }
        let (r, j) = self.one_sided;
        for (i, ri) in r.iter().enumerate() {
            v += 0.5 * (ri + dot(&j[i * n..(i + 1) * n])).max(0.0).powi(2);
        }
        let (c, g) = self.constraints;
        for (i, ci) in c.iter().enumerate() {
            v += self.penalty * (ci + dot(&g[i * n..(i + 1) * n])).max(0.0);
        }
        v
    }

    /// Solves the QP. `Err` carries clarabel's status when it finds no solution (which
    /// the elastic form should make impossible short of numerical trouble).
    pub fn solve(&self) -> Result<Step, QpError> {
        let n = self.n;
        let p = self.one_sided.0.len();
        let m = self.constraints.0.len();
        let nz = n + p + m;
        // P: upper triangle of the Hessian block, identity on the s block, a tiny
        // regularisation on d (a Gauss-Newton Hessian may be singular).
        let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..n {
            for j in i..n {
                let mut h = self.hessian[i * n + j];
                if i == j {
                    h += 1e-9;
                }
                if h != 0.0 {
                    pi.push(i);
                    pj.push(j);
                    pv.push(h);
                }
            }
        }
        for k in 0..p {
            pi.push(n + k);
            pj.push(n + k);
            pv.push(1.0);
        }
        let mut q = vec![0.0; nz];
        q[..n].copy_from_slice(self.gradient);
        for k in 0..m {
            q[n + p + k] = self.penalty;
        }
        // A z ≤ b, rows in the order: one-sided (2p), constraints (2m), box (2n).
        let mut a = Rows::default();
        a.elastic(self.one_sided.1, self.one_sided.0, n, n);
        let first_constraint_row = a.b.len();
        a.elastic(self.constraints.1, self.constraints.0, n, n + p);
        for k in 0..n {
            a.push(&[(k, 1.0)], self.upper[k]);
            a.push(&[(k, -1.0)], -self.lower[k]);
        }
        let row = a.b.len();
        let b = std::mem::take(&mut a.b);
        let pm = CscMatrix::new_from_triplets(nz, nz, pi, pj, pv);
        let am = CscMatrix::new_from_triplets(row, nz, a.i, a.j, a.v);
        let cones = [NonnegativeConeT(row)];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(200)
            .build()
            .map_err(|e| QpError::Settings(format!("{e:?}")))?;
        let mut solver = DefaultSolver::new(&pm, &q, &am, &b, &cones, settings)
            .map_err(|e| QpError::SetUp(format!("{e:?}")))?;
        solver.solve();
        let s = &solver.solution;
        match s.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            other => return Err(QpError::NotSolved(other)),
        }
        // Clip the step into the box: interior-point solutions sit a hair inside or out.
        let d = (0..n)
            .map(|k| s.x[k].clamp(self.lower[k], self.upper[k]))
            .collect();
        let multipliers = (0..m)
            .map(|k| s.z[first_constraint_row + 2 * k].max(0.0))
            .collect();
        Ok(Step { d, multipliers })
    }
}

/// The inequality rows `A z ≤ b` as triplets.
#[derive(Default)]
struct Rows {
    i: Vec<usize>,
    j: Vec<usize>,
    v: Vec<f64>,
    b: Vec<f64>,
}

impl Rows {
    /// One row `Σ a_k z_k ≤ rhs`.
    fn push(&mut self, entries: &[(usize, f64)], rhs: f64) {
        let row = self.b.len();
        for &(j, v) in entries {
            if v != 0.0 {
                self.i.push(row);
                self.j.push(j);
                self.v.push(v);
            }
        }
        self.b.push(rhs);
    }

    /// For each `k`: `G_k d − w_k ≤ −c_k` and `−w_k ≤ 0`, the slack `w_k` at `slack0 + k`.
    fn elastic(&mut self, g: &[f64], c: &[f64], n: usize, slack0: usize) {
        for (k, ck) in c.iter().enumerate() {
            let mut entries: Vec<(usize, f64)> =
                g[k * n..(k + 1) * n].iter().copied().enumerate().collect();
            entries.push((slack0 + k, -1.0));
            self.push(&entries, -ck);
            self.push(&[(slack0 + k, -1.0)], 0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_and_linear_constraint() {
        // min ½|d|² − (1, 1)·d  s.t.  d0 + d1 ≤ 1, −2 ≤ d ≤ 2: optimum (0.5, 0.5), λ = 0.5.
        let model = Model {
            n: 2,
            hessian: &[1.0, 0.0, 0.0, 1.0],
            gradient: &[-1.0, -1.0],
            one_sided: (&[], &[]),
            constraints: (&[-1.0], &[1.0, 1.0]),
            penalty: 100.0,
            lower: &[-2.0, -2.0],
            upper: &[2.0, 2.0],
        };
        let step = model.solve().unwrap();
        assert!((step.d[0] - 0.5).abs() < 1e-6 && (step.d[1] - 0.5).abs() < 1e-6);
        assert!((step.multipliers[0] - 0.5).abs() < 1e-5);
    }

    #[test]
    fn one_sided_residual_and_elastic_constraint() {
        // Residual 1 + d0 ≤ 0 wanted (one-sided), constraint 3 + d0 ≤ 0 cannot be met in
        // |d| ≤ 1: the elastic slack takes it, d0 = −1.
        let model = Model {
            n: 1,
            hessian: &[0.0],
            gradient: &[0.0],
            one_sided: (&[1.0], &[1.0]),
            constraints: (&[3.0], &[1.0]),
            penalty: 10.0,
            lower: &[-1.0],
            upper: &[1.0],
        };
        let step = model.solve().unwrap();
        assert!((step.d[0] + 1.0).abs() < 1e-6, "{:?}", step.d);
        assert!((model.value(&step.d) - 20.0).abs() < 1e-5);
    }
}
