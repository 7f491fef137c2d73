//! When and how the droplet is remeshed: the size field (elements across the local splat
//! thickness), regeneration from the boundary with the fields carried over (`remesh`: the
//! velocity, and the enthalpy of a pure material or the temperature of one with a mushy band,
//! `CarriedHeat`), the unmelted-core marker kept by mass, and the remesh ledger
//! (volume restored, kinetic energy and enthalpy changed by the transfers, sheets and outline
//! loops cut).

use crate::droplet::edge_on_substrate;
use crate::droplet::{
    droplet_enthalpy, kinetic_energy, mass_with_density, nodal_masses, surface_energy, volume,
    Droplet, ThermalState,
};
use crate::fe::flow::element_nodes;
use crate::fe::mesh::Side;
use crate::numerics::{ContactLine, Numerics};
use crate::remesh::remesh;
use crate::remesh::sheet::Splash;
use crate::run::problem::Problem;
use flight::Material;

/// Element size of the remesher: the initial size, shrunk so that `elements_across` fit
/// across the splat height.
pub(crate) fn target_size(d: &Droplet, diameter: f64, num: &Numerics) -> f64 {
    let height = d.mesh.x.iter().map(|p| p[1]).fold(0.0, f64::max);
    (num.mesh_size_over_d * diameter)
        .min(height / num.elements_across)
        .max(num.min_size_over_d * diameter)
}

/// Regenerates the droplet's mesh and carries velocity, the thermal state (`CarriedHeat`) and
/// contact over (the new mesh's density and enthalpy law are `material`'s).
/// With `detach` = (thickness, length), a free sheet is cut off first (`remesh::detach_sheet`)
/// and the droplet's volume target reduced by its volume. Returns the droplet, the relative
/// volume change and what the regeneration did.
pub fn remesh_droplet(
    d: &Droplet,
    diameter: f64,
    material: &Material,
    num: &Numerics,
    detach: Option<(f64, f64)>,
) -> Result<(Droplet, f64, remesh::Regenerated), String> {
    let h = target_size(d, diameter, num);
    let contact = &d.in_contact;
    let mesh = &d.mesh;
    // corners: where the boundary changes side (the poles on the axis) and the contact line,
    // the last substrate vertex before the free surface (counter-clockwise)
    let mut corner = vec![false; mesh.x.len()];
    let nb = mesh.boundary.len();
    for k in 0..nb {
        let (e, s) = mesh.boundary[k];
        let (en, sn) = mesh.boundary[(k + 1) % nb];
        if s != sn {
            corner[e[2]] = true;
        }
        // the contact line, and where a free stretch lands on the substrate again (the far
        // end of a gas pocket)
        let on = |e: [usize; 3]| edge_on_substrate(contact, &e);
        if s == Side::Surface && sn == Side::Surface && on(e) != on(en) {
            corner[e[2]] = true;
        }
    }
    // boundary spacing: `elements_across` elements over the local thickness of the splat
    // (height of the free surface above the substrate at that radius), between the minimum
    // size and h; finer still at the contact line
    let free: Vec<[f64; 2]> = mesh
        .boundary
        .iter()
        .filter(|(e, s)| *s == Side::Surface && !edge_on_substrate(contact, e))
        .map(|(e, _)| mesh.x[e[0]])
        .collect();
    let contact_line = mesh
        .x
        .iter()
        .zip(contact)
        .filter(|(_, c)| **c)
        .map(|(p, _)| p[0])
        .fold(0.0, f64::max);
    let h_min = num.min_size_over_d * diameter;
    let h0 = num.mesh_size_over_d * diameter;
    let thickness_at = |r: f64| {
        // the free surface above r: the highest free-surface point within h0 in r
        free.iter()
            .filter(|p| (p[0] - r).abs() <= h0)
            .map(|p| p[1])
            .fold(0.0, f64::max)
            .max(h_min)
    };
    let size = |r: f64, z: f64| {
        let local = if z <= 1e-9 * diameter {
            thickness_at(r)
        } else {
            thickness_at(r).min(2.0 * z.max(h_min))
        };
        let dist = (r - contact_line).hypot(z);
        let near_line = h_min.max(0.5 * dist);
        (local / num.elements_across)
            .min(near_line)
            .clamp(h_min, h0)
    };
    let v_flat: Vec<f64> = d.v.iter().flat_map(|p| [p[0], p[1]]).collect();
    let carried = CarriedHeat::of(material);
    let heat = match carried {
        CarriedHeat::Enthalpy => d.thermal.enthalpy_J_kg(),
        CarriedHeat::Temperature => d.thermal.temperature_K(),
    };
    // the new outline encloses the droplet's initial volume: what the steps let drift since the
    // last remesh (the penalty's compressibility, nodes placed on z = 0 from the capture gap)
    // is restored here and booked (`RemeshLog::volume_restored`)
    let (new_mesh, done) = remesh::regenerate(
        mesh,
        &|i| corner[i],
        &size,
        h,
        d.volume_m3,
        remesh::Joining {
            pocket_height_m: num.pocket_height_over_d * diameter,
            capture_gap_m: (num.contact_line == ContactLine::Floored)
                .then_some(num.contact_gap_over_d * diameter),
        },
        detach,
    )
    .map_err(|e| e.to_string())?;
    // an inverted element of the new mesh is reported as such, before the projection would
    // fail to factorise its mass matrix
    for t in &new_mesh.tri {
        crate::fe::fem::quadrature(&element_nodes(&new_mesh.x, t))
            .map_err(|q| format!("remeshing produced an {q}"))?;
    }
    let mut fields = if !num.transfer_by_projection {
        remesh::transfer(mesh, &new_mesh, &[(&v_flat, 2), (heat, 1)], num.inverse_map)
    } else {
        remesh::project(mesh, &new_mesh, &[(&v_flat, 2), (heat, 1)], num.inverse_map)?
    };
    let n = new_mesh.x.len();
    let eps = 1e-9 * diameter;
    let in_contact: Vec<bool> = new_mesh.x.iter().map(|p| p[1] <= eps).collect();
    let axis = new_mesh.axis_nodes();
    let v: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            [
                if axis[i] { 0.0 } else { fields[0][2 * i] },
                fields[0][2 * i + 1],
            ]
        })
        .collect();
    // contact forces are re-estimated from the next step (lagged friction starts from zero)
    // uniform density on the new mesh: carrying the effective density ρ dV_ref/dV over was
    // tried and fails (the P0 penalty lets quadrature-point volumes drift by tens of per cent
    // within an element near the contact, so the carried field is not a density)
    let density_q = vec![[material.density_kg_m3; 7]; new_mesh.tri.len()];
    let (mass, ref_dv) = mass_with_density(&new_mesh, &density_q)?;
    let marker: Vec<f64> = d
        .unmelted
        .iter()
        .map(|&u| if u { 1.0 } else { 0.0 })
        .collect();
    // the new nodes located in the old mesh once, for the marker and the solidification times
    let located = remesh::locate_points(mesh, &new_mesh.x, num.inverse_map);
    let marker_new = remesh::transfer_at(mesh, &located, &[(&marker, 1)]).remove(0);
    let solidified_s = remesh::transfer_nearest_at(mesh, &located, &d.solidified_s);
    let new = Droplet {
        mesh: new_mesh,
        v,
        thermal: match carried {
            CarriedHeat::Enthalpy => ThermalState::from_enthalpies(material, fields.remove(1)),
            CarriedHeat::Temperature => ThermalState::from_temperatures(material, &fields[1]),
        },
        unmelted: vec![false; n],
        solidified_s,
        in_contact,
        contact_force: vec![0.0; n],
        t: d.t,
        mass: std::sync::Arc::new(mass),
        density_q,
        ref_dv,
        volume_m3: d.volume_m3 - done.detached_m3,
        substrate: d.substrate.clone(),
        previous: None,
    };
    let mut new = new;
    new.unmelted = marked_by_mass(&marker_new, &nodal_masses(&new), unmelted_mass(d));
    // the restoration only: the detached volume is not a change of the droplet's volume
    let change = (volume(&new.mesh) + done.detached_m3 - volume(&d.mesh)) / volume(&d.mesh);
    Ok((new, change, done))
}

