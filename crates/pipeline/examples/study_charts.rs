//! The charts of the studies, from their committed tables (`scripts/study_charts.sh` reruns the
//! studies first):
//! - `flight-work-precision`: time error (against the same cells at 0.001 K) versus CPU time,
//!   per case and scheme at the default cell count, one point per step tolerance; the default
//!   marked (`data/studies/flight/flight-work-precision.csv`, `flight study`);
//! - `flight-apparent-capacity-failure`: latent heat lost against the mushy band's width, per
//!   method and fixed step (`flight-apparent-capacity-failure.csv`);
//! - `impact-work-precision`: relative error of ξ and of t_s against the finest run (d/48, C = 0.1) versus
//!   wall time, per Courant number over the initial mesh d/12 … d/32; the default (d/24, C =
//!   0.2) marked (`data/studies/impact-convergence.csv`);
//! - `model-errors-re`: madejski, fit and fem-isothermal against the thermal solver over Table III
//!   n = 1-10 (`impact-table3-thermal.csv`, `impact-table3-isothermal.csv`);
//! - `flight-lumped-error`: the lumped particle's mean-temperature error against radial
//!   conduction versus the largest Biot number, with its estimate 1.5 Bi
//!   (`flight/flight-lumped.csv`);
//! - `impact-penalty-contact`: the flow solve's forward-error estimate and the contact miss
//!   against the penalty factors, with the thresholds that stop a run, and the change of ξ
//!   (`impact-penalty.csv`, `impact-contact.csv`);
//! - `impact-remesh-angle`: remeshes per step and wall time against the remeshing threshold
//!   (`impact-remesh-angle.csv`);
//! - `model-errors-grid`: every reduced model against the thermal solver over Re 300-5000 ×
//!   melted fraction 0.36-1 (`impact-model-grid.csv`, `scripts/impact_model_grid.py`), points
//!   outside a model's stated range left out;
//! - `flight-profiles-at-impact`: the radial temperature of the 40 µm particle at impact on the
//!   axis and on the paths searched for 83 % and 36 % melted, through the shipped jet (the gas
//!   at the substrate within Table II) and through one that stays hot up to the substrate,
//!   beside what the paper's Fig. 14 and Table IV say of them: the melted boundary at
//!   r/R = (1 − A)^⅓ (`flight-shell-state.csv`, `scripts/flight_shell_state.py`);
//! - `population-cost`: wall time of the shipped powder's particles (N = 1000, two cores)
//!   against the impact tolerance, on one emulator grid, beside the grid's own cost
//!   (`population-cost.csv`, `scripts/population_cost.py`; the grid's measured once,
//!   `POPULATION_GRID_WALL_S`).
//!
//! ```text
//! cargo run --release -p pipeline --example study_charts -- docs
//! ```

use impact::physics::reduced::{fit_xi, madejski_xi};
use pipeline::plot::{write_chart, Chart, Series, Style};
use std::collections::HashMap;
use std::path::Path;

/// One row of a study table: its values by column name.
type Row = HashMap<String, String>;

fn table(path: &str) -> Vec<Row> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty());
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

fn num(row: &Row, key: &str) -> Option<f64> {
    row.get(key).and_then(|v| v.parse().ok())
}

/// The points (`key`, `value`) of the rows of `t` that have both (`value` at least 1e-16, for
/// log axes).
fn column(t: &[Row], key: &str, value: &dyn Fn(&Row) -> Option<f64>) -> Vec<(f64, f64)> {
    t.iter()
        .filter_map(|r| Some((num(r, key)?, value(r)?.max(1e-16))))
        .collect()
}

/// A dashed line through `a` and `b`: a reference level or a stop threshold.
fn level(name: &str, a: (f64, f64), b: (f64, f64)) -> Series {
    Series {
        name: name.into(),
        points: vec![a, b],
        style: Style::Dashed,
    }
}

fn main() {
    let out = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "docs".into()));
    std::fs::create_dir_all(&out).unwrap();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/studies/");
    flight_work_precision_chart(root, &out);
    apparent_capacity_failure_chart(root, &out);
    impact_work_precision_chart(root, &out);
    lumped_error_chart(root, &out);
    penalty_contact_chart(root, &out);
    remesh_angle_chart(root, &out);
    shell_state_chart(root, &out);
    model_errors_re_chart(root, &out);
    model_errors_grid_chart(root, &out);
    population_cost_chart(root, &out);
    println!(
        "written the study charts (PNG and SVG) to {}/",
        out.display()
    );
}

