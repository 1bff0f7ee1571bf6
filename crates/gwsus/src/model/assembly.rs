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

use crate::assembly::builder::{
    AssemblyBuilder, BladeDesc, BodyDesc, ElementDesc, End, ReadoutDesc, SectionDesc, Shape,
    SpringDesc,
};
use crate::assembly::{invalid, Assembly, AssemblyError, Linearise, Thermoelastic};
use crate::material::{MaterialDb, MaterialSpec};
use crate::modes::Axis;
use crate::units::{
    Acceleration, Energy, Force, Frequency, Inertia, Length, Mass, RotationalStiffness, Stiffness,
    Temperature,
};
use serde::Deserialize;
use std::collections::BTreeMap;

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
    /// The members' thermoelastic strength: `"linear"` (the default, E
    /// alpha^2 T / (rho C), thesis eq. 2.9) or `"stress"` (Cagnoli and
    /// Willems 2002 with each section's equilibrium stress, as pygwinc and
    /// the 1-D chain).
    #[serde(default)]
    pub thermoelastic: Option<String>,
    /// Where the dynamics is linearised: `"model"` (the default, the file's
    /// geometry with the equilibrium forces) or `"equilibrium"` (about the
    /// exact static equilibrium: bodies moved and turned, members along
    /// their chords and stretched, blade tips deflected).
    #[serde(default)]
    pub linearise: Option<String>,
}

pub use crate::assembly::builder::ElementKind;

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
    #[serde(default, deserialize_with = "crate::model::de::exact::option")]
    pub position: Option<[Length; 3]>,
    /// Named attachment points, offsets from the centre of mass.
    #[serde(default, deserialize_with = "crate::model::de::exact::map")]
    pub points: BTreeMap<String, [Length; 3]>,
}

/// `[ground]`
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundSpec {
    /// Named points on ground (global coordinates).
    #[serde(default, deserialize_with = "crate::model::de::exact::map")]
    pub points: BTreeMap<String, [Length; 3]>,
}

/// One end of an element or spring.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndSpec {
    /// Body name, or `"ground"`.
    pub body: String,
    /// Offset from the body's centre of mass (ground: global position).
    #[serde(default, deserialize_with = "crate::model::de::exact::option")]
    pub at: Option<[Length; 3]>,
    /// A named point of the body instead of `at`.
    #[serde(default)]
    pub point: Option<String>,
}

