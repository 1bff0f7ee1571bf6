//! Natural modes of element problems with a guaranteed count
//! (Wittrick & Williams 1971), their mass-normalised shapes, energies,
//! dilution factors and losses (thesis secs. 3.2, 3.4).
//!
//! One vocabulary for every mode of gwsus: [`ModeMotion`], [`Axis`],
//! [`Direction`] and [`Dof`] describe the element modes ([`Mode`]) and the
//! assembly modes ([`assembly::Mode`]) alike. The searches are here too:
//! the element problems' ([`ElementProblem::modes`] and below) and the
//! assembly's (`modes/assembly_search.rs`: [`crate::assembly::Assembly::modes`],
//! Wittrick-Williams on the assembly's D(w), and the lumped model's
//! eigenmodes [`crate::assembly::lumped::LumpedModel::modes`]); the
//! assembly module builds D(w) and the lumped K, M.
//!
//! ## Why no mode can be missed
//! For each decoupled group of motions (bending in x, bending in y, or
//! coupled bending for turned sections; axial; torsion), the number of
//! natural frequencies strictly below w is J(w) = J0(w) + s(D(w)), where
//! D(w) is the exact, loss-free dynamic stiffness of the chain of members
//! with the end conditions (its interface nodes kept as unknowns), s the
//! number of its negative eigenvalues (from the block LDL^T sweep, Sylvester's
//! law of inertia) and J0 the sum over members of their clamped-clamped
//! natural frequencies below w (Wittrick & Williams 1971). For bending
//! (E I > 0, T >= 0) J0 is exact in closed form
//! ([`crate::element::beam::beam_clamped_count`], derivation there: one
//! clamped-clamped mode in each interval m pi < k_t L < (m+1) pi, decided by
//! the sign of a bounded expression in k_t L and k_e L), so the frequency
//! search uses unsplit sections ([`ElementProblem::count_pieces`]); rods and
//! shafts have J0 = floor(k L / pi) exactly. Bisection on J isolates every
//! natural frequency, including clustered and repeated ones. Each isolated
//! frequency is refined by Brent's method on det D(w) times the members'
//! scaled clamped-clamped characteristic functions
//! ([`crate::element::beam::beam_clamped_char`]): the product is analytic
//! through the poles of D (Wittrick & Williams), so it changes sign exactly
//! once inside an interval where J rises by one.
//!
//! Shapes and energies (and sections outside the closed form: compression)
//! still use identical pieces short enough that each piece's lowest
//! clamped-clamped frequency exceeds the search limit
//! ([`ElementProblem::pieces`]: Rayleigh lower bound max(pi/l sqrt(T/rho),
//! (4.73/l)^2 sqrt(EI/rho)) for beams), so that a mode's nodal vector lives
//! on interior nodes; there the pieces' J0 is zero.
#![allow(clippy::needless_range_loop)]

pub mod assembly;
mod assembly_search;

use crate::dynamics::LossSelect;
use crate::element::beam::{rod_integrals, shape_integrals, static_shape_integrals, BeamBasis};
use crate::element::chain::MAXB;
use crate::element::{ElementError, ElementProblem, Group};
use crate::section::{BendDir, Motion};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The kind of motion of a mode: one vocabulary for the element modes
/// ([`Mode`]) and the assembly modes ([`crate::assembly::lumped::Mode`]).
///
/// [`ModeMotion::as_str`], `Display` and the serde form are the strings of
/// the JSON and CSV outputs: `body`, `bending`, `axial`, `torsion`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum ModeMotion {
    /// a rigid-body mode of an assembly (the members' stiffness and the
    /// bodies' inertia); never a mode of an element problem
    Body,
    /// transverse bending (pendulum and violin modes)
    Bending,
    /// axial stretch (bounce modes)
    Axial,
    /// torsion about the element axis
    Torsion,
}

impl ModeMotion {
    /// Every motion, in the order above.
    pub const ALL: [ModeMotion; 4] = [
        ModeMotion::Body,
        ModeMotion::Bending,
        ModeMotion::Axial,
        ModeMotion::Torsion,
    ];

    /// The name in the outputs: `body`, `bending`, `axial` or `torsion`.
    pub const fn as_str(self) -> &'static str {
        match self {
            ModeMotion::Body => "body",
            ModeMotion::Bending => "bending",
            ModeMotion::Axial => "axial",
            ModeMotion::Torsion => "torsion",
        }
    }
}

impl std::fmt::Display for ModeMotion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.as_str())
    }
}

/// A global axis of translation.
///
/// Frame: x along the laser beam (L), y horizontal transverse (T), z
/// vertical up (V). [`Axis::as_str`], `Display` and the serde form are `x`,
/// `y`, `z`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// x, along the laser beam
    X,
    /// y, horizontal transverse
    Y,
    /// z, vertical up
    Z,
}

impl Axis {
    /// Every axis, x, y, z.
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// The name in the outputs: `x`, `y` or `z`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        }
    }
}

impl std::fmt::Display for Axis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.as_str())
    }
}

/// A direction of motion in the global frame: a translation along an axis
/// or a rotation about it (right-handed).
///
/// Frame: x along the laser beam (L), y horizontal transverse (T), z
/// vertical up (V); rx roll about x (R), ry pitch about y (P), rz yaw about
/// z (Y). [`Direction::as_str`], `Display` and the serde form are `x`, `y`,
/// `z`, `rx`, `ry`, `rz`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// translation along x, the laser beam
    X,
    /// translation along y, horizontal transverse
    Y,
    /// translation along z, vertical up
    Z,
    /// rotation about x (roll)
    Rx,
    /// rotation about y (pitch)
    Ry,
    /// rotation about z (yaw)
    Rz,
}

impl Direction {
    /// Every direction, in body-coordinate order (that of [`Dof::ALL`]).
    pub const ALL: [Direction; 6] = [
        Direction::X,
        Direction::Y,
        Direction::Z,
        Direction::Rx,
        Direction::Ry,
        Direction::Rz,
    ];

    /// The name in the outputs: `x`, `y`, `z`, `rx`, `ry` or `rz`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Direction::X => "x",
            Direction::Y => "y",
            Direction::Z => "z",
            Direction::Rx => "rx",
            Direction::Ry => "ry",
            Direction::Rz => "rz",
        }
    }

    /// The body coordinate that moves in this direction.
    pub fn dof(self) -> Dof {
        Dof::ALL[self as usize]
    }
}

impl From<Axis> for Direction {
    fn from(a: Axis) -> Direction {
        match a {
            Axis::X => Direction::X,
            Axis::Y => Direction::Y,
            Axis::Z => Direction::Z,
        }
    }
}

impl PartialEq<Axis> for Direction {
    fn eq(&self, other: &Axis) -> bool {
        *self == Direction::from(*other)
    }
}

impl std::fmt::Display for Direction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.as_str())
    }
}

