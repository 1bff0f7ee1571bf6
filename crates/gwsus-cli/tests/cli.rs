//! Integration tests of the `gwsus` binary: every `--json` output parses
//! into its documented schema and round-trips through serde; errors name
//! the field and value and exit non-zero.

mod common;

use common::{fails, gwsus, ok, temp_dir};
use proptest::prelude::*;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// The chapter-2 (`[suspension]`) AIGO model file: `gwsus report` on it gives
/// the chapter-2 report (without a MODEL, the report is the assembly one).
const CH2_AIGO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/aigo.toml");

/// Parse, serialise and parse again: the two typed values must agree, and
/// the re-serialised JSON must carry every documented field.
fn round_trip<T: DeserializeOwned + Serialize + PartialEq + std::fmt::Debug>(text: &str) -> T {
    let v: T = serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {text}"));
    let again: T = serde_json::from_str(&serde_json::to_string(&v).unwrap()).unwrap();
    assert_eq!(v, again);
    v
}

#[derive(Deserialize, Serialize, PartialEq, Debug)]
struct MaterialJson {
    name: String,
    temperature_k: f64,
    density_kg_m3: f64,
    youngs_modulus_pa: f64,
    breaking_strength_pa: f64,
    loss_bulk: f64,
    thermal_expansion_per_k: f64,
    thermal_conductivity_w_per_m_k: f64,
    specific_heat_j_per_kg_k: f64,
    poisson_ratio: f64,
    working_stress_fraction: f64,
    dissipation_depth_m: Option<f64>,
    surface_model: String,
    sources: std::collections::BTreeMap<String, String>,
}

struct LossPoint {
    frequency_hz: f64,
    bulk: f64,
    surface: f64,
    thermoelastic: f64,
    total: f64,
}

/// `loss --json`: the loss angles as column arrays.
#[derive(Deserialize, Serialize, PartialEq, Debug)]
struct LossJson {
    material: String,
    temperature_k: f64,
    stress_pa: Option<f64>,
    thermoelastic_peak_hz: Option<f64>,
    frequency_hz: Vec<f64>,
    bulk: Vec<f64>,
    surface: Vec<f64>,
    thermoelastic: Vec<f64>,
    total: Vec<f64>,
}

impl LossJson {
    /// One point per frequency; the columns must have one entry each.
    fn points(&self) -> Vec<LossPoint> {
        let n = self.frequency_hz.len();
        for c in [&self.bulk, &self.surface, &self.thermoelastic, &self.total] {
            assert_eq!(c.len(), n, "ragged columns");
        }
        (0..n)
            .map(|i| LossPoint {
                frequency_hz: self.frequency_hz[i],
                bulk: self.bulk[i],
                surface: self.surface[i],
                thermoelastic: self.thermoelastic[i],
                total: self.total[i],
            })
            .collect()
    }
}

#[derive(Deserialize, Serialize, PartialEq, Debug)]
struct CryoJson {
    fibre_radius_m: f64,
    element_area_m2: f64,
    conductivity_w_per_m_k: f64,
}

#[derive(Deserialize, Serialize, PartialEq, Debug)]
struct LoadJson {
    tension_n: f64,
    stress_pa: f64,
    safety_factor: f64,
    above_working_stress: bool,
}

#[derive(Deserialize, Serialize, PartialEq, Debug)]
struct NoiseJson {
    frequency_hz: Vec<f64>,
    #[serde(rename = "x_m_per_rthz")]
    x: Vec<f64>,
    #[serde(rename = "y_coupled_m_per_rthz")]
    y_coupled: Vec<f64>,
    #[serde(rename = "z_coupled_m_per_rthz")]
    z_coupled: Vec<f64>,
    #[serde(rename = "total_m_per_rthz")]
    total: Vec<f64>,
    #[serde(rename = "x_eq_2_18_m_per_rthz")]
    x_eq_2_18: Vec<f64>,
}

