//! Pendulum dissipation dilution and the chapter-2 thermal-noise estimates
//! (thesis secs. 2.1, 2.4, 2.5).
//!
//! A [`SimpleSuspension`] is a point mass `m` hanging on `N` identical
//! uniform elements of length `L` (frame: x along the beam, y transverse,
//! z vertical; a ribbon is thin along x). Its three translational modes are
//! one-dimensional oscillators:
//!
//! - x (pendulum): gravity stiffness `m g / L` (loss free) plus the elastic
//!   stiffness of the bent elements `N sqrt(T E I_x) / (2 L^2)` (lossy);
//! - y (pendulum, transverse): the same with `I_y`, the bending across the
//!   width of a ribbon;
//! - z (bounce): the stretch stiffness `N E A / L`, all of it lossy.
//!
//! ## Dilution (eqs. 2.12-2.15) and the erratum
//! The dilution factor is `k_el / k_grav = N sqrt(T E I) / (2 m g L)`
//! (eq. 2.13) with `T` the tension *in each element*, `m g / N`; it equals
//! `sqrt(E I / T) / (2 L)`, independent of how the load is shared. Eq. 2.15,
//! `N sqrt(E w t^3 / (48 m g L^2))`, is eq. 2.13 with `T = m g`, the *total*
//! load; for N elements it is `sqrt(N)` times the physical value (twice for
//! four ribbons). gwsus uses the physical form ([`SimpleSuspension::dilution`])
//! and keeps the printed one as [`dilution_eq_2_15_as_printed`] for
//! comparison.
//!
//! ## Thermal noise
//! [`oscillator_psd`] is eq. 2.1. The pendulum estimate of eqs. 2.17-2.18 is
//! its high-frequency limit `4 k_B T g / (m L w^5) * D * phi(w)`
//! ([`SimpleSuspension::x_psd_high_frequency`]); the exact single-oscillator
//! forms ([`SimpleSuspension::x_psd`] etc.) hold through the resonances too.
//!
//! ## Losses by direction (where gwsus follows the physics, not the print)
//! - x: the loss of bending across the thickness (eq. 2.16: bulk, surface
//!   with the N-element factor, thermoelastic with tau from the thickness).
//! - y: the loss of bending across the *width* (the strain gradient is across
//!   the width, so the thermoelastic time uses w and the surface factor
//!   `mu` swaps t and w). The thesis reuses the x loss, eq. 2.16, for y.
//! - z: the loss of uniform stretch: bulk plus surface with `mu = 1` (uniform
//!   strain) or niobium's law; no thermoelastic loss. Eq. 2.20 keeps the
//!   bending factor `(3Nw + t)/(Nw + t)`, up to three times larger.

use super::load::{element_load, tension_per_element, ElementLoad};
use super::{positive, NoiseError};
use crate::constants::{G_N, K_B};
use crate::material::loss::{loss_breakdown, LossBreakdown, LossOptions};
use crate::material::Material;
use crate::section::{BendDir, Motion, Profile};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Thermal displacement noise of a damped oscillator, m^2/Hz (thesis eq. 2.1):
///
/// `x^2(w) = 4 k_B T k phi / (w ((k - m w^2)^2 + k^2 phi^2))`
///
/// with `k` the spring constant (N/m), `phi` its loss angle at `omega`, `m`
/// the mass (kg), `omega` in rad/s. Eq. 2.2 is the same with `k = m w_0^2`.
pub fn oscillator_psd(temperature_k: f64, mass_kg: f64, k: f64, phi: f64, omega: f64) -> f64 {
    let d = k - mass_kg * omega * omega;
    4.0 * K_B * temperature_k * k * phi / (omega * (d * d + k * k * phi * phi))
}

/// Eq. 2.2: eq. 2.1 written with the resonance `omega0` (rad/s).
pub fn oscillator_psd_resonant(
    temperature_k: f64,
    mass_kg: f64,
    omega0: f64,
    phi: f64,
    omega: f64,
) -> f64 {
    let w02 = omega0 * omega0;
    let d = w02 - omega * omega;
    4.0 * K_B * temperature_k / mass_kg * w02 * phi / (omega * (d * d + w02 * w02 * phi * phi))
}

