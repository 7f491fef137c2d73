//! The impact run: step control, the guards, the remeshing and sheet policy, the histories and
//! the outcome. The pieces it calls each have their module: `momentum` (one flow step with
//! contact), `coupling` (heat and the staggered step), `regrid` (remeshing), `sheet`,
//! `budget`, `droplet`, `record`, `numerics`; their items are used from there (no re-exports).
//!
//! Step size `τ = min(C h_min/|v|_max, τ_max)`; an inverted element or a failed solve halves it,
//! three failures in a row regenerate the mesh; below τ_min the mesh is regenerated once more and
//! then the run stops with the last good state. The mesh is regenerated (`remesh`) when its
//! minimum angle falls below `remesh_angle_deg` or a vertex touches down; velocity and
//! enthalpy are carried by L² projection, and the outline is offset to the initial volume.
//! The run ends when the kinetic energy is below `kinetic_stop` of its initial value. A film
//! thinner than the rupture thickness (`detect_sheet`) is, by `SheetAction`, cut off as
//! splashed mass when both its faces are free (default, `Detach`: reported, volume and energy
//! booked), ends the run without ξ (`Stop`; `StopAtSplash` at a free sheet only), or is followed
//! (`Continue`).

use crate::droplet::{droplet_enthalpy, kinetic_energy, solid_fraction, surface_energy};
use crate::droplet::{mean_surface_temperature_K, spreading, volume, Droplet};
use crate::fe::linsys::FactorReuse;
use crate::numerics::{
    CourantLimit, Numerics, SheetAction, FACTOR_REUSE_TOLERANCE, LAX_REMESH_ANGLE_DEG,
};
use crate::numerics::{
    REJECTIONS_BEFORE_REMESH, SOLID_START_FRACTION, STEP_CUT, STEP_GROWTH, SUBSTRATE_CELL_GROWTH,
    SUBSTRATE_RADIUS_OVER_D, SUBSTRATE_RING_OVER_D, SUBSTRATE_TOP_CELL_M, WARNING_MIN_STEPS,
};
use crate::physics::budget::{EnergyBudget, HeatBudget};
use crate::physics::heat::HeatSolver;
use crate::physics::model::{Physics, Wall};
use crate::remesh::regrid::{remesh_accounted, RemeshLog};
use crate::remesh::sheet::{detect_sheet, Sheet};
use crate::run::coupling::{coupled_step, first_node_solidified_s, solidify};
use crate::run::frames::Frames;
use crate::run::momentum::{FlowSolver, StepEnergy};
use crate::run::outcome::{seconds_since, Failure, Outcome, OutlineLoops, PhaseTimes};
use crate::run::outcome::{FactorReuseCounts, Progress, RunStats, Solidification};
use crate::run::problem::Problem;
use std::time::Instant;

/// Runs the impact to the end of spreading (and, thermal, of solidification). With `frames` >
/// 0, that many snapshots at most are kept, spread evenly in time over the run's phases
/// (`crate::run::frames`); a failure keeps those taken before it.
pub fn run(
    d: Droplet,
    diameter: f64,
    phys: &Physics,
    num: &Numerics,
    isothermal: Option<f64>,
    frames: usize,
) -> Result<Outcome, Failure> {
    run_with_progress(d, diameter, phys, num, isothermal, frames, &|_| {})
}

/// `run`, telling `progress` where it stands after every accepted step.
pub fn run_with_progress(
    d: Droplet,
    diameter: f64,
    phys: &Physics,
    num: &Numerics,
    isothermal: Option<f64>,
    frames: usize,
    progress: &dyn Fn(&Progress),
) -> Result<Outcome, Failure> {
    // the first spacing: a quarter frame if spreading lasted the two diameters' travel time
    // (it doubles as long as spreading goes on)
    let speed0 = fastest_speed(&d, 0.0);
    let first_spacing_s = 2.0 * diameter / speed0.max(1e-9) / (4 * frames.max(1)) as f64;
    let mut rec = Frames::new(frames, isothermal.is_none(), first_spacing_s);
    let p = Problem {
        diameter_m: diameter,
        phys,
        num,
        isothermal,
    };
    run_recording(d, &p, &mut rec, progress).map_err(|mut f| {
        f.frames = rec.finish(None);
        f
    })
}

