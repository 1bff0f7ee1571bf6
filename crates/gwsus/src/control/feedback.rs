//! A feedback loop as typed values: a plant (rational or sampled), a
//! controller (filters in series), analysis settings and noise sources,
//! built with [`FeedbackLoop::builder`] and analysed by
//! [`FeedbackLoop::analyse`] (margins and stability, thesis sec. 5.5; the
//! closed-loop transfers of figs. 5.22 and 5.27; noise propagation and
//! cumulative RMS, eq. 5.4). The loop file (`crate::model::loopfile`) builds
//! one of these; so can code, with no text.
//!
//! ```
//! use gwsus::control::feedback::{Asd, FeedbackLoop, NoisePath, NoiseSource, Plant};
//! use gwsus::control::{filters, Zpk};
//! // a 1 Hz pendulum (Q 10) with unit DC gain, under a gain of 0.5
//! let poles = filters::resonance_roots(1.0, 10.0).unwrap();
//! let k: f64 = poles.iter().map(|p| -p).product::<gwsus::control::C64>().re;
//! let plant = Zpk::new(vec![], poles.to_vec(), k).unwrap();
//! let r = FeedbackLoop::builder("pendulum")
//!     .plant(Plant::Rational(plant))
//!     .filter(Zpk::gain(0.5))
//!     .noise(NoiseSource::new("ground", Asd::Urban, NoisePath::Plant))
//!     .build()
//!     .unwrap()
//!     .analyse()
//!     .unwrap();
//! // |L| = 0.5 at DC and 0.5 Q = 5 at resonance: two unity-gain crossings
//! assert_eq!(r.analysis.crossings.len(), 2);
//! assert!(r.noises[0].rms_closed > 0.0);
//! ```

use crate::control::margins::{analyse_rational, analyse_sampled, LoopAnalysis};
use crate::control::response::Response;
use crate::control::rms::{
    cumulative_rms, integrate_psd, resonance_breaks_hz, urban_seismic_asd, velocity_asd, Estimate,
    POWER_REL_TOL,
};
use crate::control::zpk::Zpk;
use crate::control::{logspace_hz, ControlError, C64, TWO_PI};

/// Which closed-loop transfer a noise passes through.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum NoisePath {
    /// Through the plant without control (`P`); closed: `P S`.
    Plant,
    /// Sensitivity `S = 1/(1+L)`: disturbances at the output.
    Sensitivity,
    /// Closed loop `T = L/(1+L)`: sensor noise to output (magnitude).
    ClosedLoop,
    /// The controller output for a disturbance at the output, `H / (1 + L)`
    /// (thesis fig. 5.25: closed-loop motion times H, the actuator force
    /// spectrum when the plant input is a force). Open loop: 0.
    Force,
    /// Thesis fig. 5.5/5.11 form `G (1 + H) / (1 + G H)`: a ground input
    /// with the compensation represented as an input displacement.
    ThesisCompensated,
}

/// A plant: rational or sampled.
#[derive(Clone, Debug)]
pub enum Plant {
    /// Rational.
    Rational(Zpk),
    /// Sampled frequency response.
    Sampled(Response),
}

/// Propagated noise: spectra and cumulative RMS (thesis eq. 5.4).
#[derive(Clone, Debug, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct NoiseResult {
    /// Name.
    pub name: String,
    /// Path.
    pub path: NoisePath,
    /// Open-loop output ASD.
    #[serde(skip)]
    pub open_asd: Vec<f64>,
    /// Closed-loop output ASD.
    #[serde(skip)]
    pub closed_asd: Vec<f64>,
    /// Cumulative RMS from the top, open loop.
    #[serde(skip)]
    pub open_rms: Vec<f64>,
    /// Cumulative RMS from the top, closed loop.
    #[serde(skip)]
    pub closed_rms: Vec<f64>,
    /// Total RMS over the band, open loop.
    pub rms_open: f64,
    /// Total RMS over the band, closed loop.
    pub rms_closed: f64,
    /// Total RMS of the velocity (2 pi f x), open loop.
    pub rms_velocity_open: f64,
    /// Total RMS of the velocity, closed loop.
    pub rms_velocity_closed: f64,
    /// How the totals were integrated: `"adaptive"` (rational plant: the
    /// loop's own model, to [`POWER_REL_TOL`], independent of the grid) or
    /// `"grid"` (sampled plant: power-law segments between the samples,
    /// grid-limited, no error estimate).
    pub integration: Integration,
    /// The band integrated over, Hz: the `[analysis] freq` range (or the
    /// default grid's).
    pub band_hz: [f64; 2],
    /// Estimated integration error of `rms_open` (adaptive only).
    pub rms_error_open: Option<f64>,
    /// Estimated integration error of `rms_closed` (adaptive only).
    pub rms_error_closed: Option<f64>,
    /// Estimated integration error of `rms_velocity_open` (adaptive only).
    pub rms_velocity_error_open: Option<f64>,
    /// Estimated integration error of `rms_velocity_closed` (adaptive only).
    pub rms_velocity_error_closed: Option<f64>,
}