#[derive(Deserialize, Serialize, PartialEq, Debug)]
struct DilutionJson {
    x: f64,
    y: f64,
    x_eq_2_15_as_printed: Option<f64>,
}

#[derive(Deserialize, Serialize, PartialEq, Debug)]
struct ModesJson {
    pendulum_hz: f64,
    bounce_hz: f64,
    first_violin_hz: f64,
}

#[derive(Deserialize, Serialize, PartialEq, Debug)]
struct ReportJson {
    load: LoadJson,
    modes: ModesJson,
    dilution: DilutionJson,
    noise: NoiseJson,
    files: Vec<String>,
}

#[test]
fn materials_json() {
    let all: Vec<MaterialJson> = round_trip(&ok(&["materials", "--json"]));
    for name in [
        "steel-c85",
        "niobium",
        "fused-silica",
        "silicon",
        "sapphire",
    ] {
        assert!(all.iter().any(|m| m.name == name), "{name}");
    }
    let cold: Vec<MaterialJson> = round_trip(&ok(&["materials", "--temperature", "20K", "--json"]));
    let names: Vec<&str> = cold.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["sapphire", "silicon", "niobium"]);
    assert!(cold.iter().all(|m| m.temperature_k == 20.0));
    let table = ok(&["materials"]);
    assert!(table.contains("fused-silica") && table.contains("kappa"));
    let e = fails(&["materials", "--temperature", "77 K"]);
    assert!(e.contains("77 K") && e.contains("20 K"), "{e}");
    let e = fails(&["materials", "--temperature", "3 m"]);
    assert!(e.contains("expected a temperature"), "{e}");
}

#[test]
fn loss_json_and_table() {
    let out: LossJson = round_trip(&ok(&[
        "loss",
        "--material",
        "fused-silica",
        "--ribbon-thickness",
        "50 um",
        "--ribbon-width",
        "1.5 mm",
        "--elements",
        "4",
        "--freq",
        "1,10 Hz,1 kHz",
        "--json",
    ]));
    let points = out.points();
    assert_eq!(points.len(), 3);
    assert_eq!(points[2].frequency_hz, 1000.0);
    // Table 2.2: fused silica 50 um ribbon peaks near 511 Hz.
    let peak = out.thermoelastic_peak_hz.unwrap();
    assert!((peak / 511.0 - 1.0).abs() < 0.005, "{peak}");
    for p in &points {
        assert_eq!(p.total, p.bulk + p.surface + p.thermoelastic);
    }
    let cold: LossJson = round_trip(&ok(&[
        "loss",
        "--material",
        "silicon",
        "--fibre-radius",
        "355 um",
        "--temperature",
        "20 K",
        "--freq",
        "100",
        "--json",
    ]));
    assert_eq!(cold.temperature_k, 20.0);
    let stretch: LossJson = round_trip(&ok(&[
        "loss",
        "--material",
        "niobium",
        "--ribbon-thickness",
        "25 um",
        "--ribbon-width",
        "3 mm",
        "--motion",
        "stretch",
        "--freq",
        "10",
        "--json",
    ]));
    assert!(stretch.thermoelastic_peak_hz.is_none());
    let table = ok(&[
        "loss",
        "--material",
        "niobium",
        "--fibre-radius",
        "1 mm",
        "--freq",
        "10",
    ]);
    assert!(table.contains("thermoelastic peak"));
}

