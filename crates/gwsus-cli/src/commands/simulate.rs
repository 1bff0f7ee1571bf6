//! `gwsus simulate FILE [--response impulse|step] [--transfer NAME] [--dt T]
//! [--t-end T] [--set PATH=VALUE] [--json] [--out DIR] [--plot FILE]`:
//! time-domain simulation (docs/control.md, "Time-domain simulation").
//!
//! A file with a `[mirror_stop]` table is the mirror stop of thesis sec.
//! 5.4.1 (fig. 5.19); any other file is a loop file (the schema of `gwsus
//! loop`), whose closed-loop impulse or step response `--response` asks
//! for.
//!
//! JSON schema: `name`, `kind` (`mirror_stop`, `impulse` or `step`),
//! `dt_s`, `t_end_s`, `steps`, `warnings`, and
//! - mirror stop: `law` (`bang`, `velocity`), `mass_kg`, `v0_m_s`, `tau_s`,
//!   `force_n` (bang) or `gain_n_s_per_m` (velocity), `stop_time_s` (null
//!   if the velocity does not reach zero), `travel_m`, `peak_force_n`,
//!   `peak_force_time_s`, `final_travel_m` (velocity: `m v0 / gain`), and
//!   `series` rows `{time_s, position_m, velocity_m_s, force_n}`;
//! - loop response: `transfer`, `stability` (`stable`, `marginal`,
//!   `unstable`), `closed_loop_poles_hz` (`[re, im]` pairs), `peak`,
//!   `peak_time_s`, `final_value`, `overshoot_percent`,
//!   `settling_time_s` (step; null where undefined),
//!   `impulse_feedthrough` (impulse), and `series` rows `{time_s,
//!   response}` (the transfer's unit; per second for an impulse).

use crate::plot::{Figure, LogLogPlot, Panels};
use anyhow::{bail, Context, Result};
use gwsus::control::sim::{PoleVerdict, ResponseKind};
use gwsus::control::{ControlError, TWO_PI};
use gwsus::model::loopfile::LoopSpec;
use gwsus::model::simulate::{
    is_mirror_stop, LoopResponseOptions, LoopResponseReport, MirrorStopReport, SimulationFile,
    TimeOverrides, Transfer,
};
use gwsus::units::{parse_as, Dim};
use std::path::{Path, PathBuf};

/// Which response of a loop file.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Response {
    /// Unit impulse response.
    Impulse,
    /// Unit step response.
    Step,
}

