//! # The pipeline runs scenes end to end and refuses bad ones before writing anything
//!
//! Source: the pipeline's contract (README; docs/design.md, "The stages and the interface
//! between them" and "Outputs and the failure contract"):
//! - `pipeline` with no arguments runs the default study (the three Table IV particles through
//!   flight and impact, the two-layer 83 % and 36 % particles, and Table III n = 1) and writes,
//!   per scene, `summary.json`, the VTK series and the charts; run here at a reduced impact
//!   resolution, d/16 (the default is d/24; d/8 and d/12 stall the mushy 7 mm particle at first
//!   contact, which would test the failure path instead of the study);
//! - `pipeline run SCENE --out DIR` does the same for one scene file;
//! - a bad scene (unknown key, wrong schema, out-of-range value, missing particle) exits with
//!   code 2, names the key and the accepted range, and creates nothing in DIR.
//!
//! Tolerances: on ξ only a plausibility range for n = 1 (the default study's values are recorded
//! in the README from a run at the default resolution); the summary is checked for its fields and consistency with the
//! files written, and each PNG for its signature.

#[path = "../../../tests/shared/committed_table.rs"]
mod committed_table;
use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn pipeline(args: &[&str], dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pipeline"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// Writes `dir/sweep.json`: quick viscous impacts (A ×10, d/8) over these velocities (m/s).
fn viscous_sweep(dir: &Path, frames: usize, velocities: &str) {
    std::fs::write(
        dir.join("sweep.json"),
        format!(
            r#"{{"schema": "splat.sweep/1",
                "base": {{"schema": "splat.scene/1", "name": "g", "frames": {frames},
                         "impact": {{"uniform_temperature_K": 3400, "viscosity_A_mPa_s": 97, "mesh_size_over_d": 0.125}}}},
                "grid": {{"impact.velocity_m_s": [{velocities}]}}}}"#
        ),
    )
    .unwrap();
}

fn is_png(path: &Path) -> bool {
    std::fs::read(path).is_ok_and(|b| b.len() > 1000 && b.starts_with(b"\x89PNG\r\n\x1a\n"))
}

fn check_scene_dir(dir: &Path, name: &str, flight: bool) -> serde_json::Value {
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["schema"], "splat.summary/1");
    assert_eq!(summary["name"], name);
    assert!(summary["failed"].is_null(), "{}", summary["failed"]);
    assert!(
        summary["impact"]["frames"].is_null(),
        "frames belong in the VTK files, not the summary"
    );
    assert!(summary["model"]["impact"]
        .as_str()
        .unwrap()
        .starts_with("fem-"));
    for f in summary["files"].as_array().unwrap() {
        assert!(
            dir.join(f.as_str().unwrap()).exists(),
            "{f} listed but missing"
        );
    }
    let mut charts = vec!["xi", "mesh-final", "mesh-snapshots"];
    if summary["impact"]["model"] == "fem-thermal" {
        charts.push("solidification-time");
    }
    if flight {
        charts.extend(["temperature-at-impact", "gas-history"]);
        assert!(summary["flight"]["melted_fraction"].as_f64().is_some());
        assert_eq!(summary["model"]["flight"], "conduction-1d");
    }
    for c in charts {
        assert!(
            is_png(&dir.join(format!("{c}.png"))),
            "{c}.png is not a PNG"
        );
        let svg = std::fs::read_to_string(dir.join(format!("{c}.svg"))).unwrap();
        assert!(svg.contains("<svg") && svg.contains("</svg>"), "{c}.svg");
    }
    let pvd = std::fs::read_to_string(dir.join(format!("{name}-revolved.pvd"))).unwrap();
    assert_eq!(
        pvd.matches("<DataSet").count() as u64,
        summary["frames_written"].as_u64().unwrap()
    );
    summary
}

/// Scenes of the default study whose run at d/16 may stop by design (a rim folding back onto
/// the splat) under round-off-level changes.
const CHAOTIC_AT_D16: [&str; 1] = ["table4-axis"];

