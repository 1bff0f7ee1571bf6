//! Frequency grids: the one `--freq` syntax of every command
//! (docs/conventions.md) and the one log-spaced grid.
//!
//! A spec is one of
//! - a value: `10`, `"1 kHz"` (bare numbers are Hz);
//! - a comma list: `10,100,1000` or `"10 Hz, 1 kHz"`, in the order given;
//! - `FLO:FHI`: [`DEFAULT_POINTS`] log-spaced frequencies from FLO to FHI;
//! - `FLO:NPOINTS:FHI`: pygwinc's form, NPOINTS log-spaced frequencies from
//!   FLO to FHI inclusive (`5:3000:6000`).
//!
//! Frequencies are positive and finite; a range has FHI above FLO and at
//! least 2 points, at most [`MAX_POINTS`].

use crate::units::{parse_as, Dim};

/// Points of a `FLO:FHI` range.
pub const DEFAULT_POINTS: usize = 1000;

/// The most points a spec may ask for (a grid is allocated before any
/// physics runs; 10^6 points of a 6-DOF model is minutes of work already).
pub const MAX_POINTS: usize = 1_000_000;

/// A frequency spec that cannot be read; the message says what is valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{spec:?}: {reason}; give a value (10), a list (10,100,1000), FLO:FHI or FLO:NPOINTS:FHI (5:3000:6000, log-spaced), in Hz or with units")]
pub struct FreqSpecError {
    /// The spec as given.
    pub spec: String,
    /// What is wrong.
    pub reason: String,
}

fn bad(spec: &str, reason: impl Into<String>) -> FreqSpecError {
    FreqSpecError {
        spec: spec.to_string(),
        reason: reason.into(),
    }
}

fn frequency(spec: &str, text: &str) -> Result<f64, FreqSpecError> {
    let v = parse_as(text.trim(), Dim::FREQUENCY).map_err(|e| bad(spec, e.to_string()))?;
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(bad(
            spec,
            format!("{:?} is not a positive finite frequency", text.trim()),
        ))
    }
}

/// The frequencies (Hz) of a spec, see the module documentation.
pub fn parse_freq_spec(spec: &str) -> Result<Vec<f64>, FreqSpecError> {
    let parts: Vec<&str> = spec.split(':').collect();
    match parts.as_slice() {
        [one] => {
            let items: Vec<&str> = one
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .collect();
            if items.is_empty() {
                return Err(bad(spec, "empty: no frequency given"));
            }
            if items.len() > MAX_POINTS {
                return Err(bad(spec, format!("more than {MAX_POINTS} frequencies")));
            }
            items.iter().map(|s| frequency(spec, s)).collect()
        }
        [lo, hi] => log_grid(frequency(spec, lo)?, frequency(spec, hi)?, DEFAULT_POINTS)
            .map_err(|e| bad(spec, e.reason)),
        [lo, n, hi] => {
            let n: usize = n.trim().parse().map_err(|_| {
                bad(
                    spec,
                    format!("NPOINTS {:?} is not a whole number", n.trim()),
                )
            })?;
            let (lo, hi) = (frequency(spec, lo)?, frequency(spec, hi)?);
            if n == 1 && lo == hi {
                // `100:1:100`, one frequency in range form (pygwinc accepts it)
                return Ok(vec![lo]);
            }
            log_grid(lo, hi, n).map_err(|e| bad(spec, e.reason))
        }
        _ => Err(bad(spec, "too many `:`")),
    }
}

/// `n` log-spaced frequencies from `lo_hz` to `hi_hz` inclusive (the ends
/// exact): `exp(ln lo + (ln hi - ln lo) k / (n - 1))`. Needs
/// `0 < lo < hi` finite and `2 <= n <= MAX_POINTS`.
pub fn log_grid(lo_hz: f64, hi_hz: f64, n: usize) -> Result<Vec<f64>, FreqSpecError> {
    let spec = format!("{lo_hz}:{n}:{hi_hz}");
    if !(lo_hz > 0.0 && lo_hz.is_finite()) {
        return Err(bad(&spec, "FLO must be a positive finite frequency"));
    }
    if !(hi_hz > lo_hz && hi_hz.is_finite()) {
        return Err(bad(&spec, "FHI must be finite and above FLO"));
    }
    if n < 2 {
        return Err(bad(&spec, "a range needs at least 2 points"));
    }
    if n > MAX_POINTS {
        return Err(bad(
            &spec,
            format!("{n} points is over the limit of {MAX_POINTS}"),
        ));
    }
    Ok(log_space(lo_hz, hi_hz, n))
}

