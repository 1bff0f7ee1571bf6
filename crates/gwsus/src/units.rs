//! Physical quantities with units.
//!
//! Everything inside gwsus is SI. Model files and command-line arguments may
//! give a number (taken as SI) or a string with a unit: `"25 um"`, `"4.2 kg"`,
//! `"5 kHz"`, `"72 GPa"`, `"9.81 m/s^2"`, `"1.9 N m/rad"`. Units are parsed by
//! a small expression parser (products with spaces or `*`, quotients with `/`,
//! powers with `^`), so any combination of the base units below works.
//!
//! A field has an expected [`Dim`]; a value of another dimension is an error
//! that names what was expected and what was given
//! (`expected a length, got "4 kg" (a mass)`).
//!
//! Angles are tracked as a dimension of their own so that a frequency field
//! never silently accepts an angular frequency (`"10 rad/s"` is not 10 Hz).
//! Elsewhere an angle exponent is ignored, so a rotational stiffness may be
//! written `"2 N m/rad"` or `"2 N m"`.

use serde::{Serialize, Serializer};
use std::fmt;

/// Dimension of a quantity as exponents of the SI base units plus the angle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Dim {
    /// metre
    pub m: i8,
    /// kilogram
    pub kg: i8,
    /// second
    pub s: i8,
    /// kelvin
    pub k: i8,
    /// ampere
    pub a: i8,
    /// radian (tracked, see the module documentation)
    pub rad: i8,
}

const fn d(m: i8, kg: i8, s: i8, k: i8, a: i8) -> Dim {
    Dim {
        m,
        kg,
        s,
        k,
        a,
        rad: 0,
    }
}

impl Dim {
    /// No dimension (pure number).
    pub const NONE: Dim = d(0, 0, 0, 0, 0);
    /// Length, m.
    pub const LENGTH: Dim = d(1, 0, 0, 0, 0);
    /// Area, m^2.
    pub const AREA: Dim = d(2, 0, 0, 0, 0);
    /// Mass, kg.
    pub const MASS: Dim = d(0, 1, 0, 0, 0);
    /// Time, s.
    pub const TIME: Dim = d(0, 0, 1, 0, 0);
    /// Frequency in Hz (cycles per second), s^-1.
    pub const FREQUENCY: Dim = d(0, 0, -1, 0, 0);
    /// Temperature, K.
    pub const TEMPERATURE: Dim = d(0, 0, 0, 1, 0);
    /// Force, N.
    pub const FORCE: Dim = d(1, 1, -2, 0, 0);
    /// Pressure, stress or modulus, Pa.
    pub const PRESSURE: Dim = d(-1, 1, -2, 0, 0);
    /// Energy, J.
    pub const ENERGY: Dim = d(2, 1, -2, 0, 0);
    /// Power, W.
    pub const POWER: Dim = d(2, 1, -3, 0, 0);
    /// Mass density, kg/m^3.
    pub const DENSITY: Dim = d(-3, 1, 0, 0, 0);
    /// Linear mass density, kg/m.
    pub const LINEAR_DENSITY: Dim = d(-1, 1, 0, 0, 0);
    /// Translational stiffness, N/m.
    pub const STIFFNESS: Dim = d(0, 1, -2, 0, 0);
    /// Rotational stiffness, N m/rad (the radian is optional).
    pub const ROTATIONAL_STIFFNESS: Dim = d(2, 1, -2, 0, 0);
    /// Moment of inertia, kg m^2.
    pub const INERTIA: Dim = d(2, 1, 0, 0, 0);
    /// Velocity, m/s.
    pub const VELOCITY: Dim = d(1, 0, -1, 0, 0);
    /// Acceleration, m/s^2.
    pub const ACCELERATION: Dim = d(1, 0, -2, 0, 0);
    /// Voltage, V.
    pub const VOLTAGE: Dim = d(2, 1, -3, 0, -1);
    /// Capacitance, F.
    pub const CAPACITANCE: Dim = d(-2, -1, 4, 0, 2);
    /// Voltage per length, V/m (an electric field; a capacitive sensor's
    /// sensitivity).
    pub const VOLTAGE_PER_LENGTH: Dim = d(1, 1, -3, 0, -1);
    /// Capacitance per length, F/m (dC/dx; a 2-D capacitance).
    pub const CAPACITANCE_PER_LENGTH: Dim = d(-3, -1, 4, 0, 2);
    /// Inductance, H.
    pub const INDUCTANCE: Dim = d(2, 1, -2, 0, -2);
    /// Resistance, ohm.
    pub const RESISTANCE: Dim = d(2, 1, -3, 0, -2);
    /// Current, A.
    pub const CURRENT: Dim = d(0, 0, 0, 0, 1);
    /// Thermal conductivity, W/(m K).
    pub const THERMAL_CONDUCTIVITY: Dim = d(1, 1, -3, -1, 0);
    /// Specific heat, J/(kg K).
    pub const SPECIFIC_HEAT: Dim = d(2, 0, -2, -1, 0);
    /// Inverse temperature, 1/K (expansion coefficients, d ln E / dT).
    pub const PER_KELVIN: Dim = d(0, 0, 0, -1, 0);
    /// Plane angle, rad.
    pub const ANGLE: Dim = Dim {
        m: 0,
        kg: 0,
        s: 0,
        k: 0,
        a: 0,
        rad: 1,
    };
    /// Angular frequency, rad/s.
    pub const ANGULAR_FREQUENCY: Dim = Dim {
        m: 0,
        kg: 0,
        s: -1,
        k: 0,
        a: 0,
        rad: 1,
    };

