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
    /// C of τ = C h_min / |v|_max: 0.3 under BDF2 (the default scheme), by the flow-scheme study
    /// (data/studies/impact-flow-scheme.csv): n = 1 at d/24 gives ξ 3.2635 / 3.2637 / 3.2636 at
    /// C = 0.3 / 0.2 / 0.1 under BDF2, within 5e-5 of the step-converged 3.2637, and 3.2665
    /// (+8.7e-4) at 0.4; backward Euler needs C = 0.05 for 2.7e-4 (3.2646).
    pub courant: f64,
    /// Whose edge and speed the Courant step takes (`CourantLimit`).
    pub courant_limit: CourantLimit,
    /// The local error a BDF2 step may make (`flow_scheme::step_error_over_edge`, a position
    /// error over the smallest edge), the step then the smaller of the Courant step (`courant`
    /// its cap) and the one flight's step controller gives for it; None: the Courant step
    /// alone (the default; docs/studies.md, "An error-controlled flow step").
    pub flow_step_tolerance: Option<f64>,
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
    /// The Cholesky variant of the flow solves. Supernodal: on the n = 1 isothermal
    /// run its factorisations took 1.3-1.5 s against 2.1-2.3 s with the sparse library's own
    /// choice (simplicial at this size; `phase_wall_s.factorization_s`), ξ moved in the 8th
    /// digit; the whole run 1.01-1.06× faster (`cargo bench -p impact --bench reference_impact`,
    /// `reference_case_by_factorization`).
    pub factorization: Factorization,
    /// The Cholesky variant of the heat solves: the sparse library's own choice, which is
    /// simplicial for every heat system of the reference runs (one unknown per node on a thin
    /// splat: small supernodes). On thermal n = 1 the heat phase took 1.34-1.39 s against
    /// 1.76-1.83 s supernodal (three runs each, `phase_wall_s.heat_s`), the run 0.9×; one heat
    /// step on the spread splat 2.4-2.6 ms against 3.6-3.9 ms (`cargo bench -p impact --bench
    /// reference_impact -- heat_step_by_factorization`). t_es moved 8.08454 → 8.08503 µs.
    pub heat_factorization: Factorization,
    /// Conjugate-gradient iterations a flow or heat solve may spend, preconditioned by the kept
    /// factor of an earlier matrix, before it factorises (0: factorise every solve). Off by
    /// default: measured on the n = 1 reference cases (docs/studies.md, "Reusing the factor"),
    /// a flow matrix of the next step is not solved to `FACTOR_REUSE_TOLERANCE` within 30
    /// iterations (the penalty's geometry changes), and a heat solve takes ~6 iterations of a
    /// third of a factorisation's cost each.
    pub factor_reuse_iterations: usize,
    /// The flow step's time scheme (`crate::run::flow_scheme`).
    pub flow_scheme: FlowScheme,
    /// How remeshing locates the new mesh's points in the old one (`InverseMap`).
    pub inverse_map: InverseMap,
    /// How nodes next to the contact line are kept off the substrate (`ContactLine`).
    pub contact_line: ContactLine,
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
            courant: 0.3,
            courant_limit: CourantLimit::Global,
            flow_step_tolerance: None,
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
            heat_factorization: Factorization::Auto,
            factor_reuse_iterations: 0,
            flow_scheme: FlowScheme::Bdf2,
            inverse_map: InverseMap::FourIterations,
            contact_line: ContactLine::Pinned,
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

/// The time scheme of the flow step (`crate::run::flow_scheme`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FlowScheme {
    /// First order, L-stable: the paper's step (eq. (16)-(17) with a = 0, b = 1, c = 0, d = 1),
    /// the default before BDF2 (with C = 0.2: ξ of n = 1 6.6e-4 above the step-converged value).
    BackwardEuler,
    /// Variable-step BDF2, second order, restarting with backward Euler on a new mesh: the
    /// default. At C = 0.3 n = 1's ξ is within 5e-5 of the step-converged value, where backward
    /// Euler at C = 0.2 is 6.6e-4 above it, in 0.8× the time (data/studies/impact-flow-scheme.csv).
    #[default]
    Bdf2,
}

