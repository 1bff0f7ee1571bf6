//! The 1-D chain (`gwsus::isolation::chain1d`) and user materials from
//! Python: `gwsus.MaterialSpec` (a user material), `gwsus.StageDesc`, `gwsus.Chain1d`,
//! `gwsus.ChainResponse` and `gwsus.with_materials` (the materials of an
//! `AssemblyBuilder`). Registered by [`register`] (one line in `_gwsus`).
//!
//! Same rules as lib.rs: SI values, library errors as `gwsus.ModelError`
//! naming the field, no panic crosses into Python, computations release
//! the GIL.

use super::{arg, run, AssemblyBuilder, Blade, Fail};
use gwsus::isolation::chain1d::{Chain1d as RustChain, ChainError, StageDesc as RustStage};
use gwsus::material::{MaterialDb, MaterialError, MaterialSpec, SurfaceModel};
use gwsus::units::Quantity;
use num_complex::Complex64;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

impl From<ChainError> for Fail {
    fn from(e: ChainError) -> Self {
        match e {
            ChainError::Invalid { field, reason } => Fail::Arg(field, reason),
            ChainError::Parse(m) => Fail::Arg("chain".into(), m),
        }
    }
}

/// A material error as a failure naming `material.NAME[.FIELD]`.
fn material_fail(e: MaterialError) -> Fail {
    let field = match &e {
        MaterialError::Missing { name, field } | MaterialError::Invalid { name, field, .. } => {
            format!("material.{name}.{field}")
        }
        MaterialError::Unknown { name, .. } | MaterialError::NotAtTemperature { name, .. } => {
            format!("material.{name}")
        }
        MaterialError::Parse(_) => "material".into(),
    };
    Fail::Arg(field, e.to_string())
}

/// The embedded database, parsed once per process (a clone of it: parsing
/// its TOML took most of a small chain's build).
fn embedded() -> MaterialDb {
    static DB: std::sync::OnceLock<MaterialDb> = std::sync::OnceLock::new();
    DB.get_or_init(MaterialDb::embedded).clone()
}

/// A database with `materials` added in order (later ones may use earlier
/// ones as `base`), starting from `db`.
fn with_specs(db: MaterialDb, materials: &[MaterialSpec]) -> Result<MaterialDb, Fail> {
    db.with_overrides(materials).map_err(material_fail)
}

// ---------------------------------------------------------------- material

/// A material defined from Python (a file's `[[material]]`; Rust
/// `MaterialSpec`), SI values: density kg/m^3, moduli and strengths Pa,
/// thermal expansion and dlne_dt 1/K, conductivity W/(m K), specific heat
/// J/(kg K), dissipation depth m, temperature K. Fields not given come from
/// `base` (a database material); without a base every property but
/// `dlne_dt` (0), `working_stress` (0.25) and the surface model (`"depth"`
/// when a dissipation depth is given, else `"none"`) is required. Checked
/// when made: a wrong value raises ModelError naming `material.NAME.FIELD`.
#[pyclass(frozen, module = "gwsus", name = "MaterialSpec")]
pub(crate) struct Material {
    spec: MaterialSpec,
    resolved: gwsus::material::Material,
}

fn q<D: gwsus::units::Dimension>(v: Option<f64>) -> Option<Quantity<D>> {
    v.map(Quantity::new)
}

