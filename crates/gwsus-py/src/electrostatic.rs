//! Electrostatics from Python: the P2 field solver on a field file
//! (`gwsus field`, thesis app. A: capacitance, force, dC/dx and the error
//! estimate) and the actuator and capacitive-sensor models of thesis ch. 6
//! on an actuator file (`gwsus esd`).

use crate::common::{apply_sets, model_source, run_msg, set_args, to_py, Msg};
use gwsus::model::esd::{EsdFile, EsdFileError};
use gwsus::model::field::FieldFile;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The name a model is reported under: the path as given, or "<text>".
fn label(name: &Option<String>) -> String {
    name.clone().unwrap_or_else(|| "<text>".to_string())
}

/// Solve a field file (a path, or its text: a str with a newline) with
/// `set` overrides {PATH: VALUE} (as `gwsus field FILE --json`): a dict
/// with the CLI's keys (`capacitance_f`, `force_n`, `force_maxwell_n`,
/// `estimated_rel_error`, `rel_error_bound`, `converged`, the studies the
/// file asks for, ...) plus `dcdx_f_per_m` = 2 F / V^2 (None without a
/// test mass). The solves run in parallel without the GIL.
#[pyfunction]
#[pyo3(signature = (path_or_text, set=None))]
fn field<'py>(
    py: Python<'py>,
    path_or_text: &Bound<'py, PyAny>,
    set: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (text, name, _) = model_source(path_or_text)?;
    let sets = set_args(set)?;
    let report = run_msg(py, move || {
        let text = apply_sets::<FieldFile>(&text, &sets, name.as_deref())?;
        let ctx = |m: Msg| match &name {
            Some(n) => m.context(&format!("in {n}")),
            None => m,
        };
        let f = FieldFile::parse(&text).map_err(|e| ctx(Msg::new(e)))?;
        let run = f
            .evaluate(&label(&name), &|_| ())
            .map_err(|e| ctx(Msg::new(e)))?;
        Ok(run.report)
    })?;
    let dcdx = report.force_n.map(|f| 2.0 * f / report.voltage_v.powi(2));
    let d = to_py(py, &report)?;
    d.set_item("dcdx_f_per_m", dcdx)?;
    Ok(d)
}

fn esd_msg(e: EsdFileError) -> Msg {
    match &e {
        EsdFileError::Field { field, .. } => {
            let f = field.clone();
            Msg::field(&f, e)
        }
        _ => Msg::new(e),
    }
}

/// Evaluate an actuator file (a path, or its text) with `set` overrides
/// (as `gwsus esd FILE --json`; thesis ch. 6): force and range at the
/// bias, small-signal force per volt, electrostatic stiffness, quadrant
/// actuation and drive matrices, and when the file asks for them the
/// pendulum shift, resistive damping, pitch coupling and the capacitive
/// sensor (resonance, Q, sensitivity, displacement noise). A
/// `[capacitance.field]` file is read relative to the actuator file (to
/// the working directory for text). A dict with the CLI's keys.
#[pyfunction]
#[pyo3(signature = (path_or_text, set=None))]
fn esd<'py>(
    py: Python<'py>,
    path_or_text: &Bound<'py, PyAny>,
    set: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (text, name, dir) = model_source(path_or_text)?;
    let sets = set_args(set)?;
    let report = run_msg(py, move || {
        let text = apply_sets::<EsdFile>(&text, &sets, name.as_deref())?;
        let ctx = |m: Msg| match &name {
            Some(n) => m.context(&format!("in {n}")),
            None => m,
        };
        let f = EsdFile::parse(&text).map_err(|e| ctx(esd_msg(e)))?;
        let field_text = match f.field_file() {
            Some(rel) => {
                let path = dir.join(rel);
                Some(std::fs::read_to_string(&path).map_err(|e| {
                    ctx(Msg::field(
                        "capacitance.field.file",
                        format!(
                            "capacitance.field.file = {:?}: reading {}: {e}",
                            rel,
                            path.display()
                        ),
                    ))
                })?)
            }
            None => None,
        };
        f.evaluate(&label(&name), field_text.as_deref(), &|_| ())
            .map_err(|e| ctx(esd_msg(e)))
    })?;
    to_py(py, &report)
}

/// Register the electrostatic bindings.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(field, m)?)?;
    m.add_function(wrap_pyfunction!(esd, m)?)
}
