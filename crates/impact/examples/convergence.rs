//! Convergence studies of the reference impact (n = 1 of Table III, isothermal at 3400 K,
//! no-slip contact), each writing one CSV:
//!
//! ```text
//! cargo run --release -p impact --example convergence -- mesh OUT.csv [quick]
//!     initial mesh size d/N × Courant number C of τ = C h_min/|v|_max
//! cargo run --release -p impact --example convergence -- courant-limit OUT.csv
//!     the Courant limit (global or per element) × C under BDF2: n = 1 isothermal and
//!     thermal, n = 2 and n = 6 isothermal
//! cargo run --release -p impact --example convergence -- touchdown OUT.csv
//!     remeshing at touchdown on or off × C under BDF2: n = 1 isothermal and thermal, n = 2
//!     and n = 6 isothermal
//! cargo run --release -p impact --example convergence -- step-control OUT.csv
//!     the error-controlled flow step over its tolerance (the Courant step at C = 0.8 its
//!     cap): n = 1 and n = 6 isothermal
//! cargo run --release -p impact --example convergence -- round-off OUT.csv
//!     the defaults' round-off spread: n = 1 isothermal and thermal with the impact speed
//!     × (1 + k·1e-9), k = 0 … 7
//! cargo run --release -p impact --example convergence -- grad-div OUT.csv
//!     γ/μ of the grad-div term (flow::divergence_fluctuation) at the default mesh and step
//! cargo run --release -p impact --example convergence -- splat-resolution OUT.csv
//!     elements across the splat × smallest element size d/M of the remesher
//! cargo run --release -p impact --example convergence -- pocket OUT.csv
//!     height (d/M) below which gas pockets under the lamella are closed, for n = 1 and n = 6
//!     (d = 40 µm, the case whose lamella traps pockets)
//! cargo run --release -p impact --example convergence -- sheet-thickness OUT.csv
//!     rupture thickness of the sheet criterion (cut-off films), for n = 10 (A = 0.97)
//! cargo run --release -p impact --example convergence -- heat-step OUT.csv
//!     largest temperature change per step of the heat-only phase, thermal n = 1 (t_es)
//! cargo run --release -p impact --example convergence -- pins OUT.csv
//!     the ξ pins of the tests (thermal n = 1; the two-layer 36 % particle at 40 µm and 20 µm;
//!     the 3.5 mm flight particle, 40 µm, and flight's default 10 µm particle), to the end of
//!     spreading, over d/16-d/48 × C = 0.2 / 0.1; SPLAT_PREFIX=CASE runs one case
//! cargo run --release -p impact --example convergence -- coupling OUT.csv
//!     passes of the staggered flow-heat coupling per step (1, 2, 4): thermal n = 1 and the
//!     two-layer 36 % particle (Table IV)
//! cargo run --release -p impact --example convergence -- penalty OUT.csv
//!     κ/μ of the volumetric penalty (too weak loses volume, too strong ill-conditions)
//! cargo run --release -p impact --example convergence -- contact OUT.csv
//!     the contact stiffness k_n over the node's diagonal
//! cargo run --release -p impact --example convergence -- remesh-angle OUT.csv
//!     the minimum angle that triggers a remesh, thermal n = 1
//! cargo run --release -p impact --example convergence -- viscosity OUT.csv
//!     A of eq. (37) below the paper's range, isothermal n = 1 geometry
//! ```
//!
//! Each row: the varied settings, ξ, ξ_contact, t_s, volume error, energy-budget closure, the
//! kinetic energy the remeshing transfers changed (fraction of the initial), the volume fraction
//! cut off as sheets, steps, remeshes, wall time (s), the status, t_solid_end_s, the heat-only
//! steps, the flow solve's error estimate, the contact miss and ξ_bulk (the footprint of 99 % of
//! the volume, `impact::remesh::shape::bulk_spreading`). Two runs at a time.

use impact::io::particle::Particle;
use impact::numerics::Numerics;
use impact::physics::model::{Physics, Wall};
use impact::run::solver::run;
use std::io::Write;

