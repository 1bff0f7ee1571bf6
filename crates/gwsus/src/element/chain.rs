//! Chains of members joined at nodes: the block-tridiagonal dynamic stiffness
//! of a multi-section element, its inertia (for the Wittrick-Williams count),
//! its determinant, solves and end condensation.
//!
//! Nodes run from the top end (node 0) to the bottom end. Each node carries
//! `b` degrees of freedom (b <= 4); the end nodes may have some fixed. The
//! block LDL^T (Schur complement) sweep S_j = A_jj - C^T S_{j-1}^{-1} C gives
//! by Sylvester's law of inertia the number of negative eigenvalues as the
//! sum over the pivot blocks, and det D = prod det S_j.
#![allow(clippy::needless_range_loop)]

use crate::linalg::{solve_dense, Field};

/// Largest number of degrees of freedom per node.
pub(crate) const MAXB: usize = 4;
/// A node block.
pub(crate) type Blk<F> = [[F; MAXB]; MAXB];

/// A stored pivot: active DOFs, Schur block, eliminated right-hand side.
type Pivot<F> = (Active, Blk<F>, [F; MAXB]);

/// The active (free) DOFs of a node: a small set on the stack.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Active {
    idx: [usize; MAXB],
    n: usize,
}

impl Active {
    /// All `b` DOFs.
    pub fn all(b: usize) -> Self {
        let mut a = Active::default();
        for k in 0..b {
            a.push(k);
        }
        a
    }
    /// Add a DOF.
    pub fn push(&mut self, k: usize) {
        self.idx[self.n] = k;
        self.n += 1;
    }
}

impl std::ops::Deref for Active {
    type Target = [usize];
    fn deref(&self) -> &[usize] {
        &self.idx[..self.n]
    }
}

impl std::ops::DerefMut for Active {
    fn deref_mut(&mut self) -> &mut [usize] {
        &mut self.idx[..self.n]
    }
}

/// One member type between consecutive nodes, possibly repeated.
#[derive(Clone, Debug)]
pub(crate) struct Member<F: Field> {
    /// top-top block
    pub tt: Blk<F>,
    /// top-bottom block (rows top DOFs, columns bottom DOFs)
    pub tb: Blk<F>,
    /// bottom-bottom block
    pub bb: Blk<F>,
    /// how many identical copies in series
    pub repeat: usize,
}

/// A chain: members from top to bottom, end additions and active DOFs.
#[derive(Clone, Debug)]
pub(crate) struct Chain<F: Field> {
    pub b: usize,
    pub members: Vec<Member<F>>,
    pub top_add: Blk<F>,
    pub bottom_add: Blk<F>,
    pub top_active: Active,
    pub bottom_active: Active,
}

/// Inertia and determinant of a real symmetric matrix.
#[derive(Clone, Copy, Debug, Default)]
pub struct Inertia {
    /// number of negative eigenvalues
    pub neg: usize,
    /// number of exactly zero pivots
    pub zero: usize,
    /// log |det|
    pub log_abs_det: f64,
    /// sign of det (0 if singular)
    pub sign: f64,
}

