//! P2 finite-element solver of the Laplace equation with piecewise constant
//! permittivity, `div(eps grad u) = 0`, on a rectangular domain in the (y, x)
//! plane (2-D, per unit length along z) or the (r, x) half-plane
//! (axisymmetric, r = y >= 0).
//!
//! Conductors are rectangles (possibly of zero thickness: a thin electrode is
//! a segment) held at a fixed potential or floating (one unknown potential,
//! zero net charge: this is what a conducting test mass does). The outer
//! boundary is either Neumann (zero normal field: the truncation that adds no
//! conductor, so the energy-derived capacitance is that of the two electrode
//! sets alone) or grounded.
//!
//! - Stored energy, thesis eq. A.1: `W = 1/2 int eps |grad u|^2 dV`, computed
//!   exactly for the discrete field by element quadrature.
//! - Force by virtual work at constant voltage: the moving body and
//!   everything beyond `motion.to` translate by `delta` along x while the
//!   layer `motion.from..motion.to` stretches. The force along +x on the
//!   body is `F = dW/d(delta)` (co-energy at fixed potentials), and by
//!   stationarity of the discrete energy this derivative is exactly
//!   `1/H int_layer eps/2 (E_y^2 - E_x^2) dV`, `H` the layer height: the
//!   derivative of the *discrete* energy, not an approximation of it.
//! - Force by the Maxwell stress tensor, `T = eps (E E - 1/2 |E|^2 I)`,
//!   integrated over the single mesh line nearest the middle of the layer
//!   (`F_x = -int eps/2 (E_x^2 - E_y^2) dA`, normal `-x`), as an independent
//!   cross-check.
//!
//! The mesh is a graded tensor-product base grid ([`super::mesh`]) refined
//! locally around the corners of conductors ([`super::quadtree`], hanging
//! nodes constrained), each cell split into two P2 triangles; the virtual
//! stretch of the layer maps this space onto itself (the constraints are
//! affine-invariant), so the virtual-work identity above holds on it.
//! Assembly eliminates fixed and constrained nodes;
//! the symmetric positive-definite system is solved with faer's sparse
//! Cholesky factorisation.

use super::mesh::{graded_axis, graded_axis_with_cap, unique_sorted, MeshControls};
use super::quadtree::QuadMesh;
use super::{invalid, ElectrostaticError, Result};
use crate::constants::EPSILON_0;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, Mat, Par, Side};

/// An axis-aligned rectangle `y0..y1` by `x0..x1` (m). Zero extent along one
/// axis is allowed for conductors (a thin electrode).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Lower y (or r).
    pub y0: f64,
    /// Upper y (or r).
    pub y1: f64,
    /// Lower x.
    pub x0: f64,
    /// Upper x.
    pub x1: f64,
}

impl Rect {
    /// A rectangle from its extents.
    pub fn new(y0: f64, y1: f64, x0: f64, x1: f64) -> Self {
        Rect { y0, y1, x0, x1 }
    }
    fn contains(&self, y: f64, x: f64, tol: f64) -> bool {
        y >= self.y0 - tol && y <= self.y1 + tol && x >= self.x0 - tol && x <= self.x1 + tol
    }
    fn intersects(&self, o: &Rect, tol: f64) -> bool {
        self.y0 <= o.y1 + tol
            && o.y0 <= self.y1 + tol
            && self.x0 <= o.x1 + tol
            && o.x0 <= self.x1 + tol
    }
    fn has_area(&self) -> bool {
        self.y1 > self.y0 && self.x1 > self.x0
    }
}

/// Planar (per unit length along z, multiplied by `depth`) or axisymmetric.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Symmetry {
    /// 2-D cross-section; results are multiplied by the length `depth` (m)
    /// along z (end fringing neglected).
    Planar {
        /// Length of the electrodes along z, m.
        depth: f64,
    },
    /// Axisymmetric about the x axis; y is the radius.
    Axisymmetric,
}

/// The potential of a conductor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Potential {
    /// Held at a fixed potential, V.
    Fixed(f64),
    /// Floating: one unknown potential, zero net charge.
    Floating,
}

/// A conductor region.
#[derive(Debug, Clone, PartialEq)]
pub struct Conductor {
    /// Name for error messages.
    pub name: String,
    /// Region (may have zero thickness).
    pub region: Rect,
    /// Potential.
    pub potential: Potential,
}

/// A dielectric region; later entries override earlier ones where they
/// overlap.
#[derive(Debug, Clone, PartialEq)]
pub struct Dielectric {
    /// Name for error messages.
    pub name: String,
    /// Region.
    pub region: Rect,
    /// Relative permittivity.
    pub eps_r: f64,
}

/// Condition on one side of the outer box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// Zero normal field (a symmetry plane of even potential, or an open
    /// truncation).
    Neumann,
    /// Zero potential (a grounded shield, or a plane of odd symmetry).
    Grounded,
}

/// Boundary conditions on the four sides of the box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Boundaries {
    /// Side `y = y0` (ignored on the axis of an axisymmetric problem).
    pub y_min: Boundary,
    /// Side `y = y1`.
    pub y_max: Boundary,
    /// Side `x = x0`.
    pub x_min: Boundary,
    /// Side `x = x1`.
    pub x_max: Boundary,
}

impl Boundaries {
    /// All sides Neumann.
    pub const NEUMANN: Boundaries = Boundaries {
        y_min: Boundary::Neumann,
        y_max: Boundary::Neumann,
        x_min: Boundary::Neumann,
        x_max: Boundary::Neumann,
    };
}

/// The virtual displacement used for the force: everything at `x >= to`
/// translates along +x, the layer `from..to` (which must hold no region
/// boundary) stretches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Bottom of the stretched layer (top of the electrodes), m.
    pub from: f64,
    /// Top of the stretched layer (face of the moving body), m.
    pub to: f64,
}

/// A field problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Planar or axisymmetric.
    pub symmetry: Symmetry,
    /// The outer box.
    pub domain: Rect,
    /// Relative permittivity outside all dielectric regions.
    pub background_eps_r: f64,
    /// Dielectric regions.
    pub dielectrics: Vec<Dielectric>,
    /// Conductors.
    pub conductors: Vec<Conductor>,
    /// Outer boundary conditions.
    pub boundaries: Boundaries,
    /// Virtual motion for the force, if any.
    pub motion: Option<Motion>,
    /// Multiply energy (and force) by this factor: 2 when the layout is half
    /// of a mirror-symmetric problem.
    pub mirror_factor: f64,
}

