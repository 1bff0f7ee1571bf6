//! `gwsus tf`, `gwsus noise`, `gwsus statespace`: views of an assembly
//! model's dynamic stiffness (exact elements unless the model says
//! `elements = "massless"`; `statespace` is always the lumped model).
//!
//! JSON schemas (stable):
//! - `tf --json`: `{ "model", "from", "to", "frequency_hz": [..], "re": [..],
//!   "im": [..], "magnitude": [..], "phase_deg": [..] }`
//! - `noise --json`: `{ "model", "frequency_hz": [..], "total_m_per_rthz":
//!   [..], "by_element": [{ "name", "asd_m_per_rthz": [..] }],
//!   "by_mechanism": [..], "by_motion": [..] (names `bending`, `axial`,
//!   `torsion`, `spring`), "modal_m_per_rthz": [..] (with `--modal FMAX`
//!   only) }` (docs/schema/noise.json)
//! - `statespace --json`: `{ "model", "states", "inputs", "outputs", "a",
//!   "b", "c", "d", "modes": [{ "index", "frequency_hz", "body", "dof",
//!   "direction", "energy_fraction", "group", "loss_angle", "q",
//!   "readout_effective_mass_kg" }], "equilibrium": {..} }`

use super::mode_rows::{mode_row, ModeRow};
use crate::args::{ModelArgs, OutArgs};
use crate::plot::Figure;
use anyhow::{Context, Result};
use gwsus::assembly::response::parse_freq_spec;
use gwsus::assembly::Assembly;
use gwsus::model::assembly::{load_model_with_sets, AIGO_TOML};
use serde::Serialize;
use std::path::PathBuf;

/// Load a model file, or the embedded AIGO model, with `--set` overrides.
pub fn load(model: &Option<PathBuf>, sets: &[String]) -> Result<Assembly> {
    let (text, name) = match model {
        Some(p) => (
            std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
            p.display().to_string(),
        ),
        None => (AIGO_TOML.to_string(), "embedded AIGO model".to_string()),
    };
    let pairs = gwsus::model::overrides::parse_sets(sets)?;
    let loaded = load_model_with_sets(&text, &pairs).with_context(|| name.clone())?;
    crate::output::print_warnings(&name, &loaded.materials.warnings());
    Ok(loaded.assembly)
}

/// Arguments of `gwsus tf`.
#[derive(clap::Args, Debug)]
#[command(mut_arg("json", |a| a.display_order(4)))]
pub struct TfArgs {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub common: ModelArgs,
    /// Excitation: BODY.DOF (force or torque; DOF in L T V R P Y),
    /// BODY@X,Y,Z.DIR (a force along x, y or z at a point offset from the
    /// centre of mass, e.g. tm@0,0,30mm.x) or ground.DOF (ground
    /// displacement or rotation).
    #[arg(long)]
    pub from: String,
    /// Response: BODY.DOF (displacement or angle), BODY@X,Y,Z.DIR (the
    /// displacement of a point along x, y or z) or `readout`.
    #[arg(long)]
    pub to: String,
    /// Frequencies START:POINTS:STOP in Hz, log-spaced.
    #[arg(long, default_value = "0.1:500:1000")]
    pub freq: String,
    /// `--out DIR`: tf.csv and the Bode plot tf.svg / tf.png.
    #[command(flatten)]
    pub out: OutArgs,
}

/// `tf --json`.
#[derive(Serialize, schemars::JsonSchema)]
pub struct TfOut<'a> {
    /// The model (docs/conventions.md).
    model: gwsus::model::ModelRef,
    from: &'a str,
    to: &'a str,
    frequency_hz: Vec<f64>,
    re: Vec<f64>,
    im: Vec<f64>,
    magnitude: Vec<f64>,
    phase_deg: Vec<f64>,
}

