//! `fcl lsp` as a process, spoken to in JSON-RPC: diagnostics (as `fcl check` gives them,
//! IMPORTed files included, and on a half-typed file), hover, definition and references,
//! document symbols, formatting (as `fcl fmt`), completion and code actions.

mod client;

use std::path::PathBuf;
use std::time::Instant;

use serde_json::{Value, json};

use client::{Client, position, uri};

fn model(name: &str) -> String {
    let path = crate::shared::workspace_root().join("models").join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A temporary folder with the paper's models copied in (their IMPORTs resolve there).
fn paper_dir() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("temp dir");
    for name in ["paper2018.fcl", "paper-fuzzy-pid.fcl", "paper-fuzzy.fcl"] {
        std::fs::write(dir.path().join(name), model(name)).expect("write model");
    }
    let path = dir.path().to_path_buf();
    (dir, path)
}

/// The byte offset of the `nth` occurrence of `needle` in `text`.
fn at(text: &str, needle: &str, nth: usize) -> usize {
    text.match_indices(needle)
        .nth(nth)
        .unwrap_or_else(|| panic!("`{needle}` #{nth} not in the text"))
        .0
}

fn text_position(uri: &str, text: &str, offset: usize) -> Value {
    json!({"textDocument": {"uri": uri}, "position": position(text, offset)})
}

fn hover(client: &mut Client, uri: &str, text: &str, offset: usize) -> String {
    let result = client.request("textDocument/hover", text_position(uri, text, offset));
    result["contents"]["value"]
        .as_str()
        .unwrap_or_default()
        .to_string()
}

const TYPO: &str = "FUNCTION_BLOCK f
VAR_INPUT e : REAL; END_VAR
VAR_OUTPUT u : REAL; END_VAR
FUZZIFY e RANGE := (-1 .. 1); PARTITION := (N, ZE, P); END_FUZZIFY
DEFUZZIFY u RANGE := (-1 .. 1); TERM lo := -1; TERM hi := 1; METHOD : COGS; DEFAULT := 0; END_DEFUZZIFY
RULEBLOCK r
  RULE 1 : IF e IS ZEE THEN u IS lo;
  RULE 2 : IF e IS N THEN u IS hi;
  RULE 3 : IF e IS P THEN u IS lo;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

#[test]
fn diagnostics_are_fcl_checks_and_follow_the_text() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("typo.fcl");
    std::fs::write(&path, TYPO).unwrap();
    let check = crate::cli::fcl(dir.path(), &["check", "--color", "never", "typo.fcl"]);
    let rendered = String::from_utf8_lossy(&check.stderr).to_string();
    let (mut client, capabilities) = Client::start();
    assert_eq!(capabilities["hoverProvider"], true);
    let u = uri(&path);
    client.open(&u, TYPO);
    let diags = client.diagnostics(&u);
    // The misspelt term, and the term no rule uses because of it.
    let codes: Vec<&str> = diags.iter().map(|d| d["code"].as_str().unwrap()).collect();
    assert_eq!(codes, ["unused-term", "unresolved-term"], "{diags:?}");
    assert!(rendered.contains("warning[unused-term]"), "{rendered}");
    let d = &diags[1];
    assert_eq!(d["severity"], 1);
    let offset = at(TYPO, "ZEE", 0);
    assert_eq!(d["range"]["start"], position(TYPO, offset));
    assert_eq!(d["range"]["end"], position(TYPO, offset + 3));
    // The same class, place and message as `fcl check` prints.
    let line = TYPO[..offset].matches('\n').count() + 1;
    let col = offset - TYPO[..offset].rfind('\n').unwrap();
    assert!(rendered.contains("error[unresolved-term]"), "{rendered}");
    assert!(
        rendered.contains(&format!("typo.fcl:{line}:{col}")),
        "{rendered}"
    );
    let message = d["message"].as_str().unwrap();
    let first = message.lines().next().unwrap();
    let headline = first.split(" (").next().unwrap();
    assert!(rendered.contains(headline), "{headline} not in {rendered}");
    assert!(message.contains("did you mean `ZE`?"), "{message}");
    // Fixing the typo clears the diagnostics.
    client.change(&u, 2, &TYPO.replace("ZEE", "ZE"));
    assert_eq!(client.diagnostics(&u), Vec::<Value>::new());
    client.shutdown();
}

