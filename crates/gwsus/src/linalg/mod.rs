//! Small-matrix linear algebra, one home for the crate (issue 11 item 4).
//!
//! faer serves the large and the symmetric-eigen problems; what is here is
//! what a library call cannot serve as fast: matrices of a few to a few
//! tens of rows, solved thousands of times per spectrum.
//!
//! - [`Field`]: the real or complex scalar of the exact dynamic stiffness;
//! - [`solve_dense`], [`inverse3`]: Gaussian elimination with partial
//!   pivoting and the 3 x 3 cofactor inverse on any [`Field`];
//! - [`CMat`], [`Lu`] (`Lu::new(..) -> Result<_, Singular>`, faer's style),
//!   [`solve_augmented`]: complex assembly matrices and their factorisation;
//! - [`cholesky`], [`sym_eigen`], [`generalized_sym_eigen`],
//!   [`invert_spd`]: real symmetric matrices (the eigen-decompositions
//!   through faer; faer 0.24 has no symmetric-definite generalized solver,
//!   so `K x = w^2 M x` is reduced with a Cholesky factor of `M`).
//!
//! The real state-space matrices of [`crate::control`] (products,
//! balancing, exponential) keep their own type, `control::linalg::Matrix`,
//! and its own elimination: it divides by the pivot where
//! [`solve_dense`] multiplies by its reciprocal, and the damping example's
//! closed-loop time step (a system solved only to about 1e-9) moves by
//! 1.3e-9 relative between the two, past its golden tolerance.

mod dense;
mod field;
mod matrices;

pub(crate) use dense::solve4;
pub use dense::{inverse3, solve_dense};
pub use field::Field;
pub use matrices::*;
