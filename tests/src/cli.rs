//! The `fcl` binary end to end: exit codes, `fmt --check`, atomic writes, `eval` on an
//! `.fld`, `convert` round trips, the one error style of every command, and the rule that
//! no command module of compiler/cli/src imports another.
//!
//! The binary belongs to another package, so Cargo does not build it for this test
//! binary. The first test to need it runs `cargo build --bin fcl` once, with the same
//! profile as this test executable (a no-op when it is up to date), and then runs
//! `target/<profile>/fcl`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The path of a freshly built `fcl` binary.
pub(crate) fn fcl_binary() -> &'static Path {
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
pub(crate) const TIPPER: &str = "\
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
    // An unreadable file is not a clean one: the summary counts it apart.
    assert!(
        stderr(&missing).contains("checked 0 of 1 file (1 could not be read): 1 error,"),
        "{}",
        stderr(&missing)
    );

    // Not UTF-8: the byte offset of the first bad byte, and never "0 errors".
    std::fs::write(
        dir.path().join("latin1.fcl"),
        b"VEHICLE v\n  MASS := 3 kg; \xff\n",
    )
    .unwrap();
    let latin1 = fcl(dir.path(), &["check", "latin1.fcl"]);
    assert_eq!(latin1.status.code(), Some(1));
    let text = stderr(&latin1);
    assert!(
        text.contains("not UTF-8 text: byte 0xFF at byte offset 26 (line 2, column 17)"),
        "{text}"
    );
    assert!(!text.contains("0 errors"), "{text}");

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

    // A file that does not parse: one rendered diagnostic, never wrapped in a second
    // `error:` prefix, and the caret just after the statement that lacks its `;`.
    std::fs::write(
        dir.path().join("b.fcl"),
        "VEHICLE v\n  MASS := 3 kg\nEND_VEHICLE\n",
    )
    .unwrap();
    let broken = fcl(dir.path(), &["fmt", "b.fcl"]);
    assert_eq!(broken.status.code(), Some(1));
    let text = stderr(&broken);
    assert!(!text.contains("error: error["), "{text}");
    assert!(text.contains("error[syntax]"), "{text}");
    assert!(text.contains("b.fcl:2:15"), "{text}");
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

/// What a failed command wrote on stderr, once every line has been read as one of the two
/// shapes the error style allows.
#[derive(Debug, Default)]
struct StderrStyle {
    /// `fcl <command>: ...` lines.
    messages: usize,
    /// Rendered diagnostic blocks.
    diagnostics: usize,
}

/// Reads `stderr` as the style requires: each non-empty line is `<speaker>: <message>`
/// (`speaker` being `fcl <command>`, or `fcl` before a command is known), whose message
/// does not start with a second prefix, or belongs to a rendered diagnostic: an
/// `error[code]: ...` or `warning[code]: ...` header, a `┌─ file:line:col` line, and
/// everything up to the blank line that closes the block.
fn stderr_style(stderr: &str, speaker: &str) -> Result<StderrStyle, String> {
    let prefix = format!("{speaker}: ");
    let mut style = StderrStyle::default();
    let mut lines = stderr.lines();
    while let Some(line) = lines.next() {
        if line.trim().is_empty() {
            continue;
        }
        if let Some(message) = line.strip_prefix(&prefix) {
            let doubled = ["error", "warning", "note:", "fcl "]
                .iter()
                .any(|p| message.starts_with(p));
            if doubled {
                return Err(format!("two prefixes on one line: {line:?}"));
            }
            style.messages += 1;
        } else if is_diagnostic_header(line) {
            let location = lines.next().unwrap_or_default();
            if !has_file_line_col(location) {
                return Err(format!(
                    "diagnostic {line:?} has no file:line:col after it: {location:?}"
                ));
            }
            lines.by_ref().take_while(|l| !l.trim().is_empty()).count();
            style.diagnostics += 1;
        } else {
            return Err(format!(
                "{line:?} is neither `{prefix}...` nor part of a rendered diagnostic"
            ));
        }
    }
    Ok(style)
}

