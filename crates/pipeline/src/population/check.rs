//! The reduced models checked on the population: a stratified random subsample (`check.subsample`
//! particles of each reduced impact model, and of each flight model other than conduction-1d)
//! is rerun with the full solvers, and each model's measured error is set beside its stated
//! bound.
//!
//! ```text
//! impact   e = ξ_model / ξ_fem-thermal − 1      on the same flight profile (what the bound
//!                                               states); violated when |e| > the bound
//! flight   Δa = a_model − a_conduction-1d        melted fraction at impact; violated when
//!                                               |Δa| > the flight tolerance
//! ```
//! The subsample of a model is its particles ordered by a hash of (seed, index): a random
//! order that is the same on every run and shard. The reruns are kept in `OUT/check.csv`
//! (same provenance line as the table) and not repeated.

use super::file::{fnv1a, Population};
use super::row::Row;
use crate::run::{io_failure, Failure};
use flight::run::FlightModel;
use impact::physics::reduced::Model;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// One rerun particle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckRow {
    pub index: u64,
    /// `impact` or `flight`: which stage's model is checked.
    pub stage: String,
    pub model: String,
    pub error_bound: f64,
    /// The reduced model's value (ξ, or the melted fraction) and the full solver's.
    pub value: Option<f64>,
    pub value_full: Option<f64>,
    /// Relative error (impact) or difference (flight).
    pub error: Option<f64>,
    pub failed: Option<String>,
}

/// One model's check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelCheck {
    pub stage: String,
    pub model: String,
    /// Its particles in the population, and those rerun.
    pub particles: usize,
    pub checked: usize,
    pub error_bound: f64,
    /// Largest |error| among the reruns, and their mean error.
    pub worst_error: Option<f64>,
    pub mean_error: Option<f64>,
    /// Reruns beyond the bound.
    pub violations: usize,
    /// Reruns whose full solver failed (no reference).
    pub failed: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckReport {
    pub subsample_per_model: usize,
    pub models: Vec<ModelCheck>,
    /// Whether any rerun missed its model's stated bound.
    pub violated: bool,
    /// The verdict in words (also printed on stderr).
    pub message: String,
}

/// The stratum a row belongs to in each stage: (stage, model, bound) of a model that is not
/// the full solver.
fn strata(row: &Row, flight_tolerance: f64) -> Vec<(&'static str, String, f64)> {
    let mut s = vec![];
    if let (Some(m), Some(b), Some(_)) = (&row.impact_model, row.error_bound, row.xi) {
        if m != Model::FemThermal.name() {
            s.push(("impact", m.clone(), b));
        }
    }
    if let Some(m) = &row.flight_model {
        if m != "conduction-1d" {
            s.push(("flight", m.clone(), flight_tolerance));
        }
    }
    s
}

/// The subsample: per stratum, its first `per_model` particles in the hash order.
pub fn select(
    rows: &[Row],
    seed: u64,
    per_model: usize,
    flight_tolerance: f64,
) -> BTreeMap<(String, String), (f64, usize, Vec<u64>)> {
    let mut by: BTreeMap<(String, String), (f64, usize, Vec<u64>)> = BTreeMap::new();
    for r in rows {
        for (stage, model, bound) in strata(r, flight_tolerance) {
            let e = by
                .entry((stage.to_string(), model))
                .or_insert((bound, 0, vec![]));
            // the stratum's bound: its largest (the emulator states one per cell)
            e.0 = e.0.max(bound);
            e.1 += 1;
            e.2.push(r.index);
        }
    }
    for (_, (_, _, ids)) in by.iter_mut() {
        let key = |k: &u64| fnv1a(&[seed.to_le_bytes(), k.to_le_bytes()].concat());
        ids.sort_by_key(key);
        ids.truncate(per_model);
        ids.sort();
    }
    by
}

