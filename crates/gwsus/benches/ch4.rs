//! `gwsus study ch4` end to end in the library (thesis chapter 4: every
//! figure, table and claim). `cargo bench -p gwsus --bench ch4`.

use gwsus::study::ch4::{run, Ch4Options};

fn main() {
    divan::main();
}

/// The whole study at the CLI's defaults (40 points per curve, 1500 per
/// spectrum, the six 30 kg noise spectra).
#[divan::bench(sample_count = 5, sample_size = 1)]
fn study_ch4_defaults() -> usize {
    let s = run(&Ch4Options::default(), &|_| {}).unwrap();
    s.claims.len()
}

/// Without the noise figures (element-level parts only).
#[divan::bench(sample_count = 5, sample_size = 1)]
fn study_ch4_without_noise() -> usize {
    let opts = Ch4Options {
        noise: false,
        ..Ch4Options::default()
    };
    run(&opts, &|_| {}).unwrap().claims.len()
}
