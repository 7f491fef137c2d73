//! The compact typed row of one particle's impact ([`Prediction`]): what a table of many
//! particles keeps of a result line (`crate::io::particle::predict`), with the splat's mean
//! thickness and its solidification time for every model.
//!
//! ```text
//! h    = (2/3) d / ξ²                                  volume over footprint (a disc of the
//!                                                      particle's volume, diameter ξ d)
//! t_es = t_solid_end of the thermal solver, or
//!      = ρ q_eff/(T_L − T_∞) (h_m/α_c + h_m²/(2k)),  h_m = a h   (`reduced::freeze_through_s`:
//!                                                      the melted part a of the volume freezes)
//! ```

use crate::io::output::{ImpactLine, ImpactOutcome, ModelReason, Status};
use crate::physics::reduced::{freeze_through_s, Freezing, Model};
use serde::{Deserialize, Serialize};

/// How a particle's impact ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Ending {
    Spread,
    LamellaSheet,
    Failed,
}

impl Ending {
    pub fn name(self) -> &'static str {
        match self {
            Ending::Spread => "spread",
            Ending::LamellaSheet => "lamella-sheet",
            Ending::Failed => "failed",
        }
    }
}

/// Where a solidification time comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolidificationSource {
    /// The thermal solver's complete solidification (`t_solid_end_s`).
    FemThermal,
    /// The quasi-steady front through the contact resistance (`reduced::freeze_through_s`).
    ContactFront,
}

impl SolidificationSource {
    pub fn name(self) -> &'static str {
        match self {
            SolidificationSource::FemThermal => "fem-thermal",
            SolidificationSource::ContactFront => "contact-front",
        }
    }
}

/// The splat's mean thickness (m): its volume (π/6) d³ over its footprint π (ξ d/2)², (2/3) d/ξ².
pub fn mean_thickness_m(diameter_m: f64, xi: f64) -> f64 {
    2.0 * diameter_m / (3.0 * xi * xi)
}

/// One particle's impact in a few numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Prediction {
    pub ending: Ending,
    pub model: Model,
    /// The model's stated relative error of ξ, and whether its range covers the particle.
    pub error_bound: f64,
    pub model_valid: bool,
    pub reynolds: f64,
    pub weber: f64,
    /// Volume fractions above the solidus and at or above the liquidus (the impact's regime).
    pub melted_fraction: f64,
    pub liquid_fraction: f64,
    pub xi: Option<f64>,
    /// (2/3) d/ξ² (m): the splat's volume over its footprint.
    pub mean_thickness_m: Option<f64>,
    /// Time to complete solidification (s), and where it comes from.
    pub t_es_s: Option<f64>,
    pub t_es_source: Option<SolidificationSource>,
    /// Whether the solver's lamella fragmented (a sheet below the rupture thickness outran
    /// the Taylor–Culick speed, `fragmentation.flagged`): a splash, whose ξ is round-off
    /// chaotic (docs/studies.md, "A powder"). False for a closed form.
    pub splashed: bool,
    /// The diagnostic of a failed run.
    pub failed: Option<String>,
}

impl Prediction {
    /// The row of a result line; `freezing` gives the closed-form solidification time where the
    /// thermal solver gave none.
    pub fn of(
        line: &ImpactLine,
        failed: Option<String>,
        choice: &ModelReason,
        freezing: &Freezing,
    ) -> Prediction {
        let regime = &choice.regime;
        let result = match &line.outcome {
            ImpactOutcome::Spread(r) => Some(r),
            ImpactOutcome::Failed(_) => None,
        };
        let ending = match result.map(|r| r.status) {
            Some(Status::Spread) => Ending::Spread,
            Some(Status::LamellaSheet) => Ending::LamellaSheet,
            None => Ending::Failed,
        };
        let xi = result.and_then(|r| r.xi);
        let mean_thickness_m = xi.map(|x| mean_thickness_m(freezing.diameter_m, x));
        let fem_t_es = result.and_then(|r| r.fem()).and_then(|f| f.t_solid_end_s);
        let (t_es_s, t_es_source) = match (fem_t_es, mean_thickness_m) {
            (Some(t), _) => (Some(t), Some(SolidificationSource::FemThermal)),
            (None, Some(h)) => (
                Some(freeze_through_s(regime.melted_fraction * h, freezing))
                    .filter(|t| t.is_finite()),
                Some(SolidificationSource::ContactFront),
            ),
            (None, None) => (None, None),
        };
        Prediction {
            ending,
            model: choice.name,
            error_bound: choice.error_bound,
            model_valid: choice.valid,
            reynolds: regime.reynolds,
            weber: regime.weber,
            melted_fraction: regime.melted_fraction,
            liquid_fraction: regime.liquid_fraction,
            xi,
            mean_thickness_m,
            t_es_source: t_es_s.and(t_es_source),
            t_es_s,
            splashed: result
                .and_then(|r| r.fem())
                .is_some_and(|f| f.fragmentation.flagged),
            failed: failed.or_else(|| line.outcome.failure().map(|f| f.failed.clone())),
        }
    }
}
