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
