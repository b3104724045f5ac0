//! `fcl plot`: what a model says, drawn. For every function block (or the one named), one
//! plot per variable with all its terms, and a control surface per output over each pair
//! of inputs (a curve for a one-input system), the values computed by the engine
//! (`fcl_runtime`), so that the picture is what `fcl eval` would answer.

mod render;
mod surface;
mod terms;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fcl_compiler::model;
use fcl_runtime::evaluator::Evaluator;
use fcl_runtime::fuzzy::{Engine, FuzzySystem};

use crate::common::compat::CompatArg;
use crate::common::output::{Outputs, file_name_part};
use crate::common::stderr::{Failure, Stderr};
use crate::common::system::load_systems;

use render::{Format, Picture};

const STDERR: Stderr = Stderr::of("plot");

/// Grid points per input axis of a surface (and of a one-input curve, times four).
const GRID: usize = 61;

/// Arguments of `fcl plot`.
#[derive(Debug, clap::Args)]
#[command(after_help = "\
Examples:
  fcl plot models/paper-fuzzy-pid.fcl --out plots
  fcl plot controller.fcl --block corner --format png

Files are named <block>_<variable>.<ext> (terms) and <block>_<output>_surface.<ext>
(control surface over the two inputs, or a curve over the one input). With more than two
inputs, one surface per pair: <block>_<output>_<a>_<b>.<ext>, the other inputs at their
range midpoints (stated in the title).")]
pub struct Args {
    /// The model: .fcl, .fll (fuzzylite) or .fis (MATLAB).
    file: PathBuf,
    /// Plot only this FUNCTION_BLOCK (default: every block).
    #[arg(long, value_name = "NAME")]
    block: Option<String>,
    /// The directory the plots are written to (created if missing).
    #[arg(long, value_name = "DIR", default_value = ".")]
    out: PathBuf,
    /// Picture format.
    #[arg(long, value_enum, default_value_t = Format::Svg)]
    format: Format,
    #[command(flatten)]
    compat: CompatArg,
}

/// Runs `fcl plot`.
pub fn run(args: Args) -> ExitCode {
    match plot(&args) {
        Ok(written) => {
            for path in written {
                println!("{}", path.display());
            }
            ExitCode::SUCCESS
        }
        Err(failure) => STDERR.fail(&failure),
    }
}

/// Loads the systems to draw: every block, or the one named.
fn systems(
    path: &Path,
    compat: CompatArg,
    block: Option<&str>,
) -> Result<Vec<FuzzySystem>, Failure> {
    let (_, compiled) = load_systems(path, compat)?;
    match block {
        Some(_) => Ok(vec![
            model::pick_system(&compiled, block).map_err(|e| format!("{}: {e}", path.display()))?,
        ]),
        None => Ok(compiled.systems),
    }
}

/// Draws everything, plans every file before writing any, and returns the paths written.
fn plot(args: &Args) -> Result<Vec<PathBuf>, Failure> {
    let systems = systems(&args.file, args.compat, args.block.as_deref())?;
    let mut pictures = Vec::new();
    for system in &systems {
        pictures.extend(pictures_of(system, &args.file)?);
    }
    // Created only once every picture has been drawn, so a model that fails leaves no
    // empty folder behind (as `reproduce --out` does).
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create the directory {}: {e}", args.out.display()))?;
    let mut outputs = Outputs::reading(&[&args.file]);
    let mut planned = Vec::new();
    for picture in &pictures {
        let path = args
            .out
            .join(format!("{}.{}", picture.stem(), args.format.extension()));
        planned.push(outputs.plan(&path)?);
    }
    for (picture, destination) in pictures.iter().zip(&planned) {
        let bytes = picture
            .render(args.format)
            .map_err(|e| format!("{}: {e}", destination.path().display()))?;
        destination.write(&bytes)?;
    }
    Ok(planned.iter().map(|d| d.path().to_path_buf()).collect())
}

/// The pictures of one system: its variables' terms, then its outputs' surfaces.
fn pictures_of(system: &FuzzySystem, path: &Path) -> Result<Vec<Picture>, Failure> {
    let block = file_name_part(&system.name);
    let mut pictures = Vec::new();
    let inputs = system.inputs.iter().map(|v| (v, "input"));
    let variables = inputs
        .map(|(v, kind)| (v.name.as_str(), kind, v.min, v.max, &v.terms))
        .chain(
            system
                .outputs
                .iter()
                .map(|v| (v.name.as_str(), "output", v.min, v.max, &v.terms)),
        );
    for (name, kind, min, max, terms) in variables {
        pictures.push(Picture::Terms(terms::VariablePlot {
            stem: format!("{block}_{}", file_name_part(name)),
            title: format!("{}: {name} ({kind})", system.name),
            name: name.to_string(),
            min,
            max,
            terms: terms.clone(),
        }));
    }
    let engine = Engine::try_new(system.clone()).map_err(|e| format!("{}: {e}", path.display()))?;
    pictures.extend(surface::surfaces(system, engine, &block));
    Ok(pictures)
}

/// Evaluates `engine` at `inputs` and returns its outputs.
fn evaluate(engine: &mut dyn Evaluator, inputs: &[f64]) -> Vec<f64> {
    let mut outputs = vec![f64::NAN; engine.n_outputs()];
    engine.evaluate(inputs, &mut outputs);
    outputs
}