    fn mul(self, o: Dim) -> Dim {
        Dim {
            m: self.m + o.m,
            kg: self.kg + o.kg,
            s: self.s + o.s,
            k: self.k + o.k,
            a: self.a + o.a,
            rad: self.rad + o.rad,
        }
    }

    fn pow(self, p: i8) -> Dim {
        Dim {
            m: self.m * p,
            kg: self.kg * p,
            s: self.s * p,
            k: self.k * p,
            a: self.a * p,
            rad: self.rad * p,
        }
    }

    fn without_angle(self) -> Dim {
        Dim { rad: 0, ..self }
    }

    /// Whether a value of dimension `self` may fill a field expecting `expected`.
    ///
    /// Exact match, except that the angle exponent is ignored unless either
    /// side is a frequency or an angular frequency (so Hz and rad/s never mix).
    pub fn fits(self, expected: Dim) -> bool {
        if self == expected {
            return true;
        }
        let freq_like = |x: Dim| x.without_angle() == Dim::FREQUENCY;
        if freq_like(self) || freq_like(expected) {
            return false;
        }
        self.without_angle() == expected.without_angle()
    }

    /// A human name for the dimension ("a length", "a stiffness").
    pub fn describe(self) -> String {
        const NAMED: &[(Dim, &str)] = &[
            (Dim::NONE, "a pure number"),
            (Dim::LENGTH, "a length"),
            (Dim::AREA, "an area"),
            (Dim::MASS, "a mass"),
            (Dim::TIME, "a time"),
            (Dim::FREQUENCY, "a frequency (Hz)"),
            (Dim::ANGULAR_FREQUENCY, "an angular frequency (rad/s)"),
            (Dim::TEMPERATURE, "a temperature"),
            (Dim::FORCE, "a force"),
            (Dim::PRESSURE, "a pressure, stress or modulus"),
            (Dim::ENERGY, "an energy or torque"),
            (Dim::POWER, "a power"),
            (Dim::DENSITY, "a density"),
            (Dim::LINEAR_DENSITY, "a linear density"),
            (Dim::STIFFNESS, "a stiffness"),
            (Dim::INERTIA, "a moment of inertia"),
            (Dim::VELOCITY, "a velocity"),
            (Dim::ACCELERATION, "an acceleration"),
            (Dim::VOLTAGE, "a voltage"),
            (Dim::CAPACITANCE, "a capacitance"),
            (Dim::VOLTAGE_PER_LENGTH, "a voltage per length (V/m)"),
            (
                Dim::CAPACITANCE_PER_LENGTH,
                "a capacitance per length (F/m)",
            ),
            (Dim::INDUCTANCE, "an inductance"),
            (Dim::RESISTANCE, "a resistance"),
            (Dim::CURRENT, "a current"),
            (Dim::THERMAL_CONDUCTIVITY, "a thermal conductivity"),
            (Dim::SPECIFIC_HEAT, "a specific heat"),
            (Dim::PER_KELVIN, "an inverse temperature (1/K)"),
            (Dim::ANGLE, "an angle"),
        ];
        for (dim, name) in NAMED {
            if *dim == self {
                return (*name).to_string();
            }
        }
        if self.rad != 0 {
            let base = self.without_angle();
            for (dim, name) in NAMED {
                if *dim == base {
                    return format!("{name} (per radian)");
                }
            }
        }
        format!("a quantity in {self}")
    }
}

impl fmt::Display for Dim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts = [
            ("m", self.m),
            ("kg", self.kg),
            ("s", self.s),
            ("K", self.k),
            ("A", self.a),
            ("rad", self.rad),
        ];
        let mut first = true;
        for (u, p) in parts {
            if p == 0 {
                continue;
            }
            if !first {
                write!(f, " ")?;
            }
            first = false;
            if p == 1 {
                write!(f, "{u}")?;
            } else {
                write!(f, "{u}^{p}")?;
            }
        }
        if first {
            write!(f, "1")?;
        }
        Ok(())
    }
}

