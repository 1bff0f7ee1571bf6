//! Blade springs: a massless spring with loss in series with a member, at
//! the member's top end (the cantilever blades of an aLIGO quad from which
//! the wires of each stage hang).
//!
//! The blade tip is an internal node between the attachment point on the
//! body above and the top of the wire. The blade is soft along its **tip
//! direction** `d` (a unit vector in global axes, by default the vertical
//! +z, V) with stiffness `k_b`, and either rigid across it (the default) or
//! of a given stiffness `k_c` across it; its tip turns with the body above
//! (rigid in the three rotations). The wire's tension acts through the tip.
//! The member's end stiffness `D_w` (12 x 12) is in the member's own frame,
//! whose z is the member's axis; the assembly gives the member its frame
//! rotation R (local -> global, [`EndStiffness::set_frame`]) and the
//! blade works with `d_l = R^T d`.
//!
//! **Rigid across** (one internal freedom): the tip translation is
//! `(I - d_l d_l^T) a + q d_l`, with `a` the attachment's translation and
//! `q` the tip's displacement along `d_l`; the blade's energy is
//! `k_b (q - d_l . a)^2 / 2`. With `T` the identity on the 12 end DOFs
//! except `I - d_l d_l^T` on the top translations and `d` the 12-vector
//! holding `d_l` at the top translations, the extended system over (ends,
//! q) is condensed exactly at every frequency (static condensation, Guyan's
//! reduction without approximation because the node is massless):
//!
//! ```text
//! D = A - b b^T / c,  A = T^T D_w T + k_b d d^T,
//! b = T^T D_w d - k_b d,  c = k_b + d^T D_w d
//! ```
//!
//! which is the same as `D_w - (D_w d)(d^T D_w) / (k_b + d^T D_w d)` (the
//! deflection `q - d . a` condensed instead of `q`). For `d_l` along the
//! member's axis (a vertical blade on a vertical wire) this is the
//! member's top-z row and column moved to the node, `D = D_ee - d_eq d_qe /
//! d_qq`, `d_qq = k_b + D_w[2][2]`, `d_eq = -k_b` (e = top z) and `D_w[e][2]`
//! otherwise, where `D_ee` is `D_w` with `k_b` on its top-z diagonal: the
//! code then evaluates exactly that (the numbers of the axial blade before
//! issue 12).
//!
//! **Given stiffness across** (three internal freedoms): the blade's 3 x 3
//! stiffness is `K_b = k_b d_l d_l^T + k_c (I - d_l d_l^T)`. The tip's
//! translation is `(I - d_l d_l^T) a + z_0 d_l + z_1 e_1 + z_2 e_2`, with
//! `e_1`, `e_2` unit vectors across the tip: `z_0` the tip's absolute
//! displacement along it, `z_1`, `z_2` the blade's deflection across it
//! (absolute along the soft direction, relative across it, where a blade
//! is stiff: neither subtracts large numbers). With `G = [d, e_1, e_2]` at the top
//! translations,
//!
//! ```text
//! D = A - B C^-1 B^T,  A as above,  B = T^T D_w G - k_b d (first column),
//! C = G^T D_w G + diag(k_b, k_c, k_c)
//! ```
//!
//! which is `D_w - D_w[:, t] (K_b + D_w[t, t])^-1 D_w[t, :]` (t: the top
//! translations; `C` is congruent to `K_b + D_w[t, t]`). A loss angle
//! multiplies both stiffnesses.
//!
//! The Wittrick-Williams count of the member with its 12 end DOFs clamped
//! becomes the member's own clamped count (the node clamped too) plus the
//! number of negative eigenvalues of the loss-free condensed pivot, `c` or
//! `C` (Wittrick and Williams 1971, the J0 of a substructure with condensed
//! internal freedoms).
//!
//! The blade's loss angle is either a given constant or, after pygwinc's
//! `bladeTELoss` (gwinc/suspension.py), the bulk loss of the blade material
//! plus the thermoelastic Debye peak of a plate of the blade's thickness
//! bending across it (thesis eqs. 2.8-2.10: tau = rho C t^2 / (pi^2 kappa),
//! Delta = E alpha^2 T / (rho C)).

use crate::dynamics::{DynamicsError, EndStiffness, LossSelect, TipSpring};
use crate::linalg::inverse3;
use crate::material::loss::{LossLaw, LossOptions};
use crate::material::Material;
use crate::section::{BendDir, Motion, Profile};
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// How a blade dissipates.
#[derive(Clone, Debug, PartialEq)]
pub enum BladeLoss {
    /// A constant loss angle (counted as bulk loss).
    Constant(f64),
    /// Bulk loss of the material plus the thermoelastic loss of a plate of
    /// thickness `thickness_m` at `temperature_k`.
    Material {
        /// blade material
        material: Material,
        /// thickness, m
        thickness_m: f64,
        /// temperature for the thermoelastic strength, K
        temperature_k: f64,
    },
}

