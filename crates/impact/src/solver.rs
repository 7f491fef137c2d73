//! The impact run: step control, the guards, the remeshing and sheet policy, the histories and
//! the outcome. The pieces it calls each have their module: `momentum` (one flow step with
//! contact), `coupling` (heat and the staggered step), `regrid` (remeshing), `sheet`,
//! `budget`, `droplet`, `record`, `numerics`; their public items are re-exported here.
//!
//! Step size `τ = min(C h_min/|v|_max, τ_max)`; an inverted element or a failed solve halves it,
//! three failures in a row regenerate the mesh; below τ_min the mesh is regenerated once more and
//! then the run stops with the last good state. The mesh is regenerated (`remesh`) when its
//! minimum angle falls below `remesh_angle_deg` or a vertex touches down; velocity and
//! temperature are carried by L² projection, and the outline is offset to the initial volume.
//! The run ends when the kinetic energy is below `kinetic_stop` of its initial value. A film
//! thinner than the rupture thickness (`detect_sheet`) is, by `SheetAction`, cut off as
//! splashed mass when both its faces are free (default, `Detach`: reported, volume and energy
//! booked), ends the run without ξ (`Stop`), or is followed (`Continue`).

pub use crate::budget::{EnergyBudget, HeatBudget};
use crate::coupling::{coupled_step, first_node_solidified_s, solidify};
pub use crate::coupling::{thermal_faces, Solidification};
use crate::droplet::{droplet_enthalpy, kinetic_energy, solid_fraction, surface_energy};
pub use crate::droplet::{
    element_viscosity, initial_droplet, mass_with_density, mean_surface_temperature_K,
    nodal_masses, spreading, volume, Droplet,
};
use crate::frames::Frames;
use crate::linsys::CholeskySolver;
use crate::model::{Physics, Wall};
pub use crate::momentum::{advance, pressures};
pub use crate::numerics::{Numerics, SheetAction, LAX_REMESH_ANGLE_DEG};
pub use crate::record::Frame;
pub use crate::regrid::remesh_droplet;
use crate::regrid::{remesh_accounted, RemeshLog};
pub use crate::sheet::{detect_sheet, Sheet, Splash};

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
    pub volume_rel_error: f64,
    /// Largest volume restoration of one remesh (relative): the drift of the steps since the
    /// previous one.
    pub max_remesh_volume_change: f64,
    /// Sum of the restorations' |ΔV|/V over the run: the volume the steps alone would have lost
    /// or gained, at most.
    pub volume_restored_rel: f64,
    /// Loops cut off self-crossing outlines at remeshing (`remesh::untangle`) and the volume
    /// they held over the initial volume (restored over the free surface).
    pub outline_loops_cut: usize,
    pub outline_loop_volume_rel: f64,
    pub budget: EnergyBudget,
    pub steps: usize,
    pub rejected_steps: usize,
    pub remeshes: usize,
    pub factorizations: usize,
    /// Conditions that did not stop the run but that a user should know of (too eager or too
    /// lax remeshing).
    pub warnings: Vec<String>,
    /// Smallest element angle of an accepted step's mesh (degrees).
    pub min_angle_deg: f64,
    /// Largest boundary-edge bulge of an accepted step's mesh (see `Numerics::remesh_bulge`).
    pub max_boundary_bulge: f64,
    /// Largest forward-error estimate of the accepted flow solves (see `Numerics::max_solve_error`).
    pub max_solve_error_estimate: f64,
    /// Largest contact-condition miss of an accepted step (see `Numerics::max_contact_violation`).
    pub max_contact_violation: f64,
    pub frames: Vec<Droplet>,
    /// The lamella sheet that stopped the run (`SheetAction::Stop`), or the first seen.
    pub sheet: Option<Sheet>,
    /// Sheets cut off (`SheetAction::Detach`).
    pub splash: Option<Splash>,
    /// The run ended at a sheet it could not cut off (`Stop`, or an attached film under
    /// `Detach`): spreading has not ended.
    pub stopped_by_sheet: bool,
    /// Heat budget and solidification times of a thermal run (not isothermal).
    pub heat: Option<HeatBudget>,
    pub solidification: Option<Solidification>,
}

/// Where a run stands, told after every accepted step (`run_with_progress`).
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

/// Runs the impact to the end of spreading (and, thermal, of solidification). With `frames` >
/// 0, that many snapshots at most are kept, spread evenly in time over the run's phases
/// (`crate::frames`); a failure keeps those taken before it.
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
    let speed0 = d.v.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
    let first_spacing_s = 2.0 * diameter / speed0.max(1e-9) / (4 * frames.max(1)) as f64;
    let mut rec = Frames::new(frames, isothermal.is_none(), first_spacing_s);
    run_recording(d, diameter, phys, num, isothermal, &mut rec, progress).map_err(|mut f| {
        f.frames = rec.finish(None);
        f
    })
}

