//! Golden JSON of the commands on the example files (issue 11: "golden
//! traces taken before the refactor prove" that no number moved).
//!
//! Each case runs one command with `--json` from the workspace root and
//! compares the output, value by value, with `tests/golden-json/CASE.json`:
//! strings, booleans, keys and array lengths exactly; numbers to 1e-9
//! relative. A number inside an array of numbers may also differ by 1e-9 of
//! the largest magnitude in that array: a cross-coupling trace of 1e-25
//! beside a direct term of 1e-9 is rounding, and no refactor keeps rounding
//! bit for bit.
//!
//! The references are written only by an explicit bless:
//!
//!     GWSUS_BLESS=1 cargo test -p gwsus-cli --test golden_json
//!
//! and a commit that blesses says which numbers moved, by how much and why.

mod common;

use serde_json::Value;
use std::path::PathBuf;

const REL: f64 = 1e-9;

/// (case name, arguments). Chosen to cover every command that prints JSON
/// on a real example, while staying quick in the debug profile.
const CASES: &[(&str, &[&str])] = &[
    ("report-default", &["report", "--json", "--out", "@OUT"]),
    (
        "report-aligo-quad",
        &[
            "report",
            "examples/assembly/aligo-quad.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-quad-like",
        &[
            "report",
            "examples/assembly/quad-like.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-aigo-chain",
        &[
            "report",
            "examples/assembly/aigo-chain.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-ch2-aigo",
        &["report", "examples/aigo.toml", "--json", "--out", "@OUT"],
    ),
    (
        "modes-aigo",
        &["modes", "examples/assembly/aigo.toml", "--json"],
    ),
    (
        "modes-niobium-ribbon",
        &[
            "modes",
            "examples/elements/table-4.3-niobium-ribbon.toml",
            "--json",
        ],
    ),
    (
        "modes-fibre",
        &[
            "modes",
            "examples/elements/table-3.2-fused-silica-fibre.toml",
            "--json",
        ],
    ),
    (
        "noise-aigo",
        &[
            "noise",
            "examples/assembly/aigo.toml",
            "--freq",
            "5:40:3000",
            "--json",
        ],
    ),
    (
        "noise-aligo-quad",
        &[
            "noise",
            "examples/assembly/aligo-quad.toml",
            "--freq",
            "5:40:100",
            "--json",
        ],
    ),
    (
        "tf-aigo",
        &[
            "tf",
            "examples/assembly/aigo.toml",
            "--from",
            "ground.L",
            "--to",
            "readout",
            "--freq",
            "0.1:80:100",
            "--json",
        ],
    ),
    (
        "statespace-aigo",
        &["statespace", "examples/assembly/aigo.toml", "--json"],
    ),
    (
        "violin-noise-niobium-ribbon",
        &[
            "violin-noise",
            "examples/elements/table-4.3-niobium-ribbon.toml",
            "--freq",
            "10,100,1000,3000",
            "--json",
        ],
    ),
    (
        "loss-ribbon",
        &[
            "loss",
            "--material",
            "fused-silica",
            "--ribbon-thickness",
            "50 um",
            "--ribbon-width",
            "1.47 mm",
            "--elements",
            "4",
            "--freq",
            "1,10,100,1000",
            "--json",
        ],
    ),
    (
        "cryo-sapphire",
        &[
            "cryo",
            "--material",
            "sapphire",
            "--absorbed-power",
            "0.5 W",
            "--mirror-temperature",
            "20 K",
            "--bath-temperature",
            "4 K",
            "--length",
            "250 mm",
            "--mirror-radius",
            "140 mm",
            "--mirror-thickness",
            "120 mm",
            "--elements",
            "4",
            "--json",
        ],
    ),
    ("materials", &["materials", "--json"]),
    (
        "loop-initial-lock",
        &["loop", "examples/control/initial_lock.toml", "--json"],
    ),
    (
        "loop-local-horizontal",
        &["loop", "examples/control/local_horizontal.toml", "--json"],
    ),
    ("loop-yaw", &["loop", "examples/control/yaw.toml", "--json"]),
    (
        "filter-foton",
        &["filter", "zpk([1;10],[0.1;0.1;300],3,\"n\")", "--json"],
    ),
    (
        "esd-aigo-actuator",
        &["esd", "examples/electrostatic/aigo_actuator.toml", "--json"],
    ),
    (
        "damping-aigo",
        &[
            "damping",
            "examples/electrostatic/aigo_damping.toml",
            "--json",
        ],
    ),
    (
        "field-thesis-comb",
        &["field", "examples/electrostatic/thesis_comb.toml", "--json"],
    ),
    (
        "field-aigo-rings",
        &["field", "examples/electrostatic/aigo_rings.toml", "--json"],
    ),
    // the report on every other example assembly
    (
        "report-aigo",
        &[
            "report",
            "examples/assembly/aigo.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-aigo-four-ribbons",
        &[
            "report",
            "examples/assembly/aigo-four-ribbons.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-aigo-control-mass",
        &[
            "report",
            "examples/assembly/aigo-control-mass.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-aligo-quad-20mm-necks",
        &[
            "report",
            "examples/assembly/aligo-quad-20mm-necks.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-sloped-blades",
        &[
            "report",
            "examples/assembly/sloped-blades.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-30kg-fused-silica-ribbons",
        &[
            "report",
            "examples/assembly/30kg-fused-silica-ribbons.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-30kg-fused-silica-orthogonal-ribbons",
        &[
            "report",
            "examples/assembly/30kg-fused-silica-orthogonal-ribbons.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-30kg-fused-silica-tubes",
        &[
            "report",
            "examples/assembly/30kg-fused-silica-tubes.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-30kg-niobium-ribbons",
        &[
            "report",
            "examples/assembly/30kg-niobium-ribbons.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-30kg-niobium-orthogonal-ribbons",
        &[
            "report",
            "examples/assembly/30kg-niobium-orthogonal-ribbons.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
    (
        "report-30kg-niobium-tubes",
        &[
            "report",
            "examples/assembly/30kg-niobium-tubes.toml",
            "--json",
            "--out",
            "@OUT",
        ],
    ),
];

fn golden_path(case: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden-json")
        .join(format!("{case}.json"))
}

fn blessing() -> bool {
    std::env::var("GWSUS_BLESS").is_ok_and(|v| v == "1")
}

/// Keys whose values are not physics: paths to the output folder or the
/// input file as given, which differ between runs and machines.
fn volatile(key: &str) -> bool {
    matches!(key, "out" | "out_dir" | "output" | "files" | "written")
}

/// Compare `got` with `want`; push a description of each difference.
fn compare(path: &str, got: &Value, want: &Value, scale: f64, diffs: &mut Vec<String>) {
    match (got, want) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            let tol = REL * a.abs().max(b.abs()).max(scale);
            if a != b && (a - b).abs() > tol {
                diffs.push(format!("{path}: got {a:e}, reference {b:e}"));
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                diffs.push(format!(
                    "{path}: {} entries, reference {}",
                    a.len(),
                    b.len()
                ));
                return;
            }
            let scale = b
                .iter()
                .filter_map(Value::as_f64)
                .fold(0.0_f64, |m, x| m.max(x.abs()));
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                compare(&format!("{path}[{i}]"), x, y, scale, diffs);
            }
        }
        (Value::Object(a), Value::Object(b)) => {
            let ka: Vec<&String> = a.keys().collect();
            let kb: Vec<&String> = b.keys().collect();
            if ka != kb {
                diffs.push(format!("{path}: keys {ka:?}, reference {kb:?}"));
                return;
            }
            for (k, v) in a {
                if volatile(k) {
                    continue;
                }
                compare(&format!("{path}.{k}"), v, &b[k], 0.0, diffs);
            }
        }
        (a, b) => {
            if a != b {
                diffs.push(format!("{path}: got {a}, reference {b}"));
            }
        }
    }
}

fn run_case(case: &str, args: &[&str]) -> Result<(), String> {
    let out = common::temp_dir(&format!("golden-json-{case}"));
    let args: Vec<String> = args
        .iter()
        .map(|a| a.replace("@OUT", out.to_str().unwrap()))
        .collect();
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let (ok, stdout, stderr) = common::run(&refs);
    let _ = std::fs::remove_dir_all(&out);
    if !ok {
        return Err(format!("{case}: gwsus {args:?} failed: {stderr}"));
    }
    let got: Value = serde_json::from_str(&stdout)
        .map_err(|e| format!("{case}: output is not JSON ({e}): {stdout:.200}"))?;
    let path = golden_path(case);
    // A bless rewrites only the references that no longer match, so the
    // others keep the values they were recorded with (not this run's
    // rounding).
    let matches = std::fs::read_to_string(&path).is_ok_and(|t| {
        let mut d = Vec::new();
        compare("", &got, &serde_json::from_str(&t).unwrap(), 0.0, &mut d);
        d.is_empty()
    });
    if blessing() && !matches {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, serde_json::to_string_pretty(&got).unwrap() + "\n").unwrap();
        eprintln!("blessed {}", path.display());
        return Ok(());
    }
    let text = std::fs::read_to_string(&path).map_err(|e| {
        format!(
            "{case}: no reference {} ({e}); bless with GWSUS_BLESS=1",
            path.display()
        )
    })?;
    let want: Value = serde_json::from_str(&text).unwrap();
    let mut diffs = Vec::new();
    compare("", &got, &want, 0.0, &mut diffs);
    if diffs.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{case}: {} values differ from {} (first 10):\n  {}",
            diffs.len(),
            path.display(),
            diffs
                .iter()
                .take(10)
                .cloned()
                .collect::<Vec<_>>()
                .join("\n  ")
        ))
    }
}

#[test]
fn every_command_matches_its_golden_json() {
    let failures: Vec<String> = CASES
        .iter()
        .filter_map(|(case, args)| run_case(case, args).err())
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} golden cases failed:\n{}\nIf intended: GWSUS_BLESS=1 cargo test -p gwsus-cli \
         --test golden_json, and say in the commit which numbers moved and why.",
        failures.len(),
        CASES.len(),
        failures.join("\n")
    );
}

#[test]
fn comparison_catches_a_moved_number_and_a_changed_key() {
    let want: Value = serde_json::json!({"f": [1.0, 2.0e-7], "k": "L"});
    let mut d = Vec::new();
    compare(
        "",
        &serde_json::json!({"f": [1.0, 2.0e-7 * (1.0 + 1e-12)], "k": "L"}),
        &want,
        0.0,
        &mut d,
    );
    assert!(d.is_empty(), "{d:?}");
    compare(
        "",
        &serde_json::json!({"f": [1.0, 2.1e-7], "k": "L"}),
        &want,
        0.0,
        &mut d,
    );
    assert_eq!(d.len(), 1, "{d:?}");
    d.clear();
    compare(
        "",
        &serde_json::json!({"g": [1.0, 2.0e-7], "k": "L"}),
        &want,
        0.0,
        &mut d,
    );
    assert_eq!(d.len(), 1, "{d:?}");
    d.clear();
    // A tiny entry beside a large one in the same array: rounding, accepted.
    let want: Value = serde_json::json!([1.0, 1e-25]);
    compare("", &serde_json::json!([1.0, 3e-25]), &want, 0.0, &mut d);
    assert!(d.is_empty(), "{d:?}");
}
