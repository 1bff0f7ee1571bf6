//! The massless wire of the lumped model (Barton's toolkit, thesis sec. 3.1).
//!
//! A chain of uniform sections with bending in both principal planes,
//! axial stretch and torsion, but no mass: its end stiffness is the exact
//! *static* (w -> 0) stiffness of a tensioned Euler-Bernoulli beam
//! (thesis eq. 3.1 without the inertia term), with complex moduli carrying
//! the loss angles of the selected mechanisms at the given frequency. It is
//! the quasi-static limit of the exact distributed-mass element: it has no
//! violin, bounce or torsion modes of its own (J0 = 0), and it gives the
//! pendulum, pitch, roll, yaw and bounce modes of a suspension to the order
//! of the wire mass over the body mass.
//!
//! ## One bending plane
//! With lambda = sqrt(EI/T) and phi = L/lambda, the static solution of
//! EI w'''' - T w'' = 0 spans 1, s, cosh(s/lambda), sinh(s/lambda). Its
//! stiffness for (w1, w1', w2, w2') (s from end 1 to end 2) is
//!
//! ```text
//!      [ k11  k12 -k11  k12 ]
//!  K = [ k12  k22 -k12  k24 ]      Delta = phi sinh(phi) - 2 (cosh(phi) - 1)
//!      [-k11 -k12  k11 -k12 ]      k11 = EI/L^3 phi^3 sinh(phi) / Delta
//!      [ k12  k24 -k12  k22 ]      k12 = EI/L^2 phi^2 (cosh(phi) - 1) / Delta
//!                                  k22 = EI/L phi (phi cosh(phi) - sinh(phi)) / Delta
//!                                  k24 = EI/L phi (sinh(phi) - phi) / Delta
//! ```
//!
//! (the beam-column stability functions in tension). Multiplying numerator
//! and denominator by 2 exp(-phi) writes everything in E = exp(-phi), which
//! cannot overflow for any phi (a 25 um ribbon has phi ~ 1500); for
//! |phi| < 0.1 a series in phi^2 avoids the cancellation in Delta. The
//! limits are the Euler-Bernoulli beam (12, 6L, 4L^2, 2L^2) EI/L^3 at T = 0
//! and the string T/L (1 + 2 lambda/L) for phi -> infinity.
//!
//! Axial: EA/L. Torsion: (GJ + T I_p/A)/L, the tension term being the
//! restoring torque of the tilted tension across the section (polar radius
//! of gyration squared I_p/A).

use crate::dynamics::{DynamicsError, EndStiffness, LossSelect};
use crate::material::loss::{LossBreakdown, LossLaw, LossOptions};
use crate::material::Material;
use crate::section::{BendDir, Motion, Profile};
use num_complex::Complex64;
use std::f64::consts::PI;

#[cfg(test)]
use crate::linalg::CMat;
use crate::linalg::Lu;

type C = Complex64;

/// A 12 x 12 end stiffness, row-major.
pub(crate) type M12 = [[C; 12]; 12];

const Z: C = C::new(0.0, 0.0);

/// One uniform section of a wire.
#[derive(Clone, Debug, PartialEq)]
pub struct WireSection {
    /// Length, m.
    pub length_m: f64,
    /// Cross-section.
    pub profile: Profile,
    /// Angle of the profile's local `a` axis (the thin direction of a
    /// ribbon) from the global x axis, about the vertical, rad. 0 is
    /// `thin_along = "x"`, pi/2 is `thin_along = "y"`.
    pub orientation_rad: f64,
    /// Material.
    pub material: Material,
}

impl WireSection {
    /// Linear mass density, kg/m.
    pub fn linear_density(&self) -> f64 {
        self.material.density_kg_m3 * self.profile.area()
    }
}

/// A massless wire: a chain of uniform sections, listed from the top end
/// down, seen through its exact static end stiffness.
#[derive(Clone, Debug)]
pub struct MasslessWire {
    name: String,
    sections: Vec<WireSection>,
    props: Vec<SectionProps>,
    loss_options: LossOptions,
    /// per section: the loss laws of bending along a, bending along b,
    /// stretch and torsion (the section's four loss channels)
    laws: Vec<[LossLaw; 4]>,
    /// The tension, N, whose section stresses set the thermoelastic
    /// strength (Cagnoli and Willems 2002); `None`: the linear strength.
    stress_tension: Option<f64>,
    /// The length between the end points over the sections' (unstretched)
    /// length: 1 until [`EndStiffness::set_pose`] re-linearises the wire
    /// about its stretched equilibrium.
    stretch: f64,
}

