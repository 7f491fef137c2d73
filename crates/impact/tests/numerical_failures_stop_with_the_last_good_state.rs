//! # Numerical failures cut the step, then stop with a diagnostic and the last good state
//!
//! Source: the failure contract of the issue (docs/design.md, "Outputs and the failure
//! contract"): an inverted element, a failed solve or a NaN must lead to a step cut, then to a
//! clear error that keeps the last good state, never to a plausible ξ. Each case is provoked on
//! the reference sphere (d = 20 µm, 180 m/s, d/12 mesh):
//! - inverted element: one interior mid-side node given 10⁶ m/s along its (straight) edge, which
//!   the mean-divergence penalty does not resist, with the Courant limit lifted so the step is
//!   not sized from that speed: every step folds the element until τ < τ_min;
//! - failed solve: a negative contact penalty makes the system indefinite at the node touching
//!   the substrate, so the Cholesky factorisation fails at every step size;
//! - NaN: one node's temperature is NaN (thermal viscosity), so its elements' viscosity is NaN.
//!
//! Parameter failure modes (studies `convergence penalty|contact|remesh-angle|viscosity`):
//! - penalty too strong: κ/μ = 1e12 makes the forward-error estimate of the flow solve (one
//!   refinement step) 9e-6 > 1e-6 at the first step; κ/μ = 1e9 (2e-7, ×500 above the default's
//!   1.8e-9, scaling as κ) still runs;
//! - contact penalty too weak: k_n = 1 × the diagonal misses the contact condition by 1e-2 of
//!   the smallest element at the first contact (accepted 1e-3; 1e2 misses by 1.7e-4). Too strong
//!   is no failure mode here: k_n enters the diagonal of the contact dof only, and 1e12 gave
//!   the same ξ and conditioning as the default 1e4;
//! - remeshing too eager: a 35° threshold remeshes at every step and is reported as a warning;
//! - remeshing too lax: a 2° threshold runs more than a tenth of its steps on elements flatter
//!   than 5° (more, smaller steps) and is reported as a warning; a failed step remeshes before it is cut further, so the mesh
//!   does not tangle;
//! - low viscosity: A = 0.2 mPa s (Re ≈ 26,000) crawls behind a contact-line jet; the step
//!   budget stops it with the diagnostic.
//!
//! Goal: `run` returns `Err` naming the cause, after at least one step cut (the message quotes
//! the last rejection), with a last good state whose elements are all valid.
//! Tolerances: none (the outcome is categorical).

use impact::droplet::{initial_droplet, Droplet, ThermalState};
use impact::numerics::Numerics;
use impact::physics::model::Physics;
use impact::run::outcome::Failure;
use impact::run::solver::run;

fn base() -> (Physics, Numerics) {
    let num = Numerics {
        mesh_size_over_d: 1.0 / 12.0,
        dt_min_s: 1e-11,
        max_steps: 400,
        ..Numerics::default()
    };
    (Physics::default(), num)
}

fn sphere(num: &Numerics, temperature: &dyn Fn(f64, f64) -> f64) -> Droplet {
    initial_droplet(
        20e-6,
        180.0,
        temperature,
        &Physics::default().material(),
        num,
    )
    .unwrap()
}

fn assert_valid(last: &Droplet) {
    for t in &last.mesh.tri {
        assert!(
            impact::fe::flow::element_quadrature(&last.mesh.x, t).is_ok(),
            "the last good state holds an inverted element"
        );
    }
    assert!(last.v.iter().flatten().all(|v| v.is_finite()));
}

fn expect_failure(result: Result<impact::run::outcome::Outcome, Failure>, cause: &str) -> Failure {
    let f = match result {
        Ok(o) => panic!("expected a failure, got ξ = {}", o.xi),
        Err(f) => f,
    };
    eprintln!("{}", f.message);
    assert!(
        (f.message.contains("time step fell below") || f.message.contains("step cut"))
            && f.message.contains("last rejection")
            && f.message.contains(cause),
        "message does not report the step cut and `{cause}`: {}",
        f.message
    );
    f
}

