//! `gwsus loop` and `gwsus filter` end to end: the thesis examples, the JSON
//! schema, and bad input giving clear errors (never a panic).

use std::path::PathBuf;
use std::process::Command;

fn gwsus() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gwsus"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gwsus-control-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn json_of(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn local_horizontal_example_json() {
    let out = gwsus()
        .args(["loop", "--json"])
        .arg(root().join("examples/control/local_horizontal.toml"))
        .output()
        .unwrap();
    let v = json_of(&out);
    assert_eq!(v["stable"], true);
    let c = &v["crossings"][0];
    // python-control 0.10.2: 0.049204 Hz, 41.174 deg (validation/control).
    assert!((c["ugf_hz"].as_f64().unwrap() - 0.049204).abs() < 5e-5);
    assert!((c["phase_margin_deg"].as_f64().unwrap() - 41.174).abs() < 0.01);
    let g = &v["gain_margins"][0];
    assert!((g["gain_margin_db"].as_f64().unwrap() - 17.364).abs() < 0.01);
    assert!(g["frequency_hz"].as_f64().is_some());
    assert!(v["noise"][0]["rms_velocity_open"].as_f64().unwrap() > 0.0);
}

#[test]
fn initial_lock_example_reaches_thesis_rms() {
    let out = gwsus()
        .args(["loop", "--json"])
        .arg(root().join("examples/control/initial_lock.toml"))
        .output()
        .unwrap();
    let v = json_of(&out);
    assert_eq!(v["stable"], true);
    let c = &v["crossings"][0];
    assert!((40.0..60.0).contains(&c["ugf_hz"].as_f64().unwrap()));
    assert!((40.0..50.0).contains(&c["phase_margin_deg"].as_f64().unwrap()));
    // Thesis sec. 5.4.1: closed-loop RMS below 1e-14 m.
    assert!(v["noise"][0]["rms_closed"].as_f64().unwrap() < 1e-14);
}

#[test]
fn plots_are_written() {
    let dir = std::env::temp_dir().join(format!("gwsus-control-plots-{}", std::process::id()));
    let out = gwsus()
        .args(["loop"])
        .arg(root().join("examples/control/yaw.toml"))
        .arg("--plot")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in ["bode.svg", "nyquist.svg", "closed_loop.svg"] {
        let t = std::fs::read_to_string(dir.join(f)).unwrap();
        assert!(t.starts_with("<svg") && t.contains("<text"), "{f}");
    }
}

#[test]
fn filter_command_evaluates_and_converts() {
    let out = gwsus()
        .args([
            "filter",
            "zpk([1],[10],3,\"n\")",
            "--freq",
            "0.001,1e4",
            "--json",
        ])
        .output()
        .unwrap();
    let v = json_of(&out);
    let r = v["response"].as_array().unwrap();
    assert!((r[0]["mag"].as_f64().unwrap() - 3.0).abs() < 1e-5);
    assert!((r[1]["mag"].as_f64().unwrap() - 30.0).abs() < 0.01);
    assert!(v["foton"]["s"].as_str().unwrap().starts_with("zpk(["));
}

#[test]
fn bad_input_gives_clear_errors() {
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["filter".into(), "zpk([1],[2],x,\"n\")".into()],
            "malformed Foton",
        ),
        (
            vec![
                "filter".into(),
                "zpk([1],[2],1)".into(),
                "--freq".into(),
                "1:x:3".into(),
            ],
            "--freq",
        ),
    ];
    for (args, want) in cases {
        let out = gwsus().args(&args).output().unwrap();
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    // A sampled plant without the open-loop unstable pole count.
    let csv = tmp(
        "plant.csv",
        "freq_hz,re,im\n0.1,0.5,0\n1,0.2,-0.2\n10,0.001,-0.01\n",
    );
    let f = tmp("sampled.toml", "name = 's'\n[plant]\ncsv = 'plant.csv'\n");
    let _ = csv;
    let out = gwsus().args(["loop"]).arg(&f).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("open_loop_unstable_poles"), "{err}");
    // With the count declared it is judged.
    let f2 = tmp(
        "sampled2.toml",
        "name = 's'\n[plant]\ncsv = 'plant.csv'\n[analysis]\nopen_loop_unstable_poles = 0\n",
    );
    let v = json_of(&gwsus().args(["loop", "--json"]).arg(&f2).output().unwrap());
    assert_eq!(v["stable"], true);
    assert_eq!(v["crossings"].as_array().unwrap().len(), 0);
    // Mismatched grids: the analysis grid differs from the CSV grid.
    let f3 = tmp(
        "sampled3.toml",
        "name = 's'\n[plant]\ncsv = 'plant.csv'\n[analysis]\nopen_loop_unstable_poles = 0\nfreq = { start = '0.1 Hz', stop = '10 Hz', points = 5 }\n",
    );
    let out = gwsus().args(["loop"]).arg(&f3).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("grids differ"));
    // A loop with no crossing: explicit empty lists.
    let f4 = tmp(
        "nocross.toml",
        "name = 'n'\n[plant]\nfoton = 'zpk([],[1],0.5,\"n\")'\n",
    );
    let v = json_of(&gwsus().args(["loop", "--json"]).arg(&f4).output().unwrap());
    assert_eq!(v["crossings"].as_array().unwrap().len(), 0);
    assert_eq!(v["stable"], true);
}

#[test]
fn suspension_model_loop_matches_the_pendulum_loop() {
    // The eq. 5.6 hold on the 6-DOF AIGO suspension model (exact response,
    // Nyquist) against the same loop on the closed-form pendulum plant.
    let run = |name: &str| {
        json_of(
            &gwsus()
                .args(["loop", "--json"])
                .arg(root().join("examples/control").join(name))
                .output()
                .unwrap(),
        )
    };
    let s = run("aigo-suspension-loop.toml");
    let p = run("initial_lock.toml");
    assert_eq!(s["stable"], true);
    assert_eq!(s["method"], "nyquist");
    let (cs, cp) = (&s["crossings"][0], &p["crossings"][0]);
    let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
    assert!((f(cs, "ugf_hz") - f(cp, "ugf_hz")).abs() < 2e-3 * f(cp, "ugf_hz"));
    assert!((f(cs, "phase_margin_deg") - f(cp, "phase_margin_deg")).abs() < 0.2);
}

#[test]
fn suspension_model_loop_bad_dof_names_the_field() {
    let text = std::fs::read_to_string(root().join("examples/control/aigo-suspension-loop.toml"))
        .unwrap()
        .replace(
            "model = \"../assembly/aigo.toml\", from = \"tm.L\"",
            &format!(
                "model = \"{}\", from = \"tm.W\"",
                root().join("examples/assembly/aigo.toml").display()
            ),
        );
    let p = tmp("bad-suspension.toml", &text);
    let out = gwsus().args(["loop"]).arg(&p).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("plant.suspension.from"), "{err}");
}
