//! `gwsus report` on a 6-DOF assembly model (docs/model.md): the main job.
//!
//! The report builds the assembly as the model says: exact
//! distributed-mass elements by default (violin, bounce and torsion modes
//! of the members included), or `[model] elements = "massless"`. It writes
//! into the output folder:
//!
//! - `equilibrium.csv`: tension, stress and safety factor of every section
//!   of every element (thesis sec. 2.3.1), with a warning above the working
//!   stress;
//! - `modes.csv`: every mode to 5 kHz (Wittrick-Williams count, none
//!   missed) with motion, direction, body or element, near-degenerate group,
//!   loss angle and Q;
//! - `noise.csv`, `noise.svg/png`, `noise_by_element.svg/png`: suspension
//!   thermal noise at the readout (fluctuation-dissipation theorem on D(w),
//!   thesis eq. 2.1 generalised) with its breakdown by element, mechanism and
//!   motion, and the chapter-2 closed form (eq. 2.18) as a cross-check;
//! - `transfer.csv`, `transfer.svg/png`: force along x at the test mass ->
//!   readout (m/N) and ground motion along x -> readout (m/m);
//! - `spot_offset.csv`, `spot_offset.svg/png`: the noise at 100 Hz against
//!   a vertical (z) and a horizontal (y) offset of the laser spot (thesis
//!   fig. 6.4), and `spot_spectra.csv`, `spot_spectra.svg/png`: the spectra
//!   for a centred spot and 5 mm offsets (thesis fig. 6.5);
//! - `summary.md` and `report.json` (the [`AssemblyReport`] struct; schema in
//!   docs/report.md).
//!
//! The report itself is the library's [`gwsus::report::assembly`]
//! ([`compute`](gwsus::report::assembly::compute) builds the
//! [`AssemblyReport`], [`curves`](gwsus::report::assembly::curves) the
//! spectra of the files); this module loads the model, prints the table
//! ([`print_table`]) and writes the files and plots ([`write_files`]).
//!
//! Frame: x along the beam (L), y horizontal transverse (T), z vertical up
//! (V); roll about x (R), pitch about y (P), yaw about z (Y).

use super::{num, warn};
use crate::output::OutDir;
use crate::plot::{LogLogPlot, PlotBatch, Scale};
use anyhow::{Context, Result};
use gwsus::assembly::Assembly;
use gwsus::model::assembly::{load_model_with_sets, AIGO_TOML};
use gwsus::report::assembly::SPOT_SPECTRA_OFFSET_M;
pub use gwsus::report::assembly::{AssemblyReport, Curves};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Load an assembly model for the report with its `--set` overrides.
/// Returns the assembly and its source name (with any `--set`).
pub fn load(text: &str, source: &str, sets: &[String]) -> Result<(Assembly, String)> {
    let pairs = gwsus::model::overrides::parse_sets(sets).with_context(|| source.to_string())?;
    let loaded = load_model_with_sets(text, &pairs).with_context(|| source.to_string())?;
    crate::output::print_warnings(source, &loaded.materials.warnings());
    let asm = loaded.assembly;
    let source = if sets.is_empty() {
        source.to_string()
    } else {
        format!("{source} with --set {}", sets.join(" "))
    };
    Ok((asm, source))
}

fn opt(v: Option<f64>) -> String {
    v.map(num).unwrap_or_else(|| "-".into())
}

fn opt_e(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.3e}")).unwrap_or_else(|| "-".into())
}