/// How a noise's RMS totals were integrated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Integration {
    /// Adaptive Gauss-Kronrod on the rational model, with an error estimate.
    Adaptive,
    /// On the sampled grid only (the plant is known only there).
    Grid,
}

/// A noise ASD as a function of frequency: the urban spectrum, or a table
/// interpolated log-log (held constant outside).
#[derive(Clone, Debug, PartialEq)]
pub enum Asd {
    /// The thesis worst-case urban seismic spectrum (sec. 5.2), m/sqrt(Hz).
    Urban,
    /// A table: frequencies (Hz, increasing) and ASD values (the source's
    /// units per sqrt(Hz)).
    Table(Vec<f64>, Vec<f64>),
}

impl Asd {
    /// The ASD at `x` Hz.
    pub fn at(&self, x: f64) -> f64 {
        match self {
            Asd::Urban => urban_seismic_asd(x),
            Asd::Table(f, a) => crate::control::rms::loglog_interpolate(f, a, x),
        }
    }
    /// Where the spectrum has kinks (knee, table nodes), Hz.
    fn breaks_hz(&self) -> Vec<f64> {
        match self {
            Asd::Urban => vec![1.0],
            Asd::Table(f, _) => f.clone(),
        }
    }
}

/// Magnitudes of the open-loop and closed-loop transfer of a noise path
/// from the plant, controller and open-loop values at one frequency.
fn path_gains(path: NoisePath, gk: C64, hk: C64, lk: C64) -> (f64, f64) {
    match path {
        NoisePath::Plant => (gk.norm(), (gk / (1.0 + lk)).norm()),
        NoisePath::Sensitivity => (1.0, (1.0 / (1.0 + lk)).norm()),
        NoisePath::ClosedLoop => (0.0, (lk / (1.0 + lk)).norm()),
        NoisePath::Force => (0.0, (hk / (1.0 + lk)).norm()),
        NoisePath::ThesisCompensated => (gk.norm(), (gk * (1.0 + hk) / (1.0 + lk)).norm()),
    }
}

/// Everything computed for a loop: margins, the transfers on the grid and
/// the propagated noises.
#[derive(Clone, Debug)]
pub struct LoopResult {
    /// Margins and stability.
    pub analysis: LoopAnalysis,
    /// The grid, Hz.
    pub freq_hz: Vec<f64>,
    /// Plant on the grid.
    pub plant: Vec<C64>,
    /// Controller on the grid.
    pub controller: Vec<C64>,
    /// Open-loop gain on the grid.
    pub open_loop: Vec<C64>,
    /// The controller as one zpk.
    pub controller_zpk: Zpk,
    /// The open loop as one zpk (rational plants).
    pub open_loop_zpk: Option<Zpk>,
    /// Noise propagation.
    pub noises: Vec<NoiseResult>,
    /// The violin notches designed from the plant (a `violin_notches`
    /// filter; empty without one): one entry per mode group.
    pub violin_notches: Vec<crate::control::notches::GroupNotch>,
}

