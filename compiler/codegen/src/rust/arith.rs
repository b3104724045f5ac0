//! The number types of generated code, each as an in-process model of its arithmetic.
//!
//! Each type's run-time helpers live in one file (`prelude_float.rs`, `prelude_fixed.rs`)
//! that is compiled here and also copied into the generated module, so that evaluating a
//! plan through [`Arith`] performs the very operations the generated `evaluate` performs.
//! That is how the backend measures the error bound it states without compiling anything.

#![allow(
    clippy::excessive_precision,
    reason = "the preludes are shared with generated code for f32 and f64 alike"
)]

/// The helpers of generated `f64` code.
pub mod float64 {
    /// The number type.
    pub type F = f64;
    include!("prelude_float.rs");
    include!("prelude_lanes.rs");
}

/// The helpers of generated `f32` code.
pub mod float32 {
    /// The number type.
    pub type F = f32;
    include!("prelude_float.rs");
}

/// The helpers of generated fixed-point (Q16.16 inside) code.
pub mod fixed {
    include!("prelude_fixed.rs");
}

use super::plan::FiringTest;
use super::plan::fixed_exact::FixedExact;
use super::plan::sampled::crossing::Crossing;
use super::plan::sampled::forms::{Crossed, Form, Step, form};
use super::plan::sampled::runs::{Piece, Run, RunTables};
use super::plan::sampled::statics::run_consts;
use fcl_runtime::fuzzy::exact_pairwise::{ClipSums, Slot};

/// Why a constant of the system has no value in the generated number type.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ConstantError {
    /// NaN, which fixed point cannot represent.
    #[error("NaN has no fixed-point value")]
    Nan,
    /// A magnitude beyond what Q16.16 holds.
    #[error("{0} is outside the Q16.16 range (±{limit}); rescale the variable", limit = FIXED_LIMIT)]
    OutOfRange(f64),
}

