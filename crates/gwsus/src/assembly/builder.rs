//! Typed builder of an [`Assembly`]: what a model file describes, in SI
//! values, without text.
//!
//! The TOML loader ([`crate::model::assembly::ModelFile::build`]) turns a file into
//! these descriptions and calls the same builder, so a model built in code
//! and one loaded from a file are the same model. Errors name the field as
//! a model file would spell it (`element.ribbon.section[1].material`), so a
//! message reads the same from either side.
//!
//! Frame: x along the laser beam (L), y horizontal transverse (T), z
//! vertical up (V). Attachment offsets are from the body's centre of mass
//! (for ground, from the global origin), in global axes, m.
//!
//! ```
//! use gwsus::assembly::builder::{BodyDesc, ElementDesc, End, ReadoutDesc, SectionDesc, Shape};
//! use gwsus::assembly::Assembly;
//! use gwsus::modes::Axis;
//!
//! // The AIGO test mass on four niobium ribbons (examples/assembly/aigo.toml).
//! let asm = Assembly::builder("AIGO test mass on four niobium ribbons")
//!     .temperature(300.0)
//!     .body(
//!         BodyDesc::new("tm")
//!             .mass(4.2)
//!             .shape("sapphire", Shape::cylinder(0.15, 0.06, Axis::X)),
//!     )
//!     .element(
//!         ElementDesc::new(
//!             "ribbon",
//!             End::ground([0.005, 0.075, 0.3]),
//!             End::body("tm", [0.005, 0.075, 0.0]),
//!         )
//!         .section(SectionDesc::ribbon(0.3, "niobium", 25e-6, 3e-3, Axis::X))
//!         .mirror([Axis::X, Axis::Y]),
//!     )
//!     .readout(ReadoutDesc::new("tm").spot([-0.03, 0.0, 0.0]))
//!     .build()
//!     .unwrap();
//! assert_eq!(asm.members().len(), 4);
//! ```

use super::blade::{Blade, BladeLoss, BladedMember};
use super::spring_loss::SpringLoss;
use super::wire::{MasslessWire, WireSection};
use super::{
    invalid, Anchor, Assembly, AssemblyError, AssemblyParts, Attachment, Body, Linearise, Member,
    Readout, SectionRating, Spring, Thermoelastic,
};
use crate::dynamics::EndStiffness;
use crate::element::{Element, Section};
use crate::material::loss::LossOptions;
use crate::material::{Material, MaterialDb};
use crate::modes::Axis;
use crate::section::Profile;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// How the members of a model are built (`[model] elements`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ElementKind {
    /// Massless wire (quasi-static end stiffness; the lumped model).
    Massless,
    /// Exact distributed-mass element (the default).
    #[default]
    Exact,
}

/// A body shape, for the mass (with a material's density) and the inertia.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// Solid cylinder.
    Cylinder {
        /// diameter, m
        diameter_m: f64,
        /// length along the axis, m
        thickness_m: f64,
        /// the cylinder's axis (x: a mirror facing the beam)
        axis: Axis,
    },
    /// Solid box with edges along the global axes.
    Box {
        /// edge along x, m
        x_m: f64,
        /// edge along y, m
        y_m: f64,
        /// edge along z, m
        z_m: f64,
    },
}

impl Shape {
    /// A solid cylinder of `diameter_m` and `thickness_m` along `axis`.
    #[must_use]
    pub fn cylinder(diameter_m: f64, thickness_m: f64, axis: Axis) -> Shape {
        Shape::Cylinder {
            diameter_m,
            thickness_m,
            axis,
        }
    }

    /// A solid box with edges `x_m`, `y_m`, `z_m` along the global axes.
    #[must_use]
    pub fn cuboid(x_m: f64, y_m: f64, z_m: f64) -> Shape {
        Shape::Box { x_m, y_m, z_m }
    }

    /// Volume, m^3.
    pub fn volume(&self) -> f64 {
        match *self {
            Shape::Cylinder {
                diameter_m,
                thickness_m,
                ..
            } => PI * (diameter_m / 2.0).powi(2) * thickness_m,
            Shape::Box { x_m, y_m, z_m } => x_m * y_m * z_m,
        }
    }

    /// Inertia tensor about the centre of mass (global axes) of a uniform
    /// solid of this shape and `mass_kg`; `field` names the shape in errors.
    pub fn inertia(&self, mass_kg: f64, field: &str) -> Result<[[f64; 3]; 3], AssemblyError> {
        let mut i = [[0.0; 3]; 3];
        match *self {
            Shape::Cylinder {
                diameter_m,
                thickness_m,
                axis,
            } => {
                let r = diameter_m / 2.0;
                let h = thickness_m;
                if !(r > 0.0 && h > 0.0) {
                    return Err(invalid(field, "cylinder dimensions must be positive"));
                }
                let ax = axis_index(axis);
                let along = 0.5 * mass_kg * r * r;
                let perp = mass_kg * (3.0 * r * r + h * h) / 12.0;
                for (k, row) in i.iter_mut().enumerate() {
                    row[k] = if k == ax { along } else { perp };
                }
            }
            Shape::Box { x_m, y_m, z_m } => {
                let (a, b, c) = (x_m, y_m, z_m);
                if !(a > 0.0 && b > 0.0 && c > 0.0) {
                    return Err(invalid(field, "box dimensions must be positive"));
                }
                i[0][0] = mass_kg * (b * b + c * c) / 12.0;
                i[1][1] = mass_kg * (a * a + c * c) / 12.0;
                i[2][2] = mass_kg * (a * a + b * b) / 12.0;
            }
        }
        Ok(i)
    }
}

