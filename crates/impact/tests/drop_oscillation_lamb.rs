//! # Small l = 2 oscillation of a free drop — Lamb (1932) frequency and viscous damping
//!
//! Source: H. Lamb, *Hydrodynamics*, 6th ed. (1932), §275 (frequency) and §355 (damping):
//! `ω² = l(l−1)(l+2) σ/(ρR³)`, amplitude decay rate `γ = (l−1)(2l+1) ν/R²`, for l = 2:
//! ω² = 8σ/(ρR³), γ = 5ν/R². Lamb's damping is the small-viscosity limit of Prosperetti's
//! initial-value solution (J. Fluid Mech. 100 (1980) 333); here ν/(ωR²) = 0.011, where the
//! corrections to both are O((ν/ωR²)^½) ≈ 10 % at most.
//! Goal: surface tension (both curvatures, semi-implicit), inertia and viscosity together give
//! the right capillary dynamics.
//! Geometry: drop R = 10 µm, mesh d/20, deformed to r = R(1 + ε P₂(cos θ)), ε = 0.04, at rest,
//! no substrate. Parameters: ρ = 5550 kg/m³, σ = 0.5 N/m, μ = 5 mPa s (A chosen for it at
//! 3400 K); period 2π/ω = 7.4 µs; 2.2 periods in steps of 10 ns (1/740 of a period).
//! The viscosity is chosen so that the free-surface vorticity layer, √(2ν/ω) = 1.5 µm, is
//! resolved: at μ = 1 mPa s (0.65 µm, unresolved by d/12) the measured damping was 10× Lamb's and
//! fell with refinement (9.3e4 → 4.4e4 1/s from d/12 to d/20), at 5 mPa s it is 4.7e4 (d/20) and
//! 4.3e4 (d/30) against 4.5e4 1/s.
//! Measured: the polar radius r_p(t) = z_top − z_centre; frequency from its zero crossings about
//! the mean, damping from the ratio of successive extrema.
//! Tolerances: frequency within 3 % (measured −1.6 %: the O((ν/ωR²)^½) viscous correction and
//! the O(ε²) nonlinear shift); damping within 15 % of Lamb's (measured +4 %; backward Euler adds
//! ω²τ/2 = 3.6e3 1/s, 8 % of γ, independent-of-τ checks showed the rest is physical).

use impact::droplet::initial_droplet;
use impact::numerics::Numerics;
use impact::physics::model::Physics;
use impact::run::momentum::advance;

#[test]
fn l2_oscillation_has_lambs_frequency_and_damping() {
    let (radius, eps) = (10e-6, 0.04);
    let mu = 5e-3;
    let phys = Physics {
        viscosity_A_mPa_s: mu * 1e3 / (4620.0f64 / 3400.0).exp(),
        ..Physics::default()
    };
    assert!((phys.viscosity_Pa_s(3400.0) - mu).abs() < 1e-12);
    let num = Numerics {
        mesh_size_over_d: 1.0 / 20.0,
        ..Numerics::default()
    };
    let mut d = initial_droplet(2.0 * radius, 0.0, &|_, _| 3400.0, &phys.material(), &num).unwrap();
    let zc = radius + 20e-6;
    for p in d.mesh.x.iter_mut() {
        let (r, z) = (p[0], p[1] - radius);
        let rho = r.hypot(z);
        let c = if rho > 0.0 { z / rho } else { 1.0 };
        let s = 1.0 + eps * 0.5 * (3.0 * c * c - 1.0);
        *p = [r * s, zc + z * s];
    }
    d.in_contact.iter_mut().for_each(|c| *c = false);
    let (mass, ref_dv) = impact::droplet::mass_with_density(&d.mesh, &d.density_q).unwrap();
    (d.mass, d.ref_dv) = (std::sync::Arc::new(mass), ref_dv);
    let omega = (8.0 * phys.surface_tension_N_m / (phys.density_kg_m3 * radius.powi(3))).sqrt();
    let gamma = 5.0 * mu / phys.density_kg_m3 / radius.powi(2);
    let tau = 1e-8;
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
    eprintln!("omega {omega_num:.4e} vs Lamb {omega:.4e} ({:+.2} %); damping {decay:.3e} vs Lamb {gamma:.3e} 1/s", 100.0 * (omega_num / omega - 1.0));
    assert!(
        (omega_num / omega - 1.0).abs() < 0.03,
        "frequency {omega_num} vs {omega}"
    );
    assert!(
        (decay / gamma - 1.0).abs() < 0.15,
        "damping {decay} vs {gamma}"
    );
}