/// Which Courant number the flow step follows (`courant`, C).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CourantLimit {
    /// τ = C h_min/|v|_max, the smallest edge of the mesh over the fastest node's speed (the
    /// two from different elements as a rule): the default.
    #[default]
    Global,
    /// τ = C min_e h_e/|v|_e, each element's smallest edge over its own fastest node's speed:
    /// never shorter than the global step (data/studies/impact-courant-limit.csv).
    Element,
}

/// How point location at remeshing inverts an element's isoparametric map
/// (`remesh::remesh::Locator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InverseMap {
    /// Four Newton iterations from the straight triangle's coordinates, taken whatever they
    /// give: the default, since `Converged` needs `ContactLine::Floored` (under `Pinned` it
    /// stops runs at the contact line) and the floor gives a liquid lamella a wrong ξ
    /// (`ContactLine::Floored`). On a
    /// neighbour's curved map an unconverged iterate can name coordinates that map up to 2.4
    /// element sizes from the point, and the element is then taken as holding it (13-18 points
    /// per Table III n = 1 run; docs/studies.md, "Point location at remeshing").
    #[default]
    FourIterations,
    /// Newton to a miss of `remesh::remesh::INVERSE_MAP_TOLERANCE` of the element's size, at
    /// most `INVERSE_MAP_ITERATIONS` times; an unconverged candidate never holds the point.
    Converged,
}

/// How the nodes next to the contact line are kept off the substrate
/// (docs/studies.md, "Point location at remeshing").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactLine {
    /// A node within the capture gap is placed on z = 0 whatever its edge (a midside node
    /// beside a free end bows its quadratic edge under the substrate to −z_b/8), and the
    /// volume offset at remeshing may move a free point under it: the default, which the
    /// four-iteration inversion's results were made with.
    #[default]
    Pinned,
    /// A midside node joins the contact only with both ends of its edge and is kept at or
    /// above the Bernstein floor z_m ≥ (z_a + z_b)/4 of an edge leaving the contact, so no
    /// quadratic edge dips under the substrate; the volume offset keeps points and edges
    /// above z = 0; a remeshed outline lands its free points contiguous with the contact line
    /// within the capture gap. Made for `inverse_map = converged`, under which `Pinned` stops
    /// runs at elements inverted under the substrate. Not the default: a fully liquid 56 µm
    /// particle of the shipped powder spreads to ξ 6.30 under it against 3.70 pinned, and its
    /// lifts add volume (docs/studies.md, "Point location at remeshing").
    Floored,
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
    /// End the run at the first free sheet, as `Stop` (no ξ) but flagged as `Detach` flags
    /// it: a splash. Attached films are the lamella, as under `Detach`. For runs that only
    /// need to know whether the particle splashes, since a splash's ξ is round-off chaotic
    /// (the population's grid).
    StopAtSplash,
}

impl SheetAction {
    pub fn parse(s: &str) -> Result<SheetAction, String> {
        match s {
            "stop" => Ok(SheetAction::Stop),
            "detach" => Ok(SheetAction::Detach),
            "continue" => Ok(SheetAction::Continue),
            "stop-at-splash" => Ok(SheetAction::StopAtSplash),
            _ => Err(format!(
                "`{s}`: accepted stop, detach, continue or stop-at-splash"
            )),
        }
    }
}

/// A run that spends more than a tenth of its steps on meshes with elements flatter than this
/// (degrees) is reported as too laxly remeshed (at the default 15° the Table III runs' smallest
/// angle is 8.5-13°, n = 10 4.9° for a step; `min_angle_deg` in `impact-table3-thermal.csv`).
pub const LAX_REMESH_ANGLE_DEG: f64 = 5.0;

/// The convergence test of a solve by the kept factor's conjugate gradients
/// (`factor_reuse_iterations`): the last update below this fraction of the solution, as the
/// factorised solve's forward-error estimate is (≤ 1e-10 on the reference cases).
pub const FACTOR_REUSE_TOLERANCE: f64 = 1e-10;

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

