//! Interpolation, saturation, NaN, non-uniform axes and the `.fclt` round trip.

use super::format::{MAGIC, VERSION};
use super::*;

fn names(prefix: &str, n: usize) -> Vec<String> {
    (0..n).map(|k| format!("{prefix}{k}")).collect()
}

/// `f(x) = 1 + 2 x0 - 3 x1 + 0.5 x0 x1` (multilinear) and `g = x0 x1 - x1`.
fn bilinear(x: &[f64], out: &mut [f64]) {
    out[0] = 1.0 + 2.0 * x[0] - 3.0 * x[1] + 0.5 * x[0] * x[1];
    out[1] = x[0] * x[1] - x[1];
}

fn bilinear_table(a0: Axis, a1: Axis) -> Table {
    Table::from_fn(names("x", 2), names("y", 2), vec![a0, a1], bilinear).unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn multilinear_functions_are_reproduced_exactly_inside_uniform_and_non_uniform_grids() {
    let uniform = bilinear_table(
        Axis::uniform(-3.0, 3.0, 7).unwrap(),
        Axis::uniform(-1.0, 2.0, 4).unwrap(),
    );
    let skewed = bilinear_table(
        Axis::new(vec![-3.0, -2.9, -0.5, 0.0, 0.1, 3.0]).unwrap(),
        Axis::new(vec![-1.0, 1.5, 1.75, 2.0]).unwrap(),
    );
    assert!(uniform.axes()[0].is_uniform() && !skewed.axes()[0].is_uniform());
    let mut got = [0.0; 2];
    let mut want = [0.0; 2];
    for i in 0..=60 {
        for j in 0..=30 {
            let x = [-3.0 + 0.1 * i as f64, -1.0 + 0.1 * j as f64];
            bilinear(&x, &mut want);
            for t in [&uniform, &skewed] {
                t.evaluate(&x, &mut got);
                assert!(
                    close(got[0], want[0]) && close(got[1], want[1]),
                    "{x:?}: {got:?} vs {want:?}"
                );
            }
        }
    }
}

#[test]
fn three_inputs_are_trilinear_and_one_input_is_linear() {
    let f = |x: &[f64], out: &mut [f64]| out[0] = x[0] * x[1] * x[2] - 2.0 * x[2] + x[0];
    let t = Table::from_fn(
        names("x", 3),
        names("y", 1),
        vec![
            Axis::uniform(0.0, 1.0, 3).unwrap(),
            Axis::new(vec![-1.0, 0.3, 2.0]).unwrap(),
            Axis::uniform(-2.0, 2.0, 5).unwrap(),
        ],
        f,
    )
    .unwrap();
    let mut got = [0.0];
    let mut want = [0.0];
    for x in [
        [0.25, 0.7, -1.3],
        [1.0, 2.0, 2.0],
        [0.0, -1.0, -2.0],
        [0.9, 0.31, 0.01],
    ] {
        t.evaluate(&x, &mut got);
        f(&x, &mut want);
        assert!(close(got[0], want[0]), "{x:?}: {got:?} vs {want:?}");
    }
    let line = Table::from_fn(
        names("x", 1),
        names("y", 1),
        vec![Axis::new(vec![0.0, 1.0, 4.0]).unwrap()],
        |x, out| out[0] = x[0] * x[0],
    )
    .unwrap();
    line.evaluate(&[2.5], &mut got);
    assert!(close(got[0], 1.0 + 1.5 / 3.0 * 15.0), "{got:?}");
}

#[test]
fn a_non_linear_function_is_interpolated_between_nodes_not_reproduced() {
    let t = Table::from_fn(
        names("x", 2),
        names("y", 1),
        vec![
            Axis::uniform(0.0, 1.0, 2).unwrap(),
            Axis::uniform(0.0, 1.0, 2).unwrap(),
        ],
        |x, out| out[0] = x[0] * x[0] + x[1],
    )
    .unwrap();
    let mut got = [0.0];
    t.evaluate(&[0.5, 0.0], &mut got);
    assert!(close(got[0], 0.5), "chord value, not 0.25: {got:?}");
}

#[test]
fn out_of_range_and_infinite_inputs_saturate_to_the_box() {
    let t = bilinear_table(
        Axis::uniform(-3.0, 3.0, 7).unwrap(),
        Axis::new(vec![-1.0, 0.0, 0.5, 2.0]).unwrap(),
    );
    let mut got = [0.0; 2];
    let mut want = [0.0; 2];
    for (x, at) in [
        ([-10.0, 5.0], [-3.0, 2.0]),
        ([f64::INFINITY, f64::NEG_INFINITY], [3.0, -1.0]),
        ([1.5, 1e300], [1.5, 2.0]),
        ([-3.0000001, 0.25], [-3.0, 0.25]),
    ] {
        t.evaluate(&x, &mut got);
        bilinear(&at, &mut want);
        assert!(
            close(got[0], want[0]) && close(got[1], want[1]),
            "{x:?}: {got:?} vs {want:?}"
        );
    }
}

#[test]
fn a_nan_input_gives_nan_outputs_in_every_path() {
    let two = bilinear_table(
        Axis::uniform(0.0, 1.0, 3).unwrap(),
        Axis::uniform(0.0, 1.0, 3).unwrap(),
    );
    let mut out = [0.0; 2];
    two.evaluate(&[0.5, f64::NAN], &mut out);
    assert!(out.iter().all(|v| v.is_nan()));
    let one = Table::from_fn(
        names("x", 1),
        names("y", 2),
        vec![Axis::uniform(0.0, 1.0, 3).unwrap()],
        |_, o| o.fill(1.0),
    )
    .unwrap();
    one.evaluate(&[f64::NAN], &mut out);
    assert!(out.iter().all(|v| v.is_nan()));
}

#[test]
fn the_non_uniform_cell_search_finds_the_cell_of_every_point() {
    let points = vec![-5.0, -4.99, -1.0, 0.0, 0.001, 0.002, 3.0, 7.5, 7.6, 100.0];
    let axis = Axis::new(points.clone()).unwrap();
    let mut x = -6.0;
    while x < 101.0 {
        let (i, t) = axis.locate(x);
        let c = x.clamp(-5.0, 100.0);
        assert!(points[i] <= c && c <= points[i + 1], "{x}: cell {i}");
        assert!((0.0..=1.0).contains(&t), "{x}: fraction {t}");
        x += 0.0137;
    }
    for (k, &p) in points.iter().enumerate() {
        let (i, t) = axis.locate(p);
        assert!(
            close(points[i] + t * (points[i + 1] - points[i]), p),
            "breakpoint {k}"
        );
    }
    assert_eq!(axis.locate(100.0), (8, 1.0));
}

#[test]
fn bad_axes_and_shapes_are_errors() {
    assert!(matches!(
        Axis::uniform(0.0, 1.0, 1),
        Err(TableError::Axis(_))
    ));
    assert!(matches!(
        Axis::uniform(1.0, 1.0, 3),
        Err(TableError::Axis(_))
    ));
    assert!(matches!(
        Axis::new(vec![0.0, f64::NAN]),
        Err(TableError::Axis(_))
    ));
    assert!(matches!(
        Axis::new(vec![0.0, 2.0, 1.0]),
        Err(TableError::Axis(_))
    ));
    let axis = || Axis::uniform(0.0, 1.0, 2).unwrap();
    let e = Table::new(names("x", 1), names("y", 1), vec![axis()], vec![0.0; 3]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "bad table shape: expected 2 values (2 nodes × 1 outputs), got 3"
    );
    assert!(Table::new(names("x", 2), names("y", 1), vec![axis()], vec![0.0; 2]).is_err());
    assert!(Table::new(vec![], names("y", 1), vec![], vec![]).is_err());
    assert!(
        Table::new(
            names("x", 9),
            names("y", 1),
            (0..9).map(|_| axis()).collect(),
            vec![0.0; 512]
        )
        .is_err()
    );
}

fn sample() -> Table {
    bilinear_table(
        Axis::uniform(-3.0, 3.0, 5).unwrap(),
        Axis::new(vec![-1.0, 0.0, 0.5, 2.0]).unwrap(),
    )
}

#[test]
fn save_and_load_round_trip_bit_for_bit_including_the_uniform_flag() {
    let s = sample();
    let mut values = s.values().to_vec();
    values[3] = f64::NAN;
    let t = Table::new(
        s.input_names().to_vec(),
        s.output_names().to_vec(),
        s.axes().to_vec(),
        values,
    )
    .unwrap();
    let bytes = t.to_bytes();
    assert_eq!(bytes.len(), t.byte_len());
    assert_eq!(&bytes[..4], &MAGIC);
    let back = Table::from_bytes(&bytes).unwrap();
    assert_eq!(back.to_bytes(), bytes);
    assert_eq!(back.input_names(), t.input_names());
    assert_eq!(back.output_names(), t.output_names());
    assert!(back.axes()[0].is_uniform() && !back.axes()[1].is_uniform());
    let mut a = [0.0; 2];
    let mut b = [0.0; 2];
    for x in [[0.3, 1.9], [-2.2, -0.4]] {
        t.evaluate(&x, &mut a);
        back.evaluate(&x, &mut b);
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
    }
}

fn format_error(bytes: &[u8]) -> (usize, String) {
    match Table::from_bytes(bytes) {
        Err(TableError::Format { offset, message }) => (offset, message),
        other => panic!("expected a format error, got {other:?}"),
    }
}

#[test]
fn bad_bytes_are_clear_errors_with_offsets() {
    let good = sample().to_bytes();
    assert_eq!(format_error(b"FCL").0, 0);
    let mut wrong = good.clone();
    wrong[0] = b'X';
    assert!(format_error(&wrong).1.contains("magic"));
    let mut version = good.clone();
    version[4..8].copy_from_slice(&(VERSION + 1).to_le_bytes());
    assert_eq!(
        format_error(&version),
        (4, "unsupported version 2 (this runtime reads 1)".into())
    );
    let mut inputs = good.clone();
    inputs[8..12].copy_from_slice(&0u32.to_le_bytes());
    assert_eq!(format_error(&inputs).0, 8);
    let (offset, message) = format_error(&good[..good.len() - 3]);
    assert!(
        message.contains("fill the rest of the file"),
        "{offset}: {message}"
    );
    let mut trailing = good.clone();
    trailing.push(0);
    let (offset, message) = format_error(&trailing);
    let remain = format!("{} bytes remain", trailing.len() - offset);
    assert!(message.contains(&remain), "{message}");
    let mut count = good.clone();
    // First axis: name "x0" (4 + 2 bytes) at 16, then its count at 22.
    count[22..26].copy_from_slice(&u32::MAX.to_le_bytes());
    assert_eq!(format_error(&count).0, 22);
    let mut order = good.clone();
    order[26..34].copy_from_slice(&10.0f64.to_le_bytes());
    let (offset, message) = format_error(&order);
    assert_eq!(offset, 22);
    assert!(message.contains("increase strictly"), "{message}");
    let mut name = good.clone();
    name[20] = 0xFF;
    assert!(format_error(&name).1.contains("not UTF-8"));
}

#[test]
fn loading_never_panics_on_truncations_or_single_byte_corruptions() {
    let good = sample().to_bytes();
    for len in 0..good.len() {
        assert!(
            Table::from_bytes(&good[..len]).is_err(),
            "prefix of {len} bytes"
        );
    }
    for at in 0..good.len() {
        for v in [0x00, 0x7F, 0xFF] {
            let mut b = good.clone();
            b[at] = v;
            let _ = Table::from_bytes(&b);
        }
    }
}

#[test]
fn the_table_is_an_evaluator_and_its_clone_is_independent() {
    let t = sample();
    let mut e: Box<dyn Evaluator> = Box::new(t.clone());
    assert_eq!((e.n_inputs(), e.n_outputs()), (2, 2));
    let mut c = e.boxed_clone();
    let mut a = [0.0; 2];
    let mut b = [0.0; 2];
    e.evaluate(&[0.1, 0.2], &mut a);
    c.evaluate(&[0.1, 0.2], &mut b);
    assert_eq!(a, b);
}

#[test]
fn a_batch_gives_the_bits_of_one_call_per_point_on_every_path() {
    let wavy = |x: &[f64], out: &mut [f64]| {
        for (o, v) in out.iter_mut().enumerate() {
            *v = (x.iter().sum::<f64>() * (o + 1) as f64).sin();
        }
    };
    let tables = [
        // The uniform two-input fast path, with three outputs (the paper's gains) and one.
        Table::from_fn(
            names("x", 2),
            names("y", 3),
            vec![Axis::uniform(-3.0, 3.0, 9).unwrap(); 2],
            wavy,
        )
        .unwrap(),
        Table::from_fn(
            names("x", 2),
            names("y", 1),
            vec![Axis::uniform(-3.0, 3.0, 5).unwrap(); 2],
            wavy,
        )
        .unwrap(),
        // Two non-uniform inputs, and three inputs.
        Table::from_fn(
            names("x", 2),
            names("y", 2),
            vec![Axis::new(vec![-3.0, -1.0, 0.5, 3.0]).unwrap(); 2],
            wavy,
        )
        .unwrap(),
        Table::from_fn(
            names("x", 3),
            names("y", 2),
            vec![Axis::uniform(-3.0, 3.0, 4).unwrap(); 3],
            wavy,
        )
        .unwrap(),
    ];
    let values = [
        -2.9,
        0.37,
        3.0,
        -3.0,
        7.5,
        -1e300,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        1.25,
        -0.001,
        2.2,
    ];
    for table in tables {
        let (n, m) = (table.axes().len(), table.output_names().len());
        let inputs: Vec<f64> = (0..4 * n)
            .map(|k| values[(5 * k + 3) % values.len()])
            .collect();
        let mut want = vec![0.0; 4 * m];
        for (x, y) in inputs.chunks(n).zip(want.chunks_mut(m)) {
            table.evaluate(x, y);
        }
        let mut got = vec![0.0; 4 * m];
        let mut boxed: Box<dyn Evaluator> = Box::new(table.clone());
        assert!(boxed.is_stateless());
        boxed.evaluate_batch(&inputs, &mut got);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&got), bits(&want), "{n} inputs, {m} outputs");
    }
}

