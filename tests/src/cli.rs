//! The `fcl` binary end to end: exit codes, `fmt --check`, atomic writes, `eval` on an
//! `.fld`, `convert` round trips.
//!
//! The binary belongs to another package, so Cargo does not build it for this test
//! binary. The first test to need it runs `cargo build --bin fcl` once, with the same
//! profile as this test executable (a no-op when it is up to date), and then runs
//! `target/<profile>/fcl`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The path of a freshly built `fcl` binary.
fn fcl_binary() -> &'static Path {
    static BINARY: OnceLock<PathBuf> = OnceLock::new();
    BINARY.get_or_init(|| {
        // This executable is target/<profile>/deps/tests-<hash>.
        let exe = std::env::current_exe().expect("the test executable has a path");
        let profile_dir = exe
            .parent()
            .and_then(Path::parent)
            .expect("the test executable lives in target/<profile>/deps");
        let release = profile_dir.file_name().is_some_and(|n| n == "release");
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let mut build = Command::new(cargo);
        build.current_dir(crate::shared::workspace_root()).args([
            "build",
            "--quiet",
            "-p",
            "fcl-compiler",
            "--bin",
            "fcl",
        ]);
        if release {
            build.arg("--release");
        }
        let target_dir = profile_dir.parent().expect("target/<profile> has a parent");
        build.env("CARGO_TARGET_DIR", target_dir);
        let status = build.status().expect("cargo runs");
        assert!(status.success(), "building the fcl binary failed");
        let binary = profile_dir.join(format!("fcl{}", std::env::consts::EXE_SUFFIX));
        assert!(binary.is_file(), "{} was not built", binary.display());
        binary
    })
}

/// Runs `fcl args...` in `dir`.
fn fcl(dir: &Path, args: &[&str]) -> Output {
    Command::new(fcl_binary())
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the fcl binary runs")
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn every_command_help_shows_an_example() {
    let dir = tempfile::tempdir().unwrap();
    for command in ["check", "eval", "fmt", "convert", "conformance"] {
        let out = fcl(dir.path(), &[command, "--help"]);
        assert!(out.status.success(), "fcl {command} --help failed");
        let text = stdout(&out);
        assert!(
            text.contains(&format!("fcl {command} ")),
            "fcl {command} --help has no example:\n{text}"
        );
    }
}

#[test]
fn eval_rejects_a_malformed_input_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let out = fcl(dir.path(), &["eval", "x.fll", "--input", "service"]);
    assert_eq!(out.status.code(), Some(2), "clap usage errors exit with 2");
    assert!(
        stderr(&out).contains("is not NAME=VALUE"),
        "{}",
        stderr(&out)
    );
}

/// A small valid model in jFuzzyLogic's dialect.
const TIPPER: &str = "\
FUNCTION_BLOCK tipper
VAR_INPUT
    service : REAL;
END_VAR
VAR_OUTPUT
    tip : REAL;
END_VAR
FUZZIFY service
    TERM poor := (0, 1) (4, 0);
    TERM good := (1, 0) (4, 1) (6, 1) (9, 0);
END_FUZZIFY
DEFUZZIFY tip
    TERM cheap := (0, 0) (5, 1) (10, 0);
    TERM average := (10, 0) (15, 1) (20, 0);
    METHOD : COG;
    DEFAULT := 0;
    RANGE := (0 .. 30);
END_DEFUZZIFY
RULEBLOCK No1
    AND : MIN;
    ACT : MIN;
    ACCU : MAX;
    RULE 1 : IF service IS poor THEN tip IS cheap;
    RULE 2 : IF service IS good THEN tip IS average;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

#[test]
fn check_exit_codes() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("good.fcl"), TIPPER).unwrap();
    let misspelt = TIPPER.replace("tip IS average", "tip IS averag");
    std::fs::write(dir.path().join("bad.fcl"), misspelt).unwrap();
    std::fs::write(dir.path().join("broken.fcl"), "FUNCTION_BLOCK x VAR_INPUT").unwrap();

    let good = fcl(dir.path(), &["check", "good.fcl"]);
    assert_eq!(good.status.code(), Some(0), "{}", stderr(&good));

    let bad = fcl(dir.path(), &["check", "good.fcl", "bad.fcl"]);
    assert_eq!(bad.status.code(), Some(1));
    let text = stderr(&bad);
    assert!(
        text.contains("bad.fcl:"),
        "diagnostic names the file:\n{text}"
    );
    assert!(
        text.contains("averag"),
        "diagnostic shows the line:\n{text}"
    );
    assert!(
        !text.contains("\u{1b}["),
        "no colour when stderr is not a terminal"
    );

    let broken = fcl(dir.path(), &["check", "broken.fcl"]);
    assert_eq!(broken.status.code(), Some(1));
    assert!(stderr(&broken).contains("syntax"), "{}", stderr(&broken));

    let missing = fcl(dir.path(), &["check", "nowhere.fcl"]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(stderr(&missing).contains("cannot read nowhere.fcl"));

    let unknown = fcl(dir.path(), &["check", "good.txt"]);
    assert_eq!(unknown.status.code(), Some(1));
}
