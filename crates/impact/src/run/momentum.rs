//! One flow step: the momentum balance with contact and friction, and its energy terms.
//!
//! Linearly implicit step of the time scheme (`crate::run::flow_scheme`: BDF2 by default,
//! backward Euler, eq. (16)-(17) with a = 0, b = 1, c = 0, d = 1, on the first step of a mesh or
//! by choice), assembled on the scheme's geometry X* (Xⁿ under backward Euler; the iteration of
//! eq. (18)-(19) with the gradient (19) reduces to one linear solve per contact/friction iterate
//! because the penalty viscous operator is linear in v):
//!
//! ```text
//! (α₀M/τ + D̄(μ) + τ_x S_σ + K) V^{n+1} = M V̂/τ + F_σ(X*; X̂) + K V_target      X^{n+1} = X̂ + τ_x V^{n+1}
//! ```
//!
//! (backward Euler: α₀ = 1, τ_x = τ, V̂ = Vⁿ, X̂ = Xⁿ),
//! with M the consistent mass of the mesh's reference configuration (Lagrangian: mass moves with
//! the nodes; evaluating it on the deformed geometry made the near-axis nodes unstable), D̄ the
//! viscous + penalty + grad-div matrix (`flow`), S_σ, F_σ the semi-implicit surface tension (`surface`) and
//! K the diagonal contact hypermatrix of eq. (23):
//! - normal penalty (eq. (20)) `F_n = −k_n (v_z − v_target)` on nodes in contact, v_target = 0
//!   on the substrate; a node joins when its new position would come within
//!   `contact_gap_over_d`·d of z = 0 (no air film is modelled; at remeshing, gas pockets under
//!   the lamella lower than `pocket_height_over_d`·d are closed likewise), keeps at most its approach
//!   speed (`landing_velocity`) and is placed on z = 0 (a midside node only with both ends of
//!   its edge, `hold_midsides_beside_free_ends`); k_n is `contact_factor` times the
//!   node's diagonal of the rest of the matrix (tied to the local stiffness; docs/design.md,
//!   "Contact and friction");
//! - regularised Coulomb friction (eq. (21)-(22)) `F_t = −k_t v_r`, `k_t = min(c_f |F_n|/|v_r|,
//!   k_max)`, k_max = `sticking_factor` k_n, with F_n and v_r of the previous iterate of the same
//!   step (of the previous step at the first); `max_contact_iterations` solves per step cover the
//!   growth of the contact set and this fixed point. The default wall is no-slip (`Wall`:
//!   k_t = k_max, no iteration needed).

use crate::droplet::{edge_on_substrate, PreviousStep};
use crate::droplet::{element_viscosity, local, quad_form, Droplet};
use crate::fe::flow::{element_nodes, element_pressure, viscous_matrix, volumetric_matrix};
use crate::fe::linsys::{CholeskySolver, DofMap, SlotPattern};
use crate::fe::mesh::{edges_with_midsides, Side};
use crate::fe::surface::{surface_tension_load, surface_tension_load_of, surface_tension_matrix};
use crate::numerics::{
    ContactLine, Factorization, FlowScheme, Numerics, FRICTION_SETTLED_FLOOR_M_S,
    FRICTION_SETTLED_REL, FRICTION_SPEED_FLOOR_M_S,
};
use crate::physics::model::{Physics, Wall};
use crate::run::flow_scheme::StepFormula;
use crate::run::outcome::{seconds_since, PhaseTimes};
use crate::run::problem::Problem;
use std::time::Instant;

/// Per-step energy terms.
#[derive(Default)]
pub(crate) struct StepEnergy {
    pub(crate) dissipated: f64,
    pub(crate) friction: f64,
    pub(crate) contact: f64,
    pub(crate) numerical: f64,
    /// Viscous dissipation power shared to the nodes (W), the heat source Φ_i.
    pub(crate) dissipation_W: Vec<f64>,
    /// Forward-error estimate of the flow solves (‖δ‖∞/‖v‖∞ of one refinement).
    pub(crate) solve_error: f64,
    /// Largest miss of a contact node's prescribed normal velocity over the step,
    /// τ |v_z − v_target|, relative to the smallest edge of the mesh.
    pub(crate) contact_violation: f64,
}

