//! Lowering checked function blocks to [`FuzzySystem`]s: names become indices, shapes
//! become runtime terms, and every setting the source leaves out gets the value the
//! dialect it came from would use.
//!
//! # Conventions
//!
//! A `DEFUZZIFY` section with a `RANGE` is read the fuzzylite way, one without the
//! jFuzzyLogic way (fuzzylite always writes ranges, jFuzzyLogic never does):
//!
//! | setting left out | with `RANGE` (fuzzylite) | without `RANGE` (jFuzzyLogic) |
//! |---|---|---|
//! | range | as written | union of the terms' universes as jFuzzyLogic estimates them (Gaussian mean ± 4σ, bell centre ± 999^(1/2b)·a, sigmoid centre ± 9/\|gain\|, point and vertex extents) |
//! | `RESOLUTION` of COG, COA, LM, RM, MM | 100 (fuzzylite's FCL default) | 1000 (jFuzzyLogic samples 1000 points) |
//! | `ACCU` | `MAX` for integral methods, none for weighted ones | `SUM` (jFuzzyLogic's default accumulation) |
//!
//! Everywhere: `METHOD` defaults to `COG` (IEC); `COGS` is the weighted average;
//! `DEFAULT` defaults to NaN, `DEFAULT := NC` (or `nan | NC`) keeps the previous value
//! (fuzzylite's lock-previous); `LOCK : RANGE` clamps. `ACCU` is read from the `DEFUZZIFY`
//! section (fuzzylite) or, failing that, from a `RULEBLOCK` whose rules write the output
//! (jFuzzyLogic). In a `RULEBLOCK`, `ACT` (implication) defaults to `MIN`; when only one
//! of `AND`/`OR` is given the other is its De Morgan dual, as jFuzzyLogic sets them
//! (MIN/MAX, PROD/ASUM, BDIF/BSUM, DMIN/DMAX, NIPMIN/NIPMAX, HAMACHER/EINSTEIN); with
//! neither, `MIN`/`MAX`. A bare number as an output term is a Takagi-Sugeno `Constant`, as
//! an input term a singleton; `IS NOT t` is the `not` hedge; `x IS any` is the `any`
//! hedge. A function block without a name takes the stem of the source's file name.

#![allow(
    clippy::result_large_err,
    reason = "lowering errors are a cold path returned once per block; boxing them only adds noise"
)]

use fcl_lang::ast::{
    self, Condition, Expr, FbMember, File, FunctionBlock, Point, RuleBlockItem, Setting, Shape,
    Value, VarItem, VarKind,
};
use fcl_lang::desugar::desugar;
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::vocab::{self, Arity, DefuzzifierKind, Dialect, TermKind, WeightedType};
use fcl_runtime::fuzzy::{
    Activation, Antecedent, Consequent, Defuzzifier, FuzzySystem, Hedge, InputVariable, NamedTerm,
    OutputVariable, Proposition, Rule, RuleBlock, SNorm, TNorm, Term, VariableRef, WeightedKind,
};

use crate::check::activation::activation;
use crate::check::scope::{Scope, Var, is_key};
use crate::check::{self, defuzzifier, disabled, number, scope_ref};

mod online;

/// Resolution of integral defuzzifiers in sections with a `RANGE` (fuzzylite's default).
pub const FUZZYLITE_RESOLUTION: usize = 100;
/// Resolution of integral defuzzifiers in sections without a `RANGE` (jFuzzyLogic samples
/// 1000 points).
pub const JFUZZYLOGIC_RESOLUTION: usize = 1000;

/// The result of compiling a source: one system per function block, and the warnings.
#[derive(Clone, Debug)]
pub struct Compiled {
    /// The lowered systems in source order.
    pub systems: Vec<FuzzySystem>,
    /// The checker's warnings (a compiled source has no errors).
    pub warnings: Vec<Diagnostic>,
}

impl Compiled {
    /// The system lowered from the function block called `name`.
    pub fn system(&self, name: &str) -> Option<&FuzzySystem> {
        self.systems.iter().find(|s| s.name == name)
    }
}

/// Parses (as [`crate::model::parse_fcl`]), checks and lowers every `FUNCTION_BLOCK` of `source`. `name` is the source's
/// file name: it names unnamed blocks (by its stem). On failure the diagnostics hold every
/// error and warning, in source order.
pub fn compile_source(name: &str, source: &str) -> Result<Compiled, Vec<Diagnostic>> {
    let file = crate::model::parse_fcl(source).map_err(|d| vec![d])?;
    let stem = std::path::Path::new(name)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    lower_named(&file, &stem)
}