#[pymethods]
impl Material {
    #[new]
    #[pyo3(signature = (name, *, base=None, description=None, temperature=None, density=None,
        youngs_modulus=None, poisson_ratio=None, breaking_strength=None, loss_bulk=None,
        surface_model=None, dissipation_depth=None, thermal_expansion=None,
        thermal_conductivity=None, specific_heat=None, dlne_dt=None, working_stress=None,
        source=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        name: String,
        base: Option<String>,
        description: Option<String>,
        temperature: Option<f64>,
        density: Option<f64>,
        youngs_modulus: Option<f64>,
        poisson_ratio: Option<f64>,
        breaking_strength: Option<f64>,
        loss_bulk: Option<f64>,
        surface_model: Option<&str>,
        dissipation_depth: Option<f64>,
        thermal_expansion: Option<f64>,
        thermal_conductivity: Option<f64>,
        specific_heat: Option<f64>,
        dlne_dt: Option<f64>,
        working_stress: Option<f64>,
        source: Option<std::collections::BTreeMap<String, String>>,
    ) -> PyResult<Self> {
        let surface_model = match surface_model {
            None => None,
            Some("none") => Some(SurfaceModel::None),
            Some("depth") => Some(SurfaceModel::Depth),
            Some("niobium") => Some(SurfaceModel::Niobium),
            Some(o) => {
                return Err(arg(
                    &format!("material.{name}.surface_model"),
                    format!("{o:?}: use \"none\", \"depth\" or \"niobium\""),
                )
                .into_pyerr(py))
            }
        };
        let spec = MaterialSpec {
            name,
            base,
            description,
            temperature: q(temperature),
            density: q(density),
            youngs_modulus: q(youngs_modulus),
            poisson_ratio: q(poisson_ratio),
            breaking_strength: q(breaking_strength),
            loss_bulk: q(loss_bulk),
            surface_model,
            dissipation_depth: q(dissipation_depth),
            thermal_expansion: q(thermal_expansion),
            thermal_conductivity: q(thermal_conductivity),
            specific_heat: q(specific_heat),
            dlne_dt: q(dlne_dt),
            working_stress: q(working_stress),
            source: source.unwrap_or_default(),
        };
        let s = spec.clone();
        let resolved = run(py, move || embedded().resolve(&s).map_err(material_fail))?;
        Ok(Material { spec, resolved })
    }

    /// The material's name.
    #[getter]
    fn name(&self) -> &str {
        &self.resolved.name
    }

    /// The temperature its properties hold at, K.
    #[getter]
    fn temperature(&self) -> f64 {
        self.resolved.temperature_k
    }

    /// Every resolved property, SI (as a `gwsus.materials()` entry).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        super::to_python(py, &self.resolved)
    }

    fn __repr__(&self) -> String {
        format!(
            "<gwsus.MaterialSpec {:?} at {} K>",
            self.resolved.name, self.resolved.temperature_k
        )
    }
}

fn specs(materials: Option<Vec<PyRef<'_, Material>>>) -> Vec<MaterialSpec> {
    materials
        .unwrap_or_default()
        .iter()
        .map(|m| m.spec.clone())
        .collect()
}

/// Add `materials` (a list of MaterialSpec, in order) to an Assembly builder's
/// database, replacing any of the same name and temperature; returns the
/// builder. Elements and bodies then name them as database materials.
#[pyfunction]
fn with_materials<'py>(
    py: Python<'py>,
    builder: Bound<'py, AssemblyBuilder>,
    materials: Vec<PyRef<'py, Material>>,
) -> PyResult<Bound<'py, AssemblyBuilder>> {
    let s = specs(Some(materials));
    let db = builder.borrow().0.material_db();
    let db = run(py, move || with_specs(db, &s))?;
    Ok(AssemblyBuilder::with(builder, |b| b.materials(db)))
}

/// Set an Assembly builder's thermoelastic strength of wire and fibre
/// sections (the file's `[model] thermoelastic`): `"linear"` (thesis eq.
/// 2.9, the default) or `"stress"` (each section's equilibrium stress,
/// Cagnoli and Willems 2002, as pygwinc and the 1-D chain); returns the
/// builder.
#[pyfunction]
fn with_thermoelastic<'py>(
    py: Python<'py>,
    builder: Bound<'py, AssemblyBuilder>,
    kind: &str,
) -> PyResult<Bound<'py, AssemblyBuilder>> {
    use gwsus::assembly::Thermoelastic;
    let t = match kind {
        "linear" => Thermoelastic::Linear,
        "stress" => Thermoelastic::Stress,
        o => {
            return Err(arg(
                "model.thermoelastic",
                format!("{o:?}: use \"linear\" or \"stress\""),
            )
            .into_pyerr(py))
        }
    };
    Ok(AssemblyBuilder::with(builder, |b| b.thermoelastic(t)))
}

// ---------------------------------------------------------------- chain

/// One stage of a 1-D chain (Rust `StageDesc`), SI values: `mass` kg of
/// the stage's body, `length` m of its wires, `wires` their number,
/// `material` a database or user material, `radius` m (a tapered fibre's
/// middle radius); `taper` (end_radius, end_length) m, `ribbon` (width,
/// thickness) m instead of round wires, `dilution` a given dilution
/// factor of the horizontal loss (default L / d_bend), `blade` a Blade
/// (stiffness and loss; vertical, in series), `temperature` K (default the
/// chain's), `continuum` the distributed-mass wire model (violin and
/// bounce modes), `wire_vertical=False` leaves the wires' axial compliance
/// out of a lumped stage's vertical spring (pygwinc's upper stages).
#[pyclass(frozen, module = "gwsus")]
pub(crate) struct StageDesc(RustStage);

