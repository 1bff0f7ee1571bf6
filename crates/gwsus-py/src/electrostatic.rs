//! Electrostatics from Python: the P2 field solver on a field file
//! (`gwsus field`, thesis app. A: capacitance, force, dC/dx and the error
//! estimate) and the actuator and capacitive-sensor models of thesis ch. 6
//! on an actuator file (`gwsus esd`).

use crate::common::{apply_sets, finite, model_source, run_msg, set_args, to_py, Msg};
use gwsus::model::esd::{
    CapacitanceSpec, DampingSpec, DriveSpec, EsdFile, EsdFileError, LrcSensorSpec, Operating,
    PendulumSpec, PitchSpec, QuadrantSpec,
};
use gwsus::model::field::{
    BoxTable, CombTable, ElectrodesTable, FieldFile, MeshTable, RingsTable, Studies,
    SubstrateTable, TestMassTable,
};
use gwsus::units::{
    self, Angle, Area, CapPerLength, Frequency, Inductance, Inertia, Length, Mass, Resistance,
    Voltage,
};

/// How an actuator's capacitance C(x) is known (`[capacitance.*]` of an
/// actuator file): build it with `parallel_plate`, `gradient` or `table`.
#[pyclass(frozen, module = "gwsus")]
struct Capacitance(CapacitanceSpec);

