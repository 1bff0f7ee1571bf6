//! The field-problem file (TOML) of `gwsus field`, see
//! `docs/electrostatic.md`: an electrode layout (comb or rings), the
//! potential difference, the test mass, the outer box, the mesh and the
//! optional studies of thesis app. A (box size, distance, electrode width).
//!
//! ```toml
//! name = "thesis app. A comb, sapphire at 1 mm"
//! voltage = "100 V"
//! [electrodes.comb]
//! count = 8
//! width = "3 mm"
//! gap = "3 mm"
//! length = "80 mm"
//! [substrate]
//! thickness = "1 mm"
//! eps_r = 4.5
//! [test_mass]
//! distance = "1 mm"
//! eps_r = 9.4
//! [study]
//! distances = ["0.5 mm", "1 mm", "2 mm"]
//! ```
//!
//! [`FieldFile::evaluate`] runs what the file asks for and returns a typed
//! [`FieldReport`]; the CLI only prints it.

use crate::electrostatic::geometry::{
    box_point, check_box_sizes, check_distances, check_width_sweep, error_bound, width_sweep_point,
    BoxPoint, BoxSpec, CombSpec, ElectrodeProblem, ElectrodeResult, Electrodes, RingSpec,
    Substrate, TestMass, WidthPoint,
};
use crate::electrostatic::mesh::{MeshControls, DEFAULT_GAP_ELEMENTS};
use crate::electrostatic::ElectrostaticError;
use crate::units::{Length, Voltage};
use serde::{Deserialize, Serialize};

/// Errors of a field file: the TOML reader's (with line and field) or the
/// field solver's (naming the field at fault).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FieldFileError {
    /// The file does not parse.
    #[error("{0}")]
    Parse(#[from] toml::de::Error),
    /// The problem is invalid or the solve failed.
    #[error("{0}")]
    Solve(#[from] ElectrostaticError),
}

/// Optional studies in a field file (`[study]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Studies {
    /// Box sizes (actuator widths) for the study of figs. A.3-A.4.
    pub box_sizes: Option<Vec<f64>>,
    /// Gaps for a capacitance/force-vs-distance table (fig. A.5).
    pub distances: Option<Vec<Length>>,
    /// Electrode-width sweep of fig. A.8.
    pub width_sweep: Option<WidthSweepSpec>,
}

/// The electrode-width sweep of fig. A.8 (`[study.width_sweep]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WidthSweepSpec {
    /// Total comb width kept fixed, m.
    pub aperture: Length,
    /// Electrode widths (gap = width), m.
    pub widths: Vec<Length>,
    /// Test-mass distances, m.
    pub distances: Vec<Length>,
}

/// `[electrodes.comb]`: a comb of parallel strip electrodes (thesis
/// fig. A.1), [`CombSpec`].
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct CombSpec")]
pub struct CombTable {
    /// Number of electrodes (alternating polarity), 2 to 10^5.
    #[serde(deserialize_with = "crate::model::de::count::range::<2, 100000, _>")]
    pub count: usize,
    /// Electrode width a.
    pub width: Length,
    /// Gap b between neighbouring electrodes.
    pub gap: Length,
    /// Electrode length along z.
    pub length: Length,
    /// Electrode thickness (default 0: thin electrodes).
    #[serde(default = "zero_length")]
    pub thickness: Length,
}

fn zero_length() -> Length {
    Length::new(0.0)
}

/// `[electrodes.rings]`: concentric ring electrodes of equal width and
/// spacing (thesis fig. 6.6), [`RingSpec`].
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct RingSpec")]
pub struct RingsTable {
    /// Inner diameter of the innermost ring.
    pub inner_diameter: Length,
    /// Radial width of each ring.
    pub width: Length,
    /// Radial gap between rings.
    pub gap: Length,
    /// Number of rings (alternating polarity), 2 to 10^5.
    #[serde(deserialize_with = "crate::model::de::count::range::<2, 100000, _>")]
    pub count: usize,
    /// Number of equal sectors the rings are cut into (default 1), 1 to 360.
    #[serde(
        default = "one",
        deserialize_with = "crate::model::de::count::range::<1, 360, _>"
    )]
    pub quadrants: usize,
    /// Electrode thickness (default 0: thin electrodes).
    #[serde(default = "zero_length")]
    pub thickness: Length,
}

fn one() -> usize {
    1
}

