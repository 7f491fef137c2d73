//! Settings of one impact run: the `impact` flags and the same keys in a scene file
//! (`impact --scene FILE`, schema `splat.impact-scene/1`). Defaults are the paper's reference
//! conditions (Tables I and II), except the wall: no-slip (see `model::Wall`).
//!
//! Precedence: defaults < scene file < flags given on the command line. Every value is checked
//! (`Settings::validate`) and an error names the key, its flag, the value and the accepted range.
//!
//! The numerical parameters (`crate::numerics::Numerics`) are the scene's `numerics` object,
//! each field a key (`"numerics": {"courant": 0.1}`), and `--numerics KEY=VALUE` on the command
//! line; four of them are also flat keys and flags of their own (`NUMERICS_ALSO_FLAT`), each to
//! be given in one place of a layer.

use crate::numerics::Numerics;
use crate::physics::model::Wall;
use flight::error::{MAX_GAS_TEMPERATURE_K, MIN_TEMPERATURE_K};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

pub const SCENE_SCHEMA: &str = "splat.impact-scene/1";

/// All settings of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    pub schema: String,
    /// Free text (what the scene is).
    pub description: Option<String>,
    /// Uniform initial temperature (K); without it the run reads flight profiles.
    #[serde(alias = "initial_temperature_K")]
    pub uniform_temperature_K: Option<f64>,
    /// With `uniform_temperature_K`: the paper's two-layer particle (Section 4.3, Fig. 15): a
    /// molten shell of this volume fraction at `uniform_temperature_K` over a solid core …
    pub melted_fraction: Option<f64>,
    /// … at this temperature (K), below the solidus.
    pub core_temperature_K: Option<f64>,
    pub diameter_m: Option<f64>,
    pub velocity_m_s: Option<f64>,
    /// Viscosity μ(T_0) everywhere (forces the model `fem-isothermal`).
    pub isothermal: bool,
    /// `auto` (default) or a model of `crate::physics::reduced` (madejski, energy-balance, fit, decoupled,
    /// fem-isothermal, fem-thermal).
    pub model: String,
    /// Relative error of ξ `auto` may accept (default 0.01: the finite-element solver); scene
    /// key `model_tolerance` (`tolerance` is the old spelling).
    #[serde(rename = "model_tolerance", alias = "tolerance")]
    pub tolerance: f64,
    pub substrate_temperature_K: f64,
    pub alpha_c_W_m2K: f64,
    #[serde(alias = "ambient_temperature_K")]
    pub gas_temperature_K: f64,
    /// `"heat-sink"` (default: the splat loses α_c (T − T_∞)), or a conducting substrate under
    /// the contact resistance 1/α_c: `"zirconia"` (λ = 2 W/mK) or `"steel"` (18 W/mK), the
    /// paper's Fig. 11.
    pub substrate: String,
    /// `"no-slip"` or a Coulomb coefficient c_f.
    #[serde(serialize_with = "ser_wall", deserialize_with = "de_wall")]
    pub friction: Wall,
    /// The particle's material: a shipped name (`zirconia`, `alumina`) or a material file
    /// (`data/materials/NAME.json`, relative to the scene file's directory). None: a flight
    /// profile's own material, else the paper's zirconia. A `--material` that contradicts the
    /// profile's is refused.
    pub material: Option<String>,
    /// A of eq. (37) (mPa s); None: the material's.
    pub viscosity_A_mPa_s: Option<f64>,
    /// Viscosity reached at the solidus (Pa s): the top of the rise between T_L and T_S; None:
    /// the material's.
    pub solid_viscosity_Pa_s: Option<f64>,
    /// The viscosity law of the mushy band: `"paper"` (default: exponential in T from eq. (37)
    /// at the liquidus to `solid_viscosity_Pa_s` at the solidus) or `"krieger-dougherty"` (a
    /// suspension of crystals, solid fraction from the enthalpy; `model::MushyViscosity`).
    pub mushy_viscosity: String,
    /// Surface tension (N/m); None: the material's at the particle's mean initial temperature.
    pub surface_tension_N_m: Option<f64>,
    pub mesh_size_over_d: Option<f64>,
    /// The accuracy of ξ asked for: the initial mesh size and the Courant number are the
    /// cheapest pair of the work-precision table within it of the finest run
    /// (`crate::accuracy`); not with `mesh_size_over_d` or `numerics.courant` given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accuracy: Option<f64>,
    /// Remesh also when a boundary edge's midside node lies this many chords off the chord's
    /// midpoint (`Numerics::remesh_bulge`; default off).
    pub remesh_bulge: Option<f64>,
    pub max_steps: Option<usize>,
    /// Snapshots added to the result line.
    pub frames: usize,
    /// What a lamella sheet (a film thinner than the rupture thickness, `sheet::detect_sheet`)
    /// does: `"detach"` (default) cuts a free sheet off as splashed mass, reports it and goes on
    /// to the end of spreading; `"stop"` ends the run at the first sheet without ξ (status
    /// `lamella-sheet`); `"continue"` reports it and follows the film; `"stop-at-splash"` ends
    /// the run at the first free sheet without ξ, flagged as a splash.
    pub sheet: String,
    /// Numerical parameters: keys of `Numerics` and their values (JSON), over its defaults; the
    /// keys of `NUMERICS_ALSO_FLAT` here or flat, not both.
    #[serde(skip_serializing_if = "serde_json::Map::is_empty")]
    pub numerics: serde_json::Map<String, serde_json::Value>,
    /// Reference values (e.g. the paper's) passed through to the result line.
    pub reference: Option<serde_json::Value>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            schema: SCENE_SCHEMA.into(),
            description: None,
            uniform_temperature_K: None,
            melted_fraction: None,
            core_temperature_K: None,
            diameter_m: None,
            velocity_m_s: None,
            isothermal: false,
            model: "auto".into(),
            tolerance: 0.01,
            substrate_temperature_K: 1200.0,
            alpha_c_W_m2K: 1e6,
            gas_temperature_K: 1800.0,
            substrate: "heat-sink".into(),
            friction: Wall::NoSlip,
            material: None,
            viscosity_A_mPa_s: None,
            solid_viscosity_Pa_s: None,
            mushy_viscosity: "paper".into(),
            surface_tension_N_m: None,
            mesh_size_over_d: None,
            accuracy: None,
            remesh_bulge: None,
            max_steps: None,
            frames: 0,
            sheet: "detach".into(),
            numerics: serde_json::Map::new(),
            reference: None,
        }
    }
}

