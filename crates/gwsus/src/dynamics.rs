//! The contract between elements and assemblies: end dynamic stiffness.
//!
//! Every distributed member (an exact multi-section element, or the massless
//! wire of the lumped model) presents itself to an assembly through
//! [`EndStiffness`]: its 12 x 12 frequency-dependent dynamic stiffness between
//! the displacements and rotations of its two ends, and the count of its
//! clamped-clamped natural frequencies below a frequency (the J0 term of the
//! Wittrick-Williams algorithm; ARCHITECTURE.md, "One idea at the centre").
//!
//! ## Frame and degrees of freedom
//! The member hangs along the global vertical: its top end is at height
//! `length` above its bottom end. Axes are the global ones (x along the
//! laser beam, L; y horizontal transverse, T; z vertical up, V); rotations
//! are roll about x (R), pitch about y (P), yaw about z (Y), right-handed.
//! A member whose cross-section is turned about its axis accounts for that
//! itself. The 12 degrees of freedom are ordered
//!
//! `[top: ux, uy, uz, rx, ry, rz, bottom: ux, uy, uz, rx, ry, rz]`
//!
//! and the matrix maps end motions (m, rad) to the forces and moments (N,
//! N m) that the outside must apply to the member's ends: f = D(w) u. The
//! static tension's effect along the member (string stiffness, tension in the
//! torsional stiffness) is included; the tension's moment about body centres
//! of mass (geometric stiffness at attachment offsets) belongs to the
//! assembly.

use num_complex::Complex64;

/// Which loss angles are switched on when evaluating a dynamic stiffness.
///
/// With everything off the matrix is real (the loss-free D used for mode
/// counting). Switching on one mechanism or one motion at a time gives the
/// imaginary parts that split thermal noise by mechanism and by motion
/// (to first order in the loss angles, the parts add).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct LossSelect {
    /// bulk loss
    pub bulk: bool,
    /// surface loss
    pub surface: bool,
    /// thermoelastic loss
    pub thermoelastic: bool,
    /// losses of bending motion
    pub bending: bool,
    /// losses of axial stretch
    pub stretch: bool,
    /// losses of torsion
    pub torsion: bool,
}

impl LossSelect {
    /// Every loss on.
    pub const ALL: LossSelect = LossSelect {
        bulk: true,
        surface: true,
        thermoelastic: true,
        bending: true,
        stretch: true,
        torsion: true,
    };
    /// No loss: the real, loss-free stiffness.
    pub const NONE: LossSelect = LossSelect {
        bulk: false,
        surface: false,
        thermoelastic: false,
        bending: false,
        stretch: false,
        torsion: false,
    };

    /// Whether any loss is switched on.
    pub fn any(&self) -> bool {
        (self.bulk || self.surface || self.thermoelastic)
            && (self.bending || self.stretch || self.torsion)
    }
}

/// Error evaluating a member's dynamic stiffness.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// The member cannot be evaluated with these arguments (non-positive
    /// tension for a string-like member, a frequency at a clamped-clamped
    /// resonance where the stiffness is singular, ...).
    #[error("{member}: {reason}")]
    Invalid {
        /// the member's name
        member: String,
        /// what is wrong
        reason: String,
    },
}

/// A massless spring between a member's top end and the point it hangs
/// from (a blade), as the static equilibrium sees it. Frame: global axes
/// (x along the beam, L; y transverse, T; z vertical up, V).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TipSpring {
    /// Stiffness along the tip direction, N/m.
    pub stiffness_n_per_m: f64,
    /// Unit tip direction, global axes, in the model geometry (it turns
    /// with the body the spring is fixed to).
    pub direction: [f64; 3],
    /// Stiffness across the tip direction, N/m; `None`: rigid.
    pub across_stiffness_n_per_m: Option<f64>,
}

/// A distributed member between two end points, seen from its ends.
pub trait EndStiffness {
    /// The member's name (for messages).
    fn name(&self) -> &str;

    /// Length between the end points, m.
    fn length(&self) -> f64;

    /// Total mass, kg.
    fn mass(&self) -> f64;

    /// The 12 x 12 end dynamic stiffness at angular frequency `omega`
    /// (rad/s) under static tension `tension_n` (N), with the selected loss
    /// angles as complex moduli. Row-major `[[..; 12]; 12]`, degrees of
    /// freedom as in the module documentation. Symmetric (complex symmetric
    /// with loss).
    fn end_dynamic_stiffness(
        &self,
        omega: f64,
        tension_n: f64,
        loss: LossSelect,
    ) -> Result<[[Complex64; 12]; 12], DynamicsError>;

    /// Number of natural frequencies of the member with both ends clamped
    /// (all 12 end degrees of freedom fixed), loss-free, strictly below
    /// `omega` (rad/s): the J0 of the Wittrick-Williams count.
    fn clamped_modes_below(&self, omega: f64, tension_n: f64) -> Result<usize, DynamicsError>;

