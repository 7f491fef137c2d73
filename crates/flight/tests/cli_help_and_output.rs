//! # What a new user reads: `flight --help` states every default truly, and each line names its particle
//!
//! The defaults printed in `--help` are compared with the code's (`Case::reference`,
//! `Settings::default`), so the help cannot drift from the program; every argument has a
//! description. A multi-particle run's lines carry `diameter_m` and `offset_m` at top level.

mod common;
use common::flight_binary as flight;
use flight::run::{Case, Gas};

fn help() -> String {
    let (code, out, err) = flight(&["--help"]);
    assert_eq!(code, 0, "{err}");
    out
}

/// The text of `flag`'s entry in the help (up to the next flag).
fn entry<'a>(help: &'a str, flag: &str) -> &'a str {
    let start = help
        .find(&format!("      {flag} "))
        .unwrap_or_else(|| panic!("{flag} missing"));
    let rest = &help[start + flag.len() + 6..];
    let end = rest.find("\n      -").unwrap_or(rest.len());
    &rest[..end]
}

#[test]
fn help_defaults_are_the_codes_defaults() {
    let h = help();
    let case = Case::reference(Gas::History(flight::history::GasHistory::constant(
        300.0, None, 1e-3,
    )));
    let s = flight::Settings::default();
    for (flag, value) in [
        ("--cells", s.cells.to_string()),
        ("--step-tolerance-K", format!("{}", s.step_tolerance_K)),
        ("--scheme", s.scheme.name().to_string()),
        ("--theta", format!("{}", s.theta)),
        (
            "--diameter-m",
            format!("{:e}", case.diameter_m).replace("4e-5", "40e-6"),
        ),
        (
            "--initial-temperature-K",
            format!("{}", case.initial_temperature_K),
        ),
        (
            "--ambient-temperature-K",
            format!("{}", case.ambient_temperature_K),
        ),
        ("--method", case.method.name().to_string()),
        ("--model-tolerance", format!("{}", case.model_tolerance)),
        (
            "--emissivity",
            format!("{}", flight::Material::zirconia().emissivity),
        ),
    ] {
        let e = entry(&h, flag);
        assert!(
            e.contains(&format!("[default {value}"))
                || e.contains(&format!("default the material's: {value}")),
            "{flag}: help says `{e}`, the code's default is {value}"
        );
    }
}

#[test]
fn every_argument_is_described() {
    let h = help();
    for line in h.lines().filter(|l| l.starts_with("      --")) {
        let flag = line.split_whitespace().next().unwrap();
        let e = entry(&h, flag);
        assert!(e.trim().len() > 10, "{flag} has no description: `{e}`");
    }
}

#[test]
fn multi_particle_lines_carry_diameter_and_offset_at_top_level() {
    let (code, out, err) = flight(&["--offset-m", "0,0.002", "--diameter-m", "20e-6,30e-6"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 4);
    let mut seen: Vec<(f64, f64)> = lines
        .iter()
        .map(|l| {
            (
                l["diameter_m"].as_f64().unwrap(),
                l["offset_m"].as_f64().unwrap(),
            )
        })
        .collect();
    seen.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(
        seen,
        vec![(20e-6, 0.0), (20e-6, 0.002), (30e-6, 0.0), (30e-6, 0.002)]
    );
}
