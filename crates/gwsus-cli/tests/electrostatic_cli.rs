//! `gwsus field` and `gwsus esd` end to end: JSON schema, physics against
//! independent references, clear errors for bad input.

mod common;

use common::run;
use std::path::PathBuf;

fn temp_file(name: &str, text: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("gwsus-esd-{}-{name}", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p
}

const COMB: &str = r#"
voltage = "100 V"
[electrodes.comb]
count = 8
width = "3 mm"
gap = "3 mm"
length = "80 mm"
[substrate]
thickness = "1 mm"
eps_r = 4.5
[test_mass]
distance = "1 mm"
eps_r = 9.4
[mesh]
min_size = "0.1 mm"
max_size = "100 mm"
growth = 2.0
"#;

/// The JSON schema, and the capacitance against scikit-fem on the same
/// mesh (validation/electrostatic/skfem_comb.json, row "coarse").
#[test]
fn field_json_schema_and_value() {
    let f = temp_file("comb.toml", COMB);
    let (ok, out, err) = run(&["field", f.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "capacitance_f",
        "force_n",
        "force_maxwell_n",
        "dofs",
        "converged",
        "estimated_rel_error",
        "capacitance_definition",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {out}");
    }
    let c = v["capacitance_f"].as_f64().unwrap();
    assert!((c / 1.2737010484051012e-11 - 1.0).abs() < 1e-9, "{c}");
    // This coarse mesh is 0.47 % off: it must not claim 0.1 %.
    assert_eq!(v["converged"], serde_json::Value::Bool(false));
    assert_eq!(v["dofs"].as_u64().unwrap(), 9848);
}

/// Issue 12 item 9: one answer per electrode geometry. `esd` with the
/// solver's C(x) table and `field` on the same ring file give the same
/// dC/dx at 3 mm (the table carries the solver's virtual-work slopes; with
/// three-point slopes of the 0.5 mm table it was -3.123e-10 against
/// -2.959e-10, 5.5 %), and the numbers docs/electrostatic.md quotes.
#[test]
fn esd_with_the_solver_table_has_the_field_solvers_dcdx() {
    let (ok, out, err) = run(&["field", "examples/electrostatic/aigo_rings.toml", "--json"]);
    assert!(ok, "{err}");
    let f: serde_json::Value = serde_json::from_str(&out).unwrap();
    let at3 = f["distance_sweep"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| (p["distance_m"].as_f64().unwrap() - 3e-3).abs() < 1e-12)
        .unwrap()["dcdx_f_per_m"]
        .as_f64()
        .unwrap();
    let (ok, out, err) = run(&[
        "esd",
        "examples/electrostatic/aigo_actuator_solver.toml",
        "--json",
    ]);
    assert!(ok, "{err}");
    let e: serde_json::Value = serde_json::from_str(&out).unwrap();
    let dc = e["dcdx_f_per_m"].as_f64().unwrap();
    assert!(
        (dc / at3 - 1.0).abs() < 1e-12,
        "esd {dc:e} vs field {at3:e}"
    );
    assert!((dc / -2.96e-10 - 1.0).abs() < 2e-3, "{dc:e}");
    // docs: 37 uN at 500 V, 65 uN over 280-720 V, -0.038 N/m, Q 2.2e7
    let close = |x: f64, want: f64, tol: f64| (x / want - 1.0).abs() < tol;
    let fb = e["force_at_bias_n"].as_f64().unwrap();
    assert!(close(fb, -37e-6, 0.01), "{fb}");
    let range = e["force_range_n"][2].as_f64().unwrap();
    assert!(close(range, 65e-6, 0.01), "{range}");
    let k = e["stiffness_n_per_m"].as_f64().unwrap();
    assert!(close(k, -0.038, 0.01), "{k}");
    let q = e["damping"]["q"].as_f64().unwrap();
    assert!(close(q, 2.2e7, 0.02), "{q}");
}

/// Thesis sec. 6.3.4 and 6.3.2 through the CLI.
#[test]
fn esd_thesis_numbers() {
    let (ok, out, err) = run(&["esd", "examples/electrostatic/aigo_actuator.toml", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f = v["force_at_bias_n"].as_f64().unwrap();
    assert!((f + 75e-6).abs() < 1e-12, "{f}");
    assert_eq!(v["voltage_range_v"], serde_json::json!([280.0, 720.0]));
    let pc = &v["pitch_coupling"];
    let f0 = pc["max_force_n"][0].as_f64().unwrap();
    assert!((f0 / 9.5e-6 - 1.0).abs() < 0.01, "{f0}");
    let d = &v["drive_matrix"];
    assert_eq!(d.as_array().unwrap().len(), 4);
}

#[test]
fn bad_inputs_are_clear_errors_not_panics() {
    let cases = [
        (
            COMB.replace("distance = \"1 mm\"", "distance = \"0 mm\""),
            "test_mass.distance",
        ),
        (COMB.replace("eps_r = 4.5", "eps_r = 0"), "substrate.eps_r"),
        (COMB.replace("gap = \"3 mm\"", "gap = \"0 mm\""), "overlap"),
        (
            COMB.replace("min_size = \"0.1 mm\"", "min_size = \"0.6 mm\""),
            "mesh.min_size",
        ),
        (
            COMB.replace("distance = \"1 mm\"", "distance = \"4 kg\""),
            "expected a length",
        ),
    ];
    for (k, (text, needle)) in cases.iter().enumerate() {
        let f = temp_file(&format!("bad{k}.toml"), text);
        let (ok, _, err) = run(&["field", f.to_str().unwrap()]);
        assert!(!ok, "case {k} should fail");
        assert!(err.contains(needle), "case {k}: {err}");
        assert!(!err.contains("panicked"), "case {k}: {err}");
    }
}

/// The text output has labelled lines, not JSON fragments, and no `-0`
/// (issue 11 item 9).
#[test]
fn esd_text_output_is_labelled_lines() {
    let (ok, out, err) = run(&["esd", "examples/electrostatic/aigo_actuator.toml"]);
    assert!(ok, "{err}");
    assert!(!out.contains('{') && !out.contains("-0.0000"), "{out}");
    for want in [
        "pendulum 0.9100 Hz",
        "resistive damping (eq. 6.1 redone): Q = 5.418e6",
        "pitch coupling: kappa = 1.8950 N m/rad",
        "displacement noise 1.317e-9 m/sqrt(Hz)",
    ] {
        assert!(out.contains(want), "missing {want:?} in\n{out}");
    }
}
