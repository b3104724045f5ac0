//! Reads a desugared [`ast::File`] into the flat engine description both exporters print,
//! reporting what no exporter can express (several function blocks, unexpanded
//! `RULETABLE`/`PARTITION`, non-literal parameters, unknown settings).

use super::text::literal_value;
use crate::ast::{
    self, Condition, Expr, FbMember, FunctionBlock, Ident, Item, Rule, RuleBlock, RuleBlockItem,
    Setting, Shape, Span, Value, VarItem, VarKind, VarSection,
};
use crate::diagnostic::{Code, Diagnostic};
use crate::vocab::{
    self, Activation, DefuzzifierKind, Dialect, SNorm, TNorm, TermKind, WeightedType,
};

/// One fuzzy system, as the exporters see it.
pub(crate) struct Engine<'a> {
    pub name: Option<&'a Ident>,
    pub description: Option<&'a str>,
    pub inputs: Vec<Variable<'a>>,
    pub outputs: Vec<Variable<'a>>,
    pub blocks: Vec<Block<'a>>,
}

/// An input or output variable.
pub(crate) struct Variable<'a> {
    pub name: &'a Ident,
    pub description: Option<&'a str>,
    pub enabled: bool,
    pub range: Option<(f64, f64)>,
    pub lock_range: bool,
    pub terms: Vec<TermDef<'a>>,
    pub defuzzifier: Option<DefuzzifierKind>,
    pub resolution: Option<f64>,
    pub weighted: Option<WeightedType>,
    pub aggregation: Option<SNorm>,
    pub default: Option<f64>,
    pub lock_previous: bool,
}

/// A term with its shape resolved to a kind and canonical parameters.
pub(crate) struct TermDef<'a> {
    pub name: &'a Ident,
    pub shape: TermShape<'a>,
    pub span: Span,
}

/// A resolved term shape.
pub(crate) enum TermShape<'a> {
    /// A kind with numeric parameters in canonical order (point lists are `Discrete`,
    /// singletons `Constant`).
    Params { kind: TermKind, params: Vec<f64> },
    /// A formula (`Function`).
    Formula(&'a Expr),
}

/// A rule block.
pub(crate) struct Block<'a> {
    pub name: Option<&'a Ident>,
    pub description: Option<&'a str>,
    pub enabled: bool,
    pub conjunction: Option<TNorm>,
    pub disjunction: Option<SNorm>,
    pub implication: Option<TNorm>,
    pub activation: Option<(Activation, Vec<String>)>,
    pub rules: Vec<&'a Rule>,
}

impl Block<'_> {
    /// Whether any rule's condition uses `and` (`or` when `or` is true).
    pub fn uses(&self, or: bool) -> bool {
        fn walk(c: &Condition, or: bool) -> bool {
            match c {
                Condition::Is { .. } => false,
                Condition::And(a, b, _) => !or || walk(a, or) || walk(b, or),
                Condition::Or(a, b, _) => or || walk(a, or) || walk(b, or),
                Condition::Not(a, _) => walk(a, or),
            }
        }
        self.rules.iter().any(|r| walk(&r.condition, or))
    }
}

fn unsupported(format: &str, what: impl Into<String>, span: Span) -> Diagnostic {
    Diagnostic::error(
        Code::ExportUnsupported,
        format!("{format} cannot express {}", what.into()),
        span,
    )
}

fn word(value: &Value) -> Option<&str> {
    match value {
        Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => Some(&p.segments[0].name),
        _ => None,
    }
}

fn key(s: &Setting) -> String {
    s.key
        .segments
        .iter()
        .map(|s| s.name.to_ascii_uppercase())
        .collect::<Vec<_>>()
        .join(".")
}

struct Reader<'f> {
    format: &'f str,
}