const HEADER: &str = "xi,xi_contact,t_spread_s,volume_rel_error,energy_closure,remesh_kinetic_rel,splashed_volume_fraction,steps,remeshes,wall_s,status,t_solid_end_s,heat_only_steps,solve_error_estimate,contact_violation,xi_bulk";

/// A Table III case, isothermal: diameter (m), velocity (m/s), T_0 (K), physics.
#[derive(Clone)]
struct Case {
    diameter_m: f64,
    velocity_m_s: f64,
    phys: Physics,
    /// With heat and solidification (else isothermal).
    thermal: bool,
    /// A two-layer particle: melted (shell) fraction and core temperature (K), shell at 3400 K.
    two_layer: Option<(f64, f64)>,
    /// A particle of its own (a flight profile), in place of the uniform or two-layer one.
    particle: Option<Particle>,
}

fn reference() -> Case {
    Case {
        diameter_m: 20e-6,
        velocity_m_s: 180.0,
        phys: Physics {
            wall: Wall::NoSlip,
            ..Physics::default()
        },
        thermal: false,
        two_layer: None,
        particle: None,
    }
}

/// One isothermal run (3400 K) of the case with these numerics, as the CSV columns after the
/// settings.
fn row(case: &Case, num: &Numerics) -> String {
    let phys = case.phys;
    let t0 = std::time::Instant::now();
    let particle = match (&case.particle, case.two_layer) {
        (Some(p), _) => p.clone(),
        (None, Some((a, core))) => {
            Particle::two_layer(case.diameter_m, case.velocity_m_s, 3400.0, a, core)
        }
        (None, None) => Particle::uniform(case.diameter_m, case.velocity_m_s, 3400.0),
    };
    let dia = particle.diameter;
    let d = particle.droplet(&phys, num).unwrap();
    let isothermal = (!case.thermal).then_some(3400.0);
    match run(d, dia, &phys, num, isothermal, 0) {
        Ok(o) if o.stopped_by_sheet => {
            let sh = o.stats.sheet.unwrap();
            format!(
                ",,,,,,,{},{},{:.2},sheet at t = {:.3e} s (root xi {:.3}; tip {:.3}),,,,,",
                o.stats.steps,
                o.stats.remeshes,
                t0.elapsed().as_secs_f64(),
                sh.t_s,
                sh.xi_root,
                sh.xi_tip
            )
        }
        Ok(o) => format!(
            "{:.5},{:.5},{:.4e},{:.3e},{:.3e},{:.3e},{:.3e},{},{},{:.2},ok,{},{},{:.3e},{:.3e},{:.5}",
            o.xi,
            o.xi_contact,
            o.t_spread_s,
            o.stats.volume_rel_error,
            o.stats.energy_budget.closure_rel_error(),
            o.stats.energy_budget.remesh_J / o.stats.energy_budget.initial_kinetic_J,
            o.stats.splash.map_or(0.0, |s| s.volume_fraction),
            o.stats.steps,
            o.stats.remeshes,
            t0.elapsed().as_secs_f64(),
            o.solidification
                .as_ref()
                .and_then(|s| s.t_solid_end_s)
                .map_or(String::new(), |t| format!("{t:.4e}")),
            o.solidification
                .as_ref()
                .map_or(String::new(), |s| s.heat_only_steps.to_string()),
            o.stats.max_solve_error_estimate,
            o.stats.max_contact_violation,
            o.xi_bulk,
        ),
        Err(f) => format!(
            ",,,,,,,,,{:.2},failed: {},,,,,",
            t0.elapsed().as_secs_f64(),
            f.message.replace(',', ";")
        ),
    }
}

/// The Table IV particle of the 3.5 mm flight path (40 µm, shipped 13,000 K jet, 3.5 mm off the
/// axis: a molten shell over a mushy core).
fn flight_particle_3_5_mm() -> Particle {
    let p = flight::run::shipped_jet_profile(40e-6, 0.0035).unwrap();
    Particle::from_profile(&p, None, None, "3.5 mm profile").unwrap()
}

