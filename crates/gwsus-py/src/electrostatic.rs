//! Electrostatics from Python: the P2 field solver on a field file
//! (`gwsus field`, thesis app. A: capacitance, force, dC/dx and the error
//! estimate) and the actuator and capacitive-sensor models of thesis ch. 6
//! on an actuator file (`gwsus esd`).

use crate::common::{apply_sets, model_source, run_msg, set_args, to_py, Msg};
use gwsus::model::esd::{EsdFile, EsdFileError};
use gwsus::model::field::{
    BoxTable, CombTable, ElectrodesTable, FieldFile, MeshTable, RingsTable, Studies,
    SubstrateTable, TestMassTable,
};
use gwsus::units::{Length, Voltage};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A comb of `count` parallel strip electrodes of alternating polarity
/// (thesis fig. A.1): `width` a, `gap` b between neighbours, `length` along
/// the strips, `thickness` (default 0: thin), m (`[electrodes.comb]`).
#[pyclass(frozen, module = "gwsus")]
struct Comb(CombTable);

#[pymethods]
impl Comb {
    #[new]
    #[pyo3(signature = (count, width, gap, length, *, thickness=0.0))]
    fn new(count: usize, width: f64, gap: f64, length: f64, thickness: f64) -> Self {
        Comb(CombTable {
            count,
            width: Length::new(width),
            gap: Length::new(gap),
            length: Length::new(length),
            thickness: Length::new(thickness),
        })
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// `count` concentric ring electrodes of alternating polarity (thesis fig.
/// 6.6) from `inner_diameter`, each `width` wide with `gap` between rings,
/// cut into `quadrants` equal sectors, `thickness` (default 0), m
/// (`[electrodes.rings]`).
#[pyclass(frozen, module = "gwsus")]
struct Rings(RingsTable);

#[pymethods]
impl Rings {
    #[new]
    #[pyo3(signature = (inner_diameter, width, gap, count, *, quadrants=1, thickness=0.0))]
    fn new(
        inner_diameter: f64,
        width: f64,
        gap: f64,
        count: usize,
        quadrants: usize,
        thickness: f64,
    ) -> Self {
        Rings(RingsTable {
            inner_diameter: Length::new(inner_diameter),
            width: Length::new(width),
            gap: Length::new(gap),
            count,
            quadrants,
            thickness: Length::new(thickness),
        })
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

#[derive(FromPyObject)]
enum ElectrodesArg<'py> {
    Comb(PyRef<'py, Comb>),
    Rings(PyRef<'py, Rings>),
}

/// The test mass facing the electrodes: its `distance` from the electrode
/// surface (m); a dielectric of `eps_r` or a floating `conductor`;
/// `thickness` and `width` (m; default: it fills the box beyond its face)
/// (`[test_mass]`).
#[pyclass(frozen, module = "gwsus")]
struct TestMass(TestMassTable);

#[pymethods]
impl TestMass {
    #[new]
    #[pyo3(signature = (distance, *, eps_r=None, conductor=false, thickness=None, width=None))]
    fn new(
        distance: f64,
        eps_r: Option<f64>,
        conductor: bool,
        thickness: Option<f64>,
        width: Option<f64>,
    ) -> Self {
        TestMass(TestMassTable {
            distance: Length::new(distance),
            thickness: thickness.map(Length::new),
            width: width.map(Length::new),
            eps_r,
            conductor,
        })
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// A typed electrode layout for the field solver (what a field file
/// describes, thesis app. A): the `electrodes` (a Comb or Rings) at
/// `voltage` (V) between the two sets, a `substrate` `(thickness m,
/// eps_r)`, a `test_mass`, the box `box_size` actuator widths across
/// (default 20, Neumann; `box_grounded` for a grounded shield), `mesh`
/// `(min_size m, max_size m, growth)` (default 5 um, 100 mm, 2.0),
/// `tolerance` of `converged` (default 1e-3), and the studies
/// `distances` (m) and `box_sizes`. Solve it with `gwsus.field(layout)`.
#[pyclass(frozen, module = "gwsus")]
struct ElectrodeLayout(FieldFile);

#[pymethods]
impl ElectrodeLayout {
    #[new]
    #[pyo3(signature = (electrodes, *, voltage, name=None, substrate=None, test_mass=None, box_size=None, box_grounded=false, mesh=None, tolerance=None, distances=None, box_sizes=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        electrodes: ElectrodesArg<'_>,
        voltage: f64,
        name: Option<String>,
        substrate: Option<(f64, f64)>,
        test_mass: Option<PyRef<'_, TestMass>>,
        box_size: Option<f64>,
        box_grounded: bool,
        mesh: Option<(f64, f64, f64)>,
        tolerance: Option<f64>,
        distances: Option<Vec<f64>>,
        box_sizes: Option<Vec<f64>>,
    ) -> Self {
        let d = BoxTable::default();
        let study = if distances.is_some() || box_sizes.is_some() {
            Some(Studies {
                box_sizes,
                distances: distances.map(|v| v.into_iter().map(Length::new).collect()),
                width_sweep: None,
            })
        } else {
            None
        };
        ElectrodeLayout(FieldFile {
            name,
            voltage: Voltage::new(voltage),
            electrodes: match electrodes {
                ElectrodesArg::Comb(c) => ElectrodesTable::Comb(c.0),
                ElectrodesArg::Rings(r) => ElectrodesTable::Rings(r.0),
            },
            substrate: substrate.map(|(t, e)| SubstrateTable {
                thickness: Length::new(t),
                eps_r: e,
            }),
            test_mass: test_mass.map(|t| t.0),
            box_: BoxTable {
                size: box_size.unwrap_or(d.size),
                grounded: box_grounded,
            },
            mesh: mesh.map(|(lo, hi, g)| MeshTable {
                min_size: Length::new(lo),
                max_size: Length::new(hi),
                growth: g,
                subdivide: 0,
                gap_elements: gwsus::electrostatic::mesh::DEFAULT_GAP_ELEMENTS,
            }),
            tolerance,
            study,
        })
    }
    fn __repr__(&self) -> String {
        format!("<gwsus.ElectrodeLayout {:?}>", self.0.name)
    }
}

/// The name a model is reported under: the path as given, or "<text>".
fn label(name: &Option<String>) -> String {
    name.clone().unwrap_or_else(|| "<text>".to_string())
}

/// Solve a field file (a path, or its text: a str with a newline) with
/// `set` overrides {PATH: VALUE} (as `gwsus field FILE --json`), or a
/// typed `gwsus.ElectrodeLayout`: a dict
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
    let report = if let Ok(layout) = path_or_text.cast::<ElectrodeLayout>() {
        if set.is_some() {
            return Err(Msg::field(
                "set",
                "set: overrides apply to a field file; change the ElectrodeLayout instead",
            )
            .into_pyerr(py));
        }
        let f = layout.get().0.clone();
        let name = f.name.clone().unwrap_or_else(|| "electrode layout".into());
        run_msg(py, move || {
            f.evaluate(&name, &|_| ())
                .map(|r| r.report)
                .map_err(Msg::new)
        })?
    } else {
        field_file(py, path_or_text, set)?
    };
    let dcdx = report.force_n.map(|f| 2.0 * f / report.voltage_v.powi(2));
    let d = to_py(py, &report)?;
    d.set_item("dcdx_f_per_m", dcdx)?;
    Ok(d)
}

fn field_file(
    py: Python<'_>,
    path_or_text: &Bound<'_, PyAny>,
    set: Option<&Bound<'_, PyDict>>,
) -> PyResult<gwsus::model::field::FieldReport> {
    let (text, name, _) = model_source(path_or_text)?;
    let sets = set_args(set)?;
    run_msg(py, move || {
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
    })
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
    m.add_class::<Comb>()?;
    m.add_class::<Rings>()?;
    m.add_class::<TestMass>()?;
    m.add_class::<ElectrodeLayout>()?;
    m.add_function(wrap_pyfunction!(field, m)?)?;
    m.add_function(wrap_pyfunction!(esd, m)?)
}