/// The flow discretisation of one mesh: its dofs (the axis nodes' radial velocity fixed), the
/// system's pattern and each element's slots in it. Built once per mesh; a step on the same
/// mesh reuses it, and the Cholesky analysis with it.
struct FlowPattern {
    tri: Vec<[usize; 6]>,
    on_axis: Vec<bool>,
    map: DofMap,
    pattern: SlotPattern,
    /// Element k's entry (a, b) of its local dofs (2·node + component): its slot, or
    /// `NO_SLOT` above the diagonal or in a prescribed dof's row or column.
    element_slots: Vec<[u32; 144]>,
    /// The mesh's boundary edges (their nodes) and each one's slots as an element's: entry
    /// (a, b) of its local dofs (2·node + component), for surface tension.
    edge_slots: Vec<([usize; 3], [u32; 36])>,
}

const NO_SLOT: u32 = u32::MAX;

impl FlowPattern {
    fn of(d: &Droplet) -> FlowPattern {
        let on_axis = d.mesh.axis_nodes();
        let map = DofMap::new(d.mesh.x.len(), |i, c| {
            if on_axis[i] && c == 0 {
                Some(0.0)
            } else {
                None
            }
        });
        let dofs = |t: &[usize; 6]| -> [Option<usize>; 12] {
            std::array::from_fn(|a| map.index[t[a / 2]][a % 2])
        };
        let cliques: Vec<Vec<usize>> = d
            .mesh
            .tri
            .iter()
            .map(|t| dofs(t).into_iter().flatten().collect())
            .collect();
        let pattern = SlotPattern::from_cliques(map.n, cliques.iter().map(|c| c.as_slice()));
        let element_dofs: Vec<[Option<usize>; 12]> = d.mesh.tri.iter().map(dofs).collect();
        let element_slots = pattern.element_slots(&element_dofs);
        let edge_dofs: Vec<[Option<usize>; 6]> = d
            .mesh
            .boundary
            .iter()
            .map(|(e, _)| std::array::from_fn(|a| map.index[e[a / 2]][a % 2]))
            .collect();
        let edge_slots = d
            .mesh
            .boundary
            .iter()
            .map(|(e, _)| *e)
            .zip(pattern.element_slots(&edge_dofs))
            .collect();
        FlowPattern {
            tri: d.mesh.tri.clone(),
            on_axis,
            map,
            pattern,
            element_slots,
            edge_slots,
        }
    }

    /// Whether this is the discretisation of `d`'s mesh.
    fn fits(&self, d: &Droplet) -> bool {
        self.tri == d.mesh.tri && self.on_axis == d.mesh.axis_nodes()
    }
}

/// The flow solver of a run: the discretisation of the current mesh and the Cholesky solver
/// with its kept factor.
pub(crate) struct FlowSolver {
    pub(crate) cholesky: CholeskySolver,
    mesh: Option<FlowPattern>,
}

impl FlowSolver {
    pub(crate) fn of(kind: Factorization) -> FlowSolver {
        FlowSolver {
            cholesky: CholeskySolver::of(kind),
            mesh: None,
        }
    }
}

