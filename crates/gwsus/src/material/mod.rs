//! Suspension and body materials: the embedded database and user overrides.
//!
//! The database (`data/materials.toml`, embedded at build time) holds the
//! materials of thesis Tables 2.1-2.3 at 300 K and 20 K, the standard values
//! the thesis omits (Young's modulus, Poisson ratio, d ln E/dT, dissipation
//! depth) and the body materials the thesis uses. Every value carries its
//! source in [`Material::sources`].
//!
//! A model file may define new materials or override database ones:
//!
//! ```toml
//! [[material]]
//! name = "my-silica"
//! base = "fused-silica"
//! dissipation_depth = "30 um"
//! ```
//!
//! ```
//! use gwsus::material::MaterialDb;
//! let db = MaterialDb::embedded();
//! let nb = db.get("niobium").unwrap();
//! assert_eq!(nb.density_kg_m3, 8570.0);
//! let nb20 = db.get_at("niobium", 20.0).unwrap();
//! assert_eq!(nb20.thermal_conductivity_w_per_m_k, 229.0);
//! ```

pub mod loss;

use crate::units::{
    Density, Dimensionless, Length, PerKelvin, Pressure, SpecificHeat, Temperature,
    ThermalConductivity,
};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How the surface of an element adds loss (thesis sec. 2.3.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum SurfaceModel {
    /// No separate surface loss: the bulk loss is that of element-size samples.
    None,
    /// Gretarsson's dissipation-depth model, thesis eqs. 2.5-2.7.
    Depth,
    /// Niobium's geometry-dependent law Q = 1e7 (V/S)^(1/2), V/S in metres
    /// (thesis sec. 2.3.2 and eq. 2.21, read as 1/Q).
    Niobium,
}

/// A material with all properties resolved, in SI units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Database name, e.g. `"fused-silica"`.
    pub name: String,
    /// A short description.
    pub description: String,
    /// Temperature at which the properties hold, K.
    pub temperature_k: f64,
    /// Volume density, kg/m^3.
    pub density_kg_m3: f64,
    /// Young's modulus, Pa.
    pub youngs_modulus_pa: f64,
    /// Poisson ratio.
    pub poisson_ratio: f64,
    /// Breaking (ultimate tensile) strength, Pa.
    pub breaking_strength_pa: f64,
    /// Bulk loss angle (structural, frequency independent).
    pub loss_bulk: f64,
    /// Surface-loss model.
    pub surface_model: SurfaceModel,
    /// Dissipation depth d_s for [`SurfaceModel::Depth`], m.
    pub dissipation_depth_m: Option<f64>,
    /// Linear thermal expansion coefficient alpha, 1/K.
    pub thermal_expansion_per_k: f64,
    /// Thermal conductivity kappa, W/(m K).
    pub thermal_conductivity_w_per_m_k: f64,
    /// Specific heat C (per unit mass), J/(kg K).
    pub specific_heat_j_per_kg_k: f64,
    /// Temperature coefficient of Young's modulus, (1/E) dE/dT, 1/K.
    pub dlne_dt_per_k: f64,
    /// Safe working stress as a fraction of the breaking strength.
    pub working_stress_fraction: f64,
    /// Source of each value, by field name.
    pub sources: BTreeMap<String, String>,
}

impl Material {
    /// Shear modulus G = E / (2 (1 + nu)), Pa.
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Safe working stress, Pa (thesis sec. 2.3.1).
    pub fn working_stress_pa(&self) -> f64 {
        self.working_stress_fraction * self.breaking_strength_pa
    }

    /// Thermal diffusivity kappa / (rho C), m^2/s.
    pub fn thermal_diffusivity_m2_s(&self) -> f64 {
        self.thermal_conductivity_w_per_m_k / (self.density_kg_m3 * self.specific_heat_j_per_kg_k)
    }

