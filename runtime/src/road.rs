//! Road inputs for the four wheels: random roads after ISO 8608, sinusoids, bumps and
//! measured profiles.
//!
//! # Random roads and the white-noise scaling
//!
//! A random road has the ISO 8608 one-sided displacement PSD
//! `G_q(n) = G_q(n0) (n/n0)^-2` (n the spatial frequency in 1/m) with a low cut-off `n00`,
//! generated in time at speed `v` by the first-order filter of the paper's eq. 9:
//!
//! `ż_q1 = −a z_q1 + b w(t)`, with `a = 2π n00 v`.
//!
//! Two conventions for `b` and the white noise `w` are offered ([`NoiseConvention`]):
//!
//! * [`NoiseConvention::UnitOneSided`] (default): `b = 2π n0 sqrt(G_q(n0) v)` and `w` has
//!   unit ONE-SIDED PSD, i.e. `E[w(t) w(s)] = ½ δ(t − s)`. The discrete noise sample held
//!   over a step `Δt` is `N(0,1)/sqrt(2 Δt)`. Then the road has exactly the ISO PSD
//!   `G_q(n0) n0² / (n² + n00²)` and `var(z_q) = π G_q(n0) n0² / (2 n00)`, independent of v
//!   (class C: 4.02e-4 m², RMS 20 mm).
//! * [`NoiseConvention::SimulinkBandLimited`]: the paper's literal eq. 9,
//!   `b = 2π n0 sqrt(G_q(n0)) v`, driven by a Simulink "band-limited white noise" block of
//!   noise power `P`: samples of variance `P/Δt`, i.e. two-sided intensity `P`. Then
//!   `var(z_q) = π G_q n0² v P / n00`, which grows with speed; it equals the ISO value when
//!   `P = 1/(2v)`.
//!
//! The noise is a zero-order-held input: one sample per plant step. The discretisation is
//! exact for that held input, so the only deviation from continuous white noise is the
//! hold itself (a relative variance error of order `a Δt`, 1e-3 at 20 m/s and 1 ms).
//!
//! The rear wheels follow the front ones `L/v` later ([`RearModel`]): the paper's
//! first-order Padé approximation (eqs. 10, 12) or an exact delay line. The right track
//! ([`LateralModel`]) is the paper's second-order filter (eqs. 11, 13), which is exactly the
//! second-order Padé approximation of a delay `B/v` applied to the left track; or identical
//! to the left; or independent; or a road with a constant (frequency-independent) coherence
//! `γ²` between the tracks, made by driving an identical filter with
//! `γ w_left + sqrt(1 − γ²) w_own`.
//!
//! # Deterministic roads
//!
//! Sinusoids, bumps and profiles are functions of the distance travelled `x = v t`; the
//! front axle is at `x`, the rear axle at `x − L`. The plant holds the road height of each
//! step at its value at the step's midpoint (second-order accurate).

mod delay;
mod deterministic;
mod filter;
mod generator;

pub use delay::DelayLine;
pub use deterministic::DeterministicRoad;
pub use filter::RoadFilter;
pub use generator::RandomRoadGenerator;

/// The road a scenario drives on.
#[derive(Debug, Clone, PartialEq)]
pub enum RoadSpec {
    /// A random road after ISO 8608 with the paper's four-wheel correlation.
    Random(RandomRoad),
    /// A sinusoidal road.
    Sine(SineRoad),
    /// A single bump or rectangular pulse.
    Bump(BumpRoad),
    /// A road given by samples of height against distance.
    Profile(ProfileRoad),
}

/// ISO 8608 road classes, `G_q(n0) = 16e-6 · 4^k m³` for A..H (k = 0..7), at `n0 = 0.1/m`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IsoClass {
    /// Very good (16e-6 m³).
    A,
    /// Good (64e-6 m³).
    B,
    /// Average (256e-6 m³): the paper's road.
    C,
    /// Poor (1024e-6 m³).
    D,
    /// Very poor (4096e-6 m³).
    E,
    /// 16384e-6 m³.
    F,
    /// 65536e-6 m³.
    G,
    /// 262144e-6 m³.
    H,
}

impl IsoClass {
    /// The class's geometric-mean roughness coefficient `G_q(n0)` (m³).
    pub fn gq(self) -> f64 {
        16e-6 * 4f64.powi(self as i32)
    }
}

