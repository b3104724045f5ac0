//! `ROAD name ... END_ROAD` → [`RoadSpec`].
//!
//! `PROFILE` says what the road is (`FILTERED_WHITE_NOISE (...)`, `SINE (...)`,
//! `BUMP (...)`, `PULSE (...)`, `CSV ("file.csv")`); `REAR`, `LEFT_RIGHT` and `NOISE` say
//! how the four wheels' inputs are derived and scaled. A CSV profile is read through the
//! caller's [`SourceLoader`], so this module does no I/O.

use fcl_lang::ast::{DataBlock, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_runtime::road::{
    BumpRoad, BumpShape, IsoClass, LateralModel, NoiseConvention, ProfileRoad, RandomRoad,
    RearModel, RoadError, RoadSpec, Roughness, SinePeriod, SineRoad, TrackRelation,
};

use super::SourceLoader;
use super::block::{Keys, ok};
use super::values::{Tagged, choice, ident, positive, quantity, string, tagged};
use fcl_compiler::units::Dimension;

/// Every key a ROAD block understands.
pub const KEYS: &[&str] = &["PROFILE", "REAR", "LEFT_RIGHT", "NOISE"];

const PROFILES: &[&str] = &["FILTERED_WHITE_NOISE", "SINE", "BUMP", "PULSE", "CSV"];
const REAR_MODELS: &[&str] = &["PADE1", "EXACT_DELAY"];
const RANDOM_LATERAL: &[&str] = &["PAPER_FILTER", "IDENTICAL", "INDEPENDENT", "COHERENCE"];
const DETERMINISTIC_LATERAL: &[&str] = &["IDENTICAL", "OPPOSITE", "LEFT_ONLY"];
const NOISE_MODELS: &[&str] = &["UNIT_ONE_SIDED", "SIMULINK_BAND_LIMITED"];
const CLASSES: &[&str] = &["A", "B", "C", "D", "E", "F", "G", "H"];

/// What kind of input a road is, for the reproduction's `input` column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoadKind {
    /// Filtered white noise (the paper's random road).
    WhiteNoise,
    /// A sinusoid.
    Sinusoidal,
    /// A bump or pulse.
    Pulse,
    /// Samples from a file.
    Profile,
}

impl RoadKind {
    /// The name used in `results.csv` (`white_noise`, `sinusoidal`, `pulse`, `profile`).
    pub fn name(self) -> &'static str {
        match self {
            RoadKind::WhiteNoise => "white_noise",
            RoadKind::Sinusoidal => "sinusoidal",
            RoadKind::Pulse => "pulse",
            RoadKind::Profile => "profile",
        }
    }

    /// The kind of a lowered road.
    pub fn of(spec: &RoadSpec) -> Self {
        match spec {
            RoadSpec::Random(_) => RoadKind::WhiteNoise,
            RoadSpec::Sine(_) => RoadKind::Sinusoidal,
            RoadSpec::Bump(_) => RoadKind::Pulse,
            RoadSpec::Profile(_) => RoadKind::Profile,
        }
    }
}

