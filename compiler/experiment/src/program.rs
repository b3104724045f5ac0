//! A whole experiment file: parse it, follow its `IMPORT`s, compile every function block
//! and lower the data blocks.
//!
//! This is the entry point the `fcl simulate`, `analyze` and `reproduce` commands use. An
//! IMPORT brings in the imported file's function blocks and data blocks (VEHICLE, ROAD,
//! CONTROLLER, SIMULATION, EXPERIMENT); only the main file's own EXPERIMENTs run, while
//! imported ones can be named (by a TUNE block's `EXPERIMENT`). All file access goes through the caller's [`SourceLoader`] (paths relative to the main
//! file), so the pipeline runs on strings in tests. Diagnostics come back grouped by the
//! file they point into, because spans are byte offsets into one source.

use fcl_lang::ast::{File, Item, Span};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_runtime::fuzzy::Engine;

use super::{BlockValue, Experiment, FunctionBlockRef, FunctionBlocks, Imports, SourceLoader};
use fcl_compiler::lower::lower_file;

/// Diagnostics that point into one source file.
#[derive(Clone, Debug)]
pub struct FileDiagnostics {
    /// The file's name as the user wrote it (relative to the main file).
    pub name: String,
    /// Its text, for rendering.
    pub source: String,
    /// Errors and warnings, in the order found.
    pub diagnostics: Vec<Diagnostic>,
}

/// The experiments of a file, and the warnings found on the way.
#[derive(Debug)]
pub struct Program {
    /// The main file's experiments in source order: the ones to run.
    pub experiments: Vec<Experiment>,
    /// The experiments of imported files, by name order: not run, but a TUNE block may
    /// tune on one.
    pub imported: Vec<Experiment>,
    /// Warnings (e.g. rule-base coverage gaps), grouped by file.
    pub warnings: Vec<FileDiagnostics>,
}

/// Imports nested deeper than this are refused (a cycle is found before, by its chain).
const MAX_IMPORT_DEPTH: usize = 16;

/// Loads the experiment file `name` with text `source`. On failure, every diagnostic
/// found, grouped by file (errors and warnings together).
pub fn load(
    name: &str,
    source: &str,
    loader: &dyn SourceLoader,
) -> Result<Program, Vec<FileDiagnostics>> {
    let mut report = Report::default();
    let Ok(file) =
        fcl_compiler::model::parse_fcl(source).map_err(|d| report.add(name, source, vec![d]))
    else {
        return Err(report.files);
    };
    let mut fuzzy = FunctionBlocks::new();
    let mut main_diags = Vec::new();
    let mut scope = Imports::new();
    // Import paths are relative to the importing file; the loader's to the main file.
    let main_file = std::path::Path::new(name)
        .file_name()
        .map_or_else(String::new, |f| f.to_string_lossy().into_owned());
    import_all(
        &file,
        &main_file,
        loader,
        &[normalized(&main_file)],
        &mut fuzzy,
        &mut main_diags,
        &mut report,
        &mut scope,
    );
    match lower_file(&file) {
        Ok(compiled) => {
            main_diags.extend(compiled.warnings);
            for system in compiled.systems {
                let defined_at = function_block_span(&file, &system.name);
                insert(&mut fuzzy, system, defined_at);
            }
        }
        Err(d) => main_diags.extend(d),
    }
    let failed = report.failed || main_diags.iter().any(Diagnostic::is_error);
    let experiments = if failed {
        None
    } else {
        match super::lower_in_scope(&file, (name, source), &fuzzy, loader, &scope) {
            Ok((e, _)) => Some(e),
            Err(d) => {
                main_diags.extend(d);
                None
            }
        }
    };
    report.add(name, source, main_diags);
    match experiments {
        Some(experiments) if !report.failed => Ok(Program {
            experiments,
            imported: scope
                .into_values()
                .filter_map(|b| match b.value {
                    BlockValue::Experiment(e) => Some(*e),
                    _ => None,
                })
                .collect(),
            warnings: report.files,
        }),
        _ => Err(report.files),
    }
}

/// The files with diagnostics so far.
#[derive(Default)]
struct Report {
    files: Vec<FileDiagnostics>,
    failed: bool,
}

impl Report {
    fn add(&mut self, name: &str, source: &str, diagnostics: Vec<Diagnostic>) {
        if diagnostics.is_empty() {
            return;
        }
        self.failed |= diagnostics.iter().any(Diagnostic::is_error);
        self.files.push(FileDiagnostics {
            name: name.to_string(),
            source: source.to_string(),
            diagnostics,
        });
    }
}

fn insert(fuzzy: &mut FunctionBlocks, system: fcl_runtime::fuzzy::FuzzySystem, at: Option<Span>) {
    // Lowering validated the system; `try_new` keeps a surprise from becoming a panic.
    if let Ok(engine) = Engine::try_new(system.clone()) {
        fuzzy.insert(
            system.name.clone(),
            FunctionBlockRef {
                evaluator: Box::new(engine),
                defined_at: at,
            },
        );
    }
}

fn function_block_span(file: &File, name: &str) -> Option<Span> {
    file.items.iter().find_map(|i| match i {
        Item::FunctionBlock(fb) => fb.name.as_ref().filter(|n| n.name == name).map(|n| n.span),
        _ => None,
    })
}

