//! Suspension elements: chains of uniform sections (fibres, ribbons, tubes,
//! bars) with their exact distributed-mass dynamics (thesis ch. 3).
//!
//! An [`Element`] is an ordered chain of [`Section`]s listed from the top
//! end down. Each section is uniform: a length, a cross-section
//! [`Profile`], a [`Material`] and the angle of the profile's local `a`
//! (thickness) axis from the global x axis, about the vertical. Every
//! section has four motions, each with an exact closed-form dynamic
//! stiffness ([`beam`]): bending in its two principal planes (tensioned
//! Euler-Bernoulli beam, thesis eq. 3.1), axial stretch and torsion
//! (G J plus the tension term F_T I_p / A).
//!
//! The element presents itself to assemblies through
//! [`EndStiffness`](crate::dynamics::EndStiffness): the 12 x 12 end dynamic
//! stiffness obtained by condensing the interface nodes of the chain. The
//! single-element problems of thesis Table 3.1 (ends clamped or attached to
//! a mass with inertia and springs to ground) are [`ElementProblem`]s; their
//! modes are found by the Wittrick-Williams count in [`crate::modes`].
#![allow(clippy::needless_range_loop)]

pub mod beam;
mod builder;
pub(crate) mod chain;
pub mod noise;
pub mod pendulum;
pub mod presets;
#[cfg(test)]
mod tests;

use crate::dynamics::{DynamicsError, EndStiffness, LossSelect};
use crate::material::loss::{loss_breakdown, LossLaw, LossOptions};
use crate::material::{Material, SurfaceModel};
use crate::section::{BendDir, Motion, Profile};
use beam::{rod_clamped_count, rod_stiffness, BeamBasis, Field};
use chain::{zero_blk, Active, Blk, Chain, Inertia, Member, MAXB};
use num_complex::Complex64;

pub use builder::{poisson_correct, ElementProblemBuilder};
pub use chain::sym_inertia;

/// Errors of elements and element problems.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ElementError {
    /// An input value is not valid.
    #[error("element {element:?}: {field} = {value} {reason}")]
    Invalid {
        /// element name
        element: String,
        /// the field, e.g. `section[2].length`
        field: String,
        /// its value (SI)
        value: f64,
        /// what is wrong and what would be valid
        reason: String,
    },
    /// A numerical failure (should not happen for valid input).
    #[error("element {element:?}: {reason}")]
    Numerical {
        /// element name
        element: String,
        /// what failed
        reason: String,
    },
    /// An element file could not be read.
    #[error("{0}")]
    File(String),
}

/// One uniform section of an element.
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    /// Length, m.
    pub length: f64,
    /// Cross-section.
    pub profile: Profile,
    /// Material (resolved).
    pub material: Material,
    /// Angle of the profile's local `a` axis (a ribbon's thickness
    /// direction) from the global x axis, counter-clockwise about z, rad.
    /// 0: `thin_along = "x"`; pi/2: `thin_along = "y"`.
    pub angle: f64,
}

/// Derived properties of a section (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionProps {
    /// length, m
    pub length: f64,
    /// volume density, kg/m^3
    pub rho: f64,
    /// linear density rho A, kg/m
    pub rho_l: f64,
    /// Young's modulus, Pa
    pub e: f64,
    /// shear modulus, Pa
    pub g: f64,
    /// area, m^2
    pub area: f64,
    /// second moment for bending along the local a axis, m^4
    pub i_a: f64,
    /// second moment for bending along the local b axis, m^4
    pub i_b: f64,
    /// polar moment I_a + I_b, m^4
    pub i_p: f64,
    /// torsion constant, m^4
    pub j_t: f64,
    /// cos of the (snapped) angle
    pub c: f64,
    /// sin of the (snapped) angle
    pub s: f64,
    /// whether the principal axes are the global x and y (angle a multiple
    /// of 90 degrees, or an isotropic profile)
    pub aligned: bool,
    /// the section's length over its unstretched length (1, or the
    /// member's stretch after [`EndStiffness::set_pose`]): the axial
    /// stiffness is E A `stretch` / `length` = E A / L0
    pub stretch: f64,
}

impl Section {
    /// Derived properties.
    pub fn props(&self) -> SectionProps {
        let p = &self.profile;
        let i_a = p.second_moment(BendDir::AcrossThickness);
        let i_b = p.second_moment(BendDir::AcrossWidth);
        let isotropic = (i_a - i_b).abs() <= 1e-14 * i_a.max(i_b);
        let (mut c, mut s) = if isotropic {
            (1.0, 0.0)
        } else {
            (self.angle.cos(), self.angle.sin())
        };
        // Snap multiples of 90 degrees so the planes decouple exactly.
        for v in [&mut c, &mut s] {
            if v.abs() < 1e-12 {
                *v = 0.0;
            } else if (v.abs() - 1.0).abs() < 1e-12 {
                *v = v.signum();
            }
        }
        let m = &self.material;
        SectionProps {
            length: self.length,
            rho: m.density_kg_m3,
            rho_l: m.density_kg_m3 * p.area(),
            e: m.youngs_modulus_pa,
            g: m.shear_modulus_pa(),
            area: p.area(),
            i_a,
            i_b,
            i_p: i_a + i_b,
            j_t: p.torsion_constant(),
            c,
            s,
            aligned: c == 0.0 || s == 0.0,
            stretch: 1.0,
        }
    }
}

/// A suspension element: uniform sections from the top end down.
#[derive(Clone, Debug)]
pub struct Element {
    /// Name, for messages.
    pub name: String,
    /// Sections, top first.
    pub sections: Vec<Section>,
    /// Loss options (number of elements for the ribbon surface factor,
    /// temperature).
    pub loss: LossOptions,
    /// Use the tension-dependent thermoelastic strength with each section's
    /// static stress F_T / A (Cagnoli and Willems 2002).
    pub nonlinear_thermoelastic: bool,
    props: Vec<SectionProps>,
    /// Each section's loss laws, in the order of [`MOTION_SLOTS`], for the
    /// loss options `laws_opts` (those of construction): every end
    /// stiffness evaluates four loss angles per section, and the laws keep
    /// their frequency-independent parts. Used while `loss` still equals
    /// `laws_opts` and the thermoelastic option is the one they were made
    /// for: linear (`laws_tension` `None`, `nonlinear_thermoelastic` off)
    /// or tension-dependent at the tension `laws_tension`.
    laws: Vec<[LossLaw; 4]>,
    laws_opts: LossOptions,
    /// The tension, N, whose section stresses the laws' thermoelastic
    /// strengths use (`None`: the linear strength).
    laws_tension: Option<f64>,
}

/// The motions of a section with a loss law each.
const MOTION_SLOTS: [Motion; 4] = [
    Motion::Bending(BendDir::AcrossThickness),
    Motion::Bending(BendDir::AcrossWidth),
    Motion::Stretch,
    Motion::Torsion,
];

/// A group of decoupled degrees of freedom per node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Group {
    /// bending in the global x-z plane: node DOFs (ux, ry)
    BendX,
    /// bending in the global y-z plane: node DOFs (uy, rx)
    BendY,
    /// coupled bending for sections turned by other angles: (ux, ry, uy, rx)
    Coupled,
    /// axial stretch: (uz)
    Axial,
    /// torsion: (rz)
    Torsion,
}

