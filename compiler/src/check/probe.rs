use super::check;
use crate::render::render_plain;
use std::path::{Path, PathBuf};

fn corpus_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            corpus_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "fcl") {
            out.push(path);
        }
    }
}

#[test]
fn probe_corpus() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/conformance");
    let mut files = Vec::new();
    corpus_files(&root, &mut files);
    let mut extra: Vec<PathBuf> = std::env::var("PROBE")
        .ok()
        .map(|p| vec![PathBuf::from(p)])
        .unwrap_or_default();
    if !extra.is_empty() {
        files = std::mem::take(&mut extra);
    }
    for path in files {
        let source = std::fs::read_to_string(&path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        match fcl_lang::parse(&source) {
            Err(d) => println!("{}", render_plain(&name, &source, &[d])),
            Ok(file) => {
                let diags = check(&file);
                let errors: Vec<_> = diags
                    .iter()
                    .filter(|d| d.is_error() || std::env::var("ALL").is_ok())
                    .cloned()
                    .collect();
                println!(
                    "== {name}: {} diagnostics, {} errors",
                    diags.len(),
                    diags.iter().filter(|d| d.is_error()).count()
                );
                print!("{}", render_plain(&name, &source, &errors));
                match crate::lower::lower_file(&file) {
                    Ok(c) => {
                        for s in &c.systems {
                            println!(
                                "   lowered {} : {} in, {} out, {} blocks, validate {:?}",
                                s.name,
                                s.inputs.len(),
                                s.outputs.len(),
                                s.rule_blocks.len(),
                                s.validate()
                            );
                            if std::env::var("DUMP").is_ok() {
                                println!("{:#?}", s);
                            }
                        }
                    }
                    Err(d) => print!(
                        "LOWER FAILED\n{}",
                        render_plain(
                            &name,
                            &source,
                            &d.into_iter().filter(|d| d.is_error()).collect::<Vec<_>>()
                        )
                    ),
                }
            }
        }
    }
}
