//! Thesis chapter 4 regenerated: advanced-geometry suspensions (bar/flexure,
//! orthogonal ribbon, tube), their pendulum dilution, violin modes and
//! thermal noise, with every quoted claim of the chapter beside gwsus's
//! value (`gwsus study ch4`, docs/studies.md).
//!
//! Frame: x along the laser beam (longitudinal), y horizontal transverse,
//! z vertical up. A ribbon "thin along x" bends easily in x.
//!
//! Models (thesis sec. 4.2-4.4): four elements 300 mm long, each carrying a
//! quarter of the test mass (the element's own weight does not add to the
//! tension, as the thesis assumes in sec. 4.2.2); clamped ends. Element-level
//! results (pendulum dilution by the static shape, eq. 3.14-3.15; violin
//! modes, dilution and counts) come from [`crate::element`]; the thermal
//! noise and the pendulum frequencies come from the 6-DOF assemblies of
//! `examples/assembly/30kg-*.toml` (embedded here), whose readout has the
//! thesis's 0.1 % x-to-y coupling.
//!
//! No numerical choice is left to chance: the noise minimum between the
//! pendulum and the first violin mode is a dense log scan refined by
//! golden-section search ([`super::metric::noise_minimum`], the `sweep`
//! metric's), and each violin
//! peak is evaluated at the mode frequency itself (the peak of a resonance
//! of loss angle phi lies within f phi^2 of it), not read off a grid.

use crate::assembly::{Assembly, AssemblyError};
use crate::constants::G_N;
use crate::element::{
    presets, Element, ElementError, ElementProblem, EndCondition, Group, Section,
};
use crate::material::loss::LossOptions;
use crate::material::{Material, MaterialDb, MaterialError};
use crate::modes::{Axis, Direction, Dof, ModeMotion, ModeOptions};

/// An error of the chapter-4 study.
#[derive(Debug, thiserror::Error)]
pub enum Ch4Error {
    /// An element problem failed.
    #[error("{what}: {error}")]
    Element {
        /// Which computation.
        what: String,
        /// The element's error.
        error: ElementError,
    },
    /// An assembly failed.
    #[error("{what}: {error}")]
    Assembly {
        /// Which model.
        what: String,
        /// The assembly's error.
        error: AssemblyError,
    },
    /// A material lookup failed.
    #[error("{0}")]
    Material(#[from] MaterialError),
    /// A search found nothing where the thesis has something.
    #[error("{0}")]
    Search(String),
}

fn el_err(what: &str) -> impl Fn(ElementError) -> Ch4Error + '_ {
    move |error| Ch4Error::Element {
        what: what.to_string(),
        error,
    }
}

/// A table of numbers: one figure's or table's data, written as CSV.
#[derive(Clone, Debug, PartialEq)]
pub struct DataTable {
    /// File stem, e.g. `fig-4.3`.
    pub name: String,
    /// What it holds (the thesis caption, shortened).
    pub title: String,
    /// Column names with units as suffixes (`flexure_length_m`).
    pub columns: Vec<String>,
    /// Rows.
    pub rows: Vec<Vec<f64>>,
}

