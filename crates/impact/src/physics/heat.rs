//! Heat conduction with phase change on the Lagrangian mesh (eq. (24)-(32)).
//!
//! The mesh moves with the material, so the material derivative is the time derivative at a
//! node and eq. (24) has no convective term:
//!
//! ```text
//! ρ ∂H/∂t = (1/r) ∂/∂r(r λ ∂T/∂r) + ∂/∂z(λ ∂T/∂z) + Φ            in the droplet
//! −λ ∂T/∂n = α (T − T_∞)                                         convective faces (the substrate, α_c)
//! −λ ∂T/∂n = ε σ_SB (T⁴ − T_G⁴)                                  radiating faces (the free surface)
//! ∂T/∂n = 0                                                      the axis, insulated faces
//! ```
//!
//! with the specific enthalpy H(T) = c T + q_L f_l(T) of the material (`flight::Material`:
//! latent heat spread over the mushy band, or at one temperature for a pure material) and Φ the
//! viscous dissipation (W/m³).
//!
//! Discretisation: P2 temperatures on the flow mesh; capacity lumped by diagonal scaling (HRZ:
//! m_i = M_ii · M / Σ_j M_jj, positive for P2, where row sums would give zero vertex masses), so
//! that each node carries its own mass and enthalpy and the energy is conserved exactly; on the
//! moving mesh m_i is the node's conserved (reference-configuration) mass, as in the mechanics:
//!
//! ```text
//! m_i (H_i − H_iⁿ)/τ + Σ_j K_ij T_j + B_i(T) = Φ_i                    (backward Euler, ζ = 1)
//! K_ij = ∫ λ ∇N_i·∇N_j dV,   B_i = ∫_Γ N_i q(T) dS,   Φ_i = ∫ N_i Φ dV
//! ```
//!
//! solved by Newton on the nodal enthalpies (the form that works for any mushy width;
//! docs/design.md, "Heat with phase change"):
//! with D = diag(dT/dH), the Jacobian J_H = m/τ + (K + B′) D = J_T D, J_T = m/(τ D) + K + B′
//! symmetric positive definite, so each iterate solves J_T δT = −R by sparse Cholesky and updates
//! H by δH = δT / (dT/dH), stopped just past a kink of T(H) (`Material::kink_limited_enthalpy`).
//! Inside the band of a pure material (dT/dH = 0) the capacity term is taken at the band's
//! width floor `PURE_BAND_K`. The iteration is eq. (30)-(32) with the exact gradient.

use crate::fe::fem::QuadPoint;
use crate::fe::flow::element_quadrature;
use crate::fe::linsys::{CholeskySolver, SlotPattern};
use crate::fe::mesh::Mesh;
use crate::fe::surface::{edge_quadrature, EdgePoint};
use crate::numerics::Factorization;
use flight::Material;

/// Stefan–Boltzmann constant (W/(m² K⁴)).
pub const STEFAN_BOLTZMANN: f64 = 5.670_374_419e-8;

/// Width (K) at which the capacity of a pure material's melting point is taken in the Newton
/// Jacobian (only the Jacobian: the residual keeps the exact H(T)).
const PURE_BAND_K: f64 = 1e-3;

/// Thermal condition of a boundary edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Face {
    Insulated,
    /// Convection α (T − T_∞) (W/m²K, K).
    Convective {
        alpha_W_m2K: f64,
        ambient_K: f64,
    },
    /// Radiation ε σ_SB (T⁴ − T_G⁴) (–, K).
    Radiative {
        emissivity: f64,
        gas_K: f64,
    },
}

/// Heat flux out of a face (W/m²) and its derivative with respect to T.
fn face_flux(face: Face, t_k: f64) -> (f64, f64) {
    match face {
        Face::Insulated => (0.0, 0.0),
        Face::Convective {
            alpha_W_m2K,
            ambient_K,
        } => (alpha_W_m2K * (t_k - ambient_K), alpha_W_m2K),
        Face::Radiative { emissivity, gas_K } => {
            let e = emissivity * STEFAN_BOLTZMANN;
            (e * (t_k.powi(4) - gas_K.powi(4)), 4.0 * e * t_k.powi(3))
        }
    }
}

/// Conduction matrix of an element, K_ab = ∫ λ ∇N_a·∇N_b dV (W/K).
pub fn conduction_matrix(qp: &[QuadPoint; 7], conductivity_W_mK: f64) -> [[f64; 6]; 6] {
    let mut k = [[0.0; 6]; 6];
    for q in qp {
        for a in 0..6 {
            for b in 0..6 {
                k[a][b] +=
                    conductivity_W_mK * (q.dn[a][0] * q.dn[b][0] + q.dn[a][1] * q.dn[b][1]) * q.dv;
            }
        }
    }
    k
}

