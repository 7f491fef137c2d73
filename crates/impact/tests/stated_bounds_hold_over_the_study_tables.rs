//! # Every reduced model's stated error bound holds on every studied particle its range covers
//!
//! Source: the two tables the bounds are read from: `data/studies/impact-flight-fed.csv`
//! (`scripts/impact_flight_fed_bounds.py`: zirconia of 20-60 µm flown through the shipped jet
//! on paths from the axis to barely melted, both mushy laws, the thermal solver at d/16 and a
//! few points at d/20 and d/24) and `data/studies/impact-model-grid.csv`
//! (`scripts/impact_model_grid.py`: uniform and two-layer particles, Re 300-3000 × melted
//! fraction 0.36 / 0.7 / 1).
//! Goal: `Model::error_bound` and `Regime::covers` cannot drift apart from the measurement: for
//! each row the solver finished, each reduced model whose range (`covers`, on the row's Re, We,
//! melted and liquid fractions, the regime the result line recorded) covers the particle has
//! |ξ_model/ξ_solver − 1| ≤ its bound. Rows whose solver run did not finish carry no reference
//! and are skipped. So that narrowing a range to nothing cannot pass, each table must still
//! have rows each model covers, and the flight-fed table rows of each state the decoupled
//! model covers there (fully melted with a mushy skin, partly melted with a mushy melt). So
//! that the table cannot go stale, the flight-fed table's `*_valid` columns (what `impact`
//! said when the table was made) must be what `covers` says now: a changed range is followed
//! by `scripts/impact_flight_fed_bounds.py --reduced-only`.
//! Tolerances: none (the bounds are stated rounded up from these tables).

use impact::physics::reduced::{Model, Regime};
use std::collections::HashMap;

const REDUCED: [Model; 4] = [
    Model::Madejski,
    Model::EnergyBalance,
    Model::Fit,
    Model::Decoupled,
];

fn table(name: &str) -> Vec<HashMap<String, String>> {
    let path = format!("{}/../../data/studies/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty());
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, key: &str) -> Option<f64> {
    row.get(key).and_then(|v| v.parse().ok())
}

/// For each model: (rows it covers, the worst |error| among them); panics on a row beyond the
/// bound.
fn check(name: &str, rows: &[(String, Regime, HashMap<String, String>)]) -> [(usize, f64); 4] {
    let mut seen = [(0, 0.0); 4];
    for (label, regime, row) in rows {
        for (k, m) in REDUCED.into_iter().enumerate() {
            if !regime.covers(m).0 {
                continue;
            }
            let error = num(row, &format!("{}_error", m.name()))
                .unwrap_or_else(|| panic!("{name} {label}: no {} error", m.name()));
            assert!(
                error.abs() <= m.error_bound(),
                "{name} {label}: {} covers this particle ({regime:?}) with the bound {:.0} %, its error is {:+.1} %",
                m.name(),
                100.0 * m.error_bound(),
                100.0 * error
            );
            seen[k] = (seen[k].0 + 1, f64::max(seen[k].1, error.abs()));
        }
    }
    seen
}

fn flight_fed_regime(r: &HashMap<String, String>) -> Regime {
    Regime {
        reynolds: num(r, "reynolds").unwrap(),
        viscosity_Pa_s: f64::NAN, // not looked at by the ranges
        viscosity_temperature_K: f64::NAN,
        weber: num(r, "weber").unwrap(),
        melted_fraction: num(r, "melted_fraction").unwrap(),
        liquid_fraction: num(r, "liquid_fraction").unwrap(),
    }
}

fn flight_fed_label(r: &HashMap<String, String>) -> String {
    format!(
        "{} µm at {} mm, {}, mesh d/{:.0}",
        r["diameter_um"],
        r["offset_mm"],
        r["law"],
        1.0 / num(r, "mesh_size_over_d").unwrap()
    )
}

#[test]
fn each_bound_covers_every_flight_fed_particle_its_range_covers() {
    let all = table("impact-flight-fed.csv");
    for r in &all {
        let regime = flight_fed_regime(r);
        for m in REDUCED {
            assert_eq!(
                r[&format!("{}_valid", m.name())] == "True",
                regime.covers(m).0,
                "impact-flight-fed.csv {}: the table's {}_valid is not what the range says now; rerun scripts/impact_flight_fed_bounds.py --reduced-only",
                flight_fed_label(r),
                m.name()
            );
        }
    }
    let rows: Vec<_> = all
        .into_iter()
        .filter(|r| num(r, "xi").is_some())
        .map(|r| (flight_fed_label(&r), flight_fed_regime(&r), r))
        .collect();
    assert!(rows.len() >= 40, "{} rows with a solver ξ", rows.len());
    let seen = check("impact-flight-fed.csv", &rows);
    for (m, (n, worst)) in REDUCED.iter().zip(seen) {
        eprintln!(
            "{}: {n} flight-fed rows covered, worst |error| {:.1} %",
            m.name(),
            100.0 * worst
        );
        assert!(
            n > 0,
            "{} covers none of the flight-fed particles",
            m.name()
        );
    }
    for (state, melted) in [("fully melted", true), ("partly melted", false)] {
        assert!(
            rows.iter().any(|(_, regime, _)| {
                regime.covers(Model::Decoupled).0 && (regime.melted_fraction >= 1.0) == melted
            }),
            "decoupled covers no {state} flight-fed particle"
        );
    }
}

#[test]
fn each_bound_covers_every_model_grid_particle_its_range_covers() {
    // the grid's particles: 40 µm at 180 m/s (We 14,386), a liquid shell over a solid core
    let weber = impact::physics::model::weber(
        impact::physics::model::Physics::default().density_kg_m3,
        180.0,
        40e-6,
        impact::physics::model::Physics::default().surface_tension_N_m,
    );
    let rows: Vec<_> = table("impact-model-grid.csv")
        .into_iter()
        .filter(|r| num(r, "xi").is_some())
        .map(|r| {
            let a = num(&r, "melted_fraction").unwrap();
            // the table's `reynolds` is the result line's; on the two-layer rows the line of the
            // time wrote the solid core's (0.040, μ_S = 1000 Pa s), so their melt's Re is the
            // grid's target (the fully molten rows: within 0.01 % of it)
            let reynolds = if a < 1.0 {
                num(&r, "reynolds_target")
            } else {
                num(&r, "reynolds")
            };
            let regime = Regime {
                reynolds: reynolds.unwrap(),
                viscosity_Pa_s: f64::NAN, // not looked at by the ranges
                viscosity_temperature_K: f64::NAN,
                weber,
                melted_fraction: a,
                liquid_fraction: a,
            };
            let label = format!(
                "Re {} a {} perturbation {}",
                r["reynolds_target"], r["melted_fraction"], r["perturbation"]
            );
            (label, regime, r)
        })
        .collect();
    assert!(rows.len() >= 10, "{} rows with a solver ξ", rows.len());
    let seen = check("impact-model-grid.csv", &rows);
    assert!(seen.iter().all(|(n, _)| *n > 0), "{seen:?}");
}
