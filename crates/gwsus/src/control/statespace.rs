//! Single-input single-output state space `dx/dt = A x + B u`,
//! `y = C x + D u`.

use super::linalg::Matrix;
use super::zpk::{pair_roots, Zpk};
use super::{ControlError, C64};

/// A SISO state-space system.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    /// State matrix, n x n.
    pub a: Matrix,
    /// Input vector, length n.
    pub b: Vec<f64>,
    /// Output vector, length n.
    pub c: Vec<f64>,
    /// Feedthrough.
    pub d: f64,
}

/// One section of a cascade realisation: 1 or 2 poles and at most as many
/// zeros, with a gain.
struct Section {
    a: Matrix,
    b: Vec<f64>,
    c: Vec<f64>,
    d: f64,
}

/// Real polynomial coefficients, highest power first, of `g * prod(s - z)`
/// for at most two roots forming a real polynomial.
fn small_poly(zeros: &[C64], g: f64) -> Vec<f64> {
    match zeros.len() {
        0 => vec![g],
        1 => vec![g, -g * zeros[0].re],
        2 => {
            let (z1, z2) = (zeros[0], zeros[1]);
            vec![g, -g * (z1 + z2).re, g * (z1 * z2).re]
        }
        _ => unreachable!("sections have at most two zeros"),
    }
}

impl Section {
    /// Realise `g * prod(s - z) / prod(s - p)` for 1 or 2 poles.
    fn new(poles: &[C64], zeros: &[C64], g: f64) -> Section {
        let num = small_poly(zeros, g);
        match poles.len() {
            1 => {
                let p = poles[0].re;
                // N = d (s - p) + r
                let (d, r) = if num.len() == 2 {
                    (num[0], num[1] + num[0] * p)
                } else {
                    (0.0, num[0])
                };
                Section {
                    a: Matrix {
                        rows: 1,
                        cols: 1,
                        data: vec![p],
                    },
                    b: vec![1.0],
                    c: vec![r],
                    d,
                }
            }
            2 => {
                let (p1, p2) = (poles[0], poles[1]);
                // D = s^2 + d1 s + d0
                let d1 = -(p1 + p2).re;
                let d0 = (p1 * p2).re;
                let mut n = [0.0; 3];
                let off = 3 - num.len();
                n[off..].copy_from_slice(&num);
                let d = n[0];
                let r1 = n[1] - d * d1;
                let r0 = n[2] - d * d0;
                if p1.im.abs() > 0.0 {
                    // Modal block [[sigma, omega], [-omega, sigma]], B = [0, 1]:
                    // C (sI - A)^-1 B = (c1 omega + c2 (s - sigma)) / D.
                    let (sigma, omega) = (p1.re, p1.im.abs());
                    Section {
                        a: Matrix {
                            rows: 2,
                            cols: 2,
                            data: vec![sigma, omega, -omega, sigma],
                        },
                        b: vec![0.0, 1.0],
                        c: vec![(r0 + r1 * sigma) / omega, r1],
                        d,
                    }
                } else {
                    // Two real poles in cascade: x1' = p1 x1 + u, x2' = x1 + p2 x2;
                    // C (sI - A)^-1 B = c1/(s - p1) + c2/D.
                    let (a1, a2) = (p1.re, p2.re);
                    Section {
                        a: Matrix {
                            rows: 2,
                            cols: 2,
                            data: vec![a1, 0.0, 1.0, a2],
                        },
                        b: vec![1.0, 0.0],
                        c: vec![r1, r0 + r1 * a2],
                        d,
                    }
                }
            }
            _ => unreachable!("sections have one or two poles"),
        }
    }
}

impl StateSpace {
    /// A static gain (no states).
    pub fn gain(k: f64) -> Self {
        StateSpace {
            a: Matrix::zeros(0, 0),
            b: vec![],
            c: vec![],
            d: k,
        }
    }

    /// Number of states.
    pub fn order(&self) -> usize {
        self.b.len()
    }

