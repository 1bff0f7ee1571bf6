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
//! Frame: x along the beam (L), y horizontal transverse (T), z vertical up
//! (V); roll about x (R), pitch about y (P), yaw about z (Y).

use super::mode_rows::{mode_groups, mode_row};
pub use super::mode_rows::{ModeGroup, ModeRow};
use super::{num, warn};
use crate::output::OutDir;
use crate::plot::{LogLogPlot, Scale};
use anyhow::{Context, Result};
use gwsus::assembly::response::log_space;
use gwsus::assembly::{Anchor, Assembly, Mode, NoiseSpectrum, Readout};
use gwsus::model::assembly::{apply_overrides, load_model_with_sets, ModelFile, AIGO_TOML};
use gwsus::noise::pendulum::SimpleSuspension;
use gwsus::section::Profile;
use serde::Serialize;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Highest mode frequency of the report, Hz.
pub const FMAX_HZ: f64 = 5000.0;
/// Frequency of the spot-offset study (thesis fig. 6.4), Hz.
pub const SPOT_FREQUENCY_HZ: f64 = 100.0;
/// Largest spot offset of the study, m (the thesis discusses 5 mm; the
/// study spans twice that on either side).
pub const SPOT_RANGE_M: f64 = 0.010;
/// Offset of the fig. 6.5 spectra, m.
pub const SPOT_SPECTRA_OFFSET_M: f64 = 0.005;
/// Tilt of the beam towards +z for the vertical-coupling trace, rad: a
/// 0.1 % coupling of vertical motion into the readout, as in thesis
/// fig. 6.3 ("0.1% coupling from suspension thermal noise in the vertical
/// direction"; sec. 2.5).
pub const BEAM_TILT_RAD: f64 = 1e-3;
/// Frequencies of the noise table, Hz.
pub const NOISE_TABLE_HZ: [f64; 3] = [10.0, 100.0, 1000.0];

/// The model, as the report saw it.
#[derive(Serialize, Debug, Clone)]
pub struct ModelInfo {
    /// `[model] name`.
    pub name: String,
    /// The file path, or "embedded AIGO model", with any `--set`.
    pub source: String,
    /// `"exact"` (distributed-mass elements) or `"massless"`.
    pub elements: String,
    /// Temperature, K.
    pub temperature_k: f64,
    /// Bodies: name and mass.
    pub bodies: Vec<BodyInfo>,
    /// The readout, if the model has one.
    pub readout: Option<ReadoutInfo>,
}

/// A body.
#[derive(Serialize, Debug, Clone)]
pub struct BodyInfo {
    /// Name.
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
}

/// The laser spot.
#[derive(Serialize, Debug, Clone)]
pub struct ReadoutInfo {
    /// Body the spot is on.
    pub body: String,
    /// Spot, offset from the body's centre of mass, m (x, y, z).
    pub spot_m: [f64; 3],
    /// Beam direction (unit vector).
    pub beam: [f64; 3],
}

/// One section of one element at equilibrium.
#[derive(Serialize, Debug, Clone)]
pub struct SectionLoad {
    /// Element name (`ribbon-1` ... for mirrored elements).
    pub element: String,
    /// Section number from the top, from 1.
    pub section: usize,
    /// Material.
    pub material: String,
    /// Tension of the element, N.
    pub tension_n: f64,
    /// Cross-section area, m^2.
    pub area_m2: f64,
    /// Stress, Pa.
    pub stress_pa: f64,
    /// Breaking strength, Pa.
    pub breaking_strength_pa: f64,
    /// Working stress (a fraction of the breaking strength), Pa.
    pub working_stress_pa: f64,
    /// Breaking strength / stress.
    pub safety_factor: f64,
    /// Stress above the working stress.
    pub above_working_stress: bool,
}

