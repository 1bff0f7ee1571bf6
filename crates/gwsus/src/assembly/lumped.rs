//! The lumped model (K, M on body coordinates) and the state-space export.
//!
//! The lumped model is the quasi-static limit of the assembly: K = D(0)
//! (loss-free) on body coordinates, M the body masses and inertias
//! (ARCHITECTURE.md). Its modes solve K x = w^2 M x (Cholesky reduction of
//! M to a standard symmetric eigenproblem).
//!
//! The mode searches on this model and on the exact assembly
//! ([`LumpedModel::modes`], [`Assembly::modes`]) live in `modes/assembly_search.rs`,
//! beside the element searches of [`crate::modes`].

use super::{Assembly, AssemblyError, DOF_NAMES};
use crate::dynamics::LossSelect;
use crate::linalg::invert_spd;
use crate::modes::{Dof, ModeMotion};
use serde::Serialize;

/// K and M of the lumped model.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LumpedModel {
    /// Number of body coordinates.
    pub n: usize,
    /// Names of the coordinates, `body.L` ... `body.Y`.
    pub dof_names: Vec<String>,
    /// Stiffness matrix, row-major n x n, SI.
    pub k: Vec<f64>,
    /// Mass matrix, row-major n x n, SI.
    pub m: Vec<f64>,
    /// Coupling to ground motion: the force on the bodies is
    /// `-k_ground . x_ground`, row-major n x 6 (ground `[x, y, z, rx, ry, rz]`).
    pub k_ground: Vec<f64>,
    /// Readout vector (x_readout = readout . q), if the model has a readout.
    pub readout: Option<Vec<f64>>,
}

/// The assembly's mode type lives with the element modes in
/// [`crate::modes::assembly`]; this path keeps working.
pub use crate::modes::assembly::Mode;
pub use crate::modes::assembly::MEMBER_GROUP_TOL;

impl LumpedModel {
    /// Index of the coordinate with the largest kinetic-energy share
    /// x_i (M x)_i.
    pub fn dominant_dof(&self, x: &[f64]) -> usize {
        self.energy_shares(x)
            .iter()
            .enumerate()
            .fold(
                (0, -1.0),
                |(bi, bv), (i, &v)| if v > bv { (i, v) } else { (bi, bv) },
            )
            .0
    }

    fn energy_shares(&self, x: &[f64]) -> Vec<f64> {
        let n = self.n;
        let shares: Vec<f64> = (0..n)
            .map(|i| (x[i] * (0..n).map(|j| self.m[i * n + j] * x[j]).sum::<f64>()).abs())
            .collect();
        let tot: f64 = shares.iter().sum();
        shares
            .iter()
            .map(|s| s / tot.max(f64::MIN_POSITIVE))
            .collect()
    }

    pub(crate) fn describe(&self, index: usize, frequency_hz: f64, mut x: Vec<f64>) -> Mode {
        // sign: largest component positive (deterministic shapes)
        let big = x
            .iter()
            .fold(0.0_f64, |a, v| if v.abs() > a.abs() { *v } else { a });
        if big < 0.0 {
            x.iter_mut().for_each(|v| *v = -*v);
        }
        let shares = self.energy_shares(&x);
        let d = self.dominant_dof(&x);
        let name = &self.dof_names[d];
        let body = name
            .rsplit_once('.')
            .map(|(b, _)| b)
            .unwrap_or(name)
            .to_string();
        Mode {
            index,
            frequency_hz,
            motion: ModeMotion::Body,
            body,
            element: None,
            dof: Dof::from_index(d),
            direction: Dof::from_index(d).direction(),
            energy_fraction: shares[d],
            group: None,
            loss_angle: None,
            q: None,
            dilution: None,
            readout_effective_mass_kg: self.readout.as_ref().and_then(|n| {
                let g: f64 = n.iter().zip(&x).map(|(a, b)| a * b).sum();
                (g.abs() > 1e-12 * n.iter().map(|v| v.abs()).sum::<f64>()).then(|| 1.0 / (g * g))
            }),
            shape: x,
        }
    }

