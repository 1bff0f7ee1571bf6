//! `gwsus field FILE [--json] [--plot DIR]`: capacitance and force of a
//! comb or ring electrode layout from the P2 field solver (thesis app. A).
//!
//! JSON schema (stable): `name`, `capacitance_f`, `force_n`,
//! `force_maxwell_n`, `voltage_v`, `dofs`, `elements`, `converged`,
//! `estimated_rel_error`, `rel_error_bound`, `tolerance`, `capacitance_refined_f`,
//! `capacitance_definition`, and when asked for in the file `box_study`
//! (`[{size, capacitance_f}]`), `distance_sweep`
//! (`[{distance_m, capacitance_f, force_n, dcdx_f_per_m}]`), `width_sweep`
//! (`[{width_m, count, distance_m, force_n, capacitance_f}]`).

use anyhow::{Context, Result};
use gwsus::model::field::{FieldFile, CAPACITANCE_DEFINITION as DEFINITION};
use std::path::{Path, PathBuf};

/// Arguments of `gwsus field`.
#[derive(clap::Args, Debug)]
#[command(mut_arg("file", |a| a.help("Field problem file (TOML), e.g. examples/electrostatic/thesis_comb.toml.")), mut_arg("set", |a| a.help("Override a value of the file: `--set PATH=VALUE` (repeatable; see docs/model.md).")), mut_arg("json", |a| a.help("Print machine-readable JSON instead of a table.")))]
pub struct Args {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub model: crate::args::ModelFileArgs,
    /// Write the plots (potential map with its colour bar and outlines,
    /// studies), each as SVG and PNG, into this folder (`--plot DIR` is
    /// the older spelling).
    #[arg(long = "out", visible_alias = "plot", value_name = "DIR")]
    pub plot: Option<PathBuf>,
}

/// Read and parse a field file, with `--set` overrides and the file name in
/// errors.
pub fn read(path: &Path, sets: &[String]) -> Result<FieldFile> {
    let text = super::read_with_sets::<FieldFile>(path, sets)?;
    FieldFile::parse(&text).with_context(|| format!("in {}", path.display()))
}

/// A progress bar over the solves of a field job (stderr, TTY only), drawn
/// only once the job has run for a second: the quick jobs print nothing.
pub struct SlowBar {
    bar: indicatif::ProgressBar,
    start: std::time::Instant,
    shown: std::sync::atomic::AtomicBool,
}