/// The 10 µm particle the self-convergence test pins: flight's on the axis of the 13,000 K jet
/// as calibrated before the Knudsen correction, fully melted, its surface hotter than its
/// centre (the stored profile; the present jet freezes a 10 µm particle before impact).
fn flight_particle_10_um() -> Particle {
    let p: flight::profile::Profile = serde_json::from_str(include_str!(
        "../tests/data/ten-um-axis-flight-profile.json"
    ))
    .unwrap();
    Particle::from_profile(&p, None, None, "10 um profile").unwrap()
}

/// One run of a study: its settings (the CSV's first columns), the case and its numerics.
type Run = (String, Case, Numerics);

/// The thermal n = 1 case: the reference with heat and solidification.
/// Table III n = 2 isothermal: the reference at 120 m/s.
fn table3_n2() -> Case {
    Case {
        velocity_m_s: 120.0,
        ..reference()
    }
}

/// Table III n = 6 isothermal: the reference at 40 µm.
fn table3_n6() -> Case {
    Case {
        diameter_m: 40e-6,
        ..reference()
    }
}

/// A setting's key in the numerics (its serde name: `bdf2`, `element`), for a study's labels.
fn key_of(setting: impl serde::Serialize) -> String {
    serde_json::to_value(setting)
        .unwrap()
        .as_str()
        .unwrap()
        .to_string()
}

fn thermal_reference() -> Case {
    Case {
        thermal: true,
        ..reference()
    }
}

/// The two-layer 36 % particle of Table IV (40 µm, core at 2800 K), thermal.
fn two_layer_0_36() -> Case {
    Case {
        diameter_m: 40e-6,
        two_layer: Some((0.36, 2800.0)),
        ..thermal_reference()
    }
}

/// One run of `case` per value of `values`, each with `set(value)` applied to `base` and the
/// value's `label` as its settings.
fn one_per_value<T: Copy>(
    case: &Case,
    base: Numerics,
    values: &[T],
    label: impl Fn(T) -> String,
    set: impl Fn(&mut Numerics, T),
) -> Vec<Run> {
    values
        .iter()
        .map(|&v| {
            let mut num = base;
            set(&mut num, v);
            (label(v), case.clone(), num)
        })
        .collect()
}

/// Initial mesh size d/N × Courant number C of τ = C h_min/|v|_max (`quick`: two meshes, one C).
fn mesh_study(quick: bool, base: Numerics) -> (&'static str, Vec<Run>) {
    let sizes: &[f64] = if quick {
        &[12.0, 16.0]
    } else {
        &[12.0, 16.0, 24.0, 32.0, 48.0]
    };
    let courants: &[f64] = if quick { &[0.3] } else { &[0.4, 0.3, 0.15] };
    let mut runs = vec![];
    for &n in sizes {
        for &c in courants {
            runs.push((
                format!("{n},{c}"),
                reference(),
                Numerics {
                    mesh_size_over_d: 1.0 / n,
                    courant: c,
                    ..base
                },
            ));
        }
    }
    ("cells_per_diameter,courant", runs)
}

