//! `VEHICLE name ... END_VEHICLE` → [`VehicleParams`].
//!
//! Axle pairs (`FRONT`, `REAR`) give the usual two-value data sheet; per-corner keys
//! (`FRONT_LEFT`, `FRONT_RIGHT`, `REAR_RIGHT`, `REAR_LEFT`) override single fields, so an
//! asymmetric car is a one-line change. `TRACK` sets both tracks; `FRONT_TRACK` and
//! `REAR_TRACK` set them separately.

use fcl_lang::ast::{DataBlock, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_runtime::vehicle::{CornerParams, VehicleParams};

use super::block::{Keys, ok};
use super::values::{Tagged, non_negative, positive, tagged};
use fcl_compiler::units::Dimension;

/// Every key a VEHICLE block understands.
pub const KEYS: &[&str] = &[
    "SPRUNG_MASS",
    "PITCH_INERTIA",
    "ROLL_INERTIA",
    "CG_TO_FRONT_AXLE",
    "CG_TO_REAR_AXLE",
    "TRACK",
    "FRONT_TRACK",
    "REAR_TRACK",
    "FRONT",
    "REAR",
    "FRONT_LEFT",
    "FRONT_RIGHT",
    "REAR_RIGHT",
    "REAR_LEFT",
    "FORCE_LIMIT",
];

/// The fields of a corner, as tags inside `FRONT := (...)`.
const CORNER_TAGS: &[&str] = &["UNSPRUNG", "SPRING", "DAMPER", "TYRE"];

/// Corner keys in the paper's wheel order 1..4, with the axle key each falls back to.
const CORNERS: [(&str, &str); 4] = [
    ("FRONT_LEFT", "FRONT"),
    ("FRONT_RIGHT", "FRONT"),
    ("REAR_RIGHT", "REAR"),
    ("REAR_LEFT", "REAR"),
];

/// Lowers one VEHICLE block; errors go to `diags` and give `None`.
pub fn lower(block: &DataBlock, diags: &mut Vec<Diagnostic>) -> Option<VehicleParams> {
    let before = diags.len();
    let keys = Keys::new(block, KEYS, diags);
    keys.report_unknown(diags);
    let mut scalar = |key: &str, what: &str, dim: Dimension| -> Option<f64> {
        let v = keys.require(key, what, diags)?;
        ok(positive(v, dim), diags)
    };
    let sprung_mass = scalar("SPRUNG_MASS", "body mass", Dimension::MASS);
    let pitch_inertia = scalar("PITCH_INERTIA", "kg*m^2", Dimension::INERTIA);
    let roll_inertia = scalar("ROLL_INERTIA", "kg*m^2", Dimension::INERTIA);
    let cg_to_front_axle = scalar("CG_TO_FRONT_AXLE", "a length", Dimension::LENGTH);
    let cg_to_rear_axle = scalar("CG_TO_REAR_AXLE", "a length", Dimension::LENGTH);
    let (front_track, rear_track) = tracks(&keys, diags);
    let corners = corners(&keys, diags);
    let actuator_force_limit = keys
        .get("FORCE_LIMIT")
        .and_then(|v| ok(positive(v, Dimension::FORCE), diags));
    if diags[before..].iter().any(Diagnostic::is_error) {
        return None;
    }
    let params = VehicleParams {
        sprung_mass: sprung_mass?,
        pitch_inertia: pitch_inertia?,
        roll_inertia: roll_inertia?,
        cg_to_front_axle: cg_to_front_axle?,
        cg_to_rear_axle: cg_to_rear_axle?,
        front_track: front_track?,
        rear_track: rear_track?,
        corners: corners?,
        actuator_force_limit,
    };
    // Every value was checked above; the runtime's own check is a second line of defence.
    if let Err(e) = params.validate() {
        diags.push(Diagnostic::error(
            Code::OutOfRange,
            e.to_string(),
            block.name.span,
        ));
        return None;
    }
    Some(params)
}

fn tracks(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> (Option<f64>, Option<f64>) {
    let read = |key: &str, diags: &mut Vec<Diagnostic>| {
        keys.get(key)
            .and_then(|v| ok(positive(v, Dimension::LENGTH), diags))
    };
    match (
        keys.setting("TRACK"),
        keys.get("FRONT_TRACK"),
        keys.get("REAR_TRACK"),
    ) {
        (Some(both), front, rear) => {
            if let Some(other) = front.or(rear) {
                diags.push(
                    Diagnostic::error(
                        Code::ConflictingKeys,
                        "`TRACK` sets both tracks; do not also set one of them",
                        other.span(),
                    )
                    .with_label("this track is already set")
                    .with_secondary(both.span, "both tracks set here"),
                );
            }
            let t = ok(positive(&both.value, Dimension::LENGTH), diags);
            (t, t)
        }
        (None, Some(_), Some(_)) => (read("FRONT_TRACK", diags), read("REAR_TRACK", diags)),
        (None, _, _) => {
            diags.push(
                keys.missing("TRACK", "a length")
                    .with_note("or set `FRONT_TRACK` and `REAR_TRACK` separately"),
            );
            (None, None)
        }
    }
}

fn corners(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> Option<[CornerParams; 4]> {
    let mut failed = false;
    // Each axle and corner key is read once (so an error is reported once), then the
    // corners take their axle's values and their own overrides, in that order.
    let mut read = |key: &str| -> Option<[Option<f64>; 4]> {
        let value = keys.get(key)?;
        let Some(tags) = ok(tagged(value, CORNER_TAGS), diags) else {
            failed = true;
            return None;
        };
        let mut out = [None; 4];
        for Tagged { tag, value: v, .. } in tags {
            // A borrowed or a rebuilt (negated) value: see `values::tagged`.
            let v: &Value = &v;
            let field = CORNER_TAGS.iter().position(|t| *t == tag).unwrap_or(0);
            let read = match tag {
                "UNSPRUNG" => positive(v, Dimension::MASS),
                "SPRING" => positive(v, Dimension::STIFFNESS),
                "DAMPER" => non_negative(v, Dimension::DAMPING),
                _ => positive(v, Dimension::STIFFNESS),
            };
            match ok(read, diags) {
                Some(x) => out[field] = Some(x),
                None => failed = true,
            }
        }
        Some(out)
    };
    let front = read("FRONT");
    let rear = read("REAR");
    let own: Vec<Option<[Option<f64>; 4]>> = CORNERS.iter().map(|(c, _)| read(c)).collect();
    if failed {
        return None;
    }
    let mut fields = [[None::<f64>; 4]; 4];
    for (corner, (_, axle_key)) in CORNERS.iter().enumerate() {
        let axle = if *axle_key == "FRONT" { front } else { rear };
        for source in [axle, own[corner]].into_iter().flatten() {
            for (f, v) in fields[corner].iter_mut().zip(source) {
                if v.is_some() {
                    *f = v;
                }
            }
        }
    }
    let mut out = [CornerParams {
        unsprung_mass: 0.0,
        spring: 0.0,
        damper: 0.0,
        tyre: 0.0,
    }; 4];
    let mut reported_axles: Vec<&str> = Vec::new();
    for (corner, (corner_key, axle_key)) in CORNERS.iter().enumerate() {
        let f = fields[corner];
        let absent: Vec<&str> = CORNER_TAGS
            .iter()
            .zip(f)
            .filter(|(_, v)| v.is_none())
            .map(|(t, _)| *t)
            .collect();
        if !absent.is_empty() {
            failed = true;
            if keys.get(axle_key).is_none() && keys.get(corner_key).is_none() {
                if !reported_axles.contains(axle_key) {
                    reported_axles.push(axle_key);
                    diags.push(keys.missing(axle_key, "axle data").with_note(format!(
                        "write `{axle_key} := (UNSPRUNG .. kg, SPRING .. N/m, DAMPER .. N*s/m, TYRE .. N/m);`"
                    )));
                }
            } else {
                diags.push(keys.missing(axle_key, "corner data").with_note(format!(
                    "the {} corner has no {}: give it in `{axle_key} := (...)` or `{corner_key} := (...)`",
                    corner_key.to_lowercase().replace('_', " "),
                    absent.join(", ")
                )));
            }
        }
        out[corner] = CornerParams {
            unsprung_mass: f[0].unwrap_or(0.0),
            spring: f[1].unwrap_or(0.0),
            damper: f[2].unwrap_or(0.0),
            tyre: f[3].unwrap_or(0.0),
        };
    }
    (!failed).then_some(out)
}
