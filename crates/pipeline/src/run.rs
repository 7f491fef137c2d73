//! One scene through both stages, in-process: `flight` (or a uniform particle), then `impact`,
//! and what a user looks at, written into one directory: `summary.json`, the VTK series
//! (`vtk`) and the charts (`plot`).
//!
//! Scene file (schema `splat.scene/1`; paths relative to the scene file):
//! ```json
//! {"schema": "splat.scene/1", "name": "offset-3.5mm",
//!  "flight": "flight-offset-3.5mm.json",            // optional: a flight scene (one particle),
//!                                                   // a path or inline (its keys; inline,
//!                                                   // "scene": PATH starts from a file)
//!  "impact": {"friction": "no-slip"},               // impact settings (splat.impact-scene/1
//!                                                   // keys), inline or a path; optional;
//!                                                   // inline, "scene": PATH starts from a file
//!  "frames": 40, "reference": {"xi": 3.5}}
//! ```
//! Without `flight`, `impact.uniform_temperature_K` is required. Everything is read and checked
//! before anything is run or written.

use flight::error::{EXIT_INPUT, EXIT_IO};
use flight::plasma::PlasmaTable;
use flight::run::{run_case_recording, Case, Gas};
use flight::scene::{build_cases, build_cases_of, Overrides};
use impact::io::output::ImpactOutcome;
use impact::io::particle::{simulate_with_progress, Particle};
use impact::io::scene::{Prepared, Settings};
use impact::physics::reduced::Model;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub const SCENE_SCHEMA: &str = "splat.scene/1";
pub const SUMMARY_SCHEMA: &str = "splat.summary/1";
/// Frames per scene of the default study: the VTK series' time resolution (ParaView's slider).
pub const DEFAULT_STUDY_FRAMES: usize = 40;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    schema: String,
    name: Option<String>,
    description: Option<String>,
    flight: Option<serde_json::Value>,
    impact: Option<serde_json::Value>,
    frames: Option<usize>,
    reference: Option<serde_json::Value>,
}

/// A scene read and checked, ready to run.
#[derive(Debug, Clone)]
pub struct Scene {
    pub name: String,
    pub description: Option<String>,
    /// The flight particle and its resolved inputs, or none for a uniform particle.
    pub flight: Option<(Case, serde_json::Value)>,
    pub impact: Settings,
    pub reference: Option<serde_json::Value>,
}

/// Error of a file that cannot be read or written (exit code 1), a bad scene (2) or a failed
/// run (3): the workspace's exit codes (`flight::error`).
#[derive(Debug, Clone)]
pub struct Failure {
    pub message: String,
    pub code: i32,
}

fn bad(message: String) -> Failure {
    Failure {
        message,
        code: EXIT_INPUT,
    }
}

/// A file that cannot be read or written.
pub fn io_failure(message: String) -> Failure {
    Failure {
        message,
        code: EXIT_IO,
    }
}

/// A flight or impact-scene error under `context`, with its own exit code (I/O or input).
fn nested(context: String, e: flight::error::Error) -> Failure {
    Failure {
        message: format!("{context}: {e}"),
        code: e.exit_code(),
    }
}