/// The named low modes: the first body mode along each coordinate, the
/// first violin (bending) and torsion modes of the members.
#[derive(Serialize, Debug, Clone, Default)]
pub struct KeyModes {
    /// Longitudinal pendulum (x), Hz.
    pub pendulum_x_hz: Option<f64>,
    /// Transverse pendulum (y), Hz.
    pub pendulum_y_hz: Option<f64>,
    /// Bounce (z), Hz.
    pub bounce_hz: Option<f64>,
    /// Roll (about x), Hz.
    pub roll_hz: Option<f64>,
    /// Pitch (about y), Hz.
    pub pitch_hz: Option<f64>,
    /// Yaw (about z), Hz.
    pub yaw_hz: Option<f64>,
    /// First bending (violin) mode of a member, Hz.
    pub first_violin_hz: Option<f64>,
    /// Its direction (bending plane x or y).
    pub first_violin_direction: Option<String>,
    /// Modes in the first violin group.
    pub first_violin_group_size: Option<usize>,
    /// First torsion mode of a member, Hz.
    pub first_torsion_hz: Option<f64>,
}

/// The modes.
#[derive(Serialize, Debug, Clone)]
pub struct ModesSection {
    /// Upper frequency of the search, Hz.
    pub fmax_hz: f64,
    /// Number of modes below `fmax_hz` (the Wittrick-Williams count).
    pub count: usize,
    /// The named low modes.
    pub key: KeyModes,
    /// Near-degenerate groups.
    pub groups: Vec<ModeGroup>,
    /// Every mode.
    pub list: Vec<ModeRow>,
}

/// The chapter-2 closed forms for a single body on N identical uniform
/// vertical elements (thesis sec. 2.3), where they apply.
#[derive(Serialize, Debug, Clone)]
pub struct ClosedForms {
    /// Number of elements.
    pub n_elements: usize,
    /// Element length, m.
    pub length_m: f64,
    /// sqrt(g / L) / 2 pi, Hz.
    pub pendulum_sqrt_g_over_l_hz: f64,
    /// sqrt((m g / L + k_el) / m) / 2 pi with the eq. 2.13 dilution, Hz.
    pub pendulum_hz: f64,
    /// sqrt(N E A / (L m)) / 2 pi, Hz.
    pub bounce_hz: f64,
    /// First violin mode, eq. 2.3, Hz.
    pub first_violin_hz: f64,
    /// Bending length sqrt(E I / T) / L along x (the pendulum's bending
    /// correction is of this order).
    pub bending_length_over_l: f64,
}

/// One term of a noise breakdown at one frequency.
#[derive(Serialize, Debug, Clone)]
pub struct Term {
    /// Element, mechanism or motion.
    pub name: String,
    /// ASD, m/sqrt(Hz).
    pub asd: f64,
}

/// Thermal noise at the readout at one frequency, ASD in m/sqrt(Hz).
#[derive(Serialize, Debug, Clone)]
pub struct NoiseRow {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Total (FDT on D(w)).
    pub total: f64,
    /// By element and spring: (name, ASD).
    pub by_element: Vec<Term>,
    /// By mechanism: bulk, surface, thermoelastic.
    pub by_mechanism: Vec<Term>,
    /// By motion: bending, stretch, torsion (and spring).
    pub by_motion: Vec<Term>,
    /// Total with the beam tilted by [`BEAM_TILT_RAD`] towards +z (0.1 %
    /// vertical coupling, thesis fig. 6.3).
    pub total_beam_tilt_1mrad: Option<f64>,
    /// Chapter-2 eq. 2.18 as in the simple report (eq. 2.13 dilution).
    pub eq_2_18: Option<f64>,
    /// Eq. 2.18 with both ends of each element bending: the elements are
    /// clamped to a body that does not turn at this frequency, which doubles
    /// the dilution (sqrt(2) in amplitude).
    pub eq_2_18_both_ends: Option<f64>,
    /// `eq_2_18_both_ends` times the string factor of the elements' own mass
    /// (approach to the first violin mode, see docs/report.md).
    pub eq_2_18_with_wire_mass: Option<f64>,
}

/// One point of the spot-offset study.
#[derive(Serialize, Debug, Clone)]
pub struct SpotPoint {
    /// Offset of the spot from the model's spot, m.
    pub offset_m: f64,
    /// Thermal-noise ASD at the study frequency, m/sqrt(Hz).
    pub asd: f64,
}