    /// A real realisation of a proper [`Zpk`] as a cascade of first- and
    /// second-order sections (complex pole pairs in modal form, which is
    /// well conditioned at any frequency scale). Each section is normalised
    /// to unit gain at the magnitude of its poles and the leading gain is
    /// spread evenly over the sections, so no internal signal is scaled by
    /// the 1e12-sized gains of thesis eq. 5.6.
    pub fn from_zpk(z: &Zpk) -> Result<Self, ControlError> {
        if z.zeros.len() > z.poles.len() {
            return Err(ControlError::Improper {
                what: "state-space realisation".into(),
                zeros: z.zeros.len(),
                poles: z.poles.len(),
            });
        }
        let (pr, pu) = pair_roots(&z.poles, "pole")?;
        let (zr, zu) = pair_roots(&z.zeros, "zero")?;
        // Pole groups: complex pairs, then real poles two at a time when a
        // complex zero pair needs a second-order section, else singly.
        let mut groups: Vec<Vec<C64>> = pu.iter().map(|p| vec![*p, p.conj()]).collect();
        let mut reals: Vec<f64> = pr.clone();
        reals.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
        let spare_pairs = zu.len().saturating_sub(groups.len());
        for _ in 0..spare_pairs {
            let p1 = reals.remove(0);
            let p2 = reals.remove(0);
            groups.push(vec![C64::new(p1, 0.0), C64::new(p2, 0.0)]);
        }
        for r in reals {
            groups.push(vec![C64::new(r, 0.0)]);
        }
        // Assign zero pairs to second-order groups nearest in magnitude.
        let mut zeros_of: Vec<Vec<C64>> = vec![vec![]; groups.len()];
        let mut zu_sorted = zu.clone();
        zu_sorted.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        for zp in zu_sorted {
            let best = (0..groups.len())
                .filter(|&i| groups[i].len() == 2 && zeros_of[i].is_empty())
                .min_by(|&i, &j| {
                    let di = (groups[i][0].norm().ln() - zp.norm().ln()).abs();
                    let dj = (groups[j][0].norm().ln() - zp.norm().ln()).abs();
                    di.total_cmp(&dj)
                })
                .expect("enough second-order sections by construction");
            zeros_of[best] = vec![zp, zp.conj()];
        }
        let mut zr_sorted = zr.clone();
        zr_sorted.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
        for zr1 in zr_sorted {
            let best = (0..groups.len())
                .filter(|&i| zeros_of[i].len() < groups[i].len())
                .min_by(|&i, &j| {
                    let m = |k: usize| {
                        (groups[k][0].norm().max(1e-300).ln() - zr1.abs().max(1e-300).ln()).abs()
                    };
                    m(i).total_cmp(&m(j))
                })
                .expect("proper system has room for every zero");
            zeros_of[best].push(C64::new(zr1, 0.0));
        }
        if groups.is_empty() {
            return Ok(StateSpace::gain(z.gain));
        }
        // Normalise each section at its own pole magnitude.
        let mut norms = Vec::with_capacity(groups.len());
        for (g, zs) in groups.iter().zip(&zeros_of) {
            let w = g.iter().map(|p| p.norm()).fold(0.0, f64::max).max(1e-3);
            let probe = Zpk {
                zeros: zs.clone(),
                poles: g.clone(),
                gain: 1.0,
            };
            let m = probe.eval(C64::new(0.0, w)).norm();
            norms.push(if m > 0.0 && m.is_finite() { m } else { 1.0 });
        }
        let total: f64 = norms.iter().map(|m| m.ln()).sum();
        let nsec = groups.len() as f64;
        let kabs = z.gain.abs();
        let per = if kabs > 0.0 {
            ((kabs.ln() + total) / nsec).exp()
        } else {
            0.0
        };
        let mut ss: Option<StateSpace> = None;
        for (i, (g, zs)) in groups.iter().zip(&zeros_of).enumerate() {
            let mut gi = per / norms[i];
            if i == 0 && z.gain < 0.0 {
                gi = -gi;
            }
            let s = Section::new(g, zs, gi);
            let sec = StateSpace {
                a: s.a,
                b: s.b,
                c: s.c,
                d: s.d,
            };
            ss = Some(match ss {
                None => sec,
                Some(prev) => prev.series(&sec),
            });
        }
        Ok(ss.expect("at least one section"))
    }

    /// Series connection: `other` after `self` (transfer function
    /// `other * self`).
    pub fn series(&self, other: &StateSpace) -> StateSpace {
        let (n1, n2) = (self.order(), other.order());
        let n = n1 + n2;
        let mut a = Matrix::zeros(n, n);
        for i in 0..n1 {
            for j in 0..n1 {
                a[(i, j)] = self.a[(i, j)];
            }
        }
        for i in 0..n2 {
            for j in 0..n2 {
                a[(n1 + i, n1 + j)] = other.a[(i, j)];
            }
            for j in 0..n1 {
                a[(n1 + i, j)] = other.b[i] * self.c[j];
            }
        }
        let mut b = self.b.clone();
        b.extend(other.b.iter().map(|x| x * self.d));
        let mut c: Vec<f64> = self.c.iter().map(|x| x * other.d).collect();
        c.extend_from_slice(&other.c);
        StateSpace {
            a,
            b,
            c,
            d: self.d * other.d,
        }
    }

