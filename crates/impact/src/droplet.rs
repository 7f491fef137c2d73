//! The droplet on its Lagrangian mesh and what is measured of it: the reference mass matrices,
//! the initial sphere, its thermal state (the nodal enthalpy, [`ThermalState`]), volume, kinetic
//! and surface energy, the element viscosity μ(T, f_l), nodal masses, enthalpy and solid
//! fraction, and the spreading factor ξ.
//!
//! The thermal state is the nodal specific enthalpy H_i (J/kg), the variable of the heat
//! equation ρ ∂H/∂t = ∇·(λ∇T) + Φ (eq. (24)); the temperature and the liquid fraction follow
//! from it through the material's law (`flight::Material`):
//!
//! ```text
//! T_i = T(H_i),   f_l,i = f_l(H_i),   E = Σ_i m_i H_i   (J)
//! ```
//!
//! For a material with a mushy band T(H) is one-to-one and T would do as the state; for a pure
//! material (T_S = T_L = T_m) T = T_m over the whole plateau c T_m ≤ H ≤ c T_m + q_L, so only H
//! says how much latent heat a node still holds (issue 26: a state rebuilt from T every step
//! lost it, and the heat budget of alumina closed to 0.8).

use crate::fe::flow::{element_nodes, ElementMatrix};
use crate::fe::mesh::{Mesh, Outline, Side};
use crate::fe::surface::edge_area;
use crate::numerics::Numerics;
use crate::physics::model::Physics;
use flight::Material;

/// The droplet's thermal state at its nodes: the specific enthalpy H_i (J/kg), which the heat
/// step advances and remeshing carries, and what it determines through the material's law, the
/// temperature T(H_i) (K) and the liquid fraction f_l(H_i). The fields are private so that every
/// change goes through H (`from_enthalpies`): T alone loses a pure material's latent heat.
#[derive(Debug, Clone, PartialEq)]
pub struct ThermalState {
    enthalpy_J_kg: Vec<f64>,
    temperature_K: Vec<f64>,
    liquid_fraction: Vec<f64>,
}

impl ThermalState {
    /// The state of the nodal enthalpies `h` (J/kg) of `material`.
    pub fn from_enthalpies(material: &Material, enthalpy_J_kg: Vec<f64>) -> ThermalState {
        let law = |h: f64| {
            (
                material.temperature_of_enthalpy(h).0,
                material.liquid_fraction_of_enthalpy(h),
            )
        };
        let (temperature_K, liquid_fraction) = enthalpy_J_kg.iter().map(|&h| law(h)).unzip();
        ThermalState {
            enthalpy_J_kg,
            temperature_K,
            liquid_fraction,
        }
    }

    /// The state of nodal temperatures (K): H = H(T), which at a pure material's melting point
    /// is the liquid's (H(T_m) = c T_m + q_L). For initial states; a state that has evolved
    /// must be carried as its enthalpy.
    pub fn from_temperatures(material: &Material, temperature_K: &[f64]) -> ThermalState {
        let h = temperature_K
            .iter()
            .map(|&t| material.enthalpy_J_kg(t))
            .collect();
        ThermalState::from_enthalpies(material, h)
    }

    /// Nodal specific enthalpy H_i (J/kg): the state.
    pub fn enthalpy_J_kg(&self) -> &[f64] {
        &self.enthalpy_J_kg
    }

    /// Nodal temperature T(H_i) (K).
    pub fn temperature_K(&self) -> &[f64] {
        &self.temperature_K
    }

    /// Nodal liquid fraction f_l(H_i), the fraction of the latent heat a node holds.
    pub fn liquid_fraction(&self) -> &[f64] {
        &self.liquid_fraction
    }

    /// The state as the heat step takes it.
    pub fn as_heat_state(&self) -> crate::physics::heat::Thermal {
        crate::physics::heat::Thermal {
            enthalpy_J_kg: self.enthalpy_J_kg.clone(),
        }
    }
}

