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

/// The rows of `closed_loop`'s columns: one object per frequency with every
/// key (`frequency_hz`, `X_re`, ...).
fn rows_of(c: &serde_json::Value) -> Vec<serde_json::Value> {
    let o = c.as_object().expect("closed_loop is an object of columns");
    let n = o["frequency_hz"].as_array().unwrap().len();
    for (k, v) in o {
        assert_eq!(v.as_array().unwrap().len(), n, "column {k}");
    }
    (0..n)
        .map(|i| {
            serde_json::Value::Object(o.iter().map(|(k, v)| (k.clone(), v[i].clone())).collect())
        })
        .collect()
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
        // every plot also as PNG
        let png = std::fs::read(dir.join(f.replace(".svg", ".png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{f}");
    }
    // the open-loop Bode plot marks each unity-gain frequency with its
    // phase margin, and its phase axis is unwrapped
    let bode = std::fs::read_to_string(dir.join("bode.svg")).unwrap();
    assert!(
        bode.contains("UGF ") && bode.contains("phase margin"),
        "no UGF marker"
    );
    assert!(bode.contains("phase (deg, unwrapped)"));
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
    let r = v["response"]["magnitude"].as_array().unwrap();
    assert!((r[0].as_f64().unwrap() - 3.0).abs() < 1e-5);
    assert!((r[1].as_f64().unwrap() - 30.0).abs() < 0.01);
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
    // The closed loop at frequencies off the suspension's grid, from the
    // exact model there: the sensitivity within 1 % of the pendulum loop's
    // between its pendulum modes and the violin modes.
    let at = |name: &str| {
        json_of(
            &gwsus()
                .args(["loop", "--json", "--freq", "3.3,10.7,47,99"])
                .arg(root().join("examples/control").join(name))
                .output()
                .unwrap(),
        )["closed_loop"]
            .clone()
    };
    let (s, p) = (at("aigo-suspension-loop.toml"), at("initial_lock.toml"));
    for (a, b) in rows_of(&s).iter().zip(&rows_of(&p)) {
        let (x, y) = (f(a, "sensitivity_abs"), f(b, "sensitivity_abs"));
        assert!(
            (x - y).abs() < 1e-2 * y,
            "{}: {x} vs {y}",
            f(a, "frequency_hz")
        );
    }
}

/// The eq. 5.6 hold on the exact AIGO plant with violin notches designed
/// from the plant's own modes: the text output says stable (Nyquist) and
/// lists the notches; the JSON has `violin_notches` with every notched peak
/// below the asked -10 dB; without the notches (margin filter removed) the
/// same loop is unstable.
#[test]
fn suspension_model_loop_with_violin_notches_is_stable() {
    let file = root().join("examples/control/aigo-suspension-loop-notched.toml");
    let out = gwsus().args(["loop"]).arg(&file).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("stability: stable (nyquist)"), "{text}");
    assert!(
        text.contains("violin notch: group 1 (bending x) at 211.249207 Hz"),
        "{text}"
    );
    let j = json_of(
        &gwsus()
            .args(["loop", "--json"])
            .arg(&file)
            .output()
            .unwrap(),
    );
    assert_eq!(j["stable"], true);
    assert_eq!(j["nyquist"]["closed_loop_rhp_poles"], 0);
    let v = j["violin_notches"].as_array().unwrap();
    assert!(v.iter().filter(|g| !g["notch_q"].is_null()).count() >= 2);
    for g in v {
        assert!(g["notched_peak_db"].as_f64().unwrap() <= -10.0, "{g}");
    }
    let bare = std::fs::read_to_string(&file)
        .unwrap()
        .replace(
            "type = \"violin_notches\"",
            "type = \"gain\"\nvalue = 1.0\n#",
        )
        .replace("fmax = \"1 kHz\"\nmargin_db = 10", "")
        .replace(
            "../assembly/aigo.toml",
            &root()
                .join("examples/assembly/aigo.toml")
                .display()
                .to_string(),
        );
    let p = tmp("unnotched-exact.toml", &bare);
    let out = gwsus().args(["loop"]).arg(&p).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("stability: UNSTABLE, 4 closed-loop RHP poles (nyquist)"),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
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

/// The thesis eq. 5.6 loop of `initial_lock.toml` by hand: the plant
/// `dc w0^2/(s^2 + s w0/Q + w0^2)` (0.9099 Hz, Q 100, dc 0.007281) and `H =
/// 1e12 (w1/(s+w1))^9 ((s+w2)/w2)^10 (w3/(s+w3))^5`, w1,2,3 = 2 pi (0.2,
/// 1.5, 500) Hz.
fn initial_lock_by_hand(f: f64) -> (num_complex::Complex64, num_complex::Complex64) {
    use num_complex::Complex64 as C;
    let tau = std::f64::consts::TAU;
    let s = C::new(0.0, tau * f);
    let w0 = tau * 0.9099;
    let p = 0.007281 * w0 * w0 / (s * s + s * (w0 / 100.0) + w0 * w0);
    let (w1, w2, w3) = (tau * 0.2, tau * 1.5, tau * 500.0);
    let h = 1e12 * (w1 / (s + w1)).powi(9) * ((s + w2) / w2).powi(10) * (w3 / (s + w3)).powi(5);
    (p, h)
}

#[test]
fn loop_freq_gives_closed_loop_transfers() {
    let file = root().join("examples/control/initial_lock.toml");
    let v = json_of(
        &gwsus()
            .args(["loop", "--json", "--freq", "1:5:100"])
            .arg(&file)
            .output()
            .unwrap(),
    );
    let rows = &rows_of(&v["closed_loop"]);
    assert_eq!(rows.len(), 5);
    let stems = [
        "plant",
        "controller",
        "open_loop",
        "sensitivity",
        "complementary_sensitivity",
        "closed_loop_plant",
        "closed_loop_controller",
    ];
    let num = |r: &serde_json::Value, k: &str| r[k].as_f64().unwrap_or_else(|| panic!("{k}"));
    for (i, r) in rows.iter().enumerate() {
        let keys = r.as_object().unwrap();
        assert_eq!(keys.len(), 1 + 4 * stems.len(), "{keys:?}");
        // FLO:NPOINTS:FHI: 1, 10^0.5, 10, 10^1.5, 100 Hz
        let f = num(r, "frequency_hz");
        let want_f = 10f64.powf(i as f64 / 2.0);
        assert!((f - want_f).abs() <= 1e-14 * want_f, "{f}");
        for k in stems {
            // the plant's units y/u, the controller's u/y; L, S, T none
            let u = match k {
                "plant" | "closed_loop_plant" => "_y_per_u",
                "controller" | "closed_loop_controller" => "_u_per_y",
                _ => "",
            };
            for suffix in ["re", "im", "abs"] {
                let key = format!("{k}_{suffix}{u}");
                assert!(keys.contains_key(&key), "{key}");
            }
            assert!(
                keys.contains_key(&format!("{k}_phase_deg")),
                "{k}_phase_deg"
            );
        }
        // against the loop by hand, 1e-9 relative
        let (p, h) = initial_lock_by_hand(f);
        let l = p * h;
        for (k, w) in [
            ("sensitivity", 1.0 / (1.0 + l)),
            ("complementary_sensitivity", l / (1.0 + l)),
            ("closed_loop_plant", p / (1.0 + l)),
            ("closed_loop_controller", h / (1.0 + l)),
        ] {
            // the units of P/(1+L) are the plant's (y/u), of H/(1+L) the
            // controller's (u/y); S and T are dimensionless
            let u = match k {
                "closed_loop_plant" => "_y_per_u",
                "closed_loop_controller" => "_u_per_y",
                _ => "",
            };
            let got = num_complex::Complex64::new(
                num(r, &format!("{k}_re{u}")),
                num(r, &format!("{k}_im{u}")),
            );
            assert!(
                (got - w).norm() <= 1e-9 * w.norm(),
                "{k} at {f} Hz: {got} vs {w}"
            );
            assert!((num(r, &format!("{k}_abs{u}")) - w.norm()).abs() <= 1e-9 * w.norm());
            let dphi = (num(r, &format!("{k}_phase_deg")) - w.arg().to_degrees() + 180.0)
                .rem_euclid(360.0)
                - 180.0;
            assert!(dphi.abs() < 1e-6, "{k} phase at {f} Hz");
        }
    }
    // one value against the library, bit for bit (JSON numbers round-trip)
    let spec =
        gwsus::model::loopfile::LoopSpec::from_toml(&std::fs::read_to_string(&file).unwrap())
            .unwrap();
    let f = num(&rows[2], "frequency_hz");
    let lib = spec
        .closed_loop_at(&|_: &str| unreachable!("no files"), &[f])
        .unwrap()[0];
    assert_eq!(num(&rows[2], "sensitivity_re"), lib.sensitivity.re);
    assert_eq!(num(&rows[2], "sensitivity_im"), lib.sensitivity.im);
    // without --freq there is no closed_loop key
    let v = json_of(
        &gwsus()
            .args(["loop", "--json"])
            .arg(&file)
            .output()
            .unwrap(),
    );
    assert!(v.get("closed_loop").is_none());
}

#[test]
fn loop_freq_bad_specs_name_the_flag() {
    let file = root().join("examples/control/initial_lock.toml");
    for spec in ["0", "5:1", "abc", "1:2:3:4", "", "-3"] {
        let out = gwsus()
            .args(["loop", "--freq", spec])
            .arg(&file)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{spec}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("error: --freq"), "{spec}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    // a CSV plant: interpolated inside its table, refused outside, naming --freq
    tmp(
        "cl_plant.csv",
        "freq_hz,re,im\n0.1,0.5,0\n1,0.2,-0.2\n10,0.001,-0.01\n",
    );
    let f = tmp(
        "cl_sampled.toml",
        "name = 's'\n[plant]\ncsv = 'cl_plant.csv'\n[analysis]\nopen_loop_unstable_poles = 0\n",
    );
    let v = json_of(
        &gwsus()
            .args(["loop", "--json", "--freq", "0.1,1,3"])
            .arg(&f)
            .output()
            .unwrap(),
    );
    let rows = &rows_of(&v["closed_loop"]);
    // at a sample: the sample itself, S = 1/(1 + P) (no filter: H = 1)
    let s = 1.0 / num_complex::Complex64::new(1.2, -0.2);
    assert!((rows[1]["sensitivity_re"].as_f64().unwrap() - s.re).abs() < 1e-15);
    assert!((rows[1]["sensitivity_im"].as_f64().unwrap() - s.im).abs() < 1e-15);
    let out = gwsus()
        .args(["loop", "--freq", "20"])
        .arg(&f)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--freq") && err.contains("20 Hz is outside"),
        "{err}"
    );
}

#[test]
fn loop_plot_writes_closed_loop_csv_and_plant_plot() {
    let dir = std::env::temp_dir().join(format!("gwsus-control-cl-{}", std::process::id()));
    let out = gwsus()
        .args(["loop", "--freq", "2,20,200", "--plot"])
        .arg(&dir)
        .arg(root().join("examples/control/initial_lock.toml"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let t = std::fs::read_to_string(dir.join("closed_loop_plant.svg")).unwrap();
    assert!(t.starts_with("<svg") && t.contains("<text"));
    let csv = std::fs::read_to_string(dir.join("closed_loop.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 4, "{csv}");
    assert!(lines[0].starts_with(
        "frequency_hz,plant_re_y_per_u,plant_im_y_per_u,plant_abs_y_per_u,plant_phase_deg,"
    ));
    assert!(
        lines[0].ends_with("closed_loop_controller_abs_u_per_y,closed_loop_controller_phase_deg")
    );
    assert_eq!(lines[0].split(',').count(), 29);
    let row: Vec<f64> = lines[2].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(row[0], 20.0);
    let (p, h) = initial_lock_by_hand(20.0);
    let s = 1.0 / (1.0 + p * h);
    // sensitivity_re, _im: columns 13, 14
    assert!((row[13] - s.re).abs() <= 1e-9 * s.norm() && (row[14] - s.im).abs() <= 1e-9 * s.norm());
    let _ = std::fs::remove_dir_all(&dir);
}

/// An unstable loop gets no closed-loop RMS in the table (it had one, right
/// under "UNSTABLE"; issue 11 item 9): the eq. 5.6 loop with 10x its gain.
#[test]
fn an_unstable_loop_prints_no_closed_loop_rms() {
    let file = root().join("examples/control/initial_lock.toml");
    let out = gwsus()
        .args(["loop", "--set", "filter[1].value=1e13"])
        .arg(&file)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("UNSTABLE"), "{text}");
    let line = text
        .lines()
        .find(|l| l.starts_with("noise seismic"))
        .unwrap();
    assert!(
        line.contains("closed none (closed loop unstable)") && line.contains("rms open 8.08"),
        "{line}"
    );
}