/// A massless blade spring: its tip direction, the stiffness along it (and
/// across it) and its loss.
#[derive(Clone, Debug, PartialEq)]
pub struct Blade {
    /// Stiffness along the tip direction, N/m.
    pub stiffness_n_per_m: f64,
    /// Loss model.
    pub loss: BladeLoss,
    /// Unit tip direction in global axes (x L, y T, z V); [`Blade::VERTICAL`]
    /// by default.
    pub direction: [f64; 3],
    /// Stiffness across the tip direction, N/m; `None`: rigid.
    pub across_stiffness_n_per_m: Option<f64>,
}

impl Blade {
    /// The default tip direction: vertical, +z.
    pub const VERTICAL: [f64; 3] = [0.0, 0.0, 1.0];

    /// A blade of stiffness `stiffness_n_per_m` along the vertical, rigid
    /// across it, with `loss`.
    pub fn vertical(stiffness_n_per_m: f64, loss: BladeLoss) -> Blade {
        Blade {
            stiffness_n_per_m,
            loss,
            direction: Self::VERTICAL,
            across_stiffness_n_per_m: None,
        }
    }

    /// Loss angle at angular frequency `omega` with the selected mechanisms
    /// (a blade bends, but its bending moves the wire vertically: it counts
    /// as `stretch` motion).
    pub fn loss_angle(&self, omega: f64, sel: LossSelect) -> f64 {
        Self::angle_of(&self.law(), omega, sel)
    }

    /// The blade's loss law: a constant angle as bulk loss, or the
    /// material's bulk loss plus the thermoelastic loss of a plate bent
    /// across its thickness (pygwinc bladeTELoss: no stress term, the
    /// blade's static stress is bending; no surface loss).
    pub fn law(&self) -> LossLaw {
        match &self.loss {
            BladeLoss::Constant(phi) => LossLaw {
                bulk: *phi,
                surface: 0.0,
                thermoelastic_strength: 0.0,
                thermoelastic_tau_s: 0.0,
            },
            BladeLoss::Material {
                material,
                thickness_m,
                temperature_k,
            } => {
                let plate = Profile::Rectangle {
                    thickness: *thickness_m,
                    width: 1.0,
                };
                let opts = LossOptions {
                    temperature_k: Some(*temperature_k),
                    ..LossOptions::default()
                };
                LossLaw {
                    surface: 0.0,
                    ..LossLaw::new(
                        material,
                        &plate,
                        Motion::Bending(BendDir::AcrossThickness),
                        &opts,
                    )
                }
            }
        }
    }

    /// The loss angle of `law` at `omega` with the selection.
    fn angle_of(law: &LossLaw, omega: f64, sel: LossSelect) -> f64 {
        if !sel.stretch {
            return 0.0;
        }
        let mut phi = 0.0;
        if sel.bulk {
            phi += law.bulk;
        }
        if sel.thermoelastic {
            phi += law.thermoelastic(omega / (2.0 * PI));
        }
        phi
    }

    /// Complex stiffness `k (1 + i phi(w))`, N/m.
    pub fn stiffness(&self, omega: f64, sel: LossSelect) -> C {
        let k = self.stiffness_n_per_m;
        C::new(k, k * self.loss_angle(omega, sel))
    }
}

/// A member with a blade at its top end: the member's end stiffness with the
/// blade's internal node condensed (module documentation).
pub struct BladedMember {
    inner: Box<dyn EndStiffness + Send + Sync>,
    blade: Blade,
    /// the blade's loss law, computed once
    law: LossLaw,
    /// the tip direction in the member's frame, `R^T d`
    d_local: [f64; 3],
    /// the tip direction of the model geometry (`blade.direction` before
    /// [`EndStiffness::set_pose`] turned it)
    model_direction: [f64; 3],
}

/// Index of the top end's axial displacement in the 12 end DOFs.
const TOP_Z: usize = 2;

/// Below this, a component of the tip direction across the member's axis
/// is zero: the blade acts along the axis (the vertical wire's case, and a
/// sloped wire's blade aimed along it).
const ON_AXIS: f64 = 1e-12;

type M12 = [[C; 12]; 12];
const Z: C = C::new(0.0, 0.0);

impl BladedMember {
    /// Put `blade` between the member's top end and the point it hangs from.
    /// The member's frame is the global one until
    /// [`EndStiffness::set_frame`] says otherwise (an assembly does so for
    /// every member).
    pub fn new(inner: Box<dyn EndStiffness + Send + Sync>, blade: Blade) -> BladedMember {
        let law = blade.law();
        let d_local = blade.direction;
        BladedMember {
            inner,
            model_direction: blade.direction,
            blade,
            law,
            d_local,
        }
    }

    /// The blade.
    pub fn blade(&self) -> &Blade {
        &self.blade
    }

    /// The tip direction in the member's own frame (z along its axis).
    pub fn direction_local(&self) -> [f64; 3] {
        self.d_local
    }

    /// Whether the blade acts along the member's axis only: its tip
    /// direction is the axis (either sense).
    fn on_axis(&self) -> bool {
        self.d_local[0].abs() <= ON_AXIS && self.d_local[1].abs() <= ON_AXIS
    }

