//! VTK output of impact frames: XML UnstructuredGrid (`.vtu`, ZLib-compressed inline data) per
//! frame and a `.pvd` collection with the physical times, for ParaView, pyvista and meshio.
//!
//! Two views of each frame:
//! - the meridian section: the P2 triangles as VTK quadratic triangles (type 22) with the
//!   points at (x, y, z) = (r, 0, z), the θ = 0 half-plane of the revolved view;
//! - the revolved view: the vertex triangles swept about the z axis in `segments` steps,
//!   (x, y, z) = (r cos θ, r sin θ, z), as wedges (VTK 13), pyramids (14) where one vertex is on
//!   the axis and tetrahedra (10) where two are, ordered so that their volumes are positive.
//!
//! Point fields (units in the names): `temperature_K`, `velocity_m_s` (3 components, Cartesian),
//! `liquid_fraction` ((T − T_S)/(T_L − T_S) clamped to [0, 1]), `unmelted` (1 for material below
//! the solidus at impact), `solidification_time_s` (when the molten material fell below the
//! solidus; NaN while molten), `in_contact` (1 on the substrate). Cell fields: `viscosity_Pa_s` (the element viscosity the
//! solver used), `min_angle_deg` (mesh quality of the element). Files are written to a
//! temporary name and renamed, so a reader never sees a partial file.

use rayon::prelude::*;
use serde::Deserialize;
use std::io::Write;
use std::path::Path;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, UnstructuredGridPiece, Version,
    VertexNumbers, Vtk,
};
use vtkio::xml::Compressor;

pub use impact::io::record::Frame;

/// The frames of one `impact` result line, and why the run failed if it did.
#[derive(Debug, Clone)]
pub struct Run {
    pub frames: Vec<Frame>,
    pub failed: Option<String>,
}

/// What `pipeline vtk` reads of a result line: its schema, frames and failure, whatever else
/// the line holds (a line of another impact version of this schema converts too).
#[derive(Deserialize)]
struct FramesOfLine {
    schema: Option<String>,
    failed: Option<String>,
    #[serde(default)]
    frames: Option<Vec<Frame>>,
    #[serde(default)]
    last_good_state: Option<Frame>,
}

impl Run {
    /// Reads one `splat.impact-result/1` line: its `frames`, or for a failed run the frames up to
    /// the failure followed by `last_good_state`. Every frame is validated.
    pub fn from_result_line(line: &str) -> Result<Run, String> {
        let doc: FramesOfLine =
            serde_json::from_str(line).map_err(|e| format!("not an impact result line ({e})"))?;
        if doc.schema.as_deref() != Some(impact::io::output::RESULT_SCHEMA) {
            return Err(format!(
                "schema {:?}: accepted \"{}\" (the output of impact)",
                doc.schema,
                impact::io::output::RESULT_SCHEMA
            ));
        }
        let mut frames = doc.frames.unwrap_or_default();
        if doc.failed.is_some() {
            frames.extend(doc.last_good_state);
        }
        Run::checked(frames, doc.failed)
    }

    /// The frames of an in-process result line (`impact::io::particle::simulate`).
    pub fn from_line(line: &impact::io::output::ImpactLine) -> Result<Run, String> {
        let frames = line.all_frames().into_iter().cloned().collect();
        Run::checked(frames, line.outcome.failure().map(|f| f.failed.clone()))
    }

    fn checked(frames: Vec<Frame>, failed: Option<String>) -> Result<Run, String> {
        for (k, f) in frames.iter().enumerate() {
            f.validate().map_err(|e| format!("frames[{k}]: {e}"))?;
        }
        if frames.is_empty() {
            return Err("no frames: run impact with --frames N (N >= 1)".into());
        }
        if frames.windows(2).any(|w| w[1].t_s < w[0].t_s) {
            return Err("frame times t_s decrease".into());
        }
        Ok(Run { frames, failed })
    }
}

fn scalar(name: &str, values: Vec<f64>) -> Attribute {
    Attribute::scalars(name, 1).with_data(values)
}

fn vector(name: &str, values: Vec<f64>) -> Attribute {
    Attribute::generic(name, 3).with_data(values)
}