impl Group {
    /// DOFs per node.
    pub fn dofs(self) -> usize {
        match self {
            Group::BendX | Group::BendY => 2,
            Group::Coupled => 4,
            Group::Axial | Group::Torsion => 1,
        }
    }
    /// Indices of translational DOFs.
    pub fn translations(self) -> &'static [usize] {
        match self {
            Group::BendX | Group::BendY | Group::Axial => &[0],
            Group::Coupled => &[0, 2],
            Group::Torsion => &[],
        }
    }
    /// Indices of rotational DOFs.
    pub fn rotations(self) -> &'static [usize] {
        match self {
            Group::BendX | Group::BendY => &[1],
            Group::Coupled => &[1, 3],
            Group::Torsion => &[0],
            Group::Axial => &[],
        }
    }
    /// Whether a bending group.
    pub fn is_bending(self) -> bool {
        matches!(self, Group::BendX | Group::BendY | Group::Coupled)
    }
}

fn cplx<F: Field>(re: f64, im: f64) -> F {
    F::complex(re, im)
}

impl Element {
    /// The element's model values that set its numerics, for an error
    /// (issue 15 item 5): `tension 1e-300 N; section 1: length 0.3 m,
    /// Rectangle { .. }, niobium`. A numerical failure names them, so the
    /// value that drove the arithmetic out of range can be found.
    pub fn describe_inputs(&self, tension_n: f64) -> String {
        let mut v = vec![format!("tension {tension_n:e} N")];
        for (i, s) in self.sections.iter().enumerate() {
            v.push(format!(
                "section {}: length {:e} m, {:?}, {}",
                i + 1,
                s.length,
                s.profile,
                s.material.name
            ));
        }
        v.join("; ")
    }
    /// An element from its sections, validated: at least one section,
    /// positive finite lengths and dimensions, materials with positive
    /// density and modulus, and no section thinner than its material's
    /// surface-loss depth.
    pub fn new(
        name: impl Into<String>,
        sections: Vec<Section>,
        loss: LossOptions,
    ) -> Result<Element, ElementError> {
        Self::with_thin_sections(name, sections, loss, false)
    }

