//! Resolving a four-segment VARY path, `block.variable.TERM.Pn` (or `.Xn`, `.Yn`,
//! `.RANGE.LO`, `.RANGE.HI`), to the literal it names, its neighbours and its domain.

use fcl_lang::ast::{
    Expr, FbMember, FunctionBlock, Ident, Path, Shape, Span, UnaryOp, Value, VarItem, VarKind,
    VarSection,
};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::suggest::closest;
use fcl_lang::vocab::{self, Arity, Dialect, TermKind};

use super::{Domain, Located, Neighbour};

/// A variable declared in a function block.
#[derive(Clone, Copy)]
struct Declared<'a> {
    /// Its name.
    name: &'a Ident,
    /// Input or output.
    kind: VarKind,
    /// The range written in its declaration, if any.
    range: Option<&'a (Expr, Expr)>,
}

/// Resolves a four-segment VARY path against the function blocks defined in the file
/// (`controllers` are the file's CONTROLLER names, for a hint when the path names one).
pub fn locate(
    blocks: &[&FunctionBlock],
    controllers: &[&str],
    path: &Path,
    diags: &mut Vec<Diagnostic>,
) -> Option<Located> {
    let [fb, var, term, param] = path.segments.as_slice() else {
        return None;
    };
    let why_here = "`fcl tune` writes the tuned numbers into this file: a FUNCTION_BLOCK tuned \
                    by `block.variable.TERM.Pn` must be defined here (copy an imported one \
                    under a new name)";
    let block = function_block(
        blocks,
        controllers,
        fb,
        Code::TuneParameter,
        why_here,
        diags,
    )?;
    let block_name = fb.name.as_str();
    let declared = variable(block, fb, var, diags)?;
    let section = block.members.iter().find_map(|m| match m {
        FbMember::Fuzzify(s) | FbMember::Defuzzify(s) if s.var.name == var.name => Some(s),
        _ => None,
    });
    let prefix = format!("{block_name}.{}.{}", var.name, term.name);
    let located = if term.name.eq_ignore_ascii_case("RANGE") {
        range(section, declared, &prefix, param, path.span, diags)
    } else {
        let t = written_term(section, var, term, diags)?;
        shape_literal(t, &prefix, param, path.span, diags)
    };
    located.map(|l| Located {
        block: block_name.to_string(),
        ..l
    })
}

/// The function block `fb` names among the file's; when there is none, an error of class
/// `code` with a did-you-mean (or, for the name of one of `controllers`, how to tune a
/// controller's settings) and `why_here`, why the block must be defined in this file.
pub(crate) fn function_block<'a>(
    blocks: &[&'a FunctionBlock],
    controllers: &[&str],
    fb: &Ident,
    code: Code,
    why_here: &str,
    diags: &mut Vec<Diagnostic>,
) -> Option<&'a FunctionBlock> {
    if let Some(block) = blocks
        .iter()
        .find(|b| b.name.as_ref().is_some_and(|n| n.name == fb.name))
    {
        return Some(block);
    }
    let d = Diagnostic::error(
        code,
        format!("no FUNCTION_BLOCK named `{}` in this file", fb.name),
        fb.span,
    )
    .with_label("not a function block of this file");
    let names = blocks
        .iter()
        .filter_map(|b| b.name.as_ref())
        .map(|n| n.name.as_str());
    let d = match closest(&fb.name, names) {
        Some(s) => d.with_note(format!("did you mean `{s}`?")),
        None if controllers.contains(&fb.name.as_str()) => d.with_note(format!(
            "`{}` is a CONTROLLER: its settings are `controller.KEY` or `controller.KEY.TAG`",
            fb.name
        )),
        None => d,
    };
    diags.push(d.with_note(why_here));
    None
}

