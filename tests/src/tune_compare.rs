//! COMPARE blocks: several TUNE blocks tuned under one set of rules (models/
//! paper2018-compare.fcl), their diagnostics, and a short end-to-end comparison through
//! `fcl tune` (multi-start, a nested start, validation on fresh roads, the report).

use fcl_experiment::SourceLoader;

use crate::tune::{Models, edited, rendered};

fn compare_text() -> String {
    Models
        .load("paper2018-compare.fcl")
        .expect("models/paper2018-compare.fcl")
}

#[test]
fn the_compare_block_gives_every_tune_the_same_rules() {
    let loaded = fcl_tune::load_all("paper2018-compare.fcl", &compare_text(), &Models)
        .unwrap_or_else(|f| panic!("{}", rendered(&f)));
    let [c] = &loaded.comparisons[..] else {
        panic!("one COMPARE block")
    };
    assert_eq!(c.name, "equal_effort");
    assert_eq!(c.starts, 2);
    let names: Vec<&str> = c
        .tunes
        .iter()
        .map(|&t| loaded.tunes[t].name.as_str())
        .collect();
    assert_eq!(
        names,
        [
            "pid_tune",
            "skyhook_tune",
            "fuzzy_pd_tune",
            "fuzzy_pid_tune",
            "table_tune"
        ]
    );
    assert_eq!(c.start_from, [None, None, None, Some(0), Some(3)]);
    // The table search runs at the fuzzy-PID's gains, located in its own controller.
    let gains: Vec<&str> = c.gains[4].iter().map(|g| g.path.as_str()).collect();
    assert_eq!(gains.len(), 8);
    assert_eq!(gains[0], "cmp_table_fuzzy_pid.KP");
    assert!(c.gains[..4].iter().all(Vec::is_empty));
    let table = loaded.tunes[c.tunes[4]].rule_table.as_ref().unwrap();
    assert_eq!(table.edit.cells.len(), 147);
    assert_eq!(table.evaluations, 150);
    let first = &loaded.tunes[c.tunes[0]];
    for &t in &c.tunes {
        let t = &loaded.tunes[t];
        assert_eq!(t.experiment.name, "compare_runs");
        assert_eq!(t.seeds, [2018, 2019]);
        assert_eq!(t.goal, first.goal);
        assert_eq!(t.constraints, first.constraints);
        assert_eq!(t.constraints.len(), 2);
        assert_eq!(t.settings.max_iterations, 12);
        assert_eq!(t.lq_force_rms, Some(2000.0));
    }
    // Each varies all of its own gains.
    let counts: Vec<usize> = c
        .tunes
        .iter()
        .map(|&t| loaded.tunes[t].parameters.len())
        .collect();
    assert_eq!(counts, [3, 1, 3, 8, 0]);
    assert!(c.validation_seeds.iter().all(|s| !first.seeds.contains(s)));
    assert_eq!(c.validation_duration, 120.0);
}

#[test]
fn each_compare_diagnostic_renders() {
    let cases: &[(&str, &str, &str, &str)] = &[
        (
            "unknown_tune",
            "unresolved-name",
            "TUNES := (pid_tune,",
            "TUNES := (pid_tun,",
        ),
        (
            "listed_twice",
            "compare-tunes",
            "TUNES := (pid_tune,",
            "TUNES := (pid_tune, pid_tune,",
        ),
        (
            "validation_seed",
            "compare-tunes",
            "VALIDATION_SEEDS := (3001,",
            "VALIDATION_SEEDS := (2019,",
        ),
        (
            "start_order",
            "compare-start",
            "START fuzzy_pid_tune FROM pid_tune;",
            "START pid_tune FROM fuzzy_pid_tune;",
        ),
        (
            "start_name",
            "compare-start",
            "START fuzzy_pid_tune FROM pid_tune;",
            "START fuzzy_pid_tune FROM pid_tun;",
        ),
        (
            "start_form",
            "compare-start",
            "START fuzzy_pid_tune FROM pid_tune;",
            "START fuzzy_pid_tune pid_tune;",
        ),
        (
            "shared_key_set_again",
            "duplicate-key",
            "TUNE skyhook_tune\n",
            "TUNE skyhook_tune\n  MAX_ITERATIONS := 3;\n",
        ),
        ("unknown_key", "unknown-key", "STARTS := 2;", "STRATS := 2;"),
        (
            "search_key_shared",
            "conflicting-keys",
            "STARTS := 2;",
            "STARTS := 2;  EVALUATIONS := 10;",
        ),
        (
            "starts_zero",
            "out-of-range",
            "STARTS := 2;",
            "STARTS := 0;",
        ),
    ];
    // A nested start from a rule-table search, which tunes no numbers to hand on.
    let from_table = edited(
        &compare_text(),
        &[
            (
                "fuzzy_pid_tune, table_tune);",
                "table_tune, fuzzy_pid_tune);",
            ),
            (
                "START fuzzy_pid_tune FROM pid_tune;\n  START table_tune FROM fuzzy_pid_tune;",
                "START fuzzy_pid_tune FROM table_tune;",
            ),
        ],
    );
    let Err(f) = fcl_tune::load_all("paper2018-compare.fcl", &from_table, &Models) else {
        panic!("start_from_table: no error")
    };
    let text = rendered(&f);
    assert_eq!(text.matches("[compare-start]").count(), 1, "{text}");
    insta::assert_snapshot!("compare_start_from_table", text);
    for (name, code, from, to) in cases {
        let source = edited(&compare_text(), &[(from, to)]);
        let files = match fcl_tune::load_all("paper2018-compare.fcl", &source, &Models) {
            Ok(_) => panic!("{name}: no error"),
            Err(f) => f,
        };
        let text = rendered(&files);
        assert!(text.contains(&format!("[{code}]")), "{name}:\n{text}");
        // A shared item's error is reported once, not once per TUNE block.
        assert_eq!(
            text.matches(&format!("[{code}]")).count(),
            1,
            "{name}:\n{text}"
        );
        insta::assert_snapshot!(format!("compare_{name}"), text);
    }
}

