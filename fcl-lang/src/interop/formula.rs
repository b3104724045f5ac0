//! fuzzylite's formula syntax (the body of `Function` terms): parsing into [`Expr`] and
//! writing back out. Operators, by increasing precedence: `+ -`, `* / %`, unary `- +`,
//! `^` (right-associative), fuzzylite's negation `~` (tighter than `^`, as in fuzzylite);
//! calls `f(a, b)`; names and numbers.
//!
//! fuzzylite treats `-` as binary only, so the writer negates with `~` on an operand that
//! is a name, a call or parenthesised, and puts parentheses around every nested power.

use super::text::{format_number, ident, number, parse_number};
use crate::ast::{BinaryOp, Expr, Path, Span, UnaryOp};
use crate::diagnostic::{Code, Diagnostic};

#[derive(Clone, Copy, Debug, PartialEq)]
enum Tok<'a> {
    Num(f64),
    Name(&'a str),
    Sym(char),
}

struct Parser<'a> {
    toks: Vec<(Tok<'a>, Span)>,
    pos: usize,
    end: Span,
}

/// Parses `text` (found at byte `offset` of the source) as a formula.
pub(crate) fn parse(text: &str, offset: usize) -> Result<Expr, Diagnostic> {
    let toks = tokenize(text, offset)?;
    let end = Span::new(offset + text.len(), offset + text.len());
    let mut p = Parser { toks, pos: 0, end };
    let expr = p.sum()?;
    if let Some(&(_, span)) = p.toks.get(p.pos) {
        return Err(
            Diagnostic::error(Code::ImportSyntax, "unexpected text in formula", span)
                .with_label("expected an operator or the end of the formula"),
        );
    }
    Ok(expr)
}

fn tokenize(text: &str, offset: usize) -> Result<Vec<(Tok<'_>, Span)>, Diagnostic> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i] as char;
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_digit()
            || (c == '.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
                i += 1;
            }
            if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
                let mut j = i + 1;
                if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
                    j += 1;
                }
                if j < bytes.len() && bytes[j].is_ascii_digit() {
                    i = j;
                    while i < bytes.len() && bytes[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let span = Span::new(offset + start, offset + i);
            let value = parse_number(&text[start..i]).ok_or_else(|| {
                Diagnostic::error(Code::ImportSyntax, "malformed number in formula", span)
            })?;
            out.push((Tok::Num(value), span));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < bytes.len()
                && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_' || bytes[i] == b'.')
            {
                i += 1;
            }
            out.push((
                Tok::Name(&text[start..i]),
                Span::new(offset + start, offset + i),
            ));
        } else if "+-*/%^(),~".contains(c) {
            out.push((Tok::Sym(c), Span::new(offset + i, offset + i + 1)));
            i += 1;
        } else {
            let len = text[i..].chars().next().map_or(1, char::len_utf8);
            let span = Span::new(offset + i, offset + i + len);
            return Err(Diagnostic::error(
                Code::ImportSyntax,
                "unexpected character in formula",
                span,
            )
            .with_label("not part of fuzzylite's formula syntax"));
        }
    }
    Ok(out)
}