/// The spot-offset study of thesis figs. 6.4-6.5.
#[derive(Serialize, Debug, Clone)]
pub struct SpotStudy {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Noise with the model's spot.
    pub centred_asd: f64,
    /// Spot moved vertically (along z): couples pitch.
    pub vertical: Vec<SpotPoint>,
    /// Spot moved horizontally (along y): couples yaw.
    pub horizontal: Vec<SpotPoint>,
    /// Noise ratio at +5 mm vertical offset.
    pub ratio_vertical_5mm: f64,
    /// Noise ratio at +5 mm horizontal offset.
    pub ratio_horizontal_5mm: f64,
}

/// Transfer functions at the noise-table frequencies (magnitudes).
#[derive(Serialize, Debug, Clone)]
pub struct TransferRow {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// |readout / force along x at the readout body's centre of mass|, m/N.
    pub force_x_m_per_n: f64,
    /// |readout / ground displacement along x|, m/m (None if nothing
    /// touches ground).
    pub ground_x: Option<f64>,
}

/// Everything the assembly report shows.
#[derive(Serialize, Debug, Clone)]
pub struct AssemblyReport {
    /// Always `"assembly"` (the chapter-2 report has no `kind`).
    pub kind: String,
    /// The model.
    pub model: ModelInfo,
    /// Equilibrium: one row per section of each element.
    pub equilibrium: Vec<SectionLoad>,
    /// Warnings (stress above working stress, ...).
    pub warnings: Vec<String>,
    /// Modes to 5 kHz.
    pub modes: ModesSection,
    /// Chapter-2 closed forms (a single body on identical vertical
    /// uniform elements), or None.
    pub closed_form: Option<ClosedForms>,
    /// Thermal noise at 10, 100, 1000 Hz (None without a readout).
    pub noise: Option<Vec<NoiseRow>>,
    /// Transfer functions at the same frequencies.
    pub transfer: Option<Vec<TransferRow>>,
    /// Spot-offset study.
    pub spot_study: Option<SpotStudy>,
    /// Files written.
    pub files: Vec<String>,
}

/// Load an assembly model for the report with its `--set` overrides.
/// Returns the assembly, the final model text and its source name.
pub fn load(text: &str, source: &str, sets: &[String]) -> Result<(Assembly, String, String)> {
    let pairs = gwsus::model::overrides::parse_sets(sets).with_context(|| source.to_string())?;
    let loaded = load_model_with_sets(text, &pairs).with_context(|| source.to_string())?;
    crate::output::print_warnings(source, &loaded.materials.warnings());
    let asm = loaded.assembly;
    let text = apply_overrides(text, &pairs).with_context(|| source.to_string())?;
    let source = if sets.is_empty() {
        source.to_string()
    } else {
        format!("{source} with --set {}", sets.join(" "))
    };
    Ok((asm, text, source))
}

fn modes_section(modes: &[Mode]) -> ModesSection {
    let list: Vec<ModeRow> = modes.iter().map(mode_row).collect();
    let groups = mode_groups(&list);
    let body_mode = |dir: &str| {
        list.iter()
            .find(|m| m.motion == "body" && m.direction == dir)
            .map(|m| m.frequency_hz)
    };
    let violin = list.iter().find(|m| m.motion == "bending");
    let key = KeyModes {
        pendulum_x_hz: body_mode("x"),
        pendulum_y_hz: body_mode("y"),
        bounce_hz: body_mode("z"),
        roll_hz: body_mode("rx"),
        pitch_hz: body_mode("ry"),
        yaw_hz: body_mode("rz"),
        first_violin_hz: violin.map(|m| m.frequency_hz),
        first_violin_direction: violin.map(|m| m.direction.clone()),
        first_violin_group_size: violin.map(|v| match v.group {
            Some(g) => groups.iter().find(|x| x.group == g).map_or(1, |x| x.count),
            None => 1,
        }),
        first_torsion_hz: list
            .iter()
            .find(|m| m.motion == "torsion")
            .map(|m| m.frequency_hz),
    };
    ModesSection {
        fmax_hz: FMAX_HZ,
        count: list.len(),
        key,
        groups,
        list,
    }
}

