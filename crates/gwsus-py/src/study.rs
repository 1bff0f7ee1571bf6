//! Tolerance Monte Carlo and bounded optimisation from Python (`gwsus
//! montecarlo`, `gwsus optimize`; docs/studies.md). The Python functions
//! `gwsus.montecarlo` and `gwsus.optimize` (python/gwsus/studies.py) build
//! tables from these and distribute Monte Carlo samples over Dask.

use crate::common::{points_from_py, points_to_py, run_msg, to_py, Msg};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A tolerance Monte Carlo (the Rust `study::MonteCarlo`, as `gwsus
/// montecarlo`): the model text (an element problem or an assembly),
/// `perturb` PATH -> DIST (`normal(MEAN, SD)`, `uniform(LO, HI)`,
/// `truncnormal(MEAN, SD, LO, HI)`, added to the file's value; `%` on
/// every number for relative), `metrics`, `derive` PATH -> EXPR,
/// `constraints`, `samples`, `seed` (sample s depends on (seed, s) only,
/// so any split of the samples gives the same numbers), `fmax_hz` the mode
/// metrics' search limit (default 5 kHz).
#[pyclass(frozen, module = "gwsus")]
struct MonteCarlo(gwsus::study::MonteCarlo);

#[pymethods]
impl MonteCarlo {
    #[new]
    #[pyo3(signature = (text, perturb, metrics, *, derive=Vec::new(), constraints=Vec::new(), samples=100, seed=0, fmax_hz=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        text: &str,
        perturb: Vec<(String, String)>,
        metrics: Vec<String>,
        derive: Vec<(String, String)>,
        constraints: Vec<String>,
        samples: usize,
        seed: u64,
        fmax_hz: Option<f64>,
    ) -> PyResult<Self> {
        let mut b = gwsus::study::MonteCarlo::builder(text)
            .samples(samples)
            .seed(seed);
        if let Some(f) = fmax_hz {
            b = b.fmax_hz(f);
        }
        for (p, d) in &perturb {
            b = b.perturb(p.trim(), d.trim());
        }
        for (p, e) in &derive {
            b = b.derive(p.trim(), e.trim());
        }
        for m in &metrics {
            b = b.metric(m);
        }
        for c in &constraints {
            b = b.constraint(c);
        }
        run_msg(py, move || b.build().map(MonteCarlo).map_err(Msg::new))
    }

    /// Number of samples.
    fn __len__(&self) -> usize {
        self.0.len()
    }

    /// The perturbed (then derived) parameter paths.
    #[getter]
    fn param_names(&self) -> Vec<String> {
        self.0.param_names()
    }

    /// Metric names, in order.
    #[getter]
    fn metric_names(&self) -> Vec<String> {
        self.0
            .core()
            .metrics
            .iter()
            .map(|m| m.name.clone())
            .collect()
    }

    /// Evaluate the samples `indices` (default: all), in parallel without
    /// the GIL: a list of dicts as `Sweep.run`'s (`gwsus montecarlo
    /// --json`'s `points`).
    #[pyo3(signature = (indices=None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        indices: Option<Vec<usize>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.0.len();
        let idx = indices.unwrap_or_else(|| (0..n).collect());
        if let Some(&bad) = idx.iter().find(|&&i| i >= n) {
            return Err(Msg::field(
                "indices",
                format!(
                    "indices: {bad} is not a sample of this Monte Carlo (0 to {})",
                    n.saturating_sub(1)
                ),
            )
            .into_pyerr(py));
        }
        let points = run_msg(py, || Ok(self.0.run(&idx, &|_| {})))?;
        Ok(points_to_py(py, &points, &self.metric_names())?.into_any())
    }

    /// The indices of shard `k` of `n` (every n-th sample from k).
    fn shard(&self, py: Python<'_>, k: usize, n: usize) -> PyResult<Vec<usize>> {
        run_msg(py, || self.0.shard(k, n).map_err(Msg::new))
    }

    /// The statistics of `points` (`run`'s dicts, from anywhere): per
    /// metric the count, mean, std, min, max, percentiles, a 20-bin
    /// histogram and the Spearman rank correlation with each parameter, as
    /// `gwsus montecarlo --json`'s `statistics`.
    fn statistics<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let pts = points_from_py(points, &self.param_names(), &self.metric_names())?;
        let stats = run_msg(py, || Ok(self.0.statistics(&pts)))?;
        to_py(py, &stats)
    }
}