/// Lowers one ROAD block; errors go to `diags` and give `None`.
pub fn lower(
    block: &DataBlock,
    loader: &dyn SourceLoader,
    diags: &mut Vec<Diagnostic>,
) -> Option<RoadSpec> {
    let before = diags.len();
    let keys = Keys::new(block, KEYS, diags);
    keys.report_unknown(diags);
    let profile = keys.require("PROFILE", "what the road is", diags)?;
    let (name, args) = match profile {
        Value::Call { name, args, .. } => (name, args.as_slice()),
        other => match ident(other) {
            Ok(name) => (name, &[][..]),
            Err(_) => {
                diags.push(
                    Diagnostic::error(Code::TypeMismatch, "expected a road profile", other.span())
                        .with_label("expected e.g. `FILTERED_WHITE_NOISE (CLASS C)`")
                        .with_note(format!("road profiles: {}", PROFILES.join(", "))),
                );
                return None;
            }
        },
    };
    let kind = ok(choice(name, "road profile", PROFILES), diags)?;
    let whole = Value::List {
        items: args.to_vec(),
        span: profile.span(),
    };
    let spec = match PROFILES[kind] {
        "FILTERED_WHITE_NOISE" => random(&keys, &whole, diags).map(RoadSpec::Random),
        "SINE" => sine(&keys, &whole, diags).map(RoadSpec::Sine),
        "BUMP" | "PULSE" => {
            let shape = if PROFILES[kind] == "BUMP" {
                BumpShape::OneMinusCos
            } else {
                BumpShape::Rectangular
            };
            bump(&keys, &whole, shape, diags).map(RoadSpec::Bump)
        }
        _ => csv_profile(&keys, args, profile, loader, diags).map(RoadSpec::Profile),
    };
    if PROFILES[kind] != "FILTERED_WHITE_NOISE" {
        for key in ["REAR", "NOISE"] {
            if let Some(s) = keys.setting(key) {
                diags.push(
                    Diagnostic::error(
                        Code::ConflictingKeys,
                        format!("`{key}` applies only to FILTERED_WHITE_NOISE roads"),
                        s.key.span,
                    )
                    .with_label("not used by this road")
                    .with_secondary(name.span, "this road is deterministic"),
                );
            }
        }
    }
    if diags[before..].iter().any(Diagnostic::is_error) {
        return None;
    }
    let spec = spec?;
    if let Err(message) = spec.validate().map_err(|e| e.to_string()) {
        diags.push(Diagnostic::error(Code::OutOfRange, message, profile.span()));
        return None;
    }
    Some(spec)
}

fn random(keys: &Keys<'_>, args: &Value, diags: &mut Vec<Diagnostic>) -> Option<RandomRoad> {
    let paper = RandomRoad::paper2018();
    let tags = ok(tagged(args, &["CLASS", "GQ", "N0", "N00"]), diags)?;
    let mut road = paper;
    let mut roughness = None;
    for Tagged {
        tag,
        value: v,
        span,
    } in tags
    {
        // A borrowed or a rebuilt (negated) value: see `values::tagged`.
        let v: &Value = &v;
        match tag {
            "CLASS" => {
                let class = ok(ident(v), diags)
                    .and_then(|c| ok(choice(c, "ISO 8608 road class", CLASSES), diags))?;
                let classes = [
                    IsoClass::A,
                    IsoClass::B,
                    IsoClass::C,
                    IsoClass::D,
                    IsoClass::E,
                    IsoClass::F,
                    IsoClass::G,
                    IsoClass::H,
                ];
                roughness = conflicting(roughness, span, Roughness::Class(classes[class]), diags);
            }
            "GQ" => {
                let gq = ok(positive(v, Dimension::ROUGHNESS), diags)?;
                roughness = conflicting(roughness, span, Roughness::Gq(gq), diags);
            }
            "N0" => road.n0 = ok(positive(v, Dimension::WAVENUMBER), diags)?,
            _ => road.n00 = ok(positive(v, Dimension::WAVENUMBER), diags)?,
        }
    }
    match roughness {
        Some((r, _)) => road.roughness = r,
        None => {
            diags.push(
                Diagnostic::error(
                    Code::MissingKey,
                    "a random road needs its roughness",
                    args.span(),
                )
                .with_label("add `CLASS C` or `GQ 256e-6 m^3`"),
            );
            return None;
        }
    }
    if let Some(v) = keys.get("REAR") {
        let i = ok(ident(v), diags)
            .and_then(|n| ok(choice(n, "rear-wheel model", REAR_MODELS), diags))?;
        road.rear = [RearModel::Pade1, RearModel::ExactDelay][i];
    }
    if let Some(v) = keys.get("LEFT_RIGHT") {
        road.lateral = random_lateral(v, diags)?;
    }
    if let Some(v) = keys.get("NOISE") {
        road.noise = noise(v, diags)?;
    }
    Some(road)
}

