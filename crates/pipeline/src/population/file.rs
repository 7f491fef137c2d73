//! The population file (schema `splat.population/1`), read and checked into a [`Population`]:
//! the flight and impact stages parsed once (the pipeline scene's own parsing), the sampler, the
//! tolerances, and the identity that ties a table to the file it came from.
//!
//! ```json
//! {"schema": "splat.population/1", "name": "zro2-20-60",
//!  "particles": 10000, "seed": 1,
//!  "flight": {"jet": "../jets/ar-h2-13000K.json"},      // a flight scene's keys (inline or a
//!                                                      // path), without the drawn ones
//!  "size": {"log_normal": {"d50_m": 40e-6, "sigma_ln": 0.3, "basis": "volume",
//!                          "min_m": 20e-6, "max_m": 60e-6}},
//!  "injection": {"offset_m": {"gaussian_2d": {"centre_m": 0.0, "std_m": 2e-3}},
//!                "velocity_m_s": "jet"},
//!  "impact": {"substrate_temperature_K": 300},          // impact settings (inline or a path)
//!  "tolerance": {"flight": 0.01, "impact": 0.1},
//!  "check": {"subsample": 3},
//!  "emulator": {"nodes_diameter": 6, "nodes_offset": 9}}   // 0: off (`emulator`)
//! ```
//! `size` is `{"log_normal": {...}}` or `{"sieve": [{"min_m", "max_m", "mass_fraction"}, ...]}`;
//! `injection.offset_m` is `{"fixed": {"offset_m"}}`, `{"uniform": {"min_m", "max_m"}}` or
//! `{"gaussian_2d": {"centre_m", "std_m"}}`; `injection.velocity_m_s` is `"jet"` (the jet's
//! injection speed) or `{"normal": {"mean_m_s", "std_m_s"}}` (`sample`). The keys a particle
//! draws (flight `diameter_m`, `offset_m`; impact `diameter_m`, `velocity_m_s`, the uniform
//! particle's temperatures) and the stages' own tolerances (set by `tolerance`) are refused.

use super::emulator::EmulatorSettings;
use super::sample::{Offset, Sampler, Size, Velocity};
use crate::run::{Failure, Scene};
use flight::error::EXIT_INPUT;
use flight::jet::Jet;
use flight::plasma::PlasmaTable;
use flight::run::{Case, Gas};
use impact::io::scene::Prepared;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const POPULATION_SCHEMA: &str = "splat.population/1";

/// Flight's `auto` tolerance when the file gives none: flight's own default.
pub const DEFAULT_FLIGHT_TOLERANCE: f64 = 0.01;
/// Impact's `auto` tolerance when the file gives none: the least of the stated bounds of the
/// closed forms that cover the jet's melted particles (`reduced::Model::error_bound`), so that
/// by default a population is answered by a closed form wherever one is trusted.
pub const DEFAULT_IMPACT_TOLERANCE: f64 = 0.25;
/// Particles of each reduced model rerun with the full solvers when the file gives no
/// `check.subsample`: three per model bound a violation of the stated bound seen on a third of
/// a model's particles at 70 % confidence, at a cost of seconds per particle.
pub const DEFAULT_CHECK_SUBSAMPLE: usize = 3;
/// Particles per solver run of the emulator's grid below which it is not offered: the grid
/// then costs more than a tenth of what running every particle with the solver would.
pub const EMULATOR_MIN_PARTICLES_PER_RUN: u64 = 10;
/// Most particles a population may hold (a table of ~200 bytes a row: 200 MB).
pub const MAX_PARTICLES: u64 = 1_000_000;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PopulationFile {
    schema: String,
    name: Option<String>,
    description: Option<String>,
    particles: u64,
    seed: u64,
    flight: serde_json::Value,
    size: Size,
    injection: Injection,
    impact: Option<serde_json::Value>,
    #[serde(default)]
    tolerance: Tolerance,
    #[serde(default)]
    check: Check,
    #[serde(default)]
    emulator: EmulatorSettings,
}

/// Where the particles enter the jet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Injection {
    pub offset_m: Offset,
    #[serde(default = "jet_velocity")]
    pub velocity_m_s: Velocity,
}

fn jet_velocity() -> Velocity {
    Velocity::Jet
}

/// The tolerance of `auto` in each stage (relative error).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    #[serde(default = "default_flight_tolerance")]
    pub flight: f64,
    #[serde(default = "default_impact_tolerance")]
    pub impact: f64,
}

fn default_flight_tolerance() -> f64 {
    DEFAULT_FLIGHT_TOLERANCE
}
fn default_impact_tolerance() -> f64 {
    DEFAULT_IMPACT_TOLERANCE
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            flight: DEFAULT_FLIGHT_TOLERANCE,
            impact: DEFAULT_IMPACT_TOLERANCE,
        }
    }
}

