//! Locally refined quadrilateral meshes: a tensor-product base grid whose
//! cells are split into four, recursively, near the singular points (the
//! corners of conductors), with 2:1 balance across edges and P2 hanging-node
//! constraints where a fine cell meets a coarse one.
//!
//! The graded tensor-product mesh of [`super::mesh`] refines towards an edge
//! of a conductor along whole mesh lines, which cross the entire box: with
//! many electrodes (the nine AIGO rings: 18 edges) most of the unknowns sit
//! on those lines far from any edge, where the field is smooth. Here the
//! base grid is graded only down to a coarse size set by the geometry, and
//! the small elements (down to `mesh.min_size`) are confined to the
//! neighbourhood of each singular point, whose element size grows with the
//! distance `s` as `min(max_size, min_size + (growth - 1) s)`, the same
//! rule as the 1-D grading. With no refinement the mesh is the tensor grid
//! itself (used to compare with an independent assembly on the same mesh).
//!
//! Hanging nodes: a leaf edge that is half of a coarse neighbour's edge has
//! its P2 midpoint (a quarter point of the coarse edge) constrained to the
//! coarse edge's quadratic trace, `u(t) = (1-t)(1-2t) u_A + 4t(1-t) u_M +
//! t(2t-1) u_B` at `t = 1/4` or `3/4`; the fine cell's corner at the coarse
//! midpoint is the coarse edge's own midpoint node. With 2:1 balance the
//! constraining nodes are never constrained themselves, so the discrete
//! space is conforming (continuous) and the Galerkin energy is an upper
//! bound of the exact one, as on the tensor mesh.

use super::{ElectrostaticError, Result};
// Fx hashing: the keys are small integers made by the mesher itself (no
// adversarial input), and SipHash was a tenth of a width-sweep solve.
use rustc_hash::FxHashMap as HashMap;

/// Bits of the in-base-cell node offset in a node key.
const KB: u32 = 24;
/// Least fraction of a set's unknowns on each side of a dissection line.
const BALANCE: f64 = 0.2;

/// Deepest refinement level below a base cell (node offsets need one more
/// bit than the level).
pub(crate) const MAX_LEVEL: u32 = 20;

/// A cell: base cell (`bi` along y, `bj` along x), level below it, and its
/// index at that level.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) struct CellKey {
    bi: u32,
    bj: u32,
    l: u32,
    li: u32,
    lj: u32,
}

/// A leaf cell with its nine P2 nodes (`nodes[di + 3 dj]`, `di` the local
/// y index 0..=2, `dj` the local x index).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Leaf {
    pub y0: f64,
    pub y1: f64,
    pub x0: f64,
    pub x1: f64,
    pub nodes: [usize; 9],
}

/// A hanging node and its constraint `u = sum w_k u(nodes_k)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Hanging {
    pub node: usize,
    pub on: [usize; 3],
    pub w: [f64; 3],
}

/// The mesh.
#[derive(Debug, Clone)]
pub(crate) struct QuadMesh {
    yb: Vec<f64>,
    xb: Vec<f64>,
    /// Leaf cells.
    pub leaves: Vec<Leaf>,
    /// Node coordinates (y, x).
    pub nodes: Vec<[f64; 2]>,
    /// Constrained nodes.
    pub hanging: Vec<Hanging>,
    /// Node keys: (base line or cell index << KB | offset) along y and x.
    keys: Vec<(u64, u64)>,
    /// Every cell of the tree: `Some(leaf index)` or `None` (split).
    cells: HashMap<CellKey, Option<usize>>,
}

