//! The constrained optimum: the smallest body vertical RMS of any linear full-information
//! state feedback whose other RMS values stay within limits, by dual ascent on the LQ
//! weights.
//!
//! Over closed-loop covariances the problem is convex (an SDP), so Lagrangian duality is
//! exact. With normalised constraints `h_j = s_j / c_j² − 1 ≤ 0` (`s_j` a variance, `c_j`
//! its RMS limit) and objective `s_v / s_v⁰` (vertical variance over the passive one), the
//! dual function
//!
//! `g(ν) = min_K  s_v(K)/s_v⁰ + Σ_j ν_j h_j(K)`
//!
//! is one LQ problem (weights `1/s_v⁰` on `z̈_s`, `ν_j/c_j²` on output `j`): one Riccati
//! solve. Its gradient is `h(K_ν)`, the constraint residual, from one Lyapunov solve of the
//! closed loop. `g` is concave; we maximise it over `ν ≥ 0` by projected Newton steps with
//! a finite-difference Hessian on the free multipliers and an Armijo line search (each
//! Hessian column is one more warm-started Riccati and Lyapunov solve, so a step costs
//! about fifteen of them). Every `g(ν)` is a certified lower bound on the optimum (weak
//! duality); `s_v(K_ν)` is an upper bound once `K_ν` is feasible. The result reports both,
//! their gap, and the largest relative constraint violation in RMS.
//!
//! The force multipliers are kept at or above [`FORCE_MULTIPLIER_FLOOR`]: the force
//! weights make `R` positive definite (the body accelerations cover only three of the four
//! force directions; the fourth, warp, would otherwise cost nothing).

use nalgebra::{DMatrix, DVector};

use super::LqError;
use super::plant::LqPlant;
use super::riccati::MAX_STEPS;
use super::synthesis::{LoopRms, OutputWeights, closed_loop_rms, optimal_gain};

/// Newton–Kleinman steps allowed for a line-search trial: a trial that needs more is far
/// from the current point, and halving the step is cheaper than finishing it.
const TRIAL_STEPS: usize = 25;

/// Number of constraints: pitch, roll, 4 deflections, 4 tyre loads, 4 forces.
pub const N_CONSTRAINTS: usize = 14;

/// Smallest force multiplier (normalised units).
pub const FORCE_MULTIPLIER_FLOOR: f64 = 1e-7;

/// The default tolerance: relative RMS violation and relative duality gap.
pub const DEFAULT_TOLERANCE: f64 = 1e-6;

/// RMS limits for the constrained optimum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Pitch angular acceleration RMS (rad/s²).
    pub pitch: f64,
    /// Roll angular acceleration RMS (rad/s²).
    pub roll: f64,
    /// Suspension deflection RMS per corner (m).
    pub deflection: [f64; 4],
    /// Dynamic tyre load RMS per corner (N).
    pub tyre_load: [f64; 4],
    /// Actuator force RMS per corner (N).
    pub force: [f64; 4],
}

impl Limits {
    /// The "equal constraints" of `fcl frontier`: pitch, roll, every deflection and tyre
    /// load at most the passive car's, every force at most `force_rms`.
    pub fn equal_to_passive(passive: &LoopRms, force_rms: f64) -> Self {
        Limits {
            pitch: passive.body[1],
            roll: passive.body[2],
            deflection: passive.deflection,
            tyre_load: passive.tyre_load,
            force: [force_rms; 4],
        }
    }

    /// The limits as one list, in constraint order.
    pub fn to_array(&self) -> [f64; N_CONSTRAINTS] {
        let mut out = [0.0; N_CONSTRAINTS];
        out[0] = self.pitch;
        out[1] = self.roll;
        out[2..6].copy_from_slice(&self.deflection);
        out[6..10].copy_from_slice(&self.tyre_load);
        out[10..14].copy_from_slice(&self.force);
        out
    }
}