#[test]
fn code_action_applies_the_did_you_mean() {
    let dir = tempfile::tempdir().unwrap();
    let u = uri(&dir.path().join("typo.fcl"));
    let (mut client, _) = Client::start();
    client.open(&u, TYPO);
    let diags = client.diagnostics(&u);
    let typo = diags
        .iter()
        .find(|d| d["code"] == "unresolved-term")
        .expect("the typo");
    let actions = client.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": u}, "range": typo["range"], "context": {"diagnostics": [typo]}}),
    );
    let actions = actions.as_array().unwrap();
    assert_eq!(actions.len(), 1, "{actions:?}");
    assert_eq!(actions[0]["kind"], "quickfix");
    let edit = &actions[0]["edit"]["changes"][&u][0];
    assert_eq!(edit["newText"], "ZE");
    assert_eq!(edit["range"], typo["range"]);
    client.shutdown();
}

#[test]
fn an_error_in_an_imported_file_is_published_for_that_file() {
    let (_keep, dir) = paper_dir();
    let imported = dir.join("paper-fuzzy-pid.fcl");
    let broken = model("paper-fuzzy-pid.fcl").replacen("METHOD : COG;", "METHOD : COGG;", 1);
    std::fs::write(&imported, &broken).unwrap();
    let main = dir.join("paper2018.fcl");
    let (mut client, _) = Client::start();
    client.open(&uri(&main), &model("paper2018.fcl"));
    let diags = client.diagnostics(&uri(&imported));
    assert!(!diags.is_empty(), "no diagnostics for the imported file");
    let offset = at(&broken, "COGG", 0);
    assert!(
        diags
            .iter()
            .any(|d| d["range"]["start"] == position(&broken, offset)),
        "{diags:?}"
    );
    // The same text without the error: the imported file is clean again once saved.
    std::fs::write(&imported, model("paper-fuzzy-pid.fcl")).unwrap();
    client.notify(
        "textDocument/didSave",
        json!({"textDocument": {"uri": uri(&main)}}),
    );
    assert_eq!(client.diagnostics(&uri(&imported)), Vec::<Value>::new());
    client.shutdown();
}

#[test]
fn a_half_typed_file_gets_diagnostics_and_completion_and_never_a_crash() {
    let dir = tempfile::tempdir().unwrap();
    let u = uri(&dir.path().join("half.fcl"));
    let (mut client, _) = Client::start();
    let half = "FUNCTION_BLOCK f\nVAR_INPUT e : REAL; END_VAR\nFUZZIFY e PARTITION := (N, Z, P); END_FUZZIFY\nRULEBLOCK r\n  RULE 1 : IF e IS ";
    client.open(&u, half);
    let diags = client.diagnostics(&u);
    assert_eq!(diags.len(), 1);
    assert_eq!(diags[0]["code"], "syntax");
    let items = client.request(
        "textDocument/completion",
        text_position(&u, half, half.len()),
    );
    let labels: Vec<&str> = items
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["N", "Z", "P"]);
    // Every prefix of the paper's rule base, with every request at its end.
    let full = model("paper-fuzzy-pid.fcl");
    let cuts = (0..full.len())
        .step_by(211)
        .filter(|&c| full.is_char_boundary(c));
    for (i, cut) in cuts.enumerate() {
        let text = &full[..cut];
        client.change(&u, i as i64 + 2, text);
        let here = text_position(&u, text, cut);
        for method in [
            "textDocument/hover",
            "textDocument/completion",
            "textDocument/definition",
            "textDocument/references",
        ] {
            let mut params = here.clone();
            if method == "textDocument/references" {
                params["context"] = json!({"includeDeclaration": true});
            }
            let response = client.call(method, params);
            assert!(
                response.get("error").is_none(),
                "{method} at {cut}: {response}"
            );
        }
        client.request(
            "textDocument/documentSymbol",
            json!({"textDocument": {"uri": u}}),
        );
        client.request(
            "textDocument/formatting",
            json!({"textDocument": {"uri": u}, "options": {"tabSize": 2, "insertSpaces": true}}),
        );
    }
    client.shutdown();
}

