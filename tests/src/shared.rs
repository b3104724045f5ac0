//! Locating `../shared` (the paper and the conformance corpus) beside the workspace root.
//!
//! Under `CI=true` a missing folder is a failure; elsewhere the test prints a notice and
//! skips, so that a checkout without `../shared` still runs every other test.

use std::path::PathBuf;

/// The workspace root (the folder holding the root `Cargo.toml`).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// `../shared/<sub>` if it exists. Panics under `CI=true` when it is missing; otherwise
/// prints a notice naming `test` and returns `None`.
pub fn shared_dir(sub: &str, test: &str) -> Option<PathBuf> {
    let dir = workspace_root().join("..").join("shared").join(sub);
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{test}: {} is missing, and CI=true", dir.display());
    }
    eprintln!("{test}: skipped, {} not found", dir.display());
    None
}
