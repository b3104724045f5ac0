//! Reading the files a command is given: source texts, and a model's format from its
//! extension, with messages that name the file.

use std::path::Path;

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
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    String::from_utf8(bytes).map_err(|e| not_utf8(path, e.as_bytes(), e.utf8_error()))
}

/// Where text stops being UTF-8: "x.fcl: not UTF-8 text: byte 0xFF at offset 27 (line 2,
/// column 16)".
fn not_utf8(path: &Path, bytes: &[u8], e: std::str::Utf8Error) -> String {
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
        "cannot read {}: not UTF-8 text: byte 0x{:02X} at byte offset {at} (line {line}, \
         column {column})",
        path.display(),
        bytes[at]
    )
}
