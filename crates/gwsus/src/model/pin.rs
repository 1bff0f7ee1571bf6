//! The contact-pin file (TOML) of `gwsus pin`, see `docs/pin.md`.
//!
//! ```toml
//! name = "AIGO niobium peg"
//! [load]
//! mass = "4.2 kg"           # the suspended test mass
//! pins = 4                  # pins at the test mass sharing its weight
//! [pin]
//! variant = "peg"           # or "hook", with angle = "15 deg"
//! material = "niobium"      # Young's modulus and Poisson ratio
//! yield_strength = "105 MPa"
//! diameter = "3 mm"
//! inserted_length = "6 mm"
//! exposed_length = "6 mm"
//! boss_diameter = "4 mm"
//! boss_length = "4 mm"
//! [hole]
//! diameter = "3 mm"
//! depth = "6 mm"
//! loss = 1e-3               # optional: loss angle at the hole's surface
//! [element]                 # optional: the element's stress and safety
//! material = "niobium"
//! ribbon = { width = "2 mm", thickness = "100 um" }   # or fibre = { radius }
//! ```

use crate::material::{MaterialDb, MaterialSpec};
use crate::pin::{hole_surface_m2, PinDesign, PinGeometry, Variant, HOLE_LOSS_BUDGET};
use crate::units::{Angle, Length, Mass, Pressure};
use serde::Deserialize;

/// A whole pin file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinFile {
    /// A name for the design.
    #[serde(default)]
    pub name: Option<String>,
    /// What the pins carry.
    pub load: LoadSpec,
    /// The pin.
    pub pin: PinSpec,
    /// The hole in the test mass.
    pub hole: HoleSpec,
    /// The suspension element, for its stress.
    #[serde(default)]
    pub element: Option<ElementSpec>,
    /// Material definitions and overrides.
    #[serde(default)]
    pub material: Vec<MaterialSpec>,
}

/// `[load]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// The suspended mass.
    pub mass: Mass,
    /// Pins sharing the weight at the test mass.
    pub pins: usize,
}

/// `[pin]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinSpec {
    /// `"peg"` (default) or `"hook"`.
    #[serde(default)]
    pub variant: Option<String>,
    /// Hook only: the element's angle from vertical in the y-z plane.
    #[serde(default)]
    pub angle: Option<Angle>,
    /// Pin material (database name).
    pub material: String,
    /// Yield strength of the pin (the database has breaking strengths).
    pub yield_strength: Pressure,
    /// Shaft diameter.
    pub diameter: Length,
    /// Shaft length in the hole (default: the hole depth).
    #[serde(default)]
    pub inserted_length: Option<Length>,
    /// Shaft length between the hole's mouth and the boss.
    pub exposed_length: Length,
    /// Boss diameter.
    pub boss_diameter: Length,
    /// Boss length.
    pub boss_length: Length,
}

/// `[hole]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoleSpec {
    /// Hole diameter.
    pub diameter: Length,
    /// Hole depth.
    pub depth: Length,
    /// Loss angle at the hole's surface, if known.
    #[serde(default)]
    pub loss: Option<f64>,
}

/// `[element]`: the suspension element on the pin.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementSpec {
    /// Element material (for its breaking strength).
    pub material: String,
    /// A ribbon's cross-section.
    #[serde(default)]
    pub ribbon: Option<RibbonSpec>,
    /// A round fibre's cross-section.
    #[serde(default)]
    pub fibre: Option<FibreSpec>,
}

/// A ribbon cross-section.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RibbonSpec {
    /// width
    pub width: Length,
    /// thickness
    pub thickness: Length,
}

/// A fibre cross-section.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FibreSpec {
    /// radius
    pub radius: Length,
}

/// A pin file turned into a design, with what the report needs besides.
#[derive(Clone, Debug)]
pub struct PinModel {
    /// The design's name.
    pub name: String,
    /// The design, ready to solve.
    pub design: PinDesign,
    /// Pin material name.
    pub pin_material: String,
    /// Element material name, when given.
    pub element_material: Option<String>,
    /// Hole diameter, m.
    pub hole_diameter_m: f64,
    /// Hole depth, m.
    pub hole_depth_m: f64,
    /// Surface of one hole, m^2.
    pub hole_surface_m2: f64,
    /// Loss angle at the hole's surface, when given.
    pub hole_loss: Option<f64>,
    /// The budget of that loss (Gras et al., thesis sec. 4.5).
    pub hole_loss_budget: f64,
}

