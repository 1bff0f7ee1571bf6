//! Electrode layouts as field problems: comb arrays in 2-D cross-section
//! and concentric rings in (r, x), with a substrate and a dielectric or
//! conducting test mass (thesis app. A, fig. A.1; sec. 6.3.1, fig. 6.6).
//!
//! Capacitance convention (stated once, used everywhere): the electrodes
//! alternate in polarity; the two interleaved sets are held at `+V/2` and
//! `-V/2`; a conducting test mass floats (zero net charge) and a dielectric
//! one is just a permittivity; the outer box is Neumann. The capacitance is
//! `C = 2 W / V^2` from the stored energy `W` (eq. A.1): the capacitance
//! *between the two electrode sets*, which is what an LCR meter across the
//! two sets measures. For a comb it is the 2-D value per unit length times
//! the electrode length (end fringing neglected, as in the thesis model).
//! For rings, [`RingSpec::quadrants`] divides the full axisymmetric value
//! into equal sectors (the radial cuts between quadrants are neglected).
//!
//! Force: the force on the test mass along +x (away from the electrodes) at
//! constant voltage, `F = dW/dd`, negative for attraction. Both the
//! virtual-work value and the Maxwell-stress cross-check are returned.

use super::fem::{
    Boundaries, Boundary, Conductor, Dielectric, FieldSolution, Layout, Motion, Potential, Rect,
    Symmetry,
};
use super::mesh::MeshControls;
use super::{invalid, positive, ElectrostaticError, Result};
use crate::units::{Length, Voltage};
use serde::Serialize;

/// A comb of parallel strip electrodes (thesis fig. A.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct CombSpec {
    /// Number of electrodes (alternating polarity), 2 to 10^5 (the mesh
    /// estimate bounds it further).
    pub count: usize,
    /// Electrode width a, m.
    pub width: Length,
    /// Gap b between neighbouring electrodes, m.
    pub gap: Length,
    /// Electrode length along z, m (the 2-D result is multiplied by it).
    pub length: Length,
    /// Electrode (copper) thickness, m; 0 for thin electrodes.
    pub thickness: Length,
}

/// Concentric ring electrodes of equal width and spacing (thesis fig. 6.6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct RingSpec {
    /// Inner diameter of the innermost ring, m.
    pub inner_diameter: Length,
    /// Radial width of each ring, m.
    pub width: Length,
    /// Radial gap between rings, m.
    pub gap: Length,
    /// Number of rings (alternating polarity), 2 to 10^5.
    pub count: usize,
    /// Number of equal sectors the rings are cut into (4 for the AIGO
    /// quadrants); capacitance and force are reported per sector.
    pub quadrants: usize,
    /// Electrode thickness, m; 0 for thin electrodes.
    pub thickness: Length,
}

/// The electrode layout (field-file table `[electrodes.comb]` or
/// `[electrodes.rings]`, read by `model::field`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Electrodes {
    /// A 2-D comb.
    Comb(CombSpec),
    /// Axisymmetric rings.
    Rings(RingSpec),
}

/// The substrate (PCB) under the electrodes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Substrate {
    /// Thickness, m.
    pub thickness: Length,
    /// Relative permittivity (FR4: 4.5 in app. A).
    pub eps_r: f64,
}

/// The test mass facing the electrodes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TestMass {
    /// Gap d from the electrode surface to the test-mass face, m.
    pub distance: Length,
    /// Thickness along x, m; absent: it fills the box beyond the face.
    pub thickness: Option<Length>,
    /// Lateral size: full width (comb) or diameter (rings), m; absent: it
    /// spans the whole box.
    pub width: Option<Length>,
    /// Relative permittivity of a dielectric test mass (sapphire 9.4).
    pub eps_r: Option<f64>,
    /// A conducting (floating) test mass instead of a dielectric one.
    pub conductor: bool,
}

/// The outer box (thesis fig. A.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct BoxSpec {
    /// The box is `size` actuator widths wide and high (comb: width
    /// `n a + (n - 1) b`; rings: the outer diameter), centred on the
    /// electrodes.
    pub size: f64,
    /// `true`: the box is a grounded shield; `false` (default): Neumann.
    pub grounded: bool,
}

impl Default for BoxSpec {
    fn default() -> Self {
        BoxSpec {
            size: 20.0,
            grounded: false,
        }
    }
}

/// A complete electrode field problem.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ElectrodeProblem {
    /// Potential difference between the two electrode sets, V.
    pub voltage: Voltage,
    /// Electrode layout.
    pub electrodes: Electrodes,
    /// Substrate, if any.
    pub substrate: Option<Substrate>,
    /// Test mass, if any.
    pub test_mass: Option<TestMass>,
    /// Outer box.
    #[serde(rename = "box")]
    pub box_: BoxSpec,
}

/// Capacitance and force of an electrode problem.
#[derive(Debug, Clone)]
pub struct ElectrodeResult {
    /// Capacitance between the two electrode sets (per sector for rings), F.
    pub capacitance: f64,
    /// Force on the test mass along +x by virtual work, N (per sector).
    pub force: Option<f64>,
    /// The same force from the Maxwell stress tensor, N.
    pub force_maxwell: Option<f64>,
    /// The raw solution (full-layout values).
    pub solution: FieldSolution,
}

impl ElectrodeProblem {
    /// Lateral extent of the actuator (comb width or ring outer diameter), m.
    pub fn actuator_width(&self) -> f64 {
        match self.electrodes {
            Electrodes::Comb(c) => c.count as f64 * c.width.si + (c.count as f64 - 1.0) * c.gap.si,
            Electrodes::Rings(r) => {
                r.inner_diameter.si
                    + 2.0 * (r.count as f64 * r.width.si + (r.count as f64 - 1.0) * r.gap.si)
            }
        }
    }

