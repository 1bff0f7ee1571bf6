//! Electrostatic actuator model (thesis sec. 6.3): force from a
//! capacitance-vs-gap curve, bias and signal voltages, four-quadrant
//! actuation and drive matrices, electrostatic stiffness, damping by the
//! amplifier output impedance (eq. 6.1 redone), and the pitch coupling
//! through the control mass (sec. 6.3.2).
//!
//! Sign convention: `x` is the test-mass gap, growing away from the
//! electrodes; a force is positive along +x, so the attractive
//! electrostatic force is negative (`dC/dx < 0`).

use super::{invalid, positive, Result};
use crate::constants::EPSILON_0;
use crate::linalg::inverse3;
use serde::Serialize;
use std::f64::consts::PI;

/// Capacitance of one actuator (one quadrant) against gap.
#[derive(Debug, Clone, PartialEq)]
pub enum CapacitanceModel {
    /// Parallel plate with an effective fringing offset and a stray part:
    /// `C(x) = eps0 A / (x + offset) + stray`.
    ParallelPlate {
        /// Effective electrode area, m^2.
        area: f64,
        /// Gap offset standing for fringing and dielectric depth, m.
        offset: f64,
        /// Gap-independent (stray) capacitance, F.
        stray: f64,
    },
    /// A table of (gap, capacitance) points from a measurement or the
    /// field solver, interpolated by cubic Hermite segments: with the
    /// given slopes (the field solver's dC/dx = 2 F / V^2 at each gap, so
    /// that the actuator's dC/dx at a table gap is the solver's own), or
    /// else three-point slopes.
    Table {
        /// Gaps, m, strictly increasing.
        gap: Vec<f64>,
        /// Capacitances, F.
        capacitance: Vec<f64>,
        /// dC/dx at each gap, F/m (`None`: three-point slopes).
        slope: Option<Vec<f64>>,
    },
    /// A quoted gradient about an operating gap (thesis sec. 6.3.4 quotes
    /// `dC/dx`): `C(x) = c0 + dcdx (x - x0)`.
    Gradient {
        /// Operating gap, m.
        x0: f64,
        /// Capacitance at `x0`, F.
        c0: f64,
        /// `dC/dx`, F/m.
        dcdx: f64,
    },
}

impl CapacitanceModel {
    /// Check the model.
    pub fn validate(&self) -> Result<()> {
        match self {
            CapacitanceModel::ParallelPlate {
                area,
                offset,
                stray,
            } => {
                positive("capacitance.area", *area)?;
                if !(offset.is_finite() && *offset >= 0.0) {
                    return Err(invalid("capacitance.offset", offset, "must be >= 0"));
                }
                if !(stray.is_finite() && *stray >= 0.0) {
                    return Err(invalid("capacitance.stray", stray, "must be >= 0"));
                }
            }
            CapacitanceModel::Table {
                gap,
                capacitance,
                slope,
            } => {
                if let Some(sl) = slope {
                    if sl.len() != gap.len() || sl.iter().any(|v| !v.is_finite()) {
                        return Err(invalid(
                            "capacitance.table.slope",
                            format!("{sl:?}"),
                            "one finite dC/dx per gap",
                        ));
                    }
                }
                if gap.len() < 3 || gap.len() != capacitance.len() {
                    return Err(invalid(
                        "capacitance.table",
                        gap.len(),
                        "needs at least 3 (gap, capacitance) pairs of equal length",
                    ));
                }
                if gap.windows(2).any(|w| !(w[1] > w[0])) || gap[0] <= 0.0 {
                    return Err(invalid(
                        "capacitance.table.gap",
                        format!("{gap:?}"),
                        "gaps must be positive and strictly increasing",
                    ));
                }
                if capacitance.iter().any(|c| !(c.is_finite() && *c > 0.0)) {
                    return Err(invalid(
                        "capacitance.table.capacitance",
                        format!("{capacitance:?}"),
                        "must be positive",
                    ));
                }
            }
            CapacitanceModel::Gradient { x0, c0, dcdx } => {
                positive("capacitance.x0", *x0)?;
                positive("capacitance.c0", *c0)?;
                if !dcdx.is_finite() {
                    return Err(invalid("capacitance.dcdx", dcdx, "must be finite"));
                }
            }
        }
        Ok(())
    }

