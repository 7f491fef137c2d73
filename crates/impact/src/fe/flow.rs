//! Element terms of the momentum balance of the viscous, nearly incompressible melt.
//!
//! Strong form (Lagrangian, axisymmetric, no body force):
//! `ρ Dv/Dt = ∇·σ`, `σ = −p I + 2μ(T) D(v)`, near-incompressibility by penalty (eq. (13)):
//! `p = −κ ∇·v` with κ → ∞. Weak form (eq. (3), (9)-(15)) for test velocity w:
//!
//! ```text
//! ∫ ρ (Dv/Dt)·w dV + ∫ 2μ D(v):D(w) dV + ∫ κ Π₀(∇·v) ∇·w dV
//!     + ∫ γ (I − Π₀)(∇·v) (I − Π₀)(∇·w) dV = ∫_Γ t·w dS
//! D:D = D_rr² + D_zz² + D_θθ² + 2 D_rz²,  D_θθ = v_r/r,  ∇·v = ∂v_r/∂r + v_r/r + ∂v_z/∂z
//! ```
//!
//! Elements: P2 velocity with the penalty acting on the element mean of the divergence (Π₀, a
//! P0 pressure eliminated element by element). This is the "reduced integration of the
//! volumetric part" of the paper in a form that does not lock: the P2–P0 pair is inf-sup
//! stable, so the divergence constraint is one per element (not one per quadrature point) and
//! the velocity stays accurate as κ grows (`tests/stokes_manufactured_solution.rs`). The element
//! pressure is `p_e = −κ Π₀(∇·v)`.
//!
//! The γ term (grad-div stabilisation of the divergence left inside each element, bounded
//! γ = `grad_div_factor`·μ, consistent because the exact flow is divergence-free) keeps the
//! quadrature-point volumes that Π₀ alone lets drift by tens of per cent near the contact line
//! in a Lagrangian impact: the mass carried by the reference configuration then matches the
//! deformed geometry, and remeshing changes the kinetic energy by 0.4 % of the initial over an
//! impact instead of 17 % (data/studies/impact-grad-div.csv). It does not lock for γ/μ ≤ 10⁴
//! and reduces the manufactured-solution error (`tests/stokes_manufactured_solution.rs`).

use crate::fe::fem::{
    divergence_row, element_volume, quadrature, strain_rows, ElementNodes, Inverted, QuadPoint,
};

pub type ElementMatrix = [[f64; 12]; 12];

/// Viscous matrix ∫ 2μ D(N_a e_c) : D(N_b e_d) dV (N s/m = kg/s).
pub fn viscous_matrix(qp: &[QuadPoint; 7], viscosity: f64) -> ElementMatrix {
    let mut k = [[0.0; 12]; 12];
    for q in qp {
        let b = strain_rows(q);
        for i in 0..12 {
            for j in 0..=i {
                let mut s = 0.0;
                for row in &b {
                    s += row[i] * row[j];
                }
                k[i][j] += 2.0 * viscosity * s * q.dv;
            }
        }
    }
    mirror_lower(k)
}

/// The symmetric matrix of which `k` holds the lower triangle: the element forms are
/// symmetric, so only j ≤ i is computed.
fn mirror_lower(mut k: ElementMatrix) -> ElementMatrix {
    for i in 0..12 {
        for j in 0..i {
            k[j][i] = k[i][j];
        }
    }
    k
}

/// Mean-divergence vector g (∫ ∇·N dV) and element volume: Π₀(∇·v) = g·v / V_e.
pub fn divergence_vector(qp: &[QuadPoint; 7]) -> ([f64; 12], f64) {
    let mut g = [0.0; 12];
    for q in qp {
        let d = divergence_row(q);
        for i in 0..12 {
            g[i] += d[i] * q.dv;
        }
    }
    (g, element_volume(qp))
}

/// Penalty matrix κ g gᵀ / V_e of the P0-projected divergence (eq. (13)).
pub fn penalty_divergence(qp: &[QuadPoint; 7], kappa: f64) -> ElementMatrix {
    let (g, v) = divergence_vector(qp);
    let mut k = [[0.0; 12]; 12];
    for i in 0..12 {
        for j in 0..12 {
            k[i][j] = kappa * g[i] * g[j] / v;
        }
    }
    k
}

/// Grad-div stabilisation of the divergence left inside the element:
/// ∫ γ (∇·N_a − Π₀∇·N_a)(∇·N_b − Π₀∇·N_b) dV (kg/s). Bounded γ (a few μ … 10³ μ) does not lock.
pub fn divergence_fluctuation(qp: &[QuadPoint; 7], gamma: f64) -> ElementMatrix {
    let (g, v) = divergence_vector(qp);
    let mut k = [[0.0; 12]; 12];
    for q in qp {
        let d = divergence_row(q);
        for i in 0..12 {
            let di = d[i] - g[i] / v;
            for j in 0..=i {
                k[i][j] += gamma * (di * (d[j] - g[j] / v)) * q.dv;
            }
        }
    }
    mirror_lower(k)
}

/// Element pressure p_e = −κ Π₀(∇·v) (Pa) from the element's nodal velocities.
pub fn element_pressure(qp: &[QuadPoint; 7], kappa: f64, v: &[[f64; 2]; 6]) -> f64 {
    let (g, vol) = divergence_vector(qp);
    let mut s = 0.0;
    for a in 0..6 {
        s += g[2 * a] * v[a][0] + g[2 * a + 1] * v[a][1];
    }
    -kappa * s / vol
}

/// Coordinates of a triangle's six nodes.
pub fn element_nodes(x: &[[f64; 2]], t: &[usize; 6]) -> ElementNodes {
    [x[t[0]], x[t[1]], x[t[2]], x[t[3]], x[t[4]], x[t[5]]]
}

/// Quadrature of triangle `t` on positions `x`.
pub fn element_quadrature(x: &[[f64; 2]], t: &[usize; 6]) -> Result<[QuadPoint; 7], Inverted> {
    quadrature(&element_nodes(x, t))
}
