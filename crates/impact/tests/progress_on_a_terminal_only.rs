//! # `impact` shows its progress on a terminal only, and never with `--quiet`
//!
//! On a terminal (a pseudo-terminal from util-linux `script`) stderr shows the phase, its
//! fraction done, t, ξ and the steps; piped, or with `--quiet`, stderr has none of it. The
//! result line on stdout is the same either way.

use std::process::{Command, Stdio};

const RUN: &str = "--uniform-temperature-K 3400 --isothermal --mesh-size-over-d 0.125";

/// Runs impact under `script` (stderr a terminal), stdout to a file; the terminal's text.
fn on_a_terminal(extra: &str) -> Option<(String, String)> {
    let dir =
        std::env::temp_dir().join(format!("impact-tty-{}-{}", std::process::id(), extra.len()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("line.json");
    let cmd = format!(
        "{} {RUN} {extra} > {}",
        env!("CARGO_BIN_EXE_impact"),
        out.display()
    );
    let tty = Command::new("script")
        .args(["-qec", &cmd, dir.join("tty.txt").to_str().unwrap()])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .status()
        .ok()?;
    assert!(tty.success());
    Some((
        std::fs::read_to_string(dir.join("tty.txt")).unwrap(),
        std::fs::read_to_string(out).unwrap(),
    ))
}

fn xi(line: &str) -> f64 {
    serde_json::from_str::<serde_json::Value>(line.trim()).unwrap()["xi"]
        .as_f64()
        .unwrap()
}

#[test]
fn progress_shows_on_a_terminal_and_not_when_piped_or_quiet() {
    let piped = Command::new(env!("CARGO_BIN_EXE_impact"))
        .args(RUN.split(' '))
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert!(piped.status.success());
    let err = String::from_utf8_lossy(&piped.stderr);
    assert!(!err.contains("spreading"), "progress on a pipe: {err}");
    let Some((tty, line)) = on_a_terminal("") else {
        eprintln!("no `script` (util-linux) on this machine: the terminal half is not checked");
        return;
    };
    assert!(
        tty.contains("spreading") && tty.contains("%") && tty.contains("steps"),
        "{tty}"
    );
    assert_eq!(xi(&line), xi(&String::from_utf8_lossy(&piped.stdout)));
    let (quiet, _) = on_a_terminal("--quiet").unwrap();
    assert!(!quiet.contains("spreading"), "--quiet: {quiet}");
}
