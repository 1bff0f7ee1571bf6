//! Simulation files of `gwsus simulate` (docs/control.md, "Time-domain
//! simulation"): the mirror stop of thesis sec. 5.4.1 (fig. 5.19), and the
//! closed-loop impulse and step responses of a loop file.
//!
//! A file with a top-level `[mirror_stop]` table is a mirror-stop file:
//!
//! ```toml
//! name = "AIGO initial mirror stop"
//! [mirror_stop]
//! mass = "4.2 kg"
//! v0 = "2e-7 m/s"
//! tau = "0.27 ms"          # first-order actuator lag
//! law = "bang"             # a constant command, held until v = 0 ...
//! force = "460 uN"         # ... of this size; or law = "velocity", gain = "3889 N s/m"
//! [simulation]             # optional: defaults from the time constants
//! dt = "5 us"
//! t_end = "5 ms"
//! ```
//!
//! Any other file is read as a loop file ([`LoopSpec`], the schema of
//! `gwsus loop`) and simulated with [`LoopResponseOptions`]: the response
//! of one of its closed-loop transfers (negative feedback, `L = P H`)
//! built as a rational state space, so its plant must be rational.

use crate::control::filters::positive;
use crate::control::sim::{
    default_times, pole_verdict, simulate_response, step_count, ForceLaw, MirrorStop, PoleVerdict,
    ResponseKind, StopTrajectory, TimeResponse,
};
use crate::control::{ControlError, StateSpace, C64};
use crate::model::loopfile::{LoopSpec, Plant};
use crate::units::{Dim, Dimension, Force, Mass, Quantity, Time, Velocity};
use serde::Deserialize;

/// Marker for a damping coefficient (the velocity-feedback gain of the
/// mirror stop, thesis sec. 5.4.1), N s/m = kg/s.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct DampingDim;

impl Dimension for DampingDim {
    const DIM: Dim = Dim {
        m: 0,
        kg: 1,
        s: -1,
        k: 0,
        a: 0,
        rad: 0,
    };
}

/// A damping coefficient in N s/m (`"3889 N s/m"` or `"3.9 kN s/m"`).
pub type Damping = Quantity<DampingDim>;

/// Whether `text` is a mirror-stop file (thesis sec. 5.4.1: it has a
/// top-level `[mirror_stop]` table); anything else is taken for a loop
/// file. Text that is not TOML is an error (the TOML reader's, with the
/// line).
pub fn is_mirror_stop(text: &str) -> Result<bool, ControlError> {
    toml::from_str::<toml::Table>(text)
        .map(|t| t.contains_key("mirror_stop"))
        .map_err(|e| ControlError::Data {
            what: e.to_string(),
        })
}

/// The force law's name in a file (thesis sec. 5.4.1 gives none; both are
/// ours).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum LawName {
    /// A constant command of size `force` opposing the velocity, held
    /// until the velocity reaches zero.
    Bang,
    /// Velocity feedback `F_cmd = -gain v`.
    Velocity,
}

/// `[mirror_stop]`: the free mirror, its initial velocity and the actuator
/// (thesis sec. 5.4.1, eq. 5.5 with a first-order lag).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MirrorStopSpec {
    /// Mirror mass (positive).
    pub mass: Mass,
    /// Initial velocity (non-zero; its sign is the direction).
    pub v0: Velocity,
    /// Time constant of the actuator's first-order lag (positive).
    pub tau: Time,
    /// `"bang"` or `"velocity"`.
    pub law: LawName,
    /// Bang law: the commanded force magnitude.
    #[serde(default)]
    pub force: Option<Force>,
    /// Velocity law: the feedback gain.
    #[serde(default)]
    pub gain: Option<Damping>,
}

/// `[simulation]`: time step and end time of the mirror stop (thesis sec.
/// 5.4.1, fig. 5.19), each optional.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Time step.
    #[serde(default)]
    pub dt: Option<Time>,
    /// End time.
    #[serde(default)]
    pub t_end: Option<Time>,
}

/// A mirror-stop file (thesis sec. 5.4.1, fig. 5.19).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationFile {
    /// A name for the simulation.
    #[serde(default)]
    pub name: Option<String>,
    /// Free-text description.
    #[serde(default)]
    pub description: Option<String>,
    /// The stop.
    pub mirror_stop: MirrorStopSpec,
    /// Time step and end.
    #[serde(default)]
    pub simulation: SimulationSpec,
}