    /// Parallel connection `self + other`.
    pub fn parallel(&self, other: &StateSpace) -> StateSpace {
        let (n1, n2) = (self.order(), other.order());
        let n = n1 + n2;
        let mut a = Matrix::zeros(n, n);
        for i in 0..n1 {
            for j in 0..n1 {
                a[(i, j)] = self.a[(i, j)];
            }
        }
        for i in 0..n2 {
            for j in 0..n2 {
                a[(n1 + i, n1 + j)] = other.a[(i, j)];
            }
        }
        let mut b = self.b.clone();
        b.extend_from_slice(&other.b);
        let mut c = self.c.clone();
        c.extend_from_slice(&other.c);
        StateSpace {
            a,
            b,
            c,
            d: self.d + other.d,
        }
    }

    /// Negative feedback: `self / (1 + self * h)` with `h` in the feedback
    /// path.
    #[allow(clippy::needless_range_loop)] // block-matrix index arithmetic
    pub fn feedback(&self, h: &StateSpace) -> Result<StateSpace, ControlError> {
        let e = 1.0 + self.d * h.d;
        if e.abs() < 1e-14 {
            return Err(ControlError::Parameter {
                name: "1 + D_g D_h".into(),
                value: e,
                expected: "nonzero: the loop is algebraically singular".into(),
            });
        }
        let (n1, n2) = (self.order(), h.order());
        let n = n1 + n2;
        // y = (C1 x1 - D1 C2 x2 + D1 u) / e ; u_g = u - C2 x2 - D2 y
        let mut cy = vec![0.0; n];
        for j in 0..n1 {
            cy[j] = self.c[j] / e;
        }
        for j in 0..n2 {
            cy[n1 + j] = -self.d * h.c[j] / e;
        }
        let dy = self.d / e;
        let mut cu = vec![0.0; n];
        for j in 0..n {
            cu[j] = -h.d * cy[j];
        }
        for j in 0..n2 {
            cu[n1 + j] -= h.c[j];
        }
        let du = 1.0 - h.d * dy;
        let mut a = Matrix::zeros(n, n);
        let mut b = vec![0.0; n];
        for i in 0..n1 {
            for j in 0..n1 {
                a[(i, j)] = self.a[(i, j)];
            }
            for j in 0..n {
                a[(i, j)] += self.b[i] * cu[j];
            }
            b[i] = self.b[i] * du;
        }
        for i in 0..n2 {
            for j in 0..n2 {
                a[(n1 + i, n1 + j)] = h.a[(i, j)];
            }
            for j in 0..n {
                a[(n1 + i, j)] += h.b[i] * cy[j];
            }
            b[n1 + i] = h.b[i] * dy;
        }
        Ok(StateSpace { a, b, c: cy, d: dy })
    }

    /// Poles: eigenvalues of the balanced state matrix. An eigenvalue is
    /// accurate to about eps times the largest, so poles more than 1e6
    /// below the largest are taken from the eigenvalues of A^-1 (where
    /// they are the largest, 1/lambda): a stiff system (a loop gain of
    /// 1e30 N/m puts one closed-loop pole at -1e30 and one near the
    /// controller's zero) keeps its slow poles to relative accuracy.
    pub fn poles(&self) -> Result<Vec<C64>, ControlError> {
        let ev = self.a.eigenvalues()?;
        let scale = ev.iter().map(|p| p.norm()).fold(0.0, f64::max);
        let t = 1e-6 * scale;
        if !ev.iter().any(|p| p.norm() < t) {
            return Ok(ev);
        }
        let n = self.order();
        let Some(inv) = self.a.solve(&Matrix::identity(n)) else {
            return Ok(ev);
        };
        let Ok(mu) = inv.eigenvalues() else {
            return Ok(ev);
        };
        let slow: Vec<C64> = mu
            .iter()
            .filter(|m| m.norm() > 1.0 / t)
            .map(|m| 1.0 / m)
            .collect();
        let mut out: Vec<C64> = ev.iter().copied().filter(|p| p.norm() >= t).collect();
        if out.len() + slow.len() != n || !slow.iter().all(|p| p.re.is_finite() && p.im.is_finite())
        {
            return Ok(ev);
        }
        out.extend(slow);
        Ok(out)
    }

