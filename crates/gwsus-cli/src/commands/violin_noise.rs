//! `gwsus violin-noise FILE --freq ...`: thermal displacement noise at an end
//! of an element problem, exact (fluctuation-dissipation from the end
//! compliance) and as the modal sum of thesis eq. 3.9.

use super::element_plot::{spectrum_svg, Curve};
use super::modes::{load, parse_freq};
use anyhow::{Context, Result};
use gwsus::element::noise::End;
use gwsus::modes::{Axis, ModeOptions};
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `gwsus violin-noise`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Element-problem file (TOML).
    pub file: PathBuf,
    /// Frequencies (docs/conventions.md): a value, a comma list
    /// ("100, 1 kHz"), FLO:FHI or gwinc's FLO:NPOINTS:FHI ("10:2000:5000",
    /// log-spaced).
    #[arg(long)]
    pub freq: String,
    /// Which end.
    #[arg(long, value_enum, default_value = "bottom")]
    pub end: EndArg,
    /// Direction of the displacement.
    #[arg(long, value_enum, default_value = "x")]
    pub direction: DirArg,
    /// Modes up to this frequency enter the modal sum (default: 4 x the
    /// highest frequency asked, at least 5 kHz).
    #[arg(long, visible_alias = "fmax", value_name = "F")]
    pub fmax_modes: Option<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write an SVG plot of both spectra.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Override a value of the file: `--set element.section.1.ribbon.thickness="50 um"`
    /// (repeatable; see docs/model.md).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
}

/// End on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum EndArg {
    /// top end
    Top,
    /// bottom end
    Bottom,
}

/// Direction on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum DirArg {
    /// x (along the beam)
    X,
    /// y (transverse)
    Y,
    /// z (vertical)
    Z,
}

#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct Point {
    frequency_hz: f64,
    /// exact PSD, m^2/Hz
    exact_m2_per_hz: f64,
    /// modal (eq. 3.9) PSD, m^2/Hz
    modal_m2_per_hz: f64,
}

#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct Out {
    end: &'static str,
    direction: &'static str,
    temperature_k: f64,
    points: Vec<Point>,
}

fn freqs(s: &str) -> Result<Vec<f64>> {
    let v = gwsus::freq::parse_freq_spec(s).context("--freq")?;
    // Before the one --freq convention, this command read START:STOP:POINTS.
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() == 3 && parts[2].trim().parse::<usize>().is_ok() {
        super::warn(&format!(
            "--freq {s}: read as FLO:NPOINTS:FHI ({} points from {} to {} Hz), the convention of \
             every command (docs/conventions.md); before version 0.2 violin-noise read \
             START:STOP:POINTS",
            v.len(),
            v[0],
            v[v.len() - 1]
        ));
    }
    Ok(v)
}

/// Run `gwsus violin-noise`.
pub fn run(a: Args) -> Result<()> {
    let p = load(&a.file, &a.set)?;
    let f = freqs(&a.freq)?;
    let (end, end_s) = match a.end {
        EndArg::Top => (End::Top, "top"),
        EndArg::Bottom => (End::Bottom, "bottom"),
    };
    let (dir, dir_s) = match a.direction {
        DirArg::X => (Axis::X, "x"),
        DirArg::Y => (Axis::Y, "y"),
        DirArg::Z => (Axis::Z, "z"),
    };
    let fmax = match &a.fmax_modes {
        Some(s) => parse_freq("--fmax", s)?,
        None => (4.0 * f.iter().cloned().fold(0.0, f64::max)).max(5000.0),
    };
    let modes = p
        .modes(&ModeOptions {
            f_max_hz: fmax,
            ..Default::default()
        })
        .with_context(|| match &a.fmax_modes {
            Some(s) => format!("--fmax-modes {s}"),
            None => format!("--fmax-modes (default {fmax} Hz: 4 x the highest frequency asked)"),
        })?;
    let exact = p.thermal_noise_exact(end, dir, &f)?;
    let modal = p.thermal_noise_modal(&modes, end, dir, &f);
    let out = Out {
        end: end_s,
        direction: dir_s,
        temperature_k: p.temperature_k(),
        points: f
            .iter()
            .zip(&exact)
            .zip(&modal)
            .map(|((&frequency_hz, &e), &m)| Point {
                frequency_hz,
                exact_m2_per_hz: e,
                modal_m2_per_hz: m,
            })
            .collect(),
    };
    // no exit 0 with a NaN or an infinity, tables included (docs/reliability.md)
    crate::output::check_finite(&out)?;
    if a.json {
        println!("{}", crate::output::json_pretty(&out)?);
    } else {
        println!(
            "{}: thermal noise at the {end_s} end in {dir_s}, T = {} K (amplitude spectral densities)",
            p.element.name,
            out.temperature_k
        );
        println!(
            "{:>12} {:>16} {:>16}",
            "freq (Hz)", "exact (m/rtHz)", "eq. 3.9 (m/rtHz)"
        );
        for pt in &out.points {
            println!(
                "{:>12.4} {:>16.4e} {:>16.4e}",
                pt.frequency_hz,
                pt.exact_m2_per_hz.sqrt(),
                pt.modal_m2_per_hz.sqrt()
            );
        }
    }
    if let Some(path) = &a.plot {
        let c = |label: &str, v: &[f64]| Curve {
            label: label.into(),
            points: f.iter().zip(v).map(|(x, y)| (*x, y.sqrt())).collect(),
        };
        spectrum_svg(
            path,
            &format!("{}: thermal noise, {end_s} end, {dir_s}", p.element.name),
            "displacement (m/sqrt(Hz))",
            &[c("exact (FDT)", &exact), c("modal sum, eq. 3.9", &modal)],
        )?;
    }
    Ok(())
}