    /// `(C, dC/dx, d2C/dx2)` at gap `x`.
    pub fn eval(&self, x: f64) -> (f64, f64, f64) {
        match self {
            CapacitanceModel::ParallelPlate {
                area,
                offset,
                stray,
            } => {
                let g = x + offset;
                (
                    EPSILON_0 * area / g + stray,
                    -EPSILON_0 * area / (g * g),
                    2.0 * EPSILON_0 * area / (g * g * g),
                )
            }
            CapacitanceModel::Gradient { x0, c0, dcdx } => (c0 + dcdx * (x - x0), *dcdx, 0.0),
            CapacitanceModel::Table {
                gap,
                capacitance,
                slope,
            } => hermite(gap, capacitance, slope.as_deref(), x),
        }
    }
}

/// Cubic Hermite interpolation with the given slopes or three-point
/// (parabolic) ones; linear extrapolation outside the table.
fn hermite(xs: &[f64], ys: &[f64], given: Option<&[f64]>, x: f64) -> (f64, f64, f64) {
    let n = xs.len();
    let slope = |i: usize| -> f64 {
        if let Some(g) = given {
            return g[i];
        }
        let (a, b, c) = if i == 0 {
            (0, 1, 2)
        } else if i == n - 1 {
            (n - 3, n - 2, n - 1)
        } else {
            (i - 1, i, i + 1)
        };
        // derivative at xs[i] of the parabola through a, b, c
        let (x0, x1, x2) = (xs[a], xs[b], xs[c]);
        let (y0, y1, y2) = (ys[a], ys[b], ys[c]);
        let t = xs[i];
        y0 * (2.0 * t - x1 - x2) / ((x0 - x1) * (x0 - x2))
            + y1 * (2.0 * t - x0 - x2) / ((x1 - x0) * (x1 - x2))
            + y2 * (2.0 * t - x0 - x1) / ((x2 - x0) * (x2 - x1))
    };
    if x <= xs[0] {
        let s = slope(0);
        return (ys[0] + s * (x - xs[0]), s, 0.0);
    }
    if x >= xs[n - 1] {
        let s = slope(n - 1);
        return (ys[n - 1] + s * (x - xs[n - 1]), s, 0.0);
    }
    let k = xs.partition_point(|&v| v <= x).min(n - 1) - 1;
    let h = xs[k + 1] - xs[k];
    let t = (x - xs[k]) / h;
    let (y0, y1, m0, m1) = (ys[k], ys[k + 1], slope(k) * h, slope(k + 1) * h);
    let h00 = 2.0 * t.powi(3) - 3.0 * t * t + 1.0;
    let h10 = t.powi(3) - 2.0 * t * t + t;
    let h01 = -2.0 * t.powi(3) + 3.0 * t * t;
    let h11 = t.powi(3) - t * t;
    let v = h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1;
    let d = ((6.0 * t * t - 6.0 * t) * y0
        + (3.0 * t * t - 4.0 * t + 1.0) * m0
        + (-6.0 * t * t + 6.0 * t) * y1
        + (3.0 * t * t - 2.0 * t) * m1)
        / h;
    let dd = ((12.0 * t - 6.0) * y0
        + (6.0 * t - 4.0) * m0
        + (-12.0 * t + 6.0) * y1
        + (6.0 * t - 2.0) * m1)
        / (h * h);
    (v, d, dd)
}

/// Force along +x at voltage `v` across the actuator: `F = 1/2 dC/dx V^2`
/// (thesis sec. 6.3.4), N.
pub fn force(dcdx: f64, volts: f64) -> f64 {
    0.5 * dcdx * volts * volts
}

/// Electrostatic stiffness `k = -dF/dx = -1/2 d2C/dx2 V^2` at constant
/// voltage, N/m (negative: an anti-spring for a parallel plate).
pub fn electrostatic_stiffness(d2cdx2: f64, volts: f64) -> f64 {
    -0.5 * d2cdx2 * volts * volts
}

