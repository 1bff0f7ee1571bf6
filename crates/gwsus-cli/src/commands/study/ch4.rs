//! `gwsus study ch4 [--out DIR]`: thesis chapter 4 regenerated (figs.
//! 4.2-4.5, 4.7, 4.8, 4.9, 4.10, 4.12, 4.15-4.18, Tables 4.1-4.4, the
//! violin-mode counts) with each quoted claim beside gwsus's value. The
//! physics is [`gwsus::study::ch4`]; this module writes CSV, plots and the
//! Markdown summary.
//!
//! Files: one CSV per table (`fig-4.3.csv`, ...; columns with units as
//! suffixes), `*.svg` / `*.png` plots, `claims.csv`, `summary.md`,
//! `study.json`. JSON (`--json`, and `study.json`): `{out_dir, files,
//! claims: [{id, section, thesis, thesis_value, gwsus_value, unit, check,
//! tolerance, agrees, note}], agree, disagree}`.

use crate::output::{check_finite, json_pretty, OutDir};
use crate::plot::{LogLogPlot, Scale};
use anyhow::Result;
use gwsus::study::ch4::{self, Ch4Options, Ch4Study, Check, DataTable};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `gwsus study ch4`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder.
    #[arg(long, default_value = "gwsus-study-ch4")]
    pub out: PathBuf,
    /// Points per curve (flexure length, aspect ratio, bar thickness).
    #[arg(long, default_value_t = 40, value_parser = clap::value_parser!(u32).range(5..=2000))]
    pub points: u32,
    /// Points of each noise spectrum, 1 Hz to 5 kHz.
    #[arg(long, default_value_t = 1500, value_parser = clap::value_parser!(u32).range(50..=100000))]
    pub noise_points: u32,
    /// Skip the noise figures (4.9, 4.10, 4.15-4.18), the slow part.
    #[arg(long)]
    pub no_noise: bool,
    /// Print the claims as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct ClaimOut<'a> {
    id: &'a str,
    section: &'a str,
    thesis: &'a str,
    thesis_value: f64,
    gwsus_value: f64,
    unit: &'a str,
    check: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    tolerance: Option<f64>,
    agrees: bool,
    note: &'a str,
}

#[derive(Serialize, schemars::JsonSchema)]
pub(crate) struct StudyOut<'a> {
    out_dir: String,
    files: Vec<String>,
    claims: Vec<ClaimOut<'a>>,
    agree: usize,
    disagree: usize,
}

fn check_text(c: Check) -> (&'static str, Option<f64>) {
    match c {
        Check::Relative(t) => ("relative", Some(t)),
        Check::AtMost => ("at_most", None),
        Check::AtLeast => ("at_least", None),
        Check::Exact => ("exact", None),
    }
}

