//! The model layer: every file schema gwsus reads, and `--set` overrides.
//!
//! A file is parsed here into a plain description, which the physics
//! modules' builders turn into typed objects ([`crate::assembly::builder`]
//! for assemblies, [`crate::element::ElementProblem::new`] and the presets
//! for element problems). Layers, each using only those before it: units,
//! material, section -> element -> assembly (with modes) -> views (noise,
//! isolation, control, electrostatic) -> model (files) -> CLI and Python;
//! the physics modules do not import this one.
//!
//! - [`assembly`]: the 6-DOF assembly model file (docs/model.md), and
//!   [`chain`]: the 1-D chain file of `gwsus chain`;
//! - [`element`]: the element-problem file (docs/elements.md);
//! - [`loopfile`]: the control-loop file (docs/control.md), whose plants may
//!   be isolation chains ([`isolation`]: the stages' schema) or suspension
//!   models;
//! - [`pin`]: the contact-pin file of `gwsus pin` (docs/pin.md);
//! - [`field`]: the field-problem file of `gwsus field`, [`esd`]: the
//!   actuator file of `gwsus esd`, and [`damping`]: the local-damping file
//!   of `gwsus damping`, whose `[sensor.lrc]` is the actuator file's
//!   `[sensor]` schema, [`esd::LrcSensorSpec`] (docs/electrostatic.md);
//! - [`simulate`]: the mirror-stop file of `gwsus simulate`, and the
//!   closed-loop responses of loop files (docs/control.md);
//! - [`suspension`]: the chapter-2 suspension file of `gwsus report`
//!   (one mass on N identical elements);
//! - [`overrides`]: `--set PATH=VALUE` on any of them (docs/conventions.md).
//!
//! Still to move here (issue 11): the `Deserialize` derives that remain on
//! the material and noise types.

pub mod assembly;
pub mod chain;
pub mod damping;
pub mod de;
pub mod element;
pub mod esd;
pub mod field;
pub mod isolation;
pub mod loopfile;
pub mod overrides;
pub mod pin;
pub mod simulate;
pub mod suspension;
