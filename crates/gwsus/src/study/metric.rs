//! Named metrics of a built model (the reference is docs/studies.md,
//! "Metrics"). Every metric is computed with the library's own physics:
//! element modes ([`ElementProblem::modes`]), the static pendulum dilution
//! ([`ElementProblem::pendulum_dilution`], thesis eqs. 3.14-3.15), the exact
//! fluctuation-dissipation noise at the bottom end
//! ([`ElementProblem::thermal_noise_exact`]) or at an assembly's readout
//! ([`Assembly::thermal_noise_total`]), assembly modes
//! ([`Assembly::modes`]), transfer functions ([`Assembly::transfer`]) and
//! equilibrium stresses.
//!
//! Names (frequencies take units, bare numbers are Hz):
//!
//! | name | value |
//! | --- | --- |
//! | `freq:SEL`, `dilution:SEL`, `q:SEL`, `loss_angle:SEL` | of the mode SEL |
//! | `loss_angle_te:SEL` | the thermoelastic part of SEL's loss angle (element problems) |
//! | `noise:F` | thermal-noise ASD at F, m/sqrt(Hz) |
//! | `noise_rms:FLO:FHI` | sqrt of the PSD integrated from FLO to FHI, m |
//! | `tf:DRIVE:PROBE:F` | abs of the transfer function (assemblies, as `gwsus tf`) |
//! | `safety_factor`, `stress` | smallest breaking strength / stress; largest stress, Pa |
//! | `violin_count_x:F`, `violin_count_y:F` | violin modes below F |
//! | `violin_peak:N`, `violin_peak_mean`, `violin_peak_max` | ASD at the x violin modes |
//! | `noise_min`, `noise_min_freq` | the ASD minimum between the x pendulum and the first x violin mode |
//! | `violin_split:N` | spread (Hz) of the N-th group of x violin modes of an assembly |
//! | `db:METRIC` | 20 log10(METRIC / METRIC of the reference design), dB |
//! | `value:PATH` | the SI number at PATH of the point (a parameter, or the file's value) |
//!
//! Mode selectors SEL: `pendulum-x`, `pendulum-y`, `violin-x[-N]`,
//! `violin-y[-N]`, `bounce[-N]`, `torsion[-N]`, and on assemblies the body
//! modes `roll`, `pitch`, `yaw` (and `L`, `T`, `V`, `R`, `P`, `Y`, with
//! `-N` for the N-th such mode).

use super::{Built, StudyError};
use crate::assembly::Assembly;
use crate::dynamics::LossSelect;
use crate::element::noise::End;
use crate::element::{ElementProblem, Group};
use crate::modes::{Axis, Direction, ModeMotion, ModeOptions, Modes};
use std::sync::OnceLock;

/// A mode selector.
#[derive(Clone, Debug, PartialEq)]
pub enum Selector {
    /// The pendulum mode in x or y (`'x'`, `'y'`).
    Pendulum(char),
    /// The n-th violin (bending) mode in x or y, from 1.
    Violin(char, usize),
    /// The n-th bounce mode (element: axial; assembly: the n-th body mode
    /// dominated by V).
    Bounce(usize),
    /// The n-th torsion mode.
    Torsion(usize),
    /// The n-th body mode dominated by a coordinate (0..6 = L T V R P Y).
    Body(usize, usize),
}

/// A metric (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    /// The name as given (the output column).
    pub name: String,
    /// What it computes.
    pub kind: Kind,
}

/// What a metric computes.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// Mode frequency, Hz.
    Freq(Selector),
    /// Mode dilution factor.
    Dilution(Selector),
    /// Mode quality factor.
    Q(Selector),
    /// Mode loss angle.
    Loss(Selector),
    /// Thermoelastic part of a mode's loss angle.
    LossTe(Selector),
    /// Noise ASD at a frequency, Hz.
    Noise(f64),
    /// RMS over a band.
    NoiseRms(f64, f64),
    /// |TF| at a frequency.
    Tf(String, String, f64),
    /// Smallest safety factor.
    SafetyFactor,
    /// Largest stress, Pa.
    Stress,
    /// Violin modes in x or y below a frequency.
    ViolinCount(char, f64),
    /// ASD at the n-th x violin mode.
    ViolinPeak(usize),
    /// Mean ASD over the x violin modes below fmax.
    ViolinPeakMean,
    /// Largest ASD over the x violin modes below fmax.
    ViolinPeakMax,
    /// The noise minimum between pendulum and first violin, ASD.
    NoiseMin,
    /// Its frequency, Hz.
    NoiseMinFreq,
    /// Spread of the n-th group of x violin modes, Hz.
    ViolinSplit(usize),
    /// dB against the reference design.
    Db(Box<Metric>),
    /// The SI value at a model path (a study parameter or the file's).
    Param(String),
}