fn axis_index(a: Axis) -> usize {
    match a {
        Axis::X => 0,
        Axis::Y => 1,
        Axis::Z => 2,
    }
}

/// A rigid body: a mass and inertia, given or from a shape and material.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyDesc {
    name: String,
    mass_kg: Option<f64>,
    inertia_kg_m2: Option<[[f64; 3]; 3]>,
    material: Option<String>,
    shape: Option<Shape>,
    position_m: [f64; 3],
    points: BTreeMap<String, [f64; 3]>,
}

impl BodyDesc {
    /// A body named `name` (unique; `"ground"` is reserved), at the origin.
    /// Give it a [`mass`](Self::mass) and [`inertia`](Self::inertia), or a
    /// [`shape`](Self::shape) of a material, or both (given values win).
    #[must_use]
    pub fn new(name: impl Into<String>) -> BodyDesc {
        BodyDesc {
            name: name.into(),
            mass_kg: None,
            inertia_kg_m2: None,
            material: None,
            shape: None,
            position_m: [0.0; 3],
            points: BTreeMap::new(),
        }
    }

    /// The mass, kg (instead of the shape's volume x density).
    #[must_use]
    pub fn mass(mut self, kg: f64) -> BodyDesc {
        self.mass_kg = Some(kg);
        self
    }

    /// Principal moments about the centre of mass along x, y, z, kg m^2
    /// (instead of the shape's).
    #[must_use]
    pub fn inertia_principal(mut self, kg_m2: [f64; 3]) -> BodyDesc {
        let mut i = [[0.0; 3]; 3];
        for k in 0..3 {
            i[k][k] = kg_m2[k];
        }
        self.inertia_kg_m2 = Some(i);
        self
    }

    /// The full inertia tensor about the centre of mass, global axes, kg m^2.
    #[must_use]
    pub fn inertia(mut self, kg_m2: [[f64; 3]; 3]) -> BodyDesc {
        self.inertia_kg_m2 = Some(kg_m2);
        self
    }

    /// A uniform solid of `material` (a name in the material database):
    /// sets the mass and inertia unless they are given.
    #[must_use]
    pub fn shape(mut self, material: impl Into<String>, shape: Shape) -> BodyDesc {
        self.material = Some(material.into());
        self.shape = Some(shape);
        self
    }

    /// A shape without a material: its inertia for a given [`mass`](Self::mass).
    #[must_use]
    pub fn shape_only(mut self, shape: Shape) -> BodyDesc {
        self.shape = Some(shape);
        self
    }

    /// The material name alone (kept for the record, e.g. from a file that
    /// gives a material without a shape).
    #[must_use]
    pub fn material(mut self, material: impl Into<String>) -> BodyDesc {
        self.material = Some(material.into());
        self
    }

    /// Position of the centre of mass, global axes, m.
    #[must_use]
    pub fn position(mut self, m: [f64; 3]) -> BodyDesc {
        self.position_m = m;
        self
    }

    /// A named attachment point, offset from the centre of mass, m.
    #[must_use]
    pub fn point(mut self, name: impl Into<String>, offset_m: [f64; 3]) -> BodyDesc {
        self.points.insert(name.into(), offset_m);
        self
    }

    /// The body's name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// Where on a body (or ground) an end is fixed.
#[derive(Clone, Debug, PartialEq)]
pub enum At {
    /// An offset from the centre of mass (ground: a global position), m.
    Offset([f64; 3]),
    /// A named point of the body.
    Point(String),
}

/// One end of an element or spring.
#[derive(Clone, Debug, PartialEq)]
pub struct End {
    body: String,
    at: At,
}

impl End {
    /// A point on ground at global position `at_m`.
    #[must_use]
    pub fn ground(at_m: [f64; 3]) -> End {
        End::body("ground", at_m)
    }

    /// A point of body `name` at offset `at_m` from its centre of mass.
    #[must_use]
    pub fn body(name: impl Into<String>, at_m: [f64; 3]) -> End {
        End {
            body: name.into(),
            at: At::Offset(at_m),
        }
    }

    /// A named point of body `name` (or of ground: `"ground"`).
    #[must_use]
    pub fn point(name: impl Into<String>, point: impl Into<String>) -> End {
        End {
            body: name.into(),
            at: At::Point(point.into()),
        }
    }
}

/// One uniform section of an element: length, material and cross-section.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionDesc {
    length_m: f64,
    material: String,
    profile: Profile,
    angle_rad: f64,
}

