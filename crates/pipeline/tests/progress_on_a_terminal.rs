//! # `pipeline sweep` shows one aggregate bar on a terminal (scenes done, time left), nothing when piped
//!
//! Two finite-element scenes at d/8 under a pseudo-terminal (util-linux `script`): stderr shows
//! the bar "k/2 scenes" with the current scene's stage and its fraction done, and no line per
//! finished scene; with stderr piped it shows none of it.

use std::process::{Command, Stdio};

const SWEEP: &str = r#"{"schema": "splat.sweep/1", "name": "p", "base": {"schema": "splat.scene/1", "name": "p",
  "impact": {"uniform_temperature_K": 3400, "isothermal": true, "mesh_size_over_d": 0.125}, "frames": 4},
  "grid": {"impact.velocity_m_s": [150, 180]}}"#;

#[test]
fn a_sweep_shows_one_bar_on_a_terminal_and_nothing_when_piped() {
    let dir = std::env::temp_dir().join(format!("pipeline-progress-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("sweep.json"), SWEEP).unwrap();
    let piped = Command::new(env!("CARGO_BIN_EXE_pipeline"))
        .args(["sweep", "sweep.json", "--out", "piped"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(piped.status.success());
    let err = String::from_utf8_lossy(&piped.stderr);
    assert!(!err.contains("scenes"), "a bar on a pipe: {err}");
    let cmd = format!(
        "{} sweep sweep.json --out tty > lines.jsonl",
        env!("CARGO_BIN_EXE_pipeline")
    );
    let Ok(status) = Command::new("script")
        .args(["-qec", &cmd, "tty.txt"])
        .current_dir(&dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .status()
    else {
        eprintln!("no `script` (util-linux) on this machine: the terminal half is not checked");
        return;
    };
    assert!(status.success());
    // without `script`'s own first and last lines ("Script started/done on ...")
    let tty: String = std::fs::read_to_string(dir.join("tty.txt"))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("Script "))
        .collect();
    assert!(tty.contains("/2 scenes"), "{tty}");
    assert!(
        tty.contains("impact, spreading"),
        "no stage or fraction: {tty}"
    );
    assert!(!tty.contains("done"), "a line per finished scene: {tty}");
    let lines = std::fs::read_to_string(dir.join("lines.jsonl")).unwrap();
    assert_eq!(lines.lines().count(), 2);
}
