//! `gwsus materials [--temperature T] [--json]`: the material database.
//!
//! JSON schema: an array of the database's `Material` records, one object per
//! material and temperature, with the fields `name`, `description`,
//! `temperature_k`, `density_kg_m3`, `youngs_modulus_pa`, `poisson_ratio`,
//! `breaking_strength_pa`, `loss_bulk`, `surface_model` ("none", "depth" or
//! "niobium"), `dissipation_depth_m` (null if none), `thermal_expansion_per_k`,
//! `thermal_conductivity_w_per_m_k`, `specific_heat_j_per_kg_k`,
//! `dlne_dt_per_k`, `working_stress_fraction` and `sources` (field name to
//! source text).

use super::num;
use anyhow::{bail, Result};
use gwsus::material::{Material, MaterialDb};

/// Arguments of `gwsus materials`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Only materials tabulated at this temperature (e.g. "20 K", "300 K").
    #[arg(long, value_parser = crate::args::temperature)]
    pub temperature: Option<f64>,
    /// Print machine-readable JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Run `gwsus materials`.
pub fn run(args: Args) -> Result<()> {
    let db = MaterialDb::embedded();
    let list: Vec<&Material> = match args.temperature {
        Some(t) => {
            let l = db.at_temperature(t);
            if l.is_empty() {
                let mut temps: Vec<f64> = db.all().iter().map(|m| m.temperature_k).collect();
                temps.sort_by(f64::total_cmp);
                temps.dedup();
                let temps: Vec<String> = temps.iter().map(|t| format!("{t} K")).collect();
                bail!(
                    "--temperature: no material is tabulated at {t} K; the database has {}",
                    temps.join(", ")
                );
            }
            l
        }
        None => db.all().iter().collect(),
    };
    crate::output::check_finite(&list)?;
    if args.json {
        println!("{}", crate::output::json_pretty(&list)?);
        return Ok(());
    }
    println!(
        "{:<16} {:>6} {:>8} {:>8} {:>9} {:>6} {:>9} {:>9} {:>9} {:>9} {:>8}",
        "name",
        "T (K)",
        "rho",
        "E (GPa)",
        "UTS (MPa)",
        "work",
        "phi_bulk",
        "alpha",
        "kappa",
        "C",
        "d_s (um)"
    );
    println!(
        "{:<16} {:>6} {:>8} {:>8} {:>9} {:>6} {:>9} {:>9} {:>9} {:>9} {:>8}",
        "", "", "(kg/m^3)", "", "", "", "", "(1/K)", "(W/m/K)", "(J/kg/K)", ""
    );
    for m in list {
        let ds = match (m.surface_model, m.dissipation_depth_m) {
            (gwsus::material::SurfaceModel::Niobium, _) => "Nb law".to_string(),
            (gwsus::material::SurfaceModel::Depth, Some(d)) => num(d * 1e6),
            _ => "-".to_string(),
        };
        println!(
            "{:<16} {:>6} {:>8} {:>8} {:>9} {:>5}% {:>9.2e} {:>9.2e} {:>9} {:>9} {:>8}",
            m.name,
            m.temperature_k,
            m.density_kg_m3,
            num(m.youngs_modulus_pa / 1e9),
            num(m.breaking_strength_pa / 1e6),
            (m.working_stress_fraction * 100.0).round(),
            m.loss_bulk,
            m.thermal_expansion_per_k,
            num(m.thermal_conductivity_w_per_m_k),
            num(m.specific_heat_j_per_kg_k),
            ds
        );
    }
    println!("\nwork: working stress as a fraction of the breaking strength (thesis sec. 2.3.1). Sources: --json.");
    Ok(())
}
