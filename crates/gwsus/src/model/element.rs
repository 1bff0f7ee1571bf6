//! The element-problem file (TOML), see `docs/elements.md`.
//!
//! ```toml
//! [element]
//! name = "fs-fibre"
//! load = "7.4 kg"                 # or tension = "72.6 N"
//! top = "clamped"                 # "pinned", or { mass = "..", inertia = "..", spring = "..", rotational_spring = ".." }
//! bottom = "clamped"
//! [[element.section]]
//! length = "0.40 m"
//! material = "fused-silica"
//! fibre = { radius = "236 um" }   # or ribbon = { thickness, width, thin_along = "x" | "y" | "30 deg" }
//!                                 # or tube = { outer_diameter, wall }, or bar = { x, y }
//! ```
//!
//! or, instead of sections, `preset = "orthogonal-ribbon"` with its named
//! parameters in `[element]` (see [`PresetParams`]).

use crate::element::{presets, ElementError, ElementProblem, EndCondition, Section};
use crate::material::{MaterialDb, MaterialSpec};
use crate::section::Profile;
use crate::units::{
    Angle, Force, Inertia, Length, Mass, RotationalStiffness, Stiffness, Temperature,
};
use serde::Deserialize;

/// A whole element-problem file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementFile {
    /// The element problem.
    pub element: ElementSpec,
    /// Material definitions and overrides.
    #[serde(default)]
    pub material: Vec<MaterialSpec>,
}

/// An end condition as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum EndSpec {
    /// `"clamped"`, `"pinned"` or `"free"`
    Name(String),
    /// a body on springs
    Body(BodySpec),
}

/// A body at an end: every field optional (zero).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// mass
    pub mass: Option<Mass>,
    /// rotational inertia
    pub inertia: Option<Inertia>,
    /// translational spring to ground
    pub spring: Option<Stiffness>,
    /// rotational spring to ground
    pub rotational_spring: Option<RotationalStiffness>,
}

/// Orientation of a ribbon's thin direction.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum ThinAlong {
    /// an angle with a unit ("30 deg"), or "x" / "y"
    Text(String),
    /// an angle in rad
    Number(f64),
}

impl ThinAlong {
    /// The angle of the thin direction from x about the vertical, rad; the
    /// error message says what is valid.
    pub fn angle(&self) -> Result<f64, String> {
        match self {
            ThinAlong::Number(v) => Ok(*v),
            ThinAlong::Text(t) => match t.trim() {
                "x" => Ok(0.0),
                "y" => Ok(std::f64::consts::FRAC_PI_2),
                s => s
                    .parse::<Angle>()
                    .map(|a| a.get())
                    .map_err(|e| format!("{e} (give \"x\", \"y\" or an angle such as \"30 deg\")")),
            },
        }
    }
}

impl SectionSpec {
    /// The cross-section and its angle about the element axis (rad), shared
    /// by element-problem files and assembly models. Errors are
    /// `(sub-field, message)`, the sub-field relative to this section
    /// (`"fibre"`, `"ribbon.thin_along"`, or `""` for the section itself).
    pub fn profile(&self) -> Result<(Profile, f64), (&'static str, String)> {
        let given = [
            self.fibre.is_some(),
            self.ribbon.is_some(),
            self.tube.is_some(),
            self.bar.is_some(),
        ]
        .iter()
        .filter(|x| **x)
        .count();
        if given != 1 {
            return Err((
                "",
                format!("give exactly one of fibre, ribbon, tube, bar (got {given})"),
            ));
        }
        let (profile, angle) = if let Some(f) = &self.fibre {
            let radius = match (f.radius, f.diameter) {
                (Some(r), None) => r.get(),
                (None, Some(d)) => d.get() / 2.0,
                _ => return Err(("fibre", "give `radius` or `diameter`".to_string())),
            };
            (Profile::Round { radius }, 0.0)
        } else if let Some(r) = &self.ribbon {
            let ang = match &r.thin_along {
                Some(t) => t.angle().map_err(|e| ("ribbon.thin_along", e))?,
                None => 0.0,
            };
            (
                Profile::Rectangle {
                    thickness: r.thickness.get(),
                    width: r.width.get(),
                },
                ang,
            )
        } else if let Some(t) = &self.tube {
            (
                Profile::Tube {
                    outer_radius: t.outer_diameter.get() / 2.0,
                    wall: t.wall.get(),
                },
                0.0,
            )
        } else {
            let b = self.bar.as_ref().expect("exactly one profile");
            (
                Profile::Rectangle {
                    thickness: b.x.get(),
                    width: b.y.get(),
                },
                0.0,
            )
        };
        Ok((profile, angle))
    }
}

