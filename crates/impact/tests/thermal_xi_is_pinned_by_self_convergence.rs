//! # ξ with heat and solidification is pinned by self-convergence: n = 1, a two-layer particle, a flight particle
//!
//! Source: the convergence study of these cases
//! (`cargo run --release -p impact --example convergence -- pins OUT.csv`,
//! data/studies/impact-pins.csv): each case to the end of spreading over d/16, d/20, d/24, d/32,
//! d/48 × C = 0.2 / 0.1 under backward Euler; the finest run (d/48, C = 0.1) is the reference
//! (for n = 1 itself ~3e-4 above the step-converged ξ, docs/studies.md, "Time scheme of the
//! flow"; well inside the bands). Stopping at the end of
//! spreading (`t_solid_max_s = 0`) gives the ξ of a run to complete solidification: the
//! heat-only phase after it does not move the outline (d/24, C = 0.2 of thermal n = 1: 3.24887
//! both ways, data/studies/impact-coupling.csv).
//!
//! Cases (Table II reference conditions, no-slip wall, default numerics otherwise):
//! - thermal n = 1 of Table III: 20 µm, 180 m/s, 3400 K;
//! - a two-layer particle of Table IV's kind at 20 µm: a molten shell at 3400 K over a solid
//!   core at 2800 K of volume 0.64 (melted fraction 0.36);
//! - a flight particle: 10 µm on the axis of the 13,000 K jet as calibrated before the Knudsen
//!   correction (fully melted, the surface hotter than the centre), its profile stored in
//!   `tests/data/ten-um-axis-flight-profile.json` (the present jet freezes it before impact).
//!
//! The study also ran Table IV's 40 µm two-layer and 3.5 mm flight particles; they behave as
//! their 20 µm and 10 µm stand-ins (40 µm two-layer: −1.2 … +6.4 % about its finest 2.2258;
//! 3.5 mm: within ±0.5 % of 3.4148) at 4-8 times the cost, too much for the test command.
//!
//! Asserted per case: ξ of d/16, d/20, d/24 (the default) × C = 0.3 (the default, under BDF2) and
//! 0.15 within a band of the finest run (the two dearer particles on d/16 × C = 0.3, 0.15, d/20
//! and d/24 × C = 0.3: `LEAN_GRID`), and
//! halving C moving ξ by less than the band. The bands come from
//! the study (their constants say what it measured): ±0.3 % for n = 1 and the flight particle,
//! whose ten runs each lie within ±0.08 %; ±5 % for the two-layer particle, whose ξ the
//! remesher's discrete decisions under the solid core move by up to 3.9 % between meshes.
//!
//! Claims of the README checked on the same runs:
//! - the reduced models' error bounds (`Model::error_bound`) hold on n = 1 (madejski, energy
//!   balance, fit against the pinned thermal ξ; fem-isothermal: the isothermal pin's 3.2631
//!   against it) and on the two-layer particle (decoupled);
//! - two coupling passes per step are converged: 4 passes move ξ of the two-layer particle by
//!   less than COUPLING_BAND (2.5 %; one pass moved the 40 µm one by 1 %, data/studies/impact-coupling.csv).

use impact::io::particle::Particle;
use impact::io::scene::Settings;
use impact::numerics::Numerics;
use impact::physics::model::Physics;

