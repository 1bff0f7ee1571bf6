//! Design studies: the thesis's chapter studies regenerated.
//!
//! - [`ch4`]: chapter 4, advanced-geometry suspensions (`gwsus study ch4`).

pub mod ch4;