/// The RMS values of a closed loop in constraint order.
pub fn constrained_values(rms: &LoopRms) -> [f64; N_CONSTRAINTS] {
    Limits {
        pitch: rms.body[1],
        roll: rms.body[2],
        deflection: rms.deflection,
        tyre_load: rms.tyre_load,
        force: rms.force,
    }
    .to_array()
}

/// The solution of one constrained problem.
#[derive(Debug, Clone)]
pub struct Optimum {
    /// The RMS values of the optimal closed loop.
    pub rms: LoopRms,
    /// Its gain, `f = −K x` over `[vehicle; road]` states.
    pub gain: DMatrix<f64>,
    /// The normalised multipliers `ν` (constraint order, see [`Limits::to_array`]).
    pub multipliers: [f64; N_CONSTRAINTS],
    /// A certified lower bound on the optimal vertical RMS (m/s²): `sqrt(g(ν) s_v⁰)`.
    pub lower_bound: f64,
    /// `(upper − lower) / upper` in vertical variance: the relative duality gap.
    pub duality_gap: f64,
    /// Largest `rms_j / limit_j − 1` over the constraints (≤ 0 means feasible).
    pub max_violation: f64,
    /// Newton steps of the dual ascent.
    pub steps: usize,
    /// Riccati + Lyapunov evaluations in all.
    pub evaluations: usize,
}

impl Optimum {
    /// The optimal body vertical RMS (m/s²).
    pub fn vertical(&self) -> f64 {
        self.rms.body[0]
    }
}

/// One evaluation of the dual function.
#[derive(Clone)]
struct Point {
    nu: [f64; N_CONSTRAINTS],
    k: DMatrix<f64>,
    rms: LoopRms,
    /// Normalised objective `s_v / s_v⁰`.
    objective: f64,
    /// Constraint residuals `h`.
    h: [f64; N_CONSTRAINTS],
    /// `g(ν)`.
    dual: f64,
}

struct Problem<'a> {
    plant: &'a LqPlant,
    limits: [f64; N_CONSTRAINTS],
    scale: f64,
    evaluations: usize,
}

impl Problem<'_> {
    fn lower(&self, j: usize) -> f64 {
        if j >= 10 { FORCE_MULTIPLIER_FLOOR } else { 0.0 }
    }

    /// `−∂h/∂ν` by forward differences, symmetrised: one evaluation per multiplier.
    fn curvature(&mut self, point: &Point) -> Result<DMatrix<f64>, LqError> {
        let mut hess = DMatrix::zeros(N_CONSTRAINTS, N_CONSTRAINTS);
        for j in 0..N_CONSTRAINTS {
            let delta = 1e-6 * point.nu[j].max(1e-3);
            let mut nu = point.nu;
            nu[j] += delta;
            let p = self.eval(nu, &point.k, MAX_STEPS)?;
            for i in 0..N_CONSTRAINTS {
                hess[(i, j)] = (point.h[i] - p.h[i]) / delta;
            }
        }
        Ok((&hess + hess.transpose()) * 0.5)
    }

    /// Evaluates the dual at `nu` from the stabilising gain `warm`, in at most
    /// `max_steps` Newton–Kleinman steps.
    fn eval(
        &mut self,
        nu: [f64; N_CONSTRAINTS],
        warm: &DMatrix<f64>,
        max_steps: usize,
    ) -> Result<Point, LqError> {
        self.evaluations += 1;
        let c = &self.limits;
        let w = |j: usize| nu[j] / (c[j] * c[j]);
        let weights = OutputWeights {
            body: [1.0 / self.scale, w(0), w(1)],
            deflection: std::array::from_fn(|i| w(2 + i)),
            tyre_load: std::array::from_fn(|i| w(6 + i)),
            force: std::array::from_fn(|i| w(10 + i)),
        };
        let care = optimal_gain(self.plant, &weights, Some(warm), max_steps)?;
        let rms = closed_loop_rms(self.plant, &care.k)?;
        let values = constrained_values(&rms);
        let h: [f64; N_CONSTRAINTS] = std::array::from_fn(|j| (values[j] / c[j]).powi(2) - 1.0);
        let objective = rms.body[0].powi(2) / self.scale;
        let dual = objective + nu.iter().zip(&h).map(|(n, h)| n * h).sum::<f64>();
        Ok(Point {
            nu,
            k: care.k,
            rms,
            objective,
            h,
            dual,
        })
    }
}

