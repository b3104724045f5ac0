//! FLL text to [`ast::File`].

use super::super::draft::{BlockDraft, EngineDraft, VarDraft};
use super::super::text::{
    self, Word, ident, is_name, lines, lock_range_setting, number, number_literal, parse_number,
    range_from_words, setting, syntax, word_value,
};
use super::super::{Imported, formula, rules};
use super::{Compat, Declared};
use crate::ast::{self, Point, Shape, Span, Term, Value};
use crate::diagnostic::{Code, Diagnostic};
use crate::vocab::{
    self, Activation, DefuzzifierKind, Dialect, SNorm, TNorm, TermKind, WeightedType,
};

#[derive(Clone, Copy, PartialEq)]
enum Section {
    None,
    Engine,
    Input(usize),
    Output(usize),
    Block(usize),
}

/// Reads fuzzylite's FLL. Every problem found is reported, with spans into `source`; the
/// warnings of [`import_with_warnings`] are dropped.
pub fn import(source: &str) -> Result<ast::File, Vec<Diagnostic>> {
    import_with_warnings(source).map(|imported| imported.file)
}

/// Reads fuzzylite's FLL like [`import`], keeping the warnings about what fuzzylite accepts
/// and our FCL would not: a term name repeated in one variable (MATLAB exports do this)
/// keeps its first definition, as fuzzylite's `Variable::getTerm` finds the first, and the
/// later ones are dropped with a `repeated-import-term` warning.
pub fn import_with_warnings(source: &str) -> Result<Imported, Vec<Diagnostic>> {
    import_as(source, Compat::Fuzzylite6)
}

/// Reads fuzzylite's FLL as the fuzzylite version `compat` reads it (see [`Compat`]); a
/// file may ask for a version itself with a comment line `# fcl: compat fuzzylite8`,
/// which wins over `compat`.
pub fn import_as(source: &str, compat: Compat) -> Result<Imported, Vec<Diagnostic>> {
    let compat = Compat::declared_in(source).unwrap_or(compat);
    read(source, compat, Vec::new())
}

/// Reads fuzzylite's FLL as the command line asks: `asked` (`--compat`) wins over the
/// file's `# fcl: compat` line, with a `compat-overridden` warning at that line when the
/// two differ; without `asked` the file's line decides, else fuzzylite 6.
pub fn import_with_compat(
    source: &str,
    asked: Option<Compat>,
) -> Result<Imported, Vec<Diagnostic>> {
    let declared = Declared::find(source);
    let Some(asked) = asked else {
        return read(
            source,
            declared.map_or(Compat::default(), |d| d.compat),
            Vec::new(),
        );
    };
    let warnings = declared
        .filter(|d| d.compat != asked)
        .map(|d| overridden(d, asked))
        .into_iter()
        .collect();
    read(source, asked, warnings)
}

/// The warning for a `# fcl: compat` line that `--compat` overrides.
fn overridden(declared: Declared, asked: Compat) -> Diagnostic {
    Diagnostic::warning(
        Code::CompatOverridden,
        format!(
            "the file asks to be read as {}, but --compat reads it as {asked}",
            declared.compat
        ),
        declared.span,
    )
    .with_label(format!("ignored: --compat {} wins", asked.name()))
    .with_note("the command line wins over the file; drop --compat to read it as the file says")
}

fn read(
    source: &str,
    compat: Compat,
    warnings: Vec<Diagnostic>,
) -> Result<Imported, Vec<Diagnostic>> {
    let mut state = State {
        compat,
        engine: EngineDraft {
            span: Span::new(0, source.len()),
            ..EngineDraft::default()
        },
        lock_previous: Vec::new(),
        section: Section::None,
        errors: Vec::new(),
        warnings,
    };
    for line in lines(source) {
        let content = match line.text.find('#') {
            Some(at) => Word::new(&line.text[..at], line.span.start),
            None => line,
        }
        .trim();
        if content.text.is_empty() {
            continue;
        }
        if let Err(d) = state.line(content) {
            state.errors.push(d);
        }
    }
    state.finish()
}