    /// Values that are possible but implausible for a solid (issue 15
    /// item 6): each a sentence naming the material, the field, the value and
    /// the range of known solids. They are warnings, not errors: an unusual
    /// material may be meant. The ranges hold every embedded material at
    /// every tabulated temperature with room to spare (a test checks).
    ///
    /// | field | plausible | known extremes |
    /// | --- | --- | --- |
    /// | density | 100 to 25 000 kg/m^3 | aerogels aside, osmium 22 600 |
    /// | Young's modulus | 1e7 to 1.5e12 Pa | soft polymers; diamond 1.05e12 |
    /// | breaking strength | 1e5 Pa to 1.5e11 Pa, below E | graphene's 1.3e11 |
    /// | bulk loss angle | up to 0.1 | lossy polymers |
    /// | thermal expansion | magnitude up to 1e-3 /K | polymers 2e-4 |
    /// | thermal conductivity | 1e-3 to 1e5 W/(m K) | pure sapphire near 30 K |
    /// | specific heat | up to 1e5 J/(kg K) | hydrogen-rich solids 1e4 |
    pub fn plausibility_warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        let mut check = |field: &str, v: f64, lo: f64, hi: f64, unit: &str| {
            if !(lo..=hi).contains(&v) {
                w.push(format!(
                    "material \"{}\" at {} K: {field} = {v:e} {unit} is outside {lo:e} to {hi:e} {unit}, the range of known solids; check the value and its unit",
                    self.name, self.temperature_k
                ));
            }
        };
        check("density", self.density_kg_m3, 100.0, 2.5e4, "kg/m^3");
        check("youngs_modulus", self.youngs_modulus_pa, 1e7, 1.5e12, "Pa");
        check(
            "breaking_strength",
            self.breaking_strength_pa,
            1e5,
            1.5e11_f64.min(self.youngs_modulus_pa.max(1e5)),
            "Pa",
        );
        check("loss_bulk", self.loss_bulk, 0.0, 0.1, "");
        check(
            "thermal_expansion",
            self.thermal_expansion_per_k,
            -1e-3,
            1e-3,
            "1/K",
        );
        check(
            "thermal_conductivity",
            self.thermal_conductivity_w_per_m_k,
            1e-3,
            1e5,
            "W/(m K)",
        );
        check(
            "specific_heat",
            self.specific_heat_j_per_kg_k,
            0.0,
            1e5,
            "J/(kg K)",
        );
        w
    }

    fn validate(&self) -> Result<(), MaterialError> {
        let bad = |field: &str, value: f64, reason: &str| MaterialError::Invalid {
            name: self.name.clone(),
            field: field.to_string(),
            value,
            reason: reason.to_string(),
        };
        let positive = [
            ("temperature", self.temperature_k),
            ("density", self.density_kg_m3),
            ("youngs_modulus", self.youngs_modulus_pa),
            ("breaking_strength", self.breaking_strength_pa),
            ("thermal_conductivity", self.thermal_conductivity_w_per_m_k),
            ("specific_heat", self.specific_heat_j_per_kg_k),
        ];
        for (field, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(field, v, "must be positive"));
            }
        }
        if !(self.loss_bulk.is_finite() && self.loss_bulk >= 0.0) {
            return Err(bad("loss_bulk", self.loss_bulk, "must be zero or positive"));
        }
        if !(self.poisson_ratio > -1.0 && self.poisson_ratio < 0.5) {
            return Err(bad(
                "poisson_ratio",
                self.poisson_ratio,
                "must lie between -1 and 0.5",
            ));
        }
        if !(self.working_stress_fraction > 0.0 && self.working_stress_fraction <= 1.0) {
            return Err(bad(
                "working_stress",
                self.working_stress_fraction,
                "must be a fraction in (0, 1]",
            ));
        }
        if !self.thermal_expansion_per_k.is_finite() {
            return Err(bad(
                "thermal_expansion",
                self.thermal_expansion_per_k,
                "must be finite",
            ));
        }
        if !self.dlne_dt_per_k.is_finite() {
            return Err(bad("dlne_dt", self.dlne_dt_per_k, "must be finite"));
        }
        match (self.surface_model, self.dissipation_depth_m) {
            (SurfaceModel::Depth, None) => {
                return Err(MaterialError::Missing {
                    name: self.name.clone(),
                    field: "dissipation_depth".into(),
                })
            }
            (_, Some(ds)) if !(ds.is_finite() && ds >= 0.0) => {
                return Err(bad("dissipation_depth", ds, "must be zero or positive"))
            }
            _ => {}
        }
        Ok(())
    }
}

