//! `gwsus damping FILE [--json] [--plot DIR]`: local damping of a suspended
//! test mass with the quadrant capacitive sensors and electrostatic
//! actuators (thesis sec. 6.4, figs. 6.16-6.24).
//!
//! JSON schema (stable): the library's `DampingReport` without the long
//! arrays: `name`, `stable`, `max_real_part_per_s`, `modes` `[{dof,
//! frequency_open_hz, q_open, frequency_closed_hz, q_closed,
//! decay_time_open_s, decay_time_closed_s}]`, `margins` `[{dof,
//! unity_gain_hz, phase_margin_deg, gain_margin_db, stable}]`, `coupling`
//! `{sensor_gain, actuator_gain, sensing_matrix, pitch_per_x_first_order_rad_per_m,
//! yaw_per_x_first_order_rad_per_m, actuation_matrix, rms_ideal,
//! rms_open, rms_mismatched, quadrant_force_rms_n, leak_from_x_ideal_rad,
//! leak_from_x_mismatched_rad, leak_ratio_at_x_mode_rad_per_m}`, `sensor_noise_m_per_rthz`,
//! `sensor_sensitivity_v_per_m` (given, or from `[sensor.lrc]`), `cage`
//! (the body carrying the quadrant plate, `"ground"` by default), `decays` `[{dof,
//! t_1e_open_s, t_1e_closed_s}]`, `steps` `[{dof, setpoint, final_value,
//! final_force_n}]` (position control, figs. 6.18, 6.21, 6.24). The
//! spectra, quadrant-force ASDs and time traces go to CSV files with
//! `--plot DIR`.

use crate::plot::{LogLogPlot, Scale};
use anyhow::{Context, Result};
use gwsus::model::assembly::load_model;
use gwsus::model::damping::DampingFile;
use gwsus::study::damping::{DampingReport, DampingSystem, DOFS};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `gwsus damping`.
#[derive(clap::Args, Debug)]
#[command(mut_arg("file", |a| a.help("Damping file (TOML), e.g. examples/electrostatic/aigo_damping.toml.")), mut_arg("set", |a| a.help("Override a value of the damping file: `--set loop.L.kd=2` (repeatable; see docs/model.md).")), mut_arg("json", |a| a.help("Print machine-readable JSON instead of a table.")))]
pub struct Args {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub model: crate::args::ModelFileArgs,
    /// Write spectra and time-response plots (SVG and PNG) and CSV files
    /// into this folder.
    /// (`--plot DIR` is the older spelling of `--out DIR`.)
    #[arg(long = "out", visible_alias = "plot", value_name = "DIR")]
    pub plot: Option<PathBuf>,
}

#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct DecaySummary<'a> {
    dof: &'a str,
    t_1e_open_s: f64,
    t_1e_closed_s: f64,
}

#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct Json<'a> {
    name: &'a str,
    stable: bool,
    /// Largest closed-loop real part, 1/s.
    #[serde(rename = "max_real_part_per_s")]
    max_real_part: f64,
    modes: &'a [gwsus::study::damping::ModeQ],
    margins: &'a [gwsus::study::damping::LoopMargins],
    coupling: &'a gwsus::study::damping::Coupling,
    sensor_noise_m_per_rthz: f64,
    sensor_sensitivity_v_per_m: f64,
    cage: &'a str,
    decays: Vec<DecaySummary<'a>>,
    steps: Vec<StepSummary<'a>>,
}

#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct StepSummary<'a> {
    dof: &'a str,
    setpoint: f64,
    final_value: f64,
    final_force_n: [f64; 4],
}

