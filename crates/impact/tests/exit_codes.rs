//! # `impact` exits with the workspace's codes (`flight::error`, README "Exit codes"), one test per row
//!
//! 0 success, 1 an input that cannot be read, 2 a value out of range (named with the source
//! that gave it), 3 a solver that cannot continue, 130 an interruption (no partial line).

mod common;
use common::impact_binary as impact;
use std::process::{Command, Stdio};

#[test]
fn success_exits_0_with_one_line() {
    let (code, out, err) = impact(&["--uniform-temperature-K", "3400", "--model", "madejski"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 1);
}

#[test]
fn a_missing_file_or_a_directory_exits_1() {
    for path in ["no/such/scene.json", "data/scenes"] {
        let (code, out, err) = impact(&["--scene", path]);
        assert_eq!(code, 1, "{path}: {err}");
        assert!(out.is_empty());
        assert!(err.contains(path), "{err}");
    }
}

/// The same bound as flight's (`flight::error::MIN_TEMPERATURE_K`) for every temperature, and
/// a flag's value is blamed on the command line, not on the scene.
#[test]
fn a_unit_slip_exits_2_naming_the_flag_that_gave_it() {
    for args in [
        vec!["--uniform-temperature-K", "25"],
        vec![
            "--scene",
            "data/scenes/impact-table3-n1.json",
            "--uniform-temperature-K",
            "25",
        ],
        vec![
            "--uniform-temperature-K",
            "3400",
            "--gas-temperature-K",
            "25",
        ],
        vec![
            "--uniform-temperature-K",
            "3400",
            "--substrate-temperature-K",
            "25",
        ],
    ] {
        let (code, out, err) = impact(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty());
        let flag = args[args.len() - 2];
        assert!(err.contains("command line") && err.contains(flag), "{err}");
        assert!(
            !err.contains("impact-table3-n1.json"),
            "blames the scene: {err}"
        );
        assert!(err.contains("[2e2,"), "names the range: {err}");
    }
}

#[test]
fn a_step_budget_too_small_exits_3() {
    let (code, out, err) = impact(&[
        "--uniform-temperature-K",
        "3400",
        "--isothermal",
        "--max-steps",
        "5",
    ]);
    assert_eq!(code, 3, "{err}");
    let line: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert!(line["failed"].is_string() && line["xi"].is_null());
}

/// A finite-element run (~20 s) interrupted after 1 s: code 130 and no partial line.
#[test]
fn sigint_exits_130_on_a_complete_line_or_none() {
    let child = Command::new(env!("CARGO_BIN_EXE_impact"))
        .args(["--uniform-temperature-K", "3400", "--isothermal"])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1000));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.is_empty() || stdout.ends_with('\n'), "{stdout}");
}
