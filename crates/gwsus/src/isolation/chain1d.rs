//! A 1-D cascaded-stage suspension (a quad pendulum reduced to its
//! longitudinal and vertical motions), with the complex wire stiffnesses of
//! pygwinc's `suspQuad` (gwinc/suspension.py, after Cagnoli, Casey and
//! Gonzalez), for the test-mass force-to-displacement transfer functions and
//! the suspension thermal noise.
//!
//! Stage `j` (0 at the top) is a mass `m_j` hanging from the stage above (or
//! ground) by `N_j` wires of length `L_j` under the weight `M_j g` of
//! everything below. Its longitudinal (x, L) spring is
//!
//! - lumped: `k_h = (M_j g / L_j) (1 + i phi_h / n_dil)` (pendulum
//!   stiffness, thesis eq. 2.14; the loss diluted by `n_dil = L / d_bend`,
//!   `d_bend = sqrt(E I / T)`, or a given dilution factor, thesis eq. 2.15);
//! - continuum (violin modes): Gonzalez's end stiffness of a tensioned
//!   beam with complex modulus, `k_h = N T k (cos kL + k d sin kL) /
//!   (sin kL - 2 k d cos kL)`, `k = w sqrt(rho A / T)`, `d = sqrt(E(1+i phi) I
//!   / T)` (G. Gonzalez, Class. Quantum Grav. 17, 4409 (2000), eq. 9 with
//!   k_e = 1/d, as pygwinc's `continuumWireKh`).
//!
//! The wire loss `phi_h` is bulk + surface (Gretarsson's dissipation depth,
//! mu = 2 for bending, thesis eqs. 2.5-2.7) + thermoelastic (thesis eq. 2.8
//! with the stress-dependent strength of Cagnoli and Willems 2002), all at
//! the wire end (the tapered fibre's end radius, which sets bending).
//!
//! The vertical (z, V) spring is the blade `k_b (1 + i phi_b)` in series
//! with the wires' axial stiffness `N E (1 + i phi_v) A / L` (lumped; pygwinc
//! neglects the wire for the upper stages: `wire_vertical = false`) or the
//! continuum axial stiffness `N E A k / tan(kL)`, `k = w sqrt(rho / E)`
//! (bounce modes; a tapered fibre is three such pieces in series).
//!
//! Loads are applied at the test mass (the last stage). Per frequency the
//! chain is solved from the top down in O(stages): the stiffness seen
//! upward from stage j is `S_j = k_j Z_{j-1} / (k_j + Z_{j-1})` with
//! `Z_j = S_j - m_j w^2` (`Z_{-1}` infinite: ground), so `x/F = 1 / Z_last`.
//! The elongation of each spring under a unit force is then recovered from
//! the bottom up, and the thermal noise is the fluctuation-dissipation
//! sum over springs (thesis eq. 2.11 generalised to per-stage temperature):
//!
//! `S_x = (4 k_B / w) sum_j T_j [Im k_hj |u_hj|^2 + theta^2 Im k_vj |u_vj|^2]`
//!
//! with `theta` the vertical-to-beam coupling angle (thesis sec. 2.5; with
//! uniform temperature the horizontal sum is exactly `4 k_B T |Im(x/F)| / w`).
//!
//! Speed (docs/performance.md, "1-D chain"): everything frequency
//! independent about a stage is computed once per call; frequencies are
//! evaluated four at a time, step by step, so that the serial divisions of
//! one frequency's sweep overlap with the others'; long frequency vectors
//! are split into chunks for rayon that write their share of the outputs in
//! place. Every frequency goes through the same operations whatever the
//! block, chunk or thread count, so results do not depend on them.
//!
//! Where this differs from pygwinc: pygwinc computes each joint's noise with
//! only that joint's loss on; here all losses are on at once (the two agree
//! to first order in the loss angles). The continuum stage's end stiffness
//! is its driving-point stiffness used as a two-terminal spring (as in
//! pygwinc); the 6-DOF model uses the full two-port.

// `!(x > 0.0)` is deliberate: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::assembly::blade::Blade;
use crate::assembly::builder::BladeDesc;
use crate::constants::{G_N, K_B};
use crate::dynamics::LossSelect;
use crate::material::loss::{surface_loss, thermoelastic_strength, thermoelastic_tau};
use crate::material::{Material, MaterialDb};
use crate::section::{BendDir, Motion, Profile};
use num_complex::Complex64;
use serde::Serialize;
use std::array::from_fn;
use std::f64::consts::PI;

type C = Complex64;

/// Error building or evaluating a chain; `field` names the file field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChainError {
    /// A value is invalid.
    #[error("{field}: {reason}")]
    Invalid {
        /// the field (`stage.tm.radius`)
        field: String,
        /// what is wrong
        reason: String,
    },
    /// The file does not parse.
    #[error("chain file: {0}")]
    Parse(String),
}

/// A [`ChainError::Invalid`] naming `field`.
pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> ChainError {
    ChainError::Invalid {
        field: field.into(),
        reason: reason.into(),
    }
}

