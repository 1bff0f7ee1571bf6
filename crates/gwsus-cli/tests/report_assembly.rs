//! `gwsus report` on the 6-DOF assembly model (the default, embedded AIGO
//! model): files, JSON schema, and the physics checked against closed forms
//! computed here from the model's parameters (thesis secs. 2.3 and 6.2).

mod common;

use common::{fails, gwsus, ok, rows, temp_dir};
use serde_json::Value;
use std::f64::consts::PI;

const CH2_AIGO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/aigo.toml");
const AIGO: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/assembly/aigo.toml"
);

// The AIGO model (examples/assembly/aigo.toml, thesis sec. 6.2) and standard
// constants, restated independently of the code.
const M: f64 = 4.2; // kg
const L: f64 = 0.300; // m
const N: f64 = 4.0;
const WIDTH: f64 = 3e-3;
const THICK: f64 = 25e-6;
const E_NB: f64 = 105e9; // Pa, niobium (docs/thesis-errata.md)
const RHO_NB: f64 = 8570.0; // kg/m^3
const G: f64 = 9.80665;
const KB: f64 = 1.380649e-23;
const TEMP: f64 = 300.0;

fn report(args: &[&str], name: &str) -> (Value, std::path::PathBuf) {
    let out = temp_dir(name);
    let mut a = vec!["report", "--out", out.to_str().unwrap(), "--json"];
    a.extend_from_slice(args);
    let v: Value = serde_json::from_str(&ok(&a)).expect("report --json is JSON");
    (v, out)
}

fn f(v: &Value, path: &str) -> f64 {
    let mut x = v;
    for k in path.split('.') {
        x = match k.parse::<usize>() {
            Ok(i) => &x[i],
            Err(_) => &x[k],
        };
    }
    x.as_f64()
        .unwrap_or_else(|| panic!("{path} is not a number: {x}"))
}