/// Arguments of `gwsus simulate`.
#[derive(clap::Args, Debug)]
#[command(mut_arg("file", |a| a.help("A mirror-stop file (with a `[mirror_stop]` table, e.g. examples/control/mirror_stop.toml) or a loop file (with `--response`).")), mut_arg("set", |a| a.help(r#"Override a value of the file: `--set mirror_stop.tau="0.3 ms"` (repeatable; docs/conventions.md)."#)), mut_arg("json", |a| a.help("Print machine-readable JSON instead of the summary.")))]
pub struct Args {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub model: crate::args::ModelFileArgs,
    /// Loop files: the closed-loop response to simulate.
    #[arg(long, value_enum)]
    pub response: Option<Response>,
    /// Loop files: the closed-loop transfer (names as in `gwsus loop`):
    /// complementary_sensitivity (T = L/(1+L), the default), sensitivity
    /// (1/(1+L)), closed_loop_plant (P/(1+L)), closed_loop_controller
    /// (H/(1+L)).
    #[arg(long, value_name = "NAME")]
    pub transfer: Option<String>,
    /// Time step ("5 us"; bare numbers are s). Default: from the time
    /// constants (docs/control.md).
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub dt: Option<String>,
    /// End time ("5 ms"). Default: from the time constants.
    #[arg(long = "t-end", value_name = "T", allow_hyphen_values = true)]
    pub t_end: Option<String>,
    /// Write the time series as CSV into this folder (`trajectory.csv`
    /// for a mirror stop, `response.csv` for a loop) with its plot as SVG
    /// and PNG (`trajectory.*`: position, velocity and force in three
    /// panels; `response.*`).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Older spelling: write the plot as one file (.svg or .png; prefer
    /// `--out DIR`).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

/// A time from a flag: a unit string or bare seconds.
fn time_flag(flag: &str, text: &Option<String>) -> Result<Option<f64>> {
    match text {
        None => Ok(None),
        Some(t) => Ok(Some(
            parse_as(t, Dim::TIME).with_context(|| format!("{flag} {t:?}"))?,
        )),
    }
}

/// Run `gwsus simulate`.
pub fn run(args: Args) -> Result<()> {
    if let Some(p) = &args.plot {
        crate::plot::style::plot_format(p)?;
    }
    let times = TimeOverrides {
        dt_s: time_flag("--dt", &args.dt)?,
        t_end_s: time_flag("--t-end", &args.t_end)?,
    };
    let file = &args.model.file;
    let text =
        std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
    let ctx = || format!("simulation file {}", file.display());
    if is_mirror_stop(&text).with_context(ctx)? {
        if let Some(r) = args.response {
            bail!(
                "{}: --response {} is for loop files; a [mirror_stop] file simulates the stop",
                file.display(),
                match r {
                    Response::Impulse => "impulse",
                    Response::Step => "step",
                }
            );
        }
        if args.transfer.is_some() {
            bail!(
                "{}: --transfer is for loop files; a [mirror_stop] file simulates the stop",
                file.display()
            );
        }
        let text = super::apply_sets::<SimulationFile>(&text, &args.model.set)
            .with_context(|| file.display().to_string())?;
        let r = SimulationFile::from_toml(&text)
            .and_then(|f| f.run(times))
            .with_context(ctx)?;
        mirror_stop_output(&args, &r)
    } else {
        let kind = match args.response {
            Some(Response::Impulse) => ResponseKind::Impulse,
            Some(Response::Step) => ResponseKind::Step,
            None => bail!(
                "{}: not a mirror-stop file (no [mirror_stop] table), so read as a loop file: give --response impulse or --response step",
                file.display()
            ),
        };
        let transfer = match &args.transfer {
            Some(t) => Transfer::parse(t).context("--transfer")?,
            None => Transfer::default(),
        };
        let text = super::apply_sets::<LoopSpec>(&text, &args.model.set)
            .with_context(|| file.display().to_string())?;
        let spec =
            LoopSpec::from_toml(&text).with_context(|| format!("loop file {}", file.display()))?;
        let dir = file.parent().map(PathBuf::from).unwrap_or_default();
        let read = |rel: &str| -> Result<String, ControlError> {
            let p = dir.join(rel);
            std::fs::read_to_string(&p).map_err(|e| ControlError::Data {
                what: format!("cannot read {}: {e}", p.display()),
            })
        };
        let r = spec
            .simulate(
                &read,
                &LoopResponseOptions {
                    kind,
                    transfer,
                    times,
                },
            )
            .with_context(|| format!("loop file {}", file.display()))?;
        loop_output(&args, &r)
    }
}

/// The mirror-stop trajectory (`series` of `simulate --json`), as column
/// arrays: one entry per time step.
#[derive(serde::Serialize, schemars::JsonSchema)]
pub struct StopSeries<'a> {
    force_n: &'a [f64],
    position_m: &'a [f64],
    time_s: &'a [f64],
    velocity_m_s: &'a [f64],
}

/// `kind` of a mirror-stop document.
#[derive(serde::Serialize, schemars::JsonSchema)]
pub enum MirrorStopKind {
    /// A `[mirror_stop]` file.
    #[serde(rename = "mirror_stop")]
    MirrorStop,
}