impl CellKey {
    fn child(&self, a: u32, b: u32) -> CellKey {
        CellKey {
            l: self.l + 1,
            li: 2 * self.li + a,
            lj: 2 * self.lj + b,
            ..*self
        }
    }
    fn parent(&self) -> CellKey {
        CellKey {
            l: self.l - 1,
            li: self.li / 2,
            lj: self.lj / 2,
            ..*self
        }
    }
    /// The same-level neighbour across side `dir` (0: -y, 1: +y, 2: -x,
    /// 3: +x), if inside the box.
    fn neighbour(&self, dir: u32, nby: u32, nbx: u32) -> Option<CellKey> {
        let n = 1u32 << self.l;
        let mut k = *self;
        match dir {
            0 => {
                if k.li > 0 {
                    k.li -= 1;
                } else if k.bi > 0 {
                    k.bi -= 1;
                    k.li = n - 1;
                } else {
                    return None;
                }
            }
            1 => {
                if k.li + 1 < n {
                    k.li += 1;
                } else if k.bi + 1 < nby {
                    k.bi += 1;
                    k.li = 0;
                } else {
                    return None;
                }
            }
            2 => {
                if k.lj > 0 {
                    k.lj -= 1;
                } else if k.bj > 0 {
                    k.bj -= 1;
                    k.lj = n - 1;
                } else {
                    return None;
                }
            }
            _ => {
                if k.lj + 1 < n {
                    k.lj += 1;
                } else if k.bj + 1 < nbx {
                    k.bj += 1;
                    k.lj = 0;
                } else {
                    return None;
                }
            }
        }
        Some(k)
    }
    /// Global key of local P2 node (di, dj), di, dj in 0..=2.
    fn node_key(&self, di: u32, dj: u32) -> (u64, u64) {
        let sh = KB - self.l - 1;
        let norm = |b: u32, off: u64| -> u64 {
            if off == 1u64 << KB {
                (b as u64 + 1) << KB
            } else {
                ((b as u64) << KB) | off
            }
        };
        (
            norm(self.bi, ((2 * self.li + di) as u64) << sh),
            norm(self.bj, ((2 * self.lj + dj) as u64) << sh),
        )
    }
}

fn coord(axis: &[f64], key: u64) -> f64 {
    let b = (key >> KB) as usize;
    let off = key & ((1u64 << KB) - 1);
    if b + 1 >= axis.len() {
        return axis[axis.len() - 1];
    }
    axis[b] + (axis[b + 1] - axis[b]) * (off as f64 / (1u64 << KB) as f64)
}

impl QuadMesh {
    fn rect(&self, k: &CellKey) -> (f64, f64, f64, f64) {
        let n = (1u32 << k.l) as f64;
        let (ya, yb) = (self.yb[k.bi as usize], self.yb[k.bi as usize + 1]);
        let (xa, xb) = (self.xb[k.bj as usize], self.xb[k.bj as usize + 1]);
        (
            ya + (yb - ya) * k.li as f64 / n,
            ya + (yb - ya) * (k.li + 1) as f64 / n,
            xa + (xb - xa) * k.lj as f64 / n,
            xa + (xb - xa) * (k.lj + 1) as f64 / n,
        )
    }

