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
pub mod stages;

use crate::constants::G_N;
use crate::control::{Response, C64, TWO_PI};
pub use error::IsolationError;

mod error;
pub use stages::{ColumnEnds, TwoPort};

/// How a stage dissipates (the extra loss given by the stage's `q`).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Damping {
    /// Frequency-independent loss angle 1/Q: `k (1 + i/Q)`.
    #[default]
    Structural,
    /// Velocity damping with the given Q at the stage's own resonance.
    Viscous,
}

/// The wires of a simple pendulum, for its elastic stiffness and diluted
/// loss (thesis eqs. 2.12-2.14).
#[derive(Clone, Debug, PartialEq)]
pub struct Wires {
    /// Number of wires sharing the load, 1 to 10000.
    pub count: usize,
    /// Wire diameter, m (round wire).
    pub diameter: f64,
    /// Young's modulus, Pa.
    pub youngs_modulus: f64,
    /// Loss angle of the wire material.
    pub loss_angle: f64,
}

/// The restoring element of one stage, from the node above (ground side) to
/// the stage mass. Every length and stiffness takes an SI number or a unit
/// string (`"0.5 m"`, `"120 N/m"`). "Load" below is the mass the element
/// carries: its stage mass and every stage below.
#[derive(Clone, Debug, PartialEq)]
pub enum Restoring {
    /// A simple pendulum: `k = M g / L`, plus with `wires` the bending
    /// stiffness `k_el = N sqrt(T E I)/(2 L^2)` carrying the wire loss,
    /// `k = M g / L + k_el (1 + i phi)` (thesis eqs. 2.12-2.14): the
    /// pendulum Q is `1/(phi k_el / k)`, the diluted wire loss.
    Pendulum {
        /// Length, m.
        length_m: f64,
        /// Wires (elastic stiffness and loss); none: an ideal string.
        wires: Option<Wires>,
    },
    /// An inverted pendulum (Saulson; Losurdo et al. 1999; see
    /// [`stages::inverted_pendulum_port`]): flexure stiffness minus the
    /// gravitational anti-spring of the load and the leg, with the leg's
    /// inertia giving the high-frequency plateau.
    InvertedPendulum {
        /// Leg length, m.
        length_m: f64,
        /// Flexure stiffness referred to the top, N/m (or give
        /// `flexure_angular`).
        flexure_n_per_m: Option<f64>,
        /// Total angular flexure stiffness, N m/rad: `k = kappa / L^2`.
        flexure_angular: Option<f64>,
        /// Loss angle of the flexure.
        flexure_loss_angle: f64,
        /// Mass of the legs, kg (0: massless legs, no plateau).
        leg_mass: Option<f64>,
        /// Height of the legs' centre of mass above the flexure, m (default
        /// half the length: a uniform leg).
        leg_cm: Option<f64>,
        /// Moment of inertia of the legs about the flexure, kg m^2 (default
        /// a uniform rod, `m L^2 / 3`). A counterweight below the flexure
        /// moves the centre of percussion `J / (m h_c)` to the top.
        leg_inertia: Option<f64>,
    },
    /// A spring of given stiffness (a blade, or any measured stage).
    Spring {
        /// Stiffness, N/m.
        stiffness_n_per_m: f64,
    },
    /// A stage given by its resonance frequency with the load it carries.
    Resonance {
        /// Resonance, Hz.
        f0_hz: f64,
    },
    /// A Roberts linkage (horizontal pre-isolator, thesis sec. 5.3):
    /// `k = M g / L_eff` with `L_eff` from the geometry
    /// ([`stages::roberts_effective_length`]).
    RobertsLinkage {
        /// Arm length, m.
        arm_length: f64,
        /// Distance between the frame pivots of the arms, m.
        top_separation: f64,
        /// Distance between the arm joints on the bar, m.
        bottom_separation: f64,
        /// Load point below the bar centre, m (negative: above).
        drop: Option<f64>,
    },
    /// A LaCoste (zero-length-spring) vertical stage
    /// ([`stages::lacoste_stiffness`]), spring tuned for a horizontal boom.
    Lacoste {
        /// Boom length, pivot to load, m.
        boom_length: f64,
        /// Spring attachment along the boom from the pivot, m.
        spring_attach: f64,
        /// Spring anchor height above the pivot, m.
        spring_anchor_height: f64,
        /// Residual natural length of the (nearly zero-length) spring, m.
        spring_natural_length: f64,
        /// Loss angle of the spring.
        spring_loss_angle: f64,
    },
    /// Euler springs: `count` buckled columns (rectangular strips) sharing
    /// the load ([`stages::euler_column_stiffness`]).
    EulerSpring {
        /// Number of columns.
        count: usize,
        /// Column length, m.
        length: f64,
        /// Strip width, m.
        width: f64,
        /// Strip thickness (bending direction), m.
        thickness: f64,
        /// Young's modulus, Pa.
        youngs_modulus: f64,
        /// End conditions (default clamped).
        ends: ColumnEnds,
        /// Loss angle of the strip.
        loss_angle: f64,
    },
    /// A self-damped pendulum (thesis sec. 5.3, ref. [117]): the pendulum
    /// swing is coupled through the rocking of the mass to a viscous
    /// (magnetic) damper, modelled as a Maxwell element (coupling spring
    /// `k_c` in series with a dashpot `c = k_c tau`) in parallel with the
    /// pendulum: `k(w) = M g / L + k_c i w tau / (1 + i w tau)`. The loss
    /// is largest at `w tau = 1`; far above it the element is a spring, so
    /// the isolation keeps its `f^-2` slope (a dashpot to the frame would
    /// give `f^-1`).
    SelfDamped {
        /// Pendulum length, m.
        length_m: f64,
        /// Coupling stiffness of the lossy path, N/m.
        coupling_stiffness: f64,
        /// Relaxation time `c / k_c` of the lossy path, s.
        relaxation_time: f64,
    },
}

