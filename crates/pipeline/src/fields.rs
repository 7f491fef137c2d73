//! Nodal fields over the r-z section as PNG and SVG: a field with a colour bar (the
//! solidification time), and a two-valued marker (the unmelted core) in two colours with a
//! legend. On the section axes of [`crate::sections`], to equal scale where that fits.

use crate::plot::{publish, register_font, sig3, temp_names, FONT};
use crate::sections::{
    extent, node_um, section_axes, section_panel_height, with_stretch, SECTION_OUTSIDE_PX,
    SECTION_PANEL_PX,
};
use crate::vtk::Frame;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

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

/// Width of a field chart's section (px), of its colour bar or legend beside it, and the least
/// height (the colour bar needs it).
const FIELD_PLOT_PX: u32 = 880;
const FIELD_BAR_PX: u32 = 120;
const FIELD_LEGEND_PX: u32 = 220;
const FIELD_MIN_HEIGHT_PX: u32 = 400;

/// The height of a field chart and the stretch of its z: the section in the left
/// `FIELD_PLOT_PX`, to equal scale where it fits; a flat splat gets the colour bar's height,
/// and its z the stretch that adds.
fn field_height(f: &Frame) -> (u32, f64) {
    let (h, stretch) = section_panel_height(FIELD_PLOT_PX, extent([f]), SECTION_PANEL_PX);
    let used = h.max(FIELD_MIN_HEIGHT_PX);
    let outside = SECTION_OUTSIDE_PX;
    (
        used,
        stretch * (used - outside) as f64 / (h - outside) as f64,
    )
}

/// The section of `f` on `area`, each P2 triangle as its four corner/mid-node sub-triangles,
/// each filled with `colour` of its three nodes.
fn fill_section<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    f: &Frame,
    title: &str,
    colour: &dyn Fn([usize; 3]) -> RGBColor,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let mut chart = section_axes(area, extent([f]), title)?;
    let p = |i: usize| node_um(f, i);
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
            sub(t).map(|s| Polygon::new(vec![p(s[0]), p(s[1]), p(s[2])], colour(s).filled()))
        }))
        .map_err(e)?;
    Ok(())
}

/// The colour bar of `colormap` from `lo` to `lo + span` on `bar`: the field's name above it,
/// `COLOUR_BAR_TICKS` ticks with their values.
fn draw_colour_bar<DB: DrawingBackend>(
    bar: &DrawingArea<DB, Shift>,
    lo: f64,
    span: f64,
    label: &str,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let bar = bar.margin(60, 60, 10, 30);
    let h = bar.dim_in_pixel().1;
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
    Ok(())
}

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
    // each sub-triangle by the mean of its nodes' values (grey where undefined)
    fill_section(&plot, f, title, &|s| {
        let v = (values[s[0]] + values[s[1]] + values[s[2]]) / 3.0;
        if v.is_finite() {
            colormap((v - lo) / span)
        } else {
            RGBColor(190, 190, 190)
        }
    })?;
    draw_colour_bar(&bar, lo, span, label)?;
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
    let (h, stretch) = field_height(f);
    let title = with_stretch(title, stretch);
    let size = (FIELD_PLOT_PX + FIELD_BAR_PX, h);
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

/// The colours of a two-valued marker: the marked state (blue), the other (orange); told apart
/// also by readers who do not see red and green apart, and in grey.
const STATE_COLOURS: [RGBColor; 2] = [RGBColor(0, 114, 178), RGBColor(230, 159, 0)];

/// The legend of the two states: a swatch of each colour and its name, top down.
fn draw_state_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    names: [&str; 2],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let style = TextStyle::from((FONT, 15).into_font()).color(&BLACK);
    for (k, (name, colour)) in names.iter().zip(STATE_COLOURS).enumerate() {
        let y = 60 + 28 * k as i32;
        area.draw(&Rectangle::new([(10, y), (30, y + 16)], colour.filled()))
            .map_err(e)?;
        area.draw(&Rectangle::new(
            [(10, y), (30, y + 16)],
            BLACK.stroke_width(1),
        ))
        .map_err(e)?;
        area.draw(&Text::new(name.to_string(), (38, y), style.clone()))
            .map_err(e)?;
    }
    Ok(())
}