/// An evaluator that counts its calls: the trait's default batch must call it per point, in
/// order.
struct Counter(f64);

impl Evaluator for Counter {
    fn n_inputs(&self) -> usize {
        2
    }
    fn n_outputs(&self) -> usize {
        1
    }
    fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        self.0 += 1.0;
        outputs[0] = inputs[0] - inputs[1] + 10.0 * self.0;
    }
    fn boxed_clone(&self) -> Box<dyn Evaluator> {
        Box::new(Counter(self.0))
    }
}

#[test]
fn the_default_batch_calls_evaluate_point_by_point_and_stateful_maps_say_so() {
    let mut counter = Counter(0.0);
    assert!(!counter.is_stateless());
    let mut out = [0.0; 3];
    counter.evaluate_batch(&[1.0, 2.0, 5.0, 1.0, 0.0, 0.5], &mut out);
    assert_eq!(out, [9.0, 24.0, 29.5]);
}

#[test]
fn a_nan_node_spoils_only_the_cells_around_it_for_its_output() {
    for axes in [
        vec![
            Axis::uniform(0.0, 4.0, 5).unwrap(),
            Axis::uniform(0.0, 4.0, 5).unwrap(),
        ],
        vec![
            Axis::uniform(0.0, 4.0, 5).unwrap(),
            Axis::uniform(0.0, 4.0, 5).unwrap(),
            Axis::uniform(0.0, 1.0, 2).unwrap(),
        ],
    ] {
        let n = axes.len();
        // Output 0 is NaN at node (2, 2, …); output 1 is 1 everywhere.
        let t = Table::from_fn(names("x", n), names("y", 2), axes, |x, out| {
            out[0] = if x[0] == 2.0 && x[1] == 2.0 {
                f64::NAN
            } else {
                x[0]
            };
            out[1] = 1.0;
        })
        .unwrap();
        let mut out = [0.0; 2];
        let at = |a: f64, b: f64| -> Vec<f64> { [a, b, 0.5][..n].to_vec() };
        for (x, spoiled) in [
            (at(1.5, 2.5), true),
            (at(2.0, 3.0), false),
            (at(2.5, 2.0), true),
            (at(0.5, 0.5), false),
            (at(3.5, 0.2), false),
        ] {
            t.evaluate(&x, &mut out);
            assert_eq!(out[0].is_nan(), spoiled, "{x:?}: {out:?}");
            assert!((out[1] - 1.0).abs() < 1e-15, "{x:?}: {out:?}");
        }
        t.evaluate(&at(f64::NAN, 1.0), &mut out);
        assert!(out.iter().all(|v| v.is_nan()), "{n} inputs: {out:?}");
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(512))]

    /// Whatever the bytes, loading returns a table or an error; a good file with bytes
    /// overwritten at random places never panics either, and if it still loads, it saves
    /// back to the same bytes.
    #[test]
    fn loading_arbitrary_bytes_never_panics(
        bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..256),
        edits in proptest::collection::vec((0usize..1000, proptest::prelude::any::<u8>()), 1..8),
    ) {
        let _ = Table::from_bytes(&bytes);
        let mut good = sample().to_bytes();
        for (at, v) in edits {
            let len = good.len();
            good[at % len] = v;
        }
        if let Ok(t) = Table::from_bytes(&good) {
            proptest::prop_assert_eq!(t.to_bytes(), good);
        }
    }
}