/// Run the command.
pub fn run(args: Args) -> Result<()> {
    let path = &args.model.file;
    let text = super::read_with_sets::<DampingFile>(path, &args.model.set)?;
    let spec =
        gwsus::model::damping::parse(&text).with_context(|| format!("{}", path.display()))?;
    let model_path = path
        .parent()
        .unwrap_or_else(|| Path::new("."))
        .join(&spec.model);
    let model_text = std::fs::read_to_string(&model_path).with_context(|| {
        format!(
            "{}: model = {:?}: reading {}",
            path.display(),
            spec.model,
            model_path.display()
        )
    })?;
    let loaded = load_model(&model_text).with_context(|| format!("{}", model_path.display()))?;
    let sys = DampingSystem::from_assembly(&loaded.assembly, &spec)
        .with_context(|| format!("{}", path.display()))?;
    let report = sys
        .analyse(&spec)
        .with_context(|| format!("{}", path.display()))?;
    if let Some(dir) = &args.plot {
        let mut out = crate::output::OutDir::create(dir, "damping")?;
        write_outputs(&mut out, &report)?;
        out.commit()?;
    }
    {
        let j = Json {
            name: &report.name,
            stable: report.stable,
            max_real_part: report.max_real_part,
            modes: &report.modes,
            margins: &report.margins,
            coupling: &report.coupling,
            sensor_noise_m_per_rthz: report.sensor_noise_m_per_rthz,
            sensor_sensitivity_v_per_m: report.sensor_sensitivity_v_per_m,
            cage: &report.cage,
            decays: report
                .decays
                .iter()
                .map(|d| DecaySummary {
                    dof: &d.dof,
                    t_1e_open_s: d.t_1e_open_s,
                    t_1e_closed_s: d.t_1e_closed_s,
                })
                .collect(),
            steps: report
                .steps
                .iter()
                .map(|d| StepSummary {
                    dof: &d.dof,
                    setpoint: d.setpoint,
                    final_value: d.final_value,
                    final_force_n: d.final_force_n,
                })
                .collect(),
        };
        // checked for the table too (issue 15 item 4)
        crate::output::check_finite(&j)?;
        if args.model.json {
            let j = crate::output::WithModel {
                model: (args.model).model_ref(gwsus::model::ModelKind::Damping, Some(&report.name)),
                doc: &j,
            };
            println!("{}", crate::output::json_pretty(&j)?);
        } else {
            print!("{}", table(&report));
        }
    }
    Ok(())
}

