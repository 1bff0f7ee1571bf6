//! Fast spectra of lumped assemblies: the first-order loss form and the
//! coupled subsystem.
//!
//! When every member is massless (the lumped model: massless wires, blades
//! on them, springs), frequency enters the dynamic stiffness only through
//! the bodies' inertia and the loss angles. Each member's end stiffness is
//! then, to first order in its loss angles phi_c (one per section and
//! motion, one per blade; [`EndStiffness::loss_channels`]),
//!
//! ```text
//! D_e(w) = K_e + i sum_c phi_c(w) G_e,c          G_e,c = Im D_e(phi_c = h) / h
//! ```
//!
//! with K_e and G_e,c real and frequency-independent (G_e,c by complex
//! step: one evaluation with phi_c = h = 1e-20, exact to order h^2). Springs
//! are exactly of this form (K (1 + i phi(w))). The assembly's
//!
//! ```text
//! D(w) = K_0 - w^2 M + i sum_c phi_c(w) G_c
//! ```
//!
//! is built once; each frequency then costs the loss angles (a few
//! floating-point operations per channel, [`crate::material::loss::LossLaw`]),
//! one combination of small real matrices and one complex solve. The direct
//! path evaluates every member with complex moduli E (1 + i phi) at every
//! frequency; the two differ at relative order phi^2 (below 2e-6 for the
//! largest loss angle of the aLIGO quad, the steel wires' thermoelastic
//! peak of 1.2e-3; test `linear_form_matches_the_direct_evaluation`), which
//! is the accuracy of the structural-damping model itself.
//!
//! ## The coupled subsystem
//! A response needs only the body coordinates that the drive, the probe
//! and the readout reach through the stiffness, mass and loss matrices. In
//! a mirror-symmetric suspension the longitudinal-pitch (L, P: x and
//! rotation about y), transverse-roll (T, R: y and rotation about x),
//! vertical (V: z) and yaw (Y: rotation about z) families of all bodies are
//! decoupled, so a longitudinal response solves 2 coordinates per body
//! instead of 6 (8 instead of 24 for a quad). Two coordinates are taken as
//! coupled when an entry exceeds 1e-12 of the geometric mean of its
//! diagonal entries in K_0, M or any G_c. Every one of these matrices is a
//! sum of positive semi-definite member contributions (K_0 plus the
//! tension's geometric stiffness), for which |A_ij| <= sqrt(A_ii A_jj)
//! term by term, so the rounding residue of the mirror cancellations is of
//! order 1e-16 of that mean: the threshold separates it from any real
//! coupling by four orders of magnitude. The kept subsystem is solved
//! exactly as the full one would be; what is dropped is rounding residue.
//! Test `coupled_subsystem_matches_the_full_solve` compares with the full
//! 24-coordinate solve (1e-12).

use super::{Assembly, AssemblyError};
use crate::constants::K_B;
use crate::dynamics::LossSelect;
use crate::linalg::{solve_augmented, CMat};
use num_complex::Complex64;
use rayon::prelude::*;
use std::f64::consts::PI;
use std::sync::{Arc, Mutex, OnceLock};

type C = Complex64;

/// The complex step for the channel matrices.
const STEP: f64 = 1e-20;

/// Relative size of an off-diagonal entry below which two coordinates are
/// taken as uncoupled (module documentation).
const COUPLING_TOL: f64 = 1e-12;

/// Longest frequency grid whose merged channels and solves
/// [`Cache`] keeps (about 0.4 kB a point for the quad's readout subsystem).
const CACHE_MAX_POINTS: usize = 1 << 16;

/// Work shared between calls on one assembly (an [`Assembly`] does not
/// change once built, so nothing here goes stale): the first-order loss
/// form, built on first use, and the last lumped spectrum, that is the
/// frequencies, the subsystem, its merged channels ([`Reduced::merge`])
/// and the solutions for one right-hand side. A transfer function then
/// the thermal noise on the same frequencies (the force at the readout,
/// pygwinc's suspension job in two calls) solve once per frequency, as
/// [`Assembly::transfer_and_noise`] does. A hit repeats nothing but the
/// lookup: the reused numbers are the ones the call would compute, bit for
/// bit (the same operations on the same inputs).
#[derive(Default)]
pub(crate) struct Cache {
    /// the first-order form ([`LinearModel::new`])
    linear: OnceLock<Result<Option<LinearModel>, AssemblyError>>,
    /// the last spectrum on a subsystem without a ground column
    last: Mutex<Option<Arc<Spectrum>>>,
}

impl std::fmt::Debug for Cache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Cache")
            .field("linear", &self.linear.get().is_some())
            .finish_non_exhaustive()
    }
}

/// One spectrum's frequency-dependent work on a subsystem ([`Cache`]).
struct Spectrum {
    /// the frequencies, Hz
    freqs: Vec<f64>,
    /// the subsystem's coordinates
    idx: Vec<usize>,
    /// its merged channels at `freqs`
    merged: Arc<Merged>,
    /// a right-hand side on `idx` and the solution at every frequency
    /// (frequency-major, `idx.len()` values each), once one was solved
    solves: Option<(Vec<C>, Arc<Vec<C>>)>,
}

/// Bitwise equality of two grids (no tolerance: a hit must repeat the
/// call exactly).
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

impl Cache {
    /// The last spectrum if it was on `freqs` and the coordinates `idx`.
    fn lookup(&self, freqs: &[f64], idx: &[usize]) -> Option<Arc<Spectrum>> {
        let last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        last.as_ref()
            .filter(|s| s.idx == idx && same_bits(&s.freqs, freqs))
            .cloned()
    }

