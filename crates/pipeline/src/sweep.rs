//! Sweeps: many scenes, on all cores, one JSON line per scene, resumable and shardable.
//!
//! Sweep file (schema `splat.sweep/1`; paths relative to it):
//! ```json
//! {"schema": "splat.sweep/1", "name": "table3",
//!  "scenes": ["pipeline-table3-n1.json", {"schema": "splat.scene/1", "name": "x", ...}],
//!  "base": {"schema": "splat.scene/1", "impact": {"uniform_temperature_K": 3400}},
//!  "grid": {"impact.velocity_m_s": [120, 180], "impact.diameter_m": [20e-6, 40e-6]}}
//! ```
//! `scenes` lists scenes (paths or inline); `base` with `grid` adds the Cartesian product of the
//! grid's values, each key a dotted path into the base scene, named `BASE-0000`, `BASE-0001`, ...
//! (keys in alphabetical order, the last varying fastest). Every scene is read and checked
//! before any is run.
//!
//! Each scene writes into `OUT/NAME/` as `pipeline run` does. A scene whose `summary.json`
//! exists is skipped (resumable: rerun the same command after an interruption); `--shard i/N`
//! runs the scenes whose index k has k mod N = i, so that N machines (a Slurm job array, GNU
//! parallel) share one sweep with no coordination. A failed scene is reported and the sweep goes
//! on. After the scenes, `xi-re.png|svg` charts ξ against Re of every finished scene in OUT
//! (this shard's and any other's) with the paper's Table III, Madejski's asymptote and the
//! paper's fit.

use crate::plot::{write_chart, Chart, Series, Style};
use crate::run::{execute_announcing, Failure, Scene};
use serde::Deserialize;
use std::path::{Path, PathBuf};

pub const SWEEP_SCHEMA: &str = "splat.sweep/1";

/// The paper's Table III (Re, ξ), for the chart.
const TABLE3: &str = include_str!("../../../data/reference/table3.csv");

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    schema: String,
    name: Option<String>,
    #[serde(default)]
    scenes: Vec<serde_json::Value>,
    base: Option<serde_json::Value>,
    #[serde(default)]
    grid: serde_json::Map<String, serde_json::Value>,
}

fn bad(message: String) -> Failure {
    Failure {
        message,
        code: flight::error::EXIT_INPUT,
    }
}

/// Sets `path` (dotted) in `v` to `x`, creating objects on the way.
fn set_path(v: &mut serde_json::Value, path: &str, x: serde_json::Value) -> Result<(), String> {
    let mut cur = v;
    let keys: Vec<&str> = path.split('.').collect();
    for (i, k) in keys.iter().enumerate() {
        let obj = cur.as_object_mut().ok_or_else(|| {
            format!(
                "grid key `{path}`: `{}` is not an object",
                keys[..i].join(".")
            )
        })?;
        if i + 1 == keys.len() {
            obj.insert(k.to_string(), x);
            return Ok(());
        }
        cur = obj
            .entry(k.to_string())
            .or_insert_with(|| serde_json::json!({}));
    }
    Ok(())
}