fn bad(name: &str, reason: impl Into<String>) -> StudyError {
    StudyError::Spec {
        what: format!("metric {name:?}"),
        reason: reason.into(),
    }
}

fn freq(name: &str, t: &str) -> Result<f64, StudyError> {
    let v = crate::units::parse_as(t.trim(), crate::units::Dim::FREQUENCY)
        .map_err(|e| bad(name, format!("frequency {t:?}: {e}")))?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(bad(name, format!("frequency {t:?} must be positive")))
    }
}

fn parse_selector(name: &str, s: &str) -> Result<Selector, StudyError> {
    let s = s.trim();
    let (head, n) = match s.rsplit_once('-') {
        Some((h, k)) if k.parse::<usize>().is_ok() => (h, k.parse::<usize>().unwrap_or(0)),
        _ => (s, 1),
    };
    if n == 0 {
        return Err(bad(name, "mode numbers start at 1"));
    }
    let dof = |d: usize| Ok(Selector::Body(d, n));
    match head {
        "pendulum-x" | "pendulum" => Ok(Selector::Pendulum('x')),
        "pendulum-y" => Ok(Selector::Pendulum('y')),
        "violin-x" | "violin" => Ok(Selector::Violin('x', n)),
        "violin-y" => Ok(Selector::Violin('y', n)),
        "bounce" => Ok(Selector::Bounce(n)),
        "torsion" => Ok(Selector::Torsion(n)),
        "L" => dof(0),
        "T" => dof(1),
        "V" => dof(2),
        "R" | "roll" => dof(3),
        "P" | "pitch" => dof(4),
        "Y" | "yaw" => dof(5),
        _ => Err(bad(
            name,
            format!(
                "unknown mode {s:?}; use pendulum-x, pendulum-y, violin-x-N, violin-y-N, bounce-N, torsion-N, roll, pitch, yaw or L T V R P Y"
            ),
        )),
    }
}

const NAMES: &str = "value:PATH, freq:SEL, dilution:SEL, q:SEL, loss_angle:SEL, loss_angle_te:SEL, noise:F, noise_rms:FLO:FHI, tf:DRIVE:PROBE:F, safety_factor, stress, violin_count_x:F, violin_count_y:F, violin_peak:N, violin_peak_mean, violin_peak_max, noise_min, noise_min_freq, violin_split:N, db:METRIC";

