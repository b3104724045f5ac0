//! `--compat jfuzzylogic` and the `(* fcl: compat jfuzzylogic *)` comment, through the
//! `fcl` binary Cargo built for this test: `eval` and `check` read a `.fcl` file's `COSINE
//! net_max offset` as jFuzzyLogic defines it when asked by either, and as fuzzylite's
//! `Cosine center width` otherwise; `check` of an experiment file (which goes through the
//! experiment loader, as `simulate` and `tune` do) honours the comment too. `compile
//! --compat fuzzylite8` generates pyfuzzylite 8's exact firing (`GENERAL_EXACT`) and says
//! so in the header; the activations it does not generate are refused by name.

use std::path::Path;
use std::process::{Command, Output};

/// `x` has one term, `COSINE 2 5`; `y` is the degree of `x IS c` (COGS of the singletons 1
/// and 0 under `c` and `NOT c`). jFuzzyLogic's `MembershipFunctionCosine` is
/// `(cos(π (x − offset) / net_max) + 1) / 2` on `|x − offset| ≤ net_max`: at x = 6 that
/// is `(cos(π/2) + 1) / 2 = 0.5`. fuzzylite's `Cosine 2 5` (width 5 around 2) is 0 there.
const MODEL: &str = "FUNCTION_BLOCK b
VAR_INPUT x : REAL; END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY x RANGE := (0 .. 10); TERM c := COSINE 2 5; END_FUZZIFY
DEFUZZIFY y RANGE := (0 .. 1); TERM one := 1; TERM zero := 0; METHOD : COGS; DEFAULT := 0;
END_DEFUZZIFY
RULEBLOCK r AND : MIN; ACT : MIN; ACCU : MAX;
  RULE 1 : IF x IS c THEN y IS one;
  RULE 2 : IF x IS NOT c THEN y IS zero;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

const DECLARATION: &str = "(* fcl: compat jfuzzylogic *)\n";

fn fcl(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fcl"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the fcl binary runs")
}

/// `fcl eval FILE -i x=6 EXTRA...`: the `y = ...` line.
fn eval_y(dir: &Path, file: &str, extra: &[&str]) -> String {
    let mut args = vec!["eval", file, "-i", "x=6"];
    args.extend_from_slice(extra);
    let out = fcl(dir, &args);
    assert!(out.status.success(), "{args:?}: {out:?}");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    stdout
        .lines()
        .find(|l| l.starts_with("y = "))
        .unwrap_or_else(|| panic!("no y in {stdout}"))
        .to_string()
}

#[test]
fn eval_reads_jfuzzylogics_cosine_with_the_flag_or_the_comment() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    std::fs::write(dir.join("plain.fcl"), MODEL).unwrap();
    std::fs::write(dir.join("declared.fcl"), format!("{DECLARATION}{MODEL}")).unwrap();
    let (jfuzzylogic, fuzzylite) = ("y = 0.500000000", "y = 0.000000000");
    assert_eq!(eval_y(dir, "plain.fcl", &[]), fuzzylite);
    assert_eq!(
        eval_y(dir, "plain.fcl", &["--compat", "jfuzzylogic"]),
        jfuzzylogic
    );
    assert_eq!(eval_y(dir, "declared.fcl", &[]), jfuzzylogic);
    // The flag is for .fcl models only.
    let out = fcl(
        dir,
        &["eval", "plain.fcl", "-i", "x=6", "--compat", "fuzzylite8"],
    );
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("--compat fuzzylite8 is for .fll models"),
        "{stderr}"
    );
}

/// `COSINE 20 5` read as fuzzylite's peaks at 20, outside the range 0 .. 10 (a
/// `term-outside-range` warning); read as jFuzzyLogic's it is half-width 20 around 5.
#[test]
fn check_reads_jfuzzylogics_cosine_with_the_flag_or_the_comment() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    let model = MODEL.replace("COSINE 2 5", "COSINE 20 5");
    std::fs::write(dir.join("plain.fcl"), &model).unwrap();
    std::fs::write(dir.join("declared.fcl"), format!("{DECLARATION}{model}")).unwrap();
    let check = |args: &[&str]| {
        let out = fcl(dir, args);
        assert!(out.status.success(), "{args:?}: {out:?}");
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let plain = check(&["check", "plain.fcl"]);
    assert!(
        plain.contains("warning[term-outside-range]") && plain.contains("1 warning"),
        "{plain}"
    );
    for args in [
        &["check", "--compat", "jfuzzylogic", "plain.fcl"][..],
        &["check", "declared.fcl"][..],
    ] {
        let stderr = check(args);
        assert!(
            !stderr.contains("term-outside-range") && stderr.contains("0 warnings"),
            "{args:?}: {stderr}"
        );
    }
}

