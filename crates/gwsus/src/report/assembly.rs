//! The report of a 6-DOF [`Assembly`] (`gwsus report` on an assembly model,
//! docs/report.md): equilibrium loads, the modes to 5 kHz with the named
//! low modes, the chapter-2 closed forms where the assembly is a single
//! body on identical vertical elements (thesis sec. 2.3), suspension
//! thermal noise at the readout with its breakdown and the eq. 2.18
//! cross-checks (with the wire-mass factor), transfer functions, the
//! beam-tilt trace (thesis fig. 6.3) and the spot-offset study (thesis
//! figs. 6.4-6.5).
//!
//! [`compute`] gives the typed [`AssemblyReport`] (what `report.json`
//! holds); [`curves`] gives the spectra that go to the CSV files and plots
//! but not into the JSON. Both take a typed [`Assembly`] (from
//! [`Assembly::builder`] or a model file through [`crate::model::assembly`])
//! and change nothing in it: the tilt and spot studies take the readout as
//! an argument ([`noise_with_tilt`], [`spot_study`]).
//!
//! Frame: x along the beam (L), y horizontal transverse (T), z vertical up
//! (V); roll about x (R), pitch about y (P), yaw about z (Y).
//!
//! JSON (`gwsus report --json`, `report.json`): the [`AssemblyReport`]
//! struct, `{kind: "assembly", model: {name, source, elements,
//! temperature_k, bodies: [{name, mass_kg}], readout: {body, spot_m, beam}},
//! equilibrium: [SectionLoad], warnings, modes: {fmax_hz, count, key:
//! KeyModes, groups, list}, closed_form: ClosedForms | null, noise:
//! NoiseColumns | null, transfer: TransferColumns | null, spot_study:
//! SpotStudy | null, files}`. The spectra are column arrays, one entry per
//! frequency (docs/conventions.md): [`NoiseColumns`] has the shape of
//! `gwsus noise --json`; [`NoiseColumns::rows`] and
//! [`TransferColumns::rows`] give the table rows the CLI prints.

use crate::assembly::response::log_space;
use crate::assembly::{Anchor, Assembly, AssemblyError, Attachment, Mode, NoiseSpectrum, Readout};
use crate::modes::{Direction, ModeMotion};
use crate::noise::pendulum::SimpleSuspension;
use crate::report::format_number as num;
use crate::report::mode_table::{mode_groups, mode_row, ModeGroup, ModeRow};
use crate::section::{BendDir, Profile};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Highest mode frequency of the report, Hz.
pub const FMAX_HZ: f64 = 5000.0;
/// Frequency of the spot-offset study (thesis fig. 6.4), Hz.
pub const SPOT_FREQUENCY_HZ: f64 = 100.0;
/// Largest spot offset of the study, m (the thesis discusses 5 mm; the
/// study spans twice that on either side).
pub const SPOT_RANGE_M: f64 = 0.010;
/// Number of offsets of the spot study along each axis, from
/// -[`SPOT_RANGE_M`] to +[`SPOT_RANGE_M`].
pub const SPOT_POINTS: usize = 41;
/// Offset of the fig. 6.5 spectra, m.
pub const SPOT_SPECTRA_OFFSET_M: f64 = 0.005;
/// Tilt of the beam towards +z for the vertical-coupling trace, rad: a
/// 0.1 % coupling of vertical motion into the readout, as in thesis
/// fig. 6.3 ("0.1% coupling from suspension thermal noise in the vertical
/// direction"; sec. 2.5).
pub const BEAM_TILT_RAD: f64 = 1e-3;
/// Frequencies of the noise and transfer tables, Hz.
pub const NOISE_TABLE_HZ: [f64; 3] = [10.0, 100.0, 1000.0];

/// Why an assembly report could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReportError {
    /// A step of the report failed on the model named `model` (its source,
    /// as given to [`compute`]).
    #[error("model {model}: {step}")]
    Step {
        /// the model's source name
        model: String,
        /// the step: `modes`, `thermal noise` or `transfer function`
        step: &'static str,
        /// the assembly's error
        #[source]
        source: AssemblyError,
    },
    /// An element's stress is above its material's breaking strength
    /// (the report refuses it unless asked with
    /// [`crate::report::Overstress::Allow`]).
    #[error("{0}")]
    AboveBreakingStrength(Box<BrokenSection>),
    /// An assembly computation failed.
    #[error(transparent)]
    Assembly(#[from] AssemblyError),
    /// The assembly returned fewer spectra than readouts were asked for.
    #[error("{what}: {got} spectra for {want} readouts")]
    Count {
        /// the computation
        what: &'static str,
        /// spectra returned
        got: usize,
        /// readouts asked for
        want: usize,
    },
}