    /// As [`Element::new`]; with `allow_thin` a section thinner than its
    /// material's dissipation depth is accepted and the surface-loss model
    /// extrapolated (the thesis's fused-silica tube of sec. 4.4.9 has a
    /// 25 um wall against a 100 um depth).
    pub fn with_thin_sections(
        name: impl Into<String>,
        sections: Vec<Section>,
        loss: LossOptions,
        allow_thin: bool,
    ) -> Result<Element, ElementError> {
        let name = name.into();
        let inv = |field: String, value: f64, reason: &str| ElementError::Invalid {
            element: name.clone(),
            field,
            value,
            reason: reason.to_string(),
        };
        if sections.is_empty() {
            return Err(inv(
                "section".into(),
                0.0,
                "count: give at least one section",
            ));
        }
        for (i, s) in sections.iter().enumerate() {
            if !(s.length.is_finite() && s.length > 0.0) {
                return Err(inv(
                    format!("section[{i}].length"),
                    s.length,
                    "m: must be positive",
                ));
            }
            if let Err(e) = s.profile.validate() {
                return Err(inv(
                    format!("section[{i}].{}", e.field),
                    e.value,
                    &format!("m: {}", e.reason),
                ));
            }
            if !s.angle.is_finite() {
                return Err(inv(
                    format!("section[{i}].angle"),
                    s.angle,
                    "rad: must be finite",
                ));
            }
            let m = &s.material;
            for (f, v) in [
                ("density", m.density_kg_m3),
                ("youngs_modulus", m.youngs_modulus_pa),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(inv(
                        format!("section[{i}].material({}).{f}", m.name),
                        v,
                        "must be positive",
                    ));
                }
            }
            if m.surface_model == SurfaceModel::Depth {
                let ds = m.dissipation_depth_m.unwrap_or(0.0);
                let (field, thin) = match s.profile {
                    Profile::Round { radius } => ("radius", radius),
                    Profile::Rectangle { thickness, width } => {
                        if thickness <= width {
                            ("thickness", thickness)
                        } else {
                            ("width", width)
                        }
                    }
                    Profile::Tube { wall, .. } => ("wall", wall),
                };
                if thin < ds && !allow_thin {
                    return Err(inv(
                        format!("section[{i}].{field}"),
                        thin,
                        &format!(
                            "m is not thicker than the surface-loss depth {ds} m of {}; the dissipation-depth model needs a section at least that thick (set allow_thin_sections = true to extrapolate it)",
                            m.name
                        ),
                    ));
                }
            }
        }
        let props = sections.iter().map(Section::props).collect();
        let laws = sections
            .iter()
            .map(|s| MOTION_SLOTS.map(|m| LossLaw::new(&s.material, &s.profile, m, &loss)))
            .collect();
        Ok(Element {
            name,
            sections,
            loss,
            nonlinear_thermoelastic: false,
            props,
            laws,
            laws_opts: loss,
            laws_tension: None,
        })
    }

    /// The loss laws of every section with options `opts`, the
    /// thermoelastic strength at section stress `tension` / area when
    /// `tension` is given (Cagnoli and Willems 2002), linear otherwise.
    fn loss_laws(&self, opts: LossOptions, tension: Option<f64>) -> Vec<[LossLaw; 4]> {
        self.sections
            .iter()
            .zip(&self.props)
            .map(|(s, p)| {
                let o = LossOptions {
                    nonlinear_stress_pa: tension.map(|t| t / p.area).or(opts.nonlinear_stress_pa),
                    ..opts
                };
                MOTION_SLOTS.map(|m| LossLaw::new(&s.material, &s.profile, m, &o))
            })
            .collect()
    }

    /// Derived properties of each section.
    pub fn props(&self) -> &[SectionProps] {
        &self.props
    }

    /// Whether every section's principal axes are the global x and y, so
    /// that bending in x and in y decouple.
    pub fn aligned(&self) -> bool {
        self.props.iter().all(|p| p.aligned)
    }

    /// The groups of decoupled motions of this element.
    pub fn groups(&self) -> Vec<Group> {
        self.group_list().to_vec()
    }

    /// [`Element::groups`] without allocating (the clamped counts run it
    /// thousands of times per mode search).
    fn group_list(&self) -> &'static [Group] {
        if self.aligned() {
            &[Group::BendX, Group::BendY, Group::Axial, Group::Torsion]
        } else {
            &[Group::Coupled, Group::Axial, Group::Torsion]
        }
    }

    /// Total length, m.
    pub fn total_length(&self) -> f64 {
        self.props.iter().map(|p| p.length).sum()
    }

    /// Loss angle of section `i` in `motion` at `freq_hz` with the selected
    /// mechanisms, at tension `tension` (for the nonlinear thermoelastic
    /// option).
    pub fn section_loss(
        &self,
        i: usize,
        motion: Motion,
        freq_hz: f64,
        tension: f64,
        sel: LossSelect,
    ) -> f64 {
        let on = match motion {
            Motion::Bending(_) => sel.bending,
            Motion::Stretch => sel.stretch,
            Motion::Torsion => sel.torsion,
        };
        if !on || !sel.any() {
            return 0.0;
        }
        let cached = self.loss == self.laws_opts
            && match self.laws_tension {
                None => !self.nonlinear_thermoelastic,
                Some(t) => self.nonlinear_thermoelastic && t == tension,
            };
        let b = if cached {
            let slot = MOTION_SLOTS.iter().position(|m| *m == motion).unwrap_or(0);
            self.laws[i][slot].at(freq_hz)
        } else {
            let s = &self.sections[i];
            let mut opts = self.loss;
            if self.nonlinear_thermoelastic {
                opts.nonlinear_stress_pa = Some(tension / self.props[i].area);
            }
            loss_breakdown(&s.material, &s.profile, motion, freq_hz, &opts)
        };
        let mut phi = 0.0;
        if sel.bulk {
            phi += b.bulk;
        }
        if sel.surface {
            phi += b.surface;
        }
        if sel.thermoelastic {
            phi += b.thermoelastic;
        }
        phi
    }

    /// Local 4x4 bending stiffness of section `i` (length `l`, possibly a
    /// piece of it) in principal plane `dir`, `[w(0), w'(0), w(l), w'(l)]`.
    pub(crate) fn plane_stiffness<F: Field>(
        &self,
        i: usize,
        dir: BendDir,
        l: f64,
        omega: f64,
        tension: f64,
        loss: LossSelect,
    ) -> Option<[[F; 4]; 4]> {
        let p = &self.props[i];
        let ei = p.e
            * match dir {
                BendDir::AcrossThickness => p.i_a,
                BendDir::AcrossWidth => p.i_b,
            };
        let phi = self.section_loss(
            i,
            Motion::Bending(dir),
            omega / (2.0 * std::f64::consts::PI),
            tension,
            loss,
        );
        BeamBasis::new(cplx::<F>(ei, ei * phi), tension, p.rho_l, l, omega).stiffness()
    }

    /// Torsional stiffness G J (1 + i phi) + F_T I_p / A and polar inertia per
    /// length rho I_p of section `i`.
    pub(crate) fn torsion_params<F: Field>(
        &self,
        i: usize,
        omega: f64,
        tension: f64,
        loss: LossSelect,
    ) -> (F, f64) {
        let p = &self.props[i];
        let gj = p.g * p.j_t;
        let phi = self.section_loss(
            i,
            Motion::Torsion,
            omega / (2.0 * std::f64::consts::PI),
            tension,
            loss,
        );
        // The tension term is lossless: it is gravity's.
        (
            cplx::<F>(gj + tension * p.i_p / p.area, gj * phi),
            p.rho * p.i_p,
        )
    }

    /// Axial stiffness E A (1 + i phi) and mass per length of section `i`.
    pub(crate) fn axial_params<F: Field>(
        &self,
        i: usize,
        omega: f64,
        tension: f64,
        loss: LossSelect,
    ) -> (F, f64) {
        let p = &self.props[i];
        let ea = p.e * p.area * p.stretch;
        let phi = self.section_loss(
            i,
            Motion::Stretch,
            omega / (2.0 * std::f64::consts::PI),
            tension,
            loss,
        );
        (cplx::<F>(ea, ea * phi), p.rho_l)
    }

    /// The member blocks of section `i` (or a piece of it of length `l`) in
    /// `group`, `[top, bottom]` node order.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn member<F: Field>(
        &self,
        i: usize,
        group: Group,
        l: f64,
        omega: f64,
        tension: f64,
        loss: LossSelect,
        repeat: usize,
    ) -> Option<Member<F>> {
        let p = &self.props[i];
        let mut m = Member {
            tt: zero_blk::<F>(),
            tb: zero_blk::<F>(),
            bb: zero_blk::<F>(),
            repeat,
        };
        // local 4x4 [w(0) (bottom), w'(0), w(l) (top), w'(l)] -> blocks
        let split = |m: &mut Member<F>, k: &[[F; 4]; 4], sign: [f64; 2]| {
            for r in 0..2 {
                for c in 0..2 {
                    let sg = sign[r] * sign[c];
                    m.tt[r][c] = k[2 + r][2 + c].scale(sg);
                    m.bb[r][c] = k[r][c].scale(sg);
                    m.tb[r][c] = k[2 + r][c].scale(sg);
                }
            }
        };
        match group {
            Group::BendX | Group::BendY => {
                // which principal plane lies in the group's global plane
                let along_a = if group == Group::BendX {
                    p.c != 0.0
                } else {
                    p.c == 0.0
                };
                let dir = if along_a {
                    BendDir::AcrossThickness
                } else {
                    BendDir::AcrossWidth
                };
                let k = self.plane_stiffness::<F>(i, dir, l, omega, tension, loss)?;
                // (uy, rx) = (w, -w') up to a common sign
                let sign = if group == Group::BendX {
                    [1.0, 1.0]
                } else {
                    [1.0, -1.0]
                };
                split(&mut m, &k, sign);
            }
            Group::Coupled => {
                let ka = self.plane_stiffness::<F>(
                    i,
                    BendDir::AcrossThickness,
                    l,
                    omega,
                    tension,
                    loss,
                )?;
                let kb =
                    self.plane_stiffness::<F>(i, BendDir::AcrossWidth, l, omega, tension, loss)?;
                // local per node (w_a, th_a, w_b, th_b) = T (ux, ry, uy, rx)
                let (c, s) = (p.c, p.s);
                let t = [
                    [c, 0.0, s, 0.0],
                    [0.0, c, 0.0, -s],
                    [-s, 0.0, c, 0.0],
                    [0.0, -s, 0.0, -c],
                ];
                // local node-pair block (P, Q) with P, Q in {0: bottom, 1: top}
                let loc = |pn: usize, qn: usize| {
                    let mut b = zero_blk::<F>();
                    for r in 0..2 {
                        for cc in 0..2 {
                            b[r][cc] = ka[2 * pn + r][2 * qn + cc];
                            b[2 + r][2 + cc] = kb[2 * pn + r][2 * qn + cc];
                        }
                    }
                    b
                };
                let glob = |b: Blk<F>| {
                    let mut g = zero_blk::<F>();
                    for r in 0..4 {
                        for cc in 0..4 {
                            let mut acc = F::zero();
                            for a in 0..4 {
                                if t[a][r] == 0.0 {
                                    continue;
                                }
                                for bq in 0..4 {
                                    if t[bq][cc] != 0.0 {
                                        acc += b[a][bq].scale(t[a][r] * t[bq][cc]);
                                    }
                                }
                            }
                            g[r][cc] = acc;
                        }
                    }
                    g
                };
                m.tt = glob(loc(1, 1));
                m.bb = glob(loc(0, 0));
                m.tb = glob(loc(1, 0));
            }
            Group::Axial | Group::Torsion => {
                let (s, mu) = if group == Group::Axial {
                    self.axial_params::<F>(i, omega, tension, loss)
                } else {
                    self.torsion_params::<F>(i, omega, tension, loss)
                };
                let d = rod_stiffness(s, mu, l, omega)?;
                m.tt[0][0] = d[1][1];
                m.bb[0][0] = d[0][0];
                m.tb[0][0] = d[1][0];
            }
        }
        Some(m)
    }

    /// Number of identical pieces section `i` is split into for `group`
    /// so that each piece's clamped-clamped bending frequencies lie above
    /// `omega_max` (then the pieces' J0 is zero; ARCHITECTURE.md). Axial and
    /// torsion use the closed-form J0 and are not split.
    pub fn pieces(&self, i: usize, group: Group, tension: f64, omega_max: f64) -> usize {
        let p = &self.props[i];
        if !group.is_bending() {
            // rods and shafts: pieces with k l < pi have no clamped modes
            let (s, mu) = if group == Group::Axial {
                self.axial_params::<f64>(i, omega_max, tension, LossSelect::NONE)
            } else {
                self.torsion_params::<f64>(i, omega_max, tension, LossSelect::NONE)
            };
            let kl = omega_max * p.length * (mu / s).sqrt();
            return ((kl / beam::PI_LOW).floor() + 1.0).clamp(1.0, 1e6) as usize;
        }
        let ei = p.e
            * match group {
                Group::Coupled => p.i_a.min(p.i_b),
                Group::BendX if p.c != 0.0 => p.i_a,
                Group::BendY if p.c == 0.0 => p.i_a,
                _ => p.i_b,
            };
        let l = p.length;
        let t = tension.max(0.0);
        let m_string = if t > 0.0 {
            (omega_max * l / (beam::PI_LOW * (t / p.rho_l).sqrt())).floor() + 1.0
        } else {
            f64::INFINITY
        };
        let m_beam =
            (l * (omega_max / (4.73f64.powi(2) * (ei / p.rho_l).sqrt())).sqrt()).floor() + 1.0;
        let mut m = m_string.min(m_beam).clamp(1.0, 1e6) as usize;
        while beam::beam_clamped_lower_bound(ei, t, p.rho_l, l / m as f64)
            <= omega_max * (1.0 + 1e-9)
        {
            m += 1;
        }
        m
    }

    /// Asymptotic estimate of the number of clamped-clamped natural
    /// frequencies below `omega` (rad/s) at `tension`, in closed form: over
    /// the sections, k_t l / pi for each bending plane (k_t the travelling
    /// wavenumber of the tensioned beam, thesis eq. 3.3; the n-th clamped
    /// mode has k_t l close to (n + 1/2) pi) and k l / pi for stretch and
    /// torsion (the rod's exact count to within one). The element's count
    /// with its internal nodes free differs from this sum of the sections'
    /// own counts by at most the 6 freedoms of each internal node
    /// (Wittrick-Williams: J = sum J0 + s(D) of the internal nodes). O(1)
    /// per section, for any `omega`; used to refuse mode searches that
    /// would find too many modes.
    pub fn mode_count_estimate(&self, omega: f64, tension: f64) -> f64 {
        self.motion_count_estimate(omega, tension, [true; 3])
    }

    /// [`Element::mode_count_estimate`] of the motions in `motions`:
    /// `[bending (both planes), stretch, torsion]`.
    pub fn motion_count_estimate(&self, omega: f64, tension: f64, motions: [bool; 3]) -> f64 {
        if omega == f64::INFINITY && motions.iter().any(|&m| m) {
            return f64::INFINITY;
        }
        if !(omega.is_finite() && omega > 0.0) {
            return 0.0;
        }
        let t = if tension.is_finite() {
            tension.max(0.0)
        } else {
            0.0
        };
        let pi = std::f64::consts::PI;
        let mut n = 0.0;
        for (i, p) in self.props.iter().enumerate() {
            if !(p.rho_l > 0.0 && p.length > 0.0) {
                continue;
            }
            let rw2 = p.rho_l * omega * omega;
            let planes: &[f64] = if motions[0] {
                &[p.e * p.i_a, p.e * p.i_b]
            } else {
                &[]
            };
            for &ei in planes {
                let sum = t + (t * t + 4.0 * ei.max(0.0) * rw2).sqrt();
                let kt = (2.0 * rw2 / sum).sqrt();
                if kt.is_finite() {
                    n += kt * p.length / pi;
                }
            }
            for (g, on) in [(Group::Axial, motions[1]), (Group::Torsion, motions[2])] {
                if !on {
                    continue;
                }
                let (s, mu) = if g == Group::Axial {
                    self.axial_params::<f64>(i, omega, t, LossSelect::NONE)
                } else {
                    self.torsion_params::<f64>(i, omega, t, LossSelect::NONE)
                };
                let k = omega * (mu / s).sqrt();
                if k.is_finite() {
                    n += k * p.length / pi;
                }
            }
        }
        n
    }

    /// Bending stiffnesses E I of the principal planes of section `i` that
    /// take part in bending `group` (one for BendX / BendY, both for
    /// Coupled; none for axial and torsion).
    pub(crate) fn bending_eis(&self, i: usize, group: Group) -> ([f64; 2], usize) {
        let p = &self.props[i];
        match group {
            Group::Coupled => ([p.e * p.i_a, p.e * p.i_b], 2),
            Group::BendX if p.c != 0.0 => ([p.e * p.i_a, 0.0], 1),
            Group::BendY if p.c == 0.0 => ([p.e * p.i_a, 0.0], 1),
            Group::BendX | Group::BendY => ([p.e * p.i_b, 0.0], 1),
            Group::Axial | Group::Torsion => ([0.0; 2], 0),
        }
    }

    /// Whether the closed-form bending J0 ([`beam::beam_clamped_count`])
    /// covers section `i` in `group` (E I > 0, T >= 0).
    pub(crate) fn closed_form_j0(&self, i: usize, group: Group, tension: f64) -> bool {
        let (eis, n) = self.bending_eis(i, group);
        n > 0
            && tension >= 0.0
            && tension.is_finite()
            && eis[..n].iter().all(|&e| e > 0.0 && e.is_finite())
            && self.props[i].rho_l > 0.0
    }

    /// Pieces of section `i` for the Wittrick-Williams count of `group` up to
    /// `omega_max`: one (no splitting) for bending sections covered by the
    /// exact closed-form J0, else [`Element::pieces`].
    pub fn count_pieces(&self, i: usize, group: Group, tension: f64, omega_max: f64) -> usize {
        if self.closed_form_j0(i, group, tension) {
            1
        } else {
            self.pieces(i, group, tension, omega_max)
        }
    }

    /// Full 12 x 12 member matrix of section `i` in the global
    /// `[top ux uy uz rx ry rz, bottom ...]` order.
    /// Added into `k` (zero on entry), in place: the 2.3 kB complex
    /// matrices are not moved through return values. `None` at a
    /// clamped-clamped resonance of the section.
    #[allow(clippy::too_many_arguments)]
    fn section_12<F: Field>(
        &self,
        i: usize,
        l: f64,
        omega: f64,
        tension: f64,
        loss: LossSelect,
        motions: [bool; 4],
        k: &mut [[F; 12]; 12],
    ) -> Option<()> {
        let place = |k: &mut [[F; 12]; 12], m: &Member<F>, map: &[usize]| {
            for (r, &gr) in map.iter().enumerate() {
                for (c, &gc) in map.iter().enumerate() {
                    k[gr][gc] += m.tt[r][c];
                    k[6 + gr][6 + gc] += m.bb[r][c];
                    k[gr][6 + gc] += m.tb[r][c];
                    k[6 + gc][gr] += m.tb[r][c];
                }
            }
        };
        // a motion left out (`motions`) gets a unit spring to ground at
        // each end instead, which keeps a series condensation regular and
        // couples to nothing; the caller zeroes it
        let placeholder = |k: &mut [[F; 12]; 12], dofs: &[usize]| {
            for &d in dofs {
                k[d][d] = F::re(1.0);
                k[6 + d][6 + d] = F::re(1.0);
            }
        };
        if self.props[i].aligned {
            // principal axes along x and y: the two planes decouple, and the
            // coupled form's frame change is a signed permutation (the same
            // values, without its products)
            if motions[0] {
                let bx = self.member::<F>(i, Group::BendX, l, omega, tension, loss, 1)?;
                place(k, &bx, &[0, 4]);
            } else {
                placeholder(k, &[0, 4]);
            }
            if motions[1] {
                let by = self.member::<F>(i, Group::BendY, l, omega, tension, loss, 1)?;
                place(k, &by, &[1, 3]);
            } else {
                placeholder(k, &[1, 3]);
            }
        } else if motions[0] || motions[1] {
            let bend = self.member::<F>(i, Group::Coupled, l, omega, tension, loss, 1)?;
            place(k, &bend, &[0, 4, 1, 3]);
        } else {
            placeholder(k, &[0, 4, 1, 3]);
        }
        if motions[2] {
            let ax = self.member::<F>(i, Group::Axial, l, omega, tension, loss, 1)?;
            place(k, &ax, &[2]);
        } else {
            placeholder(k, &[2]);
        }
        if motions[3] {
            let to = self.member::<F>(i, Group::Torsion, l, omega, tension, loss, 1)?;
            place(k, &to, &[5]);
        } else {
            placeholder(k, &[5]);
        }
        Some(())
    }

    /// Clamped-clamped count of `group` strictly below `omega` for the
    /// clamped problem `prob`. A single unsplit section between clamped ends
    /// has no free degree of freedom, so its Wittrick-Williams count is its
    /// closed-form J0 alone (rods and shafts: [`rod_clamped_count`] of the
    /// whole section, bending: [`beam::beam_clamped_count`] where it
    /// applies) and no chain is evaluated.
    fn clamped_group_count(
        &self,
        prob: &ProblemRef<'_>,
        group: Group,
        omega: f64,
    ) -> Result<usize, DynamicsError> {
        if self.props.len() == 1
            && (!group.is_bending() || self.closed_form_j0(0, group, prob.tension))
        {
            return Ok(prob.j0(group, omega, &[1]));
        }
        let pieces = prob.count_pieces(group, omega);
        if pieces.iter().sum::<usize>() == 1 {
            return Ok(prob.j0(group, omega, &pieces));
        }
        Ok(prob
            .count(group, omega, &pieces)
            .map_err(|e| self.invalid_dyn(e.to_string()))?
            .0)
    }

    /// Loss angle and dilution of the clamped-clamped mode of `group` at
    /// its natural frequency `omega` for a single uniform section, in closed
    /// form (`None` for other elements, or outside the closed form's
    /// domain): the same energy-weighted sum as the quadrature of
    /// [`ElementProblem::mode_at_frequency`], with every elastic energy in
    /// the one section and motion. The dilution (thesis eq. 3.6) is
    /// [`beam::beam_clamped_dilution`] for bending, G J / (G J + F_T I_p / A)
    /// for torsion (elastic and tension energies share the twist profile)
    /// and 1 for axial stretch (no tension energy); the loss angle is the
    /// dilution times the section's loss angle of that motion at the mode
    /// frequency.
    fn uniform_clamped_mode_loss(
        &self,
        group: Group,
        omega: f64,
        tension: f64,
    ) -> Option<(f64, f64)> {
        if self.props.len() != 1 || !(omega.is_finite() && omega > 0.0) {
            return None;
        }
        if !(tension.is_finite() && tension >= 0.0) {
            return None;
        }
        let p = &self.props[0];
        let (motion, dilution) = match group {
            Group::BendX | Group::BendY => {
                if !self.closed_form_j0(0, group, tension) {
                    return None;
                }
                let (eis, _) = self.bending_eis(0, group);
                // the principal plane in the group's global plane, as in
                // Element::member (BendX: along a iff cos != 0)
                let along_a = (group == Group::BendX) == (p.c != 0.0);
                let dir = if along_a {
                    BendDir::AcrossThickness
                } else {
                    BendDir::AcrossWidth
                };
                let d = beam::beam_clamped_dilution(eis[0], tension, p.rho_l, p.length, omega)?;
                (Motion::Bending(dir), d)
            }
            Group::Torsion => {
                let gj = p.g * p.j_t;
                let d = gj / (gj + tension * p.i_p / p.area);
                if !(d.is_finite() && d > 0.0) {
                    return None;
                }
                (Motion::Torsion, d)
            }
            Group::Axial => (Motion::Stretch, 1.0),
            Group::Coupled => return None,
        };
        let f = omega / (2.0 * std::f64::consts::PI);
        let phi = dilution * self.section_loss(0, motion, f, tension, LossSelect::ALL);
        Some((phi, dilution))
    }

    fn invalid_dyn(&self, reason: String) -> DynamicsError {
        DynamicsError::Invalid {
            member: self.name.clone(),
            reason,
        }
    }
}

