//! The local-damping file (TOML) of `gwsus damping`: the quadrant
//! capacitive sensors, electrostatic actuators and PID loops of thesis
//! sec. 6.4 around a body of an assembly model (docs/electrostatic.md,
//! `examples/electrostatic/aigo_damping.toml`).
//!
//! ```toml
//! name = "AIGO dummy-mass local damping"
//! model = "../assembly/aigo.toml"
//! body = "tm"
//! [plant]
//! q = 100
//! [quadrants]
//! radius = "55 mm"
//! [sensor]
//! sensitivity = "8000 V/m"     # or the circuit: [sensor.lrc]
//! voltage_noise = 16e-6
//! [actuator]
//! bandwidth = "50 Hz"
//! [loop.L]
//! kd = 20
//! derivative_pole = "5 Hz"
//! # [noise], [spectrum], [time] ...
//! ```
//!
//! [`DampingFile`] is the schema (field names, defaults, units); [`parse`]
//! reads a file into the typed [`DampingSpec`] of
//! [`crate::study::damping`], which validates it when the
//! [`crate::study::damping::DampingSystem`] is built. The
//! `[sensor.lrc]` table is the one LRC-circuit schema of the model layer,
//! [`LrcSensorSpec`], shared with the `[sensor]` table of the actuator
//! file ([`crate::model::esd`]).
//!
//! The tables' serde names in "expected struct ..." errors are the typed
//! structs' (`Pid`, `PlantSpec`, ...), as before the schema moved here.

pub use super::esd::LrcSensorSpec;
use crate::electrostatic::{invalid, ElectrostaticError};
use crate::study::damping::{
    ActuatorSpec, DampingSpec, GridSpec, Loops, NoiseSpec, Pid, PlantSpec, QuadrantSpec,
    SensorSpec, TimeSpec, VoltPerMetre,
};
use crate::units::{Frequency, Length, Time};
use serde::Deserialize;

/// `[loop.L]`, `[loop.P]`, `[loop.Y]`: a PID filter with a derivative
/// roll-off and an optional low-pass ([`Pid`]).
///
/// Units: for L, `kp` N/m, `kd` N s/m, `ki` N/(m s); for P and Y, N m/rad,
/// N m s/rad, N m/(rad s).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct Pid")]
pub struct PidTable {
    /// Proportional gain (default 0).
    #[serde(default)]
    pub kp: f64,
    /// Integral gain (default 0: none; the thesis used none, sec. 6.4.3).
    #[serde(default)]
    pub ki: f64,
    /// Derivative gain (default 0).
    #[serde(default)]
    pub kd: f64,
    /// Corner of the derivative roll-off `1 / (1 + s / w_d)`.
    pub derivative_pole: Frequency,
    /// Corner of an optional Butterworth low-pass.
    #[serde(default)]
    pub lowpass: Option<Frequency>,
    /// Order of the low-pass (default 2), 1 to 40.
    #[serde(
        default = "two",
        deserialize_with = "crate::model::de::count::range::<1, 40, _>"
    )]
    pub lowpass_order: usize,
}

fn two() -> usize {
    2
}

impl From<PidTable> for Pid {
    fn from(t: PidTable) -> Pid {
        Pid {
            kp: t.kp,
            ki: t.ki,
            kd: t.kd,
            derivative_pole: t.derivative_pole,
            lowpass: t.lowpass,
            lowpass_order: t.lowpass_order,
        }
    }
}

/// `[plant]`: the mechanical plant around the loops ([`PlantSpec`]).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct PlantSpec")]
pub struct PlantTable {
    /// Quality factor of every mode without control (viscous modal
    /// damping). An assumption: the thesis tested in air and gives no Q.
    pub q: f64,
}

/// `[quadrants]`: quadrant layout and per-quadrant gain errors
/// ([`QuadrantSpec`]).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct QuadrantSpec")]
pub struct QuadrantTable {
    /// Radius of the quadrant force and sensing centres, on the diagonals.
    pub radius: Length,
    /// Relative sensitivity of each quadrant sensor (default 1 = nominal);
    /// order (+y +z), (-y +z), (-y -z), (+y -z).
    #[serde(default = "ones", deserialize_with = "crate::model::de::exact::array")]
    pub sensor_gain: [f64; 4],
    /// Relative force per command of each quadrant actuator (default 1).
    #[serde(default = "ones", deserialize_with = "crate::model::de::exact::array")]
    pub actuator_gain: [f64; 4],
}

