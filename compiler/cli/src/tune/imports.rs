//! Relative `IMPORT` paths of a tuned file written to another folder than the file it was
//! tuned from: each is rewritten to name the same file from the output's folder, or the
//! tune is refused before it starts.

use std::path::{Component, Path, PathBuf};

use fcl_tune::edit::{ImportRewrite, imports};

/// The imports of `source` (the file at `input`) to rewrite so that they resolve from the
/// folder of `output`: none when both are in the same folder; absolute paths stay. An
/// error (said before any simulation) when a path cannot be written relative to the
/// output's folder.
pub fn rewrites(source: &str, input: &Path, output: &Path) -> Result<Vec<ImportRewrite>, String> {
    let folder = |p: &Path| {
        let dir = p
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        dir.canonicalize()
            .map_err(|e| format!("cannot resolve the folder of {}: {e}", p.display()))
    };
    let (from, to) = (folder(input)?, folder(output)?);
    if from == to {
        return Ok(Vec::new());
    }
    let imports = imports(source).map_err(|d| d.message)?;
    let mut out = Vec::new();
    for import in imports {
        if Path::new(&import.path).is_absolute() {
            continue;
        }
        let target = from.join(&import.path);
        let target = target.canonicalize().unwrap_or(target);
        let path = relative(&to, &target)
            .and_then(|p| written(&p))
            .ok_or_else(|| {
                format!(
                    "cannot write `IMPORT \"{}\"` for {}: {} has no relative path from {} \
                     (write the output beside {} or make the import absolute)",
                    import.path,
                    output.display(),
                    target.display(),
                    to.display(),
                    input.display()
                )
            })?;
        if path != import.path {
            out.push(ImportRewrite {
                span: import.span,
                path,
            });
        }
    }
    Ok(out)
}

/// The path from the folder `from` to `to`, both absolute and normalised.
fn relative(from: &Path, to: &Path) -> Option<PathBuf> {
    let from: Vec<Component> = from.components().collect();
    let to: Vec<Component> = to.components().collect();
    // Paths on different roots (Windows drives) have no relative path.
    if from.first() != to.first() {
        return None;
    }
    let common = from.iter().zip(&to).take_while(|(a, b)| a == b).count();
    let mut path = PathBuf::new();
    for _ in common..from.len() {
        path.push("..");
    }
    for c in &to[common..] {
        path.push(c.as_os_str());
    }
    Some(path)
}

/// `path` as an FCL string (forward slashes), when it can be written in one: UTF-8, with
/// no quote or line break (FCL strings have no escapes).
fn written(path: &Path) -> Option<String> {
    let parts: Option<Vec<&str>> = path.components().map(|c| c.as_os_str().to_str()).collect();
    let text = parts?.join("/");
    (!text.contains(['"', '\n', '\r'])).then_some(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_climb_to_the_common_folder() {
        let rel = |a: &str, b: &str| relative(Path::new(a), Path::new(b)).and_then(|p| written(&p));
        assert_eq!(rel("/a/b", "/a/b/c.fcl").as_deref(), Some("c.fcl"));
        assert_eq!(
            rel("/a/x/y", "/a/b/c.fcl").as_deref(),
            Some("../../b/c.fcl")
        );
        assert_eq!(rel("/", "/a/c.fcl").as_deref(), Some("a/c.fcl"));
        assert_eq!(rel("/a/b\"q", "/a/c.fcl").as_deref(), Some("../c.fcl"));
        assert_eq!(rel("/a", "/a/b\"q/c.fcl"), None);
    }
}