/// Time settings given outside the file (`--dt`, `--t-end`) for the
/// simulations of thesis ch. 5: they replace the file's `[simulation]`
/// values. SI seconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TimeOverrides {
    /// Time step, s.
    pub dt_s: Option<f64>,
    /// End time, s.
    pub t_end_s: Option<f64>,
}

/// The result of a mirror-stop file (thesis sec. 5.4.1, fig. 5.19: the
/// trajectories of x, v and F).
#[derive(Clone, Debug)]
pub struct MirrorStopReport {
    /// The file's name (or "mirror stop").
    pub name: String,
    /// The stop simulated.
    pub stop: MirrorStop,
    /// The law's name.
    pub law: LawName,
    /// Time step used, s.
    pub dt_s: f64,
    /// End time used, s.
    pub t_end_s: f64,
    /// Whether `dt` and `t_end` were derived from the time constants
    /// (true) or given.
    pub dt_default: bool,
    /// Whether `t_end` was derived.
    pub t_end_default: bool,
    /// Velocity law: the closed-form final travel `m v0 / gain` (the
    /// feedback's impulse `gain x` equals the momentum), m.
    pub final_travel_m: Option<f64>,
    /// The trajectory and summary (stop time, travel, peak force).
    pub trajectory: StopTrajectory,
    /// Things the user should know (no stop within the time).
    pub warnings: Vec<String>,
}

/// Rename a parameter error of the simulation (`dt`, `t_end`) to its field
/// (`simulation.dt`) or flag.
fn name_times(e: ControlError, dt_name: &str, t_end_name: &str) -> ControlError {
    match e {
        ControlError::Parameter {
            name,
            value,
            expected,
        } => ControlError::Parameter {
            name: match name.as_str() {
                "dt" => dt_name.to_string(),
                "t_end" => t_end_name.to_string(),
                _ => name,
            },
            value,
            expected,
        },
        e => e,
    }
}

impl SimulationFile {
    /// Parse a mirror-stop file (the TOML reader's errors show the line).
    pub fn from_toml(text: &str) -> Result<Self, ControlError> {
        toml::from_str(text).map_err(|e| ControlError::Data {
            what: e.to_string(),
        })
    }

    /// The stop described, checked: every error names its field
    /// (`mirror_stop.mass`).
    pub fn stop(&self) -> Result<MirrorStop, ControlError> {
        let s = &self.mirror_stop;
        let mass_kg = positive("mirror_stop.mass", s.mass.si)?;
        let tau_s = positive("mirror_stop.tau", s.tau.si)?;
        let v0_m_s = s.v0.si;
        if v0_m_s == 0.0 {
            return Err(ControlError::Parameter {
                name: "mirror_stop.v0".into(),
                value: 0.0,
                expected: "a non-zero initial velocity (a mirror at rest has nothing to stop)"
                    .into(),
            });
        }
        let law = match s.law {
            LawName::Bang => {
                if s.gain.is_some() {
                    return Err(ControlError::Data {
                        what:
                            "mirror_stop.gain is for law = \"velocity\"; law = \"bang\" takes force"
                                .into(),
                    });
                }
                let f = s.force.ok_or_else(|| ControlError::Data {
                    what: "mirror_stop.force: law = \"bang\" needs the commanded force (e.g. force = \"460 uN\")".into(),
                })?;
                ForceLaw::Bang {
                    force_n: positive("mirror_stop.force", f.si)?,
                }
            }
            LawName::Velocity => {
                if s.force.is_some() {
                    return Err(ControlError::Data {
                        what:
                            "mirror_stop.force is for law = \"bang\"; law = \"velocity\" takes gain"
                                .into(),
                    });
                }
                let g = s.gain.ok_or_else(|| ControlError::Data {
                    what: "mirror_stop.gain: law = \"velocity\" needs the feedback gain (e.g. gain = \"3889 N s/m\")".into(),
                })?;
                let g = positive("mirror_stop.gain", g.si)?;
                // gain tau / m sets the ratio of the fast to the slow time
                // scale; beyond 1e12 the poles span more than 24 decades
                if g * tau_s / mass_kg > 1e12 {
                    return Err(ControlError::Parameter {
                        name: "mirror_stop.gain".into(),
                        value: g,
                        expected: format!(
                            "a gain with gain tau / mass up to 1e12 (here {:e}): the force would ring at {:e} rad/s against a {tau_s:e} s lag",
                            g * tau_s / mass_kg,
                            (g / (mass_kg * tau_s)).sqrt()
                        ),
                    });
                }
                ForceLaw::VelocityFeedback { gain_n_s_per_m: g }
            }
        };
        Ok(MirrorStop {
            mass_kg,
            v0_m_s,
            tau_s,
            law,
        })
    }

