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
use gwsus::electrostatic::geometry::{
    box_size_study, width_sweep, BoxPoint, BoxSpec, ElectrodeProblem, Electrodes, Substrate,
    TestMass, WidthPoint,
};
use gwsus::electrostatic::mesh::MeshControls;
use gwsus::units::{Length, Voltage};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Arguments of `gwsus field`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Field problem file (TOML), e.g. examples/electrostatic/thesis_comb.toml.
    pub file: PathBuf,
    /// Print machine-readable JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write plots (potential map, studies) into this folder.
    #[arg(long, visible_alias = "out", value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Override a value of the file: `--set PATH=VALUE` (repeatable; see
    /// docs/model.md).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
}

/// Optional studies in a field file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Studies {
    /// Box sizes (actuator widths) for the study of figs. A.3-A.4.
    pub box_sizes: Option<Vec<f64>>,
    /// Gaps for a capacitance/force-vs-distance table (fig. A.5).
    pub distances: Option<Vec<Length>>,
    /// Electrode-width sweep of fig. A.8.
    pub width_sweep: Option<WidthSweepSpec>,
}

/// The electrode-width sweep of fig. A.8.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WidthSweepSpec {
    /// Total comb width kept fixed, m.
    pub aperture: Length,
    /// Electrode widths (gap = width), m.
    pub widths: Vec<Length>,
    /// Test-mass distances, m.
    pub distances: Vec<Length>,
}

/// A field problem file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldFile {
    /// Name of the problem.
    pub name: Option<String>,
    /// Potential difference between the two electrode sets.
    pub voltage: Voltage,
    /// `[electrodes.comb]` or `[electrodes.rings]`.
    pub electrodes: Electrodes,
    /// Substrate.
    pub substrate: Option<Substrate>,
    /// Test mass.
    pub test_mass: Option<TestMass>,
    /// Outer box.
    #[serde(rename = "box", default)]
    pub box_: BoxSpec,
    /// Mesh controls.
    pub mesh: Option<MeshControls>,
    /// Relative tolerance for `converged`.
    pub tolerance: Option<f64>,
    /// Optional studies.
    pub study: Option<Studies>,
}

impl FieldFile {
    /// The electrode problem.
    pub fn problem(&self) -> ElectrodeProblem {
        ElectrodeProblem {
            voltage: self.voltage,
            electrodes: self.electrodes,
            substrate: self.substrate,
            test_mass: self.test_mass,
            box_: self.box_,
        }
    }
}

/// Default mesh: 0.1 % on the thesis comb (see docs/performance.md).
pub fn default_mesh() -> MeshControls {
    MeshControls::new(5e-6, 0.1, 2.0, 0)
}

/// The refined mesh used to estimate the discretisation error: edge size
/// / 4 and growth halved towards 1.
pub fn refined_mesh(m: &MeshControls) -> MeshControls {
    MeshControls::new(
        m.min_size.si / 4.0,
        m.max_size.si,
        1.0 + 0.5 * (m.growth - 1.0),
        m.subdivide,
    )
    .with_gap_elements(m.gap_elements)
}

#[derive(Debug, Serialize)]
struct DistancePoint {
    distance_m: f64,
    capacitance_f: f64,
    force_n: f64,
    dcdx_f_per_m: f64,
}

#[derive(Debug, Serialize)]
struct Report {
    name: String,
    capacitance_f: f64,
    force_n: Option<f64>,
    force_maxwell_n: Option<f64>,
    voltage_v: f64,
    dofs: usize,
    elements: usize,
    converged: bool,
    estimated_rel_error: f64,
    rel_error_bound: f64,
    tolerance: f64,
    capacitance_refined_f: f64,
    capacitance_definition: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    box_study: Option<Vec<BoxPoint>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    distance_sweep: Option<Vec<DistancePoint>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    width_sweep: Option<Vec<WidthPoint>>,
}

const DEFINITION: &str = "C = 2W/V^2 between the two alternating electrode sets held at +-V/2, test mass floating (conductor) or dielectric, Neumann box; 2-D: per unit length times electrode length; rings: per quadrant";

