//! Reading models of every format the tools accept (`.fcl`, fuzzylite's `.fll`, MATLAB's
//! `.fis`) into the AST, checked and lowered: the one path by which the commands, the
//! conformance suite and the editor support turn model text into fuzzy systems.
//!
//! Nothing here reads files: the caller passes text in, so every stage is testable on
//! strings.

use fcl_lang::ast::{File, Span};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::interop::Imported;
use fcl_lang::interop::fll::Compat;
use fcl_lang::interop::jfuzzylogic;
use fcl_runtime::fuzzy::FuzzySystem;

use crate::lower::{Compiled, lower_file};

/// The model formats the tools read, told apart by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelFormat {
    /// Our language (a superset of IEC 61131-7 FCL, so also fuzzylite's and
    /// jFuzzyLogic's `.fcl`).
    Fcl,
    /// fuzzylite's FuzzyLite Language, read as the fuzzylite version asked for
    /// (`--compat`, which wins over the file's `# fcl: compat` line), or as the file says
    /// when `None` (fuzzylite 6 when it says nothing).
    Fll(Option<Compat>),
    /// MATLAB's Fuzzy Logic Toolbox format.
    Fis,
    /// jFuzzyLogic's `.fcl` (`--compat jfuzzylogic`): parsed as [`ModelFormat::Fcl`], then
    /// the shapes jFuzzyLogic means differently (`COSINE`) rewritten into ours. A plain
    /// [`ModelFormat::Fcl`] file reads so too when it says `(* fcl: compat jfuzzylogic *)`.
    JFuzzyLogic,
}

impl ModelFormat {
    /// The format of a file with extension `ext` (case-insensitive), if it is a model.
    pub fn from_extension(ext: &str) -> Option<ModelFormat> {
        match ext.to_ascii_lowercase().as_str() {
            "fcl" => Some(ModelFormat::Fcl),
            "fll" => Some(ModelFormat::Fll(None)),
            "fis" => Some(ModelFormat::Fis),
            _ => None,
        }
    }

    /// The usual extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            ModelFormat::Fcl | ModelFormat::JFuzzyLogic => "fcl",
            ModelFormat::Fll(_) => "fll",
            ModelFormat::Fis => "fis",
        }
    }

    /// This format read as fuzzylite version `asked` (FLL only: the other formats have
    /// one reading); `None` leaves the choice to the file.
    pub fn with_compat(self, asked: Option<Compat>) -> ModelFormat {
        match self {
            ModelFormat::Fll(_) => ModelFormat::Fll(asked),
            other => other,
        }
    }
}

/// Reads model text of any format into the AST: parses `.fcl`, imports `.fll` and `.fis`.
/// The diagnostics' spans point into `text`.
pub fn read_model(text: &str, format: ModelFormat) -> Result<File, Vec<Diagnostic>> {
    read_imported(text, format).map(|imported| imported.file)
}

/// [`read_model`] with the import's warnings (FLL's repeated term names).
fn read_imported(text: &str, format: ModelFormat) -> Result<Imported, Vec<Diagnostic>> {
    let plain = |file| Imported {
        file,
        warnings: Vec::new(),
    };
    match format {
        ModelFormat::Fcl => parse_fcl(text).map(plain).map_err(|d| vec![d]),
        ModelFormat::JFuzzyLogic => {
            let mut file = fcl_lang::parse(text).map_err(|d| vec![d])?;
            jfuzzylogic::to_fcl(&mut file);
            Ok(plain(file))
        }
        ModelFormat::Fll(asked) => fcl_lang::interop::fll::import_with_compat(text, asked),
        ModelFormat::Fis => fcl_lang::interop::fis::import(text).map(plain),
    }
}

/// Parses our FCL as every command reads it: a file that declares itself jFuzzyLogic's
/// with `(* fcl: compat jfuzzylogic *)` has the shapes jFuzzyLogic means differently
/// rewritten into ours ([`jfuzzylogic::to_fcl`]). The one parse of `.fcl` text for
/// `check`, `eval`, the experiment loader and the tuner, so that the comment means the
/// same to all of them.
#[allow(
    clippy::result_large_err,
    reason = "the parser returns a plain Diagnostic"
)]
pub fn parse_fcl(text: &str) -> Result<File, Diagnostic> {
    let mut file = fcl_lang::parse(text)?;
    if jfuzzylogic::declared_in(&file).is_some() {
        jfuzzylogic::to_fcl(&mut file);
    }
    Ok(file)
}

/// Reads, checks and lowers model text, for `fcl check`: the tree (when it could be read)
/// and every diagnostic of the parse or import, the checker and the lowering, errors and
/// warnings in source order.
pub fn check_model(text: &str, format: ModelFormat) -> (Option<File>, Vec<Diagnostic>) {
    match read_imported(text, format) {
        Ok(Imported { file, warnings }) => {
            let mut diagnostics = match lower_file(&file) {
                Ok(compiled) => compiled.warnings,
                Err(diagnostics) => diagnostics,
            };
            merge(&mut diagnostics, warnings);
            (Some(file), diagnostics)
        }
        Err(diagnostics) => (None, diagnostics),
    }
}

/// Reads, checks and lowers model text to one system per function block, in source
/// order, with the warnings. Errors are the parse/import, checker or lowering
/// diagnostics, with spans into `text`.
pub fn load_systems(text: &str, format: ModelFormat) -> Result<Compiled, Vec<Diagnostic>> {
    let Imported { file, warnings } = read_imported(text, format)?;
    let mut compiled = lower_file(&file)?;
    merge(&mut compiled.warnings, warnings);
    Ok(compiled)
}