#[test]
fn hover_shows_terms_variables_cells_settings_and_laws() {
    let (_keep, dir) = paper_dir();
    let text = model("paper-fuzzy-pid.fcl");
    let u = uri(&dir.join("paper-fuzzy-pid.fcl"));
    let (mut client, _) = Client::start();
    client.open(&u, &text);
    let partition = at(&text, "PARTITION := (NB", 0) + "PARTITION := (".len();
    let term = hover(&mut client, &u, &text, partition + 1);
    assert!(term.contains("term `NB` of `e`"), "{term}");
    // NB is the left shoulder of an even 7-term partition of [-3, 3]: 1 up to -3, 0 at -2.
    assert!(
        term.contains("-3") && term.contains("-2") && term.contains('#'),
        "{term}"
    );
    let var = hover(&mut client, &u, &text, at(&text, "FUZZIFY ec", 0) + 9);
    assert!(
        var.contains("input `ec` of `corner_gains`: range [-3, 3]"),
        "{var}"
    );
    assert!(var.contains("NB, NM, NS, ZE, PS, PM, PB"), "{var}");
    // Row NB of Table 1a, column NS: PM.
    let row = at(&text, "NB:  PB  PB  PM", 0);
    let cell = hover(&mut client, &u, &text, row + "NB:  PB  PB  ".len());
    assert!(
        cell.contains("IF e IS NB AND ec IS NS THEN dKp IS PM"),
        "{cell}"
    );
    let method = hover(&mut client, &u, &text, at(&text, "METHOD", 0) + 1);
    assert!(method.contains("defuzzifier"), "{method}");
    let main = model("paper2018.fcl");
    let mu = uri(&dir.join("paper2018.fcl"));
    client.open(&mu, &main);
    let law = hover(&mut client, &mu, &main, at(&main, "FUZZY_PID USING", 0) + 2);
    assert!(law.contains("K' = K + α·ΔK"), "{law}");
    let mass = hover(&mut client, &mu, &main, at(&main, "SPRUNG_MASS", 0) + 2);
    assert!(
        mass.contains("unit: kg") && mass.contains("770 kg"),
        "{mass}"
    );
    client.shutdown();
}

fn locations(result: &Value) -> Vec<(String, Value)> {
    result
        .as_array()
        .unwrap()
        .iter()
        .map(|l| {
            (
                l["uri"].as_str().unwrap().to_string(),
                l["range"]["start"].clone(),
            )
        })
        .collect()
}

#[test]
fn definition_and_references_cross_imports() {
    let (_keep, dir) = paper_dir();
    let main = model("paper2018.fcl");
    let gains = model("paper-fuzzy-pid.fcl");
    let (mu, gu) = (
        uri(&dir.join("paper2018.fcl")),
        uri(&dir.join("paper-fuzzy-pid.fcl")),
    );
    let (mut client, _) = Client::start();
    client.open(&mu, &main);
    // `USING corner_gains` goes to the FUNCTION_BLOCK in the imported file.
    let using = at(&main, "USING corner_gains", 0) + "USING ".len();
    let found = client.request("textDocument/definition", text_position(&mu, &main, using));
    let header = at(&gains, "FUNCTION_BLOCK corner_gains", 0) + "FUNCTION_BLOCK ".len();
    assert_eq!(locations(&found), [(gu.clone(), position(&gains, header))]);
    // An IMPORT goes to the file.
    let import = at(&main, "IMPORT \"paper-fuzzy-pid.fcl\"", 0) + 3;
    let found = client.request("textDocument/definition", text_position(&mu, &main, import));
    assert_eq!(
        locations(&found),
        [(gu.clone(), json!({"line": 0, "character": 0}))]
    );
    // The vehicle: its header and the three experiments' `VEHICLE := paper2018`.
    let vehicle = at(&main, "VEHICLE paper2018", 0) + "VEHICLE ".len();
    let params = |offset| {
        let mut p = text_position(&mu, &main, offset);
        p["context"] = json!({"includeDeclaration": true});
        p
    };
    let refs = client.request("textDocument/references", params(vehicle));
    let expected: Vec<_> = main
        .match_indices("paper2018")
        .filter(|(i, _)| {
            let before = &main[..*i];
            before.ends_with("VEHICLE ") || before.ends_with("VEHICLE := ")
        })
        .map(|(i, _)| (mu.clone(), position(&main, i)))
        .collect();
    assert_eq!(expected.len(), 4);
    assert_eq!(locations(&refs), expected);
    // A term of `e` in the imported rule base: its PARTITION entry and the three tables'
    // row labels, not the NB of ec or of the outputs.
    client.open(&gu, &gains);
    let nb = at(&gains, "PARTITION := (NB", 0) + "PARTITION := (".len();
    let mut p = text_position(&gu, &gains, nb);
    p["context"] = json!({"includeDeclaration": true});
    let refs = locations(&client.request("textDocument/references", p));
    let rows: Vec<_> = gains
        .match_indices("\n    NB:")
        .map(|(i, _)| (gu.clone(), position(&gains, i + 5)))
        .collect();
    assert_eq!(rows.len(), 3);
    assert_eq!(refs[0], (gu.clone(), position(&gains, nb)));
    assert_eq!(refs[1..], rows[..]);
    client.shutdown();
}