    /// Build the mesh on base vertex axes `yb`, `xb` (sorted, at least 2
    /// each): a cell `(y0, y1, x0, x1)` is split while `split` says so (and
    /// it is above [`MAX_LEVEL`]), then cells are split until neighbours
    /// across an edge differ by at most one level. Errors if the mesh would
    /// exceed `max_nodes` P2 nodes.
    pub fn build(
        yb: &[f64],
        xb: &[f64],
        split: impl Fn(f64, f64, f64, f64) -> bool,
        max_nodes: usize,
    ) -> Result<QuadMesh> {
        let (nby, nbx) = (yb.len() as u32 - 1, xb.len() as u32 - 1);
        let mut m = QuadMesh {
            yb: yb.to_vec(),
            xb: xb.to_vec(),
            leaves: vec![],
            nodes: vec![],
            hanging: vec![],
            keys: vec![],
            cells: HashMap::default(),
        };
        let too_large = |leaves: usize| {
            // A leaf brings about 4 P2 nodes of its own.
            if 4 * leaves > max_nodes {
                Err(ElectrostaticError::MeshTooLarge {
                    nodes: 4 * leaves,
                    limit: max_nodes,
                })
            } else {
                Ok(())
            }
        };
        let mut nleaves = 0usize;
        let mut stack = vec![];
        for bj in 0..nbx {
            for bi in 0..nby {
                stack.push(CellKey {
                    bi,
                    bj,
                    l: 0,
                    li: 0,
                    lj: 0,
                });
            }
        }
        while let Some(k) = stack.pop() {
            let (y0, y1, x0, x1) = m.rect(&k);
            if k.l < MAX_LEVEL && split(y0, y1, x0, x1) {
                m.cells.insert(k, None);
                for a in 0..2 {
                    for b in 0..2 {
                        stack.push(k.child(a, b));
                    }
                }
                nleaves += 3;
                too_large(nleaves)?;
            } else {
                m.cells.insert(k, Some(0));
                nleaves += 1;
            }
        }
        // 2:1 balance across edges.
        loop {
            let mut to_split = vec![];
            for (k, v) in &m.cells {
                if v.is_none() || k.l + 1 >= MAX_LEVEL {
                    continue;
                }
                'dirs: for dir in 0..4 {
                    let Some(n) = k.neighbour(dir, nby, nbx) else {
                        continue;
                    };
                    if let Some(None) = m.cells.get(&n) {
                        // The children of n along the shared side.
                        let pairs: [(u32, u32); 2] = match dir {
                            0 => [(1, 0), (1, 1)],
                            1 => [(0, 0), (0, 1)],
                            2 => [(0, 1), (1, 1)],
                            _ => [(0, 0), (1, 0)],
                        };
                        for (a, b) in pairs {
                            if let Some(None) = m.cells.get(&n.child(a, b)) {
                                to_split.push(*k);
                                break 'dirs;
                            }
                        }
                    }
                }
            }
            if to_split.is_empty() {
                break;
            }
            for k in to_split {
                m.cells.insert(k, None);
                for a in 0..2 {
                    for b in 0..2 {
                        m.cells.insert(k.child(a, b), Some(0));
                    }
                }
                nleaves += 3;
            }
            too_large(nleaves)?;
        }
        // Leaves in a deterministic order (base cell, then tree order).
        let mut keys: Vec<CellKey> = m
            .cells
            .iter()
            .filter(|(_, v)| v.is_some())
            .map(|(k, _)| *k)
            .collect();
        keys.sort_by_cached_key(|k| {
            // Morton order within the base cell, at the finest level.
            let s = MAX_LEVEL - k.l;
            (k.bj, k.bi, interleave(k.li << s, k.lj << s))
        });
        let mut node_ids: HashMap<(u64, u64), usize> =
            HashMap::with_capacity_and_hasher(4 * keys.len(), Default::default());
        let mut nodes = vec![];
        let mut nkeys = vec![];
        let mut leaves = Vec::with_capacity(keys.len());
        for (idx, k) in keys.iter().enumerate() {
            let (y0, y1, x0, x1) = m.rect(k);
            let mut ids = [0usize; 9];
            for dj in 0..3 {
                for di in 0..3 {
                    let key = k.node_key(di, dj);
                    let id = *node_ids.entry(key).or_insert_with(|| {
                        nodes.push([coord(&m.yb, key.0), coord(&m.xb, key.1)]);
                        nkeys.push(key);
                        nodes.len() - 1
                    });
                    ids[(di + 3 * dj) as usize] = id;
                }
            }
            leaves.push(Leaf {
                y0,
                y1,
                x0,
                x1,
                nodes: ids,
            });
            m.cells.insert(*k, Some(idx));
        }
        if nodes.len() > max_nodes {
            return Err(ElectrostaticError::MeshTooLarge {
                nodes: nodes.len(),
                limit: max_nodes,
            });
        }
        // Hanging nodes: the midpoint of a leaf side whose same-level
        // neighbour does not exist (the neighbour is one level coarser).
        let mut hanging = vec![];
        for (idx, k) in keys.iter().enumerate() {
            for dir in 0..4 {
                let Some(n) = k.neighbour(dir, nby, nbx) else {
                    continue;
                };
                if m.cells.contains_key(&n) {
                    continue;
                }
                let p = k.parent();
                let id = |c: &CellKey, di: u32, dj: u32| node_ids[&c.node_key(di, dj)];
                // Side nodes of the parent (A, M, B) and which half we are.
                let (on, first, mine) = match dir {
                    0 | 1 => {
                        let di = if dir == 0 { 0 } else { 2 };
                        (
                            [id(&p, di, 0), id(&p, di, 1), id(&p, di, 2)],
                            k.lj % 2 == 0,
                            leaves[idx].nodes[(di + 3) as usize],
                        )
                    }
                    _ => {
                        let dj = if dir == 2 { 0 } else { 2 };
                        (
                            [id(&p, 0, dj), id(&p, 1, dj), id(&p, 2, dj)],
                            k.li % 2 == 0,
                            leaves[idx].nodes[(1 + 3 * dj) as usize],
                        )
                    }
                };
                let w = if first {
                    [0.375, 0.75, -0.125]
                } else {
                    [-0.125, 0.75, 0.375]
                };
                hanging.push(Hanging { node: mine, on, w });
            }
        }
        m.leaves = leaves;
        m.nodes = nodes;
        m.keys = nkeys;
        m.hanging = hanging;
        Ok(m)
    }

    /// Elimination order of the given unknowns (`unknown[node]`, `None`
    /// for nodes that are not unknowns): nested dissection along base-grid
    /// lines, which no cell crosses, so the unknowns on a line separate the
    /// two sides (a hanging node's constraining nodes lie on the same coarse
    /// edge as it). The line is chosen to halve the unknowns. A set that no
    /// base-grid line splits (the refined neighbourhood of a corner inside
    /// one base cell) is split further along quadtree lines inside the cell:
    /// the coarsest dyadic line between the quartiles of the set's node
    /// positions, which only cells coarser than that line can cross (an
    /// imperfect separator costs fill, never correctness). Before, such a
    /// set was eliminated in node order as one block, the largest source of
    /// fill on the refined meshes. Returns the unknowns in elimination
    /// order (each once).
    pub fn dissection_order(&self, unknown: &[Option<usize>]) -> Vec<usize> {
        // Base position of a node along an axis: 2 b on base line b,
        // 2 b + 1 inside base cell b.
        let pos = |k: u64| -> u32 {
            let b = (k >> KB) as u32;
            if k & ((1u64 << KB) - 1) == 0 {
                2 * b
            } else {
                2 * b + 1
            }
        };
        // (y position, x position, unknown, y key, x key): a node key is
        // its position at the finest level, monotone along the axis.
        type Item = (u32, u32, usize, u64, u64);
        /// Split `set` at `line` of `coord`: the items below and above it
        /// are ordered first (pushed last), the separator on the line last.
        fn split_at<K: Ord>(
            set: Vec<Item>,
            coord: impl Fn(&Item) -> K,
            line: K,
            stack: &mut Vec<(Vec<Item>, bool)>,
        ) {
            let (mut a, mut b, mut s) = (vec![], vec![], vec![]);
            for t in set {
                match coord(&t).cmp(&line) {
                    std::cmp::Ordering::Less => a.push(t),
                    std::cmp::Ordering::Greater => b.push(t),
                    std::cmp::Ordering::Equal => s.push(t),
                }
            }
            stack.push((s, true));
            stack.push((b, false));
            stack.push((a, false));
        }
        let items: Vec<Item> = self
            .keys
            .iter()
            .enumerate()
            .filter_map(|(id, k)| unknown[id].map(|r| (pos(k.0), pos(k.1), r, k.0, k.1)))
            .collect();
        let mut out = Vec::with_capacity(items.len());
        let mut stack = vec![(items, false)];
        // Iterative: (set, is_separator). Separators are pushed after both
        // halves: a stack of pending work in reverse order.
        while let Some((set, sep)) = stack.pop() {
            if sep || set.len() <= 64 {
                out.extend(set.iter().map(|t| t.2));
                continue;
            }
            let (ylo, yhi) = set
                .iter()
                .fold((u32::MAX, 0), |a, t| (a.0.min(t.0), a.1.max(t.0)));
            let (xlo, xhi) = set
                .iter()
                .fold((u32::MAX, 0), |a, t| (a.0.min(t.1), a.1.max(t.1)));
            // Candidate lines: even positions (base-grid lines) strictly
            // inside the range that leave at least `BALANCE` of the set on
            // each side; the one with the fewest unknowns (the smallest
            // separator) on either axis, ties to the better balance.
            let n_set = set.len();
            let min_side = (BALANCE * n_set as f64).ceil() as usize;
            let best_line = |coord: &dyn Fn(&Item) -> u32, lo: u32, hi: u32| {
                let mut count = vec![0usize; (hi - lo + 1) as usize];
                for t in &set {
                    count[(coord(t) - lo) as usize] += 1;
                }
                let mut below = 0usize;
                let mut best: Option<(usize, usize, u32)> = None;
                for (i, &c) in count.iter().enumerate() {
                    let p = lo + i as u32;
                    let above = n_set - below - c;
                    if p % 2 == 0 && p > lo && p < hi && below >= min_side && above >= min_side {
                        let key = (c, below.abs_diff(above), p);
                        if best.is_none_or(|b| (key.0, key.1) < (b.0, b.1)) {
                            best = Some(key);
                        }
                    }
                    below += c;
                }
                best
            };
            let by = best_line(&|t| t.0, ylo, yhi);
            let bx = best_line(&|t| t.1, xlo, xhi);
            let balanced = match (by, bx) {
                (Some(a), Some(b)) if (b.0, b.1) < (a.0, a.1) => Some((1, b.2)),
                (Some(a), _) => Some((0, a.2)),
                (None, Some(b)) => Some((1, b.2)),
                (None, None) => None,
            };
            // Otherwise the base-grid line nearest the median.
            let pick = |coord: &dyn Fn(&Item) -> u32, lo: u32, hi: u32| {
                let mut c: Vec<u32> = set.iter().map(coord).collect();
                let mid = c.len() / 2;
                let med = *c.select_nth_unstable(mid).1;
                let mut best = None;
                for cand in [med & !1, (med & !1) + 2] {
                    if cand > lo && cand < hi {
                        best = Some(cand);
                        break;
                    }
                }
                best
            };
            let line = balanced.or_else(|| {
                if yhi - ylo >= xhi - xlo {
                    pick(&|t| t.0, ylo, yhi).map(|l| (0, l))
                } else {
                    pick(&|t| t.1, xlo, xhi).map(|l| (1, l))
                }
                .or_else(|| pick(&|t| t.0, ylo, yhi).map(|l| (0, l)))
                .or_else(|| pick(&|t| t.1, xlo, xhi).map(|l| (1, l)))
            });
            if let Some((axis, l)) = line {
                split_at(set, |t| if axis == 0 { t.0 } else { t.1 }, l, &mut stack);
                continue;
            }
            // No base-grid line inside: a quadtree line, along the axis
            // of the longer key range.
            let range = |coord: &dyn Fn(&Item) -> u64| {
                set.iter()
                    .fold((u64::MAX, 0), |a, t| (a.0.min(coord(t)), a.1.max(coord(t))))
            };
            let (ky, kx) = (range(&|t| t.3), range(&|t| t.4));
            let dyadic = |coord: &dyn Fn(&Item) -> u64, lo: u64, hi: u64| {
                let mut c: Vec<u64> = set.iter().map(coord).collect();
                let n = c.len();
                let q1 = *c.select_nth_unstable(n / 4).1;
                let q3 = *c.select_nth_unstable(3 * n / 4).1;
                // The value with the most trailing zero bits in q1..=q3.
                let v = if q1 == q3 {
                    q1
                } else {
                    let hb = 63 - (q1 ^ q3).leading_zeros();
                    q3 & !((1u64 << hb) - 1)
                };
                (v > lo && v < hi).then_some(v)
            };
            let fine = if ky.1 - ky.0 >= kx.1 - kx.0 {
                dyadic(&|t| t.3, ky.0, ky.1).map(|l| (0, l))
            } else {
                dyadic(&|t| t.4, kx.0, kx.1).map(|l| (1, l))
            }
            .or_else(|| dyadic(&|t| t.3, ky.0, ky.1).map(|l| (0, l)))
            .or_else(|| dyadic(&|t| t.4, kx.0, kx.1).map(|l| (1, l)));
            let Some((axis, l)) = fine else {
                out.extend(set.iter().map(|t| t.2));
                continue;
            };
            split_at(set, |t| if axis == 0 { t.3 } else { t.4 }, l, &mut stack);
        }
        out
    }

    /// The base-grid vertex lines along x.
    pub fn base_x(&self) -> &[f64] {
        &self.xb
    }

    /// The leaf containing point (y, x), if inside the base grid.
    pub fn locate(&self, y: f64, x: f64) -> Option<&Leaf> {
        let find = |axis: &[f64], t: f64| -> Option<usize> {
            if !(t >= axis[0] && t <= axis[axis.len() - 1]) {
                return None;
            }
            Some(axis.partition_point(|&a| a <= t).clamp(1, axis.len() - 1) - 1)
        };
        let (bi, bj) = (find(&self.yb, y)?, find(&self.xb, x)?);
        let mut k = CellKey {
            bi: bi as u32,
            bj: bj as u32,
            l: 0,
            li: 0,
            lj: 0,
        };
        loop {
            match self.cells.get(&k)? {
                Some(i) => return Some(&self.leaves[*i]),
                None => {
                    let (y0, y1, x0, x1) = self.rect(&k);
                    let a = u32::from(y >= 0.5 * (y0 + y1));
                    let b = u32::from(x >= 0.5 * (x0 + x1));
                    k = k.child(a, b);
                }
            }
        }
    }
}