    /// Keep a spectrum (replacing the last one), if the grid is not too long.
    fn store(&self, s: Spectrum) {
        if s.freqs.len() <= CACHE_MAX_POINTS {
            *self.last.lock().unwrap_or_else(|e| e.into_inner()) = Some(Arc::new(s));
        }
    }
}

/// Where a group of channels gets its loss angles.
#[derive(Clone, Copy, Debug)]
enum Source {
    /// a member (and its identical twins)
    Member(usize),
    /// a spring
    Spring(usize),
}

/// One part's channel matrices over bodies and ground (nf x nf, row-major).
#[derive(Debug)]
struct PartChannels {
    /// the group whose loss angles the part uses
    group: usize,
    /// one matrix per channel of the group
    mats: Vec<Vec<f64>>,
}

/// The first-order loss form of a lumped assembly over all coordinates.
#[derive(Debug)]
pub(crate) struct LinearModel {
    /// body coordinates
    n: usize,
    /// body and ground coordinates
    nf: usize,
    /// loss-free stiffness over bodies and ground (with the geometric
    /// stiffness), nf x nf
    k0: Vec<f64>,
    /// mass over bodies, n x n
    mass: Vec<f64>,
    /// the groups of identical loss angles, and where each starts in the
    /// flat channel list
    groups: Vec<(Source, usize)>,
    /// number of channels of all groups
    n_channels: usize,
    /// per part (members then springs)
    parts: Vec<PartChannels>,
    /// per flat channel: the matrices of the parts sharing it, summed
    /// (nf x nf)
    summed: Vec<Vec<f64>>,
    /// body-coordinate couplings (n x nf): `coupled[i * nf + j]`
    coupled: Vec<bool>,
}

/// Whether |a_ij| is more than rounding residue (module documentation).
fn couples(a: &[f64], nf: usize, i: usize, j: usize) -> bool {
    let v = a[i * nf + j].abs();
    v > 0.0 && v > COUPLING_TOL * (a[i * nf + i].abs() * a[j * nf + j].abs()).sqrt()
}

impl LinearModel {
    /// The first-order form of `a`, or `None` if a member has mass (its
    /// stiffness depends on frequency beyond the loss angles).
    pub(crate) fn new(a: &Assembly) -> Result<Option<LinearModel>, AssemblyError> {
        if a.members
            .iter()
            .any(|m| m.element.loss_channels().is_none())
        {
            return Ok(None);
        }
        let n = a.n_dof();
        let nf = n + 6;
        let ne = a.members.len();
        let full = |d: &CMat| d.a.iter().map(|z| z.re).collect::<Vec<f64>>();
        // K_0: the loss-free lumped stiffness (w = 0 leaves no inertia)
        let k0 = full(&a.dynamic_stiffness_full(0.0, LossSelect::NONE)?);
        let mass = a.mass_matrix();
        let mut groups = Vec::new();
        let mut group_of = vec![0; ne];
        // index into `local` of each member group
        let mut local_of = Vec::new();
        let mut n_channels = 0;
        // element-frame channel matrices of each distinct member
        let mut local: Vec<Vec<[[C; 12]; 12]>> = Vec::new();
        for e in 0..ne {
            if let Some(i) = a.twin(e) {
                group_of[e] = group_of[i];
                continue;
            }
            let el = &a.members[e].element;
            let nc = el.loss_channels().unwrap_or(0);
            let mut phi = vec![0.0; nc];
            let mut mats = Vec::with_capacity(nc);
            for c in 0..nc {
                phi[c] = STEP;
                let d = el.stiffness_with_losses(a.tensions[e], &phi)?;
                phi[c] = 0.0;
                let mut g = [[C::new(0.0, 0.0); 12]; 12];
                for (gr, dr) in g.iter_mut().zip(&d) {
                    for (gv, dv) in gr.iter_mut().zip(dr) {
                        *gv = C::new(dv.im / STEP, 0.0);
                    }
                }
                mats.push(g);
            }
            group_of[e] = groups.len();
            local_of.push(local.len());
            groups.push((Source::Member(e), n_channels));
            n_channels += nc;
            local.push(mats);
        }
        let mut parts = Vec::with_capacity(ne + a.springs.len());
        for e in 0..ne {
            let g = group_of[e];
            let li = local_of[g];
            let mats = local[li]
                .iter()
                .map(|g| {
                    let g = match a.frames[e] {
                        None => *g,
                        Some(r) => super::wire::rotate12(g, &r),
                    };
                    let mut out = CMat::zeros(nf);
                    a.scatter(&g, a.part_ends(e), &mut out, false);
                    full(&out)
                })
                .collect();
            parts.push(PartChannels { group: g, mats });
        }
        for s in 0..a.springs.len() {
            let g = a.spring_global(s, 0.0, LossSelect::NONE);
            let mut out = CMat::zeros(nf);
            a.scatter(&g, a.part_ends(ne + s), &mut out, false);
            parts.push(PartChannels {
                group: groups.len(),
                mats: vec![full(&out)],
            });
            groups.push((Source::Spring(s), n_channels));
            n_channels += 1;
        }
        // what enters D: each channel's matrix summed over the parts that
        // share its loss angle (mirror images cancel only in the sum)
        let mut summed = vec![vec![0.0; nf * nf]; n_channels];
        for pc in &parts {
            let off = groups[pc.group].1;
            for (c, m) in pc.mats.iter().enumerate() {
                for (s, v) in summed[off + c].iter_mut().zip(m) {
                    *s += v;
                }
            }
        }
        let mut coupled = vec![false; n * nf];
        for i in 0..n {
            for j in 0..nf {
                coupled[i * nf + j] = i == j
                    || couples(&k0, nf, i, j)
                    || (j < n && {
                        let v = mass[i * n + j].abs();
                        v > 0.0
                            && v > COUPLING_TOL
                                * (mass[i * n + i].abs() * mass[j * n + j].abs()).sqrt()
                    })
                    || summed.iter().any(|m| couples(m, nf, i, j));
            }
        }
        Ok(Some(LinearModel {
            n,
            nf,
            k0,
            mass,
            groups,
            n_channels,
            parts,
            summed,
            coupled,
        }))
    }
}