struct State {
    compat: Compat,
    engine: EngineDraft,
    /// Per output: the span of a `lock-previous: true`.
    lock_previous: Vec<Option<Span>>,
    section: Section,
    errors: Vec<Diagnostic>,
    warnings: Vec<Diagnostic>,
}

/// The family of norms a fuzzylite property takes: T-norms for `conjunction` and
/// `implication`, S-norms for `disjunction` and `aggregation`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum NormKind {
    T,
    S,
}

/// `FCL : NORM;` for a norm property of `kind`, or `None` for fuzzylite's `none`; an
/// unknown norm is an error listing the known ones.
fn norm_setting(
    kind: NormKind,
    fcl: &str,
    key: Word<'_>,
    value: Word<'_>,
    span: Span,
) -> Result<Option<ast::Setting>, Diagnostic> {
    if value.text == "none" {
        return Ok(None);
    }
    let fcl_name = match kind {
        NormKind::T => TNorm::lookup(value.text)
            .map(TNorm::fcl_name)
            .ok_or_else(|| unknown("T-norm", value, TNorm::ALL.iter().map(|n| n.name())))?,
        NormKind::S => SNorm::lookup(value.text)
            .map(SNorm::fcl_name)
            .ok_or_else(|| unknown("S-norm", value, SNorm::ALL.iter().map(|n| n.name())))?,
    };
    let name = word_value(fcl_name, value.span);
    Ok(Some(setting(fcl, key.span, true, name, span)))
}

fn unknown(what: &str, word: Word<'_>, known: impl Iterator<Item = &'static str>) -> Diagnostic {
    text::unknown_name(what, "fuzzylite", word, known)
}

fn parse_bool(value: Word<'_>) -> Result<bool, Diagnostic> {
    match value.text {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(syntax(
            "expected `true` or `false`",
            value.span,
            "expected a boolean",
        )),
    }
}

fn name_of(value: Word<'_>, what: &str) -> Result<ast::Ident, Diagnostic> {
    if is_name(value.text) {
        Ok(ident(value.text, value.span))
    } else {
        Err(syntax(
            format!("expected {what} name, found `{}`", value.text),
            value.span,
            "expected a name: letters, digits and `_`",
        ))
    }
}

impl State {
    fn line(&mut self, line: Word<'_>) -> Result<(), Diagnostic> {
        let (key, value) = line
            .split_once(':')
            .ok_or_else(|| syntax("expected `key: value`", line.span, "no `:` on this line"))?;
        let (key, value) = (key.trim(), value.trim());
        let span = line.span;
        match key.text {
            "Engine" => {
                if self.section != Section::None {
                    return Err(syntax(
                        "an FLL file holds one engine",
                        key.span,
                        "second `Engine:`",
                    ));
                }
                self.section = Section::Engine;
                if !value.text.is_empty() {
                    self.engine.name = Some(name_of(value, "an engine")?);
                }
                Ok(())
            }
            "InputVariable" | "OutputVariable" => {
                let draft = VarDraft {
                    name: Some(name_of(value, "a variable")?),
                    span,
                    ..VarDraft::default()
                };
                if key.text == "InputVariable" {
                    self.engine.inputs.push(draft);
                    self.section = Section::Input(self.engine.inputs.len() - 1);
                } else {
                    self.engine.outputs.push(draft);
                    self.lock_previous.push(None);
                    self.section = Section::Output(self.engine.outputs.len() - 1);
                }
                Ok(())
            }
            "RuleBlock" => {
                let name = if value.text.is_empty() {
                    None
                } else {
                    Some(name_of(value, "a rule block")?)
                };
                self.engine.blocks.push(BlockDraft {
                    name,
                    span,
                    ..BlockDraft::default()
                });
                self.section = Section::Block(self.engine.blocks.len() - 1);
                Ok(())
            }
            _ => self.property(key, value, span),
        }
    }

