//! Exact dynamic stiffness of one uniform section: the tensioned
//! Euler-Bernoulli beam (thesis eq. 3.1) in one principal plane, the axial
//! rod and the torsion shaft.
//!
//! The beam equation F_T X'' - E I X'''' = rho_L X_tt (thesis eq. 3.1) with
//! X ~ e^{i w t} has the roots k_t (oscillatory) and k_e (evanescent) of
//! thesis eqs. 3.3-3.4. The printed basis cos, sin, cosh, sinh (eq. 3.2)
//! overflows for stiff sections (k_e L of several hundred) and its
//! determinant has spurious roots (docs/thesis-errata.md). Here the basis is
//! bounded:
//!
//! - k_e L > 2: cos(k_t z), sin(k_t z)/k_t, e^{-k_e z}, e^{-k_e (L - z)};
//!   every function and derivative is at most of order k_e^3 and nothing
//!   overflows, however stiff the section;
//! - k_e L <= 2: the four initial-value solutions of the ODE by power series
//!   (exact, and regular in the degenerate limits w -> 0 and F_T -> 0 where
//!   the exponential pair coincides).
//!
//! The 4 x 4 dynamic stiffness follows as D = F B^{-1}, where B maps basis
//! coefficients to end displacements and slopes and F to end forces and
//! moments. Everything is generic over [`Field`] so that the same code gives
//! the real, loss-free stiffness (for mode counting) and the complex one
//! with the modulus E (1 + i phi) (for loss and thermal noise).
//!
//! Local conventions: z runs from the section's lower end (z = 0) to its
//! upper end (z = L); the degrees of freedom are `[w(0), w'(0), w(L), w'(L)]`
//! and the generalised forces, applied by the outside to the section, are
//! `[E I w'''(0) - F_T w'(0), -E I w''(0), -E I w'''(L) + F_T w'(L), E I w''(L)]`
//! (from integrating the energy by parts), so that D is symmetric and at
//! w = 0 equals the static stiffness.
#![allow(clippy::needless_range_loop)]

/// pi rounded down, for strict lower bounds.
pub(crate) const PI_LOW: f64 = std::f64::consts::PI * (1.0 - 1e-5);
pub use crate::linalg::Field;
use crate::linalg::{solve4, solve_dense};
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// sin(x)/x, regular at 0.
fn sinc<F: Field>(x: F) -> F {
    if x.modulus() < 1e-3 {
        let x2 = x * x;
        F::one() - x2.scale(1.0 / 6.0) + (x2 * x2).scale(1.0 / 120.0)
    } else {
        x.sin() / x
    }
}

/// cos(x) and sin(x)/x together (see [`sinc`]).
#[inline]
fn cos_sinc<F: Field>(x: F) -> (F, F) {
    let (c, s) = x.cos_sin();
    if x.modulus() < 1e-3 {
        (c, sinc(x))
    } else {
        (c, s / x)
    }
}

/// The bounded basis of a tensioned beam section at one frequency.
#[derive(Clone, Copy, Debug)]
pub struct BeamBasis<F: Field> {
    /// Bending stiffness E I (complex with loss), N m^2.
    pub ei: F,
    /// Tension, N.
    pub tension: f64,
    /// Section length, m.
    pub length: f64,
    /// k_t^2 (thesis eq. 3.3 squared), 1/m^2.
    pub kt2: F,
    /// k_e^2 (thesis eq. 3.4 squared), 1/m^2.
    pub ke2: F,
    ke: F,
    kt: F,
    /// The tension as a field value (complex only for a complex-step
    /// derivative, see [`shape_integrals`]).
    t: F,
    series: bool,
}

/// Number of series terms (per basis function) for short sections.
const SERIES_TERMS: usize = 44;

impl<F: Field> BeamBasis<F> {
    /// The basis for bending stiffness `ei`, tension `tension`, linear
    /// density `rho_l` and length `length` at angular frequency `omega`.
    pub fn new(ei: F, tension: f64, rho_l: f64, length: f64, omega: f64) -> Self {
        Self::with_loads(ei, F::re(tension), F::re(rho_l * omega * omega), length)
    }

    /// The basis for bending stiffness `ei`, tension `t` and inertia load
    /// `rw2` = rho_L w^2 as field values (complex tension or inertia only
    /// for complex-step derivatives).
    fn with_loads(ei: F, t: F, rw2: F, length: f64) -> Self {
        // thesis eqs. 3.3-3.4: k^2 = (-+T + sqrt(T^2 + 4 E I rho w^2)) / 2 E I,
        // k_t^2 rationalised to avoid cancellation at low frequency.
        let disc = (t * t + ei * rw2.scale(4.0)).sqrt();
        let sum = t + disc;
        let (kt2, ke2) = if sum.modulus() == 0.0 {
            (F::zero(), F::zero())
        } else {
            (rw2.scale(2.0) / sum, sum / (ei.scale(2.0)))
        };
        let ke = ke2.sqrt();
        let kt = kt2.sqrt();
        let series = ke.modulus() * length <= 2.0;
        BeamBasis {
            ei,
            tension: t.real(),
            length,
            kt2,
            ke2,
            ke,
            kt,
            t,
            series,
        }
    }

    /// Values and first three derivatives of the four basis functions at `z`
    /// (0 <= z <= L): `out[j][d]` is d^d/dz^d of function j.
    pub fn eval(&self, z: f64) -> [[F; 4]; 4] {
        if self.series {
            self.eval_series(z)
        } else {
            self.eval_exp(z)
        }
    }