fn grid(
    points: Vec<f64>,
    connectivity: Vec<u64>,
    offsets: Vec<u64>,
    types: Vec<CellType>,
    data: Attributes,
) -> Vtk {
    Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: points.into(),
            cells: Cells {
                cell_verts: VertexNumbers::XML {
                    connectivity,
                    offsets,
                },
                types,
            },
            data,
        }),
    }
}

/// The meridian section: quadratic triangles at (r, 0, z).
pub fn section(f: &Frame) -> Vtk {
    let points: Vec<f64> = f.nodes_m.iter().flat_map(|p| [p[0], 0.0, p[1]]).collect();
    let mut connectivity = Vec::with_capacity(6 * f.triangles_p2.len());
    let mut offsets = Vec::with_capacity(f.triangles_p2.len());
    for t in &f.triangles_p2 {
        // VTK's quadratic triangle: corners, then the mid-edge nodes of 0-1, 1-2, 2-0 (ours too)
        connectivity.extend(t.iter().map(|&i| i as u64));
        offsets.push(connectivity.len() as u64);
    }
    let types = vec![CellType::QuadraticTriangle; f.triangles_p2.len()];
    let flag = |b: &bool| if *b { 1.0 } else { 0.0 };
    let data = Attributes {
        point: vec![
            scalar("temperature_K", f.temperature_k.clone()),
            vector(
                "velocity_m_s",
                f.velocity_m_s
                    .iter()
                    .flat_map(|v| [v[0], 0.0, v[1]])
                    .collect(),
            ),
            scalar("liquid_fraction", f.liquid_fraction()),
            scalar("unmelted", f.unmelted_marker()),
            scalar("solidification_time_s", f.solidification_times()),
            scalar("in_contact", f.in_contact.iter().map(flag).collect()),
        ],
        cell: vec![
            scalar("viscosity_Pa_s", f.viscosity_Pa_s.clone()),
            scalar("min_angle_deg", f.min_angles_deg()),
        ],
    };
    grid(points, connectivity, offsets, types, data)
}