/// `simulate --json` on a `[mirror_stop]` file (keys in alphabetical order,
/// as the map it replaced kept them).
#[derive(serde::Serialize, schemars::JsonSchema)]
pub struct MirrorStopOut<'a> {
    dt_s: f64,
    final_travel_m: Option<f64>,
    /// The bang-bang law's force.
    #[serde(skip_serializing_if = "Option::is_none")]
    force_n: Option<f64>,
    /// The velocity-feedback law's gain.
    #[serde(skip_serializing_if = "Option::is_none")]
    gain_n_s_per_m: Option<f64>,
    kind: MirrorStopKind,
    law: &'a gwsus::model::simulate::LawName,
    mass_kg: f64,
    name: &'a str,
    peak_force_n: f64,
    peak_force_time_s: f64,
    series: StopSeries<'a>,
    steps: usize,
    stop_time_s: Option<f64>,
    t_end_s: f64,
    tau_s: f64,
    travel_m: f64,
    v0_m_s: f64,
    warnings: &'a Vec<String>,
}

/// A closed-loop time response as column arrays, one entry per time step.
#[derive(serde::Serialize, schemars::JsonSchema)]
pub struct ResponseSeries<'a> {
    /// In the transfer's unit (per second for an impulse).
    response: &'a [f64],
    time_s: &'a [f64],
}

/// `kind` of a closed-loop time response.
#[derive(serde::Serialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum ResponseKindName {
    /// The impulse response.
    Impulse,
    /// The step response.
    Step,
}

/// `simulate --json --response` on a loop file (keys in alphabetical
/// order, as the map it replaced kept them).
#[derive(serde::Serialize, schemars::JsonSchema)]
pub struct LoopResponseOut<'a> {
    closed_loop_poles_hz: Vec<[f64; 2]>,
    dt_s: f64,
    final_value: Option<f64>,
    impulse_feedthrough: f64,
    kind: ResponseKindName,
    name: &'a str,
    overshoot_percent: Option<f64>,
    peak: f64,
    peak_time_s: f64,
    series: ResponseSeries<'a>,
    settling_time_s: Option<f64>,
    stability: &'a gwsus::control::sim::PoleVerdict,
    steps: usize,
    t_end_s: f64,
    transfer: &'a gwsus::model::simulate::Transfer,
    warnings: &'a Vec<String>,
}

