//! `fcl compile`: a fuzzy system to a lookup table (`.fclt` + CSV), a `no_std` Rust
//! module or a C99 header and source, with the error bound measured against the exact engine.

use std::path::PathBuf;
use std::process::ExitCode;

use fcl_codegen::c;
use fcl_codegen::rust::{self, NumberType, RustOptions, Strategy};
use fcl_codegen::table::{self, GridKind, GridSize, TableOptions, artifact};

use crate::common::compat::CompatArg;
use crate::common::output::Outputs;
use crate::common::stderr::{Failure, Stderr};
use crate::common::system::load_system;

/// What `fcl compile` says on stderr.
const STDERR: Stderr = Stderr::of("compile");

/// Arguments of `fcl compile`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl compile models/paper-fuzzy-pid.fcl --target rust -o gains.rs
  fcl compile models/paper-fuzzy-pid.fcl --target rust --float q15 -o gains_q15.rs
  fcl compile models/paper-fuzzy-pid-exact.fcl --target rust -o gains_exact.rs
  fcl compile models/paper-fuzzy-pid.fcl --target rust --strategy table --grid 65 -o lut.rs
  fcl compile models/paper-fuzzy-pid.fcl --target rust --strategy table --float q15 -o lut_q15.rs
  fcl compile models/paper-fuzzy-pid.fcl --target c --float f32 -o gen/
  fcl compile models/paper-fuzzy-pid-exact.fcl --target c --cell-plan -o gen/
  fcl compile models/paper-fuzzy-pid-exact.fcl --target rust --unroll -o gains_fast.rs
  fcl compile models/paper-fuzzy-pid.fcl --target table --grid 33 -o gains.fclt
  fcl compile models/paper-fuzzy-pid.fcl --target table --max-error 1e-3 -o gains.fclt
  fcl compile models/paper-fuzzy-pid.fcl --target table --grid-kind breakpoints --grid 17 -o bp.fclt

--target table writes OUT (the .fclt table) and OUT with the extension .csv (a header
line, then the nodes); inputs outside the table's box saturate. --target rust writes
one self-contained no_std module (OUT, given the extension .rs): `INPUTS`, `OUTPUTS`,
the ranges and `evaluate(&[Num; N]) -> [Num; M]`. --target c writes OUT/<block>.h and
OUT/<block>.c (C99, <stdint.h>, <math.h> for floats only): `<block>_evaluate(input,
output)` with the same plan and bound as the Rust module. All print the measured error bound,
which is also in the file's header; the random check points are seeded (--seed).
Outputs with METHOD : COG_EXACT get the analytic centroid (in q15 and q16.16 for fuzzy
partitions under the minimum, with a range analysis that bounds its sums; others refused).
A q15 (or other fixed-point) table is generated code: --target rust --strategy table.")]
pub struct Args {
    /// The model: .fcl, .fll (fuzzylite) or .fis (MATLAB).
    file: PathBuf,
    /// What to generate.
    #[arg(long, value_enum)]
    target: Target,
    /// Table grid: points per input, one count for all or one per input (`33` or `33,17`).
    #[arg(
        long,
        value_name = "N[,M...]",
        value_delimiter = ',',
        conflicts_with = "max_error"
    )]
    grid: Vec<usize>,
    /// Table: the smallest grid whose measured error is at most E (the smallest that
    /// passes among the counts tried; the error need not fall as the grid grows).
    #[arg(long, value_name = "E")]
    max_error: Option<f64>,
    /// Table: where the grid's nodes go. `breakpoints` puts nodes on every corner of the
    /// input's terms (the kinks that cause most of the error) and splits each interval
    /// evenly, so an axis has at least the --grid count.
    #[arg(long, value_enum, value_name = "KIND", default_value = "uniform")]
    grid_kind: GridKindArg,
    /// Rust and C: how the module computes (exact: specialised inference; table: a grid).
    #[arg(long, value_enum, default_value = "exact")]
    strategy: StrategyArg,
    /// Rust and C: the number type (f32, f64, q15, q16.16).
    #[arg(long = "float", value_name = "TYPE", default_value = "f64", value_parser = parse_number)]
    number: NumberType,
    /// Rust and C, exact strategy, f32/f64: emit the per-cell plan (find each input's cell,
    /// evaluate only the rules that can fire there). Faster, same numbers, but its tables
    /// cost flash (the header's memory line states how much); ignored when the system does
    /// not qualify (docs/backends.md).
    #[arg(long)]
    cell_plan: bool,
    /// Rust and C, exact strategy, f32/f64: the per-cell plan unrolled, straight-line code
    /// for each pair of wide input cells and no firing tables (the cells around the terms'
    /// vertices take the general path). Fastest, same numbers; its cost is code, about
    /// 210 kB for the paper's system (the header states the pairs, firings and slot sums);
    /// refused above a size limit, ignored when the system does not qualify
    /// (docs/backends.md).
    #[arg(long)]
    unroll: bool,
    /// Which FUNCTION_BLOCK when the file has several (default: the first).
    #[arg(long, value_name = "NAME")]
    block: Option<String>,
    /// Seed of the random check points.
    #[arg(long, default_value_t = 2018)]
    seed: u64,
    /// Where to write.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    output: PathBuf,
    #[command(flatten)]
    compat: CompatArg,
}

