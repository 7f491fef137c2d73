//! # ξ of the reference impact is pinned by self-convergence: n = 1, isothermal
//!
//! Source: the mesh × Courant-number convergence study of Table III n = 1
//! (`cargo run --release -p impact --example convergence -- mesh OUT.csv`,
//! data/studies/impact-convergence.csv, BDF2): over d/12-d/48 × C = 0.4 / 0.3 / 0.15, ξ lies in
//! 3.2626-3.2665; at C ≤ 0.3 in 3.2626-3.2647, and the finest run (d/48, C = 0.15) gives 3.2631.
//! Under backward Euler the same study gave 3.2649 for its finest run (d/48, C = 0.1), 3.4e-4
//! above the step-converged 3.2637 of the flow-scheme study (docs/studies.md, "Time scheme of
//! the flow").
//! Case: n = 1 of Table III isothermal (20 µm, 180 m/s, 3400 K, μ(3400 K) of eq. (37), no-slip),
//! at d/16, d/20 and d/24 (the default) × C = 0.3 (the default) and 0.15: six runs, ~35 s of CPU.
//! Asserted: every run's ξ within ±0.3 % of the finest run's 3.2631 (the band the issue asks of a
//! converged result at the defaults; the study's C ≤ 0.3 runs lie within −0.02 … +0.05 % of it),
//! and halving the Courant number moves ξ by less than 0.3 % on every mesh. What the band can
//! see: a change of the viscosity of ~2 % or more (breakage tried under backward Euler: A × 1.03
//! gives ξ −0.48 % on d/16 and fails), and any broken term of the momentum balance; the runs at
//! C = 0.4, 5e-4 to 1.05e-3 from the finest, stay inside. Measured: −0.015 … +0.056 % over the six runs.

use impact::io::particle::Particle;
use impact::numerics::Numerics;
use impact::physics::model::Physics;

/// The finest run of the convergence study (d/48, C = 0.15, BDF2).
const XI_FINEST: f64 = 3.2631;
/// The band around it a converged ξ at the defaults must lie in.
const BAND: f64 = 3e-3;

fn xi(mesh_over_d: f64, courant: f64) -> f64 {
    let phys = Physics::default();
    let num = Numerics {
        mesh_size_over_d: mesh_over_d,
        courant,
        ..Numerics::default()
    };
    Particle::uniform(20e-6, 180.0, 3400.0)
        .solve(&phys, &num, true, 0)
        .unwrap_or_else(|m| panic!("{m}"))
        .xi
}

#[test]
fn reference_impact_xi_over_three_meshes_and_two_courant_numbers() {
    let meshes = [1.0 / 16.0, 1.0 / 20.0, 1.0 / 24.0];
    let runs: Vec<(f64, f64, f64)> = std::thread::scope(|s| {
        let handles: Vec<_> = meshes
            .iter()
            .flat_map(|&h| [(h, 0.3), (h, 0.15)])
            .map(|(h, c)| s.spawn(move || (h, c, xi(h, c))))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for &(h, c, x) in &runs {
        eprintln!(
            "d/{:.0}, C = {c}: ξ = {x:.5} ({:+.3} % from {XI_FINEST})",
            1.0 / h,
            100.0 * (x / XI_FINEST - 1.0)
        );
        assert!(
            (x / XI_FINEST - 1.0).abs() < BAND,
            "d/{:.0}, C = {c}: ξ = {x}",
            1.0 / h
        );
    }
    for pair in runs.chunks(2) {
        let (a, b) = (pair[0].2, pair[1].2);
        assert!(
            (a / b - 1.0).abs() < BAND,
            "halving C on d/{:.0}: {a} → {b}",
            1.0 / pair[0].0
        );
    }
}