/// One of the six coordinates of a body (LIGO convention), in the global
/// frame: L along x (the laser beam), T along y (horizontal transverse), V
/// along z (vertical up); R roll about x, P pitch about y, Y yaw about z.
///
/// [`Dof::as_str`], `Display` and the serde form are `L`, `T`, `V`, `R`,
/// `P`, `Y`; the order of [`Dof::ALL`] is that of the body coordinates
/// (`body.L` ... `body.Y`, [`crate::assembly::DOF_NAMES`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Dof {
    /// longitudinal: along x, the laser beam
    L,
    /// transverse: along y, horizontal
    T,
    /// vertical: along z, up
    V,
    /// roll: about x
    R,
    /// pitch: about y
    P,
    /// yaw: about z
    Y,
}

impl Dof {
    /// Every coordinate, in body-coordinate order.
    pub const ALL: [Dof; 6] = [Dof::L, Dof::T, Dof::V, Dof::R, Dof::P, Dof::Y];

    /// The coordinate of index `i` within a body (0..6; `i % 6` of an
    /// assembly coordinate index).
    pub fn from_index(i: usize) -> Dof {
        Dof::ALL[i % 6]
    }

    /// The index within a body, 0 (L) to 5 (Y).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The name in the outputs: `L`, `T`, `V`, `R`, `P` or `Y`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Dof::L => "L",
            Dof::T => "T",
            Dof::V => "V",
            Dof::R => "R",
            Dof::P => "P",
            Dof::Y => "Y",
        }
    }

    /// The direction of the coordinate: L x, T y, V z, R rx, P ry, Y rz.
    pub fn direction(self) -> Direction {
        Direction::ALL[self as usize]
    }
}

impl std::fmt::Display for Dof {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.as_str())
    }
}

impl Group {
    /// The motion of the group.
    pub fn motion(self) -> ModeMotion {
        match self {
            Group::BendX | Group::BendY | Group::Coupled => ModeMotion::Bending,
            Group::Axial => ModeMotion::Axial,
            Group::Torsion => ModeMotion::Torsion,
        }
    }
}

/// Options of a mode search.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeOptions {
    /// Upper frequency limit, Hz (modes strictly below it).
    pub f_max_hz: f64,
    /// Only these motions (`None`: all).
    pub motions: Option<Vec<ModeMotion>>,
    /// Relative tolerance of the frequencies.
    pub rel_tol: f64,
    /// Shape sample points per piece (0: no samples kept).
    pub samples_per_piece: usize,
    /// Only the bending modes along these directions (x along the beam, y
    /// transverse; `None`: both). A coupled group (sections at different
    /// angles, whose modes move in x and y together) is always searched.
    pub directions: Option<Vec<Axis>>,
}

impl Default for ModeOptions {
    fn default() -> Self {
        ModeOptions {
            f_max_hz: 5000.0,
            motions: None,
            rel_tol: 1e-10,
            samples_per_piece: 0,
            directions: None,
        }
    }
}

/// Energies of a mass-normalised mode (J per unit modal amplitude^2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ModeEnergies {
    /// sum of int rho X^2 plus end masses and inertias (1 after normalisation)
    pub kinetic_norm: f64,
    /// elastic energy: bending (thesis eqs. 3.8, 3.12), stretch or G J twist
    pub elastic: f64,
    /// tension energy (thesis eqs. 3.7, 3.13; F_T I_p/A twist for torsion)
    pub tension: f64,
    /// energy in the end springs
    pub spring: f64,
    /// fraction of the potential energy that is elastic, per section and
    /// loss motion
    pub elastic_fractions: Vec<(usize, Motion, f64)>,
}

/// A point of a mode shape.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ShapePoint {
    /// height above the bottom end, m
    pub z: f64,
    /// displacement: [ux, uy] for bending, [uz, 0] axial, [rz, 0] torsion
    /// (mass-normalised, per sqrt(kg))
    pub u: [f64; 2],
}

/// One natural mode of an element problem.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// 1-based index in frequency order over all groups
    pub index: usize,
    /// natural frequency, Hz
    pub frequency_hz: f64,
    /// group of motion
    pub group: Group,
    /// kind of motion
    pub motion: ModeMotion,
    /// plane of bending in the global frame (z for axial and torsion)
    pub direction: Axis,
    /// number of coincident modes at this frequency (1 almost always)
    pub multiplicity: usize,
    /// energies
    pub energies: ModeEnergies,
    /// dilution factor E_el / (E_el + E_tens) (thesis eq. 3.6)
    pub dilution: f64,
    /// loss angle at the mode frequency (energy-weighted material losses)
    pub loss_angle: f64,
    /// quality factor 1 / loss angle (`None` without loss)
    pub q: Option<f64>,
    /// psi_n^2 of thesis eq. 3.9 at [top, bottom] (1/kg; rad^2/(kg m^2) for
    /// torsion): the squared mass-normalised displacement in `direction`
    pub end_amplitude_sq: [f64; 2],
    /// nodal values of the mass-normalised shape (full group DOFs per node)
    pub nodal: Vec<[f64; MAXB]>,
    /// sampled shape (if asked for)
    pub shape: Vec<ShapePoint>,
}

/// The modes of an element problem below a frequency limit.
#[derive(Clone, Debug, PartialEq)]
pub struct Modes {
    /// modes sorted by frequency
    pub modes: Vec<Mode>,
    /// search limit, Hz
    pub f_max_hz: f64,
    /// pieces per section used for each group
    pub pieces: Vec<(Group, Vec<usize>)>,
}

impl Modes {
    /// The frequencies, Hz.
    pub fn frequencies(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.frequency_hz).collect()
    }
    /// Modes of one direction and motion.
    pub fn of(&self, motion: ModeMotion, direction: Axis) -> Vec<&Mode> {
        self.modes
            .iter()
            .filter(|m| m.motion == motion && m.direction == direction)
            .collect()
    }
    /// Pieces used for a group.
    pub fn pieces_of(&self, g: Group) -> Option<&[usize]> {
        self.pieces
            .iter()
            .find(|(h, _)| *h == g)
            .map(|(_, p)| p.as_slice())
    }
}

/// Kinetic norm (total and its x and y parts), elastic and tension
/// energies of a shape, and the elastic energy by (section, motion).
#[derive(Default)]
pub(crate) struct PieceEnergies {
    pub kinetic: f64,
    pub kx: f64,
    pub ky: f64,
    pub e_el: f64,
    pub e_t: f64,
    pub by: Vec<(usize, Motion, f64)>,
}

/// A quadrature sample of a shape inside a piece.
#[derive(Clone, Copy, Debug)]
pub(crate) struct QPoint {
    pub weight: f64,
    pub section: usize,
    pub z: f64,
    /// global displacement (ux, uy) or scalar in [0]
    pub disp: [f64; 2],
    /// local-plane slope (a, b) or scalar derivative in [0]
    pub slope: [f64; 2],
    /// local-plane curvature (a, b)
    pub curv: [f64; 2],
}

const GL_N: usize = 10;
// 10-point Gauss-Legendre nodes and weights on [-1, 1].
const GL_X: [f64; 5] = [
    0.148_874_338_981_631_2,
    0.433_395_394_129_247_2,
    0.679_409_568_299_024_4,
    0.865_063_366_688_984_5,
    0.973_906_528_517_171_7,
];
const GL_W: [f64; 5] = [
    0.295_524_224_714_752_9,
    0.269_266_719_309_996_3,
    0.219_086_362_515_982,
    0.149_451_349_150_580_6,
    0.066_671_344_308_688_1,
];

