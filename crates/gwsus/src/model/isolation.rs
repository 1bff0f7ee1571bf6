//! The isolation-chain schema: the stages of a loop file's plant
//! (`[plant] chain = [...]`, docs/control.md), resolved into the typed
//! [`Stage`]s of [`crate::isolation`]. Every length, mass and stiffness
//! takes an SI number or a string with a unit (`"0.5 m"`, `"120 N/m"`); the
//! field names and aliases are those docs/control.md lists.

use crate::isolation::{ColumnEnds, Damping, Restoring, Stage, Wires};
use crate::units::{
    Frequency, Inertia, Length, Mass, Pressure, RotationalStiffness, Stiffness, Time,
};
use serde::Deserialize;

/// `damping = "structural" | "viscous"`: how a stage's `q` loss acts
/// ([`Damping`]).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DampingSpec {
    /// Frequency-independent loss angle 1/Q.
    #[default]
    Structural,
    /// Velocity damping with the given Q at the stage's own resonance.
    Viscous,
}

impl From<DampingSpec> for Damping {
    fn from(d: DampingSpec) -> Damping {
        match d {
            DampingSpec::Structural => Damping::Structural,
            DampingSpec::Viscous => Damping::Viscous,
        }
    }
}

/// `ends = "clamped" | "pinned"` of an Euler spring ([`ColumnEnds`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ColumnEndsSpec {
    /// Clamped at both ends.
    #[default]
    Clamped,
    /// Pinned at both ends.
    Pinned,
}

impl From<ColumnEndsSpec> for ColumnEnds {
    fn from(e: ColumnEndsSpec) -> ColumnEnds {
        match e {
            ColumnEndsSpec::Clamped => ColumnEnds::Clamped,
            ColumnEndsSpec::Pinned => ColumnEnds::Pinned,
        }
    }
}

/// `wires = { ... }` of a pendulum stage ([`Wires`]).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WiresSpec {
    /// Number of wires sharing the load, 1 to 10000.
    #[serde(deserialize_with = "crate::model::de::count::range::<1, 10000, _>")]
    pub count: usize,
    /// Wire diameter (round wire).
    pub diameter: Length,
    /// Young's modulus.
    pub youngs_modulus: Pressure,
    /// Loss angle of the wire material.
    #[serde(default)]
    pub loss_angle: f64,
}

impl From<WiresSpec> for Wires {
    fn from(w: WiresSpec) -> Wires {
        Wires {
            count: w.count,
            diameter: w.diameter.si,
            youngs_modulus: w.youngs_modulus.si,
            loss_angle: w.loss_angle,
        }
    }
}

/// `restoring = { kind = "...", ... }`: a stage's restoring element
/// ([`Restoring`], whose variants document the physics).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum RestoringSpec {
    /// A simple pendulum ([`Restoring::Pendulum`]).
    Pendulum {
        /// Length.
        #[serde(alias = "length")]
        length_m: Length,
        /// Wires (elastic stiffness and loss); none: an ideal string.
        #[serde(default)]
        wires: Option<WiresSpec>,
    },
    /// An inverted pendulum ([`Restoring::InvertedPendulum`]).
    InvertedPendulum {
        /// Leg length.
        #[serde(alias = "length")]
        length_m: Length,
        /// Flexure stiffness referred to the top (or give `flexure_angular`).
        #[serde(default, alias = "flexure")]
        flexure_n_per_m: Option<Stiffness>,
        /// Total angular flexure stiffness.
        #[serde(default)]
        flexure_angular: Option<RotationalStiffness>,
        /// Loss angle of the flexure.
        #[serde(default)]
        flexure_loss_angle: f64,
        /// Mass of the legs.
        #[serde(default)]
        leg_mass: Option<Mass>,
        /// Height of the legs' centre of mass above the flexure.
        #[serde(default)]
        leg_cm: Option<Length>,
        /// Moment of inertia of the legs about the flexure.
        #[serde(default)]
        leg_inertia: Option<Inertia>,
    },
    /// A spring of given stiffness ([`Restoring::Spring`]).
    Spring {
        /// Stiffness.
        #[serde(alias = "stiffness")]
        stiffness_n_per_m: Stiffness,
    },
    /// A stage given by its resonance ([`Restoring::Resonance`]).
    Resonance {
        /// Resonance.
        #[serde(alias = "f0")]
        f0_hz: Frequency,
    },
    /// A Roberts linkage ([`Restoring::RobertsLinkage`]).
    RobertsLinkage {
        /// Arm length.
        arm_length: Length,
        /// Distance between the frame pivots of the arms.
        top_separation: Length,
        /// Distance between the arm joints on the bar.
        bottom_separation: Length,
        /// Load point below the bar centre (negative: above).
        #[serde(default)]
        drop: Option<Length>,
    },
    /// A LaCoste vertical stage ([`Restoring::Lacoste`]).
    Lacoste {
        /// Boom length, pivot to load.
        boom_length: Length,
        /// Spring attachment along the boom from the pivot.
        spring_attach: Length,
        /// Spring anchor height above the pivot.
        spring_anchor_height: Length,
        /// Residual natural length of the spring.
        spring_natural_length: Length,
        /// Loss angle of the spring.
        #[serde(default)]
        spring_loss_angle: f64,
    },
    /// Euler springs ([`Restoring::EulerSpring`]).
    EulerSpring {
        /// Number of columns.
        count: usize,
        /// Column length.
        length: Length,
        /// Strip width.
        width: Length,
        /// Strip thickness (bending direction).
        thickness: Length,
        /// Young's modulus.
        youngs_modulus: Pressure,
        /// End conditions (default clamped).
        #[serde(default)]
        ends: ColumnEndsSpec,
        /// Loss angle of the strip.
        #[serde(default)]
        loss_angle: f64,
    },
    /// A self-damped pendulum ([`Restoring::SelfDamped`]).
    SelfDamped {
        /// Pendulum length.
        #[serde(alias = "length")]
        length_m: Length,
        /// Coupling stiffness of the lossy path.
        coupling_stiffness: Stiffness,
        /// Relaxation time `c / k_c` of the lossy path.
        relaxation_time: Time,
    },
}

