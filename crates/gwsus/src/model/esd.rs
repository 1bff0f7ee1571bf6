//! The actuator file (TOML) of `gwsus esd`: the electrostatic actuator and
//! capacitive sensor of thesis ch. 6 from a capacitance model, an operating
//! gap and the drive voltages (docs/electrostatic.md).
//!
//! ```toml
//! name = "AIGO quadrant actuator at 3 mm"
//! [capacitance.gradient]     # or parallel_plate, table, field
//! x0 = "3 mm"
//! c0 = "25 pF"
//! dcdx = "-6e-10 F/m"
//! [operating]
//! gap = "3 mm"
//! [drive]
//! bias = "500 V"
//! signal = "220 V"
//! [quadrants]
//! radius = "55 mm"
//! ```
//!
//! Optional tables: `[pendulum]` (mass, frequency, actuator_mass),
//! `[damping]` (resistance, actuators; needs `[pendulum]`),
//! `[pitch_coupling]` and `[sensor]`. [`EsdFile::evaluate`] computes the
//! typed [`EsdReport`]; the CLI only prints it. The frame: x along the
//! beam, the actuator pushes the test mass along +x away from the
//! electrodes; pitch about y, yaw about z.

use super::field::{FieldFile, FieldFileError};
use crate::electrostatic::actuator::{
    self, BiasDrive, CapacitanceModel, PitchCoupling, Quadrants, ResistiveDamping,
};
use crate::electrostatic::geometry::{check_distances, distance_sweep};
use crate::electrostatic::sensor::{displacement_noise, LrcSensor};
use crate::electrostatic::{invalid, positive, ElectrostaticError};
use crate::study::damping::LrcSpec as DampingLrc;
use crate::units::{
    Angle, Area, Capacitance, Frequency, Inductance, Inertia, Length, Mass, Resistance, Voltage,
};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Errors of an actuator file. Each names the field at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EsdFileError {
    /// The file does not parse.
    #[error("{0}")]
    Parse(#[from] toml::de::Error),
    /// A value is out of range or the models reject it.
    #[error("{0}")]
    Invalid(#[from] ElectrostaticError),
    /// Tables that need each other, or a choice made twice.
    #[error("{field}: {reason}")]
    Field {
        /// The table or field at fault.
        field: String,
        /// What is wrong and what would be valid.
        reason: String,
    },
    /// The field file of `[capacitance.field]` cannot be read or solved.
    #[error("capacitance.field.file = {file:?}: {reason}")]
    FieldFile {
        /// The file as written.
        file: PathBuf,
        /// Why it failed (the field file's own error).
        reason: String,
    },
}

/// A capacitance gradient, F/m (defined with the other units).
pub use crate::units::{CapPerLength, CapPerLengthDim};

/// `[capacitance.*]`: how C(x) is known.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum CapacitanceSpec {
    /// C = eps0 A / (x + offset) + stray.
    ParallelPlate {
        /// Plate area.
        area: Area,
        /// Gap offset.
        #[serde(default)]
        offset: Option<Length>,
        /// Stray capacitance.
        #[serde(default)]
        stray: Option<Capacitance>,
    },
    /// A table C(gap), interpolated.
    Table {
        /// Gaps, increasing.
        gap: Vec<Length>,
        /// Capacitances.
        capacitance: Vec<Capacitance>,
    },
    /// C = c0 + dcdx (x - x0).
    Gradient {
        /// Reference gap.
        x0: Length,
        /// Capacitance at x0.
        c0: Capacitance,
        /// dC/dx.
        dcdx: CapPerLength,
    },
    /// A field-problem file (relative to this file) and the gaps to solve.
    Field {
        /// The field file.
        file: PathBuf,
        /// The gaps of the table.
        gaps: Vec<Length>,
    },
}

/// `[drive]`: bias and signal voltages.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSpec {
    /// Bias voltage.
    pub bias: Voltage,
    /// Signal amplitude about the bias.
    pub signal: Voltage,
}

