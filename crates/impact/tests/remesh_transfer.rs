//! # Remeshing carries fields exactly when the old interpolant can: transfer of a linear field
//!
//! Source: interpolation property of eq. (35): a field that the old isoparametric P2 space
//! represents exactly (any linear field; a quadratic one only on straight-sided elements, since
//! on the curved boundary elements it becomes quartic in the reference coordinates) must arrive
//! unchanged at the nodes of the new mesh, wherever they lie inside
//! the old one; the resampled outline keeps the volume to the order of its quadratic edges.
//! Geometry: the reference sphere (d = 20 µm) meshed at d/24, remeshed at d/30.
//! Tolerances: 1e-9 relative for the transferred field (round-off of the inverse map); volume
//! change below 1e-5 (quadratic boundary through points of the same quadratic curves).

use impact::fe::mesh::{Mesh, Outline};
use impact::numerics::InverseMap;
use impact::remesh::remesh::{regenerate, transfer, Joining};

#[test]
fn linear_field_survives_remeshing_and_volume_is_kept() {
    let d = 20e-6;
    let old =
        Mesh::from_outline(&Outline::sphere(0.5 * d, 0.0, |_, _| d / 24.0), d / 24.0).unwrap();
    let f = |p: [f64; 2]| 3.0 + 2e5 * p[0] - 1e5 * p[1];
    let values: Vec<f64> = old.x.iter().map(|p| f(*p)).collect();
    let corner = |i: usize| old.x[i][0] == 0.0 && (old.x[i][1] == 0.0 || old.x[i][1] == d);
    let new = regenerate(
        &old,
        &corner,
        &|_, _| d / 30.0,
        d / 30.0,
        old.outline().revolved_volume(),
        Joining::default(),
        None,
    )
    .unwrap()
    .0;
    let out = transfer(&old, &new, &[(&values, 1)], InverseMap::default());
    let worst = new
        .x
        .iter()
        .zip(&out[0])
        .map(|(p, v)| ((v - f(*p)) / f(*p)).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "worst relative transfer error {worst}");
    let (v0, v1) = (
        old.outline().revolved_volume(),
        new.outline().revolved_volume(),
    );
    assert!(
        ((v1 - v0) / v0).abs() < 1e-5,
        "volume change {}",
        (v1 - v0) / v0
    );
}
