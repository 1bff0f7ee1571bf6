//! Design studies on model files: parameter sweeps ([`Sweep`]), tolerance
//! Monte Carlo ([`MonteCarlo`]) and bounded optimisation ([`Optimize`]),
//! evaluating named [`metric`]s of each variant (docs/studies.md); and the
//! thesis's chapter studies regenerated ([`ch4`]: `gwsus study ch4`,
//! docs/study-ch4.md); and the local damping of the test mass with the
//! capacitive sensors and electrostatic actuators ([`damping`], thesis
//! sec. 6.4: `gwsus damping`), a study that closes loops on an assembly's
//! lumped model.
//!
//! A study point is the model text plus a list of `(PATH, VALUE)` overrides,
//! PATH spelled as `--set` spells it ([`crate::model::overrides`]); the
//! point is built into an element problem or an assembly and its metrics
//! are evaluated with the library's own physics (modes, pendulum dilution,
//! fluctuation-dissipation noise, transfer functions, equilibrium stresses).
//! Points are independent: they run in parallel (rayon) and are returned in
//! index order, so results do not depend on the number of threads.
//!
//! ```
//! use gwsus::study::Sweep;
//! let text = "[element]\nload = \"7.5 kg\"\npreset = \"ribbon\"\nmaterial = \"niobium\"\n\
//!             length = \"300 mm\"\nthickness = \"100 um\"\nwidth = \"6 mm\"\n";
//! let sweep = Sweep::builder(text)
//!     .vary("element.thickness", "50 um, 100 um")
//!     .metric("dilution:pendulum-x")
//!     .build()
//!     .unwrap();
//! let points = sweep.run_all();
//! // a thicker ribbon is stiffer: a larger dilution factor
//! assert!(points[1].metrics[0].unwrap() > points[0].metrics[0].unwrap());
//! ```

pub mod ch4;
pub mod damping;
pub mod expr;
pub mod metric;
pub mod montecarlo;
pub mod optimize;
pub mod spec;
pub mod sweep;

pub use metric::{Constraint, Metric};
pub use montecarlo::{MonteCarlo, MonteCarloBuilder, Perturbation, Statistics};
pub use optimize::{Optimize, OptimizeBuilder, OptimizeResult};
pub use spec::{Grid, Value};
pub use sweep::{PointResult, Sweep, SweepBuilder};

use crate::assembly::{Assembly, AssemblyError};
use crate::element::{ElementError, ElementProblem};
use crate::material::MaterialDb;
use crate::model::assembly::ModelFile;
use crate::model::element::ElementFile;
use crate::model::overrides::{self, OverrideError};
use rayon::prelude::*;

