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

use crate::fe::fem::shape;
use crate::fe::mesh::{Mesh, MeshError, Outline, Side};
use crate::numerics::InverseMap;
use crate::remesh::outline::signed_area;
use crate::remesh::outline::{
    close_pockets, detach_sheet, keep_volume, land_points_within, untangle, MAX_LOOP_AREA_FRACTION,
};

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
/// node-wise vectors with `stride` values per node; the nodes located by `inversion`.
pub fn transfer(
    old: &Mesh,
    new: &Mesh,
    fields: &[(&[f64], usize)],
    inversion: InverseMap,
) -> Vec<Vec<f64>> {
    transfer_at(old, &locate_points(old, &new.x, inversion), fields)
}

/// `transfer` at points already located in `old` (`locate_points`).
pub fn transfer_at(
    old: &Mesh,
    located: &[(usize, f64, f64)],
    fields: &[(&[f64], usize)],
) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = fields
        .iter()
        .map(|(_, s)| vec![0.0; located.len() * s])
        .collect();
    for (i, &(t, xi, eta)) in located.iter().enumerate() {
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
    inversion: InverseMap,
    origin: [f64; 2],
    cell: f64,
    dims: [usize; 2],
    buckets: Vec<Vec<usize>>,
    /// Bounding box (low, high corner) of each element.
    boxes: Vec<([f64; 2], [f64; 2])>,
}

