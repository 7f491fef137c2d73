//! Outline surgery before a remesh (`remesh::regenerate`): untangling a self-crossing outline
//! (`untangle`), cutting a free lamella sheet off at its root (`detach_sheet`), closing gas
//! pockets under the splat (`close_pockets`), and offsetting the free surface to the volume the
//! droplet must keep (`keep_volume`). Each works on the boundary polygon alone.

use crate::fe::mesh::{MeshError, Outline, Side};

/// Largest section area (r-z plane) of a loop `untangle` cuts off a self-crossing outline, as
/// a fraction of the outline's section area. The loops seen in the Table IV study are folds of
/// the squeezed film at the contact line, a few 10⁻⁵ of the section; a crossing that would cut
/// off more (a rim folding back onto the splat) is a change of the splat's shape, not a
/// resampling artefact, and stops the run (exit 3, last good state).
pub const MAX_LOOP_AREA_FRACTION: f64 = 1e-3;

/// Signed area of the polygon `pts` (counter-clockwise positive).
pub(crate) fn signed_area(pts: &[[f64; 2]]) -> f64 {
    let n = pts.len();
    0.5 * (0..n)
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
}

/// Where the segments [a, b] and [c, d] meet (touching included), if they do.
fn segment_crossing(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> Option<[f64; 2]> {
    let cross = |u: [f64; 2], v: [f64; 2]| u[0] * v[1] - u[1] * v[0];
    let sub = |u: [f64; 2], v: [f64; 2]| [u[0] - v[0], u[1] - v[1]];
    let (r, s) = (sub(b, a), sub(d, c));
    let denom = cross(r, s);
    if denom == 0.0 {
        // parallel: overlapping collinear segments meet at the overlap's first point
        if cross(sub(c, a), r) != 0.0 {
            return None;
        }
        let rr = r[0] * r[0] + r[1] * r[1];
        if rr == 0.0 {
            return None;
        }
        let along = |p: [f64; 2]| (sub(p, a)[0] * r[0] + sub(p, a)[1] * r[1]) / rr;
        let (t0, t1) = (along(c).min(along(d)), along(c).max(along(d)));
        let t = t0.max(0.0);
        return (t <= t1.min(1.0)).then(|| [a[0] + t * r[0], a[1] + t * r[1]]);
    }
    let t = cross(sub(c, a), s) / denom;
    let u = cross(sub(c, a), r) / denom;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u))
        .then(|| [a[0] + t * r[0], a[1] + t * r[1]])
}