    fn property(&mut self, key: Word<'_>, value: Word<'_>, span: Span) -> Result<(), Diagnostic> {
        let misplaced = |section: &str| {
            syntax(
                format!("`{}` belongs in {section}", key.text),
                key.span,
                "not valid in this section",
            )
        };
        if key.text == "description" {
            let s = setting(
                "DESCRIPTION",
                key.span,
                false,
                Value::Str {
                    text: value.text.to_string(),
                    span: value.span,
                },
                span,
            );
            match self.section {
                Section::None => return Err(misplaced("a section")),
                Section::Engine => self.engine.description = Some(s),
                Section::Input(i) => self.engine.inputs[i].description = Some(s),
                Section::Output(i) => self.engine.outputs[i].description = Some(s),
                Section::Block(i) => self.engine.blocks[i].description = Some(s),
            }
            return self.extend(span);
        }
        if key.text == "enabled" {
            let enabled = parse_bool(value)?;
            let s = (!enabled).then(|| {
                setting(
                    "ENABLED",
                    key.span,
                    false,
                    word_value("FALSE", value.span),
                    span,
                )
            });
            match self.section {
                Section::None | Section::Engine => {
                    return Err(misplaced("a variable or rule block"));
                }
                Section::Input(i) => self.engine.inputs[i].enabled = s,
                Section::Output(i) => self.engine.outputs[i].enabled = s,
                Section::Block(i) => self.engine.blocks[i].enabled = s,
            }
            return self.extend(span);
        }
        match self.section {
            Section::Input(i) | Section::Output(i) => {
                let output = matches!(self.section, Section::Output(_));
                self.variable_property(i, output, key, value, span)?;
            }
            Section::Block(i) => self.block_property(i, key, value, span)?,
            Section::None | Section::Engine => {
                return Err(syntax(
                    format!("unknown or misplaced property `{}`", key.text),
                    key.span,
                    "expected a section header (`InputVariable:`, `OutputVariable:`, `RuleBlock:`)",
                ));
            }
        }
        self.extend(span)
    }

    /// Grows the current section's span to cover `span`.
    fn extend(&mut self, span: Span) -> Result<(), Diagnostic> {
        match self.section {
            Section::Input(i) => self.engine.inputs[i].span = self.engine.inputs[i].span.join(span),
            Section::Output(i) => {
                self.engine.outputs[i].span = self.engine.outputs[i].span.join(span)
            }
            Section::Block(i) => self.engine.blocks[i].span = self.engine.blocks[i].span.join(span),
            Section::None | Section::Engine => {}
        }
        Ok(())
    }

    fn variable_property(
        &mut self,
        i: usize,
        output: bool,
        key: Word<'_>,
        value: Word<'_>,
        span: Span,
    ) -> Result<(), Diagnostic> {
        let only_output = |what: &str| {
            syntax(
                format!("`{what}` belongs in an OutputVariable"),
                key.span,
                "inputs have no such property",
            )
        };
        let var = if output {
            &mut self.engine.outputs[i]
        } else {
            &mut self.engine.inputs[i]
        };
        match key.text {
            "range" => {
                var.range = Some(range_from_words(
                    &value.words(),
                    "expected `range: minimum maximum`",
                    key.span,
                    value.span,
                    span,
                )?);
            }
            "lock-range" => {
                var.lock_range =
                    parse_bool(value)?.then(|| lock_range_setting(key.span, value.span, span));
            }
            "term" => {
                let term = parse_term(value, span)?;
                let compat = self.compat;
                match var.terms.iter_mut().find(|t| t.name.name == term.name.name) {
                    Some(kept) if compat.last_term_wins() => {
                        self.warnings.push(repeated_term(compat, &term, kept));
                        *kept = term;
                    }
                    Some(first) => self.warnings.push(repeated_term(compat, first, &term)),
                    None => var.terms.push(term),
                }
            }
            "accumulation" if self.compat == Compat::Fuzzylite8 => {
                return Err(refused(
                    self.compat,
                    key,
                    "fuzzylite 5's `accumulation:`",
                    "fuzzylite 8 names it `aggregation:`",
                ));
            }
            "aggregation" | "accumulation" => {
                if !output {
                    return Err(only_output(key.text));
                }
                var.accu = norm_setting(NormKind::S, "ACCU", key, value, span)?;
            }
            "defuzzifier" => {
                if !output {
                    return Err(only_output(key.text));
                }
                defuzzifier(var, key, value, span, self.compat)?;
            }
            "default" => {
                if !output {
                    return Err(only_output(key.text));
                }
                let v = number_literal(value)?;
                var.default = Some(setting("DEFAULT", key.span, false, Value::Expr(v), span));
            }
            "lock-previous" => {
                if !output {
                    return Err(only_output(key.text));
                }
                self.lock_previous[i] = parse_bool(value)?.then_some(value.span);
            }
            _ => {
                return Err(syntax(
                    format!("unknown variable property `{}`", key.text),
                    key.span,
                    "expected range, lock-range, term, aggregation, defuzzifier, default or lock-previous",
                ));
            }
        }
        Ok(())
    }