/// `[quadrants]`: four actuators, by radius on the diagonals or by
/// position (y, z).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuadrantSpec {
    /// Radius of the diagonal layout.
    pub radius: Option<Length>,
    /// Four positions `[[y, z], ...]`.
    #[serde(default, deserialize_with = "crate::model::de::exact::option_vec")]
    pub positions: Option<Vec<[Length; 2]>>,
}

/// `[pendulum]`: the longitudinal pendulum the actuator acts on.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PendulumSpec {
    /// Test-mass mass.
    pub mass: Mass,
    /// Pendulum frequency.
    pub frequency: Frequency,
    /// Mass carrying the electrodes (default: fixed to the ground).
    pub actuator_mass: Option<Mass>,
}

/// `[damping]`: resistive (eddy) damping through the bias resistors.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingSpec {
    /// Series resistance per actuator.
    pub resistance: Resistance,
    /// Number of actuators (default 4).
    #[serde(default = "four")]
    pub actuators: f64,
}

fn four() -> f64 {
    4.0
}

/// `[pitch_coupling]`: force limit from a pitch budget (thesis ch. 6).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PitchSpec {
    /// Pitch moment of inertia.
    pub inertia: Inertia,
    /// Pitch frequency.
    pub frequency: Frequency,
    /// Lever arm of an off-centre force.
    pub arm: Length,
    /// Pitch budget.
    pub budget: Angle,
    /// Frequencies at which to give the largest force.
    pub frequencies: Vec<Frequency>,
}

/// The one schema of the LRC capacitive-sensor circuit of thesis sec. 6.3.1
/// (fig. 6.7, [`LrcSensor`]) in the model layer: the `[sensor]` table of the
/// actuator file and the `[sensor.lrc]` table of the damping file
/// ([`crate::model::damping`]).
///
/// Both files give the circuit (`inductance` to `gain`). Then:
///
/// - the damping file gives its operating point: `gap`, `capacitance` and
///   `dcdx` (the gradient model `C(x) = capacitance + dcdx (x - gap)`) and
///   optionally `pump_frequency` (absent: the resonance at `gap`);
///   [`LrcSensorSpec::damping_circuit`];
/// - the actuator file takes C(x) from `[capacitance]` and the operating gap
///   from `[operating]`, and gives the `gaps` to report at, optionally
///   `pump_frequencies` (absent: resonance at the operating gap) and
///   `voltage_noise`; [`LrcSensorSpec::esd_points`].
///
/// A field of the other file's form is an error naming it. The pump is
/// spelt either way in both files: `pump_frequency = "600 kHz"` is
/// `pump_frequencies = ["600 kHz"]` (the damping loop takes exactly one).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LrcSensorSpec {
    /// Coil inductance (3, 2, 1 or 0.5 mH in the thesis, sec. 6.4.1).
    pub inductance: Inductance,
    /// Coil series (loss) resistance.
    pub series_resistance: Resistance,
    /// Parallel load at the electrode node (the 5.4 Mohm coupling
    /// resistor; absent: open).
    #[serde(default)]
    pub load_resistance: Option<Resistance>,
    /// Stray capacitance in parallel (absent: 0).
    #[serde(default)]
    pub stray_capacitance: Option<Capacitance>,
    /// Pump amplitude, peak (5 Vpp: 2.5 V).
    pub pump_amplitude: Voltage,
    /// Mixer scale, 1/V (default 0.1: the MPY634, XY/10 V).
    #[serde(default = "mixer")]
    pub mixer_scale: f64,
    /// Gain after the mixer (default 1).
    #[serde(default = "unity")]
    pub gain: f64,
    /// Damping file: the operating gap between electrode and test mass.
    #[serde(default)]
    pub gap: Option<Length>,
    /// Damping file: the quadrant capacitance at `gap` (20-30 pF, fig. 6.6).
    #[serde(default)]
    pub capacitance: Option<Capacitance>,
    /// Damping file: dC/dx at `gap` (-6e-10 F/m at 3 mm, sec. 6.3.4).
    #[serde(default)]
    pub dcdx: Option<CapPerLength>,
    /// The pump frequency (damping file; in the actuator file the same as
    /// a one-entry `pump_frequencies`).
    #[serde(default)]
    pub pump_frequency: Option<Frequency>,
    /// Actuator file: the gaps at which to report the sensitivity; the
    /// pump is tuned to resonance at `[operating] gap` unless
    /// `pump_frequencies` is given.
    #[serde(default)]
    pub gaps: Option<Vec<Length>>,
    /// Actuator file: the pump frequencies (a damping file may give one).
    #[serde(default)]
    pub pump_frequencies: Option<Vec<Frequency>>,
    /// Actuator file: the output voltage noise, V/sqrt(Hz) (plain number;
    /// the damping file gives it in `[sensor]`).
    #[serde(default)]
    pub voltage_noise: Option<f64>,
}