/// Solves `min vertical RMS subject to limits` on `plant` to relative tolerance `tol`
/// (duality gap and RMS violation), starting from `start` (a previous optimum of the same
/// plant, for sweeps) or from multipliers 0.01 and the passive gain.
///
/// The ascent runs to a violation of `tol / 20` and a gap of `tol / 2`. If it ends with
/// a violation in `(0, tol / 20]`, every
/// limit is tightened by twice that violation and the problem re-solved from there, so the returned gain is
/// feasible for the original limits (`max_violation ≤ 0`; if a re-solve fails, the last
/// solution is returned with its positive violation); the lower bound and gap are
/// then restated for the original limits (the multipliers rescaled to them).
pub fn constrained_optimum(
    plant: &LqPlant,
    limits: &Limits,
    tol: f64,
    start: Option<&Optimum>,
) -> Result<Optimum, LqError> {
    let c = limits.to_array();
    if let Some(j) = c.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(LqError::InvalidInput(format!(
            "RMS limit {} = {} must be finite and positive",
            constraint_name(j),
            c[j]
        )));
    }
    let n = plant.n_states();
    let passive = closed_loop_rms(plant, &DMatrix::zeros(4, n))?;
    let scale = passive.body[0].powi(2);
    // The ascent runs to a twentieth of the tolerance in violation (half in the gap), so
    // that the restoration below costs
    // at most about a fifth of it in the gap.
    let inner = tol / 20.0;
    let gap_tol = tol / 2.0;
    let first = dual_ascent(
        plant,
        c,
        scale,
        inner,
        gap_tol,
        start.map(|s| WarmStart {
            multipliers: s.multipliers,
            gain: s.gain.clone(),
        }),
    )?;
    // Tighten until the solution is feasible for the original limits (once is the rule;
    // the loop covers a second pass that lands just outside again).
    let mut shrink = 1.0;
    let mut shrink_used = 1.0;
    let mut second = first;
    for pass in 0..6 {
        let violation = restated(&second, &c, scale, shrink_used).max_violation;
        if violation <= 0.0 {
            break;
        }
        // Twice the violation, doubling on every further pass.
        shrink *= 1.0 - 2f64.powi(pass + 1) * violation.max(inner);
        let tight = c.map(|v| v * shrink);
        let warm = WarmStart {
            multipliers: second.multipliers,
            gain: second.gain.clone(),
        };
        let steps = (second.steps, second.evaluations);
        // A restoration pass that fails (an ill-conditioned, nearly cheap-control
        // problem) leaves the previous solution, whose violation is then reported.
        let Ok(next) = dual_ascent(plant, tight, scale, inner, gap_tol, Some(warm)) else {
            break;
        };
        shrink_used = shrink;
        second = next;
        second.steps += steps.0;
        second.evaluations += steps.1;
    }
    Ok(restated(&second, &c, scale, shrink_used))
}

/// `o` (solved for the limits `c · shrink`) restated against the limits `c`: the same
/// Lagrangian weights `ν/c'²` are `μ/c²` with `μ = ν / shrink²`, so the bound stays
/// certified.
fn restated(o: &Optimum, c: &[f64; N_CONSTRAINTS], scale: f64, shrink: f64) -> Optimum {
    let mu = o.multipliers.map(|v| v / (shrink * shrink));
    let values = constrained_values(&o.rms);
    let h: [f64; N_CONSTRAINTS] = std::array::from_fn(|j| (values[j] / c[j]).powi(2) - 1.0);
    let objective = o.rms.body[0].powi(2) / scale;
    let dual = objective + mu.iter().zip(&h).map(|(m, h)| m * h).sum::<f64>();
    Optimum {
        multipliers: mu,
        lower_bound: (dual.max(0.0) * scale).sqrt(),
        duality_gap: (objective - dual) / objective,
        max_violation: max_violation(&h),
        ..o.clone()
    }
}