/// Result of one solve.
#[derive(Debug, Clone)]
pub struct FieldSolution {
    /// Stored energy, J (eq. A.1), including `depth` or `2 pi r` and the
    /// mirror factor.
    pub energy: f64,
    /// Highest minus lowest fixed conductor potential, V.
    pub voltage: f64,
    /// `2 W / V^2`, F: the capacitance between the conductors at the two
    /// potential levels, with floating conductors floating (exact when the
    /// box is Neumann and there are exactly two potential levels).
    pub capacitance: f64,
    /// Force on the moving body along +x by virtual work, N (if a motion
    /// was given).
    pub force_virtual_work: Option<f64>,
    /// Force on the moving body along +x by the Maxwell stress on the mesh
    /// line nearest the middle of the layer, N.
    pub force_maxwell: Option<f64>,
    /// Number of unknowns solved for.
    pub dofs: usize,
    /// Number of triangles.
    pub elements: usize,
    /// Potentials of floating conductors, in the order of the layout.
    pub floating_potentials: Vec<f64>,
    /// The solution domain (the layout's box).
    pub domain: Rect,
    /// The discrete potential, for maps: [`PotentialField::at`].
    pub field: std::sync::Arc<PotentialField>,
}

/// The discrete P2 potential on its mesh.
#[derive(Debug, Clone)]
pub struct PotentialField {
    mesh: QuadMesh,
    values: Vec<f64>,
}

impl PotentialField {
    /// The potential at (y, x), V; `None` outside the box.
    pub fn at(&self, y: f64, x: f64) -> Option<f64> {
        let leaf = self.mesh.locate(y, x)?;
        let ty = ((y - leaf.y0) / (leaf.y1 - leaf.y0)).clamp(0.0, 1.0);
        let tx = ((x - leaf.x0) / (leaf.x1 - leaf.x0)).clamp(0.0, 1.0);
        // Triangle 0 holds ty >= tx (vertices (0,0), (2,0), (2,2)),
        // triangle 1 the rest; barycentric coordinates from (ty, tx).
        let (tri, l) = if ty >= tx {
            (&CELL_TRIS[0], [1.0 - ty, ty - tx, tx])
        } else {
            (&CELL_TRIS[1], [1.0 - tx, ty, tx - ty])
        };
        let n = [
            l[0] * (2.0 * l[0] - 1.0),
            l[1] * (2.0 * l[1] - 1.0),
            l[2] * (2.0 * l[2] - 1.0),
            4.0 * l[0] * l[1],
            4.0 * l[1] * l[2],
            4.0 * l[2] * l[0],
        ];
        Some(
            (0..6)
                .map(|a| n[a] * self.values[leaf.nodes[tri[a].0 + 3 * tri[a].1]])
                .sum(),
        )
    }

    /// Number of P2 nodes.
    pub fn nodes(&self) -> usize {
        self.values.len()
    }
}

/// Largest number of P2 nodes accepted.
pub const MAX_NODES: usize = 4_000_000;

#[derive(Clone, Copy)]
enum NodeKind {
    Free(usize),
    Fixed(f64),
}

/// Gradients of the barycentric coordinates and the area of a triangle.
fn barycentric(p: &[[f64; 2]; 3]) -> ([[f64; 2]; 3], f64) {
    let (y1, x1) = (p[0][0], p[0][1]);
    let (y2, x2) = (p[1][0], p[1][1]);
    let (y3, x3) = (p[2][0], p[2][1]);
    let det = (y2 - y1) * (x3 - x1) - (y3 - y1) * (x2 - x1);
    let inv = 1.0 / det;
    let g = [
        [(x2 - x3) * inv, (y3 - y2) * inv],
        [(x3 - x1) * inv, (y1 - y3) * inv],
        [(x1 - x2) * inv, (y2 - y1) * inv],
    ];
    (g, 0.5 * det.abs())
}

/// Gradients of the six P2 basis functions (vertices 0,1,2 then midpoints
/// 01, 12, 20) at barycentric point `l`.
fn p2_grads(g: &[[f64; 2]; 3], l: [f64; 3]) -> [[f64; 2]; 6] {
    let mut out = [[0.0; 2]; 6];
    for d in 0..2 {
        for i in 0..3 {
            out[i][d] = (4.0 * l[i] - 1.0) * g[i][d];
        }
        out[3][d] = 4.0 * (l[0] * g[1][d] + l[1] * g[0][d]);
        out[4][d] = 4.0 * (l[1] * g[2][d] + l[2] * g[1][d]);
        out[5][d] = 4.0 * (l[2] * g[0][d] + l[0] * g[2][d]);
    }
    out
}

/// Edge-midpoint rule, exact for degree 2 (planar).
const QUAD_PLANAR: [([f64; 3], f64); 3] = [
    ([0.5, 0.5, 0.0], 1.0 / 3.0),
    ([0.0, 0.5, 0.5], 1.0 / 3.0),
    ([0.5, 0.0, 0.5], 1.0 / 3.0),
];

const QA: f64 = 0.445_948_490_915_965;
const QB: f64 = 0.108_103_018_168_070;
const QC: f64 = 0.091_576_213_509_771;
const QD: f64 = 0.816_847_572_980_459;
const WA: f64 = 0.223_381_589_678_011;
const WC: f64 = 0.109_951_743_655_322;
/// Dunavant 6-point rule, exact for degree 4 (axisymmetric: r times a
/// quadratic).
const QUAD_AXI: [([f64; 3], f64); 6] = [
    ([QB, QA, QA], WA),
    ([QA, QB, QA], WA),
    ([QA, QA, QB], WA),
    ([QD, QC, QC], WC),
    ([QC, QD, QC], WC),
    ([QC, QC, QD], WC),
];

/// The two triangles of a tensor cell, as local (di, dj) offsets in the P2
/// grid: vertices then midpoints 01, 12, 20.
const CELL_TRIS: [[(usize, usize); 6]; 2] = [
    [(0, 0), (2, 0), (2, 2), (1, 0), (2, 1), (1, 1)],
    [(0, 0), (2, 2), (0, 2), (1, 1), (1, 2), (0, 1)],
];

