//! Bounded, derivative-free optimisation of a metric over model values
//! (argmin): Brent's method for one variable (argmin's `BrentOpt`), Nelder-Mead
//! for several (argmin's `NelderMead` on the box, a point outside the box
//! evaluated at its projection plus a penalty growing with the distance).
//! Constraints are penalties: a point that violates one costs
//! `|objective| + 1` times `1e6 (1 + violation)` more; a point whose model or
//! objective cannot be evaluated costs 1e300. Every evaluation is kept, in
//! order, as the history (a sweep-like table).

use super::expr::Expr;
use super::spec::{parse_bounds, Value};
use super::sweep::PointResult;
use super::{canonical_path, spec_err, Constraint, Core, Metric, Model, StudyError};
use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::brent::BrentOpt;
use argmin::solver::neldermead::NelderMead;
use std::sync::Mutex;

/// An optimisation (build it with [`Optimize::builder`]).
#[derive(Clone, Debug)]
pub struct Optimize {
    core: Core,
    vars: Vec<(String, f64, f64)>,
    derived: Vec<(String, Expr, String)>,
    maximize: bool,
    x_tol: f64,
    max_evals: u64,
}

/// Builder of an [`Optimize`].
#[derive(Clone, Debug)]
pub struct OptimizeBuilder {
    text: String,
    vars: Vec<(String, String)>,
    derived: Vec<(String, String)>,
    objective: Option<(String, bool)>,
    constraints: Vec<String>,
    fmax_hz: f64,
    x_tol: f64,
    max_evals: u64,
}

/// The outcome of an optimisation.
#[derive(Clone, Debug, PartialEq)]
pub struct OptimizeResult {
    /// The best point found (its parameters and metrics; the objective is
    /// metric 0).
    pub best: PointResult,
    /// Every evaluation, in order (index = evaluation number).
    pub history: Vec<PointResult>,
    /// Whether the best point satisfies every constraint.
    pub feasible: bool,
}

struct Fun<'a>(&'a (dyn Fn(&[f64]) -> f64 + Sync));

impl CostFunction for Fun<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok((self.0)(p))
    }
}

struct Fun1<'a>(&'a (dyn Fn(&[f64]) -> f64 + Sync));

impl CostFunction for Fun1<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, p: &f64) -> Result<f64, ArgminError> {
        Ok((self.0)(&[*p]))
    }
}

/// Minimise `f` on the box `bounds` (lower, upper per variable): Brent's
/// method (argmin `BrentOpt`, tolerance `x_tol |x| + x_tol (HI - LO)`) for
/// one variable, Nelder-Mead (argmin, started from the box centre with
/// steps of a quarter of each side, a point outside the box evaluated at
/// its projection plus `(|f| + 1) 1e3 d`, d the relative distance outside)
/// for several. Returns the best point (inside the box) and its value.
pub fn minimize_box(
    f: &(dyn Fn(&[f64]) -> f64 + Sync),
    bounds: &[(f64, f64)],
    x_tol: f64,
    max_iters: u64,
) -> Result<(Vec<f64>, f64), StudyError> {
    let fail = |e: ArgminError| spec_err("optimize", e.to_string());
    if bounds.is_empty()
        || bounds
            .iter()
            .any(|(l, h)| l.partial_cmp(h) != Some(std::cmp::Ordering::Less))
    {
        return Err(spec_err(
            "optimize",
            "give bounds LO < HI for every variable",
        ));
    }
    if bounds.len() == 1 {
        let (lo, hi) = bounds[0];
        let solver = BrentOpt::new(lo, hi).set_tolerance(x_tol, x_tol * (hi - lo));
        let res = Executor::new(Fun1(f), solver)
            .configure(|s| s.max_iters(max_iters))
            .run()
            .map_err(fail)?;
        let st = res.state();
        let x = *st
            .get_best_param()
            .ok_or_else(|| spec_err("optimize", "no best point"))?;
        return Ok((vec![x], st.get_best_cost()));
    }
    let proj = |x: &[f64]| -> f64 {
        let mut out = 0.0;
        let c: Vec<f64> = x
            .iter()
            .zip(bounds)
            .map(|(&v, &(lo, hi))| {
                let c = v.clamp(lo, hi);
                out += (v - c).abs() / (hi - lo);
                c
            })
            .collect();
        let v = f(&c);
        if out > 0.0 {
            v + (v.abs() + 1.0) * 1e3 * out
        } else {
            v
        }
    };
    let n = bounds.len();
    let x0: Vec<f64> = bounds.iter().map(|(l, h)| 0.5 * (l + h)).collect();
    let mut simplex = vec![x0.clone()];
    for k in 0..n {
        let mut x = x0.clone();
        x[k] += 0.25 * (bounds[k].1 - bounds[k].0);
        simplex.push(x);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-15)
        .map_err(fail)?;
    let res = Executor::new(Fun(&proj), solver)
        .configure(|s| s.max_iters(max_iters))
        .run()
        .map_err(fail)?;
    let st = res.state();
    let x: Vec<f64> = st
        .get_best_param()
        .ok_or_else(|| spec_err("optimize", "no best point"))?
        .iter()
        .zip(bounds)
        .map(|(&v, &(lo, hi))| v.clamp(lo, hi))
        .collect();
    Ok((x, st.get_best_cost()))
}