fn ones() -> [f64; 4] {
    [1.0; 4]
}

/// `[sensor]`: the capacitive sensor (sec. 6.3.1, 6.3.3), [`SensorSpec`]:
/// give exactly one of `sensitivity` (a calibration) and `[sensor.lrc]`
/// (the circuit, from which the sensitivity is computed).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct SensorSpec")]
pub struct SensorTable {
    /// Nominal sensitivity, V/m (the thesis calibrates 8000-20000 V/m).
    #[serde(default)]
    pub sensitivity: Option<VoltPerMetre>,
    /// The LRC circuit of sec. 6.3.1 at its operating gap.
    #[serde(default)]
    pub lrc: Option<LrcSensorSpec>,
    /// Output voltage noise of each quadrant, V/sqrt(Hz), white.
    pub voltage_noise: f64,
}

/// `[actuator]`: the electrostatic actuator chain ([`ActuatorSpec`]).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct ActuatorSpec")]
pub struct ActuatorTable {
    /// Bandwidth of the high-voltage drive (first-order lag).
    pub bandwidth: Frequency,
}

/// `[noise]`: the disturbance driving the spectra ([`NoiseSpec`]).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct NoiseSpec")]
pub struct NoiseTable {
    /// Ground translation as a multiple of the urban seismic spectrum.
    pub seismic_scale: f64,
    /// Ground rotation in rad/sqrt(Hz) taken as translation / lever.
    pub rotation_lever: Length,
    /// With a cage body only: a white force on it, N/sqrt(Hz).
    #[serde(default)]
    pub cage_force: Option<f64>,
    /// With a cage body only: a white torque on it, N m/sqrt(Hz).
    #[serde(default)]
    pub cage_torque: Option<f64>,
}

/// `[spectrum]`: frequency grid of the spectra ([`GridSpec`]).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct GridSpec")]
pub struct GridTable {
    /// Lowest frequency.
    pub fmin: Frequency,
    /// Highest frequency.
    pub fmax: Frequency,
    /// Number of log-spaced points, 2 to 100000.
    #[serde(deserialize_with = "crate::model::de::count::range::<2, 100000, _>")]
    pub points: usize,
}

/// `[time]`: initial-offset decays and set-point steps ([`TimeSpec`]).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct TimeSpec")]
pub struct TimeTable {
    /// Time step.
    pub step: Time,
    /// Duration.
    pub duration: Time,
    /// Initial x offset of the body.
    pub offset_l: Length,
    /// Initial pitch, rad.
    pub offset_p: f64,
    /// Initial yaw, rad.
    pub offset_y: f64,
    /// Set-point step of x (absent: none).
    #[serde(default)]
    pub setpoint_l: Option<Length>,
    /// Set-point step of pitch, rad.
    #[serde(default)]
    pub setpoint_p: Option<f64>,
    /// Set-point step of yaw, rad.
    #[serde(default)]
    pub setpoint_y: Option<f64>,
}

/// `[loop]`: the PID loops `L`, `P`, `Y`; an absent loop stays open
/// ([`Loops`]).
#[derive(Clone, Debug, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields, expecting = "struct Loops")]
pub struct LoopsTable {
    /// x (longitudinal).
    #[serde(rename = "L", default)]
    pub l: Option<PidTable>,
    /// Pitch.
    #[serde(rename = "P", default)]
    pub p: Option<PidTable>,
    /// Yaw.
    #[serde(rename = "Y", default)]
    pub y: Option<PidTable>,
}