    /// Default `(dt, t_end)` of a stop from its time constants. Bang law:
    /// `dt = tau/50`, `t_end = 2 (m |v0| / F + tau)` (the stop comes before
    /// `m |v0| / F + tau`, where the lagged force's impulse already exceeds
    /// the momentum). Velocity law: `t_end = 10 / min |Re p|` over the
    /// stable poles of `m tau s^2 + m s + gain`, `dt = min(tau, 1/max|p|)
    /// / 50`. Either way `dt` is at least `t_end / 1e5`.
    pub fn default_times(stop: &MirrorStop) -> Result<(f64, f64), ControlError> {
        let (dt, t_end) = match stop.law {
            ForceLaw::Bang { force_n } => (
                stop.tau_s / 50.0,
                2.0 * (stop.mass_kg * stop.v0_m_s.abs() / force_n + stop.tau_s),
            ),
            ForceLaw::VelocityFeedback { .. } => {
                let poles = stop.poles()?;
                let (_, t_end) = default_times(&poles)?;
                let fast = poles.iter().map(|p| p.norm()).fold(0.0, f64::max);
                ((stop.tau_s.min(1.0 / fast)) / 50.0, t_end)
            }
        };
        Ok((dt.max(t_end / 1e5), t_end))
    }

    /// Simulate the stop (thesis sec. 5.4.1, fig. 5.19): `[simulation]`
    /// values, replaced by `over` where given, else the defaults of
    /// [`SimulationFile::default_times`]. Errors name the field
    /// (`simulation.dt`), or the flag when it came from `over`.
    pub fn run(&self, over: TimeOverrides) -> Result<MirrorStopReport, ControlError> {
        let stop = self.stop()?;
        let (dt0, t0) = Self::default_times(&stop)?;
        let pick = |o: Option<f64>, f: Option<Time>, flag: &str, field: &str| match (o, f) {
            (Some(v), _) => (v, flag.to_string(), false),
            (None, Some(q)) => (q.si, field.to_string(), false),
            (None, None) => (f64::NAN, String::new(), true),
        };
        let (dt, dt_name, dt_default) =
            pick(over.dt_s, self.simulation.dt, "--dt", "simulation.dt");
        let (t_end, t_name, t_end_default) = pick(
            over.t_end_s,
            self.simulation.t_end,
            "--t-end",
            "simulation.t_end",
        );
        let t_end = if t_end_default { t0 } else { t_end };
        let dt = if dt_default {
            // the default step keeps a given end time to at most 1e5 steps
            dt0.max(t_end / 1e5)
        } else {
            dt
        };
        let names = |e| {
            name_times(
                e,
                if dt_default {
                    "dt (the default from the [mirror_stop] time constants)"
                } else {
                    &dt_name
                },
                if t_end_default {
                    "t_end (the default from the [mirror_stop] time constants)"
                } else {
                    &t_name
                },
            )
        };
        step_count(dt, t_end).map_err(names)?;
        let trajectory = stop.simulate(dt, t_end).map_err(names)?;
        let mut warnings = Vec::new();
        if trajectory.stop_time_s.is_none() {
            warnings.push(format!(
                "the velocity does not reach zero within t_end = {t_end:e} s; travel is the position at t_end{}",
                match stop.law {
                    ForceLaw::Bang { .. } => " (give a longer t_end)",
                    ForceLaw::VelocityFeedback { .. } =>
                        " (an overdamped or critically damped velocity feedback approaches rest without stopping)",
                }
            ));
        }
        let final_travel_m = match stop.law {
            ForceLaw::VelocityFeedback { gain_n_s_per_m } => {
                Some(stop.mass_kg * stop.v0_m_s / gain_n_s_per_m)
            }
            ForceLaw::Bang { .. } => None,
        };
        Ok(MirrorStopReport {
            name: self.name.clone().unwrap_or_else(|| "mirror stop".into()),
            stop,
            law: self.mirror_stop.law,
            dt_s: dt,
            t_end_s: t_end,
            dt_default,
            t_end_default,
            final_travel_m,
            trajectory,
            warnings,
        })
    }
}

