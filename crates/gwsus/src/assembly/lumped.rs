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

use super::wire::M12;
use super::{Assembly, AssemblyError, C, DOF_NAMES};
use crate::dynamics::LossSelect;
use crate::linalg::{generalized_sym_eigen, invert_spd, sym_eigen};
use crate::modes::{Direction, Dof, ModeMotion, MAX_MODES};
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::PI;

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

    /// An estimate of the number of natural frequencies below `omega`
    /// (rad/s), without evaluating D: the members' closed-form estimates of
    /// their clamped counts
    /// ([`EndStiffness::clamped_count_estimate`](crate::dynamics::EndStiffness::clamped_count_estimate))
    /// plus the body freedoms (by Wittrick-Williams, J = J0 + s(D) with
    /// s(D) at most the number of body coordinates). [`Assembly::modes`]
    /// refuses a limit where this exceeds [`MAX_MODES`].
    pub fn mode_count_estimate(&self, omega: f64) -> f64 {
        let j0: f64 = self
            .members
            .iter()
            .enumerate()
            .map(|(e, m)| m.element.clamped_count_estimate(omega, self.tensions[e]))
            .sum();
        j0 + self.n_dof() as f64
    }

    /// Number of natural frequencies strictly below `omega` (rad/s), by
    /// Wittrick-Williams: J0 of the members plus the negative eigenvalues of
    /// the loss-free D(w).
    ///
    /// At (within 4e-14 of) a member's clamped-clamped frequency w_c, where
    /// D(w) has a pole, the count is the limit from below, J(w_c-) (see
    /// [`Assembly::count_off_clamped`]): the modes of identical members that
    /// sit exactly at w_c are not below it.
    pub fn count_modes_below(&self, omega: f64) -> Result<usize, AssemblyError> {
        Ok(self.count_off_clamped(omega)?.j)
    }

    /// The Wittrick-Williams count at `omega` with its parts: the members'
    /// J0 and the inertia and determinant of the loss-free D(w).
    fn count_at(&self, omega: f64) -> Result<Count, AssemblyError> {
        let j0 = self.members_j0(omega)?;
        let inr = self.inertia_at(omega)?;
        Ok(Count {
            w: omega,
            j: j0 + inr.neg,
            j0,
            sign: inr.sign,
            log_det: inr.log_abs_det,
        })
    }

    /// s(D) and det D of the loss-free D(w) on body coordinates: Sylvester's
    /// law of inertia on the symmetric-indefinite LDL^T (Bunch-Kaufman),
    /// cheaper than the eigenvalues, and the product of its pivots.
    fn inertia_at(&self, omega: f64) -> Result<crate::element::chain::Inertia, AssemblyError> {
        let d = self.dynamic_stiffness(omega, LossSelect::NONE)?;
        let mut a = d.re();
        if !a.iter().all(|x| x.is_finite()) {
            return Err(AssemblyError::Singular {
                frequency_hz: omega / (2.0 * PI),
            });
        }
        Ok(crate::element::chain::sym_inertia(&mut a, d.n))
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

    /// The natural frequencies (rad/s) below `top.w`: intervals holding one
    /// root each are isolated by bisection on the Wittrick-Williams count J;
    /// each root is then refined by the Illinois method on det D(w) (where
    /// no member's clamped frequency lies in the interval), else by
    /// bisection on J. Relative precision 1e-13 or better.
    ///
    /// An interval holding a jump of the members' J0 (a member's
    /// clamped-clamped frequency w_c, where the modes of identical members
    /// that the bodies do not see sit) is first split at w_c: w_c is located
    /// by bisection on the cheap closed-form J0 alone, and J at w_c (1 -+
    /// 4e-14) gives the multiplicity there directly, instead of bisecting
    /// the whole group down to 1e-13 on the full count. J stays the
    /// arbiter: every interval's root count is a difference of J.
    ///
    /// The halves of every split are searched in parallel (rayon); each
    /// interval's result depends only on the interval, so the roots are the
    /// same for any number of threads.
    ///
    /// Also returns the clamped frequencies the search split at (sorted).
    fn isolate_and_refine(&self, top: Count) -> Result<(Vec<f64>, Vec<f64>), AssemblyError> {
        // J(0) = 0 by definition of the search; D(0) = K gives det D there
        let zero = Count {
            j: 0,
            j0: 0,
            ..self.count_at(0.0).unwrap_or(Count {
                w: 0.0,
                j: 0,
                j0: 0,
                sign: 0.0,
                log_det: f64::NEG_INFINITY,
            })
        };
        let mut found = self.isolate(Interval {
            lo: zero,
            hi: top,
            pole_lo: None,
            pole_hi: None,
        })?;
        found.roots.sort_by(f64::total_cmp);
        found.clamped.sort_by(f64::total_cmp);
        Ok((found.roots, found.clamped))
    }

    /// The roots in the interval `root`, by an explicit work list (no
    /// recursion: the depth of the split tree grows with the number of
    /// clamped frequencies below the limit, thousands at high frequency).
    /// Each round processes every pending interval in parallel (rayon) and
    /// collects the results in order; an interval's outcome depends on the
    /// interval alone, so the roots do not depend on the number of threads.
    fn isolate(&self, root: Interval) -> Result<Found, AssemblyError> {
        let mut found = Found {
            roots: Vec::new(),
            clamped: Vec::new(),
        };
        let mut pending = vec![root];
        while !pending.is_empty() {
            let steps: Vec<Result<Step, AssemblyError>> =
                pending.par_iter().map(|iv| self.isolate_step(iv)).collect();
            pending = Vec::new();
            for st in steps {
                match st? {
                    Step::Roots(r) => found.roots.extend(r),
                    Step::Split { parts, clamped } => {
                        pending.extend(parts);
                        found.clamped.extend(clamped);
                    }
                }
            }
        }
        Ok(found)
    }

    /// One step of [`Assembly::isolate`] on one interval: its roots, or the
    /// intervals it splits into (at a member clamped frequency, returned
    /// too, or at the midpoint).
    fn isolate_step(&self, iv: &Interval) -> Result<Step, AssemblyError> {
        let iv = *iv;
        let (lo, hi) = (iv.lo.w, iv.hi.w);
        let n = iv.hi.j.saturating_sub(iv.lo.j);
        if n == 0 {
            return Ok(Step::Roots(Vec::new()));
        }
        if hi - lo <= 1e-13 * hi {
            return Ok(Step::Roots(vec![0.5 * (lo + hi); n]));
        }
        if n == 1 && iv.lo.j0 == iv.hi.j0 {
            return Ok(Step::Roots(vec![self.refine(&iv)?]));
        }
        if let Some((a, b, pole)) = self.split_at_clamped(&iv)? {
            let left = Interval {
                hi: a,
                pole_hi: Some(pole),
                ..iv
            };
            let middle = Interval {
                lo: a,
                hi: b,
                pole_lo: None,
                pole_hi: None,
            };
            let right = Interval {
                lo: b,
                pole_lo: Some(pole),
                ..iv
            };
            return Ok(Step::Split {
                parts: vec![left, middle, right],
                clamped: Some(pole.w),
            });
        }
        if n == 1 {
            return Ok(Step::Roots(vec![self.refine(&iv)?]));
        }
        // with the members' J0 constant on [lo, hi] no clamped frequency is
        // inside and D(mid) is regular; else (a split at a clamped
        // frequency was not possible) the count moves off it
        let mid = 0.5 * (lo + hi);
        let mid = if iv.lo.j0 == iv.hi.j0 {
            self.count_at(mid)?
        } else {
            match self.count_off_clamped(mid)? {
                c if c.w > lo && c.w < hi => c,
                _ => self.count_at(mid)?,
            }
        };
        let left = Interval {
            hi: mid,
            pole_hi: None,
            ..iv
        };
        let right = Interval {
            lo: mid,
            pole_lo: None,
            ..iv
        };
        Ok(Step::Split {
            parts: vec![left, right],
            clamped: None,
        })
    }

    /// The Wittrick-Williams count at `omega`, or, where a member's
    /// clamped-clamped frequency w_c lies within [`CLAMPED_MARGIN`] of
    /// `omega` (relative) or D(omega) cannot be evaluated (a pole), at the
    /// first point below it, stepping down by twice the margin, that is
    /// clear of both. The returned count carries the point used (`w`).
    ///
    /// So a count at a clamped frequency is the limit from below, J(w_c-):
    /// the modes strictly below the limit, the member's clamped modes at w_c
    /// (the modes of identical members that the bodies do not see sit
    /// exactly there) and any mode within 2 [`CLAMPED_MARGIN`] below w_c
    /// left out, which is the margin the search splits at w_c with
    /// (w_c (1 -+ 4e-14)) and below the search's 1e-13 precision. Away from
    /// clamped frequencies this is [`Assembly::count_at`] itself.
    fn count_off_clamped(&self, omega: f64) -> Result<Count, AssemblyError> {
        let mut w = omega;
        let mut last = None;
        for _ in 0..64 {
            let lo = self.members_j0(w * (1.0 - CLAMPED_MARGIN))?;
            let hi = self.members_j0(w * (1.0 + CLAMPED_MARGIN))?;
            if lo == hi {
                match self.count_at(w) {
                    Ok(c) => return Ok(c),
                    Err(e) => last = Some(e),
                }
            }
            w *= 1.0 - 2.0 * CLAMPED_MARGIN;
        }
        match last {
            Some(e) => Err(e),
            None => self.count_at(w),
        }
    }

    /// The lowest member clamped-clamped frequency w_c in the interval,
    /// located by bisection on the members' J0 to 1e-14, as the counts at
    /// a, b = w_c (1 -+ 4e-14) and the pole of det D at w_c, or `None` if
    /// the members' J0 does not change in the interval or the counts are
    /// not monotonic (then plain bisection on J goes on).
    ///
    /// The order of the pole: det D times the members' clamped-clamped
    /// determinants is analytic (Wittrick & Williams 1971), with a zero of
    /// the order of the natural frequencies at w_c (J(b) - J(a)), while the
    /// clamped determinants vanish to the order of the clamped modes there
    /// (J0(b) - J0(a)); so det D has a pole of order the difference.
    fn split_at_clamped(
        &self,
        iv: &Interval,
    ) -> Result<Option<(Count, Count, Pole)>, AssemblyError> {
        let (lo, hi) = (iv.lo.w, iv.hi.w);
        if lo <= 0.0 || iv.hi.j0 <= iv.lo.j0 {
            return Ok(None);
        }
        let wc = first_jump(lo, hi, iv.lo.j0, |w| self.members_j0(w))?;
        let (a, b) = (wc * (1.0 - 4e-14), wc * (1.0 + 4e-14));
        if !(a > lo && b < hi) {
            return Ok(None);
        }
        let (ca, cb) = match (self.count_at(a), self.count_at(b)) {
            (Ok(ca), Ok(cb)) => (ca, cb),
            // D not evaluable there: plain bisection goes on
            _ => return Ok(None),
        };
        if !(iv.lo.j <= ca.j && ca.j <= cb.j && cb.j <= iv.hi.j) {
            return Ok(None);
        }
        let order = cb.j0 as i64 - ca.j0 as i64 - (cb.j as i64 - ca.j as i64);
        Ok(Some((
            ca,
            cb,
            Pole {
                w: wc,
                order: order as f64,
            },
        )))
    }

    /// The single root in `iv`. Without a member clamped frequency inside,
    /// J = J0 + s(D) with J0 constant, so each evaluation of D(w) gives the
    /// count, which keeps the bracket, and det D, whose sign changes at the
    /// root only; the Illinois method steps on det D times |w - w_c|^k for
    /// the clamped frequencies just outside the interval (the pole of order
    /// k there removed: analytic, where the sorted eigenvalues have kinks
    /// and det D alone a pole that stalls the secant). Every third step
    /// must halve the bracket, else it bisects. With a clamped frequency
    /// inside, bisection on J.
    fn refine(&self, iv: &Interval) -> Result<f64, AssemblyError> {
        let (mut lo, mut hi) = (iv.lo.w, iv.hi.w);
        let jlo = iv.lo.j;
        let j0 = iv.lo.j0;
        if j0 == iv.hi.j0 {
            let poles = [iv.pole_lo, iv.pole_hi];
            let log_g = |w: f64, log_det: f64| -> f64 {
                poles
                    .iter()
                    .flatten()
                    .fold(log_det, |l, p| l + p.order * (w - p.w).abs().ln())
            };
            let (llo, lhi) = (log_g(lo, iv.lo.log_det), log_g(hi, iv.hi.log_det));
            if llo.is_finite() && lhi.is_finite() && iv.lo.sign * iv.hi.sign < 0.0 {
                let r = llo.max(lhi);
                let mut flo = iv.lo.sign * (llo - r).exp();
                let mut fhi = iv.hi.sign * (lhi - r).exp();
                let mut side = 0i8;
                let mut width = hi - lo;
                let mut consistent = true;
                for it in 0..200 {
                    if hi - lo <= 1e-14 * hi {
                        break;
                    }
                    let mut w = hi - fhi * (hi - lo) / (fhi - flo);
                    if it % 3 == 2 {
                        if hi - lo > 0.5 * width {
                            w = f64::NAN;
                        }
                        width = hi - lo;
                    }
                    if !(w > lo && w < hi) {
                        w = 0.5 * (lo + hi);
                    }
                    let Ok(inr) = self.inertia_at(w) else {
                        // D not evaluable (a member's internal pole): the
                        // bisection on J below moves off it
                        consistent = false;
                        break;
                    };
                    let l = log_g(w, inr.log_abs_det);
                    let fw = if l.is_finite() {
                        inr.sign * (l - r).exp()
                    } else {
                        0.0
                    };
                    let jw = j0 + inr.neg;
                    if jw == jlo {
                        lo = w;
                        flo = fw;
                        if side == -1 {
                            fhi *= 0.5;
                        }
                        side = -1;
                    } else if jw == jlo + 1 {
                        hi = w;
                        fhi = fw;
                        if side == 1 {
                            flo *= 0.5;
                        }
                        side = 1;
                    } else {
                        consistent = false;
                        break;
                    }
                }
                if consistent {
                    // J(lo) = jlo and J(hi) = jlo + 1: the root is in (lo, hi]
                    return Ok(if flo.abs() < fhi.abs() { lo } else { hi });
                }
            }
        }
        for _ in 0..200 {
            if hi - lo <= 1e-13 * hi {
                break;
            }
            let c = self.count_off_clamped(0.5 * (lo + hi))?;
            let mid = if c.w > lo && c.w < hi {
                c
            } else {
                self.count_at(0.5 * (lo + hi))?
            };
            if mid.j > jlo {
                hi = mid.w;
            } else {
                lo = mid.w;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// All modes below `fmax_hz`, found by bisection on the Wittrick-Williams
    /// count (no mode can be missed) and refined to a relative 1e-13
    /// (Illinois on det D(w), bracketed by J); shapes are the null vectors
    /// of D(w_n) on body coordinates.
    ///
    /// The modes are independent once found: their shapes, classification
    /// and losses are computed in parallel (rayon) and collected in order,
    /// so the result does not depend on the number of threads.
    pub fn modes(&self, fmax_hz: f64) -> Result<Vec<Mode>, AssemblyError> {
        if !(fmax_hz.is_finite() && fmax_hz > 0.0) {
            return Err(super::invalid(
                "fmax",
                format!("{fmax_hz} Hz must be positive"),
            ));
        }
        let wmax = 2.0 * PI * fmax_hz;
        if !(wmax * wmax * 1e20).is_finite() {
            // w^2 M overflows D(w): no finite model has modes up there
            return Err(super::invalid(
                "fmax",
                format!("{fmax_hz} Hz: w^2 M overflows the dynamic stiffness; use a limit below 1e140 Hz"),
            ));
        }
        let estimate = self.mode_count_estimate(wmax);
        if estimate > MAX_MODES as f64 {
            return Err(super::invalid(
                "fmax",
                format!(
                    "{fmax_hz} Hz: about {estimate:.3e} modes lie below it (the members' \
                     closed-form clamped counts plus the body freedoms), more than the \
                     limit of {MAX_MODES} modes per search; use a lower limit"
                ),
            ));
        }
        // a limit at (within 4e-14 of) a member's clamped frequency counts
        // from below (Assembly::count_off_clamped)
        let top = self.count_off_clamped(wmax)?;
        let lumped = self.lumped()?;
        let (roots, split_at) = self.isolate_and_refine(top)?;
        // rank of each mode within its degenerate group: the modes just
        // below it within 1e-9
        let ranks: Vec<usize> = (0..roots.len())
            .map(|i| {
                let w = roots[i];
                roots[..i]
                    .iter()
                    .rev()
                    .take_while(|&&v| ((v / (2.0 * PI)) * 2.0 * PI - w).abs() <= 1e-9 * w)
                    .count()
            })
            .collect();
        let staged: Vec<Result<Staged, AssemblyError>> = roots
            .par_iter()
            .zip(ranks.par_iter())
            .enumerate()
            .map(|(i, (&w, &rank))| self.stage_mode(&lumped, &split_at, i, w, rank))
            .collect();
        let staged = staged.into_iter().collect::<Result<Vec<_>, _>>()?;
        // identical members' modes at one clamped frequency share the clamped
        // mode's loss (within 1e-12: the clamped frequency's precision): the
        // first mode in order of frequency asks for it
        type ClampedAt = ((usize, usize), usize, f64);
        let mut wanted: Vec<ClampedAt> = Vec::new();
        let which: Vec<Option<usize>> = staged
            .iter()
            .map(|s| {
                s.clamped_at.map(|(e, k, wc)| {
                    let key = (self.canonical_member(e), k);
                    match wanted
                        .iter()
                        .position(|(c, _, w0)| *c == key && (w0 - wc).abs() <= 1e-12 * wc)
                    {
                        Some(p) => p,
                        None => {
                            wanted.push((key, e, wc));
                            wanted.len() - 1
                        }
                    }
                })
            })
            .collect();
        let clamped_loss: Vec<Option<(f64, f64)>> = wanted
            .par_iter()
            .map(|&((_, k), e, wc)| {
                self.members[e]
                    .element
                    .clamped_mode_loss(wc, self.tensions[e], k)
            })
            .collect();
        let modes: Vec<Result<Mode, AssemblyError>> = staged
            .into_par_iter()
            .zip(which.into_par_iter())
            .map(|(s, c)| self.finish_mode(s, c.map(|p| clamped_loss[p])))
            .collect();
        Ok(group(modes.into_iter().collect::<Result<Vec<_>, _>>()?))
    }

    /// Shape and classification of the mode at the root `w` (index `i`,
    /// `rank` within a degenerate group), and the member clamped frequency
    /// whose clamped mode carries its loss, if any.
    fn stage_mode(
        &self,
        lumped: &LumpedModel,
        split_at: &[f64],
        i: usize,
        w: f64,
        rank: usize,
    ) -> Result<Staged, AssemblyError> {
        let exact = self.members.iter().any(|m| m.element.mass() > 0.0);
        // a pure member mode sits at the member's clamped frequency, the
        // pole of its D: a point a few rounding steps off gives the shape
        let d = match self.dynamic_stiffness(w, LossSelect::NONE) {
            Ok(d) => d,
            Err(e) => [1.0 + 4e-16, 1.0 - 4e-16, 1.0 + 1e-15, 1.0 - 1e-15]
                .iter()
                .find_map(|f| self.dynamic_stiffness(w * f, LossSelect::NONE).ok())
                .ok_or(e)?,
        };
        let n = d.n;
        let (vals, vecs) = sym_eigen(n, &d.re()).ok_or(AssemblyError::Singular {
            frequency_hz: w / (2.0 * PI),
        })?;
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
                (mode.motion, mode.direction) = MEMBER_MOTIONS[k];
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
        let mut clamped_at = None;
        if let Some((e, k)) = info_member {
            let t = self.tensions[e];
            let el = &self.members[e].element;
            let count = |w: f64| -> Result<usize, AssemblyError> {
                Ok(el.clamped_modes_below_by_motion(w, t)?[k])
            };
            // the member's clamped frequency: w itself for a pure mode,
            // else the first one of this motion within 1e-4 of w, if any:
            // a clamped frequency the search split at when this motion's
            // count jumps there first (within its 4e-14), else by bisection
            let wc = if pure {
                Some(w)
            } else {
                let (lo, hi) = (w * (1.0 - 1e-4), w * (1.0 + 1e-4));
                let n_lo = count(lo)?;
                let mut known = None;
                let start = split_at.partition_point(|&c| c <= lo);
                for &c in split_at[start..].iter().take_while(|&&c| c < hi) {
                    if count(c * (1.0 - 4e-14))? > n_lo {
                        break;
                    }
                    if count(c * (1.0 + 4e-14))? > n_lo {
                        known = Some(c);
                        break;
                    }
                }
                match known {
                    Some(c) => Some(c),
                    None if count(hi)? > n_lo => Some(first_jump(lo, hi, n_lo, count)?),
                    None => None,
                }
            };
            clamped_at = wc.map(|wc| (e, k, wc));
        }
        Ok(Staged {
            mode,
            w,
            m_gen,
            pure,
            clamped_at,
        })
    }

    /// The loss angle and dilution of a staged mode: its member's clamped
    /// mode's (`clamped`, where it has one), else from Im D(w_n).
    fn finish_mode(
        &self,
        s: Staged,
        clamped: Option<Option<(f64, f64)>>,
    ) -> Result<Mode, AssemblyError> {
        let Staged {
            mut mode,
            w,
            m_gen,
            pure,
            ..
        } = s;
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
        Ok(mode)
    }
}

/// One evaluation of the Wittrick-Williams count at `w`: J(w), its J0 part,
/// and the sign and log |det| of the loss-free D(w) from the same LDL^T.
#[derive(Clone, Copy, Debug)]
struct Count {
    w: f64,
    j: usize,
    j0: usize,
    sign: f64,
    log_det: f64,
}

/// A members' clamped-clamped frequency just outside a search interval and
/// the order of the pole of det D(w) there.
#[derive(Clone, Copy, Debug)]
struct Pole {
    w: f64,
    order: f64,
}

/// A search interval (lo, hi) with the counts at its ends and the poles of
/// det D next to them.
#[derive(Clone, Copy, Debug)]
struct Interval {
    lo: Count,
    hi: Count,
    pole_lo: Option<Pole>,
    pole_hi: Option<Pole>,
}

/// Relative distance from a member's clamped-clamped frequency within which
/// the mode search does not evaluate D(w) (see
/// [`Assembly::count_off_clamped`]): the margin the search splits at a
/// clamped frequency with.
const CLAMPED_MARGIN: f64 = 4e-14;

/// The outcome of one step of the search on one interval.
enum Step {
    /// the roots in the interval
    Roots(Vec<f64>),
    /// the intervals it splits into, and the clamped frequency split at
    Split {
        parts: Vec<Interval>,
        clamped: Option<f64>,
    },
}

/// What the search found in an interval: the roots, and the clamped
/// frequencies it split at.
struct Found {
    roots: Vec<f64>,
    clamped: Vec<f64>,
}

/// A mode between the search and its loss (see [`Assembly::modes`]).
struct Staged {
    mode: Mode,
    w: f64,
    m_gen: f64,
    pure: bool,
    /// (member, motion, clamped frequency) whose clamped mode's loss the
    /// mode takes
    clamped_at: Option<(usize, usize, f64)>,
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
const MEMBER_MOTIONS: [(ModeMotion, Direction); 4] = [
    (ModeMotion::Bending, Direction::X),
    (ModeMotion::Bending, Direction::Y),
    (ModeMotion::Axial, Direction::Z),
    (ModeMotion::Torsion, Direction::Rz),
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
    /// The dilution factor of the mode with body shape `u` at `w`:
    /// sum over members of u_e^H Im D_e,bulk u_e / phi_bulk,e over
    /// w^2 m_gen (the members' elastic energy over the mode's potential
    /// energy, which equals its kinetic energy w^2 m_gen at resonance).
    ///
    /// Each member's bulk dissipation is that of its own sections
    /// ([`EndStiffness::bulk_dissipation_stiffness`](crate::dynamics::EndStiffness::bulk_dissipation_stiffness):
    /// a blade in series is loss-free there, its energy being a spring's);
    /// identical members at one tension ([`Assembly::twin`]) share it.
    fn mode_dilution(&self, w: f64, u: &[C], m_gen: f64) -> Result<Option<f64>, AssemblyError> {
        if self.members.is_empty() {
            return Ok(None);
        }
        let full = self.full_subspace();
        let mut el = 0.0;
        let mut local: Vec<M12> = Vec::with_capacity(self.members.len());
        for (e, m) in self.members.iter().enumerate() {
            let phi = match m.element.bulk_loss_angle() {
                Some(phi) if phi > 0.0 => phi,
                _ => return Ok(None),
            };
            let d = match self.twin(e) {
                Some(i) => local[i],
                None => m.element.bulk_dissipation_stiffness(w, self.tensions[e])?,
            };
            local.push(d);
            let g = match &self.frames[e] {
                None => d,
                Some(r) => super::wire::rotate12(&d, r),
            };
            el += full.dissipation(e, &g, u) / phi;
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
        // identical members at the same tension (Member::same_as) share
        // their counts
        let mut per: Vec<Option<([usize; 4], [usize; 4])>> = vec![None; self.members.len()];
        for (e, m) in self.members.iter().enumerate() {
            let (a, b) = match self.twin(e).and_then(|i| per[i]) {
                Some(ab) => ab,
                None => (
                    m.element
                        .clamped_modes_below_by_motion(w * (1.0 - 1e-9), tensions[e])?,
                    m.element
                        .clamped_modes_below_by_motion(w * (1.0 + 1e-9), tensions[e])?,
                ),
            };
            per[e] = Some((a, b));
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
        // The relative step: the difference quotient carries the rounding of
        // D (eps |D| / (h w^2 m), large at low frequency where the static
        // stiffness dominates D) and a truncation error (h / delta)^2 from
        // the members' clamped frequencies (the poles of D) at a relative
        // distance delta. So h = 1e-5 delta, from 1e-4 for no clamped
        // frequency within a factor 11 down to 1e-7 within 1 %, and never a
        // step that straddles a clamped frequency.
        let total = |w: f64| self.members_j0(w);
        let mut h = 1e-4;
        for delta in [10.0, 1.0, 0.1] {
            if total(w / (1.0 + delta))? == total(w * (1.0 + delta))? {
                break;
            }
            h *= 0.1;
        }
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