impl Locator {
    fn new(mesh: &Mesh, inversion: InverseMap) -> Locator {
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
            inversion,
            origin: lo,
            cell,
            dims,
            buckets,
            boxes,
        }
    }

    /// Element and reference coordinates of the point; just outside the mesh, the nearest
    /// element's coordinates extended; farther out, clamped into the triangle. Under
    /// `InverseMap::Converged` a candidate holds the point only where its map's inversion
    /// converged onto it (`inverse_map`).
    fn locate(&self, mesh: &Mesh, p: [f64; 2]) -> (usize, f64, f64) {
        let i = (((p[0] - self.origin[0]) / self.cell).max(0.0) as usize).min(self.dims[0] - 1);
        let j = (((p[1] - self.origin[1]) / self.cell).max(0.0) as usize).min(self.dims[1] - 1);
        let mut best = (usize::MAX, f64::MIN, 0.0, 0.0);
        for radius in 0..self.dims[0].max(self.dims[1]) {
            let (ia, ib) = (i.saturating_sub(radius), (i + radius).min(self.dims[0] - 1));
            let (ja, jb) = (j.saturating_sub(radius), (j + radius).min(self.dims[1] - 1));
            for ii in ia..=ib {
                for jj in ja..=jb {
                    // the cells inside the ring were scanned at a smaller radius: none of
                    // their elements held the point, and `best` has seen them all
                    let inner = radius > 0 && ii.abs_diff(i) < radius && jj.abs_diff(j) < radius;
                    if inner {
                        continue;
                    }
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
                        let (xi, eta, converged) = inverse_map(mesh, t, p, self.inversion);
                        let inside = (1.0 - xi - eta).min(xi).min(eta);
                        if inside > best.1 {
                            best = (t, inside, xi, eta);
                        }
                        if converged && inside >= -1e-9 {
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

/// Newton iterations of `inverse_map` at most: from the straight triangle's coordinates the
/// iteration converges quadratically on a moderately curved element, in 3-5 iterations.
pub const INVERSE_MAP_ITERATIONS: usize = 12;

/// The miss |x(ξ, η) − p| over the element's size below which `inverse_map` has converged:
/// well above the round-off of coordinates ~10⁻⁵ m on elements down to ~10⁻⁸ m (10⁻¹³).
pub const INVERSE_MAP_TOLERANCE: f64 = 1e-10;

/// Reference coordinates of `p` in element `t` and whether they are converged: Newton on the
/// isoparametric map from the straight triangle's coordinates. `InverseMap::FourIterations`:
/// four iterations, counted converged. `InverseMap::Converged`: until the mapped point misses
/// `p` by less than `INVERSE_MAP_TOLERANCE` of the element's size, at most
/// `INVERSE_MAP_ITERATIONS` times; unconverged (a point far outside a curved element, where
/// the map folds), the last iterate names coordinates that map elsewhere, and `locate` takes
/// them for the nearest element only, never for one holding the point.
fn inverse_map(mesh: &Mesh, t: usize, p: [f64; 2], inversion: InverseMap) -> (f64, f64, bool) {
    let strict = inversion == InverseMap::Converged;
    let iterations = if strict { INVERSE_MAP_ITERATIONS } else { 4 };
    let tri = &mesh.tri[t];
    let x: [[f64; 2]; 6] = std::array::from_fn(|k| mesh.x[tri[k]]);
    let (a, b, c) = (x[0], x[1], x[2]);
    // the convergence test's scale, the longest straight edge (not needed for four iterations,
    // which take ~1.3 M inversions a run)
    // (squared: a miss is compared with the tolerance in squares, without a root per iterate)
    let size_sq = if strict {
        [(a, b), (b, c), (c, a)]
            .iter()
            .map(|(u, w)| (w[0] - u[0]).powi(2) + (w[1] - u[1]).powi(2))
            .fold(0.0, f64::max)
    } else {
        0.0
    };
    let tolerance_sq = INVERSE_MAP_TOLERANCE * INVERSE_MAP_TOLERANCE * size_sq;
    let det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    let mut xi = ((p[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (p[1] - a[1])) / det;
    let mut eta = ((b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1])) / det;
    for _ in 0..iterations {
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
        if strict && f[0] * f[0] + f[1] * f[1] <= tolerance_sq {
            return (xi, eta, true);
        }
        let dj = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if dj.abs() < 1e-300 {
            break;
        }
        xi -= (j[1][1] * f[0] - j[0][1] * f[1]) / dj;
        eta -= (-j[1][0] * f[0] + j[0][0] * f[1]) / dj;
    }
    (xi, eta, !strict)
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
    /// The volume the offset would have restored (m³) when it was left out (the offset
    /// outline crossed itself where the outline before it did not): the next remesh restores
    /// it. None when the offset was made.
    pub offset_skipped_m3: Option<f64>,
}

/// How close to the substrate a regenerated outline joins it: gas pockets under the splat
/// lower than `pocket_height_m` are closed. Under `ContactLine::Floored`, `capture_gap_m` is
/// the contact capture gap: free points at the contact line nearer than it are landed, and
/// the volume offset keeps points and edges above the substrate; None under `Pinned`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Joining {
    pub pocket_height_m: f64,
    pub capture_gap_m: Option<f64>,
}

/// Regenerates `mesh` with target size `h` and boundary spacing `size`. With `detach` =
/// (thickness, length) a free sheet is cut off first (`detach_sheet`); gas pockets under the
/// splat lower than `pocket_height_m` are closed (`close_pockets`), and, given a capture gap,
/// the free points at the contact line within it are landed (`land_points_within`); the
/// outline then encloses `volume_m3` less what was cut off (`keep_volume`).
pub fn regenerate(
    mesh: &Mesh,
    is_corner: &dyn Fn(usize) -> bool,
    size: &dyn Fn(f64, f64) -> f64,
    h: f64,
    volume_m3: f64,
    substrate: Joining,
    detach: Option<(f64, f64)>,
) -> Result<(Mesh, Regenerated), MeshError> {
    let Joining {
        pocket_height_m,
        capture_gap_m,
    } = substrate;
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
        if let Some(gap_m) = capture_gap_m {
            land_points_within(&mut outline, gap_m);
        }
        if untangled {
            let section = signed_area(&outline.points).abs();
            let v_tangled = outline.revolved_volume();
            done.loops_cut = untangle(&mut outline, MAX_LOOP_AREA_FRACTION * section)?.0;
            done.loop_volume_m3 = (v_tangled - outline.revolved_volume()).abs();
        }
        // the last attempt keeps the outline before its offset, should the offset (nanometres
        // along the normals) make it cross itself: a lamella's underside folded within a
        // nanometre of its own top at the contact line
        let unoffset = untangled.then(|| outline.clone());
        keep_volume(
            &mut outline,
            volume_m3 - done.detached_m3,
            capture_gap_m.is_some(),
        );
        match Mesh::from_outline(&outline, h) {
            Ok(m) => return Ok((m, done)),
            Err(e) if e.0.contains("intersects itself") && untangled => {
                let before = unoffset.expect("kept on the last attempt");
                let Ok(m) = Mesh::from_outline(&before, h) else {
                    return Err(e);
                };
                done.offset_skipped_m3 =
                    Some((volume_m3 - done.detached_m3 - before.revolved_volume()).abs());
                return Ok((m, done));
            }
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

/// L² projection of nodal fields of `old` onto the P2 space of `new`:
/// `M_new u = ∫ N_new u_old dV`, the old field evaluated at the new quadrature points. It
/// conserves ∫ u dV (momentum, for the velocity) and cannot increase ∫ u² dV (kinetic energy):
/// the projection onto a subspace is a contraction, unlike nodal interpolation, which injects
/// energy where the old field is steep. The quadrature points are located by `inversion`.
pub fn project(
    old: &Mesh,
    new: &Mesh,
    fields: &[(&[f64], usize)],
    inversion: InverseMap,
) -> Result<Vec<Vec<f64>>, String> {
    use crate::fe::fem::quadrature;
    use crate::fe::flow::element_nodes;
    use crate::fe::linsys::{Assembler, CholeskySolver, DofMap};
    let locator = Locator::new(old, inversion);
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
    // one factorisation of the mass matrix, every column solved with it
    let mut solver = CholeskySolver::default();
    let mut out: Vec<Vec<f64>> = fields.iter().map(|(_, s)| vec![0.0; n * s]).collect();
    let mut col = 0;
    for (f, (_, stride)) in fields.iter().enumerate() {
        for c in 0..*stride {
            asm.rhs
                .iter_mut()
                .enumerate()
                .for_each(|(i, r)| *r = rhs[col][i]);
            let sol = if col == 0 {
                solver.solve(&asm)
            } else {
                solver.solve_again(&asm.rhs)
            }
            .map_err(|e| e.0)?;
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
pub fn transfer_nearest(old: &Mesh, new: &Mesh, field: &[f64], inversion: InverseMap) -> Vec<f64> {
    transfer_nearest_at(old, &locate_points(old, &new.x, inversion), field)
}

/// `transfer_nearest` at points already located in `old` (`locate_points`).
pub fn transfer_nearest_at(old: &Mesh, located: &[(usize, f64, f64)], field: &[f64]) -> Vec<f64> {
    located
        .iter()
        .map(|&(t, xi, eta)| {
            let (n, _) = crate::fe::fem::shape(xi, eta);
            let k = (0..6).max_by(|&a, &b| n[a].total_cmp(&n[b])).unwrap_or(0);
            field[old.tri[t][k]]
        })
        .collect()
}

/// Element and reference coordinates (ξ, η) of each point in the old mesh (`Locator::locate`
/// under `inversion`).
pub fn locate_points(
    old: &Mesh,
    points: &[[f64; 2]],
    inversion: InverseMap,
) -> Vec<(usize, f64, f64)> {
    let locator = Locator::new(old, inversion);
    points.iter().map(|p| locator.locate(old, *p)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::mesh::Outline;

    /// The reference sphere (d = 20 µm at d/12) with its nodes moved by a smooth shear that
    /// bows every edge, as a Lagrangian step between two remeshes does.
    fn sheared_sphere() -> Mesh {
        let d = 20e-6;
        let mut mesh =
            Mesh::from_outline(&Outline::sphere(0.5 * d, 0.0, |_, _| d / 12.0), d / 12.0).unwrap();
        for p in &mut mesh.x {
            let (r, z) = (p[0] / d, p[1] / d);
            p[0] = d * r * (1.0 + 0.45 * (2.0 * std::f64::consts::PI * z).sin());
            p[1] = d * (z + 1.2 * r * r * (std::f64::consts::PI * z).sin());
        }
        mesh
    }

    /// Every point of the mesh is given an element and coordinates that its map sends to the
    /// point, to the inversion's tolerance: the images of a lattice of reference points in
    /// every element of the sheared sphere (no element folded) are located back onto
    /// themselves. A Newton iteration stopped unconverged on a neighbour's map gave points
    /// coordinates that map up to 2.4 element sizes away in the Table III n = 1 runs.
    #[test]
    fn a_point_of_the_mesh_is_located_where_its_element_maps_it() {
        let mesh = sheared_sphere();
        let locator = Locator::new(&mesh, InverseMap::Converged);
        let map = |t: usize, xi: f64, eta: f64| -> [f64; 2] {
            let (n, _) = shape(xi, eta);
            std::array::from_fn(|c| (0..6).map(|k| n[k] * mesh.x[mesh.tri[t][k]][c]).sum())
        };
        let lattice = 6;
        for t in 0..mesh.tri.len() {
            let x = crate::fe::flow::element_nodes(&mesh.x, &mesh.tri[t]);
            assert!(crate::fe::fem::quadrature(&x).is_ok(), "element {t} folded");
            let size = mesh.min_edge_sq_of(&mesh.tri[t]).sqrt();
            for a in 0..=lattice {
                for b in 0..=lattice - a {
                    let p = map(t, a as f64 / lattice as f64, b as f64 / lattice as f64);
                    let (u, xi, eta) = locator.locate(&mesh, p);
                    let q = map(u, xi, eta);
                    let miss = (q[0] - p[0]).hypot(q[1] - p[1]);
                    // the inversion's tolerance, 1e-10 of the element's size, and the clamp
                    // of coordinates within 1e-9 of an edge
                    assert!(
                        miss < 1e-8 * size,
                        "{p:?} of element {t}: miss {miss:e} m in {u}"
                    );
                }
            }
        }
    }

    /// A block [0, 1]² with a slit 0.02 wide cut in from its outer side at z = 0.5 (straight
    /// edges; the side on r = 0 the axis, the others surface, z = 0 the substrate), meshed at
    /// 0.05.
    fn slit_block() -> Mesh {
        let points = vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 0.49],
            [0.3, 0.49],
            [0.3, 0.51],
            [1.0, 0.51],
            [1.0, 1.0],
            [0.0, 1.0],
        ];
        let n = points.len();
        let outline = Outline::polygon(points, |i| {
            if i == n - 1 {
                Side::Axis
            } else {
                Side::Surface
            }
        });
        Mesh::from_outline(&outline, 0.05).unwrap()
    }

    /// The last attempt's fallback: a target volume 10 % above the block's asks for a normal
    /// offset (δ = ΔV / ∮ 2πr ds ≈ 0.02) wider than the slit's half-width (0.01), so the offset
    /// outline's faces across the slit cross; `regenerate` then meshes the outline before the
    /// offset and reports the volume it did not restore. The same block at its own volume is
    /// offset as usual and reports nothing skipped.
    #[test]
    fn an_offset_that_crosses_the_outline_is_left_out_and_its_volume_reported() {
        let mesh = slit_block();
        let v = crate::droplet::volume(&mesh);
        let corner_at =
            |p: [f64; 2]| [0.0, 0.3, 1.0].contains(&p[0]) && [0.0, 0.49, 0.51, 1.0].contains(&p[1]);
        let is_corner = |k: usize| corner_at(mesh.x[k]);
        let size = |_: f64, _: f64| 0.05;
        let (kept, done) =
            regenerate(&mesh, &is_corner, &size, 0.05, v, Joining::default(), None).unwrap();
        assert_eq!(done.offset_skipped_m3, None);
        assert!((crate::droplet::volume(&kept) / v - 1.0).abs() < 1e-9);
        let target = 1.1 * v;
        let (fallback, done) = regenerate(
            &mesh,
            &is_corner,
            &size,
            0.05,
            target,
            Joining::default(),
            None,
        )
        .unwrap();
        let skipped = done.offset_skipped_m3.expect("the offset crosses the slit");
        let meshed = crate::droplet::volume(&fallback);
        // what was skipped is what the mesh lacks of the target (to the resampling of the
        // straight outline: round-off), about a tenth of the block
        assert!(
            (meshed + skipped - target).abs() < 1e-9 * target,
            "{meshed} + {skipped} against {target}"
        );
        assert!((skipped / v - 0.1).abs() < 0.01, "{skipped} of {v}");
    }
}