impl Element {
    /// The 12 x 12 end dynamic stiffness in field `F` (real for the
    /// loss-free case), written to `out` (zero on entry): the sections'
    /// member matrices condensed in series onto the two outer ends,
    /// symmetrised.
    fn end_stiffness_into<F: Field>(
        &self,
        omega: f64,
        tension_n: f64,
        loss: LossSelect,
        motions: [bool; 4],
        out: &mut [[F; 12]; 12],
    ) -> Result<(), DynamicsError> {
        if !(omega.is_finite() && omega >= 0.0) {
            return Err(self.invalid_dyn(format!("omega = {omega} rad/s must be finite and >= 0")));
        }
        if !(tension_n.is_finite() && tension_n >= 0.0) {
            return Err(
                self.invalid_dyn(format!("tension = {tension_n} N must be finite and >= 0"))
            );
        }
        let section = |i: usize, k: &mut [[F; 12]; 12]| {
            self.section_12::<F>(i, self.props[i].length, omega, tension_n, loss, motions, k)
                .ok_or_else(|| {
                    self.invalid_dyn(format!(
                        "section[{i}] is at a clamped-clamped resonance at omega = {omega} rad/s"
                    ))
                })
        };
        // at least one section (validated in Element::new)
        let fast = |out: &mut [[F; 12]; 12]| -> Result<(), DynamicsError> {
            section(0, out)?;
            for i in 1..self.props.len() {
                let mut k = [[F::zero(); 12]; 12];
                section(i, &mut k)?;
                *out = condense_series(out, &k).ok_or_else(|| {
                    self.invalid_dyn(format!(
                        "the element is at a clamped-clamped resonance at omega = {omega} rad/s"
                    ))
                })?;
            }
            Ok(())
        };
        if let Err(e) = fast(out) {
            // a section's (or a partial chain's) own clamped-clamped
            // resonance is a pole of its matrix but not of the element's:
            // condense all internal nodes at once instead
            *out = [[F::zero(); 12]; 12];
            if self
                .end_stiffness_pieces::<F>(omega, tension_n, loss, motions, out)
                .is_none()
            {
                return Err(e);
            }
        }
        // symmetrise rounding
        for r in 0..12 {
            for c in r + 1..12 {
                let v = (out[r][c] + out[c][r]).scale(0.5);
                out[r][c] = v;
                out[c][r] = v;
            }
        }
        Ok(())
    }
}