#[test]
fn default_study_writes_summaries_vtk_and_charts_for_ten_scenes() {
    let dir = scratch("default-study");
    std::fs::create_dir_all(&dir).unwrap();
    // d/16 and 4 frames a scene: the study's wiring, not its accuracy (the ξ pins hold that);
    // the VTK files of the default 40 frames are a quarter of the study's time at d/16
    let out = pipeline(
        &["--quiet", "--mesh-size-over-d", "0.0625", "--frames", "4"],
        &dir,
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    // The axis particle at this coarse mesh is round-off chaotic (docs/studies.md, "Speed
    // (impact)": its rim folds back onto the splat under 1e-9 changes, which stops the run by
    // design, exit 3 with the last good state). It may fail so, and then the study as a whole
    // exits 3 and says why; every other scene must spread.
    let failed_by_design = |name: &str| -> bool {
        let summary = dir.join("splat-out").join(name).join("summary.json");
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(summary).unwrap()).unwrap();
        s["status"] == "failed"
    };
    let chaotic_failed = CHAOTIC_AT_D16.iter().any(|n| failed_by_design(n));
    if chaotic_failed {
        assert_eq!(out.status.code(), Some(3), "{stdout}");
    } else {
        assert!(
            out.status.success(),
            "{stdout}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            out.stderr.is_empty(),
            "stderr not quiet: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    for (name, flight) in [
        ("table4-axis", true),
        ("table4-offset-3.5mm", true),
        ("table4-offset-7mm", true),
        ("table4-inverse-0.83", true),
        ("table4-inverse-0.83-kd", true),
        ("table4-inverse-0.36", true),
        ("table4-inverse-0.36-kd", true),
        ("table4-two-layer-0.83", false),
        ("table4-two-layer-0.36", false),
        ("table3-n1", false),
    ] {
        assert!(stdout.contains(name), "table lacks {name}:\n{stdout}");
        if CHAOTIC_AT_D16.contains(&name) && failed_by_design(name) {
            continue;
        }
        let s = check_scene_dir(&dir.join("splat-out").join(name), name, flight);
        if name.starts_with("table4-inverse") {
            // the path was searched: the flight line reports it, within the issue's 0.005
            let target = if name.contains("0.83") { 0.83 } else { 0.36 };
            let found = s["flight"]["melted_fraction"].as_f64().unwrap();
            assert!((found - target).abs() <= 0.005, "{name}: {found}");
            assert!(s["flight"]["inverse"]["iterations"].as_u64().is_some());
            let law = if name.ends_with("-kd") {
                "krieger-dougherty"
            } else {
                "paper"
            };
            assert_eq!(s["impact"]["mushy_viscosity"]["law"], law, "{name}");
        }
        if name.starts_with("table4-two-layer") || name == "table4-offset-7mm" {
            assert!(is_png(
                &dir.join("splat-out").join(name).join("unmelted-core.png")
            ));
        }
        if name.starts_with("table4-two-layer") {
            // a solid core under the shell: the result names its shape and the decoupled model
            assert!(s["impact"]["unmelted_core"]["aspect"].as_f64().is_some());
            assert!(s["impact"]["decoupled_model"]["xi"].as_f64().is_some());
            assert_eq!(s["impact"]["fragmentation"]["flagged"], false);
        }
        if name == "table3-n1" {
            let xi = s["impact"]["xi"].as_f64().unwrap();
            // the thermal reference impact: 3.249 at the default mesh (README)
            assert!(xi > 3.0 && xi < 3.6, "ξ = {xi}");
        }
    }
    // the study's table (OUT/default-study.csv) is the committed one of these settings, to
    // its printed digits: a change of either stage that moves a result fails here until
    // `data/studies/default-study-d16.csv` is regenerated (SPLAT_REGENERATE=1 and this test),
    // and with it the documented default-mesh table (`cargo run --release -p pipeline`, then
    // `cp splat-out/default-study.csv data/studies/`, which tests/result_tables_check.py holds
    // the README's table to)
    let table = std::fs::read_to_string(dir.join("splat-out").join("default-study.csv")).unwrap();
    committed_table::assert_is_the_committed_table(
        "data/studies/default-study-d16.csv",
        &table,
        "cargo test --release -p pipeline --test pipeline_runs_scenes_end_to_end default_study",
    );
}

#[test]
fn run_writes_one_scene() {
    let dir = scratch("run-one");
    let scene = dir.join("scene.json");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        &scene,
        r#"{"schema": "splat.scene/1", "name": "viscous", "frames": 5,
            "impact": {"uniform_temperature_K": 3400, "viscosity_A_mPa_s": 97, "mesh_size_over_d": 0.125}}"#,
    )
    .unwrap();
    let out = pipeline(
        &["run", scene.to_str().unwrap(), "--out", "result", "--json"],
        &dir,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(line["name"], "viscous");
    check_scene_dir(&dir.join("result"), "viscous", false);
}