/// Reads a sweep file into its scenes, in order, each checked.
pub fn load(path: &Path) -> Result<Vec<(Scene, serde_json::Value)>, Failure> {
    let where_ = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| crate::run::io_failure(format!("{where_}: cannot read ({e})")))?;
    let f: SweepFile = serde_json::from_str(&text).map_err(|e| bad(format!("{where_}: {e}")))?;
    if f.schema != SWEEP_SCHEMA {
        return Err(bad(format!(
            "{where_}: field `schema` = \"{}\": accepted \"{SWEEP_SCHEMA}\"",
            f.schema
        )));
    }
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut out = vec![];
    for (k, s) in f.scenes.iter().enumerate() {
        let scene = match s {
            serde_json::Value::String(p) => Scene::load(&dir.join(p)),
            v => Scene::from_value(
                v.clone(),
                &dir,
                &format!("{where_}: scenes[{k}]"),
                &format!("scene-{k}"),
            ),
        }?;
        out.push((scene, serde_json::Value::Null));
    }
    match (&f.base, f.grid.is_empty()) {
        (Some(base), false) => {
            let axes: Vec<(&String, &Vec<serde_json::Value>)> = f
                .grid
                .iter()
                .map(|(k, v)| {
                    v.as_array()
                        .filter(|a| !a.is_empty())
                        .map(|a| (k, a))
                        .ok_or_else(|| {
                            bad(format!(
                                "{where_}: field `grid.{k}`: accepted a non-empty list of values"
                            ))
                        })
                })
                .collect::<Result<_, _>>()?;
            let total: usize = axes.iter().map(|(_, a)| a.len()).product();
            if total > 100_000 {
                return Err(bad(format!(
                    "{where_}: field `grid`: {total} points; accepted at most 100000"
                )));
            }
            let base_name = base
                .get("name")
                .and_then(|n| n.as_str())
                .map(str::to_string)
                .or(f.name.clone())
                .unwrap_or_else(|| "grid".into());
            for k in 0..total {
                let mut v = base.clone();
                let mut point = serde_json::Map::new();
                let mut rest = k;
                for (key, values) in axes.iter().rev() {
                    let x = values[rest % values.len()].clone();
                    rest /= values.len();
                    set_path(&mut v, key, x.clone()).map_err(|e| bad(format!("{where_}: {e}")))?;
                    point.insert(key.to_string(), x);
                }
                let name = format!("{base_name}-{k:04}");
                set_path(&mut v, "name", name.clone().into())
                    .map_err(|e| bad(format!("{where_}: {e}")))?;
                let scene =
                    Scene::from_value(v, &dir, &format!("{where_}: grid point {k}"), &name)?;
                out.push((scene, serde_json::Value::Object(point)));
            }
        }
        (None, false) => return Err(bad(format!("{where_}: field `grid` needs a `base` scene"))),
        (Some(_), true) => {
            return Err(bad(format!(
                "{where_}: field `base` needs a non-empty `grid`"
            )))
        }
        (None, true) => {}
    }
    if out.is_empty() {
        return Err(bad(format!(
            "{where_}: no `scenes` and no `grid`: nothing to run"
        )));
    }
    let mut names = std::collections::HashSet::new();
    for (s, _) in &out {
        if !names.insert(s.name.clone()) {
            return Err(bad(format!("{where_}: scene name `{}` appears twice: names must be unique (they name the output directories)", s.name)));
        }
    }
    Ok(out)
}

/// `i/N` with 0 ≤ i < N.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let err = || format!("--shard {s}: accepted i/N with 0 <= i < N, e.g. 0/4");
    let (i, n) = s.split_once('/').ok_or_else(err)?;
    let (i, n): (usize, usize) = (i.parse().map_err(|_| err())?, n.parse().map_err(|_| err())?);
    if n == 0 || i >= n {
        return Err(err());
    }
    Ok((i, n))
}

/// The short line a sweep prints for a scene.
fn line(
    name: &str,
    point: &serde_json::Value,
    summary: &serde_json::Value,
    skipped: bool,
    dir: &Path,
) -> serde_json::Value {
    serde_json::json!({
        "schema": "splat.sweep-line/1",
        "name": name,
        "grid_point": point,
        "status": summary["status"],
        "failed": summary["failed"],
        "skipped": skipped,
        "xi": summary["impact"]["xi"],
        "t_spread_s": summary["impact"]["t_spread_s"],
        "reynolds": summary["impact"]["reynolds"],
        "melted_fraction": summary["flight"]["melted_fraction"],
        "model": summary["model"],
        "reference": summary["reference"],
        "summary": dir.join("summary.json"),
    })
}

