//! The ISO 2631-1 (1997) Wk frequency weighting for vertical whole-body acceleration.
//!
//! Wk is the product of four analog sections (Annex A of the standard):
//! band-limiting high pass (f1 = 0.4 Hz) and low pass (f2 = 100 Hz), both second-order
//! Butterworth (Q1 = 1/√2); the acceleration–velocity transition
//! `(1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)` with f3 = f4 = 12.5 Hz, Q4 = 0.63; and the
//! upward step `(ω5/ω6)² (1 + s/(Q5 ω5) + s²/ω5²) / (1 + s/(Q6 ω6) + s²/ω6²)` with
//! f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91; gain K = 1.
//!
//! Each section is discretised by the bilinear transform, pre-warped at its own pole
//! frequency so that every corner frequency is exact in the digital filter.

use std::f64::consts::{SQRT_2, TAU};

use nalgebra::{SMatrix, SVector};

/// An analog second-order section `(b0 + b1 s + b2 s²) / (a0 + a1 s + a2 s²)`.
#[derive(Debug, Clone, Copy)]
struct AnalogSection {
    num: [f64; 3],
    den: [f64; 3],
    /// Pre-warping frequency (rad/s).
    warp: f64,
}

/// The four Wk sections.
fn wk_sections() -> [AnalogSection; 4] {
    let w = |f: f64| TAU * f;
    let q1 = 1.0 / SQRT_2;
    let (w1, w2, w3, w4, w5, w6) = (w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35));
    let (q4, q5, q6) = (0.63, 0.91, 0.91);
    let g = (w5 / w6).powi(2);
    [
        // High pass: s² / (s² + ω1/Q1 s + ω1²).
        AnalogSection {
            num: [0.0, 0.0, 1.0],
            den: [w1 * w1, w1 / q1, 1.0],
            warp: w1,
        },
        // Low pass: ω2² / (s² + ω2/Q1 s + ω2²).
        AnalogSection {
            num: [w2 * w2, 0.0, 0.0],
            den: [w2 * w2, w2 / q1, 1.0],
            warp: w2,
        },
        AnalogSection {
            num: [1.0, 1.0 / w3, 0.0],
            den: [1.0, 1.0 / (q4 * w4), 1.0 / (w4 * w4)],
            warp: w4,
        },
        AnalogSection {
            num: [g, g / (q5 * w5), g / (w5 * w5)],
            den: [1.0, 1.0 / (q6 * w6), 1.0 / (w6 * w6)],
            warp: w6,
        },
    ]
}

/// |Wk(j 2π f)| of the analog weighting, for checks against the standard's table.
pub fn wk_magnitude(frequency_hz: f64) -> f64 {
    let s = nalgebra::Complex::new(0.0, TAU * frequency_hz);
    wk_sections()
        .iter()
        .map(|sec| {
            let n = sec.num[0] + s * sec.num[1] + s * s * sec.num[2];
            let d = sec.den[0] + s * sec.den[1] + s * s * sec.den[2];
            (n / d).norm()
        })
        .product()
}

/// The analog Wk weighting as one state-space system `ẋ = A x + B u`, `y = C x + D u`
/// (8 states: the four sections in series, each in controllable canonical form), for the
/// exact stationary analysis of weighted acceleration.
#[derive(Debug, Clone, PartialEq)]
pub struct WkStateSpace {
    /// State matrix.
    pub a: SMatrix<f64, 8, 8>,
    /// Input vector.
    pub b: SVector<f64, 8>,
    /// Output row.
    pub c: SMatrix<f64, 1, 8>,
    /// Direct feedthrough.
    pub d: f64,
}