/// How rough a random road is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Roughness {
    /// An ISO 8608 class.
    Class(IsoClass),
    /// An explicit `G_q(n0)` (m³).
    Gq(f64),
}

impl Roughness {
    /// `G_q(n0)` in m³.
    pub fn gq(self) -> f64 {
        match self {
            Roughness::Class(c) => c.gq(),
            Roughness::Gq(g) => g,
        }
    }
}

/// The white-noise scaling convention (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoiseConvention {
    /// `b = 2π n0 sqrt(G_q v)`, unit one-sided PSD: the road has the ISO PSD at any speed.
    UnitOneSided,
    /// `b = 2π n0 sqrt(G_q) v` with band-limited white noise of the given noise power
    /// (two-sided intensity, in 1/s): the paper's literal Simulink set-up.
    SimulinkBandLimited {
        /// Simulink's "noise power" parameter.
        noise_power: f64,
    },
}

/// How the rear wheels' road is derived from the front wheels' road.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RearModel {
    /// First-order Padé approximation of the delay `L/v` (the paper's eqs. 10 and 12).
    Pade1,
    /// An exact delay line (linear interpolation between plant steps).
    ExactDelay,
}

/// How the right track relates to the left track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LateralModel {
    /// The paper's filter (eqs. 11, 13): second-order Padé of a delay `B/v` of the left track.
    PaperFilter,
    /// The right track equals the left track.
    Identical,
    /// The right track is an independent realisation with the same PSD.
    Independent,
    /// Constant coherence `γ²` in [0, 1] between the tracks at all frequencies.
    Coherence(f64),
}

/// A random road: ISO 8608 PSD with four-wheel correlation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomRoad {
    /// Roughness `G_q(n0)`.
    pub roughness: Roughness,
    /// Reference spatial frequency `n0` (1/m), 0.1 in ISO 8608.
    pub n0: f64,
    /// Low cut-off spatial frequency `n00` (1/m), 0.01 in the paper.
    pub n00: f64,
    /// White-noise scaling convention.
    pub noise: NoiseConvention,
    /// Rear-wheel delay model.
    pub rear: RearModel,
    /// Left/right relation.
    pub lateral: LateralModel,
}

impl RandomRoad {
    /// The paper's road: class C, n0 = 0.1/m, n00 = 0.01/m, Padé rear, paper filter right,
    /// ISO-consistent noise scaling.
    pub fn paper2018() -> Self {
        RandomRoad {
            roughness: Roughness::Class(IsoClass::C),
            n0: 0.1,
            n00: 0.01,
            noise: NoiseConvention::UnitOneSided,
            rear: RearModel::Pade1,
            lateral: LateralModel::PaperFilter,
        }
    }

    /// The theoretical road displacement variance (m²) at speed `v` (m/s).
    pub fn displacement_variance(&self, v: f64) -> f64 {
        let base = std::f64::consts::PI * self.roughness.gq() * self.n0 * self.n0 / self.n00;
        match self.noise {
            NoiseConvention::UnitOneSided => base / 2.0,
            NoiseConvention::SimulinkBandLimited { noise_power } => base * v * noise_power,
        }
    }
}

/// The spatial period of a sinusoidal road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SinePeriod {
    /// Wavelength (m): the excitation frequency is `v / wavelength`.
    Wavelength(f64),
    /// Excitation frequency in time (Hz) at the scenario's speed.
    Frequency(f64),
}

/// How the right track of a deterministic road relates to the left track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrackRelation {
    /// Both tracks identical.
    Identical,
    /// The right track is the left track's negative (sine: anti-phase).
    Opposite,
    /// Only the left wheels are excited; the right track is flat.
    LeftOnly,
}

/// `z(x) = A sin(2π x/λ)` on the left track, starting at zero at `x = 0`; each axle sees
/// the same phase at its own position, so the rear lags by `L/v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineRoad {
    /// Amplitude `A` (m).
    pub amplitude: f64,
    /// Wavelength or frequency.
    pub period: SinePeriod,
    /// Right track relative to the left.
    pub tracks: TrackRelation,
}

/// The shape of a bump.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BumpShape {
    /// `h/2 (1 − cos(2π s/ℓ))` for `0 ≤ s ≤ ℓ`: smooth, no step.
    OneMinusCos,
    /// Height `h` for `0 ≤ s ≤ ℓ`: a rectangular pulse.
    Rectangular,
}