/// The comparison model cut to a CI-sized run: PID and fuzzy-PID only, one speed and one
/// seed of 3 s, two iterations, two starts, three validation seeds of 4 s.
fn short_compare(dir: &std::path::Path) {
    for imported in ["paper2018.fcl", "paper-fuzzy-pid.fcl", "paper-fuzzy.fcl"] {
        std::fs::write(dir.join(imported), Models.load(imported).unwrap()).unwrap();
    }
    let text = edited(
        &compare_text(),
        &[
            ("SPEEDS := (20 m/s, 30 m/s);", "SPEEDS := (20 m/s);"),
            (
                "DURATION := 30 s;  DISCARD := 5 s;",
                "DURATION := 3 s;  DISCARD := 1 s;",
            ),
            (
                "TUNES := (pid_tune, skyhook_tune, fuzzy_pd_tune, fuzzy_pid_tune, table_tune);",
                "TUNES := (pid_tune, fuzzy_pid_tune, table_tune);",
            ),
            ("EVALUATIONS := 150;", "EVALUATIONS := 4;"),
            ("SEEDS := (2018, 2019);", "SEEDS := (2018);"),
            ("MAX_ITERATIONS := 12;", "MAX_ITERATIONS := 2;"),
            (
                "VALIDATION_SEEDS := (3001, 3002, 3003, 3004, 3005, 3006, 3007, 3008);",
                "VALIDATION_SEEDS := (3001, 3002, 3003);",
            ),
            (
                "VALIDATION_DURATION := 120 s;",
                "VALIDATION_DURATION := 4 s;",
            ),
        ],
    );
    // The TUNE blocks no longer compared would lack the shared rules.
    let mut text = text;
    for unused in ["TUNE skyhook_tune", "TUNE fuzzy_pd_tune"] {
        let start = text.find(unused).unwrap();
        let end = start + text[start..].find("END_TUNE\n").unwrap() + "END_TUNE\n".len();
        text.replace_range(start..end, "");
    }
    std::fs::write(dir.join("short-compare.fcl"), text).unwrap();
}

