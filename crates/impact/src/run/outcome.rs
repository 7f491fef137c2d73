//! What a run gives back: the [`Outcome`] of a run that ended (the splat, its histories and
//! its [`RunStats`]), the [`Failure`] of one that could not continue (why, and the last good
//! state), and the [`Progress`] told after every step. `RunStats` is the run's report of
//! itself; the result line carries it unchanged (`io::output::FemDetails` flattens it), so a
//! new diagnostic is one field here.

use crate::droplet::Droplet;
use crate::physics::budget::{EnergyBudget, HeatBudget};
use crate::remesh::sheet::{Sheet, Splash};
use serde::{Deserialize, Serialize};

/// Why a run stopped without finishing.
#[derive(Debug, Clone)]
pub struct Failure {
    pub message: String,
    pub last_good: Box<Droplet>,
    /// The snapshots taken before the failure (when frames were asked for).
    pub frames: Vec<Droplet>,
}

/// Result of a whole impact.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub droplet: Droplet,
    pub xi: f64,
    pub xi_contact: f64,
    /// Diameter of the cylinder holding 99 % of the volume over d, at the end of spreading
    /// (`shape::bulk_spreading`): the measure that converges for stiff particles.
    pub xi_bulk: f64,
    pub t_spread_s: f64,
    pub xi_history: Vec<[f64; 2]>,
    /// Kinetic energy (J) at the start of every iteration of the spreading loop, [t (s), E_k]:
    /// after each accepted step and each remesh.
    pub kinetic_history: Vec<[f64; 2]>,
    pub volume_initial_m3: f64,
    pub frames: Vec<Droplet>,
    /// The run ended at a sheet it could not cut off (`Stop`, or an attached film under
    /// `Detach`): spreading has not ended.
    pub stopped_by_sheet: bool,
    /// The solidification times and histories of a thermal run (not isothermal).
    pub solidification: Option<Solidification>,
    /// The books, the mesh quality and the work of the run.
    pub stats: RunStats,
}

/// A run's report of itself: its energy and heat books, volume conservation, the mesh quality
/// and the solver's guards, the work done, and the warnings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunStats {
    /// The droplet's volume plus the splashed one, against the initial (relative).
    pub volume_rel_error: f64,
    /// Sum of the remeshes' volume restorations |ΔV|/V over the run: the volume the steps alone
    /// would have lost or gained, at most.
    pub volume_restored_rel: f64,
    /// Largest volume restoration of one remesh (relative): the drift of the steps since the
    /// previous one.
    pub max_remesh_volume_change: f64,
    pub outline_loops_cut: OutlineLoops,
    pub energy_budget: EnergyBudget,
    pub energy_budget_closure_rel_error: f64,
    /// The heat budget of a thermal run (not isothermal).
    pub heat_budget: Option<HeatBudget>,
    pub heat_budget_closure_rel_error: Option<f64>,
    /// The lamella sheet that stopped the run (`SheetAction::Stop`), or the first seen.
    pub sheet: Option<Sheet>,
    /// Sheets cut off as splash (`SheetAction::Detach`).
    pub splash: Option<Splash>,
    pub steps: usize,
    pub rejected_steps: usize,
    pub remeshes: usize,
    /// Numeric factorisations of the flow systems (every contact iterate), and of the heat
    /// systems (every Newton iterate, coupled and heat-only).
    pub factorizations: usize,
    pub heat_factorizations: usize,
    /// What the kept factors' conjugate gradients did (`numerics.factor_reuse_iterations`;
    /// absent when off).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub factor_reuse: Option<FactorReuseCounts>,
    /// Conditions that did not stop the run but that a user should know of (too eager or too
    /// lax remeshing, a heat budget that does not close, outlines cut).
    pub warnings: Vec<String>,
    /// Smallest element angle of an accepted step's mesh (degrees).
    pub min_angle_deg: f64,
    /// Largest boundary-edge bulge of an accepted step's mesh (see `Numerics::remesh_bulge`).
    pub max_boundary_bulge: f64,
    /// Largest forward-error estimate of the accepted flow solves (see `Numerics::max_solve_error`).
    pub max_solve_error_estimate: f64,
    /// Largest contact-condition miss of an accepted step (see `Numerics::max_contact_violation`).
    pub max_contact_violation: f64,
    /// Where the run's wall time went (not reproducible: set aside when lines are compared).
    pub phase_wall_s: PhaseTimes,
}

