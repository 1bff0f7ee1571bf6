//! Contact pins of removable modular suspension elements (thesis sec. 4.5,
//! figs. 4.19-4.23).
//!
//! A suspension element is bonded into the boss of a pin; the pin's shaft
//! slots into an equatorial hole in the side of the test mass, so that only
//! the test mass's weight presses the pin on the hole at well-defined,
//! high-pressure contacts (no bond, no slip-stick). Frame: the pin's axis is
//! horizontal, radial into the test mass; the element pulls along z
//! (vertical up); `s` is the distance along the pin from its inner end.
//!
//! ```text
//!   hole (depth)          exposed shaft       boss
//!  |=================|-------------------|#########|
//!  s = 0             s = b               s_L (load, boss centre)
//!  inner contact     outer contact (mouth)
//! ```
//!
//! **Peg** (fig. 4.19b): the shaft, of length `b` in the hole, touches the
//! hole at its inner end (pressing on the hole's upper surface) and at the
//! mouth (on the lower surface). The element's tension `T` acts at the
//! boss centre, a lever `a = s_L - b` beyond the mouth. Statics, `sum F = 0`
//! and `sum M = 0` (thesis sec. 4.5):
//!
//! - inner contact force `F_i = T a / b`;
//! - outer contact force `F_o = T (a + b) / b` (so `F_o - F_i = T`).
//!
//! A contact whose pressure reaches the yield strength `sigma_y` has the area
//! `A = F / sigma_y` (the design rule of sec. 4.5: the contact pressure
//! approaches the yield strength, making the contacts well defined).
//!
//! **Deflection**: the pin is an Euler-Bernoulli beam with Timoshenko shear,
//! stepped (shaft diameter `d` to `s_L - boss/2`, the boss beyond), simply
//! supported at the two contacts and loaded by `T` at the boss centre. The
//! deflection at any point is the unit-load (Maxwell-Mohr) integral
//! `delta = int M m / (E I) ds + int V v / (kappa G A) ds`, evaluated exactly
//! per segment (the integrands are polynomials of degree 2 and 0 on each
//! segment; Simpson's rule is exact). The free end of the boss, beyond the
//! load, moves most. For a uniform pin loaded at its end this is the
//! overhanging beam `delta = T a^2 (a + b) / (3 E I)`, and as `b -> 0` the
//! cantilever `T a^3 / (3 E I)`.
//!
//! **Hook** (fig. 4.19a): a single contact; the element leaves the hook at
//! an angle `theta` from vertical in the y-z plane, so that each element
//! carries `T = m g / (n cos theta)`: the angled element is stressed
//! `1 / cos theta` times more than a vertical one (the deterrent the thesis
//! names), and the single contact carries the whole tension.
//!
//! The contact mechanics (Hertz or plastic indentation), the slit in the
//! boss and the hole's own compliance are not modelled.

use crate::constants::G_N;
use thiserror::Error;

/// An error in a pin design: the field at fault and what is wrong.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PinError {
    /// A value out of its physical range.
    #[error("{field} = {value}: {reason}")]
    Invalid {
        /// The field, as a pin file spells it.
        field: String,
        /// The value given (SI).
        value: f64,
        /// What would be valid.
        reason: String,
    },
}

fn invalid(field: &str, value: f64, reason: impl Into<String>) -> PinError {
    PinError::Invalid {
        field: field.to_string(),
        value,
        reason: reason.into(),
    }
}

/// How the element meets the test mass (thesis fig. 4.19).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Variant {
    /// A peg at each end of a vertical element: two contacts per pin.
    Peg,
    /// A hook with one contact; the element leaves it at `angle_rad` from
    /// vertical in the y-z plane.
    Hook {
        /// Angle of the element from vertical, rad.
        angle_rad: f64,
    },
}

