//! Evaluation does not allocate: a counting allocator watches this thread.

use super::build::*;
use crate::fuzzy::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn evaluation_does_not_allocate() {
    let mut highest = paper_system(Defuzzifier::Centroid { resolution: 100 });
    highest.rule_blocks[0].activation = Activation::Highest {
        n: 3,
        threshold: 0.0,
    };
    for system in [
        paper_system(Defuzzifier::Centroid { resolution: 100 }),
        paper_system(Defuzzifier::ExactCentroid),
        paper_system(Defuzzifier::MeanOfMaximum { resolution: 200 }),
        highest,
    ] {
        let mut engine = Engine::new(system);
        let mut y = [0.0; 3];
        let n = allocations_during(|| {
            for k in 0..2000 {
                let t = k as f64 * 0.618_034;
                let x = [3.3 * (t * 1.3).sin(), 3.3 * (t * 0.7).cos()];
                engine.evaluate(&x, &mut y);
                engine.evaluate_reference(&x, &mut y);
            }
        });
        assert_eq!(n, 0, "allocations during evaluation");
    }
}
