//! # Sphere with a prescribed surface temperature — Carslaw & Jaeger §9.3 (Bi → ∞)
//!
//! Source: Carslaw & Jaeger (1959) §9.3, eq. (4): θ = Σ 2(−1)^{n+1} e^{−n²π²Fo} sin(nπr/R)/(nπr/R).
//! Goal: the Dirichlet surface node and the spherical finite volumes converge at second order
//! in space although the initial data jump at the surface.
//! Geometry: sphere R = 20 µm, zirconia, no phase change (T ≤ 1300 K).
//! Initial/boundary: T = 300 K inside, T(R, t) = 1300 K for t > 0.
//! Parameters: Fo ∈ {0.05, 0.1, 0.3}; backward Euler with 20,000 steps, so that the time error
//! (≈ 1e-5 of the difference, measured by halving) stays below the spatial error of the finest grid.
//! Tolerances: observed order ≥ 1.8; finest-grid error (64 intervals) < 2e-3 of the difference.

mod common;
use common::*;
use flight::analytical::sphere_convective_theta;
use flight::surface::SurfaceCondition;
use flight::Method;

const R: f64 = 20e-6;

fn max_error(fourier: f64, cells: usize) -> f64 {
    let m = material();
    let t_end = fourier * R * R / m.diffusivity_m2_s();
    let surf = SurfaceCondition::Temperature(1300.0);
    let sol = solve(
        &m,
        R,
        &surf,
        Method::Enthalpy,
        settings(cells, 1.0, 1.0, Some(t_end / 20000.0)),
        300.0,
        t_end,
    );
    sol.grid
        .r
        .iter()
        .zip(&sol.temperature_K)
        .map(|(r, t)| {
            ((t - 1300.0) / (300.0 - 1300.0)
                - sphere_convective_theta(f64::INFINITY, r / R, fourier, 2000))
            .abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn second_order_in_space_with_a_prescribed_surface_temperature() {
    for fourier in [0.05, 0.1, 0.3] {
        let errors: Vec<f64> = [8, 16, 32, 64]
            .iter()
            .map(|&n| max_error(fourier, n))
            .collect();
        let order = observed_order(&errors);
        assert!(
            order >= 1.8,
            "Fo={fourier}: order {order:.2}, errors {errors:?}"
        );
        assert!(errors[3] < 2e-3, "Fo={fourier}: {errors:?}");
    }
}
