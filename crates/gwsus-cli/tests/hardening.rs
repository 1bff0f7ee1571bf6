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
    assert_eq!(v["response"][0]["mag"], 0.0);
    assert_eq!(v["response"][0]["mag_db"], "-inf");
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
