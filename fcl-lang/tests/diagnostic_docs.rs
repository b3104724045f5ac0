//! `docs/diagnostics.md` lists exactly the codes of [`Code::ALL`], each with its severity
//! class and its doc comment, in that order: the page is generated from the type, so a
//! new or reworded code cannot leave the docs behind.
//!
//! After changing a code, regenerate the page with
//! `FCL_UPDATE_DOCS=1 cargo test -p fcl-lang --test diagnostic_docs`.

use std::path::Path;

use fcl_lang::diagnostic::{Code, Severity};

const HEADER: &str = "# Diagnostics

Every problem `fcl` reports is a diagnostic with a stable class code, printed in brackets
after the severity:

```
error[unresolved-term]: `power` has no term `hihg`
   ┌─ model.fcl:24:45
```

A code never changes meaning or spelling once published; a new kind of problem gets a
new code. Tests and scripts may select diagnostics by code. Errors mean the input cannot
be used as written (the command fails); warnings point at likely mistakes and never fail
a command.

The table lists every code in the order of the stages that report them: the parser, the
checker and lowering of function blocks, the FLL/FIS importers and exporters, model
loading, the data blocks (`VEHICLE`, `ROAD`, `CONTROLLER`, `SIMULATION`, `EXPERIMENT`)
with their imports, and the `TUNE` block. It is generated from `fcl_lang::diagnostic::Code` and
checked against it by a test (`fcl-lang/tests/diagnostic_docs.rs`).

| code | severity | meaning |
|---|---|---|
";

/// The page as the type describes it.
fn generated() -> String {
    let mut page = HEADER.to_string();
    for code in Code::ALL {
        let severity = match code.severity() {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        let meaning = code
            .description()
            .lines()
            .map(str::trim)
            .collect::<Vec<_>>()
            .join(" ")
            .replace('|', "\\|");
        page.push_str(&format!("| `{code}` | {severity} | {meaning} |\n"));
    }
    page
}

#[test]
fn docs_list_every_code_with_its_meaning() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/diagnostics.md");
    let want = generated();
    if std::env::var_os("FCL_UPDATE_DOCS").is_some() {
        std::fs::write(&path, &want).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        return;
    }
    let have = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        have == want,
        "{} is out of date with `Code`: regenerate it with \
         `FCL_UPDATE_DOCS=1 cargo test -p fcl-lang --test diagnostic_docs`",
        path.display()
    );
}
