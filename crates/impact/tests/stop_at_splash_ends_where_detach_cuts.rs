//! # `--sheet stop-at-splash` ends the run where `detach` would cut its first free sheet
//!
//! Source: the sheet policy (`run::solver`, `SheetAction`): up to the first free sheet the two
//! policies take the same steps. The stopped run reports the splash (`fragmentation.flagged`,
//! at the time of its last step) without ξ (status `lamella-sheet`) and has cut nothing off
//! (`splash` null); the detaching run given the stopped run's step count as its budget
//! (`--max-steps`) runs out of it at that same time, its last good state the one it found the
//! sheet in.
//! Case: a superheated 40 µm melt at 350 m/s (isothermal, 3600 K: Re 2200), meshed at d/12,
//! whose rim sheds a free sheet 60 ns after impact (measured: 465 steps, 5 s; the whole
//! detaching run takes 1760 steps).
//! Tolerances: none (the same arithmetic up to the sheet).

mod common;
use common::impact_binary;

const CASE: [&str; 10] = [
    "--uniform-temperature-K",
    "3600",
    "--isothermal",
    "--velocity-m-s",
    "350",
    "--diameter-m",
    "40e-6",
    "--mesh-size-over-d",
    "0.0833",
    "--quiet",
];

/// The run's exit code and result line.
fn run(extra: &[&str]) -> (i32, serde_json::Value) {
    let args: Vec<&str> = CASE.iter().chain(extra).copied().collect();
    let (code, out, err) = impact_binary(&args);
    let line = serde_json::from_str(out.trim()).unwrap_or_else(|e| panic!("{e}: {out} {err}"));
    (code, line)
}

#[test]
fn stop_at_splash_ends_at_the_first_free_sheet_detach_cuts() {
    let (code, stopped) = run(&["--sheet", "stop-at-splash"]);
    assert_eq!(code, 0, "{stopped}");
    assert_eq!(stopped["status"], "lamella-sheet", "{stopped}");
    assert!(stopped["xi"].is_null());
    assert_eq!(stopped["fragmentation"]["flagged"], true);
    assert!(stopped["splash"].is_null(), "nothing cut off");
    let steps = stopped["steps"].as_u64().unwrap().to_string();
    let (code, detached) = run(&["--sheet", "detach", "--max-steps", &steps]);
    // exit 3: a numerical stop (the budget), with the last good state
    assert_eq!(code, 3, "{detached}");
    assert!(detached["failed"].as_str().unwrap().contains("step budget"));
    assert_eq!(
        detached["last_good_t_s"], stopped["fragmentation"]["t_s"],
        "the same steps up to the first sheet"
    );
}