/// One stage: a restoring element from the stage above (or ground) to a
/// mass.
#[derive(Clone, Debug, PartialEq)]
pub struct Stage {
    /// Name.
    pub name: String,
    /// Mass of this stage, kg.
    pub mass_kg: f64,
    /// The restoring element above the mass.
    pub restoring: Restoring,
    /// Extra loss as a quality factor of the net stiffness (optional when
    /// the element has its own loss).
    pub q: Option<f64>,
    /// How the `q` loss acts.
    pub damping: Damping,
}

/// A chain of stages from ground (first) to the last mass.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Stages, ground side first.
    pub stages: Vec<Stage>,
}

/// Measured seismic spectra from a `freq_hz,asd` CSV, interpolated log-log.
pub use crate::control::rms::interpolate_asd_csv as seismic_asd_from_csv;
/// The worst-case (urban) seismic spectrum of thesis sec. 5.2.
pub use crate::control::rms::urban_seismic_asd;

fn stage_err(i: usize, s: &Stage, e: IsolationError) -> IsolationError {
    match e {
        IsolationError::Parameter {
            name,
            value,
            expected,
        } => IsolationError::Parameter {
            name: format!("stage {} ({}) {name}", i + 1, s.name),
            value,
            expected,
        },
        e => e,
    }
}

impl Stage {
    /// Leg mass, first moment and inertia of an inverted pendulum (zeros
    /// otherwise).
    fn leg(&self) -> (f64, f64, f64) {
        match self.restoring {
            Restoring::InvertedPendulum {
                length_m,
                leg_mass,
                leg_cm,
                leg_inertia,
                ..
            } => {
                let m = leg_mass.unwrap_or(0.0);
                let hc = leg_cm.unwrap_or(length_m / 2.0);
                let j = leg_inertia.unwrap_or(m * length_m * length_m / 3.0);
                (m, m * hc, j)
            }
            _ => (0.0, 0.0, 0.0),
        }
    }

