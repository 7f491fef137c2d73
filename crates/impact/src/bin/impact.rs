//! `impact`: spreading of a droplet on a rigid substrate, one JSON line per particle.
//!
//! Sample runs:
//! ```text
//! impact --uniform-temperature-K 3400 --diameter-m 20e-6 --velocity-m-s 180 --isothermal
//! flight --scene data/scenes/flight-offset-3.5mm.json | impact          # profile lines on stdin
//! ```
//! Heat conduction is not part of this stage yet: without `--isothermal` the viscosity follows
//! the initial temperature field, frozen (the output's `model` says so).

use clap::Parser;
use impact::model::{Physics, Wall};
use impact::scene::Settings;
use impact::solver::{initial_droplet, run, Outcome};
use std::io::{BufRead, Write};

#[derive(Parser, Debug)]
#[command(
    name = "impact",
    version,
    about = "Axisymmetric Lagrangian finite elements of a droplet hitting a rigid substrate; one JSON line per particle"
)]
struct Cli {
    /// Settings as JSON (schema splat.impact-scene/1, the keys of these flags with
    /// underscores); flags given here override the file's values.
    #[arg(long)]
    scene: Option<std::path::PathBuf>,
    /// Uniform initial temperature (K); without it, flight profile lines are read on stdin.
    #[arg(long = "uniform-temperature-K", allow_hyphen_values = true)]
    uniform_temperature_k: Option<f64>,
    /// Droplet diameter (m) (overrides the profile's).
    #[arg(long = "diameter-m", allow_hyphen_values = true)]
    diameter_m: Option<f64>,
    /// Impact velocity (m/s) (overrides the profile's).
    #[arg(long = "velocity-m-s", allow_hyphen_values = true)]
    velocity_m_s: Option<f64>,
    /// Viscosity μ(T_0) everywhere.
    #[arg(long)]
    isothermal: bool,
    /// Substrate temperature T_∞ (K) [default 1200] (recorded; used by the thermal stage).
    #[arg(long = "substrate-temperature-K", allow_hyphen_values = true)]
    substrate_temperature_k: Option<f64>,
    /// Substrate heat-transfer coefficient α_c (W/m²K) [default 1e6] (recorded; used by the
    /// thermal stage).
    #[arg(long = "alpha-c-W-m2K", allow_hyphen_values = true)]
    alpha_c: Option<f64>,
    /// Gas temperature T_G (K) [default 1800] (recorded; used by the thermal stage).
    #[arg(long = "gas-temperature-K", allow_hyphen_values = true)]
    gas_temperature_k: Option<f64>,
    /// Tangential condition at the substrate: `no-slip` [default] (the wall condition of a
    /// viscous liquid) or a Coulomb coefficient c_f in [0, 100] (the paper's reference is 0.2;
    /// see the README on why a resolved mesh needs no-slip).
    #[arg(long, value_parser = Wall::parse)]
    friction: Option<Wall>,
    /// A of eq. (37) (mPa s) [default 9.70].
    #[arg(long = "viscosity-A", allow_hyphen_values = true)]
    viscosity_a: Option<f64>,
    /// Surface tension (N/m) [default 0.5].
    #[arg(long = "surface-tension-N-m", allow_hyphen_values = true)]
    surface_tension: Option<f64>,
    /// Initial element size as a fraction of the diameter [default 1/24].
    #[arg(long = "mesh-size-over-d", allow_hyphen_values = true)]
    mesh_size_over_d: Option<f64>,
    /// Step budget: a run that has not finished spreading after this many steps stops with
    /// exit code 3 and its last good state.
    #[arg(long = "max-steps")]
    max_steps: Option<usize>,
    /// Snapshots (nodes, elements, fields) to add to the output line.
    #[arg(long)]
    frames: Option<usize>,
    /// On a lamella sheet (film thinner than 100 nm running faster than capillarity can hold
    /// it): `detach` [default] cuts a free sheet off as splashed mass (reported in `splash`) and
    /// goes on; `stop` ends the run at the first sheet without ξ; `continue` follows it.
    #[arg(long, value_parser = ["detach", "stop", "continue"])]
    sheet: Option<String>,
}

