//! The lumped model (K, M on body coordinates), modes by Wittrick-Williams
//! counting, and the state-space export.
//!
//! The lumped model is the quasi-static limit of the assembly: K = D(0)
//! (loss-free) on body coordinates, M the body masses and inertias
//! (ARCHITECTURE.md). Its modes solve K x = w^2 M x (Cholesky reduction of
//! M to a standard symmetric eigenproblem).
//!
//! [`Assembly::modes`] is the general mode finder: it counts natural
//! frequencies below w with the Wittrick-Williams algorithm,
//! J(w) = sum_e J0_e(w) + s(D(w)), s the number of negative eigenvalues of
//! the loss-free D(w) on body coordinates and J0_e the clamped-clamped
//! modes of each member below w, and bisects on J, so no mode is missed.
//! With massless members J0 = 0 and D(w) = K - w^2 M, and the count is the
//! number of lumped eigenvalues below w^2 (Sylvester's law of inertia).

use super::linalg::{generalized_sym_eigen, sym_eigen, sym_eigenvalues};
use super::wire::M12;
use super::{Assembly, AssemblyError, C, DOF_AXES, DOF_NAMES};
use crate::dynamics::LossSelect;
use serde::Serialize;
use std::f64::consts::PI;

/// K and M of the lumped model.
#[derive(Clone, Debug, PartialEq, Serialize)]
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

/// A mode of the assembly.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Mode {
    /// Index, from 1, in order of frequency.
    pub index: usize,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// `"body"` (a rigid-body mode), or with exact elements a member's own
    /// mode: `"bending"` (violin), `"axial"` (bounce) or `"torsion"`.
    pub motion: String,
    /// Dominant body (for a member's own mode: the body coordinate it
    /// moves most).
    pub body: String,
    /// The member whose own mode this is (`None` for body modes). In a
    /// near-degenerate group of identical members the assignment is nominal:
    /// the shapes are combinations of all of them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub element: Option<String>,
    /// Dominant coordinate: L, T, V, R, P or Y.
    pub dof: String,
    /// Dominant axis: x, y, z, rx, ry or rz (for a member's own mode: the
    /// bending plane x or y, z for axial, rz for torsion).
    pub direction: String,
    /// Fraction of the kinetic energy in the dominant coordinate.
    pub energy_fraction: f64,
    /// Group number shared by near-degenerate modes (relative spacing
    /// below 1e-6; for members' own modes of the same motion, within 1e-3
    /// of the group's lowest: the x and y violin modes of round fibres are
    /// one group), or `None`.
    pub group: Option<usize>,
    /// Loss angle of the mode, x^T Im D(w_n) x / (w_n^2 x^T M x): the
    /// energy-weighted sum of every loss in the model at the mode frequency
    /// (dilution included). `None` from [`LumpedModel::modes`], which has no
    /// losses.
    pub loss_angle: Option<f64>,
    /// Quality factor 1 / loss angle.
    pub q: Option<f64>,
    /// Dilution factor: the fraction of the mode's potential energy that is
    /// elastic energy of the members, E_el / (E_el + E_grav) (thesis eq. 3.6
    /// generalised to the assembly), from each member's bulk dissipation
    /// divided by its bulk loss angle. A member mode's loss is that of its
    /// material times this factor plus the surface and thermoelastic terms.
    /// `None` from [`LumpedModel::modes`], or when a member's sections have
    /// different bulk losses.
    pub dilution: Option<f64>,
    /// Effective mass at the readout, 1 / (n . x)^2 for the mass-normalised
    /// shape, kg (`None` without a readout or for a mode the readout does
    /// not see).
    pub readout_effective_mass_kg: Option<f64>,
    /// Mass-normalised shape on body coordinates (x^T M x = 1).
    pub shape: Vec<f64>,
}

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

    /// All modes of the lumped model, by frequency.
    pub fn modes(&self) -> Result<Vec<Mode>, AssemblyError> {
        let n = self.n;
        let (vals, vecs) = generalized_sym_eigen(n, &self.k, &self.m)
            .ok_or_else(|| super::invalid("body", "the mass matrix is not positive definite"))?;
        let modes = (0..n)
            .map(|c| {
                let x: Vec<f64> = (0..n).map(|i| vecs[i * n + c]).collect();
                self.describe(c + 1, vals[c].max(0.0).sqrt() / (2.0 * PI), x)
            })
            .collect();
        Ok(group(modes))
    }

    fn describe(&self, index: usize, frequency_hz: f64, mut x: Vec<f64>) -> Mode {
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
            motion: "body".into(),
            body,
            element: None,
            dof: DOF_NAMES[d % 6].into(),
            direction: DOF_AXES[d % 6].into(),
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

fn invert_spd(n: usize, m: &[f64]) -> Option<Vec<f64>> {
    let (vals, vecs) = sym_eigen(n, m)?;
    if vals.iter().any(|v| *v <= 0.0) {
        return None;
    }
    let mut o = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            o[i * n + j] = (0..n)
                .map(|k| vecs[i * n + k] * vecs[j * n + k] / vals[k])
                .sum();
        }
    }
    Some(o)
}

