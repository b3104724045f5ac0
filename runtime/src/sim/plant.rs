//! The plant augmented with the road filter, discretised at the plant step.

use nalgebra::{DMatrix, DVector};

use crate::road::RoadFilter;
use crate::vehicle::{FullCarModel, N_STATES};

/// How the plant is advanced over one step with its inputs held constant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Exact zero-order-hold discretisation: `x⁺ = Φ x + Γ u`, `Φ = e^{A Δt}`, computed
    /// once from the matrix exponential of the augmented `[[A, B], [0, 0]] Δt`. Exact for
    /// held inputs at any step.
    #[default]
    ExactZoh,
    /// Classic fourth-order Runge–Kutta with the inputs held over the step.
    Rk4,
}

/// `ẋ = A x + B u` with `x = [vehicle (14); road filter (nr)]` and
/// `u = [forces (4); noise (nw); exogenous road heights (nd)]`, and its discrete form.
pub(crate) struct Plant {
    integrator: Integrator,
    step: f64,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    phi: DMatrix<f64>,
    gamma: DMatrix<f64>,
    /// Current state and scratch, so that `advance` never allocates.
    pub x: DVector<f64>,
    next: DVector<f64>,
    pub u: DVector<f64>,
    k: [DVector<f64>; 4],
    tmp: DVector<f64>,
}

impl Plant {
    /// Builds the augmented plant. `exogenous` lists the wheels whose road height is an
    /// input rather than a filter output.
    pub fn new(
        model: &FullCarModel,
        filter: Option<&RoadFilter>,
        exogenous: &[usize],
        integrator: Integrator,
        step: f64,
    ) -> Self {
        let nr = filter.map_or(0, RoadFilter::n_states);
        let nw = filter.map_or(0, RoadFilter::n_noise);
        let n = N_STATES + nr;
        let m = 4 + nw + exogenous.len();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, m);
        for r in 0..N_STATES {
            for c in 0..N_STATES {
                a[(r, c)] = model.a[(r, c)];
            }
            for c in 0..4 {
                b[(r, c)] = model.b_force[(r, c)];
            }
            for (j, &wheel) in exogenous.iter().enumerate() {
                b[(r, 4 + nw + j)] = model.b_road[(r, wheel)];
            }
        }
        if let Some(f) = filter {
            // Vehicle driven by the filter outputs: B_road C_r.
            let coupling = DMatrix::from_fn(N_STATES, 4, |r, c| model.b_road[(r, c)]) * &f.c;
            a.view_mut((0, N_STATES), (N_STATES, nr))
                .copy_from(&coupling);
            a.view_mut((N_STATES, N_STATES), (nr, nr)).copy_from(&f.a);
            b.view_mut((N_STATES, 4), (nr, nw)).copy_from(&f.b_noise);
        }
        let (phi, gamma) = discretise(&a, &b, step);
        Plant {
            integrator,
            step,
            a,
            b,
            phi,
            gamma,
            x: DVector::zeros(n),
            next: DVector::zeros(n),
            u: DVector::zeros(m),
            k: std::array::from_fn(|_| DVector::zeros(n)),
            tmp: DVector::zeros(n),
        }
    }

    /// Advances `x` by one step with `u` held.
    pub fn advance(&mut self) {
        match self.integrator {
            Integrator::ExactZoh => {
                self.next.gemv(1.0, &self.phi, &self.x, 0.0);
                self.next.gemv(1.0, &self.gamma, &self.u, 1.0);
            }
            Integrator::Rk4 => {
                let h = self.step;
                // Bu is constant over the step: keep it in `next` meanwhile.
                self.next.gemv(1.0, &self.b, &self.u, 0.0);
                let stages = [0.0, 0.5, 0.5, 1.0];
                for (s, &c) in stages.iter().enumerate() {
                    self.tmp.copy_from(&self.x);
                    if s > 0 {
                        self.tmp.axpy(c * h, &self.k[s - 1], 1.0);
                    }
                    self.k[s].copy_from(&self.next);
                    self.k[s].gemv(1.0, &self.a, &self.tmp, 1.0);
                }
                self.next.copy_from(&self.x);
                self.next.axpy(h / 6.0, &self.k[0], 1.0);
                self.next.axpy(h / 3.0, &self.k[1], 1.0);
                self.next.axpy(h / 3.0, &self.k[2], 1.0);
                self.next.axpy(h / 6.0, &self.k[3], 1.0);
            }
        }
        std::mem::swap(&mut self.x, &mut self.next);
    }
}

/// Zero-order-hold discretisation: `exp([[A, B], [0, 0]] h) = [[Φ, Γ], [0, I]]`.
pub(crate) fn discretise(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    h: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, m) = (a.nrows(), b.ncols());
    let mut aug = DMatrix::zeros(n + m, n + m);
    aug.view_mut((0, 0), (n, n)).copy_from(&(a * h));
    aug.view_mut((0, n), (n, m)).copy_from(&(b * h));
    let e = aug.exp();
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    )
}
