//! Contour lines by marching squares over a regular grid.

/// The straight pieces of the contour at `level` of `z` (`z[j][i]` at `(xs[i], ys[j])`): each
/// cell's edge crossings joined in pairs, a saddle resolved by the cell's mean; cells with
/// an undefined corner are skipped.
pub fn segments(xs: &[f64], ys: &[f64], z: &[Vec<f64>], level: f64) -> Vec<[(f64, f64); 2]> {
    let mut out = Vec::new();
    for j in 0..ys.len().saturating_sub(1) {
        for i in 0..xs.len().saturating_sub(1) {
            let corners = [
                (xs[i], ys[j], z[j][i]),
                (xs[i + 1], ys[j], z[j][i + 1]),
                (xs[i + 1], ys[j + 1], z[j + 1][i + 1]),
                (xs[i], ys[j + 1], z[j + 1][i]),
            ];
            if corners.iter().any(|c| !c.2.is_finite()) {
                continue;
            }
            let mut crossings = Vec::with_capacity(4);
            for e in 0..4 {
                let (a, b) = (corners[e], corners[(e + 1) % 4]);
                if (a.2 < level) != (b.2 < level) {
                    let t = (level - a.2) / (b.2 - a.2);
                    crossings.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
                }
            }
            match crossings.as_slice() {
                [p, q] => out.push([*p, *q]),
                [p, q, r, t] => {
                    let mean = corners.iter().map(|c| c.2).sum::<f64>() / 4.0;
                    if (mean < level) == (corners[0].2 < level) {
                        out.push([*p, *t]);
                        out.push([*q, *r]);
                    } else {
                        out.push([*p, *q]);
                        out.push([*r, *t]);
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_has_one_straight_contour_through_its_level() {
        let xs = [0.0, 1.0, 2.0];
        let ys = [0.0, 1.0];
        let z = vec![vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 2.0]];
        let segs = segments(&xs, &ys, &z, 0.5);
        assert_eq!(segs.len(), 1);
        for p in segs[0] {
            assert!((p.0 - 0.5).abs() < 1e-12, "{segs:?}");
        }
    }
}