/// Run `gwsus tf`.
pub fn run_tf(a: TfArgs) -> Result<()> {
    let asm = load(&a.common.model, &a.common.set)?;
    let freqs = parse_freq_spec(&a.freq).with_context(|| format!("--freq {:?}", a.freq))?;
    let drive = asm.parse_drive(&a.from)?;
    let probe = asm.parse_probe(&a.to)?;
    let h = asm.transfer(&drive, &probe, &freqs)?;
    let out = TfOut {
        model: a
            .common
            .model_ref(gwsus::model::ModelKind::Assembly, asm.name()),
        from: &a.from,
        to: &a.to,
        re: h.iter().map(|z| z.re).collect(),
        im: h.iter().map(|z| z.im).collect(),
        magnitude: h.iter().map(|z| z.norm()).collect(),
        phase_deg: h.iter().map(|z| z.arg().to_degrees()).collect(),
        frequency_hz: freqs,
    };
    // no exit 0 with a NaN or an infinity, tables included (docs/reliability.md)
    crate::output::check_finite(&out)?;
    if let Some(dir) = &a.out.out {
        use std::fmt::Write;
        let mut csv = String::from("frequency_hz,re,im,magnitude,phase_deg\n");
        for i in 0..out.frequency_hz.len() {
            writeln!(
                csv,
                "{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
                out.frequency_hz[i], out.re[i], out.im[i], out.magnitude[i], out.phase_deg[i]
            )?;
        }
        let mut o = crate::output::OutDir::create(dir, "tf")?;
        o.write("tf.csv", csv)?;
        let label = format!("{} -> {}", a.from, a.to);
        super::control_plot::bode(
            &mut o,
            "tf",
            &format!("{}: {label}", asm.name()),
            &out.frequency_hz,
            &[(label.as_str(), &h)],
            &[],
        )?;
        o.commit()?;
    }
    if a.common.json {
        println!("{}", crate::output::json_pretty(&out)?);
    } else {
        println!("# {}: {} -> {}", asm.name(), a.from, a.to);
        println!(
            "{:>14} {:>14} {:>10}",
            "frequency_Hz", "magnitude", "phase_deg"
        );
        for i in 0..out.frequency_hz.len() {
            println!(
                "{:>14.6e} {:>14.6e} {:>10.3}",
                out.frequency_hz[i], out.magnitude[i], out.phase_deg[i]
            );
        }
        if let Some(dir) = &a.out.out {
            println!("tf.csv and the Bode plot written to {}", dir.display());
        }
    }
    Ok(())
}

/// Arguments of `gwsus noise`.
#[derive(clap::Args, Debug)]
#[command(mut_arg("json", |a| a.display_order(4)))]
pub struct NoiseArgs {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub common: ModelArgs,
    /// Frequencies START:POINTS:STOP in Hz, log-spaced.
    #[arg(long, default_value = "1:1000:5000")]
    pub freq: String,
    /// Older spelling: write the plot as one file, .svg or .png (prefer
    /// `--out DIR`).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// `--out DIR`: noise.csv and the plot of the spectrum and its
    /// breakdown, noise.svg and noise.png.
    #[command(flatten)]
    pub out: OutArgs,
    /// Add the modal estimate (thesis eqs. 2.1 and 3.9: a sum of damped
    /// oscillators over the modes below this frequency, e.g. "5 kHz") as a
    /// cross-check column (`modal_m_per_rthz` in JSON); see docs/model.md for where it
    /// fails.
    #[arg(long, value_name = "FMAX")]
    pub modal: Option<String>,
}

/// `noise --json`.
#[derive(Serialize, schemars::JsonSchema)]
pub struct NoiseOut<'a> {
    /// The model (docs/conventions.md).
    pub model: gwsus::model::ModelRef,
    /// The spectrum and its breakdowns.
    #[serde(flatten)]
    pub spectrum: &'a gwsus::assembly::NoiseSpectrum,
    /// The modal estimate (with `--modal FMAX` only), m/sqrt(Hz).
    #[serde(rename = "modal_m_per_rthz", skip_serializing_if = "Option::is_none")]
    pub modal: Option<&'a Vec<f64>>,
}