/// Defaults, overlaid by the scene file, overlaid by the flags given.
fn settings(cli: &Cli) -> Settings {
    let mut s = match &cli.scene {
        Some(path) => Settings::load(path).unwrap_or_else(|e| fail(&e, 2)),
        None => Settings::default(),
    };
    if cli.uniform_temperature_k.is_some() {
        s.uniform_temperature_K = cli.uniform_temperature_k;
    }
    if cli.diameter_m.is_some() {
        s.diameter_m = cli.diameter_m;
    }
    if cli.velocity_m_s.is_some() {
        s.velocity_m_s = cli.velocity_m_s;
    }
    s.isothermal |= cli.isothermal;
    s.substrate_temperature_K = cli
        .substrate_temperature_k
        .unwrap_or(s.substrate_temperature_K);
    s.alpha_c_W_m2K = cli.alpha_c.unwrap_or(s.alpha_c_W_m2K);
    s.gas_temperature_K = cli.gas_temperature_k.unwrap_or(s.gas_temperature_K);
    s.friction = cli.friction.unwrap_or(s.friction);
    s.viscosity_A_mPa_s = cli.viscosity_a.unwrap_or(s.viscosity_A_mPa_s);
    s.surface_tension_N_m = cli.surface_tension.unwrap_or(s.surface_tension_N_m);
    if cli.mesh_size_over_d.is_some() {
        s.mesh_size_over_d = cli.mesh_size_over_d;
    }
    if cli.max_steps.is_some() {
        s.max_steps = cli.max_steps;
    }
    s.frames = cli.frames.unwrap_or(s.frames);
    if let Some(v) = &cli.sheet {
        s.sheet = v.clone();
    }
    let origin = cli.scene.as_ref().map_or("arguments".to_string(), |p| {
        format!("{} with arguments", p.display())
    });
    s.validate()
        .unwrap_or_else(|e| fail(&format!("{origin}: {e}"), 2));
    s
}

fn fail(msg: &str, code: i32) -> ! {
    eprintln!("impact: {msg}");
    std::process::exit(code)
}

/// A particle to run: diameter, velocity, temperature as a function of distance from the centre.
struct Particle {
    diameter: f64,
    velocity: f64,
    radius_m: Vec<f64>,
    temperature_k: Vec<f64>,
    source: serde_json::Value,
}

impl Particle {
    fn temperature_at(&self, rho: f64) -> f64 {
        let r = &self.radius_m;
        let t = &self.temperature_k;
        if r.len() == 1 {
            return t[0];
        }
        let x = rho.clamp(r[0], *r.last().unwrap());
        let i = r.partition_point(|v| *v <= x).clamp(1, r.len() - 1);
        let w = (x - r[i - 1]) / (r[i] - r[i - 1]);
        t[i - 1] + w * (t[i] - t[i - 1])
    }
}

fn particles(cli: &Settings) -> Vec<Particle> {
    if let Some(t0) = cli.uniform_temperature_K {
        let d = cli.diameter_m.unwrap_or(20e-6);
        return vec![Particle {
            diameter: d,
            velocity: cli.velocity_m_s.unwrap_or(180.0),
            radius_m: vec![0.0],
            temperature_k: vec![t0],
            source: serde_json::json!({"uniform_temperature_K": t0}),
        }];
    }
    let stdin = std::io::stdin();
    let mut out = vec![];
    for (k, line) in stdin.lock().lines().enumerate() {
        let line = line.unwrap_or_else(|e| fail(&format!("stdin: {e}"), 1));
        if line.trim().is_empty() {
            continue;
        }
        let p: flight::profile::Profile = serde_json::from_str(&line).unwrap_or_else(|e| {
            fail(
                &format!("stdin line {}: not a flight profile ({e})", k + 1),
                2,
            )
        });
        if p.schema != flight::profile::PROFILE_SCHEMA {
            fail(
                &format!(
                    "stdin line {}: field `schema` = {}: accepted \"{}\"",
                    k + 1,
                    p.schema,
                    flight::profile::PROFILE_SCHEMA
                ),
                2,
            );
        }
        let outer = p.radius_m.last().copied().unwrap_or(0.0);
        if (outer - 0.5 * p.diameter_m).abs() > 1e-9 * p.diameter_m
            || p.radius_m.len() != p.temperature_K.len()
        {
            fail(&format!("stdin line {}: field `radius_m` must run to diameter_m/2 with one temperature per node", k + 1), 2);
        }
        let velocity = cli
            .velocity_m_s
            .or(p.impact_velocity_m_s)
            .unwrap_or_else(|| {
                fail(
                    &format!(
                        "stdin line {}: no `impact_velocity_m_s`; give --velocity-m-s",
                        k + 1
                    ),
                    2,
                )
            });
        let scale = cli.diameter_m.map(|d| d / p.diameter_m).unwrap_or(1.0);
        out.push(Particle {
            diameter: p.diameter_m * scale,
            velocity,
            radius_m: p.radius_m.iter().map(|r| r * scale).collect(),
            temperature_k: p.temperature_K.clone(),
            source: serde_json::json!({"profile_line": k + 1, "melted_fraction": p.melted_fraction}),
        });
    }
    if out.is_empty() {
        fail(
            "no --uniform-temperature-K and no profile lines on stdin",
            2,
        );
    }
    out
}

