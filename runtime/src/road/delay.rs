//! A fixed-capacity delay line: the rear wheels meet the front wheels' road `L/v` later.

/// Samples of a signal at a fixed step, read back at any delay up to the capacity with
/// linear interpolation. Pushing never allocates; before any sample exists (and for
/// times before the start) it reads zero, the road's initial height.
#[derive(Debug, Clone)]
pub struct DelayLine {
    buffer: Vec<f64>,
    step: f64,
    /// Number of samples pushed so far.
    count: usize,
}

impl DelayLine {
    /// A delay line for delays up to `max_delay` seconds at sample step `step`.
    pub fn new(max_delay: f64, step: f64) -> Self {
        let len = (max_delay / step).ceil() as usize + 3;
        DelayLine {
            buffer: vec![0.0; len],
            step,
            count: 0,
        }
    }

    /// Appends the sample for time `count · step`.
    pub fn push(&mut self, value: f64) {
        let len = self.buffer.len();
        self.buffer[self.count % len] = value;
        self.count += 1;
    }

    /// The signal at time `t` (seconds since the first sample), interpolated linearly; zero
    /// before the first sample. `t` must lie within the capacity behind the newest sample,
    /// and at most one step after it (then the newest sample is held).
    pub fn at(&self, t: f64) -> f64 {
        if t < 0.0 || self.count == 0 {
            return 0.0;
        }
        let len = self.buffer.len();
        let pos = t / self.step;
        let newest = self.count - 1;
        let i0 = (pos.floor() as usize).min(newest);
        let i1 = (i0 + 1).min(newest);
        let frac = (pos - i0 as f64).clamp(0.0, 1.0);
        let oldest = self.count.saturating_sub(len);
        debug_assert!(i0 >= oldest, "delay line read beyond its capacity");
        let s0 = self.buffer[i0 % len];
        let s1 = self.buffer[i1 % len];
        s0 + frac * (s1 - s0)
    }
}