/// An error in a pin file: the field and what is wrong.
#[derive(Debug, thiserror::Error)]
pub enum PinFileError {
    /// TOML syntax or schema.
    #[error("{0}")]
    Toml(#[from] toml::de::Error),
    /// A value out of range, or inconsistent with another.
    #[error("{field}: {reason}")]
    Field {
        /// The field, as the file spells it.
        field: String,
        /// What is wrong and what would be valid.
        reason: String,
    },
    /// A material lookup.
    #[error("{field}: {error}")]
    Material {
        /// The field naming the material.
        field: String,
        /// The database's error.
        error: crate::material::MaterialError,
    },
}

fn field(f: &str, reason: impl Into<String>) -> PinFileError {
    PinFileError::Field {
        field: f.to_string(),
        reason: reason.into(),
    }
}

impl PinFile {
    /// Parse a pin file.
    pub fn from_toml(text: &str) -> Result<Self, PinFileError> {
        Ok(toml::from_str(text)?)
    }

    /// Check the file and turn it into a design.
    pub fn to_model(&self) -> Result<PinModel, PinFileError> {
        let db = MaterialDb::embedded()
            .with_overrides(&self.material)
            .map_err(|error| PinFileError::Material {
                field: "material".into(),
                error,
            })?;
        let pm = db
            .get(&self.pin.material)
            .map_err(|error| PinFileError::Material {
                field: "pin.material".into(),
                error,
            })?;
        let (hd, depth) = (self.hole.diameter.si, self.hole.depth.si);
        for (f, v) in [("hole.diameter", hd), ("hole.depth", depth)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(field(f, format!("{v} m: must be finite and positive")));
            }
        }
        let d = self.pin.diameter.si;
        if d > hd {
            return Err(field(
                "pin.diameter",
                format!(
                    "{:.4} mm is wider than the hole ({:.4} mm, hole.diameter)",
                    d * 1e3,
                    hd * 1e3
                ),
            ));
        }
        let inserted = self.pin.inserted_length.map(|l| l.si).unwrap_or(depth);
        if inserted > depth {
            return Err(field(
                "pin.inserted_length",
                format!(
                    "{:.4} mm is deeper than the hole ({:.4} mm, hole.depth)",
                    inserted * 1e3,
                    depth * 1e3
                ),
            ));
        }
        let variant = match self.pin.variant.as_deref().unwrap_or("peg") {
            "peg" => {
                if self.pin.angle.is_some() {
                    return Err(field(
                        "pin.angle",
                        "is for variant = \"hook\" only (a peg's element is vertical)",
                    ));
                }
                Variant::Peg
            }
            "hook" => Variant::Hook {
                angle_rad: self.pin.angle.map(|a| a.si).ok_or_else(|| {
                    field(
                        "pin.angle",
                        "a hook needs the element's angle from vertical (e.g. \"15 deg\")",
                    )
                })?,
            },
            other => {
                return Err(field(
                    "pin.variant",
                    format!("\"{other}\" is not a variant; use \"peg\" or \"hook\""),
                ))
            }
        };
        if let Some(l) = self.hole.loss {
            if !(l.is_finite() && (0.0..1.0).contains(&l)) {
                return Err(field(
                    "hole.loss",
                    format!("{l}: a loss angle is finite, in [0, 1)"),
                ));
            }
        }
        let (area, strength, element_material) = match &self.element {
            None => (None, None, None),
            Some(e) => {
                let em = db
                    .get(&e.material)
                    .map_err(|error| PinFileError::Material {
                        field: "element.material".into(),
                        error,
                    })?;
                let area = match (&e.ribbon, &e.fibre) {
                    (Some(r), None) => r.width.si * r.thickness.si,
                    (None, Some(f)) => std::f64::consts::PI * f.radius.si.powi(2),
                    _ => return Err(field(
                        "element",
                        "give exactly one of ribbon = { width, thickness } or fibre = { radius }",
                    )),
                };
                (
                    Some(area),
                    Some(em.breaking_strength_pa),
                    Some(em.name.clone()),
                )
            }
        };
        let design = PinDesign {
            geometry: PinGeometry {
                shaft_diameter_m: d,
                inserted_length_m: inserted,
                exposed_length_m: self.pin.exposed_length.si,
                boss_diameter_m: self.pin.boss_diameter.si,
                boss_length_m: self.pin.boss_length.si,
                youngs_modulus_pa: pm.youngs_modulus_pa,
                poisson_ratio: pm.poisson_ratio,
                yield_strength_pa: self.pin.yield_strength.si,
            },
            variant,
            mass_kg: self.load.mass.si,
            pins: self.load.pins,
            element_area_m2: area,
            element_breaking_strength_pa: strength,
        };
        Ok(PinModel {
            name: self.name.clone().unwrap_or_else(|| "pin".into()),
            design,
            pin_material: pm.name.clone(),
            element_material,
            hole_diameter_m: hd,
            hole_depth_m: depth,
            hole_surface_m2: hole_surface_m2(hd, depth),
            hole_loss: self.hole.loss,
            hole_loss_budget: HOLE_LOSS_BUDGET,
        })
    }
}