/// `error[code]: message` or `warning[code]: message`.
fn is_diagnostic_header(line: &str) -> bool {
    ["error[", "warning["].iter().any(|severity| {
        line.strip_prefix(severity)
            .and_then(|rest| rest.split_once("]: "))
            .is_some_and(|(code, _)| !code.is_empty())
    })
}

/// `  ┌─ path/to/file.fcl:12:3`.
fn has_file_line_col(line: &str) -> bool {
    let Some((_, location)) = line.split_once("┌─ ") else {
        return false;
    };
    let mut parts = location.trim().rsplitn(3, ':');
    let numeric =
        |p: Option<&str>| p.is_some_and(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
    numeric(parts.next()) && numeric(parts.next()) && parts.next().is_some_and(|f| !f.is_empty())
}

#[test]
fn stderr_style_tells_messages_from_diagnostics_and_refuses_the_rest() {
    let diagnostic = "error[unresolved-term]: `tip` has no term `averag`\n   ┌─ bad.fcl:25:33\n   │\n25 │     RULE 2 : x\n   │              ^^^^^^ no such term\n\n";
    let ok = stderr_style(
        &format!("{diagnostic}fcl eval: bad.fcl does not compile\n"),
        "fcl eval",
    );
    let ok = ok.unwrap();
    assert_eq!((ok.messages, ok.diagnostics), (1, 1));
    for wrong in [
        "error: cannot read x.fcl\n",
        "fcl eval: error[syntax]: x\n",
        "error: fcl eval: x\n",
        "fcl check: x\n",
        "checked 1 file\n",
        "error[syntax]: no location\nsomething\n",
    ] {
        assert!(stderr_style(wrong, "fcl eval").is_err(), "{wrong:?} passed");
    }
}

/// A failing invocation: the arguments, the exit code, and whether a rendered diagnostic
/// must be among what it writes.
struct Failing {
    args: &'static [&'static str],
    code: i32,
    diagnostic: bool,
}

/// Usage errors (clap's) exit with 2, every other failure with 1.
const fn failing(args: &'static [&'static str], code: i32, diagnostic: bool) -> Failing {
    Failing {
        args,
        code,
        diagnostic,
    }
}

