//! `FUZZIFY`/`DEFUZZIFY` sections and `RULEBLOCK` settings: ranges, term shapes and the
//! operator, method and option names.

use fcl_lang::ast::{Expr, Ident, Point, Setting, Shape, Span, Term, Value, VarItem, VarKind};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::vocab::{
    self, Arity, DefuzzifierKind, Dialect, SNorm, TNorm, TermKind, WeightedType,
};

use super::degenerate;
use super::number;
use super::online;
use super::scope::{Scope, Var, is_key};
use super::suggest::did_you_mean;

/// Keys a `FUZZIFY` section accepts (also what an editor completes there).
pub const FUZZIFY_KEYS: &[&str] = &["RANGE", "PARTITION", "LOCK", "DESCRIPTION", "ENABLED"];
/// Keys a `DEFUZZIFY` section accepts (also what an editor completes there).
pub const DEFUZZIFY_KEYS: &[&str] = &[
    "RANGE",
    "PARTITION",
    "METHOD",
    "ACCU",
    "DEFAULT",
    "LOCK",
    "RESOLUTION",
    "WEIGHTED",
    "DESCRIPTION",
    "ENABLED",
];
/// The largest `RESOLUTION` accepted: beyond it one evaluation takes seconds.
const MAX_RESOLUTION: f64 = 1e7;
/// Keys a `RULEBLOCK` accepts (also what an editor completes there).
pub const RULEBLOCK_KEYS: &[&str] = &[
    "AND",
    "OR",
    "ACT",
    "ACCU",
    "ACTIVATION",
    "DESCRIPTION",
    "ENABLED",
];

/// Checks every variable's section: settings, range, terms.
pub fn check_sections(scope: &Scope, diags: &mut Vec<Diagnostic>) {
    let n_inputs = scope
        .vars
        .iter()
        .filter(|v| v.kind == VarKind::Input)
        .count();
    for var in &scope.vars {
        let range = var_range(var, diags);
        let Some(section) = var.section else { continue };
        let keys = if var.kind == VarKind::Input {
            FUZZIFY_KEYS
        } else {
            DEFUZZIFY_KEYS
        };
        let mut has_partition = None;
        for item in &section.items {
            match item {
                VarItem::Setting(setting) => {
                    if is_key(&setting.key.segments, "PARTITION") {
                        has_partition = Some(setting.span);
                    }
                    check_section_setting(setting, keys, diags);
                }
                VarItem::Term(term) => check_term(term, var, range, n_inputs, scope, diags),
            }
        }
        degenerate::check_output_widths(var, diags);
        if let (Some(at), None) = (has_partition, range) {
            diags.push(
                Diagnostic::error(
                    Code::MissingRange,
                    format!(
                        "`{}` is partitioned but has no RANGE to partition",
                        var.name()
                    ),
                    at,
                )
                .with_label("needs a RANGE")
                .with_note(format!(
                    "add `RANGE := (lo .. hi);` to the section of `{}`",
                    var.name()
                )),
            );
        }
    }
}

/// The variable's checked range (from its section's `RANGE` or its declaration), if valid.
fn var_range(var: &Var, diags: &mut Vec<Diagnostic>) -> Option<(f64, f64)> {
    let mut found = None;
    let unused = range_unused(var);
    if let Some((lo, hi)) = &var.decl.range {
        found = check_range(lo, hi, lo.span().join(hi.span()), unused, diags);
    }
    if let Some(section) = var.section {
        for item in &section.items {
            if let VarItem::Setting(s) = item
                && is_key(&s.key.segments, "RANGE")
            {
                match &s.value {
                    Value::Range { lo, hi, span } => {
                        found = check_range(lo, hi, *span, unused, diags);
                    }
                    other => diags.push(invalid_setting(
                        s,
                        other.span(),
                        "expected a range `(lo .. hi)`",
                    )),
                }
            }
        }
    }
    found
}

