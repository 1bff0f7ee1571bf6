//! The isolation module's own error type.

use crate::control::ControlError;

/// Errors of an isolation chain ([`super::Chain`]): a stage parameter out of
/// range, an empty chain, or a response the chain's values cannot form.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum IsolationError {
    /// A stage parameter is outside its valid range.
    #[error("invalid parameter {name} = {value}: {expected}")]
    Parameter {
        /// Parameter name, with the stage it belongs to.
        name: String,
        /// Value given.
        value: f64,
        /// What would be valid.
        expected: String,
    },
    /// The chain as a whole cannot be evaluated (no stages).
    #[error("{what}")]
    Data {
        /// What is wrong.
        what: String,
    },
    /// The chain's values did not form a sampled response (a frequency grid
    /// that is not increasing and positive).
    #[error(transparent)]
    Response(#[from] ControlError),
}
