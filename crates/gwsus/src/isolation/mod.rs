//! Isolation chains by the transfer-matrix method (thesis sec. 3.1, after
//! Winterflood): each lumped element is a 2x2 matrix acting on the port
//! vector `(x, F)` (displacement, and the force transmitted downstream),
//! and a chain is the product of its matrices, like two-port networks.
//!
//! - spring of complex stiffness k: `x' = x - F/k`, `F' = F`,
//!   `[[1, -1/k], [0, 1]]`;
//! - mass m at a node: `F' = F + m w^2 x`, `[[1, 0], [m w^2, 1]]`.
//!
//! Both have unit determinant, so with a free end (`F = 0` after the last
//! mass) the ground-to-end transmission is `x_end / x_ground = 1 / T22`.
//! It is evaluated from the free end upward with the inverse matrices
//! (starting from `x = 1, F = 0`), which gives every stage's transmission
//! without the cancellation a forward product suffers far above the modes.
//! Stages are given physically (pendulum: stiffness `M g / L` from the load
//! `M` it carries; inverted pendulum: `k_flex - M g / L`; spring: `k`) or
//! by resonance and Q (stiffness `M (2 pi f0)^2`). Loss is structural,
//! `k (1 + i/Q)`, or viscous, `k + i w M w0 / Q`.

// `!(k > 0.0)` is deliberate: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod chain1d;

use crate::constants::G_N;
use crate::control::{ControlError, Response, C64, TWO_PI};
use serde::Deserialize;

/// How a stage dissipates.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Damping {
    /// Frequency-independent loss angle 1/Q: `k (1 + i/Q)`.
    #[default]
    Structural,
    /// Velocity damping with the given Q at the stage's own resonance.
    Viscous,
}

/// The restoring element of one stage.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Restoring {
    /// A pendulum of length `length_m` (stiffness `M g / L`).
    Pendulum {
        /// Length, m.
        length_m: f64,
    },
    /// An inverted pendulum: flexure stiffness minus the gravitational
    /// anti-spring `M g / L`.
    InvertedPendulum {
        /// Length, m.
        length_m: f64,
        /// Flexure (elastic) stiffness referred to the top, N/m.
        flexure_n_per_m: f64,
    },
    /// A spring of given stiffness (Euler spring, LaCoste stage, blade).
    Spring {
        /// Stiffness, N/m.
        stiffness_n_per_m: f64,
    },
    /// A stage given by its resonance frequency with the load it carries
    /// (Roberts linkage, self-damped pendulum, any measured stage).
    Resonance {
        /// Resonance, Hz.
        f0_hz: f64,
    },
}

/// One stage: a restoring element from the stage above (or ground) to a
/// mass.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Stage {
    /// Name.
    #[serde(default)]
    pub name: String,
    /// Mass of this stage, kg.
    pub mass_kg: f64,
    /// The restoring element above the mass.
    pub restoring: Restoring,
    /// Quality factor.
    pub q: f64,
    /// Damping model.
    #[serde(default)]
    pub damping: Damping,
}

/// A chain of stages from ground (first) to the last mass.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Chain {
    /// Stages, ground side first.
    pub stages: Vec<Stage>,
}

/// Measured seismic spectra from a `freq_hz,asd` CSV, interpolated log-log.
pub use crate::control::loopfile::interpolate_asd_csv as seismic_asd_from_csv;
/// The worst-case (urban) seismic spectrum of thesis sec. 5.2.
pub use crate::control::rms::urban_seismic_asd;

impl Chain {
    /// Static stiffness of each stage (N/m, real part), from the loads.
    pub fn stiffnesses(&self) -> Result<Vec<f64>, ControlError> {
        let n = self.stages.len();
        let mut out = Vec::with_capacity(n);
        for (i, s) in self.stages.iter().enumerate() {
            if !(s.mass_kg > 0.0 && s.q > 0.0) {
                return Err(ControlError::Parameter {
                    name: format!("stage {} mass_kg/q", i + 1),
                    value: s.mass_kg.min(s.q),
                    expected: "positive mass and Q".into(),
                });
            }
            let load: f64 = self.stages[i..].iter().map(|t| t.mass_kg).sum();
            let k = match s.restoring {
                Restoring::Pendulum { length_m } => load * G_N / length_m,
                Restoring::InvertedPendulum {
                    length_m,
                    flexure_n_per_m,
                } => flexure_n_per_m - load * G_N / length_m,
                Restoring::Spring { stiffness_n_per_m } => stiffness_n_per_m,
                Restoring::Resonance { f0_hz } => load * (TWO_PI * f0_hz).powi(2),
            };
            if !(k > 0.0) {
                return Err(ControlError::Parameter {
                    name: format!("stage {} ({}) stiffness", i + 1, s.name),
                    value: k,
                    expected:
                        "a positive net stiffness (an inverted pendulum needs flexure > M g / L)"
                            .into(),
                });
            }
            out.push(k);
        }
        Ok(out)
    }