/// One flow step of size τ under `num.flow_scheme`; returns the new droplet or why it failed. Assembly,
/// the contact iterations and the update are apart (`assemble`, `solve_with_contact`,
/// `advance_nodes`); `times` books each phase's wall time.
pub(crate) fn step(
    d: &Droplet,
    tau: f64,
    p: &Problem,
    mu: &[f64],
    solver: &mut FlowSolver,
    times: &mut PhaseTimes,
) -> Result<(Droplet, StepEnergy), String> {
    let (diameter, phys, num) = (p.diameter_m, p.phys, p.num);
    check_viscosity(d, mu)?;
    let clock = Instant::now();
    let FlowSolver { cholesky, mesh } = solver;
    if !mesh.as_ref().is_some_and(|m| m.fits(d)) {
        *mesh = Some(FlowPattern::of(d));
    }
    let flow = mesh.as_ref().unwrap();
    let formula = StepFormula::of(num.flow_scheme, d, tau);
    let system = assemble(d, tau, &formula, phys, num, mu, flow)?;
    times.assembly_s += seconds_since(clock);
    cholesky.refine = true;
    cholesky.forward_error_estimate = 0.0;
    let clock = Instant::now();
    let (factor_s, solve_s) = (cholesky.factorization_s, cholesky.solve_s);
    let contact = solve_with_contact(d, diameter, &formula, phys, num, &system, cholesky)?;
    let factor_s = cholesky.factorization_s - factor_s;
    let solve_s = cholesky.solve_s - solve_s;
    times.factorization_s += factor_s;
    times.solves_s += solve_s;
    times.contact_s += seconds_since(clock) - factor_s - solve_s;
    let mut energy = element_energies(d, tau, &formula, &system.element_ops, &contact.v);
    energy.solve_error = cholesky.forward_error_estimate;
    let keep_history = num.flow_scheme == FlowScheme::Bdf2;
    let new = advance_nodes(
        d,
        tau,
        &formula,
        &flow.on_axis,
        contact,
        &mut energy,
        keep_history,
    )?;
    Ok((new, energy))
}

/// Refuses a viscosity that is not finite and positive, naming the element.
fn check_viscosity(d: &Droplet, mu: &[f64]) -> Result<(), String> {
    let Some(k) = mu.iter().position(|m| !(m.is_finite() && *m > 0.0)) else {
        return Ok(());
    };
    let c = d.mesh.tri[k].map(|i| d.mesh.x[i]);
    Err(format!(
        "viscosity {:e} Pa s (not finite and positive) in the element at r = {:.3e} m, z = {:.3e} m",
        mu[k],
        (c[0][0] + c[1][0] + c[2][0]) / 3.0,
        (c[0][1] + c[1][1] + c[2][1]) / 3.0
    ))
}

/// The assembled flow system of a step without its contact terms: the values in the mesh's
/// pattern and the load, the diagonal (the contact penalties scale with it) and each element's
/// viscous and volumetric matrix (the step's dissipation uses it).
struct FlowSystem<'a> {
    flow: &'a FlowPattern,
    values: Vec<f64>,
    rhs: Vec<f64>,
    diag: Vec<f64>,
    element_ops: Vec<ElementOps>,
}

/// An element's viscous plus volumetric (penalty and grad-div) matrix.
type ElementOps = [[f64; 12]; 12];

/// Terms (1)-(4) of the step: inertia, viscosity, penalty (+ grad-div), and the semi-implicit
/// surface tension, added into the values of the mesh's pattern; the operators on the formula's
/// geometry X*, the inertia with its α₀ and history V̂ (`crate::run::flow_scheme`).
fn assemble<'a>(
    d: &Droplet,
    tau: f64,
    formula: &StepFormula<'_>,
    phys: &Physics,
    num: &Numerics,
    mu: &[f64],
    flow: &'a FlowPattern,
) -> Result<FlowSystem<'a>, String> {
    let (mesh, x, map) = (&d.mesh, &formula.geometry, &flow.map);
    let alpha0 = formula.alpha0;
    let mut values = vec![0.0; flow.pattern.nnz()];
    let mut rhs = vec![0.0; map.n];
    let mut diag = vec![0.0; map.n];
    let mut element_ops = Vec::with_capacity(mesh.tri.len());
    for (k, t) in mesh.tri.iter().enumerate() {
        let qp = crate::fe::fem::quadrature(&element_nodes(x, t)).map_err(|q| q.to_string())?;
        let m = d.mass[k];
        let mut kvp = viscous_matrix(&qp, mu[k]); // (1) viscous
        let kp = volumetric_matrix(&qp, num.penalty_factor * mu[k], num.grad_div_factor * mu[k]); // (2) penalty and grad-div
        for i in 0..12 {
            for j in 0..12 {
                kvp[i][j] += kp[i][j];
            }
        }
        let vn = local(&formula.history_v, t);
        let slots = &flow.element_slots[k];
        for a in 0..12 {
            let Some(i) = map.index[t[a / 2]][a % 2] else {
                continue;
            };
            rhs[i] += (0..12).map(|b| m[a][b] / tau * vn[b]).sum::<f64>(); // (3) inertia
            for b in 0..12 {
                let ke = alpha0 * m[a][b] / tau + kvp[a][b];
                let (nb, cb) = (t[b / 2], b % 2);
                if slots[12 * a + b] != NO_SLOT {
                    values[slots[12 * a + b] as usize] += ke;
                } else if map.index[nb][cb].is_none() {
                    rhs[i] -= ke * map.prescribed[nb][cb];
                }
                if a == b {
                    diag[i] += ke;
                }
            }
        }
        element_ops.push(kvp);
    }
    let mut system = FlowSystem {
        flow,
        values,
        rhs,
        diag,
        element_ops,
    };
    add_surface_tension(d, formula, phys, &mut system);
    Ok(system)
}

