//! `gwsus report [MODEL] [--out DIR] [--json]`: the main job.
//!
//! A 6-DOF assembly model (and the embedded AIGO assembly model without
//! MODEL) gets the assembly report of [`super::report_assembly`]. A model
//! file in the chapter-2 `[suspension]` format (`examples/aigo.toml`) gets
//! the chapter-2 report of this module, a mass on N identical elements:
//! element stresses and safety factors, loss angles by mechanism and direction, pendulum, bounce and
//! violin frequencies, dilution factors, and thermal-noise estimates with the
//! coupled y and z noise. Writes to the output folder `loss.csv`,
//! `noise.csv`, `loss.svg/png`, `noise.svg/png`, `summary.md` and
//! `report.json`.
//!
//! The report itself is the library's [`gwsus::report::suspension`]
//! (`compute` builds a [`Report`], whose doc gives the JSON);
//! [`print_table`] and [`write_files`] present it.

use super::{num, warn};
use crate::model::Model;
use crate::output::OutDir;
use crate::plot::LogLogPlot;
use anyhow::{Context, Result};
use gwsus::report::suspension::{loss_row, noise_row};
pub use gwsus::report::suspension::{LossRow, NoiseRow, Report};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `gwsus report`.
#[derive(clap::Args, Debug)]
#[command(
    mut_arg("model", |a| a.help(
        "Model file (TOML): an assembly model (docs/model.md), or a chapter-2 \
         `[suspension]` file. Without it, the embedded AIGO assembly model."
    )),
    mut_arg("set", |a| a.help(
        "Override a model value without editing the file, e.g. \
         `--set element.ribbon.thickness=\"50 um\"` (assembly models; the report \
         uses exact elements unless `model.elements` is set) or \
         `--set suspension.profile.ribbon.thickness=\"50 um\"` (chapter-2 files) \
         (repeatable)."
    )),
    mut_arg("json", |a| a.help("Print machine-readable JSON instead of tables."))
)]
pub struct Args {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub common: crate::args::ModelArgs,
    /// Output folder for tables and plots.
    #[arg(long, value_name = "DIR", default_value = "gwsus-report")]
    pub out: PathBuf,
    /// Report an element stressed above its material's breaking strength
    /// (by default an error in both report formats; above the working
    /// stress is always a warning).
    #[arg(long)]
    pub allow_overstress: bool,
}

use gwsus::freq::log_per_decade;

