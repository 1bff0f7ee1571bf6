//! The one interface of docs/conventions.md, across commands: the same
//! `--freq` grid everywhere, `--set` paths as errors print them, errors from
//! an override that name the override.

mod common;

use common::run;
use serde_json::Value;

/// The frequencies a command's JSON reports, wherever it keeps them.
fn frequencies(v: &Value) -> Vec<f64> {
    fn find(v: &Value, out: &mut Option<Vec<f64>>) {
        match v {
            Value::Object(m) => {
                for (k, x) in m {
                    if out.is_some() {
                        return;
                    }
                    if k == "frequency_hz" {
                        if let Value::Array(a) = x {
                            *out = Some(a.iter().filter_map(Value::as_f64).collect());
                            return;
                        }
                    }
                    find(x, out);
                }
            }
            Value::Array(a) => {
                // a list of points, each with its own frequency
                let pts: Vec<f64> = a
                    .iter()
                    .filter_map(|p| p.get("frequency_hz"))
                    .filter_map(Value::as_f64)
                    .collect();
                if !pts.is_empty() && pts.len() == a.len() {
                    *out = Some(pts);
                    return;
                }
                for x in a {
                    find(x, out);
                }
            }
            _ => {}
        }
    }
    let mut out = None;
    find(v, &mut out);
    out.expect("the JSON holds frequencies")
}

fn grid_of(args: &[&str]) -> Vec<f64> {
    let (ok, out, err) = run(args);
    assert!(ok, "gwsus {args:?}: {err}");
    frequencies(&serde_json::from_str(&out).unwrap())
}

/// Every command that takes `--freq` reads a spec as the same grid, and
/// that grid is `gwsus::freq::parse_freq_spec`'s (issue 11: "any --freq spec
/// means the same grid on every command").
#[test]
fn a_freq_spec_is_the_same_grid_on_every_command() {
    for spec in ["2:7:50", "3:40", "5,50,500", "1 kHz", "10 Hz:4:1 kHz"] {
        let want = gwsus::freq::parse_freq_spec(spec).unwrap();
        let cmds: [Vec<&str>; 5] = [
            vec!["filter", "zpk([1],[10],1,\"n\")", "--freq", spec, "--json"],
            vec![
                "tf", "--from", "tm.L", "--to", "readout", "--freq", spec, "--json",
            ],
            vec![
                "noise",
                "examples/assembly/aigo-chain.toml",
                "--freq",
                spec,
                "--json",
            ],
            vec![
                "loss",
                "--material",
                "niobium",
                "--ribbon-thickness",
                "25 um",
                "--ribbon-width",
                "3 mm",
                "--freq",
                spec,
                "--json",
            ],
            vec![
                "violin-noise",
                "examples/elements/table-4.3-niobium-ribbon.toml",
                "--freq",
                spec,
                "--json",
            ],
        ];
        for c in &cmds {
            let got = grid_of(c);
            assert_eq!(got.len(), want.len(), "{c:?}");
            for (g, w) in got.iter().zip(&want) {
                // JSON prints the shortest round-trip form: exact
                assert_eq!(g, w, "{c:?}");
            }
        }
        // `loop` keeps other frequencies too (gain margins): its --freq
        // rows are the key `closed_loop`
        let args = [
            "loop",
            "examples/control/initial_lock.toml",
            "--freq",
            spec,
            "--json",
        ];
        let (ok, out, err) = run(&args);
        assert!(ok, "gwsus {args:?}: {err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(frequencies(&v["closed_loop"]), want, "{args:?}");
    }
}

#[test]
fn errors_from_an_override_name_the_override_on_every_file_kind() {
    for (args, set) in [
        (
            vec!["loop", "examples/control/initial_lock.toml"],
            "plant.gain=2",
        ),
        (vec!["report"], "element.ribbon.thicknes=50um"),
        (
            vec![
                "modes",
                "examples/elements/table-3.2-fused-silica-fibre.toml",
            ],
            "element.lenght=1",
        ),
        (
            vec!["damping", "examples/electrostatic/aigo_damping.toml"],
            "loop.L.kpp=1",
        ),
    ] {
        let mut a = args.clone();
        a.extend(["--set", set]);
        let (ok, _, err) = run(&a);
        assert!(!ok, "{a:?} should fail");
        assert!(
            err.contains(&format!("--set {set}")) && err.contains("unknown field"),
            "{a:?}: {err}"
        );
        assert!(
            !err.contains(" line "),
            "{a:?} quotes a rewritten line: {err}"
        );
    }
}

/// `section[1]` (as errors print it) and `section.1` are one path, and the
/// override reaches the physics: a thicker fibre under the same tension has
/// its string-like violin mode lower by the ratio of radii (f = sqrt(T/mu) /
/// 2L, mu ~ r^2), to within the bending correction (well under 1 %).
#[test]
fn bracket_and_dotted_set_paths_are_one_path() {
    let file = "examples/elements/table-3.2-fused-silica-fibre.toml";
    let first = |set: Option<&str>| -> f64 {
        let mut a = vec!["modes", file, "--fmax", "600", "--json"];
        if let Some(s) = set {
            a.extend(["--set", s]);
        }
        let (ok, out, err) = run(&a);
        assert!(ok, "{a:?}: {err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        v["modes"][0]["frequency_hz"].as_f64().unwrap()
    };
    let base = first(None);
    let bracket = first(Some("section[1].fibre.radius=\"250 um\""));
    let dotted = first(Some("element.section.1.fibre.radius=\"250 um\""));
    assert_eq!(bracket, dotted);
    let ratio = bracket / base;
    assert!((ratio / (236.0 / 250.0) - 1.0).abs() < 5e-3, "{ratio}");
}

#[test]
fn cryo_refuses_a_mirror_colder_than_its_bath_before_looking_up_tables() {
    let (ok, _, err) = run(&[
        "cryo",
        "--material",
        "sapphire",
        "--absorbed-power",
        "0.5 W",
        "--mirror-temperature",
        "3 K",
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
    ]);
    assert!(!ok);
    assert!(
        err.contains("--mirror-temperature 3 K") && err.contains("above --bath-temperature"),
        "{err}"
    );
}
