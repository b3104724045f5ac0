//! The objective and constraint statements: `TARGET metric <= bound [WEIGHT w];`,
//! `MINIMIZE sum;` and `SUBJECT_TO metric <= bound;` (each continued by bare expressions).

use fcl_lang::ast::{BinaryOp, Expr, Span, Statement, UnaryOp, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};

use super::bound::{bound, factor, symbol};
use super::{Bound, Goal, Limit, Target, Term, missing_statement};
use crate::metric::{Metric, SIGNALS, STATISTICS, Signal, Statistic};
use fcl_compiler::units::Dimension;
use fcl_experiment::block::{Keys, ok};
use fcl_experiment::values::{choice, eval, positive};

/// What the objective and constraint statements say, in statement order.
pub(super) struct Statements {
    /// The TARGETs, with the span of each statement.
    pub(super) targets: Vec<(Target, Span)>,
    /// The MINIMIZE sum and its statement's span.
    pub(super) terms: Option<(Vec<Term>, Span)>,
    /// The SUBJECT_TO constraints.
    pub(super) limits: Vec<Limit>,
    /// The first statement using `PASSIVE`, which needs a reference.
    pub(super) uses_passive: Option<Span>,
    /// The first statement using `LQ`, which needs `LQ_FORCE_RMS`.
    pub(super) uses_lq: Option<Span>,
}