/// Print the human tables.
pub fn print_table(r: &Report) {
    let s = &r.suspension;
    println!(
        "gwsus report: {} ({})",
        r.model.name,
        crate::output::source_with_sets(&r.model.source, &r.model.set)
    );
    println!(
        "  {} {} elements, each {}, {} mm long, carrying {} kg at {} K",
        s.n_elements,
        s.material,
        super::loss::describe(&s.profile),
        num(s.length_m * 1e3),
        num(s.mass_kg),
        s.temperature_k
    );
    if let Some(kg) = r.test_mass_kg {
        println!("  test-mass cylinder: {} kg", num(kg));
    }
    let l = &r.load;
    println!("\nLoad (thesis sec. 2.3.1)");
    println!("  tension per element   {} N", num(l.tension_n));
    println!("  stress                {} MPa", num(l.stress_pa / 1e6));
    println!(
        "  breaking strength     {} MPa",
        num(l.breaking_strength_pa / 1e6)
    );
    println!(
        "  working stress        {} MPa  ({} of breaking used)",
        num(l.working_stress_pa / 1e6),
        format_args!("{:.1} %", l.fraction_of_breaking * 100.0)
    );
    println!("  safety factor         {}", num(l.safety_factor));
    println!("\nModes (simple model: point mass, massless elements; eq. 2.3 violin)");
    println!("  pendulum (x)          {} Hz", num(r.modes.pendulum_hz));
    println!("  bounce (z)            {} Hz", num(r.modes.bounce_hz));
    println!(
        "  first violin mode     {} Hz",
        num(r.modes.first_violin_hz)
    );
    println!("\nDilution k_el/k_grav (eq. 2.13, tension per element)");
    println!("  x                     {:.4e}", r.dilution.x);
    println!("  y                     {:.4e}", r.dilution.y);
    if let Some(p) = r.dilution.x_eq_2_15_as_printed {
        println!(
            "  x, eq. 2.15 as printed {:.4e}  (total load as tension: sqrt(N) too large)",
            p
        );
    }
    println!("\nLoss angles (x: bending across thickness, y: across width, z: stretch)");
    println!(
        "  {:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "f (Hz)", "x bulk", "x surface", "x thermo", "x total", "x pend", "y total", "z total"
    );
    for row in &r.loss.rows() {
        println!(
            "  {:>8} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e}",
            num(row.frequency_hz),
            row.x.bulk,
            row.x.surface,
            row.x.thermoelastic,
            row.x.total,
            row.x.total * r.dilution.x,
            row.y.total,
            row.z.total
        );
    }
    println!(
        "\nThermal noise along x, m/sqrt(Hz) (eq. 2.1 per direction; coupling c = {} in amplitude)",
        r.coupling.z_to_x
    );
    println!(
        "  {:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "f (Hz)", "x", "x eq.2.18", "c y", "c z", "total", "z alone"
    );
    for n in &r.noise.rows() {
        println!(
            "  {:>8} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e}",
            num(n.frequency_hz),
            n.x,
            n.x_eq_2_18,
            n.y_coupled,
            n.z_coupled,
            n.total,
            n.z
        );
    }
    if !r.files.is_empty() {
        println!("\nwrote {}", r.files.join(", "));
    }
}