/// One resolved stage.
#[derive(Clone, Debug, PartialEq)]
pub struct Stage {
    /// Name.
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Wire length, m.
    pub length_m: f64,
    /// Number of wires.
    pub n_wires: usize,
    /// Wire material.
    pub material: Material,
    /// Wire radius (middle), m.
    pub radius_m: f64,
    /// Taper: (end radius, end length), m.
    pub taper: Option<(f64, f64)>,
    /// Ribbons instead of round wires: (width, thickness), m; they bend
    /// across their thickness.
    pub ribbon: Option<(f64, f64)>,
    /// Dilution factor override.
    pub dilution: Option<f64>,
    /// Blade.
    pub blade: Option<Blade>,
    /// Temperature, K.
    pub temperature_k: f64,
    /// Continuum (distributed-mass) wire model.
    pub continuum: bool,
    /// Wire axial compliance in the lumped vertical spring.
    pub wire_vertical: bool,
    /// Stress-dependent thermoelastic strength.
    pub te_stress: bool,
    /// Tension per wire, N (from the load below).
    pub tension_n: f64,
}

/// A resolved 1-D chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain1d {
    /// Name.
    pub name: String,
    /// Vertical-to-beam coupling angle, rad.
    pub theta: f64,
    /// Stages, top first.
    pub stages: Vec<Stage>,
}

/// One stage of a 1-D chain as a designer describes it, in SI values
/// (what a `[[stage]]` of a chain file gives; [`Chain1dBuilder::stage`]).
#[derive(Clone, Debug, PartialEq)]
pub struct StageDesc {
    /// Name (error messages say `stage.NAME.FIELD`).
    pub name: String,
    /// Mass of the stage's body, kg.
    pub mass_kg: f64,
    /// Wire length (the pendulum length), m.
    pub length_m: f64,
    /// Number of wires, 1 to 10000.
    pub wires: usize,
    /// Wire material (a name in the builder's database).
    pub material: String,
    /// Wire radius (a tapered fibre's middle radius), m.
    pub radius_m: f64,
    /// Tapered fibre ends: (end radius, length of each end), m.
    pub taper: Option<(f64, f64)>,
    /// Ribbons of (width, thickness), m, bending across their thickness,
    /// instead of round wires (`radius_m` is then not used).
    pub ribbon: Option<(f64, f64)>,
    /// Dilution factor of the horizontal loss (`None`: `L / d_bend`).
    pub dilution: Option<f64>,
    /// Blade spring at the top of the wires (vertical, in series; a 1-D
    /// chain's blades have no tip direction or stiffness across).
    pub blade: Option<BladeDesc>,
    /// Temperature, K (`None`: the chain's).
    pub temperature_k: Option<f64>,
    /// The continuum wire model (violin and bounce modes) instead of the
    /// lumped one.
    pub continuum: bool,
    /// The wires' axial compliance in a lumped stage's vertical spring
    /// (pygwinc's upper stages use the blade alone: `false`).
    pub wire_vertical: bool,
}

impl StageDesc {
    /// A lumped stage of `wires` round wires of `material`, radius
    /// `radius_m`, length `length_m`, carrying a body of `mass_kg`; no
    /// taper, blade or dilution override, at the chain's temperature.
    #[must_use]
    pub fn new(
        name: &str,
        mass_kg: f64,
        length_m: f64,
        wires: usize,
        material: &str,
        radius_m: f64,
    ) -> StageDesc {
        StageDesc {
            name: name.to_string(),
            mass_kg,
            length_m,
            wires,
            material: material.to_string(),
            radius_m,
            taper: None,
            ribbon: None,
            dilution: None,
            blade: None,
            temperature_k: None,
            continuum: false,
            wire_vertical: true,
        }
    }

    /// Tapered fibre ends of radius `radius_m`, each `length_m` long.
    #[must_use]
    pub fn taper(mut self, radius_m: f64, length_m: f64) -> StageDesc {
        self.taper = Some((radius_m, length_m));
        self
    }

    /// Ribbons of `width_m` by `thickness_m` instead of round wires
    /// (pygwinc's `FiberType: Ribbon`): area `w t`, second moment `w t^3 /
    /// 12`, the ribbon's surface factor and thermoelastic time (thesis eqs.
    /// 2.6-2.7 and 2.10, as pygwinc's `wireGeometry` and `wireTELoss`).
    #[must_use]
    pub fn ribbon(mut self, width_m: f64, thickness_m: f64) -> StageDesc {
        self.ribbon = Some((width_m, thickness_m));
        self
    }

    /// A blade spring above the wires.
    #[must_use]
    pub fn blade(mut self, blade: BladeDesc) -> StageDesc {
        self.blade = Some(blade);
        self
    }

    /// The continuum (violin and bounce) wire model.
    #[must_use]
    pub fn continuum(mut self) -> StageDesc {
        self.continuum = true;
        self
    }

    /// Leave the wires' axial compliance out of the lumped vertical spring.
    #[must_use]
    pub fn without_wire_vertical(mut self) -> StageDesc {
        self.wire_vertical = false;
        self
    }

    /// The stage's own temperature, K.
    #[must_use]
    pub fn temperature(mut self, temperature_k: f64) -> StageDesc {
        self.temperature_k = Some(temperature_k);
        self
    }

    /// A given dilution factor of the horizontal loss.
    #[must_use]
    pub fn dilution(mut self, dilution: f64) -> StageDesc {
        self.dilution = Some(dilution);
        self
    }
}

