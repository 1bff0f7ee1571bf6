//! The mode searches' limits from the command line (issue 15 item 3) and
//! the state space as the massless-wire lumped model (issue 12 item 7).

mod common;
use common::run;
use std::time::Instant;

/// Run a command that must fail quickly; its error message.
fn refused(args: &[&str]) -> String {
    let t0 = Instant::now();
    let (ok, _, err) = run(args);
    let dt = t0.elapsed().as_secs_f64();
    assert!(!ok, "{args:?} should fail");
    assert!(dt < 2.0, "{args:?} took {dt} s");
    err
}

#[test]
fn limits_implying_too_many_modes_are_refused_with_the_estimate() {
    // each of these overflowed the stack or ran for many minutes
    let e = refused(&[
        "modes",
        "examples/assembly/aligo-quad.toml",
        "--fmax",
        "10 MHz",
    ]);
    assert!(
        e.contains("--fmax 10 MHz") && e.contains("about 8.5"),
        "{e}"
    );
    assert!(e.contains("limit of 50000 modes"), "{e}");
    let e = refused(&["noise", "examples/assembly/aigo.toml", "--modal", "1e9"]);
    assert!(e.contains("--modal 1e9") && e.contains("about 1.9"), "{e}");
    assert!(e.contains("limit of 50000 modes"), "{e}");
    let ribbon = "examples/elements/fig-4.7-fused-silica-ribbon.toml";
    let e = refused(&["modes", ribbon, "--fmax", "1e6"]);
    assert!(e.contains("--fmax 1e6") && e.contains("about "), "{e}");
    assert!(e.contains("limit of 2000 modes"), "{e}");
    let e = refused(&[
        "violin-noise",
        ribbon,
        "--freq",
        "100",
        "--fmax-modes",
        "1e7",
    ]);
    assert!(
        e.contains("--fmax-modes 1e7") && e.contains("about 2.4"),
        "{e}"
    );
    assert!(e.contains("limit of 2000 modes"), "{e}");
}

/// Angular frequencies (rad/s) from the eigenvalues of a state-space A:
/// the positive imaginary parts, sorted.
fn a_frequencies(a: &[Vec<f64>]) -> Vec<f64> {
    let n = a.len();
    let mut m = gwsus::control::linalg::Matrix::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            m[(i, j)] = a[i][j];
        }
    }
    let mut w: Vec<f64> = m
        .eigenvalues()
        .unwrap()
        .iter()
        .filter(|z| z.im > 0.0)
        .map(|z| z.im)
        .collect();
    w.sort_by(f64::total_cmp);
    w
}

#[test]
fn state_space_eigenvalues_are_the_massless_modes() {
    // The lumped model is the massless-wire model (K and M of
    // `--set model.elements=massless`): A's eigenvalues (QR, faer) against
    // the modes of the Wittrick-Williams search on D(w) of the massless
    // model, an independent method, to 1e-9 relative (both are exact to
    // about 1e-12 here: A's eigenvalues to eps |A| / w_min^2). Before, A
    // held the exact elements' tensions (their weight) but not their mass:
    // AIGO's L, T, yaw at 0.910602, 0.992606, 1.657844 Hz against
    // 0.910560, 0.992565, 1.657768 massless.
    for model in [
        "examples/assembly/aigo.toml",
        "examples/assembly/aligo-quad.toml",
    ] {
        let (ok, out, err) = run(&["statespace", model, "--json"]);
        assert!(ok, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let a: Vec<Vec<f64>> = serde_json::from_value(v["a"].clone()).unwrap();
        let w = a_frequencies(&a);
        assert_eq!(w.len(), a.len() / 2, "{model}: undamped, all oscillatory");
        let fmax = w.last().unwrap() / (2.0 * std::f64::consts::PI) * 1.01;
        let (ok, out, err) = run(&[
            "modes",
            model,
            "--set",
            "model.elements=massless",
            "--fmax",
            &fmax.to_string(),
            "--json",
        ]);
        assert!(ok, "{err}");
        let m: serde_json::Value = serde_json::from_str(&out).unwrap();
        let f: Vec<f64> = m["modes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x["frequency_hz"].as_f64().unwrap())
            .collect();
        assert_eq!(f.len(), w.len(), "{model}");
        for (wa, fm) in w.iter().zip(&f) {
            let fa = wa / (2.0 * std::f64::consts::PI);
            assert!(
                (fa / fm - 1.0).abs() < 1e-9,
                "{model}: A {fa} Hz vs mode {fm} Hz"
            );
        }
        // the listed modes are those of the same model
        let listed: Vec<f64> = v["modes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x["frequency_hz"].as_f64().unwrap())
            .collect();
        assert_eq!(listed.len(), f.len(), "{model}");
        for (x, y) in listed.iter().zip(&f) {
            assert!((x / y - 1.0).abs() < 1e-12, "{model}: {x} vs {y}");
        }
    }
}
