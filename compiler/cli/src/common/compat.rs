//! `--compat`: which engine's reading of a model to follow, one flag shared by every
//! command that reads models (`check`, `eval`, `convert`, `compile`, `plot`,
//! `conformance`). For `.fll`, which fuzzylite: fuzzylite 6 and pyfuzzylite 8 read some
//! FLL files differently (the default resolution of integral defuzzifiers, which of two
//! repeated term names wins, `activation: none`); docs/conformance.md lists the
//! differences. For `.fcl`, `jfuzzylogic` reads the shapes jFuzzyLogic means differently
//! (`COSINE net_max offset`) as it does. A value for the other format is an error, so
//! that `--compat fuzzylite8 model.fcl` does not silently do nothing.
//!
//! For `.fll` the flag wins over a file's own `# fcl: compat NAME` line: the command line
//! is the user's choice for this run. When they differ, the `compat-overridden` warning
//! points at the line. Without the flag the file's line decides, else fuzzylite 6. An
//! `.fcl` file's `(* fcl: compat jfuzzylogic *)` comment asks for jFuzzyLogic's reading
//! by itself.

use std::path::Path;

use fcl_compiler::model::ModelFormat;
use fcl_lang::interop::fll::Compat;

use super::files::model_format;

/// The `--compat` flag.
#[derive(clap::Args, Clone, Copy, Debug, Default)]
pub struct CompatArg {
    /// Read .fll models as this fuzzylite reads them: fuzzylite6 (the default: Centroid
    /// without a resolution samples 100 points, the first of repeated term names wins) or
    /// fuzzylite8 (pyfuzzylite 8: 1000 points, the last name wins, `activation: none`
    /// refused, its MeanOfMaximum, Bisector, weighted and General rules); wins over a
    /// `# fcl: compat` line in the file, with a warning when they
    /// differ. Read .fcl models as jFuzzyLogic does with jfuzzylogic (`COSINE net_max
    /// offset`). A value for another format is an error.
    #[arg(long, value_enum, value_name = "VERSION")]
    pub compat: Option<Version>,
}

/// The values `--compat` takes (clap lists them and suggests the nearest on a typo).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    /// fuzzylite 6 (the Debian package; the corpus's `.fld` outputs).
    Fuzzylite6,
    /// pyfuzzylite 8 (the current fuzzylite).
    Fuzzylite8,
    /// jFuzzyLogic, for `.fcl` files.
    Jfuzzylogic,
}

impl Version {
    /// The value as written on the command line.
    fn name(self) -> &'static str {
        match self {
            Version::Fuzzylite6 => Compat::NAMES[0],
            Version::Fuzzylite8 => Compat::NAMES[1],
            Version::Jfuzzylogic => fcl_lang::interop::jfuzzylogic::NAME,
        }
    }

    /// The one format this value is about.
    fn format(self) -> ModelFormat {
        match self {
            Version::Fuzzylite6 | Version::Fuzzylite8 => ModelFormat::Fll(None),
            Version::Jfuzzylogic => ModelFormat::Fcl,
        }
    }
}

impl CompatArg {
    /// The value as given on the command line, if any (for a generated header's
    /// options line).
    pub fn flag(self) -> Option<&'static str> {
        self.compat.map(Version::name)
    }

    /// The fuzzylite version asked for, if any (`None` for `jfuzzylogic`).
    fn asked(self) -> Option<Compat> {
        match self.compat? {
            Version::Fuzzylite6 => Some(Compat::Fuzzylite6),
            Version::Fuzzylite8 => Some(Compat::Fuzzylite8),
            Version::Jfuzzylogic => None,
        }
    }

    /// The format of the model at `path` (from its extension), read as asked; a value
    /// for another format is an error naming both.
    pub fn format(self, path: &Path) -> Result<ModelFormat, String> {
        let format = model_format(path)?;
        match self.compat {
            Some(v) if v.format().extension() != format.extension() => Err(format!(
                "--compat {} is for .{} models, and {} is a .{} model",
                v.name(),
                v.format().extension(),
                path.display(),
                format.extension()
            )),
            _ => Ok(self.within(format)),
        }
    }

    /// `format` read as asked when the value is about that format, else unchanged: for
    /// `conformance`, whose directory holds every format at once.
    pub fn within(self, format: ModelFormat) -> ModelFormat {
        match (format, self.compat) {
            (ModelFormat::Fll(_), _) => format.with_compat(self.asked()),
            (ModelFormat::Fcl, Some(Version::Jfuzzylogic)) => ModelFormat::JFuzzyLogic,
            _ => format,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arg(version: Version) -> CompatArg {
        CompatArg {
            compat: Some(version),
        }
    }

    #[test]
    fn each_value_reaches_its_own_format() {
        assert_eq!(
            arg(Version::Fuzzylite8).format(Path::new("a.fll")).unwrap(),
            ModelFormat::Fll(Some(Compat::Fuzzylite8))
        );
        assert_eq!(
            arg(Version::Jfuzzylogic)
                .format(Path::new("a.FCL"))
                .unwrap(),
            ModelFormat::JFuzzyLogic
        );
        assert_eq!(
            CompatArg::default().format(Path::new("a.FLL")).unwrap(),
            ModelFormat::Fll(None)
        );
        assert_eq!(
            CompatArg::default().format(Path::new("a.fcl")).unwrap(),
            ModelFormat::Fcl
        );
    }

    #[test]
    fn a_value_for_another_format_is_an_error() {
        assert_eq!(
            arg(Version::Fuzzylite8).format(Path::new("m/a.fcl")),
            Err("--compat fuzzylite8 is for .fll models, and m/a.fcl is a .fcl model".into())
        );
        assert_eq!(
            arg(Version::Jfuzzylogic).format(Path::new("a.fll")),
            Err("--compat jfuzzylogic is for .fcl models, and a.fll is a .fll model".into())
        );
        assert!(arg(Version::Fuzzylite6).format(Path::new("a.fis")).is_err());
    }

    #[test]
    fn conformance_applies_a_value_to_its_format_only() {
        let jfl = arg(Version::Jfuzzylogic);
        assert_eq!(jfl.within(ModelFormat::Fcl), ModelFormat::JFuzzyLogic);
        assert_eq!(jfl.within(ModelFormat::Fll(None)), ModelFormat::Fll(None));
        assert_eq!(
            arg(Version::Fuzzylite8).within(ModelFormat::Fcl),
            ModelFormat::Fcl
        );
    }
}