fn draw_states<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    f: &Frame,
    marked: &[bool],
    title: &str,
    names: [&str; 2],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (plot, legend) = root.split_horizontally(FIELD_PLOT_PX);
    // each sub-triangle by the state of most of its three nodes
    fill_section(&plot, f, title, &|s| {
        let marked_nodes = s.iter().filter(|&&i| marked[i]).count();
        STATE_COLOURS[usize::from(marked_nodes < 2)]
    })?;
    draw_state_legend(&legend, names)?;
    root.present().map_err(e)?;
    Ok(())
}

/// A two-valued nodal marker over the r-z section in two colours with a legend, as `base.png`
/// and `base.svg`: `names` are the marked state's and the other's (a sub-element takes the
/// state of most of its nodes).
pub fn write_states(
    f: &Frame,
    marked: &[bool],
    base: &Path,
    title: &str,
    names: [&str; 2],
) -> Result<(), String> {
    register_font();
    let (png_tmp, svg_tmp) = temp_names(base);
    let (h, stretch) = field_height(f);
    let title = with_stretch(title, stretch);
    let size = (FIELD_PLOT_PX + FIELD_LEGEND_PX, h);
    draw_states(
        BitMapBackend::new(&png_tmp, size).into_drawing_area(),
        f,
        marked,
        &title,
        names,
    )?;
    draw_states(
        SVGBackend::new(&svg_tmp, size).into_drawing_area(),
        f,
        marked,
        &title,
        names,
    )?;
    publish(base, png_tmp, svg_tmp)
}

#[cfg(test)]
mod field_tests {
    use super::*;

    /// A field from 0 to 8 on one P2 triangle: the SVG's colour bar labels the ends and the
    /// three ticks between them (2, 4, 6), not only the ends.
    /// One P2 triangle with a corner at the origin, sides 10 µm.
    fn one_triangle() -> Frame {
        Frame {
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
        }
    }

    /// The texts of an SVG drawing (plotters writes each on its own line inside <text>).
    fn texts(svg: &str) -> Vec<&str> {
        svg.split("<text")
            .skip(1)
            .filter_map(|t| t.split_once('>').map(|(_, rest)| rest))
            .filter_map(|t| t.split("</text>").next())
            .map(str::trim)
            .collect()
    }

    /// A field from 0 to 8 on one P2 triangle: the SVG's colour bar labels the ends and the
    /// three ticks between them (2, 4, 6), not only the ends.
    #[test]
    fn the_colour_bar_has_ticks_between_its_ends() {
        let values = [0.0, 8.0, 4.0, 4.0, 6.0, 2.0];
        let dir = std::env::temp_dir().join(format!("plot-ticks-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        write_field(&one_triangle(), &values, &dir.join("field"), "ticks", "v").unwrap();
        let svg = std::fs::read_to_string(dir.join("field.svg")).unwrap();
        let texts = texts(&svg);
        for label in ["0", "2", "4", "6", "8"] {
            assert!(texts.contains(&label), "no tick label {label}: {texts:?}");
        }
    }

    /// A two-valued marker is drawn in its two colours with a legend naming both states, and
    /// no colour bar (no tick between 0 and 1).
    #[test]
    fn a_two_valued_marker_has_a_legend_not_a_colour_bar() {
        let marked = [true, true, false, true, false, false];
        let dir = std::env::temp_dir().join(format!("plot-states-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let names = ["unmelted at impact", "molten at impact"];
        write_states(
            &one_triangle(),
            &marked,
            &dir.join("states"),
            "states",
            names,
        )
        .unwrap();
        let svg = std::fs::read_to_string(dir.join("states.svg")).unwrap();
        let texts = texts(&svg);
        for name in names {
            assert!(texts.contains(&name), "no legend entry {name}: {texts:?}");
        }
        assert!(!texts.contains(&"0.5"), "a colour bar: {texts:?}");
        for RGBColor(r, g, b) in STATE_COLOURS {
            let fill = format!("#{r:02X}{g:02X}{b:02X}");
            assert!(svg.contains(&fill), "no fill {fill}");
        }
    }
}
