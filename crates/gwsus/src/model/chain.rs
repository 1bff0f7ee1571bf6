//! The 1-D chain file (`gwsus chain`, `examples/assembly/quad-1d.toml`;
//! docs/model.md): its schema, and its resolution into the typed
//! [`Chain1d`] of [`crate::isolation::chain1d`] (materials looked up at each
//! stage's temperature, loads and tensions from the stages below).

// `!(x > 0.0)` is deliberate: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::constants::G_N;
use crate::isolation::chain1d::{invalid, Chain1d, ChainError, StageDesc};
use crate::material::{MaterialDb, MaterialSpec};
use crate::model::assembly::BladeSpec;
use crate::units::{Acceleration, Length, Mass, Temperature};
use serde::Deserialize;

/// A chain file (`examples/assembly/quad-1d.toml`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainFile {
    /// `[chain]`
    pub chain: ChainSection,
    /// `[[material]]` additions and overrides.
    #[serde(default)]
    pub material: Vec<MaterialSpec>,
    /// `[[stage]]`, top first.
    pub stage: Vec<StageSpec>,
}

/// `[chain]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainSection {
    /// Name.
    pub name: String,
    /// Temperature of every stage without its own (default 300 K).
    #[serde(default)]
    pub temperature: Option<Temperature>,
    /// Gravity (default 9.80665 m/s^2).
    #[serde(default)]
    pub gravity: Option<Acceleration>,
    /// Vertical-to-beam coupling angle theta, rad (default 0).
    #[serde(default)]
    pub vh_coupling: Option<f64>,
    /// Thermoelastic strength of the wires: `"stress"` (default, Cagnoli
    /// and Willems 2002 with the static stress, as pygwinc) or `"linear"`
    /// (E alpha^2 T / (rho C), thesis eq. 2.9, as the 6-DOF assembly).
    #[serde(default)]
    pub thermoelastic: Option<String>,
}

/// A tapered fibre's thick ends.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaperSpec {
    /// End radius.
    pub radius: Length,
    /// Length of each end.
    pub length: Length,
}

/// `[[stage]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageSpec {
    /// Name.
    pub name: String,
    /// Mass of the stage's body.
    pub mass: Mass,
    /// Wire length (the pendulum length).
    pub length: Length,
    /// Number of wires, 1 to 10000.
    #[serde(deserialize_with = "crate::model::de::count::range::<1, 10000, _>")]
    pub wires: usize,
    /// Wire material.
    pub material: String,
    /// Wire radius (a tapered fibre's middle radius).
    pub radius: Length,
    /// Tapered fibre ends.
    #[serde(default)]
    pub taper: Option<TaperSpec>,
    /// Dilution factor of the horizontal loss (default `L / d_bend`).
    #[serde(default)]
    pub dilution: Option<f64>,
    /// Blade spring at the top of the wires (vertical, in series).
    #[serde(default)]
    pub blade: Option<BladeSpec>,
    /// Temperature (default: the chain's).
    #[serde(default)]
    pub temperature: Option<Temperature>,
    /// `"lumped"` (default) or `"continuum"` (violin and bounce modes).
    #[serde(default)]
    pub model: Option<String>,
    /// Include the wires' axial compliance in the vertical spring of a
    /// lumped stage (default true; pygwinc's upper stages use the blade
    /// alone).
    #[serde(default)]
    pub wire_vertical: Option<bool>,
}

impl ChainFile {
    /// Parse chain text.
    pub fn parse(text: &str) -> Result<ChainFile, ChainError> {
        toml::from_str(text).map_err(|e| ChainError::Parse(e.to_string()))
    }

    /// Resolve materials (embedded database plus the file's) and loads,
    /// through [`Chain1d::builder`].
    pub fn build(&self) -> Result<Chain1d, ChainError> {
        let db = MaterialDb::embedded()
            .with_overrides(&self.material)
            .map_err(|e| invalid("material", e.to_string()))?;
        let te_stress = match self.chain.thermoelastic.as_deref() {
            None | Some("stress") => true,
            Some("linear") => false,
            Some(o) => {
                return Err(invalid(
                    "chain.thermoelastic",
                    format!("{o:?}: use \"stress\" or \"linear\""),
                ))
            }
        };
        let mut b = Chain1d::builder(&self.chain.name)
            .materials(db)
            .temperature(self.chain.temperature.map(|t| t.si).unwrap_or(300.0))
            .gravity(self.chain.gravity.map(|g| g.si).unwrap_or(G_N))
            .vh_coupling(self.chain.vh_coupling.unwrap_or(0.0))
            .stress_thermoelastic(te_stress);
        for s in &self.stage {
            let continuum = match s.model.as_deref() {
                None | Some("lumped") => false,
                Some("continuum") => true,
                Some(o) => {
                    return Err(invalid(
                        format!("stage.{}.model", s.name),
                        format!("{o:?}: use \"lumped\" or \"continuum\""),
                    ))
                }
            };
            b = b.stage(StageDesc {
                name: s.name.clone(),
                mass_kg: s.mass.si,
                length_m: s.length.si,
                wires: s.wires,
                material: s.material.clone(),
                radius_m: s.radius.si,
                taper: s.taper.as_ref().map(|t| (t.radius.si, t.length.si)),
                ribbon: None,
                dilution: s.dilution,
                blade: s.blade.as_ref().map(BladeSpec::desc),
                temperature_k: s.temperature.map(|t| t.si),
                continuum,
                wire_vertical: s.wire_vertical.unwrap_or(true),
            });
        }
        b.build()
    }
}

/// Load a chain from TOML text.
pub fn load_chain(text: &str) -> Result<Chain1d, ChainError> {
    ChainFile::parse(text)?.build()
}
