//! The chapter-2 suspension file (`gwsus report FILE` with a `[suspension]`
//! table; docs/model.md): one mass on N identical uniform elements, its
//! schema and its resolution into a [`SimpleSuspension`].
//!
//! ```toml
//! [model]
//! name = "AIGO test mass on four niobium ribbons"
//!
//! [suspension]
//! mass = "4.2 kg"
//! n_elements = 4
//! length = "300 mm"
//! material = "niobium"
//! temperature = "300 K"
//! profile = { ribbon = { thickness = "25 um", width = "3 mm" } }
//! # or  profile = { fibre = { radius = "200 um" } }
//! # or  profile = { tube = { outer_radius = "3.8 mm", wall = "25 um" } }
//!
//! [test_mass]            # optional, checked against suspension.mass
//! material = "sapphire"
//! diameter = "150 mm"
//! thickness = "60 mm"
//!
//! [report]               # optional
//! loss_frequencies = ["1 Hz", "10 Hz", "100 Hz", "1 kHz"]
//! noise_frequencies = ["10 Hz", "100 Hz"]
//! coupling = 1e-3        # amplitude coupling of y and z into x
//!
//! [[material]]           # optional overrides, see gwsus::material
//! name = "treated-niobium"
//! base = "niobium"
//! loss_bulk = 1e-7
//! ```
//!
//! [`SuspensionModel::from_toml`] parses, applies `--set` overrides and
//! checks every field; its errors name the file (`source`) and the field.

// `!(v > 0.0)` is deliberate: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::material::{MaterialDb, MaterialError, MaterialSpec};
use crate::noise::pendulum::{Coupling, SimpleSuspension};
use crate::section::Profile;
use crate::units::{Dimensionless, Frequency, Length, Mass, Temperature};
use serde::{Deserialize, Serialize};

/// An error reading a chapter-2 suspension file: the message names the
/// file and the field (`model file x.toml: suspension.length = -1 must be
/// positive (m)`), with the causes after it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct SuspensionFileError {
    /// The whole message.
    pub message: String,
}

fn fail(message: String) -> SuspensionFileError {
    SuspensionFileError { message }
}

/// `context: error: its source: ...`, every cause of `e` after `context`.
fn chained(context: &str, e: &dyn std::error::Error) -> SuspensionFileError {
    let mut message = format!("{context}: {e}");
    let mut cause = e.source();
    while let Some(c) = cause {
        message.push_str(&format!(": {c}"));
        cause = c.source();
    }
    fail(message)
}

/// The file as written (`[model]`, `[suspension]`, `[test_mass]`,
/// `[report]`, `[[material]]`).
#[derive(Deserialize, Serialize, Debug, Clone)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct SuspensionFile {
    /// `[model]`
    pub model: ModelInfo,
    /// `[suspension]`
    pub suspension: SuspensionSpec,
    /// `[test_mass]`
    #[serde(default)]
    pub test_mass: Option<TestMassSpec>,
    /// `[report]`
    #[serde(default)]
    pub report: ReportSpec,
    /// `[[material]]`
    #[serde(default)]
    pub material: Vec<MaterialSpec>,
}

/// `[model]`: names.
#[derive(Deserialize, Serialize, Debug, Clone)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct ModelInfo {
    /// Model name.
    pub name: String,
    /// Description.
    #[serde(default)]
    pub description: String,
}

/// `[suspension]`: the mass and its elements.
#[derive(Deserialize, Serialize, Debug, Clone)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct SuspensionSpec {
    /// Suspended mass.
    pub mass: Mass,
    /// Number of identical elements, 1 to 10000.
    #[serde(deserialize_with = "crate::model::de::count::range::<1, 10000, _>")]
    pub n_elements: usize,
    /// Element length.
    pub length: Length,
    /// Element material.
    pub material: String,
    /// Element temperature (default 300 K); the material is taken as
    /// tabulated at this temperature.
    #[serde(default = "room")]
    pub temperature: Temperature,
    /// Cross-section.
    pub profile: ProfileSpec,
}