/// Checks and lowers every `FUNCTION_BLOCK` of a parsed (or imported) file. Unnamed blocks
/// get the empty name.
pub fn lower_file(file: &File) -> Result<Compiled, Vec<Diagnostic>> {
    lower_named(file, "")
}

fn lower_named(file: &File, unnamed: &str) -> Result<Compiled, Vec<Diagnostic>> {
    let diags = check::check(file);
    if check::has_errors(&diags) {
        return Err(diags);
    }
    let desugared = desugar(file);
    let mut systems = Vec::new();
    let mut errors = Vec::new();
    for block in desugared.function_blocks() {
        match lower_block(block, unnamed) {
            Ok(system) => {
                debug_assert_eq!(
                    system.validate(),
                    Ok(()),
                    "lowering produced an invalid system"
                );
                systems.push(system);
            }
            Err(mut e) => errors.append(&mut e),
        }
    }
    if errors.is_empty() {
        Ok(Compiled {
            systems,
            warnings: diags,
        })
    } else {
        errors.extend(diags);
        errors.sort_by_key(|d| (d.span.start, !d.is_error(), d.span.end));
        Err(errors)
    }
}

/// An error about something the checker accepts but the runtime cannot represent.
fn unsupported(span: ast::Span, message: impl Into<String>) -> Diagnostic {
    Diagnostic::error(Code::Unsupported, message, span).with_label("not supported by the engine")
}

/// Settings of a section by key (last one wins, as in every engine we follow).
fn setting<'a>(items: &'a [VarItem], key: &str) -> Option<&'a Setting> {
    items.iter().rev().find_map(|item| match item {
        VarItem::Setting(s) if is_key(&s.key.segments, key) => Some(s),
        _ => None,
    })
}

/// The single name a value consists of.
fn value_name(value: &Value) -> Option<&str> {
    match value {
        Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => Some(&p.segments[0].name),
        _ => None,
    }
}

/// The names in a value (`RANGE`, `(RANGE, PREVIOUS)`, `nan | NC`).
fn names_in(value: &Value) -> Vec<&str> {
    match value {
        Value::List { items, .. } | Value::Alternatives { items, .. } => {
            items.iter().filter_map(value_name).collect()
        }
        other => value_name(other).into_iter().collect(),
    }
}