impl WkStateSpace {
    /// Builds the realisation from the same sections as [`WkFilter`].
    pub fn new() -> Self {
        let mut out = WkStateSpace {
            a: SMatrix::zeros(),
            b: SVector::zeros(),
            c: SMatrix::zeros(),
            d: 1.0,
        };
        // Series connection, section by section: the new section's input is the
        // cascade's output so far (C x + D u).
        for (k, sec) in wk_sections().iter().enumerate() {
            let a2 = sec.den[2];
            let (al0, al1) = (sec.den[0] / a2, sec.den[1] / a2);
            let (be0, be1, be2) = (sec.num[0] / a2, sec.num[1] / a2, sec.num[2] / a2);
            let (c0, c1) = (be0 - be2 * al0, be1 - be2 * al1);
            let i = 2 * k;
            let prev_c = out.c;
            let prev_d = out.d;
            // x_i' = x_{i+1}; x_{i+1}' = −α0 x_i − α1 x_{i+1} + (C_prev x + D_prev u).
            out.a[(i, i + 1)] = 1.0;
            out.a[(i + 1, i)] = -al0;
            out.a[(i + 1, i + 1)] = -al1;
            for j in 0..i {
                out.a[(i + 1, j)] += prev_c[(0, j)];
            }
            out.b[i + 1] = prev_d;
            // y = c0 x_i + c1 x_{i+1} + β2 (C_prev x + D_prev u).
            let mut c = prev_c * be2;
            c[(0, i)] = c0;
            c[(0, i + 1)] = c1;
            out.c = c;
            out.d = be2 * prev_d;
        }
        out
    }
}

impl Default for WkStateSpace {
    fn default() -> Self {
        Self::new()
    }
}

/// A digital biquad in direct form II transposed.
#[derive(Debug, Clone, Copy)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    state: [f64; 2],
}

impl Biquad {
    fn bilinear(sec: &AnalogSection, dt: f64) -> Self {
        // s = K (1 − z⁻¹)/(1 + z⁻¹), K pre-warped so that the section's frequency is exact.
        let k = sec.warp / (sec.warp * dt / 2.0).tan();
        let k2 = k * k;
        let [b0, b1, b2] = sec.num;
        let [a0, a1, a2] = sec.den;
        let nb = [
            b0 + b1 * k + b2 * k2,
            2.0 * b0 - 2.0 * b2 * k2,
            b0 - b1 * k + b2 * k2,
        ];
        let na = [
            a0 + a1 * k + a2 * k2,
            2.0 * a0 - 2.0 * a2 * k2,
            a0 - a1 * k + a2 * k2,
        ];
        Biquad {
            b: [nb[0] / na[0], nb[1] / na[0], nb[2] / na[0]],
            a: [na[1] / na[0], na[2] / na[0]],
            state: [0.0; 2],
        }
    }

    fn process(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.state[0];
        self.state[0] = self.b[1] * x - self.a[0] * y + self.state[1];
        self.state[1] = self.b[2] * x - self.a[1] * y;
        y
    }
}

/// The Wk weighting filter at a fixed sample step: feed raw vertical acceleration (m/s²),
/// get weighted acceleration. Allocation-free. The step should be well below 1/200 s so
/// that the 100 Hz band limit lies below the Nyquist frequency.
#[derive(Debug, Clone)]
pub struct WkFilter {
    sections: [Biquad; 4],
}

impl WkFilter {
    /// A filter for samples `dt` seconds apart.
    pub fn new(dt: f64) -> Self {
        let s = wk_sections();
        WkFilter {
            sections: std::array::from_fn(|i| Biquad::bilinear(&s[i], dt)),
        }
    }

    /// Filters one sample.
    pub fn process(&mut self, x: f64) -> f64 {
        self.sections.iter_mut().fold(x, |v, s| s.process(v))
    }
}

/// The four Wk sections side by side as one 4-lane update, each a sample behind the one
/// before it: at step `n` section `k` filters sample `n − k`, taking as input the output
/// that section `k − 1` produced at step `n − 1`. The four recurrences then advance
/// together instead of one after the other (a chain of four dependent biquads per sample),
/// and every section does exactly the arithmetic of [`WkFilter::process`], so the weighted
/// samples are the same bits, only [`PIPELINE_DELAY`] steps later.
#[derive(Debug, Clone)]
pub(crate) struct PipelinedWk {
    b: [[f64; 4]; 3],
    a: [[f64; 4]; 2],
    state: [[f64; 4]; 2],
    /// Each section's latest output.
    y: [f64; 4],
}

/// Steps between a raw sample entering [`PipelinedWk::step`] and its weighted value
/// coming out.
pub(crate) const PIPELINE_DELAY: usize = 3;

