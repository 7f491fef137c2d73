//! The profile line handed from `flight` to `impact` (schema `splat.flight-profile/1`).
//!
//! One JSON object per particle, one line each. Everything `impact` needs travels with it: the
//! material, diameter, impact velocity, node radii with temperature and liquid fraction, and the
//! melted fraction under the paper's definition (volume above the solidus) beside the
//! liquid-fraction-weighted one.

use crate::material::Material;
use crate::solver::{HeatBudget, Stats};
use serde::{Deserialize, Serialize};

/// Schema name and version of a profile line.
pub const PROFILE_SCHEMA: &str = "splat.flight-profile/1";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    pub schema: String,
    pub diameter_m: f64,
    /// Time at the end of the run (impact for a jet, last history time otherwise) (s).
    pub time_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impact_velocity_m_s: Option<f64>,
    pub radius_m: Vec<f64>,
    pub temperature_K: Vec<f64>,
    pub liquid_fraction: Vec<f64>,
    /// Volume fraction above the solidus (the paper's "melted"), 0..1.
    pub melted_fraction: f64,
    /// Liquid-fraction-weighted volume fraction (latent heat taken up), 0..1.
    pub liquid_volume_fraction: f64,
    pub mean_temperature_K: f64,
    pub surface_temperature_K: f64,
    pub max_surface_temperature_K: f64,
    /// Mass lost by evaporation / initial mass.
    pub evaporated_mass_fraction: f64,
    pub energy_balance_rel_error: f64,
    pub heat_budget_J: HeatBudget,
    pub method: String,
    /// The model that produced the profile (`conduction-1d`).
    pub model: String,
    pub material: Material,
    pub stats: Stats,
    pub provenance: Provenance,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    pub program: String,
    pub version: String,
    /// The command line, when run from the binary.
    pub command: Vec<String>,
    /// The resolved inputs of the run (scene, jet, settings).
    pub inputs: serde_json::Value,
}

impl Profile {
    pub fn to_json_line(&self) -> String {
        serde_json::to_string(self).expect("profile serialises")
    }
}
