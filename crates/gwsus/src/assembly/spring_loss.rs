//! Frequency-dependent loss of springs (blades, lumped stages, flexures):
//! the loss angle phi(f) of the complex stiffness K (1 + i phi(f)).
//!
//! - structural: phi constant (the usual model of internal friction in a
//!   metal blade, thesis sec. 2.2);
//! - viscous: phi = phi_0 f / f_0, the velocity damping c = K phi_0 /
//!   (2 pi f_0) of a dashpot (eddy-current or gas damping);
//! - Debye: phi = 2 phi_p (f/f_p) / (1 + (f/f_p)^2), a single anelastic
//!   relaxation (Zener's standard linear solid) peaking at phi_p at f_p,
//!   the shape of thermoelastic damping (thesis eq. 2.8);
//! - table: log-log interpolation of measured (f, phi) pairs, held constant
//!   outside the table.
//!
//! The fluctuation-dissipation theorem holds with any phi(f) >= 0: the
//! thermal noise uses Im K at each frequency.

use serde::Serialize;

/// The loss angle of a spring as a function of frequency.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum SpringLoss {
    /// phi constant.
    Structural(f64),
    /// phi = `angle` f / `at_hz` (viscous damping).
    Viscous {
        /// loss angle at `at_hz`
        angle: f64,
        /// reference frequency, Hz
        at_hz: f64,
    },
    /// phi = 2 `peak_angle` (f/`peak_hz`) / (1 + (f/`peak_hz`)^2).
    Debye {
        /// the largest loss angle
        peak_angle: f64,
        /// frequency of the peak, Hz (1 / (2 pi tau))
        peak_hz: f64,
    },
    /// Log-log interpolation of (frequency, loss angle) pairs, constant
    /// outside them.
    Table {
        /// frequencies, Hz, increasing
        frequency_hz: Vec<f64>,
        /// loss angles
        angle: Vec<f64>,
    },
}

impl Default for SpringLoss {
    fn default() -> Self {
        SpringLoss::Structural(0.0)
    }
}

impl SpringLoss {
    /// The loss angle at `freq_hz` (>= 0).
    pub fn angle(&self, freq_hz: f64) -> f64 {
        let f = freq_hz.abs();
        match self {
            SpringLoss::Structural(phi) => *phi,
            SpringLoss::Viscous { angle, at_hz } => angle * f / at_hz,
            SpringLoss::Debye {
                peak_angle,
                peak_hz,
            } => {
                let x = f / peak_hz;
                2.0 * peak_angle * x / (1.0 + x * x)
            }
            SpringLoss::Table {
                frequency_hz,
                angle,
            } => {
                let n = frequency_hz.len();
                if f <= frequency_hz[0] {
                    return angle[0];
                }
                if f >= frequency_hz[n - 1] {
                    return angle[n - 1];
                }
                let i = frequency_hz.partition_point(|x| *x <= f) - 1;
                let (f0, f1) = (frequency_hz[i], frequency_hz[i + 1]);
                let (a0, a1) = (angle[i], angle[i + 1]);
                if a0 <= 0.0 || a1 <= 0.0 {
                    // linear where a log cannot be taken
                    return a0 + (a1 - a0) * (f - f0) / (f1 - f0);
                }
                let t = (f / f0).ln() / (f1 / f0).ln();
                (a0.ln() + t * (a1 / a0).ln()).exp()
            }
        }
    }

    /// Check the parameters; the error says what is wrong.
    pub fn validate(&self) -> Result<(), String> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        let pos = |v: f64| v.is_finite() && v > 0.0;
        match self {
            SpringLoss::Structural(phi) if !ok(*phi) => {
                Err(format!("{phi}: a loss angle must be zero or positive"))
            }
            SpringLoss::Viscous { angle, at_hz } if !ok(*angle) || !pos(*at_hz) => Err(format!(
                "viscous: angle {angle} must be >= 0 and the reference frequency {at_hz} Hz positive"
            )),
            SpringLoss::Debye {
                peak_angle,
                peak_hz,
            } if !ok(*peak_angle) || !pos(*peak_hz) => Err(format!(
                "debye: peak angle {peak_angle} must be >= 0 and the peak frequency {peak_hz} Hz positive"
            )),
            SpringLoss::Table {
                frequency_hz,
                angle,
            } => {
                if frequency_hz.is_empty() || frequency_hz.len() != angle.len() {
                    return Err(format!(
                        "table: {} frequencies and {} angles; give the same number, at least one",
                        frequency_hz.len(),
                        angle.len()
                    ));
                }
                if !frequency_hz.iter().all(|f| pos(*f))
                    || frequency_hz.windows(2).any(|w| w[1] <= w[0])
                {
                    return Err("table: frequencies must be positive and increasing".into());
                }
                if !angle.iter().all(|a| ok(*a)) {
                    return Err("table: loss angles must be zero or positive".into());
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laws_have_their_closed_forms() {
        assert_eq!(SpringLoss::Structural(1e-4).angle(123.0), 1e-4);
        let v = SpringLoss::Viscous {
            angle: 1e-3,
            at_hz: 2.0,
        };
        assert!((v.angle(10.0) - 5e-3).abs() < 1e-18);
        let d = SpringLoss::Debye {
            peak_angle: 1e-3,
            peak_hz: 10.0,
        };
        assert!((d.angle(10.0) - 1e-3).abs() < 1e-18);
        // f^1 below and f^-1 above the peak
        assert!((d.angle(0.01) / d.angle(0.001) - 10.0).abs() < 1e-4);
        assert!((d.angle(1e4) / d.angle(1e5) - 10.0).abs() < 1e-4);
        let t = SpringLoss::Table {
            frequency_hz: vec![1.0, 100.0],
            angle: vec![1e-4, 1e-2],
        };
        // a power law between the points: phi = 1e-4 f
        assert!((t.angle(10.0) / 1e-3 - 1.0).abs() < 1e-12);
        assert_eq!(t.angle(0.1), 1e-4);
        assert_eq!(t.angle(1e3), 1e-2);
    }

    #[test]
    fn bad_laws_are_refused() {
        assert!(SpringLoss::Structural(-1.0).validate().is_err());
        assert!(SpringLoss::Viscous {
            angle: 1e-3,
            at_hz: 0.0
        }
        .validate()
        .is_err());
        let t = SpringLoss::Table {
            frequency_hz: vec![10.0, 1.0],
            angle: vec![1e-4, 1e-3],
        };
        assert!(t.validate().unwrap_err().contains("increasing"));
        let t = SpringLoss::Table {
            frequency_hz: vec![1.0],
            angle: vec![],
        };
        assert!(t.validate().is_err());
    }
}
