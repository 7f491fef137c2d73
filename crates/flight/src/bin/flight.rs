//! `flight`: the radial temperature profile of a particle at impact, one JSON line per particle.
//!
//! Sample runs:
//! ```text
//! flight                                              # 40 µm zirconia on the axis of the 13,000 K jet
//! flight --scene data/scenes/flight-offset-3.5mm.json
//! flight --history gas.csv --diameter-m 30e-6 --method apparent-capacity
//! flight --jet data/jets/ar-h2-13000K.json --offset-m 0,0.0035,0.007
//! flight study --out study/                           # work-precision tables (CSV + JSON)
//! ```

use clap::{Parser, Subcommand};
use flight::error::Error;
use flight::history::GasHistory;
use flight::jet::Jet;
use flight::plasma::PlasmaTable;
use flight::run::{load_history, load_jet, load_material, run_case, Case, Gas, Scene};
use flight::{Material, Method};
use rayon::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The jet shipped as the default (13,000 K nozzle temperature).
const DEFAULT_JET: &str = include_str!("../../../../data/jets/ar-h2-13000K.json");

#[derive(Parser, Debug)]
#[command(
    name = "flight",
    version,
    about = "Heating and melting of a plasma-sprayed particle; prints its radial profile at impact as one JSON line per particle",
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Scene file with all inputs (flags given as well override it).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Gas history CSV: t_s,T_gas_K[,h_W_m2K][,u_rel_m_s].
    #[arg(long, conflicts_with = "jet")]
    history: Option<PathBuf>,
    /// Jet description (JSON); default the shipped 13,000 K jet.
    #[arg(long)]
    jet: Option<PathBuf>,
    /// Distance of the path from the jet axis (m); a comma list runs several particles.
    #[arg(long = "offset-m", value_delimiter = ',', allow_hyphen_values = true)]
    offset_m: Vec<f64>,
    /// Material JSON; default the paper's zirconia (Table I).
    #[arg(long)]
    material: Option<PathBuf>,
    /// Particle diameter (m); a comma list runs several particles.
    #[arg(long = "diameter-m", value_delimiter = ',', allow_hyphen_values = true)]
    diameter_m: Vec<f64>,
    /// Initial (injection) temperature (K).
    #[arg(long = "initial-temperature-K")]
    initial_temperature_k: Option<f64>,
    /// Surface emissivity (overrides the material's).
    #[arg(long)]
    emissivity: Option<f64>,
    /// Temperature of the surroundings for radiation (K).
    #[arg(long = "ambient-temperature-K")]
    ambient_temperature_k: Option<f64>,
    /// Latent-heat method.
    #[arg(long, value_parser = ["enthalpy", "apparent-capacity"])]
    method: Option<String>,
    /// Radial intervals.
    #[arg(long)]
    cells: Option<usize>,
    /// Local error tolerance per step (K).
    #[arg(long = "tolerance-K")]
    tolerance_k: Option<f64>,
    /// θ of the time scheme (1 = backward Euler, 0.5 = Crank–Nicolson).
    #[arg(long)]
    theta: Option<f64>,
    /// Write the gas history the particle sees to this CSV (one particle only).
    #[arg(long = "write-history")]
    write_history: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Work-precision study: error against a much finer run versus CPU time.
    Study {
        /// Output folder for the CSV and JSON tables.
        #[arg(long)]
        out: PathBuf,
        /// Smaller study (fewer points), for tests.
        #[arg(long)]
        quick: bool,
    },
}

fn main() {
    let cli = Cli::parse();
    let code = match real_main(cli) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("flight: {e}");
            e.exit_code()
        }
    };
    std::process::exit(code);
}

