//! # Properties of whole impacts on random admissible inputs (proptest)
//!
//! Source: conservation of volume (near-incompressible flow on a remeshed Lagrangian mesh), the
//! second law for a viscous splat (after contact, kinetic energy only goes into dissipation and
//! surface energy), and the solver's contract that an accepted step never inverts an element.
//! Random isothermal impacts: d 15-40 µm, V 80-220 m/s, A 5-50 mPa s (Re ≈ 40-1100, the viscous
//! range the paper simulates), mesh d/10, to the end of spreading. 6 cases (a few seconds each).
//! Asserted, with the reasons for the tolerances:
//! - volume error < 0.5 % (the whole-impact bound of `whole_impact_volume_and_energy`);
//! - kinetic energy never rises by more than 2 % of the initial between iterations: remeshing
//!   changes it by ≲ 1 % (grad-div study, `data/studies/impact-grad-div.csv`) and surface tension
//!   can return surface energy (≲ 0.5 % of the initial kinetic energy at We > 500);
//! - kinetic energy at the end below 10⁻⁴ of the initial (the stop criterion) and finite;
//! - every frame's elements keep their corner orientation (positive signed area).

use impact::io::particle::Particle;
use impact::numerics::Numerics;
use impact::physics::model::Physics;
use proptest::prelude::*;

#[path = "../../../tests/shared/proptest_seed.rs"]
mod seed;

proptest! {
    #![proptest_config(seed::config(6))]

    #[test]
    fn random_impacts_keep_volume_lose_kinetic_energy_and_never_invert(
        d_um in 15.0f64..40.0,
        v in 80.0f64..220.0,
        a in 5.0f64..50.0,
    ) {
        let phys = Physics { viscosity_A_mPa_s: a, ..Physics::default() };
        let num = Numerics { mesh_size_over_d: 0.1, ..Numerics::default() };
        let d = d_um * 1e-6;
        let o = Particle::uniform(d, v, 3400.0)
            .solve(&phys, &num, true, 6)
            .map_err(TestCaseError::fail)?;
        prop_assert!(o.stats.volume_rel_error.abs() < 5e-3, "volume {}", o.stats.volume_rel_error);
        let ke0 = o.stats.energy_budget.initial_kinetic_J;
        for w in o.kinetic_history.windows(2) {
            prop_assert!(w[1][1] <= w[0][1] + 0.02 * ke0,
                "kinetic energy rose from {:.3e} to {:.3e} J at t = {:.3e} s (KE0 {ke0:.3e})", w[0][1], w[1][1], w[1][0]);
        }
        prop_assert!(o.stats.energy_budget.kinetic_J.is_finite() && o.stats.energy_budget.kinetic_J <= 1e-4 * ke0 * 1.000001);
        for f in &o.frames {
            for t in &f.mesh.tri {
                let (p, q, r) = (f.mesh.x[t[0]], f.mesh.x[t[1]], f.mesh.x[t[2]]);
                let area = (q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1]);
                prop_assert!(area > 0.0, "inverted element at t = {:.3e} s", f.t);
            }
        }
    }
}
