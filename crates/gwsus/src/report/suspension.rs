//! The chapter-2 report of a [`SuspensionModel`] (one mass on N identical
//! uniform elements; thesis ch. 2): element stresses and safety factors,
//! loss angles by mechanism and direction, pendulum, bounce and violin
//! frequencies, dilution factors, and thermal-noise estimates with the
//! coupled y and z noise. Frame: x along the laser beam (L), y horizontal
//! transverse (T), z vertical up (V).
//!
//! JSON (`gwsus report --json` on a `[suspension]` file, and its
//! `report.json`): the [`Report`] struct, i.e. `{model: {name, description,
//! source}, suspension: {material, n_elements, mass_kg, length_m,
//! temperature_k, profile}, test_mass_kg, load: {tension_n, area_m2,
//! stress_pa, breaking_strength_pa, working_stress_pa, safety_factor,
//! fraction_of_breaking, above_working_stress}, modes: {pendulum_hz,
//! bounce_hz, first_violin_hz}, dilution: {x, y, x_eq_2_15_as_printed},
//! coupling: {y_to_x, z_to_x}, loss: {frequency_hz, x, y, z} (each of x,
//! y, z a `{frequency_hz, bulk, surface, thermoelastic, total}` of column
//! arrays), noise: {frequency_hz, x_m_per_rthz, y_m_per_rthz, z_m_per_rthz,
//! y_coupled_m_per_rthz, z_coupled_m_per_rthz, total_m_per_rthz,
//! x_eq_2_18_m_per_rthz} (column arrays, one entry per frequency;
//! amplitude spectral densities in m/sqrt(Hz)), files}`. The profile's
//! keys carry their unit (`thickness_m`, ...). [`LossTable::rows`] and
//! [`NoiseTable::rows`] give the rows the CLI prints.

use crate::material::loss::{LossBreakdown, LossColumns};
use crate::model::suspension::SuspensionModel;
use crate::noise::load::ElementLoad;
use crate::noise::pendulum::{dilution_eq_2_15_as_printed, Coupling, Direction};
use crate::noise::NoiseError;
use crate::section::{BendDir, Profile};
use serde::{Deserialize, Serialize};

/// Names of the model.
#[derive(Serialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ModelId {
    /// Name.
    pub name: String,
    /// Always [`crate::model::ModelKind::Suspension`] (the keys `name`,
    /// `kind`, `source`, `set` are those of every command's
    /// [`crate::model::ModelRef`]).
    pub kind: crate::model::ModelKind,
    /// Description.
    pub description: String,
    /// Embedded or the file path.
    pub source: String,
    /// The `--set` overrides applied, as given.
    pub set: Vec<String>,
}

/// The suspension in SI.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SuspensionSummary {
    /// Element material.
    pub material: String,
    /// Number of elements.
    pub n_elements: usize,
    /// Suspended mass, kg.
    pub mass_kg: f64,
    /// Element length, m.
    pub length_m: f64,
    /// Temperature, K.
    pub temperature_k: f64,
    /// Cross-section.
    pub profile: Profile,
}

/// Mode frequencies of the simple model, Hz.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Modes {
    /// Pendulum along x.
    pub pendulum_hz: f64,
    /// Bounce along z.
    pub bounce_hz: f64,
    /// First violin mode (eq. 2.3).
    pub first_violin_hz: f64,
}

/// Dilution factors k_el / k_grav.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Dilution {
    /// x pendulum (eq. 2.13, per-element tension).
    pub x: f64,
    /// y pendulum.
    pub y: f64,
    /// Eq. 2.15 as printed (ribbons only), for comparison.
    pub x_eq_2_15_as_printed: Option<f64>,
}

/// Loss angles of the three motions at one frequency.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LossRow {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Bending across the thickness (x pendulum).
    pub x: LossBreakdown,
    /// Bending across the width (y pendulum).
    pub y: LossBreakdown,
    /// Stretch (z bounce).
    pub z: LossBreakdown,
}

/// Thermal noise along x at one frequency, amplitude spectral densities in
/// m/sqrt(Hz).
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct NoiseRow {
    // JSON keys carry the unit, m/sqrt(Hz), as the CSV columns do
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// x pendulum noise (eq. 2.1 oscillator).
    #[serde(rename = "x_m_per_rthz")]
    pub x: f64,
    /// y pendulum noise, uncoupled.
    #[serde(rename = "y_m_per_rthz")]
    pub y: f64,
    /// z bounce noise, uncoupled.
    #[serde(rename = "z_m_per_rthz")]
    pub z: f64,
    /// c y.
    #[serde(rename = "y_coupled_m_per_rthz")]
    pub y_coupled: f64,
    /// c z.
    #[serde(rename = "z_coupled_m_per_rthz")]
    pub z_coupled: f64,
    /// sqrt(x^2 + (c y)^2 + (c z)^2).
    #[serde(rename = "total_m_per_rthz")]
    pub total: f64,
    /// x from the high-frequency form, eq. 2.18.
    #[serde(rename = "x_eq_2_18_m_per_rthz")]
    pub x_eq_2_18: f64,
}