/// Typed builder of a [`Chain1d`]: stages top first, materials from a
/// database (the embedded one unless [`Chain1dBuilder::materials`] gives
/// another). The chain file loader ([`crate::model::chain`]) calls it, so a
/// chain built in code and one loaded from a file are the same chain, and
/// errors name the field as the file spells it (`stage.tm.radius`,
/// `chain.gravity`).
///
/// ```
/// use gwsus::isolation::chain1d::{Chain1d, StageDesc};
///
/// // One 40 kg test mass on four 0.6 m fused-silica fibres of 200 um radius.
/// let chain = Chain1d::builder("single")
///     .stage(StageDesc::new("tm", 40.0, 0.6, 4, "fused-silica", 200e-6))
///     .build()
///     .unwrap();
/// // the lumped pendulum: x/F -> -1/(m w^2) far above sqrt(g/L) / 2 pi = 0.64 Hz
/// let r = chain.response(&[100.0]).unwrap();
/// let w = 2.0 * std::f64::consts::PI * 100.0;
/// assert!((r.h_tf[0].re * 40.0 * w * w + 1.0).abs() < 1e-3);
/// ```
#[derive(Clone, Debug)]
pub struct Chain1dBuilder {
    name: String,
    temperature_k: f64,
    gravity: f64,
    vh_coupling: f64,
    te_stress: bool,
    /// `None`: the embedded database, parsed only when the chain is built
    /// without another (parsing it took most of a small chain's build).
    materials: Option<MaterialDb>,
    stages: Vec<StageDesc>,
}

impl Chain1d {
    /// A builder for a chain named `name`: 300 K, standard gravity, no
    /// vertical-to-beam coupling, the stress-dependent thermoelastic
    /// strength, the embedded material database.
    pub fn builder(name: &str) -> Chain1dBuilder {
        Chain1dBuilder {
            name: name.to_string(),
            temperature_k: 300.0,
            gravity: G_N,
            vh_coupling: 0.0,
            te_stress: true,
            materials: None,
            stages: Vec::new(),
        }
    }
}

impl Chain1dBuilder {
    /// The temperature of every stage without its own, K.
    #[must_use]
    pub fn temperature(mut self, temperature_k: f64) -> Self {
        self.temperature_k = temperature_k;
        self
    }

    /// Gravity, m/s^2.
    #[must_use]
    pub fn gravity(mut self, g: f64) -> Self {
        self.gravity = g;
        self
    }

    /// Vertical-to-beam coupling angle theta, rad (-0.1 to 0.1).
    #[must_use]
    pub fn vh_coupling(mut self, theta: f64) -> Self {
        self.vh_coupling = theta;
        self
    }

    /// The wires' thermoelastic strength: stress-dependent (`true`, Cagnoli
    /// and Willems 2002, as pygwinc) or linear (thesis eq. 2.9).
    #[must_use]
    pub fn stress_thermoelastic(mut self, stress: bool) -> Self {
        self.te_stress = stress;
        self
    }

    /// The material database the stages' names are looked up in.
    #[must_use]
    pub fn materials(mut self, db: MaterialDb) -> Self {
        self.materials = Some(db);
        self
    }

    /// Add a stage below the ones already added.
    #[must_use]
    pub fn stage(mut self, stage: StageDesc) -> Self {
        self.stages.push(stage);
        self
    }

    /// Check every value, resolve the materials at each stage's temperature
    /// and the tensions from the loads below.
    pub fn build(self) -> Result<Chain1d, ChainError> {
        let embedded;
        let db = match &self.materials {
            Some(db) => db,
            None => {
                embedded = MaterialDb::embedded();
                &embedded
            }
        };
        let t0 = self.temperature_k;
        let g = self.gravity;
        let theta = self.vh_coupling;
        if !(t0.is_finite() && t0 > 0.0) {
            return Err(invalid(
                "chain.temperature",
                format!("{t0} K: must be positive"),
            ));
        }
        // a coupling angle, rad: the small-angle form holds to 0.1 rad
        // (pygwinc's is 1e-3); 1e300 overflowed the noise to infinity
        if !(theta.is_finite() && theta.abs() <= 0.1) {
            return Err(invalid(
                "chain.vh_coupling",
                format!("{theta}: must be -0.1 to 0.1 rad (a small angle)"),
            ));
        }
        // the pendulum restoring force needs gravity pointing down: 0 or a
        // negative value gave NaN transfer functions
        if !(g.is_finite() && g > 0.0) {
            return Err(invalid(
                "chain.gravity",
                format!("{g} m/s^2: must be positive (9.80665 on Earth)"),
            ));
        }
        if self.stages.is_empty() {
            return Err(invalid("stage", "a chain needs at least one stage"));
        }
        let lookup = |name: &str, t: f64| -> Result<Material, String> {
            db.get_at(name, t).cloned().map_err(|e| match e {
                // the temperature is at fault, not the material (issue 15
                // item 5): say which one set it
                crate::material::MaterialError::NotAtTemperature { .. } => format!(
                    "{e}; set chain.temperature (default 300 K) or the stage's temperature to a tabulated one"
                ),
                e => e.to_string(),
            })
        };
        let mut stages = Vec::new();
        for (i, s) in self.stages.iter().enumerate() {
            let f = |x: &str| format!("stage.{}.{x}", s.name);
            let temperature_k = s.temperature_k.unwrap_or(t0);
            let radius = match s.ribbon {
                // a ribbon's size is its width and thickness
                Some((w, _)) => ("ribbon.width", w),
                None => ("radius", s.radius_m),
            };
            let positive = [
                ("mass", s.mass_kg),
                ("length", s.length_m),
                radius,
                ("ribbon.thickness", s.ribbon.map_or(1.0, |r| r.1)),
                ("temperature", temperature_k),
            ];
            for (k, v) in positive {
                if !(v.is_finite() && v > 0.0) {
                    return Err(invalid(f(k), format!("{v}: must be positive")));
                }
            }
            if s.wires == 0 {
                return Err(invalid(f("wires"), "must be at least 1"));
            }
            let material =
                lookup(&s.material, temperature_k).map_err(|e| invalid(f("material"), e))?;
            if let Some((radius, length)) = s.taper {
                if s.ribbon.is_some() {
                    return Err(invalid(
                        f("taper"),
                        "a stage has either ribbons or tapered round fibres, not both",
                    ));
                }
                if !(radius > 0.0) {
                    return Err(invalid(f("taper.radius"), "must be positive"));
                }
                if !(length > 0.0 && 2.0 * length < s.length_m) {
                    return Err(invalid(
                        f("taper.length"),
                        "must be positive and less than half the fibre length",
                    ));
                }
            }
            if let Some(d) = s.dilution {
                if !(d.is_finite() && d > 0.0) {
                    return Err(invalid(f("dilution"), format!("{d}: must be positive")));
                }
            }
            let blade = match &s.blade {
                None => None,
                // the chain is 1-D: its blades act along the vertical alone
                Some(b) if b.direction.is_some() || b.across_stiffness_n_per_m.is_some() => {
                    let sub = if b.direction.is_some() {
                        "direction"
                    } else {
                        "across_stiffness"
                    };
                    return Err(invalid(
                        f(&format!("blade.{sub}")),
                        "a 1-D chain's blades are vertical: give the tip direction and the stiffness across it in a 6-DOF assembly file",
                    ));
                }
                Some(b) => Some(
                    b.resolve(temperature_k, |m| lookup(m, temperature_k))
                        .map_err(|(sub, msg)| invalid(f(&format!("blade.{sub}")), msg))?,
                ),
            };
            if !s.continuum && !s.wire_vertical && blade.is_none() {
                return Err(invalid(
                    f("wire_vertical"),
                    "without the wire and without a blade the stage has no vertical spring",
                ));
            }
            let load: f64 = self.stages[i..].iter().map(|t| t.mass_kg).sum();
            stages.push(Stage {
                name: s.name.clone(),
                mass_kg: s.mass_kg,
                length_m: s.length_m,
                n_wires: s.wires,
                material,
                radius_m: s.radius_m,
                taper: s.taper,
                ribbon: s.ribbon,
                dilution: s.dilution,
                blade,
                temperature_k,
                continuum: s.continuum,
                wire_vertical: s.wire_vertical,
                te_stress: self.te_stress,
                tension_n: load * g / s.wires as f64,
            });
        }
        Ok(Chain1d {
            name: self.name,
            theta,
            stages,
        })
    }
}

