//! Model files: an assembly in TOML (docs/model.md is the reference).
//!
//! ```toml
//! [model]
//! name = "AIGO test mass on four niobium ribbons"
//! temperature = "300 K"
//!
//! [[body]]
//! name = "tm"
//! material = "sapphire"
//! shape = { cylinder = { diameter = "150 mm", thickness = "60 mm", axis = "x" } }
//!
//! [[element]]
//! name = "ribbon"
//! mirror = ["x", "y"]          # four copies: ribbon-1 .. ribbon-4
//! top = { body = "ground", at = ["5 mm", "75 mm", "300 mm"] }
//! bottom = { body = "tm", at = ["5 mm", "75 mm", "0 mm"] }
//! section = [ { length = "300 mm", material = "niobium",
//!               ribbon = { thickness = "25 um", width = "3 mm", thin_along = "x" } } ]
//!
//! [readout]
//! body = "tm"
//! spot = ["-30 mm", "0 mm", "0 mm"]
//! beam = [1, 0, 0]
//! ```
//!
//! Attachment offsets (`at`, `points`) are from the body's centre of mass
//! (for ground, from the global origin), in global axes. Every error names
//! the field (`element.ribbon.bottom.body`, `body.tm.inertia`).

use super::blade::{Blade, BladeSpec, BladedMember};
use super::wire::{MasslessWire, WireSection};
use super::{
    invalid, Anchor, Assembly, AssemblyError, AssemblyParts, Attachment, Body, Member, Readout,
    SectionRating, Spring,
};
use crate::dynamics::EndStiffness;
use crate::element::{Element, Section};
use crate::material::loss::LossOptions;
use crate::material::{Material, MaterialDb, MaterialSpec};
use crate::units::{
    Acceleration, Energy, Force, Frequency, Inertia, Length, Mass, RotationalStiffness, Stiffness,
    Temperature,
};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// A whole model file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// `[model]`
    pub model: ModelSection,
    /// `[[material]]` overrides and new materials.
    #[serde(default)]
    pub material: Vec<MaterialSpec>,
    /// `[[body]]`
    #[serde(default)]
    pub body: Vec<BodySpec>,
    /// `[ground]` (named points on ground).
    #[serde(default)]
    pub ground: Option<GroundSpec>,
    /// `[[element]]`
    #[serde(default)]
    pub element: Vec<ElementSpec>,
    /// `[[spring]]`
    #[serde(default)]
    pub spring: Vec<SpringSpec>,
    /// `[readout]`
    #[serde(default)]
    pub readout: Option<ReadoutSpec>,
}

/// `[model]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSection {
    /// Name.
    pub name: String,
    /// Temperature (default 300 K).
    #[serde(default)]
    pub temperature: Option<Temperature>,
    /// Gravity (default 9.80665 m/s^2).
    #[serde(default)]
    pub gravity: Option<Acceleration>,
    /// How `[[element]]` members are modelled: `"exact"` (the default: the
    /// distributed-mass element of `crate::element`, with violin, bounce and
    /// torsion modes) or `"massless"` (the lumped model's massless wire).
    #[serde(default)]
    pub elements: Option<String>,
}

/// How the members of a model are built (`[model] elements`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ElementKind {
    /// Massless wire (quasi-static end stiffness; the lumped model).
    Massless,
    /// Exact distributed-mass element.
    Exact,
}

/// Inertia: three principal values (global axes) or a full 3 x 3 tensor.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum InertiaSpec {
    /// `[Ixx, Iyy, Izz]`
    Diagonal([Inertia; 3]),
    /// `[[Ixx, Ixy, Ixz], [..], [..]]`
    Full([[Inertia; 3]; 3]),
}

/// A body shape.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    /// Solid cylinder.
    Cylinder {
        /// diameter
        diameter: Length,
        /// length along the axis
        thickness: Length,
        /// axis direction: "x" (default: a mirror facing the beam), "y" or "z"
        #[serde(default)]
        axis: Option<String>,
    },
    /// Solid box with edges along the axes.
    Box {
        /// edge along x
        x: Length,
        /// edge along y
        y: Length,
        /// edge along z
        z: Length,
    },
}

