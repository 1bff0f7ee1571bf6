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

/// The kind of a model file: what `gwsus` read it as.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// A 6-DOF assembly model ([`assembly`]).
    Assembly,
    /// A chapter-2 suspension: one mass on N identical elements
    /// ([`suspension`]).
    Suspension,
    /// A 1-D isolation chain ([`chain`]).
    Chain,
    /// An element problem ([`element`]).
    Element,
    /// A control-loop file ([`loopfile`]).
    Loop,
    /// A simulation file ([`simulate`]).
    Simulation,
    /// A local-damping file ([`damping`]).
    Damping,
    /// A field problem ([`field`]).
    Field,
    /// An electrostatic actuator and sensor file ([`esd`]).
    Esd,
    /// A contact-pin file ([`pin`]).
    Pin,
}

/// The model a command's output describes: the one `model` object of every
/// command that reads a model file (docs/conventions.md, "JSON"). Commands
/// add their own keys beside these four (the report its bodies and
/// readout, `chain` its stages).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ModelRef {
    /// The model's own name (the file's `name`), or the file's stem if it
    /// has none.
    pub name: String,
    /// What the file was read as.
    pub kind: ModelKind,
    /// The file as given on the command line, or `embedded AIGO model`.
    pub source: String,
    /// The `--set PATH=VALUE` overrides applied, as given, in order.
    pub set: Vec<String>,
}

impl ModelRef {
    /// The reference of a model read from `source` (a path as given, or a
    /// description such as `embedded AIGO model`) with the overrides
    /// `set`; `name` falls back to the file stem of `source`.
    pub fn new(kind: ModelKind, name: Option<&str>, source: &str, set: &[String]) -> Self {
        let stem = || {
            std::path::Path::new(source)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| source.to_string())
        };
        ModelRef {
            name: name
                .filter(|n| !n.trim().is_empty())
                .map(String::from)
                .unwrap_or_else(stem),
            kind,
            source: source.to_string(),
            set: set.to_vec(),
        }
    }
}
