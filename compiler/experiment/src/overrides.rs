//! Changing one numeric setting of a lowered controller, for the tuner.
//!
//! The tuner evaluates thousands of parameter sets; re-parsing and re-lowering the file
//! for each would be wasteful, so it lowers once and overrides values in the lowered
//! [`ControllerSpec`]. Values are given as written in the CONTROLLER block (SI), and the
//! block's `ERROR` convention is applied here exactly as lowering applies it.

use fcl_runtime::control::{ControllerError, ControllerSpec};

use fcl_compiler::units::Dimension;

/// A numeric CONTROLLER setting the tuner may vary, addressed as `KP`, `ALPHA.P`, ...
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tunable {
    /// `KP`.
    Kp,
    /// `KI`.
    Ki,
    /// `KD`.
    Kd,
    /// `ALPHA.P`.
    AlphaP,
    /// `ALPHA.I`.
    AlphaI,
    /// `ALPHA.D`.
    AlphaD,
    /// `SCALE.E`.
    ScaleE,
    /// `SCALE.EC`.
    ScaleEc,
    /// `OUTPUT_SCALE`.
    OutputScale,
    /// `C_SKY`.
    CSky,
}

/// Every tunable setting with its key and (for tagged lists) tag, as written.
pub const TUNABLES: &[(Tunable, &str, Option<&str>)] = &[
    (Tunable::Kp, "KP", None),
    (Tunable::Ki, "KI", None),
    (Tunable::Kd, "KD", None),
    (Tunable::AlphaP, "ALPHA", Some("P")),
    (Tunable::AlphaI, "ALPHA", Some("I")),
    (Tunable::AlphaD, "ALPHA", Some("D")),
    (Tunable::ScaleE, "SCALE", Some("E")),
    (Tunable::ScaleEc, "SCALE", Some("EC")),
    (Tunable::OutputScale, "OUTPUT_SCALE", None),
    (Tunable::CSky, "C_SKY", None),
];

impl Tunable {
    /// The setting's SI dimension.
    pub fn dimension(self) -> Dimension {
        match self {
            Tunable::Kp | Tunable::AlphaP | Tunable::CSky => Dimension::DAMPING,
            Tunable::Ki | Tunable::AlphaI => Dimension::STIFFNESS,
            Tunable::Kd | Tunable::AlphaD => Dimension::MASS,
            Tunable::ScaleE => Dimension::new(0, -1, 1),
            Tunable::ScaleEc => Dimension::new(0, -1, 2),
            Tunable::OutputScale => Dimension::FORCE,
        }
    }

    /// Whether the `ERROR` convention's sign multiplies this setting when lowered.
    fn signed(self) -> bool {
        matches!(
            self,
            Tunable::ScaleE | Tunable::ScaleEc | Tunable::OutputScale
        )
    }
}

/// Sets `setting` of `spec` to `value` (as written, SI); `error_sign` is −1 for the
/// default `ERROR := SETPOINT_MINUS_MEASURED`, +1 otherwise. Fails when the law has no
/// such setting or the result does not validate (e.g. a negative `KD`).
pub fn apply(
    spec: &mut ControllerSpec,
    setting: Tunable,
    value: f64,
    error_sign: f64,
) -> Result<(), OverrideError> {
    let v = if setting.signed() {
        error_sign * value
    } else {
        value
    };
    let slot = match (spec, setting) {
        (ControllerSpec::Skyhook { c_sky }, Tunable::CSky) => c_sky,
        (ControllerSpec::Pid(g), Tunable::Kp) => &mut g.kp,
        (ControllerSpec::Pid(g), Tunable::Ki) => &mut g.ki,
        (ControllerSpec::Pid(g), Tunable::Kd) => &mut g.kd,
        (ControllerSpec::FuzzyPid(f), Tunable::Kp) => &mut f.gains.kp,
        (ControllerSpec::FuzzyPid(f), Tunable::Ki) => &mut f.gains.ki,
        (ControllerSpec::FuzzyPid(f), Tunable::Kd) => &mut f.gains.kd,
        (ControllerSpec::FuzzyPid(f), Tunable::AlphaP) => &mut f.alpha.p,
        (ControllerSpec::FuzzyPid(f), Tunable::AlphaI) => &mut f.alpha.i,
        (ControllerSpec::FuzzyPid(f), Tunable::AlphaD) => &mut f.alpha.d,
        (ControllerSpec::FuzzyPid(f), Tunable::ScaleE) => &mut f.scaling.k_e,
        (ControllerSpec::FuzzyPid(f), Tunable::ScaleEc) => &mut f.scaling.k_ec,
        (ControllerSpec::Fuzzy(f), Tunable::ScaleE) => &mut f.scaling.k_e,
        (ControllerSpec::Fuzzy(f), Tunable::ScaleEc) => &mut f.scaling.k_ec,
        (ControllerSpec::Fuzzy(f), Tunable::OutputScale) => &mut f.output_scale,
        (spec, setting) => {
            return Err(OverrideError::NoSetting {
                controller: spec.name(),
                setting,
            });
        }
    };
    *slot = v;
    Ok(())
}

/// Applies every `(setting, value)` of `overrides` to a copy of `spec`, then validates it.
pub fn with_overrides(
    spec: &ControllerSpec,
    overrides: &[(Tunable, f64)],
    error_sign: f64,
) -> Result<ControllerSpec, OverrideError> {
    let mut out = spec.clone();
    for &(setting, value) in overrides {
        apply(&mut out, setting, value, error_sign)?;
    }
    out.validate()?;
    Ok(out)
}

/// Why a controller setting cannot be overridden.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OverrideError {
    /// The controller's law has no such setting (e.g. `KD` of a fuzzy controller).
    #[error("a {controller} controller has no setting {setting:?}")]
    NoSetting {
        /// The law's name ([`ControllerSpec::name`]).
        controller: &'static str,
        /// The setting asked for.
        setting: Tunable,
    },
    /// The overridden controller does not validate.
    #[error(transparent)]
    Invalid(#[from] ControllerError),
}
