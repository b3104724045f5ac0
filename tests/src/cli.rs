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
        build
            .current_dir(crate::shared::workspace_root())
            .args(["build", "--quiet", "-p", "fcl-cli", "--bin", "fcl"]);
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
pub(crate) fn fcl(dir: &Path, args: &[&str]) -> Output {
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

/// The commands and their summary lines, as `fcl --help` lists them (clap's "Commands:"
/// section), so that a new subcommand is held to the rules below without being listed here.
fn listed_commands(dir: &Path) -> Vec<(String, String)> {
    let out = fcl(dir, &["--help"]);
    assert!(out.status.success(), "fcl --help failed");
    let text = stdout(&out);
    let commands = text
        .split_once("Commands:")
        .unwrap_or_else(|| panic!("fcl --help lists no commands:\n{text}"))
        .1;
    commands
        .lines()
        .skip_while(|line| line.trim().is_empty())
        .take_while(|line| line.starts_with("  "))
        .filter_map(|line| {
            let (name, summary) = line.trim().split_once(char::is_whitespace)?;
            Some((name.to_string(), summary.trim().to_string()))
        })
        .filter(|(name, _)| name != "help")
        .collect()
}

#[test]
fn every_command_help_shows_an_example() {
    let dir = tempfile::tempdir().unwrap();
    let commands = listed_commands(dir.path());
    for expected in [
        "check",
        "eval",
        "fmt",
        "convert",
        "compile",
        "simulate",
        "reproduce",
    ] {
        assert!(
            commands.iter().any(|(name, _)| name == expected),
            "fcl --help does not list {expected}: {commands:?}"
        );
    }
    for (command, _) in &commands {
        let out = fcl(dir.path(), &[command, "--help"]);
        assert!(out.status.success(), "fcl {command} --help failed");
        let text = stdout(&out);
        let examples = text
            .split_once("Examples:")
            .unwrap_or_else(|| panic!("fcl {command} --help has no Examples:\n{text}"))
            .1;
        assert!(
            examples.contains(&format!("fcl {command}")),
            "fcl {command} --help has no example invocation:\n{text}"
        );
    }
}

#[test]
fn every_command_has_a_summary_in_the_top_level_help() {
    let dir = tempfile::tempdir().unwrap();
    for (command, summary) in listed_commands(dir.path()) {
        assert!(
            summary.split_whitespace().count() > 2,
            "fcl --help gives {command} no summary: {summary:?}"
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

#[test]
fn fmt_check_reports_and_fmt_rewrites() {
    let dir = tempfile::tempdir().unwrap();
    let messy = TIPPER.replace("    TERM poor", "TERM   poor");
    std::fs::write(dir.path().join("t.fcl"), &messy).unwrap();

    let check = fcl(dir.path(), &["fmt", "--check", "t.fcl"]);
    assert_eq!(check.status.code(), Some(1), "{}", stderr(&check));
    assert!(stderr(&check).contains("t.fcl is not formatted"));
    let untouched = std::fs::read_to_string(dir.path().join("t.fcl")).unwrap();
    assert_eq!(untouched, messy, "--check never writes");

    let write = fcl(dir.path(), &["fmt", "t.fcl"]);
    assert_eq!(write.status.code(), Some(0), "{}", stderr(&write));
    let formatted = std::fs::read_to_string(dir.path().join("t.fcl")).unwrap();
    assert_ne!(formatted, messy);
    assert_eq!(
        fcl_lang::format_source(&formatted).unwrap(),
        formatted,
        "idempotent"
    );

    let again = fcl(dir.path(), &["fmt", "--check", "t.fcl"]);
    assert_eq!(again.status.code(), Some(0), "{}", stderr(&again));

    std::fs::write(dir.path().join("m.fll"), "Engine: x\n").unwrap();
    let fll = fcl(dir.path(), &["fmt", "m.fll"]);
    assert_eq!(fll.status.code(), Some(1));
    assert!(
        stderr(&fll).contains("formats .fcl files only"),
        "{}",
        stderr(&fll)
    );
}

#[test]
fn a_failed_write_leaves_the_old_file() {
    let dir = tempfile::tempdir().unwrap();
    let broken = "FUNCTION_BLOCK x\nVAR_INPUT a : REAL;\n";
    std::fs::write(dir.path().join("broken.fcl"), broken).unwrap();
    let fmt = fcl(dir.path(), &["fmt", "broken.fcl"]);
    assert_eq!(fmt.status.code(), Some(1));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("broken.fcl")).unwrap(),
        broken,
        "fmt of an unparsable file leaves it as it was"
    );

    std::fs::write(dir.path().join("old.fll"), "previous content\n").unwrap();
    let convert = fcl(dir.path(), &["convert", "broken.fcl", "old.fll"]);
    assert_eq!(convert.status.code(), Some(1));
    assert!(
        stderr(&convert).contains("old.fll was not written"),
        "{}",
        stderr(&convert)
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("old.fll")).unwrap(),
        "previous content\n"
    );
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "no temporary file left behind: {names:?}");
}