/// Rows of the named-mode table: (name, exact, closed form).
fn key_rows(r: &AssemblyReport) -> Vec<(String, Option<f64>, Option<f64>)> {
    let k = &r.modes.key;
    let c = r.closed_form.as_ref();
    let violin = match (&k.first_violin_direction, k.first_violin_group_size) {
        (Some(d), Some(n)) => format!("first violin ({d}, group of {n})"),
        _ => "first violin".to_string(),
    };
    vec![
        (
            "pendulum x (L)".into(),
            k.pendulum_x_hz,
            c.map(|c| c.pendulum_hz),
        ),
        ("pendulum y (T)".into(), k.pendulum_y_hz, None),
        ("yaw (Y)".into(), k.yaw_hz, None),
        ("pitch (P)".into(), k.pitch_hz, None),
        ("bounce z (V)".into(), k.bounce_hz, c.map(|c| c.bounce_hz)),
        ("roll (R)".into(), k.roll_hz, None),
        (violin, k.first_violin_hz, c.map(|c| c.first_violin_hz)),
        ("first torsion".into(), k.first_torsion_hz, None),
    ]
}

/// Print the short terminal table.
pub fn print_table(r: &AssemblyReport) {
    println!(
        "gwsus report: {} ({})",
        r.model.name,
        crate::output::source_with_sets(&r.model.source, &r.model.set)
    );
    let bodies: Vec<String> = r
        .model
        .bodies
        .iter()
        .map(|b| format!("{} {} kg", b.name, num(b.mass_kg)))
        .collect();
    println!(
        "  {}; {} elements ({}), {} K",
        bodies.join(", "),
        r.equilibrium.iter().filter(|s| s.section == 1).count(),
        r.model.elements,
        r.model.temperature_k
    );
    println!("\nEquilibrium (thesis sec. 2.3.1)");
    println!(
        "  {:<14} {:>3} {:>10} {:>10} {:>10} {:>7}",
        "element", "sec", "tension N", "stress MPa", "working", "safety"
    );
    for s in &r.equilibrium {
        println!(
            "  {:<14} {:>3} {:>10} {:>10} {:>10} {:>7}{}",
            s.element,
            s.section,
            num(s.tension_n),
            num(s.stress_pa / 1e6),
            num(s.working_stress_pa / 1e6),
            num(s.safety_factor),
            if s.safety_factor < 1.0 {
                "  ABOVE BREAKING STRENGTH"
            } else if s.above_working_stress {
                "  ABOVE WORKING STRESS"
            } else {
                ""
            }
        );
    }
    println!(
        "\nModes: {} below {} Hz, {} near-degenerate groups (modes.csv)",
        r.modes.count,
        num(r.modes.fmax_hz),
        r.modes.groups.len()
    );
    println!("  {:<30} {:>12} {:>12}", "mode", "exact (Hz)", "ch. 2 (Hz)");
    for (name, f, c) in key_rows(r) {
        println!("  {:<30} {:>12} {:>12}", name, opt(f), opt(c));
    }
    if let Some(noise) = r.noise.as_ref().map(|n| n.rows()) {
        println!("\nThermal noise at the readout, m/sqrt(Hz) (FDT on D(w); eq. 2.18 cross-check)");
        println!(
            "  {:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>12}",
            "f (Hz)", "total", "bulk", "surface", "thermoel.", "eq. 2.18", "+wire mass"
        );
        for n in &noise {
            let m = |k: usize| n.by_mechanism.get(k).map(|x| x.asd);
            println!(
                "  {:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>12}",
                num(n.frequency_hz),
                format!("{:.3e}", n.total),
                opt_e(m(0)),
                opt_e(m(1)),
                opt_e(m(2)),
                opt_e(n.eq_2_18_both_ends),
                opt_e(n.eq_2_18_with_wire_mass)
            );
        }
        if r.closed_form.is_some() {
            println!("  eq. 2.18 with both ends of each element bending; +wire mass: times the string factor (docs/report.md)");
        }
    }
    if let Some(s) = &r.spot_study {
        println!(
            "\nSpot offset (thesis figs. 6.4-6.5): noise at {} Hz, m/sqrt(Hz)",
            num(s.frequency_hz)
        );
        println!(
            "  {:>12} {:>14} {:>14}",
            "offset (mm)", "vertical (z)", "horizontal (y)"
        );
        for (v, h) in s.vertical.iter().zip(&s.horizontal) {
            let mm = v.offset_m * 1e3;
            if ((mm / 5.0) - (mm / 5.0).round()).abs() < 1e-6 {
                println!("  {:>12} {:>14.3e} {:>14.3e}", num(mm), v.asd, h.asd);
            }
        }
        println!(
            "  5 mm offset: x{} vertical, x{} horizontal",
            num(s.ratio_vertical_5mm),
            num(s.ratio_horizontal_5mm)
        );
    }
    if !r.warnings.is_empty() {
        println!(
            "\n{} warnings (on stderr and in summary.md)",
            r.warnings.len()
        );
    }
    if !r.files.is_empty() {
        println!("\nwrote {} files to {}", r.files.len(), {
            Path::new(&r.files[0])
                .parent()
                .map(|p| p.display().to_string())
                .unwrap_or_default()
        });
    }
}