    /// Transmission from ground displacement to the displacement of every
    /// stage mass at `freq_hz`: element `j` is `x_j / x_ground`.
    pub fn transmissions_at(&self, freq_hz: f64, k: &[f64]) -> Vec<C64> {
        let w = TWO_PI * freq_hz;
        // Propagate from the free end (x = 1, F = 0) up to the ground with
        // the inverse matrices (mass^-1 = [[1, 0], [-m w^2, 1]], spring^-1 =
        // [[1, 1/k], [0, 1]]): above the modes the magnitudes grow
        // monotonically upward, so no cancellation occurs; then normalise by
        // the ground displacement.
        let mut x = C64::new(1.0, 0.0);
        let mut f = C64::new(0.0, 0.0);
        let mut xs = vec![C64::new(0.0, 0.0); self.stages.len()];
        for (i, (s, &kk)) in self.stages.iter().zip(k).enumerate().rev() {
            xs[i] = x;
            let kc = match s.damping {
                Damping::Structural => C64::new(kk, kk / s.q),
                Damping::Viscous => {
                    // c = M w0 / Q with w0 = sqrt(k / M), M the load carried.
                    let m_load: f64 = self.stages[i..].iter().map(|t| t.mass_kg).sum();
                    C64::new(kk, w * (kk * m_load).sqrt() / s.q)
                }
            };
            f -= s.mass_kg * w * w * x;
            x += f / kc;
        }
        xs.iter().map(|xi| xi / x).collect()
    }