/// `[electrodes.comb]` or `[electrodes.rings]` ([`Electrodes`]).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", expecting = "enum Electrodes")]
pub enum ElectrodesTable {
    /// A 2-D comb.
    Comb(CombTable),
    /// Axisymmetric rings.
    Rings(RingsTable),
}

impl From<ElectrodesTable> for Electrodes {
    fn from(t: ElectrodesTable) -> Electrodes {
        match t {
            ElectrodesTable::Comb(c) => Electrodes::Comb(CombSpec {
                count: c.count,
                width: c.width,
                gap: c.gap,
                length: c.length,
                thickness: c.thickness,
            }),
            ElectrodesTable::Rings(r) => Electrodes::Rings(RingSpec {
                inner_diameter: r.inner_diameter,
                width: r.width,
                gap: r.gap,
                count: r.count,
                quadrants: r.quadrants,
                thickness: r.thickness,
            }),
        }
    }
}

/// `[substrate]`: the substrate (PCB) under the electrodes ([`Substrate`]).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct Substrate")]
pub struct SubstrateTable {
    /// Thickness.
    pub thickness: Length,
    /// Relative permittivity (FR4: 4.5 in app. A).
    pub eps_r: f64,
}

impl From<SubstrateTable> for Substrate {
    fn from(t: SubstrateTable) -> Substrate {
        Substrate {
            thickness: t.thickness,
            eps_r: t.eps_r,
        }
    }
}

/// `[test_mass]`: the test mass facing the electrodes ([`TestMass`]).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct TestMass")]
pub struct TestMassTable {
    /// Gap d from the electrode surface to the test-mass face.
    pub distance: Length,
    /// Thickness along x; absent: it fills the box beyond the face.
    pub thickness: Option<Length>,
    /// Full width (comb) or diameter (rings); absent: the whole box.
    pub width: Option<Length>,
    /// Relative permittivity of a dielectric test mass (sapphire 9.4).
    pub eps_r: Option<f64>,
    /// A conducting (floating) test mass instead of a dielectric one
    /// (default false).
    #[serde(default)]
    pub conductor: bool,
}

impl From<TestMassTable> for TestMass {
    fn from(t: TestMassTable) -> TestMass {
        TestMass {
            distance: t.distance,
            thickness: t.thickness,
            width: t.width,
            eps_r: t.eps_r,
            conductor: t.conductor,
        }
    }
}

/// `[box]`: the outer box (thesis fig. A.3), [`BoxSpec`]; absent: 20
/// actuator widths, Neumann.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct BoxSpec")]
pub struct BoxTable {
    /// The box is `size` actuator widths wide and high.
    pub size: f64,
    /// `true`: a grounded shield; `false` (default): Neumann.
    #[serde(default)]
    pub grounded: bool,
}

impl Default for BoxTable {
    fn default() -> Self {
        let b = BoxSpec::default();
        BoxTable {
            size: b.size,
            grounded: b.grounded,
        }
    }
}

impl From<BoxTable> for BoxSpec {
    fn from(t: BoxTable) -> BoxSpec {
        BoxSpec {
            size: t.size,
            grounded: t.grounded,
        }
    }
}

/// `[mesh]`: the mesh controls ([`MeshControls`]).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct MeshControls")]
pub struct MeshTable {
    /// Element size at electrode edges.
    pub min_size: Length,
    /// Largest element size.
    pub max_size: Length,
    /// Geometric growth ratio of element sizes away from edges (> 1).
    pub growth: f64,
    /// Number of uniform bisections of the graded base mesh (default 0).
    #[serde(default)]
    pub subdivide: u32,
    /// At least this many elements across the gap layer (default
    /// [`DEFAULT_GAP_ELEMENTS`]); 0: no cap.
    #[serde(default = "gap_elements")]
    pub gap_elements: u32,
}

fn gap_elements() -> u32 {
    DEFAULT_GAP_ELEMENTS
}

impl From<MeshTable> for MeshControls {
    fn from(t: MeshTable) -> MeshControls {
        MeshControls {
            min_size: t.min_size,
            max_size: t.max_size,
            growth: t.growth,
            subdivide: t.subdivide,
            gap_elements: t.gap_elements,
        }
    }
}