    fn sectors(&self) -> f64 {
        match self.electrodes {
            Electrodes::Comb(_) => 1.0,
            Electrodes::Rings(r) => r.quadrants as f64,
        }
    }

    /// Check the inputs, naming the field at fault.
    pub fn validate(&self) -> Result<()> {
        let v = self.voltage.si;
        if !(v.is_finite() && v != 0.0) {
            return Err(invalid("voltage", v, "must be finite and non-zero"));
        }
        let (count, a, b, t) = match self.electrodes {
            Electrodes::Comb(c) => {
                positive("electrodes.comb.length", c.length.si)?;
                (c.count, c.width.si, c.gap.si, c.thickness.si)
            }
            Electrodes::Rings(r) => {
                if r.inner_diameter.si < 0.0 || !r.inner_diameter.si.is_finite() {
                    return Err(invalid(
                        "electrodes.rings.inner_diameter",
                        r.inner_diameter.si,
                        "must be >= 0",
                    ));
                }
                if r.quadrants == 0 {
                    return Err(invalid("electrodes.rings.quadrants", 0, "must be >= 1"));
                }
                (r.count, r.width.si, r.gap.si, r.thickness.si)
            }
        };
        if count < 2 {
            return Err(invalid(
                &format!("{}.count", count_prefix(&self.electrodes)),
                count,
                "needs at least 2 electrodes (one of each polarity)",
            ));
        }
        positive(&format!("{}.width", count_prefix(&self.electrodes)), a)?;
        if !(b > 0.0) || !b.is_finite() {
            return Err(ElectrostaticError::Overlap {
                a: "electrode 1".into(),
                b: "electrode 2".into(),
                reason: format!(
                    "{}.gap = {b} m; neighbouring electrodes need a gap > 0",
                    count_prefix(&self.electrodes)
                ),
            });
        }
        if !(t >= 0.0 && t.is_finite()) {
            return Err(invalid(
                &format!("{}.thickness", count_prefix(&self.electrodes)),
                t,
                "must be >= 0",
            ));
        }
        if let Some(s) = self.substrate {
            positive("substrate.thickness", s.thickness.si)?;
            dielectric("substrate.eps_r", s.eps_r)?;
        }
        if let Some(m) = self.test_mass {
            if !(m.distance.si > 0.0) || !m.distance.si.is_finite() {
                return Err(invalid(
                    "test_mass.distance",
                    m.distance.si,
                    "the test mass touches the electrodes; the gap must be > 0",
                ));
            }
            if let Some(th) = m.thickness {
                positive("test_mass.thickness", th.si)?;
            }
            if let Some(w) = m.width {
                positive("test_mass.width", w.si)?;
            }
            match (m.conductor, m.eps_r) {
                (true, Some(_)) => {
                    return Err(invalid(
                        "test_mass.eps_r",
                        "given",
                        "a conducting test mass has no eps_r; remove one of the two",
                    ))
                }
                (false, None) => {
                    return Err(invalid(
                        "test_mass",
                        "no eps_r",
                        "give eps_r for a dielectric test mass, or conductor = true",
                    ))
                }
                (false, Some(e)) => {
                    dielectric("test_mass.eps_r", e)?;
                }
                _ => {}
            }
        }
        if !(self.box_.size.is_finite() && self.box_.size >= 1.5) {
            return Err(invalid(
                "box.size",
                self.box_.size,
                "must be >= 1.5 actuator widths",
            ));
        }
        Ok(())
    }