impl DataTable {
    fn new(name: &str, title: &str, columns: &[&str]) -> Self {
        DataTable {
            name: name.into(),
            title: title.into(),
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// How a claim is judged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Check {
    /// `|gwsus / thesis - 1| <= tol`.
    Relative(f64),
    /// gwsus at most the thesis value.
    AtMost,
    /// gwsus at least the thesis value.
    AtLeast,
    /// Equal (counts).
    Exact,
}

/// One quoted claim of chapter 4 beside gwsus's value.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    /// Short id, e.g. `table-4.1-fused-silica`.
    pub id: String,
    /// Where in the thesis.
    pub section: String,
    /// The claim as the thesis puts it.
    pub thesis: String,
    /// The thesis's number.
    pub thesis_value: f64,
    /// gwsus's number.
    pub gwsus_value: f64,
    /// Unit of both.
    pub unit: String,
    /// How it is judged, and the tolerance.
    pub check: Check,
    /// Whether gwsus agrees within the check.
    pub agrees: bool,
    /// Why the tolerance, or why gwsus differs.
    pub note: String,
}

#[allow(clippy::too_many_arguments)]
fn claim(
    id: &str,
    section: &str,
    thesis: &str,
    thesis_value: f64,
    gwsus_value: f64,
    unit: &str,
    check: Check,
    note: &str,
) -> Claim {
    let agrees = match check {
        Check::Relative(t) => (gwsus_value / thesis_value - 1.0).abs() <= t,
        Check::AtMost => gwsus_value <= thesis_value,
        Check::AtLeast => gwsus_value >= thesis_value,
        Check::Exact => gwsus_value == thesis_value,
    };
    Claim {
        id: id.into(),
        section: section.into(),
        thesis: thesis.into(),
        thesis_value,
        gwsus_value,
        unit: unit.into(),
        check,
        agrees,
        note: note.into(),
    }
}

/// Resolution of the study.
#[derive(Clone, Debug, PartialEq)]
pub struct Ch4Options {
    /// Points per 1-D curve (flexure length, aspect ratio, bar thickness).
    pub curve_points: usize,
    /// Points per axis of the fig. 4.2 map.
    pub map_points: usize,
    /// Points of each noise spectrum (1 Hz to 5 kHz, log-spaced).
    pub noise_points: usize,
    /// Compute the noise figures (4.9, 4.10, 4.15-4.18): the slow part.
    pub noise: bool,
}

impl Default for Ch4Options {
    fn default() -> Self {
        Ch4Options {
            curve_points: 40,
            map_points: 24,
            noise_points: 1500,
            noise: true,
        }
    }
}

/// Everything the study produces.
#[derive(Clone, Debug, PartialEq)]
pub struct Ch4Study {
    /// Figure and table data.
    pub tables: Vec<DataTable>,
    /// The thesis's claims.
    pub claims: Vec<Claim>,
}

impl Ch4Study {
    /// The table called `name`.
    pub fn table(&self, name: &str) -> Option<&DataTable> {
        self.tables.iter().find(|t| t.name == name)
    }
    /// The claim called `id`.
    pub fn claim(&self, id: &str) -> Option<&Claim> {
        self.claims.iter().find(|c| c.id == id)
    }
}

const LENGTH: f64 = 0.3;

fn log_points(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    crate::freq::log_space(lo, hi, n.max(2))
}

/// A clamped-clamped problem of four elements on a mass `mass_kg`.
fn problem(name: &str, sections: Vec<Section>, mass_kg: f64) -> Result<ElementProblem, Ch4Error> {
    let el = Element::with_thin_sections(name, sections, LossOptions::default(), true)
        .map_err(el_err(name))?;
    ElementProblem::new(
        el,
        mass_kg * G_N / 4.0,
        EndCondition::clamped(),
        EndCondition::clamped(),
    )
    .map_err(el_err(name))
}

/// Pendulum dilution in x of a clamped element whose test mass does not
/// tilt (both end slopes zero, thesis sec. 3.4.2).
fn pendulum_dilution(p: &ElementProblem, group: Group) -> Result<f64, Ch4Error> {
    Ok(p.pendulum_dilution(group, Some(0.0), Some(0.0))
        .map_err(el_err(&p.element.name))?
        .dilution)
}

/// A bar/flexure case of sec. 4.2.
#[derive(Clone, Debug)]
struct BarCase {
    id: &'static str,
    fig: &'static str,
    material: Material,
    mass_kg: f64,
    width: f64,
    flexure_thickness: f64,
}

/// "Infinitely stiff" bar: 20 mm thick. Its bending length sqrt(E I / T)
/// is metres, so it stays straight; the dilution is converged to 1e-6 of
/// a 50 mm bar's (checked in the tests).
const STIFF_BAR: f64 = 20e-3;

impl BarCase {
    fn dilution(&self, flexure_length: f64, bar: f64) -> Result<f64, Ch4Error> {
        let s = presets::bar_flexure(
            &self.material,
            LENGTH,
            flexure_length,
            self.flexure_thickness,
            self.width,
            bar,
        );
        pendulum_dilution(&problem(self.id, s, self.mass_kg)?, Group::BendX)
    }
    fn ribbon(&self) -> Result<f64, Ch4Error> {
        let s = presets::ribbon(
            &self.material,
            LENGTH,
            self.flexure_thickness,
            self.width,
            0.0,
        );
        pendulum_dilution(&problem(self.id, s, self.mass_kg)?, Group::BendX)
    }
    /// sqrt(E I / F_T) of the flexure (thesis eq. 4.11), m.
    fn bending_length(&self) -> f64 {
        let i = self.width * self.flexure_thickness.powi(3) / 12.0;
        (self.material.youngs_modulus_pa * i / (self.mass_kg * G_N / 4.0)).sqrt()
    }
    /// Shortest flexure with at most 10 % more pendulum dilution than the
    /// ribbon, for the stiff bar (bisection to 1e-9 m on a monotone ratio).
    fn min_flexure(&self) -> Result<f64, Ch4Error> {
        let d0 = self.ribbon()?;
        let ratio = |lf: f64| Ok::<f64, Ch4Error>(self.dilution(lf, STIFF_BAR)? / d0);
        let (mut a, mut b) = (1e-5, 0.02);
        if !(ratio(a)? > 1.1 && ratio(b)? < 1.1) {
            return Err(Ch4Error::Search(format!(
                "{}: the 10 % flexure length is not between {a} and {b} m",
                self.id
            )));
        }
        while b - a > 1e-9 {
            let c = 0.5 * (a + b);
            if ratio(c)? > 1.1 {
                a = c;
            } else {
                b = c;
            }
        }
        Ok(0.5 * (a + b))
    }
}

/// First `n` bending modes of `p` in `dir` below `fmax`: (frequency Hz,
/// dilution).
fn violins(p: &ElementProblem, dir: Axis, fmax: f64) -> Result<Vec<(f64, f64)>, Ch4Error> {
    let opts = ModeOptions {
        f_max_hz: fmax,
        motions: Some(vec![ModeMotion::Bending]),
        ..Default::default()
    };
    Ok(p.modes(&opts)
        .map_err(el_err(&p.element.name))?
        .of(ModeMotion::Bending, dir)
        .iter()
        .map(|m| (m.frequency_hz, m.dilution))
        .collect())
}

/// A flexure / central section / flexure element (2 mm flexures thin along
/// x), the central section `cx` along x by `cy` along y.
fn triple(m: &Material, t: f64, w: f64, cx: f64, cy: f64) -> Vec<Section> {
    presets::triple(m, LENGTH, 2e-3, t, w, cx, cy)
}

/// The six 30 kg assemblies of sec. 4.3-4.4 (embedded copies of
/// `examples/assembly/30kg-*.toml`).
pub const ASSEMBLIES: [(&str, &str); 6] = [
    (
        "niobium-ribbon",
        include_str!("../../../../examples/assembly/30kg-niobium-ribbons.toml"),
    ),
    (
        "niobium-orthogonal",
        include_str!("../../../../examples/assembly/30kg-niobium-orthogonal-ribbons.toml"),
    ),
    (
        "niobium-tube",
        include_str!("../../../../examples/assembly/30kg-niobium-tubes.toml"),
    ),
    (
        "fused-silica-ribbon",
        include_str!("../../../../examples/assembly/30kg-fused-silica-ribbons.toml"),
    ),
    (
        "fused-silica-orthogonal",
        include_str!("../../../../examples/assembly/30kg-fused-silica-orthogonal-ribbons.toml"),
    ),
    (
        "fused-silica-tube",
        include_str!("../../../../examples/assembly/30kg-fused-silica-tubes.toml"),
    ),
];

/// The noise figures of one assembly.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseSummary {
    /// Model id (`niobium-ribbon`, ...).
    pub id: String,
    /// Frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Readout ASD, m/sqrt(Hz).
    pub asd: Vec<f64>,
    /// Lowest x and y violin frequency, Hz.
    pub first_violin_hz: [f64; 2],
    /// Violin groups below 5 kHz in x and y.
    pub violin_count: [usize; 2],
    /// Peak ASD of each violin group below 5 kHz (frequency Hz, ASD, 0 for
    /// x / 1 for y), the largest over the group's modes.
    pub peaks: Vec<(f64, f64, usize)>,
    /// The noise minimum between the pendulum and the first violin mode:
    /// (frequency Hz, ASD).
    pub minimum: (f64, f64),
    /// Pendulum (body L and T) mode frequencies, Hz.
    pub pendulum_hz: [f64; 2],
}