impl<'a> Parser<'a> {
    fn peek(&self) -> Option<Tok<'a>> {
        self.toks.get(self.pos).map(|t| t.0)
    }

    fn eat(&mut self, c: char) -> Option<Span> {
        match self.toks.get(self.pos) {
            Some(&(Tok::Sym(s), span)) if s == c => {
                self.pos += 1;
                Some(span)
            }
            _ => None,
        }
    }

    fn here(&self) -> Span {
        self.toks.get(self.pos).map_or(self.end, |t| t.1)
    }

    fn binary(op: BinaryOp, lhs: Expr, rhs: Expr) -> Expr {
        let span = lhs.span().join(rhs.span());
        Expr::Binary {
            op,
            lhs: Box::new(lhs),
            rhs: Box::new(rhs),
            span,
        }
    }

    fn sum(&mut self) -> Result<Expr, Diagnostic> {
        let mut lhs = self.product()?;
        loop {
            let op = match self.peek() {
                Some(Tok::Sym('+')) => BinaryOp::Add,
                Some(Tok::Sym('-')) => BinaryOp::Sub,
                _ => return Ok(lhs),
            };
            self.pos += 1;
            let rhs = self.product()?;
            lhs = Self::binary(op, lhs, rhs);
        }
    }

    fn product(&mut self) -> Result<Expr, Diagnostic> {
        let mut lhs = self.unary()?;
        loop {
            let op = match self.peek() {
                Some(Tok::Sym('*')) => BinaryOp::Mul,
                Some(Tok::Sym('/')) => BinaryOp::Div,
                Some(Tok::Sym('%')) => BinaryOp::Rem,
                _ => return Ok(lhs),
            };
            self.pos += 1;
            let rhs = self.unary()?;
            lhs = Self::binary(op, lhs, rhs);
        }
    }

    fn unary(&mut self) -> Result<Expr, Diagnostic> {
        let op = match self.peek() {
            Some(Tok::Sym('-')) => UnaryOp::Neg,
            Some(Tok::Sym('+')) => UnaryOp::Plus,
            _ => return self.power(),
        };
        let start = self.here();
        self.pos += 1;
        let expr = self.unary()?;
        let span = start.join(expr.span());
        Ok(Expr::Unary {
            op,
            expr: Box::new(expr),
            span,
        })
    }

    fn power(&mut self) -> Result<Expr, Diagnostic> {
        let base = self.atom()?;
        if self.eat('^').is_some() {
            let exponent = self.unary()?;
            return Ok(Self::binary(BinaryOp::Pow, base, exponent));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Expr, Diagnostic> {
        let span = self.here();
        match self.peek() {
            Some(Tok::Sym('~')) => {
                self.pos += 1;
                let expr = self.atom()?;
                let span = span.join(expr.span());
                Ok(Expr::Unary {
                    op: UnaryOp::Neg,
                    expr: Box::new(expr),
                    span,
                })
            }
            Some(Tok::Num(v)) => {
                self.pos += 1;
                Ok(number(v, span))
            }
            Some(Tok::Name(name)) => {
                self.pos += 1;
                if self.eat('(').is_some() {
                    let mut args = Vec::new();
                    if let Some(close) = self.eat(')') {
                        return Ok(Expr::Call {
                            name: ident(name, span),
                            args,
                            span: span.join(close),
                        });
                    }
                    loop {
                        args.push(self.sum()?);
                        if self.eat(',').is_some() {
                            continue;
                        }
                        let close = self.eat(')').ok_or_else(|| self.expected("`,` or `)`"))?;
                        return Ok(Expr::Call {
                            name: ident(name, span),
                            args,
                            span: span.join(close),
                        });
                    }
                }
                let segments = name
                    .split('.')
                    .scan(span.start, |at, seg| {
                        let s = Span::new(*at, *at + seg.len());
                        *at += seg.len() + 1;
                        Some(ident(seg, s))
                    })
                    .collect();
                Ok(Expr::Path(Path { segments, span }))
            }
            Some(Tok::Sym('(')) => {
                self.pos += 1;
                let inner = self.sum()?;
                self.eat(')').ok_or_else(|| self.expected("`)`"))?;
                Ok(inner)
            }
            _ => Err(self.expected("a number, a name or `(`")),
        }
    }

    fn expected(&self, what: &str) -> Diagnostic {
        Diagnostic::error(
            Code::ImportSyntax,
            format!("expected {what} in formula"),
            self.here(),
        )
        .with_label(format!("expected {what}"))
    }
}

/// Writes `expr` in fuzzylite's formula syntax, with the parentheses its precedence needs.
pub(crate) fn write(expr: &Expr) -> Result<String, Diagnostic> {
    let mut out = String::new();
    write_prec(expr, 0, &mut out)?;
    Ok(out)
}

fn precedence(op: BinaryOp) -> Option<u8> {
    match op {
        BinaryOp::Add | BinaryOp::Sub => Some(1),
        BinaryOp::Mul | BinaryOp::Div | BinaryOp::Rem => Some(2),
        BinaryOp::Pow => Some(4),
        _ => None,
    }
}

fn write_prec(expr: &Expr, min: u8, out: &mut String) -> Result<(), Diagnostic> {
    let (prec, text) = match expr {
        Expr::Number { value, unit, span } => {
            if unit.is_some() {
                return Err(unsupported("a number with a unit", *span));
            }
            if *value < 0.0 {
                (5, format!("~{}", format_number(-value)))
            } else {
                (5, format_number(*value))
            }
        }
        Expr::Path(p) => (
            5,
            p.segments
                .iter()
                .map(|s| s.name.as_str())
                .collect::<Vec<_>>()
                .join("."),
        ),
        Expr::Call { name, args, .. } => {
            let mut s = format!("{}(", name.name);
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    s.push_str(", ");
                }
                write_prec(a, 0, &mut s)?;
            }
            s.push(')');
            (5, s)
        }
        Expr::Unary { op, expr, span } => match op {
            UnaryOp::Neg => {
                let mut s = "~".to_string();
                write_prec(expr, 5, &mut s)?;
                (5, s)
            }
            // fuzzylite has no unary plus; it changes nothing.
            UnaryOp::Plus => {
                let mut s = String::new();
                write_prec(expr, min, &mut s)?;
                (u8::MAX, s)
            }
            UnaryOp::Not => return Err(unsupported("`not` in a formula", *span)),
        },
        Expr::Binary { op, lhs, rhs, span } => {
            let p = precedence(*op).ok_or_else(|| {
                unsupported("comparisons and logic operators in a formula", *span)
            })?;
            let sym = match op {
                BinaryOp::Add => " + ",
                BinaryOp::Sub => " - ",
                BinaryOp::Mul => " * ",
                BinaryOp::Div => " / ",
                BinaryOp::Rem => " % ",
                _ => " ^ ",
            };
            let mut s = String::new();
            if *op == BinaryOp::Pow {
                write_prec(lhs, 5, &mut s)?;
                s.push_str(sym);
                write_prec(rhs, 5, &mut s)?;
            } else {
                write_prec(lhs, p, &mut s)?;
                s.push_str(sym);
                write_prec(rhs, p + 1, &mut s)?;
            }
            (p, s)
        }
    };
    if prec < min {
        out.push('(');
        out.push_str(&text);
        out.push(')');
    } else {
        out.push_str(&text);
    }
    Ok(())
}

