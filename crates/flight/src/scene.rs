//! Scene files: a scene (`splat.flight-scene/1`) holds every input of `flight` in one JSON
//! object; paths in it are relative to the scene file. Keys: `diameter_m` (number or list),
//! `initial_temperature_K`, `material` (path or object), `emissivity`, `ambient_temperature_K`,
//! `method`, `cells`, `settings` (object of [`Settings`]), and either `history` (CSV path) or
//! `jet` (path or object) with `offset_m` (number or list). Unknown keys are refused. A scene
//! and the command line's [`Overrides`] become the particle cases of [`crate::run`].

use crate::error::{Error, Result};
use crate::history::GasHistory;
use crate::jet::Jet;
use crate::material::Material;
use crate::run::{Case, FlightModel, Gas};
use crate::solver::{Method, Settings};
use crate::time_scheme::Scheme;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub const SCENE_SCHEMA: &str = "splat.flight-scene/1";

/// One number or a list of numbers (sweeps).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
pub enum OneOrMany {
    One(f64),
    Many(Vec<f64>),
}

impl OneOrMany {
    pub fn values(&self) -> Vec<f64> {
        match self {
            OneOrMany::One(v) => vec![*v],
            OneOrMany::Many(v) => v.clone(),
        }
    }
}

/// A path or an inline object.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PathOr<T> {
    Path(String),
    Inline(T),
}

/// The scene file as written.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    #[serde(default)]
    pub schema: Option<String>,
    #[serde(default)]
    pub description: Option<String>,
    pub diameter_m: Option<OneOrMany>,
    pub initial_temperature_K: Option<f64>,
    pub material: Option<PathOr<Material>>,
    pub emissivity: Option<f64>,
    pub ambient_temperature_K: Option<f64>,
    pub method: Option<Method>,
    pub cells: Option<usize>,
    pub settings: Option<Settings>,
    /// `auto` (default), `lumped` or `conduction-1d`.
    pub model: Option<FlightModel>,
    /// Relative error `auto` may accept (default 0.01; `tolerance` is the old spelling).
    #[serde(alias = "tolerance")]
    pub model_tolerance: Option<f64>,
    pub history: Option<String>,
    pub jet: Option<PathOr<Jet>>,
    pub offset_m: Option<OneOrMany>,
    /// Inverse flight: search the offset at which the particle arrives with this melted
    /// fraction (instead of `offset_m`).
    pub target_melted_fraction: Option<f64>,
    /// The paper's reference values for this case (not used by the run; kept in the output).
    pub reference: Option<serde_json::Value>,
}

/// Reads a file, naming it in the error.
pub fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

impl Scene {
    pub fn from_file(path: &Path) -> Result<(Scene, PathBuf)> {
        let text = read_text(path)?;
        let scene: Scene = serde_json::from_str(&text).map_err(|e| Error::Parse {
            source: path.display().to_string(),
            message: format!("not a flight scene: {e}"),
        })?;
        if let Some(s) = &scene.schema {
            if s != SCENE_SCHEMA {
                return Err(Error::field(
                    path.display().to_string(),
                    "schema",
                    s,
                    format!("\"{SCENE_SCHEMA}\""),
                ));
            }
        }
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Ok((scene, dir))
    }