fn mixer() -> f64 {
    0.1
}
fn unity() -> f64 {
    1.0
}

impl LrcSensorSpec {
    /// The circuit (absent load: open; absent stray: 0).
    pub fn circuit(&self) -> LrcSensor {
        LrcSensor {
            inductance: self.inductance.si,
            series_resistance: self.series_resistance.si,
            load_resistance: self.load_resistance.map_or(f64::INFINITY, |v| v.si),
            stray_capacitance: self.stray_capacitance.map_or(0.0, |v| v.si),
            pump_amplitude: self.pump_amplitude.si,
            mixer_scale: self.mixer_scale,
            gain: self.gain,
        }
    }

    /// The one pump frequency given, either spelling (`table` names the
    /// table in errors).
    fn one_pump(&self, table: &str) -> Result<Option<Frequency>, ElectrostaticError> {
        match (&self.pump_frequency, &self.pump_frequencies) {
            (Some(_), Some(_)) => Err(invalid(
                &format!("{table}.pump_frequency"),
                "given with pump_frequencies",
                "give one of pump_frequency and pump_frequencies",
            )),
            (f, None) => Ok(*f),
            (None, Some(v)) if v.len() == 1 => Ok(Some(v[0])),
            (None, Some(v)) => Err(invalid(
                &format!("{table}.pump_frequencies"),
                format!("{} entries", v.len()),
                "the damping loop pumps at one frequency: give one (or pump_frequency)",
            )),
        }
    }

    /// The damping file's `[sensor.lrc]` (`table` is its path, for
    /// errors): the circuit at its operating gap, typed. `gap`,
    /// `capacitance` and `dcdx` are needed; the actuator file's `gaps` and
    /// `voltage_noise` are errors. The values are checked by
    /// [`DampingLrc::sensitivity`] when the damping system is built.
    pub fn damping_circuit(self, table: &str) -> Result<DampingLrc, ElectrostaticError> {
        if self.gaps.is_some() {
            return Err(invalid(
                &format!("{table}.gaps"),
                "given",
                "an actuator-file ([sensor]) field: the damping file's circuit works at one operating gap (gap)",
            ));
        }
        if let Some(v) = self.voltage_noise {
            return Err(invalid(
                &format!("{table}.voltage_noise"),
                v,
                "the damping file gives voltage_noise in [sensor], not in [sensor.lrc]",
            ));
        }
        let need = |name: &str, what: &str| {
            invalid(
                &format!("{table}.{name}"),
                "missing",
                &format!("missing field `{name}`: {what}"),
            )
        };
        let pump_frequency = self.one_pump(table)?;
        Ok(DampingLrc {
            inductance: self.inductance,
            series_resistance: self.series_resistance,
            load_resistance: self.load_resistance,
            stray_capacitance: self.stray_capacitance,
            pump_amplitude: self.pump_amplitude,
            mixer_scale: self.mixer_scale,
            gain: self.gain,
            gap: self
                .gap
                .ok_or_else(|| need("gap", "the operating gap, e.g. gap = \"3 mm\""))?,
            capacitance: self.capacitance.ok_or_else(|| {
                need(
                    "capacitance",
                    "the quadrant capacitance at the gap, e.g. capacitance = \"25 pF\"",
                )
            })?,
            dcdx: self
                .dcdx
                .ok_or_else(|| need("dcdx", "dC/dx at the gap, e.g. dcdx = \"-6e-10 F/m\""))?,
            pump_frequency,
        })
    }

