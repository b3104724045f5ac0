// A slot's two closed-form sums as one value, for the unrolled arms of `f64` modules.
//
// Each slot of an exact-centroid output adds two polynomials in its clip degree to two
// running sums (twice the area, six times the moment), with the same operations on other
// constants. Written as two numbers, the compilers pair some of those operations in SSE2
// registers and shuffle the rest between lanes; written as one pair of lanes, every
// operation is one instruction on both (the arm pads the shorter polynomial so that both
// take the same operations; module rust/plan/unrolled/arm.rs). On x86-64, whose every CPU
// has SSE2, the pair is one `__m128d`; elsewhere (the Cortex-M targets) it is two numbers.
// Either way each lane takes the IEEE operation on its own operands, so the bits are
// those of the two scalar computations. The only `unsafe` of generated code is here: the
// SSE2 intrinsics, compiled only where the target has SSE2.
//
// This file is compiled into the compiler as well (`f64` only), where a test checks each
// operation against the scalar one, and copied into generated `f64` modules that use it.

/// A slot's two sums, twice its area and six times its moment, as one pair of lanes.
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
#[derive(Clone, Copy, Debug)]
pub struct Sums(core::arch::x86_64::__m128d);

/// A slot's two sums, twice its area and six times its moment, as two numbers.
#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
#[derive(Clone, Copy, Debug)]
pub struct Sums(F, F);

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
impl Sums {
    /// The pair of `area` and `moment`.
    #[inline(always)]
    fn new(area: F, moment: F) -> Sums {
        // SAFETY: the target has SSE2 (the `cfg` above); the intrinsic reads its operands only.
        Sums(unsafe { core::arch::x86_64::_mm_set_pd(moment, area) })
    }

    /// The area lane.
    #[inline(always)]
    fn area(self) -> F {
        // SAFETY: as in `new`.
        unsafe { core::arch::x86_64::_mm_cvtsd_f64(self.0) }
    }

    /// The moment lane.
    #[inline(always)]
    fn moment(self) -> F {
        // SAFETY: as in `new`.
        unsafe { core::arch::x86_64::_mm_cvtsd_f64(core::arch::x86_64::_mm_unpackhi_pd(self.0, self.0)) }
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
impl core::ops::Add for Sums {
    type Output = Sums;
    #[inline(always)]
    fn add(self, other: Sums) -> Sums {
        // SAFETY: as in `Sums::new`.
        Sums(unsafe { core::arch::x86_64::_mm_add_pd(self.0, other.0) })
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
impl core::ops::Sub for Sums {
    type Output = Sums;
    #[inline(always)]
    fn sub(self, other: Sums) -> Sums {
        // SAFETY: as in `Sums::new`.
        Sums(unsafe { core::arch::x86_64::_mm_sub_pd(self.0, other.0) })
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
impl core::ops::Mul for Sums {
    type Output = Sums;
    #[inline(always)]
    fn mul(self, other: Sums) -> Sums {
        // SAFETY: as in `Sums::new`.
        Sums(unsafe { core::arch::x86_64::_mm_mul_pd(self.0, other.0) })
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
impl Sums {
    /// The pair of `area` and `moment`.
    #[inline(always)]
    fn new(area: F, moment: F) -> Sums {
        Sums(area, moment)
    }

    /// The area lane.
    #[inline(always)]
    fn area(self) -> F {
        self.0
    }

    /// The moment lane.
    #[inline(always)]
    fn moment(self) -> F {
        self.1
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
impl core::ops::Add for Sums {
    type Output = Sums;
    #[inline(always)]
    fn add(self, other: Sums) -> Sums {
        Sums(self.0 + other.0, self.1 + other.1)
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
impl core::ops::Sub for Sums {
    type Output = Sums;
    #[inline(always)]
    fn sub(self, other: Sums) -> Sums {
        Sums(self.0 - other.0, self.1 - other.1)
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
impl core::ops::Mul for Sums {
    type Output = Sums;
    #[inline(always)]
    fn mul(self, other: Sums) -> Sums {
        Sums(self.0 * other.0, self.1 * other.1)
    }
}

/// The pair of constants `area` and `moment` (a slot's coefficients).
#[inline(always)]
pub fn sums(area: F, moment: F) -> Sums {
    Sums::new(area, moment)
}

/// `x` in both lanes (a slot's clip or lens degree).
#[inline(always)]
pub fn splat(x: F) -> Sums {
    Sums::new(x, x)
}

/// The area lane of `s`.
#[inline(always)]
pub fn area(s: Sums) -> F {
    s.area()
}

/// The moment lane of `s`.
#[inline(always)]
pub fn moment(s: Sums) -> F {
    s.moment()
}