/// The verdict over the reruns; `particles` gives each stratum's size in the population.
pub fn verdict(
    reruns: &[CheckRow],
    particles: &BTreeMap<(String, String), (f64, usize, Vec<u64>)>,
    per_model: usize,
) -> CheckReport {
    let mut models = vec![];
    let mut bad: Vec<String> = vec![];
    for ((stage, model), (bound, n, _)) in particles {
        let mine: Vec<&CheckRow> = reruns
            .iter()
            .filter(|c| &c.stage == stage && &c.model == model)
            .collect();
        let errors: Vec<f64> = mine.iter().filter_map(|c| c.error).collect();
        // each rerun against its own row's bound (the emulator's differs by cell)
        let beyond: Vec<(&CheckRow, f64)> = mine
            .iter()
            .filter_map(|c| c.error.map(|e| (*c, e.abs())))
            .filter(|(c, e)| *e > c.error_bound)
            .collect();
        models.push(ModelCheck {
            stage: stage.clone(),
            model: model.clone(),
            particles: *n,
            checked: mine.len(),
            error_bound: *bound,
            worst_error: errors.iter().map(|e| e.abs()).reduce(f64::max),
            mean_error: (!errors.is_empty())
                .then(|| errors.iter().sum::<f64>() / errors.len() as f64),
            violations: beyond.len(),
            failed: mine.iter().filter(|c| c.error.is_none()).count(),
        });
        // the rerun furthest beyond its own row's bound, named with both
        let worst = beyond
            .iter()
            .max_by(|a, b| (a.1 / a.0.error_bound).total_cmp(&(b.1 / b.0.error_bound)));
        if let (Some((c, e)), Some(m)) = (worst, models.last()) {
            bad.push(format!(
                "{} model {}: {} of {} reruns beyond their rows' stated bounds (particle {}: {:.1} % against its {:.1} %)",
                m.stage,
                m.model,
                m.violations,
                m.checked,
                c.index,
                100.0 * e,
                100.0 * c.error_bound
            ));
        }
    }
    let message = if !bad.is_empty() {
        format!(
            "BOUND VIOLATED on this population: {}; its results for those models are not to be trusted at the stated accuracy",
            bad.join("; ")
        )
    } else if models.is_empty() {
        "no reduced model ran: nothing to check".into()
    } else {
        // a model whose reruns all failed has no measured error: said so, not shown as 0 %
        let measured = |m: &ModelCheck| {
            let failed = if m.failed > 0 {
                format!(", {} of them failed", m.failed)
            } else {
                String::new()
            };
            match m.worst_error {
                Some(w) => format!(
                    "{} {}: worst {:.1} % of {:.1} % over {}{failed}",
                    m.stage,
                    m.model,
                    100.0 * w,
                    100.0 * m.error_bound,
                    m.checked
                ),
                None => format!(
                    "{} {}: no error measured, its {} rerun(s) failed",
                    m.stage, m.model, m.checked
                ),
            }
        };
        let all_measured = models.iter().all(|m| m.failed == 0);
        format!(
            "{} ({})",
            if all_measured {
                "every rerun within its model's stated bound"
            } else {
                "no measured rerun beyond its model's stated bound; some reruns' full solver failed"
            },
            models.iter().map(measured).collect::<Vec<_>>().join("; ")
        )
    };
    CheckReport {
        subsample_per_model: per_model,
        violated: !bad.is_empty(),
        models,
        message,
    }
}

/// Reruns one particle of a stratum with the full solver of its stage.
fn rerun(pop: &Population, row: &Row, stage: &str, model: &str) -> CheckRow {
    let mut c = CheckRow {
        index: row.index,
        stage: stage.into(),
        model: model.into(),
        error_bound: if stage == "impact" {
            row.error_bound.unwrap_or(0.0)
        } else {
            pop.tolerance.flight
        },
        value: None,
        value_full: None,
        error: None,
        failed: None,
    };
    let draw = pop.sampler.draw(row.index);
    if stage == "impact" {
        let r = pop.row_at(row.index, &draw, pop.flight.model, &pop.full_impact(), None);
        c.value = row.xi;
        c.value_full = r.xi;
        c.failed = r.failed;
        c.error = match (row.xi, r.xi) {
            (Some(a), Some(b)) => Some(a / b - 1.0),
            _ => None,
        };
    } else {
        let case = pop.case_of(&draw, FlightModel::Conduction1d);
        c.value = row.melted_fraction;
        match flight::run::run_case(&case, &pop.plasma, &[], serde_json::Value::Null) {
            Ok(p) => {
                c.value_full = Some(p.melted_fraction);
                c.error = row.melted_fraction.map(|a| a - p.melted_fraction);
            }
            Err(e) => c.failed = Some(format!("flight: {e}")),
        }
    }
    c
}