/// A section stressed above its material's breaking strength
/// ([`ReportError::AboveBreakingStrength`]).
#[derive(Debug, Clone, PartialEq)]
pub struct BrokenSection {
    /// The model's source name.
    pub model: String,
    /// The element (member) name.
    pub element: String,
    /// 1-based section index.
    pub section: usize,
    /// The section's material.
    pub material: String,
    /// The stress, Pa.
    pub stress_pa: f64,
    /// The material's breaking strength, Pa.
    pub breaking_strength_pa: f64,
}

impl std::fmt::Display for BrokenSection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "model {}: element {} section {}: stress {} MPa is above the breaking strength {} MPa of {}: the element would break (safety factor {:.3})",
            self.model,
            self.element,
            self.section,
            num(self.stress_pa / 1e6),
            num(self.breaking_strength_pa / 1e6),
            self.material,
            self.breaking_strength_pa / self.stress_pa
        )
    }
}

/// The model, as the report saw it.
#[derive(Serialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ModelInfo {
    /// The assembly's name (`[model] name`).
    pub name: String,
    /// Always [`crate::model::ModelKind::Assembly`] (the keys `name`, `kind`, `source`,
    /// `set` are those of every command's [`crate::model::ModelRef`]).
    pub kind: crate::model::ModelKind,
    /// Where the model came from (the file path, or "embedded AIGO
    /// model"), as given to [`compute`].
    pub source: String,
    /// The `--set` overrides applied (empty from [`compute`]; the caller
    /// that applied them fills them in).
    pub set: Vec<String>,
    /// `"exact"` (distributed-mass elements) or `"massless"`
    /// ([`element_kind`]).
    pub elements: String,
    /// Temperature, K.
    pub temperature_k: f64,
    /// Bodies: name and mass.
    pub bodies: Vec<BodyInfo>,
    /// The readout, if the model has one.
    pub readout: Option<ReadoutInfo>,
}

/// A body.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct BodyInfo {
    /// Name.
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
}

/// The laser spot.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ReadoutInfo {
    /// Body the spot is on.
    pub body: String,
    /// Spot, offset from the body's centre of mass, m (x, y, z).
    pub spot_m: [f64; 3],
    /// Beam direction (unit vector).
    pub beam: [f64; 3],
}

/// One section of one element at equilibrium (thesis sec. 2.3.1).
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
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
#[derive(Serialize, Deserialize, Debug, Clone, Default, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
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
    pub first_violin_direction: Option<Direction>,
    /// Modes in the first violin group.
    pub first_violin_group_size: Option<usize>,
    /// First torsion mode of a member, Hz.
    pub first_torsion_hz: Option<f64>,
}

/// The modes.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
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
/// vertical elements (thesis sec. 2.3), where they apply
/// ([`simple_suspension`]).
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ClosedForms {
    /// Number of elements.
    pub n_elements: usize,
    /// Element length, m.
    pub length_m: f64,
    /// sqrt(g / L) / 2 pi, Hz: the ideal pendulum.
    pub pendulum_sqrt_g_over_l_hz: f64,
    /// sqrt((m g / L + k_el) / m) / 2 pi with k_el = N sqrt(T E I) / (2 L^2)
    /// of the eq. 2.13 dilution, Hz.
    pub pendulum_hz: f64,
    /// sqrt(N E A / (L m)) / 2 pi, Hz: the elements' axial stiffness.
    pub bounce_hz: f64,
    /// First violin mode of a taut string, eq. 2.3, Hz.
    pub first_violin_hz: f64,
    /// Bending length sqrt(E I / T) / L along x (the pendulum's bending
    /// correction is of this order).
    pub bending_length_over_l: f64,
}

/// One term of a noise breakdown at one frequency.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Term {
    /// Element, mechanism or motion.
    pub name: String,
    /// ASD, m/sqrt(Hz).
    #[serde(rename = "asd_m_per_rthz")]
    pub asd: f64,
}