    fn eval_exp(&self, z: f64) -> [[F; 4]; 4] {
        let x = self.kt.scale(z);
        let c = x.cos();
        let zs = sinc(x).scale(z); // sin(k_t z) / k_t
        let e0 = (-self.ke.scale(z)).exp();
        let e1 = (-self.ke.scale(self.length - z)).exp();
        self.exp_rows(c, zs, e0, e1)
    }

    fn exp_rows(&self, c: F, zs: F, e0: F, e1: F) -> [[F; 4]; 4] {
        let (kt2, ke, ke2) = (self.kt2, self.ke, self.ke2);
        let ke3 = ke2 * ke;
        [
            [c, -kt2 * zs, -kt2 * c, kt2 * kt2 * zs],
            [zs, c, -kt2 * zs, -kt2 * c],
            [e0, -ke * e0, ke2 * e0, -ke3 * e0],
            [e1, ke * e1, ke2 * e1, ke3 * e1],
        ]
    }

    fn eval_series(&self, z: f64) -> [[F; 4]; 4] {
        // X'''' = a X'' + b X with a = T / E I = k_e^2 - k_t^2 and
        // b = rho w^2 / E I = k_e^2 k_t^2; function j has X^(i)(0) = delta_ij.
        let a = self.ke2 - self.kt2;
        let b = self.ke2 * self.kt2;
        let mut out = [[F::zero(); 4]; 4];
        if z == 0.0 {
            for (j, row) in out.iter_mut().enumerate() {
                row[j] = F::one();
            }
            return out;
        }
        // d_n = c_n z^n, so X^(i)(z) = sum n!/(n-i)! d_n / z^i; the four
        // functions share the recurrence and run together.
        let az2 = a.scale(z * z);
        let bz4 = b.scale(z.powi(4));
        // ring of the last four coefficient vectors d_{n-3..n}
        let mut ring = [[F::zero(); 4]; 4];
        let mut big = [0.0f64; 4];
        let mut fact = 1.0;
        for j in 0..4 {
            if j > 0 {
                fact *= j as f64;
            }
            ring[j][j] = F::re(z.powi(j as i32) / fact);
            big[j] = ring[j][j].modulus();
        }
        let mut s = [[F::zero(); 4]; 4]; // s[function][derivative]
        let mut quiet = 0;
        for n in 0..SERIES_TERMS {
            let nf = n as f64;
            let dn = if n < 4 {
                ring[n]
            } else {
                // d_n from d_{n-2} and d_{n-4}
                let m = nf - 4.0;
                let den = 1.0 / ((m + 1.0) * (m + 2.0) * (m + 3.0) * (m + 4.0));
                let c2 = (m + 1.0) * (m + 2.0);
                let (d2, d4) = (ring[(n - 2) % 4], ring[n % 4]);
                let mut v = [F::zero(); 4];
                for j in 0..4 {
                    v[j] = (az2 * d2[j].scale(c2) + bz4 * d4[j]).scale(den);
                }
                ring[n % 4] = v;
                v
            };
            let w = [1.0, nf, nf * (nf - 1.0), nf * (nf - 1.0) * (nf - 2.0)];
            for j in 0..4 {
                for (k, wk) in w.iter().enumerate() {
                    s[j][k] += dn[j].scale(*wk);
                }
            }
            if n >= 4 {
                if (0..4).all(|j| dn[j].modulus() <= 1e-18 * big[j]) {
                    quiet += 1;
                    if quiet >= 4 {
                        break;
                    }
                } else {
                    quiet = 0;
                }
            }
        }
        for (j, row) in out.iter_mut().enumerate() {
            row[0] = s[j][0];
            row[1] = s[j][1].scale(1.0 / z);
            row[2] = s[j][2].scale(1.0 / (z * z));
            row[3] = s[j][3].scale(1.0 / (z * z * z));
        }
        out
    }

    /// The matrix B: rows `[w(0), w'(0), w(L), w'(L)]`, columns the basis.
    fn end_values(&self) -> ([[F; 4]; 4], [[F; 4]; 4]) {
        if self.series {
            return (self.eval(0.0), self.eval(self.length));
        }
        // the transcendental functions once for both ends
        let l = self.length;
        let x = self.kt.scale(l);
        let (c, sc) = cos_sinc(x);
        let zs = sc.scale(l);
        let e = (-self.ke.scale(l)).exp();
        (
            self.exp_rows(F::one(), F::zero(), F::one(), e),
            self.exp_rows(c, zs, e, F::one()),
        )
    }

    /// The 4 x 4 dynamic stiffness, DOFs `[w(0), w'(0), w(L), w'(L)]`.
    /// `None` at a clamped-clamped resonance of the section (B singular).
    pub fn stiffness(&self) -> Option<[[F; 4]; 4]> {
        let (v0, vl) = self.end_values();
        let ei = self.ei;
        let t = self.t;
        // B^T (4x4): row j = basis function j, columns the four end values.
        let mut bt = [[F::zero(); 4]; 4];
        let mut ft = [[F::zero(); 4]; 4];
        for j in 0..4 {
            bt[j] = [v0[j][0], v0[j][1], vl[j][0], vl[j][1]];
            ft[j] = [
                ei * v0[j][3] - t * v0[j][1],
                -(ei * v0[j][2]),
                -(ei * vl[j][3]) + t * vl[j][1],
                ei * vl[j][2],
            ];
        }
        // D B = F  <=>  B^T D^T = F^T.
        let dt = solve4(bt, ft)?;
        let mut d = [[F::zero(); 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                // dt holds D^T; symmetrise to remove rounding.
                d[i][j] = (dt[j][i] + dt[i][j]).scale(0.5);
            }
        }
        if d.iter().flatten().all(|x| x.finite()) {
            Some(d)
        } else {
            None
        }
    }

