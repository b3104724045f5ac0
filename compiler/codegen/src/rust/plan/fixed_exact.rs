//! The analytic centroid (`COG_EXACT`) in fixed point: the range analysis that picks a
//! scaling under which the area and moment sums provably fit `i64`, or the reason why
//! none does.
//!
//! The formulation is the float closed form (`max(A, B) = A + B - min(A, B)` over a fuzzy
//! partition of trapezoids, the engine's `exact_pairwise`) in integers: degrees in Q16.16,
//! positions in *position units* `u = (x - origin) 2^frac` relative to the leftmost
//! support start, so that every position is in `0..=U` with `U = ceil(width 2^frac)`.
//! Per term, twice the clipped area is at most `2 h (r - l)` and six times its moment at
//! most `6 h (r - l) r` (Q16.16 times position units, resp. squared); the lenses
//! subtracted are bounded the same way. The largest `frac` (at most 30) for which the
//! sum of those bounds over the output's terms and lenses, the edge runs `h rise`, and
//! the final division's divisor (`3 area2 den`, `den = 2^(frac - 16)` when `frac > 16`)
//! all fit `i64` is chosen; the generated code then uses wrapping arithmetic, which the
//! analysis proves never wraps. The division `moment6 / (3 area2 den)` rounds to nearest
//! once; with `frac < 16` its quotient (position units) is multiplied by `num = 2^(16 -
//! frac)`, exactly; the result is saturated to Q16.16.

use super::{Method, Plan};
use crate::rust::arith::fixed::{Trap, TrapLens};
use fcl_runtime::fuzzy::TNorm;
use fcl_runtime::fuzzy::exact_pairwise::Slot;

/// The fixed-point analytic centroid of one output: its scaling and its terms.
#[derive(Clone, Debug, PartialEq)]
pub struct FixedExact {
    /// The leftmost support start in Q16.16: position 0.
    pub origin: i32,
    /// Fraction bits of the position units.
    pub frac: u32,
    /// `2^(16 - frac)` when `frac <= 16`, else 1: the quotient's factor to Q16.16.
    pub num: i64,
    /// `2^(frac - 16)` when `frac > 16`, else 1: the divisor's factor to Q16.16.
    pub den: i64,
    /// The terms in term (= position) order.
    pub terms: Vec<Trap>,
    /// The largest position, `U`.
    pub extent: i64,
    /// The largest magnitude the moment sum can reach (the proof's bound).
    pub moment_bound: i64,
    /// The largest magnitude the area sum can reach.
    pub area_bound: i64,
}

/// Why an output's `COG_EXACT` has no fixed-point code.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FixedExactError {
    /// Not a trapezoid partition under the minimum: the general sweep would be needed.
    #[error(
        "output `{output}`: COG_EXACT in fixed point (--float {number}) is generated in closed \
         form only, for terms that are trapezoids (or triangles) overlapping only their \
         neighbours under the minimum implication; {why}, which needs the general sweep \
         (crossings found by division, sorted at run time), whose intermediate values are not \
         bounded for Q16.16; use --float f32 or f64, or COG with a RESOLUTION"
    )]
    NotPartition {
        /// The output.
        output: String,
        /// The `--float` spelling.
        number: &'static str,
        /// What the terms are instead.
        why: &'static str,
    },
    /// The output's support is too wide for the result's offset in Q16.16.
    #[error(
        "output `{output}`: COG_EXACT in fixed point (--float {number}): its terms span \
         {width} (from {from} to {to}), wider than 32767, so the centroid's offset from the \
         span's start does not fit Q16.16; rescale the output"
    )]
    TooWide {
        /// The output.
        output: String,
        /// The `--float` spelling.
        number: &'static str,
        /// The span's width.
        width: f64,
        /// Its start.
        from: f64,
        /// Its end.
        to: f64,
    },
    /// Even with whole position units the sums can exceed `i64` (a fuzzy partition's
    /// supports add up to at most twice its span, so only tall terms over a wide span do).
    #[error(
        "output `{output}`: COG_EXACT in fixed point (--float {number}): {terms} terms of \
         height up to {height} over a span of {width} can sum to 2^{bits:.1} in the moment \
         even with whole position units, more than i64 holds (2^63); lower the terms' \
         heights or narrow the range"
    )]
    TooLarge {
        /// The output.
        output: String,
        /// The `--float` spelling.
        number: &'static str,
        /// How many terms.
        terms: usize,
        /// The tallest term's height.
        height: f64,
        /// The span's width.
        width: f64,
        /// log2 of the bound at `frac = 0`.
        bits: f64,
    },
    /// A term's height is zero in Q16.16.
    #[error(
        "output `{output}` term `{term}`: COG_EXACT in fixed point (--float {number}): its \
         height {height} rounds to 0 in Q16.16"
    )]
    ZeroHeight {
        /// The output.
        output: String,
        /// The term.
        term: String,
        /// The `--float` spelling.
        number: &'static str,
        /// The height.
        height: f64,
    },
}