/// The chain's outputs on a frequency vector.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ChainResponse {
    /// Frequencies, Hz.
    pub freq_hz: Vec<f64>,
    /// Longitudinal force on the test mass -> its longitudinal displacement, m/N.
    #[cfg_attr(feature = "schema", schemars(with = "Vec<[f64; 2]>"))]
    pub h_tf: Vec<C>,
    /// Vertical force on the test mass -> its vertical displacement, m/N.
    #[cfg_attr(feature = "schema", schemars(with = "Vec<[f64; 2]>"))]
    pub v_tf: Vec<C>,
    /// Thermal noise PSD at the test mass along the beam, m^2/Hz.
    pub noise: Vec<f64>,
    /// Its horizontal part per stage (`[stage][freq]`), m^2/Hz.
    pub noise_h: Vec<Vec<f64>>,
    /// Its vertical part per stage (theta^2 included), m^2/Hz.
    pub noise_v: Vec<Vec<f64>>,
}

/// A loss angle `constant + Delta w tau / (1 + (w tau)^2)`: frequency-
/// independent mechanisms plus one thermoelastic Debye peak (thesis eq. 2.8).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct LossCurve {
    /// Bulk (+ surface) part.
    pub constant: f64,
    /// Thermoelastic strength Delta.
    pub delta: f64,
    /// Thermoelastic relaxation time tau, s.
    pub tau: f64,
}

impl LossCurve {
    /// The loss angle at angular frequency `omega`.
    #[inline]
    pub fn at(&self, omega: f64) -> f64 {
        let wt = omega * self.tau;
        self.constant + self.delta * wt / (1.0 + wt * wt)
    }
}

impl Stage {
    /// Cross-section of the middle of the wire.
    fn mid_profile(&self) -> Profile {
        match self.ribbon {
            Some((width, thickness)) => Profile::Rectangle { thickness, width },
            None => Profile::Round {
                radius: self.radius_m,
            },
        }
    }

    /// Cross-section at the wire ends (bending and its loss happen there):
    /// a tapered fibre's end radius.
    fn end_profile(&self) -> Profile {
        match self.taper {
            Some((radius, _)) => Profile::Round { radius },
            None => self.mid_profile(),
        }
    }

    /// Horizontal (bending) loss of the wires with the selected mechanisms:
    /// bulk + surface + thermoelastic at the end radius.
    pub fn bending_loss_curve(&self, sel: LossSelect) -> LossCurve {
        if !sel.bending {
            return LossCurve::default();
        }
        let end = self.end_profile();
        let motion = Motion::Bending(BendDir::AcrossThickness);
        let mut c = LossCurve::default();
        if sel.bulk {
            c.constant += self.material.loss_bulk;
        }
        if sel.surface {
            // the ribbon factor depends on the number of ribbons (thesis eq.
            // 2.7, pygwinc's mu_h); a round wire's is 2 whatever their number
            c.constant += surface_loss(&self.material, &end, motion, self.n_wires);
        }
        if sel.thermoelastic {
            let stress = self.te_stress.then(|| self.tension_n / end.area());
            c.delta = thermoelastic_strength(&self.material, self.temperature_k, stress);
            c.tau = thermoelastic_tau(&self.material, &end, motion).unwrap_or(0.0);
        }
        c
    }

