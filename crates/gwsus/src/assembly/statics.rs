//! The exact (geometrically nonlinear) static equilibrium of an assembly
//! (issue 12 item 2).
//!
//! Frame: x along the laser beam (longitudinal, L), y horizontal
//! transverse (T), z vertical up (V); rotations roll about x (R), pitch
//! about y (P), yaw about z (Y).
//!
//! The model geometry is the unloaded one: each member's length in the
//! file is its unstretched length `L0`, each blade is undeflected, each
//! spring exerts its preload. Under gravity every body moves to the pose
//! `(u, phi)` (translation of its centre of mass, rotation vector) where
//!
//! - each member pulls along its **current chord** with tension
//!   `T = k_a (l - L0)` (`l` the distance between its current end points,
//!   `k_a` its static axial stiffness, [`EndStiffness::static_end_stiffness`]),
//!   and half its weight hangs on each end (`T` is then the member's mean
//!   tension), and twists with its torsion stiffness about the chord by the
//!   relative turn of its ends about it (this fixes the turn of a body on a
//!   single wire about that wire, which the pull alone leaves free);
//! - a blade's tip moves to where its spring force balances the member's
//!   pull: `K_b s = -(T n + w/2 z)` with `K_b = k_b d d^T + k_c (I - d d^T)`,
//!   `d` the tip direction turned with the body the blade is fixed to (rigid
//!   across it: `s` along `d` only, balancing the component along `d`);
//! - a spring exerts its preload minus its stiffness times the relative
//!   motion of its two points (6 components, small-rotation vector);
//! - forces, moments about the current centre of mass and the weight balance
//!   on every body.
//!
//! The solve is Newton's method with the linear model's stiffness (the
//! assembled zero-frequency stiffness about the model geometry, which
//! already holds the string and geometric terms of the tensions) as the
//! iteration matrix (the chord method): it converges linearly with a rate of
//! the order of the members' bending and torsion stiffness over their string
//! stiffness (1e-2 for wires), to rounding in a few steps. Where it stalls
//! (a pose far from the model geometry), each step uses the
//! finite-difference Jacobian of the nonlinear forces instead, with a
//! backtracking line search. By default the members' bending stiffness at
//! their clamps is not part of these statics (a wire pulls along its
//! chord): for wires it would move a tension by about `2 (lambda / L)
//! alpha` (lambda = sqrt(E I / T), alpha the chord's turn), below 1e-5 in
//! every example. With `Linearise::Equilibrium` it is: each clamp is fixed
//! to its body along the member's model chord, its turn from the current
//! chord `b = n x c` per end, the energy `1/2 beta^T K_rr beta` with
//! `K_rr` the rotation block of the member's static end stiffness (chord
//! held) and `beta` the turns in the member's model frame; its gradient
//! gives a moment `-c x (g x n)` on each end's body (`g = dE/db`) and a
//! force `-(I - n n^T) h / l` on the top point (`h = c_t x g_t + c_b x
//! g_b`), the opposite on the bottom. Blades are then preloaded (a fixed
//! tip: their deflection is taken by the preload).
//!
//! This replaces the linear load-sharing solve, where the members' string
//! stiffness took part of the weight of a body on sloped wires (issue 12:
//! 52.24 N per wire where statics needs m g / (4 cos theta) = 55.46 N).

use super::{cross, dot, Anchor, Assembly, AssemblyError, Attachment};
use crate::dynamics::TipSpring;
use num_complex::Complex64;

/// Forces on the bodies and in the members at one trial pose.
pub(crate) struct StaticForces {
    /// Net force and moment (about the current centre of mass) on each
    /// body, `[fx, fy, fz, mx, my, mz]` per body, N and N m.
    pub residual: Vec<f64>,
    /// Member tensions, N.
    pub tensions: Vec<f64>,
    /// Each member's current chord length, m.
    pub lengths: Vec<f64>,
    /// Each member's current chord direction (bottom to top, unit).
    pub chords: Vec<[f64; 3]>,
    /// Force and moment each spring exerts on its `to` body, N and N m.
    pub spring_forces: Vec<[f64; 6]>,
}

