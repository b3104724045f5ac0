//! `fcl eval --explain` end to end: on the paper's rule base at a point where exactly
//! four cells of each table fire, the fired cells and their degrees against the triangle
//! formulas by hand; the JSON shape; the value equal to plain `fcl eval`; the DEFAULT
//! reason naming the uncovered cell; `--plot` files; the error for a table format.

use std::path::Path;

use serde_json::Value;

use crate::cli::fcl;
use crate::shared::workspace_root;

/// The triangle `(a, b, c)` at `x`.
fn triangle(a: f64, b: f64, c: f64, x: f64) -> f64 {
    if x <= a || x >= c {
        0.0
    } else if x <= b {
        (x - a) / (b - a)
    } else {
        (c - x) / (c - b)
    }
}

fn run_json(dir: &Path, args: &[&str]) -> Value {
    let out = fcl(dir, args);
    assert!(
        out.status.success(),
        "fcl {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("--format json writes JSON")
}

fn paper() -> String {
    workspace_root()
        .join("models/paper-fuzzy-pid.fcl")
        .to_string_lossy()
        .into_owned()
}

#[test]
fn four_cells_of_each_table_fire_with_the_hand_computed_degrees() {
    let dir = tempfile::tempdir().unwrap();
    let model = paper();
    let args = [
        "eval",
        &model,
        "-i",
        "e=0.3",
        "-i",
        "ec=-1.6",
        "--explain",
        "--format",
        "json",
    ];
    let doc = run_json(dir.path(), &args);
    let points = doc.as_array().expect("an array of points");
    assert_eq!(points.len(), 1);
    let point = &points[0];
    // Seven terms on [-3, 3]: peaks one apart. e = 0.3 is ZE (-1, 0, 1) and PS (0, 1, 2);
    // ec = -1.6 is NM (-3, -2, -1) and NS (-2, -1, 0).
    let e = [
        ("ZE", triangle(-1.0, 0.0, 1.0, 0.3)),
        ("PS", triangle(0.0, 1.0, 2.0, 0.3)),
    ];
    let ec = [
        ("NM", triangle(-3.0, -2.0, -1.0, -1.6)),
        ("NS", triangle(-2.0, -1.0, 0.0, -1.6)),
    ];
    assert!((e[0].1 - 0.7).abs() < 1e-12 && (ec[1].1 - 0.4).abs() < 1e-12);
    let rules = point["rules"].as_array().unwrap();
    assert_eq!(rules.len(), 3 * 49, "every rule is listed");
    for (k, rule) in rules.iter().enumerate() {
        assert_eq!(rule["index"], k + 1);
        assert_eq!(rule["block"], "gains");
        assert!(rule["text"].as_str().unwrap().starts_with("IF e IS "));
    }
    for (table, output) in [(1, "dKp"), (2, "dKi"), (3, "dKd")] {
        let fired: Vec<&Value> = rules
            .iter()
            .filter(|r| r["origin"]["table"] == table && r["fired"] == true)
            .collect();
        assert_eq!(fired.len(), 4, "table {table}: {fired:#?}");
        for (rule, ((row, mu_row), (column, mu_column))) in fired
            .iter()
            .zip(e.iter().flat_map(|r| ec.iter().map(move |c| (*r, *c))))
        {
            let origin = &rule["origin"];
            assert_eq!(origin["kind"], "cell");
            assert_eq!(origin["outputs"], serde_json::json!([output]));
            assert_eq!(
                (origin["row_var"].as_str(), origin["column_var"].as_str()),
                (Some("e"), Some("ec"))
            );
            assert_eq!(origin["row_term"], row, "{rule}");
            assert_eq!(origin["column_term"], column, "{rule}");
            let degree = rule["degree"].as_f64().unwrap();
            assert!((degree - mu_row.min(mu_column)).abs() < 1e-12, "{rule}");
            let text = format!("IF e IS {row} AND ec IS {column} THEN {output} IS ");
            assert!(rule["text"].as_str().unwrap().starts_with(&text), "{rule}");
            assert!(
                origin["line"].as_u64().unwrap() > 80,
                "the table's line in the model"
            );
        }
        // Every other rule of the table has degree 0.
        assert!(
            rules
                .iter()
                .filter(|r| r["origin"]["table"] == table && r["fired"] == false)
                .all(|r| r["degree"] == 0.0)
        );
    }
    // The values are plain `fcl eval`'s: explain's come from the reference path, eval's
    // from the cell plan, which sums a sampled centroid by runs, so within
    // `SAMPLED_SUMS_BOUND` of the outputs' scale (1: their ranges are [-1, 1]).
    let plain = run_json(
        dir.path(),
        &[
            "eval", &model, "-i", "e=0.3", "-i", "ec=-1.6", "--format", "json",
        ],
    );
    let outputs = point["outputs"].as_array().unwrap();
    assert_eq!(outputs.len(), 3);
    for out in outputs {
        let name = out["name"].as_str().unwrap();
        let (explained, evaluated) = (
            out["value"].as_f64().expect("a number"),
            plain[0][name].as_f64().expect("a number"),
        );
        assert!(
            (explained - evaluated).abs() <= fcl_runtime::fuzzy::SAMPLED_SUMS_BOUND,
            "{name}: {explained} explained, {evaluated} evaluated"
        );
        assert_eq!(out["default_reason"], Value::Null);
        assert_eq!(out["aggregate_exact"], true);
        assert_eq!(out["activated"].as_array().unwrap().len(), 4);
        let aggregate = out["aggregate"].as_array().unwrap();
        let xs: Vec<f64> = aggregate.iter().map(|p| p[0].as_f64().unwrap()).collect();
        assert_eq!((xs[0], xs[xs.len() - 1]), (-1.0, 1.0));
        assert!(xs.windows(2).all(|w| w[0] <= w[1]));
        // The highest activation, 0.6, is the aggregate's top.
        let top = aggregate
            .iter()
            .map(|p| p[1].as_f64().unwrap())
            .fold(0.0, f64::max);
        assert!((top - 0.6).abs() < 1e-12, "{name}: top {top}");
    }
}

#[test]
fn the_text_lists_the_fired_cells() {
    let dir = tempfile::tempdir().unwrap();
    let model = paper();
    let out = fcl(
        dir.path(),
        &["eval", &model, "-i", "e=0.3", "-i", "ec=-1.6", "--explain"],
    );
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("point 1: e = 0.3, ec = -1.6"), "{text}");
    assert!(text.contains("e is ZE (0.7) or PS (0.3)"), "{text}");
    assert!(text.contains("rules fired: 12 of 147"), "{text}");
    assert!(
        text.contains("degree 0.6  RULETABLE 1 (dKp) cell (e ZE, ec NM), line "),
        "{text}"
    );
    assert!(text.contains("aggregate (exact, "), "{text}");
}

