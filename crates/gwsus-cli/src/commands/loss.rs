//! `gwsus loss`: the loss angle of one element by mechanism at given
//! frequencies (thesis sec. 2.3: bulk, surface eqs. 2.5-2.7 or niobium's
//! law, thermoelastic eqs. 2.8-2.10, and their sum).
//!
//! JSON schema:
//! `{material, temperature_k, motion, profile: {round: {radius_m}} |
//!   {rectangle: {thickness_m, width_m}} | {tube: {outer_radius_m, wall_m}},
//!   n_elements, stress_pa, thermoelastic_peak_hz, frequency_hz: [..],
//!   bulk: [..], surface: [..], thermoelastic: [..], total: [..]}` (loss
//!   angles as column arrays, one entry per frequency);
//!   `thermoelastic_peak_hz` is null for motions
//! without thermoelastic loss (stretch, torsion), `stress_pa` null without
//! `--tension`.

use super::{num, warn};
use anyhow::{bail, Context, Result};
use gwsus::material::loss::{
    loss_breakdown, thermoelastic_peak_hz, LossBreakdown, LossColumns, LossOptions,
};
use gwsus::material::MaterialDb;
use gwsus::section::{BendDir, Motion, Profile};
use serde::{Deserialize, Serialize};

/// Element motion whose loss is wanted (the names of the JSON `motion`:
/// those of `gwsus::modes::ModeMotion`, plus `bending-width`).
#[derive(
    clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum MotionArg {
    /// Bending across the thickness (pendulum along x, violin modes).
    Bending,
    /// Bending across the width of a ribbon (motion along y).
    BendingWidth,
    /// Axial stretch (bounce, motion along z); `stretch` is the name it
    /// had before 0.2.
    #[value(alias = "stretch")]
    Axial,
    /// Torsion about the element axis.
    Torsion,
}

impl MotionArg {
    fn motion(self) -> Motion {
        match self {
            MotionArg::Bending => Motion::Bending(BendDir::AcrossThickness),
            MotionArg::BendingWidth => Motion::Bending(BendDir::AcrossWidth),
            MotionArg::Axial => Motion::Stretch,
            MotionArg::Torsion => Motion::Torsion,
        }
    }
    fn name(self) -> &'static str {
        match self {
            MotionArg::Bending => "bending",
            MotionArg::BendingWidth => "bending-width",
            MotionArg::Axial => "axial",
            MotionArg::Torsion => "torsion",
        }
    }
}