impl NoiseSummary {
    /// Mean of the violin peak ASDs below 5 kHz (the thesis's "average
    /// peak violin mode amplitude").
    pub fn mean_peak(&self) -> f64 {
        self.peaks.iter().map(|p| p.1).sum::<f64>() / self.peaks.len().max(1) as f64
    }
    /// Largest violin peak.
    pub fn max_peak(&self) -> f64 {
        self.peaks.iter().map(|p| p.1).fold(0.0, f64::max)
    }
    /// Peak of the fundamental x violin group.
    pub fn fundamental_peak(&self) -> f64 {
        self.peaks
            .iter()
            .filter(|p| p.2 == 0)
            .map(|p| (p.0, p.1))
            .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a })
            .1
    }
    /// ASD at `f` (log-log interpolation of the spectrum).
    pub fn asd_at(&self, f: f64) -> f64 {
        let fr = &self.frequency_hz;
        let k = fr.partition_point(|&x| x < f).clamp(1, fr.len() - 1);
        let (x0, x1) = (fr[k - 1].ln(), fr[k].ln());
        let (y0, y1) = (self.asd[k - 1].ln(), self.asd[k].ln());
        (y0 + (y1 - y0) * (f.ln() - x0) / (x1 - x0)).exp()
    }
}

/// The noise figures of one 30 kg assembly (model text in
/// [`ASSEMBLIES`]).
pub fn noise_summary(id: &str, text: &str, points: usize) -> Result<NoiseSummary, Ch4Error> {
    let ae = |error| Ch4Error::Assembly {
        what: id.to_string(),
        error,
    };
    let a: Assembly = crate::model::assembly::load_model(text)
        .map_err(ae)?
        .assembly;
    let modes = a.modes(5000.0).map_err(ae)?;
    let mut pend = [f64::NAN; 2];
    for (k, dof) in [Dof::L, Dof::T].into_iter().enumerate() {
        pend[k] = modes
            .iter()
            .filter(|m| m.motion == ModeMotion::Body && m.dof == dof)
            .map(|m| m.frequency_hz)
            .fold(f64::INFINITY, f64::min);
    }
    // violin groups: per (direction, group) the frequencies of its modes
    let mut groups: Vec<(usize, usize, Vec<f64>)> = Vec::new();
    for m in modes.iter().filter(|m| m.motion == ModeMotion::Bending) {
        let d = match m.direction {
            Direction::X => 0,
            Direction::Y => 1,
            _ => continue,
        };
        let g = m.group.unwrap_or(usize::MAX - m.index);
        match groups.iter_mut().find(|(dd, gg, _)| *dd == d && *gg == g) {
            Some(e) => e.2.push(m.frequency_hz),
            None => groups.push((d, g, vec![m.frequency_hz])),
        }
    }
    let first = |d: usize| {
        groups
            .iter()
            .filter(|g| g.0 == d)
            .flat_map(|g| g.2.iter().copied())
            .fold(f64::INFINITY, f64::min)
    };
    let first_violin = [first(0), first(1)];
    if !first_violin.iter().all(|f| f.is_finite()) {
        return Err(Ch4Error::Search(format!(
            "{id}: no x or y violin mode below 5 kHz"
        )));
    }
    let count = [
        groups.iter().filter(|g| g.0 == 0).count(),
        groups.iter().filter(|g| g.0 == 1).count(),
    ];
    // peaks at the mode frequencies themselves
    let all: Vec<f64> = groups.iter().flat_map(|g| g.2.iter().copied()).collect();
    let at = a.thermal_noise_total(&all).map_err(ae)?;
    let mut peaks = Vec::new();
    let mut k = 0;
    for (d, _, fs) in &groups {
        let (mut best_f, mut best) = (fs[0], 0.0);
        for &f in fs {
            if at[k] > best {
                best = at[k];
                best_f = f;
            }
            k += 1;
        }
        peaks.push((best_f, best, *d));
    }
    peaks.sort_by(|a, b| a.0.total_cmp(&b.0));
    let freqs = log_points(1.0, 5000.0, points);
    let asd = a.thermal_noise_total(&freqs).map_err(ae)?;
    // the minimum between the pendulum and the first violin mode: from
    // 10 Hz (above every body mode of these models) to 0.97 f_v1, by the
    // metric library's scan and golden-section refinement
    let lo = 10.0;
    let hi = 0.97 * first_violin[0].min(first_violin[1]);
    let asd_fn = |f: &[f64]| a.thermal_noise_total(f).map_err(|e| e.to_string());
    let (asd_min, f_min) = super::metric::noise_minimum(&asd_fn, lo, hi)
        .map_err(|e| Ch4Error::Search(format!("{id}: noise minimum: {e}")))?;
    let minimum = (f_min, asd_min);
    Ok(NoiseSummary {
        id: id.to_string(),
        frequency_hz: freqs,
        asd,
        first_violin_hz: first_violin,
        violin_count: count,
        peaks,
        minimum,
        pendulum_hz: pend,
    })
}