impl Statements {
    /// Reads every TARGET, MINIMIZE and SUBJECT_TO statement; a bare expression continues
    /// the last of them.
    pub(super) fn read(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> Self {
        let mut out = Statements {
            targets: Vec::new(),
            terms: None,
            limits: Vec::new(),
            uses_passive: None,
            uses_lq: None,
        };
        let mut last = "";
        for s in keys.statements() {
            let kw = s.keyword.name.to_ascii_uppercase();
            let kind = if kw.is_empty() { last } else { kw.as_str() };
            match kind {
                "TARGET" => {
                    last = "TARGET";
                    out.target(s, diags);
                }
                "SUBJECT_TO" => {
                    last = "SUBJECT_TO";
                    out.subject_to(s, diags);
                }
                "MINIMIZE" => {
                    last = "MINIMIZE";
                    out.minimize(s, diags);
                }
                "" => diags.push(
                    Diagnostic::error(
                        Code::UnknownKey,
                        "a bare expression must follow TARGET or SUBJECT_TO",
                        s.span,
                    )
                    .with_label("start the statement with TARGET, MINIMIZE or SUBJECT_TO"),
                ),
                _ => {}
            }
        }
        out
    }

    /// Records that statement `s` uses the bound's symbols.
    fn uses(&mut self, b: Bound, s: &Statement) {
        if b.passive != 0.0 {
            self.uses_passive.get_or_insert(s.span);
        }
        if b.lq != 0.0 {
            self.uses_lq.get_or_insert(s.span);
        }
    }

    /// `TARGET metric <= bound [WEIGHT w];`
    fn target(&mut self, s: &Statement, diags: &mut Vec<Diagnostic>) {
        if let Some(t) = target(&s.args, s.span, diags) {
            self.uses(t.bound, s);
            self.targets.push((t, s.span));
        }
    }

    /// `SUBJECT_TO metric <= bound;`: an upper limit only.
    fn subject_to(&mut self, s: &Statement, diags: &mut Vec<Diagnostic>) {
        let Some((metric, bound, two_sided)) = comparison(&s.args, s.span, diags) else {
            return;
        };
        if two_sided {
            diags.push(
                Diagnostic::error(Code::TuneBound, "a constraint is an upper limit", s.span)
                    .with_label("write `metric <= bound`"),
            );
            return;
        }
        self.uses(bound, s);
        self.limits.push(Limit { metric, bound });
    }

    /// `MINIMIZE sum;`, at most once.
    fn minimize(&mut self, s: &Statement, diags: &mut Vec<Diagnostic>) {
        if let Some((_, first)) = &self.terms {
            diags.push(
                Diagnostic::error(
                    Code::ConflictingKeys,
                    "a TUNE block minimises one sum",
                    s.span,
                )
                .with_label("second MINIMIZE")
                .with_secondary(*first, "first MINIMIZE"),
            );
            return;
        }
        let t = match s.args.as_slice() {
            [Value::Expr(e)] => ok(sum_terms(e), diags),
            _ => {
                diags.push(
                    Diagnostic::error(Code::TypeMismatch, "expected one expression", s.span)
                        .with_label("write `MINIMIZE RMS(vertical) / PASSIVE + ...;`"),
                );
                None
            }
        };
        if let Some(t) = t {
            if t.iter().any(|t| t.relative) {
                self.uses_passive.get_or_insert(s.span);
            }
            self.terms = Some((t, s.span));
        }
    }
}

/// The goal: targets or a sum, not both, and at least one of them.
pub(super) fn goal(
    targets: Vec<(Target, Span)>,
    terms: Option<(Vec<Term>, Span)>,
    keys: &Keys<'_>,
    diags: &mut Vec<Diagnostic>,
) -> Option<Goal> {
    match (targets.is_empty(), terms) {
        (false, Some((_, m))) => {
            diags.push(
                Diagnostic::error(
                    Code::ConflictingKeys,
                    "TARGET and MINIMIZE cannot be combined",
                    m,
                )
                .with_label("MINIMIZE here")
                .with_secondary(targets[0].1, "TARGET here")
                .with_note("targets are met by least squares; a sum is minimised: choose one"),
            );
            None
        }
        (false, None) => Some(Goal::Targets(targets.into_iter().map(|(t, _)| t).collect())),
        (true, Some((t, _))) => Some(Goal::Minimize(t)),
        (true, None) => {
            // An objective statement that failed to lower was reported already.
            let written = keys.statements().iter().any(|s| {
                ["TARGET", "MINIMIZE"]
                    .iter()
                    .any(|k| k.eq_ignore_ascii_case(&s.keyword.name))
            });
            if !written {
                diags.push(missing_statement(
                    keys.block(),
                    "no objective",
                    "add `TARGET RMS(vertical) <= 0.7 * PASSIVE;` or `MINIMIZE RMS(vertical) / PASSIVE;`",
                ));
            }
            None
        }
    }
}

/// A metric call `RMS(vertical)`.
fn metric(e: &Expr) -> Result<Metric, Diagnostic> {
    let Expr::Call { name, args, span } = e else {
        return Err(
            Diagnostic::error(Code::TuneMetric, "expected a metric", e.span())
                .with_label("expected `RMS(signal)`, `PEAK(signal)` or `RATIO(tyre_load)`"),
        );
    };
    let statistic = choice(name, "statistic", STATISTICS).map_err(|d| Diagnostic {
        code: Code::TuneMetric,
        ..d
    })?;
    let signal = match args.as_slice() {
        [Expr::Path(p)] if p.segments.len() == 1 => choice(&p.segments[0], "signal", SIGNALS)
            .map_err(|d| Diagnostic {
                code: Code::TuneMetric,
                ..d
            })?,
        _ => {
            return Err(
                Diagnostic::error(Code::TuneMetric, "expected one signal name", *span)
                    .with_label(format!("signals: {}", SIGNALS.join(", "))),
            );
        }
    };
    Metric::new(statistic, signal)
        .map_err(|why| Diagnostic::error(Code::TuneMetric, why, *span).with_label("no such metric"))
}

/// `metric <= bound` or `metric == bound`: the metric, the bound, and whether two-sided.
fn comparison(
    args: &[Value],
    span: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<(Metric, Bound, bool)> {
    let Some(Value::Expr(Expr::Binary {
        op,
        lhs,
        rhs,
        span: cmp,
    })) = args.first()
    else {
        diags.push(
            Diagnostic::error(Code::TypeMismatch, "expected a comparison", span)
                .with_label("write `RMS(signal) <= bound`"),
        );
        return None;
    };
    let two_sided = match op {
        BinaryOp::Le | BinaryOp::Lt => false,
        BinaryOp::Eq => true,
        _ => {
            diags.push(
                Diagnostic::error(Code::TuneBound, "expected `<=` or `==`", *cmp).with_label(
                    "targets and constraints are upper bounds (`<=`) or equalities (`==`)",
                ),
            );
            return None;
        }
    };
    let m = ok(metric(lhs), diags)?;
    let b = ok(bound(rhs, m.dimension()), diags)?;
    if b.lq != 0.0 && (m.statistic != Statistic::Rms || m.signal != Signal::Vertical) {
        diags.push(
            Diagnostic::error(
                Code::TuneBound,
                "LQ is defined for RMS(vertical) only",
                rhs.span(),
            )
            .with_label("LQ used here")
            .with_note("LQ is the equal-constraints LQ optimum of the body vertical RMS"),
        );
        return None;
    }
    Some((m, b, two_sided))
}

/// `TARGET metric <= bound [WEIGHT w];`
fn target(args: &[Value], span: Span, diags: &mut Vec<Diagnostic>) -> Option<Target> {
    let (metric, bound, two_sided) = comparison(args, span, diags)?;
    let weight = match &args[1..] {
        [] => 1.0,
        [Value::Expr(Expr::Path(p)), w]
            if p.segments.len() == 1 && p.segments[0].name.eq_ignore_ascii_case("WEIGHT") =>
        {
            ok(positive(w, Dimension::NONE), diags)?
        }
        [other, ..] => {
            diags.push(
                Diagnostic::error(
                    Code::UnexpectedArgument,
                    "unexpected argument",
                    other.span(),
                )
                .with_label("expected `WEIGHT w` or the end of the target"),
            );
            return None;
        }
    };
    Some(Target {
        metric,
        bound,
        two_sided,
        weight,
    })
}

/// The terms of a weighted sum: `RMS(vertical) / PASSIVE + 0.5 * RMS(pitch) / PASSIVE`.
fn sum_terms(e: &Expr) -> Result<Vec<Term>, Diagnostic> {
    let constant = |x: &Expr| -> Result<f64, Diagnostic> {
        eval(x).and_then(|q| factor(q.value, q.span, false))
    };
    let reciprocal = |x: &Expr| -> Result<f64, Diagnostic> {
        eval(x).and_then(|q| factor(q.value, q.span, true))
    };
    let scaled = |terms: Vec<Term>, k: f64| -> Vec<Term> {
        terms
            .into_iter()
            .map(|t| Term {
                coefficient: k * t.coefficient,
                ..t
            })
            .collect()
    };
    let has_metric = |x: &Expr| eval(x).is_err() && !matches!(x, Expr::Path(_));
    match e {
        Expr::Call { .. } => Ok(vec![Term {
            coefficient: 1.0,
            metric: metric(e)?,
            relative: false,
        }]),
        Expr::Unary {
            op: UnaryOp::Neg,
            expr,
            ..
        } => Ok(scaled(sum_terms(expr)?, -1.0)),
        Expr::Unary {
            op: UnaryOp::Plus,
            expr,
            ..
        } => sum_terms(expr),
        Expr::Binary { op, lhs, rhs, span } => match op {
            BinaryOp::Add => Ok([sum_terms(lhs)?, sum_terms(rhs)?].concat()),
            BinaryOp::Sub => Ok([sum_terms(lhs)?, scaled(sum_terms(rhs)?, -1.0)].concat()),
            BinaryOp::Mul if !has_metric(lhs) => Ok(scaled(sum_terms(rhs)?, constant(lhs)?)),
            BinaryOp::Mul if !has_metric(rhs) => Ok(scaled(sum_terms(lhs)?, constant(rhs)?)),
            BinaryOp::Div if matches!(&**rhs, Expr::Path(p) if symbol(p) == Some("PASSIVE")) => {
                let terms = sum_terms(lhs)?;
                if terms.iter().any(|t| t.relative) {
                    return Err(Diagnostic::error(
                        Code::TuneBound,
                        "divided by PASSIVE twice",
                        *span,
                    )
                    .with_label("each metric is divided by PASSIVE at most once"));
                }
                Ok(terms
                    .into_iter()
                    .map(|t| Term {
                        relative: true,
                        ..t
                    })
                    .collect())
            }
            BinaryOp::Div if !has_metric(rhs) => Ok(scaled(sum_terms(lhs)?, reciprocal(rhs)?)),
            _ => Err(Diagnostic::error(
                Code::TuneBound,
                "a sum to minimise must be linear in the metrics",
                *span,
            )
            .with_label("expected `w * METRIC`, `METRIC / PASSIVE` and sums of them")),
        },
        _ => Err(
            Diagnostic::error(Code::TuneMetric, "expected a metric", e.span())
                .with_label("expected `RMS(signal)`, `PEAK(signal)` or `RATIO(tyre_load)`"),
        ),
    }
}
