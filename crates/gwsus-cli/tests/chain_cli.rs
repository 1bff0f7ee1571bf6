//! `gwsus chain`: the 1-D chain of examples/assembly/quad-1d.toml from the
//! command line, checked against closed forms (the chain itself is checked
//! against pygwinc in crates/gwsus/tests/quad_pygwinc.rs).

mod common;

use serde_json::Value;
use std::f64::consts::PI;

const K_B: f64 = 1.380649e-23;

fn chain(freq: &str) -> Value {
    let (ok, out, err) = common::run(&[
        "chain",
        "examples/assembly/quad-1d.toml",
        "--freq",
        freq,
        "--json",
    ]);
    assert!(ok, "{err}");
    serde_json::from_str(&out).unwrap()
}

fn arr(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Between the pendulum modes (below 5 Hz) and the violin modes (near
/// 500 Hz) the test mass is a free mass to a force on it: |x/F| = 1/(m w^2),
/// corrected by the fibres' stiffness m g / L over m w^2 (2e-4 at 50 Hz).
#[test]
fn test_mass_is_a_free_mass_between_pendulum_and_violin_modes() {
    let v = chain("30,50,100");
    let m = v["model"]["stages"].as_array().unwrap().last().unwrap()["mass_kg"]
        .as_f64()
        .unwrap();
    assert!((m - 39.6).abs() < 1e-9, "test mass {m} kg");
    let f = arr(&v["frequency_hz"]);
    let h = arr(&v["longitudinal_tf"]["magnitude_m_per_n"]);
    for (f, h) in f.iter().zip(&h) {
        let free = 1.0 / (m * (2.0 * PI * f).powi(2));
        assert!((h / free - 1.0).abs() < 1e-3, "{f} Hz: {h} vs {free}");
    }
}

/// At one temperature the horizontal parts of the noise add up to the
/// fluctuation-dissipation value of the transfer function,
/// 4 k_B T |Im(x/F)| / w (docs of gwsus::isolation::chain1d): the stage
/// parts and the transfer function are computed separately.
#[test]
fn stage_parts_add_up_to_the_fdt_of_the_transfer_function() {
    let v = chain("2:25:400");
    let t = v["model"]["stages"][0]["temperature_k"].as_f64().unwrap();
    assert!(v["model"]["stages"]
        .as_array()
        .unwrap()
        .iter()
        .all(|s| s["temperature_k"].as_f64() == Some(t)));
    let f = arr(&v["frequency_hz"]);
    let im = arr(&v["longitudinal_tf"]["im"]);
    let stages = v["by_stage"].as_array().unwrap();
    assert_eq!(stages.len(), 4);
    for i in 0..f.len() {
        let h: f64 = stages
            .iter()
            .map(|s| s["horizontal_psd_m2_per_hz"][i].as_f64().unwrap())
            .sum();
        let fdt = 4.0 * K_B * t * im[i].abs() / (2.0 * PI * f[i]);
        assert!((h / fdt - 1.0).abs() < 1e-6, "{} Hz: {h} vs {fdt}", f[i]);
    }
}