/// `model-errors-re`: the error of ξ of madejski, the fit, the energy balance with freezing and
/// fem-isothermal against the thermal solver over Table III n = 1-10.
fn model_errors_re_chart(root: &str, out: &Path) {
    let thermal = table(&format!("{root}impact-table3-thermal.csv"));
    let isothermal = table(&format!("{root}impact-table3-isothermal.csv"));
    let (rho, sigma) = (5550.0, 0.5);
    let (mut madejski, mut fit, mut iso, mut balance) = (vec![], vec![], vec![], vec![]);
    for r in &thermal {
        let (Some(re), Some(xi), Some(d), Some(v)) =
            (num(r, "Re"), num(r, "xi"), num(r, "d_um"), num(r, "V_m_s"))
        else {
            continue;
        };
        let we = rho * v * v * d * 1e-6 / sigma;
        madejski.push((re, 100.0 * (madejski_xi(re, we) / xi - 1.0)));
        fit.push((re, 100.0 * (fit_xi(re) / xi - 1.0)));
        let eb = energy_balance_xi(root, r, re, we);
        balance.push((re, 100.0 * (eb / xi - 1.0)));
        if let Some(x) = isothermal
            .iter()
            .find(|i| i["n"] == r["n"])
            .and_then(|i| num(i, "xi"))
        {
            iso.push((re, 100.0 * (x / xi - 1.0)));
        }
    }
    let points = |name: &str, points| Series {
        name: name.into(),
        points,
        style: Style::Points,
    };
    let chart = Chart {
        title: "Reduced models against the thermal solver, Table III n = 1-10".into(),
        x_label: "Re".into(),
        y_label: "error of ξ (%)".into(),
        log_x: true,
        log_y: false,
        series: vec![
            points("madejski, eq. (1)", madejski),
            points("fit 0.925 Re^0.2, eq. (38)", fit),
            points("energy balance with freezing", balance),
            points("fem-isothermal", iso),
            level("zero", (300.0, 0.0), (6000.0, 0.0)),
        ],
    };
    write_chart(&chart, &out.join("model-errors-re")).unwrap();
}

/// ξ of the energy balance with freezing for the Table III row `r` (Reynolds `re`, Weber
/// `we`): the balance needs the case's contact coefficient and substrate temperature, read from
/// its scene.
fn energy_balance_xi(root: &str, r: &Row, re: f64, we: f64) -> f64 {
    let scene: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{root}../scenes/impact-table3-n{}.json", r["n"]))
            .unwrap(),
    )
    .unwrap();
    let freezing = impact::physics::reduced::Freezing {
        diameter_m: num(r, "d_um").unwrap() * 1e-6,
        velocity_m_s: num(r, "V_m_s").unwrap(),
        melt_temperature_K: num(r, "T0_K").unwrap(),
        material: flight::Material::zirconia(),
        alpha_c_W_m2K: scene["alpha_c_W_m2K"].as_f64().unwrap_or(1e6),
        substrate_temperature_K: scene["substrate_temperature_K"].as_f64().unwrap_or(1200.0),
    };
    let regime = impact::physics::reduced::Regime {
        reynolds: re,
        viscosity_Pa_s: f64::NAN, // not looked at by the balance
        viscosity_temperature_K: f64::NAN,
        weber: we,
        melted_fraction: 1.0,
        liquid_fraction: 1.0,
    };
    impact::physics::reduced::energy_balance_xi(&regime, &freezing).xi
}

/// `model-errors-grid`: every reduced model's error of ξ over Re × melted fraction, the points
/// outside a model's stated range left out.
fn model_errors_grid_chart(root: &str, out: &Path) {
    let grid = table(&format!("{root}impact-model-grid.csv"));
    let mut series: Vec<Series> = vec![];
    for model in ["madejski", "energy-balance", "fit", "decoupled"] {
        for a in ["0.36", "0.7", "1"] {
            let points: Vec<(f64, f64)> = grid
                .iter()
                .filter(|r| r["melted_fraction"] == a && r[&format!("{model}_valid")] == "True")
                .filter_map(|r| {
                    Some((
                        num(r, "reynolds_target")?,
                        100.0 * num(r, &format!("{model}_error"))?,
                    ))
                })
                .collect();
            if !points.is_empty() {
                series.push(Series {
                    name: format!("{model}, melted {a}"),
                    points,
                    style: Style::Points,
                });
            }
        }
    }
    series.push(level("zero", (250.0, 0.0), (6000.0, 0.0)));
    write_chart(
        &Chart {
            title: "Reduced models against the thermal solver (two samples: A and A(1+1e-5))"
                .into(),
            x_label: "Re of the melt".into(),
            y_label: "error of ξ (%)".into(),
            log_x: true,
            log_y: false,
            series,
        },
        &out.join("model-errors-grid"),
    )
    .unwrap();
}