fn table(r: &DampingReport) -> String {
    use super::num;
    let mut s = String::new();
    let _ = writeln!(s, "{}", r.name);
    let _ = writeln!(
        s,
        "closed loop {} (largest real part {} 1/s)",
        if r.stable { "stable" } else { "UNSTABLE" },
        num(r.max_real_part)
    );
    let _ = writeln!(
        s,
        "\n{:>4} {:>10} {:>10} {:>10} {:>10} {:>11} {:>11}",
        "dof", "f open Hz", "Q open", "f cl Hz", "Q closed", "tau open s", "tau cl s"
    );
    for m in &r.modes {
        let _ = writeln!(
            s,
            "{:>4} {:>10} {:>10} {:>10} {:>10} {:>11} {:>11}",
            m.dof,
            num(m.frequency_open_hz),
            num(m.q_open),
            num(m.frequency_closed_hz),
            num(m.q_closed),
            num(m.decay_time_open_s),
            num(m.decay_time_closed_s)
        );
    }
    let _ = writeln!(s, "\nsingle-loop margins (other loops open):");
    for m in &r.margins {
        let _ = writeln!(
            s,
            "  {}: unity gain at {} Hz, phase margin {} deg, gain margin {}, {}",
            m.dof,
            m.unity_gain_hz
                .iter()
                .map(|f| num(*f))
                .collect::<Vec<_>>()
                .join(", "),
            m.phase_margin_deg.map_or("-".into(), num),
            m.gain_margin_db
                .map_or("none (no phase crossing)".into(), |g| format!(
                    "{} dB",
                    num(g)
                )),
            match m.stable {
                Some(true) => "stable",
                Some(false) => "UNSTABLE",
                None => "stability undetermined",
            }
        );
    }
    let c = &r.coupling;
    let _ = writeln!(
        s,
        "\ncross-coupling: sensor gains {:?}, actuator gains {:?}",
        c.sensor_gain, c.actuator_gain
    );
    let _ = writeln!(
        s,
        "  sensed pitch per x {} rad/m (first order {}), yaw per x {} rad/m (first order {})",
        num(c.sensing_matrix[1][0]),
        num(c.pitch_per_x_first_order_rad_per_m),
        num(c.sensing_matrix[2][0]),
        num(c.yaw_per_x_first_order_rad_per_m)
    );
    let _ = writeln!(
        s,
        "  sensed pitch per yaw {}, yaw per pitch {}; sensed x gain {}",
        num(c.sensing_matrix[1][2]),
        num(c.sensing_matrix[2][1]),
        num(c.sensing_matrix[0][0])
    );
    let _ = writeln!(
        s,
        "  cage-x-driven RMS pitch, yaw: ideal gains {}, {} rad; configured {}, {} rad; |P/x|, |Y/x| at the x mode {}, {} rad/m",
        num(c.leak_from_x_ideal[0]),
        num(c.leak_from_x_ideal[1]),
        num(c.leak_from_x_mismatched[0]),
        num(c.leak_from_x_mismatched[1]),
        num(c.leak_ratio_at_x_mode_rad_per_m[0]),
        num(c.leak_ratio_at_x_mode_rad_per_m[1])
    );
    let _ = writeln!(
        s,
        "  torque per x force: pitch {} m, yaw {} m",
        num(c.actuation_matrix[1][0]),
        num(c.actuation_matrix[2][0])
    );
    let _ = writeln!(
        s,
        "  RMS relative motion (L m, P rad, Y rad): open {}, {}, {}; ideal gains {}, {}, {}; configured {}, {}, {}",
        num(c.rms_open[0]),
        num(c.rms_open[1]),
        num(c.rms_open[2]),
        num(c.rms_ideal[0]),
        num(c.rms_ideal[1]),
        num(c.rms_ideal[2]),
        num(c.rms_mismatched[0]),
        num(c.rms_mismatched[1]),
        num(c.rms_mismatched[2])
    );
    let _ = writeln!(
        s,
        "RMS quadrant forces (configured gains): {} N",
        c.quadrant_force_rms_n
            .iter()
            .map(|f| num(*f))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        s,
        "sensor sensitivity {} V/m, displacement noise {} m/sqrt(Hz); quadrant plate on {}",
        num(r.sensor_sensitivity_v_per_m),
        num(r.sensor_noise_m_per_rthz),
        r.cage
    );
    for d in &r.decays {
        let _ = writeln!(
            s,
            "decay of {} offset to 1/e: open {} s, closed {} s",
            d.dof,
            num(d.t_1e_open_s),
            num(d.t_1e_closed_s)
        );
    }
    for d in &r.steps {
        let _ = writeln!(
            s,
            "set-point step of {} by {}: settles at {} ({:.1} %), DC quadrant forces {} {} {} {} N",
            d.dof,
            num(d.setpoint),
            num(d.final_value),
            100.0 * d.final_value / d.setpoint,
            num(d.final_force_n[0]),
            num(d.final_force_n[1]),
            num(d.final_force_n[2]),
            num(d.final_force_n[3])
        );
    }
    s
}