/// Error from parsing or checking a quantity.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// The text could not be read as a number with a unit.
    #[error("cannot read {text:?} as a quantity: {reason}")]
    Syntax {
        /// the text given
        text: String,
        /// what is wrong
        reason: String,
    },
    /// The unit is not one gwsus knows.
    #[error("unknown unit {unit:?} in {text:?}")]
    UnknownUnit {
        /// the unknown unit symbol
        unit: String,
        /// the text given
        text: String,
    },
    /// The quantity has the wrong dimension for the field.
    #[error("expected {expected}, got {text:?} ({got})")]
    WrongDimension {
        /// description of the expected dimension
        expected: String,
        /// description of the given dimension
        got: String,
        /// the text given
        text: String,
    },
    /// The value is not finite.
    #[error("{text:?} is not a finite number (in SI units)")]
    NotFinite {
        /// the text given
        text: String,
    },
    /// The value is finite but outside the physical range of its dimension
    /// (see [`Range`] and docs/reliability.md).
    #[error("{text:?} is {si:e} in SI units, outside the range accepted for {what}: {range}")]
    OutOfRange {
        /// the text given
        text: String,
        /// its SI value
        si: f64,
        /// description of the dimension ("a length")
        what: String,
        /// the valid range, in words
        range: String,
    },
}

/// The physical range a quantity of one dimension may take when it is read
/// from a model file or the command line.
///
/// The bounds are deliberately wide (many decades beyond anything a
/// suspension model needs) and only catch values that are certainly typing
/// errors or that overflow the arithmetic (`"1e308 km"`, `"1e-300 kg"`).
/// Zero is accepted unless `zero` is false (a position or an offset may be
/// 0); negative values are accepted unless `negative` is false (positions,
/// stiffnesses of electrostatic springs, expansion coefficients may be
/// negative); whether a particular field must be positive is checked by the
/// schema that reads it. The table is documented in docs/reliability.md.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// The smallest accepted non-zero magnitude, SI (0: no lower bound).
    pub min: f64,
    /// The largest accepted magnitude, SI.
    pub max: f64,
    /// The lower bound in words with a unit ("1 nm").
    pub min_text: &'static str,
    /// The upper bound in words with a unit ("1 km").
    pub max_text: &'static str,
    /// Whether negative values are accepted.
    pub negative: bool,
    /// Whether zero is accepted.
    pub zero: bool,
}

const fn r(min: f64, min_text: &'static str, max: f64, max_text: &'static str) -> Range {
    Range {
        min,
        max,
        min_text,
        max_text,
        negative: true,
        zero: true,
    }
}

/// The accepted range of each named dimension; dimensions not listed are
/// only checked to be finite.
const RANGES: &[(Dim, Range)] = &[
    (Dim::LENGTH, r(1e-9, "1 nm", 1e3, "1 km")),
    (Dim::AREA, r(1e-18, "1 nm^2", 1e6, "1 km^2")),
    (Dim::MASS, r(1e-12, "1 ng", 1e6, "1000 t")),
    (Dim::TIME, r(1e-12, "1 ps", 1e10, "1e10 s")),
    (Dim::FREQUENCY, r(1e-6, "1 uHz", 1e9, "1 GHz")),
    (
        Dim::ANGULAR_FREQUENCY,
        r(1e-6, "1e-6 rad/s", 1e10, "1e10 rad/s"),
    ),
    (
        Dim::TEMPERATURE,
        Range {
            negative: false,
            zero: false,
            ..r(1e-3, "1 mK", 1e4, "10000 K")
        },
    ),
    (Dim::FORCE, r(1e-18, "1e-18 N", 1e8, "1e8 N")),
    (Dim::PRESSURE, r(1e-12, "1e-12 Pa", 1e13, "1e13 Pa")),
    (Dim::ENERGY, r(1e-24, "1e-24 J", 1e9, "1e9 J")),
    (Dim::POWER, r(1e-18, "1e-18 W", 1e9, "1 GW")),
    (Dim::DENSITY, r(1e-6, "1e-6 kg/m^3", 1e6, "1e6 kg/m^3")),
    (Dim::LINEAR_DENSITY, r(1e-15, "1e-15 kg/m", 1e6, "1e6 kg/m")),
    (Dim::STIFFNESS, r(1e-12, "1e-12 N/m", 1e13, "1e13 N/m")),
    (Dim::INERTIA, r(1e-18, "1e-18 kg m^2", 1e7, "1e7 kg m^2")),
    (Dim::VELOCITY, r(1e-15, "1e-15 m/s", 1e9, "1e9 m/s")),
    (Dim::ACCELERATION, r(1e-15, "1e-15 m/s^2", 1e6, "1e6 m/s^2")),
    (Dim::VOLTAGE, r(1e-9, "1 nV", 1e6, "1 MV")),
    (Dim::CAPACITANCE, r(1e-21, "1 zF", 1.0, "1 F")),
    (
        Dim::VOLTAGE_PER_LENGTH,
        r(1e-9, "1e-9 V/m", 1e10, "1e10 V/m"),
    ),
    (
        Dim::CAPACITANCE_PER_LENGTH,
        r(1e-21, "1e-21 F/m", 1e3, "1e3 F/m"),
    ),
    (Dim::INDUCTANCE, r(1e-15, "1 fH", 1e6, "1 MH")),
    (Dim::RESISTANCE, r(1e-9, "1 nohm", 1e15, "1e15 ohm")),
    (Dim::CURRENT, r(1e-18, "1 aA", 1e6, "1 MA")),
    (
        Dim::THERMAL_CONDUCTIVITY,
        r(1e-6, "1e-6 W/m/K", 1e6, "1e6 W/m/K"),
    ),
    (
        Dim::SPECIFIC_HEAT,
        r(1e-9, "1e-9 J/kg/K", 1e6, "1e6 J/kg/K"),
    ),
    (Dim::PER_KELVIN, r(0.0, "", 1.0, "1 1/K")),
    (Dim::ANGLE, r(0.0, "", 1e3, "1000 rad")),
    (Dim::NONE, r(0.0, "", 1e15, "1e15")),
];