/// One number type's arithmetic: the constants it can hold and the helpers of its
/// prelude, so that the model ([`super::model`]) and the emitter share one definition.
pub trait Arith {
    /// The internal number type.
    type T: Copy + PartialEq + std::fmt::Debug;
    /// The running sums of a weighted output.
    type Sums: Copy;
    /// The prelude source copied into generated code.
    const PRELUDE: &'static str;
    /// The prelude of the pair of lanes (`Sums`) in which an unrolled arm sums a slot's
    /// area and moment, for the types that have it (`f64`), also copied into generated
    /// code.
    const LANES: Option<&'static str>;
    /// The Rust name of [`Arith::T`].
    const TYPE: &'static str;
    /// The Rust expression of zero.
    const ZERO_SUMS: &'static str;
    /// Quantises a constant, or says why it cannot be represented.
    fn constant(v: f64) -> Result<Self::T, ConstantError>;
    /// Back to `f64`, for measuring errors.
    fn real(v: Self::T) -> f64;
    /// The Rust literal of a constant.
    fn literal(v: Self::T) -> String;
    /// Zero.
    fn zero() -> Self::T;
    /// Zero sums.
    fn zero_sums() -> Self::Sums;
    /// Whether a stored activation is positive (the term was activated).
    fn positive(v: Self::T) -> bool;
    /// Prelude helpers, one to one.
    fn t_min(a: Self::T, b: Self::T) -> Self::T;
    /// See the prelude.
    fn t_prod(a: Self::T, b: Self::T) -> Self::T;
    /// See the prelude.
    fn s_max(a: Self::T, b: Self::T) -> Self::T;
    /// See the prelude.
    fn s_asum(a: Self::T, b: Self::T) -> Self::T;
    /// See the prelude.
    fn h_not(x: Self::T) -> Self::T;
    /// See the prelude.
    fn h_very(x: Self::T) -> Self::T;
    /// The prelude helper that decides whether a rule fires under `test`: the function
    /// the emitters call (`rt::NAME` in Rust, `rt_NAME` in C) and [`Arith::fires`] runs.
    fn fires_helper(test: FiringTest) -> &'static str;
    /// Whether a rule with degree `d` fires under `test`: the prelude helper that
    /// [`Arith::fires_helper`] names.
    fn fires(test: FiringTest, d: Self::T) -> bool;
    /// See the prelude.
    fn bound(x: Self::T, lo: Self::T, hi: Self::T) -> Self::T;
    /// See the prelude.
    fn triangle(x: Self::T, a: Self::T, b: Self::T, c: Self::T) -> Self::T;
    /// See the prelude.
    fn trapezoid(x: Self::T, a: Self::T, b: Self::T, c: Self::T, d: Self::T) -> Self::T;
    /// See the prelude.
    fn rectangle(x: Self::T, s: Self::T, e: Self::T) -> Self::T;
    /// See the prelude.
    fn ramp(x: Self::T, s: Self::T, e: Self::T) -> Self::T;
    /// See the prelude.
    fn discrete(x: Self::T, points: &[(Self::T, Self::T)]) -> Self::T;
    /// See the prelude.
    fn imply_min(y: &mut [Self::T], mu: &[Self::T], w: Self::T);
    /// See the prelude.
    fn imply_prod(y: &mut [Self::T], mu: &[Self::T], w: Self::T);
    /// See the prelude; `fallback` is the fixed-point answer for zero area (floats give
    /// NaN, as the engine does).
    fn centroid(y: &[Self::T], x: &[Self::T], lo: usize, hi: usize, fallback: Self::T) -> Self::T;
    /// Whether the generated `centroid` call takes the fallback argument.
    const CENTROID_FALLBACK: bool;
    /// The unrolled path's sampled centroid in one pair, piece by piece as its code sums
    /// it ([`crate::rust::plan::sampled::runs::pieces`]): the aggregated samples `y` at
    /// positions `x` (both whole groups of four from sample 0) of a lane-wise piece through
    /// the prelude's `lanes_min` (as one term clipped at infinity, which leaves every
    /// sample as it is), a crossing through `crossing`, a run through `closed_run` at its
    /// slot's degree in `w` (the constants the generated statics hold,
    /// [`crate::rust::plan::sampled::statics`]), then `lanes_runs_centroid`, or
    /// `runs_centroid` when no piece is lane-wise, in the pieces' form as the code calls
    /// them ([`crate::rust::plan::sampled::forms`]: `run_centroid`, `crossed_centroid`,
    /// `crossed_runs`): the unrolled code's operations.
    fn pieces_centroid(
        y: &[Self::T],
        x: &[Self::T],
        w: &[Self::T],
        pieces: &[Piece<Self::T>],
        runs: &RunTables<Self::T>,
    ) -> Self::T;
    /// See the prelude.
    fn cell_of(x: Self::T, breaks: &[Self::T]) -> usize;
    /// One activated term of an analytic centroid (see the prelude's `Span`).
    type Span: Copy + std::fmt::Debug;
    /// An unused span.
    const EMPTY_SPAN: Self::Span;
    /// See the prelude.
    fn imply_min_exact(
        pts: &[(Self::T, Self::T)],
        w: Self::T,
        buf: &mut [(Self::T, Self::T)],
        len: &mut usize,
        spans: &mut [Self::Span],
        n: &mut usize,
    );
    /// See the prelude.
    fn imply_prod_exact(
        pts: &[(Self::T, Self::T)],
        w: Self::T,
        buf: &mut [(Self::T, Self::T)],
        len: &mut usize,
        spans: &mut [Self::Span],
        n: &mut usize,
    );
    /// See the prelude.
    fn exact_centroid(buf: &[(Self::T, Self::T)], spans: &mut [Self::Span], n: usize) -> Self::T;
    /// See the prelude (`slot` is its `Shape`).
    fn pairwise_term(
        sums: &mut (Self::T, Self::T),
        previous: &mut Self::T,
        d: Self::T,
        slot: &Slot<Self::T>,
    );
    /// See the prelude.
    fn pairwise_centroid(sums: (Self::T, Self::T)) -> Self::T;
    /// See the prelude.
    fn exact_centroid_chain(buf: &[(Self::T, Self::T)], spans: &[Self::Span], n: usize) -> Self::T;
    /// The fixed-point analytic centroid of the degrees `w` (the prelude's `fx_term` over
    /// every term, then `fx_centroid`); `fallback` for zero area.
    fn fixed_exact(c: &FixedExact, w: &[Self::T], fallback: Self::T) -> Self::T;
    /// See the prelude.
    fn linear(acc: Self::T, c: Self::T, x: Self::T) -> Self::T;
    /// See the prelude.
    fn weigh(sums: &mut Self::Sums, w: Self::T, z: Self::T);
    /// See the prelude.
    fn weighted_average(sums: Self::Sums) -> Self::T;
    /// See the prelude.
    fn weighted_sum(sums: Self::Sums) -> Self::T;
    /// See the prelude.
    fn cell(x: Self::T, axis: &[Self::T]) -> (usize, Self::T);
    /// See the prelude.
    fn cell_uniform(x: Self::T, axis: &[Self::T], scale: Self::T) -> (usize, Self::T);
    /// The prelude's `grid_bin` (the unrolled path's uniform cell grid), `None` for a
    /// number type without one (fixed point has no unrolled path).
    fn grid_bin(x: Self::T, lo: Self::T, inv_h: Self::T, last: usize) -> Option<usize>;
    /// The bits of the number type's significand (53 for `f64`), from which the direct
    /// bins size their sum's fraction; `None` for fixed point, which has no unrolled path.
    fn significand_digits() -> Option<u32>;
    /// See the prelude.
    fn interpolate(
        values: &[Self::T],
        strides: &[usize],
        cells: &[(usize, Self::T)],
        out: &mut [Self::T],
    );
}