impl SlowBar {
    /// A hidden bar over `total` solves, labelled `what`.
    pub fn new(what: &str, total: usize) -> Self {
        let bar = indicatif::ProgressBar::with_draw_target(
            Some(total as u64),
            indicatif::ProgressDrawTarget::hidden(),
        );
        bar.set_style(
            indicatif::ProgressStyle::with_template(&format!(
                "{what} {{bar:40}} {{pos}}/{{len}} solves, eta {{eta}}"
            ))
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        SlowBar {
            bar,
            start: std::time::Instant::now(),
            shown: std::sync::atomic::AtomicBool::new(false),
        }
    }

    /// `n` more solves done.
    pub fn add(&self, n: usize) {
        use std::sync::atomic::Ordering;
        if self.start.elapsed().as_secs_f64() > 1.0 && !self.shown.swap(true, Ordering::Relaxed) {
            // stderr draws nothing when it is not a terminal.
            self.bar
                .set_draw_target(indicatif::ProgressDrawTarget::stderr());
        }
        self.bar.inc(n as u64);
    }

    /// Clear the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// Run `gwsus field`.
pub fn run(args: Args) -> Result<()> {
    let file = read(&args.model.file, &args.model.set)?;
    let ctx = || format!("in {}", args.model.file.display());
    // `evaluate` checks the whole file (every mesh size, issue 15 item 2)
    // before its first solve.
    let problem = file.problem();
    let bar = SlowBar::new("field", file.solve_count());
    let run = file
        .evaluate(&args.model.file.display().to_string(), &|n| bar.add(n))
        .with_context(ctx)?;
    bar.finish();
    let (report, res) = (run.report, run.base);
    let (err, bound, tol) = (
        report.estimated_rel_error,
        report.rel_error_bound,
        report.tolerance,
    );
    if let Some(dir) = &args.plot {
        let mut out = crate::output::OutDir::create(dir, "field")?;
        let mut plots = crate::plot::PlotBatch::default();
        plots.queue(
            super::esd_plot::potential_map(&res.solution, &problem)?,
            &mut out,
            "potential",
        )?;
        if let Some(b) = &report.box_study {
            let pts: Vec<(f64, f64)> = b.iter().map(|p| (p.size, p.capacitance_f * 1e12)).collect();
            plots.queue(
                super::esd_plot::line_plot(
                    "Box-size study (fig. A.4)",
                    "box size / actuator widths",
                    "capacitance (pF)",
                    vec![("C".into(), pts)],
                ),
                &mut out,
                "box_study",
            )?;
        }
        if let Some(d) = &report.distance_sweep {
            let pts: Vec<(f64, f64)> = d
                .iter()
                .map(|p| (p.distance_m * 1e3, p.capacitance_f * 1e12))
                .collect();
            plots.queue(
                super::esd_plot::line_plot(
                    "Capacitance vs distance (fig. A.5)",
                    "distance (mm)",
                    "capacitance (pF)",
                    vec![("C".into(), pts)],
                ),
                &mut out,
                "capacitance_vs_distance",
            )?;
        }
        if let Some(w) = &report.width_sweep {
            let mut series: Vec<(String, Vec<(f64, f64)>)> = vec![];
            for p in w {
                let label = format!("d = {:.1} mm", p.distance_m * 1e3);
                match series.iter_mut().find(|s| s.0 == label) {
                    Some(s) => s.1.push((p.width_m * 1e3, -p.force_n * 1e6)),
                    None => series.push((label, vec![(p.width_m * 1e3, -p.force_n * 1e6)])),
                }
            }
            plots.queue(
                super::esd_plot::line_plot(
                    "Attractive force vs electrode width (fig. A.8)",
                    "electrode width a = b (mm)",
                    "force (uN)",
                    series,
                ),
                &mut out,
                "width_sweep",
            )?;
        }
        plots.draw()?;
        out.commit()?;
    }
    // no exit 0 with a NaN or an infinity, tables included (docs/reliability.md)
    crate::output::check_finite(&report)?;
    if args.model.json {
        let doc = crate::output::WithModel {
            model: (args.model).model_ref(gwsus::model::ModelKind::Field, Some(&report.name)),
            doc: &report,
        };
        println!("{}", crate::output::json_pretty(&doc)?);
        return Ok(());
    }
    println!("{}", report.name);
    println!(
        "  capacitance       {:.4} pF  ({})",
        report.capacitance_f * 1e12,
        DEFINITION
    );
    println!(
        "  refined mesh      {:.4} pF  (error between {:.2e} and {:.2e}, tolerance {:.0e}: {})",
        report.capacitance_refined_f * 1e12,
        err,
        bound,
        tol,
        if report.converged {
            "converged"
        } else {
            "NOT converged: lower mesh.min_size or mesh.growth"
        }
    );
    if let (Some(f), Some(fm)) = (report.force_n, report.force_maxwell_n) {
        println!(
            "  force on mass     {:.4e} N along +x at {} V (Maxwell stress {:.4e} N)",
            f, report.voltage_v, fm
        );
        println!(
            "  dC/dx             {:.4e} F/m",
            2.0 * f / report.voltage_v.powi(2)
        );
    }
    println!(
        "  unknowns          {} ({} P2 triangles)",
        report.dofs, report.elements
    );
    if let Some(b) = &report.box_study {
        println!("  box study:");
        for p in b {
            println!(
                "    size {:6.1}  C = {:.4} pF",
                p.size,
                p.capacitance_f * 1e12
            );
        }
    }
    if let Some(d) = &report.distance_sweep {
        println!("  distance sweep:");
        for p in d {
            println!(
                "    d = {:.2} mm  C = {:.4} pF  F = {:.4e} N  dC/dx = {:.3e} F/m",
                p.distance_m * 1e3,
                p.capacitance_f * 1e12,
                p.force_n,
                p.dcdx_f_per_m
            );
        }
    }
    if let Some(w) = &report.width_sweep {
        println!("  width sweep:");
        for p in w {
            println!(
                "    d = {:.1} mm  a = b = {:.2} mm  n = {:2}  F = {:.4e} N",
                p.distance_m * 1e3,
                p.width_m * 1e3,
                p.count,
                p.force_n
            );
        }
    }
    Ok(())
}
