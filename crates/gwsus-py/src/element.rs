//! Element problems from Python (`gwsus modes FILE` and `gwsus
//! violin-noise FILE` on an element-problem file, docs/elements.md): one
//! element between two end conditions under a tension, its modes with
//! dilution, loss and Q (thesis ch. 3), and the thermal noise at an end,
//! exact (fluctuation-dissipation) and as the modal sum of thesis eq. 3.9.

use crate::common::{apply_sets, finite, model_source, run_msg, set_args, Msg};
use crate::{axis, freqs, Section};
use gwsus::element::noise::End;
use gwsus::element::{ElementError, ElementProblem as RustProblem, EndCondition};
use gwsus::material::MaterialDb;
use gwsus::model::element::ElementFile;
use gwsus::modes::{Axis, ModeMotion, ModeOptions};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn element_msg(e: ElementError) -> Msg {
    match &e {
        ElementError::Invalid { field, .. } => {
            let f = field.clone();
            Msg::field(&f, e)
        }
        _ => Msg::new(e),
    }
}

/// An end condition: "clamped", "pinned", "free", or a dict with any of
/// `mass` (kg), `inertia` (kg m^2), `spring` (N/m), `rotational_spring`
/// (N m/rad) for a body on springs.
fn end_condition(which: &str, e: &Bound<'_, PyAny>) -> Result<EndCondition, Msg> {
    if let Ok(s) = e.extract::<String>() {
        return match s.as_str() {
            "clamped" => Ok(EndCondition::clamped()),
            "pinned" => Ok(EndCondition::pinned()),
            "free" => Ok(EndCondition::body(0.0, 0.0, 0.0, 0.0)),
            o => Err(Msg::field(
                which,
                format!(
                    "{which} = {o:?}: give \"clamped\", \"pinned\", \"free\" or {{ mass, inertia, spring, rotational_spring }}"
                ),
            )),
        };
    }
    let d = e.cast::<PyDict>().map_err(|_| {
        Msg::field(
            which,
            format!("{which}: give \"clamped\", \"pinned\", \"free\" or a dict {{ mass, inertia, spring, rotational_spring }}"),
        )
    })?;
    let mut v = [0.0; 4];
    for (k, x) in d.iter() {
        let k: String = k
            .extract()
            .map_err(|_| Msg::field(which, "keys must be str"))?;
        let i = match k.as_str() {
            "mass" => 0,
            "inertia" => 1,
            "spring" => 2,
            "rotational_spring" => 3,
            o => {
                return Err(Msg::field(
                    which,
                    format!("{which}.{o}: unknown; use mass, inertia, spring, rotational_spring"),
                ))
            }
        };
        v[i] = x
            .extract()
            .map_err(|_| Msg::field(which, format!("{which}.{k}: give a number (SI)")))?;
    }
    Ok(EndCondition::body(v[0], v[1], v[2], v[3]))
}

/// One element and its end conditions under a static tension (Rust
/// `element::ElementProblem`; the `[element]` of an element-problem file,
/// docs/elements.md). Build it from `gwsus.Section`s (top first) with
/// `tension` (N) or `load` (kg carried, shared by `n_elements`), or load a
/// file with `ElementProblem.from_toml`.
#[pyclass(frozen, module = "gwsus")]
pub(crate) struct ElementProblem(RustProblem);