/// `[[body]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Name.
    pub name: String,
    /// Mass (default: shape volume x material density).
    #[serde(default)]
    pub mass: Option<Mass>,
    /// Inertia about the centre of mass (default: from the shape).
    #[serde(default)]
    pub inertia: Option<InertiaSpec>,
    /// Material of the shape.
    #[serde(default)]
    pub material: Option<String>,
    /// Shape.
    #[serde(default)]
    pub shape: Option<ShapeSpec>,
    /// Centre of mass (default: the origin).
    #[serde(default)]
    pub position: Option<[Length; 3]>,
    /// Named attachment points, offsets from the centre of mass.
    #[serde(default)]
    pub points: BTreeMap<String, [Length; 3]>,
}

/// `[ground]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundSpec {
    /// Named points on ground (global coordinates).
    #[serde(default)]
    pub points: BTreeMap<String, [Length; 3]>,
}

/// One end of an element or spring.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndSpec {
    /// Body name, or `"ground"`.
    pub body: String,
    /// Offset from the body's centre of mass (ground: global position).
    #[serde(default)]
    pub at: Option<[Length; 3]>,
    /// A named point of the body instead of `at`.
    #[serde(default)]
    pub point: Option<String>,
}

pub use crate::element::file::{BarSpec, FibreSpec, RibbonSpec, SectionSpec, ThinAlong, TubeSpec};

/// `[[element]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementSpec {
    /// Name (with `mirror`, the copies are NAME-1 .. NAME-N).
    pub name: String,
    /// Upper end.
    pub top: EndSpec,
    /// Lower end.
    pub bottom: EndSpec,
    /// Sections, top first.
    pub section: Vec<SectionSpec>,
    /// Temperature for noise (default: the model's).
    #[serde(default)]
    pub temperature: Option<Temperature>,
    /// Symmetric copies: mirror the attachment offsets in x, y or both
    /// (`["x"]`: 2 elements, `["x", "y"]`: 4).
    #[serde(default)]
    pub mirror: Vec<String>,
    /// A blade spring between the top attachment point and the element's
    /// top end (vertical, massless, with loss; one per copy).
    #[serde(default)]
    pub blade: Option<BladeSpec>,
    /// Accept sections thinner than the material's surface-loss depth (a
    /// 25 um tube wall of fused silica), extrapolating the surface-loss
    /// model as the thesis does (sec. 4.4.9); refused otherwise.
    #[serde(default)]
    pub allow_thin_sections: bool,
}

/// Diagonal spring stiffness.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringDiag {
    /// x
    #[serde(default)]
    pub x: Option<Stiffness>,
    /// y
    #[serde(default)]
    pub y: Option<Stiffness>,
    /// z
    #[serde(default)]
    pub z: Option<Stiffness>,
    /// about x
    #[serde(default)]
    pub rx: Option<RotationalStiffness>,
    /// about y
    #[serde(default)]
    pub ry: Option<RotationalStiffness>,
    /// about z
    #[serde(default)]
    pub rz: Option<RotationalStiffness>,
}

/// Spring preload (force and moment on the `to` body).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PreloadSpec {
    /// force along x
    #[serde(default)]
    pub x: Option<Force>,
    /// force along y
    #[serde(default)]
    pub y: Option<Force>,
    /// force along z
    #[serde(default)]
    pub z: Option<Force>,
    /// moment about x
    #[serde(default)]
    pub rx: Option<Energy>,
    /// moment about y
    #[serde(default)]
    pub ry: Option<Energy>,
    /// moment about z
    #[serde(default)]
    pub rz: Option<Energy>,
}

