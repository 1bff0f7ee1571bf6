//! `gwsus pin FILE`: the pin-in-hole contact of a removable modular
//! suspension element (thesis sec. 4.5): contact forces from statics, the
//! contact areas at the yield strength, the pin's bending stress and
//! deflection, the hook's extra element stress, the hole-loss budget.
//!
//! JSON schema: `{name, variant, pin_material, element_tension_n,
//! vertical_load_n, lever_m, span_m, contacts: [{name, force_n, area_m2,
//! square_side_m}], max_moment_n_m, max_bending_stress_pa,
//! bending_stress_over_yield, end_deflection_m, end_deflection_bending_m,
//! end_deflection_shear_m, load_deflection_m, element_stress_pa,
//! element_stress_factor, element_safety_factor, hole_surface_m2,
//! hole_loss, hole_loss_budget, thesis}`; `angle_deg` (hook),
//! `element_stress_pa`, `element_safety_factor` (with `[element]`) and
//! `hole_loss` (when given) are present only when they apply.

use super::num;
use crate::output::{check_finite, json_pretty, OutDir};
use crate::plot::{LogLogPlot, Scale};
use anyhow::{Context, Result};
use gwsus::model::pin::PinFile;
use gwsus::pin::{deflection_curve, Variant};
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `gwsus pin`.
#[derive(clap::Args, Debug)]
#[command(mut_arg("file", |a| a.help("Pin file (TOML, docs/pin.md).")), mut_arg("set", |a| a.help(r#"Override a value of the file: `--set pin.exposed_length="4 mm"` (repeatable; docs/conventions.md)."#)), mut_arg("json", |a| a.help("Print JSON instead of the table.")))]
pub struct Args {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub model: crate::args::ModelFileArgs,
    /// Write pin.json, deflection.csv and the deflection plot
    /// (deflection.svg, .png) into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// One contact.
#[derive(Serialize, Debug, schemars::JsonSchema)]
pub struct Contact {
    /// `inner`, `outer` (peg) or `hook`.
    pub name: &'static str,
    /// Contact force, N.
    pub force_n: f64,
    /// Area at which the pressure is the yield strength, m^2.
    pub area_m2: f64,
    /// Side of a square of that area, m.
    pub square_side_m: f64,
}

/// The thesis's figures for the AIGO niobium peg, printed beside ours.
#[derive(Serialize, Debug, schemars::JsonSchema)]
pub struct Thesis {
    /// Inner and outer contact areas, m^2 (sec. 4.5).
    pub contact_areas_m2: [f64; 2],
    /// ANSYS maximum deformation of the pin, m (fig. 4.22).
    pub ansys_max_deformation_m: f64,
}

/// The JSON output of `gwsus pin`.
#[derive(Serialize, Debug, schemars::JsonSchema)]
pub struct PinOutput {
    /// Design name.
    pub name: String,
    /// `peg` or `hook`.
    pub variant: &'static str,
    /// Hook only: the element's angle from vertical, deg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    /// Pin material.
    pub pin_material: String,
    /// Element tension per pin, N.
    pub element_tension_n: f64,
    /// Vertical load per pin, N.
    pub vertical_load_n: f64,
    /// Lever of the load beyond the outer contact, m.
    pub lever_m: f64,
    /// Span between the contacts, m.
    pub span_m: f64,
    /// The contacts.
    pub contacts: Vec<Contact>,
    /// Largest bending moment, N m.
    pub max_moment_n_m: f64,
    /// Largest bending stress, Pa.
    pub max_bending_stress_pa: f64,
    /// That stress over the yield strength.
    pub bending_stress_over_yield: f64,
    /// Deflection at the pin's free end (bending + shear), m.
    pub end_deflection_m: f64,
    /// Its bending part, m.
    pub end_deflection_bending_m: f64,
    /// Its shear part, m.
    pub end_deflection_shear_m: f64,
    /// Deflection at the load, m.
    pub load_deflection_m: f64,
    /// Element stress, Pa (when `[element]` is given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub element_stress_pa: Option<f64>,
    /// Element stress over a vertical element's (1 / cos angle).
    pub element_stress_factor: f64,
    /// Element safety factor (breaking strength over stress).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub element_safety_factor: Option<f64>,
    /// Surface of one hole, m^2.
    pub hole_surface_m2: f64,
    /// Loss angle at the hole surface, when given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hole_loss: Option<f64>,
    /// Its budget (Gras et al.).
    pub hole_loss_budget: f64,
    /// The thesis's figures for comparison.
    pub thesis: Thesis,
}

/// Run `gwsus pin`.
pub fn run(args: Args) -> Result<()> {
    let path = args.model.file.display().to_string();
    let text = super::read_with_sets::<PinFile>(&args.model.file, &args.model.set)?;
    let model = PinFile::from_toml(&text)
        .and_then(|f| f.to_model())
        .with_context(|| path.clone())?;
    let r = model.design.solve().with_context(|| path.clone())?;
    let g = &model.design.geometry;
    let names: &[&'static str] = match model.design.variant {
        Variant::Peg => &["inner", "outer"],
        Variant::Hook { .. } => &["hook"],
    };
    let contacts = names
        .iter()
        .zip(r.contact_forces_n.iter().zip(&r.contact_areas_m2))
        .map(|(name, (f, a))| Contact {
            name,
            force_n: *f,
            area_m2: *a,
            square_side_m: a.sqrt(),
        })
        .collect();
    let (variant, angle_deg) = match model.design.variant {
        Variant::Peg => ("peg", None),
        Variant::Hook { angle_rad } => ("hook", Some(angle_rad.to_degrees())),
    };
    let out = PinOutput {
        name: model.name.clone(),
        variant,
        angle_deg,
        pin_material: model.pin_material.clone(),
        element_tension_n: r.element_tension_n,
        vertical_load_n: r.vertical_load_n,
        lever_m: r.lever_m,
        span_m: r.span_m,
        contacts,
        max_moment_n_m: r.max_moment_n_m,
        max_bending_stress_pa: r.max_bending_stress_pa,
        bending_stress_over_yield: r.max_bending_stress_pa / g.yield_strength_pa,
        end_deflection_m: r.end_deflection_m(),
        end_deflection_bending_m: r.end_deflection_bending_m,
        end_deflection_shear_m: r.end_deflection_shear_m,
        load_deflection_m: r.load_deflection_m,
        element_stress_pa: r.element_stress_pa,
        element_stress_factor: r.element_stress_factor,
        element_safety_factor: r.element_safety_factor,
        hole_surface_m2: model.hole_surface_m2,
        hole_loss: model.hole_loss,
        hole_loss_budget: model.hole_loss_budget,
        thesis: Thesis {
            contact_areas_m2: [1.3e-7, 2.3e-7],
            ansys_max_deformation_m: 36e-6,
        },
    };
    check_finite(&out).with_context(|| path.clone())?;
    let doc = crate::output::WithModel {
        model: (args.model).model_ref(gwsus::model::ModelKind::Pin, Some(&model.name)),
        doc: &out,
    };
    if let Some(dir) = &args.out {
        let mut o = OutDir::create(dir, "pin")?;
        o.write("pin.json", json_pretty(&doc)? + "\n")?;
        if model.design.variant == Variant::Peg {
            let curve = deflection_curve(g, r.vertical_load_n, 201);
            let mut csv = String::from("s_m,deflection_m\n");
            for (s, d) in &curve {
                csv.push_str(&format!("{s:.9e},{d:.9e}\n"));
            }
            o.write("deflection.csv", csv)?;
            let um: Vec<(f64, f64)> = curve.iter().map(|(s, d)| (s * 1e3, d * 1e6)).collect();
            LogLogPlot::new(
                format!("{}: pin deflection (bending)", model.name),
                "distance from the pin's inner end s (mm)",
                "deflection along -z (um)",
            )
            .x_scale(Scale::Linear)
            .y_scale(Scale::Linear)
            .series("Euler-Bernoulli, stepped pin", um)
            .write_all(&mut o, "deflection")?;
        }
        for p in o.commit()? {
            eprintln!("wrote {}", p.display());
        }
    }
    if args.model.json {
        println!("{}", json_pretty(&doc)?);
        return Ok(());
    }
    println!(
        "{} ({}, {} pin{}, {} kg)",
        out.name,
        variant,
        model.design.pins,
        if model.design.pins == 1 { "" } else { "s" },
        num(model.design.mass_kg)
    );
    if let Some(a) = angle_deg {
        println!(
            "  element angle      {} deg from vertical (stress x {})",
            num(a),
            num(out.element_stress_factor)
        );
    }
    println!("  element tension    {} N", num(out.element_tension_n));
    if variant == "peg" {
        println!(
            "  lever / span       {} mm / {} mm (load at the boss centre)",
            num(out.lever_m * 1e3),
            num(out.span_m * 1e3)
        );
    }
    println!(
        "  contacts at the yield strength {} MPa (thesis: 1.3e-7 and 2.3e-7 m^2):",
        num(g.yield_strength_pa * 1e-6)
    );
    for c in &out.contacts {
        println!(
            "    {:<6} {:>9} N   {:.3e} m^2  ({} mm square)",
            c.name,
            num(c.force_n),
            c.area_m2,
            num(c.square_side_m * 1e3)
        );
    }
    if variant == "peg" {
        println!(
            "  bending stress     {} MPa at the mouth ({} of yield)",
            num(out.max_bending_stress_pa * 1e-6),
            num(out.bending_stress_over_yield)
        );
        println!(
            "  end deflection     {} um (bending {} + shear {}; thesis ANSYS 36 um)",
            num(out.end_deflection_m * 1e6),
            num(out.end_deflection_bending_m * 1e6),
            num(out.end_deflection_shear_m * 1e6)
        );
    }
    if let (Some(s), Some(sf)) = (out.element_stress_pa, out.element_safety_factor) {
        println!(
            "  element stress     {} MPa, safety factor {}",
            num(s * 1e-6),
            num(sf)
        );
    }
    match out.hole_loss {
        Some(l) => println!(
            "  hole loss          {:.1e} against the budget {:.1e} (Gras et al.): {}",
            l,
            out.hole_loss_budget,
            if l <= out.hole_loss_budget {
                "within"
            } else {
                "OVER"
            }
        ),
        None => println!(
            "  hole loss budget   {:.1e} (Gras et al.; hole surface {:.3e} m^2)",
            out.hole_loss_budget, out.hole_surface_m2
        ),
    }
    Ok(())
}