    /// The blade's stiffnesses along and across its tip with the loss angle
    /// `phi`: `k (1 + i phi)`.
    fn complex_stiffnesses(&self, phi: f64) -> (C, Option<C>) {
        let k = self.blade.stiffness_n_per_m;
        (
            C::new(k, k * phi),
            self.blade
                .across_stiffness_n_per_m
                .map(|kc| C::new(kc, kc * phi)),
        )
    }

    /// The blade in series with the member's top end (end stiffness `dw`,
    /// member frame): the internal node condensed. `None` if the condensed
    /// pivot is singular.
    fn condense(&self, dw: M12, phi: f64) -> Option<M12> {
        let (kb, kc) = self.complex_stiffnesses(phi);
        if kc.is_none() && self.on_axis() {
            return Self::condense_axial(dw, kb);
        }
        Self::condense_tip(&dw, &self.tip_basis(), kb, kc)
    }

    /// The blade (complex stiffness `kb`) along the member's axis: the
    /// member's top-z row and column moved to the node and eliminated.
    fn condense_axial(dw: M12, kb: C) -> Option<M12> {
        let dqq = kb + dw[TOP_Z][TOP_Z];
        if dqq.norm() == 0.0 {
            return None;
        }
        // coupling of each external DOF to the internal node q
        let mut deq = [Z; 12];
        for (e, v) in deq.iter_mut().enumerate() {
            *v = if e == TOP_Z { -kb } else { dw[e][TOP_Z] };
        }
        let mut out = dw;
        // the member's top z is now the internal node: its own couplings
        // move to q; the external top z only sees the blade
        for e in 0..12 {
            out[TOP_Z][e] = Z;
            out[e][TOP_Z] = Z;
        }
        out[TOP_Z][TOP_Z] = kb;
        for i in 0..12 {
            for j in 0..12 {
                out[i][j] -= deq[i] * deq[j] / dqq;
            }
        }
        Some(out)
    }

    /// The internal freedoms' directions (member frame): the tip direction
    /// `d_l` (the tip's absolute displacement along it), then, with a finite
    /// stiffness across, two unit vectors across it (the blade's deflection
    /// across the tip).
    fn tip_basis(&self) -> Vec<[f64; 3]> {
        let d = self.d_local;
        if self.blade.across_stiffness_n_per_m.is_none() {
            return vec![d];
        }
        // the axis d is most across, crossed with d
        let k = (0..3)
            .min_by(|&i, &j| d[i].abs().total_cmp(&d[j].abs()))
            .unwrap_or(0);
        let mut a = [0.0; 3];
        a[k] = 1.0;
        let e1 = unit3(cross3(d, a));
        let e2 = cross3(d, e1);
        vec![d, e1, e2]
    }

