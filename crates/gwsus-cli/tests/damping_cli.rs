//! `gwsus damping` end to end: JSON schema, the AIGO example damps its
//! modes stably, plots and CSV are written, bad input gives clear errors.

mod common;

use common::{root, run};

const EXAMPLE: &str = "examples/electrostatic/aigo_damping.toml";

#[test]
fn aigo_damping_json_and_plots() {
    let dir = std::env::temp_dir().join(format!("gwsus-damping-{}", std::process::id()));
    let (ok, out, err) = run(&[
        "damping",
        EXAMPLE,
        "--json",
        "--plot",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["stable"], true);
    let modes = j["modes"].as_array().unwrap();
    // The x pendulum mode of the AIGO model (0.91 Hz, thesis sec. 6.4.3)
    // is damped from the assumed Q 100 to near critical.
    let l = modes.iter().find(|m| m["dof"] == "L").unwrap();
    assert!((l["frequency_open_hz"].as_f64().unwrap() - 0.91).abs() < 0.01);
    assert!(l["q_closed"].as_f64().unwrap() < 3.0);
    // The transverse mode is not controlled and keeps its Q.
    let t = modes.iter().find(|m| m["dof"] == "T").unwrap();
    assert!((t["q_closed"].as_f64().unwrap() - 100.0).abs() < 0.1);
    // Sensor noise: 16 uV/sqrt(Hz) over 8000 V/m = 2 nm/sqrt(Hz) (fig. 6.10).
    assert!((j["sensor_noise_m_per_rthz"].as_f64().unwrap() - 2e-9).abs() < 1e-15);
    // One quadrant 15 % more sensitive at r = 55 mm: pitch read per x
    // 0.15 / (4 r / sqrt 2) rad/m.
    let c = j["coupling"]["pitch_per_x_first_order_rad_per_m"]
        .as_f64()
        .unwrap();
    assert!((c - 0.15 / (4.0 * 0.055 / 2f64.sqrt())).abs() < 1e-9);
    assert_eq!(j["margins"].as_array().unwrap().len(), 3);
    for f in [
        "damping_spectra.csv",
        "damping_spectrum_L.svg",
        "damping_spectrum_P.png",
        "damping_decay_Y.csv",
        "damping_decay_L.svg",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(dir.join("damping_spectra.csv")).unwrap();
    assert!(csv.starts_with("frequency_hz,dof,open,closed"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The in-air test with the control mass free (thesis figs. 6.16-6.17):
/// the plate on the CM, the sensitivity from the LRC circuit.
#[test]
fn control_mass_damping_json() {
    let (ok, out, err) = run(&[
        "damping",
        "examples/electrostatic/aigo_damping_control_mass.toml",
        "--json",
    ]);
    assert!(ok, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["stable"], true);
    assert_eq!(j["cage"], "cm");
    // From the LRC circuit: inside the measured 8000-20000 V/m (sec. 6.3.3).
    let s = j["sensor_sensitivity_v_per_m"].as_f64().unwrap();
    assert!((8000.0..=20000.0).contains(&s), "{s}");
    // The 16 uV/sqrt(Hz) output noise over that sensitivity.
    let n = j["sensor_noise_m_per_rthz"].as_f64().unwrap();
    assert!((n * s - 16e-6).abs() < 1e-18, "{n}");
    // The CM pitch mode (0.21 Hz, fig. 6.16) is seen and damped.
    let modes = j["modes"].as_array().unwrap();
    let p = modes.iter().find(|m| m["dof"] == "cm.P").unwrap();
    assert!((p["frequency_open_hz"].as_f64().unwrap() - 0.21).abs() < 0.002);
    assert!(p["q_closed"].as_f64().unwrap() < 10.0);
    // The old example says where its plate is.
    let (ok, out, err) = run(&["damping", EXAMPLE, "--json"]);
    assert!(ok, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["cage"], "ground");
    assert_eq!(j["sensor_sensitivity_v_per_m"], 8000.0);
}

#[test]
fn damping_bad_input_errors() {
    let (ok, _, err) = run(&["damping", "examples/electrostatic/nope.toml"]);
    assert!(!ok && err.contains("nope.toml"), "{err}");
    let text = std::fs::read_to_string(root().join(EXAMPLE)).unwrap();
    let bad = text.replace("sensitivity = \"8000 V/m\"", "sensitivity = \"8000 V\"");
    let p = root().join("examples/electrostatic/.bad_damping_test.toml");
    std::fs::write(&p, bad).unwrap();
    let (ok, _, err) = run(&["damping", p.to_str().unwrap()]);
    let _ = std::fs::remove_file(&p);
    assert!(!ok && err.contains("sensitivity"), "{err}");
    let bad = text.replace("../assembly/aigo.toml", "../assembly/missing.toml");
    let p = root().join("examples/electrostatic/.bad_damping_model.toml");
    std::fs::write(&p, bad).unwrap();
    let (ok, _, err) = run(&["damping", p.to_str().unwrap()]);
    let _ = std::fs::remove_file(&p);
    assert!(!ok && err.contains("missing.toml"), "{err}");
}

/// `[sensor.lrc]` errors name the file and the field: a misspelt key is
/// the TOML reader's unknown field (with its line), a negative inductance
/// the circuit's check, as `sensor.lrc.inductance` (the schema moved to the
/// model layer, issue 11; the errors did not change).
#[test]
fn lrc_table_errors_name_the_file_and_the_field() {
    let text = std::fs::read_to_string(
        root().join("examples/electrostatic/aigo_damping_control_mass.toml"),
    )
    .unwrap();
    let key = "inductance = \"3 mH\"";
    assert!(text.contains(key));
    for (i, (bad, want)) in [
        ("inductanse = \"3 mH\"", "unknown field `inductanse`"),
        ("inductance = \"-3 mH\"", "sensor.lrc.inductance"),
    ]
    .into_iter()
    .enumerate()
    {
        let p = root().join(format!(
            "examples/electrostatic/.bad_lrc_{i}_{}.toml",
            std::process::id()
        ));
        std::fs::write(&p, text.replace(key, bad)).unwrap();
        let (ok, _, err) = run(&["damping", p.to_str().unwrap()]);
        let _ = std::fs::remove_file(&p);
        let name = p.file_name().unwrap().to_str().unwrap();
        assert!(!ok && err.contains(name) && err.contains(want), "{err}");
    }
}