fn read_cache(path: &Path, pop: &Population) -> Vec<CheckRow> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return vec![];
    };
    if !text
        .lines()
        .next()
        .is_some_and(|l| l.contains(&format!("identity={}", pop.identity)))
    {
        return vec![];
    }
    csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes())
        .deserialize::<CheckRow>()
        .filter_map(Result::ok)
        .collect()
}

/// Runs (or reads from `OUT/check.csv`) the subsample's reruns and gives the verdict.
pub fn run(pop: &Population, rows: &[Row], out: &Path) -> Result<CheckReport, Failure> {
    let per_model = pop.check.subsample;
    let chosen = select(rows, pop.sampler.seed, per_model, pop.tolerance.flight);
    let path = out.join("check.csv");
    let cached = read_cache(&path, pop);
    let by_index: BTreeMap<u64, &Row> = rows.iter().map(|r| (r.index, r)).collect();
    let wanted: Vec<(String, String, u64)> = chosen
        .iter()
        .flat_map(|((stage, model), (_, _, ids))| {
            ids.iter().map(move |k| (stage.clone(), model.clone(), *k))
        })
        .collect();
    let reruns: Vec<CheckRow> = wanted
        .par_iter()
        // one rerun per task (as the grid's runs: their costs differ by 100×)
        .with_max_len(1)
        .map(|(stage, model, k)| {
            cached
                .iter()
                .find(|c| c.index == *k && &c.stage == stage && &c.model == model)
                .cloned()
                .unwrap_or_else(|| rerun(pop, by_index[k], stage, model))
        })
        .collect();
    let tmp = path.with_extension("csv.tmp");
    let write = || -> Result<(), String> {
        let mut f = std::fs::File::create(&tmp).map_err(|e| e.to_string())?;
        use std::io::Write;
        writeln!(
            f,
            "# splat.population-check/1 population={} identity={}",
            pop.name, pop.identity
        )
        .map_err(|e| e.to_string())?;
        let mut w = csv::Writer::from_writer(f);
        for r in &reruns {
            w.serialize(r).map_err(|e| e.to_string())?;
        }
        w.flush().map_err(|e| e.to_string())?;
        std::fs::rename(&tmp, &path).map_err(|e| e.to_string())
    };
    let _guard = crate::interrupt::writing();
    write().map_err(|e| io_failure(format!("{}: {e}", path.display())))?;
    Ok(verdict(&reruns, &chosen, per_model))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rerun_row(model: &str, error: Option<f64>) -> CheckRow {
        CheckRow {
            index: 0,
            stage: "impact".into(),
            model: model.into(),
            error_bound: 0.07,
            value: None,
            value_full: None,
            error,
            failed: None,
        }
    }

    /// A rerun 8 % off a model whose bound is 7 % is a violation, said in the message; 6 % is
    /// not; a rerun without a reference is counted as failed, not as within the bound.
    #[test]
    fn the_verdict_fires_on_an_error_beyond_the_bound_and_only_then() {
        let strata = BTreeMap::from([(
            ("impact".to_string(), "fit".to_string()),
            (0.07, 10, vec![0, 1]),
        )]);
        let ok = verdict(
            &[rerun_row("fit", Some(-0.06)), rerun_row("fit", None)],
            &strata,
            2,
        );
        assert!(!ok.violated, "{}", ok.message);
        assert_eq!(ok.models[0].failed, 1);
        assert_eq!(ok.models[0].worst_error, Some(0.06));
        let bad = verdict(
            &[rerun_row("fit", Some(0.08)), rerun_row("fit", Some(0.01))],
            &strata,
            2,
        );
        assert!(bad.violated);
        assert_eq!(bad.models[0].violations, 1);
        assert!(
            bad.message.contains("BOUND VIOLATED") && bad.message.contains("fit"),
            "{}",
            bad.message
        );
    }
}