fn mirror_stop_output(args: &Args, r: &MirrorStopReport) -> Result<()> {
    let tr = &r.trajectory;
    let s = &r.stop;
    let steps = tr.t_s.len() - 1;
    let series = StopSeries {
        force_n: &tr.force_n,
        position_m: &tr.x_m,
        time_s: &tr.t_s,
        velocity_m_s: &tr.v_m_s,
    };
    let (force_n, gain_n_s_per_m) = match s.law {
        gwsus::control::sim::ForceLaw::Bang { force_n } => (Some(force_n), None),
        gwsus::control::sim::ForceLaw::VelocityFeedback { gain_n_s_per_m } => {
            (None, Some(gain_n_s_per_m))
        }
    };
    let doc = MirrorStopOut {
        dt_s: r.dt_s,
        final_travel_m: r.final_travel_m,
        force_n,
        gain_n_s_per_m,
        kind: MirrorStopKind::MirrorStop,
        law: &r.law,
        mass_kg: s.mass_kg,
        name: &r.name,
        peak_force_n: tr.peak_force_n,
        peak_force_time_s: tr.peak_force_time_s,
        series,
        steps,
        stop_time_s: tr.stop_time_s,
        t_end_s: r.t_end_s,
        tau_s: s.tau_s,
        travel_m: tr.travel_m,
        v0_m_s: s.v0_m_s,
        warnings: &r.warnings,
    };
    // no exit 0 with a NaN or an infinity (docs/reliability.md)
    crate::output::check_finite(&doc)?;
    for w in &r.warnings {
        super::warn(w);
    }
    if args.model.json {
        let doc = crate::output::WithModel {
            model: (args.model).model_ref(gwsus::model::ModelKind::Simulation, Some(&r.name)),
            doc: &doc,
        };
        println!("{}", crate::output::json_pretty(&doc)?);
    } else {
        println!("simulate: {}", r.name);
        println!(
            "mirror stop (thesis sec. 5.4.1): mass {} kg, initial velocity {:e} m/s, actuator lag tau {:e} s",
            s.mass_kg, s.v0_m_s, s.tau_s
        );
        match s.law {
            gwsus::control::sim::ForceLaw::Bang { force_n } => println!(
                "force law: bang, a {force_n:e} N command opposing the velocity, released when it reaches 0"
            ),
            gwsus::control::sim::ForceLaw::VelocityFeedback { gain_n_s_per_m } => println!(
                "force law: velocity feedback, command -{gain_n_s_per_m:e} N s/m x velocity"
            ),
        }
        println!(
            "time step: {:.4e} s{}; end: {:.4e} s{}; {steps} steps",
            r.dt_s,
            if r.dt_default { " (default)" } else { "" },
            r.t_end_s,
            if r.t_end_default { " (default)" } else { "" },
        );
        match tr.stop_time_s {
            Some(t) => {
                println!("stop time: {t:.6e} s");
                println!("travel to the stop: {:.6e} m", tr.travel_m);
            }
            None => {
                println!("stop time: none (the velocity does not reach 0 within the end time)");
                println!("travel at the end: {:.6e} m", tr.travel_m);
            }
        }
        if let Some(x) = r.final_travel_m {
            println!("final travel (m v0 / gain): {x:.6e} m");
        }
        println!(
            "peak force: {:.6e} N at {:.6e} s",
            tr.peak_force_n, tr.peak_force_time_s
        );
    }
    // one quantity per panel, on a time axis in the unit of the span
    let panel = |name: &str, unit: &str, v: &[f64]| {
        LogLogPlot::new("", "time", format!("{name} ({unit})"))
            .time_axis()
            .y_scale(crate::plot::Scale::Linear)
            .series(
                name,
                tr.t_s.iter().copied().zip(v.iter().copied()).collect(),
            )
            .without_legend()
    };
    let plot = Panels::new(
        format!("{}: mirror stop", r.name),
        vec![
            panel("position", "m", &tr.x_m),
            panel("velocity", "m/s", &tr.v_m_s),
            panel("force", "N", &tr.force_n),
        ],
    );
    if let Some(d) = &args.out {
        use std::fmt::Write;
        let mut csv = String::from("time_s,position_m,velocity_m_s,force_n\n");
        for k in 0..tr.t_s.len() {
            let _ = writeln!(
                csv,
                "{:e},{:e},{:e},{:e}",
                tr.t_s[k], tr.x_m[k], tr.v_m_s[k], tr.force_n[k]
            );
        }
        let mut out = crate::output::OutDir::create(d, "simulate")?;
        out.write("trajectory.csv", csv)?;
        let mut plots = crate::plot::PlotBatch::default();
        plots.queue(plot.clone(), &mut out, "trajectory")?;
        plots.draw()?;
        out.commit()?;
        if !args.model.json {
            println!(
                "trajectory written to {} (plots trajectory.svg, trajectory.png)",
                d.join("trajectory.csv").display()
            );
        }
    }
    if let Some(p) = &args.plot {
        write_plot(p, &plot)?;
        if !args.model.json {
            println!("plot written to {}", p.display());
        }
    }
    Ok(())
}

/// The older `--plot FILE`: one file, SVG or PNG by its extension.
fn write_plot(p: &Path, plot: &dyn Figure) -> Result<()> {
    plot.write_by_extension(p)
}

