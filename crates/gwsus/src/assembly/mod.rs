//! The 6-DOF suspension assembly: rigid bodies joined by members and springs,
//! hanging from ground (thesis sec. 3.1, Barton's toolkit; ARCHITECTURE.md,
//! "One idea at the centre").
//!
//! Everything is a view of one matrix, the dynamic stiffness on body
//! coordinates
//!
//! ```text
//! D(w) = sum_e G_e^T D_e(w, T_e) G_e  +  sum_s G_s^T K_s G_s  +  K_geo  -  w^2 M
//! ```
//!
//! - D_e is a member's 12 x 12 end dynamic stiffness ([`EndStiffness`]),
//!   rotated to the global frame if the member is tilted, under the tension
//!   T_e found by [`Equilibrium`];
//! - G maps a body's 6 coordinates (translation of its centre of mass and
//!   rotation, global axes) to the motion of an attachment point at offset r:
//!   u_p = u_c + theta x r, rotation theta;
//! - K_s is a spring's 6 x 6 stiffness on the relative motion of its two
//!   points;
//! - K_geo is the geometric stiffness of the static forces acting at points
//!   off the centres of mass, (F.r) I - (F r^T + r F^T)/2 on the rotations of
//!   each body (the second-order potential of a force F fixed in space at a
//!   point r turning with the body). It sets the pitch and roll frequencies:
//!   a wire attached a height d above the centre of mass adds T d;
//! - M holds the body masses and inertia tensors about their centres of mass.
//!
//! Body coordinates are ordered body by body, `[x, y, z, rx, ry, rz]` each,
//! named L, T, V, R, P, Y (x along the beam, y transverse, z vertical up;
//! roll about x, pitch about y, yaw about z, right-handed). Ground is fixed;
//! its motion enters transfer functions as a prescribed displacement.
//!
//! Members are `Box<dyn EndStiffness>`: the [`wire::MasslessWire`] of the
//! lumped model (the default), or with `[model] elements = "exact"` the
//! exact distributed-mass [`crate::element::Element`].

// Dense small-matrix code reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

pub mod blade;
pub mod builder;
pub mod lumped;
pub mod response;
pub mod spring_loss;
mod statics;
mod sweep;
mod symmetry;
pub mod wire;

use crate::dynamics::{DynamicsError, EndStiffness, LossSelect};
use crate::linalg::{CMat, Lu};
use crate::material::MaterialError;
use num_complex::Complex64;
use serde::Serialize;
use wire::M12;

pub use lumped::{LumpedModel, Mode, StateSpace};
pub use response::{Drive, NoiseSpectrum, NoiseTerm, Probe};
pub use wire::{MasslessWire, WireSection};

use crate::constants::K_B;

pub(crate) type C = Complex64;

/// Names of the 6 coordinates of a body (LIGO convention):
/// [`Dof::as_str`](crate::modes::Dof::as_str) of [`Dof::ALL`](crate::modes::Dof::ALL).
pub const DOF_NAMES: [&str; 6] = {
    use crate::modes::Dof;
    [
        Dof::L.as_str(),
        Dof::T.as_str(),
        Dof::V.as_str(),
        Dof::R.as_str(),
        Dof::P.as_str(),
        Dof::Y.as_str(),
    ]
};
/// Axes of the 6 coordinates of a body: [`Direction::as_str`](crate::modes::Direction::as_str)
/// of [`Direction::ALL`](crate::modes::Direction::ALL).
pub const DOF_AXES: [&str; 6] = {
    use crate::modes::Direction;
    [
        Direction::X.as_str(),
        Direction::Y.as_str(),
        Direction::Z.as_str(),
        Direction::Rx.as_str(),
        Direction::Ry.as_str(),
        Direction::Rz.as_str(),
    ]
};

/// What an attachment point is fixed to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Anchor {
    /// The (fixed or driven) ground, whose origin is the global origin.
    Ground,
    /// A body, by index.
    Body(usize),
}

/// A point fixed to ground or a body.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Attachment {
    /// What the point is on.
    pub anchor: Anchor,
    /// Offset from the body's centre of mass (or the global origin for
    /// ground), global axes, m.
    pub offset_m: [f64; 3],
}

/// A rigid body.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Body {
    /// Name (unique).
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Inertia tensor about the centre of mass, global axes, kg m^2.
    pub inertia_kg_m2: [[f64; 3]; 3],
    /// Position of the centre of mass, m.
    pub position_m: [f64; 3],
}

/// Strength data of one section of a member, for stresses.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SectionRating {
    /// Material name.
    pub material: String,
    /// Cross-sectional area, m^2.
    pub area_m2: f64,
    /// Breaking strength, Pa.
    pub breaking_strength_pa: f64,
    /// Safe working stress, Pa.
    pub working_stress_pa: f64,
}

/// A distributed member between two attachment points.
pub struct Member {
    /// Name (unique).
    pub name: String,
    /// Upper end.
    pub top: Attachment,
    /// Lower end.
    pub bottom: Attachment,
    /// The member's end stiffness.
    pub element: Box<dyn EndStiffness + Send + Sync>,
    /// Temperature for thermal noise, K (`None`: the model's).
    pub temperature_k: Option<f64>,
    /// Strength of each section, for stresses (may be empty).
    pub ratings: Vec<SectionRating>,
    /// Index of an earlier member whose element is identical to this one
    /// (a mirrored copy with the same sections). Its end stiffness is then
    /// reused whenever the two tensions agree, which makes a symmetric
    /// N-wire stage cost one element evaluation per frequency.
    pub same_as: Option<usize>,
    /// The member's uniform sections as built, top first (profile angles
    /// as mirrored): what the reports compare with the chapter-2 closed
    /// forms. Empty for a member not built from section descriptions.
    pub sections: Vec<WireSection>,
}

impl std::fmt::Debug for Member {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Member")
            .field("name", &self.name)
            .field("top", &self.top)
            .field("bottom", &self.bottom)
            .field("length", &self.element.length())
            .finish()
    }
}

/// A 6 x 6 spring between two points (a blade, a lumped stage, a flexure).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Spring {
    /// Name (unique).
    pub name: String,
    /// First point.
    pub from: Attachment,
    /// Second point.
    pub to: Attachment,
    /// Stiffness on the relative motion (to - from) of the two points,
    /// `[x, y, z, rx, ry, rz]`, SI (N/m, N/rad, N m/rad).
    pub stiffness: [[f64; 6]; 6],
    /// Force and moment the spring exerts on the `to` body at zero
    /// deflection (its preload), N and N m; the opposite acts on `from`.
    pub preload: [f64; 6],
    /// Loss angle as a function of frequency (structural, viscous, Debye
    /// or a table), counted as bulk loss.
    pub loss: spring_loss::SpringLoss,
    /// Temperature for thermal noise, K (`None`: the model's).
    pub temperature_k: Option<f64>,
}