/// A material as written in a file: every property optional, with an
/// optional `base` material to start from.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Name of the new (or overridden) material.
    pub name: String,
    /// Database material whose values are taken for fields not given.
    #[serde(default)]
    pub base: Option<String>,
    /// Description.
    #[serde(default)]
    pub description: Option<String>,
    /// Temperature of the properties.
    #[serde(default)]
    pub temperature: Option<Temperature>,
    /// Density.
    #[serde(default)]
    pub density: Option<Density>,
    /// Young's modulus.
    #[serde(default)]
    pub youngs_modulus: Option<Pressure>,
    /// Poisson ratio.
    #[serde(default)]
    pub poisson_ratio: Option<Dimensionless>,
    /// Breaking strength.
    #[serde(default)]
    pub breaking_strength: Option<Pressure>,
    /// Bulk loss angle.
    #[serde(default)]
    pub loss_bulk: Option<Dimensionless>,
    /// Surface-loss model.
    #[serde(default)]
    pub surface_model: Option<SurfaceModel>,
    /// Dissipation depth.
    #[serde(default)]
    pub dissipation_depth: Option<Length>,
    /// Thermal expansion coefficient.
    #[serde(default)]
    pub thermal_expansion: Option<PerKelvin>,
    /// Thermal conductivity.
    #[serde(default)]
    pub thermal_conductivity: Option<ThermalConductivity>,
    /// Specific heat.
    #[serde(default)]
    pub specific_heat: Option<SpecificHeat>,
    /// (1/E) dE/dT.
    #[serde(default)]
    pub dlne_dt: Option<PerKelvin>,
    /// Working stress fraction.
    #[serde(default)]
    pub working_stress: Option<Dimensionless>,
    /// Sources of the values given.
    #[serde(default)]
    pub source: BTreeMap<String, String>,
}