    /// The field layout, with the virtual motion of the test mass for the
    /// force. A comb uses half of its mirror-symmetric cross-section.
    pub fn layout(&self) -> Result<Layout> {
        self.validate()?;
        let v = self.voltage.si;
        let half_box = 0.5 * self.box_.size * self.actuator_width();
        let (symmetry, t_e, mut conductors, y_min, y_mirror, mirror) = match self.electrodes {
            Electrodes::Comb(c) => {
                let (a, b, n) = (c.width.si, c.gap.si, c.count);
                let w_a = self.actuator_width();
                let mut cs = vec![];
                for k in 0..n {
                    let y0 = -0.5 * w_a + k as f64 * (a + b);
                    let y1 = y0 + a;
                    if y1 <= 0.0 {
                        continue;
                    }
                    let pot = if k % 2 == 0 { 0.5 * v } else { -0.5 * v };
                    cs.push(Conductor {
                        name: format!("electrode {}", k + 1),
                        region: Rect::new(y0.max(0.0), y1, 0.0, c.thickness.si),
                        potential: Potential::Fixed(pot),
                    });
                }
                // Even count: odd symmetry about y = 0 (grounded plane);
                // odd count: even symmetry (Neumann).
                let ymin = if n % 2 == 0 {
                    Boundary::Grounded
                } else {
                    Boundary::Neumann
                };
                (
                    Symmetry::Planar { depth: c.length.si },
                    c.thickness.si,
                    cs,
                    0.0,
                    ymin,
                    2.0,
                )
            }
            Electrodes::Rings(r) => {
                let mut cs = vec![];
                for k in 0..r.count {
                    let r0 = 0.5 * r.inner_diameter.si + k as f64 * (r.width.si + r.gap.si);
                    let pot = if k % 2 == 0 { 0.5 * v } else { -0.5 * v };
                    cs.push(Conductor {
                        name: format!("ring {}", k + 1),
                        region: Rect::new(r0, r0 + r.width.si, 0.0, r.thickness.si),
                        potential: Potential::Fixed(pot),
                    });
                }
                (
                    Symmetry::Axisymmetric,
                    r.thickness.si,
                    cs,
                    0.0,
                    Boundary::Neumann,
                    1.0,
                )
            }
        };
        let domain = Rect::new(y_min, half_box, -half_box, half_box);
        let mut dielectrics = vec![];
        if let Some(s) = self.substrate {
            if s.thickness.si >= half_box {
                return Err(invalid(
                    "substrate.thickness",
                    s.thickness.si,
                    "must be smaller than the box; raise box.size",
                ));
            }
            dielectrics.push(Dielectric {
                name: "substrate".into(),
                region: Rect::new(y_min, half_box, -s.thickness.si, 0.0),
                eps_r: s.eps_r,
            });
        }
        let mut motion = None;
        if let Some(m) = self.test_mass {
            let face = t_e + m.distance.si;
            let top = m.thickness.map_or(half_box, |t| face + t.si);
            if top > half_box || face >= half_box {
                return Err(invalid(
                    "test_mass.thickness",
                    top - face,
                    "the test mass must fit in the box; raise box.size",
                ));
            }
            let outer = m.width.map_or(half_box, |w| 0.5 * w.si);
            if outer > half_box {
                return Err(invalid(
                    "test_mass.width",
                    2.0 * outer,
                    "the test mass must fit in the box; raise box.size",
                ));
            }
            let region = Rect::new(y_min, outer, face, top);
            if m.conductor {
                conductors.push(Conductor {
                    name: "test mass".into(),
                    region,
                    potential: Potential::Floating,
                });
            } else {
                dielectrics.push(Dielectric {
                    name: "test_mass".into(),
                    region,
                    eps_r: m.eps_r.unwrap_or(1.0),
                });
            }
            motion = Some(Motion {
                from: t_e,
                to: face,
            });
        }
        let side = if self.box_.grounded {
            Boundary::Grounded
        } else {
            Boundary::Neumann
        };
        Ok(Layout {
            symmetry,
            domain,
            background_eps_r: 1.0,
            dielectrics,
            conductors,
            boundaries: Boundaries {
                y_min: y_mirror,
                y_max: side,
                x_min: side,
                x_max: side,
            },
            motion,
            mirror_factor: mirror,
        })
    }

    /// A lower estimate of the mesh nodes `mesh` gives this problem, made
    /// from the inputs alone, before any geometry is built (issue 15 item
    /// 2): along the electrode axis the box's half-width in `max_size`
    /// elements plus, at each electrode edge, the graded run from
    /// `min_size` up to the electrode spacing (`log(spacing / min) /
    /// log(growth)` elements); across, the box in `max_size` elements plus
    /// one graded run; each axis doubled per `subdivide`; P2 nodes
    /// `(2 ny - 1)(2 nx - 1)`. The mesher makes at least this many, so a
    /// problem refused on the estimate would also be refused after meshing.
    pub fn estimated_mesh_nodes(&self, mesh: &MeshControls) -> f64 {
        let (count, a, b) = match self.electrodes {
            Electrodes::Comb(c) => (c.count as f64, c.width.si, c.gap.si),
            Electrodes::Rings(r) => (r.count as f64, r.width.si, r.gap.si),
        };
        let (hmin, hmax) = (mesh.min_size.si, mesh.max_size.si);
        let ln_g = mesh.growth.ln().max(1e-3);
        let run = |len: f64| ((len.min(hmax) / hmin).max(1.0)).ln() / ln_g;
        let half_box = 0.5 * self.box_.size * self.actuator_width();
        let scale = 2f64.powi(mesh.subdivide.min(30) as i32);
        let ny = (half_box / hmax + count * run(a.min(b))) * scale;
        let gap_layer = if self.test_mass.is_some() {
            mesh.gap_elements as f64
        } else {
            0.0
        };
        let nx = (2.0 * half_box / hmax + run(a.min(b)) + gap_layer) * scale;
        (2.0 * ny - 1.0).max(1.0) * (2.0 * nx - 1.0).max(1.0)
    }

    /// Check the mesh against the geometry (the gap and the electrode
    /// widths must each span at least two elements at the edge size), and
    /// refuse a mesh whose [estimate](Self::estimated_mesh_nodes) is over
    /// [`crate::electrostatic::fem::MAX_NODES`] before anything is built.
    pub fn check_mesh(&self, mesh: &MeshControls) -> Result<()> {
        mesh.validate()?;
        let est = self.estimated_mesh_nodes(mesh);
        let limit = crate::electrostatic::fem::MAX_NODES;
        if est.is_nan() || est > limit as f64 {
            let what = match self.electrodes {
                Electrodes::Comb(c) => format!("electrodes.comb.count = {}", c.count),
                Electrodes::Rings(r) => format!("electrodes.rings.count = {}", r.count),
            };
            return Err(ElectrostaticError::MeshEstimateTooLarge {
                estimate: est,
                limit,
                inputs: format!(
                    "{what}, box.size = {} actuator widths ({:.4e} m across), mesh.min_size = {:e} m, mesh.max_size = {:e} m, mesh.growth = {}, mesh.subdivide = {}",
                    self.box_.size,
                    self.box_.size * self.actuator_width(),
                    mesh.min_size.si,
                    mesh.max_size.si,
                    mesh.growth,
                    mesh.subdivide
                ),
            });
        }
        let h = mesh.min_size.si;
        let (a, b) = match self.electrodes {
            Electrodes::Comb(c) => (c.width.si, c.gap.si),
            Electrodes::Rings(r) => (r.width.si, r.gap.si),
        };
        let mut checks = vec![("electrode width", a), ("electrode gap", b)];
        if let Some(m) = self.test_mass {
            checks.push(("test_mass.distance", m.distance.si));
        }
        for (what, len) in checks {
            if h > 0.25 * len {
                return Err(ElectrostaticError::MeshTooCoarse {
                    field: "mesh.min_size".into(),
                    reason: format!(
                        "{:.4} mm cannot resolve the {what} of {:.4} mm; use mesh.min_size <= {:.4} mm",
                        h * 1e3,
                        len * 1e3,
                        0.25 * len * 1e3
                    ),
                });
            }
        }
        Ok(())
    }

