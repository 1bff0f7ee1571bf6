//! Parameter values and value specs of sweeps.
//!
//! A SPEC is one of
//! - a list: `"1 mm, 2 mm, 5 mm"`, `"fused-silica, niobium"`, `"10, 20"`
//!   (a single value is a list of one);
//! - a linear range `LO:HI:N`: N values from LO to HI inclusive, equally
//!   spaced (`"1 mm:5 mm:9"`);
//! - a log range `log:LO:HI:N`: N values from LO to HI inclusive, equally
//!   spaced in ln (LO and HI positive).
//!
//! Numbers take units (`"25 um"`) and are stored in SI; a plain integer
//! literal (`20`) stays an integer (for counts such as `pieces`); anything
//! that is not a number is text (a material name, `"x"`).

use super::{spec_err, StudyError};
use serde::{Deserialize, Serialize};

/// A parameter value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(untagged)]
pub enum Value {
    /// An integer (written as a TOML integer).
    Integer(i64),
    /// An SI number.
    Number(f64),
    /// Text (a material name, an orientation).
    Text(String),
}

impl Value {
    /// The TOML value written into the model.
    pub fn to_toml(&self) -> toml::Value {
        match self {
            Value::Integer(i) => toml::Value::Integer(*i),
            Value::Number(v) => toml::Value::Float(*v),
            Value::Text(s) => toml::Value::String(s.clone()),
        }
    }

    /// The value as a number (integers too).
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Integer(i) => Some(*i as f64),
            Value::Number(v) => Some(*v),
            Value::Text(_) => None,
        }
    }

    /// Parse one value: an integer literal, a number with an optional unit
    /// (SI), or text.
    pub fn parse(text: &str) -> Value {
        let t = text.trim().trim_matches('"');
        if let Ok(i) = t.parse::<i64>() {
            return Value::Integer(i);
        }
        match crate::units::parse_quantity(t) {
            Ok((v, _)) if t.starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c)) => {
                Value::Number(v)
            }
            _ => Value::Text(t.to_string()),
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Integer(i) => write!(f, "{i}"),
            Value::Number(v) => write!(f, "{v:e}"),
            Value::Text(s) => write!(f, "{s}"),
        }
    }
}

/// How the value lists of several varied parameters combine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum Grid {
    /// Every combination (the first parameter varies slowest, as nested
    /// loops in the order given).
    #[default]
    Product,
    /// The lists side by side (all the same length): point k takes the
    /// k-th value of each.
    Zip,
}

fn number(what: &str, t: &str) -> Result<f64, StudyError> {
    let t = t.trim();
    crate::units::parse_quantity(t)
        .map(|q| q.0)
        .map_err(|e| spec_err(what, format!("{t:?} is not a number: {e}")))
}

/// The values of a SPEC (see the module documentation).
pub fn parse_values(path: &str, spec: &str) -> Result<Vec<Value>, StudyError> {
    let what = format!("--vary {path}={spec}");
    let s = spec.trim();
    if s.is_empty() {
        return Err(spec_err(
            what,
            "no values; give a list (1 mm, 2 mm), LO:HI:N or log:LO:HI:N",
        ));
    }
    if s.contains(':') {
        let parts: Vec<&str> = s.split(':').collect();
        let (log, parts) = match parts.first().map(|p| p.trim()) {
            Some("log") => (true, &parts[1..]),
            Some("lin") => (false, &parts[1..]),
            _ => (false, &parts[..]),
        };
        if parts.len() != 3 {
            return Err(spec_err(
                what,
                "a range is LO:HI:N (linear) or log:LO:HI:N, e.g. 1 mm:5 mm:9",
            ));
        }
        let lo = number(&what, parts[0])?;
        let hi = number(&what, parts[1])?;
        let n: usize = parts[2].trim().parse().map_err(|_| {
            spec_err(
                &what,
                format!("N = {:?} must be a whole number of points", parts[2].trim()),
            )
        })?;
        if !(1..=10_000_000).contains(&n) {
            return Err(spec_err(what, format!("N = {n}: give 1 to 10^7 points")));
        }
        if n == 1 && lo != hi {
            return Err(spec_err(
                what,
                "N = 1 needs LO = HI (or give a single value)",
            ));
        }
        if log && !(lo > 0.0 && hi > 0.0) {
            return Err(spec_err(what, "a log range needs LO and HI positive"));
        }
        let vals = (0..n)
            .map(|k| {
                if k == 0 {
                    lo
                } else if k == n - 1 {
                    hi
                } else {
                    let t = k as f64 / (n - 1) as f64;
                    if log {
                        (lo.ln() + (hi.ln() - lo.ln()) * t).exp()
                    } else {
                        lo + (hi - lo) * t
                    }
                }
            })
            .map(Value::Number)
            .collect();
        return Ok(vals);
    }
    let vals: Vec<Value> = s
        .split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(Value::parse)
        .collect();
    if vals.is_empty() {
        return Err(spec_err(what, "no values in the list"));
    }
    Ok(vals)
}

/// A numeric range `LO:HI` (bounds of an optimisation variable), SI.
pub fn parse_bounds(path: &str, spec: &str) -> Result<(f64, f64), StudyError> {
    let what = format!("--vary {path}={spec}");
    let parts: Vec<&str> = spec.split(':').collect();
    if parts.len() != 2 {
        return Err(spec_err(
            what,
            "give the bounds as LO:HI, e.g. 100 um:600 um",
        ));
    }
    let lo = number(&what, parts[0])?;
    let hi = number(&what, parts[1])?;
    if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
        return Err(spec_err(what, "LO must be below HI"));
    }
    Ok((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_ranges_and_log_ranges() {
        let v = parse_values("a", "1 mm, 2 mm").unwrap();
        assert_eq!(v, vec![Value::Number(1e-3), Value::Number(2e-3)]);
        assert_eq!(parse_values("a", "20").unwrap(), vec![Value::Integer(20)]);
        assert_eq!(
            parse_values("a", "niobium, fused-silica").unwrap(),
            vec![
                Value::Text("niobium".into()),
                Value::Text("fused-silica".into())
            ]
        );
        let v = parse_values("a", "1 mm:5 mm:5").unwrap();
        let f: Vec<f64> = v.iter().map(|x| x.as_f64().unwrap()).collect();
        assert_eq!(f[0], 1e-3);
        assert_eq!(f[4], 5e-3);
        assert!((f[2] - 3e-3).abs() < 1e-18);
        let v = parse_values("a", "log:1:100:3").unwrap();
        assert_eq!(v[0], Value::Number(1.0));
        assert!((v[1].as_f64().unwrap() - 10.0).abs() < 1e-13);
        assert_eq!(v[2], Value::Number(100.0));
        for bad in ["", "1:2", "1:2:x", "log:0:1:3", "1:2:1", "1:2:0", " , "] {
            assert!(parse_values("a", bad).is_err(), "{bad}");
        }
        assert_eq!(parse_bounds("a", "1 mm:2 mm").unwrap(), (1e-3, 2e-3));
        assert!(parse_bounds("a", "2:1").is_err());
    }
}
