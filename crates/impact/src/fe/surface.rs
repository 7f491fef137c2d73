//! Boundary edges (quadratic, three nodes) and the surface-tension load.
//!
//! Edge `[a, m, b]` with ξ ∈ [−1, 1]: `N = (ξ(ξ−1)/2, 1 − ξ², ξ(ξ+1)/2)`, tangent
//! `t = (∂x/∂ξ)/|∂x/∂ξ|`, outward normal `n = (t_z, −t_r)` (the boundary runs counter-clockwise),
//! surface element `dS = 2π r |∂x/∂ξ| dξ`. Four-point Gauss rule (interior points: r > 0).
//!
//! Surface tension (Laplace's law as a surface load, both curvatures of the axisymmetric surface),
//! in the weak form that needs no curvature (docs/design.md, "Surface tension"):
//!
//! ```text
//! ∫_Γ σ κ n·w dS = −∫_Γ σ ∇_Γx : ∇_Γw dS = −∫_Γ σ (t·∂w/∂s + w_r/r) dS
//! ```
//!
//! taken semi-implicitly (Bänsch 2001): the geometry of the new time, x^{n+1} = x^n + τ v^{n+1},
//! so the load splits into an explicit part at x^n and the matrix τσ ∫ (∂v/∂s·∂w/∂s + v_r w_r/r²) dS
//! on the left, which removes the capillary time-step limit of an explicit surface tension.

/// One quadrature point on a boundary edge.
#[derive(Debug, Clone, Copy)]
pub struct EdgePoint {
    pub n: [f64; 3],
    /// ∂N/∂s.
    pub dn_ds: [f64; 3],
    pub r: f64,
    pub z: f64,
    /// Unit tangent (direction of traversal) and outward normal.
    pub tangent: [f64; 2],
    pub normal: [f64; 2],
    /// Surface weight 2π r ds (m²).
    pub ds: f64,
}

const GAUSS4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// Quadrature points of the edge through `x = [a, m, b]`.
pub fn edge_quadrature(x: &[[f64; 2]; 3]) -> [EdgePoint; 4] {
    GAUSS4.map(|(xi, w)| {
        let n = [0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)];
        let dn = [xi - 0.5, -2.0 * xi, xi + 0.5];
        let (mut r, mut z, mut dr, mut dz) = (0.0, 0.0, 0.0, 0.0);
        for k in 0..3 {
            r += n[k] * x[k][0];
            z += n[k] * x[k][1];
            dr += dn[k] * x[k][0];
            dz += dn[k] * x[k][1];
        }
        let len = dr.hypot(dz);
        let tangent = [dr / len, dz / len];
        EdgePoint {
            n,
            dn_ds: dn.map(|d| d / len),
            r,
            z,
            tangent,
            normal: [tangent[1], -tangent[0]],
            ds: 2.0 * std::f64::consts::PI * r * len * w,
        }
    })
}

/// Explicit surface-tension load −σ ∫ (t·∂N_a/∂s e_c + δ_cr N_a / r) dS on the edge's
/// 3 nodes × 2 components (N).
pub fn surface_tension_load(x: &[[f64; 2]; 3], sigma: f64) -> [[f64; 2]; 3] {
    let mut f = [[0.0; 2]; 3];
    for q in edge_quadrature(x) {
        for a in 0..3 {
            f[a][0] -= sigma * (q.tangent[0] * q.dn_ds[a] + q.n[a] / q.r) * q.ds;
            f[a][1] -= sigma * (q.tangent[1] * q.dn_ds[a]) * q.ds;
        }
    }
    f
}