    /// Solve for capacitance and force on the given mesh.
    pub fn solve(&self, mesh: &MeshControls) -> Result<ElectrodeResult> {
        self.validate()?;
        self.check_mesh(mesh)?;
        let lay = self.layout()?;
        let solution = lay.solve(mesh)?;
        let k = self.sectors();
        Ok(ElectrodeResult {
            capacitance: solution.capacitance / k,
            force: solution.force_virtual_work.map(|f| f / k),
            force_maxwell: solution.force_maxwell.map(|f| f / k),
            solution,
        })
    }

    /// [`Self::solve`], for studies, which only need the capacitance and
    /// force (the same solve: the potential map is kept, shared).
    pub fn solve_light(&self, mesh: &MeshControls) -> Result<ElectrodeResult> {
        self.solve(mesh)
    }

    /// A copy with another test-mass gap (error if there is no test mass).
    pub fn with_distance(&self, d: f64) -> Result<ElectrodeProblem> {
        let mut p = *self;
        let m = p
            .test_mass
            .as_mut()
            .ok_or_else(|| invalid("test_mass", "none", "needed for a distance sweep"))?;
        m.distance = Length::new(d);
        Ok(p)
    }
}

/// A relative permittivity of a dielectric: 1 (vacuum) to 1e5 (the
/// highest ceramics are about 1e4).
fn dielectric(field: &str, eps_r: f64) -> Result<f64> {
    if eps_r.is_finite() && (1.0..=1e5).contains(&eps_r) {
        Ok(eps_r)
    } else {
        Err(invalid(
            field,
            eps_r,
            "a relative permittivity must be 1 (vacuum) to 1e5",
        ))
    }
}

fn count_prefix(e: &Electrodes) -> &'static str {
    match e {
        Electrodes::Comb(_) => "electrodes.comb",
        Electrodes::Rings(_) => "electrodes.rings",
    }
}

/// Upper bound of the relative discretisation error of the capacitance from
/// the lower bound `est = |C(mesh) - C(refined)| / C(refined)`, the refined
/// mesh having a quarter of the edge size and half the growth excess.
///
/// The discrete energy is the minimum over the discrete space, so every
/// mesh over-estimates C: `C(refined) >= C`, and `est` is a lower bound of
/// the true error of `C(mesh)`. If the refined error is at most a quarter
/// of the coarse one (measured: 0.15-0.16 on the thesis comb and the AIGO
/// rings, test `error_estimate_brackets_the_true_error`), the true error is
/// at most `est / (1 - 1/4) = 4/3 est`.
pub fn error_bound(est: f64) -> f64 {
    est * 4.0 / 3.0
}

/// One point of the box-size study (thesis figs. A.3-A.4).
#[derive(Debug, Clone, Copy, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct BoxPoint {
    /// Box size in actuator widths.
    pub size: f64,
    /// Capacitance, F.
    pub capacitance_f: f64,
}

/// Check every box size of a [`box_size_study`] before the first solve
/// (inputs and the mesh estimate), so that a size that cannot be meshed is
/// refused at once, naming `study.box_sizes` and the size.
pub fn check_box_sizes(p: &ElectrodeProblem, mesh: &MeshControls, sizes: &[f64]) -> Result<()> {
    for &s in sizes {
        let mut q = *p;
        q.box_.size = s;
        q.validate()
            .and_then(|_| q.check_mesh(mesh))
            .map_err(|e| invalid("study.box_sizes", s, &e.to_string()))?;
    }
    Ok(())
}

/// Capacitance against box size (figs. A.3-A.4): the same problem solved in
/// boxes of `sizes` actuator widths. The solves are independent and run in
/// parallel (rayon); each is sequential, so the results do not depend on
/// the number of threads.
pub fn box_size_study(
    p: &ElectrodeProblem,
    mesh: &MeshControls,
    sizes: &[f64],
) -> Result<Vec<BoxPoint>> {
    use rayon::prelude::*;
    check_box_sizes(p, mesh, sizes)?;
    sizes.par_iter().map(|&s| box_point(p, mesh, s)).collect()
}

/// One point of a [`box_size_study`]: the problem in a box of `size`
/// actuator widths (not checked first: see [`check_box_sizes`]).
pub fn box_point(p: &ElectrodeProblem, mesh: &MeshControls, size: f64) -> Result<BoxPoint> {
    let mut q = *p;
    q.box_.size = size;
    Ok(BoxPoint {
        size,
        capacitance_f: q.solve_light(mesh)?.capacitance,
    })
}

/// The problem solved at each of `distances` (test-mass gaps, m), in
/// parallel (rayon; each solve is sequential, so the results do not depend
/// on the thread count), in the order given. The solutions carry no
/// potential map (see [`ElectrodeProblem::solve_light`]).
/// `progress` is called after each solve with (done, total).
pub fn distance_sweep(
    p: &ElectrodeProblem,
    mesh: &MeshControls,
    distances: &[f64],
    progress: impl Fn(usize, usize) + Sync,
) -> Result<Vec<ElectrodeResult>> {
    use rayon::prelude::*;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let total = distances.len();
    distances
        .par_iter()
        .map(|&d| {
            let r = p.with_distance(d)?.solve_light(mesh);
            progress(
                done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                total,
            );
            r
        })
        .collect()
}