/// The loop: step size → coupled step → guards → books → sheet and remesh policy → record,
/// until the kinetic energy has fallen to `kinetic_stop`; then the heat-only phase (thermal)
/// and the outcome.
fn run_recording(
    mut d: Droplet,
    p: &Problem,
    rec: &mut Frames,
    progress: &dyn Fn(&Progress),
) -> Result<Outcome, Failure> {
    let mut s = Spreading::start(&mut d, p);
    while s.ke > p.num.kinetic_stop * s.ke0 {
        s.kinetic_history.push([d.t, s.ke]);
        s.check_budget(&d)?;
        let clock = Instant::now();
        rec.offer(&d);
        s.times.output_s += seconds_since(clock);
        let Some(tau) = s.next_step_size(&mut d)? else {
            continue; // the mesh was regenerated for a step that had become too small
        };
        let step = coupled_step(
            &d,
            tau,
            p,
            &mut s.flow_solver,
            &mut s.heat_solver,
            &mut s.times,
        );
        match step {
            Err(why) => s.reject(&mut d, tau, why)?,
            Ok((next, energy, heat)) => {
                s.guard(&d, &energy)?;
                if let Some(retry_s) = s.judge_error(&d, &next, tau) {
                    s.reject_for_error(&d, tau, retry_s);
                    continue;
                }
                d = s.book(d, next, &energy, heat.as_ref(), progress)?;
                match s.sheet_policy(&mut d)? {
                    SheetVerdict::Stop => break,
                    SheetVerdict::Remeshed => continue,
                    SheetVerdict::Go => s.remesh_policy(&mut d)?,
                }
            }
        }
    }
    s.finish(d, rec, progress)
}

/// What the sheet policy made of an accepted step.
enum SheetVerdict {
    /// No sheet to act on: go on (the remesh policy next).
    Go,
    /// A free sheet was cut off (the mesh is new).
    Remeshed,
    /// The run ends at the sheet (`SheetAction::Stop`, a free one under `StopAtSplash`, or a
    /// film on a slipping wall).
    Stop,
}

/// The state of the spreading loop besides the droplet: solvers, step control, books,
/// histories and what was seen.
struct Spreading<'a> {
    p: &'a Problem<'a>,
    flow_solver: FlowSolver,
    heat_solver: HeatSolver,
    /// Initial volume (m³), kinetic energy (J) and fastest speed (m/s).
    v0: f64,
    ke0: f64,
    speed0: f64,
    /// Kinetic energy of the current state (J).
    ke: f64,
    budget: EnergyBudget,
    heat_budget: HeatBudget,
    solidification: Solidification,
    remesh_log: RemeshLog,
    steps: usize,
    rejected: usize,
    /// Step control: the factor on the Courant step (cut by rejections, grown back by
    /// acceptances), the rejections in a row and the last one's reason, whether the mesh was
    /// already regenerated for a too-small step.
    tau_factor: f64,
    consecutive_rejections: usize,
    last_rejection: Option<String>,
    remeshed_for_failure: bool,
    /// The error control of the flow step (`numerics.flow_step_tolerance`) and the step it
    /// asks for next.
    error_control: Option<flight::step_control::StepController>,
    tau_error: Option<f64>,
    /// The first step (s) and the steps in a row far below it (the stall guard).
    first_tau: Option<f64>,
    stalled_steps: usize,
    history: Vec<[f64; 2]>,
    kinetic_history: Vec<[f64; 2]>,
    sheet: Option<Sheet>,
    attached_sheet: Option<Sheet>,
    last_contact_vertices: usize,
    max_solve_error: f64,
    max_contact_violation: f64,
    worst_angle: f64,
    worst_bulge: f64,
    /// Steps on a mesh with elements flatter than `LAX_REMESH_ANGLE_DEG`.
    flat_steps: usize,
    /// Wall time by phase, and the run's start.
    times: PhaseTimes,
    started: Instant,
}

fn contact_vertices(d: &Droplet) -> usize {
    (0..d.mesh.vertices).filter(|&i| d.in_contact[i]).count()
}

fn fastest_speed(d: &Droplet, floor: f64) -> f64 {
    d.v.iter()
        .map(|v| v[0] * v[0] + v[1] * v[1])
        .fold(floor * floor, f64::max)
        .sqrt()
}

