//! `gwsus esd FILE [--json]`: the electrostatic actuator and capacitive
//! sensor of thesis ch. 6 from a capacitance model and voltages.
//!
//! JSON schema (stable): `name`, `gap_m`, `capacitance_f`, `dcdx_f_per_m`,
//! `d2cdx2_f_per_m2`, `force_at_bias_n`, `voltage_range_v` `[lo, hi]`,
//! `force_range_n` `[F(lo), F(hi), range]`, `force_per_volt_n_per_v`,
//! `stiffness_n_per_m`, `actuation_matrix` (3 x 4: x, pitch, yaw rows),
//! `drive_matrix` (4 x 3), and when given `pendulum` (`frequency_hz`,
//! `shifted_frequency_hz`), `damping` (`q`, `q_parallel_plate`,
//! `q_eq61_as_printed`, `damping_coefficient_n_s_per_m`), `pitch_coupling`
//! (`stiffness_n_m_per_rad`, `max_force_n` `[{frequency_hz, force_n}]`),
//! `sensor` (`resonance_hz`, `quality_factor`, `sensitivity_v_per_m`
//! `[{gap_m, pump_hz, v_per_m}]`, `displacement_noise_m_per_rthz`).

use crate::output::Doc;
use anyhow::{bail, Context, Result};
use gwsus::electrostatic::actuator::{
    self, BiasDrive, CapacitanceModel, PitchCoupling, Quadrants, ResistiveDamping,
};
use gwsus::electrostatic::sensor::{displacement_noise, LrcSensor};
use gwsus::units::{
    Angle, Area, Capacitance, Dim, Dimension, Frequency, Inductance, Inertia, Length, Mass,
    Quantity, Resistance, Voltage,
};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Arguments of `gwsus esd`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Actuator file (TOML), e.g. examples/electrostatic/aigo_actuator.toml.
    pub file: PathBuf,
    /// Print machine-readable JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Override a value of the file: `--set PATH=VALUE` (repeatable; see
    /// docs/model.md).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
}