pub use crate::model::element::{BarSpec, FibreSpec, RibbonSpec, SectionSpec, ThinAlong, TubeSpec};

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
    #[serde(default, deserialize_with = "crate::model::de::exact::option_matrix")]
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
    pub fn law(self) -> crate::assembly::spring_loss::SpringLoss {
        use crate::assembly::spring_loss::SpringLoss as L;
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
    #[serde(default, deserialize_with = "crate::model::de::exact::option")]
    pub spot: Option<[Length; 3]>,
    /// Beam direction (default [1, 0, 0]).
    #[serde(default, deserialize_with = "crate::model::de::exact::option")]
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

    /// Build the assembly (materials from `db` plus the file's overrides):
    /// the file's descriptions go through [`Assembly::builder`], so a file
    /// and the same model built in code are one model.
    pub fn build(&self, db: &MaterialDb) -> Result<LoadedModel, AssemblyError> {
        let db = db.clone().with_overrides(&self.material)?;
        let assembly = self.builder()?.build_with(&db)?;
        Ok(LoadedModel {
            assembly,
            materials: db,
        })
    }

    /// The file as an [`AssemblyBuilder`], with the embedded material
    /// database (without the file's `[[material]]` overrides, which
    /// [`Self::build`] applies). Errors name the field as written
    /// (`element.w.section[1].fibre`).
    pub fn builder(&self) -> Result<AssemblyBuilder, AssemblyError> {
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
        let thermoelastic = match self.model.thermoelastic.as_deref().map(str::trim) {
            None | Some("linear") => Thermoelastic::Linear,
            Some("stress") => Thermoelastic::Stress,
            Some(other) => {
                return Err(invalid(
                    "model.thermoelastic",
                    format!("{other:?}: use \"linear\" or \"stress\""),
                ))
            }
        };
        let linearise = match self.model.linearise.as_deref().map(str::trim) {
            None | Some("model") => Linearise::Model,
            Some("equilibrium") => Linearise::Equilibrium,
            Some(other) => {
                return Err(invalid(
                    "model.linearise",
                    format!("{other:?}: use \"model\" or \"equilibrium\""),
                ))
            }
        };
        let mut b = Assembly::builder(self.model.name.clone())
            .element_kind(kind)
            .thermoelastic(thermoelastic)
            .linearise(linearise)
            .temperature(self.model.temperature.map(|t| t.si).unwrap_or(300.0))
            .gravity(
                self.model
                    .gravity
                    .map(|g| g.si)
                    .unwrap_or(crate::constants::G_N),
            );
        for body in &self.body {
            b = b.body(body.desc(&format!("body.{}", body.name))?);
        }
        if let Some(g) = &self.ground {
            for (name, at) in &g.points {
                b = b.ground_point(name.clone(), si3(at));
            }
        }
        for el in &self.element {
            b = b.element(el.desc()?);
        }
        for s in &self.spring {
            b = b.spring(s.desc()?);
        }
        if let Some(r) = &self.readout {
            let mut d = ReadoutDesc::new(r.body.clone());
            if let Some(s) = &r.spot {
                d = d.spot(si3(s));
            }
            if let Some(beam) = r.beam {
                d = d.beam(beam);
            }
            b = b.readout(d);
        }
        Ok(b)
    }
}

fn parse_axis(text: &str, field: &str, allowed: &str) -> Result<Axis, AssemblyError> {
    match text.trim() {
        "x" => Ok(Axis::X),
        "y" => Ok(Axis::Y),
        "z" => Ok(Axis::Z),
        other => Err(invalid(field, format!("{other:?}: use {allowed}"))),
    }
}

impl ShapeSpec {
    fn desc(&self, field: &str) -> Result<Shape, AssemblyError> {
        Ok(match self {
            ShapeSpec::Cylinder {
                diameter,
                thickness,
                axis,
            } => Shape::cylinder(
                diameter.si,
                thickness.si,
                parse_axis(
                    axis.as_deref().unwrap_or("x"),
                    &format!("{field}.cylinder.axis"),
                    "\"x\", \"y\" or \"z\"",
                )?,
            ),
            ShapeSpec::Box { x, y, z } => Shape::cuboid(x.si, y.si, z.si),
        })
    }
}

impl BodySpec {
    fn desc(&self, base: &str) -> Result<BodyDesc, AssemblyError> {
        let mut d = BodyDesc::new(self.name.clone());
        if let Some(m) = self.mass {
            d = d.mass(m.si);
        }
        match &self.inertia {
            Some(InertiaSpec::Diagonal(v)) => {
                d = d.inertia_principal([v[0].si, v[1].si, v[2].si]);
            }
            Some(InertiaSpec::Full(m)) => {
                d = d.inertia(m.map(|row| row.map(|x| x.si)));
            }
            None => {}
        }
        if let Some(s) = &self.shape {
            d = d.shape_only(s.desc(&format!("{base}.shape"))?);
        }
        if let Some(m) = &self.material {
            d = d.material(m.clone());
        }
        if let Some(p) = &self.position {
            d = d.position(si3(p));
        }
        for (name, at) in &self.points {
            d = d.point(name.clone(), si3(at));
        }
        Ok(d)
    }
}

impl EndSpec {
    fn desc(&self, field: &str) -> Result<End, AssemblyError> {
        match (&self.at, &self.point) {
            (Some(a), None) => Ok(End::body(self.body.clone(), si3(a))),
            (None, Some(p)) => Ok(End::point(self.body.clone(), p.clone())),
            (None, None) => Ok(End::body(self.body.clone(), [0.0; 3])),
            (Some(_), Some(_)) => Err(invalid(field, "give `at` or `point`, not both")),
        }
    }
}