fn lower_block(block: &FunctionBlock, unnamed: &str) -> Result<FuzzySystem, Vec<Diagnostic>> {
    let mut ignored = Vec::new();
    let scope = Scope::build(block, &mut ignored);
    let mut errors = Vec::new();
    let accu_from_blocks = ruleblock_accumulations(block, &scope);
    let mut inputs = Vec::new();
    let mut outputs = Vec::new();
    for (v, var) in scope.vars.iter().enumerate() {
        match var.kind {
            VarKind::Input => match lower_input(var, &scope) {
                Ok(input) => inputs.push(input),
                Err(e) => errors.push(e),
            },
            VarKind::Output => match lower_output(var, &scope, accu_from_blocks[v]) {
                Ok(output) => outputs.push(output),
                Err(e) => errors.push(e),
            },
            VarKind::Local => errors.push(unsupported(
                var.decl.name.span,
                format!(
                    "local variable `{}`: the engine has inputs and outputs only",
                    var.name()
                ),
            )),
        }
    }
    let mut rule_blocks = Vec::new();
    for member in &block.members {
        if let FbMember::RuleBlock(rb) = member {
            match lower_rule_block(rb, &scope) {
                Ok(b) => rule_blocks.push(b),
                Err(mut e) => errors.append(&mut e),
            }
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(FuzzySystem {
        name: block
            .name
            .as_ref()
            .map_or_else(|| unnamed.to_string(), |n| n.name.clone()),
        inputs,
        outputs,
        rule_blocks,
    })
}

/// For each variable, the `ACCU` of the first rule block that writes it.
fn ruleblock_accumulations(block: &FunctionBlock, scope: &Scope) -> Vec<Option<SNorm>> {
    let mut accu = vec![None; scope.vars.len()];
    for member in &block.members {
        let FbMember::RuleBlock(rb) = member else {
            continue;
        };
        let Some(norm) = rb.items.iter().find_map(|item| match item {
            RuleBlockItem::Setting(s) if is_key(&s.key.segments, "ACCU") => {
                value_name(&s.value).and_then(s_norm)
            }
            _ => None,
        }) else {
            continue;
        };
        for item in &rb.items {
            if let RuleBlockItem::Rule(rule) = item {
                for c in &rule.conclusions {
                    if let Some(v) = scope.var(&c.var.name) {
                        accu[v].get_or_insert(norm);
                    }
                }
            }
        }
    }
    accu
}

fn t_norm(name: &str) -> Option<TNorm> {
    Some(match vocab::TNorm::lookup(name)? {
        vocab::TNorm::Minimum => TNorm::Minimum,
        vocab::TNorm::AlgebraicProduct => TNorm::AlgebraicProduct,
        vocab::TNorm::BoundedDifference => TNorm::BoundedDifference,
        vocab::TNorm::DrasticProduct => TNorm::DrasticProduct,
        vocab::TNorm::EinsteinProduct => TNorm::EinsteinProduct,
        vocab::TNorm::HamacherProduct => TNorm::HamacherProduct,
        vocab::TNorm::NilpotentMinimum => TNorm::NilpotentMinimum,
    })
}

fn s_norm(name: &str) -> Option<SNorm> {
    Some(match vocab::SNorm::lookup(name)? {
        vocab::SNorm::Maximum => SNorm::Maximum,
        vocab::SNorm::AlgebraicSum => SNorm::AlgebraicSum,
        vocab::SNorm::BoundedSum => SNorm::BoundedSum,
        vocab::SNorm::DrasticSum => SNorm::DrasticSum,
        vocab::SNorm::EinsteinSum => SNorm::EinsteinSum,
        vocab::SNorm::HamacherSum => SNorm::HamacherSum,
        vocab::SNorm::NilpotentMaximum => SNorm::NilpotentMaximum,
        vocab::SNorm::NormalizedSum => SNorm::NormalizedSum,
        vocab::SNorm::UnboundedSum => SNorm::UnboundedSum,
    })
}

/// jFuzzyLogic's De Morgan partner of a conjunction.
fn dual_of_and(and: TNorm) -> SNorm {
    match and {
        TNorm::Minimum => SNorm::Maximum,
        TNorm::AlgebraicProduct => SNorm::AlgebraicSum,
        TNorm::BoundedDifference => SNorm::BoundedSum,
        TNorm::DrasticProduct => SNorm::DrasticSum,
        TNorm::NilpotentMinimum => SNorm::NilpotentMaximum,
        TNorm::HamacherProduct | TNorm::EinsteinProduct => SNorm::EinsteinSum,
    }
}

/// jFuzzyLogic's De Morgan partner of a disjunction (`MIN` where it has none).
fn dual_of_or(or: SNorm) -> TNorm {
    match or {
        SNorm::Maximum => TNorm::Minimum,
        SNorm::AlgebraicSum => TNorm::AlgebraicProduct,
        SNorm::BoundedSum => TNorm::BoundedDifference,
        SNorm::DrasticSum => TNorm::DrasticProduct,
        SNorm::NilpotentMaximum => TNorm::NilpotentMinimum,
        SNorm::EinsteinSum | SNorm::HamacherSum => TNorm::HamacherProduct,
        SNorm::NormalizedSum | SNorm::UnboundedSum => TNorm::Minimum,
    }
}

/// The `(lo, hi)` of a `RANGE` setting or the declaration, if written.
fn written_range(var: &Var) -> Option<(f64, f64)> {
    let from_section = var
        .section
        .and_then(|s| setting(&s.items, "RANGE"))
        .and_then(|s| match &s.value {
            Value::Range { lo, hi, .. } => Some((lo, hi)),
            _ => None,
        });
    let (lo, hi) = from_section.or_else(|| var.decl.range.as_ref().map(|(lo, hi)| (lo, hi)))?;
    Some((number::eval(lo).ok()?, number::eval(hi).ok()?))
}

/// Whether the section of `var` says `ENABLED := FALSE;`.
fn var_disabled(var: &Var) -> bool {
    var.section.is_some_and(|s| {
        disabled(s.items.iter().filter_map(|item| match item {
            VarItem::Setting(s) => Some(s),
            VarItem::Term(_) => None,
        }))
    })
}

fn lock_names(var: &Var) -> Vec<String> {
    var.section
        .and_then(|s| setting(&s.items, "LOCK"))
        .map(|s| {
            names_in(&s.value)
                .into_iter()
                .map(str::to_ascii_uppercase)
                .collect()
        })
        .unwrap_or_default()
}

fn terms_of<'a>(var: &Var<'a>) -> impl Iterator<Item = &'a ast::Term> {
    var.section.into_iter().flat_map(|s| {
        s.items.iter().filter_map(|item| match item {
            VarItem::Term(t) => Some(t),
            VarItem::Setting(_) => None,
        })
    })
}

