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

use anyhow::{Context, Result};
use gwsus::model::esd::EsdFile;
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

/// Run `gwsus esd`.
pub fn run(args: Args) -> Result<()> {
    let text = super::read_with_sets::<EsdFile>(&args.file, &args.set)?;
    let ctx = || format!("in {}", args.file.display());
    let f = EsdFile::parse(&text).with_context(ctx)?;
    // A `[capacitance.field]` file is read relative to this one.
    let field_text = match f.field_file() {
        Some(rel) => {
            let path = args
                .file
                .parent()
                .map(|p| p.join(rel))
                .unwrap_or_else(|| rel.to_path_buf());
            Some(std::fs::read_to_string(&path).with_context(|| {
                format!(
                    "in {}: capacitance.field.file = {:?}: reading {}",
                    args.file.display(),
                    rel,
                    path.display()
                )
            })?)
        }
        None => None,
    };
    let bar = super::field::SlowBar::new("field", f.solve_count());
    let r = f
        .evaluate(
            &args.file.display().to_string(),
            field_text.as_deref(),
            &|n| bar.add(n),
        )
        .with_context(ctx)?;
    bar.finish();
    let x = r.gap_m;
    let (c, dc, ddc) = (r.capacitance_f, r.dcdx_f_per_m, r.d2cdx2_f_per_m2);
    let [vlo, vhi] = r.voltage_range_v;
    let [flo, fhi, range] = r.force_range_n;
    let k_es = r.stiffness_n_per_m;
    let bias = f.drive.bias.si;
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
        bias, r.force_at_bias_n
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
        ("pendulum", r.pendulum.as_ref().map(serde_json::to_value)),
        ("damping", r.damping.as_ref().map(serde_json::to_value)),
        (
            "pitch coupling",
            r.pitch_coupling.as_ref().map(serde_json::to_value),
        ),
        ("sensor", r.sensor.as_ref().map(serde_json::to_value)),
    ] {
        if let Some(v) = v {
            println!("  {k}: {}", crate::output::json_compact(&v?)?);
        }
    }
    Ok(())
}
