//! Loop description files (TOML): a plant, controller filters in series,
//! analysis settings and noise sources. See `docs/control.md` for the
//! reference; `examples/control/` for the thesis loops.
//!
//! ```toml
//! name = "local horizontal loop"
//! [plant]
//! modes = [ { freq = "0.03 Hz", q = 10.1 }, { freq = "0.1 Hz", q = 10 } ]
//! [[filter]]
//! type = "lead_lag"
//! a = 5
//! t = "0.71 s"
//! [analysis]
//! freq = { start = "1 mHz", stop = "1 kHz", points = 3000 }
//! ```

use crate::control::feedback::{Asd, FeedbackLoop, NoiseSource};
pub use crate::control::feedback::{
    ClosedLoopPoint, Integration, LoopResult, NoisePath, NoiseResult, Plant,
};
use crate::control::filters;
use crate::control::foton;
use crate::control::response::Response;
use crate::control::rms::parse_asd_csv;
use crate::control::zpk::Zpk;
use crate::control::{logspace_hz, ControlError, C64, TWO_PI};
use crate::modes::ModeMotion;
use crate::units::{Frequency, Time};
use serde::Deserialize;

/// A root in a loop file: a real number, or `[re, im]` standing for the
/// conjugate pair `re +- i im` (rad/s).
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum RootSpec {
    /// A real root.
    Real(f64),
    /// A conjugate pair `[re, im]`.
    Pair([f64; 2]),
}

/// The smallest and largest magnitude of a non-zero root component in a
/// loop file, rad/s: 1e-9 rad/s (1.6e-10 Hz, far below any loop) to 1e12
/// rad/s (160 GHz). Outside them the responses and spectra overflow or lose
/// every digit (a pole at 1e-300 rad/s sits on the axis; 1e300 overflows).
const ROOT_RANGE_RAD_S: (f64, f64) = (1e-9, 1e12);

/// Check every root of `field` (`zeros_rad_s`, `poles_rad_s`): finite, each
/// component 0 or inside [`ROOT_RANGE_RAD_S`], naming the entry.
fn check_roots(roots: &[RootSpec], field: &str) -> Result<(), ControlError> {
    let (lo, hi) = ROOT_RANGE_RAD_S;
    for (i, r) in roots.iter().enumerate() {
        let parts: Vec<f64> = match *r {
            RootSpec::Real(x) => vec![x],
            RootSpec::Pair([re, im]) => vec![re, im],
        };
        for x in parts {
            if !(x == 0.0 || (x.is_finite() && (lo..=hi).contains(&x.abs()))) {
                return Err(ControlError::Parameter {
                    name: format!("{field}[{}]", i + 1),
                    value: x,
                    expected: format!(
                        "a root component of 0 or {lo:e} to {hi:e} rad/s in magnitude"
                    ),
                });
            }
        }
    }
    Ok(())
}

/// An error of a part of the file, its parameter named under `prefix`
/// (`plant.poles_rad_s[3]`); other errors keep their own text.
fn within(prefix: &str, e: ControlError) -> ControlError {
    match e {
        ControlError::Parameter {
            name,
            value,
            expected,
        } if !name.starts_with(prefix) => ControlError::Parameter {
            name: format!("{prefix}.{name}"),
            value,
            expected,
        },
        e => e,
    }
}

fn expand(roots: &[RootSpec]) -> Vec<C64> {
    let mut out = Vec::new();
    for r in roots {
        match *r {
            RootSpec::Real(x) => out.push(C64::new(x, 0.0)),
            RootSpec::Pair([re, 0.0]) => out.push(C64::new(re, 0.0)),
            RootSpec::Pair([re, im]) => {
                out.push(C64::new(re, im.abs()));
                out.push(C64::new(re, -im.abs()));
            }
        }
    }
    out
}

/// A zpk in rad/s with a leading gain.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZpkSpec {
    /// Zeros, rad/s.
    #[serde(default)]
    pub zeros_rad_s: Vec<RootSpec>,
    /// Poles, rad/s.
    #[serde(default)]
    pub poles_rad_s: Vec<RootSpec>,
    /// Leading gain (default 1).
    #[serde(default = "one")]
    pub gain: f64,
}

fn one() -> f64 {
    1.0
}

impl ZpkSpec {
    fn build(&self) -> Result<Zpk, ControlError> {
        check_roots(&self.zeros_rad_s, "zeros_rad_s")?;
        check_roots(&self.poles_rad_s, "poles_rad_s")?;
        if !(self.gain.is_finite() && self.gain.abs() <= 1e300) {
            return Err(ControlError::Parameter {
                name: "gain".into(),
                value: self.gain,
                expected: "a finite gain".into(),
            });
        }
        Zpk::new(
            expand(&self.zeros_rad_s),
            expand(&self.poles_rad_s),
            self.gain,
        )
    }
}

/// A resonance given by frequency and Q.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModeSpec {
    /// Resonance frequency.
    pub freq: Frequency,
    /// Quality factor.
    pub q: f64,
}

/// The plant: exactly one of the forms.
#[derive(Clone, Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// Rational plant in rad/s.
    pub zpk: Option<ZpkSpec>,
    /// Foton design string.
    pub foton: Option<String>,
    /// All-pole plant from resonances (Table 5.2 style), unit DC gain
    /// times `dc_gain`.
    pub modes: Option<Vec<ModeSpec>>,
    /// Poles as a list (rad/s), all-pole, unit DC gain times `dc_gain`.
    pub poles_rad_s: Option<Vec<RootSpec>>,
    /// DC gain for `modes` and `poles_rad_s` (default 1).
    pub dc_gain: Option<f64>,
    /// Sampled plant from a CSV file (`freq_hz,re,im` or
    /// `freq_hz,mag,phase_deg`), path relative to the loop file.
    pub csv: Option<String>,
    /// Isolation chain (transfer-matrix method), ground to last mass,
    /// sampled on the `[analysis] freq` grid.
    pub chain: Option<Vec<crate::model::isolation::StageSpec>>,
    /// A suspension model (assembly file) with a named drive and response.
    pub suspension: Option<SuspensionSpec>,
}

/// How a suspension-model plant is formed.
#[derive(Clone, Copy, Debug, Deserialize, Default, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SuspensionForm {
    /// The exact complex response of the model (`Assembly::transfer`,
    /// violin modes included with exact elements), sampled on the
    /// `[analysis] freq` grid and judged by the Nyquist criterion.
    #[default]
    Exact,
    /// A rational plant from the loss-free lumped model
    /// (`lumped().state_space()`), every mode given the quality factor `q`.
    Lumped,
}

/// A plant from a suspension model: `suspension = { model =
/// "../assembly/aigo.toml", from = "tm.L", to = "readout" }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuspensionSpec {
    /// The assembly model file (TOML), relative to the loop file.
    pub model: String,
    /// The drive: `BODY.DOF` (a force in N or torque in N m on L T V R P
    /// Y, that is along x the beam, y, z up, and about x, y, z) or
    /// `ground.DOF` (ground displacement).
    pub from: String,
    /// The response: `BODY.DOF` or `readout` (the laser spot along the
    /// beam).
    pub to: String,
    /// Exact (sampled, default) or lumped (rational).
    #[serde(default)]
    pub form: SuspensionForm,
    /// Quality factor of every lumped mode (required for `form =
    /// "lumped"`; the lumped model has no loss).
    pub q: Option<f64>,
    /// Override the model's `[model] elements`: `"exact"` (violin modes in
    /// the plant) or `"massless"` (the quasi-static wires). Default: the
    /// model file's choice (exact unless it says otherwise).
    #[serde(default)]
    pub elements: Option<String>,
}

/// An error of the `plant.suspension` field `f`.
fn suspension_field(f: &str, e: String) -> ControlError {
    ControlError::Data {
        what: format!("plant.suspension.{f}: {e}"),
    }
}

/// A loaded suspension model with the drive and probe of a plant.
type SuspensionParts = (
    crate::model::assembly::LoadedModel,
    crate::assembly::Drive,
    crate::assembly::Probe,
);

/// The suspension model of `sp` with its drive and probe.
fn load_suspension(
    sp: &SuspensionSpec,
    read: &dyn Fn(&str) -> Result<String, ControlError>,
) -> Result<SuspensionParts, ControlError> {
    let field = suspension_field;
    let mut text = read(&sp.model).map_err(|e| field("model", format!("{}: {e}", sp.model)))?;
    if let Some(el) = &sp.elements {
        text = crate::model::assembly::apply_overrides(
            &text,
            &[("model.elements".into(), format!("{el:?}"))],
        )
        .map_err(|e| field("elements", e.to_string()))?;
    }
    let model = crate::model::assembly::load_model(&text)
        .map_err(|e| field("model", format!("{}: {e}", sp.model)))?;
    let a = &model.assembly;
    let drive = a
        .parse_drive(&sp.from)
        .map_err(|e| field("from", e.to_string()))?;
    let probe = a
        .parse_probe(&sp.to)
        .map_err(|e| field("to", e.to_string()))?;
    if sp.form == SuspensionForm::Exact && sp.q.is_some() {
        return Err(field(
            "q",
            "only for form = \"lumped\" (the exact response has the model's own losses)".into(),
        ));
    }
    Ok((model, drive, probe))
}

/// The exact suspension response (`Assembly::transfer`) at `freq_hz` (any
/// order), without the plant's `dc_gain`.
fn suspension_exact_at(
    sp: &SuspensionSpec,
    read: &dyn Fn(&str) -> Result<String, ControlError>,
    freq_hz: &[f64],
) -> Result<Vec<C64>, ControlError> {
    let (model, drive, probe) = load_suspension(sp, read)?;
    model
        .assembly
        .transfer(&drive, &probe, freq_hz)
        .map_err(|e| suspension_field("model", format!("transfer {} -> {}: {e}", sp.from, sp.to)))
}

