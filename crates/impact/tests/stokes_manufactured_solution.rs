//! # Axisymmetric Stokes flow against a manufactured solution; no locking as the penalty grows
//!
//! Source: method of manufactured solutions (Roache, *Verification and Validation in
//! Computational Science and Engineering*, 1998, ch. 3) for the steady, inertia-free momentum
//! balance of `impact::fe::flow`: −∇·(−p I + 2μ D(v)) = f with p = −κ Π₀(∇·v).
//! Exact fields (divergence-free through the Stokes stream function ψ = r² sin z cos r):
//! `v_r = −r cos r cos z`, `v_z = 2 sin z cos r − r sin r sin z`,
//! `p = μ cos(πr) cos(πz)` (zero mean over the domain), f derived symbolically (sympy) and
//! written out below.
//! Geometry: the meridian square 0 ≤ r ≤ 1, 0 ≤ z ≤ 1, r = 0 the axis (v_r = 0 there);
//! unstructured P2 meshes of size h = 1/4 … 1/32; v prescribed on the bottom, the exact traction
//! σ·n on the right and top sides (prescribing v on every side would force a mean divergence on
//! the boundary elements that the penalty turns into a spurious pressure of order κ h³).
//! Goal: the P2 velocity with the P0-projected penalty converges at second order in L²
//! (P2–P0: the P0 pressure limits it to h²) and does not lock: with κ/μ from 1e4 to 1e8 the
//! error stays within 10 % of the κ/μ = 1e8 value (a locking element's error would grow with κ).
//! Tolerances: observed L² order ≥ 1.8; pressure L² error decreasing at order ≥ 0.8 (P0).
//! The same holds with the grad-div term of the impact solver added (second test).

use impact::fe::flow::{
    divergence_fluctuation, element_nodes, element_pressure, penalty_divergence, viscous_matrix,
};
use impact::fe::linsys::{Assembler, CholeskySolver, DofMap};
use impact::fe::mesh::{Mesh, Outline, Side};
use std::f64::consts::PI;

const MU: f64 = 1.0;

fn exact_v(r: f64, z: f64) -> [f64; 2] {
    [
        -r * r.cos() * z.cos(),
        2.0 * z.sin() * r.cos() - r * r.sin() * z.sin(),
    ]
}

fn exact_p(r: f64, z: f64) -> f64 {
    MU * (PI * r).cos() * (PI * z).cos()
}

fn force(r: f64, z: f64) -> [f64; 2] {
    let fr = -2.0 * r * r.cos() * z.cos()
        - 3.0 * r.sin() * z.cos()
        - PI * (PI * r).sin() * (PI * z).cos();
    let fz = -2.0 * r * r.sin() * z.sin() + 7.0 * z.sin() * r.cos()
        - PI * (PI * z).sin() * (PI * r).cos()
        + 3.0 * r.sin() * z.sin() / r;
    [MU * fr, MU * fz]
}

/// Exact stress (σ_rr, σ_zz, σ_rz).
fn exact_stress(r: f64, z: f64) -> [f64; 3] {
    let p = exact_p(r, z);
    let dvr_dr = -z.cos() * (r.cos() - r * r.sin());
    let dvr_dz = r * z.sin() * r.cos();
    let dvz_dr = -z.sin() * (3.0 * r.sin() + r * r.cos());
    let dvz_dz = z.cos() * (2.0 * r.cos() - r * r.sin());
    [
        -p + 2.0 * MU * dvr_dr,
        -p + 2.0 * MU * dvz_dz,
        MU * (dvr_dz + dvz_dr),
    ]
}

fn square(h: f64) -> Mesh {
    let n = (1.0 / h).round() as usize;
    let mut o = Outline {
        points: vec![],
        midpoints: vec![],
        sides: vec![],
    };
    let corners = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    for s in 0..4 {
        let (a, b) = (corners[s], corners[(s + 1) % 4]);
        for k in 0..n {
            let t0 = k as f64 / n as f64;
            let t1 = (k as f64 + 0.5) / n as f64;
            o.points
                .push([a[0] + t0 * (b[0] - a[0]), a[1] + t0 * (b[1] - a[1])]);
            o.midpoints
                .push([a[0] + t1 * (b[0] - a[0]), a[1] + t1 * (b[1] - a[1])]);
            o.sides
                .push(if s == 3 { Side::Axis } else { Side::Surface });
        }
    }
    Mesh::from_outline(&o, h).unwrap()
}