impl Range {
    /// The range of `dim`, if it has one (else only finiteness is checked).
    pub fn of(dim: Dim) -> Option<Range> {
        RANGES.iter().find(|(d, _)| *d == dim).map(|(_, r)| *r)
    }

    /// Whether `v` (SI) is inside the range.
    pub fn contains(&self, v: f64) -> bool {
        if !v.is_finite() {
            return false;
        }
        if v == 0.0 {
            return self.zero;
        }
        if v < 0.0 && !self.negative {
            return false;
        }
        let a = v.abs();
        a >= self.min && a <= self.max
    }

    /// The range in words ("0, or 1 nm to 1 km in magnitude").
    pub fn describe(&self) -> String {
        let span = if self.min > 0.0 {
            format!("{} to {}", self.min_text, self.max_text)
        } else {
            format!("up to {}", self.max_text)
        };
        match (self.negative, self.zero) {
            (true, true) if self.min > 0.0 => format!("0, or {span} in magnitude"),
            (true, _) => format!("{span} in magnitude"),
            (false, true) => format!("0, or {span}"),
            (false, false) => format!("above 0, {span}"),
        }
    }
}

/// Check an SI value read from `text` against the range of `dim`: it must
/// be finite, and inside [`Range::of`] `dim` if the dimension has one.
pub fn check_range(text: &str, v: f64, dim: Dim) -> Result<f64, UnitError> {
    if !v.is_finite() {
        return Err(UnitError::NotFinite {
            text: text.to_string(),
        });
    }
    match Range::of(dim) {
        Some(r) if !r.contains(v) => Err(UnitError::OutOfRange {
            text: text.to_string(),
            si: v,
            what: dim.describe(),
            range: r.describe(),
        }),
        _ => Ok(v),
    }
}

/// (symbol, scale to SI, dimension). Prefixable symbols are marked `true`.
const UNITS: &[(&str, f64, Dim, bool)] = &[
    ("m", 1.0, Dim::LENGTH, true),
    ("g", 1e-3, Dim::MASS, true),
    ("s", 1.0, Dim::TIME, true),
    ("K", 1.0, Dim::TEMPERATURE, true),
    ("A", 1.0, Dim::CURRENT, true),
    ("Hz", 1.0, Dim::FREQUENCY, true),
    ("N", 1.0, Dim::FORCE, true),
    ("Pa", 1.0, Dim::PRESSURE, true),
    ("J", 1.0, Dim::ENERGY, true),
    ("W", 1.0, Dim::POWER, true),
    ("V", 1.0, Dim::VOLTAGE, true),
    ("F", 1.0, Dim::CAPACITANCE, true),
    ("H", 1.0, Dim::INDUCTANCE, true),
    ("ohm", 1.0, Dim::RESISTANCE, true),
    ("Ohm", 1.0, Dim::RESISTANCE, true),
    ("rad", 1.0, Dim::ANGLE, true),
    ("deg", std::f64::consts::PI / 180.0, Dim::ANGLE, false),
    ("min", 60.0, Dim::TIME, false),
    ("h", 3600.0, Dim::TIME, false),
    ("t", 1000.0, Dim::MASS, false),
    ("L", 1e-3, Dim::pow_const(Dim::LENGTH, 3), false),
    ("bar", 1e5, Dim::PRESSURE, false),
    ("in", 0.0254, Dim::LENGTH, false),
    ("mil", 25.4e-6, Dim::LENGTH, false),
    ("G", 9.80665, Dim::ACCELERATION, false),
];

impl Dim {
    const fn pow_const(x: Dim, p: i8) -> Dim {
        Dim {
            m: x.m * p,
            kg: x.kg * p,
            s: x.s * p,
            k: x.k * p,
            a: x.a * p,
            rad: x.rad * p,
        }
    }
}

const PREFIXES: &[(&str, f64)] = &[
    ("Y", 1e24),
    ("Z", 1e21),
    ("E", 1e18),
    ("P", 1e15),
    ("T", 1e12),
    ("G", 1e9),
    ("M", 1e6),
    ("k", 1e3),
    ("h", 1e2),
    ("da", 1e1),
    ("d", 1e-1),
    ("c", 1e-2),
    ("m", 1e-3),
    ("u", 1e-6),
    ("µ", 1e-6),
    ("μ", 1e-6),
    ("n", 1e-9),
    ("p", 1e-12),
    ("f", 1e-15),
    ("a", 1e-18),
];

