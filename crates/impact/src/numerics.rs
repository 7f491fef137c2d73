//! Numerical parameters of the impact solver: every setting and its default; the studies that
//! chose the defaults are in data/studies/README.md (`cargo run --release -p impact --example
//! convergence`). A leaf: it depends on nothing else in the crate.

use serde::{Deserialize, Serialize};

/// Numerical parameters (chosen by the convergence study; defaults are its choice).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    /// Element size of the initial sphere as a fraction of the diameter.
    pub mesh_size_over_d: f64,
    /// Smallest element size (fraction of d) the remesher may use across the thin splat.
    pub min_size_over_d: f64,
    /// Elements across the splat thickness the remesher aims for.
    pub elements_across: f64,
    /// κ/μ of the volumetric penalty.
    pub penalty_factor: f64,
    /// γ/μ of the grad-div stabilisation of the divergence inside each element.
    pub grad_div_factor: f64,
    /// k_n relative to the node's diagonal stiffness.
    pub contact_factor: f64,
    /// A node closer to the substrate than this (fraction of d) at the end of a step joins
    /// the contact set (no air film is modelled).
    pub contact_gap_over_d: f64,
    /// Gas pockets under the splat (the lamella's underside between two contact regions)
    /// lower than this (fraction of d) are closed at remeshing (no gas film is modelled).
    pub pocket_height_over_d: f64,
    /// k_max relative to k_n.
    pub sticking_factor: f64,
    /// C of τ = C h_min / |v|_max.
    pub courant: f64,
    pub dt_max_s: f64,
    pub dt_min_s: f64,
    /// Stop when the kinetic energy is below this fraction of the initial one.
    pub kinetic_stop: f64,
    /// Remesh when the minimum angle falls below this (degrees).
    pub remesh_angle_deg: f64,
    /// Remesh also when a boundary edge's midside node lies farther than this many chords from
    /// the chord's midpoint (`Mesh::max_boundary_bulge`): at the contact line of a stiff,
    /// mushy particle the midside node runs along the substrate with no vertex angle falling.
    /// Off (`None`) by default: `scripts/impact_remesh_bulge.py` (data/studies/
    /// impact-remesh-bulge.csv) found that 3-5 change no run, stiff or fluid, and that 2 lets
    /// the Krieger–Dougherty 7 mm runs finish but changes n = 6 (+0.02 %) and stops n = 10
    /// (Re 5300: an inverted element); the fluid runs' largest bulge is 1.0-3.5.
    pub remesh_bulge: Option<f64>,
    pub max_steps: usize,
    /// Give up after this physical time (s).
    pub t_max_s: f64,
    /// Solves per step for the contact set and the friction iteration (at least 1).
    pub max_contact_iterations: usize,
    /// Stop when the step stays below this fraction of the first step …
    pub stall_fraction: f64,
    /// … for more than this many consecutive steps.
    pub stall_steps: usize,
    /// Regenerate the mesh whenever a vertex touches down (besides the angle criterion).
    pub remesh_on_touchdown: bool,
    /// Carry fields by L² projection (true) or nodal interpolation (false) when remeshing.
    pub transfer_by_projection: bool,
    /// Largest volume drift between two remeshes (relative) the run accepts: beyond it the
    /// volumetric penalty is too weak for the flow and the run stops instead of restoring the
    /// volume by hand. The default runs drift by ≤ 3e-4 (Table III n = 1); 2e-2 leaves ×60.
    pub max_volume_drift: f64,
    /// Largest forward-error estimate of a flow solve (one step of iterative refinement) the
    /// run accepts; beyond it the run stops, naming the penalty and contact factors.
    pub max_solve_error: f64,
    /// Largest miss of the contact condition, τ |v_z − v_target| over the smallest edge, the
    /// run accepts; beyond it the run stops, naming the contact penalty factor.
    pub max_contact_violation: f64,
    /// What a lamella sheet (`detect_sheet`) does to the run.
    pub sheet: SheetAction,
    /// Passes of the staggered mechanics–heat iteration per step (1: viscosity lagged).
    pub coupling_iterations: usize,
    /// Largest step of the heat-only phase after spreading (s) …
    pub heat_dt_max_s: f64,
    /// … whose step follows this largest nodal temperature change per step (K).
    pub heat_dT_K: f64,
    /// Give up solidifying after this physical time (s).
    pub t_solid_max_s: f64,
    /// The Cholesky variant of the flow and heat solves. Supernodal by the bench
    /// `cargo bench -p impact --bench reference_impact` (the factorisation study: the n = 1
    /// isothermal run's factorisations 1.6× faster than faer's own choice, simplicial at this
    /// size, ξ moved in the 8th digit).
    pub factorization: Factorization,
    /// Log steps and rejections on stderr.
    pub trace: bool,
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            mesh_size_over_d: 1.0 / 24.0,
            min_size_over_d: 1.0 / 400.0,
            elements_across: 4.0,
            penalty_factor: 1e7,
            grad_div_factor: 100.0,
            contact_factor: 1e4,
            contact_gap_over_d: 2e-4,
            pocket_height_over_d: 1.0 / 100.0,
            sticking_factor: 1.0,
            courant: 0.2,
            dt_max_s: 5e-9,
            dt_min_s: 1e-14,
            kinetic_stop: 1e-4,
            remesh_angle_deg: 15.0,
            remesh_bulge: None,
            max_steps: 200_000,
            t_max_s: 20e-6,
            max_contact_iterations: 2,
            stall_fraction: 1e-3,
            stall_steps: 200,
            remesh_on_touchdown: true,
            transfer_by_projection: true,
            max_volume_drift: 2e-2,
            max_solve_error: 1e-6,
            max_contact_violation: 1e-3,
            sheet: SheetAction::Detach,
            coupling_iterations: 2,
            heat_dt_max_s: 1e-6,
            heat_dT_K: 10.0,
            t_solid_max_s: 1e-3,
            factorization: Factorization::Supernodal,
            trace: false,
        }
    }
}