/// Inertia of a dense real symmetric `n x n` matrix (row-major, destroyed)
/// by the Bunch-Kaufman symmetric-indefinite LDL^T with 1x1 and 2x2 pivots.
pub fn sym_inertia(a: &mut [f64], n: usize) -> Inertia {
    let alpha = (1.0 + 17f64.sqrt()) / 8.0;
    let mut res = Inertia {
        sign: 1.0,
        ..Default::default()
    };
    let swap = |a: &mut [f64], i: usize, j: usize| {
        if i == j {
            return;
        }
        for k in 0..n {
            a.swap(i * n + k, j * n + k);
        }
        for k in 0..n {
            a.swap(k * n + i, k * n + j);
        }
    };
    let mut k = 0;
    while k < n {
        let akk = a[k * n + k].abs();
        let (mut r, mut colmax) = (k, 0.0);
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > colmax {
                colmax = v;
                r = i;
            }
        }
        if akk == 0.0 && colmax == 0.0 {
            res.zero += 1;
            res.sign = 0.0;
            k += 1;
            continue;
        }
        let mut two = false;
        if akk < alpha * colmax {
            let mut rowmax = 0.0f64;
            for j in k..n {
                if j != r {
                    rowmax = rowmax.max(a[r * n + j].abs());
                }
            }
            if akk * rowmax >= alpha * colmax * colmax {
                // 1x1 at k
            } else if a[r * n + r].abs() >= alpha * rowmax {
                swap(a, k, r);
            } else {
                swap(a, k + 1, r);
                two = true;
            }
        }
        if !two {
            let d = a[k * n + k];
            if d < 0.0 {
                res.neg += 1;
                res.sign = -res.sign;
            }
            res.log_abs_det += d.abs().ln();
            for i in k + 1..n {
                let f = a[i * n + k] / d;
                if f != 0.0 {
                    for j in k + 1..n {
                        a[i * n + j] -= f * a[k * n + j];
                    }
                }
            }
            k += 1;
        } else {
            let (p, q, s) = (a[k * n + k], a[k * n + k + 1], a[(k + 1) * n + k + 1]);
            let det = p * s - q * q;
            if det < 0.0 {
                res.neg += 1;
                res.sign = -res.sign;
            } else if p + s < 0.0 {
                res.neg += 2;
            }
            res.log_abs_det += det.abs().ln();
            let (i00, i01, i11) = (s / det, -q / det, p / det);
            for i in k + 2..n {
                let (x0, x1) = (a[i * n + k], a[i * n + k + 1]);
                let (w0, w1) = (i00 * x0 + i01 * x1, i01 * x0 + i11 * x1);
                for j in k + 2..n {
                    a[i * n + j] -= w0 * a[k * n + j] + w1 * a[(k + 1) * n + j];
                }
            }
            k += 2;
        }
    }
    res
}

pub(crate) fn zero_blk<F: Field>() -> Blk<F> {
    [[F::zero(); MAXB]; MAXB]
}

impl<F: Field> Chain<F> {
    /// Number of edges (nodes - 1).
    pub fn n_edges(&self) -> usize {
        self.members.iter().map(|m| m.repeat).sum()
    }

    /// Member index of each edge.
    fn edge_members(&self) -> Vec<usize> {
        let mut v = Vec::with_capacity(self.n_edges());
        for (i, m) in self.members.iter().enumerate() {
            v.extend(std::iter::repeat_n(i, m.repeat));
        }
        v
    }

    fn active(&self, j: usize, n_nodes: usize) -> Active {
        if j == 0 {
            self.top_active
        } else if j + 1 == n_nodes {
            self.bottom_active
        } else {
            Active::all(self.b)
        }
    }

    /// Diagonal block of node j (full b x b).
    fn diag(&self, edges: &[usize], j: usize) -> Blk<F> {
        let mut a = zero_blk::<F>();
        let ne = edges.len();
        let add = |a: &mut Blk<F>, x: &Blk<F>| {
            for r in 0..MAXB {
                for c in 0..MAXB {
                    a[r][c] += x[r][c];
                }
            }
        };
        if j > 0 {
            add(&mut a, &self.members[edges[j - 1]].bb);
        } else {
            add(&mut a, &self.top_add);
        }
        if j < ne {
            add(&mut a, &self.members[edges[j]].tt);
        } else {
            add(&mut a, &self.bottom_add);
        }
        a
    }

