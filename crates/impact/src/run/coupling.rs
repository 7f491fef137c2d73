//! Heat on the moving droplet and its coupling to the flow (eq. (33)): the heat faces (substrate
//! sink or conducting substrate, radiation), one heat step on the new geometry, the staggered
//! flow–heat step (the mechanics repeated with the new viscosities when they moved by more than
//! 5 %), the deposit into a conducting substrate, and the heat-only phase after spreading with
//! the solidification times.

use crate::droplet::edge_on_substrate;
use crate::droplet::{
    element_viscosity, mean_surface_temperature_K, nodal_masses, solid_fraction, Droplet,
    ThermalState,
};
use crate::fe::mesh::Side;
use crate::numerics::{
    Numerics, HEAT_STEP_RATIO_BOUNDS, SOLID_START_FRACTION, STEP_CUT,
    VISCOSITY_CHANGE_FOR_ANOTHER_PASS,
};
use crate::physics::budget::HeatBudget;
use crate::physics::heat::HeatSolver;
use crate::physics::heat::{self, Face};
use crate::physics::model::Physics;
use crate::run::frames::Frames;
use crate::run::momentum::{step, FlowSolver, StepEnergy};
use crate::run::outcome::{seconds_since, PhaseTimes, Solidification};
use crate::run::problem::Problem;
use std::time::Instant;

/// Thermal condition of each boundary edge: the substrate (both end nodes in contact) is the
/// heat sink α_c (T − T_∞), the free surface radiates to the gas, the axis is insulated.
pub fn thermal_faces(d: &Droplet, phys: &Physics) -> Vec<Face> {
    d.mesh
        .boundary
        .iter()
        .map(|(e, side)| match side {
            Side::Axis => Face::Insulated,
            Side::Surface if edge_on_substrate(&d.in_contact, e) => Face::Convective {
                alpha_W_m2K: phys.alpha_c_W_m2K,
                ambient_K: d
                    .substrate
                    .as_ref()
                    .map_or(phys.substrate_temperature_K, |s| {
                        s.surface_temperature_K(d.mesh.x[e[1]][0])
                    }),
            },
            Side::Surface => Face::Radiative {
                emissivity: phys.thermal.emissivity,
                gas_K: phys.gas_temperature_K,
            },
        })
        .collect()
}

/// Heat over a step from `old` to `new` (same nodes; conduction on the new geometry, the
/// dissipation `source_W` as source): advances the nodal enthalpy of `old` and sets
/// `new.thermal` from it.
pub(crate) fn heat_step(
    old: &Droplet,
    new: &mut Droplet,
    tau: f64,
    phys: &Physics,
    source_W: &[f64],
    solver: &mut HeatSolver,
) -> Result<heat::StepHeat, String> {
    let material = phys.material();
    let state = old.thermal.as_heat_state();
    let faces = thermal_faces(new, phys);
    let (next, report) = heat::step(
        &new.mesh,
        &nodal_masses(new),
        &state,
        tau,
        &material,
        &faces,
        source_W,
        &heat::HeatNumerics::default(),
        solver,
    )?;
    new.thermal = ThermalState::from_enthalpies(&material, next.enthalpy_J_kg);
    for i in 0..new.solidified_s.len() {
        if !new.unmelted[i] && new.solidified_s[i].is_nan() {
            if let Some(f) = solidus_crossing(&old.thermal, &new.thermal, i, &material) {
                new.solidified_s[i] = old.t + tau * f;
            }
        }
    }
    Ok(report)
}

