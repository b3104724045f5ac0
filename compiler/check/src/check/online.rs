//! jFuzzyLogic's on-line parameters: a shape parameter written as the name of an input
//! variable (`TERM good := GAUSS meanGood stdGood;`) takes that input's current value at
//! every evaluation, as jFuzzyLogic's `MembershipFunction` reads its `Variable`
//! parameters. What the checker accepts: a plain name of an input variable of the same
//! function block, in a named shape of fixed arity (`GAUSS`, `TRIAN`, `SIGM`, ...), in a
//! `FUZZIFY` section, other than the variable the term belongs to. Everything else is an
//! error that says which rule it breaks.

use fcl_lang::ast::{Expr, VarKind};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::vocab::{Arity, TermKind};

use super::scope::{Scope, Var};

/// The input variable (by index among the inputs) that shape parameter `arg` reads, when
/// it is the plain name of one: the reading the lowering gives it.
pub(crate) fn input_read(arg: &Expr, scope: &Scope) -> Option<usize> {
    let Expr::Path(path) = arg else { return None };
    let [segment] = path.segments.as_slice() else {
        return None;
    };
    let v = scope.var(&segment.name)?;
    (scope.vars[v].kind == VarKind::Input).then(|| {
        (scope.vars[..v].iter())
            .filter(|w| w.kind == VarKind::Input)
            .count()
    })
}

/// The checker's verdict on a shape parameter of kind `kind`'s term of `owner` that is
/// not a number: `None` when `arg` is not a name (the caller reports it as a bad number),
/// `Some(Ok(()))` when it is an on-line parameter, else the error.
pub(crate) fn check_parameter(
    arg: &Expr,
    kind: TermKind,
    owner: &Var,
    scope: &Scope,
) -> Option<Result<(), Diagnostic>> {
    let Expr::Path(path) = arg else { return None };
    let [ident] = path.segments.as_slice() else {
        return None;
    };
    let Some(v) = scope.var(&ident.name) else {
        return Some(Err(scope
            .unresolved_variable(ident, "an input variable, whose value the parameter takes")
            .with_note(
                "a shape parameter is a number, or the name of an input variable \
                 (jFuzzyLogic's on-line parameter)",
            )));
    };
    let read = &scope.vars[v];
    let wrong = |why: String, note: &str| {
        Some(Err(Diagnostic::error(
            Code::VariableParameter,
            format!("`{}` cannot give this term a parameter: {why}", ident.name),
            path.span,
        )
        .with_label("a variable parameter")
        .with_secondary(read.decl.name.span, "declared here")
        .with_note(note.to_string())))
    };
    const INPUTS_ONLY: &str = "a shape parameter may name an input variable, whose current \
        value it takes at every evaluation (jFuzzyLogic's on-line parameters); outputs and \
        local variables have no value before the rules run";
    if read.kind != VarKind::Input {
        let what = match read.kind {
            VarKind::Output => "an output",
            _ => "a local variable",
        };
        return wrong(format!("it is {what}"), INPUTS_ONLY);
    }
    if owner.kind != VarKind::Input {
        return wrong(
            format!("the term is an output term of `{}`", owner.name()),
            "output terms take constant parameters: integral defuzzifiers tabulate them once",
        );
    }
    if !matches!(kind.arity(), Arity::Fixed { .. }) {
        return wrong(
            format!("a {} takes constant numbers", kind.name()),
            "variable parameters are read into named shapes of fixed arity (GAUSS, TRIAN, \
             SIGM, ...), not point lists or coefficients",
        );
    }
    if std::ptr::eq(read, owner) {
        return Some(Err(Diagnostic::error(
            Code::VariableParameterCycle,
            format!(
                "a term of `{}` takes a parameter from `{}` itself",
                owner.name(),
                ident.name
            ),
            path.span,
        )
        .with_label("the variable this term belongs to")
        .with_secondary(read.decl.name.span, "declared here")
        .with_note(
            "the term's degree at x would move with x: name another input, or write the \
             number",
        )));
    }
    Some(Ok(()))
}