    /// A scene given inline (a pipeline scene's `flight` object), its paths relative to `dir`.
    /// `"scene": PATH` (relative to `dir`) starts from that flight scene file, whose own paths
    /// stay relative to it; the other keys override its values. `source` names it in errors.
    pub fn from_value(value: serde_json::Value, dir: &Path, source: &str) -> Result<Scene> {
        let parse = |v: serde_json::Value, source: &str| {
            serde_json::from_value::<Scene>(v).map_err(|e| Error::Parse {
                source: source.to_string(),
                message: format!("not a flight scene: {e}"),
            })
        };
        let serde_json::Value::Object(mut keys) = value else {
            return Err(Error::Parse {
                source: source.to_string(),
                message: "a flight scene is an object, or the path of a flight scene file".into(),
            });
        };
        let base = match keys.remove("scene") {
            None => None,
            Some(serde_json::Value::String(p)) => {
                let path = dir.join(&p);
                let (scene, base_dir) = Scene::from_file(&path)?;
                Some(scene.rebased(&base_dir))
            }
            Some(other) => {
                return Err(Error::field(
                    source,
                    "scene",
                    other,
                    "the path of a flight scene file",
                ))
            }
        };
        let overrides = parse(serde_json::Value::Object(keys), source)?.rebased(dir);
        let Some(base) = base else {
            return Ok(overrides);
        };
        let (serde_json::Value::Object(mut merged), serde_json::Value::Object(given)) = (
            serde_json::to_value(base).expect("a scene serialises"),
            serde_json::to_value(overrides).expect("a scene serialises"),
        ) else {
            unreachable!("a scene serialises to an object")
        };
        merged.extend(given.into_iter().filter(|(_, v)| !v.is_null()));
        parse(serde_json::Value::Object(merged), source)
    }

    /// The scene with its file paths (`jet`, `history`, `material`) joined to `dir`, so that
    /// it reads the same files from the working directory; a shipped material's name that is
    /// no file there stays a name.
    fn rebased(mut self, dir: &Path) -> Scene {
        let join = |p: &str| dir.join(p).to_string_lossy().into_owned();
        if let Some(PathOr::Path(p)) = &mut self.jet {
            *p = join(p);
        }
        if let Some(h) = &mut self.history {
            *h = join(h);
        }
        if let Some(PathOr::Path(m)) = &mut self.material {
            if dir.join(&*m).exists() || Material::shipped(m).is_none() {
                *m = join(m);
            }
        }
        self
    }
}

/// Loads a material from a path or inline object.
pub fn load_material(m: &PathOr<Material>, dir: &Path) -> Result<Material> {
    match m {
        PathOr::Inline(m) => {
            m.validate("scene material")?;
            Ok(*m)
        }
        PathOr::Path(p) => Material::load(p, dir),
    }
}

/// Loads a jet from a path or inline object.
pub fn load_jet(j: &PathOr<Jet>, dir: &Path) -> Result<Jet> {
    match j {
        PathOr::Inline(j) => {
            j.validate("scene jet")?;
            Ok(*j)
        }
        PathOr::Path(p) => {
            let path = dir.join(p);
            Jet::from_json(&read_text(&path)?, &path.display().to_string())
        }
    }
}

/// Loads a gas history CSV.
pub fn load_history(path: &Path) -> Result<GasHistory> {
    GasHistory::from_csv(&read_text(path)?, &path.display().to_string())
}

/// Values given on the command line, each overriding the scene's (empty lists and `None`: the
/// scene's value, or the default).
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    pub history: Option<PathBuf>,
    pub jet: Option<PathBuf>,
    pub offset_m: Vec<f64>,
    pub material: Option<PathBuf>,
    pub diameter_m: Vec<f64>,
    pub initial_temperature_k: Option<f64>,
    pub emissivity: Option<f64>,
    pub ambient_temperature_k: Option<f64>,
    /// `enthalpy` or `apparent-capacity`.
    pub method: Option<String>,
    pub cells: Option<usize>,
    pub step_tolerance_k: Option<f64>,
    /// `tr-bdf2` or `theta`.
    pub scheme: Option<String>,
    /// θ of the θ-scheme; given without `scheme`, it selects the θ-scheme.
    pub theta: Option<f64>,
    /// `auto`, `lumped` or `conduction-1d`.
    pub model: Option<String>,
    pub model_tolerance: Option<f64>,
    pub target_melted_fraction: Option<f64>,
}

/// The particles of a scene (every diameter × every offset), with the flags' overrides, each
/// validated, and the resolved inputs of each for provenance.
///
/// A value out of range is blamed on the source that gave it: the scene file when the scene
/// alone has the same fault, else the command line (and the field's flag is named).
pub fn build_cases(
    scene_path: Option<&Path>,
    o: &Overrides,
) -> Result<(Vec<Case>, Vec<serde_json::Value>)> {
    match scene_path {
        Some(p) => {
            let (scene, dir) = Scene::from_file(p)?;
            build_cases_of(Some((&scene, &dir, &p.display().to_string())), o)
        }
        None => build_cases_of(None, o),
    }
}