impl LinearModel {
    /// Channel loss angles of every group at `omega` for the selection.
    fn angles(&self, a: &Assembly, omega: f64, loss: LossSelect, out: &mut [f64]) {
        for (g, &(src, off)) in self.groups.iter().enumerate() {
            let end = self.groups.get(g + 1).map_or(self.n_channels, |x| x.1);
            match src {
                Source::Member(e) => {
                    a.members[e]
                        .element
                        .channel_loss_angles(omega, loss, &mut out[off..end])
                }
                Source::Spring(s) => out[off] = a.spring_loss_angle(s, omega, loss),
            }
        }
    }

    /// The loss angles with all losses at every frequency (a row per
    /// frequency) of the groups that own a channel of `red` (the others
    /// are left zero: [`Reduced::merge`] does not read them).
    fn angle_table(&self, a: &Assembly, red: &Reduced, freqs_hz: &[f64]) -> Vec<f64> {
        let mut need = vec![false; self.groups.len()];
        for (c, _, _) in &red.chans {
            need[self.groups.partition_point(|g| g.1 <= *c) - 1] = true;
        }
        let mut t = vec![0.0; freqs_hz.len() * self.n_channels];
        if self.n_channels > 0 {
            t.par_chunks_mut(self.n_channels)
                .zip(freqs_hz)
                .for_each(|(row, f)| {
                    let omega = 2.0 * PI * f;
                    for (g, &(src, off)) in self.groups.iter().enumerate() {
                        if !need[g] {
                            continue;
                        }
                        let end = self.groups.get(g + 1).map_or(self.n_channels, |x| x.1);
                        match src {
                            Source::Member(e) => a.members[e].element.channel_loss_angles(
                                omega,
                                LossSelect::ALL,
                                &mut row[off..end],
                            ),
                            Source::Spring(s) => {
                                row[off] = a.spring_loss_angle(s, omega, LossSelect::ALL)
                            }
                        }
                    }
                });
        }
        t
    }

    /// The merged channels of `red` at `freqs_hz` ([`Reduced::merge`]).
    fn merged(&self, a: &Assembly, red: &Reduced, freqs_hz: &[f64]) -> Merged {
        red.merge(&self.angle_table(a, red, freqs_hz), self.n_channels)
    }

    /// The body coordinates reached from `seeds` through the couplings,
    /// ascending.
    fn closure(&self, seeds: impl IntoIterator<Item = usize>) -> Vec<usize> {
        let mut on = vec![false; self.n];
        let mut stack: Vec<usize> = seeds.into_iter().collect();
        while let Some(i) = stack.pop() {
            if on[i] {
                continue;
            }
            on[i] = true;
            for j in 0..self.n {
                if !on[j] && self.coupled[i * self.nf + j] {
                    stack.push(j);
                }
            }
        }
        (0..self.n).filter(|&i| on[i]).collect()
    }

    /// The subsystem over the coordinates reached from the nonzero entries
    /// of `vectors` (length n) and, for a ground drive, from ground
    /// coordinate `ground`. `by_part`: keep each part's channel matrices
    /// (for a breakdown by element).
    fn reduce(
        &self,
        a: &Assembly,
        vectors: &[&[f64]],
        ground: Option<usize>,
        by_part: bool,
    ) -> Reduced {
        let mut seeds: Vec<usize> = vectors
            .iter()
            .flat_map(|v| v.iter().enumerate().filter(|x| *x.1 != 0.0).map(|x| x.0))
            .collect();
        if let Some(g) = ground {
            seeds.extend((0..self.n).filter(|&i| self.coupled[i * self.nf + self.n + g]));
        }
        let idx = self.closure(seeds);
        let ns = idx.len();
        let mut cols = idx.clone();
        if let Some(g) = ground {
            cols.push(self.n + g);
        }
        let pick = |m: &[f64], width: usize, cols: &[usize]| -> Vec<f64> {
            idx.iter()
                .flat_map(|&i| cols.iter().map(move |&j| m[i * width + j]))
                .collect()
        };
        let k0 = pick(&self.k0, self.nf, &cols);
        // mass on the same ns x nc layout (no inertia in a ground column)
        let mass: Vec<f64> = idx
            .iter()
            .flat_map(|&i| {
                cols.iter().map(move |&j| {
                    if j < self.n {
                        self.mass[i * self.n + j]
                    } else {
                        0.0
                    }
                })
            })
            .collect();
        let temps: Vec<f64> = (0..self.parts.len())
            .map(|p| a.part_temperature(p))
            .collect();
        let uniform = temps.iter().all(|t| *t == temps[0]);
        // per flat channel: the sum over parts (ns x nc) and, with unequal
        // temperatures, the temperature-weighted sum (ns x ns)
        let sum: Vec<Vec<f64>> = self
            .summed
            .iter()
            .map(|m| pick(m, self.nf, &cols))
            .collect();
        let mut tsum = vec![vec![0.0; if uniform { 0 } else { ns * ns }]; self.n_channels];
        let mut parts = Vec::new();
        for (p, pc) in self.parts.iter().enumerate() {
            let off = self.groups[pc.group].1;
            let mut mine = Vec::new();
            for (c, m) in pc.mats.iter().enumerate() {
                if !by_part && uniform {
                    break;
                }
                let sq = pick(m, self.nf, &idx);
                if sq.iter().all(|v| *v == 0.0) {
                    continue;
                }
                if !uniform {
                    for (s, v) in tsum[off + c].iter_mut().zip(&sq) {
                        *s += temps[p] * v;
                    }
                }
                if by_part {
                    mine.push((off + c, sq));
                }
            }
            parts.push(mine);
        }
        let chans = sum
            .into_iter()
            .zip(tsum)
            .enumerate()
            .filter(|(_, (s, _))| s.iter().any(|v| *v != 0.0))
            .map(|(c, (s, t))| (c, s, t))
            .collect();
        Reduced {
            idx,
            ground: ground.is_some(),
            k0,
            mass,
            chans,
            parts,
            temps,
            uniform,
        }
    }
}