/// The interferometer readout: the laser spot on a body.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Readout {
    /// Body index.
    pub body: usize,
    /// Spot position relative to the centre of mass, m.
    pub spot_m: [f64; 3],
    /// Unit beam direction (tilt it from horizontal for the earth-curvature
    /// vertical coupling of thesis sec. 2.5).
    pub beam: [f64; 3],
}

/// The thermoelastic strength of an assembly's members (`[model]
/// thermoelastic` in a model file).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum Thermoelastic {
    /// E alpha^2 T / (rho C), no stress term (thesis eq. 2.9): the
    /// default, the thesis's models.
    #[default]
    Linear,
    /// The tension-dependent strength of Cagnoli and Willems (Phys. Rev. B
    /// 65, 174111, 2002), E T / (rho C) (alpha - sigma (1/E) dE/dT)^2, with
    /// each section's equilibrium stress sigma = tension / area (pygwinc's
    /// and the 1-D chain's physics; a tapered fused-silica fibre's thick
    /// ends sit near the stress that cancels it).
    Stress,
}

/// Where an assembly's dynamics is linearised (`[model] linearise` in a
/// model file).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum Linearise {
    /// At the model geometry (the file's positions, unstretched members)
    /// with the equilibrium forces: the default, and every model's meaning
    /// before this option. The sag changes the geometry by the members'
    /// strain (1e-3 for steel wires, 1e-2 for fused-silica fibres), so mode
    /// frequencies differ from [`Linearise::Equilibrium`]'s by about that
    /// fraction times the share of the geometry in each mode.
    #[default]
    Model,
    /// About the exact static equilibrium (issue 12 item 2): the statics
    /// includes the bending moments of the members' clamps (each clamp fixed
    /// to its body along the model chord), then bodies are moved and turned
    /// to their equilibrium poses (attachment offsets and inertia tensors
    /// turned with them), members lie along their equilibrium chords,
    /// stretched to their chord lengths (mass and E A / L0 kept). Blades
    /// are preloaded: each tip holds its model position under the
    /// equilibrium load (as a blade built flat at its working load; the
    /// file's geometry is the loaded one), with its tip direction turned
    /// with its body; `blade_deflection_m` is then the deflection its
    /// preload takes. Springs keep their stiffness matrices in global axes
    /// (their ends move and their arms turn).
    Equilibrium,
}

/// Everything that defines an assembly, before the equilibrium is solved.
#[derive(Debug)]
pub struct AssemblyParts {
    /// Model name.
    pub name: String,
    /// Temperature, K.
    pub temperature_k: f64,
    /// Acceleration of gravity, m/s^2.
    pub gravity_m_s2: f64,
    /// Bodies.
    pub bodies: Vec<Body>,
    /// Members.
    pub members: Vec<Member>,
    /// Springs.
    pub springs: Vec<Spring>,
    /// Readout, if any.
    pub readout: Option<Readout>,
    /// Thermoelastic strength of the members.
    pub thermoelastic: Thermoelastic,
    /// Where the dynamics is linearised.
    pub linearise: Linearise,
}

/// Errors of assemblies.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AssemblyError {
    /// A model value is invalid; `field` names it (`body.tm.mass`).
    #[error("{field}: {reason}")]
    Invalid {
        /// the field, as a path in the model
        field: String,
        /// what is wrong and what would be valid
        reason: String,
    },
    /// The model file does not parse.
    #[error("model file: {0}")]
    Parse(String),
    /// A material problem.
    #[error(transparent)]
    Material(#[from] MaterialError),
    /// A member could not be evaluated.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// A member would have to push.
    #[error("element {element}: in compression at equilibrium (tension {tension_n:.4} N); wires cannot push")]
    Compression {
        /// member name
        element: String,
        /// its tension, N
        tension_n: f64,
    },
    /// The equilibrium is unstable (a negative or zero stiffness).
    #[error("unstable equilibrium: stiffness eigenvalue {eigenvalue:.4e} (w^2, rad^2/s^2) in a mode dominated by {dof} (body.{}); check the [[element]] and [[spring]] tables that hold it and their attachment heights", dof.split('.').next().unwrap_or(dof))]
    Unstable {
        /// the dominant coordinate of the offending mode, `body.DOF`
        dof: String,
        /// the eigenvalue of M^-1 K
        eigenvalue: f64,
    },
    /// The static solve found no equilibrium.
    #[error("no static equilibrium: {reason}")]
    NoEquilibrium {
        /// what failed and where
        reason: String,
    },
    /// D(w) is singular at this frequency (an exact resonance of a loss-free model).
    #[error("the assembly's dynamic stiffness is singular at {frequency_hz} Hz")]
    Singular {
        /// frequency, Hz
        frequency_hz: f64,
    },
    /// The model has no readout.
    #[error("the model has no [readout]")]
    NoReadout,
}

pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> AssemblyError {
    AssemblyError::Invalid {
        field: field.into(),
        reason: reason.into(),
    }
}

/// Static load of one section of a member.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SectionStress {
    /// Material name.
    pub material: String,
    /// Axial stress, Pa.
    pub stress_pa: f64,
    /// Breaking strength over stress.
    pub safety_factor: f64,
    /// Whether the stress exceeds the material's working stress.
    pub above_working_stress: bool,
}

/// Static load of one member.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MemberLoad {
    /// Member name.
    pub name: String,
    /// Tension, N (the mean tension of a member with mass).
    pub tension_n: f64,
    /// Stress in each section.
    pub sections: Vec<SectionStress>,
    /// Distance between the member's ends at equilibrium (its stretched
    /// chord; the model length is the unstretched one), m.
    pub length_m: f64,
    /// Unit direction of the chord at equilibrium, bottom to top, global
    /// axes (x L, y T, z V).
    pub direction: [f64; 3],
    /// Displacement of the blade tip from its unloaded position, m, global
    /// axes; `None` for a member without a blade.
    pub blade_deflection_m: Option<[f64; 3]>,
}

/// Static force in one spring.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SpringLoad {
    /// Spring name.
    pub name: String,
    /// Force and moment on the `to` body, N, N m.
    pub force: [f64; 6],
}

/// The static equilibrium under gravity: the geometrically nonlinear
/// statics of [`statics`] (members pull along their current chords, blades
/// deflect, springs add their preloads), solved by Newton's method from the
/// unloaded model geometry. The dynamics is linearised with these forces at
/// the model geometry (the sag changes the geometry by the members' strain,
/// below 1e-2, and by blade deflections along the blade tips' lines).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Equilibrium {
    /// Member tensions and stresses.
    pub members: Vec<MemberLoad>,
    /// Spring forces.
    pub springs: Vec<SpringLoad>,
    /// Static displacement of each body from the unloaded geometry,
    /// `[x, y, z, rx, ry, rz]` (translation of the centre of mass and
    /// rotation vector), m and rad.
    pub sag: Vec<[f64; 6]>,
    /// Position of each body's centre of mass at equilibrium, m.
    pub positions_m: Vec<[f64; 3]>,
    /// Newton steps the static solve took (a diagnostic, not in the JSON:
    /// it and the residual are rounding-level details).
    #[serde(skip)]
    pub newton_iterations: usize,
    /// The largest unbalanced force left on a body over the total weight
    /// (moments over the weight times the longest member); below 1e-10.
    #[serde(skip)]
    pub residual: f64,
    /// Warnings (stress above working stress).
    pub warnings: Vec<String>,
}

