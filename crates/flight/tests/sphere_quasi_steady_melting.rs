//! # Inward melting of a sphere at small Stefan number — quasi-steady limit
//!
//! Source: the quasi-steady (Ste → 0) solution of inward phase change in a sphere, e.g.
//! Alexiades & Solomon (1993) §3.3; Riley, Smith & Poots, Int. J. Heat Mass Transfer 17 (1974)
//! 1507 (whose expansion shows the correction is O(Ste)). With the surface at T_w and the core at
//! T_m, steady conduction through the melt shell s < r < R gives
//! `λ ΔT t = ρ q_L [R³/6 − (R s²/2 − s³/3)] / R`, and complete melting at `ρ q_L R²/(6 λ ΔT)`.
//! Goal: the melting sphere (curvature, both surface and front) against a closed form; the
//! deviation must vanish linearly as Ste → 0 (the physics), not stay at a floor (a bug).
//! Geometry: R = 20 µm, pure material (T_S = T_L = 2880 K) of zirconia properties, 200 intervals.
//! Initial/boundary: solid at T_m (H at the solidus), T(R) = T_m + ΔT with Ste = cΔT/q_L.
//! Parameters: Ste ∈ {0.005, 0.01, 0.02}; compared at t = t_melt/2.
//! Tolerances: |s − s_qs|/R < 1.5 Ste (the O(Ste) correction, with room for its coefficient);
//! deviation ratio between Ste = 0.02 and 0.005 within [2.5, 6] (linear scaling gives 4).

mod common;
use common::*;
use flight::solver::{Initial, Problem};
use flight::surface::SurfaceCondition;
use flight::{Material, Method};

const R: f64 = 20e-6;
const T_M: f64 = 2880.0;

/// Front radius from the quasi-steady relation at time t (bisection on s).
fn quasi_steady_front(m: &Material, superheat: f64, t: f64) -> f64 {
    let k = m.conductivity_W_mK * superheat * t * R / (m.density_kg_m3 * m.latent_heat_J_kg);
    let g = |s: f64| R.powi(3) / 6.0 - (R * s * s / 2.0 - s.powi(3) / 3.0) - k;
    let (mut lo, mut hi) = (0.0, R);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

fn deviation(stefan: f64) -> f64 {
    let m = Material {
        liquidus_K: T_M,
        ..material()
    };
    let superheat = stefan * m.latent_heat_J_kg / m.specific_heat_J_kgK;
    let t_melt = flight::analytical::sphere_quasi_steady_melt_time(
        m.density_kg_m3,
        m.latent_heat_J_kg,
        R,
        m.conductivity_W_mK,
        superheat,
    );
    let t = 0.5 * t_melt;
    let surf = SurfaceCondition::Temperature(T_M + superheat);
    let p = Problem::new(
        &m,
        R,
        &surf,
        Method::Enthalpy,
        settings(200, 1.0, 1.0, Some(t / 4000.0)),
    )
    .unwrap();
    let h0 = vec![m.specific_heat_J_kgK * T_M; p.grid.nodes()];
    let sol = p.run_from(Initial::Enthalpy(&h0), 0.0, t).unwrap();
    let s_num = R * (1.0f64 - sol.liquid_volume_fraction(&m)).cbrt();
    (s_num - quasi_steady_front(&m, superheat, t)).abs() / R
}

#[test]
fn melting_sphere_approaches_the_quasi_steady_front_linearly_in_stefan_number() {
    let devs: Vec<f64> = [0.005, 0.01, 0.02].iter().map(|&s| deviation(s)).collect();
    for (d, s) in devs.iter().zip([0.005, 0.01, 0.02]) {
        assert!(*d < 1.5 * s, "Ste={s}: deviation {d}");
    }
    eprintln!("deviations {devs:?}");
    let ratio = devs[2] / devs[0];
    assert!(
        (2.5..6.0).contains(&ratio),
        "deviations {devs:?}, ratio {ratio}"
    );
}
