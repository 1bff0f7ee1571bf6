//! The loop builder (issue 11 item 2): a thesis loop built in code with
//! [`FeedbackLoop::builder`] from the filter library gives the same
//! analysis as its loop file (`examples/control/local_horizontal.toml`,
//! thesis Tables 5.2 and 5.3), so the file is one way of describing a
//! loop and code is another.

use gwsus::control::feedback::{Asd, FeedbackLoop, NoisePath, NoiseSource, Plant};
use gwsus::control::{filters, logspace_hz, Zpk, C64};
use gwsus::model::loopfile::LoopSpec;

fn example(name: &str) -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/control")
        .join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs())
}

#[test]
fn local_horizontal_loop_in_code_equals_its_file() {
    let file = LoopSpec::from_toml(&example("local_horizontal.toml"))
        .unwrap()
        .run(&|p: &str| Err(gwsus::control::ControlError::Data { what: p.into() }))
        .unwrap();

    // thesis Table 5.2: the plant's poles (rad/s), all-pole, unit DC gain
    let pairs = [
        (-0.0098, 0.1977),
        (-0.0301, 0.6051),
        (-0.0879, 3.8896),
        (-0.0102, 5.8974),
        (-0.1978, 8.4753),
        (-0.2685, 12.429),
        (-0.0364, 14.164),
        (-1.3216, 52.900),
        (-0.8490, 61.220),
        (-1.6570, 66.429),
    ];
    let poles: Vec<C64> = pairs
        .iter()
        .flat_map(|&(re, im)| [C64::new(re, im), C64::new(re, -im)])
        .collect();
    let k: C64 = poles.iter().map(|p| -p).product();
    let plant = Zpk::new(vec![], poles, k.re).unwrap();
    // unit DC gain (the file's dc_gain = 1)
    assert!(close(plant.eval(C64::new(0.0, 0.0)).re, 1.0, 1e-12));
    // thesis Table 5.3: the controller
    let code = FeedbackLoop::builder("AIGO local horizontal loop")
        .plant(Plant::Rational(plant))
        .filter(filters::gain(1.0))
        .filter(filters::lead_lag(5.0, 0.71).unwrap())
        .filter(filters::thesis_notch(0.095, 10.0).unwrap())
        .filter(filters::thesis_notch(0.93, 30.0).unwrap())
        .filter(filters::lowpass_poles(300.0, 5).unwrap())
        .grid_hz(logspace_hz(1e-3, 100.0, 4000).unwrap())
        .noise(NoiseSource::new("seismic", Asd::Urban, NoisePath::Plant))
        .build()
        .unwrap()
        .analyse()
        .unwrap();

    assert_eq!(code.freq_hz, file.freq_hz);
    for (a, b) in code.open_loop.iter().zip(&file.open_loop) {
        assert!((a - b).norm() <= 1e-12 * b.norm());
    }
    assert_eq!(code.analysis.crossings.len(), file.analysis.crossings.len());
    for (a, b) in code.analysis.crossings.iter().zip(&file.analysis.crossings) {
        assert!(close(a.ugf_hz, b.ugf_hz, 1e-12));
        assert!((a.phase_margin_deg - b.phase_margin_deg).abs() <= 1e-9);
    }
    assert_eq!(
        code.analysis.stability.is_stable(),
        file.analysis.stability.is_stable()
    );
    let (a, b) = (&code.noises[0], &file.noises[0]);
    assert!(close(a.rms_open, b.rms_open, 1e-12));
    assert!(close(a.rms_closed, b.rms_closed, 1e-12));
    assert!(close(a.rms_velocity_closed, b.rms_velocity_closed, 1e-12));
}