/// Where a dual ascent starts: multipliers and the gain they gave (a previous optimum of
/// the same plant, so the first Riccati solve is warm).
struct WarmStart {
    multipliers: [f64; N_CONSTRAINTS],
    gain: DMatrix<f64>,
}

/// The quasi-Newton model of `−∇²g` over all multipliers: from finite differences at the
/// start and whenever the model fails, BFGS updates in between.
struct Curvature {
    /// The current model; `None` when it must be rebuilt by differences.
    model: Option<DMatrix<f64>>,
    /// The model was rebuilt for the current point (so a failed step is not staleness).
    fresh: bool,
    /// Take scaled gradient steps (unit curvature) instead of Newton steps.
    use_gradient: bool,
}

/// The most dual steps before the ascent reports what it has.
const MAX_DUAL_STEPS: usize = 200;

/// A feasible point whose dual rose by less than 1e-10 relative over this many steps is as
/// far as the arithmetic goes.
const STALL: usize = 25;

/// Multipliers within this of their bound whose gradient pushes them further down are
/// held at the bound (Bertsekas' ε-active set, so that the projection cannot turn a Newton
/// step into a descent).
const EPSILON: f64 = 1e-6;

/// The dual ascent itself on normalised limits `c`, objective scale `scale` (the passive
/// vertical variance): stops at a relative violation `tol` and a relative gap `gap_tol`.
fn dual_ascent(
    plant: &LqPlant,
    c: [f64; N_CONSTRAINTS],
    scale: f64,
    tol: f64,
    gap_tol: f64,
    start: Option<WarmStart>,
) -> Result<Optimum, LqError> {
    let n = plant.n_states();
    let mut problem = Problem {
        plant,
        limits: c,
        scale,
        evaluations: 0,
    };
    let start = start.unwrap_or_else(|| WarmStart {
        multipliers: std::array::from_fn(|j| problem.lower(j).max(0.01)),
        gain: DMatrix::zeros(4, n),
    });
    let mut point = problem.eval(start.multipliers, &start.gain, MAX_STEPS)?;
    let mut curvature = Curvature {
        model: None,
        fresh: false,
        use_gradient: false,
    };
    let mut history: Vec<f64> = Vec::new();
    for step in 0..MAX_DUAL_STEPS {
        let violation = max_violation(&point.h);
        let gap = (point.objective - point.dual).abs() / point.objective;
        if violation <= tol && gap <= gap_tol {
            return Ok(finish(&point, &problem, step));
        }
        if point.nu.iter().any(|v| *v > 1e12) {
            return Err(LqError::Infeasible);
        }
        // A feasible point whose dual has stopped rising is as far as the arithmetic
        // goes; the gap reported says how far.
        history.push(point.dual);
        if violation <= tol
            && history.len() > STALL
            && point.dual - history[history.len() - 1 - STALL] <= 1e-10 * point.dual.abs()
        {
            return Ok(finish(&point, &problem, step));
        }
        let neg = curvature.model_at(&mut problem, &point);
        let active = ActiveSet::at(&problem, &point);
        let direction = active.direction(&neg, &point, curvature.use_gradient);
        match line_search(&mut problem, &point, &active, &direction) {
            Some(p) => {
                curvature.update(&point, &p);
                point = p;
            }
            // The quasi-Newton model is stale: rebuild it once; if a fresh model finds no
            // ascent, try one scaled gradient step; if that fails too, the dual has
            // converged as far as the arithmetic allows.
            None if curvature.use_gradient => return Ok(finish(&point, &problem, step)),
            None if curvature.fresh => curvature.use_gradient = true,
            None => curvature.model = None,
        }
    }
    Ok(finish(&point, &problem, MAX_DUAL_STEPS))
}