/// min over the elements of h_e/|v|_e: each element's smallest edge over its fastest node's
/// speed (s), the time of `CourantLimit::Element`'s step at C = 1.
fn element_courant_time_s(d: &Droplet) -> f64 {
    d.mesh
        .tri
        .iter()
        .map(|t| {
            let h_sq = d.mesh.min_edge_sq_of(t);
            let v_sq = t
                .iter()
                .map(|&i| d.v[i][0].powi(2) + d.v[i][1].powi(2))
                .fold(1e-24, f64::max);
            (h_sq / v_sq).sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

impl<'a> Spreading<'a> {
    /// The books at impact; marks the unmelted material and lays a conducting substrate under
    /// the droplet.
    fn start(d: &mut Droplet, p: &'a Problem<'a>) -> Spreading<'a> {
        let (phys, num, diameter) = (p.phys, p.num, p.diameter_m);
        let ke0 = kinetic_energy(d);
        let thermal = p.thermal();
        d.unmelted = d
            .thermal
            .temperature_K()
            .iter()
            .map(|&t| t < phys.solidus_K)
            .collect();
        if let (true, Some(material)) = (thermal, phys.substrate) {
            d.substrate = Some(std::sync::Arc::new(
                crate::physics::substrate::Substrate::new(
                    material,
                    phys.substrate_temperature_K,
                    SUBSTRATE_RADIUS_OVER_D * diameter,
                    SUBSTRATE_RING_OVER_D * diameter,
                    num.t_solid_max_s,
                    SUBSTRATE_TOP_CELL_M,
                    SUBSTRATE_CELL_GROWTH,
                ),
            ));
        }
        Spreading {
            p,
            flow_solver: {
                let mut f = FlowSolver::of(num.factorization);
                f.cholesky.reuse = factor_reuse(num);
                f
            },
            heat_solver: {
                let mut h = HeatSolver::of(num.heat_factorization);
                h.cholesky.reuse = factor_reuse(num);
                h
            },
            v0: volume(&d.mesh),
            ke0,
            speed0: fastest_speed(d, 0.0),
            ke: ke0,
            budget: EnergyBudget {
                initial_kinetic_J: ke0,
                initial_surface_J: surface_energy(d, phys.surface_tension_N_m),
                ..Default::default()
            },
            heat_budget: HeatBudget {
                initial_enthalpy_J: if thermal { droplet_enthalpy(d) } else { 0.0 },
                ..HeatBudget::default()
            },
            solidification: Solidification {
                initial_solid_fraction: solid_fraction(d, phys),
                ..Solidification::default()
            },
            remesh_log: RemeshLog {
                thermal,
                ..RemeshLog::default()
            },
            steps: 0,
            rejected: 0,
            tau_factor: 1.0,
            consecutive_rejections: 0,
            last_rejection: None,
            remeshed_for_failure: false,
            error_control: num.flow_step_tolerance.map(|tol| {
                flight::step_control::StepController::with_tolerance(
                    tol,
                    STEP_ERROR_ORDER,
                    num.dt_max_s,
                    num.dt_min_s,
                    num.dt_max_s,
                )
            }),
            tau_error: None,
            first_tau: None,
            stalled_steps: 0,
            history: vec![[0.0, spreading(d, diameter).0]],
            kinetic_history: vec![],
            sheet: None,
            attached_sheet: None,
            last_contact_vertices: contact_vertices(d),
            max_solve_error: 0.0,
            max_contact_violation: 0.0,
            worst_angle: d.mesh.min_angle_deg(),
            worst_bulge: d.mesh.max_boundary_bulge(),
            flat_steps: 0,
            times: PhaseTimes::default(),
            started: Instant::now(),
        }
    }

    fn fail(&self, message: String, d: &Droplet) -> Failure {
        Failure {
            message,
            last_good: Box::new(d.clone()),
            frames: vec![],
        }
    }

    /// Regenerates the mesh (cutting free sheets off with `detach`), booked.
    fn remesh(&mut self, d: &mut Droplet, detach: bool) -> Result<(), String> {
        let clock = Instant::now();
        let remeshed = remesh_accounted(d, self.p, &mut self.remesh_log, detach);
        self.times.remeshing_s += seconds_since(clock);
        let (new, ke) = remeshed?;
        *d = new;
        self.ke = ke;
        Ok(())
    }

    /// Stops a run that has used its step budget or physical time while still spreading.
    fn check_budget(&self, d: &Droplet) -> Result<(), Failure> {
        let (num, diameter) = (self.p.num, self.p.diameter_m);
        if self.steps < num.max_steps && d.t <= num.t_max_s {
            return Ok(());
        }
        let ratio = fastest_speed(d, 0.0) / self.speed0.max(1e-12);
        let defaults = Numerics::default();
        let cause = if num.max_steps < defaults.max_steps && self.steps >= num.max_steps {
            // a budget set below the default is the user's: name it, do not diagnose
            format!("the budget max_steps = {} (--max-steps) was set below the default {} and ran out while the splat was still spreading; raise it (the fastest node moves at {ratio:.1} times the impact speed, the smallest edge is {:.1e} of the diameter)", num.max_steps, defaults.max_steps, d.mesh.min_edge() / diameter)
        } else {
            format!("the fastest node moves at {ratio:.1} times the impact speed and the smallest edge is {:.1e} of the diameter: an unresolved fast thin feature (a contact-line jet at low viscosity, beyond the solver's verified Re ≤ {:.0})", d.mesh.min_edge() / diameter, crate::physics::reduced::FEM_MAX_REYNOLDS)
        };
        Err(self.fail(format!("spreading did not end within the step budget, {} steps / {:.2e} s (t = {:.3e} s, kinetic energy {:.2e} of the initial, ξ = {:.3}); {cause}", num.max_steps, num.t_max_s, d.t, self.ke / self.ke0, spreading(d, diameter).0), d))
    }

    /// τ = min(C h_min/|v|_max, τ_max) times the step factor (h_min/|v|_max of one element
    /// each under `CourantLimit::Element`); stops a stalled run; below τ_min
    /// regenerates the mesh once (None: go round again) and then stops.
    fn next_step_size(&mut self, d: &mut Droplet) -> Result<Option<f64>, Failure> {
        let num = self.p.num;
        let vmax = fastest_speed(d, 1e-12);
        let tau = match num.courant_limit {
            CourantLimit::Global => num.courant * d.mesh.min_edge() / vmax,
            CourantLimit::Element => num.courant * element_courant_time_s(d),
        };
        let tau = tau
            .min(num.dt_max_s)
            .min(self.tau_error.unwrap_or(f64::INFINITY))
            * self.tau_factor;
        // stall: a step that stays far below the first one means an unresolved thin feature
        // (an ejecta sheet at the contact line); stop instead of crawling on
        let tau_first = *self.first_tau.get_or_insert(tau);
        self.stalled_steps = if tau < num.stall_fraction * tau_first {
            self.stalled_steps + 1
        } else {
            0
        };
        if self.stalled_steps > num.stall_steps {
            return Err(self.fail(
                format!(
                    "time step stalled below {:.1e} of the first one ({tau:.2e} s) for {} steps at t = {:.4e} s: an unresolved thin feature, likely an ejecta sheet at the contact line (ξ = {:.3})",
                    num.stall_fraction, num.stall_steps, d.t, spreading(d, self.p.diameter_m).0
                ),
                d,
            ));
        }
        if num.trace
            && (self
                .steps
                .is_multiple_of(crate::run::trace::STEP_LOG_INTERVAL)
                || tau < 1e-12)
        {
            crate::run::trace::step(d, self.p.diameter_m, tau, vmax, self.ke / self.ke0);
        }
        if tau >= num.dt_min_s {
            return Ok(Some(tau));
        }
        if !self.remeshed_for_failure {
            self.remesh(d, false).map_err(|m| self.fail(m, d))?;
            self.remeshed_for_failure = true;
            self.tau_factor = 1.0;
            return Ok(None);
        }
        Err(self.fail(
            format!(
                "time step fell below {:.1e} s at t = {:.4e} s; last rejection: {}",
                num.dt_min_s,
                d.t,
                self.last_rejection.as_deref().unwrap_or("none")
            ),
            d,
        ))
    }

    /// A failed step: cut the step factor; after `REJECTIONS_BEFORE_REMESH` in a row,
    /// regenerate the mesh instead.
    fn reject(&mut self, d: &mut Droplet, tau: f64, why: String) -> Result<(), Failure> {
        if self.p.num.trace {
            crate::run::trace::rejection(d, tau, &why);
        }
        self.last_rejection = Some(why.clone());
        self.rejected += 1;
        self.tau_factor *= STEP_CUT;
        self.consecutive_rejections += 1;
        if self.consecutive_rejections == REJECTIONS_BEFORE_REMESH {
            // a failing step usually means a degenerating element at the contact line:
            // regenerate the mesh instead of cutting the step further
            self.remesh(d, false).map_err(|m| {
                self.fail(
                    format!(
                        "step cut {REJECTIONS_BEFORE_REMESH} times, then remeshing failed ({m}); last rejection: {why}"
                    ),
                    d,
                )
            })?;
            self.tau_factor = 1.0;
        }
        Ok(())
    }

    /// The error control's verdict on a completed step (`numerics.flow_step_tolerance`): None
    /// to keep it (the next step's size noted), or the size to retry it with. Steps without a
    /// history (the first of a mesh) are kept unjudged.
    fn judge_error(&mut self, d: &Droplet, next: &Droplet, tau: f64) -> Option<f64> {
        let control = self.error_control.as_mut()?;
        let error = crate::run::flow_scheme::step_error_over_edge(d, next, tau)?;
        match control.judge(tau, error) {
            // the controller's steps are taken as they are: the step factor (of the
            // rejections for failure) multiplies the limit, so it is divided out here
            flight::step_control::Verdict::Accept { next_s } => {
                self.tau_error = Some(next_s / self.tau_factor);
                None
            }
            flight::step_control::Verdict::Retry { step_s } => Some(step_s),
            // at the smallest step: kept, and the next step is the smallest (the stall and
            // τ_min guards then judge the run)
            flight::step_control::Verdict::GiveUp => {
                self.tau_error = Some(self.p.num.dt_min_s / self.tau_factor);
                None
            }
        }
    }

    /// A step the error control refused: retried at `retry_s` (not a failure: the Courant
    /// step factor is kept).
    fn reject_for_error(&mut self, d: &Droplet, tau: f64, retry_s: f64) {
        if self.p.num.trace {
            crate::run::trace::rejection(d, tau, "local error above the tolerance");
        }
        self.rejected += 1;
        self.tau_error = Some(retry_s / self.tau_factor);
    }

    /// The guards of an accepted step: the flow solve's forward error and the contact
    /// condition's miss, each within its accepted bound, or the run stops naming the factor.
    fn guard(&mut self, d: &Droplet, e: &StepEnergy) -> Result<(), Failure> {
        let num = self.p.num;
        self.max_solve_error = self.max_solve_error.max(e.solve_error);
        if e.solve_error > num.max_solve_error {
            // a smaller step conditions the system better (M/τ grows), but only by
            // crawling: κ/μ = 1e13 needed steps 100× below the Courant step
            return Err(self.fail(
                format!(
                    "flow system ill-conditioned at t = {:.4e} s: estimated relative error of the velocity {:.1e} (accepted {:.0e}); the penalty factor κ/μ = {:.1e} or the contact factor {:.1e} is too large",
                    d.t, e.solve_error, num.max_solve_error, num.penalty_factor, num.contact_factor
                ),
                d,
            ));
        }
        self.max_contact_violation = self.max_contact_violation.max(e.contact_violation);
        if e.contact_violation > num.max_contact_violation {
            return Err(self.fail(
                format!(
                    "contact condition missed by {:.1e} of the smallest element over a step at t = {:.4e} s (accepted {:.0e}): the contact penalty factor {:.1e} is too small",
                    e.contact_violation, d.t, num.max_contact_violation, num.contact_factor
                ),
                d,
            ));
        }
        Ok(())
    }

    /// Books an accepted step (energy and heat, step control, histories, solidification
    /// times, progress) and returns the new state.
    fn book(
        &mut self,
        d: Droplet,
        next: Droplet,
        e: &StepEnergy,
        heat: Option<&crate::physics::heat::StepHeat>,
        progress: &dyn Fn(&Progress),
    ) -> Result<Droplet, Failure> {
        let (phys, num) = (self.p.phys, self.p.num);
        if let Some(h) = heat {
            self.heat_budget.to_substrate_J += h.convected_J;
            self.heat_budget.radiated_J += h.radiated_J;
            self.heat_budget.dissipation_J += h.generated_J;
        }
        self.budget.dissipated_J += e.dissipated;
        self.budget.friction_J += e.friction;
        self.budget.contact_J += e.contact;
        self.budget.numerical_J += e.numerical;
        if num.trace {
            let (sigma, ke0) = (phys.surface_tension_N_m, self.budget.initial_kinetic_J);
            crate::run::trace::energy(&d, &next, self.ke, e, sigma, ke0);
        }
        let d = next;
        self.steps += 1;
        self.tau_factor = (self.tau_factor * STEP_GROWTH).min(1.0);
        self.remeshed_for_failure = false;
        self.consecutive_rejections = 0;
        self.ke = kinetic_energy(&d);
        if !self.ke.is_finite() {
            return Err(self.fail(
                format!("non-finite kinetic energy at t = {:.4e} s", d.t),
                &d,
            ));
        }
        let xi_now = spreading(&d, self.p.diameter_m).0;
        progress(&Progress {
            phase: "spreading",
            t_s: d.t,
            xi: xi_now,
            steps: self.steps,
            fraction: ((self.ke0 / self.ke.max(1e-300)).ln() / (1.0 / num.kinetic_stop).ln())
                .clamp(0.0, 1.0),
        });
        self.history.push([d.t, xi_now]);
        if self.p.thermal() {
            let s = &mut self.solidification;
            s.surface_temperature_history
                .push([d.t, mean_surface_temperature_K(&d)]);
            if s.t_solid_start_s.is_none()
                && solid_fraction(&d, phys) > s.initial_solid_fraction + SOLID_START_FRACTION
            {
                s.t_solid_start_s = Some(d.t);
            }
            if s.t_first_node_solid_s.is_none() {
                s.t_first_node_solid_s = first_node_solidified_s(&d);
            }
        }
        Ok(d)
    }

    /// Lamella sheets (`detect_sheet`) by `SheetAction`: a free one cut off (`Detach`), the
    /// run ended at one (`Stop`, a free one under `StopAtSplash`, or a film on a slipping wall
    /// under either), or followed.
    fn sheet_policy(&mut self, d: &mut Droplet) -> Result<SheetVerdict, Failure> {
        let (phys, num, diameter) = (self.p.phys, self.p.num, self.p.diameter_m);
        if matches!(num.sheet, SheetAction::Detach | SheetAction::StopAtSplash) {
            if let Some(found) = detect_sheet(d, diameter, phys, true) {
                self.sheet.get_or_insert(found);
                if num.sheet == SheetAction::StopAtSplash {
                    return Ok(SheetVerdict::Stop);
                }
                self.remesh(d, true).map_err(|m| self.fail(m, d))?;
                self.last_contact_vertices = contact_vertices(d);
                return Ok(SheetVerdict::Remeshed);
            }
            // a film this thin lying on a slipping (Coulomb) wall cannot be cut off: the run
            // ends there, as with `Stop`. On a no-slip wall a thin film on the substrate is the
            // lamella itself, resolved by the remesher's size field
            if matches!(phys.wall, Wall::Coulomb { .. }) {
                if let Some(found) = detect_sheet(d, diameter, phys, false) {
                    self.attached_sheet = Some(found);
                    return Ok(SheetVerdict::Stop);
                }
            }
        } else if self.sheet.is_none() {
            self.sheet = detect_sheet(d, diameter, phys, false);
            if self.sheet.is_some() && num.sheet == SheetAction::Stop {
                return Ok(SheetVerdict::Stop);
            }
        }
        Ok(SheetVerdict::Go)
    }

    /// Regenerates the mesh when a vertex touched down, the smallest angle fell below
    /// `remesh_angle_deg` or a boundary edge bulged beyond `remesh_bulge`; books the mesh
    /// quality seen.
    fn remesh_policy(&mut self, d: &mut Droplet) -> Result<(), Failure> {
        let num = self.p.num;
        let contact = contact_vertices(d);
        let touched_down = contact > self.last_contact_vertices && num.remesh_on_touchdown;
        self.last_contact_vertices = contact;
        let angle = d.mesh.min_angle_deg();
        self.worst_angle = self.worst_angle.min(angle);
        if angle < LAX_REMESH_ANGLE_DEG {
            self.flat_steps += 1;
        }
        let bulge = d.mesh.max_boundary_bulge();
        self.worst_bulge = self.worst_bulge.max(bulge);
        let bulged = num.remesh_bulge.is_some_and(|limit| bulge > limit);
        if touched_down || angle < num.remesh_angle_deg || bulged {
            self.remesh(d, false).map_err(|m| self.fail(m, d))?;
            self.last_contact_vertices = contact_vertices(d);
        }
        Ok(())
    }

    /// After spreading: the heat-only phase (thermal runs not ended by a sheet), the closing
    /// books, the warnings and the outcome.
    fn finish(
        mut self,
        mut d: Droplet,
        rec: &mut Frames,
        progress: &dyn Fn(&Progress),
    ) -> Result<Outcome, Failure> {
        let (phys, num, diameter) = (self.p.phys, self.p.num, self.p.diameter_m);
        let thermal = self.p.thermal();
        let spread_end_t = d.t;
        let (xi, xi_contact) = spreading(&d, diameter);
        let xi_bulk = crate::remesh::shape::bulk_spreading(
            &d,
            diameter,
            crate::remesh::shape::BULK_VOLUME_FRACTION,
        );
        let stopped_by_sheet = self.attached_sheet.is_some()
            || (matches!(num.sheet, SheetAction::Stop | SheetAction::StopAtSplash)
                && self.sheet.is_some());
        if thermal && !stopped_by_sheet {
            let history = &self.history;
            let tau_last = history
                .len()
                .checked_sub(2)
                .map_or(num.dt_max_s, |k| d.t - history[k][0]);
            rec.end_spreading(&d, tau_last);
            let steps = self.steps;
            solidify(
                &mut d,
                phys,
                num,
                tau_last,
                &mut self.heat_solver,
                &mut self.heat_budget,
                &mut self.solidification,
                rec,
                &mut self.times,
                &|t_s, fraction| {
                    progress(&Progress {
                        phase: "solidifying",
                        t_s,
                        xi,
                        steps,
                        fraction,
                    })
                },
            )
            .map_err(|m| self.fail(m, &d))?;
        }
        let log = &self.remesh_log;
        if thermal {
            self.heat_budget.enthalpy_J = droplet_enthalpy(&d);
            self.heat_budget.remesh_J = -log.enthalpy_change_J;
            self.heat_budget.splashed_J = log.splashed_enthalpy_J;
        }
        let v0 = self.v0;
        let mut budget = self.budget;
        budget.remesh_J = log.kinetic_lost_J;
        let splash = log.splash.map(|mut s| {
            s.volume_fraction = log.splashed_volume_m3 / v0;
            s
        });
        budget.splashed_J = splash.map_or(0.0, |s| s.energy_J);
        budget.kinetic_J = self.ke;
        budget.surface_J = surface_energy(&d, phys.surface_tension_N_m);
        let vol = volume(&d.mesh);
        let heat_budget = thermal.then_some(self.heat_budget);
        let mut stats = RunStats {
            // the droplet's volume plus what was cut off, against the initial
            volume_rel_error: (vol + log.splashed_volume_m3 - v0) / v0,
            volume_restored_rel: log.volume_restored,
            max_remesh_volume_change: log.max_volume_change,
            outline_loops_cut: OutlineLoops {
                count: log.loops_cut,
                volume_rel: log.loop_volume_m3 / v0,
            },
            energy_budget: budget,
            energy_budget_closure_rel_error: budget.closure_rel_error(),
            heat_budget,
            heat_budget_closure_rel_error: heat_budget.map(|h| h.closure_rel_error()),
            sheet: self.attached_sheet.or(self.sheet),
            splash,
            steps: self.steps,
            rejected_steps: self.rejected,
            remeshes: log.count,
            factorizations: self.flow_solver.cholesky.numeric_count,
            heat_factorizations: self.heat_solver.cholesky.numeric_count,
            factor_reuse: FactorReuseCounts::of(
                &self.flow_solver.cholesky,
                &self.heat_solver.cholesky,
            ),
            warnings: self.warnings(),
            min_angle_deg: self.worst_angle,
            max_boundary_bulge: self.worst_bulge,
            max_solve_error_estimate: self.max_solve_error,
            max_contact_violation: self.max_contact_violation,
            phase_wall_s: self.times,
        };
        let clock = Instant::now();
        let frames = std::mem::replace(rec, Frames::new(0, false, 1.0)).finish(Some(&d));
        stats.phase_wall_s.output_s += seconds_since(clock);
        stats.phase_wall_s = stats.phase_wall_s.close(seconds_since(self.started));
        Ok(Outcome {
            xi,
            xi_contact,
            xi_bulk,
            t_spread_s: spread_end_t,
            solidification: thermal.then(|| std::mem::take(&mut self.solidification)),
            xi_history: std::mem::take(&mut self.history),
            kinetic_history: std::mem::take(&mut self.kinetic_history),
            volume_initial_m3: v0,
            frames,
            droplet: d,
            stopped_by_sheet,
            stats,
        })
    }

    /// Conditions that did not stop the run but that a user should know of.
    fn warnings(&self) -> Vec<String> {
        let (num, log, steps) = (self.p.num, &self.remesh_log, self.steps);
        let mut warnings = vec![];
        if steps >= WARNING_MIN_STEPS && 2 * log.count > steps {
            // remesh-angle study (`convergence remesh-angle`): 15° remeshes every 8th step; from
            // 30° every step, at twice the cost, each remesh restoring the volume (the drift the
            // volume guard watches is then never seen) and re-projecting the enthalpy
            let default_deg = Numerics::default().remesh_angle_deg;
            let cause = if num.remesh_angle_deg > default_deg {
                format!(
                    "the remeshing threshold {}° is above the minimum angle a fresh mesh keeps for one step; the default is {default_deg}°",
                    num.remesh_angle_deg
                )
            } else {
                format!(
                    "at the remeshing threshold {}° (the default is {default_deg}°) the flow flattens a fresh mesh's elements within two steps; a smaller --courant takes smaller steps",
                    num.remesh_angle_deg
                )
            };
            warnings.push(format!(
                "remeshed {} times in {} steps: {cause} (each remesh costs time, diffuses the transferred fields and blinds the volume drift guard)",
                log.count, steps
            ));
        }
        if steps >= WARNING_MIN_STEPS && self.flat_steps * 10 > steps {
            // remesh-angle study: at a 2° threshold 1346 steps against 815 at 15° (1.5× the
            // time), the flat elements setting the Courant step. A single step can flatten an
            // element from above the threshold to below 5° (n = 10 at the default: 4.9° once),
            // so the warning needs a tenth of the steps on such a mesh
            warnings.push(format!(
                "{} of {steps} steps ran on a mesh with elements flatter than {LAX_REMESH_ANGLE_DEG}° (down to {:.1}°; remeshing threshold {}°, the default {}°): they shrink the step and cost time",
                self.flat_steps, self.worst_angle, num.remesh_angle_deg, Numerics::default().remesh_angle_deg
            ));
        }
        if self.p.thermal() {
            // the heat budget is complete here (`finish` books the final enthalpy first)
            warnings.extend(self.heat_budget.closure_warning());
        }
        if log.offsets_skipped > 0 {
            warnings.push(format!(
                "{} remesh(es) kept the outline without its volume offset (the offset made the outline cross itself where the lamella folds within a nanometre of itself at the contact line), leaving up to {:.1e} of the volume to the next remesh",
                log.offsets_skipped,
                log.offset_skipped_m3 / self.v0
            ));
        }
        if log.loops_cut > 0 {
            warnings.push(format!(
                "{} loop(s) cut off self-crossing outlines at remeshing (the film folding at the contact line), holding {:.1e} of the volume, restored over the free surface",
                log.loops_cut,
                log.loop_volume_m3 / self.v0
            ));
        }
        warnings
    }
}

/// Order in τ of the flow step's error indicator (`flow_scheme::step_error_over_edge`).
const STEP_ERROR_ORDER: f64 = 3.0;

/// The kept factor's conjugate gradients of `num.factor_reuse_iterations` (none at 0).
fn factor_reuse(num: &Numerics) -> Option<FactorReuse> {
    (num.factor_reuse_iterations > 0).then_some(FactorReuse {
        max_iterations: num.factor_reuse_iterations,
        tolerance: FACTOR_REUSE_TOLERANCE,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::droplet::initial_droplet;
    use flight::Material;

    /// The element Courant time is the global one for a uniform translation (every element's
    /// fastest node moves at |v|_max, the smallest edge's element among them), and never below
    /// it when the speeds differ; here a shear v_r ∝ z makes it longer than the global one.
    #[test]
    fn the_element_courant_time_is_never_below_the_global_one() {
        let num = Numerics::default();
        let d = 20e-6;
        let mut drop =
            initial_droplet(d, 100.0, &|_, _| 3400.0, &Material::zirconia(), &num).unwrap();
        let global = |drop: &Droplet| drop.mesh.min_edge() / fastest_speed(drop, 1e-12);
        let uniform = element_courant_time_s(&drop);
        // the same h_min and |v|_max, divided in another order: a few ulps
        assert!((uniform / global(&drop) - 1.0).abs() < 1e-14);
        for i in 0..drop.v.len() {
            drop.v[i] = [200.0 * drop.mesh.x[i][1] / d, 0.0];
        }
        let sheared = element_courant_time_s(&drop);
        assert!(
            sheared > 1.05 * global(&drop),
            "{sheared:e} against {:e}",
            global(&drop)
        );
    }
}