/// A bounded derivative-free optimisation (the Rust `study::Optimize`, as
/// `gwsus optimize`): `vary` PATH -> "LO:HI" (one variable: Brent's
/// method, several: Nelder-Mead), `minimize` or `maximize` a metric,
/// `subject_to` constraints (`METRIC>=X`), `derive` PATH -> EXPR,
/// `x_tol` the relative tolerance on the variables, `max_evals`.
#[pyclass(frozen, module = "gwsus")]
struct Optimize {
    opt: gwsus::study::Optimize,
    metric_names: Vec<String>,
}

#[pymethods]
impl Optimize {
    #[new]
    #[pyo3(signature = (text, vary, *, minimize=None, maximize=None, subject_to=Vec::new(), derive=Vec::new(), fmax_hz=None, x_tol=1e-10, max_evals=500))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        text: &str,
        vary: Vec<(String, String)>,
        minimize: Option<String>,
        maximize: Option<String>,
        subject_to: Vec<String>,
        derive: Vec<(String, String)>,
        fmax_hz: Option<f64>,
        x_tol: f64,
        max_evals: u64,
    ) -> PyResult<Self> {
        let mut b = gwsus::study::Optimize::builder(text)
            .x_tol(x_tol)
            .max_evals(max_evals);
        if let Some(f) = fmax_hz {
            b = b.fmax_hz(f);
        }
        for (p, s) in &vary {
            b = b.vary(p.trim(), s.trim());
        }
        for (p, e) in &derive {
            b = b.derive(p.trim(), e.trim());
        }
        let objective = match (&minimize, &maximize) {
            (Some(m), None) => {
                b = b.minimize(m);
                m.clone()
            }
            (None, Some(m)) => {
                b = b.maximize(m);
                m.clone()
            }
            _ => {
                return Err(
                    Msg::new("give minimize=METRIC or maximize=METRIC (one of them)")
                        .into_pyerr(py),
                )
            }
        };
        for c in &subject_to {
            b = b.subject_to(c);
        }
        let opt = run_msg(py, move || b.build().map_err(Msg::new))?;
        let metric_names = std::iter::once(objective.trim().to_string())
            .chain(opt.core().constraints.iter().map(|c| c.metric.name.clone()))
            .collect();
        Ok(Optimize { opt, metric_names })
    }

    /// The metrics of each evaluation: the objective, then each
    /// constraint's.
    #[getter]
    fn metric_names(&self) -> Vec<String> {
        self.metric_names.clone()
    }

    /// The variables (path, lower bound, upper bound), SI.
    #[getter]
    fn variables(&self) -> Vec<(String, f64, f64)> {
        self.opt.variables().to_vec()
    }

    /// Run the optimisation without the GIL: a dict with `best` (the best
    /// evaluated point, a dict as `Sweep.run`'s), `feasible` and `history`
    /// (every evaluation in order), as `gwsus optimize --json`.
    fn run<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = run_msg(py, || self.opt.run().map_err(Msg::new))?;
        let d = PyDict::new(py);
        let best = points_to_py(py, std::slice::from_ref(&r.best), &self.metric_names)?;
        d.set_item("best", best.get_item(0)?)?;
        d.set_item("feasible", r.feasible)?;
        d.set_item("history", points_to_py(py, &r.history, &self.metric_names)?)?;
        Ok(d)
    }
}

/// Register the study bindings.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<MonteCarlo>()?;
    m.add_class::<Optimize>()
}
