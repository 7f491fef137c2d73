//! Drawings of the r-z section as PNG and SVG: the mesh of a frame (P2 edges curved, contact
//! nodes marked), several frames on common axes; and the axes, scale and extent that the field
//! drawings ([`crate::fields`]) share. Drawn to equal scale in r and z where that fits, the
//! title saying the stretch otherwise.

use crate::plot::{publish, register_font, temp_names, FONT};
use crate::vtk::Frame;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Micrometres per metre: the section charts' unit.
pub(crate) const UM: f64 = 1e6;

/// Pixels of `section_axes` outside its plot area: margins, label areas and the caption.
const SECTION_MARGIN_PX: u32 = 2 * 12;
const SECTION_X_LABEL_PX: u32 = 44;
const SECTION_Y_LABEL_PX: u32 = 56;
const SECTION_CAPTION_PX: u32 = 30;
pub(crate) const SECTION_OUTSIDE_PX: u32 =
    SECTION_MARGIN_PX + SECTION_X_LABEL_PX + SECTION_CAPTION_PX;
/// Panel heights of a section drawing: below the lower, a flat splat is stretched; above the
/// upper, a tall particle is compressed.
pub(crate) const SECTION_PANEL_PX: (u32, u32) = (200, 1200);

/// The height of a `section_axes` panel `w` pixels wide over `ext` (µm) at which r and z have
/// the same scale, held within `(least, most)` pixels, and the stretch of z that holding leaves
/// (1 = equal scale).
pub(crate) fn section_panel_height(
    w: u32,
    (rmax, zmax): (f64, f64),
    (least, most): (u32, u32),
) -> (u32, f64) {
    let plot_w = (w - SECTION_MARGIN_PX - SECTION_Y_LABEL_PX) as f64;
    // the axes' ranges as `section_axes` pads them
    let (r_range, z_range) = (rmax * 1.03, zmax * 1.08);
    let plot_h = plot_w * z_range / r_range.max(1e-300);
    let h = (plot_h.round() as u32 + SECTION_OUTSIDE_PX).clamp(least, most);
    let stretch = (h - SECTION_OUTSIDE_PX) as f64 / plot_h;
    (h, stretch)
}

/// `title`, saying how z is scaled against r when a section is not drawn to equal scale.
pub(crate) fn with_stretch(title: &str, stretch: f64) -> String {
    if (stretch - 1.0).abs() < 0.05 {
        title.to_string()
    } else if stretch > 1.0 {
        format!("{title} (z stretched ×{stretch:.1})")
    } else {
        format!("{title} (z compressed ×{stretch:.2})")
    }
}

/// Largest r and z (µm) over the frames.
pub(crate) fn extent<'a>(frames: impl IntoIterator<Item = &'a Frame>) -> (f64, f64) {
    frames.into_iter().fold((0.0f64, 0.0f64), |(r, z), f| {
        f.nodes_m
            .iter()
            .fold((r, z), |(r, z), p| (r.max(p[0] * UM), z.max(p[1] * UM)))
    })
}

/// The r-z axes (µm) of a section chart over `(rmax, zmax)` (µm), drawn with their labels.
pub(crate) fn section_axes<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, Shift>,
    (rmax, zmax): (f64, f64),
    title: &str,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>, String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 20))
        .margin(12)
        .x_label_area_size(SECTION_X_LABEL_PX)
        .y_label_area_size(SECTION_Y_LABEL_PX)
        .build_cartesian_2d(0.0..rmax * 1.03, 0.0..zmax * 1.08)
        .map_err(e)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("r (µm)")
        .y_desc("z (µm)")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .draw()
        .map_err(e)?;
    Ok(chart)
}

/// Node `i` of `f` in the section charts' coordinates (µm).
pub(crate) fn node_um(f: &Frame, i: usize) -> (f64, f64) {
    (f.nodes_m[i][0] * UM, f.nodes_m[i][1] * UM)
}

/// The three curved edges of a P2 triangle, each (corner, mid-edge node, corner).
fn edges(t: &[usize; 6]) -> [(usize, usize, usize); 3] {
    [(t[0], t[3], t[1]), (t[1], t[4], t[2]), (t[2], t[5], t[0])]
}

