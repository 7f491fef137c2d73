//! Charts as PNG and SVG, pure Rust (plotters with the embedded DejaVu Sans font: no system
//! fonts needed): line and point series on linear or logarithmic axes. The drawings of the r-z
//! section (meshes, fields) are in [`crate::sections`], on the helpers here (font, atomic
//! writes, labels).

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

pub(crate) const FONT: &str = "sans-serif";

pub(crate) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
            .unwrap_or_else(|_| panic!("the embedded DejaVu Sans font is valid"));
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    Line,
    Dashed,
    /// Short dashes, tighter: a third line style beside `Line` and `Dashed`.
    Dotted,
    Points,
}

#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
}

/// A chart: title, axis labels (with units), log axes or not, its series.
#[derive(Debug, Clone)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
}

fn color(k: usize) -> RGBColor {
    const C: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(140, 86, 75),
        RGBColor(23, 190, 207),
        RGBColor(127, 127, 127),
    ];
    C[k % C.len()]
}

/// Range of the values with 5 % padding.
fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-12 * hi.abs().max(1e-300));
    (lo - pad, hi + pad)
}

/// How many labels to ask of an axis over `(lo, hi)`: on a logarithmic one (values in log10)
/// one per decade, so that plotters' 1-2-5 steps land on the decades (asking for more put
/// labels at half decades, "3.16"); ten on a linear one, plotters' default.
fn label_count((lo, hi): (f64, f64), log: bool) -> usize {
    if log {
        ((hi - lo).floor() as usize + 1).clamp(2, 10)
    } else {
        10
    }
}

/// Three significant digits, without trailing zeros.
pub(crate) fn sig3(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    // very small or large values in scientific notation (a label stays short)
    if !(1e-3..1e6).contains(&v.abs()) {
        let s = format!("{v:.2e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}");
    }
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, c: &Chart) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    // logarithmic axes: the chart is drawn in log10 of the values on linear axes whose labels
    // show the values (plotters' own log axes drop every label within one decade)
    let tx = |v: f64| if c.log_x { v.log10() } else { v };
    let ty = |v: f64| if c.log_y { v.log10() } else { v };
    let keep = |p: &(f64, f64)| {
        p.0.is_finite() && p.1.is_finite() && (!c.log_x || p.0 > 0.0) && (!c.log_y || p.1 > 0.0)
    };
    let series: Vec<Vec<(f64, f64)>> = c
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter(|p| keep(p))
                .map(|p| (tx(p.0), ty(p.1)))
                .collect()
        })
        .collect();
    let xs = bounds(series.iter().flatten().map(|p| p.0));
    let ys = bounds(series.iter().flatten().map(|p| p.1));
    let fx = |v: &f64| {
        if c.log_x {
            sig3(10f64.powf(*v))
        } else {
            sig3(*v)
        }
    };
    let fy = |v: &f64| {
        if c.log_y {
            sig3(10f64.powf(*v))
        } else {
            sig3(*v)
        }
    };
    let x_desc = if c.log_x {
        format!("{} (log scale)", c.x_label)
    } else {
        c.x_label.clone()
    };
    let y_desc = if c.log_y {
        format!("{} (log scale)", c.y_label)
    } else {
        c.y_label.clone()
    };
    // the legend in a panel of its own, right of the axes, so it never hides a curve
    let (plot_area, legend_area) = root.split_horizontally(root.dim_in_pixel().0 - LEGEND_PX);
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(&c.title, (FONT, 22))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_labels(label_count(xs, c.log_x))
        .y_labels(label_count(ys, c.log_y))
        .x_desc(x_desc.as_str())
        .y_desc(y_desc.as_str())
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .draw()
        .map_err(e)?;
    let colours = series_colours(c);
    for ((s, pts), &col) in c.series.iter().zip(series).zip(&colours) {
        match s.style {
            Style::Line => chart
                .draw_series(LineSeries::new(pts, col.stroke_width(2)))
                .map_err(e)?,
            Style::Dashed => chart
                .draw_series(DashedLineSeries::new(pts, 8, 5, col.stroke_width(2)))
                .map_err(e)?,
            Style::Dotted => chart
                .draw_series(DashedLineSeries::new(pts, 2, 4, col.stroke_width(2)))
                .map_err(e)?,
            Style::Points => chart
                .draw_series(pts.into_iter().map(|p| Circle::new(p, 5, col.filled())))
                .map_err(e)?,
        };
    }
    draw_legend(&legend_area, c, &colours)?;
    root.present().map_err(e)?;
    Ok(())
}