fn write_outputs(out: &mut crate::output::OutDir, r: &DampingReport) -> Result<()> {
    let sp = &r.spectra;
    let unit = ["m", "rad", "rad"];
    let name = ["x (L)", "pitch (P)", "yaw (Y)"];
    let mut csv = String::from(
        "frequency_hz,dof,open,closed,closed_seismic,closed_sensor_noise,closed_mismatched\n",
    );
    for j in 0..3 {
        for (k, f) in sp.freq_hz.iter().enumerate() {
            let _ = writeln!(
                csv,
                "{f:e},{},{:e},{:e},{:e},{:e},{:e}",
                DOFS[j],
                sp.open[j][k],
                sp.closed[j][k],
                sp.closed_seismic[j][k],
                sp.closed_sensor_noise[j][k],
                sp.closed_mismatched[j][k]
            );
        }
        let pts = |v: &[f64]| -> Vec<(f64, f64)> {
            sp.freq_hz.iter().copied().zip(v.iter().copied()).collect()
        };
        LogLogPlot::new(
            format!("{} relative to the cage: damping off and on", name[j]),
            "frequency (Hz)",
            format!("ASD ({}/sqrt(Hz))", unit[j]),
        )
        .series("undamped", pts(&sp.open[j]))
        .series("damped, total", pts(&sp.closed[j]))
        .series("damped, seismic part", pts(&sp.closed_seismic[j]))
        .series("damped, sensor noise part", pts(&sp.closed_sensor_noise[j]))
        .series(
            "damped, mismatched quadrant gains",
            pts(&sp.closed_mismatched[j]),
        )
        .write_all(out, &format!("damping_spectrum_{}", DOFS[j]))?;
    }
    out.write("damping_spectra.csv", csv)?;
    let mut csv = String::from("frequency_hz,f1_n,f2_n,f3_n,f4_n\n");
    for (k, f) in sp.freq_hz.iter().enumerate() {
        let q = &sp.quadrant_force;
        let _ = writeln!(
            csv,
            "{f:e},{:e},{:e},{:e},{:e}",
            q[0][k], q[1][k], q[2][k], q[3][k]
        );
    }
    out.write("damping_quadrant_force.csv", csv)?;
    for d in &r.decays {
        let j = DOFS.iter().position(|x| *x == d.dof).unwrap_or(0);
        let mut csv = String::from("t_s,open_L,open_P,open_Y,closed_L,closed_P,closed_Y\n");
        for (k, t) in d.t_s.iter().enumerate() {
            let _ = writeln!(
                csv,
                "{t:e},{:e},{:e},{:e},{:e},{:e},{:e}",
                d.open[0][k],
                d.open[1][k],
                d.open[2][k],
                d.closed[0][k],
                d.closed[1][k],
                d.closed[2][k]
            );
        }
        out.write(&format!("damping_decay_{}.csv", d.dof), csv)?;
        let pts = |v: &[f64]| -> Vec<(f64, f64)> {
            d.t_s.iter().copied().zip(v.iter().copied()).collect()
        };
        // one quantity (one unit) per panel: the offset degree of
        // freedom, then each cross-coupled one
        let mut panels = vec![
            LogLogPlot::new("", "time", format!("{} ({})", DOFS[j], unit[j]))
                .time_axis()
                .y_scale(Scale::Linear)
                .series("undamped", pts(&d.open[j]))
                .series("damped", pts(&d.closed[j])),
        ];
        for (k, other) in DOFS.iter().enumerate() {
            if k != j {
                panels.push(
                    LogLogPlot::new("", "time", format!("{other} ({})", unit[k]))
                        .time_axis()
                        .y_scale(Scale::Linear)
                        .series(
                            format!("damped, {other} (cross-coupling)"),
                            pts(&d.closed[k]),
                        ),
                );
            }
        }
        let mut batch = crate::plot::PlotBatch::default();
        batch.queue(
            crate::plot::Panels::new(format!("decay of an initial {} offset", name[j]), panels),
            out,
            &format!("damping_decay_{}", d.dof),
        )?;
        batch.draw()?;
    }
    for d in &r.steps {
        let j = DOFS.iter().position(|x| *x == d.dof).unwrap_or(0);
        let mut csv = String::from("t_s,L,P,Y\n");
        for (k, t) in d.t_s.iter().enumerate() {
            let _ = writeln!(
                csv,
                "{t:e},{:e},{:e},{:e}",
                d.response[0][k], d.response[1][k], d.response[2][k]
            );
        }
        out.write(&format!("damping_step_{}.csv", d.dof), csv)?;
        let pts = |v: &[f64]| -> Vec<(f64, f64)> {
            d.t_s.iter().copied().zip(v.iter().copied()).collect()
        };
        LogLogPlot::new(
            format!(
                "position control: {} set point stepped by {}",
                name[j],
                super::num(d.setpoint)
            ),
            "time",
            format!("{} ({})", DOFS[j], unit[j]),
        )
        .time_axis()
        .y_scale(Scale::Linear)
        .series(
            "set point",
            vec![
                (0.0, d.setpoint),
                (*d.t_s.last().unwrap_or(&0.0), d.setpoint),
            ],
        )
        .series("mirror", pts(&d.response[j]))
        .write_all(out, &format!("damping_step_{}", d.dof))?;
    }
    Ok(())
}
