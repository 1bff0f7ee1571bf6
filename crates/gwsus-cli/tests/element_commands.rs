//! `gwsus modes` and `gwsus violin-noise` end to end on the example files.

mod common;

use std::process::Command;

fn example(name: &str) -> String {
    format!(
        "{}/../../examples/elements/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn modes_json_schema() {
    let out = Command::new(env!("CARGO_BIN_EXE_gwsus"))
        .args([
            "modes",
            &example("table-3.2-fused-silica-fibre.toml"),
            "--fmax",
            "5 kHz",
            "--motion",
            "bending",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 18); // 9 in x and 9 in y
    let mut last = 0.0;
    for (i, m) in modes.iter().enumerate() {
        assert_eq!(m["index"].as_u64().unwrap() as usize, i + 1);
        let f = m["frequency_hz"].as_f64().unwrap();
        assert!(f >= last);
        last = f;
        assert_eq!(m["motion"], "bending");
        assert!(m["direction"] == "x" || m["direction"] == "y");
        let d = m["dilution"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&d));
        assert!(m["loss_angle"].as_f64().unwrap() > 0.0);
        assert!(m["q"].as_f64().unwrap() > 0.0);
        assert_eq!(m["end_amplitude_sq_per_kg"].as_array().unwrap().len(), 2);
    }
    assert!((modes[0]["frequency_hz"].as_f64().unwrap() / 547.0 - 1.0).abs() < 0.003);
}

#[test]
fn violin_noise_and_bad_files() {
    let out = Command::new(env!("CARGO_BIN_EXE_gwsus"))
        .args([
            "violin-noise",
            &example("pendulum-with-test-mass.toml"),
            "--freq",
            "10, 100, 1 kHz",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let col = |k: &str| -> Vec<f64> {
        v[k].as_array()
            .unwrap_or_else(|| panic!("{k}"))
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    assert_eq!(col("frequency_hz"), [10.0, 100.0, 1000.0]);
    let (exact, modal) = (col("exact_m2_per_hz"), col("modal_m2_per_hz"));
    assert_eq!((exact.len(), modal.len()), (3, 3));
    assert!(exact.iter().chain(&modal).all(|&p| p > 0.0));
    assert_eq!(v["model"]["kind"], "element");
    // a bad file: a clear message naming the field, no panic
    let dir = std::env::temp_dir().join(format!("gwsus-element-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "[element]\nload = \"7 kg\"\n[[element.section]]\nlength = \"0 m\"\nmaterial = \"fused-silica\"\nfibre = { radius = \"236 um\" }\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gwsus"))
        .args(["modes", bad.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("section[0].length") && !err.contains("panicked"),
        "{err}"
    );
    // f_max below the first mode: an empty, valid result
    let out = Command::new(env!("CARGO_BIN_EXE_gwsus"))
        .args([
            "modes",
            &example("table-3.2-fused-silica-fibre.toml"),
            "--fmax",
            "100",
            "--motion",
            "bending",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["modes"].as_array().unwrap().len(), 0);
}

/// `--set` works on element files and loop files (as on every command that
/// reads a file), not
/// only on assembly models: four times the load doubles a string's violin
/// frequency (the 236 um fibre is string-like to 0.5 % at the fundamental);
/// a bad path is an error naming it.
#[test]
fn set_overrides_on_element_and_loop_files() {
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_gwsus"))
            .args(args)
            .output()
            .unwrap();
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).to_string(),
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    let file = example("table-3.2-fused-silica-fibre.toml");
    let first = |extra: &[&str]| -> f64 {
        let mut args = vec![
            "modes", &file, "--fmax", "2 kHz", "--motion", "bending", "--json",
        ];
        args.extend_from_slice(extra);
        let (ok, out, err) = run(&args);
        assert!(ok, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        v["modes"][0]["frequency_hz"].as_f64().unwrap()
    };
    let f1 = first(&[]);
    let f4 = first(&["--set", "element.load=\"29.6 kg\""]);
    assert!((f4 / f1 / 2.0 - 1.0).abs() < 5e-3, "{f1} -> {f4}");
    let (ok, _, err) = run(&[
        "modes",
        &file,
        "--fmax",
        "1 kHz",
        "--set",
        "element.colour=1",
    ]);
    assert!(!ok && err.contains("colour"), "{err}");
    // a loop file: ten times the loop gain moves the crossing up
    let lp = format!(
        "{}/../../examples/control/local_horizontal.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let ugf = |extra: &[&str]| -> f64 {
        let mut args = vec!["loop", &lp, "--json"];
        args.extend_from_slice(extra);
        let (ok, out, err) = run(&args);
        assert!(ok, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        v["crossings"][0]["ugf_hz"].as_f64().unwrap()
    };
    assert!(ugf(&["--set", "plant.dc_gain=10"]) > ugf(&[]));
    let (ok, _, err) = run(&["loop", &lp, "--set", "nowhere.x=1"]);
    assert!(!ok && err.contains("nowhere.x"), "{err}");
}

/// `modes --shapes`: columns named by what they hold, and the bending shape
/// mass-normalised. The first violin mode of this stiff string is
/// sqrt(2 / (mu L)) sin(pi z / L) away from the clamps, with mu = rho pi r^2
/// (236 um fused silica, L = 0.4 m); the clamps' bending boundary layers
/// (sqrt(EI/T) = 1.6 mm) change the amplitude and phase by about
/// 2 x 1.6 mm / L = 0.8 %, hence 2 % on the points between 0.05 and 0.35 m.
#[test]
fn mode_shape_files_are_named_and_mass_normalised() {
    let dir = common::temp_dir("shapes-norm");
    let d = dir.join("s");
    let (ok, _, err) = common::run(&[
        "modes",
        "examples/elements/table-3.2-fused-silica-fibre.toml",
        "--fmax",
        "1200",
        "--shapes",
        d.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let (ok, mats, _) = common::run(&["materials", "--json"]);
    assert!(ok);
    let mats: serde_json::Value = serde_json::from_str(&mats).unwrap();
    let rho = mats
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "fused-silica")
        .unwrap()["density_kg_m3"]
        .as_f64()
        .unwrap();
    let mu = rho * std::f64::consts::PI * 236e-6_f64.powi(2);
    let text = std::fs::read_to_string(d.join("mode-001.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("z_m,ux_per_rtkg,uy_per_rtkg"));
    let rows: Vec<[f64; 3]> = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    assert!(rows.len() > 20, "{} points", rows.len());
    let (l, pi) = (0.4, std::f64::consts::PI);
    let amp = (2.0 / (mu * l)).sqrt();
    let mut inner = 0;
    for r in rows.iter().filter(|r| r[0] > 0.05 && r[0] < 0.35) {
        inner += 1;
        let u = r[1].hypot(r[2]);
        let want = amp * (pi * r[0] / l).sin();
        assert!(
            (u / want - 1.0).abs() < 2e-2,
            "z = {} m: {u} vs {want}",
            r[0]
        );
    }
    assert!(inner >= 4, "{inner} points between 0.05 and 0.35 m");
    let _ = std::fs::remove_dir_all(&dir);
}