/// The check of the reduced models on the population (`check`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Check {
    /// Particles per reduced model rerun with the full solvers (0: no check).
    #[serde(default = "default_subsample")]
    pub subsample: usize,
}

fn default_subsample() -> usize {
    DEFAULT_CHECK_SUBSAMPLE
}

impl Default for Check {
    fn default() -> Self {
        Check {
            subsample: DEFAULT_CHECK_SUBSAMPLE,
        }
    }
}

/// A population read and checked, ready to run.
#[derive(Debug, Clone)]
pub struct Population {
    pub name: String,
    pub description: Option<String>,
    pub particles: u64,
    /// The size, path and speed distributions and the seed.
    pub sampler: Sampler,
    /// The flight particle every draw starts from (its diameter and path replaced).
    pub flight: Case,
    pub jet: Jet,
    pub plasma: PlasmaTable,
    /// The impact settings, parsed once, with `auto` at `tolerance.impact`.
    pub impact: Prepared,
    pub tolerance: Tolerance,
    pub check: Check,
    /// The thermal solver's emulator, where it is offered (`emulator`), or why not.
    pub emulator: Result<EmulatorSettings, String>,
    /// 16 hex digits: a hash of everything a row depends on (the file as read, the resolved
    /// flight inputs and impact settings, the program version). A table carries it; resuming
    /// into a table of another identity is refused.
    pub identity: String,
    /// The same of what the emulator's grid depends on: the stages' inputs but the impact
    /// tolerance, the distributions, the seed, the grid's size, the version. A population
    /// rerun at another tolerance, N or subsample reuses the grid (`OUT/emulator.json`).
    pub grid_identity: String,
}

fn bad(message: String) -> Failure {
    Failure {
        message,
        code: EXIT_INPUT,
    }
}

/// FNV-1a, 64 bits: a stable hash (the same on every platform and version, unlike std's).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Keys of a stage object (inline, or the file it names, read once) that the population sets
/// itself: each group of keys with why it is refused.
fn refuse_keys(
    stage: &serde_json::Value,
    dir: &Path,
    field: &str,
    refused: &[(&[&str], &str)],
) -> Result<(), Failure> {
    let value = match stage {
        serde_json::Value::String(p) => {
            let path = dir.join(p);
            let text = std::fs::read_to_string(&path).map_err(|e| {
                crate::run::io_failure(format!("field `{field}` = {p}: cannot read ({e})"))
            })?;
            serde_json::from_str(&text)
                .map_err(|e| bad(format!("field `{field}` = {p}: not JSON ({e})")))?
        }
        v => v.clone(),
    };
    if let Some(m) = value.as_object() {
        for (k, why) in refused
            .iter()
            .flat_map(|(keys, why)| keys.iter().map(move |k| (k, why)))
        {
            if m.contains_key(*k) {
                return Err(bad(format!(
                    "field `{field}.{k}`: not accepted in a population ({why})"
                )));
            }
        }
    }
    Ok(())
}

