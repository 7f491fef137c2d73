//! Flight's model choice: the lumped particle or radial conduction (`--model`), and why.
//!
//! Under `auto` one lumped run decides: it is accepted when its error bound 1.5 Bi_max (the
//! centre-to-surface lag the lumped model leaves out, module `lumped`) is within the tolerance
//! and its temperature at impact lies farther than the internal spread |q_s| R/(2k) from the
//! melting band [T_S, T_L] (so the melted fraction, 0 or 1, is the conduction model's too).
//! The lumped run stops at the first step where 1.5 Bi exceeds the tolerance: the lumped model
//! is refused from there on whatever the rest of the flight does, so the rest is not computed
//! (`biot_max` is then the Bi that stopped it, and `lumped_run_end_s` says where).

use crate::lumped::LumpedRun;
use crate::material::Material;
use serde::{Deserialize, Serialize};

/// Which heating model runs (`--model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FlightModel {
    /// The lumped particle when its error bound 1.5 Bi is within the tolerance, else
    /// conduction-1d.
    Auto,
    /// One temperature for the whole particle (`lumped`): valid for Bi ≪ 1.
    Lumped,
    /// Radial conduction with melting (`solver`): always valid.
    #[serde(rename = "conduction-1d")]
    Conduction1d,
}

impl FlightModel {
    pub fn parse(s: &str) -> Option<FlightModel> {
        match s {
            "auto" => Some(FlightModel::Auto),
            "lumped" => Some(FlightModel::Lumped),
            "conduction-1d" => Some(FlightModel::Conduction1d),
            _ => None,
        }
    }
}

/// Why a model ran: the Biot number along the run and the error bound it implies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelReason {
    pub name: String,
    pub reason: String,
    /// Largest Biot number h_s (R/3)/k met by the lumped particle along the run.
    pub biot_max: f64,
    /// 1.5 Bi_max: the centre-to-surface lag relative to the driving temperature difference
    /// that the lumped model leaves out (module `lumped`).
    pub lumped_error_bound: f64,
    /// Largest centre-to-surface difference |q_s| R/(2k) along the run (K).
    pub internal_spread_K: f64,
    /// The lumped temperature at impact is farther than the spread from the melting band
    /// [T_S, T_L], so the melted fraction (0 or 1) is the conduction model's too.
    pub melted_fraction_decided: bool,
    /// The relative tolerance the choice was made for (`--model-tolerance`).
    #[serde(alias = "tolerance")]
    pub model_tolerance: f64,
    /// Time the lumped run reached (s): the end of the flight, or under `auto` the step where
    /// its error bound first exceeded the tolerance (it stops there; Bi_max and the spread are
    /// then those up to that time).
    #[serde(default)]
    pub lumped_run_end_s: Option<f64>,
}

/// The lumped temperature at impact lies farther than the internal spread from the melting band
/// (false for a lumped run stopped before impact: it has no temperature at impact).
pub fn decided(l: &LumpedRun, m: &Material) -> bool {
    let t = l.solution.temperature_K[0];
    l.complete && (t + l.internal_spread_K < m.solidus_K || t - l.internal_spread_K > m.liquidus_K)
}

/// Whether the lumped run stands for the particle: forced, or under `auto` within `tolerance`
/// and decided.
pub fn use_lumped(
    model: FlightModel,
    lumped: Option<&LumpedRun>,
    tolerance: f64,
    m: &Material,
) -> bool {
    match (model, lumped) {
        (FlightModel::Lumped, _) => true,
        (FlightModel::Auto, Some(l)) => 1.5 * l.biot_max <= tolerance && decided(l, m),
        _ => false,
    }
}

/// The profile line's account of the choice.
pub fn reason(
    model: FlightModel,
    use_lumped: bool,
    l: &LumpedRun,
    tolerance: f64,
    m: &Material,
) -> ModelReason {
    let b = 1.5 * l.biot_max;
    let (name, reason) = match (model, use_lumped) {
            (FlightModel::Auto, true) => ("lumped", format!("auto: Bi_max = {:.3e}, error bound 1.5 Bi = {b:.2e} within the tolerance {}, and the lumped {:.0} K lies more than the internal spread {:.0} K from the melting band", l.biot_max, tolerance, l.solution.temperature_K[0], l.internal_spread_K)),
            (FlightModel::Auto, false) if b <= tolerance => ("conduction-1d", format!("auto: Bi_max = {:.3e} (error bound {b:.2e} within the tolerance {}), but the lumped {:.0} K lies within the internal spread {:.0} K of the melting band: the melted fraction needs the radial profile", l.biot_max, tolerance, l.solution.temperature_K[0], l.internal_spread_K)),
            (FlightModel::Auto, false) if !l.complete => ("conduction-1d", format!("auto: the lumped error bound 1.5 Bi = {b:.2e} (Bi = {:.3e}) exceeds the tolerance {} at t = {:.3e} s, where the lumped run stopped", l.biot_max, tolerance, l.solution.time_s)),
            (FlightModel::Auto, false) => ("conduction-1d", format!("auto: Bi_max = {:.3e}, the lumped error bound 1.5 Bi = {b:.2e} exceeds the tolerance {}", l.biot_max, tolerance)),
            (_, true) => ("lumped", format!("forced by --model lumped (Bi_max = {:.3e}: error bound {b:.2e}{})", l.biot_max, if b > 0.15 { ", outside its validity Bi < 0.1" } else { "" })),
            (_, false) => ("conduction-1d", "forced".to_string()),
        };
    ModelReason {
        name: name.into(),
        reason,
        biot_max: l.biot_max,
        lumped_error_bound: b,
        internal_spread_K: l.internal_spread_K,
        melted_fraction_decided: decided(l, m),
        model_tolerance: tolerance,
        lumped_run_end_s: Some(l.solution.time_s),
    }
}