/// The flow step's time scheme × Courant number C, isothermal n = 1 at d/24 and d/48, thermal
/// n = 1 at d/24, and isothermal n = 2 (120 m/s) and n = 6 (40 µm) of Table III at d/24
/// (`data/studies/impact-flow-scheme.csv`).
fn flow_scheme_study(base: Numerics) -> (&'static str, Vec<Run>) {
    use impact::numerics::FlowScheme;
    let mut runs = vec![];
    let n2 = table3_n2();
    let n6 = table3_n6();
    let sweeps: [(&str, Case, f64, FlowScheme, &[f64]); 10] = [
        (
            "isothermal",
            reference(),
            24.0,
            FlowScheme::BackwardEuler,
            &[0.4, 0.3, 0.2, 0.1, 0.05],
        ),
        (
            "isothermal",
            reference(),
            24.0,
            FlowScheme::Bdf2,
            &[0.8, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 0.05],
        ),
        (
            "isothermal",
            reference(),
            48.0,
            FlowScheme::BackwardEuler,
            &[0.2, 0.1, 0.05],
        ),
        (
            "isothermal",
            reference(),
            48.0,
            FlowScheme::Bdf2,
            &[0.4, 0.3, 0.1, 0.05],
        ),
        (
            "thermal",
            thermal_reference(),
            24.0,
            FlowScheme::BackwardEuler,
            &[0.2, 0.1],
        ),
        (
            "thermal",
            thermal_reference(),
            24.0,
            FlowScheme::Bdf2,
            &[0.4, 0.3, 0.2, 0.1],
        ),
        (
            "isothermal-n2",
            n2.clone(),
            24.0,
            FlowScheme::BackwardEuler,
            &[0.2, 0.1, 0.05],
        ),
        (
            "isothermal-n2",
            n2,
            24.0,
            FlowScheme::Bdf2,
            &[0.3, 0.25, 0.2, 0.15, 0.1],
        ),
        (
            "isothermal-n6",
            n6.clone(),
            24.0,
            FlowScheme::BackwardEuler,
            &[0.2, 0.1, 0.05],
        ),
        (
            "isothermal-n6",
            n6,
            24.0,
            FlowScheme::Bdf2,
            &[0.3, 0.25, 0.2, 0.15, 0.1],
        ),
    ];
    for (name, case, n, scheme, courants) in sweeps {
        // the scheme's key, as `numerics.flow_scheme` takes it
        let label = key_of(scheme);
        for &c in courants {
            runs.push((
                format!("{name},{label},{n},{c}"),
                case.clone(),
                Numerics {
                    mesh_size_over_d: 1.0 / n,
                    courant: c,
                    flow_scheme: scheme,
                    ..base
                },
            ));
        }
    }
    ("case,scheme,cells_per_diameter,courant", runs)
}

/// The Courant limit (global h_min/|v|_max, or each element's h_e/|v|_e) × C under BDF2 at
/// d/24: isothermal n = 1, thermal n = 1, and isothermal n = 2 and n = 6 of Table III
/// (`data/studies/impact-courant-limit.csv`).
fn courant_limit_study(base: Numerics) -> (&'static str, Vec<Run>) {
    use impact::numerics::CourantLimit;
    let n2 = table3_n2();
    let n6 = table3_n6();
    let sweeps: [(&str, Case, CourantLimit, &[f64]); 8] = [
        (
            "isothermal",
            reference(),
            CourantLimit::Global,
            &[0.4, 0.3, 0.2],
        ),
        (
            "isothermal",
            reference(),
            CourantLimit::Element,
            &[0.5, 0.4, 0.3, 0.25, 0.2],
        ),
        ("thermal", thermal_reference(), CourantLimit::Global, &[0.3]),
        (
            "thermal",
            thermal_reference(),
            CourantLimit::Element,
            &[0.3, 0.2],
        ),
        ("isothermal-n2", n2.clone(), CourantLimit::Global, &[0.3]),
        ("isothermal-n2", n2, CourantLimit::Element, &[0.3, 0.2]),
        ("isothermal-n6", n6.clone(), CourantLimit::Global, &[0.3]),
        ("isothermal-n6", n6, CourantLimit::Element, &[0.3, 0.2]),
    ];
    let mut runs = vec![];
    for (name, case, limit, courants) in sweeps {
        // the limit's key, as `numerics.courant_limit` takes it
        let label = key_of(limit);
        for &c in courants {
            runs.push((
                format!("{name},{label},{c}"),
                case.clone(),
                Numerics {
                    courant: c,
                    courant_limit: limit,
                    ..base
                },
            ));
        }
    }
    ("case,courant_limit,courant", runs)
}