/// Marker for F/m.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct CapPerLengthDim;
impl Dimension for CapPerLengthDim {
    const DIM: Dim = Dim {
        m: -3,
        kg: -1,
        s: 4,
        k: 0,
        a: 2,
        rad: 0,
    };
}
type CapPerLength = Quantity<CapPerLengthDim>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum CapacitanceSpec {
    ParallelPlate {
        area: Area,
        #[serde(default)]
        offset: Option<Length>,
        #[serde(default)]
        stray: Option<Capacitance>,
    },
    Table {
        gap: Vec<Length>,
        capacitance: Vec<Capacitance>,
    },
    Gradient {
        x0: Length,
        c0: Capacitance,
        dcdx: CapPerLength,
    },
    /// A field-problem file (relative to this file) and the gaps to solve.
    Field { file: PathBuf, gaps: Vec<Length> },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DriveSpec {
    bias: Voltage,
    signal: Voltage,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct QuadrantSpec {
    radius: Option<Length>,
    #[serde(default, deserialize_with = "gwsus::units::exact::option_vec")]
    positions: Option<Vec<[Length; 2]>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PendulumSpec {
    mass: Mass,
    frequency: Frequency,
    actuator_mass: Option<Mass>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DampingSpec {
    resistance: Resistance,
    #[serde(default = "four")]
    actuators: f64,
}

fn four() -> f64 {
    4.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PitchSpec {
    inertia: Inertia,
    frequency: Frequency,
    arm: Length,
    budget: Angle,
    frequencies: Vec<Frequency>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SensorSpec {
    inductance: Inductance,
    series_resistance: Resistance,
    load_resistance: Option<Resistance>,
    #[serde(default)]
    stray_capacitance: Option<Capacitance>,
    pump_amplitude: Voltage,
    #[serde(default = "mixer")]
    mixer_scale: f64,
    #[serde(default = "unity")]
    gain: f64,
    /// Output voltage noise, V/sqrt(Hz) (plain number).
    voltage_noise: Option<f64>,
    /// Gaps at which to report the sensitivity; the pump is tuned to
    /// resonance at `[operating] gap` unless `pump_frequencies` is given.
    gaps: Vec<Length>,
    pump_frequencies: Option<Vec<Frequency>>,
}

fn mixer() -> f64 {
    0.1
}
fn unity() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Operating {
    gap: Length,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct EsdFile {
    name: Option<String>,
    capacitance: CapacitanceSpec,
    operating: Operating,
    drive: DriveSpec,
    quadrants: Option<QuadrantSpec>,
    pendulum: Option<PendulumSpec>,
    damping: Option<DampingSpec>,
    pitch_coupling: Option<PitchSpec>,
    sensor: Option<SensorSpec>,
}

#[derive(Serialize)]
struct FreqForce {
    frequency_hz: f64,
    force_n: f64,
}

#[derive(Serialize)]
struct Sens {
    gap_m: f64,
    pump_hz: f64,
    v_per_m: f64,
}

#[derive(Serialize, Default)]
struct Report {
    name: String,
    gap_m: f64,
    capacitance_f: f64,
    dcdx_f_per_m: f64,
    d2cdx2_f_per_m2: f64,
    force_at_bias_n: f64,
    voltage_range_v: [f64; 2],
    force_range_n: [f64; 3],
    force_per_volt_n_per_v: f64,
    stiffness_n_per_m: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    actuation_matrix: Option<[[f64; 4]; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    drive_matrix: Option<[[f64; 3]; 4]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pendulum: Option<serde_json::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    damping: Option<serde_json::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pitch_coupling: Option<serde_json::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sensor: Option<serde_json::Value>,
}

/// Run `gwsus esd`.
pub fn run(args: Args) -> Result<()> {
    let text = super::read_with_sets::<EsdFile>(&args.file, &args.set)?;
    let f: EsdFile =
        toml::from_str(&text).with_context(|| format!("in {}", args.file.display()))?;
    let ctx = || format!("in {}", args.file.display());
    let model = match &f.capacitance {
        CapacitanceSpec::ParallelPlate {
            area,
            offset,
            stray,
        } => CapacitanceModel::ParallelPlate {
            area: area.si,
            offset: offset.map_or(0.0, |o| o.si),
            stray: stray.map_or(0.0, |s| s.si),
        },
        CapacitanceSpec::Table { gap, capacitance } => CapacitanceModel::Table {
            gap: gap.iter().map(|g| g.si).collect(),
            capacitance: capacitance.iter().map(|c| c.si).collect(),
        },
        CapacitanceSpec::Gradient { x0, c0, dcdx } => CapacitanceModel::Gradient {
            x0: x0.si,
            c0: c0.si,
            dcdx: dcdx.si,
        },
        CapacitanceSpec::Field { file, gaps } => {
            let path = args
                .file
                .parent()
                .map(|p| p.join(file))
                .unwrap_or_else(|| file.clone());
            let ff = super::field::read(&path, &[])?;
            let mesh = ff.mesh.unwrap_or_else(super::field::default_mesh);
            let p = ff.problem();
            let ds: Vec<f64> = gaps.iter().map(|g| g.si).collect();
            let bar = super::field::SlowBar::new("field", ds.len());
            // Independent solves in parallel; each is sequential, so the
            // table does not depend on the thread count.
            let cs: Vec<f64> =
                gwsus::electrostatic::geometry::distance_sweep(&p, &mesh, &ds, |_, _| bar.inc())
                    .with_context(|| format!("in {}", path.display()))?
                    .iter()
                    .map(|r| r.capacitance)
                    .collect();
            bar.finish();
            CapacitanceModel::Table {
                gap: gaps.iter().map(|g| g.si).collect(),
                capacitance: cs,
            }
        }
    };
    model.validate().with_context(ctx)?;
    let x = f.operating.gap.si;
    if x.is_nan() || x <= 0.0 {
        bail!(
            "in {}: operating.gap = {x} m: must be > 0",
            args.file.display()
        );
    }
    let (c, dc, ddc) = model.eval(x);
    let drive = BiasDrive {
        bias: f.drive.bias.si,
        signal: f.drive.signal.si,
    };
    let (flo, fhi, range) = drive.force_range(dc);
    let (vlo, vhi) = drive.voltage_range();
    let k_es = actuator::electrostatic_stiffness(ddc, drive.bias);
    let mut r = Report {
        name: f
            .name
            .clone()
            .unwrap_or_else(|| args.file.display().to_string()),
        gap_m: x,
        capacitance_f: c,
        dcdx_f_per_m: dc,
        d2cdx2_f_per_m2: ddc,
        force_at_bias_n: actuator::force(dc, drive.bias),
        voltage_range_v: [vlo, vhi],
        force_range_n: [flo, fhi, range],
        force_per_volt_n_per_v: drive.force_per_volt(dc),
        stiffness_n_per_m: k_es,
        ..Default::default()
    };
    if let Some(q) = &f.quadrants {
        let quads = match (&q.radius, &q.positions) {
            (Some(rad), None) => Quadrants::diagonal(rad.si),
            (None, Some(p)) if p.len() == 4 => Quadrants {
                positions: std::array::from_fn(|k| [p[k][0].si, p[k][1].si]),
            },
            _ => bail!(
                "in {}: [quadrants] needs either radius or four positions [[y, z], ...]",
                args.file.display()
            ),
        };
        r.actuation_matrix = Some(quads.actuation_matrix());
        r.drive_matrix = Some(quads.drive_matrix().with_context(ctx)?);
    }
    let n_act = f.damping.as_ref().map_or(4.0, |d| d.actuators);
    if let Some(p) = &f.pendulum {
        let shifted = actuator::shifted_frequency(p.frequency.si, p.mass.si, n_act * k_es);
        r.pendulum = Some(
            Doc::new()
                .field("frequency_hz", &p.frequency.si)?
                .field("electrostatic_stiffness_total_n_per_m", &(n_act * k_es))?
                .field("shifted_frequency_hz", &shifted)?
                .value(),
        );
        if let Some(d) = &f.damping {
            let m_act = p.actuator_mass.map_or(f64::INFINITY, |m| m.si);
            let omega = 2.0 * std::f64::consts::PI * p.frequency.si;
            let rd = ResistiveDamping {
                mass: p.mass.si,
                actuator_mass: m_act,
                omega,
                resistance: d.resistance.si,
                bias: drive.bias,
                capacitance: c,
                dcdx: dc,
                actuators: d.actuators,
            };
            let q_pp = ResistiveDamping::q_parallel_plate(
                p.mass.si,
                m_act,
                omega,
                x,
                c,
                d.resistance.si,
                drive.bias,
                d.actuators,
            );
            let q_61 = m_act.is_finite().then(|| {
                ResistiveDamping::q_eq61_as_printed(
                    p.mass.si,
                    m_act,
                    omega,
                    x,
                    c,
                    d.resistance.si,
                    drive.bias,
                )
            });
            r.damping = Some(
                Doc::new()
                    .field("q", &rd.q())?
                    .field("damping_coefficient_n_s_per_m", &rd.damping_coefficient())?
                    .field("q_parallel_plate", &q_pp)?
                    .field("q_eq61_as_printed", &q_61)?
                    .field("note", "q uses the real dC/dx; q_parallel_plate assumes dC/dx = -C/d; q_eq61_as_printed is not dimensionless (kg m)")?
                    .value(),
            );
        }
    } else if f.damping.is_some() {
        bail!(
            "in {}: [damping] needs [pendulum] (mass, frequency)",
            args.file.display()
        );
    }
    if let Some(pc) = &f.pitch_coupling {
        let p = PitchCoupling {
            inertia: pc.inertia.si,
            f0: pc.frequency.si,
            arm: pc.arm.si,
        };
        let forces: Vec<FreqForce> = pc
            .frequencies
            .iter()
            .map(|fr| FreqForce {
                frequency_hz: fr.si,
                force_n: p.max_force(pc.budget.si, fr.si),
            })
            .collect();
        r.pitch_coupling = Some(
            Doc::new()
                .field("stiffness_n_m_per_rad", &p.stiffness())?
                .field("budget_rad", &pc.budget.si)?
                .field("max_force_n", &forces)?
                .value(),
        );
    }
    if let Some(s) = &f.sensor {
        let sensor = LrcSensor {
            inductance: s.inductance.si,
            series_resistance: s.series_resistance.si,
            load_resistance: s.load_resistance.map_or(f64::INFINITY, |v| v.si),
            stray_capacitance: s.stray_capacitance.map_or(0.0, |v| v.si),
            pump_amplitude: s.pump_amplitude.si,
            mixer_scale: s.mixer_scale,
            gain: s.gain,
        };
        sensor.validate().with_context(ctx)?;
        let f_res = sensor.resonance(c);
        let pumps: Vec<f64> = s
            .pump_frequencies
            .as_ref()
            .map_or(vec![f_res], |v| v.iter().map(|q| q.si).collect());
        let mut sens = vec![];
        for &fp in &pumps {
            for g in &s.gaps {
                sens.push(Sens {
                    gap_m: g.si,
                    pump_hz: fp,
                    v_per_m: sensor.sensitivity(&model, g.si, fp),
                });
            }
        }
        let at_op = sensor.sensitivity(&model, x, f_res);
        r.sensor = Some(
            Doc::new()
                .field("resonance_hz", &f_res)?
                .field("quality_factor", &sensor.quality_factor(c))?
                .field("sensitivity_at_operating_gap_v_per_m", &at_op)?
                .field("sensitivity_v_per_m", &sens)?
                .field(
                    "displacement_noise_m_per_rthz",
                    &s.voltage_noise.map(|v| displacement_noise(v, at_op)),
                )?
                .value(),
        );
    }
    // no exit 0 with a NaN or an infinity, tables included (docs/reliability.md)
    crate::output::check_finite(&r)?;
    if args.json {
        println!("{}", crate::output::json_pretty(&r)?);
        return Ok(());
    }
    println!("{}", r.name);
    println!(
        "  gap {:.3} mm: C = {:.3} pF, dC/dx = {:.3e} F/m, d2C/dx2 = {:.3e} F/m^2",
        x * 1e3,
        c * 1e12,
        dc,
        ddc
    );
    println!(
        "  force at {} V bias: {:.4e} N (per actuator, +x away from electrodes)",
        drive.bias, r.force_at_bias_n
    );
    println!(
        "  voltage range {:.0}-{:.0} V: force {:.4e} to {:.4e} N, range {:.4e} N",
        vlo, vhi, flo, fhi, range
    );
    println!(
        "  small-signal {:.4e} N/V, electrostatic stiffness {:.4e} N/m",
        r.force_per_volt_n_per_v, k_es
    );
    if let (Some(a), Some(d)) = (&r.actuation_matrix, &r.drive_matrix) {
        println!("  actuation matrix (rows F_x, tau_pitch, tau_yaw; columns quadrants):");
        for row in a {
            println!(
                "    {}",
                row.iter().map(|v| format!("{v:10.4}")).collect::<String>()
            );
        }
        println!("  drive matrix (rows quadrants; columns F_x, tau_pitch, tau_yaw):");
        for row in d {
            println!(
                "    {}",
                row.iter().map(|v| format!("{v:10.4}")).collect::<String>()
            );
        }
    }
    for (k, v) in [
        ("pendulum", &r.pendulum),
        ("damping", &r.damping),
        ("pitch coupling", &r.pitch_coupling),
        ("sensor", &r.sensor),
    ] {
        if let Some(v) = v {
            println!("  {k}: {}", crate::output::json_compact(v)?);
        }
    }
    Ok(())
}