#[test]
fn inverted_element_cuts_the_step_then_stops() {
    let (phys, mut num) = base();
    num.courant = 1e6; // the step is not sized from the node's speed
    num.dt_max_s = 1e-9;
    let mut d = sphere(&num, &|_, _| 3400.0);
    // an interior mid-side node of a straight edge, moved along the edge
    let m = &d.mesh;
    let boundary: std::collections::HashSet<usize> =
        m.boundary.iter().flat_map(|(e, _)| *e).collect();
    let (t, k) = m
        .tri
        .iter()
        .find_map(|t| (3..6).find(|&k| !boundary.contains(&t[k])).map(|k| (*t, k)))
        .unwrap();
    let (a, b) = (t[k - 3], t[(k - 2) % 3]);
    let e = [m.x[b][0] - m.x[a][0], m.x[b][1] - m.x[a][1]];
    let l = e[0].hypot(e[1]);
    d.v[t[k]] = [1e6 * e[0] / l, 1e6 * e[1] / l];
    let f = expect_failure(run(d, 20e-6, &phys, &num, Some(3400.0), 0), "inverted");
    assert_valid(&f.last_good);
}

#[test]
fn failed_factorisation_cuts_the_step_then_stops() {
    let (phys, mut num) = base();
    num.contact_factor = -1e4;
    let d = sphere(&num, &|_, _| 3400.0);
    assert!(
        d.in_contact.iter().any(|c| *c),
        "the sphere touches the substrate"
    );
    let f = expect_failure(
        run(d, 20e-6, &phys, &num, Some(3400.0), 0),
        "not positive definite",
    );
    assert_eq!(f.last_good.t, 0.0);
    assert_valid(&f.last_good);
}

#[test]
fn nan_temperature_cuts_the_step_then_stops() {
    let (phys, num) = base();
    let mut d = sphere(&num, &|_, _| 3400.0);
    let i = d.mesh.tri[0][0];
    let mut t = d.thermal.temperature_K().to_vec();
    t[i] = f64::NAN;
    d.thermal = ThermalState::from_temperatures(&phys.material(), &t);
    let f = expect_failure(run(d, 20e-6, &phys, &num, None, 0), "not finite");
    assert_valid(&f.last_good);
}

/// Penalty too weak (κ/μ = 10 instead of 10⁷): the droplet compresses between remeshes, and the
/// run stops at the first remesh that would have to restore more than `max_volume_drift` (2 %)
/// of the volume, naming the penalty, instead of quietly restoring it; the default penalty
/// drifts by < 1e-3 on the same case (measured ≤ 3e-4).
#[test]
fn too_weak_a_penalty_stops_at_the_volume_drift() {
    let (phys, num) = base();
    assert_eq!(num.max_volume_drift, 2e-2, "the guard this test is about");
    let weak = Numerics {
        penalty_factor: 10.0,
        ..num
    };
    let f = match run(
        sphere(&weak, &|_, _| 3400.0),
        20e-6,
        &phys,
        &weak,
        Some(3400.0),
        0,
    ) {
        Ok(o) => panic!(
            "expected a failure, got ξ = {} (volume restored {:.3e})",
            o.xi, o.stats.volume_restored_rel
        ),
        Err(f) => f,
    };
    assert!(
        f.message.contains("volume drifted") && f.message.contains("penalty"),
        "{}",
        f.message
    );
    assert_valid(&f.last_good);
    let full = Numerics {
        max_steps: 200_000,
        ..num
    };
    let ok = run(
        sphere(&full, &|_, _| 3400.0),
        20e-6,
        &phys,
        &full,
        Some(3400.0),
        0,
    )
    .unwrap_or_else(|f| panic!("{}", f.message));
    assert!(
        ok.stats.max_remesh_volume_change < 1e-3,
        "{}",
        ok.stats.max_remesh_volume_change
    );
}

