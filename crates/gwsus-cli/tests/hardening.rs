//! Issue 15 end to end: absurd and non-finite inputs are errors that name
//! the field, the value and the valid range (exit 1, fast); no NaN or
//! infinity reaches an exit-0 result; output folders are written safely
//! (docs/reliability.md).

mod common;

use common::{root, run, temp_dir};
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// Run `gwsus` from the workspace root; require exit code 1 within 2 s
/// (the bound: these are parse-time errors, milliseconds in
/// practice) and return stderr.
fn rejects(args: &[&str]) -> String {
    let t = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_gwsus"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the gwsus binary runs");
    let dt = t.elapsed();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "gwsus {args:?}: {stderr}");
    assert!(dt < Duration::from_secs(2), "gwsus {args:?} took {dt:?}");
    stderr
}

fn has_all(text: &str, parts: &[&str]) {
    for p in parts {
        assert!(text.contains(p), "{p:?} not in:\n{text}");
    }
}

#[test]
fn overflow_after_unit_scaling_is_rejected() {
    // 1e308 is a finite double, 1e308 km is not: the check runs after the
    // unit's scale (it used to run before and let infinity through).
    let e = rejects(&[
        "report",
        "examples/aigo.toml",
        "--set",
        "suspension.profile.ribbon.thickness=\"1e308 km\"",
    ]);
    has_all(&e, &["thickness", "1e308 km", "not a finite number"]);
}

#[test]
fn chapter2_report_rejects_absurd_mass_and_thickness() {
    // Was: a pendulum at 2.4e73 Hz, exit 0.
    let e = rejects(&[
        "report",
        "examples/aigo.toml",
        "--set",
        "suspension.mass=\"1e-300 kg\"",
    ]);
    has_all(&e, &["mass", "1e-300 kg", "1 ng to 1000 t"]);
    // Was: NaN everywhere, exit 0.
    let e = rejects(&[
        "report",
        "examples/aigo.toml",
        "--set",
        "ribbon.thickness=\"1e300 um\"",
    ]);
    has_all(&e, &["thickness", "1e300 um", "1 nm to 1 km"]);
    // a plain number (SI) in a dimensioned field gets the same check
    let e = rejects(&[
        "report",
        "examples/aigo.toml",
        "--set",
        "suspension.mass=1e-300",
    ]);
    has_all(&e, &["mass", "1e-300", "1 ng to 1000 t"]);
}

#[test]
fn field_rejects_a_vanishing_voltage() {
    // Was: capacitance NaN pF, exit 0.
    let e = rejects(&[
        "field",
        "examples/electrostatic/thesis_comb.toml",
        "--set",
        "voltage=\"1e-300 V\"",
    ]);
    has_all(&e, &["voltage", "1e-300 V", "1 nV to 1 MV"]);
}

#[test]
fn assembly_report_rejects_absurd_body_mass_and_spot() {
    let e = rejects(&[
        "report",
        "examples/assembly/aigo.toml",
        "--set",
        "body.1.mass=\"1e-300 kg\"",
    ]);
    has_all(&e, &["mass", "1e-300 kg", "1 ng to 1000 t"]);
    let e = rejects(&[
        "report",
        "examples/assembly/aigo.toml",
        "--set",
        "readout.spot.2=\"1e300 mm\"",
    ]);
    has_all(&e, &["spot", "1e300 mm", "1 nm to 1 km"]);
}