/// A field problem file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldFile {
    /// Name of the problem.
    pub name: Option<String>,
    /// Potential difference between the two electrode sets.
    pub voltage: Voltage,
    /// `[electrodes.comb]` or `[electrodes.rings]`.
    pub electrodes: ElectrodesTable,
    /// Substrate.
    pub substrate: Option<SubstrateTable>,
    /// Test mass.
    pub test_mass: Option<TestMassTable>,
    /// Outer box.
    #[serde(rename = "box", default)]
    pub box_: BoxTable,
    /// Mesh controls (default [`default_mesh`]).
    pub mesh: Option<MeshTable>,
    /// Relative tolerance for `converged` (default 1e-3).
    pub tolerance: Option<f64>,
    /// Optional studies.
    pub study: Option<Studies>,
}

/// Default mesh: 0.1 % on the thesis comb (see docs/performance.md).
pub fn default_mesh() -> MeshControls {
    MeshControls::new(5e-6, 0.1, 2.0, 0)
}

/// The refined mesh used to estimate the discretisation error: edge size
/// / 4 and growth halved towards 1.
pub fn refined_mesh(m: &MeshControls) -> MeshControls {
    MeshControls::new(
        m.min_size.si / 4.0,
        m.max_size.si,
        1.0 + 0.5 * (m.growth - 1.0),
        m.subdivide,
    )
    .with_gap_elements(m.gap_elements)
}

/// The most field solves one file may ask for (base, refined and every
/// study point): beyond this a typo (a 10 000-entry list) would run for
/// hours; a bigger study is split over several files.
pub const MAX_SOLVES: usize = 10_000;

/// What the capacitance of a report means (printed with it).
pub const CAPACITANCE_DEFINITION: &str = "C = 2W/V^2 between the two alternating electrode sets held at +-V/2, test mass floating (conductor) or dielectric, Neumann box; 2-D: per unit length times electrode length; rings: per quadrant";

/// One point of the distance study (fig. A.5).
#[derive(Debug, Clone, Copy, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct DistancePoint {
    /// Test-mass distance, m.
    pub distance_m: f64,
    /// Capacitance, F.
    pub capacitance_f: f64,
    /// Force on the test mass along +x (away from the electrodes), N.
    pub force_n: f64,
    /// dC/dx = 2 F / V^2, F/m.
    pub dcdx_f_per_m: f64,
}

/// The result of a field file: base and refined solves, the error
/// estimate and the studies the file asked for. The JSON of `gwsus field`
/// is this struct (keys stable, docs/conventions.md).
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct FieldReport {
    /// The file's name (or the caller's fallback).
    pub name: String,
    /// Capacitance on the file's mesh, F.
    pub capacitance_f: f64,
    /// Force on the test mass along +x from the energy derivative, N.
    pub force_n: Option<f64>,
    /// The same force from the Maxwell stress, N.
    pub force_maxwell_n: Option<f64>,
    /// Potential difference, V.
    pub voltage_v: f64,
    /// Unknowns of the base solve.
    pub dofs: usize,
    /// P2 triangles of the base solve.
    pub elements: usize,
    /// Whether the error bound is within the tolerance.
    pub converged: bool,
    /// |C - C_refined| / C_refined.
    pub estimated_rel_error: f64,
    /// The bound on the error of the base solve from the estimate.
    pub rel_error_bound: f64,
    /// The tolerance `converged` compares with.
    pub tolerance: f64,
    /// Capacitance on the refined mesh, F.
    pub capacitance_refined_f: f64,
    /// [`CAPACITANCE_DEFINITION`].
    pub capacitance_definition: &'static str,
    /// The box-size study (figs. A.3-A.4).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub box_study: Option<Vec<BoxPoint>>,
    /// The distance study (fig. A.5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distance_sweep: Option<Vec<DistancePoint>>,
    /// The electrode-width study (fig. A.8).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub width_sweep: Option<Vec<WidthPoint>>,
}

/// A field report with the base solve (mesh and potential, for plots).
#[derive(Debug, Clone)]
pub struct FieldRun {
    /// The numbers.
    pub report: FieldReport,
    /// The base solve.
    pub base: ElectrodeResult,
}

impl FieldFile {
    /// Parse a field file.
    pub fn parse(text: &str) -> Result<Self, FieldFileError> {
        Ok(toml::from_str(text)?)
    }

    /// The electrode problem.
    pub fn problem(&self) -> ElectrodeProblem {
        ElectrodeProblem {
            voltage: self.voltage,
            electrodes: self.electrodes.into(),
            substrate: self.substrate.map(Substrate::from),
            test_mass: self.test_mass.map(TestMass::from),
            box_: self.box_.into(),
        }
    }