impl SectionDesc {
    /// A section of `length_m` of `material` with cross-section `profile`
    /// whose local `a` axis lies along global x.
    #[must_use]
    pub fn new(length_m: f64, material: impl Into<String>, profile: Profile) -> SectionDesc {
        SectionDesc {
            length_m,
            material: material.into(),
            profile,
            angle_rad: 0.0,
        }
    }

    /// A round fibre of `radius_m`.
    #[must_use]
    pub fn fibre(length_m: f64, material: impl Into<String>, radius_m: f64) -> SectionDesc {
        SectionDesc::new(length_m, material, Profile::Round { radius: radius_m })
    }

    /// A ribbon `thickness_m` x `width_m`, thin along `thin_along` (x or y).
    #[must_use]
    pub fn ribbon(
        length_m: f64,
        material: impl Into<String>,
        thickness_m: f64,
        width_m: f64,
        thin_along: Axis,
    ) -> SectionDesc {
        let s = SectionDesc::new(
            length_m,
            material,
            Profile::Rectangle {
                thickness: thickness_m,
                width: width_m,
            },
        );
        match thin_along {
            Axis::Y => s.angle(std::f64::consts::FRAC_PI_2),
            _ => s,
        }
    }

    /// A tube of outer diameter `outer_diameter_m` and wall `wall_m`.
    #[must_use]
    pub fn tube(
        length_m: f64,
        material: impl Into<String>,
        outer_diameter_m: f64,
        wall_m: f64,
    ) -> SectionDesc {
        SectionDesc::new(
            length_m,
            material,
            Profile::Tube {
                outer_radius: outer_diameter_m / 2.0,
                wall: wall_m,
            },
        )
    }

    /// A bar with dimensions `x_m` along x and `y_m` along y.
    #[must_use]
    pub fn bar(length_m: f64, material: impl Into<String>, x_m: f64, y_m: f64) -> SectionDesc {
        SectionDesc::new(
            length_m,
            material,
            Profile::Rectangle {
                thickness: x_m,
                width: y_m,
            },
        )
    }

    /// Turn the profile's local `a` axis from global x about the vertical
    /// by `rad` (a ribbon thin along 30 degrees).
    #[must_use]
    pub fn angle(mut self, rad: f64) -> SectionDesc {
        self.angle_rad = rad;
        self
    }

    /// The section's length, m.
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    /// The material's name.
    pub fn material_name(&self) -> &str {
        &self.material
    }

    /// The cross-section.
    pub fn profile(&self) -> Profile {
        self.profile
    }

    /// The angle of the profile's local `a` axis from global x, rad.
    pub fn angle_rad(&self) -> f64 {
        self.angle_rad
    }
}

/// A blade spring between an element's top attachment point and its top
/// end: a stiffness and a loss (a constant angle, or a material's bulk plus
/// thermoelastic loss for a given blade thickness).
#[derive(Clone, Debug, PartialEq)]
pub struct BladeDesc {
    /// Stiffness of the blade, N/m.
    pub stiffness_n_per_m: f64,
    /// Constant structural loss angle (instead of `material`).
    pub loss: Option<f64>,
    /// Blade material (its bulk and thermoelastic loss; needs `thickness_m`).
    pub material: Option<String>,
    /// Blade thickness, m, for the thermoelastic loss.
    pub thickness_m: Option<f64>,
    /// Tip direction in global axes, any length (normalised; `None`: the
    /// vertical, +z). The blade is soft along it.
    pub direction: Option<[f64; 3]>,
    /// Stiffness across the tip direction, N/m (`None`: rigid).
    pub across_stiffness_n_per_m: Option<f64>,
}

impl BladeDesc {
    /// A blade of `stiffness_n_per_m` without loss.
    #[must_use]
    pub fn new(stiffness_n_per_m: f64) -> BladeDesc {
        BladeDesc {
            stiffness_n_per_m,
            loss: None,
            material: None,
            thickness_m: None,
            direction: None,
            across_stiffness_n_per_m: None,
        }
    }

    /// The blade's tip direction in global axes (normalised), when it is
    /// not vertical: a blade whose tip moves along a tilted line. Mirrored
    /// copies of the element get mirrored directions.
    #[must_use]
    pub fn direction(mut self, d: [f64; 3]) -> BladeDesc {
        self.direction = Some(d);
        self
    }

    /// A finite stiffness across the tip direction, N/m (default: rigid),
    /// for a blade whose tip also gives sideways.
    #[must_use]
    pub fn across_stiffness(mut self, k_n_per_m: f64) -> BladeDesc {
        self.across_stiffness_n_per_m = Some(k_n_per_m);
        self
    }

    /// A constant structural loss angle.
    #[must_use]
    pub fn loss(mut self, angle: f64) -> BladeDesc {
        self.loss = Some(angle);
        self
    }