/// What `fcl compile` generates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Target {
    /// A lookup table: `.fclt` and CSV.
    Table,
    /// A `no_std` Rust module.
    Rust,
    /// A C99 header and source (`OUT/<block>.h`, `OUT/<block>.c`).
    C,
}

/// Where a table's nodes go.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum GridKindArg {
    /// Evenly spaced from each input's min to its max.
    Uniform,
    /// On the corners of the input's piecewise-linear terms, intervals split evenly.
    Breakpoints,
}

/// How a generated Rust module computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum StrategyArg {
    /// Specialised inference: rules unrolled, only terms that can fire visited.
    Exact,
    /// The table target's grid as const arrays, interpolated (sized by --grid/--max-error).
    Table,
}

fn parse_number(s: &str) -> Result<NumberType, fcl_codegen::rust::UnknownNumberType> {
    s.parse()
}

/// Runs `fcl compile`.
pub fn run(args: Args) -> ExitCode {
    match compile(&args) {
        Ok(report) => {
            print!("{report}");
            ExitCode::SUCCESS
        }
        Err(failure) => STDERR.fail(&failure),
    }
}

/// The table grid that --grid / --max-error / --seed ask for (33 points per input by
/// default).
fn table_options(args: &Args) -> TableOptions {
    let size = match (args.max_error, args.grid.is_empty()) {
        (Some(e), _) => GridSize::MaxError(e),
        (None, false) => GridSize::Points(args.grid.clone()),
        (None, true) => TableOptions::default().size,
    };
    let kind = match args.grid_kind {
        GridKindArg::Uniform => GridKind::Uniform,
        GridKindArg::Breakpoints => GridKind::Breakpoints,
    };
    TableOptions {
        kind,
        size,
        seed: args.seed,
        ..TableOptions::default()
    }
}

/// Where a table's measured error is largest, for the report: `worst error 1.6e-1 in
/// `dKd` at e = 3, ec = -3`.
fn worst_point(system: &fcl_runtime::fuzzy::FuzzySystem, bound: &table::ErrorBound) -> String {
    let at: Vec<String> = system
        .inputs
        .iter()
        .zip(&bound.worst_input)
        .map(|(v, x)| format!("{} = {x}", v.name))
        .collect();
    let output = system
        .outputs
        .get(bound.worst_output)
        .map_or("?", |v| v.name.as_str());
    format!(
        "worst error {:e} in `{output}` at {}",
        bound.max_abs,
        at.join(", ")
    )
}

