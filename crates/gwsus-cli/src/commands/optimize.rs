//! `gwsus optimize MODEL --vary PATH=LO:HI ... --minimize METRIC
//! [--subject-to 'METRIC>=X']`: bounded derivative-free optimisation
//! (docs/studies.md); the history of evaluations is written like a sweep.

use super::sweep::{model_text, report, Header};
use anyhow::{bail, Context, Result};
use gwsus::study::Optimize;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Arguments of `gwsus optimize`.
#[derive(clap::Args, Debug)]
#[command(
    mut_arg("file", |a| a.value_name("MODEL").help("Model file (element problem or assembly).")),
    mut_arg("set", |a| a.help("Override a value of the model (repeatable).")),
    mut_arg("json", |a| a.help("Print JSON: { \"best\", \"feasible\", \"history\" }."))
)]
pub struct Args {
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub common: crate::args::ModelFileArgs,
    /// A variable PATH=LO:HI (units allowed; repeatable: one variable uses
    /// Brent's method, several Nelder-Mead).
    #[arg(long = "vary", value_name = "PATH=LO:HI", required = true)]
    pub vary: Vec<String>,
    /// A derived value PATH=EXPR of the variables, set at every evaluation
    /// (repeatable; as `gwsus sweep --derive`).
    #[arg(long = "derive", value_name = "PATH=EXPR")]
    pub derive: Vec<String>,
    /// The metric to minimise.
    #[arg(long, conflicts_with = "maximize")]
    pub minimize: Option<String>,
    /// The metric to maximise.
    #[arg(long)]
    pub maximize: Option<String>,
    /// A constraint METRIC>=X (also <=, >, <; repeatable).
    #[arg(long = "subject-to", value_name = "METRIC>=X")]
    pub subject_to: Vec<String>,
    /// Mode-search limit of the mode metrics.
    #[arg(long, default_value = "5 kHz")]
    pub fmax: String,
    /// Relative tolerance on the variables.
    #[arg(long, default_value_t = 1e-10)]
    pub x_tol: f64,
    /// Most iterations.
    #[arg(long, default_value_t = 500)]
    pub max_iters: u64,
    /// Output folder for the history (study.json, points.jsonl, points.csv,
    /// summary.md).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `optimize --json`: the study, the best point and the history.
#[derive(serde::Serialize, schemars::JsonSchema)]
pub struct OptimizeOut<'a> {
    /// The model (docs/conventions.md).
    pub model: gwsus::model::ModelRef,
    /// The best evaluated point (a [`super::sweep::record`]).
    #[schemars(with = "super::sweep::PointRecord")]
    pub best: &'a serde_json::Value,
    /// Whether the best point satisfies every constraint.
    pub feasible: bool,
    /// Every evaluated point, in order.
    #[schemars(with = "Vec<super::sweep::PointRecord>")]
    pub history: &'a [serde_json::Value],
    /// The study's header.
    pub study: &'a super::sweep::Header,
}

/// Run `gwsus optimize`.
pub fn run(a: Args) -> Result<()> {
    let text = model_text(&a.common.file, &a.common.set)?;
    let fmax = super::modes::parse_freq("--fmax", &a.fmax)?;
    let mut b = Optimize::builder(&text)
        .fmax_hz(fmax)
        .x_tol(a.x_tol)
        .max_evals(a.max_iters);
    for v in &a.vary {
        let (p, s) = v
            .split_once('=')
            .with_context(|| format!("--vary {v}: give PATH=LO:HI"))?;
        b = b.vary(p.trim(), s.trim());
    }
    for v in &a.derive {
        let (p, s) = v
            .split_once('=')
            .with_context(|| format!("--derive {v}: give PATH=EXPR"))?;
        b = b.derive(p.trim(), s.trim());
    }
    let objective = match (&a.minimize, &a.maximize) {
        (Some(m), None) => {
            b = b.minimize(m);
            m.clone()
        }
        (None, Some(m)) => {
            b = b.maximize(m);
            m.clone()
        }
        _ => bail!("give --minimize METRIC or --maximize METRIC"),
    };
    for c in &a.subject_to {
        b = b.subject_to(c);
    }
    let opt = b
        .build()
        .with_context(|| format!("{}", a.common.file.display()))?;
    let res = opt.run()?;
    let metric_names: Vec<String> = std::iter::once(objective.trim().to_string())
        .chain(opt.core().constraints.iter().map(|c| c.metric.name.clone()))
        .collect();
    let h = Header {
        command: "optimize".into(),
        model: a.common.file.display().to_string(),
        model_kind: super::sweep::model_kind(&a.common.file),
        params: res.history.first().map_or_else(
            || opt.variables().iter().map(|v| v.0.clone()).collect(),
            |r| r.params.iter().map(|p| p.0.clone()).collect(),
        ),
        metrics: metric_names.clone(),
        constraints: a.subject_to.clone(),
        points: res.history.len(),
        definition: serde_json::json!({
            "vary": a.vary,
            "derive": a.derive,
            "minimize": a.minimize,
            "maximize": a.maximize,
            "set": a.common.set,
            "fmax_hz": fmax,
        }),
        shard: None,
    };
    let mut lines = BTreeMap::new();
    for r in &res.history {
        lines.insert(r.index, super::sweep::record(r, &metric_names)?);
    }
    let recs = lines
        .values()
        .map(|l| serde_json::from_str(l).context("a history line"))
        .collect::<Result<Vec<serde_json::Value>>>()?;
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        super::sweep::finish(dir, &h, &lines, &recs)?;
    }
    let best: serde_json::Value =
        serde_json::from_str(&super::sweep::record(&res.best, &metric_names)?)?;
    if a.common.json {
        let doc = OptimizeOut {
            model: h.model_ref(),
            best: &best,
            feasible: res.feasible,
            history: &recs,
            study: &h,
        };
        println!("{}", crate::output::json_pretty_sorted(&doc)?);
        return Ok(());
    }
    println!(
        "{} {} after {} evaluations{}:",
        if a.maximize.is_some() {
            "maximum of"
        } else {
            "minimum of"
        },
        objective,
        res.history.len(),
        if res.feasible {
            ""
        } else {
            " (NO feasible point found)"
        }
    );
    report(&h, &[best], false)
}