#[pymethods]
impl StageDesc {
    #[new]
    #[pyo3(signature = (name, mass, length, wires, material, radius=None, *, taper=None,
        ribbon=None, dilution=None, blade=None, temperature=None, continuum=false,
        wire_vertical=true))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        name: &str,
        mass: f64,
        length: f64,
        wires: usize,
        material: &str,
        radius: Option<f64>,
        taper: Option<(f64, f64)>,
        ribbon: Option<(f64, f64)>,
        dilution: Option<f64>,
        blade: Option<PyRef<'_, Blade>>,
        temperature: Option<f64>,
        continuum: bool,
        wire_vertical: bool,
    ) -> PyResult<Self> {
        let radius = match (radius, ribbon) {
            (Some(r), _) => r,
            // a ribbon stage's radius is not used
            (None, Some((w, _))) => w,
            (None, None) => {
                return Err(arg(
                    &format!("stage.{name}.radius"),
                    "give the wire radius (or `ribbon=(width, thickness)`)",
                )
                .into_pyerr(py))
            }
        };
        let mut s = RustStage::new(name, mass, length, wires, material, radius);
        s.taper = taper;
        s.ribbon = ribbon;
        s.dilution = dilution;
        s.blade = blade.map(|b| b.0.clone());
        s.temperature_k = temperature;
        s.continuum = continuum;
        s.wire_vertical = wire_vertical;
        Ok(StageDesc(s))
    }

    /// The stage's name.
    #[getter]
    fn name(&self) -> &str {
        &self.0.name
    }

    fn __repr__(&self) -> String {
        format!("{:?}", self.0)
    }
}

/// A 1-D cascaded-stage suspension (Rust `Chain1d`; a quad reduced to its
/// longitudinal and vertical motions, pygwinc's `suspQuad` physics):
/// `stages` top first, `temperature` K of every stage without its own,
/// `gravity` m/s^2 (default standard), `vh_coupling` the vertical-to-beam
/// angle theta, rad, `stress_thermoelastic` the wires' stress-dependent
/// thermoelastic strength (Cagnoli and Willems 2002, as pygwinc) or the
/// linear one, `materials` user materials (a list of MaterialSpec) added to the
/// embedded database. Checked when made: a wrong value raises ModelError
/// naming `stage.NAME.FIELD`.
#[pyclass(frozen, module = "gwsus", name = "Chain1d")]
pub(crate) struct PyChain(RustChain);

