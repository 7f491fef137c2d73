//! # Heat conduction on the axisymmetric P2 mesh against closed forms
//!
//! Sources:
//! - Carslaw & Jaeger (1959) §9.4: a sphere at rest cooled through its whole surface by
//!   convection, θ = (T − T_∞)/(T₀ − T_∞) as a series in the eigenvalues of
//!   1 − ζ cot ζ = Bi (`flight::analytical::sphere_convective_theta`), here Bi = hR/λ = 1 at
//!   Fo = αt/R² = 0.1, centre and surface;
//! - Carslaw & Jaeger (1959) §2.7: a semi-infinite body cooled through a convective face,
//!   (T − T₀)/(T_∞ − T₀) = erfc(x/2√(αt)) − exp(hx/λ + h²αt/λ²) erfc(x/2√(αt) + h√(αt)/λ),
//!   on a cylinder r ≤ R, 0 ≤ z ≤ L with only the face z = 0 convective (L = 8√(αt_end));
//! - the two-phase Neumann solution (Carslaw & Jaeger §11.2) for a pure material (solidus =
//!   liquidus = 2880 K) freezing on a face held at 2380 K (a convective face with α = 10¹⁰ W/m²K,
//!   a surface resistance of 0.2 nm), liquid initially at 3180 K: front depth 2ν√(αt) from the
//!   solid volume (lumped), at t = 2 µs;
//! - conservation: the lumped enthalpy changes by exactly the heat through the faces (a splat
//!   at 3400 K freezing on a convective substrate and radiating), to round-off, also when the
//!   Newton iteration is stopped early by a loose residual test.
//!
//! Material: the paper's zirconia (Table I), temperatures below the solidus for the closed forms.
//! Tolerances and orders: backward Euler with τ ∝ h² makes the error O(h²) (max over the nodes,
//! relative to T₀ − T_∞). Sphere, d/6, d/12, d/24: orders ≥ 1.4 then ≥ 1.8 (measured 1.61, 2.05:
//! three elements per radius are pre-asymptotic), finest error < 0.5 % (measured 0.24 %).
//! Semi-infinite body, √(αt)/2, /4, /8: orders ≥ 1.7 (measured 1.84, 2.01), finest < 1 %
//! (0.07 %). Neumann front, √(αt)/2, /4, /8: errors −2.7 %, +0.23 %, −0.20 % (the sign
//! changes, so pairwise orders are erratic): the order over both halvings is asserted ≥ 0.8
//! (measured 1.9) and the two finer errors < 1 %. Conservation to 1e-9 of the heat exchanged per step (measured 1e-11; the Newton
//! tolerance is 1e-6 K).

use flight::Material;
use impact::fe::mesh::{Mesh, Outline, Side};
use impact::physics::heat::{step, Face, HeatNumerics, HeatSolver, Thermal};

fn zirconia() -> Material {
    Material::zirconia()
}

/// Runs `steps` steps of `tau` from uniform `t0` with the given faces; returns temperatures.
fn run(mesh: &Mesh, faces: &[Face], t0: f64, tau: f64, steps: usize) -> Vec<f64> {
    let m = zirconia();
    let mut state = Thermal::from_temperatures(&m, &vec![t0; mesh.x.len()]);
    let mass = masses(mesh, &m);
    let mut solver = HeatSolver::default();
    for _ in 0..steps {
        state = step(
            mesh,
            &mass,
            &state,
            tau,
            &m,
            faces,
            &[],
            &HeatNumerics::default(),
            &mut solver,
        )
        .unwrap()
        .0;
    }
    state.temperatures(&m)
}

/// Nodal masses of a mesh at rest: lumped volumes × ρ.
fn masses(mesh: &Mesh, m: &Material) -> Vec<f64> {
    impact::physics::heat::lumped_volumes(mesh)
        .unwrap()
        .iter()
        .map(|v| v * m.density_kg_m3)
        .collect()
}

