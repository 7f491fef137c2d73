//! Quadratic (P2) triangle meshes of the droplet's meridian section (r ≥ 0, z).
//!
//! A mesh is made from a closed boundary polyline traversed counter-clockwise (domain on the
//! left), with each boundary segment's midpoint given so that curved boundaries stay curved. The
//! interior is triangulated by spade's constrained Delaunay refinement (minimum angle 28°,
//! area bound from the target size); the boundary segments are kept as constraint edges and the
//! caller pre-splits them to the wanted spacing (spade silently ignores the area bound on long
//! constraint edges otherwise). Midside nodes of interior edges sit at the chord midpoints, those
//! of boundary edges at the given midpoints.
//!
//! Node numbering: vertices first (the polyline points, then spade's added vertices), then
//! midside nodes. Triangle `[a, b, c, m_ab, m_bc, m_ca]`, counter-clockwise in (r, z).

use spade::{ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation};
use std::collections::HashMap;

/// Which part of the boundary an edge lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The symmetry axis r = 0.
    Axis,
    /// Free surface (or substrate contact, decided by the contact set).
    Surface,
}

#[derive(Debug, Clone)]
pub struct Mesh {
    /// Node positions (r, z) (m).
    pub x: Vec<[f64; 2]>,
    /// P2 triangles `[a, b, c, m_ab, m_bc, m_ca]`.
    pub tri: Vec<[usize; 6]>,
    /// Boundary edges `[a, m, b]` in counter-clockwise order around the domain, with their side.
    pub boundary: Vec<([usize; 3], Side)>,
    /// Number of vertex nodes (they are numbered first).
    pub vertices: usize,
}

/// A closed boundary polyline: points counter-clockwise, the midpoint of each segment i → i+1
/// (the last closes the loop), and the side of each segment.
#[derive(Debug, Clone)]
pub struct Outline {
    pub points: Vec<[f64; 2]>,
    pub midpoints: Vec<[f64; 2]>,
    pub sides: Vec<Side>,
}

/// Failure to build a mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshError(pub String);

impl std::fmt::Display for MeshError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "mesh generation failed: {}", self.0)
    }
}

impl Outline {
    /// Meridian of a sphere of radius `radius` with its lowest point at (0, z_bottom):
    /// the arc from the bottom pole to the top pole, then down the axis. Arc spacing follows
    /// `size(z)`; the axis is split at the same spacing.
    pub fn sphere(radius: f64, z_bottom: f64, size: impl Fn(f64, f64) -> f64) -> Outline {
        let zc = z_bottom + radius;
        let mut angles = vec![-std::f64::consts::FRAC_PI_2];
        while *angles.last().unwrap() < std::f64::consts::FRAC_PI_2 {
            let a = *angles.last().unwrap();
            let (r, z) = (radius * a.cos(), zc + radius * a.sin());
            angles.push(a + size(r, z) / radius);
        }
        let n = angles.len() - 1;
        // even out the last step: rescale the cumulative angles to end at +π/2
        let span = angles[n] - angles[0];
        let angles: Vec<f64> = angles
            .iter()
            .map(|a| -std::f64::consts::FRAC_PI_2 + (a - angles[0]) / span * std::f64::consts::PI)
            .collect();
        let on_arc = |a: f64| [(radius * a.cos()).max(0.0), zc + radius * a.sin()];
        let mut points = vec![];
        let mut midpoints = vec![];
        let mut sides = vec![];
        for k in 0..n {
            let mut p = on_arc(angles[k]);
            if k == 0 {
                p[0] = 0.0;
            }
            points.push(p);
            midpoints.push(on_arc(0.5 * (angles[k] + angles[k + 1])));
            sides.push(Side::Surface);
        }
        // top pole, then down the axis
        let top = [0.0, zc + radius];
        let h_axis = size(0.0, zc);
        let m = ((2.0 * radius) / h_axis).ceil().max(2.0) as usize;
        for k in 0..m {
            let z = top[1] - 2.0 * radius * k as f64 / m as f64;
            points.push([0.0, z]);
            midpoints.push([0.0, z - radius / m as f64]);
            sides.push(Side::Axis);
        }
        Outline {
            points,
            midpoints,
            sides,
        }
    }

