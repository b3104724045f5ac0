//! Test inputs shared by the unrolled dispatch's tests ([`super::grid`], [`super::direct`]):
//! the paper's axes' breaks and the points that probe a cell search around them.

/// Every break, the tolerance margins' breaks of the paper's axes, their neighbours,
/// the range ends, ±inf and seeded random points: the inputs on which a cell search
/// must agree with `cell_of`.
pub fn points(breaks: &[f64]) -> Vec<f64> {
    let mut xs = vec![
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        f64::MAX,
        f64::MIN,
    ];
    for &b in breaks {
        let mut x = b;
        let mut y = b;
        for _ in 0..4 {
            xs.extend([x, y]);
            x = x.next_up();
            y = y.next_down();
        }
        xs.extend([b + 1e-7, b - 1e-7, b * 0.5, b * 2.0]);
    }
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    for _ in 0..20_000 {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (state >> 11) as f64 / (1u64 << 53) as f64;
        xs.push(-8.0 + 16.0 * u);
    }
    xs
}

/// The paper's axes: 7 triangles on [-3, 3], vertices at the integers, each cut at its
/// tolerance margins and the zero intervals' ends moved out by a millionth.
pub fn paper_breaks() -> Vec<f64> {
    let mut b = Vec::new();
    for v in -3i32..=3 {
        let v = f64::from(v);
        b.extend([v - 1.2e-5 - v.abs() * 1e-6, v + 1.2e-5 + v.abs() * 1e-6]);
        if v != 0.0 && v.abs() != 3.0 {
            b.push(v + 2e-6 * v.signum());
        }
    }
    b.sort_by(f64::total_cmp);
    b
}
