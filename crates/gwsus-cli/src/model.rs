//! The chapter-2 model file: one mass on N identical uniform elements.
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
//! The full 6-DOF assembly format of ARCHITECTURE.md will replace this; the
//! report code only depends on [`Model::suspension`].

use anyhow::{bail, Context, Result};
use gwsus::material::{MaterialDb, MaterialSpec};
use gwsus::noise::pendulum::{Coupling, SimpleSuspension};
use gwsus::section::Profile;
use gwsus::units::{Dimensionless, Frequency, Length, Mass, Temperature};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The embedded default model (the AIGO test mass of thesis ch. 6).
pub const AIGO_TOML: &str = include_str!("../models/aigo.toml");

/// The file as written.
#[derive(Deserialize, Serialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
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
#[serde(deny_unknown_fields)]
pub struct SuspensionSpec {
    /// Suspended mass.
    pub mass: Mass,
    /// Number of identical elements, 1 to 10000.
    #[serde(deserialize_with = "gwsus::units::count::range::<1, 10000, _>")]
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
    fn profile(self) -> Profile {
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
pub struct Model {
    /// Where it came from ("embedded AIGO model" or the path).
    pub source: String,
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
    /// Warnings found while reading (printed by the caller).
    pub warnings: Vec<String>,
}

impl Model {
    /// The embedded AIGO model, with `--set` overrides (see
    /// [`Model::from_toml`]).
    pub fn embedded(sets: &[String]) -> Result<Model> {
        Model::from_toml(AIGO_TOML, "embedded AIGO model", sets)
    }

    /// Read a model file and apply `--set` overrides.
    pub fn from_path(path: &Path, sets: &[String]) -> Result<Model> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read model file {}", path.display()))?;
        Model::from_toml(&text, &path.display().to_string(), sets)
    }

    /// Parse model text, apply `--set key=value` overrides (dotted keys into
    /// the TOML, values in TOML syntax or bare strings: `suspension.length=
    /// "250 mm"`, `suspension.profile.ribbon.thickness=50um`,
    /// `suspension.n_elements=3`), then resolve. `source` names the text in
    /// messages.
    pub fn from_toml(text: &str, source: &str, sets: &[String]) -> Result<Model> {
        if sets.is_empty() {
            let file: ModelFile =
                toml::from_str(text).with_context(|| format!("model file {source}"))?;
            return file.resolve(source);
        }
        let text = crate::commands::apply_sets::<ModelFile>(text, sets)
            .with_context(|| format!("model file {source}"))?;
        let source = format!("{source} with --set {}", sets.join(" "));
        let file: ModelFile =
            toml::from_str(&text).with_context(|| format!("model file {source}"))?;
        file.resolve(&source)
    }
}

/// Strictly positive (false for NaN).
fn pos(v: f64) -> bool {
    v > 0.0
}

impl ModelFile {
    fn resolve(&self, source: &str) -> Result<Model> {
        let s = &self.suspension;
        let bad = |field: &str, v: f64, why: &str| -> anyhow::Error {
            anyhow::anyhow!("model file {source}: {field} = {v} {why}")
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
        if s.n_elements == 0 || s.n_elements > gwsus::noise::pendulum::MAX_ELEMENTS {
            return Err(bad(
                "suspension.n_elements",
                s.n_elements as f64,
                "must be a count from 1 to 10000",
            ));
        }
        let profile = s.profile.profile();
        profile
            .validate()
            .with_context(|| format!("model file {source}: suspension.profile"))?;
        let db = MaterialDb::embedded()
            .with_overrides(&self.material)
            .with_context(|| format!("model file {source}: [[material]]"))?;
        crate::output::print_warnings(&format!("model file {source}"), &db.warnings());
        let material = match db.get_at(&s.material, s.temperature.si) {
            Ok(m) => m.clone(),
            Err(e @ gwsus::material::MaterialError::NotAtTemperature { .. }) => bail!(
                "model file {source}: suspension.temperature = {} K: {e}; give a tabulated temperature, or a [[material]] at this one",
                s.temperature.si
            ),
            Err(e) => {
                return Err(e).with_context(|| format!("model file {source}: suspension.material"))
            }
        };
        let freqs = |v: &[Frequency], field: &str| -> Result<Vec<f64>> {
            if v.is_empty() {
                bail!("model file {source}: {field} is empty; give at least one frequency");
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
            .with_context(|| format!("model file {source}"))?;
        let mut warnings = Vec::new();
        let test_mass_kg = match &self.test_mass {
            Some(tm) => {
                let m = db
                    .get(&tm.material)
                    .with_context(|| format!("model file {source}: test_mass.material"))?;
                if !(pos(tm.diameter.si) && pos(tm.thickness.si)) {
                    bail!("model file {source}: test_mass.diameter and test_mass.thickness must be positive");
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
        Ok(Model {
            source: source.to_string(),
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
            warnings,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_model_resolves() {
        let m = Model::embedded(&[]).unwrap();
        assert_eq!(m.suspension.n_elements, 4);
        assert_eq!(m.suspension.material.name, "niobium");
        assert!((m.test_mass_kg.unwrap() - 4.24).abs() < 0.01);
        assert!(m.warnings.is_empty());
    }

    #[test]
    fn example_file_is_the_embedded_model() {
        assert_eq!(include_str!("../../../examples/aigo.toml"), AIGO_TOML);
    }

    #[test]
    fn set_overrides() {
        let m = Model::from_toml(
            AIGO_TOML,
            "aigo",
            &[
                "suspension.length=\"250 mm\"".into(),
                "suspension.profile.ribbon.thickness=50um".into(),
                "suspension.n_elements=3".into(),
            ],
        )
        .unwrap();
        assert!((m.suspension.length_m - 0.25).abs() < 1e-15);
        assert_eq!(m.suspension.n_elements, 3);
        assert!(
            matches!(m.suspension.profile, Profile::Rectangle { thickness, .. } if (thickness - 50e-6).abs() < 1e-15)
        );
        let e = Model::from_toml(AIGO_TOML, "aigo", &["suspension.lenght=3".into()]).unwrap_err();
        assert!(format!("{e:#}").contains("lenght"), "{e:#}");
        assert!(Model::from_toml(AIGO_TOML, "aigo", &["oops".into()]).is_err());
    }

    #[test]
    fn errors_name_file_field_and_value() {
        let bad = AIGO_TOML.replace("length = \"300 mm\"", "length = \"4 kg\"");
        let e = format!("{:#}", Model::from_toml(&bad, "x.toml", &[]).unwrap_err());
        assert!(
            e.contains("x.toml") && e.contains("length") && e.contains("4 kg"),
            "{e}"
        );
        let bad = AIGO_TOML.replace("material = \"niobium\"", "material = \"unobtainium\"");
        let e = format!("{:#}", Model::from_toml(&bad, "x.toml", &[]).unwrap_err());
        assert!(
            e.contains("suspension.material") && e.contains("unobtainium"),
            "{e}"
        );
        let bad = AIGO_TOML.replace("thickness = \"25 um\"", "thickness = \"-25 um\"");
        let e = format!("{:#}", Model::from_toml(&bad, "x.toml", &[]).unwrap_err());
        assert!(e.contains("thickness") && e.contains("positive"), "{e}");
        let bad = AIGO_TOML.replace("n_elements = 4", "n_elements = 4\nlenght = 3");
        let e = format!("{:#}", Model::from_toml(&bad, "x.toml", &[]).unwrap_err());
        assert!(e.contains("lenght"), "{e}");
    }
}
