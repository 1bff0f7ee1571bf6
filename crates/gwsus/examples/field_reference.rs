//! Convergence table of the field solver on the thesis comb and the AIGO
//! ring quadrant: capacitance, virtual-work force and Maxwell-stress force
//! on the locally refined mesh (`ElectrodeProblem::solve`) for a sequence of
//! meshes, and on the plain tensor-product mesh (`Layout::solve_on`, the
//! discretisation of gwsus before local refinement) for comparison.
//!
//! `cargo run --release -p gwsus --example field_reference [tensor]`
//!
//! The reference values stored in the tests (geometry.rs, `reference_tests`)
//! were produced by this program; with `tensor` it also runs the
//! tensor-product meshes (slow: up to a few million unknowns).

use gwsus::electrostatic::geometry::{thesis_comb, ElectrodeProblem, Electrodes};
use gwsus::electrostatic::mesh::MeshControls;
use std::time::Instant;

/// The AIGO quadrant of examples/electrostatic/aigo_rings.toml at gap `d`.
fn aigo(d: f64) -> ElectrodeProblem {
    gwsus::electrostatic::geometry::aigo_ring_quadrant(d)
}

fn row(label: &str, p: &ElectrodeProblem, m: &MeshControls, tensor: bool) {
    let t = Instant::now();
    let r = if tensor {
        let lay = p.layout().unwrap();
        let (yv, xv) = lay.mesh_axes(m).unwrap();
        let s = lay.solve_on(&yv, &xv).unwrap();
        let k = match p.electrodes {
            Electrodes::Rings(r) => r.quadrants as f64,
            _ => 1.0,
        };
        (
            s.capacitance / k,
            s.force_virtual_work.unwrap() / k,
            s.force_maxwell.unwrap() / k,
            s.dofs,
        )
    } else {
        let s = p.solve(m).unwrap();
        (
            s.capacitance,
            s.force.unwrap(),
            s.force_maxwell.unwrap(),
            s.solution.dofs,
        )
    };
    println!(
        "{label:8} {:>6} min {:8.2e} g {:4.2} sub {} gapel {:2}: C = {:.10e} F  F = {:.8e} N  Fmaxwell = {:.6e} N  dofs {:8}  {:8.1} ms",
        if tensor { "tensor" } else { "quad" },
        m.min_size.si,
        m.growth,
        m.subdivide,
        m.gap_elements,
        r.0,
        r.1,
        r.2,
        r.3,
        t.elapsed().as_secs_f64() * 1e3
    );
}

fn main() {
    let tensor = std::env::args().any(|a| a == "tensor");
    let quick = std::env::args().any(|a| a == "quick");
    let comb = thesis_comb(1e-3);
    let ring = aigo(3e-3);
    for (label, p) in [("comb", &comb), ("aigo", &ring)] {
        for m in [
            MeshControls::new(2e-5, 0.1, 2.0, 0),
            MeshControls::new(5e-6, 0.1, 2.0, 0),
            MeshControls::new(1.25e-6, 0.1, 1.5, 0),
            MeshControls::new(5e-6, 0.1, 2.0, 1),
            MeshControls::new(1.25e-6, 0.1, 1.5, 1),
            MeshControls::new(1e-6, 0.1, 1.3, 1),
            MeshControls::new(2.5e-7, 0.1, 1.3, 0),
        ]
        .iter()
        .take(if quick { 3 } else { 7 })
        {
            row(label, p, m, false);
        }
        if tensor {
            for m in [
                MeshControls::new(5e-6, 0.1, 2.0, 0),
                MeshControls::new(1.25e-6, 0.1, 1.5, 0),
                MeshControls::new(1e-6, 0.1, 1.3, 0),
            ] {
                row(label, p, &m, true);
            }
        }
    }
}
