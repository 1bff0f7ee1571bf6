//! `gwsus chain FILE --freq SPEC`: the 1-D isolation chain (longitudinal
//! plus vertical, pygwinc's `suspQuad` physics; `gwsus::isolation::chain1d`):
//! the test mass's force-to-displacement transfer functions and its
//! suspension thermal noise along the beam, with the part of each stage.
//!
//! JSON: `{model: {name, vh_coupling_rad, stages: [{name, mass_kg,
//! temperature_k}]}, frequency_hz, longitudinal_tf: {re, im,
//! magnitude_m_per_n}, vertical_tf: {re, im, magnitude_m_per_n},
//! noise_asd_m_per_rthz, by_stage: [{name, horizontal_psd_m2_per_hz,
//! vertical_psd_m2_per_hz}]}`. x is along the beam, z vertical up.

use super::num;
use anyhow::{Context, Result};
use gwsus::isolation::chain1d::ChainResponse;
use gwsus::model::chain::ChainFile;
use num_complex::Complex64;
use serde::Serialize;

/// Arguments of `gwsus chain`.
#[derive(clap::Args, Debug)]
#[command(mut_arg("file", |a| a.help("1-D chain file (TOML with a `[chain]` table, e.g. examples/assembly/quad-1d.toml).")), mut_arg("set", |a| a.help(r#"Override a value of the file: `--set chain.temperature="120 K"` (repeatable; docs/conventions.md)."#)), mut_arg("json", |a| a.help("Print JSON instead of the table.")))]
pub struct Args {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub model: crate::args::ModelFileArgs,
    /// Frequencies (docs/conventions.md): a value, a list, FLO:FHI or
    /// gwinc's FLO:NPOINTS:FHI (log-spaced).
    #[arg(long, default_value = "1:200:1000")]
    pub freq: String,
}

#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct StageOut {
    name: String,
    mass_kg: f64,
    temperature_k: f64,
}

#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct ModelOut {
    /// The keys of every command's model object (docs/conventions.md).
    #[serde(flatten)]
    id: gwsus::model::ModelRef,
    vh_coupling_rad: f64,
    stages: Vec<StageOut>,
}

#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct Tf {
    re: Vec<f64>,
    im: Vec<f64>,
    magnitude_m_per_n: Vec<f64>,
}

impl Tf {
    fn of(v: &[Complex64]) -> Tf {
        Tf {
            re: v.iter().map(|z| z.re).collect(),
            im: v.iter().map(|z| z.im).collect(),
            magnitude_m_per_n: v.iter().map(|z| z.norm()).collect(),
        }
    }
}

#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct StageNoise {
    name: String,
    horizontal_psd_m2_per_hz: Vec<f64>,
    vertical_psd_m2_per_hz: Vec<f64>,
}

#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct Out {
    model: ModelOut,
    frequency_hz: Vec<f64>,
    longitudinal_tf: Tf,
    vertical_tf: Tf,
    noise_asd_m_per_rthz: Vec<f64>,
    by_stage: Vec<StageNoise>,
}

/// Run `gwsus chain`.
pub fn run(args: Args) -> Result<()> {
    let path = &args.model.file;
    let text = super::read_with_sets::<ChainFile>(path, &args.model.set)?;
    let chain = ChainFile::parse(&text)
        .and_then(|f| f.build())
        .with_context(|| format!("{}", path.display()))?;
    let freqs = gwsus::freq::parse_freq_spec(&args.freq).context("--freq")?;
    let r: ChainResponse = chain
        .response(&freqs)
        .with_context(|| format!("{}", path.display()))?;
    let out = Out {
        model: ModelOut {
            id: (args.model).model_ref(gwsus::model::ModelKind::Chain, Some(&chain.name)),
            vh_coupling_rad: chain.theta,
            stages: chain
                .stages
                .iter()
                .map(|s| StageOut {
                    name: s.name.clone(),
                    mass_kg: s.mass_kg,
                    temperature_k: s.temperature_k,
                })
                .collect(),
        },
        frequency_hz: r.freq_hz.clone(),
        longitudinal_tf: Tf::of(&r.h_tf),
        vertical_tf: Tf::of(&r.v_tf),
        noise_asd_m_per_rthz: r.noise.iter().map(|p| p.sqrt()).collect(),
        by_stage: chain
            .stages
            .iter()
            .enumerate()
            .map(|(i, s)| StageNoise {
                name: s.name.clone(),
                horizontal_psd_m2_per_hz: r.noise_h[i].clone(),
                vertical_psd_m2_per_hz: r.noise_v[i].clone(),
            })
            .collect(),
    };
    // no exit 0 with a non-finite number (docs/reliability.md)
    crate::output::check_finite(&out)?;
    if args.model.json {
        println!("{}", crate::output::json_pretty(&out)?);
        return Ok(());
    }
    println!(
        "{}: {} stages, vertical-to-beam coupling {} rad",
        out.model.id.name,
        out.model.stages.len(),
        num(out.model.vh_coupling_rad)
    );
    println!(
        "{:>12} {:>14} {:>14} {:>16}",
        "freq (Hz)", "|x/F| (m/N)", "|z/F| (m/N)", "noise (m/rtHz)"
    );
    for i in 0..out.frequency_hz.len() {
        println!(
            "{:>12} {:>14} {:>14} {:>16}",
            num(out.frequency_hz[i]),
            num(out.longitudinal_tf.magnitude_m_per_n[i]),
            num(out.vertical_tf.magnitude_m_per_n[i]),
            num(out.noise_asd_m_per_rthz[i])
        );
    }
    Ok(())
}