    /// State-space form of the loss-free lumped model.
    ///
    /// States `[q, dq/dt]`; inputs: a force or torque on every body
    /// coordinate (N, N m), then ground displacement in its 6 coordinates
    /// (m, rad); outputs: every body coordinate (m, rad), then the readout.
    /// A = [[0, I], [-M^-1 K, 0]], B = [[0, 0], [M^-1, -M^-1 K_g]],
    /// C = [[I, 0], [n^T, 0]], D = 0. Structural (hysteretic) loss has no
    /// exact finite state-space form, so the model is undamped: add damping
    /// in the control design, or use [`Assembly::transfer`] for exact
    /// responses.
    pub fn state_space(&self) -> Result<StateSpace, AssemblyError> {
        let n = self.n;
        let minv = invert_spd(n, &self.m)
            .ok_or_else(|| super::invalid("body", "the mass matrix is not positive definite"))?;
        let mul = |a: &[f64], b: &[f64], cols: usize| -> Vec<f64> {
            let mut o = vec![0.0; n * cols];
            for i in 0..n {
                for k in 0..n {
                    let aik = a[i * n + k];
                    if aik != 0.0 {
                        for j in 0..cols {
                            o[i * cols + j] += aik * b[k * cols + j];
                        }
                    }
                }
            }
            o
        };
        let mk = mul(&minv, &self.k, n);
        let mkg = mul(&minv, &self.k_ground, 6);
        let ns = 2 * n;
        let ni = n + 6;
        let no = n + usize::from(self.readout.is_some());
        let mut a = vec![vec![0.0; ns]; ns];
        let mut b = vec![vec![0.0; ni]; ns];
        let mut c = vec![vec![0.0; ns]; no];
        let d = vec![vec![0.0; ni]; no];
        for i in 0..n {
            a[i][n + i] = 1.0;
            for j in 0..n {
                a[n + i][j] = -mk[i * n + j];
                b[n + i][j] = minv[i * n + j];
            }
            for j in 0..6 {
                b[n + i][n + j] = -mkg[i * 6 + j];
            }
            c[i][i] = 1.0;
        }
        if let Some(r) = &self.readout {
            c[n][..n].copy_from_slice(r);
        }
        let mut states: Vec<String> = self.dof_names.clone();
        states.extend(self.dof_names.iter().map(|s| format!("{s}_dot")));
        let mut inputs: Vec<String> = self.dof_names.clone();
        inputs.extend(DOF_NAMES.iter().map(|d| format!("ground.{d}")));
        let mut outputs = self.dof_names.clone();
        if self.readout.is_some() {
            outputs.push("readout".into());
        }
        Ok(StateSpace {
            states,
            inputs,
            outputs,
            a,
            b,
            c,
            d,
        })
    }
}

/// A linear state-space model with named signals.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct StateSpace {
    /// State names.
    pub states: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// A, states x states.
    pub a: Vec<Vec<f64>>,
    /// B, states x inputs.
    pub b: Vec<Vec<f64>>,
    /// C, outputs x states.
    pub c: Vec<Vec<f64>>,
    /// D, outputs x inputs.
    pub d: Vec<Vec<f64>>,
}

impl Assembly {
    /// The lumped model: K = D(0) loss-free on body coordinates, M the
    /// bodies' masses and inertias.
    ///
    /// This is the consistent lumped (massless-wire) model when the members
    /// are massless (`[model] elements = "massless"`, which `gwsus
    /// statespace` always builds): its eigenvalues are then the modes of
    /// [`Assembly::modes`]. With exact (massive) members, K holds the
    /// members' weight in their tensions while M leaves out their mass, a
    /// mixed model good for the static stiffness (the stability check) but
    /// not for modes: build the model with massless members for those.
    pub fn lumped(&self) -> Result<LumpedModel, AssemblyError> {
        let n = self.n_dof();
        let full = self.dynamic_stiffness_full(0.0, LossSelect::NONE)?;
        let nf = full.n;
        let k = full.leading(n).re();
        let mut k_ground = vec![0.0; n * 6];
        for i in 0..n {
            for j in 0..6 {
                k_ground[i * 6 + j] = full.get(i, n + j).re;
            }
        }
        debug_assert_eq!(nf, n + 6);
        Ok(LumpedModel {
            n,
            dof_names: self.dof_names(),
            k,
            m: self.mass_matrix(),
            k_ground,
            readout: self.readout_vector().ok(),
        })
    }
}