/// Term (4): surface tension on the free surface, semi-implicit: the new positions X̂ + τ_x V
/// in the weak form on the surface of the formula's geometry X* (backward Euler: both Xⁿ);
/// edges lying on the substrate carry none.
fn add_surface_tension(
    d: &Droplet,
    formula: &StepFormula<'_>,
    phys: &Physics,
    system: &mut FlowSystem<'_>,
) {
    let (mesh, x, tau) = (&d.mesh, &formula.geometry, formula.tau_x);
    let (map, pattern) = (&system.flow.map, &system.flow.pattern);
    for (k, (e, side)) in mesh.boundary.iter().enumerate() {
        if *side != Side::Surface {
            continue;
        }
        // the edge's slots, kept with the mesh's pattern (looked up if the edge is not its k-th)
        let kept = system
            .flow
            .edge_slots
            .get(k)
            .filter(|(nodes, _)| nodes == e);
        let slot_of = |a: usize, c: usize, b: usize, c2: usize, i: usize, j: usize| match kept {
            Some((_, slots)) => slots[6 * (2 * a + c) + 2 * b + c2] as usize,
            None => pattern.slot(i, j).expect("an edge lies in an element"),
        };
        let sigma = if edge_on_substrate(&d.in_contact, e) {
            0.0
        } else {
            phys.surface_tension_N_m
        };
        let xe = [x[e[0]], x[e[1]], x[e[2]]];
        let f = if formula.order == 1 {
            surface_tension_load(&xe, sigma)
        } else {
            let p = &formula.history_x;
            surface_tension_load_of(&xe, &[p[e[0]], p[e[1]], p[e[2]]], sigma)
        };
        let ks = surface_tension_matrix(&xe, sigma, tau);
        for a in 0..3 {
            for c in 0..2 {
                let Some(i) = map.index[e[a]][c] else {
                    continue;
                };
                system.rhs[i] += f[a][c];
                for b in 0..3 {
                    for c2 in 0..2 {
                        let kv = ks[2 * a + c][2 * b + c2];
                        match map.index[e[b]][c2] {
                            Some(j) if j <= i => {
                                system.values[slot_of(a, c, b, c2, i, j)] += kv;
                            }
                            _ => {}
                        }
                    }
                }
                system.diag[i] += ks[2 * a + c][2 * a + c];
            }
        }
    }
}

/// The velocities of a step with its contact set: the nodes in contact at the end, those of
/// the last solve, and their normal and friction penalties.
struct ContactSolution {
    v: Vec<[f64; 2]>,
    contact: Vec<bool>,
    constrained: Vec<bool>,
    k_n: Vec<f64>,
    k_t: Vec<f64>,
    /// The contact line is held by the Bernstein floor (`ContactLine::Floored`).
    floored: bool,
}