fn unsupported(what: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        Code::ExportUnsupported,
        format!("fuzzylite formulas cannot express {what}"),
        span,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round(text: &str) -> String {
        write(&parse(text, 0).unwrap()).unwrap()
    }

    #[test]
    fn formulas_parse_with_precedence_and_write_back() {
        assert_eq!(round("sin(inputX)/inputX"), "sin(inputX) / inputX");
        assert_eq!(round("fabs(outputFx-trueFx)"), "fabs(outputFx - trueFx)");
        assert_eq!(round("a-(b-c)"), "a - (b - c)");
        assert_eq!(round("(a-b)-c"), "a - b - c");
        assert_eq!(round("-a^2"), "~(a ^ 2)");
        assert_eq!(round("(-a)^2"), "~a ^ 2");
        assert_eq!(round("~a^2"), "~a ^ 2");
        assert_eq!(round("~(a+b)*c"), "~(a + b) * c");
        assert_eq!(round("2^3^2"), "2 ^ (3 ^ 2)");
        assert_eq!(round("(2^3)^2"), "(2 ^ 3) ^ 2");
        assert_eq!(round("+x - 1"), "x - 1");
        assert_eq!(write(&number(-3.0, Span::default())).unwrap(), "~3");
        assert_eq!(round("pow(x, 2.5e-1) * 3"), "pow(x, 0.25) * 3");
        let e = parse("sin(x)/x", 100).unwrap();
        assert_eq!(e.span(), Span::new(100, 108));
    }

    #[test]
    fn bad_formulas_point_at_the_problem() {
        let d = parse("a + $", 10).unwrap_err();
        assert_eq!(d.span, Span::new(14, 15));
        let d = parse("f(a", 0).unwrap_err();
        assert_eq!(d.span, Span::new(3, 3));
        assert!(parse("a b", 0).is_err());
    }
}