/// The motions of a section's loss channels, in channel order.
const CHANNEL_MOTIONS: [Motion; 4] = [
    Motion::Bending(BendDir::AcrossThickness),
    Motion::Bending(BendDir::AcrossWidth),
    Motion::Stretch,
    Motion::Torsion,
];

/// Geometric properties of a section, computed once (the rectangle's
/// torsion constant is a slowly converging series).
#[derive(Clone, Copy, Debug, PartialEq)]
struct SectionProps {
    area: f64,
    i_a: f64,
    i_b: f64,
    torsion_constant: f64,
    polar_moment: f64,
}

/// The loss angles of one section for each motion (sum over the selected
/// mechanisms; zero where the motion is not selected).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionLoss {
    /// bending with displacement along the local `a` axis
    pub bending_a: f64,
    /// bending with displacement along the local `b` axis
    pub bending_b: f64,
    /// axial stretch
    pub stretch: f64,
    /// torsion
    pub torsion: f64,
}

fn select(b: &LossBreakdown, loss: LossSelect) -> f64 {
    let mut phi = 0.0;
    if loss.bulk {
        phi += b.bulk;
    }
    if loss.surface {
        phi += b.surface;
    }
    if loss.thermoelastic {
        phi += b.thermoelastic;
    }
    phi
}

impl MasslessWire {
    /// A wire from its sections (top first).
    pub fn new(name: impl Into<String>, sections: Vec<WireSection>) -> Result<Self, DynamicsError> {
        let name = name.into();
        let bad = |reason: String| DynamicsError::Invalid {
            member: name.clone(),
            reason,
        };
        if sections.is_empty() {
            return Err(bad("a wire needs at least one section".into()));
        }
        for (i, s) in sections.iter().enumerate() {
            if !(s.length_m.is_finite() && s.length_m > 0.0) {
                return Err(bad(format!(
                    "section {}: length = {} m must be positive",
                    i + 1,
                    s.length_m
                )));
            }
            s.profile
                .validate()
                .map_err(|e| bad(format!("section {}: {e}", i + 1)))?;
            if !s.orientation_rad.is_finite() {
                return Err(bad(format!("section {}: orientation is not finite", i + 1)));
            }
        }
        let props = sections
            .iter()
            .map(|s| SectionProps {
                area: s.profile.area(),
                i_a: s.profile.second_moment(BendDir::AcrossThickness),
                i_b: s.profile.second_moment(BendDir::AcrossWidth),
                torsion_constant: s.profile.torsion_constant(),
                polar_moment: s.profile.polar_moment(),
            })
            .collect();
        let mut w = MasslessWire {
            name,
            sections,
            props,
            loss_options: LossOptions::default(),
            laws: Vec::new(),
            stress_tension: None,
            stretch: 1.0,
        };
        w.laws = w.loss_laws();
        Ok(w)
    }

    /// A uniform wire of one section.
    pub fn uniform(
        name: impl Into<String>,
        length_m: f64,
        profile: Profile,
        orientation_rad: f64,
        material: Material,
    ) -> Result<Self, DynamicsError> {
        Self::new(
            name,
            vec![WireSection {
                length_m,
                profile,
                orientation_rad,
                material,
            }],
        )
    }

    /// Use these options (element temperature, number of elements for the
    /// eq. 2.7 surface factor, nonlinear thermoelastic stress) for the loss.
    pub fn with_loss_options(mut self, opts: LossOptions) -> Self {
        self.loss_options = opts;
        self.laws = self.loss_laws();
        self
    }

    fn loss_laws(&self) -> Vec<[LossLaw; 4]> {
        self.sections
            .iter()
            .zip(&self.props)
            .map(|(s, p)| {
                let opts = LossOptions {
                    nonlinear_stress_pa: self
                        .stress_tension
                        .map(|t| t / p.area)
                        .or(self.loss_options.nonlinear_stress_pa),
                    ..self.loss_options
                };
                CHANNEL_MOTIONS.map(|m| LossLaw::new(&s.material, &s.profile, m, &opts))
            })
            .collect()
    }