    /// The closed polygon through `points` with straight segments (each midpoint halfway), the
    /// segment from point i to the next on side `side(i)`.
    pub fn polygon(points: Vec<[f64; 2]>, side: impl Fn(usize) -> Side) -> Outline {
        let n = points.len();
        Outline {
            midpoints: (0..n)
                .map(|i| {
                    let (a, b) = (points[i], points[(i + 1) % n]);
                    [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
                })
                .collect(),
            sides: (0..n).map(side).collect(),
            points,
        }
    }

    /// Enclosed volume of the revolved outline, 2π ∮ (r²/2) dz over the quadratic segments
    /// (each segment through its endpoints and midpoint), (m³).
    pub fn revolved_volume(&self) -> f64 {
        let n = self.points.len();
        let mut v = 0.0;
        for i in 0..n {
            let (a, m, b) = (self.points[i], self.midpoints[i], self.points[(i + 1) % n]);
            v += revolved_segment(a, m, b);
        }
        v
    }
}

/// π ∫ r² dz along a quadratic segment a→m→b (3-point Gauss on the exact quadratic); summed
/// over a counter-clockwise closed meridian this is the revolved volume.
pub fn revolved_segment(a: [f64; 2], m: [f64; 2], b: [f64; 2]) -> f64 {
    revolved_segment_within(a, m, b, f64::INFINITY, 1)
}

/// π ∫ min(r, ρ)² dz along a quadratic segment a→m→b, by 3-point Gauss on each of `pieces`
/// equal parameter intervals. Slicing the meridian at each z, the revolved volume π ∮ r² dz
/// becomes π ∮ f(r) dz for any f with f(0) = 0; f = min(r, ρ)² clips every slice at ρ, so the
/// sum over a closed counter-clockwise meridian is the volume within the cylinder r ≤ ρ. The kink
/// of the min inside a segment costs the rule its exactness: hence the pieces. With ρ = ∞ and one
/// piece this is [`revolved_segment`] operation for operation.
pub fn revolved_segment_within(
    a: [f64; 2],
    m: [f64; 2],
    b: [f64; 2],
    rho_m: f64,
    pieces: usize,
) -> f64 {
    let g = [
        (-0.774_596_669_241_483_4, 5.0 / 9.0),
        (0.0, 8.0 / 9.0),
        (0.774_596_669_241_483_4, 5.0 / 9.0),
    ];
    let mut s = 0.0;
    for k in 0..pieces {
        let lo = -1.0 + 2.0 * k as f64 / pieces as f64;
        let hi = -1.0 + 2.0 * (k + 1) as f64 / pieces as f64;
        for (x, w) in g {
            let xi = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x;
            let n = [0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)];
            let dn = [xi - 0.5, -2.0 * xi, xi + 0.5];
            let r = (n[0] * a[0] + n[1] * m[0] + n[2] * b[0]).min(rho_m);
            let dz = dn[0] * a[1] + dn[1] * m[1] + dn[2] * b[1];
            s += w * 0.5 * (hi - lo) * r * r * dz;
        }
    }
    std::f64::consts::PI * s
}

/// The three edges of a P2 triangle as (midside node, end, end): the midside nodes of edges
/// ab, bc, ca sit at 3, 4, 5.
pub fn edges_with_midsides(t: &[usize; 6]) -> [(usize, usize, usize); 3] {
    [(t[3], t[0], t[1]), (t[4], t[1], t[2]), (t[5], t[2], t[0])]
}

