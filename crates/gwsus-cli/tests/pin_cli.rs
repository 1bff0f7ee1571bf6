//! `gwsus pin` on the AIGO niobium peg and hook (thesis sec. 4.5), checked
//! against the thesis's contact areas, statics by hand, and its errors.

mod common;

use serde_json::Value;

const G: f64 = 9.80665;

fn pin(file: &str, sets: &[&str]) -> Value {
    let mut args = vec!["pin", file, "--json"];
    for s in sets {
        args.push("--set");
        args.push(s);
    }
    let (ok, out, err) = common::run(&args);
    assert!(ok, "{err}");
    serde_json::from_str(&out).unwrap()
}

fn f(v: &Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or_else(|| panic!("{k} in {v}"))
}

/// The thesis's areas (1.3e-7 and 2.3e-7 m^2, two significant figures, so
/// +-4 %). The inner one is matched by the assumed exposed length (one
/// number fitted, docs/pin.md); the outer one and the difference of the
/// two, `m g / (4 sigma_y)` whatever the geometry, are checks.
#[test]
fn aigo_peg_contact_areas_are_the_thesis_s() {
    let v = pin("examples/pin/aigo_niobium_peg.toml", &[]);
    let c = v["contacts"].as_array().unwrap();
    let (ai, ao) = (f(&c[0], "area_m2"), f(&c[1], "area_m2"));
    assert!((ai / 1.3e-7 - 1.0).abs() < 0.04, "inner {ai}");
    assert!((ao / 2.3e-7 - 1.0).abs() < 0.04, "outer {ao}");
    let w = 4.2 * G / 4.0;
    assert!(((ao - ai) - w / 105e6).abs() < 1e-12 * w / 105e6 * 1e3);
    // "approximately 0.4 mm by 0.4 mm"
    for x in c {
        let side = f(x, "square_side_m");
        assert!(side > 0.3e-3 && side < 0.5e-3, "{side}");
    }
    // the lever by hand: F_i = W a / b with a = 6 + 4/2 mm, b = 6 mm
    assert!((f(&c[0], "force_n") - w * 8.0 / 6.0).abs() < 1e-12 * w);
    // bending stress at the mouth, 32 W a / (pi d^3)
    let sigma = 32.0 * w * 8e-3 / (std::f64::consts::PI * 27e-9);
    assert!((f(&v, "max_bending_stress_pa") / sigma - 1.0).abs() < 1e-12);
}

/// The hook: a single contact carrying m g / (4 cos 20 deg), the element
/// stressed 1 / cos 20 deg = 1.064 times the vertical element's.
#[test]
fn hook_carries_the_angled_tension() {
    let v = pin("examples/pin/aigo_niobium_hook.toml", &[]);
    let t = 4.2 * G / 4.0 / 20f64.to_radians().cos();
    assert!((f(&v, "element_tension_n") / t - 1.0).abs() < 1e-12);
    let c = v["contacts"].as_array().unwrap();
    assert_eq!(c.len(), 1);
    assert!((f(&c[0], "area_m2") - t / 105e6).abs() < 1e-12 * t / 105e6);
    let peg = pin("examples/pin/aigo_niobium_peg.toml", &[]);
    let r = f(&v, "element_stress_pa") / f(&peg, "element_stress_pa");
    assert!((r - 1.0 / 20f64.to_radians().cos()).abs() < 1e-12);
}

/// A longer lever raises the inner force in proportion and the deflection
/// faster than the cube of the lever... at least monotonically; `--set`
/// reaches every field.
#[test]
fn set_moves_the_lever() {
    let a = pin("examples/pin/aigo_niobium_peg.toml", &[]);
    let b = pin(
        "examples/pin/aigo_niobium_peg.toml",
        &["pin.exposed_length=10 mm"],
    );
    assert!((f(&b, "lever_m") - 12e-3).abs() < 1e-15);
    let (fa, fb) = (
        f(&a["contacts"][0], "force_n"),
        f(&b["contacts"][0], "force_n"),
    );
    assert!((fb / fa - 12.0 / 8.0).abs() < 1e-12);
    assert!(f(&b, "end_deflection_m") > 2.0 * f(&a, "end_deflection_m"));
}

#[test]
fn out_writes_the_deflection_curve() {
    let dir = common::temp_dir("pin-out");
    let out = dir.join("o");
    let (ok, _, err) = common::run(&[
        "pin",
        "examples/pin/aigo_niobium_peg.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let csv = std::fs::read_to_string(out.join("deflection.csv")).unwrap();
    let rows: Vec<(f64, f64)> = csv
        .lines()
        .skip(1)
        .map(|l| {
            let mut it = l.split(',').map(|x| x.parse::<f64>().unwrap());
            (it.next().unwrap(), it.next().unwrap())
        })
        .collect();
    assert_eq!(rows.len(), 201);
    // the supports do not move; the free end moves as pin.json says
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("pin.json")).unwrap()).unwrap();
    assert!(rows[0].1.abs() < 1e-15);
    let at_mouth = rows.iter().find(|r| (r.0 - 6e-3).abs() < 1e-9).unwrap();
    assert!(at_mouth.1.abs() < 1e-12, "{at_mouth:?}");
    let end = rows.last().unwrap();
    assert!((end.1 - f(&j, "end_deflection_bending_m")).abs() < 1e-9 * end.1);
    for name in ["deflection.svg", "deflection.png"] {
        assert!(out.join(name).metadata().unwrap().len() > 1000, "{name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_pins_name_file_and_field() {
    let file = "examples/pin/aigo_niobium_peg.toml";
    for (set, want) in [
        (
            "pin.diameter=4 mm",
            "pin.diameter: 4.0000 mm is wider than the hole",
        ),
        (
            "pin.inserted_length=7 mm",
            "pin.inserted_length: 7.0000 mm is deeper",
        ),
        ("pin.variant=hok", "\"hok\" is not a variant"),
        (
            "pin.angle=10 deg",
            "pin.angle: is for variant = \"hook\" only",
        ),
        ("pin.material=unobtainium", "pin.material: unknown material"),
        ("load.pins=0", "load.pins = 0"),
        ("pin.exposed_length=-1 mm", "pin.exposed_length"),
        ("hole.loss=2", "hole.loss"),
        ("pin.colour=1", "unknown field `colour`"),
    ] {
        let (ok, _, err) = common::run(&["pin", file, "--set", set]);
        assert!(!ok, "{set} should fail");
        assert!(err.contains(file), "{set}: {err}");
        assert!(err.contains(want), "{set}: {err}");
    }
    let (ok, _, err) = common::run(&[
        "pin",
        "examples/pin/aigo_niobium_hook.toml",
        "--set",
        "pin.angle=85 deg",
    ]);
    assert!(!ok);
    assert!(err.contains("pin.angle") && err.contains("80 deg"), "{err}");
}

/// docs/pin.md quotes the worked example's output: it is the output.
#[test]
fn docs_quote_the_output() {
    let doc = std::fs::read_to_string(common::root().join("docs/pin.md")).unwrap();
    let start = doc.find("```text\n").unwrap() + 8;
    let quoted = &doc[start..start + doc[start..].find("```").unwrap()];
    let (ok, out, err) = common::run(&["pin", "examples/pin/aigo_niobium_peg.toml"]);
    assert!(ok, "{err}");
    assert_eq!(out, quoted);
}