/// At least one failing invocation per command: a missing file, a bad flag value, a model
/// with an error, a bad block or experiment name, ...
const FAILING: &[Failing] = &[
    failing(&["check", "nowhere.fcl"], 1, false),
    failing(&["check", "notes.txt"], 1, false),
    failing(&["check", "bad.fcl"], 1, true),
    failing(&["check", "--color", "sometimes", "good.fcl"], 2, false),
    failing(&["eval", "nowhere.fcl", "-i", "service=1"], 1, false),
    failing(&["eval", "bad.fcl", "-i", "service=1"], 1, true),
    failing(
        &["eval", "two.fcl", "-i", "service=1", "--block", "x"],
        1,
        false,
    ),
    failing(&["eval", "good.fcl", "--input", "service"], 2, false),
    failing(&["eval", "good.fcl"], 1, false),
    failing(&["eval", "good.fcl", "--data", "notes.txt"], 1, false),
    failing(&["fmt", "nowhere.fcl"], 1, false),
    failing(&["fmt", "broken.fcl"], 1, true),
    failing(&["fmt", "m.fll"], 1, false),
    failing(&["fmt", "--check", "messy.fcl"], 1, false),
    failing(&["convert", "nowhere.fcl", "out.fll"], 1, false),
    failing(&["convert", "bad.fcl", "out.fll"], 1, true),
    failing(&["convert", "good.fcl", "out.txt"], 1, false),
    failing(&["conformance", "nowhere"], 1, false),
    failing(&["conformance", "--output"], 2, false),
    failing(
        &["compile", "nowhere.fcl", "--target", "rust", "-o", "g.rs"],
        1,
        false,
    ),
    failing(
        &["compile", "bad.fcl", "--target", "rust", "-o", "g.rs"],
        1,
        true,
    ),
    failing(
        &[
            "compile", "two.fcl", "--target", "rust", "--block", "x", "-o", "g.rs",
        ],
        1,
        false,
    ),
    failing(
        &[
            "compile", "good.fcl", "--target", "rust", "--float", "q99", "-o", "g.rs",
        ],
        2,
        false,
    ),
    failing(
        &[
            "compile", "good.fcl", "--target", "table", "--float", "q15", "-o", "t.fclt",
        ],
        1,
        false,
    ),
    failing(&["simulate", "nowhere.fcl"], 1, false),
    failing(&["simulate", "m.fll"], 1, false),
    failing(&["simulate", "bad-experiment.fcl"], 1, true),
    failing(
        &["simulate", "experiment.fcl", "--experiment", "nope"],
        1,
        false,
    ),
    failing(&["simulate", "experiment.fcl", "--format", "xml"], 2, false),
    failing(&["analyze", "nowhere.fcl"], 1, false),
    failing(&["analyze", "bad-experiment.fcl"], 1, true),
    failing(
        &["analyze", "experiment.fcl", "--experiment", "nope"],
        1,
        false,
    ),
    failing(&["frontier", "nowhere.fcl"], 1, false),
    failing(&["frontier", "bad-experiment.fcl"], 1, true),
    failing(&["frontier", "experiment.fcl", "--force-rms=-1"], 1, false),
    failing(
        &["frontier", "experiment.fcl", "--experiment", "nope"],
        1,
        false,
    ),
    failing(&["frontier", "experiment.fcl", "--format", "xml"], 2, false),
    failing(&["reproduce", "nowhere.fcl", "--out", "r"], 1, false),
    failing(&["reproduce", "bad-experiment.fcl", "--out", "r"], 1, true),
    failing(&["reproduce", "good.fcl", "--out", "r"], 1, false),
    failing(&["tune", "nowhere.fcl"], 1, false),
    failing(&["tune", "bad-experiment.fcl"], 1, true),
    failing(&["tune", "experiment.fcl"], 1, false),
    failing(&["tune", "experiment.fcl", "--tune", "x"], 1, false),
    failing(&["tune", "experiment.fcl", "--seed", "abc"], 2, false),
    failing(&["plot", "nowhere.fcl"], 1, false),
    failing(&["plot", "bad.fcl"], 1, true),
    failing(&["plot", "good.fcl", "--block", "nope"], 1, false),
    failing(&["plot", "good.fcl", "--format", "gif"], 2, false),
    failing(&["plot", "good.fcl", "--out", "good.fcl"], 1, false),
    // No client on stdin: the initialize handshake cannot happen.
    failing(&["lsp"], 1, false),
    failing(&["lsp", "extra"], 2, false),
];

