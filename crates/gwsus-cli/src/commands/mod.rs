//! One module per subcommand.

pub mod assembly_cmds;
pub mod assembly_plot;
pub mod chain;
pub mod control_plot;
pub mod cryo;
pub mod damping;
pub mod element_plot;
pub mod esd;
pub mod esd_plot;
pub mod field;
pub mod filter;
pub mod loop_cmd;
pub mod loss;
pub mod materials;
pub mod mode_rows;
pub mod modes;
pub mod montecarlo;
pub mod optimize;
pub mod pin;
pub mod report;
pub mod report_assembly;
pub mod schema;
pub mod simulate;
pub mod study;
pub mod study_plot;
pub mod sweep;
pub mod violin_noise;

/// Read a model file and apply `--set PATH=VALUE` overrides to its text
/// (see [`gwsus::model::overrides`]); errors name the file. `T` is the file's
/// schema: if an override makes the text stop fitting it, the error names
/// that `--set` instead of a line of the rewritten text.
pub fn read_with_sets<T: serde::de::DeserializeOwned>(
    path: &std::path::Path,
    sets: &[String],
) -> anyhow::Result<String> {
    use anyhow::Context;
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    apply_sets::<T>(&text, sets).with_context(|| format!("{}", path.display()))
}

/// Apply `--set PATH=VALUE` overrides to model text of schema `T` (see
/// [`read_with_sets`]).
pub fn apply_sets<T: serde::de::DeserializeOwned>(
    text: &str,
    sets: &[String],
) -> anyhow::Result<String> {
    Ok(gwsus::model::overrides::apply_checked::<T>(text, sets)?)
}

/// Print a warning on stderr (results stay on stdout, so `--json` output
/// remains parseable).
pub fn warn(msg: &str) {
    eprintln!("warning: {msg}");
}

/// Format a number for tables: 4 significant digits, scientific when far
/// from 1 ([`gwsus::report::format_number`]).
pub fn num(v: f64) -> String {
    gwsus::report::format_number(v)
}