/// A solver that cannot finish (here: the step budget, 60 steps, long before spreading ends)
/// exits 3, says so in `summary.json`, and keeps the frames up to the failure with the last
/// good state as the series' final frame.
#[test]
fn failed_run_exits_3_and_keeps_its_frames_and_last_good_state() {
    let dir = scratch("run-failed");
    let scene = dir.join("scene.json");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        &scene,
        r#"{"schema": "splat.scene/1", "name": "cut-short", "frames": 20,
            "impact": {"uniform_temperature_K": 3400, "max_steps": 60, "mesh_size_over_d": 0.125}}"#,
    )
    .unwrap();
    let out = pipeline(&["run", scene.to_str().unwrap(), "--out", "result"], &dir);
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("60 steps") && err.contains("frames up to the failure"),
        "{err}"
    );
    let result = dir.join("result");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(result.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["status"], "failed");
    assert!(summary["failed"].as_str().unwrap().contains("60 steps"));
    assert!(summary["impact"]["xi"].is_null(), "a failed run has no ξ");
    let last_good = summary["impact"]["last_good_t_s"].as_f64().unwrap();
    let pvd = std::fs::read_to_string(result.join("cut-short-section.pvd")).unwrap();
    let times: Vec<f64> = pvd
        .split("timestep=\"")
        .skip(1)
        .map(|t| t.split('"').next().unwrap().parse().unwrap())
        .collect();
    assert!(times.len() >= 2, "{pvd}");
    assert_eq!(
        times.len() as u64,
        summary["frames_written"].as_u64().unwrap()
    );
    assert!(
        (times.last().unwrap() - last_good).abs() <= 1e-9 * last_good,
        "{times:?} vs {last_good}"
    );
    assert!(times.windows(2).all(|w| w[0] < w[1]));
}

/// A bad scene exits 2; a scene naming a file that does not exist exits 1 (I/O, the
/// workspace's table): both before anything runs.
#[test]
fn bad_scenes_exit_2_naming_the_key_and_write_nothing() {
    let dir = scratch("bad-scenes");
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (
            r#"{"schema": "splat.scene/1", "impact": {"uniform_temperature_K": 3400}, "frame": 3}"#,
            "frame",
        ),
        (
            r#"{"schema": "splat.scene/9", "impact": {"uniform_temperature_K": 3400}}"#,
            "schema",
        ),
        (
            r#"{"schema": "splat.scene/1", "impact": {"uniform_temperature_K": 3400, "diameter_m": -1}}"#,
            "diameter_m",
        ),
        (
            r#"{"schema": "splat.scene/1", "impact": {"uniform_temperature_K": 3400, "frictoin": 0.2}}"#,
            "frictoin",
        ),
        (
            r#"{"schema": "splat.scene/1", "impact": {}}"#,
            "uniform_temperature_K",
        ),
        (
            r#"{"schema": "splat.scene/1", "impact": {"uniform_temperature_K": 3400}, "frames": 0}"#,
            "frames",
        ),
        (
            r#"{"schema": "splat.scene/1", "flight": "missing.json"}"#,
            "flight",
        ),
    ];
    for (k, (text, key)) in cases.iter().enumerate() {
        let scene = dir.join(format!("bad{k}.json"));
        std::fs::write(&scene, text).unwrap();
        let out_dir = dir.join(format!("out{k}"));
        let out = pipeline(
            &[
                "run",
                scene.to_str().unwrap(),
                "--out",
                out_dir.to_str().unwrap(),
            ],
            &dir,
        );
        let err = String::from_utf8_lossy(&out.stderr);
        let expected = if text.contains("missing.json") { 1 } else { 2 };
        assert_eq!(out.status.code(), Some(expected), "{text}: {err}");
        assert!(
            err.contains(key),
            "{text}: message does not name `{key}`: {err}"
        );
        assert!(
            !out_dir.exists(),
            "{text}: {} was created",
            out_dir.display()
        );
    }
}

