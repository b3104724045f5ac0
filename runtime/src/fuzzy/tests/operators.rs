//! Norms and hedges at hand-computed points, including their degenerate cases.

use crate::fuzzy::{Hedge, SNorm, TNorm};

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} != {b}");
}

#[test]
fn t_norms() {
    let (a, b) = (0.3, 0.6);
    close(TNorm::Minimum.compute(a, b), 0.3);
    close(TNorm::AlgebraicProduct.compute(a, b), 0.18);
    close(TNorm::BoundedDifference.compute(a, b), 0.0);
    close(TNorm::BoundedDifference.compute(0.7, 0.6), 0.3);
    close(TNorm::DrasticProduct.compute(a, b), 0.0);
    close(TNorm::DrasticProduct.compute(1.0, b), 0.6);
    close(TNorm::EinsteinProduct.compute(a, b), 0.18 / 1.28);
    close(TNorm::HamacherProduct.compute(a, b), 0.25);
    close(TNorm::HamacherProduct.compute(0.0, 0.0), 0.0);
    close(TNorm::NilpotentMinimum.compute(a, b), 0.0);
    close(TNorm::NilpotentMinimum.compute(0.5, 0.7), 0.5);
    // fuzzylite's min ignores a NaN operand.
    close(TNorm::Minimum.compute(f64::NAN, b), 0.6);
}

#[test]
fn s_norms() {
    let (a, b) = (0.3, 0.6);
    close(SNorm::Maximum.compute(a, b), 0.6);
    close(SNorm::AlgebraicSum.compute(a, b), 0.72);
    close(SNorm::BoundedSum.compute(a, b), 0.9);
    close(SNorm::BoundedSum.compute(0.7, b), 1.0);
    close(SNorm::DrasticSum.compute(a, b), 1.0);
    close(SNorm::DrasticSum.compute(0.0, 0.4), 0.4);
    close(SNorm::EinsteinSum.compute(a, b), 0.9 / 1.18);
    close(SNorm::HamacherSum.compute(a, b), 0.54 / 0.82);
    close(SNorm::HamacherSum.compute(1.0, 1.0), 1.0);
    close(SNorm::NilpotentMaximum.compute(a, b), 0.6);
    close(SNorm::NilpotentMaximum.compute(0.5, 0.7), 1.0);
    close(SNorm::NormalizedSum.compute(a, b), 0.9);
    close(SNorm::NormalizedSum.compute(0.7, 0.8), 1.0);
    close(SNorm::UnboundedSum.compute(0.7, 0.8), 1.5);
    close(SNorm::Maximum.compute(a, f64::NAN), 0.3);
}

#[test]
fn hedges() {
    close(Hedge::Any.apply(0.25), 1.0);
    close(Hedge::Extremely.apply(0.25), 0.125);
    close(Hedge::Extremely.apply(0.81), 1.0 - 2.0 * 0.19 * 0.19);
    close(Hedge::Not.apply(0.25), 0.75);
    close(Hedge::Seldom.apply(0.25), 0.125f64.sqrt());
    close(Hedge::Seldom.apply(0.81), 1.0 - 0.095f64.sqrt());
    close(Hedge::Somewhat.apply(0.81), 0.9);
    close(Hedge::Very.apply(0.25), 0.0625);
    // `very not x` applies `not` first.
    close(Hedge::apply_all(&[Hedge::Very, Hedge::Not], 0.25), 0.5625);
}
