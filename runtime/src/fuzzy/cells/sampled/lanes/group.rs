//! A group of [`LANES`] samples and the lane-wise operations the sums need, each lane
//! computed exactly as the scalar forms say (no fused multiply-add), so that every target
//! gives the same bits: two SSE2 registers on x86-64 (every x86-64 processor has SSE2),
//! a plain array elsewhere; and on x86-64 processors that have AVX, one AVX register
//! ([`GroupAvx`], for code compiled with that feature).

use super::LANES;

#[cfg(target_arch = "x86_64")]
use core::arch::x86_64::{
    __m128d, _mm_add_pd, _mm_cvtsd_f64, _mm_loadu_pd, _mm_max_pd, _mm_min_pd, _mm_mul_pd,
    _mm_set1_pd, _mm_setzero_pd, _mm_unpackhi_pd,
};
#[cfg(target_arch = "x86_64")]
use core::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_max_pd, _mm256_min_pd, _mm256_mul_pd,
    _mm256_set1_pd, _mm256_setzero_pd, _mm256_storeu_pd,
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

/// Four samples in one AVX register, lane `l` the same as [`Group`]'s: its functions may
/// only run where AVX is (they are compiled for it).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
pub(super) struct GroupAvx(__m256d);

#[cfg(target_arch = "x86_64")]
impl GroupAvx {
    /// Every lane +0.
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) fn zero() -> GroupAvx {
        GroupAvx(_mm256_setzero_pd())
    }

    /// Every lane `v`.
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) fn splat(v: f64) -> GroupAvx {
        GroupAvx(_mm256_set1_pd(v))
    }

    /// The values `v[i..i + LANES]`.
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) fn load(v: &[f64], i: usize) -> GroupAvx {
        let v = &v[i..i + LANES];
        // SAFETY: `v` holds the four values read.
        GroupAvx(unsafe { _mm256_loadu_pd(v.as_ptr()) })
    }

    /// Lane-wise `if a < b { a } else { b }` (`vminpd`).
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) fn min(self, b: GroupAvx) -> GroupAvx {
        GroupAvx(_mm256_min_pd(self.0, b.0))
    }

    /// Lane-wise `if a > b { a } else { b }` (`vmaxpd`).
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) fn max(self, b: GroupAvx) -> GroupAvx {
        GroupAvx(_mm256_max_pd(self.0, b.0))
    }

    /// Lane-wise `a + b`.
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) fn add(self, b: GroupAvx) -> GroupAvx {
        GroupAvx(_mm256_add_pd(self.0, b.0))
    }

    /// Lane-wise `a * b`.
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) fn mul(self, b: GroupAvx) -> GroupAvx {
        GroupAvx(_mm256_mul_pd(self.0, b.0))
    }

    /// The lanes.
    #[inline]
    #[target_feature(enable = "avx")]
    pub(super) fn lanes(self) -> [f64; LANES] {
        let mut out = [0.0; LANES];
        // SAFETY: `out` has room for the four values written.
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
        out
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