    /// The sections, top first.
    pub fn sections(&self) -> &[WireSection] {
        &self.sections
    }

    /// The mass the wire would have (it is treated as massless), kg.
    pub fn physical_mass(&self) -> f64 {
        self.sections
            .iter()
            .map(|s| s.linear_density() * s.length_m)
            .sum()
    }

    /// Loss angles of section `i` at `frequency_hz` for the selection.
    pub fn section_loss(&self, i: usize, frequency_hz: f64, loss: LossSelect) -> SectionLoss {
        let mut phi = [0.0; 4];
        self.section_channels(i, frequency_hz, loss, &mut phi);
        SectionLoss {
            bending_a: phi[0],
            bending_b: phi[1],
            stretch: phi[2],
            torsion: phi[3],
        }
    }

    /// Section `i`'s four channel loss angles (bending a, bending b,
    /// stretch, torsion) at `frequency_hz`.
    fn section_channels(&self, i: usize, frequency_hz: f64, loss: LossSelect, out: &mut [f64]) {
        let f = frequency_hz.abs();
        let on = [loss.bending, loss.bending, loss.stretch, loss.torsion];
        for ((o, law), on) in out.iter_mut().zip(&self.laws[i]).zip(on) {
            *o = if on { select(&law.at(f), loss) } else { 0.0 };
        }
    }

    /// 12 x 12 static stiffness of section `i` in the member frame, with
    /// loss angles `phi` (bending a, bending b, stretch, torsion).
    fn section_stiffness(&self, i: usize, tension: f64, phi: &[f64]) -> M12 {
        let s = &self.sections[i];
        let phi = SectionLoss {
            bending_a: phi[0],
            bending_b: phi[1],
            stretch: phi[2],
            torsion: phi[3],
        };
        let e = s.material.youngs_modulus_pa;
        let g = s.material.shear_modulus_pa();
        let p = &self.props[i];
        // the stretched length (set_pose); the axial stiffness stays E A / L0
        let l = s.length_m * self.stretch;
        let ei_a = C::new(e * p.i_a, 0.0) * C::new(1.0, phi.bending_a);
        let ei_b = C::new(e * p.i_b, 0.0) * C::new(1.0, phi.bending_b);
        let ka = C::new(e * p.area / s.length_m, 0.0) * C::new(1.0, phi.stretch);
        let kt = C::new(g * p.torsion_constant / l, 0.0) * C::new(1.0, phi.torsion)
            + C::new(tension * p.polar_moment / p.area / l, 0.0);
        let mut k = [[Z; 12]; 12];
        // Plane x-z: w = ux, w' = ry. DOFs (bottom ux, bottom ry, top ux, top ry).
        let kb = tensioned_beam_stiffness(ei_a, tension, l);
        let idx_a = [(6, 1.0), (10, 1.0), (0, 1.0), (4, 1.0)];
        // Plane y-z: w = uy, w' = -rx.
        let kb2 = tensioned_beam_stiffness(ei_b, tension, l);
        let idx_b = [(7, 1.0), (9, -1.0), (1, 1.0), (3, -1.0)];
        for (kk, idx) in [(kb, idx_a), (kb2, idx_b)] {
            for (r, &(ir, sr)) in idx.iter().enumerate() {
                for (c, &(ic, sc)) in idx.iter().enumerate() {
                    k[ir][ic] += kk[r][c] * (sr * sc);
                }
            }
        }
        for (ia, ib, kv) in [(8, 2, ka), (11, 5, kt)] {
            k[ia][ia] += kv;
            k[ib][ib] += kv;
            k[ia][ib] -= kv;
            k[ib][ia] -= kv;
        }
        let a = s.orientation_rad;
        if a != 0.0 {
            let (sn, cs) = a.sin_cos();
            let r = [[cs, -sn, 0.0], [sn, cs, 0.0], [0.0, 0.0, 1.0]];
            k = rotate12(&k, &r);
        }
        k
    }
}

