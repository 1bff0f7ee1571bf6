//! Small dense matrices of assemblies (complex dynamic stiffness, real
//! symmetric mass and stiffness).
//!
//! Assembly matrices have 6 x (number of bodies) rows: a few to a few tens.
//! For per-frequency solves (thousands of frequencies in a noise spectrum)
//! an allocation-light Gaussian elimination with partial pivoting is faster
//! than a general library call; symmetric eigenproblems go to faer.

#![allow(clippy::needless_range_loop)]

use faer::{Mat, Side};
use num_complex::Complex64;

/// A square complex matrix, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct CMat {
    /// dimension
    pub n: usize,
    /// entries, row-major
    pub a: Vec<Complex64>,
}

impl CMat {
    /// The n x n zero matrix.
    pub fn zeros(n: usize) -> Self {
        CMat {
            n,
            a: vec![Complex64::new(0.0, 0.0); n * n],
        }
    }
    /// Entry (i, j).
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> Complex64 {
        self.a[i * self.n + j]
    }
    /// Add `v` to entry (i, j).
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: Complex64) {
        self.a[i * self.n + j] += v;
    }
    /// The leading `m` x `m` block.
    pub fn leading(&self, m: usize) -> CMat {
        let mut out = CMat::zeros(m);
        for i in 0..m {
            out.a[i * m..(i + 1) * m].copy_from_slice(&self.a[i * self.n..i * self.n + m]);
        }
        out
    }
    /// The submatrix on rows and columns `idx`.
    pub fn select(&self, idx: &[usize]) -> CMat {
        let m = idx.len();
        let mut out = CMat::zeros(m);
        for (r, &i) in idx.iter().enumerate() {
            for (c, &j) in idx.iter().enumerate() {
                out.a[r * m + c] = self.a[i * self.n + j];
            }
        }
        out
    }
    /// Real part, row-major.
    pub fn re(&self) -> Vec<f64> {
        self.a.iter().map(|z| z.re).collect()
    }
    /// Quadratic form conj(u)^T Im(self) u (real for symmetric Im part).
    pub fn im_form(&self, u: &[Complex64]) -> f64 {
        let n = self.n;
        let zero = Complex64::new(0.0, 0.0);
        let mut s = 0.0;
        for i in 0..n {
            if u[i] == zero {
                continue;
            }
            let row = &self.a[i * n..(i + 1) * n];
            let mut acc = zero;
            for j in 0..n {
                if u[j] != zero {
                    acc += row[j].im * u[j];
                }
            }
            s += (u[i].conj() * acc).re;
        }
        s
    }
}

/// The matrix is singular (a zero pivot) at elimination step `step`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Singular {
    /// elimination step at which no usable pivot was found
    pub step: usize,
}