    /// Horizontal (bending) loss angle at `omega` (all of
    /// [`bending_loss_curve`](Stage::bending_loss_curve)).
    pub fn bending_loss(&self, omega: f64, sel: LossSelect) -> f64 {
        self.bending_loss_curve(sel).at(omega)
    }

    /// Axial (stretch) loss angle: bulk + surface of the middle section.
    pub fn stretch_loss(&self, sel: LossSelect) -> f64 {
        if !sel.stretch {
            return 0.0;
        }
        let mid = self.mid_profile();
        let mut phi = 0.0;
        if sel.bulk {
            phi += self.material.loss_bulk;
        }
        if sel.surface {
            phi += surface_loss(&self.material, &mid, Motion::Stretch, 1);
        }
        phi
    }

    /// Bending length `d = sqrt(E I / T)` at the wire end, m.
    pub fn bending_length(&self) -> f64 {
        let i = self.end_profile().second_moment(BendDir::AcrossThickness);
        (self.material.youngs_modulus_pa * i / self.tension_n).sqrt()
    }

    /// Dilution factor of the horizontal loss.
    pub fn dilution_factor(&self) -> f64 {
        self.dilution
            .unwrap_or_else(|| self.length_m / self.bending_length())
    }

    /// Everything frequency-independent about the stage's springs, with the
    /// selected loss mechanisms.
    fn prepare(&self, sel: LossSelect) -> Prepared {
        let n = self.n_wires as f64;
        let t = self.tension_n;
        let m = &self.material;
        let horizontal = if self.continuum {
            HorizontalSpring::Continuum {
                nt: n * t,
                slowness: match self.ribbon {
                    // the round form as written before ribbons (same rounding)
                    None => (m.density_kg_m3 * PI * self.radius_m.powi(2) / t).sqrt(),
                    Some((w, th)) => (m.density_kg_m3 * w * th / t).sqrt(),
                },
                bending_length: self.bending_length(),
                length: self.length_m,
            }
        } else {
            let k0 = n * t / self.length_m;
            HorizontalSpring::Lumped {
                k0,
                k0_diluted: k0 / self.dilution_factor(),
            }
        };
        let e = m.youngs_modulus_pa;
        let y = C::new(e, e * self.stretch_loss(sel));
        let area = |r: f64| PI * r * r;
        let a_mid = self.mid_profile().area();
        // a tapered fibre: middle piece and two end pieces in series
        let (mid, ends) = match self.taper {
            None => ((a_mid, self.length_m), None),
            Some((re, le)) => ((a_mid, self.length_m - 2.0 * le), Some((area(re), le))),
        };
        let blade = self
            .blade
            .as_ref()
            .map(|b| (b.stiffness_n_per_m, blade_curve(b, sel)));
        let wire = if self.continuum {
            Some(VerticalWire::Continuum {
                ny: n * y,
                slowness: (m.density_kg_m3 / y).sqrt(),
                mid,
                ends,
            })
        } else if self.wire_vertical || blade.is_none() {
            // axial compliance L / (N E (1 + i phi_v) A) of each piece
            let piece = |(a, len): (f64, f64)| len / (n * a * y);
            let c = piece(mid) + ends.map_or(C::new(0.0, 0.0), |e| 2.0 * piece(e));
            Some(VerticalWire::Lumped(recip(c)))
        } else {
            None
        };
        Prepared {
            mass: self.mass_kg,
            temperature: self.temperature_k,
            h_loss: self.bending_loss_curve(sel),
            horizontal,
            wire,
            blade,
        }
    }

    /// Horizontal complex stiffness of the stage's wires, N/m.
    pub fn horizontal_stiffness(&self, omega: f64, sel: LossSelect) -> C {
        self.prepare(sel).horizontal(&[omega])[0]
    }

    /// Vertical complex stiffness: blade in series with the wires, N/m.
    pub fn vertical_stiffness(&self, omega: f64, sel: LossSelect) -> C {
        self.prepare(sel).vertical(&[omega])[0]
    }
}

/// A stage's horizontal spring without its loss angle.
#[derive(Clone, Copy, Debug)]
enum HorizontalSpring {
    /// `k_h = k0 (1 + i phi / n_dil)`, `k0 = N T / L` (thesis eqs.
    /// 2.14-2.15); holds `k0` and `k0 / n_dil`.
    Lumped { k0: f64, k0_diluted: f64 },
    /// Gonzalez 2000 eq. 9: `N T`, `sqrt(rho A / T)` (the wave number per
    /// unit angular frequency), the loss-free bending length
    /// `sqrt(E I / T)` at the end radius, and the length.
    Continuum {
        nt: f64,
        slowness: f64,
        bending_length: f64,
        length: f64,
    },
}

/// A stage's wires in the vertical direction.
#[derive(Clone, Copy, Debug)]
enum VerticalWire {
    /// Massless: the frequency-independent `N E (1 + i phi_v) A / L` (a
    /// tapered fibre's pieces in series).
    Lumped(C),
    /// Bounce modes (pygwinc `continuumWireKv`): each piece is
    /// `N E (1 + i phi_v) A k / tan(k L)`, `k = w sqrt(rho / E (1 + i
    /// phi_v))`. Holds `N E (1 + i phi_v)`, `sqrt(rho / E (1 + i phi_v))`,
    /// the middle piece and the two ends of a tapered fibre as (area,
    /// length).
    Continuum {
        ny: C,
        slowness: C,
        mid: (f64, f64),
        ends: Option<(f64, f64)>,
    },
}