/// Term (5): contact and friction, iterated on the contact set (nodes join as they come within
/// the gap) and on the regularised friction's fixed point, up to `max_contact_iterations`
/// solves.
fn solve_with_contact(
    d: &Droplet,
    diameter: f64,
    formula: &StepFormula<'_>,
    phys: &Physics,
    num: &Numerics,
    system: &FlowSystem<'_>,
    solver: &mut CholeskySolver,
) -> Result<ContactSolution, String> {
    let (x, map, diag) = (&formula.history_x, &system.flow.map, &system.diag);
    let (pattern, tau_x) = (&system.flow.pattern, formula.tau_x);
    let mut contact = d.in_contact.clone();
    let mut v;
    let mut k_n = vec![0.0; x.len()];
    let mut k_t = vec![0.0; x.len()];
    let mut iterations = 0;
    let mut iterate: Option<Vec<[f64; 2]>> = None;
    // the contact set of the last solve (nodes added after it are captured within the gap)
    let mut constrained = contact.clone();
    loop {
        iterations += 1;
        // contact touches the diagonal only: the pattern is the mesh's whatever the set
        let mut values = system.values.clone();
        let mut rhs = system.rhs.clone();
        for i in 0..x.len() {
            if !contact[i] {
                continue;
            }
            let iz = map.index[i][1].unwrap();
            k_n[i] = num.contact_factor * diag[iz];
            let target = landing_velocity(x[i][1], d.v[i][1], tau_x);
            values[pattern.diag_slot(iz)] += k_n[i]; // eq. (20)
            rhs[iz] += k_n[i] * target;
            if let Some(ir) = map.index[i][0] {
                // F_n and v_t of the previous iterate (of the previous step at the first)
                let (fn_i, vt) = match &iterate {
                    Some(vi) => (
                        k_n[i] * (target - vi[i][1]),
                        vi[i][0].abs().max(FRICTION_SPEED_FLOOR_M_S),
                    ),
                    None => (
                        d.contact_force[i],
                        d.v[i][0].abs().max(FRICTION_SPEED_FLOOR_M_S),
                    ),
                };
                let kmax = num.sticking_factor * num.contact_factor * diag[ir];
                k_t[i] = match phys.wall {
                    Wall::NoSlip => kmax, // the sticking limit of eq. (22)
                    Wall::Coulomb { friction } => (friction * fn_i.abs() / vt).min(kmax), // eq. (21)-(22)
                };
                values[pattern.diag_slot(ir)] += k_t[i];
            }
        }
        let sol = solver
            .solve_in_pattern(pattern, &values, &rhs)
            .map_err(|e| e.0)?;
        v = map.expand(&sol);
        constrained.clone_from(&contact);
        let gap = num.contact_gap_over_d * diameter;
        let mut joining: Vec<bool> = (0..x.len())
            .map(|i| !contact[i] && x[i][1] + tau_x * v[i][1] < gap)
            .collect();
        if num.contact_line == ContactLine::Floored {
            hold_midsides_beside_free_ends(&d.mesh.tri, &contact, &mut joining);
        }
        let mut added = false;
        for i in (0..x.len()).filter(|&i| joining[i]) {
            contact[i] = true;
            added = true;
        }
        // iterate the regularised friction on the current normal forces until k_t settles
        let friction_settled = matches!(phys.wall, Wall::NoSlip | Wall::Coulomb { friction: 0.0 })
            || iterate.as_ref().is_some_and(|vi: &Vec<[f64; 2]>| {
                (0..x.len()).filter(|&i| contact[i]).all(|i| {
                    (v[i][0] - vi[i][0]).abs()
                        <= FRICTION_SETTLED_REL * v[i][0].abs().max(FRICTION_SETTLED_FLOOR_M_S)
                })
            });
        iterate = Some(v.clone());
        if (!added && friction_settled) || iterations >= num.max_contact_iterations {
            break;
        }
    }
    Ok(ContactSolution {
        v,
        contact,
        constrained,
        k_n,
        k_t,
        floored: num.contact_line == ContactLine::Floored,
    })
}