/// Run `gwsus noise`.
pub fn run_noise(a: NoiseArgs) -> Result<()> {
    if let Some(p) = &a.plot {
        crate::plot::style::plot_format(p)?;
    }
    let asm = load(&a.common.model, &a.common.set)?;
    let freqs = parse_freq_spec(&a.freq).with_context(|| format!("--freq {:?}", a.freq))?;
    let s = asm.thermal_noise(&freqs)?;
    let modal = match &a.modal {
        Some(f) => {
            let fmax = super::modes::parse_freq("--modal", f)?;
            Some(
                asm.thermal_noise_modal(&freqs, fmax)
                    .with_context(|| format!("--modal {f}"))?,
            )
        }
        None => None,
    };
    // no exit 0 with a NaN or an infinity, tables included (docs/reliability.md)
    crate::output::check_finite(&(&s, &modal))?;
    let plot = super::assembly_plot::noise_plot(asm.name(), &s);
    if let Some(p) = &a.plot {
        plot.write_by_extension(p)?;
    }
    if let Some(dir) = &a.out.out {
        use std::fmt::Write;
        // columns as in `report`'s noise.csv: KIND_NAME, m/sqrt(Hz)
        let terms: Vec<(&str, &gwsus::assembly::NoiseTerm)> = (s.by_element.iter())
            .map(|t| ("element", t))
            .chain(s.by_mechanism.iter().map(|t| ("mechanism", t)))
            .chain(s.by_motion.iter().map(|t| ("motion", t)))
            .collect();
        let mut csv = String::from("frequency_hz,total_m_per_rthz");
        for (kind, t) in &terms {
            write!(csv, ",{kind}_{}_m_per_rthz", t.name)?;
        }
        csv.push('\n');
        for (i, f) in freqs.iter().enumerate() {
            write!(csv, "{f:.9e},{:.9e}", s.total[i])?;
            for (_, t) in &terms {
                write!(csv, ",{:.9e}", t.asd[i])?;
            }
            csv.push('\n');
        }
        let mut o = crate::output::OutDir::create(dir, "noise")?;
        o.write("noise.csv", csv)?;
        plot.write_all(&mut o, "noise")?;
        o.commit()?;
    }
    if a.common.json {
        println!(
            "{}",
            crate::output::json_pretty(&NoiseOut {
                model: a
                    .common
                    .model_ref(gwsus::model::ModelKind::Assembly, asm.name()),
                spectrum: &s,
                modal: modal.as_ref(),
            })?
        );
    } else {
        println!(
            "# {}: suspension thermal noise at the readout, m/sqrt(Hz)",
            asm.name()
        );
        print!("{:>12} {:>11}", "freq_Hz", "total");
        for t in s.by_mechanism.iter().chain(&s.by_motion) {
            print!(" {:>13}", t.name);
        }
        if modal.is_some() {
            print!(" {:>13}", "modal");
        }
        println!();
        let step = (freqs.len() / 40).max(1);
        for i in (0..freqs.len()).step_by(step) {
            print!("{:>12.4e} {:>11.4e}", freqs[i], s.total[i]);
            for t in s.by_mechanism.iter().chain(&s.by_motion) {
                print!(" {:>13.4e}", t.asd[i]);
            }
            if let Some(m) = &modal {
                print!(" {:>13.4e}", m[i]);
            }
            println!();
        }
        if let Some(p) = &a.plot {
            println!("plot written to {}", p.display());
        }
        if let Some(dir) = &a.out.out {
            println!(
                "noise.csv, noise.svg and noise.png written to {}",
                dir.display()
            );
        }
    }
    Ok(())
}

/// Arguments of `gwsus statespace`.
#[derive(clap::Args, Debug)]
#[command(mut_arg("json", |a| a.help("Print JSON (matrices, names, modes, equilibrium)")))]
pub struct StateSpaceArgs {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub common: ModelArgs,
    /// Also write A.csv, B.csv, C.csv, D.csv (with row and column names)
    /// into this folder (`--csv DIR` is the older spelling).
    #[arg(long = "out", visible_alias = "csv", value_name = "DIR")]
    pub csv: Option<PathBuf>,
}

fn write_csv(
    out: &mut crate::output::OutDir,
    name: &str,
    rows: &[String],
    cols: &[String],
    m: &[Vec<f64>],
) -> Result<()> {
    let mut s = String::from("name");
    for c in cols {
        s.push(',');
        s.push_str(c);
    }
    s.push('\n');
    for (r, row) in rows.iter().zip(m) {
        s.push_str(r);
        for v in row {
            s.push_str(&format!(",{v:e}"));
        }
        s.push('\n');
    }
    out.write(name, s).map(|_| ())
}

