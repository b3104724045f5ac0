//! Numbers every parser accepts but whose arithmetic degenerates later: a range so wide
//! that centroid sums overflow, and an output term with no width under a defuzzifier that
//! divides by the output's area. Both once passed `check` and came out as `nan` (and a
//! table bound of `inf`); `docs/numbers.md` lists every such edge and what it gives.

use fcl_lang::ast::{Expr, Shape, Span, Term, VarItem, VarKind};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::vocab::{self, DefuzzifierKind, Dialect, TermKind};

use super::number;
use super::scope::{Var, is_key};
use super::section::defuzzifier;

/// The largest magnitude a range end may have. A centroid sums `x · µ(x) · dx` over the
/// range, which is of the order of `(hi − lo)²`; beyond about 1e154 that overflows to
/// infinity and every output becomes `inf / inf = nan`. 1e150 leaves room for the sums.
pub const MAX_RANGE_MAGNITUDE: f64 = 1e150;

/// The range-too-wide diagnostic, when either end of `(lo .. hi)` exceeds
/// [`MAX_RANGE_MAGNITUDE`].
pub fn range_too_wide(lo: f64, hi: f64, span: Span) -> Option<Diagnostic> {
    let worst = lo.abs().max(hi.abs());
    (worst > MAX_RANGE_MAGNITUDE).then(|| {
        Diagnostic::error(
            Code::RangeTooWide,
            format!("the range ({lo:e} .. {hi:e}) is too wide to compute with"),
            span,
        )
        .with_label(format!("an end beyond ±{MAX_RANGE_MAGNITUDE:e}"))
        .with_note(
            "defuzzification sums x·µ(x)·dx over the range; with ends this large the sums \
             overflow and every output would be nan",
        )
        .with_note("rescale the variable (use other units), see docs/numbers.md")
    })
}

/// Reports every term of an output whose shape has no width when the output's method
/// divides by the area under the aggregate (`COG`, `COA`, `COG_EXACT`).
pub fn check_output_widths(var: &Var, diags: &mut Vec<Diagnostic>) {
    let Some(section) = var.section else { return };
    if var.kind != VarKind::Output || !divides_by_area(var) {
        return;
    }
    for item in &section.items {
        if let VarItem::Term(term) = item
            && let Some(why) = zero_width(term)
        {
            diags.push(
                Diagnostic::error(
                    Code::ZeroWidthTerm,
                    format!(
                        "output term `{}` has no width, so it has no area to take a centre of",
                        term.name.name
                    ),
                    term.span,
                )
                .with_label(why)
                .with_note(
                    "when only this term fires, the centroid is 0/0 = nan (fuzzylite's \
                     result), and DEFAULT applies only when no rule fires",
                )
                .with_note("give the term a width, or make it a singleton with METHOD : COGS"),
            );
        }
    }
}

/// Whether the output's method (its `METHOD`, or `COG` when it has none) divides by the
/// aggregate's area.
fn divides_by_area(var: &Var) -> bool {
    let method = var
        .section
        .into_iter()
        .flat_map(|s| &s.items)
        .find_map(|item| match item {
            VarItem::Setting(s) if is_key(&s.key.segments, "METHOD") => match &s.value {
                fcl_lang::ast::Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => {
                    Some(defuzzifier(&p.segments[0].name))
                }
                _ => Some(None),
            },
            _ => None,
        });
    matches!(
        method.unwrap_or(Some(DefuzzifierKind::Centroid)),
        Some(
            DefuzzifierKind::Centroid
                | DefuzzifierKind::Bisector
                | DefuzzifierKind::NearestBisector
                | DefuzzifierKind::ExactCentroid
        )
    )
}

/// Why `term` has no width, if it has none: a triangle, trapezoid or rectangle whose
/// breakpoints coincide, or a Gaussian of zero spread. Shapes with parameters the checker
/// reports elsewhere (arity, non-numbers) are left to those checks.
fn zero_width(term: &Term) -> Option<&'static str> {
    let Shape::Named { kind, args } = &term.shape else {
        return None;
    };
    let name = vocab::lookup_term(&kind.name, Dialect::Fcl)?;
    let values: Vec<f64> = args
        .iter()
        .map(|a| number::eval(a).ok())
        .collect::<Option<_>>()?;
    let p = name.to_canonical(&values);
    let (first, last, why) = match name.kind {
        TermKind::Triangle if p.len() >= 3 => (p[0], p[2], "its three vertices coincide"),
        TermKind::Trapezoid if p.len() >= 4 => (p[0], p[3], "its four vertices coincide"),
        TermKind::Rectangle if p.len() >= 2 => (p[0], p[1], "its two edges coincide"),
        TermKind::Gaussian if p.len() >= 2 => (p[1], 0.0, "its standard deviation is 0"),
        _ => return None,
    };
    (first == last).then_some(why)
}
