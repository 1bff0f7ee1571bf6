//! `gwsus sweep`, `gwsus sweep merge` and the study output shared with
//! `gwsus montecarlo` and `gwsus optimize` (docs/studies.md).
//!
//! Files in `--out DIR`:
//! - `study.json`: what the study is (command, model, parameters, metrics,
//!   constraints, number of points, shard);
//! - `points.jsonl`: one JSON object per point, appended as points finish
//!   (an interrupted run loses nothing; `--resume` continues it), rewritten
//!   in index order at the end: `{ "index", "params": { PATH: value },
//!   "metrics": { NAME: value | null }, "feasible", "errors": [..] }`;
//! - `points.csv`: the same table (`index, PATH..., NAME..., feasible,
//!   errors`), SI values;
//! - `summary.md`, and for a 1-D sweep `plot-K.svg` / `.png` of each metric,
//!   for a 2-D product sweep heat maps with contours `map-K.svg` / `.png`.

use crate::output::{json_compact, json_pretty, json_pretty_sorted, OutDir};
use crate::plot::Figure;
use anyhow::{bail, Context, Result};
use gwsus::study::{Grid, PointResult, Sweep, Value};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Arguments of `gwsus sweep`.
#[derive(clap::Args, Debug)]
#[command(
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true,
    mut_arg("model", |a| a.required(true).value_name("MODEL").help(
        "Model file (element problem or assembly), or a study file with a `[study]` table."
    )),
    mut_arg("set", |a| a.help("Override a value of the model at every point (repeatable).")),
    mut_arg("json", |a| a.help("Print the points as one JSON document on stdout."))
)]
pub struct Args {
    #[command(subcommand)]
    pub sub: Option<Sub>,
    /// The model file, `--set` and `--json`.
    #[command(flatten)]
    pub common: crate::args::ModelArgs,
    /// A varied parameter PATH=SPEC: a list ("1 mm, 2 mm"), LO:HI:N
    /// (linear) or log:LO:HI:N (repeatable; PATH as --set spells it).
    #[arg(long = "vary", value_name = "PATH=SPEC")]
    pub vary: Vec<String>,
    /// A derived parameter PATH=EXPR (+ - * / ( ), numbers with units,
    /// names of other parameters), e.g. 'element.section[2].length=300 mm - 2 * section[1].length'.
    #[arg(long = "derive", value_name = "PATH=EXPR")]
    pub derive: Vec<String>,
    /// Zip the varied lists (all the same length) instead of their product.
    #[arg(long)]
    pub zip: bool,
    /// A metric (repeatable; docs/studies.md): freq:violin-x-1,
    /// dilution:pendulum-x, noise:100Hz, safety_factor ...
    #[arg(long = "metric", value_name = "NAME")]
    pub metric: Vec<String>,
    /// A constraint METRIC>=X (also <=, >, <), reported as the feasible
    /// column (repeatable).
    #[arg(long = "constraint", value_name = "METRIC>=X")]
    pub constraint: Vec<String>,
    /// Mode-search limit of the mode metrics.
    #[arg(long, default_value = "5 kHz")]
    pub fmax: String,
    #[command(flatten)]
    pub run: RunArgs,
}

/// Output and execution flags shared by the study commands.
#[derive(clap::Args, Debug, Clone)]
pub struct RunArgs {
    /// Output folder (study.json, points.jsonl, points.csv, summary.md,
    /// plots).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue an interrupted run in --out DIR: points already in
    /// points.jsonl are kept, the others computed.
    #[arg(long, requires = "out")]
    pub resume: bool,
    /// Run only every N-th point from K (0 <= K < N); join the shards with
    /// `gwsus sweep merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
}

/// Subcommands of `gwsus sweep`.
#[derive(clap::Subcommand, Debug)]
pub enum Sub {
    /// Join the shards of one study (each a --out DIR of a --shard run)
    /// into one result, identical to the single-machine run.
    Merge(MergeArgs),
}

/// Arguments of `gwsus sweep merge`.
#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// The shard folders.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// The folder of the merged result.
    #[arg(long)]
    pub out: PathBuf,
}

