//! # `flight` exits with the workspace's codes (`flight::error`, README "Exit codes"), one test per row
//!
//! 0 success, 1 an input that cannot be read, 2 a value out of range (named with the source
//! that gave it), 3 a solver that cannot continue, 130 an interruption (no partial line).

mod common;
use common::flight_binary as flight;
use std::process::{Command, Stdio};

fn scratch(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("flight-exit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn success_exits_0_with_one_line() {
    let (code, out, err) = flight(&["--diameter-m", "20e-6"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 1);
}

#[test]
fn a_missing_file_or_a_directory_exits_1() {
    for args in [
        ["--scene", "no/such/scene.json"],
        ["--scene", "data/scenes"],
        ["--history", "no/such/gas.csv"],
    ] {
        let (code, out, err) = flight(&args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(out.is_empty());
        assert!(err.contains(args[1]), "{err}");
    }
}

/// A temperature in °C by mistake (25 for 298 K) is refused by every binary at the same bound
/// (`flight::error::MIN_TEMPERATURE_K`), and the flag, not the scene, is named.
#[test]
fn a_unit_slip_exits_2_naming_the_flag_that_gave_it() {
    for args in [
        vec!["--initial-temperature-K", "25"],
        vec![
            "--scene",
            "data/scenes/flight-offset-7mm.json",
            "--initial-temperature-K",
            "25",
        ],
        vec!["--ambient-temperature-K", "25"],
    ] {
        let (code, out, err) = flight(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty());
        let flag = args[args.len() - 2];
        assert!(err.contains(&format!("command line ({flag})")), "{err}");
        assert!(
            !err.contains("flight-offset-7mm.json"),
            "blames the scene: {err}"
        );
        assert!(err.contains("[2e2,"), "names the range: {err}");
    }
}

#[test]
fn a_bad_value_in_the_scene_is_blamed_on_the_scene() {
    let scene = scratch(
        "cold.json",
        r#"{"schema": "splat.flight-scene/1", "initial_temperature_K": 25}"#,
    );
    let (code, _, err) = flight(&["--scene", &scene]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("cold.json") && err.contains("initial_temperature_K"),
        "{err}"
    );
    // a valid flag overrides the scene's bad value (flags take precedence)
    let (code, _, err) = flight(&["--scene", &scene, "--initial-temperature-K", "300"]);
    assert_eq!(code, 0, "{err}");
}

/// Two iterations at a 1 ms fixed step cannot converge the first step: numerical failure.
#[test]
fn a_solver_that_cannot_continue_exits_3() {
    let scene = scratch(
        "stiff.json",
        r#"{"schema": "splat.flight-scene/1", "settings": {"fixed_step_s": 1e-3, "max_iterations": 2}}"#,
    );
    let (code, out, err) = flight(&["--scene", &scene]);
    assert_eq!(code, 3, "{err}");
    assert!(out.is_empty());
    assert!(err.contains("did not converge"), "{err}");
}

/// A run of ~10 s (20,000 cells) interrupted after 0.5 s: code 130, and stdout holds no partial
/// line.
#[test]
fn sigint_exits_130_on_a_complete_line_or_none() {
    let child = Command::new(env!("CARGO_BIN_EXE_flight"))
        .args(["--cells", "20000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(500));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.is_empty() || stdout.ends_with('\n'), "{stdout}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted"));
}