fn suspension_plant(
    sp: &SuspensionSpec,
    read: &dyn Fn(&str) -> Result<String, ControlError>,
    grid_hz: Option<&[f64]>,
) -> Result<Plant, ControlError> {
    use crate::assembly::{Drive, Probe};
    let field = suspension_field;
    let (model, drive, probe) = load_suspension(sp, read)?;
    let a = &model.assembly;
    match sp.form {
        SuspensionForm::Exact => {
            let grid = grid_hz.ok_or_else(|| ControlError::Data {
                what: "a suspension plant (exact form) is sampled: give [analysis] freq = { start, stop, points }".into(),
            })?;
            // The suspension's modes are lightly damped (diluted ribbon loss,
            // Q ~ 1e4 and more): add points clustered geometrically around
            // every mode of the model inside the grid (relative offsets 1e-9
            // to 3e-2, ratio 1.15) so that the Nyquist winding is resolved.
            // The modes are the model's own (with exact elements, their
            // violin modes too, and rigid-body modes shifted by the wire
            // mass from the lumped ones by more than their width).
            let (lo, hi) = (grid[0], grid[grid.len() - 1]);
            let mut f: Vec<f64> = grid.to_vec();
            let modes = a.modes(hi).map_err(|e| field("model", e.to_string()))?;
            for m in modes {
                let f0 = m.frequency_hz;
                if !(f0 > lo && f0 < hi) {
                    continue;
                }
                f.push(f0);
                let mut d = 1e-9;
                while d < 3e-2 {
                    f.push(f0 * (1.0 + d));
                    f.push(f0 * (1.0 - d));
                    d *= 1.15;
                }
            }
            f.sort_by(|x, y| x.total_cmp(y));
            f.dedup_by(|x, y| (*x - *y).abs() <= 1e-13 * y.abs());
            let v = a
                .transfer(&drive, &probe, &f)
                .map_err(|e| field("model", format!("transfer {} -> {}: {e}", sp.from, sp.to)))?;
            Ok(Plant::Sampled(Response::new(f, v)?))
        }
        SuspensionForm::Lumped => {
            let q = sp.q.ok_or_else(|| {
                field(
                    "q",
                    "form = \"lumped\" needs a modal Q (the lumped model is loss-free)".into(),
                )
            })?;
            if !(q > 0.5 && q.is_finite()) {
                return Err(field("q", format!("{q}: needs a finite Q above 1/2")));
            }
            let n = a.n_dof();
            let input = match drive {
                Drive::Force { body, dof } => 6 * body + dof,
                Drive::Ground { dof } => n + dof,
                Drive::PointForce { .. } => {
                    return Err(field("from", "point forces are not lumped inputs".into()))
                }
            };
            let output = match probe {
                Probe::Dof { body, dof } => 6 * body + dof,
                Probe::Readout => n,
                Probe::Point { .. } => {
                    return Err(field("to", "points are not lumped outputs".into()))
                }
            };
            let ss = a
                .lumped()
                .and_then(|l| l.state_space())
                .map_err(|e| field("model", e.to_string()))?;
            let ns = ss.a.len();
            let mut am = crate::control::linalg::Matrix::zeros(ns, ns);
            for i in 0..ns {
                for j in 0..ns {
                    am[(i, j)] = ss.a[i][j];
                }
            }
            let siso = crate::control::StateSpace {
                a: am,
                b: (0..ns).map(|i| ss.b[i][input]).collect(),
                c: ss.c[output].clone(),
                d: ss.d[output][input],
            };
            let mut z = siso.to_zpk()?;
            // Undamped pole pairs +-i w -> w (-1/(2Q) +- i sqrt(1 - 1/(4Q^2))),
            // and the same for undamped zeros (anti-resonances, and the
            // zeros cancelling modes the drive does not excite or the
            // response does not see, which must stay cancelled); leading
            // gain (and so the DC gain) unchanged.
            let zeta = 1.0 / (2.0 * q);
            for p in z.poles.iter_mut().chain(z.zeros.iter_mut()) {
                if p.norm() > 0.0 && p.re.abs() <= 1e-6 * p.norm() {
                    let w = p.norm();
                    *p = C64::new(-zeta * w, p.im.signum() * w * (1.0 - zeta * zeta).sqrt());
                }
            }
            Ok(Plant::Rational(Zpk::new(z.zeros, z.poles, z.gain)?))
        }
    }
}

/// One controller filter in series.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum FilterSpec {
    /// Constant gain.
    Gain {
        /// The gain.
        value: f64,
    },
    /// Integrator with unity gain at `f_unity`.
    Integrator {
        /// Unity-gain frequency.
        f_unity: Frequency,
    },
    /// Lead/lag `(1 + a T s)/(1 + T s)`.
    LeadLag {
        /// Ratio a.
        a: f64,
        /// Time constant T.
        t: Time,
    },
    /// The thesis zero-only notch `(s^2 + s w0/Q + w0^2)/w0^2`.
    ThesisNotch {
        /// Centre frequency.
        f0: Frequency,
        /// Q.
        q: f64,
    },
    /// A proper notch.
    Notch {
        /// Centre frequency.
        f0: Frequency,
        /// Q of the poles.
        q: f64,
        /// Depth, dB.
        depth_db: f64,
    },
    /// A resonant gain.
    ResonantGain {
        /// Centre frequency.
        f0: Frequency,
        /// Q of the poles.
        q: f64,
        /// Peak gain, dB.
        gain_db: f64,
    },
    /// `(w/(s+w))^order`.
    Lowpass {
        /// Corner.
        f: Frequency,
        /// Order, 1 to 40.
        #[serde(deserialize_with = "crate::model::de::count::range::<1, 40, _>")]
        order: usize,
    },
    /// `((s+w)/w)^order` (thesis eq. 5.6).
    ZerosTerm {
        /// Corner.
        f: Frequency,
        /// Order, 1 to 40.
        #[serde(deserialize_with = "crate::model::de::count::range::<1, 40, _>")]
        order: usize,
    },
    /// Butterworth low-pass.
    Butterworth {
        /// -3 dB frequency.
        f: Frequency,
        /// Order, 1 to 40.
        #[serde(deserialize_with = "crate::model::de::count::range::<1, 40, _>")]
        order: usize,
    },
    /// Elliptic low-pass.
    Elliptic {
        /// Passband edge.
        f: Frequency,
        /// Order, 1 to 40.
        #[serde(deserialize_with = "crate::model::de::count::range::<1, 40, _>")]
        order: usize,
        /// Passband ripple, dB.
        rp_db: f64,
        /// Stopband attenuation, dB.
        rs_db: f64,
    },
    /// De-emphasis (thesis eq. 5.7 generalised).
    Deemphasis {
        /// Corner.
        corner: Frequency,
        /// Flattening frequency.
        flat: Frequency,
        /// Order, 1 to 40.
        #[serde(deserialize_with = "crate::model::de::count::range::<1, 40, _>")]
        order: usize,
    },
    /// Pre-emphasis, the inverse of the de-emphasis with the same fields.
    Preemphasis {
        /// Corner.
        corner: Frequency,
        /// Flattening frequency.
        flat: Frequency,
        /// Order, 1 to 40.
        #[serde(deserialize_with = "crate::model::de::count::range::<1, 40, _>")]
        order: usize,
    },
    /// A Foton string.
    Foton {
        /// `zpk([...],[...],k,"n")`.
        zpk: String,
    },
    /// A zpk in rad/s.
    Zpk(ZpkSpec),
    /// Notches designed from the plant's own violin modes
    /// ([`crate::control::notches::design_violin_notches`]): one per group of
    /// member modes below `fmax` whose open-loop peak (this loop's plant and
    /// the other filters) exceeds `-margin_db`. Needs `[plant] suspension`
    /// with `form = "exact"`; at most one entry.
    ViolinNotches {
        /// The highest mode frequency considered.
        fmax: Frequency,
        /// The gain margin asked at every mode, dB: `|L| <= -margin_db`.
        margin_db: f64,
    },
}

impl FilterSpec {
    /// The filter as a [`Zpk`].
    pub fn build(&self) -> Result<Zpk, ControlError> {
        use FilterSpec::*;
        match self {
            Gain { value } => {
                // a loop gain far beyond any loop (the thesis's are 1e-3 to
                // 1e6) overflows the margin search; NaN never computes
                if !(value.is_finite() && value.abs() <= 1e15) {
                    return Err(ControlError::Parameter {
                        name: "value".into(),
                        value: *value,
                        expected: "a finite gain of magnitude up to 1e15".into(),
                    });
                }
                Ok(filters::gain(*value))
            }
            Integrator { f_unity } => filters::integrator(f_unity.si),
            LeadLag { a, t } => filters::lead_lag(*a, t.si),
            ThesisNotch { f0, q } => filters::thesis_notch(f0.si, *q),
            Notch { f0, q, depth_db } => filters::notch(f0.si, *q, *depth_db),
            ResonantGain { f0, q, gain_db } => filters::resonant_gain(f0.si, *q, *gain_db),
            Lowpass { f, order } => filters::lowpass_poles(f.si, *order),
            ZerosTerm { f, order } => filters::zeros_term(f.si, *order),
            Butterworth { f, order } => filters::butterworth_lowpass(*order, f.si),
            Elliptic {
                f,
                order,
                rp_db,
                rs_db,
            } => filters::elliptic_lowpass(*order, *rp_db, *rs_db, f.si),
            Deemphasis {
                corner,
                flat,
                order,
            } => filters::deemphasis(corner.si, flat.si, *order),
            Preemphasis {
                corner,
                flat,
                order,
            } => filters::deemphasis(corner.si, flat.si, *order)?.inverse(),
            Foton { zpk } => foton::parse(zpk),
            Zpk(z) => z.build(),
            ViolinNotches { .. } => Err(ControlError::Data {
                what: "violin_notches are designed from the loop's plant: build the controller with LoopSpec::controller_with".into(),
            }),
        }
    }
}

/// A frequency grid.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Lowest frequency.
    pub start: Frequency,
    /// Highest frequency.
    pub stop: Frequency,
    /// Number of log-spaced points.
    pub points: usize,
}