fn interleave(a: u32, b: u32) -> u64 {
    let mut out = 0u64;
    for bit in 0..32 {
        out |= (((a >> bit) & 1) as u64) << (2 * bit + 1);
        out |= (((b >> bit) & 1) as u64) << (2 * bit);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Refining towards one corner: 2:1 balance holds, every hanging node
    /// sits at a quarter point of a coarse edge, and the leaves tile the
    /// box exactly.
    #[test]
    fn refinement_towards_a_point_is_balanced_and_tiles_the_box() {
        let yb = [0.0, 1.0, 2.0];
        let xb = [0.0, 1.0, 2.0];
        let m = QuadMesh::build(
            &yb,
            &xb,
            |y0, y1, x0, x1| {
                let d =
                    ((y0.max(1.0f64.min(y1)) - 1.0).hypot(x0.max(1.0f64.min(x1)) - 1.0)).max(0.0);
                (y1 - y0) > 0.01 + d
            },
            1_000_000,
        )
        .unwrap();
        let area: f64 = m.leaves.iter().map(|l| (l.y1 - l.y0) * (l.x1 - l.x0)).sum();
        assert!((area - 4.0).abs() < 1e-12, "{area}");
        assert!(!m.hanging.is_empty());
        for h in &m.hanging {
            let p = m.nodes[h.node];
            let (a, b) = (m.nodes[h.on[0]], m.nodes[h.on[2]]);
            let t = if (b[0] - a[0]).abs() > 0.0 {
                (p[0] - a[0]) / (b[0] - a[0])
            } else {
                (p[1] - a[1]) / (b[1] - a[1])
            };
            let expect = if h.w[0] > 0.0 { 0.25 } else { 0.75 };
            assert!((t - expect).abs() < 1e-12, "{t}");
            // The constraining nodes are not constrained themselves.
            assert!(m.hanging.iter().all(|g| !h.on.contains(&g.node)));
        }
        // Smallest cell at the corner is at or below the requested size.
        let hmin = m.leaves.iter().map(|l| l.y1 - l.y0).fold(1.0, f64::min);
        assert!(hmin <= 0.01 && hmin > 0.002, "{hmin}");
        let leaf = m.locate(1.0 + 1e-9, 1.0 - 1e-9).unwrap();
        assert!(leaf.y1 - leaf.y0 <= 0.01);
    }

    /// The nested-dissection order of a mesh refined towards a corner
    /// inside one base cell eliminates every unknown exactly once, and
    /// splits the refined block along quadtree lines (before, the whole
    /// base cell was one block in node order, which breaks the cell's
    /// unknowns into about 20 runs here; now there are hundreds).
    #[test]
    fn dissection_order_is_a_permutation_and_splits_refined_cells() {
        let yb = [0.0, 1.0, 2.0];
        let xb = [0.0, 1.0, 2.0];
        let m = QuadMesh::build(
            &yb,
            &xb,
            |y0, y1, x0, x1| {
                let d =
                    ((y0.max(0.5f64.min(y1)) - 0.5).hypot(x0.max(0.5f64.min(x1)) - 0.5)).max(0.0);
                (y1 - y0) > 0.002 + 0.3 * d
            },
            1_000_000,
        )
        .unwrap();
        // Every other node an unknown, numbered in node order.
        let mut next = 0;
        let unknown: Vec<Option<usize>> = (0..m.nodes.len())
            .map(|i| {
                (i % 2 == 0).then(|| {
                    next += 1;
                    next - 1
                })
            })
            .collect();
        let order = m.dissection_order(&unknown);
        assert_eq!(order.len(), next);
        let mut seen = vec![false; next];
        for &r in &order {
            assert!(!seen[r], "unknown {r} twice");
            seen[r] = true;
        }
        // The unknowns strictly inside base cell (0, 0) (position 1 on
        // both axes) number far more than 64: they must not be one block
        // in node order.
        let inside: Vec<usize> = m
            .keys
            .iter()
            .enumerate()
            .filter(|(_, k)| k.0 >> KB == 0 && k.1 >> KB == 0 && k.0 != 0 && k.1 != 0)
            .filter_map(|(id, _)| unknown[id])
            .collect();
        assert!(inside.len() > 1000, "{}", inside.len());
        let pos: Vec<usize> = {
            let mut p = vec![0; next];
            for (k, &r) in order.iter().enumerate() {
                p[r] = k;
            }
            inside.iter().map(|&r| p[r]).collect()
        };
        let ascending_runs = pos.windows(2).filter(|w| w[1] != w[0] + 1).count();
        assert!(ascending_runs > inside.len() / 16, "{ascending_runs}");
    }
}