/// Eq. 2.15 exactly as printed: `N sqrt(E w t^3 / (48 m g L^2))` for ribbons
/// of thickness `t` and width `w`. It equals eq. 2.13 with the tension taken
/// as the total load `m g`, which overstates the dilution factor by
/// `sqrt(N)` (see the module documentation). For comparison only.
pub fn dilution_eq_2_15_as_printed(
    youngs_modulus_pa: f64,
    width_m: f64,
    thickness_m: f64,
    mass_kg: f64,
    length_m: f64,
    n_elements: usize,
) -> f64 {
    n_elements as f64
        * (youngs_modulus_pa * width_m * thickness_m.powi(3)
            / (48.0 * mass_kg * G_N * length_m * length_m))
            .sqrt()
}

/// Eq. 2.13: `N sqrt(T E I) / (2 m g L)` with `T` the tension to use (the
/// per-element tension for the physical result).
pub fn dilution_eq_2_13(
    n_elements: usize,
    tension_n: f64,
    youngs_modulus_pa: f64,
    second_moment_m4: f64,
    mass_kg: f64,
    length_m: f64,
) -> f64 {
    n_elements as f64 * (tension_n * youngs_modulus_pa * second_moment_m4).sqrt()
        / (2.0 * mass_kg * G_N * length_m)
}

/// The coupling of transverse (y) and vertical (z) motion into the beam
/// direction (x), as an amplitude ratio (thesis sec. 2.5: "1 in 1000").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct Coupling {
    /// Amplitude coupling from y to x.
    pub y_to_x: f64,
    /// Amplitude coupling from z to x.
    pub z_to_x: f64,
}

impl Coupling {
    /// The thesis's 0.1 % in both directions.
    pub const THESIS: Coupling = Coupling {
        y_to_x: 1e-3,
        z_to_x: 1e-3,
    };

    /// An amplitude coupling checked to be a ratio in [0, 1] (thesis sec. 2.5:
    /// a fraction of the y or z motion appears along x). `field` names the
    /// input in the error.
    pub fn checked(field: &'static str, y_to_x: f64, z_to_x: f64) -> Result<Coupling, NoiseError> {
        for v in [y_to_x, z_to_x] {
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return Err(NoiseError::Invalid {
                    field,
                    value: v,
                    reason:
                        "is not an amplitude ratio: valid values are 0 to 1 (the thesis uses 1e-3)",
                });
            }
        }
        Ok(Coupling { y_to_x, z_to_x })
    }

    /// The same amplitude coupling `c` from y and z.
    pub fn uniform(c: f64) -> Coupling {
        Coupling {
            y_to_x: c,
            z_to_x: c,
        }
    }

    /// The factor `c_yx` that multiplies the y *power* in eq. 2.19: `c^2`.
    pub fn power_y(&self) -> f64 {
        self.y_to_x * self.y_to_x
    }

    /// The factor `c_zx` that multiplies the z *power* in eqs. 2.20-2.21: `c^2`.
    pub fn power_z(&self) -> f64 {
        self.z_to_x * self.z_to_x
    }
}

/// Thermal noise along the beam at one frequency, split by direction of
/// origin. Power spectral densities in m^2/Hz.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct CoupledNoise {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// x (pendulum) noise.
    pub x: f64,
    /// y (transverse pendulum) noise, uncoupled.
    pub y: f64,
    /// z (bounce) noise, uncoupled.
    pub z: f64,
    /// y noise seen along x: `c_y^2 y`.
    pub y_coupled: f64,
    /// z noise seen along x: `c_z^2 z`.
    pub z_coupled: f64,
    /// Total along x: `x + c_y^2 y + c_z^2 z` (incoherent sum).
    pub total: f64,
}