impl GridSpec {
    /// The log-spaced grid, Hz. `points` must be 2 to
    /// [`crate::freq::MAX_POINTS`]; the error names `analysis.freq.points`
    /// before anything is allocated (issue 15 item 2).
    pub fn grid(&self) -> Result<Vec<f64>, ControlError> {
        if !(2..=crate::freq::MAX_POINTS).contains(&self.points) {
            return Err(ControlError::Parameter {
                name: "analysis.freq.points".into(),
                value: self.points as f64,
                expected: format!(
                    "a point count from 2 to {} (the {} points asked for would take {:.1e} bytes per spectrum)",
                    crate::freq::MAX_POINTS,
                    self.points,
                    self.points as f64 * 8.0
                ),
            });
        }
        for (name, f) in [
            ("analysis.freq.start", self.start.si),
            ("analysis.freq.stop", self.stop.si),
        ] {
            if !(f.is_finite() && f > 0.0) {
                return Err(ControlError::Parameter {
                    name: name.into(),
                    value: f,
                    expected: "a positive frequency".into(),
                });
            }
        }
        if self.stop.si <= self.start.si {
            return Err(ControlError::Parameter {
                name: "analysis.freq.stop".into(),
                value: self.stop.si,
                expected: format!(
                    "a frequency above analysis.freq.start ({} Hz)",
                    self.start.si
                ),
            });
        }
        logspace_hz(self.start.si, self.stop.si, self.points)
    }
}

/// Analysis settings.
#[derive(Clone, Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSpec {
    /// Grid for spectra, plots and sampled analysis (default from the
    /// roots, 1 mHz to 1 kHz if none).
    pub freq: Option<GridSpec>,
    /// Open-loop right-half-plane poles, needed for sampled plants.
    #[serde(
        default,
        deserialize_with = "crate::model::de::count::option::<0, 1000, _>"
    )]
    pub open_loop_unstable_poles: Option<usize>,
    /// Open-loop poles at the origin of a sampled plant (integrators).
    #[serde(
        default,
        deserialize_with = "crate::model::de::count::range::<0, 100, _>"
    )]
    pub origin_poles: usize,
}

/// Which closed-loop transfer a noise passes through, as the file spells it
/// (`path = "sensitivity"`): the schema of [`NoisePath`].
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum NoisePathSpec {
    /// [`NoisePath::Plant`].
    Plant,
    /// [`NoisePath::Sensitivity`].
    Sensitivity,
    /// [`NoisePath::ClosedLoop`].
    ClosedLoop,
    /// [`NoisePath::Force`].
    Force,
    /// [`NoisePath::ThesisCompensated`].
    ThesisCompensated,
}

impl From<NoisePathSpec> for NoisePath {
    fn from(p: NoisePathSpec) -> Self {
        match p {
            NoisePathSpec::Plant => NoisePath::Plant,
            NoisePathSpec::Sensitivity => NoisePath::Sensitivity,
            NoisePathSpec::ClosedLoop => NoisePath::ClosedLoop,
            NoisePathSpec::Force => NoisePath::Force,
            NoisePathSpec::ThesisCompensated => NoisePath::ThesisCompensated,
        }
    }
}

/// A noise source.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Name.
    pub name: String,
    /// `"urban"` for the thesis worst-case seismic spectrum (sec. 5.2), or
    /// a CSV path (`freq_hz,asd`) relative to the loop file.
    pub asd: String,
    /// The transfer it passes through.
    pub path: NoisePathSpec,
    /// Extra rational transfer in series with the source, in any of the
    /// rational plant forms (zpk, foton, modes, poles_rad_s with dc_gain):
    /// e.g. the isolation chain that carries ground motion to the mirror.
    pub shaping: Option<PlantSpec>,
}

/// The loop file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoopSpec {
    /// Name of the loop.
    pub name: String,
    /// Free-text description.
    pub description: Option<String>,
    /// The plant.
    pub plant: PlantSpec,
    /// Controller filters in series.
    #[serde(default, rename = "filter")]
    pub filters: Vec<FilterSpec>,
    /// Analysis settings.
    #[serde(default)]
    pub analysis: AnalysisSpec,
    /// Noise sources.
    #[serde(default, rename = "noise")]
    pub noises: Vec<NoiseSpec>,
}

impl LoopSpec {
    /// Parse a loop file.
    pub fn from_toml(text: &str) -> Result<Self, ControlError> {
        let spec: LoopSpec = toml::from_str(text).map_err(|e| ControlError::Data {
            what: e.to_string(),
        })?;
        // names are keys of the output (JSON, plot files): each once
        for (i, n) in spec.noises.iter().enumerate() {
            if spec.noises[..i].iter().any(|m| m.name == n.name) {
                return Err(ControlError::Data {
                    what: format!(
                        "noise {}: name = {:?} is given to two [[noise]] tables; each needs its own name",
                        i + 1,
                        n.name
                    ),
                });
            }
        }
        Ok(spec)
    }

    /// Build the plant; `read` resolves a relative file path to its text.
    pub fn plant(
        &self,
        read: &dyn Fn(&str) -> Result<String, ControlError>,
    ) -> Result<Plant, ControlError> {
        let grid = match &self.analysis.freq {
            Some(gs) => Some(gs.grid()?),
            None => None,
        };
        build_plant(&self.plant, read, grid.as_deref()).map_err(|e| within("plant", e))
    }
}

/// Check that exactly one plant form is given and return the plant's
/// `dc_gain` (default 1), checked.
fn plant_form_dc(p: &PlantSpec) -> Result<f64, ControlError> {
    let count = [
        p.suspension.is_some(),
        p.chain.is_some(),
        p.zpk.is_some(),
        p.foton.is_some(),
        p.modes.is_some(),
        p.poles_rad_s.is_some(),
        p.csv.is_some(),
    ]
    .iter()
    .filter(|x| **x)
    .count();
    if count != 1 {
        return Err(ControlError::Data {
            what: format!(
                "[plant] needs exactly one of zpk, foton, modes, poles_rad_s, csv, chain, suspension; found {count}"
            ),
        });
    }
    let dc = p.dc_gain.unwrap_or(1.0);
    // a DC gain from 1e-30 to 1e15 in magnitude (m/N of a 1 g mass to
    // a nanonewton sensor): beyond, the closed loop's poles overflow the
    // eigenvalue search (1e300 hung it)
    if !(dc.is_finite() && (1e-30..=1e15).contains(&dc.abs())) {
        return Err(ControlError::Parameter {
            name: "dc_gain".into(),
            value: dc,
            expected: "a plant gain of magnitude 1e-30 to 1e15".into(),
        });
    }
    Ok(dc)
}

/// Build a plant from its description.
pub fn build_plant(
    p: &PlantSpec,
    read: &dyn Fn(&str) -> Result<String, ControlError>,
    grid_hz: Option<&[f64]>,
) -> Result<Plant, ControlError> {
    let dc = plant_form_dc(p)?;
    if let Some(z) = &p.zpk {
        return Ok(Plant::Rational(z.build()?));
    }
    if let Some(f) = &p.foton {
        return Ok(Plant::Rational(foton::parse(f)?));
    }
    let all_pole = |poles: Vec<C64>| -> Result<Plant, ControlError> {
        let k: C64 = poles.iter().map(|p| -p).product();
        Ok(Plant::Rational(Zpk::new(vec![], poles, dc * k.re)?))
    };
    if let Some(m) = &p.modes {
        let mut poles = Vec::new();
        for mode in m {
            poles.extend(filters::resonance_roots(mode.freq.si, mode.q)?);
        }
        return all_pole(poles);
    }
    if let Some(pl) = &p.poles_rad_s {
        check_roots(pl, "poles_rad_s")?;
        return all_pole(expand(pl));
    }
    if let Some(sp) = &p.suspension {
        return match suspension_plant(sp, read, grid_hz)? {
            Plant::Sampled(r) => Ok(Plant::Sampled(r.map(|v| v * dc))),
            Plant::Rational(z) => Ok(Plant::Rational(z.scaled(dc))),
        };
    }
    if let Some(stages) = &p.chain {
        let grid = grid_hz.ok_or_else(|| ControlError::Data {
            what: "a chain plant is sampled: give [analysis] freq = { start, stop, points }".into(),
        })?;
        let chain = crate::isolation::Chain {
            stages: stages.iter().cloned().map(Into::into).collect(),
        };
        return Ok(Plant::Sampled(
            chain
                .transmission(grid)
                .map_err(chain_error)?
                .map(|v| v * dc),
        ));
    }
    let path = p.csv.as_ref().expect("one form present");
    Ok(Plant::Sampled(Response::from_csv(&read(path)?).map_err(
        |e| ControlError::Data {
            what: format!("plant csv {path}: {e}"),
        },
    )?))
}

/// A loop file's chain plant error as the loop's own: the same message
/// (isolation has its own error type; the loop speaks [`ControlError`]).
fn chain_error(e: crate::isolation::IsolationError) -> ControlError {
    use crate::isolation::IsolationError as E;
    match e {
        E::Parameter {
            name,
            value,
            expected,
        } => ControlError::Parameter {
            name,
            value,
            expected,
        },
        E::Data { what } => ControlError::Data { what },
        E::Response(e) => e,
    }
}

/// The plant's values at any frequencies `freq_hz` (Hz, positive, in any
/// order), from its own model where it has one: a rational plant (zpk,
/// foton, modes, poles, lumped suspension) evaluated exactly, an isolation
/// chain by its transfer matrices at these frequencies, an exact
/// suspension by `Assembly::transfer` at these frequencies. A CSV plant is
/// known only at its samples: inside the table it is interpolated by
/// [`Response::interpolate`] (exact at a sample; `ln |P|` and phase linear
/// in `ln f` between samples); a frequency outside the table is an error
/// naming it and the table's range.
pub fn plant_at(
    p: &PlantSpec,
    read: &dyn Fn(&str) -> Result<String, ControlError>,
    freq_hz: &[f64],
) -> Result<Vec<C64>, ControlError> {
    let dc = plant_form_dc(p)?;
    if let Some(stages) = &p.chain {
        let chain = crate::isolation::Chain {
            stages: stages.iter().cloned().map(Into::into).collect(),
        };
        return Ok(chain
            .transmission_values(freq_hz)
            .map_err(chain_error)?
            .into_iter()
            .map(|v| v * dc)
            .collect());
    }
    if let Some(sp) = p
        .suspension
        .as_ref()
        .filter(|sp| sp.form == SuspensionForm::Exact)
    {
        return Ok(suspension_exact_at(sp, read, freq_hz)?
            .into_iter()
            .map(|v| v * dc)
            .collect());
    }
    match build_plant(p, read, None)? {
        Plant::Rational(z) => Ok(freq_hz
            .iter()
            .map(|&f| z.eval(C64::new(0.0, TWO_PI * f)))
            .collect()),
        Plant::Sampled(r) => freq_hz
            .iter()
            .map(|&f| {
                r.interpolate(f).ok_or_else(|| ControlError::Data {
                    what: format!(
                        "{f} Hz is outside the sampled plant's table ({} to {} Hz): a CSV plant is known only there",
                        r.freq_hz[0],
                        r.freq_hz[r.freq_hz.len() - 1]
                    ),
                })
            })
            .collect(),
    }
}

