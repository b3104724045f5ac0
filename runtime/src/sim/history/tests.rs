use super::*;

fn sample(k: usize) -> Sample {
    let x = (k % 7) as f64 - 3.0;
    Sample {
        body_accel: [x, 2.0 * x, -x],
        force: [x; 4],
        ..Sample::default()
    }
}

#[test]
fn a_ten_million_step_run_stores_only_its_window() {
    // 5000 s at 0.5 ms, a 10 s window of every tenth sample, 20 batches: what `fcl
    // reproduce` asks for, over a run 25 times its usual length.
    let (n, dt) = (10_000_000, 0.5e-3);
    let plan = HistoryPlan {
        every: 10,
        start: 5.0,
        end: 15.0,
        batches: 20,
    };
    let bound = plan.samples_for(n, dt);
    assert_eq!(bound, 2002, "10 s at 5 ms, plus rounding");
    assert_eq!(plan.problem(n, dt), None);
    let mut recorder = Recorder::new(plan, n, dt, 5.0);
    for k in 0..n {
        recorder.push(k as f64 * dt, &sample(k), [0.0; 4]);
    }
    let h = recorder.finish();
    assert!((2000..=bound).contains(&h.time.len()), "{}", h.time.len());
    assert!(h.time.iter().all(|t| (5.0..=15.0).contains(t)));
    // The stated bound, in bytes: the window's samples and the batch sums; 1e7 steps of a
    // whole-run history at this spacing would be 128 MB.
    let stated = bound * SAMPLE_BYTES + 20 * 3 * 8;
    assert!(
        h.storage_bytes() <= stated,
        "{} > {stated}",
        h.storage_bytes()
    );
    assert!(h.storage_bytes() < 300_000);
    assert_eq!(h.batch_mean_squares.len(), 20);
}

#[test]
fn the_window_bound_does_not_grow_with_the_run() {
    let plan = HistoryPlan {
        every: 10,
        start: 5.0,
        end: 15.0,
        batches: 20,
    };
    let short = plan.samples_for(400_000, 0.5e-3);
    assert_eq!(plan.samples_for(2_000_000_000_000, 0.5e-3), short);
    assert_eq!(plan.problem(2_000_000_000_000, 0.5e-3), None);
    // A 10 s run ends inside the window: 5 s of it, 1000 samples plus rounding.
    assert_eq!(plan.samples_for(20_000, 0.5e-3), 1002);
    // One that ends before the window starts stores nothing.
    assert_eq!(plan.samples_for(8_000, 0.5e-3), 0);
}

#[test]
fn a_whole_run_history_of_a_long_run_is_refused_before_it_starts() {
    let plan = HistoryPlan::whole_run(10);
    let dt = 0.5e-3;
    assert_eq!(plan.samples_for(40_000, dt), 4000);
    assert_eq!(plan.problem(40_000, dt), None);
    let message = plan.problem(10_000_000_000, dt).expect("too long");
    assert!(message.contains("1000000000 samples"), "{message}");
    assert!(
        message.contains(&MAX_HISTORY_SAMPLES.to_string()),
        "{message}"
    );
    assert!(HistoryPlan::whole_run(0).problem(10, dt).is_some());
    let backwards = HistoryPlan {
        start: 2.0,
        end: 1.0,
        ..plan
    };
    assert!(backwards.problem(10, dt).is_some());
}

#[test]
fn streamed_batch_means_equal_those_of_the_stored_history() {
    // A short run stored whole: the batch means computed as it ran equal the ones
    // computed afterwards from the stored samples (as `fcl reproduce` used to).
    let (n, dt, discard, every, batches) = (10_007, 1e-3, 0.9995, 3, 7);
    let plan = HistoryPlan {
        batches,
        ..HistoryPlan::whole_run(every)
    };
    let mut recorder = Recorder::new(plan, n, dt, discard);
    for k in 0..n {
        recorder.push(k as f64 * dt, &sample(k * k + 1), [0.0; 4]);
    }
    let h = recorder.finish();
    let first = h.time.iter().position(|t| *t >= discard).unwrap();
    let after = &h.body_accel[first..];
    let per = after.len() / batches;
    let expected: Vec<[f64; 3]> = after
        .chunks_exact(per)
        .take(batches)
        .map(|c| std::array::from_fn(|j| c.iter().map(|a| a[j] * a[j]).sum::<f64>() / per as f64))
        .collect();
    assert_eq!(h.batch_mean_squares, expected);
}

#[test]
fn too_few_samples_give_no_batch_means() {
    let plan = HistoryPlan {
        batches: 20,
        ..HistoryPlan::whole_run(1)
    };
    let mut recorder = Recorder::new(plan, 39, 1e-3, 0.0);
    for k in 0..39 {
        recorder.push(k as f64 * 1e-3, &sample(k), [0.0; 4]);
    }
    assert!(recorder.finish().batch_mean_squares.is_empty());
}

#[test]
fn counting_after_the_transient_matches_a_count_by_hand() {
    for (every, n, dt, discard) in [
        (10, 12_345, 0.5e-3, 5.0),
        (3, 1000, 0.1, 0.3),
        (1, 10, 1e-3, 0.0),
        (7, 100, 1e-3, 1.0),
        (4, 0, 1e-3, 0.0),
    ] {
        let by_hand = (0..n)
            .step_by(every)
            .filter(|k| *k as f64 * dt >= discard)
            .count();
        assert_eq!(
            counted_after(every, n, dt, discard),
            by_hand,
            "{every} {n} {dt} {discard}"
        );
    }
}
