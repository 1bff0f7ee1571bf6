//! The 1-D chain file (`gwsus chain`, `examples/assembly/quad-1d.toml`;
//! docs/model.md): its schema, and its resolution into the typed
//! [`Chain1d`] of [`crate::isolation::chain1d`] (materials looked up at each
//! stage's temperature, loads and tensions from the stages below).

// `!(x > 0.0)` is deliberate: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::constants::G_N;
use crate::isolation::chain1d::{Chain1d, ChainError, Stage};
use crate::material::{Material, MaterialDb, MaterialSpec};
use crate::model::assembly::BladeSpec;
use crate::units::{Acceleration, Length, Mass, Temperature};
use serde::Deserialize;

fn invalid(field: impl Into<String>, reason: impl Into<String>) -> ChainError {
    ChainError::Invalid {
        field: field.into(),
        reason: reason.into(),
    }
}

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
    #[serde(deserialize_with = "crate::units::count::range::<1, 10000, _>")]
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

    /// Resolve materials (embedded database plus the file's) and loads.
    pub fn build(&self) -> Result<Chain1d, ChainError> {
        let db = MaterialDb::embedded()
            .with_overrides(&self.material)
            .map_err(|e| invalid("material", e.to_string()))?;
        let t0 = self.chain.temperature.map(|t| t.si).unwrap_or(300.0);
        let g = self.chain.gravity.map(|g| g.si).unwrap_or(G_N);
        let theta = self.chain.vh_coupling.unwrap_or(0.0);
        // a coupling angle, rad: the small-angle form holds to 0.1 rad
        // (pygwinc's is 1e-3); 1e300 overflowed the noise to infinity
        if !(theta.is_finite() && theta.abs() <= 0.1) {
            return Err(invalid(
                "chain.vh_coupling",
                format!("{theta}: must be -0.1 to 0.1 rad (a small angle)"),
            ));
        }
        // the pendulum restoring force needs gravity pointing down: 0 or a
        // negative value gave NaN transfer functions
        if !(g.is_finite() && g > 0.0) {
            return Err(invalid(
                "chain.gravity",
                format!("{g} m/s^2: must be positive (9.80665 on Earth)"),
            ));
        }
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
        if self.stage.is_empty() {
            return Err(invalid("stage", "a chain needs at least one stage"));
        }
        let lookup = |name: &str, t: f64| -> Result<Material, String> {
            db.get_at(name, t).cloned().map_err(|e| match e {
                // the temperature is at fault, not the material (issue 15
                // item 5): say which one set it
                crate::material::MaterialError::NotAtTemperature { .. } => format!(
                    "{e}; set chain.temperature (default 300 K) or the stage's temperature to a tabulated one"
                ),
                e => e.to_string(),
            })
        };
        let mut stages = Vec::new();
        for (i, s) in self.stage.iter().enumerate() {
            let f = |x: &str| format!("stage.{}.{x}", s.name);
            let temperature_k = s.temperature.map(|t| t.si).unwrap_or(t0);
            let positive = [
                ("mass", s.mass.si),
                ("length", s.length.si),
                ("radius", s.radius.si),
                ("temperature", temperature_k),
            ];
            for (k, v) in positive {
                if !(v.is_finite() && v > 0.0) {
                    return Err(invalid(f(k), format!("{v}: must be positive")));
                }
            }
            if s.wires == 0 {
                return Err(invalid(f("wires"), "must be at least 1"));
            }
            let material =
                lookup(&s.material, temperature_k).map_err(|e| invalid(f("material"), e))?;
            let taper = match &s.taper {
                None => None,
                Some(t) => {
                    if !(t.radius.si > 0.0) {
                        return Err(invalid(f("taper.radius"), "must be positive"));
                    }
                    if !(t.length.si > 0.0 && 2.0 * t.length.si < s.length.si) {
                        return Err(invalid(
                            f("taper.length"),
                            "must be positive and less than half the fibre length",
                        ));
                    }
                    Some((t.radius.si, t.length.si))
                }
            };
            if let Some(d) = s.dilution {
                if !(d.is_finite() && d > 0.0) {
                    return Err(invalid(f("dilution"), format!("{d}: must be positive")));
                }
            }
            let blade = match &s.blade {
                None => None,
                // the chain is 1-D: its blades act along the vertical alone
                Some(b) if b.direction.is_some() || b.across_stiffness.is_some() => {
                    let sub = if b.direction.is_some() {
                        "direction"
                    } else {
                        "across_stiffness"
                    };
                    return Err(invalid(
                        f(&format!("blade.{sub}")),
                        "a 1-D chain's blades are vertical: give the tip direction and the stiffness across it in a 6-DOF assembly file",
                    ));
                }
                Some(b) => Some(
                    b.desc()
                        .resolve(temperature_k, |m| lookup(m, temperature_k))
                        .map_err(|(sub, msg)| invalid(f(&format!("blade.{sub}")), msg))?,
                ),
            };
            let continuum = match s.model.as_deref() {
                None | Some("lumped") => false,
                Some("continuum") => true,
                Some(o) => {
                    return Err(invalid(
                        f("model"),
                        format!("{o:?}: use \"lumped\" or \"continuum\""),
                    ))
                }
            };
            let wire_vertical = s.wire_vertical.unwrap_or(true);
            if !continuum && !wire_vertical && blade.is_none() {
                return Err(invalid(
                    f("wire_vertical"),
                    "without the wire and without a blade the stage has no vertical spring",
                ));
            }
            let load: f64 = self.stage[i..].iter().map(|t| t.mass.si).sum();
            stages.push(Stage {
                name: s.name.clone(),
                mass_kg: s.mass.si,
                length_m: s.length.si,
                n_wires: s.wires,
                material,
                radius_m: s.radius.si,
                taper,
                dilution: s.dilution,
                blade,
                temperature_k,
                continuum,
                wire_vertical,
                te_stress,
                tension_n: load * g / s.wires as f64,
            });
        }
        Ok(Chain1d {
            name: self.chain.name.clone(),
            theta,
            stages,
        })
    }
}

/// Load a chain from TOML text.
pub fn load_chain(text: &str) -> Result<Chain1d, ChainError> {
    ChainFile::parse(text)?.build()
}
