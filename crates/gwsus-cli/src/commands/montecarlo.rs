//! `gwsus montecarlo MODEL --perturb PATH=DIST ... --samples N --seed S
//! --metric ...`: tolerance Monte Carlo (docs/studies.md). Output as
//! `gwsus sweep` (points.jsonl, points.csv, summary.md) plus
//! statistics.json: per metric the count, mean, std, min, max, the 5, 25,
//! 50, 75 and 95 % percentiles, a 20-bin histogram and the Spearman rank
//! correlation with each perturbed parameter.

use super::sweep::{execute, model_text, parse_shard, report, Header, RunArgs};
use anyhow::{Context, Result};
use gwsus::study::{MonteCarlo, Statistics};

/// Arguments of `gwsus montecarlo`.
#[derive(clap::Args, Debug)]
#[command(
    mut_arg("file", |a| a.value_name("MODEL").help("Model file (element problem or assembly).")),
    mut_arg("set", |a| a.help("Override a value of the model for every sample (repeatable).")),
    mut_arg("json", |a| a.help("Print the samples as one JSON document on stdout."))
)]
pub struct Args {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub common: crate::args::ModelFileArgs,
    /// A perturbation PATH=DIST: normal(MEAN, SD), uniform(LO, HI) or
    /// truncnormal(MEAN, SD, LO, HI), added to the file's value; with `%`
    /// on every number, relative (repeatable).
    #[arg(long = "perturb", value_name = "PATH=DIST")]
    pub perturb: Vec<String>,
    /// A derived value PATH=EXPR of the perturbed values and the file's
    /// values, e.g. a ribbon's length from its moved attachment (repeatable).
    #[arg(long = "derive", value_name = "PATH=EXPR")]
    pub derive: Vec<String>,
    /// Number of samples.
    #[arg(long, default_value_t = 100)]
    pub samples: usize,
    /// Seed: sample s depends on (seed, s) only.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// A metric (repeatable; docs/studies.md).
    #[arg(long = "metric", value_name = "NAME")]
    pub metric: Vec<String>,
    /// A constraint METRIC>=X (the feasible column; repeatable).
    #[arg(long = "constraint", value_name = "METRIC>=X")]
    pub constraint: Vec<String>,
    /// Mode-search limit of the mode metrics.
    #[arg(long, default_value = "5 kHz")]
    pub fmax: String,
    #[command(flatten)]
    pub run: RunArgs,
}

/// The statistics as Markdown.
pub fn stats_markdown(stats: &[Statistics]) -> String {
    let mut s = String::from(
        "## Statistics\n\n| metric | n | mean | std | 5 % | 50 % | 95 % |\n| --- | --- | --- | --- | --- | --- | --- |\n",
    );
    let pct = |st: &Statistics, p: f64| {
        st.percentiles
            .iter()
            .find(|x| x.0 == p)
            .map_or("-".to_string(), |x| format!("{:.6e}", x.1))
    };
    for st in stats {
        s.push_str(&format!(
            "| {} | {} | {:.6e} | {:.3e} | {} | {} | {} |\n",
            st.metric,
            st.count,
            st.mean,
            st.std,
            pct(st, 5.0),
            pct(st, 50.0),
            pct(st, 95.0)
        ));
    }
    s.push_str("\n## Rank correlation (Spearman) of each metric with each parameter\n\n");
    for st in stats {
        for (p, r) in &st.spearman {
            s.push_str(&format!(
                "- {} vs {p}: {}\n",
                st.metric,
                r.map_or("- (constant)".to_string(), |r| format!("{r:+.3}"))
            ));
        }
    }
    s.push('\n');
    s
}

/// `montecarlo --json`: the study, its points and the statistics.
#[derive(serde::Serialize, schemars::JsonSchema)]
pub struct MonteCarloOut<'a> {
    /// The model (docs/conventions.md).
    pub model: gwsus::model::ModelRef,
    /// The records of [`super::sweep::record`], read back.
    #[schemars(with = "Vec<super::sweep::PointRecord>")]
    pub points: &'a [serde_json::Value],
    /// Statistics of each metric.
    pub statistics: &'a [gwsus::study::Statistics],
    /// The study's header.
    pub study: &'a super::sweep::Header,
}

/// Run `gwsus montecarlo`.
pub fn run(a: Args) -> Result<()> {
    let text = model_text(&a.common.file, &a.common.set)?;
    let fmax = super::modes::parse_freq("--fmax", &a.fmax)?;
    let mut b = MonteCarlo::builder(&text)
        .samples(a.samples)
        .seed(a.seed)
        .fmax_hz(fmax);
    for p in &a.perturb {
        let (k, v) = p
            .split_once('=')
            .with_context(|| format!("--perturb {p}: give PATH=DIST"))?;
        b = b.perturb(k.trim(), v.trim());
    }
    for d in &a.derive {
        let (k, v) = d
            .split_once('=')
            .with_context(|| format!("--derive {d}: give PATH=EXPR"))?;
        b = b.derive(k.trim(), v.trim());
    }
    for m in &a.metric {
        b = b.metric(m);
    }
    for c in &a.constraint {
        b = b.constraint(c);
    }
    let mc = b
        .build()
        .with_context(|| format!("{}", a.common.file.display()))?;
    let mut h = Header {
        command: "montecarlo".into(),
        model: a.common.file.display().to_string(),
        model_kind: super::sweep::model_kind(&a.common.file),
        params: mc.param_names(),
        metrics: a.metric.iter().map(|m| m.trim().to_string()).collect(),
        constraints: a.constraint.clone(),
        points: mc.len(),
        definition: serde_json::json!({
            "perturb": a.perturb,
            "derive": a.derive,
            "seed": a.seed,
            "set": a.common.set,
            "fmax_hz": fmax,
        }),
        shard: None,
    };
    let recs = execute(&mc, h.clone(), &a.run)?;
    if let Some(s) = &a.run.shard {
        let (k, n) = parse_shard(s)?;
        h.shard = Some(format!("{k}/{n}"));
    }
    let stats = super::sweep::mc_statistics(&h, &recs)?;
    if a.common.json {
        let doc = MonteCarloOut {
            model: h.model_ref(),
            points: &recs,
            statistics: &stats,
            study: &h,
        };
        println!("{}", crate::output::json_pretty_sorted(&doc)?);
        return Ok(());
    }
    if recs.len() <= 20 {
        report(&h, &recs, false)?;
    }
    print!("{}", stats_markdown(&stats));
    Ok(())
}