    /// Basis coefficients for end values `[w(0), w'(0), w(L), w'(L)]`.
    pub fn coefficients(&self, ends: [F; 4]) -> Option<[F; 4]> {
        let (v0, vl) = self.end_values();
        let mut b = [F::zero(); 16];
        for j in 0..4 {
            b[j] = v0[j][0];
            b[4 + j] = v0[j][1];
            b[8 + j] = vl[j][0];
            b[12 + j] = vl[j][1];
        }
        let mut rhs = ends;
        if solve_dense(&mut b, 4, &mut rhs, 1) {
            Some(rhs)
        } else {
            None
        }
    }
}

/// A value with three first-order derivative parts (forward-mode automatic
/// differentiation, exact to rounding): the dynamic stiffness evaluated on
/// it gives its partial derivatives in E I, F_T and rho_L w^2 in one pass.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Dual3 {
    v: f64,
    d: [f64; 3],
}

impl Dual3 {
    fn chain(self, f: f64, df: f64) -> Self {
        Dual3 {
            v: f,
            d: [df * self.d[0], df * self.d[1], df * self.d[2]],
        }
    }
}

impl Add for Dual3 {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Dual3 {
            v: self.v + o.v,
            d: [self.d[0] + o.d[0], self.d[1] + o.d[1], self.d[2] + o.d[2]],
        }
    }
}
impl Sub for Dual3 {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Dual3 {
            v: self.v - o.v,
            d: [self.d[0] - o.d[0], self.d[1] - o.d[1], self.d[2] - o.d[2]],
        }
    }
}
impl Mul for Dual3 {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let (a, b) = (self.v, o.v);
        Dual3 {
            v: a * b,
            d: [
                self.d[0] * b + a * o.d[0],
                self.d[1] * b + a * o.d[1],
                self.d[2] * b + a * o.d[2],
            ],
        }
    }
}
impl Div for Dual3 {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let q = self.v * inv;
        Dual3 {
            v: q,
            d: [
                (self.d[0] - q * o.d[0]) * inv,
                (self.d[1] - q * o.d[1]) * inv,
                (self.d[2] - q * o.d[2]) * inv,
            ],
        }
    }
}
impl Neg for Dual3 {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Dual3 {
            v: -self.v,
            d: [-self.d[0], -self.d[1], -self.d[2]],
        }
    }
}
impl AddAssign for Dual3 {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl SubAssign for Dual3 {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl Field for Dual3 {
    fn re(x: f64) -> Self {
        Dual3 { v: x, d: [0.0; 3] }
    }
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        if r == 0.0 && self.d == [0.0; 3] {
            // a constant zero (k_t at w = 0) stays a constant zero
            return self;
        }
        self.chain(r, 0.5 / r)
    }
    fn exp(self) -> Self {
        let e = self.v.exp();
        self.chain(e, e)
    }
    fn cos(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.chain(c, -s)
    }
    fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.chain(s, c)
    }
    #[inline]
    fn cos_sin(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (self.chain(c, -s), self.chain(s, c))
    }
    fn modulus(self) -> f64 {
        self.v.abs()
    }
    fn real(self) -> f64 {
        self.v
    }
    fn imag(self) -> f64 {
        0.0
    }
    fn scale(self, s: f64) -> Self {
        self.chain(self.v * s, s)
    }
    fn complex(re: f64, _im: f64) -> Self {
        Self::re(re)
    }
    fn finite(self) -> bool {
        self.v.is_finite() && self.d.iter().all(|x| x.is_finite())
    }
}

/// `u^T (dD/dp) u` for p = E I, F_T, rho_L w^2 (the last only when
/// `with_inertia`; at w = 0 its derivative does not exist in this basis).
fn stiffness_derivatives(
    ei: f64,
    tension: f64,
    rw2: f64,
    length: f64,
    ends: [f64; 4],
    with_inertia: bool,
) -> Option<[f64; 3]> {
    if !(rw2 > 0.0 || tension > 0.0) {
        // k_e^2 k_t^2 and k_e^2 - k_t^2 both vanish: sqrt(T^2 + 4 E I rho w^2)
        // has no derivative there
        return None;
    }
    let seed = |v: f64, k: usize| {
        let mut d = [0.0; 3];
        d[k] = 1.0;
        Dual3 { v, d }
    };
    let r = if with_inertia {
        seed(rw2, 2)
    } else {
        Dual3::re(rw2)
    };
    let d = BeamBasis::with_loads(seed(ei, 0), seed(tension, 1), r, length).stiffness()?;
    let mut out = [0.0; 3];
    for i in 0..4 {
        for j in 0..4 {
            let u = ends[i] * ends[j];
            for (o, dd) in out.iter_mut().zip(d[i][j].d) {
                *o += u * dd;
            }
        }
    }
    out.iter().all(|x| x.is_finite()).then_some(out)
}

/// The integrals `[int w^2, int w'^2, int w''^2]` dz over a loss-free
/// tensioned beam piece of length `length` whose exact shape at
/// `rw2` = rho_L w^2 > 0 has end values `ends` = `[w(0), w'(0), w(L), w'(L)]`,
/// without sampling the shape.
///
/// For the exact shape, `Pi = u^T D u = int (E I w''^2 + T w'^2 - rho_L w^2
/// w^2) dz` (integrate by parts with the beam equation, thesis eq. 3.1, and
/// the end forces of this module's conventions), and `Pi` is stationary in
/// `w` at fixed end values, so its partial derivatives in E I, F_T and
/// rho_L w^2 at fixed `u` are the three integrals (the last with a minus
/// sign). The derivatives come from one evaluation of D on dual numbers
/// (forward-mode differentiation, exact to rounding). `None` where the
/// piece is at a clamped-clamped resonance (D does not exist) or
/// `rw2 <= 0` (see [`static_shape_integrals`]).
pub fn shape_integrals(
    ei: f64,
    tension: f64,
    rw2: f64,
    length: f64,
    ends: [f64; 4],
) -> Option<[f64; 3]> {
    if rw2.is_nan() || rw2 <= 0.0 {
        return None;
    }
    let [dei, dt, drw2] = stiffness_derivatives(ei, tension, rw2, length, ends, true)?;
    Some([-drw2, dt, dei])
}