/// Runs the sweep's scenes of this shard on `jobs` threads, calling `emit` with each scene's
/// line as it finishes (in completion order); returns the number of failed scenes.
pub fn run(
    scenes: &[(Scene, serde_json::Value)],
    out: &Path,
    shard: (usize, usize),
    jobs: usize,
    emit: &(dyn Fn(serde_json::Value) + Sync),
    progress: &(dyn Fn(&str, &str) + Sync),
) -> usize {
    let mine: Vec<&(Scene, serde_json::Value)> = scenes
        .iter()
        .enumerate()
        .filter(|(k, _)| k % shard.1 == shard.0)
        .map(|(_, s)| s)
        .collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let failed = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1) {
            s.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                let Some((scene, point)) = mine.get(k) else { break };
                let dir = out.join(&scene.name);
                let existing = std::fs::read_to_string(dir.join("summary.json"))
                    .ok()
                    .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
                if let Some(summary) = existing {
                    let _whole_line = crate::interrupt::writing();
                    emit(line(&scene.name, point, &summary, true, &dir));
                    continue;
                }
                // the line is printed while the scene's files are still guarded
                let result = execute_announcing(
                    scene,
                    &dir,
                    &|stage| progress(&scene.name, stage),
                    &|o| emit(line(&scene.name, point, &o.summary, false, &dir)),
                );
                progress(&scene.name, "done");
                match result {
                    Ok(o) => {
                        if o.failed.is_some() {
                            failed.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                        }
                    }
                    Err(e) => {
                        failed.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                        let _whole_line = crate::interrupt::writing();
                        emit(serde_json::json!({"schema": "splat.sweep-line/1", "name": scene.name,
                            "grid_point": point, "status": "failed", "failed": e.message, "skipped": false}));
                    }
                }
            });
        }
    });
    failed.into_inner()
}

/// ξ against Re of every finished scene under `out` (log axes), with the paper's Table III,
/// Madejski's asymptote ξ = 1.2941 Re^0.2 (eq. (1) as W → ∞) and the paper's fit 0.925 Re^0.2.
pub fn write_xi_re(out: &Path) -> Result<Option<PathBuf>, String> {
    let mut sims = vec![];
    if let Ok(entries) = std::fs::read_dir(out) {
        for e in entries.flatten() {
            let Ok(t) = std::fs::read_to_string(e.path().join("summary.json")) else {
                continue;
            };
            let Ok(s) = serde_json::from_str::<serde_json::Value>(&t) else {
                continue;
            };
            if let (Some(re), Some(xi)) =
                (s["impact"]["reynolds"].as_f64(), s["impact"]["xi"].as_f64())
            {
                sims.push((re, xi));
            }
        }
    }
    if sims.is_empty() {
        return Ok(None);
    }
    sims.sort_by(|a, b| a.0.total_cmp(&b.0));
    let paper: Vec<(f64, f64)> = TABLE3
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('n'))
        .filter_map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            Some((c.get(3)?.parse().ok()?, c.get(8)?.parse().ok()?))
        })
        .collect();
    let (lo, hi) = sims
        .iter()
        .chain(&paper)
        .fold((f64::INFINITY, 0.0f64), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    let line = |m: f64| -> Vec<(f64, f64)> {
        (0..=40)
            .map(|k| {
                let re = lo * 0.8 * (hi * 1.25 / (lo * 0.8)).powf(k as f64 / 40.0);
                (re, m * re.powf(0.2))
            })
            .collect()
    };
    let chart = Chart {
        title: "Spreading degree against Reynolds number".into(),
        x_label: "Re = ρ V d / μ(T₀)".into(),
        y_label: "ξ = 2 r_max / d".into(),
        log_x: true,
        log_y: true,
        series: vec![
            Series {
                name: "simulations (this sweep)".into(),
                points: sims,
                style: Style::Points,
            },
            Series {
                name: "paper, Table III".into(),
                points: paper,
                style: Style::Points,
            },
            Series {
                name: "Madejski 1.2941 Re^0.2".into(),
                points: line(impact::reduced::MADEJSKI_ASYMPTOTE),
                style: Style::Dashed,
            },
            Series {
                name: "paper's fit 0.925 Re^0.2".into(),
                points: line(0.925),
                style: Style::Line,
            },
        ],
    };
    let base = out.join("xi-re");
    write_chart(&chart, &base)?;
    Ok(Some(base.with_extension("png")))
}