fn lines(out: &std::process::Output) -> Vec<serde_json::Value> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn sweep_over_a_grid_is_shardable_resumable_and_goes_past_a_failure() {
    let dir = scratch("sweep");
    std::fs::create_dir_all(&dir).unwrap();
    // 2 × 2 grid of quick viscous impacts (A ×10, d/8), plus one scene that cannot finish
    std::fs::write(
        dir.join("sweep.json"),
        r#"{"schema": "splat.sweep/1",
            "scenes": [{"schema": "splat.scene/1", "name": "starved", "frames": 2,
                        "impact": {"uniform_temperature_K": 3400, "max_steps": 3, "mesh_size_over_d": 0.125}}],
            "base": {"schema": "splat.scene/1", "name": "g", "frames": 3,
                     "impact": {"uniform_temperature_K": 3400, "viscosity_A_mPa_s": 97, "mesh_size_over_d": 0.125}},
            "grid": {"impact.velocity_m_s": [120, 180], "impact.diameter_m": [20e-6, 30e-6]}}"#,
    )
    .unwrap();
    let sweep = |extra: &[&str]| {
        let mut args = vec!["sweep", "sweep.json", "--out", "out", "--jobs", "2"];
        args.extend_from_slice(extra);
        pipeline(&args, &dir)
    };
    // shard 1/2 runs scenes 1 and 3 (g-0000, g-0002), shard 0/2 scenes 0, 2, 4
    let b = sweep(&["--shard", "1/2"]);
    assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
    let mut names: Vec<String> = lines(&b)
        .iter()
        .map(|l| l["name"].as_str().unwrap().to_string())
        .collect();
    names.sort();
    assert_eq!(names, ["g-0000", "g-0002"]);
    let a = sweep(&["--shard", "0/2"]);
    assert_eq!(
        a.status.code(),
        Some(3),
        "the starved scene fails the sweep's exit code"
    );
    let la = lines(&a);
    assert_eq!(la.len(), 3, "the sweep goes on past the failure");
    let starved = la.iter().find(|l| l["name"] == "starved").unwrap();
    assert_eq!(starved["status"], "failed");
    assert!(starved["failed"]
        .as_str()
        .unwrap()
        .contains("did not end within the step budget, 3 steps"));
    assert!(la
        .iter()
        .filter(|l| l["name"] != "starved")
        .all(|l| l["xi"].as_f64().unwrap() > 1.2));
    // the grid point is recorded; keys in alphabetical order, the last (velocity) fastest
    let g3 = la.iter().find(|l| l["name"] == "g-0003").unwrap();
    assert_eq!(g3["grid_point"]["impact.velocity_m_s"], 180);
    assert_eq!(g3["grid_point"]["impact.diameter_m"], 30e-6);
    // resumed: everything exists, nothing runs again; the table has every scene in scene
    // order, the provenance above it, and the lines' values
    let again = sweep(&["--csv", "table.csv"]);
    let l = lines(&again);
    assert_eq!(l.len(), 5);
    assert!(l.iter().all(|x| x["skipped"] == true), "{l:?}");
    assert!(is_png(&dir.join("out/xi-re.png")));
    let table = std::fs::read_to_string(dir.join("table.csv")).unwrap();
    let mut rows = table.lines();
    assert!(rows.next().unwrap().starts_with("# splat.sweep-table/1"));
    let version = rows.next().unwrap();
    assert!(
        version.starts_with(&format!("# splat {} (commit ", env!("CARGO_PKG_VERSION"))),
        "{version}"
    );
    assert!(rows.next().unwrap().contains("sweep sweep.json --out out"));
    assert_eq!(
        rows.next().unwrap(),
        "name,grid.impact.diameter_m,grid.impact.velocity_m_s,status,failed,skipped,xi,xi_bulk,t_spread_s,t_solid_end_s,reynolds,melted_fraction,model_flight,model_impact,wall_s,reference,summary"
    );
    let body: Vec<Vec<&str>> = rows.map(|r| r.split(',').collect()).collect();
    let names: Vec<&str> = body.iter().map(|r| r[0]).collect();
    assert_eq!(names, ["starved", "g-0000", "g-0001", "g-0002", "g-0003"]);
    let g3_row = &body[4];
    let grid: Vec<f64> = g3_row[1..3].iter().map(|x| x.parse().unwrap()).collect();
    assert_eq!(grid, [30e-6, 180.0]);
    let xi_g3 = l.iter().find(|x| x["name"] == "g-0003").unwrap()["xi"]
        .as_f64()
        .unwrap();
    assert_eq!(
        g3_row[6].parse::<f64>().unwrap(),
        xi_g3,
        "the table's ξ is the line's"
    );
    assert_eq!(body[0][3], "failed");
}

