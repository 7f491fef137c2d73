//! # Sphere heated through a convective surface — Carslaw & Jaeger §9.4
//!
//! Source: H. S. Carslaw, J. C. Jaeger, *Conduction of Heat in Solids*, 2nd ed. (1959), §9.4;
//! the series and eigenvalue equation are in `flight::analytical`.
//! Goal: the spherical finite volumes converge to the series at second order in space, the
//! θ-scheme at first (θ = 1) and second (θ = ½) order in time, TR-BDF2 at second order; at the
//! defaults (TR-BDF2, 80 K step tolerance, 20 cells graded 3×) every node is within 0.5 % of
//! ΔT of the series; the step tolerance controls the global error as a local-error control of a
//! second-order scheme does, 10^(2/3) ≈ 4.6× per decade.
//! Geometry: sphere R = 20 µm, zirconia conductivity and capacity (Table I), no phase change
//! (temperatures stay below the solidus), no radiation.
//! Initial/boundary: T = 300 K; −λ∂T/∂r = h (T − T_g) at r = R with T_g = 1300 K; h from Bi.
//! Parameters: Bi = hR/λ ∈ {0.5, 2, 10}; Fo = αt/R² ∈ {0.05, 0.2, 0.5}.
//! Tolerances: the observed spatial order must be ≥ 1.8 (the scheme is second order on a
//! uniform grid); the finest grid (80 intervals) must match the series to 1e-3 of the
//! temperature difference at every node (its truncation error is ~1e-4 there, measured). At
//! the defaults the largest error over the nine cases is 3.20 K of 1000 K (Bi 10, Fo 0.05; the
//! same at 40 K: the 20-cell grid's and the 20 µs step limit's, not the tolerance's; 1.33 K on
//! 40 cells at 10 K; backward Euler at its former 2 K default: 16 K at Bi 10, Fo 0.2); the
//! bound is the 0.5 % the defaults are meant to keep. The tolerance test's band [3.8, 6] per decade holds the measured
//! 4.3-4.6 and excludes a first-order scheme's 10^(1/2) ≈ 3.2 and an error that does not move.

mod common;
use common::*;
use flight::analytical::sphere_convective_theta;
use flight::Method;

const R: f64 = 20e-6;
const T0: f64 = 300.0;
const TG: f64 = 1300.0;

