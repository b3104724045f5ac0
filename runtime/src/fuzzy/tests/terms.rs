//! Each term type at hand-checked points, from fuzzylite's formulas.

use crate::fuzzy::expr::{BinaryOp, Expr};
use crate::fuzzy::{NamedTerm, Term, TermContext};

fn mu(term: Term, x: f64) -> f64 {
    term.membership(x, TermContext::EMPTY)
}

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} != {b}");
}

#[test]
fn triangle_and_its_degenerate_cases() {
    let t = || Term::Triangle {
        a: 0.0,
        b: 1.0,
        c: 2.0,
    };
    close(mu(t(), 0.5), 0.5);
    close(mu(t(), 1.0), 1.0);
    close(mu(t(), 1.5), 0.5);
    close(mu(t(), -1.0), 0.0);
    close(mu(t(), 2.5), 0.0);
    // Within fuzzylite's 1e-6 of the foot the formula still applies.
    assert!(mu(t(), 2.0 + 1e-7) < 0.0);
    let vertical = Term::Triangle {
        a: 1.0,
        b: 1.0,
        c: 2.0,
    };
    close(mu(vertical.clone(), 1.0), 1.0);
    close(mu(vertical, 0.9999999), 1.0);
    let shoulder = Term::Triangle {
        a: f64::NEG_INFINITY,
        b: 0.0,
        c: 1.0,
    };
    close(mu(shoulder.clone(), -5.0), 1.0);
    close(mu(shoulder, f64::NEG_INFINITY), 1.0);
}

#[test]
fn trapezoid_rectangle_ramp() {
    let t = || Term::Trapezoid {
        a: 0.0,
        b: 1.0,
        c: 2.0,
        d: 3.0,
    };
    close(mu(t(), 0.5), 0.5);
    close(mu(t(), 1.5), 1.0);
    close(mu(t(), 2.5), 0.5);
    close(mu(t(), 3.5), 0.0);
    let square = Term::Trapezoid {
        a: 0.0,
        b: 0.0,
        c: 1.0,
        d: 1.0,
    };
    close(mu(square, 0.0), 1.0);
    let r = || Term::Rectangle {
        start: 0.0,
        end: 1.0,
    };
    close(mu(r(), 0.5), 1.0);
    close(mu(r(), 1.5), 0.0);
    close(mu(r(), 1.0000001), 1.0);
    close(
        mu(
            Term::Ramp {
                start: 0.0,
                end: 2.0,
            },
            1.0,
        ),
        0.5,
    );
    close(
        mu(
            Term::Ramp {
                start: 2.0,
                end: 0.0,
            },
            0.5,
        ),
        0.75,
    );
    close(
        mu(
            Term::Ramp {
                start: 2.0,
                end: 0.0,
            },
            -1.0,
        ),
        1.0,
    );
    close(
        mu(
            Term::Ramp {
                start: 1.0,
                end: 1.0,
            },
            1.0,
        ),
        0.0,
    );
}