    /// Force-to-displacement state space of the lumped chain with viscous
    /// damping (each stage's dashpot `c = sqrt(k M)/Q`, M the load it
    /// carries, acting like its spring between neighbouring nodes): force on
    /// stage `input`, displacement of stage `output` (0-based, ground side
    /// first). States `[x_1..x_n, v_1..v_n]`, `M x'' = -K x - C x' + F`.
    /// Structural damping has no finite state space; here every stage is
    /// treated as viscous at its own Q.
    pub fn force_state_space(
        &self,
        input: usize,
        output: usize,
    ) -> Result<crate::control::StateSpace, ControlError> {
        use crate::control::linalg::Matrix;
        let n = self.stages.len();
        if input >= n || output >= n {
            return Err(ControlError::Parameter {
                name: "stage index".into(),
                value: input.max(output) as f64,
                expected: format!("a stage index below {n}"),
            });
        }
        let k = self.stiffnesses()?;
        let c: Vec<f64> = (0..n)
            .map(|i| {
                let m_load: f64 = self.stages[i..].iter().map(|t| t.mass_kg).sum();
                (k[i] * m_load).sqrt() / self.stages[i].q
            })
            .collect();
        // Element i connects node i-1 (ground for i = 0) and node i.
        let mut kk = Matrix::zeros(n, n);
        let mut cc = Matrix::zeros(n, n);
        for i in 0..n {
            kk[(i, i)] += k[i];
            cc[(i, i)] += c[i];
            if i > 0 {
                kk[(i - 1, i - 1)] += k[i];
                kk[(i - 1, i)] -= k[i];
                kk[(i, i - 1)] -= k[i];
                cc[(i - 1, i - 1)] += c[i];
                cc[(i - 1, i)] -= c[i];
                cc[(i, i - 1)] -= c[i];
            }
        }
        let mut a = Matrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            let m = self.stages[i].mass_kg;
            for j in 0..n {
                a[(n + i, j)] = -kk[(i, j)] / m;
                a[(n + i, n + j)] = -cc[(i, j)] / m;
            }
        }
        let mut b = vec![0.0; 2 * n];
        b[n + input] = 1.0 / self.stages[input].mass_kg;
        let mut cvec = vec![0.0; 2 * n];
        cvec[output] = 1.0;
        Ok(crate::control::StateSpace {
            a,
            b,
            c: cvec,
            d: 0.0,
        })
    }

    /// Ground-to-last-mass transmission on a grid (Hz), a sampled plant.
    pub fn transmission(&self, freq_hz: &[f64]) -> Result<Response, ControlError> {
        if self.stages.is_empty() {
            return Err(ControlError::Data {
                what: "an isolation chain needs at least one stage".into(),
            });
        }
        let k = self.stiffnesses()?;
        let v = freq_hz
            .iter()
            .map(|&f| *self.transmissions_at(f, &k).last().expect("non-empty"))
            .collect();
        Response::new(freq_hz.to_vec(), v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pend(m: f64, l: f64, q: f64) -> Stage {
        Stage {
            name: "p".into(),
            mass_kg: m,
            restoring: Restoring::Pendulum { length_m: l },
            q,
            damping: Damping::Structural,
        }
    }

    #[test]
    fn single_pendulum_closed_form() {
        // x/x_g = w0^2 (1 + i/Q) / (w0^2 (1 + i/Q) - w^2), w0^2 = g/L.
        let c = Chain {
            stages: vec![pend(4.2, 0.3, 1e3)],
        };
        let w0sq = G_N / 0.3;
        for f in [0.1, 0.9, 0.91, 5.0, 100.0] {
            let w = TWO_PI * f;
            let k = C64::new(w0sq, w0sq / 1e3);
            let want = k / (k - w * w);
            let got = c.transmission(&[f, f * 1.01]).unwrap().value[0];
            assert!(
                (got - want).norm() < 1e-12 * want.norm(),
                "{f}: {got} {want}"
            );
        }
    }

    #[test]
    fn double_pendulum_against_dense_solve() {
        // Two masses: solve the 2x2 dynamic-stiffness system directly.
        let (m1, m2, l1, l2, q) = (10.0, 4.2, 0.5, 0.3, 200.0);
        let c = Chain {
            stages: vec![pend(m1, l1, q), pend(m2, l2, q)],
        };
        let k1 = (m1 + m2) * G_N / l1;
        let k2 = m2 * G_N / l2;
        for f in [0.2, 0.6, 1.3, 10.0] {
            let w = TWO_PI * f;
            let (k1c, k2c) = (C64::new(k1, k1 / q), C64::new(k2, k2 / q));
            // [k1+k2-m1w^2, -k2; -k2, k2-m2w^2] x = [k1 x_g, 0]
            let a11 = k1c + k2c - m1 * w * w;
            let a22 = k2c - m2 * w * w;
            let det = a11 * a22 - k2c * k2c;
            let x2 = k2c * k1c / det;
            let x1 = a22 * k1c / det;
            let k = c.stiffnesses().unwrap();
            let t = c.transmissions_at(f, &k);
            assert!((t[1] - x2).norm() < 1e-12 * x2.norm(), "{f}");
            assert!((t[0] - x1).norm() < 1e-12 * x1.norm(), "{f}");
        }
        // f^-4 isolation far above the modes.
        let t = c.transmission(&[100.0, 200.0]).unwrap();
        let ratio = t.value[0].norm() / t.value[1].norm();
        assert!((ratio - 16.0).abs() < 0.01, "{ratio}");
    }

    #[test]
    #[allow(clippy::needless_range_loop)] // (input, output) index pairs
    fn force_state_space_against_dense_solve() {
        // Two viscous pendulum stages; (K + i w C - w^2 M) x = F e_j solved
        // by Cramer's rule for every input/output pair.
        let (m1, m2, l1, l2, q) = (10.0, 4.2, 0.5, 0.3, 50.0);
        let mut c = Chain {
            stages: vec![pend(m1, l1, q), pend(m2, l2, q)],
        };
        for s in &mut c.stages {
            s.damping = Damping::Viscous;
        }
        let k1 = (m1 + m2) * G_N / l1;
        let k2 = m2 * G_N / l2;
        let c1 = (k1 * (m1 + m2)).sqrt() / q;
        let c2 = (k2 * m2).sqrt() / q;
        for f in [0.1, 0.7, 1.1, 8.0] {
            let w = TWO_PI * f;
            let s = C64::new(0.0, w);
            let z1 = k1 + c1 * s;
            let z2 = k2 + c2 * s;
            let a11 = z1 + z2 + m1 * s * s;
            let a22 = z2 + m2 * s * s;
            let a12 = -z2;
            let det = a11 * a22 - a12 * a12;
            let inv = [[a22 / det, -a12 / det], [-a12 / det, a11 / det]];
            for i in 0..2 {
                for o in 0..2 {
                    let ss = c.force_state_space(i, o).unwrap();
                    let got = ss.eval(s);
                    assert!(
                        (got - inv[o][i]).norm() < 1e-10 * inv[o][i].norm(),
                        "{f} {i}->{o}"
                    );
                }
            }
        }
        assert!(c.force_state_space(2, 0).is_err());
    }

    #[test]
    fn unstable_inverted_pendulum_is_an_error() {
        let c = Chain {
            stages: vec![Stage {
                name: "ip".into(),
                mass_kg: 100.0,
                restoring: Restoring::InvertedPendulum {
                    length_m: 0.5,
                    flexure_n_per_m: 100.0,
                },
                q: 10.0,
                damping: Damping::Structural,
            }],
        };
        assert!(c.transmission(&[1.0, 2.0]).is_err());
    }
}
