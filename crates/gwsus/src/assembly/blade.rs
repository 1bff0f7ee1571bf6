//! Blade springs: a massless vertical spring with loss in series with a
//! member, at the member's top end (the cantilever blades of an aLIGO quad
//! from which the wires of each stage hang).
//!
//! The blade tip is an internal node between the attachment point on the
//! body above and the top of the wire. The blade is stiff in every
//! direction but the vertical (z, V), so the internal node carries a single
//! degree of freedom, the vertical displacement `q` of the wire's top end.
//! With the member's end stiffness `D_w` (12 x 12, top z at index 2) and the
//! blade stiffness `k_b (1 + i phi_b)` between the attachment's z and `q`,
//! the extended 13 x 13 system is condensed exactly at every frequency
//! (static condensation, Guyan's reduction without approximation because the
//! internal node is massless):
//!
//! ```text
//! D = D_ee - d_eq d_qe / d_qq,   d_qq = k_b + D_w[2][2],
//! d_eq = -k_b (e = top z),  D_w[e][2] (any other end DOF e)
//! ```
//!
//! where `D_ee` is `D_w` with `k_b` added to its top-z diagonal. The
//! Wittrick-Williams count of the member with its 12 end DOFs clamped
//! becomes the member's own clamped count (q clamped too) plus the sign
//! count of the condensed pivot: one more natural frequency below w when the
//! loss-free `d_qq(w)` is negative (Wittrick and Williams 1971, the J0 of a
//! substructure with condensed internal freedoms).
//!
//! The blade's loss angle is either a given constant or, after pygwinc's
//! `bladeTELoss` (gwinc/suspension.py), the bulk loss of the blade material
//! plus the thermoelastic Debye peak of a plate of the blade's thickness
//! bending across it (thesis eqs. 2.8-2.10: tau = rho C t^2 / (pi^2 kappa),
//! Delta = E alpha^2 T / (rho C)).

use crate::dynamics::{DynamicsError, EndStiffness, LossSelect};
use crate::material::loss::{LossLaw, LossOptions};
use crate::material::Material;
use crate::section::{BendDir, Motion, Profile};
use crate::units::{Length, Stiffness};
use num_complex::Complex64;
use serde::Deserialize;
use std::f64::consts::PI;

type C = Complex64;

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
}

impl BladeSpec {
    /// The typed description (SI values) of this file entry.
    pub fn desc(&self) -> crate::assembly::builder::BladeDesc {
        crate::assembly::builder::BladeDesc {
            stiffness_n_per_m: self.stiffness.si,
            loss: self.loss,
            material: self.material.clone(),
            thickness_m: self.thickness.map(|t| t.si),
        }
    }
}

/// How a blade dissipates.
#[derive(Clone, Debug, PartialEq)]
pub enum BladeLoss {
    /// A constant loss angle (counted as bulk loss).
    Constant(f64),
    /// Bulk loss of the material plus the thermoelastic loss of a plate of
    /// thickness `thickness_m` at `temperature_k`.
    Material {
        /// blade material
        material: Material,
        /// thickness, m
        thickness_m: f64,
        /// temperature for the thermoelastic strength, K
        temperature_k: f64,
    },
}

/// A massless blade spring: vertical stiffness and loss.
#[derive(Clone, Debug, PartialEq)]
pub struct Blade {
    /// Vertical stiffness, N/m.
    pub stiffness_n_per_m: f64,
    /// Loss model.
    pub loss: BladeLoss,
}

impl Blade {
    /// Resolve a spec; `material` looks a material name up (the caller's
    /// database at its temperature). Errors are `(sub-field, message)`.
    pub fn from_spec(
        spec: &BladeSpec,
        temperature_k: f64,
        material: impl Fn(&str) -> Result<Material, String>,
    ) -> Result<Blade, (String, String)> {
        spec.desc().resolve(temperature_k, material)
    }

    /// Loss angle at angular frequency `omega` with the selected mechanisms
    /// (a blade bends, but its bending moves the wire vertically: it counts
    /// as `stretch` motion).
    pub fn loss_angle(&self, omega: f64, sel: LossSelect) -> f64 {
        Self::angle_of(&self.law(), omega, sel)
    }