/// A round profile.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FibreSpec {
    /// radius (or give `diameter`)
    #[serde(default)]
    pub radius: Option<Length>,
    /// diameter (or give `radius`)
    #[serde(default)]
    pub diameter: Option<Length>,
}
/// A ribbon profile.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RibbonSpec {
    /// thickness
    pub thickness: Length,
    /// width
    pub width: Length,
    /// thin direction ("x" default)
    pub thin_along: Option<ThinAlong>,
}
/// A tube profile.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TubeSpec {
    /// outer diameter
    pub outer_diameter: Length,
    /// wall thickness
    pub wall: Length,
}
/// A bar profile with its dimensions along global x and y.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BarSpec {
    /// dimension along x
    pub x: Length,
    /// dimension along y
    pub y: Length,
}

/// One section as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionSpec {
    /// length
    pub length: Length,
    /// material name
    pub material: String,
    /// round fibre
    pub fibre: Option<FibreSpec>,
    /// ribbon
    pub ribbon: Option<RibbonSpec>,
    /// tube
    pub tube: Option<TubeSpec>,
    /// bar
    pub bar: Option<BarSpec>,
}

/// Named parameters of presets (all optional; each preset says which it
/// needs).
///
/// - `fibre`: material, length, radius
/// - `ribbon`: material, length, thickness, width, thin_along
/// - `orthogonal-ribbon`: material, length, thickness, width, flexure_length
/// - `bar-flexure`: material, length, flexure_length, flexure_thickness,
///   width, bar_thickness
/// - `tube`: material, length, flexure_length, flexure_thickness,
///   flexure_width, outer_diameter, wall
/// - `tapered-fibre`: material, length, radius_top, radius_bottom, pieces
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PresetParams {
    /// material name
    pub material: Option<String>,
    /// total length
    pub length: Option<Length>,
    /// fibre radius
    pub radius: Option<Length>,
    /// ribbon thickness
    pub thickness: Option<Length>,
    /// ribbon or bar width
    pub width: Option<Length>,
    /// ribbon orientation
    pub thin_along: Option<ThinAlong>,
    /// flexure length
    pub flexure_length: Option<Length>,
    /// flexure thickness
    pub flexure_thickness: Option<Length>,
    /// flexure width
    pub flexure_width: Option<Length>,
    /// bar thickness (along x)
    pub bar_thickness: Option<Length>,
    /// tube outer diameter
    pub outer_diameter: Option<Length>,
    /// tube wall
    pub wall: Option<Length>,
    /// taper radius at the top
    pub radius_top: Option<Length>,
    /// taper radius at the bottom
    pub radius_bottom: Option<Length>,
    /// number of sections of a taper
    #[serde(
        default,
        deserialize_with = "crate::model::de::count::option::<1, 1000, _>"
    )]
    pub pieces: Option<usize>,
}

/// The `[element]` table.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementSpec {
    /// name
    pub name: Option<String>,
    /// supported load (tension = load x g)
    pub load: Option<Mass>,
    /// tension
    pub tension: Option<Force>,
    /// top end (default clamped)
    pub top: Option<EndSpec>,
    /// bottom end (default clamped)
    pub bottom: Option<EndSpec>,
    /// temperature for thermoelastic loss and thermal noise
    pub temperature: Option<Temperature>,
    /// number of elements sharing the load (ribbon surface-loss factor)
    #[serde(
        default,
        deserialize_with = "crate::model::de::count::option::<1, 10000, _>"
    )]
    pub n_elements: Option<usize>,
    /// apply the Poisson correction of loaded dimensions (sec. 3.3)
    #[serde(default)]
    pub poisson: bool,
    /// tension-dependent thermoelastic loss
    #[serde(default)]
    pub nonlinear_thermoelastic: bool,
    /// accept sections thinner than the dissipation depth (extrapolating
    /// the surface-loss model)
    #[serde(default)]
    pub allow_thin_sections: bool,
    /// sections, top first
    #[serde(default)]
    pub section: Vec<SectionSpec>,
    /// a preset instead of sections
    pub preset: Option<String>,
    /// preset parameters
    #[serde(flatten)]
    pub params: PresetParams,
}

fn need<T: Copy>(v: Option<T>, preset: &str, field: &str) -> Result<T, ElementError> {
    v.ok_or_else(|| ElementError::File(format!("element.{field}: preset {preset:?} needs it")))
}

impl ElementFile {
    /// Parse file text.
    pub fn parse(text: &str) -> Result<Self, ElementError> {
        toml::from_str(text).map_err(|e| ElementError::File(e.to_string()))
    }