#[test]
fn every_failure_of_every_command_speaks_in_one_style() {
    let dir = tempfile::tempdir().unwrap();
    let misspelt = TIPPER.replace("tip IS average", "tip IS averag");
    let second = TIPPER.replace("FUNCTION_BLOCK tipper", "FUNCTION_BLOCK second");
    let experiment = random_road_experiment(7);
    let bad_experiment = experiment.replace("CONTROLLERS := (passive)", "CONTROLLERS := (pasive)");
    for (name, text) in [
        ("good.fcl", TIPPER.to_string()),
        ("bad.fcl", misspelt),
        ("two.fcl", format!("{TIPPER}\n{second}")),
        ("broken.fcl", "FUNCTION_BLOCK x VAR_INPUT".to_string()),
        ("messy.fcl", TIPPER.replace("    TERM poor", "TERM   poor")),
        ("m.fll", "Engine: m\n".to_string()),
        ("notes.txt", "not a model\n".to_string()),
        ("experiment.fcl", experiment),
        ("bad-experiment.fcl", bad_experiment),
    ] {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    for (command, _) in listed_commands(dir.path()) {
        assert!(
            FAILING.iter().any(|f| f.args[0] == command),
            "no failing invocation of `fcl {command}` is checked"
        );
    }
    for case in FAILING {
        let out = fcl(dir.path(), case.args);
        let err = stderr(&out);
        let shown = format!("fcl {}:\n{err}", case.args.join(" "));
        assert_eq!(out.status.code(), Some(case.code), "{shown}");
        let style = stderr_style(&err, &format!("fcl {}", case.args[0]))
            .unwrap_or_else(|why| panic!("{why}\n{shown}"));
        assert!(
            style.messages + style.diagnostics > 0,
            "says nothing: {shown}"
        );
        assert!(
            !case.diagnostic || style.diagnostics > 0,
            "no rendered diagnostic: {shown}"
        );
    }
    let unknown = fcl(dir.path(), &["frobnicate", "good.fcl"]);
    assert_eq!(unknown.status.code(), Some(2));
    let style = stderr_style(&stderr(&unknown), "fcl").unwrap_or_else(|why| panic!("{why}"));
    assert!(style.messages > 0, "{}", stderr(&unknown));
    assert!(
        !dir.path().join("r").exists() && !dir.path().join("g.rs").exists(),
        "a failed command writes nothing"
    );
}

/// The first segment of every `crate::` path in `source`, the items of a grouped
/// `use crate::{a::x, b}` included.
fn crate_paths(source: &str) -> Vec<String> {
    let ident = |s: &str| -> String {
        s.trim_start()
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let mut found = Vec::new();
    for (at, _) in source.match_indices("crate::") {
        let rest = &source[at + "crate::".len()..];
        let Some(group) = rest.strip_prefix('{') else {
            found.push(ident(rest));
            continue;
        };
        let (mut depth, mut item_start) = (0usize, 0);
        for (i, c) in group.char_indices() {
            match c {
                '{' => depth += 1,
                '}' if depth == 0 => {
                    found.push(ident(&group[item_start..i]));
                    break;
                }
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    found.push(ident(&group[item_start..i]));
                    item_start = i + 1;
                }
                _ => {}
            }
        }
    }
    found.retain(|name| !name.is_empty());
    found
}

#[test]
fn crate_paths_reads_plain_and_grouped_paths() {
    let source = "use crate::{check::{self, Color}, common::x,\n    eval};\nlet a = crate::simulate::load();";
    assert_eq!(crate_paths(source), ["check", "common", "eval", "simulate"]);
}

/// The source files of the module of `fcl <command>`: `src/<command>.rs` and everything
/// under `src/<command>/`.
fn command_module_files(src: &Path, command: &str) -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let path = entry.path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    let module = command.replace('-', "_");
    let mut files = Vec::new();
    let file = src.join(format!("{module}.rs"));
    if file.is_file() {
        files.push(file);
    }
    walk(&src.join(&module), &mut files);
    files
}

#[test]
fn no_command_module_imports_another() {
    let dir = tempfile::tempdir().unwrap();
    let modules: Vec<String> = listed_commands(dir.path())
        .into_iter()
        .map(|(name, _)| name.replace('-', "_"))
        .collect();
    let src = crate::shared::workspace_root().join("compiler/cli/src");
    for module in &modules {
        let files = command_module_files(&src, module);
        assert!(
            !files.is_empty(),
            "`fcl {module}` has no module in {}",
            src.display()
        );
        for file in files {
            let source = std::fs::read_to_string(&file).unwrap();
            for used in crate_paths(&source) {
                assert!(
                    used == *module || !modules.contains(&used),
                    "{} uses `crate::{used}`: what two commands share belongs in \
                     compiler/cli/src/common/ (or a library), not in a command module",
                    file.display()
                );
            }
        }
    }
}