impl LoopSpec {
    /// The closed-loop transfers at any frequencies `freq_hz` (Hz, each
    /// positive and finite, in any order; the output keeps it) from the
    /// loop's plant and controller evaluated at these frequencies, not
    /// interpolated from the analysis grid: the controller is rational and
    /// exact, the plant as [`plant_at`] gives it (exact from its model;
    /// a CSV plant interpolated inside its table, an error outside). A
    /// non-finite transfer (a plant or controller pole on the axis at one
    /// of the frequencies, or `1 + L = 0`) is an error naming the
    /// frequency.
    pub fn closed_loop_at(
        &self,
        read: &dyn Fn(&str) -> Result<String, ControlError>,
        freq_hz: &[f64],
    ) -> Result<Vec<ClosedLoopPoint>, ControlError> {
        if freq_hz.is_empty() {
            return Err(ControlError::Data {
                what: "no frequency given for the closed-loop transfers".into(),
            });
        }
        for &f in freq_hz {
            if !(f > 0.0 && f.is_finite()) {
                return Err(ControlError::Parameter {
                    name: "frequency".into(),
                    value: f,
                    expected: "a positive finite frequency, Hz".into(),
                });
            }
        }
        let (h, _) = self.controller_with(read)?;
        let g = plant_at(&self.plant, read, freq_hz).map_err(|e| within("plant", e))?;
        let mut out = Vec::with_capacity(freq_hz.len());
        for (&f, &gk) in freq_hz.iter().zip(&g) {
            let p = ClosedLoopPoint::new(f, gk, h.eval(C64::new(0.0, TWO_PI * f)));
            if let Some((k, _)) = p
                .named()
                .into_iter()
                .find(|(_, v)| !(v.re.is_finite() && v.im.is_finite()))
            {
                return Err(ControlError::Data {
                    what: format!(
                        "the closed-loop transfers at {f} Hz: {k} is not finite (a pole of the plant or controller on the imaginary axis at this frequency, or 1 + L = 0)"
                    ),
                });
            }
            out.push(p);
        }
        Ok(out)
    }

    /// The controller: all filters in series. A `violin_notches` entry
    /// needs the plant: it is an error here ([`LoopSpec::controller_with`]).
    pub fn controller(&self) -> Result<Zpk, ControlError> {
        let mut h = Zpk::gain(1.0);
        for (i, f) in self.filters.iter().enumerate() {
            let z = f.build().map_err(|e| ControlError::Data {
                what: format!("filter {} ({f:?}): {e}", i + 1),
            })?;
            h = h.series(&z);
        }
        Ok(h)
    }

    /// The controller with a `violin_notches` entry designed from the
    /// loop's own plant (`read` resolves the model file), and the designs
    /// (empty without such an entry). The notches are designed against the
    /// exact plant in series with every other filter
    /// ([`crate::control::notches::design_violin_notches`]); the plant's
    /// member modes below `fmax` with their Q (`Assembly::modes`) are
    /// grouped by their `group` number.
    pub fn controller_with(
        &self,
        read: &dyn Fn(&str) -> Result<String, ControlError>,
    ) -> Result<(Zpk, Vec<crate::control::notches::GroupNotch>), ControlError> {
        use crate::control::notches::{design_violin_notches, ModeGroup, ResonantMode};
        let mut h = Zpk::gain(1.0);
        let mut entry = None;
        for (i, f) in self.filters.iter().enumerate() {
            if let FilterSpec::ViolinNotches { fmax, margin_db } = f {
                if let Some((j, _, _)) = entry {
                    return Err(ControlError::Data {
                        what: format!(
                            "filter {} (violin_notches): filter {j} is violin_notches already; give one entry",
                            i + 1
                        ),
                    });
                }
                entry = Some((i + 1, fmax.si, *margin_db));
                continue;
            }
            let z = f.build().map_err(|e| ControlError::Data {
                what: format!("filter {} ({f:?}): {e}", i + 1),
            })?;
            h = h.series(&z);
        }
        let Some((n, fmax, margin_db)) = entry else {
            return Ok((h, vec![]));
        };
        let named = |e: String| ControlError::Data {
            what: format!("filter {n} (violin_notches): {e}"),
        };
        if !(fmax > 0.0 && fmax.is_finite()) {
            return Err(named(format!(
                "fmax = {fmax} Hz: needs a positive frequency"
            )));
        }
        if !(margin_db > 0.0 && margin_db <= 100.0) {
            return Err(named(format!(
                "margin_db = {margin_db}: needs a gain margin from above 0 to 100 dB"
            )));
        }
        let p = &self.plant;
        let Some(sp) = &p.suspension else {
            let kind = [
                (p.zpk.is_some(), "zpk"),
                (p.foton.is_some(), "foton"),
                (p.modes.is_some(), "modes"),
                (p.poles_rad_s.is_some(), "poles_rad_s"),
                (p.csv.is_some(), "csv"),
                (p.chain.is_some(), "chain"),
            ]
            .into_iter()
            .find(|k| k.0)
            .map_or("none", |k| k.1);
            return Err(named(format!(
                "designs the notches from the plant's own modes: needs [plant] suspension = {{ model, from, to }} (plant.{kind} has no modes to read)"
            )));
        };
        if sp.form != SuspensionForm::Exact {
            return Err(named(
                "plant.suspension.form = \"lumped\" has no violin modes (the lumped model is rigid-body): use form = \"exact\"".into(),
            ));
        }
        let (model, _, _) = load_suspension(sp, read).map_err(|e| within("plant", e))?;
        let modes = model
            .assembly
            .modes(fmax)
            .map_err(|e| named(format!("fmax = {fmax} Hz: {e}")))?;
        let mut groups: Vec<(Option<usize>, ModeGroup)> = Vec::new();
        for m in modes.iter().filter(|m| m.motion != ModeMotion::Body) {
            let Some(q) = m.q else { continue };
            let mode = ResonantMode {
                frequency_hz: m.frequency_hz,
                q,
            };
            match groups.iter_mut().find(|g| g.0.is_some() && g.0 == m.group) {
                Some(g) => g.1.modes.push(mode),
                None => groups.push((
                    m.group,
                    ModeGroup {
                        label: match m.group {
                            Some(k) => format!("group {k} ({} {})", m.motion, m.direction),
                            None => format!("mode {} ({} {})", m.index, m.motion, m.direction),
                        },
                        modes: vec![mode],
                    },
                )),
            }
        }
        let groups: Vec<ModeGroup> = groups.into_iter().map(|g| g.1).collect();
        let open_loop = |f: &[f64]| -> Result<Vec<C64>, ControlError> {
            let g = plant_at(p, read, f).map_err(|e| within("plant", e))?;
            Ok(g.iter()
                .zip(f)
                .map(|(gk, &fk)| gk * h.eval(C64::new(0.0, TWO_PI * fk)))
                .collect())
        };
        let (designs, notches) = design_violin_notches(&groups, &open_loop, margin_db)
            .map_err(|e| named(e.to_string()))?;
        for z in &notches {
            h = h.series(z);
        }
        Ok((h, designs))
    }

    /// Analyse the loop: build the plant, the controller (violin notches
    /// designed from the plant) and the noise sources from the file's
    /// descriptions, and hand them to [`FeedbackLoop::analyse`].
    pub fn run(
        &self,
        read: &dyn Fn(&str) -> Result<String, ControlError>,
    ) -> Result<LoopResult, ControlError> {
        self.feedback_loop(read)?.analyse()
    }