/// Remeshing at touchdown (on, the default, or off: the contact set then grows by the gap
/// capture alone) × C under BDF2 at d/24: isothermal n = 1, thermal n = 1, and isothermal n = 2
/// and n = 6 of Table III (`data/studies/impact-touchdown.csv`).
fn touchdown_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let n2 = table3_n2();
    let n6 = table3_n6();
    let sweeps: [(&str, Case, &[f64]); 4] = [
        ("isothermal", reference(), &[0.3, 0.2, 0.1]),
        ("thermal", thermal_reference(), &[0.3, 0.2]),
        ("isothermal-n2", n2, &[0.3, 0.2]),
        ("isothermal-n6", n6, &[0.3, 0.2]),
    ];
    let mut runs = vec![];
    for (name, case, courants) in sweeps {
        for touchdown in [true, false] {
            for &c in courants {
                runs.push((
                    format!("{name},{touchdown},{c}"),
                    case.clone(),
                    Numerics {
                        courant: c,
                        remesh_on_touchdown: touchdown,
                        ..base
                    },
                ));
            }
        }
    }
    ("case,remesh_on_touchdown,courant", runs)
}

/// The error-controlled flow step (`numerics.flow_step_tolerance`, the Courant step at C = 0.8
/// its cap) over the tolerance, against the Courant step alone, under BDF2 at d/24: isothermal
/// n = 1 and n = 6 (`data/studies/impact-step-control.csv`).
fn step_control_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let n6 = table3_n6();
    let mut runs = vec![];
    for (name, case, tolerances) in [
        (
            "isothermal",
            reference(),
            &[1e-1, 3e-2, 1e-2, 3e-3, 1e-3][..],
        ),
        ("isothermal-n6", n6, &[3e-2, 1e-2][..]),
    ] {
        for &tol in tolerances {
            runs.push((
                format!("{name},{tol:e},0.8"),
                case.clone(),
                Numerics {
                    courant: 0.8,
                    flow_step_tolerance: Some(tol),
                    ..base
                },
            ));
        }
    }
    ("case,flow_step_tolerance,courant", runs)
}

/// The round-off spread of the defaults: the impact speed × (1 + k·1e-9), k = 0 … 7, a change
/// of the input far below any physical one, isothermal and thermal n = 1
/// (`data/studies/impact-round-off.csv`): the spread of ξ (and t_es) over k is what a change
/// of the arithmetic moves a result by, the floor of every band that compares two runs.
fn round_off_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let mut runs = vec![];
    for (name, case) in [
        ("isothermal", reference()),
        ("thermal", thermal_reference()),
    ] {
        for k in 0..8 {
            runs.push((
                format!("{name},{k}"),
                Case {
                    velocity_m_s: case.velocity_m_s * (1.0 + k as f64 * 1e-9),
                    ..case.clone()
                },
                base,
            ));
        }
    }
    ("case,speed_change_1e-9", runs)
}

/// γ/μ of the grad-div term at the default mesh and step.
fn grad_div_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let runs = one_per_value(
        &reference(),
        base,
        &[0.0, 10.0, 30.0, 100.0, 300.0, 1000.0],
        |g| format!("{g}"),
        |num, g| num.grad_div_factor = g,
    );
    ("grad_div_over_mu", runs)
}

/// Elements across the splat × smallest element size d/M of the remesher.
fn splat_resolution_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let mut runs = vec![];
    for across in [3.0, 4.0, 6.0] {
        for m in [200.0, 400.0, 800.0] {
            runs.push((
                format!("{across},{m}"),
                reference(),
                Numerics {
                    elements_across: across,
                    min_size_over_d: 1.0 / m,
                    ..base
                },
            ));
        }
    }
    ("elements_across,min_size_d_over", runs)
}

/// The height (d/M) below which gas pockets under the lamella are closed, for n = 1 and n = 6
/// (d = 40 µm, the case whose lamella traps pockets).
fn pocket_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let n6 = table3_n6();
    let mut runs = vec![];
    for (name, case) in [("n1", reference()), ("n6", n6)] {
        runs.extend(one_per_value(
            &case,
            base,
            &[800.0, 400.0, 200.0, 100.0],
            |m| format!("{name},{m}"),
            |num, m| num.pocket_height_over_d = 1.0 / m,
        ));
    }
    ("case,pocket_height_d_over", runs)
}

