//! Cost of compiling the paper's controller (models/paper-fuzzy-pid.fcl) to a lookup
//! table: parse, check, lower, sample the grid and measure the bound (4× dense grid and
//! 10 000 seeded random points), with the default options (uniform 33×33) and a few
//! others, so that the target (at most 100 ms) is checked on what `fcl compile` runs.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use fcl_codegen::table::{self, GridKind, GridSize, TableOptions};
use fcl_compiler::lower::compile_source;

const PAPER: &str = include_str!("../../../models/paper-fuzzy-pid.fcl");

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("compile paper to table");
    group.sample_size(10);
    let cases = [
        ("uniform 17x17", GridKind::Uniform, 17),
        ("uniform 33x33 (default)", GridKind::Uniform, 33),
        ("breakpoints 37x37 (--grid 33)", GridKind::Breakpoints, 33),
        ("uniform 65x65", GridKind::Uniform, 65),
    ];
    for (name, kind, n) in cases {
        let options = TableOptions {
            kind,
            size: GridSize::Points(vec![n]),
            ..TableOptions::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                let compiled = compile_source("paper-fuzzy-pid.fcl", black_box(PAPER))
                    .expect("the paper's model compiles");
                let t = table::build(&compiled.systems[0], &options).expect("a table");
                black_box(table::artifact::table_bytes(&t))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