/// The variable `var` declared in `block` (named `fb` in the path).
fn variable<'a>(
    block: &'a FunctionBlock,
    fb: &Ident,
    var: &Ident,
    diags: &mut Vec<Diagnostic>,
) -> Option<Declared<'a>> {
    let decls: Vec<Declared<'_>> = block
        .members
        .iter()
        .filter_map(|m| match m {
            FbMember::Vars(v) => Some(v),
            _ => None,
        })
        .flat_map(|v| {
            v.decls.iter().map(|d| Declared {
                name: &d.name,
                kind: v.kind,
                range: d.range.as_ref(),
            })
        })
        .collect();
    if let Some(&d) = decls.iter().find(|d| d.name.name == var.name) {
        return Some(d);
    }
    let d = Diagnostic::error(
        Code::TuneParameter,
        format!(
            "FUNCTION_BLOCK `{}` has no variable `{}`",
            fb.name, var.name
        ),
        var.span,
    )
    .with_label("no such variable")
    .with_secondary(fb.span, "in this function block");
    let names = || decls.iter().map(|d| d.name.name.as_str());
    diags.push(match closest(&var.name, names()) {
        Some(s) => d.with_note(format!("did you mean `{s}`?")),
        None => d.with_note(format!(
            "its variables: {}",
            names().collect::<Vec<_>>().join(", ")
        )),
    });
    None
}

/// The TERM `term` written in the variable's section (not one a PARTITION generates).
fn written_term<'a>(
    section: Option<&'a VarSection>,
    var: &Ident,
    term: &Ident,
    diags: &mut Vec<Diagnostic>,
) -> Option<&'a fcl_lang::ast::Term> {
    let terms: Vec<&fcl_lang::ast::Term> = section
        .into_iter()
        .flat_map(|s| s.items.iter())
        .filter_map(|i| match i {
            VarItem::Term(t) => Some(t),
            VarItem::Setting(_) => None,
        })
        .collect();
    if let Some(t) = terms.iter().find(|t| t.name.name == term.name) {
        return Some(t);
    }
    if let Some(p) = section.and_then(|s| setting(s, "PARTITION"))
        && partition_names(&p.value).contains(&term.name.as_str())
    {
        diags.push(
            Diagnostic::error(
                Code::TuneParameter,
                format!("term `{}` is generated by PARTITION", term.name),
                term.span,
            )
            .with_label("no numbers of its own")
            .with_secondary(p.span, "generated here")
            .with_note(
                "a PARTITION places its terms evenly over the RANGE, so there is no literal to \
                 tune: vary the RANGE (`.RANGE.LO`, `.RANGE.HI`), or write the terms out with TERM",
            ),
        );
        return None;
    }
    let d = Diagnostic::error(
        Code::TuneParameter,
        format!("variable `{}` has no term `{}`", var.name, term.name),
        term.span,
    )
    .with_label("no such term")
    .with_secondary(var.span, "of this variable");
    let names = || terms.iter().map(|t| t.name.name.as_str());
    diags.push(match closest(&term.name, names().chain(["RANGE"])) {
        Some(s) => d.with_note(format!("did you mean `{s}`?")),
        None => d.with_note(format!(
            "its terms: {}; or RANGE",
            names().collect::<Vec<_>>().join(", ")
        )),
    });
    None
}

/// The last setting `key` of a section.
pub(crate) fn setting<'a>(
    section: &'a VarSection,
    key: &str,
) -> Option<&'a fcl_lang::ast::Setting> {
    section.items.iter().rev().find_map(|i| match i {
        VarItem::Setting(s)
            if s.key.segments.len() == 1 && s.key.segments[0].name.eq_ignore_ascii_case(key) =>
        {
            Some(s)
        }
        _ => None,
    })
}

/// The names a PARTITION lists.
pub(crate) fn partition_names(v: &Value) -> Vec<&str> {
    match v {
        Value::List { items, .. } => items
            .iter()
            .filter_map(|i| match i {
                Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => {
                    Some(p.segments[0].name.as_str())
                }
                _ => None,
            })
            .collect(),
        _ => Vec::new(),
    }
}

/// A literal number: `3`, `-0.5`, `- 2`. `None` for expressions and numbers with units.
fn literal(e: &Expr) -> Option<(f64, Span)> {
    match e {
        Expr::Number {
            value,
            unit: None,
            span,
        } => Some((*value, *span)),
        Expr::Unary {
            op: UnaryOp::Neg,
            expr,
            span,
        } => match &**expr {
            Expr::Number {
                value, unit: None, ..
            } => Some((-value, *span)),
            _ => None,
        },
        _ => None,
    }
}

/// A parameter name `P3` / `X2` / `Y2` as (letter, 1-based index).
fn parameter_name(param: &Ident) -> Option<(char, usize)> {
    let mut chars = param.name.chars();
    let letter = chars.next()?.to_ascii_uppercase();
    let n: usize = chars.as_str().parse().ok()?;
    (n >= 1 && chars.as_str().chars().all(|c| c.is_ascii_digit())).then_some((letter, n))
}