impl Layout {
    /// Check the layout: finite positive permittivities, regions inside the
    /// box, no overlapping or touching conductors, a valid motion layer.
    pub fn validate(&self) -> Result<()> {
        let d = &self.domain;
        if !(d.y1 > d.y0 && d.x1 > d.x0) || ![d.y0, d.y1, d.x0, d.x1].iter().all(|v| v.is_finite())
        {
            return Err(invalid(
                "box",
                format!("{d:?}"),
                "must have positive finite extent",
            ));
        }
        if let Symmetry::Axisymmetric = self.symmetry {
            if d.y0 < 0.0 {
                return Err(invalid("box", d.y0, "an axisymmetric box needs r >= 0"));
            }
        }
        if let Symmetry::Planar { depth } = self.symmetry {
            super::positive("length", depth)?;
        }
        super::positive("background eps_r", self.background_eps_r)?;
        let tol = 1e-12 * (d.y1 - d.y0).max(d.x1 - d.x0);
        for e in &self.dielectrics {
            super::positive(&format!("{}.eps_r", e.name), e.eps_r)?;
            if !e.region.has_area() {
                return Err(invalid(
                    &e.name,
                    format!("{:?}", e.region),
                    "a dielectric needs positive thickness and width",
                ));
            }
        }
        for (i, c) in self.conductors.iter().enumerate() {
            let r = &c.region;
            if !(r.y1 >= r.y0 && r.x1 >= r.x0)
                || !d.contains(r.y0, r.x0, tol)
                || !d.contains(r.y1, r.x1, tol)
            {
                return Err(invalid(
                    &c.name,
                    format!("{r:?}"),
                    "must be an ordered rectangle inside the box",
                ));
            }
            if let Potential::Fixed(v) = c.potential {
                if !v.is_finite() {
                    return Err(invalid(
                        &format!("{}.potential", c.name),
                        v,
                        "must be finite",
                    ));
                }
            }
            for o in &self.conductors[..i] {
                if r.intersects(&o.region, tol) {
                    return Err(ElectrostaticError::Overlap {
                        a: o.name.clone(),
                        b: c.name.clone(),
                        reason: "conductors must be separated by a gap".into(),
                    });
                }
            }
        }
        if !self
            .conductors
            .iter()
            .any(|c| matches!(c.potential, Potential::Fixed(_)))
        {
            return Err(invalid(
                "electrodes",
                "none",
                "at least one conductor needs a fixed potential",
            ));
        }
        if let Some(m) = self.motion {
            if !(m.to > m.from) {
                return Err(invalid(
                    "motion",
                    format!("{m:?}"),
                    "the gap layer must have positive height",
                ));
            }
            let mut edges: Vec<f64> = vec![];
            for r in self
                .conductors
                .iter()
                .map(|c| c.region)
                .chain(self.dielectrics.iter().map(|e| e.region))
            {
                edges.push(r.x0);
                edges.push(r.x1);
            }
            if edges.iter().any(|&x| x > m.from + tol && x < m.to - tol) {
                return Err(invalid(
                    "motion",
                    format!("{m:?}"),
                    "the gap layer must not contain a region boundary",
                ));
            }
        }
        Ok(())
    }

    /// Build the graded mesh axes (vertex coordinates along y and x).
    pub fn mesh_axes(&self, c: &MeshControls) -> Result<(Vec<f64>, Vec<f64>)> {
        let d = &self.domain;
        let tol = 1e-12 * (d.y1 - d.y0).max(d.x1 - d.x0);
        let mut yb = vec![d.y0, d.y1];
        let mut xb = vec![d.x0, d.x1];
        let mut ys = vec![];
        let mut xsng = vec![];
        for r in self.dielectrics.iter().map(|e| e.region) {
            yb.extend([r.y0.clamp(d.y0, d.y1), r.y1.clamp(d.y0, d.y1)]);
            xb.extend([r.x0.clamp(d.x0, d.x1), r.x1.clamp(d.x0, d.x1)]);
        }
        for r in self.conductors.iter().map(|c| c.region) {
            yb.extend([r.y0, r.y1]);
            xb.extend([r.x0, r.x1]);
            ys.extend([r.y0, r.y1]);
            xsng.extend([r.x0, r.x1]);
        }
        if let Some(m) = self.motion {
            xb.extend([m.from, m.to]);
        }
        // Conductor faces lying on the box (a symmetry plane, the axis) are
        // not edges: no refinement there.
        ys.retain(|&v| v > d.y0 + tol && v < d.y1 - tol);
        xsng.retain(|&v| v > d.x0 + tol && v < d.x1 - tol);
        let yb = unique_sorted(yb, tol);
        let xb = unique_sorted(xb, tol);
        let yv = graded_axis(&yb, &ys, c, "y")?;
        // The force depends on the field in the gap layer: at least
        // `mesh.gap_elements` elements across it, and a vertex line inside it for
        // the Maxwell-stress integral.
        let cap = self
            .motion
            .filter(|_| c.gap_elements > 0)
            .map(|m| (m.from, m.to, (m.to - m.from) / c.gap_elements as f64));
        let mut xv = graded_axis_with_cap(&xb, &xsng, c, "x", cap)?;
        if let Some(m) = self.motion {
            if !xv.iter().any(|&x| x > m.from + tol && x < m.to - tol) {
                let mut xb2 = xb.clone();
                xb2.push(0.5 * (m.from + m.to));
                xv = graded_axis_with_cap(&unique_sorted(xb2, tol), &xsng, c, "x", cap)?;
            }
        }
        let nodes = (2 * yv.len() - 1) * (2 * xv.len() - 1);
        if nodes > MAX_NODES {
            return Err(ElectrostaticError::MeshTooLarge {
                nodes,
                limit: MAX_NODES,
            });
        }
        Ok((yv, xv))
    }

    fn eps_at(&self, y: f64, x: f64) -> f64 {
        let mut e = self.background_eps_r;
        for d in &self.dielectrics {
            if d.region.contains(y, x, 0.0) {
                e = d.eps_r;
            }
        }
        e
    }

    /// The corners of conductors and dielectric regions strictly inside the
    /// box: the singular points of the field, where the mesh is refined.
    /// (A corner on the box lies on a symmetry plane, the axis or a
    /// truncation, where the region continues: no singularity.)
    pub fn singular_points(&self) -> Vec<[f64; 2]> {
        let d = &self.domain;
        let tol = 1e-12 * (d.y1 - d.y0).max(d.x1 - d.x0);
        let inside =
            |y: f64, x: f64| y > d.y0 + tol && y < d.y1 - tol && x > d.x0 + tol && x < d.x1 - tol;
        let mut pts: Vec<[f64; 2]> = vec![];
        for r in self
            .conductors
            .iter()
            .map(|c| c.region)
            .chain(self.dielectrics.iter().map(|e| e.region))
        {
            for (y, x) in [(r.y0, r.x0), (r.y0, r.x1), (r.y1, r.x0), (r.y1, r.x1)] {
                if inside(y, x) && !pts.iter().any(|p| p[0] == y && p[1] == x) {
                    pts.push([y, x]);
                }
            }
        }
        pts
    }

