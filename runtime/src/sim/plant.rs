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
    shape: Shape,
    /// Whether the CPU has AVX and FMA (then the product runs 4 lanes wide with fused
    /// instructions; same results).
    fma: bool,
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
        let columns: Vec<Column> = (0..n)
            .map(|j| column(&first, j))
            .chain((0..m).map(|j| column(&second, j)))
            .collect();
        // The vehicle states and the forces do not reach the road filter, so their columns
        // are exact zeros in the filter's rows (whatever the integrator); checked, not assumed.
        let short = |cols: &[Column]| {
            cols.iter()
                .all(|c| c[SHORT_ROWS..].iter().all(|v| *v == 0.0))
        };
        let shape = Shape {
            n_states: n,
            short: short(&columns[..N_STATES]) && short(&columns[n..n + 4]),
        };
        Plant {
            integrator,
            step,
            n_inputs: m,
            columns,
            shape,
            fma: has_fma(),
            x: [0.0; MAX_STATES],
            u: [0.0; MAX_INPUTS],
        }
    }

    /// Vehicle and road-filter states.
    pub fn n_states(&self) -> usize {
        self.shape.n_states
    }

    /// Whether the road-filter rows of the product are exact zeros in the vehicle-state
    /// and force columns, so that the filter states evolve the same whatever the car and
    /// its controller do (a road can then be recorded once and replayed).
    pub fn road_is_autonomous(&self) -> bool {
        let n = self.shape.n_states;
        let car_columns = self.columns[..N_STATES]
            .iter()
            .chain(&self.columns[n..n + 4]);
        car_columns
            .into_iter()
            .all(|c| c[N_STATES..n].iter().all(|v| *v == 0.0))
    }

    /// `first · x + second · u` for the stored column pair.
    fn apply(&self, x: &Column) -> Column {
        let u = &self.u[..self.n_inputs];
        #[cfg(target_arch = "x86_64")]
        if self.fma {
            // SAFETY: `fma` is true only if the CPU reported AVX and FMA at construction.
            return unsafe { combine_fma(&self.columns, self.shape, x, u) };
        }
        combine(&self.columns, self.shape, x, u)
    }

    /// Advances `x` by one step with `u` held; returns [`vehicle_squared_norm`] of the new
    /// state (computed while the state is still in registers), for the divergence check.
    pub fn advance(&mut self) -> f64 {
        match self.integrator {
            Integrator::ExactZoh => {
                let u = &self.u[..self.n_inputs];
                #[cfg(target_arch = "x86_64")]
                if self.fma {
                    // SAFETY: `fma` is true only if the CPU reported AVX and FMA.
                    return unsafe {
                        combine_in_place_fma(&self.columns, self.shape, &mut self.x, u)
                    };
                }
                self.x = combine(&self.columns, self.shape, &self.x, u);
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
        vehicle_squared_norm(&self.x)
    }
}

/// `Σ x_i²` over the vehicle states (the first [`N_STATES`] entries), in four lanes added
/// pairwise.
#[inline(always)]
pub(super) fn vehicle_squared_norm(x: &Column) -> f64 {
    const { assert!(N_STATES > 12 && N_STATES <= 16) };
    let lanes: [f64; 4] = std::array::from_fn(|i| {
        let last = if 12 + i < N_STATES {
            x[12 + i] * x[12 + i]
        } else {
            0.0
        };
        ((x[i] * x[i] + x[4 + i] * x[4 + i]) + x[8 + i] * x[8 + i]) + last
    });
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3])
}

/// Rows from which on the short columns of a [`Shape`] are exact zeros: the road filter's
/// rows (16 and up; rows 14 and 15 share a vector with vehicle rows).
const SHORT_ROWS: usize = 16;

/// Which columns of the product may skip their last vector of rows, being exact zeros
/// there.
#[derive(Debug, Clone, Copy)]
struct Shape {
    n_states: usize,
    /// Whether the vehicle-state columns and the force columns are zero from row
    /// [`SHORT_ROWS`] on.
    short: bool,
}