impl Optimize {
    /// An optimisation on model `text`.
    pub fn builder(text: &str) -> OptimizeBuilder {
        OptimizeBuilder {
            text: text.to_string(),
            vars: Vec::new(),
            derived: Vec::new(),
            objective: None,
            constraints: Vec::new(),
            fmax_hz: 5000.0,
            x_tol: 1e-10,
            max_evals: 500,
        }
    }

    /// The shared study data (metric 0 is the objective).
    pub fn core(&self) -> &Core {
        &self.core
    }

    /// The variables (path, lower, upper), SI.
    pub fn variables(&self) -> &[(String, f64, f64)] {
        &self.vars
    }

    /// Whether the objective is maximised.
    pub fn maximize(&self) -> bool {
        self.maximize
    }

    fn violation(&self, r: &PointResult) -> f64 {
        // re-evaluating the constraint metrics would cost a model build;
        // the metrics of the constraints are appended after the objective
        // by the builder, so read them from the point
        let n = self.core.metrics.len() - self.core.constraints.len();
        self.core
            .constraints
            .iter()
            .enumerate()
            .map(|(k, c)| match r.metrics.get(n + k).copied().flatten() {
                Some(v) => c.violation(v),
                None => 1.0,
            })
            .sum()
    }

    /// The penalised cost of one evaluated point (see the module doc).
    fn cost(&self, r: &PointResult) -> f64 {
        match r.metrics[0] {
            None => 1e300,
            Some(v) => {
                let f = if self.maximize { -v } else { v };
                if r.feasible {
                    f
                } else {
                    f + (f.abs() + 1.0) * 1e6 * (1.0 + self.violation(r))
                }
            }
        }
    }

    /// Run the optimiser.
    pub fn run(&self) -> Result<OptimizeResult, StudyError> {
        let history: Mutex<Vec<PointResult>> = Mutex::new(Vec::new());
        let f = |x: &[f64]| -> f64 {
            let mut params: Vec<(String, Value)> = self
                .vars
                .iter()
                .zip(x)
                .map(|((p, _, _), &v)| (p.clone(), Value::Number(v)))
                .collect();
            let mut bad = None;
            for (p, e, t) in &self.derived {
                match e.eval(&|n| super::sweep::lookup(&params, n)) {
                    Ok(v) => params.push((p.clone(), Value::Number(v))),
                    Err(r) => bad = Some(format!("--derive {p}={t}: {r}")),
                }
            }
            let mut h = history.lock().unwrap_or_else(|e| e.into_inner());
            let mut r = self.core.evaluate(h.len(), params);
            if let Some(b) = bad {
                r.metrics.iter_mut().for_each(|m| *m = None);
                r.errors.push(b);
            }
            let c = self.cost(&r);
            h.push(r);
            c
        };
        let bounds: Vec<(f64, f64)> = self.vars.iter().map(|(_, l, h)| (*l, *h)).collect();
        minimize_box(&f, &bounds, self.x_tol, self.max_evals)?;
        let history = history.into_inner().unwrap_or_else(|e| e.into_inner());
        // the best evaluated point: feasible first, then by objective
        let best = history
            .iter()
            .min_by(|a, b| self.cost(a).total_cmp(&self.cost(b)))
            .cloned()
            .ok_or_else(|| spec_err("optimize", "no evaluation"))?;
        Ok(OptimizeResult {
            feasible: best.feasible,
            best,
            history,
        })
    }
}

