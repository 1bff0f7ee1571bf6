//! Thesis tables recomputed from the example element files.
//! `cargo test -p gwsus --test elements_thesis -- --nocapture` prints the
//! agreement tables.

use gwsus::element::ElementProblem;
use gwsus::material::MaterialDb;
use gwsus::model::element::ElementFile;
use gwsus::modes::{Axis, ModeMotion, ModeOptions};

fn load(name: &str) -> ElementProblem {
    let path = format!(
        "{}/../../examples/elements/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    ElementFile::parse(&text)
        .unwrap()
        .problem(&MaterialDb::embedded())
        .unwrap()
}

fn bending(p: &ElementProblem, dir: Axis) -> Vec<f64> {
    let opts = ModeOptions {
        f_max_hz: 5000.0,
        motions: Some(vec![ModeMotion::Bending]),
        ..Default::default()
    };
    p.modes(&opts)
        .unwrap()
        .of(ModeMotion::Bending, dir)
        .iter()
        .map(|m| m.frequency_hz)
        .collect()
}

fn compare(label: &str, got: &[f64], thesis: &[f64], tol: f64) {
    for (i, (g, t)) in got.iter().zip(thesis).enumerate() {
        let d = g / t - 1.0;
        println!(
            "{label} f{}: gwsus {g:8.1} Hz, thesis {t:7.1} Hz, {:+.2} %",
            i + 1,
            100.0 * d
        );
        assert!(d.abs() < tol, "{label} mode {}: {g} vs thesis {t}", i + 1);
    }
}

#[test]
fn table_3_2_fibre() {
    let p = load("table-3.2-fused-silica-fibre.toml");
    let f = bending(&p, Axis::X);
    let vm = [
        547.0, 1094.3, 1642.0, 2190.2, 2739.4, 3289.5, 3840.9, 4393.7, 4948.2,
    ];
    assert_eq!(f.len(), 9);
    compare("Table 3.2", &f, &vm, 0.003);
    assert_eq!(bending(&p, Axis::Y).len(), 9);
}

#[test]
fn table_4_3_niobium() {
    let cases = [
        (
            "table-4.3-niobium-ribbon.toml",
            [196.0, 393.0, 590.0, 787.0, 984.0],
            [323.0, 784.0, 1436.0, 2292.0, 3356.0],
            (24, 6),
        ),
        (
            "table-4.3-niobium-orthogonal-ribbon.toml",
            [224.0, 579.0, 1119.0, 1854.0, 2781.0],
            [199.0, 398.0, 598.0, 797.0, 997.0],
            (6, 20),
        ),
        (
            "table-4.3-niobium-tube.toml",
            [257.0, 763.0, 1564.0, 2639.0, 3933.0],
            [418.0, 1074.0, 2038.0, 3317.0, 4917.0],
            (5, 5),
        ),
    ];
    for (file, tx, ty, (nx, ny)) in cases {
        let p = load(file);
        let (fx, fy) = (bending(&p, Axis::X), bending(&p, Axis::Y));
        compare(&format!("{file} x"), &fx, &tx, 0.025);
        compare(&format!("{file} y"), &fy, &ty, 0.025);
        println!(
            "{file}: modes below 5 kHz x {} (thesis {nx}), y {} (thesis {ny})",
            fx.len(),
            fy.len()
        );
        assert_eq!(fx.len(), nx, "{file} x count");
        if file.contains("orthogonal") {
            // Thesis sec. 4.4.7 says 20 y modes below 5 kHz, but its own y
            // spacing (199, 398, ... Hz, Table 4.3) puts 25 below 5 kHz; the
            // string-like y modes here are 203 Hz apart: 24 (docs/thesis-errata.md).
            assert_eq!(fy.len(), 24, "{file} y count");
        } else {
            assert_eq!(fy.len(), ny, "{file} y count");
        }
    }
}

#[test]
fn preset_equals_sections() {
    let a = bending(&load("table-4.3-niobium-orthogonal-ribbon.toml"), Axis::X);
    let b = bending(
        &load("table-4.3-niobium-orthogonal-ribbon-preset.toml"),
        Axis::X,
    );
    assert_eq!(a, b);
}

#[test]
fn fig_4_7_first_modes() {
    for (file, thesis) in [
        ("fig-4.7-fused-silica-ribbon.toml", 413.0),
        ("fig-4.7-fused-silica-orthogonal-ribbon.toml", 442.0),
        ("table-4.3-niobium-ribbon.toml", 200.0),
        ("table-4.3-niobium-orthogonal-ribbon.toml", 227.0),
    ] {
        let f = bending(&load(file), Axis::X)[0];
        let d = f / thesis - 1.0;
        println!(
            "Fig. 4.7 {file}: f1 = {f:.1} Hz, thesis {thesis} Hz, {:+.2} %",
            100.0 * d
        );
        assert!(d.abs() < 0.01, "{file}: {f} vs {thesis}");
    }
}

#[test]
fn fused_silica_counts() {
    for (file, (nx, ny)) in [
        ("fig-4.7-fused-silica-ribbon.toml", (12, 4)),
        ("fig-4.7-fused-silica-orthogonal-ribbon.toml", (5, 11)),
        ("fused-silica-tube.toml", (4, 3)),
    ] {
        let p = load(file);
        let (fx, fy) = (bending(&p, Axis::X), bending(&p, Axis::Y));
        println!(
            "{file}: modes below 5 kHz x {} (thesis {nx}), y {} (thesis {ny})",
            fx.len(),
            fy.len()
        );
        assert_eq!((fx.len(), fy.len()), (nx, ny), "{file}");
        println!(
            "   x {:?}\n   y {:?}",
            fx.iter().map(|f| f.round()).collect::<Vec<_>>(),
            fy.iter().map(|f| f.round()).collect::<Vec<_>>()
        );
    }
}