/// The pivot magnitude |re| + |im| (no hypot in the inner loop).
#[inline]
fn mag(z: Complex64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// The row (k..n) of the largest entry of column `k` of the row-major `a`
/// (rows `stride` apart); `Singular` if it is zero, not finite or below
/// 1e-300 of `scale`.
fn pivot(
    a: &[Complex64],
    n: usize,
    stride: usize,
    k: usize,
    scale: f64,
) -> Result<usize, Singular> {
    let mut p = k;
    let mut best = mag(a[k * stride + k]);
    for i in k + 1..n {
        let v = mag(a[i * stride + k]);
        if v > best {
            best = v;
            p = i;
        }
    }
    if best <= scale * 1e-300 || best == 0.0 || !best.is_finite() {
        return Err(Singular { step: k });
    }
    Ok(p)
}

/// LU factorisation with partial pivoting, in place.
#[derive(Clone, Debug)]
pub struct Lu {
    n: usize,
    lu: Vec<Complex64>,
    piv: Vec<usize>,
}

impl Lu {
    /// Factorise `m` (consumed).
    pub fn new(m: CMat) -> Result<Lu, Singular> {
        let n = m.n;
        let mut a = m.a;
        let mut piv = (0..n).collect::<Vec<_>>();
        let scale = a.iter().map(|z| mag(*z)).fold(0.0_f64, f64::max);
        for k in 0..n {
            let p = pivot(&a, n, n, k, scale)?;
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
                piv.swap(k, p);
            }
            let inv = Complex64::new(1.0, 0.0) / a[k * n + k];
            for i in k + 1..n {
                let f = a[i * n + k] * inv;
                a[i * n + k] = f;
                if f != Complex64::new(0.0, 0.0) {
                    for j in k + 1..n {
                        let akj = a[k * n + j];
                        a[i * n + j] -= f * akj;
                    }
                }
            }
        }
        Ok(Lu { n, lu: a, piv })
    }

    /// Solve A x = b.
    pub fn solve(&self, b: &[Complex64]) -> Vec<Complex64> {
        let n = self.n;
        let mut x: Vec<Complex64> = self.piv.iter().map(|&p| b[p]).collect();
        for i in 0..n {
            let mut s = x[i];
            for j in 0..i {
                s -= self.lu[i * n + j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for j in i + 1..n {
                s -= self.lu[i * n + j] * x[j];
            }
            x[i] = s / self.lu[i * n + i];
        }
        x
    }
}

impl Lu {
    /// Solve `A X = B` for the `m` columns of `b` (row-major n x m): the
    /// same arithmetic as [`Lu::solve`] on each column, in the same order
    /// (so the same rounding), with the columns advanced together so their
    /// chains of operations overlap.
    pub fn solve_many(&self, b: &[Complex64], m: usize) -> Vec<Complex64> {
        let n = self.n;
        let mut x = vec![Complex64::new(0.0, 0.0); n * m];
        for (i, &p) in self.piv.iter().enumerate() {
            x[i * m..(i + 1) * m].copy_from_slice(&b[p * m..(p + 1) * m]);
        }
        let mut s = vec![Complex64::new(0.0, 0.0); m];
        for i in 0..n {
            s.copy_from_slice(&x[i * m..(i + 1) * m]);
            for j in 0..i {
                let l = self.lu[i * n + j];
                for (sr, xr) in s.iter_mut().zip(&x[j * m..(j + 1) * m]) {
                    *sr -= l * xr;
                }
            }
            x[i * m..(i + 1) * m].copy_from_slice(&s);
        }
        for i in (0..n).rev() {
            s.copy_from_slice(&x[i * m..(i + 1) * m]);
            for j in i + 1..n {
                let u = self.lu[i * n + j];
                for (sr, xr) in s.iter_mut().zip(&x[j * m..(j + 1) * m]) {
                    *sr -= u * xr;
                }
            }
            let d = self.lu[i * n + i];
            for (xr, sr) in x[i * m..(i + 1) * m].iter_mut().zip(&s) {
                *xr = sr / d;
            }
        }
        x
    }
}

/// Solve A x = b in place by Gaussian elimination with partial pivoting
/// (pivots on |re| + |im|, as [`Lu`]): `a` is the augmented n x (n + 1)
/// matrix [A | b], row-major; on return its last column holds x. For the
/// many small solves of a spectrum: no allocation, no stored factors.
pub fn solve_augmented(a: &mut [Complex64], n: usize) -> Result<(), Singular> {
    let w = n + 1;
    debug_assert_eq!(a.len(), n * w);
    let scale = (0..n)
        .flat_map(|i| a[i * w..i * w + n].iter())
        .map(|z| mag(*z))
        .fold(0.0_f64, f64::max);
    for k in 0..n {
        let p = pivot(a, n, w, k, scale)?;
        if p != k {
            let (top, bottom) = a.split_at_mut(p * w);
            top[k * w + k..k * w + w].swap_with_slice(&mut bottom[k..w]);
        }
        let (done, rest) = a.split_at_mut((k + 1) * w);
        let pivot_row = &done[k * w..k * w + w];
        // the pivot row's last nonzero column of A: a banded matrix (a chain
        // of bodies is block-tridiagonal) updates only its band; the
        // skipped terms are exact zeros
        let hi = (k + 1..n)
            .rev()
            .find(|&j| pivot_row[j] != Complex64::new(0.0, 0.0))
            .unwrap_or(k);
        let inv = Complex64::new(1.0, 0.0) / pivot_row[k];
        let rhs = pivot_row[n];
        for row in rest.chunks_exact_mut(w) {
            if row[k] == Complex64::new(0.0, 0.0) {
                continue;
            }
            let f = row[k] * inv;
            for (x, y) in row[k + 1..=hi].iter_mut().zip(&pivot_row[k + 1..=hi]) {
                *x -= f * y;
            }
            row[n] -= f * rhs;
        }
    }
    for i in (0..n).rev() {
        let mut s = a[i * w + n];
        for j in i + 1..n {
            s -= a[i * w + j] * a[j * w + n];
        }
        a[i * w + n] = s / a[i * w + i];
    }
    Ok(())
}

/// Eigenvalues (ascending) and eigenvectors (columns, row-major n x n) of a
/// real symmetric matrix given row-major.
pub fn sym_eigen(n: usize, a: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
    let m = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (a[i * n + j] + a[j * n + i]));
    let e = m.self_adjoint_eigen(Side::Lower).ok()?;
    let s = e.S().column_vector();
    let u = e.U();
    let vals = (0..n).map(|i| s[i]).collect();
    let mut vecs = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            vecs[i * n + j] = u[(i, j)];
        }
    }
    Some((vals, vecs))
}

