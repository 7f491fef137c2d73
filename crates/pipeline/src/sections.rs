//! Drawings of the r-z section as PNG and SVG: the mesh of a frame (P2 edges curved, contact
//! nodes marked), several frames on common axes, and nodal fields with a colour bar. Drawn to
//! equal scale in r and z where that fits, the title saying the stretch otherwise.

use crate::plot::{publish, register_font, sig3, temp_names, FONT};
use crate::vtk::Frame;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Micrometres per metre: the section charts' unit.
const UM: f64 = 1e6;

/// Pixels of `section_axes` outside its plot area: margins, label areas and the caption.
const SECTION_MARGIN_PX: u32 = 2 * 12;
const SECTION_X_LABEL_PX: u32 = 44;
const SECTION_Y_LABEL_PX: u32 = 56;
const SECTION_CAPTION_PX: u32 = 30;
/// Panel heights of a stacked section drawing: below the lower, a flat splat is stretched.
const SECTION_PANEL_PX: (u32, u32) = (200, 1200);

/// The height of a `section_axes` panel `w` pixels wide over `ext` (µm) at which r and z have
/// the same scale, and the stretch of z left when that height falls outside
/// `SECTION_PANEL_PX` (1 = equal scale).
fn section_panel_height(w: u32, (rmax, zmax): (f64, f64)) -> (u32, f64) {
    let plot_w = (w - SECTION_MARGIN_PX - SECTION_Y_LABEL_PX) as f64;
    // the axes' ranges as `section_axes` pads them
    let (r_range, z_range) = (rmax * 1.03, zmax * 1.08);
    let plot_h = plot_w * z_range / r_range.max(1e-300);
    let outside = SECTION_MARGIN_PX + SECTION_X_LABEL_PX + SECTION_CAPTION_PX;
    let h = (plot_h.round() as u32 + outside).clamp(SECTION_PANEL_PX.0, SECTION_PANEL_PX.1);
    let stretch = (h - outside) as f64 / plot_h;
    (h, stretch)
}

/// `title`, saying how z is scaled against r when a section is not drawn to equal scale.
fn with_stretch(title: &str, stretch: f64) -> String {
    if (stretch - 1.0).abs() < 0.05 {
        title.to_string()
    } else if stretch > 1.0 {
        format!("{title} (z stretched ×{stretch:.1})")
    } else {
        format!("{title} (z compressed ×{stretch:.2})")
    }
}

/// Largest r and z (µm) over the frames.
fn extent<'a>(frames: impl IntoIterator<Item = &'a Frame>) -> (f64, f64) {
    frames.into_iter().fold((0.0f64, 0.0f64), |(r, z), f| {
        f.nodes_m
            .iter()
            .fold((r, z), |(r, z), p| (r.max(p[0] * UM), z.max(p[1] * UM)))
    })
}