impl Reader<'_> {
    fn literal(&self, expr: &Expr) -> Result<f64, Diagnostic> {
        literal_value(expr).ok_or_else(|| {
            unsupported(
                self.format,
                "a parameter that is not a number literal",
                expr.span(),
            )
        })
    }

    fn text<'a>(&self, s: &'a Setting) -> Result<&'a str, Diagnostic> {
        match &s.value {
            Value::Str { text, .. } => Ok(text),
            v => Err(self.bad_value(s, "a string", v.span())),
        }
    }

    fn bad_value(&self, s: &Setting, expected: &str, span: Span) -> Diagnostic {
        Diagnostic::error(
            Code::ExportUnsupported,
            format!("`{}` expects {expected} here", key(s)),
            span,
        )
        .with_label(format!("expected {expected}"))
    }

    fn flag(&self, s: &Setting) -> Result<bool, Diagnostic> {
        match word(&s.value).map(str::to_ascii_uppercase).as_deref() {
            Some("TRUE") => Ok(true),
            Some("FALSE") => Ok(false),
            _ => Err(self.bad_value(s, "TRUE or FALSE", s.value.span())),
        }
    }

    fn named<T>(
        &self,
        s: &Setting,
        lookup: fn(&str) -> Option<T>,
        what: &str,
    ) -> Result<T, Diagnostic> {
        word(&s.value)
            .and_then(lookup)
            .ok_or_else(|| self.bad_value(s, what, s.value.span()))
    }
}

/// Resolves a term's shape to a kind and canonical numeric parameters.
fn resolve_term<'a>(r: &Reader<'_>, term: &'a ast::Term) -> Result<TermShape<'a>, Diagnostic> {
    Ok(match &term.shape {
        Shape::Points(points) => {
            let mut params = Vec::new();
            for p in points {
                params.push(r.literal(&p.x)?);
                params.push(r.literal(&p.y)?);
            }
            TermShape::Params {
                kind: TermKind::Discrete,
                params,
            }
        }
        Shape::Singleton(e) => TermShape::Params {
            kind: TermKind::Constant,
            params: vec![r.literal(e)?],
        },
        Shape::Singletons(points) => {
            let mut params = Vec::new();
            for p in points {
                params.push(r.literal(&p.x)?);
                params.push(r.literal(&p.y)?);
            }
            TermShape::Params {
                kind: TermKind::Singletons,
                params,
            }
        }
        Shape::Function(e) => TermShape::Formula(e),
        Shape::Named { kind, args } => {
            let name = vocab::lookup_term(&kind.name, Dialect::Fcl).ok_or_else(|| {
                Diagnostic::error(
                    Code::ExportUnsupported,
                    format!("unknown term kind `{}`", kind.name),
                    kind.span,
                )
            })?;
            let args = args
                .iter()
                .map(|a| r.literal(a))
                .collect::<Result<Vec<_>, _>>()?;
            TermShape::Params {
                kind: name.kind,
                params: name.to_canonical(&args),
            }
        }
    })
}

/// Reads the one function block of `file` for export to `format` (named in messages).
pub(crate) fn engine<'a>(file: &'a ast::File, format: &str) -> Result<Engine<'a>, Diagnostic> {
    let r = Reader { format };
    let fb = only_function_block(file, format)?;
    // Declarations first, so that sections can be matched to them in any order.
    let mut engine = declarations(&r, fb)?;
    let mut block_accu: Option<SNorm> = None;
    for m in &fb.members {
        match m {
            FbMember::Vars(_) => {}
            FbMember::Options(o) => {
                for s in &o.settings {
                    match key(s).as_str() {
                        "DESCRIPTION" => engine.description = Some(r.text(s)?),
                        _ => {
                            return Err(unsupported(
                                format,
                                format!("the option `{}`", key(s)),
                                s.span,
                            ));
                        }
                    }
                }
            }
            FbMember::Fuzzify(sec) => section(
                &r,
                declared(&mut engine.inputs, sec, false)?,
                &sec.items,
                false,
            )?,
            FbMember::Defuzzify(sec) => section(
                &r,
                declared(&mut engine.outputs, sec, true)?,
                &sec.items,
                true,
            )?,
            FbMember::RuleBlock(rb) => engine.blocks.push(rule_block(&r, rb, &mut block_accu)?),
        }
    }
    // jFuzzyLogic writes ACCU in the rule block: it applies to outputs without their own.
    if let Some(accu) = block_accu {
        for v in &mut engine.outputs {
            v.aggregation.get_or_insert(accu);
        }
    }
    Ok(engine)
}

