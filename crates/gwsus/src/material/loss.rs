//! Loss mechanisms of suspension elements (thesis sec. 2.3).
//!
//! Each mechanism is a separate function of the material, the cross-section
//! [`Profile`], the [`Motion`] and (for thermoelastic loss) the frequency:
//!
//! - bulk: the material's structural loss angle;
//! - surface: Gretarsson's dissipation-depth model (thesis eqs. 2.5-2.7) or
//!   niobium's Q = 1e7 (V/S)^(1/2) law (sec. 2.3.2, eq. 2.21);
//! - thermoelastic: a Debye peak (eqs. 2.8-2.10), with the tension-dependent
//!   strength of Cagnoli and Willems (Phys. Rev. B 65, 174111, 2002) as an
//!   option;
//! - their sum (sec. 2.3.4).
//!
//! All loss angles are dimensionless; frequencies are in Hz.

use super::{Material, SurfaceModel};
use crate::section::{BendDir, Motion, Profile};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Options for the loss of an element.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct LossOptions {
    /// Number of identical elements sharing the load. Used only by the
    /// thesis's N-element aspect-ratio factor of eq. 2.7 for ribbons; 1 gives
    /// the single-element Gretarsson factor (3 + t/w)/(1 + t/w).
    pub n_elements: usize,
    /// Temperature for the thermoelastic strength, K. `None`: the material's.
    pub temperature_k: Option<f64>,
    /// Static axial stress, Pa. `Some` turns on the tension-dependent
    /// (nonlinear) thermoelastic strength of Cagnoli and Willems 2002.
    pub nonlinear_stress_pa: Option<f64>,
}

impl Default for LossOptions {
    fn default() -> Self {
        LossOptions {
            n_elements: 1,
            temperature_k: None,
            nonlinear_stress_pa: None,
        }
    }
}

/// The loss of one element split by mechanism.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LossBreakdown {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Bulk loss angle.
    pub bulk: f64,
    /// Surface loss angle (the excess over bulk).
    pub surface: f64,
    /// Thermoelastic loss angle.
    pub thermoelastic: f64,
    /// Sum of the three.
    pub total: f64,
}

/// Loss angles by mechanism over frequencies, as column arrays (one entry
/// per frequency): the JSON form of a list of [`LossBreakdown`]s
/// (docs/conventions.md, "spectra as column arrays").
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LossColumns {
    /// Frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Bulk loss angles.
    pub bulk: Vec<f64>,
    /// Surface loss angles (the excess over bulk).
    pub surface: Vec<f64>,
    /// Thermoelastic loss angles.
    pub thermoelastic: Vec<f64>,
    /// Sums of the three.
    pub total: Vec<f64>,
}

impl LossColumns {
    /// The columns of `rows`, in their order.
    pub fn from_rows<'a>(rows: impl IntoIterator<Item = &'a LossBreakdown>) -> Self {
        let mut c = LossColumns::default();
        for r in rows {
            c.frequency_hz.push(r.frequency_hz);
            c.bulk.push(r.bulk);
            c.surface.push(r.surface);
            c.thermoelastic.push(r.thermoelastic);
            c.total.push(r.total);
        }
        c
    }
}

/// Bulk loss angle: the material's structural loss.
pub fn bulk_loss(m: &Material) -> f64 {
    m.loss_bulk
}

/// The bulk loss angle shared by every material of a member's sections, or
/// `None` if they differ (or there are none).
pub fn common_bulk_loss<'a>(mut materials: impl Iterator<Item = &'a Material>) -> Option<f64> {
    let phi = bulk_loss(materials.next()?);
    materials.all(|m| bulk_loss(m) == phi).then_some(phi)
}

/// Gretarsson's geometry factor mu of thesis eq. 2.6 for the motion.
///
/// mu = (V/S) (integral of strain^2 over the surface) / (integral over the
/// volume). Bending of a fibre: 2. Bending of a ribbon across its thickness:
/// (3 + a)/(1 + a) with a = t / (N w) (thesis eq. 2.6-2.7 with its N-element
/// aspect ratio; N = 1 is the exact single-ribbon factor). Tube: from the
/// same integrals, 2 (ro^3 + ri^3) / ((ro + ri)(ro^2 + ri^2)), which is 1 for
/// a thin wall and 2 for a solid rod. Stretch: 1 (uniform strain). Torsion:
/// as bending across the thickness (shear strain grows linearly from the
/// centre in the same way).
pub fn surface_mu(profile: &Profile, motion: Motion, n_elements: usize) -> f64 {
    let n = n_elements.max(1) as f64;
    let dir = match motion {
        Motion::Stretch => return 1.0,
        Motion::Bending(d) => d,
        Motion::Torsion => BendDir::AcrossThickness,
    };
    match *profile {
        Profile::Round { .. } => 2.0,
        Profile::Rectangle { thickness, width } => {
            let (t, w) = match dir {
                BendDir::AcrossThickness => (thickness, width),
                BendDir::AcrossWidth => (width, thickness),
            };
            // thesis eq. 2.7: (3 N w + t) / (N w + t)
            (3.0 * n * w + t) / (n * w + t)
        }
        Profile::Tube { outer_radius, wall } => {
            let ro = outer_radius;
            let ri = outer_radius - wall;
            2.0 * (ro.powi(3) + ri.powi(3)) / ((ro + ri) * (ro * ro + ri * ri))
        }
    }
}