    /// The typed loop this file describes ([`FeedbackLoop`]): `read`
    /// resolves the files it names (plant CSV, suspension model, ASD
    /// tables).
    pub fn feedback_loop(
        &self,
        read: &dyn Fn(&str) -> Result<String, ControlError>,
    ) -> Result<FeedbackLoop, ControlError> {
        // the analysis grid once: it samples a chain or suspension plant
        // and is the spectra's grid of a rational one
        let grid = match &self.analysis.freq {
            Some(gs) => Some(gs.grid()?),
            None => None,
        };
        let plant =
            build_plant(&self.plant, read, grid.as_deref()).map_err(|e| within("plant", e))?;
        let (h, notches) = self.controller_with(read)?;
        let mut b = FeedbackLoop::builder(&self.name)
            .controller(h)
            .violin_notches(notches)
            .origin_poles(self.analysis.origin_poles);
        if let Some(n) = self.analysis.open_loop_unstable_poles {
            b = b.open_loop_unstable_poles(n);
        }
        match &plant {
            Plant::Rational(_) => {
                if let Some(g) = grid {
                    b = b.grid_hz(g);
                }
            }
            Plant::Sampled(r) => {
                // A CSV plant brings its own grid; chain and suspension
                // plants are sampled on (a refinement of) the analysis grid.
                if let (Some(want), Some(_)) = (grid, &self.plant.csv) {
                    r.check_grid(&Response { freq_hz: want, value: vec![] }).map_err(|e| ControlError::GridMismatch {
                        what: format!("the [analysis] freq grid differs from the plant CSV grid ({e}); omit [analysis] freq for sampled plants"),
                    })?;
                }
            }
        }
        for n in &self.noises {
            let asd = if n.asd == "urban" {
                Asd::Urban
            } else {
                let text = read(&n.asd).map_err(|e| ControlError::Data {
                    what: format!("noise {}: asd = {:?}: {e}", n.name, n.asd),
                })?;
                let (f, a) = parse_asd_csv(&text).map_err(|e| ControlError::Data {
                    what: format!("noise {} csv {}: {e}", n.name, n.asd),
                })?;
                Asd::Table(f, a)
            };
            let mut source = NoiseSource::new(&n.name, asd, n.path.into());
            if let Some(s) = &n.shaping {
                let rational = |s: &PlantSpec| {
                    s.csv.is_none()
                        && s.chain.is_none()
                        && s.suspension
                            .as_ref()
                            .is_none_or(|sp| sp.form == SuspensionForm::Lumped)
                };
                let within_shaping = |e| within(&format!("noise {}: shaping", n.name), e);
                let not_rational = || ControlError::Data {
                    what: format!(
                        "noise {}: shaping must be rational (zpk, foton, modes or poles_rad_s)",
                        n.name
                    ),
                };
                plant_form_dc(s).map_err(within_shaping)?;
                if !rational(s) {
                    return Err(not_rational());
                }
                match build_plant(s, read, None).map_err(within_shaping)? {
                    Plant::Rational(z) => source = source.shaped(z),
                    Plant::Sampled(_) => return Err(not_rational()),
                }
            }
            b = b.noise(source);
        }
        b.plant(plant).build()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::rms::POWER_REL_TOL;

    fn no_files(_: &str) -> Result<String, ControlError> {
        Err(ControlError::Data {
            what: "no files in this test".into(),
        })
    }

    #[test]
    fn minimal_loop_file() {
        let spec = LoopSpec::from_toml(
            r#"
            name = "integrator"
            [plant]
            zpk = { poles_rad_s = [0.0], gain = 10.0 }
            [[filter]]
            type = "gain"
            value = 1.0
            "#,
        )
        .unwrap();
        let r = spec.run(&no_files).unwrap();
        assert_eq!(r.analysis.crossings.len(), 1);
        assert!((r.analysis.crossings[0].ugf_hz - 10.0 / TWO_PI).abs() < 1e-12);
        assert!((r.analysis.crossings[0].phase_margin_deg - 90.0).abs() < 1e-9);
    }

    /// One 4.2 kg pendulum (0.3 m, Q 100) as a chain plant, a gain of
    /// 0.5, and `points` analysis frequencies from 10 mHz to 100 Hz.
    fn pendulum_chain_loop(points: usize) -> String {
        format!(
            r#"
            name = "pendulum"
            [plant]
            chain = [ {{ mass_kg = 4.2, q = 100, restoring = {{ kind = "pendulum", length_m = 0.3 }} }} ]
            [[filter]]
            type = "gain"
            value = 0.5
            [analysis]
            freq = {{ start = "10 mHz", stop = "100 Hz", points = {points} }}
            open_loop_unstable_poles = 0
            "#
        )
    }

    #[test]
    fn chain_plant_is_sampled_on_the_grid() {
        // One pendulum, x/x_g = k(1+i/Q)/(k(1+i/Q) - m w^2), with a gain of 0.5:
        // |L| = 0.5 at DC, peak 0.5 Q at resonance -> two crossings; the
        // Nyquist verdict needs the declared pole count (0 here).
        let text = pendulum_chain_loop(20000);
        let r = LoopSpec::from_toml(&text).unwrap().run(&no_files).unwrap();
        let f0 = (crate::constants::G_N / 0.3f64).sqrt() / TWO_PI;
        let k = 0;
        let w = TWO_PI * r.freq_hz[k];
        let kc = C64::new(1.0, 0.01) * crate::constants::G_N / 0.3;
        let want = 0.5 * kc / (kc - w * w);
        assert!((r.open_loop[k] - want).norm() < 1e-12);
        assert_eq!(r.analysis.crossings.len(), 2);
        // |k - m w^2| = |k|/2 (1/Q^2 corrections ~1e-4): w^2 = w0^2 (1 -+ 1/2).
        for (c, x) in r.analysis.crossings.iter().zip([0.5f64, 1.5]) {
            let want = f0 * x.sqrt();
            assert!(
                (c.ugf_hz - want).abs() < 1e-3 * want,
                "{} vs {want}",
                c.ugf_hz
            );
        }
        assert!(r.analysis.stability.is_stable().is_some());
        // Without a grid the chain cannot be sampled.
        let no_grid = text.replace(
            "freq = { start = \"10 mHz\", stop = \"100 Hz\", points = 20000 }",
            "",
        );
        assert!(LoopSpec::from_toml(&no_grid)
            .unwrap()
            .run(&no_files)
            .is_err());
    }

    /// Loop RMS totals do not depend on the plotting grid: a resonance (Q
    /// 1e4, 0.91 Hz) driven by white noise and by 1/f^2 noise (ASD tables
    /// held flat / interpolated log-log, exact power laws), through the
    /// `plant` path (open loop: |G| times the ASD), against the closed forms
    /// of `rms::tests` over the band, for grids of 100 to 10^6 points.
    /// Tolerance: the power integral to [`POWER_REL_TOL`], so the RMS to
    /// half of that; the printed error estimate must cover the difference.
    /// The old grid integral is off by far more at 100 points (checked,
    /// so that the test exercises what it claims).
    #[test]
    fn rms_is_independent_of_the_grid_and_matches_closed_forms() {
        let (f0, q, a0) = (0.91, 1e4, 2e-9);
        let files = |p: &str| -> Result<String, ControlError> {
            match p {
                "white.csv" => Ok("freq_hz,asd\n1e-6,1e-8\n1e6,1e-8\n".into()),
                "red.csv" => Ok(format!(
                    "freq_hz,asd\n1e-6,{}\n1e6,{}\n",
                    a0 / 1e-6,
                    a0 / 1e6
                )),
                _ => no_files(p),
            }
        };
        let (f1, f2) = (1e-3, 1e4);
        let white = 1e-8 * crate::control::rms::tests::white_closed_form(f0, q, f1, f2).sqrt();
        let red = crate::control::rms::tests::red_closed_form(f0, q, a0, f1, f2).sqrt();
        for points in [100usize, 1000, 10_000, 100_000, 1_000_000] {
            let text = format!(
                r#"
                name = "oscillator"
                [plant]
                modes = [ {{ freq = "{f0} Hz", q = {q} }} ]
                [[filter]]
                type = "gain"
                value = 1e-3
                [analysis]
                freq = {{ start = "{f1} Hz", stop = "{f2} Hz", points = {points} }}
                [[noise]]
                name = "white"
                asd = "white.csv"
                path = "plant"
                [[noise]]
                name = "red"
                asd = "red.csv"
                path = "plant"
                "#
            );
            let r = LoopSpec::from_toml(&text).unwrap().run(&files).unwrap();
            for (n, want) in r.noises.iter().zip([white, red]) {
                assert_eq!(n.integration, Integration::Adaptive);
                let e = n.rms_error_open.unwrap();
                let d = (n.rms_open - want).abs();
                assert!(
                    d <= 0.5 * POWER_REL_TOL * want && d <= e + 1e-13 * want,
                    "{} at {points} points: {} vs {want} (estimate {e:e})",
                    n.name,
                    n.rms_open
                );
                if points == 100 {
                    assert!(
                        (n.open_rms[0] - want).abs() > 1e-3 * want,
                        "{}",
                        n.open_rms[0]
                    );
                }
            }
        }
    }

    /// The pendulum (m, f0, Q) and lead (g, a, T) of the closed-loop
    /// tests: UGF near 5 Hz, phase margin near 45 deg.
    const PEND: (f64, f64, f64) = (4.2, 0.91, 100.0);
    const LEAD: (f64, f64, f64) = (1700.0, 6.0, 0.013);

    /// `P = 1/(m (w0^2 - w^2 + i w w0/Q))` under `H = g (1 + a T s)/(1 +
    /// T s)` as a loop file, on a coarse 50-point grid (10 mHz to 100 Hz).
    fn pendulum_lead_loop() -> LoopSpec {
        let ((m, f0, q), (g, a, t)) = (PEND, LEAD);
        let w0 = TWO_PI * f0;
        LoopSpec::from_toml(&format!(
            r#"
            name = "pendulum with a lead"
            [plant]
            modes = [ {{ freq = "{f0} Hz", q = {q} }} ]
            dc_gain = {}
            [[filter]]
            type = "gain"
            value = {g}
            [[filter]]
            type = "lead_lag"
            a = {a}
            t = "{t} s"
            [analysis]
            freq = {{ start = "10 mHz", stop = "100 Hz", points = 50 }}
            "#,
            1.0 / (m * w0 * w0)
        ))
        .unwrap()
    }

    /// Plant and controller of [`pendulum_lead_loop`] from their formulas.
    fn pendulum_lead_by_hand(f: f64) -> (C64, C64) {
        let ((m, f0, q), (g, a, t)) = (PEND, LEAD);
        let (w, w0) = (TWO_PI * f, TWO_PI * f0);
        let p = 1.0 / (m * C64::new(w0 * w0 - w * w, w * w0 / q));
        let h = g * C64::new(1.0, a * t * w) / C64::new(1.0, t * w);
        (p, h)
    }

    #[test]
    fn closed_loop_matches_the_hand_computed_pendulum_with_a_lead() {
        let spec = pendulum_lead_loop();
        // off the analysis grid, one above it, unsorted, one repeated
        let f = [47.0, 0.05, 0.91, 3.3, 5.2, 1234.5, 0.91];
        let pts = spec.closed_loop_at(&no_files, &f).unwrap();
        assert_eq!(pts.len(), f.len());
        for (p, &fk) in pts.iter().zip(&f) {
            assert_eq!(p.frequency_hz, fk);
            let (g, h) = pendulum_lead_by_hand(fk);
            let l = g * h;
            let want = [
                ("plant", g),
                ("controller", h),
                ("open_loop", l),
                ("sensitivity", 1.0 / (1.0 + l)),
                ("complementary_sensitivity", l / (1.0 + l)),
                ("closed_loop_plant", g / (1.0 + l)),
                ("closed_loop_controller", h / (1.0 + l)),
            ];
            for ((k, got), (kw, w)) in p.named().into_iter().zip(want) {
                assert_eq!(k, kw);
                assert!(
                    (got - w).norm() <= 1e-9 * w.norm(),
                    "{k} at {fk} Hz: {got} vs {w}"
                );
            }
        }
        // At the resonance the loop damps the pendulum: |P S| far below
        // the open |P| = Q/(m w0^2).
        assert!(pts[2].closed_plant.norm() < 0.1 * pts[2].plant.norm());
        // bad frequencies are refused, naming what is wrong
        for bad in [vec![-1.0], vec![0.0], vec![f64::NAN], vec![]] {
            let e = spec
                .closed_loop_at(&no_files, &bad)
                .unwrap_err()
                .to_string();
            assert!(e.contains("frequency"), "{bad:?}: {e}");
        }
    }

    #[test]
    fn sensitivity_and_complementary_sensitivity_sum_to_one() {
        let lead = pendulum_lead_loop();
        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../examples/control/initial_lock.toml"),
        )
        .unwrap();
        let lock = LoopSpec::from_toml(&text).unwrap();
        let f = crate::freq::log_space(1e-3, 1e4, 300);
        for spec in [&lead, &lock] {
            for p in spec.closed_loop_at(&no_files, &f).unwrap() {
                let (s, t) = (p.sensitivity, p.complementary);
                let scale = 1.0 + s.norm() + t.norm();
                assert!(
                    (s + t - 1.0).norm() <= 1e-14 * scale,
                    "{}: S + T - 1 = {} at {} Hz",
                    spec.name,
                    s + t - 1.0,
                    p.frequency_hz
                );
            }
        }
    }