#[test]
fn symbols_outline_the_rule_base() {
    let (_keep, dir) = paper_dir();
    let text = model("paper-fuzzy-pid.fcl");
    let u = uri(&dir.join("paper-fuzzy-pid.fcl"));
    let (mut client, _) = Client::start();
    client.open(&u, &text);
    let symbols = client.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": u}}),
    );
    let symbols = symbols.as_array().unwrap();
    assert_eq!(symbols.len(), 1);
    assert_eq!(symbols[0]["name"], "FUNCTION_BLOCK corner_gains");
    let children = symbols[0]["children"].as_array().unwrap();
    let names: Vec<&str> = children
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["e", "ec", "dKp", "dKi", "dKd", "RULEBLOCK gains"]);
    for var in &children[..5] {
        let terms: Vec<&str> = var["children"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t["name"].as_str().unwrap())
            .collect();
        assert_eq!(terms, ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"]);
    }
    client.shutdown();
}

#[test]
fn formatting_is_exactly_fcl_fmt() {
    let dir = tempfile::tempdir().unwrap();
    let messy = TYPO
        .replace("ZEE", "ZE")
        .replace("  RULE", "RULE")
        .replace("; ", ";   ");
    let path = dir.path().join("messy.fcl");
    std::fs::write(&path, &messy).unwrap();
    let (mut client, _) = Client::start();
    client.open(&uri(&path), &messy);
    let edits = client.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri(&path)}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    client.shutdown();
    let fmt = crate::cli::fcl(dir.path(), &["fmt", "messy.fcl"]);
    assert!(fmt.status.success(), "{fmt:?}");
    let formatted = std::fs::read_to_string(&path).unwrap();
    assert_ne!(formatted, messy, "the fixture was already canonical");
    let edits = edits.as_array().unwrap();
    assert_eq!(edits.len(), 1);
    assert_eq!(
        edits[0]["range"]["start"],
        json!({"line": 0, "character": 0})
    );
    assert_eq!(edits[0]["range"]["end"], position(&messy, messy.len()));
    assert_eq!(edits[0]["newText"], formatted);
}

#[test]
fn completion_offers_terms_variables_and_keys() {
    let dir = tempfile::tempdir().unwrap();
    let u = uri(&dir.path().join("c.fcl"));
    let (mut client, _) = Client::start();
    let text = TYPO.replace(
        "  RULE 1 : IF e IS ZEE THEN u IS lo;",
        "  RULE 1 : IF e IS ZE THEN u IS ",
    );
    client.open(&u, &text);
    let end = at(&text, "THEN u IS ", 0) + "THEN u IS ".len();
    let items = client.request("textDocument/completion", text_position(&u, &text, end));
    let labels: Vec<&str> = items
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["lo", "hi"]);
    let after_if = at(&text, "IF e", 0) + 3;
    let items = client.request(
        "textDocument/completion",
        text_position(&u, &text, after_if),
    );
    let labels: Vec<&str> = items
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["e", "u"]);
    client.shutdown();
}

#[test]
fn answers_stay_fast_on_the_largest_model() {
    let (_keep, dir) = paper_dir();
    let text = model("paper-fuzzy-pid.fcl");
    let u = uri(&dir.join("paper-fuzzy-pid.fcl"));
    let (mut client, _) = Client::start();
    client.open(&u, &text);
    let offsets: Vec<usize> = (0..text.len())
        .step_by(331)
        .filter(|&c| text.is_char_boundary(c))
        .collect();
    let start = Instant::now();
    for (i, &offset) in offsets.iter().enumerate() {
        // A change before each hover, as typing does: every answer re-analyses the text.
        client.change(&u, i as i64 + 2, &text);
        hover(&mut client, &u, &text, offset);
        client.request("textDocument/completion", text_position(&u, &text, offset));
    }
    let per_answer = start.elapsed() / (2 * offsets.len() as u32);
    println!(
        "fcl lsp: {} answers, {per_answer:?} each (debug or release as built; machine may be loaded)",
        2 * offsets.len()
    );
    assert!(per_answer.as_millis() < 500, "{per_answer:?} per answer");
    client.shutdown();
}
