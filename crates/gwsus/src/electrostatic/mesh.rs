//! Graded tensor-product meshes for layered rectangular and axisymmetric
//! geometries.
//!
//! Along each axis the mesh has a node at every region boundary
//! ("breakpoint"), and element sizes grow geometrically away from the
//! singular points (the edges of conductors, where the field of a thin
//! electrode diverges as the inverse square root of the distance): the size
//! at distance `s` from the nearest singular point is
//! `min(max_size, min_size + (growth - 1) s)`, the continuum form of a
//! geometric progression of ratio `growth`. A box many actuator widths large
//! therefore costs only a logarithmic number of extra elements, which is what
//! makes the box-size study of thesis figs. A.3-A.4 cheap.
//!
//! `subdivide = k` splits every element of that base mesh into `2^k` equal
//! parts: nested refinement, used for convergence orders and Richardson
//! extrapolation.

use super::{invalid, positive, ElectrostaticError, Result};
use serde::Serialize;

/// Mesh controls (field-file table `[mesh]`, read by `model::field`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MeshControls {
    /// Element size at electrode edges, m.
    pub min_size: crate::units::Length,
    /// Largest element size, m.
    pub max_size: crate::units::Length,
    /// Geometric growth ratio of element sizes away from edges (> 1).
    pub growth: f64,
    /// Number of uniform bisections of the graded base mesh.
    pub subdivide: u32,
    /// At least this many elements across the gap layer (the field there
    /// sets the force and the Maxwell-stress cross-check); 0: no cap.
    pub gap_elements: u32,
}

/// The default of [`MeshControls::gap_elements`].
pub const DEFAULT_GAP_ELEMENTS: u32 = 6;

impl MeshControls {
    /// Controls from SI values.
    pub fn new(min_size: f64, max_size: f64, growth: f64, subdivide: u32) -> Self {
        MeshControls {
            min_size: crate::units::Length::new(min_size),
            max_size: crate::units::Length::new(max_size),
            growth,
            subdivide,
            gap_elements: DEFAULT_GAP_ELEMENTS,
        }
    }

    /// The same controls with another gap-layer element count (0: none).
    pub fn with_gap_elements(self, n: u32) -> Self {
        MeshControls {
            gap_elements: n,
            ..self
        }
    }

    /// The same controls with `extra` more bisections.
    pub fn refined(self, extra: u32) -> Self {
        MeshControls {
            subdivide: self.subdivide + extra,
            ..self
        }
    }

    /// Validate the controls themselves (not against a geometry).
    pub fn validate(&self) -> Result<()> {
        positive("mesh.min_size", self.min_size.si)?;
        positive("mesh.max_size", self.max_size.si)?;
        if self.max_size.si < self.min_size.si {
            return Err(invalid(
                "mesh.max_size",
                self.max_size.si,
                "must be >= mesh.min_size",
            ));
        }
        if !(self.growth.is_finite() && self.growth > 1.0 && self.growth <= 4.0) {
            return Err(invalid("mesh.growth", self.growth, "must be in (1, 4]"));
        }
        if self.subdivide > 8 {
            return Err(invalid("mesh.subdivide", self.subdivide, "must be <= 8"));
        }
        Ok(())
    }
}

/// Sort and merge breakpoints closer than `tol`.
pub(crate) fn unique_sorted(mut v: Vec<f64>, tol: f64) -> Vec<f64> {
    v.sort_by(|a, b| a.total_cmp(b));
    let mut out: Vec<f64> = Vec::with_capacity(v.len());
    for x in v {
        match out.last() {
            Some(&l) if (x - l).abs() <= tol => {}
            _ => out.push(x),
        }
    }
    out
}

/// Graded 1-D vertex positions over `breaks` (sorted, unique, at least 2),
/// refining towards `singular` points.
///
/// Returns [`ElectrostaticError::MeshTooCoarse`] (naming `axis_name`) if
/// `min_size` exceeds half the smallest interval between breakpoints.
pub fn graded_axis(
    breaks: &[f64],
    singular: &[f64],
    c: &MeshControls,
    axis_name: &str,
) -> Result<Vec<f64>> {
    graded_axis_with_cap(breaks, singular, c, axis_name, None)
}