/// [`build_cases`] of a scene already read: `(scene, dir, label)`, its paths relative to `dir`,
/// `label` naming it in errors and in the inputs (an inline scene: [`Scene::from_value`]).
pub fn build_cases_of(
    scene: Option<(&Scene, &Path, &str)>,
    o: &Overrides,
) -> Result<(Vec<Case>, Vec<serde_json::Value>)> {
    const COMMAND_LINE: &str = "command line";
    let scene_path = scene;
    let scene_source = scene.map(|(_, _, label)| label.to_string());
    match resolve_cases(scene_path, o, COMMAND_LINE) {
        Err(Error::Field {
            source,
            field,
            found,
            accepted,
        }) if source == COMMAND_LINE => {
            if let Some(scene_source) = &scene_source {
                if let Err(e @ Error::Field { .. }) =
                    resolve_cases(scene_path, &Overrides::default(), scene_source)
                {
                    if matches!(&e, Error::Field { field: f, .. } if *f == field) {
                        return Err(e);
                    }
                }
            }
            Err(Error::Field {
                source: format!("{COMMAND_LINE} (--{})", field.replace('_', "-")),
                field,
                found,
                accepted,
            })
        }
        other => other,
    }
}

/// `build_cases` with `source` naming the inputs in a range error.
fn resolve_cases(
    scene_path: Option<(&Scene, &Path, &str)>,
    o: &Overrides,
    source: &str,
) -> Result<(Vec<Case>, Vec<serde_json::Value>)> {
    let (scene, dir) = match scene_path {
        Some((scene, dir, _)) => (scene.clone(), dir.to_path_buf()),
        None => (Scene::default(), PathBuf::new()),
    };
    let case = case_template(&scene, &dir, o)?;
    let diameters = if !o.diameter_m.is_empty() {
        o.diameter_m.clone()
    } else {
        scene
            .diameter_m
            .as_ref()
            .map(|d| d.values())
            .unwrap_or(vec![case.diameter_m])
    };
    // the offset or the target: a flag overrides the scene's either; both at one level is an
    // error
    if let (Some(target), false) = (o.target_melted_fraction, o.offset_m.is_empty()) {
        return Err(Error::field(
            "--target-melted-fraction",
            "target_melted_fraction",
            target,
            "either --target-melted-fraction or --offset-m, not both",
        ));
    }
    if let (Some(target), Some(_)) = (scene.target_melted_fraction, &scene.offset_m) {
        return Err(Error::field(
            scene_path.map_or("scene".into(), |(_, _, label)| label.to_string()),
            "target_melted_fraction",
            target,
            "either target_melted_fraction or offset_m in a scene, not both",
        ));
    }
    let mut case = case;
    case.target_melted_fraction = if o.offset_m.is_empty() {
        o.target_melted_fraction.or(scene.target_melted_fraction)
    } else {
        None
    };
    let gases = gases(&scene, &dir, o, case.target_melted_fraction.is_some())?;
    let mut cases = vec![];
    let mut inputs = vec![];
    for d in &diameters {
        for (g, gi) in &gases {
            let mut c = case.clone();
            c.diameter_m = *d;
            c.gas = g.clone();
            c.validate(source)?;
            inputs.push(serde_json::json!({
                "scene": scene_path.map(|(_, _, label)| label.to_string()),
                "gas": gi,
                "diameter_m": d,
                "initial_temperature_K": c.initial_temperature_K,
                "ambient_temperature_K": c.ambient_temperature_K,
                "settings": c.settings,
                "model": c.model,
                "model_tolerance": c.model_tolerance,
                "target_melted_fraction": c.target_melted_fraction,
                "reference": scene.reference,
            }));
            cases.push(c);
        }
    }
    Ok((cases, inputs))
}