    /// A rule block's `activation:`: fuzzylite's activation method with its parameters,
    /// `none` (General in fuzzylite 6, refused by fuzzylite 8), or, as fuzzylite 5 wrote
    /// it, the implication T-norm.
    fn block_activation(
        &mut self,
        i: usize,
        key: Word<'_>,
        value: Word<'_>,
        span: Span,
    ) -> Result<(), Diagnostic> {
        let words = value.words();
        let Some(&first) = words.first() else {
            return Err(syntax(
                "expected an activation method",
                value.span,
                "missing",
            ));
        };
        if first.text == "none" && self.compat == Compat::Fuzzylite8 {
            return Err(refused(
                self.compat,
                value,
                "`activation: none`",
                "fuzzylite 8 needs an activation method (`General` is fuzzylite 6's \
                 meaning of `none`)",
            ));
        } else if first.text == "none" {
            self.engine.blocks[i].activation = None;
        } else if let Some(act) = Activation::lookup(first.text) {
            let act = match self.compat {
                Compat::Fuzzylite8 => act.as_fuzzylite8(),
                Compat::Fuzzylite6 => act,
            };
            self.engine.blocks[i].activation = Some(setting(
                "ACTIVATION",
                key.span,
                true,
                activation_value(act, first, &words[1..], value.span)?,
                span,
            ));
        } else if let Some(norm) = TNorm::lookup(first.text) {
            // fuzzylite 5 called the implication operator "activation".
            self.engine.blocks[i].act = Some(setting(
                "ACT",
                key.span,
                true,
                word_value(norm.fcl_name(), first.span),
                span,
            ));
        } else {
            return Err(unknown(
                "activation method",
                first,
                Activation::ALL.iter().map(|a| a.name()),
            ));
        }
        Ok(())
    }

    fn block_property(
        &mut self,
        i: usize,
        key: Word<'_>,
        value: Word<'_>,
        span: Span,
    ) -> Result<(), Diagnostic> {
        let block = &mut self.engine.blocks[i];
        match key.text {
            "conjunction" => block.and = norm_setting(NormKind::T, "AND", key, value, span)?,
            "implication" => block.act = norm_setting(NormKind::T, "ACT", key, value, span)?,
            "disjunction" => {
                block.or = norm_setting(NormKind::S, "OR", key, value, span)?;
            }
            "activation" => self.block_activation(i, key, value, span)?,
            "rule" => block
                .rules
                .push(rules::parse(value.text, value.span.start)?),
            _ => {
                return Err(syntax(
                    format!("unknown rule block property `{}`", key.text),
                    key.span,
                    "expected conjunction, disjunction, implication, activation or rule",
                ));
            }
        }
        Ok(())
    }