impl Curvature {
    /// The model at `point`, rebuilt by differences when there is none. A failed
    /// difference (a Riccati solve that does not settle) leaves the scaled gradient, with
    /// unit curvature.
    fn model_at(&mut self, problem: &mut Problem<'_>, point: &Point) -> DMatrix<f64> {
        if let Some(c) = &self.model {
            return c.clone();
        }
        self.fresh = true;
        let c = problem.curvature(point).unwrap_or_else(|_| {
            self.use_gradient = true;
            DMatrix::identity(N_CONSTRAINTS, N_CONSTRAINTS)
        });
        self.model = Some(c.clone());
        c
    }

    /// After an accepted step from `from` to `to`: the BFGS update of the model (when the
    /// step has positive curvature), and back to Newton steps after a gradient step.
    fn update(&mut self, from: &Point, to: &Point) {
        let sv = DVector::from_iterator(
            N_CONSTRAINTS,
            (0..N_CONSTRAINTS).map(|j| to.nu[j] - from.nu[j]),
        );
        let yv = DVector::from_iterator(
            N_CONSTRAINTS,
            (0..N_CONSTRAINTS).map(|j| from.h[j] - to.h[j]),
        );
        let sy = sv.dot(&yv);
        if let Some(c) = self.model.as_mut()
            && sy > 1e-12 * sv.norm() * yv.norm()
        {
            let bs = &*c * &sv;
            let sbs = sv.dot(&bs);
            if sbs > 0.0 {
                *c += &yv * yv.transpose() / sy - &bs * bs.transpose() / sbs;
            }
        }
        self.fresh = false;
        if self.use_gradient {
            self.use_gradient = false;
            self.model = None;
        }
    }
}

/// The multipliers a step may move (`free`) and those held at their lower bound
/// (`bound`), by the ε-active rule.
struct ActiveSet {
    free: Vec<usize>,
    bound: Vec<usize>,
}

impl ActiveSet {
    fn at(problem: &Problem<'_>, point: &Point) -> Self {
        let bound: Vec<usize> = (0..N_CONSTRAINTS)
            .filter(|&j| point.nu[j] - problem.lower(j) <= EPSILON && point.h[j] < 0.0)
            .collect();
        let free = (0..N_CONSTRAINTS).filter(|j| !bound.contains(j)).collect();
        ActiveSet { free, bound }
    }

    /// The ascent direction over the free multipliers: the Newton step of the model
    /// `neg` (regularised), or a scaled gradient step when asked for or when the model is
    /// not numerically definite.
    fn direction(&self, neg: &DMatrix<f64>, point: &Point, use_gradient: bool) -> DVector<f64> {
        let free = &self.free;
        let m = free.len();
        let mut system = DMatrix::from_fn(m, m, |r, c| neg[(free[r], free[c])]);
        let reg = 1e-10 * system.diagonal().abs().max().max(1e-12);
        for i in 0..m {
            system[(i, i)] += reg;
        }
        let rhs = DVector::from_iterator(m, free.iter().map(|&j| point.h[j]));
        let gradient_step = |system: &DMatrix<f64>| {
            DVector::from_iterator(m, (0..m).map(|i| rhs[i] / system[(i, i)].abs().max(1e-12)))
        };
        if use_gradient {
            gradient_step(&system)
        } else {
            match system.clone().cholesky() {
                Some(ch) => ch.solve(&rhs),
                None => gradient_step(&system),
            }
        }
    }
}