impl ElementSpec {
    fn desc(&self) -> Result<ElementDesc, AssemblyError> {
        let base = format!("element.{}", self.name);
        let mut d = ElementDesc::new(
            self.name.clone(),
            self.top.desc(&format!("{base}.top"))?,
            self.bottom.desc(&format!("{base}.bottom"))?,
        )
        .allow_thin_sections(self.allow_thin_sections);
        for (i, s) in self.section.iter().enumerate() {
            let sf = format!("{base}.section[{}]", i + 1);
            let (profile, angle) = s.profile().map_err(|(sub, msg)| {
                if sub.is_empty() {
                    invalid(sf.clone(), msg)
                } else {
                    invalid(format!("{sf}.{sub}"), msg)
                }
            })?;
            d = d.section(SectionDesc::new(s.length.si, s.material.clone(), profile).angle(angle));
        }
        if let Some(t) = self.temperature {
            d = d.temperature(t.si);
        }
        let axes = self
            .mirror
            .iter()
            .map(|m| parse_axis(m, &format!("{base}.mirror"), "mirror in \"x\" or \"y\""))
            .collect::<Result<Vec<_>, _>>()?;
        d = d.mirror(axes);
        if let Some(b) = &self.blade {
            d = d.blade(b.desc());
        }
        Ok(d)
    }
}

impl SpringSpec {
    fn desc(&self) -> Result<SpringDesc, AssemblyError> {
        let base = format!("spring.{}", self.name);
        let mut d = SpringDesc::new(
            self.name.clone(),
            self.from.desc(&format!("{base}.from"))?,
            self.to.desc(&format!("{base}.to"))?,
        );
        if let Some(k) = self.matrix {
            d = d.matrix(k);
        }
        let si = |q: Option<f64>| q.unwrap_or(0.0);
        if let Some(s) = &self.stiffness {
            d = d.diagonal([
                si(s.x.map(|q| q.si)),
                si(s.y.map(|q| q.si)),
                si(s.z.map(|q| q.si)),
                si(s.rx.map(|q| q.si)),
                si(s.ry.map(|q| q.si)),
                si(s.rz.map(|q| q.si)),
            ]);
        }
        let p = self.preload.clone().unwrap_or_default();
        d = d.preload([
            si(p.x.map(|q| q.si)),
            si(p.y.map(|q| q.si)),
            si(p.z.map(|q| q.si)),
            si(p.rx.map(|q| q.si)),
            si(p.ry.map(|q| q.si)),
            si(p.rz.map(|q| q.si)),
        ]);
        d = d.loss(
            self.loss
                .clone()
                .map(SpringLossSpec::law)
                .unwrap_or_default(),
        );
        if let Some(t) = self.temperature {
            d = d.temperature(t.si);
        }
        Ok(d)
    }
}

/// Apply `--set PATH=VALUE` overrides to model text (the rules are those of
/// [`crate::model::overrides`]: by name or 1-based index in arrays of tables, a
/// unique search below a missing key, `model.elements` and other defaults
/// added where the file leaves them out).
pub fn apply_overrides(text: &str, sets: &[(String, String)]) -> Result<String, AssemblyError> {
    crate::model::overrides::apply(text, sets).map_err(|e| {
        if e.path.is_empty() {
            AssemblyError::Parse(e.reason)
        } else {
            invalid(format!("--set {}", e.path), e.reason)
        }
    })
}

/// Load a model from TOML text with `--set PATH=VALUE` overrides and the
/// embedded material database. A schema error caused by an override names
/// that `--set` (`--set element.ribbon.thicknes="50 um": unknown field
/// `thicknes`...`), never a line of the rewritten text.
pub fn load_model_with_sets(
    text: &str,
    sets: &[(String, String)],
) -> Result<LoadedModel, AssemblyError> {
    let b = builder_with_sets(text, sets)?;
    let materials = b.material_db();
    Ok(LoadedModel {
        assembly: b.build()?,
        materials,
    })
}

