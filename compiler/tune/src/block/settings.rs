//! The solver's keys: `MAX_ITERATIONS`, the tolerances, `TRUST_RADIUS`, `FD_STEP` and
//! `DIFFERENCES`, over [`Settings::default`].

use fcl_lang::diagnostic::{Code, Diagnostic};

use super::Settings;
use fcl_compiler::units::Dimension;
use fcl_experiment::block::{Keys, ok};
use fcl_experiment::values::{choice, ident, positive, whole_number};

/// The solver settings the block writes; `None` (reported) when any is invalid.
pub(super) fn settings(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> Option<Settings> {
    let mut s = Settings::default();
    let before = diags.len();
    if let Some(v) = keys.get("MAX_ITERATIONS")
        && let Some(n) = ok(whole_number(v), diags)
    {
        s.max_iterations = n as usize;
    }
    let mut real = |key: &str, slot: &mut f64, max: f64| {
        if let Some(v) = keys.get(key)
            && let Some(x) = ok(positive(v, Dimension::NONE), diags)
        {
            if x > max {
                diags.push(
                    Diagnostic::error(
                        Code::OutOfRange,
                        format!("`{key}` must be at most {max}"),
                        v.span(),
                    )
                    .with_label("in scaled units: the bounds map to [0, 1]"),
                );
            } else {
                *slot = x;
            }
        }
    };
    real("STEP_TOLERANCE", &mut s.step_tolerance, 1.0);
    real("OBJECTIVE_TOLERANCE", &mut s.objective_tolerance, 1.0);
    real("KKT_TOLERANCE", &mut s.kkt_tolerance, f64::INFINITY);
    real("CONSTRAINT_TOLERANCE", &mut s.constraint_tolerance, 1.0);
    real("TRUST_RADIUS", &mut s.trust_radius, 1.0);
    real("FD_STEP", &mut s.fd_step, 0.25);
    if let Some(v) = keys.get("DIFFERENCES")
        && let Some(i) = ok(ident(v), diags).and_then(|n| {
            ok(
                choice(n, "difference scheme", &["CENTRAL", "FORWARD"]),
                diags,
            )
        })
    {
        s.central = i == 0;
    }
    (diags.len() == before).then_some(s)
}