/// An experiment file (a VEHICLE block makes it one) is checked by the experiment loader,
/// the one `simulate`, `analyze` and `tune` use: the comment reaches it too.
#[test]
fn the_experiment_loader_honours_the_comment() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    let model = MODEL.replace("COSINE 2 5", "COSINE 20 5");
    let program = format!("{model}\nVEHICLE car\n  SPRUNG_MASS := 1000 kg;\nEND_VEHICLE\n");
    std::fs::write(dir.join("plain.fcl"), &program).unwrap();
    std::fs::write(dir.join("declared.fcl"), format!("{DECLARATION}{program}")).unwrap();
    let stderr = |file: &str| {
        let out = fcl(dir, &["check", file]);
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let plain = stderr("plain.fcl");
    let declared = stderr("declared.fcl");
    assert!(plain.contains("warning[term-outside-range]"), "{plain}");
    assert!(!declared.contains("term-outside-range"), "{declared}");
}

/// A fuzzylite rule block under `ACTIVATION`, one input of two ramps, one sampled
/// centroid.
fn fll_model(activation: &str) -> String {
    format!(
        "Engine: m
InputVariable: x
  enabled: true
  range: 0 1
  lock-range: false
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: y
  enabled: true
  range: 0 1
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: 0
  lock-previous: false
  term: lo Triangle 0 0.25 0.5
  term: hi Triangle 0.5 0.75 1
RuleBlock: r
  enabled: true
  conjunction: none
  disjunction: none
  implication: Minimum
  activation: {activation}
  rule: if x is lo then y is lo
  rule: if x is hi then y is hi
"
    )
}

/// `fcl compile m.fll --compat fuzzylite8 --target c` writes the module (it used to refuse
/// every model read so): the header's options line states the flag and the rules fire by
/// the exact test; read as fuzzylite 6 (the default) they fire by the tolerant one.
#[test]
fn compile_generates_fuzzylite8_exact_firing_and_the_header_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    std::fs::write(dir.join("m.fll"), fll_model("General")).unwrap();
    let out = fcl(
        dir,
        &[
            "compile",
            "m.fll",
            "--compat",
            "fuzzylite8",
            "--target",
            "c",
            "-o",
            "eight",
        ],
    );
    assert!(out.status.success(), "{out:?}");
    let header = std::fs::read_to_string(dir.join("eight/m.h")).unwrap();
    assert!(
        header.contains("// options: --target c --strategy exact --float f64 --compat fuzzylite8"),
        "{header:.600}"
    );
    let source = std::fs::read_to_string(dir.join("eight/m.c")).unwrap();
    assert!(source.contains("if (rt_fires_exact(d))"), "{source}");
    assert!(!source.contains("rt_fires("), "{source}");
    let out = fcl(dir, &["compile", "m.fll", "--target", "c", "-o", "six"]);
    assert!(out.status.success(), "{out:?}");
    let header = std::fs::read_to_string(dir.join("six/m.h")).unwrap();
    assert!(!header.contains("--compat"), "{header:.600}");
    let source = std::fs::read_to_string(dir.join("six/m.c")).unwrap();
    assert!(source.contains("if (rt_fires(d))"), "{source}");
    assert!(!source.contains("rt_fires_exact"), "{source}");
}

/// The activations the backends do not generate are refused by name, with the ones they
/// do, and nothing is written.
#[test]
fn compile_refuses_other_activations_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let dir = dir.path();
    for (activation, name) in [
        ("Proportional", "Proportional"),
        ("Highest 1", "Highest"),
        ("Threshold >= 0.5", "Threshold"),
    ] {
        std::fs::write(dir.join("m.fll"), fll_model(activation)).unwrap();
        for target in ["rust", "c"] {
            let out = fcl(
                dir,
                &[
                    "compile",
                    "m.fll",
                    "--compat",
                    "fuzzylite8",
                    "--target",
                    target,
                    "-o",
                    "gen",
                ],
            );
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(!out.status.success(), "{activation} {target}: {stderr}");
            assert!(
                stderr.contains(&format!(
                    "rule block `r`: activation {name} (generated: General, and GeneralExact, \
                     pyfuzzylite 8's General)"
                )),
                "{activation} {target}: {stderr}"
            );
        }
    }
    assert!(!dir.join("gen").exists() && !dir.join("gen.rs").exists());
}
