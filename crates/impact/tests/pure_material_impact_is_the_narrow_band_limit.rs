//! # A pure material's whole impact closes its heat budget and freezes as the 1 K band limit does
//!
//! Source: the enthalpy method (`impact::physics::heat`, Newton on the nodal enthalpies): with the nodal
//! enthalpy H as the state, T(H) is a function for any mushy width
//! down to a pure material (T_S = T_L = T_m, T flat at T_m while a node gives up its latent heat
//! q_L), so a pure material's impact is the limit of a narrowing band and must (1) keep the heat
//! budget closed, to round-off, like any other, and (2) freeze in the time a 1 K band takes. Issue
//! 26: the droplet carried T, and H(T) rebuilt each step put every node at the melting point
//! back to the liquid's H(T_m) = c T_m + q_L, so the latent heat released was thrown away
//! and released again; pure alumina closed its budget to 0.82 and froze in 85.6 µs against
//! 8.6 µs for a 20 K band.
//! Case: alumina (`data/materials/alumina.json`, T_m = 2327 K), d = 20 µm, 180 m/s, uniform
//! 2427 K (100 K of superheat), the default substrate heat sink (α_c = 10⁶ W/m²K, T_∞ = 1200
//! K) and gas (1800 K), on a d/12 initial mesh: spreading with its remeshes, then the heat-only
//! phase to complete solidification; against the same alumina with T_S = T_L − 1 K.
//! Tolerances: closure < 1e-10 of the heat out (measured 3.3e-13 pure, 6.7e-14 with the band:
//! the step conserves energy on the conserved nodal masses and the remesh transfers are
//! booked, so only round-off is left; the unfixed code measured 0.84 here). t_es within 5 % of
//! the band's (measured 8.885 against 8.782 µs, +1.2 %; at the default d/24 8.610 against 8.613
//! µs; the unfixed code froze in 84.9 µs, 10× late): the 1 K band holds the same latent heat at
//! most 1 K lower (a sensible heat c·1 K ≈ 1e-3 q_L) and its capacity c + q_L/1 K makes it
//! nearly as stiff as the plateau, but its remeshes carry T (`regrid::CarriedHeat`), which
//! through a band this narrow changes the enthalpy by 1.1 % of the heat out here (booked; 0.2 %
//! for the pure material's H), and both runs' t_es moves by ~1 % with round-off-level changes
//! (the band's moved 8.903 → 8.782 µs between two codes equal to round-off for it); 5 % is
//! well above that and far below the factor of ten a lost latent heat makes. The remeshes
//! (> 10, measured 75) and heat-only steps (> 50, measured 447) are asserted so that the case
//! exercises both paths the latent heat goes through (the transfer and the heat step); no
//! warning (the closure warning, `budget::HEAT_CLOSURE_WARNING_REL`, among them).
//! Cost: two runs, ~6 s each in release (one thread each).

use impact::io::particle::Particle;
use impact::io::scene::Settings;
use impact::numerics::Numerics;
use impact::run::outcome::Outcome;

const T0_K: f64 = 2427.0;

fn alumina() -> flight::Material {
    flight::Material::shipped("alumina").expect("alumina is shipped")
}

fn freeze(material: flight::Material) -> Outcome {
    let p = Particle::uniform(20e-6, 180.0, T0_K).with_material(material);
    let phys = Settings::default().prepare().unwrap().physics(&p);
    let num = Numerics {
        mesh_size_over_d: 1.0 / 12.0,
        ..Numerics::default()
    };
    p.solve(&phys, &num, false, 0)
        .unwrap_or_else(|m| panic!("{m}"))
}

#[test]
fn pure_alumina_closes_its_heat_budget_and_freezes_as_with_a_1_k_band() {
    let pure = alumina();
    assert_eq!(pure.solidus_K, pure.liquidus_K, "alumina is pure");
    let band = flight::Material {
        solidus_K: pure.liquidus_K - 1.0,
        ..pure
    };
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| freeze(pure));
        let b = s.spawn(|| freeze(band));
        (a.join().unwrap(), b.join().unwrap())
    });
    let mut t_es = vec![];
    for (name, o) in [("pure", &a), ("1 K band", &b)] {
        let heat = o.stats.heat_budget.expect("a thermal run");
        let s = o.solidification.as_ref().expect("a thermal run");
        eprintln!(
            "{name}: xi {:.4}, t_s {:.3e} s, t_es {:?} s, closure {:.2e}, remesh term {:.2e} of the heat out, {} remeshes, {} heat-only steps",
            o.xi,
            o.t_spread_s,
            s.t_solid_end_s,
            heat.closure_rel_error(),
            heat.remesh_J / (heat.to_substrate_J + heat.radiated_J),
            o.stats.remeshes,
            s.heat_only_steps
        );
        assert!(
            heat.closure_rel_error() < 1e-10,
            "{name}: heat budget closure {:e}",
            heat.closure_rel_error()
        );
        assert!(
            o.stats.remeshes > 10,
            "{name}: {} remeshes",
            o.stats.remeshes
        );
        assert!(
            s.heat_only_steps > 50,
            "{name}: {} heat-only steps",
            s.heat_only_steps
        );
        assert!(
            o.stats.warnings.is_empty(),
            "{name}: warnings {:?}",
            o.stats.warnings
        );
        t_es.push(
            s.t_solid_end_s
                .unwrap_or_else(|| panic!("{name}: not solidified ({:?})", s.unfinished)),
        );
    }
    let rel = t_es[0] / t_es[1] - 1.0;
    assert!(
        rel.abs() < 0.05,
        "t_es pure {:e} s against 1 K band {:e} s: {rel:+.3}",
        t_es[0],
        t_es[1]
    );
}