/// Finest run of the study (d/48, C = 0.1), thermal n = 1.
const XI_N1: f64 = 3.24776;
/// Thermal n = 1: the band a converged ξ at the defaults must lie in (the issue's ±0.3 %; the
/// study's other nine runs lie within −0.002 … +0.077 % of the finest).
const BAND_N1: f64 = 3e-3;
/// Finest run of the study, the 20 µm two-layer particle.
const XI_TWO_LAYER: f64 = 1.84029;
/// Two-layer particle: the study's other nine runs lie within −3.9 … +3.8 % of the finest, with
/// no trend in the mesh (d/16 −3.9 / −0.6 %, d/20 +3.5 / +3.8 %, d/24 +0.8 %, d/32 −1.5 / −1.1 %,
/// d/48 −0.6 %), and halving C at d/16 moves ξ by 3.4 %: ξ_bulk moves alike, so it is the
/// spreading itself, not the film tip. The remesher's discrete decisions at the contact line of
/// the squeezed shell (touchdowns, pockets) set this reproducibility; ±0.3 % is not to be had
/// for this particle, and the band is the study's 3.9 % rounded up.
const BAND_TWO_LAYER: f64 = 5e-2;
/// Finest run of the study, flight's 10 µm particle.
const XI_FLIGHT: f64 = 3.52276;
/// Flight's 10 µm particle: the issue's ±0.3 % (the study's other nine runs lie within
/// −0.04 … +0.05 % of the finest).
const BAND_FLIGHT: f64 = 3e-3;
/// ξ of the isothermal n = 1 pinned by `reference_xi_is_pinned_by_self_convergence` (d/48,
/// C = 0.15 of data/studies/impact-convergence.csv, BDF2).
const XI_N1_ISOTHERMAL: f64 = 3.2631;
/// 2 against 4 coupling passes per step on the two-layer particle at the defaults: the largest
/// move of ξ that still calls 2 passes enough, i.e. below the particle's own ±3.6-3.9 % spread
/// over meshes. This particle's ξ is round-off sensitive (the remesher's decisions under its
/// core), so the comparison is too: measured 0.66 %, then 1.9 % after the assembly's summation
/// order changed (per-mesh slot patterns); 4e-6 on Table IV's 40 µm one, where one pass moved ξ
/// by 1.0 %, data/studies/impact-coupling.csv; n = 1: identical, its viscosities never move by
/// the 5 % that triggers a second pass.
const COUPLING_BAND: f64 = 2.5e-2;

fn n1() -> Particle {
    Particle::uniform(20e-6, 180.0, 3400.0)
}

fn two_layer() -> Particle {
    Particle::two_layer(20e-6, 180.0, 3400.0, 0.36, 2800.0)
}

fn flight_particle_10_um() -> Particle {
    // the profile the study measured: flight's 10 µm particle on the axis of the jet calibrated
    // before the Knudsen factor was corrected (`flight --diameter-m 10e-6 --offset-m 0` then);
    // the present jet, with its substrate gas within Table II, freezes a 10 µm particle before
    // impact, and this pin is of the impact solver, so its input is fixed
    let p: flight::profile::Profile =
        serde_json::from_str(include_str!("data/ten-um-axis-flight-profile.json")).unwrap();
    assert_eq!(
        p.melted_fraction, 1.0,
        "the fully melted particle of the study"
    );
    Particle::from_profile(&p, None, None, "10 um profile").unwrap()
}

/// ξ at the end of spreading of a thermal run.
fn spread_xi(p: &Particle, mesh_over_d: f64, courant: f64, coupling_passes: usize) -> f64 {
    let phys = Physics::default();
    let num = Numerics {
        mesh_size_over_d: mesh_over_d,
        courant,
        coupling_iterations: coupling_passes,
        t_solid_max_s: 0.0,
        ..Numerics::default()
    };
    p.solve(&phys, &num, false, 0)
        .unwrap_or_else(|m| panic!("{m}"))
        .xi
}

/// All six runs of d/16, d/20, d/24 × C = 0.3 (the default), 0.15.
const FULL_GRID: [(f64, f64); 6] = [
    (16.0, 0.3),
    (16.0, 0.15),
    (20.0, 0.3),
    (20.0, 0.15),
    (24.0, 0.3),
    (24.0, 0.15),
];
/// Three meshes at the default C and the Courant number halved on the coarsest: for the two
/// particles whose runs cost 2-3× thermal n = 1's (the test command's time, README).
const LEAN_GRID: [(f64, f64); 4] = [(16.0, 0.3), (16.0, 0.15), (20.0, 0.3), (24.0, 0.3)];