    /// Solve the field problem on the mesh given by `controls`: a graded
    /// tensor-product base grid down to a quarter of the smallest interval
    /// between region boundaries (the gap, the substrate, an electrode),
    /// refined locally around every singular point ([`Self::singular_points`])
    /// down to `controls.min_size` with the size growing as
    /// `min_size + (growth - 1) s` at distance `s` ([`super::quadtree`]).
    pub fn solve(&self, controls: &MeshControls) -> Result<FieldSolution> {
        self.validate()?;
        controls.validate()?;
        let (yb, xb) = self.breakpoints();
        let smallest = yb
            .windows(2)
            .chain(xb.windows(2))
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let hmin = controls.min_size.si;
        if hmin > 0.5 * smallest {
            // The tensor axes report which interval is too small.
            self.mesh_axes(controls)?;
        }
        // Base size: min_size times a power of two, at most a quarter of the
        // smallest interval. (A power of two keeps the base grid the same
        // for nearby gaps of a sweep: smooth C(d).)
        let mut h0 = hmin;
        while 2.0 * h0 <= 0.25 * smallest && 2.0 * h0 <= controls.max_size.si {
            h0 *= 2.0;
        }
        let base = MeshControls {
            min_size: crate::units::Length::new(h0),
            ..*controls
        };
        let (yv, xv) = self.mesh_axes(&base)?;
        let pts = self.singular_points();
        let parts = (1u32 << controls.subdivide) as f64;
        let (g, hmax) = (controls.growth, controls.max_size.si);
        // Split while the cell is larger than the target size
        // (min_size + (growth - 1) s).min(max_size) / 2^subdivide at the
        // distance s of the nearest singular point, i.e. while some point is
        // closer than s* = (size 2^subdivide (1 - 1e-9) - min_size) / (growth - 1).
        let split = |y0: f64, y1: f64, x0: f64, x1: f64| {
            let size = (y1 - y0).max(x1 - x0) * parts / (1.0 + 1e-9);
            if size <= hmin || size <= hmax.min(hmin) {
                return false;
            }
            if size > hmax {
                return !pts.is_empty();
            }
            let s_star = (size - hmin) / (g - 1.0);
            let s2 = s_star * s_star;
            pts.iter().any(|p| {
                let dy = (y0 - p[0]).max(p[0] - y1).max(0.0);
                let dx = (x0 - p[1]).max(p[1] - x1).max(0.0);
                dy * dy + dx * dx < s2
            })
        };
        let mesh = QuadMesh::build(&yv, &xv, split, MAX_NODES)?;
        self.solve_mesh(mesh)
    }

    /// Solve on the tensor-product mesh of the given vertex axes (they must
    /// contain every breakpoint), without local refinement.
    pub fn solve_on(&self, yv: &[f64], xv: &[f64]) -> Result<FieldSolution> {
        self.validate()?;
        let nodes = (2 * yv.len() - 1) * (2 * xv.len() - 1);
        if nodes > MAX_NODES {
            return Err(ElectrostaticError::MeshTooLarge {
                nodes,
                limit: MAX_NODES,
            });
        }
        let mesh = QuadMesh::build(yv, xv, |_, _, _, _| false, MAX_NODES)?;
        self.solve_mesh(mesh)
    }

    /// Region boundaries along y and x (sorted, unique), the motion layer
    /// included.
    fn breakpoints(&self) -> (Vec<f64>, Vec<f64>) {
        let d = &self.domain;
        let tol = 1e-12 * (d.y1 - d.y0).max(d.x1 - d.x0);
        let mut yb = vec![d.y0, d.y1];
        let mut xb = vec![d.x0, d.x1];
        for r in self.dielectrics.iter().map(|e| e.region) {
            yb.extend([r.y0.clamp(d.y0, d.y1), r.y1.clamp(d.y0, d.y1)]);
            xb.extend([r.x0.clamp(d.x0, d.x1), r.x1.clamp(d.x0, d.x1)]);
        }
        for r in self.conductors.iter().map(|c| c.region) {
            yb.extend([r.y0, r.y1]);
            xb.extend([r.x0, r.x1]);
        }
        if let Some(m) = self.motion {
            xb.extend([m.from, m.to, 0.5 * (m.from + m.to)]);
        }
        (unique_sorted(yb, tol), unique_sorted(xb, tol))
    }