    /// The blade's loss law: a constant angle as bulk loss, or the
    /// material's bulk loss plus the thermoelastic loss of a plate bent
    /// across its thickness (pygwinc bladeTELoss: no stress term, the
    /// blade's static stress is bending; no surface loss).
    pub fn law(&self) -> LossLaw {
        match &self.loss {
            BladeLoss::Constant(phi) => LossLaw {
                bulk: *phi,
                surface: 0.0,
                thermoelastic_strength: 0.0,
                thermoelastic_tau_s: 0.0,
            },
            BladeLoss::Material {
                material,
                thickness_m,
                temperature_k,
            } => {
                let plate = Profile::Rectangle {
                    thickness: *thickness_m,
                    width: 1.0,
                };
                let opts = LossOptions {
                    temperature_k: Some(*temperature_k),
                    ..LossOptions::default()
                };
                LossLaw {
                    surface: 0.0,
                    ..LossLaw::new(
                        material,
                        &plate,
                        Motion::Bending(BendDir::AcrossThickness),
                        &opts,
                    )
                }
            }
        }
    }

    /// The loss angle of `law` at `omega` with the selection.
    fn angle_of(law: &LossLaw, omega: f64, sel: LossSelect) -> f64 {
        if !sel.stretch {
            return 0.0;
        }
        let mut phi = 0.0;
        if sel.bulk {
            phi += law.bulk;
        }
        if sel.thermoelastic {
            phi += law.thermoelastic(omega / (2.0 * PI));
        }
        phi
    }

    /// Complex stiffness `k (1 + i phi(w))`, N/m.
    pub fn stiffness(&self, omega: f64, sel: LossSelect) -> C {
        let k = self.stiffness_n_per_m;
        C::new(k, k * self.loss_angle(omega, sel))
    }
}

/// A member with a blade at its top end: the member's end stiffness with the
/// blade's internal node condensed (module documentation).
pub struct BladedMember {
    inner: Box<dyn EndStiffness + Send + Sync>,
    blade: Blade,
    /// the blade's loss law, computed once
    law: LossLaw,
}

impl BladedMember {
    /// Put `blade` between the member's top end and the point it hangs from.
    pub fn new(inner: Box<dyn EndStiffness + Send + Sync>, blade: Blade) -> BladedMember {
        let law = blade.law();
        BladedMember { inner, blade, law }
    }

    /// The blade.
    pub fn blade(&self) -> &Blade {
        &self.blade
    }

    /// The blade (complex stiffness `kb`) in series with the member's top
    /// end (end stiffness `dw`): the internal node condensed. `None` if
    /// the condensed pivot vanishes.
    fn condense(dw: [[C; 12]; 12], kb: C) -> Option<[[C; 12]; 12]> {
        let dqq = kb + dw[TOP_Z][TOP_Z];
        if dqq.norm() == 0.0 {
            return None;
        }
        // coupling of each external DOF to the internal node q
        let mut deq = [C::new(0.0, 0.0); 12];
        for (e, v) in deq.iter_mut().enumerate() {
            *v = if e == TOP_Z { -kb } else { dw[e][TOP_Z] };
        }
        let mut out = dw;
        // the member's top z is now the internal node: its own couplings
        // move to q; the external top z only sees the blade
        for e in 0..12 {
            out[TOP_Z][e] = C::new(0.0, 0.0);
            out[e][TOP_Z] = C::new(0.0, 0.0);
        }
        out[TOP_Z][TOP_Z] = kb;
        for i in 0..12 {
            for j in 0..12 {
                out[i][j] -= deq[i] * deq[j] / dqq;
            }
        }
        Some(out)
    }

    fn singular(&self, omega: Option<f64>) -> DynamicsError {
        let at = omega.map_or(String::new(), |w| format!(" at {} Hz", w / (2.0 * PI)));
        DynamicsError::Invalid {
            member: self.name().to_string(),
            reason: format!("blade and member in series are singular{at}"),
        }
    }

