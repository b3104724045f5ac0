//! "Did you mean" notes on diagnostics about misspelt names.

use fcl_lang::diagnostic::Diagnostic;

use fcl_lang::suggest::closest;

/// Adds "did you mean `x`?" to `diag` when one of `candidates` is a plausible typo of
/// `name`.
pub fn did_you_mean<'a>(
    diag: Diagnostic,
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Diagnostic {
    match closest(name, candidates) {
        Some(best) if best != name => diag.with_note(format!("did you mean `{best}`?")),
        _ => diag,
    }
}