    /// At a unity-gain frequency `L = e^(i (PM - 180 deg))`, so `|1 + L| =
    /// 2 sin(PM/2)`: the sensitivity there is `1/(2 sin(PM/2))`. The UGF
    /// and PM of the pendulum loop are found in the test by bisection on
    /// the hand formulas; the thesis eq. 5.6 loop is checked against its
    /// own certified crossings.
    #[test]
    fn sensitivity_at_the_unity_gain_frequency_gives_the_phase_margin() {
        let spec = pendulum_lead_loop();
        let ln_l = |f: f64| {
            let (g, h) = pendulum_lead_by_hand(f);
            (g * h).norm().ln()
        };
        // |L| falls through 1 once above the resonance
        let (mut lo, mut hi) = (1.5, 100.0);
        assert!(ln_l(lo) > 0.0 && ln_l(hi) < 0.0);
        for _ in 0..200 {
            let mid = (lo * hi).sqrt();
            if ln_l(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let ugf = (lo * hi).sqrt();
        let (g, h) = pendulum_lead_by_hand(ugf);
        let pm = 180.0 + (g * h).arg().to_degrees();
        assert!((40.0..50.0).contains(&pm), "{pm}");
        let r = spec.run(&no_files).unwrap();
        assert_eq!(r.analysis.crossings.len(), 1);
        let c = &r.analysis.crossings[0];
        assert!((c.ugf_hz - ugf).abs() < 1e-9 * ugf, "{} vs {ugf}", c.ugf_hz);
        assert!(
            (c.phase_margin_deg - pm).abs() < 1e-6,
            "{} vs {pm}",
            c.phase_margin_deg
        );
        let s = spec.closed_loop_at(&no_files, &[ugf]).unwrap()[0].sensitivity;
        let want = 1.0 / (2.0 * (pm.to_radians() / 2.0).sin());
        assert!(
            (s.norm() - want).abs() < 1e-9 * want,
            "{} vs {want}",
            s.norm()
        );

        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../examples/control/initial_lock.toml"),
        )
        .unwrap();
        let lock = LoopSpec::from_toml(&text).unwrap();
        let r = lock.run(&no_files).unwrap();
        assert!(!r.analysis.crossings.is_empty());
        for c in &r.analysis.crossings {
            let p = lock.closed_loop_at(&no_files, &[c.ugf_hz]).unwrap()[0];
            assert!((p.open_loop.norm() - 1.0).abs() < 1e-9);
            let want = 1.0 / (2.0 * (c.phase_margin_deg.to_radians() / 2.0).sin()).abs();
            assert!(
                (p.sensitivity.norm() - want).abs() < 1e-8 * want,
                "UGF {} Hz: |S| {} vs {want}",
                c.ugf_hz,
                p.sensitivity.norm()
            );
        }
    }

    /// A pendulum (m, f0, Q) under velocity feedback through a first-order
    /// lag, `H = g s / (1 + tau s)`: with `D = m (s^2 + w0 s/Q + w0^2)(1 +
    /// tau s) + g s`, the closed forms are `S = m (s^2 + ..)(1 + tau s)/D`,
    /// `T = g s / D`, `P S = (1 + tau s)/D`, `H S = g s m (s^2 + ..)/D`.
    /// Checked on the grid and at frequencies off the grid (at the
    /// resonance, where the damping matters most) to 1e-9 relative: at the
    /// Q = 1e4 resonance `s^2 + w0^2` cancels, and the root form and the
    /// polynomial form differ by about `eps Q` = 2e-12 there.
    #[test]
    fn closed_loop_transfers_match_the_damped_pendulum_closed_form() {
        let (m, f0, q, g, tau) = (4.2, 0.91, 1e4, 30.0, 2e-3);
        let w0 = TWO_PI * f0;
        let text = format!(
            r#"
            name = "velocity damping"
            [plant]
            modes = [ {{ freq = "{f0} Hz", q = {q} }} ]
            dc_gain = {}
            [[filter]]
            type = "zpk"
            zeros_rad_s = [0.0]
            poles_rad_s = [{}]
            gain = {}
            [analysis]
            freq = {{ start = "10 mHz", stop = "100 Hz", points = 400 }}
            "#,
            1.0 / (m * w0 * w0),
            -1.0 / tau,
            g / tau
        );
        let spec = LoopSpec::from_toml(&text).unwrap();
        let r = spec.run(&no_files).unwrap();
        let want = |f: f64| {
            let s = C64::new(0.0, TWO_PI * f);
            let osc = s * s + s * (w0 / q) + w0 * w0;
            let d = m * osc * (1.0 + tau * s) + g * s;
            [
                m * osc * (1.0 + tau * s) / d,
                g * s / d,
                (1.0 + tau * s) / d,
                g * s * m * osc / d,
            ]
        };
        let check = |p: &ClosedLoopPoint| {
            let got = [
                p.sensitivity,
                p.complementary,
                p.closed_plant,
                p.closed_controller,
            ];
            for (i, (a, b)) in got.iter().zip(want(p.frequency_hz)).enumerate() {
                assert!(
                    (a - b).norm() <= 1e-9 * b.norm(),
                    "transfer {i} at {} Hz: {a} vs {b}",
                    p.frequency_hz
                );
            }
        };
        let grid = r.closed_loop();
        assert_eq!(grid.len(), 400);
        grid.iter().for_each(check);
        let off = [0.0123, f0, 0.9100001, 7.77, 1234.5];
        let pts = spec.closed_loop_at(&no_files, &off).unwrap();
        assert_eq!(pts.len(), off.len());
        pts.iter().for_each(check);
        // At the resonance the loop adds damping: |P S| = 1/|D| there,
        // far below the open plant's Q / (m w0^2).
        let at = &pts[1];
        assert!(at.closed_plant.norm() < 1e-3 * at.plant.norm());
    }

    /// A chain plant is computed at the asked frequencies, not taken from
    /// its analysis grid (5 points here): one pendulum, `x/x_g = k(1 +
    /// i/Q)/(k(1 + i/Q) - w^2)` per unit mass, `k = g/L`.
    #[test]
    fn chain_plant_closed_loop_is_exact_off_its_grid() {
        let spec = LoopSpec::from_toml(&pendulum_chain_loop(5)).unwrap();
        let f = [0.9123, 3.3];
        let pts = spec.closed_loop_at(&no_files, &f).unwrap();
        let kc = C64::new(1.0, 0.01) * crate::constants::G_N / 0.3;
        for (p, &fk) in pts.iter().zip(&f) {
            let w = TWO_PI * fk;
            let g = kc / (kc - w * w);
            let s = 1.0 / (1.0 + 0.5 * g);
            assert!((p.plant - g).norm() <= 1e-12 * g.norm(), "{fk}");
            assert!((p.sensitivity - s).norm() <= 1e-12 * s.norm(), "{fk}");
        }
        // one frequency alone is fine (no grid of two is needed)
        assert_eq!(spec.closed_loop_at(&no_files, &[3.3]).unwrap()[0], pts[1]);
    }

    /// A CSV plant is known only at its samples: exact there, interpolated
    /// between (exact for the power law `0.5 f^-2` of this table), refused
    /// outside the table with its range in the message.
    #[test]
    fn csv_plant_is_interpolated_inside_its_table_and_refused_outside() {
        let csv = |p: &str| -> Result<String, ControlError> {
            match p {
                "p.csv" => Ok("freq_hz,re,im\n1,0.5,0\n2,0.125,0\n4,0.03125,0\n".into()),
                _ => no_files(p),
            }
        };
        let cs = LoopSpec::from_toml(
            "name='c'\n[plant]\ncsv='p.csv'\n[analysis]\nopen_loop_unstable_poles=0\n",
        )
        .unwrap();
        let pts = cs.closed_loop_at(&csv, &[2.0, 3.0, 1.0, 4.0]).unwrap();
        for p in &pts {
            let g = 0.5 / (p.frequency_hz * p.frequency_hz);
            let s = 1.0 / (1.0 + g);
            assert!((p.plant - g).norm() <= 1e-14 * g, "{}", p.frequency_hz);
            assert!((p.sensitivity - s).norm() <= 1e-14, "{}", p.frequency_hz);
        }
        assert_eq!(pts[0].plant, C64::new(0.125, 0.0));
        for f in [0.5, 4.5] {
            let e = cs.closed_loop_at(&csv, &[2.0, f]).unwrap_err().to_string();
            assert!(e.contains(&format!("{f} Hz is outside")), "{e}");
            assert!(e.contains("1 to 4 Hz"), "{e}");
        }
    }

    #[test]
    fn bad_files_give_errors() {
        assert!(LoopSpec::from_toml("name = 1").is_err());
        let two = LoopSpec::from_toml("name='x'\n[plant]\nfoton='zpk([],[1],1,\"n\")'\nmodes=[]\n")
            .unwrap();
        assert!(two.run(&no_files).is_err());
        let badf = LoopSpec::from_toml("name='x'\n[plant]\nfoton='zpk([],[1],1,\"n\"'\n").unwrap();
        assert!(matches!(
            badf.run(&no_files),
            Err(ControlError::Foton { .. })
        ));
        let unknown = LoopSpec::from_toml(
            "name='x'\n[plant]\nfoton='zpk([],[1],1,\"n\")'\n[[filter]]\ntype='wobble'\n",
        );
        assert!(unknown.is_err());
    }

    fn aigo_file(path: &str) -> Result<String, ControlError> {
        if path == "aigo.toml" {
            Ok(crate::model::assembly::AIGO_TOML.to_string())
        } else {
            Err(ControlError::Data {
                what: format!("no such file {path}"),
            })
        }
    }

    const SUSP_LOOP: &str = r#"
        name = "AIGO test mass hold"
        [plant]
        suspension = { model = "aigo.toml", from = "tm.L", to = "tm.L", elements = "massless" }
        [[filter]]
        type = "gain"
        value = 1e12
        [[filter]]
        type = "lowpass"
        f = "0.2 Hz"
        order = 9
        [[filter]]
        type = "zeros_term"
        f = "1.5 Hz"
        order = 10
        [[filter]]
        type = "lowpass"
        f = "500 Hz"
        order = 5
        [analysis]
        freq = { start = "10 mHz", stop = "1 kHz", points = 1500 }
        open_loop_unstable_poles = 0
    "#;

    /// With exact elements the plant has the ribbons' violin modes (Q ~
    /// 2e7, 211.25 Hz): the same loop's gain crosses unity again within
    /// 1e-4 of the first violin group, the loop is unstable there without
    /// notches, and the verdict says so (thesis sec. 5.4.1 notches them).
    #[test]
    fn suspension_plant_with_exact_elements_sees_the_violin_modes() {
        let exact = SUSP_LOOP.replace(r#", elements = "massless""#, "");
        let r = LoopSpec::from_toml(&exact)
            .unwrap()
            .run(&aigo_file)
            .unwrap();
        let violin = 211.25;
        assert!(
            r.analysis
                .crossings
                .iter()
                .any(|c| (c.ugf_hz / violin - 1.0).abs() < 1e-4),
            "{:?}",
            r.analysis.crossings
        );
        assert_eq!(r.analysis.stability.is_stable(), Some(false));
    }

    const NOTCHED: &str =
        include_str!("../../../../examples/control/aigo-suspension-loop-notched.toml");

    fn example_files(path: &str) -> Result<String, ControlError> {
        aigo_file(path.trim_start_matches("../assembly/"))
    }

    /// The example aigo-suspension-loop-notched.toml: the eq. 5.6 loop on
    /// the exact AIGO plant is unstable without its violin_notches filter
    /// (the 211 and 422 Hz groups recross unity), stable with it by Nyquist
    /// (no closed-loop RHP pole), with every phase crossing above 200 Hz
    /// (the violin groups) at least the asked 10 dB from unity and |L| at
    /// every mode of every group below -10 dB; a single UGF whose phase
    /// margin is the massless-ribbon loop's less the notches' own phase at
    /// the UGF (under 1 deg). The figures quoted in docs/control.md.
    #[test]
    fn notched_exact_suspension_loop_is_stable() {
        let spec = LoopSpec::from_toml(NOTCHED).unwrap();
        let margin = 10.0;
        // without the notches: unstable, the violin groups recross unity
        let mut bare = spec.clone();
        bare.filters
            .retain(|f| !matches!(f, FilterSpec::ViolinNotches { .. }));
        assert_eq!(bare.filters.len(), spec.filters.len() - 1);
        let b = bare.run(&example_files).unwrap();
        assert_eq!(b.analysis.stability.is_stable(), Some(false));
        assert!(b.analysis.nyquist.as_ref().unwrap().closed_loop_rhp_poles > 0);
        for violin in [211.25, 422.49] {
            assert!(b
                .analysis
                .crossings
                .iter()
                .any(|c| (c.ugf_hz / violin - 1.0).abs() < 1e-4));
        }
        // docs/control.md: the un-notched exact loop
        let cb = &b.analysis.crossings[0];
        assert!((cb.ugf_hz - 52.333).abs() < 1e-3 && (cb.phase_margin_deg - 45.677).abs() < 1e-3);
        let worst = b
            .analysis
            .gain_margins
            .iter()
            .filter(|g| g.freq_hz > 200.0)
            .min_by(|x, y| x.gain_margin_db.total_cmp(&y.gain_margin_db))
            .unwrap();
        assert!(
            (worst.freq_hz - 211.2467).abs() < 1e-4 && (worst.gain_margin_db + 36.96).abs() < 0.01,
            "{worst:?}"
        );
        // with them: stable by Nyquist
        let r = spec.run(&example_files).unwrap();
        let a = &r.analysis;
        assert_eq!(a.stability.is_stable(), Some(true), "{:?}", a.stability);
        let ny = a.nyquist.as_ref().unwrap();
        assert_eq!(ny.closed_loop_rhp_poles, 0);
        assert_eq!(ny.open_loop_rhp_poles, 0);
        assert_eq!(a.crossings.len(), 1, "{:?}", a.crossings);
        let high: Vec<f64> = a
            .gain_margins
            .iter()
            .filter(|g| g.freq_hz > 200.0)
            .map(|g| g.gain_margin_db)
            .collect();
        assert!(high.iter().all(|&g| g >= margin), "{high:?}");
        // docs/control.md: 17.68 to 130.5 dB
        let (lo, hi) = high
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &g| (l.min(g), h.max(g)));
        assert!(
            (lo - 17.68).abs() < 0.01 && (hi - 130.5).abs() < 0.1,
            "{high:?}"
        );
        // groups without a notch: below -16 dB already (docs/control.md)
        for v in r.violin_notches.iter().filter(|v| v.notch_q.is_none()) {
            assert!(v.peak_db < -16.0, "{v:?}");
        }
        // |L| at every mode (from the modes' own frequencies, exact plant)
        let notched: Vec<_> = r
            .violin_notches
            .iter()
            .filter(|v| v.notch_q.is_some())
            .collect();
        assert!(notched.len() >= 2);
        for v in &r.violin_notches {
            assert!(v.notched_peak_db <= -margin, "{v:?}");
        }
        for want in [211.25, 422.49] {
            assert!(notched
                .iter()
                .any(|v| (v.centre_hz / want - 1.0).abs() < 1e-4));
        }
        let (h, _) = spec.controller_with(&example_files).unwrap();
        let model = crate::model::assembly::load_model(crate::model::assembly::AIGO_TOML).unwrap();
        let modes: Vec<f64> = model
            .assembly
            .modes(1000.0)
            .unwrap()
            .iter()
            .filter(|m| m.motion != ModeMotion::Body)
            .map(|m| m.frequency_hz)
            .collect();
        assert!(modes.len() >= 40);
        let g = plant_at(&spec.plant, &example_files, &modes).unwrap();
        for (f, gk) in modes.iter().zip(&g) {
            let l = gk * h.eval(C64::new(0.0, TWO_PI * f));
            assert!(20.0 * l.norm().log10() <= -margin, "{f} Hz: {l}");
        }
        // the phase margin: the massless-ribbon loop's (no violin modes, no
        // notches) less the notches' phase at the UGF
        let massless = NOTCHED.replace(r#"elements = "exact""#, r#"elements = "massless""#);
        let m = LoopSpec::from_toml(&massless).unwrap();
        let (h0, d0) = m.controller_with(&example_files).unwrap();
        assert!(d0.is_empty());
        let rm = m.run(&example_files).unwrap();
        let (c, c0) = (&a.crossings[0], &rm.analysis.crossings[0]);
        let s = C64::new(0.0, TWO_PI * c.ugf_hz);
        let lag = (h.eval(s) / h0.eval(s)).arg().to_degrees();
        assert!(lag < 0.0 && lag > -1.0, "{lag}");
        assert!((lag + 0.878).abs() < 1e-3, "{lag}");
        assert!(
            (c.phase_margin_deg - c0.phase_margin_deg - lag).abs() < 0.02,
            "{c:?} {c0:?} {lag}"
        );
        assert!((c0.ugf_hz - 52.336).abs() < 1e-3 && (c0.phase_margin_deg - 45.676).abs() < 1e-3);
        // docs/control.md
        assert!((c.ugf_hz - 52.327).abs() < 1e-3, "{c:?}");
        assert!((c.phase_margin_deg - 44.800).abs() < 1e-3, "{c:?}");
        let upper = a
            .gain_margins
            .iter()
            .find(|g| g.gain_margin_db > 0.0)
            .unwrap();
        assert!(
            (upper.freq_hz - 144.34).abs() < 0.01 && (upper.gain_margin_db - 10.370).abs() < 1e-3,
            "{upper:?}"
        );
        let q: Vec<(f64, f64, f64)> = notched
            .iter()
            .map(|v| (v.centre_hz, v.notch_q.unwrap(), v.depth_db.unwrap()))
            .collect();
        let want = [
            (211.2492, 17.28, 59.48),
            (422.4915, 1540.7, 32.50),
            (633.7414, 36367.0, 12.04),
        ];
        // peaks before and after (docs/control.md)
        let peaks = [(43.48, -15.38), (16.50, -15.39), (-3.96, -15.43)];
        for (v, (pb, pa)) in notched.iter().zip(peaks) {
            assert!(
                (v.peak_db - pb).abs() < 0.01 && (v.notched_peak_db - pa).abs() < 0.01,
                "{v:?}"
            );
        }
        assert_eq!(q.len(), want.len(), "{q:?}");
        for ((f, qn, d), (wf, wq, wd)) in q.iter().zip(want) {
            assert!(
                (f - wf).abs() < 1e-4 && (qn / wq - 1.0).abs() < 1e-3 && (d - wd).abs() < 0.01,
                "{q:?}"
            );
        }
    }

    /// A rational version of the notched example's plant: the lumped
    /// suspension (rigid-body modes, Q 1e4) times a violin dipole per member
    /// mode below 1 kHz that the exact plant shows as a peak (poles at the
    /// mode's frequency and Q, zeros placed so that the peak is the exact
    /// plant's there: `P_exact / P_lumped = 1 + i Q kappa` at the mode, `w_z^2
    /// = w_p^2 (1 - kappa)`). Its closed-loop
    /// poles (eigenvalues, not Nyquist) agree with the Nyquist verdicts of
    /// the exact plant: 4 in the right half-plane without the notches, all
    /// with negative real parts with them.
    #[test]
    fn notched_example_rational_version_has_stable_closed_loop_poles() {
        use crate::control::margins::analyse_rational;
        let spec = LoopSpec::from_toml(NOTCHED).unwrap();
        let mut bare = spec.clone();
        bare.filters
            .retain(|f| !matches!(f, FilterSpec::ViolinNotches { .. }));
        let mut lumped = bare.clone();
        let sp = lumped.plant.suspension.as_mut().unwrap();
        sp.form = SuspensionForm::Lumped;
        sp.q = Some(1e4);
        let Plant::Rational(g0) = lumped.plant(&example_files).unwrap() else {
            panic!("lumped is rational")
        };
        let model = crate::model::assembly::load_model(crate::model::assembly::AIGO_TOML).unwrap();
        let modes: Vec<(f64, f64)> = model
            .assembly
            .modes(1000.0)
            .unwrap()
            .iter()
            .filter(|m| m.motion != ModeMotion::Body)
            .map(|m| (m.frequency_hz, m.q.unwrap()))
            .collect();
        let f: Vec<f64> = modes.iter().map(|m| m.0).collect();
        let exact = plant_at(&spec.plant, &example_files, &f).unwrap();
        let mut g = g0.clone();
        let mut dipoles = 0;
        for (&(fp, q), pe) in modes.iter().zip(&exact) {
            let ratio = pe / g0.eval(C64::new(0.0, TWO_PI * fp));
            let kappa = ratio.im / q;
            if ratio.norm() < 2.0 {
                // not a peak: a mode the drive or the readout does not see,
                // or one sitting on an anti-resonance (the exact plant dips
                // there); leaving it out only raises the loop gain
                continue;
            }
            let fz = fp * (1.0 - kappa).sqrt();
            let pair = |f: f64| {
                crate::control::filters::resonance_roots(f, q)
                    .unwrap()
                    .to_vec()
            };
            g = g.series(&Zpk::new(pair(fz), pair(fp), (fp / fz).powi(2)).unwrap());
            dipoles += 1;
        }
        assert!(dipoles >= 3, "{dipoles}");
        // the rational version has the exact plant's peaks (within 10 %)
        for (&(fp, _), pe) in modes.iter().zip(&exact) {
            let s = C64::new(0.0, TWO_PI * fp);
            if (pe / g0.eval(s)).norm() < 2.0 {
                continue;
            }
            let gr = g.eval(s);
            assert!(
                (gr.norm() / pe.norm() - 1.0).abs() < 0.1,
                "{fp}: {gr} vs {pe}"
            );
        }
        let h0 = bare.controller().unwrap();
        let (h, _) = spec.controller_with(&example_files).unwrap();
        let before = analyse_rational(&g.series(&h0)).unwrap();
        let rhp = before
            .closed_loop_poles
            .iter()
            .filter(|p| p.re > 0.0)
            .count();
        assert_eq!(rhp, 4, "{:?}", before.closed_loop_poles);
        let after = analyse_rational(&g.series(&h)).unwrap();
        assert_eq!(
            after.stability.is_stable(),
            Some(true),
            "{:?}",
            after.stability
        );
        let worst = after
            .closed_loop_poles
            .iter()
            .map(|p| p.re)
            .fold(f64::MIN, f64::max);
        assert!(worst < 0.0, "{worst}");
    }

    /// violin_notches on a plant without modes, on the lumped form, with a
    /// bad margin, a margin that cannot be met or twice: each error names
    /// the filter entry and the field.
    #[test]
    fn violin_notches_bad_input_names_the_field() {
        let run = |t: &str| {
            LoopSpec::from_toml(t)
                .unwrap()
                .run(&example_files)
                .unwrap_err()
                .to_string()
        };
        let zpk = NOTCHED.replace(
            r#"suspension = { model = "../assembly/aigo.toml", from = "tm.L", to = "readout", elements = "exact" }"#,
            "zpk = { poles_rad_s = [[-0.05, 5.7]], gain = 0.24 }",
        );
        assert_ne!(zpk, NOTCHED);
        let e = run(&zpk);
        assert!(
            e.contains("filter 5 (violin_notches)") && e.contains("plant.zpk"),
            "{e}"
        );
        let lumped = NOTCHED.replace(
            r#"elements = "exact" }"#,
            r#"elements = "exact", form = "lumped", q = 1e4 }"#,
        );
        let e = run(&lumped);
        assert!(
            e.contains("filter 5 (violin_notches)") && e.contains("plant.suspension.form"),
            "{e}"
        );
        let e = run(&NOTCHED.replace("margin_db = 10", "margin_db = -3"));
        assert!(
            e.contains("filter 5 (violin_notches)") && e.contains("margin_db = -3"),
            "{e}"
        );
        let e = run(&NOTCHED.replace("margin_db = 10", "margin_db = 90"));
        assert!(
            e.contains("margin_db = 90 cannot be met") && e.contains("211.2"),
            "{e}"
        );
        let twice = NOTCHED.replace(
            "margin_db = 10\n",
            "margin_db = 10\n\n[[filter]]\ntype = \"violin_notches\"\nfmax = \"500 Hz\"\nmargin_db = 6\n",
        );
        let e = run(&twice);
        assert!(
            e.contains("filter 6 (violin_notches)") && e.contains("filter 5"),
            "{e}"
        );
        assert!(LoopSpec::from_toml(&NOTCHED.replace("margin_db = 10", "margin = 10")).is_err());
        // the plain controller cannot design them
        let e = LoopSpec::from_toml(NOTCHED)
            .unwrap()
            .controller()
            .unwrap_err()
            .to_string();
        assert!(e.contains("controller_with"), "{e}");
    }

    #[test]
    fn suspension_plant_matches_the_pendulum_and_its_margins() {
        let r = LoopSpec::from_toml(SUSP_LOOP)
            .unwrap()
            .run(&aigo_file)
            .unwrap();
        // Closed-form pendulum 1/(m (w0^2 - w^2)), w0^2 = g/L, near and
        // around the pendulum frequency (0.91 Hz); the ribbons' bending
        // stiffness (dilution ~1e-3) is the difference.
        let (m, l) = (4.2, 0.3);
        let w0sq = crate::constants::G_N / l;
        for (k, &f) in r.freq_hz.iter().enumerate() {
            if !(0.3..3.0).contains(&f) || (f - 0.91).abs() < 0.15 {
                continue;
            }
            let w = TWO_PI * f;
            let want = 1.0 / (m * (w0sq - w * w));
            let got = r.plant[k];
            assert!(
                (got.re - want).abs() < 0.01 * want.abs(),
                "{f}: {got} vs {want}"
            );
        }
        // The same loop on the closed-form pendulum (Q 1e4, like the
        // ribbons' diluted loss order): the same crossing and margin.
        let pend = SUSP_LOOP.replace(
            r#"suspension = { model = "aigo.toml", from = "tm.L", to = "tm.L", elements = "massless" }"#,
            &format!(
                "modes = [ {{ freq = {}, q = 1e4 }} ]\ndc_gain = {}",
                w0sq.sqrt() / TWO_PI,
                1.0 / (m * w0sq)
            ),
        );
        let p = LoopSpec::from_toml(&pend).unwrap().run(&no_files).unwrap();
        assert!(
            r.analysis.stability.is_stable() == Some(true),
            "{:?}",
            r.analysis.stability
        );
        let (a, b) = (&r.analysis.crossings, &p.analysis.crossings);
        assert!(!a.is_empty() && !b.is_empty());
        let (ca, cb) = (a.last().unwrap(), b.last().unwrap());
        assert!(
            (ca.ugf_hz - cb.ugf_hz).abs() < 1e-3 * cb.ugf_hz,
            "{ca:?} {cb:?}"
        );
        assert!(
            (ca.phase_margin_deg - cb.phase_margin_deg).abs() < 0.2,
            "{ca:?} {cb:?}"
        );
    }

    #[test]
    fn suspension_plant_lumped_form_is_rational() {
        let text = SUSP_LOOP.replace(
            r#"elements = "massless" }"#,
            r#"elements = "massless", form = "lumped", q = 1e4 }"#,
        );
        let r = LoopSpec::from_toml(&text).unwrap().run(&aigo_file).unwrap();
        assert!(r.open_loop_zpk.is_some());
        let w0sq = crate::constants::G_N / 0.3;
        let k = r.freq_hz.iter().position(|&f| f > 0.5).unwrap();
        let w = TWO_PI * r.freq_hz[k];
        let want = 1.0 / (4.2 * (w0sq - w * w));
        assert!((r.plant[k].re - want).abs() < 0.01 * want.abs());
        assert_eq!(r.analysis.stability.is_stable(), Some(true));
    }

    #[test]
    fn suspension_plant_bad_input_names_the_field() {
        let run = |t: &str| {
            LoopSpec::from_toml(t)
                .unwrap()
                .run(&aigo_file)
                .unwrap_err()
                .to_string()
        };
        let e = run(&SUSP_LOOP.replace(r#"from = "tm.L""#, r#"from = "tm.Q""#));
        assert!(
            e.contains("plant.suspension.from") && e.contains("Q"),
            "{e}"
        );
        let e = run(&SUSP_LOOP.replace(r#"to = "tm.L""#, r#"to = "mirror.L""#));
        assert!(
            e.contains("plant.suspension.to") && e.contains("mirror"),
            "{e}"
        );
        let e = run(&SUSP_LOOP.replace("aigo.toml", "missing.toml"));
        assert!(
            e.contains("plant.suspension.model") && e.contains("missing.toml"),
            "{e}"
        );
        let e = run(&SUSP_LOOP.replace(
            r#"elements = "massless" }"#,
            r#"elements = "massless", form = "lumped" }"#,
        ));
        assert!(e.contains("plant.suspension.q"), "{e}");
        let e = run(&SUSP_LOOP.replace(r#""massless""#, r#""rigid""#));
        assert!(e.contains("rigid"), "{e}");
        assert!(LoopSpec::from_toml(&SUSP_LOOP.replace("from =", "form_ =")).is_err());
    }
}