    fn finish(mut self) -> Result<Imported, Vec<Diagnostic>> {
        for (var, lock) in self.engine.outputs.iter_mut().zip(&self.lock_previous) {
            let Some(lock_span) = *lock else { continue };
            let (value, key_span, span) = match var.default.take() {
                Some(s) => (s.value, s.key.span, s.span),
                None => (
                    Value::Expr(number(f64::NAN, lock_span)),
                    lock_span,
                    lock_span,
                ),
            };
            let nc = word_value("NC", lock_span);
            let alt_span = value.span().join(lock_span);
            var.default = Some(setting(
                "DEFAULT",
                key_span,
                false,
                Value::Alternatives {
                    items: vec![value, nc],
                    span: alt_span,
                },
                span,
            ));
        }
        if self.section == Section::None && self.errors.is_empty() {
            self.errors.push(syntax(
                "not an FLL file: no `Engine:` line",
                Span::new(0, 0),
                "expected `Engine: name`",
            ));
        }
        if self.errors.is_empty() {
            Ok(Imported {
                file: self.engine.into_file(),
                warnings: self.warnings,
            })
        } else {
            Err(self.errors)
        }
    }
}

/// `ACTIVATION : General;`, `ACTIVATION : Highest 2;`, `ACTIVATION : First (1, 0.5);`,
/// `ACTIVATION : Threshold (">=", 0.5);`.
fn activation_value(
    act: Activation,
    name: Word<'_>,
    params: &[Word<'_>],
    span: Span,
) -> Result<Value, Diagnostic> {
    let tag = word_value(act.fcl_name(), name.span);
    if params.is_empty() {
        return Ok(tag);
    }
    if params.len() > act.params().len() {
        return Err(syntax(
            format!(
                "{} takes at most {} parameter(s)",
                act.name(),
                act.params().len()
            ),
            params[act.params().len()].span,
            "extra parameter",
        ));
    }
    let mut items = Vec::new();
    for p in params {
        if act == Activation::Threshold && parse_number(p.text).is_none() {
            items.push(Value::Str {
                text: p.text.to_string(),
                span: p.span,
            });
        } else {
            items.push(Value::Expr(number_literal(*p)?));
        }
    }
    let rest_span = params[0].span.join(params[params.len() - 1].span);
    let value = if items.len() == 1 {
        items.pop().expect("one item")
    } else {
        Value::List {
            items,
            span: rest_span,
        }
    };
    Ok(Value::Tagged {
        tag: ident(act.fcl_name(), name.span),
        value: Box::new(value),
        span,
    })
}

fn defuzzifier(
    var: &mut VarDraft,
    key: Word<'_>,
    value: Word<'_>,
    span: Span,
    compat: Compat,
) -> Result<(), Diagnostic> {
    let words = value.words();
    let Some(&first) = words.first() else {
        return Err(syntax("expected a defuzzifier", value.span, "missing"));
    };
    if first.text == "none" {
        var.method = None;
        return Ok(());
    }
    let kind = DefuzzifierKind::lookup(first.text).ok_or_else(|| {
        unknown(
            "defuzzifier",
            first,
            DefuzzifierKind::ALL.iter().map(|d| d.name()),
        )
    })?;
    let kind = match compat {
        Compat::Fuzzylite8 => kind.as_fuzzylite8(),
        Compat::Fuzzylite6 => kind,
    };
    var.method = Some(setting(
        "METHOD",
        key.span,
        true,
        word_value(kind.fcl_name(), first.span),
        span,
    ));
    var.resolution = None;
    var.weighted = None;
    match words[1..] {
        [] if kind.is_integral() && compat == Compat::Fuzzylite8 => {
            // Stated, so that lowering does not apply fuzzylite 6's default of 100.
            var.resolution = Some(setting(
                "RESOLUTION",
                first.span,
                false,
                Value::Expr(number(Compat::FUZZYLITE8_RESOLUTION, first.span)),
                span,
            ));
        }
        [] => {}
        [param] if kind.is_integral() => {
            var.resolution = Some(setting(
                "RESOLUTION",
                param.span,
                false,
                Value::Expr(number_literal(param)?),
                span,
            ));
        }
        [param] if kind.is_weighted() => {
            let w = WeightedType::lookup(param.text).ok_or_else(|| {
                unknown(
                    "weighted defuzzifier type",
                    param,
                    WeightedType::ALL.iter().map(|w| w.name()),
                )
            })?;
            var.weighted = Some(setting(
                "WEIGHTED",
                param.span,
                true,
                word_value(w.fcl_name(), param.span),
                span,
            ));
        }
        _ => {
            return Err(syntax(
                format!("unexpected parameter of {}", kind.name()),
                words[1].span.join(words[words.len() - 1].span),
                "integral defuzzifiers take a resolution, weighted ones a type",
            ));
        }
    }
    Ok(())
}

/// `name Kind params...` → a term. `Constant v` becomes a singleton, `Discrete` with
/// `x y` pairs an IEC point list, `Function f` a formula.
/// The warning for a term whose name another term of the variable already has: `used` is
/// the definition kept (the first for fuzzylite 6, the last for fuzzylite 8), `dropped`
/// the other.
fn repeated_term(compat: Compat, used: &Term, dropped: &Term) -> Diagnostic {
    if !compat.last_term_wins() {
        return Diagnostic::warning(
            Code::RepeatedImportTerm,
            format!(
                "term `{}` is defined again; fuzzylite uses the first definition",
                dropped.name.name
            ),
            dropped.name.span,
        )
        .with_label("ignored: a term of this name is defined above")
        .with_secondary(used.name.span, "this definition is used")
        .with_note("rules naming the term use the first one, as fuzzylite does");
    }
    Diagnostic::warning(
        Code::RepeatedImportTerm,
        format!(
            "term `{}` is defined again; {compat} uses the last definition",
            used.name.name
        ),
        used.name.span,
    )
    .with_label("used: it replaces the definition above")
    .with_secondary(dropped.name.span, "this definition is ignored")
    .with_note(format!(
        "rules naming the term use the last one, as {compat} does"
    ))
}

/// The error for a construct that fuzzylite version `compat` refuses.
fn refused(compat: Compat, at: Word<'_>, what: &str, why: &str) -> Diagnostic {
    Diagnostic::error(
        Code::CompatRefused,
        format!("{compat} does not read {what}"),
        at.span,
    )
    .with_label(why.to_string())
    .with_note(format!(
        "read as {compat} (by --compat or the file's `# fcl: compat` line); fuzzylite 6 \
         accepts it"
    ))
}

fn parse_term(value: Word<'_>, span: Span) -> Result<Term, Diagnostic> {
    let words = value.words();
    let [name, kind_word, ..] = words[..] else {
        return Err(syntax(
            "expected `term: name Kind parameters`",
            value.span,
            "missing the term's kind",
        ));
    };
    let name = name_of(name, "a term")?;
    let kind = vocab::lookup_term(kind_word.text, Dialect::Fll).ok_or_else(|| {
        unknown(
            "term kind",
            kind_word,
            TermKind::ALL
                .iter()
                .filter(|k| k.in_fuzzylite())
                .map(|k| k.name()),
        )
    })?;
    let params = &words[2..];
    let shape = match kind.kind {
        TermKind::Function => {
            let start = kind_word.span.end - value.span.start;
            let rest = Word::new(&value.text[start..], kind_word.span.end).trim();
            Shape::Function(formula::parse(rest.text, rest.span.start)?)
        }
        TermKind::Constant if params.len() == 1 => Shape::Singleton(number_literal(params[0])?),
        TermKind::Discrete if params.len() >= 2 && params.len().is_multiple_of(2) => {
            let mut points = Vec::new();
            for pair in params.chunks(2) {
                points.push(Point {
                    x: number_literal(pair[0])?,
                    y: number_literal(pair[1])?,
                    span: pair[0].span.join(pair[1].span),
                });
            }
            Shape::Points(points)
        }
        _ => {
            let args = params
                .iter()
                .map(|p| number_literal(*p))
                .collect::<Result<Vec<_>, _>>()?;
            Shape::Named {
                kind: ident(kind.kind.name(), kind_word.span),
                args: kind.to_canonical(&args),
            }
        }
    };
    Ok(Term { name, shape, span })
}