/// The geometry and material of a pin (SI units).
#[derive(Clone, Debug, PartialEq)]
pub struct PinGeometry {
    /// Shaft diameter, m (3 mm in the thesis).
    pub shaft_diameter_m: f64,
    /// Shaft length inside the hole, from the inner contact to the mouth, m
    /// (at most the hole depth, 6 mm).
    pub inserted_length_m: f64,
    /// Shaft length between the hole's mouth and the boss, m.
    pub exposed_length_m: f64,
    /// Boss diameter, m (4 mm).
    pub boss_diameter_m: f64,
    /// Boss length, m (4 mm); the element is bonded at its centre.
    pub boss_length_m: f64,
    /// Young's modulus of the pin, Pa.
    pub youngs_modulus_pa: f64,
    /// Poisson ratio of the pin (for the shear modulus).
    pub poisson_ratio: f64,
    /// Yield strength of the pin, Pa (niobium: 105 MPa, thesis sec. 4.5).
    pub yield_strength_pa: f64,
}

/// A pin design: geometry, how it is loaded, and the element it carries.
#[derive(Clone, Debug, PartialEq)]
pub struct PinDesign {
    /// The pin.
    pub geometry: PinGeometry,
    /// Peg or hook.
    pub variant: Variant,
    /// Suspended mass, kg (4.2 kg for AIGO).
    pub mass_kg: f64,
    /// Number of pins that share the weight at the test mass.
    pub pins: usize,
    /// Cross-sectional area of the element, m^2, when its stress is wanted.
    pub element_area_m2: Option<f64>,
    /// Breaking strength of the element, Pa, for its safety factor.
    pub element_breaking_strength_pa: Option<f64>,
}

/// The results for one pin.
#[derive(Clone, Debug, PartialEq)]
pub struct PinResult {
    /// Tension of the element on this pin, N.
    pub element_tension_n: f64,
    /// Vertical load on the pin, N (`m g / n`).
    pub vertical_load_n: f64,
    /// Lever of the load beyond the outer contact, m (peg).
    pub lever_m: f64,
    /// Span between the two contacts, m (peg).
    pub span_m: f64,
    /// Contact forces, N: `[inner, outer]` for a peg, `[hook]` for a hook.
    pub contact_forces_n: Vec<f64>,
    /// Contact areas at the yield strength, m^2 (same order).
    pub contact_areas_m2: Vec<f64>,
    /// Residual of `sum F` over the load, for the record (0 to rounding).
    pub force_balance: f64,
    /// Residual of `sum M` about the outer contact over `T a`.
    pub moment_balance: f64,
    /// Largest bending moment in the pin, N m (at the outer contact).
    pub max_moment_n_m: f64,
    /// Largest bending stress in the pin, Pa (`32 M / (pi d^3)` there).
    pub max_bending_stress_pa: f64,
    /// Deflection at the boss's free end, bending part, m.
    pub end_deflection_bending_m: f64,
    /// Deflection at the boss's free end, shear part, m.
    pub end_deflection_shear_m: f64,
    /// Deflection at the load point (bending + shear), m.
    pub load_deflection_m: f64,
    /// Element stress, Pa, when its area is known.
    pub element_stress_pa: Option<f64>,
    /// Element stress over that of a vertical element of the same load
    /// (`1 / cos theta`; 1 for a peg).
    pub element_stress_factor: f64,
    /// Element safety factor (breaking strength over stress), when known.
    pub element_safety_factor: Option<f64>,
}

impl PinResult {
    /// Total deflection at the boss's free end, m (the pin's largest).
    pub fn end_deflection_m(&self) -> f64 {
        self.end_deflection_bending_m + self.end_deflection_shear_m
    }
}

/// Shear coefficient of a solid circular section (Cowper 1966),
/// `kappa = 6 (1 + nu) / (7 + 6 nu)`.
pub fn circular_shear_coefficient(nu: f64) -> f64 {
    6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)
}