fn real_main(cli: Cli) -> Result<(), Error> {
    if let Some(Command::Study { out, quick }) = &cli.command {
        return flight::study::run_study(out, *quick);
    }
    let command: Vec<String> = std::env::args().collect();
    let table = PlasmaTable::ar_h2();
    let (cases, inputs) = build_cases(&cli)?;
    if let (Some(path), Some(case)) = (&cli.write_history, cases.first()) {
        if cases.len() != 1 {
            return Err(Error::field(
                "--write-history",
                "particles",
                cases.len(),
                "exactly one particle",
            ));
        }
        write_history(case, &table, path)?;
    }
    let results: Vec<_> = cases
        .par_iter()
        .zip(inputs.par_iter())
        .map(|(c, i)| run_case(c, &table, &command, i.clone()))
        .collect();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut first_error = None;
    for r in results {
        match r {
            Ok(p) => {
                if let Err(e) = writeln!(out, "{}", p.to_json_line()).and_then(|_| out.flush()) {
                    if e.kind() == std::io::ErrorKind::BrokenPipe {
                        return Ok(()); // the reader closed (`| head -1`): stop quietly
                    }
                    return Err(Error::Io {
                        path: "stdout".into(),
                        message: e.to_string(),
                    });
                }
            }
            Err(e) => {
                // the first error is reported by `main`; later ones here
                if first_error.is_some() {
                    eprintln!("flight: {e}");
                }
                first_error.get_or_insert(e);
            }
        }
    }
    match first_error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// Resolves scene and flags into one case per particle, with each case's inputs as JSON.
fn build_cases(cli: &Cli) -> Result<(Vec<Case>, Vec<serde_json::Value>), Error> {
    let (scene, dir) = match &cli.scene {
        Some(p) => Scene::from_file(p)?,
        None => (Scene::default(), PathBuf::new()),
    };
    let mut material = match (&cli.material, &scene.material) {
        (Some(p), _) => Material::from_json(&flight::run::read_text(p)?, &p.display().to_string())?,
        (None, Some(m)) => load_material(m, &dir)?,
        (None, None) => Material::zirconia(),
    };
    if let Some(e) = cli.emissivity.or(scene.emissivity) {
        material.emissivity = e;
        material.validate(if cli.emissivity.is_some() {
            "--emissivity"
        } else {
            "scene"
        })?;
    }
    let mut case = Case::reference(Gas::History(GasHistory::constant(300.0, None, 1e-3)));
    case.material = material;
    if let Some(s) = scene.settings {
        case.settings = s;
    }
    case.initial_temperature_K = cli
        .initial_temperature_k
        .or(scene.initial_temperature_K)
        .unwrap_or(case.initial_temperature_K);
    case.ambient_temperature_K = cli
        .ambient_temperature_k
        .or(scene.ambient_temperature_K)
        .unwrap_or(case.ambient_temperature_K);
    if let Some(m) = cli.method.as_deref() {
        case.method = if m == "enthalpy" {
            Method::Enthalpy
        } else {
            Method::ApparentCapacity
        };
    } else if let Some(m) = scene.method {
        case.method = m;
    }
    if let Some(n) = cli.cells.or(scene.cells) {
        case.settings.cells = n;
    }
    if let Some(t) = cli.tolerance_k {
        case.settings.tolerance_K = t;
    }
    if let Some(t) = cli.theta {
        case.settings.theta = t;
    }
    let diameters = if !cli.diameter_m.is_empty() {
        cli.diameter_m.clone()
    } else {
        scene
            .diameter_m
            .as_ref()
            .map(|d| d.values())
            .unwrap_or(vec![case.diameter_m])
    };
    let history_path = cli
        .history
        .clone()
        .or(scene.history.as_ref().map(|h| dir.join(h)));
    let gases: Vec<(Gas, serde_json::Value)> = if let Some(p) = history_path {
        if !cli.offset_m.is_empty() {
            return Err(Error::field(
                "--offset-m",
                "offset_m",
                "given",
                "only with a jet (not with --history)",
            ));
        }
        vec![(
            Gas::History(load_history(&p)?),
            serde_json::json!({ "history": p.display().to_string() }),
        )]
    } else {
        let jet = match (&cli.jet, &scene.jet) {
            (Some(p), _) => Jet::from_json(&flight::run::read_text(p)?, &p.display().to_string())?,
            (None, Some(j)) => load_jet(j, &dir)?,
            (None, None) => Jet::from_json(DEFAULT_JET, "data/jets/ar-h2-13000K.json")?,
        };
        let offsets = if !cli.offset_m.is_empty() {
            cli.offset_m.clone()
        } else {
            scene
                .offset_m
                .as_ref()
                .map(|o| o.values())
                .unwrap_or(vec![0.0])
        };
        offsets
            .into_iter()
            .map(|o| {
                (
                    Gas::Jet { jet, offset_m: o },
                    serde_json::json!({ "jet": jet, "offset_m": o }),
                )
            })
            .collect()
    };
    let mut cases = vec![];
    let mut inputs = vec![];
    for d in &diameters {
        for (g, gi) in &gases {
            let mut c = case.clone();
            c.diameter_m = *d;
            c.gas = g.clone();
            let source = if cli.scene.is_some() {
                cli.scene.as_ref().unwrap().display().to_string()
            } else {
                "arguments".into()
            };
            c.validate(&source)?;
            inputs.push(serde_json::json!({
                "scene": cli.scene.as_ref().map(|p| p.display().to_string()),
                "gas": gi,
                "diameter_m": d,
                "initial_temperature_K": c.initial_temperature_K,
                "ambient_temperature_K": c.ambient_temperature_K,
                "settings": c.settings,
                "reference": scene.reference,
            }));
            cases.push(c);
        }
    }
    Ok((cases, inputs))
}

/// Writes the gas history of a jet case atomically (temporary file, then rename).
fn write_history(case: &Case, table: &PlasmaTable, path: &Path) -> Result<(), Error> {
    let history = match &case.gas {
        Gas::History(h) => h.clone(),
        Gas::Jet { jet, offset_m } => {
            jet.trajectory(
                table,
                case.diameter_m,
                case.material.density_kg_m3,
                case.material.solidus_K,
                *offset_m,
            )?
            .history
        }
    };
    flight::study::write_atomic(path, history.to_csv().as_bytes())
}