/// (L² velocity error, L² pressure error) on a mesh of size h with penalty κ.
fn solve(h: f64, kappa_over_mu: f64, gamma_over_mu: f64) -> (f64, f64) {
    let mesh = square(h);
    let on_axis = mesh.axis_nodes();
    // v prescribed on the bottom z = 0; the exact traction σ·n on the right and top sides
    let mut on_wall = vec![false; mesh.x.len()];
    let is_bottom = |e: &[usize; 3]| e.iter().all(|&i| mesh.x[i][1] == 0.0);
    for (e, side) in &mesh.boundary {
        if *side == Side::Surface && is_bottom(e) {
            e.iter().for_each(|&i| on_wall[i] = true);
        }
    }
    let x = &mesh.x;
    let map = DofMap::new(x.len(), |i, c| {
        if on_wall[i] {
            Some(exact_v(x[i][0], x[i][1])[c])
        } else if on_axis[i] && c == 0 {
            Some(0.0)
        } else {
            None
        }
    });
    let kappa = kappa_over_mu * MU;
    let mut asm = Assembler::new(&map, mesh.tri.len() * 144);
    for t in &mesh.tri {
        let qp = impact::fe::fem::quadrature(&element_nodes(x, t)).unwrap();
        let mut ke = viscous_matrix(&qp, MU);
        let kp = penalty_divergence(&qp, kappa);
        let kg = divergence_fluctuation(&qp, gamma_over_mu * MU);
        let mut fe = [0.0; 12];
        for i in 0..12 {
            for j in 0..12 {
                ke[i][j] += kp[i][j] + kg[i][j];
            }
        }
        for q in &qp {
            let f = force(q.r, q.z);
            for a in 0..6 {
                fe[2 * a] += f[0] * q.n[a] * q.dv;
                fe[2 * a + 1] += f[1] * q.n[a] * q.dv;
            }
        }
        asm.add_element(t, &ke, &fe);
    }
    for (e, side) in &mesh.boundary {
        if *side != Side::Surface || is_bottom(e) {
            continue;
        }
        let xe = [x[e[0]], x[e[1]], x[e[2]]];
        for q in impact::fe::surface::edge_quadrature(&xe) {
            let s = exact_stress(q.r, q.z);
            let t = [
                s[0] * q.normal[0] + s[2] * q.normal[1],
                s[2] * q.normal[0] + s[1] * q.normal[1],
            ];
            for a in 0..3 {
                asm.add_load(e[a], 0, t[0] * q.n[a] * q.ds);
                asm.add_load(e[a], 1, t[1] * q.n[a] * q.ds);
            }
        }
    }
    let v = map.expand(&CholeskySolver::default().solve(&asm).unwrap());
    let (mut ev, mut ep) = (0.0, 0.0);
    for t in &mesh.tri {
        let qp = impact::fe::fem::quadrature(&element_nodes(x, t)).unwrap();
        let ve = [v[t[0]], v[t[1]], v[t[2]], v[t[3]], v[t[4]], v[t[5]]];
        let pe = element_pressure(&qp, kappa, &ve);
        for q in &qp {
            let mut vh = [0.0; 2];
            for a in 0..6 {
                vh[0] += q.n[a] * ve[a][0];
                vh[1] += q.n[a] * ve[a][1];
            }
            let ex = exact_v(q.r, q.z);
            ev += ((vh[0] - ex[0]).powi(2) + (vh[1] - ex[1]).powi(2)) * q.dv;
            ep += (pe - exact_p(q.r, q.z)).powi(2) * q.dv;
        }
    }
    (ev.sqrt(), ep.sqrt())
}

fn order(e: &[f64]) -> f64 {
    let n = e.len() - 1;
    (e[0] / e[n]).log2() / n as f64
}

#[test]
fn p2_p0_penalty_converges_at_second_order_without_locking() {
    let hs = [0.25, 0.125, 0.0625, 0.03125];
    let results: Vec<(f64, f64)> = hs.iter().map(|&h| solve(h, 1e8, 0.0)).collect();
    let ev: Vec<f64> = results.iter().map(|r| r.0).collect();
    let ep: Vec<f64> = results.iter().map(|r| r.1).collect();
    eprintln!(
        "velocity L2 {ev:?}\npressure L2 {ep:?}\norders {} {}",
        order(&ev),
        order(&ep)
    );
    assert!(
        order(&ev) >= 1.8,
        "velocity order {} from {ev:?}",
        order(&ev)
    );
    assert!(
        order(&ep) >= 0.8,
        "pressure order {} from {ep:?}",
        order(&ep)
    );
    let reference = ev[2];
    for k in [1e4, 1e6] {
        let e = solve(hs[2], k, 0.0).0;
        eprintln!("kappa/mu {k:e}: velocity L2 {e:e}");
        assert!(
            (e - reference).abs() < 0.1 * reference,
            "κ/μ = {k:e}: {e} vs {reference}"
        );
    }
}

/// The grad-div term of `flow::divergence_fluctuation` (γ ∫ (∇·v − Π₀∇·v)(∇·w − Π₀∇·w) dV,
/// consistent: the exact field is divergence-free) must not lock for the γ/μ the impact uses
/// (100, chosen by data/studies/impact-grad-div.csv): observed order ≥ 1.8 and, on the finest
/// mesh, an error no larger than without it (measured: γ/μ = 100 is 23× smaller, γ/μ = 1e4
/// still 6× smaller; at 1e5 the coarse-mesh error exceeds the γ = 0 one, the onset of locking).
#[test]
fn grad_div_stabilisation_keeps_second_order_without_locking() {
    let hs = [0.125, 0.0625, 0.03125];
    let plain: Vec<f64> = hs.iter().map(|&h| solve(h, 1e8, 0.0).0).collect();
    for gamma in [10.0, 100.0, 1e3] {
        let e: Vec<f64> = hs.iter().map(|&h| solve(h, 1e8, gamma).0).collect();
        eprintln!("γ/μ {gamma:e}: {e:?} order {}", order(&e));
        assert!(
            order(&e) >= 1.8,
            "γ/μ = {gamma}: order {} from {e:?}",
            order(&e)
        );
        assert!(
            e[2] <= plain[2],
            "γ/μ = {gamma}: {} vs {} without",
            e[2],
            plain[2]
        );
    }
}
