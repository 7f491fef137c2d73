//! The typed result of one impact: the line (schema `splat.impact-result/1`) the `impact`
//! binary prints, and what the pipeline keeps in-process, the same structs without a print and
//! a parse between them.
//!
//! A line is an [`ImpactLine`]: the [`ImpactOutcome`] (a spread [`ImpactResult`], or an
//! [`ImpactFailure`] with the last good state) and the [`Frame`]s that go with it. A result
//! holds what every model reports, and [`Details`] what only the finite-element solver
//! ([`FemDetails`]) or a closed-form model ([`ReducedDetails`]) does. The keys are those of the
//! README's "Result line"; the test `result_schema_is_stable` holds them to a snapshot.

use crate::io::record::Frame;
use crate::io::scene::Settings;
use crate::numerics::Numerics;
use crate::physics::model::{Decoupled, MushyViscosity, Physics};
use crate::physics::reduced::{EnergyBalance, Model, Regime};
use crate::physics::substrate::SubstrateMaterial;
use crate::remesh::shape::{CoreShape, Fragmentation};
use crate::run::outcome::RunStats;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Schema of a result line.
pub const RESULT_SCHEMA: &str = "splat.impact-result/1";

/// One output line of `impact`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImpactLine {
    #[serde(flatten)]
    pub outcome: ImpactOutcome,
    /// The snapshots (`--frames N`).
    #[serde(default, skip_serializing_if = "Frames::is_absent")]
    pub frames: Frames,
    /// A failed run's last good state (the frames stop before it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_good_state: Option<Frame>,
}

impl ImpactLine {
    /// The frames of the line, for a failed run followed by its last good state.
    pub fn all_frames(&self) -> Vec<&Frame> {
        let mut v: Vec<&Frame> = self.frames.list().iter().collect();
        v.extend(&self.last_good_state);
        v
    }
}

impl ImpactLine {
    /// What a reader of the line must be told besides it (the binary writes each on stderr):
    /// a model outside its stated range (`model_reason.valid` false), then each of the run's
    /// `warnings`, one short line each. None for a clean line (and for a failed run, whose
    /// diagnostic is its own).
    pub fn notices(&self) -> Vec<String> {
        let Some(r) = self.outcome.result() else {
            return vec![];
        };
        let mut out = vec![];
        if !r.model_reason.valid {
            out.push(format!(
                "model {} is not valid for this particle: {}",
                r.model.name(),
                r.model_reason.reason
            ));
        }
        if let Some(f) = r.fem() {
            out.extend(f.stats.warnings.iter().map(|w| format!("warning: {w}")));
        }
        out
    }
}

impl ImpactLine {
    /// The result in a few lines for a person (the binary writes it on stderr when that is a
    /// terminal; the JSON line on stdout is unchanged): ξ and the splat, the times, the model,
    /// the budgets and the count of warnings; for a failed run, its diagnostic.
    pub fn summary(&self) -> String {
        let us = |s: Option<f64>| s.map_or("-".to_string(), |s| format!("{:.3} µs", s * 1e6));
        let r = match &self.outcome {
            ImpactOutcome::Failed(f) => {
                return format!("failed at t = {}: {}", us(f.last_good_t_s), f.failed)
            }
            ImpactOutcome::Spread(r) => r,
        };
        let xi =
            r.xi.map_or("- (stopped by a sheet)".to_string(), |x| format!("{x:.3}"));
        let mut lines = vec![format!(
            "ξ = {xi}: {:.1} µm at {:.0} m/s, Re {:.0}, melted {} at impact; model {}{}",
            r.diameter_m * 1e6,
            r.velocity_m_s,
            r.reynolds,
            r.melted_fraction_initial
                .map_or("-".to_string(), |m| format!("{m:.3}")),
            r.model.name(),
            if r.model_reason.valid {
                ""
            } else {
                " (outside its range)"
            }
        )];
        if let Some(f) = r.fem() {
            lines.push(format!(
                "ξ_bulk {}, spread in {}, solid after {}; {} steps, {} remeshes",
                f.xi_bulk.map_or("-".to_string(), |x| format!("{x:.3}")),
                us(f.t_spread_s),
                us(f.t_solid_end_s),
                f.stats.steps,
                f.stats.remeshes
            ));
            lines.push(format!(
                "heat budget closes to {}, volume to {:.1e}; {} warning(s)",
                f.stats
                    .heat_budget_closure_rel_error
                    .map_or("- (isothermal)".to_string(), |e| format!("{e:.1e}")),
                f.stats.volume_rel_error,
                f.stats.warnings.len()
            ));
        }
        lines.join("\n")
    }
}