/// The edges of the mesh that belong to one element only: the section's outline (free
/// surface, axis and contact side).
fn outline_edges(f: &Frame) -> Vec<(usize, usize, usize)> {
    let mut count = std::collections::HashMap::new();
    for t in &f.triangles_p2 {
        for (a, m, b) in edges(t) {
            count.entry(m).or_insert((a, m, b, 0)).3 += 1;
        }
    }
    let mut outline: Vec<(usize, usize, usize)> = count
        .into_values()
        .filter(|&(_, _, _, n)| n == 1)
        .map(|(a, m, b, _)| (a, m, b))
        .collect();
    outline.sort_unstable();
    outline
}

/// The median thickness of the elements on the plot (px): each element's least height
/// (twice its area over its longest side), with r and z scaled as the chart draws them, so
/// that a stretched element counts by its thin side.
fn median_element_px<DB: DrawingBackend>(
    chart: &ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    f: &Frame,
) -> f64 {
    let (px_r, px_z) = chart.plotting_area().get_pixel_range();
    let (r, z) = (chart.x_range(), chart.y_range());
    let px_per_um_r = (px_r.end - px_r.start) as f64 / (r.end - r.start);
    let px_per_um_z = (px_z.end - px_z.start) as f64 / (z.end - z.start);
    let px = |i: usize| {
        let (x, y) = node_um(f, i);
        (x * px_per_um_r, y * px_per_um_z)
    };
    let mut sizes: Vec<f64> = f
        .triangles_p2
        .iter()
        .map(|t| {
            let [a, b, c] = [0, 1, 2].map(|k| px(t[k]));
            let area = 0.5 * ((b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1)).abs();
            let side = |p: (f64, f64), q: (f64, f64)| (p.0 - q.0).hypot(p.1 - q.1);
            let longest = side(a, b).max(side(b, c)).max(side(c, a));
            2.0 * area / longest.max(1e-300)
        })
        .collect();
    sizes.sort_by(f64::total_cmp);
    sizes.get(sizes.len() / 2).copied().unwrap_or(0.0)
}

/// Elements whose median thickness on the plot is below this (px) are not drawn edge by edge:
/// with a 1 px edge every few pixels the lines fill the elements and, crossing the pixel
/// grid at every angle, alias into a black moiré that shows neither the elements nor the
/// shape. Such a mesh is drawn as its filled section and its outline (the VTK series holds the
/// elements, to zoom into). 8 px: elements 13 px thick (the 3.5 mm splat's final section) read
/// well edge by edge, at 5-6 px (the axis and n = 1 splats' final sections) the section was
/// black.
const ELEMENT_EDGES_MIN_PX: f64 = 8.0;

/// Fill of the elements when they are too small to draw one by one.
const ELEMENTS_FILL: RGBColor = RGBColor(158, 202, 225);

fn draw_mesh<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    f: &Frame,
    title: &str,
    ext: (f64, f64),
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let mut chart = section_axes(root, ext, title)?;
    let p = |i: usize| node_um(f, i);
    let curve = |(a, m, b): (usize, usize, usize)| vec![p(a), p(m), p(b)];
    if median_element_px(&chart, f) >= ELEMENT_EDGES_MIN_PX {
        chart
            .draw_series(f.triangles_p2.iter().flat_map(|t| {
                edges(t).map(|edge| PathElement::new(curve(edge), BLACK.stroke_width(1)))
            }))
            .map_err(e)?;
    } else {
        // each element filled as the hexagon of its corners and mid-edge nodes, then the outline
        chart
            .draw_series(f.triangles_p2.iter().map(|t| {
                let ring = [t[0], t[3], t[1], t[4], t[2], t[5]].map(p).to_vec();
                Polygon::new(ring, ELEMENTS_FILL.filled())
            }))
            .map_err(e)?
            .label(format!(
                "elements (thinner than {ELEMENT_EDGES_MIN_PX:.0} px): filled"
            ))
            .legend(|(x, y)| {
                Rectangle::new([(x + 4, y - 5), (x + 16, y + 5)], ELEMENTS_FILL.filled())
            });
        chart
            .draw_series(
                outline_edges(f)
                    .into_iter()
                    .map(|edge| PathElement::new(curve(edge), BLACK.stroke_width(1))),
            )
            .map_err(e)?;
    }
    chart
        .draw_series(
            (0..f.nodes_m.len())
                .filter(|&i| f.in_contact[i])
                .map(|i| Circle::new(p(i), 2, RED.filled())),
        )
        .map_err(e)?
        .label("in contact")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, RED.filled()));
    chart
        .configure_series_labels()
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(e)?;
    Ok(())
}