fn lookup_symbol(sym: &str) -> Option<(f64, Dim)> {
    // Exact symbols first ("min" is minutes, "mil" mils, "Pa" pascal).
    for &(u, scale, dim, _) in UNITS {
        if u == sym {
            return Some((scale, dim));
        }
    }
    for &(p, pscale) in PREFIXES {
        if let Some(rest) = sym.strip_prefix(p) {
            for &(u, scale, dim, prefixable) in UNITS {
                if prefixable && u == rest {
                    return Some((pscale * scale, dim));
                }
            }
        }
    }
    None
}

/// Parse a unit expression such as `"kg m^2"`, `"N/m"`, `"W/m/K"` or `"1/K"`
/// into its scale to SI and dimension.
pub fn parse_unit(unit: &str) -> Result<(f64, Dim), UnitError> {
    let text = unit.to_string();
    let syntax = |reason: &str| UnitError::Syntax {
        text: text.clone(),
        reason: reason.to_string(),
    };
    let mut scale = 1.0;
    let mut dim = Dim::NONE;
    // Tokenise into symbols, '/', '*', and '^n' attached to the previous symbol.
    let normalised = unit.replace(['·', '*'], " ");
    let mut dividing = false;
    let mut expect_symbol = true;
    for (i, part) in normalised.split('/').enumerate() {
        if i > 0 {
            dividing = true;
            expect_symbol = true;
        }
        let mut any = false;
        for tok in part.split_whitespace() {
            any = true;
            expect_symbol = false;
            let (sym, pow) = match tok.split_once('^') {
                Some((s, p)) => {
                    let p: i8 = p
                        .trim_matches(|c| c == '(' || c == ')')
                        .parse()
                        .map_err(|_| syntax("the power after '^' must be an integer"))?;
                    (s, p)
                }
                None => {
                    // Trailing digits as power: "m2", "s-1"... only for plain units.
                    let split = tok
                        .char_indices()
                        .find(|(_, c)| c.is_ascii_digit() || *c == '-')
                        .map(|(j, _)| j);
                    match split {
                        Some(j) if j > 0 => {
                            let p: i8 = tok[j..]
                                .parse()
                                .map_err(|_| syntax("cannot read the power of a unit"))?;
                            (&tok[..j], p)
                        }
                        _ => (tok, 1),
                    }
                }
            };
            if sym == "1" {
                continue;
            }
            let (s, dm) = lookup_symbol(sym).ok_or_else(|| UnitError::UnknownUnit {
                unit: sym.to_string(),
                text: text.clone(),
            })?;
            let p = if dividing { -pow } else { pow };
            scale *= s.powi(p as i32);
            dim = dim.mul(dm.pow(p));
        }
        if !any && i > 0 {
            return Err(syntax("nothing after '/'"));
        }
    }
    if expect_symbol && dividing {
        return Err(syntax("nothing after '/'"));
    }
    Ok((scale, dim))
}

/// Parse `"25 um"` (or `"25um"`, `"2.5e-5"`) into an SI value and its dimension.
pub fn parse_quantity(text: &str) -> Result<(f64, Dim), UnitError> {
    let t = text.trim();
    // The longest prefix that parses as a float is the number.
    let bytes = t.as_bytes();
    let mut end = 0;
    for j in (1..=bytes.len()).rev() {
        if !t.is_char_boundary(j) {
            continue;
        }
        let head = &t[..j];
        // Reject things like "5e" that f64 rejects anyway; "inf"/"nan" are caught below.
        if head.parse::<f64>().is_ok() {
            end = j;
            break;
        }
    }
    if end == 0 {
        return Err(UnitError::Syntax {
            text: text.to_string(),
            reason: "it does not start with a number".to_string(),
        });
    }
    let value: f64 = t[..end].parse().expect("checked above");
    if !value.is_finite() {
        return Err(UnitError::NotFinite {
            text: text.to_string(),
        });
    }
    let unit = t[end..].trim();
    let (scale, dim) = if unit.is_empty() {
        (1.0, Dim::NONE)
    } else {
        parse_unit(unit).map_err(|e| match e {
            UnitError::Syntax { reason, .. } => UnitError::Syntax {
                text: text.to_string(),
                reason,
            },
            UnitError::UnknownUnit { unit, .. } => UnitError::UnknownUnit {
                unit,
                text: text.to_string(),
            },
            other => other,
        })?
    };
    let si = apply_scale(value, scale);
    if !si.is_finite() {
        return Err(UnitError::NotFinite {
            text: text.to_string(),
        });
    }
    Ok((si, dim))
}

/// `value * scale`, but for scales that are the reciprocal of a whole number
/// (1e-6 for "u", 1e-3 for "g") divide by that number instead, so that
/// `"25 um"` is the double nearest 25e-6 (multiplying by the inexact 1e-6
/// is one ulp off).
fn apply_scale(value: f64, scale: f64) -> f64 {
    if scale < 1.0 {
        let inv = (1.0 / scale).round();
        if inv * scale == 1.0 {
            return value / inv;
        }
    }
    value * scale
}