fn room() -> Temperature {
    Temperature::new(300.0)
}

/// Cross-section as written.
#[derive(Deserialize, Serialize, Debug, Clone, Copy)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ProfileSpec {
    /// Round fibre.
    Fibre {
        /// radius
        radius: Length,
    },
    /// Ribbon, thin along x.
    Ribbon {
        /// thickness (along x)
        thickness: Length,
        /// width (along y)
        width: Length,
    },
    /// Tube.
    Tube {
        /// outer radius
        outer_radius: Length,
        /// wall thickness
        wall: Length,
    },
}

impl ProfileSpec {
    /// The typed cross-section.
    pub fn profile(self) -> Profile {
        match self {
            ProfileSpec::Fibre { radius } => Profile::Round { radius: radius.si },
            ProfileSpec::Ribbon { thickness, width } => Profile::Rectangle {
                thickness: thickness.si,
                width: width.si,
            },
            ProfileSpec::Tube { outer_radius, wall } => Profile::Tube {
                outer_radius: outer_radius.si,
                wall: wall.si,
            },
        }
    }
}

/// `[test_mass]`: a cylindrical mirror (informational; its mass is checked
/// against `suspension.mass`).
#[derive(Deserialize, Serialize, Debug, Clone)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct TestMassSpec {
    /// Mirror material.
    pub material: String,
    /// Diameter.
    pub diameter: Length,
    /// Thickness along the beam.
    pub thickness: Length,
}

/// `[report]`: what to tabulate.
#[derive(Deserialize, Serialize, Debug, Clone)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct ReportSpec {
    /// Frequencies of the loss table.
    #[serde(default = "default_loss_freqs")]
    pub loss_frequencies: Vec<Frequency>,
    /// Frequencies of the thermal-noise table.
    #[serde(default = "default_noise_freqs")]
    pub noise_frequencies: Vec<Frequency>,
    /// Amplitude coupling of y and z motion into x.
    #[serde(default = "default_coupling")]
    pub coupling: Dimensionless,
}

fn default_loss_freqs() -> Vec<Frequency> {
    [1.0, 10.0, 100.0, 1000.0].map(Frequency::new).to_vec()
}
fn default_noise_freqs() -> Vec<Frequency> {
    [10.0, 100.0].map(Frequency::new).to_vec()
}
fn default_coupling() -> Dimensionless {
    Dimensionless::new(1e-3)
}

impl Default for ReportSpec {
    fn default() -> Self {
        ReportSpec {
            loss_frequencies: default_loss_freqs(),
            noise_frequencies: default_noise_freqs(),
            coupling: default_coupling(),
        }
    }
}

/// A model resolved against the material database.
#[derive(Debug, Clone)]
pub struct SuspensionModel {
    /// Where it came from ("embedded AIGO model" or the path), with the
    /// `--set` overrides (the name messages use).
    pub source: String,
    /// Where it came from, without the overrides.
    pub file: String,
    /// The `--set` overrides applied, as given.
    pub sets: Vec<String>,
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// The suspension.
    pub suspension: SimpleSuspension,
    /// Loss-table frequencies, Hz.
    pub loss_frequencies: Vec<f64>,
    /// Noise-table frequencies, Hz.
    pub noise_frequencies: Vec<f64>,
    /// Coupling of y and z into x.
    pub coupling: Coupling,
    /// Mass of the `[test_mass]` cylinder, kg, if given.
    pub test_mass_kg: Option<f64>,
    /// Warnings of the material database (its overrides), for the caller
    /// to print with the file's name.
    pub material_warnings: Vec<String>,
    /// Warnings found while reading, each naming the file (printed by the
    /// caller).
    pub warnings: Vec<String>,
}