    /// The blade's material and thickness, m (bulk plus thermoelastic loss).
    #[must_use]
    pub fn material(mut self, material: impl Into<String>, thickness_m: f64) -> BladeDesc {
        self.material = Some(material.into());
        self.thickness_m = Some(thickness_m);
        self
    }

    /// The library blade at `temperature_k`, materials from `material`.
    /// Errors are `(sub-field, message)`, relative to the blade.
    pub fn resolve(
        &self,
        temperature_k: f64,
        material: impl Fn(&str) -> Result<Material, String>,
    ) -> Result<Blade, (String, String)> {
        let k = self.stiffness_n_per_m;
        if !(k.is_finite() && k > 0.0) {
            return Err(("stiffness".into(), format!("{k} N/m: must be positive")));
        }
        let loss = match (&self.loss, &self.material) {
            (Some(_), Some(_)) => {
                return Err((
                    "loss".into(),
                    "give either `loss` or `material` (with `thickness`), not both".into(),
                ))
            }
            (Some(phi), None) => {
                if !(phi.is_finite() && *phi >= 0.0) {
                    return Err(("loss".into(), format!("{phi}: must be zero or positive")));
                }
                BladeLoss::Constant(*phi)
            }
            (None, Some(m)) => {
                let t = self.thickness_m.ok_or_else(|| {
                    (
                        "thickness".to_string(),
                        "missing: a blade `material` needs the blade `thickness`".to_string(),
                    )
                })?;
                if !(t.is_finite() && t > 0.0) {
                    return Err(("thickness".into(), format!("{t} m: must be positive")));
                }
                BladeLoss::Material {
                    material: material(m).map_err(|e| ("material".to_string(), e))?,
                    thickness_m: t,
                    temperature_k,
                }
            }
            (None, None) => BladeLoss::Constant(0.0),
        };
        let direction = match self.direction {
            None => Blade::VERTICAL,
            Some(d) => {
                // scaled by the largest component first: any finite length
                let big = d.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                if !(d.iter().all(|x| x.is_finite()) && big > 0.0) {
                    return Err((
                        "direction".into(),
                        format!("{d:?}: must be a finite, non-zero vector [x, y, z]"),
                    ));
                }
                let s = d.map(|x| x / big);
                let n = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
                s.map(|x| x / n)
            }
        };
        if let Some(kc) = self.across_stiffness_n_per_m {
            if !(kc.is_finite() && kc > 0.0) {
                return Err((
                    "across_stiffness".into(),
                    format!("{kc} N/m: must be positive (leave it out for a blade rigid across its tip)"),
                ));
            }
        }
        Ok(Blade {
            stiffness_n_per_m: k,
            loss,
            direction,
            across_stiffness_n_per_m: self.across_stiffness_n_per_m,
        })
    }
}

/// An element (wire, fibre, ribbon, multi-section flexure) between two
/// points, with optional mirrored copies and a blade.
#[derive(Clone, Debug, PartialEq)]
pub struct ElementDesc {
    name: String,
    top: End,
    bottom: End,
    sections: Vec<SectionDesc>,
    temperature_k: Option<f64>,
    mirror: Vec<Axis>,
    blade: Option<BladeDesc>,
    allow_thin_sections: bool,
}

impl ElementDesc {
    /// An element `name` from `top` to `bottom`; add its sections, top
    /// first, with [`section`](Self::section).
    #[must_use]
    pub fn new(name: impl Into<String>, top: End, bottom: End) -> ElementDesc {
        ElementDesc {
            name: name.into(),
            top,
            bottom,
            sections: Vec::new(),
            temperature_k: None,
            mirror: Vec::new(),
            blade: None,
            allow_thin_sections: false,
        }
    }

    /// Append a section (top first).
    #[must_use]
    pub fn section(mut self, s: SectionDesc) -> ElementDesc {
        self.sections.push(s);
        self
    }

    /// The element's temperature for noise, K (default: the model's).
    #[must_use]
    pub fn temperature(mut self, k: f64) -> ElementDesc {
        self.temperature_k = Some(k);
        self
    }

    /// Symmetric copies: mirror the attachment offsets in x, y or both
    /// (`[Axis::X]`: 2 elements named NAME-1, NAME-2; `[Axis::X, Axis::Y]`: 4).
    /// Use it for the four wires of a stage: mirrored copies share one
    /// element evaluation and make the model's symmetry visible.
    #[must_use]
    pub fn mirror<I: IntoIterator<Item = Axis>>(mut self, axes: I) -> ElementDesc {
        self.mirror = axes.into_iter().collect();
        self
    }

    /// A blade spring at the top (one per copy).
    #[must_use]
    pub fn blade(mut self, b: BladeDesc) -> ElementDesc {
        self.blade = Some(b);
        self
    }

    /// Accept sections thinner than the material's surface-loss depth,
    /// extrapolating the surface-loss model as the thesis does (sec. 4.4.9).
    #[must_use]
    pub fn allow_thin_sections(mut self, yes: bool) -> ElementDesc {
        self.allow_thin_sections = yes;
        self
    }
}