/// Keeps out of the joining nodes every edge's midside node whose edge does not land whole: a
/// midside node joins with both its ends only (in contact or joining). Placed on z = 0 beside
/// an end at height z_b, it would bow the quadratic edge under the substrate to −z_b/8 (the
/// edge through heights 0, 0, z_b), whatever the step size, and invert the thin element at
/// the contact line (isothermal Table III n = 10, a Table IV two-layer run at d/28): on the
/// free surface, and on an interior edge rising from the substrate to a node within twice
/// the gap.
fn hold_midsides_beside_free_ends(tri: &[[usize; 6]], contact: &[bool], joining: &mut [bool]) {
    for t in tri {
        for (m, a, b) in edges_with_midsides(t) {
            let landed = |k: usize| contact[k] || joining[k];
            if joining[m] && !(landed(a) && landed(b)) {
                joining[m] = false;
            }
        }
    }
}

/// The step's viscous dissipation (and its power shared to the nodes as the heat source) and
/// its numerical dissipation (`StepFormula::numerical_dissipation`), element by element.
fn element_energies(
    d: &Droplet,
    tau: f64,
    formula: &StepFormula<'_>,
    element_ops: &[ElementOps],
    v: &[[f64; 2]],
) -> StepEnergy {
    let mut energy = StepEnergy {
        dissipation_W: vec![0.0; d.mesh.x.len()],
        ..StepEnergy::default()
    };
    for (k, t) in d.mesh.tri.iter().enumerate() {
        let (m, kvp) = (&d.mass[k], &element_ops[k]);
        let (a, b) = (local(v, t), local(&d.v, t));
        let power = quad_form(kvp, &a, &a);
        energy.dissipated += tau * power;
        energy.numerical += formula.numerical_dissipation(m, &a, &b, &local(&formula.history_v, t));
        // shared as the lumped capacity is (diagonal of the element mass)
        let diag: [f64; 6] = std::array::from_fn(|n| m[2 * n][2 * n]);
        let total: f64 = diag.iter().sum();
        for n in 0..6 {
            energy.dissipation_W[t[n]] += power * diag[n] / total;
        }
    }
    energy
}

/// The new droplet: nodes moved with the new velocity, Xⁿ⁺¹ = X̂ + τ_x Vⁿ⁺¹ (contact nodes
/// placed on z = 0, axis nodes on r = 0), contact forces and the contact and friction work
/// booked, the step kept as the history when `keep_history`; refuses an inverted element.
fn advance_nodes(
    d: &Droplet,
    tau: f64,
    formula: &StepFormula<'_>,
    on_axis: &[bool],
    c: ContactSolution,
    energy: &mut StepEnergy,
    keep_history: bool,
) -> Result<Droplet, String> {
    let (x, v, tau_x) = (&formula.history_x, &c.v, formula.tau_x);
    let mut new = d.clone();
    let h_min = d.mesh.min_edge();
    for i in 0..x.len() {
        new.mesh.x[i][0] = x[i][0] + tau_x * v[i][0];
        new.mesh.x[i][1] = x[i][1] + tau_x * v[i][1];
        if c.contact[i] {
            let target = landing_velocity(x[i][1], d.v[i][1], tau_x);
            if c.constrained[i] {
                energy.contact_violation = energy
                    .contact_violation
                    .max(tau_x * (v[i][1] - target).abs() / h_min);
            }
            new.contact_force[i] = -c.k_n[i] * (v[i][1] - target);
            // work of the contact force over the step, −τ F_n v_z: it includes the landing of the
            // node onto z = 0 (target ≠ 0), the inelastic loss of its normal momentum
            energy.contact += tau * c.k_n[i] * (v[i][1] - target) * v[i][1];
            energy.friction += tau * c.k_t[i] * v[i][0].powi(2);
            new.mesh.x[i][1] = 0.0;
        } else {
            new.contact_force[i] = 0.0;
        }
        if on_axis[i] {
            new.mesh.x[i][0] = 0.0;
        }
    }
    // `ContactLine::Floored`: an edge leaving the contact keeps its midside node at or above the
    // Bernstein floor, a quarter of its ends' heights, so the quadratic edge stays above the
    // substrate (a midside node held out of the contact, `hold_midsides_beside_free_ends`,
    // would otherwise sink under it: 25-70 nm in the runs it stopped)
    for t in d.mesh.tri.iter().filter(|_| c.floored) {
        for (m, a, b) in edges_with_midsides(t) {
            if !c.contact[m] && (c.contact[a] || c.contact[b]) {
                let floor = 0.25 * (new.mesh.x[a][1] + new.mesh.x[b][1]);
                if new.mesh.x[m][1] < floor {
                    new.mesh.x[m][1] = floor;
                }
            }
        }
    }
    new.v = c.v;
    new.in_contact = c.contact;
    new.t = d.t + tau;
    new.previous = keep_history.then(|| {
        std::sync::Arc::new(PreviousStep {
            x: d.mesh.x.clone(),
            v: d.v.clone(),
            tau_s: tau,
        })
    });
    // the new geometry must be valid
    for t in &new.mesh.tri {
        crate::fe::fem::quadrature(&element_nodes(&new.mesh.x, t))
            .map_err(|q| format!("element inverted at r = {:.3e} m, z = {:.3e} m", q.r, q.z))?;
    }
    Ok(new)
}

