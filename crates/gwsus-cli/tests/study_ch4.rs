//! `gwsus study ch4`: the thesis's chapter-4 claims against gwsus. Every
//! claim carries its thesis number and a tolerance justified in its note
//! (docs/study-ch4.md); this test asserts that every claim agrees except
//! exactly the ones docs/study-ch4.md lists as disagreements, that the
//! gwsus numbers that table quotes are the output's, and that the effects
//! the disagreeing claims are about go the thesis's way.

mod common;

use serde_json::Value;
use std::collections::BTreeMap;

fn study(name: &str) -> (Value, std::path::PathBuf) {
    let dir = common::temp_dir(name);
    let out = dir.join("ch4");
    let (ok, stdout, err) =
        common::run(&["study", "ch4", "--out", out.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    (serde_json::from_str(&stdout).unwrap(), out)
}

/// `| `id` | unit | thesis | gwsus | why |` rows of the disagreement table.
fn documented() -> BTreeMap<String, f64> {
    let doc = std::fs::read_to_string(common::root().join("docs/study-ch4.md")).unwrap();
    let sec = &doc[doc.find("## Disagreements").unwrap()..];
    let sec = &sec[..sec.find("**The stiffened").unwrap()];
    sec.lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            (
                cells[1].trim_matches('`').to_string(),
                cells[4].parse::<f64>().unwrap(),
            )
        })
        .collect()
}

#[test]
fn claims_agree_except_the_documented_ones() {
    let (v, out) = study("ch4-claims");
    let claims = v["claims"].as_array().unwrap();
    assert!(claims.len() >= 80, "{} claims", claims.len());
    let by_id: BTreeMap<&str, &Value> = claims
        .iter()
        .map(|c| (c["id"].as_str().unwrap(), c))
        .collect();
    let doc = documented();
    assert!(doc.len() >= 5, "{doc:?}");
    let mut disagree: Vec<&str> = claims
        .iter()
        .filter(|c| !c["agrees"].as_bool().unwrap())
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    disagree.sort();
    let listed: Vec<&str> = doc.keys().map(String::as_str).collect();
    assert_eq!(
        disagree, listed,
        "claims that disagree vs docs/study-ch4.md's table"
    );
    // the documented gwsus numbers are the output's (3 figures)
    for (id, quoted) in &doc {
        let got = by_id[id.as_str()]["gwsus_value"].as_f64().unwrap();
        assert!(
            (got / quoted - 1.0).abs() < 5e-3,
            "{id}: docs quote {quoted}, output {got}"
        );
    }
    // an agreeing claim's check is real: recompute it from the numbers
    for c in claims {
        let (t, g) = (
            c["thesis_value"].as_f64().unwrap(),
            c["gwsus_value"].as_f64().unwrap(),
        );
        let ok = match c["check"].as_str().unwrap() {
            "relative" => (g / t - 1.0).abs() <= c["tolerance"].as_f64().unwrap(),
            "at_most" => g <= t,
            "at_least" => g >= t,
            "exact" => g == t,
            other => panic!("check {other}"),
        };
        assert_eq!(ok, c["agrees"].as_bool().unwrap(), "{c}");
    }
    // directions of the effects behind the disagreements
    let g = |id: &str| by_id[id]["gwsus_value"].as_f64().unwrap();
    for id in [
        "orthogonal-peak-reduction-niobium-db",
        "orthogonal-peak-reduction-fused-silica-db",
        "tube-fundamental-peak-reduction-db",
    ] {
        assert!(g(id) > 6.0, "{id}: the stiffened element lowers the peaks");
    }
    for id in [
        "orthogonal-over-ribbon-min-niobium",
        "orthogonal-over-ribbon-min-fused-silica",
        "tube-over-ribbon-min-niobium",
        "tube-cost-above-60hz-niobium",
    ] {
        assert!(g(id) > 1.0, "{id}: and raises the noise below them");
    }
    for f in [
        "fig-4.2.csv",
        "fig-4.3.csv",
        "fig-4.5.svg",
        "fig-4.7.png",
        "fig-4.12.svg",
        "fig-4.9.csv",
        "fig-4.18.png",
        "table-4.1.csv",
        "table-4.3-4.4.csv",
        "summary.md",
        "study.json",
    ] {
        assert!(out.join(f).metadata().unwrap().len() > 100, "{f}");
    }
}

/// The noise minimum is a true minimum: no point of a dense direct scan
/// (4000 points, 10 Hz to the first violin mode) of fig. 4.9's niobium
/// ribbon lies below it.
#[test]
fn noise_minimum_against_a_dense_scan() {
    let (_, out) = study("ch4-minimum");
    let csv = std::fs::read_to_string(out.join("noise-summary.csv")).unwrap();
    let row: Vec<f64> = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let (fmin, amin, fv) = (row[1], row[2], row[7]);
    let spec = format!("10:4000:{}", 0.97 * fv);
    let (ok, stdout, err) = common::run(&[
        "noise",
        "examples/assembly/30kg-niobium-ribbons.toml",
        "--freq",
        &spec,
        "--json",
    ]);
    assert!(ok, "{err}");
    let n: Value = serde_json::from_str(&stdout).unwrap();
    let (fr, asd) = (
        n["frequency_hz"].as_array().unwrap(),
        n["total_m_per_rthz"].as_array().unwrap(),
    );
    let (mut best_f, mut best) = (0.0, f64::INFINITY);
    for (f, a) in fr.iter().zip(asd) {
        let a = a.as_f64().unwrap();
        assert!(
            a >= amin * (1.0 - 1e-9),
            "{f}: {a} below the minimum {amin}"
        );
        if a < best {
            best = a;
            best_f = f.as_f64().unwrap();
        }
    }
    // the scan's best point is next to it (grid step 0.13 %)
    assert!((best_f / fmin - 1.0).abs() < 3e-3, "{best_f} vs {fmin}");
    assert!(best / amin - 1.0 < 1e-5, "{best} vs {amin}");
}