/// The most elements a [`SimpleSuspension`] (or a chapter-2 file's
/// `suspension.n_elements`) may share the load over: far beyond any
/// suspension (4 to 8), low enough that `n` stays exact in the arithmetic.
pub const MAX_ELEMENTS: usize = 10_000;

/// A mass on N identical uniform elements: the thesis chapter-2 model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct SimpleSuspension {
    /// The element material (at the temperature of interest).
    pub material: Material,
    /// Cross-section of each element. For a ribbon the thickness is along x.
    pub profile: Profile,
    /// Number of elements sharing the load.
    pub n_elements: usize,
    /// Suspended mass, kg.
    pub mass_kg: f64,
    /// Element length, m.
    pub length_m: f64,
    /// Temperature of the elements, K (thermal noise and thermoelastic
    /// strength).
    pub temperature_k: f64,
}

impl SimpleSuspension {
    /// Check every parameter (positive mass, length, temperature, at least
    /// one element, a possible profile).
    pub fn validate(&self) -> Result<(), NoiseError> {
        positive("mass", self.mass_kg)?;
        positive("length", self.length_m)?;
        positive("temperature", self.temperature_k)?;
        positive("n_elements", self.n_elements as f64)?;
        if self.n_elements > MAX_ELEMENTS {
            return Err(NoiseError::Invalid {
                field: "n_elements",
                value: self.n_elements as f64,
                reason: "is more elements than a suspension has: valid counts are 1 to 10000",
            });
        }
        self.profile.validate()?;
        Ok(())
    }

    /// Tension, stress and margins (thesis sec. 2.3.1); an error above the
    /// breaking strength.
    pub fn load(&self) -> Result<ElementLoad, NoiseError> {
        self.validate()?;
        element_load(&self.material, &self.profile, self.mass_kg, self.n_elements)
    }

    /// [`SimpleSuspension::load`] without the breaking-strength check
    /// ([`crate::noise::load::element_load_unchecked`]).
    pub fn load_unchecked(&self) -> Result<ElementLoad, NoiseError> {
        self.validate()?;
        crate::noise::load::element_load_unchecked(
            &self.material,
            &self.profile,
            self.mass_kg,
            self.n_elements,
        )
    }

    /// Tension in each element, N.
    pub fn tension_n(&self) -> f64 {
        tension_per_element(self.mass_kg, self.n_elements)
    }

    /// Loss options for this suspension: the N-element surface factor of
    /// eq. 2.7 and the suspension temperature.
    pub fn loss_options(&self) -> LossOptions {
        LossOptions {
            n_elements: self.n_elements,
            temperature_k: Some(self.temperature_k),
            nonlinear_stress_pa: None,
        }
    }

    /// Loss of the elements for the motion of direction `dir` (x, y or z
    /// of the mass) at `frequency_hz`, by mechanism.
    pub fn loss(&self, dir: Direction, frequency_hz: f64) -> LossBreakdown {
        loss_breakdown(
            &self.material,
            &self.profile,
            dir.motion(),
            frequency_hz,
            &self.loss_options(),
        )
    }

    /// Gravity stiffness of the pendulum `m g / L`, N/m (loss free).
    pub fn gravity_stiffness(&self) -> f64 {
        self.mass_kg * G_N / self.length_m
    }

    /// Elastic bending stiffness of all elements for pendulum motion in
    /// `dir`, N/m: `N sqrt(T E I) / (2 L^2)` with `T` per element
    /// (thesis text after eq. 2.13).
    pub fn bending_stiffness(&self, dir: BendDir) -> f64 {
        let i = self.profile.second_moment(dir);
        self.n_elements as f64 * (self.tension_n() * self.material.youngs_modulus_pa * i).sqrt()
            / (2.0 * self.length_m * self.length_m)
    }