/// The heat-only phase's step control (largest temperature change per step), thermal n = 1 to
/// complete solidification.
fn heat_step_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let runs = one_per_value(
        &thermal_reference(),
        base,
        &[40.0, 20.0, 10.0, 5.0, 2.5],
        |dt_k| format!("{dt_k}"),
        |num, dt_k| num.heat_dT_K = dt_k,
    );
    ("heat_dT_K", runs)
}

/// Passes of the staggered flow-heat coupling per step (eq. (33)): thermal n = 1 and the
/// two-layer 36 % particle of Table IV (40 µm, core at 2800 K).
fn coupling_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let mut runs = vec![];
    for (name, case) in [
        ("n1", thermal_reference()),
        ("two-layer-0.36", two_layer_0_36()),
    ] {
        runs.extend(one_per_value(
            &case,
            base,
            &[1, 2, 4],
            |passes| format!("{name},{passes}"),
            |num, passes| num.coupling_iterations = passes,
        ));
    }
    ("case,coupling_iterations", runs)
}

/// The cases whose ξ the tests pin (tests/xi_is_pinned_by_self_convergence.rs), to the end of
/// spreading (the heat-only phase that follows does not move the outline), over d/16-d/48 ×
/// C = 0.2 / 0.1.
fn pins_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let n1 = thermal_reference();
    let flown = Case {
        particle: Some(flight_particle_3_5_mm()),
        ..n1.clone()
    };
    // the cheap pair the tests pin (a 40 µm particle costs the CI 4-8x more)
    let layered_20 = Case {
        two_layer: Some((0.36, 2800.0)),
        ..n1.clone()
    };
    let flown_10 = Case {
        particle: Some(flight_particle_10_um()),
        ..n1.clone()
    };
    let mut runs = vec![];
    for (name, case) in [
        ("n1-thermal", n1),
        ("two-layer-0.36", two_layer_0_36()),
        ("flight-3.5mm", flown),
        ("two-layer-0.36-20um", layered_20),
        ("flight-10um", flown_10),
    ] {
        for n in [16.0, 20.0, 24.0, 32.0, 48.0] {
            for c in [0.2, 0.1] {
                runs.push((
                    format!("{name},{n},{c}"),
                    case.clone(),
                    Numerics {
                        mesh_size_over_d: 1.0 / n,
                        courant: c,
                        t_solid_max_s: 0.0,
                        ..base
                    },
                ));
            }
        }
    }
    ("case,cells_per_diameter,courant", runs)
}

/// κ/μ of the volumetric penalty: too weak loses volume (the remesh-drift guard stops the run),
/// too strong ill-conditions the flow system (the refinement estimate).
fn penalty_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let runs = one_per_value(
        &reference(),
        base,
        &[1e3, 1e5, 1e7, 1e9, 1e10, 1e11, 1e12, 1e13],
        |k| format!("{k:e}"),
        |num, k| num.penalty_factor = k,
    );
    ("penalty_factor", runs)
}

/// k_n relative to the node's diagonal: too small misses the contact condition, too large
/// ill-conditions the system.
fn contact_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let runs = one_per_value(
        &reference(),
        base,
        &[1e-2, 1.0, 1e1, 1e2, 1e4, 1e8, 1e12],
        |k| format!("{k:e}"),
        |num, k| num.contact_factor = k,
    );
    ("contact_factor", runs)
}

/// The minimum angle that triggers a remesh, thermal n = 1 (the transfer's diffusion of the
/// temperature field shows in the enthalpy budget).
fn remesh_angle_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let runs = one_per_value(
        &thermal_reference(),
        base,
        &[2.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0],
        |a| format!("{a}"),
        |num, a| num.remesh_angle_deg = a,
    );
    ("remesh_angle_deg", runs)
}

/// A of eq. (37) below the paper's range, isothermal n = 1 geometry.
fn viscosity_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let runs = [9.7, 4.0, 2.0, 1.4, 1.0, 0.7, 0.5]
        .into_iter()
        .map(|a| {
            let mut case = reference();
            case.phys.viscosity_A_mPa_s = a;
            (format!("{a}"), case, base)
        })
        .collect();
    ("viscosity_A_mPa_s", runs)
}