fn ser_wall<S: Serializer>(w: &Wall, s: S) -> Result<S::Ok, S::Error> {
    match w {
        Wall::NoSlip => s.serialize_str("no-slip"),
        Wall::Coulomb { friction } => s.serialize_f64(*friction),
    }
}

fn de_wall<'de, D: Deserializer<'de>>(d: D) -> Result<Wall, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Repr {
        Name(String),
        Coefficient(f64),
    }
    match Repr::deserialize(d)? {
        Repr::Name(s) => Wall::parse(&s),
        Repr::Coefficient(c) => Wall::parse(&c.to_string()),
    }
    .map_err(serde::de::Error::custom)
}

/// `field` (`--flag`) = v: accepted range.
fn check(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(format!(
            "field `{field}` (--{}) = {v}: accepted a finite number in [{lo:e}, {hi:e}]",
            flag(field)
        ))
    }
}

/// The substrate model named by the `substrate` key.
pub(crate) fn substrate_material(
    name: &str,
) -> Result<Option<crate::physics::substrate::SubstrateMaterial>, String> {
    use crate::physics::substrate::SubstrateMaterial;
    match name {
        "heat-sink" => Ok(None),
        "zirconia" => Ok(Some(SubstrateMaterial::zirconia())),
        "steel" => Ok(Some(SubstrateMaterial::steel())),
        _ => Err(format!(
            "field `substrate` (--substrate) = \"{name}\": accepted \"heat-sink\", \"zirconia\" or \"steel\""
        )),
    }
}

/// The command-line flag of a key: `diameter_m` → `diameter-m`.
fn flag(field: &str) -> String {
    field.replace('_', "-")
}

/// The `Numerics` keys that are also flat keys (and flags) of their own, from before the
/// `numerics` object.
pub const NUMERICS_ALSO_FLAT: [&str; 4] =
    ["mesh_size_over_d", "remesh_bulge", "max_steps", "sheet"];

/// The refusal of a setting given both flat and in `numerics`.
pub fn flat_and_nested(key: &str) -> String {
    format!(
        "fields `{key}` (--{}) and `numerics.{key}` (--numerics {key}=VALUE) are the same setting, both given: give one",
        flag(key)
    )
}