/// `[int w'^2, int w''^2]` dz of the static (w = 0) shape with end values
/// `ends`, as [`shape_integrals`] does at w > 0.
pub fn static_shape_integrals(
    ei: f64,
    tension: f64,
    length: f64,
    ends: [f64; 4],
) -> Option<[f64; 2]> {
    let [dei, dt, _] = stiffness_derivatives(ei, tension, 0.0, length, ends, false)?;
    Some([dt, dei])
}

/// The integrals `[int u^2, int u'^2]` dz over a uniform rod or shaft of
/// stiffness `s` (E A, or G J + F_T I_p / A), inertia per length `mu` and
/// length `length` whose exact shape at `omega` > 0 has end values `ends` =
/// `[u(0), u(L)]`: as [`shape_integrals`], from the derivatives of
/// `u^T D u = int (s u'^2 - mu w^2 u^2) dz` in `s` and `mu` (dual numbers).
/// `None` at a clamped-clamped resonance.
pub fn rod_integrals(s: f64, mu: f64, length: f64, omega: f64, ends: [f64; 2]) -> Option<[f64; 2]> {
    if omega.is_nan() || omega <= 0.0 {
        return None;
    }
    let seed = |v: f64, k: usize| {
        let mut d = [0.0; 3];
        d[k] = 1.0;
        Dual3 { v, d }
    };
    let d = rod_stiffness_with(seed(s, 0), seed(mu, 1), length, omega)?;
    let mut out = [0.0; 2];
    for i in 0..2 {
        for j in 0..2 {
            let u = ends[i] * ends[j];
            out[1] += u * d[i][j].d[0];
            out[0] -= u * d[i][j].d[1] / (omega * omega);
        }
    }
    out.iter().all(|x| x.is_finite()).then_some(out)
}

/// Dynamic stiffness of a uniform rod or shaft, DOFs `[end z = 0, end z = L]`:
/// `s k / sin(k L) [[cos kL, -1], [-1, cos kL]]` with k = w sqrt(mu / s),
/// where `s` is E A (axial) or G J + F_T I_p / A (torsion) and `mu` the mass
/// or polar inertia per length. `None` at a clamped-clamped resonance.
pub fn rod_stiffness<F: Field>(s: F, mu: f64, length: f64, omega: f64) -> Option<[[F; 2]; 2]> {
    rod_stiffness_with(s, F::re(mu), length, omega)
}

/// [`rod_stiffness`] with the inertia per length as a field value.
fn rod_stiffness_with<F: Field>(s: F, mu: F, length: f64, omega: f64) -> Option<[[F; 2]; 2]> {
    let kl = (mu / s).sqrt().scale(omega * length);
    let (c, sc) = cos_sinc(kl);
    if sc.modulus() < 1e-300 {
        return None;
    }
    let k0 = s / sc.scale(length);
    let d = [[k0 * c, -k0], [-k0, k0 * c]];
    if d.iter().flatten().all(|x| x.finite()) {
        Some(d)
    } else {
        None
    }
}

/// Number of clamped-clamped natural frequencies of a uniform rod or shaft
/// strictly below `omega`: the n >= 1 with n pi < k L (the closed-form J0 of
/// Wittrick & Williams 1971 for axial and torsional members).
pub fn rod_clamped_count(s: f64, mu: f64, length: f64, omega: f64) -> usize {
    let x = omega * length * (mu / s).sqrt() / std::f64::consts::PI;
    if x.is_nan() || x <= 0.0 || !x.is_finite() {
        return 0;
    }
    let n = x.floor();
    (if n == x { n - 1.0 } else { n }).max(0.0) as usize
}

/// A lower bound on the fundamental clamped-clamped angular frequency of a
/// tensioned beam piece of length `l`: the larger of the taut string's
/// pi/l sqrt(T/rho) and the untensioned clamped beam's (4.73/l)^2
/// sqrt(EI/rho). Both stiffness terms are positive, so by Rayleigh's
/// principle every eigenvalue of the combined problem exceeds each bound.
pub fn beam_clamped_lower_bound(ei: f64, tension: f64, rho_l: f64, l: f64) -> f64 {
    // Slightly rounded-down constants keep the bound strict.
    let string = PI_LOW / l * (tension.max(0.0) / rho_l).sqrt();
    let beam = (4.7300 / l).powi(2) * (ei / rho_l).sqrt();
    string.max(beam)
}

/// Wavenumbers k_t, k_e (thesis eqs. 3.3-3.4) of a loss-free tensioned beam
/// at `omega`, or `None` outside the closed-form J0's domain (E I > 0,
/// T >= 0, rho > 0, omega > 0, all finite).
fn beam_wavenumbers(ei: f64, tension: f64, rho_l: f64, omega: f64) -> Option<(f64, f64)> {
    let ok = ei > 0.0 && ei.is_finite() && tension >= 0.0 && tension.is_finite();
    if !(ok && rho_l > 0.0 && rho_l.is_finite() && omega > 0.0 && omega.is_finite()) {
        return None;
    }
    let rw2 = rho_l * omega * omega;
    let sum = tension + (tension * tension + 4.0 * ei * rw2).sqrt();
    let (kt, ke) = ((2.0 * rw2 / sum).sqrt(), (sum / (2.0 * ei)).sqrt());
    (kt > 0.0 && kt.is_finite() && ke.is_finite()).then_some((kt, ke))
}

