//! `gwsus modes FILE`: the natural modes of an element problem below a
//! frequency limit, with dilution factors, losses and end amplitudes; or,
//! for an assembly model file (one with `[[body]]`), the assembly's modes
//! (Wittrick-Williams on its D(w)): body modes, and with
//! `[model] elements = "exact"` the members' violin, bounce and torsion
//! modes.
//!
//! Assembly JSON (stable): `{ "model", "fmax_hz", "modes": [{ "index",
//! "frequency_hz", "motion": "body" | "bending" | "axial" | "torsion",
//! "direction": "x" | "y" | "z" | "rx" | "ry" | "rz", "body", "dof",
//! "element" (member modes only), "group", "energy_fraction", "loss_angle",
//! "q", "readout_effective_mass_kg" }], "groups": [{ "group", "motion",
//! "direction", "count", "frequency_min_hz", "frequency_max_hz" }] }`.

use super::element_plot::{shapes_plot, Curve};
use super::mode_rows::{mode_groups, mode_row, ModeGroup, ModeRow};
use anyhow::{Context, Result};
use gwsus::element::ElementProblem;
use gwsus::material::MaterialDb;
use gwsus::model::element::ElementFile;
use gwsus::modes::{ModeMotion, ModeOptions, Modes};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Arguments of `gwsus modes`.
#[derive(clap::Args, Debug)]
#[command(mut_arg("file", |a| a.help("Element-problem file (TOML, see docs/elements.md), or an assembly model file with `[[body]]` (docs/model.md).")), mut_arg("set", |a| a.help(r#"Override a value of the file: `--set section[1].fibre.radius="250 um"` on an element problem, `--set model.elements=massless` on an assembly (repeatable; docs/conventions.md)."#)), mut_arg("json", |a| a.help(r#"Print JSON: { "modes": [ { index, frequency_hz, motion, direction, dilution, loss_angle, q, end_amplitude_sq_per_kg: [top, bottom] } ] }."#)))]
pub struct Args {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub model: crate::args::ModelFileArgs,
    /// Upper frequency limit: modes strictly below it ("5 kHz" or Hz).
    #[arg(long, default_value = "5000")]
    pub fmax: String,
    /// Only this motion.
    #[arg(long, value_enum)]
    pub motion: Option<MotionArg>,
    /// Write each mode's mass-normalised shape (CSV) and a plot of the
    /// first ones (shapes.svg and shapes.png) into this folder (`--shapes
    /// DIR` is the older spelling of the same flag).
    #[arg(long = "out", visible_alias = "shapes", value_name = "DIR")]
    pub shapes: Option<PathBuf>,
}

/// A motion on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum MotionArg {
    /// transverse bending (pendulum and violin modes)
    Bending,
    /// axial stretch (bounce)
    Axial,
    /// torsion
    Torsion,
}

/// One mode in the JSON output (stable schema).
#[derive(Serialize, schemars::JsonSchema)]
pub struct ModeJson {
    /// 1-based index in frequency order
    pub index: usize,
    /// natural frequency, Hz
    pub frequency_hz: f64,
    /// "bending" | "axial" | "torsion"
    pub motion: ModeMotion,
    /// plane of bending in the global frame, "x" | "y" | "z"
    pub direction: gwsus::modes::Axis,
    /// E_el / (E_el + E_tens)
    pub dilution: f64,
    /// loss angle at the mode frequency
    pub loss_angle: f64,
    /// quality factor (null without loss)
    pub q: Option<f64>,
    /// mass-normalised squared end amplitudes [top, bottom], 1/kg
    #[serde(rename = "end_amplitude_sq_per_kg")]
    pub end_amplitude_sq: [f64; 2],
}

/// The JSON document.
#[derive(Serialize, schemars::JsonSchema)]
pub struct ModesJson {
    /// modes sorted by frequency
    pub modes: Vec<ModeJson>,
}

/// Parse a frequency with an optional unit (Hz if none).
/// A frequency flag's value (`--fmax 5000`, `--fmax "5 kHz"`), range-checked
/// like a file's frequencies (docs/reliability.md); errors name `flag`.
pub fn parse_freq(flag: &str, s: &str) -> Result<f64> {
    use gwsus::units::{check_range, parse_as, Dim};
    match s.trim().parse::<f64>() {
        Ok(v) => check_range(s, v, Dim::FREQUENCY),
        Err(_) => parse_as(s, Dim::FREQUENCY),
    }
    .with_context(|| format!("{flag} {s:?}"))
}