/// `Σ_j columns[j] · z_j` with `z = [x[..n_states]; u]`, as two partial sums added at the
/// end. The terms go in four groups: the vehicle-state columns, the road-filter state
/// columns, the inputs after the forces (noise, exogenous heights), and the forces last
/// (they come from the controller, so the other terms are summed by the time they arrive);
/// within each group the columns alternate between the two sums, starting with the first,
/// and each sum is accumulated in order by fused multiply-adds. If the shape is short, the
/// vehicle-state and force columns skip the rows where they are exact zeros, which changes
/// nothing but the sign of a zero.
///
/// Two partial sums halve the chain of dependent operations per output (a single chain of
/// 27 additions kept the product latency-bound), and a fused multiply-add is one rounding
/// instead of two. `f64::mul_add` is correctly rounded on every target (an instruction where
/// the CPU has FMA, the C library's `fma` otherwise), and the summation order is fixed
/// whatever the vector width, so the generic and the AVX + FMA builds give bit-identical
/// results and runs stay reproducible across machines. Against the plain sequential sum,
/// results differ in the last bits only.
#[inline(always)]
fn combine(columns: &[Column], shape: Shape, x: &Column, u: &[f64]) -> Column {
    let n = shape.n_states;
    let (vehicle, rest) = columns.split_at(N_STATES);
    let vehicle: &[Column; N_STATES] = vehicle.try_into().expect("the vehicle's columns");
    let (filter, input_cols) = rest.split_at(n - N_STATES);
    let (forces, others) = input_cols[..u.len()].split_at(4);
    let forces: &[Column; 4] = forces.try_into().expect("four force columns");
    let x_vehicle: &[f64; N_STATES] = x[..N_STATES].try_into().expect("the vehicle's states");
    let u_forces: &[f64; 4] = u[..4].try_into().expect("four forces");
    let mut sums = [[0.0; MAX_STATES]; 2];
    if shape.short {
        accumulate_fixed::<SHORT_ROWS, N_STATES>(&mut sums, vehicle, x_vehicle);
    } else {
        accumulate_fixed::<MAX_STATES, N_STATES>(&mut sums, vehicle, x_vehicle);
    }
    accumulate::<MAX_STATES>(&mut sums, filter, &x[N_STATES..n]);
    accumulate::<MAX_STATES>(&mut sums, others, &u[4..]);
    if shape.short {
        accumulate_fixed::<SHORT_ROWS, 4>(&mut sums, forces, u_forces);
    } else {
        accumulate_fixed::<MAX_STATES, 4>(&mut sums, forces, u_forces);
    }
    std::array::from_fn(|i| sums[0][i] + sums[1][i])
}

/// [`accumulate`] over a fixed, even number of columns, so that the loops unroll.
#[inline(always)]
fn accumulate_fixed<const R: usize, const K: usize>(
    sums: &mut [Column; 2],
    columns: &[Column; K],
    z: &[f64; K],
) {
    const { assert!(K.is_multiple_of(2)) };
    let [even, odd] = sums;
    for j in (0..K).step_by(2) {
        for i in 0..R {
            even[i] = columns[j][i].mul_add(z[j], even[i]);
            odd[i] = columns[j + 1][i].mul_add(z[j + 1], odd[i]);
        }
    }
}

/// Adds `Σ_j columns[j][..R] · z_j` to `sums`, even `j` to `sums[0]` and odd `j` to
/// `sums[1]`.
#[inline(always)]
fn accumulate<const R: usize>(sums: &mut [Column; 2], columns: &[Column], z: &[f64]) {
    let [even, odd] = sums;
    let mut pairs = columns.chunks_exact(2);
    for (pair, zj) in (&mut pairs).zip(z.chunks_exact(2)) {
        for i in 0..R {
            even[i] = pair[0][i].mul_add(zj[0], even[i]);
            odd[i] = pair[1][i].mul_add(zj[1], odd[i]);
        }
    }
    if let ([last], [zj, ..]) = (pairs.remainder(), &z[columns.len() & !1..]) {
        for i in 0..R {
            even[i] = last[i].mul_add(*zj, even[i]);
        }
    }
}

