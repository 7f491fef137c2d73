//! Shared by the `impact` CLI tests.
#![allow(dead_code)]

use std::process::{Command, Stdio};

/// Runs the `impact` binary from the repository root (scene paths as in the README), stdin
/// empty: exit code, stdout, stderr.
pub fn impact_binary(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_impact"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}