/// When within a step node `i` crossed the solidus from `old` to `new`, as a fraction of the
/// step (None: it did not): linear in T for a material with a mushy band; linear in H for a
/// pure material, whose T sits at T_m until the latent heat is gone, so that the crossing is
/// H reaching the solidus enthalpy c T_m (linear in T would date it to the step's start).
fn solidus_crossing(
    old: &ThermalState,
    new: &ThermalState,
    i: usize,
    material: &flight::Material,
) -> Option<f64> {
    let ts = material.solidus_K;
    let (a, b) = (old.temperature_K()[i], new.temperature_K()[i]);
    if !(a >= ts && b < ts) {
        return None;
    }
    if material.mushy_width_K() > 0.0 {
        return Some((a - ts) / (a - b));
    }
    let hs = material.specific_heat_J_kgK * ts;
    let (ha, hb) = (old.enthalpy_J_kg()[i], new.enthalpy_J_kg()[i]);
    Some(((ha - hs) / (ha - hb)).clamp(0.0, 1.0))
}

/// After an accepted step of `tau` (s) that ended in `d`: the heat each contact face sent
/// over the step, α_c (T − T_s)·dS·τ at the step's final temperatures and the substrate state
/// the step saw (the same flux the heat step booked), goes into the substrate's rings under
/// the face's quadrature points, and the substrate advances. Nothing for the heat sink.
pub(crate) fn conduct_into_substrate(d: &mut Droplet, phys: &Physics, tau: f64) {
    let Some(substrate) = d.substrate.as_ref() else {
        return;
    };
    let faces = thermal_faces(d, phys);
    let mut deposits = vec![];
    for ((e, _), face) in d.mesh.boundary.iter().zip(&faces) {
        if let heat::Face::Convective {
            alpha_W_m2K,
            ambient_K,
        } = *face
        {
            let x = [d.mesh.x[e[0]], d.mesh.x[e[1]], d.mesh.x[e[2]]];
            for q in crate::fe::surface::edge_quadrature(&x) {
                let t: f64 = (0..3)
                    .map(|a| q.n[a] * d.thermal.temperature_K()[e[a]])
                    .sum();
                deposits.push((q.r, alpha_W_m2K * (t - ambient_K) * q.ds * tau));
            }
        }
    }
    let mut next = (**substrate).clone();
    next.advance(tau, &deposits);
    d.substrate = Some(std::sync::Arc::new(next));
}

/// One step of the coupled problem (eq. (33)), staggered: the mechanics with the viscosity of
/// the current temperatures, then heat on the new geometry with the step's dissipation as
/// source; when the temperatures moved the element viscosities by more than 5 %, the mechanics
/// is repeated with the viscosity of the new temperatures, up to `coupling_iterations` passes.
/// Isothermal runs do the mechanics only.
// the step's three results (the new state, its energy terms, its heat) are named where they
// are taken apart, one line below each call; a struct for them would be built to be unpacked
#[allow(clippy::type_complexity)]
pub(crate) fn coupled_step(
    d: &Droplet,
    tau: f64,
    p: &Problem,
    solver: &mut FlowSolver,
    heat_solver: &mut HeatSolver,
    times: &mut PhaseTimes,
) -> Result<(Droplet, StepEnergy, Option<heat::StepHeat>), String> {
    let (phys, num, isothermal) = (p.phys, p.num, p.isothermal);
    let mut mu = element_viscosity(d, phys, isothermal);
    let mut pass = 0;
    loop {
        let (mut nd, e) = step(d, tau, p, &mu, solver, times)?;
        if isothermal.is_some() {
            return Ok((nd, e, None));
        }
        let clock = Instant::now();
        let h = heat_step(d, &mut nd, tau, phys, &e.dissipation_W, heat_solver);
        times.heat_s += seconds_since(clock);
        let h = h?;
        pass += 1;
        // the viscosity of the new temperatures on the step's elements (the mesh's topology
        // is the step's: only the nodes moved)
        let mu_new = element_viscosity(&nd, phys, None);
        let moved = mu
            .iter()
            .zip(&mu_new)
            .any(|(a, b)| (b / a - 1.0).abs() > VISCOSITY_CHANGE_FOR_ANOTHER_PASS);
        if !moved || pass >= num.coupling_iterations {
            conduct_into_substrate(&mut nd, phys, tau);
            return Ok((nd, e, Some(h)));
        }
        mu = mu_new;
    }
}