/// Pendulum frequency with an added stiffness: `f = f0 sqrt(1 + k / (m w0^2))`,
/// Hz; `None` when the total stiffness is negative (the mass snaps in).
pub fn shifted_frequency(f0: f64, mass: f64, k_extra: f64) -> Option<f64> {
    let k0 = mass * (2.0 * PI * f0).powi(2);
    let r = 1.0 + k_extra / k0;
    (r > 0.0).then(|| f0 * r.sqrt())
}

/// A DC bias plus a signal of amplitude `signal` (thesis: 500 V and
/// +-220 V from the PA85 amplifier).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct BiasDrive {
    /// Bias voltage, V.
    pub bias: f64,
    /// Signal amplitude, V.
    pub signal: f64,
}

impl BiasDrive {
    /// Lowest and highest electrode voltage magnitudes, V.
    pub fn voltage_range(&self) -> (f64, f64) {
        let lo = self.bias - self.signal;
        let hi = self.bias + self.signal;
        let lo_mag = if lo * hi <= 0.0 {
            0.0
        } else {
            lo.abs().min(hi.abs())
        };
        (lo_mag, lo.abs().max(hi.abs()))
    }

    /// Force extremes `(F at the lowest |V|, F at the highest |V|)`, N, and
    /// the range between them.
    pub fn force_range(&self, dcdx: f64) -> (f64, f64, f64) {
        let (lo, hi) = self.voltage_range();
        let (a, b) = (force(dcdx, lo), force(dcdx, hi));
        (a, b, (b - a).abs())
    }

    /// Small-signal force per signal volt about the bias, `dC/dx U`, N/V.
    pub fn force_per_volt(&self, dcdx: f64) -> f64 {
        dcdx * self.bias
    }
}

/// Four quadrant actuators at positions `(y, z)` on the test-mass face,
/// each pushing along x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Quadrants {
    /// `(y, z)` of each quadrant's force centre, m.
    pub positions: [[f64; 2]; 4],
}

impl Quadrants {
    /// Quadrants at `(+-r/sqrt 2, +-r/sqrt 2)`: centres at radius `r` on the
    /// diagonals (the layout of thesis fig. 6.6).
    pub fn diagonal(r: f64) -> Self {
        let a = r / 2f64.sqrt();
        Quadrants {
            positions: [[a, a], [-a, a], [-a, -a], [a, -a]],
        }
    }

    /// Actuation matrix `A` (3 x 4): quadrant forces to (F_x, pitch torque
    /// about y, yaw torque about z). With the force `F x` applied at
    /// `r = (0, y, z)`, the torque is `r x F = (0, z F, -y F)`.
    pub fn actuation_matrix(&self) -> [[f64; 4]; 3] {
        let mut a = [[0.0; 4]; 3];
        for (i, p) in self.positions.iter().enumerate() {
            a[0][i] = 1.0;
            a[1][i] = p[1];
            a[2][i] = -p[0];
        }
        a
    }

    /// Drive matrix `D` (4 x 3), the minimum-norm right inverse
    /// `A^T (A A^T)^-1`: (F_x, tau_pitch, tau_yaw) to quadrant forces, so that
    /// `A D = I`. Error if the quadrants cannot produce all three.
    pub fn drive_matrix(&self) -> Result<[[f64; 3]; 4]> {
        let a = self.actuation_matrix();
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = (0..4).map(|k| a[i][k] * a[j][k]).sum();
            }
        }
        let inv = inverse3(&m, 1e-12).ok_or_else(|| {
            invalid(
                "quadrants.positions",
                format!("{:?}", self.positions),
                "cannot actuate x, pitch and yaw independently (collinear quadrants)",
            )
        })?;
        let mut d = [[0.0; 3]; 4];
        for k in 0..4 {
            for j in 0..3 {
                d[k][j] = (0..3).map(|i| a[i][k] * inv[i][j]).sum();
            }
        }
        Ok(d)
    }
}