/// The file's function block, when it is all the file holds: exports write one system,
/// resolved, so imports, data blocks and further blocks are refused.
fn only_function_block<'a>(
    file: &'a ast::File,
    format: &str,
) -> Result<&'a FunctionBlock, Diagnostic> {
    for item in &file.items {
        match item {
            Item::FunctionBlock(_) => {}
            Item::Import(i) => {
                return Err(unsupported(
                    format,
                    "imports; export the resolved file",
                    i.span,
                ));
            }
            Item::Data(d) => {
                return Err(
                    unsupported(format, format!("{} blocks", d.kind.name), d.span)
                        .with_note("export a file that holds only the function block"),
                );
            }
        }
    }
    let mut blocks = file.function_blocks();
    let fb = blocks
        .next()
        .ok_or_else(|| unsupported(format, "a file without a FUNCTION_BLOCK", Span::new(0, 0)))?;
    if let Some(second) = blocks.next() {
        return Err(
            unsupported(format, "more than one function block", second.span)
                .with_secondary(fb.span, "the first one"),
        );
    }
    Ok(fb)
}

/// The engine with its inputs and outputs as declared (inline ranges included) and
/// nothing else yet.
fn declarations<'a>(r: &Reader<'_>, fb: &'a FunctionBlock) -> Result<Engine<'a>, Diagnostic> {
    let mut engine = Engine {
        name: fb.name.as_ref(),
        description: None,
        inputs: Vec::new(),
        outputs: Vec::new(),
        blocks: Vec::new(),
    };
    for m in &fb.members {
        if let FbMember::Vars(vb) = m {
            for d in &vb.decls {
                let range = match &d.range {
                    Some((lo, hi)) => Some((r.literal(lo)?, r.literal(hi)?)),
                    None => None,
                };
                let var = Variable {
                    name: &d.name,
                    description: None,
                    enabled: true,
                    range,
                    lock_range: false,
                    terms: Vec::new(),
                    defuzzifier: None,
                    resolution: None,
                    weighted: None,
                    aggregation: None,
                    default: None,
                    lock_previous: false,
                };
                match vb.kind {
                    VarKind::Input => engine.inputs.push(var),
                    VarKind::Output => engine.outputs.push(var),
                    VarKind::Local => {
                        return Err(unsupported(r.format, "local (VAR) variables", d.span));
                    }
                }
            }
        }
    }
    Ok(engine)
}

/// The declared variable a FUZZIFY (or, for an `output`, DEFUZZIFY) section is about.
fn declared<'v, 'a>(
    list: &'v mut [Variable<'a>],
    sec: &VarSection,
    output: bool,
) -> Result<&'v mut Variable<'a>, Diagnostic> {
    list.iter_mut()
        .find(|v| v.name.name == sec.var.name)
        .ok_or_else(|| {
            Diagnostic::error(
                Code::ExportUnsupported,
                format!(
                    "`{}` has no {} declaration",
                    sec.var.name,
                    if output { "VAR_OUTPUT" } else { "VAR_INPUT" }
                ),
                sec.var.span,
            )
        })
}

/// One RULEBLOCK with its settings; its `ACCU` (jFuzzyLogic's place for it) goes to
/// `block_accu`, applied to the outputs once every block is read.
fn rule_block<'a>(
    r: &Reader<'_>,
    rb: &'a RuleBlock,
    block_accu: &mut Option<SNorm>,
) -> Result<Block<'a>, Diagnostic> {
    let mut block = Block {
        name: rb.name.as_ref(),
        description: None,
        enabled: true,
        conjunction: None,
        disjunction: None,
        implication: None,
        activation: None,
        rules: Vec::new(),
    };
    for item in &rb.items {
        match item {
            RuleBlockItem::Rule(rule) => block.rules.push(rule),
            RuleBlockItem::RuleTable(t) => {
                return Err(unsupported(r.format, "a RULETABLE", t.span)
                    .with_note("desugar the tree first (fcl_lang::desugar::desugar)"));
            }
            RuleBlockItem::Setting(s) => match key(s).as_str() {
                "AND" => block.conjunction = Some(r.named(s, TNorm::lookup, "a T-norm")?),
                "OR" => block.disjunction = Some(r.named(s, SNorm::lookup, "an S-norm")?),
                "ACT" => block.implication = Some(r.named(s, TNorm::lookup, "a T-norm")?),
                "ACCU" => *block_accu = Some(r.named(s, SNorm::lookup, "an S-norm")?),
                "ACTIVATION" => block.activation = Some(activation(r, s)?),
                "ENABLED" => block.enabled = r.flag(s)?,
                "DESCRIPTION" => block.description = Some(r.text(s)?),
                _ => {
                    return Err(unsupported(
                        r.format,
                        format!("the rule block setting `{}`", key(s)),
                        s.span,
                    ));
                }
            },
        }
    }
    Ok(block)
}