    fn solve_mesh(&self, mesh: QuadMesh) -> Result<FieldSolution> {
        let d = &self.domain;
        let tol = 1e-9 * (d.y1 - d.y0).max(d.x1 - d.x0);
        let axi = matches!(self.symmetry, Symmetry::Axisymmetric);
        let nn = mesh.nodes.len();
        let floating: Vec<usize> = self
            .conductors
            .iter()
            .enumerate()
            .filter(|(_, c)| c.potential == Potential::Floating)
            .map(|(i, _)| i)
            .collect();
        let mut is_hanging = vec![false; nn];
        for h in &mesh.hanging {
            is_hanging[h.node] = true;
        }
        // Classify nodes: on a conductor (fixed or floating), on a grounded
        // side, constrained (hanging), or free.
        let mut kind = vec![NodeKind::Free(0); nn];
        let mut nfree = 0usize;
        let mut float_of = vec![usize::MAX; nn];
        for (id, p) in mesh.nodes.iter().enumerate() {
            let (y, x) = (p[0], p[1]);
            let mut k = None;
            for (ci, c) in self.conductors.iter().enumerate() {
                if c.region.contains(y, x, tol) {
                    k = Some(match c.potential {
                        Potential::Fixed(v) => NodeKind::Fixed(v),
                        Potential::Floating => {
                            float_of[id] = floating.iter().position(|&f| f == ci).unwrap_or(0);
                            NodeKind::Free(0)
                        }
                    });
                    break;
                }
            }
            let b = self.boundaries;
            let on_grounded =
                ((y - d.y0).abs() <= tol && b.y_min == Boundary::Grounded && !(axi && d.y0 == 0.0))
                    || ((y - d.y1).abs() <= tol && b.y_max == Boundary::Grounded)
                    || ((x - d.x0).abs() <= tol && b.x_min == Boundary::Grounded)
                    || ((x - d.x1).abs() <= tol && b.x_max == Boundary::Grounded);
            kind[id] = match k {
                Some(kk) => kk,
                None if on_grounded => NodeKind::Fixed(0.0),
                None if is_hanging[id] => NodeKind::Free(usize::MAX),
                None => {
                    nfree += 1;
                    NodeKind::Free(nfree - 1)
                }
            };
        }
        for (id, &f) in float_of.iter().enumerate() {
            if f != usize::MAX {
                kind[id] = NodeKind::Free(nfree + f);
            }
        }
        let is_hanging_free = |id: usize| matches!(kind[id], NodeKind::Free(usize::MAX));
        let n = nfree + floating.len();
        // Each node as a combination of unknowns and fixed values.
        let mut expand: Vec<[(NodeKind, f64); 3]> = kind
            .iter()
            .map(|&k| {
                [
                    (k, 1.0),
                    (NodeKind::Fixed(0.0), 0.0),
                    (NodeKind::Fixed(0.0), 0.0),
                ]
            })
            .collect();
        for h in &mesh.hanging {
            if !matches!(kind[h.node], NodeKind::Free(usize::MAX)) {
                continue; // on a conductor or a grounded side
            }
            let mut e = [(NodeKind::Fixed(0.0), 0.0); 3];
            for k in 0..3 {
                let kk = kind[h.on[k]];
                if matches!(kk, NodeKind::Free(usize::MAX)) {
                    return Err(ElectrostaticError::Solver(
                        "mesh: a hanging node constrained by another".into(),
                    ));
                }
                e[k] = (kk, h.w[k]);
            }
            expand[h.node] = e;
        }

        let exp_len: Vec<usize> = expand
            .iter()
            .map(|e| if e[1].1 == 0.0 && e[2].1 == 0.0 { 1 } else { 3 })
            .collect();

        let unknown: Vec<Option<usize>> = kind
            .iter()
            .enumerate()
            .map(|(id, k)| match *k {
                NodeKind::Free(r) if r < nfree && !is_hanging_free(id) => Some(r),
                _ => None,
            })
            .collect();
        let mut order = mesh.dissection_order(&unknown);
        order.extend(nfree..n); // floating conductors last
                                // The elimination order is applied while assembling: the matrix is
                                // built in eliminated order, so faer neither permutes it in the
                                // symbolic analysis nor again in the numeric factorisation.
        let mut inv = vec![usize::MAX; n];
        for (k, &r) in order.iter().enumerate() {
            inv[r] = k;
        }
        if order.len() != n || inv.contains(&usize::MAX) {
            return Err(ElectrostaticError::Solver(
                "mesh: the elimination order is not a permutation of the unknowns".into(),
            ));
        }
        // Assembly.
        // The large buffers of a solve come from this thread's scratch
        // (see [`Scratch`]).
        let mut scratch = Scratch::take();
        let mut trips = std::mem::take(&mut scratch.trips);
        trips.clear();
        trips.reserve(mesh.leaves.len() * 2 * 24);
        let mut rhs = vec![0.0; n];
        let mut elements = 0usize;
        let interior: Vec<&Rect> = self
            .conductors
            .iter()
            .map(|c| &c.region)
            .filter(|r| r.has_area())
            .collect();
        let mut cell_eps = vec![0.0; mesh.leaves.len()];
        let tri_points = |leaf: &super::quadtree::Leaf, tri: &[(usize, usize); 6]| {
            let ids: [usize; 6] = std::array::from_fn(|a| leaf.nodes[tri[a].0 + 3 * tri[a].1]);
            let p: [[f64; 2]; 3] = std::array::from_fn(|a| mesh.nodes[ids[a]]);
            (ids, p)
        };
        for (li, leaf) in mesh.leaves.iter().enumerate() {
            let (yc, xc) = (0.5 * (leaf.y0 + leaf.y1), 0.5 * (leaf.x0 + leaf.x1));
            if interior.iter().any(|r| r.contains(yc, xc, 0.0)) {
                continue; // inside a conductor: no field
            }
            let eps = self.eps_at(yc, xc) * EPSILON_0;
            cell_eps[li] = eps;
            for tri in CELL_TRIS.iter() {
                elements += 1;
                let (ids, p) = tri_points(leaf, tri);
                let ke = element_stiffness(&p, eps, axi);
                for a in 0..6 {
                    for &(ka, wa) in &expand[ids[a]][..exp_len[ids[a]]] {
                        let NodeKind::Free(ra) = ka else { continue };
                        if wa == 0.0 {
                            continue;
                        }
                        for b in 0..6 {
                            for &(kb, wb) in &expand[ids[b]][..exp_len[ids[b]]] {
                                if wb == 0.0 {
                                    continue;
                                }
                                let v = wa * wb * ke[a][b];
                                match kb {
                                    NodeKind::Free(rb) => {
                                        if rb <= ra {
                                            let (pa, pb) = (inv[ra], inv[rb]);
                                            trips.push(Triplet::new(pa.max(pb), pa.min(pb), v));
                                        }
                                    }
                                    NodeKind::Fixed(val) => rhs[ra] -= v * val,
                                }
                            }
                        }
                    }
                }
            }
        }
        let solved = solve_spd(n, &trips, &rhs, &order, &mut scratch);
        scratch.trips = trips;
        scratch.put_back();
        let u = solved?;
        let value = |e: &[(NodeKind, f64); 3]| -> f64 {
            e.iter()
                .map(|&(k, w)| match k {
                    NodeKind::Free(r) => w * u[r],
                    NodeKind::Fixed(v) => w * v,
                })
                .sum()
        };
        let potential: Vec<f64> = expand.iter().map(value).collect();
        if potential.iter().any(|v| !v.is_finite()) {
            return Err(ElectrostaticError::Solver("non-finite potential".into()));
        }

        // Energy, virtual-work force, Maxwell stress.
        let (scale, two_pi) = match self.symmetry {
            Symmetry::Planar { depth } => (depth * self.mirror_factor, 1.0),
            Symmetry::Axisymmetric => (self.mirror_factor, 2.0 * std::f64::consts::PI),
        };
        let mut energy = 0.0;
        let mut layer_int = 0.0;
        let layer = self.motion;
        for (li, leaf) in mesh.leaves.iter().enumerate() {
            let eps = cell_eps[li];
            if eps == 0.0 {
                continue;
            }
            let in_layer = layer.is_some_and(|m| leaf.x0 >= m.from - tol && leaf.x1 <= m.to + tol);
            for tri in CELL_TRIS.iter() {
                let (ids, p) = tri_points(leaf, tri);
                let vals: [f64; 6] = std::array::from_fn(|a| potential[ids[a]]);
                let (g, area) = barycentric(&p);
                let rule: &[([f64; 3], f64)] = if axi { &QUAD_AXI } else { &QUAD_PLANAR };
                for (l, w) in rule {
                    let gr = p2_grads(&g, *l);
                    let (mut ey, mut ex) = (0.0, 0.0);
                    for a in 0..6 {
                        ey -= vals[a] * gr[a][0];
                        ex -= vals[a] * gr[a][1];
                    }
                    let r = if axi {
                        two_pi * (l[0] * p[0][0] + l[1] * p[1][0] + l[2] * p[2][0])
                    } else {
                        1.0
                    };
                    let dv = w * area * r;
                    energy += 0.5 * eps * (ex * ex + ey * ey) * dv;
                    if in_layer {
                        layer_int += 0.5 * eps * (ey * ey - ex * ex) * dv;
                    }
                }
            }
        }
        let energy = energy * scale;
        let (force_virtual_work, force_maxwell) = match layer {
            Some(m) => {
                let fvw = layer_int * scale / (m.to - m.from);
                let fm = maxwell_line(&mesh, &potential, &cell_eps, m, axi, tol) * scale;
                (Some(fvw), Some(fm))
            }
            None => (None, None),
        };
        let fixed: Vec<f64> = self
            .conductors
            .iter()
            .filter_map(|c| match c.potential {
                Potential::Fixed(v) => Some(v),
                Potential::Floating => None,
            })
            .collect();
        let vmax = fixed.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let vmin = fixed.iter().cloned().fold(f64::INFINITY, f64::min);
        let vmin = if self.boundaries_grounded() {
            vmin.min(0.0)
        } else {
            vmin
        };
        let voltage = vmax - vmin;
        let capacitance = if voltage > 0.0 {
            2.0 * energy / (voltage * voltage)
        } else {
            0.0
        };
        Ok(FieldSolution {
            energy,
            voltage,
            capacitance,
            force_virtual_work,
            force_maxwell,
            dofs: n,
            elements,
            floating_potentials: (0..floating.len()).map(|k| u[nfree + k]).collect(),
            domain: self.domain,
            field: std::sync::Arc::new(PotentialField {
                mesh,
                values: potential,
            }),
        })
    }