/// A 6 x 6 spring between two points.
#[derive(Clone, Debug, PartialEq)]
pub struct SpringDesc {
    name: String,
    from: End,
    to: End,
    stiffness: [[f64; 6]; 6],
    preload: [f64; 6],
    loss: SpringLoss,
    temperature_k: Option<f64>,
}

impl SpringDesc {
    /// A spring `name` on the relative motion (to - from) of two points,
    /// with no stiffness yet.
    #[must_use]
    pub fn new(name: impl Into<String>, from: End, to: End) -> SpringDesc {
        SpringDesc {
            name: name.into(),
            from,
            to,
            stiffness: [[0.0; 6]; 6],
            preload: [0.0; 6],
            loss: SpringLoss::default(),
            temperature_k: None,
        }
    }

    /// Add diagonal stiffnesses `[x, y, z, rx, ry, rz]` (N/m, N m/rad).
    #[must_use]
    pub fn diagonal(mut self, k: [f64; 6]) -> SpringDesc {
        for (i, x) in k.iter().enumerate() {
            self.stiffness[i][i] += x;
        }
        self
    }

    /// Add a full 6 x 6 stiffness, SI.
    #[must_use]
    pub fn matrix(mut self, k: [[f64; 6]; 6]) -> SpringDesc {
        for (r, row) in k.iter().enumerate() {
            for (c, x) in row.iter().enumerate() {
                self.stiffness[r][c] += x;
            }
        }
        self
    }

    /// The force and moment on the `to` body at zero deflection, N and N m.
    #[must_use]
    pub fn preload(mut self, p: [f64; 6]) -> SpringDesc {
        self.preload = p;
        self
    }

    /// The loss law (counted as bulk loss).
    #[must_use]
    pub fn loss(mut self, loss: SpringLoss) -> SpringDesc {
        self.loss = loss;
        self
    }

    /// Temperature for noise, K (default: the model's).
    #[must_use]
    pub fn temperature(mut self, k: f64) -> SpringDesc {
        self.temperature_k = Some(k);
        self
    }
}

/// The interferometer readout: the laser spot on a body.
#[derive(Clone, Debug, PartialEq)]
pub struct ReadoutDesc {
    body: String,
    spot_m: [f64; 3],
    beam: [f64; 3],
}

impl ReadoutDesc {
    /// The spot at the centre of mass of `body`, beam along +x.
    #[must_use]
    pub fn new(body: impl Into<String>) -> ReadoutDesc {
        ReadoutDesc {
            body: body.into(),
            spot_m: [0.0; 3],
            beam: [1.0, 0.0, 0.0],
        }
    }

    /// The spot's offset from the centre of mass, m.
    #[must_use]
    pub fn spot(mut self, m: [f64; 3]) -> ReadoutDesc {
        self.spot_m = m;
        self
    }

    /// The beam direction (tilt it from horizontal for the earth-curvature
    /// coupling of thesis sec. 2.5).
    #[must_use]
    pub fn beam(mut self, dir: [f64; 3]) -> ReadoutDesc {
        self.beam = dir;
        self
    }
}

/// Builds an [`Assembly`]: see the module documentation.
#[derive(Clone, Debug)]
#[must_use]
pub struct AssemblyBuilder {
    name: String,
    temperature_k: f64,
    gravity_m_s2: f64,
    kind: ElementKind,
    thermoelastic: Thermoelastic,
    linearise: Linearise,
    materials: Option<MaterialDb>,
    bodies: Vec<BodyDesc>,
    ground_points: BTreeMap<String, [f64; 3]>,
    elements: Vec<ElementDesc>,
    springs: Vec<SpringDesc>,
    readout: Option<ReadoutDesc>,
}

impl Assembly {
    /// Start building an assembly named `name` (300 K, standard gravity,
    /// exact elements, the embedded material database).
    pub fn builder(name: impl Into<String>) -> AssemblyBuilder {
        AssemblyBuilder {
            name: name.into(),
            temperature_k: 300.0,
            gravity_m_s2: crate::constants::G_N,
            kind: ElementKind::Exact,
            thermoelastic: Thermoelastic::Linear,
            linearise: Linearise::Model,
            materials: None,
            bodies: Vec::new(),
            ground_points: BTreeMap::new(),
            elements: Vec::new(),
            springs: Vec::new(),
            readout: None,
        }
    }
}

impl AssemblyBuilder {
    /// The model's temperature, K (materials are taken at it; members and
    /// springs without their own temperature are at it for noise).
    pub fn temperature(mut self, k: f64) -> AssemblyBuilder {
        self.temperature_k = k;
        self
    }

    /// The acceleration of gravity, m/s^2 (default 9.80665).
    pub fn gravity(mut self, m_s2: f64) -> AssemblyBuilder {
        self.gravity_m_s2 = m_s2;
        self
    }

    /// How members are modelled: exact distributed-mass elements (the
    /// default, with violin modes) or massless wires (the lumped model).
    pub fn element_kind(mut self, kind: ElementKind) -> AssemblyBuilder {
        self.kind = kind;
        self
    }