#[test]
fn smooth_shapes() {
    let bell = || Term::Bell {
        center: 0.0,
        width: 2.0,
        slope: 3.0,
    };
    close(mu(bell(), 2.0), 0.5);
    close(mu(bell(), 0.0), 1.0);
    close(mu(bell(), 4.0), 1.0 / 65.0);
    close(
        mu(
            Term::Gaussian {
                mean: 0.0,
                std_dev: 1.0,
            },
            1.0,
        ),
        (-0.5f64).exp(),
    );
    let gp = || Term::GaussianProduct {
        mean_a: 0.0,
        std_dev_a: 1.0,
        mean_b: 2.0,
        std_dev_b: 1.0,
    };
    close(mu(gp(), 1.0), 1.0);
    close(mu(gp(), -1.0), (-0.5f64).exp());
    close(mu(gp(), 3.0), (-0.5f64).exp());
    let pi = || Term::PiShape {
        bottom_left: 0.0,
        top_left: 1.0,
        top_right: 2.0,
        bottom_right: 3.0,
    };
    close(mu(pi(), 0.5), 0.5);
    close(mu(pi(), 1.5), 1.0);
    close(mu(pi(), 2.5), 0.5);
    close(mu(pi(), 0.25), 0.125);
    let s = || Term::SShape {
        start: 0.0,
        end: 2.0,
    };
    close(mu(s(), 0.5), 0.125);
    close(mu(s(), 1.0), 0.5);
    close(mu(s(), 1.5), 0.875);
    close(mu(s(), 3.0), 1.0);
    let z = || Term::ZShape {
        start: 0.0,
        end: 2.0,
    };
    close(mu(z(), 0.5), 0.875);
    close(mu(z(), 1.5), 0.125);
    close(mu(z(), -1.0), 1.0);
    let sig = || Term::Sigmoid {
        inflection: 0.0,
        slope: 1.0,
    };
    close(mu(sig(), 0.0), 0.5);
    close(mu(sig(), 3f64.ln()), 0.75);
    let s5 = |x: f64| 1.0 / (1.0 + (-5.0 * x).exp());
    let diff = Term::SigmoidDifference {
        left: -1.0,
        rising: 5.0,
        falling: 5.0,
        right: 1.0,
    };
    close(mu(diff, 0.0), (s5(1.0) - s5(-1.0)).abs());
    let prod = Term::SigmoidProduct {
        left: -1.0,
        rising: 5.0,
        falling: -5.0,
        right: 1.0,
    };
    close(mu(prod, 0.0), s5(1.0) * s5(1.0));
    close(
        mu(
            Term::Spike {
                center: 0.0,
                width: 10.0,
            },
            1.0,
        ),
        (-1.0f64).exp(),
    );
    let cos = || Term::Cosine {
        center: 0.0,
        width: 2.0,
    };
    close(mu(cos(), 0.0), 1.0);
    close(mu(cos(), 0.5), 0.5);
    close(mu(cos(), 1.0), 0.0);
    close(mu(cos(), 1.5), 0.0);
}

#[test]
fn steps_and_concave() {
    let up = || Term::Binary {
        start: 0.0,
        direction: 1.0,
    };
    close(mu(up(), 0.0), 1.0);
    close(mu(up(), -1.0), 0.0);
    let down = || Term::Binary {
        start: 0.0,
        direction: -1.0,
    };
    close(mu(down(), -1.0), 1.0);
    close(mu(down(), 1.0), 0.0);
    let inc = || Term::Concave {
        inflection: 0.5,
        end: 1.0,
    };
    close(mu(inc(), 0.0), 1.0 / 3.0);
    close(mu(inc(), 0.5), 0.5);
    close(mu(inc(), 2.0), 1.0);
    let dec = || Term::Concave {
        inflection: 1.0,
        end: 0.5,
    };
    close(mu(dec(), 1.5), 1.0 / 3.0);
    close(mu(dec(), 0.0), 1.0);
}

#[test]
fn discrete_interpolates_and_holds_the_ends() {
    let d = || Term::Discrete {
        points: vec![(0.0, 0.0), (1.0, 1.0), (2.0, 0.5)],
    };
    close(mu(d(), 0.5), 0.5);
    close(mu(d(), 1.5), 0.75);
    close(mu(d(), 1.0), 1.0);
    close(mu(d(), -1.0), 0.0);
    close(mu(d(), 3.0), 0.5);
}

#[test]
fn takagi_sugeno_terms_read_variables_and_ignore_height() {
    let ctx = TermContext {
        inputs: &[1.0, 2.0],
        outputs: &[10.0],
    };
    let lin = Term::Linear {
        coefficients: vec![2.0, 3.0, 1.0],
    };
    close(lin.membership(f64::NAN, ctx), 9.0);
    let no_constant = Term::Linear {
        coefficients: vec![2.0],
    };
    close(no_constant.membership(0.0, ctx), 2.0);
    let f = Term::Function {
        expr: Expr::Binary(
            BinaryOp::Add,
            Box::new(Expr::Binary(
                BinaryOp::Mul,
                Box::new(Expr::X),
                Box::new(Expr::Number(2.0)),
            )),
            Box::new(Expr::Binary(
                BinaryOp::Sub,
                Box::new(Expr::Input(1)),
                Box::new(Expr::Output(0)),
            )),
        ),
    };
    close(f.membership(3.0, ctx), 6.0 + 2.0 - 10.0);
    let mut c = NamedTerm::new("c", Term::Constant { value: 3.5 });
    c.height = 0.5;
    close(c.membership(0.0, ctx), 3.5);
    let mut t = NamedTerm::new(
        "t",
        Term::Triangle {
            a: 0.0,
            b: 1.0,
            c: 2.0,
        },
    );
    t.height = 0.5;
    close(t.membership(1.0, ctx), 0.5);
}