impl Element {
    /// The end stiffness where the sequential condensation fails although
    /// the element itself is not at a clamped-clamped frequency: at the
    /// own clamped-clamped resonance of one section (a pole of that
    /// section's matrix; the element's end stiffness is analytic there
    /// unless the whole element, ends clamped, resonates), or of a partial
    /// chain of sections. Each section is cut into the fewest of 1, 2, 3,
    /// 5, 7, 11, 13 equal pieces whose matrices exist at `omega` (a piece's
    /// clamped frequencies are different from the section's, as no common
    /// multiple of these counts divides the section's mode number up to
    /// 30 030), and all the internal nodes are condensed in one dense solve
    /// (the Schur complement D_ee - D_ei D_ii^-1 D_ie, exact). `None` if no
    /// cut works or D_ii is singular: the whole element resonates.
    fn end_stiffness_pieces<F: Field>(
        &self,
        omega: f64,
        tension_n: f64,
        loss: LossSelect,
        motions: [bool; 4],
        out: &mut [[F; 12]; 12],
    ) -> Option<()> {
        let mut pieces: Vec<[[F; 12]; 12]> = Vec::new();
        for (i, p) in self.props.iter().enumerate() {
            let mut found = false;
            for m in [1usize, 2, 3, 5, 7, 11, 13] {
                let mut k = [[F::zero(); 12]; 12];
                let piece = p.length / m as f64;
                if self
                    .section_12::<F>(i, piece, omega, tension_n, loss, motions, &mut k)
                    .is_some()
                {
                    pieces.extend(std::iter::repeat_n(k, m));
                    found = true;
                    break;
                }
            }
            if !found {
                return None;
            }
        }
        let np = pieces.len();
        if np == 1 {
            *out = pieces[0];
            return Some(());
        }
        // nodes 0 (top) .. np (bottom); internal node j at rows 6 (j - 1)
        let ni = 6 * (np - 1);
        let mut dii = vec![F::zero(); ni * ni];
        let mut die = vec![F::zero(); ni * 12];
        let mut dee = [[F::zero(); 12]; 12];
        // index of end DOF a (0..12) of piece p: Ok(external) or Err(internal)
        let at = |p: usize, a: usize| -> Result<usize, usize> {
            let node = if a < 6 { p } else { p + 1 };
            if node == 0 {
                Ok(a % 6)
            } else if node == np {
                Ok(6 + a % 6)
            } else {
                Err(6 * (node - 1) + a % 6)
            }
        };
        for (p, k) in pieces.iter().enumerate() {
            for a in 0..12 {
                for b in 0..12 {
                    match (at(p, a), at(p, b)) {
                        (Ok(x), Ok(y)) => dee[x][y] += k[a][b],
                        (Err(x), Err(y)) => dii[x * ni + y] += k[a][b],
                        (Err(x), Ok(y)) => die[x * 12 + y] += k[a][b],
                        // D_ei = D_ie^T: the piece matrices are symmetric
                        (Ok(_), Err(_)) => {}
                    }
                }
            }
        }
        let mut x = die.clone();
        if !crate::linalg::solve_dense(&mut dii, ni, &mut x, 12) {
            return None;
        }
        for r in 0..12 {
            for c in 0..12 {
                let mut acc = F::zero();
                for q in 0..ni {
                    acc += die[q * 12 + r] * x[q * 12 + c];
                }
                out[r][c] = dee[r][c] - acc;
            }
        }
        out.iter().flatten().all(|v| v.finite()).then_some(())
    }
}