/// [`combine`] compiled for AVX and FMA (4 lanes, one fused instruction per term).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
fn combine_fma(columns: &[Column], shape: Shape, x: &Column, u: &[f64]) -> Column {
    combine(columns, shape, x, u)
}

/// [`combine_fma`] writing its result over `x`: the result stays in vector registers until
/// the final store instead of going through a returned array and a `memcpy`. Returns
/// [`vehicle_squared_norm`] of the result.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
fn combine_in_place_fma(columns: &[Column], shape: Shape, x: &mut Column, u: &[f64]) -> f64 {
    *x = combine(columns, shape, x, u);
    vehicle_squared_norm(x)
}

/// Whether the fast product can run: the CPU has AVX and FMA.
pub(super) fn has_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx") && std::arch::is_x86_feature_detected!("fma")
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
    fn fma_and_generic_products_are_bit_identical_and_short_columns_change_nothing() {
        let dense: Vec<Column> = (0..MAX_STATES + MAX_INPUTS)
            .map(|j| std::array::from_fn(|i| ((i * 31 + j * 17) % 13) as f64 / 7.0 - 0.9))
            .collect();
        let x: Column = std::array::from_fn(|i| (i as f64 * 0.37).sin());
        let inputs = [0.3, -1.7, 2.2, 0.01, 1e-3, -4.0, 0.5, 0.25, 7.5, -0.125];
        // An odd and an even number of columns (the remainder path and none), as the
        // random roads (19 states + 8 inputs) and the deterministic ones (14 + 8) have.
        for (n, m) in [(19, 8), (14, 8), (18, 10), (14, 4)] {
            // The plant's structure: vehicle state and force columns zero from SHORT_ROWS.
            let mut columns = dense.clone();
            for (j, col) in columns.iter_mut().enumerate() {
                if j < N_STATES || (n..n + 4).contains(&j) {
                    col[SHORT_ROWS..].fill(0.0);
                }
            }
            let short = Shape {
                n_states: n,
                short: true,
            };
            let u = &inputs[..m];
            let generic = combine(&columns, short, &x, u);
            #[cfg(target_arch = "x86_64")]
            if has_fma() {
                // SAFETY: AVX and FMA support were just checked.
                let fast = unsafe { combine_fma(&columns, short, &x, u) };
                assert_eq!(generic.map(f64::to_bits), fast.map(f64::to_bits));
                let mut in_place = x;
                // SAFETY: as above.
                let norm = unsafe { combine_in_place_fma(&columns, short, &mut in_place, u) };
                assert_eq!(norm.to_bits(), vehicle_squared_norm(&generic).to_bits());
                assert_eq!(generic.map(f64::to_bits), in_place.map(f64::to_bits));
            }
            // Skipping the zero rows changes no value (the same groups over all rows), and
            // nothing at all in the other rows.
            let mut sums = [[0.0; MAX_STATES]; 2];
            accumulate::<MAX_STATES>(&mut sums, &columns[..N_STATES], &x[..N_STATES]);
            accumulate::<MAX_STATES>(&mut sums, &columns[N_STATES..n], &x[N_STATES..n]);
            accumulate::<MAX_STATES>(&mut sums, &columns[n + 4..n + m], &u[4..]);
            accumulate::<MAX_STATES>(&mut sums, &columns[n..n + 4], &u[..4]);
            let everything: Column = std::array::from_fn(|i| sums[0][i] + sums[1][i]);
            assert_eq!(generic, everything);
            assert_eq!(
                generic[..SHORT_ROWS]
                    .iter()
                    .map(|v| v.to_bits())
                    .collect::<Vec<_>>(),
                everything[..SHORT_ROWS]
                    .iter()
                    .map(|v| v.to_bits())
                    .collect::<Vec<_>>()
            );
            for i in 0..MAX_STATES {
                let direct: f64 = (0..n).map(|j| columns[j][i] * x[j]).sum::<f64>()
                    + (0..m).map(|j| columns[n + j][i] * u[j]).sum::<f64>();
                assert!((generic[i] - direct).abs() < 1e-12, "n = {n}, row {i}");
            }
        }
    }
}