/// Cuts the small loops off a self-crossing outline: where two non-adjacent segments i and j
/// (i < j) meet at X, the part of the outline between them (points i+1..=j, or the rest when
/// that is the smaller) is replaced by X, and the two segments ending at X get straight
/// midpoints. Repeated until no segments cross. A loop holding an axis segment, or more than
/// `max_loop_area_m2` of section area, is refused (the error names where). Returns the number
/// of loops cut and their section area (m²). The volume the loops held is restored afterwards
/// by `keep_volume`; the run reports both (`outline_loops_cut`).
pub fn untangle(outline: &mut Outline, max_loop_area_m2: f64) -> Result<(usize, f64), MeshError> {
    let (mut loops, mut area) = (0, 0.0);
    loop {
        let n = outline.points.len();
        let p = &outline.points;
        let found = (0..n).find_map(|i| {
            (i + 2..n)
                .filter(|&j| !(i == 0 && j == n - 1))
                .find_map(|j| {
                    segment_crossing(p[i], p[i + 1], p[j], p[(j + 1) % n]).map(|x| (i, j, x))
                })
        });
        let Some((i, j, x)) = found else {
            return Ok((loops, area));
        };
        if n < 6 || loops >= n {
            return Err(MeshError(format!("the boundary intersects itself near r = {:.3e} m, z = {:.3e} m and cannot be untangled", x[0], x[1])));
        }
        // inner loop: X, p[i+1..=j]; outer: X, p[j+1..], p[..=i]
        let inner: Vec<[f64; 2]> = std::iter::once(x)
            .chain(p[i + 1..=j].iter().copied())
            .collect();
        let outer: Vec<[f64; 2]> = std::iter::once(x)
            .chain(p[j + 1..].iter().copied())
            .chain(p[..=i].iter().copied())
            .collect();
        let (a_in, a_out) = (signed_area(&inner).abs(), signed_area(&outer).abs());
        let cut_inner = a_in <= a_out;
        let cut_sides: Vec<Side> = if cut_inner {
            outline.sides[i + 1..j].to_vec()
        } else {
            outline.sides[j + 1..]
                .iter()
                .chain(&outline.sides[..i])
                .copied()
                .collect()
        };
        let cut_area = a_in.min(a_out);
        if cut_area > max_loop_area_m2 || cut_sides.contains(&Side::Axis) {
            let loop_points = if cut_inner { &inner } else { &outer };
            let on_substrate = substrate_test(outline);
            let what = if cut_sides.contains(&Side::Axis) {
                " and part of the axis"
            } else if loop_points.iter().all(|q| !on_substrate(*q)) {
                ", all of it off the substrate: a rim rolling over onto its own lamella, which the axisymmetric mesh cannot follow (a splash)"
            } else {
                ""
            };
            return Err(MeshError(format!(
                "the boundary intersects itself near r = {:.3e} m, z = {:.3e} m: the loop there holds {:.2e} m² of section{what} (at most {:.2e} m² is cut off)",
                x[0], x[1], cut_area, max_loop_area_m2
            )));
        }
        let mid = |a: [f64; 2], b: [f64; 2]| [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        let o = &*outline;
        // the kept segments, each (start point, midpoint, side): old ones as they were, the two
        // ending at X with straight midpoints
        let old = |k: usize| (o.points[k], o.midpoints[k], o.sides[k]);
        let kept: Vec<([f64; 2], [f64; 2], Side)> = if cut_inner {
            // p[0..=i], X, p[j+1..]: segment i ends at X, a new segment X → p[j+1] carries side j
            (0..i)
                .map(old)
                .chain([
                    (o.points[i], mid(o.points[i], x), o.sides[i]),
                    (x, mid(x, o.points[(j + 1) % n]), o.sides[j]),
                ])
                .chain((j + 1..n).map(old))
                .collect()
        } else {
            // X, p[i+1..=j]: X → p[i+1] carries side i, p[j] → X side j
            std::iter::once((x, mid(x, o.points[i + 1]), o.sides[i]))
                .chain((i + 1..j).map(old))
                .chain([(o.points[j], mid(o.points[j], x), o.sides[j])])
                .collect()
        };
        let next = Outline {
            points: kept.iter().map(|k| k.0).collect(),
            midpoints: kept.iter().map(|k| k.1).collect(),
            sides: kept.iter().map(|k| k.2).collect(),
        };
        *outline = next;
        loops += 1;
        area += cut_area;
    }
}

/// Whether an outline point lies on the substrate z = 0 (to 10⁻⁹ of the outline's extent).
fn substrate_test(outline: &Outline) -> impl Fn([f64; 2]) -> bool {
    let extent = outline
        .points
        .iter()
        .map(|p| p[0].abs().max(p[1].abs()))
        .fold(0.0, f64::max);
    move |p: [f64; 2]| p[1] <= 1e-9 * extent
}

/// Cuts a detached sheet off an outline: a free film, both faces free surface, thinner than
/// `thickness_m` over more than `min_length_m` of outline (`sheet::detect_sheet` with free
/// faces only). The film's outline points are those with a point of the opposite face within
/// `thickness_m` (farther than 4 `thickness_m` along the outline); the shortest stretch of
/// outline holding all of them, if it touches neither the substrate nor the axis and its two
/// ends face each other (closer than `thickness_m`), is the sheet: it is replaced by the straight
/// segment between its ends. Returns the revolved volume removed (m³), 0 when nothing was cut.
pub fn detach_sheet(outline: &mut Outline, thickness_m: f64, min_length_m: f64) -> f64 {
    let n = outline.points.len();
    if n < 8 {
        return 0.0;
    }
    let on_substrate = substrate_test(outline);
    let free: Vec<bool> = (0..n)
        .map(|i| {
            outline.sides[i] == Side::Surface
                && outline.sides[(i + n - 1) % n] == Side::Surface
                && !on_substrate(outline.points[i])
        })
        .collect();
    let mut arc = vec![0.0; n + 1];
    for i in 0..n {
        let (a, b) = (outline.points[i], outline.points[(i + 1) % n]);
        arc[i + 1] = arc[i] + (b[0] - a[0]).hypot(b[1] - a[1]);
    }
    let perimeter = arc[n];
    let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let thin: Vec<bool> = (0..n)
        .map(|i| {
            free[i]
                && (0..n).any(|j| {
                    let along = (arc[j] - arc[i]).abs();
                    free[j]
                        && along.min(perimeter - along) > 4.0 * thickness_m
                        && dist(outline.points[i], outline.points[j]) < thickness_m
                })
        })
        .collect();
    let members: Vec<usize> = (0..n).filter(|&i| thin[i]).collect();
    if members.len() < 4 {
        return 0.0;
    }
    // the shortest cyclic stretch holding every film point: it starts after the largest gap
    // between consecutive film points
    let mut start = members[0];
    let mut largest = 0.0;
    for k in 0..members.len() {
        let (a, b) = (members[k], members[(k + 1) % members.len()]);
        let gap = (arc[b] - arc[a]).rem_euclid(perimeter);
        if gap > largest {
            largest = gap;
            start = b;
        }
    }
    let end = members
        [(members.iter().position(|&m| m == start).unwrap() + members.len() - 1) % members.len()];
    let length = (arc[end] - arc[start]).rem_euclid(perimeter);
    let stretch: Vec<usize> = {
        let mut v = vec![start];
        let mut i = start;
        while i != end {
            i = (i + 1) % n;
            v.push(i);
        }
        v
    };
    let clear = stretch.iter().all(|&i| free[i]);
    if length < min_length_m
        || !clear
        || dist(outline.points[start], outline.points[end]) >= thickness_m
    {
        return 0.0;
    }
    let before = outline.revolved_volume();
    let keep: Vec<bool> = (0..n)
        .map(|i| i == start || i == end || !stretch.contains(&i))
        .collect();
    let mut cut = Outline {
        points: vec![],
        midpoints: vec![],
        sides: vec![],
    };
    for i in 0..n {
        if !keep[i] {
            continue;
        }
        cut.points.push(outline.points[i]);
        cut.sides.push(outline.sides[i]);
        if i == start {
            let (a, b) = (outline.points[start], outline.points[end]);
            cut.midpoints
                .push([0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]);
        } else {
            cut.midpoints.push(outline.midpoints[i]);
        }
    }
    *outline = cut;
    before - outline.revolved_volume()
}

/// Lands the free points at the contact line closer to the substrate than the contact capture
/// gap `gap_m` (`numerics.contact_gap_over_d`): a free-surface point within the gap next to a
/// point on z = 0 is placed on z = 0, and so on outwards along the outline while the points
/// stay within it; so is the midpoint of every segment both of whose ends then lie there. The
/// first step would capture them anyway (`run::momentum`), whatever its size; captured there, a
/// point next to the contact line flattens the thin wedge element it spans with two substrate
/// points, and the step fails at every size. Landed before meshing, the mesh is built around the
/// new contact. Points within the gap away from the contact (a lamella's underside over a gas
/// pocket) are left to `close_pockets`: landing them would lay outline over the substrate's.
/// Returns the number of points landed; the volume moved is restored by `keep_volume`.
pub fn land_points_within(outline: &mut Outline, gap_m: f64) -> usize {
    let n = outline.points.len();
    let free_point = |o: &Outline, i: usize| {
        o.sides[i] == Side::Surface && o.sides[(i + n - 1) % n] == Side::Surface
    };
    let mut landed = 0;
    loop {
        let before = landed;
        for i in 0..n {
            let z = outline.points[i][1];
            let beside_substrate =
                outline.points[(i + n - 1) % n][1] == 0.0 || outline.points[(i + 1) % n][1] == 0.0;
            if z > 0.0 && z < gap_m && beside_substrate && free_point(outline, i) {
                outline.points[i][1] = 0.0;
                landed += 1;
            }
        }
        if landed == before {
            break;
        }
    }
    if landed > 0 {
        for i in 0..n {
            if outline.points[i][1] == 0.0 && outline.points[(i + 1) % n][1] == 0.0 {
                outline.midpoints[i][1] = 0.0;
            }
        }
    }
    landed
}

/// Closes the thin gas pockets of an outline: a run of free-surface points between two points
/// on the substrate z = 0, the later one farther out (an underside of the lamella that left the
/// substrate and landed again ahead), none higher than `max_height_m`. Its points are replaced
/// by as many points evenly spaced on z = 0 between the two substrate points, so that the
/// substrate is joined (no gas film is modelled) whatever the shape of the run (it may fold).
/// Returns the number of pockets closed. The volume the pocket held is restored afterwards by
/// `keep_volume`.
pub fn close_pockets(outline: &mut Outline, max_height_m: f64) -> usize {
    let n = outline.points.len();
    let on_substrate = substrate_test(outline);
    let mut closed = 0;
    let mut i = 0;
    while i < n {
        // a substrate point followed by free-surface points
        let a = i;
        let next = (a + 1) % n;
        if !on_substrate(outline.points[a]) || on_substrate(outline.points[next]) {
            i += 1;
            continue;
        }
        let mut b = next;
        let mut steps = 0;
        while !on_substrate(outline.points[b]) && steps < n {
            b = (b + 1) % n;
            steps += 1;
        }
        let run: Vec<usize> = (1..=steps).map(|k| (a + k) % n).collect();
        let segments: Vec<usize> = (0..=steps).map(|k| (a + k) % n).collect();
        let (pa, pb) = (outline.points[a], outline.points[b]);
        let low = run.iter().all(|&j| outline.points[j][1] <= max_height_m)
            && segments
                .iter()
                .all(|&j| outline.midpoints[j][1] <= max_height_m);
        let all_surface = segments.iter().all(|&j| outline.sides[j] == Side::Surface);
        if steps < n && b != a && pb[0] > pa[0] && low && all_surface {
            let m = steps + 1; // segments from a to b
            for (k, &j) in segments.iter().enumerate() {
                let (s0, s1) = (k as f64 / m as f64, (k as f64 + 0.5) / m as f64);
                if k > 0 {
                    outline.points[j] = [pa[0] + s0 * (pb[0] - pa[0]), 0.0];
                }
                outline.midpoints[j] = [pa[0] + s1 * (pb[0] - pa[0]), 0.0];
            }
            closed += 1;
        }
        i = if b > a { b } else { n };
    }
    closed
}

/// Restores the enclosed volume after resampling: the free-surface points (not those on the
/// substrate z = 0 or the axis r = 0 direction) move along the outline's outward normal by
/// δ = ΔV / A_free, A_free = ∮ 2πr ds of the moved part (the first-order volume change of a
/// normal offset), repeated until the relative volume error is below 1e-13. The offset is of
/// the order of the resampling error of the quadratic edges (nanometres), far below the
/// element size, so the boundary shape is unchanged to that order. `above_substrate`
/// (`ContactLine::Floored`): no free point or edge is moved below the substrate z = 0; next to
/// the contact line the offset can put one ~1e-10 m under it, where the first step inverts its
/// element.
pub fn keep_volume(outline: &mut Outline, target_m3: f64, above_substrate: bool) {
    let floor_z = if above_substrate {
        0.0
    } else {
        f64::NEG_INFINITY
    };
    let n = outline.points.len();
    let on_substrate = substrate_test(outline);
    // a point moves when it is on a free-surface segment (before or after it) and not on z = 0
    let free: Vec<bool> = (0..n)
        .map(|i| {
            outline.sides[i] == Side::Surface
                && !(on_substrate(outline.points[i]) && on_substrate(outline.points[(i + 1) % n]))
        })
        .collect();
    let free_segment = |i: usize| free[i];
    let moves: Vec<bool> = (0..n)
        .map(|i| !on_substrate(outline.points[i]) && (free[i] || free[(i + n - 1) % n]))
        .collect();
    for _ in 0..4 {
        let v = outline.revolved_volume();
        if ((target_m3 - v) / target_m3).abs() < 1e-13 {
            break;
        }
        // outward normals (counter-clockwise outline: n = (t_z, −t_r)) of points and midpoints
        let normal = |a: [f64; 2], b: [f64; 2]| {
            let t = [b[0] - a[0], b[1] - a[1]];
            let l = t[0].hypot(t[1]).max(f64::MIN_POSITIVE);
            [t[1] / l, -t[0] / l]
        };
        let mut area = 0.0;
        for i in 0..n {
            if free_segment(i) {
                let (a, b) = (outline.points[i], outline.points[(i + 1) % n]);
                area += 2.0
                    * std::f64::consts::PI
                    * outline.midpoints[i][0]
                    * (b[0] - a[0]).hypot(b[1] - a[1]);
            }
        }
        if area <= 0.0 {
            return;
        }
        let delta = (target_m3 - v) / area;
        let old = outline.points.clone();
        for i in 0..n {
            if moves[i] {
                let nv = normal(old[(i + n - 1) % n], old[(i + 1) % n]);
                let p = &mut outline.points[i];
                if p[0] > 0.0 {
                    p[0] += delta * nv[0];
                }
                p[1] = (p[1] + delta * nv[1]).max(floor_z);
            }
            if free_segment(i) {
                let nv = normal(old[i], old[(i + 1) % n]);
                let m = &mut outline.midpoints[i];
                m[0] += delta * nv[0];
                m[1] += delta * nv[1];
            }
        }
        // nor any free edge: a quadratic edge between heights z_a, z_b ≥ 0 through its
        // midpoint at z_m stays above z = 0 when its Bernstein control height
        // 2 z_m − (z_a + z_b)/2 is not negative. Only an edge leaving the contact line can
        // break this (a midpoint at z = 0 beside a contact point bows the edge under the
        // substrate to −z_b/8); elsewhere z_m is near (z_a + z_b)/2
        for i in (0..n).filter(|&i| above_substrate && free_segment(i)) {
            let floor = 0.25 * (outline.points[i][1] + outline.points[(i + 1) % n][1]);
            let m = &mut outline.midpoints[i];
            m[1] = m[1].max(floor);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::mesh::Mesh;

    fn outline_of(points: Vec<[f64; 2]>) -> Outline {
        Outline::polygon(points, |_| Side::Surface)
    }

    /// A unit square whose top edge carries a small twisted lobe: from (0.6, 1) the outline
    /// zigzags through (0.4, 1.1), (0.6, 1.1) and (0.4, 0.9) before going on to (0.2, 1), so
    /// that its segments cross each other near the top edge (a fold of a few hundredths of the
    /// square's area).
    fn square_with_twisted_lobe() -> Outline {
        outline_of(vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0],
            [0.6, 1.0],
            [0.4, 1.1],
            [0.6, 1.1],
            [0.4, 0.9],
            [0.2, 1.0],
            [0.0, 1.0],
        ])
    }

    /// A bow tie, (0,0) → (1,1) → (1,0) → (0,1) and down the left side: either half is half
    /// the figure, and each holds a point of the substrate z = 0.
    fn bow_tie() -> Outline {
        outline_of(vec![
            [0.0, 0.0],
            [1.0, 1.0],
            [1.0, 0.0],
            [0.0, 1.0],
            [0.0, 0.6],
            [0.0, 0.3],
        ])
    }

    #[test]
    fn untangle_cuts_a_small_lobe_and_leaves_a_meshable_outline() {
        let mut o = square_with_twisted_lobe();
        assert!(Mesh::from_outline(&o, 0.2).is_err(), "the lobe crosses");
        let before = signed_area(&o.points);
        let (loops, area) = untangle(&mut o, 0.05).unwrap();
        assert!(loops >= 1, "{loops}");
        // the enclosed (signed) area changes by at most what the cuts removed, and nothing
        // crosses any more
        let left = signed_area(&o.points);
        assert!(area > 0.0 && area < 0.05, "{area}");
        assert!(
            (left - before).abs() <= area + 1e-12,
            "{left} {before} {area}"
        );
        assert!(Mesh::from_outline(&o, 0.2).is_ok());
        assert_eq!(o.points.len(), o.midpoints.len());
        assert_eq!(o.points.len(), o.sides.len());
    }

    #[test]
    fn untangle_leaves_a_simple_outline_unchanged() {
        let mut o = outline_of(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        let before = o.points.clone();
        assert_eq!(untangle(&mut o, 0.05).unwrap(), (0, 0.0));
        assert_eq!(o.points, before);
    }

    #[test]
    fn untangle_refuses_a_large_loop_and_names_where() {
        // either half of the bow tie is half the figure, far above the limit
        let mut o = bow_tie();
        let e = untangle(&mut o, 0.01).unwrap_err();
        assert!(
            e.0.contains("intersects itself near r = 5.000e-1"),
            "{}",
            e.0
        );
        assert!(e.0.contains("at most 1.00e-2"), "{}", e.0);
    }

    #[test]
    fn untangle_names_a_refused_loop_off_the_substrate_a_rolling_rim() {
        // the lobe sits at the top of the square, away from the substrate z = 0
        let mut o = square_with_twisted_lobe();
        let e = untangle(&mut o, 1e-6).unwrap_err();
        assert!(
            e.0.contains("a rim rolling over onto its own lamella"),
            "{}",
            e.0
        );
        // the bow tie's halves each hold a point of the substrate: no such name
        let mut o = bow_tie();
        let e = untangle(&mut o, 0.01).unwrap_err();
        assert!(!e.0.contains("rim"), "{}", e.0);
    }

    #[test]
    fn untangle_refuses_a_loop_holding_the_axis() {
        let mut o = square_with_twisted_lobe();
        // make the lobe's segments axis segments: the cut would remove part of the axis
        for s in &mut o.sides[3..6] {
            *s = Side::Axis;
        }
        let e = untangle(&mut o, 0.05).unwrap_err();
        assert!(e.0.contains("part of the axis"), "{}", e.0);
    }

    #[test]
    fn segments_cross_touch_overlap_or_miss() {
        let x = segment_crossing([0.0, 0.0], [1.0, 1.0], [0.0, 1.0], [1.0, 0.0]).unwrap();
        assert!((x[0] - 0.5).abs() < 1e-15 && (x[1] - 0.5).abs() < 1e-15);
        assert!(segment_crossing([0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]).is_none());
        assert!(segment_crossing([0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [2.0, -1.0]).is_none());
        assert_eq!(
            segment_crossing([0.0, 0.0], [1.0, 0.0], [0.5, 0.0], [2.0, 0.0]),
            Some([0.5, 0.0])
        );
        assert_eq!(
            segment_crossing([0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 1.0]),
            Some([1.0, 0.0])
        );
    }

    /// A lamella's front, µm: the substrate from the axis to (2, 0), the free surface on at
    /// heights 3 nm and 5 nm, up, and back to the axis over an underside dipping to 2 nm. With
    /// a 4 nm capture gap the 3 nm point lands, with the midpoint of the segment joining it to
    /// the substrate; the 5 nm point and the midpoint beside it stay, and so does the underside
    /// point, away from the contact line.
    #[test]
    fn points_within_the_capture_gap_land_on_the_substrate() {
        let um = 1e-6;
        let mut outline = outline_of(vec![
            [0.0, 0.0],
            [2.0 * um, 0.0],
            [2.5 * um, 3e-9],
            [3.0 * um, 5e-9],
            [3.0 * um, 1.0 * um],
            [1.5 * um, 2e-9],
            [0.0, 1.0 * um],
        ]);
        assert_eq!(land_points_within(&mut outline, 4e-9), 1);
        assert_eq!(outline.points[5], [1.5 * um, 2e-9]);
        assert_eq!(outline.points[2], [2.5 * um, 0.0]);
        assert_eq!(outline.midpoints[1][1], 0.0);
        assert_eq!(outline.points[3], [3.0 * um, 5e-9]);
        assert_eq!(
            outline.midpoints[2][1], 4e-9,
            "beside a free point: not landed"
        );
    }

    /// After the volume offset no free edge dips under z = 0: an edge leaving the contact
    /// point (0, 0) for (1, 0.02) µm through a midpoint on the substrate is lifted to the
    /// Bernstein floor, a quarter of its ends' heights, so the quadratic through them stays
    /// above the substrate.
    #[test]
    fn no_free_edge_dips_under_the_substrate_after_the_volume_offset() {
        let um = 1e-6;
        let mut outline = outline_of(vec![
            [0.0, 0.0],
            [1.0 * um, 0.0],
            [2.0 * um, 0.02 * um],
            [2.0 * um, 1.0 * um],
            [0.0, 1.0 * um],
        ]);
        outline.midpoints[1] = [1.5 * um, 0.0];
        let target = outline.revolved_volume() * (1.0 + 1e-6);
        keep_volume(&mut outline, target, true);
        for i in 0..outline.points.len() {
            let (a, m, b) = (
                outline.points[i],
                outline.midpoints[i],
                outline.points[(i + 1) % outline.points.len()],
            );
            for k in 0..=20 {
                let u = k as f64 / 20.0;
                let z = a[1] * (1.0 - u) * (1.0 - 2.0 * u)
                    + m[1] * 4.0 * u * (1.0 - u)
                    + b[1] * u * (2.0 * u - 1.0);
                assert!(z >= -1e-12 * um, "segment {i} at u = {u}: z = {z:e} m");
            }
        }
    }
}