impl SuspensionModel {
    /// Parse model text, apply `--set key=value` overrides (paths as
    /// [`crate::model::overrides`] reads them, values in TOML syntax or bare
    /// strings: `suspension.length="250 mm"`,
    /// `suspension.profile.ribbon.thickness=50um`, `suspension.n_elements=3`),
    /// then resolve against the embedded material database and the file's
    /// `[[material]]`. `source` names the text in messages.
    pub fn from_toml(
        text: &str,
        source: &str,
        sets: &[String],
    ) -> Result<SuspensionModel, SuspensionFileError> {
        let parse = |text: &str, source: &str| -> Result<SuspensionFile, SuspensionFileError> {
            toml::from_str(text).map_err(|e| chained(&format!("model file {source}"), &e))
        };
        let mut m = if sets.is_empty() {
            parse(text, source)?.resolve(source)?
        } else {
            let text = crate::model::overrides::apply_checked::<SuspensionFile>(text, sets)
                .map_err(|e| chained(&format!("model file {source}"), &e))?;
            let named = format!("{source} with --set {}", sets.join(" "));
            parse(&text, &named)?.resolve(&named)?
        };
        m.file = source.to_string();
        m.sets = sets.to_vec();
        Ok(m)
    }
}

/// Strictly positive (false for NaN).
fn pos(v: f64) -> bool {
    v > 0.0
}