/// Everything of a particle case but its diameter and gas, from the flags over the scene: the
/// material (and its emissivity), the temperatures, the method, the scheme's settings, the
/// model and its tolerance.
fn case_template(scene: &Scene, dir: &Path, o: &Overrides) -> Result<Case> {
    let mut material = match (&o.material, &scene.material) {
        (Some(p), _) => Material::load(&p.to_string_lossy(), Path::new(""))?,
        (None, Some(m)) => load_material(m, dir)?,
        (None, None) => Material::zirconia(),
    };
    if let Some(e) = o.emissivity.or(scene.emissivity) {
        material.emissivity = e;
        material.validate(if o.emissivity.is_some() {
            "--emissivity"
        } else {
            "scene"
        })?;
    }
    let mut case = Case::reference(Gas::History(GasHistory::constant(300.0, None, 1e-3)));
    case.material = material;
    if let Some(s) = scene.settings {
        case.settings = s;
    }
    case.initial_temperature_K = o
        .initial_temperature_k
        .or(scene.initial_temperature_K)
        .unwrap_or(case.initial_temperature_K);
    case.ambient_temperature_K = o
        .ambient_temperature_k
        .or(scene.ambient_temperature_K)
        .unwrap_or(case.ambient_temperature_K);
    if let Some(m) = o.method.as_deref() {
        case.method = if m == "enthalpy" {
            Method::Enthalpy
        } else {
            Method::ApparentCapacity
        };
    } else if let Some(m) = scene.method {
        case.method = m;
    }
    if let Some(n) = o.cells.or(scene.cells) {
        case.settings.cells = n;
    }
    if let Some(t) = o.step_tolerance_k {
        case.settings.step_tolerance_K = t;
    }
    if let Some(t) = o.theta {
        case.settings.theta = t;
        case.settings.scheme = Scheme::Theta;
    }
    if let Some(s) = o.scheme.as_deref() {
        case.settings.scheme = Scheme::parse(s)
            .ok_or_else(|| Error::field("--scheme", "scheme", s, "tr-bdf2 or theta"))?;
    }
    if let Some(m) = o.model.as_deref() {
        case.model = FlightModel::parse(m)
            .ok_or_else(|| Error::field("--model", "model", m, "auto, lumped or conduction-1d"))?;
    } else if let Some(m) = scene.model {
        case.model = m;
    }
    if let Some(t) = o.model_tolerance.or(scene.model_tolerance) {
        case.model_tolerance = t;
    }
    Ok(case)
}

/// The gases of the cases, each with its provenance: the history file, or the jet at each
/// offset (the axis alone when the offset is `searched`).
fn gases(
    scene: &Scene,
    dir: &Path,
    o: &Overrides,
    searched: bool,
) -> Result<Vec<(Gas, serde_json::Value)>> {
    let history_path = o
        .history
        .clone()
        .or(scene.history.as_ref().map(|h| dir.join(h)));
    if let Some(p) = history_path {
        if !o.offset_m.is_empty() {
            return Err(Error::field(
                "--offset-m",
                "offset_m",
                "given",
                "only with a jet (not with --history)",
            ));
        }
        return Ok(vec![(
            Gas::History(load_history(&p)?),
            serde_json::json!({ "history": p.display().to_string() }),
        )]);
    }
    let jet = match (&o.jet, &scene.jet) {
        (Some(p), _) => Jet::from_json(&read_text(p)?, &p.display().to_string())?,
        (None, Some(j)) => load_jet(j, dir)?,
        (None, None) => Jet::from_json(crate::jet::DEFAULT_JET, "data/jets/ar-h2-13000K.json")?,
    };
    let offsets = if !o.offset_m.is_empty() {
        o.offset_m.clone()
    } else if searched {
        vec![0.0] // searched from the axis
    } else {
        scene
            .offset_m
            .as_ref()
            .map(|o| o.values())
            .unwrap_or(vec![0.0])
    };
    Ok(offsets
        .into_iter()
        .map(|o| {
            (
                Gas::Jet { jet, offset_m: o },
                serde_json::json!({ "jet": jet, "offset_m": o }),
            )
        })
        .collect())
}
