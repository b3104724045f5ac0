//! The lane-wise sums and the sums by runs against the sequential sums, on seeded random
//! outputs: partitions of
//! triangles and trapezoids (with heights, vertical edges, breakpoints and peaks exactly
//! on samples), free triangles that overlap anyhow, and Gaussians; resolutions 2 to 1000;
//! degrees that tie with a sample exactly, fuzzylite's threshold and 1.

use rand::{Rng, RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

use super::super::super::engine::SampleTable;
use super::super::super::system::OutputVariable;
use super::super::super::{Defuzzifier, NamedTerm, SAMPLED_SUMS_BOUND, SNorm, Term, op};
use super::SampledTerms;
use super::runs::{RunSums, Sums};

/// How an output's terms are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Family {
    Partition,
    FreeTriangles,
    Gaussians,
}

/// A point of `[min, max]`: a sample position exactly half of the time.
fn point(rng: &mut impl Rng, min: f64, max: f64, resolution: usize) -> f64 {
    let dx = (max - min) / resolution as f64;
    if rng.random::<bool>() {
        min + (rng.random_range(0..resolution) as f64 + 0.5) * dx
    } else {
        min + (max - min) * rng.random::<f64>()
    }
}

/// A partition: sorted points `q`, term `k` the trapezoid `q[2k-1], q[2k], q[2k+1],
/// q[2k+2]` (a triangle when the middle two are equal), shoulders at the ends.
fn partition(rng: &mut impl Rng, min: f64, max: f64, resolution: usize) -> Vec<Term> {
    let n = rng.random_range(2..=9);
    let mut q: Vec<f64> = (0..2 * n)
        .map(|_| point(rng, min, max, resolution))
        .collect();
    q.sort_by(f64::total_cmp);
    for k in 0..n {
        if rng.random_range(0..3) == 0 {
            q[2 * k + 1] = q[2 * k];
        }
    }
    let at = |i: isize| -> f64 {
        if i < 0 {
            min - 1.0
        } else if i as usize >= q.len() {
            max + 1.0
        } else {
            q[i as usize]
        }
    };
    (0..n as isize)
        .map(|k| Term::Trapezoid {
            a: at(2 * k - 1),
            b: at(2 * k),
            c: at(2 * k + 1),
            d: at(2 * k + 2),
        })
        .collect()
}

fn terms(rng: &mut impl Rng, family: Family, min: f64, max: f64, res: usize) -> Vec<NamedTerm> {
    let shapes = match family {
        Family::Partition => partition(rng, min, max, res),
        Family::FreeTriangles => (0..rng.random_range(1..=6))
            .map(|_| {
                let mut p = [0.0; 3].map(|_| point(rng, min, max, res));
                p.sort_by(f64::total_cmp);
                Term::Triangle {
                    a: p[0],
                    b: p[1],
                    c: p[2],
                }
            })
            .collect(),
        Family::Gaussians => (0..rng.random_range(1..=5))
            .map(|_| Term::Gaussian {
                mean: point(rng, min, max, res),
                std_dev: (max - min) * (0.01 + 0.2 * rng.random::<f64>()),
            })
            .collect(),
    };
    shapes
        .into_iter()
        .map(|term| NamedTerm {
            name: "t".into(),
            term,
            height: if rng.random_range(0..4) == 0 {
                0.25 + 0.75 * rng.random::<f64>()
            } else {
                1.0
            },
            variable_parameters: Vec::new(),
        })
        .collect()
}

/// A fired degree of term `t`: uniform, exactly one of its samples, fuzzylite's threshold
/// or 1.
fn degree(rng: &mut impl Rng, table: &SampleTable, t: usize, res: usize) -> f64 {
    let (s, e) = table.nonzero[t];
    match rng.random_range(0..5) {
        0 if s < e => table.values[t * res + rng.random_range(s..e)].max(op::MACHEPS),
        1 => op::MACHEPS,
        2 => 1.0,
        _ => op::MACHEPS + (1.0 - op::MACHEPS) * rng.random::<f64>(),
    }
}

/// The general path's sums of the fired terms, in sample order: each sample
/// `max_t min(row_t[i], w_t)` in its branch-free forms, at `min + (i + 0.5) dx`.
fn sequential(out: &OutputVariable, table: &SampleTable, degrees: &[f64], fired: u64) -> f64 {
    let Defuzzifier::Centroid { resolution } = out.defuzzifier else {
        unreachable!("a COG output")
    };
    let dx = (out.max - out.min) / resolution as f64;
    let (mut moment, mut area) = (0.0, 0.0);
    for i in 0..resolution {
        let mut y = 0.0;
        for (t, &w) in degrees.iter().enumerate() {
            if fired >> t & 1 == 1 {
                let m = table.values[t * resolution + i];
                let v = if m < w { m } else { w };
                y = if y > v { y } else { v };
            }
        }
        moment += y * (out.min + (i as f64 + 0.5) * dx);
        area += y;
    }
    moment / area
}