/// A coupled subsystem of a [`LinearModel`] (module documentation).
struct Reduced {
    /// the body coordinates kept, ascending
    idx: Vec<usize>,
    /// whether the last column is a ground coordinate (a ground drive)
    ground: bool,
    /// K_0 restricted, ns x nc
    k0: Vec<f64>,
    /// M restricted, ns x nc (zero in a ground column)
    mass: Vec<f64>,
    /// (flat channel, sum of G over parts ns x nc, temperature-weighted sum
    /// ns x ns or empty when all temperatures are equal)
    chans: Vec<(usize, Vec<f64>, Vec<f64>)>,
    /// per part: (flat channel, G ns x ns), when asked for
    parts: Vec<Vec<(usize, Vec<f64>)>>,
    /// per part temperature, K
    temps: Vec<f64>,
    /// whether all parts are at one temperature
    uniform: bool,
}

impl Reduced {
    fn ns(&self) -> usize {
        self.idx.len()
    }

    fn nc(&self) -> usize {
        self.idx.len() + usize::from(self.ground)
    }

    /// The channels merged for a spectrum at the frequencies whose loss
    /// angles (all losses) are `table` (row per frequency, n_channels
    /// wide): a channel whose angle is the same at every frequency joins
    /// the constant part, and channels with bitwise equal angles at every
    /// frequency (the two bending planes of a round fibre, identical
    /// sections, the same material law in several places) share one
    /// matrix. Exact: the sum over channels is only regrouped.
    fn merge(&self, table: &[f64], n_channels: usize) -> Merged {
        let (ns, nc) = (self.ns(), self.nc());
        let nt = if self.uniform { 0 } else { ns * ns };
        let column =
            |c: usize| -> Vec<f64> { table.chunks_exact(n_channels).map(|r| r[c]).collect() };
        let mut m = Merged {
            im0: vec![0.0; ns * nc],
            t0: vec![0.0; nt],
            chans: Vec::new(),
        };
        // the merged matrices, dense while they are summed
        let mut dense: Vec<Vec<f64>> = Vec::new();
        let add = |acc: &mut [f64], x: &[f64], scale: f64| {
            for (a, v) in acc.iter_mut().zip(x) {
                *a += scale * v;
            }
        };
        for (c, g, t) in &self.chans {
            let col = column(*c);
            let Some(&first) = col.first() else { continue };
            if col.iter().all(|v| v.to_bits() == first.to_bits()) {
                add(&mut m.im0, g, first);
                add(&mut m.t0, t, first);
                continue;
            }
            // the first merged channel with bitwise the same angles
            let k = match m.chans.iter().position(|ch| same_bits(&ch.0, &col)) {
                Some(k) => k,
                None => {
                    m.chans.push((col, Vec::new(), vec![0.0; nt]));
                    dense.push(vec![0.0; ns * nc]);
                    m.chans.len() - 1
                }
            };
            add(&mut dense[k], g, 1.0);
            add(&mut m.chans[k].2, t, 1.0);
        }
        for (ch, d) in m.chans.iter_mut().zip(dense) {
            ch.1 = d
                .iter()
                .enumerate()
                .filter(|x| *x.1 != 0.0)
                .map(|(e, v)| (e, *v))
                .collect();
        }
        m
    }

    /// Fill the augmented system [D(w) | b] (ns x (ns + 1), row-major) at
    /// frequency `k` of the merged channels in `z`, and Im D(w) (ns x nc)
    /// in `im`. The right-hand side is `rhs` on the kept coordinates, or
    /// minus D's ground column for a ground drive.
    fn fill(&self, m: &Merged, k: usize, omega: f64, rhs: &[C], im: &mut [f64], z: &mut [C]) {
        let (ns, nc) = (self.ns(), self.nc());
        let w2 = omega * omega;
        Self::fill_im(m, k, im);
        for i in 0..ns {
            let row = &mut z[i * (ns + 1)..(i + 1) * (ns + 1)];
            for j in 0..nc {
                let e = i * nc + j;
                row[j] = C::new(self.k0[e] - w2 * self.mass[e], im[e]);
            }
            row[ns] = if self.ground { -row[ns] } else { rhs[i] };
        }
    }

    /// Im D(w) (ns x nc) at frequency `k` of the merged channels.
    fn fill_im(m: &Merged, k: usize, im: &mut [f64]) {
        im.copy_from_slice(&m.im0);
        for (angle, g, _) in &m.chans {
            let p = angle[k];
            if p != 0.0 {
                for &(e, gv) in g {
                    im[e] += p * gv;
                }
            }
        }
    }