/// HRZ-lumped nodal volumes (m³): each element's volume shared in proportion to the diagonal of
/// its consistent mass matrix.
pub fn lumped_volumes(mesh: &Mesh) -> Result<Vec<f64>, String> {
    let mut m = vec![0.0; mesh.x.len()];
    for t in &mesh.tri {
        let qp = element_quadrature(&mesh.x, t).map_err(|q| q.to_string())?;
        let mut diag = [0.0; 6];
        let mut vol = 0.0;
        for q in &qp {
            vol += q.dv;
            for a in 0..6 {
                diag[a] += q.n[a] * q.n[a] * q.dv;
            }
        }
        let sum: f64 = diag.iter().sum();
        for a in 0..6 {
            m[t[a]] += diag[a] * vol / sum;
        }
    }
    Ok(m)
}

/// What one heat step did (J over the step).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepHeat {
    /// Heat out through convective faces (to the substrate).
    pub convected_J: f64,
    /// Heat out by radiation.
    pub radiated_J: f64,
    /// Heat generated in the volume (dissipation).
    pub generated_J: f64,
    pub newton_iterations: usize,
}

/// The thermal state: nodal specific enthalpy (J/kg); temperatures follow from the material.
#[derive(Debug, Clone, PartialEq)]
pub struct Thermal {
    pub enthalpy_J_kg: Vec<f64>,
}

impl Thermal {
    pub fn from_temperatures(material: &Material, t_k: &[f64]) -> Thermal {
        Thermal {
            enthalpy_J_kg: t_k.iter().map(|&t| material.enthalpy_J_kg(t)).collect(),
        }
    }

    pub fn temperatures(&self, material: &Material) -> Vec<f64> {
        self.enthalpy_J_kg
            .iter()
            .map(|&h| material.temperature_of_enthalpy(h).0)
            .collect()
    }

    /// Total enthalpy Σ m_i H_i (J) with the nodal masses (kg).
    pub fn total_J(&self, mass_kg: &[f64]) -> f64 {
        mass_kg
            .iter()
            .zip(&self.enthalpy_J_kg)
            .map(|(m, h)| m * h)
            .sum()
    }
}

/// Settings of the Newton iteration.
#[derive(Debug, Clone, Copy)]
pub struct HeatNumerics {
    /// Converged when max |δT| < this (K).
    pub tolerance_K: f64,
    /// … or, before a further factorisation, when every node's residual is below this as a
    /// temperature, max |R_i| τ/(m_i c) (K): the change the unbalanced power would make to the
    /// node's sensible heat over the step. An iterate after which this holds needs no check
    /// solve.
    pub residual_tolerance_K: f64,
    pub max_iterations: usize,
}

impl Default for HeatNumerics {
    fn default() -> Self {
        HeatNumerics {
            tolerance_K: 1e-6,
            residual_tolerance_K: RESIDUAL_TOLERANCE_K,
            max_iterations: 30,
        }
    }
}

/// The residual test's default (K): the update test's. After one Newton update the residual
/// of half the steps of Table III n = 1 is 1e-8-1e-7 K (radiation's curvature), a quarter's
/// 1-100 K (a kink of T(H) crossed): with the residual test the run's `heat_factorizations`
/// fall from 3124 to 1884 (one solve fewer for 40 % of the steps). The residual left is put
/// back into the enthalpies (`step`), so that the heat budget closes to round-off whatever
/// this tolerance.
pub const RESIDUAL_TOLERANCE_K: f64 = 1e-6;

/// The conduction system's pattern on one mesh (the P2 nodes each element couples) and each
/// element's slots in it: built once per mesh, then every Newton iterate adds into the values.
struct HeatPattern {
    tri: Vec<[usize; 6]>,
    pattern: SlotPattern,
    /// Element k's entry (a, b) of its nodes: its slot, or `u32::MAX` above the diagonal.
    element_slots: Vec<[u32; 36]>,
    /// The conduction matrix of the last geometry seen.
    conduction: Option<Conduction>,
}

/// The conduction matrix K of one geometry (node positions) and conductivity: in the pattern's
/// slots, and element by element (the residual's K T).
struct Conduction {
    x: Vec<[f64; 2]>,
    conductivity_W_mK: f64,
    values: Vec<f64>,
    elements: Vec<[[f64; 6]; 6]>,
}