/// Replaces every `COG_EXACT` output of `plan` by its fixed-point form
/// ([`Method::FixedExact`]), or says why one cannot be bounded.
///
/// # Errors
/// The first output that is not a trapezoid partition under the minimum, spans more than
/// 32767, has terms too tall for `i64` over its span, or has a term whose height is 0 in Q16.16.
pub fn convert(plan: &mut Plan<f64>, number: &'static str) -> Result<(), FixedExactError> {
    for o in &mut plan.outputs {
        let Method::ExactCentroid {
            implication,
            pairwise,
            ..
        } = &o.method
        else {
            continue;
        };
        let not = |why| FixedExactError::NotPartition {
            output: o.name.clone(),
            number,
            why,
        };
        let slots = match (implication, pairwise) {
            (TNorm::AlgebraicProduct, _) => {
                return Err(not(
                    "its implication is the product (a scaled term's lens with its neighbour \
                     moves with both degrees)",
                ));
            }
            (_, None) => {
                return Err(not(
                    "its terms are not trapezoids overlapping only their neighbours in order",
                ));
            }
            (_, Some(slots)) => slots.clone(),
        };
        let fixed = analyse(&o.name, &o.terms, &slots, number)?;
        o.method = Method::FixedExact(fixed);
    }
    Ok(())
}

/// Q16.16 of a real, rounded (the callers keep it within range).
fn q16(v: f64) -> i64 {
    (v * 65536.0).round() as i64
}

/// The terms at `frac` fraction bits and the proof's bounds, or `None` when a bound
/// exceeds `i64`.
fn at_frac(slots: &[Slot], origin: f64, frac: u32) -> Option<FixedExact> {
    let scale = 2f64.powi(frac as i32);
    let pos = |x: f64| (((x - origin) * scale).round() as i64).max(0);
    let run = |v: f64| (v * scale).round() as i64;
    let terms: Vec<Trap> = slots
        .iter()
        .map(|s| Trap {
            l: pos(s.shape.l),
            b: pos(s.shape.b),
            c: pos(s.shape.c),
            r: pos(s.shape.r),
            h: q16(s.shape.h) as i32,
            rise: run(s.rise),
            fall: run(s.fall),
            lens: s.lens.map(|lens| TrapLens {
                l: pos(lens.l),
                x: pos(lens.x),
                y: q16(lens.y) as i32,
                r: pos(lens.r),
                fall: run(lens.fall),
            }),
        })
        .collect();
    // The bounds in i128: per term and lens, 2 h (r - l) and 6 h (r - l) r.
    let (mut area, mut moment, mut cut_area, mut cut_moment) = (0i128, 0i128, 0i128, 0i128);
    let limit = i64::MAX as i128;
    let mut extent = 0i64;
    for t in &terms {
        let (h, l, r) = (t.h as i128, t.l as i128, t.r as i128);
        area += 2 * h * (r - l);
        moment += 6 * h * (r - l) * r;
        extent = extent.max(t.r);
        let runs = [t.rise, t.fall, t.lens.map_or(0, |lens| lens.fall)];
        if runs.iter().any(|&v| h * v as i128 + (1 << 15) > limit) {
            return None;
        }
        if let Some(lens) = t.lens {
            let (y, l, r) = (lens.y as i128, lens.l as i128, lens.r as i128);
            cut_area += 2 * y * (r - l);
            cut_moment += 6 * y * (r - l) * r;
        }
    }
    let (num, den) = if frac <= 16 {
        (1i64 << (16 - frac), 1i64)
    } else {
        (1i64, 1i64 << (frac - 16))
    };
    let fits =
        moment + cut_moment <= limit && area + cut_area <= limit && 3 * area * den as i128 <= limit;
    fits.then(|| FixedExact {
        origin: q16(origin) as i32,
        frac,
        num,
        den,
        terms,
        extent,
        moment_bound: (moment + cut_moment) as i64,
        area_bound: (area + cut_area) as i64,
    })
}