/// The r-z axes (µm) of a section chart over `(rmax, zmax)` (µm), drawn with their labels.
fn section_axes<'a, DB: DrawingBackend + 'a>(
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
        .x_label_area_size(44)
        .y_label_area_size(56)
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
    let p = |i: usize| (f.nodes_m[i][0] * UM, f.nodes_m[i][1] * UM);
    // each element's three curved edges (corner, mid-edge node, corner)
    chart
        .draw_series(f.triangles_p2.iter().flat_map(|t| {
            [(t[0], t[3], t[1]), (t[1], t[4], t[2]), (t[2], t[5], t[0])]
                .map(|(a, m, b)| PathElement::new(vec![p(a), p(m), p(b)], BLACK.stroke_width(1)))
        }))
        .map_err(e)?;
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

/// The r-z section of a frame (P2 edges drawn curved, contact nodes red) as `base.png` and
/// `base.svg`. The vertical scale is stretched to the splat's height: the title says by how much.
pub fn write_mesh(f: &Frame, base: &Path, title: &str) -> Result<(), String> {
    register_font();
    let ext = extent([f]);
    let w = 1000u32;
    let (h, stretch) = section_panel_height(w, ext);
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

/// Sections of several frames stacked top to bottom on common axes (the extent of all of them),
/// each titled with its time, as `base.png` and `base.svg`. Drawn to equal scale in r and z
/// (`section_panel_height`); a splat too flat for that is stretched, and the title says so.
pub fn write_mesh_snapshots(frames: &[&Frame], base: &Path, title: &str) -> Result<(), String> {
    register_font();
    if frames.is_empty() {
        return Err(format!("{}: no frames to draw", base.display()));
    }
    let ext = extent(frames.iter().copied());
    let w = 1000u32;
    let (panel_h, stretch) = section_panel_height(w, ext);
    let h = panel_h * frames.len() as u32;
    let title = if stretch > 1.05 {
        format!("{title} (z stretched ×{stretch:.1})")
    } else {
        title.to_string()
    };
    let (png_tmp, svg_tmp) = temp_names(base);
    let panel_title = |f: &Frame| format!("{title}, t = {:.3} µs", f.t_s * 1e6);
    {
        let png = BitMapBackend::new(&png_tmp, (w, h)).into_drawing_area();
        for (area, f) in png.split_evenly((frames.len(), 1)).iter().zip(frames) {
            draw_mesh(area, f, &panel_title(f), ext)?;
        }
        png.present().map_err(|e| e.to_string())?;
    }
    {
        let svg = SVGBackend::new(&svg_tmp, (w, h)).into_drawing_area();
        for (area, f) in svg.split_evenly((frames.len(), 1)).iter().zip(frames) {
            draw_mesh(area, f, &panel_title(f), ext)?;
        }
        svg.present().map_err(|e| e.to_string())?;
    }
    publish(base, png_tmp, svg_tmp)
}

/// Ticks of a colour bar, its ends included.
const COLOUR_BAR_TICKS: usize = 5;

/// Viridis-like colour of s ∈ [0, 1] (five stops, linear between them).
fn colormap(s: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = s.clamp(0.0, 1.0) * 4.0;
    let k = (x.floor() as usize).min(3);
    let w = x - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + w * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Width of a field chart's section (px), of its colour bar beside it, and the least height
/// (the colour bar needs it).
const FIELD_PLOT_PX: u32 = 880;
const FIELD_BAR_PX: u32 = 120;
const FIELD_MIN_HEIGHT_PX: u32 = 400;

fn draw_field<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    f: &Frame,
    values: &[f64],
    title: &str,
    label: &str,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (plot, bar) = root.split_horizontally(FIELD_PLOT_PX);
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let span = (hi - lo).max(1e-300);
    let mut chart = section_axes(&plot, extent([f]), title)?;
    let p = |i: usize| (f.nodes_m[i][0] * UM, f.nodes_m[i][1] * UM);
    // each P2 triangle as its four corner/mid-node sub-triangles, filled by their mean value
    // (grey where undefined)
    let sub = |t: &[usize; 6]| {
        [
            [t[0], t[3], t[5]],
            [t[3], t[1], t[4]],
            [t[5], t[4], t[2]],
            [t[3], t[4], t[5]],
        ]
    };
    chart
        .draw_series(f.triangles_p2.iter().flat_map(|t| {
            sub(t).map(|s| {
                let v = (values[s[0]] + values[s[1]] + values[s[2]]) / 3.0;
                let col = if v.is_finite() {
                    colormap((v - lo) / span)
                } else {
                    RGBColor(190, 190, 190)
                };
                Polygon::new(vec![p(s[0]), p(s[1]), p(s[2])], col.filled())
            })
        }))
        .map_err(e)?;
    // colour bar: the field's name above it, COLOUR_BAR_TICKS ticks with their values
    let bar = bar.margin(60, 60, 10, 30);
    let (w, h) = bar.dim_in_pixel();
    let top = 30i32;
    let bar_h = h as i32 - top;
    let rows = 100;
    for k in 0..rows {
        let y0 = top + (bar_h as f64 * k as f64 / rows as f64) as i32;
        let y1 = top + (bar_h as f64 * (k + 1) as f64 / rows as f64) as i32;
        let col = colormap(1.0 - k as f64 / (rows - 1) as f64);
        bar.draw(&Rectangle::new([(0, y0), (20, y1)], col.filled()))
            .map_err(e)?;
    }
    bar.draw(&Text::new(label.to_string(), (0, 0), (FONT, 14)))
        .map_err(e)?;
    for k in 0..COLOUR_BAR_TICKS {
        let s = k as f64 / (COLOUR_BAR_TICKS - 1) as f64;
        let y = top + ((1.0 - s) * bar_h as f64).round() as i32;
        bar.draw(&PathElement::new(
            vec![(20, y), (26, y)],
            BLACK.stroke_width(1),
        ))
        .map_err(e)?;
        bar.draw(&Text::new(sig3(lo + s * span), (29, y - 7), (FONT, 14)))
            .map_err(e)?;
    }
    let _ = w;
    root.present().map_err(e)?;
    Ok(())
}

/// A nodal field over the r-z section (NaN drawn grey) with a colour bar, as `base.png` and
/// `base.svg`; `label` names the field and its unit.
pub fn write_field(
    f: &Frame,
    values: &[f64],
    base: &Path,
    title: &str,
    label: &str,
) -> Result<(), String> {
    register_font();
    let (png_tmp, svg_tmp) = temp_names(base);
    // the section in the left FIELD_PLOT_PX of the picture, to equal scale where it fits
    let (h, stretch) = section_panel_height(FIELD_PLOT_PX, extent([f]));
    // a flat splat gets the colour bar's height, and its z the stretch that adds
    let used = h.max(FIELD_MIN_HEIGHT_PX);
    let outside = SECTION_MARGIN_PX + SECTION_X_LABEL_PX + SECTION_CAPTION_PX;
    let stretch = stretch * (used - outside) as f64 / (h - outside) as f64;
    let title = with_stretch(title, stretch);
    let size = (FIELD_PLOT_PX + FIELD_BAR_PX, used);
    draw_field(
        BitMapBackend::new(&png_tmp, size).into_drawing_area(),
        f,
        values,
        &title,
        label,
    )?;
    draw_field(
        SVGBackend::new(&svg_tmp, size).into_drawing_area(),
        f,
        values,
        &title,
        label,
    )?;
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
            let (h, stretch) = section_panel_height(w, ext);
            let plot_h = (h - SECTION_MARGIN_PX - SECTION_X_LABEL_PX - SECTION_CAPTION_PX) as f64;
            let px_per_um_r = plot_w / (ext.0 * 1.03);
            let px_per_um_z = plot_h / (ext.1 * 1.08);
            assert!(
                (px_per_um_z / px_per_um_r - 1.0).abs() < 0.01,
                "{ext:?}: {h}"
            );
            assert!((stretch - 1.0).abs() < 0.01, "{stretch}");
        }
        let (h, stretch) = section_panel_height(w, (40.0, 0.5));
        assert_eq!(h, SECTION_PANEL_PX.0);
        assert!(stretch > 5.0, "{stretch}");
    }
}

