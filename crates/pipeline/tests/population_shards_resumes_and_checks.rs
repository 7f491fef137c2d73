//! # `pipeline population`: the same rows however the work is split, one particle is the shell
//! pipe, and the check says when a model misses its bound
//!
//! Source: the population run's contract (`pipeline::population`, README "Populations"): a
//! particle's row depends on the file, the seed and its index alone; the table is appended row
//! by row and resumed; the subsample check reruns the full solvers.
//! Cases:
//! - 12 particles of the shipped powder on paths 0-8 mm, the impact forced to the `fit`
//!   closed form (a row then costs milliseconds; the split, not the model, is under test), run
//!   whole, as two shards into one directory, and cut after 5 rows with a torn sixth line then
//!   resumed. Asserted: the three tables hold the same rows, field for field (f64 equality: the
//!   CSV writes the shortest string that reads back bit for bit), and the same summary but for
//!   the wall times.
//! - One particle, d drawn from the powder, on a fixed 1 mm path, impact under `auto` at d/16:
//!   the row equals `flight --diameter-m d --offset-m 0.001 | impact --model-tolerance 0.25
//!   --mesh-size-over-d 0.0625` (ξ, t_es, model, fractions: bit for bit).
//! - Four particles of 39-41 µm 6-6.5 mm off the axis (partly melted: melted fraction ~0.3-0.9), the impact
//!   forced to `fit` (stated bound 7 %, range: fully liquid only), one rerun per model with the
//!   thermal solver at d/16: `fit` misses the solver's ξ on a partly melted particle by far more
//!   than 7 % (its solid core does not spread), so the check must say BOUND VIOLATED on stderr
//!   and in summary.json, and exit 3.
//! - 50 particles of 19-21 µm on paths 3-4 mm off the axis (melted, a mushy melt: the thermal
//!   solver's domain, and its cheapest runs there), the emulator on a 2 × 2 grid at d/16 (4 nodes, 1 centre), two reruns per
//!   model: the emulator answers the particles inside its trusted cell, each emulated ξ lies
//!   within the range of the node values (a bilinear interpolant's maximum principle), and the
//!   check reruns emulated particles with the solver and finds them within their stated bound.
//!   That last assertion is the emulator's claim, not a tautology: a cell whose curvature the
//!   centre run misjudged would fail it.
//! - 60 particles, half 38-42 µm and half 20-22 µm, on paths 1.5-4.5 mm, the emulator on a 2 × 2
//!   grid whose solver runs all fail (`numerics.max_steps` = 3): no cell is trusted, and a
//!   particle of a cell with a failed grid run is answered by the closed form `auto` picks
//!   when one's bound covers it within the tolerance (the superheated 40 µm ones: `decoupled`,
//!   22 %), else reported "impact not run"; no particle runs the solver. The check's rerun
//!   fails too, and its message says no error was measured instead of a worst error of 0 %.
//! - A table of another population in the output directory is refused (exit 2) and left as it
//!   was.
//!   Needs the flight and impact binaries beside the pipeline's (`cargo test --workspace`).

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

/// The shipped powder with `particles`, `offset_m` and `impact` replaced.
fn population(
    dir: &Path,
    particles: u64,
    offset: serde_json::Value,
    impact: serde_json::Value,
    subsample: usize,
    size: Option<serde_json::Value>,
) -> PathBuf {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/populations/zro2-20-60um.json"),
    )
    .unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["particles"] = particles.into();
    v["injection"]["offset_m"] = offset;
    v["impact"] = impact;
    v["check"]["subsample"] = subsample.into();
    if let Some(size) = size {
        v["size"] = size;
    }
    let path = dir.join("population.json");
    std::fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    path
}

fn run(file: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pipeline"))
        .arg("population")
        .arg(file)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

/// Every row in the directory's tables, by index, as its CSV fields.
fn rows(out: &Path) -> std::collections::BTreeMap<u64, Vec<String>> {
    let mut all = std::collections::BTreeMap::new();
    for e in std::fs::read_dir(out).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if !(name.starts_with("particles") && name.ends_with(".csv")) {
            continue;
        }
        let mut r = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .from_path(&p)
            .unwrap();
        for rec in r.records() {
            let rec = rec.unwrap();
            let fields: Vec<String> = rec.iter().map(String::from).collect();
            let index: u64 = fields[0].parse().unwrap();
            assert!(all.insert(index, fields).is_none(), "index {index} twice");
        }
    }
    all
}

