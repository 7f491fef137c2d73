//! The droplet on its Lagrangian mesh and what is measured of it: the reference mass matrices,
//! the initial sphere, volume, kinetic and surface energy, the element viscosity μ(T), nodal
//! masses, enthalpy and solid fraction, and the spreading factor ξ.

use crate::flow::{element_nodes, ElementMatrix};
use crate::heat::{self};
use crate::mesh::{Mesh, Outline, Side};
use crate::model::Physics;
use crate::numerics::Numerics;
use crate::surface::edge_area;

/// The droplet at one time.
#[derive(Debug, Clone)]
pub struct Droplet {
    pub mesh: Mesh,
    pub v: Vec<[f64; 2]>,
    /// Nodal temperature (K); carried through remeshing.
    pub temperature: Vec<f64>,
    /// Material below the solidus at impact (the unmelted core), per node; carried through
    /// remeshing from the nearest old node.
    pub unmelted: Vec<bool>,
    /// Time (s) at which the node's material, molten at impact, fell below the solidus; NaN
    /// while molten (and for unmelted material). Carried like `unmelted`.
    pub solidified_s: Vec<f64>,
    pub in_contact: Vec<bool>,
    /// Contact force of each node (N, +z on the droplet), from the last step.
    pub contact_force: Vec<f64>,
    pub t: f64,
    /// Mesh generation counter (sparsity pattern identity).
    pub topology: usize,
    /// Element mass matrices of the mesh's reference configuration (its generation): mass is
    /// conserved node by node in the Lagrangian motion, so M does not follow the deformed
    /// volume (which the P0 penalty keeps only in the element mean).
    pub mass: Vec<ElementMatrix>,
    /// Mass per reference volume at each element's quadrature points (kg/m³), and the
    /// reference volume weights: ρ_q dV_q is the (conserved) mass the point carries. Remeshing
    /// resets it to the uniform density on the new mesh.
    pub density_q: Vec<[f64; 7]>,
    pub ref_dv: Vec<[f64; 7]>,
    /// Volume the droplet must keep (m³): that of the initial mesh; remeshing restores it.
    pub volume_m3: f64,
    /// The conducting substrate under the splat (None: the heat sink α_c (T − T_∞)); shared
    /// between the copies of a step and copied when a step changes it.
    pub substrate: Option<std::sync::Arc<crate::substrate::Substrate>>,
}

/// Element mass matrices Σ_q ρ_q N_a N_b dV_q at the mesh's current positions, with the
/// reference volume weights.
pub fn mass_with_density(
    mesh: &Mesh,
    density_q: &[[f64; 7]],
) -> Result<(Vec<ElementMatrix>, Vec<[f64; 7]>), String> {
    let mut masses = Vec::with_capacity(mesh.tri.len());
    let mut dvs = Vec::with_capacity(mesh.tri.len());
    for (t, rho) in mesh.tri.iter().zip(density_q) {
        let qp = crate::fem::quadrature(&element_nodes(&mesh.x, t)).map_err(|q| q.to_string())?;
        let mut m = [[0.0; 12]; 12];
        let mut dv = [0.0; 7];
        for (k, q) in qp.iter().enumerate() {
            dv[k] = q.dv;
            for a in 0..6 {
                for b in 0..6 {
                    let w = rho[k] * q.n[a] * q.n[b] * q.dv;
                    m[2 * a][2 * b] += w;
                    m[2 * a + 1][2 * b + 1] += w;
                }
            }
        }
        masses.push(m);
        dvs.push(dv);
    }
    Ok((masses, dvs))
}

/// Initial sphere of diameter `d` touching z = 0 at its lowest point, moving down at `speed`.
pub fn initial_droplet(
    d: f64,
    speed: f64,
    temperature: &dyn Fn(f64, f64) -> f64,
    density: f64,
    num: &Numerics,
) -> Result<Droplet, String> {
    let h = num.mesh_size_over_d * d;
    let radius = 0.5 * d;
    // finer near the first contact point (the bottom pole)
    let size = |r: f64, z: f64| {
        let dist = r.hypot(z) / d;
        h * (0.35 + 0.65 * (dist / 0.5).min(1.0))
    };
    let outline = Outline::sphere(radius, 0.0, size);
    let mesh = Mesh::from_outline(&outline, h).map_err(|e| e.to_string())?;
    let n = mesh.x.len();
    let mut in_contact = vec![false; n];
    for (i, p) in mesh.x.iter().enumerate() {
        in_contact[i] = p[1] <= 1e-12 * d;
    }
    let temperature = mesh
        .x
        .iter()
        .map(|p| temperature(p[0], p[1] - radius))
        .collect();
    let density_q = vec![[density; 7]; mesh.tri.len()];
    let (mass, ref_dv) = mass_with_density(&mesh, &density_q)?;
    Ok(Droplet {
        volume_m3: volume(&mesh),
        v: vec![[0.0, -speed]; n],
        temperature,
        unmelted: vec![false; n],
        solidified_s: vec![f64::NAN; n],
        in_contact,
        contact_force: vec![0.0; n],
        mesh,
        t: 0.0,
        topology: 0,
        mass,
        density_q,
        ref_dv,
        substrate: None,
    })
}