impl PinGeometry {
    /// Check every field (finite, positive, in range); the error names it.
    pub fn validate(&self) -> Result<(), PinError> {
        let pos = [
            ("pin.diameter", self.shaft_diameter_m),
            ("pin.inserted_length", self.inserted_length_m),
            ("pin.boss_diameter", self.boss_diameter_m),
            ("pin.boss_length", self.boss_length_m),
            ("pin.youngs_modulus", self.youngs_modulus_pa),
            ("pin.yield_strength", self.yield_strength_pa),
        ];
        for (f, v) in pos {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(f, v, "must be finite and positive"));
            }
        }
        if !(self.exposed_length_m.is_finite() && self.exposed_length_m >= 0.0) {
            return Err(invalid(
                "pin.exposed_length",
                self.exposed_length_m,
                "must be finite and >= 0",
            ));
        }
        if !(self.poisson_ratio > -1.0 && self.poisson_ratio < 0.5) {
            return Err(invalid(
                "pin.poisson_ratio",
                self.poisson_ratio,
                "must be in (-1, 0.5)",
            ));
        }
        if self.yield_strength_pa >= self.youngs_modulus_pa {
            return Err(invalid(
                "pin.yield_strength",
                self.yield_strength_pa,
                format!(
                    "is not below the Young's modulus {:.4e} Pa",
                    self.youngs_modulus_pa
                ),
            ));
        }
        Ok(())
    }

    /// Distance of the load (boss centre) from the inner end, m.
    pub fn load_position_m(&self) -> f64 {
        self.inserted_length_m + self.exposed_length_m + 0.5 * self.boss_length_m
    }

    /// Total length of the pin, m.
    pub fn length_m(&self) -> f64 {
        self.inserted_length_m + self.exposed_length_m + self.boss_length_m
    }

    /// Segments `(from, to, diameter)` along the pin.
    fn segments(&self) -> [(f64, f64, f64); 2] {
        let boss = self.inserted_length_m + self.exposed_length_m;
        [
            (0.0, boss, self.shaft_diameter_m),
            (boss, self.length_m(), self.boss_diameter_m),
        ]
    }
}

/// A beam on supports at `s = 0` and `s = b`; bending moment and shear
/// force at `s` from a unit downward load at `s_p` (>= b, the overhang) or
/// a unit clockwise couple there (`couple = true`). Sign: sagging positive.
fn unit_actions(s: f64, b: f64, s_p: f64, couple: bool) -> (f64, f64) {
    if couple {
        // couple C = 1 at s_p: reactions R0 = 1/b (down), Rb = 1/b (up)
        // moment about supports; beyond s_p nothing; between b and s_p the
        // moment is -1 (hogging), inside the span linear from 0 to -1.
        if s <= b {
            (-s / b, -1.0 / b)
        } else if s <= s_p {
            (-1.0, 0.0)
        } else {
            (0.0, 0.0)
        }
    } else {
        let a = s_p - b;
        if s <= b {
            // reaction at 0 is a/b downward: M = -(a/b) s, V = -(a/b)
            (-(a / b) * s, -a / b)
        } else if s <= s_p {
            (-(s_p - s), 1.0)
        } else {
            (0.0, 0.0)
        }
    }
}

/// The Maxwell-Mohr integrals of the load case `T` at `s_l` against the
/// virtual case (a unit load or couple at `s_p`), split into bending and
/// shear parts. Exact: on each piece between breakpoints the moments are
/// linear, so `M m` is quadratic (Simpson exact) and `V v` constant.
fn mohr(g: &PinGeometry, t: f64, s_p: f64, couple: bool) -> (f64, f64) {
    let b = g.inserted_length_m;
    let s_l = g.load_position_m();
    let e = g.youngs_modulus_pa;
    let gm = e / (2.0 * (1.0 + g.poisson_ratio));
    let kappa = circular_shear_coefficient(g.poisson_ratio);
    let mut cuts = vec![0.0, b, s_l, s_p, g.length_m()];
    for (from, to, _) in g.segments() {
        cuts.push(from);
        cuts.push(to);
    }
    cuts.sort_by(|x, y| x.total_cmp(y));
    cuts.dedup();
    let (mut bend, mut shear) = (0.0, 0.0);
    for w in cuts.windows(2) {
        let (x0, x1) = (w[0], w[1]);
        if x1 <= x0 {
            continue;
        }
        let xm = 0.5 * (x0 + x1);
        let d = g
            .segments()
            .iter()
            .find(|(f, to, _)| xm >= *f && xm <= *to)
            .map(|s| s.2)
            .unwrap_or(g.shaft_diameter_m);
        let i = std::f64::consts::PI * d.powi(4) / 64.0;
        let area = std::f64::consts::PI * d * d / 4.0;
        let f = |x: f64| {
            let (m, _) = unit_actions(x, b, s_l, false);
            let (mv, _) = unit_actions(x, b, s_p, couple);
            t * m * mv
        };
        bend += (x1 - x0) / 6.0 * (f(x0) + 4.0 * f(xm) + f(x1)) / (e * i);
        let (_, v) = unit_actions(xm, b, s_l, false);
        let (_, vv) = unit_actions(xm, b, s_p, couple);
        shear += (x1 - x0) * t * v * vv / (kappa * gm * area);
    }
    (bend, shear)
}