/// Condense two 12 x 12 members in series (sharing the first's bottom and
/// the second's top node) onto the outer ends.
fn condense_series<F: Field>(a: &[[F; 12]; 12], b: &[[F; 12]; 12]) -> Option<[[F; 12]; 12]> {
    // M = A_bb + B_tt; X = M^{-1} [A_bt | B_tb]
    let mut m = vec![F::zero(); 36];
    let mut x = vec![F::zero(); 6 * 12];
    for r in 0..6 {
        for c in 0..6 {
            m[r * 6 + c] = a[6 + r][6 + c] + b[r][c];
            x[r * 12 + c] = a[6 + r][c];
            x[r * 12 + 6 + c] = b[r][6 + c];
        }
    }
    if !crate::linalg::solve_dense(&mut m, 6, &mut x, 12) {
        return None;
    }
    let mut out = [[F::zero(); 12]; 12];
    for r in 0..12 {
        for c in 0..12 {
            let mut v = F::zero();
            if r < 6 && c < 6 {
                v = a[r][c];
            } else if r >= 6 && c >= 6 {
                v = b[r][c];
            }
            // coupling to the middle node: row r couples via a[r][6+k] (r<6) or b[r][k] (r>=6)
            let mut acc = F::zero();
            for k in 0..6 {
                let rk = if r < 6 { a[r][6 + k] } else { b[r][k] };
                acc += rk * x[k * 12 + c];
            }
            out[r][c] = v - acc;
        }
    }
    Some(out)
}

impl EndStiffness for Element {
    fn name(&self) -> &str {
        &self.name
    }

    fn length(&self) -> f64 {
        self.total_length()
    }

    fn mass(&self) -> f64 {
        self.props.iter().map(|p| p.rho_l * p.length).sum()
    }

    fn end_dynamic_stiffness(
        &self,
        omega: f64,
        tension_n: f64,
        loss: LossSelect,
    ) -> Result<[[Complex64; 12]; 12], DynamicsError> {
        self.end_dynamic_stiffness_masked(omega, tension_n, loss, [true; 4])
    }

    /// Sections whose principal axes are x and y ([`Element::aligned`]):
    /// the groups BendX, BendY, Axial and Torsion decouple.
    fn motions_decouple(&self) -> bool {
        self.aligned()
    }

    fn reflection_symmetric(&self) -> bool {
        self.aligned()
    }

    fn end_dynamic_stiffness_masked(
        &self,
        omega: f64,
        tension_n: f64,
        loss: LossSelect,
        motions: [bool; 4],
    ) -> Result<[[Complex64; 12]; 12], DynamicsError> {
        let mut out = [[Complex64::new(0.0, 0.0); 12]; 12];
        if loss.any() {
            self.end_stiffness_into::<Complex64>(omega, tension_n, loss, motions, &mut out)?;
        } else {
            // loss-free: the same evaluation in real arithmetic (the mode
            // counts' case), about half the cost of complex numbers with
            // zero imaginary parts
            let mut re = [[0.0; 12]; 12];
            self.end_stiffness_into::<f64>(omega, tension_n, loss, motions, &mut re)?;
            for (o, r) in out.iter_mut().zip(&re) {
                for (z, v) in o.iter_mut().zip(r) {
                    z.re = *v;
                }
            }
        }
        // the placeholders of motions left out
        const MOTION_OF_DOF: [usize; 6] = [0, 1, 2, 1, 0, 3];
        for (d, m) in MOTION_OF_DOF.iter().enumerate() {
            if !motions[*m] {
                for e in [d, 6 + d] {
                    out[e] = [Complex64::new(0.0, 0.0); 12];
                    for row in out.iter_mut() {
                        row[e] = Complex64::new(0.0, 0.0);
                    }
                }
            }
        }
        Ok(out)
    }

    fn bulk_loss_angle(&self) -> Option<f64> {
        crate::material::loss::common_bulk_loss(self.sections.iter().map(|s| &s.material))
    }

    /// Turns [`Element::nonlinear_thermoelastic`] on (`Some`) or off
    /// (`None`) and caches the loss laws at the tension given.
    fn set_thermoelastic_stress(&mut self, tension_n: Option<f64>) {
        self.nonlinear_thermoelastic = tension_n.is_some();
        self.laws = self.loss_laws(self.loss, tension_n);
        self.laws_opts = self.loss;
        self.laws_tension = tension_n;
    }

    /// Every section stretched by `stretch`: lengths times it, linear
    /// density (and polar inertia per length) divided by it, moduli kept,
    /// the axial E A / L0 kept. Idempotent (from the unstretched sections).
    fn set_pose(&mut self, stretch: f64, _top_rotation: &[[f64; 3]; 3]) -> bool {
        self.props = self
            .sections
            .iter()
            .map(|s| {
                let mut p = s.props();
                p.length *= stretch;
                p.rho_l /= stretch;
                p.rho /= stretch;
                p.stretch = stretch;
                p
            })
            .collect();
        true
    }

    fn clamped_mode_loss(&self, omega: f64, tension_n: f64, motion: usize) -> Option<(f64, f64)> {
        let g = match (motion, self.aligned()) {
            (0, true) => Group::BendX,
            (1, true) => Group::BendY,
            (0 | 1, false) => Group::Coupled,
            (2, _) => Group::Axial,
            (3, _) => Group::Torsion,
            _ => return None,
        };
        if let Some(v) = self.uniform_clamped_mode_loss(g, omega, tension_n) {
            return Some(v);
        }
        let p = ElementProblem::new(
            self.clone(),
            tension_n,
            EndCondition::clamped(),
            EndCondition::clamped(),
        )
        .ok()?;
        let m = p.mode_at_frequency(g, omega).ok()?;
        Some((m.loss_angle, m.dilution))
    }