macro_rules! float_arith {
    ($name:ident, $m:ident, $t:ty, $type:literal, $lanes:expr) => {
        /// Floating-point arithmetic of this width, with the engine's formulas.
        #[derive(Clone, Copy, Debug)]
        pub struct $name;

        impl Arith for $name {
            type T = $t;
            type Sums = ($t, $t);
            const PRELUDE: &'static str = include_str!("prelude_float.rs");
            const LANES: Option<&'static str> = $lanes;
            const TYPE: &'static str = $type;
            const ZERO_SUMS: &'static str = "(0.0, 0.0)";
            const CENTROID_FALLBACK: bool = false;
            type Span = $m::Span;
            const EMPTY_SPAN: $m::Span = $m::Span::EMPTY;
            fn imply_min_exact(
                pts: &[($t, $t)],
                w: $t,
                buf: &mut [($t, $t)],
                len: &mut usize,
                spans: &mut [$m::Span],
                n: &mut usize,
            ) {
                $m::imply_min_exact(pts, w, buf, len, spans, n)
            }
            fn imply_prod_exact(
                pts: &[($t, $t)],
                w: $t,
                buf: &mut [($t, $t)],
                len: &mut usize,
                spans: &mut [$m::Span],
                n: &mut usize,
            ) {
                $m::imply_prod_exact(pts, w, buf, len, spans, n)
            }
            fn exact_centroid(buf: &[($t, $t)], spans: &mut [$m::Span], n: usize) -> $t {
                $m::exact_centroid(buf, spans, n)
            }
            fn pairwise_term(sums: &mut ($t, $t), previous: &mut $t, d: $t, slot: &Slot<$t>) {
                let clip = |c: &ClipSums<$t>| $m::Clip {
                    top: c.top,
                    a0: c.a0,
                    a1: c.a1,
                    m0: c.m0,
                    m1: c.m1,
                    m2: c.m2,
                };
                let t = $m::Shape {
                    term: clip(&slot.term_sums),
                    lens: clip(&slot.lens_sums),
                };
                $m::pairwise_term(sums, previous, d, &t)
            }
            fn pairwise_centroid(sums: ($t, $t)) -> $t {
                $m::pairwise_centroid(sums)
            }
            fn exact_centroid_chain(buf: &[($t, $t)], spans: &[$m::Span], n: usize) -> $t {
                $m::exact_centroid_chain(buf, spans, n)
            }
            // `Method::FixedExact` is built for the fixed-point types only (`prepare`
            // converts `COG_EXACT` only for them), so a float plan never reaches this.
            fn fixed_exact(_: &FixedExact, _: &[$t], _: $t) -> $t {
                <$t>::NAN
            }
            fn constant(v: f64) -> Result<$t, ConstantError> {
                Ok(v as $t)
            }
            fn real(v: $t) -> f64 {
                v as f64
            }
            fn literal(v: $t) -> String {
                if v.is_nan() {
                    "F::NAN".to_string()
                } else if v == <$t>::INFINITY {
                    "F::INFINITY".to_string()
                } else if v == <$t>::NEG_INFINITY {
                    "F::NEG_INFINITY".to_string()
                } else {
                    format!("{v:?}")
                }
            }
            fn zero() -> $t {
                0.0
            }
            fn zero_sums() -> ($t, $t) {
                (0.0, 0.0)
            }
            fn positive(v: $t) -> bool {
                v > 0.0
            }
            fn t_min(a: $t, b: $t) -> $t {
                $m::t_min(a, b)
            }
            fn t_prod(a: $t, b: $t) -> $t {
                $m::t_prod(a, b)
            }
            fn s_max(a: $t, b: $t) -> $t {
                $m::s_max(a, b)
            }
            fn s_asum(a: $t, b: $t) -> $t {
                $m::s_asum(a, b)
            }
            fn h_not(x: $t) -> $t {
                $m::h_not(x)
            }
            fn h_very(x: $t) -> $t {
                $m::h_very(x)
            }
            fn fires_helper(test: FiringTest) -> &'static str {
                match test {
                    FiringTest::Tolerant => "fires",
                    FiringTest::Exact => "fires_exact",
                }
            }
            fn fires(test: FiringTest, d: $t) -> bool {
                match test {
                    FiringTest::Tolerant => $m::fires(d),
                    FiringTest::Exact => $m::fires_exact(d),
                }
            }
            fn bound(x: $t, lo: $t, hi: $t) -> $t {
                $m::bound(x, lo, hi)
            }
            fn triangle(x: $t, a: $t, b: $t, c: $t) -> $t {
                $m::triangle(x, a, b, c)
            }
            fn trapezoid(x: $t, a: $t, b: $t, c: $t, d: $t) -> $t {
                $m::trapezoid(x, a, b, c, d)
            }
            fn rectangle(x: $t, s: $t, e: $t) -> $t {
                $m::rectangle(x, s, e)
            }
            fn ramp(x: $t, s: $t, e: $t) -> $t {
                $m::ramp(x, s, e)
            }
            fn discrete(x: $t, points: &[($t, $t)]) -> $t {
                $m::discrete(x, points)
            }
            fn imply_min(y: &mut [$t], mu: &[$t], w: $t) {
                $m::imply_min(y, mu, w)
            }
            fn imply_prod(y: &mut [$t], mu: &[$t], w: $t) {
                $m::imply_prod(y, mu, w)
            }
            fn centroid(y: &[$t], x: &[$t], lo: usize, hi: usize, _fallback: $t) -> $t {
                $m::centroid(y, x, lo, hi)
            }
            fn linear(acc: $t, c: $t, x: $t) -> $t {
                $m::linear(acc, c, x)
            }
            fn weigh(sums: &mut ($t, $t), w: $t, z: $t) {
                $m::weigh(sums, w, z)
            }
            fn weighted_average(sums: ($t, $t)) -> $t {
                $m::weighted_average(sums)
            }
            fn weighted_sum(sums: ($t, $t)) -> $t {
                $m::weighted_sum(sums)
            }
            fn cell(x: $t, axis: &[$t]) -> (usize, $t) {
                $m::cell(x, axis)
            }
            fn grid_bin(x: $t, lo: $t, inv_h: $t, last: usize) -> Option<usize> {
                Some($m::grid_bin(x, lo, inv_h, last))
            }
            fn significand_digits() -> Option<u32> {
                Some(<$t>::MANTISSA_DIGITS)
            }
            fn pieces_centroid(
                y: &[$t],
                x: &[$t],
                w: &[$t],
                pieces: &[Piece<$t>],
                runs: &RunTables<$t>,
            ) -> $t {
                let closed = |run: &Run<$t>| {
                    let term = runs.terms[run.slot].as_ref()?;
                    let consts = run_consts::<Self>(0, run, runs)?;
                    Some($m::ClosedRun {
                        peak: consts.peak,
                        rise: consts.rise,
                        rise_range: consts.rise_range,
                        fall: consts.fall,
                        fall_range: consts.fall_range,
                        cumulative: &term.cumulative,
                        start: consts.start,
                        x: &runs.positions,
                        outer: consts.outer,
                    })
                };
                fn crossing(cr: &Crossing<$t>) -> $m::Crossing<'_> {
                    $m::Crossing {
                        rows: [&cr.rows[0], &cr.rows[1]],
                        guess: cr.guess,
                        range: [cr.samples.start, cr.samples.end],
                    }
                }
                let degrees = |c: &Crossed<$t>| [w[c.crossing.slots[0]], w[c.crossing.slots[1]]];
                let steps = match form(pieces) {
                    Form::Run(run) => match closed(run) {
                        Some(at) => return $m::run_centroid(w[run.slot], &at),
                        None => Vec::new(),
                    },
                    Form::Crossed(c) => match (closed(c.left), closed(c.right)) {
                        (Some(left), Some(right)) => {
                            let at = crossing(c.crossing);
                            return $m::crossed_centroid(degrees(&c), &at, &left, &right);
                        }
                        _ => Vec::new(),
                    },
                    Form::Steps(steps) => steps,
                };
                let mut sums = [[0.0; 4]; 2];
                let mut c = [0.0; 2];
                let mut crossings = Vec::new();
                for step in &steps {
                    let piece = match step {
                        Step::Piece(piece) => piece,
                        Step::Crossed(cr) => {
                            if let (Some(left), Some(right)) = (closed(cr.left), closed(cr.right)) {
                                let at = crossing(cr.crossing);
                                $m::crossed_runs(&mut c, degrees(cr), &at, &left, &right);
                            }
                            // Numbered as the emitters number it; no other piece names it.
                            crossings.push(0);
                            continue;
                        }
                    };
                    match piece {
                        Piece::Lanes(s) => {
                            let r = s.samples.clone();
                            $m::lanes_min(&mut sums, [&y[r.clone()]], [<$t>::INFINITY], &x[r]);
                        }
                        Piece::Crossing(cr) => {
                            let [t, u] = cr.slots;
                            crossings.push($m::crossing([w[t], w[u]], &crossing(cr)));
                        }
                        Piece::Run(run) => {
                            let Some(at) = closed(run) else {
                                continue;
                            };
                            let mut bounds = [at.rise_range[0], at.fall_range[1]];
                            if let Some(&k) = run.from.and_then(|j| crossings.get(j)) {
                                bounds[0] = k;
                            }
                            if let Some(&k) = run.to.and_then(|j| crossings.get(j)) {
                                bounds[1] = k;
                            }
                            $m::closed_run(&mut c, w[run.slot], &at, bounds);
                        }
                    }
                }
                if !pieces.iter().any(|p| matches!(p, Piece::Lanes(_))) {
                    return $m::runs_centroid(&c);
                }
                $m::lanes_runs_centroid(&sums, &c)
            }
            fn cell_of(x: $t, breaks: &[$t]) -> usize {
                $m::cell_of(x, breaks)
            }
            fn cell_uniform(x: $t, axis: &[$t], scale: $t) -> (usize, $t) {
                $m::cell_uniform(x, axis, scale)
            }
            fn interpolate(
                values: &[$t],
                strides: &[usize],
                cells: &[(usize, $t)],
                out: &mut [$t],
            ) {
                $m::interpolate(values, strides, cells, out)
            }
        }
    };
}