    /// Evaluate `C (sI - A)^-1 B + D` by a complex LU solve (O(n^3) per
    /// point: for checks and small systems; use [`Zpk`] for responses).
    pub fn eval(&self, s: C64) -> C64 {
        let n = self.order();
        if n == 0 {
            return C64::new(self.d, 0.0);
        }
        let mut m: Vec<C64> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                let v = C64::new(-self.a[(i, j)], 0.0);
                if i == j {
                    v + s
                } else {
                    v
                }
            })
            .collect();
        let mut x: Vec<C64> = self.b.iter().map(|&v| C64::new(v, 0.0)).collect();
        for k in 0..n {
            let p = (k..n)
                .max_by(|&i, &j| m[i * n + k].norm().total_cmp(&m[j * n + k].norm()))
                .unwrap();
            if p != k {
                for j in 0..n {
                    m.swap(k * n + j, p * n + j);
                }
                x.swap(k, p);
            }
            let piv = m[k * n + k];
            for i in k + 1..n {
                let f = m[i * n + k] / piv;
                for j in k..n {
                    let t = m[k * n + j];
                    m[i * n + j] -= f * t;
                }
                let t = x[k];
                x[i] -= f * t;
            }
        }
        for k in (0..n).rev() {
            let mut acc = x[k];
            for j in k + 1..n {
                acc -= m[k * n + j] * x[j];
            }
            x[k] = acc / m[k * n + k];
        }
        x.iter().zip(&self.c).map(|(xi, ci)| xi * *ci).sum::<C64>() + self.d
    }

    /// Invariant zeros: finite generalized eigenvalues of the Rosenbrock
    /// pencil `([A B; C D], [I 0; 0 0])`.
    pub fn zeros(&self) -> Result<Vec<C64>, ControlError> {
        let n = self.order();
        if n == 0 {
            return Ok(vec![]);
        }
        // Balance A first so the pencil is well scaled.
        let m = n + 1;
        let scale_a = self.a.norm1().max(1e-300);
        let bn = self
            .b
            .iter()
            .map(|v| v.abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        let cn = self
            .c
            .iter()
            .map(|v| v.abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        // Scale input and output so B and C are of the size of A.
        let sb = scale_a / bn;
        let sc = scale_a / cn;
        let p = faer::Mat::<f64>::from_fn(m, m, |i, j| match (i < n, j < n) {
            (true, true) => self.a[(i, j)],
            (true, false) => self.b[i] * sb,
            (false, true) => self.c[j] * sc,
            (false, false) => self.d * sb * sc,
        });
        let q = faer::Mat::<f64>::from_fn(m, m, |i, j| if i == j && i < n { 1.0 } else { 0.0 });
        let ge = p
            .generalized_eigen(&q)
            .map_err(|_| ControlError::Eigen { n: m })?;
        let (sa, sb_) = (ge.S_a(), ge.S_b());
        let mut out = Vec::new();
        let big = 1e8 * (1.0 + scale_a);
        for k in 0..m {
            let alpha = sa[k];
            let beta = sb_[k];
            let (alpha, beta) = (C64::new(alpha.re, alpha.im), C64::new(beta.re, beta.im));
            if beta.norm() > 1e-12 * alpha.norm() {
                let z = alpha / beta;
                if z.norm() < big {
                    out.push(z);
                }
            }
        }
        Ok(out)
    }

    /// Convert to [`Zpk`]: poles from the eigenvalues, zeros from the
    /// Rosenbrock pencil, gain matched at a point away from the roots.
    pub fn to_zpk(&self) -> Result<Zpk, ControlError> {
        let poles = self.poles()?;
        let zeros = self.zeros()?;
        let mut z = Zpk::new(zeros, poles, 1.0)?;
        z.refit_gain(|s| self.eval(s));
        Ok(z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> C64 {
        C64::new(re, im)
    }

    #[test]
    fn cascade_realisation_reproduces_response() {
        let z = Zpk::new(
            vec![
                c(-0.03, 0.6),
                c(-0.03, -0.6),
                c(-2.0, 0.0),
                c(-5.0, 5.0),
                c(-5.0, -5.0),
            ],
            vec![
                c(-0.0098, 0.1977),
                c(-0.0098, -0.1977),
                c(-1.0, 0.0),
                c(-3.0, 0.0),
                c(-0.1, 8.0),
                c(-0.1, -8.0),
                c(-100.0, 0.0),
            ],
            -7.0,
        )
        .unwrap();
        let ss = StateSpace::from_zpk(&z).unwrap();
        assert_eq!(ss.order(), 7);
        for &w in &[1e-3, 0.19, 0.6, 8.0, 1e3] {
            let s = c(0.0, w);
            let (a, b) = (z.eval(s), ss.eval(s));
            assert!((a - b).norm() < 1e-10 * a.norm(), "{w}: {a} vs {b}");
        }
        let mut zz = ss.zeros().unwrap();
        assert_eq!(zz.len(), 5);
        zz.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        assert!((zz[0].re + 0.03).abs() < 1e-8 && (zz[0].im.abs() - 0.6).abs() < 1e-8);
    }

    #[test]
    fn improper_is_an_error() {
        let z = Zpk::new(vec![c(-1.0, 0.0)], vec![], 1.0).unwrap();
        assert!(matches!(
            StateSpace::from_zpk(&z),
            Err(ControlError::Improper { .. })
        ));
    }
}
