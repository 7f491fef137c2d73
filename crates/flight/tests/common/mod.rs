//! Shared set-up of the verification tests: a zirconia-like sphere with simple boundaries.
#![allow(dead_code, non_snake_case)]

use flight::history::GasHistory;
use flight::solver::{Method, Problem, Settings, Solution};
use flight::surface::{Convection, SurfaceCondition, SurfaceModel};
use flight::time_scheme::Scheme;
use flight::Material;

/// Zirconia of Table I without radiation.
pub fn material() -> Material {
    Material {
        emissivity: 0.0,
        ..Material::zirconia()
    }
}

/// Constant gas temperature and heat-transfer coefficient, no radiation.
pub fn convective(
    material: &Material,
    t_gas: f64,
    h: f64,
    diameter: f64,
    end: f64,
) -> SurfaceCondition {
    SurfaceCondition::Flux(SurfaceModel {
        history: GasHistory::constant(t_gas, Some(h), end),
        convection: Convection::Coefficient,
        emissivity: material.emissivity,
        ambient_K: 300.0,
        boiling_K: material.boiling_K,
        diameter_m: diameter,
    })
}

/// The θ-scheme on `cells` intervals graded `grading`, at a fixed step `dt` when given.
pub fn settings(cells: usize, grading: f64, theta: f64, dt: Option<f64>) -> Settings {
    Settings {
        cells,
        grading,
        scheme: Scheme::Theta,
        theta,
        fixed_step_s: dt,
        ..Settings::default()
    }
}

pub fn solve(
    material: &Material,
    radius: f64,
    surface: &SurfaceCondition,
    method: Method,
    s: Settings,
    t0: f64,
    t_end: f64,
) -> Solution {
    let p = Problem::new(material, radius, surface, method, s).expect("valid problem");
    let init = vec![t0; p.grid.nodes()];
    p.run(&init, 0.0, t_end).expect("run completes")
}

/// Observed order from errors at successive halvings (least squares on log2).
pub fn observed_order(errors: &[f64]) -> f64 {
    let n = errors.len() as f64;
    let xs: Vec<f64> = (0..errors.len()).map(|i| i as f64).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.log2()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    -num / den
}

/// Runs the `flight` binary with `args`, asserts success, returns stdout.
pub fn flight_ok<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> String {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flight"))
        .args(args)
        .output()
        .expect("flight runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8 output")
}

/// Runs the `flight` binary from the repository root (scene paths as in the README): exit code,
/// stdout, stderr.
pub fn flight_binary(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flight"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}