/// Thermal noise at the readout at one frequency, ASD in m/sqrt(Hz).
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct NoiseRow {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Total (fluctuation-dissipation theorem on D(w), thesis eq. 2.1
    /// generalised).
    #[serde(rename = "total_m_per_rthz")]
    pub total: f64,
    /// By element and spring: (name, ASD).
    pub by_element: Vec<Term>,
    /// By mechanism: bulk, surface, thermoelastic.
    pub by_mechanism: Vec<Term>,
    /// By motion: bending, axial, torsion (and spring).
    pub by_motion: Vec<Term>,
    /// Total with the beam tilted by [`BEAM_TILT_RAD`] towards +z (0.1 %
    /// vertical coupling, thesis fig. 6.3).
    #[serde(rename = "total_beam_tilt_1mrad_m_per_rthz")]
    pub total_beam_tilt_1mrad: Option<f64>,
    /// Chapter-2 eq. 2.18 as in the simple report (eq. 2.13 dilution).
    #[serde(rename = "eq_2_18_m_per_rthz")]
    pub eq_2_18: Option<f64>,
    /// Eq. 2.18 with both ends of each element bending: the elements are
    /// clamped to a body that does not turn at this frequency, which doubles
    /// the dilution (sqrt(2) in amplitude).
    #[serde(rename = "eq_2_18_both_ends_m_per_rthz")]
    pub eq_2_18_both_ends: Option<f64>,
    /// `eq_2_18_both_ends` times the string factor of the elements' own mass
    /// ([`wire_mass_factor`]: approach to the first violin mode, see
    /// docs/report.md).
    #[serde(rename = "eq_2_18_with_wire_mass_m_per_rthz")]
    pub eq_2_18_with_wire_mass: Option<f64>,
}

/// One point of the spot-offset study.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SpotPoint {
    /// Offset of the spot from the model's spot, m.
    pub offset_m: f64,
    /// Thermal-noise ASD at the study frequency, m/sqrt(Hz).
    #[serde(rename = "asd_m_per_rthz")]
    pub asd: f64,
}

/// The spot-offset study of thesis figs. 6.4-6.5.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SpotStudy {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Noise with the model's spot, m/sqrt(Hz).
    #[serde(rename = "centred_asd_m_per_rthz")]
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
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TransferRow {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// |readout / force along x at the readout body's centre of mass|, m/N.
    pub force_x_m_per_n: f64,
    /// |readout / ground displacement along x|, m/m (None if nothing
    /// touches ground).
    pub ground_x: Option<f64>,
}

/// The report's thermal noise at the readout as column arrays (one entry
/// per frequency of [`NOISE_TABLE_HZ`]): the spectrum and its breakdowns
/// as `gwsus noise --json` prints them, then the beam-tilt total and the
/// eq. 2.18 cross-checks, `null` at the frequencies where a closed form
/// does not hold (above 0.9 x the first violin mode, or an off-axis spot).
/// ASDs in m/sqrt(Hz).
#[derive(Serialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct NoiseColumns {
    /// The spectrum: `frequency_hz`, `total_m_per_rthz`, `by_element`,
    /// `by_mechanism`, `by_motion` (each term `{name, asd_m_per_rthz}`).
    #[serde(flatten)]
    pub spectrum: NoiseSpectrum,
    /// Total with the beam tilted by [`BEAM_TILT_RAD`] towards +z.
    #[serde(rename = "total_beam_tilt_1mrad_m_per_rthz")]
    pub total_beam_tilt_1mrad: Vec<f64>,
    /// Chapter-2 eq. 2.18 ([`NoiseRow::eq_2_18`]).
    #[serde(rename = "eq_2_18_m_per_rthz")]
    pub eq_2_18: Vec<Option<f64>>,
    /// Eq. 2.18 with both ends bending ([`NoiseRow::eq_2_18_both_ends`]).
    #[serde(rename = "eq_2_18_both_ends_m_per_rthz")]
    pub eq_2_18_both_ends: Vec<Option<f64>>,
    /// The same with the wire-mass factor
    /// ([`NoiseRow::eq_2_18_with_wire_mass`]).
    #[serde(rename = "eq_2_18_with_wire_mass_m_per_rthz")]
    pub eq_2_18_with_wire_mass: Vec<Option<f64>>,
}

impl NoiseColumns {
    /// The columns of `spectrum`, with the tilted total and the eq. 2.18
    /// cross-checks of [`noise_at`].
    pub fn new(
        spectrum: NoiseSpectrum,
        tilted: Vec<f64>,
        simple: Option<&SimpleSuspension>,
        violin_hz: Option<f64>,
    ) -> Self {
        let rows: Vec<NoiseRow> = (0..spectrum.frequency_hz.len())
            .map(|i| noise_at(&spectrum, i, simple, violin_hz))
            .collect();
        NoiseColumns {
            total_beam_tilt_1mrad: tilted,
            eq_2_18: rows.iter().map(|r| r.eq_2_18).collect(),
            eq_2_18_both_ends: rows.iter().map(|r| r.eq_2_18_both_ends).collect(),
            eq_2_18_with_wire_mass: rows.iter().map(|r| r.eq_2_18_with_wire_mass).collect(),
            spectrum,
        }
    }