/// Read an element-problem file, with `--set` overrides.
pub fn load(file: &Path, sets: &[String]) -> Result<ElementProblem> {
    let text = super::read_with_sets::<ElementFile>(file, sets)?;
    let f = ElementFile::parse(&text).with_context(|| format!("{}", file.display()))?;
    f.problem(&MaterialDb::embedded())
        .with_context(|| format!("{}", file.display()))
}

/// The JSON view of modes.
pub fn to_json(m: &Modes) -> ModesJson {
    ModesJson {
        modes: m
            .modes
            .iter()
            .map(|m| ModeJson {
                index: m.index,
                frequency_hz: m.frequency_hz,
                motion: m.motion,
                direction: m.direction,
                dilution: m.dilution,
                loss_angle: m.loss_angle,
                q: m.q,
                end_amplitude_sq: m.end_amplitude_sq,
            })
            .collect(),
    }
}

/// Whether a file is an assembly model (has `[[body]]`).
pub fn is_assembly(text: &str) -> bool {
    text.parse::<toml::Table>()
        .map(|t| t.contains_key("body"))
        .unwrap_or(false)
}

/// `modes --json` on an assembly model.
#[derive(Serialize, schemars::JsonSchema)]
pub struct AssemblyModesOut<'a> {
    /// The model (docs/conventions.md).
    pub model: gwsus::model::ModelRef,
    /// The search limit, Hz.
    pub fmax_hz: f64,
    /// The modes below it.
    pub modes: &'a [ModeRow],
    /// Groups of near-degenerate modes.
    pub groups: &'a [ModeGroup],
}

fn run_assembly(a: &Args) -> Result<()> {
    if a.shapes.is_some() {
        anyhow::bail!("--shapes applies to element problems only");
    }
    let asm = super::assembly_cmds::load(&Some(a.model.file.clone()), &a.model.set)?;
    let fmax = parse_freq("--fmax", &a.fmax)?;
    let modes = asm
        .modes(fmax)
        .with_context(|| format!("{} (--fmax {})", a.model.file.display(), a.fmax))?;
    let modes: Vec<_> = modes
        .into_iter()
        .filter(|m| match a.motion {
            None => true,
            Some(MotionArg::Bending) => m.motion == ModeMotion::Bending,
            Some(MotionArg::Axial) => m.motion == ModeMotion::Axial,
            Some(MotionArg::Torsion) => m.motion == ModeMotion::Torsion,
        })
        .collect();
    let rows: Vec<ModeRow> = modes.iter().map(mode_row).collect();
    let groups = mode_groups(&rows);
    if a.model.json {
        let doc = AssemblyModesOut {
            model: a
                .model
                .model_ref(gwsus::model::ModelKind::Assembly, Some(asm.name())),
            fmax_hz: fmax,
            modes: &rows,
            groups: &groups,
        };
        println!("{}", crate::output::json_pretty(&doc)?);
        return Ok(());
    }
    println!(
        "{}: {} bodies, {} members; {} modes below {} Hz",
        asm.name(),
        asm.bodies().len(),
        asm.members().len(),
        modes.len(),
        fmax
    );
    println!(
        "{:>5} {:>12} {:>8} {:>4} {:>12} {:>5} {:>11} {:>11} {:>10}",
        "index",
        "freq (Hz)",
        "motion",
        "dir",
        "body/element",
        "group",
        "loss angle",
        "Q",
        "dilution"
    );
    for m in &modes {
        let who = match &m.element {
            Some(e) => e.clone(),
            None => format!("{}.{}", m.body, m.dof),
        };
        println!(
            "{:>5} {:>12.6} {:>8} {:>4} {:>12} {:>5} {:>11} {:>11} {:>10}",
            m.index,
            m.frequency_hz,
            m.motion,
            m.direction,
            who,
            m.group.map_or("-".to_string(), |g| g.to_string()),
            m.loss_angle.map_or("-".to_string(), |v| format!("{v:.4e}")),
            m.q.map_or("-".to_string(), |q| format!("{q:.4e}")),
            m.dilution.map_or("-".to_string(), |d| format!("{d:.3e}")),
        );
    }
    for g in &groups {
        println!(
            "group {}: {} {} {} modes, {:.6} .. {:.6} Hz",
            g.group, g.count, g.motion, g.direction, g.frequency_min_hz, g.frequency_max_hz
        );
    }
    Ok(())
}

