//! `pipeline`: the user's entry point to the two stages.
//!
//! ```sh
//! pipeline                                   # default study on embedded defaults -> ./splat-out/
//! pipeline run data/scenes/pipeline-table4-offset-7mm.json --out DIR
//! impact --uniform-temperature-K 3400 --isothermal --frames 40 | pipeline vtk --out DIR
//! ```
//!
//! Exit codes: `flight::error` (the workspace's one table). On 3 a scene's frames up to the
//! failure and its last good state are written, and `summary.json` says so.

use clap::{Parser, Subcommand};
use flight::error::{EXIT_INPUT, EXIT_IO, EXIT_NUMERICS};
use std::io::BufRead;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "pipeline",
    version,
    about = "Scenes, VTK output and plots for flight and impact"
,
    after_help = flight::error::EXIT_CODES_HELP
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Output directory of the default study (no subcommand).
    #[arg(long, default_value = "splat-out")]
    out: PathBuf,
    /// Initial impact mesh size as a fraction of d for the default study [impact's default].
    #[arg(long = "mesh-size-over-d")]
    mesh_size_over_d: Option<f64>,
    /// Frames (VTK time steps) per scene of the default study, 1 to 1000.
    #[arg(long, default_value_t = pipeline::run::DEFAULT_STUDY_FRAMES)]
    frames: usize,
    /// No progress on stderr (it is also off when stderr is not a terminal).
    #[arg(long, global = true)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Runs one scene (schema splat.scene/1) through flight and impact and writes
    /// summary.json, the VTK series and the charts into DIR.
    Run {
        /// Scene file (schema splat.scene/1; `pipeline example scene` prints a documented one).
        scene: PathBuf,
        /// Output directory (created if missing; refused before any work if it is a file or
        /// cannot be written).
        #[arg(long)]
        out: PathBuf,
        /// Print the whole summary (summary.json's document) on stdout instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Runs the scenes of a sweep file (schema splat.sweep/1: a list and/or a grid) on all
    /// cores, each into OUT/NAME/, one JSON line per scene on stdout; skips scenes whose
    /// summary.json exists (resumable); `--shard i/N` runs every N-th scene from the i-th.
    Sweep {
        /// Sweep file (schema splat.sweep/1; `pipeline example sweep` prints a documented one).
        file: PathBuf,
        /// Output directory: one subdirectory per scene (created if missing; refused before
        /// any work if it is a file or cannot be written).
        #[arg(long)]
        out: PathBuf,
        /// This machine's share: scenes k with k mod N = i.
        #[arg(long, value_parser = pipeline::sweep::parse_shard)]
        shard: Option<(usize, usize)>,
        /// Scenes run at once [the number of cores].
        #[arg(long)]
        jobs: Option<usize>,
        /// Also write the lines as a table (CSV, schema splat.sweep-table/1) to this file once
        /// every scene of this shard has run, headed by the version, commit and command.
        #[arg(long)]
        csv: Option<PathBuf>,
    },
    /// Runs a population (schema splat.population/1): N particles drawn from a powder's size
    /// and path distributions through flight and impact on all cores, one row per particle in
    /// OUT/particles.csv as it finishes; once all are in, the subsample check, OUT/summary.json
    /// and the charts. Rerunning the same command goes on where it stopped; `--shard i/N` runs
    /// the particles k with k mod N = i into their own table.
    Population {
        /// Population file (schema splat.population/1; `pipeline example population` prints a
        /// documented one).
        file: PathBuf,
        /// Output directory (created if missing; refused before any work if it is a file or
        /// cannot be written).
        #[arg(long)]
        out: PathBuf,
        /// This machine's share: particles k with k mod N = i.
        #[arg(long, value_parser = pipeline::sweep::parse_shard)]
        shard: Option<(usize, usize)>,
        /// Particles run at once [the number of cores].
        #[arg(long)]
        jobs: Option<usize>,
    },
    /// Prints a runnable example file on stdout and what each of its keys means on stderr:
    /// `pipeline example scene > my-scene.json`.
    Example {
        /// Which file: `scene` (schema splat.scene/1, for `pipeline run`), `sweep` (schema
        /// splat.sweep/1, for `pipeline sweep`) or `population` (schema splat.population/1, for
        /// `pipeline population`).
        #[arg(value_parser = ["scene", "sweep", "population"])]
        what: String,
    },
    /// Converts `impact --frames N` result lines on stdin into VTK time series in DIR: per line,
    /// NAME-section-XXXX.vtu (r-z section, quadratic triangles at y = 0), NAME-revolved-XXXX.vtu
    /// (3D view revolved about the z axis) and a .pvd collection of each with the times.
    Vtk {
        /// Output directory (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// Series name; with several input lines, NAME-0, NAME-1, ...
        #[arg(long, default_value = "impact")]
        name: String,
        /// Angular segments of the revolved view, 3-720.
        #[arg(long, default_value_t = 48)]
        segments: usize,
    },
}

