//! aLIGO quad benchmarks (divan): the pygwinc job (test-mass force transfer
//! functions + suspension thermal noise, 3000 log points 5 Hz - 3 kHz) on the
//! 1-D chain (examples/assembly/quad-1d.toml) and on the 6-DOF model with
//! blades (examples/assembly/aligo-quad.toml), massless and exact elements.
//!
//! `cargo bench -p gwsus --bench quad`

use gwsus::assembly::response::log_space;
use gwsus::model::assembly::{apply_overrides, load_model};
use gwsus::model::chain::load_chain;

const QUAD1: &str = include_str!("../../../examples/assembly/quad-1d.toml");
const QUAD6: &str = include_str!("../../../examples/assembly/aligo-quad.toml");

fn main() {
    divan::main();
}

fn freqs() -> Vec<f64> {
    log_space(5.0, 3000.0, 3000)
}

/// 1-D chain: longitudinal and vertical force TFs + thermal noise with the
/// per-stage breakdown.
#[divan::bench]
fn chain1d_tf_noise_3000(b: divan::Bencher) {
    let c = load_chain(QUAD1).unwrap();
    let f = freqs();
    b.bench(|| c.response(&f).unwrap());
}

fn six_dof(b: divan::Bencher, elements: &str) {
    six_dof_text(b, QUAD6, elements);
}

/// The assembly of `model` with `elements`, built (statics included) before
/// each iteration and not timed: an assembly keeps the first-order loss form
/// and its last lumped spectrum (the solves a following call on the same
/// frequencies reuses), so an iteration on a used assembly would time only
/// lookups.
fn fresh(model: &str, elements: &str) -> impl Fn() -> gwsus::assembly::Assembly {
    let text = apply_overrides(model, &[("model.elements".into(), elements.into())]).unwrap();
    move || load_model(&text).unwrap().assembly
}

fn six_dof_text(b: divan::Bencher, model: &str, elements: &str) {
    let make = fresh(model, elements);
    let a = make();
    let f = freqs();
    let d = a.parse_drive("tm.L").unwrap();
    let p = a.parse_probe("readout").unwrap();
    b.with_inputs(&make).bench_refs(|a| {
        (
            a.transfer(&d, &p, &f).unwrap(),
            a.thermal_noise_total(&f).unwrap(),
        )
    });
}

/// 6-DOF, massless wires with blades: force tm.L -> readout TF + total
/// thermal noise at the readout.
#[divan::bench(sample_count = 20)]
fn six_dof_massless_tf_noise_3000(b: divan::Bencher) {
    six_dof(b, "massless");
}

/// The same job in one call (`Assembly::transfer_and_noise`: one solve per
/// frequency, as pygwinc does it).
#[divan::bench(sample_count = 40)]
fn six_dof_massless_transfer_and_noise_3000(b: divan::Bencher) {
    let make = fresh(QUAD6, "massless");
    let a = make();
    let f = freqs();
    let d = a.parse_drive("tm.L").unwrap();
    let p = a.parse_probe("readout").unwrap();
    b.with_inputs(&make)
        .bench_refs(|a| a.transfer_and_noise(&d, &p, &f).unwrap());
}

/// The transfer function alone (tm.L -> readout) on a fresh assembly: what
/// the first of the two calls costs.
#[divan::bench(sample_count = 40)]
fn six_dof_massless_transfer_3000(b: divan::Bencher) {
    let make = fresh(QUAD6, "massless");
    let a = make();
    let f = freqs();
    let d = a.parse_drive("tm.L").unwrap();
    let p = a.parse_probe("readout").unwrap();
    b.with_inputs(&make)
        .bench_refs(|a| a.transfer(&d, &p, &f).unwrap());
}

/// 6-DOF, exact elements (violin, bounce, torsion modes) with blades.
#[divan::bench(sample_count = 5)]
fn six_dof_exact_tf_noise_3000(b: divan::Bencher) {
    six_dof(b, "exact");
}

/// The same massless model with the blades removed (what the blades cost).
#[divan::bench(sample_count = 20)]
fn six_dof_massless_no_blades_tf_noise_3000(b: divan::Bencher) {
    let text: String = QUAD6
        .lines()
        .filter(|l| !l.starts_with("blade = "))
        .map(|l| format!("{l}\n"))
        .collect();
    six_dof_text(b, &text, "massless");
}