fn gl_points(a: f64, b: f64, out: &mut Vec<(f64, f64)>) {
    let (m, h) = ((a + b) / 2.0, (b - a) / 2.0);
    for k in 0..GL_N / 2 {
        out.push((m - h * GL_X[k], h * GL_W[k]));
        out.push((m + h * GL_X[k], h * GL_W[k]));
    }
}

/// Breakpoints of a piece of length l with evanescent wavenumber ke and
/// oscillatory kt: fine near an end (`grade0` at z = 0, `grade1` at z = l)
/// that is a section end, where e^{-ke z} boundary layers live (inside a
/// uniform section the shape is smooth across piece ends).
fn breakpoints(l: f64, ke: f64, kt: f64, grade0: bool, grade1: bool) -> Vec<f64> {
    let hmid = (l / 4.0).min(if kt > 0.0 { PI / (2.0 * kt) } else { l });
    let layer = ke * l > 8.0;
    let (h, edge) = if layer {
        (2.0 / ke, (40.0 / ke).min(l / 2.0))
    } else {
        (l, 0.0)
    };
    let mut pts = vec![0.0];
    let lo = if layer && grade0 {
        let mut z = h;
        while z < edge {
            pts.push(z);
            z += h;
        }
        edge
    } else {
        0.0
    };
    let hi = if layer && grade1 { l - edge } else { l };
    let n = ((hi - lo) / hmid).ceil().max(1.0) as usize;
    for k in 0..=n {
        pts.push(lo + (hi - lo) * k as f64 / n as f64);
    }
    if layer && grade1 {
        let mut z = hi + h;
        while z < l {
            pts.push(z);
            z += h;
        }
    }
    pts.push(l);
    pts.sort_by(f64::total_cmp);
    pts.dedup_by(|a, b| (*a - *b).abs() <= 1e-14 * l);
    pts
}

/// The bending planes of a piece in group `g` whose section has the
/// principal-axis angle (cos `c`, sin `s`), with the nodal values `bot`
/// and `top` of its ends: `(plane, end values [w(0), w'(0), w(L), w'(L)]
/// from the bottom, slot)` for the first `n` entries. Slot 0 or 1 is the
/// x or y plane of a decoupled group, the local a or b plane (a = c x +
/// s y) of a coupled one.
fn bending_planes(
    g: Group,
    c: f64,
    s: f64,
    bot: [f64; MAXB],
    top: [f64; MAXB],
) -> ([(BendDir, [f64; 4], usize); 2], usize) {
    let mut planes = [(BendDir::AcrossThickness, [0.0; 4], 0); 2];
    match g {
        Group::BendX => {
            let dir = if c != 0.0 {
                BendDir::AcrossThickness
            } else {
                BendDir::AcrossWidth
            };
            planes[0] = (dir, [bot[0], bot[1], top[0], top[1]], 0);
            (planes, 1)
        }
        Group::BendY => {
            let dir = if c == 0.0 {
                BendDir::AcrossThickness
            } else {
                BendDir::AcrossWidth
            };
            planes[0] = (dir, [bot[0], -bot[1], top[0], -top[1]], 1);
            (planes, 1)
        }
        _ => {
            let loc = |v: [f64; MAXB]| {
                (
                    c * v[0] + s * v[2],
                    c * v[1] - s * v[3],
                    -s * v[0] + c * v[2],
                    -s * v[1] - c * v[3],
                )
            };
            let (ba, bta, bb, btb) = loc(bot);
            let (ta, tta, tb, ttb) = loc(top);
            planes[0] = (BendDir::AcrossThickness, [ba, bta, ta, tta], 0);
            planes[1] = (BendDir::AcrossWidth, [bb, btb, tb, ttb], 1);
            (planes, 2)
        }
    }
}

/// Brent's method (zeroin) on a bracket with f(a) f(b) < 0.
fn brent(
    mut f: impl FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    tol: impl Fn(f64) -> f64,
) -> f64 {
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let t = tol(b);
        let m = 0.5 * (c - b);
        if m.abs() <= t || fb == 0.0 {
            return b;
        }
        if e.abs() >= t && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (t * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > t { d } else { t * m.signum() };
        fb = f(b);
    }
    b
}

/// The most modes one assembly search
/// ([`Assembly::modes`](crate::assembly::Assembly::modes)) may find: a limit
/// whose estimated count (a closed form, before any search) exceeds it is
/// refused with an error that gives the estimate. The aLIGO-like quad has
/// 15 362 modes below 1 MHz (20 s on one core), AIGO 25 386 (2 s); the quad
/// at 10 MHz (an estimated 64 000) would take many minutes.
pub const MAX_MODES: usize = 50_000;

/// The most modes one element search ([`ElementProblem::modes`],
/// [`ElementProblem::frequencies`]) may find, as [`MAX_MODES`] for an
/// assembly. An element's modes are found on a chain whose pieces grow in
/// number with the limit (so the cost grows like the square of the count):
/// the silica ribbon of fig. 4.7 has 1301 modes below 400 kHz (6 s), and
/// about 4000 below 1 MHz (a minute).
pub const MAX_ELEMENT_MODES: usize = 2_000;

impl ElementProblem {
    fn groups_for(&self, motions: &Option<Vec<ModeMotion>>) -> Vec<Group> {
        self.element
            .groups()
            .into_iter()
            .filter(|g| motions.as_ref().is_none_or(|m| m.contains(&g.motion())))
            .collect()
    }

    /// Natural angular frequencies (rad/s) of `group` strictly below
    /// `omega_max`, with multiplicities (rigid-body modes, when the ends are
    /// free of springs, are reported at zero), refined to `rel_tol`, using
    /// `pieces` per section (from [`ElementProblem::pieces`] for at least
    /// `omega_max`).
    pub fn group_frequencies(
        &self,
        group: Group,
        omega_max: f64,
        pieces: &[usize],
        rel_tol: f64,
    ) -> Result<Vec<(f64, usize)>, ElementError> {
        // modes below lo are reported as rigid-body modes at zero
        let lo = omega_max * 1e-9;
        let c_lo = self.count(group, lo, pieces)?;
        let c_hi = self.count(group, omega_max, pieces)?;
        let mut out = Vec::new();
        if c_lo.0 > 0 {
            // rigid-body modes (ends free of springs): frequency zero
            out.push((0.0, c_lo.0));
        }
        // stack of intervals (a, count a, b, count b)
        let mut stack = vec![(lo, c_lo, omega_max, c_hi)];
        let tol = rel_tol.max(4.0 * f64::EPSILON);
        while let Some((a, ca, b, cb)) = stack.pop() {
            let n = cb.0.saturating_sub(ca.0);
            if n == 0 {
                continue;
            }
            // (rods and shafts: Brent only where J0 is constant, as their
            // characteristic functions are not in `members_char`)
            if n == 1 && (ca.1 == cb.1 || group.is_bending()) {
                // one simple root; det D times the members' clamped-clamped
                // characteristic functions is analytic and changes sign once
                // on [a, b] (with J0 = 0 throughout it is det D alone)
                let val = |w: f64, inr: &crate::element::chain::Inertia| -> (f64, f64) {
                    let (sm, lm) = self.members_char(group, w, pieces);
                    let s = if inr.neg % 2 == 0 { sm } else { -sm };
                    (s, inr.log_abs_det + lm)
                };
                let (sa, ref_log) = val(a, &ca.2);
                let (sb, lb) = val(b, &cb.2);
                let mut eval = |w: f64| -> f64 {
                    match self.count(group, w, pieces) {
                        Ok((_, _, inr)) => {
                            if inr.sign == 0.0 {
                                0.0
                            } else {
                                let (s, l) = val(w, &inr);
                                s * (l - ref_log).clamp(-600.0, 600.0).exp()
                            }
                        }
                        Err(_) => f64::NAN,
                    }
                };
                let fa = sa;
                let fb = sb * (lb - ref_log).clamp(-600.0, 600.0).exp();
                let r = brent(&mut eval, a, b, fa, fb, |x| tol * x.abs());
                out.push((r, 1));
                continue;
            }
            if b - a <= 4.0 * tol * b {
                out.push((0.5 * (a + b), n));
                continue;
            }
            let m = 0.5 * (a + b);
            let cm = self.count(group, m, pieces)?;
            stack.push((m, cm, b, cb));
            stack.push((a, ca, m, cm));
        }
        out.sort_by(|x, y| x.0.total_cmp(&y.0));
        Ok(out)
    }