/// Write CSV tables, plots and a Markdown summary into the output folder
/// `out` (renamed into place at its commit); returns the final paths.
pub fn write_files(r: &Report, model: &Model, out: &mut OutDir) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    let write =
        |name: &str, text: &str, files: &mut Vec<PathBuf>, out: &mut OutDir| -> Result<()> {
            files.push(out.write(name, text)?);
            Ok(())
        };
    // Loss spectra.
    let freqs = log_per_decade(0.1, 1e4, 20);
    let rows: Vec<LossRow> = freqs.iter().map(|&f| loss_row(model, f)).collect();
    let mut csv = String::from(
        "frequency_hz,x_bulk,x_surface,x_thermoelastic,x_total,x_pendulum,y_total,z_total\n",
    );
    for row in &rows {
        writeln!(
            csv,
            "{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
            row.frequency_hz,
            row.x.bulk,
            row.x.surface,
            row.x.thermoelastic,
            row.x.total,
            row.x.total * r.dilution.x,
            row.y.total,
            row.z.total
        )?;
    }
    write("loss.csv", &csv, &mut files, out)?;
    let pts = |f: &dyn Fn(&LossRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|row| (row.frequency_hz, f(row))).collect()
    };
    files.extend(
        LogLogPlot::new(
            format!("Loss angles: {}", r.model.name),
            "frequency (Hz)",
            "loss angle",
        )
        .series(
            "x total (bending across thickness)",
            pts(&|row| row.x.total),
        )
        .series("x bulk", pts(&|row| row.x.bulk))
        .series("x surface", pts(&|row| row.x.surface))
        .series("x thermoelastic", pts(&|row| row.x.thermoelastic))
        .series(
            "x pendulum (diluted)",
            pts(&|row| row.x.total * r.dilution.x),
        )
        .series("y total (across width)", pts(&|row| row.y.total))
        .series("z total (stretch)", pts(&|row| row.z.total))
        .write_all(out, "loss")?,
    );
    // Noise spectra.
    let nf = log_per_decade(1.0, 1e3, 50);
    let nrows: Vec<NoiseRow> = nf.iter().map(|&f| noise_row(model, f)).collect();
    let mut csv = String::from(
        "frequency_hz,x_m_per_rthz,y_m_per_rthz,z_m_per_rthz,y_coupled_m_per_rthz,z_coupled_m_per_rthz,total_m_per_rthz,x_eq_2_18_m_per_rthz\n",
    );
    for n in &nrows {
        writeln!(
            csv,
            "{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
            n.frequency_hz, n.x, n.y, n.z, n.y_coupled, n.z_coupled, n.total, n.x_eq_2_18
        )?;
    }
    write("noise.csv", &csv, &mut files, out)?;
    let npts = |f: &dyn Fn(&NoiseRow) -> f64| -> Vec<(f64, f64)> {
        nrows.iter().map(|n| (n.frequency_hz, f(n))).collect()
    };
    let c = r.coupling.z_to_x;
    files.extend(
        LogLogPlot::new(
            format!("Suspension thermal noise along x: {}", r.model.name),
            "frequency (Hz)",
            "displacement (m/sqrt(Hz))",
        )
        .total("total", npts(&|n| n.total))
        .series("x (pendulum)", npts(&|n| n.x))
        .series(format!("{c} of y"), npts(&|n| n.y_coupled))
        .series(format!("{c} of z (bounce)"), npts(&|n| n.z_coupled))
        .write_all(out, "noise")?,
    );
    // Summary.
    let mut md = String::new();
    writeln!(md, "# gwsus report: {}\n", r.model.name)?;
    writeln!(
        md,
        "Model: {} ({}).\n",
        r.model.description,
        crate::output::source_with_sets(&r.model.source, &r.model.set)
    )?;
    let s = &r.suspension;
    writeln!(
        md,
        "{} {} elements, each {}, {} mm long, carrying {} kg at {} K. Frame: x along the beam, y transverse, z vertical.\n",
        s.n_elements,
        s.material,
        super::loss::describe(&s.profile),
        num(s.length_m * 1e3),
        num(s.mass_kg),
        s.temperature_k
    )?;
    writeln!(md, "| quantity | value |\n| --- | --- |")?;
    let l = &r.load;
    for (k, v) in [
        ("tension per element", format!("{} N", num(l.tension_n))),
        ("stress", format!("{} MPa", num(l.stress_pa / 1e6))),
        (
            "breaking strength",
            format!("{} MPa", num(l.breaking_strength_pa / 1e6)),
        ),
        (
            "working stress",
            format!("{} MPa", num(l.working_stress_pa / 1e6)),
        ),
        ("safety factor", num(l.safety_factor)),
        ("pendulum mode", format!("{} Hz", num(r.modes.pendulum_hz))),
        ("bounce mode", format!("{} Hz", num(r.modes.bounce_hz))),
        (
            "first violin mode",
            format!("{} Hz", num(r.modes.first_violin_hz)),
        ),
        ("dilution x (eq. 2.13)", format!("{:.4e}", r.dilution.x)),
        ("dilution y", format!("{:.4e}", r.dilution.y)),
    ] {
        writeln!(md, "| {k} | {v} |")?;
    }
    writeln!(
        md,
        "\n## Thermal noise along x (m/sqrt(Hz), coupling {c} in amplitude)\n"
    )?;
    writeln!(
        md,
        "| f (Hz) | x | x (eq. 2.18) | c y | c z | total |\n| --- | --- | --- | --- | --- | --- |"
    )?;
    for n in &r.noise.rows() {
        writeln!(
            md,
            "| {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {:.3e} |",
            num(n.frequency_hz),
            n.x,
            n.x_eq_2_18,
            n.y_coupled,
            n.z_coupled,
            n.total
        )?;
    }
    writeln!(
        md,
        "\nPlots: `loss.svg`, `noise.svg` (and PNG). Data: `loss.csv`, `noise.csv`. The simple model has no violin modes; see docs/report.md."
    )?;
    write("summary.md", &md, &mut files, out)?;
    Ok(files)
}

/// Whether model text is in the chapter-2 `[suspension]` format (else an
/// assembly model, docs/model.md). Text that is not valid TOML counts as
/// chapter-2 if it mentions a `[suspension` table, so its parse error comes
/// from the chapter-2 reader.
pub fn is_chapter2(text: &str) -> bool {
    match text.parse::<toml::Table>() {
        Ok(t) => t.contains_key("suspension"),
        Err(_) => text
            .lines()
            .any(|l| l.trim_start().starts_with("[suspension")),
    }
}

