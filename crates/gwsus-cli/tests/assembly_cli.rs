//! The assembly commands end to end (embedded AIGO model).

mod common;

use common::run as gwsus;

#[test]
fn statespace_json_has_named_signals_and_modes() {
    let (ok, out, err) = gwsus(&["statespace", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["inputs"][0], "tm.L");
    assert_eq!(v["outputs"][6], "readout");
    assert_eq!(v["a"].as_array().unwrap().len(), 12);
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 6);
    let bounce = modes.iter().find(|m| m["dof"] == "V").unwrap();
    let f = bounce["frequency_hz"].as_f64().unwrap();
    assert!((f - 25.0).abs() < 0.5, "{f}");
}

#[test]
fn tf_and_noise_json() {
    let (ok, out, err) = gwsus(&[
        "tf", "--from", "tm.L", "--to", "readout", "--freq", "10:3:100", "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["magnitude"].as_array().unwrap().len(), 3);
    // far above the pendulum mode, |x/F| ~ 1/(m w^2)
    let m = v["magnitude"][2].as_f64().unwrap();
    let free = 1.0 / (4.2 * (2.0 * std::f64::consts::PI * 100.0_f64).powi(2));
    assert!((m / free - 1.0).abs() < 1e-3, "{m} vs {free}");
    let dir = std::env::temp_dir().join(format!("gwsus-noise-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plot = dir.join("noise.svg");
    let (ok, out, err) = gwsus(&[
        "noise",
        "--freq",
        "10:4:1000",
        "--json",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["total_m_per_rthz"].as_array().unwrap().len(), 4);
    assert_eq!(v["by_mechanism"].as_array().unwrap().len(), 3);
    assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_arguments_are_reported() {
    let (ok, _, err) = gwsus(&["tf", "--from", "tm.Q", "--to", "readout"]);
    assert!(!ok && err.contains("unknown coordinate"), "{err}");
    // `10:100` is a range now (docs/conventions.md); a bad point count is not
    let (ok, _, err) = gwsus(&["noise", "--freq", "10:x:100"]);
    assert!(!ok && err.contains("FLO:NPOINTS:FHI"), "{err}");
    // a plot name the writer cannot honour (it wrote SVG under .pdf)
    let pdf = std::env::temp_dir().join(format!("gwsus-noise-{}.pdf", std::process::id()));
    let (ok, _, err) = gwsus(&["noise", "--plot", pdf.to_str().unwrap()]);
    assert!(
        !ok && err.contains("--plot") && err.contains(".svg or .png"),
        "{err}"
    );
    assert!(!pdf.exists());
}

#[test]
fn modes_of_an_assembly_model_file_with_exact_elements() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/assembly/aigo.toml"
    );
    let (ok, out, err) = gwsus(&[
        "modes",
        file,
        "--fmax",
        "215",
        "--set",
        "model.elements=exact",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 10, "6 body modes and 4 violin modes");
    assert!(modes[..6].iter().all(|m| m["motion"] == "body"));
    assert_eq!(modes[4]["direction"], "z");
    for m in &modes[6..] {
        assert_eq!(m["motion"], "bending");
        assert_eq!(m["direction"], "x");
        assert!(m["element"].as_str().unwrap().starts_with("ribbon-"));
        assert_eq!(m["group"], modes[6]["group"]);
    }
    let g = &v["groups"][0];
    assert_eq!(g["count"], 4);
    let f0 = g["frequency_min_hz"].as_f64().unwrap();
    assert!(f0 > 200.0 && f0 < 215.0, "{f0}");
    // exact is the default; massless gives the 6 body modes only; text output
    let (ok, out, err) = gwsus(&["modes", file, "--fmax", "215"]);
    assert!(ok, "{err}");
    assert!(out.contains("10 modes below 215 Hz"), "{out}");
    let (ok, out, err) = gwsus(&[
        "modes",
        file,
        "--fmax",
        "215",
        "--set",
        "model.elements=massless",
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("6 modes below 215 Hz"), "{out}");
    assert!(out.contains("tm.V"), "{out}");
}

/// `gwsus noise --modal FMAX`: the modal estimate next to the FDT result;
/// for the single AIGO stage with massless wires they agree to 0.3 % (the
/// modes are well separated and the loss nearly proportional, see
/// docs/model.md).
#[test]
fn noise_with_the_modal_cross_check() {
    let (ok, out, err) = gwsus(&[
        "noise",
        "--freq",
        "10:3:1000",
        "--modal",
        "5 kHz",
        "--set",
        "model.elements=massless",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let total = v["total_m_per_rthz"].as_array().unwrap();
    let modal = v["modal_m_per_rthz"].as_array().unwrap();
    assert_eq!(total.len(), 3);
    for (t, m) in total.iter().zip(modal) {
        let r = m.as_f64().unwrap() / t.as_f64().unwrap();
        assert!((r - 1.0).abs() < 3e-3, "modal / FDT = {r}");
    }
    let (ok, out, _) = gwsus(&["noise", "--freq", "10:3:1000"]);
    assert!(ok && !out.contains("modal"));
}