    /// The loss-free condensed pivot `d_qq = k_b + D_w[2][2]` at `omega`,
    /// from the member's stretch alone (the only motion `D_w[2][2]` holds,
    /// so the member's bending and torsion poles do not enter).
    ///
    /// At a clamped-clamped stretch frequency w_c of the member, where
    /// `D_w` cannot be evaluated, the value is the limit from below, minus
    /// infinity: `D_w[2][2]` decreases with w between its poles (d D /
    /// d(w^2) is minus a kinetic-energy form) and has a pole at every
    /// clamped stretch mode, as such a mode has a nonzero end force (u = 0
    /// and EA u' = 0 at the top would make it vanish identically). This
    /// matches the member's own count, which counts strictly below w.
    fn pivot(&self, omega: f64, tension_n: f64) -> Result<f64, DynamicsError> {
        match self.inner.end_dynamic_stiffness_masked(
            omega,
            tension_n,
            LossSelect::NONE,
            [false, false, true, false],
        ) {
            Ok(d) if d[2][2].re.is_finite() => Ok(self.blade.stiffness_n_per_m + d[2][2].re),
            Ok(_) => Ok(f64::NEG_INFINITY),
            // a genuine error (bad input) shows in the member's own count,
            // evaluated before the pivot; here only the pole is left
            Err(_) if omega.is_finite() && omega > 0.0 => Ok(f64::NEG_INFINITY),
            Err(e) => Err(e),
        }
    }
}

/// Index of the top end's vertical displacement in the 12 end DOFs.
const TOP_Z: usize = 2;

impl EndStiffness for BladedMember {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn length(&self) -> f64 {
        self.inner.length()
    }

    fn mass(&self) -> f64 {
        self.inner.mass()
    }

    fn end_dynamic_stiffness(
        &self,
        omega: f64,
        tension_n: f64,
        loss: LossSelect,
    ) -> Result<[[C; 12]; 12], DynamicsError> {
        self.end_dynamic_stiffness_masked(omega, tension_n, loss, [true; 4])
    }

    /// The blade acts along the member's axis: the member decides.
    fn reflection_symmetric(&self) -> bool {
        self.inner.reflection_symmetric()
    }

    fn end_dynamic_stiffness_masked(
        &self,
        omega: f64,
        tension_n: f64,
        loss: LossSelect,
        motions: [bool; 4],
    ) -> Result<[[C; 12]; 12], DynamicsError> {
        if !motions[2] {
            // the blade is in series with the stretch alone
            return self
                .inner
                .end_dynamic_stiffness_masked(omega, tension_n, loss, motions);
        }
        let dw = self
            .inner
            .end_dynamic_stiffness_masked(omega, tension_n, loss, motions)?;
        let k = self.blade.stiffness_n_per_m;
        let phi = Blade::angle_of(&self.law, omega, loss);
        Self::condense(dw, C::new(k, k * phi)).ok_or_else(|| self.singular(Some(omega)))
    }

    /// The member's channels, then the blade's.
    fn loss_channels(&self) -> Option<usize> {
        Some(self.inner.loss_channels()? + 1)
    }

    fn channel_loss_angles(&self, omega: f64, loss: LossSelect, out: &mut [f64]) {
        let (member, blade) = out.split_at_mut(out.len() - 1);
        self.inner.channel_loss_angles(omega, loss, member);
        blade[0] = Blade::angle_of(&self.law, omega, loss);
    }

    fn stiffness_with_losses(
        &self,
        tension_n: f64,
        phi: &[f64],
    ) -> Result<[[C; 12]; 12], DynamicsError> {
        let (member, blade) = phi.split_at(phi.len() - 1);
        let dw = self.inner.stiffness_with_losses(tension_n, member)?;
        let k = self.blade.stiffness_n_per_m;
        Self::condense(dw, C::new(k, k * blade[0])).ok_or_else(|| self.singular(None))
    }

    /// The member's estimate and the condensed node's one freedom.
    fn clamped_count_estimate(&self, omega: f64, tension_n: f64) -> f64 {
        self.inner.clamped_count_estimate(omega, tension_n) + 1.0
    }

    fn clamped_modes_below(&self, omega: f64, tension_n: f64) -> Result<usize, DynamicsError> {
        let n = self.inner.clamped_modes_below(omega, tension_n)?;
        Ok(n + usize::from(self.pivot(omega, tension_n)? < 0.0))
    }