impl Metric {
    /// Parse a metric name.
    pub fn parse<'a>(name: &'a str) -> Result<Metric, StudyError> {
        let n = name.trim();
        let (head, rest) = match n.split_once(':') {
            Some((h, r)) => (h.trim(), Some(r)),
            None => (n, None),
        };
        fn need<'s>(n: &str, head: &str, r: Option<&'s str>) -> Result<&'s str, StudyError> {
            r.ok_or_else(|| bad(n, format!("{head} needs an argument after `:`")))
        }
        let need = |r: Option<&'a str>| need(n, head, r);
        let count = |r: Option<&'a str>| -> Result<usize, StudyError> {
            let t = need(r)?.trim();
            match t.parse::<usize>() {
                Ok(k) if k >= 1 => Ok(k),
                _ => Err(bad(n, format!("{t:?}: give a mode number from 1"))),
            }
        };
        let none = |r: Option<&str>, k: Kind| -> Result<Kind, StudyError> {
            match r {
                None => Ok(k),
                Some(_) => Err(bad(n, format!("{head} takes no argument"))),
            }
        };
        let kind = match head {
            "freq" => Kind::Freq(parse_selector(n, need(rest)?)?),
            "dilution" => Kind::Dilution(parse_selector(n, need(rest)?)?),
            "q" => Kind::Q(parse_selector(n, need(rest)?)?),
            "loss_angle" => Kind::Loss(parse_selector(n, need(rest)?)?),
            "loss_angle_te" => Kind::LossTe(parse_selector(n, need(rest)?)?),
            "noise" => Kind::Noise(freq(n, need(rest)?)?),
            "noise_rms" => {
                let r = need(rest)?;
                let (a, b) = r
                    .split_once(':')
                    .ok_or_else(|| bad(n, "noise_rms:FLO:FHI"))?;
                let (lo, hi) = (freq(n, a)?, freq(n, b)?);
                if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
                    return Err(bad(n, "FHI must be above FLO"));
                }
                Kind::NoiseRms(lo, hi)
            }
            "tf" => {
                let p: Vec<&str> = need(rest)?.split(':').collect();
                if p.len() != 3 {
                    return Err(bad(n, "tf:DRIVE:PROBE:F, e.g. tf:tm.L:tm.P:1Hz"));
                }
                Kind::Tf(p[0].trim().into(), p[1].trim().into(), freq(n, p[2])?)
            }
            "safety_factor" => none(rest, Kind::SafetyFactor)?,
            "stress" => none(rest, Kind::Stress)?,
            "violin_count_x" => Kind::ViolinCount('x', freq(n, need(rest)?)?),
            "violin_count_y" => Kind::ViolinCount('y', freq(n, need(rest)?)?),
            "violin_peak" => Kind::ViolinPeak(count(rest)?),
            "violin_peak_mean" => none(rest, Kind::ViolinPeakMean)?,
            "violin_peak_max" => none(rest, Kind::ViolinPeakMax)?,
            "noise_min" => none(rest, Kind::NoiseMin)?,
            "noise_min_freq" => none(rest, Kind::NoiseMinFreq)?,
            "violin_split" => Kind::ViolinSplit(count(rest)?),
            "value" => Kind::Param(super::canonical_path(need(rest)?)?),
            "db" => {
                let inner = Metric::parse(need(rest)?)?;
                if matches!(inner.kind, Kind::Db(_)) {
                    return Err(bad(n, "db:db: is not a metric"));
                }
                Kind::Db(Box::new(inner))
            }
            _ => return Err(bad(n, format!("unknown metric; metrics are {NAMES}"))),
        };
        Ok(Metric {
            name: n.to_string(),
            kind,
        })
    }

    /// Whether the metric is relative to the reference design.
    pub fn needs_reference(&self) -> bool {
        matches!(self.kind, Kind::Db(_))
    }

    /// The metric inside `db:`.
    pub fn inner(&self) -> Option<&Metric> {
        match &self.kind {
            Kind::Db(m) => Some(m),
            _ => None,
        }
    }

    /// The mode-search limit this metric needs beyond the study's, Hz.
    /// Whether the metric reads bending modes along x and along y (x along
    /// the beam, y transverse), so that an element's mode search skips a
    /// direction no metric reads.
    fn bending_directions(&self) -> [bool; 2] {
        let c = |c: char| [c == 'x', c == 'y'];
        let sel = |s: &Selector| match *s {
            Selector::Pendulum(d) | Selector::Violin(d, _) => c(d),
            _ => [false; 2],
        };
        match &self.kind {
            Kind::Freq(s) | Kind::Dilution(s) | Kind::Q(s) | Kind::Loss(s) | Kind::LossTe(s) => {
                sel(s)
            }
            Kind::ViolinCount(d, _) => c(*d),
            Kind::ViolinPeak(_)
            | Kind::ViolinPeakMean
            | Kind::ViolinPeakMax
            | Kind::NoiseMin
            | Kind::NoiseMinFreq
            | Kind::ViolinSplit(_) => [true, false],
            Kind::Db(m) => m.bending_directions(),
            Kind::Noise(_)
            | Kind::NoiseRms(..)
            | Kind::Tf(..)
            | Kind::SafetyFactor
            | Kind::Stress
            | Kind::Param(_) => [false; 2],
        }
    }

    fn fmax_need(&self) -> f64 {
        match &self.kind {
            Kind::ViolinCount(_, f) => *f,
            Kind::Db(m) => m.fmax_need(),
            _ => 0.0,
        }
    }
}

/// A comparison of a constraint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// `>=`
    Ge,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `<`
    Lt,
}

/// A constraint `METRIC>=X` (also `<=`, `>`, `<`), SI bound.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// As written.
    pub text: String,
    /// The metric.
    pub metric: Metric,
    /// The comparison.
    pub op: Op,
    /// The bound, SI.
    pub bound: f64,
}

impl Constraint {
    /// Parse `METRIC>=X`.
    pub fn parse(text: &str) -> Result<Constraint, StudyError> {
        let t = text.trim();
        for (s, op) in [(">=", Op::Ge), ("<=", Op::Le), (">", Op::Gt), ("<", Op::Lt)] {
            if let Some((m, b)) = t.split_once(s) {
                let metric = Metric::parse(m)?;
                let bound = crate::units::parse_quantity(b.trim())
                    .map_err(|e| bad(t, format!("bound {:?}: {e}", b.trim())))?
                    .0;
                return Ok(Constraint {
                    text: t.to_string(),
                    metric,
                    op,
                    bound,
                });
            }
        }
        Err(StudyError::Spec {
            what: format!("constraint {t:?}"),
            reason: "write METRIC>=X, METRIC<=X, METRIC>X or METRIC<X (e.g. safety_factor>=2)"
                .into(),
        })
    }

