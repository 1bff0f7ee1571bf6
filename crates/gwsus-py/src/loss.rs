//! The loss models of thesis ch. 2 (`gwsus loss`), the cryogenic fibre
//! sizing of eq. 2.11 (`gwsus cryo`) and the material table from Python.

use crate::common::{finite, run_msg, to_py, Msg};
use crate::freqs;
use gwsus::material::loss::{loss_breakdown, thermoelastic_peak_hz, LossBreakdown, LossOptions};
use gwsus::material::MaterialDb;
use gwsus::noise::cryo::CryoInputs;
use gwsus::section::{BendDir, Motion, Profile};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The loss angle of one element by mechanism at `freq_hz` (as `gwsus
/// loss --json`; thesis sec. 2.3): bulk, surface (eqs. 2.5-2.7 or
/// niobium's law), thermoelastic (eqs. 2.8-2.10) and their sum. Give one
/// shape: `fibre_radius`, `ribbon_thickness` with `ribbon_width`, or
/// `tube_outer_radius` with `tube_wall` (m). `motion` is "bending",
/// "bending-width", "axial" or "torsion"; `tension` (N) turns on the
/// tension-dependent thermoelastic strength; `temperature` (K) picks the
/// material entry. A dict with the CLI's keys, `points` replaced by the
/// arrays `frequency_hz`, `bulk`, `surface`, `thermoelastic`, `total`.
#[pyfunction]
#[pyo3(signature = (material, freq_hz, *, fibre_radius=None, ribbon_thickness=None, ribbon_width=None, tube_outer_radius=None, tube_wall=None, elements=1, tension=None, temperature=None, motion="bending"))]
#[allow(clippy::too_many_arguments)]
fn loss<'py>(
    py: Python<'py>,
    material: &str,
    freq_hz: &Bound<'py, PyAny>,
    fibre_radius: Option<f64>,
    ribbon_thickness: Option<f64>,
    ribbon_width: Option<f64>,
    tube_outer_radius: Option<f64>,
    tube_wall: Option<f64>,
    elements: usize,
    tension: Option<f64>,
    temperature: Option<f64>,
    motion: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let f = freqs(py, freq_hz)?;
    let (mot, motion_name) = match motion {
        "bending" => (Motion::Bending(BendDir::AcrossThickness), "bending"),
        "bending-width" => (Motion::Bending(BendDir::AcrossWidth), "bending-width"),
        "axial" | "stretch" => (Motion::Stretch, "axial"),
        "torsion" => (Motion::Torsion, "torsion"),
        o => {
            return Err(Msg::field(
                "motion",
                format!(
                    "motion: {o:?}: use \"bending\", \"bending-width\", \"axial\" or \"torsion\""
                ),
            )
            .into_pyerr(py))
        }
    };
    let material = material.to_string();
    let (out, points, warning) = run_msg(py, move || {
        let db = MaterialDb::embedded();
        let m = match temperature {
            Some(t) => db.get_at(&material, t),
            None => db.get(&material),
        }
        .map_err(|e| Msg::field("material", format!("material: {e}")))?;
        let profile = Profile::one_of(
            fibre_radius,
            ribbon_thickness.zip(ribbon_width),
            tube_outer_radius.zip(tube_wall),
        )
        .ok_or_else(|| {
            Msg::new(
                "give one shape: fibre_radius, ribbon_thickness with ribbon_width, or tube_outer_radius with tube_wall",
            )
        })?;
        profile.validate().map_err(Msg::new)?;
        if f.is_empty() {
            return Err(Msg::field(
                "freq_hz",
                "freq_hz: give at least one positive frequency",
            ));
        }
        if elements < 1 {
            return Err(Msg::field("elements", "elements: must be at least 1"));
        }
        let stress = tension.map(|t| t / profile.area());
        let mut warning = None;
        if let Some(s) = stress {
            if s > m.breaking_strength_pa {
                return Err(Msg::field(
                    "tension",
                    format!(
                        "tension: stress {:.4e} Pa exceeds the breaking strength of {} ({:.4e} Pa)",
                        s, m.name, m.breaking_strength_pa
                    ),
                ));
            }
            if s > m.working_stress_pa() {
                warning = Some(format!(
                    "stress {:.4e} Pa is above the working stress of {} ({:.0} % of breaking, {:.4e} Pa; thesis sec. 2.3.1)",
                    s,
                    m.name,
                    m.working_stress_fraction * 100.0,
                    m.working_stress_pa()
                ));
            }
        }
        let opts = LossOptions {
            n_elements: elements,
            temperature_k: None,
            nonlinear_stress_pa: stress,
        };
        let points: Vec<LossBreakdown> = f
            .iter()
            .map(|&fr| loss_breakdown(m, &profile, mot, fr, &opts))
            .collect();
        let head = LossHead {
            material: m.name.clone(),
            temperature_k: m.temperature_k,
            motion: motion_name,
            profile,
            n_elements: elements,
            stress_pa: stress,
            thermoelastic_peak_hz: thermoelastic_peak_hz(m, &profile, mot),
        };
        finite(&LossCheck {
            head: &head,
            points: &points,
        })?;
        Ok((head, points, warning))
    })?;
    if let Some(w) = warning {
        PyErr::warn(
            py,
            &py.get_type::<pyo3::exceptions::PyUserWarning>(),
            &std::ffi::CString::new(w).unwrap_or_default(),
            1,
        )?;
    }
    let d = to_py(py, &out)?.cast_into::<PyDict>()?;
    let col = |g: fn(&LossBreakdown) -> f64| points.iter().map(g).collect::<Vec<f64>>();
    d.set_item("frequency_hz", col(|p| p.frequency_hz).into_pyarray(py))?;
    d.set_item("bulk", col(|p| p.bulk).into_pyarray(py))?;
    d.set_item("surface", col(|p| p.surface).into_pyarray(py))?;
    d.set_item("thermoelastic", col(|p| p.thermoelastic).into_pyarray(py))?;
    d.set_item("total", col(|p| p.total).into_pyarray(py))?;
    Ok(d)
}

