//! `impact`: spreading of a droplet on a rigid substrate, one JSON line per particle.
//!
//! Sample runs:
//! ```text
//! impact --uniform-temperature-K 3400 --diameter-m 20e-6 --velocity-m-s 180 --isothermal
//! flight --scene data/scenes/flight-offset-3.5mm.json | impact          # profile lines on stdin
//! ```
//! Without `--isothermal` the run is thermal: heat conduction and solidification coupled to the
//! flow, then heat alone to complete solidification (`model` `fem-thermal`).

use clap::Parser;
use flight::error::{EXIT_INPUT, EXIT_IO, EXIT_NUMERICS};
use impact::io::particle::Particle;
use impact::io::scene::{Prepared, Settings};
use impact::physics::model::Wall;
use std::io::{BufRead, Write};

#[derive(Parser, Debug)]
#[command(
    name = "impact",
    version,
    about = "Axisymmetric Lagrangian finite elements of a droplet hitting a rigid substrate; one JSON line per particle",
    after_help = flight::error::EXIT_CODES_HELP
)]
struct Cli {
    /// Settings as JSON (schema splat.impact-scene/1, the keys of these flags with
    /// underscores, `--numerics KEY=VALUE` the key KEY of its `numerics` object); flags given
    /// here override the file's values.
    #[arg(long)]
    scene: Option<std::path::PathBuf>,
    /// Uniform initial temperature (K) [default none: flight profile lines are read on stdin];
    /// alias --initial-temperature-K, flight's name for a particle's initial temperature.
    #[arg(
        long = "uniform-temperature-K",
        visible_alias = "initial-temperature-K",
        allow_hyphen_values = true
    )]
    uniform_temperature_k: Option<f64>,
    /// With --uniform-temperature-K (then the shell's temperature): a two-layer particle, a
    /// molten shell of this volume fraction over a solid core (needs --core-temperature-K)
    /// [default none].
    #[arg(long = "melted-fraction", allow_hyphen_values = true)]
    melted_fraction: Option<f64>,
    /// Temperature (K) of the two-layer particle's solid core, below the solidus [default none:
    /// a uniform particle].
    #[arg(long = "core-temperature-K", allow_hyphen_values = true)]
    core_temperature_k: Option<f64>,
    /// Droplet diameter (m) (overrides the profile's) [default the profile's; 20e-6 for a
    /// uniform particle].
    #[arg(long = "diameter-m", allow_hyphen_values = true)]
    diameter_m: Option<f64>,
    /// Impact velocity (m/s) (overrides the profile's) [default the profile's; 180 for a
    /// uniform particle].
    #[arg(long = "velocity-m-s", allow_hyphen_values = true)]
    velocity_m_s: Option<f64>,
    /// Viscosity μ(T_0) everywhere (the model fem-isothermal) [default off: thermal].
    #[arg(long)]
    isothermal: bool,
    /// Spreading model: `auto` [default] (the cheapest whose validity covers the particle and
    /// whose known error is within --model-tolerance), `madejski`, `energy-balance`, `fit`,
    /// `decoupled`,
    /// `fem-isothermal`, `fem-thermal`.
    #[arg(long)]
    model: Option<String>,
    /// Relative error of ξ that `--model auto` may accept [default 0.01: the solver]. Old
    /// spelling: --tolerance.
    #[arg(long = "model-tolerance", alias = "tolerance")]
    model_tolerance: Option<f64>,
    /// Substrate temperature T_∞ (K) [default 1200] (the substrate heat sink).
    #[arg(long = "substrate-temperature-K", allow_hyphen_values = true)]
    substrate_temperature_k: Option<f64>,
    /// Substrate heat-transfer coefficient α_c (W/m²K) [default 1e6] (the heat sink
    /// α_c (T − T_∞)).
    #[arg(long = "alpha-c-W-m2K", allow_hyphen_values = true)]
    alpha_c: Option<f64>,
    /// Gas temperature T_G (K) [default 1800] (radiation of the free surface); alias
    /// --ambient-temperature-K, flight's name for the surroundings' temperature.
    #[arg(
        long = "gas-temperature-K",
        visible_alias = "ambient-temperature-K",
        allow_hyphen_values = true
    )]
    gas_temperature_k: Option<f64>,
    /// Substrate: `heat-sink` [default] (the splat loses α_c (T − T_∞)), or a conducting
    /// `zirconia` or `steel` substrate under the contact resistance 1/α_c (Fig. 11).
    #[arg(long, value_parser = ["heat-sink", "zirconia", "steel"])]
    substrate: Option<String>,
    /// Tangential condition at the substrate: `no-slip` [default] (the wall condition of a
    /// viscous liquid) or a Coulomb coefficient c_f in [0, 100] (the paper's reference is 0.2;
    /// see the README on why a resolved mesh needs no-slip).
    #[arg(long, value_parser = Wall::parse)]
    friction: Option<Wall>,
    /// The particle's material: a shipped name (zirconia, alumina) or a material file
    /// (data/materials/NAME.json) [default: a flight profile's own material, else zirconia]; it
    /// sets the melt's viscosity law, solid viscosity, surface tension and density. A material
    /// that contradicts a piped profile's is refused.
    #[arg(long)]
    material: Option<String>,
    /// A of eq. (37) (mPa s) [default the material's: 9.70 for zirconia]; old name --viscosity-A.
    #[arg(
        long = "viscosity-A-mPa-s",
        alias = "viscosity-A",
        allow_hyphen_values = true
    )]
    viscosity_a: Option<f64>,
    /// Viscosity at the solidus (Pa s) [default the material's: 1e3 for zirconia]: μ rises exponentially from μ(T_L) of
    /// eq. (37) to it between the liquidus and the solidus.
    #[arg(long = "solid-viscosity-Pa-s")]
    solid_viscosity: Option<f64>,
    /// Viscosity law of the mushy band: `paper` [default] (exponential in T from eq. (37) at
    /// the liquidus to the solid viscosity at the solidus) or `krieger-dougherty` (a suspension
    /// of crystals, solid fraction from the enthalpy, capped at the solid viscosity).
    #[arg(long = "mushy-viscosity", value_parser = ["paper", "krieger-dougherty"])]
    mushy_viscosity: Option<String>,
    /// Surface tension (N/m) [default the material's at the particle's mean temperature: 0.5
    /// for zirconia].
    #[arg(long = "surface-tension-N-m", allow_hyphen_values = true)]
    surface_tension: Option<f64>,
    /// Initial element size as a fraction of the diameter [default 1/24].
    #[arg(long = "mesh-size-over-d", allow_hyphen_values = true)]
    mesh_size_over_d: Option<f64>,
    /// Accuracy of ξ asked for, relative (e.g. 1e-3): the initial mesh size and the Courant
    /// number are the cheapest pair of the work-precision table (n = 1 of Table III,
    /// data/studies/impact-convergence.csv) whose ξ lies within it of the finest run; refused
    /// below the table's round-off floor (4.7e-4) and with --mesh-size-over-d or --numerics
    /// courant.
    #[arg(long)]
    accuracy: Option<f64>,
    /// Remesh also when a boundary edge's midside node lies this many chords off the chord's
    /// midpoint (a contact-line node running along the substrate) [default off; the study
    /// scripts/impact_remesh_bulge.py found 2 lets stiff mushy particles finish, but stops the
    /// fastest fluid impact (Re 5300)].
    #[arg(long = "remesh-bulge", allow_hyphen_values = true)]
    remesh_bulge: Option<f64>,
    /// Step budget: a run that has not finished spreading after this many steps stops with
    /// exit code 3 and its last good state [default 200000].
    #[arg(long = "max-steps")]
    max_steps: Option<usize>,
    /// Snapshots (nodes, elements, fields) to add to the output line [default 0]: at most N,
    /// evenly spaced in time within each phase, ceil(N/2) over spreading and floor(N/2) over
    /// solidification (all N over spreading when isothermal), none twice (`frames_spacing`).
    #[arg(long)]
    frames: Option<usize>,
    /// On a lamella sheet (film thinner than 100 nm running faster than capillarity can hold
    /// it): `detach` [default] cuts a free sheet off as splashed mass (reported in `splash`) and
    /// goes on; `stop` ends the run at the first sheet without ξ; `continue` follows it;
    /// `stop-at-splash` ends the run at the first free sheet without ξ, flagged as a splash.
    #[arg(long, value_parser = ["detach", "stop", "continue", "stop-at-splash"])]
    sheet: Option<String>,
    /// A numerical parameter, KEY=VALUE (repeatable; the scene's `numerics` object) [default:
    /// each key's, listed by --help].
    #[arg(long, value_name = "KEY=VALUE", long_help = numerics_help())]
    numerics: Vec<String>,
    /// No progress line on stderr (it is also off when stderr is not a terminal).
    #[arg(long)]
    quiet: bool,
}