/// Everything frequency-independent about one stage, for the fast loop.
#[derive(Clone, Debug)]
struct Prepared {
    mass: f64,
    temperature: f64,
    h_loss: LossCurve,
    horizontal: HorizontalSpring,
    /// `None`: the blade alone (pygwinc's upper stages)
    wire: Option<VerticalWire>,
    /// stiffness, N/m, and loss
    blade: Option<(f64, LossCurve)>,
}

impl Prepared {
    /// Horizontal complex stiffness at each angular frequency of `w`. The
    /// frequencies go through each step together, so that the latencies of
    /// the divisions, square roots and library calls of different
    /// frequencies overlap.
    #[inline]
    fn horizontal<const B: usize>(&self, w: &[f64; B]) -> [C; B] {
        let phi = w.map(|w| self.h_loss.at(w));
        match self.horizontal {
            HorizontalSpring::Lumped { k0, k0_diluted } => phi.map(|p| C::new(k0, k0_diluted * p)),
            HorizontalSpring::Continuum {
                nt,
                slowness,
                bending_length,
                length,
            } => {
                // Gonzalez 2000 eq. 9 (pygwinc continuumWireKh):
                // N T k (cos kL + k d sin kL) / (sin kL - 2 k d cos kL),
                // d = sqrt(E (1 + i phi) I / T)
                let k = w.map(|w| slowness * w);
                let dk: [C; B] = from_fn(|b| bending_length * sqrt_1_i(phi[b]) * k[b]);
                let sc = k.map(|k| (k * length).sin_cos());
                from_fn(|b| {
                    let (s, c) = sc[b];
                    nt * k[b] * (c + dk[b] * s) * recip(s - 2.0 * dk[b] * c)
                })
            }
        }
    }

    /// Vertical complex stiffness at each angular frequency of `w`: the
    /// wires in series with the blade, `k_w k_b / (k_w + k_b)`, evaluated as
    /// `k_b n / (k_b d + n)` from the wire's stiffness as a fraction `n / d`
    /// (one division).
    #[inline]
    fn vertical<const B: usize>(&self, w: &[f64; B]) -> [C; B] {
        let blade = self
            .blade
            .map(|(k, curve)| w.map(|w| C::new(k, k * curve.at(w))));
        let (num, den): ([C; B], [C; B]) = match self.wire {
            None => return blade.expect("prepare keeps the wire when there is no blade"),
            Some(VerticalWire::Lumped(k)) => ([k; B], [C::new(1.0, 0.0); B]),
            Some(VerticalWire::Continuum {
                ny,
                slowness,
                mid,
                ends,
            }) => {
                // 1 / k_w = sum over pieces of tan(k L) / (N E A k), with
                // tan(k L) = p / q (tan_frac) and the fractions added
                // without dividing
                let k = w.map(|w| slowness * w);
                let piece = |(a, len): (f64, f64)| {
                    k.map(|k| {
                        let (p, q) = tan_frac(k * len);
                        (p, q * a)
                    })
                };
                let mut sum = piece(mid);
                if let Some(e) = ends {
                    let end = piece(e);
                    for ((n, d), (pe, qe)) in sum.iter_mut().zip(end) {
                        (*n, *d) = (*n * qe + 2.0 * pe * *d, *d * qe);
                    }
                }
                let mut frac = (from_fn(|b| ny * k[b] * sum[b].1), sum.map(|s| s.0));
                // the static limit of the continuum is the lumped spring
                for b in (0..B).filter(|&b| w[b] == 0.0) {
                    let c = mid.1 / mid.0 + ends.map_or(0.0, |(a, len)| 2.0 * len / a);
                    (frac.0[b], frac.1[b]) = (ny, C::new(c, 0.0));
                }
                frac
            }
        };
        match blade {
            Some(kb) => from_fn(|b| kb[b] * num[b] * recip(kb[b] * den[b] + num[b])),
            None => from_fn(|b| num[b] * recip(den[b])),
        }
    }
}

/// tan(a + i b) = (tan a + i tanh b) / (1 - i tan a tanh b), exact, with
/// two real functions instead of the four of the generic complex tangent,
/// as the fraction (numerator, denominator); the denominator's real part is
/// 1, so it is never singular.
#[inline]
fn tan_frac(z: C) -> (C, C) {
    let (t, h) = (z.re.tan(), tanh(z.im));
    (C::new(t, h), C::new(1.0, -t * h))
}

/// `tanh x`; for `|x| < 1e-3` (the imaginary part of a wave number times a
/// length is the loss angle's order) its series `x - x^3 / 3 + 2 x^5 / 15`,
/// whose omitted `17 x^7 / 315` is below 1e-19 of the result, instead of
/// the library call.
#[inline]
fn tanh(x: f64) -> f64 {
    if x.abs() < 1e-3 {
        let x2 = x * x;
        x * (1.0 - x2 * (1.0 / 3.0 - x2 * (2.0 / 15.0)))
    } else {
        x.tanh()
    }
}