    fn clamped_count_estimate(&self, omega: f64, tension_n: f64) -> f64 {
        self.mode_count_estimate(omega, tension_n)
    }

    fn clamped_modes_below(&self, omega: f64, tension_n: f64) -> Result<usize, DynamicsError> {
        if !(omega.is_finite() && omega >= 0.0) {
            return Err(self.invalid_dyn(format!("omega = {omega} rad/s must be finite and >= 0")));
        }
        if omega == 0.0 {
            return Ok(0);
        }
        let prob = ProblemRef {
            element: self,
            tension: tension_n,
            top: EndCondition::clamped(),
            bottom: EndCondition::clamped(),
        };
        let mut n = 0;
        for &g in self.group_list() {
            n += self.clamped_group_count(&prob, g, omega)?;
        }
        Ok(n)
    }

    fn clamped_modes_below_by_motion(
        &self,
        omega: f64,
        tension_n: f64,
    ) -> Result<[usize; 4], DynamicsError> {
        if !(omega.is_finite() && omega >= 0.0) {
            return Err(self.invalid_dyn(format!("omega = {omega} rad/s must be finite and >= 0")));
        }
        let mut n = [0; 4];
        if omega == 0.0 {
            return Ok(n);
        }
        let prob = ProblemRef {
            element: self,
            tension: tension_n,
            top: EndCondition::clamped(),
            bottom: EndCondition::clamped(),
        };
        for &g in self.group_list() {
            let k = match g {
                Group::BendX | Group::Coupled => 0,
                Group::BendY => 1,
                Group::Axial => 2,
                Group::Torsion => 3,
            };
            n[k] += self.clamped_group_count(&prob, g, omega)?;
        }
        Ok(n)
    }
}

/// The condition at one end of an element problem (thesis Table 3.1,
/// Fig. 3.4): fixed translations and/or rotations, or a body of mass `mass`
/// and rotational inertia `inertia` on a spring `spring` (all translations)
/// and `rotational_spring` (all rotations) to ground. From the Lagrangian
/// the shear force at the end balances (k - M w^2) X and the bending moment
/// (k_r - J w^2) X' (docs/thesis-errata.md, sec. 3.2.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndCondition {
    /// translations fixed
    pub fixed_translation: bool,
    /// rotations fixed
    pub fixed_rotation: bool,
    /// end mass, kg
    pub mass: f64,
    /// end rotational inertia (about the horizontal axes and about z), kg m^2
    pub inertia: f64,
    /// translational spring to ground, N/m
    pub spring: f64,
    /// rotational spring to ground, N m/rad
    pub rotational_spring: f64,
}

impl EndCondition {
    /// Clamped: all displacements and rotations fixed.
    pub fn clamped() -> Self {
        EndCondition {
            fixed_translation: true,
            fixed_rotation: true,
            mass: 0.0,
            inertia: 0.0,
            spring: 0.0,
            rotational_spring: 0.0,
        }
    }
    /// Pinned: displacements fixed, rotations free.
    pub fn pinned() -> Self {
        EndCondition {
            fixed_rotation: false,
            ..Self::clamped()
        }
    }
    /// A body with mass, inertia and springs to ground.
    pub fn body(mass: f64, inertia: f64, spring: f64, rotational_spring: f64) -> Self {
        EndCondition {
            fixed_translation: false,
            fixed_rotation: false,
            mass,
            inertia,
            spring,
            rotational_spring,
        }
    }
    fn validate(&self, element: &str, which: &str) -> Result<(), ElementError> {
        for (f, v) in [
            ("mass", self.mass),
            ("inertia", self.inertia),
            ("spring", self.spring),
            ("rotational_spring", self.rotational_spring),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ElementError::Invalid {
                    element: element.into(),
                    field: format!("{which}.{f}"),
                    value: v,
                    reason: "must be finite and >= 0".into(),
                });
            }
        }
        Ok(())
    }
}

/// A single-element problem (thesis Table 3.1): an element under tension
/// with a condition at each end.
#[derive(Clone, Debug)]
pub struct ElementProblem {
    /// The element.
    pub element: Element,
    /// Static tension, N.
    pub tension: f64,
    /// Top end.
    pub top: EndCondition,
    /// Bottom end.
    pub bottom: EndCondition,
}

impl ElementProblem {
    /// A validated problem.
    pub fn new(
        element: Element,
        tension: f64,
        top: EndCondition,
        bottom: EndCondition,
    ) -> Result<Self, ElementError> {
        if !(tension.is_finite() && tension >= 0.0) {
            return Err(ElementError::Invalid {
                element: element.name.clone(),
                field: "tension".into(),
                value: tension,
                reason: "N: must be finite and >= 0 (give tension or load)".into(),
            });
        }
        top.validate(&element.name, "top")?;
        bottom.validate(&element.name, "bottom")?;
        Ok(ElementProblem {
            element,
            tension,
            top,
            bottom,
        })
    }

    /// Pieces per section for `group` for a search up to `omega_max`.
    pub fn pieces(&self, group: Group, omega_max: f64) -> Vec<usize> {
        (0..self.element.sections.len())
            .map(|i| self.element.pieces(i, group, self.tension, omega_max))
            .collect()
    }

    pub(crate) fn view(&self) -> ProblemRef<'_> {
        ProblemRef {
            element: &self.element,
            tension: self.tension,
            top: self.top,
            bottom: self.bottom,
        }
    }

    /// Pieces per section for the Wittrick-Williams count of `group` up to
    /// `omega_max` ([`Element::count_pieces`]: bending sections unsplit,
    /// their J0 in closed form).
    pub fn count_pieces(&self, group: Group, omega_max: f64) -> Vec<usize> {
        self.view().count_pieces(group, omega_max)
    }

    /// See [`ProblemRef::members_char`].
    pub(crate) fn members_char(&self, group: Group, omega: f64, pieces: &[usize]) -> (f64, f64) {
        self.view().members_char(group, omega, pieces)
    }

    /// The chain of `group` at `omega` with `pieces` per section.
    pub(crate) fn chain<F: Field>(
        &self,
        group: Group,
        omega: f64,
        pieces: &[usize],
        loss: LossSelect,
    ) -> Option<Chain<F>> {
        self.view().chain(group, omega, pieces, loss)
    }

    /// Wittrick-Williams count, see [`ProblemRef::count`].
    pub(crate) fn count(
        &self,
        group: Group,
        omega: f64,
        pieces: &[usize],
    ) -> Result<(usize, usize, Inertia), ElementError> {
        self.view().count(group, omega, pieces)
    }

    /// Number of natural frequencies of `group` below `omega` (rad/s).
    pub fn count_modes_below(&self, group: Group, omega: f64) -> Result<usize, ElementError> {
        let pieces = self.count_pieces(group, omega);
        Ok(self.count(group, omega, &pieces)?.0)
    }

    /// Exact complex compliance of the bottom (`bottom = true`) or top end
    /// of `group` at `omega`: the inverse of the dynamic stiffness condensed
    /// onto that end's free DOFs (group-local order), with the selected
    /// losses. Fixed DOFs give zero rows.
    pub fn end_compliance(
        &self,
        group: Group,
        omega: f64,
        bottom: bool,
        loss: LossSelect,
    ) -> Result<[[Complex64; MAXB]; MAXB], ElementError> {
        let pieces = self.pieces(group, omega.max(1e-9));
        let err = || {
            ElementError::Numerical {
            element: self.element.name.clone(),
            reason: format!(
                "end compliance is singular at omega = {omega} rad/s (from the element's values: {})",
                self.element.describe_inputs(self.tension)
            ),
        }
        };
        let ch = self
            .chain::<Complex64>(group, omega, &pieces, loss)
            .ok_or_else(err)?;
        let ch = if bottom { ch } else { ch.reversed() };
        let (s, n) = ch.condensed_bottom().ok_or_else(err)?;
        let act = ch.bottom_active;
        let mut a = vec![Complex64::new(0.0, 0.0); n * n];
        let mut id = vec![Complex64::new(0.0, 0.0); n * n];
        for r in 0..n {
            for c in 0..n {
                a[r * n + c] = s[r][c];
            }
            id[r * n + r] = Complex64::new(1.0, 0.0);
        }
        if n > 0 && !crate::linalg::solve_dense(&mut a, n, &mut id, n) {
            return Err(err());
        }
        let mut out = [[Complex64::new(0.0, 0.0); MAXB]; MAXB];
        for r in 0..n {
            for c in 0..n {
                out[act[r]][act[c]] = id[r * n + c];
            }
        }
        Ok(out)
    }
}