/// `flight-work-precision`: the time schemes at the default cell count, enthalpy law: time
/// error (against the same cells at 0.001 K) versus CPU time, one point per step tolerance, the
/// default marked.
fn flight_work_precision_chart(root: &str, out: &Path) {
    let wp = table(&format!("{root}flight/flight-work-precision.csv"));
    let default = flight::Settings::default();
    let cells = default.cells.to_string();
    let cost_and_error =
        |r: &Row| Some((num(r, "cpu_s")? * 1e3, num(r, "time_error_K")?.max(1e-3)));
    let mut series: Vec<Series> = vec![];
    let mut keys: Vec<(String, String, String)> = wp
        .iter()
        .filter(|r| r["cells"] == cells && r["method"] == "enthalpy")
        .map(|r| (r["case"].clone(), r["method"].clone(), r["scheme"].clone()))
        .collect();
    keys.sort_by(|a, b| (&a.2, &a.0).cmp(&(&b.2, &b.0)));
    keys.dedup();
    for (case, method, scheme) in &keys {
        let points = wp
            .iter()
            .filter(|r| {
                r["cells"] == cells
                    && &r["case"] == case
                    && &r["method"] == method
                    && &r["scheme"] == scheme
            })
            .filter_map(cost_and_error)
            .collect();
        series.push(Series {
            // one colour per scheme (the name's first part), one line style per path
            name: format!(
                "{scheme}, {case}{}",
                if method == "enthalpy" {
                    String::new()
                } else {
                    format!(" ({method})")
                }
            ),
            points,
            style: match case.as_str() {
                "axis" => Style::Line,
                "offset-3.5mm" => Style::Dashed,
                _ => Style::Dotted,
            },
        });
    }
    let default_points: Vec<(f64, f64)> = wp
        .iter()
        .filter(|r| {
            r["cells"] == default.cells.to_string()
                && num(r, "step_tolerance_K") == Some(default.step_tolerance_K)
                && r["method"] == "enthalpy"
                && r["scheme"] == "tr-bdf2"
        })
        .filter_map(cost_and_error)
        .collect();
    series.push(Series {
        name: format!(
            "default: TR-BDF2, {} cells, {} K",
            default.cells, default.step_tolerance_K
        ),
        points: default_points,
        style: Style::Points,
    });
    write_chart(
        &Chart {
            title: format!(
                "flight: time error ({cells} cells, against 0.001 K) versus CPU time, per scheme"
            ),
            x_label: "CPU time (ms)".into(),
            y_label: "max |T − T(0.001 K)| (K)".into(),
            log_x: true,
            log_y: true,
            series,
        },
        &out.join("flight-work-precision"),
    )
    .unwrap();
}

/// `flight-apparent-capacity-failure`: the latent heat lost against the mushy band's width, per
/// method and fixed step.
fn apparent_capacity_failure_chart(root: &str, out: &Path) {
    let fail = table(&format!(
        "{root}flight/flight-apparent-capacity-failure.csv"
    ));
    let mut keys: Vec<(String, String)> = fail
        .iter()
        .map(|r| (r["method"].clone(), r["fixed_step_s"].clone()))
        .collect();
    keys.sort();
    keys.dedup();
    let series = keys
        .iter()
        .map(|(method, step)| Series {
            name: format!("{method}, step {step} s"),
            points: fail
                .iter()
                .filter(|r| &r["method"] == method && &r["fixed_step_s"] == step)
                .filter_map(|r| {
                    Some((
                        num(r, "mushy_width_K")?,
                        num(r, "latent_heat_lost_fraction")?.abs().max(1e-16),
                    ))
                })
                .collect(),
            style: Style::Line,
        })
        .collect();
    write_chart(
        &Chart {
            title: "flight: latent heat lost as the mushy band shrinks (failed runs left out)"
                .into(),
            x_label: "T_L − T_S (K)".into(),
            y_label: "|latent heat lost| / q_L".into(),
            log_x: true,
            log_y: true,
            series,
        },
        &out.join("flight-apparent-capacity-failure"),
    )
    .unwrap();
}