    /// A cheap estimate of
    /// [`clamped_modes_below`](EndStiffness::clamped_modes_below) at
    /// `omega`, for refusing a mode search that would find too many modes
    /// before it starts. The default is the count itself; members whose
    /// count is costly at high frequency (the exact element, whose count
    /// splits sections into pieces) give a closed-form asymptotic estimate.
    fn clamped_count_estimate(&self, omega: f64, tension_n: f64) -> f64 {
        self.clamped_modes_below(omega, tension_n)
            .map_or(0.0, |n| n as f64)
    }

    /// [`clamped_modes_below`](EndStiffness::clamped_modes_below) split by
    /// motion: `[bending in the x-z plane, bending in the y-z plane, axial,
    /// torsion]` (bending of sections turned off the axes is counted as x).
    /// The default counts everything as x bending.
    fn clamped_modes_below_by_motion(
        &self,
        omega: f64,
        tension_n: f64,
    ) -> Result<[usize; 4], DynamicsError> {
        Ok([self.clamped_modes_below(omega, tension_n)?, 0, 0, 0])
    }

    /// The bulk loss angle of the member's material, if every section has
    /// the same one (`None` otherwise, or for a member without losses). The
    /// assembly divides a mode's bulk dissipation in the member by it to
    /// get the member's elastic-energy fraction, i.e. the dilution factor.
    fn bulk_loss_angle(&self) -> Option<f64> {
        None
    }

    /// The end stiffness whose imaginary part, divided by
    /// [`bulk_loss_angle`](EndStiffness::bulk_loss_angle), is the member's
    /// elastic energy form: the bulk loss of the member's own sections on
    /// and every other loss off, including that of a spring inside the
    /// member (a blade, whose elastic energy is a spring's, not the
    /// member's). The default is
    /// [`end_dynamic_stiffness`](EndStiffness::end_dynamic_stiffness) with
    /// bulk loss only.
    fn bulk_dissipation_stiffness(
        &self,
        omega: f64,
        tension_n: f64,
    ) -> Result<[[Complex64; 12]; 12], DynamicsError> {
        let bulk = LossSelect {
            surface: false,
            thermoelastic: false,
            ..LossSelect::ALL
        };
        self.end_dynamic_stiffness(omega, tension_n, bulk)
    }

    /// Choose the thermoelastic strength of the member's sections:
    /// `Some(tension_n)`, the tension-dependent form of Cagnoli and Willems
    /// (Phys. Rev. B 65, 174111, 2002) with each section's static stress
    /// `tension_n` / area; `None`, the linear E alpha^2 T / (rho C) (thesis
    /// eq. 2.9). An assembly calls this once per member after its
    /// equilibrium, with the member's equilibrium tension, so the loss laws
    /// are computed once and not per frequency. The default ignores it (a
    /// member without thermoelastic loss).
    fn set_thermoelastic_stress(&mut self, _tension_n: Option<f64>) {}

    /// Loss angle and dilution factor (thesis eq. 3.6) of the member's own
    /// clamped-clamped mode of `motion` (index as in
    /// [`clamped_modes_below_by_motion`](EndStiffness::clamped_modes_below_by_motion))
    /// at its natural frequency `omega` (rad/s) under `tension_n`. These are
    /// the modes of an assembly that the bodies do not see. `None` if the
    /// member cannot tell (the default, and members without mass).
    fn clamped_mode_loss(
        &self,
        _omega: f64,
        _tension_n: f64,
        _motion: usize,
    ) -> Option<(f64, f64)> {
        None
    }

    /// [`end_dynamic_stiffness`](EndStiffness::end_dynamic_stiffness) with
    /// only the element-frame motions in `motions` evaluated: `[bending in
    /// the x-z plane (ux, ry), bending in the y-z plane (uy, rx), stretch
    /// (uz), torsion (rz)]`; the other motions' entries may be zero. An
    /// assembly asks for this when the response it solves cannot move the
    /// other motions (mirror symmetry, `assembly::symmetry`). The default
    /// evaluates everything.
    fn end_dynamic_stiffness_masked(
        &self,
        omega: f64,
        tension_n: f64,
        loss: LossSelect,
        _motions: [bool; 4],
    ) -> Result<[[Complex64; 12]; 12], DynamicsError> {
        self.end_dynamic_stiffness(omega, tension_n, loss)
    }

    /// Whether the end stiffness is unchanged by reflecting x -> -x and,
    /// separately, y -> -y in the member's own frame (every section's
    /// principal axes along x and y, or round). The default, `false`, is
    /// always safe: it only disables the mirror-symmetry reduction.
    fn reflection_symmetric(&self) -> bool {
        false
    }