/// The line as the binary prints it: one JSON document.
impl std::fmt::Display for ImpactLine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let text = serde_json::to_string(self).map_err(|_| std::fmt::Error)?;
        f.write_str(&text)
    }
}

/// The snapshots of a line: a finite-element run's list, or null when none were asked for;
/// a closed-form model and an initial-mesh failure have no key at all.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum Frames {
    #[default]
    Absent,
    NotAsked,
    List(Vec<Frame>),
}

impl Frames {
    fn is_absent(&self) -> bool {
        matches!(self, Frames::Absent)
    }

    /// The frames (none for `Absent` and `NotAsked`).
    pub fn list(&self) -> &[Frame] {
        match self {
            Frames::List(v) => v,
            _ => &[],
        }
    }
}

impl Serialize for Frames {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Frames::List(v) => v.serialize(s),
            _ => s.serialize_none(),
        }
    }
}

impl<'de> Deserialize<'de> for Frames {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Frames, D::Error> {
        Ok(match Option::<Vec<Frame>>::deserialize(d)? {
            Some(v) => Frames::List(v),
            None => Frames::NotAsked,
        })
    }
}

/// A run's outcome: spread (the splat), or failed (why, and where it stopped).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
// the failure is the rare variant and the larger one: boxing it would cost every spread
// result nothing and every failure an allocation, for a type built once a run
#[allow(clippy::large_enum_variant)]
pub enum ImpactOutcome {
    Failed(ImpactFailure),
    Spread(Box<ImpactResult>),
}

impl ImpactOutcome {
    pub fn result(&self) -> Option<&ImpactResult> {
        match self {
            ImpactOutcome::Spread(r) => Some(r),
            ImpactOutcome::Failed(_) => None,
        }
    }

    pub fn failure(&self) -> Option<&ImpactFailure> {
        match self {
            ImpactOutcome::Failed(f) => Some(f),
            ImpactOutcome::Spread(_) => None,
        }
    }

    pub fn schema(&self) -> &str {
        match self {
            ImpactOutcome::Spread(r) => &r.schema,
            ImpactOutcome::Failed(f) => &f.schema,
        }
    }
}

/// How a run that spread ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Spreading ended (ξ is its final extent).
    Spread,
    /// A lamella sheet stopped the run before spreading ended (no ξ).
    LamellaSheet,
}

/// What every model reports of a particle that spread.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImpactResult {
    pub schema: String,
    pub status: Status,
    pub model: Model,
    /// Why this model, and whether its range covers the particle.
    pub model_reason: ModelReason,
    /// Flattening ratio 2 r_max/d at the end of spreading (null when a sheet stopped the run).
    pub xi: Option<f64>,
    pub diameter_m: f64,
    pub velocity_m_s: f64,
    /// ρ V d / μ with the melt's viscosity: `model_reason.regime` names μ and its temperature.
    pub reynolds: f64,
    /// Volume fraction above the solidus at impact.
    pub melted_fraction_initial: Option<f64>,
    pub mushy_viscosity: MushyLaw,
    pub wall_s: f64,
    pub provenance: Provenance,
    /// The scene's reference values, passed through.
    pub reference: Option<serde_json::Value>,
    #[serde(flatten)]
    pub details: Details,
}

impl ImpactResult {
    /// The finite-element run's details (None for a closed-form model).
    pub fn fem(&self) -> Option<&FemDetails> {
        match &self.details {
            Details::FiniteElement(f) => Some(f),
            Details::Reduced(_) => None,
        }
    }
}

/// The model-specific part of a result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Details {
    FiniteElement(Box<FemDetails>),
    Reduced(ReducedDetails),
}

