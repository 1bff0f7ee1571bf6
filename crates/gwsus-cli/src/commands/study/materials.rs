//! `gwsus study materials`: thesis figs. 2.1-2.7 (data and plots).
//!
//! Assumptions (thesis secs. 2.3-2.5, changeable by flags): a 30 kg mass on
//! four elements; each element at its working stress (25 % of breaking for
//! fused silica, silicon and sapphire, 50 % for steel and niobium), so the
//! cross-sectional area is fixed by the load and a ribbon's width is
//! `A / t`; ribbons 50 um thick (niobium 100 um) for fig. 2.2; 20 K fibres
//! with the radii of eq. 2.11 (thesis inputs) for figs. 2.3-2.4; amplitude
//! coupling 1e-3 for fig. 2.7. The thesis does not state the element length
//! used for figs. 2.6-2.7; gwsus takes 0.6 m (`--length`).
//!
//! Every CSV is a golden trace (crates/gwsus-cli/tests/golden/study-materials).

use crate::commands::{num, warn};
use crate::output::OutDir;
use crate::plot::LogLogPlot;
use anyhow::{Context, Result};
use gwsus::material::{Material, MaterialDb};
use gwsus::noise::cryo::CryoInputs;
use gwsus::noise::load::area_at_working_stress;
use gwsus::noise::pendulum::{CoupledNoise, Coupling, Direction, SimpleSuspension};
use gwsus::section::Profile;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `gwsus study materials`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder.
    #[arg(long, default_value = "gwsus-study-materials")]
    pub out: PathBuf,
    /// Suspended mass.
    #[arg(long, default_value = "30 kg", value_parser = crate::args::mass)]
    pub mass: f64,
    /// Number of elements.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..))]
    pub elements: u32,
    /// Element length for the thermal-noise figures 2.6-2.7.
    #[arg(long, default_value = "0.6 m", value_parser = crate::args::length)]
    pub length: f64,
    /// Amplitude coupling of y and z motion into x (fig. 2.7).
    #[arg(long, default_value = "1e-3", value_parser = crate::args::number)]
    pub coupling: f64,
    /// Use eqs. 2.17-2.21 exactly as printed for figs. 2.6-2.7 (eq. 2.15's
    /// dilution, the x loss for y, the bending surface factor for z) instead
    /// of the physical forms; see docs/study-materials.md.
    #[arg(long)]
    pub as_printed: bool,
    /// Print the list of files written as JSON.
    #[arg(long)]
    pub json: bool,
}

/// The JSON output: `{out_dir, files: [...], crossovers: [{material,
/// frequency_hz, thickness_m}]}`.
#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct StudyOutput {
    out_dir: String,
    files: Vec<String>,
    crossovers: Vec<Crossover>,
}

#[derive(Serialize, Clone, schemars::JsonSchema)]
pub(crate) struct Crossover {
    material: String,
    frequency_hz: f64,
    /// Thickness below which the coupled z noise exceeds the x noise, m
    /// (null if the curves do not cross between 1 um and 1 mm).
    thickness_m: Option<f64>,
    /// `"crossing"`, or without a crossing `"z_everywhere"` (coupled z above
    /// x from 1 um to 1 mm) or `"x_everywhere"`.
    regime: &'static str,
}

const ROOM: [&str; 5] = [
    "steel-c85",
    "niobium",
    "fused-silica",
    "silicon",
    "sapphire",
];
const RIBBONS: [&str; 4] = ["fused-silica", "silicon", "sapphire", "niobium"];

use gwsus::freq::log_per_decade;

/// One curve of a loss-vs-frequency figure.
pub(crate) struct Case {
    /// CSV column name (no commas or spaces).
    column: String,
    /// Legend label.
    label: String,
    s: SimpleSuspension,
}

impl Case {
    fn new(column: &str, label: &str, s: SimpleSuspension) -> Case {
        Case {
            column: column.to_string(),
            label: label.to_string(),
            s,
        }
    }
}

struct Ctx<'a> {
    args: &'a Args,
    db: MaterialDb,
    out: OutDir,
    files: Vec<PathBuf>,
}