/// Projected Armijo search on `g` along `direction`, within a trust region: no multiplier
/// grows by more than a factor of four (or by four, from near zero) in one step. `None`
/// when thirty halvings find no acceptable point.
fn line_search(
    problem: &mut Problem<'_>,
    point: &Point,
    active: &ActiveSet,
    direction: &DVector<f64>,
) -> Option<Point> {
    let mut t: f64 = 1.0;
    for (idx, &j) in active.free.iter().enumerate() {
        let cap = 3.0 * point.nu[j].max(1.0);
        if direction[idx] > cap {
            t = t.min(cap / direction[idx]);
        }
    }
    for _ in 0..30 {
        let mut nu = point.nu;
        // The box [ν/4, 4ν] (from near zero: [bound, ν + 3]) keeps every trial close
        // enough for a warm-started Riccati solve; it contains the current point, so
        // the projected search still ascends for small steps.
        for (idx, &j) in active.free.iter().enumerate() {
            let floor = if point.nu[j] > EPSILON {
                point.nu[j] / 4.0
            } else {
                problem.lower(j)
            };
            nu[j] = (nu[j] + t * direction[idx]).max(floor.max(problem.lower(j)));
        }
        for &j in &active.bound {
            nu[j] = problem.lower(j);
        }
        // A failed solve (a step far outside the region the warm start covers) is a
        // rejected step.
        let Ok(trial) = problem.eval(nu, &point.k, TRIAL_STEPS) else {
            t *= 0.5;
            continue;
        };
        if acceptable(point, &trial) {
            return Some(trial);
        }
        t *= 0.5;
    }
    None
}

/// Armijo's sufficient ascent of `g`, or, near the optimum where `g` changes by less than
/// its rounding error, a step that keeps `g` within that error and reduces the violation.
fn acceptable(point: &Point, trial: &Point) -> bool {
    let predicted: f64 = (0..N_CONSTRAINTS)
        .map(|j| point.h[j] * (trial.nu[j] - point.nu[j]))
        .sum();
    let noise = 1e-12 * point.dual.abs().max(1.0);
    let ascent = trial.dual >= point.dual + 1e-4 * predicted.max(0.0);
    let level =
        trial.dual >= point.dual - noise && max_violation(&trial.h) < max_violation(&point.h);
    ascent || level
}

/// Largest relative RMS violation `sqrt(1 + h) − 1`.
fn max_violation(h: &[f64; N_CONSTRAINTS]) -> f64 {
    h.iter()
        .map(|h| (1.0 + h).max(0.0).sqrt() - 1.0)
        .fold(f64::NEG_INFINITY, f64::max)
}

fn finish(point: &Point, problem: &Problem<'_>, steps: usize) -> Optimum {
    let lower = point.dual.max(0.0);
    Optimum {
        rms: point.rms,
        gain: point.k.clone(),
        multipliers: point.nu,
        lower_bound: (lower * problem.scale).sqrt(),
        duality_gap: (point.objective - point.dual) / point.objective,
        max_violation: max_violation(&point.h),
        steps,
        evaluations: problem.evaluations,
    }
}

/// A constraint's name in messages, in constraint order.
pub fn constraint_name(j: usize) -> String {
    match j {
        0 => "pitch".into(),
        1 => "roll".into(),
        2..=5 => format!("deflection (wheel {})", j - 1),
        6..=9 => format!("tyre load (wheel {})", j - 5),
        _ => format!("force (wheel {})", j - 9),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fcl_runtime::road::RandomRoad;
    use fcl_runtime::vehicle::VehicleParams;

    fn paper_plant(speed: f64) -> LqPlant {
        LqPlant::on_road(&VehicleParams::paper2018(), &RandomRoad::paper2018(), speed).unwrap()
    }

    #[test]
    fn equal_constraints_optimum_is_feasible_with_a_small_gap() {
        let plant = paper_plant(20.0);
        let passive = closed_loop_rms(&plant, &DMatrix::zeros(4, plant.n_states())).unwrap();
        let limits = Limits::equal_to_passive(&passive, 2000.0);
        let opt = constrained_optimum(&plant, &limits, DEFAULT_TOLERANCE, None).unwrap();
        assert!(opt.max_violation <= 0.0, "{}", opt.max_violation);
        assert!(
            opt.duality_gap.abs() <= DEFAULT_TOLERANCE,
            "{}",
            opt.duality_gap
        );
        assert!(opt.lower_bound <= opt.vertical() * (1.0 + 1e-9));
        assert!(opt.vertical() < passive.body[0]);
    }
}
