//! No command overwrites or damages a user's file: every command that writes, on real
//! symlinks, hard links, FIFOs, devices, read-only files and spellings of its own input,
//! in a temporary directory. The rules themselves are unit-tested in fcl-cli's
//! `common::output`; these check that each command's outputs go through them.

use std::fs;
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt, symlink};
use std::path::Path;
use std::process::{Command, Output};

use crate::cli::{TIPPER, fcl};

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A directory holding `tip.fcl` (the tipper model, not in fmt's layout).
fn with_model() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("tip.fcl"), TIPPER).unwrap();
    dir
}

fn mkfifo(path: &Path) {
    let made = Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("mkfifo runs");
    assert!(made.success());
}

fn refused(dir: &Path, args: &[&str], expected: &str) {
    let out = fcl(dir, args);
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {text}");
    assert!(text.contains(expected), "{args:?}: {text}");
}

#[test]
fn fmt_writes_through_a_symlink_and_keeps_hard_links_and_the_mode() {
    let dir = with_model();
    let d = dir.path();
    symlink("tip.fcl", d.join("link.fcl")).unwrap();
    fs::hard_link(d.join("tip.fcl"), d.join("hard.fcl")).unwrap();
    fs::set_permissions(d.join("tip.fcl"), fs::Permissions::from_mode(0o640)).unwrap();
    let out = fcl(d, &["fmt", "link.fcl"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        fs::symlink_metadata(d.join("link.fcl"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let formatted = fs::read_to_string(d.join("tip.fcl")).unwrap();
    assert_ne!(formatted, TIPPER, "the link's target was not formatted");
    assert_eq!(fs::read_to_string(d.join("hard.fcl")).unwrap(), formatted);
    let meta = fs::metadata(d.join("tip.fcl")).unwrap();
    assert_eq!(meta.nlink(), 2);
    assert_eq!(meta.permissions().mode() & 0o777, 0o640);
}

#[test]
fn fmt_leaves_a_read_only_file_unwritten() {
    let dir = with_model();
    let path = dir.path().join("tip.fcl");
    fs::set_permissions(&path, fs::Permissions::from_mode(0o444)).unwrap();
    refused(dir.path(), &["fmt", "tip.fcl"], "read-only");
    assert_eq!(fs::read_to_string(&path).unwrap(), TIPPER);
}

#[test]
fn convert_refuses_its_input_a_fifo_and_a_device_and_follows_links() {
    let dir = with_model();
    let d = dir.path();
    refused(d, &["convert", "tip.fcl", "./tip.fcl"], "it is the input");
    symlink("tip.fcl", d.join("alias.fcl")).unwrap();
    refused(d, &["convert", "tip.fcl", "alias.fcl"], "it is the input");
    mkfifo(&d.join("pipe.fll"));
    refused(
        d,
        &["convert", "tip.fcl", "pipe.fll"],
        "a FIFO, not a regular file",
    );
    assert!(
        fs::symlink_metadata(d.join("pipe.fll"))
            .unwrap()
            .file_type()
            .is_fifo()
    );
    symlink("/dev/null", d.join("null.fll")).unwrap();
    refused(d, &["convert", "tip.fcl", "null.fll"], "a character device");
    fs::write(d.join("real.fll"), "old").unwrap();
    symlink("real.fll", d.join("out.fll")).unwrap();
    let out = fcl(d, &["convert", "tip.fcl", "out.fll"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        fs::symlink_metadata(d.join("out.fll"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        fs::read_to_string(d.join("real.fll"))
            .unwrap()
            .contains("Engine")
    );
    assert_eq!(fs::read_to_string(d.join("tip.fcl")).unwrap(), TIPPER);
}

#[test]
fn new_files_get_the_umask_not_0600() {
    let dir = with_model();
    let d = dir.path();
    // What this process's umask (inherited by fcl) makes of 0666.
    fs::File::create(d.join("reference")).unwrap();
    let expected = fs::metadata(d.join("reference"))
        .unwrap()
        .permissions()
        .mode()
        & 0o777;
    for (args, made) in [
        (&["convert", "tip.fcl", "tip.fll"][..], "tip.fll"),
        (
            &["compile", "tip.fcl", "--target", "table", "-o", "tip.fclt"][..],
            "tip.fclt",
        ),
        (
            &["compile", "tip.fcl", "--target", "table", "-o", "tip.fclt"][..],
            "tip.csv",
        ),
    ] {
        let out = fcl(d, args);
        assert!(out.status.success(), "{args:?}: {}", stderr(&out));
        let mode = fs::metadata(d.join(made)).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, expected, "{made}");
    }
}

#[test]
fn compile_does_not_replace_the_model_or_a_fifo() {
    let dir = with_model();
    let d = dir.path();
    refused(
        d,
        &["compile", "tip.fcl", "--target", "table", "-o", "tip.fcl"],
        "it is the input",
    );
    refused(
        d,
        &["compile", "tip.fcl", "--target", "table", "-o", "tip.csv"],
        "same file",
    );
    assert_eq!(fs::read_to_string(d.join("tip.fcl")).unwrap(), TIPPER);
    mkfifo(&d.join("t.fclt"));
    refused(
        d,
        &["compile", "tip.fcl", "--target", "table", "-o", "t.fclt"],
        "a FIFO",
    );
    symlink("tip.fcl", d.join("gen.rs")).unwrap();
    refused(
        d,
        &["compile", "tip.fcl", "--target", "rust", "-o", "gen.rs"],
        "it is the input",
    );
    assert_eq!(fs::read_to_string(d.join("tip.fcl")).unwrap(), TIPPER);
}

#[test]
fn tune_compares_its_outputs_by_identity_before_tuning() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    crate::tune::short_model(d, &[]);
    let before = fs::read_to_string(d.join("short.fcl")).unwrap();
    for (args, expected) in [
        (
            &["tune", "short.fcl", "-o", "./short.fcl"][..],
            "it is the input",
        ),
        (
            &["tune", "short.fcl", "--report", "short.fcl"][..],
            "it is the input",
        ),
        (
            &["tune", "short.fcl", "-o", "x.fcl", "--report", "./x.fcl"][..],
            "twice",
        ),
    ] {
        refused(d, args, expected);
        let text = stderr(&fcl(d, args));
        assert!(
            !text.contains("scenarios"),
            "{args:?} started tuning: {text}"
        );
    }
    assert_eq!(fs::read_to_string(d.join("short.fcl")).unwrap(), before);
    assert!(!d.join("x.fcl").exists());
}

#[test]
fn every_file_a_model_reads_is_an_input_no_output_may_replace() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A road read from a CSV profile beside the model: IMPORTs are rewritten for another
    // output folder, but a profile is read as written, so `-o elsewhere/…` is refused.
    crate::tune::short_model(
        d,
        &[(
            "ROADS := (white_noise);",
            "ROADS := (white_noise, measured);",
        )],
    );
    let short = fs::read_to_string(d.join("short.fcl")).unwrap();
    let road = "ROAD measured\n  PROFILE := CSV (\"profile.csv\");\nEND_ROAD\n";
    fs::write(d.join("short.fcl"), format!("{short}\n{road}")).unwrap();
    fs::write(
        d.join("profile.csv"),
        "distance_m,height_m\n0,0\n10,0.01\n20,0\n",
    )
    .unwrap();
    fs::create_dir(d.join("elsewhere")).unwrap();
    let imported = fs::read_to_string(d.join("paper-fuzzy.fcl")).unwrap();
    for (args, expected) in [
        (
            &["tune", "short.fcl", "-o", "paper2018.fcl"][..],
            "it is the input paper2018.fcl",
        ),
        (
            &["tune", "short.fcl", "-o", "./paper-fuzzy.fcl"][..],
            "it is the input",
        ),
        (
            &[
                "tune",
                "short.fcl",
                "--report",
                "elsewhere/../paper-fuzzy-pid.fcl",
            ][..],
            "it is the input",
        ),
        (
            &["tune", "short.fcl", "-o", "elsewhere/tuned.fcl"][..],
            "the tuned model would not load (it reads",
        ),
    ] {
        refused(d, args, expected);
        let text = stderr(&fcl(d, args));
        assert!(
            !text.contains("scenarios"),
            "{args:?} started tuning: {text}"
        );
    }
    // `--in-place` rewrites the model, not an import: no hint to pass it for an import.
    let text = stderr(&fcl(d, &["tune", "short.fcl", "-o", "./paper-fuzzy.fcl"]));
    assert!(!text.contains("--in-place"), "{text}");
    assert_eq!(
        fs::read_to_string(d.join("paper-fuzzy.fcl")).unwrap(),
        imported
    );
    assert!(!d.join("elsewhere/tuned.fcl").exists());
    // `check --list-inputs` names the file and everything it imports, each once.
    let out = fcl(d, &["check", "--list-inputs", "short.fcl"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut listed: Vec<String> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| l.trim_start_matches("./").to_string())
        .collect();
    assert_eq!(listed.first().map(String::as_str), Some("short.fcl"));
    listed.sort();
    assert_eq!(
        listed,
        [
            "paper-fuzzy-pid.fcl",
            "paper-fuzzy.fcl",
            "paper2018.fcl",
            "profile.csv",
            "short.fcl"
        ]
    );
}

#[test]
fn inputs_must_be_regular_files_within_the_size_limit() {
    let dir = with_model();
    let d = dir.path();
    fs::write(d.join("zero.fcl"), "IMPORT \"/dev/zero\";\n").unwrap();
    refused(
        d,
        &["check", "zero.fcl"],
        "a character device, not a regular file",
    );
    mkfifo(&d.join("pipe.fcl"));
    refused(d, &["check", "pipe.fcl"], "a FIFO, not a regular file");
    // A sparse file: 65 MiB long, no disk blocks.
    let big = fs::File::create(d.join("big.fld")).unwrap();
    big.set_len(65 << 20).unwrap();
    refused(
        d,
        &["eval", "tip.fcl", "--data", "big.fld"],
        "larger than the 64 MiB limit on input files",
    );
    fs::rename(d.join("big.fld"), d.join("big.fcl")).unwrap();
    refused(d, &["check", "big.fcl"], "larger than the 64 MiB limit");
}

#[test]
fn runs_above_the_step_limit_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    crate::tune::short_model(d, &[("DURATION := 10 s;", "DURATION := 1e9 s;")]);
    for command in ["tune", "simulate", "analyze", "reproduce"] {
        let started = std::time::Instant::now();
        let args = [command, "short.fcl"];
        refused(d, &args, "plant steps per run, above the limit of 2e6");
        let text = stderr(&fcl(d, &args));
        assert!(text.contains("--no-step-limit"), "{text}");
        assert!(started.elapsed().as_secs() < 20, "{command} did work first");
    }
}
