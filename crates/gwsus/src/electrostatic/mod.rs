//! Electrostatic actuators, capacitive sensors and field solving
//! (thesis ch. 6 and app. A).
//!
//! Frame: x along the laser beam (L), y horizontal transverse, z vertical
//! up. The actuator gap is along x: the electrode plane is `x = 0` and the
//! test-mass face is at `x = d`. A 2-D field problem is a cross-section in
//! the (y, x) plane of electrodes that run a length `L` along z; an
//! axisymmetric problem uses (r, x), with r playing the role of y and the
//! ring axis along x.
//!
//! - [`fem`]: a P2 finite-element Laplace solver with piecewise permittivity
//!   on graded tensor-product meshes ([`mesh`]): stored energy (eq. A.1),
//!   capacitance, force by virtual work and by Maxwell stress.
//! - [`geometry`]: comb arrays and concentric rings as field problems, the
//!   box-size study (figs. A.3-A.4) and the electrode-width sweep (fig. A.8).
//! - [`closed_form`]: the references the solver is tested against.
//! - [`actuator`]: force `F = 1/2 dC/dx V^2`, bias and signal, the
//!   four-quadrant actuation and drive matrices, electrostatic stiffness and
//!   damping (eq. 6.1 redone), pitch coupling through the control mass
//!   (sec. 6.3.2).
//! - [`sensor`]: the LRC capacitive position sensor of sec. 6.3.1.

// Comparisons written `!(x > 0.0)` are deliberate: they also reject NaN.
// Element loops index several parallel arrays; indices read better there.
#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    clippy::nonminimal_bool,
    clippy::needless_range_loop,
    clippy::too_many_arguments
)]

pub mod actuator;
mod builder;
pub mod closed_form;
pub mod fem;
pub mod geometry;
pub mod mesh;
pub mod quadtree;
pub mod sensor;
pub use builder::ElectrodeProblemBuilder;

/// Errors of the electrostatic models and the field solver. Each names the
/// input field at fault and says what would be valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ElectrostaticError {
    /// An input value is out of its valid range.
    #[error("{field} = {value}: {reason}")]
    Invalid {
        /// The offending field, as in the model file (`test_mass.distance`).
        field: String,
        /// The value given.
        value: String,
        /// What is wrong and what would be valid.
        reason: String,
    },
    /// Two conductors overlap or touch.
    #[error("conductors `{a}` and `{b}` overlap or touch: {reason}")]
    Overlap {
        /// First conductor.
        a: String,
        /// Second conductor.
        b: String,
        /// Details and a hint.
        reason: String,
    },
    /// The mesh controls cannot resolve the geometry.
    #[error("{field}: mesh too coarse: {reason}")]
    MeshTooCoarse {
        /// The mesh field at fault (`mesh.min_size`).
        field: String,
        /// Details and a valid range.
        reason: String,
    },
    /// The mesh would be too large to solve.
    #[error("mesh too large: {nodes} nodes (limit {limit}); raise mesh.min_size or mesh.growth, or lower mesh.subdivide")]
    MeshTooLarge {
        /// Requested number of nodes.
        nodes: usize,
        /// Limit.
        limit: usize,
    },
    /// The mesh estimated from the inputs would be too large to solve
    /// (refused before the geometry is built).
    #[error("mesh too large: an estimated {estimate:.3e} nodes, over the limit of {limit}, from {inputs}; lower the count or box.size, or raise mesh.min_size, mesh.max_size or mesh.growth")]
    MeshEstimateTooLarge {
        /// Estimated number of nodes.
        estimate: f64,
        /// Limit.
        limit: usize,
        /// The inputs that set the estimate.
        inputs: String,
    },
    /// The sparse factorisation failed (a singular system: no conductor at a
    /// fixed potential, for instance).
    #[error("linear solve failed: {0}")]
    Solver(String),
}

/// Result alias of this module.
pub type Result<T> = std::result::Result<T, ElectrostaticError>;

pub(crate) fn invalid(
    field: &str,
    value: impl std::fmt::Display,
    reason: &str,
) -> ElectrostaticError {
    ElectrostaticError::Invalid {
        field: field.to_string(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

/// Check that a value is finite and strictly positive.
pub(crate) fn positive(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(invalid(field, v, "must be finite and > 0"))
    }
}