/// `statespace --json`.
#[derive(Serialize, schemars::JsonSchema)]
pub struct StateSpaceOut<'a> {
    /// The model (docs/conventions.md).
    pub model: gwsus::model::ModelRef,
    /// Matrices and their row and column names.
    #[serde(flatten)]
    pub ss: &'a gwsus::assembly::StateSpace,
    /// The modes with losses.
    pub modes: Vec<ModeRow>,
    /// The static equilibrium.
    pub equilibrium: &'a gwsus::assembly::Equilibrium,
}

/// Run `gwsus statespace`.
pub fn run_statespace(a: StateSpaceArgs) -> Result<()> {
    // the lumped model is the massless-wire model: K and M of
    // `--set model.elements=massless` (with exact elements D(0) would hold
    // the members' weight in their tension while M leaves out their mass)
    let mut sets = a.common.set.clone();
    sets.push("model.elements=massless".into());
    let asm = load(&a.common.model, &sets)?;
    let lumped = asm.lumped()?;
    let ss = lumped.state_space()?;
    // modes with losses (Wittrick-Williams on D(w)), up to just above the
    // highest lumped mode
    let fmax = lumped
        .modes()?
        .iter()
        .map(|m| m.frequency_hz)
        .fold(0.0, f64::max);
    let modes = asm.modes(fmax * 1.01 + 1e-3)?;
    // every number printed, written or serialised, checked first (issue 15
    // item 4): the table and the CSV files as the JSON
    crate::output::check_finite(&(
        &ss,
        modes.iter().map(mode_row).collect::<Vec<_>>(),
        asm.equilibrium(),
    ))?;
    if let Some(dir) = &a.csv {
        let mut out = crate::output::OutDir::create(dir, "statespace")?;
        write_csv(&mut out, "A.csv", &ss.states, &ss.states, &ss.a)?;
        write_csv(&mut out, "B.csv", &ss.states, &ss.inputs, &ss.b)?;
        write_csv(&mut out, "C.csv", &ss.outputs, &ss.states, &ss.c)?;
        write_csv(&mut out, "D.csv", &ss.outputs, &ss.inputs, &ss.d)?;
        out.commit()?;
    }
    if a.common.json {
        println!(
            "{}",
            crate::output::json_pretty(&StateSpaceOut {
                model: a
                    .common
                    .model_ref(gwsus::model::ModelKind::Assembly, asm.name()),
                ss: &ss,
                modes: modes.iter().map(mode_row).collect(),
                equilibrium: asm.equilibrium(),
            })?
        );
        return Ok(());
    }
    println!("# {}: lumped model (massless wires)", asm.name());
    println!(
        "{} states, {} inputs ({}), {} outputs",
        ss.states.len(),
        ss.inputs.len(),
        ss.inputs.join(" "),
        ss.outputs.len()
    );
    println!("\nequilibrium:");
    for m in &asm.equilibrium().members {
        let s = m
            .sections
            .iter()
            .map(|s| {
                format!(
                    "{:.1} MPa (safety {:.2})",
                    s.stress_pa / 1e6,
                    s.safety_factor
                )
            })
            .collect::<Vec<_>>()
            .join(", ");
        println!("  {:<16} tension {:>10.4} N  {s}", m.name, m.tension_n);
    }
    for w in &asm.equilibrium().warnings {
        println!("  warning: {w}");
    }
    println!("\nmodes:");
    println!(
        "  {:>3} {:>12}  {:<8} {:<3} {:>8} {:>11} {:>12}",
        "#", "freq_Hz", "body", "dof", "energy", "Q", "m_eff_kg"
    );
    for m in &modes {
        let opt = |v: Option<f64>| v.map(|x| format!("{x:.4e}")).unwrap_or_else(|| "-".into());
        println!(
            "  {:>3} {:>12.5}  {:<8} {:<3} {:>8.3} {:>11} {:>12}",
            m.index,
            m.frequency_hz,
            m.body,
            m.dof,
            m.energy_fraction,
            opt(m.q),
            opt(m.readout_effective_mass_kg)
        );
    }
    if let Some(dir) = &a.csv {
        println!("\nA, B, C, D written to {}", dir.display());
    }
    Ok(())
}