fn noise_at(v: &Value, hz: f64) -> Value {
    rows(&v["noise"])
        .into_iter()
        .find(|r| (r["frequency_hz"].as_f64().unwrap() - hz).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no noise row at {hz} Hz"))
}

#[test]
fn default_report_writes_every_file_and_the_schema() {
    let (v, out) = report(&[], "asm-report-files");
    for name in [
        "equilibrium.csv",
        "modes.csv",
        "noise.csv",
        "noise.svg",
        "noise.png",
        "noise_by_element.svg",
        "noise_by_element.png",
        "transfer.csv",
        "transfer.svg",
        "transfer.png",
        "spot_offset.csv",
        "spot_offset.svg",
        "spot_offset.png",
        "spot_spectra.csv",
        "spot_spectra.svg",
        "spot_spectra.png",
        "summary.md",
        "report.json",
    ] {
        let p = out.join(name);
        assert!(
            p.metadata().map(|m| m.len() > 100).unwrap_or(false),
            "{name} missing or empty"
        );
        assert!(
            v["files"]
                .as_array()
                .unwrap()
                .iter()
                .any(|x| x.as_str().unwrap().ends_with(name)),
            "{name} not listed in files"
        );
    }
    let file: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(file, v, "report.json is what --json prints");
    // schema (docs/report.md)
    assert_eq!(v["kind"], "assembly");
    for k in [
        "name",
        "source",
        "elements",
        "temperature_k",
        "bodies",
        "readout",
    ] {
        assert!(!v["model"][k].is_null(), "model.{k}");
    }
    assert_eq!(v["model"]["elements"], "exact");
    for k in [
        "element",
        "section",
        "material",
        "tension_n",
        "area_m2",
        "stress_pa",
        "breaking_strength_pa",
        "working_stress_pa",
        "safety_factor",
        "above_working_stress",
    ] {
        assert!(!v["equilibrium"][0][k].is_null(), "equilibrium[].{k}");
    }
    for k in ["fmax_hz", "count", "key", "groups", "list"] {
        assert!(!v["modes"][k].is_null(), "modes.{k}");
    }
    for k in [
        "index",
        "frequency_hz",
        "motion",
        "direction",
        "body",
        "dof",
        "energy_fraction",
    ] {
        assert!(!v["modes"]["list"][0][k].is_null(), "modes.list[].{k}");
    }
    for k in ["loss_angle", "q", "group", "element"] {
        assert!(
            v["modes"]["list"][0].get(k).is_some(),
            "modes.list[].{k} present (may be null)"
        );
    }
    for k in [
        "frequency_hz",
        "total_m_per_rthz",
        "by_element",
        "by_mechanism",
        "by_motion",
        "total_beam_tilt_1mrad_m_per_rthz",
        "eq_2_18_m_per_rthz",
        "eq_2_18_both_ends_m_per_rthz",
        "eq_2_18_with_wire_mass_m_per_rthz",
    ] {
        assert!(v["noise"].get(k).is_some(), "noise.{k}");
    }
    // breakdown terms are {name, asd_m_per_rthz}: four ribbons,
    // bulk/surface/thermoelastic, bending/axial/torsion; the parts of each add up to the total in power
    // (to first order in the loss angles)
    let row = &rows(&v["noise"])[1];
    let total = row["total_m_per_rthz"].as_f64().unwrap();
    for (k, names) in [
        (
            "by_element",
            vec!["ribbon-1", "ribbon-2", "ribbon-3", "ribbon-4"],
        ),
        ("by_mechanism", vec!["bulk", "surface", "thermoelastic"]),
        ("by_motion", vec!["bending", "axial", "torsion"]),
    ] {
        let terms = row[k].as_array().unwrap();
        let got: Vec<&str> = terms.iter().map(|t| t["name"].as_str().unwrap()).collect();
        assert_eq!(got, names, "{k}");
        let power: f64 = terms
            .iter()
            .map(|t| t["asd_m_per_rthz"].as_f64().unwrap().powi(2))
            .sum();
        assert!(
            (power / (total * total) - 1.0).abs() < 1e-3,
            "{k} sums to the total"
        );
    }
    for k in ["frequency_hz", "force_x_m_per_n", "ground_x"] {
        assert!(!rows(&v["transfer"])[0][k].is_null(), "transfer.{k}");
    }
    for k in [
        "frequency_hz",
        "centred_asd_m_per_rthz",
        "vertical",
        "horizontal",
        "ratio_vertical_5mm",
        "ratio_horizontal_5mm",
    ] {
        assert!(!v["spot_study"][k].is_null(), "spot_study.{k}");
    }
    for k in ["pendulum_hz", "bounce_hz", "first_violin_hz"] {
        assert!(!v["closed_form"][k].is_null(), "closed_form.{k}");
    }
    // the mode table holds every mode of the count, in order
    let list = v["modes"]["list"].as_array().unwrap();
    assert_eq!(list.len() as f64, f(&v, "modes.count"));
    let csv = std::fs::read_to_string(out.join("modes.csv")).unwrap();
    assert_eq!(csv.lines().count(), list.len() + 1);
    // the noise CSV: 2000 points, 1 Hz - 5 kHz, no ragged rows
    let csv = std::fs::read_to_string(out.join("noise.csv")).unwrap();
    let width = csv.lines().next().unwrap().split(',').count();
    assert!(csv.lines().all(|l| l.split(',').count() == width));
    assert_eq!(csv.lines().count(), 2001);
    // the terminal table
    let table = ok(&["report", "--out", out.to_str().unwrap()]);
    for s in [
        "Equilibrium",
        "Modes",
        "Thermal noise",
        "Spot offset",
        "first violin",
    ] {
        assert!(table.contains(s), "{s} in the table:\n{table}");
    }
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.contains("## Spot offset") && md.contains("## Modes"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn default_report_physics_against_closed_forms() {
    let (v, out) = report(&[], "asm-report-physics");
    let area = WIDTH * THICK;
    let ribbon_mass = RHO_NB * area * L;
    // Equilibrium: the mass shared by four ribbons (plus half a ribbon's
    // own weight on the mean tension), stress T/A.
    let t_expected = M * G / N + 0.5 * ribbon_mass * G;
    for row in v["equilibrium"].as_array().unwrap() {
        let t = row["tension_n"].as_f64().unwrap();
        assert!((t / t_expected - 1.0).abs() < 2e-3, "tension {t}");
        let s = row["stress_pa"].as_f64().unwrap();
        assert!((s / (t / area) - 1.0).abs() < 1e-9);
        let sf = row["safety_factor"].as_f64().unwrap();
        assert!((sf - row["breaking_strength_pa"].as_f64().unwrap() / s).abs() < 1e-9);
        assert_eq!(row["above_working_stress"], false);
    }
    let t = t_expected;
    // Bounce: sqrt(N E A / (L m)) (thesis sec. 6.2: ~25 Hz).
    let bounce = (N * E_NB * area / (L * M)).sqrt() / (2.0 * PI);
    let fb = f(&v, "modes.key.bounce_hz");
    assert!((fb / bounce - 1.0).abs() < 5e-3, "bounce {fb} vs {bounce}");
    assert!((24.0..26.0).contains(&fb));
    // Pendulum: sqrt(g/L) raised by the bending correction, of order the
    // bending length sqrt(E I / T) over L at each clamp.
    let f0 = (G / L).sqrt() / (2.0 * PI);
    let i_thin = WIDTH * THICK.powi(3) / 12.0;
    let lambda = (E_NB * i_thin / t).sqrt() / L;
    let fp = f(&v, "modes.key.pendulum_x_hz");
    let shift = fp / f0 - 1.0;
    assert!(
        shift > 0.0 && shift < 2.0 * lambda,
        "pendulum {fp} Hz: shift {shift:e} vs bending length {lambda:e}"
    );
    // First violin mode: the string value sqrt(T / mu) / 2L, just above
    // 200 Hz (thesis sec. 6.2), a group of four bending along x (the thin
    // direction), one per ribbon.
    let violin = (t / (RHO_NB * area)).sqrt() / (2.0 * L);
    let fv = f(&v, "modes.key.first_violin_hz");
    assert!((200.0..220.0).contains(&fv));
    assert!((fv / violin - 1.0).abs() < 5e-3, "violin {fv} vs {violin}");
    assert_eq!(v["modes"]["key"]["first_violin_direction"], "x");
    assert_eq!(f(&v, "modes.key.first_violin_group_size"), 4.0);
    let list = v["modes"]["list"].as_array().unwrap();
    let first = list.iter().find(|m| m["motion"] == "bending").unwrap();
    let group: Vec<&Value> = list
        .iter()
        .filter(|m| m["group"] == first["group"])
        .collect();
    assert_eq!(group.len(), 4);
    assert!(group
        .iter()
        .all(|m| m["motion"] == "bending" && m["direction"] == "x"));
    // torsion modes exist (exact elements)
    assert!(list.iter().any(|m| m["motion"] == "torsion"));

    // Noise at 100 Hz: eq. 2.18 in the pendulum regime,
    // S = 4 kB T k_el phi / (m^2 w^5), with k_el = N sqrt(T E I) / L^2:
    // both ends of each ribbon bend (the ribbons are clamped to a test mass
    // that does not pitch at 100 Hz, twice eq. 2.13's one end). The ribbon
    // loss angle comes from the chapter-2 report of the same ribbons
    // (`x.total`: bending across the thickness at 100 Hz).
    let ch2: Value = serde_json::from_str(&ok(&[
        "report",
        CH2_AIGO,
        "--out",
        out.join("ch2").to_str().unwrap(),
        "--json",
    ]))
    .unwrap();
    let phi = rows(&ch2["loss"])
        .into_iter()
        .find(|r| r["frequency_hz"] == 100.0)
        .unwrap()["x"]["total"]
        .as_f64()
        .unwrap();
    let closed = |hz: f64| {
        let w = 2.0 * PI * hz;
        let k_el = N * (t * E_NB * i_thin).sqrt() / (L * L);
        (4.0 * KB * TEMP * k_el * phi / (M * M * w.powi(5))).sqrt()
    };
    let total = noise_at(&v, 100.0)["total_m_per_rthz"].as_f64().unwrap();
    let ratio = total / closed(100.0);
    // Exact elements: 5-7 % above, the ribbons' own mass (100 Hz is half way
    // to the 211 Hz violin mode). A string driven at its lower end has end
    // slopes k X / sin kL and k X cos kL / sin kL (kL = pi f / f_violin), so
    // the bending loss at the clamps rises by (kL)^2 (1 + cos^2 kL) /
    // (2 sin^2 kL) in power.
    assert!(ratio > 1.0 && ratio < 1.10, "exact / eq. 2.18 = {ratio}");
    let kl = PI * 100.0 / violin;
    let string = kl * kl * (1.0 + kl.cos().powi(2)) / (2.0 * kl.sin().powi(2));
    assert!(
        (ratio / string.sqrt() - 1.0).abs() < 0.01,
        "exact / (eq. 2.18 x string factor) = {}",
        ratio / string.sqrt()
    );
    // and the report's own cross-check column says the same
    let col = noise_at(&v, 100.0)["eq_2_18_with_wire_mass_m_per_rthz"]
        .as_f64()
        .unwrap();
    assert!((total / col - 1.0).abs() < 0.01);

    // Fig. 6.3's 0.1 % vertical coupling: the beam tilted by 1 mrad adds
    // 1e-6 of the bounce oscillator's noise power (eq. 2.1 with the bounce
    // mode's frequency and loss angle from the mode table).
    let bounce_mode = list
        .iter()
        .find(|m| m["motion"] == "body" && m["direction"] == "z")
        .unwrap();
    let w0 = 2.0 * PI * bounce_mode["frequency_hz"].as_f64().unwrap();
    let phiz = bounce_mode["loss_angle"].as_f64().unwrap();
    let w = 2.0 * PI * 100.0;
    let s_z = 4.0 * KB * TEMP * w0 * w0 * phiz
        / (M * w * ((w0 * w0 - w * w).powi(2) + w0.powi(4) * phiz * phiz));
    let tilted = noise_at(&v, 100.0)["total_beam_tilt_1mrad_m_per_rthz"]
        .as_f64()
        .unwrap();
    let expect = (total * total + 1e-6 * s_z).sqrt();
    assert!(
        (tilted / expect - 1.0).abs() < 0.01,
        "tilted beam {tilted} vs {expect}"
    );

    // Spot offset (thesis figs. 6.4-6.5): the noise rises with |offset| both
    // ways; a vertical offset couples the pitch mode and dominates.
    let s = &v["spot_study"];
    let centred = s["centred_asd_m_per_rthz"].as_f64().unwrap();
    assert!((centred / total - 1.0).abs() < 1e-9);
    let pts = |k: &str| -> Vec<(f64, f64)> {
        s[k].as_array()
            .unwrap()
            .iter()
            .map(|p| {
                (
                    p["offset_m"].as_f64().unwrap(),
                    p["asd_m_per_rthz"].as_f64().unwrap(),
                )
            })
            .collect()
    };
    let (vert, hor) = (pts("vertical"), pts("horizontal"));
    for series in [&vert, &hor] {
        for w in series.windows(2) {
            let (a, b) = (w[0], w[1]);
            if a.0 >= -1e-12 {
                assert!(b.1 > a.1, "rises for positive offsets: {a:?} {b:?}");
            }
            if b.0 <= 1e-12 {
                assert!(a.1 > b.1, "rises for negative offsets: {a:?} {b:?}");
            }
        }
    }
    // the added noise power of a vertical offset is far above that of the
    // same horizontal offset (pitch: stretch loss, undiluted; yaw: diluted)
    for (a, b) in vert.iter().zip(&hor) {
        if a.0.abs() > 1e-4 {
            let (ev, eh) = (a.1 * a.1 - centred * centred, b.1 * b.1 - centred * centred);
            assert!(
                ev > 100.0 * eh,
                "vertical dominates at {} m: {ev:e} {eh:e}",
                a.0
            );
        }
    }
    // "larger by about an order of magnitude if misaligned vertically by
    // 5 mm" (thesis sec. 6.2); the horizontal (yaw) change is minimal.
    let rv = s["ratio_vertical_5mm"].as_f64().unwrap();
    let rh = s["ratio_horizontal_5mm"].as_f64().unwrap();
    assert!((5.0..30.0).contains(&rv), "vertical 5 mm: x{rv}");
    assert!((1.0..1.5).contains(&rh), "horizontal 5 mm: x{rh}");
    // The vertical term is the pitch oscillator above its resonance seen
    // through the 5 mm lever: S_theta = 4 kB T I w_p^2 phi_p / (I^2 w^5),
    // with I the cylinder's inertia about y and the pitch mode's frequency
    // and loss angle from the mode table.
    let (r, h) = (0.075, 0.060);
    let iyy = M * (3.0 * r * r + h * h) / 12.0;
    let pitch = list
        .iter()
        .find(|m| m["motion"] == "body" && m["direction"] == "ry")
        .unwrap();
    let wp = 2.0 * PI * pitch["frequency_hz"].as_f64().unwrap();
    let phip = pitch["loss_angle"].as_f64().unwrap();
    let w = 2.0 * PI * 100.0;
    let s_theta = 4.0 * KB * TEMP * iyy * wp * wp * phip / (iyy * iyy * w.powi(5));
    let expect = (centred * centred + 0.005f64.powi(2) * s_theta).sqrt();
    assert!(
        (rv * centred / expect - 1.0).abs() < 0.03,
        "5 mm vertical: {} vs pitch oscillator {expect}",
        rv * centred
    );
    // Transfer function: force along x on the test mass, well above the
    // pendulum mode and below the violin modes, is the free mass
    // -1 / (m w^2).
    let tf = rows(&v["transfer"]);
    let h10 = tf[0]["force_x_m_per_n"].as_f64().unwrap();
    let w10 = 2.0 * PI * tf[0]["frequency_hz"].as_f64().unwrap();
    assert!(
        (h10 * M * w10 * w10 - 1.0).abs() < 0.02,
        "free mass at 10 Hz"
    );
    // ground along x: the pendulum's w0^2 / (w^2 - w0^2), w0 = sqrt(g / L)
    let g10 = tf[0]["ground_x"].as_f64().unwrap();
    let w0 = (G / L).sqrt();
    let pend = w0 * w0 / (w10 * w10 - w0 * w0);
    assert!(
        (g10 / pend - 1.0).abs() < 0.02,
        "ground at 10 Hz: {g10} vs {pend}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn massless_elements_match_eq_2_18_and_have_no_violin_modes() {
    // With `--set model.elements=massless` the report keeps the file's
    // choice: no member modes, and the pendulum-regime noise is eq. 2.18
    // with both ends bending (no wire-mass factor) to 1 %.
    let (v, out) = report(&["--set", "model.elements=massless"], "asm-report-massless");
    assert_eq!(v["model"]["elements"], "massless");
    assert!(v["modes"]["list"]
        .as_array()
        .unwrap()
        .iter()
        .all(|m| m["motion"] == "body"));
    let row = noise_at(&v, 100.0);
    let both = row["eq_2_18_both_ends_m_per_rthz"].as_f64().unwrap();
    let total = row["total_m_per_rthz"].as_f64().unwrap();
    assert!((total / both - 1.0).abs() < 0.01, "{total} vs {both}");
    // eq. 2.13's single bending end is sqrt(2) too low for this geometry
    let one = row["eq_2_18_m_per_rthz"].as_f64().unwrap();
    assert!((total / one / 2f64.sqrt() - 1.0).abs() < 0.01);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_model_file_and_set_overrides() {
    // The example file is the embedded model.
    let (a, out) = report(&[AIGO], "asm-report-file");
    let (b, out2) = report(&[], "asm-report-embedded");
    assert_eq!(a["modes"]["list"], b["modes"]["list"]);
    assert_eq!(a["noise"], b["noise"]);
    // Twice the thickness: half the stress.
    let (c, out3) = report(
        &["--set", "element.ribbon.thickness=50 um"],
        "asm-report-thick",
    );
    let s = |v: &Value| v["equilibrium"][0]["stress_pa"].as_f64().unwrap();
    assert!((s(&c) / s(&a) - 0.5).abs() < 1e-3);
    // the model object: the file as given, the overrides apart
    assert_eq!(c["model"]["source"], "embedded AIGO model");
    assert_eq!(c["model"]["kind"], "assembly");
    assert_eq!(
        c["model"]["set"],
        serde_json::json!(["element.ribbon.thickness=50 um"])
    );
    // 50 um ribbons: the first violin mode drops to ~150 Hz, so at 100 Hz
    // the wire-mass string factor is large (~3.8 in power); the exact noise
    // follows it, not the massless eq. 2.18
    let row = noise_at(&c, 100.0);
    let total = row["total_m_per_rthz"].as_f64().unwrap();
    let both = row["eq_2_18_both_ends_m_per_rthz"].as_f64().unwrap();
    let corrected = row["eq_2_18_with_wire_mass_m_per_rthz"].as_f64().unwrap();
    assert!(total / both > 1.5, "{total} vs {both}");
    assert!(
        (total / corrected - 1.0).abs() < 0.02,
        "{total} vs {corrected}"
    );
    // an off-axis spot: eq. 2.18 (x alone) does not apply
    let (e, out5) = report(
        &["--set", "readout.spot=[\"-30 mm\", \"0 mm\", \"2 mm\"]"],
        "asm-report-offaxis",
    );
    assert!(noise_at(&e, 100.0)["eq_2_18_both_ends_m_per_rthz"].is_null());
    let _ = std::fs::remove_dir_all(&out5);
    // a chapter-2 file still gives the chapter-2 report
    let (d, out4) = report(&[CH2_AIGO], "asm-report-ch2");
    assert!(d.get("kind").is_none() && d.get("suspension").is_some());
    for o in [out, out2, out3, out4] {
        let _ = std::fs::remove_dir_all(&o);
    }
}

#[test]
fn a_model_without_readout_still_reports_equilibrium_and_modes() {
    let dir = temp_dir("asm-report-noreadout");
    let text = std::fs::read_to_string(AIGO).unwrap();
    let cut = text.find("[readout]").unwrap();
    let p = dir.join("no-readout.toml");
    std::fs::write(&p, &text[..cut]).unwrap();
    let o = gwsus(&[
        "report",
        p.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["noise"].is_null() && v["spot_study"].is_null() && v["transfer"].is_null());
    assert!(f(&v, "modes.count") > 200.0);
    assert!(String::from_utf8_lossy(&o.stderr).contains("readout"));
    assert!(dir.join("out/modes.csv").exists() && dir.join("out/summary.md").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn stress_above_working_stress_is_flagged() {
    // 15 um ribbons: T / A = 10.3 N / (3 mm x 15 um) = 229 MPa, above
    // niobium's working stress (half of 400 MPa) but below breaking.
    let (v, out) = report(
        &["--set", "element.ribbon.thickness=15 um"],
        "asm-report-stress",
    );
    let t = M * G / N;
    for row in v["equilibrium"].as_array().unwrap() {
        let s = row["stress_pa"].as_f64().unwrap();
        assert!((s / (t / (WIDTH * 15e-6)) - 1.0).abs() < 2e-3, "{s}");
        assert_eq!(row["above_working_stress"], true);
        assert!(row["safety_factor"].as_f64().unwrap() > 1.0);
    }
    assert!(!v["warnings"].as_array().unwrap().is_empty());
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.contains("above working stress"));
    let o = gwsus(&[
        "report",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "element.ribbon.thickness=15 um",
    ]);
    assert!(o.status.success());
    let e = String::from_utf8(o.stderr).unwrap();
    assert!(e.contains("working stress"), "{e}");
    let _ = std::fs::remove_dir_all(&out);
}

/// The same limit, the same severity (issue 11 item 6): above the breaking
/// strength is an error in the assembly report and in the chapter-2
/// report, each naming the element, stress and strength and the opt-out
/// `--allow-overstress`; with it both report, with a warning, a safety
/// factor equal to the closed form `sigma_b / (m g / (N A))`.
#[test]
fn stress_above_breaking_is_an_error_in_both_report_formats_unless_allowed() {
    let nb_breaking = 400e6; // Pa, niobium (docs/materials.md)
                             // assembly: 5 um ribbons, T / A = 10.3 N / (3 mm x 5 um) = 686.5 MPa
    let thin = ["--set", "element.ribbon.thickness=5 um"];
    let out = temp_dir("asm-report-broken");
    let o = out.to_str().unwrap();
    let e = fails(&["report", "--out", o, thin[0], thin[1]]);
    let stress = M * G / N / (WIDTH * 5e-6);
    assert!((stress / 686.5e6 - 1.0).abs() < 1e-3);
    for want in [
        "element ribbon-1 section 1",
        "686.5 MPa",
        "breaking strength 400.0 MPa of niobium",
        "--allow-overstress",
    ] {
        assert!(e.contains(want), "{want:?} not in {e}");
    }
    let (v, _) = report(
        &[thin[0], thin[1], "--allow-overstress"],
        "asm-report-broken",
    );
    for row in v["equilibrium"].as_array().unwrap() {
        let sf = row["safety_factor"].as_f64().unwrap();
        // the exact tension differs from m g / N by the ribbons' own weight
        assert!((sf / (nb_breaking / stress) - 1.0).abs() < 2e-3, "{sf}");
    }
    let w = v["warnings"].as_array().unwrap();
    assert!(w
        .iter()
        .any(|w| w.as_str().unwrap().contains("would break")));

    // chapter 2: 4200 kg on the four 3 mm x 25 um ribbons
    let heavy = ["--set", "suspension.mass=4200 kg"];
    let aigo = common::root().join("examples/aigo.toml");
    let aigo = aigo.to_str().unwrap();
    let e = fails(&["report", aigo, "--out", o, heavy[0], heavy[1]]);
    assert!(e.contains("exceeds its breaking strength"), "{e}");
    assert!(e.contains("--allow-overstress"), "{e}");
    let v: Value = serde_json::from_str(&ok(&[
        "report",
        aigo,
        "--out",
        o,
        "--json",
        heavy[0],
        heavy[1],
        "--allow-overstress",
    ]))
    .unwrap();
    let sf = v["load"]["safety_factor"].as_f64().unwrap();
    let want = nb_breaking / (4200.0 * G / N / (WIDTH * THICK));
    assert!((sf / want - 1.0).abs() < 1e-12, "{sf} vs {want}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_input_is_a_clear_error() {
    let dir = temp_dir("asm-report-bad");
    let d = dir.to_str().unwrap();
    let no_panic = |args: &[&str]| -> String {
        let o = gwsus(args);
        assert!(!o.status.success(), "{args:?} should fail");
        let e = String::from_utf8(o.stderr).unwrap();
        assert!(!e.contains("panicked"), "{args:?} panicked: {e}");
        e
    };
    let missing = dir.join("missing.toml");
    let e = no_panic(&["report", missing.to_str().unwrap(), "--out", d]);
    assert!(e.contains("missing.toml"), "{e}");
    let e = no_panic(&[
        "report",
        "--out",
        d,
        "--set",
        "element.ribbon.thicknes=50 um",
    ]);
    // added where the path's parent exists, then refused by the schema
    assert!(e.contains("thicknes") && e.contains("unknown field"), "{e}");
    let e = no_panic(&["report", "--out", d, "--set", "elements.ribbon.x=1"]);
    assert!(
        e.contains("elements.ribbon.x") && e.contains("no such field"),
        "{e}"
    );
    let e = no_panic(&["report", "--out", d, "--set", "element.ribbon.thickness"]);
    assert!(e.contains("PATH=VALUE"), "{e}");
    let e = no_panic(&[
        "report",
        "--out",
        d,
        "--set",
        "element.ribbon.thickness=50 m/s",
    ]);
    assert!(e.contains("thickness"), "{e}");
    // an element hung from an unknown body
    let text = std::fs::read_to_string(AIGO).unwrap();
    let bad = dir.join("unknown-body.toml");
    std::fs::write(
        &bad,
        text.replace("bottom = { body = \"tm\"", "bottom = { body = \"tmm\""),
    )
    .unwrap();
    let e = no_panic(&["report", bad.to_str().unwrap(), "--out", d]);
    assert!(e.contains("tmm") && e.contains("unknown-body.toml"), "{e}");
    let e = fails(&["report", "--out", d, "--set", "model.elements=exactly"]);
    assert!(e.contains("model.elements"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `report` on a file of another kind says what it is and which command
/// reads it (it was a TOML error about an unknown field `chain`).
#[test]
fn report_on_another_kind_of_file_names_the_command() {
    for (file, what, cmd) in [
        (
            "examples/assembly/quad-1d.toml",
            "1-D isolation chain",
            "gwsus chain",
        ),
        (
            "examples/elements/table-3.2-fused-silica-fibre.toml",
            "element problem",
            "gwsus modes",
        ),
        (
            "examples/control/yaw.toml",
            "control-loop file",
            "gwsus loop",
        ),
    ] {
        let path = common::root().join(file);
        let e = fails(&["report", path.to_str().unwrap()]);
        assert!(
            e.contains(what) && e.contains(cmd) && e.contains(file),
            "{e}"
        );
    }
}
