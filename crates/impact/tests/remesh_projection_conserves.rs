//! # Remeshing by L² projection keeps ∫u dV, does not raise ∫u² dV, and reproduces its own space
//!
//! Source: the L² projection `remesh::project` solves M_new u_new = ∫ N_new u_old dV on the new
//! mesh. Since the P2 shape functions sum to one, Σ_a (M u_new)_a = ∫ u_new dV, so the new mesh
//! holds exactly the integral of the old field that its own quadrature sees: momentum ∫ρv dV,
//! and the enthalpy ∫ρH dV of a pure material (carried as H, `regrid::CarriedHeat`) or the
//! sensible heat ∫ρcT dV of one with a mushy band (carried as T; the latent part of its enthalpy
//! is nonlinear in T and is booked by the heat budget's remesh term instead), are kept to
//! round-off. A projection onto a subspace is
//! a contraction in the same inner product: ∫u_new² dV ≤ ∫u_old² dV (kinetic energy cannot be
//! created by a remesh). A field the new P2 space holds (a linear one) comes back unchanged.
//! Case: the reference sphere (d = 20 µm) meshed at d/24, remeshed finer (d/30) and coarser
//! (d/12); fields: a smooth velocity-like field (sines, not in P2), a steep one (tanh front one
//! element wide, like a solidification front), and a linear one.
//! Tolerances (relative to ‖u‖ √V, the Cauchy–Schwarz bound of ∫u dV): the identities to 1e-12
//! (round-off of the Cholesky solve; measured ≤ 2.4e-15); the linear field to 1e-9 at the nodes
//! (the inverse map's round-off, as for `transfer`). The integral the new quadrature sees
//! against the old mesh's own integral differs only by the quadrature of the old piecewise
//! field over the new elements: measured ≤ 2.3e-6 for the smooth field and ≤ 3.7e-5 for the
//! front (coarsening to d/12 the larger), bounded at 1e-5 and 2e-4. ∫u² fell by 8e-10 to 2.5e-5.
//! Breakages tried: a right-hand side off by 1e-9 × r/10 µm fails the identity; a lumped
//! (row-sum) P2 mass matrix is not positive definite and the projection fails.

use impact::fe::fem::{quadrature, shape};
use impact::fe::flow::element_nodes;
use impact::fe::mesh::{Mesh, Outline};
use impact::numerics::InverseMap;
use impact::remesh::remesh::{locate_points, project, regenerate, Joining};

const D: f64 = 20e-6;

fn sphere(h: f64) -> Mesh {
    Mesh::from_outline(&Outline::sphere(0.5 * D, 0.0, |_, _| h), h).unwrap()
}

fn remeshed(old: &Mesh, h: f64) -> Mesh {
    let corner = |i: usize| old.x[i][0] == 0.0 && (old.x[i][1] == 0.0 || old.x[i][1] == D);
    regenerate(
        old,
        &corner,
        &|_, _| h,
        h,
        old.outline().revolved_volume(),
        Joining::default(),
        None,
    )
    .unwrap()
    .0
}

/// ∫ g(x, u_h(x)) dV over `mesh` by its 7-point rule, u_h the P2 field `u` of `mesh`.
fn integral(mesh: &Mesh, u: &[f64], g: &dyn Fn(f64) -> f64) -> f64 {
    let mut s = 0.0;
    for t in &mesh.tri {
        for q in &quadrature(&element_nodes(&mesh.x, t)).unwrap() {
            let uq: f64 = (0..6).map(|a| q.n[a] * u[t[a]]).sum();
            s += g(uq) * q.dv;
        }
    }
    s
}

/// ∫ g(u_old) dV by the quadrature of `new`: the old field evaluated at the new points.
fn integral_of_old_on_new(old: &Mesh, u_old: &[f64], new: &Mesh, g: &dyn Fn(f64) -> f64) -> f64 {
    let mut points = vec![];
    let mut weights = vec![];
    for t in &new.tri {
        for q in &quadrature(&element_nodes(&new.x, t)).unwrap() {
            points.push([q.r, q.z]);
            weights.push(q.dv);
        }
    }
    locate_points(old, &points, InverseMap::default())
        .into_iter()
        .zip(weights)
        .map(|((e, xi, eta), w)| {
            let (n, _) = shape(xi, eta);
            let u: f64 = (0..6).map(|a| n[a] * u_old[old.tri[e][a]]).sum();
            g(u) * w
        })
        .sum()
}

fn smooth(p: [f64; 2]) -> f64 {
    1.0 + (3e5 * p[0]).sin() * (2e5 * p[1]).cos()
}

fn front(p: [f64; 2]) -> f64 {
    // a front one element (d/24) wide at z = 0.4 d
    ((p[1] - 0.4 * D) / (D / 24.0)).tanh()
}

#[test]
fn projection_keeps_the_integral_and_does_not_raise_the_square_integral() {
    let old = sphere(D / 24.0);
    for h_new in [D / 30.0, D / 12.0] {
        let new = remeshed(&old, h_new);
        for (name, f, sees_bound) in [
            ("smooth", smooth as fn([f64; 2]) -> f64, 1e-5),
            ("front", front, 2e-4),
        ] {
            let u_old: Vec<f64> = old.x.iter().map(|p| f(*p)).collect();
            let u_new = project(&old, &new, &[(&u_old, 1)], InverseMap::default())
                .unwrap()
                .remove(0);
            let id = |u: f64| u;
            let sq = |u: f64| u * u;
            let scale =
                integral(&old, &u_old, &sq.clone()).sqrt() * old.outline().revolved_volume().sqrt();
            // the identity: what the new mesh holds is what its quadrature saw of the old field
            let held = integral(&new, &u_new, &id);
            let seen = integral_of_old_on_new(&old, &u_old, &new, &id);
            assert!(
                (held - seen).abs() <= 1e-12 * scale,
                "{name} h {h_new:e}: held {held:e} seen {seen:e}"
            );
            // and that is the old mesh's own integral to the quadrature of a piecewise field
            let own = integral(&old, &u_old, &id);
            assert!(
                (seen - own).abs() <= sees_bound * scale,
                "{name} h {h_new:e}: seen {seen:e} own {own:e} ({:.1e})",
                (seen - own).abs() / scale
            );
            // the contraction: no square integral (kinetic energy) is created
            let sq_new = integral(&new, &u_new, &sq);
            let sq_old = integral_of_old_on_new(&old, &u_old, &new, &sq);
            eprintln!(
                "{name} h d/{:.0}: held-seen {:.1e}, seen-own {:.1e}, ∫u² new/old − 1 {:.1e}",
                D / h_new,
                (held - seen).abs() / scale,
                (seen - own).abs() / scale,
                sq_new / sq_old - 1.0
            );
            assert!(
                sq_new <= sq_old * (1.0 + 1e-12),
                "{name} h {h_new:e}: ∫u² {sq_new:e} > {sq_old:e}"
            );
        }
    }
}

#[test]
fn projection_reproduces_a_field_of_its_own_space() {
    let old = sphere(D / 24.0);
    let new = remeshed(&old, D / 30.0);
    let f = |p: [f64; 2]| 3.0 + 2e5 * p[0] - 1e5 * p[1];
    let u_old: Vec<f64> = old.x.iter().map(|p| f(*p)).collect();
    let u_new = project(&old, &new, &[(&u_old, 1)], InverseMap::default())
        .unwrap()
        .remove(0);
    let worst = new
        .x
        .iter()
        .zip(&u_new)
        .map(|(p, v)| ((v - f(*p)) / f(*p)).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "worst relative projection error {worst}");
}
