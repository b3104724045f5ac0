//! A tuned file written to another folder keeps its imports: `fcl tune -o elsewhere/`
//! rewrites relative IMPORT paths for the output's folder, or refuses before tuning.

use crate::tune::short_model;

/// The short tune model with one iteration of 2 s runs, in `dir`.
fn quick_model(dir: &std::path::Path) -> std::path::PathBuf {
    short_model(
        dir,
        &[
            (
                "DURATION := 10 s;  DISCARD := 2 s;",
                "DURATION := 2 s;  DISCARD := 1 s;",
            ),
            ("MAX_ITERATIONS := 6;", "MAX_ITERATIONS := 1;"),
        ],
    )
}

#[test]
fn a_tuned_file_written_elsewhere_imports_the_same_files_and_checks() {
    let dir = tempfile::tempdir().unwrap();
    let models = dir.path().join("models");
    let out = dir.path().join("results/tuned");
    std::fs::create_dir_all(&models).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    let input = quick_model(&models);
    let result = crate::cli::fcl(
        dir.path(),
        &["tune", "models/short.fcl", "-o", "results/tuned/t.fcl"],
    );
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(matches!(result.status.code(), Some(0 | 2)), "{stderr}");
    let original = std::fs::read_to_string(&input).unwrap();
    let tuned = std::fs::read_to_string(out.join("t.fcl")).unwrap();
    assert!(
        tuned.contains("IMPORT \"../../models/paper2018.fcl\";"),
        "{tuned}"
    );
    // Only the import's string and the tuned numbers changed: the text outside them is
    // the same line for line.
    let differing: Vec<_> = original
        .lines()
        .zip(tuned.lines())
        .filter(|(a, b)| a != b)
        .map(|(a, _)| a.trim().to_string())
        .collect();
    assert_eq!(original.lines().count(), tuned.lines().count());
    assert!(
        differing.iter().all(|l| l.starts_with("IMPORT")
            || l.starts_with("KP :=")
            || l.starts_with("ALPHA :=")),
        "{differing:?}"
    );
    // The moved file loads: `fcl check` from an unrelated working directory.
    let check = crate::cli::fcl(&out, &["check", "t.fcl"]);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    // Beside the input nothing is rewritten.
    let beside = crate::cli::fcl(
        dir.path(),
        &["tune", "models/short.fcl", "-o", "models/b.fcl"],
    );
    assert!(matches!(beside.status.code(), Some(0 | 2)));
    let b = std::fs::read_to_string(models.join("b.fcl")).unwrap();
    assert!(b.contains("IMPORT \"paper2018.fcl\";"), "{b}");
}

#[test]
fn an_import_that_cannot_be_written_from_the_output_folder_stops_before_tuning() {
    // FCL strings have no escapes: a folder whose name holds a quote cannot be imported
    // by a relative path from elsewhere.
    let dir = tempfile::tempdir().unwrap();
    let models = dir.path().join("q\"uote");
    std::fs::create_dir_all(&models).unwrap();
    quick_model(&models);
    let started = std::time::Instant::now();
    let result = crate::cli::fcl(dir.path(), &["tune", "q\"uote/short.fcl", "-o", "t.fcl"]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot write `IMPORT \"paper2018.fcl\"` for t.fcl"),
        "{stderr}"
    );
    assert!(!stderr.contains("scenarios"), "the tune started: {stderr}");
    assert!(started.elapsed().as_secs() < 5, "{stderr}");
    assert!(!dir.path().join("t.fcl").exists());
}