/// `--numerics`' long help: the syntax, then every key with its default and accepted values.
fn numerics_help() -> String {
    let mut help = String::from(
        "A numerical parameter, KEY=VALUE: a key of the scene's `numerics` object, VALUE read as \
         JSON (a bare word as a string), e.g. --numerics courant=0.1 --numerics sheet=stop. \
         Repeatable (the last of a key counts); over the scene's value of that key, nested or \
         flat. mesh_size_over_d, remesh_bulge, max_steps and sheet are also flags of their own: \
         give each once. Keys, with default and accepted values (docs/user-guide.md, \
         \"Numerical parameters\"):",
    );
    for (key, setting) in impact::numerics::Numerics::default().keys() {
        help += &format!(
            "\n  {key} = {}  ({})",
            setting.value_text(),
            setting.range_text()
        );
    }
    help
}

/// The `--numerics` flags as a `numerics` object, the later of a key counting.
fn numerics_flags(cli: &Cli) -> serde_json::Map<String, serde_json::Value> {
    let mut given = serde_json::Map::new();
    for pair in &cli.numerics {
        let Some((key, text)) = pair.split_once('=') else {
            fail(
                &format!("command line: --numerics {pair}: accepted KEY=VALUE (e.g. courant=0.1)"),
                EXIT_INPUT,
            )
        };
        let value = serde_json::from_str(text)
            .unwrap_or_else(|_| serde_json::Value::String(text.to_string()));
        given.insert(key.trim().to_string(), value);
    }
    // a flag of its own and the same key of --numerics
    for (key, flat) in [
        ("mesh_size_over_d", cli.mesh_size_over_d.is_some()),
        ("remesh_bulge", cli.remesh_bulge.is_some()),
        ("max_steps", cli.max_steps.is_some()),
        ("sheet", cli.sheet.is_some()),
    ] {
        if flat && given.contains_key(key) {
            fail(
                &format!("command line: {}", impact::io::scene::flat_and_nested(key)),
                EXIT_INPUT,
            );
        }
    }
    given
}

