//! `CONTROLLER name ... END_CONTROLLER` → [`ControllerSpec`].
//!
//! One statement says which law runs at every corner (`PASSIVE;`, `SKYHOOK;`, `PID;`,
//! `FUZZY USING fb;`, `FUZZY_PID USING fb;`, `LQ;`); settings give its gains and scalings. Each
//! law accepts only its own keys, so a `KP` on a passive controller is an error rather
//! than a silently ignored number.

use fcl_lang::ast::{DataBlock, Ident, Statement, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_runtime::control::{
    ControllerSpec, FuzzyForce, FuzzyPid, GainIncrementScale, Information, InputScaling,
    LqController, LqWeights, PidGains,
};
use fcl_runtime::evaluator::Evaluator;

use super::FunctionBlocks;
use super::block::{Keys, ok};
use super::values::{
    Tagged, choice, ident, non_negative, positive, quantity, tagged, whole_number,
};
use fcl_compiler::units::Dimension;
use fcl_lang::suggest::closest;

/// Every key and statement a CONTROLLER block understands.
pub const KEYS: &[&str] = &[
    "PASSIVE",
    "SKYHOOK",
    "PID",
    "FUZZY",
    "FUZZY_PID",
    "LQ",
    "KP",
    "KI",
    "KD",
    "ALPHA",
    "SCALE",
    "INPUT_RANGE",
    "OUTPUT_SCALE",
    "C_SKY",
    "ERROR",
    "WEIGHTS",
    "INFORMATION",
    "EVALUATOR",
];

const LAWS: &[&str] = &["PASSIVE", "SKYHOOK", "PID", "FUZZY", "FUZZY_PID", "LQ"];

/// The settings each law accepts.
fn law_keys(law: &str) -> &'static [&'static str] {
    match law {
        "SKYHOOK" => &["C_SKY"],
        "PID" => &["KP", "KI", "KD"],
        "FUZZY" => &["SCALE", "INPUT_RANGE", "OUTPUT_SCALE", "ERROR", "EVALUATOR"],
        "FUZZY_PID" => &[
            "KP",
            "KI",
            "KD",
            "ALPHA",
            "SCALE",
            "INPUT_RANGE",
            "ERROR",
            "EVALUATOR",
        ],
        "LQ" => &["WEIGHTS", "INFORMATION"],
        _ => &[],
    }
}

/// Gain dimensions: force per velocity, per displacement, per acceleration.
const KP_DIM: Dimension = Dimension::DAMPING;
const KI_DIM: Dimension = Dimension::STIFFNESS;
const KD_DIM: Dimension = Dimension::MASS;

/// The universe both fuzzy inputs are clamped to unless `INPUT_RANGE` says otherwise: the
/// paper's `[-3, 3]`.
const DEFAULT_INPUT_RANGE: (f64, f64) = (-3.0, 3.0);

/// The two ways to define the error a fuzzy controller sees. Rule bases in the literature
/// (the paper's Table 1 among them) are written for `e = setpoint − measured`; the
/// runtime measures `e = ż_si − 0`. `SETPOINT_MINUS_MEASURED` (the default) negates the
/// input scalings (and, for FUZZY, the output scale, so that a positive output still
/// pushes towards the setpoint).
const ERROR_CONVENTIONS: &[&str] = &["SETPOINT_MINUS_MEASURED", "MEASURED_MINUS_SETPOINT"];

/// Lowers one CONTROLLER block; errors go to `diags` and give `None`.
pub fn lower(
    block: &DataBlock,
    fuzzy: &FunctionBlocks,
    diags: &mut Vec<Diagnostic>,
) -> Option<ControllerSpec> {
    let before = diags.len();
    let keys = Keys::new(block, KEYS, diags);
    keys.report_unknown(diags);
    let (law, statement) = control_law(block, &keys, diags)?;
    report_foreign_settings(law, statement, &keys, diags);
    let spec = law_spec(law, statement, &keys, fuzzy, diags);
    if diags[before..].iter().any(Diagnostic::is_error) {
        return None;
    }
    let spec = spec?;
    // An LQ gain is synthesised later, per car, road and speed (`fcl_lq`).
    let checked = match &spec {
        ControllerSpec::Lq(c) => c.weights.validate().map_err(|e| e.to_string()),
        other => other.validate().map_err(|e| e.to_string()),
    };
    if let Err(message) = checked {
        diags.push(Diagnostic::error(
            Code::OutOfRange,
            message,
            block.name.span,
        ));
        return None;
    }
    Some(spec)
}

