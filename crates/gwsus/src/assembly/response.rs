//! Transfer functions and thermal noise: solutions of D(w) x = f.
//!
//! Transfer functions are exact for the members used (violin modes included
//! once the members are exact elements). Thermal noise follows from the
//! fluctuation-dissipation theorem on D(w) with no modal truncation
//! (ARCHITECTURE.md): for the readout x = n . q,
//!
//! ```text
//! S_x(w) = 4 k_B T / w |Im(n^T D(w)^-1 n)|
//!        = (4 k_B / w) sum_e T_e  u_e^H Im(D_e(w)) u_e,    u = D(w)^-1 n,
//! ```
//!
//! u_e the end motions of member (or spring) e. The second form allows a
//! temperature per element, and evaluating Im(D_e) with one loss mechanism
//! or one motion switched on at a time splits the noise by element,
//! mechanism (bulk, surface, thermoelastic) and motion (bending, axial,
//! torsion); the parts add to the total to first order in the loss angles.

use super::symmetry::Subspace;
use super::{
    invalid, point_vector, Anchor, Assembly, AssemblyError, Parts, Readout, DOF_AXES, DOF_NAMES,
    MAX_SWEEP_WORK,
};
use crate::constants::K_B;
use crate::dynamics::LossSelect;
use crate::linalg::{CMat, Lu};
use num_complex::Complex64;
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::PI;

type C = Complex64;

/// An excitation.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Drive {
    /// Unit force (N) or torque (N m) on a body coordinate (0..6 = L..Y).
    Force {
        /// body index
        body: usize,
        /// coordinate
        dof: usize,
    },
    /// Unit force along `direction` at a point of a body.
    PointForce {
        /// body index
        body: usize,
        /// point, offset from the centre of mass, m
        at: [f64; 3],
        /// unit direction
        direction: [f64; 3],
    },
    /// Unit ground displacement (m) or rotation (rad) in a coordinate.
    Ground {
        /// coordinate of ground motion
        dof: usize,
    },
}

/// A response.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Probe {
    /// Displacement (m) or angle (rad) of a body coordinate.
    Dof {
        /// body index
        body: usize,
        /// coordinate
        dof: usize,
    },
    /// Displacement of a point of a body along `direction`.
    Point {
        /// body index
        body: usize,
        /// point, offset from the centre of mass, m
        at: [f64; 3],
        /// unit direction
        direction: [f64; 3],
    },
    /// The readout (laser spot along the beam).
    Readout,
}

/// One spectrum point of a breakdown: PSD per part, per mechanism (bulk,
/// surface, thermoelastic), per motion (bending, axial, torsion) and of
/// the springs.
type NoiseRow = (Vec<f64>, [f64; 3], [f64; 4]);

/// One trace of a noise breakdown.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct NoiseTerm {
    /// What the trace is (element name, mechanism or motion).
    pub name: String,
    /// Amplitude spectral density, m/sqrt(Hz) (JSON `asd_m_per_rthz`).
    #[serde(rename = "asd_m_per_rthz")]
    pub asd: Vec<f64>,
}

/// The schema of a `by_motion` trace: a [`NoiseTerm`] whose name is a
/// [`crate::modes::ModeMotion`] or `spring`.
#[cfg(feature = "schema")]
#[derive(schemars::JsonSchema)]
#[allow(dead_code)]
struct MotionTerm {
    /// The motion.
    name: MotionName,
    /// Amplitude spectral density, m/sqrt(Hz).
    asd_m_per_rthz: Vec<f64>,
}

/// A motion of the noise breakdown.
#[cfg(feature = "schema")]
#[derive(schemars::JsonSchema)]
#[allow(dead_code)]
#[serde(untagged)]
enum MotionName {
    /// An element motion (`bending`, `axial`, `torsion`).
    Motion(crate::modes::ModeMotion),
    /// The springs' loss.
    Spring(SpringName),
}

/// The `spring` trace.
#[cfg(feature = "schema")]
#[derive(schemars::JsonSchema)]
#[allow(dead_code)]
#[serde(rename_all = "lowercase")]
enum SpringName {
    /// The springs' loss.
    Spring,
}