/// Wall time (s) of a run by phase, rejected steps included. The flow's phases are those of
/// `momentum::step`; heat is whole (its own factorisations included); `other_s` is the rest
/// (the step's update and checks, step control, the books).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseTimes {
    /// The flow system: element matrices, surface tension, their assembly.
    pub assembly_s: f64,
    /// The flow's Cholesky factorisations, symbolic and numeric.
    pub factorization_s: f64,
    /// The flow's triangular solves and refinements.
    pub solves_s: f64,
    /// The contact iterations' own work: the contact terms, the copies of the system, the
    /// contact-set and friction checks.
    pub contact_s: f64,
    /// Remeshing: the new mesh and the transfer of the fields.
    pub remeshing_s: f64,
    /// Heat steps, coupled and heat-only.
    pub heat_s: f64,
    /// Snapshots kept and converted for the line.
    pub output_s: f64,
    /// The rest.
    pub other_s: f64,
    pub total_s: f64,
}

impl PhaseTimes {
    /// Sets `other_s` to what the phases leave of `total_s`.
    pub fn close(mut self, total_s: f64) -> PhaseTimes {
        let phases = self.assembly_s
            + self.factorization_s
            + self.solves_s
            + self.contact_s
            + self.remeshing_s
            + self.heat_s
            + self.output_s;
        self.total_s = total_s;
        self.other_s = (total_s - phases).max(0.0);
        self
    }
}

/// Seconds since `start`.
pub(crate) fn seconds_since(start: std::time::Instant) -> f64 {
    start.elapsed().as_secs_f64()
}

/// Solidification of a thermal run.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Solidification {
    /// Volume fraction below the solidus at impact.
    pub initial_solid_fraction: f64,
    /// First time the solid fraction grew by 10⁻³ of the volume (the mass-based t_ss).
    pub t_solid_start_s: Option<f64>,
    /// First time a node molten at impact fell below the solidus: the paper's t_ss, "the
    /// instant of first appearance of solidification" (Table III).
    pub t_first_node_solid_s: Option<f64>,
    /// Time at which the whole splat is below the solidus (t_es).
    pub t_solid_end_s: Option<f64>,
    /// Steps of the heat-only phase after the end of spreading.
    pub heat_only_steps: usize,
    /// Why the splat was not followed to complete solidification (`t_solid_max_s` reached).
    pub unfinished: Option<String>,
    /// Area-weighted mean temperature of the free surface, [t (s), T (K)] after each step (the
    /// paper's Fig. 11).
    pub surface_temperature_history: Vec<[f64; 2]>,
}

/// Loops cut off self-crossing outlines at remeshing (`remesh::untangle`), and the volume they
/// held over the initial volume (restored over the free surface).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OutlineLoops {
    pub count: usize,
    pub volume_rel: f64,
}

/// Where a run stands, told after every accepted step (`solver::run_with_progress`).
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    /// `"spreading"` or `"solidifying"` (the heat-only phase).
    pub phase: &'static str,
    pub t_s: f64,
    pub xi: f64,
    pub steps: usize,
    /// Estimated fraction of the phase done, in [0, 1]: spreading ends when the kinetic energy
    /// has fallen to `kinetic_stop` of the initial, so ln(KE₀/KE)/ln(1/kinetic_stop);
    /// solidification when the hottest node reaches the solidus, so its fall from the phase's
    /// start over the way to the solidus.
    pub fraction: f64,
}

/// The solves of a run that the kept factors' conjugate gradients did without a factorisation
/// (`numerics.factor_reuse_iterations`), of the flow and of the heat systems: how many, their
/// iterations, and the iterations of the attempts that fell back to a factorisation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FactorReuseCounts {
    pub flow_solves: usize,
    pub flow_iterations: usize,
    pub flow_iterations_given_up: usize,
    pub heat_solves: usize,
    pub heat_iterations: usize,
    pub heat_iterations_given_up: usize,
}

impl FactorReuseCounts {
    /// The counts of a run's two solvers; none when neither reused its factor.
    pub(crate) fn of(
        flow: &crate::fe::linsys::CholeskySolver,
        heat: &crate::fe::linsys::CholeskySolver,
    ) -> Option<FactorReuseCounts> {
        (flow.reuse.is_some() || heat.reuse.is_some()).then_some(FactorReuseCounts {
            flow_solves: flow.reused_count,
            flow_iterations: flow.cg_iterations,
            flow_iterations_given_up: flow.cg_wasted_iterations,
            heat_solves: heat.reused_count,
            heat_iterations: heat.cg_iterations,
            heat_iterations_given_up: heat.cg_wasted_iterations,
        })
    }
}