impl Conduction {
    fn of(
        mesh: &Mesh,
        material: &Material,
        element_slots: &[[u32; 36]],
        pattern: &SlotPattern,
    ) -> Result<Conduction, String> {
        let mut values = vec![0.0; pattern.nnz()];
        let mut elements = Vec::with_capacity(mesh.tri.len());
        for (t, slots) in mesh.tri.iter().zip(element_slots) {
            let qp = element_quadrature(&mesh.x, t).map_err(|q| q.to_string())?;
            let ke = conduction_matrix(&qp, material.conductivity_W_mK);
            for ab in 0..36 {
                if slots[ab] != u32::MAX {
                    values[slots[ab] as usize] += ke[ab / 6][ab % 6];
                }
            }
            elements.push(ke);
        }
        Ok(Conduction {
            x: mesh.x.clone(),
            conductivity_W_mK: material.conductivity_W_mK,
            values,
            elements,
        })
    }
}

impl HeatPattern {
    fn of(mesh: &Mesh) -> HeatPattern {
        let pattern =
            SlotPattern::from_cliques(mesh.x.len(), mesh.tri.iter().map(|t| t.as_slice()));
        let element_dofs: Vec<[Option<usize>; 6]> = mesh.tri.iter().map(|t| t.map(Some)).collect();
        let element_slots = pattern.element_slots(&element_dofs);
        HeatPattern {
            tri: mesh.tri.clone(),
            pattern,
            element_slots,
            conduction: None,
        }
    }
}

/// The heat solver of a run: the pattern of the current mesh and the Cholesky solver with
/// its kept factor.
pub struct HeatSolver {
    pub cholesky: CholeskySolver,
    mesh: Option<HeatPattern>,
}

impl HeatSolver {
    pub fn of(kind: Factorization) -> HeatSolver {
        HeatSolver {
            cholesky: CholeskySolver::of(kind),
            mesh: None,
        }
    }
}

impl Default for HeatSolver {
    fn default() -> Self {
        HeatSolver::of(Factorization::default())
    }
}

/// A boundary edge that exchanges heat (not insulated), as one step uses it: its nodes, its
/// condition, its quadrature on the step's geometry and the slot of each node pair (a, b).
struct ExchangingEdge {
    nodes: [usize; 3],
    face: Face,
    quadrature: [EdgePoint; 4],
    slots: [usize; 9],
}