fn frames_json(o: &Outcome, phys: &Physics, isothermal: Option<f64>) -> serde_json::Value {
    serde_json::Value::Array(o.frames.iter().map(|d| impact::solver::frame_json(d, phys, isothermal)).collect())
}

fn main() {
    let cli = settings(&Cli::parse());
    let phys = cli.physics();
    let num = cli.numerics();
    let command: Vec<String> = std::env::args().collect();
    let mut code = 0;
    let stdout = std::io::stdout();
    for p in particles(&cli) {
        let start = std::time::Instant::now();
        let t0 = p.temperature_at(0.0);
        let drop = initial_droplet(
            p.diameter,
            p.velocity,
            &|r, z| p.temperature_at(r.hypot(z)),
            phys.density_kg_m3,
            &num,
        )
        .unwrap_or_else(|e| fail(&e, 3));
        let isothermal = if cli.isothermal {
            Some(p.temperature_at(0.5 * p.diameter))
        } else {
            None
        };
        let model = if cli.isothermal {
            "fem-isothermal"
        } else {
            "fem-frozen-temperature (no heat conduction yet)"
        };
        let mu_ref = phys.viscosity_Pa_s(isothermal.unwrap_or(t0));
        let elements = drop.mesh.tri.len();
        let line = match run(drop, p.diameter, &phys, &num, isothermal, cli.frames) {
            Ok(o) => {
                // a run stopped by the sheet criterion has not finished spreading: no ξ
                let stopped_by_sheet = o.stopped_by_sheet;
                let xi = |v: f64| {
                    if stopped_by_sheet {
                        serde_json::Value::Null
                    } else {
                        v.into()
                    }
                };
                serde_json::json!({
                    "schema": "splat.impact-result/1",
                    "status": if stopped_by_sheet { "lamella-sheet" } else { "spread" },
                    "sheet": o.sheet,
                    "splash": o.splash,
                    "model": model,
                    "diameter_m": p.diameter,
                    "velocity_m_s": p.velocity,
                    "reynolds": impact::model::reynolds(phys.density_kg_m3, p.velocity, p.diameter, mu_ref),
                    "xi": xi(o.xi),
                    "xi_contact": xi(o.xi_contact),
                    "t_spread_s": xi(o.t_spread_s),
                    "xi_history": o.xi_history.iter().step_by((o.xi_history.len() / 200).max(1)).collect::<Vec<_>>(),
                    "volume_rel_error": o.volume_rel_error,
                    "volume_restored_rel": o.volume_restored_rel,
                    "max_remesh_volume_change": o.max_remesh_volume_change,
                    "energy_budget": o.budget,
                    "energy_budget_closure_rel_error": o.budget.closure_rel_error(),
                    "steps": o.steps,
                    "rejected_steps": o.rejected_steps,
                    "remeshes": o.remeshes,
                    "factorizations": o.factorizations,
                    "wall_s": start.elapsed().as_secs_f64(),
                    "elements": o.droplet.mesh.tri.len(),
                    "initial_elements": elements,
                    "frames": if cli.frames > 0 { frames_json(&o, &phys, isothermal) } else { serde_json::Value::Null },
                    "provenance": {"program": "impact", "version": env!("CARGO_PKG_VERSION"), "command": command, "input": p.source,
                        "settings": &cli, "physics": phys, "numerics": num},
                "reference": cli.reference,
                })
            }
            Err(f) => {
                eprintln!(
                    "impact: numerical failure: {} (last good state at t = {:.4e} s)",
                    f.message, f.last_good.t
                );
                code = 3;
                serde_json::json!({
                    "schema": "splat.impact-result/1",
                    "failed": f.message,
                    "last_good_t_s": f.last_good.t,
                    "xi_at_failure": impact::solver::spreading(&f.last_good, p.diameter).0,
                    "last_good_state": impact::solver::frame_json(&f.last_good, &phys, isothermal),
                    "frames": if cli.frames > 0 {
                        serde_json::Value::Array(f.frames.iter().map(|d| impact::solver::frame_json(d, &phys, isothermal)).collect())
                    } else {
                        serde_json::Value::Null
                    },
                    "provenance": {"program": "impact", "version": env!("CARGO_PKG_VERSION"), "command": command, "input": p.source},
                })
            }
        };
        let mut out = stdout.lock();
        if writeln!(out, "{line}").and_then(|_| out.flush()).is_err() {
            std::process::exit(0); // reader closed the pipe
        }
    }
    std::process::exit(code);
}