/// D' = T D T^T with T = blockdiag(R, R, R, R).
pub(crate) fn rotate12(d: &M12, r: &[[f64; 3]; 3]) -> M12 {
    let mut tmp = [[Z; 12]; 12];
    // tmp = T D
    for bi in 0..4 {
        for i in 0..3 {
            for j in 0..12 {
                let mut s = Z;
                for k in 0..3 {
                    s += r[i][k] * d[bi * 3 + k][j];
                }
                tmp[bi * 3 + i][j] = s;
            }
        }
    }
    let mut out = [[Z; 12]; 12];
    // out = tmp T^T: out[i][bj*3+j] = sum_k tmp[i][bj*3+k] r[j][k]
    for i in 0..12 {
        for bj in 0..4 {
            for j in 0..3 {
                let mut s = Z;
                for k in 0..3 {
                    s += tmp[i][bj * 3 + k] * r[j][k];
                }
                out[i][bj * 3 + j] = s;
            }
        }
    }
    out
}

/// Below this |phi| the stability functions are summed as a series.
const SERIES_BELOW: f64 = 0.1;

/// The stability functions (k11, k12, k22, k24) as a series in phi^2 to
/// phi^4 (truncation ~1e-11 at |phi| = 0.1).
fn beam_series(ei: C, phi2: C, l: f64) -> [C; 4] {
    let p2 = phi2;
    let p4 = phi2 * phi2;
    [
        ei / (l * l * l) * (12.0 + p2 * 1.2 - p4 / 700.0),
        ei / (l * l) * (6.0 + p2 * 0.1 - p4 / 1400.0),
        ei / l * (4.0 + p2 * (2.0 / 15.0) - p4 * (11.0 / 6300.0)),
        ei / l * (2.0 - p2 / 30.0 + p4 * (13.0 / 12600.0)),
    ]
}

/// Static stiffness of one bending plane of a tensioned Euler-Bernoulli
/// beam, DOFs (w1, w1', w2, w2') with s from end 1 to end 2 (see the module
/// documentation). `ei` may be complex (loss); `tension` >= 0.
pub fn tensioned_beam_stiffness(ei: C, tension: f64, length: f64) -> [[C; 4]; 4] {
    let l = length;
    let (k11, k12, k22, k24);
    // phi^2 = T L^2 / EI
    let phi2 = C::new(tension * l * l, 0.0) / ei;
    let phi = phi2.sqrt();
    if phi.norm() < SERIES_BELOW {
        [k11, k12, k22, k24] = beam_series(ei, phi2, l);
    } else {
        let one = C::new(1.0, 0.0);
        let e = (-phi).exp();
        let s = one - e * e; // 2 e^-phi sinh(phi)
        let c = one + e * e; // 2 e^-phi cosh(phi)
        let om = (one - e) * (one - e); // 2 e^-phi (cosh(phi) - 1)
        let delta = phi * s - om * 2.0;
        let t = C::new(tension, 0.0);
        k11 = t / l * phi * s / delta;
        k12 = t * om / delta;
        k22 = ei / l * phi * (phi * c - s) / delta;
        k24 = ei / l * phi * (s - e * phi * 2.0) / delta;
    }
    [
        [k11, k12, -k11, k12],
        [k12, k22, -k12, k24],
        [-k11, -k12, k11, -k12],
        [k12, k24, -k12, k22],
    ]
}

impl EndStiffness for MasslessWire {
    fn name(&self) -> &str {
        &self.name
    }

    fn length(&self) -> f64 {
        self.sections.iter().map(|s| s.length_m).sum::<f64>() * self.stretch
    }

    /// Sections stretched uniformly by `stretch` (the lengths scale, the
    /// moduli stay; E A / L0 axially); a wire has no direction to turn.
    fn set_pose(&mut self, stretch: f64, _top_rotation: &[[f64; 3]; 3]) -> bool {
        self.stretch = stretch;
        true
    }

    /// Zero: the wire is massless (see [`MasslessWire::physical_mass`]).
    fn mass(&self) -> f64 {
        0.0
    }

    /// Bending (both planes), stretch and torsion are separate terms of
    /// each section's stiffness; a section turned by a multiple of 90
    /// degrees (or isotropic) keeps the planes on the axes.
    fn motions_decouple(&self) -> bool {
        self.reflection_symmetric()
    }