/// Revolved volume of the mesh (m³).
pub fn volume(mesh: &Mesh) -> f64 {
    mesh.outline().revolved_volume()
}

/// Boundary edges that carry surface tension: free surface, not lying on the substrate.
pub(crate) fn free_edges<'a>(d: &'a Droplet) -> impl Iterator<Item = [usize; 3]> + 'a {
    d.mesh
        .boundary
        .iter()
        .filter(move |(e, s)| *s == Side::Surface && !edge_on_substrate(&d.in_contact, e))
        .map(|(e, _)| *e)
}

pub(crate) fn surface_energy(d: &Droplet, sigma: f64) -> f64 {
    free_edges(d)
        .map(|e| sigma * edge_area(&[d.mesh.x[e[0]], d.mesh.x[e[1]], d.mesh.x[e[2]]]))
        .sum()
}

/// ½ Vᵀ M V with the droplet's (reference) mass matrices (J).
pub(crate) fn kinetic_energy(d: &Droplet) -> f64 {
    d.mesh
        .tri
        .iter()
        .zip(&d.mass)
        .map(|(t, m)| 0.5 * quad_form(m, &local(&d.v, t), &local(&d.v, t)))
        .sum()
}

pub(crate) fn local(v: &[[f64; 2]], t: &[usize; 6]) -> [f64; 12] {
    let mut out = [0.0; 12];
    for a in 0..6 {
        out[2 * a] = v[t[a]][0];
        out[2 * a + 1] = v[t[a]][1];
    }
    out
}

pub(crate) fn quad_form(m: &ElementMatrix, a: &[f64; 12], b: &[f64; 12]) -> f64 {
    let mut s = 0.0;
    for i in 0..12 {
        for j in 0..12 {
            s += a[i] * m[i][j] * b[j];
        }
    }
    s
}

/// Element viscosities from the nodal temperatures (vertex mean), or μ(T_0) when isothermal.
pub fn element_viscosity(d: &Droplet, phys: &Physics, isothermal: Option<f64>) -> Vec<f64> {
    d.mesh
        .tri
        .iter()
        .map(|t| match isothermal {
            Some(t0) => phys.viscosity_Pa_s(t0),
            None => phys.viscosity_Pa_s(
                (d.temperature[t[0]] + d.temperature[t[1]] + d.temperature[t[2]]) / 3.0,
            ),
        })
        .collect()
}

/// Area-weighted mean temperature of the free surface (K): the radiating faces.
pub fn mean_surface_temperature_K(d: &Droplet) -> f64 {
    let (mut area, mut sum) = (0.0, 0.0);
    for e in free_edges(d) {
        let x = [d.mesh.x[e[0]], d.mesh.x[e[1]], d.mesh.x[e[2]]];
        for q in crate::surface::edge_quadrature(&x) {
            let t: f64 = (0..3).map(|a| q.n[a] * d.temperature[e[a]]).sum();
            area += q.ds;
            sum += t * q.ds;
        }
    }
    sum / area
}

/// The nodes' conserved masses (kg): the HRZ lumping of the reference-configuration mass
/// matrices the mechanics uses (each element's mass shared in proportion to its diagonal).
pub fn nodal_masses(d: &Droplet) -> Vec<f64> {
    let mut out = vec![0.0; d.mesh.x.len()];
    for (t, m) in d.mesh.tri.iter().zip(&d.mass) {
        let diag: [f64; 6] = std::array::from_fn(|a| m[2 * a][2 * a]);
        // one velocity component's block sums to the element mass
        let total: f64 = (0..6)
            .flat_map(|a| (0..6).map(move |b| (a, b)))
            .map(|(a, b)| m[2 * a][2 * b])
            .sum();
        let sum: f64 = diag.iter().sum();
        for a in 0..6 {
            out[t[a]] += diag[a] * total / sum;
        }
    }
    out
}

/// Mass fraction below the solidus.
pub(crate) fn solid_fraction(d: &Droplet, phys: &Physics) -> f64 {
    let m = nodal_masses(d);
    let total: f64 = m.iter().sum();
    m.iter()
        .zip(&d.temperature)
        .filter(|(_, t)| **t < phys.solidus_K)
        .map(|(m, _)| m)
        .sum::<f64>()
        / total
}

/// Enthalpy of the droplet Σ m_i H(T_i) (J).
pub(crate) fn droplet_enthalpy(d: &Droplet, phys: &Physics) -> f64 {
    heat::Thermal::from_temperatures(&phys.material(), &d.temperature).total_J(&nodal_masses(d))
}

/// Spreading degree 2 max r / d and contact diameter ratio.
pub fn spreading(d: &Droplet, diameter: f64) -> (f64, f64) {
    let rmax = d.mesh.x.iter().map(|p| p[0]).fold(0.0, f64::max);
    let rc = d
        .mesh
        .x
        .iter()
        .zip(&d.in_contact)
        .filter(|(_, c)| **c)
        .map(|(p, _)| p[0])
        .fold(0.0, f64::max);
    (2.0 * rmax / diameter, 2.0 * rc / diameter)
}

/// A boundary edge (its three nodes, ends first and last) lies on the substrate when both its
/// end vertices are in the contact set.
pub fn edge_on_substrate(in_contact: &[bool], e: &[usize; 3]) -> bool {
    in_contact[e[0]] && in_contact[e[2]]
}