    /// The forward Schur sweep. Calls `pivot(j, S_j, n_j)` for each node's
    /// pivot block; returns the last node's condensed block (its active DOFs)
    /// or `None` if a pivot was singular. With `rhs`, also eliminates a
    /// right-hand side (one vector per node, full b) and returns the stored
    /// factors for back substitution.
    fn sweep(
        &self,
        mut pivot: impl FnMut(usize, &Blk<F>, usize),
        rhs: Option<&[[F; MAXB]]>,
        mut store: Option<&mut Vec<Pivot<F>>>,
    ) -> Option<(Blk<F>, usize)> {
        let edges = self.edge_members();
        let n_nodes = edges.len() + 1;
        let mut prev: Option<Pivot<F>> = None;
        for j in 0..n_nodes {
            let act = self.active(j, n_nodes);
            let n = act.len();
            let full = self.diag(&edges, j);
            let mut s = zero_blk::<F>();
            let mut y = [F::zero(); MAXB];
            for (r, &ar) in act.iter().enumerate() {
                for (c, &ac) in act.iter().enumerate() {
                    s[r][c] = full[ar][ac];
                }
                if let Some(rv) = rhs {
                    y[r] = rv[j][ar];
                }
            }
            if let Some((pact, ps, py)) = &prev {
                let np = pact.len();
                if np > 0 && n > 0 {
                    let cfull = &self.members[edges[j - 1]].tb;
                    // C (np x n), X = S_prev^{-1} [C | y_prev]
                    let mut a_buf = [F::zero(); MAXB * MAXB];
                    let mut x_buf = [F::zero(); MAXB * (MAXB + 1)];
                    let a = &mut a_buf[..np * np];
                    let x = &mut x_buf[..np * (n + 1)];
                    for r in 0..np {
                        for c in 0..np {
                            a[r * np + c] = ps[r][c];
                        }
                        for (c, &ac) in act.iter().enumerate() {
                            x[r * (n + 1) + c] = cfull[pact[r]][ac];
                        }
                        x[r * (n + 1) + n] = py[r];
                    }
                    if !solve_dense(a, np, x, n + 1) {
                        return None;
                    }
                    for r in 0..n {
                        for c in 0..n {
                            let mut acc = F::zero();
                            for k in 0..np {
                                acc += cfull[pact[k]][act[r]] * x[k * (n + 1) + c];
                            }
                            s[r][c] -= acc;
                        }
                        let mut acc = F::zero();
                        for k in 0..np {
                            acc += cfull[pact[k]][act[r]] * x[k * (n + 1) + n];
                        }
                        y[r] -= acc;
                    }
                }
            }
            pivot(j, &s, n);
            if let Some(st) = store.as_deref_mut() {
                st.push((act, s, y));
            }
            prev = Some((act, s, y));
        }
        prev.map(|(act, s, _)| (s, act.len()))
    }

    /// Solve D x = f (f and x one full-b vector per node; fixed DOFs of x
    /// are zero). `None` if a pivot block is singular.
    pub fn solve(&self, f: &[[F; MAXB]]) -> Option<Vec<[F; MAXB]>> {
        let mut st = Vec::new();
        self.sweep(|_, _, _| {}, Some(f), Some(&mut st))?;
        let edges = self.edge_members();
        let n_nodes = st.len();
        let mut x = vec![[F::zero(); MAXB]; n_nodes];
        for j in (0..n_nodes).rev() {
            let (act, s, y) = &st[j];
            let n = act.len();
            if n == 0 {
                continue;
            }
            let mut rhs = vec![F::zero(); n];
            for r in 0..n {
                rhs[r] = y[r];
                if j + 1 < n_nodes {
                    let c = &self.members[edges[j]].tb;
                    for &an in st[j + 1].0.iter() {
                        rhs[r] -= c[act[r]][an] * x[j + 1][an];
                    }
                }
            }
            let mut a = vec![F::zero(); n * n];
            for r in 0..n {
                for c in 0..n {
                    a[r * n + c] = s[r][c];
                }
            }
            if !solve_dense(&mut a, n, &mut rhs, 1) {
                return None;
            }
            for r in 0..n {
                x[j][act[r]] = rhs[r];
            }
        }
        Some(x)
    }

    /// The dynamic stiffness condensed onto the bottom node's active DOFs.
    pub fn condensed_bottom(&self) -> Option<(Blk<F>, usize)> {
        self.sweep(|_, _, _| {}, None, None)
    }