    /// Pendulum dilution factor `k_el / k_grav` for motion bending the
    /// elements in `dir` (thesis eq. 2.13 with per-element tension; 2.14
    /// for I). For a ribbon thin along x, `AcrossThickness` is the x
    /// pendulum and `AcrossWidth` the y pendulum.
    pub fn dilution(&self, dir: BendDir) -> f64 {
        dilution_eq_2_13(
            self.n_elements,
            self.tension_n(),
            self.material.youngs_modulus_pa,
            self.profile.second_moment(dir),
            self.mass_kg,
            self.length_m,
        )
    }

    /// Vertical (stretch) stiffness of all elements `N E A / L`, N/m.
    pub fn vertical_stiffness(&self) -> f64 {
        self.n_elements as f64 * self.material.youngs_modulus_pa * self.profile.area()
            / self.length_m
    }

    /// Pendulum frequency `sqrt((k_grav + k_el) / m) / 2 pi` along x, Hz.
    pub fn pendulum_frequency_hz(&self) -> f64 {
        let k = self.gravity_stiffness() + self.bending_stiffness(BendDir::AcrossThickness);
        (k / self.mass_kg).sqrt() / (2.0 * PI)
    }

    /// Bounce (vertical) frequency `sqrt(N E A / (L m)) / 2 pi`, Hz.
    pub fn bounce_frequency_hz(&self) -> f64 {
        (self.vertical_stiffness() / self.mass_kg).sqrt() / (2.0 * PI)
    }

    /// Violin-mode frequency of a thin string, `n / (2 L) sqrt(F_T / rho_L)`
    /// (thesis eq. 2.3), Hz.
    pub fn violin_frequency_hz(&self, n: u32) -> f64 {
        let rho_l = self.material.density_kg_m3 * self.profile.area();
        n as f64 / (2.0 * self.length_m) * (self.tension_n() / rho_l).sqrt()
    }

    /// The single-oscillator spring `k` and effective loss angle of
    /// direction `dir` at `frequency_hz`: for pendulum motion
    /// `k = k_grav + k_el` with `phi k_el / (k_grav + k_el)` (eq. 2.12,
    /// exact form); for bounce `k = N E A / L` with the stretch loss.
    pub fn oscillator(&self, dir: Direction, frequency_hz: f64) -> (f64, f64) {
        let phi = self.loss(dir, frequency_hz).total;
        match dir.bend() {
            Some(b) => {
                let kg = self.gravity_stiffness();
                let ke = self.bending_stiffness(b);
                (kg + ke, phi * ke / (kg + ke))
            }
            None => (self.vertical_stiffness(), phi),
        }
    }

    /// Thermal noise of direction `dir` at `frequency_hz`, uncoupled,
    /// m^2/Hz: eq. 2.1 for the oscillator of [`Self::oscillator`], valid
    /// through the pendulum and bounce resonances (violin modes are not in
    /// this model).
    pub fn psd(&self, dir: Direction, frequency_hz: f64) -> f64 {
        let (k, phi) = self.oscillator(dir, frequency_hz);
        oscillator_psd(
            self.temperature_k,
            self.mass_kg,
            k,
            phi,
            2.0 * PI * frequency_hz,
        )
    }

    /// Eq. 2.1 along x.
    pub fn x_psd(&self, frequency_hz: f64) -> f64 {
        self.psd(Direction::X, frequency_hz)
    }

    /// The high-frequency estimate of direction `dir`, m^2/Hz: for x and y
    /// the pendulum form of eqs. 2.17-2.19, `4 k_B T g / (m L w^5) * D *
    /// phi(w)` (with the physical dilution `D`; see the module
    /// documentation), for z the bounce form of eq. 2.20. Valid well above
    /// the pendulum (and bounce) frequency.
    pub fn psd_high_frequency(&self, dir: Direction, frequency_hz: f64) -> f64 {
        let Some(b) = dir.bend() else {
            return self.z_psd_high_frequency(frequency_hz);
        };
        let w = 2.0 * PI * frequency_hz;
        let phi = self.loss(dir, frequency_hz).total;
        4.0 * K_B * self.temperature_k * G_N / (self.mass_kg * self.length_m * w.powi(5))
            * self.dilution(b)
            * phi
    }

