//! Remeshing: regenerate the mesh from the current boundary and carry the fields over.
//!
//! 1. The boundary is split into chains at its corners (the poles on the axis and the contact
//!    line, where the free surface leaves the substrate). Each chain is resampled by arc length
//!    on the old quadratic edges (so the boundary curve, hence the volume, is kept to the order
//!    of the quadratic interpolation), at the spacing of the size field. The free-surface
//!    points are then offset along the normal by δ = ΔV/A_free so that the enclosed volume is
//!    the old one to 1e-13 (`keep_volume`; without it the ~1e-6 per remesh added up to 0.5 %
//!    over the hundreds of remeshes of an impact).
//! 2. The interior is triangulated again (`Mesh::from_outline`).
//! 3. Fields are carried by L² projection (`project`, the default) or nodal interpolation
//!    (eq. (35), `transfer`): each new point is located in an old element (bucket grid, inverse
//!    isoparametric map by Newton iteration) and the old P2 interpolant evaluated there.

use crate::fem::shape;
use crate::mesh::{Mesh, MeshError, Outline, Side};

/// Point and arc-length derivative on a quadratic edge at ξ ∈ [−1, 1].
fn edge_point(x: &[[f64; 2]; 3], xi: f64) -> ([f64; 2], f64) {
    let n = [0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)];
    let dn = [xi - 0.5, -2.0 * xi, xi + 0.5];
    let mut p = [0.0; 2];
    let mut d = [0.0; 2];
    for k in 0..3 {
        for c in 0..2 {
            p[c] += n[k] * x[k][c];
            d[c] += dn[k] * x[k][c];
        }
    }
    (p, d[0].hypot(d[1]))
}

/// A chain of consecutive boundary edges, sampled finely for arc-length lookup.
struct Chain {
    samples: Vec<([f64; 2], f64)>, // (point, arc length from the chain start)
    /// (edge, ξ) of each sample: points are evaluated on the quadratic edge itself.
    params: Vec<(usize, f64)>,
    edges: Vec<[[f64; 2]; 3]>,
    side: Side,
}

impl Chain {
    fn new(edges: &[[[f64; 2]; 3]], side: Side) -> Chain {
        let mut samples = vec![(edges[0][0], 0.0)];
        let mut params = vec![(0, -1.0)];
        let mut s = 0.0;
        const SUB: usize = 32;
        for (j, e) in edges.iter().enumerate() {
            let mut prev = e[0];
            for k in 1..=SUB {
                let xi = -1.0 + 2.0 * k as f64 / SUB as f64;
                let (p, _) = edge_point(e, xi);
                s += (p[0] - prev[0]).hypot(p[1] - prev[1]);
                samples.push((p, s));
                params.push((j, xi));
                prev = p;
            }
        }
        Chain {
            samples,
            params,
            edges: edges.to_vec(),
            side,
        }
    }

    fn length(&self) -> f64 {
        self.samples.last().unwrap().1
    }