/// Relative spread of a group of members' own modes (the violin modes of
/// identical wires, split by their coupling through the body).
pub const MEMBER_GROUP_TOL: f64 = 1e-3;

fn group(mut modes: Vec<Mode>) -> Vec<Mode> {
    let mut g = 0;
    let mut i = 0;
    while i < modes.len() {
        let mut j = i + 1;
        let member = |m: &Mode| m.element.is_some();
        while j < modes.len()
            && ((modes[j].frequency_hz - modes[i].frequency_hz).abs()
                <= 1e-6 * modes[i].frequency_hz.abs().max(1e-300)
                || (member(&modes[i])
                    && member(&modes[j])
                    && modes[j].motion == modes[i].motion
                    && (modes[j].frequency_hz - modes[i].frequency_hz).abs()
                        <= MEMBER_GROUP_TOL * modes[i].frequency_hz.abs()))
        {
            j += 1;
        }
        if j - i > 1 {
            g += 1;
            for m in &mut modes[i..j] {
                m.group = Some(g);
            }
        }
        i = j;
    }
    modes
}

/// A linear state-space model with named signals.
#[derive(Clone, Debug, PartialEq, Serialize)]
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
    /// The lumped model: K = D(0) loss-free on body coordinates, M.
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

    /// Number of natural frequencies strictly below `omega` (rad/s), by
    /// Wittrick-Williams: J0 of the members plus the negative eigenvalues of
    /// the loss-free D(w).
    pub fn count_modes_below(&self, omega: f64) -> Result<usize, AssemblyError> {
        let j0 = self.members_j0(omega)?;
        let d = self.dynamic_stiffness(omega, LossSelect::NONE)?;
        // s(D): Sylvester's law of inertia on the symmetric-indefinite LDL^T
        // (Bunch-Kaufman), cheaper than the eigenvalues
        let mut a = d.re();
        if !a.iter().all(|x| x.is_finite()) {
            return Err(AssemblyError::Singular {
                frequency_hz: omega / (2.0 * PI),
            });
        }
        Ok(j0 + crate::element::chain::sym_inertia(&mut a, d.n).neg)
    }

    /// Sum over members of their clamped-clamped counts J0 strictly below
    /// `omega`. A member marked [`super::Member::same_as`] an earlier one at
    /// the same tension has the same J0 and is not recounted.
    fn members_j0(&self, omega: f64) -> Result<usize, AssemblyError> {
        let mut per: Vec<Option<usize>> = vec![None; self.members.len()];
        let mut j0 = 0;
        for (e, m) in self.members.iter().enumerate() {
            let n = match self.twin(e).and_then(|i| per[i]) {
                Some(n) => n,
                None => m.element.clamped_modes_below(omega, self.tensions[e])?,
            };
            per[e] = Some(n);
            j0 += n;
        }
        Ok(j0)
    }

    /// Negative-eigenvalue count of the loss-free D(w) and the sorted
    /// eigenvalues, plus the members' J0.
    fn count_parts(&self, omega: f64) -> Result<(usize, Vec<f64>), AssemblyError> {
        let j0 = self.members_j0(omega)?;
        let d = self.dynamic_stiffness(omega, LossSelect::NONE)?;
        let re = d.re();
        let vals = if d.n <= 12 {
            super::linalg::small_sym_eigenvalues(d.n, &re)
        } else {
            sym_eigenvalues(d.n, &re)
        };
        let vals = vals.ok_or(AssemblyError::Singular {
            frequency_hz: omega / (2.0 * PI),
        })?;
        Ok((j0, vals))
    }

    /// The natural frequencies (rad/s) below `wmax`: intervals holding one
    /// root each are isolated by bisection on the Wittrick-Williams count J;
    /// each root is then refined by the Illinois method on the eigenvalue of
    /// D(w) that crosses zero (where no member's clamped frequency lies in
    /// the interval), else by bisection on J. Relative precision 1e-13.
    ///
    /// An interval holding several roots and a jump of the members' J0 (a
    /// member's clamped-clamped frequency w_c, where the modes of identical
    /// members that the bodies do not see sit) is first split at w_c: w_c
    /// is located by bisection on the cheap closed-form J0 alone, and J at
    /// w_c (1 -+ 4e-14) gives the multiplicity there directly, instead of
    /// bisecting the whole group down to 1e-13 on the full count. J stays
    /// the arbiter: every interval's root count is a difference of J.
    fn isolate_and_refine(&self, wmax: f64, total: usize) -> Result<Vec<f64>, AssemblyError> {
        let j = |w: f64| self.count_modes_below(w);
        let mut roots = Vec::with_capacity(total);
        let mut stack = vec![(0.0, 0usize, wmax, total)];
        while let Some((lo, jlo, hi, jhi)) = stack.pop() {
            let n = jhi.saturating_sub(jlo);
            if n == 0 {
                continue;
            }
            if hi - lo <= 1e-13 * hi {
                roots.extend(std::iter::repeat_n(0.5 * (lo + hi), n));
                continue;
            }
            if n == 1 {
                roots.push(self.refine(lo, hi, jlo)?);
                continue;
            }
            if let Some((a, ja, b, jb)) = self.split_at_clamped(lo, jlo, hi, jhi)? {
                stack.push((b, jb, hi, jhi));
                stack.push((a, ja, b, jb));
                stack.push((lo, jlo, a, ja));
                continue;
            }
            let mid = 0.5 * (lo + hi);
            let jm = j(mid)?;
            // upper half first so that roots come out in ascending order
            stack.push((mid, jm, hi, jhi));
            stack.push((lo, jlo, mid, jm));
        }
        roots.sort_by(f64::total_cmp);
        Ok(roots)
    }

    /// The lowest member clamped-clamped frequency w_c in (lo, hi), located
    /// by bisection on the members' J0 to 1e-14, as the interval
    /// `(a, J(a), b, J(b))` with a, b = w_c (1 -+ 4e-14), or `None` if the
    /// members' J0 does not change in (lo, hi) or the counts are not
    /// monotonic (then plain bisection on J goes on).
    #[allow(clippy::type_complexity)]
    fn split_at_clamped(
        &self,
        lo: f64,
        jlo: usize,
        hi: f64,
        jhi: usize,
    ) -> Result<Option<(f64, usize, f64, usize)>, AssemblyError> {
        if lo <= 0.0 {
            return Ok(None);
        }
        let j0lo = self.members_j0(lo)?;
        if self.members_j0(hi)? <= j0lo {
            return Ok(None);
        }
        let wc = first_jump(lo, hi, j0lo, |w| self.members_j0(w))?;
        let (a, b) = (wc * (1.0 - 4e-14), wc * (1.0 + 4e-14));
        if !(a > lo && b < hi) {
            return Ok(None);
        }
        let (ja, jb) = (self.count_modes_below(a)?, self.count_modes_below(b)?);
        if !(jlo <= ja && ja <= jb && jb <= jhi) {
            return Ok(None);
        }
        Ok(Some((a, ja, b, jb)))
    }

    fn refine(&self, mut lo: f64, mut hi: f64, jlo: usize) -> Result<f64, AssemblyError> {
        let (j0lo, vlo) = self.count_parts(lo)?;
        let (j0hi, vhi) = self.count_parts(hi)?;
        let q = vlo.iter().filter(|x| **x < 0.0).count();
        let count = |w: f64| self.count_modes_below(w);
        if j0lo == j0hi && q < vlo.len() {
            // Illinois on lambda_q(w), which goes from >= 0 to < 0
            let lam = |w: f64| -> Result<f64, AssemblyError> { Ok(self.count_parts(w)?.1[q]) };
            let (mut flo, mut fhi) = (vlo[q], vhi[q]);
            if flo >= 0.0 && fhi < 0.0 {
                let mut side = 0i8;
                for _ in 0..100 {
                    if hi - lo <= 1e-13 * hi {
                        break;
                    }
                    let mut w = hi - fhi * (hi - lo) / (fhi - flo);
                    if !(w > lo && w < hi) {
                        w = 0.5 * (lo + hi);
                    }
                    let fw = lam(w)?;
                    if fw == 0.0 {
                        return Ok(w);
                    }
                    if fw > 0.0 {
                        lo = w;
                        flo = fw;
                        if side == -1 {
                            fhi *= 0.5;
                        }
                        side = -1;
                    } else {
                        hi = w;
                        fhi = fw;
                        if side == 1 {
                            flo *= 0.5;
                        }
                        side = 1;
                    }
                    // converged in value: the secant step is below resolution
                    if (hi - lo) <= 1e-13 * hi || fw.abs() <= 1e-15 * flo.abs().max(fhi.abs()) {
                        break;
                    }
                }
                // the count must agree; if not, fall through to bisection
                let w = if flo.abs() < fhi.abs() { lo } else { hi };
                let tol = 1e-12 * w;
                if count(w - tol)? <= jlo && count(w + tol)? > jlo {
                    return Ok(w);
                }
            }
        }
        for _ in 0..200 {
            if hi - lo <= 1e-13 * hi {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if count(mid)? > jlo {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// All modes below `fmax_hz`, found by bisection on the Wittrick-Williams
    /// count (no mode can be missed) and refined to a relative 1e-12
    /// (Illinois on the crossing eigenvalue of D(w), checked against J); shapes
    /// are the null vectors of D(w_n) on body coordinates.
    pub fn modes(&self, fmax_hz: f64) -> Result<Vec<Mode>, AssemblyError> {
        if !(fmax_hz.is_finite() && fmax_hz > 0.0) {
            return Err(super::invalid(
                "fmax",
                format!("{fmax_hz} Hz must be positive"),
            ));
        }
        let wmax = 2.0 * PI * fmax_hz;
        let total = self.count_modes_below(wmax)?;
        let lumped = self.lumped()?;
        let mut modes = Vec::with_capacity(total);
        let roots = self.isolate_and_refine(wmax, total)?;
        let exact = self.members.iter().any(|m| m.element.mass() > 0.0);
        type ClampedLoss = ((usize, usize), f64, Option<(f64, f64)>);
        let mut clamped_loss: Vec<ClampedLoss> = Vec::new();
        for (i, w) in roots.into_iter().enumerate() {
            let d = self.dynamic_stiffness(w, LossSelect::NONE)?;
            let n = d.n;
            let (vals, vecs) = sym_eigen(n, &d.re()).ok_or(AssemblyError::Singular {
                frequency_hz: w / (2.0 * PI),
            })?;
            // rank of this mode within its degenerate group
            let rank = modes
                .iter()
                .rev()
                .take_while(|m: &&Mode| (m.frequency_hz * 2.0 * PI - w).abs() <= 1e-9 * w)
                .count();
            let mut order: Vec<usize> = (0..n).collect();
            order.sort_by(|a, b| vals[*a].abs().total_cmp(&vals[*b].abs()));
            let c = order[rank.min(n - 1)];
            let mut x: Vec<f64> = (0..n).map(|r| vecs[r * n + c]).collect();
            let xmx: f64 = (0..n)
                .map(|r| x[r] * (0..n).map(|s| lumped.m[r * n + s] * x[s]).sum::<f64>())
                .sum();
            x.iter_mut().for_each(|v| *v /= xmx.sqrt());
            let mut mode = lumped.describe(i + 1, w / (2.0 * PI), x);
            let mut m_gen = 1.0;
            let mut pure = false;
            let mut info_member = None;
            if exact && w > 0.0 {
                let info = self.member_mode(w, &mode.shape, rank)?;
                m_gen = info.m_gen;
                pure = info.pure;
                info_member = info.member;
                if let Some((e, k)) = info.member {
                    mode.motion = MEMBER_MOTIONS[k].0.into();
                    mode.direction = MEMBER_MOTIONS[k].1.into();
                    mode.element = Some(self.members[e].name.clone());
                    mode.energy_fraction = info.fraction;
                }
                if pure {
                    // a member mode the bodies do not see: no body shape
                    mode.shape.iter_mut().for_each(|v| *v = 0.0);
                    mode.readout_effective_mass_kg = None;
                }
            }
            // A member's own mode, or a mode within 1e-4 of a member's
            // clamped-clamped frequency: there the member's end stiffness is
            // near its pole, |w_c^2 - w^2| is comparable to the loss angle
            // times w^2, and Im D(w_n) is no longer first order in the loss
            // (it saturates like 1/phi). The member's own clamped mode then
            // carries the loss and dilution.
            let mut clamped = None;
            if let Some((e, k)) = info_member {
                let t = self.tensions[e];
                let el = &self.members[e].element;
                let count = |w: f64| -> Result<usize, AssemblyError> {
                    Ok(el.clamped_modes_below_by_motion(w, t)?[k])
                };
                // the member's clamped frequency: w itself for a pure mode,
                // else the one within 1e-4 of w, if any
                let wc = if pure {
                    Some(w)
                } else {
                    let (lo, hi) = (w * (1.0 - 1e-4), w * (1.0 + 1e-4));
                    let n_lo = count(lo)?;
                    if count(hi)? > n_lo {
                        Some(first_jump(lo, hi, n_lo, count)?)
                    } else {
                        None
                    }
                };
                if let Some(wc) = wc {
                    // identical members' modes at one clamped frequency share
                    // the clamped mode's loss (within 1e-12: the clamped
                    // frequency's precision)
                    let key = (self.canonical_member(e), k);
                    let hit = clamped_loss
                        .iter()
                        .find(|(c, w0, _)| *c == key && (w0 - wc).abs() <= 1e-12 * wc);
                    clamped = Some(match hit {
                        Some((_, _, v)) => *v,
                        None => {
                            let v = el.clamped_mode_loss(wc, t, k);
                            clamped_loss.push((key, wc, v));
                            v
                        }
                    });
                }
            }
            match clamped {
                Some(Some((phi, dil))) => {
                    mode.loss_angle = Some(phi);
                    mode.q = (phi > 0.0).then(|| 1.0 / phi);
                    mode.dilution = Some(dil);
                }
                // the member cannot tell: Im D at the mode, unless no body sees it
                Some(None) if pure => {}
                _ if w > 0.0 => {
                    // loss from the imaginary part at the mode frequency, over
                    // the mode's whole kinetic energy (bodies and members)
                    let u: Vec<num_complex::Complex64> = mode
                        .shape
                        .iter()
                        .map(|v| num_complex::Complex64::new(*v, 0.0))
                        .collect();
                    let dl = self.dynamic_stiffness(w, LossSelect::ALL)?;
                    let phi = dl.im_form(&u) / (w * w * m_gen);
                    if phi.is_finite() {
                        mode.loss_angle = Some(phi);
                        mode.q = (phi > 0.0).then(|| 1.0 / phi);
                        mode.dilution = self.mode_dilution(w, &u, m_gen)?;
                    }
                }
                _ => {}
            }
            modes.push(mode);
        }
        Ok(group(modes))
    }
}

/// The frequency in (lo, hi) where a non-decreasing count first exceeds
/// `n_lo` (its value at `lo`), by bisection to a relative 1e-14.
fn first_jump(
    mut lo: f64,
    mut hi: f64,
    n_lo: usize,
    count: impl Fn(f64) -> Result<usize, AssemblyError>,
) -> Result<f64, AssemblyError> {
    while hi - lo > 1e-14 * hi {
        let mid = 0.5 * (lo + hi);
        if count(mid)? > n_lo {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Motion and direction of a member's own mode, by the index of
/// [`EndStiffness::clamped_modes_below_by_motion`](crate::dynamics::EndStiffness::clamped_modes_below_by_motion).
const MEMBER_MOTIONS: [(&str, &str); 4] = [
    ("bending", "x"),
    ("bending", "y"),
    ("axial", "z"),
    ("torsion", "rz"),
];

/// End degrees of freedom (global axes) of each motion of a vertical
/// member: bending in x-z (ux, ry), in y-z (uy, rx), axial (uz), torsion (rz).
const MOTION_DOFS: [&[usize]; 4] = [&[0, 4, 6, 10], &[1, 3, 7, 9], &[2, 8], &[5, 11]];

struct MemberModeInfo {
    /// (member, motion index) if the mode is a member's own mode
    member: Option<(usize, usize)>,
    /// share of the kinetic energy in that member and motion
    fraction: f64,
    /// at a member's clamped-clamped frequency, not seen by the bodies
    pure: bool,
    /// generalised mass of the body-normalised shape, -x^T dD/d(w^2) x
    m_gen: f64,
}

impl Assembly {
    /// The earliest member whose element is identical to member `e`'s at the
    /// same tension (following [`Assembly::twin`]), or `e`.
    fn canonical_member(&self, mut e: usize) -> usize {
        while let Some(i) = self.twin(e) {
            e = i;
        }
        e
    }

    /// The dilution factor of the mode with body shape `u` at `w`:
    /// sum over members of u_e^H Im D_e,bulk u_e / phi_bulk,e over
    /// w^2 m_gen (the members' elastic energy over the mode's potential
    /// energy, which equals its kinetic energy w^2 m_gen at resonance).
    fn mode_dilution(&self, w: f64, u: &[C], m_gen: f64) -> Result<Option<f64>, AssemblyError> {
        let bulk = LossSelect {
            surface: false,
            thermoelastic: false,
            ..LossSelect::ALL
        };
        if self.members.is_empty() {
            return Ok(None);
        }
        let parts = self.parts_global(w, bulk)?;
        let mut el = 0.0;
        for (e, m) in self.members.iter().enumerate() {
            match m.element.bulk_loss_angle() {
                Some(phi) if phi > 0.0 => el += self.dissipation(e, &parts[e], u) / phi,
                _ => return Ok(None),
            }
        }
        Ok(Some(el / (w * w * m_gen)))
    }

    /// Classify the mode at `w` with body shape `x` (x^T M x = 1): a
    /// member's own mode if it sits at a member's clamped-clamped frequency
    /// (the J0 count jumps there), or if the members hold more than half of
    /// the kinetic energy -x^T dD/d(w^2) x (finite difference of the
    /// loss-free member end stiffnesses).
    fn member_mode(&self, w: f64, x: &[f64], rank: usize) -> Result<MemberModeInfo, AssemblyError> {
        let tensions = self.tensions();
        let mut jumps = Vec::new();
        for (e, m) in self.members.iter().enumerate() {
            let a = m
                .element
                .clamped_modes_below_by_motion(w * (1.0 - 1e-9), tensions[e])?;
            let b = m
                .element
                .clamped_modes_below_by_motion(w * (1.0 + 1e-9), tensions[e])?;
            for k in 0..4 {
                if b[k] > a[k] {
                    jumps.push((e, k));
                }
            }
        }
        if !jumps.is_empty() {
            return Ok(MemberModeInfo {
                member: Some(jumps[rank % jumps.len()]),
                fraction: 1.0,
                pure: true,
                m_gen: f64::INFINITY,
            });
        }
        // a step that does not straddle a member's clamped frequency
        let total = |w: f64| -> Result<usize, AssemblyError> {
            let mut n = 0;
            for (e, m) in self.members.iter().enumerate() {
                n += m.element.clamped_modes_below(w, tensions[e])?;
            }
            Ok(n)
        };
        let mut h = 1e-7;
        while h > 1e-12 && total(w * (1.0 - h))? != total(w * (1.0 + h))? {
            h *= 0.1;
        }
        let (wl, wh) = (w * (1.0 - h), w * (1.0 + h));
        let dw2 = wh * wh - wl * wl;
        let q: Vec<C> = x.iter().map(|v| C::new(*v, 0.0)).collect();
        let mut m_gen = 1.0;
        let mut best = (0, 0, 0.0);
        // element-frame end stiffnesses at wl and wh, shared by identical
        // members (Member::same_as)
        let mut local: Vec<(usize, M12, M12)> = Vec::new();
        for (e, m) in self.members.iter().enumerate() {
            if m.element.mass() <= 0.0 {
                continue;
            }
            let ce = self.canonical_member(e);
            let pos = match local.iter().position(|x| x.0 == ce) {
                Some(p) => p,
                None => {
                    let el = &self.members[ce].element;
                    let dl = el.end_dynamic_stiffness(wl, tensions[ce], LossSelect::NONE)?;
                    let dh = el.end_dynamic_stiffness(wh, tensions[ce], LossSelect::NONE)?;
                    local.push((ce, dl, dh));
                    local.len() - 1
                }
            };
            let rotated;
            let (dl, dh) = match &self.frames[e] {
                None => (&local[pos].1, &local[pos].2),
                Some(r) => {
                    rotated = (
                        super::wire::rotate12(&local[pos].1, r),
                        super::wire::rotate12(&local[pos].2, r),
                    );
                    (&rotated.0, &rotated.1)
                }
            };
            let ut = self.end_motion(&m.top, &q);
            let ub = self.end_motion(&m.bottom, &q);
            let mut u = [0.0; 12];
            for i in 0..6 {
                u[i] = ut[i].re;
                u[6 + i] = ub[i].re;
            }
            let form = |idx: &[usize]| -> f64 {
                let mut s = 0.0;
                for &i in idx {
                    for &j in idx {
                        s -= u[i] * (dh[i][j].re - dl[i][j].re) * u[j];
                    }
                }
                s / dw2
            };
            let all: Vec<usize> = (0..12).collect();
            m_gen += form(&all);
            for (k, idx) in MOTION_DOFS.iter().enumerate() {
                let c = form(idx);
                if c > best.2 {
                    best = (e, k, c);
                }
            }
        }
        let member = (1.0 / m_gen < 0.5).then_some((best.0, best.1));
        Ok(MemberModeInfo {
            member,
            fraction: best.2 / m_gen,
            pure: false,
            m_gen,
        })
    }
}