    /// The actuator file's `[sensor]`: the gaps to report at and the pump
    /// frequencies (`None`: resonance at the operating gap). `gaps` is
    /// needed; the damping file's `gap`, `capacitance` and `dcdx` are
    /// errors (C(x) comes from `[capacitance]`, the gap from `[operating]`).
    pub fn esd_points(&self) -> Result<(&[Length], Option<Vec<Frequency>>), EsdFileError> {
        for (name, given, instead) in [
            ("gap", self.gap.is_some(), "[operating] gap"),
            ("capacitance", self.capacitance.is_some(), "[capacitance]"),
            ("dcdx", self.dcdx.is_some(), "[capacitance]"),
        ] {
            if given {
                return Err(EsdFileError::Field {
                    field: format!("sensor.{name}"),
                    reason: format!(
                        "a damping-file ([sensor.lrc]) field: the actuator file takes it from {instead}"
                    ),
                });
            }
        }
        let gaps = self.gaps.as_deref().ok_or_else(|| EsdFileError::Field {
            field: "sensor.gaps".into(),
            reason: "missing field `gaps`: the gaps at which to report the sensitivity, e.g. gaps = [\"3 mm\"]".into(),
        })?;
        let pumps = match (&self.pump_frequency, &self.pump_frequencies) {
            (Some(_), Some(_)) => {
                return Err(EsdFileError::Field {
                    field: "sensor.pump_frequency".into(),
                    reason: "give one of pump_frequency and pump_frequencies".into(),
                })
            }
            (Some(f), None) => Some(vec![*f]),
            (None, v) => v.clone(),
        };
        Ok((gaps, pumps))
    }
}

/// `[operating]`: the working gap.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Operating {
    /// Gap between electrodes and test mass.
    pub gap: Length,
}

/// An actuator file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EsdFile {
    /// Name of the design.
    pub name: Option<String>,
    /// The capacitance model.
    pub capacitance: CapacitanceSpec,
    /// The working gap.
    pub operating: Operating,
    /// Drive voltages.
    pub drive: DriveSpec,
    /// Four-quadrant layout.
    pub quadrants: Option<QuadrantSpec>,
    /// The pendulum.
    pub pendulum: Option<PendulumSpec>,
    /// Resistive damping.
    pub damping: Option<DampingSpec>,
    /// Pitch coupling.
    pub pitch_coupling: Option<PitchSpec>,
    /// The capacitive sensor ([`LrcSensorSpec`]).
    pub sensor: Option<LrcSensorSpec>,
}

/// The sensor's sensitivity at one gap and pump frequency.
#[derive(Debug, Clone, Copy, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Sensitivity {
    /// Gap, m.
    pub gap_m: f64,
    /// Pump frequency, Hz.
    pub pump_hz: f64,
    /// Output per displacement, V/m.
    pub v_per_m: f64,
}

/// The pendulum shifted by the electrostatic stiffness.
#[derive(Debug, Clone, Copy, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PendulumReport {
    /// The mechanical pendulum frequency, Hz.
    pub frequency_hz: f64,
    /// Electrostatic stiffness of all actuators, N/m.
    pub electrostatic_stiffness_total_n_per_m: f64,
    /// The frequency with it (none if the total stiffness is negative
    /// beyond the pendulum's), Hz.
    pub shifted_frequency_hz: Option<f64>,
}

