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

/// Reads `path` as text, with a message naming the file on failure.
pub fn read_text(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}
