//! Every command in README.md and docs/tutorial.md, with its output, run by `trycmd`: the
//! docs cannot drift from what `fcl` does.
//!
//! Each page runs in a fresh temporary folder (trycmd's `<page>.in`), against the `fcl`
//! binary Cargo built for this test (`CARGO_BIN_EXE_fcl`, so `cargo test --release` runs
//! the release binary). README.md's folder holds a copy of `models/`, as the README's
//! commands run from the workspace root. The tutorial's folder starts empty; the files the
//! reader writes are the tutorial's own blocks, written in page order:
//!
//! - ```` ```fcl file=NAME ```` (or `text file=NAME`): the whole file NAME;
//! - ```` ```diff file=NAME from=OLD ````: NAME is OLD with the diff applied (lines of
//!   context ` `, removed `-` and added `+`; hunks separated by `@@`).
//!
//! Only ```` ```console ```` blocks are run (`$ fcl ...`, its output, `? failed` for a
//! non-zero exit). After changing a command or its output, regenerate the pages with
//! `TRYCMD=overwrite cargo test -p fcl-cli --test docs`, and read the diff.

use std::path::{Path, PathBuf};

/// The workspace root: compiler/cli is two folders below it.
fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("compiler/cli is inside the workspace")
        .to_path_buf()
}

/// Copies the folder `from` into `to`, recursively.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

/// A fenced block of a page: its info string and its text.
struct Block<'a> {
    info: &'a str,
    text: String,
}

/// The fenced blocks of `page`, in order (``` fences only, as the pages use).
fn blocks(page: &str) -> Vec<Block<'_>> {
    let mut out = Vec::new();
    let mut lines = page.lines();
    while let Some(line) = lines.next() {
        let Some(info) = line.strip_prefix("```") else {
            continue;
        };
        let mut text = String::new();
        for body in lines.by_ref() {
            if body.starts_with("```") {
                break;
            }
            text.push_str(body);
            text.push('\n');
        }
        out.push(Block {
            info: info.trim(),
            text,
        });
    }
    out
}

/// The value of `key=` in an info string.
fn attribute<'a>(info: &'a str, key: &str) -> Option<&'a str> {
    info.split_whitespace()
        .find_map(|word| word.strip_prefix(key)?.strip_prefix('='))
}

/// `text` with the hunks of `diff` applied; each hunk's old lines must occur exactly once.
fn apply_diff(text: &str, diff: &str, name: &str) -> String {
    let mut out = text.to_string();
    for hunk in diff.split("@@\n") {
        let (mut old, mut new) = (String::new(), String::new());
        for line in hunk.lines() {
            // An empty line is an empty context line (editors strip the blank).
            let (mark, rest) = line.split_at(line.len().min(1));
            match mark {
                " " | "" => {
                    old.push_str(rest);
                    old.push('\n');
                    new.push_str(rest);
                    new.push('\n');
                }
                "-" => {
                    old.push_str(rest);
                    old.push('\n');
                }
                "+" => {
                    new.push_str(rest);
                    new.push('\n');
                }
                _ => panic!("{name}: a diff line starts with ' ', '-' or '+': {line:?}"),
            }
        }
        assert_eq!(
            out.matches(&old).count(),
            1,
            "{name}: the diff's old lines must occur once:\n{old}"
        );
        out = out.replacen(&old, &new, 1);
    }
    out
}

/// Writes the files `page` defines into `dir`, in page order.
fn write_page_files(page: &str, dir: &Path) {
    for block in blocks(page) {
        let Some(name) = attribute(block.info, "file") else {
            continue;
        };
        let text = match attribute(block.info, "from") {
            Some(from) => {
                let old = std::fs::read_to_string(dir.join(from))
                    .unwrap_or_else(|e| panic!("{name}: from={from}: {e}"));
                apply_diff(&old, &block.text, name)
            }
            None => block.text,
        };
        std::fs::write(dir.join(name), text).unwrap();
    }
}

/// Copies `page` (relative to the workspace) into `sandbox` as `<stem>.md` with its
/// `<stem>.in` folder prepared by `setup`, and returns the copy's path.
fn prepare(sandbox: &Path, page: &str, setup: impl Fn(&str, &Path)) -> PathBuf {
    let source = workspace().join(page);
    let text = std::fs::read_to_string(&source).unwrap_or_else(|e| panic!("{page}: {e}"));
    let stem = Path::new(page).file_stem().unwrap().to_str().unwrap();
    let copy = sandbox.join(format!("{stem}.md"));
    std::fs::write(&copy, &text).unwrap();
    let folder = sandbox.join(format!("{stem}.in"));
    std::fs::create_dir_all(&folder).unwrap();
    setup(&text, &folder);
    copy
}

#[test]
fn readme_and_tutorial_commands_give_their_documented_output() {
    let sandbox = tempfile::tempdir().unwrap();
    let readme = prepare(sandbox.path(), "README.md", |_, dir| {
        copy_dir(&workspace().join("models"), &dir.join("models"));
    });
    let tutorial = prepare(sandbox.path(), "docs/tutorial.md", write_page_files);
    trycmd::TestCases::new()
        .register_bin("fcl", Path::new(env!("CARGO_BIN_EXE_fcl")))
        .env("NO_COLOR", "1")
        .case(&readme)
        .case(&tutorial)
        .run();
    if std::env::var("TRYCMD").is_ok_and(|v| v == "overwrite") {
        for (copy, page) in [(&readme, "README.md"), (&tutorial, "docs/tutorial.md")] {
            std::fs::copy(copy, workspace().join(page)).unwrap();
        }
    }
}

#[test]
fn diffs_apply_their_hunks() {
    let text = "a\nb\nc\nd\n";
    let diff = " a\n-b\n+B\n@@\n-d\n+D\n+E\n";
    assert_eq!(apply_diff(text, diff, "t"), "a\nB\nc\nD\nE\n");
}