    /// All natural frequencies (Hz) below `f_max_hz`, over the selected
    /// motions, sorted, with their groups (no shapes: the fast path).
    pub fn frequencies(
        &self,
        f_max_hz: f64,
        motions: Option<Vec<ModeMotion>>,
    ) -> Result<Vec<(f64, Group)>, ElementError> {
        self.check_fmax(f_max_hz, &motions)?;
        let wmax = 2.0 * PI * f_max_hz;
        let mut out = Vec::new();
        for g in self.groups_for(&motions) {
            let pieces = self.count_pieces(g, wmax);
            for (w, mult) in self.group_frequencies(g, wmax, &pieces, 1e-10)? {
                for _ in 0..mult {
                    out.push((w / (2.0 * PI), g));
                }
            }
        }
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(out)
    }

    /// `f_max_hz` positive and finite, and the estimated count of the
    /// selected motions below it at most [`MAX_ELEMENT_MODES`].
    fn check_fmax(
        &self,
        f_max_hz: f64,
        motions: &Option<Vec<ModeMotion>>,
    ) -> Result<(), ElementError> {
        if !(f_max_hz.is_finite() && f_max_hz > 0.0) {
            return Err(ElementError::Invalid {
                element: self.element.name.clone(),
                field: "f_max".into(),
                value: f_max_hz,
                reason: "Hz: must be positive and finite".into(),
            });
        }
        // the element's closed-form clamped count plus the end freedoms
        // (Wittrick-Williams: J = J0 + s(D), s(D) at most 12)
        let on = |m: ModeMotion| motions.as_ref().is_none_or(|v| v.contains(&m));
        let est = self.element.motion_count_estimate(
            2.0 * PI * f_max_hz,
            self.tension,
            [
                on(ModeMotion::Bending),
                on(ModeMotion::Axial),
                on(ModeMotion::Torsion),
            ],
        ) + 12.0;
        if est > MAX_ELEMENT_MODES as f64 {
            return Err(ElementError::Invalid {
                element: self.element.name.clone(),
                field: "f_max".into(),
                value: f_max_hz,
                reason: format!(
                    "Hz: about {est:.3e} modes lie below it (the sections' closed-form \
                     clamped counts plus the end freedoms), more than the limit of \
                     {MAX_ELEMENT_MODES} modes per search; use a lower limit"
                ),
            });
        }
        Ok(())
    }

    /// All modes below `opts.f_max_hz` with shapes, energies, dilution,
    /// loss and end amplitudes, sorted by frequency. An empty list if there
    /// are none (f_max below the first mode).
    pub fn modes(&self, opts: &ModeOptions) -> Result<Modes, ElementError> {
        self.check_fmax(opts.f_max_hz, &opts.motions)?;
        let wmax = 2.0 * PI * opts.f_max_hz;
        let mut modes = Vec::new();
        let mut pieces_used = Vec::new();
        for g in self.groups_for(&opts.motions) {
            let along = |d: Axis| opts.directions.as_ref().is_none_or(|v| v.contains(&d));
            if (g == Group::BendX && !along(Axis::X)) || (g == Group::BendY && !along(Axis::Y)) {
                continue;
            }
            let cp = self.count_pieces(g, wmax);
            let pieces = self.pieces(g, wmax);
            for (w, mult) in self.group_frequencies(g, wmax, &cp, opts.rel_tol)? {
                modes.push(self.mode_at(g, w, mult, &pieces, wmax, opts.samples_per_piece)?);
            }
            pieces_used.push((g, pieces));
        }
        modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
        for (i, m) in modes.iter_mut().enumerate() {
            m.index = i + 1;
        }
        Ok(Modes {
            modes,
            f_max_hz: opts.f_max_hz,
            pieces: pieces_used,
        })
    }

    /// The mode of `group` at a known natural frequency `omega` (rad/s),
    /// with its energies, dilution and loss (no sampled shape).
    pub fn mode_at_frequency(&self, group: Group, omega: f64) -> Result<Mode, ElementError> {
        let pieces = self.pieces(group, omega * (1.0 + 1e-6));
        let mut m = self.mode_at(group, omega, 1, &pieces, omega, 0)?;
        m.index = 1;
        Ok(m)
    }

    /// Null vector of the chain at a natural frequency by inverse iteration.
    fn null_vector(
        &self,
        g: Group,
        w: f64,
        pieces: &[usize],
    ) -> Result<Vec<[f64; MAXB]>, ElementError> {
        let err = || ElementError::Numerical {
            element: self.element.name.clone(),
            reason: format!(
                "no mode shape at {} Hz (from the element's values: {})",
                w / (2.0 * PI),
                self.element.describe_inputs(self.tension)
            ),
        };
        let mut ww = if w > 0.0 { w } else { 1e-9 };
        for _ in 0..6 {
            if let Some(ch) = self.chain::<f64>(g, ww, pieces, LossSelect::NONE) {
                let n = ch.n_nodes();
                let mut x: Vec<[f64; MAXB]> = (0..n)
                    .map(|j| {
                        let mut v = [0.0; MAXB];
                        for (k, vk) in v.iter_mut().enumerate() {
                            *vk = 1.0 + 0.5 * ((j as f64) * 0.731 + (k as f64) * 1.37).sin();
                        }
                        v
                    })
                    .collect();
                let mut ok = true;
                for _ in 0..3 {
                    match ch.solve(&x) {
                        Some(y) => {
                            let mx = y.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
                            if !(mx > 0.0 && mx.is_finite()) {
                                ok = false;
                                break;
                            }
                            x = y.into_iter().map(|v| v.map(|e| e / mx)).collect();
                        }
                        None => {
                            ok = false;
                            break;
                        }
                    }
                }
                if ok {
                    return Ok(x);
                }
            }
            ww *= 1.0 + 1e-13;
        }
        Err(err())
    }

