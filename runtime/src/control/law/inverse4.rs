//! The closed-form 4×4 inverse of the fuzzy-PID loop matrix `I + K_d' H`.
//!
//! The gains change at every control step, so the loop matrix is inverted at every step;
//! `nalgebra`'s `Matrix4::try_inverse` is a generic, out-of-line function. This is the
//! same cofactor expansion (nalgebra 0.35's `do_inverse4`), written expression for
//! expression in the same order over a plain column-major array, so the compiler can
//! inline and schedule it while every result stays bit-identical (tested below).

/// The inverse of the column-major 4×4 matrix `m`, or `None` if its determinant is zero.
#[inline]
#[rustfmt::skip]
pub(super) fn inverse4(m: &[f64; 16]) -> Option<[f64; 16]> {

    let cofactor00 = m[5] * m[10] * m[15]
        - m[5] * m[11] * m[14]
        - m[9] * m[6] * m[15]
        + m[9] * m[7] * m[14]
        + m[13] * m[6] * m[11]
        - m[13] * m[7] * m[10];

    let cofactor01 = -m[4] * m[10] * m[15]
        + m[4] * m[11] * m[14]
        + m[8] * m[6] * m[15]
        - m[8] * m[7] * m[14]
        - m[12] * m[6] * m[11]
        + m[12] * m[7] * m[10];

    let cofactor02 = m[4] * m[9] * m[15]
        - m[4] * m[11] * m[13]
        - m[8] * m[5] * m[15]
        + m[8] * m[7] * m[13]
        + m[12] * m[5] * m[11]
        - m[12] * m[7] * m[9];

    let cofactor03 = -m[4] * m[9] * m[14]
        + m[4] * m[10] * m[13]
        + m[8] * m[5] * m[14]
        - m[8] * m[6] * m[13]
        - m[12] * m[5] * m[10]
        + m[12] * m[6] * m[9];

    let det = m[0] * cofactor00
        + m[1] * cofactor01
        + m[2] * cofactor02
        + m[3] * cofactor03;

    if det == 0.0 {
        return None;
    }
    let mut out = [0.0; 16];
    out[0] = cofactor00;

    out[1] = -m[1] * m[10] * m[15]
        + m[1] * m[11] * m[14]
        + m[9] * m[2] * m[15]
        - m[9] * m[3] * m[14]
        - m[13] * m[2] * m[11]
        + m[13] * m[3] * m[10];

    out[2] = m[1] * m[6] * m[15]
        - m[1] * m[7] * m[14]
        - m[5] * m[2] * m[15]
        + m[5] * m[3] * m[14]
        + m[13] * m[2] * m[7]
        - m[13] * m[3] * m[6];

    out[3] = -m[1] * m[6] * m[11]
        + m[1] * m[7] * m[10]
        + m[5] * m[2] * m[11]
        - m[5] * m[3] * m[10]
        - m[9] * m[2] * m[7]
        + m[9] * m[3] * m[6];

    out[4] = cofactor01;

    out[5] = m[0] * m[10] * m[15]
        - m[0] * m[11] * m[14]
        - m[8] * m[2] * m[15]
        + m[8] * m[3] * m[14]
        + m[12] * m[2] * m[11]
        - m[12] * m[3] * m[10];

    out[6] = -m[0] * m[6] * m[15]
        + m[0] * m[7] * m[14]
        + m[4] * m[2] * m[15]
        - m[4] * m[3] * m[14]
        - m[12] * m[2] * m[7]
        + m[12] * m[3] * m[6];

    out[7] = m[0] * m[6] * m[11]
        - m[0] * m[7] * m[10]
        - m[4] * m[2] * m[11]
        + m[4] * m[3] * m[10]
        + m[8] * m[2] * m[7]
        - m[8] * m[3] * m[6];

    out[8] = cofactor02;

    out[9] = -m[0] * m[9] * m[15]
        + m[0] * m[11] * m[13]
        + m[8] * m[1] * m[15]
        - m[8] * m[3] * m[13]
        - m[12] * m[1] * m[11]
        + m[12] * m[3] * m[9];

    out[10] = m[0] * m[5] * m[15]
        - m[0] * m[7] * m[13]
        - m[4] * m[1] * m[15]
        + m[4] * m[3] * m[13]
        + m[12] * m[1] * m[7]
        - m[12] * m[3] * m[5];

    out[12] = cofactor03;

    out[11] = -m[0] * m[5] * m[11]
        + m[0] * m[7] * m[9]
        + m[4] * m[1] * m[11]
        - m[4] * m[3] * m[9]
        - m[8] * m[1] * m[7]
        + m[8] * m[3] * m[5];

    out[13] = m[0] * m[9] * m[14]
        - m[0] * m[10] * m[13]
        - m[8] * m[1] * m[14]
        + m[8] * m[2] * m[13]
        + m[12] * m[1] * m[10]
        - m[12] * m[2] * m[9];

    out[14] = -m[0] * m[5] * m[14]
        + m[0] * m[6] * m[13]
        + m[4] * m[1] * m[14]
        - m[4] * m[2] * m[13]
        - m[12] * m[1] * m[6]
        + m[12] * m[2] * m[5];

    out[15] = m[0] * m[5] * m[10]
        - m[0] * m[6] * m[9]
        - m[4] * m[1] * m[10]
        + m[4] * m[2] * m[9]
        + m[8] * m[1] * m[6]
        - m[8] * m[2] * m[5];

    let inv_det = 1.0 / det;
    for v in &mut out {
        *v *= inv_det;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix4;
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64Mcg;

    #[test]
    fn bit_identical_to_nalgebra() {
        let mut rng = Pcg64Mcg::seed_from_u64(7);
        for case in 0..2000 {
            let m: [f64; 16] = std::array::from_fn(|i| {
                let v: f64 = rng.random_range(-2.0..2.0);
                if case % 3 == 0 && i % 5 == 0 {
                    1.0 + v
                } else {
                    v
                }
            });
            let reference = Matrix4::from_column_slice(&m).try_inverse();
            let ours = inverse4(&m);
            match (reference, ours) {
                (Some(r), Some(o)) => {
                    for (a, b) in r.as_slice().iter().zip(&o) {
                        assert_eq!(a.to_bits(), b.to_bits(), "case {case}");
                    }
                }
                (None, None) => {}
                other => panic!("case {case}: {other:?}"),
            }
        }
        assert_eq!(inverse4(&[0.0; 16]), None);
        assert_eq!(Matrix4::<f64>::zeros().try_inverse(), None);
    }
}