    /// Whether a value satisfies it.
    pub fn holds(&self, v: f64) -> bool {
        match self.op {
            Op::Ge => v >= self.bound,
            Op::Le => v <= self.bound,
            Op::Gt => v > self.bound,
            Op::Lt => v < self.bound,
        }
    }

    /// How far a value is outside (0 when it holds), relative to the bound.
    pub fn violation(&self, v: f64) -> f64 {
        if self.holds(v) {
            return 0.0;
        }
        let scale = self.bound.abs().max(f64::MIN_POSITIVE);
        ((v - self.bound).abs() / scale).max(1e-12)
    }
}

/// One mode in a form shared by element problems and assemblies.
#[derive(Clone, Debug)]
struct ModeView {
    f: f64,
    class: Class,
    dilution: Option<f64>,
    loss: Option<f64>,
    q: Option<f64>,
    /// index into the element's `Modes` (element problems)
    element_index: Option<usize>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Class {
    Pendulum(char),
    Violin(char),
    Axial,
    Torsion,
    Body(usize),
    Other,
}

enum ModeSet {
    Element(Modes, Vec<ModeView>),
    Assembly(Vec<ModeView>),
}

impl ModeSet {
    fn views(&self) -> &[ModeView] {
        match self {
            ModeSet::Element(_, v) | ModeSet::Assembly(v) => v,
        }
    }
}

/// A cached transfer function: (drive, probe) and abs TF at its frequencies.
type TfEntry = ((String, String), Result<Vec<f64>, String>);

/// Evaluates metrics on one built model, sharing the mode search between
/// them.
pub struct Evaluator<'a> {
    built: &'a Built,
    fmax_hz: f64,
    motions: Vec<ModeMotion>,
    /// the bending directions the metrics read
    directions: Vec<Axis>,
    modes: OnceLock<Result<ModeSet, String>>,
    noise_min: OnceLock<Result<(f64, f64), String>>,
    /// the frequencies of the `tf` metrics of each (drive, probe): one
    /// transfer-function call serves them all
    tf_freqs: Vec<((String, String), Vec<f64>)>,
    tf_cache: std::sync::Mutex<Vec<TfEntry>>,
}

fn merr(m: &Metric, reason: impl Into<String>) -> StudyError {
    StudyError::Metric {
        metric: m.name.clone(),
        reason: reason.into(),
    }
}

impl<'a> Evaluator<'a> {
    /// An evaluator for `metrics` on `built`, modes searched below
    /// `fmax_hz` (raised to what a violin-count metric needs).
    pub fn new(built: &'a Built, fmax_hz: f64, metrics: &[Metric]) -> Self {
        let need = metrics
            .iter()
            .map(Metric::fmax_need)
            .fold(fmax_hz, f64::max);
        // an element's mode search covers only the motions the metrics use
        let mut motions = vec![ModeMotion::Bending];
        for m in metrics {
            let k = match &m.kind {
                Kind::Db(i) => &i.kind,
                k => k,
            };
            let sel = match k {
                Kind::Freq(s)
                | Kind::Dilution(s)
                | Kind::Q(s)
                | Kind::Loss(s)
                | Kind::LossTe(s) => Some(s),
                _ => None,
            };
            match sel {
                Some(Selector::Bounce(_)) if !motions.contains(&ModeMotion::Axial) => {
                    motions.push(ModeMotion::Axial)
                }
                Some(Selector::Torsion(_)) if !motions.contains(&ModeMotion::Torsion) => {
                    motions.push(ModeMotion::Torsion)
                }
                _ => {}
            }
        }
        let mut along = [false; 2];
        for m in metrics {
            let d = m.bending_directions();
            along = [along[0] || d[0], along[1] || d[1]];
        }
        let directions: Vec<Axis> = [Axis::X, Axis::Y]
            .into_iter()
            .zip(along)
            .filter_map(|(a, on)| on.then_some(a))
            .collect();
        let mut tf_freqs: Vec<((String, String), Vec<f64>)> = Vec::new();
        for m in metrics {
            let k = match &m.kind {
                Kind::Db(i) => &i.kind,
                k => k,
            };
            if let Kind::Tf(a, b, f) = k {
                let key = (a.clone(), b.clone());
                match tf_freqs.iter_mut().find(|x| x.0 == key) {
                    Some(x) => x.1.push(*f),
                    None => tf_freqs.push((key, vec![*f])),
                }
            }
        }
        Evaluator {
            built,
            fmax_hz: need,
            motions,
            directions,
            modes: OnceLock::new(),
            noise_min: OnceLock::new(),
            tf_freqs,
            tf_cache: std::sync::Mutex::new(Vec::new()),
        }
    }