/// Eigenvalues (ascending) of a real symmetric matrix given row-major.
pub fn sym_eigenvalues(n: usize, a: &[f64]) -> Option<Vec<f64>> {
    let m = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (a[i * n + j] + a[j * n + i]));
    m.self_adjoint_eigenvalues(Side::Lower).ok()
}

/// Eigenvalues (ascending) of a small real symmetric matrix (row-major,
/// symmetrised) by the cyclic Jacobi method (Golub & Van Loan, Matrix
/// Computations, sec. 8.5): no allocation beyond the result, which makes it
/// several times cheaper than the general solver for the 6 x 6 body
/// matrices of the mode search. Sweeps until the off-diagonal part is below
/// 1e-16 of the Frobenius norm (Weyl: each eigenvalue then carries an
/// absolute error of about eps times the norm, as with QR); should that take
/// more than 30 sweeps, the general solver answers. `None` for a non-finite
/// matrix.
pub fn small_sym_eigenvalues(n: usize, a: &[f64]) -> Option<Vec<f64>> {
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            m[i * n + j] = 0.5 * (a[i * n + j] + a[j * n + i]);
        }
    }
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    let norm2: f64 = m.iter().map(|x| x * x).sum();
    let mut converged = false;
    for _ in 0..30 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[i * n + j] * m[i * n + j])
            .sum();
        if off <= 1e-32 * norm2 {
            converged = true;
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = m[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                let (app, aqq) = (m[p * n + p], m[q * n + q]);
                // the rotation that zeroes (p, q): t = tan(theta), smaller root
                let tau = (aqq - app) / (2.0 * apq);
                let t = if tau >= 0.0 {
                    1.0 / (tau + (1.0 + tau * tau).sqrt())
                } else {
                    -1.0 / (-tau + (1.0 + tau * tau).sqrt())
                };
                let c = 1.0 / (1.0 + t * t).sqrt();
                let sn = t * c;
                for k in 0..n {
                    let (akp, akq) = (m[k * n + p], m[k * n + q]);
                    m[k * n + p] = c * akp - sn * akq;
                    m[k * n + q] = sn * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (m[p * n + k], m[q * n + k]);
                    m[p * n + k] = c * apk - sn * aqk;
                    m[q * n + k] = sn * apk + c * aqk;
                }
                m[p * n + q] = 0.0;
                m[q * n + p] = 0.0;
            }
        }
    }
    if !converged {
        return sym_eigenvalues(n, a);
    }
    let mut vals: Vec<f64> = (0..n).map(|i| m[i * n + i]).collect();
    vals.sort_by(f64::total_cmp);
    Some(vals)
}