/// The most member evaluations (frequencies x members and springs) one
/// response or noise sweep may cost: about a minute for the 24-member aLIGO
/// quad on one core (issue 15 item 2, docs/reliability.md). A longer
/// sweep is refused with its estimate before any work is done.
pub const MAX_SWEEP_WORK: usize = 4_000_000;

/// A body that the static equilibrium turns by more than this from the
/// model geometry gets a warning (the dynamics is linearised at the model
/// geometry), rad.
pub const TURN_WARNING_RAD: f64 = 1e-3;

/// A body that the static equilibrium turns by more than this from the
/// model geometry is refused: the geometric terms of the linearised
/// dynamics (attachment offsets, inertia axes) would be wrong by about this
/// fraction, rad.
pub const TURN_LIMIT_RAD: f64 = 0.1;

/// A suspension assembly with its equilibrium solved.
#[derive(Debug)]
pub struct Assembly {
    name: String,
    temperature_k: f64,
    gravity_m_s2: f64,
    bodies: Vec<Body>,
    pub(crate) members: Vec<Member>,
    springs: Vec<Spring>,
    readout: Option<Readout>,
    pub(crate) frames: Vec<Option<[[f64; 3]; 3]>>,
    axes: Vec<[f64; 3]>,
    equilibrium: Equilibrium,
    /// Member tensions, N (those of `equilibrium`, flat for the per-frequency loops).
    pub(crate) tensions: Vec<f64>,
    k_geo: Vec<[[f64; 3]; 3]>,
    thermoelastic: Thermoelastic,
    linearise: Linearise,
    /// Work shared between calls: the first-order loss form and the last
    /// lumped spectrum's solves (`sweep` module).
    cache: Box<sweep::Cache>,
}

/// The end stiffnesses of the members then the springs, in global axes,
/// at one frequency: part `p` is `parts[p]`. Identical vertical members
/// share one stored matrix.
pub(crate) struct Parts {
    mats: Vec<M12>,
    which: Vec<usize>,
}

impl Parts {
    /// The parts in order.
    pub(crate) fn iter(&self) -> impl Iterator<Item = &M12> {
        self.which.iter().map(|&k| &self.mats[k])
    }
}

impl From<Vec<M12>> for Parts {
    fn from(mats: Vec<M12>) -> Self {
        let which = (0..mats.len()).collect();
        Parts { mats, which }
    }
}

