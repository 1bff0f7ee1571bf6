//! Gaussian elimination on small dense matrices of any [`Field`] (real or
//! complex): the per-frequency solves of element chains and beam sections,
//! where a library call would cost more than the elimination itself.
#![allow(clippy::needless_range_loop)]

use super::Field;

/// Solve `a x = b` in place for an `n x n` row-major `a` and `nrhs`
/// right-hand sides stored row-major in `b` (`n x nrhs`), by Gaussian
/// elimination with partial pivoting. Returns `false` if singular.
pub fn solve_dense<F: Field>(a: &mut [F], n: usize, b: &mut [F], nrhs: usize) -> bool {
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].modulus();
        for i in k + 1..n {
            let v = a[i * n + k].modulus();
            if v > best {
                best = v;
                p = i;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            for j in 0..nrhs {
                b.swap(k * nrhs + j, p * nrhs + j);
            }
        }
        let inv = F::one() / a[k * n + k];
        for i in k + 1..n {
            let f = a[i * n + k] * inv;
            if f == F::zero() {
                continue;
            }
            for j in k + 1..n {
                let t = a[k * n + j];
                a[i * n + j] -= f * t;
            }
            for j in 0..nrhs {
                let t = b[k * nrhs + j];
                b[i * nrhs + j] -= f * t;
            }
        }
    }
    for k in (0..n).rev() {
        let inv = F::one() / a[k * n + k];
        for j in 0..nrhs {
            let mut s = b[k * nrhs + j];
            for i in k + 1..n {
                s -= a[k * n + i] * b[i * nrhs + j];
            }
            b[k * nrhs + j] = s * inv;
        }
    }
    true
}

/// Solve `a x = b` for 4 x 4 `a` and four right-hand sides (columns of
/// `b`), Gaussian elimination with partial pivoting on fixed-size arrays.
pub(crate) fn solve4<F: Field>(mut a: [[F; 4]; 4], mut b: [[F; 4]; 4]) -> Option<[[F; 4]; 4]> {
    for k in 0..4 {
        let mut p = k;
        let mut best = a[k][k].modulus();
        for i in k + 1..4 {
            let v = a[i][k].modulus();
            if v > best {
                best = v;
                p = i;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        let inv = F::one() / a[k][k];
        for i in k + 1..4 {
            let f = a[i][k] * inv;
            for j in k + 1..4 {
                let t = a[k][j];
                a[i][j] -= f * t;
            }
            for j in 0..4 {
                let t = b[k][j];
                b[i][j] -= f * t;
            }
        }
    }
    for k in (0..4).rev() {
        let inv = F::one() / a[k][k];
        for j in 0..4 {
            let mut s = b[k][j];
            for i in k + 1..4 {
                s -= a[k][i] * b[i][j];
            }
            b[k][j] = s * inv;
        }
    }
    Some(b)
}

/// The inverse of a 3 x 3 matrix by cofactors (adjugate over determinant).
/// `None` when the determinant is zero or not finite, or (for
/// `rel_tol > 0`) at most `rel_tol` times the cube of the largest entry's
/// modulus (numerically singular).
pub fn inverse3<F: Field>(m: &[[F; 3]; 3], rel_tol: f64) -> Option<[[F; 3]; 3]> {
    let cof = |i: usize, j: usize| {
        let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
        let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
        m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]
    };
    let det = m[0][0] * cof(0, 0) + m[0][1] * cof(0, 1) + m[0][2] * cof(0, 2);
    let floor = if rel_tol > 0.0 {
        rel_tol
            * m.iter()
                .flatten()
                .map(|v| v.modulus())
                .fold(0.0, f64::max)
                .powi(3)
    } else {
        0.0
    };
    let size = det.modulus();
    if !size.is_finite() || size <= floor || !det.finite() {
        return None;
    }
    let mut inv = [[F::zero(); 3]; 3];
    for (i, row) in inv.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            // (adj M)_ij = cofactor_ji
            *v = cof(j, i) / det;
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_complex::Complex64;

    #[test]
    fn inverse3_times_the_matrix_is_the_identity() {
        let m = [[4.0, 1.0, 0.5], [1.0, 3.0, -0.2], [0.5, -0.2, 2.0]];
        let inv = inverse3(&m, 1e-12).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let p: f64 = (0..3).map(|k| m[i][k] * inv[k][j]).sum();
                assert!((p - f64::from(i == j)).abs() < 1e-15, "({i}, {j}) {p}");
            }
        }
        let c = m.map(|r| r.map(|v| Complex64::new(v, 0.1 * v)));
        let ci = inverse3(&c, 0.0).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let p: Complex64 = (0..3).map(|k| c[i][k] * ci[k][j]).sum();
                assert!((p - f64::from(i == j)).norm() < 1e-15);
            }
        }
        // singular: two equal rows; nearly singular only under a tolerance
        let s = [[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [0.0, 1.0, 0.0]];
        assert!(inverse3(&s, 0.0).is_none());
        let near = [[1.0, 2.0, 3.0], [1.0, 2.0, 3.0 + 1e-14], [0.0, 1.0, 0.0]];
        assert!(inverse3(&near, 0.0).is_some());
        assert!(inverse3(&near, 1e-12).is_none());
    }

    #[test]
    fn solve_dense_matches_a_known_solution() {
        // x = (1, -2, 3) for a matrix needing a row swap (zero first pivot)
        let a0 = [0.0, 2.0, 1.0, 1.0, 1.0, 1.0, 2.0, 0.0, 5.0];
        let x = [1.0, -2.0, 3.0];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a0[3 * i + j] * x[j]).sum())
            .collect();
        let mut a = a0;
        assert!(solve_dense(&mut a, 3, &mut b, 1));
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
        let mut z = [0.0; 4];
        assert!(!solve_dense(&mut z, 2, &mut [1.0, 1.0], 1));
    }
}