    /// The mesh of the base solve.
    pub fn mesh(&self) -> MeshControls {
        self.mesh.map_or_else(default_mesh, MeshControls::from)
    }

    /// The number of solves [`FieldFile::evaluate`] does (base, refined
    /// and every study point), for a progress bar.
    pub fn solve_count(&self) -> usize {
        let st = self.study.as_ref();
        let n_box = st.and_then(|s| s.box_sizes.as_ref()).map_or(0, |v| v.len());
        let n_dist = st.and_then(|s| s.distances.as_ref()).map_or(0, |v| v.len());
        let n_width = st
            .and_then(|s| s.width_sweep.as_ref())
            .map_or(0, |w| w.widths.len() * w.distances.len());
        2 + n_box + n_dist + n_width
    }

    /// Check the problem and the size of every mesh the file implies
    /// (the refined mesh and each box size of the study) before any solve
    /// (issue 15 item 2).
    pub fn check(&self) -> Result<(), FieldFileError> {
        let problem = self.problem();
        let mesh = self.mesh();
        problem.validate()?;
        problem.check_mesh(&refined_mesh(&mesh))?;
        if let Some(tol) = self.tolerance {
            if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
                return Err(crate::electrostatic::invalid(
                    "tolerance",
                    tol,
                    "a relative tolerance must be in (0, 1), e.g. 1e-3",
                )
                .into());
            }
        }
        let n = self.solve_count();
        if n > MAX_SOLVES {
            return Err(crate::electrostatic::invalid(
                "study",
                n,
                &format!(
                    "the studies ask for {n} field solves: at most {MAX_SOLVES}; split the study over several files"
                ),
            )
            .into());
        }
        if let Some(st) = &self.study {
            if let Some(sizes) = &st.box_sizes {
                check_box_sizes(&problem, &mesh, sizes)?;
            }
            if let Some(ds) = &st.distances {
                let ds: Vec<f64> = ds.iter().map(|d| d.si).collect();
                check_distances(&problem, &mesh, &ds, "study.distances")?;
            }
            if let Some(ws) = &st.width_sweep {
                let w: Vec<f64> = ws.widths.iter().map(|w| w.si).collect();
                let ds: Vec<f64> = ws.distances.iter().map(|w| w.si).collect();
                check_width_sweep(&problem, &mesh, ws.aperture.si, &w, &ds)?;
            }
        }
        Ok(())
    }

    /// Solve everything the file asks for: the base and refined solves
    /// (their difference is the error estimate), then the studies.
    /// Independent solves run in parallel, each sequentially, so the
    /// numbers do not depend on the thread count. `progress(n)` is called
    /// as each group of `n` solves completes; `name` is used when the file
    /// has none.
    ///
    /// ```
    /// use gwsus::model::field::FieldFile;
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/electrostatic/thesis_comb.toml");
    /// let mut file = FieldFile::parse(&std::fs::read_to_string(path)?)?;
    /// file.study = None; // the base and refined solves only
    /// let run = file.evaluate("comb", &|_| ())?;
    /// // thesis app. A: 8 electrodes, 3 mm, sapphire at 1 mm, ~12.7 pF
    /// assert!((run.report.capacitance_f * 1e12 - 12.68).abs() < 0.05);
    /// assert!(run.report.converged);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn evaluate(
        &self,
        name: &str,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<FieldRun, FieldFileError> {
        self.check()?;
        let problem = self.problem();
        let mesh = self.mesh();
        let tol = self.tolerance.unwrap_or(1e-3);
        // Every solve of the file (base, refined, each study point) in one
        // parallel job list, the largest (the refined mesh) first: with
        // the base and refined solves joined before the studies, the
        // refined solve alone set the wall time of that first stage while
        // the other core idled. Each solve is sequential and its result
        // lands in its own slot, so the numbers do not depend on the
        // thread count or the scheduling; the first error in job order is
        // returned.
        enum Job {
            Refined,
            Base,
            Box(f64),
            Distance(f64),
            Width(f64, f64),
        }
        enum Solved {
            Result(Box<ElectrodeResult>),
            Box(BoxPoint),
            Width(WidthPoint),
        }
        let st = self.study.as_ref();
        // The file's own gap is the base solve: not solved again.
        let base_d = problem.test_mass.map(|m| m.distance.si);
        let mut jobs = vec![Job::Refined, Job::Base];
        let mut shared = 0usize;
        if let Some(sizes) = st.and_then(|s| s.box_sizes.as_ref()) {
            jobs.extend(sizes.iter().map(|&s| Job::Box(s)));
        }
        if let Some(ds) = st.and_then(|s| s.distances.as_ref()) {
            for d in ds {
                if Some(d.si) == base_d {
                    shared += 1;
                } else {
                    jobs.push(Job::Distance(d.si));
                }
            }
        }
        let fine_mesh = refined_mesh(&mesh);
        if let Some(ws) = st.and_then(|s| s.width_sweep.as_ref()) {
            for d in &ws.distances {
                jobs.extend(ws.widths.iter().map(|a| Job::Width(d.si, a.si)));
            }
        }
        progress(shared);
        let aperture = st
            .and_then(|s| s.width_sweep.as_ref())
            .map_or(0.0, |w| w.aperture.si);
        let solved: Vec<Result<Solved, ElectrostaticError>> = {
            use rayon::prelude::*;
            jobs.par_iter()
                .with_max_len(1)
                .map(|job| {
                    let r = match *job {
                        Job::Refined => problem
                            .solve_light(&fine_mesh)
                            .map(|r| Solved::Result(Box::new(r))),
                        Job::Base => problem.solve(&mesh).map(|r| Solved::Result(Box::new(r))),
                        Job::Box(size) => box_point(&problem, &mesh, size).map(Solved::Box),
                        Job::Distance(d) => problem
                            .with_distance(d)
                            .and_then(|q| q.solve_light(&mesh))
                            .map(|r| Solved::Result(Box::new(r))),
                        Job::Width(d, a) => {
                            width_sweep_point(&problem, &mesh, aperture, a, d).map(Solved::Width)
                        }
                    };
                    progress(1);
                    r
                })
                .collect()
        };
        let mut results = Vec::with_capacity(solved.len());
        for r in solved {
            results.push(r?);
        }
        let missing = || ElectrostaticError::Solver("field file: a solve is missing".into());
        let mut rest = results.into_iter();
        let (Some(Solved::Result(fine)), Some(Solved::Result(res))) = (rest.next(), rest.next())
        else {
            return Err(missing().into());
        };
        let (fine, res) = (*fine, *res);
        let err = ((res.capacitance - fine.capacitance) / fine.capacitance).abs();
        let bound = error_bound(err);
        let mut box_study = None;
        let mut distances = None;
        let mut widths = None;
        if let Some(st) = &self.study {
            if let Some(sizes) = &st.box_sizes {
                let mut pts = vec![];
                for _ in sizes {
                    match rest.next() {
                        Some(Solved::Box(b)) => pts.push(b),
                        _ => return Err(missing().into()),
                    }
                }
                box_study = Some(pts);
            }
            if let Some(ds) = &st.distances {
                let mut pts = vec![];
                for d in ds {
                    let solved;
                    let r = if Some(d.si) == base_d {
                        &res
                    } else {
                        match rest.next() {
                            Some(Solved::Result(r)) => {
                                solved = r;
                                &*solved
                            }
                            _ => return Err(missing().into()),
                        }
                    };
                    let f = r.force.unwrap_or(f64::NAN);
                    pts.push(DistancePoint {
                        distance_m: d.si,
                        capacitance_f: r.capacitance,
                        force_n: f,
                        dcdx_f_per_m: 2.0 * f / problem.voltage.si.powi(2),
                    });
                }
                distances = Some(pts);
            }
            if let Some(ws) = &st.width_sweep {
                let mut pts = vec![];
                for _ in 0..ws.widths.len() * ws.distances.len() {
                    match rest.next() {
                        Some(Solved::Width(w)) => pts.push(w),
                        _ => return Err(missing().into()),
                    }
                }
                widths = Some(pts);
            }
        }
        let report = FieldReport {
            name: self.name.clone().unwrap_or_else(|| name.to_string()),
            capacitance_f: res.capacitance,
            force_n: res.force,
            force_maxwell_n: res.force_maxwell,
            voltage_v: problem.voltage.si,
            dofs: res.solution.dofs,
            elements: res.solution.elements,
            converged: bound <= tol,
            estimated_rel_error: err,
            rel_error_bound: bound,
            tolerance: tol,
            capacitance_refined_f: fine.capacitance,
            capacitance_definition: CAPACITANCE_DEFINITION,
            box_study,
            distance_sweep: distances,
            width_sweep: widths,
        };
        Ok(FieldRun { report, base: res })
    }
}