    /// Eq. 2.18 (eq. 2.17 for ribbons): x pendulum noise, high-frequency
    /// form, m^2/Hz.
    pub fn x_psd_high_frequency(&self, frequency_hz: f64) -> f64 {
        self.psd_high_frequency(Direction::X, frequency_hz)
    }

    /// Eq. 2.19 without the coupling factor: y pendulum noise, high-frequency
    /// form, m^2/Hz.
    pub fn y_psd_high_frequency(&self, frequency_hz: f64) -> f64 {
        self.psd_high_frequency(Direction::Y, frequency_hz)
    }

    /// Eqs. 2.20-2.21 without the coupling factor: bounce noise well above
    /// the bounce frequency, `4 k_B T / (m w^5) * (N E A / (m L)) * phi_z`,
    /// m^2/Hz. `phi_z` is the stretch loss (niobium's law for niobium,
    /// eq. 2.21).
    pub fn z_psd_high_frequency(&self, frequency_hz: f64) -> f64 {
        let w = 2.0 * PI * frequency_hz;
        let phi = self.loss(Direction::Z, frequency_hz).total;
        4.0 * K_B * self.temperature_k / (self.mass_kg * w.powi(5)) * self.vertical_stiffness()
            / self.mass_kg
            * phi
    }

    /// Thermal noise along x with y and z coupled in: the exact oscillator
    /// forms (eq. 2.1) for each direction.
    pub fn coupled_noise(&self, frequency_hz: f64, c: Coupling) -> CoupledNoise {
        combine(
            frequency_hz,
            self.psd(Direction::X, frequency_hz),
            self.psd(Direction::Y, frequency_hz),
            self.psd(Direction::Z, frequency_hz),
            c,
        )
    }

    /// Thermal noise along x with y and z coupled in: the thesis's
    /// high-frequency forms, eqs. 2.18-2.21.
    pub fn coupled_noise_high_frequency(&self, frequency_hz: f64, c: Coupling) -> CoupledNoise {
        combine(
            frequency_hz,
            self.x_psd_high_frequency(frequency_hz),
            self.y_psd_high_frequency(frequency_hz),
            self.z_psd_high_frequency(frequency_hz),
            c,
        )
    }
}

impl SimpleSuspension {
    /// Eqs. 2.18-2.21 exactly as the thesis prints them, for ribbons, to
    /// compare with its figs. 2.6-2.7: the dilution of eq. 2.15 (total load as
    /// tension, `sqrt(N)` larger than [`Self::dilution`]), the x loss
    /// `phi(w)` of eq. 2.16 reused for y, and the bending surface factor
    /// `(3Nw + t)/(Nw + t)` in the z loss of eq. 2.20 (niobium: its law,
    /// eq. 2.21, read as `1/Q` with `Q = 1e7 (V/S)^(1/2)`). The coupling is
    /// still applied as `c^2` on the power (see [`Coupling`]).
    ///
    /// Errors for a profile that is not a ribbon.
    pub fn coupled_noise_as_printed(
        &self,
        frequency_hz: f64,
        c: Coupling,
    ) -> Result<CoupledNoise, NoiseError> {
        let Profile::Rectangle { thickness, width } = self.profile else {
            return Err(NoiseError::Invalid {
                field: "profile",
                value: f64::NAN,
                reason: "must be a ribbon for the as-printed eqs. 2.17-2.21",
            });
        };
        let (t, w) = (thickness, width);
        let (m, l, n) = (self.mass_kg, self.length_m, self.n_elements);
        let e = self.material.youngs_modulus_pa;
        let omega = 2.0 * PI * frequency_hz;
        let pre = 4.0 * K_B * self.temperature_k * G_N / (m * l * omega.powi(5));
        let phi = self.loss(Direction::X, frequency_hz).total; // eq. 2.16
        let x = pre * dilution_eq_2_15_as_printed(e, w, t, m, l, n) * phi; // eq. 2.18
        let y = pre * dilution_eq_2_15_as_printed(e, t, w, m, l, n) * phi; // eq. 2.19
        let nf = n as f64;
        let phi_z = match self.material.surface_model {
            crate::material::SurfaceModel::Niobium => {
                // eq. 2.21, read as 1/Q
                crate::material::loss::surface_loss(
                    &self.material,
                    &self.profile,
                    Motion::Stretch,
                    n,
                )
            }
            _ => {
                let ds = self.material.dissipation_depth_m.unwrap_or(0.0);
                self.material.loss_bulk
                    * (1.0 + (3.0 * nf * w + t) / (nf * w + t) * (2.0 * ds * (w + t) / (w * t)))
            }
        };
        // eq. 2.20: 4 k_B T / (m w^5) N E w t / (M L) phi_z
        let z =
            4.0 * K_B * self.temperature_k / (m * omega.powi(5)) * nf * e * w * t / (m * l) * phi_z;
        Ok(combine(frequency_hz, x, y, z, c))
    }
}