/// Damping of the test mass by the output resistance of a bias supply
/// (thesis eq. 6.1, redone).
///
/// Derivation: the actuator (capacitance `C(x)`) is biased at `U` through a
/// resistance `R`. Motion `x e^{i w t}` changes the charge by
/// `dq = U C' x / (1 + i w R C)`, and the force by `dF = U C' dq / C`,
/// whose out-of-phase part is a viscous force `-b v` with
///
/// `b = R U^2 C'^2 / (1 + (w R C)^2)`.
///
/// The relative motion of test mass `m` and actuator (control) mass `M`
/// has the reduced mass `mu = m M / (m + M)`, so
///
/// `Q = mu w / b = mu w (1 + (w R C)^2) / (R U^2 C'^2)`,
///
/// dimensionless. For an ideal parallel plate `C' = -C / d` this is
/// `Q = mu w d^2 / (R U^2 C^2)` (for `w R C << 1`); the printed eq. 6.1,
/// `2 m M w d^3 / (C^2 R U^2)`, carries an extra factor with units of
/// kg m and is not dimensionless.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ResistiveDamping {
    /// Test mass, kg.
    pub mass: f64,
    /// Actuator (control) mass, kg; `f64::INFINITY` for a fixed actuator.
    pub actuator_mass: f64,
    /// Angular frequency of the mode, rad/s.
    pub omega: f64,
    /// Real part of the source impedance, ohm.
    pub resistance: f64,
    /// Bias voltage, V.
    pub bias: f64,
    /// Actuator capacitance, F.
    pub capacitance: f64,
    /// `dC/dx`, F/m.
    pub dcdx: f64,
    /// Number of identical actuators acting in parallel on the mode.
    pub actuators: f64,
}

impl ResistiveDamping {
    /// Reduced mass, kg.
    pub fn reduced_mass(&self) -> f64 {
        if self.actuator_mass.is_infinite() {
            self.mass
        } else {
            self.mass * self.actuator_mass / (self.mass + self.actuator_mass)
        }
    }

    /// Viscous damping coefficient of all actuators, N s/m.
    pub fn damping_coefficient(&self) -> f64 {
        let wrc = self.omega * self.resistance * self.capacitance;
        self.actuators * self.resistance * (self.bias * self.dcdx).powi(2) / (1.0 + wrc * wrc)
    }

    /// Quality factor of the mode from this damping alone.
    pub fn q(&self) -> f64 {
        self.reduced_mass() * self.omega / self.damping_coefficient()
    }

    /// The parallel-plate special case `Q = mu w d^2 / (n R U^2 C^2)`.
    pub fn q_parallel_plate(
        mass: f64,
        actuator_mass: f64,
        omega: f64,
        gap: f64,
        capacitance: f64,
        resistance: f64,
        bias: f64,
        actuators: f64,
    ) -> f64 {
        let mu = if actuator_mass.is_infinite() {
            mass
        } else {
            mass * actuator_mass / (mass + actuator_mass)
        };
        mu * omega * gap * gap / (actuators * resistance * bias * bias * capacitance * capacitance)
    }

    /// Eq. 6.1 exactly as printed, `2 m M w d^3 / (C^2 R U^2)`, evaluated in
    /// SI. Not dimensionless (units kg m): for comparison only.
    pub fn q_eq61_as_printed(
        mass: f64,
        actuator_mass: f64,
        omega: f64,
        gap: f64,
        capacitance: f64,
        resistance: f64,
        bias: f64,
    ) -> f64 {
        2.0 * mass * actuator_mass * omega * gap.powi(3)
            / (capacitance * capacitance * resistance * bias * bias)
    }
}

/// Pitch of the test mass caused by the reaction of an actuator force on
/// the control mass (thesis sec. 6.3.2): the force `F` at arm `l` below the
/// control-mass suspension point tilts it against the pitch stiffness
/// `kappa = (2 pi f0)^2 I_y`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PitchCoupling {
    /// Control-mass moment of inertia about y, kg m^2.
    pub inertia: f64,
    /// Control-mass pitch frequency, Hz.
    pub f0: f64,
    /// Moment arm, m.
    pub arm: f64,
}

impl PitchCoupling {
    /// Pitch stiffness `kappa = (2 pi f0)^2 I`, N m/rad.
    pub fn stiffness(&self) -> f64 {
        (2.0 * PI * self.f0).powi(2) * self.inertia
    }

