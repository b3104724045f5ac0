//! `fcl eval --explain`: the engine's [`Explanation`] of each point, joined with where
//! each rule was written (`fcl_compiler::sources`), said as text or JSON, and drawn as
//! SVG with `--plot`.

mod json;
mod plot;
mod text;

use std::path::Path;

use fcl_compiler::data::Table;
use fcl_compiler::model::read_model;
use fcl_compiler::sources::{RuleSource, rule_sources};
use fcl_runtime::fuzzy::FuzzySystem;
use fcl_runtime::fuzzy::engine::Explanation;

use super::{Loaded, STDERR};
use crate::common::compat::CompatArg;
use crate::common::output::Outputs;
use crate::common::stderr::Failure;

/// How the explanation is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// In words, the fired rules only.
    Text,
    /// One JSON array of points, every rule listed.
    Json,
}

/// What to explain and how.
pub struct Request<'a> {
    /// The model file (for messages and the rules' sources).
    pub path: &'a Path,
    /// How an `.fll` model file is read (as when it was loaded).
    pub compat: CompatArg,
    /// The points, one per row.
    pub inputs: &'a Table,
    /// The column of each input in `inputs`, in the system's input order.
    pub columns: &'a [usize],
    /// How to write it.
    pub format: Format,
    /// Where to draw the aggregates, if anywhere.
    pub plot: Option<&'a Path>,
}

/// One explained point with what is needed to say it.
pub struct Point<'a> {
    /// 1-based position of the point (row) in the inputs.
    pub number: usize,
    /// The system.
    pub system: &'a FuzzySystem,
    /// The rules' sources, flat, aligned with `explanation.rules`.
    pub sources: &'a [RuleSource],
    /// The model's text, for line numbers.
    pub source_text: &'a str,
    /// The engine's explanation.
    pub explanation: Explanation,
}

impl Point<'_> {
    /// The 1-based line and column of byte `offset` in the model's text.
    pub fn line_col(&self, offset: usize) -> Option<(usize, usize)> {
        let before = self.source_text.get(..offset)?;
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Some((line, column))
    }

    /// A rule block's name, or its 1-based position when it has none.
    pub fn block_name(&self, block: usize) -> String {
        let name = &self.system.rule_blocks[block].name;
        if name.is_empty() {
            format!("{}", block + 1)
        } else {
            name.clone()
        }
    }
}

/// Explains every row of the request on `model`'s engine (rows in order, as `fcl eval`
/// evaluates them) and returns what goes to stdout; writes the plots.
pub fn explain(model: &mut Loaded, request: Request<'_>) -> Result<String, Failure> {
    let system = model.engine.system().clone();
    let sources = sources_of(&model.source, request.path, request.compat, &system)?;
    let mut x = vec![0.0; system.inputs.len()];
    let mut points = Vec::with_capacity(request.inputs.rows.len());
    for (k, row) in request.inputs.rows.iter().enumerate() {
        for (slot, &column) in x.iter_mut().zip(request.columns) {
            *slot = row[column];
        }
        points.push(Point {
            number: k + 1,
            system: &system,
            sources: &sources,
            source_text: &model.source,
            explanation: model.engine.explain(&x),
        });
    }
    if let Some(dir) = request.plot {
        let written = plot::write_all(dir, request.path, &points)?;
        STDERR.say(&format!(
            "wrote {written} aggregate plot{} to {}",
            if written == 1 { "" } else { "s" },
            dir.display()
        ));
    }
    Ok(match request.format {
        Format::Text => text::render(&points),
        Format::Json => json::render(&points),
    })
}

/// The sources of `system`'s rules, flat in rule order.
fn sources_of(
    source: &str,
    path: &Path,
    compat: CompatArg,
    system: &FuzzySystem,
) -> Result<Vec<RuleSource>, Failure> {
    let format = compat.format(path)?;
    let file = read_model(source, format)
        .map_err(|_| format!("{}: cannot read the model again", path.display()))?;
    let rules = rule_sources(&file)
        .into_iter()
        .find(|s| s.name == system.name)
        .filter(|s| {
            s.blocks.len() == system.rule_blocks.len()
                && s.blocks
                    .iter()
                    .zip(&system.rule_blocks)
                    .all(|(s, b)| s.len() == b.rules.len())
        })
        .ok_or_else(|| {
            format!(
                "{}: cannot match the rules of FUNCTION_BLOCK `{}` to its source",
                path.display(),
                system.name
            )
        })?;
    Ok(rules.blocks.into_iter().flatten().collect())
}

/// Where plots go: planned against the model (never overwritten) and each other.
fn plan(
    dir: &Path,
    model: &Path,
    names: &[String],
) -> Result<Vec<crate::common::output::Destination>, Failure> {
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("cannot create the directory {}: {e}", dir.display()))?;
    let mut outputs = Outputs::reading(&[model]);
    names
        .iter()
        .map(|n| outputs.plan(&dir.join(n)).map_err(Failure::from))
        .collect()
}

/// A number for reading: up to six decimals, trailing zeros dropped.
pub fn short(v: f64) -> String {
    if !v.is_finite() {
        return fcl_compiler::data::format_fld_number(v);
    }
    let text = format!("{v:.6}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".into()
    } else {
        text.to_string()
    }
}
