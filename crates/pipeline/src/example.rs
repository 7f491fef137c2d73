//! `pipeline example scene|sweep|population`: a runnable example file on stdout and what each of its keys
//! means on stderr, so that `pipeline example scene > my-scene.json` starts a new scene.

/// An example scene (`splat.scene/1`): the 7 mm flight particle through impact.
pub const SCENE: &str = r#"{
  "schema": "splat.scene/1",
  "name": "my-scene",
  "description": "40 µm zirconia 7 mm off the axis of the 13,000 K jet, through impact",
  "flight": {
    "description": "40 µm zirconia, 7 mm off the axis of the shipped 13,000 K jet",
    "diameter_m": 4e-05,
    "offset_m": 0.007
  },
  "impact": {
    "mushy_viscosity": "krieger-dougherty",
    "friction": "no-slip",
    "mesh_size_over_d": 0.041666666666666664
  },
  "frames": 20,
  "reference": { "xi": 2.7, "source": "Bertagnolli et al. 1997, Table IV" }
}"#;

/// What each key of a scene means.
pub const SCENE_KEYS: &str = "\
splat.scene/1 keys (pipeline run SCENE --out DIR):
  schema       \"splat.scene/1\" (required)
  name         the scene's name: file and series names [default the file's stem]
  description  free text, kept in summary.json
  flight       one particle's flight: an object with the keys of a flight scene
               (splat.flight-scene/1; `flight --help` lists them; without `jet` or
               `history`, the shipped 13,000 K jet; \"scene\": PATH starts from that flight
               scene file), or the path of a flight scene; one diameter, one offset. Without
               it the particle is uniform: give impact.uniform_temperature_K
  impact       the impact settings: an object with the keys of `impact --scene` (`impact
               --help`: every flag with underscores; \"scene\": PATH starts from that impact
               scene), or the path of an impact scene (splat.impact-scene/1)
  frames       snapshots for the VTK series and charts [default 40]; see impact --frames
  reference    any JSON (the paper's values), copied to summary.json and the table
Paths are relative to the scene file; unknown keys are refused (exit code 2).";

/// An example sweep (`splat.sweep/1`): a grid of speeds and diameters over a base scene.
pub const SWEEP: &str = r#"{
  "schema": "splat.sweep/1",
  "name": "my-sweep",
  "base": {
    "schema": "splat.scene/1",
    "name": "vd",
    "impact": { "uniform_temperature_K": 3400, "isothermal": true },
    "frames": 10
  },
  "grid": {
    "impact.diameter_m": [2e-05, 4e-05],
    "impact.velocity_m_s": [120, 180]
  }
}"#;

/// What each key of a sweep means.
pub const SWEEP_KEYS: &str = "\
splat.sweep/1 keys (pipeline sweep FILE --out OUT):
  schema   \"splat.sweep/1\" (required)
  name     the sweep's name [default the file's stem]
  description free text: what the sweep studies
  scenes   scene files (paths relative to this file) or inline scene objects, run as they are
  base     a scene object the grid varies
  grid     dotted keys of the base scene, each with a list of values: their Cartesian
           product runs as BASE-0000, BASE-0001, ... (keys in alphabetical order, the last
           varying fastest)
Each scene runs into OUT/NAME/ (skipped if its summary.json exists: a sweep resumes) and
prints one JSON line; --shard i/N runs the scenes k with k mod N = i.";

/// An example population (`splat.population/1`): the shipped 20-60 µm zirconia powder.
pub const POPULATION: &str = include_str!("../../../data/populations/zro2-20-60um.json");