    /// The blade along `g[0]` (stiffness `kb`), with `kc` across it on
    /// `g[1]`, `g[2]` when given (rigid across otherwise), in series with
    /// the member's top translations: `D = A - B C^-1 B^T` over the
    /// freedoms `z` of [`BladedMember::tip_basis`] (module documentation).
    /// The tip's translation is `P a + g[0] z_0 + g[1] z_1 + g[2] z_2`
    /// (`P = I - d d^T`, `a` the attachment's translation): absolute along
    /// the tip, relative across it, so that neither a soft blade on a stiff
    /// wire (along) nor a stiff one on a string (across) subtracts large
    /// numbers.
    fn condense_tip(dw: &M12, g: &[[f64; 3]], kb: C, kc: Option<C>) -> Option<M12> {
        let d = g[0];
        let n = g.len();
        // p = I - d d^T, the part of the attachment's motion the tip follows
        let mut p = [[0.0; 3]; 3];
        for (i, row) in p.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = f64::from(u8::from(i == j)) - d[i] * d[j];
            }
        }
        // v_k = D_w g_k (g_k at the top translations)
        let mut v = vec![[Z; 12]; n];
        for (vk, gk) in v.iter_mut().zip(g) {
            for (i, vi) in vk.iter_mut().enumerate() {
                *vi = (0..3).map(|k| dw[i][k] * gk[k]).sum();
            }
        }
        // C = G^T D_w G + diag(kb, kc, kc)
        let mut c = [[Z; 3]; 3];
        for k in 0..n {
            for l in 0..n {
                c[k][l] = (0..3).map(|i| v[l][i] * g[k][i]).sum();
            }
            c[k][k] += if k == 0 { kb } else { kc? };
        }
        let ci = if n == 1 {
            if c[0][0].norm() == 0.0 {
                return None;
            }
            let mut m = [[Z; 3]; 3];
            m[0][0] = c[0][0].inv();
            m
        } else {
            inverse3(&c, 0.0)?
        };
        // B: columns T^T v_k, the tip's own column less kb d
        let mut bm = vec![[Z; 12]; n];
        for k in 0..n {
            bm[k] = v[k];
            for i in 0..3 {
                bm[k][i] = (0..3).map(|j| v[k][j] * p[i][j]).sum::<C>()
                    - if k == 0 { kb * d[i] } else { Z };
            }
        }
        // A = T^T D_w T + kb d d^T: columns then rows of the top
        // translations through p
        let mut m = *dw;
        for row in m.iter_mut() {
            let top = [row[0], row[1], row[2]];
            for j in 0..3 {
                row[j] = (0..3).map(|k| top[k] * p[k][j]).sum();
            }
        }
        for j in 0..12 {
            let top = [m[0][j], m[1][j], m[2][j]];
            for i in 0..3 {
                m[i][j] = (0..3).map(|k| p[i][k] * top[k]).sum();
            }
        }
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += kb * d[i] * d[j];
            }
        }
        // B C^-1, then times B^T
        let mut bc = vec![[Z; 3]; 12];
        for (i, row) in bc.iter_mut().enumerate() {
            for (l, x) in row.iter_mut().enumerate().take(n) {
                *x = (0..n).map(|k| bm[k][i] * ci[k][l]).sum();
            }
        }
        for i in 0..12 {
            for j in 0..12 {
                m[i][j] -= (0..n).map(|l| bc[i][l] * bm[l][j]).sum::<C>();
            }
        }
        Some(m)
    }

    fn singular(&self, omega: Option<f64>) -> DynamicsError {
        let at = omega.map_or(String::new(), |w| format!(" at {} Hz", w / (2.0 * PI)));
        DynamicsError::Invalid {
            member: self.name().to_string(),
            reason: format!("blade and member in series are singular{at}"),
        }
    }

    /// The member's motions that its top translations hold (member frame):
    /// the stretch alone for a blade along the axis, else both bending
    /// planes too (torsion never moves them).
    fn tip_motions(&self) -> [bool; 4] {
        if self.on_axis() && self.blade.across_stiffness_n_per_m.is_none() {
            [false, false, true, false]
        } else {
            [true, true, true, false]
        }
    }

    /// The number of negative eigenvalues of the loss-free condensed pivot
    /// at `omega`: `c = k_b + d^T D_w d` (rigid across) or the 3 x 3 `C =
    /// K_b + D_w[t, t]`, from the motions the top translations hold (the
    /// member's other poles do not enter).
    ///
    /// At a clamped-clamped frequency w_c of the member that moves the tip,
    /// where `D_w` cannot be evaluated, the scalar pivot's value is the
    /// limit from below, minus infinity: `d^T D_w d` decreases with w
    /// between its poles (d D / d(w^2) is minus a kinetic-energy form) and
    /// has a pole at every clamped mode with a nonzero end force along `d`.
    /// This matches the member's own count, which counts strictly below w.
    /// The 3 x 3 pivot has no such limit in one number: there the member's
    /// error is returned (the assembly's D cannot be evaluated at w_c
    /// either).
    ///
    /// By motion (as [`EndStiffness::clamped_modes_below_by_motion`]): the
    /// negatives count as the member motion (bending in x, in y, or axial)
    /// whose part of the pivot's diagonal, `d_m^2 D_w[m][m]` or
    /// `D_w[m][m]`, is the most negative (axial when none is: the pole
    /// limits, a blade along the axis).
    fn pivot_negatives(&self, omega: f64, tension_n: f64) -> Result<[usize; 4], DynamicsError> {
        let total = self.pivot_total(omega, tension_n)?;
        let mut out = [0; 4];
        if total.0 == 0 {
            return Ok(out);
        }
        out[total.1] = total.0;
        Ok(out)
    }

    /// The pivot's negative count and the motion it counts as.
    fn pivot_total(&self, omega: f64, tension_n: f64) -> Result<(usize, usize), DynamicsError> {
        let d = self.inner.end_dynamic_stiffness_masked(
            omega,
            tension_n,
            LossSelect::NONE,
            self.tip_motions(),
        );
        let finite = |d: &M12| (0..3).all(|i| (0..3).all(|j| d[i][j].re.is_finite()));
        let dl = self.d_local;
        // the member motion of the most negative diagonal part (top ux:
        // bending in x, uy: in y, uz: axial), weights w
        let motion = |d: &M12, w: [f64; 3]| {
            (0..3)
                .filter(|&m| w[m] * d[m][m].re < 0.0)
                .min_by(|&a, &b| (w[a] * d[a][a].re).total_cmp(&(w[b] * d[b][b].re)))
                .unwrap_or(TOP_Z)
        };
        match (self.blade.across_stiffness_n_per_m, d) {
            (None, Ok(d)) if finite(&d) => {
                let mut c = self.blade.stiffness_n_per_m;
                for i in 0..3 {
                    for j in 0..3 {
                        c += dl[i] * d[i][j].re * dl[j];
                    }
                }
                Ok((usize::from(c < 0.0), motion(&d, dl.map(|x| x * x))))
            }
            // a genuine error (bad input) shows in the member's own count,
            // evaluated before the pivot; here only the pole is left
            (None, Ok(_)) => Ok((1, TOP_Z)),
            (None, Err(_)) if omega.is_finite() && omega > 0.0 => Ok((1, TOP_Z)),
            (_, Err(e)) => Err(e),
            (Some(kc), Ok(d)) => {
                // C of the condensation, loss-free: congruent (G orthogonal)
                // to K_b + D_w[t, t]
                let g = self.tip_basis();
                let mut c = [0.0; 9];
                for k in 0..3 {
                    for l in 0..3 {
                        let mut x = 0.0;
                        for i in 0..3 {
                            for j in 0..3 {
                                x += g[k][i] * d[i][j].re * g[l][j];
                            }
                        }
                        c[3 * k + l] = x;
                    }
                }
                c[0] += self.blade.stiffness_n_per_m;
                c[4] += kc;
                c[8] += kc;
                let ev = crate::linalg::small_sym_eigenvalues(3, &c).ok_or_else(|| {
                    DynamicsError::Invalid {
                        member: self.name().to_string(),
                        reason: format!(
                            "the member's end stiffness is not finite at {} Hz",
                            omega / (2.0 * PI)
                        ),
                    }
                })?;
                Ok((
                    ev.iter().filter(|&&x| x < 0.0).count(),
                    motion(&d, [1.0; 3]),
                ))
            }
        }
    }

    /// The condensed node's freedoms: one along the tip, or three.
    fn node_freedoms(&self) -> usize {
        if self.blade.across_stiffness_n_per_m.is_some() {
            3
        } else {
            1
        }
    }
}

fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit3(a: [f64; 3]) -> [f64; 3] {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    a.map(|x| x / n)
}

impl EndStiffness for BladedMember {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn length(&self) -> f64 {
        self.inner.length()
    }

    fn mass(&self) -> f64 {
        self.inner.mass()
    }

    fn end_dynamic_stiffness(
        &self,
        omega: f64,
        tension_n: f64,
        loss: LossSelect,
    ) -> Result<[[C; 12]; 12], DynamicsError> {
        self.end_dynamic_stiffness_masked(omega, tension_n, loss, [true; 4])
    }

    fn top_spring(&self) -> Option<TipSpring> {
        Some(TipSpring {
            stiffness_n_per_m: self.blade.stiffness_n_per_m,
            direction: self.model_direction,
            across_stiffness_n_per_m: self.blade.across_stiffness_n_per_m,
        })
    }

    fn static_end_stiffness(&self, tension_n: f64) -> Result<M12, DynamicsError> {
        self.inner.static_end_stiffness(tension_n)
    }

    /// The wire stretched (forwarded to it) and the tip direction turned
    /// with the body the blade is fixed to: `d = R d_model`. The blade
    /// stays a linear spring at its deflected tip (its preload's turn with
    /// the root, of order the deflection over the arm, is left out).
    fn set_pose(&mut self, stretch: f64, top_rotation: &[[f64; 3]; 3]) -> bool {
        let d = self.model_direction;
        self.blade.direction =
            std::array::from_fn(|i| (0..3).map(|j| top_rotation[i][j] * d[j]).sum());
        self.inner.set_pose(stretch, top_rotation)
    }

    /// The tip direction in the member's frame is `R^T d`.
    fn set_frame(&mut self, r: &[[f64; 3]; 3]) {
        let d = self.blade.direction;
        for (j, v) in self.d_local.iter_mut().enumerate() {
            *v = (0..3).map(|i| r[i][j] * d[i]).sum();
        }
        self.inner.set_frame(r);
    }

    /// A blade along the axis keeps the member's symmetry (rigid or given
    /// across it, the tip stiffness is then symmetric about the axis); a
    /// blade tipped off the axis has none.
    fn reflection_symmetric(&self) -> bool {
        self.on_axis() && self.inner.reflection_symmetric()
    }

    /// Copies in other frames see a blade tipped off their axes differently.
    fn frame_independent(&self) -> bool {
        self.on_axis() && self.inner.frame_independent()
    }

    fn end_dynamic_stiffness_masked(
        &self,
        omega: f64,
        tension_n: f64,
        loss: LossSelect,
        motions: [bool; 4],
    ) -> Result<[[C; 12]; 12], DynamicsError> {
        let tip = self.tip_motions();
        if !(0..4).any(|m| motions[m] && tip[m]) {
            // the blade is in series with motions not asked for
            return self
                .inner
                .end_dynamic_stiffness_masked(omega, tension_n, loss, motions);
        }
        // a blade off the axis couples the motions it holds: evaluate them
        let mut want = motions;
        if !self.on_axis() || self.blade.across_stiffness_n_per_m.is_some() {
            for m in 0..4 {
                want[m] |= tip[m];
            }
        }
        let dw = self
            .inner
            .end_dynamic_stiffness_masked(omega, tension_n, loss, want)?;
        let phi = Blade::angle_of(&self.law, omega, loss);
        self.condense(dw, phi)
            .ok_or_else(|| self.singular(Some(omega)))
    }

    /// A blade along the axis, rigid across it, is in series with the
    /// stretch alone (its loss counts as stretch): the member's motions stay
    /// apart.
    fn motions_decouple(&self) -> bool {
        self.on_axis()
            && self.blade.across_stiffness_n_per_m.is_none()
            && self.inner.motions_decouple()
    }

    /// The member's: the blade adds no section of the member's material.
    fn bulk_loss_angle(&self) -> Option<f64> {
        self.inner.bulk_loss_angle()
    }