/// `[[spring]]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringSpec {
    /// Name.
    pub name: String,
    /// First point.
    pub from: EndSpec,
    /// Second point.
    pub to: EndSpec,
    /// Diagonal stiffness.
    #[serde(default)]
    pub stiffness: Option<SpringDiag>,
    /// Full 6 x 6 stiffness, SI numbers (added to `stiffness`).
    #[serde(default)]
    pub matrix: Option<[[f64; 6]; 6]>,
    /// Preload.
    #[serde(default)]
    pub preload: Option<PreloadSpec>,
    /// Loss: a number (structural loss angle) or a law, `{ viscous = {
    /// angle = 1e-3, at = "1 Hz" } }`, `{ debye = { peak = 1e-3, at =
    /// "10 Hz" } }`, `{ table = { frequency = ["1 Hz", "10 Hz"], angle =
    /// [1e-4, 2e-4] } }` (see `assembly::spring_loss`).
    #[serde(default)]
    pub loss: Option<SpringLossSpec>,
    /// Temperature for noise.
    #[serde(default)]
    pub temperature: Option<Temperature>,
}

/// A spring's loss in a model file: a number or a law.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum SpringLossSpec {
    /// Structural loss angle.
    Angle(f64),
    /// A frequency-dependent law.
    Law(SpringLossLaw),
}

/// The laws of [`SpringLossSpec`].
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
pub enum SpringLossLaw {
    /// `{ structural = 1e-4 }`
    Structural(f64),
    /// `{ viscous = { angle = 1e-3, at = "1 Hz" } }`: phi = angle f / at.
    Viscous {
        /// loss angle at `at`
        angle: f64,
        /// reference frequency
        at: Frequency,
    },
    /// `{ debye = { peak = 1e-3, at = "10 Hz" } }`: a relaxation peak.
    Debye {
        /// the peak loss angle
        peak: f64,
        /// the peak frequency
        at: Frequency,
    },
    /// `{ table = { frequency = [...], angle = [...] } }`: log-log
    /// interpolation, constant outside.
    Table {
        /// frequencies
        frequency: Vec<Frequency>,
        /// loss angles
        angle: Vec<f64>,
    },
}

impl SpringLossSpec {
    /// The library's loss law.
    pub fn law(self) -> super::spring_loss::SpringLoss {
        use super::spring_loss::SpringLoss as L;
        match self {
            SpringLossSpec::Angle(a) | SpringLossSpec::Law(SpringLossLaw::Structural(a)) => {
                L::Structural(a)
            }
            SpringLossSpec::Law(SpringLossLaw::Viscous { angle, at }) => L::Viscous {
                angle,
                at_hz: at.si,
            },
            SpringLossSpec::Law(SpringLossLaw::Debye { peak, at }) => L::Debye {
                peak_angle: peak,
                peak_hz: at.si,
            },
            SpringLossSpec::Law(SpringLossLaw::Table { frequency, angle }) => L::Table {
                frequency_hz: frequency.iter().map(|f| f.si).collect(),
                angle,
            },
        }
    }
}

/// `[readout]`
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReadoutSpec {
    /// Body name.
    pub body: String,
    /// Spot, offset from the centre of mass (default 0).
    #[serde(default)]
    pub spot: Option<[Length; 3]>,
    /// Beam direction (default [1, 0, 0]).
    #[serde(default)]
    pub beam: Option<[f64; 3]>,
}

/// A model loaded from a file: the assembly and the resolved materials.
#[derive(Debug)]
pub struct LoadedModel {
    /// The assembly, equilibrium solved.
    pub assembly: Assembly,
    /// The material database with the file's overrides.
    pub materials: MaterialDb,
}

fn si3(v: &[Length; 3]) -> [f64; 3] {
    [v[0].si, v[1].si, v[2].si]
}

impl ModelFile {
    /// Parse model text.
    pub fn parse(text: &str) -> Result<ModelFile, AssemblyError> {
        toml::from_str(text).map_err(|e| AssemblyError::Parse(e.to_string()))
    }

