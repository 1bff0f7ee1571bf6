//! Helpers shared by the problem bindings (element.rs, materials.rs,
//! electrostatic.rs, study.rs): library calls without the GIL whose errors
//! are messages (the CLI's text), model files with `set` overrides, and
//! study points as Python dicts.

use crate::{run, ModelError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::path::PathBuf;

/// A failed library call: the message the CLI prints and, when the
/// library names it, the model field at fault.
pub(crate) struct Msg {
    pub(crate) text: String,
    pub(crate) field: Option<String>,
}

impl Msg {
    /// A message without a field.
    pub(crate) fn new(text: impl std::fmt::Display) -> Self {
        Msg {
            text: text.to_string(),
            field: None,
        }
    }

    /// A message naming `field`.
    pub(crate) fn field(field: &str, text: impl std::fmt::Display) -> Self {
        Msg {
            text: text.to_string(),
            field: Some(field.to_string()),
        }
    }

    /// The same error with `prefix: ` in front of its message (the file).
    pub(crate) fn context(self, prefix: &str) -> Self {
        Msg {
            text: format!("{prefix}: {}", self.text),
            field: self.field,
        }
    }

    /// As a `gwsus.ModelError` with its `field` attribute.
    pub(crate) fn into_pyerr(self, py: Python<'_>) -> PyErr {
        let err = ModelError::new_err(self.text);
        let _ = err.value(py).setattr("field", self.field);
        err
    }
}

/// Run `f` without the GIL, a panic raising `gwsus.InternalError` and a
/// [`Msg`] a `gwsus.ModelError`.
pub(crate) fn run_msg<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, Msg> + Send,
) -> PyResult<T> {
    run(py, move || Ok(f()))?.map_err(|m| m.into_pyerr(py))
}

/// A model given as a path (str without a newline, or os.PathLike) or as
/// text (a str with a newline): `(text, name, dir)` with `name` the path
/// as given (None for text) and `dir` the folder relative files are read
/// from (the file's, or the working directory for text).
pub(crate) fn model_source(
    path_or_text: &Bound<'_, PyAny>,
) -> PyResult<(String, Option<String>, PathBuf)> {
    if let Ok(s) = path_or_text.cast::<PyString>() {
        let s = s.to_cow()?.to_string();
        if s.contains('\n') {
            return Ok((s, None, PathBuf::from(".")));
        }
    }
    let path: PathBuf = path_or_text.extract()?;
    let name = path.display().to_string();
    // a missing file is FileNotFoundError, as for Assembly.from_toml
    let text = std::fs::read_to_string(&path)?;
    let dir = path
        .parent()
        .map(|p| p.to_path_buf())
        .unwrap_or_else(|| PathBuf::from("."));
    Ok((text, Some(name), dir))
}

/// The CLI's refusal of a result with a non-finite number (JSON would
/// write it as null): the same message, naming its key path.
pub(crate) fn finite<T: serde::Serialize + ?Sized>(v: &T) -> Result<(), Msg> {
    gwsus::report::finite::check_finite(v).map_err(Msg::new)
}

/// `set` overrides {PATH: VALUE} as the CLI's `--set PATH=VALUE` strings.
pub(crate) fn set_args(set: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<String>> {
    let mut out = Vec::new();
    if let Some(d) = set {
        for (k, v) in d.iter() {
            out.push(format!(
                "{}={}",
                k.extract::<String>()?,
                crate::set_value(&v)?
            ));
        }
    }
    Ok(out)
}

/// Model text of schema `T` with `sets` applied (the CLI's
/// `read_with_sets`), errors prefixed with `name`.
pub(crate) fn apply_sets<T: serde::de::DeserializeOwned>(
    text: &str,
    sets: &[String],
    name: Option<&str>,
) -> Result<String, Msg> {
    gwsus::model::overrides::apply_checked::<T>(text, sets).map_err(|e| {
        let m = Msg::new(e);
        match name {
            Some(n) => m.context(n),
            None => m,
        }
    })
}

/// A `serde::Serialize` value as plain Python objects (through JSON).
pub(crate) fn to_py<'py>(
    py: Python<'py>,
    v: &impl serde::Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    crate::to_python(py, v)
}

/// A study value as a Python number or str.
fn value_to_py<'py>(py: Python<'py>, v: &gwsus::study::Value) -> PyResult<Bound<'py, PyAny>> {
    crate::to_python(py, v)
}

/// Study points as the list of dicts of `Sweep.run` (`index`, `params`,
/// `metrics`, `feasible`, `errors`); a non-finite metric is None, as in
/// the CLI's records.
pub(crate) fn points_to_py<'py>(
    py: Python<'py>,
    points: &[gwsus::study::PointResult],
    metric_names: &[String],
) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for p in points {
        let d = PyDict::new(py);
        d.set_item("index", p.index)?;
        let params = PyDict::new(py);
        for (k, v) in &p.params {
            params.set_item(k, value_to_py(py, v)?)?;
        }
        d.set_item("params", params)?;
        let metrics = PyDict::new(py);
        for (k, v) in metric_names.iter().zip(&p.metrics) {
            metrics.set_item(k, v.filter(|x| x.is_finite()))?;
        }
        d.set_item("metrics", metrics)?;
        d.set_item("feasible", p.feasible)?;
        d.set_item("errors", p.errors.clone())?;
        out.append(d)?;
    }
    Ok(out)
}

/// Points from `points_to_py`'s dicts (parameters as numbers, as the CLI
/// reads its records back for the Monte Carlo statistics).
pub(crate) fn points_from_py(
    points: &Bound<'_, PyAny>,
    params: &[String],
    metrics: &[String],
) -> PyResult<Vec<gwsus::study::PointResult>> {
    let mut out = Vec::new();
    for item in points.try_iter()? {
        let d = item?;
        let ps = d.get_item("params")?;
        let ms = d.get_item("metrics")?;
        let mut pv = Vec::new();
        for p in params {
            let v: Option<f64> = ps.get_item(p).ok().and_then(|v| v.extract().ok());
            pv.push((
                p.clone(),
                gwsus::study::Value::Number(v.unwrap_or(f64::NAN)),
            ));
        }
        let mut mv = Vec::new();
        for m in metrics {
            let v: Option<f64> = ms.get_item(m).ok().and_then(|v| v.extract().ok());
            mv.push(v);
        }
        out.push(gwsus::study::PointResult {
            index: d.get_item("index")?.extract()?,
            params: pv,
            metrics: mv,
            feasible: d.get_item("feasible")?.extract()?,
            errors: Vec::new(),
        });
    }
    Ok(out)
}
