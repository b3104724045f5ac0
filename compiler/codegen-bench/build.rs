//! Builds the forms of the paper's controller that the comparison bench runs beside the
//! engine, all from the files in models/ and through the libraries `fcl compile` and
//! `fcl convert` use:
//!
//! - **Generated C** (`fcl_codegen::c::generate`, as `fcl compile --target c`) of
//!   models/paper-fuzzy-pid.fcl (`COG`, RESOLUTION 100) and
//!   models/paper-fuzzy-pid-exact.fcl (the same controller with `COG_EXACT`; `fcl compile`
//!   has no option to change a defuzzifier, so the variant is that file, not text derived
//!   here), in `double` and `float`, each without and with the per-cell plan, as tables
//!   (`--cell-plan`) and unrolled (`--unroll`). The files are compiled by the `cc` crate at `-O2` under the
//!   backend's documented flags (`-std=c99 -Wall -Wextra -Werror -pedantic -Wconversion
//!   -Wshadow`, docs/backends.md), so a warning fails the build. Each variant's function
//!   block is renamed before generation (`paper_<variant>`) so that the twelve modules'
//!   symbols do not collide in one library; the name is only the identifier prefix.
//!   `OUT_DIR/c_modules.rs` declares them for Rust, with each one's stated bound.
//! - **FLL** of models/paper-fuzzy-pid.fcl (as `fcl convert` writes it: desugared, every
//!   derived setting spelt out, read back before use) in `OUT_DIR/paper-fuzzy-pid.fll`,
//!   and a C++ shim over libfuzzylite 6.0 (`shim/fuzzylite.cpp`) that loads it. When the
//!   library (Debian `libfuzzylite-dev`) is missing, the shim is left out with a cargo
//!   warning and the crate is built without `cfg(fuzzylite)`; under `CI=true` that is an
//!   error.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use fcl_codegen::c;
use fcl_codegen::rust::{NumberType, RustOptions, Strategy};
use fcl_compiler::model::{self, ModelFormat};

/// One generated C module: its model, number type and whether it has the per-cell plan.
struct Variant {
    /// The model file under models/.
    model: &'static str,
    /// The module's name (Rust) and the C prefix after `paper_`.
    name: &'static str,
    number: NumberType,
    cell_plan: bool,
    /// The per-cell plan unrolled (`--unroll`) rather than as tables.
    unroll: bool,
}

const VARIANTS: &[Variant] = &[
    Variant {
        model: "paper-fuzzy-pid-exact.fcl",
        name: "cog_exact_f64",
        number: NumberType::F64,
        cell_plan: false,
        unroll: false,
    },
    Variant {
        model: "paper-fuzzy-pid-exact.fcl",
        name: "cog_exact_f64_cells",
        number: NumberType::F64,
        cell_plan: true,
        unroll: false,
    },
    Variant {
        model: "paper-fuzzy-pid-exact.fcl",
        name: "cog_exact_f32",
        number: NumberType::F32,
        cell_plan: false,
        unroll: false,
    },
    Variant {
        model: "paper-fuzzy-pid-exact.fcl",
        name: "cog_exact_f32_cells",
        number: NumberType::F32,
        cell_plan: true,
        unroll: false,
    },
    Variant {
        model: "paper-fuzzy-pid.fcl",
        name: "cog100_f64",
        number: NumberType::F64,
        cell_plan: false,
        unroll: false,
    },
    Variant {
        model: "paper-fuzzy-pid.fcl",
        name: "cog100_f64_cells",
        number: NumberType::F64,
        cell_plan: true,
        unroll: false,
    },
    Variant {
        model: "paper-fuzzy-pid.fcl",
        name: "cog100_f32",
        number: NumberType::F32,
        cell_plan: false,
        unroll: false,
    },
    Variant {
        model: "paper-fuzzy-pid.fcl",
        name: "cog100_f32_cells",
        number: NumberType::F32,
        cell_plan: true,
        unroll: false,
    },
    Variant {
        model: "paper-fuzzy-pid-exact.fcl",
        name: "cog_exact_f64_unrolled",
        number: NumberType::F64,
        cell_plan: false,
        unroll: true,
    },
    Variant {
        model: "paper-fuzzy-pid-exact.fcl",
        name: "cog_exact_f32_unrolled",
        number: NumberType::F32,
        cell_plan: false,
        unroll: true,
    },
    Variant {
        model: "paper-fuzzy-pid.fcl",
        name: "cog100_f64_unrolled",
        number: NumberType::F64,
        cell_plan: false,
        unroll: true,
    },
    Variant {
        model: "paper-fuzzy-pid.fcl",
        name: "cog100_f32_unrolled",
        number: NumberType::F32,
        cell_plan: false,
        unroll: true,
    },
];

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let models = manifest.join("../../models");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("set by cargo"));
    println!("cargo::rerun-if-env-changed=CI");
    println!("cargo::rustc-check-cfg=cfg(fuzzylite)");
    generate_c(&models, &out);
    write_fll(&models.join("paper-fuzzy-pid.fcl"), &out);
    build_fuzzylite_shim(&manifest.join("shim/fuzzylite.cpp"), &out);
}