/// The chapter-2 suspension equivalent to the assembly: one body on N
/// identical, uniform, vertical elements at one temperature, ribbons thin
/// along x (or round sections). None otherwise.
fn simple_suspension(asm: &Assembly, text: &str) -> Option<SimpleSuspension> {
    if asm.bodies.len() != 1 || asm.members.is_empty() || !asm.springs.is_empty() {
        return None;
    }
    let file = ModelFile::parse(text).ok()?;
    let first = file.element.first()?;
    let sec = first.section.first()?;
    if file.element.iter().any(|e| e.section.len() != 1) {
        return None;
    }
    let (profile, angle) = sec.profile().ok()?;
    for e in &file.element {
        let (p, a) = e.section[0].profile().ok()?;
        if p != profile
            || (a - angle).abs() > 1e-12
            || e.section[0].material != sec.material
            || (e.section[0].length.si - sec.length.si).abs() > 1e-12 * sec.length.si
        {
            return None;
        }
    }
    if matches!(profile, Profile::Rectangle { .. }) && angle.abs() > 1e-12 {
        return None;
    }
    // vertical members of the section length
    let body = &asm.bodies[0];
    let global = |a: &gwsus::assembly::Attachment| match a.anchor {
        Anchor::Ground => a.offset_m,
        Anchor::Body(b) => {
            let p = asm.bodies[b].position_m;
            [
                p[0] + a.offset_m[0],
                p[1] + a.offset_m[1],
                p[2] + a.offset_m[2],
            ]
        }
    };
    let temp = asm.temperature_k;
    for m in &asm.members {
        let (t, b) = (global(&m.top), global(&m.bottom));
        let len = t[2] - b[2];
        if (t[0] - b[0]).abs() > 1e-9
            || (t[1] - b[1]).abs() > 1e-9
            || (len - sec.length.si).abs() > 1e-6 * len.abs()
            || m.temperature_k.is_some_and(|x| (x - temp).abs() > 1e-9)
        {
            return None;
        }
    }
    let material = gwsus::material::MaterialDb::embedded()
        .with_overrides(&file.material)
        .ok()?
        .get_at(&sec.material, temp)
        .ok()?
        .clone();
    Some(SimpleSuspension {
        material,
        profile,
        n_elements: asm.members.len(),
        mass_kg: body.mass_kg,
        length_m: sec.length.si,
        temperature_k: temp,
    })
}

/// The factor by which the elements' own mass raises the pendulum-regime
/// noise power below the first violin mode: a string driven at its lower
/// end takes the shape X sin(kz)/sin(kL) (k = pi f / f_1, thesis eq. 2.3),
/// and the bending loss, concentrated at the clamps, goes with the sum of
/// the squared end slopes, (kL)^2 (1 + cos^2 kL) / (2 sin^2 kL) times the
/// static value 2 (X/L)^2. None at or above the first violin mode.
pub fn wire_mass_factor(frequency_hz: f64, first_violin_hz: f64) -> Option<f64> {
    let kl = PI * frequency_hz / first_violin_hz;
    (kl < 0.95 * PI)
        .then(|| kl * kl * (1.0 + kl.cos().powi(2)) / (2.0 * kl.sin().powi(2)).max(1e-300))
}

fn closed_forms(s: &SimpleSuspension) -> ClosedForms {
    let g = gwsus::constants::G_N;
    let ei = s.material.youngs_modulus_pa
        * s.profile
            .second_moment(gwsus::section::BendDir::AcrossThickness);
    ClosedForms {
        n_elements: s.n_elements,
        length_m: s.length_m,
        pendulum_sqrt_g_over_l_hz: (g / s.length_m).sqrt() / (2.0 * PI),
        pendulum_hz: s.pendulum_frequency_hz(),
        bounce_hz: s.bounce_frequency_hz(),
        first_violin_hz: s.violin_frequency_hz(1),
        bending_length_over_l: (ei / s.tension_n()).sqrt() / s.length_m,
    }
}