/// Read and parse a field file, with `--set` overrides and the file name in
/// errors.
pub fn read(path: &Path, sets: &[String]) -> Result<FieldFile> {
    let text = super::read_with_sets::<FieldFile>(path, sets)?;
    toml::from_str(&text).with_context(|| format!("in {}", path.display()))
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

    /// One more solve done.
    pub fn inc(&self) {
        self.add(1);
    }

    /// Clear the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// Run `gwsus field`.
pub fn run(args: Args) -> Result<()> {
    let file = read(&args.file, &args.set)?;
    let ctx = || format!("in {}", args.file.display());
    let problem = file.problem();
    let mesh = file.mesh.unwrap_or_else(default_mesh);
    let tol = file.tolerance.unwrap_or(1e-3);
    // Size checks first (issue 15 item 2): the finer of the two meshes and
    // every box size of the study are estimated before the first solve.
    problem
        .validate()
        .and_then(|_| problem.check_mesh(&refined_mesh(&mesh)))
        .with_context(ctx)?;
    if let Some(sizes) = file.study.as_ref().and_then(|st| st.box_sizes.as_ref()) {
        gwsus::electrostatic::geometry::check_box_sizes(&problem, &mesh, sizes)
            .with_context(ctx)?;
    }
    let st = file.study.as_ref();
    let n_box = st.and_then(|s| s.box_sizes.as_ref()).map_or(0, |v| v.len());
    let n_dist = st.and_then(|s| s.distances.as_ref()).map_or(0, |v| v.len());
    let n_width = st
        .and_then(|s| s.width_sweep.as_ref())
        .map_or(0, |w| w.widths.len() * w.distances.len());
    let bar = SlowBar::new("field", 2 + n_box + n_dist + n_width);
    // The base and refined solves, then the studies; independent solves run
    // in parallel (each solve is sequential: results do not depend on the
    // number of threads).
    let (res, fine) = rayon::join(
        || problem.solve(&mesh).inspect(|_| bar.inc()),
        || {
            problem
                .solve_light(&refined_mesh(&mesh))
                .inspect(|_| bar.inc())
        },
    );
    let (res, fine) = (res.with_context(ctx)?, fine.with_context(ctx)?);
    let err = ((res.capacitance - fine.capacitance) / fine.capacitance).abs();
    let bound = gwsus::electrostatic::geometry::error_bound(err);
    let mut box_study = None;
    let mut distance_sweep = None;
    let mut width = None;
    if let Some(st) = &file.study {
        if let Some(sizes) = &st.box_sizes {
            box_study = Some(box_size_study(&problem, &mesh, sizes).with_context(ctx)?);
            bar.add(sizes.len());
        }
        if let Some(ds) = &st.distances {
            // The file's own gap is the base solve: not solved again.
            let base_d = problem.test_mass.map(|m| m.distance.si);
            let todo: Vec<f64> = ds
                .iter()
                .map(|d| d.si)
                .filter(|&d| Some(d) != base_d)
                .collect();
            bar.add(ds.len() - todo.len());
            let solved =
                gwsus::electrostatic::geometry::distance_sweep(&problem, &mesh, &todo, |_, _| {
                    bar.inc()
                })
                .with_context(ctx)?;
            let mut it = solved.iter();
            let mut pts = vec![];
            for d in ds {
                let r = if Some(d.si) == base_d {
                    &res
                } else {
                    it.next().context("distance sweep: missing solve")?
                };
                let f = r.force.unwrap_or(f64::NAN);
                pts.push(DistancePoint {
                    distance_m: d.si,
                    capacitance_f: r.capacitance,
                    force_n: f,
                    dcdx_f_per_m: 2.0 * f / problem.voltage.si.powi(2),
                });
            }
            distance_sweep = Some(pts);
        }
        if let Some(ws) = &st.width_sweep {
            let widths: Vec<f64> = ws.widths.iter().map(|w| w.si).collect();
            let ds: Vec<f64> = ws.distances.iter().map(|w| w.si).collect();
            let pts = width_sweep(&problem, &mesh, ws.aperture.si, &widths, &ds, |_, _| {
                bar.inc()
            })
            .with_context(ctx)?;
            width = Some(pts);
        }
    }
    bar.finish();
    let report = Report {
        name: file
            .name
            .clone()
            .unwrap_or_else(|| args.file.display().to_string()),
        capacitance_f: res.capacitance,
        force_n: res.force,
        force_maxwell_n: res.force_maxwell,
        voltage_v: problem.voltage.si,
        dofs: res.solution.dofs,
        elements: res.solution.elements,
        converged: bound <= tol,
        estimated_rel_error: err,
        rel_error_bound: bound,
        tolerance: tol,
        capacitance_refined_f: fine.capacitance,
        capacitance_definition: DEFINITION,
        box_study,
        distance_sweep,
        width_sweep: width,
    };
    if let Some(dir) = &args.plot {
        let mut out = crate::output::OutDir::create(dir, "field")?;
        super::esd_plot::potential_map(&res.solution, &problem, &out.path("potential.png")?)?;
        if let Some(b) = &report.box_study {
            let pts: Vec<(f64, f64)> = b.iter().map(|p| (p.size, p.capacitance_f * 1e12)).collect();
            super::esd_plot::line_plot(
                &out.path("box_study.svg")?,
                "Box-size study (fig. A.4)",
                "box size / actuator widths",
                "capacitance (pF)",
                &[("C".into(), pts)],
            )?;
        }
        if let Some(d) = &report.distance_sweep {
            let pts: Vec<(f64, f64)> = d
                .iter()
                .map(|p| (p.distance_m * 1e3, p.capacitance_f * 1e12))
                .collect();
            super::esd_plot::line_plot(
                &out.path("capacitance_vs_distance.svg")?,
                "Capacitance vs distance (fig. A.5)",
                "distance (mm)",
                "capacitance (pF)",
                &[("C".into(), pts)],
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
            super::esd_plot::line_plot(
                &out.path("width_sweep.svg")?,
                "Attractive force vs electrode width (fig. A.8)",
                "electrode width a = b (mm)",
                "force (uN)",
                &series,
            )?;
        }
        out.commit()?;
    }
    // no exit 0 with a NaN or an infinity, tables included (docs/reliability.md)
    crate::output::check_finite(&report)?;
    if args.json {
        println!("{}", crate::output::json_pretty(&report)?);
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