    /// Position (height above the bottom, m) of each node for `pieces`, and
    /// the (section, piece length) of each edge.
    pub(crate) fn geometry(&self, pieces: &[usize]) -> (Vec<f64>, Vec<(usize, f64)>) {
        let el = &self.element;
        let mut z = el.total_length();
        let mut nodes = vec![z];
        let mut edges = Vec::new();
        for (i, &m) in pieces.iter().enumerate() {
            let l = el.props()[i].length / m as f64;
            for k in 0..m {
                z -= l;
                if i + 1 == pieces.len() && k + 1 == m {
                    z = 0.0;
                }
                nodes.push(z);
                edges.push((i, l));
            }
        }
        (nodes, edges)
    }

    /// Quadrature samples of a nodal shape of group `g` at `w` (the grid
    /// depends on `w_grid` only, so that shapes of one search share it).
    pub(crate) fn qpoints(
        &self,
        g: Group,
        w: f64,
        w_grid: f64,
        pieces: &[usize],
        nodal: &[[f64; MAXB]],
    ) -> Vec<QPoint> {
        let el = &self.element;
        let (nodes, edges) = self.geometry(pieces);
        let mut out = Vec::new();
        let mut pts = Vec::new();
        for (e, &(i, l)) in edges.iter().enumerate() {
            let p = el.props()[i];
            let (top, bot) = (nodal[e], nodal[e + 1]);
            let zb = nodes[e + 1];
            pts.clear();
            match g {
                Group::Axial | Group::Torsion => {
                    let (s, mu) = if g == Group::Axial {
                        el.axial_params::<f64>(i, w, self.tension, LossSelect::NONE)
                    } else {
                        el.torsion_params::<f64>(i, w, self.tension, LossSelect::NONE)
                    };
                    let k = w * (mu / s).sqrt();
                    let kg = w_grid * (mu / s).sqrt();
                    let bp = breakpoints(l, 0.0, kg, false, false);
                    for win in bp.windows(2) {
                        gl_points(win[0], win[1], &mut pts);
                    }
                    let (ub, ut) = (bot[0], top[0]);
                    let sinc = |x: f64| {
                        if x.abs() < 1e-4 {
                            1.0 - x * x / 6.0
                        } else {
                            x.sin() / x
                        }
                    };
                    let skl = l * sinc(k * l);
                    let amp = (ut - ub * (k * l).cos()) / skl;
                    for &(z, wt) in &pts {
                        let u = ub * (k * z).cos() + amp * z * sinc(k * z);
                        let du = -ub * k * k * z * sinc(k * z) + amp * (k * z).cos();
                        out.push(QPoint {
                            weight: wt,
                            section: i,
                            z: zb + z,
                            disp: [u, 0.0],
                            slope: [du, 0.0],
                            curv: [0.0, 0.0],
                        });
                    }
                }
                _ => {
                    // local planes present and their end values
                    let (c, s) = (p.c, p.s);
                    let (planes, n) = bending_planes(g, c, s, bot, top);
                    let planes = &planes[..n];
                    // grid from the stiffest/most oscillatory plane at w_grid
                    let (mut ke_g, mut kt_g) = (0.0f64, 0.0f64);
                    let mut bases = Vec::new();
                    for (dir, ends, slot) in planes {
                        let ei = p.e
                            * match dir {
                                BendDir::AcrossThickness => p.i_a,
                                BendDir::AcrossWidth => p.i_b,
                            };
                        let bg = BeamBasis::<f64>::new(ei, self.tension, p.rho_l, l, w_grid);
                        ke_g = ke_g.max(bg.ke2.sqrt());
                        kt_g = kt_g.max(bg.kt2.sqrt());
                        let bw = BeamBasis::<f64>::new(ei, self.tension, p.rho_l, l, w);
                        let coef = bw.coefficients(*ends).unwrap_or([0.0; 4]);
                        bases.push((bw, coef, *slot));
                    }
                    let first = e == 0 || edges[e - 1].0 != i;
                    let last = e + 1 == edges.len() || edges[e + 1].0 != i;
                    let bp = breakpoints(l, ke_g, kt_g, last, first);
                    for win in bp.windows(2) {
                        gl_points(win[0], win[1], &mut pts);
                    }
                    for &(z, wt) in &pts {
                        let mut q = QPoint {
                            weight: wt,
                            section: i,
                            z: zb + z,
                            disp: [0.0; 2],
                            slope: [0.0; 2],
                            curv: [0.0; 2],
                        };
                        let mut loc = [0.0f64; 2];
                        for (bw, coef, slot) in &bases {
                            let f = bw.eval(z);
                            let mut d = [0.0; 3];
                            for j in 0..4 {
                                for (k, dk) in d.iter_mut().enumerate() {
                                    *dk += coef[j] * f[j][k];
                                }
                            }
                            loc[*slot] = d[0];
                            q.slope[*slot] = d[1];
                            q.curv[*slot] = d[2];
                        }
                        q.disp = match g {
                            Group::BendX => [loc[0], 0.0],
                            Group::BendY => [0.0, loc[1]],
                            _ => [c * loc[0] - s * loc[1], s * loc[0] + c * loc[1]],
                        };
                        // for decoupled groups slot 0/1 is the x/y plane;
                        // record the principal plane in the slope/curv slots
                        if g == Group::BendY {
                            q.slope = [0.0, q.slope[1]];
                            q.curv = [0.0, q.curv[1]];
                        }
                        out.push(q);
                    }
                }
            }
        }
        out
    }

    /// Principal plane of section `i` carrying slot `slot` of group `g`.
    fn slot_dir(&self, g: Group, i: usize, slot: usize) -> BendDir {
        let c = self.element.props()[i].c;
        match (g, slot) {
            (Group::BendX, _) => {
                if c != 0.0 {
                    BendDir::AcrossThickness
                } else {
                    BendDir::AcrossWidth
                }
            }
            (Group::BendY, _) => {
                if c == 0.0 {
                    BendDir::AcrossThickness
                } else {
                    BendDir::AcrossWidth
                }
            }
            (_, 0) => BendDir::AcrossThickness,
            _ => BendDir::AcrossWidth,
        }
    }

    /// Mass inner product of two nodal shapes of group `g` (thesis eq. 3.11
    /// extended with end inertias): int rho_L u_a . u_b + end terms.
    pub fn mass_inner(
        &self,
        g: Group,
        pieces: &[usize],
        w_grid: f64,
        a: (f64, &[[f64; MAXB]]),
        b: (f64, &[[f64; MAXB]]),
    ) -> f64 {
        let qa = self.qpoints(g, a.0, w_grid, pieces, a.1);
        let qb = self.qpoints(g, b.0, w_grid, pieces, b.1);
        let el = &self.element;
        let mut s = 0.0;
        for (p, q) in qa.iter().zip(&qb) {
            let pr = el.props()[p.section];
            let mu = if g == Group::Torsion {
                pr.rho * pr.i_p
            } else {
                pr.rho_l
            };
            s += p.weight * mu * (p.disp[0] * q.disp[0] + p.disp[1] * q.disp[1]);
        }
        let (na, nb) = (a.1, b.1);
        let last = na.len() - 1;
        for (e, idx) in [(&self.top, 0usize), (&self.bottom, last)] {
            for &t in g.translations() {
                s += e.mass * na[idx][t] * nb[idx][t];
            }
            for &r in g.rotations() {
                s += e.inertia * na[idx][r] * nb[idx][r];
            }
        }
        s
    }

