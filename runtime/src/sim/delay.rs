//! The rear wheels' road: both front tracks delayed by the wheelbase travel time `L/v`.
//!
//! The same interpolation as [`crate::road::DelayLine`], bit for bit, specialised for the
//! loop: the two tracks share one ring buffer (one index computation per read instead of
//! two), and its capacity is a power of two, so the ring index is a mask, not the integer
//! division that cost more than the interpolation itself.

/// Two signals sampled at a fixed step, read back together at any delay up to the capacity.
pub(super) struct TwinDelay {
    buffer: Vec<[f64; 2]>,
    mask: usize,
    step: f64,
    /// Number of samples pushed so far.
    count: usize,
}

impl TwinDelay {
    /// A delay line for delays up to `max_delay` seconds at sample step `step` (at least
    /// the capacity of a `DelayLine` built with the same arguments).
    pub fn new(max_delay: f64, step: f64) -> Self {
        let len = ((max_delay / step).ceil() as usize + 3).next_power_of_two();
        TwinDelay {
            buffer: vec![[0.0; 2]; len],
            mask: len - 1,
            step,
            count: 0,
        }
    }

    /// Appends the samples for time `count · step`.
    #[inline]
    pub fn push(&mut self, value: [f64; 2]) {
        self.buffer[self.count & self.mask] = value;
        self.count += 1;
    }

    /// Both signals at time `t` (seconds since the first sample), interpolated linearly;
    /// zero before the first sample, the newest sample held up to one step after it.
    #[inline]
    pub fn at(&self, t: f64) -> [f64; 2] {
        if t < 0.0 || self.count == 0 {
            return [0.0; 2];
        }
        let pos = t / self.step;
        let newest = self.count - 1;
        let i0 = (pos.floor() as usize).min(newest);
        let i1 = (i0 + 1).min(newest);
        let frac = (pos - i0 as f64).clamp(0.0, 1.0);
        debug_assert!(
            i0 + self.buffer.len() >= self.count,
            "delay line read beyond its capacity"
        );
        let s0 = self.buffer[i0 & self.mask];
        let s1 = self.buffer[i1 & self.mask];
        [
            s0[0] + frac * (s1[0] - s0[0]),
            s0[1] + frac * (s1[1] - s0[1]),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::DelayLine;

    #[test]
    fn reads_bit_for_bit_like_two_delay_lines() {
        let (d, dt) = (0.1327, 0.5e-3);
        let mut twin = TwinDelay::new(d + 2.0 * dt, dt);
        let mut a = DelayLine::new(d + 2.0 * dt, dt);
        let mut b = DelayLine::new(d + 2.0 * dt, dt);
        for k in 0..5000 {
            let t = k as f64 * dt;
            for probe in [t - d, t + 0.5 * dt - d, t, t + 0.7 * dt, -1.0] {
                let got = twin.at(probe);
                assert_eq!(
                    got[0].to_bits(),
                    a.at(probe).to_bits(),
                    "k = {k}, t = {probe}"
                );
                assert_eq!(
                    got[1].to_bits(),
                    b.at(probe).to_bits(),
                    "k = {k}, t = {probe}"
                );
            }
            let v = [(k as f64 * 0.013).sin(), (k as f64 * 0.029).cos() - 0.3];
            twin.push(v);
            a.push(v[0]);
            b.push(v[1]);
        }
    }
}