/// A local-damping file: the schema of [`DampingSpec`].
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct DampingSpec")]
pub struct DampingFile {
    /// Name.
    pub name: String,
    /// Assembly model file, relative to this file (read by the caller).
    pub model: String,
    /// The damped body.
    pub body: String,
    /// The body the quadrant plate is fixed to (absent or `"ground"`: the
    /// ground of the model).
    #[serde(default)]
    pub cage: Option<String>,
    /// Plant damping.
    pub plant: PlantTable,
    /// Quadrants.
    pub quadrants: QuadrantTable,
    /// Sensor.
    pub sensor: SensorTable,
    /// Actuator.
    pub actuator: ActuatorTable,
    /// PID loops.
    #[serde(rename = "loop", default)]
    pub loops: LoopsTable,
    /// Disturbances.
    pub noise: NoiseTable,
    /// Spectrum grid.
    pub spectrum: GridTable,
    /// Time responses.
    pub time: TimeTable,
}

/// Read the TOML text of a damping file into the typed [`DampingSpec`]
/// ([`DampingFile::parse`], then [`DampingFile::into_spec`]).
pub fn parse(text: &str) -> Result<DampingSpec, ElectrostaticError> {
    DampingFile::parse(text)?.into_spec()
}

impl DampingFile {
    /// Parse the TOML text of a damping file (the TOML reader's error, with
    /// line and field, as `damping file = TOML: ...`).
    pub fn parse(text: &str) -> Result<DampingFile, ElectrostaticError> {
        toml::from_str(text).map_err(|e| invalid("damping file", "TOML", &e.to_string()))
    }