/// Defaults, overlaid by the scene file, overlaid by the flags given.
fn settings(cli: &Cli) -> Settings {
    let mut s = match &cli.scene {
        Some(path) => Settings::load(path).unwrap_or_else(|e| fail(&e.to_string(), e.exit_code())),
        None => Settings::default(),
    };
    if cli.uniform_temperature_k.is_some() {
        s.uniform_temperature_K = cli.uniform_temperature_k;
    }
    if cli.melted_fraction.is_some() {
        s.melted_fraction = cli.melted_fraction;
    }
    if cli.core_temperature_k.is_some() {
        s.core_temperature_K = cli.core_temperature_k;
    }
    if cli.diameter_m.is_some() {
        s.diameter_m = cli.diameter_m;
    }
    if cli.velocity_m_s.is_some() {
        s.velocity_m_s = cli.velocity_m_s;
    }
    s.isothermal |= cli.isothermal;
    if let Some(m) = &cli.model {
        s.model = m.clone();
    }
    s.tolerance = cli.model_tolerance.unwrap_or(s.tolerance);
    s.substrate_temperature_K = cli
        .substrate_temperature_k
        .unwrap_or(s.substrate_temperature_K);
    s.alpha_c_W_m2K = cli.alpha_c.unwrap_or(s.alpha_c_W_m2K);
    s.gas_temperature_K = cli.gas_temperature_k.unwrap_or(s.gas_temperature_K);
    s.friction = cli.friction.unwrap_or(s.friction);
    if let Some(v) = &cli.substrate {
        s.substrate = v.clone();
    }
    if cli.material.is_some() {
        s.material = cli.material.clone();
    }
    if cli.viscosity_a.is_some() {
        s.viscosity_A_mPa_s = cli.viscosity_a;
    }
    if cli.surface_tension.is_some() {
        s.surface_tension_N_m = cli.surface_tension;
    }
    if cli.solid_viscosity.is_some() {
        s.solid_viscosity_Pa_s = cli.solid_viscosity;
    }
    if let Some(v) = &cli.mushy_viscosity {
        s.mushy_viscosity = v.clone();
    }
    // --accuracy replaces the scene's mesh and step, and a mesh or step flag the scene's
    // accuracy; the two given together are refused
    let numerics_given = numerics_flags(cli);
    let step_flags = cli.mesh_size_over_d.is_some()
        || numerics_given.contains_key("mesh_size_over_d")
        || numerics_given.contains_key("courant");
    if let Some(rel) = cli.accuracy {
        if step_flags {
            fail(
                "command line: --accuracy sets the mesh size and the Courant number, and \
                 --mesh-size-over-d or --numerics courant is given too: give one",
                EXIT_INPUT,
            );
        }
        s.accuracy = Some(rel);
        s.mesh_size_over_d = None;
        s.numerics.remove("mesh_size_over_d");
        s.numerics.remove("courant");
    }
    // a numerics flag replaces the scene's value of its key, flat or nested
    if cli.mesh_size_over_d.is_some() {
        s.accuracy = None;
        s.mesh_size_over_d = cli.mesh_size_over_d;
        s.numerics.remove("mesh_size_over_d");
    }
    if cli.remesh_bulge.is_some() {
        s.remesh_bulge = cli.remesh_bulge;
        s.numerics.remove("remesh_bulge");
    }
    if cli.max_steps.is_some() {
        s.max_steps = cli.max_steps;
        s.numerics.remove("max_steps");
    }
    s.frames = cli.frames.unwrap_or(s.frames);
    if let Some(v) = &cli.sheet {
        s.sheet = v.clone();
        s.numerics.remove("sheet");
    }
    s.override_numerics(numerics_given);
    // the scene alone passed its checks (`Settings::load`): a value out of range now came from
    // a flag
    s.validate()
        .unwrap_or_else(|e| fail(&format!("command line: {e}"), EXIT_INPUT));
    s
}