#[test]
fn jfuzzylogic_shapes_differ_where_documented() {
    let g2 = Term::Gauss2 {
        mean1: 1.0,
        std_dev1: 1.0,
        mean2: 0.0,
        std_dev2: 1.0,
    };
    let gp = Term::GaussianProduct {
        mean_a: 1.0,
        std_dev_a: 1.0,
        mean_b: 0.0,
        std_dev_b: 1.0,
    };
    close(mu(g2, 0.5), (-0.125f64).exp());
    close(mu(gp, 0.5), (-0.25f64).exp());
    let ds = Term::DifferenceSigmoidal {
        gain1: 5.0,
        center1: 1.0,
        gain2: 5.0,
        center2: -1.0,
    };
    // jFuzzyLogic's MembershipFunctionDifferenceSigmoidal: max(0, s1 - s2). At x = 0 the
    // second sigmoid (centre -1) is the higher: s1 = 1/(1+e^5), s2 = 1/(1+e^-5), so 0.
    assert_eq!(mu(ds.clone(), 0.0), 0.0);
    // Where the first is the higher (gains of opposite sign: a bump), the difference.
    let bump = Term::DifferenceSigmoidal {
        gain1: 5.0,
        center1: -1.0,
        gain2: 5.0,
        center2: 1.0,
    };
    let s = |x: f64, a: f64, c: f64| 1.0 / (1.0 + (-a * (x - c)).exp());
    close(mu(bump.clone(), 0.0), s(0.0, 5.0, -1.0) - s(0.0, 5.0, 1.0));
    close(mu(bump, 0.5), s(0.5, 5.0, -1.0) - s(0.5, 5.0, 1.0));
    assert_eq!(mu(ds, -3.0), 0.0);
    let s = || Term::Singletons {
        points: vec![(1.0, 0.5), (2.0, 1.0)],
    };
    close(mu(s(), 1.0), 0.5);
    close(mu(s(), 1.1), 0.0);
}

#[test]
fn every_shape_maps_nan_to_nan() {
    let shapes = vec![
        Term::Bell {
            center: 0.0,
            width: 1.0,
            slope: 1.0,
        },
        Term::Binary {
            start: 0.0,
            direction: 1.0,
        },
        Term::Concave {
            inflection: 0.0,
            end: 1.0,
        },
        Term::Cosine {
            center: 0.0,
            width: 1.0,
        },
        Term::Discrete {
            points: vec![(0.0, 0.0), (1.0, 1.0)],
        },
        Term::Gaussian {
            mean: 0.0,
            std_dev: 1.0,
        },
        Term::GaussianProduct {
            mean_a: 0.0,
            std_dev_a: 1.0,
            mean_b: 1.0,
            std_dev_b: 1.0,
        },
        Term::PiShape {
            bottom_left: 0.0,
            top_left: 1.0,
            top_right: 2.0,
            bottom_right: 3.0,
        },
        Term::Ramp {
            start: 0.0,
            end: 1.0,
        },
        Term::Rectangle {
            start: 0.0,
            end: 1.0,
        },
        Term::SShape {
            start: 0.0,
            end: 1.0,
        },
        Term::Sigmoid {
            inflection: 0.0,
            slope: 1.0,
        },
        Term::SigmoidDifference {
            left: 0.0,
            rising: 1.0,
            falling: 1.0,
            right: 1.0,
        },
        Term::SigmoidProduct {
            left: 0.0,
            rising: 1.0,
            falling: -1.0,
            right: 1.0,
        },
        Term::Spike {
            center: 0.0,
            width: 1.0,
        },
        Term::Trapezoid {
            a: 0.0,
            b: 1.0,
            c: 2.0,
            d: 3.0,
        },
        Term::Triangle {
            a: 0.0,
            b: 1.0,
            c: 2.0,
        },
        Term::ZShape {
            start: 0.0,
            end: 1.0,
        },
        Term::Gauss2 {
            mean1: 0.0,
            std_dev1: 1.0,
            mean2: 1.0,
            std_dev2: 1.0,
        },
        Term::DifferenceSigmoidal {
            gain1: 1.0,
            center1: 0.0,
            gain2: 1.0,
            center2: 1.0,
        },
        Term::Singletons {
            points: vec![(0.0, 1.0)],
        },
    ];
    for s in shapes {
        assert!(mu(s.clone(), f64::NAN).is_nan(), "{}", s.kind_name());
    }
}

