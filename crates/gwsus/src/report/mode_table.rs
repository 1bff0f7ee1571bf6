//! The mode table of an assembly as reports print and write it (`gwsus
//! modes`, `gwsus statespace`, `gwsus report`): one row per
//! [`Mode`] without the shape, and the near-degenerate groups.
//!
//! JSON: [`ModeRow`] is `{index, frequency_hz, motion, direction, body,
//! element, dof, group, energy_fraction, loss_angle, q, dilution,
//! readout_effective_mass_kg}`; [`ModeGroup`] is `{group, count,
//! frequency_min_hz, frequency_max_hz, motion, direction}`.

use crate::assembly::Mode;
use crate::modes::{Direction, Dof, ModeMotion};
use serde::{Deserialize, Serialize};

/// One row of the mode table.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ModeRow {
    /// Index from 1.
    pub index: usize,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// `body`, `bending`, `axial` or `torsion`.
    pub motion: ModeMotion,
    /// `x`, `y`, `z`, `rx`, `ry` or `rz`.
    pub direction: Direction,
    /// Dominant body.
    pub body: String,
    /// Member whose own mode this is (nominal inside a group).
    pub element: Option<String>,
    /// Dominant body coordinate (L T V R P Y).
    pub dof: Dof,
    /// Near-degenerate group, if any.
    pub group: Option<usize>,
    /// Kinetic-energy share of the dominant coordinate or member motion.
    pub energy_fraction: f64,
    /// Loss angle (a member mode the bodies do not see has the loss of the
    /// member's own clamped-clamped mode).
    pub loss_angle: Option<f64>,
    /// Quality factor.
    pub q: Option<f64>,
    /// Dilution factor: the members' elastic energy over the mode's
    /// potential energy (thesis eq. 3.6).
    pub dilution: Option<f64>,
    /// Effective mass at the readout, kg.
    pub readout_effective_mass_kg: Option<f64>,
}

/// A near-degenerate set of modes.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ModeGroup {
    /// Group number (as in [`ModeRow::group`]).
    pub group: usize,
    /// Number of modes.
    pub count: usize,
    /// Lowest frequency, Hz.
    pub frequency_min_hz: f64,
    /// Highest frequency, Hz.
    pub frequency_max_hz: f64,
    /// Motion of the first mode.
    pub motion: ModeMotion,
    /// Direction of the first mode.
    pub direction: Direction,
}

/// The row of a mode.
pub fn mode_row(m: &Mode) -> ModeRow {
    ModeRow {
        index: m.index,
        frequency_hz: m.frequency_hz,
        motion: m.motion,
        direction: m.direction,
        body: m.body.clone(),
        element: m.element.clone(),
        dof: m.dof,
        group: m.group,
        energy_fraction: m.energy_fraction,
        loss_angle: m.loss_angle,
        q: m.q,
        dilution: m.dilution,
        readout_effective_mass_kg: m.readout_effective_mass_kg,
    }
}

/// The near-degenerate groups of a mode table, in order of first
/// appearance: count, frequency span, and the first mode's motion and
/// direction.
pub fn mode_groups(rows: &[ModeRow]) -> Vec<ModeGroup> {
    let mut groups: Vec<ModeGroup> = Vec::new();
    for m in rows {
        let Some(g) = m.group else { continue };
        match groups.iter_mut().find(|x| x.group == g) {
            Some(x) => {
                x.count += 1;
                x.frequency_min_hz = x.frequency_min_hz.min(m.frequency_hz);
                x.frequency_max_hz = x.frequency_max_hz.max(m.frequency_hz);
            }
            None => groups.push(ModeGroup {
                group: g,
                count: 1,
                frequency_min_hz: m.frequency_hz,
                frequency_max_hz: m.frequency_hz,
                motion: m.motion,
                direction: m.direction,
            }),
        }
    }
    groups
}
