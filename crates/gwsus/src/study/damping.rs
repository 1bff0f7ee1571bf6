//! Local damping of the suspended test mass with the four-quadrant
//! capacitive sensors and electrostatic actuators (thesis sec. 6.4,
//! figs. 6.16-6.24).
//!
//! Frame: x along the laser beam (longitudinal, L), y horizontal
//! transverse, z vertical up; pitch (P) is rotation about y, yaw (Y)
//! rotation about z. The quadrants sit on the actuator plate facing the
//! test-mass face, at `(y_i, z_i)` about the test-mass axis; the plate is
//! fixed to the cage: the ground of the suspension model by default (the
//! AIGO control-mass cage taken as rigid and infinitely heavy), or a body of
//! the model named by `cage` (the control mass, free as in the thesis's
//! in-air test, figs. 6.16-6.17), on which the actuator forces then react
//! (sec. 6.3.2).
//!
//! The loop, per DOF j in (L, P, Y):
//!
//! - gap change of quadrant i: `u_i = (q_L + z_i q_P - y_i q_Y)` of the body
//!   minus the cage motion at the quadrant (`x + z ry - y rz`, lever arms
//!   from the cage body's centre of mass, or from the origin for ground);
//! - sensor output `v_i = S g_i u_i + n_i` (S the nominal sensitivity in
//!   V/m, given or computed from the LRC circuit of sec. 6.3.1 at the
//!   operating gap, [`LrcSpec`]; g_i the relative gain of quadrant i, n_i
//!   the output voltage noise);
//! - estimate `e = E v / S`, `E = (G^T G)^-1 G^T` the sensing matrix (the
//!   pseudo-inverse of the 4 x 3 quadrant geometry `G = [1, z_i, -y_i]`);
//! - PID `c_j = -H_j(s) e_j`, `H = k_p + k_i / s + k_d s / (1 + s / w_d)`
//!   times an optional Butterworth low-pass;
//! - quadrant force commands `f_cmd = D c`, `D` the drive matrix of
//!   [`Quadrants::drive_matrix`] (`G^T D = I`);
//! - actuator lag (the HV amplifier bandwidth): `df_i/dt = w_a (a_i f_cmd,i
//!   - f_i)`, a_i the relative actuator gain;
//! - generalised force on the body `F = G^T f` (force along x and the pitch
//!   and yaw torques, [`Quadrants::actuation_matrix`]), and with a cage body
//!   the opposite force at each quadrant point on it, `-Gc^T f`
//!   ([`DampingSystem::cage_geometry`]).
//!
//! The plant is the lumped model of an assembly ([`LumpedModel`]: K, M and
//! the ground coupling), with viscous modal damping of an assumed quality
//! factor (the thesis measured in air and quotes no Q). Everything is one
//! real state space, so the closed-loop modes are its eigenvalues (followed
//! from the open loop by raising the loop gain in small steps, so each
//! mode keeps its name), spectra are exact complex solves, and time
//! responses use the exact zero-order-hold discretisation of
//! [`crate::control::sim`].

// Comparisons written `!(x > 0.0)` are deliberate: they also reject NaN.
// The loops index several parallel arrays; indices read better there.
#![allow(
    clippy::neg_cmp_op_on_partial_ord,
    clippy::nonminimal_bool,
    clippy::needless_range_loop,
    clippy::too_many_arguments
)]
use crate::assembly::{Assembly, LumpedModel};
use crate::control::filters::butterworth_lowpass;
use crate::control::linalg::Matrix;
use crate::control::margins::{analyse_sampled, nyquist};
use crate::control::rms::{cumulative_rms, urban_seismic_asd};
use crate::control::sim::discretise;
use crate::control::{Response, StateSpace as SisoStateSpace, Zpk, C64};
use crate::electrostatic::actuator::{CapacitanceModel, Quadrants};
use crate::electrostatic::sensor::LrcSensor;
use crate::electrostatic::{invalid, positive, ElectrostaticError, Result};
use crate::linalg::{CMat, Lu};
use crate::units::{
    CapPerLength, Capacitance, Dim, Dimension, Frequency, Inductance, Length, Quantity, Resistance,
    Time, Voltage,
};
use num_complex::Complex64;
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::PI;

const TWO_PI: f64 = 2.0 * PI;

/// Marker for a sensor sensitivity in V/m.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct VoltPerMetreDim;
impl Dimension for VoltPerMetreDim {
    const DIM: Dim = Dim {
        m: 1,
        kg: 1,
        s: -3,
        k: 0,
        a: -1,
        rad: 0,
    };
}
/// A sensitivity in V/m.
pub type VoltPerMetre = Quantity<VoltPerMetreDim>;

/// The three controlled degrees of freedom.
pub const DOFS: [&str; 3] = ["L", "P", "Y"];
/// Their body-coordinate index (L, T, V, R, P, Y).
const DOF_INDEX: [usize; 3] = [0, 4, 5];

/// A PID filter with a derivative roll-off and an optional low-pass.
///
/// Units: for L, `kp` N/m, `kd` N s/m, `ki` N/(m s); for P and Y, N m/rad,
/// N m s/rad, N m/(rad s).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Pid {
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain (0: none; the thesis used none, sec. 6.4.3).
    pub ki: f64,
    /// Derivative gain.
    pub kd: f64,
    /// Corner of the derivative roll-off `1 / (1 + s / w_d)`.
    pub derivative_pole: Frequency,
    /// Corner of an optional Butterworth low-pass.
    pub lowpass: Option<Frequency>,
    /// Order of the low-pass (default 2).
    pub lowpass_order: usize,
}

/// The largest PID gain a damping file may give, SI.
pub const MAX_PID_GAIN: f64 = 1e7;

impl Pid {
    /// The filter as zeros, poles and gain (rad/s). `field` names the loop
    /// in errors (`loop.L`).
    pub fn zpk(&self, field: &str) -> Result<Zpk> {
        for (name, v) in [("kp", self.kp), ("ki", self.ki), ("kd", self.kd)] {
            if !v.is_finite() || v < 0.0 {
                return Err(invalid(
                    &format!("{field}.{name}"),
                    v,
                    "must be finite and >= 0 (the loop sign is fixed: negative feedback)",
                ));
            }
            // SI (N/m, N/(m s), N s/m; N m/rad for P and Y): the thesis's
            // loops are 1e-2 to 1e2; 1e7 N/m holds a tonne at 16 Hz.
            if v > MAX_PID_GAIN {
                return Err(invalid(
                    &format!("{field}.{name}"),
                    v,
                    &format!("must be at most {MAX_PID_GAIN:e} (SI)"),
                ));
            }
        }
        if self.kp == 0.0 && self.ki == 0.0 && self.kd == 0.0 {
            return Err(invalid(
                field,
                "kp = ki = kd = 0",
                "give at least one non-zero gain, or remove the loop",
            ));
        }
        let wd = TWO_PI * positive(&format!("{field}.derivative_pole"), self.derivative_pole.si)?;
        let ctl = |e: crate::control::ControlError| invalid(field, "filter", &e.to_string());
        // H = [kp s (1 + s/wd) + ki (1 + s/wd) + kd s^2] / [s (1 + s/wd)]
        //   = wd N(s) / (s (s + wd)),  N = a s^2 + b s + c.
        let (a, b, c) = (self.kp / wd + self.kd, self.kp + self.ki / wd, self.ki);
        let mut poles = vec![C64::new(-wd, 0.0)];
        if self.ki != 0.0 {
            poles.push(C64::new(0.0, 0.0));
        }
        let (zeros, lead) = if self.ki != 0.0 {
            (quadratic_roots(a, b, c), a)
        } else {
            // N / s = a s + b
            if a != 0.0 {
                (vec![C64::new(-b / a, 0.0)], a)
            } else {
                (vec![], b)
            }
        };
        let mut h = Zpk::new(zeros, poles, wd * lead).map_err(ctl)?;
        if let Some(f) = self.lowpass {
            let lp = butterworth_lowpass(self.lowpass_order, f.si)
                .map_err(|e| invalid(&format!("{field}.lowpass"), f.si, &e.to_string()))?;
            h = h.series(&lp);
        }
        Ok(h)
    }
}

/// Roots of `a s^2 + b s + c` (a != 0).
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<C64> {
    let disc = b * b - 4.0 * a * c;
    if disc >= 0.0 {
        // Stable form: q = -(b + sign(b) sqrt(disc)) / 2.
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        let r1 = q / a;
        let r2 = if q != 0.0 { c / q } else { 0.0 };
        vec![C64::new(r1, 0.0), C64::new(r2, 0.0)]
    } else {
        let re = -b / (2.0 * a);
        let im = (-disc).sqrt() / (2.0 * a);
        vec![C64::new(re, im), C64::new(re, -im)]
    }
}

/// The mechanical plant around the loops.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PlantSpec {
    /// Quality factor of every mode without control (viscous modal
    /// damping). An assumption: the thesis tested in air and gives no Q.
    pub q: f64,
}