#[cfg(test)]
mod colour_bar_tests {
    use super::*;

    /// A field from 0 to 8 on one P2 triangle: the SVG's colour bar labels the ends and the
    /// three ticks between them (2, 4, 6), not only the ends.
    #[test]
    fn the_colour_bar_has_ticks_between_its_ends() {
        let frame = Frame {
            t_s: 0.0,
            nodes_m: vec![
                [0.0, 0.0],
                [1e-5, 0.0],
                [0.0, 1e-5],
                [5e-6, 0.0],
                [5e-6, 5e-6],
                [0.0, 5e-6],
            ],
            triangles_p2: vec![[0, 1, 2, 3, 4, 5]],
            velocity_m_s: vec![[0.0, 0.0]; 6],
            temperature_k: vec![3000.0; 6],
            in_contact: vec![false; 6],
            viscosity_Pa_s: vec![1.0],
            solidus_K: 2880.0,
            liquidus_K: 2980.0,
            unmelted: None,
            solidification_time_s: None,
        };
        let values = [0.0, 8.0, 4.0, 4.0, 6.0, 2.0];
        let dir = std::env::temp_dir().join(format!("plot-ticks-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        write_field(&frame, &values, &dir.join("field"), "ticks", "v").unwrap();
        let svg = std::fs::read_to_string(dir.join("field.svg")).unwrap();
        // the texts of the drawing (plotters writes each on its own line inside <text>)
        let texts: Vec<&str> = svg
            .split("<text")
            .skip(1)
            .filter_map(|t| t.split_once('>').map(|(_, rest)| rest))
            .filter_map(|t| t.split("</text>").next())
            .map(str::trim)
            .collect();
        for label in ["0", "2", "4", "6", "8"] {
            assert!(texts.contains(&label), "no tick label {label}: {texts:?}");
        }
    }
}