/// Determinism: the same sweep on one and on two worker threads writes the same results, the
/// summaries equal (floats bit for bit) once the run's own timing (`wall_s`, `phase_wall_s`) and command line
/// (`provenance`) are set aside, and the VTK files byte for byte.
#[test]
fn sweep_results_are_identical_on_one_and_two_threads() {
    let dir = scratch("sweep-determinism");
    std::fs::create_dir_all(&dir).unwrap();
    viscous_sweep(&dir, 3, "120, 180");
    for (jobs, out) in [("1", "one"), ("2", "two")] {
        let r = pipeline(&["sweep", "sweep.json", "--out", out, "--jobs", jobs], &dir);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    }
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(o) => {
                o.remove("wall_s");
                o.remove("phase_wall_s");
                o.remove("provenance");
                o.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    for scene in ["g-0000", "g-0001"] {
        let read = |out: &str| {
            let mut v: serde_json::Value = serde_json::from_str(
                &std::fs::read_to_string(dir.join(out).join(scene).join("summary.json")).unwrap(),
            )
            .unwrap();
            strip(&mut v);
            v.to_string()
        };
        assert_eq!(read("one"), read("two"), "{scene}");
        let vtu = format!("{scene}-section-0002.vtu");
        let bytes = |out: &str| std::fs::read(dir.join(out).join(scene).join(&vtu)).unwrap();
        assert!(bytes("one") == bytes("two"), "{vtu} differs");
    }
}

/// SIGINT at several moments of a sweep (while computing, while writing): exit code 130 (or 0
/// if it had finished), and every file present is complete: no temporary file left, each
/// summary parses and lists only files that exist, each VTK file is closed XML. Every scene
/// with a summary has its line on stdout and no other has one, and the message counts them.
#[test]
fn interrupted_sweep_leaves_only_complete_files() {
    let mut interrupted = 0;
    for (k, delay_ms) in [150u64, 400, 700, 1000, 1300].into_iter().enumerate() {
        let dir = scratch(&format!("sweep-interrupted-{k}"));
        std::fs::create_dir_all(&dir).unwrap();
        viscous_sweep(&dir, 8, "100, 120, 140, 160, 180, 200");
        let child = Command::new(env!("CARGO_BIN_EXE_pipeline"))
            .args(["sweep", "sweep.json", "--out", "out", "--jobs", "2"])
            .current_dir(&dir)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        let _ = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status();
        let done = child.wait_with_output().unwrap();
        let code = done.status.code();
        let stdout = String::from_utf8_lossy(&done.stdout);
        let mut announced: Vec<String> = stdout
            .lines()
            .map(|l| {
                let v: serde_json::Value = serde_json::from_str(l).expect("whole lines");
                v["name"].as_str().unwrap().to_string()
            })
            .collect();
        announced.sort();
        let mut finished: Vec<String> = std::fs::read_dir(dir.join("out"))
            .map(|entries| {
                entries
                    .flatten()
                    .filter(|e| e.path().join("summary.json").is_file())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        finished.sort();
        assert_eq!(
            announced, finished,
            "lines and summaries after {delay_ms} ms"
        );
        if code == Some(130) {
            let err = String::from_utf8_lossy(&done.stderr);
            assert!(
                err.contains(&format!("{} scene(s) finished", finished.len())),
                "{err}"
            );
        }
        assert!(
            matches!(code, Some(130) | Some(0)),
            "exit {code:?} after {delay_ms} ms"
        );
        interrupted += (code == Some(130)) as usize;
        let mut stack = vec![dir.join("out")];
        while let Some(d) = stack.pop() {
            let Ok(entries) = std::fs::read_dir(&d) else {
                continue;
            };
            for e in entries {
                let p = e.unwrap().path();
                let name = p.file_name().unwrap().to_string_lossy().into_owned();
                if p.is_dir() {
                    stack.push(p);
                    continue;
                }
                assert!(
                    !name.contains(".tmp"),
                    "{} left after {delay_ms} ms",
                    p.display()
                );
                if name.ends_with(".vtu") || name.ends_with(".pvd") {
                    let text = std::fs::read_to_string(&p).unwrap();
                    assert!(
                        text.trim_end().ends_with("</VTKFile>"),
                        "{} truncated",
                        p.display()
                    );
                }
                if name == "summary.json" {
                    let s: serde_json::Value =
                        serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
                    for f in s["files"].as_array().unwrap() {
                        assert!(p.parent().unwrap().join(f.as_str().unwrap()).exists());
                    }
                }
            }
        }
    }
    // the sweep takes ~1.5 s: most signals arrive while it runs
    assert!(
        interrupted >= 2,
        "only {interrupted} of 5 runs were interrupted"
    );
}

/// `pipeline sweep ... | head -c 10`: the reader closes after the first line; the sweep stops
/// with exit code 0 (bash `pipefail` reports the writer's status), no panic message.
#[test]
fn a_reader_that_closes_early_ends_the_sweep_cleanly() {
    let dir = scratch("sweep-head");
    std::fs::create_dir_all(&dir).unwrap();
    viscous_sweep(&dir, 2, "120, 150, 180");
    let out = Command::new("bash")
        .arg("-c")
        .arg(format!(
            "set -o pipefail; {} sweep sweep.json --out out --jobs 1 | head -c 10 >/dev/null",
            env!("CARGO_BIN_EXE_pipeline")
        ))
        .current_dir(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{:?}: {err}", out.status);
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_sweeps_exit_2_before_running_anything() {
    let dir = scratch("bad-sweeps");
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (r#"{"schema": "splat.sweep/1"}"#, "nothing to run"),
        (
            r#"{"schema": "splat.sweep/1", "grid": {"impact.velocity_m_s": [1]}}"#,
            "base",
        ),
        (
            r#"{"schema": "splat.sweep/1", "base": {"schema": "splat.scene/1", "impact": {"uniform_temperature_K": 3400}}, "grid": {"impact.velocity_m_s": [100, 5000]}}"#,
            "velocity_m_s",
        ),
        (
            r#"{"schema": "splat.sweep/1", "scenes": [{"schema": "splat.scene/1", "name": "a", "impact": {"uniform_temperature_K": 3400}}, {"schema": "splat.scene/1", "name": "a", "impact": {"uniform_temperature_K": 3400}}]}"#,
            "twice",
        ),
    ];
    for (k, (text, key)) in cases.iter().enumerate() {
        let f = dir.join(format!("s{k}.json"));
        std::fs::write(&f, text).unwrap();
        let out = pipeline(&["sweep", f.to_str().unwrap(), "--out", "out"], &dir);
        let err = String::from_utf8_lossy(&out.stderr);
        let expected = if text.contains("missing.json") { 1 } else { 2 };
        assert_eq!(out.status.code(), Some(expected), "{text}: {err}");
        assert!(err.contains(key), "{text}: {err}");
        assert!(!dir.join("out").exists());
    }
    let out = pipeline(
        &["sweep", "s0.json", "--out", "out", "--shard", "2/2"],
        &dir,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("0 <= i < N"));
}
