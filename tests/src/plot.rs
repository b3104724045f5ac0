//! `fcl plot` on the paper's rule base: the five variable plots and three control surfaces
//! exist, are well-formed SVG with the expected titles and axis labels; PNG output is a
//! PNG; errors come in the one style (`fcl plot: ...`).

use std::path::Path;

use crate::cli::fcl;
use crate::shared::workspace_root;

/// Checks that `svg` is well-formed XML as far as elements go: every start tag is closed,
/// in order, and the document is one `<svg>` element. (No XML parser is a dependency; a
/// truncated or interleaved document fails here.)
pub(crate) fn assert_well_formed(svg: &str, name: &str) {
    let body = svg.trim();
    assert!(body.starts_with("<svg"), "{name}: does not start with <svg");
    let mut open: Vec<&str> = Vec::new();
    let mut rest = body;
    while let Some(at) = rest.find('<') {
        let end = rest[at..]
            .find('>')
            .unwrap_or_else(|| panic!("{name}: unterminated tag"));
        let tag = &rest[at + 1..at + end];
        rest = &rest[at + end + 1..];
        if tag.starts_with('?') || tag.starts_with('!') || tag.ends_with('/') {
            continue;
        }
        if let Some(closing) = tag.strip_prefix('/') {
            let top = open
                .pop()
                .unwrap_or_else(|| panic!("{name}: stray </{closing}>"));
            assert_eq!(top, closing.trim(), "{name}: </{closing}> closes <{top}>");
        } else {
            open.push(tag.split_whitespace().next().unwrap_or(""));
        }
        if open.is_empty() {
            assert!(rest.trim().is_empty(), "{name}: content after </svg>");
        }
    }
    assert!(open.is_empty(), "{name}: unclosed {open:?}");
}

/// The text drawn in `svg` (the contents of its `<text>` elements).
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let start = t.find('>')? + 1;
            let end = t.find("</text>")?;
            Some(t[start..end].trim().to_string())
        })
        .collect()
}

#[test]
fn the_paper_rule_base_is_plotted() {
    let dir = tempfile::tempdir().unwrap();
    let model = workspace_root().join("models/paper-fuzzy-pid.fcl");
    let out = fcl(dir.path(), &["plot", model.to_str().unwrap(), "--out", "."]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let listed = String::from_utf8_lossy(&out.stdout).lines().count();
    assert_eq!(listed, 8, "{}", String::from_utf8_lossy(&out.stdout));
    for (variable, kind, terms) in [
        ("e", "input", 7),
        ("ec", "input", 7),
        ("dKp", "output", 7),
        ("dKi", "output", 7),
        ("dKd", "output", 7),
    ] {
        let name = format!("corner_gains_{variable}.svg");
        let svg = std::fs::read_to_string(dir.path().join(&name)).unwrap();
        assert_well_formed(&svg, &name);
        let texts = texts(&svg);
        let title = format!("corner_gains: {variable} ({kind})");
        assert!(
            texts.contains(&title),
            "{name}: no title {title:?} in {texts:?}"
        );
        assert!(
            texts
                .iter()
                .any(|t| t.starts_with(&format!("{variable}  (range ["))),
            "{name}: no x label in {texts:?}"
        );
        for term in ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"] {
            assert!(
                texts.iter().any(|t| t == term),
                "{name}: term {term} not named"
            );
        }
        assert!(svg.matches("<polyline").count() >= terms, "{name}");
    }
    for output in ["dKp", "dKi", "dKd"] {
        let name = format!("corner_gains_{output}_surface.svg");
        let svg = std::fs::read_to_string(dir.path().join(&name)).unwrap();
        assert_well_formed(&svg, &name);
        let texts = texts(&svg);
        let title = format!("corner_gains: {output} over e, ec");
        assert!(texts.contains(&title), "{name}: no title in {texts:?}");
        for label in ["e", "ec", output] {
            assert!(texts.iter().any(|t| t == label), "{name}: no label {label}");
        }
        assert!(svg.matches("<rect").count() > 100, "{name}: no heat map");
    }
}

#[test]
fn png_output_is_png() {
    let dir = tempfile::tempdir().unwrap();
    let model = workspace_root().join("models/paper-fuzzy-pid.fcl");
    let model = model.to_str().unwrap();
    let out = fcl(dir.path(), &["plot", model, "--format", "png"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let png = std::fs::read(dir.path().join("corner_gains_dKp_surface.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

fn fails_with(dir: &Path, args: &[&str], expected: &str) {
    let out = fcl(dir, args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.starts_with("fcl plot: "), "{stderr}");
    assert!(stderr.contains(expected), "{stderr}");
}

#[test]
fn plot_errors_are_in_the_one_style() {
    let dir = tempfile::tempdir().unwrap();
    let model = workspace_root().join("models/paper-fuzzy-pid.fcl");
    let model = model.to_str().unwrap();
    fails_with(dir.path(), &["plot", model, "--block", "nope"], "nope");
    fails_with(dir.path(), &["plot", model, "--format", "gif"], "gif");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing written"
    );
    // An --out that is a file, not a directory, is refused and left as it was.
    std::fs::write(dir.path().join("taken"), "keep").unwrap();
    fails_with(dir.path(), &["plot", model, "--out", "taken"], "taken");
    assert_eq!(
        std::fs::read_to_string(dir.path().join("taken")).unwrap(),
        "keep"
    );
}

#[test]
fn a_missing_out_directory_is_created() {
    let dir = tempfile::tempdir().unwrap();
    let model = workspace_root().join("models/paper-fuzzy-pid.fcl");
    let out = fcl(
        dir.path(),
        &["plot", model.to_str().unwrap(), "--out", "new/plots"],
    );
    assert!(out.status.success(), "{out:?}");
    assert!(dir.path().join("new/plots/corner_gains_e.svg").is_file());
}
