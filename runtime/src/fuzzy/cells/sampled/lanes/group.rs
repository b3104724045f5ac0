//! A group of [`LANES`] samples and the lane-wise operations the sums need, each lane
//! computed exactly as the scalar forms say (no fused multiply-add), so that every target
//! gives the same bits: two SSE2 registers on x86-64 (every x86-64 processor has SSE2),
//! a plain array elsewhere.

use super::LANES;

#[cfg(target_arch = "x86_64")]
use core::arch::x86_64::{
    __m128d, _mm_add_pd, _mm_cvtsd_f64, _mm_loadu_pd, _mm_max_pd, _mm_min_pd, _mm_mul_pd,
    _mm_set1_pd, _mm_setzero_pd, _mm_unpackhi_pd,
};

/// Four samples: lanes 0 and 1 in the first register, 2 and 3 in the second.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
pub(super) struct Group(__m128d, __m128d);

#[cfg(target_arch = "x86_64")]
impl Group {
    /// Every lane +0.
    #[inline(always)]
    pub(super) fn zero() -> Group {
        // SAFETY (here and below): SSE2 is part of the x86-64 baseline, so every x86-64
        // processor runs these instructions.
        unsafe { Group(_mm_setzero_pd(), _mm_setzero_pd()) }
    }

    /// Every lane `v`.
    #[inline(always)]
    pub(super) fn splat(v: f64) -> Group {
        unsafe { Group(_mm_set1_pd(v), _mm_set1_pd(v)) }
    }

    /// The values `v[i..i + LANES]`.
    #[inline(always)]
    pub(super) fn load(v: &[f64], i: usize) -> Group {
        let v = &v[i..i + LANES];
        // SAFETY: `v` holds the four values read.
        unsafe { Group(_mm_loadu_pd(v.as_ptr()), _mm_loadu_pd(v.as_ptr().add(2))) }
    }

    /// Lane-wise `if a < b { a } else { b }` (`minpd`).
    #[inline(always)]
    pub(super) fn min(self, b: Group) -> Group {
        unsafe { Group(_mm_min_pd(self.0, b.0), _mm_min_pd(self.1, b.1)) }
    }

    /// Lane-wise `if a > b { a } else { b }` (`maxpd`).
    #[inline(always)]
    pub(super) fn max(self, b: Group) -> Group {
        unsafe { Group(_mm_max_pd(self.0, b.0), _mm_max_pd(self.1, b.1)) }
    }

    /// Lane-wise `a + b`.
    #[inline(always)]
    pub(super) fn add(self, b: Group) -> Group {
        unsafe { Group(_mm_add_pd(self.0, b.0), _mm_add_pd(self.1, b.1)) }
    }

    /// Lane-wise `a * b`.
    #[inline(always)]
    pub(super) fn mul(self, b: Group) -> Group {
        unsafe { Group(_mm_mul_pd(self.0, b.0), _mm_mul_pd(self.1, b.1)) }
    }

    /// The lanes.
    #[inline(always)]
    pub(super) fn lanes(self) -> [f64; LANES] {
        let lane = |r: __m128d| unsafe { [_mm_cvtsd_f64(r), _mm_cvtsd_f64(_mm_unpackhi_pd(r, r))] };
        let ([a, b], [c, d]) = (lane(self.0), lane(self.1));
        [a, b, c, d]
    }
}

/// Four samples.
#[cfg(not(target_arch = "x86_64"))]
#[derive(Clone, Copy)]
pub(super) struct Group([f64; LANES]);

#[cfg(not(target_arch = "x86_64"))]
impl Group {
    /// Every lane +0.
    #[inline(always)]
    pub(super) fn zero() -> Group {
        Group([0.0; LANES])
    }

    /// Every lane `v`.
    #[inline(always)]
    pub(super) fn splat(v: f64) -> Group {
        Group([v; LANES])
    }

    /// The values `v[i..i + LANES]`.
    #[inline(always)]
    pub(super) fn load(v: &[f64], i: usize) -> Group {
        Group(v[i..i + LANES].try_into().expect("a whole group"))
    }

    /// Lane-wise `if a < b { a } else { b }`.
    #[inline(always)]
    pub(super) fn min(self, b: Group) -> Group {
        Group(std::array::from_fn(|l| {
            if self.0[l] < b.0[l] {
                self.0[l]
            } else {
                b.0[l]
            }
        }))
    }

    /// Lane-wise `if a > b { a } else { b }`.
    #[inline(always)]
    pub(super) fn max(self, b: Group) -> Group {
        Group(std::array::from_fn(|l| {
            if self.0[l] > b.0[l] {
                self.0[l]
            } else {
                b.0[l]
            }
        }))
    }

    /// Lane-wise `a + b`.
    #[inline(always)]
    pub(super) fn add(self, b: Group) -> Group {
        Group(std::array::from_fn(|l| self.0[l] + b.0[l]))
    }

    /// Lane-wise `a * b`.
    #[inline(always)]
    pub(super) fn mul(self, b: Group) -> Group {
        Group(std::array::from_fn(|l| self.0[l] * b.0[l]))
    }

    /// The lanes.
    #[inline(always)]
    pub(super) fn lanes(self) -> [f64; LANES] {
        self.0
    }
}
