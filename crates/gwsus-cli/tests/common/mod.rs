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
