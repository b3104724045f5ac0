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

/// Reads `path` as text, with a message naming the file on failure; text that is not
/// UTF-8 is refused with the byte offset (and line and column) of the first bad byte.
pub fn read_text(path: &Path) -> Result<String, String> {
    read_limited(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// Reads `path` (following links) as UTF-8 text if it is a regular file of at most
/// [`MAX_INPUT_BYTES`]; the error says which rule failed, and for text that is not UTF-8,
/// where the first bad byte is.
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
    let mut bytes = Vec::new();
    // The file may grow after the check: read at most one byte past the limit.
    File::open(path)?
        .take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_big());
    }
    String::from_utf8(bytes).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            not_utf8(e.as_bytes(), e.utf8_error()),
        )
    })
}

/// Where text stops being UTF-8: "not UTF-8 text: byte 0xFF at byte offset 27 (line 2,
/// column 16)".
fn not_utf8(bytes: &[u8], e: std::str::Utf8Error) -> String {
    let at = e.valid_up_to();
    let before = &bytes[..at];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |p| p + 1);
    let column = String::from_utf8_lossy(&before[line_start..])
        .chars()
        .count()
        + 1;
    format!(
        "not UTF-8 text: byte 0x{:02X} at byte offset {at} (line {line}, column {column})",
        bytes[at]
    )
}