/// Exact number J0 of clamped-clamped natural frequencies strictly below
/// `omega` of a uniform loss-free Euler-Bernoulli beam of length `l` under
/// tension (the bending J0 of Wittrick & Williams 1970, Howson & Williams
/// 1973). `None` outside E I > 0, T >= 0 (compression is not covered: use
/// pieces short enough that J0 = 0).
///
/// ## Derivation
/// Write a = k_t l, b = k_e l, alpha = a / 2, beta = b / 2 (b >= a > 0 for
/// omega > 0, T >= 0). With xi measured from mid-span the solutions are
/// spanned by cos k_t xi, cosh k_e xi (even) and sin k_t xi, sinh k_e xi
/// (odd); reflection commutes with the problem, so every clamped-clamped
/// mode is even or odd and each parity contributes at most one mode per
/// frequency (one of its two end rows is never zero). Imposing w = w' = 0 at
/// xi = l/2:
///
/// - even: phi_s = alpha tan alpha + beta tanh beta = 0,
/// - odd:  phi_a = tan(alpha) / alpha - tanh(beta) / beta = 0
///
/// (together the factors of 1 - cos a cosh b + (b^2 - a^2)/(2ab) sin a sinh b).
/// Both k_t and k_e increase strictly with omega; alpha tan alpha and
/// tan(alpha)/alpha increase strictly in alpha on each branch between poles
/// ((sin a cos a + a) / cos^2 > 0, (a - sin a cos a) / (a^2 cos^2) > 0),
/// beta tanh beta increases and tanh(beta)/beta decreases. So phi_s and
/// phi_a increase strictly with omega on each branch, from -inf to +inf:
/// exactly one root per branch. On the first branches (alpha < pi/2)
/// phi_s > 0 and phi_a > 0 (tan(alpha)/alpha > 1 > tanh(beta)/beta): no root.
/// At alpha = n pi the odd function is -tanh(beta)/beta < 0 and at alpha =
/// (n + 1) pi the even one is beta tanh beta > 0, which places the roots:
/// even modes at a in ((2n+1) pi, (2n+2) pi), odd modes at a in (2n pi,
/// (2n+1) pi), n >= 1. Hence exactly one clamped-clamped mode m >= 1 in each
/// interval m pi < a < (m+1) pi (odd m even-parity, even m odd-parity;
/// at T = 0: beta l = 4.730, 7.853, 10.996, ...; as E I -> 0 they tend to
/// a = m pi from above, the string's).
///
/// With i = floor(a / pi): modes 1..i-1 lie below, modes > i above, and mode
/// i (i >= 1) lies below iff its branch function is positive now. With
/// theta = (a - i pi) / 2 in [0, pi/2) and t = tanh beta, that is
///
/// - i odd:  phi_s > 0  <=>  beta t sin(theta) > alpha cos(theta),
/// - i even: phi_a > 0  <=>  beta sin(theta) > alpha t cos(theta),
///
/// so J0 = i - 1 + [test] (J0 = 0 for i = 0). Every quantity is bounded
/// (tanh, sin, cos): no overflow for any k_e l.
pub fn beam_clamped_count(ei: f64, tension: f64, rho_l: f64, l: f64, omega: f64) -> Option<usize> {
    if !(l > 0.0 && l.is_finite()) {
        return None;
    }
    if omega == 0.0 && ei > 0.0 && tension >= 0.0 {
        return Some(0);
    }
    let (kt, ke) = beam_wavenumbers(ei, tension, rho_l, omega)?;
    let a = kt * l;
    let i = (a / std::f64::consts::PI).floor();
    if i < 1.0 {
        return Some(0);
    }
    if i > 1e15 {
        return None;
    }
    let theta = 0.5 * (a - i * std::f64::consts::PI).max(0.0);
    let (alpha, beta, t) = (0.5 * a, 0.5 * ke * l, (0.5 * ke * l).tanh());
    let (s, c) = theta.sin_cos();
    let below = if i % 2.0 == 1.0 {
        beta * t * s > alpha * c
    } else {
        beta * s > alpha * t * c
    };
    Some(i as usize - 1 + usize::from(below))
}

/// The clamped-clamped characteristic function of a loss-free tensioned
/// beam, scaled by 1 / cosh(k_e l) so that it never overflows:
/// sech b - cos a + (b^2 - a^2) / (2 a b) sin a tanh b (a = k_t l,
/// b = k_e l, b^2 - a^2 = T l^2 / E I). Its zeros are the clamped-clamped
/// frequencies; det D of a chain times the product of these over its members
/// is analytic (Wittrick & Williams), which the root refinement uses.
pub fn beam_clamped_char(ei: f64, tension: f64, rho_l: f64, l: f64, omega: f64) -> Option<f64> {
    let (kt, ke) = beam_wavenumbers(ei, tension, rho_l, omega)?;
    let (a, b) = (kt * l, ke * l);
    let d2 = tension * l * l / ei; // b^2 - a^2 without cancellation
    let sinc_a = if a < 1e-4 {
        1.0 - a * a / 6.0
    } else {
        a.sin() / a
    };
    let sech = if b > 700.0 { 0.0 } else { 1.0 / b.cosh() };
    Some(sech - a.cos() + d2 / (2.0 * b) * sinc_a * b.tanh())
}

