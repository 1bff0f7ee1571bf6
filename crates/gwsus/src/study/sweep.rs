//! Parameter sweeps: varied parameters on a product or zipped grid, derived
//! parameters as expressions of the others, metrics at every point.

use super::expr::Expr;
use super::spec::{parse_values, Grid, Value};
use super::{canonical_path, spec_err, Constraint, Core, Metric, Model, StudyError};
use serde::{Deserialize, Serialize};

/// The result of one study point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PointResult {
    /// Index of the point in the study (0-based).
    pub index: usize,
    /// The parameter values of the point (varied then derived), SI.
    pub params: Vec<(String, Value)>,
    /// The metric values, in the study's order (`None`: not available at
    /// this point, see `errors`).
    pub metrics: Vec<Option<f64>>,
    /// Whether every constraint holds.
    pub feasible: bool,
    /// Why the model or a metric could not be evaluated.
    pub errors: Vec<String>,
}

#[derive(Clone, Debug)]
struct Derived {
    path: String,
    expr: Expr,
    text: String,
}

/// A parameter sweep (build it with [`Sweep::builder`]).
#[derive(Clone, Debug)]
pub struct Sweep {
    core: Core,
    varied: Vec<(String, Vec<Value>)>,
    derived: Vec<Derived>,
    grid: Grid,
    len: usize,
}

/// Builder of a [`Sweep`]; errors are reported by [`SweepBuilder::build`].
#[derive(Clone, Debug)]
pub struct SweepBuilder {
    text: String,
    varied: Vec<(String, String)>,
    derived: Vec<(String, String)>,
    metrics: Vec<String>,
    constraints: Vec<String>,
    grid: Grid,
    fmax_hz: f64,
    reference: Option<String>,
}