    /// Build the element problem, resolving materials against `db` plus the
    /// file's `[[material]]` definitions.
    pub fn problem(&self, db: &MaterialDb) -> Result<ElementProblem, ElementError> {
        // the database is copied only when the file adds materials (a sweep
        // builds one problem per point)
        let owned;
        let db = if self.material.is_empty() {
            db
        } else {
            owned = db
                .clone()
                .with_overrides(&self.material)
                .map_err(|e| ElementError::File(e.to_string()))?;
            &owned
        };
        let e = &self.element;
        let name = e.name.clone().unwrap_or_else(|| "element".into());
        let temp = e.temperature.map(|t| t.get());
        let mat = |n: &str, field: &str| -> Result<crate::material::Material, ElementError> {
            let m = match temp {
                Some(t) => db.get_at(n, t),
                None => db.get(n),
            };
            m.cloned().map_err(|er| match er {
                crate::material::MaterialError::NotAtTemperature { .. } => ElementError::File(format!(
                    "element.temperature = {} K: {er} (needed by {field}); give a tabulated temperature, or a [[material]] at this one",
                    temp.unwrap_or(f64::NAN)
                )),
                _ => ElementError::File(format!("{field}: {er}")),
            })
        };
        let mut sections: Vec<Section> = Vec::new();
        if let Some(p) = &e.preset {
            if !e.section.is_empty() {
                return Err(ElementError::File(
                    "element: give either `preset` or `[[element.section]]`, not both".into(),
                ));
            }
            let q = &e.params;
            let m = mat(
                need(q.material.as_deref(), p, "material")?,
                "element.material",
            )?;
            let g = |v: Option<Length>, f: &str| need(v.map(|x| x.get()), p, f);
            let len = g(q.length, "length")?;
            sections = match p.as_str() {
                "fibre" => presets::fibre(&m, len, g(q.radius, "radius")?),
                "ribbon" => {
                    let ang = match &q.thin_along {
                        Some(t) => t.angle().map_err(|e| ElementError::File(format!("element.thin_along: {e}")))?,
                        None => 0.0,
                    };
                    presets::ribbon(&m, len, g(q.thickness, "thickness")?, g(q.width, "width")?, ang)
                }
                "orthogonal-ribbon" => presets::orthogonal_ribbon(
                    &m,
                    len,
                    g(q.flexure_length, "flexure_length")?,
                    g(q.thickness, "thickness")?,
                    g(q.width, "width")?,
                ),
                "bar-flexure" => presets::bar_flexure(
                    &m,
                    len,
                    g(q.flexure_length, "flexure_length")?,
                    g(q.flexure_thickness, "flexure_thickness")?,
                    g(q.width, "width")?,
                    g(q.bar_thickness, "bar_thickness")?,
                ),
                "tube" => presets::tube(
                    &m,
                    len,
                    g(q.flexure_length, "flexure_length")?,
                    g(q.flexure_thickness, "flexure_thickness")?,
                    g(q.flexure_width, "flexure_width")?,
                    g(q.outer_diameter, "outer_diameter")?,
                    g(q.wall, "wall")?,
                ),
                "tapered-fibre" => presets::tapered_fibre(
                    &m,
                    len,
                    g(q.radius_top, "radius_top")?,
                    g(q.radius_bottom, "radius_bottom")?,
                    q.pieces.unwrap_or(20),
                ),
                other => {
                    return Err(ElementError::File(format!(
                        "element.preset = {other:?}: unknown; presets are fibre, ribbon, orthogonal-ribbon, bar-flexure, tube, tapered-fibre"
                    )))
                }
            };
        } else {
            for (i, s) in e.section.iter().enumerate() {
                let field = format!("element.section[{i}]");
                let m = mat(&s.material, &format!("{field}.material"))?;
                let (profile, angle) = s.profile().map_err(|(sub, msg)| {
                    let f = if sub.is_empty() {
                        field.clone()
                    } else {
                        format!("{field}.{sub}")
                    };
                    ElementError::File(format!("{f}: {msg}"))
                })?;
                sections.push(Section {
                    length: s.length.get(),
                    profile,
                    material: m,
                    angle,
                });
            }
        }
        let end = |s: &Option<EndSpec>, f: &str| -> Result<EndCondition, ElementError> {
            Ok(match s {
                None => EndCondition::clamped(),
                Some(EndSpec::Name(n)) => match n.as_str() {
                    "clamped" => EndCondition::clamped(),
                    "pinned" => EndCondition::pinned(),
                    "free" => EndCondition::body(0.0, 0.0, 0.0, 0.0),
                    o => {
                        return Err(ElementError::File(format!(
                            "element.{f} = {o:?}: give \"clamped\", \"pinned\", \"free\" or {{ mass, inertia, spring, rotational_spring }}"
                        )))
                    }
                },
                Some(EndSpec::Body(b)) => EndCondition::body(
                    b.mass.map_or(0.0, |x| x.get()),
                    b.inertia.map_or(0.0, |x| x.get()),
                    b.spring.map_or(0.0, |x| x.get()),
                    b.rotational_spring.map_or(0.0, |x| x.get()),
                ),
            })
        };
        let mut b = ElementProblem::builder(name)
            .sections(sections)
            .poisson(e.poisson)
            .n_elements(e.n_elements.unwrap_or(1))
            .allow_thin_sections(e.allow_thin_sections)
            .nonlinear_thermoelastic(e.nonlinear_thermoelastic);
        if let Some(t) = temp {
            b = b.temperature_k(t);
        }
        if let Some(l) = e.load {
            b = b.load_kg(l.get());
        }
        if let Some(t) = e.tension {
            b = b.tension_n(t.get());
        }
        b.top(end(&e.top, "top")?)
            .bottom(end(&e.bottom, "bottom")?)
            .build()
    }
}

pub use crate::element::poisson_correct;