/// Deflection (downward, along -z) at `s` of a pin loaded by `t` at the
/// boss centre, bending and shear parts, m. `s` must be at or beyond the
/// outer contact.
pub fn deflection_at(g: &PinGeometry, t: f64, s: f64) -> (f64, f64) {
    let s_l = g.load_position_m();
    if s <= s_l {
        mohr(g, t, s, false)
    } else {
        // beyond the load the pin is straight: delta(s_l) + theta (s - s_l)
        let (b0, s0) = mohr(g, t, s_l, false);
        let (bt, st) = mohr(g, t, s_l, true);
        (b0 + bt * (s - s_l), s0 + st * (s - s_l))
    }
}

/// The deflection curve along the pin, `(s, delta)` in m, for a plot: the
/// bending part from the supports outward (the in-hole span rises
/// slightly, the overhang drops).
pub fn deflection_curve(g: &PinGeometry, t: f64, points: usize) -> Vec<(f64, f64)> {
    let l = g.length_m();
    let b = g.inserted_length_m;
    (0..points.max(2))
        .map(|k| {
            let s = l * k as f64 / (points.max(2) - 1) as f64;
            // inside the span, superpose: deflection of a simply supported
            // beam under the end moment T a (hogging), uniform shaft.
            let delta = if s >= b {
                deflection_at(g, t, s).0
            } else {
                let a = g.load_position_m() - b;
                let ei =
                    g.youngs_modulus_pa * std::f64::consts::PI * g.shaft_diameter_m.powi(4) / 64.0;
                // w(s) = -M0 s (b^2 - s^2) / (6 E I b), M0 = T a at s = b
                -t * a * s * (b * b - s * s) / (6.0 * ei * b)
            };
            (s, delta)
        })
        .collect()
}

impl PinDesign {
    /// Solve the statics and the pin's bending (thesis sec. 4.5).
    pub fn solve(&self) -> Result<PinResult, PinError> {
        let g = &self.geometry;
        g.validate()?;
        if !(self.mass_kg.is_finite() && self.mass_kg > 0.0) {
            return Err(invalid(
                "load.mass",
                self.mass_kg,
                "must be finite and positive",
            ));
        }
        if self.pins == 0 || self.pins > 64 {
            return Err(invalid(
                "load.pins",
                self.pins as f64,
                "must be between 1 and 64",
            ));
        }
        let w = self.mass_kg * G_N / self.pins as f64;
        let (tension, factor) = match self.variant {
            Variant::Peg => (w, 1.0),
            Variant::Hook { angle_rad } => {
                if !(angle_rad.is_finite() && (0.0..1.4).contains(&angle_rad)) {
                    return Err(invalid(
                        "pin.angle",
                        angle_rad,
                        "must be between 0 and 80 deg (1.4 rad) from vertical",
                    ));
                }
                (w / angle_rad.cos(), 1.0 / angle_rad.cos())
            }
        };
        let b = g.inserted_length_m;
        let a = g.load_position_m() - b;
        let sy = g.yield_strength_pa;
        let (forces, fb, mb) = match self.variant {
            Variant::Peg => {
                let fi = w * a / b;
                let fo = w * (a + b) / b;
                // sum F (up positive, the outer contact pushes up on the pin,
                // the inner down, the element pulls down... as loaded):
                let sum_f = fo - fi - w;
                // sum M about the outer contact: F_i b - W a
                let sum_m = fi * b - w * a;
                (
                    vec![fi, fo],
                    sum_f / w,
                    sum_m / (w * a.max(f64::MIN_POSITIVE)),
                )
            }
            Variant::Hook { .. } => (vec![tension], 0.0, 0.0),
        };
        let areas = forces.iter().map(|f| f / sy).collect();
        // The hook's single contact takes no moment: it is not a beam on
        // two supports; its bending is not modelled.
        let (max_m, sigma, end_b, end_s, load_d) = match self.variant {
            Variant::Peg => {
                let m = w * a;
                let d = g.shaft_diameter_m;
                let sigma = 32.0 * m / (std::f64::consts::PI * d.powi(3));
                let (eb, es) = deflection_at(g, w, g.length_m());
                let (lb, ls) = deflection_at(g, w, g.load_position_m());
                (m, sigma, eb, es, lb + ls)
            }
            Variant::Hook { .. } => (0.0, 0.0, 0.0, 0.0, 0.0),
        };
        let stress = match self.element_area_m2 {
            Some(area) if !(area.is_finite() && area > 0.0) => {
                return Err(invalid("element.area", area, "must be finite and positive"))
            }
            Some(area) => Some(tension / area),
            None => None,
        };
        let safety = match (stress, self.element_breaking_strength_pa) {
            (Some(s), Some(bs)) => Some(bs / s),
            _ => None,
        };
        Ok(PinResult {
            element_tension_n: tension,
            vertical_load_n: w,
            lever_m: a,
            span_m: b,
            contact_forces_n: forces,
            contact_areas_m2: areas,
            force_balance: fb,
            moment_balance: mb,
            max_moment_n_m: max_m,
            max_bending_stress_pa: sigma,
            end_deflection_bending_m: end_b,
            end_deflection_shear_m: end_s,
            load_deflection_m: load_d,
            element_stress_pa: stress,
            element_stress_factor: factor,
            element_safety_factor: safety,
        })
    }
}

