//! Lamella sheets: a free film thinner than the rupture thickness running faster than the
//! Taylor–Culick speed (`detect_sheet`), and the record of the sheets cut off (`Splash`).

use crate::droplet::edge_on_substrate;
use crate::droplet::Droplet;
use crate::fe::mesh::Side;
use crate::physics::model::Physics;
use serde::{Deserialize, Serialize};

/// Sheets cut off over a run (`SheetAction::Detach`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Splash {
    pub count: usize,
    pub first_t_s: f64,
    /// Volume cut off over the initial volume.
    pub volume_fraction: f64,
    /// Kinetic and surface energy the sheets carried away (J).
    pub energy_J: f64,
}

/// A sheet: a film of the droplet thinner than the rupture thickness (`detect_sheet`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sheet {
    pub t_s: f64,
    /// 2 r / d of the sheet's innermost point (for a film ahead of the splat, its root) and
    /// of the droplet's outermost point.
    pub xi_root: f64,
    pub xi_tip: f64,
    pub length_m: f64,
    /// Largest speed in the film.
    pub tip_speed_m_s: f64,
    /// Taylor–Culick speed of a free edge of the threshold thickness, √(2σ/(ρh)).
    pub taylor_culick_m_s: f64,
}

/// Sheet criterion: a part of the droplet thinner than h = `sheet_thickness_m` over more than
/// `sheet_aspect`·h of its free surface, moving faster than the Taylor–Culick speed
/// √(2σ/(ρh)) at which surface tension pulls a free edge of that thickness back (Culick 1960):
/// capillarity cannot hold such a film together, and a film of ~100 nm ruptures (the default
/// h; the mesh floor d/400 gives it two elements for d = 20 µm). The thickness at a
/// free-surface node is its distance to the nearest boundary node more than 4h away along the
/// boundary (the opposite face of a film, whether that is the substrate under a lamella sliding
/// ahead or the other free face of a jet lifted off it); nodes below h form runs along the
/// boundary, and the longest run is the sheet. A slipping (Coulomb) contact line produces such
/// films; a no-slip splat ends in a rim microns thick.
pub fn detect_sheet(
    d: &Droplet,
    diameter: f64,
    phys: &Physics,
    free_faces_only: bool,
) -> Option<Sheet> {
    let h = phys.sheet_thickness_m;
    let x = &d.mesh.x;
    // boundary nodes in order (vertex, midpoint per edge), their arc length, free or not
    let mut nodes = Vec::with_capacity(2 * d.mesh.boundary.len());
    let mut free = Vec::with_capacity(nodes.capacity());
    for (e, side) in &d.mesh.boundary {
        let is_free = *side == Side::Surface && !edge_on_substrate(&d.in_contact, e);
        nodes.push(e[0]);
        nodes.push(e[1]);
        free.push(is_free && !d.in_contact[e[0]]);
        free.push(is_free);
    }
    let n = nodes.len();
    let mut arc = vec![0.0; n + 1];
    for k in 0..n {
        let (a, b) = (x[nodes[k]], x[nodes[(k + 1) % n]]);
        arc[k + 1] = arc[k] + (b[0] - a[0]).hypot(b[1] - a[1]);
    }
    let perimeter = arc[n];
    let exclusion = 4.0 * h;
    let points: Vec<[f64; 2]> = nodes.iter().map(|&k| x[k]).collect();
    let thin = thin_nodes(&points, &free, &arc, h, exclusion, free_faces_only);
    // longest run of thin nodes along the boundary (cyclic)
    let Some(first_thick) = (0..n).find(|&k| !thin[k]) else {
        return None; // the whole boundary thin: not a splat with a sheet
    };
    let (mut best, mut run): (Option<(usize, usize)>, Option<usize>) = (None, None);
    for step in 1..=n {
        let k = (first_thick + step) % n;
        if thin[k] {
            let start = *run.get_or_insert(k);
            let len = |a: usize, b: usize| (arc[b] - arc[a]).rem_euclid(perimeter);
            if best.is_none_or(|(a, b)| len(start, k) > len(a, b)) {
                best = Some((start, k));
            }
        } else {
            run = None;
        }
    }
    let (a, b) = best?;
    let length = (arc[b] - arc[a]).rem_euclid(perimeter);
    let members: Vec<usize> = if a <= b {
        (a..=b).collect()
    } else {
        (a..n).chain(0..=b).collect()
    };
    let speed = members
        .iter()
        .map(|&k| d.v[nodes[k]][0].hypot(d.v[nodes[k]][1]))
        .fold(0.0, f64::max);
    let root = members
        .iter()
        .map(|&k| x[nodes[k]][0])
        .fold(f64::INFINITY, f64::min);
    let tip = x.iter().map(|p| p[0]).fold(0.0, f64::max);
    let taylor_culick = (2.0 * phys.surface_tension_N_m / (phys.density_kg_m3 * h)).sqrt();
    (length > phys.sheet_aspect * h && speed > taylor_culick).then_some(Sheet {
        t_s: d.t,
        xi_root: 2.0 * root / diameter,
        xi_tip: 2.0 * tip / diameter,
        length_m: length,
        tip_speed_m_s: speed,
        taylor_culick_m_s: taylor_culick,
    })
}