/// A single bump that the front axle reaches after `start` metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BumpRoad {
    /// Height `h` (m); negative for a pothole.
    pub height: f64,
    /// Length `ℓ` along the road (m).
    pub length: f64,
    /// Distance from the start to the bump's leading edge (m).
    pub start: f64,
    /// Shape.
    pub shape: BumpShape,
    /// Right track relative to the left.
    pub tracks: TrackRelation,
}

/// A road given by `(distance m, height m)` samples, linearly interpolated and held at its
/// first and last heights outside the samples.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileRoad {
    /// Left track samples, distance strictly increasing.
    pub left: Vec<(f64, f64)>,
    /// Right track samples; `None` means the same as the left.
    pub right: Option<Vec<(f64, f64)>>,
}

impl ProfileRoad {
    /// A profile from time samples `(t s, z m)` recorded at speed `v`: distance `v t`.
    pub fn from_time_samples(samples: &[(f64, f64)], v: f64) -> Self {
        ProfileRoad {
            left: samples.iter().map(|&(t, z)| (v * t, z)).collect(),
            right: None,
        }
    }
}

impl RoadSpec {
    /// Checks that every parameter is finite and in range; the message names the field.
    pub fn validate(&self) -> Result<(), RoadError> {
        let positive = |name: &'static str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(RoadError::NotPositive { name, value: x })
            }
        };
        let finite = |name: &'static str, x: f64| {
            if x.is_finite() {
                Ok(())
            } else {
                Err(RoadError::NotFinite { name, value: x })
            }
        };
        match self {
            RoadSpec::Random(r) => {
                positive("roughness G_q(n0)", r.roughness.gq())?;
                positive("n0", r.n0)?;
                positive("n00", r.n00)?;
                if let NoiseConvention::SimulinkBandLimited { noise_power } = r.noise {
                    positive("noise power", noise_power)?;
                }
                if let LateralModel::Coherence(c) = r.lateral
                    && !(0.0..=1.0).contains(&c)
                {
                    return Err(RoadError::Coherence(c));
                }
                Ok(())
            }
            RoadSpec::Sine(s) => {
                finite("amplitude", s.amplitude)?;
                match s.period {
                    SinePeriod::Wavelength(l) => positive("wavelength", l),
                    SinePeriod::Frequency(f) => positive("frequency", f),
                }
            }
            RoadSpec::Bump(b) => {
                finite("bump height", b.height)?;
                positive("bump length", b.length)?;
                finite("bump start", b.start)
            }
            RoadSpec::Profile(p) => {
                check_profile("left", &p.left)?;
                match &p.right {
                    Some(r) => check_profile("right", r),
                    None => Ok(()),
                }
            }
        }
    }
}

fn check_profile(track: &'static str, samples: &[(f64, f64)]) -> Result<(), RoadError> {
    if samples.is_empty() {
        return Err(RoadError::NoSamples { track });
    }
    for (i, &(x, z)) in samples.iter().enumerate() {
        if !x.is_finite() || !z.is_finite() {
            return Err(RoadError::SampleNotFinite { track, sample: i });
        }
        if i > 0 && x <= samples[i - 1].0 {
            return Err(RoadError::DistanceNotIncreasing { track, sample: i });
        }
    }
    Ok(())
}

/// Why a [`RoadSpec`] cannot be simulated; the message names the field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RoadError {
    /// A length, frequency or spectral parameter that must be positive is not.
    #[error("road {name} = {value} must be finite and positive")]
    NotPositive {
        /// The parameter, e.g. `n0` or `bump length`.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// An amplitude or offset is infinite or NaN.
    #[error("road {name} = {value} must be finite")]
    NotFinite {
        /// The parameter, e.g. `amplitude`.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The left-right coherence is not a correlation.
    #[error("road coherence = {0} must lie in [0, 1]")]
    Coherence(f64),
    /// A profile track without samples.
    #[error("road profile ({track} track) has no samples")]
    NoSamples {
        /// `left` or `right`.
        track: &'static str,
    },
    /// A profile sample with an infinite or NaN coordinate.
    #[error("road profile ({track} track) sample {sample} is not finite")]
    SampleNotFinite {
        /// `left` or `right`.
        track: &'static str,
        /// The sample's index.
        sample: usize,
    },
    /// A profile sample at or before the previous one's distance.
    #[error("road profile ({track} track) distance must increase strictly at sample {sample}")]
    DistanceNotIncreasing {
        /// `left` or `right`.
        track: &'static str,
        /// The sample's index.
        sample: usize,
    },
}