/// Lower Cholesky factor (row-major) of a symmetric positive-definite matrix,
/// `None` if it is not positive definite.
pub fn cholesky(n: usize, a: &[f64]) -> Option<Vec<f64>> {
    let mut l = vec![0.0; n * n];
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= l[j * n + k] * l[j * n + k];
        }
        if d.is_nan() || d <= 0.0 || !d.is_finite() {
            return None;
        }
        let djj = d.sqrt();
        l[j * n + j] = djj;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = s / djj;
        }
    }
    Some(l)
}

/// Generalised symmetric-definite eigenproblem K x = lambda M x by Cholesky
/// reduction (M = L L^T, A = L^-1 K L^-T). Returns ascending eigenvalues and
/// M-normalised eigenvectors (columns of a row-major n x n matrix), or
/// `None` if M is not positive definite.
pub fn generalized_sym_eigen(n: usize, k: &[f64], m: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
    let l = cholesky(n, m)?;
    // Y = L^-1 K (forward substitution on each column of K)
    let mut y = k.to_vec();
    for c in 0..n {
        for i in 0..n {
            let mut s = y[i * n + c];
            for kk in 0..i {
                s -= l[i * n + kk] * y[kk * n + c];
            }
            y[i * n + c] = s / l[i * n + i];
        }
    }
    // A = Y L^-T, i.e. A^T = L^-1 Y^T: solve on the rows of Y
    let mut a = vec![0.0; n * n];
    for r in 0..n {
        for i in 0..n {
            let mut s = y[r * n + i];
            for kk in 0..i {
                s -= l[i * n + kk] * a[r * n + kk];
            }
            a[r * n + i] = s / l[i * n + i];
        }
    }
    let (vals, z) = sym_eigen(n, &a)?;
    // x = L^-T z (back substitution on each column)
    let mut x = z;
    for c in 0..n {
        for i in (0..n).rev() {
            let mut s = x[i * n + c];
            for kk in i + 1..n {
                s -= l[kk * n + i] * x[kk * n + c];
            }
            x[i * n + c] = s / l[i * n + i];
        }
    }
    Some((vals, x))
}

