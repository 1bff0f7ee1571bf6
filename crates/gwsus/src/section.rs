//! Cross-section geometry of suspension elements.
//!
//! A [`Profile`] is the shape of a uniform cross-section: a round fibre, a
//! rectangle (ribbon or bar) or a tube. Its local axes are `a` (the
//! thickness direction of a rectangle) and `b` (the width direction); how a
//! profile is turned about the element axis in the global frame (x along the
//! beam, y transverse, z vertical up) is the business of the element that
//! uses it.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Shape of a uniform cross-section, SI units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Profile {
    /// Solid round fibre or wire.
    Round {
        /// radius, m
        #[serde(rename(serialize = "radius_m"))]
        radius: f64,
    },
    /// Solid rectangle: a ribbon (thickness << width) or a bar.
    Rectangle {
        /// dimension along the local `a` axis (the thin one of a ribbon), m
        #[serde(rename(serialize = "thickness_m"))]
        thickness: f64,
        /// dimension along the local `b` axis, m
        #[serde(rename(serialize = "width_m"))]
        width: f64,
    },
    /// Hollow round tube.
    Tube {
        /// outer radius, m
        #[serde(rename(serialize = "outer_radius_m"))]
        outer_radius: f64,
        /// wall thickness, m (less than the outer radius)
        #[serde(rename(serialize = "wall_m"))]
        wall: f64,
    },
}

/// Direction of bending of a cross-section, in its local axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum BendDir {
    /// Displacement along the local `a` axis: strain varies across the
    /// thickness (the soft, low-loss direction of a ribbon).
    AcrossThickness,
    /// Displacement along the local `b` axis: strain varies across the width.
    AcrossWidth,
}

/// A motion of an element, for loss purposes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Motion {
    /// Transverse bending (pendulum and violin modes).
    Bending(BendDir),
    /// Axial stretch (bounce modes): uniform strain over the section.
    Stretch,
    /// Torsion about the element axis.
    Torsion,
}

/// Error for a cross-section that cannot exist.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cross-section: {field} = {value} m {reason}")]
pub struct ProfileError {
    /// the offending dimension
    pub field: &'static str,
    /// its value
    pub value: f64,
    /// what is wrong
    pub reason: &'static str,
}

impl Profile {
    /// The one shape given among a round fibre's radius, a rectangle's
    /// (thickness, width) and a tube's (outer radius, wall), SI; `None`
    /// when none or more than one is given (the caller names its own
    /// arguments in the message). Not validated: see [`Profile::validate`].
    pub fn one_of(
        radius: Option<f64>,
        rectangle: Option<(f64, f64)>,
        tube: Option<(f64, f64)>,
    ) -> Option<Profile> {
        match (radius, rectangle, tube) {
            (Some(radius), None, None) => Some(Profile::Round { radius }),
            (None, Some((thickness, width)), None) => Some(Profile::Rectangle { thickness, width }),
            (None, None, Some((outer_radius, wall))) => Some(Profile::Tube { outer_radius, wall }),
            _ => None,
        }
    }