    /// Build the assembly (materials from `db` plus the file's overrides).
    pub fn build(&self, db: &MaterialDb) -> Result<LoadedModel, AssemblyError> {
        let db = db.clone().with_overrides(&self.material)?;
        let kind = match self.model.elements.as_deref().map(str::trim) {
            Some("massless") => ElementKind::Massless,
            None | Some("exact") => ElementKind::Exact,
            Some(other) => {
                return Err(invalid(
                    "model.elements",
                    format!("{other:?}: use \"exact\" or \"massless\""),
                ))
            }
        };
        let temperature_k = self.model.temperature.map(|t| t.si).unwrap_or(300.0);
        let gravity = self
            .model
            .gravity
            .map(|g| g.si)
            .unwrap_or(crate::constants::G_N);
        let material = |name: &str, field: &str| -> Result<Material, AssemblyError> {
            match db.get_at(name, temperature_k) {
                Ok(m) => Ok(m.clone()),
                Err(crate::material::MaterialError::Unknown { known, .. }) => Err(invalid(
                    field,
                    format!("unknown material {name:?}; known: {}", known.join(", ")),
                )),
                Err(e) => Err(invalid(field, e.to_string())),
            }
        };
        // bodies
        let mut bodies = Vec::new();
        for b in &self.body {
            let f = |x: &str| format!("body.{}.{x}", b.name);
            if b.name == "ground" {
                return Err(invalid(
                    "body.ground",
                    "\"ground\" is reserved for the fixed ground",
                ));
            }
            let shape_mass = match (&b.shape, &b.material) {
                (Some(s), Some(m)) => {
                    let rho = material(m, &f("material"))?.density_kg_m3;
                    Some(rho * shape_volume(s))
                }
                _ => None,
            };
            let mass = b.mass.map(|m| m.si).or(shape_mass).ok_or_else(|| {
                invalid(f("mass"), "missing: give `mass`, or `shape` and `material`")
            })?;
            let inertia = match (&b.inertia, &b.shape) {
                (Some(InertiaSpec::Diagonal(d)), _) => {
                    let mut i = [[0.0; 3]; 3];
                    for k in 0..3 {
                        i[k][k] = d[k].si;
                    }
                    i
                }
                (Some(InertiaSpec::Full(m)), _) => {
                    let mut i = [[0.0; 3]; 3];
                    for r in 0..3 {
                        for c in 0..3 {
                            i[r][c] = m[r][c].si;
                        }
                    }
                    i
                }
                (None, Some(s)) => shape_inertia(s, mass, &f("shape"))?,
                (None, None) => {
                    return Err(invalid(
                        f("inertia"),
                        "missing: give `inertia` or a `shape`",
                    ))
                }
            };
            bodies.push(Body {
                name: b.name.clone(),
                mass_kg: mass,
                inertia_kg_m2: inertia,
                position_m: b.position.as_ref().map(si3).unwrap_or([0.0; 3]),
            });
        }
        let ground_points = self.ground.clone().unwrap_or_default().points;
        let end = |e: &EndSpec, field: String| -> Result<Attachment, AssemblyError> {
            let (anchor, points) = if e.body == "ground" {
                (Anchor::Ground, &ground_points)
            } else {
                let i = self
                    .body
                    .iter()
                    .position(|b| b.name == e.body)
                    .ok_or_else(|| {
                        invalid(
                            format!("{field}.body"),
                            format!(
                                "unknown body {:?}; bodies: ground, {}",
                                e.body,
                                self.body
                                    .iter()
                                    .map(|b| b.name.as_str())
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ),
                        )
                    })?;
                (Anchor::Body(i), &self.body[i].points)
            };
            let offset = match (&e.at, &e.point) {
                (Some(a), None) => si3(a),
                (None, Some(p)) => si3(points.get(p).ok_or_else(|| {
                    invalid(
                        format!("{field}.point"),
                        format!(
                            "{:?} has no point {p:?}; points: {}",
                            e.body,
                            points.keys().cloned().collect::<Vec<_>>().join(", ")
                        ),
                    )
                })?),
                (None, None) => [0.0; 3],
                (Some(_), Some(_)) => return Err(invalid(field, "give `at` or `point`, not both")),
            };
            Ok(Attachment {
                anchor,
                offset_m: offset,
            })
        };
        // elements
        let mut members = Vec::new();
        for el in &self.element {
            let base = format!("element.{}", el.name);
            let mut sections = Vec::new();
            let mut ratings = Vec::new();
            for (i, s) in el.section.iter().enumerate() {
                let sf = format!("{base}.section[{}]", i + 1);
                let mat = material(&s.material, &format!("{sf}.material"))?;
                let (profile, angle) = s.profile().map_err(|(sub, msg)| {
                    if sub.is_empty() {
                        invalid(sf.clone(), msg)
                    } else {
                        invalid(format!("{sf}.{sub}"), msg)
                    }
                })?;
                profile
                    .validate()
                    .map_err(|e| invalid(sf.clone(), e.to_string()))?;
                if s.length.si.is_nan() || s.length.si <= 0.0 {
                    return Err(invalid(format!("{sf}.length"), "must be positive"));
                }
                ratings.push(SectionRating {
                    material: mat.name.clone(),
                    area_m2: profile.area(),
                    breaking_strength_pa: mat.breaking_strength_pa,
                    working_stress_pa: mat.working_stress_pa(),
                });
                sections.push(WireSection {
                    length_m: s.length.si,
                    profile,
                    orientation_rad: angle,
                    material: mat,
                });
            }
            if sections.is_empty() {
                return Err(invalid(
                    format!("{base}.section"),
                    "an element needs at least one section",
                ));
            }
            let top = end(&el.top, format!("{base}.top"))?;
            let bottom = end(&el.bottom, format!("{base}.bottom"))?;
            let mut flips: Vec<[f64; 2]> = vec![[1.0, 1.0]];
            for m in &el.mirror {
                let k = match m.as_str() {
                    "x" => 0,
                    "y" => 1,
                    other => {
                        return Err(invalid(
                            format!("{base}.mirror"),
                            format!("{other:?}: mirror in \"x\" or \"y\""),
                        ))
                    }
                };
                let extra: Vec<[f64; 2]> = flips
                    .iter()
                    .map(|f| {
                        let mut g = *f;
                        g[k] = -g[k];
                        g
                    })
                    .collect();
                flips.extend(extra);
            }
            let temp = el.temperature.map(|t| t.si);
            let first = members.len();
            let mut first_secs: Option<Vec<WireSection>> = None;
            let blade = match &el.blade {
                None => None,
                Some(b) => Some(
                    Blade::from_spec(b, temp.unwrap_or(temperature_k), |m| {
                        material(m, &format!("{base}.blade.material")).map_err(|e| e.to_string())
                    })
                    .map_err(|(sub, msg)| invalid(format!("{base}.blade.{sub}"), msg))?,
                ),
            };
            for (c, fl) in flips.iter().enumerate() {
                let name = if flips.len() > 1 {
                    format!("{}-{}", el.name, c + 1)
                } else {
                    el.name.clone()
                };
                let flip = |a: &Attachment| Attachment {
                    offset_m: [a.offset_m[0] * fl[0], a.offset_m[1] * fl[1], a.offset_m[2]],
                    ..*a
                };
                // a mirror in one axis reverses the profile's angle
                let secs: Vec<WireSection> = sections
                    .iter()
                    .map(|s| WireSection {
                        orientation_rad: s.orientation_rad * fl[0] * fl[1],
                        ..s.clone()
                    })
                    .collect();
                let opts = LossOptions {
                    temperature_k: Some(temp.unwrap_or(temperature_k)),
                    ..LossOptions::default()
                };
                let element: Box<dyn EndStiffness + Send + Sync> = match kind {
                    ElementKind::Massless => Box::new(
                        MasslessWire::new(name.clone(), secs.clone())?.with_loss_options(opts),
                    ),
                    ElementKind::Exact => Box::new(exact_element(
                        &name,
                        &secs,
                        opts,
                        el.allow_thin_sections,
                        &base,
                    )?),
                };
                let element: Box<dyn EndStiffness + Send + Sync> = match &blade {
                    Some(b) => Box::new(BladedMember::new(element, b.clone())),
                    None => element,
                };
                // a copy with the same sections is the same element
                let same_as = match &first_secs {
                    Some(f) if *f == secs => Some(first),
                    _ => None,
                };
                if c == 0 {
                    first_secs = Some(secs);
                }
                members.push(Member {
                    name,
                    top: flip(&top),
                    bottom: flip(&bottom),
                    element,
                    temperature_k: temp,
                    ratings: ratings.clone(),
                    same_as,
                });
            }
        }
        // springs
        let mut springs = Vec::new();
        for s in &self.spring {
            let base = format!("spring.{}", s.name);
            let mut k = s.matrix.unwrap_or([[0.0; 6]; 6]);
            if let Some(d) = &s.stiffness {
                let v = [
                    d.x.map(|q| q.si),
                    d.y.map(|q| q.si),
                    d.z.map(|q| q.si),
                    d.rx.map(|q| q.si),
                    d.ry.map(|q| q.si),
                    d.rz.map(|q| q.si),
                ];
                for (i, x) in v.iter().enumerate() {
                    k[i][i] += x.unwrap_or(0.0);
                }
            }
            let p = s.preload.clone().unwrap_or_default();
            let preload = [
                p.x.map(|q| q.si).unwrap_or(0.0),
                p.y.map(|q| q.si).unwrap_or(0.0),
                p.z.map(|q| q.si).unwrap_or(0.0),
                p.rx.map(|q| q.si).unwrap_or(0.0),
                p.ry.map(|q| q.si).unwrap_or(0.0),
                p.rz.map(|q| q.si).unwrap_or(0.0),
            ];
            springs.push(Spring {
                name: s.name.clone(),
                from: end(&s.from, format!("{base}.from"))?,
                to: end(&s.to, format!("{base}.to"))?,
                stiffness: k,
                preload,
                loss: s.loss.clone().map(SpringLossSpec::law).unwrap_or_default(),
                temperature_k: s.temperature.map(|t| t.si),
            });
        }
        let readout = match &self.readout {
            None => None,
            Some(r) => {
                let body = self
                    .body
                    .iter()
                    .position(|b| b.name == r.body)
                    .ok_or_else(|| invalid("readout.body", format!("unknown body {:?}", r.body)))?;
                Some(Readout {
                    body,
                    spot_m: r.spot.as_ref().map(si3).unwrap_or([0.0; 3]),
                    beam: r.beam.unwrap_or([1.0, 0.0, 0.0]),
                })
            }
        };
        let assembly = Assembly::new(AssemblyParts {
            name: self.model.name.clone(),
            temperature_k,
            gravity_m_s2: gravity,
            bodies,
            members,
            springs,
            readout,
        })?;
        Ok(LoadedModel {
            assembly,
            materials: db,
        })
    }
}