/// The droplet at one time.
#[derive(Debug, Clone)]
pub struct Droplet {
    pub mesh: Mesh,
    pub v: Vec<[f64; 2]>,
    /// Nodal enthalpy, temperature and liquid fraction; the enthalpy is carried through
    /// remeshing and the rest follows from it.
    pub thermal: ThermalState,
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
    /// Element mass matrices of the mesh's reference configuration (its generation): mass is
    /// conserved node by node in the Lagrangian motion, so M does not follow the deformed
    /// volume (which the P0 penalty keeps only in the element mean). Fixed for the mesh's life,
    /// so shared between the copies a step makes.
    pub mass: std::sync::Arc<Vec<ElementMatrix>>,
    /// Mass per reference volume at each element's quadrature points (kg/m³), and the
    /// reference volume weights: ρ_q dV_q is the (conserved) mass the point carries. Remeshing
    /// resets it to the uniform density on the new mesh.
    pub density_q: Vec<[f64; 7]>,
    pub ref_dv: Vec<[f64; 7]>,
    /// Volume the droplet must keep (m³): that of the initial mesh; remeshing restores it.
    pub volume_m3: f64,
    /// The conducting substrate under the splat (None: the heat sink α_c (T − T_∞)); shared
    /// between the copies of a step and copied when a step changes it.
    pub substrate: Option<std::sync::Arc<crate::physics::substrate::Substrate>>,
    /// The accepted flow step that led to this state, on the same nodes (None on a new mesh):
    /// the history a multistep scheme needs (`crate::run::flow_scheme`).
    pub previous: Option<std::sync::Arc<PreviousStep>>,
}