/// The closed-loop transfers of a negative-feedback loop at one frequency
/// (the loop of thesis figs. 5.22 and 5.27, plant G = `P`, filter `H`):
/// open loop `L = P H`, sensitivity `S = 1/(1 + L)` (output disturbance to
/// output), complementary sensitivity `T = L/(1 + L)` (sensor noise or
/// reference to output, sign aside), the closed-loop plant `P S` (a force
/// at the plant input to the output: the controlled plant's response) and
/// the closed-loop controller `H S` (an output disturbance to the actuator
/// command: the lock force of fig. 5.25).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosedLoopPoint {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Plant `P` (the plant's units).
    pub plant: C64,
    /// Controller `H` (the controller's units).
    pub controller: C64,
    /// Open loop `L = P H` (dimensionless).
    pub open_loop: C64,
    /// Sensitivity `S = 1/(1 + L)`.
    pub sensitivity: C64,
    /// Complementary sensitivity `T = L/(1 + L) = 1 - S`.
    pub complementary: C64,
    /// Closed-loop plant `P/(1 + L)` (the plant's units).
    pub closed_plant: C64,
    /// Closed-loop controller `H/(1 + L)` (the controller's units).
    pub closed_controller: C64,
}

impl ClosedLoopPoint {
    /// The transfers from the plant and controller values at `frequency_hz`.
    pub fn new(frequency_hz: f64, plant: C64, controller: C64) -> Self {
        let open_loop = plant * controller;
        let sensitivity = 1.0 / (1.0 + open_loop);
        ClosedLoopPoint {
            frequency_hz,
            plant,
            controller,
            open_loop,
            sensitivity,
            complementary: open_loop * sensitivity,
            closed_plant: plant * sensitivity,
            closed_controller: controller * sensitivity,
        }
    }

    /// The values with their output names (the JSON and CSV key stems of
    /// `gwsus loop`), in output order: `plant`, `controller`, `open_loop`,
    /// `sensitivity`, `complementary_sensitivity`, `closed_loop_plant`,
    /// `closed_loop_controller`.
    pub fn named(&self) -> [(&'static str, C64); 7] {
        [
            ("plant", self.plant),
            ("controller", self.controller),
            ("open_loop", self.open_loop),
            ("sensitivity", self.sensitivity),
            ("complementary_sensitivity", self.complementary),
            ("closed_loop_plant", self.closed_plant),
            ("closed_loop_controller", self.closed_controller),
        ]
    }
}

impl LoopResult {
    /// The closed-loop transfers on the result's grid.
    pub fn closed_loop(&self) -> Vec<ClosedLoopPoint> {
        self.freq_hz
            .iter()
            .zip(self.plant.iter().zip(&self.controller))
            .map(|(&f, (&g, &h))| ClosedLoopPoint::new(f, g, h))
            .collect()
    }
}

/// A noise source of a loop: an ASD, the transfer it passes through and an
/// optional rational shaping in series (e.g. the isolation chain that
/// carries ground motion to the mirror).
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseSource {
    /// Name (a key of the outputs: unique in a loop).
    pub name: String,
    /// The source's amplitude spectral density.
    pub asd: Asd,
    /// The transfer it passes through.
    pub path: NoisePath,
    /// A rational transfer in series with the source (`None`: 1).
    pub shaping: Option<Zpk>,
}

impl NoiseSource {
    /// A source without shaping.
    pub fn new(name: &str, asd: Asd, path: NoisePath) -> Self {
        NoiseSource {
            name: name.into(),
            asd,
            path,
            shaping: None,
        }
    }

    /// The same source with `shaping` in series.
    pub fn shaped(mut self, shaping: Zpk) -> Self {
        self.shaping = Some(shaping);
        self
    }
}

/// A feedback loop ready to analyse (negative feedback, plant `P`,
/// controller `H`, open loop `L = P H`), from [`FeedbackLoop::builder`].
#[derive(Clone, Debug)]
pub struct FeedbackLoop {
    name: String,
    plant: Plant,
    controller: Zpk,
    violin_notches: Vec<crate::control::notches::GroupNotch>,
    grid_hz: Option<Vec<f64>>,
    open_loop_unstable_poles: Option<usize>,
    origin_poles: usize,
    noises: Vec<NoiseSource>,
}

/// Builder of a [`FeedbackLoop`]; [`FeedbackLoopBuilder::build`] checks it.
#[derive(Clone, Debug)]
pub struct FeedbackLoopBuilder {
    name: String,
    plant: Option<Plant>,
    controller: Zpk,
    violin_notches: Vec<crate::control::notches::GroupNotch>,
    grid_hz: Option<Vec<f64>>,
    open_loop_unstable_poles: Option<usize>,
    origin_poles: usize,
    noises: Vec<NoiseSource>,
}

impl FeedbackLoop {
    /// Start a loop called `name` (controller 1, no noise, grid from the
    /// loop's roots).
    pub fn builder(name: &str) -> FeedbackLoopBuilder {
        FeedbackLoopBuilder {
            name: name.into(),
            plant: None,
            controller: Zpk::gain(1.0),
            violin_notches: Vec::new(),
            grid_hz: None,
            open_loop_unstable_poles: None,
            origin_poles: 0,
            noises: Vec::new(),
        }
    }