    /// The members' thermoelastic strength (default
    /// [`Thermoelastic::Linear`]; [`Thermoelastic::Stress`] uses each
    /// section's equilibrium stress, Cagnoli and Willems 2002).
    pub fn thermoelastic(mut self, t: Thermoelastic) -> AssemblyBuilder {
        self.thermoelastic = t;
        self
    }

    /// Where the dynamics is linearised (default [`Linearise::Model`], the
    /// model geometry; [`Linearise::Equilibrium`] about the exact static
    /// equilibrium, members stretched and bodies turned).
    pub fn linearise(mut self, l: Linearise) -> AssemblyBuilder {
        self.linearise = l;
        self
    }

    /// The material database (default: the embedded one). Use it for
    /// overrides and new materials.
    pub fn materials(mut self, db: MaterialDb) -> AssemblyBuilder {
        self.materials = Some(db);
        self
    }

    /// Add a body.
    pub fn body(mut self, b: BodyDesc) -> AssemblyBuilder {
        self.bodies.push(b);
        self
    }

    /// A named point on ground, global position, m.
    pub fn ground_point(mut self, name: impl Into<String>, at_m: [f64; 3]) -> AssemblyBuilder {
        self.ground_points.insert(name.into(), at_m);
        self
    }

    /// Add an element (and its mirrored copies).
    pub fn element(mut self, e: ElementDesc) -> AssemblyBuilder {
        self.elements.push(e);
        self
    }

    /// Add a spring.
    pub fn spring(mut self, s: SpringDesc) -> AssemblyBuilder {
        self.springs.push(s);
        self
    }

    /// Set the readout.
    pub fn readout(mut self, r: ReadoutDesc) -> AssemblyBuilder {
        self.readout = Some(r);
        self
    }

    /// The material database the model is built with.
    pub fn material_db(&self) -> MaterialDb {
        self.materials.clone().unwrap_or_else(MaterialDb::embedded)
    }

    /// Resolve every description, build the members and solve the
    /// equilibrium.
    pub fn build(self) -> Result<Assembly, AssemblyError> {
        let db = self.material_db();
        self.build_with(&db)
    }