/// Normal velocity a node in contact is held to: 0 on the substrate; a node captured within the
/// gap above it keeps at most its own approach speed, `max(−z/τ, min(v_z, 0))`, and is placed on
/// z = 0 at the end of the step. (Landing it within the step, −z/τ, pulled nodes down at
/// hundreds of m/s when τ was small: the contact force then did positive work of ~8 % of the
/// initial kinetic energy over an impact, lost again as numerical dissipation.)
pub(crate) fn landing_velocity(z_m: f64, v_z_m_s: f64, tau_s: f64) -> f64 {
    (-z_m / tau_s).max(v_z_m_s.min(0.0))
}

/// Advances `steps` fixed steps of size `tau` without remeshing or a stop criterion (for
/// verification of the step itself).
pub fn advance(
    mut d: Droplet,
    diameter: f64,
    phys: &Physics,
    num: &Numerics,
    isothermal: Option<f64>,
    tau: f64,
    steps: usize,
) -> Result<Droplet, String> {
    let mut solver = FlowSolver::of(num.factorization);
    let mut times = PhaseTimes::default();
    for _ in 0..steps {
        let mu = element_viscosity(&d, phys, isothermal);
        let p = Problem {
            diameter_m: diameter,
            phys,
            num,
            isothermal,
        };
        d = step(&d, tau, &p, &mu, &mut solver, &mut times)?.0;
    }
    Ok(d)
}

/// Element pressures (Pa) of the droplet for a given viscosity field.
pub fn pressures(d: &Droplet, mu: &[f64], num: &Numerics) -> Vec<f64> {
    d.mesh
        .tri
        .iter()
        .enumerate()
        .map(|(k, t)| {
            let qp = crate::fe::fem::quadrature(&element_nodes(&d.mesh.x, t)).expect("valid mesh");
            let ve = [
                d.v[t[0]], d.v[t[1]], d.v[t[2]], d.v[t[3]], d.v[t[4]], d.v[t[5]],
            ];
            element_pressure(&qp, num.penalty_factor * mu[k], &ve)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A triangle a, b, c (0, 1, 2) with midside nodes ab 3, bc 4, ca 5, a in contact: with b
    /// and c free, no midside node joins however close it comes; with b joining, ab's does;
    /// bc's and ca's (c free) never.
    #[test]
    fn a_midside_node_lands_only_with_both_ends_of_its_edge() {
        let tri = [[0, 1, 2, 3, 4, 5]];
        let contact = [true, false, false, false, false, false];
        let mut joining = [false, false, false, true, true, true];
        hold_midsides_beside_free_ends(&tri, &contact, &mut joining);
        assert_eq!(joining, [false; 6]);
        let mut joining = [false, true, false, true, true, true];
        hold_midsides_beside_free_ends(&tri, &contact, &mut joining);
        assert_eq!(joining, [false, true, false, true, false, false]);
    }
}
