//! Quadratic triangles in axisymmetry: shape functions, quadrature, and the one place where the
//! axisymmetric volume weight `dV = 2π r dA` is applied.
//!
//! Reference triangle with barycentric L1 = 1 − ξ − η, L2 = ξ, L3 = η; P2 shape functions
//! `N_a = L_a (2 L_a − 1)` (vertices) and `4 L_a L_b` (edges). Isoparametric: the element
//! geometry is interpolated with the same functions, so curved (moving) edges are exact.
//! Quadrature: the 7-point degree-5 rule of Dunavant (1985), points interior, so 1/r (the hoop
//! strain v_r/r) is never evaluated on the axis.

/// One quadrature point of a mapped element.
#[derive(Debug, Clone, Copy)]
pub struct QuadPoint {
    /// Shape function values.
    pub n: [f64; 6],
    /// Shape function gradients (∂/∂r, ∂/∂z).
    pub dn: [[f64; 2]; 6],
    pub r: f64,
    pub z: f64,
    /// Volume weight `2π r |J| w_ref` (m³).
    pub dv: f64,
}

/// Dunavant's 7-point rule: (ξ, η, weight) with weights summing to ½ (the reference area).
pub const RULE7: [(f64, f64, f64); 7] = {
    const A1: f64 = 0.059_715_871_789_770;
    const B1: f64 = 0.470_142_064_105_115;
    const W1: f64 = 0.132_394_152_788_506 / 2.0;
    const A2: f64 = 0.797_426_985_353_087;
    const B2: f64 = 0.101_286_507_323_456;
    const W2: f64 = 0.125_939_180_544_827 / 2.0;
    [
        (1.0 / 3.0, 1.0 / 3.0, 0.225 / 2.0),
        (B1, B1, W1),
        (A1, B1, W1),
        (B1, A1, W1),
        (B2, B2, W2),
        (A2, B2, W2),
        (B2, A2, W2),
    ]
};

/// The shape functions and reference derivatives at the points of `RULE7`, evaluated once
/// at compile time (the same operations as at run time: no contraction to fused multiply-adds).
const RULE7_SHAPES: [([f64; 6], [[f64; 2]; 6]); 7] = {
    let mut out = [([0.0; 6], [[0.0; 2]; 6]); 7];
    let mut q = 0;
    while q < 7 {
        out[q] = shape(RULE7[q].0, RULE7[q].1);
        q += 1;
    }
    out
};

/// ∂(4 a b)/∂(ξ, η) of an edge function from its two barycentrics and their gradients.
const fn edge_gradient(a: f64, da: [f64; 2], b: f64, db: [f64; 2]) -> [f64; 2] {
    [4.0 * (a * db[0] + b * da[0]), 4.0 * (a * db[1] + b * da[1])]
}

/// P2 shape functions and their reference derivatives at (ξ, η).
pub const fn shape(xi: f64, eta: f64) -> ([f64; 6], [[f64; 2]; 6]) {
    let (l1, l2, l3) = (1.0 - xi - eta, xi, eta);
    let (d1, d2, d3) = ([-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]);
    let n = [
        l1 * (2.0 * l1 - 1.0),
        l2 * (2.0 * l2 - 1.0),
        l3 * (2.0 * l3 - 1.0),
        4.0 * l1 * l2,
        4.0 * l2 * l3,
        4.0 * l3 * l1,
    ];
    let dn = [
        [(4.0 * l1 - 1.0) * d1[0], (4.0 * l1 - 1.0) * d1[1]],
        [(4.0 * l2 - 1.0) * d2[0], (4.0 * l2 - 1.0) * d2[1]],
        [(4.0 * l3 - 1.0) * d3[0], (4.0 * l3 - 1.0) * d3[1]],
        edge_gradient(l1, d1, l2, d2),
        edge_gradient(l2, d2, l3, d3),
        edge_gradient(l3, d3, l1, d1),
    ];
    (n, dn)
}

/// The element's corner and edge coordinates, in the node order of [`crate::fe::mesh::Mesh::tri`].
pub type ElementNodes = [[f64; 2]; 6];

/// A quadrature point where the isoparametric map folds (|J| ≤ 0): the element is inverted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inverted {
    pub r: f64,
    pub z: f64,
}

impl std::fmt::Display for Inverted {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "inverted element at r = {:.3e} m, z = {:.3e} m",
            self.r, self.z
        )
    }
}