/// One point of the electrode-width sweep (thesis fig. A.8).
#[derive(Debug, Clone, Copy, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct WidthPoint {
    /// Electrode width a = gap b, m.
    pub width_m: f64,
    /// Number of electrodes that fit the actuator width.
    pub count: usize,
    /// Test-mass distance, m.
    pub distance_m: f64,
    /// Force on the test mass along +x, N.
    pub force_n: f64,
    /// Capacitance, F.
    pub capacitance_f: f64,
}

/// The comb of one point of the electrode-width sweep (fig. A.8): width
/// `a` = gap, as many electrodes as fit `n a + (n - 1) a <= aperture` (at
/// least 2), the test mass at `d`, the box kept at the base comb's absolute
/// size and the edge mesh refined to a quarter of the smaller of `a` and
/// `d`. Returns the problem, its mesh and the electrode count.
pub fn width_point(
    p: &ElectrodeProblem,
    mesh: &MeshControls,
    aperture: f64,
    a: f64,
    d: f64,
) -> Result<(ElectrodeProblem, MeshControls, usize)> {
    let Electrodes::Comb(base) = p.electrodes else {
        return Err(invalid(
            "electrodes",
            "rings",
            "the width sweep is for combs",
        ));
    };
    positive("aperture", aperture)?;
    positive("width", a)?;
    if aperture / a > 1e5 {
        return Err(invalid(
            "width",
            a,
            &format!(
                "{:.3e} electrodes would fit the aperture of {aperture} m: at most 1e5",
                aperture / a
            ),
        ));
    }
    let n = (((aperture + a) / (2.0 * a)).floor() as usize).max(2);
    let mut q = p.with_distance(d)?;
    q.electrodes = Electrodes::Comb(CombSpec {
        count: n,
        width: Length::new(a),
        gap: Length::new(a),
        ..base
    });
    // Keep the box the same absolute size as for the base comb.
    q.box_.size = p.box_.size * p.actuator_width() / q.actuator_width();
    let mut m = *mesh;
    m.min_size = Length::new(mesh.min_size.si.min(0.25 * a.min(d)));
    Ok((q, m, n))
}

/// Check every point of a [`width_sweep`] before the first solve (inputs
/// and the mesh estimate), naming `study.width_sweep` and the entry.
pub fn check_width_sweep(
    p: &ElectrodeProblem,
    mesh: &MeshControls,
    aperture: f64,
    widths: &[f64],
    distances: &[f64],
) -> Result<()> {
    positive("study.width_sweep.aperture", aperture)?;
    for (j, &d) in distances.iter().enumerate() {
        for (i, &a) in widths.iter().enumerate() {
            width_point(p, mesh, aperture, a, d)
                .and_then(|(q, m, _)| q.validate().and_then(|_| q.check_mesh(&m)))
                .map_err(|e| {
                    invalid(
                        &format!("study.width_sweep (widths[{i}], distances[{j}])"),
                        format!("{a} m, {d} m"),
                        &e.to_string(),
                    )
                })?;
        }
    }
    Ok(())
}

/// Check every gap of a [`distance_sweep`] before the first solve,
/// naming `field` (`study.distances`) and the entry.
pub fn check_distances(
    p: &ElectrodeProblem,
    mesh: &MeshControls,
    distances: &[f64],
    field: &str,
) -> Result<()> {
    for (i, &d) in distances.iter().enumerate() {
        p.with_distance(d)
            .and_then(|q| q.validate().and_then(|_| q.check_mesh(mesh)))
            .map_err(|e| invalid(&format!("{field}[{i}]"), d, &e.to_string()))?;
    }
    Ok(())
}

/// Electrode-width sweep of fig. A.8: for each distance and each width `a`
/// (with `b = a`), the comb of [`width_point`]; the comb's length is kept.
/// `progress` is called after each solve with (done, total). The solves
/// run in parallel (rayon); each is sequential, so the results do not depend
/// on the number of threads.
pub fn width_sweep(
    p: &ElectrodeProblem,
    mesh: &MeshControls,
    aperture: f64,
    widths: &[f64],
    distances: &[f64],
    progress: impl Fn(usize, usize) + Sync,
) -> Result<Vec<WidthPoint>> {
    use rayon::prelude::*;
    check_width_sweep(p, mesh, aperture, widths, distances)?;
    let total = widths.len() * distances.len();
    let jobs: Vec<(f64, f64)> = distances
        .iter()
        .flat_map(|&d| widths.iter().map(move |&a| (d, a)))
        .collect();
    let done = std::sync::atomic::AtomicUsize::new(0);
    jobs.par_iter()
        .map(|&(d, a)| {
            let pt = width_sweep_point(p, mesh, aperture, a, d)?;
            progress(
                done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                total,
            );
            Ok(pt)
        })
        .collect()
}

/// One point of a [`width_sweep`]: the comb of [`width_point`] solved
/// (not checked first: see [`check_width_sweep`]).
pub fn width_sweep_point(
    p: &ElectrodeProblem,
    mesh: &MeshControls,
    aperture: f64,
    a: f64,
    d: f64,
) -> Result<WidthPoint> {
    let (q, m, n) = width_point(p, mesh, aperture, a, d)?;
    let r = q.solve_light(&m)?;
    Ok(WidthPoint {
        width_m: a,
        count: n,
        distance_m: d,
        force_n: r.force.unwrap_or(f64::NAN),
        capacitance_f: r.capacitance,
    })
}