/// The largest `frac` in `0..=30` whose bounds fit, for one output's slots.
fn analyse(
    output: &str,
    names: &[String],
    slots: &[Slot],
    number: &'static str,
) -> Result<FixedExact, FixedExactError> {
    for (s, name) in slots.iter().zip(names) {
        if q16(s.shape.h) <= 0 {
            return Err(FixedExactError::ZeroHeight {
                output: output.to_string(),
                term: name.clone(),
                number,
                height: s.shape.h,
            });
        }
    }
    let from = slots
        .iter()
        .map(|s| s.shape.l)
        .fold(f64::INFINITY, f64::min);
    let to = slots
        .iter()
        .map(|s| s.shape.r)
        .fold(f64::NEG_INFINITY, f64::max);
    // Position 0 is the origin's Q16.16 value, so that the result adds it exactly.
    let origin = q16(from) as f64 / 65536.0;
    if !(to - origin < 32767.0 && origin.abs() <= 32767.0) {
        return Err(FixedExactError::TooWide {
            output: output.to_string(),
            number,
            width: to - from,
            from,
            to,
        });
    }
    if let Some(fixed) = (0..=30).rev().find_map(|frac| at_frac(slots, origin, frac)) {
        return Ok(fixed);
    }
    // The moment's bound at whole position units, for the message.
    let bits = slots
        .iter()
        .map(|s| {
            let (h, w, r) = (
                s.shape.h * 65536.0,
                s.shape.r - s.shape.l,
                s.shape.r - origin,
            );
            12.0 * h * w * r
        })
        .sum::<f64>()
        .log2();
    Err(FixedExactError::TooLarge {
        output: output.to_string(),
        number,
        terms: slots.len(),
        height: slots.iter().map(|s| s.shape.h).fold(0.0, f64::max),
        width: to - from,
        bits,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use fcl_runtime::fuzzy::exact::Polyline;
    use fcl_runtime::fuzzy::exact_pairwise::PairwiseTerms;

    /// A partition of `n` triangles of height `h` over `[0, width]`.
    fn partition(n: usize, width: f64, h: f64) -> Vec<Slot> {
        let step = width / (n - 1) as f64;
        let polylines: Vec<Polyline> = (0..n)
            .map(|k| {
                let c = k as f64 * step;
                let mut points = Vec::new();
                if k > 0 {
                    points.push((c - step, 0.0));
                }
                points.push((c, h));
                if k + 1 < n {
                    points.push((c + step, 0.0));
                }
                Polyline { points }
            })
            .collect();
        PairwiseTerms::build(&polylines)
            .and_then(|p| p.in_term_order().map(<[Slot]>::to_vec))
            .expect("a partition")
    }

    fn names(n: usize) -> Vec<String> {
        (0..n).map(|k| format!("t{k}")).collect()
    }

    #[test]
    fn a_narrow_partition_gets_more_fraction_bits_than_a_wide_one_and_both_fit() {
        let narrow = analyse("y", &names(7), &partition(7, 2.0, 1.0), "q16.16").expect("fits");
        let wide = analyse("y", &names(7), &partition(7, 2000.0, 1.0), "q16.16").expect("fits");
        assert!(narrow.frac > wide.frac, "{} vs {}", narrow.frac, wide.frac);
        assert!(
            narrow.frac > 16,
            "the paper's width gets sub-Q16.16 positions"
        );
        for f in [&narrow, &wide] {
            assert!(
                f.moment_bound > 0
                    && 3 * f.area_bound as i128 * (f.den as i128) <= i64::MAX as i128
            );
            assert_eq!(f.extent, f.terms.last().expect("terms").r);
        }
    }

    #[test]
    fn too_wide_and_too_many_terms_are_refused_with_the_reason() {
        let err = analyse("y", &names(3), &partition(3, 40000.0, 1.0), "q15").expect_err("wide");
        assert!(matches!(err, FixedExactError::TooWide { .. }), "{err}");
        assert!(err.to_string().contains("wider than 32767"), "{err}");
        // A partition's supports add up to at most twice its span, so the width alone
        // always fits at whole position units; tall terms over a wide span do not.
        assert!(analyse("y", &names(501), &partition(501, 30000.0, 1.0), "q15").is_ok());
        let err =
            analyse("y", &names(9), &partition(9, 30000.0, 30000.0), "q16.16").expect_err("tall");
        assert!(
            matches!(err, FixedExactError::TooLarge { terms: 9, .. }),
            "{err}"
        );
        assert!(err.to_string().contains("more than i64 holds"), "{err}");
    }
}
