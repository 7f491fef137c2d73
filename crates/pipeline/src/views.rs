//! The pictures of one scene: the impact's views (VTK series, ξ(t), the meshes, the unmelted
//! core, the solidification map) and a flight particle's charts (its temperature at impact,
//! the gas it saw), each written into the scene's directory.

use crate::fields::{write_field, write_states};
use crate::plot::{write_chart, Chart, Series, Style};
use crate::sections::{write_mesh, write_mesh_snapshots};
use crate::vtk::{write_series, Run};
use flight::run::{Case, Gas};
use impact::io::output::ImpactLine;
use impact::io::record::Frame;
use std::path::{Path, PathBuf};

/// The solidus and liquidus as dashed levels over r in [0, `rmax`]; one level for a pure
/// material, whose two coincide.
fn melting_levels(m: &flight::Material, rmax: f64) -> Vec<Series> {
    let level = |name: String, t: f64| Series {
        name,
        points: vec![(0.0, t), (rmax, t)],
        style: Style::Dashed,
    };
    if m.solidus_K == m.liquidus_K {
        vec![level(
            format!("solidus = liquidus {} K", m.solidus_K),
            m.solidus_K,
        )]
    } else {
        vec![
            level(format!("solidus {} K", m.solidus_K), m.solidus_K),
            level(format!("liquidus {} K", m.liquidus_K), m.liquidus_K),
        ]
    }
}

/// A flight particle's charts in `dir`: its radial temperature at impact beside the solidus
/// and liquidus (`temperature-at-impact`) and, on a jet, the gas it saw on its path
/// (`gas-history`, the searched path of an inverse flight). Returns the files written.
pub(crate) fn write_flight_charts(
    name: &str,
    case: &Case,
    p: &flight::profile::Profile,
    gas_seen: &flight::history::GasHistory,
    dir: &Path,
) -> Result<Vec<PathBuf>, String> {
    let mut files = vec![];
    let r: Vec<(f64, f64)> = p
        .radius_m
        .iter()
        .zip(&p.temperature_K)
        .map(|(r, t)| (r * 1e6, *t))
        .collect();
    let rmax = p.diameter_m * 0.5e6;
    let chart = Chart {
        title: format!(
            "Temperature at impact, {} (melted {:.0} %)",
            name,
            100.0 * p.melted_fraction
        ),
        x_label: "r (µm)".into(),
        y_label: "T (K)".into(),
        log_x: false,
        log_y: false,
        series: [Series {
            name: "T(r)".into(),
            points: r,
            style: Style::Line,
        }]
        .into_iter()
        .chain(melting_levels(&case.material, rmax))
        .collect(),
    };
    write_chart(&chart, &dir.join("temperature-at-impact"))?;
    files.extend([
        dir.join("temperature-at-impact.png"),
        dir.join("temperature-at-impact.svg"),
    ]);
    // the gas the particle saw, on its own path (the searched one of an inverse flight)
    if let (Gas::Jet { .. }, h) = (&case.gas, gas_seen) {
        let chart = Chart {
            title: format!(
                "Gas temperature seen in flight, {} (path offset {:.3} mm)",
                name,
                p.offset_m.unwrap_or(0.0) * 1e3
            ),
            x_label: "t (ms)".into(),
            y_label: "T_gas (K)".into(),
            log_x: false,
            log_y: false,
            series: vec![Series {
                name: "T_gas(t)".into(),
                points: h
                    .t_s
                    .iter()
                    .zip(&h.t_gas_k)
                    .map(|(t, g)| (t * 1e3, *g))
                    .collect(),
                style: Style::Line,
            }],
        };
        write_chart(&chart, &dir.join("gas-history"))?;
        files.extend([dir.join("gas-history.png"), dir.join("gas-history.svg")]);
    }
    Ok(files)
}