/// The rupture thickness of the sheet criterion (cut-off films), for n = 10 (A = 0.97).
fn sheet_thickness_study(base: Numerics) -> (&'static str, Vec<Run>) {
    let runs = [50e-9, 100e-9, 200e-9]
        .into_iter()
        .map(|h| {
            let mut case = reference();
            case.phys.viscosity_A_mPa_s = 0.97;
            case.phys.sheet_thickness_m = h;
            (format!("{h:e}"), case, base)
        })
        .collect();
    ("sheet_thickness_m", runs)
}

/// The settings' header and the runs of the study named `study`, or None for an unknown name.
fn study_runs(study: &str, quick: bool, base: Numerics) -> Option<(&'static str, Vec<Run>)> {
    Some(match study {
        "mesh" => mesh_study(quick, base),
        "flow-scheme" => flow_scheme_study(base),
        "courant-limit" => courant_limit_study(base),
        "touchdown" => touchdown_study(base),
        "step-control" => step_control_study(base),
        "round-off" => round_off_study(base),
        "grad-div" => grad_div_study(base),
        "splat-resolution" => splat_resolution_study(base),
        "pocket" => pocket_study(base),
        "heat-step" => heat_step_study(base),
        "coupling" => coupling_study(base),
        "pins" => pins_study(base),
        "penalty" => penalty_study(base),
        "contact" => contact_study(base),
        "remesh-angle" => remesh_angle_study(base),
        "viscosity" => viscosity_study(base),
        "sheet-thickness" => sheet_thickness_study(base),
        _ => return None,
    })
}

/// The CSV rows of `runs` (settings, then `row`), two runs at a time, in the order of `runs`.
fn run_two_at_a_time(runs: &[Run]) -> Vec<String> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let rows = std::sync::Mutex::new(vec![String::new(); runs.len()]);
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                let Some((settings, case, num)) = runs.get(k) else {
                    break;
                };
                let line = format!("{settings},{}\n", row(case, num));
                eprint!("{line}");
                rows.lock().unwrap()[k] = line;
            });
        }
    });
    rows.into_inner().unwrap()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: convergence (mesh|flow-scheme|courant-limit|touchdown|step-control|round-off|grad-div|splat-resolution|pocket|heat-step|coupling|pins|penalty|contact|remesh-angle|viscosity|sheet-thickness) OUT.csv [quick] [converged-inverse-map]";
    let study = args.get(1).expect(usage).as_str();
    let out = args.get(2).expect(usage).clone();
    let quick = args.iter().any(|a| a == "quick");
    // converged-inverse-map: the study under the remeshing's converged point location
    // (`numerics.inverse_map = converged`, not yet the default)
    let inverse_map = if args.iter().any(|a| a == "converged-inverse-map") {
        impact::numerics::InverseMap::Converged
    } else {
        impact::numerics::InverseMap::FourIterations
    };
    let base = Numerics {
        trace: std::env::var_os("SPLAT_TRACE").is_some(),
        inverse_map,
        ..Numerics::default()
    };
    let (settings_header, mut runs) =
        study_runs(study, quick, base).unwrap_or_else(|| panic!("{usage}"));
    // SPLAT_ONLY=SETTINGS runs only the row with these settings (debugging one case);
    // SPLAT_PREFIX=P only the rows whose settings start with P (one case of a study)
    if let Ok(only) = std::env::var("SPLAT_ONLY") {
        runs.retain(|(settings, _, _)| *settings == only);
    }
    if let Ok(prefix) = std::env::var("SPLAT_PREFIX") {
        runs.retain(|(settings, _, _)| settings.starts_with(&prefix));
    }
    let mut csv = format!("{settings_header},{HEADER}\n");
    for line in run_two_at_a_time(&runs) {
        csv.push_str(&line);
    }
    // written whole, then renamed (a reader never sees half a table)
    let tmp = format!("{out}.tmp");
    std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(csv.as_bytes()))
        .expect("write");
    std::fs::rename(&tmp, &out).expect("rename");
}