    /// The same chain seen from the other end (bottom becomes top).
    pub fn reversed(&self) -> Chain<F> {
        let members = self
            .members
            .iter()
            .rev()
            .map(|m| {
                let mut tb = zero_blk::<F>();
                for r in 0..MAXB {
                    for c in 0..MAXB {
                        tb[r][c] = m.tb[c][r];
                    }
                }
                Member {
                    tt: m.bb,
                    tb,
                    bb: m.tt,
                    repeat: m.repeat,
                }
            })
            .collect();
        Chain {
            b: self.b,
            members,
            top_add: self.bottom_add,
            bottom_add: self.top_add,
            top_active: self.bottom_active,
            bottom_active: self.top_active,
        }
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.n_edges() + 1
    }
}

impl Chain<f64> {
    /// Inertia (negative eigenvalue count, determinant) of the whole chain
    /// matrix. `None` if an intermediate pivot was exactly singular or not
    /// finite.
    ///
    /// Fixed end DOFs are replaced by decoupled unit rows (one positive
    /// eigenvalue and a unit factor of the determinant each, which leaves
    /// the inertia and the determinant of the free part unchanged), so that
    /// every node has the same block size and the sweep runs on the stack.
    pub fn inertia(&self) -> Option<Inertia> {
        match self.b {
            1 => self.inertia_n::<1>(),
            2 => self.inertia_n::<2>(),
            _ => self.inertia_n::<4>(),
        }
    }

    fn inertia_n<const N: usize>(&self) -> Option<Inertia> {
        let n_nodes = self.n_nodes();
        let last = n_nodes - 1;
        let fixed_mask = |j: usize| -> [bool; N] {
            let mut m = [false; N];
            let act: &[usize] = if j == 0 {
                &self.top_active
            } else if j == last {
                &self.bottom_active
            } else {
                return m;
            };
            for (k, mk) in m.iter_mut().enumerate() {
                *mk = !act.contains(&k);
            }
            m
        };
        let mut neg = 0usize;
        let mut sign = 1.0f64;
        let mut mant = 1.0f64;
        let mut exp2 = 0i64;
        let mut prev_inv = [[0.0f64; N]; N];
        let mut prev_c = [[0.0f64; N]; N]; // coupling rows prev node, cols this node
        let mut j = 0usize;
        let mut have_prev = false;
        let mut above: Option<&Member<f64>> = None;
        let mut iter = self
            .members
            .iter()
            .flat_map(|m| std::iter::repeat_n(m, m.repeat));
        loop {
            let below = if j < last { iter.next() } else { None };
            let fm = fixed_mask(j);
            let mut a = [[0.0f64; N]; N];
            for r in 0..N {
                for c in 0..N {
                    let mut v = match above {
                        Some(m) => m.bb[r][c],
                        None => self.top_add[r][c],
                    };
                    v += match below {
                        Some(m) => m.tt[r][c],
                        None => self.bottom_add[r][c],
                    };
                    a[r][c] = v;
                }
            }
            if have_prev {
                // S = A - C^T S_prev^{-1} C
                let mut x = [[0.0f64; N]; N]; // S_prev^{-1} C
                for r in 0..N {
                    for c in 0..N {
                        let mut acc = 0.0;
                        for k in 0..N {
                            acc += prev_inv[r][k] * prev_c[k][c];
                        }
                        x[r][c] = acc;
                    }
                }
                for r in 0..N {
                    for c in 0..N {
                        let mut acc = 0.0;
                        for k in 0..N {
                            acc += prev_c[k][r] * x[k][c];
                        }
                        a[r][c] -= acc;
                    }
                }
            }
            for k in 0..N {
                if fm[k] {
                    for c in 0..N {
                        a[k][c] = 0.0;
                        a[c][k] = 0.0;
                    }
                    a[k][k] = 1.0;
                }
            }
            // inertia and determinant of the pivot block
            let (nk, det) = small_inertia(&a)?;
            neg += nk;
            if det == 0.0 {
                // an exactly singular pivot: fine on the last node (the
                // frequency is a root), fatal before it (nudge the frequency)
                if j != last {
                    return None;
                }
                sign = 0.0;
            } else if det < 0.0 {
                sign = -sign;
            }
            mant *= if det == 0.0 { 1.0 } else { det.abs() };
            if !(1e-100..=1e100).contains(&mant) {
                if mant == 0.0 || !mant.is_finite() {
                    return None;
                }
                let e = mant.log2().floor();
                mant *= (-e).exp2();
                exp2 += e as i64;
            }
            if j == last {
                break;
            }
            prev_inv = small_inverse(&a)?;
            let m = below.expect("an edge below every node but the last");
            let fnext = fixed_mask(j + 1);
            for r in 0..N {
                for c in 0..N {
                    prev_c[r][c] = if fm[r] || fnext[c] { 0.0 } else { m.tb[r][c] };
                }
            }
            have_prev = true;
            above = Some(m);
            j += 1;
        }
        Some(Inertia {
            neg,
            zero: 0,
            log_abs_det: mant.ln() + exp2 as f64 * std::f64::consts::LN_2,
            sign,
        })
    }
}

