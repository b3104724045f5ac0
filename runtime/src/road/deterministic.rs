//! Roads that are fixed functions of the distance travelled: sinusoids, bumps, profiles.

use super::{BumpRoad, BumpShape, ProfileRoad, RoadSpec, SinePeriod, SineRoad, TrackRelation};

/// A deterministic road prepared for one speed: heights under the four wheels at any time.
#[derive(Debug, Clone)]
pub struct DeterministicRoad {
    kind: Kind,
    speed: f64,
    wheelbase: f64,
}

#[derive(Debug, Clone)]
enum Kind {
    Sine {
        amplitude: f64,
        wavenumber: f64,
        tracks: TrackRelation,
    },
    Bump(BumpRoad),
    Profile(ProfileRoad),
}

impl DeterministicRoad {
    /// Prepares `spec` for speed `v` and wheelbase `L`; `None` for a random road.
    pub fn new(spec: &RoadSpec, v: f64, wheelbase: f64) -> Option<Self> {
        let kind = match spec {
            RoadSpec::Random(_) => return None,
            RoadSpec::Sine(SineRoad {
                amplitude,
                period,
                tracks,
            }) => {
                let wavelength = match *period {
                    SinePeriod::Wavelength(l) => l,
                    SinePeriod::Frequency(f) => v / f,
                };
                Kind::Sine {
                    amplitude: *amplitude,
                    wavenumber: std::f64::consts::TAU / wavelength,
                    tracks: *tracks,
                }
            }
            RoadSpec::Bump(b) => Kind::Bump(*b),
            RoadSpec::Profile(p) => Kind::Profile(p.clone()),
        };
        Some(DeterministicRoad {
            kind,
            speed: v,
            wheelbase,
        })
    }

    /// Road heights under wheels 1..4 (front left, front right, rear right, rear left) at
    /// time `t`.
    pub fn heights(&self, t: f64) -> [f64; 4] {
        let front = self.speed * t;
        let rear = front - self.wheelbase;
        let (fl, fr) = self.tracks_at(front);
        let (rl, rr) = self.tracks_at(rear);
        [fl, fr, rr, rl]
    }

    /// (left, right) heights at distance `x`.
    fn tracks_at(&self, x: f64) -> (f64, f64) {
        match &self.kind {
            Kind::Sine {
                amplitude,
                wavenumber,
                tracks,
            } => {
                let left = if x >= 0.0 {
                    amplitude * (wavenumber * x).sin()
                } else {
                    0.0
                };
                (left, relate(*tracks, left))
            }
            Kind::Bump(b) => {
                let s = x - b.start;
                let left = if (0.0..=b.length).contains(&s) {
                    match b.shape {
                        BumpShape::OneMinusCos => {
                            0.5 * b.height * (1.0 - (std::f64::consts::TAU * s / b.length).cos())
                        }
                        BumpShape::Rectangular => b.height,
                    }
                } else {
                    0.0
                };
                (left, relate(b.tracks, left))
            }
            Kind::Profile(p) => {
                let left = interpolate(&p.left, x);
                let right = p.right.as_ref().map_or(left, |r| interpolate(r, x));
                (left, right)
            }
        }
    }
}

fn relate(tracks: TrackRelation, left: f64) -> f64 {
    match tracks {
        TrackRelation::Identical => left,
        TrackRelation::Opposite => -left,
        TrackRelation::LeftOnly => 0.0,
    }
}

/// Linear interpolation in strictly increasing samples, held at the ends.
fn interpolate(samples: &[(f64, f64)], x: f64) -> f64 {
    let i = samples.partition_point(|&(xi, _)| xi <= x);
    if i == 0 {
        return samples[0].1;
    }
    if i == samples.len() {
        return samples[i - 1].1;
    }
    let (x0, z0) = samples[i - 1];
    let (x1, z1) = samples[i];
    z0 + (z1 - z0) * (x - x0) / (x1 - x0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rear_axle_sees_the_bump_one_wheelbase_later() {
        let spec = RoadSpec::Bump(BumpRoad {
            height: 0.05,
            length: 0.5,
            start: 1.0,
            shape: BumpShape::OneMinusCos,
            tracks: TrackRelation::LeftOnly,
        });
        let road = DeterministicRoad::new(&spec, 10.0, 2.5).unwrap();
        // Front left at the bump's crest: x = 1.25 m at t = 0.125 s.
        let h = road.heights(0.125);
        assert!((h[0] - 0.05).abs() < 1e-12);
        assert_eq!(h[1], 0.0);
        assert_eq!(h[3], 0.0);
        // Rear left at the crest 0.25 s later.
        let h = road.heights(0.375);
        assert!((h[3] - 0.05).abs() < 1e-12);
        assert_eq!(h[0], 0.0);
    }

    #[test]
    fn profile_interpolates_and_holds_its_ends() {
        let samples = vec![(0.0, 0.0), (1.0, 0.1), (3.0, -0.1)];
        assert_eq!(interpolate(&samples, -1.0), 0.0);
        assert!((interpolate(&samples, 0.5) - 0.05).abs() < 1e-15);
        assert!((interpolate(&samples, 2.0) - 0.0).abs() < 1e-15);
        assert_eq!(interpolate(&samples, 9.0), -0.1);
    }
}