/// A checked tree as text in `format`, what `fcl convert` writes: FLL and FIS get the
/// desugared tree (they have no rule tables or partitions) with the settings `compiled`
/// derived written out; FCL keeps the shorthands and the comments. Errors are the
/// exporters' refusals (what the format cannot say), with spans into the tree's text.
pub fn export(
    file: &File,
    compiled: &Compiled,
    format: ModelFormat,
) -> Result<String, Vec<Diagnostic>> {
    let explicit = || crate::explicit::spell_out(&fcl_lang::desugar::desugar(file), compiled);
    match format {
        ModelFormat::Fcl | ModelFormat::JFuzzyLogic => Ok(fcl_lang::format_file(file)),
        ModelFormat::Fll(_) => fcl_lang::interop::fll::export(&explicit()?).map_err(|d| vec![d]),
        ModelFormat::Fis => fcl_lang::interop::fis::export(&explicit()?).map_err(|d| vec![d]),
    }
}

/// Adds the import's warnings to the checker's diagnostics, in source order.
fn merge(diagnostics: &mut Vec<Diagnostic>, import_warnings: Vec<Diagnostic>) {
    if !import_warnings.is_empty() {
        diagnostics.extend(import_warnings);
        diagnostics.sort_by_key(|d| d.span.start);
    }
}

/// Why [`pick_system`] found no system to return.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PickError {
    /// The file defines no function block at all.
    #[error("the file has no FUNCTION_BLOCK")]
    NoFunctionBlock,
    /// No function block has the asked-for name; `available` lists those there are, for
    /// the message.
    #[error("no FUNCTION_BLOCK `{name}` (the file has: {available})", available = quoted(available))]
    NoSuchBlock {
        /// The name asked for.
        name: String,
        /// The function blocks of the file, in source order.
        available: Vec<String>,
    },
}

fn quoted(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The system of function block `block` (by name), or of the first one when `block` is
/// `None`.
pub fn pick_system(compiled: &Compiled, block: Option<&str>) -> Result<FuzzySystem, PickError> {
    match block {
        Some(name) => compiled
            .system(name)
            .cloned()
            .ok_or_else(|| PickError::NoSuchBlock {
                name: name.to_string(),
                available: compiled.systems.iter().map(|s| s.name.clone()).collect(),
            }),
        None => compiled
            .systems
            .first()
            .cloned()
            .ok_or(PickError::NoFunctionBlock),
    }
}

/// [`load_systems`] then the first function block's system, as the corpus needs it.
pub fn load_system(text: &str, format: ModelFormat) -> Result<FuzzySystem, Vec<Diagnostic>> {
    let compiled = load_systems(text, format)?;
    pick_system(&compiled, None).map_err(|e| {
        vec![Diagnostic::error(
            Code::NoFunctionBlock,
            e.to_string(),
            Span::default(),
        )]
    })
}

#[cfg(test)]
mod tests {
    use fcl_runtime::fuzzy::TermContext;

    use super::*;

    /// A jFuzzyLogic `COSINE net_max offset`: half-width 2 around 5.
    const COSINE: &str = "FUNCTION_BLOCK b
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY x RANGE := (0 .. 10); TERM c := COSINE 2 5; END_FUZZIFY
DEFUZZIFY y RANGE := (0 .. 1); TERM t := TRIAN 0 0.5 1; METHOD : COG; END_DEFUZZIFY
RULEBLOCK r AND : MIN; ACT : MIN; ACCU : MAX; RULE 1 : IF x IS c THEN y IS t; END_RULEBLOCK
END_FUNCTION_BLOCK
";

    /// Degrees of the term at `xs`.
    fn degrees(text: &str, format: ModelFormat, xs: &[f64]) -> Vec<f64> {
        let system = load_system(text, format).expect("loads");
        let term = &system.inputs[0].terms[0];
        xs.iter()
            .map(|&x| term.membership(x, TermContext::EMPTY))
            .collect()
    }

    fn assert_close(got: &[f64], want: &[f64]) {
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{got:?} != {want:?}");
        }
    }

    /// jFuzzyLogic's `MembershipFunctionCosine`: `(cos(π (x − offset) / net_max) + 1) / 2`
    /// on `|x − offset| ≤ net_max`, else 0; worked by hand at x = 5, 6, 4.5, 3, 7, 7.5, 2.
    const JFUZZYLOGIC: [f64; 7] = [
        1.0,
        0.5,
        0.853_553_390_593_273_8, // (cos(π/4) + 1) / 2
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    const XS: [f64; 7] = [5.0, 6.0, 4.5, 3.0, 7.0, 7.5, 2.0];

    #[test]
    fn the_flag_reads_cosine_as_jfuzzylogic_defines_it() {
        assert_close(
            &degrees(COSINE, ModelFormat::JFuzzyLogic, &XS),
            &JFUZZYLOGIC,
        );
    }

    #[test]
    fn the_comment_reads_cosine_as_jfuzzylogic_defines_it() {
        let declared = format!("(* fcl: compat jfuzzylogic *)\n{COSINE}");
        assert_close(&degrees(&declared, ModelFormat::Fcl, &XS), &JFUZZYLOGIC);
    }

    /// Without either, `COSINE 2 5` is fuzzylite's `Cosine center width`: width 5 around
    /// 2, `(cos(2π (x − 2) / 5) + 1) / 2` on `|x − 2| ≤ 2.5`; 1 at 2, 0.5 at 3.25, 0 at 5.
    #[test]
    fn plain_fcl_keeps_fuzzylites_cosine() {
        assert_close(
            &degrees(COSINE, ModelFormat::Fcl, &[2.0, 3.25, 5.0]),
            &[1.0, 0.5, 0.0],
        );
    }
}
