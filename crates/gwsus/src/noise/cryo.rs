//! Cryogenic heat extraction through the suspension (thesis eq. 2.11).
//!
//! The mirror absorbs a laser power `P`; the heat leaves by conduction along
//! `N` elements of cross-section `A` and length `L` to a bath at `T0`, and by
//! radiation from the mirror surface:
//!
//! `T_m - T_0 = P / (N kappa A / L + 4 sigma T_0^3 A_mirror)`   (eq. 2.11)
//!
//! with `A_mirror = 2 pi R^2 + 2 pi R H` the whole surface of a cylinder of
//! radius `R` and thickness `H`. The thesis writes one element's `A`; its
//! "four fibre suspension" shares the conduction among N elements, so the
//! conductance is `N kappa A / L`. Solved for the area of each element:
//!
//! `A = (L / (N kappa)) (P / (T_m - T_0) - 4 sigma T_0^3 A_mirror)`
//!
//! and for a round fibre `r = sqrt(A / pi)`.
//!
//! ## The thesis's numbers
//! With Tm = 20 K, T0 = 4 K, L = 0.25 m, P = 0.5 W, R = 0.14 m, H = 0.12 m,
//! four fibres and the 20 K conductivities of Table 2.3 (sapphire 15700,
//! silicon 4940, niobium 229 W/m/K) this gives radii of 199 um, 355 um and
//! 1.65 mm. The thesis prints 120 um, 220 um and 1 mm: the same ratios
//! (`r` scales as `kappa^(-1/2)`, the radiation term being 1e-4 of the
//! conduction term), but 1.66 times smaller, which would need a 2.75 times
//! larger conductance than eq. 2.11 gives with its stated inputs (about 11
//! elements, or L = 91 mm). The print cannot be reproduced from the stated
//! inputs; gwsus reports the direct evaluation.

use super::{positive, NoiseError};
use crate::constants::SIGMA_SB;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Inputs of eq. 2.11.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct CryoInputs {
    /// Laser power absorbed by the mirror, W.
    pub absorbed_power_w: f64,
    /// Mirror temperature to hold, K.
    pub mirror_temperature_k: f64,
    /// Bath (cryostat) temperature, K.
    pub bath_temperature_k: f64,
    /// Element length, m.
    pub length_m: f64,
    /// Mirror radius, m.
    pub mirror_radius_m: f64,
    /// Mirror thickness, m.
    pub mirror_thickness_m: f64,
    /// Number of elements conducting the heat.
    pub n_elements: usize,
    /// Thermal conductivity of the elements, W/(m K) (the thesis uses the
    /// 20 K values of Table 2.3).
    pub conductivity_w_per_m_k: f64,
}

impl CryoInputs {
    /// The thesis's inputs (sec. 2.3.4) with conductivity `kappa`.
    pub fn thesis(conductivity_w_per_m_k: f64) -> Self {
        CryoInputs {
            absorbed_power_w: 0.5,
            mirror_temperature_k: 20.0,
            bath_temperature_k: 4.0,
            length_m: 0.25,
            mirror_radius_m: 0.14,
            mirror_thickness_m: 0.12,
            n_elements: 4,
            conductivity_w_per_m_k,
        }
    }

    fn validate(&self) -> Result<(), NoiseError> {
        positive("absorbed_power", self.absorbed_power_w)?;
        positive("mirror_temperature", self.mirror_temperature_k)?;
        positive("bath_temperature", self.bath_temperature_k)?;
        positive("length", self.length_m)?;
        positive("mirror_radius", self.mirror_radius_m)?;
        positive("mirror_thickness", self.mirror_thickness_m)?;
        positive("n_elements", self.n_elements as f64)?;
        positive("thermal_conductivity", self.conductivity_w_per_m_k)?;
        if self.mirror_temperature_k <= self.bath_temperature_k {
            return Err(NoiseError::Invalid {
                field: "mirror_temperature",
                value: self.mirror_temperature_k,
                reason: "must be above the bath temperature for heat to flow out",
            });
        }
        Ok(())
    }

    /// Radiating surface of the mirror, `2 pi R^2 + 2 pi R H`, m^2.
    pub fn mirror_area_m2(&self) -> f64 {
        let r = self.mirror_radius_m;
        2.0 * PI * r * r + 2.0 * PI * r * self.mirror_thickness_m
    }

    /// Radiative conductance `4 sigma T0^3 A_mirror`, W/K.
    pub fn radiative_conductance_w_per_k(&self) -> f64 {
        4.0 * SIGMA_SB * self.bath_temperature_k.powi(3) * self.mirror_area_m2()
    }