#[pymethods]
impl PyChain {
    #[new]
    #[pyo3(signature = (name, stages, *, temperature=300.0, gravity=None, vh_coupling=0.0,
        stress_thermoelastic=true, materials=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        name: &str,
        stages: Vec<PyRef<'_, StageDesc>>,
        temperature: f64,
        gravity: Option<f64>,
        vh_coupling: f64,
        stress_thermoelastic: bool,
        materials: Option<Vec<PyRef<'_, Material>>>,
    ) -> PyResult<Self> {
        let s = specs(materials);
        let mut b = RustChain::builder(name)
            .temperature(temperature)
            .vh_coupling(vh_coupling)
            .stress_thermoelastic(stress_thermoelastic);
        if let Some(g) = gravity {
            b = b.gravity(g);
        }
        for st in &stages {
            b = b.stage(st.0.clone());
        }
        run(py, move || {
            let db = with_specs(embedded(), &s)?;
            Ok(PyChain(b.materials(db).build()?))
        })
    }

    /// The chain's name.
    #[getter]
    fn name(&self) -> &str {
        &self.0.name
    }

    /// The vertical-to-beam coupling angle, rad.
    #[getter]
    fn theta(&self) -> f64 {
        self.0.theta
    }

    /// The stage names, top first.
    #[getter]
    fn stage_names(&self) -> Vec<String> {
        self.0.stages.iter().map(|s| s.name.clone()).collect()
    }

    /// Per stage (top first) a dict of its resolved values: `tension_n`
    /// per wire, `dilution` (given or L / d_bend), `bending_length_m`,
    /// `temperature_k`, `material`, `mass_kg`, `length_m`, `wires`.
    fn stages<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyList>> {
        let out = pyo3::types::PyList::empty(py);
        for s in &self.0.stages {
            let d = pyo3::types::PyDict::new(py);
            d.set_item("name", &s.name)?;
            d.set_item("mass_kg", s.mass_kg)?;
            d.set_item("length_m", s.length_m)?;
            d.set_item("wires", s.n_wires)?;
            d.set_item("material", &s.material.name)?;
            d.set_item("temperature_k", s.temperature_k)?;
            d.set_item("tension_n", s.tension_n)?;
            d.set_item("dilution", s.dilution_factor())?;
            d.set_item("bending_length_m", s.bending_length())?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// Transfer functions and thermal noise on `freq_hz` (a number, a 1-D
    /// array-like or a spec like "5:3000:3000", Hz), all losses on; a
    /// ChainResponse. Releases the GIL.
    fn response(&self, py: Python<'_>, freq_hz: &Bound<'_, PyAny>) -> PyResult<ChainResponse> {
        let f = super::freqs(py, freq_hz)?;
        let r = run(py, || Ok(self.0.response(&f)?))?;
        let rows = |v: Vec<Vec<f64>>| {
            let (n, m) = (v.len(), f.len());
            Array2::from_shape_fn((n, m), |(i, j)| v[i][j])
                .into_pyarray(py)
                .unbind()
        };
        Ok(ChainResponse {
            noise_h: rows(r.noise_h),
            noise_v: rows(r.noise_v),
            freq_hz: r.freq_hz.into_pyarray(py).unbind(),
            h_tf: r.h_tf.into_pyarray(py).unbind(),
            v_tf: r.v_tf.into_pyarray(py).unbind(),
            noise: r.noise.into_pyarray(py).unbind(),
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "<gwsus.Chain1d {:?}: {} stages>",
            self.0.name,
            self.0.stages.len()
        )
    }
}

/// A chain's outputs on a frequency grid (Rust `ChainResponse`): `h_tf`
/// and `v_tf` the longitudinal and vertical force -> displacement
/// transfer functions of the last stage, m/N (complex); `noise` the
/// thermal-noise PSD along the beam at the last stage, m^2/Hz; `noise_h`,
/// `noise_v` its horizontal and vertical (theta^2 included) parts by
/// spring, shape (stages, frequencies), top first.
#[pyclass(frozen, module = "gwsus")]
pub(crate) struct ChainResponse {
    freq_hz: Py<PyArray1<f64>>,
    h_tf: Py<PyArray1<Complex64>>,
    v_tf: Py<PyArray1<Complex64>>,
    noise: Py<PyArray1<f64>>,
    noise_h: Py<PyArray2<f64>>,
    noise_v: Py<PyArray2<f64>>,
}

#[pymethods]
impl ChainResponse {
    /// Frequencies, Hz.
    #[getter]
    fn freq_hz(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.freq_hz.clone_ref(py)
    }
    /// Longitudinal force -> displacement of the last stage, m/N.
    #[getter]
    fn h_tf(&self, py: Python<'_>) -> Py<PyArray1<Complex64>> {
        self.h_tf.clone_ref(py)
    }
    /// Vertical force -> displacement of the last stage, m/N.
    #[getter]
    fn v_tf(&self, py: Python<'_>) -> Py<PyArray1<Complex64>> {
        self.v_tf.clone_ref(py)
    }
    /// Thermal-noise PSD along the beam, m^2/Hz.
    #[getter]
    fn noise(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.noise.clone_ref(py)
    }
    /// Horizontal part by spring, (stages, frequencies), m^2/Hz.
    #[getter]
    fn noise_h(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.noise_h.clone_ref(py)
    }
    /// Vertical part by spring (theta^2 included), m^2/Hz.
    #[getter]
    fn noise_v(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.noise_v.clone_ref(py)
    }
}

/// Register the chain and material API in the native module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Material>()?;
    m.add_class::<StageDesc>()?;
    m.add_class::<PyChain>()?;
    m.add_class::<ChainResponse>()?;
    m.add_function(wrap_pyfunction!(with_materials, m)?)?;
    m.add_function(wrap_pyfunction!(with_thermoelastic, m)?)?;
    Ok(())
}