    /// sum_p T_p u^H Im(D_p) u over all parts (the FDT numerator) at
    /// frequency `k`; `im` as from [`Reduced::fill`].
    fn dissipation(&self, m: &Merged, k: usize, im: &[f64], u: &[C]) -> f64 {
        let ns = self.ns();
        if self.uniform {
            return self.temps.first().copied().unwrap_or(0.0) * quad_form(im, ns, self.nc(), u);
        }
        quad_form(&m.t0, ns, ns, u)
            + m.chans
                .iter()
                .map(|(angle, _, t)| angle[k] * quad_form(t, ns, ns, u))
                .sum::<f64>()
    }

    /// Scratch space for one frequency.
    fn work(&self, n_channels: usize) -> Work {
        Work {
            phi: vec![0.0; n_channels],
            im: vec![0.0; self.ns() * self.nc()],
            z: vec![C::new(0.0, 0.0); self.ns() * (self.ns() + 1)],
        }
    }

    /// Solve at frequency `k` (`omega`) of the merged channels: the
    /// solution is left in the last column of `w.z`.
    fn solve(
        &self,
        m: &Merged,
        k: usize,
        omega: f64,
        rhs: &[C],
        w: &mut Work,
    ) -> Result<(), AssemblyError> {
        self.fill(m, k, omega, rhs, &mut w.im, &mut w.z);
        solve_augmented(&mut w.z, self.ns()).map_err(|_| AssemblyError::Singular {
            frequency_hz: omega / (2.0 * PI),
        })
    }

    /// The solution after [`Reduced::solve`].
    fn solution(&self, w: &Work) -> Vec<C> {
        let ns = self.ns();
        (0..ns).map(|i| w.z[i * (ns + 1) + ns]).collect()
    }
}

/// The channels of a [`Reduced`] system regrouped for one spectrum
/// ([`Reduced::merge`]).
struct Merged {
    /// the constant part of Im D (ns x nc)
    im0: Vec<f64>,
    /// the constant part of the temperature-weighted sum (ns x ns; empty
    /// at one temperature)
    t0: Vec<f64>,
    /// (loss angle at each frequency, the nonzero entries of G (ns x nc)
    /// as (index, value), temperature-weighted G ns x ns or empty)
    chans: Vec<MergedChannel>,
}

/// A merged channel: (loss angle at each frequency, nonzero entries of G,
/// temperature-weighted G).
type MergedChannel = (Vec<f64>, Vec<(usize, f64)>, Vec<f64>);

/// One point of a linear noise spectrum: the total PSD and, per selection,
/// the PSD of each part.
pub(crate) type NoisePoint = (f64, Vec<Vec<f64>>);

/// Per-thread scratch of a spectrum.
struct Work {
    phi: Vec<f64>,
    im: Vec<f64>,
    z: Vec<C>,
}

/// u^H A u for a real symmetric A (ns x ns, rows `stride` apart).
fn quad_form(a: &[f64], ns: usize, stride: usize, u: &[C]) -> f64 {
    let mut s = 0.0;
    for i in 0..ns {
        let mut acc = C::new(0.0, 0.0);
        for j in 0..ns {
            acc += a[i * stride + j] * u[j];
        }
        s += (u[i].conj() * acc).re;
    }
    s
}

impl Assembly {
    /// The first-order loss form, if every member is massless; built on
    /// first use and kept ([`Cache`]).
    pub(crate) fn linear_model(&self) -> Result<Option<&LinearModel>, AssemblyError> {
        self.cache
            .linear
            .get_or_init(|| LinearModel::new(self))
            .as_ref()
            .map(Option::as_ref)
            .map_err(Clone::clone)
    }

    /// The merged channels of `red` at `freqs_hz` and, when the last
    /// spectrum solved the right-hand side `b` on them, its solutions
    /// ([`Cache`]); subsystems with a ground column are not kept.
    fn spectrum(
        &self,
        lm: &LinearModel,
        red: &Reduced,
        freqs_hz: &[f64],
        b: &[C],
    ) -> (Arc<Merged>, Option<Arc<Vec<C>>>) {
        if !red.ground {
            if let Some(s) = self.cache.lookup(freqs_hz, &red.idx) {
                let x = s
                    .solves
                    .as_ref()
                    .filter(|(rhs, _)| rhs.as_slice() == b)
                    .map(|(_, x)| x.clone());
                return (s.merged.clone(), x);
            }
        }
        (Arc::new(lm.merged(self, red, freqs_hz)), None)
    }

    /// Keep the solutions `x` of `b` on `red` ([`Cache`]).
    fn remember(&self, red: &Reduced, freqs_hz: &[f64], merged: Arc<Merged>, b: &[C], x: Vec<C>) {
        if !red.ground {
            self.cache.store(Spectrum {
                freqs: freqs_hz.to_vec(),
                idx: red.idx.clone(),
                merged,
                solves: Some((b.to_vec(), Arc::new(x))),
            });
        }
    }

    /// [`Assembly::transfer`] on the first-order form: `rhs` is the drive
    /// over body coordinates (ignored for a ground drive `ground`), `c` the
    /// probe vector.
    pub(crate) fn transfer_linear(
        &self,
        lm: &LinearModel,
        rhs: &[f64],
        ground: Option<usize>,
        c: &[f64],
        freqs_hz: &[f64],
    ) -> Result<Vec<C>, AssemblyError> {
        let red = lm.reduce(self, &[rhs, c], ground, false);
        self.transfer_linear_on(lm, &red, rhs, c, freqs_hz)
    }