float_arith!(
    F64,
    float64,
    f64,
    "f64",
    Some(include_str!("prelude_lanes.rs"))
);
float_arith!(F32, float32, f32, "f32", None);

/// Q16.16 fixed-point arithmetic in `i32` (the inside of both q15 and q16.16 code).
#[derive(Clone, Copy, Debug)]
pub struct Fixed;

/// The largest magnitude a Q16.16 constant may have.
const FIXED_LIMIT: f64 = 32767.0;

impl Arith for Fixed {
    type T = i32;
    type Sums = (i64, i64);
    const PRELUDE: &'static str = include_str!("prelude_fixed.rs");
    const LANES: Option<&'static str> = None;
    const TYPE: &'static str = "i32";
    const ZERO_SUMS: &'static str = "(0, 0)";
    const CENTROID_FALLBACK: bool = true;
    // The float forms of the analytic centroid are not generated in fixed point: `prepare`
    // turns every `COG_EXACT` output into `Method::FixedExact` (or refuses it) before
    // quantising, so the six helpers below are never called; `fixed_exact` is the form.
    type Span = ();
    const EMPTY_SPAN: () = ();
    fn imply_min_exact(
        _: &[(i32, i32)],
        _: i32,
        _: &mut [(i32, i32)],
        _: &mut usize,
        _: &mut [()],
        _: &mut usize,
    ) {
    }
    fn imply_prod_exact(
        _: &[(i32, i32)],
        _: i32,
        _: &mut [(i32, i32)],
        _: &mut usize,
        _: &mut [()],
        _: &mut usize,
    ) {
    }
    fn exact_centroid(_: &[(i32, i32)], _: &mut [()], _: usize) -> i32 {
        0
    }
    fn pairwise_term(_: &mut (i32, i32), _: &mut i32, _: i32, _: &Slot<i32>) {}
    fn pairwise_centroid(_: (i32, i32)) -> i32 {
        0
    }
    fn exact_centroid_chain(_: &[(i32, i32)], _: &[()], _: usize) -> i32 {
        0
    }
    // Nor is the per-cell path (`emit::per_cell` keeps it to the float types), whose
    // unrolled sampled centroid and cell search these two are.
    fn pieces_centroid(
        _: &[i32],
        _: &[i32],
        _: &[i32],
        _: &[Piece<i32>],
        _: &RunTables<i32>,
    ) -> i32 {
        0
    }
    fn cell_of(_: i32, _: &[i32]) -> usize {
        0
    }
    fn constant(v: f64) -> Result<i32, ConstantError> {
        if v.is_nan() {
            return Err(ConstantError::Nan);
        }
        if v.abs() > FIXED_LIMIT {
            return Err(ConstantError::OutOfRange(v));
        }
        Ok((v * 65536.0).round() as i32)
    }
    fn real(v: i32) -> f64 {
        v as f64 / 65536.0
    }
    fn literal(v: i32) -> String {
        v.to_string()
    }
    fn zero() -> i32 {
        0
    }
    fn zero_sums() -> (i64, i64) {
        (0, 0)
    }
    fn positive(v: i32) -> bool {
        v > 0
    }
    fn t_min(a: i32, b: i32) -> i32 {
        fixed::t_min(a, b)
    }
    fn t_prod(a: i32, b: i32) -> i32 {
        fixed::t_prod(a, b)
    }
    fn s_max(a: i32, b: i32) -> i32 {
        fixed::s_max(a, b)
    }
    fn s_asum(a: i32, b: i32) -> i32 {
        fixed::s_asum(a, b)
    }
    fn h_not(x: i32) -> i32 {
        fixed::h_not(x)
    }
    fn h_very(x: i32) -> i32 {
        fixed::h_very(x)
    }
    /// One helper for both tests: `d > 0` on the Q16.16 integer is exact, and its least
    /// positive value is beyond the tolerance (the prelude's `fires`).
    fn fires_helper(_: FiringTest) -> &'static str {
        "fires"
    }
    fn fires(_: FiringTest, d: i32) -> bool {
        fixed::fires(d)
    }
    fn bound(x: i32, lo: i32, hi: i32) -> i32 {
        fixed::bound(x, lo, hi)
    }
    fn triangle(x: i32, a: i32, b: i32, c: i32) -> i32 {
        fixed::triangle(x, a, b, c)
    }
    fn trapezoid(x: i32, a: i32, b: i32, c: i32, d: i32) -> i32 {
        fixed::trapezoid(x, a, b, c, d)
    }
    fn rectangle(x: i32, s: i32, e: i32) -> i32 {
        fixed::rectangle(x, s, e)
    }
    fn ramp(x: i32, s: i32, e: i32) -> i32 {
        fixed::ramp(x, s, e)
    }
    fn discrete(x: i32, points: &[(i32, i32)]) -> i32 {
        fixed::discrete(x, points)
    }
    fn imply_min(y: &mut [i32], mu: &[i32], w: i32) {
        fixed::imply_min(y, mu, w)
    }
    fn imply_prod(y: &mut [i32], mu: &[i32], w: i32) {
        fixed::imply_prod(y, mu, w)
    }
    fn centroid(y: &[i32], x: &[i32], lo: usize, hi: usize, fallback: i32) -> i32 {
        fixed::centroid(y, x, lo, hi, fallback)
    }
    fn fixed_exact(c: &FixedExact, w: &[i32], fallback: i32) -> i32 {
        let (mut sums, mut previous) = ((0i64, 0i64), 0i32);
        for (t, &d) in c.terms.iter().zip(w) {
            fixed::fx_term(&mut sums, &mut previous, d, t);
        }
        fixed::fx_centroid(sums, c.origin, c.num, c.den, fallback)
    }
    fn linear(acc: i32, c: i32, x: i32) -> i32 {
        fixed::linear(acc, c, x)
    }
    fn weigh(sums: &mut (i64, i64), w: i32, z: i32) {
        fixed::weigh(sums, w, z)
    }
    fn weighted_average(sums: (i64, i64)) -> i32 {
        fixed::weighted_average(sums)
    }
    fn weighted_sum(sums: (i64, i64)) -> i32 {
        fixed::weighted_sum(sums)
    }
    fn cell(x: i32, axis: &[i32]) -> (usize, i32) {
        fixed::cell(x, axis)
    }
    fn grid_bin(_: i32, _: i32, _: i32, _: usize) -> Option<usize> {
        None
    }
    fn significand_digits() -> Option<u32> {
        None
    }
    fn cell_uniform(x: i32, axis: &[i32], scale: i32) -> (usize, i32) {
        fixed::cell_uniform(x, axis, scale)
    }
    fn interpolate(values: &[i32], strides: &[usize], cells: &[(usize, i32)], out: &mut [i32]) {
        fixed::interpolate(values, strides, cells, out)
    }
}

