//! # The same input gives a bit-identical result line, whatever the thread count
//!
//! Source: the reliability contract (README, exit codes and outputs): sweeps of thousands of
//! scenes are compared and resumed, so a result must not depend on the run or on the machine's
//! parallelism (rayon's pool, used by the sparse factorisations, set by RAYON_NUM_THREADS).
//! Case: thermal n = 1 of Table III on a coarse mesh (d/12), to complete solidification, with
//! frames. Compared: the whole JSON line, floats bit for bit (serde_json prints the shortest
//! representation that reads back to the same bits), except the run's own timing (`wall_s`, `phase_wall_s`).

use std::process::Command;

fn run(threads: &str) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_impact"))
        .args([
            "--uniform-temperature-K",
            "3400",
            "--mesh-size-over-d",
            "0.0833",
            "--frames",
            "3",
        ])
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["wall_s"].as_f64().is_some());
    v.as_object_mut().unwrap().remove("wall_s");
    v.as_object_mut().unwrap().remove("phase_wall_s");
    v
}

#[test]
fn thermal_impact_is_bit_identical_across_runs_and_thread_counts() {
    // the three runs at once (separate processes: nothing shared but the machine)
    let [one, again, two] = std::thread::scope(|s| {
        ["1", "1", "2"]
            .map(|threads| s.spawn(move || run(threads)))
            .map(|h| h.join().unwrap())
    });
    assert!(
        one["t_solid_end_s"].as_f64().is_some(),
        "ran to complete solidification"
    );
    let text = one.to_string();
    assert_eq!(text, again.to_string(), "two runs on one thread differ");
    assert_eq!(text, two.to_string(), "one and two threads differ");
}
