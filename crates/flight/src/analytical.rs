//! Closed-form solutions used by the verification tests.
//!
//! - Sphere cooled or heated by convection (Carslaw & Jaeger, *Conduction of Heat in Solids*,
//!   2nd ed., 1959, §9.4, eq. (9.4.(5)-(6)); also Incropera & DeWitt eq. (5.50)):
//!   `θ = (T − T_g)/(T_0 − T_g) = Σ C_n exp(−ζ_n² Fo) sin(ζ_n r/R)/(ζ_n r/R)`,
//!   `1 − ζ_n cot ζ_n = Bi`, `C_n = 4 (sin ζ_n − ζ_n cos ζ_n)/(2ζ_n − sin 2ζ_n)`,
//!   `Bi = hR/λ`, `Fo = αt/R²`. The prescribed-surface-temperature sphere is the limit Bi → ∞:
//!   `ζ_n = nπ`, `C_n = 2(−1)^{n+1}`.
//! - Two-phase Neumann solution for melting of a half-space with equal phase properties
//!   (Carslaw & Jaeger §11.2; Alexiades & Solomon, *Mathematical Modeling of Melting and Freezing
//!   Processes*, 1993, §2.2): front `s = 2 ν √(αt)` with
//!   `Ste_l e^{−ν²}/erf ν − Ste_s e^{−ν²}/erfc ν = ν √π`, `Ste_l = c(T_w − T_m)/q_L`,
//!   `Ste_s = c(T_m − T_i)/q_L`.
//! - Quasi-steady inward melting of a sphere held at its melting point, surface at T_w
//!   (small Stefan number): `t_melt = ρ q_L R² / (6 λ (T_w − T_m))`.
//! - Lumped (Bi → 0) sphere: `T = T_g + (T_0 − T_g) exp(−3 h t / (ρ c R))`.

use libm::{erf, erfc};
use std::f64::consts::PI;

/// Roots ζ_n of `1 − ζ cot ζ = Bi` (n = 1..=count), by bisection in ((n−1)π, nπ).
pub fn sphere_eigenvalues(biot: f64, count: usize) -> Vec<f64> {
    let f = |z: f64| 1.0 - z / z.tan() - biot;
    (1..=count)
        .map(|n| {
            let (mut lo, mut hi) = ((n as f64 - 1.0) * PI + 1e-12, n as f64 * PI - 1e-12);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(mid) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        })
        .collect()
}

fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// θ(r/R, Fo) of the convectively cooled sphere; `biot = f64::INFINITY` gives the prescribed
/// surface temperature.
pub fn sphere_convective_theta(biot: f64, r_over_r: f64, fourier: f64, terms: usize) -> f64 {
    let mut sum = 0.0;
    if biot.is_infinite() {
        for n in 1..=terms {
            let z = n as f64 * PI;
            let c = if n % 2 == 1 { 2.0 } else { -2.0 };
            sum += c * (-z * z * fourier).exp() * sinc(z * r_over_r);
        }
    } else {
        for z in sphere_eigenvalues(biot, terms) {
            let c = 4.0 * (z.sin() - z * z.cos()) / (2.0 * z - (2.0 * z).sin());
            sum += c * (-z * z * fourier).exp() * sinc(z * r_over_r);
        }
    }
    sum
}

/// Front parameter ν of the two-phase Neumann solution (equal phase properties).
pub fn neumann_nu(stefan_liquid: f64, stefan_solid: f64) -> f64 {
    let g = |nu: f64| {
        stefan_liquid * (-nu * nu).exp() / erf(nu)
            - stefan_solid * (-nu * nu).exp() / erfc(nu)
            - nu * PI.sqrt()
    };
    let (mut lo, mut hi) = (1e-9, 10.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Temperature of the Neumann solution at depth `x` (m) from the heated face at time `t`.
// the closed form's own parameters, named as in its formula
#[allow(clippy::too_many_arguments)]
pub fn neumann_temperature(
    x: f64,
    t: f64,
    alpha: f64,
    nu: f64,
    t_wall: f64,
    t_melt: f64,
    t_init: f64,
) -> f64 {
    let eta = x / (2.0 * (alpha * t).sqrt());
    if eta < nu {
        t_wall - (t_wall - t_melt) * erf(eta) / erf(nu)
    } else {
        t_init + (t_melt - t_init) * erfc(eta) / erfc(nu)
    }
}

/// Quasi-steady time to melt a sphere at its melting point with the surface at `t_wall`.
pub fn sphere_quasi_steady_melt_time(
    density: f64,
    latent: f64,
    radius: f64,
    conductivity: f64,
    superheat: f64,
) -> f64 {
    density * latent * radius * radius / (6.0 * conductivity * superheat)
}

/// Lumped-capacity sphere temperature.
pub fn lumped_sphere_temperature(
    t0: f64,
    t_gas: f64,
    h: f64,
    density: f64,
    c: f64,
    radius: f64,
    t: f64,
) -> f64 {
    t_gas + (t0 - t_gas) * (-3.0 * h * t / (density * c * radius)).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_eigenvalue_matches_tabulated_values() {
        // Incropera & DeWitt Table 5.1 (sphere): Bi = 1 → ζ1 = 1.5708, C1 = 1.2732;
        // Bi = 10 → ζ1 = 2.8363.
        let z = sphere_eigenvalues(1.0, 1)[0];
        assert!(
            (z - std::f64::consts::FRAC_PI_2).abs() < 1e-4,
            "ζ1 = {z}: π/2, 1.5708 in the table"
        );
        let c = 4.0 * (z.sin() - z * z.cos()) / (2.0 * z - (2.0 * z).sin());
        assert!((c - 1.2732).abs() < 1e-4);
        assert!((sphere_eigenvalues(10.0, 1)[0] - 2.8363).abs() < 1e-4);
    }

    #[test]
    fn series_starts_at_one_inside() {
        assert!((sphere_convective_theta(2.0, 0.5, 1e-4, 400) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn neumann_one_phase_small_stefan_limit() {
        // Ste_s = 0: ν ≈ √(Ste/2) for small Ste.
        let nu = neumann_nu(1e-4, 0.0);
        assert!((nu - (0.5e-4f64).sqrt()).abs() < 1e-3 * nu);
    }
}