#[test]
fn loss_errors_name_field_and_value() {
    let e = fails(&[
        "loss",
        "--material",
        "unobtainium",
        "--fibre-radius",
        "1 mm",
        "--freq",
        "10",
    ]);
    assert!(
        e.contains("unobtainium") && e.contains("fused-silica"),
        "{e}"
    );
    let e = fails(&[
        "loss",
        "--material",
        "niobium",
        "--fibre-radius",
        "0 mm",
        "--freq",
        "10",
    ]);
    assert!(
        e.contains("--fibre-radius") && e.contains("positive"),
        "{e}"
    );
    let e = fails(&[
        "loss",
        "--material",
        "niobium",
        "--fibre-radius",
        "4 kg",
        "--freq",
        "10",
    ]);
    assert!(e.contains("expected a length, got \"4 kg\""), "{e}");
    let e = fails(&[
        "loss",
        "--material",
        "niobium",
        "--fibre-radius",
        "1 mm",
        "--freq",
        ",",
    ]);
    assert!(e.contains("--freq") && e.contains("empty"), "{e}");
    let e = fails(&[
        "loss",
        "--material",
        "niobium",
        "--fibre-radius",
        "1 mm",
        "--freq",
        "10,-5",
    ]);
    assert!(e.contains("--freq") && e.contains("positive"), "{e}");
    let e = fails(&["loss", "--material", "niobium", "--freq", "10"]);
    assert!(e.contains("--fibre-radius"), "{e}");
    // Stress: above breaking is an error, above working a warning.
    let e = fails(&[
        "loss",
        "--material",
        "niobium",
        "--fibre-radius",
        "50 um",
        "--tension",
        "10 N",
        "--freq",
        "10",
    ]);
    assert!(e.contains("breaking strength"), "{e}");
    let o = gwsus(&[
        "loss",
        "--material",
        "niobium",
        "--fibre-radius",
        "100 um",
        "--tension",
        "8 N",
        "--freq",
        "10",
        "--json",
    ]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("warning: stress"));
    let _: LossJson = round_trip(&String::from_utf8(o.stdout).unwrap());
}

#[test]
fn cryo_json_thesis_inputs() {
    let args = |m: &'static str| {
        vec![
            "cryo",
            "--material",
            m,
            "--absorbed-power",
            "0.5 W",
            "--mirror-temperature",
            "20 K",
            "--bath-temperature",
            "4 K",
            "--length",
            "0.25 m",
            "--mirror-radius",
            "0.14 m",
            "--mirror-thickness",
            "0.12 m",
            "--elements",
            "4",
            "--json",
        ]
    };
    let r = |m| round_trip::<CryoJson>(&ok(&args(m))).fibre_radius_m;
    let (sa, si, nb) = (r("sapphire"), r("silicon"), r("niobium"));
    assert!((sa - 199.0e-6).abs() < 1e-6, "{sa}");
    assert!((si / sa / (220.0 / 120.0) - 1.0).abs() < 0.1);
    assert!((nb / sa / (1000.0 / 120.0) - 1.0).abs() < 0.1);
    let e = fails(&[
        "cryo",
        "--material",
        "fused-silica",
        "--absorbed-power",
        "0.5 W",
        "--mirror-temperature",
        "20 K",
        "--bath-temperature",
        "4 K",
        "--length",
        "0.25 m",
        "--mirror-radius",
        "0.14 m",
        "--mirror-thickness",
        "0.12 m",
        "--elements",
        "4",
    ]);
    assert!(e.contains("fused-silica") && e.contains("300 K"), "{e}");
    let e = fails(&[
        "cryo",
        "--material",
        "niobium",
        "--absorbed-power",
        "0.5 W",
        "--mirror-temperature",
        "20 K",
        "--bath-temperature",
        "30 K",
        "--length",
        "0.25 m",
        "--mirror-radius",
        "0.14 m",
        "--mirror-thickness",
        "0.12 m",
        "--elements",
        "4",
    ]);
    assert!(
        e.contains("--mirror-temperature 20 K") && e.contains("bath"),
        "{e}"
    );
}

