//! Field-solver benchmarks (thesis app. A comb, AIGO rings).
//!
//! `cargo bench -p gwsus --bench electrostatic`
//!
//! The target: the thesis comb capacitance converged to 0.1 %
//! (error against a 2-million-unknown solution, 12.67589 pF) in <= 50 ms.
//! `comb_default_mesh` is the default mesh of `gwsus field` (5 um at the
//! electrode edges, growth 2, gap layer resolved for the force: 0.066 %);
//! `comb_lean_mesh_0p09_percent` the cheapest capacitance-only mesh.

use gwsus::electrostatic::geometry::{thesis_comb, ElectrodeProblem};
use gwsus::electrostatic::mesh::MeshControls;

/// The AIGO ring quadrant of examples/electrostatic/aigo_rings.toml at 3 mm.
fn aigo_quadrant() -> ElectrodeProblem {
    gwsus::electrostatic::geometry::aigo_ring_quadrant(3e-3)
}

/// Issue 14 row: the AIGO quadrant capacitance and dC/dd (= 2 F / V^2,
/// virtual work) at one gap, default mesh: 0.04 % and 0.02 % from the
/// references (test `default_mesh_is_within_a_tenth_of_a_percent_of_the_references`).
#[divan::bench(sample_count = 20)]
fn aigo_quadrant_c_and_dcdd_default_mesh() -> (f64, f64) {
    let r = aigo_quadrant()
        .solve(divan::black_box(&MeshControls::new(5e-6, 0.1, 2.0, 0)))
        .unwrap();
    (r.capacitance, 2.0 * r.force.unwrap() / 1e4)
}

/// Issue 14 row: what `gwsus field` does for the comb without studies: the
/// default mesh and the refined mesh of the error estimate, in parallel.
#[divan::bench(sample_count = 20)]
fn comb_cli_default_with_error_estimate() -> f64 {
    let p = thesis_comb(1e-3);
    let (a, b) = rayon::join(
        || p.solve(&MeshControls::new(5e-6, 0.1, 2.0, 0)).unwrap(),
        || p.solve(&MeshControls::new(1.25e-6, 0.1, 1.5, 0)).unwrap(),
    );
    a.capacitance - b.capacitance
}

fn main() {
    divan::main();
}

#[divan::bench(sample_count = 30)]
fn comb_default_mesh() -> f64 {
    let p = thesis_comb(1e-3);
    p.solve(divan::black_box(&MeshControls::new(5e-6, 0.1, 2.0, 0)))
        .unwrap()
        .capacitance
}

/// The cheapest mesh found within 0.1 % for the capacitance alone: 10 um
/// at the edges, growth 2, cells up to 0.3 m in the far field of the
/// 0.9 m box (the error does not change from 0.1 m), no extra refinement
/// of the gap layer (which only the force needs): 16 646 unknowns, 0.087 %
/// (test `lean_benchmark_mesh_is_within_a_tenth_of_a_percent`).
#[divan::bench(sample_count = 30)]
fn comb_lean_mesh_0p09_percent() -> f64 {
    let p = thesis_comb(1e-3);
    let m = MeshControls::new(1e-5, 0.3, 2.0, 0).with_gap_elements(0);
    p.solve(divan::black_box(&m)).unwrap().capacitance
}

#[divan::bench(sample_count = 30)]
fn comb_coarse_mesh_half_percent() -> f64 {
    let p = thesis_comb(1e-3);
    p.solve(divan::black_box(&MeshControls::new(1e-4, 0.1, 2.0, 0)))
        .unwrap()
        .capacitance
}

#[divan::bench(sample_count = 10)]
fn comb_fine_mesh_two_hundredths_percent() -> f64 {
    let p = thesis_comb(1e-3);
    p.solve(divan::black_box(&MeshControls::new(1e-6, 0.1, 1.6, 0)))
        .unwrap()
        .capacitance
}