/// The runs of `grid` (cells per d, C; the dearest last), two at a time, asserted against `finest` within
/// `band`, and halving C at each mesh asserted to move ξ by less than `band`; returns them as
/// (mesh, C, ξ).
fn pin(
    what: &str,
    p: &Particle,
    finest: f64,
    band: f64,
    grid: &[(f64, f64)],
) -> Vec<(f64, f64, f64)> {
    let settings = grid.to_vec();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let out = std::sync::Mutex::new(vec![f64::NAN; settings.len()]);
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                // the dearest runs (finest mesh, smallest C: the end of the grid) first, so
                // that the last run to finish is a cheap one and no core waits long idle
                let taken = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                let Some(k) = settings.len().checked_sub(taken + 1) else {
                    break;
                };
                let (n, c) = settings[k];
                let x = spread_xi(p, 1.0 / n, c, 2);
                out.lock().unwrap()[k] = x;
            });
        }
    });
    let xis = out.into_inner().unwrap();
    let runs: Vec<(f64, f64, f64)> = settings
        .iter()
        .zip(&xis)
        .map(|(&(n, c), &x)| (n, c, x))
        .collect();
    for &(n, c, x) in &runs {
        eprintln!(
            "{what}, d/{n}, C = {c}: ξ = {x:.5} ({:+.3} % from {finest})",
            100.0 * (x / finest - 1.0)
        );
    }
    for &(n, c, x) in &runs {
        assert!(
            (x / finest - 1.0).abs() < band,
            "{what}, d/{n}, C = {c}: ξ = {x}, finest {finest} ± {band}"
        );
    }
    for a in &runs {
        for b in runs.iter().filter(|b| b.0 == a.0 && b.1 == 0.5 * a.1) {
            assert!(
                (a.2 / b.2 - 1.0).abs() < band,
                "{what}: halving C on d/{} moves ξ {} → {}",
                a.0,
                a.2,
                b.2
            );
        }
    }
    runs
}

/// ξ of a reduced model for this particle, through the result line.
fn model_xi(p: &Particle, model: &str) -> f64 {
    let settings = Settings {
        model: model.into(),
        ..Settings::default()
    };
    let (line, failure) = impact::io::particle::simulate(p, &settings.prepare().unwrap(), &[]);
    assert!(failure.is_none(), "{model}: {failure:?}");
    let r = line.outcome.result().expect("a reduced model spreads");
    assert_eq!(r.model.name(), model, "{line}");
    assert!(r.model_reason.valid, "{model} must cover the case: {line}");
    r.xi.unwrap()
}

/// A model's error against the thermal solver's pinned ξ is within its stated bound.
fn within_bound(what: &str, model: impact::physics::reduced::Model, xi: f64, solver: f64) {
    let error = xi / solver - 1.0;
    let bound = model.error_bound();
    eprintln!(
        "{what}: {} ξ = {xi:.4}, error {:+.1} % (bound {:.0} %)",
        model.name(),
        100.0 * error,
        100.0 * bound
    );
    assert!(
        error.abs() <= bound,
        "{what}: {} error {error}",
        model.name()
    );
}

#[test]
fn thermal_n1_xi_over_three_meshes_and_two_courant_numbers_and_the_reduced_models_bounds() {
    use impact::physics::reduced::Model;
    pin("thermal n = 1", &n1(), XI_N1, BAND_N1, &FULL_GRID);
    let p = n1();
    for m in [Model::Madejski, Model::EnergyBalance, Model::Fit] {
        within_bound("thermal n = 1", m, model_xi(&p, m.name()), XI_N1);
    }
    within_bound(
        "thermal n = 1",
        Model::FemIsothermal,
        XI_N1_ISOTHERMAL,
        XI_N1,
    );
}

#[test]
fn two_layer_xi_over_three_meshes_and_two_courant_numbers_two_coupling_passes_and_the_decoupled_bound(
) {
    use impact::physics::reduced::Model;
    let p = two_layer();
    let runs = pin(
        "two-layer 0.36, 20 µm",
        &p,
        XI_TWO_LAYER,
        BAND_TWO_LAYER,
        &LEAN_GRID,
    );
    let default = runs
        .iter()
        .find(|r| r.0 == 24.0 && r.1 == 0.3)
        .expect("the default run")
        .2;
    let four = spread_xi(&p, 1.0 / 24.0, 0.3, 4);
    eprintln!("two-layer 0.36: 2 coupling passes ξ = {default:.6}, 4 passes {four:.6}");
    assert!(
        (default / four - 1.0).abs() < COUPLING_BAND,
        "2 passes {default}, 4 passes {four}"
    );
    within_bound(
        "two-layer 0.36, 20 µm",
        Model::Decoupled,
        model_xi(&p, "decoupled"),
        XI_TWO_LAYER,
    );
}

#[test]
fn flight_particle_xi_over_three_meshes_and_two_courant_numbers() {
    pin(
        "flight's 10 µm particle",
        &flight_particle_10_um(),
        XI_FLIGHT,
        BAND_FLIGHT,
        &LEAN_GRID,
    );
}