/// Which closed-loop transfer of a loop is simulated (the loop of thesis
/// figs. 5.22 and 5.27; the names of
/// [`crate::model::loopfile::ClosedLoopPoint::named`], as in `gwsus loop`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Transfer {
    /// `T = L/(1 + L)`: a reference (or sensor signal) to the output.
    #[default]
    ComplementarySensitivity,
    /// `S = 1/(1 + L)`: an output disturbance to the output.
    Sensitivity,
    /// `P/(1 + L)`: a force at the plant input to the output.
    ClosedLoopPlant,
    /// `H/(1 + L)`: an output disturbance to the actuator command.
    ClosedLoopController,
}

impl Transfer {
    /// Every transfer with its name.
    pub const ALL: [(&'static str, Transfer); 4] = [
        (
            "complementary_sensitivity",
            Transfer::ComplementarySensitivity,
        ),
        ("sensitivity", Transfer::Sensitivity),
        ("closed_loop_plant", Transfer::ClosedLoopPlant),
        ("closed_loop_controller", Transfer::ClosedLoopController),
    ];

    /// The transfer of a name (`"sensitivity"`), or an error listing them.
    pub fn parse(name: &str) -> Result<Transfer, ControlError> {
        Self::ALL
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| *t)
            .ok_or_else(|| ControlError::Data {
                what: format!(
                    "unknown transfer {name:?}: expected one of {}",
                    Self::ALL.map(|(n, _)| n).join(", ")
                ),
            })
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(_, t)| *t == self)
            .map(|(n, _)| *n)
            .expect("every transfer is listed")
    }
}

/// How a loop file is simulated (its closed-loop response in time, thesis
/// ch. 5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopResponseOptions {
    /// Impulse or step.
    pub kind: ResponseKind,
    /// Which closed-loop transfer.
    pub transfer: Transfer,
    /// Time step and end (defaults from the closed-loop poles,
    /// [`default_times`]).
    pub times: TimeOverrides,
}

/// The closed-loop response of a loop file (thesis ch. 5).
#[derive(Clone, Debug)]
pub struct LoopResponseReport {
    /// The loop's name.
    pub name: String,
    /// The transfer simulated.
    pub transfer: Transfer,
    /// End time used, s.
    pub t_end_s: f64,
    /// Whether `dt` was derived from the poles.
    pub dt_default: bool,
    /// Whether `t_end` was derived from the poles.
    pub t_end_default: bool,
    /// The simulated response and its summary (the poles are the
    /// closed-loop poles, rad/s).
    pub response: TimeResponse,
    /// Things the user should know (an unstable or marginal closed loop, an
    /// impulse's Dirac term, a step that has not settled).
    pub warnings: Vec<String>,
}

/// The state space of one closed-loop transfer of the rational loop
/// `plant` x `controller` (negative feedback, `L = P H`, as `gwsus loop`):
/// `T` and `S` from the open loop's realisation (`L` must be proper, the
/// controller alone need not be), `P/(1+L)` and `H/(1+L)` from the two
/// realisations (each must be proper; for `P/(1+L)` under an improper
/// controller such as a PD, from the closed-loop poles and its zeros).
pub fn closed_loop_state_space(
    plant: &crate::control::Zpk,
    controller: &crate::control::Zpk,
    transfer: Transfer,
) -> Result<StateSpace, ControlError> {
    let one = StateSpace::gain(1.0);
    let ss = |z: &crate::control::Zpk, what: &str| {
        StateSpace::from_zpk(z).map_err(|e| ControlError::Data {
            what: format!("{what}: {e}"),
        })
    };
    match transfer {
        Transfer::ComplementarySensitivity | Transfer::Sensitivity => {
            let l = ss(
                &plant.series(controller),
                "the open loop (the [plant] in series with the [[filter]] chain)",
            )?;
            match transfer {
                Transfer::ComplementarySensitivity => l.feedback(&one),
                _ => one.feedback(&l),
            }
        }
        Transfer::ClosedLoopPlant if controller.zeros.len() > controller.poles.len() => {
            // An improper controller (a PD) around a plant that makes L
            // proper: P/(1+L) has the closed-loop poles (of the realisation
            // of L in unity feedback) and the zeros of P and poles of H.
            let l = ss(
                &plant.series(controller),
                "the open loop (the [plant] in series with the [[filter]] chain)",
            )?;
            let poles = l.feedback(&one)?.poles()?;
            let mut zeros = plant.zeros.clone();
            zeros.extend_from_slice(&controller.poles);
            let mut z = crate::control::Zpk::new(zeros, poles, 1.0)?;
            z.refit_gain(|s| {
                let g = plant.eval(s);
                g / (1.0 + g * controller.eval(s))
            });
            ss(&z, "the closed-loop plant P/(1+L)")
        }
        Transfer::ClosedLoopPlant => {
            ss(plant, "[plant]")?.feedback(&ss(controller, "the [[filter]] chain")?)
        }
        Transfer::ClosedLoopController => {
            ss(controller, "the [[filter]] chain")?.feedback(&ss(plant, "[plant]")?)
        }
    }
}

