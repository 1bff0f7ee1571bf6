//! Value parsers for command-line quantities with units ("25 um", "5 kHz").
//!
//! Each parser checks the dimension and that the value is positive; clap
//! puts the flag name in front of the message, so an error reads
//! `invalid value '4 kg' for '--fibre-radius <R>': expected a length, got "4 kg" (a mass)`.

use gwsus::units::{parse_as, Dim};

fn positive(text: &str, dim: Dim) -> Result<f64, String> {
    let v = parse_as(text, dim).map_err(|e| e.to_string())?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{text:?} must be positive"))
    }
}

/// A positive length, m.
pub fn length(text: &str) -> Result<f64, String> {
    positive(text, Dim::LENGTH)
}

/// A positive mass, kg.
pub fn mass(text: &str) -> Result<f64, String> {
    positive(text, Dim::MASS)
}

/// A positive temperature, K.
pub fn temperature(text: &str) -> Result<f64, String> {
    positive(text, Dim::TEMPERATURE)
}

/// A positive power, W.
pub fn power(text: &str) -> Result<f64, String> {
    positive(text, Dim::POWER)
}

/// A positive force, N.
pub fn force(text: &str) -> Result<f64, String> {
    positive(text, Dim::FORCE)
}

/// A pure number (finite, in the range of [`gwsus::units`]); the command
/// checks its own range, so that the error exits 1 like a file's.
pub fn number(text: &str) -> Result<f64, String> {
    gwsus::units::parse_as(text, Dim::NONE).map_err(|e| e.to_string())
}

/// Frequencies in the one `--freq` syntax ([`gwsus::freq`]): a value, a
/// comma list (`10,100,1000`, `"10 Hz, 1 kHz"`), `FLO:FHI` or gwinc's
/// `FLO:NPOINTS:FHI`. Bare numbers are Hz.
pub fn frequency_list(text: &str) -> Result<FreqList, String> {
    gwsus::freq::parse_freq_spec(text)
        .map(FreqList)
        .map_err(|e| e.to_string())
}

/// A parsed list of frequencies, Hz.
#[derive(Clone, Debug, PartialEq)]
pub struct FreqList(pub Vec<f64>);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_rejects() {
        assert_eq!(length("25 um").unwrap(), 25e-6);
        assert!(length("4 kg").unwrap_err().contains("expected a length"));
        assert!(length("0 mm").unwrap_err().contains("positive"));
        assert!(length("-3 mm").is_err());
        assert_eq!(frequency_list("10, 1 kHz").unwrap().0, vec![10.0, 1000.0]);
        assert!(frequency_list(" , ").unwrap_err().contains("no frequency"));
        assert!(frequency_list("10,-1").unwrap_err().contains("positive"));
        let g = frequency_list("1:3:100").unwrap().0;
        assert!(g
            .iter()
            .zip([1.0, 10.0, 100.0])
            .all(|(a, b)| (a / b - 1.0).abs() < 1e-14));
        assert!(frequency_list("10 rad/s").is_err());
    }
}

/// The model arguments of the commands whose model file is optional
/// (`gwsus tf`, `gwsus noise`, `gwsus statespace`, `gwsus report`): the
/// model file (the embedded AIGO model without it), `--set` overrides and
/// `--json`. Each command `#[command(flatten)]`s it and words its help
/// with `mut_arg(..)`; the commands whose model file is required flatten
/// [`ModelFileArgs`], and the files a command writes go to [`OutArgs`]'s
/// `--out DIR` (or the command's own `--out`, e.g. `report`'s with its
/// default folder). `sweep` flattens it too (its model file required
/// unless `sweep merge` is run).
#[derive(clap::Args, Debug, Clone)]
pub struct ModelArgs {
    /// Model file (TOML). Without it, the embedded AIGO model.
    pub model: Option<std::path::PathBuf>,
    /// Override a model value: `--set element.ribbon.thickness="50 um"`
    /// (repeatable; see docs/model.md).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `--out DIR`: the folder a command writes its files into (CSV tables,
/// plots as SVG and PNG), the same flag on every command that writes files
/// (docs/conventions.md "Output").
#[derive(clap::Args, Debug, Clone, Default)]
pub struct OutArgs {
    /// Write the files (CSV, plots as SVG and PNG) into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<std::path::PathBuf>,
}

/// The model arguments of a command whose model file is required (`modes`,
/// `violin-noise`, `loop`, `damping`, `field`, `esd`, `pin`, `simulate`,
/// `chain`, `montecarlo`, `optimize`): the file, `--set` overrides and `--json`. Each command
/// flattens it and names its kind of file with `mut_arg("file", ..)`.
#[derive(clap::Args, Debug, Clone)]
pub struct ModelFileArgs {
    /// Model file (TOML).
    #[arg(value_name = "FILE")]
    pub file: std::path::PathBuf,
    /// Override a value of the file: `--set PATH=VALUE` (repeatable;
    /// docs/conventions.md).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Print JSON instead of the tables.
    #[arg(long)]
    pub json: bool,
}

impl ModelArgs {
    /// The `model` object of this command's JSON: the file (or the
    /// embedded AIGO model) and the `--set` overrides.
    pub fn model_ref(&self, kind: gwsus::model::ModelKind, name: &str) -> gwsus::model::ModelRef {
        let source = match &self.model {
            Some(p) => p.display().to_string(),
            None => "embedded AIGO model".to_string(),
        };
        gwsus::model::ModelRef::new(kind, Some(name), &source, &self.set)
    }
}

impl ModelFileArgs {
    /// The `model` object of this command's JSON: the file and the `--set`
    /// overrides; `name` (the file's own) falls back to the file stem.
    pub fn model_ref(
        &self,
        kind: gwsus::model::ModelKind,
        name: Option<&str>,
    ) -> gwsus::model::ModelRef {
        gwsus::model::ModelRef::new(kind, name, &self.file.display().to_string(), &self.set)
    }
}
