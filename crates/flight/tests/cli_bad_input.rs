//! # Bad input is refused with a one-line error naming the field, exit code 2, no output
//!
//! Goal: every refusal of the list (missing column, negative diameter, solidus above
//! liquidus, non-monotone times, NaN, unknown scene key) stops the binary before any output line.

mod common;
use common::flight_binary as flight;

fn temp_file(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("flight-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn assert_refused(args: &[&str], field: &str) {
    let (code, out, err) = flight(args);
    assert_eq!(code, 2, "{args:?}: stderr {err}");
    assert!(out.is_empty(), "{args:?}: wrote {out}");
    assert!(
        err.contains(field),
        "{args:?}: `{err}` does not name {field}"
    );
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
}

#[test]
fn missing_column_is_refused() {
    let h = temp_file("missing.csv", "t_s,h_W_m2K\n0,1e4\n1e-4,1e4\n");
    assert_refused(&["--history", &h], "T_gas_K");
}

#[test]
fn non_monotone_times_are_refused() {
    let h = temp_file("order.csv", "t_s,T_gas_K\n0,8000\n2e-4,8000\n1e-4,8000\n");
    assert_refused(&["--history", &h], "t_s");
}

#[test]
fn nan_in_history_is_refused() {
    let h = temp_file("nan.csv", "t_s,T_gas_K\n0,8000\n1e-4,nan\n");
    assert_refused(&["--history", &h], "T_gas_K");
}

#[test]
fn negative_diameter_is_refused() {
    assert_refused(&["--diameter-m", "-4e-5"], "diameter_m");
}

/// θ < ½ (explicit Euler at θ = 0) is only conditionally stable (τ < h²/(2α) per cell: tens of
/// nanoseconds for the finest cells of the default grid, h ≈ 0.2 µm, α = 7e-7 m²/s, against the
/// microsecond steps the controller takes): refused, the accepted range named, rather than run
/// into oscillation.
#[test]
fn explicit_and_weakly_implicit_theta_are_refused() {
    assert_refused(&["--theta", "0"], "theta");
    assert_refused(&["--theta", "0.3"], "theta");
}

#[test]
fn solidus_above_liquidus_is_refused() {
    let m = temp_file(
        "m.json",
        &include_str!("../../../data/materials/zirconia.json")
            .replace("\"solidus_K\": 2880", "\"solidus_K\": 3100"),
    );
    assert_refused(&["--material", &m], "solidus_K");
}

#[test]
fn unknown_scene_key_is_refused() {
    let s = temp_file("s.json", "{\"diameter_m\": 4e-5, \"diamter_m\": 1}");
    assert_refused(&["--scene", &s], "diamter_m");
}

#[test]
fn apparent_capacity_refuses_a_pure_material() {
    let m = temp_file(
        "pure.json",
        &include_str!("../../../data/materials/zirconia.json")
            .replace("\"liquidus_K\": 2980", "\"liquidus_K\": 2880"),
    );
    assert_refused(
        &["--material", &m, "--method", "apparent-capacity"],
        "liquidus_K",
    );
}

#[test]
fn a_reader_that_closes_early_ends_the_run_cleanly() {
    // `flight --offset-m ... | head -1`: the broken pipe must not panic.
    let mut child = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "{} --offset-m 0,0.0035,0.007 --cells 10 | head -c 10 >/dev/null",
            env!("CARGO_BIN_EXE_flight")
        ))
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let status = child.wait().unwrap();
    let mut err = String::new();
    std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
    assert!(status.success());
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn model_tolerance_out_of_range_is_refused() {
    assert_refused(&["--model-tolerance", "2"], "model_tolerance");
    // the old spelling is an alias
    assert_refused(&["--tolerance=-0.1"], "model_tolerance");
    assert_refused(&["--step-tolerance-K", "0"], "step_tolerance_K");
}