/// Surface loss angle, the excess over bulk (thesis eqs. 2.5-2.7):
/// phi_bulk mu d_s / (V/S) for the dissipation-depth model;
/// 1e-7 (V/S)^(-1/2) for niobium (thesis sec. 2.3.2, Q = 1e7 (V/S)^(1/2)
/// with V/S in metres; eq. 2.21 as printed inverts the power and multiplies
/// by d_s, which makes thinner ribbons less lossy, contrary to the text);
/// zero for materials whose bulk value already describes wire samples.
pub fn surface_loss(m: &Material, profile: &Profile, motion: Motion, n_elements: usize) -> f64 {
    let vs = profile.volume_to_surface();
    match m.surface_model {
        SurfaceModel::None => 0.0,
        SurfaceModel::Depth => {
            let ds = m.dissipation_depth_m.unwrap_or(0.0);
            m.loss_bulk * surface_mu(profile, motion, n_elements) * ds / vs
        }
        SurfaceModel::Niobium => 1e-7 / vs.sqrt(),
    }
}

/// Thermoelastic relaxation time tau, s (thesis eq. 2.10), for bending;
/// `None` for stretch and torsion, which have no strain gradient across the
/// section (uniform strain; pure shear changes no volume).
///
/// Fibre: rho C r^2 / (1.08 pi kappa). Rectangle: rho C h^2 / (pi^2 kappa)
/// with h the dimension in the bending direction. Thin-walled tube: heat
/// flows round the circumference between the compressed and stretched sides,
/// a cos(theta) temperature pattern of wavelength 2 pi R, so
/// tau = rho C R^2 / kappa with R the mean radius (the ribbon form with the
/// half-circumference pi R as the diffusion length).
pub fn thermoelastic_tau(m: &Material, profile: &Profile, motion: Motion) -> Option<f64> {
    let dir = match motion {
        Motion::Bending(d) => d,
        _ => return None,
    };
    let rc = m.density_kg_m3 * m.specific_heat_j_per_kg_k;
    let k = m.thermal_conductivity_w_per_m_k;
    let h = profile.bending_depth(dir);
    Some(match profile {
        Profile::Round { .. } => rc * h * h / (1.08 * PI * k),
        Profile::Rectangle { .. } => rc * h * h / (PI * PI * k),
        Profile::Tube { .. } => rc * h * h / k,
    })
}

/// Thermoelastic strength Delta (thesis eq. 2.9): E alpha^2 T / (rho C).
///
/// With `stress_pa` given, the tension-dependent form of Cagnoli and Willems
/// (2002), E T / (rho C) (alpha - sigma (1/E) dE/dT)^2, in which the static
/// stress sigma can cancel the expansion term (fused silica near 240 MPa).
pub fn thermoelastic_strength(m: &Material, temperature_k: f64, stress_pa: Option<f64>) -> f64 {
    let coeff = match stress_pa {
        Some(s) => m.thermal_expansion_per_k - s * m.dlne_dt_per_k / m.youngs_modulus_pa,
        None => m.thermal_expansion_per_k,
    };
    m.youngs_modulus_pa * coeff * coeff * temperature_k
        / (m.density_kg_m3 * m.specific_heat_j_per_kg_k)
}

/// Frequency of the thermoelastic peak 1 / (2 pi tau), Hz; `None` where
/// the motion has no thermoelastic loss.
pub fn thermoelastic_peak_hz(m: &Material, profile: &Profile, motion: Motion) -> Option<f64> {
    thermoelastic_tau(m, profile, motion).map(|tau| 1.0 / (2.0 * PI * tau))
}

/// Thermoelastic loss angle Delta w tau / (1 + (w tau)^2) (thesis eq. 2.8).
pub fn thermoelastic_loss(
    m: &Material,
    profile: &Profile,
    motion: Motion,
    frequency_hz: f64,
    opts: &LossOptions,
) -> f64 {
    LossLaw::new(m, profile, motion, opts).thermoelastic(frequency_hz)
}

