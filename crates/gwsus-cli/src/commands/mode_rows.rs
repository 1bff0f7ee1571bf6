//! The mode table of an assembly as the CLI prints and writes it (`gwsus
//! modes`, `gwsus statespace`, `gwsus report`): the library's
//! [`gwsus::report::mode_table`], one row per mode without the shape, and
//! the near-degenerate groups.

pub use gwsus::report::mode_table::{mode_groups, mode_row, ModeGroup, ModeRow};