/// Quadrant layout and per-quadrant gain errors.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct QuadrantSpec {
    /// Radius of the quadrant force and sensing centres, on the diagonals
    /// ([`Quadrants::diagonal`]).
    pub radius: Length,
    /// Relative sensitivity of each quadrant sensor (1 = nominal); order
    /// (+y +z), (-y +z), (-y -z), (+y -z).
    pub sensor_gain: [f64; 4],
    /// Relative force per command of each quadrant actuator.
    pub actuator_gain: [f64; 4],
}

/// The capacitive sensor (sec. 6.3.1, 6.3.3): give exactly one of
/// `sensitivity` (a calibration) and `lrc` (the circuit, from which the
/// sensitivity is computed).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SensorSpec {
    /// Nominal sensitivity, V/m (the thesis calibrates 8000-20000 V/m).
    pub sensitivity: Option<VoltPerMetre>,
    /// The LRC circuit of sec. 6.3.1 ([`LrcSpec`]).
    pub lrc: Option<LrcSpec>,
    /// Output voltage noise of each quadrant, V/sqrt(Hz), white.
    pub voltage_noise: f64,
}

impl SensorSpec {
    /// The nominal sensitivity |dV/dx|, V/m: the given calibration, or
    /// the LRC circuit's at its operating gap ([`LrcSpec::sensitivity`]).
    /// Exactly one of the two must be given.
    pub fn nominal_sensitivity(&self) -> Result<f64> {
        match (&self.sensitivity, &self.lrc) {
            (Some(s), None) => positive("sensor.sensitivity", s.si),
            (None, Some(l)) => l.sensitivity(),
            (Some(_), Some(_)) => Err(invalid(
                "sensor.sensitivity",
                "given with [sensor.lrc]",
                "give either a calibration (sensitivity) or the circuit ([sensor.lrc]), not both",
            )),
            (None, None) => Err(invalid(
                "sensor.sensitivity",
                "missing",
                "give a calibration (sensitivity = \"8000 V/m\") or the circuit ([sensor.lrc])",
            )),
        }
    }
}

/// The LRC capacitive sensor circuit of thesis sec. 6.3.1 (fig. 6.7) at its
/// operating gap: the quadrant capacitance is the quoted gradient model
/// `C(x) = capacitance + dcdx (x - gap)` (sec. 6.3.4 quotes dC/dx), and
/// the pump sits at the resonance of `C(gap)` (sec. 6.3.3: "each quadrant
/// pump signal was adjusted in frequency such that resonance and hence
/// maximum sensitivity would occur" at the nominal gap) unless
/// `pump_frequency` is given. The circuit is [`LrcSensor`].
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LrcSpec {
    /// Inductance (3, 2, 1 or 0.5 mH in the thesis, sec. 6.4.1).
    pub inductance: Inductance,
    /// Series loss resistance of the coil (not in the thesis).
    pub series_resistance: Resistance,
    /// Parallel load at the electrode node (the 5.4 Mohm coupling
    /// resistor; absent: none).
    pub load_resistance: Option<Resistance>,
    /// Stray capacitance in parallel (absent: 0).
    pub stray_capacitance: Option<Capacitance>,
    /// Pump amplitude, peak (5 Vpp: 2.5 V).
    pub pump_amplitude: Voltage,
    /// Mixer scale, 1/V (default 0.1: the MPY634, XY/10 V).
    pub mixer_scale: f64,
    /// Gain after the mixer (default 1).
    pub gain: f64,
    /// Operating gap between electrode and test mass.
    pub gap: Length,
    /// Quadrant capacitance at the operating gap (20-30 pF, fig. 6.6).
    pub capacitance: Capacitance,
    /// dC/dx at the operating gap (-6e-10 F/m at 3 mm, sec. 6.3.4).
    pub dcdx: CapPerLength,
    /// Pump frequency (absent: the resonance at the operating gap).
    pub pump_frequency: Option<Frequency>,
}

impl LrcSpec {
    /// The circuit.
    pub fn circuit(&self) -> LrcSensor {
        LrcSensor {
            inductance: self.inductance.si,
            series_resistance: self.series_resistance.si,
            load_resistance: self.load_resistance.map_or(f64::INFINITY, |r| r.si),
            stray_capacitance: self.stray_capacitance.map_or(0.0, |c| c.si),
            pump_amplitude: self.pump_amplitude.si,
            mixer_scale: self.mixer_scale,
            gain: self.gain,
        }
    }

    /// The capacitance about the operating gap.
    pub fn capacitance_model(&self) -> CapacitanceModel {
        CapacitanceModel::Gradient {
            x0: self.gap.si,
            c0: self.capacitance.si,
            dcdx: self.dcdx.si,
        }
    }

    /// The pump frequency, Hz: given, or the resonance of `C(gap)`.
    pub fn pump_hz(&self) -> f64 {
        self.pump_frequency
            .map_or_else(|| self.circuit().resonance(self.capacitance.si), |f| f.si)
    }

    /// |dV_out/dx| at the operating gap and pump frequency, V/m
    /// ([`LrcSensor::sensitivity`]; the sign is the readout's convention
    /// and cancels in the loop, which divides by the same nominal value).
    pub fn sensitivity(&self) -> Result<f64> {
        let lrc = |e: ElectrostaticError| match e {
            ElectrostaticError::Invalid {
                field,
                value,
                reason,
            } => ElectrostaticError::Invalid {
                field: field.replacen("sensor.", "sensor.lrc.", 1),
                value,
                reason,
            },
            other => other,
        };
        let circuit = self.circuit();
        circuit.validate().map_err(lrc)?;
        positive("sensor.lrc.gap", self.gap.si)?;
        positive("sensor.lrc.capacitance", self.capacitance.si)?;
        if !(self.dcdx.si.is_finite() && self.dcdx.si != 0.0) {
            return Err(invalid(
                "sensor.lrc.dcdx",
                self.dcdx.si,
                "must be finite and non-zero (F/m)",
            ));
        }
        if let Some(f) = self.pump_frequency {
            positive("sensor.lrc.pump_frequency", f.si)?;
        }
        let s = circuit
            .sensitivity(&self.capacitance_model(), self.gap.si, self.pump_hz())
            .abs();
        if !(s.is_finite() && s > 0.0) {
            return Err(invalid(
                "sensor.lrc",
                s,
                "the circuit gives no finite, non-zero sensitivity at the operating gap",
            ));
        }
        Ok(s)
    }
}

/// The electrostatic actuator chain.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ActuatorSpec {
    /// Bandwidth of the high-voltage drive (first-order lag): 50 Hz for
    /// the EMCO G25 converters of sec. 6.4.1, 3 kHz for the PA85 amplifier.
    pub bandwidth: Frequency,
}

/// The disturbance driving the spectra.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct NoiseSpec {
    /// Ground translation in x, y and z (the cage's, with the plate on the
    /// ground) as a multiple of the urban seismic spectrum of thesis
    /// sec. 5.2 ([`urban_seismic_asd`]).
    pub seismic_scale: f64,
    /// Ground rotation in rad/sqrt(Hz) taken as translation / lever.
    pub rotation_lever: Length,
    /// With a cage body only: a white force on it along each of x, y and z
    /// (independent), N/sqrt(Hz) — the air currents of the thesis's in-air
    /// test (sec. 6.4.1). Absent: none.
    pub cage_force: Option<f64>,
    /// With a cage body only: a white torque on it about each of x, y and
    /// z (independent), N m/sqrt(Hz). Absent: none.
    pub cage_torque: Option<f64>,
}

/// Frequency grid of the spectra.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct GridSpec {
    /// Lowest frequency.
    pub fmin: Frequency,
    /// Highest frequency.
    pub fmax: Frequency,
    /// Number of log-spaced points (the open-loop mode peaks are added),
    /// 2 to 100000.
    pub points: usize,
}

/// Initial-offset decays.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TimeSpec {
    /// Time step (exact zero-order-hold discretisation).
    pub step: Time,
    /// Duration.
    pub duration: Time,
    /// Initial x offset of the body (L decay).
    pub offset_l: Length,
    /// Initial pitch, rad (P decay).
    pub offset_p: f64,
    /// Initial yaw, rad (Y decay).
    pub offset_y: f64,
    /// Set-point step of x for the position-control run (fig. 6.18; 0 or
    /// absent: none).
    pub setpoint_l: Option<Length>,
    /// Set-point step of pitch, rad (fig. 6.24).
    pub setpoint_p: Option<f64>,
    /// Set-point step of yaw, rad (fig. 6.21).
    pub setpoint_y: Option<f64>,
}

/// The PID loops; an absent loop stays open.
#[derive(Clone, Debug, PartialEq, Serialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Loops {
    /// x (longitudinal).
    #[serde(rename = "L")]
    pub l: Option<Pid>,
    /// Pitch.
    #[serde(rename = "P")]
    pub p: Option<Pid>,
    /// Yaw.
    #[serde(rename = "Y")]
    pub y: Option<Pid>,
}

