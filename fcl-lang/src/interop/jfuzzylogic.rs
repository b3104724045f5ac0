//! jFuzzyLogic's `.fcl` dialect. Its files are FCL, so the parser reads them; but a few
//! shape names mean something else there than in our FCL (which follows fuzzylite where
//! names clash): jFuzzyLogic's `COSINE net_max offset` is a raised cosine of half-width
//! `net_max` around `offset`, fuzzylite's `COSINE center width` one of full width `width`.
//! Nothing in a file tells the two apart, so the reader is told: by `--compat
//! jfuzzylogic`, or by the file's own `(* fcl: compat jfuzzylogic *)` comment (the
//! counterpart of FLL's `# fcl: compat` line). [`to_fcl`] then rewrites every such shape
//! into our own spelling, so that the checker, the lowering and `fcl convert` see our FCL.

use crate::ast::{FbMember, File, Item, Shape, Span, VarItem};
use crate::vocab::{self, Dialect};

/// The name `--compat` and the in-file comment give this dialect.
pub const NAME: &str = "jfuzzylogic";

/// Where the file says it is jFuzzyLogic's: the span of its first `(* fcl: compat
/// jfuzzylogic *)` comment written before the first `FUNCTION_BLOCK`, if any.
pub fn declared_in(file: &File) -> Option<Span> {
    let first_block = file
        .function_blocks()
        .next()
        .map_or(usize::MAX, |b| b.span.start);
    file.comments
        .iter()
        .take_while(|c| c.span.start < first_block)
        .find(|c| names_dialect(&c.text))
        .map(|c| c.span)
}

/// Whether comment `text` (delimiters included) is `fcl: compat jfuzzylogic`.
fn names_dialect(text: &str) -> bool {
    let body = text
        .strip_prefix("(*")
        .and_then(|t| t.strip_suffix("*)"))
        .or_else(|| text.strip_prefix("//"))
        .unwrap_or(text);
    body.trim()
        .strip_prefix("fcl:")
        .and_then(|t| t.trim_start().strip_prefix("compat"))
        .is_some_and(|t| t.trim().eq_ignore_ascii_case(NAME))
}

/// Reads `file` as jFuzzyLogic means it: every named shape whose jFuzzyLogic meaning
/// differs from ours is rewritten into our spelling with our parameter order (`COSINE
/// net_max offset` becomes `HALF_WIDTH_COSINE offset net_max`), and the file's own
/// `(* fcl: compat jfuzzylogic *)` comment is dropped, since what remains is our FCL.
pub fn to_fcl(file: &mut File) {
    if let Some(span) = declared_in(file) {
        file.comments.retain(|c| c.span != span);
    }
    for item in &mut file.items {
        let Item::FunctionBlock(block) = item else {
            continue;
        };
        for member in &mut block.members {
            let (FbMember::Fuzzify(section) | FbMember::Defuzzify(section)) = member else {
                continue;
            };
            for item in &mut section.items {
                if let VarItem::Term(term) = item {
                    respell(&mut term.shape);
                }
            }
        }
    }
}

/// Rewrites one shape whose name jFuzzyLogic reads differently.
fn respell(shape: &mut Shape) {
    let Shape::Named { kind, args } = shape else {
        return;
    };
    let (Some(theirs), Some(ours)) = (
        vocab::lookup_term(&kind.name, Dialect::JFuzzyLogic),
        vocab::lookup_term(&kind.name, Dialect::Fcl),
    ) else {
        return;
    };
    if theirs.kind != ours.kind {
        kind.name = theirs.kind.fcl_name().to_string();
        *args = theirs.to_canonical(args);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ast::Expr;

    const COSINES: &str = "(* fcl: compat jfuzzylogic *)
FUNCTION_BLOCK b
VAR_INPUT x : REAL; END_VAR
FUZZIFY x
  TERM c := COSINE 2 5;
  TERM g := GAUSS 5 2;
END_FUZZIFY
END_FUNCTION_BLOCK
";

    fn shapes(file: &File) -> Vec<(String, Vec<f64>)> {
        let Item::FunctionBlock(b) = &file.items[0] else {
            panic!("a function block")
        };
        let FbMember::Fuzzify(s) = &b.members[1] else {
            panic!("a FUZZIFY")
        };
        s.items
            .iter()
            .map(|i| match i {
                VarItem::Term(t) => match &t.shape {
                    Shape::Named { kind, args } => (
                        kind.name.clone(),
                        args.iter()
                            .map(|a| match a {
                                Expr::Number { value, .. } => *value,
                                other => panic!("a number, not {other:?}"),
                            })
                            .collect(),
                    ),
                    other => panic!("a named shape, not {other:?}"),
                },
                VarItem::Setting(_) => panic!("terms only"),
            })
            .collect()
    }

    #[test]
    fn the_comment_declares_the_dialect_only_before_the_first_block() {
        let file = crate::parse(COSINES).unwrap();
        assert_eq!(declared_in(&file), Some(Span::new(0, 29)));
        let late = COSINES.replace("(* fcl: compat jfuzzylogic *)\n", "")
            + "(* fcl: compat jfuzzylogic *)\n";
        assert_eq!(declared_in(&crate::parse(&late).unwrap()), None);
        let other = COSINES.replace("jfuzzylogic", "fuzzylite8");
        assert_eq!(declared_in(&crate::parse(&other).unwrap()), None);
        assert!(names_dialect("(*fcl:compat JFuzzyLogic*)"));
        assert!(names_dialect("// fcl: compat jfuzzylogic"));
    }

    #[test]
    fn cosine_is_respelled_in_our_order_and_the_rest_kept() {
        let mut file = crate::parse(COSINES).unwrap();
        to_fcl(&mut file);
        assert_eq!(
            shapes(&file),
            [
                ("HALF_WIDTH_COSINE".to_string(), vec![5.0, 2.0]),
                ("GAUSS".to_string(), vec![5.0, 2.0]),
            ]
        );
        assert!(file.comments.is_empty(), "the declaration is dropped");
        assert_eq!(declared_in(&file), None);
    }
}
