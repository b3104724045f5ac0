//! FIS text to [`ast::File`].

use super::super::draft::{BlockDraft, EngineDraft, VarDraft};
use super::super::formula;
use super::super::text::{
    self, Word, ident, is_name, lines, lock_range_setting, number, number_literal, parse_number,
    range_from_words, setting, syntax, word_value,
};
use super::HEDGE_CODES;
use crate::ast::{self, Conclusion, Condition, Expr, Ident, Point, Rule, Shape, Span, Term, Value};
use crate::diagnostic::Diagnostic;
use crate::vocab::{self, DefuzzifierKind, Dialect, SNorm, TNorm, TermKind};

#[derive(Clone, Copy, PartialEq)]
enum Section {
    None,
    System,
    Input(usize),
    Output(usize),
    Rules,
}

/// Reads a FIS file. Rules whose antecedent or consequent is all zeros (fuzzylite writes
/// those for conditions FIS cannot express) never fire in fuzzylite and are dropped.
pub fn import(source: &str) -> Result<ast::File, Vec<Diagnostic>> {
    let mut st = State {
        engine: EngineDraft {
            span: Span::new(0, source.len()),
            ..EngineDraft::default()
        },
        section: Section::None,
        block: None,
        system: Vec::new(),
        rule_lines: Vec::new(),
        errors: Vec::new(),
    };
    for line in lines(source) {
        let mut end = line.text.len();
        for marker in ["//", "#"] {
            if let Some(at) = line.text.find(marker) {
                end = end.min(at);
            }
        }
        let content = Word::new(&line.text[..end], line.span.start).trim();
        if content.text.is_empty() || content.text.starts_with('%') {
            continue;
        }
        if let Err(d) = st.line(content) {
            st.errors.push(d);
        }
    }
    st.finish()
}

struct State<'a> {
    engine: EngineDraft,
    section: Section,
    block: Option<BlockDraft>,
    /// `AndMethod` and friends, applied once every variable is known.
    system: Vec<(Word<'a>, Word<'a>, Span)>,
    rule_lines: Vec<Word<'a>>,
    errors: Vec<Diagnostic>,
}