/// The thermal field a remesh carries to the new nodes (the new state follows from it).
///
/// A pure material (T_S = T_L) carries its nodal enthalpy H: T(H) is flat at the melting
/// point, so a carried T would put every node there back to the liquid's H(T_m) and lose the
/// latent heat it had given up (issue 26). The projection of H keeps ∫ρH dV.
///
/// A material with a mushy band carries its temperature, from which H = H(T) follows (T(H) is
/// one-to-one there, so T is the state as well). Carrying H instead keeps ∫ρH dV, where a
/// carried T changes the enthalpy by what the latent heat's nonlinearity in T makes of the
/// projection's smoothing (booked as the heat budget's remesh term, so the budget closes
/// either way); it was tried and moves the results: the smoothed edge of a two-layer
/// particle's solid core becomes mush instead of melt (H spans 0.73 of its jump inside the band,
/// T 0.17), stiffer, and over the hundred remeshes of an impact ξ fell 1.7 % (Table IV
/// two-layer 0.83, 40 µm), 7-13 % (a 20 µm 0.36 particle on d/16-d/24, outside the ±5 % its pin
/// test allows) and the 40 µm 0.36 scene stopped on a self-crossing outline, where T carried
/// gains 1.2 % and 5.4 % of the heat out; a fully molten particle hardly noticed (Table III
/// n = 1: ξ moved by 7e-9, t_es by 5e-4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CarriedHeat {
    Enthalpy,
    Temperature,
}

impl CarriedHeat {
    fn of(material: &Material) -> CarriedHeat {
        if material.mushy_width_K() > 0.0 {
            CarriedHeat::Temperature
        } else {
            CarriedHeat::Enthalpy
        }
    }
}

/// Mass (kg) of the material marked unmelted.
pub(crate) fn unmelted_mass(d: &Droplet) -> f64 {
    nodal_masses(d)
        .iter()
        .zip(&d.unmelted)
        .filter(|(_, u)| **u)
        .map(|(m, _)| m)
        .sum()
}

