//! Lowering jFuzzyLogic's on-line parameters (checked by `check::online`): which runtime
//! slot each parameter that names an input fills.

use fcl_lang::vocab::{Arity, TermKind, TermName};
use fcl_runtime::fuzzy::{ParameterSlot, VariableParameter};

/// The variable parameters of a term spelt `spelling` whose written parameters read the
/// inputs `read` (`None` for a number), in canonical order. The runtime shape's fields
/// follow the canonical order (`named_shape` builds them so), but for
/// [`TermKind::HalfWidthCosine`], whose second parameter is half the `Cosine` width, and
/// the optional height after the shape's parameters.
pub(super) fn parameters(spelling: TermName, read: &[Option<usize>]) -> Vec<VariableParameter> {
    let Arity::Fixed { params, .. } = spelling.kind.arity() else {
        return Vec::new();
    };
    (spelling.to_canonical(read).into_iter().enumerate())
        .filter_map(|(i, input)| {
            let input = input?;
            let slot = if i == params {
                ParameterSlot::Height
            } else {
                ParameterSlot::Shape(i)
            };
            let scale = if spelling.kind == TermKind::HalfWidthCosine && i == 1 {
                2.0
            } else {
                1.0
            };
            Some(VariableParameter { slot, input, scale })
        })
        .collect()
}