#[test]
fn tsukamoto_inversions_follow_fuzzylite() {
    let ctx = TermContext::EMPTY;
    let inv = |t: Term, w: f64| NamedTerm::new("t", t).tsukamoto(w, 0.0, 1.0, ctx);
    close(
        inv(
            Term::Ramp {
                start: 0.0,
                end: 1.0,
            },
            0.25,
        ),
        0.25,
    );
    close(
        inv(
            Term::Ramp {
                start: 0.6,
                end: 0.4,
            },
            0.5,
        ),
        0.5,
    );
    close(
        inv(
            Term::Sigmoid {
                inflection: 0.5,
                slope: 30.0,
            },
            0.5,
        ),
        0.5,
    );
    close(
        inv(
            Term::Sigmoid {
                inflection: 0.5,
                slope: 30.0,
            },
            1.0,
        ),
        1.0,
    );
    close(
        inv(
            Term::Sigmoid {
                inflection: 0.5,
                slope: -30.0,
            },
            1.0,
        ),
        0.0,
    );
    // fuzzylite 6.0 divides by membership(w): (0.5 - 1) / 0.4 + 1.5.
    close(
        inv(
            Term::Concave {
                inflection: 0.5,
                end: 1.0,
            },
            0.25,
        ),
        0.25,
    );
    close(
        inv(
            Term::SShape {
                start: 0.0,
                end: 1.0,
            },
            0.5,
        ),
        0.5,
    );
    close(
        inv(
            Term::ZShape {
                start: 0.0,
                end: 1.0,
            },
            0.5,
        ),
        0.5,
    );
}

#[test]
fn classification_of_shapes() {
    assert!(
        Term::Triangle {
            a: 0.0,
            b: 1.0,
            c: 2.0
        }
        .is_piecewise_linear()
    );
    assert!(Term::Discrete { points: vec![] }.is_piecewise_linear());
    assert!(
        !Term::Gaussian {
            mean: 0.0,
            std_dev: 1.0
        }
        .is_piecewise_linear()
    );
    assert!(
        Term::Ramp {
            start: 0.0,
            end: 1.0
        }
        .is_monotonic()
    );
    assert!(
        !Term::Triangle {
            a: 0.0,
            b: 1.0,
            c: 2.0
        }
        .is_monotonic()
    );
}