/// The equatorial-hole loss budget of Gras et al. (thesis ref. [116]): for
/// the AIGO beam radius of 20 mm, a loss angle at the surface of the holes
/// up to 4e-3 raises the test-mass thermal noise by no more than 10 %.
pub const HOLE_LOSS_BUDGET: f64 = 4e-3;

/// Surface area of one blind round hole (wall and bottom), m^2: the area
/// whose loss the budget above bounds.
pub fn hole_surface_m2(diameter_m: f64, depth_m: f64) -> f64 {
    std::f64::consts::PI * diameter_m * depth_m + std::f64::consts::PI * diameter_m.powi(2) / 4.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn aigo() -> PinGeometry {
        PinGeometry {
            shaft_diameter_m: 3e-3,
            inserted_length_m: 6e-3,
            exposed_length_m: 6e-3,
            boss_diameter_m: 4e-3,
            boss_length_m: 4e-3,
            youngs_modulus_pa: 105e9,
            poisson_ratio: 0.40,
            yield_strength_pa: 105e6,
        }
    }

    fn peg(g: PinGeometry) -> PinDesign {
        PinDesign {
            geometry: g,
            variant: Variant::Peg,
            mass_kg: 4.2,
            pins: 4,
            element_area_m2: None,
            element_breaking_strength_pa: None,
        }
    }

    /// Statics: the contact forces balance the load and the moment (1e-12),
    /// and the areas are force over yield.
    #[test]
    fn contacts_balance_load_and_moment() {
        let r = peg(aigo()).solve().unwrap();
        let (fi, fo) = (r.contact_forces_n[0], r.contact_forces_n[1]);
        let w = 4.2 * G_N / 4.0;
        assert!((fo - fi - w).abs() <= 1e-12 * w);
        // moments about the inner end: F_o b = W (a + b)
        assert!((fo * r.span_m - w * (r.lever_m + r.span_m)).abs() <= 1e-12 * w * 0.014);
        for (f, a) in r.contact_forces_n.iter().zip(&r.contact_areas_m2) {
            assert!((a * 105e6 - f).abs() <= 1e-12 * f);
        }
        assert!(r.force_balance.abs() < 1e-12 && r.moment_balance.abs() < 1e-12);
    }

    /// A uniform pin (boss as thick as the shaft) loaded at its end: the
    /// overhanging beam `T a^2 (a + b) / (3 E I)` (bending) and the shear
    /// part `T (a + a^2 / b) / (kappa G A)` (from the unit-load integral
    /// with V = a/b in the span and 1 on the overhang), both to 1e-12.
    #[test]
    fn uniform_pin_is_the_overhanging_beam() {
        let mut g = aigo();
        g.boss_diameter_m = g.shaft_diameter_m;
        g.boss_length_m = 1e-12; // the load at the end
        let t = 10.0;
        let (b, a) = (g.inserted_length_m, g.exposed_length_m);
        let i = std::f64::consts::PI * 3e-3f64.powi(4) / 64.0;
        let area = std::f64::consts::PI * 9e-6 / 4.0;
        let (bend, shear) = deflection_at(&g, t, g.length_m());
        let exact = t * a * a * (a + b) / (3.0 * g.youngs_modulus_pa * i);
        assert!((bend - exact).abs() <= 1e-9 * exact, "{bend} vs {exact}");
        let gm = g.youngs_modulus_pa / (2.0 * 1.4);
        let k = circular_shear_coefficient(0.4);
        let exact_s = t * (a + a * a / b) / (k * gm * area);
        assert!(
            (shear - exact_s).abs() <= 1e-9 * exact_s,
            "{shear} vs {exact_s}"
        );
    }

    /// As the span shrinks the overhang becomes the cantilever
    /// `T a^3 / (3 E I)`: the rotation at the mouth, `T a b / (3 E I)`,
    /// vanishes with `b`.
    #[test]
    fn short_span_is_the_cantilever() {
        let mut g = aigo();
        g.boss_diameter_m = g.shaft_diameter_m;
        g.boss_length_m = 1e-12;
        g.inserted_length_m = 1e-7;
        let t = 10.0;
        let a = g.exposed_length_m;
        let i = std::f64::consts::PI * 3e-3f64.powi(4) / 64.0;
        let (bend, _) = deflection_at(&g, t, g.length_m());
        let cantilever = t * a.powi(3) / (3.0 * g.youngs_modulus_pa * i);
        assert!(
            (bend / cantilever - 1.0).abs() < 1e-4,
            "{bend} vs {cantilever}"
        );
    }

    /// The stiffer boss deflects less than a uniform shaft, and beyond the
    /// load the pin is straight (deflection linear in s).
    #[test]
    fn boss_is_stiffer_and_end_is_straight() {
        let g = aigo();
        let mut u = g.clone();
        u.boss_diameter_m = u.shaft_diameter_m;
        let (stepped, _) = deflection_at(&g, 10.0, g.length_m());
        let (uniform, _) = deflection_at(&u, 10.0, u.length_m());
        assert!(stepped < uniform && stepped > 0.5 * uniform);
        let s_l = g.load_position_m();
        let d = |s: f64| deflection_at(&g, 10.0, s).0;
        let (d0, d1, d2) = (d(s_l), d(s_l + 1e-3), d(s_l + 2e-3));
        assert!(((d2 - d1) - (d1 - d0)).abs() < 1e-9 * d0);
    }

    /// The hook: one contact carrying the whole tension, the element
    /// stressed 1 / cos(theta) more.
    #[test]
    fn hook_stresses_the_element_more() {
        let mut d = peg(aigo());
        d.variant = Variant::Hook { angle_rad: 0.3 };
        d.element_area_m2 = Some(1e-6);
        let r = d.solve().unwrap();
        let w = 4.2 * G_N / 4.0;
        assert!((r.element_tension_n - w / 0.3f64.cos()).abs() < 1e-12 * w);
        assert_eq!(r.contact_forces_n.len(), 1);
        assert!((r.element_stress_factor - 1.0 / 0.3f64.cos()).abs() < 1e-15);
        assert!((r.element_stress_pa.unwrap() - r.element_tension_n / 1e-6).abs() < 1e-6);
    }

    #[test]
    fn bad_values_name_the_field() {
        let mut g = aigo();
        g.inserted_length_m = -1e-3;
        let e = peg(g).solve().unwrap_err().to_string();
        assert!(e.contains("pin.inserted_length"), "{e}");
        let mut d = peg(aigo());
        d.pins = 0;
        assert!(d.solve().unwrap_err().to_string().contains("load.pins"));
        let mut d = peg(aigo());
        d.variant = Variant::Hook { angle_rad: 1.5 };
        assert!(d.solve().unwrap_err().to_string().contains("pin.angle"));
    }
}