/// The scalar part of `gwsus loss --json`.
#[derive(serde::Serialize)]
struct LossHead {
    material: String,
    temperature_k: f64,
    motion: &'static str,
    profile: Profile,
    n_elements: usize,
    stress_pa: Option<f64>,
    thermoelastic_peak_hz: Option<f64>,
}

/// The whole `gwsus loss --json` document, for the finite check.
#[derive(serde::Serialize)]
struct LossCheck<'a> {
    #[serde(flatten)]
    head: &'a LossHead,
    points: &'a [LossBreakdown],
}

/// `gwsus cryo --json`.
#[derive(serde::Serialize)]
struct CryoOut {
    fibre_radius_m: f64,
    element_area_m2: f64,
    material: String,
    material_temperature_k: f64,
    conductivity_w_per_m_k: f64,
    conduction_w_per_k: f64,
    radiation_w_per_k: f64,
    inputs: CryoInputs,
}

/// The radius of `elements` round fibres of `material` and `length` (m)
/// that hold a mirror (`mirror_radius`, `mirror_thickness`, m) at
/// `mirror_temperature` over a bath at `bath_temperature` (K) with
/// `absorbed_power` (W) absorbed (thesis eq. 2.11, conduction plus the
/// mirror's radiation; as `gwsus cryo --json`). The conductivity is the
/// database's at `conductivity_temperature` (default the mirror's).
#[pyfunction]
#[pyo3(signature = (material, *, absorbed_power, mirror_temperature, bath_temperature, length, mirror_radius, mirror_thickness, elements, conductivity_temperature=None))]
#[allow(clippy::too_many_arguments)]
fn cryo<'py>(
    py: Python<'py>,
    material: &str,
    absorbed_power: f64,
    mirror_temperature: f64,
    bath_temperature: f64,
    length: f64,
    mirror_radius: f64,
    mirror_thickness: f64,
    elements: usize,
    conductivity_temperature: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let material = material.to_string();
    let out = run_msg(py, move || {
        if mirror_temperature <= bath_temperature {
            return Err(Msg::field(
                "mirror_temperature",
                format!(
                    "mirror_temperature {mirror_temperature} K: must be above bath_temperature {bath_temperature} K for heat to flow out"
                ),
            ));
        }
        if elements < 1 {
            return Err(Msg::field("elements", "elements: must be at least 1"));
        }
        let db = MaterialDb::embedded();
        let tk = conductivity_temperature.unwrap_or(mirror_temperature);
        let m = db.get_at(&material, tk).map_err(|e| {
            Msg::field(
                "material",
                format!(
                    "material (use conductivity_temperature to pick a tabulated temperature): {e}"
                ),
            )
        })?;
        let inputs = CryoInputs {
            absorbed_power_w: absorbed_power,
            mirror_temperature_k: mirror_temperature,
            bath_temperature_k: bath_temperature,
            length_m: length,
            mirror_radius_m: mirror_radius,
            mirror_thickness_m: mirror_thickness,
            n_elements: elements,
            conductivity_w_per_m_k: m.thermal_conductivity_w_per_m_k,
        };
        let area = inputs.element_area_m2().map_err(Msg::new)?;
        let out = CryoOut {
            fibre_radius_m: inputs.fibre_radius_m().map_err(Msg::new)?,
            element_area_m2: area,
            material: m.name.clone(),
            material_temperature_k: m.temperature_k,
            conductivity_w_per_m_k: m.thermal_conductivity_w_per_m_k,
            conduction_w_per_k: inputs.conduction_w_per_k(area),
            radiation_w_per_k: inputs.radiative_conductance_w_per_k(),
            inputs,
        };
        finite(&out)?;
        Ok(out)
    })?;
    to_py(py, &out)
}

/// The material table as dicts of properties (SI), keyed by name: each
/// material's default entry, or with `temperature` (K) the entries
/// tabulated at it (the Python `gwsus.materials` makes them dataclasses).
#[pyfunction]
#[pyo3(signature = (temperature=None))]
fn material_table<'py>(py: Python<'py>, temperature: Option<f64>) -> PyResult<Bound<'py, PyDict>> {
    let db = MaterialDb::embedded();
    let d = PyDict::new(py);
    let list: Vec<&gwsus::material::Material> = match temperature {
        Some(t) => db.at_temperature(t),
        None => {
            let mut names: Vec<&str> = Vec::new();
            for m in db.all() {
                if !names.contains(&m.name.as_str()) {
                    names.push(m.name.as_str());
                }
            }
            names.into_iter().filter_map(|n| db.get(n).ok()).collect()
        }
    };
    for m in list {
        let md = to_py(py, m)?;
        md.set_item("shear_modulus_pa", m.shear_modulus_pa())?;
        md.set_item("working_stress_pa", m.working_stress_pa())?;
        md.set_item("thermal_diffusivity_m2_s", m.thermal_diffusivity_m2_s())?;
        d.set_item(&m.name, md)?;
    }
    Ok(d)
}

/// Register the loss, cryo and material bindings.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(loss, m)?)?;
    m.add_function(wrap_pyfunction!(cryo, m)?)?;
    m.add_function(wrap_pyfunction!(material_table, m)?)
}