/// [`tan_frac`] divided out (for the tests).
#[cfg(test)]
fn tan_c(z: C) -> C {
    let (p, q) = tan_frac(z);
    p * recip(q)
}
/// A blade's loss as a [`LossCurve`] (checked against
/// [`Blade::loss_angle`] in the tests).
fn blade_curve(b: &Blade, sel: LossSelect) -> LossCurve {
    let c = |w: f64| b.loss_angle(w, sel);
    match &b.loss {
        crate::assembly::blade::BladeLoss::Constant(_) => LossCurve {
            constant: c(1.0),
            ..LossCurve::default()
        },
        crate::assembly::blade::BladeLoss::Material {
            material,
            thickness_m,
            temperature_k,
        } => {
            let plate = Profile::Rectangle {
                thickness: *thickness_m,
                width: 1.0,
            };
            let te = sel.stretch && sel.thermoelastic;
            LossCurve {
                constant: if sel.stretch && sel.bulk {
                    material.loss_bulk
                } else {
                    0.0
                },
                delta: if te {
                    thermoelastic_strength(material, *temperature_k, None)
                } else {
                    0.0
                },
                tau: thermoelastic_tau(material, &plate, Motion::Bending(BendDir::AcrossThickness))
                    .unwrap_or(0.0),
            }
        }
    }
}

/// `1 / z` with one real division.
#[inline]
fn recip(z: C) -> C {
    let s = 1.0 / z.norm_sqr();
    C::new(z.re * s, -z.im * s)
}

/// `sqrt(1 + i phi)` for real `phi`, principal branch, without the polar
/// form: re = sqrt((|z| + 1) / 2), im = phi / (2 re); `|z| = sqrt(1 +
/// phi^2)` directly (a loss angle cannot overflow it; `hypot` is a slow
/// library call). For `|phi| < 1e-4` (every wire loss angle) the series
/// `re = 1 + phi^2 / 8`, `im = phi / 2 - phi^3 / 16`, whose omitted terms
/// (`5 phi^4 / 128`, `7 phi^5 / 256`) are below 1e-17 of the result.
#[inline]
fn sqrt_1_i(phi: f64) -> C {
    if phi.abs() < 1e-4 {
        let p2 = phi * phi;
        return C::new(1.0 + p2 / 8.0, phi * (0.5 - p2 / 16.0));
    }
    let re = (((1.0 + phi * phi).sqrt() + 1.0) / 2.0).sqrt();
    C::new(re, phi / (2.0 * re))
}

/// Frequencies evaluated side by side. One chain solve is a serial chain of
/// dependent divisions (each stage waits for the one above), which leaves
/// the floating-point units mostly idle; `BLOCK` independent frequencies
/// interleaved stage by stage keep them busy.
const BLOCK: usize = 4;

/// Frequencies per parallel (rayon) task: whole blocks, enough work per
/// task that scheduling is negligible.
const CHUNK: usize = 768;

/// Solve one direction for a block of frequencies: springs `k[j][b]` (top
/// first), masses `m`, `w2[b]` the squared angular frequencies, a force at
/// the last mass. Returns `x_last / F` per frequency; `u` receives each
/// spring's elongation per unit force; `g` (length 2 n) is scratch.
///
/// From the top down, the dynamic stiffness of node j-1 seen from below is
/// `Z` (its mass and everything above; infinite for ground), the stiffness
/// seen upward through spring j is `S_j = k_j Z / (k_j + Z)`, and the next
/// node's is `S_j - m_j w^2`; `x_last / F` is the inverse of the last. From
/// the bottom up, the force through spring j is `S_j x_j`, so the spring
/// stretches by `u_j = Z / (k_j + Z) x_j` and node j-1 moves by
/// `x_{j-1} = k_j / (k_j + Z) x_j`: products only, no differences of
/// nearly equal motions far above the modes, and one real division per
/// spring. (This is the Thomas algorithm for the chain's tridiagonal
/// dynamic stiffness matrix with a load on the last node.)
fn solve_block<const B: usize>(
    k: &[[C; B]],
    m: &[f64],
    w2: &[f64; B],
    g: &mut [[C; B]],
    u: &mut [[C; B]],
) -> [C; B] {
    let n = k.len();
    let (gu, gx) = g.split_at_mut(n);
    let mut z = [C::new(0.0, 0.0); B];
    for j in 0..n {
        for b in 0..B {
            let s = if j == 0 {
                gu[0][b] = C::new(1.0, 0.0);
                gx[0][b] = C::new(0.0, 0.0);
                k[0][b]
            } else {
                let r = recip(k[j][b] + z[b]);
                gu[j][b] = z[b] * r;
                gx[j][b] = k[j][b] * r;
                k[j][b] * gu[j][b]
            };
            z[b] = s - m[j] * w2[b];
        }
    }
    let h = z.map(recip);
    let mut x = h;
    for j in (0..n).rev() {
        for b in 0..B {
            u[j][b] = gu[j][b] * x[b];
            x[b] *= gx[j][b];
        }
    }
    h
}

/// [`solve_block`] at one angular frequency `omega` (for the tests).
#[cfg(test)]
fn solve_chain(k: &[C], m: &[f64], omega: f64, g: &mut [C], u: &mut [C]) -> C {
    let zero = [C::new(0.0, 0.0)];
    let kb: Vec<[C; 1]> = k.iter().map(|&x| [x]).collect();
    let (mut gb, mut ub) = (vec![zero; g.len()], vec![zero; u.len()]);
    let [h] = solve_block(&kb, m, &[omega * omega], &mut gb, &mut ub);
    for (d, s) in g.iter_mut().zip(gb).chain(u.iter_mut().zip(ub)) {
        *d = s[0];
    }
    h
}

