//! # `pipeline` exits with the workspace's codes (`flight::error`, README "Exit codes"), one test per row
//!
//! 0 success, 1 an input that cannot be read or an output directory that cannot be one
//! (refused before any work), 2 a value out of range, 3 a solver that cannot continue,
//! 130 an interruption.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn pipeline(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_pipeline"))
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

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("pipeline-exit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn scene(name: &str, impact: &str) -> String {
    let p = scratch(&format!("{name}.json"));
    std::fs::write(
        &p,
        format!(r#"{{"schema": "splat.scene/1", "name": "{name}", "impact": {impact}}}"#),
    )
    .unwrap();
    p.display().to_string()
}

#[test]
fn success_exits_0_and_prints_the_short_table() {
    let s = scene(
        "quick",
        r#"{"uniform_temperature_K": 3400, "model": "madejski"}"#,
    );
    let out = scratch("quick-out");
    let (code, stdout, err) = pipeline(&["run", &s, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.starts_with("scene "), "{stdout}");
    assert!(stdout.lines().count() <= 3, "{stdout}");
    assert!(out.join("summary.json").is_file());
    // --json: the whole summary, one document
    let (code, stdout, _) = pipeline(&["run", &s, "--out", out.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0);
    let doc: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(doc["schema"], "splat.summary/1");
}

#[test]
fn an_unreadable_scene_exits_1() {
    let out = scratch("unused-out");
    for path in ["no/such/scene.json", "data/scenes"] {
        let (code, stdout, err) = pipeline(&["run", path, "--out", out.to_str().unwrap()]);
        assert_eq!(code, 1, "{path}: {err}");
        assert!(stdout.is_empty());
        assert!(err.contains(path), "{err}");
    }
}

/// `--out` naming a file, or a place that cannot be created, is refused before the run (the
/// finite-element scene would take ~20 s: the refusal comes at once).
#[test]
fn an_output_that_cannot_be_a_directory_exits_1_before_any_work() {
    let file = scratch("a-file");
    std::fs::write(&file, "x").unwrap();
    for out in [file.to_str().unwrap(), "/proc/no-such-dir"] {
        let start = Instant::now();
        let (code, stdout, err) =
            pipeline(&["run", "data/scenes/pipeline-table3-n1.json", "--out", out]);
        assert_eq!(code, 1, "{out}: {err}");
        assert!(stdout.is_empty());
        assert!(err.contains("--out") && err.contains(out), "{err}");
        assert!(
            start.elapsed() < Duration::from_secs(5),
            "ran before refusing"
        );
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
}

#[test]
fn a_unit_slip_exits_2_and_writes_nothing() {
    let s = scene("cold", r#"{"uniform_temperature_K": 25}"#);
    let out = scratch("cold-out");
    let (code, stdout, err) = pipeline(&["run", &s, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(stdout.is_empty());
    assert!(
        err.contains("uniform_temperature_K") && err.contains("[2e2,"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn a_step_budget_too_small_exits_3_with_the_failure_in_the_summary() {
    let s = scene(
        "budget",
        r#"{"uniform_temperature_K": 3400, "isothermal": true, "max_steps": 5}"#,
    );
    let out = scratch("budget-out");
    let (code, _, err) = pipeline(&["run", &s, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 3, "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
}

#[test]
fn sigint_exits_130() {
    let out = scratch("interrupted-out");
    let child = Command::new(env!("CARGO_BIN_EXE_pipeline"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .args([
            "run",
            "data/scenes/pipeline-table3-n1.json",
            "--out",
            out.to_str().unwrap(),
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1000));
    assert!(Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap()
        .success());
    let done = child.wait_with_output().unwrap();
    assert_eq!(done.status.code(), Some(130));
    assert!(String::from_utf8_lossy(&done.stdout).is_empty());
}

/// Every argument of every subcommand has a description (inline, or on the next line).
#[test]
fn every_argument_of_every_subcommand_is_described() {
    for sub in [
        vec![],
        vec!["run"],
        vec!["sweep"],
        vec!["vtk"],
        vec!["example"],
    ] {
        let (code, help, _) = pipeline(&[sub.clone(), vec!["--help"]].concat());
        assert_eq!(code, 0);
        let lines: Vec<&str> = help.lines().collect();
        for (k, line) in lines.iter().enumerate() {
            let t = line.trim_start();
            if !(line.starts_with("  ") && (t.starts_with('-') || t.starts_with('<'))) {
                continue;
            }
            let inline = t.split("  ").filter(|p| !p.trim().is_empty()).count() > 1;
            let below = lines
                .get(k + 1)
                .is_some_and(|n| n.starts_with("          ") && !n.trim().is_empty());
            assert!(inline || below, "{sub:?}: `{line}` has no description");
        }
    }
}