fn run_isothermal(
    num: &Numerics,
    phys: &Physics,
) -> Result<impact::run::outcome::Outcome, Failure> {
    run(
        sphere(num, &|_, _| 3400.0),
        20e-6,
        phys,
        num,
        Some(3400.0),
        0,
    )
}

fn failure(result: Result<impact::run::outcome::Outcome, Failure>) -> Failure {
    match result {
        Ok(o) => panic!("expected a failure, got ξ = {}", o.xi),
        Err(f) => {
            eprintln!("{}", f.message);
            f
        }
    }
}

#[test]
fn too_strong_a_penalty_stops_as_ill_conditioned() {
    let (phys, num) = base();
    let strong = Numerics {
        penalty_factor: 1e12,
        ..num
    };
    let f = failure(run_isothermal(&strong, &phys));
    assert!(
        f.message.contains("ill-conditioned") && f.message.contains("penalty factor"),
        "{}",
        f.message
    );
    assert_valid(&f.last_good);
    // three decades below, the same steps run on (they end at the step budget of `base`)
    let fine = Numerics {
        penalty_factor: 1e9,
        max_steps: 60,
        ..num
    };
    let f = failure(run_isothermal(&fine, &phys));
    assert!(f.message.contains("step budget"), "{}", f.message);
}

#[test]
fn too_weak_a_contact_penalty_stops_at_the_contact_miss() {
    let (phys, num) = base();
    let weak = Numerics {
        contact_factor: 1.0,
        ..num
    };
    let f = failure(run_isothermal(&weak, &phys));
    assert!(
        f.message.contains("contact condition missed")
            && f.message.contains("contact penalty factor"),
        "{}",
        f.message
    );
    assert_valid(&f.last_good);
}

#[test]
fn low_viscosity_crawl_stops_at_the_step_budget_with_its_diagnostic() {
    let (mut phys, num) = base();
    phys.viscosity_A_mPa_s = 0.2;
    let budget = Numerics {
        max_steps: 300,
        ..num
    };
    let f = failure(run_isothermal(&budget, &phys));
    // a budget below the default is named as the cause (the default budget's stop adds the
    // contact-line-jet reading, `verified Re`); the evidence of the crawl is in the message
    assert!(
        f.message.contains("step budget")
            && f.message.contains("max_steps = 300")
            && f.message.contains("times the impact speed"),
        "{}",
        f.message
    );
    assert_valid(&f.last_good);
}

#[test]
fn too_eager_or_too_lax_remeshing_is_reported_as_a_warning() {
    let (phys, num) = base();
    let run_with = |angle: f64| {
        let n = Numerics {
            remesh_angle_deg: angle,
            max_steps: 200_000,
            ..num
        };
        run_isothermal(&n, &phys).expect("runs to the end")
    };
    let lax = run_with(2.0);
    assert!(
        lax.stats
            .warnings
            .iter()
            .any(|w| w.contains("flatter than"))
            && lax.stats.min_angle_deg < 5.0,
        "{:?} (min angle {:.2}°)",
        lax.stats.warnings,
        lax.stats.min_angle_deg
    );
    let eager = run_with(35.0);
    assert!(
        eager
            .stats
            .warnings
            .iter()
            .any(|w| w.contains("remeshing threshold")),
        "{:?} ({} remeshes in {} steps)",
        eager.stats.warnings,
        eager.stats.remeshes,
        eager.stats.steps
    );
    let default = run_with(15.0);
    assert!(
        default.stats.warnings.is_empty(),
        "{:?}",
        default.stats.warnings
    );
    // at the default threshold no element gets as flat as the angle the lax warning names
    assert!(
        default.stats.min_angle_deg > impact::numerics::LAX_REMESH_ANGLE_DEG,
        "{}",
        default.stats.min_angle_deg
    );
}
