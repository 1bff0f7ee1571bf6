//! `gwsus schema [NAME]`: the JSON Schema (draft 2020-12) of a command's
//! `--json` output, generated from the Rust types that output serialises
//! (`schemars`, the serialisation contract). docs/schema/NAME.json holds
//! the same text; a test fails when they differ (docs/conventions.md).
//!
//! Every object whose keys are fixed is closed (`additionalProperties:
//! false`), so a renamed or an extra key does not validate.

use anyhow::{bail, Result};
use schemars::generate::{Contract, SchemaSettings};
use schemars::{JsonSchema, Schema};

/// Arguments of `gwsus schema`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The output to describe (see the list printed without it), e.g.
    /// `noise`, `report`, `report-ch2`.
    pub name: Option<String>,
}

/// A schema: (name, what prints it, generator). The name is the file name
/// under docs/schema/ without `.json`.
pub type Entry = (&'static str, &'static str, fn() -> Schema);

/// Every schema.
pub const SCHEMAS: &[Entry] = &[
    (
        "report",
        "report --json on an assembly model (and the embedded AIGO model)",
        of::<gwsus::report::assembly::AssemblyReport>,
    ),
    (
        "report-ch2",
        "report --json on a chapter-2 suspension file",
        of::<gwsus::report::suspension::Report>,
    ),
    (
        "materials",
        "materials --json",
        of::<Vec<gwsus::material::Material>>,
    ),
    ("loss", "loss --json", of::<super::loss::LossOutput>),
    ("cryo", "cryo --json", of::<super::cryo::CryoOutput>),
    (
        "study-materials",
        "study materials --json",
        of::<super::study::materials::StudyOutput>,
    ),
    (
        "study-ch4",
        "study ch4 --json (and its study.json)",
        of::<super::study::ch4::StudyOut>,
    ),
    (
        "field",
        "field --json",
        of::<crate::output::WithModel<gwsus::model::field::FieldReport>>,
    ),
    (
        "esd",
        "esd --json",
        of::<crate::output::WithModel<gwsus::model::esd::EsdReport>>,
    ),
    (
        "damping",
        "damping --json",
        of::<crate::output::WithModel<super::damping::Json>>,
    ),
    (
        "modes",
        "modes --json on an element problem",
        of::<crate::output::WithModel<super::modes::ModesJson>>,
    ),
    (
        "modes-assembly",
        "modes --json on an assembly model",
        of::<super::modes::AssemblyModesOut>,
    ),
    (
        "violin-noise",
        "violin-noise --json",
        of::<crate::output::WithModel<super::violin_noise::Out>>,
    ),
    (
        "loop",
        "loop --json",
        of::<crate::output::WithModel<super::loop_cmd::LoopOut>>,
    ),
    (
        "simulate",
        "simulate --json on a [mirror_stop] file",
        of::<crate::output::WithModel<super::simulate::MirrorStopOut>>,
    ),
    (
        "simulate-response",
        "simulate --json --response on a loop file",
        of::<crate::output::WithModel<super::simulate::LoopResponseOut>>,
    ),
    ("filter", "filter --json", of::<super::filter::FilterOut>),
    ("tf", "tf --json", of::<super::assembly_cmds::TfOut>),
    (
        "noise",
        "noise --json",
        of::<super::assembly_cmds::NoiseOut>,
    ),
    (
        "statespace",
        "statespace --json",
        of::<super::assembly_cmds::StateSpaceOut>,
    ),
    (
        "sweep",
        "sweep --json and sweep merge --json",
        of::<super::sweep::SweepOut>,
    ),
    (
        "montecarlo",
        "montecarlo --json",
        of::<super::montecarlo::MonteCarloOut>,
    ),
    (
        "optimize",
        "optimize --json",
        of::<super::optimize::OptimizeOut>,
    ),
    ("chain", "chain --json", of::<super::chain::Out>),
    (
        "pin",
        "pin --json (and its pin.json)",
        of::<crate::output::WithModel<super::pin::PinOutput>>,
    ),
];

/// The schema of what `T` serialises to: draft 2020-12, the serialisation
/// contract (an `Option` without `skip_serializing_if` is a required key
/// that may be `null`), fixed-key objects closed.
fn of<T: JsonSchema>() -> Schema {
    let mut settings = SchemaSettings::draft2020_12();
    settings.contract = Contract::Serialize;
    let mut s = settings.into_generator().into_root_schema_for::<T>();
    close_objects(&mut s);
    s
}

/// `additionalProperties: false` on every object schema that lists its
/// properties and says nothing of others (maps say `additionalProperties:
/// {schema}` and keep it).
fn close_objects(s: &mut Schema) {
    if let Some(obj) = s.as_object_mut() {
        if obj.contains_key("properties") && !obj.contains_key("additionalProperties") {
            obj.insert("additionalProperties".into(), false.into());
        }
    }
    schemars::transform::transform_subschemas(&mut close_objects, s);
}

/// The schema named `name`, as pretty-printed JSON with a final newline.
pub fn text(name: &str) -> Result<String> {
    match SCHEMAS.iter().find(|(n, _, _)| *n == name) {
        Some((_, _, f)) => Ok(serde_json::to_string_pretty(&f())? + "\n"),
        None => bail!(
            "no schema {name:?}; the schemas are: {}",
            SCHEMAS
                .iter()
                .map(|(n, _, _)| *n)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Run `gwsus schema`.
pub fn run(a: Args) -> Result<()> {
    match a.name {
        Some(n) => print!("{}", text(&n)?),
        None => {
            for (n, what, _) in SCHEMAS {
                println!("{n:<18} {what}");
            }
        }
    }
    Ok(())
}