fn fail(message: &str, code: i32) -> ! {
    eprintln!("pipeline: {message}");
    std::process::exit(code);
}

/// Progress on stderr when it is a terminal and not `--quiet`: a spinner per scene showing its
/// current stage (flight, impact, vtk, charts) and the elapsed time (indicatif, which draws
/// nothing when stderr is not a terminal).
fn reporter(quiet: bool) -> impl Fn(&str, &str) + Sync {
    use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
    use std::io::IsTerminal;
    let target = if !quiet && std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let bars = MultiProgress::with_draw_target(target);
    let style = ProgressStyle::with_template("{spinner} [{elapsed_precise}] {prefix:<24} {msg}")
        .expect("valid template");
    let by_scene = std::sync::Mutex::new(std::collections::HashMap::<String, ProgressBar>::new());
    move |scene: &str, stage: &str| {
        let mut map = by_scene.lock().unwrap();
        let bar = map.entry(scene.to_string()).or_insert_with(|| {
            let b = bars.add(ProgressBar::new_spinner().with_style(style.clone()));
            b.set_prefix(scene.to_string());
            b.enable_steady_tick(std::time::Duration::from_millis(200));
            b
        });
        if stage == "done" {
            bar.finish_with_message("done");
        } else {
            bar.set_message(stage.to_string());
        }
    }
}

/// Progress of a sweep on stderr (terminal only, not `--quiet`): one bar over the shard's
/// `total` scenes with the time left, and the latest scene's stage as its message.
fn sweep_reporter(quiet: bool, total: usize) -> impl Fn(&str, &str) + Sync {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    use std::io::IsTerminal;
    let target = if !quiet && std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr_with_hz(5)
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(Some(total as u64), target);
    bar.set_style(
        ProgressStyle::with_template(
            "[{elapsed_precise}] [{bar:30}] {pos}/{len} scenes, {eta} left  {msg}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    move |scene: &str, stage: &str| {
        if stage == "done" {
            bar.inc(1);
            if bar.position() >= total as u64 {
                bar.finish_and_clear();
            }
        } else {
            bar.set_message(format!("{scene}: {stage}"));
        }
    }
}

fn cell(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |x| format!("{x:.digits$}"))
}

/// The short result table's columns: on stdout (`--json` prints the whole summary instead)
/// and, for the default study, in `OUT/default-study.csv`.
const TABLE_COLUMNS: [&str; 12] = [
    "scene",
    "melted",
    "liquid",
    "paper_melted",
    "xi",
    "xi_bulk",
    "paper_xi",
    "eq40",
    "t_s_us",
    "t_es_us",
    "status",
    "model",
];

fn print_table_header() {
    println!(
        "{:<24} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9} {:>9} {:>10}  status / model",
        "scene",
        "melted",
        "liquid",
        "paper",
        "xi",
        "xi_bulk",
        "paper",
        "eq. (40)",
        "t_s (us)",
        "t_es (us)",
    );
}

/// One scene's cells, in `TABLE_COLUMNS` order.
fn table_cells(name: &str, o: &pipeline::run::Outcome) -> Vec<String> {
    let s = &o.summary;
    let r = s.result();
    let fem = r.and_then(|r| r.fem());
    let us = |v: Option<f64>| v.map_or("-".into(), |t| format!("{:.3}", t * 1e6));
    let liquid = match &s.flight {
        Some(p) => Some(p.volume_fraction_above_liquidus),
        None => r.map(|r| r.model_reason.regime.liquid_fraction),
    };
    let reference = |key: &str| {
        s.reference
            .as_ref()
            .and_then(|v| v.get(key))
            .and_then(|v| v.as_f64())
    };
    let status = serde_json::to_value(s.status).expect("a status serialises");
    vec![
        name.to_string(),
        cell(s.melted_fraction(), 3),
        cell(liquid, 3),
        cell(reference("melted_fraction"), 2),
        cell(r.and_then(|r| r.xi), 3),
        cell(fem.and_then(|f| f.xi_bulk), 3),
        cell(reference("xi"), 2),
        cell(fem.and_then(|f| f.decoupled_model).map(|d| d.xi), 2),
        us(fem.and_then(|f| f.t_spread_s)),
        us(fem.and_then(|f| f.t_solid_end_s)),
        status.as_str().unwrap_or("?").to_string(),
        s.model.impact.map_or("?", |m| m.name()).to_string(),
    ]
}