fn lower_terms(var: &Var, scope: &Scope, output: bool) -> Result<Vec<NamedTerm>, Diagnostic> {
    let n_inputs = scope
        .vars
        .iter()
        .filter(|v| v.kind == VarKind::Input)
        .count();
    terms_of(var)
        .map(|t| lower_term(t, scope, output, n_inputs))
        .collect()
}

fn lower_input(var: &Var, scope: &Scope) -> Result<InputVariable, Diagnostic> {
    let terms = lower_terms(var, scope, false)?;
    let (min, max) = written_range(var).unwrap_or_else(|| universe(&terms));
    Ok(InputVariable {
        name: var.name().to_string(),
        min,
        max,
        enabled: !var_disabled(var),
        lock_range: lock_names(var).iter().any(|n| n == "RANGE"),
        terms,
    })
}

fn lower_output(
    var: &Var,
    scope: &Scope,
    block_accu: Option<SNorm>,
) -> Result<OutputVariable, Diagnostic> {
    let terms = lower_terms(var, scope, true)?;
    let range = written_range(var);
    let fuzzylite_style = range.is_some();
    let (min, max) = range.unwrap_or_else(|| universe(&terms));
    let items: &[VarItem] = var.section.map_or(&[], |s| &s.items);
    let method = setting(items, "METHOD")
        .and_then(|s| value_name(&s.value))
        .and_then(defuzzifier)
        .unwrap_or(DefuzzifierKind::Centroid);
    let resolution = setting(items, "RESOLUTION")
        .and_then(|s| match &s.value {
            Value::Expr(e) => number::eval(e).ok(),
            _ => None,
        })
        .map(|r| r as usize)
        .unwrap_or(if fuzzylite_style {
            FUZZYLITE_RESOLUTION
        } else {
            JFUZZYLOGIC_RESOLUTION
        });
    let kind = match setting(items, "WEIGHTED")
        .and_then(|s| value_name(&s.value))
        .and_then(WeightedType::lookup)
    {
        Some(WeightedType::TakagiSugeno) => WeightedKind::TakagiSugeno,
        Some(WeightedType::Tsukamoto) => WeightedKind::Tsukamoto,
        Some(WeightedType::Automatic) | None => WeightedKind::Automatic,
    };
    let defuzzifier = match method {
        DefuzzifierKind::Centroid => Defuzzifier::Centroid { resolution },
        DefuzzifierKind::Bisector => Defuzzifier::Bisector { resolution },
        DefuzzifierKind::SmallestOfMaximum => Defuzzifier::SmallestOfMaximum { resolution },
        DefuzzifierKind::LargestOfMaximum => Defuzzifier::LargestOfMaximum { resolution },
        DefuzzifierKind::MeanOfMaximum => Defuzzifier::MeanOfMaximum { resolution },
        DefuzzifierKind::MeanOfAllMaxima => Defuzzifier::MeanOfAllMaxima { resolution },
        DefuzzifierKind::NearestBisector => Defuzzifier::NearestBisector { resolution },
        DefuzzifierKind::WeightedAverage => Defuzzifier::WeightedAverage { kind },
        DefuzzifierKind::WeightedSum => Defuzzifier::WeightedSum { kind },
        DefuzzifierKind::GroupedWeightedAverage => Defuzzifier::GroupedWeightedAverage { kind },
        DefuzzifierKind::GroupedWeightedSum => Defuzzifier::GroupedWeightedSum { kind },
        DefuzzifierKind::ExactCentroid => Defuzzifier::ExactCentroid,
    };
    let section_accu = setting(items, "ACCU")
        .and_then(|s| value_name(&s.value))
        .and_then(s_norm);
    let aggregation = section_accu.or(block_accu).or(if !fuzzylite_style {
        Some(SNorm::UnboundedSum)
    } else if defuzzifier.is_integral() {
        Some(SNorm::Maximum)
    } else {
        None
    });
    let (mut default, mut lock_previous) = (f64::NAN, false);
    if let Some(s) = setting(items, "DEFAULT") {
        let alternatives: Vec<&Value> = match &s.value {
            Value::Alternatives { items, .. } => items.iter().collect(),
            other => vec![other],
        };
        for alt in alternatives {
            if value_name(alt).is_some_and(|n| n.eq_ignore_ascii_case("NC")) {
                lock_previous = true;
            } else if let Value::Expr(e) = alt
                && let Ok(v) = number::eval(e)
            {
                default = v;
            }
        }
    }
    let locks = lock_names(var);
    Ok(OutputVariable {
        name: var.name().to_string(),
        min,
        max,
        enabled: !var_disabled(var),
        lock_range: locks.iter().any(|n| n == "RANGE"),
        terms,
        aggregation,
        defuzzifier,
        default,
        lock_previous: lock_previous || locks.iter().any(|n| n == "PREVIOUS"),
    })
}

