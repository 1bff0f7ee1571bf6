//! `gwsus sweep`, `sweep merge`, `montecarlo` and `optimize`: resumed and
//! sharded runs give the files of a single uninterrupted run, byte for byte.

mod common;

use common::{root, temp_dir};
use std::path::Path;
use std::process::Command;

const MODEL: &str = "examples/elements/pendulum-with-test-mass.toml";

fn gwsus(args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_gwsus"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "gwsus {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

fn sweep_args<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "sweep",
        MODEL,
        "--vary",
        "element.section[1].ribbon.thickness=90 um:110 um:3",
        "--vary",
        "element.section[1].length=log:280 mm:320 mm:2",
        "--metric",
        "freq:violin-x-1",
        "--metric",
        "dilution:pendulum-x",
        "--metric",
        "noise:100 Hz",
        "--constraint",
        "safety_factor>=3",
        "--out",
        out,
    ];
    a.extend_from_slice(extra);
    a
}

fn read(d: &Path, f: &str) -> String {
    std::fs::read_to_string(d.join(f)).unwrap_or_else(|e| panic!("{}: {e}", d.join(f).display()))
}

#[test]
fn resumed_and_merged_runs_equal_the_single_run() {
    let base = temp_dir("studies-resume");
    let full = base.join("full");
    let fs = full.to_str().unwrap();
    gwsus(&sweep_args(fs, &[]));
    let jl = read(&full, "points.jsonl");
    assert_eq!(jl.lines().count(), 6);
    let csv = read(&full, "points.csv");
    assert!(
        csv.starts_with(
            "index,element.section.1.ribbon.thickness,element.section.1.length,freq:violin-x-1,"
        ),
        "{csv}"
    );

    // a killed run: two points out of order and a line cut half-way
    let part = base.join("part");
    let ps = part.to_str().unwrap();
    gwsus(&sweep_args(ps, &[]));
    let lines: Vec<&str> = jl.lines().collect();
    let cut = format!(
        "{}\n{}\n{}",
        lines[3],
        lines[1],
        &lines[4][..lines[4].len() / 2]
    );
    std::fs::write(part.join("points.jsonl"), cut).unwrap();
    std::fs::remove_file(part.join("points.csv")).unwrap();
    gwsus(&sweep_args(ps, &["--resume"]));
    for f in ["points.jsonl", "points.csv", "study.json", "summary.md"] {
        assert_eq!(read(&part, f), read(&full, f), "{f} after --resume");
    }
    // --resume on another study is refused
    let o = Command::new(env!("CARGO_BIN_EXE_gwsus"))
        .args([
            "sweep",
            MODEL,
            "--vary",
            "element.load=7 kg",
            "--metric",
            "freq:violin-x-1",
            "--out",
            ps,
            "--resume",
        ])
        .current_dir(root())
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("another study"));

    // three shards merged
    let mut dirs = Vec::new();
    for k in 0..3 {
        let d = base.join(format!("shard{k}"));
        let shard = format!("{k}/3");
        gwsus(&sweep_args(d.to_str().unwrap(), &["--shard", &shard]));
        assert_eq!(read(&d, "points.jsonl").lines().count(), 2);
        dirs.push(d);
    }
    let merged = base.join("merged");
    let mut args = vec!["sweep", "merge"];
    let ds: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
    args.extend(ds.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    gwsus(&args);
    for f in ["points.jsonl", "points.csv", "study.json", "summary.md"] {
        assert_eq!(read(&merged, f), read(&full, f), "{f} after merge");
    }
    // a missing shard is an error that says so
    let o = Command::new(env!("CARGO_BIN_EXE_gwsus"))
        .args([
            "sweep",
            "merge",
            &ds[0],
            &ds[1],
            "--out",
            merged.to_str().unwrap(),
        ])
        .current_dir(root())
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("in none of the shards"));
    // a 2-D sweep has heat maps and no line plots; a 1-D sweep has one
    // line plot per metric
    assert!(!full.join("plot-1.svg").exists());
    assert!(read(&full, "map-1.svg").contains("<svg"));
    let one = base.join("one");
    gwsus(&[
        "sweep",
        MODEL,
        "--vary",
        "element.section[1].ribbon.thickness=90 um:110 um:3",
        "--metric",
        "freq:violin-x-1",
        "--out",
        one.to_str().unwrap(),
    ]);
    assert!(read(&one, "plot-1.svg").contains("<svg"));
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn a_study_file_is_the_same_sweep_as_the_flags() {
    let base = temp_dir("studies-file");
    let study = base.join("study.toml");
    let model = root().join(MODEL);
    std::fs::write(
        &study,
        format!(
            "[study]\nmodel = {:?}\nmetrics = [\"freq:violin-x-1\"]\nvary = [{{ path = \"element.section[1].length\", values = \"290 mm, 310 mm\" }}]\n",
            model.display().to_string()
        ),
    )
    .unwrap();
    let a = gwsus(&["sweep", study.to_str().unwrap(), "--json"]);
    let b = gwsus(&[
        "sweep",
        MODEL,
        "--vary",
        "element.section[1].length=290 mm, 310 mm",
        "--metric",
        "freq:violin-x-1",
        "--json",
    ]);
    let pa: serde_json::Value = serde_json::from_str(&a).unwrap();
    let pb: serde_json::Value = serde_json::from_str(&b).unwrap();
    assert_eq!(pa["points"], pb["points"]);
    // a longer string vibrates lower
    let f = |k: usize| {
        pa["points"][k]["metrics"]["freq:violin-x-1"]
            .as_f64()
            .unwrap()
    };
    assert!(f(1) < f(0));
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn monte_carlo_and_optimize_run_from_the_command_line() {
    let base = temp_dir("studies-mc");
    let args = |out: &str| -> Vec<String> {
        [
            "montecarlo",
            MODEL,
            "--perturb",
            "element.section[1].ribbon.thickness=normal(0, 2 um)",
            "--perturb",
            "element.section[1].length=uniform(-1%, 1%)",
            "--samples",
            "8",
            "--seed",
            "3",
            "--metric",
            "freq:violin-x-1",
            "--out",
            out,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let (a, b) = (base.join("a"), base.join("b"));
    let aa = args(a.to_str().unwrap());
    gwsus(&aa.iter().map(String::as_str).collect::<Vec<_>>());
    let bb = args(b.to_str().unwrap());
    gwsus(&bb.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(read(&a, "points.jsonl"), read(&b, "points.jsonl"));
    let st: serde_json::Value = serde_json::from_str(&read(&a, "statistics.json")).unwrap();
    assert_eq!(st[0]["count"], 8);
    assert!(st[0]["std"].as_f64().unwrap() > 0.0);
    // the thickness barely moves a string's frequency, the length does:
    // the length is the stronger rank correlation (negative: longer, lower)
    let rho = |k: usize| st[0]["spearman"][k][1].as_f64().unwrap();
    assert!(rho(1) < 0.0 && rho(1).abs() > rho(0).abs(), "{st}");

    // the safety factor grows with the ribbon's thickness, and so does the
    // pendulum dilution: the largest safety factor with the dilution at
    // most that of a 100 um ribbon is the 100 um ribbon
    let d0: serde_json::Value = serde_json::from_str(&gwsus(&[
        "sweep",
        MODEL,
        "--vary",
        "element.section[1].ribbon.thickness=100 um",
        "--metric",
        "dilution:pendulum-x",
        "--json",
    ]))
    .unwrap();
    let d0 = d0["points"][0]["metrics"]["dilution:pendulum-x"]
        .as_f64()
        .unwrap();
    let c = format!("dilution:pendulum-x<={d0:e}");
    let out = gwsus(&[
        "optimize",
        MODEL,
        "--vary",
        "element.section[1].ribbon.thickness=50 um:200 um",
        "--maximize",
        "safety_factor",
        "--subject-to",
        &c,
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["feasible"], true);
    let t = v["best"]["params"]["element.section.1.ribbon.thickness"]
        .as_f64()
        .unwrap();
    assert!((t / 100e-6 - 1.0).abs() < 1e-6, "{t}");
    let _ = std::fs::remove_dir_all(&base);
}