    /// The element's two-port at angular frequency `omega` for `load_kg`
    /// carried, without the `q` loss.
    fn element(&self, load_kg: f64, omega: f64) -> Result<TwoPort, IsolationError> {
        use crate::control::filters::positive;
        let r = |k: f64| C64::new(k, 0.0);
        Ok(match &self.restoring {
            Restoring::Pendulum { length_m, wires } => {
                let l = positive("pendulum length", *length_m)?;
                let mut k = r(load_kg * G_N / l);
                if let Some(w) = wires {
                    if w.count == 0 {
                        return Err(IsolationError::Parameter {
                            name: "pendulum wires.count".into(),
                            value: 0.0,
                            expected: "at least one wire".into(),
                        });
                    }
                    let kel = stages::wire_elastic_stiffness(
                        w.count,
                        positive("pendulum wires.diameter", w.diameter)?,
                        positive("pendulum wires.youngs_modulus", w.youngs_modulus)?,
                        load_kg * G_N / w.count as f64,
                        l,
                    );
                    k += C64::new(kel, kel * w.loss_angle);
                }
                TwoPort::spring(k)
            }
            Restoring::InvertedPendulum {
                length_m,
                flexure_n_per_m,
                flexure_angular,
                flexure_loss_angle,
                ..
            } => {
                let l = positive("inverted_pendulum length", *length_m)?;
                let kf = match (flexure_n_per_m, flexure_angular) {
                    (Some(k), None) => *k,
                    (None, Some(kappa)) => kappa / (l * l),
                    _ => {
                        return Err(IsolationError::Parameter {
                            name: "inverted_pendulum flexure_n_per_m / flexure_angular".into(),
                            value: f64::NAN,
                            expected: "exactly one of the two".into(),
                        })
                    }
                };
                let (m, s, j) = self.leg();
                stages::inverted_pendulum_port(
                    C64::new(kf, kf * flexure_loss_angle),
                    load_kg,
                    l,
                    m,
                    s,
                    j,
                    omega,
                )
            }
            Restoring::Spring { stiffness_n_per_m } => TwoPort::spring(r(*stiffness_n_per_m)),
            Restoring::Resonance { f0_hz } => TwoPort::spring(r(
                load_kg * (TWO_PI * positive("resonance f0", *f0_hz)?).powi(2)
            )),
            Restoring::RobertsLinkage {
                arm_length,
                top_separation,
                bottom_separation,
                drop,
            } => {
                let leff = stages::roberts_effective_length(
                    *arm_length,
                    *top_separation,
                    *bottom_separation,
                    drop.unwrap_or(0.0),
                )?;
                TwoPort::spring(r(load_kg * G_N / leff))
            }
            Restoring::Lacoste {
                boom_length,
                spring_attach,
                spring_anchor_height,
                spring_natural_length,
                spring_loss_angle,
            } => {
                let (re, im) = stages::lacoste_stiffness(
                    load_kg,
                    *boom_length,
                    *spring_attach,
                    *spring_anchor_height,
                    *spring_natural_length,
                    *spring_loss_angle,
                )?;
                TwoPort::spring(C64::new(re, im))
            }
            Restoring::EulerSpring {
                count,
                length,
                width,
                thickness,
                youngs_modulus,
                ends,
                loss_angle,
            } => {
                if *count == 0 {
                    return Err(IsolationError::Parameter {
                        name: "euler_spring count".into(),
                        value: 0.0,
                        expected: "at least one column".into(),
                    });
                }
                let l = positive("euler_spring length", *length)?;
                let w = positive("euler_spring width", *width)?;
                let t = positive("euler_spring thickness", *thickness)?;
                let e = positive("euler_spring youngs_modulus", *youngs_modulus)?;
                let n = *count as f64;
                let k = n * stages::euler_column_stiffness(
                    load_kg * G_N / n,
                    l,
                    e,
                    w * t.powi(3) / 12.0,
                    w * t,
                    *ends,
                );
                TwoPort::spring(C64::new(k, k * loss_angle))
            }
            Restoring::SelfDamped {
                length_m,
                coupling_stiffness,
                relaxation_time,
            } => {
                let l = positive("self_damped length", *length_m)?;
                let kc = positive("self_damped coupling_stiffness", *coupling_stiffness)?;
                let tau = positive("self_damped relaxation_time", *relaxation_time)?;
                let iwt = C64::new(0.0, omega * tau);
                TwoPort::spring(load_kg * G_N / l + kc * iwt / (1.0 + iwt))
            }
        })
    }
}

impl Chain {
    /// Mass carried by stage `i`'s element: its stage and all below, plus
    /// the legs of inverted pendulums below.
    fn load(&self, i: usize) -> f64 {
        self.stages[i..]
            .iter()
            .enumerate()
            .map(|(j, t)| t.mass_kg + if j > 0 { t.leg().0 } else { 0.0 })
            .sum()
    }

    /// Static stiffness of each stage (N/m, real part of the element at
    /// zero frequency, with the loads).
    pub fn stiffnesses(&self) -> Result<Vec<f64>, IsolationError> {
        let mut out = Vec::with_capacity(self.stages.len());
        for (i, s) in self.stages.iter().enumerate() {
            if !(s.mass_kg > 0.0 && s.mass_kg.is_finite()) {
                return Err(IsolationError::Parameter {
                    name: format!("stage {} ({}) mass_kg", i + 1, s.name),
                    value: s.mass_kg,
                    expected: "a positive mass".into(),
                });
            }
            if let Some(q) = s.q {
                if !(q > 0.0) {
                    return Err(IsolationError::Parameter {
                        name: format!("stage {} ({}) q", i + 1, s.name),
                        value: q,
                        expected: "a positive Q".into(),
                    });
                }
            }
            if s.damping == Damping::Viscous && s.q.is_none() {
                return Err(IsolationError::Parameter {
                    name: format!("stage {} ({}) q", i + 1, s.name),
                    value: f64::NAN,
                    expected: "a Q for viscous damping".into(),
                });
            }
            let z = s
                .element(self.load(i), 0.0)
                .map_err(|e| stage_err(i, s, e))?;
            let k = z.zbb.re;
            if !(k > 0.0) {
                return Err(IsolationError::Parameter {
                    name: format!("stage {} ({}) stiffness", i + 1, s.name),
                    value: k,
                    expected:
                        "a positive net stiffness (an inverted pendulum needs flexure > (M + S/L) g / L)"
                            .into(),
                });
            }
            out.push(k);
        }
        Ok(out)
    }