/// One task's share of a [`ChainResponse`] (the same frequency range of
/// every output).
struct OutChunk<'a> {
    h_tf: &'a mut [C],
    v_tf: &'a mut [C],
    noise: &'a mut [f64],
    noise_h: Vec<&'a mut [f64]>,
    noise_v: Vec<&'a mut [f64]>,
}

/// The next chunk of each per-stage output.
fn next_chunks<'a>(it: &mut [std::slice::ChunksMut<'a, f64>]) -> Vec<&'a mut [f64]> {
    it.iter_mut()
        .map(|c| c.next().expect("every output has the frequencies' length"))
        .collect()
}

impl Chain1d {
    /// Transfer functions and thermal noise on `freq_hz` (all losses on).
    /// Long frequency vectors are split into chunks evaluated in parallel
    /// (rayon); the results do not depend on the number of threads.
    pub fn response(&self, freq_hz: &[f64]) -> Result<ChainResponse, ChainError> {
        use rayon::prelude::*;
        if let Some(f) = freq_hz.iter().find(|f| !(f.is_finite() && **f > 0.0)) {
            return Err(invalid(
                "freq",
                format!("{f} Hz: frequencies must be positive"),
            ));
        }
        let prep: Vec<Prepared> = self
            .stages
            .iter()
            .map(|s| s.prepare(LossSelect::ALL))
            .collect();
        let (len, n) = (freq_hz.len(), self.stages.len());
        let mut out = ChainResponse {
            freq_hz: freq_hz.to_vec(),
            h_tf: vec![C::new(0.0, 0.0); len],
            v_tf: vec![C::new(0.0, 0.0); len],
            noise: vec![0.0; len],
            // zeroed allocations, not copies of one
            noise_h: (0..n).map(|_| vec![0.0; len]).collect(),
            noise_v: (0..n).map(|_| vec![0.0; len]).collect(),
        };
        let mut nh: Vec<_> = out
            .noise_h
            .iter_mut()
            .map(|v| v.chunks_mut(CHUNK))
            .collect();
        let mut nv: Vec<_> = out
            .noise_v
            .iter_mut()
            .map(|v| v.chunks_mut(CHUNK))
            .collect();
        let tasks: Vec<(&[f64], OutChunk)> = freq_hz
            .chunks(CHUNK)
            .zip(out.h_tf.chunks_mut(CHUNK))
            .zip(out.v_tf.chunks_mut(CHUNK))
            .zip(out.noise.chunks_mut(CHUNK))
            .map(|(((f, h_tf), v_tf), noise)| {
                let chunk = OutChunk {
                    h_tf,
                    v_tf,
                    noise,
                    noise_h: next_chunks(&mut nh),
                    noise_v: next_chunks(&mut nv),
                };
                (f, chunk)
            })
            .collect();
        if tasks.len() > 1 {
            tasks
                .into_par_iter()
                .for_each(|(f, o)| self.response_chunk(f, &prep, o));
        } else {
            for (f, o) in tasks {
                self.response_chunk(f, &prep, o);
            }
        }
        Ok(out)
    }

    /// The outputs on one chunk of frequencies, [`BLOCK`] at a time.
    fn response_chunk(&self, freq_hz: &[f64], prep: &[Prepared], mut out: OutChunk) {
        let n = prep.len();
        let m: Vec<f64> = prep.iter().map(|p| p.mass).collect();
        let th2 = self.theta * self.theta;
        let zero = [C::new(0.0, 0.0); BLOCK];
        let (mut kh, mut kv) = (vec![zero; n], vec![zero; n]);
        let (mut uh, mut uv, mut scratch) = (vec![zero; n], vec![zero; n], vec![zero; 2 * n]);
        for (ib, fb) in freq_hz.chunks(BLOCK).enumerate() {
            // a short last block is padded with its last frequency
            let w: [f64; BLOCK] = from_fn(|b| 2.0 * PI * fb[b.min(fb.len() - 1)]);
            for (j, p) in prep.iter().enumerate() {
                kh[j] = p.horizontal(&w);
                kv[j] = p.vertical(&w);
            }
            let w2 = w.map(|w| w * w);
            let h = solve_block(&kh, &m, &w2, &mut scratch, &mut uh);
            let v = solve_block(&kv, &m, &w2, &mut scratch, &mut uv);
            let (i0, len) = (ib * BLOCK, fb.len());
            let range = i0..i0 + len;
            out.h_tf[range.clone()].copy_from_slice(&h[..len]);
            out.v_tf[range.clone()].copy_from_slice(&v[..len]);
            // thesis eq. 2.11, spring by spring
            let fdt = w.map(|w| 4.0 * K_B / w);
            let mut total = [0.0; BLOCK];
            for (j, p) in prep.iter().enumerate() {
                let noise_h = &mut out.noise_h[j][range.clone()];
                let noise_v = &mut out.noise_v[j][range.clone()];
                for b in 0..len {
                    let c = fdt[b] * p.temperature;
                    let ph = c * kh[j][b].im * uh[j][b].norm_sqr();
                    let pv = c * th2 * kv[j][b].im * uv[j][b].norm_sqr();
                    noise_h[b] = ph;
                    noise_v[b] = pv;
                    total[b] += ph + pv;
                }
            }
            out.noise[range].copy_from_slice(&total[..len]);
        }
    }
}

#[cfg(test)]
mod tests;