fn csv(t: &DataTable) -> String {
    let mut s = t.columns.join(",");
    s.push('\n');
    for r in &t.rows {
        let cells: Vec<String> = r.iter().map(|v| format!("{v:.9e}")).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

fn series(t: &DataTable, x: &str, y: &str) -> Vec<(f64, f64)> {
    let (xs, ys) = (
        t.column(x).unwrap_or_default(),
        t.column(y).unwrap_or_default(),
    );
    xs.into_iter().zip(ys).filter(|p| p.1.is_finite()).collect()
}

fn plots(study: &Ch4Study, out: &mut OutDir) -> Result<()> {
    let mm = |v: Vec<(f64, f64)>| v.into_iter().map(|(x, y)| (x * 1e3, y)).collect::<Vec<_>>();
    if let Some(t) = study.table("fig-4.2") {
        let bars = t.column("bar_thickness_m").unwrap_or_default();
        let mut uniq: Vec<f64> = bars.clone();
        uniq.dedup();
        uniq.sort_by(|a, b| a.total_cmp(b));
        uniq.dedup();
        let mut p = LogLogPlot::new(
            "Fig. 4.2: fused-silica bar/flexure pendulum dilution",
            "flexure length (mm)",
            "pendulum dilution",
        );
        for b in uniq.iter().step_by((uniq.len() / 6).max(1)) {
            let pts: Vec<(f64, f64)> = t
                .rows
                .iter()
                .filter(|r| r[1] == *b)
                .map(|r| (r[0] * 1e3, r[2]))
                .collect();
            p = p.series(format!("bar {:.0} um", b * 1e6), pts);
        }
        p.write_all(out, "fig-4.2")?;
    }
    for (name, title) in [
        ("fig-4.3", "Fig. 4.3: fused silica, 100 um flexures, 30 kg"),
        ("fig-4.4", "Fig. 4.4: niobium, 100 um flexures, 30 kg"),
        ("fig-4.5", "Fig. 4.5: niobium, 25 um flexures, 4.2 kg"),
    ] {
        if let Some(t) = study.table(name) {
            let mut p =
                LogLogPlot::new(title, "flexure length (mm)", "pendulum dilution / ribbon's")
                    .y_scale(Scale::Linear);
            for (col, label) in [
                ("ratio_bar_200um", "bar 200 um"),
                ("ratio_bar_500um", "bar 500 um"),
                ("ratio_bar_1mm", "bar 1 mm"),
                ("ratio_bar_stiff", "stiff bar"),
            ] {
                p = p.series(label, mm(series(t, "flexure_length_m", col)));
            }
            p = p.series("+10 %", vec![(0.1, 1.1), (10.0, 1.1)]);
            p.write_all(out, name)?;
        }
    }
    if let Some(t) = study.table("fig-4.7-4.8") {
        LogLogPlot::new(
            "Fig. 4.7: first x violin mode against aspect ratio x/y",
            "central section aspect ratio x/y",
            "first x violin mode (Hz)",
        )
        .y_scale(Scale::Linear)
        .series(
            "fused silica",
            series(t, "aspect_ratio", "fused_silica_f1_hz"),
        )
        .series("niobium", series(t, "aspect_ratio", "niobium_f1_hz"))
        .write_all(out, "fig-4.7")?;
        LogLogPlot::new(
            "Fig. 4.8: first x violin mode dilution against aspect ratio x/y",
            "central section aspect ratio x/y",
            "dilution factor",
        )
        .series(
            "fused silica",
            series(t, "aspect_ratio", "fused_silica_dilution"),
        )
        .series("niobium", series(t, "aspect_ratio", "niobium_dilution"))
        .write_all(out, "fig-4.8")?;
    }
    if let Some(t) = study.table("fig-4.12") {
        let mut p = LogLogPlot::new(
            "Fig. 4.12: fused-silica bar/flexure violin modes against bar thickness",
            "bar thickness (mm)",
            "frequency (Hz)",
        )
        .y_scale(Scale::Linear);
        for (col, label) in [
            ("f1_x_hz", "1st x"),
            ("f2_x_hz", "2nd x"),
            ("f1_y_hz", "1st y"),
            ("f2_y_hz", "2nd y"),
        ] {
            p = p.series(label, mm(series(t, "bar_thickness_m", col)));
        }
        p.write_all(out, "fig-4.12")?;
    }
    for name in [
        "fig-4.9", "fig-4.10", "fig-4.15", "fig-4.16", "fig-4.17", "fig-4.18",
    ] {
        if let Some(t) = study.table(name) {
            let mut p = LogLogPlot::new(
                format!("Fig. {}: {}", &name[4..], t.title),
                "frequency (Hz)",
                "suspension thermal noise (m/rtHz)",
            );
            for col in &t.columns[1..] {
                let label = col.trim_end_matches("_asd_m_per_rthz").replace('_', " ");
                p = p.series(label, series(t, "frequency_hz", col));
            }
            p.write_all(out, name)?;
        }
    }
    Ok(())
}

fn summary(study: &Ch4Study) -> String {
    let mut s = String::from(
        "# Thesis chapter 4 regenerated (`gwsus study ch4`)\n\n\
         Frame: x along the beam, y transverse, z vertical up. Each claim the\n\
         chapter quotes, beside gwsus's value; the tolerance and its reason\n\
         are in the note. docs/study-ch4.md explains the disagreements.\n\n\
         | claim | section | thesis | gwsus | unit | agrees | note |\n\
         | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for c in &study.claims {
        let _ = writeln!(
            s,
            "| {} (`{}`) | {} | {} | {} | {} | {} | {} |",
            c.thesis,
            c.id,
            c.section,
            crate::commands::num(c.thesis_value),
            crate::commands::num(c.gwsus_value),
            c.unit,
            if c.agrees { "yes" } else { "**no**" },
            c.note
        );
    }
    let n = study.claims.iter().filter(|c| c.agrees).count();
    let _ = writeln!(
        s,
        "\n{n} of {} claims agree within their tolerance.\n\n## Data\n",
        study.claims.len()
    );
    for t in &study.tables {
        let _ = writeln!(s, "- `{}.csv`: {} ({} rows)", t.name, t.title, t.rows.len());
    }
    s
}

/// Run `gwsus study ch4`.
pub fn run(args: Args) -> Result<()> {
    let opts = Ch4Options {
        curve_points: args.points as usize,
        map_points: (args.points as usize * 3 / 5).max(5),
        noise_points: args.noise_points as usize,
        noise: !args.no_noise,
    };
    let steps = if opts.noise { 15 } else { 9 };
    let bar = indicatif::ProgressBar::new(steps);
    bar.set_style(
        indicatif::ProgressStyle::with_template("study ch4 {bar:30} {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let study = ch4::run(&opts, &|msg: &str| {
        bar.inc(1);
        bar.set_message(msg.to_string());
    })?;
    bar.finish_and_clear();
    let mut out = OutDir::create(&args.out, "study-ch4")?;
    for t in &study.tables {
        check_finite(&t.rows).map_err(|e| anyhow::anyhow!("{}: {e}", t.name))?;
        out.write(&format!("{}.csv", t.name), csv(t))?;
    }
    let mut claims_csv = String::from("id,section,thesis_value,gwsus_value,unit,agrees\n");
    for c in &study.claims {
        let _ = writeln!(
            claims_csv,
            "{},{},{:.9e},{:.9e},{},{}",
            c.id,
            c.section.replace(',', ";"),
            c.thesis_value,
            c.gwsus_value,
            c.unit,
            c.agrees
        );
    }
    out.write("claims.csv", claims_csv)?;
    out.write("summary.md", summary(&study))?;
    plots(&study, &mut out)?;
    let claims: Vec<ClaimOut> = study
        .claims
        .iter()
        .map(|c| {
            let (check, tolerance) = check_text(c.check);
            ClaimOut {
                id: &c.id,
                section: &c.section,
                thesis: &c.thesis,
                thesis_value: c.thesis_value,
                gwsus_value: c.gwsus_value,
                unit: &c.unit,
                check,
                tolerance,
                agrees: c.agrees,
                note: &c.note,
            }
        })
        .collect();
    let agree = claims.iter().filter(|c| c.agrees).count();
    let mut doc = StudyOut {
        out_dir: args.out.display().to_string(),
        files: Vec::new(),
        disagree: claims.len() - agree,
        claims,
        agree,
    };
    check_finite(&doc)?;
    out.write("study.json", json_pretty(&doc)? + "\n")?;
    let files = out.commit()?;
    doc.files = files.iter().map(|p| p.display().to_string()).collect();
    if args.json {
        println!("{}", json_pretty(&doc)?);
        return Ok(());
    }
    println!(
        "thesis ch. 4 against gwsus ({} files in {}):",
        files.len(),
        args.out.display()
    );
    for c in &study.claims {
        println!(
            "  {:<3} {:<44} thesis {:>11.4e}  gwsus {:>11.4e} {}",
            if c.agrees { "ok" } else { "NO" },
            c.id,
            c.thesis_value,
            c.gwsus_value,
            c.unit
        );
    }
    println!(
        "{} of {} claims agree (summary.md gives each note)",
        doc.agree,
        doc.agree + doc.disagree
    );
    Ok(())
}