fn order(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn sphere_cooled_by_convection_matches_carslaw_jaeger() {
    let m = zirconia();
    let radius = 10e-6;
    let lambda = m.conductivity_W_mK;
    let alpha = m.diffusivity_m2_s();
    let biot = 1.0;
    let h = biot * lambda / radius;
    let (t0, t_inf) = (1500.0, 500.0);
    let fourier = 0.1;
    let t_end = fourier * radius * radius / alpha;
    let exact = |rho: f64| {
        t_inf
            + (t0 - t_inf)
                * flight::analytical::sphere_convective_theta(biot, rho / radius, fourier, 60)
    };
    let mut errors = vec![];
    for (k, cells) in [6.0, 12.0, 24.0].iter().enumerate() {
        let size = 2.0 * radius / cells;
        let mesh = Mesh::from_outline(&Outline::sphere(radius, 0.0, |_, _| size), size).unwrap();
        let faces: Vec<Face> = mesh
            .boundary
            .iter()
            .map(|(_, s)| match s {
                Side::Axis => Face::Insulated,
                Side::Surface => Face::Convective {
                    alpha_W_m2K: h,
                    ambient_K: t_inf,
                },
            })
            .collect();
        let steps = 20 * 4usize.pow(k as u32); // τ ∝ h²
        let t = run(&mesh, &faces, t0, t_end / steps as f64, steps);
        let err = mesh
            .x
            .iter()
            .zip(&t)
            .map(|(p, v)| (v - exact(p[0].hypot(p[1] - radius))).abs())
            .fold(0.0, f64::max)
            / (t0 - t_inf);
        eprintln!("d/{cells}: {steps} steps, max error {err:.3e} of T0 - T_inf");
        errors.push(err);
    }
    let p = order(&errors);
    eprintln!("observed orders {p:?}");
    // d/6 (three elements per radius) is pre-asymptotic (measured 1.61); the finer pair is not
    assert!(
        p[0] >= 1.4 && p[1] >= 1.8,
        "orders {p:?}, errors {errors:?}"
    );
    assert!(errors[2] < 5e-3, "finest error {}", errors[2]);
}

/// A cylinder r ≤ R, 0 ≤ z ≤ L meshed at `size`, vertical sides split at `size`.
fn cylinder(radius: f64, length: f64, size: f64) -> Mesh {
    let mut pts = vec![];
    let mut sides = vec![];
    let seg =
        |a: [f64; 2], b: [f64; 2], side: Side, pts: &mut Vec<[f64; 2]>, sides: &mut Vec<Side>| {
            let n = (((b[0] - a[0]).hypot(b[1] - a[1])) / size).ceil().max(1.0) as usize;
            for k in 0..n {
                let s = k as f64 / n as f64;
                pts.push([a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]);
                sides.push(side);
            }
        };
    seg(
        [0.0, 0.0],
        [radius, 0.0],
        Side::Surface,
        &mut pts,
        &mut sides,
    );
    seg(
        [radius, 0.0],
        [radius, length],
        Side::Surface,
        &mut pts,
        &mut sides,
    );
    seg(
        [radius, length],
        [0.0, length],
        Side::Surface,
        &mut pts,
        &mut sides,
    );
    seg([0.0, length], [0.0, 0.0], Side::Axis, &mut pts, &mut sides);
    let n = pts.len();
    let midpoints = (0..n)
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
        })
        .collect();
    Mesh::from_outline(
        &Outline {
            points: pts,
            midpoints,
            sides,
        },
        size,
    )
    .unwrap()
}

/// Whether a boundary edge lies on z = 0.
fn on_bottom(mesh: &Mesh, e: &[usize; 3]) -> bool {
    mesh.x[e[0]][1] == 0.0 && mesh.x[e[2]][1] == 0.0
}

/// `bottom` on the edges of z = 0, insulated elsewhere.
fn bottom_face_only(mesh: &Mesh, bottom: Face) -> Vec<Face> {
    mesh.boundary
        .iter()
        .map(|(e, _)| {
            if on_bottom(mesh, e) {
                bottom
            } else {
                Face::Insulated
            }
        })
        .collect()
}

#[test]
fn semi_infinite_body_cooled_through_a_convective_face_matches_erfc() {
    let m = zirconia();
    let lambda = m.conductivity_W_mK;
    let alpha = m.diffusivity_m2_s();
    let h = 1e6; // the paper's α_c
    let (t0, t_inf) = (1500.0, 500.0);
    let t_end = 2e-6;
    let depth = (alpha * t_end).sqrt();
    let length = 8.0 * depth;
    let exact = |z: f64| {
        let u = z / (2.0 * depth);
        let b = h * depth / lambda;
        let theta = libm::erfc(u) - (h * z / lambda + b * b).exp() * libm::erfc(u + b);
        t0 + (t_inf - t0) * theta
    };
    let mut errors = vec![];
    for (k, per_depth) in [2.0, 4.0, 8.0].iter().enumerate() {
        let size = depth / per_depth;
        let mesh = cylinder(2.0 * size, length, size);
        let faces = bottom_face_only(
            &mesh,
            Face::Convective {
                alpha_W_m2K: h,
                ambient_K: t_inf,
            },
        );
        let steps = 10 * 4usize.pow(k as u32);
        let t = run(&mesh, &faces, t0, t_end / steps as f64, steps);
        let err = mesh
            .x
            .iter()
            .zip(&t)
            .map(|(p, v)| (v - exact(p[1])).abs())
            .fold(0.0, f64::max)
            / (t0 - t_inf);
        eprintln!("depth/{per_depth}: {steps} steps, max error {err:.3e}");
        errors.push(err);
    }
    let p = order(&errors);
    eprintln!("observed orders {p:?}");
    assert!(
        p.iter().all(|&o| o >= 1.7),
        "orders {p:?}, errors {errors:?}"
    );
    assert!(errors[2] < 1e-2, "finest error {}", errors[2]);
}

#[test]
fn freezing_splat_conserves_energy_through_its_faces() {
    freezing_splat_worst_imbalance(&HeatNumerics::default());
}