/// Parse `text` as a quantity of dimension `expected`, returning its SI value.
///
/// A bare number (no unit) is taken as SI for any dimension. The SI value
/// (after the unit's scale is applied, so `"1e308 km"` overflows and is
/// caught) must be finite and inside the [`Range`] of `expected`.
pub fn parse_as(text: &str, expected: Dim) -> Result<f64, UnitError> {
    let (v, dim) = parse_quantity(text)?;
    if dim == Dim::NONE
        && !text
            .trim()
            .chars()
            .any(|c| c.is_alphabetic() && c != 'e' && c != 'E')
    {
        return check_range(text, v, expected);
    }
    if !dim.fits(expected) {
        return Err(UnitError::WrongDimension {
            expected: expected.describe(),
            got: dim.describe(),
            text: text.to_string(),
        });
    }
    check_range(text, v, expected)
}

/// A dimension known at compile time, for the typed quantities below.
pub trait Dimension {
    /// The dimension.
    const DIM: Dim;
}

/// A quantity of compile-time dimension `D`, stored as its SI value.
///
/// Deserialises from a number (SI) or a string with a unit, so that model
/// files may say `thickness = "25 um"` or `thickness = 2.5e-5`; the error for
/// a wrong dimension names what was expected. Either way the SI value must
/// be finite and inside the [`Range`] of `D` (checked after the unit's scale
/// is applied). Serialises as the SI number.
#[derive(Clone, Copy, PartialEq, PartialOrd)]
pub struct Quantity<D: Dimension> {
    /// The value in SI units.
    pub si: f64,
    _d: std::marker::PhantomData<D>,
}

impl<D: Dimension> Quantity<D> {
    /// A quantity from its SI value.
    pub const fn new(si: f64) -> Self {
        Quantity {
            si,
            _d: std::marker::PhantomData,
        }
    }
    /// The SI value.
    pub const fn get(self) -> f64 {
        self.si
    }
}

impl<D: Dimension> fmt::Debug for Quantity<D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.si, D::DIM)
    }
}

impl<D: Dimension> std::str::FromStr for Quantity<D> {
    type Err = UnitError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_as(s, D::DIM).map(Quantity::new)
    }
}

impl<D: Dimension> Serialize for Quantity<D> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(self.si)
    }
}

/// Serialised as its SI value: a JSON number.
#[cfg(feature = "schema")]
impl<D: Dimension> schemars::JsonSchema for Quantity<D> {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "double".into()
    }
    fn inline_schema() -> bool {
        true
    }
    fn json_schema(g: &mut schemars::SchemaGenerator) -> schemars::Schema {
        f64::json_schema(g)
    }
}

