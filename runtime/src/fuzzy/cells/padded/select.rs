//! The kernel's scalar minimum, maximum and selects, branch-free on every target.
//!
//! Written as `if a < b { a } else { b }`, a select whose operands are not already in a
//! vector register may be compiled to a branch (LLVM does so on baseline x86-64, which
//! has no `blendv`), and for random inputs that branch mispredicts. On x86-64 these are
//! therefore SSE2's scalar `minsd`, `maxsd` and compare masks (every x86-64 processor
//! has SSE2), which compute exactly the plain forms (`minsd` is `a < b ? a : b`, `maxsd`
//! `a > b ? a : b`, a mask selects bit for bit); elsewhere the plain forms themselves.

#[cfg(target_arch = "x86_64")]
use core::arch::x86_64::{
    __m128d, _mm_and_pd, _mm_andnot_pd, _mm_cmpge_sd, _mm_cmpgt_sd, _mm_cvtsd_f64, _mm_max_sd,
    _mm_min_sd, _mm_or_pd, _mm_set_sd,
};

/// `if a < b { a } else { b }`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub fn min(a: f64, b: f64) -> f64 {
    // SAFETY (here and below): SSE2 is part of the x86-64 baseline, so every x86-64
    // processor runs these instructions; they read and write registers only.
    unsafe { _mm_cvtsd_f64(_mm_min_sd(_mm_set_sd(a), _mm_set_sd(b))) }
}

/// `if a > b { a } else { b }`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub fn max(a: f64, b: f64) -> f64 {
    unsafe { _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(a), _mm_set_sd(b))) }
}

/// `if d >= threshold { d } else { 0.0 }` (`+0`).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub fn at_least_or_zero(d: f64, threshold: f64) -> f64 {
    unsafe {
        let d = _mm_set_sd(d);
        _mm_cvtsd_f64(_mm_and_pd(_mm_cmpge_sd(d, _mm_set_sd(threshold)), d))
    }
}

/// `if c > 0.0 { a } else { b }`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub fn if_positive(c: f64, a: f64, b: f64) -> f64 {
    unsafe {
        let mask: __m128d = _mm_cmpgt_sd(_mm_set_sd(c), _mm_set_sd(0.0));
        _mm_cvtsd_f64(_mm_or_pd(
            _mm_and_pd(mask, _mm_set_sd(a)),
            _mm_andnot_pd(mask, _mm_set_sd(b)),
        ))
    }
}

/// `if a < b { a } else { b }`.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
pub fn min(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

/// `if a > b { a } else { b }`.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
pub fn max(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// `if d >= threshold { d } else { 0.0 }` (`+0`).
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
pub fn at_least_or_zero(d: f64, threshold: f64) -> f64 {
    if d >= threshold { d } else { 0.0 }
}

/// `if c > 0.0 { a } else { b }`.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
pub fn if_positive(c: f64, a: f64, b: f64) -> f64 {
    if c > 0.0 { a } else { b }
}