impl Sweep {
    /// A sweep of the model `text` (an element-problem file or an assembly
    /// model).
    pub fn builder(text: &str) -> SweepBuilder {
        SweepBuilder {
            text: text.to_string(),
            varied: Vec::new(),
            derived: Vec::new(),
            metrics: Vec::new(),
            constraints: Vec::new(),
            grid: Grid::Product,
            fmax_hz: 5000.0,
            reference: None,
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the sweep has no point.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The shared study data (model, metrics, constraints).
    pub fn core(&self) -> &Core {
        &self.core
    }

    /// Names of the parameters (varied then derived), canonical paths.
    pub fn param_names(&self) -> Vec<String> {
        self.varied
            .iter()
            .map(|v| v.0.clone())
            .chain(self.derived.iter().map(|d| d.path.clone()))
            .collect()
    }

    /// The varied parameters and their values.
    pub fn varied(&self) -> &[(String, Vec<Value>)] {
        &self.varied
    }

    /// The grid.
    pub fn grid(&self) -> Grid {
        self.grid
    }

    /// The derived parameters as (path, expression text).
    pub fn derived(&self) -> Vec<(String, String)> {
        self.derived
            .iter()
            .map(|d| (d.path.clone(), d.text.clone()))
            .collect()
    }

    /// The parameter values of point `i` (varied, then derived).
    pub fn point(&self, i: usize) -> Result<Vec<(String, Value)>, StudyError> {
        if i >= self.len {
            return Err(spec_err(
                "point",
                format!(
                    "{i} is beyond the last point {}",
                    self.len.saturating_sub(1)
                ),
            ));
        }
        let mut out: Vec<(String, Value)> = Vec::new();
        match self.grid {
            Grid::Zip => {
                for (p, v) in &self.varied {
                    out.push((p.clone(), v[i].clone()));
                }
            }
            Grid::Product => {
                let mut rest = i;
                let mut idx = vec![0; self.varied.len()];
                for (k, (_, v)) in self.varied.iter().enumerate().rev() {
                    idx[k] = rest % v.len();
                    rest /= v.len();
                }
                for (k, (p, v)) in self.varied.iter().enumerate() {
                    out.push((p.clone(), v[idx[k]].clone()));
                }
            }
        }
        for d in &self.derived {
            let v = d
                .expr
                .eval(&|n| lookup(&out, n))
                .map_err(|r| spec_err(format!("--derive {}={}", d.path, d.text), r))?;
            if !v.is_finite() {
                return Err(spec_err(
                    format!("--derive {}={}", d.path, d.text),
                    format!("gives {v} at point {i}"),
                ));
            }
            out.push((d.path.clone(), Value::Number(v)));
        }
        Ok(out)
    }

    /// Evaluate point `i`.
    pub fn evaluate(&self, i: usize) -> PointResult {
        evaluate_point(&self.core, i, self.point(i))
    }

    /// Evaluate the points `indices` in parallel; `on_done` is called as
    /// each finishes (from worker threads: for streaming output). The
    /// results are in the order of `indices`.
    pub fn run(
        &self,
        indices: &[usize],
        on_done: &(dyn Fn(&PointResult) + Sync),
    ) -> Vec<PointResult> {
        run_points(indices, &|i| self.evaluate(i), on_done)
    }

    /// Every point, in order.
    pub fn run_all(&self) -> Vec<PointResult> {
        let idx: Vec<usize> = (0..self.len).collect();
        self.run(&idx, &|_| {})
    }

    /// The indices of shard `k` of `n` (0-based k): every n-th point from k.
    pub fn shard(&self, k: usize, n: usize) -> Result<Vec<usize>, StudyError> {
        shard_indices(self.len, k, n)
    }
}

/// Point `i` evaluated from its parameters, or recorded with the error that
/// kept it from being made (shared by sweeps and Monte Carlo).
pub(crate) fn evaluate_point(
    core: &Core,
    i: usize,
    params: Result<Vec<(String, Value)>, StudyError>,
) -> PointResult {
    match params {
        Ok(p) => core.evaluate(i, p),
        Err(e) => PointResult {
            index: i,
            params: Vec::new(),
            metrics: vec![None; core.metrics.len()],
            feasible: false,
            errors: vec![e.to_string()],
        },
    }
}

/// `eval` over `indices` in parallel (rayon), results in the order of
/// `indices` whatever the thread count; `on_done` as each finishes.
pub(crate) fn run_points(
    indices: &[usize],
    eval: &(dyn Fn(usize) -> PointResult + Sync),
    on_done: &(dyn Fn(&PointResult) + Sync),
) -> Vec<PointResult> {
    use rayon::prelude::*;
    indices
        .par_iter()
        .map(|&i| {
            let r = eval(i);
            on_done(&r);
            r
        })
        .collect()
}

/// The indices of shard `k` of `n` among `len` points.
pub fn shard_indices(len: usize, k: usize, n: usize) -> Result<Vec<usize>, StudyError> {
    if n == 0 || k >= n {
        return Err(spec_err(
            "--shard",
            format!("{k}/{n}: give K/N with N >= 1 and 0 <= K < N"),
        ));
    }
    Ok((k..len).step_by(n).collect())
}

/// A parameter value by full path or a unique ending of it (`flexure_length`,
/// `section[1].length`).
pub(crate) fn lookup(params: &[(String, Value)], name: &str) -> Option<f64> {
    let canon = canonical_path(name).ok()?;
    if let Some((_, v)) = params.iter().find(|(p, _)| *p == canon) {
        return v.as_f64();
    }
    let hits: Vec<&Value> = params
        .iter()
        .filter(|(p, _)| p.ends_with(&format!(".{canon}")))
        .map(|(_, v)| v)
        .collect();
    match hits.as_slice() {
        [v] => v.as_f64(),
        _ => None,
    }
}

impl SweepBuilder {
    /// Vary `path` over the values of `spec` (see [`super::spec`]).
    pub fn vary(mut self, path: &str, spec: &str) -> Self {
        self.varied.push((path.to_string(), spec.to_string()));
        self
    }
    /// Set `path` at every point to an expression of the other parameters
    /// (see [`super::expr`]).
    pub fn derive(mut self, path: &str, expr: &str) -> Self {
        self.derived.push((path.to_string(), expr.to_string()));
        self
    }
    /// Add a metric by name (see [`super::metric`]).
    pub fn metric(mut self, name: &str) -> Self {
        self.metrics.push(name.to_string());
        self
    }
    /// Add a constraint (`safety_factor>=2`).
    pub fn constraint(mut self, text: &str) -> Self {
        self.constraints.push(text.to_string());
        self
    }
    /// Product (default) or zipped grid.
    pub fn grid(mut self, g: Grid) -> Self {
        self.grid = g;
        self
    }
    /// Mode-search limit of the mode metrics, Hz (default 5 kHz).
    pub fn fmax_hz(mut self, f: f64) -> Self {
        self.fmax_hz = f;
        self
    }
    /// The reference design of `db:` metrics (default: the base model).
    pub fn reference(mut self, text: &str) -> Self {
        self.reference = Some(text.to_string());
        self
    }

    /// Check everything and build the sweep.
    pub fn build(self) -> Result<Sweep, StudyError> {
        let model = Model::parse(&self.text)?;
        let mut varied = Vec::new();
        for (p, s) in &self.varied {
            let c = canonical_path(p)?;
            if varied.iter().any(|(q, _): &(String, Vec<Value>)| *q == c) {
                return Err(spec_err(format!("--vary {p}"), "given twice"));
            }
            varied.push((c, parse_values(p, s)?));
        }
        let mut derived: Vec<Derived> = Vec::new();
        for (p, t) in &self.derived {
            let c = canonical_path(p)?;
            if varied.iter().any(|(q, _)| *q == c) || derived.iter().any(|d| d.path == c) {
                return Err(spec_err(format!("--derive {p}"), "already a parameter"));
            }
            let expr = Expr::parse(t)?;
            derived.push(Derived {
                path: c,
                expr,
                text: t.clone(),
            });
        }
        let len = match self.grid {
            Grid::Product => varied.iter().map(|v| v.1.len()).product(),
            Grid::Zip => {
                let n = varied.first().map_or(1, |v| v.1.len());
                if let Some((p, v)) = varied.iter().find(|v| v.1.len() != n) {
                    return Err(spec_err(
                        format!("--vary {p}"),
                        format!(
                            "a zipped grid needs lists of one length: {} values here, {n} in the first",
                            v.len()
                        ),
                    ));
                }
                n
            }
        };
        if self.metrics.is_empty() {
            return Err(spec_err("--metric", "give at least one metric"));
        }
        let metrics = self
            .metrics
            .iter()
            .map(|m| Metric::parse(m))
            .collect::<Result<Vec<_>, _>>()?;
        let constraints = self
            .constraints
            .iter()
            .map(|c| Constraint::parse(c))
            .collect::<Result<Vec<_>, _>>()?;
        let reference = match &self.reference {
            Some(t) => Some(Model::parse(t)?),
            None => None,
        };
        let core = Core::new(
            model,
            metrics,
            constraints,
            self.fmax_hz,
            reference.as_ref(),
        )?;
        let s = Sweep {
            core,
            varied,
            derived,
            grid: self.grid,
            len,
        };
        // the derived expressions name existing parameters
        if s.len > 0 {
            s.point(0)?;
        }
        Ok(s)
    }
}