/// The revolved view: vertex triangles swept about the axis in `segments` steps over 360°.
pub fn revolved(f: &Frame, segments: usize) -> Vtk {
    let segments = segments.max(3);
    let n = f.nodes_m.len();
    let axis_tol = 1e-9
        * f.nodes_m
            .iter()
            .map(|p| p[0].abs().max(p[1].abs()))
            .fold(0.0, f64::max);
    let on_axis: Vec<bool> = f.nodes_m.iter().map(|p| p[0] <= axis_tol).collect();
    // point index of node i at segment k (axis nodes once)
    let mut points = vec![];
    let mut source = vec![]; // (node, angle) of each point
    let mut base = vec![0u64; n];
    for i in 0..n {
        base[i] = source.len() as u64;
        let copies = if on_axis[i] { 1 } else { segments };
        for k in 0..copies {
            let th = 2.0 * std::f64::consts::PI * k as f64 / segments as f64;
            let p = f.nodes_m[i];
            points.extend([p[0] * th.cos(), p[0] * th.sin(), p[1]]);
            source.push((i, th));
        }
    }
    let at = |i: usize, k: usize| -> u64 {
        if on_axis[i] {
            base[i]
        } else {
            base[i] + (k % segments) as u64
        }
    };
    let (mut connectivity, mut offsets, mut types, mut cell_tri) = (vec![], vec![], vec![], vec![]);
    for (e, t) in f.triangles_p2.iter().enumerate() {
        let mut c = [t[0], t[1], t[2]];
        // counter-clockwise in (r, z)
        let area = (f.nodes_m[c[1]][0] - f.nodes_m[c[0]][0])
            * (f.nodes_m[c[2]][1] - f.nodes_m[c[0]][1])
            - (f.nodes_m[c[2]][0] - f.nodes_m[c[0]][0]) * (f.nodes_m[c[1]][1] - f.nodes_m[c[0]][1]);
        if area < 0.0 {
            c.swap(1, 2);
        }
        let axis_count = c.iter().filter(|&&i| on_axis[i]).count();
        for k in 0..segments {
            match axis_count {
                0 => {
                    // wedge: the triangle at θ_k, then the same at θ_k+1 (orientation fixed
                    // below)
                    connectivity.extend([at(c[0], k), at(c[1], k), at(c[2], k)]);
                    connectivity.extend([at(c[0], k + 1), at(c[1], k + 1), at(c[2], k + 1)]);
                    types.push(CellType::Wedge);
                }
                1 => {
                    // pyramid: quad of the two off-axis vertices at θ_k, θ_k+1, apex on the axis
                    let j = (0..3).find(|&j| on_axis[c[j]]).unwrap();
                    let (a, b) = (c[(j + 1) % 3], c[(j + 2) % 3]);
                    connectivity.extend([
                        at(a, k),
                        at(b, k),
                        at(b, k + 1),
                        at(a, k + 1),
                        at(c[j], 0),
                    ]);
                    types.push(CellType::Pyramid);
                }
                2 => {
                    let j = (0..3).find(|&j| !on_axis[c[j]]).unwrap();
                    let (a, b) = (c[(j + 1) % 3], c[(j + 2) % 3]);
                    connectivity.extend([at(c[j], k), at(c[j], k + 1), at(a, 0), at(b, 0)]);
                    types.push(CellType::Tetra);
                }
                _ => continue, // degenerate: all on the axis
            }
            offsets.push(connectivity.len() as u64);
            cell_tri.push(e);
        }
    }
    // orient every cell to a positive volume (checked by the pyvista test)
    let point = |q: u64| {
        [
            points[3 * q as usize],
            points[3 * q as usize + 1],
            points[3 * q as usize + 2],
        ]
    };
    let mut start = 0usize;
    for (c, &end) in offsets.iter().enumerate() {
        let cell = &mut connectivity[start..end as usize];
        if signed_volume(types[c], cell, &point) < 0.0 {
            match types[c] {
                CellType::Wedge => {
                    cell.swap(1, 2);
                    cell.swap(4, 5);
                }
                CellType::Pyramid => cell.swap(1, 3),
                CellType::Tetra => cell.swap(0, 1),
                _ => {}
            }
        }
        start = end as usize;
    }
    let lf = f.liquid_fraction();
    let (unmelted, solidified) = (f.unmelted_marker(), f.solidification_times());
    let angles = f.min_angles_deg();
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    let data = Attributes {
        point: vec![
            scalar(
                "temperature_K",
                source.iter().map(|(i, _)| f.temperature_k[*i]).collect(),
            ),
            vector(
                "velocity_m_s",
                source
                    .iter()
                    .flat_map(|(i, th)| {
                        let v = f.velocity_m_s[*i];
                        [v[0] * th.cos(), v[0] * th.sin(), v[1]]
                    })
                    .collect(),
            ),
            scalar(
                "liquid_fraction",
                source.iter().map(|(i, _)| lf[*i]).collect(),
            ),
            scalar(
                "unmelted",
                source.iter().map(|(i, _)| unmelted[*i]).collect(),
            ),
            scalar(
                "solidification_time_s",
                source.iter().map(|(i, _)| solidified[*i]).collect(),
            ),
            scalar(
                "in_contact",
                source.iter().map(|(i, _)| flag(f.in_contact[*i])).collect(),
            ),
        ],
        cell: vec![
            scalar(
                "viscosity_Pa_s",
                cell_tri.iter().map(|&e| f.viscosity_Pa_s[e]).collect(),
            ),
            scalar(
                "min_angle_deg",
                cell_tri.iter().map(|&e| angles[e]).collect(),
            ),
        ],
    };
    grid(points, connectivity, offsets, types, data)
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn tet(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> f64 {
    let (u, v, w) = (sub(b, a), sub(c, a), sub(d, a));
    (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
        + u[2] * (v[0] * w[1] - v[1] * w[0]))
        / 6.0
}

fn cross(u: [f64; 3], v: [f64; 3]) -> [f64; 3] {
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}

fn dot(u: [f64; 3], v: [f64; 3]) -> f64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

fn centroid(q: &[[f64; 3]]) -> [f64; 3] {
    let n = q.len() as f64;
    let s = q
        .iter()
        .fold([0.0; 3], |a, p| [a[0] + p[0], a[1] + p[1], a[2] + p[2]]);
    [s[0] / n, s[1] / n, s[2] / n]
}

/// Orientation of a cell in VTK's node order: positive when VTK's convention holds (the base
/// face's right-hand normal points towards the apex of a tetrahedron or pyramid, and towards
/// the opposite face (3, 4, 5) of a wedge: VTK 9 computes negative volumes otherwise).
fn signed_volume(kind: CellType, c: &[u64], p: &dyn Fn(u64) -> [f64; 3]) -> f64 {
    let q: Vec<[f64; 3]> = c.iter().map(|&i| p(i)).collect();
    match kind {
        CellType::Tetra => tet(q[0], q[1], q[2], q[3]),
        CellType::Pyramid => {
            let n = cross(sub(q[2], q[0]), sub(q[3], q[1]));
            dot(n, sub(q[4], centroid(&q[0..4])))
        }
        CellType::Wedge => {
            let n = cross(sub(q[1], q[0]), sub(q[2], q[0]));
            dot(n, sub(centroid(&q[3..6]), centroid(&q[0..3])))
        }
        _ => 1.0,
    }
}

/// The ZLib level of the `.vtu` data, chosen on the 40 frames of the isothermal n = 1 run
/// (`impact --uniform-temperature-K 3400 --isothermal --frames 40 > L; pipeline vtk --out D <
/// L`, whose solve takes 5.2 s). Level 6 wrote 78 MB in 7.8 s on one thread, slower than the
/// solve it records; level 1 writes 99 MB in 4.2 s, and 2.6 s with the frames on two cores.
/// Compression was 80 % of the writing time at level 6. The readers (ParaView, pyvista, meshio)
/// take any level.
pub const VTK_ZLIB_LEVEL: u32 = 1;

/// Writes a `.vtu` (XML, ZLib-compressed) through a temporary file and a rename.
pub fn write_vtu(vtk: Vtk, path: &Path) -> Result<(), String> {
    let xml = vtk
        .try_into_xml_format(Compressor::ZLib, VTK_ZLIB_LEVEL)
        .map_err(|e| format!("{}: VTK conversion failed ({e})", path.display()))?;
    let tmp = path.with_extension("vtu.tmp");
    let file = std::fs::File::create(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
    xml.write(std::io::BufWriter::new(file))
        .map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes a `.pvd` collection of (time, file name relative to the collection) through a
/// temporary file and a rename.
pub fn write_pvd(entries: &[(f64, String)], path: &Path) -> Result<(), String> {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, file) in entries {
        s.push_str(&format!(
            "    <DataSet timestep=\"{t:.9e}\" group=\"\" part=\"0\" file=\"{file}\"/>\n"
        ));
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    let tmp = path.with_extension("pvd.tmp");
    std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(s.as_bytes()))
        .map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes every frame of a run into `dir` as `NAME-section-XXXX.vtu`, `NAME-revolved-XXXX.vtu`
/// and the collections `NAME-section.pvd`, `NAME-revolved.pvd`; returns the files written.
pub fn write_series(
    frames: &[Frame],
    segments: usize,
    dir: &Path,
    name: &str,
) -> Result<Vec<std::path::PathBuf>, String> {
    for f in frames {
        f.validate()?;
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    // the frames are independent: written on all cores, listed in their order
    let names: Vec<(String, String)> = frames
        .par_iter()
        .enumerate()
        .map(|(k, f)| {
            let s = format!("{name}-section-{k:04}.vtu");
            let r = format!("{name}-revolved-{k:04}.vtu");
            write_vtu(section(f), &dir.join(&s))?;
            write_vtu(revolved(f, segments), &dir.join(&r))?;
            Ok((s, r))
        })
        .collect::<Result<_, String>>()?;
    let mut written = vec![];
    let (mut sec, mut rev) = (vec![], vec![]);
    for (f, (s, r)) in frames.iter().zip(names) {
        written.push(dir.join(&s));
        written.push(dir.join(&r));
        sec.push((f.t_s, s));
        rev.push((f.t_s, r));
    }
    for (entries, kind) in [(sec, "section"), (rev, "revolved")] {
        let p = dir.join(format!("{name}-{kind}.pvd"));
        write_pvd(&entries, &p)?;
        written.push(p);
    }
    Ok(written)
}