/// Suspension thermal noise at the readout.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct NoiseSpectrum {
    /// Frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Total amplitude spectral density, m/sqrt(Hz) (JSON
    /// `total_m_per_rthz`).
    #[serde(rename = "total_m_per_rthz")]
    pub total: Vec<f64>,
    /// Per element and spring.
    pub by_element: Vec<NoiseTerm>,
    /// Per loss mechanism: bulk, surface, thermoelastic.
    pub by_mechanism: Vec<NoiseTerm>,
    /// Per motion: bending, axial, torsion of the elements (the names of
    /// [`crate::modes::ModeMotion`]), and `spring` (the springs' loss) if
    /// the model has springs.
    #[cfg_attr(feature = "schema", schemars(with = "Vec<MotionTerm>"))]
    pub by_motion: Vec<NoiseTerm>,
}

fn parse_dof(s: &str) -> Option<usize> {
    DOF_NAMES
        .iter()
        .position(|d| d.eq_ignore_ascii_case(s))
        .or_else(|| DOF_AXES.iter().position(|d| d.eq_ignore_ascii_case(s)))
}

impl Assembly {
    fn split_target<'a>(&self, what: &'a str) -> Result<(&'a str, usize), AssemblyError> {
        let (b, d) = what.rsplit_once('.').ok_or_else(|| {
            invalid(
                what,
                "expected BODY.DOF with DOF one of L T V R P Y (or x y z rx ry rz), or `readout`",
            )
        })?;
        let dof = parse_dof(d)
            .ok_or_else(|| invalid(what, format!("unknown coordinate {d:?}; use L T V R P Y")))?;
        Ok((b, dof))
    }

    fn body_named(&self, name: &str, field: &str) -> Result<usize, AssemblyError> {
        self.body_index(name).ok_or_else(|| {
            invalid(
                field,
                format!(
                    "unknown body {name:?}; bodies: {}",
                    self.bodies
                        .iter()
                        .map(|b| b.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })
    }

    /// A point target `BODY@X,Y,Z.DIR`: offset from the body's centre of
    /// mass (SI numbers or lengths with units, `tm@0,0,30mm.x`) and a
    /// direction x, y or z (or L, T, V).
    fn split_point(&self, what: &str) -> Result<(usize, [f64; 3], [f64; 3]), AssemblyError> {
        let bad = |r: &str| {
            invalid(
                what,
                format!("{r}; a point is BODY@X,Y,Z.DIR, e.g. tm@0,0,30mm.x"),
            )
        };
        let (b, rest) = what.split_once('@').ok_or_else(|| bad("no @"))?;
        let (xyz, d) = rest.rsplit_once('.').ok_or_else(|| bad("no .DIR"))?;
        let dof = parse_dof(d)
            .filter(|k| *k < 3)
            .ok_or_else(|| bad(&format!("direction {d:?} is not x, y or z")))?;
        let parts: Vec<&str> = xyz.split(',').collect();
        if parts.len() != 3 {
            return Err(bad("the offset needs three coordinates"));
        }
        let mut at = [0.0; 3];
        for (a, p) in at.iter_mut().zip(&parts) {
            let p = p.trim();
            *a = match p.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => crate::units::parse_as(p, crate::units::Dim::LENGTH)
                    .map_err(|e| bad(&format!("offset {p:?}: {e}")))?,
            };
        }
        let mut dir = [0.0; 3];
        dir[dof] = 1.0;
        Ok((self.body_named(b, what)?, at, dir))
    }

    /// Parse `BODY.DOF` (a force or torque), `BODY@X,Y,Z.DIR` (a force at a
    /// point of a body along x, y or z) or `ground.DOF` (ground motion).
    pub fn parse_drive(&self, what: &str) -> Result<Drive, AssemblyError> {
        if what.contains('@') {
            let (body, at, direction) = self.split_point(what)?;
            return Ok(Drive::PointForce {
                body,
                at,
                direction,
            });
        }
        let (b, dof) = self.split_target(what)?;
        if b == "ground" {
            return Ok(Drive::Ground { dof });
        }
        Ok(Drive::Force {
            body: self.body_named(b, what)?,
            dof,
        })
    }

    /// Parse `BODY.DOF` (a displacement or angle), `BODY@X,Y,Z.DIR` (the
    /// displacement of a point of a body along x, y or z) or `readout`.
    pub fn parse_probe(&self, what: &str) -> Result<Probe, AssemblyError> {
        if what == "readout" {
            self.readout_vector()?;
            return Ok(Probe::Readout);
        }
        if what.contains('@') {
            let (body, at, direction) = self.split_point(what)?;
            return Ok(Probe::Point {
                body,
                at,
                direction,
            });
        }
        let (b, dof) = self.split_target(what)?;
        Ok(Probe::Dof {
            body: self.body_named(b, what)?,
            dof,
        })
    }

    pub(super) fn probe_vector(&self, p: &Probe) -> Result<Vec<f64>, AssemblyError> {
        let mut c = vec![0.0; self.n_dof()];
        match p {
            Probe::Dof { body, dof } => c[6 * body + dof] = 1.0,
            Probe::Point {
                body,
                at,
                direction,
            } => c[6 * body..6 * body + 6].copy_from_slice(&point_vector(*at, *direction)),
            Probe::Readout => c = self.readout_vector()?,
        }
        Ok(c)
    }

    fn check_freqs(&self, freqs_hz: &[f64]) -> Result<(), AssemblyError> {
        if let Some(f) = freqs_hz.iter().find(|f| !(f.is_finite() && **f > 0.0)) {
            return Err(invalid(
                "freq",
                format!("{f} Hz: frequencies must be positive"),
            ));
        }
        // Work estimate (issue 15 item 2): every frequency evaluates every
        // member and spring (and solves the 6 x bodies system).
        let parts = (self.members.len() + self.springs.len()).max(1);
        let work = freqs_hz.len().saturating_mul(parts);
        if work > MAX_SWEEP_WORK {
            return Err(invalid(
                "freq",
                format!(
                    "{} frequencies x {parts} members and springs = {work} member evaluations, over the limit of {MAX_SWEEP_WORK} (about a minute); use at most {} frequencies for this model",
                    freqs_hz.len(),
                    MAX_SWEEP_WORK / parts
                ),
            ));
        }
        Ok(())
    }

    /// The complex response `probe / drive` at each frequency (Hz), with
    /// all losses on: m/N, rad/(N m), m/m, ...
    ///
    /// A lumped model (every member massless) is evaluated on its
    /// first-order loss form over the coupled subsystem (`sweep` module:
    /// exact to relative order phi^2); other models evaluate every member
    /// at every frequency.
    pub fn transfer(
        &self,
        drive: &Drive,
        probe: &Probe,
        freqs_hz: &[f64],
    ) -> Result<Vec<C>, AssemblyError> {
        self.check_freqs(freqs_hz)?;
        match self.linear_model()? {
            Some(lm) => {
                let c = self.probe_vector(probe)?;
                let (rhs, ground) = self.drive_vector(drive);
                self.transfer_linear(lm, &rhs, ground, &c, freqs_hz)
            }
            None => self.transfer_direct(drive, probe, freqs_hz),
        }
    }

    /// [`Assembly::transfer`] for several drives to one probe,
    /// `[drive][frequency]`: the members are evaluated and the dynamic
    /// stiffness factored once per frequency for all of them (the force and
    /// ground transfer functions of a report). The same numbers as
    /// [`Assembly::transfer`] with each drive in turn.
    pub fn transfer_many(
        &self,
        drives: &[Drive],
        probe: &Probe,
        freqs_hz: &[f64],
    ) -> Result<Vec<Vec<C>>, AssemblyError> {
        self.check_freqs(freqs_hz)?;
        if self.linear_model()?.is_some() || drives.len() < 2 {
            return drives
                .iter()
                .map(|d| self.transfer(d, probe, freqs_hz))
                .collect();
        }
        let n = self.n_dof();
        let c = self.probe_vector(probe)?;
        let vectors: Vec<(Vec<f64>, Option<usize>)> =
            drives.iter().map(|d| self.drive_vector(d)).collect();
        // a ground coordinate has the parity of the same body coordinate
        let seeds: Vec<Vec<f64>> = vectors
            .iter()
            .map(|(rhs, ground)| match ground {
                Some(dof) => (0..n).map(|i| f64::from(u8::from(i == *dof))).collect(),
                None => rhs.clone(),
            })
            .collect();
        let refs: Vec<&[f64]> = seeds.iter().map(|v| v.as_slice()).collect();
        let sub = self.subspace(&refs);
        let masks = sub.masks(n);
        let idx = &sub.idx;
        let any_ground = vectors.iter().any(|v| v.1.is_some());
        let rows: Vec<Vec<C>> = freqs_hz
            .par_iter()
            .map(|&f| {
                let w = 2.0 * PI * f;
                let parts = self.parts_global_masked(w, LossSelect::ALL, masks)?;
                let full = any_ground.then(|| self.assemble(&parts, w, false));
                let d = match &full {
                    Some(full) => full.select(idx),
                    None => sub.assemble(&parts, w),
                };
                let lu = Lu::new(d).map_err(|_| AssemblyError::Singular { frequency_hz: f })?;
                Ok(vectors
                    .iter()
                    .map(|(rhs, ground)| {
                        let b: Vec<C> = match (ground, &full) {
                            (Some(dof), Some(full)) => {
                                idx.iter().map(|&i| -full.get(i, n + dof)).collect()
                            }
                            _ => idx.iter().map(|&i| C::new(rhs[i], 0.0)).collect(),
                        };
                        let x = lu.solve(&b);
                        idx.iter().zip(&x).map(|(&i, x)| x * c[i]).sum()
                    })
                    .collect())
            })
            .collect::<Result<_, AssemblyError>>()?;
        Ok((0..drives.len())
            .map(|k| rows.iter().map(|r| r[k]).collect())
            .collect())
    }

    /// The drive as generalised forces on the body coordinates (zero for a
    /// ground drive), and the ground coordinate of a ground drive.
    fn drive_vector(&self, drive: &Drive) -> (Vec<f64>, Option<usize>) {
        let mut rhs = vec![0.0; self.n_dof()];
        let mut ground = None;
        match drive {
            Drive::Force { body, dof } => rhs[6 * body + dof] = 1.0,
            Drive::PointForce {
                body,
                at,
                direction,
            } => rhs[6 * body..6 * body + 6].copy_from_slice(&point_vector(*at, *direction)),
            Drive::Ground { dof } => ground = Some(*dof),
        }
        (rhs, ground)
    }

    /// [`Assembly::transfer`] evaluating every member at every frequency.
    pub(crate) fn transfer_direct(
        &self,
        drive: &Drive,
        probe: &Probe,
        freqs_hz: &[f64],
    ) -> Result<Vec<C>, AssemblyError> {
        let n = self.n_dof();
        let c = self.probe_vector(probe)?;
        let (rhs, ground) = self.drive_vector(drive);
        // a ground coordinate has the parity of the same body coordinate
        let seed: Vec<f64> = match ground {
            Some(dof) => (0..n).map(|i| f64::from(u8::from(i == dof))).collect(),
            None => rhs.clone(),
        };
        let sub = self.subspace(&[&seed]);
        let masks = sub.masks(n);
        let idx = &sub.idx;
        freqs_hz
            .par_iter()
            .map(|&f| {
                let w = 2.0 * PI * f;
                let parts = self.parts_global_masked(w, LossSelect::ALL, masks)?;
                let (d, b): (CMat, Vec<C>) = match ground {
                    Some(dof) => {
                        let full = self.assemble(&parts, w, false);
                        let b = idx.iter().map(|&i| -full.get(i, n + dof)).collect();
                        (full.select(idx), b)
                    }
                    None => (
                        sub.assemble(&parts, w),
                        idx.iter().map(|&i| C::new(rhs[i], 0.0)).collect(),
                    ),
                };
                let x = Lu::new(d)
                    .map_err(|_| AssemblyError::Singular { frequency_hz: f })?
                    .solve(&b);
                Ok(idx.iter().zip(&x).map(|(&i, x)| x * c[i]).sum())
            })
            .collect()
    }

    pub(super) fn part_temperature(&self, p: usize) -> f64 {
        let ne = self.members.len();
        if p < ne {
            self.members[p].temperature_k
        } else {
            self.springs[p - ne].temperature_k
        }
        .unwrap_or(self.temperature_k)
    }

    fn part_name(&self, p: usize) -> &str {
        let ne = self.members.len();
        if p < ne {
            &self.members[p].name
        } else {
            &self.springs[p - ne].name
        }
    }

    /// At `f`, the parts with all losses (evaluating the subspace's
    /// motions) and D factorised on the subspace's coordinates.
    fn factor_on(&self, f: f64, sub: &Subspace) -> Result<(Parts, Lu), AssemblyError> {
        let w = 2.0 * PI * f;
        let parts = self.parts_global_masked(w, LossSelect::ALL, sub.masks(self.n_dof()))?;
        let lu = Lu::new(sub.assemble(&parts, w))
            .map_err(|_| AssemblyError::Singular { frequency_hz: f })?;
        Ok((parts, lu))
    }

    /// Thermal noise PSD of each part, 4 k_B T_p / w u^H Im(D_p) u, for the
    /// displacement `x` on the subspace's coordinates.
    fn part_psd(&self, parts: &Parts, sub: &Subspace, omega: f64, x: &[C]) -> Vec<f64> {
        parts
            .iter()
            .enumerate()
            .map(|(p, d)| 4.0 * K_B * self.part_temperature(p) / omega * sub.dissipation(p, d, x))
            .collect()
    }

    /// Thermal noise PSD per part at one frequency, with all losses, and
    /// the displacement field u = D^-1 n on the subspace's coordinates.
    ///
    /// `sub`: the readout's subspace ([`Assembly::subspace`]); the solve is
    /// restricted to it and u is zero outside.
    fn noise_point(
        &self,
        f: f64,
        n: &[f64],
        sub: &Subspace,
    ) -> Result<(Vec<f64>, Vec<C>), AssemblyError> {
        let (parts, lu) = self.factor_on(f, sub)?;
        let rhs: Vec<C> = sub.idx.iter().map(|&i| C::new(n[i], 0.0)).collect();
        let x = lu.solve(&rhs);
        Ok((self.part_psd(&parts, sub, 2.0 * PI * f, &x), x))
    }

    /// The transfer function `probe / drive` ([`Assembly::transfer`]) and
    /// the total thermal noise ASD at the readout
    /// ([`Assembly::thermal_noise_total`]) together, from one evaluation of
    /// the members and one factorisation per frequency (and one solve when
    /// the drive is the force at the readout, as in pygwinc's suspension
    /// job). The same numbers as the two calls, at about half the cost.
    pub fn transfer_and_noise(
        &self,
        drive: &Drive,
        probe: &Probe,
        freqs_hz: &[f64],
    ) -> Result<(Vec<C>, Vec<f64>), AssemblyError> {
        self.check_freqs(freqs_hz)?;
        let (rhs, ground) = self.drive_vector(drive);
        let lm = match ground {
            None => self.linear_model()?,
            // a ground drive takes the separate paths
            Some(_) => None,
        };
        let n = self.readout_vector()?;
        let c = self.probe_vector(probe)?;
        let rows: Vec<(C, f64)> = match lm {
            Some(lm) => self.transfer_and_noise_linear(lm, &rhs, &c, &n, freqs_hz)?,
            None if ground.is_none() => {
                let sub = self.subspace(&[&rhs, &n]);
                let b: Vec<C> = sub.idx.iter().map(|&i| C::new(rhs[i], 0.0)).collect();
                let nr: Vec<C> = sub.idx.iter().map(|&i| C::new(n[i], 0.0)).collect();
                freqs_hz
                    .par_iter()
                    .map(|&f| {
                        let (parts, lu) = self.factor_on(f, &sub)?;
                        let x = lu.solve(&b);
                        let tf = sub.idx.iter().zip(&x).map(|(&i, x)| x * c[i]).sum();
                        let u = if b == nr { x } else { lu.solve(&nr) };
                        let psd = self.part_psd(&parts, &sub, 2.0 * PI * f, &u);
                        Ok((tf, psd.iter().sum()))
                    })
                    .collect::<Result<_, AssemblyError>>()?
            }
            None => {
                let tf = self.transfer(drive, probe, freqs_hz)?;
                let noise = self.thermal_noise_total(freqs_hz)?;
                return Ok((tf, noise));
            }
        };
        Ok(rows
            .into_iter()
            .map(|(t, p)| (t, p.max(0.0).sqrt()))
            .unzip())
    }

    /// Total thermal noise ASD at the readout, m/sqrt(Hz) (no breakdown).
    pub fn thermal_noise_total(&self, freqs_hz: &[f64]) -> Result<Vec<f64>, AssemblyError> {
        self.check_freqs(freqs_hz)?;
        match self.linear_model()? {
            Some(lm) => Ok(self
                .noise_linear(lm, &self.readout_vector()?, freqs_hz, &[])?
                .into_iter()
                .map(|(psd, _)| psd.max(0.0).sqrt())
                .collect()),
            None => self.thermal_noise_total_direct(freqs_hz),
        }
    }

    /// Total thermal noise ASD, m/sqrt(Hz), at each of several readouts
    /// (spots and beam directions; the model's own [`Readout`] is not
    /// used), `[readout][frequency]`: the members are evaluated and the
    /// dynamic stiffness factored once per frequency for all of them. The
    /// same numbers as [`Assembly::thermal_noise_total`] with each readout
    /// in turn (spot-offset and beam-tilt studies, thesis figs. 6.4-6.5).
    pub fn thermal_noise_total_for(
        &self,
        readouts: &[Readout],
        freqs_hz: &[f64],
    ) -> Result<Vec<Vec<f64>>, AssemblyError> {
        self.check_freqs(freqs_hz)?;
        let mut vectors = Vec::with_capacity(readouts.len());
        for (k, r) in readouts.iter().enumerate() {
            if r.body >= self.bodies.len() {
                return Err(invalid(format!("readout[{k}].body"), "unknown body"));
            }
            let norm = r.beam.iter().map(|v| v * v).sum::<f64>().sqrt();
            let spot_finite = r.spot_m.iter().all(|v| v.is_finite());
            if !(norm.is_finite() && norm > 0.0 && spot_finite) {
                return Err(invalid(
                    format!("readout[{k}]"),
                    "needs a finite spot and a non-zero beam direction",
                ));
            }
            let beam = r.beam.map(|v| v / norm);
            let mut n = vec![0.0; self.n_dof()];
            n[6 * r.body..6 * r.body + 6].copy_from_slice(&point_vector(r.spot_m, beam));
            vectors.push(n);
        }
        let asd = |psd: f64| psd.max(0.0).sqrt();
        if let Some(lm) = self.linear_model()? {
            return vectors
                .iter()
                .map(|n| {
                    Ok(self
                        .noise_linear(lm, n, freqs_hz, &[])?
                        .into_iter()
                        .map(|(psd, _)| asd(psd))
                        .collect())
                })
                .collect();
        }
        let refs: Vec<&[f64]> = vectors.iter().map(|v| v.as_slice()).collect();
        let sub = self.subspace(&refs);
        let rows: Vec<Vec<f64>> = freqs_hz
            .par_iter()
            .map(|&f| {
                let (parts, lu) = self.factor_on(f, &sub)?;
                Ok(vectors
                    .iter()
                    .map(|n| {
                        let rhs: Vec<C> = sub.idx.iter().map(|&i| C::new(n[i], 0.0)).collect();
                        let x = lu.solve(&rhs);
                        asd(self.part_psd(&parts, &sub, 2.0 * PI * f, &x).iter().sum())
                    })
                    .collect())
            })
            .collect::<Result<_, AssemblyError>>()?;
        Ok((0..readouts.len())
            .map(|k| rows.iter().map(|r| r[k]).collect())
            .collect())
    }

    /// [`Assembly::thermal_noise_total`] evaluating every member at every
    /// frequency.
    pub(crate) fn thermal_noise_total_direct(
        &self,
        freqs_hz: &[f64],
    ) -> Result<Vec<f64>, AssemblyError> {
        let n = self.readout_vector()?;
        let sub = self.subspace(&[&n]);
        freqs_hz
            .par_iter()
            .map(|&f| {
                Ok(self
                    .noise_point(f, &n, &sub)?
                    .0
                    .iter()
                    .sum::<f64>()
                    .max(0.0)
                    .sqrt())
            })
            .collect()
    }

    /// Thermal noise at the readout with its breakdown by element (and
    /// spring), by mechanism and by motion.
    ///
    /// Lumped models go through the first-order loss form, as
    /// [`Assembly::transfer`].
    pub fn thermal_noise(&self, freqs_hz: &[f64]) -> Result<NoiseSpectrum, AssemblyError> {
        self.thermal_noise_with(freqs_hz, true)
    }

    /// [`Assembly::thermal_noise`], on the first-order form where the
    /// model allows it and `linear`, otherwise evaluating every member at
    /// every frequency.
    pub(crate) fn thermal_noise_with(
        &self,
        freqs_hz: &[f64],
        linear: bool,
    ) -> Result<NoiseSpectrum, AssemblyError> {
        self.thermal_noise_split(freqs_hz, linear, self.motions_decouple())
    }

    /// [`Assembly::thermal_noise_with`]; `split`: the breakdown by motion
    /// from the one evaluation with every loss
    /// ([`Assembly::psd_by_motion`], only valid when the members' motions
    /// decouple), otherwise from one evaluation per motion.
    pub(crate) fn thermal_noise_split(
        &self,
        freqs_hz: &[f64],
        linear: bool,
        split: bool,
    ) -> Result<NoiseSpectrum, AssemblyError> {
        self.check_freqs(freqs_hz)?;
        let n = self.readout_vector()?;
        let mech = [
            (
                "bulk",
                LossSelect {
                    surface: false,
                    thermoelastic: false,
                    ..LossSelect::ALL
                },
            ),
            (
                "surface",
                LossSelect {
                    bulk: false,
                    thermoelastic: false,
                    ..LossSelect::ALL
                },
            ),
            (
                "thermoelastic",
                LossSelect {
                    bulk: false,
                    surface: false,
                    ..LossSelect::ALL
                },
            ),
        ];
        let motion = [
            (
                "bending",
                LossSelect {
                    stretch: false,
                    torsion: false,
                    ..LossSelect::ALL
                },
            ),
            (
                // the name of gwsus::modes::ModeMotion::Axial (one motion
                // vocabulary in every output, docs/conventions.md)
                "axial",
                LossSelect {
                    bending: false,
                    torsion: false,
                    ..LossSelect::ALL
                },
            ),
            (
                "torsion",
                LossSelect {
                    bending: false,
                    stretch: false,
                    ..LossSelect::ALL
                },
            ),
        ];
        type Row = NoiseRow;
        let ne = self.members.len();
        if let Some(lm) = linear.then(|| self.linear_model()).transpose()?.flatten() {
            // the same rows from one solve per frequency (sweep module)
            let mut sels = vec![LossSelect::ALL];
            sels.extend(mech.iter().chain(&motion).map(|m| m.1));
            let rows: Vec<Row> = self
                .noise_linear(lm, &n, freqs_hz, &sels)?
                .into_iter()
                .map(|(_, per)| {
                    let sum = |v: &[f64]| v.iter().sum::<f64>();
                    let m3 = [sum(&per[1]), sum(&per[2]), sum(&per[3])];
                    let t3 = [
                        sum(&per[4][..ne]),
                        sum(&per[5][..ne]),
                        sum(&per[6][..ne]),
                        sum(&per[0][ne..]),
                    ];
                    (per[0].clone(), m3, t3)
                })
                .collect();
            return Ok(self.noise_spectrum(freqs_hz, &rows, &mech, &motion));
        }
        let sub = self.subspace(&[&n]);
        let masks = sub.masks(n.len());
        let rows: Vec<Row> = freqs_hz
            .par_iter()
            .map(|&f| -> Result<Row, AssemblyError> {
                let w = 2.0 * PI * f;
                let mut t3 = [0.0; 4];
                let (psd, u) = if split {
                    // the motions' dissipation from the one evaluation
                    let (parts, local) = self.parts_global_local(w, masks)?;
                    let lu = Lu::new(sub.assemble(&parts, w))
                        .map_err(|_| AssemblyError::Singular { frequency_hz: f })?;
                    let rhs: Vec<C> = sub.idx.iter().map(|&i| C::new(n[i], 0.0)).collect();
                    let u = lu.solve(&rhs);
                    t3[..3].copy_from_slice(&self.psd_by_motion(&parts, &local, &sub, w, &u));
                    (self.part_psd(&parts, &sub, w, &u), u)
                } else {
                    let (psd, u) = self.noise_point(f, &n, &sub)?;
                    // motions of the members; spring loss is a motion of its own
                    for (k, (_, sel)) in motion.iter().enumerate() {
                        let parts = self.parts_global_masked(w, *sel, masks)?;
                        t3[k] = self.part_psd(&parts, &sub, w, &u)[..ne].iter().sum();
                    }
                    (psd, u)
                };
                let mut m3 = [0.0; 3];
                for (k, (_, sel)) in mech.iter().enumerate() {
                    let parts = self.parts_global_masked(w, *sel, masks)?;
                    m3[k] = self.part_psd(&parts, &sub, w, &u).iter().sum();
                }
                t3[3] = psd[ne..].iter().sum();
                Ok((psd, m3, t3))
            })
            .collect::<Result<_, _>>()?;
        Ok(self.noise_spectrum(freqs_hz, &rows, &mech, &motion))
    }

    /// The spectrum from per-frequency rows (PSD per part, per mechanism,
    /// per motion and springs).
    fn noise_spectrum(
        &self,
        freqs_hz: &[f64],
        rows: &[NoiseRow],
        mech: &[(&str, LossSelect)],
        motion: &[(&str, LossSelect)],
    ) -> NoiseSpectrum {
        let np = self.members.len() + self.springs.len();
        let asd = |v: f64| v.max(0.0).sqrt();
        let total = rows.iter().map(|r| asd(r.0.iter().sum())).collect();
        let by_element = (0..np)
            .map(|p| NoiseTerm {
                name: self.part_name(p).to_string(),
                asd: rows.iter().map(|r| asd(r.0[p])).collect(),
            })
            .collect();
        let by_mechanism = mech
            .iter()
            .enumerate()
            .map(|(k, (name, _))| NoiseTerm {
                name: name.to_string(),
                asd: rows.iter().map(|r| asd(r.1[k])).collect(),
            })
            .collect();
        let mut names: Vec<&str> = motion.iter().map(|m| m.0).collect();
        if !self.springs.is_empty() {
            names.push("spring");
        }
        let by_motion = names
            .iter()
            .enumerate()
            .map(|(k, name)| NoiseTerm {
                name: name.to_string(),
                asd: rows.iter().map(|r| asd(r.2[k])).collect(),
            })
            .collect();
        NoiseSpectrum {
            frequency_hz: freqs_hz.to_vec(),
            total,
            by_element,
            by_mechanism,
            by_motion,
        }
    }

    /// The modal estimate of the thermal noise at the readout, ASD in
    /// m/sqrt(Hz): a sum of damped oscillators (thesis eqs. 2.1 and 3.9),
    ///
    /// S_x = sum_n 4 k_B T (n . x_n)^2 w_n^2 phi_n(w) /
    ///             (w ((w_n^2 - w^2)^2 + w_n^4 phi_n(w)^2)),
    ///
    /// over the modes below `fmax_hz` with mass-normalised shapes x_n and
    /// phi_n(w) = x_n^T Im D(w) x_n / w_n^2 at each frequency. It drops the
    /// loss coupling between modes, so it agrees with the FDT result
    /// ([`Assembly::thermal_noise_total`]) where modes are well separated;
    /// a cross-check, not the method. Uses the model temperature.
    pub fn thermal_noise_modal(
        &self,
        freqs_hz: &[f64],
        fmax_hz: f64,
    ) -> Result<Vec<f64>, AssemblyError> {
        self.check_freqs(freqs_hz)?;
        let n = self.readout_vector()?;
        let modes = self.modes(fmax_hz)?;
        freqs_hz
            .par_iter()
            .map(|&f| {
                let w = 2.0 * PI * f;
                let d = self.dynamic_stiffness(w, LossSelect::ALL)?;
                let mut s = 0.0;
                for m in &modes {
                    let wn = 2.0 * PI * m.frequency_hz;
                    let x: Vec<C> = m.shape.iter().map(|v| C::new(*v, 0.0)).collect();
                    let phi = d.im_form(&x) / (wn * wn);
                    let g: f64 = n.iter().zip(&m.shape).map(|(a, b)| a * b).sum();
                    let wn2 = wn * wn;
                    s += 4.0 * K_B * self.temperature_k * g * g * wn2 * phi
                        / (w * ((wn2 - w * w).powi(2) + (wn2 * phi).powi(2)));
                }
                Ok(s.max(0.0).sqrt())
            })
            .collect()
    }

    /// Whether any member or spring is attached to ground (for ground drives).
    pub fn touches_ground(&self) -> bool {
        self.members
            .iter()
            .any(|m| m.top.anchor == Anchor::Ground || m.bottom.anchor == Anchor::Ground)
            || self
                .springs
                .iter()
                .any(|s| s.to.anchor == Anchor::Ground || s.from.anchor == Anchor::Ground)
    }
}

/// The frequencies of a `--freq` spec (Hz): a value, a list, `FLO:FHI` or
/// gwinc's `FLO:NPOINTS:FHI` ([`crate::freq::parse_freq_spec`]).
pub fn parse_freq_spec(spec: &str) -> Result<Vec<f64>, AssemblyError> {
    crate::freq::parse_freq_spec(spec).map_err(|e| invalid("freq", e.to_string()))
}

pub use crate::freq::log_space;