/// The literal a parameter names, with its neighbours and domain.
struct Slot<'a> {
    expr: &'a Expr,
    before: Option<(&'a Expr, String)>,
    after: Option<(&'a Expr, String)>,
    note: &'static str,
    domain: Domain,
}

/// Resolves `.Pn` / `.Xn` / `.Yn` in one term.
fn shape_literal(
    t: &fcl_lang::ast::Term,
    prefix: &str,
    param: &Ident,
    whole: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<Located> {
    let parsed = parameter_name(param);
    let (slot, valid) = match &t.shape {
        Shape::Points(points) | Shape::Singletons(points) => {
            let ordered = matches!(t.shape, Shape::Points(_));
            point_slot(points, ordered, parsed, prefix)
        }
        Shape::Singleton(e) => (
            (parsed == Some(('P', 1))).then_some(Slot {
                expr: e,
                before: None,
                after: None,
                note: "",
                domain: Domain::Any,
            }),
            vec!["P1".to_string()],
        ),
        Shape::Named { kind, args } => {
            let n = args.len();
            let valid: Vec<String> = (1..=n).map(|k| format!("P{k}")).collect();
            let slot = match (parsed, vocab::lookup_term(&kind.name, Dialect::Fcl)) {
                (Some(('P', k)), Some(spelling)) if k <= n => {
                    Some(named_slot(spelling, args, k - 1, prefix))
                }
                _ => None,
            };
            (slot, valid)
        }
        Shape::Function(_) => {
            diags.push(
                Diagnostic::error(
                    Code::TuneParameter,
                    format!("term `{}` is a formula", t.name.name),
                    t.name.span,
                )
                .with_label("a FUNCTION term")
                .with_secondary(whole, "varied here")
                .with_note("only the literal numbers of shapes and point lists can be tuned"),
            );
            return None;
        }
    };
    let Some(slot) = slot else {
        diags.push(no_parameter(t, param, parsed, &valid));
        return None;
    };
    resolved(slot, param, whole, diags)
}

/// The slot `Xk` / `Yk` of a point list (`ordered` by x) or a `SINGLETONS` list, and
/// the parameter names it has.
fn point_slot<'a>(
    points: &'a [fcl_lang::ast::Point],
    ordered: bool,
    parsed: Option<(char, usize)>,
    prefix: &str,
) -> (Option<Slot<'a>>, Vec<String>) {
    let n = points.len();
    let valid: Vec<String> = (1..=n)
        .flat_map(|k| [format!("X{k}"), format!("Y{k}")])
        .collect();
    let slot = match parsed {
        Some(('X', k)) if k <= n => Some(Slot {
            expr: &points[k - 1].x,
            before: (k > 1).then(|| (&points[k - 2].x, format!("{prefix}.X{}", k - 1))),
            after: (k < n).then(|| (&points[k].x, format!("{prefix}.X{}", k + 1))),
            note: "the points of a membership function are ordered by x",
            domain: Domain::Any,
        }),
        Some(('Y', k)) if k <= n => Some(Slot {
            expr: &points[k - 1].y,
            before: None,
            after: None,
            note: "",
            domain: if ordered { Domain::Degree } else { Domain::Any },
        }),
        _ => None,
    };
    let slot = slot.map(|s| if ordered { s } else { unordered(s) });
    (slot, valid)
}

/// Term `t` has no parameter `param` (parsed as `parsed`); `valid` are the ones it has.
fn no_parameter(
    t: &fcl_lang::ast::Term,
    param: &Ident,
    parsed: Option<(char, usize)>,
    valid: &[String],
) -> Diagnostic {
    let d = Diagnostic::error(
        Code::TuneParameter,
        format!("term `{}` has no parameter `{}`", t.name.name, param.name),
        param.span,
    )
    .with_label("not a number of this term")
    .with_secondary(t.span, "the term");
    let what = match &t.shape {
        Shape::Points(_) | Shape::Singletons(_) => "a point list: Xn and Yn are point n's x and y",
        _ => "a shape: Pn is the n-th number as written",
    };
    let d = d.with_note(format!(
        "`{}` is {what}; its parameters: {}",
        t.name.name,
        valid.join(", ")
    ));
    // `P4` of a triangle is a count too far, not a misspelling of `P1`.
    let letter_fits = parsed.is_some_and(|(l, _)| valid.iter().any(|v| v.starts_with(l)));
    match closest(&param.name, valid.iter().map(String::as_str)) {
        Some(s) if !letter_fits => d.with_note(format!("did you mean `{s}`?")),
        _ => d,
    }
}

/// Singletons keep no order.
fn unordered(s: Slot<'_>) -> Slot<'_> {
    Slot {
        before: None,
        after: None,
        ..s
    }
}

/// The slot of written parameter `i` of a named shape: triangle and trapezoid vertices
/// are ordered, widths positive, heights degrees, the x values of a `DISCRETE` pair list
/// ordered; the rest (slopes, centres, coefficients) free.
fn named_slot<'a>(spelling: vocab::TermName, args: &'a [Expr], i: usize, prefix: &str) -> Slot<'a> {
    let n = args.len();
    // written index of each canonical position
    let written: Vec<usize> = spelling.to_canonical(&(0..n).collect::<Vec<_>>());
    let canonical = written.iter().position(|&w| w == i).unwrap_or(i);
    let at = |c: usize| (&args[written[c]], format!("{prefix}.P{}", written[c] + 1));
    let free = Slot {
        expr: &args[i],
        before: None,
        after: None,
        note: "",
        domain: Domain::Any,
    };
    let kind = spelling.kind;
    match kind.arity() {
        Arity::Fixed { params, .. } if canonical >= params => Slot {
            domain: Domain::Degree,
            ..free
        },
        Arity::Fixed { .. } => {
            let (vertices, note) = match kind {
                TermKind::Triangle => (3, "the vertices of a triangle are written a <= b <= c"),
                TermKind::Trapezoid => (
                    4,
                    "the vertices of a trapezoid are written a <= b <= c <= d",
                ),
                _ => (0, ""),
            };
            let widths: &[usize] = match kind {
                TermKind::Gaussian
                | TermKind::Bell
                | TermKind::Cosine
                | TermKind::Spike
                | TermKind::HalfWidthCosine => &[1],
                TermKind::GaussianProduct => &[1, 3],
                _ => &[],
            };
            if canonical < vertices {
                Slot {
                    before: (canonical > 0).then(|| at(canonical - 1)),
                    after: (canonical + 1 < vertices).then(|| at(canonical + 1)),
                    note,
                    ..free
                }
            } else if widths.contains(&canonical) {
                Slot {
                    domain: Domain::Positive,
                    ..free
                }
            } else {
                free
            }
        }
        Arity::Pairs { .. } if kind == TermKind::Discrete && i < n - n % 2 => {
            if i.is_multiple_of(2) {
                let pairs = n / 2;
                let k = i / 2;
                Slot {
                    before: (k > 0).then(|| at(i - 2)),
                    after: (k + 1 < pairs).then(|| at(i + 2)),
                    note: "the points of a membership function are ordered by x",
                    ..free
                }
            } else {
                Slot {
                    domain: Domain::Degree,
                    ..free
                }
            }
        }
        Arity::Pairs { height: true, .. } if n % 2 == 1 && i == n - 1 => Slot {
            domain: Domain::Degree,
            ..free
        },
        _ => free,
    }
}

