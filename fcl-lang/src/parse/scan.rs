//! A lexical pre-pass shared by the checks that run around pest: where comments and
//! strings start and end, mirroring the grammar's own rules for them.
//!
//! The nesting bound must not count parentheses inside comments and strings, a missing `;`
//! is reported just after the last real token before the error, and an unterminated
//! comment or string is reported at its start; all three need the same view of the text.

/// One lexical piece of a source, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Piece {
    /// A closed comment (`(* *)`, `/* */`, `//` to the end of the line), at its start.
    Comment(usize),
    /// A closed string literal, quotes included.
    Str(usize, usize),
    /// A comment opener (`(*` or `/*`) that is never closed, at its offset. The grammar
    /// then reads it as ordinary characters, so scanning goes on after its first byte.
    UnclosedComment(usize),
    /// A `"` with no closing `"` on its line, at its offset.
    UnclosedStr(usize),
    /// One byte of anything else that is not a blank.
    Byte(usize),
}

/// The pieces of `source`, blanks left out.
pub(crate) fn pieces(source: &str) -> impl Iterator<Item = Piece> + '_ {
    let bytes = source.as_bytes();
    let mut i = 0;
    std::iter::from_fn(move || {
        while i < bytes.len() && is_blank(bytes, i) {
            i += blank_len(bytes, i);
        }
        if i >= bytes.len() {
            return None;
        }
        let start = i;
        let rest = &bytes[i..];
        let closer: Option<&[u8]> = if rest.starts_with(b"(*") {
            Some(b"*)")
        } else if rest.starts_with(b"/*") {
            Some(b"*/")
        } else {
            None
        };
        let piece = if let Some(closer) = closer {
            match find(bytes, i + 2, closer) {
                Some(end) => {
                    i = end;
                    Piece::Comment(start)
                }
                None => {
                    i += 1;
                    Piece::UnclosedComment(start)
                }
            }
        } else if rest.starts_with(b"//") {
            i = rest
                .iter()
                .position(|&b| b == b'\n' || b == b'\r')
                .map_or(bytes.len(), |p| start + p);
            Piece::Comment(start)
        } else if bytes[i] == b'"' {
            match rest[1..].iter().position(|&b| b == b'"' || b == b'\n') {
                Some(p) if rest[1 + p] == b'"' => {
                    i = start + p + 2;
                    Piece::Str(start, i)
                }
                _ => {
                    i += 1;
                    Piece::UnclosedStr(start)
                }
            }
        } else {
            i += 1;
            Piece::Byte(start)
        };
        Some(piece)
    })
}

/// Whether a blank (as the grammar's `WHITESPACE`) starts at `i`.
fn is_blank(bytes: &[u8], i: usize) -> bool {
    matches!(bytes[i], b' ' | b'\t' | b'\r' | b'\n' | 0x0C) || bytes[i..].starts_with(BOM)
}

fn blank_len(bytes: &[u8], i: usize) -> usize {
    if bytes[i..].starts_with(BOM) {
        BOM.len()
    } else {
        1
    }
}

/// U+FEFF in UTF-8, which the grammar skips as a blank.
const BOM: &[u8] = "\u{FEFF}".as_bytes();

/// The offset just past the next `end` at or after `from`.
fn find(bytes: &[u8], from: usize, end: &[u8]) -> Option<usize> {
    bytes[from.min(bytes.len())..]
        .windows(end.len())
        .position(|w| w == end)
        .map(|p| from + p + end.len())
}

/// The offset just past the last token (not a blank, not a comment) that ends at or before
/// `pos`: where a forgotten `;` belongs.
pub(crate) fn last_token_end(source: &str, pos: usize) -> Option<usize> {
    let mut last = None;
    for piece in pieces(source) {
        let (start, end) = match piece {
            Piece::Comment(..) => continue,
            Piece::Str(s, e) => (s, e),
            Piece::UnclosedComment(s) | Piece::UnclosedStr(s) | Piece::Byte(s) => (s, s + 1),
        };
        if start >= pos {
            break;
        }
        last = Some(end.min(pos));
    }
    // A multi-byte character ends on its last byte.
    last.map(|mut e| {
        while !source.is_char_boundary(e) {
            e += 1;
        }
        e
    })
}

/// The first comment or string that is never closed, if it starts at or before `pos`.
pub(crate) fn unclosed_before(source: &str, pos: usize) -> Option<Piece> {
    pieces(source)
        .take_while(|p| start_of(*p) <= pos)
        .find(|p| matches!(p, Piece::UnclosedComment(_) | Piece::UnclosedStr(_)))
}

fn start_of(p: Piece) -> usize {
    match p {
        Piece::Comment(s)
        | Piece::Str(s, _)
        | Piece::UnclosedComment(s)
        | Piece::UnclosedStr(s)
        | Piece::Byte(s) => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_and_strings_are_single_pieces() {
        let src = "a (* x ( *) \"s(\" // c\n)";
        let got: Vec<Piece> = pieces(src).collect();
        assert_eq!(
            got,
            vec![
                Piece::Byte(0),
                Piece::Comment(2),
                Piece::Str(12, 16),
                Piece::Comment(17),
                Piece::Byte(22),
            ]
        );
    }

    #[test]
    fn unclosed_openers_are_found_at_their_start() {
        assert_eq!(
            unclosed_before("X (* never", 5),
            Some(Piece::UnclosedComment(2))
        );
        assert_eq!(
            unclosed_before("IMPORT \"a;\n", 7),
            Some(Piece::UnclosedStr(7))
        );
        assert_eq!(unclosed_before("a \"b\" (* c *)", 20), None);
    }

    #[test]
    fn the_last_token_skips_blanks_and_comments() {
        let src = "MASS := 3 kg // note\nEND";
        assert_eq!(last_token_end(src, src.find("END").unwrap()), Some(12));
        assert_eq!(last_token_end("  x", 0), None);
    }
}
