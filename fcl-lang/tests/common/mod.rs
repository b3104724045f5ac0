//! Helpers shared by the fcl-lang integration tests.

#![allow(dead_code, reason = "each test binary uses a different subset")]

use std::path::{Path, PathBuf};

/// `../shared` relative to the workspace root, if present. Under `CI=true` a missing
/// directory is a failure; otherwise the caller skips with a notice.
pub fn shared_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared");
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(
        std::env::var("CI").as_deref() != Ok("true"),
        "CI=true but the shared reference directory {} is missing",
        dir.display()
    );
    eprintln!("notice: {} is missing; skipping", dir.display());
    None
}

/// Every file with extension `ext` under `dir`, recursively, sorted.
pub fn files_with_ext(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).expect("readable directory") {
            let path = entry.expect("readable entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == ext) {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// The fixture folder `tests/fixtures/<kind>`.
pub fn fixtures(kind: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(kind);
    files_with_ext(&dir, "fcl")
}

/// Trees compared through `Debug`, because `nan` (a valid `DEFAULT`) is not equal to
/// itself under `PartialEq`.
pub fn tree(src: &str) -> String {
    format!(
        "{:?}",
        fcl_lang::parse(src).expect("parses").without_spans()
    )
}

/// Formatting keeps the tree and every comment, and a second pass changes nothing.
pub fn check_round_trip(path: &Path, src: &str) {
    let once = fcl_lang::format_source(src)
        .unwrap_or_else(|d| panic!("{}: {}", path.display(), d.message));
    let twice = fcl_lang::format_source(&once).unwrap_or_else(|d| {
        panic!(
            "{}: formatted text does not parse: {} at {:?}\n{once}",
            path.display(),
            d.message,
            d.span
        )
    });
    assert_eq!(
        once,
        twice,
        "{}: formatting is not idempotent",
        path.display()
    );
    assert_eq!(tree(src), tree(&once), "{}: tree changed", path.display());
    let before = fcl_lang::parse(src).expect("parses").comments;
    let after = fcl_lang::parse(&once).expect("parses").comments;
    let texts =
        |cs: &[fcl_lang::ast::Comment]| cs.iter().map(|c| c.text.clone()).collect::<Vec<_>>();
    assert_eq!(
        texts(&before),
        texts(&after),
        "{}: comments changed",
        path.display()
    );
}