/// The loss table as column arrays, one entry per frequency
/// (docs/conventions.md).
#[derive(Serialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LossTable {
    /// Frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Bending across the thickness (x pendulum).
    pub x: LossColumns,
    /// Bending across the width (y pendulum).
    pub y: LossColumns,
    /// Stretch (z bounce).
    pub z: LossColumns,
}

impl LossTable {
    /// The columns of `rows`.
    pub fn from_rows(rows: &[LossRow]) -> Self {
        LossTable {
            frequency_hz: rows.iter().map(|r| r.frequency_hz).collect(),
            x: LossColumns::from_rows(rows.iter().map(|r| &r.x)),
            y: LossColumns::from_rows(rows.iter().map(|r| &r.y)),
            z: LossColumns::from_rows(rows.iter().map(|r| &r.z)),
        }
    }

    /// One row per frequency.
    pub fn rows(&self) -> Vec<LossRow> {
        let at = |c: &LossColumns, i: usize| LossBreakdown {
            frequency_hz: c.frequency_hz[i],
            bulk: c.bulk[i],
            surface: c.surface[i],
            thermoelastic: c.thermoelastic[i],
            total: c.total[i],
        };
        (0..self.frequency_hz.len())
            .map(|i| LossRow {
                frequency_hz: self.frequency_hz[i],
                x: at(&self.x, i),
                y: at(&self.y, i),
                z: at(&self.z, i),
            })
            .collect()
    }
}

/// The noise table as column arrays, one entry per frequency; amplitude
/// spectral densities in m/sqrt(Hz) (the fields of [`NoiseRow`]).
#[derive(Serialize, Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct NoiseTable {
    /// Frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// x pendulum noise (eq. 2.1 oscillator).
    #[serde(rename = "x_m_per_rthz")]
    pub x: Vec<f64>,
    /// y pendulum noise, uncoupled.
    #[serde(rename = "y_m_per_rthz")]
    pub y: Vec<f64>,
    /// z bounce noise, uncoupled.
    #[serde(rename = "z_m_per_rthz")]
    pub z: Vec<f64>,
    /// c y.
    #[serde(rename = "y_coupled_m_per_rthz")]
    pub y_coupled: Vec<f64>,
    /// c z.
    #[serde(rename = "z_coupled_m_per_rthz")]
    pub z_coupled: Vec<f64>,
    /// sqrt(x^2 + (c y)^2 + (c z)^2).
    #[serde(rename = "total_m_per_rthz")]
    pub total: Vec<f64>,
    /// x from the high-frequency form, eq. 2.18.
    #[serde(rename = "x_eq_2_18_m_per_rthz")]
    pub x_eq_2_18: Vec<f64>,
}

impl NoiseTable {
    /// The columns of `rows`.
    pub fn from_rows(rows: &[NoiseRow]) -> Self {
        let mut t = NoiseTable::default();
        for r in rows {
            t.frequency_hz.push(r.frequency_hz);
            t.x.push(r.x);
            t.y.push(r.y);
            t.z.push(r.z);
            t.y_coupled.push(r.y_coupled);
            t.z_coupled.push(r.z_coupled);
            t.total.push(r.total);
            t.x_eq_2_18.push(r.x_eq_2_18);
        }
        t
    }

    /// One row per frequency.
    pub fn rows(&self) -> Vec<NoiseRow> {
        (0..self.frequency_hz.len())
            .map(|i| NoiseRow {
                frequency_hz: self.frequency_hz[i],
                x: self.x[i],
                y: self.y[i],
                z: self.z[i],
                y_coupled: self.y_coupled[i],
                z_coupled: self.z_coupled[i],
                total: self.total[i],
                x_eq_2_18: self.x_eq_2_18[i],
            })
            .collect()
    }
}

/// Everything the report shows.
#[derive(Serialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Report {
    /// The model.
    pub model: ModelId,
    /// The suspension.
    pub suspension: SuspensionSummary,
    /// Mass of the `[test_mass]` cylinder, kg.
    pub test_mass_kg: Option<f64>,
    /// Element load.
    pub load: ElementLoad,
    /// Modes.
    pub modes: Modes,
    /// Dilution.
    pub dilution: Dilution,
    /// Coupling (amplitude).
    pub coupling: Coupling,
    /// Loss table, column arrays.
    pub loss: LossTable,
    /// Noise table, column arrays.
    pub noise: NoiseTable,
    /// Files written.
    pub files: Vec<String>,
}