fn fail(msg: &str, code: i32) -> ! {
    eprintln!("impact: {msg}");
    std::process::exit(code)
}

/// The particle of `--uniform-temperature-K` or a scene, with the name its stderr notices give
/// it (its kind); None: the particles are flight profile lines on stdin.
fn given_particle(run: &Prepared) -> Option<(String, Particle)> {
    let p = run.particle()?;
    let name = match &p.source {
        impact::io::output::Source::Uniform {
            uniform_temperature_K,
        } => format!("uniform particle at {uniform_temperature_K} K"),
        impact::io::output::Source::TwoLayer { .. } => "two-layer particle".to_string(),
        impact::io::output::Source::Profile { profile, .. } => profile.clone(),
    };
    Some((name, p))
}

/// The particle of one profile line (`what` names it: `stdin line N`), held against a given
/// `--material`; a line that is not a flight profile is an input error.
fn profile_particle(line: &str, what: &str, run: &Prepared) -> Result<Particle, String> {
    let p: flight::profile::Profile =
        serde_json::from_str(line).map_err(|e| format!("{what}: not a flight profile ({e})"))?;
    let s = &run.settings;
    let particle = Particle::from_profile(&p, s.velocity_m_s, s.diameter_m, what)?;
    if let Some(name) = &s.material {
        particle.check_material(&run.material, name, what)?;
    }
    Ok(particle)
}