/// The block's one control-law statement and the law it names (one of [`LAWS`]); an
/// error for none or more than one.
fn control_law<'b>(
    block: &DataBlock,
    keys: &Keys<'b>,
    diags: &mut Vec<Diagnostic>,
) -> Option<(&'static str, &'b Statement)> {
    let is_law = |s: &Statement| LAWS.iter().any(|l| l.eq_ignore_ascii_case(&s.keyword.name));
    let laws: Vec<&Statement> = keys
        .statements()
        .iter()
        .copied()
        .filter(|s| is_law(s))
        .collect();
    let statement = match laws.as_slice() {
        [one] => *one,
        [] => {
            diags.push(
                Diagnostic::error(
                    Code::MissingKey,
                    format!("CONTROLLER `{}` has no control law", block.name.name),
                    block.name.span,
                )
                .with_label("no control law in this controller")
                .with_note(CONTROL_LAWS_NOTE),
            );
            return None;
        }
        [first, second, ..] => {
            diags.push(
                Diagnostic::error(
                    Code::ConflictingKeys,
                    "a controller runs one control law",
                    second.keyword.span,
                )
                .with_label("second control law")
                .with_secondary(first.keyword.span, "first control law"),
            );
            return None;
        }
    };
    let law = LAWS
        .iter()
        .copied()
        .find(|l| l.eq_ignore_ascii_case(&statement.keyword.name))?;
    Some((law, statement))
}

/// The note of a controller without a law: the statements that choose one.
const CONTROL_LAWS_NOTE: &str = "write one of `PASSIVE;`, `SKYHOOK;`, `PID;`, \
    `FUZZY USING fb;`, `FUZZY_PID USING fb;`, `LQ;`";

/// An error for each setting that belongs to another law than `law`, pointing at the
/// statement that chose it.
fn report_foreign_settings(
    law: &str,
    statement: &Statement,
    keys: &Keys<'_>,
    diags: &mut Vec<Diagnostic>,
) {
    for key in KEYS.iter().filter(|k| !LAWS.contains(k)) {
        if !law_keys(law).contains(key)
            && let Some(s) = keys.setting(key)
        {
            diags.push(
                Diagnostic::error(
                    Code::UnknownKey,
                    format!("`{key}` does not apply to a {law} controller"),
                    s.key.span,
                )
                .with_label(format!("not a {law} setting"))
                .with_secondary(statement.keyword.span, "the control law is chosen here"),
            );
        }
    }
}

/// The controller `law` with its settings; `None` (with errors in `diags`) where a
/// setting or the function block it uses is wrong.
fn law_spec(
    law: &str,
    statement: &Statement,
    keys: &Keys<'_>,
    fuzzy: &FunctionBlocks,
    diags: &mut Vec<Diagnostic>,
) -> Option<ControllerSpec> {
    if matches!(law, "FUZZY" | "FUZZY_PID") {
        let (name, evaluator) = using(statement, fuzzy, diags)?;
        return if law == "FUZZY" {
            fuzzy_force(keys, &name, evaluator, diags)
        } else {
            fuzzy_pid(keys, &name, evaluator, diags)
        };
    }
    if let Some(arg) = statement.args.first() {
        diags.push(
            Diagnostic::error(
                Code::UnexpectedArgument,
                format!("`{law}` takes no arguments"),
                arg.span(),
            )
            .with_label("remove this"),
        );
    }
    match law {
        "PASSIVE" => Some(ControllerSpec::Passive),
        "SKYHOOK" => keys
            .require("C_SKY", "skyhook damping in N*s/m", diags)
            .and_then(|v| ok(non_negative(v, Dimension::DAMPING), diags))
            .map(|c_sky| ControllerSpec::Skyhook { c_sky }),
        "PID" => gains(keys, diags).map(ControllerSpec::Pid),
        _ => lq(keys, diags).map(|c| ControllerSpec::Lq(Box::new(c))),
    }
}

/// `FUZZY USING name`: the function block's one output, scaled to a force.
fn fuzzy_force(
    keys: &Keys<'_>,
    name: &Ident,
    evaluator: Box<dyn Evaluator>,
    diags: &mut Vec<Diagnostic>,
) -> Option<ControllerSpec> {
    let scaling = scaling(keys, diags);
    let output_scale = keys
        .require("OUTPUT_SCALE", "force per unit fuzzy output, in N", diags)
        .and_then(|v| ok(quantity(v, Dimension::FORCE), diags));
    let sign = error_sign(keys, diags);
    arity(name, evaluator.n_inputs(), evaluator.n_outputs(), 1, diags)?;
    let sign = sign?;
    let scaling = scaling?;
    let evaluator = table_evaluator(keys, evaluator, scaling.input_range, diags)?;
    Some(ControllerSpec::Fuzzy(FuzzyForce {
        evaluator,
        scaling: signed(scaling, sign),
        output_scale: sign * output_scale?,
    }))
}