    pub(crate) fn build_with(self, db: &MaterialDb) -> Result<Assembly, AssemblyError> {
        let temperature_k = self.temperature_k;
        if !(temperature_k.is_finite() && temperature_k > 0.0) {
            return Err(invalid(
                "model.temperature",
                format!("{temperature_k} K: a temperature is above 0 K"),
            ));
        }
        let material = |name: &str, field: &str| -> Result<Material, AssemblyError> {
            match db.get_at(name, temperature_k) {
                Ok(m) => Ok(m.clone()),
                Err(crate::material::MaterialError::Unknown { known, .. }) => Err(invalid(
                    field,
                    format!("unknown material {name:?}; known: {}", known.join(", ")),
                )),
                // The table has the material, not at this temperature: the
                // value at fault is the model's temperature (issue 15 item 5).
                Err(e @ crate::material::MaterialError::NotAtTemperature { .. }) => Err(invalid(
                    "model.temperature",
                    format!(
                        "{temperature_k} K: {e} (needed by {field}); set model.temperature to a tabulated temperature, or add a [[material]] with base = {name:?} and temperature = \"{temperature_k} K\""
                    ),
                )),
                Err(e) => Err(invalid(field, e.to_string())),
            }
        };
        // bodies
        let mut bodies = Vec::new();
        for b in &self.bodies {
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
                    Some(rho * s.volume())
                }
                _ => None,
            };
            let mass = b.mass_kg.or(shape_mass).ok_or_else(|| {
                invalid(f("mass"), "missing: give `mass`, or `shape` and `material`")
            })?;
            let inertia = match (&b.inertia_kg_m2, &b.shape) {
                (Some(i), _) => *i,
                (None, Some(s)) => s.inertia(mass, &f("shape"))?,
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
                position_m: b.position_m,
            });
        }
        let end = |e: &End, field: String| -> Result<Attachment, AssemblyError> {
            let (anchor, points) = if e.body == "ground" {
                (Anchor::Ground, &self.ground_points)
            } else {
                let i = self
                    .bodies
                    .iter()
                    .position(|b| b.name == e.body)
                    .ok_or_else(|| {
                        invalid(
                            format!("{field}.body"),
                            format!(
                                "unknown body {:?}; bodies: ground, {}",
                                e.body,
                                self.bodies
                                    .iter()
                                    .map(|b| b.name.as_str())
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ),
                        )
                    })?;
                (Anchor::Body(i), &self.bodies[i].points)
            };
            let offset = match &e.at {
                At::Offset(a) => *a,
                At::Point(p) => *points.get(p).ok_or_else(|| {
                    invalid(
                        format!("{field}.point"),
                        format!(
                            "{:?} has no point {p:?}; points: {}",
                            e.body,
                            points.keys().cloned().collect::<Vec<_>>().join(", ")
                        ),
                    )
                })?,
            };
            Ok(Attachment {
                anchor,
                offset_m: offset,
            })
        };
        // elements
        let mut members = Vec::new();
        for el in &self.elements {
            let base = format!("element.{}", el.name);
            let mut sections = Vec::new();
            let mut ratings = Vec::new();
            for (i, s) in el.sections.iter().enumerate() {
                let sf = format!("{base}.section[{}]", i + 1);
                let mat = material(&s.material, &format!("{sf}.material"))?;
                s.profile
                    .validate()
                    .map_err(|e| invalid(sf.clone(), e.to_string()))?;
                if s.length_m.is_nan() || s.length_m <= 0.0 {
                    return Err(invalid(format!("{sf}.length"), "must be positive"));
                }
                ratings.push(SectionRating {
                    material: mat.name.clone(),
                    area_m2: s.profile.area(),
                    breaking_strength_pa: mat.breaking_strength_pa,
                    working_stress_pa: mat.working_stress_pa(),
                });
                sections.push(WireSection {
                    length_m: s.length_m,
                    profile: s.profile,
                    orientation_rad: s.angle_rad,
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
            for (j, m) in el.mirror.iter().enumerate() {
                let k = match m {
                    Axis::X => 0,
                    Axis::Y => 1,
                    Axis::Z => {
                        return Err(invalid(
                            format!("{base}.mirror"),
                            "\"z\": mirror in \"x\" or \"y\"",
                        ))
                    }
                };
                if el.mirror[..j].contains(m) {
                    // issue 15: ["x", "y", "y"] made 8 coincident copies
                    return Err(invalid(
                        format!("{base}.mirror"),
                        "an axis is given twice: mirror in \"x\", \"y\" or both, once each",
                    ));
                }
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
            let temp = el.temperature_k;
            let first = members.len();
            let mut first_secs: Option<Vec<WireSection>> = None;
            let blade = match &el.blade {
                None => None,
                Some(b) => Some(
                    b.resolve(temp.unwrap_or(temperature_k), |m| {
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
                let element: Box<dyn EndStiffness + Send + Sync> = match self.kind {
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
                    // a mirrored copy's blade tip is mirrored too
                    Some(b) => {
                        let d = b.direction;
                        let b = Blade {
                            direction: [d[0] * fl[0], d[1] * fl[1], d[2]],
                            ..b.clone()
                        };
                        Box::new(BladedMember::new(element, b))
                    }
                    None => element,
                };
                // a copy with the same sections is the same element
                let same_as = match &first_secs {
                    Some(f) if *f == secs => Some(first),
                    _ => None,
                };
                if c == 0 {
                    first_secs = Some(secs.clone());
                }
                members.push(Member {
                    name,
                    top: flip(&top),
                    bottom: flip(&bottom),
                    element,
                    temperature_k: temp,
                    ratings: ratings.clone(),
                    same_as,
                    sections: secs,
                });
            }
        }
        // springs
        let mut springs = Vec::new();
        for s in &self.springs {
            let base = format!("spring.{}", s.name);
            springs.push(Spring {
                name: s.name.clone(),
                from: end(&s.from, format!("{base}.from"))?,
                to: end(&s.to, format!("{base}.to"))?,
                stiffness: s.stiffness,
                preload: s.preload,
                loss: s.loss.clone(),
                temperature_k: s.temperature_k,
            });
        }
        let readout = match &self.readout {
            None => None,
            Some(r) => {
                let body = self
                    .bodies
                    .iter()
                    .position(|b| b.name == r.body)
                    .ok_or_else(|| {
                        invalid(
                            "readout.body",
                            format!(
                                "unknown body {:?}; bodies: {}",
                                r.body,
                                self.bodies
                                    .iter()
                                    .map(|b| b.name.as_str())
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ),
                        )
                    })?;
                Some(Readout {
                    body,
                    spot_m: r.spot_m,
                    beam: r.beam,
                })
            }
        };
        Assembly::new(AssemblyParts {
            name: self.name,
            temperature_k,
            gravity_m_s2: self.gravity_m_s2,
            bodies,
            members,
            springs,
            readout,
            thermoelastic: self.thermoelastic,
            linearise: self.linearise,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::assembly::{load_model, AIGO_TOML};
    use crate::modes::Dof;

    /// The builder's AIGO (as in the module doc) against the embedded file:
    /// the same model, so modes and noise agree to rounding (issue 11:
    /// 1e-12).
    fn aigo_by_builder() -> Assembly {
        Assembly::builder("AIGO test mass on four niobium ribbons")
            .temperature(300.0)
            .body(
                BodyDesc::new("tm")
                    .mass(4.2)
                    .shape("sapphire", Shape::cylinder(0.15, 0.06, Axis::X)),
            )
            .element(
                ElementDesc::new(
                    "ribbon",
                    End::ground([0.005, 0.075, 0.3]),
                    End::body("tm", [0.005, 0.075, 0.0]),
                )
                .section(SectionDesc::ribbon(0.3, "niobium", 25e-6, 3e-3, Axis::X))
                .mirror([Axis::X, Axis::Y]),
            )
            .readout(ReadoutDesc::new("tm").spot([-0.03, 0.0, 0.0]))
            .build()
            .unwrap()
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
    }

    #[test]
    fn aigo_built_in_code_is_the_aigo_file() {
        let file = load_model(AIGO_TOML).unwrap().assembly;
        let code = aigo_by_builder();
        assert_eq!(file.members.len(), code.members.len());
        assert_eq!(file.bodies, code.bodies);
        let (mf, mc) = (file.modes(2000.0).unwrap(), code.modes(2000.0).unwrap());
        assert_eq!(mf.len(), mc.len());
        assert!(mf.len() > 20, "{} modes below 2 kHz", mf.len());
        for (a, b) in mf.iter().zip(&mc) {
            assert!(
                rel(a.frequency_hz, b.frequency_hz) < 1e-12,
                "{} vs {}",
                a.frequency_hz,
                b.frequency_hz
            );
        }
        let f: Vec<f64> = (0..40).map(|k| 2.0 * 1.2_f64.powi(k)).collect();
        let (nf, nc) = (
            file.thermal_noise_total(&f).unwrap(),
            code.thermal_noise_total(&f).unwrap(),
        );
        for (a, b) in nf.iter().zip(&nc) {
            assert!(rel(*a, *b) < 1e-12, "{a} vs {b}");
        }
    }

    #[test]
    fn builder_errors_name_the_field() {
        let e = Assembly::builder("x")
            .body(BodyDesc::new("tm").mass(1.0))
            .build()
            .unwrap_err()
            .to_string();
        assert!(e.contains("body.tm.inertia"), "{e}");
        let e = Assembly::builder("x")
            .body(BodyDesc::new("tm").shape("unobtainium", Shape::cuboid(0.1, 0.1, 0.1)))
            .build()
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("body.tm.material") && e.contains("unobtainium"),
            "{e}"
        );
        let wire = |mirror: Vec<Axis>| {
            Assembly::builder("x")
                .body(BodyDesc::new("tm").mass(1.0).inertia_principal([1e-3; 3]))
                .element(
                    ElementDesc::new(
                        "w",
                        End::ground([0.0, 0.01, 0.5]),
                        End::body("mass", [0.0, 0.01, 0.0]),
                    )
                    .section(SectionDesc::fibre(0.5, "steel-c85", 1e-4))
                    .mirror(mirror),
                )
                .build()
                .unwrap_err()
                .to_string()
        };
        let e = wire(vec![Axis::Y]);
        assert!(
            e.contains("element.w.bottom.body") && e.contains("\"mass\""),
            "{e}"
        );
        let e = Assembly::builder("x")
            .body(BodyDesc::new("tm").mass(1.0).inertia_principal([1e-3; 3]))
            .element(
                ElementDesc::new(
                    "w",
                    End::ground([0.0, 0.01, 0.5]),
                    End::body("tm", [0.0, 0.01, 0.0]),
                )
                .section(SectionDesc::fibre(0.5, "steel-c85", 1e-4))
                .mirror([Axis::X, Axis::Y, Axis::Y]),
            )
            .build()
            .unwrap_err()
            .to_string();
        assert!(e.contains("element.w.mirror") && e.contains("twice"), "{e}");
    }

    /// A single mass on one vertical massless wire: the pendulum frequency
    /// is sqrt(g / L) / 2 pi plus the wire's bending stiffness (a few 1e-3
    /// for a 100 um steel wire), and the bounce is sqrt(E A / (L m)).
    #[test]
    fn simple_pendulum_by_builder_has_the_closed_form_frequencies() {
        let (l, r, m) = (0.5, 1e-4, 1.0);
        let asm = Assembly::builder("pendulum")
            .element_kind(ElementKind::Massless)
            .body(BodyDesc::new("m").mass(m).inertia_principal([1e-3; 3]))
            .element(
                ElementDesc::new("w", End::ground([0.0, 0.0, l]), End::body("m", [0.0; 3]))
                    .section(SectionDesc::fibre(l, "steel-c85", r)),
            )
            .build()
            .unwrap();
        let modes = asm.lumped().unwrap().modes().unwrap();
        let g = crate::constants::G_N;
        let pend = (g / l).sqrt() / (2.0 * PI);
        let x = modes
            .iter()
            .find(|md| md.dof == Dof::L)
            .unwrap()
            .frequency_hz;
        assert!((x / pend - 1.0).abs() < 1e-2, "{x} vs {pend}");
        let e = MaterialDb::embedded()
            .get("steel-c85")
            .unwrap()
            .youngs_modulus_pa;
        let bounce = (e * PI * r * r / (l * m)).sqrt() / (2.0 * PI);
        let v = modes
            .iter()
            .find(|md| md.dof == Dof::V)
            .unwrap()
            .frequency_hz;
        assert!((v / bounce - 1.0).abs() < 1e-3, "{v} vs {bounce}");
    }
}