/// Records `new` unless the roughness was already given (CLASS and GQ exclude each other).
fn conflicting(
    old: Option<(Roughness, fcl_lang::ast::Span)>,
    span: fcl_lang::ast::Span,
    new: Roughness,
    diags: &mut Vec<Diagnostic>,
) -> Option<(Roughness, fcl_lang::ast::Span)> {
    if let Some((_, first)) = old {
        diags.push(
            Diagnostic::error(Code::ConflictingKeys, "roughness given twice", span)
                .with_label("`CLASS` and `GQ` exclude each other")
                .with_secondary(first, "roughness first given here"),
        );
        return old;
    }
    Some((new, span))
}

fn random_lateral(v: &Value, diags: &mut Vec<Diagnostic>) -> Option<LateralModel> {
    let (name, args) = match v {
        Value::Call { name, args, .. } => (name, args.as_slice()),
        other => (ok(ident(other), diags)?, &[][..]),
    };
    let i = ok(choice(name, "left/right model", RANDOM_LATERAL), diags)?;
    match RANDOM_LATERAL[i] {
        "PAPER_FILTER" => Some(LateralModel::PaperFilter),
        "IDENTICAL" => Some(LateralModel::Identical),
        "INDEPENDENT" => Some(LateralModel::Independent),
        _ => {
            let Some(arg) = args.first() else {
                diags.push(
                    Diagnostic::error(Code::MissingKey, "COHERENCE needs a value", name.span)
                        .with_label("write `COHERENCE (0.5)`: γ² in [0, 1]"),
                );
                return None;
            };
            let c = ok(quantity(arg, Dimension::NONE), diags)?;
            if !(0.0..=1.0).contains(&c) {
                diags.push(
                    Diagnostic::error(Code::OutOfRange, "coherence must lie in [0, 1]", arg.span())
                        .with_label("expected γ² between 0 and 1"),
                );
                return None;
            }
            Some(LateralModel::Coherence(c))
        }
    }
}

fn noise(v: &Value, diags: &mut Vec<Diagnostic>) -> Option<NoiseConvention> {
    let (name, args) = match v {
        Value::Call { name, args, .. } => (name, args.as_slice()),
        other => (ok(ident(other), diags)?, &[][..]),
    };
    let i = ok(choice(name, "noise convention", NOISE_MODELS), diags)?;
    if i == 0 {
        return Some(NoiseConvention::UnitOneSided);
    }
    let whole = Value::List {
        items: args.to_vec(),
        span: v.span(),
    };
    let tags = ok(tagged(&whole, &["POWER"]), diags)?;
    let Some(Tagged { value: p, .. }) = tags.first() else {
        diags.push(
            Diagnostic::error(
                Code::MissingKey,
                "SIMULINK_BAND_LIMITED needs a noise power",
                name.span,
            )
            .with_label("write `SIMULINK_BAND_LIMITED (POWER 0.025)`"),
        );
        return None;
    };
    let noise_power = ok(positive(p, Dimension::NONE), diags)?;
    Some(NoiseConvention::SimulinkBandLimited { noise_power })
}

fn deterministic_tracks(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) -> Option<TrackRelation> {
    let Some(v) = keys.get("LEFT_RIGHT") else {
        return Some(TrackRelation::Identical);
    };
    let i = ok(ident(v), diags).and_then(|n| {
        ok(
            choice(
                n,
                "left/right relation of a deterministic road",
                DETERMINISTIC_LATERAL,
            ),
            diags,
        )
    })?;
    Some(
        [
            TrackRelation::Identical,
            TrackRelation::Opposite,
            TrackRelation::LeftOnly,
        ][i],
    )
}