    fn element_pendulum(p: &ElementProblem) -> bool {
        !(p.top.fixed_translation && p.bottom.fixed_translation)
    }

    fn mode_set(&self) -> Result<&ModeSet, String> {
        self.modes
            .get_or_init(|| match self.built {
                Built::Element(p) => {
                    let modes = p
                        .modes(&ModeOptions {
                            f_max_hz: self.fmax_hz,
                            motions: Some(self.motions.clone()),
                            directions: Some(self.directions.clone()),
                            ..Default::default()
                        })
                        .map_err(|e| e.to_string())?;
                    // the pendulum mode of each direction: the bending mode
                    // with the largest mass-normalised amplitude at the free
                    // end (the smallest effective mass); violin modes are the
                    // bending modes above it, a body's rocking modes below it
                    let pend = Self::element_pendulum(p);
                    let end = usize::from(!p.bottom.fixed_translation);
                    let pend_of = |d: Axis| -> Option<usize> {
                        if !pend {
                            return None;
                        }
                        modes
                            .modes
                            .iter()
                            .enumerate()
                            .filter(|(_, m)| {
                                m.motion == ModeMotion::Bending
                                    && m.direction == d
                                    && m.frequency_hz > 0.0
                            })
                            .max_by(|a, b| {
                                a.1.end_amplitude_sq[end].total_cmp(&b.1.end_amplitude_sq[end])
                            })
                            .map(|(i, _)| i)
                    };
                    let pends = [pend_of(Axis::X), pend_of(Axis::Y)];
                    let views = modes
                        .modes
                        .iter()
                        .enumerate()
                        .flat_map(|(i, m)| {
                            let class = match (m.motion, m.direction) {
                                (ModeMotion::Bending, d @ (Axis::X | Axis::Y)) => {
                                    let c = if d == Axis::X { 'x' } else { 'y' };
                                    let k = usize::from(d == Axis::Y);
                                    match pends[k] {
                                        Some(j) if j == i => Class::Pendulum(c),
                                        Some(j)
                                            if m.frequency_hz <= modes.modes[j].frequency_hz =>
                                        {
                                            Class::Other
                                        }
                                        _ if m.frequency_hz > 0.0 => Class::Violin(c),
                                        _ => Class::Other,
                                    }
                                }
                                (ModeMotion::Axial, _) => Class::Axial,
                                (ModeMotion::Torsion, _) => Class::Torsion,
                                _ => Class::Other,
                            };
                            // a multiple mode counts once per coincident mode
                            (0..m.multiplicity.max(1))
                                .map(|_| ModeView {
                                    f: m.frequency_hz,
                                    class,
                                    dilution: Some(m.dilution),
                                    loss: Some(m.loss_angle),
                                    q: m.q,
                                    element_index: Some(i),
                                })
                                .collect::<Vec<_>>()
                        })
                        .collect();
                    Ok(ModeSet::Element(modes, views))
                }
                Built::Assembly(a) => {
                    let modes = a.modes(self.fmax_hz).map_err(|e| e.to_string())?;
                    let views = modes
                        .iter()
                        .map(|m| {
                            let class = match (m.motion, m.direction) {
                                (ModeMotion::Body, _) => Class::Body(m.dof.index()),
                                (ModeMotion::Bending, Direction::X) => Class::Violin('x'),
                                (ModeMotion::Bending, Direction::Y) => Class::Violin('y'),
                                (ModeMotion::Axial, _) => Class::Axial,
                                (ModeMotion::Torsion, _) => Class::Torsion,
                                _ => Class::Other,
                            };
                            ModeView {
                                f: m.frequency_hz,
                                class,
                                dilution: m.dilution,
                                loss: m.loss_angle,
                                q: m.q,
                                element_index: None,
                            }
                        })
                        .collect();
                    Ok(ModeSet::Assembly(views))
                }
            })
            .as_ref()
            .map_err(|e| e.clone())
    }

    fn nth(&self, m: &Metric, class: Class, n: usize) -> Result<&ModeView, StudyError> {
        let set = self.mode_set().map_err(|e| merr(m, e))?;
        set.views()
            .iter()
            .filter(|v| v.class == class)
            .nth(n - 1)
            .ok_or_else(|| {
                merr(
                    m,
                    format!(
                        "no such mode below {} Hz (raise the study's fmax, or the model has none)",
                        self.fmax_hz
                    ),
                )
            })
    }