    /// Check that all dimensions are positive and finite (and the wall thinner
    /// than the radius).
    pub fn validate(&self) -> Result<(), ProfileError> {
        let pos = |field, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(ProfileError {
                    field,
                    value,
                    reason: "must be positive",
                })
            }
        };
        match *self {
            Profile::Round { radius } => pos("radius", radius),
            Profile::Rectangle { thickness, width } => {
                pos("thickness", thickness)?;
                pos("width", width)
            }
            Profile::Tube { outer_radius, wall } => {
                pos("outer_radius", outer_radius)?;
                pos("wall", wall)?;
                if wall >= outer_radius {
                    return Err(ProfileError {
                        field: "wall",
                        value: wall,
                        reason: "must be less than the outer radius",
                    });
                }
                Ok(())
            }
        }
    }

    /// Cross-sectional area, m^2.
    pub fn area(&self) -> f64 {
        match *self {
            Profile::Round { radius } => PI * radius * radius,
            Profile::Rectangle { thickness, width } => thickness * width,
            Profile::Tube { outer_radius, wall } => {
                let ri = outer_radius - wall;
                PI * (outer_radius * outer_radius - ri * ri)
            }
        }
    }

    /// Perimeter (outer plus inner surface, per unit length), m.
    pub fn perimeter(&self) -> f64 {
        match *self {
            Profile::Round { radius } => 2.0 * PI * radius,
            Profile::Rectangle { thickness, width } => 2.0 * (thickness + width),
            Profile::Tube { outer_radius, wall } => 2.0 * PI * (2.0 * outer_radius - wall),
        }
    }

    /// Volume-to-surface ratio V/S = area / perimeter, m (thesis eq. 2.5).
    pub fn volume_to_surface(&self) -> f64 {
        self.area() / self.perimeter()
    }

    /// Second moment of area for bending in direction `dir`, m^4
    /// (thesis eq. 2.14: pi r^4 / 4 for fibres, w t^3 / 12 for ribbons).
    pub fn second_moment(&self, dir: BendDir) -> f64 {
        match *self {
            Profile::Round { radius } => PI * radius.powi(4) / 4.0,
            Profile::Rectangle { thickness, width } => match dir {
                BendDir::AcrossThickness => width * thickness.powi(3) / 12.0,
                BendDir::AcrossWidth => thickness * width.powi(3) / 12.0,
            },
            Profile::Tube { outer_radius, wall } => {
                let ri = outer_radius - wall;
                PI * (outer_radius.powi(4) - ri.powi(4)) / 4.0
            }
        }
    }

    /// Polar second moment I_a + I_b, m^4.
    pub fn polar_moment(&self) -> f64 {
        self.second_moment(BendDir::AcrossThickness) + self.second_moment(BendDir::AcrossWidth)
    }

    /// St Venant torsion constant J, m^4 (G J is the torsional rigidity).
    ///
    /// Round and tube: the polar moment (exact). Rectangle: the series of
    /// Timoshenko & Goodier for a rectangle of sides h <= b,
    /// J = b h^3 [1/3 - (64/pi^5) (h/b) sum_odd tanh(n pi b / 2h)/n^5],
    /// which includes the thin-rectangle correction 1/3 (1 - 0.630 h/b).
    pub fn torsion_constant(&self) -> f64 {
        match *self {
            Profile::Round { .. } | Profile::Tube { .. } => self.polar_moment(),
            Profile::Rectangle { thickness, width } => {
                let (h, b) = if thickness <= width {
                    (thickness, width)
                } else {
                    (width, thickness)
                };
                let mut sum = 0.0;
                let mut n = 1.0_f64;
                while n < 200.0 {
                    let term = (n * PI * b / (2.0 * h)).tanh() / n.powi(5);
                    sum += term;
                    if term < 1e-18 * sum {
                        break;
                    }
                    n += 2.0;
                }
                b * h.powi(3) * (1.0 / 3.0 - 64.0 / PI.powi(5) * (h / b) * sum)
            }
        }
    }

    /// The dimension across which heat diffuses when the section bends in
    /// `dir` (radius, thickness, width or tube mean radius), m.
    pub fn bending_depth(&self, dir: BendDir) -> f64 {
        match *self {
            Profile::Round { radius } => radius,
            Profile::Rectangle { thickness, width } => match dir {
                BendDir::AcrossThickness => thickness,
                BendDir::AcrossWidth => width,
            },
            Profile::Tube { outer_radius, wall } => outer_radius - wall / 2.0,
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn one_of_takes_exactly_one_shape() {
        use super::Profile;
        assert_eq!(
            Profile::one_of(None, Some((25e-6, 3e-3)), None),
            Some(Profile::Rectangle {
                thickness: 25e-6,
                width: 3e-3
            })
        );
        assert_eq!(
            Profile::one_of(None, None, Some((1e-3, 1e-4))),
            Some(Profile::Tube {
                outer_radius: 1e-3,
                wall: 1e-4
            })
        );
        assert_eq!(Profile::one_of(None, None, None), None);
        assert_eq!(Profile::one_of(Some(2e-4), Some((25e-6, 3e-3)), None), None);
    }

    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn closed_forms() {
        let r = Profile::Round { radius: 1e-3 };
        assert_relative_eq!(r.volume_to_surface(), 0.5e-3, max_relative = 1e-14);
        assert_relative_eq!(r.torsion_constant(), PI * 1e-12 / 2.0, max_relative = 1e-14);
        let rib = Profile::Rectangle {
            thickness: 25e-6,
            width: 3e-3,
        };
        assert_relative_eq!(
            rib.volume_to_surface(),
            25e-6 * 3e-3 / (2.0 * (25e-6 + 3e-3)),
            max_relative = 1e-14
        );
        // Thin-rectangle limit: J -> b h^3 / 3 (1 - 0.630 h / b).
        let h: f64 = 25e-6;
        let b: f64 = 3e-3;
        assert_relative_eq!(
            rib.torsion_constant(),
            b * h.powi(3) / 3.0 * (1.0 - 0.630 * h / b),
            max_relative = 1e-4
        );
        // Square: J = 0.1406 a^4 (Roark).
        let sq = Profile::Rectangle {
            thickness: 1.0,
            width: 1.0,
        };
        assert_relative_eq!(sq.torsion_constant(), 0.1406, max_relative = 1e-3);
        // Thin tube: J = 2 pi R^3 t.
        let t = Profile::Tube {
            outer_radius: 3.8e-3,
            wall: 25e-6,
        };
        let rm: f64 = 3.8e-3 - 12.5e-6;
        assert_relative_eq!(
            t.torsion_constant(),
            2.0 * PI * rm.powi(3) * 25e-6,
            max_relative = 1e-4
        );
        assert_relative_eq!(t.volume_to_surface(), 12.5e-6, max_relative = 1e-12);
    }

    #[test]
    fn rejects_impossible_sections() {
        assert!(Profile::Round { radius: 0.0 }.validate().is_err());
        assert!(Profile::Rectangle {
            thickness: -1.0,
            width: 1.0
        }
        .validate()
        .is_err());
        assert!(Profile::Tube {
            outer_radius: 1e-3,
            wall: 2e-3
        }
        .validate()
        .is_err());
        assert!(Profile::Round { radius: f64::NAN }.validate().is_err());
    }
}