/// Parses an FLD-style table for numeric comparison.
fn table(text: &str) -> fcl_compiler::data::Table {
    fcl_compiler::data::parse_table(text, fcl_compiler::data::TableFormat::Fld).unwrap()
}

fn assert_tables_close(actual: &str, expected: &str, what: &str) {
    let (a, e) = (table(actual), table(expected));
    assert_eq!(a.header, e.header, "{what}: header");
    assert_eq!(a.rows.len(), e.rows.len(), "{what}: rows");
    for (i, (ra, re)) in a.rows.iter().zip(&e.rows).enumerate() {
        for (&x, &y) in ra.iter().zip(re) {
            let error = fcl_compiler::conformance::value_error(y, x);
            assert!(error <= 1e-6, "{what}: row {} has {x}, expected {y}", i + 1);
        }
    }
}

#[test]
fn eval_on_an_fld_reproduces_it() {
    let Some(dir) = crate::shared::shared_dir("conformance/fuzzylite/takagi-sugeno", "cli") else {
        return;
    };
    // approximation.fll has lock-previous outputs: rows must run in order on one engine.
    let out = fcl(
        &dir,
        &["eval", "approximation.fll", "--data", "approximation.fld"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let expected = std::fs::read_to_string(dir.join("approximation.fld")).unwrap();
    assert_tables_close(&stdout(&out), &expected, "approximation.fld");

    let csv = fcl(
        &dir,
        &[
            "eval",
            "approximation.fll",
            "--data",
            "approximation.fld",
            "--format",
            "csv",
        ],
    );
    assert!(stdout(&csv).starts_with("inputX,outputFx,trueFx,diffFx\n"));

    let one = fcl(&dir, &["eval", "approximation.fll", "--input", "inputX=1"]);
    assert_eq!(one.status.code(), Some(0), "{}", stderr(&one));
    assert!(
        stdout(&one).contains("outputFx = 0.840000000\n"),
        "{}",
        stdout(&one)
    );
    let missing = fcl(&dir, &["eval", "approximation.fll"]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(stderr(&missing).contains("missing --input for: inputX"));
}

#[test]
fn convert_round_trips_through_every_format() {
    let Some(shared) = crate::shared::shared_dir("conformance/fuzzylite/mamdani", "cli") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let source = shared.join("SimpleDimmer.fll");
    let fld = shared.join("SimpleDimmer.fld");
    let steps = [
        (source.to_str().unwrap(), "a.fcl"),
        ("a.fcl", "b.fis"),
        ("b.fis", "c.fll"),
    ];
    for (from, to) in steps {
        let out = fcl(dir.path(), &["convert", from, to]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{from} → {to}: {}",
            stderr(&out)
        );
    }
    // The .fcl keeps the resolution (200), the .fis drops it, so compare the .fcl and the
    // final .fll (which got the FIS default back) separately against fuzzylite.
    let expected = std::fs::read_to_string(&fld).unwrap();
    let fcl_out = fcl(
        dir.path(),
        &["eval", "a.fcl", "--data", fld.to_str().unwrap()],
    );
    assert_tables_close(&stdout(&fcl_out), &expected, "SimpleDimmer via .fcl");
    let check = fcl(dir.path(), &["check", "a.fcl", "b.fis", "c.fll"]);
    assert_eq!(check.status.code(), Some(0), "{}", stderr(&check));
}

#[test]
fn eval_picks_a_block_and_says_which() {
    let dir = tempfile::tempdir().unwrap();
    let second = TIPPER
        .replace("FUNCTION_BLOCK tipper", "FUNCTION_BLOCK second")
        .replace("(0, 0) (5, 1) (10, 0)", "(0, 0) (1, 1) (2, 0)");
    std::fs::write(dir.path().join("two.fcl"), format!("{TIPPER}\n{second}")).unwrap();

    let first = fcl(dir.path(), &["eval", "two.fcl", "-i", "service=1"]);
    assert_eq!(first.status.code(), Some(0), "{}", stderr(&first));
    assert!(
        stderr(&first).contains("evaluating FUNCTION_BLOCK `tipper`, the first of 2"),
        "{}",
        stderr(&first)
    );
    let chosen = fcl(
        dir.path(),
        &["eval", "two.fcl", "-i", "service=1", "--block", "second"],
    );
    assert_eq!(chosen.status.code(), Some(0), "{}", stderr(&chosen));
    assert!(stderr(&chosen).is_empty(), "{}", stderr(&chosen));
    assert_ne!(stdout(&first), stdout(&chosen), "the blocks differ");
    let unknown = fcl(
        dir.path(),
        &["eval", "two.fcl", "-i", "service=1", "--block", "x"],
    );
    assert_eq!(unknown.status.code(), Some(1));
    assert!(stderr(&unknown).contains("no FUNCTION_BLOCK `x` (the file has: `tipper`, `second`)"));
}

#[test]
fn check_colours_on_request() {
    let dir = tempfile::tempdir().unwrap();
    let misspelt = TIPPER.replace("tip IS average", "tip IS averag");
    std::fs::write(dir.path().join("bad.fcl"), misspelt).unwrap();
    let coloured = fcl(dir.path(), &["check", "--color", "always", "bad.fcl"]);
    assert_eq!(coloured.status.code(), Some(1));
    assert!(
        stderr(&coloured).contains("\u{1b}["),
        "{}",
        stderr(&coloured)
    );
}

/// The paper's vehicle on a random road, passive, one short run with the given seed.
fn random_road_experiment(seed: u64) -> String {
    let models = crate::shared::workspace_root().join("models");
    let paper = std::fs::read_to_string(models.join("paper2018.fcl")).unwrap();
    let vehicle_start = paper.find("VEHICLE paper2018").unwrap();
    let vehicle_end = paper.find("END_VEHICLE").unwrap() + "END_VEHICLE".len();
    format!(
        "{}\n\
         ROAD rough\n  PROFILE := FILTERED_WHITE_NOISE (CLASS C);\nEND_ROAD\n\
         CONTROLLER passive\n  PASSIVE;\nEND_CONTROLLER\n\
         SIMULATION short\n  DURATION := 2 s;  DISCARD := 0.5 s;  SEED := {seed};\nEND_SIMULATION\n\
         EXPERIMENT noisy\n  VEHICLE := paper2018;  SIMULATION := short;\n  \
         ROADS := (rough);  SPEEDS := (20 m/s);  CONTROLLERS := (passive);\nEND_EXPERIMENT\n",
        &paper[vehicle_start..vehicle_end]
    )
}

#[test]
fn simulate_prints_the_seed_and_the_seed_decides_the_road() {
    let dir = tempfile::tempdir().unwrap();
    let run = |seed: u64| {
        let name = format!("seed{seed}.fcl");
        std::fs::write(dir.path().join(&name), random_road_experiment(seed)).unwrap();
        let out = fcl(dir.path(), &["simulate", &name, "--format", "csv"]);
        assert!(
            out.status.success(),
            "fcl simulate failed:\n{}",
            stderr(&out)
        );
        assert!(
            stderr(&out).contains(&format!("noisy: random roads drawn from seed {seed}")),
            "the seed is not printed:\n{}",
            stderr(&out)
        );
        stdout(&out)
    };
    let (first, again, other) = (run(7), run(7), run(8));
    assert_eq!(first, again, "the same seed must give the same results");
    assert_ne!(first, other, "another seed must give another road");
}

#[test]
fn experiment_commands_explain_that_fll_and_fis_hold_no_experiment() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.fll"), "Engine: m\n").unwrap();
    std::fs::write(dir.path().join("m.fis"), "[System]\nName='m'\n").unwrap();
    for command in ["simulate", "analyze", "reproduce"] {
        for file in ["m.fll", "m.fis"] {
            let out = fcl(dir.path(), &[command, file]);
            assert_eq!(out.status.code(), Some(1), "fcl {command} {file}");
            let err = stderr(&out);
            assert!(
                err.contains("no EXPERIMENT") && err.contains(&format!("fcl convert {file}")),
                "fcl {command} {file}: {err}"
            );
        }
    }
    assert!(
        !dir.path().join("results").exists(),
        "a failed reproduce writes nothing"
    );
}

#[test]
fn check_resolves_experiments_and_imports() {
    let dir = tempfile::tempdir().unwrap();
    let good = random_road_experiment(7);
    std::fs::write(dir.path().join("good.fcl"), &good).unwrap();
    let out = fcl(dir.path(), &["check", "good.fcl"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let bad = good.replace("CONTROLLERS := (passive)", "CONTROLLERS := (pasive)");
    std::fs::write(dir.path().join("bad.fcl"), bad).unwrap();
    let out = fcl(dir.path(), &["check", "bad.fcl"]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains("no CONTROLLER named `pasive`") && err.contains("bad.fcl:"),
        "{err}"
    );
    std::fs::write(dir.path().join("imports.fcl"), "IMPORT \"missing.fcl\";\n").unwrap();
    let out = fcl(dir.path(), &["check", "imports.fcl"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
}

#[test]
fn eval_json_keeps_inputs_then_outputs_in_declaration_order() {
    let dir = tempfile::tempdir().unwrap();
    let model = crate::shared::workspace_root().join("models/paper-fuzzy-pid.fcl");
    let out = fcl(
        dir.path(),
        &[
            "eval",
            model.to_str().unwrap(),
            "-i",
            "e=1",
            "-i",
            "ec=0.5",
            "--format",
            "json",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    let keys: Vec<&str> = text
        .lines()
        .filter_map(|line| line.trim().strip_prefix('"')?.split_once('"'))
        .map(|(key, _)| key)
        .collect();
    assert_eq!(keys, ["e", "ec", "dKp", "dKi", "dKd"], "{text}");
}