    fn select(&self, m: &Metric, s: &Selector) -> Result<&ModeView, StudyError> {
        let is_asm = matches!(self.built, Built::Assembly(_));
        match *s {
            Selector::Pendulum(c) if is_asm => {
                self.nth(m, Class::Body(if c == 'x' { 0 } else { 1 }), 1)
            }
            Selector::Pendulum(c) => self.nth(m, Class::Pendulum(c), 1),
            Selector::Violin(c, n) => self.nth(m, Class::Violin(c), n),
            Selector::Bounce(n) if is_asm => self.nth(m, Class::Body(2), n),
            Selector::Bounce(n) => self.nth(m, Class::Axial, n),
            Selector::Torsion(n) => self.nth(m, Class::Torsion, n),
            Selector::Body(d, n) if is_asm => self.nth(m, Class::Body(d), n),
            Selector::Body(..) => Err(merr(
                m,
                "body modes (roll, pitch, yaw, L..Y) are modes of assemblies; an element problem has pendulum-x/y, violin-x/y-N, bounce-N, torsion-N",
            )),
        }
    }

    /// Thermal-noise ASD at the readout (assembly) or the bottom end in x
    /// (element problem), m/sqrt(Hz).
    pub fn asd(&self, freqs: &[f64]) -> Result<Vec<f64>, String> {
        match self.built {
            Built::Element(p) => {
                if p.bottom.fixed_translation {
                    return Err("the element's bottom end is fixed: it has no displacement noise (give the bottom a mass)".into());
                }
                Ok(p.thermal_noise_exact(End::Bottom, Axis::X, freqs)
                    .map_err(|e| e.to_string())?
                    .into_iter()
                    .map(|s| s.max(0.0).sqrt())
                    .collect())
            }
            Built::Assembly(a) => a.thermal_noise_total(freqs).map_err(|e| e.to_string()),
        }
    }

    fn x_violins(&self, m: &Metric) -> Result<Vec<f64>, StudyError> {
        let set = self.mode_set().map_err(|e| merr(m, e))?;
        let mut f: Vec<f64> = set
            .views()
            .iter()
            .filter(|v| v.class == Class::Violin('x'))
            .map(|v| v.f)
            .collect();
        // one peak per distinct frequency (a degenerate group is one peak)
        f.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
        if f.is_empty() {
            return Err(merr(
                m,
                format!("no x violin mode below {} Hz", self.fmax_hz),
            ));
        }
        Ok(f)
    }

    /// The noise minimum between the x pendulum mode and the first x violin
    /// mode: (ASD, frequency). A 400-point log scan strictly between the
    /// two, refined by golden section in ln f to 1e-7 relative.
    fn noise_min(&self, m: &Metric) -> Result<(f64, f64), StudyError> {
        self.noise_min
            .get_or_init(|| {
                let lo = self
                    .select(m, &Selector::Pendulum('x'))
                    .map_err(|e| e.to_string())?
                    .f;
                let hi = self
                    .select(m, &Selector::Violin('x', 1))
                    .map_err(|e| e.to_string())?
                    .f;
                noise_minimum(&|f: &[f64]| self.asd(f), lo, hi)
            })
            .clone()
            .map_err(|e| merr(m, e))
    }

    /// The value of a metric (a `db:` metric needs the reference: use
    /// [`Evaluator::value_ref`]).
    pub fn value(&self, m: &Metric) -> Result<f64, StudyError> {
        self.value_ref(m, None)
    }