fn sine(keys: &Keys<'_>, args: &Value, diags: &mut Vec<Diagnostic>) -> Option<SineRoad> {
    let tags = ok(
        tagged(args, &["AMPLITUDE", "WAVELENGTH", "FREQUENCY"]),
        diags,
    )?;
    let mut amplitude = None;
    let mut period = None;
    for Tagged {
        tag,
        value: v,
        span,
    } in tags
    {
        // A borrowed or a rebuilt (negated) value: see `values::tagged`.
        let v: &Value = &v;
        match tag {
            "AMPLITUDE" => amplitude = ok(positive(v, Dimension::LENGTH), diags),
            "WAVELENGTH" | "FREQUENCY" => {
                let p = if tag == "WAVELENGTH" {
                    SinePeriod::Wavelength(ok(positive(v, Dimension::LENGTH), diags)?)
                } else {
                    SinePeriod::Frequency(ok(positive(v, Dimension::FREQUENCY), diags)?)
                };
                if period.is_some() {
                    diags.push(
                        Diagnostic::error(Code::ConflictingKeys, "period given twice", span)
                            .with_label("give either WAVELENGTH or FREQUENCY"),
                    );
                }
                period = Some(p);
            }
            _ => {}
        }
    }
    let (Some(amplitude), Some(period)) = (amplitude, period) else {
        diags.push(
            Diagnostic::error(
                Code::MissingKey,
                "a sine road needs an amplitude and a period",
                args.span(),
            )
            .with_label("write e.g. `SINE (AMPLITUDE 10 mm, WAVELENGTH 15 m)`"),
        );
        return None;
    };
    Some(SineRoad {
        amplitude,
        period,
        tracks: deterministic_tracks(keys, diags)?,
    })
}

fn bump(
    keys: &Keys<'_>,
    args: &Value,
    shape: BumpShape,
    diags: &mut Vec<Diagnostic>,
) -> Option<BumpRoad> {
    let tags = ok(tagged(args, &["HEIGHT", "LENGTH", "START"]), diags)?;
    let (mut height, mut length, mut start) = (None, None, Some(0.0));
    for Tagged { tag, value: v, .. } in tags {
        // A borrowed or a rebuilt (negated) value: see `values::tagged`.
        let v: &Value = &v;
        match tag {
            "HEIGHT" => height = ok(quantity(v, Dimension::LENGTH), diags),
            "LENGTH" => length = ok(positive(v, Dimension::LENGTH), diags),
            _ => start = ok(quantity(v, Dimension::LENGTH), diags),
        }
    }
    let (Some(height), Some(length), Some(start)) = (height, length, start) else {
        diags.push(
            Diagnostic::error(
                Code::MissingKey,
                "a bump needs a height and a length",
                args.span(),
            )
            .with_label("write e.g. `BUMP (HEIGHT 40 mm, LENGTH 5 m, START 10 m)`"),
        );
        return None;
    };
    Some(BumpRoad {
        height,
        length,
        start,
        shape,
        tracks: deterministic_tracks(keys, diags)?,
    })
}

fn csv_profile(
    keys: &Keys<'_>,
    args: &[Value],
    profile: &Value,
    loader: &dyn SourceLoader,
    diags: &mut Vec<Diagnostic>,
) -> Option<ProfileRoad> {
    let Some(path_value) = args.first() else {
        diags.push(
            Diagnostic::error(Code::MissingKey, "CSV needs a file name", profile.span())
                .with_label("write `CSV (\"profile.csv\")`"),
        );
        return None;
    };
    let path = ok(string(path_value), diags)?;
    if keys.get("LEFT_RIGHT").is_some() {
        diags.push(
            Diagnostic::error(
                Code::ConflictingKeys,
                "a CSV profile gives its tracks itself",
                keys.get("LEFT_RIGHT")?.span(),
            )
            .with_label("not used by CSV roads")
            .with_note("a third CSV column is the right track; without it both tracks are equal"),
        );
        return None;
    }
    let text = match loader.load(path) {
        Ok(t) => t,
        Err(e) => {
            diags.push(
                Diagnostic::error(
                    Code::Io,
                    format!("cannot read `{path}`: {e}"),
                    path_value.span(),
                )
                .with_label("this file")
                .with_note("the path is relative to the .fcl file"),
            );
            return None;
        }
    };
    match parse_profile_csv(&text) {
        Ok(p) => Some(p),
        Err(e) => {
            diags.push(
                Diagnostic::error(
                    Code::InvalidProfile,
                    format!("`{path}`: {e}"),
                    path_value.span(),
                )
                .with_label("in this file")
                .with_note(
                    "expected columns `distance_m,height_m[,right_height_m]`, distance increasing",
                ),
            );
            None
        }
    }
}