/// Arguments of `gwsus loss`.
#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("shape").required(true).args(["fibre_radius", "ribbon_thickness", "tube_outer_radius"])))]
pub struct Args {
    /// Material name (see `gwsus materials`).
    #[arg(long)]
    pub material: String,
    /// Radius of a round fibre (e.g. "200 um").
    #[arg(long, value_parser = crate::args::length, value_name = "R")]
    pub fibre_radius: Option<f64>,
    /// Thickness of a ribbon (with --ribbon-width).
    #[arg(long, value_parser = crate::args::length, value_name = "T", requires = "ribbon_width")]
    pub ribbon_thickness: Option<f64>,
    /// Width of a ribbon (with --ribbon-thickness).
    #[arg(long, value_parser = crate::args::length, value_name = "W", requires = "ribbon_thickness")]
    pub ribbon_width: Option<f64>,
    /// Outer radius of a thin-walled tube (with --tube-wall).
    #[arg(long, value_parser = crate::args::length, value_name = "R", requires = "tube_wall")]
    pub tube_outer_radius: Option<f64>,
    /// Wall thickness of a tube (with --tube-outer-radius).
    #[arg(long, value_parser = crate::args::length, value_name = "W", requires = "tube_outer_radius")]
    pub tube_wall: Option<f64>,
    /// Number of elements (the N of the ribbon surface factor, eq. 2.7).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    pub elements: u32,
    /// Static tension in the element (e.g. "73.5 N"): checks the stress and
    /// turns on the tension-dependent thermoelastic strength (Cagnoli and
    /// Willems 2002).
    #[arg(long, value_parser = crate::args::force, value_name = "F")]
    pub tension: Option<f64>,
    /// Use the material as tabulated at this temperature (e.g. "20 K").
    #[arg(long, value_parser = crate::args::temperature)]
    pub temperature: Option<f64>,
    /// Motion of the element.
    #[arg(long, value_enum, default_value_t = MotionArg::Bending)]
    pub motion: MotionArg,
    /// Frequencies (docs/conventions.md): a value, a comma list ("1,10,100"
    /// or "10 Hz,1 kHz"), FLO:FHI or gwinc's FLO:NPOINTS:FHI (log-spaced).
    #[arg(long, value_parser = crate::args::frequency_list, value_name = "SPEC")]
    pub freq: crate::args::FreqList,
    /// Print machine-readable JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The JSON output of `gwsus loss`.
#[derive(Serialize, Debug, PartialEq, schemars::JsonSchema)]
pub struct LossOutput {
    /// Material name.
    pub material: String,
    /// Temperature of the material entry, K.
    pub temperature_k: f64,
    /// Motion.
    pub motion: MotionArg,
    /// Cross-section.
    pub profile: Profile,
    /// Number of elements.
    pub n_elements: u32,
    /// Static stress from --tension, Pa.
    pub stress_pa: Option<f64>,
    /// Thermoelastic peak frequency 1/(2 pi tau), Hz.
    pub thermoelastic_peak_hz: Option<f64>,
    /// Loss by mechanism at each frequency: `frequency_hz`, `bulk`,
    /// `surface`, `thermoelastic`, `total`, column arrays.
    #[serde(flatten)]
    pub loss: LossColumns,
}

/// Run `gwsus loss`.
pub fn run(args: Args) -> Result<()> {
    let db = MaterialDb::embedded();
    let m = match args.temperature {
        Some(t) => db.get_at(&args.material, t),
        None => db.get(&args.material),
    }
    .context("--material")?;
    let Some(profile) = Profile::one_of(
        args.fibre_radius,
        args.ribbon_thickness.zip(args.ribbon_width),
        args.tube_outer_radius.zip(args.tube_wall),
    ) else {
        bail!(
            "give one shape: --fibre-radius, --ribbon-thickness with --ribbon-width, or --tube-outer-radius with --tube-wall"
        )
    };
    profile.validate()?;
    let freqs: Vec<f64> = args.freq.0.clone();
    if freqs.is_empty() {
        bail!("--freq: give at least one positive frequency, e.g. --freq 10,100,1000");
    }
    let stress = args.tension.map(|f| f / profile.area());
    if let Some(s) = stress {
        if s > m.breaking_strength_pa {
            bail!(
                "--tension: stress {:.4e} Pa exceeds the breaking strength of {} ({:.4e} Pa)",
                s,
                m.name,
                m.breaking_strength_pa
            );
        }
        if s > m.working_stress_pa() {
            warn(&format!(
                "stress {:.4e} Pa is above the working stress of {} ({:.0} % of breaking, {:.4e} Pa; thesis sec. 2.3.1)",
                s,
                m.name,
                m.working_stress_fraction * 100.0,
                m.working_stress_pa()
            ));
        }
    }
    let opts = LossOptions {
        n_elements: args.elements as usize,
        temperature_k: None,
        nonlinear_stress_pa: stress,
    };
    let motion = args.motion.motion();
    let points: Vec<LossBreakdown> = freqs
        .iter()
        .map(|&f| loss_breakdown(m, &profile, motion, f, &opts))
        .collect();
    let out = LossOutput {
        material: m.name.clone(),
        temperature_k: m.temperature_k,
        motion: args.motion,
        profile,
        n_elements: args.elements,
        stress_pa: stress,
        thermoelastic_peak_hz: thermoelastic_peak_hz(m, &profile, motion),
        loss: LossColumns::from_rows(&points),
    };
    // no exit 0 with a NaN or an infinity, tables included (docs/reliability.md)
    crate::output::check_finite(&out)?;
    if args.json {
        println!("{}", crate::output::json_pretty(&out)?);
        return Ok(());
    }
    println!(
        "{} at {} K, {} of {}, N = {}",
        out.material,
        out.temperature_k,
        out.motion.name(),
        describe(&profile),
        out.n_elements
    );
    match out.thermoelastic_peak_hz {
        Some(f) => println!("thermoelastic peak: {} Hz", num(f)),
        None => println!("thermoelastic peak: none for this motion"),
    }
    if let Some(s) = stress {
        println!(
            "static stress: {} MPa (tension-dependent thermoelastic strength on)",
            num(s / 1e6)
        );
    }
    println!(
        "{:>12} {:>12} {:>12} {:>14} {:>12}",
        "f (Hz)", "bulk", "surface", "thermoelastic", "total"
    );
    for p in &points {
        println!(
            "{:>12} {:>12.4e} {:>12.4e} {:>14.4e} {:>12.4e}",
            num(p.frequency_hz),
            p.bulk,
            p.surface,
            p.thermoelastic,
            p.total
        );
    }
    Ok(())
}

/// A short human description of a profile, in um and mm.
pub fn describe(p: &Profile) -> String {
    match *p {
        Profile::Round { radius } => format!("a fibre of radius {} um", num(radius * 1e6)),
        Profile::Rectangle { thickness, width } => format!(
            "a ribbon {} um thick, {} mm wide",
            num(thickness * 1e6),
            num(width * 1e3)
        ),
        Profile::Tube { outer_radius, wall } => format!(
            "a tube of outer radius {} mm, wall {} um",
            num(outer_radius * 1e3),
            num(wall * 1e6)
        ),
    }
}