    /// Round and tubular sections, and ribbons whose axes are x and y.
    fn reflection_symmetric(&self) -> bool {
        self.sections.iter().all(|s| {
            matches!(s.profile, Profile::Round { .. } | Profile::Tube { .. })
                || (2.0 * s.orientation_rad).sin().abs() < 1e-12
        })
    }

    fn bulk_loss_angle(&self) -> Option<f64> {
        crate::material::loss::common_bulk_loss(self.sections.iter().map(|s| &s.material))
    }

    /// The tension-dependent thermoelastic strength at `tension_n` (its
    /// loss angles do not depend on the tension otherwise, so the laws are
    /// fixed here, once), or the linear one.
    fn set_thermoelastic_stress(&mut self, tension_n: Option<f64>) {
        self.stress_tension = tension_n;
        self.laws = self.loss_laws();
    }

    fn end_dynamic_stiffness(
        &self,
        omega: f64,
        tension_n: f64,
        loss: LossSelect,
    ) -> Result<[[C; 12]; 12], DynamicsError> {
        let mut phi = vec![0.0; 4 * self.sections.len()];
        self.channel_loss_angles(omega, loss, &mut phi);
        self.stiffness_with_losses(tension_n, &phi)
    }

    /// Always 0: a massless wire has no modes of its own.
    fn clamped_modes_below(&self, _omega: f64, _tension_n: f64) -> Result<usize, DynamicsError> {
        Ok(0)
    }

    /// Four per section, top first: bending along a, bending along b,
    /// stretch, torsion.
    fn loss_channels(&self) -> Option<usize> {
        Some(4 * self.sections.len())
    }

    fn channel_loss_angles(&self, omega: f64, loss: LossSelect, out: &mut [f64]) {
        let f = omega / (2.0 * PI);
        for (i, o) in out.chunks_exact_mut(4).enumerate() {
            self.section_channels(i, f, loss, o);
        }
    }

    fn stiffness_with_losses(
        &self,
        tension_n: f64,
        phi: &[f64],
    ) -> Result<[[C; 12]; 12], DynamicsError> {
        if !(tension_n.is_finite() && tension_n >= 0.0) {
            return Err(DynamicsError::Invalid {
                member: self.name.clone(),
                reason: format!("tension = {tension_n} N must be zero or positive"),
            });
        }
        let mut k = self.section_stiffness(0, tension_n, &phi[0..4]);
        for i in 1..self.sections.len() {
            let s = self.section_stiffness(i, tension_n, &phi[4 * i..4 * i + 4]);
            k = chain(&k, &s).map_err(|_| DynamicsError::Invalid {
                member: self.name.clone(),
                reason: format!("interface {i} is singular (no stiffness between sections)"),
            })?;
        }
        Ok(k)
    }
}

