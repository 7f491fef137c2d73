//! # A conducting substrate receives exactly the splat's heat and slows its freezing by its effusivity
//!
//! Source: the paper's Fig. 11 (a zirconia and a steel substrate under the contact resistance
//! R_c = 1/α_c = 10⁻⁶ m²K/W against the heat sink α_c = 10⁶ W/m²K) and conservation of energy.
//! Case: Table III n = 1 on a d/12 mesh, thermal, to complete solidification, for the heat sink,
//! steel (λ = 18 W/mK) and zirconia (2 W/mK).
//! Asserted:
//! - the substrate receives what the splat's heat budget sends it (1e-9 relative: the same
//!   fluxes, summed in another order) and holds it, less what left through its bottom (1e-9);
//! - the splat's heat budget still closes (< 1e-6; measured ~1e-14);
//! - spreading is the heat sink's within 0.5 % (the paper: "spreading and cooling down until
//!   solidification are little affected by the nature of the substrate"; measured 0.01-0.1 %);
//! - the end of solidification orders by the substrate's effusivity e = √(λρc): the heat sink
//!   (e → ∞) first, then steel (e = 8 040 W s^½/m²K), then zirconia (2 356) — a warmer substrate surface
//!   under the same resistance draws less heat.

use impact::io::particle::Particle;
use impact::numerics::Numerics;
use impact::physics::model::Physics;
use impact::physics::substrate::SubstrateMaterial;

fn freeze(substrate: Option<SubstrateMaterial>) -> impact::run::outcome::Outcome {
    let phys = Physics {
        substrate,
        ..Physics::default()
    };
    let num = Numerics {
        mesh_size_over_d: 1.0 / 12.0,
        ..Numerics::default()
    };
    Particle::uniform(20e-6, 180.0, 3400.0)
        .solve(&phys, &num, false, 0)
        .unwrap_or_else(|m| panic!("{m}"))
}

#[test]
fn substrate_heat_is_booked_and_freezing_orders_by_effusivity() {
    // the three runs at once
    let [sink, steel, zirconia] = std::thread::scope(|s| {
        [
            None,
            Some(SubstrateMaterial::steel()),
            Some(SubstrateMaterial::zirconia()),
        ]
        .map(|m| s.spawn(move || freeze(m)))
        .map(|h| h.join().unwrap())
    });
    let t_es = |o: &impact::run::outcome::Outcome| {
        o.solidification.as_ref().unwrap().t_solid_end_s.unwrap()
    };
    for o in [&steel, &zirconia] {
        let s = o.droplet.substrate.as_ref().unwrap();
        let sent = o.stats.heat_budget.unwrap().to_substrate_J;
        assert!(
            (s.received_J / sent - 1.0).abs() < 1e-9,
            "{} against {sent}",
            s.received_J
        );
        let held = s.excess_enthalpy_J() + s.lost_bottom_J;
        assert!(
            (held / s.received_J - 1.0).abs() < 1e-9,
            "{held} against {}",
            s.received_J
        );
        assert!(o.stats.heat_budget.unwrap().closure_rel_error() < 1e-6);
        assert!(
            (o.xi / sink.xi - 1.0).abs() < 5e-3,
            "ξ {} against {}",
            o.xi,
            sink.xi
        );
    }
    assert!(sink.droplet.substrate.is_none());
    assert!(
        t_es(&sink) < t_es(&steel) && t_es(&steel) < t_es(&zirconia),
        "t_es sink {:.3e}, steel {:.3e}, zirconia {:.3e}",
        t_es(&sink),
        t_es(&steel),
        t_es(&zirconia)
    );
}