/// The explicit load of a multistep step: the semi-implicit form with the positions `p`
/// (the step's history position X̂) on the surface of the geometry `x` (its extrapolation X*),
/// −σ ∫_Γ(x) (∂p/∂s·∂N_a/∂s e_c + δ_cr p_r N_a / r²) dS (N). With p = x it is
/// `surface_tension_load` (∂x/∂s = t, x_r = r); evaluated on X* rather than on X̂ the surface
/// is O(τ²) from the step's end, which keeps the surface tension second order.
pub fn surface_tension_load_of(x: &[[f64; 2]; 3], p: &[[f64; 2]; 3], sigma: f64) -> [[f64; 2]; 3] {
    let mut f = [[0.0; 2]; 3];
    for q in edge_quadrature(x) {
        let (mut dp_ds, mut p_r) = ([0.0; 2], 0.0);
        for k in 0..3 {
            dp_ds[0] += q.dn_ds[k] * p[k][0];
            dp_ds[1] += q.dn_ds[k] * p[k][1];
            p_r += q.n[k] * p[k][0];
        }
        for a in 0..3 {
            f[a][0] -= sigma * (dp_ds[0] * q.dn_ds[a] + p_r * q.n[a] / (q.r * q.r)) * q.ds;
            f[a][1] -= sigma * (dp_ds[1] * q.dn_ds[a]) * q.ds;
        }
    }
    f
}

/// Semi-implicit surface-tension matrix τσ ∫ (∂N_a/∂s ∂N_b/∂s δ_cd + δ_cr δ_dr N_a N_b / r²) dS,
/// local dof 2a + c on the edge's nodes (kg/s).
pub fn surface_tension_matrix(x: &[[f64; 2]; 3], sigma: f64, tau: f64) -> [[f64; 6]; 6] {
    let mut k = [[0.0; 6]; 6];
    for q in edge_quadrature(x) {
        for a in 0..3 {
            for b in 0..3 {
                let s = tau * sigma * q.dn_ds[a] * q.dn_ds[b] * q.ds;
                k[2 * a][2 * b] += s + tau * sigma * q.n[a] * q.n[b] / (q.r * q.r) * q.ds;
                k[2 * a + 1][2 * b + 1] += s;
            }
        }
    }
    k
}

/// Area of the revolved edge ∫ dS (m²): the surface energy is σ times the sum over the free surface.
pub fn edge_area(x: &[[f64; 2]; 3]) -> f64 {
    edge_quadrature(x).iter().map(|q| q.ds).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The multistep load with the positions of the geometry itself is the load.
    #[test]
    fn the_multistep_load_of_the_geometry_itself_is_the_load() {
        let x = [[0.3, 1.0], [0.5, 0.9], [0.7, 0.6]];
        let (a, b) = (
            surface_tension_load(&x, 0.5),
            surface_tension_load_of(&x, &x, 0.5),
        );
        for k in 0..3 {
            for c in 0..2 {
                assert!((a[k][c] - b[k][c]).abs() < 1e-14 * a[k][c].abs().max(1.0));
            }
        }
    }

    /// On a sphere of radius R the load on each node equals the Laplace pressure 2σ/R times
    /// the node's share of n dS: Σ_a f_a·e_c = ∮ (2σ/R)(−n_c) N_a dS. Checked through the
    /// total vertical force on the upper quarter arc.
    #[test]
    fn sphere_load_equals_laplace_pressure_on_the_arc() {
        let (radius, sigma) = (1.0, 1.0);
        let n = 64;
        let arc = |k: f64| {
            let a = std::f64::consts::FRAC_PI_2 * k / n as f64;
            [radius * a.cos(), radius * a.sin()]
        };
        let (mut fz, mut exact) = (0.0, 0.0);
        for k in 0..n {
            let x = [arc(k as f64), arc(k as f64 + 0.5), arc(k as f64 + 1.0)];
            let f = surface_tension_load(&x, sigma);
            // interior nodes get contributions from both neighbours: sum all, the end nodes
            // carry the end-point terms of the integration by parts
            fz += f.iter().map(|v| v[1]).sum::<f64>();
            for q in edge_quadrature(&x) {
                exact += -2.0 * sigma / radius * q.normal[1] * q.ds;
            }
        }
        // ∫ σκ n dS = −σ∮∇_Γ·(...)... the weak form differs from the strong one by the
        // boundary term σ t 2πr at the arc's ends: at the equator t = (0, 1), r = 1: +2πσ in z;
        // at the pole r = 0 it vanishes.
        let boundary_term = 2.0 * std::f64::consts::PI * sigma * radius;
        assert!(
            (fz - (exact + boundary_term)).abs() < 1e-6 * boundary_term,
            "{fz} vs {}",
            exact + boundary_term
        );
    }
}