#[test]
fn padded_nodes_interpolate_to_the_bits_of_the_per_output_formula() {
    let wavy = |x: &[f64], out: &mut [f64]| {
        for (o, v) in out.iter_mut().enumerate() {
            *v = (x[0] * (o + 1) as f64).sin() + (x[1] - 0.3 * o as f64).cos();
        }
    };
    for m in 1..=4 {
        let table = Table::from_fn(
            names("x", 2),
            names("y", m),
            vec![Axis::uniform(-3.0, 3.0, 17).unwrap(); 2],
            wavy,
        )
        .unwrap();
        let g = table
            .uniform_2
            .expect("two uniform axes take the fast path");
        for k in 0..500 {
            let x = [
                -3.2 + 6.4 * ((k * 37 % 500) as f64 / 499.0),
                -3.2 + 6.4 * ((k * 91 % 500) as f64 / 499.0),
            ];
            let mut got = vec![0.0; m];
            table.evaluate(&x, &mut got);
            let (i, t, j, u) = g.locate(x[0], x[1]);
            let mut want = vec![0.0; m];
            table.bilinear_any(m, i, t, j, u, &mut want);
            let bits = |v: &[f64]| v.iter().map(|y| y.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&got), bits(&want), "{m} outputs at {x:?}");
        }
    }
}