/// Does the work and returns the report for stdout.
fn compile(args: &Args) -> Result<String, Failure> {
    let (source, system) = load_system(&args.file, args.compat, args.block.as_deref(), STDERR)?;
    let mut outputs = Outputs::reading(&[&args.file]);
    let name = args.file.display().to_string();
    match args.target {
        Target::Rust | Target::C => {
            let strategy = match args.strategy {
                StrategyArg::Exact
                    if !args.grid.is_empty()
                        || args.max_error.is_some()
                        || args.grid_kind != GridKindArg::Uniform =>
                {
                    return Err(Failure::Message(
                        "--grid, --max-error and --grid-kind shape a table; use them with \
                         --strategy table"
                            .to_string(),
                    ));
                }
                StrategyArg::Exact => Strategy::Exact,
                StrategyArg::Table => Strategy::Table(table_options(args)),
            };
            let mut options = RustOptions::new(strategy, args.number, &name, &source);
            options.seed = args.seed;
            options.cell_plan = args.cell_plan;
            options.compat = args.compat.flag().map(str::to_string);
            options.unroll = args.unroll;
            let written = if args.target == Target::C {
                write_c(args, &mut outputs, &name, &system, &options)?
            } else {
                write_rust(args, &mut outputs, &name, &system, &options)?
            };
            let bounds: Vec<String> = system
                .outputs
                .iter()
                .zip(&written.bound)
                .map(|(v, b)| format!("{} <= {b:e}", v.name))
                .collect();
            Ok(format!(
                "wrote {} ({} bytes of const tables)\nmeasured error vs the exact engine on {} points (seed {}): {}\n",
                written.files,
                written.const_bytes,
                written.points,
                args.seed,
                bounds.join(", ")
            ))
        }
        Target::Table => {
            if args.number != NumberType::F64 {
                // The `.fclt` layout holds f64 nodes; a q15 table is generated code.
                return Err(Failure::Message(format!(
                    "--target table writes f64 nodes (the .fclt layout has no other number type); \
                     for a {0} table use `--target rust --strategy table --float {0}`, which \
                     states the error of the quantised table and its interpolation arithmetic",
                    args.number.name()
                )));
            }
            let csv_path = args.output.with_extension("csv");
            if csv_path == args.output {
                return Err(Failure::Message(format!(
                    "{}: the table and its CSV would be the same file; name the table .fclt",
                    args.output.display()
                )));
            }
            let table_out = outputs.plan(&args.output)?;
            let csv_out = outputs.plan(&csv_path)?;
            let options = table_options(args);
            let compiled = table::build(&system, &options).map_err(|e| format!("{name}: {e}"))?;
            let header = artifact::header(&name, &source, &compiled);
            let csv = format!("{header}\n{}", artifact::csv(&compiled.table));
            table_out.write(&artifact::table_bytes(&compiled))?;
            csv_out.write(csv.as_bytes())?;
            Ok(format!(
                "{header}\n{}\nwrote {} and {}\n",
                worst_point(&system, &compiled.bound),
                args.output.display(),
                csv_path.display()
            ))
        }
    }
}

/// What a code backend wrote and measured.
struct Written {
    /// The files, for the report.
    files: String,
    /// Bytes of const tables.
    const_bytes: usize,
    /// Points measured.
    points: usize,
    /// The bound per output.
    bound: Vec<f64>,
}

/// `--target rust`: one module, OUT with the extension `.rs`.
fn write_rust(
    args: &Args,
    outputs: &mut Outputs,
    name: &str,
    system: &fcl_runtime::fuzzy::FuzzySystem,
    options: &RustOptions,
) -> Result<Written, Failure> {
    let generated = rust::generate(system, options)
        .map_err(|e| format!("{name}: cannot generate Rust: {e}"))?;
    let out = if args.output.extension().is_some_and(|e| e == "rs") {
        args.output.clone()
    } else {
        args.output.with_extension("rs")
    };
    outputs.plan(&out)?.write(generated.code.as_bytes())?;
    Ok(Written {
        files: out.display().to_string(),
        const_bytes: generated.footprint.const_bytes,
        points: generated.points,
        bound: generated.bound,
    })
}

/// `--target c`: `OUT/<block>.h` and `OUT/<block>.c`, OUT a directory (created).
fn write_c(
    args: &Args,
    outputs: &mut Outputs,
    name: &str,
    system: &fcl_runtime::fuzzy::FuzzySystem,
    options: &RustOptions,
) -> Result<Written, Failure> {
    let generated =
        c::generate(system, options).map_err(|e| format!("{name}: cannot generate C: {e}"))?;
    let dir = &args.output;
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("cannot create the directory {}: {e}", dir.display()))?;
    let h = dir.join(format!("{}.h", generated.prefix));
    let c = dir.join(format!("{}.c", generated.prefix));
    // Both are planned before either is written, so a refused second file leaves the
    // first as it was.
    let destinations = [outputs.plan(&h)?, outputs.plan(&c)?];
    for (destination, text) in destinations
        .iter()
        .zip([&generated.header, &generated.source])
    {
        destination.write(text.as_bytes())?;
    }
    Ok(Written {
        files: format!("{} and {}", h.display(), c.display()),
        const_bytes: generated.footprint.const_bytes,
        points: generated.points,
        bound: generated.bound,
    })
}