    /// The member's bulk-only stiffness with the blade in series loss-free:
    /// the blade's elastic energy is a spring's, left out of the member's
    /// (as the assembly's springs are left out of the dilution).
    fn bulk_dissipation_stiffness(
        &self,
        omega: f64,
        tension_n: f64,
    ) -> Result<[[C; 12]; 12], DynamicsError> {
        let dw = self.inner.bulk_dissipation_stiffness(omega, tension_n)?;
        self.condense(dw, 0.0)
            .ok_or_else(|| self.singular(Some(omega)))
    }

    fn set_thermoelastic_stress(&mut self, tension_n: Option<f64>) {
        self.inner.set_thermoelastic_stress(tension_n);
    }

    /// The member's own clamped mode for a motion the blade tip does not
    /// hold (bending and torsion under a blade along the axis, rigid
    /// across; torsion otherwise): clamping the bladed member's ends then
    /// clamps the member's, and that motion decouples from the tip's, so
    /// the clamped modes are the member's. `None` for the motions the tip
    /// holds, whose clamped modes include the blade.
    fn clamped_mode_loss(&self, omega: f64, tension_n: f64, motion: usize) -> Option<(f64, f64)> {
        if *self.tip_motions().get(motion)? {
            return None;
        }
        self.inner.clamped_mode_loss(omega, tension_n, motion)
    }

    /// The member's channels, then the blade's.
    fn loss_channels(&self) -> Option<usize> {
        Some(self.inner.loss_channels()? + 1)
    }

    fn channel_loss_angles(&self, omega: f64, loss: LossSelect, out: &mut [f64]) {
        let (member, blade) = out.split_at_mut(out.len() - 1);
        self.inner.channel_loss_angles(omega, loss, member);
        blade[0] = Blade::angle_of(&self.law, omega, loss);
    }

    fn stiffness_with_losses(
        &self,
        tension_n: f64,
        phi: &[f64],
    ) -> Result<[[C; 12]; 12], DynamicsError> {
        let (member, blade) = phi.split_at(phi.len() - 1);
        let dw = self.inner.stiffness_with_losses(tension_n, member)?;
        self.condense(dw, blade[0])
            .ok_or_else(|| self.singular(None))
    }

    /// The member's estimate and the condensed node's freedoms.
    fn clamped_count_estimate(&self, omega: f64, tension_n: f64) -> f64 {
        self.inner.clamped_count_estimate(omega, tension_n) + self.node_freedoms() as f64
    }

    fn clamped_modes_below(&self, omega: f64, tension_n: f64) -> Result<usize, DynamicsError> {
        let n = self.inner.clamped_modes_below(omega, tension_n)?;
        Ok(n + self.pivot_total(omega, tension_n)?.0)
    }