/// Resistive damping of the pendulum (thesis eq. 6.1).
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct DampingReport {
    /// Q from the real dC/dx.
    pub q: f64,
    /// Damping coefficient, N s/m.
    pub damping_coefficient_n_s_per_m: f64,
    /// Q assuming dC/dx = -C/d.
    pub q_parallel_plate: f64,
    /// Eq. 6.1 as printed (not dimensionless; with an actuator mass only).
    pub q_eq61_as_printed: Option<f64>,
    /// What the three mean.
    pub note: &'static str,
}

/// The force limit from the pitch budget.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PitchReport {
    /// Pitch stiffness, N m/rad.
    pub stiffness_n_m_per_rad: f64,
    /// The budget, rad.
    pub budget_rad: f64,
    /// The frequencies of `max_force_n`, Hz.
    pub frequency_hz: Vec<f64>,
    /// Largest force at each frequency, N (a column array, one entry per
    /// frequency).
    pub max_force_n: Vec<f64>,
}

/// The capacitive sensor.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SensorReport {
    /// LRC resonance at the operating gap, Hz.
    pub resonance_hz: f64,
    /// Its quality factor.
    pub quality_factor: f64,
    /// Sensitivity at the operating gap, pump on resonance, V/m.
    pub sensitivity_at_operating_gap_v_per_m: f64,
    /// Sensitivities at the requested gaps and pumps.
    pub sensitivity_v_per_m: Vec<Sensitivity>,
    /// Displacement noise from `voltage_noise`, m/sqrt(Hz).
    pub displacement_noise_m_per_rthz: Option<f64>,
}

/// What `gwsus esd` reports (JSON keys stable, docs/conventions.md).
#[derive(Debug, Clone, Serialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct EsdReport {
    /// The design's name.
    pub name: String,
    /// Operating gap, m.
    pub gap_m: f64,
    /// C at the gap, F.
    pub capacitance_f: f64,
    /// dC/dx, F/m.
    pub dcdx_f_per_m: f64,
    /// d2C/dx2, F/m^2.
    pub d2cdx2_f_per_m2: f64,
    /// Force at the bias alone (per actuator, +x away from the
    /// electrodes), N.
    pub force_at_bias_n: f64,
    /// Lowest and highest voltage, V.
    pub voltage_range_v: [f64; 2],
    /// Force at the two voltages and the range between, N.
    pub force_range_n: [f64; 3],
    /// Small-signal force per volt, N/V.
    pub force_per_volt_n_per_v: f64,
    /// Electrostatic stiffness per actuator, N/m.
    pub stiffness_n_per_m: f64,
    /// Rows F_x, tau_pitch, tau_yaw; columns quadrants.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub actuation_matrix: Option<[[f64; 4]; 3]>,
    /// Rows quadrants; columns F_x, tau_pitch, tau_yaw.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drive_matrix: Option<[[f64; 3]; 4]>,
    /// `[pendulum]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pendulum: Option<PendulumReport>,
    /// `[damping]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping: Option<DampingReport>,
    /// `[pitch_coupling]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pitch_coupling: Option<PitchReport>,
    /// `[sensor]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensor: Option<SensorReport>,
}

fn need(field: &str, v: f64, ok: bool, reason: &str) -> Result<f64, EsdFileError> {
    if v.is_finite() && ok {
        Ok(v)
    } else {
        Err(invalid(field, v, reason).into())
    }
}

impl EsdFile {
    /// Parse an actuator file.
    pub fn parse(text: &str) -> Result<Self, EsdFileError> {
        let f: EsdFile = toml::from_str(text)?;
        if let Some(s) = &f.sensor {
            s.esd_points()?;
        }
        Ok(f)
    }

    /// The field file of `[capacitance.field]`, if any (relative to the
    /// actuator file), for the caller to read.
    pub fn field_file(&self) -> Option<&Path> {
        match &self.capacitance {
            CapacitanceSpec::Field { file, .. } => Some(file),
            _ => None,
        }
    }

