//! # A whole impact conserves volume through every remesh and closes its energy budget
//!
//! Source: incompressibility (the revolved volume is an invariant) and the energy identity of the
//! flow step: initial kinetic + surface energy = final kinetic + surface energy + viscous
//! (penalty and grad-div) dissipation + friction + contact work + the scheme's own dissipation
//! (the inertia's work less the change of kinetic energy) + the kinetic energy changed by
//! remeshing transfers.
//! Goal: the bounds over the reference impact (n = 1 of Table III, isothermal).
//! Geometry and parameters: d = 20 µm, V = 180 m/s, T_0 = 3400 K, mesh d/16 (coarse, for CI),
//! no-slip contact (the default; Coulomb slip forms a sheet, see the README).
//! Tolerances: final |ΔV/V| < 0.5 % (the issue's); the steps' own drift, restored at each remesh
//! and summed in absolute value, < 2 % (measured ~0.9 % at d/24: the penalty's compressibility
//! and nodes placed on z = 0 from the capture gap); energy closure < 2 % of the initial kinetic
//! energy (the issue's; measured 0.3-0.5 %); the kinetic energy the remeshing transfers change
//! < 2 % of the initial (measured 0.4 %; 17 % before the grad-div term, which keeps the
//! quadrature-point volumes that the P0 penalty let drift); the run must finish with ξ between
//! the flattened-sphere bound 1.26 (eq. (39)) and Madejski's 4.44.
//! Not enforced exactly, so checked over 24 frames: the drift of one remesh interval < 1e-3
//! (measured 2.9e-4 at d/16, 4.7e-4 under backward Euler; `Numerics::max_volume_drift` stops a run only at 2e-2); no node
//! below the substrate after a step (z ≥ 0 exactly: captured nodes are placed on it, measured 0),
//! and within `REMESH_PENETRATION_M` of it right after a remesh; no-slip contact nodes at rest tangentially over the frames a
//! step made, |v_r| < 5e-5 V (the tangential penalty's slip, measured 2.6e-6 V; 4.8e-6 V under backward Euler; a contact penalty 10⁻³ of the default slips at 3.5e-3 V and fails). A frame taken
//! right after a remesh holds projected velocities on its new contact nodes (up to 0.2 V at the
//! contact line, under either scheme, with 20, 25 or 30 frames instead of 24): it is left out
//! of the slip test.

use impact::io::particle::Particle;

/// How far below the substrate a node of a freshly remeshed state may lie: the remesher's
/// volume offset moves free outline points along their normals and does not stop at z = 0
/// (measured −1.45e-10 m under BDF2 at d/16; an open defect, the node starts the next step in
/// contact and is placed on the substrate by it). 1e-9 m is 7× that and a quarter of the capture
/// gap (`contact_gap_over_d`·d = 4e-9 m here): a remesher that lost the substrate would put nodes
/// far below it.
const REMESH_PENETRATION_M: f64 = 1e-9;
use impact::numerics::Numerics;
use impact::physics::model::Physics;

#[test]
fn reference_impact_keeps_its_volume_and_closes_its_energy_budget() {
    let num = Numerics {
        mesh_size_over_d: 1.0 / 16.0,
        ..Numerics::default()
    };
    let phys = Physics {
        wall: impact::physics::model::Wall::NoSlip,
        ..Physics::default()
    };
    let o = Particle::uniform(20e-6, 180.0, 3400.0)
        .solve(&phys, &num, true, 24)
        .unwrap();
    eprintln!(
        "xi {:.4} t_s {:.3e} volume {:.2e} restored {:.2e} closure {:.2e} remeshes {} budget {:?}",
        o.xi,
        o.t_spread_s,
        o.stats.volume_rel_error,
        o.stats.volume_restored_rel,
        o.stats.energy_budget.closure_rel_error(),
        o.stats.remeshes,
        o.stats.energy_budget
    );
    assert!(
        o.stats.volume_rel_error.abs() < 5e-3,
        "volume error {}",
        o.stats.volume_rel_error
    );
    assert!(
        o.stats.volume_restored_rel < 2e-2,
        "volume restored {}",
        o.stats.volume_restored_rel
    );
    assert!(
        o.stats.energy_budget.closure_rel_error() < 0.02,
        "{:?}",
        o.stats.energy_budget
    );
    assert!(
        o.stats.energy_budget.remesh_J.abs() < 0.02 * o.stats.energy_budget.initial_kinetic_J,
        "{:?}",
        o.stats.energy_budget
    );
    // conditions the solver imposes by penalty, not exactly, over the recorded frames; the
    // slip over the frames a step made (a frame taken right after a remesh carries velocities
    // projected onto its new contact nodes, which the next step holds: tens of m/s at the
    // contact line, its contact forces still zero)
    let (mut lowest, mut lowest_remeshed, mut slip) = (0.0f64, 0.0f64, 0.0f64);
    for f in &o.frames {
        let stepped = f.contact_force.iter().any(|&c| c != 0.0);
        for (i, p) in f.mesh.x.iter().enumerate() {
            if stepped {
                lowest = lowest.min(p[1]);
            } else {
                lowest_remeshed = lowest_remeshed.min(p[1]);
            }
            if f.in_contact[i] && stepped {
                slip = slip.max(f.v[i][0].abs());
            }
        }
    }
    eprintln!(
        "per-remesh drift {:.2e}, lowest z {lowest:.2e} m, contact-node slip {:.2e} V over {} frames",
        o.stats.max_remesh_volume_change,
        slip / 180.0,
        o.frames.len()
    );
    assert!(
        o.stats.max_remesh_volume_change < 1e-3,
        "per-remesh drift {}",
        o.stats.max_remesh_volume_change
    );
    assert!(lowest >= 0.0, "a node below the substrate: z = {lowest:e}");
    assert!(
        lowest_remeshed >= -REMESH_PENETRATION_M,
        "a remeshed node below the substrate: z = {lowest_remeshed:e}"
    );
    assert!(slip < 5e-5 * 180.0, "contact nodes slip at {slip} m/s");
    assert!(o.stats.sheet.is_none(), "{:?}", o.stats.sheet);
    assert!(o.xi > 1.26 && o.xi < 4.44, "xi {}", o.xi);
}