/// Errors of studies.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// A study input (parameter spec, metric name, expression,
    /// distribution, constraint) is not valid; `what` names it.
    #[error("{what}: {reason}")]
    Spec {
        /// the input, as written
        what: String,
        /// what is wrong and what would be valid
        reason: String,
    },
    /// An override path cannot be applied.
    #[error(transparent)]
    Override(#[from] OverrideError),
    /// The model (an element problem) is invalid at this point.
    #[error(transparent)]
    Element(#[from] ElementError),
    /// The model (an assembly) is invalid at this point.
    #[error(transparent)]
    Assembly(#[from] AssemblyError),
    /// A metric cannot be evaluated on this model.
    #[error("metric {metric}: {reason}")]
    Metric {
        /// the metric, as written
        metric: String,
        /// why
        reason: String,
    },
}

pub(crate) fn spec_err(what: impl Into<String>, reason: impl Into<String>) -> StudyError {
    StudyError::Spec {
        what: what.into(),
        reason: reason.into(),
    }
}

/// What kind of model file a study runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelKind {
    /// An element-problem file (docs/elements.md).
    Element,
    /// An assembly model with `[[body]]` (docs/model.md).
    Assembly,
}

/// The base model of a study: its text, parsed once.
#[derive(Clone, Debug)]
pub struct Model {
    text: String,
    root: toml::Value,
    kind: ModelKind,
    db: MaterialDb,
}

/// A built study point.
#[derive(Debug)]
pub enum Built {
    /// An element problem.
    Element(ElementProblem),
    /// An assembly, equilibrium solved.
    Assembly(Assembly),
}

/// The canonical (dotted) form of a PATH (`section[2].fibre` ->
/// `section.2.fibre`), as `--set` reads it.
pub fn canonical_path(path: &str) -> Result<String, StudyError> {
    overrides::path_segments(path.trim())
        .map(|s| s.join("."))
        .ok_or_else(|| {
            spec_err(
                format!("parameter {path:?}"),
                "the path is empty, has an empty segment or an unclosed `[`; write it as --set does (element.section[2].fibre.radius)",
            )
        })
}

impl Model {
    /// Parse model text: an assembly if it has `[[body]]`, else an element
    /// problem. The text must build as it is.
    pub fn parse(text: &str) -> Result<Model, StudyError> {
        let table: toml::Table = text
            .parse()
            .map_err(|e| spec_err("model", format!("not valid TOML: {e}")))?;
        let kind = if table.contains_key("body") {
            ModelKind::Assembly
        } else {
            ModelKind::Element
        };
        let m = Model {
            text: text.to_string(),
            root: toml::Value::Table(table),
            kind,
            db: MaterialDb::embedded(),
        };
        m.build(&[])?;
        Ok(m)
    }

    /// The model kind.
    pub fn kind(&self) -> ModelKind {
        self.kind
    }

    /// The model text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The value at `path` in the base model, as an SI number (a number, or
    /// a string with a unit); `None` if absent or not a number.
    pub fn nominal(&self, path: &str) -> Result<Option<f64>, StudyError> {
        let p = canonical_path(path)?;
        Ok(match overrides::get_value(&self.root, &p)? {
            Some(toml::Value::Float(v)) => Some(*v),
            Some(toml::Value::Integer(v)) => Some(*v as f64),
            Some(toml::Value::String(s)) => crate::units::parse_quantity(s).ok().map(|q| q.0),
            _ => None,
        })
    }

    /// Build the model with overrides (canonical paths).
    pub fn build(&self, sets: &[(String, Value)]) -> Result<Built, StudyError> {
        let mut root = self.root.clone();
        let vals: Vec<(String, toml::Value)> =
            sets.iter().map(|(p, v)| (p.clone(), v.to_toml())).collect();
        overrides::apply_values(&mut root, &vals)?;
        let as_text = || -> Vec<(String, String)> {
            sets.iter()
                .map(|(p, v)| (p.clone(), v.to_toml().to_string()))
                .collect()
        };
        match self.kind {
            ModelKind::Element => {
                let f: ElementFile = match root.try_into() {
                    Ok(f) => f,
                    Err(e) => {
                        return Err(
                            match overrides::blame::<ElementFile>(&self.text, &as_text()) {
                                Some(b) => b.into(),
                                None => ElementError::File(e.to_string()).into(),
                            },
                        )
                    }
                };
                Ok(Built::Element(f.problem(&self.db)?))
            }
            ModelKind::Assembly => {
                let f: ModelFile = match root.try_into() {
                    Ok(f) => f,
                    Err(e) => {
                        return Err(
                            match overrides::blame::<ModelFile>(&self.text, &as_text()) {
                                Some(b) => b.into(),
                                None => AssemblyError::Parse(e.to_string()).into(),
                            },
                        )
                    }
                };
                let db = self
                    .db
                    .clone()
                    .with_overrides(&f.material)
                    .map_err(AssemblyError::from)?;
                Ok(Built::Assembly(f.builder()?.materials(db).build()?))
            }
        }
    }
}

/// What every study shares: the model, the metrics, the constraints and
/// the reference design of `db:` metrics.
#[derive(Clone, Debug)]
pub struct Core {
    /// The base model.
    pub model: Model,
    /// The metrics, in output order.
    pub metrics: Vec<Metric>,
    /// Constraints (the feasibility column).
    pub constraints: Vec<Constraint>,
    /// Mode-search limit of the mode metrics, Hz.
    pub fmax_hz: f64,
    /// Metrics of the reference design (for `db:` metrics), in the order
    /// of `metrics` (`None` where a metric has no `db:` or failed there).
    pub reference: Vec<Option<f64>>,
}

impl Core {
    pub(crate) fn new(
        model: Model,
        metrics: Vec<Metric>,
        constraints: Vec<Constraint>,
        fmax_hz: f64,
        reference: Option<&Model>,
    ) -> Result<Core, StudyError> {
        if !(fmax_hz.is_finite() && fmax_hz > 0.0) {
            return Err(spec_err("fmax", format!("{fmax_hz} Hz must be positive")));
        }
        let mut core = Core {
            model,
            metrics,
            constraints,
            fmax_hz,
            reference: Vec::new(),
        };
        if core.metrics.iter().any(|m| m.needs_reference()) {
            let r = reference.unwrap_or(&core.model);
            let built = r.build(&[])?;
            let ev = metric::Evaluator::new(&built, core.fmax_hz, &core.metrics);
            core.reference = core
                .metrics
                .iter()
                .map(|m| {
                    if m.needs_reference() {
                        m.inner().and_then(|i| ev.value(i).ok())
                    } else {
                        None
                    }
                })
                .collect();
        } else {
            core.reference = vec![None; core.metrics.len()];
        }
        Ok(core)
    }

    /// Evaluate one point: build, metrics, constraints. Never fails: a point
    /// that does not build or a metric that cannot be evaluated is `None`
    /// with its error in [`PointResult::errors`].
    pub fn evaluate(&self, index: usize, params: Vec<(String, Value)>) -> PointResult {
        let mut errors = Vec::new();
        let mut metrics = vec![None; self.metrics.len()];
        let mut feasible = false;
        match self.model.build(&params) {
            Err(e) => errors.push(e.to_string()),
            Ok(built) => {
                let all: Vec<Metric> = self
                    .metrics
                    .iter()
                    .cloned()
                    .chain(self.constraints.iter().map(|c| c.metric.clone()))
                    .collect();
                let ev = metric::Evaluator::new(&built, self.fmax_hz, &all);
                let value = |m: &Metric, r: Option<f64>| -> Result<f64, StudyError> {
                    match &m.kind {
                        metric::Kind::Param(p) => params
                            .iter()
                            .find(|(q, _)| q == p)
                            .and_then(|(_, v)| v.as_f64())
                            .or(self.model.nominal(p)?)
                            .ok_or_else(|| StudyError::Metric {
                                metric: m.name.clone(),
                                reason: "no number at this path".into(),
                            }),
                        _ => ev.value_ref(m, r),
                    }
                };
                for (k, m) in self.metrics.iter().enumerate() {
                    match value(m, self.reference[k]) {
                        Ok(v) => metrics[k] = Some(v),
                        Err(e) => errors.push(e.to_string()),
                    }
                }
                feasible = true;
                for c in &self.constraints {
                    match value(&c.metric, None) {
                        Ok(v) => feasible &= c.holds(v),
                        Err(e) => {
                            feasible = false;
                            errors.push(e.to_string())
                        }
                    }
                }
            }
        }
        PointResult {
            index,
            params,
            metrics,
            feasible,
            errors,
        }
    }

    /// Evaluate points in parallel; `on_done` is called (from worker
    /// threads) as each finishes; the result is in the order given.
    pub fn run_points(
        &self,
        points: Vec<(usize, Vec<(String, Value)>)>,
        on_done: &(dyn Fn(&PointResult) + Sync),
    ) -> Vec<PointResult> {
        points
            .into_par_iter()
            .map(|(i, p)| {
                let r = self.evaluate(i, p);
                on_done(&r);
                r
            })
            .collect()
    }
}

#[cfg(test)]
mod tests;