    /// The number of field solves [`EsdFile::evaluate`] does.
    pub fn solve_count(&self) -> usize {
        match &self.capacitance {
            CapacitanceSpec::Field { gaps, .. } => gaps.len(),
            _ => 0,
        }
    }

    /// The capacitance model; a `[capacitance.field]` table is solved at
    /// its gaps from `field_text`, the field file's text (read by the
    /// caller relative to this file).
    pub fn capacitance_model(
        &self,
        field_text: Option<&str>,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<CapacitanceModel, EsdFileError> {
        let model = match &self.capacitance {
            CapacitanceSpec::ParallelPlate {
                area,
                offset,
                stray,
            } => CapacitanceModel::ParallelPlate {
                area: area.si,
                offset: offset.map_or(0.0, |o| o.si),
                stray: stray.map_or(0.0, |s| s.si),
            },
            CapacitanceSpec::Table { gap, capacitance } => CapacitanceModel::Table {
                gap: gap.iter().map(|g| g.si).collect(),
                capacitance: capacitance.iter().map(|c| c.si).collect(),
                slope: None,
            },
            CapacitanceSpec::Gradient { x0, c0, dcdx } => CapacitanceModel::Gradient {
                x0: x0.si,
                c0: c0.si,
                dcdx: dcdx.si,
            },
            CapacitanceSpec::Field { file, gaps } => {
                let fail = |reason: String| EsdFileError::FieldFile {
                    file: file.clone(),
                    reason,
                };
                let text = field_text.ok_or_else(|| fail("not read".into()))?;
                let ff = FieldFile::parse(text).map_err(|e| fail(e.to_string()))?;
                let p = ff.problem();
                let mesh = ff.mesh();
                // C and the virtual-work dC/dx = 2 F / V^2 of each solve:
                // the table's dC/dx at a gap is the field solver's own
                // (`gwsus field` prints the same number; issue 12 item 9)
                let solve = || -> Result<(Vec<f64>, Option<Vec<f64>>), FieldFileError> {
                    // only the gaps solved here: the field file's own
                    // studies are not run, so not checked
                    let ds: Vec<f64> = gaps.iter().map(|g| g.si).collect();
                    for (i, &d) in ds.iter().enumerate() {
                        positive(&format!("capacitance.field.gaps[{i}]"), d)?;
                    }
                    p.validate()?;
                    check_distances(&p, &mesh, &ds, "capacitance.field.gaps")?;
                    let rs = distance_sweep(&p, &mesh, &ds, |_, _| progress(1))?;
                    let v2 = p.voltage.si.powi(2);
                    let slope = rs
                        .iter()
                        .map(|r| r.force.map(|f| 2.0 * f / v2))
                        .collect::<Option<Vec<f64>>>();
                    Ok((rs.iter().map(|r| r.capacitance).collect(), slope))
                };
                let (capacitance, slope) = solve().map_err(|e| fail(e.to_string()))?;
                CapacitanceModel::Table {
                    gap: gaps.iter().map(|g| g.si).collect(),
                    capacitance,
                    slope,
                }
            }
        };
        model.validate()?;
        Ok(model)
    }

    /// Compute the report (thesis ch. 6): force, range, stiffness at the
    /// operating gap, and each optional table. `name` is used when the
    /// file has none; `field_text` as in [`EsdFile::capacitance_model`].
    pub fn evaluate(
        &self,
        name: &str,
        field_text: Option<&str>,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<EsdReport, EsdFileError> {
        let x = need(
            "operating.gap",
            self.operating.gap.si,
            self.operating.gap.si > 0.0,
            "must be > 0",
        )?;
        let bias = need("drive.bias", self.drive.bias.si, true, "must be finite")?;
        let signal = need(
            "drive.signal",
            self.drive.signal.si,
            self.drive.signal.si >= 0.0,
            "a signal amplitude must be >= 0",
        )?;
        if let Some(p) = &self.pendulum {
            positive("pendulum.mass", p.mass.si)?;
            positive("pendulum.frequency", p.frequency.si)?;
            if let Some(m) = p.actuator_mass {
                positive("pendulum.actuator_mass", m.si)?;
            }
        }
        if let Some(d) = &self.damping {
            if self.pendulum.is_none() {
                return Err(EsdFileError::Field {
                    field: "damping".into(),
                    reason: "[damping] needs [pendulum] (mass, frequency)".into(),
                });
            }
            positive("damping.resistance", d.resistance.si)?;
            need(
                "damping.actuators",
                d.actuators,
                d.actuators >= 1.0 && d.actuators <= 64.0 && d.actuators.fract() == 0.0,
                "a whole number of actuators from 1 to 64",
            )?;
        }
        if let Some(pc) = &self.pitch_coupling {
            positive("pitch_coupling.inertia", pc.inertia.si)?;
            positive("pitch_coupling.frequency", pc.frequency.si)?;
            positive("pitch_coupling.arm", pc.arm.si)?;
            positive("pitch_coupling.budget", pc.budget.si)?;
            for (i, f) in pc.frequencies.iter().enumerate() {
                need(
                    &format!("pitch_coupling.frequencies[{i}]"),
                    f.si,
                    f.si >= 0.0,
                    "must be >= 0",
                )?;
            }
        }
        let model = self.capacitance_model(field_text, progress)?;
        let (c, dc, ddc) = model.eval(x);
        let drive = BiasDrive { bias, signal };
        let (flo, fhi, range) = drive.force_range(dc);
        let (vlo, vhi) = drive.voltage_range();
        let k_es = actuator::electrostatic_stiffness(ddc, drive.bias);
        let mut r = EsdReport {
            name: self.name.clone().unwrap_or_else(|| name.to_string()),
            gap_m: x,
            capacitance_f: c,
            dcdx_f_per_m: dc,
            d2cdx2_f_per_m2: ddc,
            force_at_bias_n: actuator::force(dc, drive.bias),
            voltage_range_v: [vlo, vhi],
            force_range_n: [flo, fhi, range],
            force_per_volt_n_per_v: drive.force_per_volt(dc),
            stiffness_n_per_m: k_es,
            ..Default::default()
        };
        if let Some(q) = &self.quadrants {
            let quads = match (&q.radius, &q.positions) {
                (Some(rad), None) => Quadrants::diagonal(positive("quadrants.radius", rad.si)?),
                (None, Some(p)) if p.len() == 4 => Quadrants {
                    positions: std::array::from_fn(|k| [p[k][0].si, p[k][1].si]),
                },
                _ => {
                    return Err(EsdFileError::Field {
                        field: "quadrants".into(),
                        reason: "[quadrants] needs either radius or four positions [[y, z], ...]"
                            .into(),
                    })
                }
            };
            r.actuation_matrix = Some(quads.actuation_matrix());
            r.drive_matrix = Some(quads.drive_matrix()?);
        }
        let n_act = self.damping.as_ref().map_or(4.0, |d| d.actuators);
        if let Some(p) = &self.pendulum {
            let shifted = actuator::shifted_frequency(p.frequency.si, p.mass.si, n_act * k_es);
            r.pendulum = Some(PendulumReport {
                frequency_hz: p.frequency.si,
                electrostatic_stiffness_total_n_per_m: n_act * k_es,
                shifted_frequency_hz: shifted,
            });
            if let Some(d) = &self.damping {
                // thesis eq. 6.1 and its parallel-plate form
                let m_act = p.actuator_mass.map_or(f64::INFINITY, |m| m.si);
                let omega = 2.0 * std::f64::consts::PI * p.frequency.si;
                let rd = ResistiveDamping {
                    mass: p.mass.si,
                    actuator_mass: m_act,
                    omega,
                    resistance: d.resistance.si,
                    bias: drive.bias,
                    capacitance: c,
                    dcdx: dc,
                    actuators: d.actuators,
                };
                let q_pp = ResistiveDamping::q_parallel_plate(
                    p.mass.si,
                    m_act,
                    omega,
                    x,
                    c,
                    d.resistance.si,
                    drive.bias,
                    d.actuators,
                );
                let q_61 = m_act.is_finite().then(|| {
                    ResistiveDamping::q_eq61_as_printed(
                        p.mass.si,
                        m_act,
                        omega,
                        x,
                        c,
                        d.resistance.si,
                        drive.bias,
                    )
                });
                if !(rd.q().is_finite() && q_pp.is_finite()) {
                    return Err(EsdFileError::Field {
                        field: "damping".into(),
                        reason: format!(
                            "no resistive damping to give a Q: drive.bias = {} V, dC/dx = {dc:e} F/m \
                             from capacitance at operating.gap = {x} m, damping.resistance = {} ohm \
                             (the bias and dC/dx must be non-zero)",
                            drive.bias, d.resistance.si
                        ),
                    });
                }
                r.damping = Some(DampingReport {
                    q: rd.q(),
                    damping_coefficient_n_s_per_m: rd.damping_coefficient(),
                    q_parallel_plate: q_pp,
                    q_eq61_as_printed: q_61,
                    note: "q uses the real dC/dx; q_parallel_plate assumes dC/dx = -C/d; q_eq61_as_printed is not dimensionless (kg m)",
                });
            }
        }
        if let Some(pc) = &self.pitch_coupling {
            let p = PitchCoupling {
                inertia: pc.inertia.si,
                f0: pc.frequency.si,
                arm: pc.arm.si,
            };
            r.pitch_coupling = Some(PitchReport {
                stiffness_n_m_per_rad: p.stiffness(),
                budget_rad: pc.budget.si,
                frequency_hz: pc.frequencies.iter().map(|fr| fr.si).collect(),
                max_force_n: (pc.frequencies.iter())
                    .map(|fr| p.max_force(pc.budget.si, fr.si))
                    .collect(),
            });
        }
        if let Some(s) = &self.sensor {
            let (gaps, pump_frequencies) = s.esd_points()?;
            let sensor = s.circuit();
            sensor.validate()?;
            for (i, g) in gaps.iter().enumerate() {
                positive(&format!("sensor.gaps[{i}]"), g.si)?;
            }
            if let Some(v) = s.voltage_noise {
                need(
                    "sensor.voltage_noise",
                    v,
                    v >= 0.0,
                    "a noise ASD must be >= 0 (V/sqrt(Hz))",
                )?;
            }
            let f_res = sensor.resonance(c);
            let pumps: Vec<f64> = match &pump_frequencies {
                None => vec![f_res],
                Some(v) => v
                    .iter()
                    .enumerate()
                    .map(|(i, q)| positive(&format!("sensor.pump_frequencies[{i}]"), q.si))
                    .collect::<Result<_, _>>()?,
            };
            let mut sens = vec![];
            for &fp in &pumps {
                for g in gaps {
                    sens.push(Sensitivity {
                        gap_m: g.si,
                        pump_hz: fp,
                        v_per_m: sensor.sensitivity(&model, g.si, fp),
                    });
                }
            }
            let at_op = sensor.sensitivity(&model, x, f_res);
            if s.voltage_noise.is_some() && !(at_op.is_finite() && at_op != 0.0) {
                return Err(EsdFileError::Field {
                    field: "sensor.voltage_noise".into(),
                    reason: format!(
                        "the sensitivity at operating.gap is {at_op} V/m (dC/dx = {dc:e} F/m from \
                         capacitance): no displacement noise can be given"
                    ),
                });
            }
            r.sensor = Some(SensorReport {
                resonance_hz: f_res,
                quality_factor: sensor.quality_factor(c),
                sensitivity_at_operating_gap_v_per_m: at_op,
                sensitivity_v_per_m: sens,
                displacement_noise_m_per_rthz: s
                    .voltage_noise
                    .map(|v| displacement_noise(v, at_op)),
            });
        }
        Ok(r)
    }
}