fn loop_output(args: &Args, r: &LoopResponseReport) -> Result<()> {
    let t = &r.response;
    let steps = t.t_s.len() - 1;
    crate::output::check_finite(&(&t.t_s, &t.y))?;
    let series = ResponseSeries {
        response: &t.y,
        time_s: &t.t_s,
    };
    let poles_hz: Vec<[f64; 2]> = t
        .poles
        .iter()
        .map(|p| [p.re / TWO_PI, p.im / TWO_PI])
        .collect();
    let kind = match t.kind {
        ResponseKind::Impulse => ResponseKindName::Impulse,
        ResponseKind::Step => ResponseKindName::Step,
    };
    let doc = LoopResponseOut {
        closed_loop_poles_hz: poles_hz,
        dt_s: t.dt_s,
        final_value: t.final_value,
        impulse_feedthrough: t.impulse_feedthrough,
        kind,
        name: &r.name,
        overshoot_percent: t.overshoot_percent,
        peak: t.peak,
        peak_time_s: t.peak_time_s,
        series,
        settling_time_s: t.settling_time_s,
        stability: &t.verdict,
        steps,
        t_end_s: r.t_end_s,
        transfer: &r.transfer,
        warnings: &r.warnings,
    };
    crate::output::check_finite(&doc)?;
    let kind = match t.kind {
        ResponseKind::Impulse => "impulse",
        ResponseKind::Step => "step",
    };
    for w in &r.warnings {
        super::warn(w);
    }
    let formula = match r.transfer {
        Transfer::ComplementarySensitivity => "T = L/(1+L)",
        Transfer::Sensitivity => "S = 1/(1+L)",
        Transfer::ClosedLoopPlant => "P/(1+L)",
        Transfer::ClosedLoopController => "H/(1+L)",
    };
    if args.model.json {
        let doc = crate::output::WithModel {
            model: (args.model).model_ref(gwsus::model::ModelKind::Loop, Some(&r.name)),
            doc: &doc,
        };
        println!("{}", crate::output::json_pretty(&doc)?);
    } else {
        println!("simulate: {}", r.name);
        println!(
            "closed-loop {kind} response of {} {formula} (L = P H, negative feedback)",
            r.transfer.name()
        );
        println!(
            "closed loop: {}, {} poles",
            match t.verdict {
                PoleVerdict::Stable => "stable",
                PoleVerdict::Marginal => "MARGINAL (poles on the imaginary axis)",
                PoleVerdict::Unstable => "UNSTABLE",
            },
            t.poles.len()
        );
        println!(
            "time step: {:.4e} s{}; end: {:.4e} s{}; {steps} steps",
            t.dt_s,
            if r.dt_default { " (default)" } else { "" },
            r.t_end_s,
            if r.t_end_default { " (default)" } else { "" },
        );
        println!("peak: {:.6e} at {:.6e} s", t.peak, t.peak_time_s);
        if t.kind == ResponseKind::Step {
            match t.final_value {
                Some(v) => println!("final value (DC closed-loop gain): {v:.6e}"),
                None => println!("final value: none (the closed loop is not stable)"),
            }
            if let Some(o) = t.overshoot_percent {
                println!("overshoot: {o:.4} %");
            }
            match (t.final_value, t.settling_time_s) {
                (Some(_), Some(s)) => println!("settling time (2 %): {s:.6e} s"),
                (Some(_), None) => println!("settling time (2 %): not within the end time"),
                _ => {}
            }
        } else if t.impulse_feedthrough != 0.0 {
            println!(
                "plus a Dirac term {:e} delta(t) at t = 0, not in the series",
                t.impulse_feedthrough
            );
        }
    }
    let plot = LogLogPlot::new(
        format!("{}: closed-loop {kind} response", r.name),
        "time",
        format!("{} {formula}", r.transfer.name()),
    )
    .time_axis()
    .y_scale(crate::plot::Scale::Linear)
    .series(
        format!("{kind} response"),
        t.t_s.iter().copied().zip(t.y.iter().copied()).collect(),
    );
    if let Some(d) = &args.out {
        use std::fmt::Write;
        let mut csv = String::from("time_s,response\n");
        for (ts, y) in t.t_s.iter().zip(&t.y) {
            let _ = writeln!(csv, "{ts:e},{y:e}");
        }
        let mut out = crate::output::OutDir::create(d, "simulate")?;
        out.write("response.csv", csv)?;
        plot.write_all(&mut out, "response")?;
        out.commit()?;
        if !args.model.json {
            println!(
                "response written to {} (plots response.svg, response.png)",
                d.join("response.csv").display()
            );
        }
    }
    if let Some(p) = &args.plot {
        write_plot(p, &plot)?;
        if !args.model.json {
            println!("plot written to {}", p.display());
        }
    }
    Ok(())
}