    /// The point at arc length s, on the quadratic edge (ξ interpolated between samples).
    fn at(&self, s: f64) -> [f64; 2] {
        let i = self
            .samples
            .partition_point(|(_, si)| *si < s)
            .clamp(1, self.samples.len() - 1);
        let (sa, sb) = (self.samples[i - 1].1, self.samples[i].1);
        let w = if sb > sa {
            ((s - sa) / (sb - sa)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (edge, xi_b) = self.params[i];
        let xi_a = if self.params[i - 1].0 == edge {
            self.params[i - 1].1
        } else {
            -1.0
        };
        edge_point(&self.edges[edge], xi_a + w * (xi_b - xi_a)).0
    }
}

/// New outline from the mesh boundary with spacing `size(r, z)`; `is_corner(node)` marks the
/// boundary nodes that must be kept (chain ends).
pub fn resample_outline(
    mesh: &Mesh,
    is_corner: &dyn Fn(usize) -> bool,
    size: &dyn Fn(f64, f64) -> f64,
) -> Outline {
    let b = &mesh.boundary;
    let n = b.len();
    // start the traversal at a corner
    let start = (0..n)
        .find(|&k| is_corner(b[k].0[0]) || b[k].1 != b[(k + n - 1) % n].1)
        .unwrap_or(0);
    let mut out = Outline {
        points: vec![],
        midpoints: vec![],
        sides: vec![],
    };
    let mut k = 0;
    while k < n {
        let mut edges = vec![];
        let side = b[(start + k) % n].1;
        loop {
            let (e, s) = b[(start + k) % n];
            edges.push([mesh.x[e[0]], mesh.x[e[1]], mesh.x[e[2]]]);
            k += 1;
            let next = b[(start + k) % n];
            if k >= n || is_corner(next.0[0]) || next.1 != s {
                break;
            }
        }
        let chain = Chain::new(&edges, side);
        let len = chain.length();
        // spacing from the size field at the chain's points, at least two segments per chain
        let mut stations = vec![0.0];
        while *stations.last().unwrap() < len {
            let s = *stations.last().unwrap();
            let p = chain.at(s);
            stations.push(s + size(p[0], p[1]).max(1e-3 * len));
        }
        let m = (stations.len() - 1).max(1);
        for j in 0..m {
            let s0 = len * j as f64 / m as f64;
            let s1 = len * (j as f64 + 0.5) / m as f64;
            let mut p = chain.at(s0);
            let mut q = chain.at(s1);
            if side == Side::Axis {
                p[0] = 0.0;
                q[0] = 0.0;
            }
            // the substrate is impenetrable: a quadratic edge bulging below z = 0 near the
            // contact line must not put resampled points under it
            p[1] = p[1].max(0.0);
            q[1] = q[1].max(0.0);
            out.points.push(p);
            out.midpoints.push(q);
            out.sides.push(chain.side);
        }
    }
    out
}

/// Interpolates nodal fields of `old` at the nodes of `new` (eq. (35)). `fields` is a list of
/// node-wise vectors with `stride` values per node.
pub fn transfer(old: &Mesh, new: &Mesh, fields: &[(&[f64], usize)]) -> Vec<Vec<f64>> {
    let locator = Locator::new(old);
    let mut out: Vec<Vec<f64>> = fields
        .iter()
        .map(|(_, s)| vec![0.0; new.x.len() * s])
        .collect();
    for (i, p) in new.x.iter().enumerate() {
        let (t, xi, eta) = locator.locate(old, *p);
        let (n, _) = shape(xi, eta);
        let tri = &old.tri[t];
        for (f, (values, stride)) in fields.iter().enumerate() {
            for c in 0..*stride {
                out[f][i * stride + c] = (0..6).map(|a| n[a] * values[tri[a] * stride + c]).sum();
            }
        }
    }
    out
}

/// Bucket grid over the old triangles for point location.
struct Locator {
    origin: [f64; 2],
    cell: f64,
    dims: [usize; 2],
    buckets: Vec<Vec<usize>>,
    /// Bounding box (low, high corner) of each element.
    boxes: Vec<([f64; 2], [f64; 2])>,
}

impl Locator {
    fn new(mesh: &Mesh) -> Locator {
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        for p in &mesh.x {
            for c in 0..2 {
                lo[c] = lo[c].min(p[c]);
                hi[c] = hi[c].max(p[c]);
            }
        }
        // cells of about twice the mean element size (not a fraction of the bounding box, which
        // for a thin splat puts hundreds of elements in each cell)
        let area: f64 = mesh
            .tri
            .iter()
            .map(|t| {
                let (a, b, c) = (mesh.x[t[0]], mesh.x[t[1]], mesh.x[t[2]]);
                0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs()
            })
            .sum();
        let cell = (2.0 * (area / mesh.tri.len().max(1) as f64).sqrt())
            .max((hi[0] - lo[0]).max(hi[1] - lo[1]) / 4096.0)
            .max(1e-300);
        let dims = [
            ((hi[0] - lo[0]) / cell) as usize + 1,
            ((hi[1] - lo[1]) / cell) as usize + 1,
        ];
        let mut buckets = vec![vec![]; dims[0] * dims[1]];
        let mut boxes = Vec::with_capacity(mesh.tri.len());
        for (t, tri) in mesh.tri.iter().enumerate() {
            let (mut a, mut b) = ([f64::MAX; 2], [f64::MIN; 2]);
            for &k in tri {
                for c in 0..2 {
                    a[c] = a[c].min(mesh.x[k][c]);
                    b[c] = b[c].max(mesh.x[k][c]);
                }
            }
            boxes.push((a, b));
            let i0 = ((a[0] - lo[0]) / cell) as usize;
            let i1 = (((b[0] - lo[0]) / cell) as usize).min(dims[0] - 1);
            let j0 = ((a[1] - lo[1]) / cell) as usize;
            let j1 = (((b[1] - lo[1]) / cell) as usize).min(dims[1] - 1);
            for i in i0..=i1 {
                for j in j0..=j1 {
                    buckets[i * dims[1] + j].push(t);
                }
            }
        }
        Locator {
            origin: lo,
            cell,
            dims,
            buckets,
            boxes,
        }
    }

    /// Element and reference coordinates of the point; just outside the mesh, the nearest
    /// element's coordinates extended; farther out, clamped into the triangle.
    fn locate(&self, mesh: &Mesh, p: [f64; 2]) -> (usize, f64, f64) {
        let i = (((p[0] - self.origin[0]) / self.cell).max(0.0) as usize).min(self.dims[0] - 1);
        let j = (((p[1] - self.origin[1]) / self.cell).max(0.0) as usize).min(self.dims[1] - 1);
        let mut best = (usize::MAX, f64::MIN, 0.0, 0.0);
        for radius in 0..self.dims[0].max(self.dims[1]) {
            let (ia, ib) = (i.saturating_sub(radius), (i + radius).min(self.dims[0] - 1));
            let (ja, jb) = (j.saturating_sub(radius), (j + radius).min(self.dims[1] - 1));
            for ii in ia..=ib {
                for jj in ja..=jb {
                    for &t in &self.buckets[ii * self.dims[1] + jj] {
                        // a point outside the element's box (widened by a tenth) cannot be
                        // inside it; skip the Newton inversion unless no candidate exists yet
                        let (lo, hi) = self.boxes[t];
                        let margin = 0.1 * (hi[0] - lo[0]).max(hi[1] - lo[1]);
                        let outside_box = p[0] < lo[0] - margin
                            || p[0] > hi[0] + margin
                            || p[1] < lo[1] - margin
                            || p[1] > hi[1] + margin;
                        if outside_box && best.0 != usize::MAX {
                            continue;
                        }
                        let (xi, eta) = inverse_map(mesh, t, p);
                        let inside = (1.0 - xi - eta).min(xi).min(eta);
                        if inside > best.1 {
                            best = (t, inside, xi, eta);
                        }
                        if inside >= -1e-9 {
                            return (t, xi.max(0.0), eta.max(0.0));
                        }
                    }
                }
            }
            if best.1 >= -1e-9 {
                break;
            }
            if radius > 2 && best.0 != usize::MAX {
                break;
            }
        }
        let (t, inside, mut xi, mut eta) = best;
        // just outside (the volume-keeping offset of the new boundary, nanometres): the
        // element's polynomial extended; farther out, clamped into the reference triangle
        if inside >= -0.05 {
            return (t, xi, eta);
        }
        xi = xi.max(0.0);
        eta = eta.max(0.0);
        let s = xi + eta;
        if s > 1.0 {
            xi /= s;
            eta /= s;
        }
        (t, xi, eta)
    }
}

/// Reference coordinates of `p` in element `t` (Newton on the isoparametric map, from the
/// straight-triangle guess).
fn inverse_map(mesh: &Mesh, t: usize, p: [f64; 2]) -> (f64, f64) {
    let tri = &mesh.tri[t];
    let x: [[f64; 2]; 6] = std::array::from_fn(|k| mesh.x[tri[k]]);
    let (a, b, c) = (x[0], x[1], x[2]);
    let det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    let mut xi = ((p[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (p[1] - a[1])) / det;
    let mut eta = ((b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1])) / det;
    for _ in 0..4 {
        let (n, dn) = shape(xi, eta);
        let mut f = [-p[0], -p[1]];
        let mut j = [[0.0; 2]; 2];
        for k in 0..6 {
            for d in 0..2 {
                f[d] += n[k] * x[k][d];
                j[d][0] += x[k][d] * dn[k][0];
                j[d][1] += x[k][d] * dn[k][1];
            }
        }
        let dj = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if dj.abs() < 1e-300 {
            break;
        }
        xi -= (j[1][1] * f[0] - j[0][1] * f[1]) / dj;
        eta -= (-j[1][0] * f[0] + j[0][0] * f[1]) / dj;
    }
    (xi, eta)
}

/// What `regenerate` did besides meshing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Regenerated {
    pub pockets_closed: usize,
    /// Loops cut off a self-crossing outline (`untangle`) and the revolved volume they held
    /// (m³; `keep_volume` restores it over the free surface).
    pub loops_cut: usize,
    pub loop_volume_m3: f64,
    /// Revolved volume of the sheet cut off (m³), 0 if none.
    pub detached_m3: f64,
}

/// Regenerates `mesh` with target size `h` and boundary spacing `size`. With `detach` =
/// (thickness, length) a free sheet is cut off first (`detach_sheet`); gas pockets under the
/// splat lower than `pocket_height_m` are closed (`close_pockets`); the outline then encloses
/// `volume_m3` less what was cut off.
pub fn regenerate(
    mesh: &Mesh,
    is_corner: &dyn Fn(usize) -> bool,
    size: &dyn Fn(f64, f64) -> f64,
    h: f64,
    volume_m3: f64,
    pocket_height_m: f64,
    detach: Option<(f64, f64)>,
) -> Result<(Mesh, Regenerated), MeshError> {
    // a resampled outline whose straight segments cross (a film thinner than the spacing, its
    // surface curving down to the substrate at the contact line) is resampled at half the
    // spacing, up to `OUTLINE_RETRIES` times, before the remesh fails
    // when that does not remove the crossing, the outline at the first spacing is untangled
    let mut refine = 1.0;
    let mut untangled = false;
    loop {
        let finer = |r: f64, z: f64| refine * size(r, z);
        let mut outline = resample_outline(mesh, is_corner, &finer);
        let mut done = Regenerated::default();
        if let Some((thickness, length)) = detach {
            let v_mesh = outline.revolved_volume();
            let cut = detach_sheet(&mut outline, thickness, length);
            // the cut's share of the target: the same fraction of it as of the current outline
            done.detached_m3 = cut / v_mesh * volume_m3;
        }
        done.pockets_closed = close_pockets(&mut outline, pocket_height_m);
        if untangled {
            let section = signed_area(&outline.points).abs();
            let v_tangled = outline.revolved_volume();
            done.loops_cut = untangle(&mut outline, MAX_LOOP_AREA_FRACTION * section)?.0;
            done.loop_volume_m3 = (v_tangled - outline.revolved_volume()).abs();
        }
        keep_volume(&mut outline, volume_m3 - done.detached_m3);
        match Mesh::from_outline(&outline, h) {
            Ok(m) => return Ok((m, done)),
            Err(e) if e.0.contains("intersects itself") && !untangled => {
                if refine > 0.5f64.powi(OUTLINE_RETRIES) {
                    refine *= 0.5;
                } else {
                    refine = 1.0;
                    untangled = true;
                }
            }
            Err(e) => return Err(e),
        }
    }
}

/// Times a self-intersecting resampled outline is resampled at half the spacing before its
/// loops are cut (`untangle`). The Table IV study (`data/studies/impact-table4.csv`) ran with it; it did not
/// remove the crossing of the six stiff-particle runs that failed there (the squeezed film at the
/// contact line, whose old outline may itself cross); whether it rescued any other run is not
/// recorded.
pub const OUTLINE_RETRIES: i32 = 2;

/// Largest section area (r-z plane) of a loop `untangle` cuts off a self-crossing outline, as
/// a fraction of the outline's section area. The loops seen in the Table IV study are folds of
/// the squeezed film at the contact line, a few 10⁻⁵ of the section; a crossing that would cut
/// off more (a rim folding back onto the splat) is a change of the splat's shape, not a
/// resampling artefact, and stops the run (exit 3, last good state).
pub const MAX_LOOP_AREA_FRACTION: f64 = 1e-3;

/// Signed area of the polygon `pts` (counter-clockwise positive).
fn signed_area(pts: &[[f64; 2]]) -> f64 {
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
            return Err(MeshError(format!(
                "the boundary intersects itself near r = {:.3e} m, z = {:.3e} m: the loop there holds {:.2e} m² of section{} (at most {:.2e} m² is cut off)",
                x[0], x[1], cut_area, if cut_sides.contains(&Side::Axis) { " and part of the axis" } else { "" }, max_loop_area_m2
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
/// `thickness_m` over more than `min_length_m` of outline (`solver::detect_sheet` with free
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
/// element size, so the boundary shape is unchanged to that order.
pub fn keep_volume(outline: &mut Outline, target_m3: f64) {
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
                p[1] += delta * nv[1];
            }
            if free_segment(i) {
                let nv = normal(old[i], old[(i + 1) % n]);
                let m = &mut outline.midpoints[i];
                m[0] += delta * nv[0];
                m[1] += delta * nv[1];
            }
        }
    }
}

/// L² projection of nodal fields of `old` onto the P2 space of `new`:
/// `M_new u = ∫ N_new u_old dV`, the old field evaluated at the new quadrature points. It
/// conserves ∫ u dV (momentum, for the velocity) and cannot increase ∫ u² dV (kinetic energy):
/// the projection onto a subspace is a contraction, unlike nodal interpolation, which injects
/// energy where the old field is steep.
pub fn project(
    old: &Mesh,
    new: &Mesh,
    fields: &[(&[f64], usize)],
) -> Result<Vec<Vec<f64>>, String> {
    use crate::fem::quadrature;
    use crate::flow::element_nodes;
    use crate::linsys::{Assembler, CholeskySolver, DofMap};
    let locator = Locator::new(old);
    let n = new.x.len();
    // scalar mass matrix in the r slot of a DofMap with the z components fixed
    let map = DofMap::new(n, |_, c| if c == 1 { Some(0.0) } else { None });
    let mut asm = Assembler::new(&map, new.tri.len() * 78);
    let columns: usize = fields.iter().map(|(_, s)| s).sum();
    let mut rhs = vec![vec![0.0; n]; columns];
    for t in &new.tri {
        let qp = quadrature(&element_nodes(&new.x, t)).map_err(|q| q.to_string())?;
        let mut ke = [[0.0; 12]; 12];
        for q in &qp {
            let (e, xi, eta) = locator.locate(old, [q.r, q.z]);
            let (no, _) = shape(xi, eta);
            let tri_old = &old.tri[e];
            let mut col = 0;
            for (values, stride) in fields {
                for c in 0..*stride {
                    let u: f64 = (0..6)
                        .map(|a| no[a] * values[tri_old[a] * stride + c])
                        .sum();
                    for a in 0..6 {
                        rhs[col][t[a]] += q.n[a] * u * q.dv;
                    }
                    col += 1;
                }
            }
            for a in 0..6 {
                for b in 0..6 {
                    ke[2 * a][2 * b] += q.n[a] * q.n[b] * q.dv;
                }
            }
        }
        asm.add_element(t, &ke, &[0.0; 12]);
    }
    let mut solver = CholeskySolver::default();
    let mut out: Vec<Vec<f64>> = fields.iter().map(|(_, s)| vec![0.0; n * s]).collect();
    let mut col = 0;
    for (f, (_, stride)) in fields.iter().enumerate() {
        for c in 0..*stride {
            asm.rhs
                .iter_mut()
                .enumerate()
                .for_each(|(i, r)| *r = rhs[col][i]);
            let sol = solver.solve(&asm, 0).map_err(|e| e.0)?;
            for i in 0..n {
                out[f][i * stride + c] = sol[map.index[i][0].unwrap()];
            }
            col += 1;
        }
    }
    Ok(out)
}

/// A nodal field of `old` at the nodes of `new`, each taking the value of the node of its old
/// element nearest in reference coordinates (no mixing: for markers and event times, which
/// interpolation would blur or, where undefined (NaN), spread).
pub fn transfer_nearest(old: &Mesh, new: &Mesh, field: &[f64]) -> Vec<f64> {
    locate_points(old, &new.x)
        .into_iter()
        .map(|(t, xi, eta)| {
            let (n, _) = crate::fem::shape(xi, eta);
            let k = (0..6).max_by(|&a, &b| n[a].total_cmp(&n[b])).unwrap_or(0);
            field[old.tri[t][k]]
        })
        .collect()
}

/// Element and reference coordinates (ξ, η) of each point in the old mesh.
pub fn locate_points(old: &Mesh, points: &[[f64; 2]]) -> Vec<(usize, f64, f64)> {
    let locator = Locator::new(old);
    points.iter().map(|p| locator.locate(old, *p)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outline_of(points: Vec<[f64; 2]>) -> Outline {
        let n = points.len();
        Outline {
            midpoints: (0..n)
                .map(|i| {
                    let (a, b) = (points[i], points[(i + 1) % n]);
                    [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
                })
                .collect(),
            sides: vec![Side::Surface; n],
            points,
        }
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
        // a bow tie: either half is half the figure, far above the limit
        let mut o = outline_of(vec![
            [0.0, 0.0],
            [1.0, 1.0],
            [1.0, 0.0],
            [0.0, 1.0],
            [0.0, 0.6],
            [0.0, 0.3],
        ]);
        let e = untangle(&mut o, 0.01).unwrap_err();
        assert!(
            e.0.contains("intersects itself near r = 5.000e-1"),
            "{}",
            e.0
        );
        assert!(e.0.contains("at most 1.00e-2"), "{}", e.0);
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
}