    fn clamped_modes_below_by_motion(
        &self,
        omega: f64,
        tension_n: f64,
    ) -> Result<[usize; 4], DynamicsError> {
        let mut n = self.inner.clamped_modes_below_by_motion(omega, tension_n)?;
        // the condensed node moves the member vertically: axial
        n[2] += usize::from(self.pivot(omega, tension_n)? < 0.0);
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assembly::wire::{MasslessWire, WireSection};
    use crate::material::MaterialDb;

    fn wire() -> MasslessWire {
        let m = MaterialDb::embedded().get("steel-c85").unwrap().clone();
        MasslessWire::new(
            "w",
            vec![WireSection {
                length_m: 0.3,
                profile: Profile::Round { radius: 3e-4 },
                orientation_rad: 0.0,
                material: m,
            }],
        )
        .unwrap()
    }

    #[test]
    fn axial_stiffness_is_the_series_combination() {
        // k_axial of the wire alone from its end stiffness, then with a
        // blade: 1/k = 1/k_w + 1/k_b, top and bottom z equal and opposite.
        let w = wire();
        let d = w.end_dynamic_stiffness(0.0, 50.0, LossSelect::ALL).unwrap();
        let kw = d[8][8];
        let kb = 4000.0;
        let blade = Blade {
            stiffness_n_per_m: kb,
            loss: BladeLoss::Constant(1e-4),
        };
        let bm = BladedMember::new(Box::new(wire()), blade);
        let d2 = bm
            .end_dynamic_stiffness(0.0, 50.0, LossSelect::ALL)
            .unwrap();
        let want = C::new(kb, kb * 1e-4) * kw / (C::new(kb, kb * 1e-4) + kw);
        for (i, j, s) in [(2, 2, 1.0), (8, 8, 1.0), (2, 8, -1.0), (8, 2, -1.0)] {
            let got = d2[i][j];
            assert!(
                (got - s * want).norm() < 1e-9 * want.norm(),
                "{i},{j}: {got} vs {want}"
            );
        }
        // horizontal motion is untouched by the blade
        assert!((d2[0][0] - d[0][0]).norm() < 1e-12 * d[0][0].norm());
        // the condensed matrix stays symmetric
        for i in 0..12 {
            for j in 0..12 {
                assert!((d2[i][j] - d2[j][i]).norm() <= 1e-9 * (1.0 + d2[i][j].norm()));
            }
        }
    }

    #[test]
    fn blade_material_loss_is_bulk_plus_debye_peak() {
        // maraging steel blade 4.2 mm thick at 290 K (pygwinc aLIGO values):
        // tau = rho C t^2 / (pi^2 K), Delta = E alpha^2 T / (rho C).
        let mut m = MaterialDb::embedded().get("steel-c85").unwrap().clone();
        m.density_kg_m3 = 7800.0;
        m.specific_heat_j_per_kg_k = 460.0;
        m.thermal_conductivity_w_per_m_k = 20.0;
        m.thermal_expansion_per_k = 11e-6;
        m.youngs_modulus_pa = 187e9;
        m.loss_bulk = 1e-4;
        let (t, temp) = (4.2e-3, 290.0);
        let b = Blade {
            stiffness_n_per_m: 5200.0,
            loss: BladeLoss::Material {
                material: m,
                thickness_m: t,
                temperature_k: temp,
            },
        };
        let tau = 7800.0 * 460.0 * t * t / (PI * PI * 20.0);
        let delta = 187e9 * 11e-6 * 11e-6 * temp / (7800.0 * 460.0);
        for f in [1.0, 10.0, 100.0] {
            let w = 2.0 * PI * f;
            let want = 1e-4 + delta * w * tau / (1.0 + (w * tau).powi(2));
            let got = b.loss_angle(w, LossSelect::ALL);
            assert!((got / want - 1.0).abs() < 1e-12, "{f}: {got} vs {want}");
        }
        assert_eq!(b.loss_angle(10.0, LossSelect::NONE), 0.0);
    }

    #[test]
    fn bad_blade_specs_name_the_field() {
        let spec = |s: &str| -> BladeSpec { toml::from_str(s).unwrap() };
        let mat = |_: &str| -> Result<Material, String> { Err("unknown material".into()) };
        let e = Blade::from_spec(&spec("stiffness = -1"), 300.0, mat).unwrap_err();
        assert_eq!(e.0, "stiffness");
        let e = Blade::from_spec(
            &spec("stiffness = \"3000 N/m\"\nmaterial = \"x\""),
            300.0,
            mat,
        )
        .unwrap_err();
        assert_eq!(e.0, "thickness");
        let e = Blade::from_spec(
            &spec("stiffness = 1\nloss = 1e-4\nmaterial = \"x\""),
            300.0,
            mat,
        )
        .unwrap_err();
        assert_eq!(e.0, "loss");
    }
}