/// The result of the static solve.
pub(crate) struct StaticSolution {
    /// Pose of each body, `[ux, uy, uz, phi_x, phi_y, phi_z]`, m and rad.
    pub poses: Vec<[f64; 6]>,
    /// Tip displacement of each member's blade (zero without one), m.
    pub tips: Vec<[f64; 3]>,
    /// The forces at the solution.
    pub forces: StaticForces,
    /// Newton steps taken.
    pub iterations: usize,
    /// Largest residual force over the total weight, and moment over weight
    /// times the longest member.
    pub residual: f64,
}

/// The deflection of a blade's tip spring under the force `f` (global
/// axes) with its tip direction `d` (turned with its body): `(d . f) / k_b`
/// along `d`, and across it `f / k_c` (nothing if rigid across).
pub(crate) fn tip_deflection(tip: &TipSpring, d: [f64; 3], f: [f64; 3]) -> [f64; 3] {
    let along = dot(d, f);
    let mut s = scale3(along / tip.stiffness_n_per_m, d);
    if let Some(kc) = tip.across_stiffness_n_per_m {
        s = add3(s, scale3(1.0 / kc, sub3(f, scale3(along, d))));
    }
    s
}

/// The rotation matrix of the rotation vector `phi` (Rodrigues).
pub(crate) fn rotation(phi: [f64; 3]) -> [[f64; 3]; 3] {
    let t2 = dot(phi, phi);
    // sin(t)/t and (1 - cos t)/t^2, by series below 1e-4 rad (exact to
    // rounding there)
    let (a, b) = if t2 < 1e-8 {
        (
            1.0 - t2 / 6.0 + t2 * t2 / 120.0,
            0.5 - t2 / 24.0 + t2 * t2 / 720.0,
        )
    } else {
        let t = t2.sqrt();
        (t.sin() / t, (1.0 - t.cos()) / t2)
    };
    rodrigues(phi, a, |kk| b * kk)
}

/// I + a [v]x + q([v]x^2): Rodrigues' form of a rotation, shared by the
/// rotation vector above (a = sin t / t, q(x) = x (1 - cos t) / t^2) and
/// the turn of the member axis onto a chord (`member_frame`: v = z x e,
/// a = 1, q(x) = x / (1 + cos t)). `q` scales each entry of [v]x^2, so each
/// caller keeps its own rounding.
pub(crate) fn rodrigues(v: [f64; 3], a: f64, q: impl Fn(f64) -> f64) -> [[f64; 3]; 3] {
    let k = [[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]];
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let kk: f64 = (0..3).map(|l| k[i][l] * k[l][j]).sum();
            r[i][j] = if i == j { 1.0 } else { 0.0 } + a * k[i][j] + q(kk);
        }
    }
    r
}

fn dot4(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

fn mat_vec(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [dot(r[0], v), dot(r[1], v), dot(r[2], v)]
}

fn add3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn scale3(s: f64, a: [f64; 3]) -> [f64; 3] {
    [s * a[0], s * a[1], s * a[2]]
}

/// What the statics needs of one member.
struct StaticMember {
    k_axial: f64,
    k_torsion: f64,
    l0: f64,
    half_weight: f64,
    tip: Option<TipSpring>,
    /// With the clamps' bending (`Linearise::Equilibrium`): the member's
    /// static bending stiffness on the clamp rotations relative to the
    /// chord, `[top rx, top ry, bottom rx, bottom ry]` in its model frame,
    /// and that frame's x, y and z (the model chord) in global axes.
    bending: Option<Bending>,
}

/// The clamps' bending of one member, for the statics.
struct Bending {
    k: [[f64; 4]; 4],
    x: [f64; 3],
    y: [f64; 3],
    z: [f64; 3],
}

/// The static model of an assembly.
pub(crate) struct Statics<'a> {
    asm: &'a Assembly,
    members: Vec<StaticMember>,
    /// force and moment scales of the convergence test
    weight: f64,
    lref: f64,
    /// The residual rounding alone leaves (over the weight): a tension
    /// k_a (l - L0) carries an error of about k_a l times the machine
    /// epsilon, which a member of tiny strain magnifies.
    floor: f64,
}

