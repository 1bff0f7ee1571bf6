//! `gwsus violin-noise FILE --freq ...`: thermal displacement noise at an end
//! of an element problem, exact (fluctuation-dissipation from the end
//! compliance) and as the modal sum of thesis eq. 3.9.

use super::element_plot::{spectrum_plot, Curve};
use super::modes::{load, parse_freq};
use crate::plot::Figure;
use anyhow::{Context, Result};
use gwsus::element::noise::End;
use gwsus::modes::{Axis, ModeOptions};
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `gwsus violin-noise`.
#[derive(clap::Args, Debug)]
#[command(mut_arg("file", |a| a.help("Element-problem file (TOML).")), mut_arg("set", |a| a.help(r#"Override a value of the file: `--set element.section.1.ribbon.thickness="50 um"` (repeatable; see docs/model.md)."#)), mut_arg("json", |a| a.help("Print JSON.")))]
pub struct Args {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub model: crate::args::ModelFileArgs,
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
    /// (`--fmax-modes` is the older spelling.)
    #[arg(long = "fmax", alias = "fmax-modes", value_name = "F")]
    pub fmax_modes: Option<String>,
    /// Write the plot of both spectra as violin_noise.svg and
    /// violin_noise.png into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Older spelling: write the plot as one file, PNG when it is named
    /// .png, else SVG (prefer `--out DIR`).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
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

/// `violin-noise --json`: the PSDs as column arrays, one entry per
/// frequency (docs/conventions.md).
#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct Out {
    end: &'static str,
    direction: &'static str,
    temperature_k: f64,
    frequency_hz: Vec<f64>,
    /// exact PSD (fluctuation-dissipation on the end compliance), m^2/Hz
    exact_m2_per_hz: Vec<f64>,
    /// modal (eq. 3.9) PSD, m^2/Hz
    modal_m2_per_hz: Vec<f64>,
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
    let p = load(&a.model.file, &a.model.set)?;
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
        frequency_hz: f.clone(),
        exact_m2_per_hz: exact.clone(),
        modal_m2_per_hz: modal.clone(),
    };
    // no exit 0 with a NaN or an infinity, tables included (docs/reliability.md)
    crate::output::check_finite(&out)?;
    if a.model.json {
        let doc = crate::output::WithModel {
            model: (a.model).model_ref(gwsus::model::ModelKind::Element, Some(&p.element.name)),
            doc: &out,
        };
        println!("{}", crate::output::json_pretty(&doc)?);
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
        for ((f, e), m) in f.iter().zip(&exact).zip(&modal) {
            println!("{:>12.4} {:>16.4e} {:>16.4e}", f, e.sqrt(), m.sqrt());
        }
    }
    if a.plot.is_some() || a.out.is_some() {
        let c = |label: &str, v: &[f64]| Curve {
            label: label.into(),
            points: f.iter().zip(v).map(|(x, y)| (*x, y.sqrt())).collect(),
        };
        let plot = spectrum_plot(
            &format!("{}: thermal noise, {end_s} end, {dir_s}", p.element.name),
            "displacement (m/sqrt(Hz))",
            vec![c("exact (FDT)", &exact), c("modal sum, eq. 3.9", &modal)],
        );
        if let Some(path) = &a.plot {
            // the older spelling wrote SVG under any name but .png
            let png = crate::plot::style::plot_format(path).ok()
                == Some(crate::plot::style::PlotFormat::Png);
            crate::output::OutDir::write_file_with(path, |tmp| {
                if png {
                    plot.write_png(tmp)
                } else {
                    plot.write_svg(tmp)
                }
            })?;
        }
        if let Some(dir) = &a.out {
            let mut out = crate::output::OutDir::create(dir, "violin-noise")?;
            plot.write_all(&mut out, "violin_noise")?;
            out.commit()?;
            if !a.model.json {
                println!("plots written to {}", dir.display());
            }
        }
    }
    Ok(())
}