fn csv_opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.9e}")).unwrap_or_default()
}

/// Write CSV tables, plots and the Markdown summary into the output folder
/// `out` (renamed into place at its commit); returns the final paths.
pub fn write_files(
    r: &AssemblyReport,
    curves: Option<&Curves>,
    out: &mut OutDir,
) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    // every plot drawn at the end, in parallel
    let mut plots = PlotBatch::default();
    let write =
        |name: &str, text: &str, files: &mut Vec<PathBuf>, out: &mut OutDir| -> Result<()> {
            files.push(out.write(name, text)?);
            Ok(())
        };
    // equilibrium
    let mut csv = String::from("element,section,material,tension_n,area_m2,stress_pa,breaking_strength_pa,working_stress_pa,safety_factor,above_working_stress\n");
    for s in &r.equilibrium {
        writeln!(
            csv,
            "{},{},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{}",
            s.element,
            s.section,
            s.material,
            s.tension_n,
            s.area_m2,
            s.stress_pa,
            s.breaking_strength_pa,
            s.working_stress_pa,
            s.safety_factor,
            s.above_working_stress
        )?;
    }
    write("equilibrium.csv", &csv, &mut files, out)?;
    // modes
    let mut csv = String::from("index,frequency_hz,motion,direction,body,element,dof,group,energy_fraction,loss_angle,q,dilution,readout_effective_mass_kg\n");
    for m in &r.modes.list {
        writeln!(
            csv,
            "{},{:.12e},{},{},{},{},{},{},{:.6e},{},{},{},{}",
            m.index,
            m.frequency_hz,
            m.motion,
            m.direction,
            m.body,
            m.element.as_deref().unwrap_or(""),
            m.dof,
            m.group.map(|g| g.to_string()).unwrap_or_default(),
            m.energy_fraction,
            csv_opt(m.loss_angle),
            csv_opt(m.q),
            csv_opt(m.dilution),
            csv_opt(m.readout_effective_mass_kg)
        )?;
    }
    write("modes.csv", &csv, &mut files, out)?;
    // noise
    if let Some((c, s)) = curves.map(|c| (c, &c.noise)) {
        let terms: Vec<&gwsus::assembly::NoiseTerm> = s
            .by_element
            .iter()
            .chain(&s.by_mechanism)
            .chain(&s.by_motion)
            .collect();
        // the columns of `noise --out`'s noise.csv (KIND_NAME_m_per_rthz)
        let mut csv = String::from("frequency_hz,total_m_per_rthz");
        for (k, t) in terms.iter().enumerate() {
            let kind = if k < s.by_element.len() {
                "element"
            } else if k < s.by_element.len() + s.by_mechanism.len() {
                "mechanism"
            } else {
                "motion"
            };
            write!(csv, ",{kind}_{}_m_per_rthz", t.name)?;
        }
        csv.push_str(",total_beam_tilt_1mrad_m_per_rthz,eq_2_18_both_ends_m_per_rthz\n");
        for i in 0..s.frequency_hz.len() {
            write!(csv, "{:.9e},{:.9e}", s.frequency_hz[i], s.total[i])?;
            for t in &terms {
                write!(csv, ",{:.9e}", t.asd[i])?;
            }
            writeln!(
                csv,
                ",{},{}",
                csv_opt(c.tilted.get(i).copied()),
                csv_opt(c.closed_form.as_ref().map(|v| v[i]))
            )?;
        }
        write("noise.csv", &csv, &mut files, out)?;
        let pts = |v: &[f64]| -> Vec<(f64, f64)> {
            s.frequency_hz
                .iter()
                .copied()
                .zip(v.iter().copied())
                .collect()
        };
        let mut plot = LogLogPlot::new(
            format!("Suspension thermal noise at the readout: {}", r.model.name),
            "frequency (Hz)",
            "displacement along the beam (m/sqrt(Hz))",
        )
        .total("total (FDT, exact elements)", pts(&s.total));
        for t in s.by_mechanism.iter().chain(&s.by_motion) {
            if t.asd.iter().any(|v| *v > 0.0) {
                plot = plot.series(t.name.clone(), pts(&t.asd));
            }
        }
        if let Some(cf) = &c.closed_form {
            // eq. 2.18 is the low-frequency form: drawn below 0.9 x the
            // first violin mode only (the CSV keeps every frequency)
            let valid = r
                .closed_form
                .as_ref()
                .map_or(f64::INFINITY, |k| 0.9 * k.first_violin_hz);
            let mut p = pts(cf);
            p.retain(|&(f, _)| f < valid);
            plot = plot.series(
                "eq. 2.18, both ends bending (ch. 2, below 0.9 x the first violin mode)",
                p,
            );
        }
        plot = plot.series(
            "total, beam tilted 1 mrad (0.1 % vertical, fig. 6.3)",
            pts(&c.tilted),
        );
        files.extend(plots.queue(plot, out, "noise")?);
        let mut plot = LogLogPlot::new(
            format!("Thermal noise by element: {}", r.model.name),
            "frequency (Hz)",
            "displacement along the beam (m/sqrt(Hz))",
        )
        .total("total", pts(&s.total));
        for t in &s.by_element {
            plot = plot.series(t.name.clone(), pts(&t.asd));
        }
        files.extend(plots.queue(plot, out, "noise_by_element")?);
    }
    // transfer functions
    if let Some(c) = curves.filter(|c| !c.tf_force.is_empty()) {
        let mut csv = String::from("frequency_hz,force_x_re_m_per_n,force_x_im_m_per_n,force_x_abs_m_per_n,ground_x_re,ground_x_im,ground_x_abs\n");
        for (i, f) in c.tf_freqs.iter().enumerate() {
            let h = c.tf_force[i];
            let g = c.tf_ground.as_ref().map(|g| g[i]);
            writeln!(
                csv,
                "{f:.9e},{:.9e},{:.9e},{:.9e},{},{},{}",
                h.re,
                h.im,
                h.norm(),
                csv_opt(g.map(|g| g.re)),
                csv_opt(g.map(|g| g.im)),
                csv_opt(g.map(|g| g.norm()))
            )?;
        }
        write("transfer.csv", &csv, &mut files, out)?;
        let body = r
            .model
            .readout
            .as_ref()
            .map(|x| x.body.clone())
            .unwrap_or_default();
        let mut plot = LogLogPlot::new(
            format!("Transfer functions to the readout: {}", r.model.name),
            "frequency (Hz)",
            "magnitude (m/N for force, m/m for ground)",
        )
        .series(
            format!("force along x on {body} -> readout (m/N)"),
            c.tf_freqs
                .iter()
                .zip(&c.tf_force)
                .map(|(f, h)| (*f, h.norm()))
                .collect(),
        );
        if let Some(g) = &c.tf_ground {
            plot = plot.series(
                "ground along x -> readout (m/m)",
                c.tf_freqs
                    .iter()
                    .zip(g)
                    .map(|(f, h)| (*f, h.norm()))
                    .collect(),
            );
        }
        files.extend(plots.queue(plot, out, "transfer")?);
    }
    // spot study
    if let (Some(s), Some(c)) = (&r.spot_study, curves) {
        let sp = &c.spot_spectra;
        let mut csv = String::from("offset_m,vertical_z_m_per_rthz,horizontal_y_m_per_rthz\n");
        for (v, h) in s.vertical.iter().zip(&s.horizontal) {
            writeln!(csv, "{:.6e},{:.9e},{:.9e}", v.offset_m, v.asd, h.asd)?;
        }
        write("spot_offset.csv", &csv, &mut files, out)?;
        files.extend(
            plots.queue(
                LogLogPlot::new(
                    format!(
                        "Thermal noise at {} Hz vs spot offset (thesis fig. 6.4)",
                        num(s.frequency_hz)
                    ),
                    "spot offset (mm)",
                    "displacement along the beam (m/sqrt(Hz))",
                )
                .x_scale(Scale::Linear)
                .series(
                    "vertical offset (z): pitch",
                    s.vertical
                        .iter()
                        .map(|p| (p.offset_m * 1e3, p.asd))
                        .collect(),
                )
                .series(
                    "horizontal offset (y): yaw",
                    s.horizontal
                        .iter()
                        .map(|p| (p.offset_m * 1e3, p.asd))
                        .collect(),
                ),
                out,
                "spot_offset",
            )?,
        );
        let mm = format!("{}", SPOT_SPECTRA_OFFSET_M * 1e3);
        let mut csv = format!(
            "frequency_hz,centred_m_per_rthz,vertical_{mm}mm_m_per_rthz,horizontal_{mm}mm_m_per_rthz\n"
        );
        for (i, f) in c.spot_freqs.iter().enumerate() {
            writeln!(
                csv,
                "{f:.9e},{:.9e},{:.9e},{:.9e}",
                sp[0][i], sp[1][i], sp[2][i]
            )?;
        }
        write("spot_spectra.csv", &csv, &mut files, out)?;
        let pts = |v: &[f64]| -> Vec<(f64, f64)> {
            c.spot_freqs
                .iter()
                .copied()
                .zip(v.iter().copied())
                .collect()
        };
        files.extend(
            plots.queue(
                LogLogPlot::new(
                    "Thermal noise, centred and offset spot (thesis fig. 6.5)",
                    "frequency (Hz)",
                    "displacement along the beam (m/sqrt(Hz))",
                )
                .series("centred", pts(&sp[0]))
                .series(format!("{mm} mm vertical (z)"), pts(&sp[1]))
                .series(format!("{mm} mm horizontal (y)"), pts(&sp[2])),
                out,
                "spot_spectra",
            )?,
        );
    }
    write("summary.md", &summary(r)?, &mut files, out)?;
    plots.draw()?;
    Ok(files)
}