fn noise_at(
    spec: &NoiseSpectrum,
    i: usize,
    simple: Option<&SimpleSuspension>,
    violin_hz: Option<f64>,
) -> NoiseRow {
    let f = spec.frequency_hz[i];
    let pick = |v: &[gwsus::assembly::NoiseTerm]| -> Vec<Term> {
        v.iter()
            .map(|t| Term {
                name: t.name.clone(),
                asd: t.asd[i],
            })
            .collect()
    };
    // the pendulum regime: below the first violin mode
    let pendulum_regime = violin_hz.is_some_and(|fv| f < 0.9 * fv);
    let eq = simple
        .filter(|_| pendulum_regime)
        .map(|s| s.x_psd_high_frequency(f).sqrt());
    let both = eq.map(|v| v * 2f64.sqrt());
    let with_mass = both.and_then(|v| {
        violin_hz
            .and_then(|fv| wire_mass_factor(f, fv))
            .map(|r| v * r.sqrt())
    });
    NoiseRow {
        frequency_hz: f,
        total: spec.total[i],
        by_element: pick(&spec.by_element),
        by_mechanism: pick(&spec.by_mechanism),
        by_motion: pick(&spec.by_motion),
        total_beam_tilt_1mrad: None,
        eq_2_18: eq,
        eq_2_18_both_ends: both,
        eq_2_18_with_wire_mass: with_mass,
    }
}

/// The model's readout with the spot moved by `delta` (m).
fn spot_moved(r: &Readout, delta: [f64; 3]) -> Readout {
    Readout {
        spot_m: std::array::from_fn(|i| r.spot_m[i] + delta[i]),
        ..r.clone()
    }
}

/// The model's readout with the beam tilted by `tilt` rad towards +z.
fn beam_tilted(r: &Readout, tilt: f64) -> Readout {
    let base = r.beam;
    let b = [base[0], base[1], base[2] + tilt * base[0].hypot(base[1])];
    let norm = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
    Readout {
        beam: b.map(|v| v / norm),
        ..r.clone()
    }
}

/// Total noise with the beam tilted by `tilt` rad towards +z.
fn noise_with_tilt(asm: &Assembly, r: &Readout, tilt: f64, freqs: &[f64]) -> Result<Vec<f64>> {
    let mut out = asm.thermal_noise_total_for(&[beam_tilted(r, tilt)], freqs)?;
    Ok(out.remove(0))
}

/// Spectra and tables that go to files but not into report.json.
pub struct Curves {
    /// Noise spectrum on the plot grid.
    pub noise: Option<NoiseSpectrum>,
    /// Frequencies of the transfer functions, Hz.
    pub tf_freqs: Vec<f64>,
    /// Force along x -> readout.
    pub tf_force: Vec<num_complex::Complex64>,
    /// Ground along x -> readout.
    pub tf_ground: Option<Vec<num_complex::Complex64>>,
    /// Total with the beam tilted by [`BEAM_TILT_RAD`], on the noise grid.
    pub tilted: Option<Vec<f64>>,
    /// Closed-form eq. 2.18 (both ends) on the noise grid.
    pub closed_form: Option<Vec<f64>>,
    /// Frequencies of the fig. 6.5 spectra.
    pub spot_freqs: Vec<f64>,
    /// Centred, +5 mm vertical, +5 mm horizontal.
    pub spot_spectra: Option<[Vec<f64>; 3]>,
}