/// A local-damping description (`examples/electrostatic/aigo_damping.toml`),
/// typed: the damping file's schema, defaults and units are
/// `model::damping::DampingFile`, which builds this; the values are
/// checked when the [`DampingSystem`] is built.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct DampingSpec {
    /// Name.
    pub name: String,
    /// Assembly model file, relative to this file (read by the caller).
    pub model: String,
    /// The damped body.
    pub body: String,
    /// The body the quadrant plate (sensors and actuators) is fixed to
    /// (absent or `"ground"`: the ground of the model). With a body, the
    /// sensed gap is the damped body minus this body at each quadrant and
    /// the actuator forces react on it (thesis sec. 6.3.2: the plate sits
    /// in the control-mass cage).
    pub cage: Option<String>,
    /// Plant damping.
    pub plant: PlantSpec,
    /// Quadrants.
    pub quadrants: QuadrantSpec,
    /// Sensor.
    pub sensor: SensorSpec,
    /// Actuator.
    pub actuator: ActuatorSpec,
    /// PID loops.
    #[serde(rename = "loop")]
    pub loops: Loops,
    /// Disturbances.
    pub noise: NoiseSpec,
    /// Spectrum grid.
    pub spectrum: GridSpec,
    /// Time responses.
    pub time: TimeSpec,
}

impl DampingSpec {
    fn validate(&self) -> Result<()> {
        let q = self.plant.q;
        if !(q.is_finite() && (1e-3..=1e12).contains(&q)) {
            return Err(invalid(
                "plant.q",
                q,
                "a mode quality factor must be 1e-3 (overdamped) to 1e12",
            ));
        }
        positive("quadrants.radius", self.quadrants.radius.si)?;
        for (name, gains) in [
            ("sensor_gain", &self.quadrants.sensor_gain),
            ("actuator_gain", &self.quadrants.actuator_gain),
        ] {
            for (i, &g) in gains.iter().enumerate() {
                if !(g.is_finite() && g > 0.0 && g <= 1e3) {
                    return Err(invalid(
                        &format!("quadrants.{name}[{i}]"),
                        g,
                        "a relative calibration (1 = nominal) must be > 0 and at most 1e3",
                    ));
                }
            }
        }
        self.sensor.nominal_sensitivity()?;
        // A white voltage noise from 0 to 1 V/sqrt(Hz): real readouts are
        // nV to uV/sqrt(Hz) (the thesis's is 1e-6).
        if !(self.sensor.voltage_noise.is_finite()
            && (0.0..=1.0).contains(&self.sensor.voltage_noise))
        {
            return Err(invalid(
                "sensor.voltage_noise",
                self.sensor.voltage_noise,
                "must be 0 to 1 V/sqrt(Hz)",
            ));
        }
        positive("actuator.bandwidth", self.actuator.bandwidth.si)?;
        if !(self.noise.seismic_scale.is_finite()
            && (0.0..=1e6).contains(&self.noise.seismic_scale))
        {
            return Err(invalid(
                "noise.seismic_scale",
                self.noise.seismic_scale,
                "must be 0 to 1e6 (a multiple of the urban seismic spectrum)",
            ));
        }
        positive("noise.rotation_lever", self.noise.rotation_lever.si)?;
        for (name, v) in [
            ("noise.cage_force", self.noise.cage_force),
            ("noise.cage_torque", self.noise.cage_torque),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && (0.0..=1e3).contains(&v)) {
                    return Err(invalid(name, v, "must be 0 to 1e3 (SI per sqrt(Hz))"));
                }
                if self.cage.as_deref().is_none_or(|c| c == "ground") {
                    return Err(invalid(
                        name,
                        v,
                        "a force on the cage needs a cage body (cage = \"NAME\")",
                    ));
                }
            }
        }
        let f0 = positive("spectrum.fmin", self.spectrum.fmin.si)?;
        let f1 = positive("spectrum.fmax", self.spectrum.fmax.si)?;
        if f1 <= f0 {
            return Err(invalid("spectrum.fmax", f1, "must exceed spectrum.fmin"));
        }
        if !(2..=100_000).contains(&self.spectrum.points) {
            return Err(invalid(
                "spectrum.points",
                self.spectrum.points,
                "must be 2..=100000",
            ));
        }
        let dt = positive("time.step", self.time.step.si)?;
        let t = positive("time.duration", self.time.duration.si)?;
        if t / dt > 2e6 || t < dt {
            return Err(invalid("time.duration", t, "must be 1 to 2e6 time steps"));
        }
        if !self.time.offset_l.si.is_finite() {
            return Err(invalid(
                "time.offset_l",
                self.time.offset_l.si,
                "must be finite",
            ));
        }
        if let Some(v) = self.time.setpoint_l {
            if !v.si.is_finite() {
                return Err(invalid("time.setpoint_l", v.si, "must be finite"));
            }
        }
        // The plant is linear in the angles: initial offsets and set-point
        // steps up to 0.1 rad (the thesis's are about 1e-4 rad).
        for (n, v) in [
            ("time.offset_p", self.time.offset_p),
            ("time.offset_y", self.time.offset_y),
            ("time.setpoint_p", self.time.setpoint_p.unwrap_or(0.0)),
            ("time.setpoint_y", self.time.setpoint_y.unwrap_or(0.0)),
        ] {
            if !(v.is_finite() && v.abs() <= 0.1) {
                return Err(invalid(
                    n,
                    v,
                    "must be -0.1 to 0.1 rad (the model is linear in small angles)",
                ));
            }
        }
        if self.loops.l.is_none() && self.loops.p.is_none() && self.loops.y.is_none() {
            return Err(invalid(
                "loop",
                "none",
                "give at least one of [loop.L], [loop.P], [loop.Y]",
            ));
        }
        Ok(())
    }
}

/// A real MIMO state space `dx/dt = A x + B u`, `y = C x + D u`.
#[derive(Clone, Debug)]
pub struct Lti {
    /// State matrix.
    pub a: Matrix,
    /// Input matrix; inputs are the 6 ground coordinates
    /// `[x, y, z, rx, ry, rz]` (m, rad), then the 4 sensor voltage noises (V),
    /// then with a cage body its 6 generalised forces (N, N m).
    pub b: Matrix,
    /// Output matrix; outputs are the body's L, P, Y relative to the cage,
    /// then the four quadrant forces (N).
    pub c: Matrix,
    /// Feedthrough (from the ground inputs to the relative outputs).
    pub d: Matrix,
}

impl Lti {
    /// Frequency response `C (i w - A)^-1 B + D` at `f_hz`: outputs x inputs.
    pub fn response(&self, f_hz: f64) -> Result<Vec<Vec<Complex64>>> {
        let n = self.a.rows;
        let w = TWO_PI * f_hz;
        let mut m = CMat::zeros(n);
        for i in 0..n {
            for j in 0..n {
                m.add(i, j, Complex64::new(-self.a[(i, j)], 0.0));
            }
            m.add(i, i, Complex64::new(0.0, w));
        }
        let lu = Lu::new(m).map_err(|_| {
            ElectrostaticError::Solver(format!(
                "i w - A singular at {f_hz} Hz (a pole on the axis)"
            ))
        })?;
        let (no, ni) = (self.c.rows, self.b.cols);
        let mut out = vec![vec![Complex64::new(0.0, 0.0); ni]; no];
        // Every input in one pass ([`Lu::solve_many`]: each column as
        // `Lu::solve` alone).
        let rhs: Vec<Complex64> = self
            .b
            .data
            .iter()
            .map(|&v| Complex64::new(v, 0.0))
            .collect();
        let x = lu.solve_many(&rhs, ni);
        for k in 0..ni {
            for (o, row) in out.iter_mut().enumerate() {
                let mut s = Complex64::new(self.d[(o, k)], 0.0);
                for i in 0..n {
                    s += self.c[(o, i)] * x[i * ni + k];
                }
                row[k] = s;
            }
        }
        Ok(out)
    }

    /// The response at each of `freq_hz` (in parallel; each frequency is
    /// independent, so the numbers do not depend on the thread count).
    pub fn responses(&self, freq_hz: &[f64]) -> Result<Vec<Vec<Vec<Complex64>>>> {
        freq_hz.par_iter().map(|&f| self.response(f)).collect()
    }
}

/// The assembled damping problem: plant, quadrants, loops.
#[derive(Clone, Debug)]
pub struct DampingSystem {
    /// The lumped plant.
    pub lumped: LumpedModel,
    /// First body coordinate of the damped body.
    pub offset: usize,
    /// Centre of mass of the body, m (the cage rotation is about the origin).
    pub body_position_m: [f64; 3],
    /// Quadrant layout.
    pub quadrants: Quadrants,
    /// Nominal sensitivity, V/m.
    pub sensitivity: f64,
    /// Sensor voltage noise, V/sqrt(Hz).
    pub voltage_noise: f64,
    /// Actuator lag corner, rad/s.
    pub actuator_omega: f64,
    /// Filters of L, P, Y (None: loop open).
    pub filters: [Option<Zpk>; 3],
    /// Modal quality factor of the plant.
    pub plant_q: f64,
    /// The body the quadrant plate is fixed to (None: ground).
    pub cage: Option<Cage>,
    damping: Vec<f64>,
    modes: Vec<(f64, String)>,
}

/// A suspended body carrying the quadrant plate (the AIGO control-mass
/// cage, thesis sec. 6.3.2).
#[derive(Clone, Debug, PartialEq)]
pub struct Cage {
    /// Body name.
    pub name: String,
    /// First body coordinate of the cage body in the lumped model.
    pub offset: usize,
    /// Its centre of mass, m.
    pub position_m: [f64; 3],
}