/// What a study is: written as study.json, checked on --resume and merge.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq, schemars::JsonSchema)]
pub struct Header {
    /// `sweep`, `montecarlo` or `optimize`.
    pub command: String,
    /// The model file as given.
    pub model: String,
    /// What the model file is (an assembly model or an element problem).
    pub model_kind: gwsus::model::ModelKind,
    /// Parameter paths (canonical), in column order.
    pub params: Vec<String>,
    /// Metric names, in column order.
    pub metrics: Vec<String>,
    /// Constraints.
    pub constraints: Vec<String>,
    /// Number of points of the whole study.
    pub points: usize,
    /// Everything else that defines the points (specs, seed, sets).
    pub definition: serde_json::Value,
    /// `K/N` of a shard, `null` for a whole study.
    pub shard: Option<String>,
}

/// Parse `K/N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let (k, n) = s
        .split_once('/')
        .with_context(|| format!("--shard {s}: give K/N, e.g. 0/4"))?;
    let (k, n): (usize, usize) = (
        k.trim()
            .parse()
            .with_context(|| format!("--shard {s}: K"))?,
        n.trim()
            .parse()
            .with_context(|| format!("--shard {s}: N"))?,
    );
    if n == 0 || k >= n {
        bail!("--shard {s}: give N >= 1 and 0 <= K < N");
    }
    Ok((k, n))
}

/// The JSON record of a point (a line of points.jsonl, an element of
/// `points` in `--json`; keys in alphabetical order, as the map it replaced
/// kept them).
#[derive(Serialize, schemars::JsonSchema)]
pub struct PointRecord<'a> {
    /// Why the model or a metric could not be evaluated.
    pub errors: &'a Vec<String>,
    /// Whether every constraint holds.
    pub feasible: bool,
    /// Index of the point in the study (0-based).
    pub index: usize,
    /// Metric values by name (`null`: not available, see `errors`).
    pub metrics: BTreeMap<String, Option<f64>>,
    /// Parameter values by model path, SI.
    pub params: BTreeMap<String, &'a gwsus::study::spec::Value>,
}

/// The JSON record of a point ([`PointRecord`]) on one line.
pub fn record(r: &PointResult, metrics: &[String]) -> Result<String> {
    let doc = PointRecord {
        errors: &r.errors,
        feasible: r.feasible,
        index: r.index,
        metrics: metrics
            .iter()
            .enumerate()
            .map(|(k, name)| {
                // a non-finite metric is `null`, as serde_json's Value made it
                let v = r
                    .metrics
                    .get(k)
                    .copied()
                    .flatten()
                    .filter(|v| v.is_finite());
                (name.clone(), v)
            })
            .collect(),
        params: r.params.iter().map(|(p, v)| (p.clone(), v)).collect(),
    };
    json_compact(&doc)
}

impl Header {
    /// The `model` object of the study's JSON (docs/conventions.md): the
    /// model file, its kind and the `--set` overrides of every point.
    pub fn model_ref(&self) -> gwsus::model::ModelRef {
        let sets: Vec<String> = (self.definition.get("set"))
            .and_then(|v| v.as_array())
            .map(|a| {
                a.iter()
                    .filter_map(|s| s.as_str().map(String::from))
                    .collect()
            })
            .unwrap_or_default();
        gwsus::model::ModelRef::new(self.model_kind, None, &self.model, &sets)
    }
}

/// The kind of the model file at `path` (read before, so readable): an
/// assembly model or an element problem, as [`model_text`] reads it.
pub fn model_kind(path: &Path) -> gwsus::model::ModelKind {
    match std::fs::read_to_string(path) {
        Ok(t) if !super::modes::is_assembly(&t) => gwsus::model::ModelKind::Element,
        _ => gwsus::model::ModelKind::Assembly,
    }
}

/// `sweep --json` (and `sweep merge --json`): the study and its points.
#[derive(Serialize, schemars::JsonSchema)]
pub struct SweepOut<'a> {
    /// The model (docs/conventions.md).
    pub model: gwsus::model::ModelRef,
    /// The records of [`record`], read back from points.jsonl.
    #[schemars(with = "Vec<PointRecord>")]
    pub points: &'a [serde_json::Value],
    /// The study's header.
    pub study: &'a Header,
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn json_cell(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Null => String::new(),
        serde_json::Value::String(s) => csv_field(s),
        other => other.to_string(),
    }
}

