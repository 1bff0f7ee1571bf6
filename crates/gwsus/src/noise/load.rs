//! Static load of the elements of a simple suspension (thesis sec. 2.3.1).
//!
//! A mass `m` hangs on `N` identical vertical elements; each carries the
//! tension `m g / N`. The stress must stay below the breaking strength (an
//! error otherwise) and should stay below the working stress, the fraction of
//! the breaking strength the thesis deems safe: about 25 % for fused silica,
//! silicon and sapphire, whose strength scatters with handling, and 50 % for
//! steel and niobium (the material's `working_stress_fraction`).

use super::{positive, NoiseError};
use crate::constants::G_N;
use crate::material::Material;
use crate::section::Profile;
use serde::{Deserialize, Serialize};

/// Tension, stress and margins of one element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ElementLoad {
    /// Tension in each element, N.
    pub tension_n: f64,
    /// Cross-sectional area of each element, m^2.
    pub area_m2: f64,
    /// Static axial stress, Pa.
    pub stress_pa: f64,
    /// Breaking strength of the material, Pa.
    pub breaking_strength_pa: f64,
    /// Working stress (safe fraction of the breaking strength), Pa.
    pub working_stress_pa: f64,
    /// Breaking strength over stress (2 means the element could carry
    /// twice its load).
    pub safety_factor: f64,
    /// Stress as a fraction of the breaking strength.
    pub fraction_of_breaking: f64,
    /// Whether the stress exceeds the working stress (a warning, not an
    /// error: thesis sec. 2.3.1 gives the rule as a guide).
    pub above_working_stress: bool,
}

/// Tension per element, N: `m g / N` (the load shared equally).
pub fn tension_per_element(mass_kg: f64, n_elements: usize) -> f64 {
    mass_kg * G_N / n_elements.max(1) as f64
}

/// The static load of each of `n_elements` elements of `profile` carrying
/// `mass_kg`.
///
/// Errors: non-positive mass or zero elements, an impossible profile, or a
/// stress above the breaking strength ([`NoiseError::AboveBreakingStrength`]).
/// A stress above the working stress is flagged in
/// [`ElementLoad::above_working_stress`].
pub fn element_load(
    material: &Material,
    profile: &Profile,
    mass_kg: f64,
    n_elements: usize,
) -> Result<ElementLoad, NoiseError> {
    let load = element_load_unchecked(material, profile, mass_kg, n_elements)?;
    if load.stress_pa > load.breaking_strength_pa {
        return Err(NoiseError::AboveBreakingStrength {
            material: material.name.clone(),
            stress_pa: load.stress_pa,
            breaking_pa: load.breaking_strength_pa,
            tension_n: load.tension_n,
            area_m2: load.area_m2,
        });
    }
    Ok(load)
}

/// [`element_load`] without the breaking-strength check: the load of an
/// element that would break (safety factor below 1), for a report asked to
/// show it ([`crate::report::Overstress::Allow`]). The other checks stay.
pub fn element_load_unchecked(
    material: &Material,
    profile: &Profile,
    mass_kg: f64,
    n_elements: usize,
) -> Result<ElementLoad, NoiseError> {
    positive("mass", mass_kg)?;
    positive("n_elements", n_elements as f64)?;
    profile.validate()?;
    let tension_n = tension_per_element(mass_kg, n_elements);
    let area_m2 = profile.area();
    let stress_pa = tension_n / area_m2;
    let breaking = material.breaking_strength_pa;
    let working = material.working_stress_pa();
    Ok(ElementLoad {
        tension_n,
        area_m2,
        stress_pa,
        breaking_strength_pa: breaking,
        working_stress_pa: working,
        safety_factor: breaking / stress_pa,
        fraction_of_breaking: stress_pa / breaking,
        above_working_stress: stress_pa > working,
    })
}

/// Cross-sectional area per element that puts it exactly at the working
/// stress, m^2: `m g / (N sigma_w)` (the sizing rule of thesis figs. 2.1-2.7).
pub fn area_at_working_stress(material: &Material, mass_kg: f64, n_elements: usize) -> f64 {
    tension_per_element(mass_kg, n_elements) / material.working_stress_pa()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::MaterialDb;
    use approx::assert_relative_eq;

    #[test]
    fn aigo_ribbons() {
        let db = MaterialDb::embedded();
        let nb = db.get("niobium").unwrap();
        let p = Profile::Rectangle {
            thickness: 25e-6,
            width: 3e-3,
        };
        let l = element_load(nb, &p, 4.2, 4).unwrap();
        assert_relative_eq!(l.tension_n, 4.2 * G_N / 4.0, max_relative = 1e-14);
        assert_relative_eq!(l.stress_pa, 4.2 * G_N / 4.0 / 75e-9, max_relative = 1e-12);
        // 137 MPa on 400 MPa: safety factor 2.9, below the 50 % working stress.
        assert!(
            (l.safety_factor - 2.913).abs() < 1e-3,
            "{}",
            l.safety_factor
        );
        assert!(!l.above_working_stress);
    }

    #[test]
    fn working_and_breaking_limits() {
        let db = MaterialDb::embedded();
        let si = db.get("fused-silica").unwrap();
        let a = area_at_working_stress(si, 30.0, 4);
        // 25 % of 4 GPa = 1 GPa carries 73.5 N on 73.5e-9 m^2.
        assert_relative_eq!(a, 30.0 * G_N / 4.0 / 1e9, max_relative = 1e-12);
        let just_over = Profile::Rectangle {
            thickness: 50e-6,
            width: a / 50e-6 * 0.99,
        };
        let l = element_load(si, &just_over, 30.0, 4).unwrap();
        assert!(l.above_working_stress);
        let broken = Profile::Round { radius: 1e-6 };
        let e = element_load(si, &broken, 30.0, 4).unwrap_err();
        assert!(matches!(e, NoiseError::AboveBreakingStrength { .. }));
        assert!(e.to_string().contains("breaking strength"), "{e}");
        assert!(element_load(si, &broken, -1.0, 4).is_err());
        assert!(element_load(si, &broken, 1.0, 0).is_err());
    }
}
