//! Python bindings of gwsus: the native module `gwsus._gwsus`, re-exported
//! by the `gwsus` Python package (python/gwsus/__init__.py). See
//! docs/python.md for the API and python/gwsus/_gwsus.pyi for its types.
//!
//! Rules kept here:
//! - every value is SI (kg, m, K, Hz, N/m, rad), as in
//!   `gwsus::assembly::builder`;
//! - every library error becomes a Python exception of the `ModelError`
//!   family with the library's message (the CLI prints the same text);
//! - no Rust panic crosses into Python: library calls run inside
//!   [`std::panic::catch_unwind`] and a panic raises `gwsus.InternalError`;
//! - library calls that compute (loading, building, modes, responses,
//!   noise, state space) release the GIL.

use gwsus::assembly::builder::{
    BladeDesc, BodyDesc, ElementDesc, ElementKind, End, ReadoutDesc, SectionDesc, Shape, SpringDesc,
};
use gwsus::assembly::spring_loss::SpringLoss as RustSpringLoss;
use gwsus::assembly::{Assembly, AssemblyError};
use gwsus::control::feedback::{
    Asd, FeedbackLoop as RustFeedbackLoop, NoisePath, NoiseSource as RustNoiseSource, Plant,
};
use gwsus::control::filters;
use gwsus::control::foton::{self, Plane};
use gwsus::control::zpk::Zpk as RustZpk;
use gwsus::control::ControlError;
use gwsus::material::MaterialDb;
use gwsus::model::assembly::builder_with_sets;
use gwsus::modes::Axis;
use num_complex::Complex64;
use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLike1};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

mod chain;
mod common;
mod electrostatic;
mod element;
mod loss;
mod study;

create_exception!(
    gwsus,
    ModelError,
    PyValueError,
    "A model, a value or an argument is invalid. The message is the one the \
     CLI prints; `field` is the model path it names (`body.tm.mass`), or None."
);
create_exception!(
    gwsus,
    ModelParseError,
    ModelError,
    "A model text is not valid TOML or does not follow the model schema."
);
create_exception!(
    gwsus,
    FotonError,
    ModelError,
    "A Foton string or a zero-pole-gain system is invalid."
);
create_exception!(
    gwsus,
    InternalError,
    PyRuntimeError,
    "A bug in gwsus (a Rust panic, caught before it reached Python)."
);

/// A library failure, turned into a Python exception once the GIL is back.
enum Fail {
    Assembly(AssemblyError),
    Control(ControlError),
    /// A loop that cannot be analysed (a ModelError, not a Foton one).
    Loop(ControlError),
    /// A study that cannot be built.
    Study(gwsus::study::StudyError),
    /// An invalid argument: (field, message).
    Arg(String, String),
    /// A message with a prefix (the file a model came from), then the error.
    Context(String, Box<Fail>),
}

impl From<AssemblyError> for Fail {
    fn from(e: AssemblyError) -> Self {
        Fail::Assembly(e)
    }
}
impl From<ControlError> for Fail {
    fn from(e: ControlError) -> Self {
        Fail::Control(e)
    }
}

fn arg(field: &str, reason: impl Into<String>) -> Fail {
    Fail::Arg(field.to_string(), reason.into())
}

impl Fail {
    fn into_pyerr(self, py: Python<'_>) -> PyErr {
        self.into_pyerr_with(py, String::new())
    }

    fn into_pyerr_with(self, py: Python<'_>, prefix: String) -> PyErr {
        let (err, field) = match self {
            Fail::Context(p, inner) => return inner.into_pyerr_with(py, format!("{prefix}{p}: ")),
            Fail::Assembly(e) => {
                let msg = format!("{prefix}{e}");
                match &e {
                    AssemblyError::Parse(_) => (ModelParseError::new_err(msg), None),
                    AssemblyError::Invalid { field, .. } => {
                        (ModelError::new_err(msg), Some(field.clone()))
                    }
                    _ => (ModelError::new_err(msg), None),
                }
            }
            Fail::Control(e) => (FotonError::new_err(format!("{prefix}{e}")), None),
            Fail::Loop(e) => (ModelError::new_err(format!("{prefix}{e}")), None),
            Fail::Study(e) => (ModelError::new_err(format!("{prefix}{e}")), None),
            Fail::Arg(f, r) => (ModelError::new_err(format!("{prefix}{f}: {r}")), Some(f)),
        };
        // Setting an attribute on a fresh exception cannot fail in practice;
        // if it did, the exception is still raised, without `field`.
        let _ = err.value(py).setattr("field", field);
        err
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".to_string()
    }
}

/// Run a library call without the GIL, catching panics.
fn run<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T, Fail> + Send) -> PyResult<T> {
    let r = py.detach(|| catch_unwind(AssertUnwindSafe(f)));
    match r {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(fail)) => Err(fail.into_pyerr(py)),
        Err(payload) => Err(InternalError::new_err(format!(
            "internal error in gwsus (please report it): {}",
            panic_message(payload.as_ref())
        ))),
    }
}

fn axis(field: &str, s: &str) -> Result<Axis, Fail> {
    match s.trim().to_ascii_lowercase().as_str() {
        "x" => Ok(Axis::X),
        "y" => Ok(Axis::Y),
        "z" => Ok(Axis::Z),
        _ => Err(arg(
            field,
            format!("{s:?} is not an axis; use \"x\", \"y\" or \"z\""),
        )),
    }
}

/// Frequencies from a str spec (the CLI's `--freq` syntax), a number or a
/// 1-D array-like of numbers, Hz.
fn freqs(py: Python<'_>, f: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(s) = f.cast::<PyString>() {
        let s = s.to_cow()?.to_string();
        return run(py, move || {
            Ok(gwsus::assembly::response::parse_freq_spec(&s)?)
        });
    }
    if let Ok(x) = f.extract::<f64>() {
        return Ok(vec![x]);
    }
    match f.extract::<PyArrayLike1<'_, f64, AllowTypeChange>>() {
        Ok(a) => Ok(a.as_array().to_vec()),
        Err(_) => Err(arg(
            "freq_hz",
            format!(
                "{}: give frequencies in Hz as a number, a 1-D sequence or array of numbers, \
                 or a spec like \"1:1000:5000\" (docs/conventions.md)",
                f.repr().map(|r| r.to_string()).unwrap_or_default()
            ),
        )
        .into_pyerr(py)),
    }
}

