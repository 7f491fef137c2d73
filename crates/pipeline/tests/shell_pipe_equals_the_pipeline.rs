//! # `flight | impact` in a shell gives the pipeline's in-process result bit for bit
//!
//! Source: the interface between the stages (docs/design.md, "The stages and the interface
//! between them"; README "The pipe"): the profile line flight prints carries everything impact
//! needs, written with enough digits that the piped particle is the in-process one, so the shell
//! pipe and `pipeline run` on the same scene are the same computation.
//! Case: a 10 µm zirconia particle on the axis of the shipped 13,000 K jet (fully molten, the
//! cheapest thermal impact: ~20 s of CPU at d/8), impact at d/8 to complete solidification; two
//! frames for the pipeline's files (40, its default, cost 35 s more in charts and VTK).
//! Asserted: every key of both lines equal as parsed JSON (f64 equality: bit for bit), except
//! those that cannot be: `wall_s`, `phase_wall_s`, `provenance` (the command line and the input's name), and the
//! impact line's `frames` (the pipeline writes them into VTK files instead). The pipe also
//! succeeds (status `spread`, exit 0) and its impact line is thermal (a heat budget).
//! Needs the flight and impact binaries beside the pipeline's (`cargo test --workspace`, as the
//! test command runs it).

use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn sibling_binary(name: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_BIN_EXE_pipeline"))
        .parent()
        .unwrap()
        .join(name);
    assert!(
        p.exists(),
        "{} not built: run the tests with --workspace",
        p.display()
    );
    p
}

/// The line without the keys that name the run rather than its result.
fn comparable(mut v: serde_json::Value) -> serde_json::Value {
    let o = v.as_object_mut().unwrap();
    for k in [
        "wall_s",
        "phase_wall_s",
        "provenance",
        "frames",
        "frames_spacing",
    ] {
        o.remove(k);
    }
    v
}

/// The first differing key path of two JSON values, if any.
fn first_difference(a: &serde_json::Value, b: &serde_json::Value, at: &str) -> Option<String> {
    use serde_json::Value::{Array, Object};
    match (a, b) {
        (Object(x), Object(y)) => {
            for k in x.keys().chain(y.keys()) {
                let (p, q) = (
                    x.get(k).unwrap_or(&serde_json::Value::Null),
                    y.get(k).unwrap_or(&serde_json::Value::Null),
                );
                if let Some(d) = first_difference(p, q, &format!("{at}.{k}")) {
                    return Some(d);
                }
            }
            None
        }
        (Array(x), Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (p, q))| first_difference(p, q, &format!("{at}[{i}]"))),
        _ => (a != b).then(|| format!("{at}: {a} vs {b}")),
    }
}

#[test]
fn shell_pipe_and_pipeline_run_agree_bit_for_bit_on_a_thermal_impact() {
    let dir = scratch("shell-pipe");
    let jet = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/jets/ar-h2-13000K.json");
    std::fs::write(
        dir.join("particle.json"),
        format!(
            r#"{{"schema": "splat.flight-scene/1", "diameter_m": 10e-6, "initial_temperature_K": 300,
                "jet": "{}", "offset_m": 0.0}}"#,
            jet.canonicalize().unwrap().display()
        ),
    )
    .unwrap();
    std::fs::write(
        dir.join("scene.json"),
        r#"{"schema": "splat.scene/1", "name": "pipe", "frames": 2, "flight": "particle.json",
            "impact": {"mesh_size_over_d": 0.125}}"#,
    )
    .unwrap();
    let (flight, impact) = (sibling_binary("flight"), sibling_binary("impact"));
    let (piped, run) = std::thread::scope(|s| {
        let piped = s.spawn(|| {
            Command::new("sh")
                .arg("-c")
                .arg(format!(
                    "'{}' --scene particle.json > profile.json && '{}' --mesh-size-over-d 0.125 --quiet < profile.json",
                    flight.display(),
                    impact.display()
                ))
                .current_dir(&dir)
                .output()
                .unwrap()
        });
        let run = s.spawn(|| {
            Command::new(env!("CARGO_BIN_EXE_pipeline"))
                .args(["run", "scene.json", "--out", "out", "--quiet"])
                .current_dir(&dir)
                .output()
                .unwrap()
        });
        (piped.join().unwrap(), run.join().unwrap())
    });
    assert!(
        piped.status.success(),
        "{}",
        String::from_utf8_lossy(&piped.stderr)
    );
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let profile: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("profile.json")).unwrap()).unwrap();
    let line: serde_json::Value = serde_json::from_slice(&piped.stdout).unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap())
            .unwrap();
    assert_eq!(line["status"], "spread");
    assert!(line["heat_budget"]["to_substrate_J"].as_f64().unwrap() > 0.0);
    let (a, b) = (comparable(profile), comparable(summary["flight"].clone()));
    assert_eq!(first_difference(&a, &b, "flight"), None);
    let (a, b) = (comparable(line), comparable(summary["impact"].clone()));
    assert_eq!(first_difference(&a, &b, "impact"), None);
}
