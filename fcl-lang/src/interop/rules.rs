//! fuzzylite's rule text (`if a is very b and (c is d or e is not f) then g is h with 0.5`):
//! a small recursive-descent parser into [`Rule`], and the writer back to text.
//!
//! As in fuzzylite, keywords are lower-case, `and` binds tighter than `or`, hedges come
//! between `is` and the term, `any` ends a proposition, and `with w` weights the whole rule.
//! A leading `not` after `is` becomes [`Condition::Is::negated`]; a `not` after another hedge
//! stays in the hedge list.

use super::text::{format_number, ident, literal_value, number, parse_number};
use crate::ast::{Conclusion, Condition, Ident, Rule, Span};
use crate::diagnostic::{Code, Diagnostic};
use crate::vocab::Hedge;

struct Parser<'a> {
    toks: Vec<(&'a str, Span)>,
    pos: usize,
    end: Span,
}

/// Parses one rule's text, found at byte `offset` of the source.
pub(crate) fn parse(text: &str, offset: usize) -> Result<Rule, Diagnostic> {
    let mut toks = Vec::new();
    let mut start = None;
    for (i, c) in text.char_indices().chain([(text.len(), ' ')]) {
        let is_sep = c.is_whitespace() || c == '(' || c == ')';
        if is_sep {
            if let Some(s) = start.take() {
                toks.push((&text[s..i], Span::new(offset + s, offset + i)));
            }
            if (c == '(' || c == ')') && i < text.len() {
                toks.push((&text[i..i + 1], Span::new(offset + i, offset + i + 1)));
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    let end = Span::new(offset + text.len(), offset + text.len());
    let mut p = Parser { toks, pos: 0, end };
    let first = p.expect_keyword("if")?;
    let condition = p.disjunction()?;
    p.expect_keyword("then")?;
    let mut conclusions = vec![p.conclusion()?];
    while p.eat_keyword("and").is_some() {
        conclusions.push(p.conclusion()?);
    }
    let mut weight = None;
    if p.eat_keyword("with").is_some() {
        let (text, span) = p.next("a weight")?;
        let value = parse_number(text).ok_or_else(|| {
            Diagnostic::error(Code::ImportSyntax, "the rule weight is not a number", span)
                .with_label("expected a number")
        })?;
        weight = Some(number(value, span));
    }
    if let Some(&(_, span)) = p.toks.get(p.pos) {
        return Err(
            Diagnostic::error(Code::ImportSyntax, "unexpected text after the rule", span)
                .with_label("expected `and`, `with` or the end of the rule"),
        );
    }
    let last = p.toks.last().map_or(first, |t| t.1);
    Ok(Rule {
        label: None,
        condition,
        conclusions,
        weight,
        span: first.join(last),
    })
}

fn is_keyword(word: &str) -> bool {
    matches!(word, "if" | "then" | "and" | "or" | "with" | "is")
}

impl<'a> Parser<'a> {
    fn here(&self) -> Span {
        self.toks.get(self.pos).map_or(self.end, |t| t.1)
    }

    fn next(&mut self, what: &str) -> Result<(&'a str, Span), Diagnostic> {
        match self.toks.get(self.pos) {
            Some(&t) => {
                self.pos += 1;
                Ok(t)
            }
            None => Err(self.expected(what)),
        }
    }

    fn eat_keyword(&mut self, kw: &str) -> Option<Span> {
        match self.toks.get(self.pos) {
            Some(&(t, span)) if t == kw => {
                self.pos += 1;
                Some(span)
            }
            _ => None,
        }
    }

    fn expect_keyword(&mut self, kw: &str) -> Result<Span, Diagnostic> {
        self.eat_keyword(kw)
            .ok_or_else(|| self.expected(&format!("`{kw}`")))
    }

    fn expected(&self, what: &str) -> Diagnostic {
        Diagnostic::error(
            Code::ImportSyntax,
            format!("expected {what} in rule"),
            self.here(),
        )
        .with_label(format!("expected {what}"))
    }

    fn name(&mut self, what: &str) -> Result<Ident, Diagnostic> {
        match self.toks.get(self.pos) {
            Some(&(t, span)) if !is_keyword(t) && t != "(" && t != ")" => {
                self.pos += 1;
                Ok(ident(t, span))
            }
            _ => Err(self.expected(what)),
        }
    }

    fn disjunction(&mut self) -> Result<Condition, Diagnostic> {
        let mut lhs = self.conjunction()?;
        while self.eat_keyword("or").is_some() {
            let rhs = self.conjunction()?;
            let span = cond_span(&lhs).join(cond_span(&rhs));
            lhs = Condition::Or(Box::new(lhs), Box::new(rhs), span);
        }
        Ok(lhs)
    }

    fn conjunction(&mut self) -> Result<Condition, Diagnostic> {
        let mut lhs = self.primary()?;
        while self.eat_keyword("and").is_some() {
            let rhs = self.primary()?;
            let span = cond_span(&lhs).join(cond_span(&rhs));
            lhs = Condition::And(Box::new(lhs), Box::new(rhs), span);
        }
        Ok(lhs)
    }

    fn primary(&mut self) -> Result<Condition, Diagnostic> {
        if self.eat_keyword("(").is_some() {
            let inner = self.disjunction()?;
            self.eat_keyword(")").ok_or_else(|| self.expected("`)`"))?;
            return Ok(inner);
        }
        let var = self.name("a variable name")?;
        self.expect_keyword("is")?;
        let negated = self.eat_keyword("not").is_some();
        let (hedges, term) = self.hedges_and_term()?;
        let span = var.span.join(term.span);
        Ok(Condition::Is {
            var,
            negated,
            hedges,
            term,
            span,
        })
    }

    /// Hedges up to and including the term; a final `any` is the term.
    fn hedges_and_term(&mut self) -> Result<(Vec<Ident>, Ident), Diagnostic> {
        let mut hedges = Vec::new();
        loop {
            let word = self.name("a hedge or a term")?;
            let hedge = Hedge::lookup(&word.name)
                .filter(|_| word.name.chars().all(|c| c.is_ascii_lowercase()));
            match hedge {
                Some(Hedge::Any) | None => return Ok((hedges, word)),
                Some(_) => hedges.push(word),
            }
        }
    }

    fn conclusion(&mut self) -> Result<Conclusion, Diagnostic> {
        let var = self.name("an output variable")?;
        self.expect_keyword("is")?;
        let (hedges, term) = self.hedges_and_term()?;
        let span = var.span.join(term.span);
        Ok(Conclusion {
            var,
            hedges,
            term,
            weight: None,
            span,
        })
    }
}

/// The span of a condition.
pub(crate) fn cond_span(c: &Condition) -> Span {
    match c {
        Condition::Is { span, .. }
        | Condition::And(_, _, span)
        | Condition::Or(_, _, span)
        | Condition::Not(_, span) => *span,
    }
}

/// Writes a rule in fuzzylite's text form. Fails on what fuzzylite cannot express:
/// `NOT` over a compound condition and per-conclusion weights.
pub(crate) fn write(rule: &Rule) -> Result<String, Diagnostic> {
    let mut out = String::from("if ");
    write_condition(&rule.condition, 0, &mut out)?;
    out.push_str(" then ");
    for (i, c) in rule.conclusions.iter().enumerate() {
        if i > 0 {
            out.push_str(" and ");
        }
        if c.weight.is_some() {
            return Err(Diagnostic::error(
                Code::ExportUnsupported,
                "fuzzylite has no per-conclusion weights",
                c.span,
            )
            .with_note("move the weight to the end of the rule (`WITH w` after all conclusions)"));
        }
        out.push_str(&c.var.name);
        out.push_str(" is ");
        for h in &c.hedges {
            out.push_str(&h.name);
            out.push(' ');
        }
        out.push_str(&c.term.name);
    }
    if let Some(w) = &rule.weight {
        let value = literal_value(w).ok_or_else(|| {
            Diagnostic::error(
                Code::ExportUnsupported,
                "the rule weight must be a number literal",
                w.span(),
            )
        })?;
        out.push_str(" with ");
        out.push_str(&format_number(value));
    }
    Ok(out)
}

/// `level`: 0 at the top or under `or`'s left, 1 under `and`'s left, 2 where a compound
/// condition needs parentheses.
fn write_condition(c: &Condition, level: u8, out: &mut String) -> Result<(), Diagnostic> {
    match c {
        Condition::Is {
            var,
            negated,
            hedges,
            term,
            ..
        } => {
            out.push_str(&var.name);
            out.push_str(" is ");
            if *negated {
                out.push_str("not ");
            }
            for h in hedges {
                out.push_str(&h.name);
                out.push(' ');
            }
            out.push_str(&term.name);
        }
        Condition::Or(a, b, _) => {
            let paren = level > 0;
            if paren {
                out.push('(');
            }
            write_condition(a, 0, out)?;
            out.push_str(" or ");
            write_condition(b, 1, out)?;
            if paren {
                out.push(')');
            }
        }
        Condition::And(a, b, _) => {
            let paren = level > 1;
            if paren {
                out.push('(');
            }
            write_condition(a, 1, out)?;
            out.push_str(" and ");
            write_condition(b, 2, out)?;
            if paren {
                out.push(')');
            }
        }
        Condition::Not(inner, span) => match inner.as_ref() {
            Condition::Is {
                var,
                negated,
                hedges,
                term,
                span,
            } => {
                let mut hedges = hedges.clone();
                if *negated {
                    hedges.insert(0, ident("not", *span));
                }
                let flipped = Condition::Is {
                    var: var.clone(),
                    negated: true,
                    hedges,
                    term: term.clone(),
                    span: *span,
                };
                write_condition(&flipped, level, out)?;
            }
            _ => {
                return Err(Diagnostic::error(
                    Code::ExportUnsupported,
                    "fuzzylite cannot negate a compound condition",
                    *span,
                )
                .with_note("negate each proposition instead (De Morgan)"));
            }
        },
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round(text: &str) -> String {
        write(&parse(text, 0).unwrap()).unwrap()
    }

    #[test]
    fn rules_parse_and_write_back() {
        for text in [
            "if a is b then c is d",
            "if a is not extremely b and c is very very d then e is f with 0.5",
            "if a is b or c is d and e is f then g is h and i is somewhat j",
            "if (a is b or c is d) and e is f then g is h",
            "if a is b and (c is d and e is f) then g is h",
            "if x is any then y is z",
            "if x is very not y then z is w",
        ] {
            assert_eq!(round(text), text);
        }
        assert_eq!(
            round("if  inputX is any  then trueFx is fx and diffFx is diff"),
            "if inputX is any then trueFx is fx and diffFx is diff"
        );
    }

    #[test]
    fn rule_structure_and_spans() {
        let r = parse("if a is not very b then c is d with 1.0", 50).unwrap();
        let Condition::Is {
            var,
            negated,
            hedges,
            term,
            span,
        } = &r.condition
        else {
            panic!("expected a proposition");
        };
        assert_eq!(var.span, Span::new(53, 54));
        assert!(*negated);
        assert_eq!(hedges.len(), 1);
        assert_eq!(term.name, "b");
        assert_eq!(*span, Span::new(53, 68));
        assert!(matches!(r.weight, Some(crate::ast::Expr::Number { value, .. }) if value == 1.0));
        assert_eq!(r.span, Span::new(50, 89));
    }

    #[test]
    fn bad_rules_point_at_the_problem() {
        let d = parse("if a is then c is d", 0).unwrap_err();
        assert_eq!(d.span, Span::new(8, 12));
        let d = parse("if a is b then c is d with x", 0).unwrap_err();
        assert_eq!(d.span, Span::new(27, 28));
        assert!(parse("a is b then c is d", 0).is_err());
        assert!(parse("if (a is b then c is d", 0).is_err());
        assert!(parse("if a is b then c is d extra", 0).is_err());
    }
}
