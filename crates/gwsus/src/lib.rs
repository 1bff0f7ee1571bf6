//! # gwsus
//!
//! Modelling and control of the test-mass suspensions of gravitational-wave
//! detectors: materials and loss, exact violin modes of multi-section
//! elements, thermal noise, isolation and control loops, electrostatic
//! actuation. The specification is the thesis *Advanced Test Mass
//! Suspensions and Electrostatic Control for AIGO*; equation numbers in the
//! documentation refer to it.
//!
//! Conventions, everywhere in the crate:
//! - SI units inside. Model-file values may carry units, see [`units`].
//! - Frame: x along the laser beam (longitudinal, L), y horizontal transverse
//!   (T), z vertical up (V); rotations roll about x (R), pitch about y (P),
//!   yaw about z (Y).
//!
//! The library does no printing and never exits the process; every fallible
//! operation returns a `Result` with a small error enum.
#![warn(missing_docs)]

pub mod assembly;
pub mod constants;
pub mod control;
pub mod dynamics;
pub mod electrostatic;
pub mod element;
pub mod freq;
pub mod isolation;
pub mod linalg;
pub mod material;
pub mod model;
pub mod modes;
pub mod noise;
pub mod numerics;
pub mod pin;
pub mod report;
pub mod section;
pub mod study;
pub mod units;