    /// The value of a metric, `reference` the value of a `db:` metric's
    /// inner metric on the reference design.
    pub fn value_ref(&self, m: &Metric, reference: Option<f64>) -> Result<f64, StudyError> {
        let e = |r: String| merr(m, r);
        let v = match &m.kind {
            Kind::Freq(s) => self.select(m, s)?.f,
            Kind::Dilution(s) => match (s, self.built) {
                // both ends fixed: the static pendulum shape (eqs. 3.14-3.15)
                (Selector::Pendulum(c), Built::Element(p)) if !Self::element_pendulum(p) => {
                    let g = if *c == 'x' {
                        Group::BendX
                    } else {
                        Group::BendY
                    };
                    p.pendulum_dilution(g, Some(0.0), Some(0.0))
                        .map_err(|x| e(x.to_string()))?
                        .dilution
                }
                _ => self
                    .select(m, s)?
                    .dilution
                    .ok_or_else(|| e("the model gives no dilution for this mode".into()))?,
            },
            Kind::Q(s) => self
                .select(m, s)?
                .q
                .ok_or_else(|| e("the mode has no loss".into()))?,
            Kind::Loss(s) => self
                .select(m, s)?
                .loss
                .ok_or_else(|| e("the model gives no loss angle for this mode".into()))?,
            Kind::LossTe(s) => {
                let Built::Element(p) = self.built else {
                    return Err(e("loss_angle_te is a metric of element problems".into()));
                };
                let v = self.select(m, s)?;
                let (ModeSet::Element(modes, _), Some(i)) =
                    (self.mode_set().map_err(e)?, v.element_index)
                else {
                    return Err(e("no element mode".into()));
                };
                let mode = &modes.modes[i];
                let te = LossSelect {
                    bulk: false,
                    surface: false,
                    ..LossSelect::ALL
                };
                mode.energies
                    .elastic_fractions
                    .iter()
                    .map(|&(k, mo, fr)| {
                        fr * p
                            .element
                            .section_loss(k, mo, mode.frequency_hz, p.tension, te)
                    })
                    .sum()
            }
            Kind::Noise(f) => self.asd(&[*f]).map_err(e)?[0],
            Kind::NoiseRms(lo, hi) => {
                // trapezoid on 400 log-spaced points (in ln f: PSD * f d ln f)
                let fs = crate::freq::log_space(*lo, *hi, 400);
                let a = self.asd(&fs).map_err(e)?;
                let g: Vec<f64> = fs.iter().zip(&a).map(|(f, a)| a * a * f).collect();
                let mut s = 0.0;
                for k in 1..fs.len() {
                    s += 0.5 * (g[k] + g[k - 1]) * (fs[k].ln() - fs[k - 1].ln());
                }
                s.sqrt()
            }
            Kind::Tf(from, to, f) => {
                let Built::Assembly(a) = self.built else {
                    return Err(e("tf is a metric of assemblies".into()));
                };
                self.tf(a, from, to, *f).map_err(e)?
            }
            Kind::SafetyFactor | Kind::Stress => {
                let (sf, st) = strength(self.built).map_err(e)?;
                if matches!(m.kind, Kind::SafetyFactor) {
                    sf
                } else {
                    st
                }
            }
            Kind::ViolinCount(c, f) => {
                let set = self.mode_set().map_err(e)?;
                set.views()
                    .iter()
                    .filter(|v| v.class == Class::Violin(*c) && v.f < *f)
                    .count() as f64
            }
            Kind::ViolinPeak(n) => {
                let f = self.x_violins(m)?;
                let fk = *f.get(n - 1).ok_or_else(|| {
                    e(format!(
                        "only {} x violin modes below {} Hz",
                        f.len(),
                        self.fmax_hz
                    ))
                })?;
                self.asd(&[fk]).map_err(e)?[0]
            }
            Kind::ViolinPeakMean | Kind::ViolinPeakMax => {
                let f = self.x_violins(m)?;
                let a = self.asd(&f).map_err(e)?;
                if matches!(m.kind, Kind::ViolinPeakMax) {
                    a.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                } else {
                    a.iter().sum::<f64>() / a.len() as f64
                }
            }
            Kind::NoiseMin => self.noise_min(m)?.0,
            Kind::NoiseMinFreq => self.noise_min(m)?.1,
            Kind::ViolinSplit(n) => {
                let Built::Assembly(a) = self.built else {
                    return Err(e("violin_split is a metric of assemblies".into()));
                };
                let k = a.members().len();
                let set = self.mode_set().map_err(e)?;
                let f: Vec<f64> = set
                    .views()
                    .iter()
                    .filter(|v| v.class == Class::Violin('x'))
                    .map(|v| v.f)
                    .skip((n - 1) * k)
                    .take(k)
                    .collect();
                if f.len() < k {
                    return Err(e(format!(
                        "group {n} of {k} x violin modes is not complete below {} Hz",
                        self.fmax_hz
                    )));
                }
                f.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                    - f.iter().cloned().fold(f64::INFINITY, f64::min)
            }
            Kind::Param(_) => {
                return Err(e(
                    "value:PATH is read from the point's parameters (Core::evaluate)".into(),
                ))
            }
            Kind::Db(inner) => {
                let v = self.value(inner)?;
                let r = reference
                    .ok_or_else(|| e("the reference design has no value for it".into()))?;
                if !(v > 0.0 && r > 0.0) {
                    return Err(e(format!("dB of non-positive values ({v}, reference {r})")));
                }
                20.0 * (v / r).log10()
            }
        };
        if !v.is_finite() {
            return Err(e(format!("not finite ({v})")));
        }
        Ok(v)
    }
}