/// Checks that a slot is a finite literal and builds its [`Located`] (block name left empty).
fn resolved(
    slot: Slot<'_>,
    param: &Ident,
    whole: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<Located> {
    let Some((value, span)) = literal(slot.expr) else {
        diags.push(
            Diagnostic::error(
                Code::TuneParameter,
                format!("`{}` is not a literal number", param.name),
                slot.expr.span(),
            )
            .with_label("an expression")
            .with_secondary(whole, "varied here")
            .with_note("write the number itself (e.g. `0.5`) to tune it"),
        );
        return None;
    };
    if !value.is_finite() {
        diags.push(
            Diagnostic::error(
                Code::TuneParameter,
                format!("`{}` is {value}", param.name),
                span,
            )
            .with_label("not a finite number")
            .with_secondary(whole, "varied here")
            .with_note("an infinite shoulder stays infinite; vary a finite vertex"),
        );
        return None;
    }
    let neighbour = |n: Option<(&Expr, String)>| {
        n.and_then(|(e, path)| literal(e).map(|(value, span)| Neighbour { path, span, value }))
    };
    Some(Located {
        block: String::new(),
        span,
        value,
        before: neighbour(slot.before),
        after: neighbour(slot.after),
        strict: false,
        order_note: slot.note,
        domain: slot.domain,
    })
}

/// `.RANGE.LO` / `.RANGE.HI`: the section's RANGE setting (the last one), else the
/// declaration's. Refused for an input whose terms are written out and that is not
/// `LOCK : RANGE`: its range has no effect on inference.
fn range(
    section: Option<&VarSection>,
    declared: Declared<'_>,
    prefix: &str,
    param: &Ident,
    whole: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<Located> {
    let var = declared.name;
    let written = section
        .and_then(|s| setting(s, "RANGE"))
        .and_then(|s| match &s.value {
            Value::Range { lo, hi, .. } => Some((lo, hi)),
            _ => None,
        })
        .or(declared.range.map(|(lo, hi)| (lo, hi)));
    let Some((lo, hi)) = written else {
        diags.push(
            Diagnostic::error(
                Code::TuneParameter,
                format!("variable `{}` has no RANGE written", var.name),
                var.span,
            )
            .with_label("no RANGE to tune")
            .with_secondary(whole, "varied here")
            .with_note("write `RANGE := (lo .. hi);` in its section"),
        );
        return None;
    };
    let upper = param.name.to_ascii_uppercase();
    let (expr, other, other_name) = match upper.as_str() {
        "LO" => (lo, hi, "HI"),
        "HI" => (hi, lo, "LO"),
        _ => {
            diags.push(no_range_end(param));
            return None;
        }
    };
    if !range_matters(section, declared.kind) {
        diags.push(
            Diagnostic::error(
                Code::TuneParameter,
                format!("the RANGE of `{}` has no effect here", var.name),
                whole,
            )
            .with_label("tuning it would change nothing")
            .with_secondary(expr.span(), "this end")
            .with_note(
                "an input's range does not enter inference unless it places a PARTITION or is `LOCK : RANGE`",
            ),
        );
        return None;
    }
    let slot = Slot {
        expr,
        before: None,
        after: None,
        note: "a RANGE is written (lo .. hi) with lo < hi",
        domain: Domain::Any,
    };
    let other = Some((other, format!("{prefix}.{other_name}")));
    let slot = if upper == "LO" {
        Slot {
            after: other,
            ..slot
        }
    } else {
        Slot {
            before: other,
            ..slot
        }
    };
    resolved(slot, param, whole, diags).map(|l| Located { strict: true, ..l })
}

/// A RANGE end other than LO or HI.
fn no_range_end(param: &Ident) -> Diagnostic {
    let d = Diagnostic::error(
        Code::TuneParameter,
        format!("a RANGE has no `{}`", param.name),
        param.span,
    )
    .with_label("expected LO or HI")
    .with_note("`.RANGE.LO` is the lower end, `.RANGE.HI` the upper end");
    match closest(&param.name, ["LO", "HI"]) {
        Some(s) => d.with_note(format!("did you mean `{s}`?")),
        None => d,
    }
}

/// Whether a variable's range enters inference: it places a PARTITION, is
/// `LOCK : RANGE`, or is an output's (it bounds the defuzzifier's integration and
/// Tsukamoto's inverse).
fn range_matters(section: Option<&VarSection>, kind: VarKind) -> bool {
    let has = |key: &str, word: Option<&str>| {
        section
            .and_then(|s| setting(s, key))
            .is_some_and(|s| match word {
                None => true,
                Some(w) => setting_names(&s.value)
                    .iter()
                    .any(|n| n.eq_ignore_ascii_case(w)),
            })
    };
    let partition = has("PARTITION", None);
    let locked = has("LOCK", Some("RANGE"));
    partition || locked || kind == VarKind::Output
}

/// The names in a setting's value (`LOCK : RANGE`, `(RANGE, PREVIOUS)`, `METHOD : COG`).
fn setting_names(v: &Value) -> Vec<&str> {
    fn one(v: &Value) -> Option<&str> {
        match v {
            Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => {
                Some(p.segments[0].name.as_str())
            }
            _ => None,
        }
    }
    match v {
        Value::List { items, .. } | Value::Alternatives { items, .. } => {
            items.iter().filter_map(one).collect()
        }
        other => one(other).into_iter().collect(),
    }
}
