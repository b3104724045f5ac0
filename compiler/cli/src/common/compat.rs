//! `--compat`: which fuzzylite an `.fll` model is read as, one flag shared by every
//! command that reads models (`check`, `eval`, `convert`, `compile`, `plot`,
//! `conformance`). fuzzylite 6 and pyfuzzylite 8 read some FLL files differently (the
//! default resolution of integral defuzzifiers, which of two repeated term names wins,
//! `activation: none`); docs/conformance.md lists the differences.
//!
//! The flag wins over a file's own `# fcl: compat NAME` line: the command line is the
//! user's choice for this run. When they differ, the `compat-overridden` warning points
//! at the line. Without the flag the file's line decides, else fuzzylite 6.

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
    /// refused). Wins over a `# fcl: compat` line in the file, with a warning when they
    /// differ. Other formats are not affected.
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
}

impl CompatArg {
    /// The version asked for, if any.
    pub fn asked(self) -> Option<Compat> {
        self.compat.map(|v| match v {
            Version::Fuzzylite6 => Compat::Fuzzylite6,
            Version::Fuzzylite8 => Compat::Fuzzylite8,
        })
    }

    /// The format of the model at `path` (from its extension), read as asked.
    pub fn format(self, path: &Path) -> Result<ModelFormat, String> {
        Ok(model_format(path)?.with_compat(self.asked()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flag_reaches_fll_formats_only() {
        let eight = CompatArg {
            compat: Some(Version::Fuzzylite8),
        };
        assert_eq!(
            eight.format(Path::new("a.fll")).unwrap(),
            ModelFormat::Fll(Some(Compat::Fuzzylite8))
        );
        assert_eq!(eight.format(Path::new("a.fcl")).unwrap(), ModelFormat::Fcl);
        assert_eq!(
            CompatArg::default().format(Path::new("a.FLL")).unwrap(),
            ModelFormat::Fll(None)
        );
    }
}