/// The state before the last accepted flow step and that step's size.
#[derive(Debug, Clone, PartialEq)]
pub struct PreviousStep {
    /// Nodal positions Xⁿ⁻¹ (m).
    pub x: Vec<[f64; 2]>,
    /// Nodal velocities Vⁿ⁻¹ (m/s).
    pub v: Vec<[f64; 2]>,
    /// τ_{n−1} (s).
    pub tau_s: f64,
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
        let qp =
            crate::fe::fem::quadrature(&element_nodes(&mesh.x, t)).map_err(|q| q.to_string())?;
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

/// Initial sphere of diameter `d` touching z = 0 at its lowest point, moving down at `speed`,
/// of `material` (its density and enthalpy law) at `temperature(r, z)` (K, z from the centre).
pub fn initial_droplet(
    d: f64,
    speed: f64,
    temperature: &dyn Fn(f64, f64) -> f64,
    material: &Material,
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
    droplet_on_mesh(mesh, d, speed, temperature, material)
}

/// A droplet of diameter `d` on `mesh` (resting on z = 0, centred at z = d/2), moving down at
/// `speed`, of `material` at `temperature(r, z)` (K, z from the centre); the nodes on z = 0
/// in contact.
pub fn droplet_on_mesh(
    mesh: Mesh,
    d: f64,
    speed: f64,
    temperature: &dyn Fn(f64, f64) -> f64,
    material: &Material,
) -> Result<Droplet, String> {
    let density = material.density_kg_m3;
    let radius = 0.5 * d;
    let n = mesh.x.len();
    let mut in_contact = vec![false; n];
    for (i, p) in mesh.x.iter().enumerate() {
        in_contact[i] = p[1] <= 1e-12 * d;
    }
    let temperature: Vec<f64> = mesh
        .x
        .iter()
        .map(|p| temperature(p[0], p[1] - radius))
        .collect();
    let density_q = vec![[density; 7]; mesh.tri.len()];
    let (mass, ref_dv) = mass_with_density(&mesh, &density_q)?;
    Ok(Droplet {
        volume_m3: volume(&mesh),
        v: vec![[0.0, -speed]; n],
        thermal: ThermalState::from_temperatures(material, &temperature),
        unmelted: vec![false; n],
        solidified_s: vec![f64::NAN; n],
        in_contact,
        contact_force: vec![0.0; n],
        mesh,
        t: 0.0,
        mass: std::sync::Arc::new(mass),
        density_q,
        ref_dv,
        substrate: None,
        previous: None,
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
        .zip(d.mass.iter())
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

/// Element viscosities from the nodal state (vertex means), or μ(T_0) when isothermal: μ(T̄)
/// of the mean temperature, except in an element of a pure material whose three vertices sit at
/// its melting point (T = T_m, partly frozen), where T̄ = T_m says nothing of how far it has
/// frozen and the mean liquid fraction f̄_l (from the enthalpy) sets μ
/// (`Physics::melting_point_viscosity_Pa_s`).
pub fn element_viscosity(d: &Droplet, phys: &Physics, isothermal: Option<f64>) -> Vec<f64> {
    let temp = d.thermal.temperature_K();
    let liquid = d.thermal.liquid_fraction();
    let pure = phys.solidus_K == phys.liquidus_K;
    d.mesh
        .tri
        .iter()
        .map(|t| match isothermal {
            Some(t0) => phys.viscosity_Pa_s(t0),
            None if pure && t[..3].iter().all(|&i| temp[i] == phys.liquidus_K) => phys
                .melting_point_viscosity_Pa_s((liquid[t[0]] + liquid[t[1]] + liquid[t[2]]) / 3.0),
            None => phys.viscosity_Pa_s((temp[t[0]] + temp[t[1]] + temp[t[2]]) / 3.0),
        })
        .collect()
}

/// Area-weighted mean temperature of the free surface (K): the radiating faces.
pub fn mean_surface_temperature_K(d: &Droplet) -> f64 {
    let (mut area, mut sum) = (0.0, 0.0);
    for e in free_edges(d) {
        let x = [d.mesh.x[e[0]], d.mesh.x[e[1]], d.mesh.x[e[2]]];
        for q in crate::fe::surface::edge_quadrature(&x) {
            let t: f64 = (0..3)
                .map(|a| q.n[a] * d.thermal.temperature_K()[e[a]])
                .sum();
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
    for (t, m) in d.mesh.tri.iter().zip(d.mass.iter()) {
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

/// Mass fraction below the solidus (T(H) < T_S, i.e. H below the solidus enthalpy c T_S: for a
/// pure material the nodes that have given up all their latent heat).
pub(crate) fn solid_fraction(d: &Droplet, phys: &Physics) -> f64 {
    let m = nodal_masses(d);
    let total: f64 = m.iter().sum();
    m.iter()
        .zip(d.thermal.temperature_K())
        .filter(|(_, t)| **t < phys.solidus_K)
        .map(|(m, _)| m)
        .sum::<f64>()
        / total
}

/// Enthalpy of the droplet Σ m_i H_i (J), of the carried nodal enthalpies.
pub(crate) fn droplet_enthalpy(d: &Droplet) -> f64 {
    nodal_masses(d)
        .iter()
        .zip(d.thermal.enthalpy_J_kg())
        .map(|(m, h)| m * h)
        .sum()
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 26 in one node: alumina (pure, T_m = 2327 K) half frozen, H = c T_m + q_L/2, is at
    /// T_m with f_l = ½ (exactly, the law's inverse); the state rebuilt from that temperature is
    /// the liquid's, H(T_m) = c T_m + q_L, a q_L/2 that the droplet carried as T lost. A mushy
    /// material's state round-trips through T (to 1e-15 relative).
    #[test]
    fn a_half_frozen_pure_node_is_known_by_its_enthalpy_not_its_temperature() {
        let m = Material::shipped("alumina").unwrap();
        let (c, q, t_m) = (m.specific_heat_J_kgK, m.latent_heat_J_kg, m.liquidus_K);
        let half = ThermalState::from_enthalpies(&m, vec![c * t_m + 0.5 * q]);
        assert_eq!(half.temperature_K(), &[t_m]);
        assert!((half.liquid_fraction()[0] - 0.5).abs() < 1e-12);
        let rebuilt = ThermalState::from_temperatures(&m, half.temperature_K());
        let lost = rebuilt.enthalpy_J_kg()[0] - half.enthalpy_J_kg()[0];
        assert!((lost / (0.5 * q) - 1.0).abs() < 1e-12, "{lost}");
        assert_eq!(rebuilt.liquid_fraction(), &[1.0]);
        let z = Material::zirconia();
        let h: Vec<f64> = [2000.0, 2900.0, 2950.0, 3400.0]
            .iter()
            .map(|&t| z.enthalpy_J_kg(t))
            .collect();
        let s = ThermalState::from_enthalpies(&z, h.clone());
        let back = ThermalState::from_temperatures(&z, s.temperature_K());
        for (a, b) in h.iter().zip(back.enthalpy_J_kg()) {
            assert!((a / b - 1.0).abs() < 1e-15, "{a} {b}");
        }
    }
}