/// The VTK series and the impact charts of a finite-element result line with frames: `xi`,
/// `mesh-final`, `mesh-snapshots`, `unmelted-core`, `solidification-time`, titled with the
/// scene's `name`, the reference's ξ (when given) drawn on the ξ chart; with the number of
/// frames written.
pub(crate) fn write_impact_views(
    line: &ImpactLine,
    name: &str,
    reference: Option<&serde_json::Value>,
    dir: &Path,
) -> Result<(Vec<PathBuf>, usize), String> {
    let mut files = vec![];
    let run = Run::from_line(line).map_err(|e| format!("impact frames: {e}"))?;
    files.extend(write_series(&run.frames, 24, dir, name)?);
    // charts
    let fem = line.outcome.result().and_then(|r| r.fem());
    let xi_points: Vec<(f64, f64)> = fem
        .map(|f| f.xi_history.iter().map(|p| (p[0] * 1e6, p[1])).collect())
        .unwrap_or_default();
    let mut series = vec![Series {
        name: format!("{} (simulation)", name),
        points: xi_points.clone(),
        style: Style::Line,
    }];
    if let Some(x) = reference.and_then(|r| r.get("xi")).and_then(|x| x.as_f64()) {
        let t_end = xi_points.last().map_or(1.0, |p| p.0);
        series.push(Series {
            name: format!("paper: ξ = {x}"),
            points: vec![(0.0, x), (t_end, x)],
            style: Style::Dashed,
        });
    }
    let xi_chart = Chart {
        title: format!("Spreading of {}", name),
        x_label: "t (µs)".into(),
        y_label: "ξ = 2 r_max / d".into(),
        log_x: false,
        log_y: false,
        series,
    };
    write_chart(&xi_chart, &dir.join("xi"))?;
    files.extend([dir.join("xi.png"), dir.join("xi.svg")]);
    let last = run.frames.last().expect("a run has frames");
    write_mesh(
        last,
        &dir.join("mesh-final"),
        &format!("{} at t = {:.3} µs", name, last.t_s * 1e6),
    )?;
    files.extend([dir.join("mesh-final.png"), dir.join("mesh-final.svg")]);
    // the spreading on common axes: the frames nearest to 0, 0.1, 0.3 and 1 of the spreading
    // time (most of the change is early; the frames after spreading repeat the final shape)
    let spreading: Vec<&Frame> = {
        let t_end = fem
            .and_then(|f| f.t_spread_s)
            .or(line.outcome.failure().and_then(|f| f.last_good_t_s))
            .unwrap_or(0.0);
        let mut picks: Vec<&Frame> = vec![];
        for share in [0.0, 0.1, 0.3, 1.0] {
            let nearest = run
                .frames
                .iter()
                .filter(|f| f.t_s <= t_end * (1.0 + 1e-9))
                .min_by(|a, b| {
                    (a.t_s - share * t_end)
                        .abs()
                        .total_cmp(&(b.t_s - share * t_end).abs())
                });
            if let Some(f) = nearest {
                if !picks.iter().any(|p| std::ptr::eq(*p, f)) {
                    picks.push(f);
                }
            }
        }
        picks
    };
    if spreading.len() > 1 {
        write_mesh_snapshots(&spreading, &dir.join("mesh-snapshots"), name)?;
        files.extend([
            dir.join("mesh-snapshots.png"),
            dir.join("mesh-snapshots.svg"),
        ]);
    }
    // Fig. 15: the unmelted core under the splat (particles partly solid at impact)
    let unmelted: Vec<bool> = last.unmelted_marker().iter().map(|&u| u > 0.0).collect();
    if unmelted.contains(&true) {
        write_states(
            last,
            &unmelted,
            &dir.join("unmelted-core"),
            &format!("{}: the material unmelted at impact", name),
            ["unmelted at impact", "molten at impact"],
        )?;
        files.extend([dir.join("unmelted-core.png"), dir.join("unmelted-core.svg")]);
    }
    // Fig. 10: when each point of the splat fell below the solidus (thermal runs)
    let times_us: Vec<f64> = last
        .solidification_times()
        .iter()
        .map(|t| t * 1e6)
        .collect();
    if times_us.iter().any(|t| t.is_finite()) {
        write_field(
            last,
            &times_us,
            &dir.join("solidification-time"),
            &format!("{}: solidification time (grey: unmelted or molten)", name),
            "t (µs)",
        )?;
        files.extend([
            dir.join("solidification-time.png"),
            dir.join("solidification-time.svg"),
        ]);
    }
    Ok((files, run.frames.len()))
}