/// One open-loop mode followed into the closed loop.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ModeQ {
    /// Dominant body coordinate of the open-loop mode (L, T, V, R, P, Y).
    pub dof: String,
    /// Open-loop frequency, Hz.
    pub frequency_open_hz: f64,
    /// Open-loop Q.
    pub q_open: f64,
    /// Closed-loop natural frequency sqrt(p1 p2) / 2 pi, Hz.
    pub frequency_closed_hz: f64,
    /// Closed-loop Q, sqrt(p1 p2) / |p1 + p2| (also for an overdamped pair).
    pub q_closed: f64,
    /// Amplitude e-folding time open loop, 1 / |Re p|, s.
    pub decay_time_open_s: f64,
    /// Closed loop (the slower pole of an overdamped pair), s.
    pub decay_time_closed_s: f64,
}

/// Margins of one loop (others open, nominal gains).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LoopMargins {
    /// DOF.
    pub dof: String,
    /// Unity-gain frequencies, Hz.
    pub unity_gain_hz: Vec<f64>,
    /// Smallest phase margin over the crossings, as the angular distance
    /// of L from -1 (so a crossing with L at +66 degrees, below a
    /// resonance, counts 114 degrees), degrees.
    pub phase_margin_deg: Option<f64>,
    /// Smallest gain margin, dB (None: no phase crossing).
    pub gain_margin_db: Option<f64>,
    /// Nyquist verdict of the single loop.
    pub stable: Option<bool>,
}

/// Cross-couplings from unequal quadrant gains.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Coupling {
    /// Sensor gains used.
    pub sensor_gain: [f64; 4],
    /// Actuator gains used.
    pub actuator_gain: [f64; 4],
    /// Sensed (L, P, Y) per true (L, P, Y): `E diag(g) G`, rows L, P, Y.
    pub sensing_matrix: [[f64; 3]; 3],
    /// Pitch read per x, rad/m, first-order closed form
    /// `sum eps_i z_i / sum z_i^2`.
    pub pitch_per_x_first_order_rad_per_m: f64,
    /// Yaw read per x, rad/m, `-sum eps_i y_i / sum y_i^2`.
    pub yaw_per_x_first_order_rad_per_m: f64,
    /// Generalised force per command, `G^T diag(a) D`, rows F_x, tau_P,
    /// tau_Y.
    pub actuation_matrix: [[f64; 3]; 3],
    /// RMS of the relative L, P, Y motion over the spectrum band, open
    /// loop (m, rad, rad).
    pub rms_open: [f64; 3],
    /// The same closed loop, ideal gains.
    pub rms_ideal: [f64; 3],
    /// The same with the given gains.
    pub rms_mismatched: [f64; 3],
    /// RMS pitch and yaw (rad) driven by cage x motion alone, closed loop,
    /// ideal gains: the leak of x into pitch and yaw through the plant
    /// (JSON `leak_from_x_ideal_rad`).
    #[serde(rename = "leak_from_x_ideal_rad")]
    pub leak_from_x_ideal: [f64; 2],
    /// The same with the given gains: the sensing and drive mismatch adds
    /// the leak through the loops (JSON `leak_from_x_mismatched_rad`).
    #[serde(rename = "leak_from_x_mismatched_rad")]
    pub leak_from_x_mismatched: [f64; 2],
    /// RMS force of each quadrant actuator over the spectrum band, N
    /// (compare with the actuator range: about 250 uN per quadrant for
    /// 280-720 V at 3 mm, sec. 6.3.4).
    pub quadrant_force_rms_n: [f64; 4],
    /// |pitch / x| and |yaw / x| of the closed loop (given gains, cage x
    /// drive) at the open-loop x mode frequency, rad/m.
    pub leak_ratio_at_x_mode_rad_per_m: [f64; 2],
}

/// Spectra of the body motion relative to the cage.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Spectra {
    /// Frequencies, Hz.
    pub freq_hz: Vec<f64>,
    /// Open loop (ground motion, and the forces on a cage body), per DOF L,
    /// P, Y (m or rad per sqrt(Hz)).
    pub open: [Vec<f64>; 3],
    /// Closed loop, ideal gains, seismic part (with the forces on a cage
    /// body).
    pub closed_seismic: [Vec<f64>; 3],
    /// Closed loop, ideal gains, sensor-noise part.
    pub closed_sensor_noise: [Vec<f64>; 3],
    /// Closed loop, ideal gains, total.
    pub closed: [Vec<f64>; 3],
    /// Closed loop with the configured (mismatched) gains, total.
    pub closed_mismatched: [Vec<f64>; 3],
    /// Force ASD of each quadrant actuator, closed loop with the configured
    /// gains (seismic and sensor noise), N/sqrt(Hz).
    pub quadrant_force: [Vec<f64>; 4],
}

/// One decay from an initial offset.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Decay {
    /// The offset DOF.
    pub dof: String,
    /// Times, s.
    pub t_s: Vec<f64>,
    /// Open-loop L, P, Y.
    pub open: [Vec<f64>; 3],
    /// Closed-loop L, P, Y (configured gains).
    pub closed: [Vec<f64>; 3],
    /// Last time the offset DOF exceeds 1/e of its start, open loop, s.
    pub t_1e_open_s: f64,
    /// Closed loop, s.
    pub t_1e_closed_s: f64,
}

/// A step of the position set point (thesis figs. 6.18, 6.21, 6.24: the
/// actuator moves the mirror to a new DC position, yaw or pitch angle).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PositionStep {
    /// The stepped DOF (L, P or Y).
    pub dof: String,
    /// The set-point step, m or rad.
    pub setpoint: f64,
    /// Times, s.
    pub t_s: Vec<f64>,
    /// Closed-loop L, P, Y relative to the cage (configured gains).
    pub response: [Vec<f64>; 3],
    /// The stepped DOF at the end of the run, m or rad.
    pub final_value: f64,
    /// Quadrant forces at the end of the run, N (the DC force the new
    /// position costs: compare with the actuator range).
    pub final_force_n: [f64; 4],
}

/// Everything `gwsus damping` reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct DampingReport {
    /// Name.
    pub name: String,
    /// Modes, open and closed loop (configured gains).
    pub modes: Vec<ModeQ>,
    /// All closed-loop poles have negative real parts (configured gains).
    pub stable: bool,
    /// Largest closed-loop real part, 1/s.
    pub max_real_part: f64,
    /// Single-loop margins.
    pub margins: Vec<LoopMargins>,
    /// Cross-couplings.
    pub coupling: Coupling,
    /// Sensor displacement noise, m/sqrt(Hz) (noise / sensitivity).
    pub sensor_noise_m_per_rthz: f64,
    /// Nominal sensor sensitivity used, V/m (given, or from the LRC
    /// circuit).
    pub sensor_sensitivity_v_per_m: f64,
    /// The body the quadrant plate is fixed to (`"ground"` by default).
    pub cage: String,
    /// Spectra.
    pub spectra: Spectra,
    /// Time responses.
    pub decays: Vec<Decay>,
    /// Position-control steps (`[time] setpoint_l/p/y`).
    pub steps: Vec<PositionStep>,
}

fn plant_err(e: impl std::fmt::Display) -> ElectrostaticError {
    ElectrostaticError::Invalid {
        field: "model".into(),
        value: "plant".into(),
        reason: e.to_string(),
    }
}