impl PipelinedWk {
    /// A filter for samples `dt` seconds apart, at rest.
    pub fn new(dt: f64) -> Self {
        let sections = WkFilter::new(dt).sections;
        PipelinedWk {
            b: std::array::from_fn(|j| std::array::from_fn(|k| sections[k].b[j])),
            a: std::array::from_fn(|j| std::array::from_fn(|k| sections[k].a[j])),
            state: [[0.0; 4]; 2],
            y: [0.0; 4],
        }
    }

    /// Feeds raw sample `n` and returns the weighted sample `n − PIPELINE_DELAY` (zero
    /// for the first steps: the later sections start at rest on zero input, exactly as if
    /// they had not run yet).
    #[inline]
    pub fn step(&mut self, x: f64) -> f64 {
        let input = [x, self.y[0], self.y[1], self.y[2]];
        let [b0, b1, b2] = &self.b;
        let [a0, a1] = &self.a;
        let [s0, s1] = &self.state;
        let y: [f64; 4] = std::array::from_fn(|k| b0[k] * input[k] + s0[k]);
        self.state = [
            std::array::from_fn(|k| b1[k] * input[k] - a0[k] * y[k] + s1[k]),
            std::array::from_fn(|k| b2[k] * input[k] - a1[k] * y[k]),
        ];
        self.y = y;
        y[3]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ISO 2631-1 Table 3, Wk factors (×1000) at one-third-octave centre frequencies.
    const TABLE: [(f64, f64); 12] = [
        (0.5, 418.0),
        (1.0, 482.0),
        (1.6, 494.0),
        (2.0, 531.0),
        (2.5, 631.0),
        (3.15, 804.0),
        (4.0, 967.0),
        (5.0, 1039.0),
        (6.3, 1054.0),
        (8.0, 1036.0),
        (12.5, 902.0),
        (16.0, 768.0),
    ];

    #[test]
    fn analog_weighting_matches_the_standard_table() {
        for (f, w) in TABLE {
            let got = wk_magnitude(f) * 1000.0;
            assert!((got - w).abs() / w < 0.01, "Wk({f} Hz) = {got}, table {w}");
        }
    }

    #[test]
    fn state_space_realisation_has_the_weighting_gain() {
        let ss = WkStateSpace::new();
        for f in [0.5, 1.0, 4.0, 8.0, 16.0, 50.0] {
            let s = nalgebra::Complex::new(0.0, TAU * f);
            let m = ss.a.map(nalgebra::Complex::from);
            let lhs = SMatrix::<nalgebra::Complex<f64>, 8, 8>::identity() * s - m;
            let x = lhs.lu().solve(&ss.b.map(nalgebra::Complex::from)).unwrap();
            let h = (ss.c.map(nalgebra::Complex::from) * x)[(0, 0)] + ss.d;
            assert!((h.norm() - wk_magnitude(f)).abs() < 1e-9, "{f} Hz");
        }
    }

    #[test]
    fn pipelined_filter_gives_the_same_bits_three_steps_later() {
        let dt = 0.5e-3;
        let mut serial = WkFilter::new(dt);
        let mut pipelined = PipelinedWk::new(dt);
        let input = |n: usize| (n as f64 * 0.031).sin() + 0.3 * (n as f64 * 0.47).cos();
        let want: Vec<f64> = (0..5000).map(|n| serial.process(input(n))).collect();
        for n in 0..5000 + PIPELINE_DELAY {
            let got = pipelined.step(if n < 5000 { input(n) } else { 0.0 });
            if n < PIPELINE_DELAY {
                assert_eq!(got, 0.0);
            } else {
                assert_eq!(got.to_bits(), want[n - PIPELINE_DELAY].to_bits(), "n = {n}");
            }
        }
    }

    #[test]
    fn digital_filter_matches_the_analog_gain_on_a_sine() {
        let dt = 1e-3;
        for f in [1.0, 4.0, 8.0, 16.0] {
            let mut filter = WkFilter::new(dt);
            let n = (40.0 / dt) as usize;
            let mut sum = 0.0;
            let mut count = 0;
            for k in 0..n {
                let y = filter.process((TAU * f * k as f64 * dt).sin());
                if k > n / 2 {
                    sum += y * y;
                    count += 1;
                }
            }
            let gain = (2.0 * sum / count as f64).sqrt();
            let want = wk_magnitude(f);
            assert!(
                (gain - want).abs() / want < 0.005,
                "{f} Hz: {gain} vs {want}"
            );
        }
    }
}