/// The AIGO four-quadrant electrode plate of thesis sec. 6.3.1 (fig. 6.6),
/// as `examples/electrostatic/aigo_rings.toml`: one quadrant of 9 rings
/// 3 mm wide with 3 mm gaps from 60 mm diameter, on a 1.6 mm PCB (eps 4.5),
/// facing the floating aluminium dummy (150 mm x 60 mm) at `distance`,
/// 100 V, Neumann box of 10 widths.
pub fn aigo_ring_quadrant(distance: f64) -> ElectrodeProblem {
    ElectrodeProblem {
        voltage: Voltage::new(100.0),
        electrodes: Electrodes::Rings(RingSpec {
            inner_diameter: Length::new(60e-3),
            width: Length::new(3e-3),
            gap: Length::new(3e-3),
            count: 9,
            quadrants: 4,
            thickness: Length::new(0.0),
        }),
        substrate: Some(Substrate {
            thickness: Length::new(1.6e-3),
            eps_r: 4.5,
        }),
        test_mass: Some(TestMass {
            distance: Length::new(distance),
            thickness: Some(Length::new(60e-3)),
            width: Some(Length::new(150e-3)),
            eps_r: None,
            conductor: true,
        }),
        box_: BoxSpec {
            size: 10.0,
            grounded: false,
        },
    }
}