#[test]
fn report_chapter2_file_json_and_files() {
    let out = temp_dir("report");
    let o = out.to_str().unwrap();
    let r: ReportJson = round_trip(&ok(&["report", CH2_AIGO, "--out", o, "--json"]));
    // AIGO: 10.3 N and 137 MPa per ribbon, safety factor 2.9.
    assert!((r.load.tension_n - 10.30).abs() < 0.01);
    assert!((r.load.safety_factor - 2.913).abs() < 0.001);
    assert!(!r.load.above_working_stress);
    assert!((r.modes.bounce_hz - 25.2).abs() < 0.1);
    let d = r.dilution.x_eq_2_15_as_printed.unwrap();
    assert!(
        (d / r.dilution.x - 2.0).abs() < 1e-9,
        "printed eq. 2.15 is sqrt(4) too large"
    );
    assert_eq!(r.noise.frequency_hz.len(), 2);
    // total = sqrt(x^2 + (c y)^2 + (c z)^2) at every frequency
    for i in 0..2 {
        let n = &r.noise;
        let t = (n.x[i].powi(2) + n.y_coupled[i].powi(2) + n.z_coupled[i].powi(2)).sqrt();
        assert!(
            (n.total[i] / t - 1.0).abs() < 1e-12,
            "{} vs {t}",
            n.total[i]
        );
    }
    for f in [
        "loss.csv",
        "noise.csv",
        "loss.svg",
        "loss.png",
        "noise.svg",
        "noise.png",
        "summary.md",
        "report.json",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let file: ReportJson = round_trip(&std::fs::read_to_string(out.join("report.json")).unwrap());
    assert_eq!(file, r);
    let table = ok(&["report", CH2_AIGO, "--out", o]);
    assert!(table.contains("safety factor") && table.contains("Thermal noise"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn report_model_file_errors() {
    let dir = temp_dir("report-errors");
    let e = fails(&["report", dir.join("missing.toml").to_str().unwrap()]);
    assert!(e.contains("missing.toml"), "{e}");
    let example = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/aigo.toml"
    ))
    .unwrap();
    let cases = [
        ("thickness = \"25 um\"", "thickness = \"0 um\"", "positive"),
        ("mass = \"4.2 kg\"", "mass = \"4.2 m\"", "expected a mass"),
        ("material = \"niobium\"", "material = \"nobium\"", "nobium"),
        (
            "mass = \"4.2 kg\"",
            "mass = \"4200 kg\"",
            "breaking strength",
        ),
        (
            "noise_frequencies = [\"10 Hz\", \"100 Hz\"]",
            "noise_frequencies = []",
            "empty",
        ),
        ("[suspension]", "[suspension\n", "model file"),
    ];
    for (i, (from, to, want)) in cases.iter().enumerate() {
        let p = dir.join(format!("bad{i}.toml"));
        std::fs::write(&p, example.replacen(from, to, 1)).unwrap();
        let e = fails(&[
            "report",
            p.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(e.contains(want), "case {i}: {e}");
        assert!(
            e.contains(&format!("bad{i}.toml")),
            "case {i} names the file: {e}"
        );
    }
    // (The example file is the chapter-2 embedded model: unit test
    // `example_file_is_the_embedded_model` in src/model.rs.)
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn report_set_and_study_json() {
    let dir = temp_dir("set");
    let d = dir.to_str().unwrap();
    let base: ReportJson = round_trip(&ok(&["report", CH2_AIGO, "--out", d, "--json"]));
    let thick: ReportJson = round_trip(&ok(&[
        "report",
        CH2_AIGO,
        "--out",
        d,
        "--json",
        "--set",
        "suspension.profile.ribbon.thickness=50 um",
    ]));
    // Twice the thickness: half the stress, dilution up by 2^1.5.
    assert!((thick.load.stress_pa / base.load.stress_pa - 0.5).abs() < 1e-12);
    assert!((thick.dilution.x / base.dilution.x - 2f64.powf(1.5)).abs() < 1e-9);
    let e = fails(&[
        "report",
        CH2_AIGO,
        "--out",
        d,
        "--set",
        "suspension.mass=4 m",
    ]);
    assert!(
        e.contains("suspension.mass") && e.contains("expected a mass"),
        "{e}"
    );

    #[derive(Deserialize, Serialize, PartialEq, Debug)]
    struct Crossover {
        material: String,
        frequency_hz: f64,
        thickness_m: Option<f64>,
        regime: String,
    }
    #[derive(Deserialize, Serialize, PartialEq, Debug)]
    struct StudyJson {
        out_dir: String,
        files: Vec<String>,
        crossovers: Vec<Crossover>,
    }
    let s: StudyJson = round_trip(&ok(&["study", "materials", "--out", d, "--json"]));
    assert_eq!(s.crossovers.len(), 8);
    assert!(s.files.iter().all(|f| std::path::Path::new(f).exists()));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Sec. 2.5: the thickness below which 0.1 %-coupled vertical noise
/// dominates: thesis 25 um (fused silica), 40 um (silicon), 10 um
/// (sapphire), 40 um (niobium). With the printed forms and L = 0.6 m gwsus
/// gets silicon, sapphire and niobium within 20 % and fused silica within
/// 35 %; the physical forms stay within a factor of 2.2; reading the coupling
/// as a power factor would put them 10 to 100 times thicker.
#[test]
fn fig_2_7_crossovers_match_the_thesis() {
    let dir = temp_dir("crossovers");
    let d = dir.to_str().unwrap();
    let thesis = [
        ("fused-silica", 25e-6),
        ("silicon", 40e-6),
        ("sapphire", 10e-6),
        ("niobium", 40e-6),
    ];
    let at_100 = |args: &[&str]| -> Vec<(String, Option<f64>)> {
        let v: serde_json::Value = serde_json::from_str(&ok(args)).unwrap();
        v["crossovers"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|c| c["frequency_hz"] == 100.0)
            .map(|c| {
                (
                    c["material"].as_str().unwrap().to_string(),
                    c["thickness_m"].as_f64(),
                )
            })
            .collect()
    };
    let printed = at_100(&["study", "materials", "--as-printed", "--out", d, "--json"]);
    let physical = at_100(&["study", "materials", "--out", d, "--json"]);
    let power = at_100(&[
        "study",
        "materials",
        "--coupling",
        "0.0316228",
        "--out",
        d,
        "--json",
    ]);
    for (i, (name, want)) in thesis.iter().enumerate() {
        let tol = if *name == "fused-silica" { 0.35 } else { 0.2 };
        let p = printed[i].1.unwrap();
        assert!((p / want - 1.0).abs() < tol, "{name} as printed: {p}");
        let q = physical[i].1.unwrap();
        assert!(q / want < 2.2 && want / q < 2.2, "{name} physical: {q}");
        assert!(
            power[i].1.is_none_or(|t| t > 5.0 * want),
            "{name} power reading: {:?}",
            power[i].1
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// `gwsus loss --json` parses and round-trips for random valid
    /// geometries, and every loss in it is positive and finite.
    #[test]
    fn loss_json_round_trips(
        which in 0usize..5,
        lt in -5.0f64..-3.0,
        lw in -3.5f64..-2.0,
        ribbon in any::<bool>(),
        lf in -3.0f64..5.0,
    ) {
        let m = ["steel-c85", "niobium", "fused-silica", "silicon", "sapphire"][which];
        let t = format!("{:e}", 10f64.powf(lt));
        let w = format!("{:e}", 10f64.powf(lw));
        let f = format!("{:e},{:e}", 10f64.powf(lf), 10f64.powf(lf) * 3.0);
        let mut args = vec!["loss", "--material", m, "--freq", &f, "--json"];
        if ribbon {
            args.extend(["--ribbon-thickness", &t, "--ribbon-width", &w]);
        } else {
            args.extend(["--fibre-radius", &t]);
        }
        let out: LossJson = round_trip(&ok(&args));
        for p in &out.points() {
            prop_assert!(p.total.is_finite() && p.total > 0.0);
            prop_assert!(p.bulk >= 0.0 && p.surface >= 0.0 && p.thermoelastic > 0.0);
        }
    }
}