fn run_recording(
    mut d: Droplet,
    diameter: f64,
    phys: &Physics,
    num: &Numerics,
    isothermal: Option<f64>,
    rec: &mut Frames,
    progress: &dyn Fn(&Progress),
) -> Result<Outcome, Failure> {
    let fail = |m: String, d: &Droplet| Failure {
        message: m,
        last_good: Box::new(d.clone()),
        frames: vec![],
    };
    let mut solver = CholeskySolver::default();
    let v0 = volume(&d.mesh);
    let ke0 = kinetic_energy(&d);
    let mut budget = EnergyBudget {
        initial_kinetic_J: ke0,
        initial_surface_J: surface_energy(&d, phys.surface_tension_N_m),
        ..Default::default()
    };
    let speed0 = d.v.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
    let (mut steps, mut rejected) = (0, 0);
    let thermal = isothermal.is_none();
    d.unmelted = d.temperature.iter().map(|&t| t < phys.solidus_K).collect();
    if let (true, Some(material)) = (isothermal.is_none(), phys.substrate) {
        // rings of d/100 out to 3 d (ξ up to 6); deep enough for the whole heat-only phase;
        // top cell 2 nm, below √(α_s τ) of the first steps (8-20 nm at τ = 1e-10 s)
        d.substrate = Some(std::sync::Arc::new(crate::substrate::Substrate::new(
            material,
            phys.substrate_temperature_K,
            3.0 * diameter,
            0.01 * diameter,
            num.t_solid_max_s,
            2e-9,
            1.1,
        )));
    }
    let mut remesh_log = RemeshLog {
        thermal,
        ..RemeshLog::default()
    };
    let mut heat_solver = CholeskySolver::default();
    let mut heat_budget = HeatBudget {
        initial_enthalpy_J: if thermal {
            droplet_enthalpy(&d, phys)
        } else {
            0.0
        },
        ..HeatBudget::default()
    };
    let mut solidification = Solidification {
        initial_solid_fraction: solid_fraction(&d, phys),
        ..Solidification::default()
    };
    let mut first_tau: Option<f64> = None;
    let mut stalled_steps = 0usize;
    let mut history = vec![[0.0, spreading(&d, diameter).0]];
    let mut tau_factor = 1.0f64;
    let mut ke = ke0;
    let mut remeshed_for_failure = false;
    let mut sheet: Option<Sheet> = None;
    let mut attached_sheet: Option<Sheet> = None;
    let mut last_rejection: Option<String> = None;
    let mut consecutive_rejections = 0;
    let mut last_contact_vertices = (0..d.mesh.vertices).filter(|&i| d.in_contact[i]).count();
    let mut kinetic_history = vec![];
    let (mut max_solve_error, mut max_contact_violation) = (0.0f64, 0.0f64);
    let mut worst_angle = d.mesh.min_angle_deg();
    let mut worst_bulge = d.mesh.max_boundary_bulge();
    let mut flat_steps = 0usize;
    while ke > num.kinetic_stop * ke0 {
        kinetic_history.push([d.t, ke]);
        if steps >= num.max_steps || d.t > num.t_max_s {
            let vmax = d.v.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
            let ratio = vmax / speed0.max(1e-12);
            let defaults = Numerics::default();
            let cause = if num.max_steps < defaults.max_steps && steps >= num.max_steps {
                // a budget set below the default is the user's: name it, do not diagnose
                format!("the budget max_steps = {} (--max-steps) was set below the default {} and ran out while the splat was still spreading; raise it (the fastest node moves at {ratio:.1} times the impact speed, the smallest edge is {:.1e} of the diameter)", num.max_steps, defaults.max_steps, d.mesh.min_edge() / diameter)
            } else {
                format!("the fastest node moves at {ratio:.1} times the impact speed and the smallest edge is {:.1e} of the diameter: an unresolved fast thin feature (a contact-line jet at low viscosity, beyond the solver's verified Re ≤ {:.0})", d.mesh.min_edge() / diameter, crate::reduced::FEM_MAX_REYNOLDS)
            };
            return Err(fail(format!("spreading did not end within the step budget, {} steps / {:.2e} s (t = {:.3e} s, kinetic energy {:.2e} of the initial, ξ = {:.3}); {cause}", num.max_steps, num.t_max_s, d.t, ke / ke0, spreading(&d, diameter).0), &d));
        }
        rec.offer(&d);
        let vmax = d.v.iter().map(|v| v[0].hypot(v[1])).fold(1e-12, f64::max);
        let tau = (num.courant * d.mesh.min_edge() / vmax).min(num.dt_max_s) * tau_factor;
        // stall: a step that stays far below the first one means an unresolved thin feature
        // (an ejecta sheet at the contact line); stop instead of crawling on
        let tau_first = *first_tau.get_or_insert(tau);
        stalled_steps = if tau < num.stall_fraction * tau_first {
            stalled_steps + 1
        } else {
            0
        };
        if stalled_steps > num.stall_steps {
            return Err(fail(
                format!(
                    "time step stalled below {:.1e} of the first one ({tau:.2e} s) for {} steps at t = {:.4e} s: an unresolved thin feature, likely an ejecta sheet at the contact line (ξ = {:.3})",
                    num.stall_fraction, num.stall_steps, d.t, spreading(&d, diameter).0
                ),
                &d,
            ));
        }
        if num.trace && (steps % 20 == 0 || tau < 1e-12) {
            let imax = (0..d.v.len())
                .max_by(|&a, &b| {
                    d.v[a][0]
                        .hypot(d.v[a][1])
                        .total_cmp(&d.v[b][0].hypot(d.v[b][1]))
                })
                .unwrap();
            eprintln!("t {:.4e} tau {tau:.3e} h_min {:.3e} vmax {vmax:.1} at ({:.3e}, {:.3e}) v=({:.1},{:.1}) contact {} vertex {} elements {} xi {:.4} ke {:.3e}", d.t, d.mesh.min_edge(), d.mesh.x[imax][0], d.mesh.x[imax][1], d.v[imax][0], d.v[imax][1], d.in_contact[imax], imax < d.mesh.vertices, d.mesh.tri.len(), spreading(&d, diameter).0, ke / ke0);
        }
        if tau < num.dt_min_s {
            if !remeshed_for_failure {
                (d, ke) = remesh_accounted(&d, diameter, phys, num, &mut remesh_log, false)
                    .map_err(|m| fail(m, &d))?;
                remeshed_for_failure = true;
                tau_factor = 1.0;
                continue;
            }
            return Err(fail(
                format!(
                    "time step fell below {:.1e} s at t = {:.4e} s; last rejection: {}",
                    num.dt_min_s,
                    d.t,
                    last_rejection.as_deref().unwrap_or("none")
                ),
                &d,
            ));
        }
        let coupled = coupled_step(
            &d,
            diameter,
            tau,
            phys,
            num,
            isothermal,
            &mut solver,
            &mut heat_solver,
        );
        match coupled {
            Ok((nd, e, h)) => {
                if let Some(h) = h {
                    heat_budget.to_substrate_J += h.convected_J;
                    heat_budget.radiated_J += h.radiated_J;
                    heat_budget.dissipation_J += h.generated_J;
                }
                max_solve_error = max_solve_error.max(e.solve_error);
                if e.solve_error > num.max_solve_error {
                    // a smaller step conditions the system better (M/τ grows), but only by
                    // crawling: κ/μ = 1e13 needed steps 100× below the Courant step
                    return Err(fail(
                        format!(
                            "flow system ill-conditioned at t = {:.4e} s: estimated relative error of the velocity {:.1e} (accepted {:.0e}); the penalty factor κ/μ = {:.1e} or the contact factor {:.1e} is too large",
                            d.t, e.solve_error, num.max_solve_error, num.penalty_factor, num.contact_factor
                        ),
                        &d,
                    ));
                }
                max_contact_violation = max_contact_violation.max(e.contact_violation);
                if e.contact_violation > num.max_contact_violation {
                    return Err(fail(
                        format!(
                            "contact condition missed by {:.1e} of the smallest element over a step at t = {:.4e} s (accepted {:.0e}): the contact penalty factor {:.1e} is too small",
                            e.contact_violation, d.t, num.max_contact_violation, num.contact_factor
                        ),
                        &d,
                    ));
                }
                budget.dissipated_J += e.dissipated;
                budget.friction_J += e.friction;
                budget.contact_J += e.contact;
                budget.numerical_J += e.numerical;
                if num.trace {
                    let ke1 = kinetic_energy(&nd);
                    let ds = surface_energy(&nd, phys.surface_tension_N_m)
                        - surface_energy(&d, phys.surface_tension_N_m);
                    let res = ke1 - ke + ds + e.dissipated + e.friction + e.contact + e.numerical;
                    if res.abs() > 1e-4 * budget.initial_kinetic_J {
                        eprintln!("ENERGY t {:.4e} residual {:.3e} of KE0 (dke {:.3e} ds {:.3e} diss {:.3e} num {:.3e} contact {:.3e})", d.t, res / budget.initial_kinetic_J, (ke1 - ke) / budget.initial_kinetic_J, ds / budget.initial_kinetic_J, e.dissipated / budget.initial_kinetic_J, e.numerical / budget.initial_kinetic_J, e.contact / budget.initial_kinetic_J);
                    }
                }
                d = nd;
                steps += 1;
                tau_factor = (tau_factor * 1.25).min(1.0);
                remeshed_for_failure = false;
                consecutive_rejections = 0;
                ke = kinetic_energy(&d);
                if !ke.is_finite() {
                    return Err(fail(
                        format!("non-finite kinetic energy at t = {:.4e} s", d.t),
                        &d,
                    ));
                }
                let xi_now = spreading(&d, diameter).0;
                progress(&Progress {
                    phase: "spreading",
                    t_s: d.t,
                    xi: xi_now,
                    steps,
                    fraction: ((ke0 / ke.max(1e-300)).ln() / (1.0 / num.kinetic_stop).ln())
                        .clamp(0.0, 1.0),
                });
                history.push([d.t, xi_now]);
                if thermal {
                    solidification
                        .surface_temperature_history
                        .push([d.t, mean_surface_temperature_K(&d)]);
                }
                if thermal
                    && solidification.t_solid_start_s.is_none()
                    && solid_fraction(&d, phys) > solidification.initial_solid_fraction + 1e-3
                {
                    solidification.t_solid_start_s = Some(d.t);
                }
                if thermal && solidification.t_first_node_solid_s.is_none() {
                    solidification.t_first_node_solid_s = first_node_solidified_s(&d);
                }
                if num.sheet == SheetAction::Detach {
                    if let Some(found) = detect_sheet(&d, diameter, phys, true) {
                        sheet.get_or_insert(found);
                        (d, ke) = remesh_accounted(&d, diameter, phys, num, &mut remesh_log, true)
                            .map_err(|m| fail(m, &d))?;
                        last_contact_vertices =
                            (0..d.mesh.vertices).filter(|&i| d.in_contact[i]).count();
                        continue;
                    }
                    // a film this thin lying on a slipping (Coulomb) wall cannot be cut off:
                    // the run ends there, as with `Stop`. On a no-slip wall a thin film on the
                    // substrate is the lamella itself, resolved by the remesher's size field
                    if matches!(phys.wall, Wall::Coulomb { .. }) {
                        if let Some(found) = detect_sheet(&d, diameter, phys, false) {
                            attached_sheet = Some(found);
                            break;
                        }
                    }
                } else if sheet.is_none() {
                    sheet = detect_sheet(&d, diameter, phys, false);
                    if sheet.is_some() && num.sheet == SheetAction::Stop {
                        break;
                    }
                }
                let contact_vertices = (0..d.mesh.vertices).filter(|&i| d.in_contact[i]).count();
                let touched_down =
                    contact_vertices > last_contact_vertices && num.remesh_on_touchdown;
                last_contact_vertices = contact_vertices;
                let angle = d.mesh.min_angle_deg();
                worst_angle = worst_angle.min(angle);
                if angle < LAX_REMESH_ANGLE_DEG {
                    flat_steps += 1;
                }
                let bulge = d.mesh.max_boundary_bulge();
                worst_bulge = worst_bulge.max(bulge);
                let bulged = num.remesh_bulge.is_some_and(|limit| bulge > limit);
                if touched_down || angle < num.remesh_angle_deg || bulged {
                    (d, ke) = remesh_accounted(&d, diameter, phys, num, &mut remesh_log, false)
                        .map_err(|m| fail(m, &d))?;
                    last_contact_vertices =
                        (0..d.mesh.vertices).filter(|&i| d.in_contact[i]).count();
                }
            }
            Err(message) => {
                last_rejection = Some(message.clone());
                if num.trace {
                    eprintln!(
                        "step rejected at t = {:.4e} s, τ = {tau:.3e} s: {message}",
                        d.t
                    );
                }
                rejected += 1;
                tau_factor *= 0.5;
                consecutive_rejections += 1;
                if consecutive_rejections == 3 {
                    // a failing step usually means a degenerating element at the contact line:
                    // regenerate the mesh instead of cutting the step further
                    (d, ke) =
                        remesh_accounted(&d, diameter, phys, num, &mut remesh_log, false)
                            .map_err(|m| {
                                fail(
                                    format!(
                                        "step cut 3 times, then remeshing failed ({m}); last rejection: {message}"
                                    ),
                                    &d,
                                )
                            })?;
                    tau_factor = 1.0;
                }
            }
        }
    }
    let spread_end_t = d.t;
    let (xi, xi_contact) = spreading(&d, diameter);
    let xi_bulk = crate::shape::bulk_spreading(&d, diameter, crate::shape::BULK_VOLUME_FRACTION);
    if thermal && !(sheet.is_some() && num.sheet == SheetAction::Stop) && attached_sheet.is_none() {
        let tau_last = history
            .len()
            .checked_sub(2)
            .map_or(num.dt_max_s, |k| d.t - history[k][0]);
        rec.end_spreading(&d, tau_last);
        solidify(
            &mut d,
            phys,
            num,
            tau_last,
            &mut heat_solver,
            &mut heat_budget,
            &mut solidification,
            rec,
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
        .map_err(|m| fail(m, &d))?;
    }
    if thermal {
        heat_budget.enthalpy_J = droplet_enthalpy(&d, phys);
        heat_budget.remesh_J = -remesh_log.enthalpy_change_J;
        heat_budget.splashed_J = remesh_log.splashed_enthalpy_J;
    }
    budget.remesh_J = remesh_log.kinetic_lost_J;
    let splash = remesh_log.splash.map(|mut s| {
        s.volume_fraction = remesh_log.splashed_volume_m3 / v0;
        s
    });
    budget.splashed_J = splash.map_or(0.0, |s| s.energy_J);
    budget.kinetic_J = ke;
    budget.surface_J = surface_energy(&d, phys.surface_tension_N_m);
    let vol = volume(&d.mesh);
    let mut warnings = vec![];
    if steps >= 50 && 2 * remesh_log.count > steps {
        // remesh-angle study (`convergence remesh-angle`): 15° remeshes every 8th step; from 30°
        // every step, at twice the cost, each remesh restoring the volume (the drift the
        // volume guard watches is then never seen) and re-projecting the temperature
        warnings.push(format!(
            "remeshed {} times in {} steps: the remeshing threshold {}° is above the minimum angle a fresh mesh keeps for one step (cost, diffusion of the transferred fields, and the volume drift guard blinded); the default is 15°",
            remesh_log.count, steps, num.remesh_angle_deg
        ));
    }
    if steps >= 50 && flat_steps * 10 > steps {
        // remesh-angle study: at a 2° threshold 1346 steps against 815 at 15° (1.5× the time),
        // the flat elements setting the Courant step. A single step can flatten an element
        // from above the threshold to below 5° (n = 10 at the default: 4.9° once), so the
        // warning needs a tenth of the steps on such a mesh
        warnings.push(format!(
            "{flat_steps} of {steps} steps ran on a mesh with elements flatter than {LAX_REMESH_ANGLE_DEG}° (down to {worst_angle:.1}°; remeshing threshold {}°): they shrink the step and cost time; the default is 15°",
            num.remesh_angle_deg
        ));
    }
    if remesh_log.loops_cut > 0 {
        warnings.push(format!(
            "{} loop(s) cut off self-crossing outlines at remeshing (the film folding at the contact line), holding {:.1e} of the volume, restored over the free surface",
            remesh_log.loops_cut,
            remesh_log.loop_volume_m3 / v0
        ));
    }
    Ok(Outcome {
        min_angle_deg: worst_angle,
        max_boundary_bulge: worst_bulge,
        warnings,
        xi,
        xi_contact,
        xi_bulk,
        t_spread_s: spread_end_t,
        heat: thermal.then_some(heat_budget),
        solidification: thermal.then_some(solidification),
        xi_history: history,
        kinetic_history,
        volume_initial_m3: v0,
        // the droplet's volume plus what was cut off, against the initial
        volume_rel_error: (vol + remesh_log.splashed_volume_m3 - v0) / v0,
        max_remesh_volume_change: remesh_log.max_volume_change,
        volume_restored_rel: remesh_log.volume_restored,
        outline_loops_cut: remesh_log.loops_cut,
        outline_loop_volume_rel: remesh_log.loop_volume_m3 / v0,
        budget,
        steps,
        rejected_steps: rejected,
        remeshes: remesh_log.count,
        factorizations: solver.numeric_count,
        max_solve_error_estimate: max_solve_error,
        max_contact_violation,
        frames: std::mem::replace(rec, Frames::new(0, false, 1.0)).finish(Some(&d)),
        droplet: d,
        sheet: attached_sheet.or(sheet),
        stopped_by_sheet: attached_sheet.is_some()
            || (num.sheet == SheetAction::Stop && sheet.is_some()),
        splash,
    })
}