/// The smallest interval holding every term's universe, as jFuzzyLogic estimates it;
/// `(0, 0)` for a variable without terms.
fn universe(terms: &[NamedTerm]) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut extend = |a: f64, b: f64| {
        for x in [a, b] {
            if x.is_finite() {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
    };
    for t in terms {
        match &t.term {
            Term::Gaussian { mean, std_dev } => extend(mean - 4.0 * std_dev, mean + 4.0 * std_dev),
            Term::Bell {
                center,
                width,
                slope,
            } => {
                let delta = 999f64.powf(1.0 / (2.0 * slope)) * width;
                extend(center - delta, center + delta);
            }
            Term::Sigmoid { inflection, slope } => {
                extend(
                    inflection - 9.0 / slope.abs(),
                    inflection + 9.0 / slope.abs(),
                );
            }
            Term::Triangle { a, c, .. } => extend(*a, *c),
            Term::Trapezoid { a, d, .. } => extend(*a, *d),
            Term::Discrete { points } | Term::Singletons { points } => {
                for p in points {
                    extend(p.0, p.0);
                }
            }
            Term::Constant { value } => extend(*value, *value),
            Term::GaussianProduct {
                mean_a,
                std_dev_a,
                mean_b,
                std_dev_b,
            }
            | Term::Gauss2 {
                mean1: mean_a,
                std_dev1: std_dev_a,
                mean2: mean_b,
                std_dev2: std_dev_b,
            } => {
                extend(mean_a - 4.0 * std_dev_a, mean_b + 4.0 * std_dev_b);
            }
            Term::Cosine { center, width } | Term::Spike { center, width } => {
                extend(center - width / 2.0, center + width / 2.0);
            }
            Term::Binary { start, .. } => extend(*start, *start),
            Term::Concave { inflection, end } => extend(*inflection, *end),
            Term::Ramp { start, end }
            | Term::Arc { start, end }
            | Term::SemiEllipse { start, end }
            | Term::Rectangle { start, end }
            | Term::SShape { start, end }
            | Term::ZShape { start, end } => {
                extend(*start, *end);
            }
            Term::PiShape {
                bottom_left,
                bottom_right,
                ..
            } => extend(*bottom_left, *bottom_right),
            Term::SigmoidDifference { left, right, .. }
            | Term::SigmoidProduct { left, right, .. } => extend(*left, *right),
            Term::DifferenceSigmoidal {
                center1, center2, ..
            } => extend(*center1, *center2),
            Term::Linear { .. } | Term::Function { .. } => {}
        }
    }
    if lo <= hi { (lo, hi) } else { (0.0, 0.0) }
}

fn points(points: &[Point]) -> Result<Vec<(f64, f64)>, Diagnostic> {
    points
        .iter()
        .map(|p| {
            Ok((
                number::eval(&p.x).map_err(|d| *d)?,
                number::eval(&p.y).map_err(|d| *d)?,
            ))
        })
        .collect()
}

fn lower_term(
    term: &ast::Term,
    scope: &Scope,
    output: bool,
    n_inputs: usize,
) -> Result<NamedTerm, Diagnostic> {
    let name = term.name.name.clone();
    let shape = match &term.shape {
        Shape::Points(p) => Term::Discrete { points: points(p)? },
        Shape::Singletons(p) => Term::Singletons { points: points(p)? },
        Shape::Singleton(v) => {
            let value = number::eval(v).map_err(|d| *d)?;
            if output {
                Term::Constant { value }
            } else {
                Term::Singletons {
                    points: vec![(value, 1.0)],
                }
            }
        }
        Shape::Function(expr) => {
            let lookup = |n: &str| scope_ref(scope, n);
            Term::Function {
                expr: crate::expr::to_runtime(expr, &lookup).map_err(|d| *d)?,
            }
        }
        Shape::Named { kind, args } => {
            let Some(spelling) = vocab::lookup_term(&kind.name, Dialect::Fcl) else {
                return Err(unsupported(
                    kind.span,
                    format!("unknown membership function `{}`", kind.name),
                ));
            };
            // A parameter naming an input (jFuzzyLogic's on-line parameter, checked by
            // `check::online`) is NaN until the engine writes the input's value into it.
            let mut read: Vec<Option<usize>> = Vec::with_capacity(args.len());
            let mut written: Vec<f64> = Vec::with_capacity(args.len());
            for a in args {
                match check::online::input_read(a, scope) {
                    Some(input) => {
                        read.push(Some(input));
                        written.push(f64::NAN);
                    }
                    None => {
                        read.push(None);
                        written.push(number::eval(a).map_err(|d| *d)?);
                    }
                }
            }
            let params = spelling.to_canonical(&written);
            let (shape, height) =
                named_shape(spelling.kind, &params, n_inputs).ok_or_else(|| {
                    unsupported(
                        term.span,
                        format!("cannot build a `{}` from these parameters", kind.name),
                    )
                })?;
            return Ok(NamedTerm {
                name,
                term: shape,
                height,
                variable_parameters: online::parameters(spelling, &read),
            });
        }
    };
    Ok(NamedTerm::new(name, shape))
}

/// A runtime shape from canonical parameters, with its height (the optional extra
/// parameter); `None` when the count does not fit (the checker reports that first).
fn named_shape(kind: TermKind, p: &[f64], n_inputs: usize) -> Option<(Term, f64)> {
    let height = |params: usize| match p.len() {
        n if n == params => Some(1.0),
        n if n == params + 1 => Some(p[params]),
        _ => None,
    };
    let shape = match kind.arity() {
        Arity::Fixed { params, .. } => {
            // The count first: `fixed_shape` reads `params` values.
            let h = height(params)?;
            (fixed_shape(kind, p)?, h)
        }
        Arity::Pairs { .. } => {
            let h = if p.len() % 2 == 1 {
                p[p.len() - 1]
            } else {
                1.0
            };
            let pairs: Vec<(f64, f64)> = p.chunks_exact(2).map(|c| (c[0], c[1])).collect();
            let shape = match kind {
                TermKind::Singletons => Term::Singletons { points: pairs },
                _ => Term::Discrete { points: pairs },
            };
            (shape, h)
        }
        Arity::Coefficients if p.len() == n_inputs || p.len() == n_inputs + 1 => (
            Term::Linear {
                coefficients: p.to_vec(),
            },
            1.0,
        ),
        Arity::Coefficients | Arity::Formula => return None,
    };
    Some(shape)
}

/// The runtime shape of a kind with a fixed parameter count, from its canonical
/// parameters `p` (at least that many: [`named_shape`] checks the count first); `None`
/// for the kinds whose count is not fixed.
fn fixed_shape(kind: TermKind, p: &[f64]) -> Option<Term> {
    let shape = match kind {
        TermKind::Bell => Term::Bell {
            center: p[0],
            width: p[1],
            slope: p[2],
        },
        TermKind::Binary => Term::Binary {
            start: p[0],
            direction: p[1],
        },
        TermKind::Concave => Term::Concave {
            inflection: p[0],
            end: p[1],
        },
        TermKind::Constant => Term::Constant { value: p[0] },
        TermKind::Cosine => Term::Cosine {
            center: p[0],
            width: p[1],
        },
        TermKind::Gaussian => Term::Gaussian {
            mean: p[0],
            std_dev: p[1],
        },
        TermKind::GaussianProduct => Term::GaussianProduct {
            mean_a: p[0],
            std_dev_a: p[1],
            mean_b: p[2],
            std_dev_b: p[3],
        },
        TermKind::PiShape => Term::PiShape {
            bottom_left: p[0],
            top_left: p[1],
            top_right: p[2],
            bottom_right: p[3],
        },
        TermKind::Ramp => Term::Ramp {
            start: p[0],
            end: p[1],
        },
        TermKind::Rectangle => Term::Rectangle {
            start: p[0],
            end: p[1],
        },
        TermKind::SShape => Term::SShape {
            start: p[0],
            end: p[1],
        },
        TermKind::Sigmoid => Term::Sigmoid {
            inflection: p[0],
            slope: p[1],
        },
        TermKind::SigmoidDifference => Term::SigmoidDifference {
            left: p[0],
            rising: p[1],
            falling: p[2],
            right: p[3],
        },
        TermKind::SigmoidProduct => Term::SigmoidProduct {
            left: p[0],
            rising: p[1],
            falling: p[2],
            right: p[3],
        },
        TermKind::Spike => Term::Spike {
            center: p[0],
            width: p[1],
        },
        TermKind::Trapezoid => Term::Trapezoid {
            a: p[0],
            b: p[1],
            c: p[2],
            d: p[3],
        },
        TermKind::Triangle => Term::Triangle {
            a: p[0],
            b: p[1],
            c: p[2],
        },
        TermKind::ZShape => Term::ZShape {
            start: p[0],
            end: p[1],
        },
        TermKind::Arc => Term::Arc {
            start: p[0],
            end: p[1],
        },
        TermKind::SemiEllipse => Term::SemiEllipse {
            start: p[0],
            end: p[1],
        },
        TermKind::HalfWidthCosine => Term::Cosine {
            center: p[0],
            width: 2.0 * p[1],
        },
        TermKind::ClampedSigmoidDifference => Term::DifferenceSigmoidal {
            gain1: p[0],
            center1: p[1],
            gain2: p[2],
            center2: p[3],
        },
        TermKind::Discrete | TermKind::Singletons | TermKind::Linear | TermKind::Function => {
            return None;
        }
    };
    Some(shape)
}

fn lower_rule_block(rb: &ast::RuleBlock, scope: &Scope) -> Result<RuleBlock, Vec<Diagnostic>> {
    let named = |key: &str| {
        rb.items.iter().rev().find_map(|item| match item {
            RuleBlockItem::Setting(s) if is_key(&s.key.segments, key) => value_name(&s.value),
            _ => None,
        })
    };
    let and = named("AND").and_then(t_norm);
    let or = named("OR").and_then(s_norm);
    let (conjunction, disjunction) = match (and, or) {
        (Some(a), Some(o)) => (a, o),
        (Some(a), None) => (a, dual_of_and(a)),
        (None, Some(o)) => (dual_of_or(o), o),
        (None, None) => (TNorm::Minimum, SNorm::Maximum),
    };
    let implication = named("ACT").and_then(t_norm).unwrap_or(TNorm::Minimum);
    let settings = || {
        rb.items.iter().filter_map(|item| match item {
            RuleBlockItem::Setting(s) => Some(s),
            _ => None,
        })
    };
    let activation = settings()
        .rfind(|s| is_key(&s.key.segments, "ACTIVATION"))
        .map_or(Ok(Activation::General), |s| activation(&s.value))
        .map_err(|d| vec![*d])?;
    let mut rules = Vec::new();
    let mut errors = Vec::new();
    for item in &rb.items {
        match item {
            RuleBlockItem::Setting(_) => {}
            RuleBlockItem::Rule(rule) => match lower_rule(rule, scope) {
                Ok(r) => rules.push(r),
                Err(e) => errors.push(e),
            },
            RuleBlockItem::RuleTable(table) => {
                errors.push(unsupported(
                    table.span,
                    "this rule table could not be expanded into rules",
                ));
            }
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(RuleBlock {
        name: rb
            .name
            .as_ref()
            .map_or_else(String::new, |n| n.name.clone()),
        enabled: !disabled(settings()),
        conjunction: Some(conjunction),
        disjunction: Some(disjunction),
        implication: Some(implication),
        activation,
        rules,
    })
}

fn hedges(idents: &[ast::Ident]) -> Result<Vec<Hedge>, Diagnostic> {
    idents
        .iter()
        .map(|h| {
            Ok(match vocab::Hedge::lookup(&h.name) {
                Some(vocab::Hedge::Very) => Hedge::Very,
                Some(vocab::Hedge::Somewhat) => Hedge::Somewhat,
                Some(vocab::Hedge::Extremely) => Hedge::Extremely,
                Some(vocab::Hedge::Seldom) => Hedge::Seldom,
                Some(vocab::Hedge::Any) => Hedge::Any,
                Some(vocab::Hedge::Not) => Hedge::Not,
                None => return Err(unsupported(h.span, format!("unknown hedge `{}`", h.name))),
            })
        })
        .collect()
}

/// The runtime reference and the index among its kind of variable `v`.
fn var_ref(scope: &Scope, ident: &ast::Ident) -> Result<(VariableRef, usize), Diagnostic> {
    let v = scope
        .var(&ident.name)
        .ok_or_else(|| unsupported(ident.span, format!("unknown variable `{}`", ident.name)))?;
    match scope_ref(scope, &ident.name) {
        Some(crate::expr::VarRef::Input(i)) => Ok((VariableRef::Input(i), v)),
        Some(crate::expr::VarRef::Output(i)) => Ok((VariableRef::Output(i), v)),
        None => Err(unsupported(
            ident.span,
            format!("local variable `{}`", ident.name),
        )),
    }
}

fn lower_condition(condition: &Condition, scope: &Scope) -> Result<Antecedent, Diagnostic> {
    Ok(match condition {
        Condition::Is {
            var,
            negated,
            hedges: written,
            term,
            ..
        } => {
            let (variable, v) = var_ref(scope, var)?;
            let mut hs = hedges(written)?;
            if *negated {
                hs.insert(0, Hedge::Not);
            }
            let term_index = scope.vars[v].term(&term.name);
            let term_index = match term_index {
                Some(t) => Some(t),
                None if term.name.eq_ignore_ascii_case("any") => {
                    hs.push(Hedge::Any);
                    None
                }
                None => {
                    return Err(unsupported(
                        term.span,
                        format!("unknown term `{}`", term.name),
                    ));
                }
            };
            Antecedent::Proposition(Proposition {
                variable,
                term: term_index,
                hedges: hs,
            })
        }
        Condition::And(a, b, _) => Antecedent::And(
            Box::new(lower_condition(a, scope)?),
            Box::new(lower_condition(b, scope)?),
        ),
        Condition::Or(a, b, _) => Antecedent::Or(
            Box::new(lower_condition(a, scope)?),
            Box::new(lower_condition(b, scope)?),
        ),
        Condition::Not(a, _) => Antecedent::Not(Box::new(lower_condition(a, scope)?)),
    })
}

fn lower_rule(rule: &ast::Rule, scope: &Scope) -> Result<Rule, Diagnostic> {
    let antecedent = lower_condition(&rule.condition, scope)?;
    let mut consequents = Vec::with_capacity(rule.conclusions.len());
    let mut conclusion_weight: Option<(f64, ast::Span)> = None;
    for c in &rule.conclusions {
        let (variable, v) = var_ref(scope, &c.var)?;
        let VariableRef::Output(output) = variable else {
            return Err(unsupported(
                c.var.span,
                format!("`{}` is not an output", c.var.name),
            ));
        };
        let term = scope.vars[v]
            .term(&c.term.name)
            .ok_or_else(|| unsupported(c.term.span, format!("unknown term `{}`", c.term.name)))?;
        consequents.push(Consequent {
            output,
            term,
            hedges: hedges(&c.hedges)?,
        });
        if let Some(w) = &c.weight {
            let w = number::eval(w).map_err(|d| *d)?;
            match conclusion_weight {
                Some((other, _)) if other != w => {
                    return Err(unsupported(
                        c.span,
                        "the conclusions of one rule carry different weights; the engine has one weight per rule",
                    ));
                }
                _ => conclusion_weight = Some((w, c.span)),
            }
        }
    }
    let weight = match &rule.weight {
        Some(w) => number::eval(w).map_err(|d| *d)?,
        None => conclusion_weight.map_or(1.0, |(w, _)| w),
    };
    Ok(Rule {
        antecedent,
        consequents,
        weight,
        enabled: true,
    })
}

#[cfg(test)]
mod tests;