const GAP: &str = "FUNCTION_BLOCK gap
VAR_INPUT a : REAL; b : REAL; END_VAR
VAR_OUTPUT y : REAL; END_VAR
FUZZIFY a RANGE := (0 .. 1); PARTITION := (lo, hi); END_FUZZIFY
FUZZIFY b RANGE := (0 .. 1); PARTITION := (lo, hi); END_FUZZIFY
DEFUZZIFY y
  RANGE := (0 .. 1); PARTITION := (lo, hi); METHOD : COG; DEFAULT := 0.5;
END_DEFUZZIFY
RULEBLOCK r
  AND : MIN;
  RULETABLE y (a \\ b)
        lo  hi
    lo: lo  -;
    hi: hi  hi;
  END_RULETABLE
END_RULEBLOCK
END_FUNCTION_BLOCK
";

#[test]
fn the_default_names_the_cell_without_a_rule() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("gap.fcl"), GAP).unwrap();
    let args = [
        "eval",
        "gap.fcl",
        "-i",
        "a=0",
        "-i",
        "b=1",
        "--explain",
        "--format",
        "json",
    ];
    let doc = run_json(dir.path(), &args);
    let out = &doc[0]["outputs"][0];
    assert_eq!(out["value"], 0.5);
    let reason = &out["default_reason"];
    assert_eq!(reason["taken"], "default");
    assert_eq!(
        reason["cells_without_rule"],
        serde_json::json!([{"a": "lo", "b": "hi"}])
    );
    assert_eq!(reason["rules"], serde_json::json!([1, 2, 3]));
    let text = fcl(dir.path(), &args[..7]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("y = 0.500000000  (its DEFAULT: no rule fired)"),
        "{text}"
    );
    assert!(
        text.contains("no rule for the cell at this point: (a lo, b hi)"),
        "{text}"
    );
    // Off the gap, a rule fires and no reason is given.
    let doc = run_json(
        dir.path(),
        &[
            "eval",
            "gap.fcl",
            "-i",
            "a=1",
            "-i",
            "b=1",
            "--explain",
            "--format",
            "json",
        ],
    );
    assert_eq!(doc[0]["outputs"][0]["default_reason"], Value::Null);
}

#[test]
fn rows_of_a_table_are_explained_in_order_and_plotted() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("gap.fcl"), GAP).unwrap();
    std::fs::write(dir.path().join("points.csv"), "a,b\n0,1\n0.25,0.5\n").unwrap();
    let args = [
        "eval",
        "gap.fcl",
        "--data",
        "points.csv",
        "--explain",
        "--format",
        "json",
        "--plot",
        "why",
    ];
    let doc = run_json(dir.path(), &args);
    assert_eq!(doc.as_array().unwrap().len(), 2);
    assert_eq!(doc[1]["point"], 2);
    assert_eq!(doc[1]["inputs"]["a"], 0.25);
    for n in [1, 2] {
        let path = dir.path().join(format!("why/gap_y_point{n}.svg"));
        let svg = std::fs::read_to_string(&path).unwrap();
        crate::plot::assert_well_formed(&svg, &path.display().to_string());
        assert!(svg.contains(&format!("at point {n}")), "{}", path.display());
    }
    assert!(svg_contains(
        &dir.path().join("why/gap_y_point2.svg"),
        "aggregate"
    ));
    // A table format is refused in the one error style.
    let out = fcl(
        dir.path(),
        &[
            "eval",
            "gap.fcl",
            "-i",
            "a=0",
            "-i",
            "b=1",
            "--explain",
            "--format",
            "csv",
        ],
    );
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with("fcl eval: --explain writes --format text or json"),
        "{err}"
    );
}

fn svg_contains(path: &Path, text: &str) -> bool {
    std::fs::read_to_string(path).unwrap().contains(text)
}
