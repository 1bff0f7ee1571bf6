//! Mutation harness over the command-line argument grammar (issue 15 item
//! 8; the model files are covered by crates/gwsus/tests/fuzz_models.rs).
//! Every value-taking flag of the common commands is given each absurd
//! value class (zero, negative, NaN, infinity, 1e300, 1e-300, a unit that
//! overflows after scaling, a wrong unit, text, empty, reversed and huge
//! ranges, 2^62). Each run must exit 0 with finite JSON or exit 1 with an
//! `error:` that names the flag or the value; never a panic (exit 101), a
//! signal or a hang (10 s budget per case).
//!
//! `GWSUS_FUZZ_CLI_CASES=N` runs the first N cases of the fixed order (all
//! by default, a few hundred; about 10 s in the debug build).

mod common;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const VALUES: &[&str] = &[
    "0",
    "-1",
    "nan",
    "inf",
    "1e300",
    "1e-300",
    "1e308 km",
    "5 kg",
    "abc",
    "",
    "10:1:1",
    "1:1000000000:10",
    "4611686018427387904",
];

/// (base arguments, the flag whose value is mutated)
fn slots() -> Vec<(Vec<&'static str>, &'static str)> {
    let asm = "examples/assembly/aigo.toml";
    let el = "examples/elements/table-3.2-fused-silica-fibre.toml";
    vec![
        (
            vec!["tf", asm, "--from", "tm.force.x", "--to", "tm.x", "--json"],
            "--freq",
        ),
        (vec!["noise", asm, "--json"], "--freq"),
        (vec!["noise", asm, "--freq", "100", "--json"], "--modal"),
        (vec!["modes", asm, "--json"], "--fmax"),
        (vec!["modes", el, "--json"], "--fmax"),
        (
            vec!["violin-noise", el, "--json", "--freq", "100"],
            "--fmax",
        ),
        (vec!["violin-noise", el, "--json"], "--freq"),
        (vec!["filter", "zpk([1],[10],1)", "--json"], "--freq"),
        (
            vec!["chain", "examples/assembly/quad-1d.toml", "--json"],
            "--freq",
        ),
        (
            vec![
                "loss",
                "--material",
                "niobium",
                "--ribbon-width",
                "3 mm",
                "--freq",
                "100",
                "--json",
            ],
            "--ribbon-thickness",
        ),
        (
            vec![
                "loss",
                "--material",
                "niobium",
                "--fibre-radius",
                "1 mm",
                "--json",
            ],
            "--freq",
        ),
        (
            vec![
                "cryo",
                "--material",
                "sapphire",
                "--mirror-temperature",
                "20 K",
                "--bath-temperature",
                "4 K",
                "--length",
                "0.3 m",
                "--mirror-radius",
                "0.15 m",
                "--mirror-thickness",
                "0.1 m",
                "--elements",
                "4",
                "--json",
            ],
            "--absorbed-power",
        ),
        (
            vec![
                "cryo",
                "--material",
                "sapphire",
                "--absorbed-power",
                "1 W",
                "--bath-temperature",
                "4 K",
                "--length",
                "0.3 m",
                "--mirror-radius",
                "0.15 m",
                "--mirror-thickness",
                "0.1 m",
                "--elements",
                "4",
                "--json",
            ],
            "--mirror-temperature",
        ),
        (vec!["materials", "--json"], "--temperature"),
        (
            vec!["pin", "examples/pin/aigo_niobium_peg.toml", "--json"],
            "--set=pin.exposed_length",
        ),
        (
            vec!["report", "--json", "--out", "OUT"],
            "--set=body.tm.mass",
        ),
        (
            vec!["loop", "examples/control/yaw.toml", "--json"],
            "--set=filter.1.a",
        ),
        (
            vec!["simulate", "examples/control/mirror_stop.toml", "--json"],
            "--dt",
        ),
        (
            vec!["simulate", "examples/control/mirror_stop.toml", "--json"],
            "--t-end",
        ),
        (
            vec!["simulate", "examples/control/mirror_stop.toml", "--json"],
            "--set=mirror_stop.tau",
        ),
        (
            vec![
                "simulate",
                "examples/control/pendulum_pd.toml",
                "--response",
                "step",
                "--json",
            ],
            "--t-end",
        ),
    ]
}