/// A `serde::Serialize` value as plain Python objects (dict, list, float,
/// str, None), through JSON.
fn to_python<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v)
        .map_err(|e| InternalError::new_err(format!("internal error in gwsus: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

fn types(py: Python<'_>) -> PyResult<Bound<'_, PyModule>> {
    py.import("gwsus._types")
}

// ---------------------------------------------------------------- shapes

/// A solid cylinder: `diameter` and `thickness` in m, its axis along
/// "x", "y" or "z".
#[pyclass(frozen, module = "gwsus")]
struct Cylinder(Shape);

#[pymethods]
impl Cylinder {
    #[new]
    #[pyo3(signature = (diameter, thickness, axis = "x"))]
    fn new(py: Python<'_>, diameter: f64, thickness: f64, axis: &str) -> PyResult<Self> {
        let a = self::axis("axis", axis).map_err(|f| f.into_pyerr(py))?;
        Ok(Cylinder(Shape::cylinder(diameter, thickness, a)))
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// A solid box (cuboid) with edges `x`, `y`, `z` along the global axes, m.
#[pyclass(frozen, module = "gwsus", name = "Box")]
struct Cuboid(Shape);

#[pymethods]
impl Cuboid {
    #[new]
    fn new(x: f64, y: f64, z: f64) -> Self {
        Cuboid(Shape::cuboid(x, y, z))
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

#[derive(FromPyObject)]
enum ShapeArg<'py> {
    Cylinder(PyRef<'py, Cylinder>),
    Box(PyRef<'py, Cuboid>),
}

impl ShapeArg<'_> {
    fn shape(&self) -> Shape {
        match self {
            ShapeArg::Cylinder(c) => c.0,
            ShapeArg::Box(b) => b.0,
        }
    }
}

#[derive(FromPyObject)]
enum InertiaArg {
    Principal([f64; 3]),
    Full([[f64; 3]; 3]),
}

// ---------------------------------------------------------------- bodies

/// A rigid body (`[[body]]` of a model file; Rust `BodyDesc`).
#[pyclass(frozen, module = "gwsus")]
struct Body(BodyDesc);

#[pymethods]
impl Body {
    /// `mass` in kg; `shape` a Cylinder or Box (its inertia with `mass`, or
    /// its mass from `material`'s density); `inertia` principal moments
    /// (3) or a 3 x 3 tensor, kg m^2; `position` of the centre of mass, m;
    /// `points` named attachment offsets from the centre of mass, m.
    #[new]
    #[pyo3(signature = (name, *, mass=None, shape=None, material=None, inertia=None, position=None, points=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        name: &str,
        mass: Option<f64>,
        shape: Option<ShapeArg<'_>>,
        material: Option<&str>,
        inertia: Option<InertiaArg>,
        position: Option<[f64; 3]>,
        points: Option<std::collections::BTreeMap<String, [f64; 3]>>,
    ) -> Self {
        let mut b = BodyDesc::new(name);
        if let Some(m) = mass {
            b = b.mass(m);
        }
        if let Some(s) = shape {
            b = b.shape_only(s.shape());
        }
        if let Some(m) = material {
            b = b.material(m);
        }
        match inertia {
            Some(InertiaArg::Principal(i)) => b = b.inertia_principal(i),
            Some(InertiaArg::Full(i)) => b = b.inertia(i),
            None => {}
        }
        if let Some(p) = position {
            b = b.position(p);
        }
        for (k, v) in points.unwrap_or_default() {
            b = b.point(k, v);
        }
        Body(b)
    }
    #[getter]
    fn name(&self) -> &str {
        self.0.name()
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// One end of an element or spring (Rust `End`).
#[pyclass(frozen, module = "gwsus", name = "End")]
struct EndPoint(End);

#[pymethods]
impl EndPoint {
    /// A point fixed to the ground, global coordinates, m.
    #[staticmethod]
    fn ground(at: [f64; 3]) -> Self {
        EndPoint(End::ground(at))
    }
    /// A point on body `name`, offset `at` from its centre of mass, m.
    #[staticmethod]
    fn body(name: &str, at: [f64; 3]) -> Self {
        EndPoint(End::body(name, at))
    }
    /// A named point of a body (`Body(points=...)`, or a ground point).
    #[staticmethod]
    fn point(body: &str, point: &str) -> Self {
        EndPoint(End::point(body, point))
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// One uniform section of an element (Rust `SectionDesc`).
#[pyclass(frozen, module = "gwsus")]
struct Section(SectionDesc);

fn with_angle(s: SectionDesc, angle: Option<f64>) -> Section {
    Section(match angle {
        Some(a) => s.angle(a),
        None => s,
    })
}

#[pymethods]
impl Section {
    /// A round fibre or wire of `radius`, m.
    #[staticmethod]
    #[pyo3(signature = (length, material, radius, *, angle=None))]
    fn fibre(length: f64, material: &str, radius: f64, angle: Option<f64>) -> Section {
        with_angle(SectionDesc::fibre(length, material, radius), angle)
    }
    /// A ribbon `thickness` x `width`, m, thin along `thin_along` ("x" or
    /// "y"); `angle` (rad) turns its thin axis from x about the vertical.
    #[staticmethod]
    #[pyo3(signature = (length, material, thickness, width, thin_along="x", *, angle=None))]
    fn ribbon(
        py: Python<'_>,
        length: f64,
        material: &str,
        thickness: f64,
        width: f64,
        thin_along: &str,
        angle: Option<f64>,
    ) -> PyResult<Section> {
        let a = match axis("thin_along", thin_along) {
            Ok(a @ (Axis::X | Axis::Y)) => a,
            Ok(Axis::Z) => {
                return Err(
                    arg("thin_along", "\"z\": a ribbon is thin along \"x\" or \"y\"")
                        .into_pyerr(py),
                )
            }
            Err(f) => return Err(f.into_pyerr(py)),
        };
        Ok(with_angle(
            SectionDesc::ribbon(length, material, thickness, width, a),
            angle,
        ))
    }
    /// A tube of `outer_diameter` and `wall`, m.
    #[staticmethod]
    #[pyo3(signature = (length, material, outer_diameter, wall, *, angle=None))]
    fn tube(
        length: f64,
        material: &str,
        outer_diameter: f64,
        wall: f64,
        angle: Option<f64>,
    ) -> Section {
        with_angle(
            SectionDesc::tube(length, material, outer_diameter, wall),
            angle,
        )
    }
    /// A rectangular bar `x` by `y`, m.
    #[staticmethod]
    #[pyo3(signature = (length, material, x, y, *, angle=None))]
    fn bar(length: f64, material: &str, x: f64, y: f64, angle: Option<f64>) -> Section {
        with_angle(SectionDesc::bar(length, material, x, y), angle)
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// A blade spring at the top of an element (Rust `BladeDesc`).
#[pyclass(frozen, module = "gwsus")]
struct Blade(BladeDesc);

#[pymethods]
impl Blade {
    /// `stiffness` N/m along the tip; a constant `loss` angle, or the
    /// blade's `material` and `thickness` (m) for its bulk and
    /// thermoelastic loss; the tip `direction` `(x, y, z)` in global axes
    /// (default vertical) and `across_stiffness` N/m (default rigid).
    #[new]
    #[pyo3(signature = (stiffness, *, loss=None, material=None, thickness=None, direction=None, across_stiffness=None))]
    fn new(
        stiffness: f64,
        loss: Option<f64>,
        material: Option<String>,
        thickness: Option<f64>,
        direction: Option<[f64; 3]>,
        across_stiffness: Option<f64>,
    ) -> Self {
        Blade(BladeDesc {
            stiffness_n_per_m: stiffness,
            loss,
            material,
            thickness_m: thickness,
            direction,
            across_stiffness_n_per_m: across_stiffness,
        })
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// An element: a wire, fibre, ribbon or multi-section flexure between two
/// ends (`[[element]]`; Rust `ElementDesc`).
#[pyclass(frozen, module = "gwsus")]
struct Element(ElementDesc);

fn mirror_axes(m: Option<&Bound<'_, PyAny>>) -> Result<Vec<Axis>, Fail> {
    let Some(m) = m else { return Ok(Vec::new()) };
    let items: Vec<String> = if let Ok(s) = m.extract::<String>() {
        s.chars().map(String::from).collect()
    } else {
        m.extract::<Vec<String>>().map_err(|_| {
            arg(
                "mirror",
                "give the axes as \"x\", \"y\", \"xy\" or a list of them",
            )
        })?
    };
    items.iter().map(|a| axis("mirror", a)).collect()
}

#[pymethods]
impl Element {
    /// `sections` top first; `mirror` "x", "y", "xy" (or a list) makes
    /// the mirrored copies NAME-1.. of the file format; `temperature` K.
    #[new]
    #[pyo3(signature = (name, top, bottom, sections, *, temperature=None, mirror=None, blade=None, allow_thin_sections=false))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        name: &str,
        top: PyRef<'_, EndPoint>,
        bottom: PyRef<'_, EndPoint>,
        sections: Vec<PyRef<'_, Section>>,
        temperature: Option<f64>,
        mirror: Option<&Bound<'_, PyAny>>,
        blade: Option<PyRef<'_, Blade>>,
        allow_thin_sections: bool,
    ) -> PyResult<Self> {
        let mut e = ElementDesc::new(name, top.0.clone(), bottom.0.clone());
        for s in &sections {
            e = e.section(s.0.clone());
        }
        if let Some(t) = temperature {
            e = e.temperature(t);
        }
        let axes = mirror_axes(mirror).map_err(|f| f.into_pyerr(py))?;
        e = e.mirror(axes);
        if let Some(b) = blade {
            e = e.blade(b.0.clone());
        }
        Ok(Element(e.allow_thin_sections(allow_thin_sections)))
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// The loss law of a spring (Rust `SpringLoss`).
#[pyclass(frozen, module = "gwsus")]
struct SpringLoss(RustSpringLoss);

#[pymethods]
impl SpringLoss {
    /// A constant loss angle.
    #[staticmethod]
    fn structural(angle: f64) -> Self {
        SpringLoss(RustSpringLoss::Structural(angle))
    }
    /// Viscous damping: the loss angle `angle` at `at_hz`, proportional to f.
    #[staticmethod]
    fn viscous(angle: f64, at_hz: f64) -> Self {
        SpringLoss(RustSpringLoss::Viscous { angle, at_hz })
    }
    /// A Debye peak of `peak_angle` at `peak_hz`.
    #[staticmethod]
    fn debye(peak_angle: f64, peak_hz: f64) -> Self {
        SpringLoss(RustSpringLoss::Debye {
            peak_angle,
            peak_hz,
        })
    }
    /// Log-log interpolation of measured loss angles.
    #[staticmethod]
    fn table(frequency_hz: Vec<f64>, angle: Vec<f64>) -> Self {
        SpringLoss(RustSpringLoss::Table {
            frequency_hz,
            angle,
        })
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

#[derive(FromPyObject)]
enum LossArg<'py> {
    Angle(f64),
    Law(PyRef<'py, SpringLoss>),
}

/// A 6 x 6 spring on the relative motion of two ends (`[[spring]]`; Rust
/// `SpringDesc`).
#[pyclass(frozen, module = "gwsus")]
struct Spring(SpringDesc);

#[pymethods]
impl Spring {
    /// `diagonal` [x, y, z, rx, ry, rz] in N/m and N m/rad, or a full 6 x 6
    /// `matrix` (both add); `preload` the force and moment on `to` at zero
    /// deflection, N and N m; `loss` an angle or a SpringLoss.
    #[new]
    #[pyo3(signature = (name, from_, to, *, diagonal=None, matrix=None, preload=None, loss=None, temperature=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        name: &str,
        from_: PyRef<'_, EndPoint>,
        to: PyRef<'_, EndPoint>,
        diagonal: Option<[f64; 6]>,
        matrix: Option<[[f64; 6]; 6]>,
        preload: Option<[f64; 6]>,
        loss: Option<LossArg<'_>>,
        temperature: Option<f64>,
    ) -> Self {
        let mut s = SpringDesc::new(name, from_.0.clone(), to.0.clone());
        if let Some(d) = diagonal {
            s = s.diagonal(d);
        }
        if let Some(m) = matrix {
            s = s.matrix(m);
        }
        if let Some(p) = preload {
            s = s.preload(p);
        }
        match loss {
            Some(LossArg::Angle(a)) => s = s.loss(RustSpringLoss::Structural(a)),
            Some(LossArg::Law(l)) => s = s.loss(l.0.clone()),
            None => {}
        }
        if let Some(t) = temperature {
            s = s.temperature(t);
        }
        Spring(s)
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// The interferometer readout (`[readout]`; Rust `ReadoutDesc`).
#[pyclass(frozen, module = "gwsus")]
struct Readout(ReadoutDesc);

#[pymethods]
impl Readout {
    /// The laser spot at offset `spot` (m) from `body`'s centre of mass,
    /// the beam along `beam`.
    #[new]
    #[pyo3(signature = (body, *, spot=None, beam=None))]
    fn new(body: &str, spot: Option<[f64; 3]>, beam: Option<[f64; 3]>) -> Self {
        let mut r = ReadoutDesc::new(body);
        if let Some(s) = spot {
            r = r.spot(s);
        }
        if let Some(b) = beam {
            r = r.beam(b);
        }
        Readout(r)
    }
    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// Builds an Assembly (Rust `AssemblyBuilder`); every method but
/// `build` returns the builder, so calls chain.
#[pyclass(module = "gwsus")]
struct AssemblyBuilder(gwsus::assembly::builder::AssemblyBuilder);

impl AssemblyBuilder {
    fn with(
        slf: Bound<'_, Self>,
        f: impl FnOnce(
            gwsus::assembly::builder::AssemblyBuilder,
        ) -> gwsus::assembly::builder::AssemblyBuilder,
    ) -> Bound<'_, Self> {
        {
            let mut b = slf.borrow_mut();
            let old = std::mem::replace(&mut b.0, Assembly::builder(""));
            b.0 = f(old);
        }
        slf
    }
}

#[pymethods]
impl AssemblyBuilder {
    /// Add a body.
    fn body<'py>(slf: Bound<'py, Self>, body: PyRef<'py, Body>) -> Bound<'py, Self> {
        let d = body.0.clone();
        Self::with(slf, |b| b.body(d))
    }
    /// Add an element.
    fn element<'py>(slf: Bound<'py, Self>, element: PyRef<'py, Element>) -> Bound<'py, Self> {
        let d = element.0.clone();
        Self::with(slf, |b| b.element(d))
    }
    /// Add a spring.
    fn spring<'py>(slf: Bound<'py, Self>, spring: PyRef<'py, Spring>) -> Bound<'py, Self> {
        let d = spring.0.clone();
        Self::with(slf, |b| b.spring(d))
    }
    /// Name a point fixed to the ground, global coordinates, m.
    fn ground_point<'py>(slf: Bound<'py, Self>, name: &str, at: [f64; 3]) -> Bound<'py, Self> {
        let n = name.to_string();
        Self::with(slf, |b| b.ground_point(n, at))
    }
    /// Set the readout.
    fn readout<'py>(slf: Bound<'py, Self>, readout: PyRef<'py, Readout>) -> Bound<'py, Self> {
        let d = readout.0.clone();
        Self::with(slf, |b| b.readout(d))
    }
    /// Check the model, solve its equilibrium and return the Assembly
    /// (the builder stays usable).
    fn build(&self, py: Python<'_>) -> PyResult<PyAssembly> {
        let b = self.0.clone();
        run(py, move || PyAssembly::from_builder(b))
    }
}

// ---------------------------------------------------------------- assembly

/// A suspension model: bodies, elements, springs and a readout, at its
/// static equilibrium.
#[pyclass(frozen, module = "gwsus", name = "Assembly")]
struct PyAssembly {
    asm: Assembly,
    /// The descriptions it was built from: `statespace` rebuilds them with
    /// massless members (the one consistent lumped model, as the CLI).
    builder: gwsus::assembly::builder::AssemblyBuilder,
}

impl PyAssembly {
    fn from_builder(b: gwsus::assembly::builder::AssemblyBuilder) -> Result<Self, Fail> {
        Ok(PyAssembly {
            asm: b.clone().build()?,
            builder: b,
        })
    }
}

fn set_value(v: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(b) = v.extract::<bool>() {
        return Ok(b.to_string());
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(s.to_cow()?.to_string());
    }
    Ok(v.str()?.to_cow()?.to_string())
}

#[pymethods]
impl PyAssembly {
    /// Load a model file (a path: str or os.PathLike) or model text (a str
    /// with a newline), with `set` overrides {PATH: VALUE} as the CLI's
    /// `--set PATH=VALUE` (VALUE a str like "50 um", or a number).
    #[staticmethod]
    #[pyo3(signature = (path_or_text, set=None))]
    fn from_toml(
        py: Python<'_>,
        path_or_text: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut sets = Vec::new();
        if let Some(d) = set {
            for (k, v) in d.iter() {
                sets.push((k.extract::<String>()?, set_value(&v)?));
            }
        }
        let text_given = path_or_text
            .cast::<PyString>()
            .ok()
            .map(|s| s.to_cow().map(|t| t.contains('\n')))
            .transpose()?
            .unwrap_or(false);
        if text_given {
            let text = path_or_text.extract::<String>()?;
            return run(py, move || {
                PyAssembly::from_builder(builder_with_sets(&text, &sets)?)
            });
        }
        let path: PathBuf = path_or_text.extract()?;
        let text = std::fs::read_to_string(&path)?;
        let name = path.display().to_string();
        run(py, move || {
            builder_with_sets(&text, &sets)
                .map_err(Fail::from)
                .and_then(PyAssembly::from_builder)
                .map_err(|e| Fail::Context(name, Box::new(e)))
        })
    }

    /// Start building a model: `temperature` K (materials are taken at
    /// it), `gravity` m/s^2 (default standard gravity), `elements`
    /// "exact" (members with mass: violin, bounce and torsion modes) or
    /// "massless".
    #[staticmethod]
    #[pyo3(signature = (name, *, temperature=300.0, gravity=None, elements="exact"))]
    fn builder(
        py: Python<'_>,
        name: &str,
        temperature: f64,
        gravity: Option<f64>,
        elements: &str,
    ) -> PyResult<AssemblyBuilder> {
        let kind = match elements {
            "exact" => ElementKind::Exact,
            "massless" => ElementKind::Massless,
            other => {
                return Err(arg(
                    "elements",
                    format!("{other:?}: use \"exact\" or \"massless\""),
                )
                .into_pyerr(py))
            }
        };
        let mut b = Assembly::builder(name)
            .temperature(temperature)
            .element_kind(kind);
        if let Some(g) = gravity {
            b = b.gravity(g);
        }
        Ok(AssemblyBuilder(b))
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> &str {
        self.asm.name()
    }

    /// The number of body coordinates (6 per body).
    #[getter]
    fn n_dof(&self) -> usize {
        self.asm.n_dof()
    }

    /// The body coordinates, `body.DOF` (DOF in L T V R P Y).
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.asm.dof_names()
    }

    /// The modes below `fmax_hz`, as `gwsus modes` finds them
    /// (Wittrick-Williams on the dynamic stiffness), a list of Mode.
    fn modes<'py>(&self, py: Python<'py>, fmax_hz: f64) -> PyResult<Bound<'py, PyList>> {
        let modes = run(py, || Ok(self.asm.modes(fmax_hz)?))?;
        let cls = types(py)?.getattr("Mode")?;
        let out = PyList::empty(py);
        for m in modes {
            let kw = PyDict::new(py);
            kw.set_item("index", m.index)?;
            kw.set_item("frequency_hz", m.frequency_hz)?;
            kw.set_item("motion", m.motion.as_str())?;
            kw.set_item("direction", m.direction.as_str())?;
            kw.set_item("body", &m.body)?;
            kw.set_item("element", &m.element)?;
            kw.set_item("dof", m.dof.as_str())?;
            kw.set_item("group", m.group)?;
            kw.set_item("energy_fraction", m.energy_fraction)?;
            kw.set_item("loss_angle", m.loss_angle)?;
            kw.set_item("q", m.q)?;
            kw.set_item("dilution", m.dilution)?;
            kw.set_item("readout_effective_mass_kg", m.readout_effective_mass_kg)?;
            kw.set_item("shape", m.shape.into_pyarray(py))?;
            out.append(cls.call((), Some(&kw))?)?;
        }
        Ok(out)
    }

    /// The complex response `probe / drive` at `freq_hz` (as `gwsus tf
    /// --from DRIVE --to PROBE`): DRIVE is BODY.DOF, BODY@X,Y,Z.DIR or
    /// ground.DOF; PROBE is BODY.DOF, BODY@X,Y,Z.DIR or "readout".
    fn transfer<'py>(
        &self,
        py: Python<'py>,
        drive: &str,
        probe: &str,
        freq_hz: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let f = freqs(py, freq_hz)?;
        let h = run(py, || {
            let d = self.asm.parse_drive(drive)?;
            let p = self.asm.parse_probe(probe)?;
            Ok(self.asm.transfer(&d, &p, &f)?)
        })?;
        Ok(h.into_pyarray(py).into_any())
    }

    /// Suspension thermal noise at the readout, m/sqrt(Hz) (as `gwsus
    /// noise`): the total ASD, or with `breakdown=True` a NoiseSpectrum
    /// with the ASD by element, by mechanism and by motion.
    #[pyo3(signature = (freq_hz, breakdown=false))]
    fn thermal_noise<'py>(
        &self,
        py: Python<'py>,
        freq_hz: &Bound<'py, PyAny>,
        breakdown: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let f = freqs(py, freq_hz)?;
        if !breakdown {
            // the total alone: no per-element, per-mechanism evaluations
            // (`Assembly::thermal_noise_total`, 6x less work than the
            // breakdown)
            let total = run(py, || Ok(self.asm.thermal_noise_total(&f)?))?;
            return Ok(total.into_pyarray(py).into_any());
        }
        let s = run(py, || Ok(self.asm.thermal_noise(&f)?))?;
        let terms = |ts: Vec<gwsus::assembly::NoiseTerm>| -> PyResult<Bound<'py, PyDict>> {
            let d = PyDict::new(py);
            for t in ts {
                d.set_item(t.name, t.asd.into_pyarray(py))?;
            }
            Ok(d)
        };
        let kw = PyDict::new(py);
        kw.set_item("frequency_hz", s.frequency_hz.into_pyarray(py))?;
        kw.set_item("total", s.total.into_pyarray(py))?;
        kw.set_item("by_element", terms(s.by_element)?)?;
        kw.set_item("by_mechanism", terms(s.by_mechanism)?)?;
        kw.set_item("by_motion", terms(s.by_motion)?)?;
        types(py)?.getattr("NoiseSpectrum")?.call((), Some(&kw))
    }

    /// The lumped (massless-wire) state-space model x' = A x + B u,
    /// y = C x + D u (as `gwsus statespace`), a StateSpace.
    fn statespace<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let b = self.builder.clone().element_kind(ElementKind::Massless);
        let ss = run(py, move || Ok(b.build()?.lumped()?.state_space()?))?;
        let (ns, ni, no) = (ss.states.len(), ss.inputs.len(), ss.outputs.len());
        let mat = |m: &[Vec<f64>], r: usize, c: usize| {
            Array2::from_shape_fn((r, c), |(i, j)| m[i][j]).into_pyarray(py)
        };
        let kw = PyDict::new(py);
        kw.set_item("a", mat(&ss.a, ns, ns))?;
        kw.set_item("b", mat(&ss.b, ns, ni))?;
        kw.set_item("c", mat(&ss.c, no, ns))?;
        kw.set_item("d", mat(&ss.d, no, ni))?;
        kw.set_item("states", ss.states)?;
        kw.set_item("inputs", ss.inputs)?;
        kw.set_item("outputs", ss.outputs)?;
        types(py)?.getattr("StateSpace")?.call((), Some(&kw))
    }

    /// The exact complex response (violin modes included with exact
    /// elements) from each of `inputs` to each of `outputs` at `freq_hz`,
    /// as a python-control `FrequencyResponseData` (needs `pip install
    /// control`) on omega = 2 pi f with the port names. Inputs are drives
    /// (`BODY.DOF`, `BODY@X,Y,Z.DIR`, `ground.DOF`), outputs probes
    /// (`BODY.DOF`, `BODY@X,Y,Z.DIR`, `readout`); by default the ports of
    /// `statespace()`. One factorisation per frequency and output serves
    /// every input.
    #[pyo3(signature = (freq_hz, inputs=None, outputs=None))]
    fn to_frd<'py>(
        &self,
        py: Python<'py>,
        freq_hz: &Bound<'py, PyAny>,
        inputs: Option<Vec<String>>,
        outputs: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let f = freqs(py, freq_hz)?;
        let (inputs, outputs) = match (inputs, outputs) {
            (Some(i), Some(o)) => (i, o),
            (i, o) => {
                let b = self.builder.clone().element_kind(ElementKind::Massless);
                let ss = run(py, move || Ok(b.build()?.lumped()?.state_space()?))?;
                (i.unwrap_or(ss.inputs), o.unwrap_or(ss.outputs))
            }
        };
        let (ni, no, nf) = (inputs.len(), outputs.len(), f.len());
        let resp = run(py, || {
            let drives = inputs
                .iter()
                .map(|d| self.asm.parse_drive(d))
                .collect::<Result<Vec<_>, _>>()?;
            let mut out = Vec::with_capacity(no);
            for o in &outputs {
                let p = self.asm.parse_probe(o)?;
                out.push(self.asm.transfer_many(&drives, &p, &f)?);
            }
            Ok(out)
        })?;
        let arr = numpy::ndarray::Array3::from_shape_fn((no, ni, nf), |(o, i, k)| resp[o][i][k]);
        py.import("gwsus.pycontrol")?
            .getattr("frequency_response_data")?
            .call1((arr.into_pyarray(py), f.into_pyarray(py), inputs, outputs))
    }

    /// The static equilibrium: member tensions, section stresses and
    /// safety factors, spring loads and warnings (the `equilibrium` object
    /// of `gwsus statespace --json`), as plain dicts and lists.
    fn equilibrium<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, self.asm.equilibrium())
    }

    fn __repr__(&self) -> String {
        format!(
            "<gwsus.Assembly {:?}: {} bodies, {} members>",
            self.asm.name(),
            self.asm.bodies().len(),
            self.asm.members().len()
        )
    }
}

// ---------------------------------------------------------------- control

fn plane(py: Python<'_>, s: &str) -> PyResult<Plane> {
    match s {
        "s" => Ok(Plane::S),
        "f" => Ok(Plane::F),
        "n" => Ok(Plane::N),
        other => Err(arg(
            "plane",
            format!("{other:?}: use \"s\" (rad/s), \"f\" or \"n\" (Hz)"),
        )
        .into_pyerr(py)),
    }
}

/// A zero-pole-gain system, roots in rad/s in the s-plane (Rust `Zpk`).
#[pyclass(frozen, module = "gwsus")]
struct Zpk(RustZpk);

#[pymethods]
impl Zpk {
    /// `zeros` and `poles` in rad/s (complex roots in conjugate pairs) and
    /// the leading `gain`.
    #[new]
    fn new(
        py: Python<'_>,
        zeros: Vec<Complex64>,
        poles: Vec<Complex64>,
        gain: f64,
    ) -> PyResult<Self> {
        run(py, move || Ok(Zpk(RustZpk::new(zeros, poles, gain)?)))
    }
    /// Parse a Foton design string, `zpk([z..],[p..],k,"n")`.
    #[staticmethod]
    fn from_foton(py: Python<'_>, text: &str) -> PyResult<Self> {
        run(py, || Ok(Zpk(foton::parse(text)?)))
    }
    /// Zeros, rad/s.
    #[getter]
    fn zeros<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<Complex64>> {
        self.0.zeros.clone().into_pyarray(py)
    }
    /// Poles, rad/s.
    #[getter]
    fn poles<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<Complex64>> {
        self.0.poles.clone().into_pyarray(py)
    }
    /// The leading gain (not the DC gain).
    #[getter]
    fn gain(&self) -> f64 {
        self.0.gain
    }
    /// The gain at s = 0.
    fn dc_gain(&self) -> f64 {
        self.0.dc_gain()
    }
    /// The complex response at `freq_hz` (s = 2 pi i f).
    fn eval<'py>(
        &self,
        py: Python<'py>,
        freq_hz: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let f = freqs(py, freq_hz)?;
        let h = run(py, || Ok(self.0.response_hz(&f)))?;
        Ok(h.into_pyarray(py).into_any())
    }
    /// The Foton string in plane "n" (default), "f" or "s".
    #[pyo3(signature = (plane="n"))]
    fn to_foton(&self, py: Python<'_>, plane: &str) -> PyResult<String> {
        let p = self::plane(py, plane)?;
        run(py, || Ok(foton::format(&self.0, p)))
    }
    /// This system in series with `other` (the product of the transfer
    /// functions); also `a * b`.
    fn series(&self, other: &Zpk) -> Zpk {
        Zpk(self.0.series(&other.0))
    }
    fn __mul__(&self, other: &Zpk) -> Zpk {
        self.series(other)
    }
    /// This system as a python-control `TransferFunction` (needs
    /// `pip install control`): the same zeros, poles and leading gain.
    fn to_control<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("gwsus.pycontrol")?
            .getattr("zpk_to_control")?
            .call1((
                self.0.zeros.clone().into_pyarray(py),
                self.0.poles.clone().into_pyarray(py),
                self.0.gain,
            ))
    }
    fn __repr__(&self) -> String {
        format!(
            "gwsus.Zpk.from_foton({:?})",
            foton::format(&self.0, Plane::S)
        )
    }
}

// ------------------------------------------------------------ filters

fn filt(py: Python<'_>, f: impl FnOnce() -> Result<RustZpk, ControlError> + Send) -> PyResult<Zpk> {
    run(py, move || Ok(Zpk(f()?)))
}

/// A constant gain `k`.
#[pyfunction]
fn filter_gain(k: f64) -> Zpk {
    Zpk(filters::gain(k))
}
/// An integrator `2 pi f_unity / s`, unity gain at `f_unity_hz`.
#[pyfunction]
fn filter_integrator(py: Python<'_>, f_unity_hz: f64) -> PyResult<Zpk> {
    filt(py, || filters::integrator(f_unity_hz))
}
/// Lead/lag `(1 + a T s) / (1 + T s)`, `t_s` = T in s (thesis Table 5.3).
#[pyfunction]
fn filter_lead_lag(py: Python<'_>, a: f64, t_s: f64) -> PyResult<Zpk> {
    filt(py, || filters::lead_lag(a, t_s))
}
/// The thesis notch at `f0_hz` with quality factor `q` (Table 5.3).
#[pyfunction]
fn filter_thesis_notch(py: Python<'_>, f0_hz: f64, q: f64) -> PyResult<Zpk> {
    filt(py, || filters::thesis_notch(f0_hz, q))
}
/// A notch at `f0_hz`, quality factor `q`, depth `depth_db`.
#[pyfunction]
fn filter_notch(py: Python<'_>, f0_hz: f64, q: f64, depth_db: f64) -> PyResult<Zpk> {
    filt(py, || filters::notch(f0_hz, q, depth_db))
}
/// A resonant gain at `f0_hz`, quality factor `q`, height `gain_db`.
#[pyfunction]
fn filter_resonant_gain(py: Python<'_>, f0_hz: f64, q: f64, gain_db: f64) -> PyResult<Zpk> {
    filt(py, || filters::resonant_gain(f0_hz, q, gain_db))
}
/// A resonance (a pole pair) at `f0_hz` with quality factor `q`, unit DC gain.
#[pyfunction]
fn filter_resonance(py: Python<'_>, f0_hz: f64, q: f64) -> PyResult<Zpk> {
    filt(py, || filters::resonance(f0_hz, q))
}
/// `order` real poles at `f_hz`, unit DC gain.
#[pyfunction]
fn filter_lowpass(py: Python<'_>, f_hz: f64, order: usize) -> PyResult<Zpk> {
    filt(py, || filters::lowpass_poles(f_hz, order))
}
/// `order` real zeros at `f_hz`, unit DC gain.
#[pyfunction]
fn filter_zeros_term(py: Python<'_>, f_hz: f64, order: usize) -> PyResult<Zpk> {
    filt(py, || filters::zeros_term(f_hz, order))
}
/// A Butterworth low-pass of `order` with corner `f_hz`.
#[pyfunction]
fn filter_butterworth(py: Python<'_>, order: usize, f_hz: f64) -> PyResult<Zpk> {
    filt(py, || filters::butterworth_lowpass(order, f_hz))
}
/// An elliptic low-pass of `order`: pass-band ripple `rp_db`, stop-band
/// attenuation `rs_db`, pass-band edge `f_hz`.
#[pyfunction]
fn filter_elliptic(
    py: Python<'_>,
    order: usize,
    rp_db: f64,
    rs_db: f64,
    f_hz: f64,
) -> PyResult<Zpk> {
    filt(py, || filters::elliptic_lowpass(order, rp_db, rs_db, f_hz))
}
/// A de-emphasis from `corner_hz` flattening at `flat_hz`, `order` pairs.
#[pyfunction]
fn filter_deemphasis(py: Python<'_>, corner_hz: f64, flat_hz: f64, order: usize) -> PyResult<Zpk> {
    filt(py, || filters::deemphasis(corner_hz, flat_hz, order))
}

// ------------------------------------------------------------- loops

fn noise_path(py: Python<'_>, s: &str) -> PyResult<NoisePath> {
    Ok(match s {
        "plant" => NoisePath::Plant,
        "sensitivity" => NoisePath::Sensitivity,
        "closed_loop" => NoisePath::ClosedLoop,
        "force" => NoisePath::Force,
        "thesis_compensated" => NoisePath::ThesisCompensated,
        other => {
            return Err(arg(
                "path",
                format!(
                    "{other:?}: use \"plant\", \"sensitivity\", \"closed_loop\", \"force\" or \"thesis_compensated\""
                ),
            )
            .into_pyerr(py))
        }
    })
}

/// A noise source of a loop: `asd` is "urban" (the thesis's worst-case
/// urban seismic spectrum, m/sqrt(Hz)) or `(frequency_hz, asd)` arrays
/// (interpolated log-log); `path` the transfer it passes through
/// ("plant", "sensitivity", "closed_loop", "force",
/// "thesis_compensated"); `shaping` a Zpk in series.
#[pyclass(frozen, module = "gwsus")]
struct NoiseSource(RustNoiseSource);

#[pymethods]
impl NoiseSource {
    #[new]
    #[pyo3(signature = (name, asd, path="plant", shaping=None))]
    fn new(
        py: Python<'_>,
        name: &str,
        asd: &Bound<'_, PyAny>,
        path: &str,
        shaping: Option<PyRef<'_, Zpk>>,
    ) -> PyResult<Self> {
        let asd = if let Ok(s) = asd.extract::<String>() {
            if s != "urban" {
                return Err(arg(
                    "asd",
                    format!("{s:?}: use \"urban\" or (frequency_hz, asd) arrays"),
                )
                .into_pyerr(py));
            }
            Asd::Urban
        } else {
            let (f, a): (Vec<f64>, Vec<f64>) = asd.extract().map_err(|_| {
                arg(
                    "asd",
                    "give \"urban\" or a pair (frequency_hz, asd) of 1-D arrays",
                )
                .into_pyerr(py)
            })?;
            Asd::Table(f, a)
        };
        let mut n = RustNoiseSource::new(name, asd, noise_path(py, path)?);
        if let Some(z) = shaping {
            n = n.shaped(z.0.clone());
        }
        Ok(NoiseSource(n))
    }
    fn __repr__(&self) -> String {
        format!(
            "gwsus.NoiseSource({:?}, path={:?})",
            self.0.name, self.0.path
        )
    }
}

/// A negative-feedback loop (thesis sec. 5.5), as `gwsus loop` analyses
/// it: `plant` a Zpk (rational) or a pair `(frequency_hz, response)`
/// (sampled, complex), `controller` a Zpk (default 1; build it from
/// `gwsus.filters`), `grid_hz` the frequencies of the spectra (rational
/// plants only), `open_loop_unstable_poles` and `origin_poles` for a
/// sampled plant's Nyquist criterion, `noises` a list of NoiseSource.
/// Checked when built (a ModelError naming what is wrong).
#[pyclass(frozen, module = "gwsus")]
struct FeedbackLoop(RustFeedbackLoop);

#[pymethods]
impl FeedbackLoop {
    #[new]
    #[pyo3(signature = (name, plant, controller=None, *, grid_hz=None, open_loop_unstable_poles=None, origin_poles=0, noises=Vec::new()))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        name: &str,
        plant: &Bound<'_, PyAny>,
        controller: Option<PyRef<'_, Zpk>>,
        grid_hz: Option<Vec<f64>>,
        open_loop_unstable_poles: Option<usize>,
        origin_poles: usize,
        noises: Vec<PyRef<'_, NoiseSource>>,
    ) -> PyResult<Self> {
        let plant = if let Ok(z) = plant.cast::<Zpk>() {
            Plant::Rational(z.get().0.clone())
        } else {
            let (f, v): (Vec<f64>, Vec<Complex64>) = plant.extract().map_err(|_| {
                arg(
                    "plant",
                    "give a gwsus.Zpk or a pair (frequency_hz, response) of 1-D arrays",
                )
                .into_pyerr(py)
            })?;
            Plant::Sampled(
                gwsus::control::Response::new(f, v).map_err(|e| Fail::Loop(e).into_pyerr(py))?,
            )
        };
        let mut b = RustFeedbackLoop::builder(name)
            .plant(plant)
            .origin_poles(origin_poles);
        if let Some(c) = controller {
            b = b.controller(c.0.clone());
        }
        if let Some(g) = grid_hz {
            b = b.grid_hz(g);
        }
        if let Some(n) = open_loop_unstable_poles {
            b = b.open_loop_unstable_poles(n);
        }
        for n in noises {
            b = b.noise(n.0.clone());
        }
        run(py, move || b.build().map_err(Fail::Loop)).map(FeedbackLoop)
    }

    /// The loop's name.
    #[getter]
    fn name(&self) -> &str {
        self.0.name()
    }

    /// The controller (every filter in series), a Zpk.
    #[getter]
    fn controller(&self) -> Zpk {
        Zpk(self.0.controller().clone())
    }

    /// Analyse the loop (as `gwsus loop`): a dict with `analysis` (the
    /// crossings with their phase margins, gain margins, stability verdict
    /// and method, as `gwsus loop --json`), `frequency_hz`, `plant`,
    /// `controller`, `open_loop` (complex arrays on the grid) and `noises`
    /// (one dict per source: the RMS totals with their integration error
    /// estimates, and the arrays `open_asd`, `closed_asd`, `open_rms`,
    /// `closed_rms` on the grid).
    fn analyse<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = run(py, || self.0.analyse().map_err(Fail::Loop))?;
        let d = PyDict::new(py);
        d.set_item("name", self.0.name())?;
        d.set_item("analysis", to_python(py, &r.analysis)?)?;
        d.set_item("frequency_hz", r.freq_hz.clone().into_pyarray(py))?;
        d.set_item("plant", r.plant.clone().into_pyarray(py))?;
        d.set_item("controller", r.controller.clone().into_pyarray(py))?;
        d.set_item("open_loop", r.open_loop.clone().into_pyarray(py))?;
        let noises = PyList::empty(py);
        for n in &r.noises {
            let nd = to_python(py, n)?;
            nd.set_item("open_asd", n.open_asd.clone().into_pyarray(py))?;
            nd.set_item("closed_asd", n.closed_asd.clone().into_pyarray(py))?;
            nd.set_item("open_rms", n.open_rms.clone().into_pyarray(py))?;
            nd.set_item("closed_rms", n.closed_rms.clone().into_pyarray(py))?;
            noises.append(nd)?;
        }
        d.set_item("noises", noises)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("<gwsus.FeedbackLoop {:?}>", self.0.name())
    }
}

/// The margins and stability of the open loop `open_loop` (a Zpk): every
/// unity-gain crossing with its phase margin, every phase crossing with
/// its gain margin, the stability verdict from the closed-loop poles (as
/// `analysis` of `gwsus loop --json`).
#[pyfunction]
fn margins<'py>(py: Python<'py>, open_loop: &Zpk) -> PyResult<Bound<'py, PyAny>> {
    let l = open_loop.0.clone();
    let a = run(py, move || {
        gwsus::control::margins::analyse_rational(&l).map_err(Fail::Loop)
    })?;
    to_python(py, &a)
}

// ------------------------------------------------------------- studies

/// A parameter sweep (the Rust `study::Sweep`, as `gwsus sweep`): the
/// model text (an element-problem file or an assembly model), `vary` a
/// dict PATH -> SPEC (`"1 mm:4 mm:4"`, `"log:0.5 mm:20 mm:7"`, `"a, b"`,
/// docs/studies.md), `metrics` the metric names, `derive` PATH -> EXPR,
/// `constraints`, `grid` "product" (default) or "zip", `fmax_hz` the mode
/// metrics' search limit (default 5 kHz). `run(indices)` evaluates points
/// (in parallel, in order); the Python `gwsus.sweep` builds tables and
/// distributes the points over a Dask cluster.
#[pyclass(frozen, module = "gwsus")]
struct Sweep(gwsus::study::Sweep);

#[pymethods]
impl Sweep {
    #[new]
    #[pyo3(signature = (text, vary, metrics, *, derive=Vec::new(), constraints=Vec::new(), grid="product", fmax_hz=None, reference=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        text: &str,
        vary: Vec<(String, String)>,
        metrics: Vec<String>,
        derive: Vec<(String, String)>,
        constraints: Vec<String>,
        grid: &str,
        fmax_hz: Option<f64>,
        reference: Option<String>,
    ) -> PyResult<Self> {
        let g = match grid {
            "product" => gwsus::study::spec::Grid::Product,
            "zip" => gwsus::study::spec::Grid::Zip,
            other => {
                return Err(
                    arg("grid", format!("{other:?}: use \"product\" or \"zip\"")).into_pyerr(py),
                )
            }
        };
        let mut b = gwsus::study::Sweep::builder(text).grid(g);
        for (p, v) in &vary {
            b = b.vary(p, v);
        }
        for (p, e) in &derive {
            b = b.derive(p, e);
        }
        for m in &metrics {
            b = b.metric(m);
        }
        for c in &constraints {
            b = b.constraint(c);
        }
        if let Some(f) = fmax_hz {
            b = b.fmax_hz(f);
        }
        if let Some(r) = &reference {
            b = b.reference(r);
        }
        run(py, move || b.build().map_err(Fail::Study)).map(Sweep)
    }

    /// Number of points.
    fn __len__(&self) -> usize {
        self.0.len()
    }

    /// Parameter names (varied, then derived), as paths.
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

    /// Evaluate the points `indices` (default: all), in parallel (the GIL
    /// released); a list of dicts in the order of `indices` with `index`,
    /// `params` (path -> value, SI), `metrics` (name -> value, None where
    /// it is not finite or could not be computed),
    /// `feasible` and `errors`, as `gwsus sweep --json`'s `points`.
    #[pyo3(signature = (indices=None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        indices: Option<Vec<usize>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.0.len();
        let idx = indices.unwrap_or_else(|| (0..n).collect());
        if let Some(&bad) = idx.iter().find(|&&i| i >= n) {
            return Err(arg(
                "indices",
                format!(
                    "{bad} is not a point of this sweep (0 to {})",
                    n.saturating_sub(1)
                ),
            )
            .into_pyerr(py));
        }
        let names = self.metric_names();
        let points = run(py, || Ok(self.0.run(&idx, &|_| {})))?;
        // one conversion for sweeps and Monte Carlo (a non-finite metric is
        // None, as in the CLI's records)
        Ok(common::points_to_py(py, &points, &names)?.into_any())
    }

    /// The indices of shard `k` of `n` (every n-th point from k).
    fn shard(&self, py: Python<'_>, k: usize, n: usize) -> PyResult<Vec<usize>> {
        run(py, || self.0.shard(k, n).map_err(Fail::Study))
    }
}

