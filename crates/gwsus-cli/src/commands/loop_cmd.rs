//! `gwsus loop FILE [--json] [--plot DIR] [--freq SPEC]`: margins,
//! stability, noise and RMS of a loop described in TOML, and its
//! closed-loop transfers at any frequencies (see docs/control.md).

use super::control_plot;
use anyhow::{bail, Context, Result};
use gwsus::control::margins::Stability;
use gwsus::control::{foton, ControlError, TWO_PI};
use gwsus::model::loopfile::{ClosedLoopPoint, Integration, LoopSpec, Plant};
use std::path::PathBuf;

/// Arguments of `gwsus loop`.
#[derive(clap::Args, Debug)]
#[command(mut_arg("file", |a| a.help("Loop file (TOML).")), mut_arg("set", |a| a.help("Override a value of the loop file: `--set plant.dc_gain=0.01` (repeatable; docs/conventions.md).")), mut_arg("json", |a| a.help("Print machine-readable JSON instead of tables.")))]
pub struct Args {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub model: crate::args::ModelFileArgs,
    /// Write Bode, Nyquist and noise/RMS plots (SVG and PNG) into this
    /// folder (`--plot DIR` is the older spelling).
    #[arg(long = "out", visible_alias = "plot", value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Evaluate the closed-loop transfers (sensitivity S = 1/(1+L),
    /// complementary T = L/(1+L), closed-loop plant P/(1+L) and controller
    /// H/(1+L)) at these frequencies, from the loop's own plant and
    /// controller: a value, a list, `FLO:FHI` or `FLO:NPOINTS:FHI`
    /// (docs/conventions.md). Printed as a table, or the JSON key
    /// `closed_loop`; with `--plot`, `closed_loop.csv` holds these rows.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    pub freq: Option<String>,
}

/// The unit suffix of a closed-loop transfer's `re`, `im` and `abs` keys:
/// the plant carries the actuator command `u` to the sensed output `y`
/// (in the loop's own units, e.g. N and m), so `P` and `P/(1+L)` are in
/// `y/u`, `H` and `H/(1+L)` in `u/y`, and `L`, `S`, `T` are dimensionless
/// (no suffix).
fn unit_suffix(stem: &str) -> &'static str {
    match stem {
        "plant" | "closed_loop_plant" => "_y_per_u",
        "controller" | "closed_loop_controller" => "_u_per_y",
        _ => "",
    }
}

/// The column names of transfer `stem`: `STEM_re`, `STEM_im`, `STEM_abs`
/// (each with [`unit_suffix`]) and `STEM_phase_deg`.
fn column_names(stem: &str) -> [String; 4] {
    let u = unit_suffix(stem);
    [
        format!("{stem}_re{u}"),
        format!("{stem}_im{u}"),
        format!("{stem}_abs{u}"),
        format!("{stem}_phase_deg"),
    ]
}

/// The JSON columns (and CSV columns) of closed-loop transfers:
/// `frequency_hz` then, for each transfer of [`ClosedLoopPoint::named`],
/// the four [`column_names`], each an array with one entry per frequency
/// (the library has checked them finite).
fn closed_loop_columns(points: &[ClosedLoopPoint]) -> ClosedLoopColumns {
    let mut m = serde_json::Map::new();
    let mut push = |k: String, x: f64| {
        if let serde_json::Value::Array(a) = m
            .entry(k)
            .or_insert_with(|| serde_json::Value::Array(Vec::new()))
        {
            a.push(x.into());
        }
    };
    for p in points {
        push("frequency_hz".into(), p.frequency_hz);
        for (k, v) in p.named() {
            let [re, im, abs, phase] = column_names(k);
            push(re, v.re);
            push(im, v.im);
            push(abs, v.norm());
            push(phase, v.arg().to_degrees());
        }
    }
    ClosedLoopColumns(m)
}

/// `loop --json --freq`'s `closed_loop`: the columns of
/// [`closed_loop_columns`].
#[derive(serde::Serialize)]
#[serde(transparent)]
pub struct ClosedLoopColumns(serde_json::Map<String, serde_json::Value>);