/// Series connection: `upper` over (top, middle), `lower` over (middle,
/// bottom); the middle node is condensed out (static condensation).
fn chain(upper: &M12, lower: &M12) -> Result<M12, crate::linalg::Singular> {
    // K_mm = upper[bottom,bottom] + lower[top,top]
    let mut kmm = crate::linalg::CMat::zeros(6);
    for i in 0..6 {
        for j in 0..6 {
            kmm.a[i * 6 + j] = upper[6 + i][6 + j] + lower[i][j];
        }
    }
    // outer nodes o = (top of upper, bottom of lower); K_om
    let kom = |o: usize, m: usize| -> C {
        if o < 6 {
            upper[o][6 + m]
        } else {
            lower[o][m]
        }
    };
    let koo = |a: usize, b: usize| -> C {
        match (a < 6, b < 6) {
            (true, true) => upper[a][b],
            (false, false) => lower[a][b],
            _ => Z,
        }
    };
    let lu = Lu::new(kmm)?;
    // X = K_mm^-1 K_mo (columns: outer DOFs)
    let mut x = [[Z; 6]; 12];
    for (o, col) in x.iter_mut().enumerate() {
        let b: Vec<C> = (0..6).map(|m| kom(o, m)).collect(); // K_mo = K_om^T
        col.copy_from_slice(&lu.solve(&b));
    }
    let mut out = [[Z; 12]; 12];
    for a in 0..12 {
        for b in 0..12 {
            let mut s = koo(a, b);
            for m in 0..6 {
                s -= kom(a, m) * x[b][m];
            }
            out[a][b] = s;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::MaterialDb;

    fn re(m: &[[C; 4]; 4]) -> [[f64; 4]; 4] {
        let mut o = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                o[i][j] = m[i][j].re;
            }
        }
        o
    }

    /// Textbook sinh/cosh form, for moderate phi only.
    fn textbook(ei: f64, t: f64, l: f64) -> [f64; 4] {
        let phi = l * (t / ei).sqrt();
        let d = phi * phi.sinh() - 2.0 * (phi.cosh() - 1.0);
        [
            ei / l.powi(3) * phi.powi(3) * phi.sinh() / d,
            ei / l.powi(2) * phi.powi(2) * (phi.cosh() - 1.0) / d,
            ei / l * phi * (phi * phi.cosh() - phi.sinh()) / d,
            ei / l * phi * (phi.sinh() - phi) / d,
        ]
    }

    #[test]
    fn closed_form_matches_textbook_and_limits() {
        let (ei, l) = (2.0, 0.7);
        // (the textbook form loses digits in cosh(phi) - 1 for small phi)
        for t in [0.5, 10.0, 300.0] {
            let k = re(&tensioned_beam_stiffness(C::new(ei, 0.0), t, l));
            let r = textbook(ei, t, l);
            for (got, want) in [k[0][0], k[0][1], k[1][1], k[1][3]].iter().zip(r) {
                assert!((got / want - 1.0).abs() < 1e-9, "T={t}: {got} vs {want}");
            }
        }
        // T = 0: Euler-Bernoulli
        let k = re(&tensioned_beam_stiffness(C::new(ei, 0.0), 0.0, l));
        assert!((k[0][0] - 12.0 * ei / l.powi(3)).abs() < 1e-12 * k[0][0]);
        assert!((k[1][3] - 2.0 * ei / l).abs() < 1e-12);
        // series and closed form agree around the switch (this checks the
        // phi^4 coefficients: wrong ones would show at the 1e-6 level)
        for phi in [0.1, 0.15, 0.3] {
            let t = phi * phi * ei / (l * l);
            let closed = re(&tensioned_beam_stiffness(C::new(ei, 0.0), t, l));
            let ser = beam_series(C::new(ei, 0.0), C::new(phi * phi, 0.0), l);
            let tol = if phi > 0.2 {
                1e-7
            } else if phi > 0.12 {
                1e-9
            } else {
                1e-10
            };
            for (k, (i, j)) in [(0, 0), (0, 1), (1, 1), (1, 3)].iter().enumerate() {
                assert!(
                    (closed[*i][*j] / ser[k].re - 1.0).abs() < tol,
                    "phi {phi}: {i}{j}: {} vs {}",
                    closed[*i][*j],
                    ser[k].re
                );
            }
        }
        // string limit: huge phi, no overflow, k11 -> T/L (1 + 2 lambda/L)
        let (ei, t, l) = (4e-7, 10.0, 0.3);
        let k = re(&tensioned_beam_stiffness(C::new(ei, 0.0), t, l));
        let lam = (ei / t).sqrt();
        let s = t / l * (1.0 + 2.0 * lam / l);
        assert!((k[0][0] / s - 1.0).abs() < 1e-5, "{} vs {s}", k[0][0]);
        assert!(k.iter().flatten().all(|v| v.is_finite()));
    }

    #[test]
    fn stiffness_is_the_hessian_of_the_strain_energy() {
        // Exact static shape for given end values, energy by quadrature.
        let (ei, t, l) = (1.3, 7.0, 1.1);
        let k = re(&tensioned_beam_stiffness(C::new(ei, 0.0), t, l));
        let q = 1.0 / (ei / t).sqrt();
        let u = [0.3, -0.7, 0.2, 0.5];
        // w = a + b s + c cosh(q s) + d sinh(q s)
        let basis = |s: f64| {
            [
                [1.0, s, (q * s).cosh(), (q * s).sinh()],
                [0.0, 1.0, q * (q * s).sinh(), q * (q * s).cosh()],
            ]
        };
        let (b0, b1) = (basis(0.0), basis(l));
        let a = [b0[0], b0[1], b1[0], b1[1]];
        // solve a x = u (4x4 Gaussian elimination)
        let mut m = CMat::zeros(4);
        for i in 0..4 {
            for j in 0..4 {
                m.add(i, j, C::new(a[i][j], 0.0));
            }
        }
        let x = Lu::new(m)
            .unwrap()
            .solve(&u.map(|v| C::new(v, 0.0)))
            .iter()
            .map(|z| z.re)
            .collect::<Vec<_>>();
        let n = 20000;
        let h = l / n as f64;
        let mut energy = 0.0;
        for i in 0..=n {
            let s = i as f64 * h;
            let w1 = x[1] + q * (x[2] * (q * s).sinh() + x[3] * (q * s).cosh());
            let w2 = q * q * (x[2] * (q * s).cosh() + x[3] * (q * s).sinh());
            let f = 0.5 * (ei * w2 * w2 + t * w1 * w1);
            let wgt = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            energy += wgt * f * h / 3.0;
        }
        let mut quad = 0.0;
        for i in 0..4 {
            for j in 0..4 {
                quad += 0.5 * u[i] * k[i][j] * u[j];
            }
        }
        assert!((quad / energy - 1.0).abs() < 1e-9, "{quad} vs {energy}");
    }

    #[test]
    fn split_sections_change_nothing() {
        let db = MaterialDb::embedded();
        let nb = db.get("niobium").unwrap().clone();
        let p = Profile::Rectangle {
            thickness: 25e-6,
            width: 3e-3,
        };
        let one = MasslessWire::uniform("w", 0.3, p, 0.3, nb.clone()).unwrap();
        let sec = |l| WireSection {
            length_m: l,
            profile: p,
            orientation_rad: 0.3,
            material: nb.clone(),
        };
        let three = MasslessWire::new("w3", vec![sec(0.1), sec(0.15), sec(0.05)]).unwrap();
        for loss in [LossSelect::NONE, LossSelect::ALL] {
            let a = one.end_dynamic_stiffness(100.0, 10.3, loss).unwrap();
            let b = three.end_dynamic_stiffness(100.0, 10.3, loss).unwrap();
            let scale = a.iter().flatten().map(|z| z.norm()).fold(0.0, f64::max);
            for i in 0..12 {
                for j in 0..12 {
                    assert!(
                        (a[i][j] - b[i][j]).norm() < 1e-9 * scale,
                        "{i},{j}: {} vs {}",
                        a[i][j],
                        b[i][j]
                    );
                    assert!((a[i][j] - a[j][i]).norm() < 1e-12 * scale);
                }
            }
        }
        assert_eq!(one.clamped_modes_below(1e6, 10.0).unwrap(), 0);
        assert!((one.length() - 0.3).abs() < 1e-15);
    }

    #[test]
    fn axial_torsion_and_loss() {
        let db = MaterialDb::embedded();
        let nb = db.get("niobium").unwrap().clone();
        let p = Profile::Round { radius: 1e-4 };
        let w = MasslessWire::uniform("w", 0.5, p, 0.0, nb.clone()).unwrap();
        let d = w
            .end_dynamic_stiffness(0.0, 20.0, LossSelect::NONE)
            .unwrap();
        let ka = nb.youngs_modulus_pa * p.area() / 0.5;
        assert!((d[2][2].re / ka - 1.0).abs() < 1e-14);
        assert!((d[2][8].re / -ka - 1.0).abs() < 1e-14);
        let kt = (nb.shear_modulus_pa() * p.torsion_constant()
            + 20.0 * p.polar_moment() / p.area())
            / 0.5;
        assert!((d[5][5].re / kt - 1.0).abs() < 1e-14);
        assert!(d.iter().flatten().all(|z| z.im == 0.0));
        // stretch loss only: Im(k_axial) = phi_stretch k_axial, no bending loss
        let sel = LossSelect {
            bending: false,
            torsion: false,
            ..LossSelect::ALL
        };
        let d = w.end_dynamic_stiffness(2.0 * PI * 10.0, 20.0, sel).unwrap();
        let phi = w.section_loss(0, 10.0, sel).stretch;
        assert!(phi > 0.0);
        assert!((d[2][2].im / (phi * ka) - 1.0).abs() < 1e-12);
        assert_eq!(d[0][0].im, 0.0);
        assert!(w.end_dynamic_stiffness(0.0, -1.0, sel).is_err());
    }
}