/// The same splat with the residual test loosened to 0.5 K (the iteration stops after its
/// first update on most steps, its residual far from zero): the residual left is put back
/// into the enthalpies, so each step still conserves energy to round-off. Without that
/// correction the imbalance is the unconverged residual: 5.5e-5 of the heat exchanged.
#[test]
fn a_step_stopped_by_a_loose_residual_test_still_conserves_energy() {
    let loose = HeatNumerics {
        residual_tolerance_K: 0.5,
        ..HeatNumerics::default()
    };
    freezing_splat_worst_imbalance(&loose);
}

fn freezing_splat_worst_imbalance(num: &HeatNumerics) {
    let m = zirconia();
    // a thick disc of melt at 3400 K on a convective substrate (α_c = 1e6, 1200 K), radiating
    // elsewhere to gas at 1800 K; 2 µs, through the solidification of its bottom layer
    let mesh = cylinder(6e-6, 2e-6, 0.25e-6);
    let faces: Vec<Face> = mesh
        .boundary
        .iter()
        .map(|(e, side)| match side {
            Side::Axis => Face::Insulated,
            Side::Surface if on_bottom(&mesh, e) => Face::Convective {
                alpha_W_m2K: 1e6,
                ambient_K: 1200.0,
            },
            Side::Surface => Face::Radiative {
                emissivity: 0.3,
                gas_K: 1800.0,
            },
        })
        .collect();
    let mut state = Thermal::from_temperatures(&m, &vec![3400.0; mesh.x.len()]);
    let mass = masses(&mesh, &m);
    let e0 = state.total_J(&mass);
    let mut solver = HeatSolver::default();
    let (mut out, mut worst) = (0.0, 0.0f64);
    for _ in 0..100 {
        let before = state.total_J(&mass);
        let (next, heat) = step(
            &mesh,
            &mass,
            &state,
            2e-8,
            &m,
            &faces,
            &[],
            num,
            &mut solver,
        )
        .unwrap();
        let lost = heat.convected_J + heat.radiated_J;
        let change = next.total_J(&mass) - before;
        worst = worst.max((change + lost).abs() / lost.abs());
        out += lost;
        state = next;
    }
    let t = state.temperatures(&m);
    let solid = t.iter().filter(|&&x| x < m.solidus_K).count();
    eprintln!(
        "heat out {out:.3e} J of {e0:.3e}; worst step imbalance {worst:.2e}; {solid} nodes solid"
    );
    assert!(solid > 0, "the bottom layer must freeze in 2 µs");
    assert!(worst < 1e-9, "step energy imbalance {worst:e}");
}

#[test]
fn pure_material_freezes_on_a_cold_face_at_the_neumann_rate() {
    let (t_wall, t_melt, t_init) = (2380.0, 2880.0, 3180.0);
    let m = Material {
        solidus_K: t_melt,
        liquidus_K: t_melt,
        ..zirconia()
    };
    let c = m.specific_heat_J_kgK;
    // freezing: the phase at the face is the solid; Stefan numbers of the near and far phases
    let nu = flight::analytical::neumann_nu(
        c * (t_melt - t_wall) / m.latent_heat_J_kg,
        c * (t_init - t_melt) / m.latent_heat_J_kg,
    );
    let alpha = m.diffusivity_m2_s();
    let t_end = 2e-6;
    let depth = (alpha * t_end).sqrt();
    let exact_front = 2.0 * nu * depth;
    let mut errors = vec![];
    for (k, per_depth) in [2.0, 4.0, 8.0].iter().enumerate() {
        let size = depth / per_depth;
        let radius = 2.0 * size;
        let mesh = cylinder(radius, 8.0 * depth, size);
        let faces = bottom_face_only(
            &mesh,
            Face::Convective {
                alpha_W_m2K: 1e10,
                ambient_K: t_wall,
            },
        );
        let steps = 20 * 4usize.pow(k as u32);
        let mut state = Thermal::from_temperatures(&m, &vec![t_init; mesh.x.len()]);
        let mass = masses(&mesh, &m);
        let mut solver = HeatSolver::default();
        for _ in 0..steps {
            state = step(
                &mesh,
                &mass,
                &state,
                t_end / steps as f64,
                &m,
                &faces,
                &[],
                &HeatNumerics::default(),
                &mut solver,
            )
            .unwrap()
            .0;
        }
        let volumes = impact::physics::heat::lumped_volumes(&mesh).unwrap();
        let solid: f64 = volumes
            .iter()
            .zip(&state.enthalpy_J_kg)
            .map(|(v, h)| v * (1.0 - m.liquid_fraction_of_enthalpy(*h)))
            .sum();
        let front = solid / (std::f64::consts::PI * radius * radius);
        let err = (front - exact_front) / exact_front;
        eprintln!(
            "depth/{per_depth}: front {front:.4e} m vs {exact_front:.4e} m, error {err:+.3e}"
        );
        errors.push(err.abs());
    }
    // the error changes sign between the coarse meshes, so the pairwise orders are erratic: the
    // order over the two halvings together is asserted
    let overall = (errors[0] / errors[2]).log2() / 2.0;
    eprintln!("order over two halvings {overall:.2}");
    assert!(overall >= 0.8, "order {overall}, errors {errors:?}");
    assert!(
        errors[1] < 1e-2 && errors[2] < 1e-2,
        "front errors {errors:?}"
    );
}