#[test]
fn memberships_are_exactly_zero_outside_their_zero_interval() {
    // The engine's fast path writes +0.0 for the terms whose interval does not hold the
    // input instead of computing them; the formula must give exactly that there, also
    // just past the widened edges and at magnitudes where 1e-6 is below an ulp.
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
    for k in 0..4000 {
        let scale = [1.0, 1e-3, 1e4, 1e12][k % 4];
        let mut v: Vec<f64> = (0..4)
            .map(|_| (rng.random::<f64>() - 0.5) * scale)
            .collect();
        v.sort_by(f64::total_cmp);
        let term = match k / 4 % 4 {
            0 => Term::Triangle {
                a: v[0],
                b: v[1],
                c: v[3],
            },
            1 => Term::Trapezoid {
                a: v[0],
                b: v[1],
                c: v[2],
                d: v[3],
            },
            2 => Term::Discrete {
                points: vec![(v[0], 0.0), (v[1], 1.0), (v[3], 0.0)],
            },
            _ => Term::Discrete {
                points: vec![(v[0], 0.0), (v[2], 0.5), (v[3], 1.0)],
            },
        };
        let mut named = NamedTerm::new("t", term);
        named.height = rng.random::<f64>();
        let (lo, hi) = named.zero_outside();
        assert!(lo.is_finite() && lo <= v[0], "{named:?}: {lo}");
        assert!(
            hi.is_finite() == (k / 4 % 4 != 3) && hi >= v[3],
            "{named:?}: {hi}"
        );
        let mut beyond = vec![f64::NEG_INFINITY, f64::INFINITY, v[0], v[3]];
        for (edge, step) in [(lo, -1.0), (hi, 1.0)] {
            let mut x = edge;
            for _ in 0..4 {
                x = if step < 0.0 {
                    x.next_down()
                } else {
                    x.next_up()
                };
                beyond.push(x);
            }
            for _ in 0..4 {
                beyond.push(edge + step * rng.random::<f64>() * 4e-5 * (1.0 + edge.abs()));
            }
        }
        for x in beyond {
            if x < lo || x > hi {
                let m = named.membership(x, TermContext::EMPTY);
                assert_eq!(m.to_bits(), 0, "{named:?} at {x}: {m}");
            }
        }
    }
    // No guarantee without a finite, non-negative height, or for shapes without a
    // bounded support.
    let mut negative = NamedTerm::new(
        "n",
        Term::Triangle {
            a: 0.0,
            b: 1.0,
            c: 2.0,
        },
    );
    negative.height = -1.0;
    let everywhere = (f64::NEG_INFINITY, f64::INFINITY);
    assert_eq!(negative.zero_outside(), everywhere);
    let gauss = NamedTerm::new(
        "g",
        Term::Gaussian {
            mean: 0.0,
            std_dev: 1.0,
        },
    );
    assert_eq!(gauss.zero_outside(), everywhere);
}

#[test]
fn two_point_lists_interpolate_as_the_search_does() {
    // Two points skip the searches; a third point beyond the second makes the same
    // interpolation go through them, bit for bit.
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(4);
    for _ in 0..2000 {
        let a = rng.random::<f64>() * 4.0 - 2.0;
        let b = a + 1e-3 + rng.random::<f64>() * 3.0;
        let (ya, yb) = (rng.random::<f64>(), rng.random::<f64>());
        let two = Term::Discrete {
            points: vec![(a, ya), (b, yb)],
        };
        let three = Term::Discrete {
            points: vec![(a, ya), (b, yb), (b + 1.0, yb)],
        };
        for x in [a - 1.0, a, b, b + 0.5, a + (b - a) * rng.random::<f64>()] {
            assert_eq!(
                mu(two.clone(), x).to_bits(),
                mu(three.clone(), x).to_bits(),
                "{x}"
            );
        }
    }
}

#[test]
fn a_gaussian_of_zero_spread_is_a_spike_at_its_mean() {
    let spike = || Term::Gaussian {
        mean: 5.0,
        std_dev: 0.0,
    };
    assert_eq!(mu(spike(), 5.0), 1.0, "fires fully at the mean");
    assert_eq!(mu(spike(), 5.0 + 1e-9), 0.0);
    assert_eq!(mu(spike(), 4.0), 0.0);
    assert!(mu(spike(), f64::NAN).is_nan());
    // The product form inherits it on each side.
    let gp = Term::GaussianProduct {
        mean_a: 5.0,
        std_dev_a: 0.0,
        mean_b: 6.0,
        std_dev_b: 1.0,
    };
    assert_eq!(mu(gp.clone(), 4.0), 0.0);
    assert_eq!(mu(gp, 5.5), 1.0, "between the means");
}

