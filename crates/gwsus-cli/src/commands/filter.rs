//! `gwsus filter 'zpk(...)' --freq SPEC`: evaluate and convert a filter.

use crate::output::NumberOrInf;
use anyhow::{Context, Result};
use gwsus::control::foton::{self, Plane};

/// Arguments of `gwsus filter`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The filter as a Foton string, e.g. 'zpk([1],[10;10],10,"n")'
    /// (planes "s": rad/s s-plane roots; "f": Hz; "n": Hz, unit-DC factors).
    pub zpk: String,
    /// Frequencies (docs/conventions.md): FLO:NPOINTS:FHI (log-spaced, e.g.
    /// 5:3000:6000), FLO:FHI, a comma list (1,10,100), or one value.
    #[arg(long, default_value = "0.01:41:1000")]
    pub freq: String,
    /// Print machine-readable JSON instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// Parse a frequency specification (Hz): the one `--freq` syntax of
/// [`gwsus::freq`].
pub fn parse_freq_spec(spec: &str) -> Result<Vec<f64>> {
    gwsus::freq::parse_freq_spec(spec).context("--freq")
}

/// `filter --json`'s `response`: the spectrum as column arrays, one entry
/// per frequency (the keys of `tf --json`).
#[derive(serde::Serialize, schemars::JsonSchema)]
pub struct FilterResponse {
    frequency_hz: Vec<f64>,
    im: Vec<f64>,
    magnitude: Vec<f64>,
    /// 20 log10 |H|; `"-inf"` at an exact zero on the axis
    /// (docs/reliability.md).
    magnitude_db: Vec<NumberOrInf>,
    phase_deg: Vec<f64>,
    re: Vec<f64>,
}

/// The filter in Foton's three planes.
#[derive(serde::Serialize, schemars::JsonSchema)]
pub struct FotonStrings {
    /// Hz roots.
    f: String,
    /// Hz roots, unit-DC factors.
    n: String,
    /// rad/s s-plane roots.
    s: String,
}

/// The document `filter --json` prints (keys in alphabetical order, as the
/// map it replaced kept them).
#[derive(serde::Serialize, schemars::JsonSchema)]
pub struct FilterOut {
    dc_gain: NumberOrInf,
    foton: FotonStrings,
    gain: f64,
    poles_rad_s: Vec<[f64; 2]>,
    response: FilterResponse,
    zeros_rad_s: Vec<[f64; 2]>,
}

/// Run `gwsus filter`.
pub fn run(args: Args) -> Result<()> {
    let z = foton::parse(&args.zpk)?;
    let f = parse_freq_spec(&args.freq)?;
    let h = z.response_hz(&f);
    if args.json {
        let rows = FilterResponse {
            frequency_hz: f.clone(),
            im: h.iter().map(|v| v.im).collect(),
            magnitude: h.iter().map(|v| v.norm()).collect(),
            magnitude_db: h
                .iter()
                .map(|v| NumberOrInf(20.0 * v.norm().log10()))
                .collect(),
            phase_deg: h.iter().map(|v| v.arg().to_degrees()).collect(),
            re: h.iter().map(|v| v.re).collect(),
        };
        let roots = |r: &[gwsus::control::C64]| r.iter().map(|r| [r.re, r.im]).collect::<Vec<_>>();
        let out = FilterOut {
            dc_gain: NumberOrInf(z.dc_gain()),
            foton: FotonStrings {
                f: foton::format(&z, Plane::F),
                n: foton::format(&z, Plane::N),
                s: foton::format(&z, Plane::S),
            },
            gain: z.gain,
            poles_rad_s: roots(&z.poles),
            response: rows,
            zeros_rad_s: roots(&z.zeros),
        };
        println!("{}", crate::output::json_pretty_sorted(&out)?);
        return Ok(());
    }
    println!("zeros (rad/s):  {}", fmt_roots(&z.zeros));
    println!("poles (rad/s):  {}", fmt_roots(&z.poles));
    println!("leading gain:   {:e}", z.gain);
    println!("DC gain:        {}", dc_gain_text(&z));
    for p in [Plane::S, Plane::F, Plane::N] {
        println!("foton \"{}\":     {}", p.letter(), foton::format(&z, p));
    }
    println!();
    println!(
        "{:>14} {:>14} {:>12} {:>11}",
        "frequency_hz", "mag", "mag_db", "phase_deg"
    );
    for (fi, v) in f.iter().zip(&h) {
        println!(
            "{:>14.6e} {:>14.6e} {:>12.4} {:>11.4}",
            fi,
            v.norm(),
            20.0 * v.norm().log10(),
            v.arg().to_degrees()
        );
    }
    Ok(())
}

/// The DC gain for the table: a number, or "inf (pole at the origin)".
fn dc_gain_text(z: &gwsus::control::Zpk) -> String {
    let g = z.dc_gain();
    if g.is_finite() {
        format!("{g:e}")
    } else {
        format!("{g} (pole at the origin)")
    }
}

fn fmt_roots(r: &[gwsus::control::C64]) -> String {
    if r.is_empty() {
        return "none".into();
    }
    r.iter()
        .map(|c| {
            if c.im == 0.0 {
                format!("{:.6e}", c.re)
            } else {
                format!("{:.6e}{:+.6e}i", c.re, c.im)
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn freq_specs() {
        let f = parse_freq_spec("5:3000:6000").unwrap();
        assert_eq!(f.len(), 3000);
        assert!((f[0] - 5.0).abs() < 1e-12 && (f[2999] - 6000.0).abs() < 1e-9);
        assert_eq!(parse_freq_spec("1,10,100").unwrap(), vec![1.0, 10.0, 100.0]);
        assert_eq!(parse_freq_spec("3").unwrap(), vec![3.0]);
        assert_eq!(
            parse_freq_spec("1:2").unwrap().len(),
            gwsus::freq::DEFAULT_POINTS
        );
        for bad in [
            "", "a:3:4", "1:x:3", "-1,2", "5:1:6", "6:10:5", "1e300", "1:3:2e9",
        ] {
            assert!(parse_freq_spec(bad).is_err(), "{bad}");
        }
    }
}