/// Parse a Foton design string into a Zpk.
#[pyfunction]
fn foton_parse(py: Python<'_>, text: &str) -> PyResult<Zpk> {
    Zpk::from_foton(py, text)
}

/// The embedded material database (as `gwsus materials --json`), one dict
/// per material and temperature; with `temperature` (K) only those
/// tabulated at it.
#[pyfunction]
#[pyo3(signature = (temperature=None))]
fn materials<'py>(py: Python<'py>, temperature: Option<f64>) -> PyResult<Bound<'py, PyAny>> {
    let db = MaterialDb::embedded();
    let list: Vec<&gwsus::material::Material> = match temperature {
        Some(t) => db.at_temperature(t),
        None => db.all().iter().collect(),
    };
    to_python(py, &list)
}

/// Test-only: panic inside the library-call guard, to check that a panic
/// raises gwsus.InternalError instead of crossing into Python.
#[pyfunction]
fn _panic_for_test(py: Python<'_>) -> PyResult<()> {
    run(py, || -> Result<(), Fail> {
        panic!("deliberate test panic")
    })
}

/// The native module `gwsus._gwsus`.
#[pymodule]
fn _gwsus(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("ModelParseError", py.get_type::<ModelParseError>())?;
    m.add("FotonError", py.get_type::<FotonError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    m.add_class::<Cylinder>()?;
    m.add_class::<Cuboid>()?;
    m.add_class::<Body>()?;
    m.add_class::<EndPoint>()?;
    m.add_class::<Section>()?;
    m.add_class::<Blade>()?;
    m.add_class::<Element>()?;
    m.add_class::<SpringLoss>()?;
    m.add_class::<Spring>()?;
    m.add_class::<Readout>()?;
    m.add_class::<AssemblyBuilder>()?;
    m.add_class::<PyAssembly>()?;
    m.add_class::<Zpk>()?;
    chain::register(m)?;
    m.add_function(wrap_pyfunction!(foton_parse, m)?)?;
    m.add_class::<NoiseSource>()?;
    m.add_class::<Sweep>()?;
    m.add_class::<FeedbackLoop>()?;
    m.add_function(wrap_pyfunction!(margins, m)?)?;
    m.add_function(wrap_pyfunction!(filter_gain, m)?)?;
    m.add_function(wrap_pyfunction!(filter_integrator, m)?)?;
    m.add_function(wrap_pyfunction!(filter_lead_lag, m)?)?;
    m.add_function(wrap_pyfunction!(filter_thesis_notch, m)?)?;
    m.add_function(wrap_pyfunction!(filter_notch, m)?)?;
    m.add_function(wrap_pyfunction!(filter_resonant_gain, m)?)?;
    m.add_function(wrap_pyfunction!(filter_resonance, m)?)?;
    m.add_function(wrap_pyfunction!(filter_lowpass, m)?)?;
    m.add_function(wrap_pyfunction!(filter_zeros_term, m)?)?;
    m.add_function(wrap_pyfunction!(filter_butterworth, m)?)?;
    m.add_function(wrap_pyfunction!(filter_elliptic, m)?)?;
    m.add_function(wrap_pyfunction!(filter_deemphasis, m)?)?;
    m.add_function(wrap_pyfunction!(materials, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    element::register(m)?;
    loss::register(m)?;
    electrostatic::register(m)?;
    study::register(m)?;
    Ok(())
}
