//! The plant augmented with the road filter, discretised at the plant step.
//!
//! The hot loop is one dense matrix-vector product per step. The state is padded to a
//! fixed [`MAX_STATES`] entries and matrices are stored as fixed-length columns, so the
//! product is `Σ_j column_j · z_j` over fixed-size arrays, which the compiler unrolls and
//! vectorises; nothing allocates after construction.

use nalgebra::DMatrix;

use crate::road::RoadFilter;
use crate::vehicle::{FullCarModel, N_STATES};

/// Most plant states: 14 vehicle states and at most 5 road-filter states, padded to a
/// multiple of 4 for vector registers.
pub(crate) const MAX_STATES: usize = 20;
/// Most plant inputs: 4 forces, 2 noise channels and 4 exogenous road heights.
pub(crate) const MAX_INPUTS: usize = 10;

type Column = [f64; MAX_STATES];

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
    n_inputs: usize,
    /// Columns of `[Φ Γ]` (exact ZOH) or of `[A B]` (RK4), `n + m` of them.
    columns: Vec<Column>,
    n_states: usize,
    /// Whether the CPU has AVX (then the product runs 4 lanes wide; same results).
    avx: bool,
    /// Current state (padded with zeros).
    pub x: Column,
    /// Inputs held over the next step.
    pub u: [f64; MAX_INPUTS],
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
        assert!(
            n <= MAX_STATES && m <= MAX_INPUTS,
            "road filter larger than planned"
        );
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
        let (first, second) = match integrator {
            Integrator::ExactZoh => discretise(&a, &b, step),
            Integrator::Rk4 => (a, b),
        };
        let column = |mat: &DMatrix<f64>, j: usize| -> Column {
            std::array::from_fn(|i| if i < n { mat[(i, j)] } else { 0.0 })
        };
        let columns = (0..n)
            .map(|j| column(&first, j))
            .chain((0..m).map(|j| column(&second, j)))
            .collect();
        Plant {
            integrator,
            step,
            n_inputs: m,
            columns,
            n_states: n,
            avx: has_avx(),
            x: [0.0; MAX_STATES],
            u: [0.0; MAX_INPUTS],
        }
    }

    /// `first · x + second · u` for the stored column pair.
    fn apply(&self, x: &Column) -> Column {
        let u = &self.u[..self.n_inputs];
        #[cfg(target_arch = "x86_64")]
        if self.avx {
            // SAFETY: `avx` is true only if the CPU reported AVX support at construction.
            return unsafe { combine_avx(&self.columns, self.n_states, x, u) };
        }
        combine(&self.columns, self.n_states, x, u)
    }

    /// Advances `x` by one step with `u` held.
    pub fn advance(&mut self) {
        match self.integrator {
            Integrator::ExactZoh => {
                let u = &self.u[..self.n_inputs];
                #[cfg(target_arch = "x86_64")]
                if self.avx {
                    // SAFETY: `avx` is true only if the CPU reported AVX support.
                    unsafe { combine_in_place_avx(&self.columns, self.n_states, &mut self.x, u) };
                    return;
                }
                self.x = combine(&self.columns, self.n_states, &self.x, u);
            }
            Integrator::Rk4 => {
                let h = self.step;
                let offset = |x: &Column, k: &Column, c: f64| -> Column {
                    std::array::from_fn(|i| x[i] + c * k[i])
                };
                let k1 = self.apply(&self.x);
                let k2 = self.apply(&offset(&self.x, &k1, 0.5 * h));
                let k3 = self.apply(&offset(&self.x, &k2, 0.5 * h));
                let k4 = self.apply(&offset(&self.x, &k3, h));
                for i in 0..MAX_STATES {
                    self.x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
        }
    }
}

/// `Σ_j columns[j] · z_j` with `z = [x[..n_states]; u]`. Each output element is summed in
/// the same order whatever the vector width, and no fused multiply-add is used, so the
/// generic and the AVX builds give bit-identical results (runs stay reproducible across
/// machines).
#[inline(always)]
fn combine(columns: &[Column], n_states: usize, x: &Column, u: &[f64]) -> Column {
    let mut y = [0.0; MAX_STATES];
    let (state_cols, input_cols) = columns.split_at(n_states);
    for (col, &xj) in state_cols.iter().zip(x.iter()) {
        for (yi, ci) in y.iter_mut().zip(col) {
            *yi += ci * xj;
        }
    }
    for (col, &uj) in input_cols.iter().zip(u) {
        for (yi, ci) in y.iter_mut().zip(col) {
            *yi += ci * uj;
        }
    }
    y
}

/// [`combine`] compiled for AVX (4 lanes instead of SSE2's 2).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn combine_avx(columns: &[Column], n_states: usize, x: &Column, u: &[f64]) -> Column {
    combine(columns, n_states, x, u)
}

/// [`combine_avx`] writing its result over `x`: the result stays in vector registers until
/// the final store instead of going through a returned array and a `memcpy`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn combine_in_place_avx(columns: &[Column], n_states: usize, x: &mut Column, u: &[f64]) {
    *x = combine(columns, n_states, x, u);
}

fn has_avx() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn avx_and_generic_products_are_bit_identical() {
        let columns: Vec<Column> = (0..27)
            .map(|j| std::array::from_fn(|i| ((i * 31 + j * 17) % 13) as f64 / 7.0 - 0.9))
            .collect();
        let x: Column = std::array::from_fn(|i| (i as f64 * 0.37).sin());
        let u = [0.3, -1.7, 2.2, 0.01, 1e-3, -4.0, 0.5, 0.25];
        let generic = combine(&columns, 19, &x, &u);
        #[cfg(target_arch = "x86_64")]
        if has_avx() {
            // SAFETY: AVX support was just checked.
            let avx = unsafe { combine_avx(&columns, 19, &x, &u) };
            assert_eq!(generic, avx);
        }
        let direct: f64 = (0..19).map(|j| columns[j][5] * x[j]).sum::<f64>()
            + (0..8).map(|j| columns[19 + j][5] * u[j]).sum::<f64>();
        assert!((generic[5] - direct).abs() < 1e-12);
    }
}
