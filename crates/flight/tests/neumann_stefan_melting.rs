//! # Two-phase Neumann melting of a half-space — Carslaw & Jaeger §11.2
//!
//! Source: Carslaw & Jaeger (1959) §11.2; Alexiades & Solomon (1993) §2.2 (equal phase
//! properties); closed form in `flight::analytical::neumann_*`.
//! Goal: the enthalpy method melts a pure material (solidus = liquidus) at the Neumann rate,
//! converging with the grid; the latent heat is neither lost nor smeared.
//! Geometry: a sphere of R = 0.1 m whose surface layer stands in for the half-space: the melt
//! reaches s ≈ 20 µm, so curvature changes s by ~s/R = 2e-4, below the tolerances. Intervals
//! graded 1e4:1 towards the surface.
//! Initial/boundary: solid at T_i = 2580 K (300 K below T_m = 2880 K); T(R) = 3380 K (500 K above).
//! Parameters: zirconia ρ, c, λ, q_L (Table I); Ste_l = 0.41, Ste_s = 0.25; t = 1 ms.
//! Tolerances: melt depth (latent heat taken up / (ρ q_L · area)) within 1 % at the finest
//! grid, observed order ≥ 0.8 (a front crossing fixed cells converges at first order);
//! temperature at the nodes within 1 % of the superheat T_w − T_m.

mod common;
use common::*;
use flight::analytical::{neumann_nu, neumann_temperature};
use flight::surface::SurfaceCondition;
use flight::{Material, Method};

const R: f64 = 0.1;
const T_M: f64 = 2880.0;
const T_W: f64 = 3380.0;
const T_I: f64 = 2580.0;
const T_END: f64 = 1e-3;

fn pure() -> Material {
    Material {
        liquidus_K: T_M,
        ..material()
    }
}

fn run(cells: usize) -> (f64, f64, f64) {
    let m = pure();
    let c = m.specific_heat_J_kgK;
    let nu = neumann_nu(
        c * (T_W - T_M) / m.latent_heat_J_kg,
        c * (T_M - T_I) / m.latent_heat_J_kg,
    );
    let alpha = m.diffusivity_m2_s();
    let exact_depth = 2.0 * nu * (alpha * T_END).sqrt();
    let surf = SurfaceCondition::Temperature(T_W);
    let sol = solve(
        &m,
        R,
        &surf,
        Method::Enthalpy,
        settings(cells, 1e4, 1.0, Some(T_END / 20000.0)),
        T_I,
        T_END,
    );
    let f = sol.liquid_fraction(&m);
    let melted: f64 = f.iter().zip(&sol.grid.volume).map(|(a, v)| a * v).sum();
    let depth = melted / (R * R);
    let t_err = sol
        .grid
        .r
        .iter()
        .zip(&sol.temperature_K)
        .filter(|(r, _)| R - **r < 10.0 * exact_depth)
        .map(|(r, t)| (t - neumann_temperature(R - r, T_END, alpha, nu, T_W, T_M, T_I)).abs())
        .fold(0.0, f64::max);
    (
        (depth - exact_depth).abs() / exact_depth,
        t_err / (T_W - T_M),
        sol.budget.relative_error(),
    )
}

#[test]
fn pure_material_melts_at_the_neumann_rate() {
    let results: Vec<(f64, f64, f64)> = [100, 200, 400].iter().map(|&n| run(n)).collect();
    let depth_errors: Vec<f64> = results.iter().map(|r| r.0).collect();
    let order = observed_order(&depth_errors);
    assert!(depth_errors[2] < 0.01, "{results:?}");
    assert!(order >= 0.8, "order {order:.2}: {depth_errors:?}");
    assert!(results[2].1 < 0.01, "temperature error {results:?}");
    for r in &results {
        assert!(r.2 < 1e-9, "energy balance {r:?}");
    }
}