#[pymethods]
impl ElementProblem {
    #[new]
    #[pyo3(signature = (name, sections, *, tension=None, load=None, top=None, bottom=None, temperature=None, n_elements=1, poisson=false, allow_thin_sections=false, nonlinear_thermoelastic=false))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        name: &str,
        sections: Vec<PyRef<'_, Section>>,
        tension: Option<f64>,
        load: Option<f64>,
        top: Option<&Bound<'_, PyAny>>,
        bottom: Option<&Bound<'_, PyAny>>,
        temperature: Option<f64>,
        n_elements: usize,
        poisson: bool,
        allow_thin_sections: bool,
        nonlinear_thermoelastic: bool,
    ) -> PyResult<Self> {
        let ends = (|| -> Result<(EndCondition, EndCondition), Msg> {
            Ok((
                top.map(|t| end_condition("top", t))
                    .transpose()?
                    .unwrap_or_else(EndCondition::clamped),
                bottom
                    .map(|b| end_condition("bottom", b))
                    .transpose()?
                    .unwrap_or_else(EndCondition::clamped),
            ))
        })()
        .map_err(|m| m.into_pyerr(py))?;
        let descs: Vec<gwsus::assembly::builder::SectionDesc> =
            sections.iter().map(|s| s.0.clone()).collect();
        let name = name.to_string();
        run_msg(py, move || {
            let db = MaterialDb::embedded();
            let mut secs = Vec::new();
            for (i, s) in descs.iter().enumerate() {
                let m = match temperature {
                    Some(t) => db.get_at(s.material_name(), t),
                    None => db.get(s.material_name()),
                }
                .map_err(|e| {
                    let f = format!("sections[{i}].material");
                    Msg::field(&f, format!("{f}: {e}"))
                })?;
                secs.push(gwsus::element::Section {
                    length: s.length_m(),
                    profile: s.profile(),
                    material: m.clone(),
                    angle: s.angle_rad(),
                });
            }
            let mut b = RustProblem::builder(name)
                .sections(secs)
                .poisson(poisson)
                .n_elements(n_elements)
                .allow_thin_sections(allow_thin_sections)
                .nonlinear_thermoelastic(nonlinear_thermoelastic)
                .top(ends.0)
                .bottom(ends.1);
            if let Some(t) = temperature {
                b = b.temperature_k(t);
            }
            if let Some(l) = load {
                b = b.load_kg(l);
            }
            if let Some(t) = tension {
                b = b.tension_n(t);
            }
            b.build().map(ElementProblem).map_err(element_msg)
        })
    }

    /// Load an element-problem file (a path, or the text itself: a str
    /// with a newline) with `set` overrides {PATH: VALUE} as the CLI's
    /// `--set`; errors name the file, as the CLI's.
    #[staticmethod]
    #[pyo3(signature = (path_or_text, set=None))]
    fn from_toml(
        py: Python<'_>,
        path_or_text: &Bound<'_, PyAny>,
        set: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let (text, name, _) = model_source(path_or_text)?;
        let sets = set_args(set)?;
        run_msg(py, move || {
            let text = apply_sets::<ElementFile>(&text, &sets, name.as_deref())?;
            let ctx = |m: Msg| match &name {
                Some(n) => m.context(n),
                None => m,
            };
            let f = ElementFile::parse(&text).map_err(|e| ctx(element_msg(e)))?;
            f.problem(&MaterialDb::embedded())
                .map(ElementProblem)
                .map_err(|e| ctx(element_msg(e)))
        })
    }

    /// The element's name.
    #[getter]
    fn name(&self) -> &str {
        &self.0.element.name
    }

    /// The number of sections.
    #[getter]
    fn n_sections(&self) -> usize {
        self.0.element.sections.len()
    }

    /// The total length, m.
    #[getter]
    fn length_m(&self) -> f64 {
        self.0.element.total_length()
    }

    /// The static tension in the element, N.
    #[getter]
    fn tension_n(&self) -> f64 {
        self.0.tension
    }

    /// The temperature of its thermal noise, K.
    #[getter]
    fn temperature_k(&self) -> f64 {
        self.0.temperature_k()
    }

    /// The modes strictly below `fmax_hz` (as `gwsus modes FILE --json`),
    /// only `motion` ("bending", "axial" or "torsion") if given: a list of
    /// ElementMode.
    #[pyo3(signature = (fmax_hz=5000.0, motion=None))]
    fn modes<'py>(
        &self,
        py: Python<'py>,
        fmax_hz: f64,
        motion: Option<&str>,
    ) -> PyResult<Bound<'py, PyList>> {
        let motions = match motion {
            None => None,
            Some("bending") => Some(vec![ModeMotion::Bending]),
            Some("axial") => Some(vec![ModeMotion::Axial]),
            Some("torsion") => Some(vec![ModeMotion::Torsion]),
            Some(o) => {
                return Err(Msg::field(
                    "motion",
                    format!("motion: {o:?}: use \"bending\", \"axial\" or \"torsion\""),
                )
                .into_pyerr(py))
            }
        };
        if !(fmax_hz.is_finite() && fmax_hz > 0.0) {
            return Err(
                Msg::field("fmax_hz", format!("fmax_hz: {fmax_hz} must be > 0 Hz")).into_pyerr(py),
            );
        }
        let opts = ModeOptions {
            f_max_hz: fmax_hz,
            motions,
            ..Default::default()
        };
        let modes = run_msg(py, || {
            let m = self.0.modes(&opts).map_err(element_msg)?;
            finite(&ModesCheck {
                modes: m
                    .modes
                    .iter()
                    .map(|m| ModeCheck {
                        index: m.index,
                        frequency_hz: m.frequency_hz,
                        dilution: m.dilution,
                        loss_angle: m.loss_angle,
                        q: m.q,
                        end_amplitude_sq_per_kg: m.end_amplitude_sq,
                    })
                    .collect(),
            })?;
            Ok(m)
        })?;
        let cls = py.import("gwsus.problems")?.getattr("ElementMode")?;
        let out = PyList::empty(py);
        for m in &modes.modes {
            let kw = PyDict::new(py);
            kw.set_item("index", m.index)?;
            kw.set_item("frequency_hz", m.frequency_hz)?;
            kw.set_item("motion", m.motion.as_str())?;
            kw.set_item("direction", m.direction.as_str())?;
            kw.set_item("dilution", m.dilution)?;
            kw.set_item("loss_angle", m.loss_angle)?;
            kw.set_item("q", m.q)?;
            kw.set_item("end_amplitude_sq_per_kg", m.end_amplitude_sq.to_vec())?;
            kw.set_item("multiplicity", m.multiplicity)?;
            out.append(cls.call((), Some(&kw))?)?;
        }
        Ok(out)
    }

    /// The thermal displacement noise PSD (m^2/Hz, one-sided) at `end`
    /// ("top" or "bottom") along `direction` ("x", "y", "z") at `freq_hz`
    /// (as `gwsus violin-noise FILE --json`): an ElementNoise with the
    /// exact PSD (fluctuation-dissipation on the end compliance) and the
    /// modal sum of thesis eq. 3.9 over the modes below `fmax_hz`
    /// (default 4 x the highest frequency, at least 5 kHz).
    #[pyo3(signature = (freq_hz, end="bottom", direction="x", fmax_hz=None))]
    fn thermal_noise<'py>(
        &self,
        py: Python<'py>,
        freq_hz: &Bound<'py, PyAny>,
        end: &str,
        direction: &str,
        fmax_hz: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let f = freqs(py, freq_hz)?;
        let end = match end {
            "top" => End::Top,
            "bottom" => End::Bottom,
            o => {
                return Err(
                    Msg::field("end", format!("end: {o:?}: use \"top\" or \"bottom\""))
                        .into_pyerr(py),
                )
            }
        };
        let dir: Axis = axis("direction", direction).map_err(|e| e.into_pyerr(py))?;
        let fmax =
            fmax_hz.unwrap_or_else(|| (4.0 * f.iter().cloned().fold(0.0, f64::max)).max(5000.0));
        let (exact, modal) = run_msg(py, || {
            let modes = self
                .0
                .modes(&ModeOptions {
                    f_max_hz: fmax,
                    ..Default::default()
                })
                .map_err(element_msg)?;
            let exact = self
                .0
                .thermal_noise_exact(end, dir, &f)
                .map_err(element_msg)?;
            let modal = self.0.thermal_noise_modal(&modes, end, dir, &f);
            finite(&NoiseCheck {
                temperature_k: self.0.temperature_k(),
                points: f
                    .iter()
                    .zip(&exact)
                    .zip(&modal)
                    .map(|((&frequency_hz, &e), &m)| NoisePoint {
                        frequency_hz,
                        exact_m2_per_hz: e,
                        modal_m2_per_hz: m,
                    })
                    .collect(),
            })?;
            Ok((exact, modal))
        })?;
        let kw = PyDict::new(py);
        kw.set_item("frequency_hz", f.into_pyarray(py))?;
        kw.set_item("exact_m2_per_hz", exact.into_pyarray(py))?;
        kw.set_item("modal_m2_per_hz", modal.into_pyarray(py))?;
        kw.set_item("temperature_k", self.0.temperature_k())?;
        py.import("gwsus.problems")?
            .getattr("ElementNoise")?
            .call((), Some(&kw))
    }

    fn __repr__(&self) -> String {
        format!(
            "<gwsus.ElementProblem {:?}: {} sections, {:.4} m, tension {:.4} N>",
            self.0.element.name,
            self.0.element.sections.len(),
            self.0.element.total_length(),
            self.0.tension
        )
    }
}

/// `gwsus modes FILE --json`'s numbers, for the finite check (the same key
/// paths in its message).
#[derive(serde::Serialize)]
struct ModesCheck {
    modes: Vec<ModeCheck>,
}

#[derive(serde::Serialize)]
struct ModeCheck {
    index: usize,
    frequency_hz: f64,
    dilution: f64,
    loss_angle: f64,
    q: Option<f64>,
    end_amplitude_sq_per_kg: [f64; 2],
}

/// `gwsus violin-noise FILE --json`'s numbers, for the finite check.
#[derive(serde::Serialize)]
struct NoiseCheck {
    temperature_k: f64,
    points: Vec<NoisePoint>,
}

#[derive(serde::Serialize)]
struct NoisePoint {
    frequency_hz: f64,
    exact_m2_per_hz: f64,
    modal_m2_per_hz: f64,
}

/// Register the element-problem bindings.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<ElementProblem>()
}
