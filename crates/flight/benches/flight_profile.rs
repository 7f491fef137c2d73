//! Speed of one flight profile at the default settings, and sweep throughput on all cores.
//!
//! `cargo bench -p flight --bench flight_profile`
//! - `profile`: one particle along the gas history of a paper case (history precomputed), one
//!   core, `--model auto` (the default: a coarse lumped pass decides, then conduction-1d for
//!   these 40 µm zirconia particles); `profile_conduction`: conduction-1d alone; `profile_lumped`:
//!   the lumped particle alone (`--model lumped`).
//! - `jet_path`: the particle path through the jet (drag integration) that makes the history,
//!   the table and jet already parsed.
//! - `sweep_256_jet_particles_one_core`: 256 particles (16 paths 0-7.5 mm × 16 diameters
//!   20-57.5 µm) on one thread as `flight` runs a sweep (`run_cases`: the 16 particles of one
//!   diameter share its axis path): the CPU time of a sweep, path integration included;
//!   `…_each_alone`: the same particles each run by itself (`run_case`, 256 paths).
//! - `sweep_64_particles`: 64 particles (diameters 20-55 µm × offsets 0-7 mm) in parallel.

use flight::plasma::PlasmaTable;
use flight::run::{run_case, run_cases, Case, FlightModel, Gas};
use flight::study::paper_history;
use rayon::prelude::*;

fn main() {
    divan::main();
}

fn case(offset: f64) -> Case {
    Case::reference(Gas::History(paper_history(offset).unwrap()))
}

/// One particle at `offset` with `model`, timed.
fn bench_profile(bencher: divan::Bencher, offset: f64, model: FlightModel) {
    let table = PlasmaTable::ar_h2();
    let mut c = case(offset);
    c.model = model;
    bencher.bench(|| {
        run_case(divan::black_box(&c), &table, &[], serde_json::Value::Null)
            .unwrap()
            .mean_temperature_K
    });
}

#[divan::bench(args = [0.0, 0.0035, 0.007])]
fn profile(bencher: divan::Bencher, offset: f64) {
    bench_profile(bencher, offset, FlightModel::Auto);
}

#[divan::bench(args = [0.0, 0.0035, 0.007])]
fn profile_conduction(bencher: divan::Bencher, offset: f64) {
    bench_profile(bencher, offset, FlightModel::Conduction1d);
}

#[divan::bench(args = [0.0, 0.0035, 0.007])]
fn profile_lumped(bencher: divan::Bencher, offset: f64) {
    bench_profile(bencher, offset, FlightModel::Lumped);
}

fn jet() -> flight::jet::Jet {
    flight::jet::Jet::from_json(include_str!("../../../data/jets/ar-h2-13000K.json"), "jet")
        .unwrap()
}

#[divan::bench]
fn jet_path(bencher: divan::Bencher) {
    let (table, jet, m) = (PlasmaTable::ar_h2(), jet(), flight::Material::zirconia());
    bencher.bench(|| {
        jet.trajectory(
            &table,
            40e-6,
            m.density_kg_m3,
            m.solidus_K,
            divan::black_box(0.0035),
        )
        .unwrap()
        .impact_velocity_m_s
    });
}

/// Particles on `paths` jet paths `offset_step_m` apart × `diameters` sizes from 20 µm,
/// `diameter_step_m` apart.
fn jet_particles(
    paths: usize,
    offset_step_m: f64,
    diameters: usize,
    diameter_step_m: f64,
) -> Vec<Case> {
    let jet = jet();
    (0..paths * diameters)
        .map(|i| {
            let mut c = Case::reference(Gas::Jet {
                jet,
                offset_m: offset_step_m * (i % paths) as f64,
            });
            c.diameter_m = 20e-6 + diameter_step_m * (i / paths) as f64;
            c
        })
        .collect()
}

fn melted_fraction(c: &Case, table: &PlasmaTable) -> f64 {
    run_case(c, table, &[], serde_json::Value::Null)
        .unwrap()
        .melted_fraction
}

/// The sweep as `flight` runs it (`run_cases`: one axis path per diameter, shared by its 16
/// offsets), on one thread.
#[divan::bench(sample_count = 10)]
fn sweep_256_jet_particles_one_core(bencher: divan::Bencher) {
    let table = PlasmaTable::ar_h2();
    let cases = jet_particles(16, 0.0005, 16, 2.5e-6);
    let inputs = vec![serde_json::Value::Null; cases.len()];
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    bencher.bench(|| {
        one_thread.install(|| {
            run_cases(divan::black_box(&cases), &inputs, &table, &[])
                .into_iter()
                .map(|p| p.unwrap().melted_fraction)
                .sum::<f64>()
        })
    });
}

/// The same 256 particles each run alone (`run_case`: every particle integrates its own path).
#[divan::bench(sample_count = 10)]
fn sweep_256_jet_particles_one_core_each_alone(bencher: divan::Bencher) {
    let table = PlasmaTable::ar_h2();
    let cases = jet_particles(16, 0.0005, 16, 2.5e-6);
    bencher.bench(|| {
        cases
            .iter()
            .map(|c| melted_fraction(c, &table))
            .sum::<f64>()
    });
}

#[divan::bench(sample_count = 10)]
fn sweep_64_particles(bencher: divan::Bencher) {
    let table = PlasmaTable::ar_h2();
    let cases = jet_particles(8, 0.001, 8, 5e-6);
    bencher.bench(|| {
        cases
            .par_iter()
            .map(|c| melted_fraction(c, &table))
            .sum::<f64>()
    });
}