impl DampingSystem {
    /// Build from an assembly and the damping description.
    pub fn from_assembly(asm: &Assembly, spec: &DampingSpec) -> Result<DampingSystem> {
        let b = asm.body_index(&spec.body).ok_or_else(|| {
            invalid(
                "body",
                &spec.body,
                &format!(
                    "no such body in the model (bodies: {})",
                    asm.bodies()
                        .iter()
                        .map(|b| b.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })?;
        let cage = match spec.cage.as_deref() {
            None | Some("ground") => None,
            Some(name) => {
                let c = asm.body_index(name).ok_or_else(|| {
                    invalid(
                        "cage",
                        name,
                        &format!(
                            "no such body in the model (bodies: {}; or \"ground\")",
                            asm.bodies()
                                .iter()
                                .map(|b| b.name.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                })?;
                Some(Cage {
                    name: name.to_string(),
                    offset: 6 * c,
                    position_m: asm.bodies()[c].position_m,
                })
            }
        };
        let lumped = asm.lumped().map_err(plant_err)?;
        DampingSystem::new_with_cage(lumped, b, asm.bodies()[b].position_m, cage, spec)
    }

    /// Build from a lumped plant, the index of the damped body and its
    /// centre of mass, with the quadrant plate on the ground (a `cage`
    /// naming a body needs [`DampingSystem::from_assembly`] or
    /// [`DampingSystem::new_with_cage`]).
    pub fn new(
        lumped: LumpedModel,
        body: usize,
        body_position_m: [f64; 3],
        spec: &DampingSpec,
    ) -> Result<DampingSystem> {
        if let Some(c) = spec.cage.as_deref().filter(|c| *c != "ground") {
            return Err(invalid(
                "cage",
                c,
                "a cage body needs the assembly (DampingSystem::from_assembly) or new_with_cage",
            ));
        }
        DampingSystem::new_with_cage(lumped, body, body_position_m, None, spec)
    }

    /// Build from a lumped plant, the index of the damped body, its centre
    /// of mass, and the body carrying the quadrant plate (None: ground).
    pub fn new_with_cage(
        lumped: LumpedModel,
        body: usize,
        body_position_m: [f64; 3],
        cage: Option<Cage>,
        spec: &DampingSpec,
    ) -> Result<DampingSystem> {
        spec.validate()?;
        if 6 * body + 6 > lumped.n {
            return Err(invalid("body", body, "body index outside the model"));
        }
        if let Some(c) = &cage {
            if c.offset % 6 != 0 || c.offset + 6 > lumped.n {
                return Err(invalid("cage", &c.name, "body index outside the model"));
            }
            if c.offset == 6 * body {
                return Err(invalid(
                    "cage",
                    &c.name,
                    "the cage must be another body than the damped body",
                ));
            }
            if !c.position_m.iter().all(|v| v.is_finite()) {
                return Err(invalid("cage", &c.name, "position must be finite"));
            }
        }
        let body_name = lumped.dof_names[6 * body]
            .rsplit_once('.')
            .map(|(b, _)| b.to_string());
        let mut filters: [Option<Zpk>; 3] = [None, None, None];
        for (j, (name, pid)) in [
            ("L", &spec.loops.l),
            ("P", &spec.loops.p),
            ("Y", &spec.loops.y),
        ]
        .into_iter()
        .enumerate()
        {
            if let Some(p) = pid {
                filters[j] = Some(p.zpk(&format!("loop.{name}"))?);
            }
        }
        let modes = lumped.modes().map_err(plant_err)?;
        let n = lumped.n;
        // Viscous modal damping C = M Phi diag(w_k / Q) Phi^T M (mass-normalised Phi).
        let mut damping = vec![0.0; n * n];
        let mphi: Vec<Vec<f64>> = modes
            .iter()
            .map(|m| {
                (0..n)
                    .map(|i| (0..n).map(|j| lumped.m[i * n + j] * m.shape[j]).sum())
                    .collect()
            })
            .collect();
        for (m, v) in modes.iter().zip(&mphi) {
            let c = TWO_PI * m.frequency_hz / spec.plant.q;
            for i in 0..n {
                for j in 0..n {
                    damping[i * n + j] += c * v[i] * v[j];
                }
            }
        }
        Ok(DampingSystem {
            lumped,
            offset: 6 * body,
            body_position_m,
            quadrants: Quadrants::diagonal(spec.quadrants.radius.si),
            sensitivity: spec.sensor.nominal_sensitivity()?,
            voltage_noise: spec.sensor.voltage_noise,
            actuator_omega: TWO_PI * spec.actuator.bandwidth.si,
            filters,
            plant_q: spec.plant.q,
            cage,
            damping,
            // Modes of another body than the damped one carry its name
            // (`cm.P`); the damped body's are plain L, T, V, R, P, Y.
            modes: modes
                .iter()
                .map(|m| {
                    let own = body_name.as_deref().is_none_or(|b| b == m.body);
                    let name = if own {
                        m.dof.to_string()
                    } else {
                        format!("{}.{}", m.body, m.dof)
                    };
                    (m.frequency_hz, name)
                })
                .collect(),
        })
    }

    /// Quadrant geometry `G` (4 x 3): gap change of quadrant i per body
    /// (L, P, Y): `[1, z_i, -y_i]` (thesis fig. 6.6 layout).
    pub fn geometry(&self) -> [[f64; 3]; 4] {
        let mut g = [[0.0; 3]; 4];
        for (i, p) in self.quadrants.positions.iter().enumerate() {
            g[i] = [1.0, p[1], -p[0]];
        }
        g
    }

    /// Gap change of quadrant q per cage-body coordinate (x, y, z, rx, ry,
    /// rz about the cage centre of mass): `[1, 0, 0, 0, z, -y]`, (y, z) the
    /// quadrant centre relative to the cage's centre of mass (a rotation
    /// `theta` moves a point r by `theta x r`, whose x part is
    /// `ry z - rz y`). None with the plate on the ground.
    pub fn cage_geometry(&self) -> Option<[[f64; 6]; 4]> {
        let c = self.cage.as_ref()?;
        let p = self.body_position_m;
        let mut g = [[0.0; 6]; 4];
        for (q, row) in g.iter_mut().enumerate() {
            let y = p[1] + self.quadrants.positions[q][0] - c.position_m[1];
            let z = p[2] + self.quadrants.positions[q][1] - c.position_m[2];
            *row = [1.0, 0.0, 0.0, 0.0, z, -y];
        }
        Some(g)
    }

    /// Sensing matrix `E = (G^T G)^-1 G^T` (3 x 4): quadrant gaps to
    /// (x, pitch, yaw). With the drive matrix `D` of the same quadrants
    /// (`D = E^T`), `E G = I`.
    pub fn sensing_matrix(&self) -> Result<[[f64; 4]; 3]> {
        let d = self.quadrants.drive_matrix()?;
        let mut e = [[0.0; 4]; 3];
        for i in 0..4 {
            for j in 0..3 {
                e[j][i] = d[i][j];
            }
        }
        Ok(e)
    }

    /// The closed loop with every filter scaled by `scale` (0: open loop),
    /// relative sensor gains `gs` and actuator gains `ga`.
    pub fn closed_loop(&self, scale: f64, gs: &[f64; 4], ga: &[f64; 4]) -> Result<Lti> {
        let n = self.lumped.n;
        let o = self.offset;
        let g = self.geometry();
        let e = self.sensing_matrix()?;
        let dmat = self.quadrants.drive_matrix()?;
        let ctrls: Vec<Option<SisoStateSpace>> = self
            .filters
            .iter()
            .enumerate()
            .map(|(j, f)| {
                f.as_ref()
                    .map(|z| {
                        SisoStateSpace::from_zpk(z).map_err(|e| {
                            invalid(&format!("loop.{}", DOFS[j]), "filter", &e.to_string())
                        })
                    })
                    .transpose()
            })
            .collect::<Result<_>>()?;
        let nc: usize = ctrls
            .iter()
            .map(|c| c.as_ref().map_or(0, |c| c.order()))
            .sum();
        let ns = 2 * n + nc + 4;
        let lag0 = 2 * n + nc;
        let gcage = self.cage_geometry();
        let mut a = Matrix::zeros(ns, ns);
        // Inputs: 6 ground coordinates, 4 sensor noises, and with a cage
        // body its 6 generalised forces (x, y, z forces; rx, ry, rz torques).
        let ni = if self.cage.is_some() { 16 } else { 10 };
        let mut b = Matrix::zeros(ns, ni);
        let minv = Matrix {
            rows: n,
            cols: n,
            data: self.lumped.m.clone(),
        }
        .solve(&Matrix::identity(n))
        .ok_or_else(|| plant_err("singular mass matrix"))?;
        // Plant.
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                let mut kk = 0.0;
                let mut cc = 0.0;
                for k in 0..n {
                    kk += minv[(i, k)] * self.lumped.k[k * n + j];
                    cc += minv[(i, k)] * self.damping[k * n + j];
                }
                a[(n + i, j)] = -kk;
                a[(n + i, n + j)] = -cc;
            }
            for j in 0..6 {
                let s: f64 = (0..n)
                    .map(|k| minv[(i, k)] * self.lumped.k_ground[k * 6 + j])
                    .sum();
                b[(n + i, j)] = -s;
            }
            // Quadrant forces: F = G^T f on the body coordinates L, P, Y.
            for q in 0..4 {
                let mut s: f64 = (0..3).map(|d| minv[(i, o + DOF_INDEX[d])] * g[q][d]).sum();
                // The reaction on the cage body, equal and opposite at the
                // quadrant point (thesis sec. 6.3.2): -f along x there, so
                // -Gc^T f on the cage coordinates.
                if let (Some(gc), Some(cg)) = (&gcage, &self.cage) {
                    s -= (0..6)
                        .map(|k| minv[(i, cg.offset + k)] * gc[q][k])
                        .sum::<f64>();
                }
                a[(n + i, lag0 + q)] = s;
            }
            if let Some(cg) = &self.cage {
                for k in 0..6 {
                    b[(n + i, 10 + k)] = minv[(i, cg.offset + k)];
                }
            }
        }
        // Gap of quadrant q: body part row over states, cage part over the
        // ground inputs (the cage point at the quadrant, rotations about the
        // origin).
        let p = self.body_position_m;
        let gap_ground = |q: usize| -> [f64; 6] {
            let (y, z) = (
                p[1] + self.quadrants.positions[q][0],
                p[2] + self.quadrants.positions[q][1],
            );
            [1.0, 0.0, 0.0, 0.0, z, -y]
        };
        // Estimate e_j = sum_q E[j][q] gs_q (gap_q) + E[j][q] n_q / S.
        let mut est_x = vec![[0.0; 3]; n]; // per body coordinate, per DOF
        let mut est_g = [[0.0; 3]; 6];
        let mut est_n = [[0.0; 3]; 4];
        for j in 0..3 {
            for q in 0..4 {
                let w = e[j][q] * gs[q];
                for d in 0..3 {
                    est_x[o + DOF_INDEX[d]][j] += w * g[q][d];
                }
                if let (Some(gc), Some(cg)) = (&gcage, &self.cage) {
                    // The cage is a body: its motion at the quadrant is
                    // part of the state.
                    for k in 0..6 {
                        est_x[cg.offset + k][j] -= w * gc[q][k];
                    }
                } else {
                    let gg = gap_ground(q);
                    for k in 0..6 {
                        est_g[k][j] -= w * gg[k];
                    }
                }
                est_n[q][j] += e[j][q] / self.sensitivity;
            }
        }
        // Controllers: xc' = Ac xc + bc e; u = -scale (cc xc + dc e).
        let mut off = 2 * n;
        // u_j as a linear form over states and inputs.
        let mut u_state = vec![vec![0.0; ns]; 3];
        let mut u_input = vec![[0.0; 10]; 3];
        for (j, c) in ctrls.iter().enumerate() {
            let Some(c) = c else { continue };
            let k = c.order();
            // e_j form over states / inputs
            let mut e_state = vec![0.0; ns];
            for (i, row) in est_x.iter().enumerate() {
                e_state[i] = row[j];
            }
            let mut e_input = [0.0; 10];
            for kk in 0..6 {
                e_input[kk] = est_g[kk][j];
            }
            for q in 0..4 {
                e_input[6 + q] = est_n[q][j];
            }
            for r in 0..k {
                for s in 0..k {
                    a[(off + r, off + s)] = c.a[(r, s)];
                }
                for (col, v) in e_state.iter().enumerate() {
                    a[(off + r, col)] += c.b[r] * v;
                }
                for (col, v) in e_input.iter().enumerate() {
                    b[(off + r, col)] += c.b[r] * v;
                }
            }
            for s in 0..k {
                u_state[j][off + s] = -scale * c.c[s];
            }
            for (col, v) in e_state.iter().enumerate() {
                u_state[j][col] += -scale * c.d * v;
            }
            for (col, v) in e_input.iter().enumerate() {
                u_input[j][col] += -scale * c.d * v;
            }
            off += k;
        }
        // Actuator lags: f_q' = w_a (ga_q sum_j D[q][j] u_j - f_q).
        let wa = self.actuator_omega;
        for q in 0..4 {
            a[(lag0 + q, lag0 + q)] -= wa;
            for j in 0..3 {
                let w = wa * ga[q] * dmat[q][j];
                if w == 0.0 {
                    continue;
                }
                for col in 0..ns {
                    a[(lag0 + q, col)] += w * u_state[j][col];
                }
                for col in 0..10 {
                    b[(lag0 + q, col)] += w * u_input[j][col];
                }
            }
        }
        // Outputs: body L, P, Y relative to the cage at the body centre.
        let mut c = Matrix::zeros(7, ns);
        let mut d = Matrix::zeros(7, ni);
        for j in 0..3 {
            c[(j, o + DOF_INDEX[j])] = 1.0;
        }
        for q in 0..4 {
            c[(3 + q, lag0 + q)] = 1.0;
        }
        // Cage motion at the body centre: translation x + ry z - rz y.
        if let Some(cg) = &self.cage {
            let (y, z) = (p[1] - cg.position_m[1], p[2] - cg.position_m[2]);
            c[(0, cg.offset)] = -1.0;
            c[(0, cg.offset + 4)] = -z;
            c[(0, cg.offset + 5)] = y;
            c[(1, cg.offset + 4)] = -1.0;
            c[(2, cg.offset + 5)] = -1.0;
        } else {
            d[(0, 0)] = -1.0;
            d[(0, 4)] = -p[2];
            d[(0, 5)] = p[1];
            d[(1, 4)] = -1.0;
            d[(2, 5)] = -1.0;
        }
        Ok(Lti { a, b, c, d })
    }

    /// Open-loop modes followed into the closed loop (gains `gs`, `ga`) by
    /// raising the filter scale from 0 to 1 in `steps` steps and matching
    /// each pole to the nearest one of the next step.
    pub fn mode_q(&self, gs: &[f64; 4], ga: &[f64; 4], steps: usize) -> Result<Vec<ModeQ>> {
        let eig = |s: f64| -> Result<Vec<C64>> {
            self.closed_loop(s, gs, ga)?
                .a
                .eigenvalues()
                .map_err(|e| ElectrostaticError::Solver(e.to_string()))
        };
        // The eigenvalues of every step in parallel (independent), then the
        // matching in order.
        let all: Vec<Result<Vec<C64>>> = (0..=steps)
            .into_par_iter()
            .map(|k| eig(k as f64 / steps as f64))
            .collect();
        let mut all = all.into_iter();
        let start = all.next().expect("step 0")?;
        let mut track = start.clone();
        for next in all {
            track = match_nearest(&track, &next?);
        }
        let mut out = Vec::new();
        for (f, dof) in &self.modes {
            let w = TWO_PI * f;
            // The open-loop pair of this mode: nearest to -w/2Q +- i w'.
            let q = self.plant_q;
            let p0 = C64::new(-w / (2.0 * q), w * (1.0 - 0.25 / (q * q)).max(0.0).sqrt());
            let nearest = |target: C64, skip: Option<usize>| -> usize {
                (0..start.len())
                    .filter(|i| Some(*i) != skip)
                    .min_by(|&i, &j| {
                        (start[i] - target)
                            .norm()
                            .total_cmp(&(start[j] - target).norm())
                    })
                    .unwrap_or(0)
            };
            let i1 = nearest(p0, None);
            let i2 = nearest(p0.conj(), Some(i1));
            let (p1, p2) = (track[i1], track[i2]);
            let prod = (p1 * p2).re.abs();
            let sum = (p1 + p2).re.abs();
            let wc = prod.sqrt();
            let slow = if p1.im.abs() > 1e-12 * wc {
                p1.re.abs()
            } else {
                p1.re.abs().min(p2.re.abs())
            };
            out.push(ModeQ {
                dof: dof.clone(),
                frequency_open_hz: *f,
                q_open: start[i1].norm() / (2.0 * start[i1].re.abs()),
                frequency_closed_hz: wc / TWO_PI,
                q_closed: wc / sum,
                decay_time_open_s: 1.0 / start[i1].re.abs(),
                decay_time_closed_s: 1.0 / slow,
            });
        }
        Ok(out)
    }

    /// Single-loop margins (other loops open, nominal gains) on `freq_hz`.
    pub fn margins(&self, freq_hz: &[f64]) -> Result<Vec<LoopMargins>> {
        let mut out = Vec::new();
        for j in 0..3 {
            let Some(h) = &self.filters[j] else { continue };
            let lval = |w: f64| -> C64 {
                let pjj = self
                    .plant_dof_response(j, w / TWO_PI)
                    .unwrap_or(C64::new(f64::NAN, 0.0));
                let lag = 1.0 / (Complex64::new(1.0, w / self.actuator_omega));
                h.eval(Complex64::new(0.0, w)) * lag * pjj
            };
            let omega: Vec<f64> = freq_hz.iter().map(|f| TWO_PI * f).collect();
            let vals: Vec<C64> = omega.iter().map(|&w| lval(w)).collect();
            if vals.iter().any(|v| !v.is_finite()) {
                return Err(ElectrostaticError::Solver(format!(
                    "loop.{}: plant singular on the frequency grid",
                    DOFS[j]
                )));
            }
            let r = Response::new(freq_hz.to_vec(), vals.clone())
                .map_err(|e| ElectrostaticError::Solver(e.to_string()))?;
            let an = analyse_sampled(&r, Some(0), 0)
                .map_err(|e| ElectrostaticError::Solver(e.to_string()))?;
            // Stability of the single loop: the plant is stable (P = 0), so
            // the closed loop is stable when L does not encircle -1.
            let nyq = nyquist(&omega, &vals, 0, 0, Some(&lval)).ok();
            out.push(LoopMargins {
                dof: DOFS[j].into(),
                unity_gain_hz: an.crossings.iter().map(|c| c.ugf_hz).collect(),
                // Angular distance of L from -1 at each crossing.
                phase_margin_deg: an
                    .crossings
                    .iter()
                    .map(|c| c.phase_margin_deg.abs())
                    .reduce(f64::min),
                gain_margin_db: an.min_gain_margin_db(),
                stable: nyq.map(|n| n.closed_loop_rhp_poles == 0 && n.min_return_difference > 1e-9),
            });
        }
        Ok(out)
    }

    /// Plant response of body DOF j to a generalised force (or torque) on
    /// DOF j, with damping, at `f` Hz.
    fn plant_dof_response(&self, j: usize, f: f64) -> Result<Complex64> {
        let n = self.lumped.n;
        let w = TWO_PI * f;
        // Plant block only: (i w)^2 M + i w C + K.
        let mut m = CMat::zeros(n);
        for r in 0..n {
            for c in 0..n {
                m.add(
                    r,
                    c,
                    Complex64::new(
                        self.lumped.k[r * n + c] - w * w * self.lumped.m[r * n + c],
                        w * self.damping[r * n + c],
                    ),
                );
            }
        }
        let lu = Lu::new(m)
            .map_err(|_| ElectrostaticError::Solver(format!("plant singular at {f} Hz")))?;
        let mut rhs = vec![Complex64::new(0.0, 0.0); n];
        let (Some(gc), Some(cg)) = (self.cage_geometry(), &self.cage) else {
            rhs[self.offset + DOF_INDEX[j]] = Complex64::new(1.0, 0.0);
            return Ok(lu.solve(&rhs)[self.offset + DOF_INDEX[j]]);
        };
        // With a cage body: the quadrant forces f = D e_j push the body
        // (G^T f = e_j) and react on the cage (-Gc^T f); the loop reads the
        // relative gaps through E.
        let g = self.geometry();
        let dmat = self.quadrants.drive_matrix()?;
        let e = self.sensing_matrix()?;
        for q in 0..4 {
            let fq = dmat[q][j];
            for d in 0..3 {
                rhs[self.offset + DOF_INDEX[d]] += g[q][d] * fq;
            }
            for k in 0..6 {
                rhs[cg.offset + k] -= gc[q][k] * fq;
            }
        }
        let x = lu.solve(&rhs);
        let mut out = Complex64::new(0.0, 0.0);
        for q in 0..4 {
            let gap: Complex64 = (0..3)
                .map(|d| g[q][d] * x[self.offset + DOF_INDEX[d]])
                .sum::<Complex64>()
                - (0..6)
                    .map(|k| gc[q][k] * x[cg.offset + k])
                    .sum::<Complex64>();
            out += e[j][q] * gap;
        }
        Ok(out)
    }

    /// Cage (ground) motion ASD of coordinate k (x, y, z, rx, ry, rz).
    fn ground_asd(&self, noise: &NoiseSpec, k: usize, f: f64) -> f64 {
        let s = noise.seismic_scale * urban_seismic_asd(f);
        if k < 3 {
            s
        } else {
            s / noise.rotation_lever.si
        }
    }

    /// ASDs of the forces and torques on the cage body (x, y, z; rx, ry,
    /// rz), empty with the plate on the ground.
    fn cage_force_asd(&self, noise: &NoiseSpec) -> Vec<f64> {
        if self.cage.is_none() {
            return Vec::new();
        }
        let (f, t) = (
            noise.cage_force.unwrap_or(0.0),
            noise.cage_torque.unwrap_or(0.0),
        );
        vec![f, f, f, t, t, t]
    }

    /// Spectra of L, P, Y relative to the cage (ground motion, sensor
    /// noise and, with a cage body, the forces on it).
    pub fn spectra(&self, spec: &DampingSpec, freq_hz: &[f64]) -> Result<Spectra> {
        let ones = [1.0; 4];
        let open = self.closed_loop(0.0, &ones, &ones)?;
        let ideal = self.closed_loop(1.0, &ones, &ones)?;
        let mism = self.closed_loop(
            1.0,
            &spec.quadrants.sensor_gain,
            &spec.quadrants.actuator_gain,
        )?;
        let mut s = Spectra {
            freq_hz: freq_hz.to_vec(),
            open: Default::default(),
            closed_seismic: Default::default(),
            closed_sensor_noise: Default::default(),
            closed: Default::default(),
            closed_mismatched: Default::default(),
            quadrant_force: Default::default(),
        };
        let (ro_all, (ri_all, rm_all)) = rayon::join(
            || open.responses(freq_hz),
            || rayon::join(|| ideal.responses(freq_hz), || mism.responses(freq_hz)),
        );
        let (ro_all, ri_all, rm_all) = (ro_all?, ri_all?, rm_all?);
        for (i, &f) in freq_hz.iter().enumerate() {
            let (ro, ri, rm) = (&ro_all[i], &ri_all[i], &rm_all[i]);
            let g: Vec<f64> = (0..6).map(|k| self.ground_asd(&spec.noise, k, f)).collect();
            let air = self.cage_force_asd(&spec.noise);
            for j in 0..3 {
                let seis = |r: &Vec<Vec<Complex64>>| -> f64 {
                    (0..6).map(|k| (r[j][k].norm() * g[k]).powi(2)).sum::<f64>()
                        + air
                            .iter()
                            .enumerate()
                            .map(|(k, a)| (r[j][10 + k].norm() * a).powi(2))
                            .sum::<f64>()
                };
                let sens = |r: &Vec<Vec<Complex64>>| -> f64 {
                    (0..4)
                        .map(|q| (r[j][6 + q].norm() * self.voltage_noise).powi(2))
                        .sum::<f64>()
                };
                s.open[j].push(seis(ro).sqrt());
                let (a, b) = (seis(ri), sens(ri));
                s.closed_seismic[j].push(a.sqrt());
                s.closed_sensor_noise[j].push(b.sqrt());
                s.closed[j].push((a + b).sqrt());
                s.closed_mismatched[j].push((seis(rm) + sens(rm)).sqrt());
            }
            for q in 0..4 {
                let o = 3 + q;
                let p: f64 = (0..6)
                    .map(|k| (rm[o][k].norm() * g[k]).powi(2))
                    .sum::<f64>()
                    + air
                        .iter()
                        .enumerate()
                        .map(|(k, a)| (rm[o][10 + k].norm() * a).powi(2))
                        .sum::<f64>()
                    + (0..4)
                        .map(|n| (rm[o][6 + n].norm() * self.voltage_noise).powi(2))
                        .sum::<f64>();
                s.quadrant_force[q].push(p.sqrt());
            }
        }
        Ok(s)
    }

    /// Decays of L, P, Y from an initial offset `x0` of body DOF `j`.
    pub fn decay(&self, spec: &DampingSpec, j: usize, x0: f64) -> Result<Decay> {
        let dt = spec.time.step.si;
        let steps = (spec.time.duration.si / dt).round() as usize;
        let run = |lti: &Lti| -> Result<[Vec<f64>; 3]> {
            let nb = Matrix::zeros(lti.a.rows, 1);
            let disc = discretise(&lti.a, &nb, dt)
                .map_err(|e| ElectrostaticError::Solver(e.to_string()))?;
            let mut x = vec![0.0; lti.a.rows];
            x[self.offset + DOF_INDEX[j]] = x0;
            let mut out: [Vec<f64>; 3] = Default::default();
            for _ in 0..=steps {
                for (o, v) in out.iter_mut().enumerate() {
                    v.push((0..x.len()).map(|i| lti.c[(o, i)] * x[i]).sum());
                }
                x = disc.step(&x, &[0.0]);
            }
            Ok(out)
        };
        let ones = [1.0; 4];
        let open = run(&self.closed_loop(0.0, &ones, &ones)?)?;
        let closed = run(&self.closed_loop(
            1.0,
            &spec.quadrants.sensor_gain,
            &spec.quadrants.actuator_gain,
        )?)?;
        let t: Vec<f64> = (0..=steps).map(|k| k as f64 * dt).collect();
        let t1e = |y: &[f64]| -> f64 {
            let lim = x0.abs() / std::f64::consts::E;
            y.iter().rposition(|v| v.abs() > lim).map_or(0.0, |k| t[k])
        };
        Ok(Decay {
            dof: DOFS[j].into(),
            t_1e_open_s: t1e(&open[j]),
            t_1e_closed_s: t1e(&closed[j]),
            t_s: t,
            open,
            closed,
        })
    }

    /// The closed-loop response to a step `r` of the set point of DOF `j`
    /// (0 L, 1 P, 2 Y), configured gains, exact discretisation. The set
    /// point is subtracted from the sensed estimate (e_j = est_j - r), which
    /// is the same as a quadrant sensor offset of -S (G r)_q since the
    /// sensing matrix E is the left inverse of the quadrant geometry G. With
    /// a PD loop the mirror settles at k_p r / (K + k_p), K the mechanical
    /// stiffness of the DOF; an integrator takes it all the way.
    pub fn position_step(&self, spec: &DampingSpec, j: usize, r: f64) -> Result<PositionStep> {
        if j > 2 || !r.is_finite() {
            return Err(invalid("setpoint", r, "a finite step of L, P or Y"));
        }
        let dt = spec.time.step.si;
        let steps = (spec.time.duration.si / dt).round() as usize;
        let lti = self.closed_loop(
            1.0,
            &spec.quadrants.sensor_gain,
            &spec.quadrants.actuator_gain,
        )?;
        let g = self.geometry();
        let mut u = [0.0; 4];
        for (q, uq) in u.iter_mut().enumerate() {
            *uq = -self.sensitivity * g[q][j] * r;
        }
        let mut bs = Matrix::zeros(lti.a.rows, 4);
        for i in 0..lti.a.rows {
            for q in 0..4 {
                bs[(i, q)] = lti.b[(i, 6 + q)];
            }
        }
        let disc =
            discretise(&lti.a, &bs, dt).map_err(|e| ElectrostaticError::Solver(e.to_string()))?;
        let mut x = vec![0.0; lti.a.rows];
        let mut out: [Vec<f64>; 3] = Default::default();
        let output = |x: &[f64], o: usize| -> f64 {
            (0..x.len()).map(|i| lti.c[(o, i)] * x[i]).sum::<f64>()
                + (0..4).map(|q| lti.d[(o, 6 + q)] * u[q]).sum::<f64>()
        };
        for _ in 0..=steps {
            for (o, v) in out.iter_mut().enumerate() {
                v.push(output(&x, o));
            }
            x = disc.step(&x, &u);
        }
        let mut force = [0.0; 4];
        for (q, f) in force.iter_mut().enumerate() {
            *f = output(&x, 3 + q);
        }
        Ok(PositionStep {
            dof: DOFS[j].into(),
            setpoint: r,
            t_s: (0..=steps).map(|k| k as f64 * dt).collect(),
            final_value: out[j][steps],
            response: out,
            final_force_n: force,
        })
    }

    /// Cross-coupling numbers and RMS motions.
    pub fn coupling(&self, spec: &DampingSpec, spectra: &Spectra) -> Result<Coupling> {
        let gs = spec.quadrants.sensor_gain;
        let ga = spec.quadrants.actuator_gain;
        let g = self.geometry();
        let e = self.sensing_matrix()?;
        let d = self.quadrants.drive_matrix()?;
        let mut sm = [[0.0; 3]; 3];
        let mut am = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                sm[r][c] = (0..4).map(|q| e[r][q] * gs[q] * g[q][c]).sum();
                am[r][c] = (0..4).map(|q| g[q][r] * ga[q] * d[q][c]).sum();
            }
        }
        let ideal = self.closed_loop(1.0, &[1.0; 4], &[1.0; 4])?;
        let mism = self.closed_loop(1.0, &gs, &ga)?;
        let f_x = self.modes.iter().find(|m| m.1 == "L").map_or(1.0, |m| m.0);
        let leak = |lti: &Lti| -> Result<[f64; 2]> {
            let mut asd = [Vec::new(), Vec::new()];
            let all = lti.responses(&spectra.freq_hz)?;
            for (&f, r) in spectra.freq_hz.iter().zip(&all) {
                let g = self.ground_asd(&spec.noise, 0, f);
                asd[0].push(r[1][0].norm() * g);
                asd[1].push(r[2][0].norm() * g);
            }
            let mut o = [0.0; 2];
            for k in 0..2 {
                let c = cumulative_rms(&spectra.freq_hz, &asd[k])
                    .map_err(|e| ElectrostaticError::Solver(e.to_string()))?;
                o[k] = c
                    .first()
                    .copied()
                    .unwrap_or(0.0)
                    .max(c.last().copied().unwrap_or(0.0));
            }
            Ok(o)
        };
        let z2: f64 = g.iter().map(|r| r[1] * r[1]).sum();
        let y2: f64 = g.iter().map(|r| r[2] * r[2]).sum();
        let rms = |s: &[Vec<f64>; 3]| -> Result<[f64; 3]> {
            let mut o = [0.0; 3];
            for j in 0..3 {
                let c = cumulative_rms(&spectra.freq_hz, &s[j])
                    .map_err(|e| ElectrostaticError::Solver(e.to_string()))?;
                o[j] = c
                    .first()
                    .copied()
                    .unwrap_or(0.0)
                    .max(c.last().copied().unwrap_or(0.0));
            }
            Ok(o)
        };
        Ok(Coupling {
            sensor_gain: gs,
            actuator_gain: ga,
            sensing_matrix: sm,
            pitch_per_x_first_order_rad_per_m: g
                .iter()
                .zip(gs)
                .map(|(r, s)| (s - 1.0) * r[1])
                .sum::<f64>()
                / z2,
            yaw_per_x_first_order_rad_per_m: g
                .iter()
                .zip(gs)
                .map(|(r, s)| (s - 1.0) * r[2])
                .sum::<f64>()
                / y2,
            actuation_matrix: am,
            rms_open: rms(&spectra.open)?,
            rms_ideal: rms(&spectra.closed)?,
            rms_mismatched: rms(&spectra.closed_mismatched)?,
            quadrant_force_rms_n: {
                let mut o = [0.0; 4];
                for q in 0..4 {
                    let c = cumulative_rms(&spectra.freq_hz, &spectra.quadrant_force[q])
                        .map_err(|e| ElectrostaticError::Solver(e.to_string()))?;
                    o[q] = c
                        .first()
                        .copied()
                        .unwrap_or(0.0)
                        .max(c.last().copied().unwrap_or(0.0));
                }
                o
            },
            leak_from_x_ideal: leak(&ideal)?,
            leak_from_x_mismatched: leak(&mism)?,
            leak_ratio_at_x_mode_rad_per_m: {
                let r = mism.response(f_x)?;
                [(r[1][0] / r[0][0]).norm(), (r[2][0] / r[0][0]).norm()]
            },
        })
    }

    /// The spectrum grid: log-spaced points plus a fine cluster around each
    /// open-loop mode (so lightly damped peaks are resolved).
    pub fn grid(&self, spec: &GridSpec) -> Vec<f64> {
        let (f0, f1) = (spec.fmin.si, spec.fmax.si);
        let n = spec.points;
        let mut f: Vec<f64> = (0..n)
            .map(|k| f0 * (f1 / f0).powf(k as f64 / (n - 1) as f64))
            .collect();
        for (fm, _) in &self.modes {
            let bw = fm / self.plant_q;
            for k in -20..=20 {
                let v = fm + 0.25 * bw * k as f64;
                if v > f0 && v < f1 {
                    f.push(v);
                }
            }
        }
        f.sort_by(f64::total_cmp);
        f.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
        f
    }

    /// The full analysis of a damping description.
    pub fn analyse(&self, spec: &DampingSpec) -> Result<DampingReport> {
        let gs = spec.quadrants.sensor_gain;
        let ga = spec.quadrants.actuator_gain;
        // The parts are independent: computed in parallel, each with the
        // same arithmetic as alone (the numbers do not depend on the thread
        // count); errors are reported in the order of the parts.
        let freq = self.grid(&spec.spectrum);
        let offsets: Vec<(usize, f64)> = [
            spec.time.offset_l.si,
            spec.time.offset_p,
            spec.time.offset_y,
        ]
        .into_iter()
        .enumerate()
        .filter(|(_, x0)| *x0 != 0.0)
        .collect();
        let setpoints: Vec<(usize, f64)> = [
            spec.time.setpoint_l.map(|v| v.si),
            spec.time.setpoint_p,
            spec.time.setpoint_y,
        ]
        .into_iter()
        .enumerate()
        .filter_map(|(j, r)| r.filter(|r| *r != 0.0).map(|r| (j, r)))
        .collect();
        let ((modes, eigs, margins), (spectra_coupling, (decays, steps))) = rayon::join(
            || {
                (
                    self.mode_q(&gs, &ga, 200),
                    self.closed_loop(1.0, &gs, &ga).and_then(|l| {
                        l.a.eigenvalues()
                            .map_err(|e| ElectrostaticError::Solver(e.to_string()))
                    }),
                    self.margins(&freq),
                )
            },
            || {
                rayon::join(
                    || {
                        self.spectra(spec, &freq).and_then(|s| {
                            let c = self.coupling(spec, &s)?;
                            Ok((s, c))
                        })
                    },
                    || {
                        rayon::join(
                            || {
                                offsets
                                    .par_iter()
                                    .map(|&(j, x0)| self.decay(spec, j, x0))
                                    .collect::<Vec<_>>()
                            },
                            || {
                                setpoints
                                    .par_iter()
                                    .map(|&(j, r)| self.position_step(spec, j, r))
                                    .collect::<Vec<_>>()
                            },
                        )
                    },
                )
            },
        );
        let modes = modes?;
        let eigs = eigs?;
        let max_re = eigs.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        let margins = margins?;
        let (spectra, coupling) = spectra_coupling?;
        let decays = decays.into_iter().collect::<Result<Vec<_>>>()?;
        let steps = steps.into_iter().collect::<Result<Vec<_>>>()?;
        Ok(DampingReport {
            name: spec.name.clone(),
            modes,
            stable: max_re < 0.0,
            max_real_part: max_re,
            margins,
            coupling,
            sensor_noise_m_per_rthz: self.voltage_noise / self.sensitivity,
            sensor_sensitivity_v_per_m: self.sensitivity,
            cage: self
                .cage
                .as_ref()
                .map_or_else(|| "ground".to_string(), |c| c.name.clone()),
            spectra,
            decays,
            steps,
        })
    }
}

/// Match each previous pole to the nearest unused next pole (greedy, in
/// order of distance).
fn match_nearest(prev: &[C64], next: &[C64]) -> Vec<C64> {
    let n = prev.len();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(n * n);
    for (i, p) in prev.iter().enumerate() {
        for (j, q) in next.iter().enumerate() {
            pairs.push(((p - q).norm(), i, j));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = vec![C64::new(f64::NAN, 0.0); n];
    let (mut used_i, mut used_j) = (vec![false; n], vec![false; next.len()]);
    for (_, i, j) in pairs {
        if !used_i[i] && !used_j[j] {
            used_i[i] = true;
            used_j[j] = true;
            out[i] = next[j];
        }
    }
    out
}

#[cfg(test)]
mod tests;
