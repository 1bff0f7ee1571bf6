//! `gwsus cryo`: thesis eq. 2.11 solved for the radius of round fibres that
//! hold a mirror at a temperature, conducting the absorbed laser power to a
//! cold bath (plus radiation from the mirror surface).
//!
//! JSON schema: `{fibre_radius_m, element_area_m2, material,
//! material_temperature_k, conductivity_w_per_m_k, conduction_w_per_k,
//! radiation_w_per_k, inputs: {absorbed_power_w, mirror_temperature_k,
//! bath_temperature_k, length_m, mirror_radius_m, mirror_thickness_m,
//! n_elements, conductivity_w_per_m_k}}`.

use super::num;
use anyhow::{Context, Result};
use gwsus::material::MaterialDb;
use gwsus::noise::cryo::CryoInputs;
use serde::{Deserialize, Serialize};

/// Arguments of `gwsus cryo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Element material (its conductivity is taken from the database).
    #[arg(long)]
    pub material: String,
    /// Laser power absorbed by the mirror (e.g. "0.5 W").
    #[arg(long, value_parser = crate::args::power, value_name = "P")]
    pub absorbed_power: f64,
    /// Mirror temperature to hold (e.g. "20 K").
    #[arg(long, value_parser = crate::args::temperature, value_name = "Tm")]
    pub mirror_temperature: f64,
    /// Bath (cryostat) temperature (e.g. "4 K").
    #[arg(long, value_parser = crate::args::temperature, value_name = "T0")]
    pub bath_temperature: f64,
    /// Element length (e.g. "250 mm").
    #[arg(long, value_parser = crate::args::length, value_name = "L")]
    pub length: f64,
    /// Mirror radius (e.g. "140 mm").
    #[arg(long, value_parser = crate::args::length, value_name = "R")]
    pub mirror_radius: f64,
    /// Mirror thickness (e.g. "120 mm").
    #[arg(long, value_parser = crate::args::length, value_name = "H")]
    pub mirror_thickness: f64,
    /// Number of elements sharing the heat.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..), value_name = "N")]
    pub elements: u32,
    /// Temperature of the database entry whose conductivity is used
    /// (default: the mirror temperature; the thesis uses 20 K values).
    #[arg(long, value_parser = crate::args::temperature)]
    pub conductivity_temperature: Option<f64>,
    /// Print machine-readable JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The JSON output of `gwsus cryo`.
#[derive(Serialize, Deserialize, Debug, PartialEq, schemars::JsonSchema)]
pub struct CryoOutput {
    /// Radius of each round fibre, m.
    pub fibre_radius_m: f64,
    /// Cross-sectional area of each element, m^2 (for any shape).
    pub element_area_m2: f64,
    /// Material name.
    pub material: String,
    /// Temperature of the material entry used, K.
    pub material_temperature_k: f64,
    /// Conductivity used, W/(m K).
    pub conductivity_w_per_m_k: f64,
    /// Conductance of all elements, W/K.
    pub conduction_w_per_k: f64,
    /// Radiative conductance of the mirror, W/K.
    pub radiation_w_per_k: f64,
    /// The inputs.
    pub inputs: CryoInputs,
}

/// Run `gwsus cryo`.
pub fn run(args: Args) -> Result<()> {
    // The documented error first (docs/cryo.md): heat flows out only if the
    // mirror is warmer than the bath; checked before the material lookup,
    // which would otherwise report a missing table at T_m.
    if args.mirror_temperature <= args.bath_temperature {
        anyhow::bail!(
            "--mirror-temperature {} K: must be above --bath-temperature {} K for heat to flow out",
            args.mirror_temperature,
            args.bath_temperature
        );
    }
    let db = MaterialDb::embedded();
    let tk = args
        .conductivity_temperature
        .unwrap_or(args.mirror_temperature);
    let m = db
        .get_at(&args.material, tk)
        .context("--material (use --conductivity-temperature to pick a tabulated temperature)")?;
    let inputs = CryoInputs {
        absorbed_power_w: args.absorbed_power,
        mirror_temperature_k: args.mirror_temperature,
        bath_temperature_k: args.bath_temperature,
        length_m: args.length,
        mirror_radius_m: args.mirror_radius,
        mirror_thickness_m: args.mirror_thickness,
        n_elements: args.elements as usize,
        conductivity_w_per_m_k: m.thermal_conductivity_w_per_m_k,
    };
    let area = inputs.element_area_m2()?;
    let out = CryoOutput {
        fibre_radius_m: inputs.fibre_radius_m()?,
        element_area_m2: area,
        material: m.name.clone(),
        material_temperature_k: m.temperature_k,
        conductivity_w_per_m_k: m.thermal_conductivity_w_per_m_k,
        conduction_w_per_k: inputs.conduction_w_per_k(area),
        radiation_w_per_k: inputs.radiative_conductance_w_per_k(),
        inputs,
    };
    // no exit 0 with a NaN or an infinity, tables included (docs/reliability.md)
    crate::output::check_finite(&out)?;
    if args.json {
        println!("{}", crate::output::json_pretty(&out)?);
        return Ok(());
    }
    println!(
        "{} elements of {} (kappa = {} W/m/K at {} K), L = {} mm",
        inputs.n_elements,
        out.material,
        num(out.conductivity_w_per_m_k),
        out.material_temperature_k,
        num(inputs.length_m * 1e3)
    );
    println!(
        "hold the mirror at {} K over a {} K bath with {} W absorbed (eq. 2.11):",
        inputs.mirror_temperature_k, inputs.bath_temperature_k, inputs.absorbed_power_w
    );
    println!("  fibre radius      {} um", num(out.fibre_radius_m * 1e6));
    println!("  area per element  {:.4e} m^2", out.element_area_m2);
    println!(
        "  conduction        {:.4e} W/K  (radiation {:.4e} W/K)",
        out.conduction_w_per_k, out.radiation_w_per_k
    );
    Ok(())
}
