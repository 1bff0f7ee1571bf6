//! Capacitive LRC position sensor (thesis sec. 6.3.1, fig. 6.7): the
//! electrode capacitance closes a resonant circuit pumped near resonance;
//! a multiplier (the MPY634, output `X Y / 10 V`) mixes the pump with the
//! resonant voltage, and the low-passed product measures the gap.
//!
//! Circuit: pump `V_p cos(w t)` -> series resistance `R_s` -> inductor `L`
//! -> node with `C(x) + C_stray` and the load `R_p` (the 5.4 Mohm coupling
//! resistors) to ground. The node voltage is `H V_p` with
//! `H = Z_p / (R_s + i w L + Z_p)`, `Z_p = 1 / (i w C_t + 1/R_p)`, and the
//! mixer output is `V_out = g k_m V_p^2 Re(H) / 2` (`k_m = 1/(10 V)`,
//! `g` a post-mixer gain). Re(H) crosses zero at resonance, where its slope
//! with capacitance, hence the sensitivity, is largest.

use super::actuator::CapacitanceModel;
use super::{positive, Result};
use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::PI;

/// The LRC sensor circuit.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LrcSensor {
    /// Inductance, H.
    pub inductance: f64,
    /// Series loss resistance, ohm.
    pub series_resistance: f64,
    /// Parallel load resistance at the electrode node, ohm
    /// (`f64::INFINITY` for none).
    pub load_resistance: f64,
    /// Stray capacitance in parallel with the electrodes, F.
    pub stray_capacitance: f64,
    /// Pump amplitude (peak), V.
    pub pump_amplitude: f64,
    /// Mixer scale, 1/V (0.1 for the MPY634).
    pub mixer_scale: f64,
    /// Gain after the mixer.
    pub gain: f64,
}

impl LrcSensor {
    /// Check the circuit.
    pub fn validate(&self) -> Result<()> {
        positive("sensor.inductance", self.inductance)?;
        positive("sensor.series_resistance", self.series_resistance)?;
        if !(self.load_resistance > 0.0) {
            return Err(super::invalid(
                "sensor.load_resistance",
                self.load_resistance,
                "must be > 0 (or absent)",
            ));
        }
        if !(self.stray_capacitance >= 0.0) {
            return Err(super::invalid(
                "sensor.stray_capacitance",
                self.stray_capacitance,
                "must be >= 0",
            ));
        }
        positive("sensor.pump_amplitude", self.pump_amplitude)?;
        positive("sensor.mixer_scale", self.mixer_scale)?;
        positive("sensor.gain", self.gain)?;
        Ok(())
    }

    fn transfer(&self, f: f64, c_total: f64) -> Complex64 {
        let w = 2.0 * PI * f;
        let i = Complex64::new(0.0, 1.0);
        let y = i * w * c_total + 1.0 / self.load_resistance;
        let zp = 1.0 / y;
        zp / (self.series_resistance + i * w * self.inductance + zp)
    }

    /// Mixer output at pump frequency `f` and electrode capacitance `c`, V.
    pub fn output(&self, f: f64, c: f64) -> f64 {
        let h = self.transfer(f, c + self.stray_capacitance);
        self.gain * self.mixer_scale * self.pump_amplitude.powi(2) * h.re / 2.0
    }

    /// Resonant frequency for electrode capacitance `c`, Hz.
    pub fn resonance(&self, c: f64) -> f64 {
        1.0 / (2.0 * PI * (self.inductance * (c + self.stray_capacitance)).sqrt())
    }

    /// Sensitivity `dV_out/dx` at gap `x` and pump frequency `f`, V/m.
    pub fn sensitivity(&self, model: &CapacitanceModel, x: f64, f: f64) -> f64 {
        let (c, dcdx, _) = model.eval(x);
        let dc = 1e-6 * c;
        let dvdc = (self.output(f, c + dc) - self.output(f, c - dc)) / (2.0 * dc);
        dvdc * dcdx
    }

    /// Quality factor of the loaded circuit at capacitance `c`.
    pub fn quality_factor(&self, c: f64) -> f64 {
        let ct = c + self.stray_capacitance;
        let w = 1.0 / (self.inductance * ct).sqrt();
        // series-equivalent loss of the parallel load: R_p / (1 + (w R_p C)^2)
        // ~ 1 / (w^2 C^2 R_p)
        let r_load = if self.load_resistance.is_infinite() {
            0.0
        } else {
            1.0 / (w * w * ct * ct * self.load_resistance)
        };
        w * self.inductance / (self.series_resistance + r_load)
    }
}

/// Displacement noise from an output-voltage noise and a calibration
/// (thesis fig. 6.10: voltage noise / 8000 V/m), m/sqrt(Hz).
pub fn displacement_noise(voltage_noise: f64, sensitivity: f64) -> f64 {
    voltage_noise / sensitivity.abs()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sensor() -> LrcSensor {
        LrcSensor {
            inductance: 3e-3,
            series_resistance: 20.0,
            load_resistance: f64::INFINITY,
            stray_capacitance: 5e-12,
            pump_amplitude: 2.5,
            mixer_scale: 0.1,
            gain: 1.0,
        }
    }

    /// At resonance with series loss only, Re(H) = u / (u^2 + q^2) with
    /// u = 1 - w^2 L C, q = w R C, so dV/dC = g k V^2/2 * w^2 L / q^2 =
    /// g k V^2 Q^2 / (2 C): the numeric circuit must reproduce it, and the
    /// sensitivity must peak at the resonant pump frequency.
    #[test]
    fn sensitivity_at_resonance_matches_closed_form() {
        let s = sensor();
        let m = CapacitanceModel::Gradient {
            x0: 3e-3,
            c0: 20e-12,
            dcdx: -6e-10,
        };
        let f0 = s.resonance(20e-12);
        let ct = 25e-12;
        let q = 1.0 / (2.0 * PI * f0 * s.series_resistance * ct);
        let expect = s.mixer_scale * s.pump_amplitude.powi(2) * q * q / (2.0 * ct) * 6e-10;
        let got = s.sensitivity(&m, 3e-3, f0);
        assert_relative_eq!(got.abs(), expect, max_relative = 1e-4);
        assert_relative_eq!(s.quality_factor(20e-12), q, max_relative = 1e-9);
        for df in [-0.002, 0.002] {
            assert!(s.sensitivity(&m, 3e-3, f0 * (1.0 + df)).abs() < got.abs());
        }
    }

    /// Fig. 6.10: the noise floor divided by the worst calibration
    /// (8000 V/m) gives about 2 nm/sqrt(Hz) at 1 Hz for 16 uV/sqrt(Hz).
    #[test]
    fn thesis_noise_conversion() {
        assert_relative_eq!(
            displacement_noise(16e-6, 8000.0),
            2e-9,
            max_relative = 1e-12
        );
    }
}