/// Width of a single section drawing (px).
const SECTION_WIDTH_PX: u32 = 1000;

/// The r-z section of a frame (P2 edges drawn curved, contact nodes red; elements too small to
/// draw filled, with the outline) as `base.png` and `base.svg`. Drawn to equal scale where it
/// fits (`section_panel_height`), the title saying the stretch otherwise.
pub fn write_mesh(f: &Frame, base: &Path, title: &str) -> Result<(), String> {
    register_font();
    let ext = extent([f]);
    let w = SECTION_WIDTH_PX;
    let (h, stretch) = section_panel_height(w, ext, SECTION_PANEL_PX);
    let title = with_stretch(title, stretch);
    let (png_tmp, svg_tmp) = temp_names(base);
    {
        let png = BitMapBackend::new(&png_tmp, (w, h)).into_drawing_area();
        draw_mesh(&png, f, &title, ext)?;
        png.present().map_err(|e| e.to_string())?;
    }
    {
        let svg = SVGBackend::new(&svg_tmp, (w, h)).into_drawing_area();
        draw_mesh(&svg, f, &title, ext)?;
        svg.present().map_err(|e| e.to_string())?;
    }
    publish(base, png_tmp, svg_tmp)
}

/// The longest side of a drawing of several sections (px).
const SNAPSHOTS_MAX_PX: u32 = 2000;

/// How several sections share a picture: `cols` × `rows` panels of `panel` pixels, and the
/// stretch of z that leaves.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Grid {
    cols: usize,
    rows: usize,
    panel: (u32, u32),
    stretch: f64,
}

impl Grid {
    fn size(&self) -> (u32, u32) {
        (
            self.panel.0 * self.cols as u32,
            self.panel.1 * self.rows as u32,
        )
    }
}

/// The grid of `n` sections over the extent `ext` (µm) that is nearest to equal scale within
/// `SNAPSHOTS_MAX_PX` on each side: one column, two, or one row; among grids as near to equal
/// scale as each other (stretch within 5 %), the one with the largest panels, then the one
/// with fewer columns.
fn snapshot_grid(n: usize, ext: (f64, f64)) -> Grid {
    let mut grids: Vec<Grid> = [1, 2, n]
        .into_iter()
        .filter(|&cols| cols >= 1 && cols <= n)
        .map(|cols| {
            let rows = n.div_ceil(cols);
            let w = (SNAPSHOTS_MAX_PX / cols as u32).min(SECTION_WIDTH_PX);
            let most = (SNAPSHOTS_MAX_PX / rows as u32).min(SECTION_PANEL_PX.1);
            let least = SECTION_PANEL_PX.0.min(most);
            let (h, stretch) = section_panel_height(w, ext, (least, most));
            Grid {
                cols,
                rows,
                panel: (w, h),
                stretch,
            }
        })
        .collect();
    let off = |g: &Grid| g.stretch.ln().abs();
    let best = grids.iter().map(off).fold(f64::INFINITY, f64::min);
    grids.retain(|g| off(g) <= best + 0.05);
    let area_then_fewer_columns = |g: &Grid| {
        (
            g.panel.0 as u64 * g.panel.1 as u64,
            std::cmp::Reverse(g.cols),
        )
    };
    grids
        .into_iter()
        .max_by_key(area_then_fewer_columns)
        .expect("one grid at least")
}