    fn clamped_modes_below_by_motion(
        &self,
        omega: f64,
        tension_n: f64,
    ) -> Result<[usize; 4], DynamicsError> {
        let mut n = self.inner.clamped_modes_below_by_motion(omega, tension_n)?;
        for (m, p) in n.iter_mut().zip(self.pivot_negatives(omega, tension_n)?) {
            *m += p;
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assembly::wire::{MasslessWire, WireSection};
    use crate::material::MaterialDb;

    fn wire() -> MasslessWire {
        let m = MaterialDb::embedded().get("steel-c85").unwrap().clone();
        MasslessWire::new(
            "w",
            vec![WireSection {
                length_m: 0.3,
                profile: Profile::Round { radius: 3e-4 },
                orientation_rad: 0.0,
                material: m,
            }],
        )
        .unwrap()
    }

    #[test]
    fn axial_stiffness_is_the_series_combination() {
        // k_axial of the wire alone from its end stiffness, then with a
        // blade: 1/k = 1/k_w + 1/k_b, top and bottom z equal and opposite.
        let w = wire();
        let d = w.end_dynamic_stiffness(0.0, 50.0, LossSelect::ALL).unwrap();
        let kw = d[8][8];
        let kb = 4000.0;
        let blade = Blade::vertical(kb, BladeLoss::Constant(1e-4));
        let bm = BladedMember::new(Box::new(wire()), blade);
        let d2 = bm
            .end_dynamic_stiffness(0.0, 50.0, LossSelect::ALL)
            .unwrap();
        let want = C::new(kb, kb * 1e-4) * kw / (C::new(kb, kb * 1e-4) + kw);
        for (i, j, s) in [(2, 2, 1.0), (8, 8, 1.0), (2, 8, -1.0), (8, 2, -1.0)] {
            let got = d2[i][j];
            assert!(
                (got - s * want).norm() < 1e-9 * want.norm(),
                "{i},{j}: {got} vs {want}"
            );
        }
        // horizontal motion is untouched by the blade
        assert!((d2[0][0] - d[0][0]).norm() < 1e-12 * d[0][0].norm());
        // the condensed matrix stays symmetric
        for i in 0..12 {
            for j in 0..12 {
                assert!((d2[i][j] - d2[j][i]).norm() <= 1e-9 * (1.0 + d2[i][j].norm()));
            }
        }
    }

    fn unit(v: [f64; 3]) -> [f64; 3] {
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|x| x / n)
    }

    fn blade(kb: f64, direction: [f64; 3], across: Option<f64>) -> Blade {
        Blade {
            direction: unit(direction),
            across_stiffness_n_per_m: across,
            ..Blade::vertical(kb, BladeLoss::Constant(1e-4))
        }
    }

    fn max_norm(d: &M12) -> f64 {
        d.iter().flatten().map(|x| x.norm()).fold(0.0, f64::max)
    }

    /// Largest entry of `a - b` over the largest of `b`.
    fn rel_diff(a: &M12, b: &M12) -> f64 {
        let mut m = 0.0_f64;
        for i in 0..12 {
            for j in 0..12 {
                m = m.max((a[i][j] - b[i][j]).norm());
            }
        }
        m / max_norm(b)
    }

    #[test]
    fn tilted_blade_is_its_deflection_condensed() {
        // The blade's deflection s along d (rigid across) eliminated from
        // the energy (x + s d)^T D_w (x + s d) / 2 + k_b s^2 / 2: the
        // condensed stiffness is D_w - (D_w d)(d^T D_w) / (k_b + d^T D_w d),
        // another algebra than the code's (which eliminates the tip's
        // absolute position).
        let (kb, t) = (900.0, 50.0);
        let d = unit([0.3, -0.2, 0.9]);
        let dw = wire()
            .end_dynamic_stiffness(0.0, t, LossSelect::ALL)
            .unwrap();
        let bm = BladedMember::new(Box::new(wire()), blade(kb, d, None));
        let got = bm.end_dynamic_stiffness(0.0, t, LossSelect::ALL).unwrap();
        let kbc = C::new(kb, kb * 1e-4);
        let mut v = [Z; 12];
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = (0..3).map(|k| dw[i][k] * d[k]).sum();
        }
        let c = kbc + (0..3).map(|k| v[k] * d[k]).sum::<C>();
        let mut want = dw;
        for i in 0..12 {
            for j in 0..12 {
                want[i][j] -= v[i] * v[j] / c;
            }
        }
        // the reference subtracts numbers of the wire's axial stiffness
        // (2e4 N/m) to leave the blade's: 1e-12 of the largest entry
        assert!(rel_diff(&got, &want) < 1e-12, "{}", rel_diff(&got, &want));
        // a rigid translation of both ends strains nothing
        for axis in 0..3 {
            for (i, row) in got.iter().enumerate() {
                let f = row[axis] + row[6 + axis];
                assert!(f.norm() < 1e-9 * max_norm(&got), "{axis} {i}: {f}");
            }
        }
        // symmetric, and no longer symmetric about the wire's axis
        for i in 0..12 {
            for j in 0..12 {
                assert!((got[i][j] - got[j][i]).norm() <= 1e-12 * max_norm(&got));
            }
        }
        assert!(!bm.reflection_symmetric() && !bm.frame_independent());
    }