/// How far `fast` lies from `sequential`, relative to the output's scale (0 when both are
/// NaN, infinite when only one is).
fn deviation(fast: Sums, sequential: f64, (min, max): (f64, f64)) -> f64 {
    let centroid = fast.centroid();
    match (centroid.is_nan(), sequential.is_nan()) {
        (true, true) => 0.0,
        (false, false) => (centroid - sequential).abs() / min.abs().max(max.abs()),
        _ => f64::INFINITY,
    }
}

#[test]
fn lane_and_run_sums_agree_with_the_sequential_sums_within_the_bound() {
    let mut rng = Pcg64Mcg::seed_from_u64(0x5a3f_1e5d);
    let (mut by_runs, mut partitions, mut partitions_by_runs, mut worst) = (0, 0, 0, 0.0f64);
    for case in 0..6000 {
        let family = [Family::Partition, Family::FreeTriangles, Family::Gaussians][case % 3];
        let resolution = if case % 4 == 0 {
            [2, 3, 7, 100, 1000][rng.random_range(0..5)]
        } else {
            rng.random_range(2..=1000)
        };
        let min = -5.0 + 10.0 * rng.random::<f64>();
        let max = min + 0.1 + 10.0 * rng.random::<f64>();
        let out = OutputVariable {
            name: "y".into(),
            min,
            max,
            enabled: true,
            lock_range: false,
            terms: terms(&mut rng, family, min, max, resolution),
            aggregation: Some(SNorm::Maximum),
            defuzzifier: Defuzzifier::Centroid { resolution },
            default: f64::NAN,
            lock_previous: false,
        };
        let table = SampleTable::build(&out).expect("a static output has a table");
        let plan = SampledTerms::build(&out, Some(&table)).expect("a COG output");
        // The runs at every resolution, not only above the lanes' limit.
        let dx = (max - min) / resolution as f64;
        let xs: Vec<f64> = (0..resolution)
            .map(|i| min + (i as f64 + 0.5) * dx)
            .collect();
        let runs = RunSums::build(&table.values, &table.nonzero, &xs, (min, dx));
        let n = out.terms.len();
        for _ in 0..20 {
            let fired = rng.random::<u64>() & (u64::MAX >> (64 - n));
            if fired == 0 {
                continue;
            }
            let mut degrees = vec![0.0; n];
            for (t, d) in degrees.iter_mut().enumerate() {
                if fired >> t & 1 == 1 {
                    *d = degree(&mut rng, &table, t, resolution);
                }
            }
            let sequential = sequential(&out, &table, &degrees, fired);
            let context = format!(
                "case {case} ({family:?}, resolution {resolution}, fired {fired:b}): \
                 sequential {sequential}"
            );
            let mut plan_degrees = degrees.clone();
            let lanes = plan.lanes.sums(&mut plan_degrees, fired);
            assert!(plan_degrees.iter().all(|&d| d == 0.0), "degrees reset");
            let mut plan_degrees = degrees.clone();
            let chosen = plan.sums(&mut plan_degrees, fired);
            assert!(plan_degrees.iter().all(|&d| d == 0.0), "degrees reset");
            let fast = runs
                .as_ref()
                .and_then(|r| r.sums(plan.lanes.rows(), &mut degrees, fired));
            if family == Family::Partition {
                partitions += 1;
                partitions_by_runs += usize::from(fast.is_some());
            }
            for (way, sums) in [
                ("lanes", Some(lanes)),
                ("plan", Some(chosen)),
                ("runs", fast),
            ] {
                let Some(sums) = sums else { continue };
                let error = deviation(sums, sequential, (min, max));
                worst = worst.max(error);
                assert!(
                    error <= SAMPLED_SUMS_BOUND,
                    "{context}, {way} {}: {error:e} of the scale",
                    sums.centroid()
                );
            }
            if fast.is_some() {
                by_runs += 1;
                assert!(degrees.iter().all(|&d| d == 0.0), "degrees reset");
            }
        }
    }
    eprintln!(
        "sums by runs: {by_runs} fired sets ({partitions_by_runs} of {partitions} on \
         partitions); worst deviation of either way {worst:e} of the scale"
    );
    // A partition's terms overlap only as neighbours, unless its random points coincide
    // (three terms then meet at one sample, which the runs leave to the sequential sums).
    assert!(
        partitions_by_runs * 10 >= partitions * 9,
        "{partitions_by_runs} of {partitions} partitions by runs"
    );
    assert!(
        by_runs > partitions_by_runs,
        "free triangles also take the runs at times"
    );
}