    /// Build a full mode at a refined frequency.
    fn mode_at(
        &self,
        g: Group,
        w: f64,
        mult: usize,
        pieces: &[usize],
        w_grid: f64,
        samples: usize,
    ) -> Result<Mode, ElementError> {
        let el = &self.element;
        let mut nodal = self.null_vector(g, w, pieces)?;
        let PieceEnergies {
            mut kinetic,
            mut kx,
            mut ky,
            e_el,
            e_t,
            mut by,
        } = match self.exact_energies(g, w, pieces, &nodal) {
            Some(x) => x,
            None => self.sampled_energies(g, w, w_grid, pieces, &nodal),
        };
        let last = nodal.len() - 1;
        let mut e_s = 0.0;
        let mut end_sq = [0.0; 2];
        for (k, (e, idx)) in [(&self.top, 0usize), (&self.bottom, last)]
            .into_iter()
            .enumerate()
        {
            for &t in g.translations() {
                let u = nodal[idx][t];
                kinetic += e.mass * u * u;
                e_s += 0.5 * e.spring * u * u;
                if g == Group::Coupled {
                    if t == 0 {
                        kx += e.mass * u * u;
                    } else {
                        ky += e.mass * u * u;
                    }
                }
            }
            for &r in g.rotations() {
                let u = nodal[idx][r];
                kinetic += e.inertia * u * u;
                e_s += 0.5 * e.rotational_spring * u * u;
            }
            end_sq[k] = match g {
                Group::Coupled => nodal[idx][0].powi(2) + nodal[idx][2].powi(2),
                _ => nodal[idx][0].powi(2),
            };
        }
        // mass-normalise (thesis eqs. 3.5, 3.11): energies are quadratic
        let sc = 1.0 / kinetic;
        if !(sc.is_finite() && sc > 0.0) {
            return Err(ElementError::Numerical {
                element: el.name.clone(),
                reason: format!(
                    "mode at {} Hz has no kinetic energy (from the element's values: {})",
                    w / (2.0 * PI),
                    el.describe_inputs(self.tension)
                ),
            });
        }
        for v in nodal.iter_mut() {
            for x in v.iter_mut() {
                *x *= sc.sqrt();
            }
        }
        for x in by.iter_mut() {
            x.2 *= sc;
        }
        let (kinetic, e_el, e_t, e_s) = (kinetic * sc, e_el * sc, e_t * sc, e_s * sc);
        for x in end_sq.iter_mut() {
            *x *= sc;
        }
        let total = e_el + e_t + e_s;
        for x in by.iter_mut() {
            x.2 = if total > 0.0 { x.2 / total } else { 0.0 };
        }
        let f = w / (2.0 * PI);
        let loss_angle: f64 = by
            .iter()
            .map(|&(i, m, frac)| frac * el.section_loss(i, m, f, self.tension, LossSelect::ALL))
            .sum();
        let dilution = if e_el + e_t > 0.0 {
            e_el / (e_el + e_t)
        } else {
            1.0
        };
        let direction = match g {
            Group::BendX => Axis::X,
            Group::BendY => Axis::Y,
            Group::Coupled => {
                if kx >= ky {
                    Axis::X
                } else {
                    Axis::Y
                }
            }
            _ => Axis::Z,
        };
        let shape = if samples > 0 {
            self.sample_shape(g, w, pieces, &nodal, samples)
        } else {
            Vec::new()
        };
        Ok(Mode {
            index: 0,
            frequency_hz: f,
            group: g,
            motion: g.motion(),
            direction,
            multiplicity: mult,
            energies: ModeEnergies {
                kinetic_norm: kinetic,
                elastic: e_el,
                tension: e_t,
                spring: e_s,
                elastic_fractions: by,
            },
            dilution,
            loss_angle,
            q: if loss_angle > 0.0 {
                Some(1.0 / loss_angle)
            } else {
                None
            },
            end_amplitude_sq: end_sq,
            nodal,
            shape,
        })
    }

    /// Energies of the shape `nodal` of group `g` at `w` summed over the
    /// quadrature samples of [`Self::qpoints`] (the general path: axial,
    /// torsion, coupled sections at general angles, or a piece at its own
    /// clamped resonance).
    fn sampled_energies(
        &self,
        g: Group,
        w: f64,
        w_grid: f64,
        pieces: &[usize],
        nodal: &[[f64; MAXB]],
    ) -> PieceEnergies {
        let el = &self.element;
        let qp = self.qpoints(g, w, w_grid, pieces, nodal);
        let mut e_el = 0.0;
        let mut e_t = 0.0;
        let mut kinetic = 0.0;
        let mut by: Vec<(usize, Motion, f64)> = Vec::new();
        let push = |by: &mut Vec<(usize, Motion, f64)>, i: usize, m: Motion, v: f64| {
            if let Some(x) = by.iter_mut().find(|x| x.0 == i && x.1 == m) {
                x.2 += v;
            } else {
                by.push((i, m, v));
            }
        };
        let (mut kx, mut ky) = (0.0, 0.0);
        for q in &qp {
            let p = el.props()[q.section];
            match g {
                Group::Axial => {
                    kinetic += q.weight * p.rho_l * q.disp[0].powi(2);
                    let v = 0.5 * q.weight * p.e * p.area * p.stretch * q.slope[0].powi(2);
                    e_el += v;
                    push(&mut by, q.section, Motion::Stretch, v);
                }
                Group::Torsion => {
                    kinetic += q.weight * p.rho * p.i_p * q.disp[0].powi(2);
                    let v = 0.5 * q.weight * p.g * p.j_t * q.slope[0].powi(2);
                    e_el += v;
                    e_t += 0.5 * q.weight * self.tension * p.i_p / p.area * q.slope[0].powi(2);
                    push(&mut by, q.section, Motion::Torsion, v);
                }
                _ => {
                    kinetic += q.weight * p.rho_l * (q.disp[0].powi(2) + q.disp[1].powi(2));
                    kx += q.weight * p.rho_l * q.disp[0].powi(2);
                    ky += q.weight * p.rho_l * q.disp[1].powi(2);
                    for slot in 0..2 {
                        if q.curv[slot] == 0.0 && q.slope[slot] == 0.0 {
                            continue;
                        }
                        let dir = self.slot_dir(g, q.section, slot);
                        let ii = match dir {
                            BendDir::AcrossThickness => p.i_a,
                            BendDir::AcrossWidth => p.i_b,
                        };
                        // thesis eqs. 3.8, 3.12 and 3.7, 3.13
                        let v = 0.5 * q.weight * p.e * ii * q.curv[slot].powi(2);
                        e_el += v;
                        e_t += 0.5 * q.weight * self.tension * q.slope[slot].powi(2);
                        push(&mut by, q.section, Motion::Bending(dir), v);
                    }
                }
            }
        }
        PieceEnergies {
            kinetic,
            kx,
            ky,
            e_el,
            e_t,
            by,
        }
    }