/// A borrowed element problem (no copy of the element), for counts.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ProblemRef<'a> {
    pub element: &'a Element,
    pub tension: f64,
    pub top: EndCondition,
    pub bottom: EndCondition,
}

impl ProblemRef<'_> {
    /// Pieces per section for the count of `group` up to `omega_max`
    /// ([`Element::count_pieces`]).
    pub fn count_pieces(&self, group: Group, omega_max: f64) -> Vec<usize> {
        (0..self.element.sections.len())
            .map(|i| self.element.count_pieces(i, group, self.tension, omega_max))
            .collect()
    }

    /// Sign and log |.| of the product over members of the scaled
    /// clamped-clamped characteristic functions
    /// ([`beam::beam_clamped_char`], per piece, to the power of the repeat)
    /// for bending groups: det D times it is analytic through the members'
    /// clamped-clamped frequencies (the poles of D). The sign is taken as
    /// (-1)^J0 (exact, from the closed-form count) rather than from the
    /// rounded value, which cancels at very low frequency. (1, 0) for axial
    /// and torsion and for sections outside the closed form (their pieces
    /// have no clamped-clamped frequency in range).
    pub(crate) fn members_char(&self, group: Group, omega: f64, pieces: &[usize]) -> (f64, f64) {
        let el = &self.element;
        let mut log = 0.0;
        let mut j0 = 0usize;
        if group.is_bending() {
            for (i, &m) in pieces.iter().enumerate() {
                if !el.closed_form_j0(i, group, self.tension) {
                    continue;
                }
                let l = el.props[i].length / m as f64;
                let (eis, n) = el.bending_eis(i, group);
                for &ei in &eis[..n] {
                    let rho = el.props[i].rho_l;
                    if let (Some(c), Some(k)) = (
                        beam::beam_clamped_char(ei, self.tension, rho, l, omega),
                        beam::beam_clamped_count(ei, self.tension, rho, l, omega),
                    ) {
                        log += m as f64 * c.abs().ln();
                        j0 += m * k;
                    }
                }
            }
        }
        (if j0 % 2 == 0 { 1.0 } else { -1.0 }, log)
    }

    fn end_block<F: Field>(&self, e: &EndCondition, group: Group, omega: f64) -> (Blk<F>, Active) {
        let mut b = zero_blk::<F>();
        let w2 = omega * omega;
        let mut act = Active::default();
        for &t in group.translations() {
            b[t][t] = F::re(e.spring - e.mass * w2);
            if !e.fixed_translation {
                act.push(t);
            }
        }
        for &r in group.rotations() {
            b[r][r] = F::re(e.rotational_spring - e.inertia * w2);
            if !e.fixed_rotation {
                act.push(r);
            }
        }
        act.sort_unstable();
        (b, act)
    }

    /// The chain of `group` at `omega` with `pieces` per section.
    pub(crate) fn chain<F: Field>(
        &self,
        group: Group,
        omega: f64,
        pieces: &[usize],
        loss: LossSelect,
    ) -> Option<Chain<F>> {
        let el = &self.element;
        let mut members = Vec::with_capacity(pieces.len());
        for (i, &m) in pieces.iter().enumerate() {
            let l = el.props[i].length / m as f64;
            members.push(el.member::<F>(i, group, l, omega, self.tension, loss, m)?);
        }
        let (top_add, top_active) = self.end_block::<F>(&self.top, group, omega);
        let (bottom_add, bottom_active) = self.end_block::<F>(&self.bottom, group, omega);
        Some(Chain {
            b: group.dofs(),
            members,
            top_add,
            bottom_add,
            top_active,
            bottom_active,
        })
    }

    /// Closed-form J0 of the members: rods and shafts exactly, bending
    /// sections by [`beam::beam_clamped_count`] where it applies (else their
    /// pieces are short enough to have none).
    pub(crate) fn j0(&self, group: Group, omega: f64, pieces: &[usize]) -> usize {
        let el = &self.element;
        match group {
            Group::BendX | Group::BendY | Group::Coupled => (0..el.props.len())
                .filter(|&i| el.closed_form_j0(i, group, self.tension))
                .map(|i| {
                    let m = pieces[i];
                    let l = el.props[i].length / m as f64;
                    let (eis, n) = el.bending_eis(i, group);
                    eis[..n]
                        .iter()
                        .map(|&ei| {
                            m * beam::beam_clamped_count(
                                ei,
                                self.tension,
                                el.props[i].rho_l,
                                l,
                                omega,
                            )
                            .unwrap_or(0)
                        })
                        .sum::<usize>()
                })
                .sum(),
            Group::Axial | Group::Torsion => (0..el.props.len())
                .map(|i| {
                    let m = pieces[i];
                    let (s, mu) = if group == Group::Axial {
                        el.axial_params::<f64>(i, omega, self.tension, LossSelect::NONE)
                    } else {
                        el.torsion_params::<f64>(i, omega, self.tension, LossSelect::NONE)
                    };
                    m * rod_clamped_count(s, mu, el.props[i].length / m as f64, omega)
                })
                .sum(),
        }
    }

    /// Wittrick-Williams count J(w) = J0(w) + s(D(w)) of natural frequencies
    /// of `group` strictly below `omega`, with the chain's inertia. Returns
    /// (J, J0, inertia). At an exact pole or singular pivot the frequency is
    /// nudged by a few ulps (the count is piecewise constant).
    pub(crate) fn count(
        &self,
        group: Group,
        omega: f64,
        pieces: &[usize],
    ) -> Result<(usize, usize, Inertia), ElementError> {
        let mut w = omega;
        for _ in 0..8 {
            if let Some(ch) = self.chain::<f64>(group, w, pieces, LossSelect::NONE) {
                if let Some(inr) = ch.inertia() {
                    let j0 = self.j0(group, w, pieces);
                    return Ok((j0 + inr.neg, j0, inr));
                }
            }
            w *= 1.0 + 4.0 * f64::EPSILON;
        }
        Err(ElementError::Numerical {
            element: self.element.name.clone(),
            reason: format!(
                "cannot evaluate the dynamic stiffness near omega = {omega} rad/s (from the element's values: {})",
                self.element.describe_inputs(self.tension)
            ),
        })
    }
}