    /// The loop's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The plant.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// The controller: every filter in series.
    pub fn controller(&self) -> &Zpk {
        &self.controller
    }

    /// The noise sources.
    pub fn noises(&self) -> &[NoiseSource] {
        &self.noises
    }
}

impl FeedbackLoopBuilder {
    /// The plant (required).
    pub fn plant(mut self, plant: Plant) -> Self {
        self.plant = Some(plant);
        self
    }

    /// The whole controller, replacing the filters given before.
    pub fn controller(mut self, controller: Zpk) -> Self {
        self.controller = controller;
        self
    }

    /// A controller filter in series with those given before.
    pub fn filter(mut self, filter: Zpk) -> Self {
        self.controller = self.controller.series(&filter);
        self
    }

    /// The designs of violin notches already in the controller (reported
    /// in [`LoopResult::violin_notches`]; see
    /// [`crate::control::notches::design_violin_notches`]).
    pub fn violin_notches(mut self, designs: Vec<crate::control::notches::GroupNotch>) -> Self {
        self.violin_notches = designs;
        self
    }

    /// The frequency grid for spectra and the band of the RMS totals, Hz
    /// (positive, increasing). Rational plants only: a sampled plant
    /// brings its own grid. Default: from the open loop's roots
    /// ([`crate::control::margins::rational_grid`]), 2000 points.
    pub fn grid_hz(mut self, grid_hz: Vec<f64>) -> Self {
        self.grid_hz = Some(grid_hz);
        self
    }

    /// Open-loop right-half-plane poles of a sampled plant (the Nyquist
    /// criterion needs them; a rational plant's are counted).
    pub fn open_loop_unstable_poles(mut self, n: usize) -> Self {
        self.open_loop_unstable_poles = Some(n);
        self
    }

    /// Open-loop poles at the origin of a sampled plant (integrators).
    pub fn origin_poles(mut self, n: usize) -> Self {
        self.origin_poles = n;
        self
    }

    /// A noise source (names must be unique).
    pub fn noise(mut self, noise: NoiseSource) -> Self {
        self.noises.push(noise);
        self
    }