/// Which Cholesky variant factorises the sparse systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Factorization {
    /// The sparse library's flop-ratio rule (simplicial for the impact's systems).
    Auto,
    /// Column by column (simplicial).
    Simplicial,
    /// Dense blocks of columns with a shared pattern (supernodal).
    #[default]
    Supernodal,
}

/// What the run does when a lamella sheet forms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SheetAction {
    /// End the run at the first sheet (attached or free): spreading has not ended, no ξ.
    Stop,
    /// Cut every free sheet (both faces free surface) off at its root as splashed mass
    /// (`remesh::detach_sheet`), report it, and go on to the end of spreading; a sheet lying
    /// on a slipping (Coulomb) wall ends the run as with `Stop`.
    Detach,
    /// Report the first sheet and follow it (until the numerics give up).
    Continue,
}

impl SheetAction {
    pub fn parse(s: &str) -> Result<SheetAction, String> {
        match s {
            "stop" => Ok(SheetAction::Stop),
            "detach" => Ok(SheetAction::Detach),
            "continue" => Ok(SheetAction::Continue),
            _ => Err(format!("`{s}`: accepted stop, detach or continue")),
        }
    }
}

/// A run that spends more than a tenth of its steps on meshes with elements flatter than this
/// (degrees) is reported as too laxly remeshed (at the default 15° the Table III runs' smallest
/// angle is 8.5-13°, n = 10 4.9° for a step; `min_angle_deg` in `impact-table3-thermal.csv`).
pub const LAX_REMESH_ANGLE_DEG: f64 = 5.0;

// The step control's constants. None of them was chosen by a study of its own: they set how a
// run recovers from a rejected step, which is rare (0-12 rejections in a default-study run,
// `rejected_steps` of every result line), not what it converges to; the Courant step C h/|v|
// (`courant`, chosen by the convergence study) bounds every accepted step.

/// After an accepted step the step factor grows back by this, towards 1 (the Courant step):
/// from a halving back in three steps.
pub const STEP_GROWTH: f64 = 1.25;
/// A rejected step (inverted element, failed solve) cuts the step factor by this.
pub const STEP_CUT: f64 = 0.5;
/// Rejections in a row after which the mesh is regenerated instead of cutting further: a step
/// that fails three times at 1/8 of its size usually has a degenerating element at the contact
/// line, which a smaller step does not cure.
pub const REJECTIONS_BEFORE_REMESH: usize = 3;
/// The staggered step repeats the mechanics when the heat step moved any element viscosity by
/// more than this (relative), up to `coupling_iterations` passes. Measured with it
/// (data/studies/impact-coupling.csv, `thermal_xi_is_pinned_by_self_convergence`): 4 passes
/// against 2 move ξ by 0.66 % on the 20 µm two-layer particle, 4e-6 on the 40 µm one; n = 1
/// never moves its viscosities by this much.
pub const VISCOSITY_CHANGE_FOR_ANOTHER_PASS: f64 = 0.05;
/// The heat-only phase's step follows the largest nodal change ΔT as τ ← τ·(heat_dT_K/ΔT),
/// the ratio kept within these bounds per step (no jump by more than 1.5×, no cut below ½).
pub const HEAT_STEP_RATIO_BOUNDS: (f64, f64) = (0.5, 1.5);
/// The Coulomb friction iteration has settled when no contact node's tangential velocity
/// moved by more than this relative to it …
pub const FRICTION_SETTLED_REL: f64 = 1e-2;
/// … or to this speed (m/s), whichever is larger: a node at rest settles absolutely.
pub const FRICTION_SETTLED_FLOOR_M_S: f64 = 1e-2;
/// The tangential speed (m/s) below which eq. (21)'s k_t = c_f |F_n|/|v_t| uses this instead
/// (a node at rest would give an infinite k_t; the sticking limit k_max caps it anyway).
pub const FRICTION_SPEED_FLOOR_M_S: f64 = 1e-6;
/// A thermal run's t_solid_start: the first time the solid fraction grew by this (of the
/// volume) over the solid fraction at impact.
pub const SOLID_START_FRACTION: f64 = 1e-3;
/// The conducting substrate's grid (`substrate::Substrate::new`): rings of this fraction of d …
pub const SUBSTRATE_RING_OVER_D: f64 = 0.01;
/// … out to this many diameters (ξ up to 6) …
pub const SUBSTRATE_RADIUS_OVER_D: f64 = 3.0;
/// … with a top cell of this depth (m), below √(α_s τ) of the first steps (8-20 nm at
/// τ = 1e-10 s), the cells growing downwards by this ratio, deep enough for the whole
/// heat-only phase.
pub const SUBSTRATE_TOP_CELL_M: f64 = 2e-9;
pub const SUBSTRATE_CELL_GROWTH: f64 = 1.1;
/// The remeshing warnings look at runs of at least this many steps: a run remeshed more often
/// than every second step, or on flat elements (`LAX_REMESH_ANGLE_DEG`) in more than a tenth of
/// its steps, is told so.
pub const WARNING_MIN_STEPS: usize = 50;