impl schemars::JsonSchema for ClosedLoopColumns {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "ClosedLoopColumns".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        // the names from the same list the rows are built from
        let zero = gwsus::control::C64::new(1.0, 0.0);
        let p = ClosedLoopPoint::new(1.0, zero, zero);
        let mut props = serde_json::Map::new();
        let num = || serde_json::json!({ "type": "array", "items": { "type": "number" } });
        props.insert("frequency_hz".into(), num());
        for (k, _) in p.named() {
            for c in column_names(k) {
                props.insert(c, num());
            }
        }
        let required: Vec<String> = props.keys().cloned().collect();
        schemars::json_schema!({
            "type": "object",
            "properties": props,
            "required": required,
            "additionalProperties": false,
        })
    }
}

/// The document `loop --json` prints (keys in alphabetical order, as the
/// map it replaced kept them).
#[derive(serde::Serialize, schemars::JsonSchema)]
pub struct LoopOut<'a> {
    /// With `--freq` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    closed_loop: Option<ClosedLoopColumns>,
    closed_loop_poles_hz: Vec<[f64; 2]>,
    controller_foton_n: String,
    crossings: &'a Vec<gwsus::control::margins::PhaseCrossing>,
    crossings_certified: bool,
    gain_margins: &'a Vec<gwsus::control::margins::GainMargin>,
    method: &'a str,
    name: &'a str,
    noise: &'a Vec<gwsus::model::loopfile::NoiseResult>,
    nyquist: &'a Option<gwsus::control::margins::Nyquist>,
    stability: &'a Stability,
    stable: bool,
    /// Only a loop with a `violin_notches` filter has the key.
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    violin_notches: &'a Vec<gwsus::control::notches::GroupNotch>,
}

/// The closed-loop CSV: the same columns as [`closed_loop_columns`].
fn closed_loop_csv(points: &[ClosedLoopPoint]) -> String {
    use std::fmt::Write;
    let mut s = String::from("frequency_hz");
    if let Some(p) = points.first() {
        for (k, _) in p.named() {
            let _ = write!(s, ",{}", column_names(k).join(","));
        }
    }
    s.push('\n');
    for p in points {
        let _ = write!(s, "{:e}", p.frequency_hz);
        for (_, v) in p.named() {
            let _ = write!(
                s,
                ",{:e},{:e},{:e},{:e}",
                v.re,
                v.im,
                v.norm(),
                v.arg().to_degrees()
            );
        }
        s.push('\n');
    }
    s
}