/// [`graded_axis`] with a smaller largest size `cap.2` inside the interval
/// `cap.0..cap.1` (used for the gap layer, so that the field there, which
/// the force depends on, is resolved by at least a few elements).
pub fn graded_axis_with_cap(
    breaks: &[f64],
    singular: &[f64],
    c: &MeshControls,
    axis_name: &str,
    cap: Option<(f64, f64, f64)>,
) -> Result<Vec<f64>> {
    c.validate()?;
    if breaks.len() < 2 {
        return Err(invalid(
            axis_name,
            breaks.len(),
            "needs at least two breakpoints",
        ));
    }
    let (hmin, hmax, g) = (c.min_size.si, c.max_size.si, c.growth);
    let mut smallest = (f64::INFINITY, 0.0, 0.0);
    for w in breaks.windows(2) {
        let l = w[1] - w[0];
        if l < smallest.0 {
            smallest = (l, w[0], w[1]);
        }
    }
    if hmin > 0.5 * smallest.0 {
        return Err(ElectrostaticError::MeshTooCoarse {
            field: "mesh.min_size".into(),
            reason: format!(
                "{:.4} mm cannot resolve the {:.4} mm interval between {} = {:.4} mm and {:.4} mm; \
                 use mesh.min_size <= {:.4} mm",
                hmin * 1e3,
                smallest.0 * 1e3,
                axis_name,
                smallest.1 * 1e3,
                smallest.2 * 1e3,
                0.5 * smallest.0 * 1e3
            ),
        });
    }
    let mut nodes = vec![breaks[0]];
    for w in breaks.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = b - a;
        let hmax = match cap {
            Some((c0, c1, h)) if a >= c0 - 1e-12 * len && b <= c1 + 1e-12 * len => hmax.min(h),
            _ => hmax,
        };
        let size_at = |s: f64| {
            let dist = singular
                .iter()
                .map(|p| (s - p).abs())
                .fold(f64::INFINITY, f64::min);
            let dist = if dist.is_finite() { dist } else { 1e300 };
            (hmin + (g - 1.0) * dist).min(hmax)
        };
        let (mut sl, mut sr) = (size_at(a).min(len), size_at(b).min(len));
        let (mut left, mut right) = (Vec::new(), Vec::new());
        let mut total = 0.0;
        while total < len * (1.0 - 1e-12) {
            if sl <= sr {
                left.push(sl);
                total += sl;
                sl = (sl * g).min(hmax);
            } else {
                right.push(sr);
                total += sr;
                sr = (sr * g).min(hmax);
            }
        }
        let scale = len / total;
        let mut x = a;
        let sizes: Vec<f64> = left.into_iter().chain(right.into_iter().rev()).collect();
        let n = sizes.len();
        for (k, h) in sizes.into_iter().enumerate() {
            x += h * scale;
            nodes.push(if k + 1 == n { b } else { x });
        }
    }
    let parts = 1usize << c.subdivide;
    if parts > 1 {
        let mut fine = Vec::with_capacity((nodes.len() - 1) * parts + 1);
        fine.push(nodes[0]);
        for w in nodes.windows(2) {
            for k in 1..=parts {
                fine.push(w[0] + (w[1] - w[0]) * k as f64 / parts as f64);
            }
        }
        nodes = fine;
    }
    Ok(nodes)
}

/// The P2 node coordinates of a 1-D vertex list: vertices interleaved with
/// element midpoints (length `2 n - 1`).
pub fn p2_axis(vertices: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(2 * vertices.len() - 1);
    for w in vertices.windows(2) {
        out.push(w[0]);
        out.push(0.5 * (w[0] + w[1]));
    }
    out.push(*vertices.last().unwrap_or(&0.0));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grading_hits_breakpoints_and_grows_geometrically() {
        let c = MeshControls::new(1e-4, 1e-2, 1.5, 0);
        let v = graded_axis(&[0.0, 1e-3, 0.1], &[1e-3], &c, "y").unwrap();
        assert_eq!(v[0], 0.0);
        assert_eq!(*v.last().unwrap(), 0.1);
        assert!(v.contains(&1e-3));
        // Sizes next to the singular point are about min_size and never
        // larger than max_size; neighbouring ratios bounded by the growth.
        let h: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(h.iter().all(|&x| x > 0.0 && x <= 1e-2 * (1.0 + 1e-12)));
        let i = v.iter().position(|&x| x == 1e-3).unwrap();
        assert!(h[i] < 1.2e-4 && h[i - 1] < 1.2e-4, "{} {}", h[i], h[i - 1]);
        for w in h.windows(2) {
            let r = w[1] / w[0];
            assert!(r < 1.5 * 1.5 + 1e-9 && r > 1.0 / (1.5 * 1.5) - 1e-9, "{r}");
        }
        // Nested bisection.
        let f = graded_axis(&[0.0, 1e-3, 0.1], &[1e-3], &c.refined(1), "y").unwrap();
        assert_eq!(f.len(), 2 * v.len() - 1);
    }

    #[test]
    fn too_coarse_names_the_field() {
        let c = MeshControls::new(1e-3, 1e-2, 1.5, 0);
        let e = graded_axis(&[0.0, 1e-3, 0.1], &[1e-3], &c, "x").unwrap_err();
        assert!(matches!(e, ElectrostaticError::MeshTooCoarse { .. }));
        assert!(e.to_string().contains("mesh.min_size"), "{e}");
    }
}