impl OptimizeBuilder {
    /// A variable `path` in the bounds `LO:HI` (units allowed).
    pub fn vary(mut self, path: &str, bounds: &str) -> Self {
        self.vars.push((path.to_string(), bounds.to_string()));
        self
    }
    /// Set `path` at every evaluation to an expression of the variables
    /// (see [`super::expr`]).
    pub fn derive(mut self, path: &str, expr: &str) -> Self {
        self.derived.push((path.to_string(), expr.to_string()));
        self
    }
    /// Minimise a metric.
    pub fn minimize(mut self, metric: &str) -> Self {
        self.objective = Some((metric.to_string(), false));
        self
    }
    /// Maximise a metric.
    pub fn maximize(mut self, metric: &str) -> Self {
        self.objective = Some((metric.to_string(), true));
        self
    }
    /// A constraint (`safety_factor>=2`).
    pub fn subject_to(mut self, c: &str) -> Self {
        self.constraints.push(c.to_string());
        self
    }
    /// Mode-search limit, Hz.
    pub fn fmax_hz(mut self, f: f64) -> Self {
        self.fmax_hz = f;
        self
    }
    /// Relative tolerance on the variables (default 1e-10; Brent's
    /// tolerance is `x_tol |x| + x_tol (HI - LO)`).
    pub fn x_tol(mut self, t: f64) -> Self {
        self.x_tol = t;
        self
    }
    /// Most iterations (default 500).
    pub fn max_evals(mut self, n: u64) -> Self {
        self.max_evals = n;
        self
    }

    /// Check and build.
    pub fn build(self) -> Result<Optimize, StudyError> {
        let model = Model::parse(&self.text)?;
        if self.vars.is_empty() {
            return Err(spec_err("--vary", "give at least one variable PATH=LO:HI"));
        }
        let mut vars = Vec::new();
        for (p, b) in &self.vars {
            let c = canonical_path(p)?;
            let (lo, hi) = parse_bounds(p, b)?;
            vars.push((c, lo, hi));
        }
        let mut derived = Vec::new();
        for (p, t) in &self.derived {
            derived.push((canonical_path(p)?, Expr::parse(t)?, t.clone()));
        }
        let (obj, maximize) = self
            .objective
            .ok_or_else(|| spec_err("--minimize", "give the metric to minimise (or --maximize)"))?;
        let constraints = self
            .constraints
            .iter()
            .map(|c| Constraint::parse(c))
            .collect::<Result<Vec<_>, _>>()?;
        // metric 0 the objective, then the constraints' metrics (for the
        // penalty's size)
        let mut metrics = vec![Metric::parse(&obj)?];
        metrics.extend(constraints.iter().map(|c| c.metric.clone()));
        if !(self.x_tol > 0.0 && self.x_tol < 0.1) {
            return Err(spec_err(
                "x_tol",
                format!("{}: give 0 < x_tol < 0.1", self.x_tol),
            ));
        }
        let core = Core::new(model, metrics, constraints, self.fmax_hz, None)?;
        let o = Optimize {
            core,
            vars,
            derived,
            maximize,
            x_tol: self.x_tol,
            max_evals: self.max_evals,
        };
        // the expressions name existing variables
        let probe: Vec<(String, Value)> = o
            .vars
            .iter()
            .map(|(p, l, _)| (p.clone(), Value::Number(*l)))
            .collect();
        for (p, e, t) in &o.derived {
            e.eval(&|n| super::sweep::lookup(&probe, n))
                .map_err(|r| spec_err(format!("--derive {p}={t}"), r))?;
        }
        Ok(o)
    }
}