    /// One row per frequency (the tables of the text output and
    /// `summary.md`).
    pub fn rows(&self) -> Vec<NoiseRow> {
        let s = &self.spectrum;
        let pick = |v: &[crate::assembly::NoiseTerm], i: usize| -> Vec<Term> {
            v.iter()
                .map(|t| Term {
                    name: t.name.clone(),
                    asd: t.asd[i],
                })
                .collect()
        };
        (0..s.frequency_hz.len())
            .map(|i| NoiseRow {
                frequency_hz: s.frequency_hz[i],
                total: s.total[i],
                by_element: pick(&s.by_element, i),
                by_mechanism: pick(&s.by_mechanism, i),
                by_motion: pick(&s.by_motion, i),
                total_beam_tilt_1mrad: self.total_beam_tilt_1mrad.get(i).copied(),
                eq_2_18: self.eq_2_18[i],
                eq_2_18_both_ends: self.eq_2_18_both_ends[i],
                eq_2_18_with_wire_mass: self.eq_2_18_with_wire_mass[i],
            })
            .collect()
    }
}

/// The report's transfer functions at the noise-table frequencies, as
/// column arrays (magnitudes).
#[derive(Serialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TransferColumns {
    /// Frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// |readout / force along x at the readout body's centre of mass|, m/N.
    pub force_x_m_per_n: Vec<f64>,
    /// |readout / ground displacement along x|, m/m (None if nothing
    /// touches ground).
    pub ground_x: Option<Vec<f64>>,
}

impl TransferColumns {
    /// One row per frequency.
    pub fn rows(&self) -> Vec<TransferRow> {
        (self.frequency_hz.iter().zip(&self.force_x_m_per_n))
            .enumerate()
            .map(|(i, (&f, &h))| TransferRow {
                frequency_hz: f,
                force_x_m_per_n: h,
                ground_x: self.ground_x.as_ref().and_then(|g| g.get(i)).copied(),
            })
            .collect()
    }
}

/// Everything the assembly report shows.
#[derive(Serialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct AssemblyReport {
    /// Always `"assembly"` (the chapter-2 report has no `kind`).
    pub kind: String,
    /// The model.
    pub model: ModelInfo,
    /// Equilibrium: one row per section of each element.
    pub equilibrium: Vec<SectionLoad>,
    /// Warnings (stress above working stress, ...).
    pub warnings: Vec<String>,
    /// Modes to [`FMAX_HZ`].
    pub modes: ModesSection,
    /// Chapter-2 closed forms (a single body on identical vertical
    /// uniform elements), or None.
    pub closed_form: Option<ClosedForms>,
    /// Thermal noise at [`NOISE_TABLE_HZ`], column arrays (None without a
    /// readout).
    pub noise: Option<NoiseColumns>,
    /// Transfer functions at the same frequencies, column arrays.
    pub transfer: Option<TransferColumns>,
    /// Spot-offset study.
    pub spot_study: Option<SpotStudy>,
    /// Files written (empty from [`compute`]; the caller that writes them
    /// fills it in).
    pub files: Vec<String>,
}

/// Spectra of the report that go to files and plots but not into
/// `report.json`: [`curves`].
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// Noise spectrum at the readout on the plot grid (2000 points, 1 Hz to
    /// [`FMAX_HZ`]).
    pub noise: NoiseSpectrum,
    /// Total with the beam tilted by [`BEAM_TILT_RAD`], on the noise grid.
    pub tilted: Vec<f64>,
    /// Closed-form eq. 2.18 with both ends bending, on the noise grid
    /// (None where the closed form does not apply).
    pub closed_form: Option<Vec<f64>>,
    /// Frequencies of the transfer functions, Hz (2000 points, 0.1 Hz to
    /// [`FMAX_HZ`]).
    pub tf_freqs: Vec<f64>,
    /// Force along x at the readout body -> readout, m/N.
    pub tf_force: Vec<Complex64>,
    /// Ground along x -> readout, m/m (None if nothing touches ground).
    pub tf_ground: Option<Vec<Complex64>>,
    /// Frequencies of the fig. 6.5 spectra (600 points, 1 Hz to 1 kHz).
    pub spot_freqs: Vec<f64>,
    /// Total noise with the spot centred, moved [`SPOT_SPECTRA_OFFSET_M`]
    /// up (z) and sideways (y), on `spot_freqs`.
    pub spot_spectra: [Vec<f64>; 3],
}

/// `"exact"` if any member has mass (distributed-mass elements), else
/// `"massless"`.
pub fn element_kind(asm: &Assembly) -> &'static str {
    if asm.members().iter().any(|m| m.element.mass() > 0.0) {
        "exact"
    } else {
        "massless"
    }
}