impl Ctx<'_> {
    /// Thermal noise along x of a ribbon suspension: the high-frequency
    /// forms, physical or as printed.
    fn noise(&self, s: &SimpleSuspension, f: f64, c: Coupling) -> Result<CoupledNoise> {
        Ok(if self.args.as_printed {
            s.coupled_noise_as_printed(f, c)?
        } else {
            s.coupled_noise_high_frequency(f, c)
        })
    }

    fn suspension(&self, m: &Material, profile: Profile, length: f64) -> SimpleSuspension {
        SimpleSuspension {
            material: m.clone(),
            profile,
            n_elements: self.args.elements as usize,
            mass_kg: self.args.mass,
            length_m: length,
            temperature_k: m.temperature_k,
        }
    }

    fn area(&self, m: &Material) -> f64 {
        area_at_working_stress(m, self.args.mass, self.args.elements as usize)
    }

    fn ribbon(&self, m: &Material, t: f64) -> Profile {
        Profile::Rectangle {
            thickness: t,
            width: self.area(m) / t,
        }
    }

    fn fibre_at_working(&self, m: &Material) -> Profile {
        Profile::Round {
            radius: (self.area(m) / std::f64::consts::PI).sqrt(),
        }
    }

    /// Check the load; warn above working stress (with a little slack for
    /// elements sized exactly at it).
    fn check(&self, label: &str, s: &SimpleSuspension) -> Result<()> {
        let l = s.load().with_context(|| label.to_string())?;
        if l.stress_pa > l.working_stress_pa * (1.0 + 1e-9) {
            warn(&format!(
                "{label}: stress {} MPa is above the working stress {} MPa ({:.0} % of breaking)",
                num(l.stress_pa / 1e6),
                num(l.working_stress_pa / 1e6),
                l.fraction_of_breaking * 100.0
            ));
        }
        Ok(())
    }

    fn csv(&mut self, name: &str, header: &[String], rows: &[Vec<f64>]) -> Result<()> {
        let mut s = header.join(",");
        s.push('\n');
        for r in rows {
            let cells: Vec<String> = r.iter().map(|v| format!("{v:.9e}")).collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        let p = self.out.write(name, s)?;
        self.files.push(p);
        Ok(())
    }

    /// Loss vs frequency of labelled suspensions: CSV and plot.
    fn loss_vs_frequency(&mut self, stem: &str, title: &str, cases: &[Case]) -> Result<()> {
        let freqs = log_per_decade(0.1, 1e5, 10);
        let mut header = vec!["frequency_hz".to_string()];
        header.extend(cases.iter().map(|c| c.column.clone()));
        let rows: Vec<Vec<f64>> = freqs
            .iter()
            .map(|&f| {
                let mut r = vec![f];
                r.extend(cases.iter().map(|c| c.s.loss(Direction::X, f).total));
                r
            })
            .collect();
        self.csv(&format!("{stem}.csv"), &header, &rows)?;
        let mut plot = LogLogPlot::new(title, "frequency (Hz)", "loss angle");
        for (i, c) in cases.iter().enumerate() {
            plot = plot.material(
                &c.s.material.name,
                c.label.clone(),
                rows.iter().map(|r| (r[0], r[i + 1])).collect(),
            );
        }
        self.files.extend(plot.write_all(&mut self.out, stem)?);
        Ok(())
    }
}