/// The loss of one (material, section, motion) as a function of frequency,
/// with its frequency-independent parts computed once: bulk and surface
/// angles and the thermoelastic Debye peak (thesis eqs. 2.5-2.10). Spectra
/// and mode searches evaluate it at thousands of frequencies; `at` costs a
/// few floating-point operations.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct LossLaw {
    /// Bulk loss angle.
    pub bulk: f64,
    /// Surface loss angle (the excess over bulk).
    pub surface: f64,
    /// Thermoelastic strength Delta (thesis eq. 2.9), 0 where the motion has
    /// no thermoelastic loss.
    pub thermoelastic_strength: f64,
    /// Thermoelastic relaxation time tau, s (thesis eq. 2.10).
    pub thermoelastic_tau_s: f64,
}

impl LossLaw {
    /// The law of `motion` of `profile` in material `m`.
    pub fn new(m: &Material, profile: &Profile, motion: Motion, opts: &LossOptions) -> LossLaw {
        let (delta, tau) = match thermoelastic_tau(m, profile, motion) {
            Some(tau) => {
                let t = opts.temperature_k.unwrap_or(m.temperature_k);
                (thermoelastic_strength(m, t, opts.nonlinear_stress_pa), tau)
            }
            None => (0.0, 0.0),
        };
        LossLaw {
            bulk: bulk_loss(m),
            surface: surface_loss(m, profile, motion, opts.n_elements),
            thermoelastic_strength: delta,
            thermoelastic_tau_s: tau,
        }
    }

    /// Thermoelastic loss angle Delta w tau / (1 + (w tau)^2) at
    /// `frequency_hz` (thesis eq. 2.8).
    #[inline]
    pub fn thermoelastic(&self, frequency_hz: f64) -> f64 {
        let wt = 2.0 * PI * frequency_hz * self.thermoelastic_tau_s;
        self.thermoelastic_strength * wt / (1.0 + wt * wt)
    }

    /// All mechanisms and their sum at `frequency_hz`.
    pub fn at(&self, frequency_hz: f64) -> LossBreakdown {
        let thermoelastic = self.thermoelastic(frequency_hz);
        LossBreakdown {
            frequency_hz,
            bulk: self.bulk,
            surface: self.surface,
            thermoelastic,
            total: self.bulk + self.surface + thermoelastic,
        }
    }
}

/// All mechanisms and their sum at one frequency (thesis sec. 2.3.4).
pub fn loss_breakdown(
    m: &Material,
    profile: &Profile,
    motion: Motion,
    frequency_hz: f64,
    opts: &LossOptions,
) -> LossBreakdown {
    LossLaw::new(m, profile, motion, opts).at(frequency_hz)
}