/// The thesis comb of app. A: 8 electrodes, a = b = 3 mm, 80 mm long, on a
/// 1 mm FR4 substrate (eps 4.5), facing a sapphire test mass (eps 9.4) at
/// `distance`, 100 V across the sets.
pub fn thesis_comb(distance: f64) -> ElectrodeProblem {
    ElectrodeProblem {
        voltage: Voltage::new(100.0),
        electrodes: Electrodes::Comb(CombSpec {
            count: 8,
            width: Length::new(3e-3),
            gap: Length::new(3e-3),
            length: Length::new(80e-3),
            thickness: Length::new(0.0),
        }),
        substrate: Some(Substrate {
            thickness: Length::new(1e-3),
            eps_r: 4.5,
        }),
        test_mass: Some(TestMass {
            distance: Length::new(distance),
            thickness: None,
            width: None,
            eps_r: Some(9.4),
            conductor: false,
        }),
        box_: BoxSpec::default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn coarse() -> MeshControls {
        MeshControls::new(3e-5, 0.1, 1.8, 0)
    }

    /// Energy force and Maxwell stress agree within 1 % (issue check) on a
    /// mesh with growth 1.5; they are independent evaluations of the field.
    #[test]
    fn comb_force_virtual_work_matches_maxwell_stress() {
        let p = thesis_comb(1e-3);
        let r = p.solve(&MeshControls::new(2e-5, 0.1, 1.5, 0)).unwrap();
        let (f, fm) = (r.force.unwrap(), r.force_maxwell.unwrap());
        assert!(f < 0.0, "attractive force expected, got {f}");
        assert_relative_eq!(f, fm, max_relative = 0.01);
    }

    /// The force from the energy derivative equals the finite difference of
    /// the energy between two separately meshed gaps (1 %: discretisation
    /// noise of two independent meshes divided by the 4 % gap change).
    #[test]
    fn comb_force_is_energy_derivative() {
        let m = MeshControls::new(2e-5, 0.1, 1.5, 0);
        let (d1, d2) = (0.98e-3, 1.02e-3);
        let w1 = thesis_comb(d1).solve(&m).unwrap().solution.energy;
        let w2 = thesis_comb(d2).solve(&m).unwrap().solution.energy;
        let f = thesis_comb(1e-3).solve(&m).unwrap().force.unwrap();
        assert_relative_eq!(f, (w2 - w1) / (d2 - d1), max_relative = 0.01);
    }

    /// Figs. A.3-A.4: a box a few actuator widths across truncates the
    /// fringe field; the result settles once the box is many widths large.
    #[test]
    fn box_must_be_many_actuator_widths() {
        let p = thesis_comb(1e-3);
        let pts = box_size_study(&p, &coarse(), &[1.5, 3.0, 20.0, 40.0]).unwrap();
        let c_inf = pts[3].capacitance_f;
        let err = |k: usize| (pts[k].capacitance_f - c_inf).abs() / c_inf;
        assert!(err(2) < 1e-3, "box 20: {}", err(2));
        assert!(err(0) > 10.0 * err(2) && err(0) > err(1), "{pts:?}");
    }

    /// Fig. A.8: at fixed aperture (70 mm) and a = b, the force peaks near
    /// an electrode width of twice the gap d. Accepted: the peak lies in
    /// [1.5 d, 3 d] (the integer electrode count makes the curve jagged).
    #[test]
    fn width_sweep_force_peaks_near_twice_the_gap() {
        let mut p = thesis_comb(1e-3);
        p.substrate = Some(Substrate {
            thickness: Length::new(1e-3),
            eps_r: 4.2,
        });
        if let Electrodes::Comb(ref mut c) = p.electrodes {
            c.length = Length::new(70e-3);
        }
        for d in [1e-3, 2e-3] {
            let widths: Vec<f64> = [0.5, 1.0, 1.5, 2.0, 2.25, 3.0, 4.0, 5.0]
                .iter()
                .map(|k| k * d)
                .collect();
            let pts = width_sweep(&p, &coarse(), 70e-3, &widths, &[d], |_, _| {}).unwrap();
            let best = pts
                .iter()
                .min_by(|a, b| a.force_n.total_cmp(&b.force_n))
                .unwrap();
            assert!(
                best.width_m >= 1.5 * d && best.width_m <= 3.0 * d,
                "d {d}: peak at {} ({pts:?})",
                best.width_m
            );
        }
    }

    /// The axisymmetric ring solver in the wide-ring limit: two rings of radius R
    /// much larger than their width and gap behave as coplanar strips of
    /// length 2 pi R (conformal mapping), within 0.5 %.
    #[test]
    fn wide_rings_tend_to_coplanar_strips() {
        let (w, s, r0) = (2e-3, 1e-3, 0.5);
        let p = ElectrodeProblem {
            voltage: Voltage::new(1.0),
            electrodes: Electrodes::Rings(RingSpec {
                inner_diameter: Length::new(2.0 * r0),
                width: Length::new(w),
                gap: Length::new(s),
                count: 2,
                quadrants: 1,
                thickness: Length::new(0.0),
            }),
            substrate: None,
            test_mass: None,
            box_: BoxSpec {
                size: 1.6,
                grounded: false,
            },
        };
        let c = p
            .solve(&MeshControls::new(2e-5, 0.05, 1.6, 0))
            .unwrap()
            .capacitance;
        let r_mid = r0 + w + 0.5 * s;
        let exact =
            super::super::closed_form::coplanar_strips_capacitance_per_length(w, s, 1.0, 1.0)
                * 2.0
                * std::f64::consts::PI
                * r_mid;
        assert_relative_eq!(c, exact, max_relative = 5e-3);
    }

    /// Axisymmetric rings facing a floating conducting disc: virtual work
    /// and Maxwell stress agree within 1 %, and the disc floats between
    /// the two electrode potentials (zero net charge).
    #[test]
    fn rings_with_floating_mass_force_cross_check() {
        let p = ElectrodeProblem {
            voltage: Voltage::new(100.0),
            electrodes: Electrodes::Rings(RingSpec {
                inner_diameter: Length::new(20e-3),
                width: Length::new(3e-3),
                gap: Length::new(3e-3),
                count: 3,
                quadrants: 4,
                thickness: Length::new(0.0),
            }),
            substrate: Some(Substrate {
                thickness: Length::new(1.6e-3),
                eps_r: 4.5,
            }),
            test_mass: Some(TestMass {
                distance: Length::new(2e-3),
                thickness: Some(Length::new(20e-3)),
                width: Some(Length::new(60e-3)),
                eps_r: None,
                conductor: true,
            }),
            box_: BoxSpec {
                size: 6.0,
                grounded: false,
            },
        };
        let r = p.solve(&MeshControls::new(2e-5, 0.05, 1.6, 0)).unwrap();
        let (f, fm) = (r.force.unwrap(), r.force_maxwell.unwrap());
        assert!(f < 0.0);
        assert_relative_eq!(f, fm, max_relative = 0.01);
        let vf = r.solution.floating_potentials[0];
        assert!(vf.abs() < 50.0, "{vf}");
    }

    #[test]
    fn bad_inputs_name_the_field() {
        let mut p = thesis_comb(0.0);
        let e = p.solve(&coarse()).unwrap_err().to_string();
        assert!(
            e.contains("test_mass.distance") && e.contains("touches"),
            "{e}"
        );
        p = thesis_comb(1e-3);
        if let Electrodes::Comb(ref mut c) = p.electrodes {
            c.gap = Length::new(0.0);
        }
        assert!(matches!(
            p.solve(&coarse()),
            Err(ElectrostaticError::Overlap { .. })
        ));
        p = thesis_comb(1e-3);
        p.substrate = Some(Substrate {
            thickness: Length::new(1e-3),
            eps_r: 0.0,
        });
        let e = p.solve(&coarse()).unwrap_err().to_string();
        assert!(e.contains("substrate.eps_r"), "{e}");
        p = thesis_comb(1e-3);
        let e = p
            .solve(&MeshControls::new(0.5e-3, 0.1, 1.8, 0))
            .unwrap_err();
        assert!(matches!(e, ElectrostaticError::MeshTooCoarse { .. }), "{e}");
        assert!(e.to_string().contains("mesh.min_size"), "{e}");
    }
}

#[cfg(test)]
mod skfem_tests {
    use super::*;
    use approx::assert_relative_eq;

    /// scikit-fem 12.0.2, P2 on the same graded tensor mesh of the thesis
    /// comb (validation/electrostatic/skfem_comb.py, stored in
    /// skfem_comb.json). Same discrete problem, independent assembly and
    /// solver: agreement to 1e-9.
    #[test]
    fn comb_matches_scikit_fem_on_the_same_mesh() {
        // The tensor-product mesh (no local refinement) scikit-fem was run
        // on: checks the assembly, constraints and energy of the solver.
        let p = thesis_comb(1e-3);
        let lay = p.layout().unwrap();
        let (yv, xv) = lay
            .mesh_axes(&MeshControls::new(1e-4, 0.1, 2.0, 0))
            .unwrap();
        let c = lay.solve_on(&yv, &xv).unwrap().capacitance;
        assert_relative_eq!(c, 1.2737010484051012e-11, max_relative = 1e-9);
    }

    /// Against scikit-fem's finest solution (5e-7 m edge size, growth 1.15;
    /// its own error is about 2e-5): the default mesh of `gwsus field` is
    /// within the 0.1 % the benchmark claims.
    #[test]
    fn default_mesh_is_within_a_tenth_of_a_percent() {
        let c = thesis_comb(1e-3)
            .solve(&MeshControls::new(5e-6, 0.1, 2.0, 0))
            .unwrap()
            .capacitance;
        assert_relative_eq!(c, 1.267614385884173e-11, max_relative = 1e-3);
    }

    /// The mesh of the `comb_lean_mesh_0p09_percent` benchmark is within
    /// 0.1 % of scikit-fem's finest solution (and of gwsus's own
    /// 2-million-unknown 12.67589 pF).
    #[test]
    fn lean_benchmark_mesh_is_within_a_tenth_of_a_percent() {
        let r = thesis_comb(1e-3)
            .solve(&MeshControls::new(1e-5, 0.3, 2.0, 0).with_gap_elements(0))
            .unwrap();
        assert_relative_eq!(r.capacitance, 1.267614385884173e-11, max_relative = 1e-3);
        assert_relative_eq!(r.capacitance, 1.267589e-11, max_relative = 1e-3);
        assert!(r.solution.dofs < 17_000, "{}", r.solution.dofs);
    }

    /// Thesis app. A: the measured 25.9 pF of "8 electrodes" at 1 mm. The
    /// thesis's 2-D model was within about 6 % of it (and within 10 % over
    /// fig. A.5); read as 8 strips per polarity (16 in all) the between-set
    /// capacitance is within that, read as 8 strips it is half.
    #[test]
    fn measured_comb_capacitance_needs_8_per_polarity() {
        let m = MeshControls::new(1e-4, 0.1, 2.0, 0);
        let mut p = thesis_comb(1e-3);
        let c8 = p.solve(&m).unwrap().capacitance;
        if let Electrodes::Comb(c) = &mut p.electrodes {
            c.count = 16;
        }
        let c16 = p.solve(&m).unwrap().capacitance;
        let measured = 25.9e-12;
        assert!((c16 - measured).abs() < 0.06 * measured, "{c16}");
        assert!((c8 - measured).abs() > 0.4 * measured, "{c8}");
    }
}

#[cfg(test)]
mod reference_tests {
    use super::*;

    fn aigo_quadrant() -> ElectrodeProblem {
        aigo_ring_quadrant(3e-3)
    }

    // Reference values, produced once by `cargo run --release -p gwsus
    // --example field_reference` (branch field-speed, the commit that adds
    // this test): the locally refined mesh at min_size 0.25 um, growth 1.3
    // (comb 154 916 unknowns, rings 227 306). Independent cross-checks:
    // comb C: scikit-fem's finest 12.676144 pF (8e-6 away) and the former
    // tensor-product solver's 2.1-million-unknown 12.67589 pF (1.2e-5);
    // rings: the tensor-product mesh (`Layout::solve_on`, the discretisation
    // before local refinement) at 1.25 um, growth 1.5, 261 446 unknowns:
    // C 15.09539 pF (4e-6), F -1.4797498e-6 N (3e-5). The finer of those
    // sequences moves by < 1e-5, so these are good to about 1e-5.
    const COMB_C: f64 = 12.676043e-12;
    const COMB_F: f64 = -1.4938473e-5;
    const RING_C: f64 = 15.095328e-12;
    const RING_F: f64 = -1.4797911e-6;

    fn default_mesh() -> MeshControls {
        MeshControls::new(5e-6, 0.1, 2.0, 0)
    }

    /// The `gwsus field` default mesh (also the mesh of the example files):
    /// capacitance and force within the 0.1 % the CLI claims, on the comb
    /// and on the rings.
    #[test]
    fn default_mesh_is_within_a_tenth_of_a_percent_of_the_references() {
        for (p, c_ref, f_ref) in [
            (thesis_comb(1e-3), COMB_C, COMB_F),
            (aigo_quadrant(), RING_C, RING_F),
        ] {
            let r = p.solve(&default_mesh()).unwrap();
            let ec = (r.capacitance - c_ref).abs() / c_ref;
            let ef = (r.force.unwrap() - f_ref).abs() / f_ref.abs();
            assert!(ec < 1e-3 && ef < 1e-3, "C error {ec:.2e}, F error {ef:.2e}");
            // The Maxwell stress is the independent check of the force.
            assert!(
                (r.force_maxwell.unwrap() - f_ref).abs() < 1e-2 * f_ref.abs(),
                "{r:?}"
            );
        }
    }

    /// The a-posteriori estimate of `gwsus field` (default mesh against the
    /// refined one: edge / 4, growth 1.5) brackets the true error: it is a
    /// lower bound (every mesh over-estimates C) and [`error_bound`] an
    /// upper one.
    #[test]
    fn error_estimate_brackets_the_true_error() {
        for (p, c_ref) in [(thesis_comb(1e-3), COMB_C), (aigo_quadrant(), RING_C)] {
            let c = p.solve(&default_mesh()).unwrap().capacitance;
            let fine = p
                .solve(&MeshControls::new(1.25e-6, 0.1, 1.5, 0))
                .unwrap()
                .capacitance;
            let est = (c - fine).abs() / fine;
            let truth = (c - c_ref) / c_ref;
            assert!(c > fine && fine > c_ref, "{c} {fine} {c_ref}");
            assert!(
                est <= truth && truth <= error_bound(est),
                "estimate {est:.3e}, true {truth:.3e}, bound {:.3e}",
                error_bound(est)
            );
        }
    }

    /// Local refinement: the ring quadrant needs well under half the
    /// unknowns of the tensor-product mesh with the same controls (85 524)
    /// for the same edge size.
    #[test]
    fn local_refinement_saves_unknowns_on_the_rings() {
        let r = aigo_quadrant().solve(&default_mesh()).unwrap();
        assert!(r.solution.dofs < 42_000, "{}", r.solution.dofs);
        let lay = aigo_quadrant().layout().unwrap();
        let (yv, xv) = lay.mesh_axes(&default_mesh()).unwrap();
        let tensor_nodes = (2 * yv.len() - 1) * (2 * xv.len() - 1);
        assert!(tensor_nodes > 2 * r.solution.dofs, "{tensor_nodes}");
    }
}