/// Makes the output directory, or says why it cannot be one (exit code 1), before any work:
/// a path that is a file, or a directory that cannot be created or written into.
pub fn prepare_out_dir(dir: &Path) -> Result<(), Failure> {
    let refuse = |why: String| io_failure(format!("--out {}: {why}", dir.display()));
    if dir.exists() && !dir.is_dir() {
        return Err(refuse("exists and is not a directory".into()));
    }
    std::fs::create_dir_all(dir).map_err(|e| refuse(format!("cannot create it ({e})")))?;
    let probe = dir.join(format!(".splat-write-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| refuse(format!("cannot write into it ({e})")))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

impl Scene {
    /// Reads and checks a scene file: unknown keys, a wrong schema, a missing or out-of-range
    /// value are errors naming the file and the key.
    pub fn load(path: &Path) -> Result<Scene, Failure> {
        let where_ = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| io_failure(format!("{where_}: cannot read ({e})")))?;
        let value: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| bad(format!("{where_}: not JSON ({e})")))?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let default_name = path
            .file_stem()
            .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
        Scene::from_value(value, &dir, &where_, &default_name)
    }

    /// A scene from its JSON value; paths in it are relative to `dir`; `where_` names it in
    /// errors; `default_name` is used when it has no `name`.
    pub fn from_value(
        value: serde_json::Value,
        dir: &Path,
        where_: &str,
        default_name: &str,
    ) -> Result<Scene, Failure> {
        let f: SceneFile =
            serde_json::from_value(value).map_err(|e| bad(format!("{where_}: {e}")))?;
        if f.schema != SCENE_SCHEMA {
            return Err(bad(format!(
                "{where_}: field `schema` = \"{}\": accepted \"{SCENE_SCHEMA}\"",
                f.schema
            )));
        }
        let flight = match &f.flight {
            Some(given) => {
                let context = format!("{where_}: field `flight`");
                let (mut cases, mut inputs) = match given {
                    serde_json::Value::String(p) => {
                        build_cases(Some(&dir.join(p)), &Overrides::default())
                    }
                    serde_json::Value::Object(_) => {
                        flight::scene::Scene::from_value(given.clone(), dir, &context).and_then(
                            |fs| build_cases_of(Some((&fs, Path::new(""), &context)), &Overrides::default()),
                        )
                    }
                    other => {
                        return Err(bad(format!(
                            "{context} = {other}: accepted the path of a flight scene or an inline flight scene object"
                        )))
                    }
                }
                .map_err(|e| nested(context.clone(), e))?;
                if cases.len() != 1 {
                    return Err(bad(format!(
                        "{context} = {given}: {} particles; accepted a flight scene of exactly one (one diameter, one offset)",
                        cases.len()
                    )));
                }
                Some((cases.remove(0), inputs.remove(0)))
            }
            None => None,
        };
        let mut impact = match &f.impact {
            None => Settings::default(),
            Some(serde_json::Value::String(p)) => {
                Settings::load(&dir.join(p)).map_err(|e| nested(format!("{where_}: field `impact`"), e))?
            }
            Some(serde_json::Value::Object(m)) => {
                let mut m = m.clone();
                // `"scene": PATH` starts from that impact scene; the other keys override it
                if let Some(serde_json::Value::String(p)) = m.remove("scene") {
                    let base = Settings::load(&dir.join(&p))
                        .map_err(|e| nested(format!("{where_}: field `impact.scene`"), e))?;
                    let mut full = match serde_json::to_value(base).expect("settings serialise") {
                        serde_json::Value::Object(b) => b,
                        _ => unreachable!("settings are an object"),
                    };
                    full.extend(m);
                    m = full;
                }
                m.entry("schema")
                    .or_insert_with(|| impact::io::scene::SCENE_SCHEMA.into());
                let s: Settings = serde_json::from_value(serde_json::Value::Object(m))
                    .map_err(|e| bad(format!("{where_}: field `impact`: {e}")))?;
                s.validate().map_err(|e| bad(format!("{where_}: field `impact`: {e}")))?;
                s
            }
            Some(other) => {
                return Err(bad(format!(
                    "{where_}: field `impact` = {other}: accepted an object of impact settings or a path to an impact scene"
                )))
            }
        };
        if flight.is_none() && impact.uniform_temperature_K.is_none() {
            return Err(bad(format!(
                "{where_}: no `flight` and no `impact.uniform_temperature_K`: give one (accepted 300-5000 K for the latter)"
            )));
        }
        if let Some(n) = f.frames {
            if !(1..=2000).contains(&n) {
                return Err(bad(format!(
                    "{where_}: field `frames` = {n}: accepted 1 to 2000"
                )));
            }
            impact.frames = n;
        } else if impact.frames == 0 {
            impact.frames = 40;
        }
        let name = f.name.unwrap_or_else(|| default_name.to_string());
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
        {
            return Err(bad(format!(
                "{where_}: field `name` = \"{name}\": accepted letters, digits, '-', '_' and '.'"
            )));
        }
        Ok(Scene {
            name,
            description: f.description,
            flight,
            reference: f.reference.or_else(|| impact.reference.clone()),
            impact,
        })
    }
}

/// `summary.json` of a scene (schema `splat.summary/1`): its inputs, the flight profile, the
/// impact's result (its line without the frames, which are in the VTK files) and the files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub schema: String,
    pub name: String,
    pub description: Option<String>,
    pub status: SceneStatus,
    /// The impact's diagnostic when it failed.
    pub failed: Option<String>,
    pub model: StageModels,
    pub inputs: Inputs,
    pub flight: Option<flight::profile::Profile>,
    pub impact: ImpactOutcome,
    pub reference: Option<serde_json::Value>,
    pub frames_written: usize,
    pub files: Vec<Option<String>>,
}