/// Whether no evaluation reads the variable's range: an output defuzzified by a weighted
/// average or sum (which never samples the range) whose range is not locked (not clamped).
fn range_unused(var: &Var) -> bool {
    let Some(section) = var.section.filter(|_| var.kind == VarKind::Output) else {
        return false;
    };
    let settings = || {
        section.items.iter().filter_map(|item| match item {
            VarItem::Setting(s) => Some(s),
            VarItem::Term(_) => None,
        })
    };
    let weighted = settings()
        .filter(|s| is_key(&s.key.segments, "METHOD"))
        .filter_map(|s| value_name(&s.value))
        .any(|n| defuzzifier(&n.name).is_some_and(DefuzzifierKind::is_weighted));
    let locked = settings()
        .filter(|s| is_key(&s.key.segments, "LOCK"))
        .any(|s| match &s.value {
            Value::List { items, .. } | Value::Alternatives { items, .. } => items
                .iter()
                .filter_map(value_name)
                .any(|n| n.name.eq_ignore_ascii_case("RANGE")),
            other => value_name(other).is_some_and(|n| n.name.eq_ignore_ascii_case("RANGE")),
        });
    weighted && !locked
}

fn check_range(
    lo: &Expr,
    hi: &Expr,
    span: Span,
    unused: bool,
    diags: &mut Vec<Diagnostic>,
) -> Option<(f64, f64)> {
    let ends = (
        number::require_finite(lo, "a range end"),
        number::require_finite(hi, "a range end"),
    );
    let (lo, hi) = match ends {
        (Ok(lo), Ok(hi)) => (lo, hi),
        (a, b) => {
            diags.extend(a.err().map(|d| *d));
            diags.extend(b.err().map(|d| *d));
            return None;
        }
    };
    if lo == hi && unused {
        diags.push(
            Diagnostic::warning(
                Code::UnusedEmptyRange,
                format!("the range ({lo} .. {hi}) is empty, but nothing reads it"),
                span,
            )
            .with_label("lower and upper end are equal")
            .with_note(
                "a weighted defuzzifier never samples the range of an unlocked output; \
                 fuzzylite's MATLAB exports write such ranges",
            ),
        );
        // No range to hold the terms against: they are not sampled.
        return None;
    }
    if lo == hi {
        diags.push(
            Diagnostic::error(
                Code::EmptyRange,
                format!("the range ({lo} .. {hi}) is empty"),
                span,
            )
            .with_label("lower and upper end are equal")
            .with_note("a variable's range must have a positive width"),
        );
        return None;
    }
    if lo > hi {
        diags.push(
            Diagnostic::error(
                Code::ReversedRange,
                format!("the range ({lo} .. {hi}) is reversed"),
                span,
            )
            .with_label("the lower end is above the upper end")
            .with_note(format!("write `({hi} .. {lo})`")),
        );
        return None;
    }
    if let Some(d) = degenerate::range_too_wide(lo, hi, span) {
        diags.push(d);
        return None;
    }
    Some((lo, hi))
}

fn invalid_setting(setting: &Setting, at: Span, expected: &str) -> Diagnostic {
    let key = setting
        .key
        .segments
        .iter()
        .map(|s| s.name.as_str())
        .collect::<Vec<_>>()
        .join(".");
    Diagnostic::error(Code::InvalidSetting, format!("invalid value for {key}"), at)
        .with_label(expected)
}

/// The single name a value consists of (`COG`, `MAX`), if it is one.
fn value_name(value: &Value) -> Option<&Ident> {
    match value {
        Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => Some(&p.segments[0]),
        _ => None,
    }
}

fn unknown_key(setting: &Setting, keys: &[&str], section: &str) -> Diagnostic {
    let key: Vec<&str> = setting
        .key
        .segments
        .iter()
        .map(|s| s.name.as_str())
        .collect();
    let key = key.join(".");
    let d = Diagnostic::error(
        Code::UnknownSetting,
        format!("`{key}` is not a setting of a {section}"),
        setting.key.span,
    )
    .with_label("unknown setting");
    let d = did_you_mean(d, &key, keys.iter().copied());
    d.with_note(format!("a {section} accepts {}", keys.join(", ")))
}