    /// [`Self::exact_energies`] for the axial and torsion groups: each
    /// piece's integrals from [`rod_integrals`].
    fn exact_rod_energies(
        &self,
        g: Group,
        w: f64,
        pieces: &[usize],
        nodal: &[[f64; MAXB]],
    ) -> Option<PieceEnergies> {
        let el = &self.element;
        let (_, edges) = self.geometry(pieces);
        let mut out = PieceEnergies::default();
        for (e, &(i, l)) in edges.iter().enumerate() {
            let p = el.props()[i];
            let (s, mu) = if g == Group::Axial {
                el.axial_params::<f64>(i, w, self.tension, LossSelect::NONE)
            } else {
                el.torsion_params::<f64>(i, w, self.tension, LossSelect::NONE)
            };
            // z = 0 at the piece's lower node, as in `qpoints`
            let [u2, du2] = rod_integrals(s, mu, l, w, [nodal[e + 1][0], nodal[e][0]])?;
            let (v, m) = if g == Group::Axial {
                out.kinetic += p.rho_l * u2;
                (0.5 * p.e * p.area * p.stretch * du2, Motion::Stretch)
            } else {
                out.kinetic += p.rho * p.i_p * u2;
                out.e_t += 0.5 * self.tension * p.i_p / p.area * du2;
                (0.5 * p.g * p.j_t * du2, Motion::Torsion)
            };
            out.e_el += v;
            if let Some(x) = out.by.iter_mut().find(|x| x.0 == i && x.1 == m) {
                x.2 += v;
            } else {
                out.by.push((i, m, v));
            }
        }
        Some(out)
    }

    /// Energies of the shape `nodal` of group `g` at `w` from each piece's
    /// exact integrals ([`shape_integrals`], [`rod_integrals`]: derivatives
    /// of its dynamic stiffness, no sampling). `None` for a coupled group
    /// with a section at a general angle (its x-y kinetic split needs the
    /// cross integral of the two planes) or when a piece is at its own
    /// clamped resonance. At `w` = 0
    /// (a static shape) the kinetic parts are zero.
    pub(crate) fn exact_energies(
        &self,
        g: Group,
        w: f64,
        pieces: &[usize],
        nodal: &[[f64; MAXB]],
    ) -> Option<PieceEnergies> {
        let el = &self.element;
        if matches!(g, Group::Axial | Group::Torsion) {
            return self.exact_rod_energies(g, w, pieces, nodal);
        }
        if g == Group::Coupled && el.props().iter().any(|p| p.c * p.s != 0.0) {
            return None;
        }
        let (_, edges) = self.geometry(pieces);
        let mut out = PieceEnergies::default();
        for (e, &(i, l)) in edges.iter().enumerate() {
            let p = el.props()[i];
            let (top, bot) = (nodal[e], nodal[e + 1]);
            let (c, s) = (p.c, p.s);
            // (plane, end values [w(0), w'(0), w(L), w'(L)] from the bottom,
            // global axis 0 = x, 1 = y): as in `qpoints`
            let (planes, n) = bending_planes(g, c, s, bot, top);
            for &(dir, ends, slot) in &planes[..n] {
                // the global axis of the plane: with c s = 0 the local a
                // plane lies along x (c != 0) or y, b along the other
                let axis = match g {
                    Group::Coupled if c == 0.0 => 1 - slot,
                    _ => slot,
                };
                let ii = match dir {
                    BendDir::AcrossThickness => p.i_a,
                    BendDir::AcrossWidth => p.i_b,
                };
                let ei = p.e * ii;
                let [w2, w1, w0] = if w > 0.0 {
                    shape_integrals(ei, self.tension, p.rho_l * w * w, l, ends)?
                } else {
                    let [w1, w0] = static_shape_integrals(ei, self.tension, l, ends)?;
                    [0.0, w1, w0]
                };
                let k = p.rho_l * w2;
                out.kinetic += k;
                if axis == 0 {
                    out.kx += k;
                } else {
                    out.ky += k;
                }
                // thesis eqs. 3.8, 3.12 and 3.7, 3.13
                let v = 0.5 * ei * w0;
                out.e_el += v;
                out.e_t += 0.5 * self.tension * w1;
                let m = Motion::Bending(dir);
                if let Some(x) = out.by.iter_mut().find(|x| x.0 == i && x.1 == m) {
                    x.2 += v;
                } else {
                    out.by.push((i, m, v));
                }
            }
        }
        Some(out)
    }

    /// Shape sampled at `n` uniform points per piece (plus the ends).
    pub fn sample_shape(
        &self,
        g: Group,
        w: f64,
        pieces: &[usize],
        nodal: &[[f64; MAXB]],
        n: usize,
    ) -> Vec<ShapePoint> {
        // Reuse the quadrature machinery on a uniform grid: evaluate at the
        // quadrature points of a fine grid and keep them in height order.
        let mut pts: Vec<ShapePoint> = self
            .qpoints(g, w, w, pieces, nodal)
            .into_iter()
            .map(|q| ShapePoint { z: q.z, u: q.disp })
            .collect();
        pts.sort_by(|a, b| b.z.total_cmp(&a.z));
        let step = (pts.len() / (n.max(1) * pieces.iter().sum::<usize>()).max(1)).max(1);
        let mut out: Vec<ShapePoint> = pts.into_iter().step_by(step).collect();
        let (nodes, _) = self.geometry(pieces);
        let end = |idx: usize| -> [f64; 2] {
            let v = nodal[idx];
            match g {
                Group::BendX | Group::Axial | Group::Torsion => [v[0], 0.0],
                Group::BendY => [0.0, v[0]],
                Group::Coupled => [v[0], v[2]],
            }
        };
        out.insert(
            0,
            ShapePoint {
                z: nodes[0],
                u: end(0),
            },
        );
        out.push(ShapePoint {
            z: 0.0,
            u: end(nodal.len() - 1),
        });
        out
    }
}

#[cfg(test)]
mod exact_energy_tests {
    use super::*;
    use crate::material::MaterialDb;
    use crate::model::element::ElementFile;