/// After spreading: the mechanics frozen (mesh fixed), heat alone until the whole splat is
/// below the solidus or `t_solid_max_s` is reached (then `t_solid_end_s` stays unknown: the
/// spreading result stands). The step starts at `tau_s` and follows the largest nodal change
/// ΔT: ×(`heat_dT_K`/ΔT) within [0.5, 1.5] per step, at most `heat_dt_max_s`.
// the droplet, its physics and numerics, the step, the solver, and the four records the phase
// writes: each is the run loop's own, lent for the phase
#[allow(clippy::too_many_arguments)]
pub(crate) fn solidify(
    d: &mut Droplet,
    phys: &Physics,
    num: &Numerics,
    tau_s: f64,
    solver: &mut HeatSolver,
    budget: &mut HeatBudget,
    out: &mut Solidification,
    frames: &mut Frames,
    times: &mut PhaseTimes,
    progress: &dyn Fn(f64, f64),
) -> Result<(), String> {
    let zero = vec![0.0; d.mesh.x.len()];
    let hottest = |d: &Droplet| {
        d.thermal
            .temperature_K()
            .iter()
            .copied()
            .fold(f64::MIN, f64::max)
    };
    let start_max_K = hottest(d);
    let way_K = (start_max_K - phys.solidus_K).max(1e-9);
    let mut tau = tau_s.max(1e-12);
    d.v.iter_mut().for_each(|v| *v = [0.0, 0.0]);
    loop {
        let max_t = hottest(d);
        progress(d.t, ((start_max_K - max_t) / way_K).clamp(0.0, 1.0));
        if max_t < phys.solidus_K {
            out.t_solid_end_s = Some(d.t);
            return Ok(());
        }
        if d.t > num.t_solid_max_s {
            out.unfinished = Some(format!(
                "solidification not complete at {:.2e} s (t_solid_max_s; hottest node {max_t:.0} K)",
                num.t_solid_max_s
            ));
            return Ok(());
        }
        let mut nd = d.clone();
        nd.t = d.t + tau;
        let clock = Instant::now();
        let h = heat_step(d, &mut nd, tau, phys, &zero, solver);
        times.heat_s += seconds_since(clock);
        match h {
            Ok(h) => {
                conduct_into_substrate(&mut nd, phys, tau);
                out.surface_temperature_history
                    .push([nd.t, mean_surface_temperature_K(&nd)]);
                budget.to_substrate_J += h.convected_J;
                budget.radiated_J += h.radiated_J;
                let change = d
                    .thermal
                    .temperature_K()
                    .iter()
                    .zip(nd.thermal.temperature_K())
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                *d = nd;
                let clock = Instant::now();
                frames.offer(d);
                times.output_s += seconds_since(clock);
                out.heat_only_steps += 1;
                if out.t_solid_start_s.is_none()
                    && solid_fraction(d, phys) > out.initial_solid_fraction + SOLID_START_FRACTION
                {
                    out.t_solid_start_s = Some(d.t);
                }
                if out.t_first_node_solid_s.is_none() {
                    out.t_first_node_solid_s = first_node_solidified_s(d);
                }
                let (lo, hi) = HEAT_STEP_RATIO_BOUNDS;
                tau =
                    (tau * (num.heat_dT_K / change.max(1e-9)).clamp(lo, hi)).min(num.heat_dt_max_s);
            }
            Err(m) => {
                tau *= STEP_CUT;
                if tau < num.dt_min_s {
                    return Err(format!("heat-only phase: {m}"));
                }
            }
        }
    }
}

/// The earliest solidification time of the droplet's nodes (None while none has solidified):
/// checked after every step, so the first crossing is caught before a remesh can drop its node.
pub(crate) fn first_node_solidified_s(d: &Droplet) -> Option<f64> {
    d.solidified_s
        .iter()
        .copied()
        .filter(|t| t.is_finite())
        .reduce(f64::min)
}
