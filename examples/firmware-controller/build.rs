//! Compiles models/paper-fuzzy-pid.fcl to Rust at build time, once per strategy and
//! number type the crate uses, into `OUT_DIR`; and models/paper-fuzzy-pid-exact.fcl (the
//! same controller with the analytic centroid) in `f64`. The two `f64` exact modules are
//! also written with the per-cell plan (`fcl compile --cell-plan`), `*_cells.rs`, and
//! unrolled (`fcl compile --unroll`), `*_unrolled.rs`.

use std::path::PathBuf;

use fcl_codegen::rust::{NumberType, RustOptions, Strategy, generate};
use fcl_codegen::table::{GridSize, TableOptions};
use fcl_compiler::lower::compile_source;

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let model = manifest.join("../../models/paper-fuzzy-pid.fcl");
    println!("cargo::rerun-if-changed={}", model.display());
    let source = std::fs::read_to_string(&model).expect("models/paper-fuzzy-pid.fcl");
    let system = compile_source("paper-fuzzy-pid.fcl", &source)
        .unwrap_or_else(|d| panic!("paper-fuzzy-pid.fcl does not compile: {d:?}"))
        .systems
        .remove(0);
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("set by cargo"));
    for (file, strategy, number, cell_plan) in [
        ("exact_f64.rs", Strategy::Exact, NumberType::F64, false),
        ("exact_f64_cells.rs", Strategy::Exact, NumberType::F64, true),
        (
            "exact_f64_unrolled.rs",
            Strategy::Exact,
            NumberType::F64,
            true,
        ),
        (
            "exact_q16_16.rs",
            Strategy::Exact,
            NumberType::Q16_16,
            false,
        ),
        (
            "table65_f64.rs",
            Strategy::Table(TableOptions {
                size: GridSize::Points(vec![65]),
                ..TableOptions::default()
            }),
            NumberType::F64,
            false,
        ),
    ] {
        let mut options = RustOptions::new(strategy, number, "models/paper-fuzzy-pid.fcl", &source);
        options.cell_plan = cell_plan;
        options.unroll = file.ends_with("_unrolled.rs");
        let generated =
            generate(&system, &options).unwrap_or_else(|e| panic!("cannot generate {file}: {e}"));
        std::fs::write(out.join(file), generated.code).expect("write OUT_DIR");
    }
    // The same controller with the analytic centroid (COG_EXACT), generated in f64.
    let exact_model = manifest.join("../../models/paper-fuzzy-pid-exact.fcl");
    println!("cargo::rerun-if-changed={}", exact_model.display());
    let source = std::fs::read_to_string(&exact_model).expect("models/paper-fuzzy-pid-exact.fcl");
    let system = compile_source("paper-fuzzy-pid-exact.fcl", &source)
        .unwrap_or_else(|d| panic!("paper-fuzzy-pid-exact.fcl does not compile: {d:?}"))
        .systems
        .remove(0);
    for (file, cell_plan) in [
        ("cog_exact_f64.rs", false),
        ("cog_exact_f64_cells.rs", true),
        ("cog_exact_f64_unrolled.rs", true),
    ] {
        let mut options = RustOptions::new(
            Strategy::Exact,
            NumberType::F64,
            "models/paper-fuzzy-pid-exact.fcl",
            &source,
        );
        options.cell_plan = cell_plan;
        options.unroll = file.ends_with("_unrolled.rs");
        let generated =
            generate(&system, &options).unwrap_or_else(|e| panic!("cannot generate {file}: {e}"));
        std::fs::write(out.join(file), generated.code).expect("write OUT_DIR");
    }
}