/// The exact distributed-mass element for the sections of an assembly
/// member (same sections, profile angles and loss options as the massless
/// wire; the tension comes from the assembly's equilibrium).
fn exact_element(
    name: &str,
    secs: &[WireSection],
    opts: LossOptions,
    allow_thin: bool,
    field: &str,
) -> Result<Element, AssemblyError> {
    let sections = secs
        .iter()
        .map(|s| Section {
            length: s.length_m,
            profile: s.profile,
            material: s.material.clone(),
            angle: s.orientation_rad,
        })
        .collect();
    Element::with_thin_sections(name, sections, opts, allow_thin)
        .map_err(|e| invalid(field, e.to_string()))
}

fn shape_volume(s: &ShapeSpec) -> f64 {
    match s {
        ShapeSpec::Cylinder {
            diameter,
            thickness,
            ..
        } => PI * (diameter.si / 2.0).powi(2) * thickness.si,
        ShapeSpec::Box { x, y, z } => x.si * y.si * z.si,
    }
}

fn shape_inertia(s: &ShapeSpec, mass: f64, field: &str) -> Result<[[f64; 3]; 3], AssemblyError> {
    let mut i = [[0.0; 3]; 3];
    match s {
        ShapeSpec::Cylinder {
            diameter,
            thickness,
            axis,
        } => {
            let r = diameter.si / 2.0;
            let h = thickness.si;
            if !(r > 0.0 && h > 0.0) {
                return Err(invalid(field, "cylinder dimensions must be positive"));
            }
            let ax = match axis.as_deref().unwrap_or("x") {
                "x" => 0,
                "y" => 1,
                "z" => 2,
                o => {
                    return Err(invalid(
                        format!("{field}.cylinder.axis"),
                        format!("{o:?}: use \"x\", \"y\" or \"z\""),
                    ))
                }
            };
            let along = 0.5 * mass * r * r;
            let perp = mass * (3.0 * r * r + h * h) / 12.0;
            for (k, row) in i.iter_mut().enumerate() {
                row[k] = if k == ax { along } else { perp };
            }
        }
        ShapeSpec::Box { x, y, z } => {
            let (a, b, c) = (x.si, y.si, z.si);
            if !(a > 0.0 && b > 0.0 && c > 0.0) {
                return Err(invalid(field, "box dimensions must be positive"));
            }
            i[0][0] = mass * (b * b + c * c) / 12.0;
            i[1][1] = mass * (a * a + c * c) / 12.0;
            i[2][2] = mass * (a * a + b * b) / 12.0;
        }
    }
    Ok(i)
}

