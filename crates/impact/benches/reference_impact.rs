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
    let num = Numerics::default();
    let phys = Physics::default();
    Particle::uniform(20e-6, 180.0, 3400.0)
        .solve(&phys, &num, false, 0)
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
