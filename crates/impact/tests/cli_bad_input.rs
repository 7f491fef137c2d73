//! # `impact` refuses bad input with exit code 2, naming the field, and prints no result line
//!
//! Goal: out-of-range flags and malformed profile lines on stdin stop before any computation.

use std::io::Write;
use std::process::{Command, Stdio};

fn impact(args: &[&str], stdin: &str) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_impact"))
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

fn assert_refused(args: &[&str], stdin: &str, field: &str) {
    let (code, out, err) = impact(args, stdin);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert!(out.is_empty(), "{out}");
    assert!(err.contains(field), "`{err}` does not name {field}");
}

#[test]
fn out_of_range_flags_are_refused() {
    assert_refused(
        &["--uniform-temperature-K", "3400", "--diameter-m", "-2e-5"],
        "",
        "diameter-m",
    );
    assert_refused(
        &["--uniform-temperature-K", "99999"],
        "",
        "uniform-temperature-K",
    );
    assert_refused(
        &["--uniform-temperature-K", "3400", "--friction", "nan"],
        "",
        "friction",
    );
}

#[test]
fn malformed_profile_lines_are_refused() {
    assert_refused(&[], "{\"not\": \"a profile\"}\n", "stdin line 1");
    assert_refused(&[], "", "no --uniform-temperature-K");
}