/// One scene's row; returns its exit code (0, or the failure's).
fn print_table_row(name: &str, r: &Result<pipeline::run::Outcome, pipeline::run::Failure>) -> i32 {
    match r {
        Ok(o) => {
            let c = table_cells(name, o);
            println!(
                "{:<24} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9} {:>9} {:>10}  {} / {}",
                c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], c[9], c[10], c[11]
            );
            if o.failed.is_some() {
                EXIT_NUMERICS
            } else {
                0
            }
        }
        Err(e) => {
            println!("{name:<24} failed: {}", e.message);
            e.code
        }
    }
}

/// The default study's table as CSV (`TABLE_COLUMNS`; a failed scene's cells say so).
fn write_study_table(
    path: &std::path::Path,
    rows: &[(
        String,
        &Result<pipeline::run::Outcome, pipeline::run::Failure>,
    )],
) -> Result<(), String> {
    let mut w = csv::Writer::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let io = |e: csv::Error| format!("{}: {e}", path.display());
    w.write_record(TABLE_COLUMNS).map_err(io)?;
    for (name, r) in rows {
        let cells = match r {
            Ok(o) => table_cells(name, o),
            Err(e) => {
                let mut c = vec![name.clone()];
                c.extend((1..TABLE_COLUMNS.len() - 1).map(|_| "-".to_string()));
                c.push(format!("failed: {}", e.message));
                c
            }
        };
        w.write_record(&cells).map_err(io)?;
    }
    w.flush().map_err(|e| format!("{}: {e}", path.display()))
}

/// The default study (no subcommand): its scenes on both cores, the table on stdout and in
/// `OUT/default-study.csv`; exits with the worst scene's code.
fn default_study(cli: &Cli, progress: &(dyn Fn(&str, &str) + Sync)) -> ! {
    if let Some(h) = cli.mesh_size_over_d {
        if !(1e-3..=0.25).contains(&h) {
            fail(
                &format!("--mesh-size-over-d {h}: accepted 0.001 to 0.25"),
                EXIT_INPUT,
            );
        }
    }
    if !(1..=1000).contains(&cli.frames) {
        fail(
            &format!("--frames {}: accepted 1 to 1000", cli.frames),
            EXIT_INPUT,
        );
    }
    let scenes = pipeline::run::default_study(cli.mesh_size_over_d, cli.frames)
        .unwrap_or_else(|e| fail(&e.message, e.code));
    pipeline::run::prepare_out_dir(&cli.out).unwrap_or_else(|e| fail(&e.message, e.code));
    // the scenes on both cores, results in scene order
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(vec![None; scenes.len()]);
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                let Some(scene) = scenes.get(k) else { break };
                let r = pipeline::run::execute(scene, &cli.out.join(&scene.name), &|stage| {
                    progress(&scene.name, stage)
                });
                progress(&scene.name, "done");
                results.lock().unwrap()[k] = Some(r);
            });
        }
    });
    let mut code = 0;
    print_table_header();
    let results: Vec<_> = results
        .into_inner()
        .unwrap()
        .into_iter()
        .map(|r| r.expect("every scene ran"))
        .collect();
    for (scene, r) in scenes.iter().zip(&results) {
        code = code.max(print_table_row(&scene.name, r));
    }
    let rows: Vec<_> = scenes
        .iter()
        .map(|s| s.name.clone())
        .zip(&results)
        .collect();
    let table = cli.out.join("default-study.csv");
    write_study_table(&table, &rows).unwrap_or_else(|e| fail(&e, EXIT_IO));
    println!(
        "written to {}/ (the table: {})",
        cli.out.display(),
        table.display()
    );
    std::process::exit(code);
}

/// `pipeline run SCENE --out DIR [--json]`.
fn run_scene(
    scene: &std::path::Path,
    out: &std::path::Path,
    json: bool,
    progress: &dyn Fn(&str, &str),
) {
    let s = pipeline::run::Scene::load(scene).unwrap_or_else(|e| fail(&e.message, e.code));
    pipeline::run::prepare_out_dir(out).unwrap_or_else(|e| fail(&e.message, e.code));
    let result = pipeline::run::execute(&s, out, &|stage| progress(&s.name, stage));
    progress(&s.name, "done");
    match result {
        Ok(o) => {
            if json {
                println!("{}", serde_json::to_string(&o.summary).expect("JSON"));
            } else {
                print_table_header();
                print_table_row(&s.name, &Ok(o.clone()));
                println!(
                    "written to {}/ (summary.json: the whole result)",
                    out.display()
                );
            }
            if let Some(why) = o.failed {
                fail(
                    &format!(
                        "{}: {why}; frames up to the failure written to {}",
                        s.name,
                        out.display()
                    ),
                    EXIT_NUMERICS,
                );
            }
        }
        Err(e) => fail(&e.message, e.code),
    }
}