/// Compute the assembly report.
pub fn compute(
    asm: &mut Assembly,
    text: &str,
    source: &str,
    elements: &str,
) -> Result<(AssemblyReport, Curves)> {
    let eq = asm.equilibrium().clone();
    let mut equilibrium = Vec::new();
    for (m, load) in asm.members.iter().zip(&eq.members) {
        for (k, (s, r)) in load.sections.iter().zip(&m.ratings).enumerate() {
            equilibrium.push(SectionLoad {
                element: load.name.clone(),
                section: k + 1,
                material: s.material.clone(),
                tension_n: load.tension_n,
                area_m2: r.area_m2,
                stress_pa: s.stress_pa,
                breaking_strength_pa: r.breaking_strength_pa,
                working_stress_pa: r.working_stress_pa,
                safety_factor: s.safety_factor,
                above_working_stress: s.above_working_stress,
            });
        }
    }
    let modes = asm
        .modes(FMAX_HZ)
        .with_context(|| format!("model {source}: modes"))?;
    let modes = modes_section(&modes);
    let simple = simple_suspension(asm, text);
    let closed_form = simple.as_ref().map(closed_forms);
    // the string factor uses the eq. 2.3 violin frequency (independent of
    // the exact modes)
    let violin = closed_form.as_ref().map(|c| c.first_violin_hz);
    let readout = asm.readout.as_ref().map(|r| ReadoutInfo {
        body: asm.bodies[r.body].name.clone(),
        spot_m: r.spot_m,
        beam: r.beam,
    });
    let model = ModelInfo {
        name: asm.name.clone(),
        source: source.to_string(),
        elements: elements.to_string(),
        temperature_k: asm.temperature_k,
        bodies: asm
            .bodies
            .iter()
            .map(|b| BodyInfo {
                name: b.name.clone(),
                mass_kg: b.mass_kg,
            })
            .collect(),
        readout,
    };
    let mut warnings = eq.warnings.clone();
    let mut curves = Curves {
        noise: None,
        tf_freqs: Vec::new(),
        tf_force: Vec::new(),
        tf_ground: None,
        tilted: None,
        closed_form: None,
        spot_freqs: Vec::new(),
        spot_spectra: None,
    };
    let (mut noise, mut transfer, mut spot_study) = (None, None, None);
    if let Some(r) = asm.readout.clone() {
        let ctx = |what: &str| format!("model {source}: {what}");
        let table = asm
            .thermal_noise(&NOISE_TABLE_HZ)
            .with_context(|| ctx("thermal noise"))?;
        // eq. 2.18 is the noise of x alone: a spot at the centre-of-mass
        // height and on the axis, the beam along x
        let on_axis = r.spot_m[1].abs() < 1e-9
            && r.spot_m[2].abs() < 1e-9
            && r.beam[1].abs() < 1e-9
            && r.beam[2].abs() < 1e-9;
        let simple = simple.as_ref().filter(|_| on_axis);
        let tilted = noise_with_tilt(asm, &r, BEAM_TILT_RAD, &NOISE_TABLE_HZ)?;
        noise = Some(
            (0..NOISE_TABLE_HZ.len())
                .map(|i| NoiseRow {
                    total_beam_tilt_1mrad: Some(tilted[i]),
                    ..noise_at(&table, i, simple, violin)
                })
                .collect(),
        );
        let grid = log_space(1.0, FMAX_HZ, 2000);
        let spec = asm
            .thermal_noise(&grid)
            .with_context(|| ctx("thermal noise"))?;
        curves.closed_form = simple.map(|s| {
            grid.iter()
                .map(|&f| (2.0 * s.x_psd_high_frequency(f)).sqrt())
                .collect()
        });
        curves.tilted = Some(noise_with_tilt(asm, &r, BEAM_TILT_RAD, &grid)?);
        curves.noise = Some(spec);
        // transfer functions
        let body = asm.bodies[r.body].name.clone();
        let force = asm.parse_drive(&format!("{body}.L"))?;
        let probe = asm.parse_probe("readout")?;
        curves.tf_freqs = log_space(0.1, FMAX_HZ, 2000);
        // the force and the ground drive from one factorisation per frequency
        let mut drives = vec![force];
        if asm.touches_ground() {
            drives.push(asm.parse_drive("ground.L")?);
        }
        let mut on_grid = asm
            .transfer_many(&drives, &probe, &curves.tf_freqs)
            .with_context(|| ctx("transfer function"))?
            .into_iter();
        let mut on_table = asm
            .transfer_many(&drives, &probe, &NOISE_TABLE_HZ)?
            .into_iter();
        curves.tf_force = on_grid.next().unwrap_or_default();
        curves.tf_ground = on_grid.next();
        let tf_f = on_table.next().unwrap_or_default();
        let tf_g = on_table.next();
        transfer = Some(
            NOISE_TABLE_HZ
                .iter()
                .enumerate()
                .map(|(i, &f)| TransferRow {
                    frequency_hz: f,
                    force_x_m_per_n: tf_f[i].norm(),
                    ground_x: tf_g.as_ref().map(|g| g[i].norm()),
                })
                .collect(),
        );
        // spot study (thesis figs. 6.4-6.5): offsets along z and y
        let f0 = [SPOT_FREQUENCY_HZ];
        let n = 41;
        let offsets: Vec<f64> = (0..n)
            .map(|i| -SPOT_RANGE_M + 2.0 * SPOT_RANGE_M * i as f64 / (n - 1) as f64)
            .collect();
        let d5 = SPOT_SPECTRA_OFFSET_M;
        let (v5r, h5r) = (
            spot_moved(&r, [0.0, 0.0, d5]),
            spot_moved(&r, [0.0, d5, 0.0]),
        );
        // every spot of the study at f0 from one factorisation: the model's,
        // the vertical then the horizontal offsets, the two 5 mm ones
        let mut spots = vec![r.clone()];
        for axis in [2, 1] {
            spots.extend(offsets.iter().map(|&d| {
                let mut delta = [0.0; 3];
                delta[axis] = d;
                spot_moved(&r, delta)
            }));
        }
        spots.extend([v5r.clone(), h5r.clone()]);
        let at = asm.thermal_noise_total_for(&spots, &f0)?;
        let points = |k0: usize| -> Vec<SpotPoint> {
            offsets
                .iter()
                .enumerate()
                .map(|(i, &d)| SpotPoint {
                    offset_m: d,
                    asd: at[k0 + i][0],
                })
                .collect()
        };
        let centred = at[0][0];
        let vertical = points(1);
        let horizontal = points(1 + n);
        let (v5, h5) = (at[1 + 2 * n][0], at[2 + 2 * n][0]);
        curves.spot_freqs = log_space(1.0, 1000.0, 600);
        let sf = curves.spot_freqs.clone();
        let [c, v, h]: [Vec<f64>; 3] = asm
            .thermal_noise_total_for(&[r.clone(), v5r, h5r], &sf)?
            .try_into()
            .map_err(|_| anyhow::anyhow!("three spot spectra"))?;
        curves.spot_spectra = Some([c, v, h]);
        spot_study = Some(SpotStudy {
            frequency_hz: SPOT_FREQUENCY_HZ,
            centred_asd: centred,
            vertical,
            horizontal,
            ratio_vertical_5mm: v5 / centred,
            ratio_horizontal_5mm: h5 / centred,
        });
    } else {
        warnings.push(
            "the model has no [readout]: no thermal noise, transfer functions or spot study".into(),
        );
    }
    for s in &equilibrium {
        if s.safety_factor < 1.0 {
            warnings.push(format!(
                "{} section {}: stress {} MPa is above the breaking strength {} MPa of {}: the element would break",
                s.element,
                s.section,
                num(s.stress_pa / 1e6),
                num(s.breaking_strength_pa / 1e6),
                s.material
            ));
        } else if s.above_working_stress
            && !warnings
                .iter()
                .any(|w| w.contains(&s.element) && w.contains("working"))
        {
            warnings.push(format!(
                "{} section {}: stress {} MPa above the working stress {} MPa of {}",
                s.element,
                s.section,
                num(s.stress_pa / 1e6),
                num(s.working_stress_pa / 1e6),
                s.material
            ));
        }
    }
    Ok((
        AssemblyReport {
            kind: "assembly".into(),
            model,
            equilibrium,
            warnings,
            modes,
            closed_form,
            noise,
            transfer,
            spot_study,
            files: Vec::new(),
        },
        curves,
    ))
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
    println!("gwsus report: {} ({})", r.model.name, r.model.source);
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
    if let Some(noise) = &r.noise {
        println!("\nThermal noise at the readout, m/sqrt(Hz) (FDT on D(w); eq. 2.18 cross-check)");
        println!(
            "  {:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>12}",
            "f (Hz)", "total", "bulk", "surface", "thermoel.", "eq. 2.18", "+wire mass"
        );
        for n in noise {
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
pub fn write_files(r: &AssemblyReport, c: &Curves, out: &mut OutDir) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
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
    if let Some(s) = &c.noise {
        let terms: Vec<&gwsus::assembly::NoiseTerm> = s
            .by_element
            .iter()
            .chain(&s.by_mechanism)
            .chain(&s.by_motion)
            .collect();
        let mut csv = String::from("frequency_hz,total");
        for (k, t) in terms.iter().enumerate() {
            let kind = if k < s.by_element.len() {
                "element"
            } else if k < s.by_element.len() + s.by_mechanism.len() {
                "mechanism"
            } else {
                "motion"
            };
            write!(csv, ",{kind}_{}", t.name)?;
        }
        csv.push_str(",total_beam_tilt_1mrad,eq_2_18_both_ends\n");
        for i in 0..s.frequency_hz.len() {
            write!(csv, "{:.9e},{:.9e}", s.frequency_hz[i], s.total[i])?;
            for t in &terms {
                write!(csv, ",{:.9e}", t.asd[i])?;
            }
            writeln!(
                csv,
                ",{},{}",
                csv_opt(c.tilted.as_ref().map(|v| v[i])),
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
        .series("total (FDT, exact elements)", pts(&s.total));
        for t in s.by_mechanism.iter().chain(&s.by_motion) {
            if t.asd.iter().any(|v| *v > 0.0) {
                plot = plot.series(t.name.clone(), pts(&t.asd));
            }
        }
        if let Some(cf) = &c.closed_form {
            plot = plot.series("eq. 2.18, both ends bending (ch. 2)", pts(cf));
        }
        if let Some(t) = &c.tilted {
            plot = plot.series(
                "total, beam tilted 1 mrad (0.1 % vertical, fig. 6.3)",
                pts(t),
            );
        }
        files.extend(plot.write_all(out, "noise")?);
        let mut plot = LogLogPlot::new(
            format!("Thermal noise by element: {}", r.model.name),
            "frequency (Hz)",
            "displacement along the beam (m/sqrt(Hz))",
        )
        .series("total", pts(&s.total));
        for t in s.by_element.iter().take(7) {
            plot = plot.series(t.name.clone(), pts(&t.asd));
        }
        files.extend(plot.write_all(out, "noise_by_element")?);
    }
    // transfer functions
    if !c.tf_force.is_empty() {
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
        files.extend(plot.write_all(out, "transfer")?);
    }
    // spot study
    if let (Some(s), Some(sp)) = (&r.spot_study, &c.spot_spectra) {
        let mut csv = String::from("offset_m,vertical_z_m_per_rthz,horizontal_y_m_per_rthz\n");
        for (v, h) in s.vertical.iter().zip(&s.horizontal) {
            writeln!(csv, "{:.6e},{:.9e},{:.9e}", v.offset_m, v.asd, h.asd)?;
        }
        write("spot_offset.csv", &csv, &mut files, out)?;
        files.extend(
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
            )
            .write_all(out, "spot_offset")?,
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
            LogLogPlot::new(
                "Thermal noise, centred and offset spot (thesis fig. 6.5)",
                "frequency (Hz)",
                "displacement along the beam (m/sqrt(Hz))",
            )
            .series("centred", pts(&sp[0]))
            .series(format!("{mm} mm vertical (z)"), pts(&sp[1]))
            .series(format!("{mm} mm horizontal (y)"), pts(&sp[2]))
            .write_all(out, "spot_spectra")?,
        );
    }
    write("summary.md", &summary(r)?, &mut files, out)?;
    Ok(files)
}

fn summary(r: &AssemblyReport) -> Result<String> {
    let mut md = String::new();
    writeln!(md, "# gwsus report: {}\n", r.model.name)?;
    writeln!(
        md,
        "Model: {} ({} elements, {} K). Frame: x along the beam (L), y transverse (T), z vertical up (V); roll about x (R), pitch about y (P), yaw about z (Y).\n",
        r.model.source, r.model.elements, r.model.temperature_k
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
    if let Some(noise) = &r.noise {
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
        for n in noise {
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
    if let Some(t) = &r.transfer {
        writeln!(
            md,
            "\n## Transfer functions (`transfer.csv`, `transfer.svg`)\n"
        )?;
        writeln!(
            md,
            "| f (Hz) | force x -> readout (m/N) | ground x -> readout (m/m) |\n| --- | --- | --- |"
        )?;
        for row in t {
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

/// Run the assembly report on model text.
pub fn run(text: &str, source: &str, sets: &[String], out: &Path, json: bool) -> Result<()> {
    let (mut asm, final_text, source) = load(text, source, sets)?;
    let elements = if asm.members.iter().any(|m| m.element.mass() > 0.0) {
        "exact"
    } else {
        "massless"
    };
    let (mut report, curves) = compute(&mut asm, &final_text, &source, elements)?;
    for w in &report.warnings {
        warn(w);
    }
    let mut dir = OutDir::create(out, "report")?;
    let files = write_files(&report, &curves, &mut dir)?;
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