/// Apply `--set PATH=VALUE` overrides to model text (the rules are those of
/// [`crate::overrides`]: by name or 1-based index in arrays of tables, a
/// unique search below a missing key, `model.elements` and other defaults
/// added where the file leaves them out).
pub fn apply_overrides(text: &str, sets: &[(String, String)]) -> Result<String, AssemblyError> {
    crate::overrides::apply(text, sets).map_err(|e| {
        if e.path.is_empty() {
            AssemblyError::Parse(e.reason)
        } else {
            invalid(format!("--set {}", e.path), e.reason)
        }
    })
}

/// Load a model from TOML text with the embedded material database.
pub fn load_model(text: &str) -> Result<LoadedModel, AssemblyError> {
    ModelFile::parse(text)?.build(&MaterialDb::embedded())
}

/// The embedded AIGO model (`data/models/aigo.toml`, copied to `examples/assembly/aigo.toml`).
pub const AIGO_TOML: &str = include_str!("../../data/models/aigo.toml");

#[cfg(test)]
mod override_tests {
    use super::*;

    #[test]
    fn set_overrides_reach_nested_fields() {
        let t = apply_overrides(
            AIGO_TOML,
            &[
                ("element.ribbon.thickness".into(), "\"50 um\"".into()),
                ("body.tm.mass".into(), "5 kg".into()),
                ("readout.spot".into(), "[\"-30 mm\", 0, \"5 mm\"]".into()),
            ],
        )
        .unwrap();
        let a = load_model(&t).unwrap().assembly;
        assert!((a.bodies[0].mass_kg - 5.0).abs() < 1e-12);
        assert!((a.readout.as_ref().unwrap().spot_m[2] - 5e-3).abs() < 1e-15);
        // 50 um ribbons: twice the area, the bounce rises by sqrt(2 * 4.2 / 5)
        let modes = a.lumped().unwrap().modes().unwrap();
        let v = modes.iter().find(|m| m.dof == "V").unwrap().frequency_hz;
        let v0 = load_model(AIGO_TOML)
            .unwrap()
            .assembly
            .lumped()
            .unwrap()
            .modes()
            .unwrap()[4]
            .frequency_hz;
        assert!(
            (v / v0 - (2.0 * 4.2 / 5.0_f64).sqrt()).abs() < 1e-9,
            "{v} vs {v0}"
        );
        let e = apply_overrides(AIGO_TOML, &[("bodies.tm.mass".into(), "1".into())]).unwrap_err();
        assert!(e.to_string().contains("no such field"), "{e}");
        // a misspelt key where the table exists is rejected by the schema
        let t = apply_overrides(AIGO_TOML, &[("body.tm.colour".into(), "1".into())]).unwrap();
        let e = load_model(&t).unwrap_err().to_string();
        assert!(e.contains("colour"), "{e}");
    }
}