    /// Pitch per unit force at frequency `f` (undamped oscillator),
    /// `arm / |kappa - I w^2|`, rad/N.
    pub fn pitch_per_force(&self, f: f64) -> f64 {
        let w = 2.0 * PI * f;
        self.arm / (self.stiffness() - self.inertia * w * w).abs()
    }

    /// Largest force amplitude keeping the pitch within `theta_max` at
    /// frequency `f`, N.
    pub fn max_force(&self, theta_max: f64, f: f64) -> f64 {
        theta_max / self.pitch_per_force(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use num_complex::Complex64;

    /// Sec. 6.3.4: dC/dx = -3e-9 F/m at 1.5 mm and -6e-10 F/m at 3 mm give
    /// 0.38 mN and 75 uN at 500 V (the thesis rounds to two figures).
    #[test]
    fn thesis_force_at_500_v() {
        assert_relative_eq!(force(-3e-9, 500.0).abs(), 0.38e-3, max_relative = 0.02);
        assert_relative_eq!(force(-6e-10, 500.0).abs(), 75e-6, max_relative = 1e-12);
    }

    /// Sec. 6.3.4: 500 V bias and +-220 V signal give 280-720 V. With the
    /// force calibration of fig. 6.13 at 3 mm (3.5 mN at 2.5 kV, so
    /// F = k V^2), the range is "just over 250 uN" per quadrant and "close
    /// to 1 mN" for four: accepted within 5 %.
    #[test]
    fn thesis_force_range() {
        let drive = BiasDrive {
            bias: 500.0,
            signal: 220.0,
        };
        assert_eq!(drive.voltage_range(), (280.0, 720.0));
        let dcdx = 2.0 * -3.5e-3 / 2500f64.powi(2);
        let (_, _, range) = drive.force_range(dcdx);
        assert_relative_eq!(range, 250e-6, max_relative = 0.05);
        assert_relative_eq!(4.0 * range, 1e-3, max_relative = 0.05);
    }

    /// The damping coefficient formula against a direct complex-amplitude
    /// solution of the biased RC circuit with a moving plate.
    #[test]
    fn damping_matches_circuit_solution() {
        let d = ResistiveDamping {
            mass: 4.2,
            actuator_mass: 30.0,
            omega: 2.0 * PI * 1e4, // high enough that w R C matters
            resistance: 10.8e6,
            bias: 500.0,
            capacitance: 25e-12,
            dcdx: -6e-10,
            actuators: 1.0,
        };
        // Circuit: U = R dq/dt + q / C(x); linearise about q0 = C U.
        let i = Complex64::new(0.0, 1.0);
        let x = 1e-9;
        let dq = d.bias * d.dcdx * x / (1.0 + i * d.omega * d.resistance * d.capacitance);
        // Force at constant charge: F = q^2 C' / (2 C^2); its charge part.
        let df = d.bias * d.dcdx * dq / d.capacitance;
        // Viscous part: F = -b v = -b i w x.
        let b = -(df.im) / (d.omega * x);
        assert_relative_eq!(b, d.damping_coefficient(), max_relative = 1e-9);
        // The general Q reduces to the parallel-plate form for C' = -C/d.
        let q = d.q();
        let pp = ResistiveDamping::q_parallel_plate(
            4.2, 30.0, d.omega, 3e-3, 25e-12, 10.8e6, 500.0, 1.0,
        );
        let pp_from_general = ResistiveDamping {
            dcdx: -25e-12 / 3e-3,
            omega: d.omega,
            ..d
        };
        let wrc = d.omega * d.resistance * d.capacitance;
        assert_relative_eq!(
            pp * (1.0 + wrc * wrc),
            pp_from_general.q(),
            max_relative = 1e-12
        );
        assert!(q > 0.0);
    }

    /// Sec. 6.3.2: I_y = 1.2 kg m^2 and f0 = 0.2 Hz give kappa = 1.9 N m/rad;
    /// a 1.5 urad budget at DC allows 9.5 uN, and at 20 Hz (40 dB/decade
    /// roll-off) 95 mN.
    #[test]
    fn thesis_pitch_coupling() {
        let p = PitchCoupling {
            inertia: 1.2,
            f0: 0.2,
            arm: 0.3,
        };
        assert_relative_eq!(p.stiffness(), 1.9, max_relative = 0.01);
        assert_relative_eq!(p.max_force(1.5e-6, 0.0), 9.5e-6, max_relative = 0.01);
        assert_relative_eq!(p.max_force(1.5e-6, 20.0), 95e-3, max_relative = 0.01);
    }

    #[test]
    fn drive_matrix_inverts_actuation() {
        let q = Quadrants {
            positions: [[0.04, 0.05], [-0.05, 0.04], [-0.04, -0.05], [0.05, -0.03]],
        };
        let a = q.actuation_matrix();
        let d = q.drive_matrix().unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let v: f64 = (0..4).map(|k| a[i][k] * d[k][j]).sum();
                assert_relative_eq!(v, if i == j { 1.0 } else { 0.0 }, epsilon = 1e-12);
            }
        }
        // A pure pitch torque from the upper quadrants pushing, lower pulling:
        // positive torque about y for a force +x at z > 0 (r x F = z F y).
        let sym = Quadrants::diagonal(0.05);
        let a = sym.actuation_matrix();
        let tau: f64 = (0..4).map(|k| a[1][k] * [1.0, 1.0, -1.0, -1.0][k]).sum();
        assert!(tau > 0.0);
        let bad = Quadrants {
            positions: [[0.0, 0.0], [0.0, 0.01], [0.0, 0.02], [0.0, 0.03]],
        };
        assert!(bad.drive_matrix().is_err());
    }