impl Mesh {
    /// Triangulates the outline with triangles of about `h` (m) edge length.
    pub fn from_outline(outline: &Outline, h: f64) -> Result<Mesh, MeshError> {
        let n = outline.points.len();
        if n < 3 {
            return Err(MeshError("outline with fewer than three points".into()));
        }
        let pts: Vec<Point2<f64>> = outline
            .points
            .iter()
            .map(|p| Point2::new(p[0], p[1]))
            .collect();
        let edges: Vec<[usize; 2]> = (0..n).map(|i| [i, (i + 1) % n]).collect();
        // a self-intersecting outline (a rim folding onto the splat, a sheet touching itself)
        // is reported, not triangulated (spade's plain bulk load panics on it)
        let mut conflicts = vec![];
        let mut cdt =
            ConstrainedDelaunayTriangulation::<Point2<f64>>::try_bulk_load_cdt(pts, edges, |e| {
                conflicts.push(e)
            })
            .map_err(|e| MeshError(format!("{e:?}")))?;
        if let Some(e) = conflicts.first() {
            let p = outline.points[e[0].min(n - 1)];
            return Err(MeshError(format!("the boundary intersects itself near r = {:.3e} m, z = {:.3e} m ({} crossing segments)", p[0], p[1], conflicts.len())));
        }
        let area = 0.5 * 3f64.sqrt() / 2.0 * h * h * 1.3;
        let result = cdt.refine(
            RefinementParameters::new()
                .exclude_outer_faces(true)
                .keep_constraint_edges()
                .with_angle_limit(spade::AngleLimit::from_deg(28.0))
                .with_max_allowed_area(area)
                .with_max_additional_vertices(200_000),
        );
        if !result.refinement_complete {
            return Err(MeshError("refinement did not complete".into()));
        }
        if cdt.num_vertices() < n {
            return Err(MeshError("outline has coincident points".into()));
        }
        let excluded: std::collections::HashSet<_> =
            result.excluded_faces.iter().map(|f| f.index()).collect();
        let mut x: Vec<[f64; 2]> = cdt
            .vertices()
            .map(|v| [v.position().x, v.position().y])
            .collect();
        let vertices = x.len();
        let mut mid: HashMap<(usize, usize), usize> = HashMap::new();
        // boundary midside nodes first, at the outline's midpoints
        let mut boundary = Vec::with_capacity(n);
        for i in 0..n {
            let (a, b) = (i, (i + 1) % n);
            let id = x.len();
            x.push(outline.midpoints[i]);
            mid.insert((a.min(b), a.max(b)), id);
            boundary.push(([a, id, b], outline.sides[i]));
        }
        let mut tri = vec![];
        for f in cdt.inner_faces() {
            if excluded.contains(&f.fix().index()) {
                continue;
            }
            let v = f.vertices().map(|h| h.fix().index());
            let [a, b, c] = v;
            let mut m = |p: usize, q: usize, x: &mut Vec<[f64; 2]>| -> usize {
                *mid.entry((p.min(q), p.max(q))).or_insert_with(|| {
                    x.push([0.5 * (x[p][0] + x[q][0]), 0.5 * (x[p][1] + x[q][1])]);
                    x.len() - 1
                })
            };
            let (mab, mbc, mca) = (m(a, b, &mut x), m(b, c, &mut x), m(c, a, &mut x));
            tri.push([a, b, c, mab, mbc, mca]);
        }
        // an outline lying over itself (collinear stretches on the substrate) is not seen as a
        // crossing, and the faces it bounds come out as outer: its nodes would hold no element
        let mut used = vec![false; x.len()];
        for t in &tri {
            for &k in t {
                used[k] = true;
            }
        }
        if let Some(k) = (0..n).find(|&k| !used[k]) {
            let p = outline.points[k];
            return Err(MeshError(format!(
                "the boundary lies over itself near r = {:.3e} m, z = {:.3e} m: outline point {k} is in no triangle",
                p[0], p[1]
            )));
        }
        let mut mesh = Mesh {
            x,
            tri,
            boundary,
            vertices,
        };
        for (k, t) in mesh.tri.iter().enumerate() {
            if mesh.vertex_area(t) <= 0.0 {
                return Err(MeshError(format!("triangle {k} is not counter-clockwise")));
            }
        }
        mesh.straighten_inverted_boundary_elements()?;
        Ok(mesh)
    }