/// Width of the legend panel right of a chart's axes (px).
const LEGEND_PX: u32 = 250;
/// Characters of a legend entry per line (longer names wrap).
const LEGEND_LINE_CHARS: usize = 33;

/// One colour per group of series: series whose names agree up to the first ", " (the case:
/// "axis, jet A" and "axis, jet B") share a colour when their styles (line, dashes, dots,
/// points) tell them apart; otherwise, and for other names, each series takes the next colour.
fn series_colours(c: &Chart) -> Vec<RGBColor> {
    let group = |s: &Series| s.name.split(", ").next().unwrap_or(&s.name).to_string();
    let styles_differ = |g: &str| {
        let mut seen = vec![];
        for s in c.series.iter().filter(|s| group(s) == g) {
            if seen.contains(&s.style) {
                return false;
            }
            seen.push(s.style);
        }
        true
    };
    let mut keys: Vec<String> = vec![];
    c.series
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let g = group(s);
            let key = if s.name.contains(", ") && styles_differ(&g) {
                g
            } else {
                format!("{i}:{}", s.name)
            };
            let k = keys.iter().position(|x| *x == key).unwrap_or_else(|| {
                keys.push(key);
                keys.len() - 1
            });
            color(k)
        })
        .collect()
}

/// The legend: each series' sample (its colour and style) and its name, wrapped, top down.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &Chart,
    colours: &[RGBColor],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let style = TextStyle::from((FONT, 14).into_font()).color(&BLACK);
    let mut y = 48;
    for (s, &col) in c.series.iter().zip(colours) {
        let sample = match s.style {
            Style::Line => vec![((4, y + 7), (28, y + 7))],
            Style::Dashed => vec![((4, y + 7), (11, y + 7)), ((15, y + 7), (22, y + 7))],
            Style::Dotted => (0..5)
                .map(|i| ((4 + 6 * i, y + 7), (6 + 6 * i, y + 7)))
                .collect(),
            Style::Points => vec![],
        };
        for (a, b) in sample {
            area.draw(&PathElement::new(vec![a, b], col.stroke_width(3)))
                .map_err(e)?;
        }
        if matches!(s.style, Style::Points) {
            area.draw(&Circle::new((16, y + 7), 5, col.filled()))
                .map_err(e)?;
        }
        for line in wrap(&s.name, LEGEND_LINE_CHARS) {
            area.draw(&Text::new(line, (34, y), style.clone()))
                .map_err(e)?;
            y += 17;
        }
        y += 6;
    }
    Ok(())
}

/// `text` in lines of at most `width` characters, broken at spaces.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split(' ') {
        let last = lines.last_mut().expect("one line");
        if !last.is_empty() && last.chars().count() + 1 + word.chars().count() > width {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}

/// Temporary names of `base.png` and `base.svg` (the bitmap encoder picks its format from the
/// extension, so they end in .png and .svg).
pub(crate) fn temp_names(base: &Path) -> (PathBuf, PathBuf) {
    (
        base.with_extension("tmp.png"),
        base.with_extension("tmp.svg"),
    )
}

/// Renames the drawn temporary files to `base.png` and `base.svg`.
pub(crate) fn publish(base: &Path, png_tmp: PathBuf, svg_tmp: PathBuf) -> Result<(), String> {
    for (t, ext) in [(png_tmp, "png"), (svg_tmp, "svg")] {
        let to = base.with_extension(ext);
        std::fs::rename(&t, &to).map_err(|m| format!("{}: {m}", to.display()))?;
    }
    Ok(())
}

/// Writes `base.png` and `base.svg` (each through a temporary file and a rename).
pub fn write_chart(c: &Chart, base: &Path) -> Result<(), String> {
    register_font();
    let size = (900 + LEGEND_PX, 600);
    let (png, svg) = (base.with_extension("png"), base.with_extension("svg"));
    let (png_tmp, svg_tmp) = temp_names(base);
    draw(BitMapBackend::new(&png_tmp, size).into_drawing_area(), c)
        .map_err(|m| format!("{}: {m}", png.display()))?;
    draw(SVGBackend::new(&svg_tmp, size).into_drawing_area(), c)
        .map_err(|m| format!("{}: {m}", svg.display()))?;
    publish(base, png_tmp, svg_tmp)
}