/// `pipeline sweep FILE --out OUT [--shard i/N] [--jobs J] [--csv FILE]`.
fn sweep(
    file: &std::path::Path,
    out: &std::path::Path,
    shard: Option<(usize, usize)>,
    jobs: Option<usize>,
    csv: Option<&std::path::Path>,
    quiet: bool,
) {
    let scenes = pipeline::sweep::load(file).unwrap_or_else(|e| fail(&e.message, e.code));
    pipeline::run::prepare_out_dir(out).unwrap_or_else(|e| fail(&e.message, e.code));
    if let Some(path) = csv.filter(|p| p.is_dir()) {
        fail(
            &format!(
                "--csv {}: a directory; accepted a file path",
                path.display()
            ),
            EXIT_IO,
        );
    }
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if !(1..=1024).contains(&jobs) {
        fail(&format!("--jobs {jobs}: accepted 1 to 1024"), EXIT_INPUT);
    }
    let stdout = std::sync::Mutex::new(std::io::stdout());
    let table = std::sync::Mutex::new(vec![]);
    let emit = |line: pipeline::sweep::SweepLine| {
        use std::io::Write;
        // `sweep::run` holds `interrupt::writing()` while it emits
        let text = serde_json::to_string(&line).expect("a sweep line serialises");
        table.lock().unwrap().push(line);
        let mut out = stdout.lock().unwrap();
        if writeln!(out, "{text}").and_then(|_| out.flush()).is_err() {
            std::process::exit(0); // reader closed the pipe
        }
    };
    let (i, n) = shard.unwrap_or((0, 1));
    let total = (0..scenes.len()).filter(|k| k % n == i).count();
    let progress = sweep_reporter(quiet, total);
    let failed = pipeline::sweep::run(&scenes, out, (i, n), jobs, &emit, &progress);
    if let Err(e) = pipeline::sweep::write_xi_re(out) {
        eprintln!("pipeline: ξ-Re chart not written: {e}");
    }
    if let Some(path) = csv {
        // scene order, whatever the order the scenes finished in
        let order: std::collections::HashMap<&str, usize> = scenes
            .iter()
            .enumerate()
            .map(|(k, (s, _))| (s.name.as_str(), k))
            .collect();
        let mut lines = table.into_inner().unwrap();
        lines.sort_by_key(|l| order.get(l.name.as_str()).copied());
        let command: Vec<String> = std::env::args().collect();
        pipeline::sweep::write_csv(&lines, path, &command)
            .unwrap_or_else(|e| fail(&format!("--csv: {e}"), EXIT_IO));
    }
    if failed > 0 {
        fail(
            &format!("{failed} scene(s) failed; the others finished (see their lines)"),
            EXIT_NUMERICS,
        );
    }
}

/// `pipeline population FILE --out OUT [--shard i/N] [--jobs J]`: the shard's rows into the
/// table, and once the population is complete one line on stdout, the summary's headline
/// (the whole summary is OUT/summary.json); exit 3 when the check finds a bound violated or
/// particles failed.
fn population(
    file: &std::path::Path,
    out: &std::path::Path,
    shard: Option<(usize, usize)>,
    jobs: Option<usize>,
    quiet: bool,
) {
    let pop =
        pipeline::population::Population::load(file).unwrap_or_else(|e| fail(&e.message, e.code));
    pipeline::run::prepare_out_dir(out).unwrap_or_else(|e| fail(&e.message, e.code));
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if !(1..=1024).contains(&jobs) {
        fail(&format!("--jobs {jobs}: accepted 1 to 1024"), EXIT_INPUT);
    }
    let bar = {
        use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
        use std::io::IsTerminal;
        let target = if !quiet && std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        };
        let b = ProgressBar::with_draw_target(Some(0), target);
        b.set_style(
            ProgressStyle::with_template(
                "[{elapsed_precise}] {bar:40} {pos}/{len} particles, {eta} left",
            )
            .expect("valid template"),
        );
        b
    };
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let report = pipeline::population::run(&pop, out, shard.unwrap_or((0, 1)), jobs, &progress)
        .unwrap_or_else(|e| fail(&e.message, e.code));
    bar.finish_and_clear();
    let line = match &report.summary {
        Some(s) => serde_json::json!({
            "schema": "splat.population-line/1",
            "name": pop.name,
            "particles": s.particles,
            "ran": report.ran,
            "already_done": report.already_done,
            "deposited": s.deposited,
            "states": s.states.iter().map(|(k, v)| (k.clone(), v.number_fraction)).collect::<std::collections::BTreeMap<_, _>>(),
            "xi_p50": s.xi.values.get("p50"),
            "models": s.models.impact,
            "check": s.check.as_ref().map(|c| c.message.clone()),
            "failed": s.failures.count,
            "wall_s": report.wall_s,
            "summary": out.join("summary.json"),
        }),
        None => serde_json::json!({
            "schema": "splat.population-line/1",
            "name": pop.name,
            "particles": pop.particles,
            "ran": report.ran,
            "already_done": report.already_done,
            "rows_in_out": report.rows_in_out,
            "wall_s": report.wall_s,
            "summary": null,
            "note": "the summary is written once every particle's row is in the output directory (run the other shards into it)",
        }),
    };
    println!("{line}");
    if let Some(s) = &report.summary {
        if s.check.as_ref().is_some_and(|c| c.violated) || s.failures.count > 0 {
            std::process::exit(EXIT_NUMERICS);
        }
    }
}