fn summary(r: &AssemblyReport) -> Result<String> {
    let mut md = String::new();
    writeln!(md, "# gwsus report: {}\n", r.model.name)?;
    writeln!(
        md,
        "Model: {} ({} elements, {} K). Frame: x along the beam (L), y transverse (T), z vertical up (V); roll about x (R), pitch about y (P), yaw about z (Y).\n",
        crate::output::source_with_sets(&r.model.source, &r.model.set),
        r.model.elements,
        r.model.temperature_k
    )?;
    for b in &r.model.bodies {
        writeln!(md, "- body `{}`: {} kg", b.name, num(b.mass_kg))?;
    }
    if let Some(ro) = &r.model.readout {
        writeln!(
            md,
            "- readout on `{}` at ({}, {}, {}) mm, beam ({}, {}, {})",
            ro.body,
            num(ro.spot_m[0] * 1e3),
            num(ro.spot_m[1] * 1e3),
            num(ro.spot_m[2] * 1e3),
            ro.beam[0],
            ro.beam[1],
            ro.beam[2]
        )?;
    }
    writeln!(md, "\n## Equilibrium (`equilibrium.csv`)\n")?;
    writeln!(md, "| element | section | material | tension (N) | stress (MPa) | working stress (MPa) | safety factor |\n| --- | --- | --- | --- | --- | --- | --- |")?;
    for s in &r.equilibrium {
        writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {}{} |",
            s.element,
            s.section,
            s.material,
            num(s.tension_n),
            num(s.stress_pa / 1e6),
            num(s.working_stress_pa / 1e6),
            num(s.safety_factor),
            if s.safety_factor < 1.0 {
                " (above breaking strength)"
            } else if s.above_working_stress {
                " (above working stress)"
            } else {
                ""
            }
        )?;
    }
    for w in &r.warnings {
        writeln!(md, "\n**Warning:** {w}")?;
    }
    writeln!(
        md,
        "\n## Modes (`modes.csv`: all {} modes below {} Hz)\n",
        r.modes.count,
        num(r.modes.fmax_hz)
    )?;
    writeln!(
        md,
        "| mode | exact (Hz) | ch. 2 closed form (Hz) |\n| --- | --- | --- |"
    )?;
    for (name, f, c) in key_rows(r) {
        writeln!(md, "| {name} | {} | {} |", opt(f), opt(c))?;
    }
    writeln!(
        md,
        "\nNear-degenerate groups (first 12 of {}):\n",
        r.modes.groups.len()
    )?;
    writeln!(
        md,
        "| group | modes | motion | direction | from (Hz) | to (Hz) |\n| --- | --- | --- | --- | --- | --- |"
    )?;
    for g in r.modes.groups.iter().take(12) {
        writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} |",
            g.group,
            g.count,
            g.motion,
            g.direction,
            num(g.frequency_min_hz),
            num(g.frequency_max_hz)
        )?;
    }
    writeln!(
        md,
        "\n| # | f (Hz) | motion | direction | body/element | group | Q | dilution |\n| --- | --- | --- | --- | --- | --- | --- | --- |"
    )?;
    for m in r.modes.list.iter().take(30) {
        writeln!(
            md,
            "| {} | {:.6} | {} | {} | {} | {} | {} | {} |",
            m.index,
            m.frequency_hz,
            m.motion,
            m.direction,
            m.element
                .clone()
                .unwrap_or_else(|| format!("{}.{}", m.body, m.dof)),
            m.group.map(|g| g.to_string()).unwrap_or_default(),
            opt_e(m.q),
            opt_e(m.dilution)
        )?;
    }
    if r.modes.list.len() > 30 {
        writeln!(md, "\n({} more in `modes.csv`.)", r.modes.list.len() - 30)?;
    }
    if let Some(noise) = r.noise.as_ref().map(|n| n.rows()) {
        writeln!(
            md,
            "\n## Thermal noise at the readout (`noise.csv`, `noise.svg`, `noise_by_element.svg`)\n"
        )?;
        writeln!(md, "ASD in m/sqrt(Hz), fluctuation-dissipation theorem on the exact D(w); eq. 2.18 is the chapter-2 closed form with both ends of each element bending, and with the wire-mass factor (docs/report.md).\n")?;
        let head: Vec<String> = noise[0]
            .by_mechanism
            .iter()
            .chain(&noise[0].by_motion)
            .map(|t| t.name.clone())
            .collect();
        writeln!(
            md,
            "| f (Hz) | total | {} | beam tilted 1 mrad | eq. 2.18 (ch. 2 report) | eq. 2.18 both ends | + wire mass |",
            head.join(" | ")
        )?;
        writeln!(md, "|{}", " --- |".repeat(head.len() + 6))?;
        for n in &noise {
            let terms: Vec<String> = n
                .by_mechanism
                .iter()
                .chain(&n.by_motion)
                .map(|t| format!("{:.3e}", t.asd))
                .collect();
            writeln!(
                md,
                "| {} | {:.3e} | {} | {} | {} | {} | {} |",
                num(n.frequency_hz),
                n.total,
                terms.join(" | "),
                opt_e(n.total_beam_tilt_1mrad),
                opt_e(n.eq_2_18),
                opt_e(n.eq_2_18_both_ends),
                opt_e(n.eq_2_18_with_wire_mass)
            )?;
        }
    }
    if let Some(t) = r.transfer.as_ref().map(|t| t.rows()) {
        writeln!(
            md,
            "\n## Transfer functions (`transfer.csv`, `transfer.svg`)\n"
        )?;
        writeln!(
            md,
            "| f (Hz) | force x -> readout (m/N) | ground x -> readout (m/m) |\n| --- | --- | --- |"
        )?;
        for row in &t {
            writeln!(
                md,
                "| {} | {:.3e} | {} |",
                num(row.frequency_hz),
                row.force_x_m_per_n,
                opt_e(row.ground_x)
            )?;
        }
    }
    if let Some(s) = &r.spot_study {
        writeln!(
            md,
            "\n## Spot offset (`spot_offset.csv/svg`: thesis fig. 6.4; `spot_spectra.csv/svg`: fig. 6.5)\n"
        )?;
        writeln!(
            md,
            "Noise at {} Hz with the spot moved from the model's spot: {:.3e} m/sqrt(Hz) centred; x{} at 5 mm vertical (pitch), x{} at 5 mm horizontal (yaw).\n",
            num(s.frequency_hz),
            s.centred_asd,
            num(s.ratio_vertical_5mm),
            num(s.ratio_horizontal_5mm)
        )?;
        writeln!(
            md,
            "| offset (mm) | vertical z | horizontal y |\n| --- | --- | --- |"
        )?;
        for (v, h) in s.vertical.iter().zip(&s.horizontal) {
            writeln!(
                md,
                "| {} | {:.3e} | {:.3e} |",
                num(v.offset_m * 1e3),
                v.asd,
                h.asd
            )?;
        }
    }
    writeln!(md, "\nSchema and method: docs/report.md.")?;
    Ok(md)
}

