//! Helpers shared by the integration tests: run the binary, temp folders.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Run `gwsus` with arguments.
pub fn gwsus(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gwsus"))
        .args(args)
        .output()
        .expect("the gwsus binary runs")
}

/// Run `gwsus`, require success, return stdout.
pub fn ok(args: &[&str]) -> String {
    let o = gwsus(args);
    assert!(
        o.status.success(),
        "gwsus {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// Run `gwsus`, require failure, return stderr.
pub fn fails(args: &[&str]) -> String {
    let o = gwsus(args);
    assert!(!o.status.success(), "gwsus {args:?} should fail");
    String::from_utf8(o.stderr).unwrap()
}

/// The workspace root (where `examples/` is).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Run `gwsus` from the workspace root: (success, stdout, stderr).
pub fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gwsus"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the gwsus binary runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh, empty temporary folder unique to this process and `name`.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gwsus-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The rows of a table of column arrays (the report's `noise` and
/// `transfer`): row `i` takes entry `i` of every column, and of the
/// `asd_m_per_rthz` column of every breakdown term `{name, asd_m_per_rthz}`.
/// Every column must have one entry per frequency.
pub fn rows(table: &serde_json::Value) -> Vec<serde_json::Value> {
    let n = table["frequency_hz"]
        .as_array()
        .expect("frequency_hz column")
        .len();
    fn at(v: &serde_json::Value, i: usize, n: usize) -> serde_json::Value {
        match v {
            serde_json::Value::Array(a) if a.iter().all(|x| x.is_number() || x.is_null()) => {
                assert_eq!(a.len(), n, "ragged column {v}");
                a[i].clone()
            }
            serde_json::Value::Array(a) => {
                serde_json::Value::Array(a.iter().map(|x| at(x, i, n)).collect())
            }
            serde_json::Value::Object(o) => {
                serde_json::Value::Object(o.iter().map(|(k, x)| (k.clone(), at(x, i, n))).collect())
            }
            other => other.clone(),
        }
    }
    (0..n).map(|i| at(table, i, n)).collect()
}
