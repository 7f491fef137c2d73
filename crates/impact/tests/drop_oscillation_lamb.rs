//! # Small l = 2 oscillation of a free drop — Lamb (1932) frequency and viscous damping, and
//! backward Euler's numerical damping ω²τ/2
//!
//! Source: H. Lamb, *Hydrodynamics*, 6th ed. (1932), §275 (frequency) and §355 (damping):
//! `ω² = l(l−1)(l+2) σ/(ρR³)`, amplitude decay rate `γ = (l−1)(2l+1) ν/R²`, for l = 2:
//! ω² = 8σ/(ρR³), γ = 5ν/R². Lamb's damping is the small-viscosity limit of Prosperetti's
//! initial-value solution (J. Fluid Mech. 100 (1980) 333); here ν/(ωR²) = 0.011. Backward Euler
//! on an oscillator of frequency ω damps each step by 1/√(1 + ω²τ²), a decay rate ω²τ/2 for
//! ωτ ≪ 1; BDF2's is O(ω⁴τ³), negligible here.
//! Goal: surface tension (both curvatures, semi-implicit), inertia and viscosity together give
//! the right capillary dynamics, and the time schemes add the damping their analysis says.
//! Geometry: drop R = 10 µm, mesh d/12, deformed to r = R(1 + ε P₂(cos θ)), ε = 0.04, at rest,
//! no substrate. Parameters: ρ = 5550 kg/m³, σ = 0.5 N/m, μ = 5 mPa s (A chosen for it at
//! 3400 K); period 2π/ω = 7.4 µs; 2.2 periods in steps of 10 ns (1/740 of a period).
//! The viscosity is chosen so that the free-surface vorticity layer, √(2ν/ω) = 1.5 µm, is
//! resolved: at μ = 1 mPa s (0.65 µm, unresolved by d/12) the measured damping was 10× Lamb's and
//! fell with refinement.
//! Measured: the polar radius r_p(t) = z_top − z_centre; frequency from its zero crossings about
//! the mean, damping from the ratio of successive extrema. Under BDF2 the damping is converged
//! in step and mesh: 3.690 / 3.693 / 3.694e4 1/s at τ = 20 / 10 / 5 ns (d/20), 3.715 / 3.693 /
//! 3.685 / 3.683e4 at d/12 / 20 / 30 / 40 (τ = 10 ns); backward Euler's falls with τ towards it,
//! 4.379 / 4.038 / 3.866e4.
//! Tolerances: frequency within 3 % (measured −1.6 %: the O((ν/ωR²)^½) viscous correction and
//! the O(ε²) nonlinear shift); damping within 20 % of Lamb's (measured −17.5 %). The converged
//! model damps less than Lamb's limit by more than the ~10 % the O((ν/ωR²)^½) correction
//! suggests, and this is not explained. The +4 % this test measured under backward Euler at
//! τ = 10 ns was the scheme's numerical damping on top of the same deficit. Backward Euler's
//! damping less BDF2's within 10 % of ω²τ/2 = 3.5e3 1/s (measured −0.9 % at d/12).

mod common;

use impact::numerics::{FlowScheme, Numerics};
use impact::physics::model::Physics;
use impact::run::momentum::advance;

/// (measured angular frequency, measured decay rate, Lamb's ω, Lamb's γ) under `scheme`.
fn oscillation(scheme: FlowScheme, tau: f64) -> (f64, f64, f64, f64) {
    let (radius, eps) = (10e-6, 0.04);
    let mu = 5e-3;
    let phys = Physics {
        viscosity_A_mPa_s: mu * 1e3 / (4620.0f64 / 3400.0).exp(),
        ..Physics::default()
    };
    assert!((phys.viscosity_Pa_s(3400.0) - mu).abs() < 1e-12);
    let num = Numerics {
        mesh_size_over_d: 1.0 / 12.0,
        flow_scheme: scheme,
        ..Numerics::default()
    };
    let mut d = common::l2_deformed_drop(radius, eps, &phys, &num);
    let omega = (8.0 * phys.surface_tension_N_m / (phys.density_kg_m3 * radius.powi(3))).sqrt();
    let gamma = 5.0 * mu / phys.density_kg_m3 / radius.powi(2);
    let top = (0..d.mesh.x.len())
        .filter(|&i| d.mesh.x[i][0] == 0.0)
        .max_by(|&a, &b| d.mesh.x[a][1].total_cmp(&d.mesh.x[b][1]))
        .unwrap();
    let bottom = (0..d.mesh.x.len())
        .filter(|&i| d.mesh.x[i][0] == 0.0)
        .min_by(|&a, &b| d.mesh.x[a][1].total_cmp(&d.mesh.x[b][1]))
        .unwrap();
    let periods = 2.2;
    let steps = (periods * 2.0 * std::f64::consts::PI / omega / tau) as usize;
    let mut series = vec![];
    for k in 0..steps {
        let (zt, zb) = (d.mesh.x[top][1], d.mesh.x[bottom][1]);
        series.push((k as f64 * tau, 0.5 * (zt - zb)));
        d = advance(d, 2.0 * radius, &phys, &num, Some(3400.0), tau, 1).unwrap();
    }
    let mean = series.iter().map(|s| s.1).sum::<f64>() / series.len() as f64;
    let crossings: Vec<f64> = series
        .windows(2)
        .filter(|w| (w[0].1 - mean) * (w[1].1 - mean) < 0.0)
        .map(|w| w[0].0 + (mean - w[0].1) / (w[1].1 - w[0].1) * (w[1].0 - w[0].0))
        .collect();
    assert!(crossings.len() >= 4, "{crossings:?}");
    let half_period =
        (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let omega_num = std::f64::consts::PI / half_period;
    // extrema between crossings
    let extrema: Vec<f64> = crossings
        .windows(2)
        .map(|w| {
            series
                .iter()
                .filter(|s| s.0 > w[0] && s.0 < w[1])
                .map(|s| (s.1 - mean).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let decay =
        (extrema[0] / extrema[extrema.len() - 1]).ln() / ((extrema.len() - 1) as f64 * half_period);
    (omega_num, decay, omega, gamma)
}

#[test]
fn l2_oscillation_has_lambs_frequency_and_damping() {
    let (omega_num, decay, omega, gamma) = oscillation(FlowScheme::Bdf2, 1e-8);
    eprintln!("omega {omega_num:.4e} vs Lamb {omega:.4e} ({:+.2} %); damping {decay:.3e} vs Lamb {gamma:.3e} 1/s ({:+.1} %)", 100.0 * (omega_num / omega - 1.0), 100.0 * (decay / gamma - 1.0));
    assert!(
        (omega_num / omega - 1.0).abs() < 0.03,
        "frequency {omega_num} vs {omega}"
    );
    assert!(
        (decay / gamma - 1.0).abs() < 0.2,
        "damping {decay} vs {gamma}"
    );
}

#[test]
fn backward_euler_adds_a_damping_of_omega_squared_tau_over_two() {
    let tau = 1e-8;
    let (_, bdf2, _, _) = oscillation(FlowScheme::Bdf2, tau);
    let (omega_num, backward_euler, _, _) = oscillation(FlowScheme::BackwardEuler, tau);
    let expected = omega_num * omega_num * tau / 2.0;
    let added = backward_euler - bdf2;
    eprintln!("backward Euler {backward_euler:.4e}, BDF2 {bdf2:.4e} 1/s: added {added:.3e} against ω²τ/2 = {expected:.3e} ({:+.1} %)", 100.0 * (added / expected - 1.0));
    assert!(
        (added / expected - 1.0).abs() < 0.1,
        "added damping {added} vs {expected}"
    );
}