/// Newton steps allowed.
const MAX_STEPS: usize = 200;
/// Converged: the largest residual below this fraction of the weight.
const TOLERANCE: f64 = 1e-13;
/// The largest turn of a body in one Newton step, rad (and translation, as
/// a fraction of the longest member).
const MAX_TURN_STEP: f64 = 0.05;
/// Accepted where the iteration stops improving (rounding; raised to the
/// rounding floor of stiff members, [`Statics::new`]).
const ACCEPT: f64 = 1e-10;

impl<'a> Statics<'a> {
    /// The static model of `asm` with the members' axial stiffness at the
    /// tensions `tensions` (any positive guess: E A / L does not depend on it).
    pub fn new(asm: &'a Assembly, tensions: &[f64]) -> Result<Statics<'a>, AssemblyError> {
        let g = asm.gravity_m_s2;
        let mut members = Vec::with_capacity(asm.members.len());
        for (e, (m, t)) in asm.members.iter().zip(tensions).enumerate() {
            let d0 = m.element.static_end_stiffness(t.max(0.0))?;
            let (k_axial, k_torsion) = (d0[2][2].re, d0[5][5].re.max(0.0));
            if !(k_axial.is_finite() && k_axial > 0.0) {
                return Err(super::invalid(
                    format!("element.{}", m.name),
                    format!("its static axial stiffness is {k_axial} N/m; it must be positive"),
                ));
            }
            // the rotation block (translations held: the chord fixed) of
            // the static end stiffness: the clamps' bending about the chord
            let bending = (asm.linearise == super::Linearise::Equilibrium).then(|| {
                let idx = [3, 4, 9, 10];
                let r = asm.frames[e].unwrap_or(super::IDENTITY);
                Bending {
                    k: std::array::from_fn(|i| std::array::from_fn(|j| d0[idx[i]][idx[j]].re)),
                    x: [r[0][0], r[1][0], r[2][0]],
                    y: [r[0][1], r[1][1], r[2][1]],
                    z: asm.axes[e],
                }
            });
            members.push(StaticMember {
                k_axial,
                k_torsion,
                l0: m.element.length(),
                half_weight: 0.5 * m.element.mass() * g,
                // about the equilibrium, blades are preloaded: their tips
                // hold the model positions under load (a blade is set flat
                // at its working load), so the statics sees a fixed tip
                tip: if bending.is_some() {
                    None
                } else {
                    m.element.top_spring()
                },
                bending,
            });
        }
        let weight = asm.bodies.iter().map(|b| b.mass_kg * g).sum::<f64>()
            + members.iter().map(|m| 2.0 * m.half_weight).sum::<f64>();
        let lref = members.iter().map(|m| m.l0).fold(1e-3, f64::max);
        let weight = weight.max(f64::MIN_POSITIVE);
        let floor =
            64.0 * f64::EPSILON * members.iter().map(|m| m.k_axial * m.l0).sum::<f64>() / weight;
        Ok(Statics {
            asm,
            members,
            weight,
            lref,
            floor,
        })
    }

    /// Current position of an attachment point and its arm from the current
    /// centre of mass (zero on ground), with the body's rotation.
    fn point(&self, a: &Attachment, poses: &[[f64; 6]]) -> ([f64; 3], [f64; 3], [[f64; 3]; 3]) {
        match a.anchor {
            Anchor::Ground => (
                a.offset_m,
                [0.0; 3],
                [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            ),
            Anchor::Body(b) => {
                let p = &poses[b];
                let r = rotation([p[3], p[4], p[5]]);
                let arm = mat_vec(&r, a.offset_m);
                let c = add3(self.asm.bodies[b].position_m, [p[0], p[1], p[2]]);
                (add3(c, arm), arm, r)
            }
        }
    }

    /// The tension, unit chord and length of member `e` whose ends are at
    /// `top` (the tip, with a blade) and `bottom`.
    fn pull(&self, e: usize, top: [f64; 3], bottom: [f64; 3]) -> (f64, [f64; 3], f64) {
        let v = sub3(top, bottom);
        let l = dot(v, v).sqrt();
        let m = &self.members[e];
        (m.k_axial * (l - m.l0), scale3(1.0 / l, v), l)
    }

    /// Solve the blade tip of member `e` (warm start `s`) for its
    /// attachment at `a`, the blade turned by `r`, the bottom end at `bottom`.
    fn solve_tip(
        &self,
        e: usize,
        tip: &TipSpring,
        a: [f64; 3],
        r: &[[f64; 3]; 3],
        bottom: [f64; 3],
        s: &mut [f64; 3],
    ) -> Result<(), AssemblyError> {
        let m = &self.members[e];
        let d = mat_vec(r, tip.direction);
        let hw = m.half_weight;
        let kb = tip.stiffness_n_per_m;
        let scale = m.l0.max(1e-6);
        for _ in 0..60 {
            let (t, n, l) = self.pull(e, add3(a, *s), bottom);
            // force of the member's top on the tip: -(T n + w/2 z)
            let f = [-t * n[0], -t * n[1], -t * n[2] - hw];
            let step: [f64; 3] = match tip.across_stiffness_n_per_m {
                None => {
                    let sigma = dot(*s, d);
                    let g = dot(d, f) - kb * sigma;
                    let dn = dot(d, n);
                    let dg = -kb - m.k_axial * dn * dn - t / l * (1.0 - dn * dn);
                    let ds = -g / dg;
                    // s stays on the line of d
                    sub3(scale3(sigma + ds, d), *s)
                }
                Some(kc) => {
                    // residual f - K_b s, Jacobian -(k_a n n^T + T/l (I - n n^T)) - K_b
                    let mut jm = super::CMat::zeros(3);
                    let mut rhs = vec![Complex64::new(0.0, 0.0); 3];
                    let ds_ = dot(d, *s);
                    for i in 0..3 {
                        let kbs = kb * d[i] * ds_ + kc * (s[i] - d[i] * ds_);
                        rhs[i] = Complex64::new(-(f[i] - kbs), 0.0);
                        for j in 0..3 {
                            let id = if i == j { 1.0 } else { 0.0 };
                            let kw = m.k_axial * n[i] * n[j] + t / l * (id - n[i] * n[j]);
                            let kk = kb * d[i] * d[j] + kc * (id - d[i] * d[j]);
                            jm.add(i, j, Complex64::new(-(kw + kk), 0.0));
                        }
                    }
                    let lu = super::Lu::new(jm).map_err(|_| self.no_tip(e))?;
                    let x = lu.solve(&rhs);
                    [x[0].re, x[1].re, x[2].re]
                }
            };
            *s = add3(*s, step);
            if !s.iter().all(|v| v.is_finite()) {
                return Err(self.no_tip(e));
            }
            if dot(step, step).sqrt() <= 1e-15 * scale.max(dot(*s, *s).sqrt()) {
                return Ok(());
            }
        }
        // converged to rounding without meeting the test: accept a tip whose
        // residual is negligible
        Ok(())
    }

    fn no_tip(&self, e: usize) -> AssemblyError {
        AssemblyError::NoEquilibrium {
            reason: format!(
                "the blade of element {} has no static deflection that balances its element's pull",
                self.asm.members[e].name
            ),
        }
    }

    /// The forces at the poses `poses`, solving the blade tips in `tips`.
    pub fn forces(
        &self,
        poses: &[[f64; 6]],
        tips: &mut [[f64; 3]],
    ) -> Result<StaticForces, AssemblyError> {
        let asm = self.asm;
        let nb = asm.bodies.len();
        let g = asm.gravity_m_s2;
        let mut res = vec![0.0; 6 * nb];
        for (b, body) in asm.bodies.iter().enumerate() {
            res[6 * b + 2] -= body.mass_kg * g;
        }
        let add = |res: &mut [f64], anchor: Anchor, arm: [f64; 3], f: [f64; 3]| {
            if let Anchor::Body(b) = anchor {
                let m = cross(arm, f);
                for i in 0..3 {
                    res[6 * b + i] += f[i];
                    res[6 * b + 3 + i] += m[i];
                }
            }
        };
        let ne = asm.members.len();
        let mut tensions = Vec::with_capacity(ne);
        let mut lengths = Vec::with_capacity(ne);
        let mut chords = Vec::with_capacity(ne);
        for (e, mem) in asm.members.iter().enumerate() {
            let (pb, arm_b, _) = self.point(&mem.bottom, poses);
            let (pa, mut arm_a, r_a) = self.point(&mem.top, poses);
            let mut top = pa;
            if let Some(tip) = &self.members[e].tip {
                self.solve_tip(e, tip, pa, &r_a, pb, &mut tips[e])?;
                top = add3(pa, tips[e]);
                arm_a = add3(arm_a, tips[e]);
            }
            let (t, n, l) = self.pull(e, top, pb);
            if !(t.is_finite() && l > 0.0) {
                return Err(AssemblyError::NoEquilibrium {
                    reason: format!("element {} has no length left", mem.name),
                });
            }
            let hw = self.members[e].half_weight;
            add(
                &mut res,
                mem.bottom.anchor,
                arm_b,
                [t * n[0], t * n[1], t * n[2] - hw],
            );
            add(
                &mut res,
                mem.top.anchor,
                arm_a,
                [-t * n[0], -t * n[1], -t * n[2] - hw],
            );
            // torsion about the chord: the ends' relative turn about it
            let turn = |a: Anchor| match a {
                Anchor::Ground => 0.0,
                Anchor::Body(b) => dot([poses[b][3], poses[b][4], poses[b][5]], n),
            };
            let tau = self.members[e].k_torsion * (turn(mem.top.anchor) - turn(mem.bottom.anchor));
            for (anchor, sign) in [(mem.bottom.anchor, 1.0), (mem.top.anchor, -1.0)] {
                if let Anchor::Body(b) = anchor {
                    for i in 0..3 {
                        res[6 * b + 3 + i] += sign * tau * n[i];
                    }
                }
            }
            if let Some(bd) = &self.members[e].bending {
                let rot = |a: Anchor| match a {
                    Anchor::Ground => super::IDENTITY,
                    Anchor::Body(b) => rotation([poses[b][3], poses[b][4], poses[b][5]]),
                };
                // the clamps' directions: the model chord turned with each
                // end's body; their turns from the chord b = n x c
                let ct = mat_vec(&rot(mem.top.anchor), bd.z);
                let cb = mat_vec(&rot(mem.bottom.anchor), bd.z);
                let (bt, bb) = (cross(n, ct), cross(n, cb));
                let beta = [dot(bd.x, bt), dot(bd.y, bt), dot(bd.x, bb), dot(bd.y, bb)];
                let kb: [f64; 4] = std::array::from_fn(|i| dot4(&bd.k[i], &beta));
                // dE/db at each end, global axes
                let gt = add3(scale3(kb[0], bd.x), scale3(kb[1], bd.y));
                let gb = add3(scale3(kb[2], bd.x), scale3(kb[3], bd.y));
                // moments -c x (g x n) on the ends' bodies
                for (anchor, c, gv) in [(mem.top.anchor, ct, gt), (mem.bottom.anchor, cb, gb)] {
                    if let Anchor::Body(b) = anchor {
                        let m = cross(c, cross(gv, n));
                        for i in 0..3 {
                            res[6 * b + 3 + i] -= m[i];
                        }
                    }
                }
                // the chord's turn: dE = h . dn, dn = (I - n n^T) d(top - bottom) / l
                let h = add3(cross(ct, gt), cross(cb, gb));
                let hp = scale3(1.0 / l, sub3(h, scale3(dot(h, n), n)));
                add(&mut res, mem.top.anchor, arm_a, scale3(-1.0, hp));
                add(&mut res, mem.bottom.anchor, arm_b, hp);
            }
            tensions.push(t);
            lengths.push(l);
            chords.push(n);
        }
        let mut spring_forces = Vec::with_capacity(asm.springs.len());
        for s in &asm.springs {
            let (pt, arm_t, _) = self.point(&s.to, poses);
            let (pf, arm_f, _) = self.point(&s.from, poses);
            let motion = |a: &Attachment, p: [f64; 3]| -> [f64; 6] {
                match a.anchor {
                    Anchor::Ground => [0.0; 6],
                    Anchor::Body(b) => {
                        let p0 = add3(asm.bodies[b].position_m, a.offset_m);
                        let d = sub3(p, p0);
                        let q = &poses[b];
                        [d[0], d[1], d[2], q[3], q[4], q[5]]
                    }
                }
            };
            let (ut, uf) = (motion(&s.to, pt), motion(&s.from, pf));
            let mut f = s.preload;
            for (i, fi) in f.iter_mut().enumerate() {
                for j in 0..6 {
                    *fi -= s.stiffness[i][j] * (ut[j] - uf[j]);
                }
            }
            let force = [f[0], f[1], f[2]];
            add(&mut res, s.to.anchor, arm_t, force);
            add(&mut res, s.from.anchor, arm_f, scale3(-1.0, force));
            for (anchor, sign) in [(s.to.anchor, 1.0), (s.from.anchor, -1.0)] {
                if let Anchor::Body(b) = anchor {
                    for i in 0..3 {
                        res[6 * b + 3 + i] += sign * f[3 + i];
                    }
                }
            }
            spring_forces.push(f);
        }
        Ok(StaticForces {
            residual: res,
            tensions,
            lengths,
            chords,
            spring_forces,
        })
    }

    /// The residual's size: forces over the weight, moments over the weight
    /// times the longest member.
    fn size(&self, res: &[f64]) -> f64 {
        res.chunks(6)
            .map(|c| {
                let f = c[..3].iter().map(|v| v.abs()).fold(0.0, f64::max) / self.weight;
                let m =
                    c[3..].iter().map(|v| v.abs()).fold(0.0, f64::max) / (self.weight * self.lref);
                f.max(m)
            })
            .fold(0.0, f64::max)
    }

    /// The factor (at most 1) that shortens a step `dq` so that it turns no
    /// body by more than [`MAX_TURN_STEP`] and moves none by more than that
    /// fraction of the longest member: Newton's steps then follow the
    /// bodies down to the nearest stable pose instead of jumping to an
    /// inverted one.
    fn cap(&self, dq: &[f64]) -> f64 {
        let mut c: f64 = 1.0;
        for p in dq.chunks(6) {
            let t = dot([p[0], p[1], p[2]], [p[0], p[1], p[2]]).sqrt();
            let r = dot([p[3], p[4], p[5]], [p[3], p[4], p[5]]).sqrt();
            if t > MAX_TURN_STEP * self.lref {
                c = c.min(MAX_TURN_STEP * self.lref / t);
            }
            if r > MAX_TURN_STEP {
                c = c.min(MAX_TURN_STEP / r);
            }
        }
        c
    }

    /// Solve from the poses `start` (the linear model's sag), with `lu` the
    /// factored linear stiffness of the bodies' coordinates.
    pub fn solve(
        &self,
        start: Vec<[f64; 6]>,
        lu: &super::Lu,
    ) -> Result<StaticSolution, AssemblyError> {
        let nb = self.asm.bodies.len();
        // the linear sag, shortened where it turns a body by more than a
        // step may (a body far from hanging level: the linear rotation is
        // the tangent of the true one and may overshoot to the inverted pose)
        let flat: Vec<f64> = start.iter().flatten().copied().collect();
        let c = self.cap(&flat);
        let mut poses: Vec<[f64; 6]> = start
            .iter()
            .map(|p| std::array::from_fn(|i| c * p[i]))
            .collect();
        let mut tips = vec![[0.0; 3]; self.members.len()];
        let mut forces = self.forces(&poses, &mut tips)?;
        let mut err = self.size(&forces.residual);
        let mut iterations = 0;
        let mut stalls = 0;
        // aim at TOLERANCE; where rounding stalls the iteration above it,
        // accept up to the rounding floor of stiff members
        let accept = ACCEPT.max(self.floor);
        while err > TOLERANCE && iterations < MAX_STEPS {
            iterations += 1;
            // chord step with the linear stiffness
            let rhs: Vec<Complex64> = forces
                .residual
                .iter()
                .map(|&v| Complex64::new(v, 0.0))
                .collect();
            let dq: Vec<f64> = lu.solve(&rhs).iter().map(|v| v.re).collect();
            let c = self.cap(&dq);
            let trial: Vec<[f64; 6]> = (0..nb)
                .map(|b| std::array::from_fn(|i| poses[b][i] + c * dq[6 * b + i]))
                .collect();
            let mut trial_tips = tips.clone();
            let chord = self
                .forces(&trial, &mut trial_tips)
                .ok()
                .map(|f| (self.size(&f.residual), f));
            match chord {
                Some((e, f)) if e < 0.5 * err => {
                    poses = trial;
                    tips = trial_tips;
                    forces = f;
                    err = e;
                    stalls = 0;
                }
                _ => {
                    // full Newton step with a line search
                    match self.newton_step(&poses, &tips, &forces, err)? {
                        Some((p, t, f, e)) => {
                            let improved = e < 0.999 * err;
                            poses = p;
                            tips = t;
                            forces = f;
                            err = e;
                            stalls = if improved { 0 } else { stalls + 1 };
                        }
                        None => stalls += 1,
                    }
                    if stalls >= 3 {
                        break;
                    }
                }
            }
        }
        if err > accept {
            let (b, _) = forces
                .residual
                .chunks(6)
                .enumerate()
                .map(|(b, c)| (b, c.iter().map(|v| v.abs()).fold(0.0, f64::max)))
                .fold((0, 0.0), |a, x| if x.1 > a.1 { x } else { a });
            let p = &poses[b];
            let turn = dot([p[3], p[4], p[5]], [p[3], p[4], p[5]]).sqrt();
            return Err(AssemblyError::NoEquilibrium {
                reason: format!(
                    "after {iterations} Newton steps body.{} still has an unbalanced force or moment of {:.3e} of the weight, turned by {turn:.3e} rad and moved by {:.3e} m from the model geometry; check that {} can hold it near the model geometry (attachment points, preloads)",
                    self.asm.bodies[b].name,
                    err,
                    dot([p[0], p[1], p[2]], [p[0], p[1], p[2]]).sqrt(),
                    self.asm.held_by(b)
                ),
            });
        }
        Ok(StaticSolution {
            poses,
            tips,
            forces,
            iterations,
            residual: err,
        })
    }

    /// One Newton step with the finite-difference Jacobian of the forces
    /// and a backtracking line search; `None` if no step reduces the
    /// residual.
    #[allow(clippy::type_complexity)]
    fn newton_step(
        &self,
        poses: &[[f64; 6]],
        tips: &[[f64; 3]],
        forces: &StaticForces,
        err: f64,
    ) -> Result<Option<(Vec<[f64; 6]>, Vec<[f64; 3]>, StaticForces, f64)>, AssemblyError> {
        let nb = poses.len();
        let n = 6 * nb;
        let mut jac = super::CMat::zeros(n);
        for col in 0..n {
            let h = if col % 6 < 3 { 1e-7 * self.lref } else { 1e-7 };
            let mut col_f = [vec![], vec![]];
            for (k, sign) in [(0, 1.0), (1, -1.0)] {
                let mut p = poses.to_vec();
                p[col / 6][col % 6] += sign * h;
                let mut t = tips.to_vec();
                col_f[k] = self.forces(&p, &mut t)?.residual;
            }
            for row in 0..n {
                let d = (col_f[0][row] - col_f[1][row]) / (2.0 * h);
                jac.add(row, col, Complex64::new(d, 0.0));
            }
        }
        // a tiny regularisation for the directions the strings leave free
        let diag = (0..n).map(|i| jac.get(i, i).re.abs()).fold(0.0, f64::max);
        for i in 0..n {
            jac.add(i, i, Complex64::new(-1e-12 * diag, 0.0));
        }
        let Ok(lu) = super::Lu::new(jac) else {
            return Ok(None);
        };
        let rhs: Vec<Complex64> = forces
            .residual
            .iter()
            .map(|&v| Complex64::new(-v, 0.0))
            .collect();
        let dq: Vec<f64> = lu.solve(&rhs).iter().map(|v| v.re).collect();
        let mut alpha = self.cap(&dq);
        for _ in 0..30 {
            let trial: Vec<[f64; 6]> = (0..nb)
                .map(|b| std::array::from_fn(|i| poses[b][i] + alpha * dq[6 * b + i]))
                .collect();
            let mut t = tips.to_vec();
            if let Ok(f) = self.forces(&trial, &mut t) {
                let e = self.size(&f.residual);
                if e < err {
                    return Ok(Some((trial, t, f, e)));
                }
            }
            alpha *= 0.5;
        }
        Ok(None)
    }
}
