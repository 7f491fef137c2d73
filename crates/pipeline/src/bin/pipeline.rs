//! `pipeline`: the user's entry point to the two stages.
//!
//! ```sh
//! impact --uniform-temperature-K 3400 --isothermal --frames 40 | pipeline vtk --out DIR
//! ```
//!
//! Exit codes: 0 success; 2 bad input (nothing written); 3 an input line was a failed impact run
//! (its frames up to the failure and its last good state are written, and stderr says so).

use clap::{Parser, Subcommand};
use std::io::BufRead;
use std::path::PathBuf;

#[derive(Parser)]
#[command(name = "pipeline", version, about = "Scenes, VTK output and plots for flight and impact")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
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

fn main() {
    match Cli::parse().command {
        Command::Vtk { out, name, segments } => {
            if !(3..=720).contains(&segments) {
                fail(&format!("--segments {segments} is out of range: accepted 3 to 720"), 2);
            }
            let mut runs = vec![];
            for (k, line) in std::io::stdin().lock().lines().enumerate() {
                let line = line.unwrap_or_else(|e| fail(&format!("stdin: {e}"), 2));
                if line.trim().is_empty() {
                    continue;
                }
                let run = pipeline::vtk::Run::from_result_line(&line)
                    .unwrap_or_else(|e| fail(&format!("stdin line {}: {e}", k + 1), 2));
                runs.push(run);
            }
            if runs.is_empty() {
                fail("no impact result lines on stdin (pipe `impact --frames N` into it)", 2);
            }
            let several = runs.len() > 1;
            let mut code = 0;
            for (k, run) in runs.iter().enumerate() {
                let series = if several { format!("{name}-{k}") } else { name.clone() };
                let written = pipeline::vtk::write_series(&run.frames, segments, &out, &series)
                    .unwrap_or_else(|e| fail(&e, 2));
                if let Some(why) = &run.failed {
                    eprintln!(
                        "pipeline: {series}: the impact run failed ({why}); {} frames up to the failure written, the last is its last good state",
                        run.frames.len()
                    );
                    code = 3;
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
    }
}
