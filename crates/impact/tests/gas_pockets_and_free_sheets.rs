//! # Gas pockets under the splat are closed; a free sheet is cut at its root with its volume
//!
//! Source: the contact model (docs/design.md, "Contact and friction": no gas film under the
//! droplet) and the splash criterion of the solver (`solver::detect_sheet`): a lamella that
//! leaves the substrate and lands again ahead traps a pocket that the remesher closes when it is
//! lower than the pocket height; a film thinner than the rupture thickness with both faces free
//! is cut off at its root.
//! Geometry (µm, polygonal so that the revolved volumes are exact by Pappus' theorem):
//! - a disc of height 1 and radius 8 on z = 0 with a pocket of height 0.05 between r = 3 and 6;
//! - a splat of height 1 and radius 5 from whose contact line a straight sheet rises, faces
//!   z = 0.2 (r − 5) and z = 0.2 (r − 5) + 0.02 for r in [6, 8]: the cut removes the
//!   parallelogram (6, 0.2) (8, 0.6) (8, 0.62) (6, 0.22), of area 0.04 and centroid r = 7, so a
//!   revolved volume of 2π · 7 · 0.04 µm³.
//!
//! Tolerances: 1e-12 relative (the outlines are polygons; only round-off).

use impact::fe::mesh::{Outline, Side};
use impact::remesh::outline::{close_pockets, detach_sheet};

const UM: f64 = 1e-6;

/// A closed polygon (µm) with straight segments; `axis` marks the segments on r = 0.
fn polygon(points: &[[f64; 2]], axis: &dyn Fn(usize) -> bool) -> Outline {
    let p: Vec<[f64; 2]> = points.iter().map(|q| [q[0] * UM, q[1] * UM]).collect();
    Outline::polygon(p, |i| if axis(i) { Side::Axis } else { Side::Surface })
}

fn disc_with_pocket() -> Outline {
    let pts = [
        [0.0, 0.0],
        [1.0, 0.0],
        [2.0, 0.0],
        [3.0, 0.0],
        [4.0, 0.05],
        [5.0, 0.05],
        [6.0, 0.0],
        [7.0, 0.0],
        [8.0, 0.0],
        [8.0, 1.0],
        [4.0, 1.0],
        [0.0, 1.0],
        [0.0, 0.5],
    ];
    polygon(&pts, &|i| i >= 11)
}

#[test]
fn pocket_lower_than_the_pocket_height_is_closed_onto_the_substrate() {
    let mut o = disc_with_pocket();
    assert_eq!(close_pockets(&mut o, 0.1 * UM), 1);
    assert!(
        o.points.iter().take(9).all(|p| p[1] == 0.0),
        "{:?}",
        o.points
    );
    // a closed pocket leaves the disc: volume π 8² · 1
    let v = std::f64::consts::PI * 64.0 * UM.powi(3);
    assert!(((o.revolved_volume() - v) / v).abs() < 1e-12);
    // points stay ordered along the substrate
    assert!(o.points.windows(2).take(8).all(|w| w[1][0] > w[0][0]));
}

#[test]
fn pocket_higher_than_the_pocket_height_is_kept() {
    let mut o = disc_with_pocket();
    let before = o.points.clone();
    assert_eq!(close_pockets(&mut o, 0.01 * UM), 0);
    assert_eq!(o.points, before);
}

fn splat_with_sheet(lifted: bool) -> Outline {
    let face = |r: f64| if lifted { 0.2 * (r - 5.0) } else { 0.0 };
    let mut pts = vec![[0.0, 0.0], [2.5, 0.0], [5.0, 0.0]];
    let rs: Vec<f64> = (0..=20).map(|k| 6.0 + 0.1 * k as f64).collect();
    pts.extend(rs.iter().map(|&r| [r, face(r)]));
    pts.extend(rs.iter().rev().map(|&r| [r, face(r) + 0.02]));
    pts.extend([[5.0, 1.0], [2.5, 1.0], [0.0, 1.0], [0.0, 0.5]]);
    let n = pts.len();
    polygon(&pts, &|i| i >= n - 2)
}

#[test]
fn free_sheet_is_cut_at_its_root_removing_its_revolved_volume() {
    let mut o = splat_with_sheet(true);
    let removed = detach_sheet(&mut o, 0.05 * UM, 0.5 * UM);
    let expected = 2.0 * std::f64::consts::PI * 7.0 * 0.04 * UM.powi(3);
    assert!(
        ((removed - expected) / expected).abs() < 1e-12,
        "removed {removed:e} m³, expected {expected:e}"
    );
    // the cut joins the sheet's two root points
    assert!(o.points.iter().all(|p| p[0] <= 6.0 * UM * (1.0 + 1e-12)));
}

#[test]
fn sheet_lying_on_the_substrate_or_shorter_than_the_length_is_not_cut() {
    let mut attached = splat_with_sheet(false);
    assert_eq!(detach_sheet(&mut attached, 0.05 * UM, 0.5 * UM), 0.0);
    let mut short = splat_with_sheet(true);
    assert_eq!(detach_sheet(&mut short, 0.05 * UM, 10.0 * UM), 0.0);
}