fn combine(frequency_hz: f64, x: f64, y: f64, z: f64, c: Coupling) -> CoupledNoise {
    let y_coupled = c.power_y() * y;
    let z_coupled = c.power_z() * z;
    CoupledNoise {
        frequency_hz,
        x,
        y,
        z,
        y_coupled,
        z_coupled,
        total: x + y_coupled + z_coupled,
    }
}

/// Direction of motion of the suspended mass.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Along the beam (longitudinal, L): bends a ribbon across its thickness.
    X,
    /// Horizontal transverse (T): bends a ribbon across its width.
    Y,
    /// Vertical (V): stretches the elements.
    Z,
}

impl Direction {
    /// The element motion this direction excites.
    pub fn motion(self) -> Motion {
        match self {
            Direction::X => Motion::Bending(BendDir::AcrossThickness),
            Direction::Y => Motion::Bending(BendDir::AcrossWidth),
            Direction::Z => Motion::Stretch,
        }
    }

    fn bend(self) -> Option<BendDir> {
        match self.motion() {
            Motion::Bending(b) => Some(b),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::MaterialDb;
    use approx::assert_relative_eq;

    fn aigo() -> SimpleSuspension {
        let db = MaterialDb::embedded();
        SimpleSuspension {
            material: db.get("niobium").unwrap().clone(),
            profile: Profile::Rectangle {
                thickness: 25e-6,
                width: 3e-3,
            },
            n_elements: 4,
            mass_kg: 4.2,
            length_m: 0.3,
            temperature_k: 300.0,
        }
    }

    #[test]
    fn eq_2_15_is_eq_2_13_with_total_load() {
        let s = aigo();
        let (t, w) = (25e-6, 3e-3);
        let e = s.material.youngs_modulus_pa;
        let i = w * t * t * t / 12.0;
        let printed = dilution_eq_2_15_as_printed(e, w, t, s.mass_kg, s.length_m, 4);
        let total_load = dilution_eq_2_13(4, s.mass_kg * G_N, e, i, s.mass_kg, s.length_m);
        assert_relative_eq!(printed, total_load, max_relative = 1e-12);
        // The physical dilution (per-element tension) is sqrt(N) smaller, and
        // equals sqrt(E I / T) / 2L.
        let d = s.dilution(BendDir::AcrossThickness);
        assert_relative_eq!(d, printed / 2.0, max_relative = 1e-12);
        assert_relative_eq!(
            d,
            (e * i / s.tension_n()).sqrt() / (2.0 * s.length_m),
            max_relative = 1e-12
        );
        // And it is k_el / k_grav.
        assert_relative_eq!(
            d,
            s.bending_stiffness(BendDir::AcrossThickness) / s.gravity_stiffness(),
            max_relative = 1e-12
        );
    }

    #[test]
    fn eq_2_1_high_frequency_limit_is_eq_2_18() {
        let s = aigo();
        for f in [50.0, 100.0, 1000.0] {
            let exact = s.x_psd(f);
            let hf = s.x_psd_high_frequency(f);
            // Corrections of order (f0/f)^2 with f0 ~ 0.9 Hz.
            let f0 = s.pendulum_frequency_hz();
            let tol = 3.0 * (f0 / f).powi(2);
            assert_relative_eq!(exact, hf, max_relative = tol);
        }
        // Bounce: well above the ~25 Hz bounce mode.
        assert_relative_eq!(
            s.psd(Direction::Z, 5e3),
            s.z_psd_high_frequency(5e3),
            max_relative = 1e-3
        );
    }

    #[test]
    fn eq_2_2_equals_eq_2_1() {
        let (t, m, k, phi): (f64, f64, f64, f64) = (300.0, 4.2, 137.0, 1e-5);
        let w0 = (k / m).sqrt();
        for w in [0.1, w0, 10.0, 1e3] {
            assert_relative_eq!(
                oscillator_psd(t, m, k, phi, w),
                oscillator_psd_resonant(t, m, w0, phi, w),
                max_relative = 1e-12
            );
        }
        // Far below resonance: 4 kT phi / (k w), the 1/f structural floor.
        let w = 1e-4 * w0;
        assert_relative_eq!(
            oscillator_psd(t, m, k, phi, w),
            4.0 * K_B * t * phi / (k * w),
            max_relative = 1e-6
        );
    }

    #[test]
    fn aigo_frequencies() {
        let s = aigo();
        // Thesis sec. 6.2: bounce near 25 Hz, first violin mode just above 200 Hz.
        let fz = s.bounce_frequency_hz();
        assert!((fz - 25.0).abs() < 1.5, "{fz}");
        let fv = s.violin_frequency_hz(1);
        assert!(fv > 200.0 && fv < 220.0, "{fv}");
        assert!((s.pendulum_frequency_hz() - 0.91).abs() < 0.02);
    }

    #[test]
    fn as_printed_forms() {
        let s = aigo();
        let f = 100.0;
        let p = s.coupled_noise_as_printed(f, Coupling::THESIS).unwrap();
        let h = s.coupled_noise_high_frequency(f, Coupling::THESIS);
        // Eq. 2.15's dilution is sqrt(N) = 2 times the physical one.
        assert_relative_eq!(p.x, 2.0 * h.x, max_relative = 1e-12);
        // Niobium z loss is its law in both.
        assert_relative_eq!(
            p.z,
            h.z * s.loss(Direction::Z, f).surface / s.loss(Direction::Z, f).total,
            max_relative = 1e-12
        );
        // Fused silica z by hand, eq. 2.20 with the bending surface factor.
        let db = MaterialDb::embedded();
        let mut si = aigo();
        si.material = db.get("fused-silica").unwrap().clone();
        let (t, w, n, ds): (f64, f64, f64, f64) = (25e-6, 3e-3, 4.0, 100e-6);
        let phi = 6e-8 * (1.0 + (3.0 * n * w + t) / (n * w + t) * (2.0 * ds * (w + t) / (w * t)));
        let om = 2.0 * PI * f;
        let z = 4.0 * K_B * 300.0 / (4.2 * om.powi(5)) * n * 72e9 * w * t / (4.2 * 0.3) * phi;
        let got = si.coupled_noise_as_printed(f, Coupling::THESIS).unwrap();
        assert_relative_eq!(got.z, z, max_relative = 1e-12);
        let fibre = SimpleSuspension {
            profile: Profile::Round { radius: 1e-4 },
            ..aigo()
        };
        assert!(fibre.coupled_noise_as_printed(f, Coupling::THESIS).is_err());
    }

    #[test]
    fn coupling_is_amplitude() {
        let s = aigo();
        let n = s.coupled_noise(100.0, Coupling::THESIS);
        assert_relative_eq!(n.z_coupled, 1e-6 * n.z, max_relative = 1e-12);
        assert_relative_eq!(
            n.total,
            n.x + n.y_coupled + n.z_coupled,
            max_relative = 1e-15
        );
    }
}