    fn boundaries_grounded(&self) -> bool {
        let b = self.boundaries;
        [b.y_min, b.y_max, b.x_min, b.x_max].contains(&Boundary::Grounded)
    }
}

/// Maxwell-stress force along +x on everything above the base-grid line
/// nearest the middle of the motion layer (a line of cell edges on both
/// sides), per unit depth (planar) or total (axisymmetric), without the
/// mirror/depth scale. The traces of the stress from the cells below and
/// above the line are averaged.
fn maxwell_line(
    mesh: &QuadMesh,
    pot: &[f64],
    cell_eps: &[f64],
    m: Motion,
    axi: bool,
    tol: f64,
) -> f64 {
    let mid = 0.5 * (m.from + m.to);
    let line = mesh
        .base_x()
        .iter()
        .copied()
        .filter(|&x| x > m.from + tol && x < m.to - tol)
        .min_by(|a, b| (a - mid).abs().total_cmp(&(b - mid).abs()));
    let Some(line) = line else { return f64::NAN };
    // Gauss-Legendre 3 points on [0, 1].
    let gl = [
        (0.5 - 0.5 * 0.6_f64.sqrt(), 5.0 / 18.0),
        (0.5, 8.0 / 18.0),
        (0.5 + 0.5 * 0.6_f64.sqrt(), 5.0 / 18.0),
    ];
    let mut total = 0.0;
    for (li, leaf) in mesh.leaves.iter().enumerate() {
        let below = (leaf.x1 - line).abs() <= tol;
        let above = (leaf.x0 - line).abs() <= tol;
        if !(below || above) {
            continue;
        }
        let eps = cell_eps[li];
        // Below: triangle 1 [(0,0),(2,2),(0,2)], top edge from vertex 2
        // (y0) to vertex 1 (y1); above: triangle 0 [(0,0),(2,0),(2,2)],
        // bottom edge from vertex 0 (y0) to vertex 1 (y1).
        let tri = if below { &CELL_TRIS[1] } else { &CELL_TRIS[0] };
        let ids: [usize; 6] = std::array::from_fn(|a| leaf.nodes[tri[a].0 + 3 * tri[a].1]);
        let vals: [f64; 6] = std::array::from_fn(|a| pot[ids[a]]);
        let p: [[f64; 2]; 3] = std::array::from_fn(|a| mesh.nodes[ids[a]]);
        for &(t, w) in &gl {
            let y = leaf.y0 + t * (leaf.y1 - leaf.y0);
            let g = if below {
                grad_at(&p, &vals, [0.0, t, 1.0 - t])
            } else {
                grad_at(&p, &vals, [1.0 - t, t, 0.0])
            };
            let txx = 0.5 * eps * (g[1] * g[1] - g[0] * g[0]);
            let r = if axi {
                2.0 * std::f64::consts::PI * y
            } else {
                1.0
            };
            total -= 0.5 * txx * w * (leaf.y1 - leaf.y0) * r;
        }
    }
    total
}

/// The large buffers of a solve, kept per thread and reused by the next
/// solve on the same thread: the element triplets, the (row, value) pairs
/// and the row map of the CSC build, the values of the Cholesky factor L (up to 60 MB on
/// the refined AIGO mesh) and faer's scratch. Freshly allocated, these came
/// from new pages for every solve (the allocator returns large blocks to the
/// system when they are freed), and the page faults on first touch plus the
/// unmapping took about a fifth of a width-sweep solve (`perf`). Each
/// buffer is fully written before it is read, so the results do not depend
/// on what an earlier solve left in it. The memory stays with the thread
/// (the largest solve's size) until it exits.
#[derive(Default)]
struct Scratch {
    trips: Vec<Triplet<usize, usize, f64>>,
    pairs: Vec<(u32, f64)>,
    slots: Vec<usize>,
    l_values: Vec<f64>,
    mem: Option<MemBuffer>,
}

thread_local! {
    static SCRATCH: std::cell::Cell<Scratch> = std::cell::Cell::new(Scratch::default());
}

impl Scratch {
    /// This thread's buffers (empty ones if a solve on this thread holds
    /// them already).
    fn take() -> Scratch {
        SCRATCH.with(|c| c.take())
    }
    /// Return the buffers for the next solve on this thread.
    fn put_back(self) {
        SCRATCH.with(|c| c.set(self));
    }
}

/// Solve the SPD system `K u = rhs` given by the lower-triangle triplets of
/// `K` already in elimination order (`trips` index the permuted matrix
/// `P K P^T`, `order[k]` the unknown eliminated `k`-th; `rhs` and the
/// result are in the original numbering) with a sparse Cholesky
/// factorisation, sequentially (the result must not depend on the thread
/// count). Handing faer the permuted matrix with the identity ordering
/// spares it permuting the matrix in the symbolic analysis and again in
/// the numeric factorisation (a twentieth of a width-sweep solve); the
/// factor is the same, entry for entry.
fn solve_spd(
    n: usize,
    trips: &[Triplet<usize, usize, f64>],
    rhs: &[f64],
    order: &[usize],
    scratch: &mut Scratch,
) -> Result<Vec<f64>> {
    if n == 0 {
        return Ok(vec![]);
    }
    let err = |e: &dyn std::fmt::Debug| {
        ElectrostaticError::Solver(format!(
            "{e:?} (is every region connected to a fixed potential?)"
        ))
    };
    let mat = csc_from_triplets(n, trips, scratch);
    // faer's symbolic analysis reads the upper triangle: the pattern of
    // the transpose (sorted rows, by one counting pass).
    let upper = upper_pattern(&mat);
    let sym = factorize_symbolic_cholesky(
        upper.as_ref(),
        Side::Upper,
        // The matrix is already in nested-dissection order
        // (QuadMesh::dissection_order, floating conductors last): less fill
        // and much less ordering time than approximate minimum degree on
        // these meshes.
        SymmetricOrdering::Identity,
        // Supernodal: the separators of a 2-D mesh fill into dense blocks,
        // which the supernodal kernels factor with dense (BLAS-3 style)
        // updates.
        CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        },
    )
    .map_err(|e| err(&e))?;
    // faer sets every entry of L itself (it zeroes the storage first), so
    // the reused buffer's old contents do not matter.
    let l_values = &mut scratch.l_values;
    l_values.resize(sym.len_val(), 0.0);
    l_values.truncate(sym.len_val());
    let par = Par::Seq;
    let req = sym
        .factorize_numeric_llt_scratch::<f64>(par, Default::default())
        .or(sym.solve_in_place_scratch::<f64>(1, par));
    if !scratch
        .mem
        .as_mut()
        .is_some_and(|m| MemStack::new(m).can_hold(req))
    {
        scratch.mem = None;
    }
    let mem = scratch.mem.get_or_insert_with(|| MemBuffer::new(req));
    let llt = sym
        .factorize_numeric_llt(
            l_values,
            mat.as_ref(),
            Side::Lower,
            Default::default(),
            par,
            MemStack::new(mem),
            Default::default(),
        )
        .map_err(|e| err(&e))?;
    let mut b = Mat::<f64>::from_fn(n, 1, |k, _| rhs[order[k]]);
    llt.solve_in_place_with_conj(Conj::No, b.as_mut(), par, MemStack::new(mem));
    let mut u = vec![0.0; n];
    for (k, &r) in order.iter().enumerate() {
        u[r] = b[(k, 0)];
    }
    Ok(u)
}

