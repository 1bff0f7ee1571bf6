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
//! (`stiffness_n_m_per_rad`, `frequency_hz` and `max_force_n`: column arrays),
//! `sensor` (`resonance_hz`, `quality_factor`, `sensitivity_v_per_m`
//! `[{gap_m, pump_hz, v_per_m}]`, `displacement_noise_m_per_rthz`).

use anyhow::{Context, Result};
use gwsus::model::esd::EsdFile;

/// Arguments of `gwsus esd`.
#[derive(clap::Args, Debug)]
#[command(mut_arg("file", |a| a.help("Actuator file (TOML), e.g. examples/electrostatic/aigo_actuator.toml.")), mut_arg("set", |a| a.help("Override a value of the file: `--set PATH=VALUE` (repeatable; see docs/model.md).")), mut_arg("json", |a| a.help("Print machine-readable JSON instead of a table.")))]
pub struct Args {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub model: crate::args::ModelFileArgs,
}

/// Run `gwsus esd`.
pub fn run(args: Args) -> Result<()> {
    let text = super::read_with_sets::<EsdFile>(&args.model.file, &args.model.set)?;
    let ctx = || format!("in {}", args.model.file.display());
    let f = EsdFile::parse(&text).with_context(ctx)?;
    // A `[capacitance.field]` file is read relative to this one.
    let field_text = match f.field_file() {
        Some(rel) => {
            let path = args
                .model
                .file
                .parent()
                .map(|p| p.join(rel))
                .unwrap_or_else(|| rel.to_path_buf());
            Some(std::fs::read_to_string(&path).with_context(|| {
                format!(
                    "in {}: capacitance.field.file = {:?}: reading {}",
                    args.model.file.display(),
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
            &args.model.file.display().to_string(),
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
    if args.model.json {
        let doc = crate::output::WithModel {
            model: (args.model).model_ref(gwsus::model::ModelKind::Esd, Some(&r.name)),
            doc: &r,
        };
        println!("{}", crate::output::json_pretty(&doc)?);
        return Ok(());
    }
    println!("{}", r.name);
    println!(
        "  gap {:.3} mm: C = {:.3} pF, dC/dx = {:.3e} F/m, d2C/dx2 = {:.3e} F/m^2",
        x * 1e3,
        c * 1e12,
        nz(dc),
        nz(ddc)
    );
    println!(
        "  force at {} V bias: {:.4e} N (per actuator, +x away from electrodes)",
        bias,
        nz(r.force_at_bias_n)
    );
    println!(
        "  voltage range {:.0}-{:.0} V: force {:.4e} to {:.4e} N, range {:.4e} N",
        vlo,
        vhi,
        nz(flo),
        nz(fhi),
        nz(range)
    );
    println!(
        "  small-signal {:.4e} N/V, electrostatic stiffness {:.4e} N/m",
        nz(r.force_per_volt_n_per_v),
        nz(k_es)
    );
    if let (Some(a), Some(d)) = (&r.actuation_matrix, &r.drive_matrix) {
        println!("  actuation matrix (rows F_x, tau_pitch, tau_yaw; columns quadrants):");
        for row in a {
            println!(
                "    {}",
                row.iter()
                    .map(|v| format!("{:10.4}", nz(*v)))
                    .collect::<String>()
            );
        }
        println!("  drive matrix (rows quadrants; columns F_x, tau_pitch, tau_yaw):");
        for row in d {
            println!(
                "    {}",
                row.iter()
                    .map(|v| format!("{:10.4}", nz(*v)))
                    .collect::<String>()
            );
        }
    }
    if let Some(p) = &r.pendulum {
        let shifted = match p.shifted_frequency_hz {
            Some(f) => format!("{f:.4} Hz"),
            None => "none (the electrostatic anti-spring exceeds the pendulum's stiffness)".into(),
        };
        println!(
            "  pendulum {:.4} Hz: all actuators {:.4e} N/m, shifted to {shifted}",
            p.frequency_hz,
            nz(p.electrostatic_stiffness_total_n_per_m)
        );
    }
    if let Some(d) = &r.damping {
        println!(
            "  resistive damping (eq. 6.1 redone): Q = {:.3e}, b = {:.4e} N s/m; parallel-plate form Q = {:.3e}{}",
            d.q,
            d.damping_coefficient_n_s_per_m,
            d.q_parallel_plate,
            d.q_eq61_as_printed
                .map(|q| format!(", eq. 6.1 as printed {q:.3e} (kg m, not dimensionless)"))
                .unwrap_or_default()
        );
    }
    if let Some(pc) = &r.pitch_coupling {
        println!(
            "  pitch coupling: kappa = {:.4} N m/rad; largest force within {:.3e} rad:",
            pc.stiffness_n_m_per_rad, pc.budget_rad
        );
        for (f, n) in pc.frequency_hz.iter().zip(&pc.max_force_n) {
            println!("    {f:>10.3} Hz  {n:.4e} N");
        }
    }
    if let Some(se) = &r.sensor {
        println!(
            "  sensor: resonance {:.1} Hz, Q {:.2}, {:.4e} V/m at the operating gap{}",
            se.resonance_hz,
            se.quality_factor,
            nz(se.sensitivity_at_operating_gap_v_per_m),
            se.displacement_noise_m_per_rthz
                .map(|n| format!(", displacement noise {n:.3e} m/sqrt(Hz)"))
                .unwrap_or_default()
        );
        for p in &se.sensitivity_v_per_m {
            println!(
                "    gap {:.3} mm, pump {:.1} Hz: {:.4e} V/m",
                p.gap_m * 1e3,
                p.pump_hz,
                nz(p.v_per_m)
            );
        }
    }
    Ok(())
}

/// Zero printed as 0, never -0.
fn nz(v: f64) -> f64 {
    v + 0.0
}
