//! The modes of an assembly: the mode type of the assembly searches
//! ([`Assembly::modes`], Wittrick-Williams counting on the dynamic
//! stiffness of the bodies and members, and [`LumpedModel::modes`], the
//! lumped model's K x = w^2 M x), in the vocabulary of the element modes
//! ([`ModeMotion`], [`Dof`], [`Direction`]).
//!
//! The searches themselves stay in `assembly::lumped`: they read the
//! assembly's private parts (member end stiffnesses, body geometry).
//!
//! [`Assembly::modes`]: crate::assembly::Assembly::modes
//! [`LumpedModel::modes`]: crate::assembly::LumpedModel::modes

use super::{Direction, Dof, ModeMotion};
use serde::Serialize;

/// A mode of the assembly, from [`Assembly::modes`] (exact members) or
/// [`LumpedModel::modes`](crate::assembly::lumped::LumpedModel::modes) (the lumped model).
///
/// Also at its old path `gwsus::assembly::lumped::Mode` (and
/// `gwsus::assembly::Mode`).
///
/// [`Assembly::modes`]: crate::assembly::Assembly::modes
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Mode {
    /// Index, from 1, in order of frequency.
    pub index: usize,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// [`ModeMotion::Body`] (a rigid-body mode), or with exact elements a
    /// member's own mode: [`ModeMotion::Bending`] (violin),
    /// [`ModeMotion::Axial`] (bounce) or [`ModeMotion::Torsion`]; in JSON
    /// `"body"`, `"bending"`, `"axial"`, `"torsion"`.
    pub motion: ModeMotion,
    /// Dominant body (for a member's own mode: the body coordinate it
    /// moves most).
    pub body: String,
    /// The member whose own mode this is (`None` for body modes). In a
    /// near-degenerate group of identical members the assignment is nominal:
    /// the shapes are combinations of all of them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub element: Option<String>,
    /// Dominant coordinate: L, T, V, R, P or Y (frame in [`Dof`]).
    pub dof: Dof,
    /// Dominant direction: x, y, z, rx, ry or rz (for a member's own mode:
    /// the bending plane x or y, z for axial, rz for torsion; frame in
    /// [`Direction`]).
    pub direction: Direction,
    /// Fraction of the kinetic energy in the dominant coordinate.
    pub energy_fraction: f64,
    /// Group number shared by near-degenerate modes (relative spacing
    /// below 1e-6; for members' own modes of the same motion, within 1e-3
    /// of the group's lowest: the x and y violin modes of round fibres are
    /// one group), or `None`.
    pub group: Option<usize>,
    /// Loss angle of the mode, x^T Im D(w_n) x / (w_n^2 x^T M x): the
    /// energy-weighted sum of every loss in the model at the mode frequency
    /// (dilution included). `None` from [`LumpedModel::modes`](crate::assembly::LumpedModel::modes), which has no
    /// losses.
    pub loss_angle: Option<f64>,
    /// Quality factor 1 / loss angle.
    pub q: Option<f64>,
    /// Dilution factor: the fraction of the mode's potential energy that is
    /// elastic energy of the members, E_el / (E_el + E_grav) (thesis eq. 3.6
    /// generalised to the assembly), from each member's bulk dissipation
    /// divided by its bulk loss angle. A member mode's loss is that of its
    /// material times this factor plus the surface and thermoelastic terms.
    /// `None` from [`LumpedModel::modes`](crate::assembly::LumpedModel::modes), or when a member's sections have
    /// different bulk losses.
    pub dilution: Option<f64>,
    /// Effective mass at the readout, 1 / (n . x)^2 for the mass-normalised
    /// shape, kg (`None` without a readout or for a mode the readout does
    /// not see).
    pub readout_effective_mass_kg: Option<f64>,
    /// Mass-normalised shape on body coordinates (x^T M x = 1).
    pub shape: Vec<f64>,
}

/// Relative spread of a group of members' own modes (the violin modes of
/// identical wires, split by their coupling through the body).
pub const MEMBER_GROUP_TOL: f64 = 1e-3;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::assembly::{load_model, AIGO_TOML};

    /// The old paths name this type (a compile-time check), and an
    /// assembly mode serialises its vocabulary as the old strings: the
    /// lumped model of the AIGO test mass has six rigid-body modes, one per
    /// coordinate, each `"motion": "body"` with its `dof` L ... Y and the
    /// matching `direction` x ... rz.
    #[test]
    fn old_paths_and_json_strings() {
        let same = |m: crate::assembly::lumped::Mode| -> crate::assembly::Mode { m };
        let a = load_model(AIGO_TOML).unwrap().assembly;
        let modes: Vec<Mode> = a.lumped().unwrap().modes().unwrap();
        assert_eq!(modes.len(), 6);
        let mut seen: Vec<(String, String)> = Vec::new();
        for m in modes.into_iter().map(same) {
            let v = serde_json::to_value(&m).unwrap();
            assert_eq!(v["motion"], "body");
            seen.push((
                v["dof"].as_str().unwrap().to_string(),
                v["direction"].as_str().unwrap().to_string(),
            ));
        }
        seen.sort();
        let mut want: Vec<(String, String)> = [
            ("L", "x"),
            ("T", "y"),
            ("V", "z"),
            ("R", "rx"),
            ("P", "ry"),
            ("Y", "rz"),
        ]
        .iter()
        .map(|(d, x)| (d.to_string(), x.to_string()))
        .collect();
        want.sort();
        assert_eq!(seen, want);
    }
}