/// Run `gwsus modes`.
pub fn run(a: Args) -> Result<()> {
    let text = std::fs::read_to_string(&a.model.file)
        .with_context(|| format!("reading {}", a.model.file.display()))?;
    if is_assembly(&text) {
        return run_assembly(&a);
    }
    let p = load(&a.model.file, &a.model.set)?;
    let fmax = parse_freq("--fmax", &a.fmax)?;
    let motions = a.motion.map(|m| {
        vec![match m {
            MotionArg::Bending => ModeMotion::Bending,
            MotionArg::Axial => ModeMotion::Axial,
            MotionArg::Torsion => ModeMotion::Torsion,
        }]
    });
    let opts = ModeOptions {
        f_max_hz: fmax,
        motions,
        samples_per_piece: if a.shapes.is_some() { 8 } else { 0 },
        ..Default::default()
    };
    let modes = p
        .modes(&opts)
        .with_context(|| format!("{} (--fmax {})", a.model.file.display(), a.fmax))?;
    // no exit 0 with a NaN or an infinity, tables included (docs/reliability.md)
    crate::output::check_finite(&to_json(&modes))?;
    if a.model.json {
        let doc = crate::output::WithModel {
            model: (a.model).model_ref(gwsus::model::ModelKind::Element, Some(&p.element.name)),
            doc: &to_json(&modes),
        };
        println!("{}", crate::output::json_pretty(&doc)?);
    } else {
        println!(
            "{}: {} sections, {:.4} m, tension {:.4} N; {} modes below {} Hz",
            p.element.name,
            p.element.sections.len(),
            p.element.total_length(),
            p.tension,
            modes.modes.len(),
            fmax
        );
        println!(
            "{:>5} {:>12} {:>8} {:>4} {:>11} {:>11} {:>11} {:>11} {:>11}",
            "index",
            "freq (Hz)",
            "motion",
            "dir",
            "dilution",
            "loss angle",
            "Q",
            "psi^2 top",
            "psi^2 bot"
        );
        for m in &modes.modes {
            let motion = m.motion.as_str();
            let dir = m.direction.as_str();
            println!(
                "{:>5} {:>12.4} {:>8} {:>4} {:>11.4e} {:>11.4e} {:>11} {:>11.4e} {:>11.4e}",
                m.index,
                m.frequency_hz,
                motion,
                dir,
                m.dilution,
                m.loss_angle,
                m.q.map_or("-".to_string(), |q| format!("{q:.4e}")),
                m.end_amplitude_sq[0],
                m.end_amplitude_sq[1]
            );
        }
    }
    if let Some(dir) = &a.shapes {
        // mode files of an earlier run with more modes are stale
        let mut out = crate::output::OutDir::create(dir, "modes")?.stale_numbered("mode-", ".csv");
        let mut curves = Vec::new();
        for m in &modes.modes {
            let name = format!("mode-{:03}.csv", m.index);
            // columns named by what they hold (docs/elements.md): the two
            // bending displacements, or the one axial or torsional motion
            let mut s = String::new();
            match m.motion {
                ModeMotion::Bending => {
                    s.push_str("z_m,ux_per_rtkg,uy_per_rtkg\n");
                    for pt in &m.shape {
                        s.push_str(&format!("{:.9e},{:.9e},{:.9e}\n", pt.z, pt.u[0], pt.u[1]));
                    }
                }
                other => {
                    s.push_str(if other == ModeMotion::Torsion {
                        "z_m,rz_per_rtkg_m2\n"
                    } else {
                        "z_m,uz_per_rtkg\n"
                    });
                    for pt in &m.shape {
                        s.push_str(&format!("{:.9e},{:.9e}\n", pt.z, pt.u[0]));
                    }
                }
            }
            out.write(&name, s)?;
            if m.motion == ModeMotion::Bending && curves.len() < 6 {
                let k = if m.direction == gwsus::modes::Axis::Y {
                    1
                } else {
                    0
                };
                curves.push(Curve {
                    label: format!("{} {:.1} Hz ({:?})", m.index, m.frequency_hz, m.direction),
                    points: m.shape.iter().map(|p| (p.u[k], p.z)).collect(),
                });
            }
        }
        if !curves.is_empty() {
            shapes_plot(&format!("{}: bending mode shapes", p.element.name), curves)
                .write_all(&mut out, "shapes")?;
        }
        out.commit()?;
        if !a.model.json {
            println!("shapes written to {}", dir.display());
        }
    }
    Ok(())
}