macro_rules! dims {
    ($($(#[$doc:meta])* $marker:ident, $alias:ident, $dim:expr;)*) => {
        $(
            #[doc = concat!("Marker for the dimension of [`", stringify!($alias), "`].")]
            #[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
            pub struct $marker;
            impl Dimension for $marker {
                const DIM: Dim = $dim;
            }
            $(#[$doc])*
            pub type $alias = Quantity<$marker>;
        )*
    };
}

dims! {
    /// A length in m.
    LengthDim, Length, Dim::LENGTH;
    /// An area in m^2.
    AreaDim, Area, Dim::AREA;
    /// A mass in kg.
    MassDim, Mass, Dim::MASS;
    /// A time in s.
    TimeDim, Time, Dim::TIME;
    /// A frequency in Hz.
    FrequencyDim, Frequency, Dim::FREQUENCY;
    /// A temperature in K.
    TemperatureDim, Temperature, Dim::TEMPERATURE;
    /// A force in N.
    ForceDim, Force, Dim::FORCE;
    /// A pressure, stress or elastic modulus in Pa.
    PressureDim, Pressure, Dim::PRESSURE;
    /// An energy in J, or a torque in N m.
    EnergyDim, Energy, Dim::ENERGY;
    /// A power in W.
    PowerDim, Power, Dim::POWER;
    /// A mass density in kg/m^3.
    DensityDim, Density, Dim::DENSITY;
    /// A translational stiffness in N/m.
    StiffnessDim, Stiffness, Dim::STIFFNESS;
    /// A rotational stiffness in N m/rad.
    RotationalStiffnessDim, RotationalStiffness, Dim::ROTATIONAL_STIFFNESS;
    /// A moment of inertia in kg m^2.
    InertiaDim, Inertia, Dim::INERTIA;
    /// A velocity in m/s.
    VelocityDim, Velocity, Dim::VELOCITY;
    /// An acceleration in m/s^2.
    AccelerationDim, Acceleration, Dim::ACCELERATION;
    /// A voltage in V.
    VoltageDim, Voltage, Dim::VOLTAGE;
    /// A capacitance in F.
    CapacitanceDim, Capacitance, Dim::CAPACITANCE;
    /// A capacitance gradient dC/dx in F/m.
    CapPerLengthDim, CapPerLength, Dim::CAPACITANCE_PER_LENGTH;
    /// An inductance in H.
    InductanceDim, Inductance, Dim::INDUCTANCE;
    /// A resistance in ohm.
    ResistanceDim, Resistance, Dim::RESISTANCE;
    /// A thermal conductivity in W/(m K).
    ThermalConductivityDim, ThermalConductivity, Dim::THERMAL_CONDUCTIVITY;
    /// A specific heat in J/(kg K).
    SpecificHeatDim, SpecificHeat, Dim::SPECIFIC_HEAT;
    /// An inverse temperature in 1/K.
    PerKelvinDim, PerKelvin, Dim::PER_KELVIN;
    /// An angle in rad.
    AngleDim, Angle, Dim::ANGLE;
    /// A pure number.
    DimensionlessDim, Dimensionless, Dim::NONE;
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn parses_common_units() {
        let cases = [
            ("25 um", 25e-6, Dim::LENGTH),
            ("25um", 25e-6, Dim::LENGTH),
            ("3 mm", 3e-3, Dim::LENGTH),
            ("4.2 kg", 4.2, Dim::MASS),
            ("300 K", 300.0, Dim::TEMPERATURE),
            ("5 kHz", 5e3, Dim::FREQUENCY),
            ("72 GPa", 72e9, Dim::PRESSURE),
            ("0.5 W", 0.5, Dim::POWER),
            ("9.81 m/s^2", 9.81, Dim::ACCELERATION),
            ("49 W/m/K", 49.0, Dim::THERMAL_CONDUCTIVITY),
            ("486 J/kg/K", 486.0, Dim::SPECIFIC_HEAT),
            ("1.2e-5 1/K", 1.2e-5, Dim::PER_KELVIN),
            ("2 g/cm^3", 2000.0, Dim::DENSITY),
            ("1 kg m^2", 1.0, Dim::INERTIA),
            ("25.9 pF", 25.9e-12, Dim::CAPACITANCE),
            ("7.5 mg", 7.5e-6, Dim::MASS),
            ("2 min", 120.0, Dim::TIME),
            ("196 N/m", 196.0, Dim::STIFFNESS),
        ];
        for (text, v, dim) in cases {
            let (got, gdim) = parse_quantity(text).unwrap();
            assert_relative_eq!(got, v, max_relative = 1e-12);
            assert_eq!(gdim, dim, "{text}");
        }
    }

    #[test]
    fn submultiples_are_exact() {
        // Whole numbers of a submultiple give the double nearest the decimal
        // value, as a literal would.
        assert_eq!(parse_as("25 um", Dim::LENGTH).unwrap(), 25e-6);
        assert_eq!(parse_as("100 um", Dim::LENGTH).unwrap(), 100e-6);
        assert_eq!(parse_as("3 mm", Dim::LENGTH).unwrap(), 3e-3);
        assert_eq!(parse_as("42 g", Dim::MASS).unwrap(), 42e-3);
        assert_relative_eq!(
            parse_as("4.2 g", Dim::MASS).unwrap(),
            4.2e-3,
            max_relative = 1e-15
        );
        assert_relative_eq!(
            parse_as("1 mil", Dim::LENGTH).unwrap(),
            25.4e-6,
            max_relative = 1e-15
        );
        assert_relative_eq!(
            parse_as("180 deg", Dim::ANGLE).unwrap(),
            std::f64::consts::PI,
            max_relative = 1e-15
        );
    }

    #[test]
    fn wrong_dimension_names_both() {
        let e = parse_as("4 kg", Dim::LENGTH).unwrap_err();
        assert_eq!(e.to_string(), "expected a length, got \"4 kg\" (a mass)");
        let e = parse_as("4 kg", Dim::VOLTAGE_PER_LENGTH).unwrap_err();
        assert!(e.to_string().contains("a voltage per length (V/m)"), "{e}");
        assert_eq!(
            parse_as("8000 V/m", Dim::VOLTAGE_PER_LENGTH).unwrap(),
            8000.0
        );
        assert!((parse_as("1 pF/mm", Dim::CAPACITANCE_PER_LENGTH).unwrap() - 1e-9).abs() < 1e-24);
    }

    #[test]
    fn angular_frequency_is_not_frequency() {
        assert!(parse_as("10 rad/s", Dim::FREQUENCY).is_err());
        assert!(parse_as("10 Hz", Dim::ANGULAR_FREQUENCY).is_err());
        assert_relative_eq!(parse_as("10 rad/s", Dim::ANGULAR_FREQUENCY).unwrap(), 10.0);
        // Elsewhere the radian is optional.
        assert_relative_eq!(
            parse_as("2 N m/rad", Dim::ROTATIONAL_STIFFNESS).unwrap(),
            2.0
        );
        assert_relative_eq!(parse_as("2 N m", Dim::ROTATIONAL_STIFFNESS).unwrap(), 2.0);
        assert_relative_eq!(
            parse_as("90 deg", Dim::ANGLE).unwrap(),
            std::f64::consts::FRAC_PI_2,
            max_relative = 1e-15
        );
    }

    #[test]
    fn bare_numbers_are_si() {
        assert_relative_eq!(parse_as("2.5e-5", Dim::LENGTH).unwrap(), 2.5e-5);
        assert_relative_eq!(parse_as("72e9", Dim::PRESSURE).unwrap(), 72e9);
    }

    #[test]
    fn rejects_garbage() {
        assert!(matches!(
            parse_quantity("kg"),
            Err(UnitError::Syntax { .. })
        ));
        assert!(matches!(
            parse_quantity("3 furlongs"),
            Err(UnitError::UnknownUnit { .. })
        ));
        assert!(parse_quantity("inf m").is_err());
        assert!(parse_quantity("NaN").is_err());
        assert!(parse_quantity("3 m/").is_err());
    }

    #[test]
    fn overflow_after_scaling_is_not_finite() {
        // 1e308 is finite, 1e308 km is not: the check runs after the scale.
        assert!(matches!(
            parse_as("1e308 km", Dim::LENGTH),
            Err(UnitError::NotFinite { .. })
        ));
        assert!(matches!(
            parse_quantity("1e300 Tm^2"),
            Err(UnitError::NotFinite { .. })
        ));
    }

    #[test]
    fn physical_ranges() {
        // At the bounds (inclusive) and just past them, for the ranges the
        // issue names: a length in 1 nm..1 km, a frequency in 1 uHz..1 GHz,
        // a temperature above 0 K.
        assert_eq!(parse_as("1 nm", Dim::LENGTH).unwrap(), 1e-9);
        assert_eq!(parse_as("1 km", Dim::LENGTH).unwrap(), 1e3);
        assert_eq!(parse_as("-1 km", Dim::LENGTH).unwrap(), -1e3);
        assert_eq!(parse_as("0 mm", Dim::LENGTH).unwrap(), 0.0);
        for bad in ["0.9 nm", "1.1 km", "-2 km", "1e300 mm", "1e-300 m"] {
            let e = parse_as(bad, Dim::LENGTH).unwrap_err();
            assert!(matches!(e, UnitError::OutOfRange { .. }), "{bad}: {e}");
            let m = e.to_string();
            assert!(m.contains(bad) && m.contains("1 nm to 1 km"), "{m}");
        }
        assert!(parse_as("1 uHz", Dim::FREQUENCY).is_ok());
        assert!(parse_as("1 GHz", Dim::FREQUENCY).is_ok());
        assert!(parse_as("2 GHz", Dim::FREQUENCY).is_err());
        assert!(parse_as("0.5 uHz", Dim::FREQUENCY).is_err());
        assert!(parse_as("0 K", Dim::TEMPERATURE).is_err());
        assert!(parse_as("-4 K", Dim::TEMPERATURE).is_err());
        assert!(parse_as("20 mK", Dim::TEMPERATURE).is_ok());
        // real values from suspension models stay in range
        for (t, dim) in [
            ("10 um", Dim::LENGTH),
            ("1e-9 N", Dim::FORCE),
            ("1e-300", Dim::PER_KELVIN),
            ("-6e-10 F/m", Dim::CAPACITANCE_PER_LENGTH),
            ("4e-10", Dim::NONE),
            ("1.5 urad", Dim::ANGLE),
            ("1e-7 Pa", Dim::PRESSURE),
            ("1.2e12 Pa", Dim::PRESSURE),
            ("7.5 mg", Dim::MASS),
            ("-30 N/m", Dim::STIFFNESS),
        ] {
            assert!(parse_as(t, dim).is_ok(), "{t}");
        }
        assert!(parse_as("1e-300 kg", Dim::MASS).is_err());
        assert!(parse_as("1e-300 V", Dim::VOLTAGE).is_err());
        // dimensions without a named range are only checked to be finite
        let odd = Dim::LENGTH.pow(4);
        assert!(Range::of(odd).is_none());
        assert_eq!(check_range("1e-40", 1e-40, odd).unwrap(), 1e-40);
    }

    #[test]
    fn bare_numbers_and_integers_are_range_checked_when_deserialised() {
        #[derive(serde::Deserialize, Debug)]
        struct S {
            #[allow(dead_code)]
            mass: Mass,
        }
        for (text, ok) in [
            ("mass = 1e-300", false),
            ("mass = 2000000", false),
            ("mass = 0", true),
            ("mass = 40", true),
            ("mass = \"1e-300 kg\"", false),
            ("mass = \"1e308 Mg\"", false),
        ] {
            let r = toml::from_str::<S>(text);
            assert_eq!(r.is_ok(), ok, "{text}: {r:?}");
            if let Err(e) = r {
                let m = e.to_string();
                assert!(
                    m.contains("mass") && (m.contains("range") || m.contains("finite")),
                    "{m}"
                );
            }
        }
    }

    #[test]
    fn typed_quantity_deserialises_with_field_context() {
        #[derive(serde::Deserialize)]
        struct S {
            #[allow(dead_code)]
            thickness: Length,
        }
        let ok: S = toml::from_str("thickness = \"25 um\"").unwrap();
        assert_relative_eq!(ok.thickness.si, 25e-6);
        let ok: S = toml::from_str("thickness = 2.5e-5").unwrap();
        assert_relative_eq!(ok.thickness.si, 2.5e-5);
        let err = toml::from_str::<S>("thickness = \"4 kg\"")
            .err()
            .unwrap()
            .to_string();
        assert!(err.contains("thickness"), "{err}");
        assert!(err.contains("expected a length, got \"4 kg\""), "{err}");
    }
}