impl Population {
    /// Reads and checks a population file; errors name the file and the field.
    pub fn load(path: &Path) -> Result<Population, Failure> {
        let where_ = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| crate::run::io_failure(format!("{where_}: cannot read ({e})")))?;
        let value: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| bad(format!("{where_}: not JSON ({e})")))?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let default_name = path
            .file_stem()
            .map_or("population".into(), |s| s.to_string_lossy().into_owned());
        Population::from_value(value, &dir, &where_, &default_name)
    }

    /// A population from its JSON value; paths in it are relative to `dir`.
    pub fn from_value(
        value: serde_json::Value,
        dir: &Path,
        where_: &str,
        default_name: &str,
    ) -> Result<Population, Failure> {
        let f: PopulationFile =
            serde_json::from_value(value.clone()).map_err(|e| bad(format!("{where_}: {e}")))?;
        let at = |e: Failure| Failure {
            message: format!("{where_}: {}", e.message),
            code: e.code,
        };
        if f.schema != POPULATION_SCHEMA {
            return Err(bad(format!(
                "{where_}: field `schema` = \"{}\": accepted \"{POPULATION_SCHEMA}\"",
                f.schema
            )));
        }
        if !(1..=MAX_PARTICLES).contains(&f.particles) {
            return Err(bad(format!(
                "{where_}: field `particles` = {}: accepted 1 to {MAX_PARTICLES}",
                f.particles
            )));
        }
        for (field, v) in [
            ("tolerance.flight", f.tolerance.flight),
            ("tolerance.impact", f.tolerance.impact),
        ] {
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return Err(bad(format!(
                    "{where_}: field `{field}` = {v}: accepted 0 to 1"
                )));
            }
        }
        if f.check.subsample > 1000 {
            return Err(bad(format!(
                "{where_}: field `check.subsample` = {}: accepted 0 to 1000",
                f.check.subsample
            )));
        }
        refuse_keys(
            &f.flight,
            dir,
            "flight",
            &[
                (
                    &[
                        "diameter_m",
                        "offset_m",
                        "target_melted_fraction",
                        "history",
                    ],
                    "drawn per particle from `size` and `injection`, on the jet",
                ),
                (
                    &["model_tolerance", "tolerance"],
                    "set by `tolerance.flight`",
                ),
            ],
        )
        .map_err(at)?;
        let impact = f.impact.clone().unwrap_or_else(|| serde_json::json!({}));
        refuse_keys(
            &impact,
            dir,
            "impact",
            &[
                (
                    &[
                        "uniform_temperature_K",
                        "melted_fraction",
                        "core_temperature_K",
                        "diameter_m",
                        "velocity_m_s",
                    ],
                    "each particle arrives from the flight stage",
                ),
                (
                    &["model_tolerance", "tolerance"],
                    "set by `tolerance.impact`",
                ),
            ],
        )
        .map_err(at)?;
        let name = f.name.clone().unwrap_or_else(|| default_name.to_string());
        let scene = Scene::from_value(
            serde_json::json!({
                "schema": crate::run::SCENE_SCHEMA,
                "name": name,
                "flight": f.flight,
                "impact": impact,
            }),
            dir,
            where_,
            default_name,
        )?;
        let (mut case, flight_inputs) = scene.flight.expect("a population has a flight stage");
        let jet = match &case.gas {
            Gas::Jet { jet, .. } => *jet,
            Gas::History(_) => {
                return Err(bad(format!(
                    "{where_}: field `flight`: a gas history; accepted a flight scene on a jet (`jet`), whose paths the population draws"
                )))
            }
        };
        case.model_tolerance = f.tolerance.flight;
        let mut settings = scene.impact;
        settings.tolerance = f.tolerance.impact;
        // a row keeps no frames
        settings.frames = 0;
        let prepared = settings
            .prepare()
            .map_err(|e| bad(format!("{where_}: field `impact`: {e}")))?;
        let sampler = Sampler {
            size: f.size.clone(),
            offset: f.injection.offset_m.clone(),
            velocity: f.injection.velocity_m_s.clone(),
            seed: f.seed,
        };
        sampler
            .validate()
            .map_err(|e| bad(format!("{where_}: {e}")))?;
        f.emulator
            .validate()
            .map_err(|e| bad(format!("{where_}: {e}")))?;
        let emulator = if !f.emulator.is_on() {
            Err("switched off in the file (`emulator`)".to_string())
        } else if !matches!(f.injection.velocity_m_s, Velocity::Jet) {
            Err(
                "not offered: the injection speed is drawn (the grid spans size and path only)"
                    .to_string(),
            )
        } else if f.particles < EMULATOR_MIN_PARTICLES_PER_RUN * f.emulator.solver_runs() as u64 {
            Err(format!(
                "not offered: {} particles, fewer than {EMULATOR_MIN_PARTICLES_PER_RUN} per solver run of its grid ({})",
                f.particles,
                f.emulator.solver_runs()
            ))
        } else if prepared.model.is_some() || prepared.settings.isothermal {
            Err("not offered: the impact model is forced (`model`, `isothermal`)".to_string())
        } else {
            Ok(f.emulator)
        };
        // the inputs without the label naming where the file was read from, so that the same
        // file gives the same identity whatever path it is given by
        let mut flight_inputs = flight_inputs;
        if let Some(o) = flight_inputs.as_object_mut() {
            o.remove("scene");
        }
        let identity = format!(
            "{:016x}",
            fnv1a(
                serde_json::to_string(&serde_json::json!({
                    "file": value,
                    "flight": flight_inputs,
                    "impact": prepared.settings,
                    "version": env!("CARGO_PKG_VERSION"),
                    "format": super::table::TABLE_FORMAT,
                }))
                .expect("JSON")
                .as_bytes()
            )
        );
        let mut untolerated = prepared.settings.clone();
        untolerated.tolerance = 0.0;
        let grid_identity = format!(
            "{:016x}",
            fnv1a(
                serde_json::to_string(&serde_json::json!({
                    "flight": flight_inputs,
                    "impact": untolerated,
                    "size": f.size,
                    "injection": f.injection,
                    "seed": f.seed,
                    "emulator": f.emulator,
                    "version": env!("CARGO_PKG_VERSION"),
                    "format": super::emulator::GRID_FORMAT,
                }))
                .expect("JSON")
                .as_bytes()
            )
        );
        Ok(Population {
            name: scene.name,
            description: f.description,
            particles: f.particles,
            sampler,
            flight: case,
            jet,
            plasma: PlasmaTable::ar_h2(),
            impact: prepared,
            tolerance: f.tolerance,
            check: f.check,
            emulator,
            identity,
            grid_identity,
        })
    }
}