/// The CSV of records (parsed JSON lines) in index order.
fn csv(h: &Header, recs: &[serde_json::Value]) -> String {
    let mut out = String::new();
    let cols: Vec<String> = std::iter::once("index".to_string())
        .chain(h.params.iter().cloned())
        .chain(h.metrics.iter().cloned())
        .chain(["feasible".to_string(), "errors".to_string()])
        .map(|c| csv_field(&c))
        .collect();
    out.push_str(&cols.join(","));
    out.push('\n');
    for r in recs {
        let mut row = vec![r["index"].to_string()];
        for p in &h.params {
            row.push(json_cell(&r["params"][p]));
        }
        for m in &h.metrics {
            row.push(json_cell(&r["metrics"][m]));
        }
        row.push(r["feasible"].to_string());
        let errs: Vec<String> = r["errors"]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|e| e.as_str().map(String::from))
                    .collect()
            })
            .unwrap_or_default();
        row.push(csv_field(&errs.join("; ")));
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// Complete lines of a points.jsonl (a truncated last line is dropped),
/// keyed by index.
fn read_points(path: &Path) -> Result<BTreeMap<usize, String>> {
    let mut out = BTreeMap::new();
    let f = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(out),
        Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
    };
    for line in std::io::BufReader::new(f).lines() {
        let line = line.with_context(|| format!("reading {}", path.display()))?;
        // an interrupted write leaves a partial last line: not a point
        let Ok(v) = serde_json::from_str::<serde_json::Value>(&line) else {
            continue;
        };
        let Some(i) = v["index"].as_u64() else {
            continue;
        };
        out.insert(i as usize, line);
    }
    Ok(out)
}

fn read_header(dir: &Path) -> Result<Header> {
    let p = dir.join("study.json");
    let t = std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))?;
    serde_json::from_str(&t).with_context(|| format!("{}: not a gwsus study header", p.display()))
}

/// A study the runner can evaluate.
pub trait Runnable: Sync {
    /// Evaluate the points `indices`, calling `on_done` as each finishes.
    fn run(&self, indices: &[usize], on_done: &(dyn Fn(&PointResult) + Sync)) -> Vec<PointResult>;
}

impl Runnable for Sweep {
    fn run(&self, indices: &[usize], on_done: &(dyn Fn(&PointResult) + Sync)) -> Vec<PointResult> {
        Sweep::run(self, indices, on_done)
    }
}

impl Runnable for gwsus::study::MonteCarlo {
    fn run(&self, indices: &[usize], on_done: &(dyn Fn(&PointResult) + Sync)) -> Vec<PointResult> {
        gwsus::study::MonteCarlo::run(self, indices, on_done)
    }
}