/// The value without its quotes, span adjusted.
fn unquote(w: Word<'_>) -> Word<'_> {
    let t = w.text;
    if t.len() >= 2 && t.starts_with('\'') && t.ends_with('\'') {
        Word::new(&t[1..t.len() - 1], w.span.start + 1)
    } else {
        w
    }
}

fn name_of(w: Word<'_>) -> Result<Ident, Diagnostic> {
    if is_name(w.text) {
        Ok(ident(w.text, w.span))
    } else {
        Err(syntax(
            format!("`{}` is not a usable name", w.text),
            w.span,
            "names need letters, digits and `_` only",
        ))
    }
}

/// The words of a `[a b c]` list.
fn bracketed(w: Word<'_>) -> Result<Word<'_>, Diagnostic> {
    let t = w.text;
    if t.starts_with('[') && t.ends_with(']') && t.len() >= 2 {
        Ok(Word::new(&t[1..t.len() - 1], w.span.start + 1))
    } else {
        Err(syntax(
            "expected `[...]`",
            w.span,
            "expected a bracketed list",
        ))
    }
}

fn flag(w: Word<'_>) -> Result<bool, Diagnostic> {
    match parse_number(w.text) {
        Some(v) => Ok(v == 1.0),
        None => Err(syntax("expected 0 or 1", w.span, "expected a flag")),
    }
}

impl<'a> State<'a> {
    fn line(&mut self, line: Word<'a>) -> Result<(), Diagnostic> {
        let t = line.text;
        if t.starts_with('[') {
            self.section = match t {
                "[System]" => Section::System,
                "[Rules]" => {
                    self.block = Some(BlockDraft {
                        span: line.span,
                        ..BlockDraft::default()
                    });
                    Section::Rules
                }
                _ if t.starts_with("[Input") => {
                    self.engine.inputs.push(VarDraft {
                        span: line.span,
                        ..VarDraft::default()
                    });
                    Section::Input(self.engine.inputs.len() - 1)
                }
                _ if t.starts_with("[Output") => {
                    self.engine.outputs.push(VarDraft {
                        span: line.span,
                        ..VarDraft::default()
                    });
                    Section::Output(self.engine.outputs.len() - 1)
                }
                _ => {
                    return Err(syntax(
                        format!("unknown section `{t}`"),
                        line.span,
                        "expected [System], [InputN], [OutputN] or [Rules]",
                    ));
                }
            };
            return Ok(());
        }
        if self.section == Section::Rules {
            if let Some(b) = &mut self.block {
                b.span = b.span.join(line.span);
            }
            self.rule_lines.push(line);
            return Ok(());
        }
        let (key, value) = line
            .split_once('=')
            .ok_or_else(|| syntax("expected `key=value`", line.span, "no `=` on this line"))?;
        let (key, value) = (key.trim(), unquote(value.trim()));
        match self.section {
            Section::None => Err(syntax(
                "this line belongs to no section",
                line.span,
                "expected a [Section] first",
            )),
            Section::System => match key.text {
                "Name" => {
                    if !value.text.is_empty() {
                        self.engine.name = Some(name_of(value)?);
                    }
                    Ok(())
                }
                // Redundant or MATLAB-only bookkeeping.
                "Type"
                | "Version"
                | "NumInputs"
                | "NumOutputs"
                | "NumRules"
                | "NumMFs"
                | "DisableStructuralChecks" => Ok(()),
                "AndMethod" | "OrMethod" | "ImpMethod" | "AggMethod" | "DefuzzMethod" => {
                    self.system.push((key, value, line.span));
                    Ok(())
                }
                _ => Err(syntax(
                    format!("unknown [System] key `{}`", key.text),
                    key.span,
                    "not a FIS system property",
                )),
            },
            Section::Input(i) | Section::Output(i) => {
                let output = matches!(self.section, Section::Output(_));
                let var = if output {
                    &mut self.engine.outputs[i]
                } else {
                    &mut self.engine.inputs[i]
                };
                var.span = var.span.join(line.span);
                variable_line(var, output, key, value, line.span)
            }
            Section::Rules => unreachable!("handled above"),
        }
    }

    fn finish(mut self) -> Result<ast::File, Vec<Diagnostic>> {
        // Rules refer to terms by index: with a broken variable every later index would
        // be reported too, so rules are read only once all variables have been.
        let variables_ok = self.errors.is_empty();
        if let Some(mut block) = self.block.take().filter(|_| variables_ok) {
            for line in std::mem::take(&mut self.rule_lines) {
                match rule(&self.engine, line) {
                    Ok(Some(r)) => block.rules.push(r),
                    Ok(None) => {}
                    Err(d) => self.errors.push(d),
                }
            }
            self.engine.blocks.push(block);
        }
        for (key, value, span) in std::mem::take(&mut self.system) {
            if let Err(d) = self.method(key, value, span) {
                self.errors.push(d);
            }
        }
        if self.engine.inputs.is_empty() && self.engine.outputs.is_empty() && self.errors.is_empty()
        {
            self.errors.push(syntax(
                "not a FIS file: no [Input] or [Output] section",
                Span::new(0, 0),
                "expected [System]",
            ));
        }
        if self.errors.is_empty() {
            Ok(self.engine.into_file())
        } else {
            Err(self.errors)
        }
    }

    fn method(&mut self, key: Word<'_>, value: Word<'_>, span: Span) -> Result<(), Diagnostic> {
        if value.text.is_empty() {
            return Ok(());
        }
        let unknown = |what: &str| {
            let known: Vec<&str> = match what {
                "T-norm" => TNorm::ALL.iter().filter_map(|n| n.fis_name()).collect(),
                "S-norm" => SNorm::ALL.iter().filter_map(|n| n.fis_name()).collect(),
                _ => DefuzzifierKind::ALL
                    .iter()
                    .filter_map(|d| d.fis_name())
                    .collect(),
            };
            text::unknown_name(what, "FIS", value, known)
        };
        let make = |fcl_key: &str, name: &str, colon| {
            setting(fcl_key, key.span, colon, word_value(name, value.span), span)
        };
        match key.text {
            "AndMethod" | "ImpMethod" => {
                let norm = TNorm::lookup(value.text).ok_or_else(|| unknown("T-norm"))?;
                let fcl_key = if key.text == "AndMethod" {
                    "AND"
                } else {
                    "ACT"
                };
                let s = make(fcl_key, norm.fcl_name(), true);
                for b in &mut self.engine.blocks {
                    if key.text == "AndMethod" {
                        b.and = Some(s.clone());
                    } else {
                        b.act = Some(s.clone());
                    }
                }
            }
            "OrMethod" => {
                let norm = SNorm::lookup(value.text).ok_or_else(|| unknown("S-norm"))?;
                for b in &mut self.engine.blocks {
                    b.or = Some(make("OR", norm.fcl_name(), true));
                }
            }
            "AggMethod" => {
                let norm = SNorm::lookup(value.text).ok_or_else(|| unknown("S-norm"))?;
                for v in &mut self.engine.outputs {
                    v.accu = Some(make("ACCU", norm.fcl_name(), true));
                }
            }
            _ => {
                let d =
                    DefuzzifierKind::lookup(value.text).ok_or_else(|| unknown("defuzzifier"))?;
                for v in &mut self.engine.outputs {
                    v.method = Some(make("METHOD", d.fcl_name(), true));
                }
            }
        }
        Ok(())
    }
}

fn variable_line(
    var: &mut VarDraft,
    output: bool,
    key: Word<'_>,
    value: Word<'_>,
    span: Span,
) -> Result<(), Diagnostic> {
    match key.text {
        "Name" => var.name = Some(name_of(value)?),
        "NumMFs" => {}
        "Range" => {
            let inner = bracketed(value)?;
            var.range = Some(range_from_words(
                &inner.words(),
                "expected `Range=[min max]`",
                key.span,
                value.span,
                span,
            )?);
        }
        "Enabled" => {
            var.enabled = (!flag(value)?).then(|| {
                setting(
                    "ENABLED",
                    key.span,
                    false,
                    word_value("FALSE", value.span),
                    span,
                )
            });
        }
        "LockRange" if output => {
            var.lock_range = flag(value)?.then(|| lock_range_setting(key.span, value.span, span));
        }
        "Default" if output => {
            var.default = Some(merge_default(
                var.default.take(),
                Some(number_literal(value)?),
                None,
                key.span,
                span,
            ));
        }
        "LockPrevious" if output => {
            if flag(value)? {
                var.default = Some(merge_default(
                    var.default.take(),
                    None,
                    Some(value.span),
                    key.span,
                    span,
                ));
            }
        }
        _ if key.text.starts_with("MF") => var.terms.push(term(value, span)?),
        _ => {
            return Err(syntax(
                format!(
                    "unknown {} key `{}`",
                    if output { "[Output]" } else { "[Input]" },
                    key.text
                ),
                key.span,
                "not a FIS variable property",
            ));
        }
    }
    Ok(())
}

/// Combines `Default=` and `LockPrevious=1` (in either order) into `DEFAULT := v | NC;`.
fn merge_default(
    old: Option<ast::Setting>,
    value: Option<Expr>,
    nc: Option<Span>,
    key_span: Span,
    span: Span,
) -> ast::Setting {
    let (mut old_value, mut old_nc) = (None, None);
    if let Some(s) = old {
        match s.value {
            Value::Alternatives { mut items, .. } if items.len() == 2 => {
                old_nc = Some(items[1].span());
                old_value = Some(items.remove(0));
            }
            v => old_value = Some(v),
        }
    }
    let value = value.map(Value::Expr).or(old_value);
    let nc = nc.or(old_nc);
    let setting_value = match (value, nc) {
        (Some(v), Some(nc)) => {
            let s = v.span().join(nc);
            Value::Alternatives {
                items: vec![v, word_value("NC", nc)],
                span: s,
            }
        }
        (None, Some(nc)) => Value::Alternatives {
            items: vec![Value::Expr(number(f64::NAN, nc)), word_value("NC", nc)],
            span: nc,
        },
        (Some(v), None) => v,
        (None, None) => Value::Expr(number(f64::NAN, span)),
    };
    setting("DEFAULT", key_span, false, setting_value, span)
}

/// `'name':'type',[params]` → a term, parameters reordered into fuzzylite's order.
fn term(value: Word<'_>, span: Span) -> Result<Term, Diagnostic> {
    let bad = || {
        syntax(
            "expected `'name':'type',[parameters]`",
            value.span,
            "malformed membership function",
        )
    };
    let (name, rest) = value.split_once(':').ok_or_else(bad)?;
    let (kind, params) = rest.split_once(',').ok_or_else(bad)?;
    let (name, kind, params) = (
        unquote(name.trim()),
        unquote(kind.trim()),
        bracketed(params.trim())?,
    );
    let name = name_of(name)?;
    let spelling = vocab::lookup_term(kind.text, Dialect::Fis)
        .filter(|t| t.kind.in_fuzzylite())
        .ok_or_else(|| {
            let known = TermKind::ALL
                .iter()
                .filter(|k| k.in_fuzzylite())
                .filter_map(|k| k.fis_name());
            text::unknown_name("membership function", "FIS", kind, known)
        })?;
    let shape = match spelling.kind {
        TermKind::Function => Shape::Function(formula::parse(params.text, params.span.start)?),
        _ => {
            let args = params
                .words()
                .into_iter()
                .map(number_literal)
                .collect::<Result<Vec<_>, _>>()?;
            match spelling.kind {
                TermKind::Constant if args.len() == 1 => {
                    Shape::Singleton(args.into_iter().next().expect("one"))
                }
                TermKind::Discrete if args.len() >= 2 && args.len().is_multiple_of(2) => {
                    Shape::Points(
                        args.chunks(2)
                            .map(|p| Point {
                                span: p[0].span().join(p[1].span()),
                                x: p[0].clone(),
                                y: p[1].clone(),
                            })
                            .collect(),
                    )
                }
                k => Shape::Named {
                    kind: ident(k.name(), kind.span),
                    args: spelling.to_canonical(&args),
                },
            }
        }
    };
    Ok(Term { name, shape, span })
}

/// Decodes one rule code into (term index, negated, hedges); index `None` for `any`.
fn decode(code: Word<'_>) -> Result<(Option<usize>, bool, Vec<Ident>), Diagnostic> {
    let value = parse_number(code.text)
        .filter(|v| v.is_finite())
        .ok_or_else(|| {
            syntax(
                format!("`{}` is not a rule code", code.text),
                code.span,
                "expected a term index",
            )
        })?;
    let magnitude = value.abs();
    let whole = magnitude.floor();
    let frac = magnitude - whole;
    let near = |x: f64| (frac - x).abs() < 1e-6;
    let hedge = |h: vocab::Hedge| ident(h.name(), code.span);
    let mut hedges = Vec::new();
    let mut any = false;
    if near(0.99) {
        any = true;
    } else if !near(0.0) {
        let (names, _) = HEDGE_CODES
            .iter()
            .find(|(_, suffix)| near(suffix.parse::<f64>().unwrap_or(f64::NAN)))
            .ok_or_else(|| {
                syntax(
                    format!("no hedge has the FIS code `{}`", code.text),
                    code.span,
                    "expected .01, .05, .2, .3, .4 or .99",
                )
            })?;
        hedges.extend(names.iter().map(|&h| hedge(h)));
    }
    let index = if any || whole < 1.0 {
        None
    } else {
        Some(whole as usize - 1)
    };
    Ok((index, value < 0.0, hedges))
}

fn term_ident(
    terms: &[Term],
    index: Option<usize>,
    code: Word<'_>,
    var: &Ident,
) -> Result<Ident, Diagnostic> {
    match index {
        None => Ok(ident("any", code.span)),
        Some(i) => terms
            .get(i)
            .map(|t| ident(&t.name.name, code.span))
            .ok_or_else(|| {
                syntax(
                    format!("`{}` has no term number {}", var.name, i + 1),
                    code.span,
                    "term index out of range",
                )
            }),
    }
}

/// A rule line's input codes joined by its connector (`use_or`: `OR`, else `AND`), in
/// input order; a code 0 (the input does not take part) is skipped, and `None` is a rule
/// with no input codes, which never fires.
fn rule_condition(
    engine: &EngineDraft,
    ins: &[Word<'_>],
    use_or: bool,
) -> Result<Option<Condition>, Diagnostic> {
    let mut condition: Option<Condition> = None;
    for (var, code) in engine.inputs.iter().zip(ins) {
        let (index, negated, hedges) = decode(*code)?;
        if parse_number(code.text) == Some(0.0) {
            continue;
        }
        let Some(var_name) = &var.name else { continue };
        let term = term_ident(&var.terms, index, *code, var_name)?;
        let is = Condition::Is {
            var: ident(&var_name.name, code.span),
            negated,
            hedges,
            term,
            span: code.span,
        };
        condition = Some(match condition {
            None => is,
            Some(prev) => {
                let s = super::super::rules::cond_span(&prev).join(code.span);
                if use_or {
                    Condition::Or(Box::new(prev), Box::new(is), s)
                } else {
                    Condition::And(Box::new(prev), Box::new(is), s)
                }
            }
        });
    }
    Ok(condition)
}

/// A rule line's output codes as conclusions, in output order; a code 0 is skipped and
/// a negative code is the term under `not` (MATLAB's negated consequent).
fn rule_conclusions(
    engine: &EngineDraft,
    outs: &[Word<'_>],
) -> Result<Vec<Conclusion>, Diagnostic> {
    let mut conclusions = Vec::new();
    for (var, code) in engine.outputs.iter().zip(outs) {
        if parse_number(code.text) == Some(0.0) {
            continue;
        }
        let (index, negated, mut hedges) = decode(*code)?;
        let Some(var_name) = &var.name else { continue };
        if negated {
            hedges.insert(0, ident("not", code.span));
        }
        let term = term_ident(&var.terms, index, *code, var_name)?;
        conclusions.push(Conclusion {
            var: ident(&var_name.name, code.span),
            hedges,
            term,
            weight: None,
            span: code.span,
        });
    }
    Ok(conclusions)
}

/// A rule line's `(w)` weight as a literal, `None` for weight 1 (the default, so that an
/// export prints no `WITH`); malformed parentheses are `bad`'s error.
fn rule_weight(w: Word<'_>, bad: &dyn Fn(&str) -> Diagnostic) -> Result<Option<Expr>, Diagnostic> {
    let inner = w
        .text
        .strip_prefix('(')
        .and_then(|t| t.strip_suffix(')'))
        .ok_or_else(|| bad("malformed weight"))?;
    let v = number_literal(Word::new(inner, w.span.start + 1).trim())?;
    Ok((super::super::text::literal_value(&v) != Some(1.0)).then_some(v))
}

/// One `[Rules]` line; `None` for a rule that can never fire.
fn rule(engine: &EngineDraft, line: Word<'_>) -> Result<Option<Rule>, Diagnostic> {
    let bad = |label: &str| {
        syntax(
            "expected `inputs, outputs (weight) : connector`",
            line.span,
            label,
        )
    };
    let (ins, rest) = line.split_once(',').ok_or_else(|| bad("no `,`"))?;
    let (outs, connector) = rest.split_once(':').ok_or_else(|| bad("no `:`"))?;
    let connector = connector.trim();
    let (outs, weight) = match outs.text.find('(') {
        Some(at) => {
            let w = Word::new(&outs.text[at..], outs.span.start + at).trim();
            (Word::new(&outs.text[..at], outs.span.start), Some(w))
        }
        None => (outs, None),
    };
    let ins = ins.words();
    let outs = outs.words();
    if ins.len() != engine.inputs.len() || outs.len() != engine.outputs.len() {
        return Err(bad(&format!(
            "expected {} input and {} output codes, found {} and {}",
            engine.inputs.len(),
            engine.outputs.len(),
            ins.len(),
            outs.len()
        )));
    }
    let use_or = match connector.text {
        "1" => false,
        "2" => true,
        _ => {
            return Err(syntax(
                "expected connector 1 (and) or 2 (or)",
                connector.span,
                "unknown connector",
            ));
        }
    };
    let condition = rule_condition(engine, &ins, use_or)?;
    let conclusions = rule_conclusions(engine, &outs)?;
    let weight = match weight {
        None => None,
        Some(w) => rule_weight(w, &bad)?,
    };
    let Some(condition) = condition else {
        return Ok(None);
    };
    if conclusions.is_empty() {
        return Ok(None);
    }
    Ok(Some(Rule {
        label: None,
        condition,
        conclusions,
        weight,
        span: line.span,
    }))
}