    /// [`Assembly::transfer_linear`] on a given subsystem.
    fn transfer_linear_on(
        &self,
        lm: &LinearModel,
        red: &Reduced,
        rhs: &[f64],
        c: &[f64],
        freqs_hz: &[f64],
    ) -> Result<Vec<C>, AssemblyError> {
        let b: Vec<C> = red.idx.iter().map(|&i| C::new(rhs[i], 0.0)).collect();
        let ns = red.ns();
        // solutions are stored `stride` apart (one slot at least, so that
        // there is a chunk per frequency)
        let stride = ns.max(1);
        let (m, cached) = self.spectrum(lm, red, freqs_hz, &b);
        let response = |x: &[C]| -> C { red.idx.iter().zip(x).map(|(&i, x)| x * c[i]).sum() };
        if let Some(x) = cached {
            return Ok(x.chunks_exact(stride).map(response).collect());
        }
        // the solutions, kept for a following call on the same spectrum
        let mut x = vec![C::new(0.0, 0.0); freqs_hz.len() * stride];
        x.par_chunks_mut(stride)
            .zip(freqs_hz)
            .enumerate()
            .try_for_each_init(
                || red.work(0),
                |work, (k, (xk, &f))| {
                    red.solve(&m, k, 2.0 * PI * f, &b, work)?;
                    for (j, v) in xk[..ns].iter_mut().enumerate() {
                        *v = work.z[j * (ns + 1) + ns];
                    }
                    Ok::<(), AssemblyError>(())
                },
            )?;
        let tf = x.chunks_exact(stride).map(response).collect();
        self.remember(red, freqs_hz, m, &b, x);
        Ok(tf)
    }

    /// [`Assembly::transfer_and_noise`] on the first-order form: the
    /// response `c . x` to the force vector `rhs` and the thermal noise PSD
    /// at the readout vector `n`, from one subsystem, one loss-angle table
    /// and, when `rhs` is `n` (the force at the readout, pygwinc's job), one
    /// solve per frequency.
    pub(crate) fn transfer_and_noise_linear(
        &self,
        lm: &LinearModel,
        rhs: &[f64],
        c: &[f64],
        n: &[f64],
        freqs_hz: &[f64],
    ) -> Result<Vec<(C, f64)>, AssemblyError> {
        let red = lm.reduce(self, &[rhs, c, n], None, false);
        let b: Vec<C> = red.idx.iter().map(|&i| C::new(rhs[i], 0.0)).collect();
        let nr: Vec<C> = red.idx.iter().map(|&i| C::new(n[i], 0.0)).collect();
        let same = b == nr;
        let m = lm.merged(self, &red, freqs_hz);
        freqs_hz
            .par_iter()
            .enumerate()
            .map_init(
                || red.work(0),
                |work, (k, &f)| {
                    let w = 2.0 * PI * f;
                    red.solve(&m, k, w, &b, work)?;
                    let x = red.solution(work);
                    let tf = red.idx.iter().zip(&x).map(|(&i, x)| x * c[i]).sum();
                    let u = if same {
                        x
                    } else {
                        red.solve(&m, k, w, &nr, work)?;
                        red.solution(work)
                    };
                    Ok((tf, 4.0 * K_B / w * red.dissipation(&m, k, &work.im, &u)))
                },
            )
            .collect()
    }