    #[test]
    fn blade_along_a_tilted_member_is_the_axial_blade() {
        // A member tilted by 0.4 rad about y (frame R: local z -> (sin, 0,
        // cos)) with its blade aimed along that axis acts as the axial
        // blade in the member's frame; a vertical blade on it does not.
        let (s, c) = 0.4f64.sin_cos();
        let r = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]];
        let axial = BladedMember::new(Box::new(wire()), blade(700.0, [0.0, 0.0, 1.0], None));
        let mut along = BladedMember::new(Box::new(wire()), blade(700.0, [s, 0.0, c], None));
        along.set_frame(&r);
        let dl = along.direction_local();
        assert!(dl[0].abs() < 1e-15 && dl[1].abs() < 1e-15 && (dl[2] - 1.0).abs() < 1e-15);
        assert!(along.reflection_symmetric() && along.frame_independent());
        let a = axial
            .end_dynamic_stiffness(0.0, 40.0, LossSelect::ALL)
            .unwrap();
        let b = along
            .end_dynamic_stiffness(0.0, 40.0, LossSelect::ALL)
            .unwrap();
        assert_eq!(a, b);
        let mut vertical = BladedMember::new(Box::new(wire()), blade(700.0, [0.0, 0.0, 1.0], None));
        vertical.set_frame(&r);
        let dl = vertical.direction_local();
        assert!(
            (dl[0] + s).abs() < 1e-15 && (dl[2] - c).abs() < 1e-15,
            "{dl:?}"
        );
        assert!(!vertical.reflection_symmetric());
    }

    #[test]
    fn across_stiffness_is_in_series_sideways() {
        // With a finite stiffness k_c across its tip, a vertical blade on a
        // vertical wire is k_c in series with the wire's lateral stiffness
        // (ends translating without turning) and k_b in series with its
        // axial one, seen from the bottom end with the top fixed.
        let (kb, kc, t) = (800.0, 120.0, 30.0);
        let dw = wire()
            .end_dynamic_stiffness(0.0, t, LossSelect::NONE)
            .unwrap();
        let bm = BladedMember::new(Box::new(wire()), blade(kb, [0.0, 0.0, 1.0], Some(kc)));
        let d = bm.end_dynamic_stiffness(0.0, t, LossSelect::NONE).unwrap();
        let series = |a: f64, b: f64| a * b / (a + b);
        for (i, k) in [(6, kc), (7, kc), (8, kb)] {
            let want = series(k, dw[i][i].re);
            assert!(
                (d[i][i].re / want - 1.0).abs() < 1e-12,
                "{i}: {} vs {want}",
                d[i][i]
            );
        }
        // the tip turns with the body above: the bottom's rotation sees the
        // wire's bending with its top end free to translate only
        assert!(bm.reflection_symmetric() && bm.frame_independent());
        // a very stiff across spring is the rigid blade, tilted or not
        for dir in [[0.0, 0.0, 1.0], [0.3, -0.2, 0.9]] {
            let rigid = BladedMember::new(Box::new(wire()), blade(kb, dir, None));
            let stiff = BladedMember::new(Box::new(wire()), blade(kb, dir, Some(1e13)));
            let a = rigid
                .end_dynamic_stiffness(0.0, t, LossSelect::ALL)
                .unwrap();
            let b = stiff
                .end_dynamic_stiffness(0.0, t, LossSelect::ALL)
                .unwrap();
            // differences of order k_wire / k_c = 2e4 / 1e13
            assert!(rel_diff(&b, &a) < 1e-7, "{dir:?}: {}", rel_diff(&b, &a));
        }
        // a count: the pivot K_b + D_w[t, t] is positive definite at rest
        assert_eq!(bm.clamped_modes_below(1e-3, t).unwrap(), 0);
    }

    #[test]
    fn blade_material_loss_is_bulk_plus_debye_peak() {
        // maraging steel blade 4.2 mm thick at 290 K (pygwinc aLIGO values):
        // tau = rho C t^2 / (pi^2 K), Delta = E alpha^2 T / (rho C).
        let mut m = MaterialDb::embedded().get("steel-c85").unwrap().clone();
        m.density_kg_m3 = 7800.0;
        m.specific_heat_j_per_kg_k = 460.0;
        m.thermal_conductivity_w_per_m_k = 20.0;
        m.thermal_expansion_per_k = 11e-6;
        m.youngs_modulus_pa = 187e9;
        m.loss_bulk = 1e-4;
        let (t, temp) = (4.2e-3, 290.0);
        let b = Blade::vertical(
            5200.0,
            BladeLoss::Material {
                material: m,
                thickness_m: t,
                temperature_k: temp,
            },
        );
        let tau = 7800.0 * 460.0 * t * t / (PI * PI * 20.0);
        let delta = 187e9 * 11e-6 * 11e-6 * temp / (7800.0 * 460.0);
        for f in [1.0, 10.0, 100.0] {
            let w = 2.0 * PI * f;
            let want = 1e-4 + delta * w * tau / (1.0 + (w * tau).powi(2));
            let got = b.loss_angle(w, LossSelect::ALL);
            assert!((got / want - 1.0).abs() < 1e-12, "{f}: {got} vs {want}");
        }
        assert_eq!(b.loss_angle(10.0, LossSelect::NONE), 0.0);
    }

    /// A file entry resolved as the model layer does.
    fn from_spec(
        spec: &crate::model::assembly::BladeSpec,
        temperature_k: f64,
        material: impl Fn(&str) -> Result<Material, String>,
    ) -> Result<Blade, (String, String)> {
        spec.desc().resolve(temperature_k, material)
    }

    #[test]
    fn bad_blade_specs_name_the_field() {
        let spec = |s: &str| -> crate::model::assembly::BladeSpec { toml::from_str(s).unwrap() };
        let mat = |_: &str| -> Result<Material, String> { Err("unknown material".into()) };
        let e = from_spec(&spec("stiffness = -1"), 300.0, mat).unwrap_err();
        assert_eq!(e.0, "stiffness");
        let e = from_spec(
            &spec("stiffness = \"3000 N/m\"\nmaterial = \"x\""),
            300.0,
            mat,
        )
        .unwrap_err();
        assert_eq!(e.0, "thickness");
        let e = from_spec(
            &spec("stiffness = 1\nloss = 1e-4\nmaterial = \"x\""),
            300.0,
            mat,
        )
        .unwrap_err();
        assert_eq!(e.0, "loss");
        for bad in [
            "direction = [0, 0, 0]",
            "direction = [0, nan, 1]",
            "direction = [0, 0, -inf]",
        ] {
            let e = from_spec(&spec(&format!("stiffness = 1\n{bad}")), 300.0, mat).unwrap_err();
            assert_eq!(e.0, "direction", "{bad}");
        }
        let e = from_spec(&spec("stiffness = 1\nacross_stiffness = -2"), 300.0, mat).unwrap_err();
        assert_eq!(e.0, "across_stiffness");
        // any finite length is a direction
        let b = from_spec(
            &spec("stiffness = 1\ndirection = [3e300, 0, 4e300]"),
            300.0,
            mat,
        )
        .unwrap();
        assert!((b.direction[0] - 0.6).abs() < 1e-15 && (b.direction[2] - 0.8).abs() < 1e-15);
    }
}