    #[test]
    fn table_interpolation_reproduces_a_parallel_plate() {
        // Hermite on a table of eps0 A / x with spacing h = 0.1 mm: the
        // three-point slopes are second order, error ~ (h / x)^2 = 0.4 %.
        let pp = CapacitanceModel::ParallelPlate {
            area: 1e-3,
            offset: 0.0,
            stray: 0.0,
        };
        let gap: Vec<f64> = (0..21).map(|k| 1e-3 + k as f64 * 1e-4).collect();
        let capacitance = gap.iter().map(|&x| pp.eval(x).0).collect();
        let slope: Vec<f64> = gap.iter().map(|&x| pp.eval(x).1).collect();
        let t = CapacitanceModel::Table {
            gap: gap.clone(),
            capacitance,
            slope: None,
        };
        t.validate().unwrap();
        let (c, dc, _) = t.eval(1.55e-3);
        let (c0, dc0, _) = pp.eval(1.55e-3);
        assert_relative_eq!(c, c0, max_relative = 1e-4);
        assert_relative_eq!(dc, dc0, max_relative = 5e-3);
        // with the exact slopes: dC/dx exact at the table's gaps, and the
        // Hermite error between them fourth order, (h / x)^4 ~ 1e-5
        let CapacitanceModel::Table {
            gap, capacitance, ..
        } = t
        else {
            unreachable!()
        };
        let te = CapacitanceModel::Table {
            gap,
            capacitance,
            slope: Some(slope),
        };
        te.validate().unwrap();
        assert_relative_eq!(te.eval(1.5e-3).1, pp.eval(1.5e-3).1, max_relative = 1e-12);
        assert_relative_eq!(te.eval(1.55e-3).1, dc0, max_relative = 1e-4);
        assert_relative_eq!(te.eval(1.55e-3).0, c0, max_relative = 1e-6);
        let bad = CapacitanceModel::Table {
            gap: vec![1e-3, 2e-3, 3e-3],
            capacitance: vec![3e-12, 2e-12, 1e-12],
            slope: Some(vec![1.0, f64::NAN, 1.0]),
        };
        assert!(bad.validate().unwrap_err().to_string().contains("slope"));
        // Parallel-plate stiffness is an anti-spring.
        assert!(electrostatic_stiffness(pp.eval(2e-3).2, 500.0) < 0.0);
        assert!(shifted_frequency(1.0, 4.2, -1e3).is_none());
    }
}
