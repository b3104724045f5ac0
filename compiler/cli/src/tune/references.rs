//! Whether a tuned model written into another folder still reads the files the model read:
//! its IMPORTs are rewritten for the new folder (`imports.rs`), but a CSV profile or a file
//! imported by an absolute path is read as written, so the rewritten text is loaded from
//! the output's folder before any simulation, and the files it reads are compared with the
//! model's by identity (device and inode, after links).

use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

use fcl_tune::edit::{ImportRewrite, tuned_source};

use super::STDERR;
use crate::common::loader::FsLoader;

/// Refuses (an error naming the files) when `source` with `imports` rewritten would not
/// load from the folder of `output`, and warns when it would load but read other files than
/// `read` (the files the model read from where it is). Nothing to check when the model is
/// written beside itself (`imports` is then empty and every path resolves as before).
pub fn check(
    source: &str,
    imports: &[ImportRewrite],
    read: &[PathBuf],
    input: &Path,
    output: &Path,
) -> Result<(), String> {
    if folder(input).canonicalize().ok() == folder(output).canonicalize().ok() {
        return Ok(());
    }
    let text = tuned_source(source, &[], &[], imports).map_err(|d| d.message)?;
    let moved = FsLoader::beside(output);
    let loads = fcl_tune::load_all(&output.display().to_string(), &text, &moved).is_ok();
    let now: Vec<Option<(u64, u64)>> = moved.paths().iter().map(|p| identity(p)).collect();
    let lost: Vec<String> = read
        .iter()
        .filter(|p| !now.contains(&identity(p)))
        .map(|p| p.display().to_string())
        .collect();
    if !loads {
        return Err(format!(
            "refusing to write {}: from {} the tuned model would not load (it reads {} by \
             paths that do not resolve from there); write it beside {} or copy those files",
            output.display(),
            folder(output).display(),
            if lost.is_empty() {
                "files".to_string()
            } else {
                lost.join(", ")
            },
            input.display()
        ));
    }
    if !lost.is_empty() {
        STDERR.say(&format!(
            "warning: from {}, the tuned model reads other files than {} did instead of {}",
            folder(output).display(),
            input.display(),
            lost.join(", ")
        ));
    }
    Ok(())
}

/// The folder `path` is in (`.` for a bare file name).
fn folder(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A file's device and inode, following links; `None` when it cannot be read.
fn identity(path: &Path) -> Option<(u64, u64)> {
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}