/// Run a study's points (a shard of them, minus those already done with
/// --resume), streaming to points.jsonl, then write the canonical files.
/// Returns the records in index order.
pub fn execute(
    study: &dyn Runnable,
    mut h: Header,
    run: &RunArgs,
) -> Result<Vec<serde_json::Value>> {
    let indices: Vec<usize> = match &run.shard {
        Some(s) => {
            let (k, n) = parse_shard(s)?;
            h.shard = Some(format!("{k}/{n}"));
            (k..h.points).step_by(n).collect()
        }
        None => (0..h.points).collect(),
    };
    let mut done: BTreeMap<usize, String> = BTreeMap::new();
    let stream = match &run.out {
        Some(dir) => {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
            let jl = dir.join("points.jsonl");
            if run.resume {
                if dir.join("study.json").exists() {
                    let old = read_header(dir)?;
                    if old != h {
                        bail!(
                            "--resume: {} holds another study (its study.json differs from this command's); \
                             use another --out or drop --resume",
                            dir.display()
                        );
                    }
                }
                done = read_points(&jl)?;
                done.retain(|i, _| indices.binary_search(i).is_ok());
            }
            // the header first, then the kept points (a partial line is cut)
            std::fs::write(dir.join("study.json"), json_pretty(&h)? + "\n")
                .with_context(|| format!("writing {}", dir.join("study.json").display()))?;
            let mut text = String::new();
            for l in done.values() {
                text.push_str(l);
                text.push('\n');
            }
            std::fs::write(&jl, text).with_context(|| format!("writing {}", jl.display()))?;
            let f = std::fs::OpenOptions::new()
                .append(true)
                .open(&jl)
                .with_context(|| format!("opening {}", jl.display()))?;
            Some(Mutex::new(f))
        }
        None => None,
    };
    let todo: Vec<usize> = indices
        .iter()
        .copied()
        .filter(|i| !done.contains_key(i))
        .collect();
    let bar = if std::io::IsTerminal::is_terminal(&std::io::stderr()) && !todo.is_empty() {
        let b = indicatif::ProgressBar::new(todo.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points, {eta} left")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let failure: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    let on_done = |r: &PointResult| {
        if let Some(f) = &stream {
            let res = record(r, &h.metrics).and_then(|l| {
                let mut f = f.lock().unwrap_or_else(|e| e.into_inner());
                writeln!(f, "{l}")?;
                f.flush()?;
                Ok(())
            });
            if let Err(e) = res {
                failure
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .get_or_insert(e);
            }
        }
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let results = study.run(&todo, &on_done);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if let Some(e) = failure.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(e.context("writing points.jsonl"));
    }
    let mut lines = done;
    for r in &results {
        lines.insert(r.index, record(r, &h.metrics)?);
    }
    let recs = lines
        .values()
        .map(|l| serde_json::from_str(l).context("a points.jsonl line"))
        .collect::<Result<Vec<serde_json::Value>>>()?;
    if let Some(dir) = &run.out {
        finish(dir, &h, &lines, &recs)?;
    }
    Ok(recs)
}

/// Write the canonical files of a finished study (or shard) into `dir`.
pub fn finish(
    dir: &Path,
    h: &Header,
    lines: &BTreeMap<usize, String>,
    recs: &[serde_json::Value],
) -> Result<()> {
    let mut out = OutDir::create(dir, &format!("study-{}", h.command))?
        .stale_numbered("plot-", ".svg")
        .stale_numbered("plot-", ".png");
    out.write("study.json", json_pretty(h)? + "\n")?;
    let mut jl = String::new();
    for l in lines.values() {
        jl.push_str(l);
        jl.push('\n');
    }
    out.write("points.jsonl", jl)?;
    out.write("points.csv", csv(h, recs))?;
    let mut summary = summary(h, recs);
    if h.command == "montecarlo" {
        let stats = mc_statistics(h, recs)?;
        out.write("statistics.json", json_pretty(&stats)? + "\n")?;
        summary.push_str(&super::montecarlo::stats_markdown(&stats));
    }
    out.write("summary.md", summary)?;
    plots(&mut out, h, recs)?;
    out.commit()?;
    Ok(())
}

/// Statistics of a Monte Carlo's records.
pub fn mc_statistics(
    h: &Header,
    recs: &[serde_json::Value],
) -> Result<Vec<gwsus::study::Statistics>> {
    let metrics = h
        .metrics
        .iter()
        .map(|m| gwsus::study::Metric::parse(m))
        .collect::<Result<Vec<_>, _>>()?;
    let pts: Vec<PointResult> = recs
        .iter()
        .map(|r| PointResult {
            index: r["index"].as_u64().unwrap_or(0) as usize,
            params: h
                .params
                .iter()
                .map(|p| {
                    (
                        p.clone(),
                        Value::Number(r["params"][p].as_f64().unwrap_or(f64::NAN)),
                    )
                })
                .collect(),
            metrics: h.metrics.iter().map(|m| r["metrics"][m].as_f64()).collect(),
            feasible: r["feasible"].as_bool().unwrap_or(false),
            errors: Vec::new(),
        })
        .collect();
    Ok(gwsus::study::montecarlo::statistics(
        &metrics, &h.params, &pts,
    ))
}

fn summary(h: &Header, recs: &[serde_json::Value]) -> String {
    let mut s = format!(
        "# gwsus {}: {}\n\n{} of {} points{}; {} feasible, {} with errors.\n\n",
        h.command,
        h.model,
        recs.len(),
        h.points,
        h.shard
            .as_ref()
            .map_or(String::new(), |k| format!(" (shard {k})")),
        recs.iter()
            .filter(|r| r["feasible"].as_bool() == Some(true))
            .count(),
        recs.iter()
            .filter(|r| r["errors"].as_array().is_some_and(|a| !a.is_empty()))
            .count(),
    );
    if !h.constraints.is_empty() {
        s.push_str(&format!("Constraints: {}.\n\n", h.constraints.join(", ")));
    }
    s.push_str("| metric | min | at | max | at |\n| --- | --- | --- | --- | --- |\n");
    for m in &h.metrics {
        let vals: Vec<(f64, &serde_json::Value)> = recs
            .iter()
            .filter_map(|r| r["metrics"][m].as_f64().map(|v| (v, r)))
            .collect();
        let at = |r: &serde_json::Value| -> String {
            h.params
                .iter()
                .map(|p| format!("{p} = {}", r["params"][p]))
                .collect::<Vec<_>>()
                .join(", ")
        };
        match (
            vals.iter().min_by(|a, b| a.0.total_cmp(&b.0)),
            vals.iter().max_by(|a, b| a.0.total_cmp(&b.0)),
        ) {
            (Some(lo), Some(hi)) => s.push_str(&format!(
                "| {m} | {:.6e} | {} | {:.6e} | {} |\n",
                lo.0,
                at(lo.1),
                hi.0,
                at(hi.1)
            )),
            _ => s.push_str(&format!("| {m} | - | - | - | - |\n")),
        }
    }
    s.push('\n');
    s
}

/// Line plots of each metric against the one numeric varied parameter of
/// a 1-D sweep (infeasible points left out when there are constraints).
fn plots(out: &mut OutDir, h: &Header, recs: &[serde_json::Value]) -> Result<()> {
    let varied: usize = h.definition["varied"].as_array().map_or(0, |a| a.len());
    if h.command == "sweep" && varied == 2 && h.definition["grid"] == "product" {
        return heat_maps(out, h, recs);
    }
    if h.command != "sweep" || varied != 1 || recs.len() < 2 {
        return Ok(());
    }
    let p = &h.params[0];
    for (k, m) in h.metrics.iter().enumerate() {
        let pts: Vec<(f64, f64)> = recs
            .iter()
            .filter(|r| h.constraints.is_empty() || r["feasible"].as_bool() == Some(true))
            .filter_map(|r| Some((r["params"][p].as_f64()?, r["metrics"][m].as_f64()?)))
            .collect();
        if pts.len() < 2 {
            continue;
        }
        let pos = |f: fn(&(f64, f64)) -> f64| pts.iter().all(|q| f(q) > 0.0);
        let span = |f: fn(&(f64, f64)) -> f64| {
            let (lo, hi) = pts
                .iter()
                .map(f)
                .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
            hi / lo
        };
        let xs = if pos(|q| q.0) && span(|q| q.0) > 20.0 {
            crate::plot::Scale::Log
        } else {
            crate::plot::Scale::Linear
        };
        let ys = if pos(|q| q.1) && span(|q| q.1) > 20.0 {
            crate::plot::Scale::Log
        } else {
            crate::plot::Scale::Linear
        };
        crate::plot::LogLogPlot::new(format!("{m} against {p}"), format!("{p} (SI)"), m)
            .x_scale(xs)
            .y_scale(ys)
            .series(m.clone(), pts)
            .write_all(out, &format!("plot-{}", k + 1))?;
    }
    Ok(())
}

/// Heat maps with contours of each metric of a 2-D product sweep
/// (`map-K.svg`, `map-K.png`; infeasible points grey when there are
/// constraints).
fn heat_maps(out: &mut OutDir, h: &Header, recs: &[serde_json::Value]) -> Result<()> {
    let (p, q) = (&h.params[0], &h.params[1]);
    let distinct = |k: &String| -> Vec<f64> {
        let mut v: Vec<f64> = recs
            .iter()
            .filter_map(|r| r["params"][k].as_f64())
            .collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let (xs, ys) = (distinct(p), distinct(q));
    if xs.len() < 2 || ys.len() < 2 || xs.len() * ys.len() != recs.len() {
        return Ok(());
    }
    for (k, m) in h.metrics.iter().enumerate() {
        let mut z = vec![vec![None; ys.len()]; xs.len()];
        for r in recs {
            let (Some(a), Some(b)) = (r["params"][p].as_f64(), r["params"][q].as_f64()) else {
                continue;
            };
            let i = xs.iter().position(|x| *x == a).unwrap_or(0);
            let j = ys.iter().position(|y| *y == b).unwrap_or(0);
            let ok = h.constraints.is_empty() || r["feasible"].as_bool() == Some(true);
            z[i][j] = r["metrics"][m].as_f64().filter(|_| ok);
        }
        if z.iter().flatten().all(|v| v.is_none()) {
            continue;
        }
        let g = super::study_plot::Grid2 {
            title: m.clone(),
            x_label: format!("{p} (SI)"),
            y_label: format!("{q} (SI)"),
            x: xs.clone(),
            y: ys.clone(),
            z,
        };
        let (svg, png) = (format!("map-{}.svg", k + 1), format!("map-{}.png", k + 1));
        g.write_svg(&out.path(&svg)?)?;
        g.write_png(&out.path(&png)?)?;
    }
    Ok(())
}

/// Print the points as JSON, or a short table.
pub fn report(h: &Header, recs: &[serde_json::Value], json: bool) -> Result<()> {
    if json {
        let doc = SweepOut {
            model: h.model_ref(),
            points: recs,
            study: h,
        };
        println!("{}", json_pretty_sorted(&doc)?);
        return Ok(());
    }
    let cols: Vec<&String> = h.params.iter().chain(h.metrics.iter()).collect();
    println!(
        "{:>6} {} feasible",
        "index",
        cols.iter()
            .map(|c| format!("{c:>22}"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    let show = |v: &serde_json::Value| -> String {
        match v {
            serde_json::Value::Number(n) => n.as_f64().map_or("-".into(), |x| format!("{x:.6e}")),
            serde_json::Value::String(s) => s.clone(),
            _ => "-".into(),
        }
    };
    for r in recs.iter().take(200) {
        let vals: Vec<String> = h
            .params
            .iter()
            .map(|p| show(&r["params"][p]))
            .chain(h.metrics.iter().map(|m| show(&r["metrics"][m])))
            .map(|s| format!("{s:>22}"))
            .collect();
        println!("{:>6} {} {}", r["index"], vals.join(" "), r["feasible"]);
        if let Some(e) = r["errors"].as_array().filter(|a| !a.is_empty()) {
            for x in e {
                println!("       {}", x.as_str().unwrap_or(""));
            }
        }
    }
    if recs.len() > 200 {
        println!("... {} more points in points.csv", recs.len() - 200);
    }
    Ok(())
}

/// A `[study]` file.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    study: StudySpec,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct StudySpec {
    /// model file, relative to the study file
    model: String,
    #[serde(default)]
    vary: Vec<PathSpec>,
    #[serde(default)]
    derive: Vec<PathExpr>,
    #[serde(default)]
    metrics: Vec<String>,
    #[serde(default)]
    constraints: Vec<String>,
    #[serde(default)]
    set: Vec<String>,
    #[serde(default)]
    grid: Option<Grid>,
    fmax: Option<String>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct PathSpec {
    path: String,
    values: String,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct PathExpr {
    path: String,
    expr: String,
}

fn split_eq<'a>(flag: &str, s: &'a str) -> Result<(&'a str, &'a str)> {
    s.split_once('=')
        .map(|(a, b)| (a.trim(), b.trim()))
        .with_context(|| format!("{flag} {s}: give PATH=..."))
}

/// The model text with the --set overrides applied (schema-checked).
pub fn model_text(path: &Path, sets: &[String]) -> Result<String> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    if super::modes::is_assembly(&text) {
        super::apply_sets::<gwsus::model::assembly::ModelFile>(&text, sets)
    } else {
        super::apply_sets::<gwsus::model::element::ElementFile>(&text, sets)
    }
    .with_context(|| format!("{}", path.display()))
}

/// Run `gwsus sweep`.
pub fn run(mut a: Args) -> Result<()> {
    if let Some(Sub::Merge(m)) = a.sub {
        return merge(m);
    }
    let file = a.common.model.clone().context("give a model file")?;
    let head =
        std::fs::read_to_string(&file).with_context(|| format!("reading {}", file.display()))?;
    let mut model_path = file.clone();
    let mut grid = if a.zip { Grid::Zip } else { Grid::Product };
    if head
        .parse::<toml::Table>()
        .is_ok_and(|t| t.contains_key("study"))
    {
        let s: StudyFile = toml::from_str(&head).with_context(|| format!("{}", file.display()))?;
        let s = s.study;
        model_path = file.parent().unwrap_or(Path::new(".")).join(&s.model);
        let mut vary: Vec<String> = s
            .vary
            .iter()
            .map(|v| format!("{}={}", v.path, v.values))
            .collect();
        vary.append(&mut a.vary);
        a.vary = vary;
        let mut d: Vec<String> = s
            .derive
            .iter()
            .map(|v| format!("{}={}", v.path, v.expr))
            .collect();
        d.append(&mut a.derive);
        a.derive = d;
        let mut m = s.metrics;
        m.append(&mut a.metric);
        a.metric = m;
        let mut c = s.constraints;
        c.append(&mut a.constraint);
        a.constraint = c;
        let mut st = s.set;
        st.append(&mut a.common.set);
        a.common.set = st;
        if let Some(g) = s.grid {
            if !a.zip {
                grid = g;
            }
        }
        if let Some(f) = s.fmax {
            a.fmax = f;
        }
    }
    let text = model_text(&model_path, &a.common.set)?;
    let fmax = super::modes::parse_freq("--fmax", &a.fmax)?;
    let mut b = Sweep::builder(&text).grid(grid).fmax_hz(fmax);
    for v in &a.vary {
        let (p, s) = split_eq("--vary", v)?;
        b = b.vary(p, s);
    }
    for v in &a.derive {
        let (p, s) = split_eq("--derive", v)?;
        b = b.derive(p, s);
    }
    for m in &a.metric {
        b = b.metric(m);
    }
    for c in &a.constraint {
        b = b.constraint(c);
    }
    let sweep = b
        .build()
        .with_context(|| format!("{}", model_path.display()))?;
    let h = Header {
        command: "sweep".into(),
        model: model_path.display().to_string(),
        model_kind: model_kind(&model_path),
        params: sweep.param_names(),
        metrics: a.metric.iter().map(|m| m.trim().to_string()).collect(),
        constraints: a.constraint.clone(),
        points: sweep.len(),
        definition: serde_json::json!({
            "varied": a.vary,
            "derived": a.derive,
            "grid": grid,
            "set": a.common.set,
            "fmax_hz": fmax,
        }),
        shard: None,
    };
    let recs = execute(&sweep, h.clone(), &a.run)?;
    let mut h = h;
    if let Some(s) = &a.run.shard {
        let (k, n) = parse_shard(s)?;
        h.shard = Some(format!("{k}/{n}"));
    }
    report(&h, &recs, a.common.json)
}

/// Run `gwsus sweep merge`.
pub fn merge(a: MergeArgs) -> Result<()> {
    let mut header: Option<Header> = None;
    let mut lines: BTreeMap<usize, String> = BTreeMap::new();
    for d in &a.dirs {
        let mut h = read_header(d)?;
        h.shard = None;
        match &header {
            None => header = Some(h),
            Some(h0) if *h0 != h => bail!(
                "{}: another study than {} (study.json differs); merge shards of one study",
                d.display(),
                a.dirs[0].display()
            ),
            _ => {}
        }
        for (i, l) in read_points(&d.join("points.jsonl"))? {
            if let Some(old) = lines.get(&i) {
                if *old != l {
                    bail!("point {i} differs between shards ({})", d.display());
                }
            }
            lines.insert(i, l);
        }
    }
    let h = header.context("no shard folder")?;
    let missing = (0..h.points).filter(|i| !lines.contains_key(i)).count();
    if missing > 0 {
        bail!(
            "{missing} of {} points are in none of the shards (finish them with --resume on their shard)",
            h.points
        );
    }
    let recs = lines
        .values()
        .map(|l| serde_json::from_str(l).context("a points.jsonl line"))
        .collect::<Result<Vec<serde_json::Value>>>()?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    finish(&a.out, &h, &lines, &recs)?;
    eprintln!("merged {} points into {}", recs.len(), a.out.display());
    Ok(())
}