/// The model file's text, with cargo told to re-run when it changes.
fn read_model(path: &Path) -> String {
    println!("cargo::rerun-if-changed={}", path.display());
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Generates every [`VARIANTS`] module, compiles them into one static library and writes
/// their Rust declarations to `OUT_DIR/c_modules.rs`.
fn generate_c(models: &Path, out: &Path) {
    let dir = out.join("c");
    std::fs::create_dir_all(&dir).expect("create OUT_DIR/c");
    let mut build = cc::Build::new();
    build.opt_level(2).warnings(false);
    for flag in fcl_codegen::c::WARNING_FLAGS {
        build.flag(flag);
    }
    let mut rust = String::from("// Generated by build.rs: the generated C modules.\n");
    for v in VARIANTS {
        let source = read_model(&models.join(v.model));
        let mut system = fcl_compiler::lower::compile_source(v.model, &source)
            .unwrap_or_else(|d| panic!("{} does not compile: {d:?}", v.model))
            .systems
            .remove(0);
        system.name = format!("paper_{}", v.name);
        let model_name = format!("models/{}", v.model);
        let mut options = RustOptions::new(Strategy::Exact, v.number, &model_name, &source);
        options.cell_plan = v.cell_plan;
        options.unroll = v.unroll;
        let g = c::generate(&system, &options)
            .unwrap_or_else(|e| panic!("cannot generate C for {}: {e}", v.name));
        let c_file = dir.join(format!("{}.c", g.prefix));
        std::fs::write(dir.join(format!("{}.h", g.prefix)), &g.header).expect("write .h");
        std::fs::write(&c_file, &g.source).expect("write .c");
        build.file(&c_file);
        declare(&mut rust, v, &g, system.inputs.len(), system.outputs.len());
    }
    build.include(&dir);
    build.compile("fcl_paper_c");
    std::fs::write(out.join("c_modules.rs"), rust).expect("write c_modules.rs");
}

/// Appends the Rust module that wraps one generated C module's `evaluate`.
fn declare(rust: &mut String, v: &Variant, g: &c::GeneratedC, inputs: usize, outputs: usize) {
    let t = match v.number {
        NumberType::F64 => "f64",
        NumberType::F32 => "f32",
        other => panic!("no float type for {}", other.name()),
    };
    let centroid = if v.model.contains("exact") {
        "exact centroid (`COG_EXACT`)"
    } else {
        "Centroid 100 (`COG`)"
    };
    let plan = if v.unroll {
        ", with the per-cell plan unrolled (`--unroll`)"
    } else if v.cell_plan {
        ", with the per-cell plan (`--cell-plan`)"
    } else {
        ""
    };
    let bound: Vec<String> = g.bound.iter().map(|b| format!("{b:e}")).collect();
    let prefix = &g.prefix;
    writeln!(
        rust,
        r#"
/// models/{model}, {centroid}, generated C in `{t}`{plan}.
pub mod {name} {{
    /// The generator's stated bound per output against the engine (measured on
    /// {points} points, as in the file's header).
    pub const BOUND: [f64; {outputs}] = [{bound}];

    unsafe extern "C" {{
        fn {prefix}_evaluate(input: *const {t}, output: *mut {t});
    }}

    /// The outputs at `input`, by the compiled `{prefix}_evaluate`.
    pub fn evaluate(input: &[{t}; {inputs}]) -> [{t}; {outputs}] {{
        let mut output = [0.0; {outputs}];
        evaluate_into(input, &mut output);
        output
    }}

    /// The outputs at `input` into `output`, as firmware calls `{prefix}_evaluate`:
    /// no copy between the C function's stores and the caller's buffer.
    pub fn evaluate_into(input: &[{t}; {inputs}], output: &mut [{t}; {outputs}]) {{
        // SAFETY: the C function reads {inputs} inputs and writes {outputs} outputs, the
        // lengths of the arrays (its header's N_INPUTS and N_OUTPUTS), and keeps neither
        // pointer.
        unsafe {{ {prefix}_evaluate(input.as_ptr(), output.as_mut_ptr()) }};
    }}
}}"#,
        model = v.model,
        name = v.name,
        points = g.points,
        bound = bound.join(", "),
    )
    .expect("write to a String");
}

/// Writes the FLL of `model` to `OUT_DIR/paper-fuzzy-pid.fll`, as `fcl convert` does:
/// the desugared tree with every derived setting spelt out, refused if it does not read
/// back.
fn write_fll(model: &Path, out: &Path) {
    let source = read_model(model);
    let fail = |what: &str, d: Vec<fcl_lang::diagnostic::Diagnostic>| -> ! {
        panic!("{}: {what}: {d:?}", model.display())
    };
    let file = model::read_model(&source, ModelFormat::Fcl).unwrap_or_else(|d| fail("read", d));
    let compiled =
        model::load_systems(&source, ModelFormat::Fcl).unwrap_or_else(|d| fail("lower", d));
    let explicit = fcl_compiler::explicit::spell_out(&fcl_lang::desugar::desugar(&file), &compiled)
        .unwrap_or_else(|d| fail("spell out", d));
    let text =
        fcl_lang::interop::fll::export(&explicit).unwrap_or_else(|d| fail("export", vec![d]));
    model::load_systems(&text, ModelFormat::Fll(None))
        .unwrap_or_else(|d| fail("the FLL does not read back", d));
    std::fs::write(out.join("paper-fuzzy-pid.fll"), text).expect("write the FLL");
}

/// Compiles the fuzzylite shim and links libfuzzylite when a probe program that includes
/// `fl/Headers.h` and links `-lfuzzylite` builds; otherwise warns (fails under `CI=true`).
fn build_fuzzylite_shim(shim: &Path, out: &Path) {
    println!("cargo::rerun-if-changed={}", shim.display());
    let mut build = cc::Build::new();
    build.cpp(true).opt_level(2).warnings(false);
    if let Err(why) = probe_fuzzylite(&build, out) {
        let missing = format!(
            "libfuzzylite 6.0 not usable ({why}; Debian: apt-get install libfuzzylite-dev g++)"
        );
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("{missing}, and CI=true: the fuzzylite comparison must run");
        }
        println!("cargo::warning={missing}; the fuzzylite cases are skipped");
        return;
    }
    build.file(shim).compile("fcl_fuzzylite_shim");
    println!("cargo::rustc-link-lib=dylib=fuzzylite");
    println!("cargo::rustc-cfg=fuzzylite");
}

/// Builds a program that loads an empty FLL engine with libfuzzylite, or says why not.
fn probe_fuzzylite(build: &cc::Build, out: &Path) -> Result<(), String> {
    let probe = out.join("fuzzylite_probe.cpp");
    std::fs::write(
        &probe,
        "#include <fl/Headers.h>\nint main() { fl::FllImporter importer; \
         delete importer.fromString(\"Engine: probe\\n\"); return 0; }\n",
    )
    .map_err(|e| e.to_string())?;
    let compiler = build.try_get_compiler().map_err(|e| e.to_string())?;
    let output = compiler
        .to_command()
        .arg(&probe)
        .arg("-o")
        .arg(out.join("fuzzylite_probe"))
        .arg("-lfuzzylite")
        .output()
        .map_err(|e| format!("{}: {e}", compiler.path().display()))?;
    if output.status.success() {
        return Ok(());
    }
    let stderr = String::from_utf8_lossy(&output.stderr);
    Err(match stderr.lines().next() {
        Some(line) => line.to_string(),
        None => format!("the probe's build failed, {}", output.status),
    })
}