#[pymethods]
impl Capacitance {
    /// C = eps0 `area` / (x + `offset`) + `stray` (m^2, m, F).
    #[staticmethod]
    #[pyo3(signature = (area, *, offset=None, stray=None))]
    fn parallel_plate(area: f64, offset: Option<f64>, stray: Option<f64>) -> Self {
        Capacitance(CapacitanceSpec::ParallelPlate {
            area: Area::new(area),
            offset: offset.map(Length::new),
            stray: stray.map(units::Capacitance::new),
        })
    }
    /// C = `c0` + `dcdx` (x - `x0`) (m, F, F/m).
    #[staticmethod]
    fn gradient(x0: f64, c0: f64, dcdx: f64) -> Self {
        Capacitance(CapacitanceSpec::Gradient {
            x0: Length::new(x0),
            c0: units::Capacitance::new(c0),
            dcdx: CapPerLength::new(dcdx),
        })
    }
    /// A table C(`gap`) (m, F; gaps increasing), interpolated: e.g. the
    /// capacitances `gwsus.field` gives at several test-mass distances.
    #[staticmethod]
    fn table(gap: Vec<f64>, capacitance: Vec<f64>) -> Self {
        Capacitance(CapacitanceSpec::Table {
            gap: gap.into_iter().map(Length::new).collect(),
            capacitance: capacitance
                .into_iter()
                .map(units::Capacitance::new)
                .collect(),
        })
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// The LRC capacitive sensor of thesis sec. 6.3.1 (fig. 6.7; `[sensor]`
/// of an actuator file): coil `inductance` (H) and `series_resistance`
/// (ohm), `load_resistance` (ohm, default open), `stray_capacitance` (F),
/// `pump_amplitude` (V peak), `mixer_scale` (1/V), `gain`; the `gaps` (m)
/// to report the sensitivity at, `pump_frequencies` (Hz; default the
/// resonance at the operating gap), `voltage_noise` (V/sqrt(Hz)).
#[pyclass(frozen, module = "gwsus")]
struct LrcSensor(LrcSensorSpec);

#[pymethods]
impl LrcSensor {
    #[new]
    #[pyo3(signature = (inductance, series_resistance, pump_amplitude, *, load_resistance=None, stray_capacitance=None, mixer_scale=0.1, gain=1.0, gaps=None, pump_frequencies=None, voltage_noise=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        inductance: f64,
        series_resistance: f64,
        pump_amplitude: f64,
        load_resistance: Option<f64>,
        stray_capacitance: Option<f64>,
        mixer_scale: f64,
        gain: f64,
        gaps: Option<Vec<f64>>,
        pump_frequencies: Option<Vec<f64>>,
        voltage_noise: Option<f64>,
    ) -> Self {
        LrcSensor(LrcSensorSpec {
            inductance: Inductance::new(inductance),
            series_resistance: Resistance::new(series_resistance),
            load_resistance: load_resistance.map(Resistance::new),
            stray_capacitance: stray_capacitance.map(units::Capacitance::new),
            pump_amplitude: Voltage::new(pump_amplitude),
            mixer_scale,
            gain,
            gap: None,
            capacitance: None,
            dcdx: None,
            pump_frequency: None,
            gaps: gaps.map(|v| v.into_iter().map(Length::new).collect()),
            pump_frequencies: pump_frequencies.map(|v| v.into_iter().map(Frequency::new).collect()),
            voltage_noise,
        })
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// A typed electrostatic actuator (what an actuator file describes, thesis
/// ch. 6): its `capacitance` model, the operating `gap` (m), the drive
/// `bias` and `signal` (V); optionally the four quadrants on the
/// diagonals at `quadrant_radius` (m) or at `quadrant_positions` (four
/// (y, z), m); the pendulum it acts on (`pendulum_mass` kg,
/// `pendulum_frequency` Hz, `actuator_mass` kg of the electrode carrier);
/// resistive damping (`damping_resistance` ohm per actuator,
/// `damping_actuators`); the pitch coupling (`pitch_inertia` kg m^2,
/// `pitch_frequency` Hz, `pitch_arm` m, `pitch_budget` rad,
/// `pitch_frequencies` Hz); and an LrcSensor. Evaluate it with
/// `gwsus.esd(actuator)`.
#[pyclass(frozen, module = "gwsus")]
struct Actuator(EsdFile);

fn group<T>(
    what: &str,
    parts: &[(&str, bool)],
    make: impl FnOnce() -> T,
) -> Result<Option<T>, Msg> {
    let given: Vec<&str> = parts.iter().filter(|p| p.1).map(|p| p.0).collect();
    if given.is_empty() {
        return Ok(None);
    }
    if let Some(missing) = parts.iter().find(|p| !p.1) {
        return Err(Msg::field(
            missing.0,
            format!(
                "{}: the {what} needs it (with {})",
                missing.0,
                given.join(", ")
            ),
        ));
    }
    Ok(Some(make()))
}

#[pymethods]
impl Actuator {
    #[new]
    #[pyo3(signature = (capacitance, *, gap, bias, signal, name=None, quadrant_radius=None, quadrant_positions=None, pendulum_mass=None, pendulum_frequency=None, actuator_mass=None, damping_resistance=None, damping_actuators=4.0, pitch_inertia=None, pitch_frequency=None, pitch_arm=None, pitch_budget=None, pitch_frequencies=None, sensor=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        capacitance: PyRef<'_, Capacitance>,
        gap: f64,
        bias: f64,
        signal: f64,
        name: Option<String>,
        quadrant_radius: Option<f64>,
        quadrant_positions: Option<Vec<[f64; 2]>>,
        pendulum_mass: Option<f64>,
        pendulum_frequency: Option<f64>,
        actuator_mass: Option<f64>,
        damping_resistance: Option<f64>,
        damping_actuators: f64,
        pitch_inertia: Option<f64>,
        pitch_frequency: Option<f64>,
        pitch_arm: Option<f64>,
        pitch_budget: Option<f64>,
        pitch_frequencies: Option<Vec<f64>>,
        sensor: Option<PyRef<'_, LrcSensor>>,
    ) -> PyResult<Self> {
        let f = (|| -> Result<EsdFile, Msg> {
            let quadrants = if quadrant_radius.is_some() || quadrant_positions.is_some() {
                Some(QuadrantSpec {
                    radius: quadrant_radius.map(Length::new),
                    positions: quadrant_positions.map(|v| {
                        v.into_iter()
                            .map(|[y, z]| [Length::new(y), Length::new(z)])
                            .collect()
                    }),
                })
            } else {
                None
            };
            let pendulum = group(
                "pendulum",
                &[
                    ("pendulum_mass", pendulum_mass.is_some()),
                    ("pendulum_frequency", pendulum_frequency.is_some()),
                ],
                || PendulumSpec {
                    mass: Mass::new(pendulum_mass.unwrap_or_default()),
                    frequency: Frequency::new(pendulum_frequency.unwrap_or_default()),
                    actuator_mass: actuator_mass.map(Mass::new),
                },
            )?;
            if pendulum.is_none() && actuator_mass.is_some() {
                return Err(Msg::field(
                    "actuator_mass",
                    "actuator_mass: give it with pendulum_mass and pendulum_frequency",
                ));
            }
            let pitch_f = pitch_frequencies.clone();
            let pitch = group(
                "pitch coupling",
                &[
                    ("pitch_inertia", pitch_inertia.is_some()),
                    ("pitch_frequency", pitch_frequency.is_some()),
                    ("pitch_arm", pitch_arm.is_some()),
                    ("pitch_budget", pitch_budget.is_some()),
                    ("pitch_frequencies", pitch_frequencies.is_some()),
                ],
                || PitchSpec {
                    inertia: Inertia::new(pitch_inertia.unwrap_or_default()),
                    frequency: Frequency::new(pitch_frequency.unwrap_or_default()),
                    arm: Length::new(pitch_arm.unwrap_or_default()),
                    budget: Angle::new(pitch_budget.unwrap_or_default()),
                    frequencies: pitch_f
                        .unwrap_or_default()
                        .into_iter()
                        .map(Frequency::new)
                        .collect(),
                },
            )?;
            Ok(EsdFile {
                name,
                capacitance: capacitance.0.clone(),
                operating: Operating {
                    gap: Length::new(gap),
                },
                drive: DriveSpec {
                    bias: Voltage::new(bias),
                    signal: Voltage::new(signal),
                },
                quadrants,
                pendulum,
                damping: damping_resistance.map(|r| DampingSpec {
                    resistance: Resistance::new(r),
                    actuators: damping_actuators,
                }),
                pitch_coupling: pitch,
                sensor: sensor.map(|s| s.0.clone()),
            })
        })()
        .map_err(|m| m.into_pyerr(py))?;
        Ok(Actuator(f))
    }
    fn __repr__(&self) -> String {
        format!("<gwsus.Actuator {:?}>", self.0.name)
    }
}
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
            let r = f.evaluate(&name, &|_| ()).map_err(Msg::new)?.report;
            finite(&r)?;
            Ok(r)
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
        finite(&run.report)?;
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

/// Evaluate an actuator file (a path, or its text) with `set` overrides,
/// or a typed `gwsus.Actuator`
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
    if let Ok(act) = path_or_text.cast::<Actuator>() {
        if set.is_some() {
            return Err(Msg::field(
                "set",
                "set: overrides apply to an actuator file; change the Actuator instead",
            )
            .into_pyerr(py));
        }
        let f = act.get().0.clone();
        let name = f.name.clone().unwrap_or_else(|| "actuator".into());
        let report = run_msg(py, move || {
            let r = f.evaluate(&name, None, &|_| ()).map_err(esd_msg)?;
            finite(&r)?;
            Ok(r)
        })?;
        return to_py(py, &report);
    }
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
        let r = f
            .evaluate(&label(&name), field_text.as_deref(), &|_| ())
            .map_err(|e| ctx(esd_msg(e)))?;
        finite(&r)?;
        Ok(r)
    })?;
    to_py(py, &report)
}

/// Register the electrostatic bindings.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Comb>()?;
    m.add_class::<Rings>()?;
    m.add_class::<TestMass>()?;
    m.add_class::<ElectrodeLayout>()?;
    m.add_class::<Capacitance>()?;
    m.add_class::<LrcSensor>()?;
    m.add_class::<Actuator>()?;
    m.add_function(wrap_pyfunction!(field, m)?)?;
    m.add_function(wrap_pyfunction!(esd, m)?)
}
