//! # A whole thermal impact closes its heat budget and releases the latent heat ρ q_L V
//!
//! Source: conservation of energy (docs/design.md, "Heat with phase change"; the issue's
//! acceptance): over the spreading and the heat-only phase that follows, heat to the substrate +
//! radiation = enthalpy lost + viscous dissipation (+ what remeshing and cut-off sheets changed,
//! booked apart); a particle that starts fully molten and ends fully solid releases exactly its
//! latent heat ρ q_L V.
//! Case: Table III n = 1 (20 µm, 180 m/s, 3400 K, α_c = 10⁶ W/m²K, T_∞ = 1200 K, T_G = 1800 K) on
//! a d/12 initial mesh, to complete solidification; each node's solidification time (Fig. 10)
//! lies between the first solidification and t_es.
//! Tolerances: heat budget closure < 1e-10 of the heat out (measured 4.6e-14: the step is
//! exactly conservative on the conserved nodal masses, the remesh transfers are booked); the
//! remesh term (what carrying T by projection does to the enthalpy, nonlinear in T through the
//! latent heat) below 2e-3 of the heat out (measured 6.0e-4); the heat that left through the
//! boundary, net of the dissipation and the remesh term, equal to the sensible heat lost (from
//! the final temperatures) plus ρ q_L V₀ within 0.5 % (the volume the mesh keeps, ≤ 0.5 %);
//! solidification ending after spreading and starting before it ends.
//! What each bound catches (from the measured budget): the remesh term booked with the wrong
//! sign leaves a closure of 1.2e-3; a balance without the latent heat misses by 47 %.
use impact::io::particle::Particle;
use impact::numerics::Numerics;
use impact::physics::model::Physics;

#[test]
fn reference_impact_freezes_with_a_closed_heat_budget_and_its_latent_heat_released() {
    let phys = Physics::default();
    let num = Numerics {
        mesh_size_over_d: 1.0 / 12.0,
        ..Numerics::default()
    };
    let o = Particle::uniform(20e-6, 180.0, 3400.0)
        .solve(&phys, &num, false, 0)
        .unwrap_or_else(|m| panic!("{m}"));
    let v0 = o.volume_initial_m3;
    let heat = o.stats.heat_budget.unwrap();
    let s = o.solidification.unwrap();
    let out = heat.to_substrate_J + heat.radiated_J;
    eprintln!(
        "xi {:.4}, t_s {:.3e}, t_ss {:?}, t_es {:?}, heat {heat:?}, closure {:.2e}, remesh/out {:.1e}",
        o.xi,
        o.t_spread_s,
        s.t_solid_start_s,
        s.t_solid_end_s,
        heat.closure_rel_error(),
        heat.remesh_J / out
    );
    assert!(
        heat.closure_rel_error() < 1e-10,
        "heat budget closure {}",
        heat.closure_rel_error()
    );
    assert!(
        heat.remesh_J.abs() < 2e-3 * out,
        "remesh term {:e} of the heat out",
        heat.remesh_J / out
    );
    let (t_ss, t_es) = (s.t_solid_start_s.unwrap(), s.t_solid_end_s.unwrap());
    assert!(
        t_ss < t_es && t_es > o.t_spread_s,
        "t_ss {t_ss:e}, t_es {t_es:e}, t_s {:e}",
        o.t_spread_s
    );
    let m = phys.material();
    let final_t = o.droplet.thermal.temperature_K();
    assert!(final_t.iter().all(|&t| t < m.solidus_K));
    // every node, molten at impact, has its solidification time, within [first, last] of the
    // run's (the last crossing sets t_es, to within the step that crossed)
    let times = &o.droplet.solidified_s;
    assert!(
        times.iter().all(|t| t.is_finite()),
        "a node without a solidification time"
    );
    let (lo, hi) = times
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), &t| (a.min(t), b.max(t)));
    assert!(
        lo > 0.0 && lo <= t_ss * 1.01 && hi <= t_es && hi > 0.9 * t_es,
        "times {lo:e}..{hi:e}, t_ss {t_ss:e}, t_es {t_es:e}"
    );
    // the heat that left through the boundary (net of what the flow dissipated into it and the
    // remesh term) is the sensible heat the final temperatures lost plus the latent heat of the
    // whole initial volume: the budget's fluxes against the material's enthalpy law
    let volumes = impact::physics::heat::lumped_volumes(&o.droplet.mesh).unwrap();
    let sensible = m.density_kg_m3
        * m.specific_heat_J_kgK
        * volumes
            .iter()
            .zip(final_t)
            .map(|(v, t)| v * (3400.0 - t))
            .sum::<f64>();
    let latent = m.density_kg_m3 * m.latent_heat_J_kg * v0;
    let left = out + heat.remesh_J + heat.splashed_J - heat.dissipation_J;
    assert!(
        ((left - sensible - latent) / left).abs() < 5e-3,
        "heat out {left:e} = sensible {sensible:e} + latent {latent:e}?"
    );
}