/// Maps the 7 quadrature points onto the element; fails on a non-positive Jacobian.
pub fn quadrature(x: &ElementNodes) -> Result<[QuadPoint; 7], Inverted> {
    let mut out = [QuadPoint {
        n: [0.0; 6],
        dn: [[0.0; 2]; 6],
        r: 0.0,
        z: 0.0,
        dv: 0.0,
    }; 7];
    for (q, &(_, _, w)) in RULE7.iter().enumerate() {
        let (n, dref) = RULE7_SHAPES[q];
        let (mut r, mut z) = (0.0, 0.0);
        let mut j = [[0.0; 2]; 2]; // j[i][k] = ∂x_i/∂ξ_k
        for a in 0..6 {
            r += n[a] * x[a][0];
            z += n[a] * x[a][1];
            for i in 0..2 {
                for k in 0..2 {
                    j[i][k] += x[a][i] * dref[a][k];
                }
            }
        }
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        // written so that a NaN Jacobian or radius is refused too
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(det > 0.0) || !(r > 0.0) {
            return Err(Inverted { r, z });
        }
        // ∇N = J^{-T} ∇_ξ N
        let inv = [
            [j[1][1] / det, -j[0][1] / det],
            [-j[1][0] / det, j[0][0] / det],
        ];
        let mut dn = [[0.0; 2]; 6];
        for a in 0..6 {
            dn[a][0] = dref[a][0] * inv[0][0] + dref[a][1] * inv[1][0];
            dn[a][1] = dref[a][0] * inv[0][1] + dref[a][1] * inv[1][1];
        }
        out[q] = QuadPoint {
            n,
            dn,
            r,
            z,
            dv: 2.0 * std::f64::consts::PI * r * det * w,
        };
    }
    Ok(out)
}

/// Local dof index of node a, component c (0 = r, 1 = z).
#[inline]
pub fn dof(a: usize, c: usize) -> usize {
    2 * a + c
}

/// Rows (D_rr, D_zz, D_θθ, √2 D_rz) of the rate of deformation for the 12 local dofs at a point.
pub fn strain_rows(q: &QuadPoint) -> [[f64; 12]; 4] {
    let mut b = [[0.0; 12]; 4];
    let s = std::f64::consts::FRAC_1_SQRT_2;
    for a in 0..6 {
        b[0][dof(a, 0)] = q.dn[a][0];
        b[1][dof(a, 1)] = q.dn[a][1];
        b[2][dof(a, 0)] = q.n[a] / q.r;
        b[3][dof(a, 0)] = s * q.dn[a][1];
        b[3][dof(a, 1)] = s * q.dn[a][0];
    }
    b
}

/// Divergence ∂v_r/∂r + v_r/r + ∂v_z/∂z of the 12 local dofs at a point.
pub fn divergence_row(q: &QuadPoint) -> [f64; 12] {
    let mut g = [0.0; 12];
    for a in 0..6 {
        g[dof(a, 0)] = q.dn[a][0] + q.n[a] / q.r;
        g[dof(a, 1)] = q.dn[a][1];
    }
    g
}

/// Element volume ∫ dV (m³).
pub fn element_volume(qp: &[QuadPoint; 7]) -> f64 {
    qp.iter().map(|q| q.dv).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadrature_integrates_the_revolved_volume_of_a_triangle() {
        // Triangle (1,0),(2,0),(1,1): ∫ 2π r dA = 2π · area · r_centroid = 2π · 0.5 · 4/3.
        let x = [
            [1.0, 0.0],
            [2.0, 0.0],
            [1.0, 1.0],
            [1.5, 0.0],
            [1.5, 0.5],
            [1.0, 0.5],
        ];
        let v = element_volume(&quadrature(&x).unwrap());
        assert!((v - 2.0 * std::f64::consts::PI * 0.5 * 4.0 / 3.0).abs() < 1e-12);
        // reversed orientation is an inverted element
        let y = [x[0], x[2], x[1], x[5], x[4], x[3]];
        assert!(quadrature(&y).is_err());
    }

    #[test]
    fn shape_functions_partition_unity_and_reproduce_quadratics() {
        let x = [
            [1.0, 0.0],
            [2.0, 0.2],
            [1.1, 1.0],
            [1.5, 0.05],
            [1.6, 0.65],
            [1.0, 0.5],
        ];
        for q in quadrature(&x).unwrap() {
            let s: f64 = q.n.iter().sum();
            assert!((s - 1.0).abs() < 1e-13);
            let gr: f64 = (0..6).map(|a| q.dn[a][0] * x[a][0]).sum();
            let gz: f64 = (0..6).map(|a| q.dn[a][0] * x[a][1]).sum();
            assert!((gr - 1.0).abs() < 1e-12 && gz.abs() < 1e-12);
        }
    }
}
