//! Reading the files a command is given: source texts, and a model's format from its
//! extension, with messages that name the file.
//!
//! Every input goes through [`read_limited`] (models, experiment files, IMPORTs, CSV
//! profiles, `.fld` data files): only regular files, at most [`MAX_INPUT_BYTES`], so that
//! `IMPORT "/dev/zero"` or a FIFO ends in a message instead of filling memory or hanging.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

use super::output::kind;

/// The largest file any command reads: 64 MiB. A model or a CSV profile is far smaller
/// (a one-hour road profile sampled at 1 kHz is about 40 MB); docs/limits.md states it.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

use fcl_compiler::model::ModelFormat;

/// The format of `path`, from its extension, or a message saying which are known.
pub fn model_format(path: &Path) -> Result<ModelFormat, String> {
    path.extension()
        .and_then(|e| e.to_str())
        .and_then(ModelFormat::from_extension)
        .ok_or_else(|| {
            format!(
                "{}: unknown model format; expected a .fcl, .fll or .fis file",
                path.display()
            )
        })
}

/// Reads `path` as text, with a message naming the file on failure.
pub fn read_text(path: &Path) -> Result<String, String> {
    read_limited(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// Reads `path` (following links) as UTF-8 text if it is a regular file of at most
/// [`MAX_INPUT_BYTES`]; the error says which rule failed.
pub fn read_limited(path: &Path) -> io::Result<String> {
    // Checked before opening: opening a FIFO for reading blocks until it has a writer.
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("it is {}, not a regular file", kind(&meta)),
        ));
    }
    let too_big = || {
        io::Error::new(
            io::ErrorKind::FileTooLarge,
            format!(
                "it is larger than the {} MiB limit on input files",
                MAX_INPUT_BYTES >> 20
            ),
        )
    };
    if meta.len() > MAX_INPUT_BYTES {
        return Err(too_big());
    }
    let mut text = String::new();
    // The file may grow after the check: read at most one byte past the limit.
    File::open(path)?
        .take(MAX_INPUT_BYTES + 1)
        .read_to_string(&mut text)?;
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_big());
    }
    Ok(text)
}