/// Dilution factor E_el / (E_el + E_T) (thesis eq. 3.6: the bending
/// elastic energy over the elastic plus tension energy) of the
/// clamped-clamped mode of a loss-free tensioned beam whose natural
/// frequency is `omega`, in closed form from the characteristic function
/// of [`beam_clamped_char`] instead of quadrature over the mode shape.
/// `None` outside E I > 0, T >= 0, or where the characteristic function
/// is stationary (not a simple clamped-clamped frequency).
///
/// ## Derivation
/// By Rayleigh's principle (Hellmann-Feynman) d(w^2)/d(E I) at fixed T
/// is int X''^2 / int rho X^2 for the mass-normalised mode, so the
/// dilution E I int X''^2 / (w^2 int rho X^2) = (E I / w^2) d(w^2)/d(E I).
/// The characteristic function c(a, b) = sech b - cos a + r sin a tanh b,
/// r = (b^2 - a^2) / (2 a b) (a = k_t l, b = k_e l) depends on E I and w
/// only through P = a^2 b^2 = rho w^2 l^4 / E I and Q = b^2 - a^2 =
/// T l^2 / E I, so along the root c = 0 (implicit function theorem)
/// dilution = 1 + Q c_Q / (P c_P). With da/dP = 1 / (2 a S),
/// db/dP = 1 / (2 b S), da/dQ = -a / (2 S), db/dQ = b / (2 S),
/// S = a^2 + b^2, this is
///
/// dilution = (a^3 c_a + b^3 c_b) / (a b (b c_a + a c_b)),
///
/// c_a = sin a (1 + r_a tanh b) + r cos a tanh b, r_a = -b / (2 a^2) - 1 / (2 b),
/// c_b = -sech b tanh b + r_b sin a tanh b + r sin a sech^2 b,
/// r_b = 1 / (2 a) + a / (2 b^2),
///
/// free of cancellation (1 at T = 0, where b = a; 2 / (k_e l) for a
/// string-like ribbon, the familiar 2 sqrt(E I / T) / l). Scaling c by the
/// 1 / cosh b of [`beam_clamped_char`] does not change the ratio at a root.
pub fn beam_clamped_dilution(ei: f64, tension: f64, rho_l: f64, l: f64, omega: f64) -> Option<f64> {
    if !(l > 0.0 && l.is_finite()) {
        return None;
    }
    let (kt, ke) = beam_wavenumbers(ei, tension, rho_l, omega)?;
    let (a, b) = (kt * l, ke * l);
    let (sa, ca) = a.sin_cos();
    let th = b.tanh();
    let sech = if b > 700.0 { 0.0 } else { 1.0 / b.cosh() };
    // r = (b^2 - a^2) / (2 a b) with b^2 - a^2 = T l^2 / E I (no cancellation)
    let r = tension * l * l / ei / (2.0 * a * b);
    let r_a = -b / (2.0 * a * a) - 1.0 / (2.0 * b);
    let r_b = 1.0 / (2.0 * a) + a / (2.0 * b * b);
    let c_a = sa * (1.0 + r_a * th) + r * ca * th;
    let c_b = -sech * th + r_b * sa * th + r * sa * sech * sech;
    let den = a * b * (b * c_a + a * c_b);
    let d = (a * a * a * c_a + b * b * b * c_b) / den;
    (d.is_finite() && den != 0.0).then_some(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use num_complex::Complex64;
    use std::f64::consts::PI;

    /// Composite Gauss-Legendre (5 points on each of `n` panels) of the
    /// three shape integrals from the sampled basis.
    fn sampled_integrals(b: &BeamBasis<f64>, ends: [f64; 4], n: usize) -> [f64; 3] {
        let x = [
            0.0,
            0.538_469_310_105_683,
            -0.538_469_310_105_683,
            0.906_179_845_938_664,
            -0.906_179_845_938_664,
        ];
        let w = [
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
            0.236_926_885_056_189,
        ];
        let c = b.coefficients(ends).unwrap();
        let l = b.length;
        // uniform panels plus panels of 0.25 / k_e through the end layers
        let mut pts: Vec<f64> = (0..=n).map(|k| l * k as f64 / n as f64).collect();
        let ke = b.ke2.sqrt();
        let layer = (40.0 / ke).min(l / 2.0);
        let mut z = 0.0;
        while z < layer {
            pts.push(z);
            pts.push(l - z);
            z += 0.25 / ke;
        }
        pts.sort_by(f64::total_cmp);
        pts.dedup();
        let mut out = [0.0; 3];
        for p in pts.windows(2) {
            let h = p[1] - p[0];
            for (xi, wi) in x.iter().zip(w) {
                let z = p[0] + h * (0.5 + 0.5 * xi);
                let f = b.eval(z);
                let d: Vec<f64> = (0..3)
                    .map(|m| (0..4).map(|j| c[j] * f[j][m]).sum())
                    .collect();
                for m in 0..3 {
                    out[m] += 0.5 * h * wi * d[m] * d[m];
                }
            }
        }
        out
    }

    /// The dual-number energy integrals equal the static Hermite-cubic
    /// closed forms (w = 3 xi^2 - 2 xi^3: 13 L / 35, 6 / 5 L, 12 / L^3) in
    /// the untensioned quasi-static limit.
    #[test]
    fn shape_integrals_static_limit_is_the_hermite_cubic() {
        let (ei, l) = (2.0, 0.3);
        let [w2, w1, w0] = shape_integrals(ei, 0.0, 1e-9, l, [0.0, 0.0, 1.0, 0.0]).unwrap();
        assert_relative_eq!(w2, 13.0 * l / 35.0, max_relative = 1e-8);
        assert_relative_eq!(w1, 6.0 / (5.0 * l), max_relative = 1e-8);
        assert_relative_eq!(w0, 12.0 / l.powi(3), max_relative = 1e-8);
        // static: a tension of 1e-9 N changes the shape by T L^2 / E I ~ 5e-11
        let [w1, w0] = static_shape_integrals(ei, 1e-9, l, [0.0, 0.0, 1.0, 0.0]).unwrap();
        assert_relative_eq!(w1, 6.0 / (5.0 * l), max_relative = 1e-9);
        assert_relative_eq!(w0, 12.0 / l.powi(3), max_relative = 1e-9);
        // untensioned and static: sqrt(T^2) has no derivative at 0
        assert!(static_shape_integrals(ei, 0.0, l, [0.0, 0.0, 1.0, 0.0]).is_none());
    }

    /// Rod integrals against the closed form of u = sin(k z) / sin(k L)
    /// (ends 0 and 1): int u^2 = (L/2 - sin(2kL)/4k) / sin^2 kL and
    /// int u'^2 = k^2 (L/2 + sin(2kL)/4k) / sin^2 kL.
    #[test]
    fn rod_integrals_match_the_closed_form() {
        let (s, mu, l, w): (f64, f64, f64, f64) = (7.0e3, 2.2e-3, 0.6, 2.0 * PI * 9000.0);
        let k = w * (mu / s).sqrt();
        let sn = (k * l).sin();
        let [u2, du2] = rod_integrals(s, mu, l, w, [0.0, 1.0]).unwrap();
        let want_u2 = (l / 2.0 - (2.0 * k * l).sin() / (4.0 * k)) / (sn * sn);
        let want_du2 = k * k * (l / 2.0 + (2.0 * k * l).sin() / (4.0 * k)) / (sn * sn);
        assert_relative_eq!(u2, want_u2, max_relative = 1e-12);
        assert_relative_eq!(du2, want_du2, max_relative = 1e-12);
    }

    /// The dual-number integrals equal a dense quadrature of the sampled
    /// exact shape, on pieces from series-expansion (k_e L < 2) to
    /// boundary-layer (k_e L ~ 600) regimes and through several
    /// wavelengths; 1e-9 relative to the largest term (the quadrature is
    /// converged to better than that at 4000 panels).
    #[test]
    fn shape_integrals_match_dense_quadrature() {
        // (E I, T, rho_L, L, omega): a flexure, a bar, a stiff short bar,
        // a violin-range fibre
        let cases = [
            (5.25e-11, 73.6, 0.0048, 0.0005, 2.0 * PI * 400.0),
            (5.25e-5, 73.6, 0.05, 0.072, 2.0 * PI * 300.0),
            (6.6e-3, 73.6, 0.25, 0.02, 2.0 * PI * 50.0),
            (1.0e-6, 700.0, 3.0e-4, 0.6, 2.0 * PI * 2500.0),
        ];
        for (ei, t, rho, l, w) in cases {
            let b = BeamBasis::<f64>::new(ei, t, rho, l, w);
            for ends in [
                [1.0, 0.0, 0.0, 0.0],
                [0.3, -2.0, 1.0, 5.0],
                [0.0, 1.0, 0.0, -1.0],
            ] {
                let got = shape_integrals(ei, t, rho * w * w, l, ends).unwrap();
                let want = sampled_integrals(&b, ends, 4000);
                for m in 0..3 {
                    let scale = want[m].abs().max(1e-300);
                    assert!(
                        (got[m] - want[m]).abs() <= 1e-9 * scale,
                        "EI {ei} L {l} ends {ends:?} integral {m}: {} vs {}",
                        got[m],
                        want[m]
                    );
                }
            }
        }
    }

    fn static_beam(ei: f64, l: f64) -> [[f64; 4]; 4] {
        // Standard static beam stiffness for [w0, th0, wL, thL].
        let a = ei / l.powi(3);
        [
            [12.0 * a, 6.0 * a * l, -12.0 * a, 6.0 * a * l],
            [6.0 * a * l, 4.0 * a * l * l, -6.0 * a * l, 2.0 * a * l * l],
            [-12.0 * a, -6.0 * a * l, 12.0 * a, -6.0 * a * l],
            [6.0 * a * l, 2.0 * a * l * l, -6.0 * a * l, 4.0 * a * l * l],
        ]
    }

    #[test]
    fn static_limit_is_the_classical_beam() {
        let (ei, l) = (2.0, 0.7);
        let d = BeamBasis::new(ei, 0.0, 1.0, l, 0.0).stiffness().unwrap();
        let s = static_beam(ei, l);
        for i in 0..4 {
            for j in 0..4 {
                assert_relative_eq!(d[i][j], s[i][j], max_relative = 1e-12, epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn both_bases_agree_at_the_switch() {
        // Choose parameters with k_e L just below and above 2 and compare.
        let (ei, t, rho, l) = (1.0, 3.99, 1.0, 1.0);
        let w = 0.3;
        let a = BeamBasis::<f64>::new(ei, t, rho, l, w);
        let mut b = a;
        b.series = !a.series;
        let (da, db) = (a.stiffness().unwrap(), b.stiffness().unwrap());
        for i in 0..4 {
            for j in 0..4 {
                assert_relative_eq!(da[i][j], db[i][j], max_relative = 1e-11, epsilon = 1e-11);
            }
        }
    }

    #[test]
    fn stiff_rod_does_not_overflow() {
        // A 5 mm radius silica rod, 0.4 m, at 10 kHz: k_e L in the hundreds.
        let r: f64 = 5e-3;
        let ei = 72e9 * std::f64::consts::PI * r.powi(4) / 4.0;
        let rho = 2200.0 * std::f64::consts::PI * r * r;
        let bb = BeamBasis::<f64>::new(ei, 72.0, rho, 0.4, 2.0 * std::f64::consts::PI * 1e4);
        let d = bb.stiffness().unwrap();
        assert!(d.iter().flatten().all(|x| x.is_finite()));
        // and a thin fibre with k_e L ~ 1e4
        let r: f64 = 50e-6;
        let ei = 72e9 * std::f64::consts::PI * r.powi(4) / 4.0;
        let rho = 2200.0 * std::f64::consts::PI * r * r;
        let bb = BeamBasis::<Complex64>::new(Complex64::new(ei, ei * 1e-4), 50.0, rho, 0.6, 6000.0);
        assert!(bb.stiffness().unwrap().iter().flatten().all(|x| x.finite()));
    }

    /// The pieces method: split into m pieces whose clamped-clamped
    /// frequencies lie above omega (Rayleigh bound), so J0(piece) = 0 and
    /// the count is the number of negative eigenvalues of the assembled
    /// dynamic stiffness of the 2 (m - 1) interior DOFs.
    fn pieces_count(ei: f64, t: f64, rho: f64, l: f64, w: f64) -> Option<usize> {
        let mut m = 1;
        while beam_clamped_lower_bound(ei, t, rho, l / m as f64) <= w * (1.0 + 1e-9) {
            m += 1;
            if m > 120 {
                return None;
            }
        }
        if m == 1 {
            return Some(0);
        }
        let k = BeamBasis::<f64>::new(ei, t, rho, l / m as f64, w).stiffness()?;
        let n = 2 * (m - 1);
        let mut a = vec![0.0; n * n];
        // piece j joins interior nodes j - 1 and j (node -1 and m - 1 clamped)
        for j in 0..m {
            for r in 0..4 {
                for c in 0..4 {
                    let (nr, nc) = (
                        j as isize - 1 + (r / 2) as isize,
                        j as isize - 1 + (c / 2) as isize,
                    );
                    if nr < 0 || nc < 0 || nr as usize >= m - 1 || nc as usize >= m - 1 {
                        continue;
                    }
                    let (gr, gc) = (2 * nr as usize + r % 2, 2 * nc as usize + c % 2);
                    a[gr * n + gc] += k[r][c];
                }
            }
        }
        Some(crate::element::chain::sym_inertia(&mut a, n).neg)
    }

    #[test]
    fn closed_form_j0_matches_the_pieces_count() {
        // random sections from string-like to bar-like, f up to 10 kHz
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut u = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut checked, mut nonzero, mut max_j0) = (0, 0, 0);
        for _ in 0..6000 {
            let ei = 10f64.powf(-8.0 + 9.0 * u());
            let t = if u() < 0.15 {
                0.0
            } else {
                10f64.powf(-2.0 + 5.0 * u())
            };
            let rho = 10f64.powf(-4.0 + 4.0 * u());
            let l = 10f64.powf(-2.5 + 2.5 * u());
            let w = 2.0 * std::f64::consts::PI * 1e4 * u();
            let Some(want) = pieces_count(ei, t, rho, l, w) else {
                continue;
            };
            let got = beam_clamped_count(ei, t, rho, l, w).unwrap();
            assert_eq!(got, want, "ei {ei} t {t} rho {rho} l {l} w {w}");
            checked += 1;
            nonzero += usize::from(got > 0);
            max_j0 = max_j0.max(got);
        }
        assert!(
            checked > 2000 && nonzero > 1000 && max_j0 > 20,
            "{checked} {nonzero} {max_j0}"
        );
    }

    #[test]
    fn closed_form_j0_limits() {
        // zero tension: beta L = 4.7300, 7.8532, 10.9956, 14.1372, 17.2788
        let (ei, rho, l) = (2.0f64, 0.3f64, 0.7f64);
        let roots: [f64; 5] = [
            4.730_040_7,
            7.853_204_6,
            10.995_607_8,
            14.137_165_5,
            17.278_759_6,
        ];
        for (n, bl) in roots.iter().enumerate() {
            let w = (bl / l).powi(2) * (ei / rho).sqrt();
            assert_eq!(
                beam_clamped_count(ei, 0.0, rho, l, w * (1.0 - 1e-7)),
                Some(n)
            );
            assert_eq!(
                beam_clamped_count(ei, 0.0, rho, l, w * (1.0 + 1e-7)),
                Some(n + 1)
            );
            let lo = beam_clamped_char(ei, 0.0, rho, l, w * (1.0 - 1e-7)).unwrap();
            let hi = beam_clamped_char(ei, 0.0, rho, l, w * (1.0 + 1e-7)).unwrap();
            assert!(lo * hi < 0.0, "{n}: {lo} {hi}");
        }
        // string limit: J0 = floor(k L / pi) away from k L = m pi, with k
        // L up to 1e3 and k_e L up to ~1e7 (no overflow)
        let (t, rho, l) = (50.0, 0.01, 0.4);
        let c = (t / rho).sqrt();
        for m in [0usize, 1, 2, 7, 30, 300] {
            let w = (m as f64 + 0.5) * std::f64::consts::PI * c / l;
            assert_eq!(beam_clamped_count(1e-9, t, rho, l, w), Some(m));
            assert!(beam_clamped_char(1e-9, t, rho, l, w).unwrap().is_finite());
            // just above the string's m pi the stiffened mode is not yet reached
            if m > 0 {
                let w = m as f64 * std::f64::consts::PI * c / l * (1.0 + 1e-9);
                assert_eq!(beam_clamped_count(1e-9, t, rho, l, w), Some(m - 1));
            }
        }
        assert_eq!(beam_clamped_count(1.0, -1.0, 1.0, 1.0, 10.0), None);
        assert_eq!(beam_clamped_count(1.0, 1.0, 1.0, 1.0, 0.0), Some(0));
    }

    #[test]
    fn rod_counts() {
        assert_eq!(
            rod_clamped_count(1.0, 1.0, 1.0, std::f64::consts::PI * 2.5),
            2
        );
        assert_eq!(rod_clamped_count(1.0, 1.0, 1.0, 0.0), 0);
    }
}
