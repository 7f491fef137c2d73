//! Populations: a powder through both stages to splat statistics (`pipeline population`).
//!
//! A population file (`file`, schema `splat.population/1`) gives the jet, the size and path
//! distributions, the impact conditions, N, the seed and the tolerances of `auto`. Each
//! particle k is drawn from the seed and k alone (`sample`), flown and spread (`row`: one typed
//! row, no I/O), and its row appended to the table as it finishes (`table`), on all cores. Once
//! every particle of the population is in the output directory (from this run, an earlier one
//! or other shards), a subsample is rerun with the full solvers (`check`) and the summary
//! (`summary`) and charts (`charts`) are written.
//!
//! ```text
//! OUT/particles.csv                     the table (particles-shard-I-of-N.csv per shard)
//! OUT/check.csv                         the subsample's reruns
//! OUT/summary.json                      splat.population-summary/1
//! OUT/{xi-histogram, melted-fraction-histogram, xi-diameter, deposited-volume-by-state}.png|svg
//! ```

pub mod charts;
pub mod check;
pub mod emulator;
pub mod file;
pub mod row;
pub mod sample;
pub mod summary;
pub mod table;

pub use file::Population;
pub use row::{Row, State};
pub use summary::PopulationSummary;

use crate::run::{io_failure, Failure};
use rayon::prelude::*;
use std::path::Path;
use std::sync::Mutex;
use std::time::Instant;

/// What a run of (a shard of) a population did.
#[derive(Debug, Clone)]
pub struct Report {
    /// Particles run by this invocation, and the shard's particles found already done.
    pub ran: usize,
    pub already_done: usize,
    /// Rows of the population in the output directory after the run.
    pub rows_in_out: usize,
    /// The summary, once every particle is in.
    pub summary: Option<PopulationSummary>,
    pub wall_s: f64,
}

/// Runs this shard's particles of `pop` that `out` does not yet have, `jobs` at a time, then
/// the check, the summary and the charts if the population is complete. `progress` is told
/// (done, total) of the shard after each particle.
pub fn run(
    pop: &Population,
    out: &Path,
    shard: (usize, usize),
    jobs: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Report, Failure> {
    let started = Instant::now();
    let table = table::Table::open(out, pop, shard)?;
    let done: std::collections::HashSet<u64> = table.done.iter().map(|r| r.index).collect();
    let (i, n) = (shard.0 as u64, shard.1 as u64);
    let todo: Vec<u64> = (0..pop.particles)
        .filter(|k| k % n == i && !done.contains(k))
        .collect();
    let total = todo.len() + done.len();
    let table = Mutex::new(table);
    let finished = std::sync::atomic::AtomicUsize::new(done.len());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| io_failure(format!("cannot start {jobs} threads: {e}")))?;
    let emulator = match (&pop.emulator, todo.is_empty()) {
        (Ok(settings), false) => {
            Some(pool.install(|| emulator::Emulator::load_or_build(pop, *settings, out))?)
        }
        _ => None,
    };
    let emulator_wall_s = started.elapsed().as_secs_f64();
    pool.install(|| {
        // one particle per task: a particle without an emulator cell is a solver run of
        // seconds among the emulated ones of a millisecond (as the grid's runs)
        todo.par_iter().with_max_len(1).try_for_each(|&k| {
            let row = pop.row(k, emulator.as_ref());
            let _writing = crate::interrupt::writing();
            table.lock().unwrap().append(&row)?;
            crate::interrupt::particle_finished();
            let f = finished.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
            progress(f, total);
            Ok::<(), Failure>(())
        })
    })?;
    let run_wall_s = started.elapsed().as_secs_f64();
    let rows: Vec<Row> = table::read_all(out, pop)?.into_values().collect();
    let mut report = Report {
        ran: todo.len(),
        already_done: done.len(),
        rows_in_out: rows.len(),
        summary: None,
        wall_s: run_wall_s,
    };
    if rows.len() as u64 == pop.particles {
        report.summary = Some(finish(
            pop,
            out,
            &rows,
            (emulator_wall_s, run_wall_s),
            &pool,
        )?);
    }
    report.wall_s = started.elapsed().as_secs_f64();
    Ok(report)
}

/// The check, `summary.json` and the charts of a complete population.
fn finish(
    pop: &Population,
    out: &Path,
    rows: &[Row],
    (emulator_wall_s, run_wall_s): (f64, f64),
    pool: &rayon::ThreadPool,
) -> Result<PopulationSummary, Failure> {
    let started = Instant::now();
    let check = if pop.check.subsample > 0 {
        let report = pool.install(|| check::run(pop, rows, out))?;
        if report.violated {
            eprintln!("pipeline: population {}: {}", pop.name, report.message);
        }
        Some(report)
    } else {
        None
    };
    let check_wall_s = started.elapsed().as_secs_f64();
    let wall_s = [
        ("emulator_this_run".to_string(), emulator_wall_s),
        (
            "particles_this_run".to_string(),
            run_wall_s - emulator_wall_s,
        ),
        ("check".to_string(), check_wall_s),
    ]
    .into_iter()
    .collect();
    let emulator = summary::EmulatorReport::of(pop, out);
    let summary = PopulationSummary::of(&pop.name, &pop.identity, rows, check, emulator, wall_s);
    let _writing = crate::interrupt::writing();
    crate::run::write_json(&summary, &out.join("summary.json")).map_err(io_failure)?;
    charts::write(out, &pop.name, rows).map_err(io_failure)?;
    Ok(summary)
}
