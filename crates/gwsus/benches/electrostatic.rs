//! Field-solver benchmarks (thesis app. A comb, AIGO rings).
//!
//! `cargo bench -p gwsus --bench electrostatic`
//!
//! The target: the thesis comb capacitance converged to 0.1 %
//! (error against a 2-million-unknown solution, 12.67589 pF) in <= 50 ms.
//! `comb_default_mesh` is the default mesh of `gwsus field` (5 um at the
//! electrode edges, growth 2, gap layer resolved for the force: 0.066 %);
//! `comb_lean_mesh_0p09_percent` the cheapest capacitance-only mesh.

use gwsus::electrostatic::geometry::thesis_comb;
use gwsus::electrostatic::mesh::MeshControls;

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