/// Run the chapter-4 study. `progress` is told each step as it starts (for
/// a progress bar); the library prints nothing.
pub fn run(opts: &Ch4Options, progress: &dyn Fn(&str)) -> Result<Ch4Study, Ch4Error> {
    let db = MaterialDb::embedded();
    let fs = db.get("fused-silica")?.clone();
    let nb = db.get("niobium")?.clone();
    let mut tables = Vec::new();
    let mut claims = Vec::new();

    // --- sec. 4.2: pendulum dilution of bar/flexure elements -------------
    let cases = [
        BarCase {
            id: "fused-silica-30kg",
            fig: "fig-4.3",
            material: fs.clone(),
            mass_kg: 30.0,
            width: 5.5e-3,
            flexure_thickness: 100e-6,
        },
        BarCase {
            id: "niobium-30kg",
            fig: "fig-4.4",
            material: nb.clone(),
            mass_kg: 30.0,
            width: 6e-3,
            flexure_thickness: 100e-6,
        },
        BarCase {
            id: "niobium-4.2kg",
            fig: "fig-4.5",
            material: nb.clone(),
            mass_kg: 4.2,
            width: 3e-3,
            flexure_thickness: 25e-6,
        },
    ];
    progress("fig. 4.2: pendulum dilution map");
    {
        let c = &cases[0];
        let mut t = DataTable::new(
            "fig-4.2",
            "Pendulum dilution of a fused-silica bar/flexure (5.5 mm wide, 100 um flexures, 30 kg on four, 300 mm) against flexure length and bar thickness",
            &["flexure_length_m", "bar_thickness_m", "pendulum_dilution"],
        );
        for &lf in &log_points(0.1e-3, 10e-3, opts.map_points) {
            for &bt in &log_points(100e-6, 5e-3, opts.map_points) {
                t.rows.push(vec![lf, bt, c.dilution(lf, bt)?]);
            }
        }
        tables.push(t);
    }
    let bars = [200e-6, 500e-6, 1e-3, STIFF_BAR];
    let mut min_len = Vec::new();
    for c in &cases {
        progress(&format!(
            "{}: pendulum dilution against flexure length",
            c.fig
        ));
        let d0 = c.ribbon()?;
        let mut t = DataTable::new(
            c.fig,
            &format!(
                "Pendulum dilution over the plain ribbon's against flexure length ({}; bar 200 um, 500 um, 1 mm, stiff)",
                c.id
            ),
            &[
                "flexure_length_m",
                "ratio_bar_200um",
                "ratio_bar_500um",
                "ratio_bar_1mm",
                "ratio_bar_stiff",
                "ribbon_dilution",
            ],
        );
        for &lf in &log_points(0.1e-3, 10e-3, opts.curve_points) {
            let mut row = vec![lf];
            for &b in &bars {
                row.push(c.dilution(lf, b)? / d0);
            }
            row.push(d0);
            t.rows.push(row);
        }
        tables.push(t);
        min_len.push((
            c.min_flexure()?,
            c.bending_length(),
            c.dilution(2e-3, STIFF_BAR)? / d0,
        ));
        if c.id == "niobium-4.2kg" {
            let r = c.dilution(0.5e-3, STIFF_BAR)? / d0;
            claims.push(claim(
                "fig-4.5-half-mm",
                "4.2.3",
                "flexure lengths as small as 0.5 mm: the increase in pendulum dilution is lower than 8 %, whatever the central section",
                1.08,
                r,
                "ratio",
                Check::Relative(0.01),
                "1 %: \"lower than 8 %\" read off fig. 4.5; the stiff-bar ratio at 0.5 mm flexures to the 25 um ribbon's",
            ));
        }
    }
    let table_4_1 = [
        ("fused-silica", 1.5e-3, 0.66e-3, "1.5 mm"),
        ("niobium-100um", 2.0e-3, 0.82e-3, "2 mm"),
        ("niobium-25um", 0.5e-3, 0.20e-3, "0.5 mm"),
    ];
    let mut t41 = DataTable::new(
        "table-4.1",
        "Minimum flexure length for at most 10 % more pendulum dilution than the plain ribbon (stiff bar)",
        &["case", "min_flexure_length_m", "bending_length_m", "ratio_at_2mm"],
    );
    for (k, ((name, thesis_l, thesis_lambda, text), (l, lam, r2))) in
        table_4_1.iter().zip(&min_len).enumerate()
    {
        t41.rows.push(vec![k as f64, *l, *lam, *r2]);
        claims.push(claim(
            &format!("table-4.1-{name}"),
            "4.2, Tab. 4.1",
            &format!("minimum flexure length for < 10 % more pendulum dilution: {text}"),
            *thesis_l,
            *l,
            "m",
            Check::Relative(0.1),
            "10 %: the thesis reads the length off a figure (figs. 4.3-4.5)",
        ));
        claims.push(claim(
            &format!("bending-length-{name}"),
            "4.2",
            "characteristic bending length sqrt(E I / F_T) of the flexure",
            *thesis_lambda,
            *lam,
            "m",
            Check::Relative(0.05),
            "5 %: the thesis rounds to two figures and does not give E",
        ));
        if k < 2 {
            claims.push(claim(
                &format!("conclusion-2mm-{name}"),
                "4.2.4",
                "end flexures of at least 2 mm raise the pendulum dilution (so the pendulum-mode loss) by no more than 10 %, whatever the central section",
                1.10,
                *r2,
                "ratio",
                Check::AtMost,
                "stiff bar, the worst case; the noise ASD rises by the square root of this",
            ));
        }
    }
    tables.push(t41);

    // --- sec. 4.3.3-4.3.4: figs. 4.7-4.8, aspect ratio -------------------
    progress("figs. 4.7-4.8: first violin mode against aspect ratio");
    let ortho = [
        ("fused-silica", &fs, 5.5e-3, 413.0, 442.0, 0.005, 0.13),
        ("niobium", &nb, 6e-3, 200.0, 227.0, 0.006, 0.23),
    ];
    let mut t47 = DataTable::new(
        "fig-4.7-4.8",
        "First x violin mode and its dilution against the central section's aspect ratio x/y (constant area; 2 mm flexures 100 um thick, 30 kg on four)",
        &[
            "aspect_ratio",
            "fused_silica_f1_hz",
            "fused_silica_dilution",
            "niobium_f1_hz",
            "niobium_dilution",
        ],
    );
    let t = 100e-6;
    let mut ends = Vec::new();
    let ratios: Vec<f64> = log_points(t / 6e-3, 6e-3 / t, opts.curve_points);
    let mut cols: Vec<Vec<(f64, f64)>> = Vec::new();
    for (name, m, w, ..) in &ortho {
        let area = t * w;
        let mut col = Vec::new();
        for &r in &ratios {
            // clamp to the material's own endpoints (t/w .. w/t)
            let r = r.clamp(t / w, w / t);
            let (cx, cy) = ((area * r).sqrt(), (area / r).sqrt());
            let p = problem(name, triple(m, t, *w, cx, cy), 30.0)?;
            let v = violins(&p, Axis::X, 700.0)?;
            col.push(*v.first().ok_or_else(|| {
                Ch4Error::Search(format!("{name}: no x violin mode below 700 Hz"))
            })?);
        }
        let p0 = problem(name, triple(m, t, *w, t, *w), 30.0)?;
        let p1 = problem(name, triple(m, t, *w, *w, t), 30.0)?;
        ends.push((
            violins(&p0, Axis::X, 700.0)?[0],
            violins(&p1, Axis::X, 700.0)?[0],
        ));
        cols.push(col);
    }
    for (i, &r) in ratios.iter().enumerate() {
        t47.rows.push(vec![
            r,
            cols[0][i].0,
            cols[0][i].1,
            cols[1][i].0,
            cols[1][i].1,
        ]);
    }
    tables.push(t47);
    for ((name, _, _, f0, f1, d0, d1), (a, b)) in ortho.iter().zip(&ends) {
        let note = "1 %: the same elements as Table 4.3 (examples/elements/fig-4.7-*.toml)";
        claims.push(claim(
            &format!("fig-4.7-{name}-ribbon"),
            "4.3.3",
            "first violin mode of the normal ribbon",
            *f0,
            a.0,
            "Hz",
            Check::Relative(0.01),
            note,
        ));
        claims.push(claim(
            &format!("fig-4.7-{name}-orthogonal"),
            "4.3.3",
            "first violin mode of the orthogonal ribbon",
            *f1,
            b.0,
            "Hz",
            Check::Relative(0.01),
            note,
        ));
        claims.push(claim(
            &format!("fig-4.8-{name}-ribbon"),
            "4.3.4",
            "first violin mode dilution of the normal ribbon",
            *d0,
            a.1,
            "",
            Check::Relative(0.12),
            "12 %: the thesis gives one significant figure (0.005, 0.006)",
        ));
        claims.push(claim(
            &format!("fig-4.8-{name}-orthogonal"),
            "4.3.4",
            "first violin mode dilution of the orthogonal ribbon",
            *d1,
            b.1,
            "",
            Check::Relative(0.05),
            "5 %: two significant figures",
        ));
    }

    // --- sec. 4.3.8: fig. 4.12, bar thickness ----------------------------
    progress("fig. 4.12: violin modes against bar thickness");
    let mut t412 = DataTable::new(
        "fig-4.12",
        "First and second x and y violin modes of a fused-silica bar/flexure (2 mm flexures 100 um x 5.5 mm, 296 mm bar 5.5 mm wide) against bar thickness",
        &["bar_thickness_m", "f1_x_hz", "f2_x_hz", "f1_y_hz", "f2_y_hz"],
    );
    for &bt in &log_points(100e-6, 20e-3, opts.curve_points) {
        let p = problem("bar", triple(&fs, t, 5.5e-3, bt, 5.5e-3), 30.0)?;
        let vx = violins(&p, Axis::X, 1500.0)?;
        let vy = violins(&p, Axis::Y, 1500.0)?;
        let g = |v: &[(f64, f64)], k: usize| v.get(k).map(|m| m.0).unwrap_or(f64::NAN);
        t412.rows
            .push(vec![bt, g(&vx, 0), g(&vx, 1), g(&vy, 0), g(&vy, 1)]);
    }
    let f1x = t412.column("f1_x_hz").unwrap_or_default();
    let bt = t412.column("bar_thickness_m").unwrap_or_default();
    let near_1cm = f1x
        .iter()
        .zip(&bt)
        .filter(|(_, b)| **b >= 3e-3 && **b <= 20e-3)
        .map(|(f, _)| *f)
        .fold(0.0, f64::max);
    let ribbon_f1 = ends[0].0 .0;
    claims.push(claim(
        "fig-4.12-bar-below-ribbon",
        "4.3.8",
        "the peak violin frequency of a bar near 1 cm thick stays below the equivalent ribbon's",
        ribbon_f1,
        near_1cm,
        "Hz",
        Check::AtMost,
        "highest first x violin mode for bars 3-20 mm thick against the 5.5 mm x 100 um ribbon's",
    ));
    tables.push(t412);

    // --- sec. 4.4: Tables 4.3-4.4 and the mode counts (element level) ----
    progress("Tables 4.3-4.4: violin modes of the three niobium elements");
    let nb_elements: [(&str, Vec<Section>); 3] = [
        ("niobium-ribbon", presets::ribbon(&nb, LENGTH, t, 6e-3, 0.0)),
        (
            "niobium-orthogonal",
            presets::orthogonal_ribbon(&nb, LENGTH, 2e-3, t, 6e-3),
        ),
        (
            "niobium-tube",
            presets::tube(&nb, LENGTH, 2e-3, t, 6e-3, 7.6e-3, 25e-6),
        ),
    ];
    let table_4_3: [[[f64; 5]; 2]; 3] = [
        [
            [196.0, 393.0, 590.0, 787.0, 984.0],
            [323.0, 784.0, 1436.0, 2292.0, 3356.0],
        ],
        [
            [224.0, 579.0, 1119.0, 1854.0, 2781.0],
            [199.0, 398.0, 598.0, 797.0, 997.0],
        ],
        [
            [257.0, 763.0, 1564.0, 2639.0, 3933.0],
            [418.0, 1074.0, 2038.0, 3317.0, 4917.0],
        ],
    ];
    let mut t43 = DataTable::new(
        "table-4.3-4.4",
        "First five x and y violin modes (Hz) and their dilution factors: niobium normal ribbon (0), orthogonal ribbon (1), tube (2)",
        &["element", "direction", "n", "frequency_hz", "thesis_frequency_hz", "dilution"],
    );
    let mut counts = Vec::new();
    let mut first_dil = Vec::new();
    let mut t42 = DataTable::new(
        "table-4.2",
        "Pendulum dilution in x and y (both ends clamped, the test mass not tilting): niobium normal ribbon (0), orthogonal ribbon (1), tube (2); the pendulum frequencies are in noise-summary",
        &["element", "pendulum_dilution_x", "pendulum_dilution_y"],
    );
    let mut pend_dil = Vec::new();
    for (k, (name, s)) in nb_elements.iter().enumerate() {
        let p = problem(name, s.clone(), 30.0)?;
        let (dx, dy) = (
            pendulum_dilution(&p, Group::BendX)?,
            pendulum_dilution(&p, Group::BendY)?,
        );
        t42.rows.push(vec![k as f64, dx, dy]);
        pend_dil.push((dx, dy));
        let (vx, vy) = (violins(&p, Axis::X, 5000.0)?, violins(&p, Axis::Y, 5000.0)?);
        counts.push((vx.len(), vy.len()));
        first_dil.push((vx[0].1, vy[0].1));
        for (d, v) in [vx, vy].iter().enumerate() {
            for (n, m) in v.iter().take(5).enumerate() {
                t43.rows.push(vec![
                    k as f64,
                    d as f64,
                    (n + 1) as f64,
                    m.0,
                    table_4_3[k][d][n],
                    m.1,
                ]);
                claims.push(claim(
                    &format!("table-4.3-{name}-{}{}", ["x", "y"][d], n + 1),
                    "4.4.5, Tab. 4.3",
                    &format!("{} violin mode f{} in {}", name, n + 1, ["x", "y"][d]),
                    table_4_3[k][d][n],
                    m.0,
                    "Hz",
                    Check::Relative(0.025),
                    "2.5 %: the string-like columns sit 2 % above the table throughout (the thesis's tension per unit mass; sec. 4.3.3 and fig. 4.7 give 200 and 227 Hz, matched to 0.2 %)",
                ));
            }
        }
    }
    tables.push(t43);
    tables.push(t42);
    for (k, name) in [(1, "orthogonal"), (2, "tube")] {
        claims.push(claim(
            &format!("table-4.2-{name}-x"),
            "4.4.5, Tab. 4.2",
            "x pendulum dilution of the orthogonal ribbon and the tube only about 10 % above the normal ribbon's",
            1.10,
            pend_dil[k].0 / pend_dil[0].0,
            "ratio",
            Check::Relative(0.05),
            "5 %: \"only 10 % larger\"; the 2 mm flexures carry the pendulum bending",
        ));
    }
    claims.push(claim(
        "table-4.2-tube-y",
        "4.4.5, Tab. 4.2",
        "y pendulum dilution of the tube larger than the normal ribbon's by a factor 1.7",
        1.7,
        pend_dil[2].1 / pend_dil[0].1,
        "ratio",
        Check::Relative(0.2),
        "20 %: a ratio of two entries of a withheld table, quoted to two figures",
    ));
    for ((name, thesis, got), note) in [
        (
            ("niobium-tube-x", 0.41, first_dil[2].0),
            "two significant figures",
        ),
        (
            ("niobium-tube-y", 0.74, first_dil[2].1),
            "two significant figures",
        ),
        (
            ("niobium-orthogonal-x", 0.23, first_dil[1].0),
            "two significant figures",
        ),
        (
            ("niobium-orthogonal-y", 6.0e-3, first_dil[1].1),
            "two significant figures",
        ),
    ] {
        claims.push(claim(
            &format!("table-4.4-{name}"),
            "4.4.7",
            "fundamental violin mode dilution factor",
            thesis,
            got,
            "",
            Check::Relative(0.05),
            note,
        ));
    }
    // the fused-silica counts, for the orthogonal-ribbon paper's claim
    let fs_elements: [(&str, Vec<Section>); 3] = [
        (
            "fused-silica-ribbon",
            presets::ribbon(&fs, LENGTH, t, 5.5e-3, 0.0),
        ),
        (
            "fused-silica-orthogonal",
            presets::orthogonal_ribbon(&fs, LENGTH, 2e-3, t, 5.5e-3),
        ),
        (
            "fused-silica-tube",
            presets::tube(&fs, LENGTH, 2e-3, t, 5.5e-3, 7e-3, 25e-6),
        ),
    ];
    for (name, s) in &fs_elements {
        let p = problem(name, s.clone(), 30.0)?;
        counts.push((
            violins(&p, Axis::X, 5000.0)?.len(),
            violins(&p, Axis::Y, 5000.0)?.len(),
        ));
    }
    let thesis_counts = [(24, 6), (6, 20), (5, 5), (12, 4), (5, 11), (4, 3)];
    let names = [
        "niobium-ribbon",
        "niobium-orthogonal",
        "niobium-tube",
        "fused-silica-ribbon",
        "fused-silica-orthogonal",
        "fused-silica-tube",
    ];
    let mut tcount = DataTable::new(
        "violin-counts",
        "Violin modes below 5 kHz in x and y (element level): the six elements in the order niobium ribbon, orthogonal, tube, fused-silica ribbon, orthogonal, tube",
        &["element", "x_count", "y_count", "thesis_x_count", "thesis_y_count"],
    );
    for (k, ((nx, ny), (tx, ty))) in counts.iter().zip(&thesis_counts).enumerate() {
        tcount.rows.push(vec![
            k as f64, *nx as f64, *ny as f64, *tx as f64, *ty as f64,
        ]);
        for (d, (g, th)) in [(nx, tx), (ny, ty)].iter().enumerate() {
            let disagree = names[k] == "niobium-orthogonal" && d == 1;
            claims.push(claim(
                &format!("count-{}-{}", names[k], ["x", "y"][d]),
                "4.3.5, 4.4.6",
                &format!("violin modes below 5 kHz in {}", ["x", "y"][d]),
                **th as f64,
                **g as f64,
                "modes",
                Check::Exact,
                if disagree {
                    "the thesis's own y spacing (199, 398, ... Hz) puts 25 modes below 5 kHz; gwsus's 203 Hz spacing gives 24, not 20 (docs/thesis-errata.md)"
                } else {
                    "a count: exact"
                },
            ));
        }
    }
    tables.push(tcount);
    claims.push(claim(
        "orthogonal-halves-x-count",
        "4.3.6",
        "the orthogonal ribbon halves (at least) the number of x violin modes below 5 kHz (12 to 5, 24 to 6)",
        0.5,
        (counts[1].0 as f64 / counts[0].0 as f64).max(counts[4].0 as f64 / counts[3].0 as f64),
        "ratio",
        Check::AtMost,
        "the larger of the two materials' ratios",
    ));

    if opts.noise {
        noise_part(opts, progress, &mut tables, &mut claims)?;
    }
    Ok(Ch4Study { tables, claims })
}

