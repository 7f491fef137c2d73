//! What a population comes to (`summary.json`, schema `splat.population-summary/1`), from its
//! rows alone:
//!
//! ```text
//! number fraction of state s     n_s / N
//! arriving volume fraction       Σ_{state s} d³ / Σ d³
//! deposited volume fraction      Σ_{state s, deposited} d³ / Σ_{deposited} d³
//! percentile p of x              x at rank p (N − 1) of the sorted deposited values,
//!                                interpolated linearly between ranks (number-weighted)
//! ```

use super::check::CheckReport;
use super::row::{Row, State};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub const SUMMARY_SCHEMA: &str = "splat.population-summary/1";

/// The percentiles the summary gives (in %).
pub const PERCENTILES: [f64; 5] = [5.0, 25.0, 50.0, 75.0, 95.0];

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StateShare {
    pub particles: usize,
    /// Share of the particles.
    pub number_fraction: f64,
    /// Share of the arriving volume.
    pub volume_fraction: f64,
    /// Share of the deposited volume (splats).
    pub deposited_volume_fraction: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Percentiles {
    /// Values it was taken over.
    pub count: usize,
    /// "p5", "p25", ... → value.
    pub values: BTreeMap<String, f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelCounts {
    pub flight: BTreeMap<String, usize>,
    pub impact: BTreeMap<String, usize>,
    /// Where each t_es comes from.
    pub t_es_source: BTreeMap<String, usize>,
    /// Impact runs whose model ran outside its stated range (`model_valid` false).
    pub outside_stated_range: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failures {
    pub count: usize,
    /// The first few: index and diagnostic.
    pub first: Vec<(u64, String)>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PopulationSummary {
    pub schema: String,
    pub name: String,
    pub identity: String,
    pub particles: usize,
    /// Particles that leave a splat.
    pub deposited: usize,
    /// Share of the arriving volume in particles that are not solid but have no ξ (a stage
    /// failed, or was not run where the solver fails): the statistics below leave it out.
    pub unpredicted_volume_fraction: f64,
    pub states: BTreeMap<String, StateShare>,
    /// Over the deposited particles.
    pub xi: Percentiles,
    pub mean_thickness_m: Percentiles,
    pub t_es_s: Percentiles,
    pub models: ModelCounts,
    pub failures: Failures,
    pub check: Option<CheckReport>,
    pub emulator: EmulatorReport,
    /// Wall time of this invocation's particle runs and of its check (s); a resumed or sharded
    /// population's earlier runs are not in it.
    pub wall_s: BTreeMap<String, f64>,
}

/// The emulator of the thermal solver (`emulator`): whether it ran, its grid and what it
/// trusted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EmulatorReport {
    /// Why it was not used (None: it was).
    pub not_used: Option<String>,
    pub nodes: Option<(usize, usize)>,
    /// Solver runs it took (nodes and centres), cells trusted and all cells.
    pub solver_runs: usize,
    pub cells_trusted: usize,
    pub cells: usize,
    /// The diameter (m) and path offset (m) ranges it spans.
    pub diameter_range_m: Option<(f64, f64)>,
    pub offset_range_m: Option<(f64, f64)>,
}

impl EmulatorReport {
    /// From the population and the emulator stored in `out` (written by whichever run built
    /// it).
    pub fn of(pop: &super::Population, out: &std::path::Path) -> EmulatorReport {
        let stored = super::emulator::Emulator::load(pop, out);
        match (&pop.emulator, stored) {
            (Ok(_), Some(e)) => {
                let (trusted, cells) = e.trusted();
                EmulatorReport {
                    not_used: None,
                    nodes: Some((e.ln_d.len(), e.x.len())),
                    solver_runs: e.nodes.len() + e.centres.len(),
                    cells_trusted: trusted,
                    cells,
                    diameter_range_m: Some((e.ln_d[0].exp(), e.ln_d[e.ln_d.len() - 1].exp())),
                    offset_range_m: Some((e.x[0], e.x[e.x.len() - 1])),
                }
            }
            (why, _) => EmulatorReport {
                not_used: Some(match why {
                    Err(w) => w.clone(),
                    Ok(_) => "not built (no particle ran in this directory)".into(),
                }),
                nodes: None,
                solver_runs: 0,
                cells_trusted: 0,
                cells: 0,
                diameter_range_m: None,
                offset_range_m: None,
            },
        }
    }
}

/// Linear interpolation between ranks of sorted values (the percentile p in %).
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let rank = p / 100.0 * (sorted.len() - 1) as f64;
    let (lo, hi) = (rank.floor() as usize, rank.ceil() as usize);
    sorted[lo] + (rank - lo as f64) * (sorted[hi] - sorted[lo])
}

fn percentiles(values: impl Iterator<Item = f64>) -> Percentiles {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let values = if v.is_empty() {
        BTreeMap::new()
    } else {
        PERCENTILES
            .iter()
            .map(|p| (format!("p{p:.0}"), percentile(&v, *p)))
            .collect()
    };
    Percentiles {
        count: v.len(),
        values,
    }
}

fn count<'a>(names: impl Iterator<Item = &'a str>) -> BTreeMap<String, usize> {
    let mut m = BTreeMap::new();
    for n in names {
        *m.entry(n.to_string()).or_insert(0) += 1;
    }
    m
}

/// Failures listed in the summary (the table has them all).
const LISTED_FAILURES: usize = 10;

impl PopulationSummary {
    pub fn of(
        name: &str,
        identity: &str,
        rows: &[Row],
        check: Option<CheckReport>,
        emulator: EmulatorReport,
        wall_s: BTreeMap<String, f64>,
    ) -> PopulationSummary {
        let volume: f64 = rows.iter().map(Row::volume_m3).sum();
        let deposited: Vec<&Row> = rows.iter().filter(|r| r.deposited()).collect();
        let deposited_volume: f64 = deposited.iter().map(|r| r.volume_m3()).sum();
        // (+ 0.0: an empty sum of f64 is −0.0)
        let share = |num: f64, den: f64| if den > 0.0 { num / den + 0.0 } else { 0.0 };
        let states = State::ALL
            .iter()
            .map(|&s| {
                let of_state = rows.iter().filter(|r| r.state == s);
                let n = of_state.clone().count();
                let v: f64 = of_state.map(Row::volume_m3).sum();
                let dv: f64 = deposited
                    .iter()
                    .filter(|r| r.state == s)
                    .map(|r| r.volume_m3())
                    .sum();
                (
                    s.name().to_string(),
                    StateShare {
                        particles: n,
                        number_fraction: share(n as f64, rows.len() as f64),
                        volume_fraction: share(v, volume),
                        deposited_volume_fraction: share(dv, deposited_volume),
                    },
                )
            })
            .collect();
        let failed: Vec<&Row> = rows.iter().filter(|r| r.failed.is_some()).collect();
        PopulationSummary {
            schema: SUMMARY_SCHEMA.into(),
            name: name.into(),
            identity: identity.into(),
            particles: rows.len(),
            deposited: deposited.len(),
            unpredicted_volume_fraction: share(
                rows.iter()
                    .filter(|r| r.state != State::Solid && r.xi.is_none())
                    .map(Row::volume_m3)
                    .sum(),
                volume,
            ),
            states,
            xi: percentiles(deposited.iter().filter_map(|r| r.xi)),
            mean_thickness_m: percentiles(deposited.iter().filter_map(|r| r.mean_thickness_m)),
            t_es_s: percentiles(deposited.iter().filter_map(|r| r.t_es_s)),
            models: ModelCounts {
                flight: count(rows.iter().filter_map(|r| r.flight_model.as_deref())),
                impact: count(
                    rows.iter()
                        .map(|r| r.impact_model.as_deref().unwrap_or("none")),
                ),
                t_es_source: count(rows.iter().filter_map(|r| r.t_es_source.map(|s| s.name()))),
                outside_stated_range: rows.iter().filter(|r| r.model_valid == Some(false)).count(),
            },
            failures: Failures {
                count: failed.len(),
                first: failed
                    .iter()
                    .take(LISTED_FAILURES)
                    .map(|r| (r.index, r.failed.clone().unwrap_or_default()))
                    .collect(),
            },
            check,
            emulator,
            wall_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The percentile of 0..=100 at p is p; between two values it interpolates.
    #[test]
    fn percentiles_of_a_uniform_ladder_are_its_ranks() {
        let v: Vec<f64> = (0..=100).map(f64::from).collect();
        for p in PERCENTILES {
            assert_eq!(percentile(&v, p), p);
        }
        assert_eq!(percentile(&[1.0, 2.0], 50.0), 1.5);
    }
}
