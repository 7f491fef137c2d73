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

/// Runs the `impact` binary in `dir` (the test's working directory when None) with `stdin`
/// written to its standard input: exit code, stdout, stderr.
pub fn impact_piped(
    dir: Option<&std::path::Path>,
    args: &[&str],
    stdin: &str,
) -> (i32, String, String) {
    use std::io::Write;
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_impact"));
    if let Some(d) = dir {
        cmd.current_dir(d);
    }
    let mut child = cmd
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// The profile line flight writes for `case` in the shipped Ar–H2 plasma (in-process).
pub fn flight_line(case: &flight::run::Case) -> String {
    flight::run::run_case(
        case,
        &flight::plasma::PlasmaTable::ar_h2(),
        &[],
        serde_json::Value::Null,
    )
    .unwrap()
    .to_json_line()
}