/// The noise row at `f` Hz.
pub fn noise_row(model: &SuspensionModel, f: f64) -> NoiseRow {
    let s = &model.suspension;
    let n = s.coupled_noise(f, model.coupling);
    NoiseRow {
        frequency_hz: f,
        x: n.x.sqrt(),
        y: n.y.sqrt(),
        z: n.z.sqrt(),
        y_coupled: n.y_coupled.sqrt(),
        z_coupled: n.z_coupled.sqrt(),
        total: n.total.sqrt(),
        x_eq_2_18: s.x_psd_high_frequency(f).sqrt(),
    }
}

/// The loss row at `f` Hz.
pub fn loss_row(model: &SuspensionModel, f: f64) -> LossRow {
    let s = &model.suspension;
    LossRow {
        frequency_hz: f,
        x: s.loss(Direction::X, f),
        y: s.loss(Direction::Y, f),
        z: s.loss(Direction::Z, f),
    }
}

/// Compute the report at the model's loss and noise frequencies (`files`
/// left empty for the caller that writes them). An element above its
/// breaking strength is an error ([`compute_with`] to allow it).
pub fn compute(model: &SuspensionModel) -> Result<Report, NoiseError> {
    compute_with(model, crate::report::Overstress::Refuse)
}

/// [`compute`], with what to do above the breaking strength: refuse (the
/// error [`NoiseError::AboveBreakingStrength`]) or report it (the load's
/// safety factor is then below 1).
pub fn compute_with(
    model: &SuspensionModel,
    overstress: crate::report::Overstress,
) -> Result<Report, NoiseError> {
    let s = &model.suspension;
    let load = match overstress {
        crate::report::Overstress::Refuse => s.load()?,
        crate::report::Overstress::Allow => s.load_unchecked()?,
    };
    let printed = match s.profile {
        Profile::Rectangle { thickness, width } => Some(dilution_eq_2_15_as_printed(
            s.material.youngs_modulus_pa,
            width,
            thickness,
            s.mass_kg,
            s.length_m,
            s.n_elements,
        )),
        _ => None,
    };
    Ok(Report {
        model: ModelId {
            name: model.name.clone(),
            kind: crate::model::ModelKind::Suspension,
            description: model.description.clone(),
            source: model.file.clone(),
            set: model.sets.clone(),
        },
        suspension: SuspensionSummary {
            material: s.material.name.clone(),
            n_elements: s.n_elements,
            mass_kg: s.mass_kg,
            length_m: s.length_m,
            temperature_k: s.temperature_k,
            profile: s.profile,
        },
        test_mass_kg: model.test_mass_kg,
        load,
        modes: Modes {
            pendulum_hz: s.pendulum_frequency_hz(),
            bounce_hz: s.bounce_frequency_hz(),
            first_violin_hz: s.violin_frequency_hz(1),
        },
        dilution: Dilution {
            x: s.dilution(BendDir::AcrossThickness),
            y: s.dilution(BendDir::AcrossWidth),
            x_eq_2_15_as_printed: printed,
        },
        coupling: model.coupling,
        loss: LossTable::from_rows(
            &(model.loss_frequencies.iter())
                .map(|&f| loss_row(model, f))
                .collect::<Vec<_>>(),
        ),
        noise: NoiseTable::from_rows(
            &(model.noise_frequencies.iter())
                .map(|&f| noise_row(model, f))
                .collect::<Vec<_>>(),
        ),
        files: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::G_N;

    #[test]
    fn the_aigo_report_has_the_closed_form_load_and_modes() {
        let text = crate::model::suspension::tests::AIGO;
        let m = SuspensionModel::from_toml(text, "aigo", &[]).unwrap();
        let r = compute(&m).unwrap();
        // each ribbon carries a quarter of the weight
        let t = 4.2 * G_N / 4.0;
        let area = 25e-6 * 3e-3;
        assert!((r.load.tension_n - t).abs() < 1e-12 * t);
        assert!((r.load.stress_pa - t / area).abs() < 1e-9 * t / area);
        // a ribbon's bending stiffness raises the pendulum above sqrt(g/L)
        // by the dilution's fraction only: within 1 %
        let f_pend = (G_N / 0.3).sqrt() / (2.0 * std::f64::consts::PI);
        assert!((r.modes.pendulum_hz / f_pend - 1.0).abs() < 1e-2);
        // the taut-string violin mode (thesis eq. 2.3), rho of the database
        let rho = m.suspension.material.density_kg_m3;
        let f_violin = (t / (rho * area)).sqrt() / (2.0 * 0.3);
        assert!((r.modes.first_violin_hz / f_violin - 1.0).abs() < 1e-2);
        assert_eq!(r.loss.frequency_hz.len(), 4);
        assert_eq!(r.noise.frequency_hz.len(), 2);
    }
}