impl From<RestoringSpec> for Restoring {
    fn from(r: RestoringSpec) -> Restoring {
        use RestoringSpec as S;
        match r {
            S::Pendulum { length_m, wires } => Restoring::Pendulum {
                length_m: length_m.si,
                wires: wires.map(Wires::from),
            },
            S::InvertedPendulum {
                length_m,
                flexure_n_per_m,
                flexure_angular,
                flexure_loss_angle,
                leg_mass,
                leg_cm,
                leg_inertia,
            } => Restoring::InvertedPendulum {
                length_m: length_m.si,
                flexure_n_per_m: flexure_n_per_m.map(|q| q.si),
                flexure_angular: flexure_angular.map(|q| q.si),
                flexure_loss_angle,
                leg_mass: leg_mass.map(|q| q.si),
                leg_cm: leg_cm.map(|q| q.si),
                leg_inertia: leg_inertia.map(|q| q.si),
            },
            S::Spring { stiffness_n_per_m } => Restoring::Spring {
                stiffness_n_per_m: stiffness_n_per_m.si,
            },
            S::Resonance { f0_hz } => Restoring::Resonance { f0_hz: f0_hz.si },
            S::RobertsLinkage {
                arm_length,
                top_separation,
                bottom_separation,
                drop,
            } => Restoring::RobertsLinkage {
                arm_length: arm_length.si,
                top_separation: top_separation.si,
                bottom_separation: bottom_separation.si,
                drop: drop.map(|q| q.si),
            },
            S::Lacoste {
                boom_length,
                spring_attach,
                spring_anchor_height,
                spring_natural_length,
                spring_loss_angle,
            } => Restoring::Lacoste {
                boom_length: boom_length.si,
                spring_attach: spring_attach.si,
                spring_anchor_height: spring_anchor_height.si,
                spring_natural_length: spring_natural_length.si,
                spring_loss_angle,
            },
            S::EulerSpring {
                count,
                length,
                width,
                thickness,
                youngs_modulus,
                ends,
                loss_angle,
            } => Restoring::EulerSpring {
                count,
                length: length.si,
                width: width.si,
                thickness: thickness.si,
                youngs_modulus: youngs_modulus.si,
                ends: ends.into(),
                loss_angle,
            },
            S::SelfDamped {
                length_m,
                coupling_stiffness,
                relaxation_time,
            } => Restoring::SelfDamped {
                length_m: length_m.si,
                coupling_stiffness: coupling_stiffness.si,
                relaxation_time: relaxation_time.si,
            },
        }
    }
}

/// One stage of a chain (`{ name, mass, restoring, q, damping }`; [`Stage`]).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageSpec {
    /// Name.
    #[serde(default)]
    pub name: String,
    /// Mass of this stage.
    #[serde(alias = "mass")]
    pub mass_kg: Mass,
    /// The restoring element above the mass.
    pub restoring: RestoringSpec,
    /// Extra loss as a quality factor of the net stiffness.
    #[serde(default)]
    pub q: Option<f64>,
    /// How the `q` loss acts.
    #[serde(default)]
    pub damping: DampingSpec,
}

impl From<StageSpec> for Stage {
    fn from(s: StageSpec) -> Stage {
        Stage {
            name: s.name,
            mass_kg: s.mass_kg.si,
            restoring: s.restoring.into(),
            q: s.q,
            damping: s.damping.into(),
        }
    }
}