/// The command for a model file that `report` does not read: a 1-D chain
/// (`[chain]`), an element problem (an `[element]` table, not the
/// assembly's `[[element]]` list) or a loop file (`[plant]`); `None` for an
/// assembly or chapter-2 file (whose own errors then name the field).
fn other_kind(text: &str) -> Option<(&'static str, &'static str)> {
    let t = text.parse::<toml::Table>().ok()?;
    if t.contains_key("chain") {
        Some(("a 1-D isolation chain", "gwsus chain FILE"))
    } else if t.get("element").is_some_and(|e| e.is_table()) && !t.contains_key("body") {
        Some((
            "an element problem",
            "gwsus modes FILE or gwsus violin-noise FILE",
        ))
    } else if t.contains_key("plant") {
        Some(("a control-loop file", "gwsus loop FILE"))
    } else {
        None
    }
}

/// Run `gwsus report`: the assembly report (the embedded AIGO assembly
/// model without MODEL), or the chapter-2 report for a `[suspension]` file.
pub fn run(args: Args) -> Result<()> {
    let overstress = if args.allow_overstress {
        gwsus::report::Overstress::Allow
    } else {
        gwsus::report::Overstress::Refuse
    };
    let text = match &args.common.model {
        Some(p) => std::fs::read_to_string(p)
            .with_context(|| format!("cannot read model file {}", p.display()))?,
        None => super::report_assembly::embedded().to_string(),
    };
    if let (Some(p), Some((what, cmd))) = (&args.common.model, other_kind(&text)) {
        anyhow::bail!(
            "{} is {what}, not a model `gwsus report` reads (an assembly model or a \
             `[suspension]` file): use {cmd}",
            p.display()
        );
    }
    if !is_chapter2(&text) {
        let source = match &args.common.model {
            Some(p) => p.display().to_string(),
            None => "embedded AIGO model".to_string(),
        };
        return super::report_assembly::run(
            &text,
            &source,
            &args.common.set,
            &args.out,
            args.common.json,
            overstress,
        );
    }
    let model = match &args.common.model {
        Some(p) => crate::model::from_path(p, &args.common.set)?,
        None => crate::model::embedded(&args.common.set)?,
    };
    for w in &model.warnings {
        warn(w);
    }
    let mut report = gwsus::report::suspension::compute_with(&model, overstress)
        .map_err(|e| match e {
            e @ gwsus::noise::NoiseError::AboveBreakingStrength { .. } => {
                anyhow::anyhow!("{e}; give --allow-overstress to report it anyway")
            }
            e => e.into(),
        })
        .with_context(|| format!("model {}: suspension", model.source))?;
    if report.load.safety_factor < 1.0 {
        warn(&format!(
            "stress {} MPa is above the breaking strength {} MPa of {}: the element would break (reported with --allow-overstress)",
            num(report.load.stress_pa / 1e6),
            num(report.load.breaking_strength_pa / 1e6),
            report.suspension.material
        ));
    } else if report.load.above_working_stress {
        warn(&format!(
            "stress {} MPa is above the working stress of {} ({} MPa; thesis sec. 2.3.1)",
            num(report.load.stress_pa / 1e6),
            report.suspension.material,
            num(report.load.working_stress_pa / 1e6)
        ));
    }
    let mut out = OutDir::create(&args.out, "report")?;
    let files = write_files(&report, &model, &mut out)?;
    let json_path = out.final_path("report.json");
    report.files = files
        .iter()
        .chain(std::iter::once(&json_path))
        .map(|p| p.display().to_string())
        .collect();
    let json = crate::output::json_pretty(&report)?;
    out.write("report.json", &json)?;
    out.commit()?;
    if args.common.json {
        println!("{json}");
    } else {
        print_table(&report);
    }
    Ok(())
}
