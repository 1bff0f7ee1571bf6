//! Assembly benchmarks (divan): the AIGO model with exact ribbons.
//!
//! `cargo bench -p gwsus --bench assembly`

use gwsus::assembly::response::log_space;
use gwsus::assembly::Assembly;
use gwsus::dynamics::LossSelect;
use gwsus::model::assembly::{load_model, AIGO_TOML};

fn main() {
    divan::main();
}

fn aigo() -> Assembly {
    load_model(AIGO_TOML).unwrap().assembly
}

/// Load, equilibrium and stability check of the AIGO model.
#[divan::bench]
fn aigo_load() -> Assembly {
    aigo()
}

/// All modes below 5 kHz (Wittrick-Williams bisection).
#[divan::bench]
fn aigo_modes_5khz(b: divan::Bencher) {
    let a = aigo();
    b.bench(|| a.modes(5000.0).unwrap());
}

/// 1e4-point thermal-noise spectrum, total only.
#[divan::bench(sample_count = 20)]
fn aigo_noise_1e4_total(b: divan::Bencher) {
    let a = aigo();
    let f = log_space(1.0, 5000.0, 10_000);
    b.bench(|| a.thermal_noise_total(&f).unwrap());
}

/// 1e4-point thermal-noise spectrum with the breakdown by element,
/// mechanism and motion.
#[divan::bench(sample_count = 10)]
fn aigo_noise_1e4_breakdown(b: divan::Bencher) {
    let a = aigo();
    let f = log_space(1.0, 5000.0, 10_000);
    b.bench(|| a.thermal_noise(&f).unwrap());
}

/// 1e4-point transfer function, force on tm.L to the readout.
#[divan::bench(sample_count = 20)]
fn aigo_tf_1e4(b: divan::Bencher) {
    let a = aigo();
    let f = log_space(0.1, 5000.0, 10_000);
    let d = a.parse_drive("tm.L").unwrap();
    let p = a.parse_probe("readout").unwrap();
    b.bench(|| a.transfer(&d, &p, &f).unwrap());
}

/// End dynamic stiffness (12 x 12, all losses) of one exact AIGO ribbon at
/// 300 Hz: the unit cost inside every spectrum point and mode count.
#[divan::bench]
fn aigo_ribbon_end_stiffness(b: divan::Bencher) {
    let a = aigo();
    let t = a.tensions()[0];
    let el = &a.members()[0].element;
    let w = 2.0 * std::f64::consts::PI * 300.0;
    b.bench(|| {
        el.end_dynamic_stiffness(divan::black_box(w), t, LossSelect::ALL)
            .unwrap()
    });
}

/// The same, loss-free (the mode counts' evaluation).
#[divan::bench]
fn aigo_ribbon_end_stiffness_lossless(b: divan::Bencher) {
    let a = aigo();
    let t = a.tensions()[0];
    let el = &a.members()[0].element;
    let w = 2.0 * std::f64::consts::PI * 300.0;
    b.bench(|| {
        el.end_dynamic_stiffness(divan::black_box(w), t, LossSelect::NONE)
            .unwrap()
    });
}

/// The tables of the default `gwsus report` (equilibrium, the 218 modes to
/// 5 kHz with losses, noise and transfer tables, spot and tilt studies):
/// `gwsus::report::assembly::compute` on the embedded AIGO model.
#[divan::bench(sample_count = 20)]
fn aigo_report_compute(b: divan::Bencher) {
    let a = aigo();
    b.bench(|| gwsus::report::assembly::compute(&a, "embedded").unwrap());
}

/// The spectra of the default `gwsus report` (2000-point noise with its
/// breakdown and the tilted beam, two 2000-point transfer functions, three
/// 600-point spot spectra): `gwsus::report::assembly::curves`.
#[divan::bench(sample_count = 20)]
fn aigo_report_curves(b: divan::Bencher) {
    let a = aigo();
    b.bench(|| gwsus::report::assembly::curves(&a, "embedded").unwrap());
}
