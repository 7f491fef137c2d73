//! The population's charts, PNG and SVG (`plot`'s font and atomic writes):
//! `xi-histogram`, `melted-fraction-histogram` (share of particles per bin),
//! `xi-diameter` (ξ against d, one colour per melted-fraction class) and
//! `deposited-volume-by-state` (share of the deposited volume).

use super::row::{Row, State};
use crate::plot::{publish, register_font, temp_names, write_chart, Chart, Series, Style, FONT};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Bins of a histogram.
pub const HISTOGRAM_BINS: usize = 30;

/// A bar: its left and right edges on the x axis, its height, and its label (categorical
/// charts label the bar, histograms their axis).
struct Bar {
    lo: f64,
    hi: f64,
    value: f64,
    label: Option<String>,
}

struct Bars {
    title: String,
    x_label: String,
    y_label: String,
    bars: Vec<Bar>,
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, c: &Bars) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let x0 = c.bars.iter().map(|b| b.lo).fold(f64::INFINITY, f64::min);
    let x1 = c
        .bars
        .iter()
        .map(|b| b.hi)
        .fold(f64::NEG_INFINITY, f64::max);
    let (x0, x1) = if x0.is_finite() && x1 > x0 {
        (x0, x1)
    } else {
        (0.0, 1.0)
    };
    let top = c
        .bars
        .iter()
        .map(|b| b.value)
        .fold(0.0, f64::max)
        .max(1e-12)
        * 1.08;
    let categorical = c.bars.iter().all(|b| b.label.is_some());
    let mut chart = ChartBuilder::on(&root)
        .caption(&c.title, (FONT, 22))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, 0.0..top)
        .map_err(e)?;
    let label_of = |x: &f64| {
        if categorical {
            c.bars
                .iter()
                .find(|b| (b.lo..b.hi).contains(x))
                .and_then(|b| b.label.clone())
                .unwrap_or_default()
        } else {
            crate::plot::sig3(*x)
        }
    };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(c.x_label.as_str())
        .y_desc(c.y_label.as_str())
        .x_label_formatter(&label_of)
        .y_label_formatter(&|v| crate::plot::sig3(*v))
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17));
    if categorical {
        // the categories are written over their bars (axis labels land on round numbers)
        mesh.x_labels(0).disable_x_mesh();
    }
    mesh.draw().map_err(e)?;
    let fill = RGBColor(31, 119, 180);
    chart
        .draw_series(c.bars.iter().map(|b| {
            let pad = if categorical {
                0.15 * (b.hi - b.lo)
            } else {
                0.0
            };
            Rectangle::new([(b.lo + pad, 0.0), (b.hi - pad, b.value)], fill.filled())
        }))
        .map_err(e)?;
    if categorical {
        // the value over each bar
        chart
            .draw_series(c.bars.iter().map(|b| {
                Text::new(
                    format!(
                        "{}: {:.1} %",
                        b.label.as_deref().unwrap_or(""),
                        100.0 * b.value
                    ),
                    (b.lo + 0.2 * (b.hi - b.lo), b.value + 0.02 * top),
                    (FONT, 15).into_font(),
                )
            }))
            .map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

fn write_bars(c: &Bars, base: &Path) -> Result<(), String> {
    register_font();
    let size = (900, 600);
    let (png_tmp, svg_tmp) = temp_names(base);
    draw(BitMapBackend::new(&png_tmp, size).into_drawing_area(), c)
        .map_err(|m| format!("{}: {m}", base.display()))?;
    draw(SVGBackend::new(&svg_tmp, size).into_drawing_area(), c)
        .map_err(|m| format!("{}: {m}", base.display()))?;
    publish(base, png_tmp, svg_tmp)
}

/// Share of `values` per bin of [lo, hi] (HISTOGRAM_BINS bins; the last includes hi).
fn histogram(values: &[f64], lo: f64, hi: f64) -> Vec<Bar> {
    let width = (hi - lo) / HISTOGRAM_BINS as f64;
    let mut counts = vec![0usize; HISTOGRAM_BINS];
    for v in values {
        let k = (((v - lo) / width).floor().max(0.0) as usize).min(HISTOGRAM_BINS - 1);
        counts[k] += 1;
    }
    let n = values.len().max(1) as f64;
    counts
        .iter()
        .enumerate()
        .map(|(k, c)| Bar {
            lo: lo + k as f64 * width,
            hi: lo + (k + 1) as f64 * width,
            value: *c as f64 / n,
            label: None,
        })
        .collect()
}

/// The melted-fraction classes of `xi-diameter`.
const MELTED_CLASSES: [(f64, f64, &str); 4] = [
    (0.0, 0.3, "melted fraction < 0.3"),
    (0.3, 0.7, "melted fraction 0.3-0.7"),
    (0.7, 0.99, "melted fraction 0.7-0.99"),
    (0.99, 1.01, "melted fraction >= 0.99"),
];

/// Writes the four charts into `out`.
pub fn write(out: &Path, name: &str, rows: &[Row]) -> Result<(), String> {
    let deposited: Vec<&Row> = rows.iter().filter(|r| r.deposited()).collect();
    let xi: Vec<f64> = deposited.iter().filter_map(|r| r.xi).collect();
    let (lo, hi) = xi
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        });
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    };
    if !xi.is_empty() {
        write_bars(
            &Bars {
                title: format!("{name}: spread factor of {} splats", xi.len()),
                x_label: "ξ = D_splat / d".into(),
                y_label: "share of the splats".into(),
                bars: histogram(&xi, lo, hi),
            },
            &out.join("xi-histogram"),
        )?;
    }
    let melted: Vec<f64> = rows.iter().filter_map(|r| r.melted_fraction).collect();
    write_bars(
        &Bars {
            title: format!(
                "{name}: melted fraction at impact, {} particles",
                melted.len()
            ),
            x_label: "melted fraction (volume above the solidus)".into(),
            y_label: "share of the particles".into(),
            bars: histogram(&melted, 0.0, 1.0),
        },
        &out.join("melted-fraction-histogram"),
    )?;
    let series = MELTED_CLASSES
        .iter()
        .map(|(a, b, label)| Series {
            name: (*label).into(),
            points: deposited
                .iter()
                .filter(|r| r.melted_fraction.is_some_and(|m| (*a..*b).contains(&m)))
                .filter_map(|r| r.xi.map(|x| (r.diameter_m * 1e6, x)))
                .collect(),
            style: Style::Points,
        })
        .filter(|s| !s.points.is_empty())
        .collect();
    write_chart(
        &Chart {
            title: format!("{name}: spread factor against diameter"),
            x_label: "particle diameter d (µm)".into(),
            y_label: "ξ".into(),
            log_x: false,
            log_y: false,
            series,
        },
        &out.join("xi-diameter"),
    )?;
    let volume: f64 = deposited.iter().map(|r| r.volume_m3()).sum();
    let states = [State::Melted, State::PartlyMelted];
    write_bars(
        &Bars {
            title: format!("{name}: deposited volume by particle state"),
            x_label: "state at impact".into(),
            y_label: "share of the deposited volume".into(),
            bars: states
                .iter()
                .enumerate()
                .map(|(k, s)| Bar {
                    lo: k as f64,
                    hi: k as f64 + 1.0,
                    value: deposited
                        .iter()
                        .filter(|r| r.state == *s)
                        .map(|r| r.volume_m3())
                        .sum::<f64>()
                        / volume.max(f64::MIN_POSITIVE),
                    label: Some(s.name().into()),
                })
                .collect(),
        },
        &out.join("deposited-volume-by-state"),
    )
}