/// A closed-form model's extra numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReducedDetails {
    pub weber: f64,
    /// The energy balance's layer and time (that model only).
    pub energy_balance: Option<EnergyBalance>,
}

/// The model choice as the line reports it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelReason {
    pub name: Model,
    pub reason: String,
    /// Whether the model's stated range covers the particle.
    pub valid: bool,
    /// The model's known relative error of ξ.
    pub error_bound: f64,
    pub regime: Regime,
}

/// The mushy-viscosity law the run used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MushyLaw {
    pub law: String,
    pub parameters: MushyViscosity,
    pub source: String,
}

impl MushyLaw {
    pub fn of(m: MushyViscosity) -> MushyLaw {
        MushyLaw {
            law: m.name().into(),
            parameters: m,
            source: m.source().into(),
        }
    }
}

/// Where a line came from: the program, the command and the particle, and what the run used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    pub program: String,
    pub version: String,
    pub command: Vec<String>,
    pub input: Source,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settings: Option<Settings>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub physics: Option<Physics>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub numerics: Option<Numerics>,
}

/// Where a particle came from, as the result's provenance records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Source {
    Uniform {
        uniform_temperature_K: f64,
    },
    TwoLayer {
        two_layer: TwoLayer,
    },
    /// A flight profile: which input, its melted fraction and its diameter in flight (m).
    Profile {
        profile: String,
        melted_fraction: f64,
        diameter_in_flight_m: f64,
    },
}

/// The two-layer particle's parameters (`Particle::two_layer`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TwoLayer {
    pub shell_temperature_K: f64,
    pub melted_fraction: f64,
    pub core_temperature_K: f64,
}

/// The finite-element run's report: the splat's measures and times, and the run's own
/// [`RunStats`] (flattened: its keys sit beside these).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FemDetails {
    /// 2 r/d of the outermost substrate contact at the end of spreading.
    pub xi_contact: Option<f64>,
    /// 99 %-volume cylinder diameter over d (`shape::bulk_spreading`).
    pub xi_bulk: Option<f64>,
    /// End of spreading t_s (s).
    pub t_spread_s: Option<f64>,
    /// [t (s), ξ], at most ~200 points.
    pub xi_history: Vec<[f64; 2]>,
    /// Eq. (40) on the run's melted fraction (thermal runs).
    pub decoupled_model: Option<Decoupled>,
    pub substrate: SubstrateReport,
    /// Area-weighted mean free-surface temperature, [t (s), T (K)], at most ~200 points.
    pub surface_temperature_history: Option<Vec<[f64; 2]>>,
    pub unmelted_core: Option<CoreShape>,
    pub fragmentation: Fragmentation,
    pub t_solid_start_s: Option<f64>,
    pub t_first_node_solid_s: Option<f64>,
    pub t_solid_end_s: Option<f64>,
    pub solidification_unfinished: Option<String>,
    pub heat_only_steps: Option<usize>,
    pub elements: usize,
    pub initial_elements: usize,
    /// How the frames were picked (`frames::SPACING`), when there are frames.
    pub frames_spacing: Option<String>,
    #[serde(flatten)]
    pub stats: RunStats,
}

/// The substrate model, and for a conducting substrate its ledger (J).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubstrateReport {
    /// `heat-sink`, `zirconia` or `steel`.
    pub model: String,
    #[serde(flatten)]
    pub conducting: Option<ConductingSubstrate>,
}

/// The heat a conducting substrate took (J).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ConductingSubstrate {
    pub material: SubstrateMaterial,
    pub received_J: f64,
    pub content_J: f64,
    pub lost_through_bottom_J: f64,
}

/// A run that could not continue: why, and the state it reached.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImpactFailure {
    pub schema: String,
    /// The diagnostic.
    pub failed: String,
    /// Time of the last good state (s; none when the initial mesh failed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_good_t_s: Option<f64>,
    /// ξ of the last good state.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xi_at_failure: Option<f64>,
    pub provenance: Provenance,
    #[serde(default)]
    pub reference: Option<serde_json::Value>,
}