    /// Check and finish: a plant is given; a grid is positive, finite and
    /// increasing, and only with a rational plant; noise names are unique
    /// and each table has at least 2 rows, increasing positive frequencies and
    /// positive values.
    pub fn build(self) -> Result<FeedbackLoop, ControlError> {
        let data = |what: String| ControlError::Data { what };
        let plant = self
            .plant
            .ok_or_else(|| data(format!("loop {:?}: no plant given", self.name)))?;
        if let Some(g) = &self.grid_hz {
            if matches!(plant, Plant::Sampled(_)) {
                return Err(data(
                    "a sampled plant brings its own frequency grid: give no grid_hz".into(),
                ));
            }
            if g.len() < 2 {
                return Err(data(format!(
                    "the loop grid has {} frequencies: needs at least 2",
                    g.len()
                )));
            }
            if let Some(w) = g
                .windows(2)
                .find(|w| !(w[0] > 0.0 && w[1] > w[0] && w[1].is_finite()))
            {
                return Err(data(format!(
                    "the loop grid must be positive, finite and increasing ({} Hz then {} Hz)",
                    w[0], w[1]
                )));
            }
        }
        for (i, n) in self.noises.iter().enumerate() {
            if self.noises[..i].iter().any(|m| m.name == n.name) {
                return Err(data(format!(
                    "noise {:?} is given twice: each noise source needs its own name",
                    n.name
                )));
            }
            if let Asd::Table(f, a) = &n.asd {
                if f.len() < 2 || f.len() != a.len() {
                    return Err(data(format!(
                        "noise {}: the ASD table has {} frequencies and {} values: needs as many, at least 2",
                        n.name,
                        f.len(),
                        a.len()
                    )));
                }
                if f.iter().any(|x| !(*x > 0.0 && x.is_finite()))
                    || f.windows(2).any(|w| !(w[1] > w[0]))
                    || a.iter().any(|x| !(*x > 0.0 && x.is_finite()))
                {
                    return Err(data(format!(
                        "noise {}: the ASD table needs positive increasing frequencies and positive finite values (interpolated log-log)",
                        n.name
                    )));
                }
            }
        }
        Ok(FeedbackLoop {
            name: self.name,
            plant,
            controller: self.controller,
            violin_notches: self.violin_notches,
            grid_hz: self.grid_hz,
            open_loop_unstable_poles: self.open_loop_unstable_poles,
            origin_poles: self.origin_poles,
            noises: self.noises,
        })
    }
}

impl FeedbackLoop {
    /// Analyse the loop: margins and stability (a rational open loop by its
    /// roots, a sampled one by the Nyquist criterion with the declared
    /// right-half-plane poles), the plant, controller and open loop on the
    /// grid, and every noise source through its path, open and closed
    /// loop, with cumulative RMS on the grid and band totals (rational
    /// plants: adaptive on the loop's own model to [`POWER_REL_TOL`], with
    /// an error estimate; sampled plants: on the grid).
    pub fn analyse(&self) -> Result<LoopResult, ControlError> {
        let h = &self.controller;
        let (freq_hz, analysis, open_loop_zpk, gv) = match &self.plant {
            Plant::Rational(g) => {
                let l = g.series(h);
                let analysis = analyse_rational(&l).map_err(|e| ControlError::Data {
                    what: format!(
                        "the open loop (the plant in series with the controller's filters): {e}; check the filters (every one proper, gains and orders), the plant's gain and its roots"
                    ),
                })?;
                let freq_hz = match &self.grid_hz {
                    Some(g) => g.clone(),
                    None => {
                        let w = crate::control::margins::rational_grid(&l);
                        let lo = w.first().copied().unwrap_or(1e-3 * TWO_PI) / TWO_PI;
                        let hi = w.last().copied().unwrap_or(1e3 * TWO_PI) / TWO_PI;
                        logspace_hz(lo.max(1e-6), hi.min(1e6).max(lo.max(1e-6) * 10.0), 2000)?
                    }
                };
                let gv = g.response_hz(&freq_hz);
                (freq_hz, analysis, Some(l), gv)
            }
            Plant::Sampled(r) => {
                let l = r.times_zpk(h);
                let a = analyse_sampled(&l, self.open_loop_unstable_poles, self.origin_poles)?;
                (r.freq_hz.clone(), a, None, r.value.clone())
            }
        };
        let hv = h.response_hz(&freq_hz);
        let lv: Vec<C64> = gv.iter().zip(&hv).map(|(a, b)| a * b).collect();
        let mut noises = Vec::new();
        let band = [freq_hz[0], freq_hz[freq_hz.len() - 1]];
        for n in &self.noises {
            let source = &n.asd;
            let asd: Vec<f64> = freq_hz.iter().map(|&f| source.at(f)).collect();
            let shaping = n.shaping.as_ref();
            let mut open = Vec::with_capacity(freq_hz.len());
            let mut closed = Vec::with_capacity(freq_hz.len());
            for k in 0..freq_hz.len() {
                let sh = shaping.map_or(1.0, |z| z.eval(C64::new(0.0, TWO_PI * freq_hz[k])).norm());
                let (o, c) = path_gains(n.path, gv[k], hv[k], lv[k]);
                open.push(o * sh * asd[k]);
                closed.push(c * sh * asd[k]);
            }
            let open_rms = cumulative_rms(&freq_hz, &open)?;
            let closed_rms = cumulative_rms(&freq_hz, &closed)?;
            let vo = cumulative_rms(&freq_hz, &velocity_asd(&freq_hz, &open))?;
            let vc = cumulative_rms(&freq_hz, &velocity_asd(&freq_hz, &closed))?;
            let totals = match &self.plant {
                Plant::Rational(g) => {
                    // The loop's own model on any frequency: breakpoints at
                    // every resonance of the plant, controller, shaping and
                    // closed loop, and at the spectrum's kinks.
                    let mut roots: Vec<C64> = Vec::new();
                    for z in [Some(g), Some(h), shaping].into_iter().flatten() {
                        roots.extend(&z.poles);
                        roots.extend(&z.zeros);
                    }
                    roots.extend(&analysis.closed_loop_poles);
                    let mut breaks = resonance_breaks_hz(&roots);
                    breaks.extend(source.breaks_hz());
                    let psd = |f: f64| {
                        let s = C64::new(0.0, TWO_PI * f);
                        let (gk, hk) = (g.eval(s), h.eval(s));
                        let sh = shaping.map_or(1.0, |z| z.eval(s).norm());
                        let (o, c) = path_gains(n.path, gk, hk, gk * hk);
                        let (o2, c2) = (
                            (o * sh * source.at(f)).powi(2),
                            (c * sh * source.at(f)).powi(2),
                        );
                        let w2 = (TWO_PI * f).powi(2);
                        [o2, c2, o2 * w2, c2 * w2]
                    };
                    let r = integrate_psd(&psd, band[0], band[1], &breaks, POWER_REL_TOL).map_err(
                        |e| {
                            // name the undamped poles, the usual cause
                            let on_axis: Vec<String> = [("plant", Some(g)), ("noise shaping", shaping)]
                                .into_iter()
                                .filter_map(|(w, z)| z.map(|z| (w, z)))
                                .flat_map(|(w, z)| {
                                    z.poles
                                        .iter()
                                        .filter(|p| p.re == 0.0 && p.im != 0.0)
                                        .map(move |p| format!("{w} pole at {} rad/s (undamped: give it a negative real part)", p))
                                })
                                .collect();
                            ControlError::Data {
                                what: if on_axis.is_empty() {
                                    format!("noise {}: {e}", n.name)
                                } else {
                                    format!("noise {}: {e}; {}", n.name, on_axis.join(", "))
                                },
                            }
                        },
                    )?;
                    Some(r.map(Estimate::sqrt))
                }
                Plant::Sampled(_) => None,
            };
            let pick = |i: usize, grid: f64| totals.map_or(grid, |t| t[i].value);
            let err = |i: usize| totals.map(|t| t[i].error);
            noises.push(NoiseResult {
                name: n.name.clone(),
                path: n.path,
                rms_open: pick(0, open_rms[0]),
                rms_closed: pick(1, closed_rms[0]),
                rms_velocity_open: pick(2, vo[0]),
                rms_velocity_closed: pick(3, vc[0]),
                integration: if totals.is_some() {
                    Integration::Adaptive
                } else {
                    Integration::Grid
                },
                band_hz: band,
                rms_error_open: err(0),
                rms_error_closed: err(1),
                rms_velocity_error_open: err(2),
                rms_velocity_error_closed: err(3),
                open_asd: open,
                closed_asd: closed,
                open_rms,
                closed_rms,
            });
        }
        Ok(LoopResult {
            analysis,
            freq_hz,
            plant: gv,
            controller: hv,
            open_loop: lv,
            controller_zpk: h.clone(),
            open_loop_zpk,
            noises,
            violin_notches: self.violin_notches.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An integrator loop `L = w_c / s` (plant `w_c / s`, controller 1):
    /// the unity-gain frequency is `w_c / 2 pi` with 90 degrees of phase
    /// margin; white noise `a` at the output through the sensitivity
    /// `|S|^2 = f^2 / (f^2 + f_c^2)` integrates in closed form to
    /// `a^2 [(f2 - f1) - f_c (atan(f2/f_c) - atan(f1/f_c))]` over the band.
    /// Tolerance: the power to [`POWER_REL_TOL`], the RMS to half of it.
    #[test]
    fn integrator_loop_matches_closed_forms() {
        let wc = 20.0;
        let fc = wc / TWO_PI;
        let (f1, f2, a) = (0.01, 100.0, 3e-9);
        let r = FeedbackLoop::builder("integrator")
            .plant(Plant::Rational(
                Zpk::new(vec![], vec![C64::new(0.0, 0.0)], wc).unwrap(),
            ))
            .filter(Zpk::gain(1.0))
            .grid_hz(logspace_hz(f1, f2, 200).unwrap())
            .noise(NoiseSource::new(
                "white",
                Asd::Table(vec![1e-3, 1e3], vec![a, a]),
                NoisePath::Sensitivity,
            ))
            .build()
            .unwrap()
            .analyse()
            .unwrap();
        assert_eq!(r.analysis.crossings.len(), 1);
        let c = &r.analysis.crossings[0];
        assert!((c.ugf_hz / fc - 1.0).abs() < 1e-9, "{}", c.ugf_hz);
        assert!((c.phase_margin_deg - 90.0).abs() < 1e-6);
        let n = &r.noises[0];
        assert_eq!(n.integration, Integration::Adaptive);
        let power = a * a * ((f2 - f1) - fc * ((f2 / fc).atan() - (f1 / fc).atan()));
        let want = power.sqrt();
        assert!(
            (n.rms_closed / want - 1.0).abs() <= 0.5 * POWER_REL_TOL,
            "{} vs {want}",
            n.rms_closed
        );
        // open loop: the sensitivity path is 1, RMS a sqrt(f2 - f1)
        let open = a * (f2 - f1).sqrt();
        assert!((n.rms_open / open - 1.0).abs() <= 0.5 * POWER_REL_TOL);
        // the grid values are the plant, the controller and their product
        for (k, &f) in r.freq_hz.iter().enumerate() {
            let want = C64::new(0.0, -wc / (TWO_PI * f));
            assert!((r.plant[k] - want).norm() <= 1e-12 * want.norm());
            assert!((r.open_loop[k] - want).norm() <= 1e-12 * want.norm());
        }
    }

    /// A noise shaped by a rational filter is the unshaped noise times the
    /// filter's magnitude at every grid point (a 1 Hz low-pass of unit DC
    /// gain: `1 / sqrt(1 + (f/1 Hz)^2)`).
    #[test]
    fn shaping_multiplies_the_spectrum() {
        let w = TWO_PI;
        let lp = Zpk::new(vec![], vec![C64::new(-w, 0.0)], w).unwrap();
        let build = |shaped: bool| {
            let n = NoiseSource::new("ground", Asd::Urban, NoisePath::Plant);
            FeedbackLoop::builder("l")
                .plant(Plant::Rational(
                    Zpk::new(vec![], vec![C64::new(-1.0, 0.0)], 1.0).unwrap(),
                ))
                .noise(if shaped { n.shaped(lp.clone()) } else { n })
                .build()
                .unwrap()
                .analyse()
                .unwrap()
        };
        let (plain, shaped) = (build(false), build(true));
        assert_eq!(plain.freq_hz, shaped.freq_hz);
        for (k, &f) in plain.freq_hz.iter().enumerate() {
            let g = 1.0 / (1.0 + f * f).sqrt();
            let (p, s) = (plain.noises[0].open_asd[k], shaped.noises[0].open_asd[k]);
            assert!((s / (p * g) - 1.0).abs() < 1e-12, "{f} Hz");
        }
    }

    /// The builder refuses what the analysis could not use, with a message
    /// naming it.
    #[test]
    fn builder_rejects_bad_loops() {
        let p = || Plant::Rational(Zpk::new(vec![], vec![C64::new(-1.0, 0.0)], 1.0).unwrap());
        let err = |b: FeedbackLoopBuilder| b.build().unwrap_err().to_string();
        assert!(err(FeedbackLoop::builder("l")).contains("no plant"));
        let sampled =
            Plant::Sampled(Response::new(vec![1.0, 2.0], vec![C64::new(1.0, 0.0); 2]).unwrap());
        assert!(err(FeedbackLoop::builder("l")
            .plant(sampled)
            .grid_hz(vec![1.0, 2.0]))
        .contains("its own frequency grid"));
        assert!(err(FeedbackLoop::builder("l")
            .plant(p())
            .grid_hz(vec![2.0, 1.0]))
        .contains("increasing"));
        let n = || NoiseSource::new("n", Asd::Urban, NoisePath::Plant);
        assert!(
            err(FeedbackLoop::builder("l").plant(p()).noise(n()).noise(n()))
                .contains("given twice")
        );
        let table = |f: Vec<f64>, a: Vec<f64>| {
            FeedbackLoop::builder("l")
                .plant(p())
                .noise(NoiseSource::new("t", Asd::Table(f, a), NoisePath::Plant))
        };
        assert!(err(table(vec![1.0], vec![1.0])).contains("at least 2"));
        assert!(err(table(vec![1.0, 2.0], vec![1.0, 0.0])).contains("positive"));
        assert!(err(table(vec![2.0, 1.0], vec![1.0, 1.0])).contains("increasing"));
    }
}