/// Whether each free boundary node (in boundary order, `arc` its arc length with the perimeter
/// last) lies within `h` of another node more than `exclusion` away along the boundary (a free
/// one only, under `free_faces_only`). Only nodes within h in r can be that close, so each node
/// looks at the run of the nodes sorted by r within 2h of its own (twice, so that no rounding of
/// the window's ends leaves out a pair the distance test takes), not at every node.
fn thin_nodes(
    points: &[[f64; 2]],
    free: &[bool],
    arc: &[f64],
    h: f64,
    exclusion: f64,
    free_faces_only: bool,
) -> Vec<bool> {
    let n = points.len();
    let perimeter = arc[n];
    let h_sq = h * h;
    let mut by_r: Vec<usize> = (0..n).collect();
    by_r.sort_unstable_by(|&a, &b| points[a][0].total_cmp(&points[b][0]));
    let r_sorted: Vec<f64> = by_r.iter().map(|&k| points[k][0]).collect();
    (0..n)
        .map(|k| {
            if !free[k] {
                return false;
            }
            let p = points[k];
            let from = r_sorted.partition_point(|&r| r < p[0] - 2.0 * h);
            by_r[from..]
                .iter()
                .take_while(|&&j| points[j][0] <= p[0] + 2.0 * h)
                .any(|&j| {
                    let along = (arc[j] - arc[k]).abs();
                    let along = along.min(perimeter - along);
                    let q = points[j];
                    along > exclusion
                        && (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) < h_sq
                        && (!free_faces_only || free[j])
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The windowed search finds the thin nodes that looking at every pair finds: the outline
    /// of a film out along the substrate and back, its thickness swinging between 0.4 h and
    /// 1.6 h, so that pairs across it lie either side of h; a third of the nodes not free.
    #[test]
    fn the_thin_nodes_are_those_every_pair_finds() {
        let h = 1e-7;
        let m = 300;
        let length = 3e-6;
        let thickness = |r: f64| h * (1.0 + 0.6 * (5.0 * std::f64::consts::TAU * r / length).sin());
        let bottom = (0..m).map(|k| [length * k as f64 / m as f64, 0.0]);
        let top = (0..m).rev().map(|k| {
            let r = length * (k as f64 + 0.5) / m as f64;
            [r, thickness(r)]
        });
        let points: Vec<[f64; 2]> = bottom.chain(top).collect();
        let n = points.len();
        let free: Vec<bool> = (0..n).map(|k| k % 3 != 0).collect();
        let mut arc = vec![0.0; n + 1];
        for k in 0..n {
            let (a, b) = (points[k], points[(k + 1) % n]);
            arc[k + 1] = arc[k] + (b[0] - a[0]).hypot(b[1] - a[1]);
        }
        for free_faces_only in [false, true] {
            let every_pair: Vec<bool> = (0..n)
                .map(|k| {
                    free[k]
                        && (0..n).any(|j| {
                            let along = (arc[j] - arc[k]).abs();
                            let along = along.min(arc[n] - along);
                            let (p, q) = (points[k], points[j]);
                            along > 4.0 * h
                                && (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) < h * h
                                && (!free_faces_only || free[j])
                        })
                })
                .collect();
            let thin = thin_nodes(&points, &free, &arc, h, 4.0 * h, free_faces_only);
            assert_eq!(thin, every_pair);
            let count = thin.iter().filter(|&&t| t).count();
            assert!(
                count > 10 && count < n / 2,
                "{count} thin nodes: the case tests both"
            );
        }
    }
}