fn finite_json(s: &str) -> Result<(), String> {
    let v: serde_json::Value = serde_json::from_str(s).map_err(|e| format!("not JSON: {e}"))?;
    fn walk(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
            serde_json::Value::Array(a) => a.iter().all(walk),
            serde_json::Value::Object(m) => m.values().all(walk),
            _ => true,
        }
    }
    if walk(&v) {
        Ok(())
    } else {
        Err("a non-finite number".into())
    }
}

#[test]
fn absurd_argument_values_exit_cleanly() {
    let limit: usize = std::env::var("GWSUS_FUZZ_CLI_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(usize::MAX);
    let mut cases = Vec::new();
    for (base, flag) in slots() {
        for v in VALUES {
            cases.push((base.clone(), flag, *v));
        }
    }
    let (mut ok, mut errors, mut bad) = (0, 0, Vec::new());
    let start = Instant::now();
    let tmp = common::temp_dir("fuzz-cli");
    for (base, flag, value) in cases.into_iter().take(limit) {
        let out_dir = tmp.join("out").display().to_string();
        let mut args: Vec<String> = base
            .iter()
            .map(|s| {
                if *s == "OUT" {
                    out_dir.clone()
                } else {
                    s.to_string()
                }
            })
            .collect();
        let (name, shown) = match flag.strip_prefix("--set=") {
            Some(path) => {
                args.push("--set".into());
                args.push(format!("{path}={value}"));
                ("--set", path.to_string())
            }
            None => {
                args.push(format!("{flag}={value}"));
                (flag, flag.to_string())
            }
        };
        // to files, not pipes: a large --json output must not block the
        // child while the budget loop waits for it
        let (so, se) = (tmp.join("stdout"), tmp.join("stderr"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_gwsus"))
            .args(&args)
            .current_dir(common::root())
            .stdout(Stdio::from(std::fs::File::create(&so).unwrap()))
            .stderr(Stdio::from(std::fs::File::create(&se).unwrap()))
            .spawn()
            .unwrap();
        let t = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break Some(s);
            }
            if t.elapsed() > Duration::from_secs(10) {
                let _ = child.kill();
                break None;
            }
            std::thread::sleep(Duration::from_millis(2));
        };
        let _ = child.wait();
        let (stdout, stderr) = (
            std::fs::read_to_string(&so).unwrap_or_default(),
            std::fs::read_to_string(&se).unwrap_or_default(),
        );
        let what = format!("gwsus {}", args.join(" "));
        match status.and_then(|s| s.code()) {
            None => bad.push(format!("{what}: hang or signal")),
            Some(0) => match finite_json(&stdout) {
                Ok(()) => ok += 1,
                Err(e) => bad.push(format!("{what}: exit 0 with {e}")),
            },
            Some(1) | Some(2) => {
                let named = stderr.contains(name)
                    || stderr.contains(&shown)
                    || (!value.is_empty() && stderr.contains(value));
                if stderr.contains("error") && named {
                    errors += 1;
                } else {
                    bad.push(format!(
                        "{what}: error names neither {name} nor {value:?}: {stderr}"
                    ));
                }
            }
            Some(c) => bad.push(format!("{what}: exit {c}: {stderr}")),
        }
    }
    eprintln!(
        "fuzz_cli: {} cases in {:.1} s: {ok} finite results, {errors} clean errors, {} bad",
        ok + errors + bad.len(),
        start.elapsed().as_secs_f64(),
        bad.len()
    );
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(
        bad.is_empty(),
        "{} bad cases:\n{}",
        bad.len(),
        bad.join("\n")
    );
}
