//! Units of measure: converting a written unit (`kN/m`, `km/h`, `kg*m^2`) to SI.
//!
//! Data blocks may write any quantity with an explicit unit; the runtime only ever sees SI
//! values. Conversion happens here, once, together with a dimension check, so that
//! `SPRING 20.6 kg` is an error that names both the unit written and the one expected,
//! instead of a silently wrong car.
//!
//! Dimensions are exponents of the SI base units kilogram, metre and second. Angles are
//! dimensionless (radian = 1, degree = π/180), as in SI, so `rad/s` and `Hz` have the same
//! dimension; the factor differs.

use std::fmt;

use fcl_lang::ast::Unit;

/// The dimension of a quantity: exponents of kg, m and s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dimension {
    /// Exponent of the kilogram.
    pub mass: i8,
    /// Exponent of the metre.
    pub length: i8,
    /// Exponent of the second.
    pub time: i8,
}

impl Dimension {
    /// A pure number (also angles in radians).
    pub const NONE: Dimension = Dimension::new(0, 0, 0);
    /// kg.
    pub const MASS: Dimension = Dimension::new(1, 0, 0);
    /// m.
    pub const LENGTH: Dimension = Dimension::new(0, 1, 0);
    /// s.
    pub const TIME: Dimension = Dimension::new(0, 0, 1);
    /// 1/s (Hz).
    pub const FREQUENCY: Dimension = Dimension::new(0, 0, -1);
    /// m/s.
    pub const VELOCITY: Dimension = Dimension::new(0, 1, -1);
    /// N = kg*m/s^2.
    pub const FORCE: Dimension = Dimension::new(1, 1, -2);
    /// N/m = kg/s^2.
    pub const STIFFNESS: Dimension = Dimension::new(1, 0, -2);
    /// N*s/m = kg/s.
    pub const DAMPING: Dimension = Dimension::new(1, 0, -1);
    /// kg*m^2.
    pub const INERTIA: Dimension = Dimension::new(1, 2, 0);
    /// 1/m (spatial frequency).
    pub const WAVENUMBER: Dimension = Dimension::new(0, -1, 0);
    /// m^3 (road roughness Gq(n0), m^2 per cycle/m).
    pub const ROUGHNESS: Dimension = Dimension::new(0, 3, 0);

    /// A dimension from its exponents.
    pub const fn new(mass: i8, length: i8, time: i8) -> Self {
        Dimension { mass, length, time }
    }

    fn mul_pow(self, other: Dimension, power: i32) -> Option<Dimension> {
        let combine = |a: i8, b: i8| -> Option<i8> {
            let v = i32::from(a) + i32::from(b) * power;
            i8::try_from(v).ok()
        };
        Some(Dimension {
            mass: combine(self.mass, other.mass)?,
            length: combine(self.length, other.length)?,
            time: combine(self.time, other.time)?,
        })
    }
}

/// The usual name of a dimension where it has one (`N/m` rather than `kg/s^2`), so that
/// messages speak the reader's language.
const NAMED_DIMENSIONS: &[(Dimension, &str)] = &[
    (Dimension::NONE, "a plain number"),
    (Dimension::FORCE, "N"),
    (Dimension::STIFFNESS, "N/m"),
    (Dimension::DAMPING, "N*s/m"),
    (Dimension::FREQUENCY, "Hz"),
    (Dimension::VELOCITY, "m/s"),
];

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some((_, name)) = NAMED_DIMENSIONS.iter().find(|(d, _)| d == self) {
            return f.write_str(name);
        }
        let mut num = Vec::new();
        let mut den = Vec::new();
        for (symbol, exp) in [("kg", self.mass), ("m", self.length), ("s", self.time)] {
            let part = |e: i8| {
                if e == 1 {
                    symbol.to_string()
                } else {
                    format!("{symbol}^{e}")
                }
            };
            match exp.cmp(&0) {
                std::cmp::Ordering::Greater => num.push(part(exp)),
                std::cmp::Ordering::Less => den.push(part(-exp)),
                std::cmp::Ordering::Equal => {}
            }
        }
        let num = if num.is_empty() {
            "1".to_string()
        } else {
            num.join("*")
        };
        if den.is_empty() {
            f.write_str(&num)
        } else {
            write!(f, "{num}/{}", den.join("/"))
        }
    }
}