/// Follows the `IMPORT`s of `file` (named `name`, reached through the files of `chain`,
/// main file first, `name` last): compiles the function blocks of each imported file (and
/// of its imports) into `fuzzy` and lowers its data blocks into `scope`. Problems with an
/// import statement go to `here`; problems inside an imported file go to `report` under
/// that file's name. An import of a file already on the chain is a cycle, reported once,
/// at the import that closes it, and not followed.
#[allow(clippy::too_many_arguments)]
fn import_all(
    file: &File,
    name: &str,
    loader: &dyn SourceLoader,
    chain: &[String],
    fuzzy: &mut FunctionBlocks,
    here: &mut Vec<Diagnostic>,
    report: &mut Report,
    scope: &mut Imports,
) {
    for item in &file.items {
        let Item::Import(import) = item else { continue };
        let path = relative_to(name, &import.path);
        if let Some(at) = chain.iter().position(|c| *c == normalized(&path)) {
            here.push(import_cycle(import.span, &chain[at..], &import.path));
            continue;
        }
        if chain.len() > MAX_IMPORT_DEPTH {
            here.push(
                Diagnostic::error(Code::Import, "imports nest too deeply", import.span)
                    .with_label(format!("more than {MAX_IMPORT_DEPTH} files deep")),
            );
            return;
        }
        let text = match loader.load(&path) {
            Ok(t) => t,
            Err(e) => {
                here.push(
                    Diagnostic::error(
                        Code::Import,
                        format!("cannot import `{}`: {e}", import.path),
                        import.span,
                    )
                    .with_label("this import")
                    .with_note("the path is relative to the importing file"),
                );
                continue;
            }
        };
        let imported = match fcl_compiler::model::parse_fcl(&text) {
            Ok(f) => f,
            Err(d) => {
                report.add(&path, &text, vec![d]);
                here.push(import_failed(import.span, &path));
                continue;
            }
        };
        let mut inner = Vec::new();
        let mut inner_scope = Imports::new();
        import_all(
            &imported,
            &path,
            loader,
            &[chain, &[normalized(&path)]].concat(),
            fuzzy,
            &mut inner,
            report,
            &mut inner_scope,
        );
        match lower_file(&imported) {
            Ok(compiled) => {
                inner.extend(compiled.warnings);
                for system in compiled.systems {
                    insert(fuzzy, system, None);
                }
            }
            Err(d) => inner.extend(d),
        }
        if !inner.iter().any(Diagnostic::is_error) {
            let beside = Beside {
                importer: &path,
                loader,
            };
            match super::lower_in_scope(&imported, (&path, &text), fuzzy, &beside, &inner_scope) {
                Ok((_, exported)) => merge(scope, exported, import.span, here),
                Err(d) => inner.extend(d),
            }
        }
        let inner_failed = inner.iter().any(Diagnostic::is_error);
        report.add(&path, &text, inner);
        if inner_failed {
            here.push(import_failed(import.span, &path));
        }
    }
}

/// Adds the blocks one import exports to `scope`. The same block reached twice (two
/// imports of one file) is one block; two different blocks of one name are an error at
/// the import that brings in the second.
fn merge(scope: &mut Imports, exported: Imports, at: Span, here: &mut Vec<Diagnostic>) {
    for (name, block) in exported {
        match scope.get(&name) {
            Some(first) if first.origin == block.origin => {}
            Some(first) => here.push(
                Diagnostic::error(
                    Code::DuplicateDefinition,
                    format!("`{name}` is defined twice"),
                    at,
                )
                .with_label(format!("brings in a second `{name}`"))
                .with_note(format!(
                    "first defined as a {} at {}; again as a {} at {}",
                    first.kind, first.origin, block.kind, block.origin
                ))
                .with_note("data blocks of all kinds share one namespace, imports included"),
            ),
            None => {
                scope.insert(name, block);
            }
        }
    }
}

/// A loader for an imported file: its paths (CSV profiles) are relative to that file.
struct Beside<'a> {
    importer: &'a str,
    loader: &'a dyn SourceLoader,
}

impl SourceLoader for Beside<'_> {
    fn load(&self, path: &str) -> std::io::Result<String> {
        self.loader.load(&relative_to(self.importer, path))
    }
}

/// The cycle `cycle[0] -> ... -> cycle[0]`, closed by the import of `written` (its path as
/// the import spells it) at `span`.
fn import_cycle(span: Span, cycle: &[String], written: &str) -> Diagnostic {
    let mut steps: Vec<&str> = cycle.iter().map(String::as_str).collect();
    steps.push(&cycle[0]);
    Diagnostic::error(
        Code::ImportCycle,
        format!("import cycle: {}", steps.join(" -> ")),
        span,
    )
    .with_label(format!("`{written}` is already being imported"))
    .with_note("a file cannot import itself, directly or through other files; move what both need into a third file")
}

/// `path` with `.` and `dir/..` steps removed, so that two spellings of one relative path
/// compare equal (the loader, not this library, knows about links).
fn normalized(path: &str) -> String {
    use std::path::Component;
    let mut parts: Vec<Component> = Vec::new();
    for c in std::path::Path::new(path).components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(parts.last(), Some(Component::Normal(_))) => {
                parts.pop();
            }
            other => parts.push(other),
        }
    }
    parts
        .iter()
        .collect::<std::path::PathBuf>()
        .to_string_lossy()
        .into_owned()
}

fn import_failed(span: Span, path: &str) -> Diagnostic {
    Diagnostic::error(Code::Import, format!("`{path}` has errors"), span)
        .with_label("imported here")
        .with_note("see the diagnostics of that file")
}

/// `path` as seen from the directory of `importer` (both relative to the main file).
fn relative_to(importer: &str, path: &str) -> String {
    let p = std::path::Path::new(path);
    if p.is_absolute() {
        return path.to_string();
    }
    match std::path::Path::new(importer).parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.join(p).to_string_lossy().into_owned(),
        _ => path.to_string(),
    }
}