fn db(ratio: f64) -> f64 {
    20.0 * ratio.log10()
}

fn noise_part(
    opts: &Ch4Options,
    progress: &dyn Fn(&str),
    tables: &mut Vec<DataTable>,
    claims: &mut Vec<Claim>,
) -> Result<(), Ch4Error> {
    let mut s = Vec::new();
    for (id, text) in ASSEMBLIES {
        progress(&format!("noise: {id}"));
        s.push(noise_summary(id, text, opts.noise_points)?);
    }
    let [nr, no, nt, fr, fo, ft] = [0, 1, 2, 3, 4, 5].map(|k| &s[k]);
    for (name, title, pair) in [
        (
            "fig-4.9",
            "Niobium normal and orthogonal ribbon, 30 kg, 0.1 % coupling",
            [nr, no],
        ),
        (
            "fig-4.10",
            "Fused-silica normal and orthogonal ribbon, 30 kg, 0.1 % coupling",
            [fr, fo],
        ),
        (
            "fig-4.15",
            "Niobium normal ribbon and tube, 30 kg",
            [nr, nt],
        ),
        (
            "fig-4.16",
            "Niobium orthogonal ribbon and tube, 30 kg",
            [no, nt],
        ),
        (
            "fig-4.17",
            "Fused-silica normal ribbon and 7 mm tube, 30 kg",
            [fr, ft],
        ),
        (
            "fig-4.18",
            "Fused-silica orthogonal ribbon and 7 mm tube, 30 kg",
            [fo, ft],
        ),
    ] {
        let c0 = format!("{}_asd_m_per_rthz", pair[0].id.replace('-', "_"));
        let c1 = format!("{}_asd_m_per_rthz", pair[1].id.replace('-', "_"));
        let mut t = DataTable::new(name, title, &["frequency_hz", &c0, &c1]);
        for (i, f) in pair[0].frequency_hz.iter().enumerate() {
            t.rows.push(vec![*f, pair[0].asd[i], pair[1].asd[i]]);
        }
        tables.push(t);
    }
    let mut tp = DataTable::new(
        "violin-peaks",
        "Violin peaks below 5 kHz in the readout ASD: model (order of ASSEMBLIES), frequency, peak ASD, direction (0 x, 1 y)",
        &["model", "frequency_hz", "peak_asd_m_per_rthz", "direction"],
    );
    let mut tm = DataTable::new(
        "noise-summary",
        "Per model: noise minimum between pendulum and first violin mode, mean and largest violin peak, pendulum and first violin frequencies",
        &[
            "model",
            "minimum_frequency_hz",
            "minimum_asd_m_per_rthz",
            "mean_peak_asd_m_per_rthz",
            "max_peak_asd_m_per_rthz",
            "pendulum_x_hz",
            "pendulum_y_hz",
            "first_violin_x_hz",
            "first_violin_y_hz",
        ],
    );
    for (k, m) in s.iter().enumerate() {
        for p in &m.peaks {
            tp.rows.push(vec![k as f64, p.0, p.1, p.2 as f64]);
        }
        tm.rows.push(vec![
            k as f64,
            m.minimum.0,
            m.minimum.1,
            m.mean_peak(),
            m.max_peak(),
            m.pendulum_hz[0],
            m.pendulum_hz[1],
            m.first_violin_hz[0],
            m.first_violin_hz[1],
        ]);
    }
    tables.push(tp);
    tables.push(tm);
    let inconsistent = "the thesis quotes the niobium normal ribbon's minimum as 1.2e-21 at 100 Hz (sec. 4.3.5) and 5.0e-21 at 130 Hz (sec. 4.4.6): the two papers disagree with each other";
    let rows: [(&str, &str, &str, f64, f64, &str); 10] = [
        (
            "noise-min-niobium-orthogonal",
            "4.3.5",
            "noise minimum of the niobium orthogonal ribbon, about 5e-21 m/rtHz at 130 Hz",
            5e-21,
            no.minimum.1,
            "factor 2: a minimum read off a log plot; see the summary",
        ),
        (
            "noise-min-niobium-ribbon",
            "4.3.5",
            "noise minimum of the niobium normal ribbon, 1.2e-21 m/rtHz at 100 Hz",
            1.2e-21,
            nr.minimum.1,
            inconsistent,
        ),
        (
            "noise-min-niobium-ribbon-4.4",
            "4.4.6",
            "noise minimum of the niobium normal ribbon, about 5.0e-21 m/rtHz at 130 Hz",
            5.0e-21,
            nr.minimum.1,
            inconsistent,
        ),
        (
            "noise-min-niobium-tube",
            "4.4.6",
            "noise minimum of the niobium tube, 1.4e-20 m/rtHz at 110 Hz",
            1.4e-20,
            nt.minimum.1,
            "factor 2: a minimum read off a log plot",
        ),
        (
            "noise-min-fused-silica-orthogonal",
            "4.3.5",
            "noise minimum of the fused-silica orthogonal ribbon, 1.5e-22 m/rtHz at 270 Hz",
            1.5e-22,
            fo.minimum.1,
            "factor 2: a minimum read off a log plot",
        ),
        (
            "noise-min-freq-niobium-orthogonal",
            "4.3.5",
            "frequency of the niobium orthogonal ribbon's minimum, 130 Hz",
            130.0,
            no.minimum.0,
            "20 %: read off a log plot",
        ),
        (
            "noise-min-freq-niobium-tube",
            "4.4.6",
            "frequency of the niobium tube's minimum, 110 Hz",
            110.0,
            nt.minimum.0,
            "20 %: read off a log plot",
        ),
        (
            "noise-min-freq-fused-silica-orthogonal",
            "4.3.5",
            "frequency of the fused-silica orthogonal ribbon's minimum, 270 Hz",
            270.0,
            fo.minimum.0,
            "20 %: read off a log plot",
        ),
        (
            "mean-peak-niobium-ribbon",
            "4.3.5",
            "average peak violin amplitude up to 5 kHz, niobium normal ribbon, 2.7e-16 m/rtHz",
            2.7e-16,
            nr.mean_peak(),
            "factor 2: the thesis does not say how peaks were sampled",
        ),
        (
            "mean-peak-fused-silica-ribbon",
            "4.3.5",
            "average peak violin amplitude up to 5 kHz, fused-silica normal ribbon, 8.6e-16 m/rtHz",
            8.6e-16,
            fr.mean_peak(),
            "factor 2: the thesis does not say how peaks were sampled",
        ),
    ];
    for (id, sec, text, tv, gv, note) in rows {
        let tol = if id.contains("freq") { 0.2 } else { 1.0 };
        claims.push(claim(
            id,
            sec,
            text,
            tv,
            gv,
            if id.contains("freq") { "Hz" } else { "m/rtHz" },
            Check::Relative(tol),
            note,
        ));
    }
    let ratio_rows: [(&str, &str, &str, f64, f64); 6] = [
        ("orthogonal-over-ribbon-min-niobium", "4.3.5", "orthogonal over normal ribbon noise minimum, niobium: a factor 4.2", 4.2, no.minimum.1 / nr.minimum.1),
        ("orthogonal-over-ribbon-min-fused-silica", "4.3.5", "orthogonal over normal ribbon noise minimum, fused silica: a factor 2.7", 2.7, fo.minimum.1 / fr.minimum.1),
        ("tube-over-ribbon-min-niobium", "4.4.6", "tube over normal ribbon noise minimum, niobium: a factor 2.8", 2.8, nt.minimum.1 / nr.minimum.1),
        ("orthogonal-peak-reduction-niobium-db", "4.3.5", "reduction of the average violin peak, niobium orthogonal ribbon: 22 dB", 22.0, db(nr.mean_peak() / no.mean_peak())),
        ("orthogonal-peak-reduction-fused-silica-db", "4.3.5", "reduction of the average violin peak, fused-silica orthogonal ribbon: 21 dB", 21.0, db(fr.mean_peak() / fo.mean_peak())),
        ("tube-fundamental-peak-reduction-db", "4.4.6", "reduction of the fundamental violin peak, niobium tube against the normal ribbon: 30 dB (7.0e-15 to 2.1e-16)", 30.0, db(nr.fundamental_peak() / nt.fundamental_peak())),
    ];
    for (id, sec, text, tv, gv) in ratio_rows {
        claims.push(claim(
            id,
            sec,
            text,
            tv,
            gv,
            if id.ends_with("-db") { "dB" } else { "ratio" },
            Check::Relative(0.35),
            "35 %: ratios of values read off log plots; see the summary for the physics behind a larger difference",
        ));
    }
    // "at the cost of about 2.4x more noise above 60 Hz" (niobium
    // orthogonal and tube against the normal ribbon, 60-200 Hz)
    let worst = |a: &NoiseSummary, b: &NoiseSummary| {
        log_points(60.0, 0.95 * b.first_violin_hz[0].min(200.0), 60)
            .iter()
            .map(|&f| a.asd_at(f) / b.asd_at(f))
            .fold(0.0, f64::max)
    };
    claims.push(claim(
        "orthogonal-cost-above-60hz-niobium",
        "4.3.6",
        "the orthogonal ribbon costs at most a factor 2.4 in noise above 60 Hz (niobium)",
        2.4,
        worst(no, nr),
        "ratio",
        Check::Relative(0.35),
        "largest orthogonal / normal ASD ratio from 60 Hz to just below the first violin mode (at most 200 Hz)",
    ));
    claims.push(claim(
        "tube-cost-above-60hz-niobium",
        "4.4.7",
        "the tube costs about a factor 2.4 more pendulum-mode noise above 60 Hz",
        2.4,
        worst(nt, nr),
        "ratio",
        Check::Relative(0.35),
        "largest tube / normal ASD ratio from 60 Hz to just below the first violin mode",
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 20 mm bar stands for the infinitely stiff one: a 50 mm bar
    /// changes the dilution by less than 1e-6.
    #[test]
    fn stiff_bar_is_converged() {
        let db = MaterialDb::embedded();
        let c = BarCase {
            id: "fs",
            fig: "",
            material: db.get("fused-silica").unwrap().clone(),
            mass_kg: 30.0,
            width: 5.5e-3,
            flexure_thickness: 100e-6,
        };
        let (a, b) = (
            c.dilution(2e-3, STIFF_BAR).unwrap(),
            c.dilution(2e-3, 50e-3).unwrap(),
        );
        assert!((a / b - 1.0).abs() < 1e-6, "{a} {b}");
    }
}
