//! Wall time of the reference impact (n = 1 of Table III, isothermal, sticking contact) to the
//! end of spreading (isothermal), and with heat to complete solidification, at the default
//! numerics: `cargo bench -p impact --bench reference_impact`.
//! Three samples of one run each (a run is several seconds); quote the median.

use impact::io::particle::Particle;
use impact::numerics::Numerics;
use impact::physics::model::Physics;

fn main() {
    divan::main();
}

#[divan::bench(sample_count = 3, sample_size = 1)]
fn reference_case_to_end_of_spreading() -> f64 {
    isothermal_reference_xi(&Numerics::default())
}

/// ξ of the isothermal reference (sticking contact) with the numerics `num`.
fn isothermal_reference_xi(num: &Numerics) -> f64 {
    let phys = Physics {
        wall: impact::physics::model::Wall::NoSlip,
        ..Physics::default()
    };
    Particle::uniform(20e-6, 180.0, 3400.0)
        .solve(&phys, num, true, 0)
        .unwrap()
        .xi
}

/// The same impact with heat, to the complete solidification of the splat (t_es ≈ 7.7 µs):
/// spreading coupled to conduction, then the heat-only phase.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn reference_case_thermal_to_complete_solidification() -> f64 {
    thermal_reference_t_es(&Numerics::default())
}

/// t_es of the thermal reference with the numerics `num`.
fn thermal_reference_t_es(num: &Numerics) -> f64 {
    Particle::uniform(20e-6, 180.0, 3400.0)
        .solve(&Physics::default(), num, false, 0)
        .unwrap()
        .solidification
        .and_then(|s| s.t_solid_end_s)
        .unwrap()
}

/// The factorisation study: the isothermal reference with each Cholesky variant
/// (`Numerics::factorization`); ξ equal to the 8th digit, the supernodal default 1.01-1.06×
/// faster on the whole run in two sittings (docs/studies.md, "Speed (impact)").
#[divan::bench(sample_count = 3, sample_size = 1, args = [
    impact::numerics::Factorization::Simplicial,
    impact::numerics::Factorization::Supernodal,
])]
fn reference_case_by_factorization(kind: impact::numerics::Factorization) -> f64 {
    isothermal_reference_xi(&Numerics {
        factorization: kind,
        ..Numerics::default()
    })
}

/// The numerics of a bench argument "SCHEME C": the flow scheme by its key (`numerics.flow_scheme`)
/// and the Courant number, the rest the defaults.
fn numerics_of(scheme_and_courant: &str) -> Numerics {
    let (scheme, courant) = scheme_and_courant.split_once(' ').unwrap();
    Numerics {
        flow_scheme: serde_json::from_value(serde_json::Value::from(scheme)).unwrap(),
        courant: courant.parse().unwrap(),
        ..Numerics::default()
    }
}

/// The flow-scheme study at equal accuracy: the isothermal reference under backward Euler at
/// C = 0.2 (the default before BDF2), at C = 0.05 (where its ξ comes within 3e-4 of the
/// step-converged value) and under BDF2 at C = 0.3 (the default, within 5e-5;
/// data/studies/impact-flow-scheme.csv).
#[divan::bench(sample_count = 3, sample_size = 1, args = ["backward-euler 0.2", "backward-euler 0.05", "bdf2 0.3"])]
fn reference_case_by_flow_scheme(scheme_and_courant: &str) -> f64 {
    isothermal_reference_xi(&numerics_of(scheme_and_courant))
}

/// The same with heat, to complete solidification: backward Euler at C = 0.2 against BDF2 at
/// C = 0.3.
#[divan::bench(sample_count = 3, sample_size = 1, args = ["backward-euler 0.2", "bdf2 0.3"])]
fn reference_case_thermal_by_flow_scheme(scheme_and_courant: &str) -> f64 {
    thermal_reference_t_es(&numerics_of(scheme_and_courant))
}

/// The heat solves' Cholesky variant (`Numerics::heat_factorization`): the thermal reference
/// to complete solidification with each (docs/studies.md, "Speed (impact)").
#[divan::bench(sample_count = 5, sample_size = 1, args = [
    impact::numerics::Factorization::Simplicial,
    impact::numerics::Factorization::Supernodal,
])]
fn reference_case_thermal_by_heat_factorization(kind: impact::numerics::Factorization) -> f64 {
    thermal_reference_t_es(&Numerics {
        heat_factorization: kind,
        ..Numerics::default()
    })
}

/// One heat step alone on the splat of the isothermal reference at the end of spreading (the
/// mesh the heat solves of a run see: thin and long, ~900 elements), its nodes at 3000 K above
/// 1 µm and 2500 K below, with each Cholesky variant of the heat solves: the factorisations
/// without the flow's chaos around them (a whole run's step sequence moves with the heat's
/// round-off, which makes the whole-run bench above too noisy to rank the variants).
#[divan::bench(sample_count = 40, sample_size = 5, args = [
    impact::numerics::Factorization::Auto,
    impact::numerics::Factorization::Simplicial,
    impact::numerics::Factorization::Supernodal,
])]
fn heat_step_by_factorization(bencher: divan::Bencher, kind: impact::numerics::Factorization) {
    use impact::physics::heat::{self, HeatNumerics, HeatSolver, Thermal};
    let material = flight::Material::zirconia();
    let splat = Particle::uniform(20e-6, 180.0, 3400.0)
        .solve(&Physics::default(), &Numerics::default(), true, 0)
        .unwrap()
        .droplet;
    let faces = impact::run::coupling::thermal_faces(&splat, &Physics::default());
    let mass: Vec<f64> = heat::lumped_volumes(&splat.mesh)
        .unwrap()
        .iter()
        .map(|v| v * material.density_kg_m3)
        .collect();
    let temperatures: Vec<f64> = splat
        .mesh
        .x
        .iter()
        .map(|p| if p[1] > 1e-6 { 3000.0 } else { 2500.0 })
        .collect();
    let state = Thermal::from_temperatures(&material, &temperatures);
    let mut solver = HeatSolver::of(kind);
    bencher.bench_local(|| {
        heat::step(
            &splat.mesh,
            &mass,
            &state,
            1e-8,
            &material,
            &faces,
            &[],
            &HeatNumerics::default(),
            &mut solver,
        )
        .unwrap()
        .1
        .newton_iterations
    });
}