/// The [`AssemblyBuilder`] of model text with `--set` overrides, the file's
/// `[[material]]` overrides in its database: build it as it is, or change
/// it first (`.element_kind(ElementKind::Massless)` for the lumped model of
/// `gwsus statespace`). Errors as [`load_model_with_sets`].
pub fn builder_with_sets(
    text: &str,
    sets: &[(String, String)],
) -> Result<AssemblyBuilder, AssemblyError> {
    let rewritten = apply_overrides(text, sets)?;
    let f = match ModelFile::parse(&rewritten) {
        Ok(f) => f,
        Err(e) => {
            return Err(
                match crate::model::overrides::blame::<ModelFile>(text, sets) {
                    Some(b) => invalid(format!("--set {}", b.path), b.reason),
                    None => e,
                },
            )
        }
    };
    let db = MaterialDb::embedded().with_overrides(&f.material)?;
    Ok(f.builder()?.materials(db))
}

/// Load a model from TOML text with the embedded material database.
pub fn load_model(text: &str) -> Result<LoadedModel, AssemblyError> {
    ModelFile::parse(text)?.build(&MaterialDb::embedded())
}

/// The embedded AIGO model (`data/models/aigo.toml`, copied to `examples/assembly/aigo.toml`).
pub const AIGO_TOML: &str = include_str!("../../data/models/aigo.toml");

/// `blade = { ... }` on an `[[element]]` or a 1-D chain stage.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BladeSpec {
    /// Vertical stiffness of the blade (the blades of all the copies of a
    /// mirrored element each have this stiffness), N/m.
    pub stiffness: Stiffness,
    /// Constant structural loss angle (instead of `material`).
    #[serde(default)]
    pub loss: Option<f64>,
    /// Blade material: its bulk loss plus thermoelastic loss (needs
    /// `thickness`).
    #[serde(default)]
    pub material: Option<String>,
    /// Blade thickness (for the thermoelastic loss), m.
    #[serde(default)]
    pub thickness: Option<Length>,
    /// Tip direction in global axes, `[x, y, z]` (normalised; default
    /// `[0, 0, 1]`, vertical): the blade is soft along it.
    #[serde(default)]
    pub direction: Option<[f64; 3]>,
    /// Stiffness across the tip direction, N/m (default: rigid).
    #[serde(default)]
    pub across_stiffness: Option<Stiffness>,
}

impl BladeSpec {
    /// The typed description (SI values) of this file entry.
    pub fn desc(&self) -> BladeDesc {
        BladeDesc {
            stiffness_n_per_m: self.stiffness.si,
            loss: self.loss,
            material: self.material.clone(),
            thickness_m: self.thickness.map(|t| t.si),
            direction: self.direction,
            across_stiffness_n_per_m: self.across_stiffness.map(|k| k.si),
        }
    }
}

#[cfg(test)]
mod override_tests {
    use super::*;
    use crate::modes::Dof;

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
        assert!((a.bodies()[0].mass_kg - 5.0).abs() < 1e-12);
        assert!((a.readout().unwrap().spot_m[2] - 5e-3).abs() < 1e-15);
        // 50 um ribbons: twice the area, the bounce rises by sqrt(2 * 4.2 / 5)
        let modes = a.lumped().unwrap().modes().unwrap();
        let v = modes.iter().find(|m| m.dof == Dof::V).unwrap().frequency_hz;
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
        // issue 11: through the loader, the error names the --set and no
        // line of the rewritten text
        let e = load_model_with_sets(
            AIGO_TOML,
            &[
                ("body.tm.mass".into(), "5 kg".into()),
                ("element.ribbon.thicknes".into(), "\"50 um\"".into()),
            ],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("--set element.ribbon.thicknes=") && e.contains("unknown field"),
            "{e}"
        );
        assert!(!e.contains("line"), "{e}");
    }
}