/// The mode section of a mode list: the table, its groups and the named
/// low modes (the first of each motion and direction).
pub fn modes_section(modes: &[Mode]) -> ModesSection {
    let list: Vec<ModeRow> = modes.iter().map(mode_row).collect();
    let groups = mode_groups(&list);
    let body_mode = |dir: Direction| {
        list.iter()
            .find(|m| m.motion == ModeMotion::Body && m.direction == dir)
            .map(|m| m.frequency_hz)
    };
    let violin = list.iter().find(|m| m.motion == ModeMotion::Bending);
    let key = KeyModes {
        pendulum_x_hz: body_mode(Direction::X),
        pendulum_y_hz: body_mode(Direction::Y),
        bounce_hz: body_mode(Direction::Z),
        roll_hz: body_mode(Direction::Rx),
        pitch_hz: body_mode(Direction::Ry),
        yaw_hz: body_mode(Direction::Rz),
        first_violin_hz: violin.map(|m| m.frequency_hz),
        first_violin_direction: violin.map(|m| m.direction),
        first_violin_group_size: violin.map(|v| match v.group {
            Some(g) => groups.iter().find(|x| x.group == g).map_or(1, |x| x.count),
            None => 1,
        }),
        first_torsion_hz: list
            .iter()
            .find(|m| m.motion == ModeMotion::Torsion)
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

/// The chapter-2 suspension (thesis sec. 2.3) equivalent to the assembly:
/// one body, no springs, N members of one uniform section each, all of the
/// same material, cross-section and length, vertical and as long as their
/// section, at the model's temperature; ribbons thin along x (round
/// sections at any angle). None otherwise, or when the members were not
/// built from section descriptions ([`crate::assembly::Member::sections`]
/// empty). Blades are not looked at.
pub fn simple_suspension(asm: &Assembly) -> Option<SimpleSuspension> {
    if asm.bodies().len() != 1 || asm.members().is_empty() || !asm.springs().is_empty() {
        return None;
    }
    if asm.members().iter().any(|m| m.sections.len() != 1) {
        return None;
    }
    let sec = &asm.members()[0].sections[0];
    let axisymmetric = !matches!(sec.profile, Profile::Rectangle { .. });
    for m in asm.members() {
        let s = &m.sections[0];
        if s.profile != sec.profile
            || (!axisymmetric && s.orientation_rad.abs() > 1e-12)
            || s.material != sec.material
            || (s.length_m - sec.length_m).abs() > 1e-12 * sec.length_m
        {
            return None;
        }
    }
    // vertical members of the section length
    let body = &asm.bodies()[0];
    let global = |a: &Attachment| match a.anchor {
        Anchor::Ground => Some(a.offset_m),
        Anchor::Body(b) => {
            let p = asm.bodies().get(b)?.position_m;
            Some([
                p[0] + a.offset_m[0],
                p[1] + a.offset_m[1],
                p[2] + a.offset_m[2],
            ])
        }
    };
    let temp = asm.temperature_k();
    for m in asm.members() {
        let (t, b) = (global(&m.top)?, global(&m.bottom)?);
        let len = t[2] - b[2];
        if (t[0] - b[0]).abs() > 1e-9
            || (t[1] - b[1]).abs() > 1e-9
            || (len - sec.length_m).abs() > 1e-6 * len.abs()
            || m.temperature_k.is_some_and(|x| (x - temp).abs() > 1e-9)
        {
            return None;
        }
    }
    Some(SimpleSuspension {
        material: sec.material.clone(),
        profile: sec.profile,
        n_elements: asm.members().len(),
        mass_kg: body.mass_kg,
        length_m: sec.length_m,
        temperature_k: temp,
    })
}

/// The factor by which the elements' own mass raises the pendulum-regime
/// noise power below the first violin mode: a string driven at its lower
/// end takes the shape X sin(kz)/sin(kL) (k = pi f / f_1, thesis eq. 2.3),
/// and the bending loss, concentrated at the clamps, goes with the sum of
/// the squared end slopes, (kL)^2 (1 + cos^2 kL) / (2 sin^2 kL) times the
/// static value 2 (X/L)^2. None at or above 0.95 of the first violin mode.
pub fn wire_mass_factor(frequency_hz: f64, first_violin_hz: f64) -> Option<f64> {
    let kl = PI * frequency_hz / first_violin_hz;
    (kl < 0.95 * PI)
        .then(|| kl * kl * (1.0 + kl.cos().powi(2)) / (2.0 * kl.sin().powi(2)).max(1e-300))
}

/// The chapter-2 closed forms of a simple suspension (thesis sec. 2.3:
/// eq. 2.13 dilution in the pendulum, eq. 2.3 violin mode, the axial
/// stiffness N E A / L in the bounce).
pub fn closed_forms(s: &SimpleSuspension) -> ClosedForms {
    let g = crate::constants::G_N;
    let ei = s.material.youngs_modulus_pa * s.profile.second_moment(BendDir::AcrossThickness);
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

/// The noise row at point `i` of `spec`, with the eq. 2.18 cross-checks of
/// `simple` below 0.9 x the first violin mode `violin_hz` (the pendulum
/// regime where eq. 2.18 holds), and no tilted total.
pub fn noise_at(
    spec: &NoiseSpectrum,
    i: usize,
    simple: Option<&SimpleSuspension>,
    violin_hz: Option<f64>,
) -> NoiseRow {
    let f = spec.frequency_hz[i];
    let pick = |v: &[crate::assembly::NoiseTerm]| -> Vec<Term> {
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

/// `r` with the spot moved by `delta` (m, x y z).
pub fn spot_moved(r: &Readout, delta: [f64; 3]) -> Readout {
    Readout {
        spot_m: std::array::from_fn(|i| r.spot_m[i] + delta[i]),
        ..r.clone()
    }
}

/// `r` with the beam tilted by `tilt` rad towards +z (renormalised).
pub fn beam_tilted(r: &Readout, tilt: f64) -> Readout {
    let base = r.beam;
    let b = [base[0], base[1], base[2] + tilt * base[0].hypot(base[1])];
    let norm = (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]).sqrt();
    Readout {
        beam: b.map(|v| v / norm),
        ..r.clone()
    }
}

/// Total thermal-noise ASD (m/sqrt(Hz)) at `freqs` seen by readout `r`
/// with its beam tilted by `tilt` rad towards +z ([`beam_tilted`]).
pub fn noise_with_tilt(
    asm: &Assembly,
    r: &Readout,
    tilt: f64,
    freqs: &[f64],
) -> Result<Vec<f64>, ReportError> {
    let mut out = asm.thermal_noise_total_for(&[beam_tilted(r, tilt)], freqs)?;
    if out.is_empty() {
        return Err(ReportError::Count {
            what: "tilted-beam noise",
            got: 0,
            want: 1,
        });
    }
    Ok(out.remove(0))
}

/// Whether eq. 2.18 (the noise of x alone) describes readout `r`: a spot
/// at the centre-of-mass height and on the axis, the beam along x.
fn on_axis(r: &Readout) -> bool {
    r.spot_m[1].abs() < 1e-9
        && r.spot_m[2].abs() < 1e-9
        && r.beam[1].abs() < 1e-9
        && r.beam[2].abs() < 1e-9
}

/// The spot-offset study of thesis figs. 6.4-6.5 for readout `r`: the
/// total noise at [`SPOT_FREQUENCY_HZ`] with the spot moved along z
/// (couples pitch) and along y (couples yaw) by [`SPOT_POINTS`] offsets
/// across +-[`SPOT_RANGE_M`], and the ratios at +[`SPOT_SPECTRA_OFFSET_M`].
pub fn spot_study(asm: &Assembly, r: &Readout) -> Result<SpotStudy, ReportError> {
    let f0 = [SPOT_FREQUENCY_HZ];
    let n = SPOT_POINTS;
    let offsets = spot_offsets();
    let d5 = SPOT_SPECTRA_OFFSET_M;
    // every spot of the study at f0 from one factorisation: the model's,
    // the vertical then the horizontal offsets, the two 5 mm ones
    let mut spots = vec![r.clone()];
    for axis in [2, 1] {
        spots.extend(offsets.iter().map(|&d| {
            let mut delta = [0.0; 3];
            delta[axis] = d;
            spot_moved(r, delta)
        }));
    }
    spots.extend([spot_moved(r, [0.0, 0.0, d5]), spot_moved(r, [0.0, d5, 0.0])]);
    let at = asm.thermal_noise_total_for(&spots, &f0)?;
    let first = |k: usize| at.get(k).and_then(|v| v.first()).copied();
    let want = spots.len();
    let count = ReportError::Count {
        what: "spot study",
        got: at.len(),
        want,
    };
    if at.len() != want || at.iter().any(|v| v.is_empty()) {
        return Err(count);
    }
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
    let (Some(centred), Some(v5), Some(h5)) = (first(0), first(1 + 2 * n), first(2 + 2 * n)) else {
        return Err(count);
    };
    Ok(SpotStudy {
        frequency_hz: SPOT_FREQUENCY_HZ,
        centred_asd: centred,
        vertical: points(1),
        horizontal: points(1 + n),
        ratio_vertical_5mm: v5 / centred,
        ratio_horizontal_5mm: h5 / centred,
    })
}

/// The offsets of the spot study, m: [`SPOT_POINTS`] evenly from
/// -[`SPOT_RANGE_M`] to +[`SPOT_RANGE_M`].
pub fn spot_offsets() -> Vec<f64> {
    let n = SPOT_POINTS;
    (0..n)
        .map(|i| -SPOT_RANGE_M + 2.0 * SPOT_RANGE_M * i as f64 / (n - 1) as f64)
        .collect()
}

/// The drives of the transfer functions: force along x on the readout
/// body, and ground along x if anything touches ground.
fn drives(
    asm: &Assembly,
    r: &Readout,
) -> Result<(Vec<crate::assembly::Drive>, crate::assembly::Probe), AssemblyError> {
    let body = asm
        .bodies()
        .get(r.body)
        .map(|b| b.name.clone())
        .unwrap_or_default();
    let force = asm.parse_drive(&format!("{body}.L"))?;
    let probe = asm.parse_probe("readout")?;
    let mut drives = vec![force];
    if asm.touches_ground() {
        drives.push(asm.parse_drive("ground.L")?);
    }
    Ok((drives, probe))
}

/// Compute the assembly report of `asm`, named `source` in its
/// [`ModelInfo`] (the file path or another label). Nothing in `asm`
/// changes. Without a readout the noise, transfer and spot sections are
/// None and a warning says so. `files` is left empty for the caller that
/// writes them.
///
/// The embedded AIGO model (`examples/assembly/aigo.toml`: 4.2 kg on four
/// niobium ribbons 300 mm x 3 mm x 25 um, thin along the beam): its
/// pendulum mode is within 1e-3 of the ideal pendulum sqrt(g/L)/2 pi.
/// Two effects move it: the ribbons' bending stiffness shortens the
/// pendulum by the bending length lambda L = sqrt(E I / T) at each clamp
/// (the body hardly turns), which raises the frequency by lambda = 6.7e-4;
/// their mass (4 x 0.19 g against 4.2 kg) moves it by about a twelfth of
/// the mass ratio, 1.5e-5.
///
/// ```
/// use gwsus::model::assembly::{load_model_with_sets, AIGO_TOML};
/// use gwsus::report::assembly::compute;
/// let asm = load_model_with_sets(AIGO_TOML, &[]).unwrap().assembly;
/// let r = compute(&asm, "embedded AIGO model").unwrap();
/// let ideal = (gwsus::constants::G_N / 0.3).sqrt() / (2.0 * std::f64::consts::PI);
/// let f = r.modes.key.pendulum_x_hz.unwrap();
/// assert!((f / ideal - 1.0).abs() < 1e-3, "{f} Hz against {ideal} Hz");
/// // the elasticity correction, from the report's own bending length
/// let c = r.closed_form.unwrap();
/// let corrected = ideal * (1.0 + c.bending_length_over_l);
/// assert!((f / corrected - 1.0).abs() < 5e-5);
/// ```
///
/// An element above its material's breaking strength is an error
/// ([`ReportError::AboveBreakingStrength`]); [`compute_with`] with
/// [`Overstress::Allow`](crate::report::Overstress::Allow) reports it with a
/// warning instead.
pub fn compute(asm: &Assembly, source: &str) -> Result<AssemblyReport, ReportError> {
    compute_with(asm, source, crate::report::Overstress::Refuse)
}

/// [`compute`], with what to do with an element above its breaking
/// strength: refuse (checked before any mode or noise is computed) or
/// report it, with a warning.
pub fn compute_with(
    asm: &Assembly,
    source: &str,
    overstress: crate::report::Overstress,
) -> Result<AssemblyReport, ReportError> {
    let step = |step: &'static str| {
        let model = source.to_string();
        move |e: AssemblyError| ReportError::Step {
            model,
            step,
            source: e,
        }
    };
    let eq = asm.equilibrium();
    let mut equilibrium = Vec::new();
    for (m, load) in asm.members().iter().zip(&eq.members) {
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
    if overstress == crate::report::Overstress::Refuse {
        if let Some(s) = equilibrium.iter().find(|s| s.safety_factor < 1.0) {
            return Err(ReportError::AboveBreakingStrength(Box::new(
                BrokenSection {
                    model: source.to_string(),
                    element: s.element.clone(),
                    section: s.section,
                    material: s.material.clone(),
                    stress_pa: s.stress_pa,
                    breaking_strength_pa: s.breaking_strength_pa,
                },
            )));
        }
    }
    let modes = asm.modes(FMAX_HZ).map_err(step("modes"))?;
    let modes = modes_section(&modes);
    let simple = simple_suspension(asm);
    let closed_form = simple.as_ref().map(closed_forms);
    // the string factor uses the eq. 2.3 violin frequency (independent of
    // the exact modes)
    let violin = closed_form.as_ref().map(|c| c.first_violin_hz);
    let readout = asm.readout().map(|r| ReadoutInfo {
        body: asm
            .bodies()
            .get(r.body)
            .map(|b| b.name.clone())
            .unwrap_or_default(),
        spot_m: r.spot_m,
        beam: r.beam,
    });
    let model = ModelInfo {
        name: asm.name().to_string(),
        kind: crate::model::ModelKind::Assembly,
        source: source.to_string(),
        set: Vec::new(),
        elements: element_kind(asm).to_string(),
        temperature_k: asm.temperature_k(),
        bodies: asm
            .bodies()
            .iter()
            .map(|b| BodyInfo {
                name: b.name.clone(),
                mass_kg: b.mass_kg,
            })
            .collect(),
        readout,
    };
    let mut warnings = eq.warnings.clone();
    let (mut noise, mut transfer, mut spot) = (None, None, None);
    if let Some(r) = asm.readout() {
        let table = asm
            .thermal_noise(&NOISE_TABLE_HZ)
            .map_err(step("thermal noise"))?;
        let simple = simple.as_ref().filter(|_| on_axis(r));
        let tilted = noise_with_tilt(asm, r, BEAM_TILT_RAD, &NOISE_TABLE_HZ)?;
        noise = Some(NoiseColumns::new(table, tilted, simple, violin));
        // the force and the ground drive from one factorisation per frequency
        let (drives, probe) = drives(asm, r)?;
        let mut on_table = asm
            .transfer_many(&drives, &probe, &NOISE_TABLE_HZ)?
            .into_iter();
        let tf_f = on_table.next().unwrap_or_default();
        let tf_g = on_table.next();
        transfer = Some(TransferColumns {
            frequency_hz: NOISE_TABLE_HZ.to_vec(),
            force_x_m_per_n: tf_f.iter().map(|h| h.norm()).collect(),
            ground_x: tf_g.map(|g| g.iter().map(|h| h.norm()).collect()),
        });
        spot = Some(spot_study(asm, r)?);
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
    Ok(AssemblyReport {
        kind: "assembly".into(),
        model,
        equilibrium,
        warnings,
        modes,
        closed_form,
        noise,
        transfer,
        spot_study: spot,
        files: Vec::new(),
    })
}

/// The spectra of the report at the model's readout (None without one):
/// the thermal noise with its breakdown on 2000 points from 1 Hz to
/// [`FMAX_HZ`], the same with the beam tilted by [`BEAM_TILT_RAD`]
/// ([`noise_with_tilt`]), the eq. 2.18 closed form with both ends bending
/// where it applies, the transfer functions on 2000 points from 0.1 Hz, and
/// the fig. 6.5 spectra (centred and 5 mm offsets) on 600 points from 1 Hz
/// to 1 kHz. `source` names the model in errors, as in [`compute`].
pub fn curves(asm: &Assembly, source: &str) -> Result<Option<Curves>, ReportError> {
    let step = |step: &'static str| {
        let model = source.to_string();
        move |e: AssemblyError| ReportError::Step {
            model,
            step,
            source: e,
        }
    };
    let Some(r) = asm.readout() else {
        return Ok(None);
    };
    let simple = simple_suspension(asm).filter(|_| on_axis(r));
    let grid = log_space(1.0, FMAX_HZ, 2000);
    let noise = asm.thermal_noise(&grid).map_err(step("thermal noise"))?;
    let closed_form = simple.map(|s| {
        grid.iter()
            .map(|&f| (2.0 * s.x_psd_high_frequency(f)).sqrt())
            .collect()
    });
    let tilted = noise_with_tilt(asm, r, BEAM_TILT_RAD, &grid)?;
    let (drives, probe) = drives(asm, r)?;
    let tf_freqs = log_space(0.1, FMAX_HZ, 2000);
    let mut on_grid = asm
        .transfer_many(&drives, &probe, &tf_freqs)
        .map_err(step("transfer function"))?
        .into_iter();
    let tf_force = on_grid.next().unwrap_or_default();
    let tf_ground = on_grid.next();
    let spot_freqs = log_space(1.0, 1000.0, 600);
    let d5 = SPOT_SPECTRA_OFFSET_M;
    let spots = [
        r.clone(),
        spot_moved(r, [0.0, 0.0, d5]),
        spot_moved(r, [0.0, d5, 0.0]),
    ];
    let got = asm.thermal_noise_total_for(&spots, &spot_freqs)?;
    let n = got.len();
    let spot_spectra: [Vec<f64>; 3] = got.try_into().map_err(|_| ReportError::Count {
        what: "spot spectra",
        got: n,
        want: 3,
    })?;
    Ok(Some(Curves {
        noise,
        tilted,
        closed_form,
        tf_freqs,
        tf_force,
        tf_ground,
        spot_freqs,
        spot_spectra,
    }))
}