/// Every unit symbol the language knows: its SI factor as `numerator / denominator`, and
/// its dimension. Sub-units are kept as divisions so that `958 mm` converts to exactly
/// the double nearest 0.958 (958 / 1000), not 958 × 0.001.
const SYMBOLS: &[(&str, f64, f64, Dimension)] = &[
    ("kg", 1.0, 1.0, Dimension::MASS),
    ("g", 1.0, 1e3, Dimension::MASS),
    ("t", 1e3, 1.0, Dimension::MASS),
    ("N", 1.0, 1.0, Dimension::FORCE),
    ("kN", 1e3, 1.0, Dimension::FORCE),
    ("m", 1.0, 1.0, Dimension::LENGTH),
    ("mm", 1.0, 1e3, Dimension::LENGTH),
    ("cm", 1.0, 1e2, Dimension::LENGTH),
    ("km", 1e3, 1.0, Dimension::LENGTH),
    ("um", 1.0, 1e6, Dimension::LENGTH),
    ("s", 1.0, 1.0, Dimension::TIME),
    ("ms", 1.0, 1e3, Dimension::TIME),
    ("us", 1.0, 1e6, Dimension::TIME),
    ("min", 60.0, 1.0, Dimension::TIME),
    ("h", 3600.0, 1.0, Dimension::TIME),
    ("Hz", 1.0, 1.0, Dimension::FREQUENCY),
    ("kHz", 1e3, 1.0, Dimension::FREQUENCY),
    ("rad", 1.0, 1.0, Dimension::NONE),
    ("deg", std::f64::consts::PI, 180.0, Dimension::NONE),
];

/// A conversion to SI: multiply by `num`, then divide by `den`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    /// Multiplier.
    pub num: f64,
    /// Divisor.
    pub den: f64,
}

impl Scale {
    /// `value` in SI units.
    pub fn apply(self, value: f64) -> f64 {
        value * self.num / self.den
    }
}

/// Why a unit could not be converted.
#[derive(Clone, Debug, PartialEq)]
pub enum UnitError {
    /// A symbol the language does not know, with the closest known one if any.
    UnknownSymbol {
        /// The symbol as written.
        symbol: String,
        /// A known symbol that is spelled alike.
        suggestion: Option<&'static str>,
    },
    /// A power so large that the dimension does not fit (`m^200`).
    PowerTooLarge,
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnitError::UnknownSymbol { symbol, .. } => write!(f, "unknown unit `{symbol}`"),
            UnitError::PowerTooLarge => f.write_str("unit power too large"),
        }
    }
}

/// All known unit symbols, for help texts.
pub fn known_symbols() -> impl Iterator<Item = &'static str> {
    SYMBOLS.iter().map(|(s, _, _, _)| *s)
}