/// Run `gwsus loop`.
pub fn run(args: Args) -> Result<()> {
    // a bad --freq fails before the loop is analysed
    let freq = match &args.freq {
        Some(t) => Some(gwsus::freq::parse_freq_spec(t).context("--freq")?),
        None => None,
    };
    let text = super::read_with_sets::<LoopSpec>(&args.model.file, &args.model.set)?;
    let spec = LoopSpec::from_toml(&text)
        .with_context(|| format!("loop file {}", args.model.file.display()))?;
    let dir = args
        .model
        .file
        .parent()
        .map(PathBuf::from)
        .unwrap_or_default();
    let read = |rel: &str| -> Result<String, ControlError> {
        let p = dir.join(rel);
        std::fs::read_to_string(&p).map_err(|e| ControlError::Data {
            what: format!("cannot read {}: {e}", p.display()),
        })
    };
    let r = spec
        .run(&read)
        .with_context(|| format!("loop file {}", args.model.file.display()))?;
    let a = &r.analysis;
    if let Stability::Undetermined { reason } = &a.stability {
        bail!(
            "loop file {}: stability undetermined: {reason}",
            args.model.file.display()
        );
    }
    let stable = a.stability.is_stable().unwrap_or(false);
    let at = match &freq {
        Some(f) => Some(
            spec.closed_loop_at(&read, f)
                .with_context(|| format!("loop file {}: --freq", args.model.file.display()))?,
        ),
        None => None,
    };
    // The JSON document is built for the table too: both are finite-checked
    // through it before anything is printed (issue 15 item 4).
    {
        let cl_hz: Vec<[f64; 2]> = a
            .closed_loop_poles
            .iter()
            .map(|p| [p.re / TWO_PI, p.im / TWO_PI])
            .collect();
        let out = LoopOut {
            closed_loop: at.as_deref().map(closed_loop_columns),
            closed_loop_poles_hz: cl_hz,
            controller_foton_n: foton::format(&r.controller_zpk, foton::Plane::N),
            crossings: &a.crossings,
            crossings_certified: a.crossings_certified,
            gain_margins: &a.gain_margins,
            method: &a.method,
            name: &spec.name,
            noise: &r.noises,
            nyquist: &a.nyquist,
            stability: &a.stability,
            stable,
            violin_notches: &r.violin_notches,
        };
        crate::output::check_finite(&out)?;
        if args.model.json {
            let doc = crate::output::WithModel {
                model: (args.model).model_ref(gwsus::model::ModelKind::Loop, Some(&spec.name)),
                doc: &out,
            };
            println!("{}", crate::output::json_pretty_sorted(&doc)?);
        }
    }
    if !args.model.json {
        println!("loop: {}", spec.name);
        if let Some(d) = &spec.description {
            println!("      {d}");
        }
        let kind = match spec.plant(&read)? {
            Plant::Rational(z) => {
                format!("rational, {} zeros, {} poles", z.zeros.len(), z.poles.len())
            }
            Plant::Sampled(s) => format!("sampled, {} points", s.freq_hz.len()),
        };
        println!(
            "plant: {kind}; controller: {} zeros, {} poles",
            r.controller_zpk.zeros.len(),
            r.controller_zpk.poles.len()
        );
        for v in &r.violin_notches {
            let notch = match (v.notch_q, v.depth_db) {
                (Some(q), Some(d)) => format!("notch Q {q:.4}, depth {d:.2} dB"),
                _ => "no notch needed".to_string(),
            };
            println!(
                "violin notch: {} at {:.6} Hz ({} modes, spread {:.4e} Hz): peak |L| {:.2} dB, {notch}; notched peak {:.2} dB",
                v.label, v.centre_hz, v.mode_count, v.spread_hz, v.peak_db, v.notched_peak_db
            );
        }
        println!(
            "stability: {} ({})",
            match &a.stability {
                Stability::Stable => "stable".to_string(),
                Stability::Unstable {
                    closed_loop_rhp_poles,
                } => format!("UNSTABLE, {closed_loop_rhp_poles} closed-loop RHP poles"),
                Stability::Marginal =>
                    "MARGINAL (closed-loop pole on the imaginary axis)".to_string(),
                Stability::Undetermined { reason } => format!("undetermined: {reason}"),
            },
            a.method
        );
        if a.crossings.is_empty() {
            println!("unity-gain crossings: none (|L| never crosses 1)");
        } else {
            println!("{:>16} {:>18}", "ugf_hz", "phase_margin_deg");
            for c in &a.crossings {
                println!("{:>16.6e} {:>18.3}", c.ugf_hz, c.phase_margin_deg);
            }
        }
        if a.gain_margins.is_empty() {
            println!("phase crossings: none");
        } else {
            println!("{:>16} {:>18}", "frequency_hz", "gain_margin_db");
            for g in &a.gain_margins {
                println!("{:>16.6e} {:>18.3}", g.freq_hz, g.gain_margin_db);
            }
        }
        if !a.crossings_certified {
            if a.method == "nyquist" {
                println!("crossings: interpolated between samples (sampled loop), not certified");
            } else {
                println!(
                    "crossings: not all certified (a tangency, or |L| = 1 or phase -180 deg within rounding over a stretch)"
                );
            }
        }
        for n in &r.noises {
            let e = |v: f64, err: Option<f64>| match err {
                Some(e) => format!("{v:.3e} (integration error < {e:.1e})"),
                None => format!("{v:.3e}"),
            };
            let how = match n.integration {
                Integration::Adaptive => "adaptive on the loop model",
                Integration::Grid => "grid-limited: the plant is sampled",
            };
            // an unstable loop has no closed-loop steady state to take an
            // RMS of (the JSON keeps the numbers, with `stable` beside them)
            let closed = |v: f64, err: Option<f64>| {
                if stable {
                    e(v, err)
                } else {
                    "none (closed loop unstable)".to_string()
                }
            };
            println!(
                "noise {} ({how}, {:.4e} to {:.4e} Hz; in the noise's unit through its path): rms open {}, closed {}; velocity rms (unit/s) open {}, closed {}",
                n.name,
                n.band_hz[0],
                n.band_hz[1],
                e(n.rms_open, n.rms_error_open),
                closed(n.rms_closed, n.rms_error_closed),
                e(n.rms_velocity_open, n.rms_velocity_error_open),
                closed(n.rms_velocity_closed, n.rms_velocity_error_closed),
            );
        }
    }
    if let (Some(p), false) = (&at, args.model.json) {
        println!("closed-loop transfers (S = 1/(1+L), T = L/(1+L), L = P H):");
        if spec.plant.csv.is_some() {
            println!("  the CSV plant is interpolated between its samples (ln |P| and phase linear in ln f)");
        }
        println!(
            "{:>14} {:>12} {:>10} {:>12} {:>10} {:>12} {:>12}",
            "frequency_hz", "|S|", "arg S deg", "|T|", "arg T deg", "|P/(1+L)|", "|H/(1+L)|"
        );
        for q in p {
            println!(
                "{:>14.6e} {:>12.4e} {:>10.2} {:>12.4e} {:>10.2} {:>12.4e} {:>12.4e}",
                q.frequency_hz,
                q.sensitivity.norm(),
                q.sensitivity.arg().to_degrees(),
                q.complementary.norm(),
                q.complementary.arg().to_degrees(),
                q.closed_plant.norm(),
                q.closed_controller.norm()
            );
        }
    }
    if let Some(d) = &args.plot {
        let mut out = crate::output::OutDir::create(d, "loop")?;
        // the unity-gain frequencies and their phase margins, as the
        // analysis printed them
        let ugf: Vec<control_plot::Marker> = a
            .crossings
            .iter()
            .map(|c| control_plot::Marker {
                frequency_hz: c.ugf_hz,
                label: format!(
                    "UGF {} Hz, phase margin {:.1} deg",
                    crate::commands::num(c.ugf_hz),
                    c.phase_margin_deg
                ),
            })
            .collect();
        control_plot::bode(
            &mut out,
            "bode",
            &format!("{}: open loop", spec.name),
            &r.freq_hz,
            &[
                ("open loop L", &r.open_loop),
                ("plant", &r.plant),
                ("controller", &r.controller),
            ],
            &ugf,
        )?;
        control_plot::nyquist(&mut out, "nyquist", &spec.name, &r.open_loop)?;
        let s: Vec<_> = r.open_loop.iter().map(|l| 1.0 / (1.0 + l)).collect();
        let t: Vec<_> = r.open_loop.iter().map(|l| l / (1.0 + l)).collect();
        control_plot::bode(
            &mut out,
            "closed_loop",
            &format!("{}: closed loop", spec.name),
            &r.freq_hz,
            &[("sensitivity 1/(1+L)", &s), ("closed loop L/(1+L)", &t)],
            &ugf,
        )?;
        let grid = r.closed_loop();
        let ps: Vec<_> = grid.iter().map(|p| p.closed_plant).collect();
        control_plot::bode(
            &mut out,
            "closed_loop_plant",
            &format!("{}: plant, open and closed loop", spec.name),
            &r.freq_hz,
            &[("plant P", &r.plant), ("closed-loop plant P/(1+L)", &ps)],
            &[],
        )?;
        // the --freq rows when given, else the analysis grid of the plots
        out.write(
            "closed_loop.csv",
            closed_loop_csv(at.as_deref().unwrap_or(&grid)),
        )?;
        for n in &r.noises {
            control_plot::spectra(
                &mut out,
                &format!("noise_{}", n.name),
                &format!("{}: {} and cumulative RMS (eq. 5.4)", spec.name, n.name),
                "ASD (unit/sqrt(Hz)), RMS (unit)",
                &r.freq_hz,
                &[
                    ("open loop".into(), n.open_asd.clone()),
                    ("closed loop".into(), n.closed_asd.clone()),
                    ("RMS open".into(), n.open_rms.clone()),
                    ("RMS closed".into(), n.closed_rms.clone()),
                ],
            )?;
        }
        out.commit()?;
        if !args.model.json {
            println!("plots written to {}", d.display());
        }
    }
    Ok(())
}