/// How a scene ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SceneStatus {
    Spread,
    LamellaSheet,
    Failed,
}

/// The model each stage ran (none for a stage that did not run or failed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageModels {
    pub flight: Option<String>,
    pub impact: Option<Model>,
}

/// The scene's inputs as resolved: the flight case's and the impact settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    pub flight: Option<serde_json::Value>,
    pub impact: Settings,
}

impl Summary {
    /// The impact's result when the run spread.
    pub fn result(&self) -> Option<&impact::io::output::ImpactResult> {
        self.impact.result()
    }

    /// The melted fraction at impact: flight's, else the impact particle's.
    pub fn melted_fraction(&self) -> Option<f64> {
        match &self.flight {
            Some(p) => Some(p.melted_fraction),
            None => self.result().and_then(|r| r.melted_fraction_initial),
        }
    }
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub summary: Summary,
    pub files: Vec<PathBuf>,
    /// The impact failure, if any (the frames before it are written).
    pub failed: Option<String>,
}

/// Writes `v` as pretty JSON to `path` through a temporary file and a rename.
pub(crate) fn write_json(v: &impl Serialize, path: &Path) -> Result<(), String> {
    let tmp = path.with_extension("json.tmp");
    std::fs::write(&tmp, serde_json::to_string_pretty(v).expect("JSON"))
        .map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Runs the scene and writes into `dir`: `summary.json`, `<name>-section/revolved-*.vtu` and
/// `.pvd`, `xi.png|svg` (ξ(t)), `mesh-final.png|svg`, `mesh-snapshots.png|svg` (four instants), `unmelted-core.png|svg` (partly solid particles), `solidification-time.png|svg` (thermal
/// runs), and for a flight particle
/// `temperature-at-impact.png|svg` and `gas-history.png|svg`. `progress` is told each stage.
pub fn execute(scene: &Scene, dir: &Path, progress: &dyn Fn(&str)) -> Result<Outcome, Failure> {
    execute_announcing(scene, dir, progress, &|_| {})
}

/// `execute`, calling `announce` with the outcome once its files are written and while an
/// interruption still waits (`interrupt::writing`): a sweep prints the scene's line there, so a
/// scene never has its files without its line. `announce` must not take `writing()`.
pub fn execute_announcing(
    scene: &Scene,
    dir: &Path,
    progress: &dyn Fn(&str),
    announce: &dyn Fn(&Outcome),
) -> Result<Outcome, Failure> {
    let command: Vec<String> = std::env::args().collect();
    let run = scene.impact.prepare().map_err(bad)?;
    let (particle, profile, gas_seen) = fly(scene, &run, &command, progress)?;
    progress("impact");
    let (line, failed) = simulate_with_progress(&particle, &run, &command, &|s| {
        progress(&format!(
            "impact, {} {:.0} % (t = {:.3} µs, ξ = {:.2})",
            s.phase,
            100.0 * s.fraction,
            s.t_s * 1e6,
            s.xi
        ))
    });
    progress("writing");
    // an interruption waits until this scene's files are all written (`interrupt`)
    let _writing = crate::interrupt::writing();
    std::fs::create_dir_all(dir).map_err(|e| io_failure(format!("{}: {e}", dir.display())))?;
    let mut files = vec![];
    // the finite-element models' views (the closed-form models have no frames)
    let mut frames_written = 0;
    if !line.all_frames().is_empty() {
        let (views, frames) =
            crate::views::write_impact_views(&line, &scene.name, scene.reference.as_ref(), dir)
                .map_err(io_failure)?;
        files.extend(views);
        frames_written = frames;
    }
    if let (Some(p), Some((case, _)), Some(h)) = (&profile, &scene.flight, &gas_seen) {
        files.extend(
            crate::views::write_flight_charts(&scene.name, case, p, h, dir).map_err(io_failure)?,
        );
    }
    let status = match line.outcome.result() {
        _ if failed.is_some() => SceneStatus::Failed,
        Some(r) if r.status == impact::io::output::Status::LamellaSheet => {
            SceneStatus::LamellaSheet
        }
        _ => SceneStatus::Spread,
    };
    let summary = Summary {
        schema: SUMMARY_SCHEMA.into(),
        name: scene.name.clone(),
        description: scene.description.clone(),
        status,
        failed: failed.clone(),
        model: StageModels {
            flight: profile.as_ref().map(|p| p.model.clone()),
            impact: line.outcome.result().map(|r| r.model),
        },
        inputs: Inputs {
            flight: scene.flight.as_ref().map(|f| f.1.clone()),
            impact: scene.impact.clone(),
        },
        flight: profile,
        // the frames are in the VTK files
        impact: line.outcome,
        reference: scene.reference.clone(),
        frames_written,
        files: files
            .iter()
            .map(|f| f.file_name().map(|n| n.to_string_lossy().into_owned()))
            .collect(),
    };
    write_json(&summary, &dir.join("summary.json")).map_err(io_failure)?;
    files.push(dir.join("summary.json"));
    let outcome = Outcome {
        summary,
        files,
        failed,
    };
    announce(&outcome);
    crate::interrupt::scene_finished();
    Ok(outcome)
}

/// A scene's particle at impact, with its flight's profile and the gas history it saw (none for
/// a uniform particle).
type Flown = (
    Particle,
    Option<flight::profile::Profile>,
    Option<flight::history::GasHistory>,
);

/// The scene's particle at impact: flown (`flight`, with its profile and the gas history it
/// saw on its path) or uniform (from the impact settings). `progress` is told "flight".
fn fly(
    scene: &Scene,
    run: &Prepared,
    command: &[String],
    progress: &dyn Fn(&str),
) -> Result<Flown, Failure> {
    match &scene.flight {
        Some((case, inputs)) => {
            progress("flight");
            let table = PlasmaTable::ar_h2();
            let (profile, gas_seen) = run_case_recording(case, &table, command, inputs.clone())
                .map_err(|e| Failure {
                    message: format!("flight: {e}"),
                    code: e.exit_code(),
                })?;
            let p = Particle::from_profile(
                &profile,
                scene.impact.velocity_m_s,
                scene.impact.diameter_m,
                &format!("flight of scene {}", scene.name),
            )
            .map_err(bad)?;
            if let Some(name) = &scene.impact.material {
                p.check_material(&run.material, name, &format!("scene {}", scene.name))
                    .map_err(bad)?;
            }
            Ok((p, Some(profile), Some(gas_seen)))
        }
        None => {
            let p = run.particle().expect("checked by Scene::load");
            Ok((p, None, None))
        }
    }
}

/// The default study on embedded defaults: the three particles of Table IV through both stages
/// (40 µm zirconia in the 13,000 K jet on the axis, 3.5 mm and 7 mm off it), the 83 % and 36 %
/// particles on the paths searched for them (inverse flight) under both mushy laws, the paper's
/// two-layer structure of its 83 % and 36 % particles (impact only), and the reference
/// impact n = 1 of Table III (uniform 3400 K, 20 µm, 180 m/s). `mesh_size_over_d` overrides the
/// Remeshing bulge (chords) of the default study's Krieger–Dougherty scenes: the K–D skin of the
/// stiff inverse-flight particles is squeezed out in a film one element thick and stalls the
/// time step at ~12 ns without it (inverse 36 % at d/16 on flight's present profile); at 2 all
/// the K–D runs of `scripts/impact_table4.py` spread (data/studies/impact-table4-bulge2.csv). It
/// stays with these scenes: on fluid particles 2 changed n = 6 by 0.02 % and stopped n = 10
/// (`impact::numerics::Numerics::remesh_bulge`).
pub const KD_REMESH_BULGE: f64 = 2.0;

/// impact's initial mesh size (tests use a coarse one); `frames` per scene
/// (`DEFAULT_STUDY_FRAMES`; the tests take fewer).
pub fn default_study(mesh_size_over_d: Option<f64>, frames: usize) -> Result<Vec<Scene>, Failure> {
    let jet = flight::jet::Jet::from_json(flight::jet::DEFAULT_JET, "embedded 13,000 K jet")
        .map_err(|e| bad(e.to_string()))?;
    let impact = Settings {
        mesh_size_over_d,
        frames,
        ..Settings::default()
    };
    let mut scenes = vec![];
    // Table IV of the paper: melted fraction and ξ of its simulation
    for (name, offset_m, melted, xi) in [
        ("table4-axis", 0.0, 1.0, 3.7),
        ("table4-offset-3.5mm", 0.0035, 0.83, 3.5),
        ("table4-offset-7mm", 0.007, 0.36, 2.7),
    ] {
        let case = Case::reference(Gas::Jet { jet, offset_m });
        let inputs = serde_json::json!({"jet": "embedded ar-h2-13000K", "offset_m": offset_m, "diameter_m": case.diameter_m});
        scenes.push(Scene {
            name: name.into(),
            description: Some(format!("40 µm zirconia {offset_m} m off the axis of the 13,000 K jet (Table IV)")),
            flight: Some((case, inputs)),
            impact: impact.clone(),
            reference: Some(serde_json::json!({"source": "Bertagnolli et al. 1997, Table IV", "melted_fraction": melted, "xi": xi})),
        });
    }
    // the paper's choice of path: the offset searched for its 83 % and 36 % melted particles
    // (inverse flight), under the paper's mushy law and the suspension law
    for (melted, xi) in [(0.83, 3.5), (0.36, 2.7)] {
        for law in ["paper", "krieger-dougherty"] {
            let mut case = Case::reference(Gas::Jet { jet, offset_m: 0.0 });
            case.target_melted_fraction = Some(melted);
            let inputs = serde_json::json!({"jet": "embedded ar-h2-13000K", "target_melted_fraction": melted, "diameter_m": case.diameter_m});
            let suffix = if law == "paper" { "" } else { "-kd" };
            scenes.push(Scene {
                name: format!("table4-inverse-{melted:.2}{suffix}"),
                description: Some(format!("40 µm zirconia in the 13,000 K jet on the path that gives {melted} melted (inverse flight), mushy law {law} (Table IV)")),
                flight: Some((case, inputs)),
                impact: Settings {
                    mushy_viscosity: law.into(),
                    remesh_bulge: (law != "paper").then_some(KD_REMESH_BULGE),
                    ..impact.clone()
                },
                reference: Some(serde_json::json!({"source": "Bertagnolli et al. 1997, Table IV", "melted_fraction": melted, "xi": xi})),
            });
        }
    }
    // the paper's structure of those particles without the flight stage (Fig. 15): a molten
    // shell at T_0 over a solid core (scenes data/scenes/impact-table4-two-layer-*.json)
    for (melted, xi) in [(0.83, 3.5), (0.36, 2.7)] {
        scenes.push(Scene {
            name: format!("table4-two-layer-{melted:.2}"),
            description: Some(format!("Table IV structure: 40 µm, 180 m/s, molten shell ({melted}) at 3400 K over a solid core at 2800 K")),
            flight: None,
            impact: Settings {
                uniform_temperature_K: Some(3400.0),
                melted_fraction: Some(melted),
                core_temperature_K: Some(2800.0),
                diameter_m: Some(40e-6),
                velocity_m_s: Some(180.0),
                ..impact.clone()
            },
            reference: Some(serde_json::json!({"source": "Bertagnolli et al. 1997, Table IV", "melted_fraction": melted, "xi": xi})),
        });
    }
    scenes.push(Scene {
        name: "table3-n1".into(),
        description: Some("reference impact, Table III n = 1: 20 µm, 180 m/s, uniform 3400 K".into()),
        flight: None,
        impact: Settings {
            uniform_temperature_K: Some(3400.0),
            diameter_m: Some(20e-6),
            velocity_m_s: Some(180.0),
            ..impact
        },
        reference: Some(serde_json::json!({"source": "Bertagnolli et al. 1997, Table III, n = 1", "xi": 3.24, "t_s_us": 0.49})),
    });
    Ok(scenes)
}