/// pyfuzzylite 8's `Arc` and `SemiEllipse` (term.py), worked by hand: a rising arc of
/// radius 2 from 0 to 2 is `sqrt(4 - (x - 2)²) / 2` (√3/2 at 1), 1 beyond 2, 0 before 0.
#[test]
fn pyfuzzylite_8s_arc_and_semi_ellipse() {
    let rising = Term::Arc {
        start: 0.0,
        end: 2.0,
    };
    let falling = Term::Arc {
        start: 2.0,
        end: 0.0,
    };
    let half_root_three = 3f64.sqrt() / 2.0;
    for (x, want) in [
        (-1.0, 0.0),
        (0.0, 0.0),
        (1.0, half_root_three),
        (2.0, 1.0),
        (3.0, 1.0),
    ] {
        close(mu(rising.clone(), x), want);
    }
    for (x, want) in [
        (-1.0, 1.0),
        (0.0, 1.0),
        (1.0, half_root_three),
        (2.0, 0.0),
        (3.0, 0.0),
    ] {
        close(mu(falling.clone(), x), want);
    }
    // pyfuzzylite's `np.where` on neither side: 0 everywhere for a zero-length arc.
    let point = Term::Arc {
        start: 1.0,
        end: 1.0,
    };
    for x in [0.0, 1.0, 2.0] {
        assert_eq!(mu(point.clone(), x).to_bits(), 0);
    }
    // A half ellipse over [0, 4]: radius 2 around 2, either parameter order.
    for (start, end) in [(0.0, 4.0), (4.0, 0.0)] {
        let ellipse = Term::SemiEllipse { start, end };
        for (x, want) in [
            (-1.0, 0.0),
            (0.0, 0.0),
            (1.0, half_root_three),
            (2.0, 1.0),
            (5.0, 0.0),
        ] {
            close(mu(ellipse.clone(), x), want);
        }
    }
    // Zero width: pyfuzzylite's 0 / 0 at the point, 0 elsewhere.
    let flat = Term::SemiEllipse {
        start: 1.0,
        end: 1.0,
    };
    assert!(mu(flat.clone(), 1.0).is_nan());
    assert_eq!(mu(flat, 2.0).to_bits(), 0);
    // The height scales both; NaN stays NaN.
    let mut tall = NamedTerm::new("a", rising.clone());
    tall.height = 0.5;
    close(
        tall.membership(1.0, TermContext::EMPTY),
        0.5 * half_root_three,
    );
    assert!(mu(rising.clone(), f64::NAN).is_nan());
    assert!(rising.is_monotonic() && falling.is_monotonic());
    assert!(
        !Term::SemiEllipse {
            start: 0.0,
            end: 1.0
        }
        .is_monotonic()
    );
    // pyfuzzylite 8's `Arc::tsukamoto`: `c ± sqrt(r² - (w r / h)²)`, the inverse on the arc.
    let inv = |t: &NamedTerm, w: f64| t.tsukamoto(w, 0.0, 2.0, TermContext::EMPTY);
    close(inv(&NamedTerm::new("r", rising), half_root_three), 1.0);
    close(inv(&NamedTerm::new("f", falling), half_root_three), 1.0);
    close(inv(&tall, 0.5 * half_root_three), 1.0);
}

/// The engine's fast path may skip a term outside `zero_outside`: the new shapes give
/// exactly +0 there, at the edges' neighbouring doubles and far away.
#[test]
fn arcs_and_semi_ellipses_are_exactly_zero_outside_their_zero_interval() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(8);
    for k in 0..2000 {
        let scale = [1.0, 1e-3, 1e4, 1e12][k % 4];
        let (a, b) = (
            (rng.random::<f64>() - 0.5) * scale,
            (rng.random::<f64>() - 0.5) * scale,
        );
        let term = match k / 4 % 3 {
            0 => Term::SemiEllipse { start: a, end: b },
            1 => Term::Arc { start: a, end: b },
            _ => Term::Arc { start: b, end: a },
        };
        let mut named = NamedTerm::new("t", term);
        named.height = rng.random::<f64>();
        let (lo, hi) = named.zero_outside();
        assert!(lo <= a.min(b) && hi >= a.min(b), "{named:?}: ({lo}, {hi})");
        let mut beyond = vec![f64::NEG_INFINITY, f64::INFINITY];
        for edge in [lo, hi].into_iter().filter(|e| e.is_finite()) {
            beyond.extend([edge.next_down(), edge.next_up(), edge - scale, edge + scale]);
        }
        for x in beyond {
            if x < lo || x > hi {
                let m = named.membership(x, TermContext::EMPTY);
                assert_eq!(m.to_bits(), 0, "{named:?} at {x}: {m}");
            }
        }
    }
}