/// The inverse of a symmetric positive-definite `n x n` matrix (row-major)
/// from its eigen-decomposition, `None` if an eigenvalue is not positive.
pub fn invert_spd(n: usize, m: &[f64]) -> Option<Vec<f64>> {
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

#[cfg(test)]
mod tests {
    /// Every column of `solve_many` is `solve` of that column, bit for bit.
    #[test]
    fn solve_many_is_solve_per_column_bit_for_bit() {
        let n = 9;
        let mut m = CMat::zeros(n);
        for i in 0..n {
            for j in 0..n {
                let v = ((i * 5 + j * 3) % 7) as f64 - 3.0;
                m.add(i, j, Complex64::new(v, 0.1 * (i as f64 - j as f64)));
            }
            m.add(i, i, Complex64::new(0.0, 4.0));
        }
        let lu = Lu::new(m).unwrap();
        let k = 5;
        let b: Vec<Complex64> = (0..n * k)
            .map(|t| Complex64::new((t as f64 * 0.37).sin(), (t as f64 * 0.11).cos()))
            .collect();
        let x = lu.solve_many(&b, k);
        for c in 0..k {
            let col: Vec<Complex64> = (0..n).map(|i| b[i * k + c]).collect();
            let want = lu.solve(&col);
            for i in 0..n {
                assert_eq!(x[i * k + c].re.to_bits(), want[i].re.to_bits());
                assert_eq!(x[i * k + c].im.to_bits(), want[i].im.to_bits());
            }
        }
    }

    use super::*;

    #[test]
    fn lu_solves() {
        let mut m = CMat::zeros(3);
        let vals = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]];
        for i in 0..3 {
            for j in 0..3 {
                m.add(i, j, Complex64::new(vals[i][j], 0.1 * (i + j) as f64));
            }
        }
        let b = vec![
            Complex64::new(1.0, 0.0),
            Complex64::new(0.0, 1.0),
            Complex64::new(2.0, -1.0),
        ];
        let x = Lu::new(m.clone()).unwrap().solve(&b);
        for i in 0..3 {
            let mut s = Complex64::new(0.0, 0.0);
            for j in 0..3 {
                s += m.get(i, j) * x[j];
            }
            assert!((s - b[i]).norm() < 1e-13);
        }
        // the in-place augmented solve (the zero first pivot forces a swap)
        let mut aug: Vec<Complex64> = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)).chain([(i, 3)]))
            .map(|(i, j)| if j < 3 { m.get(i, j) } else { b[i] })
            .collect();
        solve_augmented(&mut aug, 3).unwrap();
        for i in 0..3 {
            assert!((aug[i * 4 + 3] - x[i]).norm() < 1e-14 * x[i].norm().max(1.0));
        }
        let mut singular = vec![Complex64::new(1.0, 0.0); 6];
        assert_eq!(solve_augmented(&mut singular, 2), Err(Singular { step: 1 }));
    }

    #[test]
    fn jacobi_eigenvalues_match_the_general_solver() {
        // an indefinite 6 x 6 with entries over six decades, and a matrix
        // with a known spectrum: Q diag(d) Q^T for a Householder Q
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut u = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let n = 6;
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..=i {
                let v = u() * 10f64.powi((i + j) as i32);
                a[i * n + j] = v;
                a[j * n + i] = v;
            }
        }
        let want = sym_eigenvalues(n, &a).unwrap();
        let got = small_sym_eigenvalues(n, &a).unwrap();
        let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() <= 1e-13 * scale, "{got:?} {want:?}");
        }
        let d = [-3.0, -1e-6, 0.0, 2e-9, 1.0, 5e3];
        let v: Vec<f64> = (0..n).map(|_| u()).collect();
        let vv: f64 = v.iter().map(|x| x * x).sum();
        let q = |i: usize, j: usize| f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / vv;
        let mut b = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                b[i * n + j] = (0..n).map(|k| q(i, k) * d[k] * q(j, k)).sum();
            }
        }
        let got = small_sym_eigenvalues(n, &b).unwrap();
        for (g, w) in got.iter().zip(&d) {
            assert!((g - w).abs() <= 1e-12, "{got:?}");
        }
        assert!(small_sym_eigenvalues(2, &[f64::NAN, 0.0, 0.0, 1.0]).is_none());
    }

    #[test]
    fn generalized_eigen() {
        let k = [4.0, 1.0, 1.0, 3.0];
        let m = [2.0, 0.5, 0.5, 1.0];
        let (vals, x) = generalized_sym_eigen(2, &k, &m).unwrap();
        for c in 0..2 {
            for i in 0..2 {
                let kx: f64 = (0..2).map(|j| k[i * 2 + j] * x[j * 2 + c]).sum();
                let mx: f64 = (0..2).map(|j| m[i * 2 + j] * x[j * 2 + c]).sum();
                assert!((kx - vals[c] * mx).abs() < 1e-12);
            }
            let xmx: f64 = (0..2)
                .map(|i| x[i * 2 + c] * (0..2).map(|j| m[i * 2 + j] * x[j * 2 + c]).sum::<f64>())
                .sum();
            assert!((xmx - 1.0).abs() < 1e-12);
        }
    }
}