/// One backward-Euler step of size `tau_s` on the mesh (its current geometry). `faces[k]` is
/// the condition of `mesh.boundary[k]`; `source_W[i]` = Φ_i (W, already integrated against
/// N_i), or empty.
/// `mass_kg` are the nodal masses m_i: conserved by the Lagrangian motion (the mechanics'
/// reference-configuration masses), so the step conserves energy exactly; on a mesh at rest,
/// `lumped_volumes` × ρ.
// the step's inputs are the terms of its equation (mesh, masses, state, τ, material, faces,
// source) and its settings and solver: each a different owner's, a struct would only be built
// to be taken apart here
#[allow(clippy::too_many_arguments)]
pub fn step(
    mesh: &Mesh,
    mass_kg: &[f64],
    state: &Thermal,
    tau_s: f64,
    material: &Material,
    faces: &[Face],
    source_W: &[f64],
    num: &HeatNumerics,
    solver: &mut HeatSolver,
) -> Result<(Thermal, StepHeat), String> {
    let n = mesh.x.len();
    let HeatSolver {
        cholesky,
        mesh: kept,
    } = solver;
    if kept.as_ref().is_none_or(|k| k.tri != mesh.tri) {
        *kept = Some(HeatPattern::of(mesh));
    }
    let hp = kept.as_mut().unwrap();
    // the conduction matrix is linear (constant λ): assembled once per geometry, so once for
    // the whole heat-only phase, whose mesh is at rest
    let fresh = hp
        .conduction
        .as_ref()
        .is_some_and(|c| c.x == mesh.x && c.conductivity_W_mK == material.conductivity_W_mK);
    if !fresh {
        hp.conduction = Some(Conduction::of(
            mesh,
            material,
            &hp.element_slots,
            &hp.pattern,
        )?);
    }
    let hp = &*hp;
    let pattern = &hp.pattern;
    let Conduction {
        values: k_values,
        elements: k_elements,
        ..
    } = hp.conduction.as_ref().unwrap();
    // dT/dH inside a pure material's band (0) is floored at that of a PURE_BAND_K-wide band
    let dtdh_floor = 1.0 / (material.latent_heat_J_kg / PURE_BAND_K + material.specific_heat_J_kgK);
    let mut h = state.enthalpy_J_kg.clone();
    let mut report = StepHeat::default();
    // each heated or cooled edge's nodes, condition, quadrature and (a, b) slots, once per step
    let edge_terms: Vec<ExchangingEdge> = mesh
        .boundary
        .iter()
        .zip(faces)
        .filter(|(_, face)| **face != Face::Insulated)
        .map(|((e, _), face)| {
            let slots = std::array::from_fn(|ab| {
                pattern
                    .slot(e[ab / 3], e[ab % 3])
                    .expect("an edge lies in an element")
            });
            let x = [mesh.x[e[0]], mesh.x[e[1]], mesh.x[e[2]]];
            ExchangingEdge {
                nodes: *e,
                face: *face,
                quadrature: edge_quadrature(&x),
                slots,
            }
        })
        .collect();
    let sensible_K_per_W: Vec<f64> = mass_kg
        .iter()
        .map(|m| tau_s / (m * material.specific_heat_J_kgK))
        .collect();
    for it in 0..num.max_iterations {
        let temp: Vec<(f64, f64)> = h
            .iter()
            .map(|&x| material.temperature_of_enthalpy(x))
            .collect();
        // residual R = m (H − Hⁿ)/τ + K T + B(T) − Φ
        let mut res: Vec<f64> = (0..n)
            .map(|i| {
                mass_kg[i] * (h[i] - state.enthalpy_J_kg[i]) / tau_s
                    - source_W.get(i).copied().unwrap_or(0.0)
            })
            .collect();
        for (t, ke) in mesh.tri.iter().zip(k_elements) {
            for a in 0..6 {
                for b in 0..6 {
                    res[t[a]] += ke[a][b] * temp[t[b]].0;
                }
            }
        }
        let (mut convected, mut radiated) = (0.0, 0.0);
        let mut face_slopes = Vec::with_capacity(edge_terms.len());
        for ExchangingEdge {
            nodes: e,
            face,
            quadrature,
            ..
        } in &edge_terms
        {
            let mut slope = [0.0; 9];
            for q in quadrature {
                let tq: f64 = (0..3).map(|a| q.n[a] * temp[e[a]].0).sum();
                let (flux, dflux) = face_flux(*face, tq);
                match face {
                    Face::Convective { .. } => convected += flux * q.ds,
                    Face::Radiative { .. } => radiated += flux * q.ds,
                    Face::Insulated => {}
                }
                for a in 0..3 {
                    res[e[a]] += q.n[a] * flux * q.ds;
                    for b in 0..3 {
                        slope[3 * a + b] += q.n[a] * q.n[b] * dflux * q.ds;
                    }
                }
            }
            face_slopes.push(slope);
        }
        report.convected_J = convected * tau_s;
        report.radiated_J = radiated * tau_s;
        if it > 0
            && res
                .iter()
                .zip(&sensible_K_per_W)
                .all(|(r, s)| (r * s).abs() < num.residual_tolerance_K)
        {
            // the residual's energy put back into the nodes: then R = 0 exactly at the
            // temperatures the fluxes were taken at, and the step conserves energy to
            // round-off, whatever is left of the Newton error (below the tolerance in T)
            for i in 0..n {
                h[i] -= res[i] * tau_s / mass_kg[i];
            }
            report.generated_J = source_W.iter().sum::<f64>() * tau_s;
            return Ok((Thermal { enthalpy_J_kg: h }, report));
        }
        // the Jacobian J_T
        let mut values = k_values.clone();
        for i in 0..n {
            let dtdh = temp[i].1.max(dtdh_floor);
            values[pattern.diag_slot(i)] += mass_kg[i] / (tau_s * dtdh);
        }
        for (
            ExchangingEdge {
                nodes: e, slots, ..
            },
            slope,
        ) in edge_terms.iter().zip(&face_slopes)
        {
            for a in 0..3 {
                for b in 0..3 {
                    if e[b] <= e[a] {
                        values[slots[3 * a + b]] += slope[3 * a + b];
                    }
                }
            }
        }
        let rhs: Vec<f64> = res.iter().map(|r| -r).collect();
        let dt = cholesky
            .solve_in_pattern(pattern, &values, &rhs)
            .map_err(|e| format!("heat step: {}", e.0))?;
        let mut max_dt = 0.0f64;
        for i in 0..n {
            let dtdh = temp[i].1.max(dtdh_floor);
            h[i] = material.kink_limited_enthalpy(h[i], dt[i] / dtdh);
            max_dt = max_dt.max(dt[i].abs());
        }
        report.newton_iterations = it + 1;
        if max_dt < num.tolerance_K {
            report.generated_J = source_W.iter().sum::<f64>() * tau_s;
            return Ok((Thermal { enthalpy_J_kg: h }, report));
        }
        if !max_dt.is_finite() {
            return Err("heat step: non-finite temperature update".into());
        }
    }
    Err(format!(
        "heat step: Newton did not converge in {} iterations (τ = {tau_s:.3e} s)",
        num.max_iterations
    ))
}