    /// The element of stage `i` at `omega` with its `q` loss.
    fn port(&self, i: usize, omega: f64, k_static: f64) -> Result<TwoPort, IsolationError> {
        let s = &self.stages[i];
        let load = self.load(i);
        let z = s.element(load, omega).map_err(|e| stage_err(i, s, e))?;
        Ok(match s.q {
            None => z,
            Some(q) => z.plus_spring(match s.damping {
                Damping::Structural => C64::new(0.0, k_static / q),
                // c = M w0 / Q with w0 = sqrt(k / M), M the load carried.
                Damping::Viscous => C64::new(0.0, omega * (k_static * load).sqrt() / q),
            }),
        })
    }

    /// Transmission from ground displacement to the displacement of every
    /// stage mass at `freq_hz`: element `j` is `x_j / x_ground`.
    pub fn transmissions_at(&self, freq_hz: f64, k: &[f64]) -> Vec<C64> {
        self.try_transmissions_at(freq_hz, k)
            .unwrap_or_else(|_| vec![C64::new(f64::NAN, f64::NAN); self.stages.len()])
    }

    fn try_transmissions_at(&self, freq_hz: f64, k: &[f64]) -> Result<Vec<C64>, IsolationError> {
        let w = TWO_PI * freq_hz;
        // Propagate from the free end (x = 1, F = 0) up to the ground: F is
        // the force the element above pushes into the node below. At node
        // i, F_above = F_below - m w^2 x (Newton); through the element,
        // f_b = -F_above = zab x_a + zbb x_b gives x_a, and the force into
        // the element from the node above is f_a = zaa x_a + zab x_b. For
        // a massless spring this is the inverse transfer matrix
        // [[1, 1/k], [0, 1]]; above the modes the magnitudes grow
        // monotonically upward, so no cancellation occurs. Then normalise
        // by the ground displacement.
        let mut x = C64::new(1.0, 0.0);
        let mut f = C64::new(0.0, 0.0);
        let mut xs = vec![C64::new(0.0, 0.0); self.stages.len()];
        for i in (0..self.stages.len()).rev() {
            xs[i] = x;
            let z = self.port(i, w, k[i])?;
            // legs of the next stage down hang on this node: their upper-node
            // inertia is inside that stage's zaa, already in f.
            f -= self.stages[i].mass_kg * w * w * x;
            let xa = -(f + z.zbb * x) / z.zab;
            let fa = z.zaa * xa + z.zab * x;
            x = xa;
            f = fa;
        }
        Ok(xs.iter().map(|xi| xi / x).collect())
    }