/// The finished run of the impact convergence table with the most cells per diameter and, among
/// those, the smallest Courant number: the reference of the others.
fn finest_run(conv: &[Row]) -> &Row {
    conv.iter()
        .filter(|r| r["status"] == "ok")
        .max_by(|a, b| {
            (
                num(a, "cells_per_diameter").unwrap(),
                -num(a, "courant").unwrap(),
            )
                .partial_cmp(&(
                    num(b, "cells_per_diameter").unwrap(),
                    -num(b, "courant").unwrap(),
                ))
                .unwrap()
        })
        .expect("a finished run")
}

/// `impact-work-precision`: the relative error of ξ (solid) and of t_s (dashed) against the
/// finest run versus wall time, one line per Courant number over the meshes, and one per flow
/// scheme over the Courant number at d/24 (`impact-flow-scheme.csv`); the thermal n = 1 run's
/// cost and shift of ξ, and the default run, marked.
fn impact_work_precision_chart(root: &str, out: &Path) {
    let conv = table(&format!("{root}impact-convergence.csv"));
    let finest = finest_run(&conv);
    let (n_ref, c_ref, xi_ref, t_ref) = (
        num(finest, "cells_per_diameter").unwrap(),
        num(finest, "courant").unwrap(),
        num(finest, "xi").unwrap(),
        num(finest, "t_spread_s").unwrap(),
    );
    let mut courants: Vec<String> = conv.iter().map(|r| r["courant"].clone()).collect();
    courants.sort();
    courants.dedup();
    // the finished runs at Courant number `c` but the reference
    let compared = |c: &String| -> Vec<&Row> {
        conv.iter()
            .filter(|r| &r["courant"] == c && r["status"] == "ok")
            .filter(|r| {
                !(num(r, "cells_per_diameter") == Some(n_ref) && num(r, "courant") == Some(c_ref))
            })
            .collect()
    };
    let xi_error = |r: &Row| {
        Some((
            num(r, "wall_s")?,
            (num(r, "xi")? / xi_ref - 1.0).abs().max(1e-6),
        ))
    };
    let t_error = |r: &Row| {
        Some((
            num(r, "wall_s")?,
            (num(r, "t_spread_s")? / t_ref - 1.0).abs().max(1e-6),
        ))
    };
    let mut series: Vec<Series> = courants
        .iter()
        .map(|c| Series {
            name: format!("Courant {c}, ξ (d/12 … d/48)"),
            points: compared(c).into_iter().filter_map(xi_error).collect(),
            style: Style::Line,
        })
        .collect();
    series.extend(courants.iter().map(|c| Series {
        name: format!("Courant {c}, t_s"),
        points: compared(c).into_iter().filter_map(t_error).collect(),
        style: Style::Dashed,
    }));
    // the same case with heat coupled, run to complete solidification (Table III n = 1): its
    // cost, and how far the coupling moves ξ from the isothermal reference (physics, not error)
    let thermal = table(&format!("{root}impact-table3-thermal.csv"));
    series.push(Series {
        name: "with heat coupling (thermal n = 1): |ξ − ξ_ref| / ξ_ref".into(),
        points: thermal
            .iter()
            .filter(|r| r["n"] == "1")
            .filter_map(|r| Some((num(r, "wall_s")?, (num(r, "xi")? / xi_ref - 1.0).abs())))
            .collect(),
        style: Style::Points,
    });
    // both flow schemes over the Courant number at d/24 (data/studies/impact-flow-scheme.csv)
    let schemes = table(&format!("{root}impact-flow-scheme.csv"));
    for (scheme, label) in [
        ("backward-euler", "backward Euler, C = 0.4"),
        ("bdf2", "BDF2, C = 0.8"),
    ] {
        let mut points: Vec<(f64, f64)> = schemes
            .iter()
            .filter(|r| r["case"] == "isothermal" && r["cells_per_diameter"] == "24")
            .filter(|r| r["scheme"] == scheme && r["status"] == "ok")
            .filter_map(xi_error)
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        series.push(Series {
            name: format!("{label} … 0.05, d/24 (flow-scheme study): ξ"),
            points,
            style: Style::Line,
        });
    }
    series.push(Series {
        name: "default: d/24, C = 0.3, BDF2".into(),
        points: conv
            .iter()
            .filter(|r| r["cells_per_diameter"] == "24" && r["courant"] == "0.3")
            .filter_map(xi_error)
            .collect(),
        style: Style::Points,
    });
    write_chart(
        &Chart {
            title: format!(
                "impact: error of ξ and t_s against d/{n_ref}, C = {c_ref} (n = 1, isothermal)"
            ),
            x_label: "wall time (s)".into(),
            y_label: "relative error (ξ solid, t_s dashed)".into(),
            log_x: true,
            log_y: true,
            series,
        },
        &out.join("impact-work-precision"),
    )
    .unwrap();
}

