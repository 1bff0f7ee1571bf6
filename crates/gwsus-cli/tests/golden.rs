//! Golden-trace regression tests, in the spirit of pygwinc's: every CSV that
//! `gwsus study materials` (and `gwsus report` on the chapter-2 AIGO model file)
//! writes is compared, cell by cell, with a stored reference at 1e-6
//! fractional tolerance.
//!
//! A change that moves a curve must say so. If the change is intended,
//! regenerate the references with
//!
//!     GWSUS_BLESS=1 cargo test -p gwsus-cli --test golden
//!
//! and state in the commit message which curves moved, by how much and why.

mod common;

use std::path::{Path, PathBuf};

const TOLERANCE: f64 = 1e-6;

/// The chapter-2 (`[suspension]`) AIGO model file.
const CH2_AIGO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/aigo.toml");

fn golden_dir(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name)
}

fn blessing() -> bool {
    std::env::var("GWSUS_BLESS").is_ok_and(|v| v == "1")
}

fn csv_files(dir: &Path, keep: &dyn Fn(&str) -> bool) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".csv") && keep(n))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= TOLERANCE * a.abs().max(b.abs())
}

/// Compare one CSV with its reference; a list of differences (empty if equal).
fn compare(name: &str, got: &str, want: &str) -> Vec<String> {
    let mut diffs = Vec::new();
    let (g, w): (Vec<&str>, Vec<&str>) = (got.lines().collect(), want.lines().collect());
    if g.len() != w.len() {
        diffs.push(format!(
            "{name}: {} rows, reference has {}",
            g.len(),
            w.len()
        ));
        return diffs;
    }
    for (i, (gl, wl)) in g.iter().zip(&w).enumerate() {
        let (gc, wc): (Vec<&str>, Vec<&str>) = (gl.split(',').collect(), wl.split(',').collect());
        if gc.len() != wc.len() {
            diffs.push(format!(
                "{name} line {}: {} columns, reference {}",
                i + 1,
                gc.len(),
                wc.len()
            ));
            continue;
        }
        let header: Vec<&str> = w[0].split(',').collect();
        for (j, (a, b)) in gc.iter().zip(&wc).enumerate() {
            let same = match (a.parse::<f64>(), b.parse::<f64>()) {
                (Ok(x), Ok(y)) => close(x, y),
                _ => a == b,
            };
            if !same {
                diffs.push(format!(
                    "{name} line {} column {:?}: got {a}, reference {b}",
                    i + 1,
                    header.get(j).unwrap_or(&"?")
                ));
            }
        }
    }
    diffs
}

fn check_against_golden(name: &str, out: &Path, keep: &dyn Fn(&str) -> bool) {
    let gold = golden_dir(name);
    let produced = csv_files(out, keep);
    assert!(!produced.is_empty(), "no CSV written to {}", out.display());
    if blessing() {
        let _ = std::fs::remove_dir_all(&gold);
        std::fs::create_dir_all(&gold).unwrap();
        for f in &produced {
            std::fs::copy(out.join(f), gold.join(f)).unwrap();
        }
        eprintln!(
            "blessed {} golden files in {}",
            produced.len(),
            gold.display()
        );
        return;
    }
    let reference = csv_files(&gold, &|_| true);
    assert_eq!(
        produced,
        reference,
        "the set of CSV files differs from {}; regenerate with GWSUS_BLESS=1 if intended",
        gold.display()
    );
    let mut diffs = Vec::new();
    for f in &produced {
        let got = std::fs::read_to_string(out.join(f)).unwrap();
        // Well-formed: every row has as many cells as the header.
        let width = got.lines().next().map_or(0, |h| h.split(',').count());
        for (i, line) in got.lines().enumerate() {
            assert_eq!(
                line.split(',').count(),
                width,
                "{f} line {}: ragged CSV",
                i + 1
            );
        }
        let want = std::fs::read_to_string(gold.join(f)).unwrap();
        diffs.extend(compare(f, &got, &want));
    }
    assert!(
        diffs.is_empty(),
        "{} cells differ from the golden traces by more than {TOLERANCE} (first 20):\n{}\n\
         If the change is intended: GWSUS_BLESS=1 cargo test -p gwsus-cli --test golden, \
         and say in the commit which curves moved and why.",
        diffs.len(),
        diffs
            .iter()
            .take(20)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn study_materials_matches_golden_traces() {
    let out = common::temp_dir("golden-study");
    common::ok(&["study", "materials", "--out", out.to_str().unwrap()]);
    check_against_golden("study-materials", &out, &|_| true);
    // Plots are written (SVG and PNG) but not compared.
    for stem in ["fig2_1_fibre_loss", "fig2_5a_10hz", "fig2_7_niobium_100hz"] {
        assert!(out.join(format!("{stem}.svg")).exists());
        assert!(out.join(format!("{stem}.png")).exists());
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// The thesis's printed forms of eqs. 2.17-2.21 (`--as-printed`): only the
/// noise figures differ from the default, so only they are kept.
#[test]
fn study_materials_as_printed_matches_golden_traces() {
    let out = common::temp_dir("golden-study-printed");
    common::ok(&[
        "study",
        "materials",
        "--as-printed",
        "--out",
        out.to_str().unwrap(),
    ]);
    check_against_golden("study-materials-as-printed", &out, &|n| {
        n.starts_with("fig2_6") || n.starts_with("fig2_7")
    });
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn report_aigo_matches_golden_traces() {
    let out = common::temp_dir("golden-report");
    // the chapter-2 report of the `[suspension]` AIGO file
    common::ok(&["report", CH2_AIGO, "--out", out.to_str().unwrap()]);
    check_against_golden("report-aigo", &out, &|_| true);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn comparison_catches_a_moved_curve() {
    let want = "f,a\n1.0e0,2.0e-7\n";
    assert!(compare("t", "f,a\n1.0e0,2.0000001e-7\n", want).is_empty());
    assert_eq!(compare("t", "f,a\n1.0e0,2.00001e-7\n", want).len(), 1);
    assert_eq!(compare("t", "f,b\n1.0e0,2.0e-7\n", want).len(), 1);
}