    /// Whether the member-frame end stiffness is block diagonal in the
    /// motions, bending (ux, uy, rx, ry at both ends), stretch (uz) and
    /// torsion (rz), each block depending on that motion's moduli only, so
    /// that a motion's loss enters its own block alone. Then the thermal
    /// noise breakdown by motion comes from one evaluation with every loss
    /// (`Assembly::thermal_noise`). The default, `false`, is always safe.
    fn motions_decouple(&self) -> bool {
        false
    }

    /// The spring at the member's top end that the member's tension acts
    /// through (a blade), for the static equilibrium: `None` (the default)
    /// for a member attached directly.
    fn top_spring(&self) -> Option<TipSpring> {
        None
    }

    /// The member's own static end stiffness under `tension_n`, without a
    /// [`top_spring`](EndStiffness::top_spring): the end stiffness at zero
    /// frequency, loss-free. The static equilibrium reads its axial entry
    /// (E A / L of a uniform member, the series stiffness of its sections
    /// otherwise) and its torsion entry.
    fn static_end_stiffness(&self, tension_n: f64) -> Result<[[Complex64; 12]; 12], DynamicsError> {
        self.end_dynamic_stiffness(0.0, tension_n, LossSelect::NONE)
    }

    /// Linearise the member about a deformed pose (`[model] linearise =
    /// "equilibrium"`): its end points are now `stretch` times its model
    /// length apart (the equilibrium chord over the unstretched length), and
    /// the body its top end is fixed to has turned by `top_rotation` (global
    /// axes; the identity on ground). The member keeps its mass (the linear
    /// density falls by `stretch`), its bending and torsion moduli, and the
    /// axial stiffness of its unstretched length, E A / L0 (the slope of T =
    /// E A (l - L0) / L0); a blade's tip direction turns with its body.
    /// [`length`](EndStiffness::length) then returns the stretched length.
    /// An assembly calls this once, after the static equilibrium and before
    /// [`set_frame`](EndStiffness::set_frame) with the chord's frame.
    /// Returns `false` if the member cannot be re-linearised (the default),
    /// and the assembly refuses the option naming it.
    fn set_pose(&mut self, _stretch: f64, _top_rotation: &[[f64; 3]; 3]) -> bool {
        false
    }

    /// Tell the member its frame: `r` rotates the member's own axes (z
    /// along its axis, top above bottom) to the global axes, `global = r
    /// local` (the columns of `r` are the member's x, y, z in global axes).
    /// An assembly calls this once per member, before any evaluation. The
    /// default ignores it: most members are described in their own frame
    /// alone; a blade whose tip direction is given in global axes needs it.
    fn set_frame(&mut self, _r: &[[f64; 3]; 3]) {}

    /// Whether the member-frame end stiffness is the same in every frame
    /// (true, the default, for a member that knows nothing of the global
    /// axes). A mirrored copy in another frame reuses the first copy's
    /// member-frame matrix only when this holds (`Assembly` twins); a blade
    /// tipped off the member's axis makes it false.
    fn frame_independent(&self) -> bool {
        true
    }

    /// For a member whose end stiffness depends on frequency only through
    /// its loss angles (a massless wire, a blade on one): the number of
    /// *loss channels*, the independent loss angles phi_c(w) that enter it
    /// (one per section and motion, one per blade). Then
    ///
    /// `D(w) = K_0 + i sum_c phi_c(w) G_c + O(phi^2)`
    ///
    /// with real, frequency-independent K_0 and G_c (the first-order form
    /// of structural damping, see `assembly::sweep`). `None` (the default):
    /// the stiffness depends on frequency otherwise (distributed mass).
    fn loss_channels(&self) -> Option<usize> {
        None
    }

    /// The loss angle of each channel at `omega` (rad/s) with the
    /// selection (0 for a channel switched off), written to `out` (length
    /// [`loss_channels`](EndStiffness::loss_channels)).
    fn channel_loss_angles(&self, _omega: f64, _loss: LossSelect, out: &mut [f64]) {
        out.fill(0.0);
    }

    /// The end stiffness with channel `c`'s modulus complex, E (1 + i
    /// `phi[c]`), for a member with loss channels. With one `phi[c] = h` and
    /// the rest zero, `Im(D) / h` is G_c to relative order h^2 (the
    /// complex-step derivative: no subtraction, so any tiny h works).
    fn stiffness_with_losses(
        &self,
        _tension_n: f64,
        _phi: &[f64],
    ) -> Result<[[Complex64; 12]; 12], DynamicsError> {
        Err(DynamicsError::Invalid {
            member: self.name().to_string(),
            reason: "the member's stiffness depends on frequency (it has mass): no loss channels"
                .into(),
        })
    }
}