/// Run the assembly report on model text; `overstress` says what to do
/// with an element above its breaking strength (`--allow-overstress`).
pub fn run(
    text: &str,
    source: &str,
    sets: &[String],
    out: &Path,
    json: bool,
    overstress: gwsus::report::Overstress,
) -> Result<()> {
    let plain = source;
    let (asm, source) = load(text, source, sets)?;
    let mut report =
        gwsus::report::assembly::compute_with(&asm, &source, overstress).map_err(|e| match e {
            e @ gwsus::report::assembly::ReportError::AboveBreakingStrength(_) => {
                anyhow::anyhow!("{e}; give --allow-overstress to report it anyway")
            }
            e => e.into(),
        })?;
    // the model object of every command: the file as given, the overrides apart
    report.model.source = plain.to_string();
    report.model.set = sets.to_vec();
    let curves = gwsus::report::assembly::curves(&asm, &source)?;
    for w in &report.warnings {
        warn(w);
    }
    let mut dir = OutDir::create(out, "report")?;
    let files = write_files(&report, curves.as_ref(), &mut dir)?;
    let json_path = dir.final_path("report.json");
    report.files = files
        .iter()
        .chain(std::iter::once(&json_path))
        .map(|p| p.display().to_string())
        .collect();
    let text = crate::output::json_pretty(&report)?;
    dir.write("report.json", &text)?;
    dir.commit()?;
    if json {
        println!("{text}");
    } else {
        print_table(&report);
    }
    Ok(())
}

/// The embedded AIGO assembly model text.
pub fn embedded() -> &'static str {
    AIGO_TOML
}