/// Parses `distance,height[,right_height]` rows (metres); a first row that is not numeric
/// is a header; `#` starts a comment line; a leading byte-order mark is skipped (with it,
/// a first numeric row would pass for a header and be lost).
pub fn parse_profile_csv(text: &str) -> Result<ProfileRoad, ProfileCsvError> {
    let mut left = Vec::new();
    let mut right = Vec::new();
    let mut columns = None;
    for (n, line) in fcl_compiler::data::strip_bom(text).lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let numbers: Result<Vec<f64>, _> = cells.iter().map(|c| c.parse::<f64>()).collect();
        let Ok(numbers) = numbers else {
            if left.is_empty() && columns.is_none() {
                columns = Some(cells.len());
                continue;
            }
            return Err(ProfileCsvError::NotANumber { line: n + 1 });
        };
        let width = *columns.get_or_insert(numbers.len());
        if numbers.len() != width || !(2..=3).contains(&width) {
            return Err(ProfileCsvError::Columns {
                line: n + 1,
                found: numbers.len(),
            });
        }
        if numbers.iter().any(|x| !x.is_finite()) {
            return Err(ProfileCsvError::NotFinite { line: n + 1 });
        }
        left.push((numbers[0], numbers[1]));
        if width == 3 {
            right.push((numbers[0], numbers[2]));
        }
    }
    let road = ProfileRoad {
        left,
        right: (!right.is_empty()).then_some(right),
    };
    RoadSpec::Profile(road.clone()).validate()?;
    Ok(road)
}

/// Why a CSV road profile cannot be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProfileCsvError {
    /// A row after the header with a cell that is not a number.
    #[error("line {line}: not a number")]
    NotANumber {
        /// The 1-based line.
        line: usize,
    },
    /// A row whose width differs from the first row's, or is neither 2 nor 3.
    #[error("line {line}: expected 2 or 3 columns, found {found}")]
    Columns {
        /// The 1-based line.
        line: usize,
        /// The row's cells.
        found: usize,
    },
    /// A row with an infinite or NaN value.
    #[error("line {line}: values must be finite")]
    NotFinite {
        /// The 1-based line.
        line: usize,
    },
    /// The samples do not make a valid profile (none, or distance not increasing).
    #[error(transparent)]
    Profile(#[from] RoadError),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_byte_order_mark_does_not_hide_the_first_row() {
        let p = parse_profile_csv("\u{FEFF}0,0\n1,0.01\n2,0\n").unwrap();
        assert_eq!(p.left, vec![(0.0, 0.0), (1.0, 0.01), (2.0, 0.0)]);
    }

    #[test]
    fn csv_with_header_and_two_tracks() {
        let p = parse_profile_csv("x,left,right\n0,0,0\n1,0.01,0.02\n# note\n2,0,0\n").unwrap();
        assert_eq!(p.left, vec![(0.0, 0.0), (1.0, 0.01), (2.0, 0.0)]);
        assert_eq!(p.right.unwrap()[1], (1.0, 0.02));
    }

    #[test]
    fn csv_rejects_unordered_and_ragged_rows() {
        assert!(
            parse_profile_csv("0,0\n0,1\n")
                .unwrap_err()
                .to_string()
                .contains("increase")
        );
        assert!(
            parse_profile_csv("0,0\n1,1,1\n")
                .unwrap_err()
                .to_string()
                .contains("columns")
        );
        assert!(
            parse_profile_csv("0,0\n1,x\n")
                .unwrap_err()
                .to_string()
                .contains("line 2")
        );
        assert!(
            parse_profile_csv("")
                .unwrap_err()
                .to_string()
                .contains("no samples")
        );
    }
}