/// Sections of several frames on common axes (the extent of all of them), each titled with its
/// time, in time order left to right and top to bottom, as `base.png` and `base.svg`: stacked,
/// two columns or one row (`snapshot_grid`), no side over `SNAPSHOTS_MAX_PX`. Drawn to equal
/// scale in r and z where that fits; otherwise the title says the stretch.
pub fn write_mesh_snapshots(frames: &[&Frame], base: &Path, title: &str) -> Result<(), String> {
    register_font();
    if frames.is_empty() {
        return Err(format!("{}: no frames to draw", base.display()));
    }
    let ext = extent(frames.iter().copied());
    let grid = snapshot_grid(frames.len(), ext);
    let size = grid.size();
    let title = with_stretch(title, grid.stretch);
    let (png_tmp, svg_tmp) = temp_names(base);
    let panel_title = |f: &Frame| format!("{title}, t = {:.3} µs", f.t_s * 1e6);
    {
        let png = BitMapBackend::new(&png_tmp, size).into_drawing_area();
        png.fill(&WHITE).map_err(|e| e.to_string())?;
        for (area, f) in png.split_evenly((grid.rows, grid.cols)).iter().zip(frames) {
            draw_mesh(area, f, &panel_title(f), ext)?;
        }
        png.present().map_err(|e| e.to_string())?;
    }
    {
        let svg = SVGBackend::new(&svg_tmp, size).into_drawing_area();
        svg.fill(&WHITE).map_err(|e| e.to_string())?;
        for (area, f) in svg.split_evenly((grid.rows, grid.cols)).iter().zip(frames) {
            draw_mesh(area, f, &panel_title(f), ext)?;
        }
        svg.present().map_err(|e| e.to_string())?;
    }
    publish(base, png_tmp, svg_tmp)
}

#[cfg(test)]
mod section_scale_tests {
    use super::*;

    /// Equal scale: pixels per µm of the plot area the same in r and z, for a resting sphere's
    /// and a splat together (r 20, z 20 µm) and a wider splat (r 35, z 20 µm); a film (r 40, z 0.5 µm) cannot be
    /// drawn at equal scale above the smallest panel and reports its stretch.
    #[test]
    fn sections_are_drawn_to_equal_scale_or_say_their_stretch() {
        let w = 1000;
        let plot_w = (w - SECTION_MARGIN_PX - SECTION_Y_LABEL_PX) as f64;
        for ext in [(20.0, 20.0), (35.0, 20.0)] {
            let (h, stretch) = section_panel_height(w, ext, SECTION_PANEL_PX);
            let plot_h = (h - SECTION_MARGIN_PX - SECTION_X_LABEL_PX - SECTION_CAPTION_PX) as f64;
            let px_per_um_r = plot_w / (ext.0 * 1.03);
            let px_per_um_z = plot_h / (ext.1 * 1.08);
            assert!(
                (px_per_um_z / px_per_um_r - 1.0).abs() < 0.01,
                "{ext:?}: {h}"
            );
            assert!((stretch - 1.0).abs() < 0.01, "{stretch}");
        }
        let (h, stretch) = section_panel_height(w, (40.0, 0.5), SECTION_PANEL_PX);
        assert_eq!(h, SECTION_PANEL_PX.0);
        assert!(stretch > 5.0, "{stretch}");
    }

    /// Four snapshots fit in SNAPSHOTS_MAX_PX on each side: a 40 µm particle before it spreads
    /// (r 20, z 40 µm) in one row, and the axis splat with its sphere (r 78, z 40 µm) in two
    /// columns, both at equal scale; a film (r 40, z 0.5 µm) stacked, its stretch reported.
    #[test]
    fn snapshots_fit_in_2000_px_at_equal_scale_where_they_can() {
        for (ext, cols) in [((20.0, 40.0), 4), ((78.0, 40.0), 2), ((40.0, 0.5), 1)] {
            let g = snapshot_grid(4, ext);
            let (w, h) = g.size();
            assert!(
                w <= SNAPSHOTS_MAX_PX && h <= SNAPSHOTS_MAX_PX,
                "{ext:?}: {g:?}"
            );
            assert_eq!(g.cols, cols, "{ext:?}: {g:?}");
            if cols > 1 {
                assert!((g.stretch - 1.0).abs() < 0.01, "{ext:?}: {g:?}");
            } else {
                assert!(g.stretch > 5.0, "{ext:?}: {g:?}");
            }
        }
    }
}