impl SuspensionFile {
    /// Check every field and resolve the materials; `source` names the file
    /// in messages.
    pub fn resolve(&self, source: &str) -> Result<SuspensionModel, SuspensionFileError> {
        let s = &self.suspension;
        let bad = |field: &str, v: f64, why: &str| -> SuspensionFileError {
            fail(format!("model file {source}: {field} = {v} {why}"))
        };
        if !pos(s.mass.si) {
            return Err(bad("suspension.mass", s.mass.si, "must be positive (kg)"));
        }
        if !pos(s.length.si) {
            return Err(bad(
                "suspension.length",
                s.length.si,
                "must be positive (m)",
            ));
        }
        if !pos(s.temperature.si) {
            return Err(bad(
                "suspension.temperature",
                s.temperature.si,
                "must be positive (K)",
            ));
        }
        if s.n_elements == 0 || s.n_elements > crate::noise::pendulum::MAX_ELEMENTS {
            return Err(bad(
                "suspension.n_elements",
                s.n_elements as f64,
                "must be a count from 1 to 10000",
            ));
        }
        let profile = s.profile.profile();
        profile
            .validate()
            .map_err(|e| chained(&format!("model file {source}: suspension.profile"), &e))?;
        let db = MaterialDb::embedded()
            .with_overrides(&self.material)
            .map_err(|e| chained(&format!("model file {source}: [[material]]"), &e))?;
        let material_warnings = db.warnings();
        let material = match db.get_at(&s.material, s.temperature.si) {
            Ok(m) => m.clone(),
            Err(e @ MaterialError::NotAtTemperature { .. }) => {
                return Err(fail(format!(
                    "model file {source}: suspension.temperature = {} K: {e}; give a tabulated temperature, or a [[material]] at this one",
                    s.temperature.si
                )))
            }
            Err(e) => {
                return Err(chained(
                    &format!("model file {source}: suspension.material"),
                    &e,
                ))
            }
        };
        let freqs = |v: &[Frequency], field: &str| -> Result<Vec<f64>, SuspensionFileError> {
            if v.is_empty() {
                return Err(fail(format!(
                    "model file {source}: {field} is empty; give at least one frequency"
                )));
            }
            v.iter()
                .map(|f| {
                    if f.si > 0.0 {
                        Ok(f.si)
                    } else {
                        Err(bad(field, f.si, "must hold positive frequencies (Hz)"))
                    }
                })
                .collect()
        };
        let loss_frequencies = freqs(&self.report.loss_frequencies, "report.loss_frequencies")?;
        let noise_frequencies = freqs(&self.report.noise_frequencies, "report.noise_frequencies")?;
        let c = self.report.coupling.si;
        Coupling::checked("report.coupling", c, c)
            .map_err(|e| chained(&format!("model file {source}"), &e))?;
        let mut warnings = Vec::new();
        let test_mass_kg = match &self.test_mass {
            Some(tm) => {
                let m = db.get(&tm.material).map_err(|e| {
                    chained(&format!("model file {source}: test_mass.material"), &e)
                })?;
                if !(pos(tm.diameter.si) && pos(tm.thickness.si)) {
                    return Err(fail(format!("model file {source}: test_mass.diameter and test_mass.thickness must be positive")));
                }
                let r = tm.diameter.si / 2.0;
                let kg = m.density_kg_m3 * std::f64::consts::PI * r * r * tm.thickness.si;
                if (kg / s.mass.si - 1.0).abs() > 0.05 {
                    warnings.push(format!(
                        "model file {source}: the [test_mass] cylinder weighs {kg:.3} kg but suspension.mass is {} kg",
                        s.mass.si
                    ));
                }
                Some(kg)
            }
            None => None,
        };
        Ok(SuspensionModel {
            source: source.to_string(),
            file: source.to_string(),
            sets: Vec::new(),
            name: self.model.name.clone(),
            description: self.model.description.clone(),
            suspension: SimpleSuspension {
                material,
                profile,
                n_elements: s.n_elements,
                mass_kg: s.mass.si,
                length_m: s.length.si,
                temperature_k: s.temperature.si,
            },
            loss_frequencies,
            noise_frequencies,
            coupling: Coupling::uniform(c),
            test_mass_kg,
            material_warnings,
            warnings,
        })
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The AIGO chapter-2 file (thesis sec. 6.2), shared with the report's
    /// tests.
    pub(crate) const AIGO: &str = r#"
[model]
name = "AIGO test mass on four niobium ribbons"

[suspension]
mass = "4.2 kg"
n_elements = 4
length = "300 mm"
material = "niobium"
profile = { ribbon = { thickness = "25 um", width = "3 mm" } }

[test_mass]
material = "sapphire"
diameter = "150 mm"
thickness = "60 mm"
"#;

    #[test]
    fn the_aigo_file_resolves_to_its_si_values() {
        let m = SuspensionModel::from_toml(AIGO, "aigo.toml", &[]).unwrap();
        let s = &m.suspension;
        assert_eq!((s.n_elements, s.material.name.as_str()), (4, "niobium"));
        assert_eq!((s.mass_kg, s.length_m, s.temperature_k), (4.2, 0.3, 300.0));
        assert_eq!(
            s.profile,
            Profile::Rectangle {
                thickness: 25e-6,
                width: 3e-3
            }
        );
        // the cylinder: density (embedded database) x pi 0.075^2 x 0.06 m
        let want = s_density("sapphire") * std::f64::consts::PI * 0.075 * 0.075 * 0.06;
        assert!((m.test_mass_kg.unwrap() - want).abs() < 1e-12 * want);
        assert!((want - 4.2).abs() < 0.05 * 4.2, "{want}");
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        assert_eq!(m.loss_frequencies, vec![1.0, 10.0, 100.0, 1000.0]);
        assert_eq!(m.noise_frequencies, vec![10.0, 100.0]);
    }

    fn s_density(name: &str) -> f64 {
        MaterialDb::embedded().get(name).unwrap().density_kg_m3
    }

    #[test]
    fn errors_name_the_file_the_field_and_the_set() {
        let e = SuspensionModel::from_toml(AIGO, "x.toml", &["suspension.length=-1".into()])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("x.toml with --set suspension.length=-1")
                && e.contains("suspension.length = -1 must be positive"),
            "{e}"
        );
        let bad = AIGO.replace("\"niobium\"", "\"unobtainium\"");
        let e = SuspensionModel::from_toml(&bad, "x.toml", &[])
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("model file x.toml: suspension.material: ") && e.contains("unobtainium"),
            "{e}"
        );
        let e = SuspensionModel::from_toml(AIGO, "x.toml", &["suspension.lenght=3".into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("lenght"), "{e}");
        // a mirror that does not weigh the suspended mass is a warning
        let heavy = AIGO.replace("\"60 mm\"", "\"120 mm\"");
        let m = SuspensionModel::from_toml(&heavy, "x.toml", &[]).unwrap();
        assert!(
            m.warnings.len() == 1 && m.warnings[0].contains("suspension.mass is 4.2 kg"),
            "{:?}",
            m.warnings
        );
    }
}