/// Max over nodes of |θ_num − θ_exact| at (Bi, Fo) on `cells` uniform intervals, CN with a
/// step small enough that time error is below the spatial error.
fn max_theta_error(biot: f64, fourier: f64, cells: usize) -> f64 {
    let m = material();
    let h = biot * m.conductivity_W_mK / R;
    let t_end = fourier * R * R / m.diffusivity_m2_s();
    let dt = t_end / 4000.0;
    let surf = convective(&m, TG, h, 2.0 * R, t_end);
    let sol = solve(
        &m,
        R,
        &surf,
        Method::Enthalpy,
        settings(cells, 1.0, 0.5, Some(dt)),
        T0,
        t_end,
    );
    sol.grid
        .r
        .iter()
        .zip(&sol.temperature_K)
        .map(|(r, t)| {
            let exact = sphere_convective_theta(biot, r / R, fourier, 300);
            ((t - TG) / (T0 - TG) - exact).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn second_order_in_space_for_several_biot_and_fourier_numbers() {
    for biot in [0.5, 2.0, 10.0] {
        for fourier in [0.05, 0.2, 0.5] {
            let errors: Vec<f64> = [10, 20, 40, 80]
                .iter()
                .map(|&n| max_theta_error(biot, fourier, n))
                .collect();
            let order = observed_order(&errors);
            assert!(
                order >= 1.8,
                "Bi={biot} Fo={fourier}: order {order:.2}, errors {errors:?}"
            );
            assert!(
                errors[3] < 1e-3,
                "Bi={biot} Fo={fourier}: finest error {}",
                errors[3]
            );
        }
    }
}

/// Centre temperature error against a run with a 16× smaller step (same grid), so that the
/// spatial error cancels and only the time error remains.
fn time_errors(theta: f64) -> Vec<f64> {
    let m = material();
    let biot = 2.0;
    let h = biot * m.conductivity_W_mK / R;
    let t_end = 0.2 * R * R / m.diffusivity_m2_s();
    let surf = convective(&m, TG, h, 2.0 * R, t_end);
    let centre = |steps: usize| {
        let sol = solve(
            &m,
            R,
            &surf,
            Method::Enthalpy,
            settings(40, 1.0, theta, Some(t_end / steps as f64)),
            T0,
            t_end,
        );
        sol.temperature_K[0]
    };
    let reference = centre(20 * 16 * 8);
    [20, 40, 80, 160]
        .iter()
        .map(|&n| (centre(n) - reference).abs())
        .collect()
}

/// Max over nodes of |T − T_series| (K) at (Bi, Fo) with `settings`.
fn error_against_the_series(biot: f64, fourier: f64, settings: flight::Settings) -> f64 {
    let m = material();
    let h = biot * m.conductivity_W_mK / R;
    let t_end = fourier * R * R / m.diffusivity_m2_s();
    let surf = convective(&m, TG, h, 2.0 * R, t_end);
    let sol = solve(&m, R, &surf, Method::Enthalpy, settings, T0, t_end);
    sol.grid
        .r
        .iter()
        .zip(&sol.temperature_K)
        .map(|(r, t)| {
            let exact = TG + (T0 - TG) * sphere_convective_theta(biot, r / R, fourier, 300);
            (t - exact).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_defaults_are_within_half_a_percent_of_the_temperature_difference() {
    for biot in [0.5, 2.0, 10.0] {
        for fourier in [0.05, 0.2, 0.5] {
            let e = error_against_the_series(biot, fourier, flight::Settings::default());
            assert!(e < 0.005 * (TG - T0), "Bi={biot} Fo={fourier}: {e:.2} K");
        }
    }
}

#[test]
fn the_step_tolerance_sets_the_error_like_a_second_order_local_error_control() {
    // time error only: against the same grid at a 1e-7 K tolerance and 1 µs steps at most (its
    // own error ~3e-4 K below the coarsest here, measured against fixed steps); tolerances where
    // the step control, not dt_max, sets the steps
    let m = material();
    let (biot, fourier) = (10.0, 0.2);
    let h = biot * m.conductivity_W_mK / R;
    let t_end = fourier * R * R / m.diffusivity_m2_s();
    let surf = convective(&m, TG, h, 2.0 * R, t_end);
    let run = |s: flight::Settings| solve(&m, R, &surf, Method::Enthalpy, s, T0, t_end);
    let fine = run(flight::Settings {
        step_tolerance_K: 1e-7,
        dt_max_s: 1e-6,
        ..Default::default()
    });
    let errors: Vec<f64> = [1e-2, 1e-3, 1e-4]
        .iter()
        .map(|&tol| {
            let s = run(flight::Settings {
                step_tolerance_K: tol,
                ..Default::default()
            });
            s.temperature_K
                .iter()
                .zip(&fine.temperature_K)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    for w in errors.windows(2) {
        let factor = w[0] / w[1];
        assert!((3.8..6.0).contains(&factor), "errors {errors:?}");
    }
}

/// Centre temperature error of TR-BDF2 at fixed steps against a 16× finer run.
fn tr_bdf2_time_errors() -> Vec<f64> {
    let m = material();
    let h = 2.0 * m.conductivity_W_mK / R;
    let t_end = 0.2 * R * R / m.diffusivity_m2_s();
    let surf = convective(&m, TG, h, 2.0 * R, t_end);
    let centre = |steps: usize| {
        let s = flight::Settings {
            cells: 40,
            grading: 1.0,
            fixed_step_s: Some(t_end / steps as f64),
            ..Default::default()
        };
        solve(&m, R, &surf, Method::Enthalpy, s, T0, t_end).temperature_K[0]
    };
    let reference = centre(20 * 16 * 8);
    [20, 40, 80, 160]
        .iter()
        .map(|&n| (centre(n) - reference).abs())
        .collect()
}

#[test]
fn tr_bdf2_is_second_order_in_time() {
    let order = observed_order(&tr_bdf2_time_errors());
    assert!(order >= 1.8, "order {order:.3}");
}

#[test]
fn backward_euler_is_first_order_in_time() {
    let order = observed_order(&time_errors(1.0));
    // first order: 0.9..1.15 allows the pre-asymptotic drift of the coarsest step
    assert!((0.9..1.15).contains(&order), "order {order:.3}");
}

#[test]
fn crank_nicolson_is_second_order_in_time() {
    let order = observed_order(&time_errors(0.5));
    assert!(order >= 1.8, "order {order:.3}");
}