/// A progress bar on stderr when it is a terminal and not `--quiet` (indicatif draws nothing
/// to a hidden target): the phase, its estimated fraction done (`outcome::Progress`), t, ξ and
/// the steps, at most ten redraws a second.
fn progress_bar(quiet: bool) -> indicatif::ProgressBar {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    use std::io::IsTerminal;
    let target = if !quiet && std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr_with_hz(10)
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(Some(1000), target);
    bar.set_style(
        ProgressStyle::with_template("{prefix:>11} [{bar:30}] {percent:>3}% {msg} ({elapsed})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar
}

fn main() {
    let parsed = Cli::parse();
    let quiet = parsed.quiet;
    let run = settings(&parsed)
        .prepare()
        .unwrap_or_else(|e| fail(&format!("command line: {e}"), EXIT_INPUT));
    flight::interrupt::install(|| "impact: interrupted; every line written is complete".into());
    let command: Vec<String> = std::env::args().collect();
    let mut code = 0;
    if let Some((name, p)) = given_particle(&run) {
        answer(&name, &p, &run, &command, quiet, &mut code);
        std::process::exit(code);
    }
    // profile lines are answered as they arrive: a line that is not a profile stops the run
    // (exit 2) after the lines before it were answered, each line written whole
    let mut any = false;
    for (k, line) in std::io::stdin().lock().lines().enumerate() {
        let line = line.unwrap_or_else(|e| fail(&format!("stdin: {e}"), EXIT_IO));
        if line.trim().is_empty() {
            continue;
        }
        let what = format!("stdin line {}", k + 1);
        let p = profile_particle(&line, &what, &run).unwrap_or_else(|e| fail(&e, EXIT_INPUT));
        answer(&what, &p, &run, &command, quiet, &mut code);
        any = true;
    }
    if !any {
        fail(
            "no --uniform-temperature-K and no profile lines on stdin",
            EXIT_INPUT,
        );
    }
    std::process::exit(code);
}

/// Runs one particle and writes its line to stdout whole (an interruption waits for it);
/// a numerical failure sets `code` to 3 and says why on stderr.
fn answer(
    name: &str,
    p: &Particle,
    run: &Prepared,
    command: &[String],
    quiet: bool,
    code: &mut i32,
) {
    let bar = progress_bar(quiet);
    let (line, failed) = impact::io::particle::simulate_with_progress(p, run, command, &|s| {
        bar.set_prefix(s.phase);
        bar.set_position((1000.0 * s.fraction) as u64);
        bar.set_message(format!(
            "t = {:.3} µs, ξ = {:.3}, {} steps",
            s.t_s * 1e6,
            s.xi,
            s.steps
        ));
    });
    bar.finish_and_clear();
    if let Some(why) = failed {
        eprintln!("impact: {why}");
        *code = EXIT_NUMERICS;
    }
    // a model outside its range and the run's warnings, also where a reader of stdout
    // alone would miss them
    for notice in line.notices() {
        eprintln!("impact: {name}: {notice}");
    }
    if !quiet && std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        for l in line.summary().lines() {
            eprintln!("impact: {name}: {l}");
        }
    }
    let _whole_line = flight::interrupt::writing();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if writeln!(out, "{line}").and_then(|_| out.flush()).is_err() {
        std::process::exit(0); // reader closed the pipe
    }
}