    /// Thermal noise PSD at the readout vector `n` on the first-order form:
    /// the total at each frequency and, with `sels` non-empty, the PSD per
    /// part for each selection (all losses first).
    pub(crate) fn noise_linear(
        &self,
        lm: &LinearModel,
        n: &[f64],
        freqs_hz: &[f64],
        sels: &[LossSelect],
    ) -> Result<Vec<NoisePoint>, AssemblyError> {
        let red = lm.reduce(self, &[n], None, !sels.is_empty());
        let nr: Vec<C> = red.idx.iter().map(|&i| C::new(n[i], 0.0)).collect();
        let ns = red.ns();
        let stride = ns.max(1);
        let (m, cached) = self.spectrum(lm, &red, freqs_hz, &nr);
        let nph = if sels.is_empty() { 0 } else { lm.n_channels };
        // the point at frequency k from the solution u and Im D in `im`
        let point = |phi: &mut [f64], im: &[f64], k: usize, w: f64, u: &[C]| -> NoisePoint {
            let total = 4.0 * K_B / w * red.dissipation(&m, k, im, u);
            if sels.is_empty() {
                return (total, Vec::new());
            }
            // u^H G_pc u once; each selection is then a sum of them
            let q: Vec<Vec<(usize, f64)>> = red
                .parts
                .iter()
                .map(|mine| {
                    mine.iter()
                        .map(|(c, g)| (*c, quad_form(g, ns, ns, u)))
                        .collect()
                })
                .collect();
            let per_sel = sels
                .iter()
                .map(|sel| {
                    lm.angles(self, w, *sel, phi);
                    q.iter()
                        .zip(&red.temps)
                        .map(|(qp, t)| {
                            4.0 * K_B * t / w * qp.iter().map(|(c, v)| phi[*c] * v).sum::<f64>()
                        })
                        .collect()
                })
                .collect();
            (total, per_sel)
        };
        if let Some(x) = cached {
            return Ok(freqs_hz
                .par_iter()
                .zip(x.par_chunks(stride))
                .enumerate()
                .map_init(
                    || red.work(nph),
                    |work, (k, (&f, u))| {
                        Reduced::fill_im(&m, k, &mut work.im);
                        point(&mut work.phi, &work.im, k, 2.0 * PI * f, &u[..ns])
                    },
                )
                .collect());
        }
        let mut x = vec![C::new(0.0, 0.0); freqs_hz.len() * stride];
        let rows = x
            .par_chunks_mut(stride)
            .zip(freqs_hz)
            .enumerate()
            .map_init(
                || red.work(nph),
                |work, (k, (u, &f))| {
                    let w = 2.0 * PI * f;
                    red.solve(&m, k, w, &nr, work)?;
                    let u = &mut u[..ns];
                    for (j, v) in u.iter_mut().enumerate() {
                        *v = work.z[j * (ns + 1) + ns];
                    }
                    Ok(point(&mut work.phi, &work.im, k, w, u))
                },
            )
            .collect::<Result<Vec<_>, AssemblyError>>()?;
        self.remember(&red, freqs_hz, m, &nr, x);
        Ok(rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::assembly::{apply_overrides, load_model};

    const QUAD: &str = include_str!("../../../../examples/assembly/aligo-quad.toml");

    fn quad() -> Assembly {
        let text = apply_overrides(QUAD, &[("model.elements".into(), "massless".into())]).unwrap();
        load_model(&text).unwrap().assembly
    }

    /// Largest relative difference between two complex traces (a trace
    /// that is exactly zero must be matched by exact zeros).
    fn rel(a: &[C], b: &[C]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| match (x.norm(), y.norm()) {
                (0.0, 0.0) => 0.0,
                (_, 0.0) => f64::INFINITY,
                (_, ny) => (x - y).norm() / ny,
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn linear_form_matches_the_direct_evaluation() {
        // the direct path evaluates every member with complex moduli
        // E (1 + i phi) at every frequency; the first-order form differs at
        // relative order phi^2. The largest angle here is the steel wires'
        // thermoelastic peak, Delta / 2 = 1.3e-3 at the top wires' 710 MPa
        // (the example's stress-dependent strength; phi^2 = 1.8e-6), so 1e-5
        // allows the bound with a margin; anything structurally wrong (a
        // missing channel, a wrong sign, a dropped coupling) is O(1).
        let a = quad();
        let f = crate::assembly::response::log_space(0.1, 3000.0, 400);
        let probe = a.parse_probe("readout").unwrap();
        for drive in [
            "tm.L",
            "tm.P",
            "pum.T",
            "top.V",
            "uim@0,0.1,0.02.x",
            "ground.x",
            "ground.z",
        ] {
            let d = a.parse_drive(drive).unwrap();
            let fast = a.transfer(&d, &probe, &f).unwrap();
            let direct = a.transfer_direct(&d, &probe, &f).unwrap();
            let e = rel(&fast, &direct);
            assert!(e < 1e-5, "{drive}: {e:e}");
        }
        let fast = a.thermal_noise_total(&f).unwrap();
        let direct = a.thermal_noise_total_direct(&f).unwrap();
        for (x, y) in fast.iter().zip(&direct) {
            assert!((x / y - 1.0).abs() < 1e-5, "{x:e} vs {y:e}");
        }
        // the breakdown: every trace, by element, mechanism and motion
        let fast = a.thermal_noise_with(&f, true).unwrap();
        let direct = a.thermal_noise_with(&f, false).unwrap();
        let traces = |s: &crate::assembly::response::NoiseSpectrum| {
            let mut t = vec![("total".to_string(), s.total.clone())];
            for x in s
                .by_element
                .iter()
                .chain(&s.by_mechanism)
                .chain(&s.by_motion)
            {
                t.push((x.name.clone(), x.asd.clone()));
            }
            t
        };
        let (tf, td) = (traces(&fast), traces(&direct));
        assert_eq!(tf.len(), td.len());
        assert_eq!(tf.len(), 1 + 14 + 3 + 3);
        for ((name, x), (name2, y)) in tf.iter().zip(&td) {
            assert_eq!(name, name2);
            // a trace may be zero (no surface loss in steel, a wire that
            // the readout does not see): then both must be
            let scale = y.iter().fold(0.0f64, |m, v| m.max(*v));
            for (x, y) in x.iter().zip(y) {
                assert!(
                    (x - y).abs() <= 1e-5 * y.max(1e-3 * scale),
                    "{name}: {x:e} vs {y:e}"
                );
            }
        }
    }

    const AIGO: &str = include_str!("../../../../examples/assembly/aigo.toml");

    fn massless(model: &str) -> Assembly {
        let text = apply_overrides(model, &[("model.elements".into(), "massless".into())]).unwrap();
        load_model(&text).unwrap().assembly
    }

    /// Largest relative difference between two real traces.
    fn rel_real(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs() / y.abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn two_calls_equal_one_call_and_the_direct_evaluation() {
        // the transfer function then the noise on one assembly (the second
        // call reuses the first's solves when the drive is the force at the
        // readout, `Cache`), in the other order, each call alone on a fresh
        // assembly, the one-call `transfer_and_noise`, and the direct
        // evaluation with complex moduli at every frequency (the
        // first-order form differs from it at order phi^2, 1e-5 as in
        // `linear_form_matches_the_direct_evaluation`)
        let f = crate::assembly::response::log_space(5.0, 3000.0, 500);
        for (model, drives) in [
            (QUAD, &["tm.L", "tm.P", "pum.L", "ground.x"][..]),
            (AIGO, &["tm.L", "tm.Y", "ground.x"][..]),
        ] {
            let probe = massless(model).parse_probe("readout").unwrap();
            for drive in drives {
                let d = massless(model).parse_drive(drive).unwrap();
                let alone_tf = massless(model).transfer(&d, &probe, &f).unwrap();
                let alone_noise = massless(model).thermal_noise_total(&f).unwrap();
                let a = massless(model);
                let tf = a.transfer(&d, &probe, &f).unwrap();
                let noise = a.thermal_noise_total(&f).unwrap();
                let b = massless(model);
                let noise_first = b.thermal_noise_total(&f).unwrap();
                let tf_second = b.transfer(&d, &probe, &f).unwrap();
                // a kept spectrum repeats the same operations: bit for bit
                assert_eq!(tf, alone_tf, "{drive}");
                assert_eq!(tf_second, alone_tf, "{drive}");
                assert_eq!(noise, alone_noise, "{drive}");
                assert_eq!(noise_first, alone_noise, "{drive}");
                // a call on another grid after them
                let g = crate::assembly::response::log_space(7.0, 2000.0, 200);
                let other = a.thermal_noise_total(&g).unwrap();
                assert_eq!(other, massless(model).thermal_noise_total(&g).unwrap());
                let (one_tf, one_noise) =
                    massless(model).transfer_and_noise(&d, &probe, &f).unwrap();
                let e = rel(&tf, &one_tf);
                assert!(e <= 1e-12, "{drive}: two calls vs one: {e:e}");
                let e = rel_real(&noise, &one_noise);
                assert!(e <= 1e-12, "{drive}: noise, two calls vs one: {e:e}");
                let direct = a.transfer_direct(&d, &probe, &f).unwrap();
                let e = rel(&tf, &direct);
                assert!(e < 1e-5, "{drive}: two calls vs direct: {e:e}");
                let direct = a.thermal_noise_total_direct(&f).unwrap();
                let e = rel_real(&noise, &direct);
                assert!(e < 1e-5, "{drive}: noise vs direct: {e:e}");
            }
        }
    }

    #[test]
    fn unequal_temperatures_weight_each_part() {
        // fibres at 120 K under a room-temperature upper chain: the
        // temperature-weighted channel sums against the direct path
        let text = apply_overrides(
            QUAD,
            &[
                ("model.elements".into(), "massless".into()),
                ("element.fibre.temperature".into(), "\"120 K\"".into()),
            ],
        )
        .unwrap();
        let a = load_model(&text).unwrap().assembly;
        assert_eq!(a.members.last().unwrap().temperature_k, Some(120.0));
        let f = crate::assembly::response::log_space(0.1, 3000.0, 300);
        let fast = a.thermal_noise_total(&f).unwrap();
        let direct = a.thermal_noise_total_direct(&f).unwrap();
        for (x, y) in fast.iter().zip(&direct) {
            assert!((x / y - 1.0).abs() < 1e-5, "{x:e} vs {y:e}");
        }
        // the temperature matters: the same model at one temperature differs
        let warm = quad().thermal_noise_total(&f).unwrap();
        assert!(fast
            .iter()
            .zip(&warm)
            .any(|(x, w)| (x / w - 1.0).abs() > 0.1));
    }

    #[test]
    fn coupled_subsystem_matches_the_full_solve() {
        // the reduced solve against the same first-order form over all 24
        // coordinates (seeding every coordinate keeps them all)
        let a = quad();
        let lm = a.linear_model().unwrap().unwrap();
        let n = a.n_dof();
        let all = vec![1.0; n];
        let f = crate::assembly::response::log_space(0.1, 3000.0, 300);
        let probe = a.parse_probe("readout").unwrap();
        let c = a.probe_vector(&probe).unwrap();
        for drive in ["tm.L", "tm.Y", "pum.R"] {
            let d = a.parse_drive(drive).unwrap();
            let mut rhs = vec![0.0; n];
            if let crate::assembly::response::Drive::Force { body, dof } = d {
                rhs[6 * body + dof] = 1.0;
            }
            let small = a.transfer_linear(lm, &rhs, None, &c, &f).unwrap();
            let big = lm.reduce(&a, &[&all], None, false);
            assert_eq!(big.idx.len(), n);
            let full = a.transfer_linear_on(lm, &big, &rhs, &c, &f).unwrap();
            let scale = full.iter().fold(0.0f64, |m, z| m.max(z.norm()));
            for (s, b) in small.iter().zip(&full) {
                assert!((s - b).norm() <= 1e-12 * scale, "{drive}: {s} vs {b}");
            }
        }
    }

    #[test]
    fn mirror_symmetric_quad_splits_into_its_families() {
        let a = quad();
        let lm = a.linear_model().unwrap().unwrap();
        let names = a.dof_names();
        let family = |seed: &str| -> Vec<String> {
            let i = names.iter().position(|n| n == seed).unwrap();
            lm.closure([i]).iter().map(|&j| names[j].clone()).collect()
        };
        let want = |dofs: &[&str]| -> Vec<String> {
            ["top", "uim", "pum", "tm"]
                .iter()
                .flat_map(|b| dofs.iter().map(move |d| format!("{b}.{d}")))
                .collect()
        };
        assert_eq!(family("tm.L"), want(&["L", "P"]));
        assert_eq!(family("tm.T"), want(&["T", "R"]));
        assert_eq!(family("tm.V"), want(&["V"]));
        assert_eq!(family("tm.Y"), want(&["Y"]));
        // and the readout's subsystem is the L-P family
        let n = a.readout_vector().unwrap();
        let red = lm.reduce(&a, &[&n], None, false);
        assert_eq!(red.idx.len(), 8);
    }
}
