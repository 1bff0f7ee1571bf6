//! Linear systems, filters, feedback loops, margins, stability and noise
//! propagation (thesis ch. 5).
//!
//! Conventions:
//! - Roots (zeros and poles) are in rad/s in the s-plane: a stable pole has a
//!   negative real part. Frequencies in Hz appear only at the edges, in
//!   arguments and fields whose names say so (`freq_hz`); angular
//!   frequencies are `omega` (rad/s).
//! - A [`Zpk`] is evaluated in factored form, never through expanded
//!   polynomials, so 60-root filters evaluate to rounding precision.
//! - Feedback is negative: the closed loop of an open-loop gain `L` is
//!   `L / (1 + L)`, the sensitivity `1 / (1 + L)`.

// Comparisons written `!(x > 0.0)` are deliberate: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod coupling;
pub mod crossings;
pub mod elliptic;
pub mod feedback;
pub mod filters;
pub mod foton;
pub mod hierarchy;
pub mod linalg;
pub mod margins;
pub mod notches;
pub mod response;
pub mod rms;
pub mod sim;
pub mod statespace;
pub mod zpk;

pub use margins::{GainMargin, LoopAnalysis, Nyquist, PhaseCrossing, Stability};
pub use response::Response;
pub use statespace::StateSpace;
pub use zpk::Zpk;

/// Complex number with `f64` parts.
pub type C64 = num_complex::Complex<f64>;

/// 2 pi, to convert between Hz and rad/s.
pub const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Errors of the control module.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ControlError {
    /// A Foton design string could not be parsed.
    #[error("malformed Foton string {text:?}: {reason}")]
    Foton {
        /// The text given.
        text: String,
        /// What is wrong and what would be valid.
        reason: String,
    },
    /// A parameter is outside its valid range.
    #[error("invalid parameter {name} = {value}: {expected}")]
    Parameter {
        /// Parameter name.
        name: String,
        /// Value given.
        value: f64,
        /// What would be valid.
        expected: String,
    },
    /// Two frequency responses are on different frequency grids.
    #[error("frequency grids differ: {what}")]
    GridMismatch {
        /// Which grids and where they differ.
        what: String,
    },
    /// Roots of a real system must come in complex-conjugate pairs.
    #[error(
        "{which} {root} has no complex-conjugate partner: a real system needs conjugate pairs"
    )]
    Unpaired {
        /// "zero" or "pole".
        which: &'static str,
        /// The root, formatted.
        root: String,
    },
    /// An eigenvalue computation failed.
    #[error("eigenvalue computation did not converge for a {n}x{n} matrix")]
    Eigen {
        /// Matrix size.
        n: usize,
    },
    /// A sampled loop needs the count of open-loop unstable poles for the
    /// Nyquist criterion.
    #[error("sampled open loop: declare the number of open-loop right-half-plane poles (open_loop_unstable_poles) to judge stability by the Nyquist criterion")]
    UnstablePoleCountMissing,
    /// The Nyquist winding could not be determined from the samples.
    #[error("Nyquist criterion inconclusive: {reason}")]
    NyquistInconclusive {
        /// Why.
        reason: String,
    },
    /// The system is improper (more zeros than poles) where a proper one is
    /// needed.
    #[error("{what}: the system has {zeros} zeros and {poles} poles; a proper system (zeros <= poles) is needed")]
    Improper {
        /// Operation.
        what: String,
        /// Number of zeros.
        zeros: usize,
        /// Number of poles.
        poles: usize,
    },
    /// A CSV or tabulated input is malformed.
    #[error("{what}")]
    Data {
        /// What is wrong.
        what: String,
    },
}

/// `n` log-spaced frequencies in Hz from `start_hz` to `stop_hz` inclusive.
pub fn logspace_hz(start_hz: f64, stop_hz: f64, n: usize) -> Result<Vec<f64>, ControlError> {
    if !(start_hz > 0.0 && start_hz.is_finite()) {
        return Err(ControlError::Parameter {
            name: "start_hz".into(),
            value: start_hz,
            expected: "a positive finite frequency".into(),
        });
    }
    if !(stop_hz > start_hz && stop_hz.is_finite()) {
        return Err(ControlError::Parameter {
            name: "stop_hz".into(),
            value: stop_hz,
            expected: format!("a finite frequency above start ({start_hz} Hz)"),
        });
    }
    if n < 2 {
        return Err(ControlError::Parameter {
            name: "points".into(),
            value: n as f64,
            expected: "at least 2 points".into(),
        });
    }
    if n > crate::freq::MAX_POINTS {
        return Err(ControlError::Parameter {
            name: "points".into(),
            value: n as f64,
            expected: format!("at most {} points", crate::freq::MAX_POINTS),
        });
    }
    Ok(crate::freq::log_space(start_hz, stop_hz, n))
}

/// Angular frequencies (rad/s) of frequencies in Hz.
pub fn omega_of_hz(freq_hz: &[f64]) -> Vec<f64> {
    freq_hz.iter().map(|f| TWO_PI * f).collect()
}