/// The conversion to SI and the dimension of a written unit: `20.6 kN/m` is
/// `scale.apply(20.6)` N/m. Symbols are case-sensitive (`mm` is not `Mm`), as in SI.
pub fn to_si(unit: &Unit) -> Result<(Scale, Dimension), UnitError> {
    let mut scale = Scale { num: 1.0, den: 1.0 };
    let mut dim = Dimension::NONE;
    for f in &unit.factors {
        let Some((_, num, den, d)) = SYMBOLS.iter().find(|(s, _, _, _)| *s == f.symbol) else {
            return Err(UnitError::UnknownSymbol {
                symbol: f.symbol.clone(),
                suggestion: fcl_lang::suggest::closest(&f.symbol, known_symbols()),
            });
        };
        let (n, d2) = if f.power >= 0 { (num, den) } else { (den, num) };
        let p = f.power.abs();
        scale.num *= n.powi(p);
        scale.den *= d2.powi(p);
        dim = dim.mul_pow(*d, f.power).ok_or(UnitError::PowerTooLarge)?;
    }
    Ok((scale, dim))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fcl_lang::ast::{Span, UnitFactor};

    fn unit(factors: &[(&str, i32)]) -> Unit {
        Unit {
            factors: factors
                .iter()
                .map(|(s, p)| UnitFactor {
                    symbol: s.to_string(),
                    power: *p,
                })
                .collect(),
            span: Span::default(),
        }
    }

    #[test]
    fn compound_units_convert_to_si() {
        type Case<'a> = (&'a [(&'a str, i32)], f64, Dimension);
        let cases: &[Case] = &[
            (&[("kN", 1), ("m", -1)], 1e3, Dimension::STIFFNESS),
            (&[("N", 1), ("s", 1), ("m", -1)], 1.0, Dimension::DAMPING),
            (&[("kN", 1), ("s", 1), ("m", -1)], 1e3, Dimension::DAMPING),
            (&[("kg", 1), ("m", 2)], 1.0, Dimension::INERTIA),
            (&[("km", 1), ("h", -1)], 1.0 / 3.6, Dimension::VELOCITY),
            (&[("m", -1)], 1.0, Dimension::WAVENUMBER),
            (&[("m", 3)], 1.0, Dimension::ROUGHNESS),
            (&[("mm", 1)], 1e-3, Dimension::LENGTH),
            (&[("ms", 1)], 1e-3, Dimension::TIME),
            (&[("deg", 1)], std::f64::consts::PI / 180.0, Dimension::NONE),
            (&[("g", 1)], 1e-3, Dimension::MASS),
        ];
        for (factors, want_factor, want_dim) in cases {
            let (scale, dim) = to_si(&unit(factors)).unwrap();
            let factor = scale.apply(1.0);
            assert!(
                (factor - want_factor).abs() <= 1e-12 * want_factor.abs(),
                "{factors:?}: {factor} != {want_factor}"
            );
            assert_eq!(dim, *want_dim, "{factors:?}");
        }
    }

    #[test]
    fn newton_is_kilogram_metre_per_second_squared() {
        let (f1, d1) = to_si(&unit(&[("N", 1)])).unwrap();
        let (f2, d2) = to_si(&unit(&[("kg", 1), ("m", 1), ("s", -2)])).unwrap();
        assert_eq!((f1.apply(1.0), d1), (f2.apply(1.0), d2));
        let (f, d) = to_si(&unit(&[("Hz", 1)])).unwrap();
        assert_eq!((f.apply(1.0), d), (1.0, Dimension::new(0, 0, -1)));
    }

    #[test]
    fn sub_units_convert_to_the_nearest_double() {
        let mm = to_si(&unit(&[("mm", 1)])).unwrap().0;
        assert_eq!(mm.apply(958.0), 0.958);
        let kmh = to_si(&unit(&[("km", 1), ("h", -1)])).unwrap().0;
        assert_eq!(kmh.apply(72.0), 20.0);
    }

    #[test]
    fn unknown_symbol_suggests_a_close_one() {
        let err = to_si(&unit(&[("kNn", 1)])).unwrap_err();
        assert_eq!(
            err,
            UnitError::UnknownSymbol {
                symbol: "kNn".into(),
                suggestion: Some("kN")
            }
        );
    }

    #[test]
    fn dimensions_print_in_familiar_units() {
        assert_eq!(Dimension::STIFFNESS.to_string(), "N/m");
        assert_eq!(Dimension::INERTIA.to_string(), "kg*m^2");
        assert_eq!(Dimension::WAVENUMBER.to_string(), "1/m");
        assert_eq!(Dimension::ROUGHNESS.to_string(), "m^3");
        assert_eq!(Dimension::NONE.to_string(), "a plain number");
    }
}