impl Settings {
    /// Reads a scene file: JSON object with the keys of `Settings` (unknown keys refused),
    /// `schema` required.
    pub fn load(path: &std::path::Path) -> Result<Settings, flight::error::Error> {
        use flight::error::Error;
        let source = path.display().to_string();
        let invalid = |message: String| Error::Parse {
            source: source.clone(),
            message,
        };
        let text = flight::scene::read_text(path)?;
        let value: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| invalid(format!("not JSON ({e})")))?;
        match value.get("schema").and_then(|s| s.as_str()) {
            Some(SCENE_SCHEMA) => {}
            other => {
                return Err(invalid(format!(
                    "field `schema` = {}: accepted \"{SCENE_SCHEMA}\"",
                    other.map_or("missing".into(), |s| format!("\"{s}\""))
                )))
            }
        }
        // (`validate` sees a flat `sheet` equal to the default as not given: here it is seen)
        if let Some(nested) = value.get("numerics").and_then(|n| n.as_object()) {
            for key in NUMERICS_ALSO_FLAT {
                if nested.contains_key(key) && value.get(key).is_some_and(|v| !v.is_null()) {
                    return Err(invalid(flat_and_nested(key)));
                }
            }
        }
        let mut s: Settings = serde_json::from_value(value).map_err(|e| invalid(e.to_string()))?;
        // a material file is found beside the scene
        if let (Some(m), Some(dir)) = (&s.material, path.parent()) {
            let beside = dir.join(m);
            if beside.exists() {
                s.material = Some(beside.display().to_string());
            }
        }
        s.validate().map_err(invalid)?;
        Ok(s)
    }

    /// Checks every value against its accepted range.
    pub fn validate(&self) -> Result<(), String> {
        substrate_material(&self.substrate)?;
        crate::physics::reduced::Model::parse(&self.model)
            .map_err(|e| format!("field `model` (--model) = {e}"))?;
        check("model_tolerance", self.tolerance, 0.0, 1.0)?;
        if let Some(t) = self.uniform_temperature_K {
            check("uniform_temperature_K", t, MIN_TEMPERATURE_K, 5000.0)?;
        }
        match (self.melted_fraction, self.core_temperature_K) {
            (None, None) => {}
            (Some(a), Some(t_core)) => {
                if self.uniform_temperature_K.is_none() {
                    return Err("fields `melted_fraction` (--melted-fraction) and `core_temperature_K` (--core-temperature-K) need `uniform_temperature_K` (--uniform-temperature-K), the shell's temperature".into());
                }
                check("melted_fraction", a, 1e-3, 1.0)?;
                check(
                    "core_temperature_K",
                    t_core,
                    MIN_TEMPERATURE_K,
                    self.material()?.solidus_K - 1.0,
                )?;
            }
            _ => {
                return Err("fields `melted_fraction` (--melted-fraction) and `core_temperature_K` (--core-temperature-K) go together".into())
            }
        }
        if let Some(d) = self.diameter_m {
            check("diameter_m", d, 1e-6, 1e-3)?;
        }
        if let Some(v) = self.velocity_m_s {
            check("velocity_m_s", v, 1.0, 2000.0)?;
        }
        check(
            "substrate_temperature_K",
            self.substrate_temperature_K,
            MIN_TEMPERATURE_K,
            3000.0,
        )?;
        check("alpha_c_W_m2K", self.alpha_c_W_m2K, 0.0, 1e9)?;
        check(
            "gas_temperature_K",
            self.gas_temperature_K,
            MIN_TEMPERATURE_K,
            MAX_GAS_TEMPERATURE_K,
        )?;
        self.material()?
            .melt_or_paper()
            .map_err(|e| format!("field `material` (--material): {e}"))?;
        if let Some(a) = self.viscosity_A_mPa_s {
            check("viscosity_A_mPa_s", a, 1e-3, 1e3)?;
        }
        if let Some(mu) = self.solid_viscosity_Pa_s {
            check("solid_viscosity_Pa_s", mu, 1e-2, 1e6)?;
        }
        crate::physics::model::MushyViscosity::parse(&self.mushy_viscosity)
            .map_err(|e| format!("field `mushy_viscosity` (--mushy-viscosity) = {e}"))?;
        if let Some(sigma) = self.surface_tension_N_m {
            check("surface_tension_N_m", sigma, 0.0, 10.0)?;
        }
        check("frames", self.frames as f64, 0.0, 1e4)?;
        crate::numerics::SheetAction::parse(&self.sheet)
            .map_err(|e| format!("field `sheet` (--sheet) = {e}"))?;
        // the numerics, each range in `Numerics::keys`, named as given: flat or nested
        self.numerics_given()?.validate_as(&|key| {
            if self.flat_given(key) {
                format!("field `{key}` (--{})", flag(key))
            } else {
                format!("field `numerics.{key}` (--numerics {key}=VALUE)")
            }
        })
    }

    /// Whether a key of `NUMERICS_ALSO_FLAT` is given flat (a `sheet` at its default counts as
    /// not given: a scene file's explicit one is caught by `load`).
    fn flat_given(&self, key: &str) -> bool {
        match key {
            "mesh_size_over_d" => self.mesh_size_over_d.is_some(),
            "remesh_bulge" => self.remesh_bulge.is_some(),
            "max_steps" => self.max_steps.is_some(),
            "sheet" => self.sheet != Settings::default().sheet,
            _ => false,
        }
    }

    /// The numerics of the `numerics` object and the flat keys over the defaults: each key
    /// known, of its type, and given in one place.
    fn numerics_given(&self) -> Result<Numerics, String> {
        use serde_json::{Map, Value};
        let keys = Numerics::default().keys();
        let known: Vec<&str> = keys.iter().map(|(k, _)| *k).collect();
        for (key, value) in &self.numerics {
            let Some((_, setting)) = keys.iter().find(|(k, _)| k == key) else {
                return Err(format!(
                    "field `numerics.{key}` (--numerics {key}=VALUE): not a numerical parameter; accepted {}",
                    known.join(", ")
                ));
            };
            if self.flat_given(key) {
                return Err(flat_and_nested(key));
            }
            let alone = Map::from_iter([(key.clone(), value.clone())]);
            // of the wrong type (a string "NaN" among them): the range says what is accepted
            serde_json::from_value::<Numerics>(Value::Object(alone)).map_err(|_| {
                format!(
                    "field `numerics.{key}` (--numerics {key}=VALUE) = {value}: accepted {}",
                    setting.accepted_text()
                )
            })?;
        }
        let mut num: Numerics = serde_json::from_value(Value::Object(self.numerics.clone()))
            .map_err(|e| format!("field `numerics`: {e}"))?;
        if let Some(h) = self.mesh_size_over_d {
            num.mesh_size_over_d = h;
        }
        if let Some(b) = self.remesh_bulge {
            num.remesh_bulge = Some(b);
        }
        if let Some(n) = self.max_steps {
            num.max_steps = n;
        }
        if !self.numerics.contains_key("sheet") {
            num.sheet = crate::numerics::SheetAction::parse(&self.sheet)
                .map_err(|e| format!("field `sheet` (--sheet) = {e}"))?;
        }
        if let Some(rel) = self.accuracy {
            for key in ["mesh_size_over_d", "courant"] {
                if self.numerics.contains_key(key) || self.flat_given(key) {
                    return Err(format!(
                        "field `accuracy` (--accuracy) sets `{key}`, which is given too: give one"
                    ));
                }
            }
            let choice = crate::accuracy::choose(&crate::accuracy::table(), rel)?;
            num.mesh_size_over_d = choice.mesh_size_over_d;
            num.courant = choice.courant;
        }
        Ok(num)
    }

    /// Command-line `--numerics` values over these settings: each replaces the value of its
    /// key, in `numerics` or flat.
    pub fn override_numerics(&mut self, given: serde_json::Map<String, serde_json::Value>) {
        for (key, value) in given {
            if key == "mesh_size_over_d" || key == "courant" {
                self.accuracy = None;
            }
            match key.as_str() {
                "mesh_size_over_d" => self.mesh_size_over_d = None,
                "remesh_bulge" => self.remesh_bulge = None,
                "max_steps" => self.max_steps = None,
                "sheet" => self.sheet = Settings::default().sheet,
                _ => {}
            }
            self.numerics.insert(key, value);
        }
    }

    /// The `material` key's material (a file or a shipped name, `flight::Material::load`), or
    /// the paper's zirconia.
    pub fn material(&self) -> Result<flight::Material, String> {
        match &self.material {
            None => Ok(flight::Material::zirconia()),
            Some(m) => flight::Material::load(m, std::path::Path::new(""))
                .map_err(|e| format!("field `material` (--material) = \"{m}\": {e}")),
        }
    }

    /// The run's numerics: the defaults, overridden by the `numerics` object and the flat keys.
    pub fn numerics(&self) -> Numerics {
        self.numerics_given().expect("validated")
    }

    /// These settings checked and parsed once ([`Prepared`]): the material read, the model,
    /// the mushy law and the substrate parsed, the numerics resolved. Every run of a particle
    /// takes a `Prepared`, so a population of particles reads nothing twice.
    pub fn prepare(&self) -> Result<Prepared, String> {
        self.validate()?;
        Ok(Prepared {
            material: self.material()?,
            model: crate::physics::reduced::Model::parse(&self.model)
                .map_err(|e| format!("field `model` (--model) = {e}"))?,
            mushy_viscosity: crate::physics::model::MushyViscosity::parse(&self.mushy_viscosity)
                .map_err(|e| format!("field `mushy_viscosity` (--mushy-viscosity) = {e}"))?,
            substrate: substrate_material(&self.substrate)?,
            numerics: self.numerics_given()?,
            settings: self.clone(),
        })
    }
}