/// Negative-eigenvalue count and determinant of a small symmetric block.
fn small_inertia<const N: usize>(a: &[[f64; N]; N]) -> Option<(usize, f64)> {
    match N {
        1 => {
            let d = a[0][0];
            d.is_finite().then_some((usize::from(d < 0.0), d))
        }
        2 => {
            let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
            if !det.is_finite() {
                return None;
            }
            let n = if det < 0.0 {
                1
            } else if a[0][0] + a[1][1] < 0.0 {
                2
            } else {
                0
            };
            Some((n, det))
        }
        _ => {
            let mut flat = [0.0f64; MAXB * MAXB];
            for r in 0..N {
                for c in 0..N {
                    flat[r * N + c] = a[r][c];
                }
            }
            if !flat[..N * N].iter().all(|x| x.is_finite()) {
                return None;
            }
            let inr = sym_inertia(&mut flat[..N * N], N);
            if inr.zero > 0 {
                return Some((inr.neg, 0.0));
            }
            Some((inr.neg, inr.sign * inr.log_abs_det.exp()))
        }
    }
}

/// Inverse of a small nonsingular block.
fn small_inverse<const N: usize>(a: &[[f64; N]; N]) -> Option<[[f64; N]; N]> {
    let mut out = [[0.0f64; N]; N];
    match N {
        1 => out[0][0] = 1.0 / a[0][0],
        2 => {
            let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
            out[0][0] = a[1][1] / det;
            out[1][1] = a[0][0] / det;
            out[0][1] = -a[0][1] / det;
            out[1][0] = -a[1][0] / det;
        }
        _ => {
            let mut m = [0.0f64; MAXB * MAXB];
            let mut id = [0.0f64; MAXB * MAXB];
            for r in 0..N {
                for c in 0..N {
                    m[r * N + c] = a[r][c];
                }
                id[r * N + r] = 1.0;
            }
            if !solve_dense(&mut m[..N * N], N, &mut id[..N * N], N) {
                return None;
            }
            for r in 0..N {
                for c in 0..N {
                    out[r][c] = id[r * N + c];
                }
            }
        }
    }
    out.iter().flatten().all(|x| x.is_finite()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bunch_kaufman_inertia() {
        // eigenvalues of [[0,1],[1,0]] are +-1; diag(-1, 2, -3) two negative
        let mut a = [0.0, 1.0, 1.0, 0.0];
        assert_eq!(sym_inertia(&mut a, 2).neg, 1);
        let mut b = [-1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, -3.0];
        let r = sym_inertia(&mut b, 3);
        assert_eq!(r.neg, 2);
        assert!((r.log_abs_det - 6f64.ln()).abs() < 1e-14);
        assert_eq!(r.sign, 1.0);
    }
}
