//! A bound on parenthesis depth, checked before pest runs.
//!
//! pest recurses once per nesting level and the tree builder, the formatter and every later
//! pass walk the tree recursively, so unbounded nesting could overflow the stack (an abort,
//! not a panic). Real programs nest a handful of levels; the bound is far above that.

use super::scan::{self, Piece};
use crate::ast::Span;
use crate::diagnostic::{Code, Diagnostic};

/// The deepest parenthesis nesting a source file may use.
pub(crate) const MAX_PAREN_DEPTH: usize = 64;

/// Rejects sources whose parentheses (outside comments and strings) nest deeper than
/// [`MAX_PAREN_DEPTH`].
pub(crate) fn check(source: &str) -> Result<(), Box<Diagnostic>> {
    let bytes = source.as_bytes();
    let mut depth = 0usize;
    for piece in scan::pieces(source) {
        // An unclosed comment opener is no comment to the grammar either: its `(` counts.
        let (Piece::Byte(i) | Piece::UnclosedComment(i)) = piece else {
            continue;
        };
        match bytes[i] {
            b'(' => {
                depth += 1;
                if depth > MAX_PAREN_DEPTH {
                    return Err(Box::new(
                        Diagnostic::error(
                            Code::Syntax,
                            format!("parentheses nest more than {MAX_PAREN_DEPTH} levels deep"),
                            Span::new(i, i + 1),
                        )
                        .with_label("too deeply nested"),
                    ));
                }
            }
            b')' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shallow_nesting_passes_and_deep_nesting_is_rejected() {
        assert!(check(&"(".repeat(MAX_PAREN_DEPTH)).is_ok());
        let err = check(&"(".repeat(MAX_PAREN_DEPTH + 1)).unwrap_err();
        assert_eq!(err.code, Code::Syntax);
        assert_eq!(err.span, Span::new(MAX_PAREN_DEPTH, MAX_PAREN_DEPTH + 1));
    }

    #[test]
    fn parentheses_in_comments_and_strings_do_not_count() {
        let deep = "(".repeat(MAX_PAREN_DEPTH + 1);
        assert!(check(&format!("(* {deep} *)")).is_ok());
        assert!(check(&format!("/* {deep} */")).is_ok());
        assert!(check(&format!("// {deep}\n")).is_ok());
        assert!(check(&format!("\"{deep}\"")).is_ok());
    }

    #[test]
    fn an_unclosed_comment_hides_nothing() {
        let deep = "(".repeat(MAX_PAREN_DEPTH + 1);
        assert!(check(&format!("(* {deep}")).is_err());
    }
}
