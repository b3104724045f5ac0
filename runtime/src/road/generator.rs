//! A stand-alone random-road generator: the same discretisation and noise stream as the
//! simulation, without a car, for road statistics and plots.

use nalgebra::{DMatrix, DVector};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_pcg::Pcg64Mcg;

use super::{DelayLine, RandomRoad, RoadFilter};

/// Generates the four wheels' road heights of a [`RandomRoad`] at a fixed step. For a given
/// seed and step it produces exactly the road the simulation drives on.
pub struct RandomRoadGenerator {
    phi: DMatrix<f64>,
    gamma: DMatrix<f64>,
    c: DMatrix<f64>,
    x: DVector<f64>,
    next: DVector<f64>,
    w: DVector<f64>,
    noise_std: f64,
    rng: Pcg64Mcg,
    delay: Option<(f64, [DelayLine; 2])>,
    step: f64,
    steps: usize,
}

impl RandomRoadGenerator {
    /// A generator at speed `v` for wheelbase `L` and track `B` (m), step `dt` (s).
    pub fn new(road: &RandomRoad, v: f64, wheelbase: f64, track: f64, dt: f64, seed: u64) -> Self {
        let f = RoadFilter::new(road, v, wheelbase, track);
        let (phi, gamma) = crate::sim::discretise(&f.a, &f.b_noise, dt);
        let n = f.n_states();
        let delay = f.delay.map(|d| {
            let mut lines = [
                DelayLine::new(d + 2.0 * dt, dt),
                DelayLine::new(d + 2.0 * dt, dt),
            ];
            lines[0].push(0.0);
            lines[1].push(0.0);
            (d, lines)
        });
        RandomRoadGenerator {
            phi,
            gamma,
            noise_std: (f.intensity / dt).sqrt(),
            w: DVector::zeros(f.n_noise()),
            c: f.c,
            x: DVector::zeros(n),
            next: DVector::zeros(n),
            rng: Pcg64Mcg::seed_from_u64(seed),
            delay,
            step: dt,
            steps: 0,
        }
    }

    /// Heights under wheels 1..4 now (m).
    pub fn heights(&self) -> [f64; 4] {
        let mut z: [f64; 4] = std::array::from_fn(|i| row_dot(&self.c, i, &self.x));
        if let Some((d, lines)) = &self.delay {
            let t = self.steps as f64 * self.step;
            z[3] = lines[0].at(t - d);
            z[2] = lines[1].at(t - d);
        }
        z
    }

    /// Advances one step.
    pub fn advance(&mut self) {
        for w in self.w.iter_mut() {
            let n: f64 = self.rng.sample(StandardNormal);
            *w = self.noise_std * n;
        }
        self.next.gemv(1.0, &self.phi, &self.x, 0.0);
        self.next.gemv(1.0, &self.gamma, &self.w, 1.0);
        std::mem::swap(&mut self.x, &mut self.next);
        self.steps += 1;
        if let Some((_, lines)) = &mut self.delay {
            let z0 = row_dot(&self.c, 0, &self.x);
            let z1 = row_dot(&self.c, 1, &self.x);
            lines[0].push(z0);
            lines[1].push(z1);
        }
    }
}

/// Row `i` of `c` times `x`, without a temporary.
fn row_dot(c: &DMatrix<f64>, i: usize, x: &DVector<f64>) -> f64 {
    c.row(i).iter().zip(x.iter()).map(|(a, b)| a * b).sum()
}