#[test]
fn fcl_tune_compares_controllers_with_nested_starts_and_validates_them() {
    let dir = tempfile::tempdir().unwrap();
    short_compare(dir.path());
    std::fs::create_dir(dir.path().join("out")).unwrap();
    let out = crate::cli::fcl(
        dir.path(),
        &[
            "tune",
            "short-compare.fcl",
            "-o",
            "out/compared.fcl",
            "--report",
            "r.json",
        ],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(matches!(out.status.code(), Some(0 | 2)), "{stderr}");
    assert!(stderr.contains("START_SEED 1"), "{stderr}");
    assert!(stdout.contains("paired differences"), "{stdout}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("r.json")).unwrap()).unwrap();
    let controllers = report["controllers"].as_array().unwrap();
    let names: Vec<&str> = controllers
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["cmp_pid", "cmp_fuzzy_pid", "cmp_table_fuzzy_pid"],
        "{stdout}"
    );
    let (pid, fpid, table) = (&controllers[0], &controllers[1], &controllers[2]);
    table_entry(table, fpid, &stdout);
    assert_eq!(pid["kind"], "PID");
    assert_eq!(fpid["kind"], "FUZZY_PID");
    assert_eq!(pid["starts"].as_array().unwrap().len(), 2);
    // The nested start is the PID's optimum at alpha = 0, so the fuzzy-PID, which holds
    // the PID as a special case, ends at least as well as the PID under the same rules.
    let nested = &fpid["starts"][0];
    assert_eq!(nested["kind"], "nested from pid_tune");
    let pid_end = pid["starts"][pid["best_start"].as_u64().unwrap() as usize]["end"].clone();
    assert_eq!(nested["start"][0], pid_end[0]);
    assert_eq!(nested["start"][1], pid_end[1]);
    assert_eq!(nested["start"][2], pid_end[2]);
    assert_eq!(nested["start"][3], 0.0);
    let objective = |c: &serde_json::Value| c["objective"].as_f64().unwrap();
    if pid["feasible"] == true {
        assert!(objective(fpid) <= objective(pid) * (1.0 + 1e-9), "{stdout}");
    }
    // The parameters by VARY path, in SI.
    assert!(pid["parameters"]["cmp_pid.KP"].as_f64().unwrap() >= 0.0);
    assert_eq!(fpid["parameters"].as_object().unwrap().len(), 8);
    // Validation: across three fresh seeds, with errors, and paired differences that are
    // antisymmetric.
    for c in controllers {
        let v = &c["validation"];
        assert_eq!(v["per_seed"].as_array().unwrap().len(), 3);
        assert!(v["std_error"].as_f64().unwrap() > 0.0);
        assert!(
            v["metrics"]["RMS(vertical) / PASSIVE"]["value"]
                .as_f64()
                .unwrap()
                > 0.0
        );
        assert!(c["lq_fraction"]["value"].as_f64().is_some());
    }
    let ab = pid["validation"]["paired_differences"]["cmp_fuzzy_pid"]["value"]
        .as_f64()
        .unwrap();
    let ba = fpid["validation"]["paired_differences"]["cmp_pid"]["value"]
        .as_f64()
        .unwrap();
    assert!((ab + ba).abs() < 1e-12, "{ab} {ba}");
    assert!(
        table["validation"]["paired_differences"]["cmp_fuzzy_pid"]["value"]
            .as_f64()
            .is_some()
    );
    let direct = pid["validation"]["objective"].as_f64().unwrap()
        - fpid["validation"]["objective"].as_f64().unwrap();
    assert!((ab - direct).abs() < 1e-12);
    // One tuned file with both controllers, which loads from its own folder.
    let check = crate::cli::fcl(&dir.path().join("out"), &["check", "compared.fcl"]);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
}

/// The rule-table entry of the short comparison: a search of four evaluations from Table 1
/// at the fuzzy-PID's tuned gains (as written into the tuned file), reported with its kind,
/// its changed cells and the same validation as the others.
fn table_entry(table: &serde_json::Value, fpid: &serde_json::Value, stdout: &str) {
    assert_eq!(table["kind"], "FUZZY_PID");
    assert_eq!(table["rule_table"], true);
    assert_eq!(fpid["rule_table"], false);
    assert!(stdout.contains("FUZZY_PID+table"), "{stdout}");
    assert_eq!(table["starts"].as_array().unwrap().len(), 0);
    let search = &table["search"];
    assert_eq!(search["evaluation_budget"], 4);
    assert!(search["evaluations"].as_u64().unwrap() <= 4);
    assert_eq!(search["cells"], 147);
    // The gains are the fuzzy-PID's tuned ones, under the table controller's names.
    let params = table["parameters"].as_object().unwrap();
    for key in [
        "KP", "KI", "KD", "ALPHA.P", "ALPHA.I", "ALPHA.D", "SCALE.E", "SCALE.EC",
    ] {
        let ours = params[&format!("cmp_table_fuzzy_pid.{key}")]
            .as_f64()
            .unwrap();
        let theirs = fpid["parameters"][&format!("cmp_fuzzy_pid.{key}")]
            .as_f64()
            .unwrap();
        assert!(
            (ours - theirs).abs() <= 1e-5 * theirs.abs().max(1e-9),
            "{key}: {ours} {theirs}"
        );
    }
    let changed = search["cells_changed"].as_u64().unwrap() as usize;
    assert_eq!(params.len(), 8 + changed);
    // The search starts at Table 1, which is the fuzzy-PID's table at the same gains: its
    // start objective is the fuzzy-PID's tuned objective, and it ends no worse.
    let start = search["objective"]["start"].as_f64().unwrap();
    let fpid_objective = fpid["objective"].as_f64().unwrap();
    // (Within 1e-4: the table runs at the gains as written, to six significant digits.)
    assert!(
        (start - fpid_objective).abs() <= 1e-4 * fpid_objective,
        "{start} {fpid_objective}"
    );
    let violation = &search["max_violation"];
    let (v0, v1) = (
        violation["start"].as_f64().unwrap(),
        violation["end"].as_f64().unwrap(),
    );
    assert!(v1 <= v0, "{v0} {v1}");
    if v1 == v0 {
        assert!(table["objective"].as_f64().unwrap() <= start);
    }
    let v = &table["validation"];
    assert_eq!(v["per_seed"].as_array().unwrap().len(), 3);
    assert!(table["lq_fraction"]["value"].as_f64().is_some());
}