/// Settings checked and parsed ([`Settings::prepare`]): what a run reads of them, typed. The
/// strings of `settings` are not parsed again; `settings` is kept for the provenance.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    pub settings: Settings,
    /// The `material` key's material, or the paper's zirconia.
    pub material: flight::Material,
    /// The forced model, or None for `auto`.
    pub model: Option<crate::physics::reduced::Model>,
    pub mushy_viscosity: crate::physics::model::MushyViscosity,
    /// A conducting substrate, or None for the heat sink.
    pub substrate: Option<crate::physics::substrate::SubstrateMaterial>,
    pub numerics: Numerics,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_reads_as_name_or_coefficient_and_round_trips() {
        let s: Settings =
            serde_json::from_str(r#"{"schema": "splat.impact-scene/1", "friction": 0.2}"#).unwrap();
        assert_eq!(s.friction, Wall::Coulomb { friction: 0.2 });
        let s: Settings = serde_json::from_str(r#"{"friction": "no-slip"}"#).unwrap();
        assert_eq!(s.friction, Wall::NoSlip);
        let back: Settings = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
        assert!(serde_json::from_str::<Settings>(r#"{"friction": "sticky"}"#).is_err());
        assert!(serde_json::from_str::<Settings>(r#"{"frictoin": 0.2}"#).is_err());
    }

    /// Without a `numerics` object a run's numerics are the defaults with the flat keys, as
    /// before the object: the same result lines.
    #[test]
    fn flat_keys_alone_give_the_defaults_with_those_keys() {
        assert_eq!(Settings::default().numerics(), Numerics::default());
        let flat = Settings {
            mesh_size_over_d: Some(1.0 / 16.0),
            remesh_bulge: Some(2.0),
            max_steps: Some(30),
            sheet: "stop".into(),
            ..Settings::default()
        };
        assert_eq!(
            flat.numerics(),
            Numerics {
                mesh_size_over_d: 1.0 / 16.0,
                remesh_bulge: Some(2.0),
                max_steps: 30,
                sheet: crate::numerics::SheetAction::Stop,
                ..Numerics::default()
            }
        );
    }

    #[test]
    fn out_of_range_values_name_the_key_and_the_flag() {
        let s = Settings {
            diameter_m: Some(-2e-5),
            ..Settings::default()
        };
        let e = s.validate().unwrap_err();
        assert!(
            e.contains("`diameter_m`") && e.contains("--diameter-m"),
            "{e}"
        );
    }

    /// `accuracy` sets the mesh and the step to the table's choice; given with either of them
    /// in the same scene, or below the table's floor, it is refused naming the field.
    #[test]
    fn accuracy_sets_the_mesh_and_the_step_and_refuses_either_given_too() {
        let scene = |text: &str| serde_json::from_str::<Settings>(text).unwrap();
        let s = scene(r#"{"accuracy": 1e-3}"#);
        let num = s.numerics();
        let choice = crate::accuracy::choose(&crate::accuracy::table(), 1e-3).unwrap();
        assert_eq!(num.mesh_size_over_d, choice.mesh_size_over_d);
        assert_eq!(num.courant, choice.courant);
        assert_eq!(
            Numerics {
                mesh_size_over_d: Numerics::default().mesh_size_over_d,
                courant: Numerics::default().courant,
                ..num
            },
            Numerics::default(),
            "nothing but the mesh and the step moves"
        );
        for both in [
            r#"{"accuracy": 1e-3, "mesh_size_over_d": 0.05}"#,
            r#"{"accuracy": 1e-3, "numerics": {"courant": 0.2}}"#,
            r#"{"accuracy": 1e-3, "numerics": {"mesh_size_over_d": 0.05}}"#,
        ] {
            let e = scene(both).validate().unwrap_err();
            assert!(
                e.contains("field `accuracy`") && e.contains("give one"),
                "{both}: {e}"
            );
        }
        let e = scene(r#"{"accuracy": 1e-5}"#).validate().unwrap_err();
        assert!(
            e.contains("field `accuracy` (--accuracy) = 0.00001") && e.contains("accepted"),
            "{e}"
        );
        // a later layer's mesh or step replaces the accuracy (`override_numerics`)
        let mut s = scene(r#"{"accuracy": 1e-3}"#);
        s.override_numerics(serde_json::Map::from_iter([("courant".into(), 0.2.into())]));
        assert_eq!(s.accuracy, None);
        assert_eq!(s.numerics().courant, 0.2);
    }
}