impl Evaluator<'_> {
    /// |TF| of `probe / drive` at `f`: one [`Assembly::transfer`] call per
    /// (drive, probe) at every frequency the metrics ask for (the same
    /// numbers as separate calls: the frequencies are independent).
    fn tf(&self, a: &Assembly, from: &str, to: &str, f: f64) -> Result<f64, String> {
        let key = (from.to_string(), to.to_string());
        let freqs = self
            .tf_freqs
            .iter()
            .find(|x| x.0 == key)
            .map(|x| x.1.clone())
            .unwrap_or_else(|| vec![f]);
        let mut cache = self.tf_cache.lock().unwrap_or_else(|p| p.into_inner());
        if !cache.iter().any(|x| x.0 == key) {
            let v = tf_abs_all(a, from, to, &freqs);
            cache.push((key.clone(), v));
        }
        let (_, v) = cache.iter().find(|x| x.0 == key).expect("just filled");
        let v = v.as_ref().map_err(|e| e.clone())?;
        match freqs.iter().position(|&g| g == f) {
            Some(i) => Ok(v[i]),
            None => tf_abs(a, from, to, f),
        }
    }
}

/// |TF| of `probe / drive` at each of `freqs` (Hz).
fn tf_abs_all(a: &Assembly, from: &str, to: &str, freqs: &[f64]) -> Result<Vec<f64>, String> {
    let d = a.parse_drive(from).map_err(|e| e.to_string())?;
    let p = a.parse_probe(to).map_err(|e| e.to_string())?;
    Ok(a.transfer(&d, &p, freqs)
        .map_err(|e| e.to_string())?
        .iter()
        .map(|c| c.norm())
        .collect())
}

/// |TF| of `probe / drive` at `f` (Hz).
fn tf_abs(a: &Assembly, from: &str, to: &str, f: f64) -> Result<f64, String> {
    let d = a.parse_drive(from).map_err(|e| e.to_string())?;
    let p = a.parse_probe(to).map_err(|e| e.to_string())?;
    Ok(a.transfer(&d, &p, &[f]).map_err(|e| e.to_string())?[0].norm())
}

/// (smallest safety factor, largest stress in Pa) over every section.
fn strength(b: &Built) -> Result<(f64, f64), String> {
    let mut sf = f64::INFINITY;
    let mut st: f64 = 0.0;
    match b {
        Built::Element(p) => {
            for s in &p.element.sections {
                let stress = p.tension / s.profile.area();
                st = st.max(stress);
                sf = sf.min(s.material.breaking_strength_pa / stress);
            }
        }
        Built::Assembly(a) => {
            for m in &a.equilibrium().members {
                for s in &m.sections {
                    st = st.max(s.stress_pa);
                    sf = sf.min(s.safety_factor);
                }
            }
        }
    }
    if st == 0.0 {
        return Err("no loaded section".into());
    }
    Ok((sf, st))
}

/// An ASD function of frequencies (Hz).
pub type AsdFn<'a> = dyn Fn(&[f64]) -> Result<Vec<f64>, String> + 'a;

/// The minimum of `asd` strictly between `lo` and `hi` (Hz): a 400-point
/// log scan, then golden section in ln f around the lowest point to
/// 1e-7 relative. Returns (ASD, frequency).
pub fn noise_minimum(asd: &AsdFn<'_>, lo: f64, hi: f64) -> Result<(f64, f64), String> {
    if !(hi > lo && lo > 0.0) {
        return Err(format!(
            "the first violin mode ({hi} Hz) is not above the pendulum mode ({lo} Hz)"
        ));
    }
    let n = 400;
    let (a, b) = (lo.ln(), hi.ln());
    let fs: Vec<f64> = (1..n)
        .map(|k| (a + (b - a) * k as f64 / n as f64).exp())
        .collect();
    let v = asd(&fs)?;
    let k = v
        .iter()
        .enumerate()
        .fold(
            (0, f64::INFINITY),
            |(bi, bv), (i, &x)| if x < bv { (i, x) } else { (bi, bv) },
        )
        .0;
    let step = (b - a) / n as f64;
    let x0 = fs[k].ln();
    let (l, r) = (x0 - step, x0 + step);
    // golden section on -ASD in ln f, to 1e-7
    let (x, neg) = crate::numerics::golden_section_max(
        &mut |x: f64| -> Result<f64, String> { Ok(-asd(&[x.exp()])?[0]) },
        l,
        r,
        1e-7,
    )?;
    let fx = -neg;
    // the scan's own best point if the refinement did not improve on it
    if v[k] < fx {
        return Ok((v[k], fs[k]));
    }
    Ok((fx, x.exp()))
}