/// `FUZZY_PID USING name`: PID gains tuned by the function block's three outputs.
fn fuzzy_pid(
    keys: &Keys<'_>,
    name: &Ident,
    evaluator: Box<dyn Evaluator>,
    diags: &mut Vec<Diagnostic>,
) -> Option<ControllerSpec> {
    let gains = gains(keys, diags);
    let scaling = scaling(keys, diags);
    let alpha = alpha(keys, diags);
    let sign = error_sign(keys, diags);
    arity(name, evaluator.n_inputs(), evaluator.n_outputs(), 3, diags)?;
    let scaling = scaling?;
    let evaluator = table_evaluator(keys, evaluator, scaling.input_range, diags)?;
    Some(ControllerSpec::FuzzyPid(FuzzyPid {
        evaluator,
        gains: gains?,
        alpha: alpha?,
        scaling: signed(scaling, sign?),
    }))
}

/// `-1.0` for the textbook `ERROR := SETPOINT_MINUS_MEASURED` (the default), `1.0` for the
/// runtime's own convention.
fn error_sign(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> Option<f64> {
    match keys.get("ERROR") {
        None => Some(-1.0),
        Some(v) => ok(ident(v), diags)
            .and_then(|n| ok(choice(n, "error convention", ERROR_CONVENTIONS), diags))
            .map(|i| [-1.0, 1.0][i]),
    }
}

/// The scaling with both factors multiplied by `sign`.
fn signed(s: InputScaling, sign: f64) -> InputScaling {
    InputScaling {
        k_e: sign * s.k_e,
        k_ec: sign * s.k_ec,
        ..s
    }
}

/// Resolves `USING fb` to a fresh evaluator of that function block.
fn using(
    statement: &Statement,
    fuzzy: &FunctionBlocks,
    diags: &mut Vec<Diagnostic>,
) -> Option<(Ident, Box<dyn Evaluator>)> {
    let law = &statement.keyword.name;
    let name = match statement.args.as_slice() {
        [Value::Expr(fcl_lang::ast::Expr::Path(p)), name]
            if p.segments.len() == 1 && p.segments[0].name.eq_ignore_ascii_case("USING") =>
        {
            ok(ident(name), diags)?
        }
        _ => {
            diags.push(
                Diagnostic::error(
                    Code::MissingKey,
                    format!("`{law}` needs a function block"),
                    statement.span,
                )
                .with_label(format!("write `{law} USING name;`")),
            );
            return None;
        }
    };
    match fuzzy.get(&name.name) {
        Some(fb) => Some((name.clone(), fb.evaluator.boxed_clone())),
        None => {
            let d = Diagnostic::error(
                Code::UnresolvedName,
                format!("no FUNCTION_BLOCK named `{}`", name.name),
                name.span,
            )
            .with_label("not defined or imported");
            diags.push(
                match closest(&name.name, fuzzy.keys().map(String::as_str)) {
                    Some(s) => {
                        let d = d.with_note(format!("did you mean `{s}`?"));
                        match fuzzy[s].defined_at {
                            Some(span) => d.with_secondary(span, format!("`{s}` is defined here")),
                            None => d,
                        }
                    }
                    None if fuzzy.is_empty() => d.with_note(
                        "no function blocks are in scope: define one or `IMPORT \"file.fcl\";`",
                    ),
                    None => d.with_note(format!(
                        "function blocks in scope: {}",
                        fuzzy.keys().cloned().collect::<Vec<_>>().join(", ")
                    )),
                },
            );
            None
        }
    }
}

fn arity(
    name: &Ident,
    inputs: usize,
    outputs: usize,
    want_outputs: usize,
    diags: &mut Vec<Diagnostic>,
) -> Option<()> {
    if inputs == 2 && outputs == want_outputs {
        return Some(());
    }
    let shape = if want_outputs == 1 {
        "(e, ec) to one force output"
    } else {
        "(e, ec) to (dKp, dKi, dKd)"
    };
    diags.push(
        Diagnostic::error(
            Code::TypeMismatch,
            format!(
                "function block `{}` maps {inputs} inputs to {outputs} outputs",
                name.name
            ),
            name.span,
        )
        .with_label(format!("expected a map from {shape}")),
    );
    None
}

fn gains(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> Option<PidGains> {
    let mut read = |key: &str, what: &str, dim: Dimension| {
        keys.require(key, what, diags)
            .and_then(|v| ok(quantity(v, dim), diags))
    };
    let kp = read("KP", "proportional gain in N*s/m", KP_DIM);
    let ki = read("KI", "integral gain in N/m", KI_DIM);
    let kd = read("KD", "derivative gain in kg", KD_DIM);
    if let (Some(v), Some(kd)) = (keys.get("KD"), kd)
        && kd < 0.0
    {
        diags.push(
            Diagnostic::error(Code::OutOfRange, "KD must not be negative", v.span())
                .with_label("a negative KD can make the corner loop singular"),
        );
        return None;
    }
    Some(PidGains {
        kp: kp?,
        ki: ki?,
        kd: kd?,
    })
}

/// The six LQ weight tags, in [`LqWeights`] order.
const LQ_WEIGHTS: &[&str] = &["VERTICAL", "PITCH", "ROLL", "DEFLECTION", "TYRE", "FORCE"];

/// `WEIGHTS := (VERTICAL .., PITCH .., ROLL .., DEFLECTION .., TYRE .., FORCE ..);` (bare
/// SI numbers, missing tags 0 except FORCE, which must be positive) and
/// `INFORMATION := FULL | VEHICLE;` (default FULL). The gain is left for `fcl_lq`.
fn lq(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> Option<LqController> {
    let v = keys.require(
        "WEIGHTS",
        "LQ cost weights `(VERTICAL .., PITCH .., ROLL .., DEFLECTION .., TYRE .., FORCE ..)`",
        diags,
    )?;
    let tags = ok(tagged(v, LQ_WEIGHTS), diags)?;
    let mut w = [Some(0.0); 6];
    let mut force_given = false;
    for Tagged { tag, value, .. } in tags {
        // A borrowed or a rebuilt (negated) value: see `values::tagged`.
        let value: &Value = &value;
        let i = LQ_WEIGHTS.iter().position(|t| *t == tag).unwrap_or(0);
        w[i] = ok(non_negative(value, Dimension::NONE), diags);
        if tag == "FORCE" {
            force_given = true;
            if w[i] == Some(0.0) {
                diags.push(
                    Diagnostic::error(
                        Code::OutOfRange,
                        "the FORCE weight must be positive",
                        value.span(),
                    )
                    .with_label("a free force makes the LQ problem singular"),
                );
                return None;
            }
        }
    }
    if !force_given {
        diags.push(
            Diagnostic::error(Code::MissingKey, "missing FORCE", v.span())
                .with_label("give a positive FORCE weight (per N^2)"),
        );
        return None;
    }
    let information = match keys.get("INFORMATION") {
        None => Information::Full,
        Some(v) => ok(ident(v), diags)
            .and_then(|n| ok(choice(n, "information set", &["FULL", "VEHICLE"]), diags))
            .map(|i| [Information::Full, Information::Vehicle][i])?,
    };
    Some(LqController {
        weights: LqWeights {
            vertical: w[0]?,
            pitch: w[1]?,
            roll: w[2]?,
            deflection: w[3]?,
            tyre: w[4]?,
            force: w[5]?,
        },
        information,
        gain: None,
    })
}

fn alpha(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> Option<GainIncrementScale> {
    let v = keys.require("ALPHA", "gain increments `(P .., I .., D ..)`", diags)?;
    let tags = ok(tagged(v, &["P", "I", "D"]), diags)?;
    let mut out = [None; 3];
    for Tagged { tag, value, .. } in tags {
        // A borrowed or a rebuilt (negated) value: see `values::tagged`.
        let value: &Value = &value;
        let (i, dim) = match tag {
            "P" => (0, KP_DIM),
            "I" => (1, KI_DIM),
            _ => (2, KD_DIM),
        };
        out[i] = ok(quantity(value, dim), diags);
    }
    incomplete(v, &out, &["P", "I", "D"], diags)?;
    Some(GainIncrementScale {
        p: out[0]?,
        i: out[1]?,
        d: out[2]?,
    })
}

fn scaling(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> Option<InputScaling> {
    let v = keys.require("SCALE", "input scaling `(E .., EC ..)`", diags)?;
    let tags = ok(tagged(v, &["E", "EC"]), diags)?;
    let mut out = [None; 2];
    for Tagged { tag, value, .. } in tags {
        // A borrowed or a rebuilt (negated) value: see `values::tagged`.
        let value: &Value = &value;
        let (i, dim) = match tag {
            "E" => (0, Dimension::new(0, -1, 1)),
            _ => (1, Dimension::new(0, -1, 2)),
        };
        out[i] = ok(quantity(value, dim), diags);
    }
    incomplete(v, &out, &["E", "EC"], diags)?;
    let input_range = match keys.get("INPUT_RANGE") {
        None => DEFAULT_INPUT_RANGE,
        Some(Value::Range { lo, hi, span }) => {
            let lo = ok(quantity(&Value::Expr(lo.clone()), Dimension::NONE), diags)?;
            let hi = ok(quantity(&Value::Expr(hi.clone()), Dimension::NONE), diags)?;
            if lo >= hi {
                diags.push(
                    Diagnostic::error(Code::OutOfRange, "empty or reversed input range", *span)
                        .with_label("expected `(low .. high)` with low < high"),
                );
                return None;
            }
            (lo, hi)
        }
        Some(other) => {
            diags.push(
                Diagnostic::error(Code::TypeMismatch, "expected a range", other.span())
                    .with_label("expected `(low .. high)`"),
            );
            return None;
        }
    };
    Some(InputScaling {
        k_e: out[0]?,
        k_ec: out[1]?,
        input_range,
    })
}

/// Reports the tags missing from a tagged list.
fn incomplete(
    v: &Value,
    got: &[Option<f64>],
    tags: &[&str],
    diags: &mut Vec<Diagnostic>,
) -> Option<()> {
    let missing: Vec<&str> = tags
        .iter()
        .zip(got)
        .filter(|(_, g)| g.is_none())
        .map(|(t, _)| *t)
        .collect();
    if missing.is_empty() {
        return Some(());
    }
    diags.push(
        Diagnostic::error(
            Code::MissingKey,
            format!("missing {}", missing.join(", ")),
            v.span(),
        )
        .with_label(format!("give all of {}", tags.join(", "))),
    );
    None
}

/// `EVALUATOR := EXACT` (the default) runs the function block's inference engine at every
/// corner; `EVALUATOR := TABLE (GRID n)` or `TABLE (MAX_ERROR e)` runs a lookup table of it
/// over the controller's input range (where the inputs are clamped anyway), built once
/// here by [`fcl_codegen::table`] with its default check.
fn table_evaluator(
    keys: &Keys<'_>,
    evaluator: Box<dyn Evaluator>,
    range: (f64, f64),
    diags: &mut Vec<Diagnostic>,
) -> Option<Box<dyn Evaluator>> {
    use fcl_codegen::table::{self, GridSize, TableOptions};
    let Some(v) = keys.get("EVALUATOR") else {
        return Some(evaluator);
    };
    let (name, args) = match v {
        Value::Call { name, args, .. } => (name, args.as_slice()),
        other => (ok(ident(other), diags)?, &[][..]),
    };
    if ok(choice(name, "evaluator", &["EXACT", "TABLE"]), diags)? == 0 {
        return Some(evaluator);
    }
    let whole = Value::List {
        items: args.to_vec(),
        span: v.span(),
    };
    let size = match ok(tagged(&whole, &["GRID", "MAX_ERROR"]), diags)?.as_slice() {
        [
            Tagged {
                tag: "GRID",
                value: n,
                ..
            },
        ] => {
            let n = ok(whole_number(n), diags)?;
            if !(2..=257).contains(&n) {
                diags.push(
                    Diagnostic::error(Code::OutOfRange, "GRID must be 2 to 257 points", v.span())
                        .with_label("points per input of the table"),
                );
                return None;
            }
            GridSize::Points(vec![n as usize])
        }
        [Tagged { value: e, .. }] => GridSize::MaxError(ok(positive(e, Dimension::NONE), diags)?),
        _ => {
            diags.push(
                Diagnostic::error(Code::MissingKey, "TABLE needs one grid setting", v.span())
                    .with_label("write `TABLE (GRID 33)` or `TABLE (MAX_ERROR 0.05)`"),
            );
            return None;
        }
    };
    let options = TableOptions {
        size,
        ..TableOptions::default()
    };
    let mut exact = evaluator;
    let (n, m) = (exact.n_inputs(), exact.n_outputs());
    let built = table::build_for_evaluator(
        exact.as_mut(),
        (0..n).map(|k| format!("input{k}")).collect(),
        (0..m).map(|k| format!("output{k}")).collect(),
        &vec![range; n],
        &options,
    );
    match built {
        Ok(compiled) => Some(Box::new(compiled.table)),
        Err(e) => {
            diags.push(
                Diagnostic::error(Code::OutOfRange, e.to_string(), v.span())
                    .with_label("no table for this setting"),
            );
            None
        }
    }
}
