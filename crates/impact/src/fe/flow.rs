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
    divergence_row, element_volume, quadrature, ElementNodes, Inverted, QuadPoint,
};

pub type ElementMatrix = [[f64; 12]; 12];

/// Viscous matrix ∫ 2μ D(N_a e_c) : D(N_b e_d) dV (N s/m = kg/s), node block by node block:
/// with D:D = D_rr² + D_zz² + D_θθ² + 2 D_rz²,
///
/// ```text
/// K_ar,br = 2μ ∫ (N_a,r N_b,r + N_a N_b / r² + ½ N_a,z N_b,z)   K_az,bz = 2μ ∫ (N_a,z N_b,z + ½ N_a,r N_b,r)
/// K_ar,bz = 2μ ∫ ½ N_a,z N_b,r                                  K_az,br = K_bz,ar
/// ```
///
/// (the products of `fem::strain_rows` without their zeros).
pub fn viscous_matrix(qp: &[QuadPoint; 7], viscosity: f64) -> ElementMatrix {
    let mut k = [[0.0; 12]; 12];
    for q in qp {
        let w = 2.0 * viscosity * q.dv;
        let hoop: [f64; 6] = std::array::from_fn(|a| q.n[a] / q.r);
        for a in 0..6 {
            let [ar, az] = q.dn[a];
            for b in 0..=a {
                let [br, bz] = q.dn[b];
                k[2 * a][2 * b] += w * (ar * br + hoop[a] * hoop[b] + 0.5 * az * bz);
                k[2 * a + 1][2 * b + 1] += w * (az * bz + 0.5 * ar * br);
                k[2 * a][2 * b + 1] += w * 0.5 * az * br;
                k[2 * a + 1][2 * b] += w * 0.5 * ar * bz;
            }
        }
    }
    // node blocks b ≤ a are computed; the block (a, b) holds (az, br) at [2a+1][2b], whose
    // mirror [2b][2a+1] is the block (b, a)'s (br, az)
    for a in 0..6 {
        for b in 0..a {
            for (i, j) in [(0, 0), (1, 1), (0, 1), (1, 0)] {
                k[2 * b + j][2 * a + i] = k[2 * a + i][2 * b + j];
            }
        }
    }
    k
}

/// The volumetric terms of one element together, the P0 penalty and the grad-div term:
/// κ g gᵀ/V + γ ∫ (d − g/V)(d − g/V)ᵀ dV = γ ∫ d dᵀ dV + (κ − γ) g gᵀ/V, with d the
/// divergence row of a point and g = ∫ d dV (`penalty_divergence` + `divergence_fluctuation`
/// in one pass over the points).
pub fn volumetric_matrix(qp: &[QuadPoint; 7], kappa: f64, gamma: f64) -> ElementMatrix {
    let mut k = [[0.0; 12]; 12];
    let mut g = [0.0; 12];
    for q in qp {
        let d = divergence_row(q);
        for i in 0..12 {
            g[i] += d[i] * q.dv;
            let wi = gamma * q.dv * d[i];
            for j in 0..=i {
                k[i][j] += wi * d[j];
            }
        }
    }
    let c = (kappa - gamma) / element_volume(qp);
    for i in 0..12 {
        for j in 0..=i {
            k[i][j] += c * g[i] * g[j];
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
            for j in 0..12 {
                k[i][j] += gamma * di * (d[j] - g[j] / v) * q.dv;
            }
        }
    }
    k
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::fem::{quadrature, strain_rows};

    /// A curved P2 triangle off the axis, so that every term is non-trivial.
    fn element() -> [QuadPoint; 7] {
        quadrature(&[
            [1.0e-5, 0.2e-5],
            [2.1e-5, 0.0],
            [1.3e-5, 1.1e-5],
            [1.55e-5, 0.15e-5],
            [1.75e-5, 0.6e-5],
            [1.1e-5, 0.62e-5],
        ])
        .unwrap()
    }

    /// The largest entry of |a − b| over the largest of |b|.
    fn relative_gap(a: &ElementMatrix, b: &ElementMatrix) -> f64 {
        let scale = b.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
        let gap = (0..144).fold(0.0f64, |m, k| {
            m.max((a[k / 12][k % 12] - b[k / 12][k % 12]).abs())
        });
        gap / scale
    }

    /// The blockwise viscous matrix is the quadrature of 2μ Bᵀ B with the strain rows B
    /// (D:D with the shear weighted twice), to round-off.
    #[test]
    fn viscous_matrix_is_the_strain_rows_product() {
        let (qp, mu) = (element(), 0.037);
        let mut full = [[0.0; 12]; 12];
        for q in &qp {
            let b = strain_rows(q);
            for i in 0..12 {
                for j in 0..12 {
                    full[i][j] += 2.0 * mu * q.dv * b.iter().map(|r| r[i] * r[j]).sum::<f64>();
                }
            }
        }
        // 1e-14: a few ulps of sums of some ten terms of either sign
        assert!(relative_gap(&viscous_matrix(&qp, mu), &full) < 1e-14);
    }

    /// The fused volumetric matrix is the penalty plus the grad-div term, to round-off of the
    /// penalty's size (κ/γ = 1e5 here, as the defaults' 1e7/100).
    #[test]
    fn volumetric_matrix_is_penalty_plus_grad_div() {
        let (qp, mu) = (element(), 0.037);
        let (kappa, gamma) = (1e7 * mu, 100.0 * mu);
        let mut sum = penalty_divergence(&qp, kappa);
        let fluctuation = divergence_fluctuation(&qp, gamma);
        for i in 0..12 {
            for j in 0..12 {
                sum[i][j] += fluctuation[i][j];
            }
        }
        assert!(relative_gap(&volumetric_matrix(&qp, kappa, gamma), &sum) < 1e-13);
    }
}