/// Total loss angle (thesis eq. 2.16 for ribbons).
pub fn total_loss(
    m: &Material,
    profile: &Profile,
    motion: Motion,
    frequency_hz: f64,
    opts: &LossOptions,
) -> f64 {
    loss_breakdown(m, profile, motion, frequency_hz, opts).total
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::MaterialDb;
    use approx::assert_relative_eq;

    const ACROSS: Motion = Motion::Bending(BendDir::AcrossThickness);

    #[test]
    fn table_2_2_thermoelastic_peaks() {
        // thesis Table 2.2: ribbons 50 um thick, niobium 100 um.
        let db = MaterialDb::embedded();
        let rows = [
            ("steel-c85", 50e-6, 8122.0),
            ("niobium", 100e-6, 3714.0),
            ("fused-silica", 50e-6, 511.0),
            ("silicon", 50e-6, 56592.0),
            ("sapphire", 50e-6, 9384.0),
        ];
        for (name, t, f_thesis) in rows {
            let m = db.get(name).unwrap();
            let p = Profile::Rectangle {
                thickness: t,
                width: 3e-3,
            };
            let f = thermoelastic_peak_hz(m, &p, ACROSS).unwrap();
            assert!(
                (f / f_thesis - 1.0).abs() < 0.005,
                "{name}: {f} Hz vs thesis {f_thesis} Hz"
            );
        }
    }

    #[test]
    fn thermoelastic_peak_is_delta_over_two_at_omega_tau_one() {
        let db = MaterialDb::embedded();
        let m = db.get("fused-silica").unwrap();
        let p = Profile::Round { radius: 200e-6 };
        let fp = thermoelastic_peak_hz(m, &p, ACROSS).unwrap();
        let o = LossOptions::default();
        let peak = thermoelastic_loss(m, &p, ACROSS, fp, &o);
        let delta = thermoelastic_strength(m, 300.0, None);
        assert_relative_eq!(peak, delta / 2.0, max_relative = 1e-12);
        // and it is the maximum
        for x in [0.5, 0.9, 1.1, 2.0] {
            assert!(thermoelastic_loss(m, &p, ACROSS, fp * x, &o) < peak);
        }
        // Delta by hand: E alpha^2 T / (rho C)
        assert_relative_eq!(
            delta,
            72e9 * 5.1e-7 * 5.1e-7 * 300.0 / (2200.0 * 772.0),
            max_relative = 1e-12
        );
        // High/low-frequency asymptotes: Delta/(w tau) and Delta w tau.
        let tau = thermoelastic_tau(m, &p, ACROSS).unwrap();
        let f = 1e3 * fp;
        assert_relative_eq!(
            thermoelastic_loss(m, &p, ACROSS, f, &o),
            delta / (2.0 * PI * f * tau),
            max_relative = 1e-5
        );
    }

    #[test]
    fn surface_loss_vanishes_with_depth_and_matches_eq_2_7() {
        let db = MaterialDb::embedded();
        let mut m = db.get("fused-silica").unwrap().clone();
        let fibre = Profile::Round { radius: 200e-6 };
        // eq. 2.7 fibre: phi_bulk (1 + 4 d_s / r)
        assert_relative_eq!(
            bulk_loss(&m) + surface_loss(&m, &fibre, ACROSS, 4),
            6e-8 * (1.0 + 4.0 * 100e-6 / 200e-6),
            max_relative = 1e-12
        );
        let (t, w, n) = (50e-6, 3e-3, 4usize);
        let rib = Profile::Rectangle {
            thickness: t,
            width: w,
        };
        let nf = n as f64;
        let eq27 =
            6e-8 * (1.0 + (3.0 * nf * w + t) / (nf * w + t) * (2.0 * 100e-6 * (w + t) / (w * t)));
        assert_relative_eq!(
            bulk_loss(&m) + surface_loss(&m, &rib, ACROSS, n),
            eq27,
            max_relative = 1e-12
        );
        m.dissipation_depth_m = Some(0.0);
        assert_eq!(surface_loss(&m, &rib, ACROSS, n), 0.0);
        let o = LossOptions::default();
        let b = loss_breakdown(&m, &rib, Motion::Stretch, 10.0, &o);
        assert_eq!(b.total, bulk_loss(&m));
    }

    #[test]
    fn mu_limits() {
        // A tube whose wall fills it is a rod (mu = 2); a thin wall gives 1.
        let solid = Profile::Tube {
            outer_radius: 1e-3,
            wall: 1e-3 * (1.0 - 1e-9),
        };
        assert_relative_eq!(surface_mu(&solid, ACROSS, 1), 2.0, max_relative = 1e-6);
        let thin = Profile::Tube {
            outer_radius: 3.8e-3,
            wall: 25e-6,
        };
        assert_relative_eq!(surface_mu(&thin, ACROSS, 1), 1.0, max_relative = 1e-2);
        // A square bar: (3 + 1)/(1 + 1) = 2, like a fibre.
        let sq = Profile::Rectangle {
            thickness: 1e-3,
            width: 1e-3,
        };
        assert_relative_eq!(surface_mu(&sq, ACROSS, 1), 2.0);
        assert_relative_eq!(surface_mu(&sq, Motion::Stretch, 1), 1.0);
    }

    #[test]
    fn niobium_law() {
        let db = MaterialDb::embedded();
        let m = db.get("niobium").unwrap();
        let rib = Profile::Rectangle {
            thickness: 100e-6,
            width: 10e-3,
        };
        let vs = rib.volume_to_surface();
        // Q = 1e7 sqrt(V/S): about 7e4 for a 100 um ribbon, phi ~ 1.4e-5,
        // the "minimum loss 1e-5 for ~100 um" of thesis sec. 2.3.2.
        let phi = surface_loss(m, &rib, ACROSS, 4);
        assert_relative_eq!(1.0 / phi, 1e7 * vs.sqrt(), max_relative = 1e-12);
        assert!(phi > 1e-5 && phi < 2e-5, "{phi}");
    }

    #[test]
    fn nonlinear_thermoelastic_cancels_at_the_right_stress() {
        let db = MaterialDb::embedded();
        let m = db.get("fused-silica").unwrap();
        let sigma0 = m.thermal_expansion_per_k * m.youngs_modulus_pa / m.dlne_dt_per_k;
        assert!(thermoelastic_strength(m, 300.0, Some(sigma0)) < 1e-30);
        assert_relative_eq!(
            thermoelastic_strength(m, 300.0, Some(0.0)),
            thermoelastic_strength(m, 300.0, None)
        );
    }

    #[test]
    fn stretch_and_torsion_have_no_thermoelastic_loss() {
        let db = MaterialDb::embedded();
        let m = db.get("niobium").unwrap();
        let p = Profile::Round { radius: 1e-4 };
        let o = LossOptions::default();
        assert_eq!(thermoelastic_loss(m, &p, Motion::Stretch, 100.0, &o), 0.0);
        assert_eq!(thermoelastic_loss(m, &p, Motion::Torsion, 100.0, &o), 0.0);
    }
}
