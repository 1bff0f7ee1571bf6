//! Study benchmarks (docs/performance.md, "Studies"):
//! - a sweep of the 3-section bar/flexure element (first x violin frequency
//!   and pendulum dilution), 2000 points on a 40 x 50 grid of flexure
//!   length and bar thickness (the issue's target is 10^5 points in 10 s:
//!   extrapolate linearly, the points are independent);
//! - a tolerance Monte Carlo of the AIGO 6-DOF model (massless ribbons):
//!   the body modes (all below 50 Hz) and the L -> P transfer function at
//!   100 frequencies, 500 samples (target 10^4 in 30 s).
//!
//! `cargo bench -p gwsus --bench study`.

use gwsus::study::{MonteCarlo, Sweep};

fn main() {
    divan::main();
}

const BAR: &str = r#"
[element]
name = "nb-bar-flexure"
load = "7.5 kg"
n_elements = 4
preset = "bar-flexure"
material = "niobium"
length = "300 mm"
flexure_length = "2 mm"
flexure_thickness = "100 um"
width = "6 mm"
bar_thickness = "1 mm"
"#;

#[divan::bench(sample_count = 3)]
fn sweep_bar_flexure_2000_points(b: divan::Bencher) {
    let sw = Sweep::builder(BAR)
        .vary("element.flexure_length", "0.5 mm:5 mm:40")
        .vary("element.bar_thickness", "log:200 um:5 mm:50")
        .metric("freq:violin-x-1")
        .metric("dilution:pendulum-x")
        .fmax_hz(600.0)
        .build()
        .unwrap();
    b.bench(|| sw.run_all().len());
}

#[divan::bench(sample_count = 3)]
fn montecarlo_aigo_500_samples(b: divan::Bencher) {
    let text = gwsus::model::assembly::AIGO_TOML
        .replace("[model]\n", "[model]\nelements = \"massless\"\n");
    let mut mb = MonteCarlo::builder(&text)
        .perturb("body.tm.mass", "normal(0%, 1%)")
        .perturb("element.ribbon.bottom.at[1]", "normal(0, 0.1 mm)")
        .perturb("element.ribbon.bottom.at[3]", "normal(0, 0.5 mm)")
        .derive(
            "element.ribbon.section[1].length",
            "element.ribbon.top.at[3] - element.ribbon.bottom.at[3]",
        )
        .metric("freq:pendulum-x")
        .metric("freq:pendulum-y")
        .metric("freq:bounce")
        .metric("freq:roll")
        .metric("freq:pitch")
        .metric("freq:yaw")
        .samples(500)
        .seed(1)
        .fmax_hz(50.0);
    for f in gwsus::freq::log_space(0.1, 100.0, 100) {
        mb = mb.metric(&format!("tf:tm.L:tm.P:{f:e}"));
    }
    let mc = mb.build().unwrap();
    b.bench(|| mc.run_all().len());
}
