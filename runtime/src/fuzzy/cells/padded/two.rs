//! A clip's twice-area and six-times moment as two lanes of one register, and their
//! polynomials in the clip degree evaluated lane-wise: half the multiplications of
//! [`ClipSums::at`], with its bits.
//!
//! [`ClipSums::at`] computes `area2 = w (a0 + w a1)` and `moment6 = w (m0 + w (m1 + w
//! m2))`. Lane-wise both are `w (c0 + w (c1 + w c2))` with `c = (a0, m0), (a1, m1), (0,
//! m2)`: the area lane then computes `a1 + w · 0`, which is `a1` (`w >= +0`, so `w · 0 =
//! +0`, and `a1 + +0 = a1` unless `a1` is `-0`, when it is `+0`), and `w · (a1 or +0)`
//! added to `a0` gives `a0 + w a1` bit for bit: the two can differ only as zeros of
//! opposite sign, and `a0 + ±0` is `a0` for the non-zero `a0 = 2 (r - l)` of a term or
//! lens, and a zero for a zero `a0`, whose only use is to be multiplied by `w` and added
//! to a sum that is never `-0` (see `padded.rs`). Addition and multiplication commute
//! bit for bit, so the order of operands within each operation does not matter. On
//! x86-64 the lanes are one SSE2 register (every x86-64 processor has SSE2), elsewhere
//! an array; both compute each lane as the scalar form says (no fused multiply-add).

use super::super::super::exact_pairwise::ClipSums;

#[cfg(target_arch = "x86_64")]
use core::arch::x86_64::{
    __m128d, _mm_add_pd, _mm_cvtsd_f64, _mm_mul_pd, _mm_set_pd, _mm_set1_pd, _mm_sub_pd,
    _mm_unpackhi_pd,
};

/// Two lanes: a clip's twice-area (lane 0) and six-times moment (lane 1).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub struct Two(__m128d);

#[cfg(target_arch = "x86_64")]
impl Two {
    /// The lanes `(area, moment)`.
    #[inline(always)]
    pub fn new(area: f64, moment: f64) -> Two {
        // SAFETY (here and below): SSE2 is part of the x86-64 baseline, so every x86-64
        // processor runs these instructions; they read and write registers only.
        unsafe { Two(_mm_set_pd(moment, area)) }
    }

    /// Both lanes `v`.
    #[inline(always)]
    pub fn splat(v: f64) -> Two {
        unsafe { Two(_mm_set1_pd(v)) }
    }

    /// Lane-wise `self + b`.
    #[inline(always)]
    pub fn add(self, b: Two) -> Two {
        unsafe { Two(_mm_add_pd(self.0, b.0)) }
    }

    /// Lane-wise `self - b`.
    #[inline(always)]
    pub fn sub(self, b: Two) -> Two {
        unsafe { Two(_mm_sub_pd(self.0, b.0)) }
    }

    /// Lane-wise `self * b`.
    #[inline(always)]
    pub fn mul(self, b: Two) -> Two {
        unsafe { Two(_mm_mul_pd(self.0, b.0)) }
    }

    /// The lanes `[area, moment]`.
    #[inline(always)]
    pub fn lanes(self) -> [f64; 2] {
        unsafe {
            [
                _mm_cvtsd_f64(self.0),
                _mm_cvtsd_f64(_mm_unpackhi_pd(self.0, self.0)),
            ]
        }
    }
}

/// Two lanes: a clip's twice-area (lane 0) and six-times moment (lane 1).
#[cfg(not(target_arch = "x86_64"))]
#[derive(Clone, Copy, Debug)]
pub struct Two([f64; 2]);

#[cfg(not(target_arch = "x86_64"))]
impl Two {
    /// The lanes `(area, moment)`.
    #[inline(always)]
    pub fn new(area: f64, moment: f64) -> Two {
        Two([area, moment])
    }

    /// Both lanes `v`.
    #[inline(always)]
    pub fn splat(v: f64) -> Two {
        Two([v, v])
    }

    /// Lane-wise `self + b`.
    #[inline(always)]
    pub fn add(self, b: Two) -> Two {
        Two([self.0[0] + b.0[0], self.0[1] + b.0[1]])
    }

    /// Lane-wise `self - b`.
    #[inline(always)]
    pub fn sub(self, b: Two) -> Two {
        Two([self.0[0] - b.0[0], self.0[1] - b.0[1]])
    }

    /// Lane-wise `self * b`.
    #[inline(always)]
    pub fn mul(self, b: Two) -> Two {
        Two([self.0[0] * b.0[0], self.0[1] * b.0[1]])
    }

    /// The lanes `[area, moment]`.
    #[inline(always)]
    pub fn lanes(self) -> [f64; 2] {
        self.0
    }
}

/// [`ClipSums`] as lane-wise coefficients (see the module documentation).
#[derive(Clone, Copy, Debug)]
pub struct ClipPoly {
    /// The degree at which the clip is the whole shape.
    pub top: f64,
    /// `(a0, m0)`, `(a1, m1)`, `(0, m2)`.
    c: [Two; 3],
}

impl ClipPoly {
    /// The lane-wise form of `sums`.
    pub fn of(sums: &ClipSums) -> ClipPoly {
        ClipPoly {
            top: sums.top,
            c: [
                Two::new(sums.a0, sums.m0),
                Two::new(sums.a1, sums.m1),
                Two::new(0.0, sums.m2),
            ],
        }
    }

    /// Twice the area and six times the moment of the clip at `w` (at least `+0`, at
    /// most `top`): [`ClipSums::at`]'s bits.
    #[inline(always)]
    pub fn at(&self, w: f64) -> Two {
        let w = Two::splat(w);
        let [c0, c1, c2] = self.c;
        w.mul(c0.add(w.mul(c1.add(w.mul(c2)))))
    }
}