/// The grid of [`log_grid`] without its checks, for callers that have
/// made them (`n == 1` gives `[lo_hz]`). Every log-spaced grid in gwsus is
/// this one.
pub fn log_space(lo_hz: f64, hi_hz: f64, n: usize) -> Vec<f64> {
    if n <= 1 {
        return vec![lo_hz; n];
    }
    let (a, b) = (lo_hz.ln(), hi_hz.ln());
    let mut v: Vec<f64> = (0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
        .collect();
    // the ends as given, not as exp(ln(.)) rounds them
    v[0] = lo_hz;
    v[n - 1] = hi_hz;
    v
}

/// Log-spaced values `x0 10^(k / per_decade)`, k = 0, 1, ..., round(
/// per_decade log10(x1 / x0)): a fixed number of points per decade from
/// `x0` (the plots' grids; `x1` is reached when the span is a whole number
/// of steps). Empty unless `0 < x0 <= x1` are finite and `per_decade > 0`.
pub fn log_per_decade(x0: f64, x1: f64, per_decade: usize) -> Vec<f64> {
    if !(x0 > 0.0 && x1 >= x0 && x1.is_finite()) || per_decade == 0 {
        return Vec::new();
    }
    let n = ((x1 / x0).log10() * per_decade as f64).round() as usize;
    (0..=n)
        .map(|i| x0 * 10f64.powf(i as f64 / per_decade as f64))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn per_decade_grid_has_its_decades_exactly() {
        let g = log_per_decade(0.1, 1e4, 20);
        assert_eq!(g.len(), 5 * 20 + 1);
        for (k, v) in g.iter().enumerate().step_by(20) {
            let want = 0.1 * 10f64.powi(k as i32 / 20);
            assert!((v / want - 1.0).abs() < 1e-15, "{v} vs {want}");
        }
        // ratio between neighbours is 10^(1/20)
        assert!(g
            .windows(2)
            .all(|w| (w[1] / w[0] / 10f64.powf(0.05) - 1.0).abs() < 1e-13));
        assert!(log_per_decade(1.0, 0.5, 10).is_empty());
        assert!(log_per_decade(-1.0, 10.0, 10).is_empty());
        assert!(log_per_decade(1.0, 10.0, 0).is_empty());
    }

    #[test]
    fn every_form_reads() {
        assert_eq!(parse_freq_spec("3").unwrap(), vec![3.0]);
        assert_eq!(parse_freq_spec("100:1:100").unwrap(), vec![100.0]);
        assert_eq!(parse_freq_spec("1 kHz").unwrap(), vec![1000.0]);
        assert_eq!(
            parse_freq_spec("10, 100,1 kHz").unwrap(),
            vec![10.0, 100.0, 1000.0]
        );
        let g = parse_freq_spec("5:3000:6000").unwrap();
        assert_eq!(g.len(), 3000);
        assert_eq!((g[0], g[2999]), (5.0, 6000.0));
        // log spacing: every ratio is (6000/5)^(1/2999)
        let r = (6000.0_f64 / 5.0).powf(1.0 / 2999.0);
        assert!(g.windows(2).all(|w| (w[1] / w[0] / r - 1.0).abs() < 1e-12));
        let d = parse_freq_spec("1:1 kHz").unwrap();
        assert_eq!(d.len(), DEFAULT_POINTS);
        assert_eq!((d[0], d[DEFAULT_POINTS - 1]), (1.0, 1000.0));
    }

    #[test]
    fn bad_specs_say_what_is_valid() {
        for s in [
            "", " , ", "0", "-1", "nan", "inf", "10 kg", "1:0", "5:1", "5:1:3000", "5:x:10",
            "1:2:3:4", "1:1e9:10", "1e400",
        ] {
            let e = parse_freq_spec(s).unwrap_err().to_string();
            assert!(e.contains("FLO:NPOINTS:FHI"), "{s}: {e}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Any range spec is the grid that `log_grid` gives: FLO and FHI
        /// exact, n points, increasing, constant ratio.
        #[test]
        fn a_range_is_its_log_grid(lo in 1e-5..1e3_f64, decades in 0.1..6.0_f64, n in 2usize..400) {
            let hi = lo * 10f64.powf(decades);
            let g = parse_freq_spec(&format!("{lo}:{n}:{hi}")).unwrap();
            prop_assert_eq!(g.len(), n);
            prop_assert_eq!(g[0], lo);
            prop_assert_eq!(g[n - 1], hi);
            let r = (hi / lo).powf(1.0 / (n - 1) as f64);
            for w in g.windows(2) {
                prop_assert!(w[1] > w[0]);
                prop_assert!((w[1] / w[0] / r - 1.0).abs() < 1e-9);
            }
        }
    }
}