impl std::ops::Index<usize> for Parts {
    type Output = M12;
    fn index(&self, p: usize) -> &M12 {
        &self.mats[self.which[p]]
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// The Rodrigues rotation taking z to the unit member axis `e` (its columns
/// are the member's x, y, z in global axes); `None` for a vertical member.
fn member_frame(e: [f64; 3]) -> Option<[[f64; 3]; 3]> {
    if e[0].abs() < 1e-12 && e[1].abs() < 1e-12 {
        return None;
    }
    let vx = cross([0.0, 0.0, 1.0], e);
    let c = e[2];
    Some(statics::rodrigues(vx, 1.0, |kk| kk / (1.0 + c)))
}

/// The 6 x 6 map from body coordinates to the motion of a point at offset r:
/// [[I, -[r]x], [0, I]] (u_p = u_c + theta x r).
fn rigid_map(r: [f64; 3]) -> [[f64; 6]; 6] {
    let mut g = [[0.0; 6]; 6];
    for (i, row) in g.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    // -[r]x
    let m = [[0.0, r[2], -r[1]], [-r[2], 0.0, r[0]], [r[1], -r[0], 0.0]];
    for i in 0..3 {
        for j in 0..3 {
            g[i][3 + j] = m[i][j];
        }
    }
    g
}

/// The readout-like vector of a point: displacement of the point at offset
/// `r` along unit `dir` is [dir, r x dir] . q.
pub(crate) fn point_vector(r: [f64; 3], dir: [f64; 3]) -> [f64; 6] {
    let m = cross(r, dir);
    [dir[0], dir[1], dir[2], m[0], m[1], m[2]]
}

impl Assembly {
    /// Validate the parts, solve the static equilibrium, check stability.
    pub fn new(parts: AssemblyParts) -> Result<Assembly, AssemblyError> {
        let AssemblyParts {
            name,
            temperature_k,
            gravity_m_s2,
            bodies,
            members,
            springs,
            readout,
            thermoelastic,
            linearise,
        } = parts;
        if !(temperature_k.is_finite() && temperature_k > 0.0) {
            return Err(invalid(
                "model.temperature",
                format!("{temperature_k} K must be positive"),
            ));
        }
        if !(gravity_m_s2.is_finite() && gravity_m_s2 >= 0.0) {
            return Err(invalid("model.gravity", "must be zero or positive"));
        }
        let mut names = std::collections::BTreeSet::new();
        names.insert("ground".to_string());
        for b in &bodies {
            let f = |x: &str| format!("body.{}.{x}", b.name);
            if !names.insert(b.name.clone()) {
                return Err(invalid(
                    format!("body.{}", b.name),
                    "duplicate name (names of bodies, elements and springs must be unique; \"ground\" is reserved)",
                ));
            }
            if !(b.mass_kg.is_finite() && b.mass_kg > 0.0) {
                return Err(invalid(
                    f("mass"),
                    format!("{} kg must be positive", b.mass_kg),
                ));
            }
            let i = &b.inertia_kg_m2;
            let flat: Vec<f64> = i.iter().flatten().copied().collect();
            let asym = (0..3)
                .flat_map(|r| (0..3).map(move |c| (r, c)))
                .map(|(r, c)| (i[r][c] - i[c][r]).abs())
                .fold(0.0, f64::max);
            let scale = flat.iter().map(|v| v.abs()).fold(0.0, f64::max);
            if !flat.iter().all(|v| v.is_finite()) || asym > 1e-12 * scale {
                return Err(invalid(f("inertia"), "must be a finite symmetric tensor"));
            }
            if crate::linalg::cholesky(3, &flat).is_none() {
                return Err(invalid(
                    f("inertia"),
                    format!("{i:?} kg m^2 is not positive definite"),
                ));
            }
            if !b.position_m.iter().all(|v| v.is_finite()) {
                return Err(invalid(f("position"), "must be finite"));
            }
        }
        let nb = bodies.len();
        if nb == 0 {
            return Err(invalid("body", "the model has no bodies"));
        }
        let check_att = |a: &Attachment, field: String| -> Result<(), AssemblyError> {
            if let Anchor::Body(i) = a.anchor {
                if i >= nb {
                    return Err(invalid(field, format!("body index {i} out of range")));
                }
            }
            if !a.offset_m.iter().all(|v| v.is_finite()) {
                return Err(invalid(field, "offset must be finite"));
            }
            Ok(())
        };
        let position = |a: &Attachment| -> [f64; 3] {
            let o = match a.anchor {
                Anchor::Ground => [0.0; 3],
                Anchor::Body(i) => bodies[i].position_m,
            };
            [
                o[0] + a.offset_m[0],
                o[1] + a.offset_m[1],
                o[2] + a.offset_m[2],
            ]
        };
        let end_name = |a: &Anchor| match a {
            Anchor::Ground => "ground".to_string(),
            Anchor::Body(i) => format!("body.{}", bodies[*i].name),
        };
        let mut frames = Vec::new();
        let mut axes = Vec::new();
        let mut members = members;
        for m in &mut members {
            if !names.insert(m.name.clone()) {
                return Err(invalid(format!("element.{}", m.name), "duplicate name"));
            }
            check_att(&m.top, format!("element.{}.top", m.name))?;
            check_att(&m.bottom, format!("element.{}.bottom", m.name))?;
            if m.top.anchor == m.bottom.anchor {
                return Err(invalid(
                    format!("element.{}", m.name),
                    "both ends are on the same body",
                ));
            }
            let (pt, pb) = (position(&m.top), position(&m.bottom));
            let v = [pt[0] - pb[0], pt[1] - pb[1], pt[2] - pb[2]];
            let dist = dot(v, v).sqrt();
            let len = m.element.length();
            if (dist - len).abs() > 1e-6 * len + 1e-9 {
                return Err(invalid(
                    format!("element.{}", m.name),
                    format!(
                        "the attachment points are {dist:.6} m apart (top at {pt:?} m on {}, bottom at {pb:?} m on {}: the bodies' positions plus the ends' offsets) but the sections add up to {len:.6} m",
                        end_name(&m.top.anchor),
                        end_name(&m.bottom.anchor)
                    ),
                ));
            }
            let e = [v[0] / dist, v[1] / dist, v[2] / dist];
            if e[2] <= 1e-9 {
                return Err(invalid(
                    format!("element.{}.top", m.name),
                    "the top end must be above the bottom end",
                ));
            }
            axes.push(e);
            frames.push(member_frame(e));
            // members that need the global axes (a blade's tip direction)
            m.element
                .set_frame(frames.last().and_then(|f| f.as_ref()).unwrap_or(&IDENTITY));
        }
        for s in &springs {
            if !names.insert(s.name.clone()) {
                return Err(invalid(format!("spring.{}", s.name), "duplicate name"));
            }
            check_att(&s.from, format!("spring.{}.from", s.name))?;
            check_att(&s.to, format!("spring.{}.to", s.name))?;
            let k = &s.stiffness;
            for i in 0..6 {
                for j in 0..6 {
                    if !k[i][j].is_finite()
                        || (k[i][j] - k[j][i]).abs() > 1e-9 * k[i][j].abs().max(k[j][i].abs())
                    {
                        return Err(invalid(
                            format!("spring.{}.stiffness", s.name),
                            "must be a finite symmetric 6 x 6 matrix",
                        ));
                    }
                }
            }
            s.loss
                .validate()
                .map_err(|r| invalid(format!("spring.{}.loss", s.name), r))?;
        }
        if let Some(r) = &readout {
            if r.body >= nb {
                return Err(invalid("readout.body", "unknown body"));
            }
            let n = dot(r.beam, r.beam).sqrt();
            if !(n.is_finite() && n > 0.0) {
                return Err(invalid("readout.beam", "must be a non-zero direction"));
            }
        }
        let readout = readout.map(|r| {
            let n = dot(r.beam, r.beam).sqrt();
            Readout {
                beam: [r.beam[0] / n, r.beam[1] / n, r.beam[2] / n],
                ..r
            }
        });
        let mut a = Assembly {
            name,
            temperature_k,
            gravity_m_s2,
            bodies,
            members,
            springs,
            readout,
            frames,
            axes,
            equilibrium: Equilibrium {
                members: vec![],
                springs: vec![],
                sag: vec![],
                positions_m: vec![],
                newton_iterations: 0,
                residual: 0.0,
                warnings: vec![],
            },
            tensions: vec![],
            k_geo: vec![],
            thermoelastic,
            linearise,
            cache: Default::default(),
        };
        a.solve_equilibrium()?;
        a.apply_thermoelastic();
        a.check_stability()?;
        Ok(a)
    }

    /// With [`Thermoelastic::Stress`], give every member its equilibrium
    /// tension for the thermoelastic strength (the members cache their loss
    /// laws at it, so the per-frequency cost does not change); members are
    /// built linear.
    fn apply_thermoelastic(&mut self) {
        if self.thermoelastic == Thermoelastic::Stress {
            for (m, t) in self.members.iter_mut().zip(&self.tensions) {
                m.element.set_thermoelastic_stress(Some(*t));
            }
        }
    }

    /// Model name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Temperature, K.
    pub fn temperature_k(&self) -> f64 {
        self.temperature_k
    }

    /// Acceleration of gravity, m/s^2.
    pub fn gravity_m_s2(&self) -> f64 {
        self.gravity_m_s2
    }

    /// The bodies, in model order.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The members (wires, fibres, ribbons, exact elements), in model order,
    /// each with its typed description.
    pub fn members(&self) -> &[Member] {
        &self.members
    }

    /// The springs, in model order.
    pub fn springs(&self) -> &[Spring] {
        &self.springs
    }

    /// The model's readout (where noise and transfer functions are read),
    /// if it has one. Studies of other spots take a [`Readout`] as an
    /// argument ([`Assembly::thermal_noise_total_for`]).
    pub fn readout(&self) -> Option<&Readout> {
        self.readout.as_ref()
    }

    /// The members' thermoelastic strength.
    pub fn thermoelastic(&self) -> Thermoelastic {
        self.thermoelastic
    }

    /// Where the dynamics is linearised.
    pub fn linearise(&self) -> Linearise {
        self.linearise
    }

    /// The static equilibrium (tensions, stresses, warnings).
    pub fn equilibrium(&self) -> &Equilibrium {
        &self.equilibrium
    }

    /// Member tensions at equilibrium, N, in member order.
    pub fn tensions(&self) -> &[f64] {
        &self.tensions
    }

    /// Number of body coordinates (6 per body).
    pub fn n_dof(&self) -> usize {
        6 * self.bodies.len()
    }

    /// Names of the body coordinates, `body.L` ... `body.Y`.
    pub fn dof_names(&self) -> Vec<String> {
        self.bodies
            .iter()
            .flat_map(|b| DOF_NAMES.iter().map(move |d| format!("{}.{d}", b.name)))
            .collect()
    }

    /// Index of a body by name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    fn block(&self, a: Anchor) -> usize {
        match a {
            Anchor::Ground => self.bodies.len(),
            Anchor::Body(i) => i,
        }
    }

    /// A member's end stiffness in global axes.
    fn member_global(
        &self,
        e: usize,
        omega: f64,
        tension: f64,
        loss: LossSelect,
    ) -> Result<M12, AssemblyError> {
        let d = self.members[e]
            .element
            .end_dynamic_stiffness(omega, tension, loss)?;
        Ok(match &self.frames[e] {
            None => d,
            Some(r) => wire::rotate12(&d, r),
        })
    }

    /// Spring `s`'s loss angle at `omega` with the selection (its loss
    /// counts as bulk loss of every motion).
    fn spring_loss_angle(&self, s: usize, omega: f64, loss: LossSelect) -> f64 {
        if loss.bulk && (loss.bending || loss.stretch || loss.torsion) {
            self.springs[s]
                .loss
                .angle(omega / (2.0 * std::f64::consts::PI))
        } else {
            0.0
        }
    }

    fn spring_global(&self, s: usize, omega: f64, loss: LossSelect) -> M12 {
        let sp = &self.springs[s];
        let phi = self.spring_loss_angle(s, omega, loss);
        let mut m = [[C::new(0.0, 0.0); 12]; 12];
        for i in 0..6 {
            for j in 0..6 {
                let k = C::new(sp.stiffness[i][j], sp.stiffness[i][j] * phi);
                // order (to, from) to match (top, bottom) of members
                m[i][j] = k;
                m[6 + i][6 + j] = k;
                m[i][6 + j] = -k;
                m[6 + i][j] = -k;
            }
        }
        m
    }

    /// Scatter a 12 x 12 end stiffness between two attachments into the
    /// matrix over bodies (and ground, last, unless `bodies_only`):
    /// out[a_k, a_l] += G_k^T D_kl G_l with G = [[I, A], [0, I]],
    /// A = -[r]x, written out blockwise (G is sparse).
    fn scatter(&self, d: &M12, ends: [&Attachment; 2], out: &mut CMat, bodies_only: bool) {
        let nb = self.bodies.len();
        let skew = |r: [f64; 3]| [[0.0, r[2], -r[1]], [-r[2], 0.0, r[0]], [r[1], -r[0], 0.0]];
        let a = [skew(ends[0].offset_m), skew(ends[1].offset_m)];
        let zero = [ends[0].offset_m == [0.0; 3], ends[1].offset_m == [0.0; 3]];
        let blk = [self.block(ends[0].anchor), self.block(ends[1].anchor)];
        for k in 0..2 {
            for l in 0..2 {
                if bodies_only && (blk[k] == nb || blk[l] == nb) {
                    continue;
                }
                // X = D_kl G_l
                let mut x = [[C::new(0.0, 0.0); 6]; 6];
                for i in 0..6 {
                    let row = &d[6 * k + i][6 * l..6 * l + 6];
                    x[i].copy_from_slice(row);
                    if !zero[l] {
                        for j in 0..3 {
                            let mut s = C::new(0.0, 0.0);
                            for m in 0..3 {
                                s += row[m] * a[l][m][j];
                            }
                            x[i][3 + j] += s;
                        }
                    }
                }
                // Y = G_k^T X: rows 3..6 gain A_k^T X[0..3]
                if !zero[k] {
                    for i in 0..3 {
                        for j in 0..6 {
                            let mut s = C::new(0.0, 0.0);
                            for m in 0..3 {
                                s += x[m][j] * a[k][m][i];
                            }
                            x[3 + i][j] += s;
                        }
                    }
                }
                let (r0, c0) = (6 * blk[k], 6 * blk[l]);
                for i in 0..6 {
                    for j in 0..6 {
                        out.add(r0 + i, c0 + j, x[i][j]);
                    }
                }
            }
        }
    }

    /// Motion (6) of an attachment point for body coordinates `q` (ground fixed).
    pub(crate) fn end_motion(&self, a: &Attachment, q: &[C]) -> [C; 6] {
        match a.anchor {
            Anchor::Ground => [C::new(0.0, 0.0); 6],
            Anchor::Body(b) => {
                let g = rigid_map(a.offset_m);
                let mut u = [C::new(0.0, 0.0); 6];
                for (i, ui) in u.iter_mut().enumerate() {
                    for j in 0..6 {
                        if g[i][j] != 0.0 {
                            *ui += q[6 * b + j] * g[i][j];
                        }
                    }
                }
                u
            }
        }
    }

    /// The earlier member whose end stiffness member `e` can reuse: its
    /// [`Member::same_as`] twin when their tensions agree to 1e-12 (the
    /// matrices are then identical to rounding).
    pub(crate) fn twin(&self, e: usize) -> Option<usize> {
        let t = &self.tensions;
        let m = &self.members;
        m[e].same_as.filter(|&i| {
            i < e
                && (t[i] - t[e]).abs() <= 1e-12 * t[i].abs()
                && (m[i].element.length() - m[e].element.length()).abs()
                    <= 1e-12 * m[i].element.length()
                // a blade tipped off the axes differs between frames
                && m[e].element.frame_independent()
                && m[i].element.frame_independent()
        })
    }

    /// The earliest member whose element is identical to member `e`'s at the
    /// same tension (following [`Assembly::twin`]), or `e`.
    pub(crate) fn canonical_member(&self, mut e: usize) -> usize {
        while let Some(i) = self.twin(e) {
            e = i;
        }
        e
    }

    /// The member and spring end stiffnesses in global axes at `omega`.
    ///
    /// A member marked [`Member::same_as`] an earlier one reuses that
    /// member's element-frame end stiffness when the tensions agree to
    /// 1e-12 (the matrices are then identical to rounding); only the
    /// rotation to global axes is redone.
    fn parts_global(&self, omega: f64, loss: LossSelect) -> Result<Parts, AssemblyError> {
        self.parts_global_masked(omega, loss, None)
    }

    /// [`Assembly::parts_global`] with each member evaluating only the
    /// motions in `motions[e]` (a [`symmetry::Subspace`]'s).
    fn parts_global_masked(
        &self,
        omega: f64,
        loss: LossSelect,
        motions: Option<&[[bool; 4]]>,
    ) -> Result<Parts, AssemblyError> {
        Ok(self.parts_global_inner(omega, loss, motions)?.0)
    }

    /// [`Assembly::parts_global_masked`], and each member's index of its
    /// member-frame matrix in the parts' storage.
    fn parts_global_inner(
        &self,
        omega: f64,
        loss: LossSelect,
        motions: Option<&[[bool; 4]]>,
    ) -> Result<(Parts, Vec<usize>), AssemblyError> {
        let tensions = &self.tensions;
        let ne = self.members.len();
        // each distinct matrix is stored once: `which[p]` indexes part p's
        // (a shared vertical member's is its twin's, not a copy)
        let mut mats: Vec<M12> = Vec::with_capacity(ne + self.springs.len());
        let mut local: Vec<usize> = Vec::with_capacity(ne);
        let mut which: Vec<usize> = Vec::with_capacity(ne + self.springs.len());
        for e in 0..ne {
            let k = match self.twin(e) {
                Some(i) => local[i],
                None => {
                    let el = &self.members[e].element;
                    mats.push(match motions {
                        None => el.end_dynamic_stiffness(omega, tensions[e], loss)?,
                        Some(m) => {
                            el.end_dynamic_stiffness_masked(omega, tensions[e], loss, m[e])?
                        }
                    });
                    mats.len() - 1
                }
            };
            local.push(k);
            match &self.frames[e] {
                None => which.push(k),
                Some(r) => {
                    mats.push(wire::rotate12(&mats[k], r));
                    which.push(mats.len() - 1);
                }
            }
        }
        for s in 0..self.springs.len() {
            mats.push(self.spring_global(s, omega, loss));
            which.push(mats.len() - 1);
        }
        Ok((Parts { mats, which }, local))
    }

    /// Whether every member's motions decouple
    /// ([`EndStiffness::motions_decouple`]), so that
    /// [`Assembly::parts_global_by_motion`] is exact.
    pub(crate) fn motions_decouple(&self) -> bool {
        self.members.iter().all(|m| m.element.motions_decouple())
    }

    /// The thermal noise PSD of the members by motion, `[bending, stretch,
    /// torsion]`, for the displacement `x` on the subspace's coordinates,
    /// from the parts with every loss (`parts`, with `local[e]` the index of
    /// member `e`'s member-frame matrix, [`Assembly::parts_global_local`]):
    /// each member's dissipation restricted to one motion's rows and
    /// columns in its own frame. When every member's motions decouple
    /// ([`Assembly::motions_decouple`]) that block's imaginary part is
    /// exactly the one of an evaluation with that motion's loss alone: the
    /// breakdown by motion from one member evaluation instead of four.
    pub(crate) fn psd_by_motion(
        &self,
        parts: &Parts,
        local: &[usize],
        sub: &symmetry::Subspace,
        omega: f64,
        x: &[C],
    ) -> [f64; 3] {
        const KEEP: [[bool; 12]; 3] = {
            let mut k = [[false; 12]; 3];
            let mut i = 0;
            while i < 12 {
                let d = i % 6;
                k[0][i] = d == 0 || d == 1 || d == 3 || d == 4;
                k[1][i] = d == 2;
                k[2][i] = d == 5;
                i += 1;
            }
            k
        };
        let mut out = [0.0; 3];
        for (e, &l) in local.iter().enumerate() {
            let eg = sub.end_motion(e, x);
            // to the member's frame: e_local = blockdiag(R^T) e_global
            let el: [C; 12] = match &self.frames[e] {
                None => eg,
                Some(r) => std::array::from_fn(|i| {
                    let (b, c) = (i / 3, i % 3);
                    (0..3).map(|k| eg[3 * b + k] * r[k][c]).sum()
                }),
            };
            let d = &parts.mats[l];
            let scale = 4.0 * K_B * self.part_temperature(e) / omega;
            for (o, keep) in out.iter_mut().zip(&KEEP) {
                let mut s = C::new(0.0, 0.0);
                for i in (0..12).filter(|&i| keep[i]) {
                    let mut acc = C::new(0.0, 0.0);
                    for j in (0..12).filter(|&j| keep[j]) {
                        acc += el[j] * d[i][j].im;
                    }
                    s += el[i].conj() * acc;
                }
                *o += scale * s.re;
            }
        }
        out
    }

    /// [`Assembly::parts_global_masked`] with every loss, and for each
    /// member the index in the parts' storage of its member-frame matrix.
    pub(crate) fn parts_global_local(
        &self,
        omega: f64,
        motions: Option<&[[bool; 4]]>,
    ) -> Result<(Parts, Vec<usize>), AssemblyError> {
        self.parts_global_inner(omega, LossSelect::ALL, motions)
    }

    fn part_ends(&self, p: usize) -> [&Attachment; 2] {
        let ne = self.members.len();
        if p < ne {
            [&self.members[p].top, &self.members[p].bottom]
        } else {
            [&self.springs[p - ne].to, &self.springs[p - ne].from]
        }
    }

    fn assemble(&self, parts: &Parts, omega: f64, bodies_only: bool) -> CMat {
        let nb = self.bodies.len();
        let mut d = CMat::zeros(6 * (nb + usize::from(!bodies_only)));
        for (p, m) in parts.iter().enumerate() {
            self.scatter(m, self.part_ends(p), &mut d, bodies_only);
        }
        let w2 = omega * omega;
        for (b, body) in self.bodies.iter().enumerate() {
            let o = 6 * b;
            for i in 0..3 {
                d.add(o + i, o + i, C::new(-w2 * body.mass_kg, 0.0));
                for j in 0..3 {
                    let kg = self.k_geo.get(b).map(|k| k[i][j]).unwrap_or(0.0);
                    d.add(
                        o + 3 + i,
                        o + 3 + j,
                        C::new(kg - w2 * body.inertia_kg_m2[i][j], 0.0),
                    );
                }
            }
        }
        d
    }

    /// The full dynamic stiffness at `omega` (rad/s) over bodies and ground
    /// (ground block last), with the selected losses.
    pub fn dynamic_stiffness_full(
        &self,
        omega: f64,
        loss: LossSelect,
    ) -> Result<CMat, AssemblyError> {
        let parts = self.parts_global(omega, loss)?;
        Ok(self.assemble(&parts, omega, false))
    }

    /// The dynamic stiffness D(w) on body coordinates, with the selected
    /// losses (`LossSelect::NONE`: real, loss-free).
    pub fn dynamic_stiffness(&self, omega: f64, loss: LossSelect) -> Result<CMat, AssemblyError> {
        // the body block of the full matrix, assembled without the ground
        let parts = self.parts_global(omega, loss)?;
        Ok(self.assemble(&parts, omega, true))
    }

    /// The mass matrix on body coordinates, row-major.
    pub fn mass_matrix(&self) -> Vec<f64> {
        let n = self.n_dof();
        let mut m = vec![0.0; n * n];
        for (b, body) in self.bodies.iter().enumerate() {
            let o = 6 * b;
            for i in 0..3 {
                m[(o + i) * n + o + i] = body.mass_kg;
                for j in 0..3 {
                    m[(o + 3 + i) * n + o + 3 + j] = body.inertia_kg_m2[i][j];
                }
            }
        }
        m
    }

    /// The readout vector n on body coordinates (x_readout = n . q).
    pub fn readout_vector(&self) -> Result<Vec<f64>, AssemblyError> {
        let r = self.readout.as_ref().ok_or(AssemblyError::NoReadout)?;
        let mut n = vec![0.0; self.n_dof()];
        let v = point_vector(r.spot_m, r.beam);
        n[6 * r.body..6 * r.body + 6].copy_from_slice(&v);
        Ok(n)
    }

    fn solve_equilibrium(&mut self) -> Result<(), AssemblyError> {
        let nb = self.bodies.len();
        let n = 6 * nb;
        let g = self.gravity_m_s2;
        let total_weight: f64 = self.bodies.iter().map(|b| b.mass_kg * g).sum::<f64>()
            + self
                .members
                .iter()
                .map(|m| m.element.mass() * g)
                .sum::<f64>();
        let guess = if self.members.is_empty() {
            0.0
        } else {
            total_weight / self.members.len() as f64
        };
        let mut tensions = vec![guess; self.members.len()];
        // load vector: gravity and spring preloads
        let mut f = vec![C::new(0.0, 0.0); n];
        for (b, body) in self.bodies.iter().enumerate() {
            f[6 * b + 2] -= body.mass_kg * g;
        }
        // A member with mass (an exact element) hangs half its weight on
        // each end; the elastic axial force found below is then its mean
        // tension. Massless wires add nothing.
        for m in &self.members {
            let w = m.element.mass() * g;
            if w > 0.0 {
                for att in [&m.top, &m.bottom] {
                    if let Anchor::Body(b) = att.anchor {
                        let fr = [0.0, 0.0, -0.5 * w];
                        let mo = cross(att.offset_m, fr);
                        f[6 * b + 2] += fr[2];
                        for i in 0..3 {
                            f[6 * b + 3 + i] += mo[i];
                        }
                    }
                }
            }
        }
        for s in &self.springs {
            for (att, sign) in [(&s.to, 1.0), (&s.from, -1.0)] {
                if let Anchor::Body(b) = att.anchor {
                    let fr = [s.preload[0], s.preload[1], s.preload[2]];
                    let m = cross(att.offset_m, fr);
                    for i in 0..3 {
                        f[6 * b + i] += sign * fr[i];
                        f[6 * b + 3 + i] += sign * (m[i] + s.preload[3 + i]);
                    }
                }
            }
        }
        // The linear load-sharing solve about the model geometry: the start
        // of the Newton iteration, whose factored stiffness is the
        // iteration matrix.
        let mut q = vec![C::new(0.0, 0.0); n];
        let mut lu = None;
        // Fixed point on the tensions: they change only the string stiffness,
        // which does not carry the vertical load, so this converges at once.
        for _ in 0..3 {
            self.k_geo.clear();
            let mut parts = Vec::new();
            for (e, t) in tensions.iter().enumerate() {
                parts.push(self.member_global(e, 0.0, t.max(0.0), LossSelect::NONE)?);
            }
            for s in 0..self.springs.len() {
                parts.push(self.spring_global(s, 0.0, LossSelect::NONE));
            }
            let parts = Parts::from(parts);
            let d = self.assemble(&parts, 0.0, true);
            let l = Lu::new(d).map_err(|s| AssemblyError::Unstable {
                dof: self.dof_names()[s.step.min(n - 1)].clone(),
                eigenvalue: 0.0,
            })?;
            q = l.solve(&f);
            for (e, t) in tensions.iter_mut().enumerate() {
                let m = &self.members[e];
                let ut = self.end_motion(&m.top, &q);
                let ub = self.end_motion(&m.bottom, &q);
                let mut u = [C::new(0.0, 0.0); 12];
                u[..6].copy_from_slice(&ut);
                u[6..].copy_from_slice(&ub);
                // force on the top end along the axis = tension
                let ax = self.axes[e];
                let mut ft = [0.0; 3];
                for (i, fi) in ft.iter_mut().enumerate() {
                    for (j, uj) in u.iter().enumerate() {
                        *fi += (parts[e][i][j] * uj).re;
                    }
                }
                *t = dot(ft, ax);
            }
            lu = Some(l);
        }
        // The exact statics (issue 12 item 2), from the linear sag.
        let start: Vec<[f64; 6]> = (0..nb)
            .map(|b| std::array::from_fn(|i| q[6 * b + i].re))
            .collect();
        let Some(lu) = &lu else {
            unreachable!("the fixed point runs at least once")
        };
        let mut solution = statics::Statics::new(self, &tensions)?.solve(start, lu)?;
        if self.linearise == Linearise::Equilibrium {
            // the clamps' bending stiffness depends on the tension: solve
            // again at the tensions found until they stay (fixed point; the
            // bending moves a tension by ~1e-6, so one pass settles it)
            for _ in 0..4 {
                let t0 = solution.forces.tensions.clone();
                let poses = solution.poses.clone();
                solution = statics::Statics::new(self, &t0)?.solve(poses, lu)?;
                let change = t0
                    .iter()
                    .zip(&solution.forces.tensions)
                    .map(|(a, b)| (b - a).abs() / a.abs().max(f64::MIN_POSITIVE))
                    .fold(0.0, f64::max);
                if change <= 1e-13 {
                    break;
                }
            }
        }
        let tensions = solution.forces.tensions.clone();
        let mut loads = Vec::new();
        let mut warnings = Vec::new();
        for (e, m) in self.members.iter().enumerate() {
            let t = tensions[e];
            if t < 0.0 {
                return Err(AssemblyError::Compression {
                    element: m.name.clone(),
                    tension_n: t,
                });
            }
            let mut sections = Vec::new();
            for (i, r) in m.ratings.iter().enumerate() {
                let stress = t / r.area_m2;
                let above = stress > r.working_stress_pa;
                if above {
                    warnings.push(format!(
                        "element {} section {}: stress {:.1} MPa exceeds the working stress of {} ({:.1} MPa); safety factor {:.2}",
                        m.name,
                        i + 1,
                        stress / 1e6,
                        r.material,
                        r.working_stress_pa / 1e6,
                        r.breaking_strength_pa / stress
                    ));
                }
                sections.push(SectionStress {
                    material: r.material.clone(),
                    stress_pa: stress,
                    safety_factor: r.breaking_strength_pa / stress,
                    above_working_stress: above,
                });
            }
            loads.push(MemberLoad {
                name: m.name.clone(),
                tension_n: t,
                sections,
                length_m: solution.forces.lengths[e],
                direction: solution.forces.chords[e],
                blade_deflection_m: m.element.top_spring().map(|tip| {
                    if self.linearise == Linearise::Equilibrium {
                        // preloaded: the deflection its load needs, taken
                        // by the preload (the tip stays at the model point)
                        let r = match m.top.anchor {
                            Anchor::Body(b) => {
                                let p = &solution.poses[b];
                                statics::rotation([p[3], p[4], p[5]])
                            }
                            Anchor::Ground => IDENTITY,
                        };
                        let d: [f64; 3] = std::array::from_fn(|i| dot(r[i], tip.direction));
                        let n = solution.forces.chords[e];
                        let hw = 0.5 * m.element.mass() * self.gravity_m_s2;
                        statics::tip_deflection(&tip, d, [-t * n[0], -t * n[1], -t * n[2] - hw])
                    } else {
                        solution.tips[e]
                    }
                }),
            });
        }
        let spring_forces = solution.forces.spring_forces.clone();
        let spring_loads = self
            .springs
            .iter()
            .zip(&spring_forces)
            .map(|(s, force)| SpringLoad {
                name: s.name.clone(),
                force: *force,
            })
            .collect();
        let sag = solution.poses.clone();
        let positions_m = self
            .bodies
            .iter()
            .zip(&sag)
            .map(|(b, p)| std::array::from_fn(|i| b.position_m[i] + p[i]))
            .collect();
        for (bi, (b, p)) in self.bodies.iter().zip(&sag).enumerate() {
            let turn = (p[3] * p[3] + p[4] * p[4] + p[5] * p[5]).sqrt();
            if turn > TURN_LIMIT_RAD {
                let held = self.held_by(bi);
                return Err(invalid(
                    format!("body.{}", b.name),
                    format!(
                        "the static equilibrium turns the body by {turn:.4e} rad (rotation vector [{:.3e}, {:.3e}, {:.3e}] rad about x, y, z) from the model geometry, more than the {TURN_LIMIT_RAD} rad within which the dynamics, linearised at the model geometry, holds; give the geometry of the hanging pose (attachment points of {} placed so that the body hangs level)",
                        p[3],
                        p[4],
                        p[5],
                        held
                    ),
                ));
            }
            if turn > TURN_WARNING_RAD {
                warnings.push(format!(
                    "body {}: the static equilibrium turns it by {turn:.3e} rad from the model geometry, where the dynamics is linearised; place the attachment points so that it hangs level",
                    b.name
                ));
            }
        }
        if self.linearise == Linearise::Equilibrium {
            self.move_to_equilibrium(&solution)?;
        }
        // geometric stiffness of the static forces at offsets
        let mut kg = vec![[[0.0; 3]; 3]; nb];
        let mut add = |att: &Attachment, force: [f64; 3]| {
            if let Anchor::Body(b) = att.anchor {
                let r = att.offset_m;
                let fr = dot(force, r);
                for i in 0..3 {
                    kg[b][i][i] += fr;
                    for j in 0..3 {
                        kg[b][i][j] -= 0.5 * (force[i] * r[j] + r[i] * force[j]);
                    }
                }
            }
        };
        for (e, m) in self.members.iter().enumerate() {
            let ax = self.axes[e];
            let t = tensions[e];
            add(&m.bottom, [t * ax[0], t * ax[1], t * ax[2]]);
            add(&m.top, [-t * ax[0], -t * ax[1], -t * ax[2]]);
        }
        for (s, fs) in self.springs.iter().zip(&spring_forces) {
            add(&s.to, [fs[0], fs[1], fs[2]]);
            add(&s.from, [-fs[0], -fs[1], -fs[2]]);
        }
        self.k_geo = kg;
        self.tensions = tensions;
        self.equilibrium = Equilibrium {
            members: loads,
            springs: spring_loads,
            sag,
            positions_m,
            newton_iterations: solution.iterations,
            residual: solution.residual,
            warnings,
        };
        Ok(())
    }

    /// Move the model to the static equilibrium `solution` for
    /// [`Linearise::Equilibrium`]: bodies to their poses (positions, inertia
    /// tensors and attachment offsets turned), each member's top end to its
    /// blade tip, members along their chords and stretched to their lengths.
    fn move_to_equilibrium(
        &mut self,
        solution: &statics::StaticSolution,
    ) -> Result<(), AssemblyError> {
        let turns: Vec<[[f64; 3]; 3]> = solution
            .poses
            .iter()
            .map(|p| statics::rotation([p[3], p[4], p[5]]))
            .collect();
        let turn =
            |r: &[[f64; 3]; 3], v: [f64; 3]| -> [f64; 3] { std::array::from_fn(|i| dot(r[i], v)) };
        let turn_att = |a: &mut Attachment| {
            if let Anchor::Body(b) = a.anchor {
                a.offset_m = turn(&turns[b], a.offset_m);
            }
        };
        for (e, m) in self.members.iter_mut().enumerate() {
            turn_att(&mut m.top);
            turn_att(&mut m.bottom);
            // the top end hangs from the blade tip
            let tip = solution.tips[e];
            for (o, t) in m.top.offset_m.iter_mut().zip(tip) {
                *o += t;
            }
            let l0 = m.element.length();
            let stretch = solution.forces.lengths[e] / l0;
            let top_turn = match m.top.anchor {
                Anchor::Body(b) => turns[b],
                Anchor::Ground => IDENTITY,
            };
            if !m.element.set_pose(stretch, &top_turn) {
                return Err(invalid(
                    format!("element.{}", m.name),
                    "this member cannot be linearised about the equilibrium (model.linearise = \"equilibrium\"); use \"model\"",
                ));
            }
            let chord = solution.forces.chords[e];
            self.axes[e] = chord;
            self.frames[e] = member_frame(chord);
            m.element
                .set_frame(self.frames[e].as_ref().unwrap_or(&IDENTITY));
        }
        for s in &mut self.springs {
            turn_att(&mut s.from);
            turn_att(&mut s.to);
        }
        if let Some(r) = &mut self.readout {
            r.spot_m = turn(&turns[r.body], r.spot_m);
        }
        for ((b, p), r) in self.bodies.iter_mut().zip(&solution.poses).zip(&turns) {
            for i in 0..3 {
                b.position_m[i] += p[i];
            }
            // I' = R I R^T
            let i0 = b.inertia_kg_m2;
            b.inertia_kg_m2 = std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    (0..3)
                        .map(|k| (0..3).map(|l| r[i][k] * i0[k][l] * r[j][l]).sum::<f64>())
                        .sum()
                })
            });
        }
        Ok(())
    }

    /// The elements and springs attached to body `b`, as field paths
    /// (`element.NAME, spring.NAME`), for messages.
    pub(crate) fn held_by(&self, b: usize) -> String {
        let held: Vec<String> = self
            .members
            .iter()
            .filter(|m| [m.top.anchor, m.bottom.anchor].contains(&Anchor::Body(b)))
            .map(|m| format!("element.{}", m.name))
            .chain(
                self.springs
                    .iter()
                    .filter(|s| [s.to.anchor, s.from.anchor].contains(&Anchor::Body(b)))
                    .map(|s| format!("spring.{}", s.name)),
            )
            .collect();
        if held.is_empty() {
            "its members".to_string()
        } else {
            held.join(", ")
        }
    }

    fn check_stability(&self) -> Result<(), AssemblyError> {
        let lumped = self.lumped()?;
        let n = lumped.n;
        let (vals, vecs) = crate::linalg::generalized_sym_eigen(n, &lumped.k, &lumped.m)
            .ok_or_else(|| invalid("body", "the mass matrix is not positive definite"))?;
        let scale = vals.iter().map(|v| v.abs()).fold(0.0, f64::max);
        if vals[0] <= 1e-12 * scale {
            let col: Vec<f64> = (0..n).map(|i| vecs[i * n]).collect();
            let dof = lumped.dominant_dof(&col);
            return Err(AssemblyError::Unstable {
                dof: lumped.dof_names[dof].clone(),
                eigenvalue: vals[0],
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod coincidence_tests;
#[cfg(test)]
mod exact_tests;
#[cfg(test)]
mod tests;