/// The rows of `OUT/particles.csv`, each as its fields by column name.
fn named_rows(out: &Path) -> Vec<std::collections::BTreeMap<String, String>> {
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(out.join("particles.csv"))
        .unwrap();
    let head = r.headers().unwrap().clone();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            head.iter()
                .zip(rec.iter())
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

/// The population file with its emulator on a 2 × 2 grid (4 nodes, 1 centre).
fn on_a_two_by_two_grid(file: &Path) {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    v["emulator"] = serde_json::json!({"nodes_diameter": 2, "nodes_offset": 2});
    std::fs::write(file, v.to_string()).unwrap();
}

fn summary(out: &Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    v.as_object_mut().unwrap().remove("wall_s");
    v
}

#[test]
fn a_sharded_and_a_resumed_population_equal_an_uninterrupted_one_row_for_row() {
    let dir = scratch("population-split");
    let file = population(
        &dir,
        12,
        serde_json::json!({"uniform": {"min_m": 0.0, "max_m": 0.008}}),
        serde_json::json!({"model": "fit"}),
        0,
        None,
    );
    let whole = dir.join("whole");
    let o = run(&file, &whole, &["--jobs", "2"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let reference = rows(&whole);
    assert_eq!(reference.len(), 12);
    // a spread of states, so that the rows differ in kind (solid ones skip the impact)
    let states: std::collections::BTreeSet<&str> =
        reference.values().map(|r| r[9].as_str()).collect();
    assert!(states.len() >= 2, "{states:?}");

    let sharded = dir.join("sharded");
    for shard in ["1/2", "0/2"] {
        let o = run(&file, &sharded, &["--shard", shard, "--jobs", "1"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    assert!(sharded.join("particles-shard-0-of-2.csv").exists());
    assert_eq!(rows(&sharded), reference);
    assert_eq!(summary(&sharded), summary(&whole));

    // cut after the provenance line, the header and 5 rows, with half a sixth row
    let resumed = dir.join("resumed");
    std::fs::create_dir_all(&resumed).unwrap();
    let text = std::fs::read_to_string(whole.join("particles.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let torn = format!(
        "{}\n{}",
        lines[..7].join("\n"),
        &lines[7][..lines[7].len() / 2]
    );
    std::fs::write(resumed.join("particles.csv"), torn).unwrap();
    let o = run(&file, &resumed, &["--jobs", "2"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(line["already_done"], 5, "{line}");
    assert_eq!(line["ran"], 7, "{line}");
    assert_eq!(rows(&resumed), reference);
    assert_eq!(summary(&resumed), summary(&whole));

    // the same file given by another path is the same population: nothing left to run
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    std::fs::copy(&file, elsewhere.join("copy.json")).unwrap();
    let o = run(&elsewhere.join("copy.json"), &whole, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(line["ran"], 0, "{line}");

    // another population's table is refused and left alone
    let other = population(
        &dir,
        13,
        serde_json::json!({"uniform": {"min_m": 0.0, "max_m": 0.008}}),
        serde_json::json!({"model": "fit"}),
        0,
        None,
    );
    let before = std::fs::read_to_string(whole.join("particles.csv")).unwrap();
    let o = run(&other, &whole, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("another population"));
    assert_eq!(
        std::fs::read_to_string(whole.join("particles.csv")).unwrap(),
        before
    );
}

#[test]
fn a_population_of_one_is_flight_piped_into_impact() {
    let dir = scratch("population-one");
    let file = population(
        &dir,
        1,
        serde_json::json!({"fixed": {"offset_m": 0.001}}),
        serde_json::json!({"mesh_size_over_d": 0.0625}),
        0,
        None,
    );
    let out = dir.join("out");
    let o = run(&file, &out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rec = named_rows(&out).remove(0);
    let field = |k: &str| rec[k].clone();
    let d = field("diameter_m");
    let flight = Command::new(sibling_binary("flight"))
        .args(["--diameter-m", &d, "--offset-m", "0.001"])
        .output()
        .unwrap();
    assert!(flight.status.success());
    let mut impact = Command::new(sibling_binary("impact"))
        .args(["--model-tolerance", "0.25", "--mesh-size-over-d", "0.0625"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    impact
        .stdin
        .take()
        .unwrap()
        .write_all(&flight.stdout)
        .unwrap();
    let impact = impact.wait_with_output().unwrap();
    assert!(impact.status.success());
    let p: serde_json::Value = serde_json::from_slice(&flight.stdout).unwrap();
    let i: serde_json::Value = serde_json::from_slice(&impact.stdout).unwrap();
    let num = |k: &str| field(k).parse::<f64>().unwrap();
    assert_eq!(
        num("melted_fraction"),
        p["melted_fraction"].as_f64().unwrap()
    );
    assert_eq!(
        num("impact_velocity_m_s"),
        p["impact_velocity_m_s"].as_f64().unwrap()
    );
    assert_eq!(field("impact_model"), i["model"].as_str().unwrap());
    assert_eq!(num("xi"), i["xi"].as_f64().unwrap(), "{i}");
    if let Some(t) = i["t_solid_end_s"].as_f64() {
        assert_eq!(num("t_es_s"), t);
    }
    assert_eq!(
        num("reynolds"),
        i["model_reason"]["regime"]["reynolds"].as_f64().unwrap()
    );
}

#[test]
fn the_check_fires_when_a_forced_model_misses_its_bound() {
    let dir = scratch("population-check");
    let file = population(
        &dir,
        4,
        serde_json::json!({"uniform": {"min_m": 0.006, "max_m": 0.0065}}),
        serde_json::json!({"model": "fit", "mesh_size_over_d": 0.0625}),
        1,
        Some(
            serde_json::json!({"sieve": [{"min_m": 39e-6, "max_m": 41e-6, "mass_fraction": 1.0}]}),
        ),
    );
    let out = dir.join("out");
    let o = run(&file, &out, &[]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    let s = summary(&out);
    assert_eq!(o.status.code(), Some(3), "{stderr}\n{s}");
    assert!(stderr.contains("BOUND VIOLATED"), "{stderr}");
    assert_eq!(s["check"]["violated"], true, "{s}");
    let fit = s["check"]["models"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["stage"] == "impact" && m["model"] == "fit")
        .expect("fit checked");
    assert_eq!(fit["checked"], 1);
    assert!(fit["worst_error"].as_f64().unwrap() > 0.07, "{fit}");
    assert!(out.join("check.csv").exists());
    for chart in [
        "xi-histogram",
        "melted-fraction-histogram",
        "xi-diameter",
        "deposited-volume-by-state",
    ] {
        assert!(out.join(format!("{chart}.png")).exists(), "{chart}");
    }
}

#[test]
fn the_emulator_answers_inside_its_trusted_cell_within_its_bound() {
    let dir = scratch("population-emulator");
    let file = population(
        &dir,
        50,
        serde_json::json!({"uniform": {"min_m": 0.003, "max_m": 0.004}}),
        serde_json::json!({"mesh_size_over_d": 0.0625}),
        2,
        Some(
            serde_json::json!({"sieve": [{"min_m": 19e-6, "max_m": 21e-6, "mass_fraction": 1.0}]}),
        ),
    );
    on_a_two_by_two_grid(&file);
    let out = dir.join("out");
    let o = run(&file, &out, &[]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    let s = summary(&out);
    assert!(o.status.success(), "{stderr}\n{s}");
    assert_eq!(s["emulator"]["solver_runs"], 5, "{s}");
    assert_eq!(s["emulator"]["cells_trusted"], 1, "{s}");
    let emulated = s["models"]["impact"]["emulator"].as_u64().unwrap_or(0);
    assert!(emulated >= 45, "{s}");
    let stored: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("emulator.json")).unwrap()).unwrap();
    let node_xi: Vec<f64> = stored["emulator"]["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["xi"].as_f64().unwrap())
        .collect();
    let (lo, hi) = node_xi
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
    for rec in named_rows(&out) {
        if rec["impact_model"] == "emulator" {
            let xi: f64 = rec["xi"].parse().unwrap();
            assert!(
                (lo - 1e-12..=hi + 1e-12).contains(&xi),
                "{xi} outside [{lo}, {hi}]"
            );
        }
    }
    let em = s["check"]["models"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["model"] == "emulator")
        .expect("the emulator is checked");
    assert_eq!(em["checked"], 2, "{em}");
    assert_eq!(em["violations"], 0, "{em}");
    assert_eq!(s["check"]["violated"], false, "{s}");
}

#[test]
fn a_cell_whose_solver_failed_leaves_its_particles_to_a_covering_closed_form_or_unrun() {
    let dir = scratch("population-failed-cell");
    let file = population(
        &dir,
        60,
        serde_json::json!({"uniform": {"min_m": 0.0015, "max_m": 0.0045}}),
        serde_json::json!({"numerics": {"max_steps": 3}}),
        1,
        Some(serde_json::json!({"sieve": [
            {"min_m": 38e-6, "max_m": 42e-6, "mass_fraction": 0.5},
            {"min_m": 20e-6, "max_m": 22e-6, "mass_fraction": 0.5}
        ]})),
    );
    on_a_two_by_two_grid(&file);
    let out = dir.join("out");
    let o = run(&file, &out, &[]);
    let s = summary(&out);
    // particles left unpredicted make the run exit 3
    assert_eq!(o.status.code(), Some(3), "{s}");
    assert_eq!(s["emulator"]["cells_trusted"], 0, "{s}");
    let (mut closed, mut unrun) = (0, 0);
    for rec in named_rows(&out) {
        match rec["impact_model"].as_str() {
            "" => {
                assert!(rec["failed"].starts_with("impact not run"), "{rec:?}");
                unrun += 1;
            }
            "decoupled" | "fit" | "madejski" | "energy-balance" => {
                let bound: f64 = rec["error_bound"].parse().unwrap();
                assert!(bound <= 0.25, "{rec:?}");
                assert!(rec["failed"].is_empty(), "{rec:?}");
                closed += 1;
            }
            other => panic!("a solver or emulator row in a failed cell: {other} {rec:?}"),
        }
    }
    assert!(
        closed > 0 && unrun > 0,
        "{closed} closed-form rows, {unrun} not run"
    );
    let message = s["check"]["message"].as_str().unwrap();
    assert!(
        message.starts_with("no measured rerun beyond") && message.contains("no error measured"),
        "{message}"
    );
}