/// Run the study.
pub fn run(args: Args) -> Result<()> {
    // checked before anything is computed or written (exit 1)
    let coupling = Coupling::checked("--coupling", args.coupling, args.coupling)?;
    let mut cx = Ctx {
        args: &args,
        db: MaterialDb::embedded(),
        out: OutDir::create(&args.out, "study-materials")?,
        files: Vec::new(),
    };
    let n = args.elements;
    let mass = args.mass;
    let room = |cx: &Ctx, name: &str| cx.db.get(name).cloned();
    let cold = |cx: &Ctx, name: &str| cx.db.get_at(name, 20.0).cloned();
    // For the loss figures only the cross-section matters; the length is
    // irrelevant to the loss (kept at --length for uniformity).
    let l = args.length;

    // Fig. 2.1: fibres at working stress.
    let mut cases = Vec::new();
    for name in ROOM {
        let m = room(&cx, name)?;
        let s = cx.suspension(&m, cx.fibre_at_working(&m), l);
        cx.check(&format!("fig. 2.1 {name} fibre"), &s)?;
        cases.push(Case::new(name, name, s));
    }
    cx.loss_vs_frequency(
        "fig2_1_fibre_loss",
        &format!("Fig. 2.1: fibres at working stress, {mass} kg on {n}"),
        &cases,
    )?;

    // Fig. 2.2: ribbons 50 um (niobium 100 um).
    let rib_t = |name: &str| if name == "niobium" { 100e-6 } else { 50e-6 };
    let mut cases = Vec::new();
    for name in ROOM {
        let m = room(&cx, name)?;
        let s = cx.suspension(&m, cx.ribbon(&m, rib_t(name)), l);
        cx.check(&format!("fig. 2.2 {name} ribbon"), &s)?;
        cases.push(Case::new(name, name, s));
    }
    cx.loss_vs_frequency(
        "fig2_2_ribbon_loss",
        &format!("Fig. 2.2: ribbons 50 um (Nb 100 um) at working stress, {mass} kg on {n}"),
        &cases,
    )?;

    // Figs. 2.3-2.4: 20 K fibres with eq. 2.11 radii vs 300 K ribbons.
    let mut radii = Vec::new();
    let mut cryo_case = |cx: &Ctx, name: &str| -> Result<Case> {
        let m = cold(cx, name)?;
        let mut inputs = CryoInputs::thesis(m.thermal_conductivity_w_per_m_k);
        inputs.n_elements = n as usize;
        let r = inputs.fibre_radius_m()?;
        radii.push((name.to_string(), r));
        let s = cx.suspension(&m, Profile::Round { radius: r }, l);
        cx.check(
            &format!(
                "fig. 2.3-2.4 {name} fibre at 20 K (r = {} um)",
                num(r * 1e6)
            ),
            &s,
        )?;
        Ok(Case::new(
            &format!("{name}_fibre_20k"),
            &format!("{name} fibre 20 K, r {} um", num(r * 1e6)),
            s,
        ))
    };
    let mut cases = Vec::new();
    for name in ["sapphire", "silicon"] {
        cases.push(cryo_case(&cx, name)?);
    }
    for name in ["sapphire", "silicon"] {
        let m = room(&cx, name)?;
        cases.push(Case::new(
            &format!("{name}_ribbon_300k_50um"),
            &format!("{name} ribbon 300 K, 50 um"),
            cx.suspension(&m, cx.ribbon(&m, 50e-6), l),
        ));
    }
    cx.loss_vs_frequency(
        "fig2_3_cryo_sapphire_silicon",
        "Fig. 2.3: sapphire and silicon fibres at 20 K vs 50 um ribbons at 300 K",
        &cases,
    )?;
    let mut cases = vec![cryo_case(&cx, "niobium")?];
    let m = room(&cx, "niobium")?;
    cases.push(Case::new(
        "niobium_ribbon_300k_100um",
        "niobium ribbon 300 K, 100 um",
        cx.suspension(&m, cx.ribbon(&m, 100e-6), l),
    ));
    cx.loss_vs_frequency(
        "fig2_4_cryo_niobium",
        "Fig. 2.4: niobium fibre at 20 K vs 100 um ribbon at 300 K",
        &cases,
    )?;
    let mut cryo_csv = String::from("material,fibre_radius_m\n");
    for (name, r) in &radii {
        writeln!(cryo_csv, "{name},{r:.9e}")?;
    }
    let p = cx.out.write("eq2_11_radii.csv", &cryo_csv)?;
    cx.files.push(p);

    // Figs. 2.5-2.7: ribbons vs thickness, constant area.
    let thick = log_per_decade(1e-5, 1e-3, 20);
    let freqs = [10.0, 100.0];
    let c = coupling;
    let mut h5 = vec!["thickness_m".to_string()];
    let mut h6 = vec!["thickness_m".to_string()];
    let mut h7 = vec!["thickness_m".to_string()];
    for name in RIBBONS {
        for f in freqs {
            h5.push(format!("{name}_loss_{f}hz"));
            h6.push(format!("{name}_x_m_per_rthz_{f}hz"));
            for part in ["x", "cy", "cz"] {
                h7.push(format!("{name}_{part}_m_per_rthz_{f}hz"));
            }
        }
    }
    let forms = if args.as_printed { ", as printed" } else { "" };
    let mats: Vec<Material> = RIBBONS
        .iter()
        .map(|n| room(&cx, n))
        .collect::<Result<_, _>>()?;
    let (mut r5, mut r6, mut r7) = (Vec::new(), Vec::new(), Vec::new());
    for &t in &thick {
        let (mut a, mut b, mut d) = (vec![t], vec![t], vec![t]);
        for m in &mats {
            let s = cx.suspension(m, cx.ribbon(m, t), l);
            for f in freqs {
                a.push(s.loss(Direction::X, f).total);
                let n = cx.noise(&s, f, c)?;
                b.push(n.x.sqrt());
                d.extend([n.x.sqrt(), n.y_coupled.sqrt(), n.z_coupled.sqrt()]);
            }
        }
        r5.push(a);
        r6.push(b);
        r7.push(d);
    }
    cx.csv("fig2_5_loss_vs_thickness.csv", &h5, &r5)?;
    cx.csv("fig2_6_noise_vs_thickness.csv", &h6, &r6)?;
    cx.csv("fig2_7_coupled_noise.csv", &h7, &r7)?;
    for (fi, f) in freqs.iter().enumerate() {
        let tag = if fi == 0 { "a_10hz" } else { "b_100hz" };
        let mut p5 = LogLogPlot::new(
            format!("Fig. 2.5: ribbon loss at {f} Hz vs thickness (constant area)"),
            "ribbon thickness (m)",
            "loss angle",
        );
        let mut p6 = LogLogPlot::new(
            format!("Fig. 2.6: pendulum thermal noise at {f} Hz (L = {l} m){forms}"),
            "ribbon thickness (m)",
            "displacement (m/sqrt(Hz))",
        );
        for (mi, name) in RIBBONS.iter().enumerate() {
            let col = 1 + mi * 2 + fi;
            p5 = p5.material(name, *name, r5.iter().map(|r| (r[0], r[col])).collect());
            p6 = p6.material(name, *name, r6.iter().map(|r| (r[0], r[col])).collect());
            let base = 1 + mi * 6 + fi * 3;
            let p7 = LogLogPlot::new(
                format!(
                    "Fig. 2.7: {name} ribbons at {f} Hz, coupling {}{forms}",
                    args.coupling
                ),
                "ribbon thickness (m)",
                "displacement (m/sqrt(Hz))",
            )
            .series("x", r7.iter().map(|r| (r[0], r[base])).collect())
            .series(
                format!("{} of y", args.coupling),
                r7.iter().map(|r| (r[0], r[base + 1])).collect(),
            )
            .series(
                format!("{} of z", args.coupling),
                r7.iter().map(|r| (r[0], r[base + 2])).collect(),
            );
            let stem = format!("fig2_7_{name}_{}hz", *f as u32);
            cx.files.extend(p7.write_all(&mut cx.out, &stem)?);
        }
        cx.files
            .extend(p5.write_all(&mut cx.out, &format!("fig2_5{tag}"))?);
        cx.files
            .extend(p6.write_all(&mut cx.out, &format!("fig2_6{tag}"))?);
    }

    // Where the coupled z noise overtakes x (thesis sec. 2.5 discussion).
    let fine = log_per_decade(1e-6, 1e-3, 200);
    let mut crossovers = Vec::new();
    let mut cross_csv = String::from("material,frequency_hz,thickness_m,regime\n");
    for m in &mats {
        for f in freqs {
            let diff = |t: f64| -> Result<f64> {
                let s = cx.suspension(m, cx.ribbon(m, t), l);
                let n = cx.noise(&s, f, c)?;
                Ok((n.z_coupled / n.x).ln())
            };
            let mut found = None;
            for w in fine.windows(2) {
                let (d0, d1) = (diff(w[0])?, diff(w[1])?);
                if d0 > 0.0 && d1 <= 0.0 {
                    // log-linear interpolation
                    let u = d0 / (d0 - d1);
                    found = Some(w[0] * (w[1] / w[0]).powf(u));
                    break;
                }
            }
            let regime = match found {
                Some(_) => "crossing",
                None if diff(1e-3)? > 0.0 => "z_everywhere",
                None => "x_everywhere",
            };
            match found {
                Some(t) => writeln!(cross_csv, "{},{f:.1},{t:.9e},{regime}", m.name)?,
                None => writeln!(cross_csv, "{},{f:.1},,{regime}", m.name)?,
            }
            crossovers.push(Crossover {
                material: m.name.clone(),
                frequency_hz: f,
                thickness_m: found,
                regime,
            });
        }
    }
    let p = cx.out.write("fig2_7_crossovers.csv", &cross_csv)?;
    cx.files.push(p);

    // Summary.
    let mut md = String::from("# gwsus study materials: thesis figs. 2.1-2.7\n\n");
    writeln!(
        md,
        "Assumptions: {} kg on {n} elements at working stress (25 % of breaking for glasses and crystals, 50 % for metals); ribbon width = area / thickness; L = {} m for the noise figures; coupling {} in amplitude (power {:.1e}). Frame: x along the beam, y transverse, z vertical; ribbons thin along x. Noise forms of figs. 2.6-2.7: {}.\n",
        mass,
        l,
        args.coupling,
        args.coupling * args.coupling,
        if args.as_printed {
            "as printed (eq. 2.15 dilution, x loss for y, bending surface factor for z)"
        } else {
            "physical (eq. 2.13 with per-element tension, y loss across the width, stretch loss for z)"
        }
    )?;
    writeln!(md, "## Eq. 2.11 fibre radii (Tm 20 K, T0 4 K, L 0.25 m, P 0.5 W, R 0.14 m, H 0.12 m, {n} fibres)\n")?;
    writeln!(
        md,
        "| material | radius (um) | thesis print (um) |\n| --- | --- | --- |"
    )?;
    for (name, r) in &radii {
        let thesis = match name.as_str() {
            "sapphire" => "120",
            "silicon" => "220",
            _ => "1000",
        };
        writeln!(md, "| {name} | {} | {thesis} |", num(r * 1e6))?;
    }
    writeln!(
        md,
        "\n## Thickness below which the coupled z noise exceeds x (fig. 2.7)\n"
    )?;
    writeln!(
        md,
        "| material | f (Hz) | thickness (um) |\n| --- | --- | --- |"
    )?;
    for cr in &crossovers {
        let t = match (cr.thickness_m, cr.regime) {
            (Some(t), _) => num(t * 1e6),
            (None, "z_everywhere") => "above 1000 (z dominates from 1 um to 1 mm)".into(),
            _ => "below 1 (x dominates from 1 um to 1 mm)".into(),
        };
        writeln!(md, "| {} | {} | {t} |", cr.material, cr.frequency_hz)?;
    }
    let p = cx.out.write("summary.md", &md)?;
    cx.files.push(p);
    // the summary's numbers, for the table as for --json (issue 15 item 4)
    crate::output::check_finite(&crossovers)?;

    cx.out.commit()?;
    let files: Vec<String> = cx.files.iter().map(|p| p.display().to_string()).collect();
    if args.json {
        let out = StudyOutput {
            out_dir: args.out.display().to_string(),
            files,
            crossovers,
        };
        println!("{}", crate::output::json_pretty(&out)?);
    } else {
        print!("{md}");
        println!("\nwrote {} files to {}", files.len(), args.out.display());
    }
    Ok(())
}
