//! The thesis ch. 4 suspensions as whole assemblies (30 kg on four
//! elements, `examples/assembly/30kg-*.toml`): the violin groups against
//! the thesis's Table 4.3 and fig. 4.7.
//!
//! Tolerances: 2.5 % against Table 4.3, the same as the element-level test
//! (`elements_thesis.rs`; the thesis's own element model and rounding), and
//! 1 % against the fig. 4.7 fundamentals. Every group must hold 4 modes
//! (one per element) within the 1e-3 group spread. The string-like modes
//! come out 2 % above the table throughout (x of the normal ribbon, y of
//! the orthogonal ribbon), as at the element level: a 4 % difference in
//! tension per unit mass between the thesis's model and ours.

use gwsus::assembly::Assembly;
use gwsus::model::assembly::load_model;
use gwsus::modes::{Direction, ModeMotion};

fn model(name: &str) -> Assembly {
    let path = format!(
        "{}/../../examples/assembly/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    load_model(&text).unwrap().assembly
}

/// Lowest frequency of each bending group in `dir`, ascending.
fn bending_groups(a: &Assembly, dir: Direction, fmax: f64) -> Vec<f64> {
    let modes = a.modes(fmax).unwrap();
    let mut out: Vec<f64> = Vec::new();
    let mut seen = std::collections::BTreeMap::new();
    for m in modes
        .iter()
        .filter(|m| m.motion == ModeMotion::Bending && m.direction == dir)
    {
        let g = m
            .group
            .expect("violin modes of 4 identical elements are grouped");
        *seen.entry(g).or_insert(0) += 1;
        if seen[&g] == 1 {
            out.push(m.frequency_hz);
        }
    }
    for (g, n) in &seen {
        assert_eq!(*n, 4, "group {g} in {dir}: {n} modes");
    }
    out
}

#[test]
fn niobium_suspensions_match_table_4_3() {
    let cases = [
        (
            "30kg-niobium-ribbons.toml",
            [196.0, 393.0, 590.0, 787.0, 984.0],
            [323.0, 784.0, 1436.0, 2292.0, 3356.0],
        ),
        (
            "30kg-niobium-orthogonal-ribbons.toml",
            [224.0, 579.0, 1119.0, 1854.0, 2781.0],
            [199.0, 398.0, 598.0, 797.0, 997.0],
        ),
        (
            "30kg-niobium-tubes.toml",
            [257.0, 763.0, 1564.0, 2639.0, 3933.0],
            [418.0, 1074.0, 2038.0, 3317.0, 4917.0],
        ),
    ];
    for (file, tx, ty) in cases {
        let a = model(file);
        for (dir, table) in [(Direction::X, tx), (Direction::Y, ty)] {
            let f = bending_groups(&a, dir, table[4] * 1.03);
            assert!(f.len() >= 5, "{file} {dir}: {f:?}");
            for (i, (got, want)) in f.iter().zip(table).enumerate() {
                let d = got / want - 1.0;
                println!(
                    "{file} {dir} f{}: {got:.1} Hz, thesis {want}, {:+.2} %",
                    i + 1,
                    100.0 * d
                );
                assert!(d.abs() < 0.025, "{file} {dir} f{}: {got} vs {want}", i + 1);
            }
        }
    }
}

#[test]
fn fused_silica_suspensions_match_fig_4_7() {
    for (file, thesis) in [
        ("30kg-fused-silica-ribbons.toml", 413.0),
        ("30kg-fused-silica-orthogonal-ribbons.toml", 442.0),
    ] {
        let f = bending_groups(&model(file), Direction::X, 500.0)[0];
        assert!((f / thesis - 1.0).abs() < 0.01, "{file}: {f} vs {thesis}");
    }
    // the tube: stiffer in both planes than the ribbons (sec. 4.4.9)
    let t = model("30kg-fused-silica-tubes.toml");
    let r = model("30kg-fused-silica-ribbons.toml");
    assert!(
        bending_groups(&t, Direction::X, 800.0)[0] > bending_groups(&r, Direction::X, 800.0)[0]
    );
    let (ty, ry) = (
        bending_groups(&t, Direction::Y, 800.0),
        bending_groups(&r, Direction::Y, 800.0),
    );
    assert!(ty[0] > ry[0], "{ty:?} {ry:?}");
}

#[test]
fn a_thin_silica_tube_wall_needs_the_explicit_option() {
    let path = format!(
        "{}/../../examples/assembly/30kg-fused-silica-tubes.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("allow_thin_sections = true\n", "");
    let e = load_model(&text).unwrap_err().to_string();
    assert!(
        e.contains("element.element") && e.contains("allow_thin_sections"),
        "{e}"
    );
}
