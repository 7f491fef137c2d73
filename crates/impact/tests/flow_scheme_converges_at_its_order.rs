//! # The flow step's time schemes converge at their orders: a free l = 2 drop oscillation
//!
//! Goal: backward Euler is first order and BDF2 second order in τ on the whole flow step
//! (inertia, viscosity, penalty, semi-implicit surface tension, the Lagrangian update on an
//! extrapolated geometry), with no contact and no remeshing to mask the time discretisation.
//! Case: the Lamb oscillation of `drop_oscillation_lamb.rs` (R = 10 µm, d/12, ε = 0.04,
//! μ = 5 mPa s, period 7.4 µs), advanced with fixed steps to t = 2 µs (a quarter period and
//! more: the shape, velocity and pressure are all changing) with τ = 80, 40, 20, 10, 5 ns.
//! Measured: the nodal positions at t, e(τ) = max_i |X_τ − X_τ/2|; the observed order
//! p = log₂(e(2τ)/e(τ)) of the two finest pairs (measured: backward Euler 0.81 and 0.88, e
//! 3.3e-9 and 1.8e-9 m; BDF2 2.01 and 2.01, e 1.3e-10 and 3.2e-11 m, of an amplitude of 4e-7 m).
//! Tolerances: backward Euler p within [0.75, 1.2] (first order, approached from below: 0.70,
//! 0.81, 0.88 pair by pair); BDF2 p ≥ 1.8 (second order; its first step is backward Euler,
//! whose O(τ²) local error is of the second order's size) and e(BDF2) below a fifth of e(backward
//! Euler) at the finest pair (measured 1/56). Before the surface tension was taken on the
//! extrapolated surface X* (on X̂, as backward Euler takes it on Xⁿ) BDF2 measured 0.86: the
//! semi-implicit surface tension on the step's start surface is first order whatever the
//! formula.

mod common;

use impact::numerics::{FlowScheme, Numerics};
use impact::physics::model::Physics;
use impact::run::momentum::advance;

/// Positions at t = 2 µs with fixed steps of `tau` under `scheme`.
fn positions_at_2us(scheme: FlowScheme, tau: f64) -> Vec<[f64; 2]> {
    let mu = 5e-3;
    let phys = Physics {
        viscosity_A_mPa_s: mu * 1e3 / (4620.0f64 / 3400.0).exp(),
        ..Physics::default()
    };
    let num = Numerics {
        mesh_size_over_d: 1.0 / 12.0,
        flow_scheme: scheme,
        ..Numerics::default()
    };
    let d = common::l2_deformed_drop(10e-6, 0.04, &phys, &num);
    let steps = (2e-6 / tau).round() as usize;
    advance(d, 20e-6, &phys, &num, Some(3400.0), tau, steps)
        .unwrap()
        .mesh
        .x
}

fn max_difference(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
        .fold(0.0, f64::max)
}

/// e(τ) for τ = 80, 40, 20, 10 ns (each against τ/2) under `scheme`.
fn self_convergence(scheme: FlowScheme) -> Vec<f64> {
    let runs: Vec<_> = [80e-9, 40e-9, 20e-9, 10e-9, 5e-9]
        .iter()
        .map(|&tau| positions_at_2us(scheme, tau))
        .collect();
    runs.windows(2)
        .map(|w| max_difference(&w[0], &w[1]))
        .collect()
}

#[test]
fn an_l2_oscillation_converges_at_first_order_under_backward_euler_and_second_under_bdf2() {
    let be = self_convergence(FlowScheme::BackwardEuler);
    let bdf2 = self_convergence(FlowScheme::Bdf2);
    let order = |e: &[f64]| (e[2] / e[3]).log2();
    eprintln!(
        "backward Euler e = {be:?}, order {:.2}; BDF2 e = {bdf2:?}, order {:.2}",
        order(&be),
        order(&bdf2)
    );
    assert!(
        (0.75..=1.2).contains(&order(&be)),
        "backward Euler order {}",
        order(&be)
    );
    assert!(order(&bdf2) >= 1.8, "BDF2 order {}", order(&bdf2));
    assert!(bdf2[3] < 0.2 * be[3], "BDF2 {} vs BE {}", bdf2[3], be[3]);
}