#[test]
fn filter_dc_gain_with_a_pole_at_the_origin_is_infinite() {
    // 1/s at s = 0 is infinite (it printed NaN, and null in JSON).
    let (ok, out, err) = run(&["filter", "zpk([],[0],1)"]);
    assert!(ok, "{err}");
    assert!(
        out.contains("DC gain:        inf (pole at the origin)"),
        "{out}"
    );
    assert!(!out.contains("NaN"), "{out}");
    let (ok, out, err) = run(&["filter", "--json", "zpk([],[0],-1)"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["dc_gain"], "-inf");
    // a finite DC gain stays a number: 2/(s + 4) -> 0.5, exact in binary
    let (ok, out, err) = run(&["filter", "--json", "zpk([],[-4],2,\"s\")"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["dc_gain"], 0.5);
    // a zero pair on the axis at exactly 1 Hz (s = +-i 2 pi): |H| = 0 there,
    // so -inf dB, written as "-inf" (serde_json would have written null)
    let (ok, out, err) = run(&[
        "filter",
        "--json",
        "zpk([i*6.283185307179586;-i*6.283185307179586],[],1,\"s\")",
        "--freq",
        "1",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["response"]["magnitude"][0], 0.0);
    assert_eq!(v["response"]["magnitude_db"][0], "-inf");
}

/// Every entry of `dir` (names), sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[cfg(unix)]
#[test]
fn report_refuses_to_write_through_a_planted_symlink() {
    let base = temp_dir("hardening-symlink");
    let outside = base.join("outside.txt");
    std::fs::write(&outside, "keep me").unwrap();
    let dir = base.join("out");
    // a first, good run
    let d = dir.to_str().unwrap();
    let (ok, _, err) = run(&["report", "examples/aigo.toml", "--out", d]);
    assert!(ok, "{err}");
    let loss_before = std::fs::read_to_string(dir.join("loss.csv")).unwrap();
    // plant a link at one of the report's files (written late in the run)
    std::fs::remove_file(dir.join("summary.md")).unwrap();
    std::os::unix::fs::symlink(&outside, dir.join("summary.md")).unwrap();
    // a changed model, so that every file would change
    let e = rejects(&[
        "report",
        "examples/aigo.toml",
        "--set",
        "suspension.mass=\"5 kg\"",
        "--out",
        d,
    ]);
    has_all(&e, &["summary.md", "symbolic link"]);
    assert_eq!(std::fs::read_to_string(&outside).unwrap(), "keep me");
    // the earlier set is intact: nothing half-written, no temporaries
    assert_eq!(
        std::fs::read_to_string(dir.join("loss.csv")).unwrap(),
        loss_before
    );
    assert!(dir.join("report.json").is_file());
    assert!(
        listing(&dir).iter().all(|n| !n.contains("tmp")),
        "{:?}",
        listing(&dir)
    );
    assert_eq!(listing(&base), vec!["out", "outside.txt"]);
    std::fs::remove_dir_all(&base).unwrap();
}

#[cfg(unix)]
#[test]
fn report_refuses_a_dangling_link() {
    let base = temp_dir("hardening-dangling");
    let dir = base.join("out");
    std::fs::create_dir_all(&dir).unwrap();
    let target = base.join("created-outside.json");
    std::os::unix::fs::symlink(&target, dir.join("report.json")).unwrap();
    let e = rejects(&[
        "report",
        "examples/aigo.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    has_all(&e, &["report.json", "symbolic link"]);
    assert!(!target.exists(), "a file was created through the link");
    assert_eq!(listing(&base), vec!["out"]);
    // only the link itself in DIR: the files written before the refusal
    // were temporaries and are gone
    assert_eq!(listing(&dir), vec!["report.json"]);
    std::fs::remove_dir_all(&base).unwrap();
}

#[test]
fn loop_plot_refuses_a_traversal_name() {
    let base = temp_dir("hardening-traversal");
    let dir = base.join("a").join("b").join("c");
    // the folder the name walks through exists, so the path would resolve
    std::fs::create_dir_all(dir.join("noise_x")).unwrap();
    let e = rejects(&[
        "loop",
        "examples/control/local_horizontal.toml",
        "--set",
        "noise.seismic.name=\"x/../../../escaped\"",
        "--plot",
        dir.to_str().unwrap(),
    ]);
    has_all(&e, &["noise_x/../../../escaped.svg", "'..'"]);
    assert_eq!(listing(&base), vec!["a"]);
    assert_eq!(listing(&base.join("a")), vec!["b"]);
    assert_eq!(listing(&base.join("a").join("b")), vec!["c"]);
    assert_eq!(listing(&dir), vec!["noise_x"]);
    assert!(listing(&dir.join("noise_x")).is_empty());
    std::fs::remove_dir_all(&base).unwrap();
}

#[test]
fn modes_shapes_rerun_removes_stale_mode_files() {
    let base = temp_dir("hardening-stale");
    let d = base.join("shapes");
    let ds = d.to_str().unwrap();
    let file = "examples/elements/table-3.2-fused-silica-fibre.toml";
    let (ok, _, err) = run(&["modes", file, "--fmax", "2000", "--shapes", ds]);
    assert!(ok, "{err}");
    let first: Vec<String> = listing(&d)
        .into_iter()
        .filter(|n| n.starts_with("mode-"))
        .collect();
    // a stray numbered file of an older version (no manifest entry) and a
    // user file that is not the command's pattern
    std::fs::write(d.join("mode-999.csv"), "old").unwrap();
    std::fs::write(d.join("notes.txt"), "mine").unwrap();
    let (ok, _, err) = run(&["modes", file, "--fmax", "1000", "--shapes", ds]);
    assert!(ok, "{err}");
    let second: Vec<String> = listing(&d)
        .into_iter()
        .filter(|n| n.starts_with("mode-"))
        .collect();
    assert!(
        !second.is_empty() && second.len() < first.len(),
        "{first:?} -> {second:?}"
    );
    assert!(second.iter().all(|n| first.contains(n)));
    assert!(
        err.contains("removed") && err.contains("mode-999.csv"),
        "{err}"
    );
    assert!(err.contains("replaced"), "{err}");
    assert_eq!(
        std::fs::read_to_string(d.join("notes.txt")).unwrap(),
        "mine"
    );
    std::fs::remove_dir_all(&base).unwrap();
}

// ---- issue 15 items 2, 5 and 6: sizes, field names, strict schemas ----

/// A copy of an example with `from` replaced by `to` (once), in a temp
/// folder next to nothing else; returns its path.
fn edited(name: &str, example: &str, from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(root().join(example)).unwrap();
    assert!(text.contains(from), "{from:?} not in {example}");
    let dir = temp_dir(&format!("hardening-{name}"));
    let p = dir.join(Path::new(example).file_name().unwrap());
    std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
    p.display().to_string()
}

#[test]
fn loop_point_counts_are_bounded_before_allocation() {
    // Was: an abort (1e9 points) and a capacity-overflow panic (2^62).
    for n in ["1000000000", "4611686018427387904"] {
        let e = rejects(&[
            "loop",
            "examples/control/yaw.toml",
            "--set",
            &format!("analysis.freq.points={n}"),
        ]);
        has_all(
            &e,
            &[
                "examples/control/yaw.toml",
                "analysis.freq.points",
                n,
                "2 to 1000000",
                "bytes",
            ],
        );
    }
    let e = rejects(&["filter", "zpk([],[10],1)", "--freq", "1:100000000:10"]);
    has_all(&e, &["--freq", "100000000 points", "limit of 1000000"]);
}

#[test]
fn field_solver_sizes_are_refused_with_the_mesh_estimate() {
    let f = "examples/electrostatic/thesis_comb.toml";
    // Was: a crash (1e9 electrodes) - now the schema's count range.
    let e = rejects(&["field", f, "--set", "electrodes.comb.count=1000000000"]);
    has_all(
        &e,
        &[
            f,
            "electrodes.comb.count",
            "1000000000",
            "a count from 2 to 100000",
        ],
    );
    // Was: a hang (1e5 electrodes) and crashes (box 1e9 widths): the mesh
    // estimate, before any geometry is built.
    for (set, value) in [
        (
            "electrodes.comb.count=100000",
            "electrodes.comb.count = 100000",
        ),
        ("box.size=1e9", "box.size = 1000000000"),
    ] {
        let e = rejects(&["field", f, "--set", set]);
        has_all(
            &e,
            &[f, value, "an estimated", "nodes, over the limit of 4000000"],
        );
    }
    let e = rejects(&["field", f, "--set", "study.box_sizes=[1.5, 1e9]"]);
    has_all(&e, &[f, "study.box_sizes = 1000000000", "an estimated"]);
}

#[test]
fn an_untabulated_or_impossible_temperature_blames_model_temperature() {
    for t in ["0 K", "-300 K"] {
        let p = edited(
            "temp0",
            "examples/assembly/aigo.toml",
            "temperature = \"300 K\"",
            &format!("temperature = \"{t}\""),
        );
        let e = rejects(&["modes", &p]);
        has_all(&e, &[&p, "temperature", t, "above 0"]);
        assert!(!e.contains("not tabulated"), "{e}");
    }
    // a possible temperature the material table lacks: the temperature is
    // at fault, and the message says what would be valid
    let p = edited(
        "temp5",
        "examples/assembly/aigo.toml",
        "temperature = \"300 K\"",
        "temperature = \"5 K\"",
    );
    let e = rejects(&["modes", &p]);
    has_all(
        &e,
        &[
            &p,
            "model.temperature",
            "5 K",
            "300 K",
            "20 K",
            "[[material]]",
        ],
    );
}

#[test]
fn an_unknown_body_reference_names_the_value_given() {
    let p = edited(
        "body",
        "examples/assembly/aigo.toml",
        "bottom = { body = \"tm\"",
        "bottom = { body = \"tmx\"",
    );
    let e = rejects(&["modes", &p]);
    has_all(&e, &[&p, "bottom.body", "\"tmx\"", "bodies: ground, tm"]);
}

#[test]
fn an_unknown_key_in_a_filter_table_is_an_error_naming_the_valid_keys() {
    // Was: `q = 0.7` on a low-pass accepted and ignored.
    let p = edited(
        "filterq",
        "examples/control/initial_lock.toml",
        "f = \"0.2 Hz\"\norder = 9\n",
        "f = \"0.2 Hz\"\norder = 9\nq = 0.7\n",
    );
    let e = rejects(&["loop", &p]);
    has_all(&e, &[&p, "unknown field `q`", "`f`", "`order`"]);
}

#[test]
fn a_fixed_length_array_must_have_its_exact_length() {
    // Was: the 4th entry of an attachment point dropped silently.
    let p = edited(
        "at4",
        "examples/assembly/aigo.toml",
        "at = [\"5 mm\", \"75 mm\", \"300 mm\"]",
        "at = [\"5 mm\", \"75 mm\", \"300 mm\", \"1 mm\"]",
    );
    let e = rejects(&["modes", &p]);
    has_all(
        &e,
        &[&p, "at = [", "invalid length 4, expected exactly 3 entries"],
    );
}

#[test]
fn counts_and_ratios_out_of_range_are_refused_with_the_valid_range() {
    let e = rejects(&[
        "report",
        "examples/aigo.toml",
        "--set",
        "suspension.n_elements=4611686018427387904",
    ]);
    has_all(
        &e,
        &[
            "examples/aigo.toml",
            "suspension.n_elements",
            "4611686018427387904",
            "1 to 10000",
        ],
    );
    let out = temp_dir("hardening-coupling");
    let e = rejects(&[
        "study",
        "materials",
        "--coupling",
        "2",
        "--out",
        &out.display().to_string(),
    ]);
    has_all(&e, &["--coupling", "2", "0 to 1"]);
    assert_eq!(
        std::fs::read_dir(&out).unwrap().count(),
        0,
        "nothing written"
    );
}

#[test]
fn an_implausible_material_value_warns_and_an_impossible_one_is_an_error() {
    let base = "[[material]]\nname = \"niobium\"\nbase = \"niobium\"\n";
    // 5e12 Pa: possible for the reader, five times diamond's modulus
    let p = edited(
        "e5e12",
        "examples/assembly/aigo.toml",
        "[[body]]",
        &format!("{base}youngs_modulus = \"5e12 Pa\"\n\n[[body]]"),
    );
    let (ok, _, err) = run(&["modes", &p, "--fmax", "5"]);
    assert!(ok, "{err}");
    has_all(
        &err,
        &[
            "warning:",
            &p,
            "niobium",
            "youngs_modulus = 5e12",
            "known solids",
        ],
    );
    // 1e20 Pa: beyond the reader's range for a modulus, an error
    let p = edited(
        "e1e20",
        "examples/assembly/aigo.toml",
        "[[body]]",
        &format!("{base}youngs_modulus = 1e20\n\n[[body]]"),
    );
    let e = rejects(&["modes", &p]);
    has_all(&e, &[&p, "youngs_modulus", "1e20"]);
}

#[test]
fn damping_angles_and_noise_have_ranges() {
    for (set, field) in [
        ("time.offset_p=2", "time.offset_p"),
        ("time.offset_y=-1e300", "time.offset_y"),
        ("sensor.voltage_noise=1e10", "sensor.voltage_noise"),
    ] {
        let e = rejects(&[
            "damping",
            "examples/electrostatic/aigo_damping.toml",
            "--set",
            set,
        ]);
        has_all(&e, &["examples/electrostatic/aigo_damping.toml", field]);
    }
}

#[test]
fn duplicate_names_are_errors() {
    // two [[noise]] tables of one name (they share a JSON key and a plot file)
    let text = std::fs::read_to_string(root().join("examples/control/initial_lock.toml")).unwrap();
    let i = text.find("[[noise]]").unwrap();
    let j = text[i + 1..]
        .find("[[noise]]")
        .map_or(text.len(), |j| i + 1 + j);
    let dir = temp_dir("hardening-dupnoise");
    let p = dir.join("initial_lock.toml");
    std::fs::write(&p, format!("{text}\n{}", &text[i..j])).unwrap();
    let p = p.display().to_string();
    let e = rejects(&["loop", &p]);
    has_all(&e, &[&p, "name = \"seismic\"", "two [[noise]] tables"]);
    // a [[material]] defined twice at one temperature
    let m = "[[material]]\nname = \"niobium\"\nbase = \"niobium\"\nloss_bulk = 1e-7\n\n";
    let p = edited(
        "dupmat",
        "examples/assembly/aigo.toml",
        "[[body]]",
        &format!("{m}{m}[[body]]"),
    );
    let e = rejects(&["modes", &p]);
    has_all(&e, &[&p, "niobium", "defined twice"]);
    // a body twice
    let text = std::fs::read_to_string(root().join("examples/assembly/aigo.toml")).unwrap();
    let (i, j) = (
        text.find("[[body]]").unwrap(),
        text.find("[[element]]").unwrap(),
    );
    let dir = temp_dir("hardening-dupbody");
    let p = dir.join("aigo.toml");
    std::fs::write(&p, format!("{}{}{}", &text[..j], &text[i..j], &text[j..])).unwrap();
    let p = p.display().to_string();
    let e = rejects(&["modes", &p]);
    has_all(&e, &[&p, "body.tm", "duplicate name"]);
}