fn check_section_setting(setting: &Setting, keys: &[&'static str], diags: &mut Vec<Diagnostic>) {
    let section = if keys == FUZZIFY_KEYS {
        "FUZZIFY section"
    } else {
        "DEFUZZIFY section"
    };
    let Some(key) = known_key(setting, keys) else {
        diags.push(unknown_key(setting, keys, section));
        return;
    };
    let value = &setting.value;
    match key {
        "RANGE" => {} // checked with the variable's range
        "PARTITION" => {
            let ok = matches!(value, Value::List { items, .. }
                if items.len() >= 2 && items.iter().all(|i| value_name(i).is_some()));
            if !ok {
                diags.push(invalid_setting(
                    setting,
                    value.span(),
                    "expected two or more term names `(A, B, C)`",
                ));
            }
        }
        "METHOD" => check_name::<DefuzzifierKind>(
            setting,
            defuzzifier,
            DefuzzifierKind::ALL,
            |m| m.fcl_name(),
            Code::UnresolvedMethod,
            "a defuzzification method",
            diags,
        ),
        "ACCU" => check_name::<SNorm>(
            setting,
            SNorm::lookup,
            SNorm::ALL,
            |m| m.fcl_name(),
            Code::UnresolvedOperator,
            "an accumulation operator (an S-norm)",
            diags,
        ),
        "WEIGHTED" => check_name::<WeightedType>(
            setting,
            WeightedType::lookup,
            WeightedType::ALL,
            |m| m.fcl_name(),
            Code::UnresolvedMethod,
            "a weighting type",
            diags,
        ),
        "DEFAULT" => check_default(setting, diags),
        "LOCK" => {
            let names: Vec<Option<&Ident>> = match value {
                Value::List { items, .. } | Value::Alternatives { items, .. } => {
                    items.iter().map(value_name).collect()
                }
                other => vec![value_name(other)],
            };
            let ok = names.iter().all(|n| {
                n.is_some_and(|n| {
                    n.name.eq_ignore_ascii_case("RANGE") || n.name.eq_ignore_ascii_case("PREVIOUS")
                })
            });
            if !ok {
                diags.push(invalid_setting(
                    setting,
                    value.span(),
                    "expected `RANGE`, `PREVIOUS` or both",
                ));
            }
        }
        "RESOLUTION" => {
            let ok = match value {
                Value::Expr(e) => match number::eval(e) {
                    Ok(r) => (1.0..=MAX_RESOLUTION).contains(&r) && r.fract() == 0.0,
                    Err(d) => {
                        diags.push(*d);
                        return;
                    }
                },
                _ => false,
            };
            if !ok {
                diags.push(invalid_setting(
                    setting,
                    value.span(),
                    "expected a whole number of samples, from 1 to 10 000 000",
                ));
            }
        }
        "DESCRIPTION" | "ENABLED" => check_common(key, setting, diags),
        _ => unreachable!("every key in the section lists is handled"),
    }
}

fn known_key(setting: &Setting, keys: &[&'static str]) -> Option<&'static str> {
    keys.iter()
        .copied()
        .find(|k| is_key(&setting.key.segments, k))
}

/// Checks that a setting names a member of a vocabulary.
#[allow(clippy::too_many_arguments)]
fn check_name<T: Copy>(
    setting: &Setting,
    lookup: fn(&str) -> Option<T>,
    all: &[T],
    fcl_name: fn(T) -> &'static str,
    code: Code,
    what: &str,
    diags: &mut Vec<Diagnostic>,
) {
    let Some(name) = value_name(&setting.value) else {
        diags.push(invalid_setting(
            setting,
            setting.value.span(),
            &format!("expected the name of {what}"),
        ));
        return;
    };
    if lookup(&name.name).is_some() {
        return;
    }
    let known: Vec<&str> = all.iter().map(|m| fcl_name(*m)).collect();
    let d = Diagnostic::error(code, format!("`{}` is not {what}", name.name), name.span)
        .with_label(format!("expected {what}"));
    let d = did_you_mean(d, &name.name, known.iter().copied());
    diags.push(d.with_note(format!("known: {}", known.join(", "))));
}

/// `DEFAULT := number | NC` (NaN and infinities allowed: they are what an engine returns
/// when no rule fires).
fn check_default(setting: &Setting, diags: &mut Vec<Diagnostic>) {
    let items: Vec<&Value> = match &setting.value {
        Value::Alternatives { items, .. } => items.iter().collect(),
        other => vec![other],
    };
    for item in items {
        if value_name(item).is_some_and(|n| n.name.eq_ignore_ascii_case("NC")) {
            continue;
        }
        match item {
            Value::Expr(Expr::Path(_))
            | Value::Expr(Expr::Call { .. })
            | Value::Expr(Expr::Number { .. })
            | Value::Expr(Expr::Unary { .. })
            | Value::Expr(Expr::Binary { .. }) => {
                let Value::Expr(e) = item else { unreachable!() };
                if let Err(d) = number::eval(e) {
                    diags.push(d.with_note("DEFAULT is a number (`nan` allowed), `NC` (keep the previous value), or both: `nan | NC`"));
                }
            }
            other => diags.push(invalid_setting(
                setting,
                other.span(),
                "expected a number or `NC`",
            )),
        }
    }
}

/// Looks a defuzzifier up by name. Besides the shared vocabulary it reads jFuzzyLogic's
/// `COGF` ("centre of gravity for functions"), which is the weighted average of the
/// FUNCTION terms' values, i.e. [`DefuzzifierKind::WeightedAverage`].
pub fn defuzzifier(name: &str) -> Option<DefuzzifierKind> {
    DefuzzifierKind::lookup(name).or_else(|| {
        name.eq_ignore_ascii_case("COGF")
            .then_some(DefuzzifierKind::WeightedAverage)
    })
}

/// `DESCRIPTION := "text";` and `ENABLED := TRUE | FALSE;`, accepted wherever fuzzylite
/// has them (variables, rule blocks) so that imported FLL round-trips.
fn check_common(key: &str, setting: &Setting, diags: &mut Vec<Diagnostic>) {
    let ok = match key {
        "DESCRIPTION" => matches!(setting.value, Value::Str { .. }),
        _ => value_name(&setting.value).is_some_and(|n| {
            n.name.eq_ignore_ascii_case("TRUE") || n.name.eq_ignore_ascii_case("FALSE")
        }),
    };
    if !ok {
        let expected = if key == "DESCRIPTION" {
            "expected a string"
        } else {
            "expected TRUE or FALSE"
        };
        diags.push(invalid_setting(setting, setting.value.span(), expected));
    }
}

/// Whether an `ENABLED` setting among `settings` says FALSE.
pub fn disabled<'a>(mut settings: impl Iterator<Item = &'a Setting>) -> bool {
    settings.any(|s| {
        is_key(&s.key.segments, "ENABLED")
            && value_name(&s.value).is_some_and(|n| n.name.eq_ignore_ascii_case("FALSE"))
    })
}

/// Checks one `RULEBLOCK` setting.
pub fn check_ruleblock_setting(setting: &Setting, diags: &mut Vec<Diagnostic>) {
    let Some(key) = known_key(setting, RULEBLOCK_KEYS) else {
        diags.push(unknown_key(setting, RULEBLOCK_KEYS, "RULEBLOCK"));
        return;
    };
    match key {
        "AND" | "ACT" => check_name::<TNorm>(
            setting,
            TNorm::lookup,
            TNorm::ALL,
            |m| m.fcl_name(),
            Code::UnresolvedOperator,
            "a T-norm",
            diags,
        ),
        "OR" | "ACCU" => check_name::<SNorm>(
            setting,
            SNorm::lookup,
            SNorm::ALL,
            |m| m.fcl_name(),
            Code::UnresolvedOperator,
            "an S-norm",
            diags,
        ),
        "ACTIVATION" => {
            if let Err(d) = super::activation::activation(&setting.value) {
                diags.push(*d);
            }
        }
        "DESCRIPTION" | "ENABLED" => check_common(key, setting, diags),
        _ => unreachable!("every RULEBLOCK key is handled"),
    }
}

fn check_points(points: &[Point], range_check: bool, diags: &mut Vec<Diagnostic>) -> Vec<f64> {
    let mut xs = Vec::with_capacity(points.len());
    let mut previous: Option<(f64, Span)> = None;
    for point in points {
        let x = number::require_finite(&point.x, "a point's x");
        let y = number::require_finite(&point.y, "a membership degree");
        match &y {
            Ok(y) if range_check && !(0.0..=1.0).contains(y) => diags.push(
                Diagnostic::error(
                    Code::InvalidNumber,
                    format!("membership degree {y} is outside [0, 1]"),
                    point.y.span(),
                )
                .with_label("expected a degree between 0 and 1"),
            ),
            Ok(_) => {}
            Err(d) => diags.push((**d).clone()),
        }
        match x {
            Ok(x) => {
                if let Some((px, pspan)) = previous
                    && x < px
                {
                    diags.push(
                        Diagnostic::error(
                            Code::UnorderedPoints,
                            format!("point x = {x} comes after x = {px}"),
                            point.span,
                        )
                        .with_label("x goes backwards here")
                        .with_secondary(pspan, "the previous point")
                        .with_note("the points of a membership function must be ordered by x"),
                    );
                }
                previous = Some((x, point.span));
                if y.as_ref().is_ok_and(|&y| y > 0.0) {
                    xs.push(x);
                }
            }
            Err(d) => diags.push(*d),
        }
    }
    xs
}

/// The canonical parameters that mark where a shape is fully or mostly true (peaks,
/// shoulders, centres), for the outside-the-range warning. Feet are left out on purpose:
/// a foot beyond the range is the usual way to write a shoulder.
fn core_params(kind: TermKind) -> &'static [usize] {
    use TermKind::*;
    match kind {
        Triangle => &[1],
        Trapezoid | PiShape => &[1, 2],
        Rectangle => &[0, 1],
        Arc | Ramp | SShape => &[1],
        SemiEllipse => &[0, 1],
        ZShape => &[0],
        Concave | Gaussian | Bell | Cosine | Spike | Sigmoid | Binary | HalfWidthCosine => &[0],
        GaussianProduct => &[0, 2],
        SigmoidDifference | SigmoidProduct => &[0, 3],
        ClampedSigmoidDifference => &[1, 3],
        Discrete | Singletons | Constant | Linear | Function => &[],
    }
}

fn check_term(
    term: &Term,
    owner: &Var,
    range: Option<(f64, f64)>,
    n_inputs: usize,
    scope: &Scope,
    diags: &mut Vec<Diagnostic>,
) {
    let xs: Vec<f64> = match &term.shape {
        Shape::Points(points) => check_points(points, true, diags),
        Shape::Singletons(points) => check_points(points, false, diags),
        Shape::Singleton(value) => match number::require_finite(value, "a singleton's position") {
            Ok(v) => vec![v],
            Err(d) => {
                diags.push(*d);
                Vec::new()
            }
        },
        Shape::Function(expr) => {
            let lookup = |name: &str| scope_ref(scope, name);
            if let Err(d) = crate::expr::to_runtime(expr, &lookup) {
                diags.push(*d);
            }
            Vec::new()
        }
        Shape::Named { kind, args } => check_named(term, owner, kind, args, n_inputs, scope, diags),
    };
    let Some((lo, hi)) = range else { return };
    let slack = 1e-9 * (hi - lo);
    let outside: Vec<f64> = xs
        .into_iter()
        .filter(|&x| x.is_finite() && (x < lo - slack || x > hi + slack))
        .collect();
    if let Some(worst) = outside.iter().copied().max_by(|a, b| {
        (a - a.clamp(lo, hi))
            .abs()
            .total_cmp(&(b - b.clamp(lo, hi)).abs())
    }) {
        diags.push(
            Diagnostic::warning(
                Code::TermOutsideRange,
                format!(
                    "term `{}` peaks at x = {worst}, outside the range ({lo} .. {hi})",
                    term.name.name
                ),
                term.span,
            )
            .with_label("mostly outside the variable's range")
            .with_note("inputs rarely reach it, and integral defuzzifiers sample only the range"),
        );
    }
}

/// What a formula's variable name refers to.
pub fn scope_ref(scope: &Scope, name: &str) -> Option<crate::expr::VarRef> {
    let v = scope.var(name)?;
    let kind = scope.vars[v].kind;
    let index = scope.vars[..v].iter().filter(|w| w.kind == kind).count();
    match kind {
        VarKind::Input => Some(crate::expr::VarRef::Input(index)),
        VarKind::Output => Some(crate::expr::VarRef::Output(index)),
        VarKind::Local => None,
    }
}

/// Checks a named shape `kind(args)` of `owner`'s term: a known kind, its arity, finite
/// (or, for shoulders and Binary, infinite) constant parameters or parameters that follow
/// an input, and ordered vertices. Returns the core parameters that the range checks
/// read, or nothing where the shape is wrong or follows an input (then the engine checks
/// it at run time).
fn check_named(
    term: &Term,
    owner: &Var,
    kind: &Ident,
    args: &[Expr],
    n_inputs: usize,
    scope: &Scope,
    diags: &mut Vec<Diagnostic>,
) -> Vec<f64> {
    let Some(name) = vocab::lookup_term(&kind.name, Dialect::Fcl) else {
        diags.push(unknown_term_kind(kind));
        return Vec::new();
    };
    if let Err(d) = check_arity(term, kind, name.kind, args.len(), n_inputs) {
        diags.push(d);
        return Vec::new();
    }
    let values = match parameter_values(args, name.kind, owner, scope) {
        Ok(Some(values)) => values,
        Ok(None) => return Vec::new(),
        Err(d) => {
            diags.push(d);
            return Vec::new();
        }
    };
    let canonical = name.to_canonical(&values);
    check_vertex_order(name.kind, &canonical, args, diags);
    core_params(name.kind)
        .iter()
        .filter_map(|&i| canonical.get(i).copied())
        .collect()
}

/// The error for a membership-function kind that is none of [`TermKind::ALL`], with the
/// closest known name or alias.
fn unknown_term_kind(kind: &Ident) -> Diagnostic {
    let known: Vec<&str> = TermKind::ALL.iter().map(|k| k.name()).collect();
    let d = Diagnostic::error(
        Code::UnresolvedTermKind,
        format!("unknown membership function `{}`", kind.name),
        kind.span,
    )
    .with_label("expected a membership-function kind");
    let aliases = TermKind::ALL
        .iter()
        .flat_map(|k| k.aliases().iter().copied().chain([k.fcl_name()]));
    let d = did_you_mean(d, &kind.name, known.iter().copied().chain(aliases));
    d.with_note(format!("known kinds: {}", known.join(", ")))
}

/// An error unless `n` parameters fit the arity of `shape` (a `Linear` term takes one
/// coefficient per input, `n_inputs`, and optionally a constant).
fn check_arity(
    term: &Term,
    kind: &Ident,
    shape: TermKind,
    n: usize,
    n_inputs: usize,
) -> Result<(), Diagnostic> {
    let (ok, expected) = match shape.arity() {
        Arity::Fixed { params, height } => (
            n == params || (height && n == params + 1),
            if height {
                format!("{params} parameters (or {} with a height)", params + 1)
            } else {
                format!("{params} parameters")
            },
        ),
        Arity::Pairs { min_pairs, height } => (
            n >= 2 * min_pairs && (n.is_multiple_of(2) || height),
            format!("x y pairs (at least {min_pairs})"),
        ),
        Arity::Coefficients => (
            n == n_inputs || n == n_inputs + 1,
            format!("{n_inputs} coefficients, one per input, and optionally a constant"),
        ),
        Arity::Formula => (true, String::new()),
    };
    if ok {
        return Ok(());
    }
    Err(Diagnostic::error(
        Code::ShapeArity,
        format!("`{}` takes {expected}, but {n} are given", kind.name),
        term.span,
    )
    .with_label(format!("{n} parameters"))
    .with_secondary(kind.span, format!("a {} term", shape.name())))
}

/// The constant parameters of a `shape` term, `None` when some parameter follows an input
/// (it has no value to check), or the first parameter's error: NaN, or infinite where
/// the shape takes no infinite parameter (fuzzylite's Binary takes an infinite
/// direction; Triangle and Trapezoid feet may be infinite, as shoulders).
fn parameter_values(
    args: &[Expr],
    shape: TermKind,
    owner: &Var,
    scope: &Scope,
) -> Result<Option<Vec<f64>>, Diagnostic> {
    let infinite_ok = matches!(
        shape,
        TermKind::Binary | TermKind::Triangle | TermKind::Trapezoid
    );
    let mut values = Vec::with_capacity(args.len());
    let mut follows_input = false;
    for arg in args {
        let value = match number::eval(arg) {
            Ok(v) if v.is_nan() || (v.is_infinite() && !infinite_ok) => {
                Err(Box::new(number::non_finite(arg, v, "a shape parameter")))
            }
            other => other,
        };
        match value {
            Ok(v) => values.push(v),
            Err(d) => match online::check_parameter(arg, shape, owner, scope) {
                Some(Ok(())) => follows_input = true,
                Some(Err(error)) => return Err(error),
                None => return Err(*d),
            },
        }
    }
    Ok((!follows_input).then_some(values))
}

/// An error where the vertices of a triangle (`a <= b <= c`) or trapezoid (`a <= b <= c
/// <= d`), in canonical order, are out of order, at the first vertex below its
/// predecessor.
fn check_vertex_order(
    shape: TermKind,
    canonical: &[f64],
    args: &[Expr],
    diags: &mut Vec<Diagnostic>,
) {
    let (vertices, names) = match shape {
        TermKind::Triangle => (3, "a <= b <= c"),
        TermKind::Trapezoid => (4, "a <= b <= c <= d"),
        _ => return,
    };
    if let Some(w) = canonical[..vertices.min(canonical.len())]
        .windows(2)
        .position(|w| w[0] > w[1])
    {
        diags.push(
            Diagnostic::error(
                Code::UnorderedPoints,
                format!("the vertices of this {} are out of order", shape.name()),
                args[w + 1].span(),
            )
            .with_label(format!(
                "{} is below the vertex before it",
                canonical[w + 1]
            ))
            .with_secondary(args[w].span(), "the vertex before")
            .with_note(format!("a {} is written {names}", shape.name())),
        );
    }
}