    /// Cross-sectional area of each element that holds the mirror at
    /// `T_m` (eq. 2.11 solved exactly), m^2.
    ///
    /// Errors: non-positive inputs, `T_m <= T_0`, or radiation alone
    /// already holding the mirror below `T_m` (no conduction needed).
    pub fn element_area_m2(&self) -> Result<f64, NoiseError> {
        self.validate()?;
        let needed = self.absorbed_power_w / (self.mirror_temperature_k - self.bath_temperature_k)
            - self.radiative_conductance_w_per_k();
        if needed <= 0.0 {
            return Err(NoiseError::Invalid {
                field: "absorbed_power",
                value: self.absorbed_power_w,
                reason: "is removed by radiation alone at this mirror temperature; no conduction path is needed",
            });
        }
        Ok(self.length_m * needed / (self.n_elements as f64 * self.conductivity_w_per_m_k))
    }

    /// Radius of round fibres that hold the mirror at `T_m`, m.
    pub fn fibre_radius_m(&self) -> Result<f64, NoiseError> {
        Ok((self.element_area_m2()? / PI).sqrt())
    }

    /// Conductance of the elements, `N kappa A / L`, with elements of area
    /// `element_area_m2` each, W/K (the conduction term of eq. 2.11).
    pub fn conduction_w_per_k(&self, element_area_m2: f64) -> f64 {
        self.n_elements as f64 * self.conductivity_w_per_m_k * element_area_m2 / self.length_m
    }

    /// Eq. 2.11 forward: the mirror temperature with elements of area
    /// `element_area_m2` each, K.
    pub fn mirror_temperature_with_area(&self, element_area_m2: f64) -> f64 {
        let g = self.conduction_w_per_k(element_area_m2) + self.radiative_conductance_w_per_k();
        self.bath_temperature_k + self.absorbed_power_w / g
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::MaterialDb;
    use approx::assert_relative_eq;

    #[test]
    fn closed_form_and_round_trip() {
        let c = CryoInputs::thesis(15700.0);
        let a = c.element_area_m2().unwrap();
        // By hand: L (P/dT - 4 sigma T0^3 A_m) / (N kappa).
        let am = 2.0 * PI * 0.14 * 0.14 + 2.0 * PI * 0.14 * 0.12;
        let by_hand = 0.25 * (0.5 / 16.0 - 4.0 * SIGMA_SB * 64.0 * am) / (4.0 * 15700.0);
        assert_relative_eq!(a, by_hand, max_relative = 1e-14);
        assert_relative_eq!(
            c.mirror_temperature_with_area(a),
            20.0,
            max_relative = 1e-13
        );
        let r = c.fibre_radius_m().unwrap();
        assert_relative_eq!(
            c.mirror_temperature_with_area(PI * r * r),
            20.0,
            max_relative = 1e-13
        );
        // Round trip over a range of targets.
        for tm in [4.5, 10.0, 20.0, 50.0] {
            let c = CryoInputs {
                mirror_temperature_k: tm,
                ..CryoInputs::thesis(229.0)
            };
            let a = c.element_area_m2().unwrap();
            assert_relative_eq!(c.mirror_temperature_with_area(a), tm, max_relative = 1e-12);
        }
    }

    #[test]
    fn thesis_radii_keep_their_ratios() {
        let db = MaterialDb::embedded();
        let r = |name: &str| {
            let k = db
                .get_at(name, 20.0)
                .unwrap()
                .thermal_conductivity_w_per_m_k;
            CryoInputs::thesis(k).fibre_radius_m().unwrap()
        };
        let (sa, si, nb) = (r("sapphire"), r("silicon"), r("niobium"));
        // Thesis: 120 um : 220 um : 1 mm.
        let within = |got: f64, want: f64| (got / want - 1.0).abs() < 0.10;
        assert!(within(si / sa, 220.0 / 120.0), "Si/sapphire {}", si / sa);
        assert!(within(nb / sa, 1000.0 / 120.0), "Nb/sapphire {}", nb / sa);
        assert!(within(nb / si, 1000.0 / 220.0), "Nb/Si {}", nb / si);
        // Absolute values: the direct evaluation, about 1.6x the print.
        assert!((sa - 199e-6).abs() < 1e-6, "{sa}");
        assert!((si - 355e-6).abs() < 1e-6, "{si}");
        assert!((nb - 1.65e-3).abs() < 0.01e-3, "{nb}");
        assert!(within(sa / 120e-6, 1.66) && within(nb / 1e-3, 1.65));
    }

    #[test]
    fn errors() {
        let mut c = CryoInputs::thesis(100.0);
        c.bath_temperature_k = 25.0;
        assert!(c.element_area_m2().is_err());
        let mut c = CryoInputs::thesis(100.0);
        c.absorbed_power_w = 1e-9;
        let e = c.element_area_m2().unwrap_err().to_string();
        assert!(e.contains("radiation"), "{e}");
        let mut c = CryoInputs::thesis(100.0);
        c.length_m = 0.0;
        assert!(c
            .element_area_m2()
            .unwrap_err()
            .to_string()
            .contains("length"));
    }
}