/// What each key of a population means.
pub const POPULATION_KEYS: &str = "\
splat.population/1 keys (pipeline population FILE --out OUT):
  schema       \"splat.population/1\" (required)
  name         the population's name [default the file's stem]
  description  free text
  particles    N, 1 to 1000000 (required)
  seed         the random seed: particle k is drawn from (seed, k) alone (required)
  flight       the flight stage: an object with the keys of a flight scene (splat.flight-scene/1;
               `flight --help`), or its path; without `jet`, the shipped 13,000 K jet. Not
               accepted: diameter_m, offset_m, target_melted_fraction, history (drawn per
               particle), model_tolerance (see tolerance)
  size         {\"log_normal\": {\"d50_m\", \"sigma_ln\" (of ln d), \"basis\": \"number\"|\"volume\",
               \"min_m\", \"max_m\" (the cut)}} or {\"sieve\": [{\"min_m\", \"max_m\", \"mass_fraction\"}, ...]}
  injection    {\"offset_m\": {\"fixed\": {\"offset_m\"}} | {\"uniform\": {\"min_m\", \"max_m\"}} |
               {\"gaussian_2d\": {\"centre_m\", \"std_m\"}} (paths spread as a 2D normal about a point
               off the axis), \"velocity_m_s\": \"jet\" | {\"normal\": {\"mean_m_s\", \"std_m_s\"}}}
  impact       the impact settings: an object with the keys of `impact --scene`, or its path.
               Not accepted: uniform_temperature_K, melted_fraction, core_temperature_K,
               diameter_m, velocity_m_s (from flight), model_tolerance (see tolerance)
  tolerance    {\"flight\": 0.01, \"impact\": 0.25}: the relative error `auto` may accept in each
               stage [these defaults]
  check        {\"subsample\": 3}: particles of each reduced model rerun with the full solvers
               [default 3; 0: no check]
  emulator     {\"nodes_diameter\": 6, \"nodes_offset\": 9}: the thermal solver run on this grid over
               the draws (ln d x path offset) and interpolated where its measured error is within
               the impact tolerance [these defaults; 0: off; offered from 10 particles per grid run]
Paths are relative to the file; unknown keys are refused (exit code 2). Rows go to
OUT/particles.csv as particles finish; rerunning the same command goes on where it stopped;
--shard i/N runs the particles k with k mod N = i.";

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn root() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
    }

    /// A grid may vary the flight stage of a base scene whose `flight` is a file: the file
    /// becomes `{"scene": PATH}` and the grid's keys override it (each particle keeps the
    /// file's jet and offset).
    #[test]
    fn a_sweep_grid_varies_the_flight_diameter_of_a_scene_file() {
        let dir = std::env::temp_dir().join(format!("pipeline-flight-grid-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let flight_scene = root().join("data/scenes/flight-offset-7mm.json");
        let sweep = serde_json::json!({
            "schema": "splat.sweep/1",
            "base": {
                "schema": "splat.scene/1", "name": "d",
                "flight": flight_scene.to_str().unwrap(), "impact": {"isothermal": true}
            },
            "grid": {"flight.diameter_m": [2e-5, 3e-5]}
        });
        let path = dir.join("sweep.json");
        std::fs::write(&path, sweep.to_string()).unwrap();
        let scenes = crate::sweep::load(&path).unwrap_or_else(|e| panic!("{}", e.message));
        let d: Vec<f64> = scenes
            .iter()
            .map(|(s, _)| s.flight.as_ref().unwrap().0.diameter_m)
            .collect();
        assert_eq!(d, [2e-5, 3e-5]);
        for (s, _) in &scenes {
            match &s.flight.as_ref().unwrap().0.gas {
                flight::run::Gas::Jet { offset_m, .. } => assert_eq!(*offset_m, 0.007),
                _ => panic!("the file's jet is kept"),
            }
        }
    }

    /// The printed examples are valid wherever they are written: they load as a scene and as
    /// a sweep from a directory outside the repository (they name no file), and every key
    /// they use is documented.
    #[test]
    fn the_examples_load_anywhere_and_their_keys_are_documented() {
        let dir = std::env::temp_dir().join(format!("pipeline-example-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let value: serde_json::Value = serde_json::from_str(SCENE).unwrap();
        let scene = crate::run::Scene::from_value(value.clone(), &dir, "example", "example")
            .unwrap_or_else(|e| panic!("{}", e.message));
        assert_eq!(scene.name, "my-scene");
        let (case, _) = scene
            .flight
            .as_ref()
            .expect("the example flies its particle");
        assert_eq!(case.diameter_m, 40e-6);
        for key in value.as_object().unwrap().keys() {
            assert!(
                SCENE_KEYS.contains(&format!("  {key} ")),
                "{key} undocumented"
            );
        }
        let sweep = dir.join("sweep.json");
        std::fs::write(&sweep, SWEEP).unwrap();
        let loaded = crate::sweep::load(&sweep);
        let scenes = loaded.unwrap_or_else(|e| panic!("{}", e.message));
        assert_eq!(scenes.len(), 4);
        let value: serde_json::Value = serde_json::from_str(SWEEP).unwrap();
        for key in value.as_object().unwrap().keys() {
            assert!(
                SWEEP_KEYS.contains(&format!("  {key} ")),
                "{key} undocumented"
            );
        }
        let population = dir.join("population.json");
        std::fs::write(&population, POPULATION).unwrap();
        let pop = crate::population::Population::load(&population)
            .unwrap_or_else(|e| panic!("{}", e.message));
        assert_eq!(pop.particles, 10_000);
        let value: serde_json::Value = serde_json::from_str(POPULATION).unwrap();
        for key in value.as_object().unwrap().keys() {
            assert!(
                POPULATION_KEYS.contains(&format!("  {key} ")),
                "{key} undocumented"
            );
        }
    }
}