/// `flight-lumped-error`: the lumped particle's mean-temperature error against radial
/// conduction versus the largest Biot number, per conductivity, with the estimate 1.5 Bi.
fn lumped_error_chart(root: &str, out: &Path) {
    let lumped = table(&format!("{root}flight/flight-lumped.csv"));
    let mut ks: Vec<String> = lumped
        .iter()
        .map(|r| r["conductivity_W_mK"].clone())
        .collect();
    ks.dedup();
    let mut series: Vec<Series> = ks
        .iter()
        .map(|k| Series {
            name: format!("k = {k} W/mK"),
            points: lumped
                .iter()
                .filter(|r| &r["conductivity_W_mK"] == k)
                .filter_map(|r| {
                    Some((
                        num(r, "biot_max")?,
                        num(r, "mean_temperature_rel_error")?.max(1e-7),
                    ))
                })
                .collect(),
            style: Style::Points,
        })
        .collect();
    series.push(level(
        "estimate 1.5 Bi (auto accepts lumped where it is within --tolerance)",
        (5e-4, 7.5e-4),
        (0.4, 0.6),
    ));
    write_chart(
        &Chart {
            title: "flight: lumped particle against radial conduction (5-80 µm, 3 jet paths)"
                .into(),
            x_label: "Bi_max = h_s R / (3 k)".into(),
            y_label: "|ΔT_mean| / (T_mean − T_0)".into(),
            log_x: true,
            log_y: true,
            series,
        },
        &out.join("flight-lumped-error"),
    )
    .unwrap();
}

/// `impact-penalty-contact`: the flow solve's error estimate and the contact miss against the
/// penalty factors, the change of ξ against each default, and the thresholds that stop a run.
fn penalty_contact_chart(root: &str, out: &Path) {
    let penalty = table(&format!("{root}impact-penalty.csv"));
    let contact = table(&format!("{root}impact-contact.csv"));
    let xi_ref = |t: &[Row], key: &str, default: &str| {
        t.iter()
            .find(|r| r[key] == default)
            .and_then(|r| num(r, "xi"))
            .unwrap()
    };
    let (p_ref, c_ref) = (
        xi_ref(&penalty, "penalty_factor", "1e7"),
        xi_ref(&contact, "contact_factor", "1e4"),
    );
    let series = vec![
        Series {
            name: "flow-solve error estimate, penalty κ/μ".into(),
            points: column(&penalty, "penalty_factor", &|r| {
                num(r, "solve_error_estimate")
            }),
            style: Style::Line,
        },
        Series {
            name: "|Δξ|/ξ against κ/μ = 1e7".into(),
            points: column(&penalty, "penalty_factor", &|r| {
                Some((num(r, "xi")? / p_ref - 1.0).abs()).filter(|e| *e > 0.0)
            }),
            style: Style::Points,
        },
        Series {
            name: "contact miss / h_min, contact factor".into(),
            points: column(&contact, "contact_factor", &|r| num(r, "contact_violation")),
            style: Style::Line,
        },
        Series {
            name: "|Δξ|/ξ against contact factor 1e4".into(),
            points: column(&contact, "contact_factor", &|r| {
                Some((num(r, "xi")? / c_ref - 1.0).abs()).filter(|e| *e > 0.0)
            }),
            style: Style::Points,
        },
        level("stop: solve error 1e-6", (1e-2, 1e-6), (1e13, 1e-6)),
        level("stop: contact miss 1e-3", (1e-2, 1e-3), (1e13, 1e-3)),
    ];
    write_chart(
        &Chart {
            title: "impact: penalty factors where the method fails (n = 1; lines end at the stop)"
                .into(),
            x_label: "penalty factor (κ/μ, or k_n over the diagonal)".into(),
            y_label: "relative error or miss".into(),
            log_x: true,
            log_y: true,
            series,
        },
        &out.join("impact-penalty-contact"),
    )
    .unwrap();
}