#[cfg(test)]
mod tests {
    use super::float64::{Sums, area, moment, splat, sums};

    /// The same bits, NaN for NaN.
    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// Each operation on the pair of lanes of `f64` modules gives each lane the scalar
    /// operation's bits, on zeros of both signs, infinities, NaN, subnormals and seeded
    /// values, so that a slot's sums computed in lanes are the scalar sums.
    #[test]
    fn the_pair_of_lanes_computes_the_scalar_operations() {
        let mut values = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE / 4.0,
            f64::MAX,
            1e-300,
            7.401486830834377e-17,
        ];
        let mut state: u64 = 2018;
        values.extend((0..40).map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 8.0
        }));
        type Op = (fn(Sums, Sums) -> Sums, fn(f64, f64) -> f64);
        let ops: [Op; 3] = [
            (|x, y| x + y, |x, y| x + y),
            (|x, y| x - y, |x, y| x - y),
            (|x, y| x * y, |x, y| x * y),
        ];
        for &a in &values {
            assert!(same(area(splat(a)), a) && same(moment(splat(a)), a));
            for &b in &values {
                let (p, q) = (sums(a, b), sums(b, a));
                assert!(same(area(p), a) && same(moment(p), b));
                for (lanes, scalar) in ops {
                    let r = lanes(p, q);
                    assert!(same(area(r), scalar(a, b)), "{a:e} {b:e}");
                    assert!(same(moment(r), scalar(b, a)), "{b:e} {a:e}");
                }
            }
        }
    }
}
