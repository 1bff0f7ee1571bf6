//! Limits of the mode searches (issue 15 item 3): a limit that implies too
//! many modes is refused at once with the estimate, the estimate agrees
//! with the Wittrick-Williams count, and high limits on an assembly do not
//! overflow the stack.

use gwsus::element::ElementProblem;
use gwsus::material::MaterialDb;
use gwsus::model::assembly::{load_model, AIGO_TOML};
use gwsus::model::element::ElementFile;
use gwsus::modes::{ModeOptions, MAX_ELEMENT_MODES};
use std::f64::consts::PI;
use std::time::Instant;

const ELEMENTS: [&str; 6] = [
    "fig-4.7-fused-silica-ribbon.toml",
    "fig-4.7-fused-silica-orthogonal-ribbon.toml",
    "pendulum-with-test-mass.toml",
    "table-3.2-fused-silica-fibre.toml",
    "table-3.4-fused-silica-triple.toml",
    "fused-silica-tube.toml",
];

fn load(name: &str) -> ElementProblem {
    let path = format!(
        "{}/../../examples/elements/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    ElementFile::parse(&text)
        .unwrap()
        .problem(&MaterialDb::embedded())
        .unwrap()
}

#[test]
fn element_count_estimate_is_within_its_bound_of_the_count() {
    // The estimate sums each section's asymptotic counts (k l / pi per
    // motion, within one of the section's own clamped count); the
    // element's count with its internal nodes and ends free differs from
    // the sum of its sections' clamped counts by at most the freedoms of
    // the internal nodes (6 each) and of the ends (12), by Wittrick-Williams.
    for name in ELEMENTS {
        let p = load(name);
        let nsec = p.element.sections.len() as f64;
        let bound = 4.0 * nsec + 6.0 * (nsec - 1.0) + 12.0;
        for f in [1e3, 1e4, 4e4] {
            let n = p.frequencies(f, None).unwrap().len() as f64;
            let est = p.element.mode_count_estimate(2.0 * PI * f, p.tension);
            assert!(
                (est - n).abs() <= bound,
                "{name} at {f} Hz: estimate {est}, count {n}, bound {bound}"
            );
        }
    }
}

#[test]
fn element_search_above_the_limit_is_refused_at_once() {
    // `gwsus modes <element> --fmax 1e6` ran for minutes on the ribbons
    // and the pendulum (more than MAX_ELEMENT_MODES modes below 1 MHz; the
    // fibre of table 3.2 has 1117, searched in seconds)
    for name in &ELEMENTS[..3] {
        let p = load(name);
        let opts = ModeOptions {
            f_max_hz: 1e6,
            ..Default::default()
        };
        let t0 = Instant::now();
        let e = match p.modes(&opts) {
            Ok(m) => panic!("{name}: {} modes below 1 MHz, not refused", m.modes.len()),
            Err(e) => e.to_string(),
        };
        let e2 = match p.frequencies(1e7, None) {
            Ok(m) => panic!("{name}: {} modes below 10 MHz, not refused", m.len()),
            Err(e) => e.to_string(),
        };
        assert!(t0.elapsed().as_secs_f64() < 2.0, "{name}");
        for (e, v) in [(&e, "1000000"), (&e2, "10000000")] {
            assert!(e.contains("f_max") && e.contains(v), "{name}: {e}");
            assert!(e.contains("about ") && e.contains("modes lie below"), "{e}");
            assert!(e.contains(&MAX_ELEMENT_MODES.to_string()), "{e}");
        }
    }
}

#[test]
fn aigo_search_to_1_mhz_runs_without_recursion() {
    // `gwsus modes aigo.toml --fmax 1e6` overflowed the stack (one level of
    // recursion per clamped frequency): 25 386 modes, the count at the limit
    let a = load_model(AIGO_TOML).unwrap().assembly;
    let m = a.modes(1e6).unwrap();
    assert!(m.len() > 20_000, "{}", m.len());
    assert_eq!(m.len(), a.count_modes_below(2.0 * PI * 1e6).unwrap());
    assert!(m.windows(2).all(|w| w[0].frequency_hz <= w[1].frequency_hz));
    // and beyond the limit, the refusal gives the estimate
    let e = a.modes(1e9).unwrap_err().to_string();
    assert!(e.contains("fmax") && e.contains("about 1.9"), "{e}");
}