/// The unmelted marker on a new mesh: the nodes where the interpolated old marker `phi` is
/// highest, taken in that order while their mass stays within half a node of `target_kg`, the
/// marked mass before the remesh. A 0/1 marker sampled at the nearest old node instead drifts
/// (the core lost 10-40 % of its mass over a Table IV impact and left islands in the lamella);
/// this keeps the marked mass to one node's and the interface at φ ≈ ½.
pub(crate) fn marked_by_mass(phi: &[f64], mass: &[f64], target_kg: f64) -> Vec<bool> {
    let mut order: Vec<usize> = (0..phi.len()).filter(|&i| phi[i] > 0.0).collect();
    order.sort_by(|&a, &b| phi[b].total_cmp(&phi[a]).then(a.cmp(&b)));
    let mut marked = vec![false; phi.len()];
    let mut total = 0.0;
    for i in order {
        if total + 0.5 * mass[i] > target_kg {
            break;
        }
        total += mass[i];
        marked[i] = true;
    }
    marked
}

/// What remeshing did over a run.
#[derive(Default)]
pub(crate) struct RemeshLog {
    pub(crate) count: usize,
    pub(crate) max_volume_change: f64,
    /// Σ |ΔV|/V of the restorations.
    pub(crate) volume_restored: f64,
    /// Kinetic energy before minus after, summed (J).
    pub(crate) kinetic_lost_J: f64,
    pub(crate) splash: Option<Splash>,
    pub(crate) splashed_volume_m3: f64,
    /// Loops cut off self-crossing outlines (`remesh::untangle`) and the volume they held (m³).
    pub(crate) loops_cut: usize,
    pub(crate) loop_volume_m3: f64,
    /// Remeshes that kept their outline without the volume offset
    /// (`remesh::Regenerated::offset_skipped_m3`) and the largest volume left to the next (m³).
    pub(crate) offsets_skipped: usize,
    pub(crate) offset_skipped_m3: f64,
    /// Book the enthalpy the transfers change (thermal runs).
    pub(crate) thermal: bool,
    pub(crate) enthalpy_change_J: f64,
    pub(crate) splashed_enthalpy_J: f64,
}

/// Remeshes and books the count, the volume change and the kinetic energy the transfer
/// changed; returns the new droplet and its kinetic energy.
pub(crate) fn remesh_accounted(
    d: &Droplet,
    p: &Problem,
    log: &mut RemeshLog,
    detach: bool,
) -> Result<(Droplet, f64), String> {
    let (diameter, phys, num) = (p.diameter_m, p.phys, p.num);
    let material = phys.material();
    let ke_before = kinetic_energy(d);
    let h_before = if log.thermal {
        droplet_enthalpy(d)
    } else {
        0.0
    };
    let cut = detach.then_some((
        phys.sheet_thickness_m,
        phys.sheet_aspect * phys.sheet_thickness_m,
    ));
    let (new, dv, done) = remesh_droplet(d, diameter, &material, num, cut)?;
    log.loops_cut += done.loops_cut;
    log.loop_volume_m3 += done.loop_volume_m3;
    if let Some(v) = done.offset_skipped_m3 {
        log.offsets_skipped += 1;
        log.offset_skipped_m3 = log.offset_skipped_m3.max(v);
    }
    if dv.abs() > num.max_volume_drift {
        return Err(format!(
            "the volume drifted by {:.2} % since the last remesh at t = {:.4e} s (accepted {:.1} %): the incompressibility penalty (penalty_factor = {:.1e}) is too weak for this flow",
            100.0 * dv.abs(),
            d.t,
            100.0 * num.max_volume_drift,
            num.penalty_factor
        ));
    }
    let ke_after = kinetic_energy(&new);
    let h_change = if log.thermal {
        droplet_enthalpy(&new) - h_before
    } else {
        0.0
    };
    if done.detached_m3 > 0.0 {
        log.splashed_enthalpy_J -= h_change;
        // the sheet's kinetic and surface energy leave with it (booked whole: the transfer's
        // own change in this remesh, ~1e-4 of the initial, is included)
        let sigma = phys.surface_tension_N_m;
        let energy = ke_before - ke_after + surface_energy(d, sigma) - surface_energy(&new, sigma);
        let s = log.splash.get_or_insert(Splash {
            first_t_s: d.t,
            ..Default::default()
        });
        s.count += 1;
        s.energy_J += energy;
        log.splashed_volume_m3 += done.detached_m3;
        log.count += 1;
        log.max_volume_change = log.max_volume_change.max(dv.abs());
        log.volume_restored += dv.abs();
        return Ok((new, ke_after));
    }
    if num.trace {
        crate::run::trace::remesh(d, material.density_kg_m3, ke_before, ke_after, dv);
    }
    log.count += 1;
    log.max_volume_change = log.max_volume_change.max(dv.abs());
    log.volume_restored += dv.abs();
    log.kinetic_lost_J += ke_before - ke_after;
    log.enthalpy_change_J += h_change;
    Ok((new, ke_after))
}