    /// A curved boundary edge on a thin element can fold the isoparametric map: such edges are
    /// made straight (their midside node moved to the chord midpoint). Fails if the element is
    /// still inverted.
    pub fn straighten_inverted_boundary_elements(&mut self) -> Result<usize, MeshError> {
        let mut moved = 0;
        for k in 0..self.tri.len() {
            let t = self.tri[k];
            if crate::fe::fem::quadrature(&crate::fe::flow::element_nodes(&self.x, &t)).is_ok() {
                continue;
            }
            for (m, a, b) in edges_with_midsides(&t) {
                if m >= self.vertices && self.boundary.iter().any(|(e, _)| e[1] == m) {
                    self.x[m] = [
                        0.5 * (self.x[a][0] + self.x[b][0]),
                        0.5 * (self.x[a][1] + self.x[b][1]),
                    ];
                    moved += 1;
                }
            }
            if let Err(q) = crate::fe::fem::quadrature(&crate::fe::flow::element_nodes(&self.x, &t))
            {
                return Err(MeshError(format!(
                    "element {k} inverted at r = {:.3e}, z = {:.3e}",
                    q.r, q.z
                )));
            }
        }
        Ok(moved)
    }

    /// Signed area of the straight triangle through the vertices of `t` (m²).
    pub fn vertex_area(&self, t: &[usize; 6]) -> f64 {
        let (a, b, c) = (self.x[t[0]], self.x[t[1]], self.x[t[2]]);
        0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]))
    }

    /// Nodes on the axis (r = 0 boundary edges).
    pub fn axis_nodes(&self) -> Vec<bool> {
        let mut on = vec![false; self.x.len()];
        for (e, side) in &self.boundary {
            if *side == Side::Axis {
                for &i in e {
                    on[i] = true;
                }
            }
        }
        on
    }

    /// The current boundary as an outline (points, midpoints, sides), counter-clockwise.
    pub fn outline(&self) -> Outline {
        Outline {
            points: self.boundary.iter().map(|(e, _)| self.x[e[0]]).collect(),
            midpoints: self.boundary.iter().map(|(e, _)| self.x[e[1]]).collect(),
            sides: self.boundary.iter().map(|(_, s)| *s).collect(),
        }
    }

    /// Minimum angle over the vertex triangles (degrees): the remeshing quality measure. (The
    /// largest cosine over all angles, one arccosine at the end.)
    pub fn min_angle_deg(&self) -> f64 {
        let mut max_cos = -1.0f64;
        for t in &self.tri {
            let p = [self.x[t[0]], self.x[t[1]], self.x[t[2]]];
            for k in 0..3 {
                let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
                let u = [b[0] - a[0], b[1] - a[1]];
                let v = [c[0] - a[0], c[1] - a[1]];
                let lengths = ((u[0] * u[0] + u[1] * u[1]) * (v[0] * v[0] + v[1] * v[1])).sqrt();
                max_cos = max_cos.max((u[0] * v[0] + u[1] * v[1]) / lengths);
            }
        }
        max_cos.clamp(-1.0, 1.0).acos().to_degrees()
    }

    /// Largest bulge of a boundary edge: the distance of its midside node from the chord's
    /// midpoint over the chord. A circular arc of the element size has ≈ h/(8R); a midside node
    /// that has run away along the surface (the contact line's, squeezed along the substrate)
    /// has several chords. Such an edge has no vertex angle to flag it.
    pub fn max_boundary_bulge(&self) -> f64 {
        let mut worst_sq = 0.0f64;
        for ([a, m, b], _) in &self.boundary {
            let (pa, pm, pb) = (self.x[*a], self.x[*m], self.x[*b]);
            let chord_sq = (pb[0] - pa[0]).powi(2) + (pb[1] - pa[1]).powi(2);
            let offset_sq =
                (pm[0] - 0.5 * (pa[0] + pb[0])).powi(2) + (pm[1] - 0.5 * (pa[1] + pb[1])).powi(2);
            worst_sq = worst_sq.max(offset_sq / chord_sq);
        }
        worst_sq.sqrt()
    }

    /// Shortest vertex-edge length (m).
    pub fn min_edge(&self) -> f64 {
        self.tri
            .iter()
            .map(|t| self.min_edge_sq_of(t))
            .fold(f64::INFINITY, f64::min)
            .sqrt()
    }

    /// The square of triangle `t`'s shortest vertex-to-vertex edge (m²).
    pub fn min_edge_sq_of(&self, t: &[usize; 6]) -> f64 {
        let mut h_sq = f64::INFINITY;
        for k in 0..3 {
            let (a, b) = (self.x[t[k]], self.x[t[(k + 1) % 3]]);
            h_sq = h_sq.min((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2));
        }
        h_sq
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn self_intersecting_outline_is_an_error_not_a_panic() {
        // a bow tie: (0,0) → (1,1) → (1,0) → (0,1) crosses itself
        let pts = vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        let mids = (0..4).map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % 4]);
            [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
        });
        let o = Outline {
            midpoints: mids.collect(),
            sides: vec![Side::Surface; 4],
            points: pts,
        };
        let e = Mesh::from_outline(&o, 0.2).unwrap_err();
        assert!(e.0.contains("intersects itself"), "{}", e.0);
    }

    /// The outline of a splat whose front folds back over the substrate: (0, 0) → (2, 0) →
    /// (1, 0), two stretches of z = 0 lying over each other, then up and back to the axis. The
    /// crossing test does not see collinear overlaps; the mesh would hold no triangle at the
    /// outline's points, and is refused naming where.
    #[test]
    fn an_outline_lying_over_itself_is_an_error() {
        let pts = vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.5, 1.0], [0.0, 1.0]];
        let n = pts.len();
        let mids = (0..n).map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
        });
        let o = Outline {
            midpoints: mids.collect(),
            sides: vec![Side::Surface; n],
            points: pts,
        };
        let e = Mesh::from_outline(&o, 0.2).unwrap_err();
        assert!(e.0.contains("lies over itself"), "{}", e.0);
    }

    #[test]
    fn sphere_mesh_is_valid_and_its_outline_encloses_the_sphere_volume() {
        let r = 10e-6;
        let o = Outline::sphere(r, 0.0, |_, _| 1e-6);
        let exact = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        // quadratic segments through points on the arc: error O(h^4)
        assert!(
            (o.revolved_volume() - exact).abs() < 1e-5 * exact,
            "{} vs {exact}",
            o.revolved_volume()
        );
        let m = Mesh::from_outline(&o, 1e-6).unwrap();
        assert!(m.min_angle_deg() > 20.0, "{}", m.min_angle_deg());
        assert!(m.tri.len() > 100);
    }

    #[test]
    fn circular_arc_edges_bulge_by_an_eighth_of_chord_over_radius() {
        // a chord c of a circle of radius R has its arc midpoint c²/(8R) off the chord's
        // midpoint (to O(c⁴/R³)): bulge/chord = c/(8R). The sphere's arc edges are ~1 µm on
        // R = 10 µm (1/80); the axis edges are straight (0)
        let r = 10e-6;
        let m = Mesh::from_outline(&Outline::sphere(r, 0.0, |_, _| 1e-6), 1e-6).unwrap();
        let mut longest = 0.0f64;
        for ([a, _, b], _) in &m.boundary {
            longest = longest.max((m.x[*b][0] - m.x[*a][0]).hypot(m.x[*b][1] - m.x[*a][1]));
        }
        let expected = longest / (8.0 * r);
        let bulge = m.max_boundary_bulge();
        assert!(
            (bulge - expected).abs() < 0.02 * expected,
            "{bulge} vs {expected}"
        );
    }
}