/// The sparsity pattern of the transpose of a lower-triangle CSC matrix
/// (its upper triangle), rows sorted within each column.
fn upper_pattern(mat: &SparseColMat<usize, f64>) -> faer::sparse::SymbolicSparseColMat<usize> {
    let n = mat.ncols();
    let (cp, ri) = (mat.symbolic().col_ptr(), mat.symbolic().row_idx());
    let mut start = vec![0usize; n + 1];
    for &r in ri {
        start[r + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut next = start.clone();
    let mut rows = vec![0usize; ri.len()];
    for c in 0..n {
        for &r in &ri[cp[c]..cp[c + 1]] {
            rows[next[r]] = c;
            next[r] += 1;
        }
    }
    faer::sparse::SymbolicSparseColMat::new_checked(n, n, start, None, rows)
}

/// Compressed sparse columns from (row, column, value) triplets with
/// duplicates summed, in O(nnz): one stable counting sort by column that
/// moves (row, value) pairs into the column's slice, then in each column
/// the duplicates summed in their original order through a row -> slot map
/// (so the sums are the same, bit for bit, as with the former stable
/// insertion sort by row, which was about a twelfth of a width-sweep
/// solve). The rows of a column stay in order of first appearance
/// (unsorted): faer's numeric factorisation scatters them into the factor,
/// and the symbolic analysis gets the sorted [`upper_pattern`].
fn csc_from_triplets(
    n: usize,
    trips: &[Triplet<usize, usize, f64>],
    scratch: &mut Scratch,
) -> SparseColMat<usize, f64> {
    let m = trips.len();
    let mut start = vec![0usize; n + 1];
    for t in trips {
        start[t.col + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    // Every slot is written below before it is read.
    let buf = &mut scratch.pairs;
    buf.clear();
    buf.resize(m, (0, 0.0));
    {
        let mut next = start.clone();
        for t in trips {
            buf[next[t.col]] = (t.row as u32, t.val);
            next[t.col] += 1;
        }
    }
    // slot[row]: the entry of that row in the current column if it is at
    // or after the column's start (older values belong to earlier
    // columns), so the map needs no clearing between columns.
    let slot = &mut scratch.slots;
    slot.clear();
    slot.resize(n, usize::MAX);
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::with_capacity(m / 3);
    let mut vals: Vec<f64> = Vec::with_capacity(m / 3);
    col_ptr.push(0usize);
    for c in 0..n {
        let first = row_idx.len();
        for &(r, v) in &buf[start[c]..start[c + 1]] {
            let r = r as usize;
            let k = slot[r];
            if k != usize::MAX && k >= first {
                vals[k] += v;
            } else {
                slot[r] = row_idx.len();
                row_idx.push(r);
                vals.push(v);
            }
        }
        col_ptr.push(row_idx.len());
    }
    let sym =
        faer::sparse::SymbolicSparseColMat::new_unsorted_checked(n, n, col_ptr, None, row_idx);
    SparseColMat::new(sym, vals)
}

fn grad_at(p: &[[f64; 2]; 3], vals: &[f64; 6], l: [f64; 3]) -> [f64; 2] {
    let (g, _) = barycentric(p);
    let gr = p2_grads(&g, l);
    let mut out = [0.0; 2];
    for a in 0..6 {
        out[0] += vals[a] * gr[a][0];
        out[1] += vals[a] * gr[a][1];
    }
    out
}

/// P2 element stiffness `int eps grad N_a . grad N_b (r) dA` (without 2 pi).
fn element_stiffness(p: &[[f64; 2]; 3], eps: f64, axi: bool) -> [[f64; 6]; 6] {
    let (g, area) = barycentric(p);
    let mut k = [[0.0; 6]; 6];
    let rule: &[([f64; 3], f64)] = if axi { &QUAD_AXI } else { &QUAD_PLANAR };
    for (l, w) in rule {
        let gr = p2_grads(&g, *l);
        let r = if axi {
            l[0] * p[0][0] + l[1] * p[1][0] + l[2] * p[2][0]
        } else {
            1.0
        };
        let c = eps * w * area * r;
        for a in 0..6 {
            for b in a..6 {
                let v = c * (gr[a][0] * gr[b][0] + gr[a][1] * gr[b][1]);
                k[a][b] += v;
                if a != b {
                    k[b][a] += v;
                }
            }
        }
    }
    k
}

#[cfg(test)]
mod tests {
    use super::super::closed_form as cf;
    use super::*;
    use approx::assert_relative_eq;

    /// The CSC build sums duplicates exactly as a dense accumulation in
    /// triplet order does, keeps one entry per (row, column), and its
    /// upper pattern is the transpose; the reused scratch of a larger
    /// earlier call does not leak into a smaller one.
    #[test]
    fn csc_from_triplets_matches_a_dense_sum() {
        let mut scratch = Scratch::default();
        for n in [40usize, 7] {
            let mut trips = vec![];
            let mut dense = vec![vec![0.0f64; n]; n];
            // A deterministic scramble with many repeated positions.
            let mut s = 12345u64;
            for _ in 0..40 * n {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let (a, b) = ((s >> 33) as usize % n, (s >> 13) as usize % n);
                let v = ((s >> 40) as f64 / (1u64 << 24) as f64) - 0.3;
                let (r, c) = (a.max(b), a.min(b));
                trips.push(Triplet::new(r, c, v));
                dense[r][c] += v;
            }
            let m = csc_from_triplets(n, &trips, &mut scratch);
            let (cp, ri) = (m.symbolic().col_ptr(), m.symbolic().row_idx());
            let mut seen = vec![vec![false; n]; n];
            for c in 0..n {
                for k in cp[c]..cp[c + 1] {
                    let r = ri[k];
                    assert!(!seen[r][c], "duplicate entry ({r}, {c})");
                    seen[r][c] = true;
                    assert_eq!(m.val()[k], dense[r][c], "({r}, {c})");
                }
            }
            for r in 0..n {
                for c in 0..n {
                    assert_eq!(seen[r][c], dense[r][c] != 0.0 || seen[r][c]);
                }
            }
            let up = upper_pattern(&m);
            for c in 0..n {
                let rows = &up.row_idx()[up.col_ptr()[c]..up.col_ptr()[c + 1]];
                assert!(rows.windows(2).all(|w| w[0] < w[1]));
                for &r in rows {
                    assert!(seen[c][r], "upper ({r}, {c}) not in the lower pattern");
                }
            }
            assert_eq!(up.row_idx().len(), ri.len());
        }
    }

    fn plate(name: &str, y0: f64, y1: f64, x: f64, v: f64) -> Conductor {
        Conductor {
            name: name.into(),
            region: Rect::new(y0, y1, x, x),
            potential: Potential::Fixed(v),
        }
    }

    /// Plates spanning a Neumann box: the field is exactly piecewise linear,
    /// so P2 must reproduce the closed form to rounding.
    #[test]
    fn parallel_plates_with_and_without_slab() {
        let (w, gap, depth, v) = (0.01, 2e-3, 0.05, 300.0);
        for (slab, eps) in [(0.0, 1.0), (0.5e-3, 4.5)] {
            let mut lay = Layout {
                symmetry: Symmetry::Planar { depth },
                domain: Rect::new(0.0, w, 0.0, gap),
                background_eps_r: 1.0,
                dielectrics: vec![],
                conductors: vec![
                    plate("bottom", 0.0, w, 0.0, v),
                    plate("top", 0.0, w, gap, 0.0),
                ],
                boundaries: Boundaries::NEUMANN,
                motion: Some(Motion {
                    from: slab,
                    to: gap,
                }),
                mirror_factor: 1.0,
            };
            if slab > 0.0 {
                lay.dielectrics.push(Dielectric {
                    name: "slab".into(),
                    region: Rect::new(0.0, w, 0.0, slab),
                    eps_r: eps,
                });
            }
            let s = lay.solve(&MeshControls::new(2e-4, 2e-3, 1.5, 0)).unwrap();
            let area = w * depth;
            assert_relative_eq!(
                s.capacitance,
                cf::parallel_plate_capacitance(area, gap, slab, eps),
                max_relative = 1e-9
            );
            let f = cf::parallel_plate_force(area, gap, slab, eps, v);
            assert_relative_eq!(s.force_virtual_work.unwrap(), f, max_relative = 1e-9);
            assert_relative_eq!(s.force_maxwell.unwrap(), f, max_relative = 1e-9);
        }
    }

    fn coax(sub: u32) -> FieldSolution {
        let (a, b, h) = (1e-3, 5e-3, 2e-3);
        let lay = Layout {
            symmetry: Symmetry::Axisymmetric,
            domain: Rect::new(a, b, 0.0, h),
            background_eps_r: 2.0,
            dielectrics: vec![],
            conductors: vec![plate_r("inner", a, h, 10.0), plate_r("outer", b, h, 0.0)],
            boundaries: Boundaries::NEUMANN,
            motion: None,
            mirror_factor: 1.0,
        };
        lay.solve(&MeshControls::new(1e-3, 1e-3, 2.0, sub)).unwrap()
    }

    fn plate_r(name: &str, r: f64, h: f64, v: f64) -> Conductor {
        Conductor {
            name: name.into(),
            region: Rect::new(r, r, 0.0, h),
            potential: Potential::Fixed(v),
        }
    }

    /// Coaxial cylinders in the axisymmetric solver: C = 2 pi eps L / ln(b/a),
    /// and the P2 energy error falls as h^4 (smooth ln r solution), so each
    /// bisection divides it by about 16.
    #[test]
    fn coaxial_capacitance_and_convergence_order() {
        let exact = cf::coaxial_capacitance(1e-3, 5e-3, 2e-3, 2.0);
        let errs: Vec<f64> = (0..3)
            .map(|k| (coax(k).capacitance - exact).abs() / exact)
            .collect();
        assert!(errs[2] < 1e-5, "{errs:?}");
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(order > 3.5 && order < 4.5, "order {order}, errors {errs:?}");
        }
    }

    fn cps(eps_below: f64, sub: u32) -> f64 {
        // Half of the antisymmetric pair: strip from s/2 to s/2 + w at x = 0,
        // the plane y = 0 grounded by antisymmetry, box 2000 strip widths.
        let (w, s) = (2e-3, 1e-3);
        let big = 4.0;
        let mut lay = Layout {
            symmetry: Symmetry::Planar { depth: 1.0 },
            domain: Rect::new(0.0, big, -big, big),
            background_eps_r: 1.0,
            dielectrics: vec![],
            conductors: vec![plate("strip", 0.5 * s, 0.5 * s + w, 0.0, 0.5)],
            boundaries: Boundaries {
                y_min: Boundary::Grounded,
                ..Boundaries::NEUMANN
            },
            motion: None,
            mirror_factor: 2.0,
        };
        if eps_below != 1.0 {
            lay.dielectrics.push(Dielectric {
                name: "substrate".into(),
                region: Rect::new(0.0, big, -big, 0.0),
                eps_r: eps_below,
            });
        }
        let sol = lay.solve(&MeshControls::new(2e-5, 0.5, 1.4, sub)).unwrap();
        assert_relative_eq!(sol.voltage, 0.5);
        // Energy of the full pair at +-0.5 V = 1/2 C (1 V)^2.
        2.0 * sol.energy
    }

    /// Coplanar strips against the conformal-mapping closed form, in free
    /// space and on a half-space substrate (eps 4.5). The far field of the
    /// pair decays as a 2-D dipole, so the truncation error of the 2000-width
    /// Neumann box is below 1e-5; the tolerance 2e-3 covers discretisation
    /// of the edge singularities on this coarse mesh.
    #[test]
    fn coplanar_strips_conformal_mapping() {
        for eps in [1.0, 4.5] {
            let exact = cf::coplanar_strips_capacitance_per_length(2e-3, 1e-3, 1.0, eps);
            let c = cps(eps, 0);
            assert_relative_eq!(c, exact, max_relative = 2e-3);
        }
    }

    #[test]
    fn bad_layouts_are_errors() {
        let base = Layout {
            symmetry: Symmetry::Planar { depth: 1.0 },
            domain: Rect::new(0.0, 1.0, 0.0, 1.0),
            background_eps_r: 1.0,
            dielectrics: vec![],
            conductors: vec![
                plate("a", 0.1, 0.5, 0.0, 1.0),
                plate("b", 0.4, 0.9, 0.0, 0.0),
            ],
            boundaries: Boundaries::NEUMANN,
            motion: None,
            mirror_factor: 1.0,
        };
        let e = base.validate().unwrap_err();
        assert!(matches!(e, ElectrostaticError::Overlap { .. }), "{e}");
        let mut z = base.clone();
        z.conductors[1].region = Rect::new(0.6, 0.9, 0.0, 0.0);
        z.dielectrics.push(Dielectric {
            name: "substrate".into(),
            region: Rect::new(0.0, 1.0, 0.0, 0.5),
            eps_r: 0.0,
        });
        let e = z.validate().unwrap_err();
        assert!(e.to_string().contains("substrate.eps_r"), "{e}");
    }
}