/// Errors from the material database.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialError {
    /// No material of that name.
    #[error("unknown material {name:?}; known materials: {}", known.join(", "))]
    Unknown {
        /// the name asked for
        name: String,
        /// the names that exist
        known: Vec<String>,
    },
    /// The material exists, but not at that temperature.
    #[error("material {name:?} is not tabulated at {temperature_k} K; it is at {}", available.iter().map(|t| format!("{t} K")).collect::<Vec<_>>().join(", "))]
    NotAtTemperature {
        /// the name asked for
        name: String,
        /// the temperature asked for
        temperature_k: f64,
        /// the temperatures available
        available: Vec<f64>,
    },
    /// A required property is missing from a material without a base.
    #[error(
        "material {name:?}: {field} is missing (give it, or a `base` material to take it from)"
    )]
    Missing {
        /// material name
        name: String,
        /// field name
        field: String,
    },
    /// A property has an unphysical value.
    #[error("material {name:?}: {field} = {value} {reason}")]
    Invalid {
        /// material name
        name: String,
        /// field name
        field: String,
        /// the value
        value: f64,
        /// what is wrong
        reason: String,
    },
    /// The database file itself did not parse (a build defect).
    #[error("material data: {0}")]
    Parse(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DbFile {
    material: Vec<MaterialSpec>,
}

/// The material database: embedded materials plus any user definitions.
#[derive(Clone, Debug)]
pub struct MaterialDb {
    materials: Vec<Material>,
}

/// The embedded database text.
pub const EMBEDDED_TOML: &str = include_str!("../../data/materials.toml");

/// Temperatures closer than this are the same table entry, K.
const TEMPERATURE_MATCH_K: f64 = 1.0;

impl MaterialDb {
    /// The embedded database.
    pub fn embedded() -> Self {
        // The embedded file is checked by the tests; failing here is a build defect.
        Self::from_toml(EMBEDDED_TOML).expect("embedded material database is valid")
    }

    /// A database from TOML text with `[[material]]` tables (no bases).
    pub fn from_toml(text: &str) -> Result<Self, MaterialError> {
        let file: DbFile = toml::from_str(text).map_err(|e| MaterialError::Parse(e.to_string()))?;
        let mut db = MaterialDb {
            materials: Vec::new(),
        };
        for spec in &file.material {
            db.add(spec)?;
        }
        Ok(db)
    }

    /// All materials, in database order.
    pub fn all(&self) -> &[Material] {
        &self.materials
    }

    /// Materials tabulated at `temperature_k` (within 1 K).
    pub fn at_temperature(&self, temperature_k: f64) -> Vec<&Material> {
        self.materials
            .iter()
            .filter(|m| (m.temperature_k - temperature_k).abs() < TEMPERATURE_MATCH_K)
            .collect()
    }

    /// The material `name` at room temperature (300 K) if tabulated there,
    /// otherwise its only entry.
    pub fn get(&self, name: &str) -> Result<&Material, MaterialError> {
        let entries: Vec<&Material> = self.materials.iter().filter(|m| m.name == name).collect();
        match entries.as_slice() {
            [] => Err(self.unknown(name)),
            [only] => Ok(only),
            many => Ok(many
                .iter()
                .copied()
                .find(|m| (m.temperature_k - 300.0).abs() < TEMPERATURE_MATCH_K)
                .unwrap_or(many[0])),
        }
    }

    /// The material `name` as tabulated at `temperature_k` (within 1 K).
    pub fn get_at(&self, name: &str, temperature_k: f64) -> Result<&Material, MaterialError> {
        let entries: Vec<&Material> = self.materials.iter().filter(|m| m.name == name).collect();
        if entries.is_empty() {
            return Err(self.unknown(name));
        }
        entries
            .iter()
            .copied()
            .find(|m| (m.temperature_k - temperature_k).abs() < TEMPERATURE_MATCH_K)
            .ok_or_else(|| MaterialError::NotAtTemperature {
                name: name.to_string(),
                temperature_k,
                available: entries.iter().map(|m| m.temperature_k).collect(),
            })
    }

    fn unknown(&self, name: &str) -> MaterialError {
        let mut known: Vec<String> = Vec::new();
        for m in &self.materials {
            if !known.contains(&m.name) {
                known.push(m.name.clone());
            }
        }
        MaterialError::Unknown {
            name: name.to_string(),
            known,
        }
    }

    /// Resolve a file's material definition against this database.
    pub fn resolve(&self, spec: &MaterialSpec) -> Result<Material, MaterialError> {
        let base = match &spec.base {
            Some(b) => Some(match spec.temperature {
                Some(t) => self.get_at(b, t.si)?,
                None => self.get(b)?,
            }),
            None => None,
        };
        let name = spec.name.clone();
        let need = |v: Option<f64>, from_base: Option<f64>, field: &str| {
            v.or(from_base).ok_or_else(|| MaterialError::Missing {
                name: name.clone(),
                field: field.to_string(),
            })
        };
        let mut sources = base.map(|b| b.sources.clone()).unwrap_or_default();
        for (k, v) in &spec.source {
            sources.insert(k.clone(), v.clone());
        }
        if base.is_some() {
            // Overridden values are the user's, not the database's.
            for field in spec_fields_given(spec) {
                if !spec.source.contains_key(field) {
                    sources.insert(field.to_string(), "user override".to_string());
                }
            }
        }
        let m = Material {
            name: spec.name.clone(),
            description: spec
                .description
                .clone()
                .or_else(|| base.map(|b| b.description.clone()))
                .unwrap_or_default(),
            temperature_k: need(
                spec.temperature.map(|q| q.si),
                base.map(|b| b.temperature_k).or(Some(300.0)),
                "temperature",
            )?,
            density_kg_m3: need(
                spec.density.map(|q| q.si),
                base.map(|b| b.density_kg_m3),
                "density",
            )?,
            youngs_modulus_pa: need(
                spec.youngs_modulus.map(|q| q.si),
                base.map(|b| b.youngs_modulus_pa),
                "youngs_modulus",
            )?,
            poisson_ratio: need(
                spec.poisson_ratio.map(|q| q.si),
                base.map(|b| b.poisson_ratio),
                "poisson_ratio",
            )?,
            breaking_strength_pa: need(
                spec.breaking_strength.map(|q| q.si),
                base.map(|b| b.breaking_strength_pa),
                "breaking_strength",
            )?,
            loss_bulk: need(
                spec.loss_bulk.map(|q| q.si),
                base.map(|b| b.loss_bulk),
                "loss_bulk",
            )?,
            surface_model: spec
                .surface_model
                .or(base.map(|b| b.surface_model))
                .unwrap_or(if spec.dissipation_depth.is_some() {
                    SurfaceModel::Depth
                } else {
                    SurfaceModel::None
                }),
            dissipation_depth_m: spec
                .dissipation_depth
                .map(|q| q.si)
                .or(base.and_then(|b| b.dissipation_depth_m)),
            thermal_expansion_per_k: need(
                spec.thermal_expansion.map(|q| q.si),
                base.map(|b| b.thermal_expansion_per_k),
                "thermal_expansion",
            )?,
            thermal_conductivity_w_per_m_k: need(
                spec.thermal_conductivity.map(|q| q.si),
                base.map(|b| b.thermal_conductivity_w_per_m_k),
                "thermal_conductivity",
            )?,
            specific_heat_j_per_kg_k: need(
                spec.specific_heat.map(|q| q.si),
                base.map(|b| b.specific_heat_j_per_kg_k),
                "specific_heat",
            )?,
            dlne_dt_per_k: spec
                .dlne_dt
                .map(|q| q.si)
                .or(base.map(|b| b.dlne_dt_per_k))
                .unwrap_or(0.0),
            working_stress_fraction: spec
                .working_stress
                .map(|q| q.si)
                .or(base.map(|b| b.working_stress_fraction))
                .unwrap_or(0.25),
            sources,
        };
        m.validate()?;
        Ok(m)
    }

    /// Add (or replace, for the same name and temperature) a material.
    pub fn add(&mut self, spec: &MaterialSpec) -> Result<&Material, MaterialError> {
        let m = self.resolve(spec)?;
        let pos = self.materials.iter().position(|x| {
            x.name == m.name && (x.temperature_k - m.temperature_k).abs() < TEMPERATURE_MATCH_K
        });
        let idx = match pos {
            Some(i) => {
                self.materials[i] = m;
                i
            }
            None => {
                self.materials.push(m);
                self.materials.len() - 1
            }
        };
        Ok(&self.materials[idx])
    }

    /// [`Material::plausibility_warnings`] of every material in the
    /// database, in order. The library does not print them: a caller (the
    /// CLI prints `warning: ...` on stderr) decides.
    pub fn warnings(&self) -> Vec<String> {
        self.materials
            .iter()
            .flat_map(Material::plausibility_warnings)
            .collect()
    }

    /// This database with a file's `[[material]]` definitions added in order
    /// (later ones may use earlier ones as `base`).
    pub fn with_overrides(mut self, specs: &[MaterialSpec]) -> Result<Self, MaterialError> {
        // one file defines a (name, temperature) once: a second definition
        // would silently replace the first (issue 15 item 6)
        let mut seen: Vec<(String, f64)> = Vec::new();
        for s in specs {
            let m = self.add(s)?;
            let key = (m.name.clone(), m.temperature_k);
            if seen
                .iter()
                .any(|(n, t)| *n == key.0 && (t - key.1).abs() < TEMPERATURE_MATCH_K)
            {
                return Err(MaterialError::Invalid {
                    name: key.0,
                    field: "temperature".into(),
                    value: key.1,
                    reason: "K: this [[material]] is defined twice in the file at this temperature; keep one".into(),
                });
            }
            seen.push(key);
        }
        Ok(self)
    }
}

fn spec_fields_given(s: &MaterialSpec) -> Vec<&'static str> {
    let mut v = Vec::new();
    let mut push = |given: bool, name: &'static str| {
        if given {
            v.push(name)
        }
    };
    push(s.density.is_some(), "density");
    push(s.youngs_modulus.is_some(), "youngs_modulus");
    push(s.poisson_ratio.is_some(), "poisson_ratio");
    push(s.breaking_strength.is_some(), "breaking_strength");
    push(s.loss_bulk.is_some(), "loss_bulk");
    push(s.surface_model.is_some(), "surface_model");
    push(s.dissipation_depth.is_some(), "dissipation_depth");
    push(s.thermal_expansion.is_some(), "thermal_expansion");
    push(s.thermal_conductivity.is_some(), "thermal_conductivity");
    push(s.specific_heat.is_some(), "specific_heat");
    push(s.dlne_dt.is_some(), "dlne_dt");
    push(s.working_stress.is_some(), "working_stress");
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_materials_are_plausible_and_a_5e12_pa_modulus_warns() {
        let db = MaterialDb::embedded();
        assert_eq!(db.warnings(), Vec::<String>::new());
        let spec: MaterialSpec =
            toml::from_str("name = \"niobium\"\nbase = \"niobium\"\nyoungs_modulus = 5e12")
                .unwrap();
        let w = db.clone().with_overrides(&[spec]).unwrap().warnings();
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].contains("youngs_modulus = 5e12"), "{}", w[0]);
        assert!(w[0].contains("niobium"), "{}", w[0]);
    }

    #[test]
    fn embedded_database_is_complete_and_sourced() {
        let db = MaterialDb::embedded();
        for name in [
            "steel-c85",
            "niobium",
            "fused-silica",
            "silicon",
            "sapphire",
            "aluminium",
            "brass",
            "stainless-steel",
            "tungsten",
        ] {
            let m = db.get(name).unwrap();
            assert_eq!(m.temperature_k, 300.0, "{name}");
            for field in [
                "density",
                "youngs_modulus",
                "breaking_strength",
                "loss_bulk",
                "thermal_expansion",
                "thermal_conductivity",
                "specific_heat",
            ] {
                assert!(
                    m.sources.contains_key(field),
                    "{name}: no source for {field}"
                );
            }
        }
        for name in ["sapphire", "silicon", "niobium"] {
            assert_eq!(db.get_at(name, 20.0).unwrap().temperature_k, 20.0);
        }
    }

    #[test]
    fn thesis_tables_are_transcribed() {
        let db = MaterialDb::embedded();
        // Table 2.1: loss, strength, density.
        let t21 = [
            ("steel-c85", 2e-4, 3e9, 7800.0),
            ("niobium", 3e-7, 0.4e9, 8570.0),
            ("fused-silica", 6e-8, 4e9, 2200.0),
            ("silicon", 3e-8, 1e9, 2330.0),
            ("sapphire", 3e-9, 2e9, 4000.0),
        ];
        for (n, phi, s, rho) in t21 {
            let m = db.get(n).unwrap();
            assert_eq!(
                (m.loss_bulk, m.breaking_strength_pa, m.density_kg_m3),
                (phi, s, rho),
                "{n}"
            );
        }
        // Table 2.3 at 20 K.
        let t23 = [
            ("sapphire", 2e-10, 1.2e-8, 15700.0),
            ("silicon", 6e-10, 3.7e-9, 4940.0),
            ("niobium", 2e-8, 2.4e-7, 229.0),
        ];
        for (n, phi, a, k) in t23 {
            let m = db.get_at(n, 20.0).unwrap();
            assert_eq!(
                (
                    m.loss_bulk,
                    m.thermal_expansion_per_k,
                    m.thermal_conductivity_w_per_m_k
                ),
                (phi, a, k),
                "{n}"
            );
        }
    }

    #[test]
    fn overrides_take_base_values() {
        let db = MaterialDb::embedded();
        let spec: MaterialSpec = toml::from_str(
            "name = \"thin-silica\"\nbase = \"fused-silica\"\ndissipation_depth = \"30 um\"",
        )
        .unwrap();
        let m = db.resolve(&spec).unwrap();
        approx::assert_relative_eq!(m.dissipation_depth_m.unwrap(), 30e-6, max_relative = 1e-12);
        assert_eq!(m.density_kg_m3, 2200.0);
        assert_eq!(m.sources["dissipation_depth"], "user override");
    }

    #[test]
    fn errors_name_the_problem() {
        let db = MaterialDb::embedded();
        let e = db.get("unobtainium").unwrap_err().to_string();
        assert!(
            e.contains("unobtainium") && e.contains("fused-silica"),
            "{e}"
        );
        let e = db.get_at("fused-silica", 20.0).unwrap_err().to_string();
        assert!(e.contains("300 K"), "{e}");
        let spec: MaterialSpec = toml::from_str("name = \"x\"\ndensity = \"1 kg/m^3\"").unwrap();
        let e = db.resolve(&spec).unwrap_err().to_string();
        assert!(e.contains("youngs_modulus is missing"), "{e}");
        let spec: MaterialSpec =
            toml::from_str("name = \"x\"\nbase = \"niobium\"\ndensity = -3").unwrap();
        let e = db.resolve(&spec).unwrap_err().to_string();
        assert!(e.contains("density") && e.contains("positive"), "{e}");
        let bad = toml::from_str::<MaterialSpec>("name = \"x\"\ndensity = \"3 m\"");
        assert!(bad.unwrap_err().to_string().contains("expected a density"));
        let bad = toml::from_str::<MaterialSpec>("name = \"x\"\ndensty = 3");
        assert!(bad.unwrap_err().to_string().contains("densty"));
    }
}