// The accepted values of every setting: `Numerics::validate` holds a run's numerics to them, and
// the user guide's table of the scene's `numerics` keys states them (the test
// `user_guide_numerics_table_is_the_code_s` reads the table back). Each range admits every value
// the studies ran (data/studies/README.md, `examples/convergence.rs`) and refuses what cannot
// be a setting: a negative size or factor, a zero that divides, a non-finite number.

/// One setting's value and what it accepts (`Numerics::keys`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Setting {
    /// A finite number in [lo, hi].
    Real { value: f64, lo: f64, hi: f64 },
    /// `null` (off) or a finite number in [lo, hi].
    RealOrOff {
        value: Option<f64>,
        lo: f64,
        hi: f64,
    },
    /// An integer in [lo, hi].
    Count { value: usize, lo: usize, hi: usize },
    /// `true` or `false`.
    Flag(bool),
    /// One of the words (the serde names of an enum's variants).
    Word {
        value: &'static str,
        accepted: &'static [&'static str],
    },
}

/// A number as the texts print it: plain between 1e-3 and 1e6, else with an exponent (both
/// the shortest digits that read back to the same number).
fn number_text(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

impl Setting {
    /// Whether the value is accepted.
    pub fn holds(&self) -> bool {
        let within = |v: f64, lo: f64, hi: f64| v.is_finite() && lo <= v && v <= hi;
        match *self {
            Setting::Real { value, lo, hi } => within(value, lo, hi),
            Setting::RealOrOff { value, lo, hi } => value.is_none_or(|v| within(v, lo, hi)),
            Setting::Count { value, lo, hi } => (lo..=hi).contains(&value),
            Setting::Flag(_) => true,
            Setting::Word { value, accepted } => accepted.contains(&value),
        }
    }

    /// The value as JSON writes it (`null` for off).
    pub fn value_text(&self) -> String {
        match *self {
            Setting::Real { value, .. }
            | Setting::RealOrOff {
                value: Some(value), ..
            } => number_text(value),
            Setting::RealOrOff { value: None, .. } => "null".into(),
            Setting::Count { value, .. } => format!("{value}"),
            Setting::Flag(b) => format!("{b}"),
            Setting::Word { value, .. } => value.into(),
        }
    }

    /// What is accepted, short (the user guide's column): `[0.001, 1]`, `integer in [1, 100]`,
    /// `null (off) or [0.5, 1e9]`, `true or false`, `` `stop`, `detach`, `continue` ``.
    pub fn range_text(&self) -> String {
        let interval = |lo: f64, hi: f64| format!("[{}, {}]", number_text(lo), number_text(hi));
        match *self {
            Setting::Real { lo, hi, .. } => interval(lo, hi),
            Setting::RealOrOff { lo, hi, .. } => format!("null (off) or {}", interval(lo, hi)),
            Setting::Count { lo, hi, .. } => {
                format!("integer in {}", interval(lo as f64, hi as f64))
            }
            Setting::Flag(_) => "true or false".into(),
            Setting::Word { accepted, .. } => accepted
                .iter()
                .map(|w| format!("`{w}`"))
                .collect::<Vec<_>>()
                .join(", "),
        }
    }

    /// What is accepted, as an error message says it.
    pub fn accepted_text(&self) -> String {
        match self {
            Setting::Real { .. } => format!("a finite number in {}", self.range_text()),
            Setting::RealOrOff { lo, hi, .. } => format!(
                "null (off) or a finite number in [{}, {}]",
                number_text(*lo),
                number_text(*hi)
            ),
            Setting::Count { .. } => format!("an {}", self.range_text()),
            Setting::Flag(_) | Setting::Word { .. } => self.range_text(),
        }
    }
}

impl Numerics {
    /// Every field, by its key (the serde name), with its value and its accepted range. The
    /// destructuring names every field: a new one does not compile until it has a range here.
    pub fn keys(&self) -> Vec<(&'static str, Setting)> {
        let Numerics {
            mesh_size_over_d,
            min_size_over_d,
            elements_across,
            penalty_factor,
            grad_div_factor,
            contact_factor,
            contact_gap_over_d,
            pocket_height_over_d,
            sticking_factor,
            courant,
            courant_limit,
            flow_step_tolerance,
            dt_max_s,
            dt_min_s,
            kinetic_stop,
            remesh_angle_deg,
            remesh_bulge,
            max_steps,
            t_max_s,
            max_contact_iterations,
            stall_fraction,
            stall_steps,
            remesh_on_touchdown,
            transfer_by_projection,
            max_volume_drift,
            max_solve_error,
            max_contact_violation,
            sheet,
            coupling_iterations,
            heat_dt_max_s,
            heat_dT_K,
            t_solid_max_s,
            factorization,
            heat_factorization,
            factor_reuse_iterations,
            flow_scheme,
            inverse_map,
            contact_line,
            trace,
        } = *self;
        let real = |value, lo, hi| Setting::Real { value, lo, hi };
        let count = |value, lo, hi| Setting::Count { value, lo, hi };
        let sheet = match sheet {
            SheetAction::Stop => "stop",
            SheetAction::Detach => "detach",
            SheetAction::Continue => "continue",
            SheetAction::StopAtSplash => "stop-at-splash",
        };
        let variant = |f: Factorization| match f {
            Factorization::Auto => "auto",
            Factorization::Simplicial => "simplicial",
            Factorization::Supernodal => "supernodal",
        };
        let (factorization, heat_factorization) =
            (variant(factorization), variant(heat_factorization));
        let inverse_map = match inverse_map {
            InverseMap::FourIterations => "four-iterations",
            InverseMap::Converged => "converged",
        };
        let contact_line = match contact_line {
            ContactLine::Pinned => "pinned",
            ContactLine::Floored => "floored",
        };
        let courant_limit = match courant_limit {
            CourantLimit::Global => "global",
            CourantLimit::Element => "element",
        };
        let flow_scheme = match flow_scheme {
            FlowScheme::BackwardEuler => "backward-euler",
            FlowScheme::Bdf2 => "bdf2",
        };
        vec![
            // the studies: d/8 … d/48; coarser than d/4 is not a sphere
            ("mesh_size_over_d", real(mesh_size_over_d, 1e-3, 0.25)),
            // the studies: d/800 … d/200
            ("min_size_over_d", real(min_size_over_d, 1e-5, 0.25)),
            // the studies: 3 … 6; it divides the splat's thickness
            ("elements_across", real(elements_across, 1.0, 100.0)),
            // the penalty study: 10 … 1e13 (κ/μ; zero leaves the volume free)
            ("penalty_factor", real(penalty_factor, 1.0, 1e15)),
            // the grad-div study: 0 (off) … 1000
            ("grad_div_factor", real(grad_div_factor, 0.0, 1e6)),
            // the contact study: 1e-2 … 1e12; k_n ≤ 0 is no contact (or no factorisation)
            ("contact_factor", real(contact_factor, 1e-6, 1e15)),
            ("contact_gap_over_d", real(contact_gap_over_d, 0.0, 0.1)),
            // the pocket study: d/800 … d/100; 0 closes none
            ("pocket_height_over_d", real(pocket_height_over_d, 0.0, 0.5)),
            // k_max = this k_n: zero would let no node stick
            ("sticking_factor", real(sticking_factor, 1e-6, 1e6)),
            // the mesh study: 0.1 … 0.4; beyond 1 a node crosses its smallest edge in a step
            ("courant", real(courant, 1e-3, 1.0)),
            (
                "courant_limit",
                Setting::Word {
                    value: courant_limit,
                    accepted: &["global", "element"],
                },
            ),
            // the error-control study: 1e-4 … 1e-2 (of the smallest edge per step)
            (
                "flow_step_tolerance",
                Setting::RealOrOff {
                    value: flow_step_tolerance,
                    lo: 1e-9,
                    hi: 1.0,
                },
            ),
            ("dt_max_s", real(dt_max_s, 1e-15, 1e-3)),
            ("dt_min_s", real(dt_min_s, 1e-20, 1e-6)),
            // its logarithm divides the progress estimate: not 0 (never stops), not 1
            ("kinetic_stop", real(kinetic_stop, 1e-12, 0.5)),
            // the remesh-angle study: 2 … 35; 0 remeshes on touchdown only, above 45 every step
            ("remesh_angle_deg", real(remesh_angle_deg, 0.0, 45.0)),
            // the bulge study: 2 … 5; below half a chord a straight edge's node is off
            (
                "remesh_bulge",
                Setting::RealOrOff {
                    value: remesh_bulge,
                    lo: 0.5,
                    hi: 1e9,
                },
            ),
            ("max_steps", count(max_steps, 1, 1_000_000_000)),
            ("t_max_s", real(t_max_s, 1e-9, 1.0)),
            (
                "max_contact_iterations",
                count(max_contact_iterations, 1, 100),
            ),
            // 0: never stalls
            ("stall_fraction", real(stall_fraction, 0.0, 1.0)),
            ("stall_steps", count(stall_steps, 1, 1_000_000_000)),
            ("remesh_on_touchdown", Setting::Flag(remesh_on_touchdown)),
            (
                "transfer_by_projection",
                Setting::Flag(transfer_by_projection),
            ),
            // zero would stop every remesh (none conserves the volume exactly)
            ("max_volume_drift", real(max_volume_drift, 1e-9, 1.0)),
            ("max_solve_error", real(max_solve_error, 1e-16, 1.0)),
            (
                "max_contact_violation",
                real(max_contact_violation, 1e-12, 1.0),
            ),
            (
                "sheet",
                Setting::Word {
                    value: sheet,
                    accepted: &["stop", "detach", "continue", "stop-at-splash"],
                },
            ),
            // the coupling study: 1 … 4
            ("coupling_iterations", count(coupling_iterations, 1, 100)),
            ("heat_dt_max_s", real(heat_dt_max_s, 1e-12, 1.0)),
            // the heat-step study: 2.5 … 40 K
            ("heat_dT_K", real(heat_dT_K, 1e-3, 1e4)),
            // 0: stop at the end of spreading (the pins study)
            ("t_solid_max_s", real(t_solid_max_s, 0.0, 10.0)),
            (
                "factorization",
                Setting::Word {
                    value: factorization,
                    accepted: &["auto", "simplicial", "supernodal"],
                },
            ),
            (
                "heat_factorization",
                Setting::Word {
                    value: heat_factorization,
                    accepted: &["auto", "simplicial", "supernodal"],
                },
            ),
            // the reuse measurement: 4 … 30
            (
                "factor_reuse_iterations",
                count(factor_reuse_iterations, 0, 1000),
            ),
            (
                "flow_scheme",
                Setting::Word {
                    value: flow_scheme,
                    accepted: &["backward-euler", "bdf2"],
                },
            ),
            (
                "inverse_map",
                Setting::Word {
                    value: inverse_map,
                    accepted: &["four-iterations", "converged"],
                },
            ),
            (
                "contact_line",
                Setting::Word {
                    value: contact_line,
                    accepted: &["pinned", "floored"],
                },
            ),
            ("trace", Setting::Flag(trace)),
        ]
    }

    /// Checks every field against its accepted range (`keys`); an error names the key
    /// (`numerics.courant`), the value and the range.
    pub fn validate(&self) -> Result<(), String> {
        self.validate_as(&|key| format!("field `numerics.{key}`"))
    }

    /// `validate`, the error naming a key as `name(key)` says (e.g. with its flag).
    pub fn validate_as(&self, name: &dyn Fn(&str) -> String) -> Result<(), String> {
        for (key, setting) in self.keys() {
            if !setting.holds() {
                return Err(format!(
                    "{} = {}: accepted {}",
                    name(key),
                    setting.value_text(),
                    setting.accepted_text()
                ));
            }
        }
        // the smallest step below the largest of both phases: else every step is refused
        for (key, largest) in [
            ("dt_max_s", self.dt_max_s),
            ("heat_dt_max_s", self.heat_dt_max_s),
        ] {
            if self.dt_min_s > largest {
                return Err(format!(
                    "{} = {} and {} = {}: accepted dt_min_s ≤ {key}",
                    name("dt_min_s"),
                    number_text(self.dt_min_s),
                    name(key),
                    number_text(largest)
                ));
            }
        }
        Ok(())
    }
}