    /// Every example element, every mode below 5 kHz (2 kHz for the
    /// triple): the energies from the pieces' exact integrals
    /// (`exact_energies`) equal the quadrature over the sampled shape
    /// (`sampled_energies`, the method they replace) to 1e-9 relative
    /// (the quadrature is converged to about 1e-12 on these shapes), total
    /// and by section and motion. Covers the multi-section orthogonal
    /// ribbons, the tube, the thick-ended (tapered) fibre and the bar
    /// flexure.
    #[test]
    fn exact_piece_energies_equal_the_quadrature_on_every_example_element() {
        let db = MaterialDb::embedded();
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/elements");
        let mut files: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        assert!(files.len() >= 10, "{} example elements", files.len());
        let mut compared = 0;
        for path in files {
            let text = std::fs::read_to_string(&path).unwrap();
            let p = ElementFile::parse(&text).unwrap().problem(&db).unwrap();
            let fmax = if path.to_string_lossy().contains("triple") {
                2000.0
            } else {
                5000.0
            };
            let modes = p
                .modes(&ModeOptions {
                    f_max_hz: fmax,
                    ..Default::default()
                })
                .unwrap();
            let wmax = 2.0 * PI * fmax;
            for m in &modes.modes {
                let w = 2.0 * PI * m.frequency_hz;
                if w == 0.0 {
                    continue;
                }
                let pieces = modes.pieces_of(m.group).unwrap();
                let nodal = p.null_vector(m.group, w, pieces).unwrap();
                let ex = p.exact_energies(m.group, w, pieces, &nodal);
                let Some(ex) = ex else {
                    // only a coupled group at general angles may fall back
                    assert!(m.group == Group::Coupled, "{path:?}: {:?}", m.group);
                    continue;
                };
                let sa = p.sampled_energies(m.group, w, wmax, pieces, &nodal);
                let scale = sa.kinetic;
                let close = |a: f64, b: f64, what: &str| {
                    assert!(
                        (a - b).abs() <= 1e-9 * b.abs().max(1e-6 * scale),
                        "{path:?} mode {} ({} Hz) {what}: exact {a} vs quadrature {b}",
                        m.index,
                        m.frequency_hz
                    );
                };
                close(ex.kinetic, sa.kinetic, "kinetic");
                close(ex.kx, sa.kx, "x kinetic");
                close(ex.ky, sa.ky, "y kinetic");
                let escale = sa.e_el + sa.e_t;
                let eclose = |a: f64, b: f64, what: &str| {
                    assert!(
                        (a - b).abs() <= 1e-9 * escale,
                        "{path:?} mode {} ({} Hz) {what}: exact {a} vs quadrature {b}",
                        m.index,
                        m.frequency_hz
                    );
                };
                eclose(ex.e_el, sa.e_el, "elastic");
                eclose(ex.e_t, sa.e_t, "tension");
                assert_eq!(ex.by.len(), sa.by.len(), "{path:?}");
                for (a, b) in ex.by.iter().zip(&sa.by) {
                    assert_eq!((a.0, a.1), (b.0, b.1), "{path:?}");
                    eclose(a.2, b.2, "elastic by section");
                }
                compared += 1;
            }
        }
        assert!(compared > 200, "{compared} modes compared");
    }
}

#[cfg(test)]
mod vocabulary_tests {
    use super::*;

    /// The strings of the outputs before the enums (the assembly mode's
    /// `String` fields, `assembly::DOF_NAMES`, `assembly::DOF_AXES`, the
    /// element modes' serde names and docs/model.md, "Modes with exact
    /// elements": motion `body | bending | axial | torsion`, direction `x |
    /// y | z | rx | ry | rz`, dof L T V R P Y), written out here: each
    /// enum value gives exactly that string from `as_str`, `Display` and
    /// serde JSON, and parses back from it.
    #[test]
    fn every_value_prints_and_serialises_as_the_old_string() {
        fn check<T>(v: T, s: &str, as_str: fn(T) -> &'static str)
        where
            T: Copy + std::fmt::Display + std::fmt::Debug + PartialEq,
            T: Serialize + for<'de> Deserialize<'de>,
        {
            assert_eq!(as_str(v), s, "{v:?}");
            assert_eq!(v.to_string(), s, "{v:?}");
            // width and alignment as a String's (the text tables pad them)
            assert_eq!(format!("[{v:>4}|{v:<4}]"), format!("[{s:>4}|{s:<4}]"));
            let json = serde_json::to_string(&v).unwrap();
            assert_eq!(json, format!("\"{s}\""), "{v:?}");
            assert_eq!(serde_json::from_str::<T>(&json).unwrap(), v);
        }
        let motions = [
            (ModeMotion::Body, "body"),
            (ModeMotion::Bending, "bending"),
            (ModeMotion::Axial, "axial"),
            (ModeMotion::Torsion, "torsion"),
        ];
        let axes = [(Axis::X, "x"), (Axis::Y, "y"), (Axis::Z, "z")];
        let directions = [
            (Direction::X, "x"),
            (Direction::Y, "y"),
            (Direction::Z, "z"),
            (Direction::Rx, "rx"),
            (Direction::Ry, "ry"),
            (Direction::Rz, "rz"),
        ];
        let dofs = [
            (Dof::L, "L"),
            (Dof::T, "T"),
            (Dof::V, "V"),
            (Dof::R, "R"),
            (Dof::P, "P"),
            (Dof::Y, "Y"),
        ];
        for (v, s) in motions {
            check(v, s, ModeMotion::as_str);
        }
        for (v, s) in axes {
            check(v, s, Axis::as_str);
        }
        for (v, s) in directions {
            check(v, s, Direction::as_str);
        }
        for (v, s) in dofs {
            check(v, s, Dof::as_str);
        }
        // the lists are complete and in the order of ALL
        assert_eq!(ModeMotion::ALL.to_vec(), motions.map(|p| p.0).to_vec());
        assert_eq!(Axis::ALL.to_vec(), axes.map(|p| p.0).to_vec());
        assert_eq!(Direction::ALL.to_vec(), directions.map(|p| p.0).to_vec());
        assert_eq!(Dof::ALL.to_vec(), dofs.map(|p| p.0).to_vec());
        // an unknown string is an error, not a default
        assert!(serde_json::from_str::<Dof>("\"l\"").is_err());
        assert!(serde_json::from_str::<Direction>("\"RX\"").is_err());
        assert!(serde_json::from_str::<ModeMotion>("\"stretch\"").is_err());
    }

    /// The body-coordinate order: Dof index i is the i-th of the body's
    /// coordinates `[x, y, z, rx, ry, rz]` (docs/model.md), L along x ...
    /// Y about z, the same as the assembly's name tables, and the frame
    /// pairs L-x, T-y, V-z, R-rx, P-ry, Y-rz.
    #[test]
    fn coordinates_directions_and_the_assembly_tables_agree() {
        let pairs = [
            (Dof::L, Direction::X),
            (Dof::T, Direction::Y),
            (Dof::V, Direction::Z),
            (Dof::R, Direction::Rx),
            (Dof::P, Direction::Ry),
            (Dof::Y, Direction::Rz),
        ];
        for (i, (d, dir)) in pairs.into_iter().enumerate() {
            assert_eq!(d.index(), i);
            assert_eq!(Dof::from_index(i), d);
            assert_eq!(Dof::from_index(i + 6), d, "second body");
            assert_eq!(d.direction(), dir);
            assert_eq!(dir.dof(), d);
        }
        // the assembly's name tables (now built from the enums) keep their
        // old contents: the coordinate names of `dof_names()` and of the
        // state-space inputs
        assert_eq!(crate::assembly::DOF_NAMES, ["L", "T", "V", "R", "P", "Y"]);
        assert_eq!(crate::assembly::DOF_AXES, ["x", "y", "z", "rx", "ry", "rz"]);
        for (a, dir) in [
            (Axis::X, Direction::X),
            (Axis::Y, Direction::Y),
            (Axis::Z, Direction::Z),
        ] {
            assert_eq!(Direction::from(a), dir);
            assert!(dir == a);
            assert_eq!(a.as_str(), dir.as_str());
        }
        assert!(Direction::Rx != Axis::X);
    }
}