/// `pipeline vtk --out DIR [--name NAME] [--segments N]`: result lines on stdin to VTK series.
fn vtk(out: &std::path::Path, name: &str, segments: usize) -> ! {
    if !(3..=720).contains(&segments) {
        fail(
            &format!("--segments {segments} is out of range: accepted 3 to 720"),
            EXIT_INPUT,
        );
    }
    pipeline::run::prepare_out_dir(out).unwrap_or_else(|e| fail(&e.message, e.code));
    let mut runs = vec![];
    for (k, line) in std::io::stdin().lock().lines().enumerate() {
        let line = line.unwrap_or_else(|e| fail(&format!("stdin: {e}"), EXIT_IO));
        if line.trim().is_empty() {
            continue;
        }
        let run = pipeline::vtk::Run::from_result_line(&line)
            .unwrap_or_else(|e| fail(&format!("stdin line {}: {e}", k + 1), EXIT_INPUT));
        runs.push(run);
    }
    if runs.is_empty() {
        fail(
            "no impact result lines on stdin (pipe `impact --frames N` into it)",
            EXIT_INPUT,
        );
    }
    let several = runs.len() > 1;
    let mut code = 0;
    for (k, run) in runs.iter().enumerate() {
        let series = if several {
            format!("{name}-{k}")
        } else {
            name.to_string()
        };
        let written = {
            let _writing = pipeline::interrupt::writing();
            pipeline::vtk::write_series(&run.frames, segments, out, &series)
                .unwrap_or_else(|e| fail(&e, EXIT_IO))
        };
        if let Some(why) = &run.failed {
            eprintln!(
                "pipeline: {series}: the impact run failed ({why}); {} frames up to the failure written, the last is its last good state",
                run.frames.len()
            );
            code = EXIT_NUMERICS;
        }
        println!(
            "{}",
            serde_json::json!({
                "series": series,
                "frames": run.frames.len(),
                "files": written.len(),
                "section_pvd": out.join(format!("{series}-section.pvd")),
                "revolved_pvd": out.join(format!("{series}-revolved.pvd")),
                "failed": run.failed,
            })
        );
    }
    std::process::exit(code);
}

fn main() {
    let cli = Cli::parse();
    pipeline::interrupt::install();
    let progress = reporter(cli.quiet);
    match &cli.command {
        None => default_study(&cli, &progress),
        Some(Command::Run { scene, out, json }) => run_scene(scene, out, *json, &progress),
        Some(Command::Sweep {
            file,
            out,
            shard,
            jobs,
            csv,
        }) => sweep(file, out, *shard, *jobs, csv.as_deref(), cli.quiet),
        Some(Command::Population {
            file,
            out,
            shard,
            jobs,
        }) => population(file, out, *shard, *jobs, cli.quiet),
        Some(Command::Example { what }) => {
            let (file, keys) = match what.as_str() {
                "scene" => (pipeline::example::SCENE, pipeline::example::SCENE_KEYS),
                "sweep" => (pipeline::example::SWEEP, pipeline::example::SWEEP_KEYS),
                _ => (
                    pipeline::example::POPULATION,
                    pipeline::example::POPULATION_KEYS,
                ),
            };
            eprintln!("{keys}");
            println!("{file}");
        }
        Some(Command::Vtk {
            out,
            name,
            segments,
        }) => vtk(out, name, *segments),
    }
}