/// `impact-remesh-angle`: remeshes per step, wall time and steps against the remeshing
/// threshold, with the warning level of remeshing more than every other step.
fn remesh_angle_chart(root: &str, out: &Path) {
    let angle = table(&format!("{root}impact-remesh-angle.csv"));
    let wall_ref = angle
        .iter()
        .find(|r| r["remesh_angle_deg"] == "15")
        .and_then(|r| num(r, "wall_s"))
        .unwrap();
    let line = |name: &str, value: &dyn Fn(&Row) -> Option<f64>| Series {
        name: name.into(),
        points: column(&angle, "remesh_angle_deg", value),
        style: Style::Line,
    };
    let series = vec![
        line("remeshes per step", &|r| {
            Some(num(r, "remeshes")? / num(r, "steps")?)
        }),
        line("wall time / wall time at 15° (default)", &|r| {
            Some(num(r, "wall_s")? / wall_ref)
        }),
        line("steps / 1000", &|r| Some(num(r, "steps")? / 1000.0)),
        level(
            "warning: more remeshes than half the steps",
            (2.0, 0.5),
            (35.0, 0.5),
        ),
    ];
    write_chart(
        &Chart {
            title: "impact: remeshing threshold, thermal n = 1 to complete solidification".into(),
            x_label: "remeshing threshold: minimum angle (degrees)".into(),
            y_label: "ratio".into(),
            log_x: false,
            log_y: false,
            series,
        },
        &out.join("impact-remesh-angle"),
    )
    .unwrap();
}

/// The radial profiles at impact through the two jets, with the solidus, the liquidus and the
/// paper's melted boundaries (Fig. 14: a solid core under a molten shell, the boundary at the
/// solidus where (r/R)³ = 1 − A).
fn shell_state_chart(root: &str, out: &Path) {
    let rows = table(&format!("{root}flight-shell-state.csv"));
    let mut series = vec![];
    for (jet, style, label) in [
        ("table-ii", Style::Line, "jet within Table II"),
        ("hot-substrate", Style::Dashed, "jet hot to the substrate"),
    ] {
        for case in ["axis", "inverse 0.83", "inverse 0.36"] {
            let points: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r["jet"] == jet && r["case"] == case)
                .filter_map(|r| Some((num(r, "r_over_R")?, num(r, "T_K")?)))
                .collect();
            series.push(Series {
                name: format!("{case}, {label}"),
                points,
                style,
            });
        }
    }
    let zirconia = flight::Material::zirconia();
    series.push(Series {
        name: "paper: melted boundary of 83 % and 36 % (solidus)".into(),
        points: [0.83f64, 0.36]
            .iter()
            .map(|a| ((1.0 - a).cbrt(), zirconia.solidus_K))
            .collect(),
        style: Style::Points,
    });
    write_chart(
        &Chart {
            title: format!(
                "40 µm zirconia at impact (solidus {:.0} K, liquidus {:.0} K)",
                zirconia.solidus_K, zirconia.liquidus_K
            ),
            x_label: "r/R".into(),
            y_label: "T (K)".into(),
            log_x: false,
            log_y: false,
            series,
        },
        &out.join("flight-profiles-at-impact"),
    )
    .unwrap();
}

/// Wall time of the shipped powder's 94 grid runs (s): `wall_s.emulator_this_run` of a first
/// `pipeline population data/populations/zro2-20-60um.json` (two cores, the machine idle; the
/// committed summary is a rerun on the cached grid, whose own figure is ~0).
const POPULATION_GRID_WALL_S: f64 = 319.4;

/// `population-cost`: the particles' wall time against the impact tolerance, and the grid's.
fn population_cost_chart(root: &str, out: &Path) {
    let cost = table(&format!("{root}population-cost.csv"));
    let grid_s = POPULATION_GRID_WALL_S;
    let points = column(&cost, "tolerance", &|r| num(r, "wall_s"));
    let (lo, hi) = points.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
        (a.min(p.0), b.max(p.0))
    });
    let chart = Chart {
        title: "The shipped powder: cost against the impact tolerance".into(),
        x_label: "impact tolerance of auto (relative error of ξ)".into(),
        y_label: "wall time, two cores (s)".into(),
        log_x: false,
        log_y: true,
        series: vec![
            Series {
                name: "1000 particles on one emulator grid (solver runs where a cell is beyond the tolerance)".into(),
                points,
                style: Style::Points,
            },
            level(
                "the grid itself: 94 solver runs (once per powder)",
                (lo, grid_s),
                (hi, grid_s),
            ),
        ],
    };
    write_chart(&chart, &out.join("population-cost")).unwrap();
}