fn activation(r: &Reader<'_>, s: &Setting) -> Result<(Activation, Vec<String>), Diagnostic> {
    let bad = || r.bad_value(s, "an activation method", s.value.span());
    let (tag, value) = match &s.value {
        Value::Tagged { tag, value, .. } => (tag.name.as_str(), Some(value.as_ref())),
        v => (word(v).ok_or_else(bad)?, None),
    };
    let act = Activation::lookup(tag).ok_or_else(bad)?;
    let items: Vec<&Value> = match value {
        None => Vec::new(),
        Some(Value::List { items, .. }) => items.iter().collect(),
        Some(v) => vec![v],
    };
    let mut params = Vec::new();
    for v in items {
        match v {
            Value::Str { text, .. } => params.push(text.clone()),
            Value::Expr(e) => params.push(super::text::format_number(r.literal(e)?)),
            other => {
                return Err(r.bad_value(s, "numbers or a quoted comparison", other.span()));
            }
        }
    }
    Ok((act, params))
}

fn section<'a>(
    r: &Reader<'_>,
    var: &mut Variable<'a>,
    items: &'a [VarItem],
    output: bool,
) -> Result<(), Diagnostic> {
    for item in items {
        let s = match item {
            VarItem::Term(t) => {
                var.terms.push(TermDef {
                    name: &t.name,
                    shape: resolve_term(r, t)?,
                    span: t.span,
                });
                continue;
            }
            VarItem::Setting(s) => s,
        };
        let k = key(s);
        match (k.as_str(), output) {
            ("RANGE", _) => match &s.value {
                Value::Range { lo, hi, .. } => var.range = Some((r.literal(lo)?, r.literal(hi)?)),
                v => return Err(r.bad_value(s, "a range `(lo .. hi)`", v.span())),
            },
            ("LOCK", _) => {
                let words: Vec<&str> = match &s.value {
                    Value::List { items, .. } => items.iter().filter_map(word).collect(),
                    v => word(v).into_iter().collect(),
                };
                for w in words {
                    match w.to_ascii_uppercase().as_str() {
                        "RANGE" => var.lock_range = true,
                        "PREVIOUS" if output => var.lock_previous = true,
                        _ => return Err(r.bad_value(s, "RANGE or PREVIOUS", s.value.span())),
                    }
                }
            }
            ("ENABLED", _) => var.enabled = r.flag(s)?,
            ("DESCRIPTION", _) => var.description = Some(r.text(s)?),
            ("METHOD", true) => {
                var.defuzzifier = Some(r.named(s, DefuzzifierKind::lookup, "a defuzzifier")?)
            }
            ("RESOLUTION", true) => match &s.value {
                Value::Expr(e) => var.resolution = Some(r.literal(e)?),
                v => return Err(r.bad_value(s, "a number", v.span())),
            },
            ("WEIGHTED", true) => {
                var.weighted = Some(r.named(s, WeightedType::lookup, "a weighted type")?)
            }
            ("ACCU", true) => var.aggregation = Some(r.named(s, SNorm::lookup, "an S-norm")?),
            ("DEFAULT", true) => {
                let (value, nc) = match &s.value {
                    Value::Alternatives { items, .. }
                        if items.len() == 2
                            && word(&items[1]).is_some_and(|w| w.eq_ignore_ascii_case("NC")) =>
                    {
                        (&items[0], true)
                    }
                    v => (v, false),
                };
                if word(value).is_some_and(|w| w.eq_ignore_ascii_case("NC")) {
                    var.lock_previous = true;
                    continue;
                }
                match value {
                    Value::Expr(e) => var.default = Some(r.literal(e)?),
                    v => return Err(r.bad_value(s, "a number, optionally `| NC`", v.span())),
                }
                var.lock_previous |= nc;
            }
            ("PARTITION", _) => {
                return Err(unsupported(r.format, "PARTITION", s.span)
                    .with_note("desugar the tree first (fcl_lang::desugar::desugar)"));
            }
            _ => {
                return Err(unsupported(
                    r.format,
                    format!("the setting `{k}` here"),
                    s.span,
                ));
            }
        }
    }
    Ok(())
}