    /// The typed description. Fails only on a `[sensor.lrc]` table that
    /// is not a damping file's ([`LrcSensorSpec::damping_circuit`]); the
    /// values are checked when the damping system is built.
    pub fn into_spec(self) -> Result<DampingSpec, ElectrostaticError> {
        let lrc = match self.sensor.lrc {
            Some(l) => Some(l.damping_circuit("sensor.lrc")?),
            None => None,
        };
        Ok(DampingSpec {
            name: self.name,
            model: self.model,
            body: self.body,
            cage: self.cage,
            plant: PlantSpec { q: self.plant.q },
            quadrants: QuadrantSpec {
                radius: self.quadrants.radius,
                sensor_gain: self.quadrants.sensor_gain,
                actuator_gain: self.quadrants.actuator_gain,
            },
            sensor: SensorSpec {
                sensitivity: self.sensor.sensitivity,
                lrc,
                voltage_noise: self.sensor.voltage_noise,
            },
            actuator: ActuatorSpec {
                bandwidth: self.actuator.bandwidth,
            },
            loops: Loops {
                l: self.loops.l.map(Pid::from),
                p: self.loops.p.map(Pid::from),
                y: self.loops.y.map(Pid::from),
            },
            noise: NoiseSpec {
                seismic_scale: self.noise.seismic_scale,
                rotation_lever: self.noise.rotation_lever,
                cage_force: self.noise.cage_force,
                cage_torque: self.noise.cage_torque,
            },
            spectrum: GridSpec {
                fmin: self.spectrum.fmin,
                fmax: self.spectrum.fmax,
                points: self.spectrum.points,
            },
            time: TimeSpec {
                step: self.time.step,
                duration: self.time.duration,
                offset_l: self.time.offset_l,
                offset_p: self.time.offset_p,
                offset_y: self.time.offset_y,
                setpoint_l: self.time.setpoint_l,
                setpoint_p: self.time.setpoint_p,
                setpoint_y: self.time.setpoint_y,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::esd::EsdFile;

    const CM: &str =
        include_str!("../../../../examples/electrostatic/aigo_damping_control_mass.toml");
    const ESD: &str = include_str!("../../../../examples/electrostatic/aigo_actuator.toml");

    fn lrc_err(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    /// One schema for one circuit (duplicates D4): the actuator file's
    /// `[sensor]` and the damping file's `[sensor.lrc]` of the examples
    /// describe the same circuit (3 mH, 250 ohm, 5.4 Mohm, 2.5 V, 0.1) and
    /// the same C(x) (25 pF, -6e-10 F/m at 3 mm), read through the one
    /// type, and `gwsus esd`'s sensitivity at the operating gap equals the
    /// damping loop's: the same LrcSensor at the same gap and pump, so to
    /// 1e-12 (rounding only).
    #[test]
    fn the_two_files_read_one_lrc_schema_to_the_same_circuit() {
        let d = parse(CM).unwrap().sensor.lrc.unwrap();
        let e = EsdFile::parse(ESD).unwrap();
        let s = e.sensor.as_ref().unwrap();
        assert_eq!(d.circuit(), s.circuit());
        let r = e.evaluate("esd", None, &|_| ()).unwrap();
        let at_op = r.sensor.unwrap().sensitivity_at_operating_gap_v_per_m.abs();
        let want = d.sensitivity().unwrap();
        assert!((at_op - want).abs() <= 1e-12 * want, "{at_op} vs {want}");
    }

    /// Either pump spelling in either file: `pump_frequency = F` is
    /// `pump_frequencies = [F]` (equal typed spec, equal report); both, or
    /// several pumps for the damping loop, are errors naming the field.
    #[test]
    fn the_pump_is_spelt_either_way_in_both_files() {
        let one = CM.replace(
            "dcdx = \"-6e-10 F/m\"",
            "dcdx = \"-6e-10 F/m\"\npump_frequency = \"580 kHz\"",
        );
        let list = CM.replace(
            "dcdx = \"-6e-10 F/m\"",
            "dcdx = \"-6e-10 F/m\"\npump_frequencies = [\"580 kHz\"]",
        );
        assert_ne!(one, CM);
        assert_eq!(parse(&one).unwrap(), parse(&list).unwrap());
        let both = one.replace(
            "pump_frequency = \"580 kHz\"",
            "pump_frequency = \"580 kHz\"\npump_frequencies = [\"580 kHz\"]",
        );
        assert!(lrc_err(&both).contains("sensor.lrc.pump_frequency"));
        let two = list.replace("[\"580 kHz\"]", "[\"580 kHz\", \"600 kHz\"]");
        assert!(lrc_err(&two).contains("sensor.lrc.pump_frequencies"));

        let run = |t: &str| {
            let r = EsdFile::parse(t).unwrap().evaluate("esd", None, &|_| ());
            serde_json::to_string(&r.unwrap()).unwrap()
        };
        let gaps = "gaps = [\"2.5 mm\", \"3 mm\", \"3.5 mm\"]";
        assert!(ESD.contains(gaps));
        let one = ESD.replace(gaps, &format!("{gaps}\npump_frequency = \"580 kHz\""));
        let list = ESD.replace(gaps, &format!("{gaps}\npump_frequencies = [\"580 kHz\"]"));
        assert_eq!(run(&one), run(&list));
        assert_ne!(run(&one), run(ESD));
    }

    /// Each file refuses the other's form of the table, naming the field:
    /// the damping circuit needs its operating point and takes no report
    /// gaps; the actuator file takes C(x) from `[capacitance]`.
    #[test]
    fn each_file_refuses_the_other_files_lrc_fields() {
        let e = lrc_err(&CM.replace("gap = \"3 mm\"", "gaps = [\"3 mm\"]"));
        assert!(e.contains("sensor.lrc.gaps"), "{e}");
        let e = lrc_err(&CM.replace("dcdx = \"-6e-10 F/m\"", ""));
        assert!(
            e.contains("sensor.lrc.dcdx") && e.contains("missing field"),
            "{e}"
        );
        let e = lrc_err(&CM.replace(
            "dcdx = \"-6e-10 F/m\"",
            "dcdx = \"-6e-10 F/m\"\nvoltage_noise = 1e-6",
        ));
        assert!(e.contains("sensor.lrc.voltage_noise"), "{e}");
        let gaps = "gaps = [\"2.5 mm\", \"3 mm\", \"3.5 mm\"]";
        let e = EsdFile::parse(&ESD.replace(gaps, &format!("{gaps}\ncapacitance = \"25 pF\"")))
            .unwrap_err()
            .to_string();
        assert!(e.contains("sensor.capacitance"), "{e}");
        let e = EsdFile::parse(&ESD.replace(gaps, ""))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("sensor.gaps") && e.contains("missing field"),
            "{e}"
        );
    }
}