impl LoopSpec {
    /// The closed-loop impulse or step response of the loop (thesis ch. 5,
    /// the loops of secs. 5.3-5.4 in time): the transfer of `opts` as a
    /// rational state space ([`closed_loop_state_space`]), simulated exactly
    /// ([`simulate_response`]). The plant must be rational (zpk, foton,
    /// modes, poles_rad_s, or a suspension with form = "lumped"); a sampled
    /// plant is an error naming the field. An unstable closed loop is
    /// simulated and reported in the warnings.
    pub fn simulate(
        &self,
        read: &dyn Fn(&str) -> Result<String, ControlError>,
        opts: &LoopResponseOptions,
    ) -> Result<LoopResponseReport, ControlError> {
        let sampled = |field: &str, what: &str| {
            ControlError::Data {
            what: format!(
                "plant.{field}: {what}; a time-domain simulation needs a rational plant (zpk, foton, modes or poles_rad_s, or a suspension with form = \"lumped\" and q)"
            ),
        }
        };
        let p = &self.plant;
        if p.csv.is_some() {
            return Err(sampled("csv", "a CSV plant is known only at its samples"));
        }
        if p.chain.is_some() {
            return Err(sampled(
                "chain",
                "an isolation chain plant is sampled (transfer matrices)",
            ));
        }
        let plant = match self.plant(read)? {
            Plant::Rational(z) => z,
            Plant::Sampled(_) => {
                return Err(sampled(
                    "suspension.form",
                    "the exact suspension plant is sampled (form = \"exact\")",
                ))
            }
        };
        let (h, _) = self.controller_with(read)?;
        let sys = closed_loop_state_space(&plant, &h, opts.transfer)?;
        let poles: Vec<C64> = if sys.order() == 0 {
            vec![]
        } else {
            sys.poles()?
        };
        let verdict = pole_verdict(&poles);
        let (dt_default, t_end_default) = (opts.times.dt_s.is_none(), opts.times.t_end_s.is_none());
        let (dt, t_end) = match (opts.times.dt_s, opts.times.t_end_s) {
            (Some(dt), Some(t)) => (dt, t),
            (dt, t) => {
                let (d0, t0) = default_times(&poles).map_err(|e| ControlError::Data {
                    what: format!("{e} (--t-end)"),
                })?;
                let t = t.unwrap_or(t0);
                (dt.unwrap_or_else(|| d0.max(t / 1e5)), t)
            }
        };
        let names = |e| name_times(e, "--dt", "--t-end");
        let r = simulate_response(&sys, opts.kind, dt, t_end).map_err(names)?;
        let mut warnings = Vec::new();
        match verdict {
            PoleVerdict::Unstable => warnings.push(format!(
                "the closed loop is unstable ({} poles in the right half-plane): the response grows and has no final value",
                poles.iter().filter(|p| p.re > 1e-10 * p.norm()).count()
            )),
            PoleVerdict::Marginal => warnings.push(
                "the closed loop has poles on the imaginary axis (marginal): no final value".into(),
            ),
            PoleVerdict::Stable => {}
        }
        if r.impulse_feedthrough != 0.0 {
            warnings.push(format!(
                "the impulse response has a Dirac term {:e} delta(t) at t = 0 (the transfer's feedthrough), not in the series",
                r.impulse_feedthrough
            ));
        }
        if opts.kind == ResponseKind::Step
            && verdict == PoleVerdict::Stable
            && r.settling_time_s.is_none()
        {
            warnings.push(format!(
                "the step has not settled to 2 % within t_end = {t_end:e} s (give a longer --t-end)"
            ));
        }
        Ok(LoopResponseReport {
            name: self.name.clone(),
            transfer: opts.transfer,
            t_end_s: t_end,
            dt_default,
            t_end_default,
            response: r,
            warnings,
        })
    }
}