    /// Force-to-displacement state space of the lumped chain with viscous
    /// damping: force on stage `input`, displacement of stage `output`
    /// (0-based, ground side first). States `[x_1..x_n, v_1..v_n]`,
    /// `M x'' = -K x - C x' + F`, with the inverted-pendulum legs' inertia
    /// in `M`. Each stage's loss is represented by the dashpot that
    /// dissipates the same at the stage's own resonance, `c = Im k(w_i) /
    /// w_i` (`c = sqrt(k M)/Q` for a viscous `q`); structural damping has
    /// no finite state space. A self-damped stage's Maxwell branch is exact,
    /// with one more state (the dashpot extension) appended after the
    /// velocities.
    pub fn force_state_space(
        &self,
        input: usize,
        output: usize,
    ) -> Result<crate::control::StateSpace, IsolationError> {
        use crate::control::linalg::Matrix;
        let n = self.stages.len();
        if input >= n || output >= n {
            return Err(IsolationError::Parameter {
                name: "stage index".into(),
                value: input.max(output) as f64,
                expected: format!("a stage index below {n}"),
            });
        }
        let k = self.stiffnesses()?;
        let f0 = self.stage_frequencies_hz()?;
        let mut c = Vec::with_capacity(n);
        // Self-damped stages: (stage index, k_c, tau) of their Maxwell
        // branch, one internal state each (the dashpot extension u:
        // tau u' = dx - u, branch force k_c (dx - u)).
        let mut maxwell = Vec::new();
        for i in 0..n {
            let w0 = TWO_PI * f0[i];
            let port = self.port(i, w0, k[i])?.zbb.im;
            if let Restoring::SelfDamped {
                coupling_stiffness,
                relaxation_time,
                ..
            } = self.stages[i].restoring
            {
                let own = self.stages[i].element(self.load(i), w0)?.zbb.im;
                c.push((port - own) / w0);
                maxwell.push((i, coupling_stiffness, relaxation_time));
            } else {
                c.push(port / w0);
            }
        }
        // Element i connects node i-1 (ground for i = 0) and node i.
        let mut kk = Matrix::zeros(n, n);
        let mut cc = Matrix::zeros(n, n);
        let mut mm = Matrix::zeros(n, n);
        for i in 0..n {
            kk[(i, i)] += k[i];
            cc[(i, i)] += c[i];
            mm[(i, i)] += self.stages[i].mass_kg;
            let (lm, ls, lj) = self.stages[i].leg();
            if let Restoring::InvertedPendulum { length_m: l, .. } = self.stages[i].restoring {
                mm[(i, i)] += lj / (l * l);
                if i > 0 {
                    mm[(i - 1, i - 1)] += lm - 2.0 * ls / l + lj / (l * l);
                    mm[(i - 1, i)] += ls / l - lj / (l * l);
                    mm[(i, i - 1)] += ls / l - lj / (l * l);
                }
            }
            if i > 0 {
                kk[(i - 1, i - 1)] += k[i];
                kk[(i - 1, i)] -= k[i];
                kk[(i, i - 1)] -= k[i];
                cc[(i - 1, i - 1)] += c[i];
                cc[(i - 1, i)] -= c[i];
                cc[(i, i - 1)] -= c[i];
            }
        }
        let minv = mm
            .solve(&Matrix::identity(n))
            .ok_or_else(|| IsolationError::Parameter {
                name: "stage masses".into(),
                value: f64::NAN,
                expected: "a non-singular mass matrix".into(),
            })?;
        let nm = maxwell.len();
        // Maxwell springs act like springs on x, and push back through u.
        let mut bu = Matrix::zeros(n, nm);
        for (j, &(i, kc, _)) in maxwell.iter().enumerate() {
            kk[(i, i)] += kc;
            bu[(i, j)] += kc;
            if i > 0 {
                kk[(i - 1, i - 1)] += kc;
                kk[(i - 1, i)] -= kc;
                kk[(i, i - 1)] -= kc;
                bu[(i - 1, j)] -= kc;
            }
        }
        // A diagonal mass matrix (no inverted-pendulum legs) is divided
        // through exactly, entry by entry.
        let diagonal = (0..n).all(|i| (0..n).all(|j| i == j || mm[(i, j)] == 0.0));
        let apply = |x: &Matrix| -> Matrix {
            if diagonal {
                let mut o = x.clone();
                for i in 0..n {
                    for j in 0..x.cols {
                        o[(i, j)] = x[(i, j)] / mm[(i, i)];
                    }
                }
                o
            } else {
                minv.mul(x)
            }
        };
        let mk = apply(&kk);
        let mc = apply(&cc);
        let mbu = apply(&bu);
        let ns = 2 * n + nm;
        let mut a = Matrix::zeros(ns, ns);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -mk[(i, j)];
                a[(n + i, n + j)] = -mc[(i, j)];
            }
            for j in 0..nm {
                a[(n + i, 2 * n + j)] = mbu[(i, j)];
            }
        }
        for (j, &(i, _, tau)) in maxwell.iter().enumerate() {
            a[(2 * n + j, i)] = 1.0 / tau;
            if i > 0 {
                a[(2 * n + j, i - 1)] = -1.0 / tau;
            }
            a[(2 * n + j, 2 * n + j)] = -1.0 / tau;
        }
        let mut b = vec![0.0; ns];
        for i in 0..n {
            b[n + i] = if diagonal {
                if i == input {
                    1.0 / mm[(i, i)]
                } else {
                    0.0
                }
            } else {
                minv[(i, input)]
            };
        }
        let mut cvec = vec![0.0; ns];
        cvec[output] = 1.0;
        Ok(crate::control::StateSpace {
            a,
            b,
            c: cvec,
            d: 0.0,
        })
    }

    /// Ground-to-last-mass transmission on a grid (Hz), a sampled plant.
    pub fn transmission(&self, freq_hz: &[f64]) -> Result<Response, IsolationError> {
        Ok(Response::new(
            freq_hz.to_vec(),
            self.transmission_values(freq_hz)?,
        )?)
    }

    /// Ground-to-last-mass transmission at any frequencies (Hz, in any
    /// order, one or more): the values of [`Chain::transmission`] without
    /// the grid's ordering rules.
    pub fn transmission_values(&self, freq_hz: &[f64]) -> Result<Vec<C64>, IsolationError> {
        if self.stages.is_empty() {
            return Err(IsolationError::Data {
                what: "an isolation chain needs at least one stage".into(),
            });
        }
        let k = self.stiffnesses()?;
        let mut v = Vec::with_capacity(freq_hz.len());
        for &f in freq_hz {
            v.push(*self.try_transmissions_at(f, &k)?.last().expect("non-empty"));
        }
        Ok(v)
    }

    /// Resonance estimate of each stage alone, Hz: `sqrt(k / M_eff) / 2 pi`
    /// with `k` the static stiffness and `M_eff` the load carried (plus the
    /// leg inertia `J/L^2` of an inverted pendulum).
    pub fn stage_frequencies_hz(&self) -> Result<Vec<f64>, IsolationError> {
        let k = self.stiffnesses()?;
        Ok((0..self.stages.len())
            .map(|i| {
                let mut m = self.load(i);
                if let Restoring::InvertedPendulum { length_m: l, .. } = self.stages[i].restoring {
                    m += self.stages[i].leg().2 / (l * l);
                }
                (k[i] / m).sqrt() / TWO_PI
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::isolation::StageSpec;
    use serde::Deserialize;

    /// A stage from its file text, as the model layer reads it.
    fn stage(text: &str) -> Result<Stage, toml::de::Error> {
        toml::from_str::<StageSpec>(text).map(Stage::from)
    }

    fn pend(m: f64, l: f64, q: f64) -> Stage {
        Stage {
            name: "p".into(),
            mass_kg: m,
            restoring: Restoring::Pendulum {
                length_m: l,
                wires: None,
            },
            q: Some(q),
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
                    flexure_n_per_m: Some(100.0),
                    flexure_angular: None,
                    flexure_loss_angle: 0.0,
                    leg_mass: None,
                    leg_cm: None,
                    leg_inertia: None,
                },
                q: Some(10.0),
                damping: Damping::Structural,
            }],
        };
        assert!(c.transmission(&[1.0, 2.0]).is_err());
    }

    fn one(text: &str) -> Chain {
        let stage = stage(text).unwrap();
        Chain {
            stages: vec![stage],
        }
    }

    fn slope(c: &Chain, f1: f64, f2: f64) -> f64 {
        let t = c.transmission(&[f1, f2]).unwrap();
        (t.value[1].norm() / t.value[0].norm()).ln() / (f2 / f1).ln()
    }

    #[test]
    fn pendulum_with_wires_resonance_and_diluted_q() {
        // 4 steel wires 0.2 mm, 4.2 kg, 0.3 m, wire loss 1e-3 (thesis eqs. 2.12-2.13).
        let c = one(r#"mass = "4.2 kg"
               restoring = { kind = "pendulum", length = "0.3 m", wires = { count = 4, diameter = "0.2 mm", youngs_modulus = "200 GPa", loss_angle = 1e-3 } }"#);
        let (m, l) = (4.2, 0.3);
        let t = m * G_N / 4.0;
        let i = std::f64::consts::PI * (0.2e-3f64).powi(4) / 64.0;
        let kel = 4.0 * (t * 200e9 * i).sqrt() / (2.0 * l * l);
        let kg = m * G_N / l;
        let f0 = ((kg + kel) / m).sqrt() / TWO_PI;
        let got = c.stage_frequencies_hz().unwrap()[0];
        assert!((got - f0).abs() < 1e-12 * f0);
        // Q = (k_grav + k_el)/(phi k_el): height of the resonance peak.
        let q = (kg + kel) / (1e-3 * kel);
        let peak = c.transmission(&[f0, 1.1 * f0]).unwrap().value[0].norm();
        assert!(
            (peak - (1.0 + q * q).sqrt()).abs() < 1e-6 * peak,
            "{peak} vs {q}"
        );
        // f^-2 above the resonance.
        assert!((slope(&c, 100.0, 200.0) + 2.0).abs() < 1e-3);
    }

    #[test]
    fn inverted_pendulum_resonance_and_percussion_plateau() {
        // 100 kg on 0.5 m legs of 3 kg (uniform), flexure 2200 N/m.
        let c = one(r#"mass = 100
               restoring = { kind = "inverted_pendulum", length = "0.5 m", flexure = "2200 N/m", leg_mass = "3 kg" }"#);
        let (mm, l, m, kf) = (100.0, 0.5, 3.0, 2200.0);
        let k = kf - (mm + m / 2.0) * G_N / l;
        let f0 = (k / (mm + m / 3.0)).sqrt() / TWO_PI;
        assert!((c.stage_frequencies_hz().unwrap()[0] - f0).abs() < 1e-12 * f0);
        // closed form x/x0 = (K + w^2 B')/(K - w^2 (M + J/L^2)), B' = m/6
        for f in [0.01, 0.3, 2.0, 50.0] {
            let w = TWO_PI * f;
            let want = (k + w * w * m / 6.0) / (k - w * w * (mm + m / 3.0));
            let got = c.transmission(&[f, 2.0 * f]).unwrap().value[0];
            assert!(
                (got.re - want).abs() < 1e-10 * want.abs() && got.im.abs() < 1e-12,
                "{f}"
            );
        }
        // plateau (m/6)/(M + m/3) at high frequency
        let plateau = (m / 6.0) / (mm + m / 3.0);
        let hi = c.transmission(&[1e4, 2e4]).unwrap().value[0].norm();
        assert!((hi - plateau).abs() < 1e-3 * plateau, "{hi} vs {plateau}");
        // Counterweighted leg with its centre of percussion at the top
        // (J = S L): no plateau, f^-2.
        let cw = one(r#"mass = 100
               restoring = { kind = "inverted_pendulum", length = 0.5, flexure = 2200, leg_mass = 3, leg_cm = 0.1, leg_inertia = 0.15 }"#);
        assert!((slope(&cw, 100.0, 1000.0) + 2.0).abs() < 1e-3);
        // flexure given as angular stiffness kappa = k L^2
        let ang = one(r#"mass = 100
               restoring = { kind = "inverted_pendulum", length = 0.5, flexure_angular = "550 N m/rad", leg_mass = 3 }"#);
        assert!((ang.stage_frequencies_hz().unwrap()[0] - f0).abs() < 1e-12);
        // too soft a flexure: error naming the stage
        let soft = one(r#"name = "ip"
            mass = 100
            restoring = { kind = "inverted_pendulum", length = 0.5, flexure = 1000 }"#);
        let e = soft.transmission(&[1.0, 2.0]).unwrap_err().to_string();
        assert!(e.contains("stage 1 (ip)"), "{e}");
    }

    #[test]
    fn roberts_lacoste_euler_self_damped_resonances() {
        let rl = one(r#"mass = 200
               restoring = { kind = "roberts_linkage", arm_length = "0.5 m", top_separation = "0.6 m", bottom_separation = "0.2 m", drop = "-0.17 m" }"#);
        let leff = stages::roberts_effective_length(0.5, 0.6, 0.2, -0.17).unwrap();
        let want = (G_N / leff).sqrt() / TWO_PI;
        assert!((rl.stage_frequencies_hz().unwrap()[0] - want).abs() < 1e-12 * want);
        assert!(
            leff > 2.0,
            "a Roberts linkage is longer than its arms: {leff}"
        );

        let lc = one(r#"mass = 60
               restoring = { kind = "lacoste", boom_length = "0.5 m", spring_attach = "0.3 m", spring_anchor_height = "0.4 m", spring_natural_length = "5 mm" }"#);
        let s0: f64 = 0.5;
        let w2 = G_N * 0.005 * 0.4 * 0.3 / (0.5 * s0 * s0 * (s0 - 0.005));
        assert!((lc.stage_frequencies_hz().unwrap()[0] - w2.sqrt() / TWO_PI).abs() < 1e-12);

        // 3 clamped steel strips just above critical: f0 -> sqrt(g/2L)/2pi
        let (l, e, w, t) = (0.25, 200e9, 20e-3, 0.4e-3);
        let pc: f64 =
            4.0 * std::f64::consts::PI.powi(2) * e * (w * f64::powi(t, 3) / 12.0) / (l * l);
        let mass = 3.0 * pc * 1.0001 / G_N;
        let eu = one(&format!(
            r#"mass = {mass}
               restoring = {{ kind = "euler_spring", count = 3, length = "{l} m", width = "20 mm", thickness = "0.4 mm", youngs_modulus = "200 GPa" }}"#
        ));
        let f = eu.stage_frequencies_hz().unwrap()[0];
        let want = (G_N / (2.0 * l)).sqrt() / TWO_PI;
        assert!((f - want).abs() < 1e-3 * want, "{f} vs {want}");

        // Self-damped pendulum: closed-form transmission, f^-2 roll-off
        // (a viscous dashpot to the frame gives f^-1).
        let sd = one(r#"mass = 10
               restoring = { kind = "self_damped", length = "0.4 m", coupling_stiffness = "60 N/m", relaxation_time = "0.2 s" }"#);
        for f in [0.3, 0.79, 3.0] {
            let wv = TWO_PI * f;
            let iwt = C64::new(0.0, wv * 0.2);
            let k = 10.0 * G_N / 0.4 + 60.0 * iwt / (1.0 + iwt);
            let want = k / (k - 10.0 * wv * wv);
            let got = sd.transmission(&[f, 2.0 * f]).unwrap().value[0];
            assert!((got - want).norm() < 1e-12 * want.norm(), "{f}");
        }
        assert!((slope(&sd, 100.0, 1000.0) + 2.0).abs() < 1e-3);
        let visc = one(r#"mass = 10
               q = 5
               damping = "viscous"
               restoring = { kind = "pendulum", length = 0.4 }"#);
        assert!((slope(&visc, 100.0, 1000.0) + 1.0).abs() < 1e-2);
        // Its state space (one Maxwell state) is exact: x/F = 1/(k(w) - m w^2).
        let ss = sd.force_state_space(0, 0).unwrap();
        assert_eq!(ss.a.rows, 3);
        for f in [0.1, 0.79, 5.0] {
            let wv = TWO_PI * f;
            let iwt = C64::new(0.0, wv * 0.2);
            let k = 10.0 * G_N / 0.4 + 60.0 * iwt / (1.0 + iwt);
            let want = 1.0 / (k - 10.0 * wv * wv);
            let got = ss.eval(C64::new(0.0, wv));
            assert!(
                (got - want).norm() < 1e-10 * want.norm(),
                "{f}: {got} {want}"
            );
        }
    }

    #[test]
    fn ip_leg_inertia_in_force_state_space() {
        // IP with legs under a pendulum: the state space (with the leg
        // inertia in the mass matrix) matches the transfer-matrix response
        // to a force on the last mass, computed as the free-end response of
        // a dense 2x2 solve.
        let c = Chain {
            stages: vec![
                stage(
                    r#"mass = 100
                       q = 20
                       damping = "viscous"
                       restoring = { kind = "inverted_pendulum", length = 0.5, flexure = 2500, leg_mass = 3 }"#,
                )
                .unwrap(),
                pend(4.2, 0.3, 50.0),
            ],
        };
        let mut c = c;
        c.stages[1].damping = Damping::Viscous;
        let k = c.stiffnesses().unwrap();
        // K = k_flex - (M + m/2) g / L with M = 104.2 kg carried
        assert!((k[0] - (2500.0 - (104.2 + 1.5) * G_N / 0.5)).abs() < 1e-9);
        let jl = 3.0 / 3.0; // J / L^2 of a uniform 3 kg leg
        let cdamp = [(k[0] * 104.2).sqrt() / 20.0, (k[1] * 4.2).sqrt() / 50.0];
        for f in [0.05, 0.4, 3.0] {
            let s = C64::new(0.0, TWO_PI * f);
            let z1 = k[0] + cdamp[0] * s;
            let z2 = k[1] + cdamp[1] * s;
            let a11 = z1 + z2 + (100.0 + jl) * s * s;
            let a22 = z2 + 4.2 * s * s;
            let det = a11 * a22 - z2 * z2;
            let x2 = a11 / det; // force on mass 2, displacement of mass 2
            let got = c.force_state_space(1, 1).unwrap().eval(s);
            assert!((got - x2).norm() < 1e-9 * x2.norm(), "{f}: {got} {x2}");
        }
    }

    #[test]
    fn unknown_stage_field_is_an_error() {
        let e = stage(
            r#"mass = 1
               restoring = { kind = "pendulum", lenght = 0.3 }"#,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("lenght") || e.contains("length"), "{e}");
        let e = stage(
            r#"mass = "1 m"
               restoring = { kind = "pendulum", length = 0.3 }"#,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("mass"), "{e}");
    }

    #[test]
    fn documented_chain_parses_and_matches_its_stage_closed_forms() {
        // The chain shown in docs/control.md.
        #[derive(Deserialize)]
        struct F {
            chain: Vec<StageSpec>,
        }
        let f: F = toml::from_str(
            r#"chain = [
  { name = "IP", mass = "820 kg", restoring = { kind = "inverted_pendulum", length = "0.5 m", flexure = "24117 N/m", leg_mass = "6 kg", flexure_loss_angle = 1.8e-4 } },
  { name = "RL", mass = "250 kg", q = 10, damping = "viscous", restoring = { kind = "roberts_linkage", arm_length = "0.5 m", top_separation = "0.6 m", bottom_separation = "0.2 m", drop = "-0.1735 m" } },
  { name = "TM", mass = "4.2 kg", restoring = { kind = "pendulum", length = "0.3 m", wires = { count = 4, diameter = "0.2 mm", youngs_modulus = "200 GPa", loss_angle = 1e-3 } } },
]"#,
        )
        .unwrap();
        let c = Chain {
            stages: f.chain.into_iter().map(Stage::from).collect(),
        };
        let fr = c.stage_frequencies_hz().unwrap();
        // IP: K = k_flex - (M + m/2) g / L with M = 1074.2 kg carried.
        let k = 24117.0 - (1074.2 + 3.0) * G_N / 0.5;
        let want = (k / (1074.2 + 2.0)).sqrt() / TWO_PI;
        assert!((fr[0] - want).abs() < 1e-12 * want, "{} vs {want}", fr[0]);
        // RL: 0.100 Hz from its 24.84 m effective length.
        assert!((fr[1] - 0.1).abs() < 1e-4, "{}", fr[1]);
        let t = c.transmission(&[0.01, 10.0, 100.0]).unwrap();
        assert!((t.value[0].norm() - 1.0).abs() < 0.5);
        assert!(t.value[2].norm() < t.value[1].norm());
    }
}
