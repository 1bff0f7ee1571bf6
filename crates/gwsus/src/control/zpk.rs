//! Zeros, poles and gain: `H(s) = gain * prod(s - z_i) / prod(s - p_j)`,
//! roots in rad/s, evaluated in factored form.

use super::statespace::StateSpace;
use super::{ControlError, C64, TWO_PI};

/// A rational transfer function in factored form,
/// `H(s) = gain * prod_i (s - zeros[i]) / prod_j (s - poles[j])`.
///
/// Roots are in rad/s in the s-plane (stable poles have negative real
/// parts). Complex roots of a real system come in conjugate pairs; the
/// constructor [`Zpk::new`] checks and snaps them so the response is
/// exactly conjugate-symmetric.
#[derive(Clone, Debug, PartialEq)]
pub struct Zpk {
    /// Zeros in rad/s.
    pub zeros: Vec<C64>,
    /// Poles in rad/s.
    pub poles: Vec<C64>,
    /// The leading gain `gain` (not the DC gain).
    pub gain: f64,
}

/// Relative tolerance for deciding that a root is real, or that two roots
/// are a conjugate pair.
pub const PAIR_TOL: f64 = 1e-9;

/// Split roots into real roots and complex roots with positive imaginary
/// part (one per conjugate pair); errors if a complex root has no partner.
pub fn pair_roots(
    roots: &[C64],
    which: &'static str,
) -> Result<(Vec<f64>, Vec<C64>), ControlError> {
    let mut reals = Vec::new();
    let mut upper = Vec::new();
    let mut lower: Vec<C64> = Vec::new();
    for &r in roots {
        if !(r.re.is_finite() && r.im.is_finite()) {
            return Err(ControlError::Parameter {
                name: which.into(),
                value: f64::NAN,
                expected: "finite roots".into(),
            });
        }
        if r.im.abs() <= PAIR_TOL * r.norm().max(f64::MIN_POSITIVE) {
            reals.push(r.re);
        } else if r.im > 0.0 {
            upper.push(r);
        } else {
            lower.push(r);
        }
    }
    let mut used = vec![false; lower.len()];
    for u in &upper {
        let tol = 1e-6 * u.norm();
        let best = lower
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .map(|(i, l)| (i, (l.conj() - u).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match best {
            Some((i, d)) if d <= tol => used[i] = true,
            _ => {
                return Err(ControlError::Unpaired {
                    which,
                    root: format!("{u}"),
                })
            }
        }
    }
    if let Some(i) = used.iter().position(|u| !u) {
        return Err(ControlError::Unpaired {
            which,
            root: format!("{}", lower[i]),
        });
    }
    Ok((reals, upper))
}

fn rebuild(reals: &[f64], upper: &[C64]) -> Vec<C64> {
    let mut out: Vec<C64> = reals.iter().map(|&r| C64::new(r, 0.0)).collect();
    for u in upper {
        out.push(*u);
        out.push(u.conj());
    }
    out
}

/// Product of ratios `prod (s - z_i) / (s - p_i)` in chunks, each chunk
/// formed as a ratio of two short products so neither can overflow, and one
/// complex division per chunk (thesis filters reach 40+ roots).
#[inline]
fn factored(s: C64, zeros: &[C64], poles: &[C64]) -> C64 {
    const CHUNK: usize = 8;
    let mut r = C64::new(1.0, 0.0);
    let nz = zeros.len();
    let np = poles.len();
    let common = nz.min(np);
    let mut k = 0;
    while k < common {
        let end = (k + CHUNK).min(common);
        let mut num = C64::new(1.0, 0.0);
        let mut den = C64::new(1.0, 0.0);
        for i in k..end {
            num *= s - zeros[i];
            den *= s - poles[i];
        }
        r *= num / den;
        k = end;
    }
    let mut i = common;
    while i < nz {
        let end = (i + CHUNK).min(nz);
        let mut num = C64::new(1.0, 0.0);
        for z in &zeros[i..end] {
            num *= s - z;
        }
        r *= num;
        i = end;
    }
    let mut j = common;
    while j < np {
        let end = (j + CHUNK).min(np);
        let mut den = C64::new(1.0, 0.0);
        for p in &poles[j..end] {
            den *= s - p;
        }
        r /= den;
        j = end;
    }
    r
}

/// Real factors of a root list, grouped into chunks for [`Zpk::response_omega`].
///
/// Conjugate pairs `z, conj(z)` become quadratics `s^2 + c1 s + c0`
/// (`c0 = |z|^2`, `c1 = -2 Re z`); at `s = i w` a quadratic is
/// `(c0 - w^2) + i c1 w`. Two quadratics whose `c0` differ by at least
/// [`QUARTIC_MIN_RATIO`] are merged into one real quartic
/// `(s^2 + c1 s + c0)(s^2 + d1 s + d0)`, evaluated at `s = i w` as
/// `(w^2 (w^2 - A) + B) + i w (C - D w^2)` with `A = c0 + d0 + c1 d1`,
/// `B = c0 d0`, `C = c1 d0 + d1 c0`, `D = c1 + d1`: three multiplies
/// instead of a complex product. The rounding error of the quartic near the
/// resonance of either factor is at most `2 (c0 + d0)/|c0 - d0|` (5/3 x 2
/// for the minimum ratio 4) times that of the lone quadratic, because the
/// partner is far from its own resonance there. Real roots r become
/// `-r + i w`.
struct Factors {
    /// Chunks, each a product of degree <= [`MAX_CHUNK_DEGREE`], so no
    /// partial product overflows below |s| ~ 1e17 rad/s.
    chunks: Vec<Chunk>,
}

#[derive(Default)]
struct Chunk {
    /// `(A, B, C, D)` of merged quartics.
    quarts: Vec<[f64; 4]>,
    /// `(c0, c1)` of quadratics.
    quads: Vec<(f64, f64)>,
    /// `-r` of real roots.
    lins: Vec<f64>,
}

/// Two quadratic factors are merged into a quartic only if their `c0`
/// (squared natural frequencies) differ by this factor (a factor 2 in
/// frequency), which bounds the extra rounding error (see [`Factors`]).
const QUARTIC_MIN_RATIO: f64 = 4.0;
/// Highest degree of one chunk's product.
const MAX_CHUNK_DEGREE: usize = 18;

fn factors(roots: &[C64]) -> Option<Factors> {
    let (reals, upper) = pair_roots(roots, "root").ok()?;
    let mut quads: Vec<(f64, f64)> = upper.iter().map(|u| (u.norm_sqr(), -2.0 * u.re)).collect();
    quads.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Pair the i-th lowest with the (i + n/2)-th: the widest uniform spread.
    let n = quads.len();
    let half = n.div_ceil(2);
    let mut quarts = Vec::new();
    let mut lone = Vec::new();
    for i in 0..half {
        let lo = quads[i];
        match quads.get(i + half) {
            Some(&hi) if hi.0 >= QUARTIC_MIN_RATIO * lo.0 => {
                let ((c0, c1), (d0, d1)) = (lo, hi);
                quarts.push([c0 + d0 + c1 * d1, c0 * d0, c1 * d0 + d1 * c0, c1 + d1]);
            }
            Some(&hi) => {
                lone.push(lo);
                lone.push(hi);
            }
            None => lone.push(lo),
        }
    }
    let mut chunks = Vec::new();
    let mut cur = Chunk::default();
    let mut deg = 0;
    let push = |cur: &mut Chunk, deg: &mut usize, d: usize, chunks: &mut Vec<Chunk>| {
        if *deg + d > MAX_CHUNK_DEGREE {
            chunks.push(std::mem::take(cur));
            *deg = 0;
        }
        *deg += d;
    };
    for q in quarts {
        push(&mut cur, &mut deg, 4, &mut chunks);
        cur.quarts.push(q);
    }
    for q in lone {
        push(&mut cur, &mut deg, 2, &mut chunks);
        cur.quads.push(q);
    }
    for r in reals {
        push(&mut cur, &mut deg, 1, &mut chunks);
        cur.lins.push(-r);
    }
    if deg > 0 {
        chunks.push(cur);
    }
    Some(Factors { chunks })
}

#[inline(always)]
fn chunk_product<const B: usize>(
    f: Option<&Chunk>,
    w: &[f64; B],
    w2: &[f64; B],
) -> ([f64; B], [f64; B]) {
    let mut xr = [1.0; B];
    let mut xi = [0.0; B];
    let Some(f) = f else {
        return (xr, xi);
    };
    for &[qa, qb, qc, qd] in &f.quarts {
        for j in 0..B {
            let (a, b) = (w2[j] * (w2[j] - qa) + qb, w[j] * (qc - qd * w2[j]));
            let (x, y) = (xr[j], xi[j]);
            xr[j] = x * a - y * b;
            xi[j] = x * b + y * a;
        }
    }
    for &(c0, c1) in &f.quads {
        for j in 0..B {
            // (i w)^2 + c1 (i w) + c0 = (c0 - w^2) + i c1 w
            let (a, b) = (c0 - w2[j], c1 * w[j]);
            let (x, y) = (xr[j], xi[j]);
            xr[j] = x * a - y * b;
            xi[j] = x * b + y * a;
        }
    }
    for &a in &f.lins {
        for j in 0..B {
            let b = w[j];
            let (x, y) = (xr[j], xi[j]);
            xr[j] = x * a - y * b;
            xi[j] = x * b + y * a;
        }
    }
    (xr, xi)
}

impl Zpk {
    /// A transfer function from zeros and poles (rad/s) and leading gain.
    /// Complex roots must come in conjugate pairs (within a relative 1e-6);
    /// pairs are snapped to exact conjugates.
    pub fn new(zeros: Vec<C64>, poles: Vec<C64>, gain: f64) -> Result<Self, ControlError> {
        if !gain.is_finite() {
            return Err(ControlError::Parameter {
                name: "gain".into(),
                value: gain,
                expected: "a finite gain".into(),
            });
        }
        let (zr, zu) = pair_roots(&zeros, "zero")?;
        let (pr, pu) = pair_roots(&poles, "pole")?;
        Ok(Zpk {
            zeros: rebuild(&zr, &zu),
            poles: rebuild(&pr, &pu),
            gain,
        })
    }

    /// A constant gain.
    pub fn gain(k: f64) -> Self {
        Zpk {
            zeros: vec![],
            poles: vec![],
            gain: k,
        }
    }

    /// Evaluate at a complex point `s` (rad/s).
    pub fn eval(&self, s: C64) -> C64 {
        factored(s, &self.zeros, &self.poles) * self.gain
    }

    /// Frequency response at angular frequencies `omega` (rad/s).
    ///
    /// Same factored evaluation as [`Zpk::eval`], organised for speed:
    /// conjugate pairs are evaluated as their real quadratic
    /// `(|z|^2 - w^2) + i (-2 Re z) w` at `s = i w`, and pairs a factor 2
    /// or more apart in frequency as one real quartic (see `Factors`:
    /// three multiplies per pair of pairs instead of a complex product),
    /// real roots as `-r + i w`; the coefficients are precomputed once,
    /// eight frequencies are processed together (independent product chains
    /// the CPU can pipeline and vectorise), and each chunk of degree <= 18
    /// of numerator and denominator is folded in as
    /// `num conj(den) / |den|^2`, so no partial product can overflow below
    /// |s| ~ 1e17 rad/s.
    pub fn response_omega(&self, omega: &[f64]) -> Vec<C64> {
        const B: usize = 8;
        let (zf, pf) = match (factors(&self.zeros), factors(&self.poles)) {
            (Some(z), Some(p)) => (z, p),
            // Unpaired complex roots (built without `Zpk::new`): plain path.
            _ => return omega.iter().map(|&w| self.eval(C64::new(0.0, w))).collect(),
        };
        let nchunks = zf.chunks.len().max(pf.chunks.len());
        let mut out = Vec::with_capacity(omega.len());
        for blk in omega.chunks(B) {
            let mut w = [blk[0]; B];
            w[..blk.len()].copy_from_slice(blk);
            let mut w2 = [0.0; B];
            for j in 0..B {
                w2[j] = w[j] * w[j];
            }
            let mut rr = [self.gain; B];
            let mut ri = [0.0; B];
            for c in 0..nchunks {
                let (nr, ni) = chunk_product(zf.chunks.get(c), &w, &w2);
                let (dr, di) = chunk_product(pf.chunks.get(c), &w, &w2);
                for j in 0..B {
                    let inv = 1.0 / (dr[j] * dr[j] + di[j] * di[j]);
                    let qr = (nr[j] * dr[j] + ni[j] * di[j]) * inv;
                    let qi = (ni[j] * dr[j] - nr[j] * di[j]) * inv;
                    let (a, b) = (rr[j], ri[j]);
                    rr[j] = a * qr - b * qi;
                    ri[j] = a * qi + b * qr;
                }
            }
            for j in 0..blk.len() {
                out.push(C64::new(rr[j], ri[j]));
            }
        }
        out
    }

    /// Frequency response at frequencies in Hz.
    pub fn response_hz(&self, freq_hz: &[f64]) -> Vec<C64> {
        let omega: Vec<f64> = freq_hz.iter().map(|f| TWO_PI * f).collect();
        self.response_omega(&omega)
    }

    /// The gain at s = 0: infinite (`f64::INFINITY` with the sign of the
    /// limit s -> 0+ along the real axis) with more poles than zeros at the
    /// origin, zero with more zeros there; roots at the origin common to
    /// numerator and denominator cancel (s^k / s^k = 1). A gain of zero is
    /// zero even with a pole at the origin.
    pub fn dc_gain(&self) -> f64 {
        let at_origin = |r: &&C64| r.re == 0.0 && r.im == 0.0;
        let nz = self.zeros.iter().filter(at_origin).count();
        let np = self.poles.iter().filter(at_origin).count();
        let rest = Zpk {
            zeros: self
                .zeros
                .iter()
                .filter(|r| !at_origin(r))
                .copied()
                .collect(),
            poles: self
                .poles
                .iter()
                .filter(|r| !at_origin(r))
                .copied()
                .collect(),
            gain: self.gain,
        };
        let finite = rest.eval(C64::new(0.0, 0.0)).re;
        match nz.cmp(&np) {
            std::cmp::Ordering::Equal => finite,
            std::cmp::Ordering::Greater => 0.0,
            std::cmp::Ordering::Less if finite == 0.0 => 0.0,
            std::cmp::Ordering::Less => f64::INFINITY.copysign(finite),
        }
    }

    /// Series connection `self * other`.
    pub fn series(&self, other: &Zpk) -> Zpk {
        let mut zeros = self.zeros.clone();
        zeros.extend_from_slice(&other.zeros);
        let mut poles = self.poles.clone();
        poles.extend_from_slice(&other.poles);
        Zpk {
            zeros,
            poles,
            gain: self.gain * other.gain,
        }
    }

    /// `self` multiplied by a constant.
    pub fn scaled(&self, k: f64) -> Zpk {
        Zpk {
            gain: self.gain * k,
            ..self.clone()
        }
    }

    /// The inverse `1 / self` (zeros and poles swapped), for
    /// pre-/de-emphasis pairs (thesis eq. 5.7).
    pub fn inverse(&self) -> Result<Zpk, ControlError> {
        if self.gain == 0.0 {
            return Err(ControlError::Parameter {
                name: "gain".into(),
                value: 0.0,
                expected: "a nonzero gain to invert".into(),
            });
        }
        Ok(Zpk {
            zeros: self.poles.clone(),
            poles: self.zeros.clone(),
            gain: 1.0 / self.gain,
        })
    }

    /// Parallel connection `self + other`. The zeros of the sum are
    /// computed as the invariant zeros of a state-space realisation (a
    /// generalized eigenvalue problem), not by expanding polynomials.
    pub fn parallel(&self, other: &Zpk) -> Result<Zpk, ControlError> {
        let a = StateSpace::from_zpk(self)?;
        let b = StateSpace::from_zpk(other)?;
        let mut z = a.parallel(&b).to_zpk()?;
        // The poles are known exactly: use them rather than eigenvalues.
        let mut poles = self.poles.clone();
        poles.extend_from_slice(&other.poles);
        z.poles = poles;
        z.refit_gain(|s| self.eval(s) + other.eval(s));
        Ok(z)
    }

    /// Negative-feedback closed loop `self / (1 + self * h)`. Closed-loop
    /// poles come from the eigenvalues of the balanced state-space
    /// realisation of the loop; zeros are the zeros of `self` and the poles
    /// of `h`.
    pub fn feedback(&self, h: &Zpk) -> Result<Zpk, ControlError> {
        let g = StateSpace::from_zpk(self)?;
        let hs = StateSpace::from_zpk(h)?;
        let cl = g.feedback(&hs)?;
        let poles = cl.poles()?;
        let mut zeros = self.zeros.clone();
        zeros.extend_from_slice(&h.poles);
        let mut z = Zpk {
            zeros,
            poles,
            gain: 1.0,
        };
        z.refit_gain(|s| {
            let gs = self.eval(s);
            gs / (1.0 + gs * h.eval(s))
        });
        Ok(z)
    }

    /// Closed-loop poles of the negative-feedback loop with open-loop gain
    /// `self`: the roots of `1 + L(s)`, as eigenvalues of the balanced
    /// state-space realisation of the closed loop (no polynomial is formed).
    pub fn closed_loop_poles(&self) -> Result<Vec<C64>, ControlError> {
        let l = StateSpace::from_zpk(self)?;
        l.feedback(&StateSpace::gain(1.0))?.poles()
    }

    /// Set `gain` so that the response matches `f` at a point away from all
    /// roots.
    pub(crate) fn refit_gain(&mut self, f: impl Fn(C64) -> C64) {
        let scale = self
            .zeros
            .iter()
            .chain(&self.poles)
            .map(|r| r.norm())
            .filter(|m| *m > 0.0)
            .fold(0.0, f64::max)
            .max(1.0);
        // Try a few points; use the one with the largest distance to roots.
        let candidates = [0.37, 1.73, 0.081, 5.3].map(|c| C64::new(0.0, c * scale));
        let s = candidates
            .iter()
            .copied()
            .max_by(|a, b| {
                let da = self.min_root_distance(*a);
                let db = self.min_root_distance(*b);
                da.total_cmp(&db)
            })
            .expect("non-empty");
        let unit = factored(s, &self.zeros, &self.poles);
        self.gain = (f(s) / unit).re;
    }

    fn min_root_distance(&self, s: C64) -> f64 {
        self.zeros
            .iter()
            .chain(&self.poles)
            .map(|r| (s - r).norm())
            .fold(f64::INFINITY, f64::min)
    }

    /// Number of poles with positive real part (open-loop unstable poles).
    pub fn unstable_pole_count(&self) -> usize {
        self.poles.iter().filter(|p| p.re > 0.0).count()
    }

    /// Number of poles exactly at the origin (integrators).
    pub fn origin_pole_count(&self) -> usize {
        self.poles.iter().filter(|p| p.norm() == 0.0).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> C64 {
        C64::new(re, im)
    }

    #[test]
    fn unpaired_root_is_an_error() {
        let e = Zpk::new(vec![c(-1.0, 2.0)], vec![], 1.0).unwrap_err();
        assert!(matches!(e, ControlError::Unpaired { .. }), "{e}");
    }

    #[test]
    fn dc_gain_with_roots_at_the_origin() {
        // Closed forms: 2/s -> +inf; -2/s -> -inf (s -> 0+); 3 s/(s + 1)
        // -> 0; 4 s/(s (s + 2)) = 4/(s + 2) -> 2 (exact: one division);
        // 0/s -> 0.
        let z = |zs: Vec<C64>, ps: Vec<C64>, k: f64| Zpk::new(zs, ps, k).unwrap();
        assert_eq!(z(vec![], vec![c(0.0, 0.0)], 2.0).dc_gain(), f64::INFINITY);
        assert_eq!(
            z(vec![], vec![c(0.0, 0.0)], -2.0).dc_gain(),
            f64::NEG_INFINITY
        );
        assert_eq!(z(vec![c(0.0, 0.0)], vec![c(-1.0, 0.0)], 3.0).dc_gain(), 0.0);
        assert_eq!(
            z(vec![c(0.0, 0.0)], vec![c(0.0, 0.0), c(-2.0, 0.0)], 4.0).dc_gain(),
            2.0
        );
        assert_eq!(z(vec![], vec![c(0.0, 0.0)], 0.0).dc_gain(), 0.0);
    }

    #[test]
    fn single_pole_closed_form() {
        // H = 1/(s + a): |H(i w)| = 1/sqrt(w^2 + a^2), phase -atan(w/a).
        let a = 3.0;
        let h = Zpk::new(vec![], vec![c(-a, 0.0)], 1.0).unwrap();
        for &w in &[0.1, 3.0, 100.0] {
            let v = h.eval(c(0.0, w));
            assert!((v.norm() - 1.0 / (w * w + a * a).sqrt()).abs() < 1e-15);
            assert!((v.arg() + (w / a).atan()).abs() < 1e-14);
        }
    }

    #[test]
    fn high_order_factored_matches_pairwise_product() {
        // 60 roots: compare the chunked evaluation against a naive
        // one-factor-at-a-time ratio product (independent code path).
        let mut zeros = vec![];
        let mut poles = vec![];
        for k in 0..15 {
            let w = 10.0 * 1.4f64.powi(k);
            zeros.push(c(-0.01 * w, w * 1.01));
            zeros.push(c(-0.01 * w, -w * 1.01));
            poles.push(c(-0.1 * w, w));
            poles.push(c(-0.1 * w, -w));
        }
        let h = Zpk::new(zeros.clone(), poles.clone(), 2.5).unwrap();
        for &w in &[1.0, 37.0, 1000.0, 1e5] {
            let s = c(0.0, w);
            let mut naive = c(2.5, 0.0);
            for (z, p) in h.zeros.iter().zip(&h.poles) {
                naive *= (s - z) / (s - p);
            }
            let got = h.eval(s);
            assert!(
                (got - naive).norm() <= 1e-12 * naive.norm(),
                "{w}: {got} {naive}"
            );
        }
    }

    #[test]
    fn feedback_of_integrator_is_first_order() {
        // G = k/s, H = 1: closed loop k/(s + k), pole at -k.
        let k = 4.0;
        let g = Zpk::new(vec![], vec![c(0.0, 0.0)], k).unwrap();
        let cl = g.feedback(&Zpk::gain(1.0)).unwrap();
        assert_eq!(cl.poles.len(), 1);
        assert!((cl.poles[0] - c(-k, 0.0)).norm() < 1e-12);
        assert!((cl.gain - k).abs() < 1e-12);
    }

    #[test]
    fn closed_loop_poles_of_double_integrator_with_lead() {
        // L = K (s + a) / s^2: 1 + L = 0 -> s^2 + K s + K a = 0.
        let (kk, a) = (3.0, 0.5);
        let l = Zpk::new(vec![c(-a, 0.0)], vec![c(0.0, 0.0), c(0.0, 0.0)], kk).unwrap();
        let mut p = l.closed_loop_poles().unwrap();
        p.sort_by(|x, y| x.im.total_cmp(&y.im));
        let disc = kk * kk - 4.0 * kk * a;
        let want: Vec<C64> = if disc >= 0.0 {
            vec![
                c((-kk - disc.sqrt()) / 2.0, 0.0),
                c((-kk + disc.sqrt()) / 2.0, 0.0),
            ]
        } else {
            vec![
                c(-kk / 2.0, -(-disc).sqrt() / 2.0),
                c(-kk / 2.0, (-disc).sqrt() / 2.0),
            ]
        };
        let mut w = want.clone();
        w.sort_by(|x, y| x.im.total_cmp(&y.im).then(x.re.total_cmp(&y.re)));
        p.sort_by(|x, y| x.im.total_cmp(&y.im).then(x.re.total_cmp(&y.re)));
        for (g, e) in p.iter().zip(&w) {
            assert!((g - e).norm() < 1e-10, "{g} vs {e}");
        }
    }

    #[test]
    fn parallel_sum_matches_pointwise_sum() {
        let a = Zpk::new(vec![], vec![c(-1.0, 0.0)], 1.0).unwrap();
        let b = Zpk::new(vec![c(-2.0, 0.0)], vec![c(-3.0, 4.0), c(-3.0, -4.0)], 5.0).unwrap();
        let p = a.parallel(&b).unwrap();
        // Sum = [(s^2+6s+25) + 5(s+2)(s+1)] / ... -> numerator 6 s^2 + 21 s + 35.
        let mut z = p.zeros.clone();
        z.sort_by(|x, y| x.im.total_cmp(&y.im));
        let disc: f64 = 21.0 * 21.0 - 4.0 * 6.0 * 35.0;
        let want = c(-21.0 / 12.0, (-disc).sqrt() / 12.0);
        assert!((z[1] - want).norm() < 1e-9, "{:?}", z);
        assert!((p.gain - 6.0).abs() < 1e-9);
        for &w in &[0.3, 2.0, 30.0] {
            let s = c(0.0, w);
            assert!((p.eval(s) - a.eval(s) - b.eval(s)).norm() < 1e-12);
        }
    }
}
