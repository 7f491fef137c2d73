//! # `impact` refuses bad input with exit code 2, naming the field
//!
//! Goal: out-of-range flags stop before any computation and print no result line; a malformed
//! profile line on stdin stops the stream there (the lines before it, answered as they arrived,
//! stay whole).

mod common;

fn impact(args: &[&str], stdin: &str) -> (i32, String, String) {
    common::impact_piped(None, args, stdin)
}

fn assert_refused(args: &[&str], stdin: &str, field: &str) {
    let (code, out, err) = impact(args, stdin);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert!(out.is_empty(), "{out}");
    assert!(err.contains(field), "`{err}` does not name {field}");
}

#[test]
fn out_of_range_flags_are_refused() {
    assert_refused(
        &["--uniform-temperature-K", "3400", "--diameter-m", "-2e-5"],
        "",
        "diameter-m",
    );
    assert_refused(
        &["--uniform-temperature-K", "99999"],
        "",
        "uniform-temperature-K",
    );
    assert_refused(
        &["--uniform-temperature-K", "3400", "--friction", "nan"],
        "",
        "friction",
    );
    // a two-layer particle needs both keys, a fraction in (0, 1] and a core below the solidus
    assert_refused(
        &[
            "--uniform-temperature-K",
            "3400",
            "--melted-fraction",
            "0.5",
        ],
        "",
        "core-temperature-K",
    );
    assert_refused(
        &[
            "--uniform-temperature-K",
            "3400",
            "--melted-fraction",
            "1.5",
            "--core-temperature-K",
            "2800",
        ],
        "",
        "melted-fraction",
    );
    assert_refused(
        &[
            "--uniform-temperature-K",
            "3400",
            "--melted-fraction",
            "0.5",
            "--core-temperature-K",
            "2900",
        ],
        "",
        "core-temperature-K",
    );
    assert_refused(
        &["--melted-fraction", "0.5", "--core-temperature-K", "2800"],
        "",
        "uniform-temperature-K",
    );
}

#[test]
fn malformed_profile_lines_are_refused() {
    assert_refused(&[], "{\"not\": \"a profile\"}\n", "stdin line 1");
    assert_refused(&[], "", "no --uniform-temperature-K");
    // a valid profile (a short flight in a constant gas), then one field broken at a time
    let case = flight::run::Case::reference(flight::run::Gas::History(
        flight::history::GasHistory::constant(6000.0, Some(1e4), 1e-5),
    ));
    let line = common::flight_line(&case);
    let good: serde_json::Value = serde_json::from_str(&line).unwrap();
    let broken = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v = good.clone();
        edit(&mut v);
        format!("{v}\n")
    };
    /// An edit of the good line and the field its error must name.
    type Breakage<'a> = (&'a dyn Fn(&mut serde_json::Value), &'a str);
    let cases: [Breakage; 5] = [
        (&|v| v["temperature_K"][3] = (-5.0).into(), "temperature_K"),
        (&|v| v["temperature_K"][0] = 1e9.into(), "temperature_K"),
        (&|v| v["radius_m"][2] = v["radius_m"][1].clone(), "radius_m"),
        (&|v| v["radius_m"][0] = 1e-9.into(), "radius_m"),
        (&|v| v["schema"] = "splat.flight-profile/9".into(), "schema"),
    ];
    for (edit, field) in cases {
        assert_refused(&["--velocity-m-s", "180"], &broken(edit), field);
    }
    // no velocity in the profile (a gas history has none) and none given
    assert_refused(&[], &line, "velocity");
    // profile lines are answered as they arrive: a bad second line stops the stream with exit
    // code 2 naming it, after the first line's result was written whole
    let (code, out, err) = impact(
        &["--velocity-m-s", "180", "--model", "fit"],
        &format!("{line}\n{{}}\n"),
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("stdin line 2"), "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 1, "{out}");
    let first: serde_json::Value = serde_json::from_str(lines[0]).expect("a whole JSON line");
    assert_eq!(first["model"], "fit");
}

/// A run that cannot finish (here: a step budget too small for the spreading) stops with exit
/// code 3, says why on stderr, and its line carries the failure and the last good time instead
/// of a spreading degree — never a plausible ξ.
#[test]
fn unfinished_run_exits_3_with_the_last_good_state_and_no_xi() {
    let (code, out, err) = impact(
        &[
            "--uniform-temperature-K",
            "3400",
            "--isothermal",
            "--mesh-size-over-d",
            "0.125",
            "--max-steps",
            "20",
        ],
        "",
    );
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("numerical failure"), "{err}");
    let line: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert!(line.get("xi").is_none(), "{line}");
    assert!(line["failed"].as_str().unwrap().contains("20 steps"));
    assert!(line["last_good_t_s"].as_f64().unwrap() > 0.0);
    // the user's budget is named as the cause, not a contact-line jet
    assert!(
        err.contains("--max-steps") && err.contains("raise it") && !err.contains("jet"),
        "{err}"
    );
}

#[test]
fn bad_scene_files_are_refused_naming_file_and_key() {
    let dir = std::env::temp_dir().join(format!("impact-bad-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_string_lossy().into_owned()
    };
    let unknown = write(
        "unknown.json",
        r#"{"schema": "splat.impact-scene/1", "uniform_temperature_K": 3400, "frictoin": 0.2}"#,
    );
    assert_refused(&["--scene", &unknown], "", "frictoin");
    assert_refused(&["--scene", &unknown], "", "unknown.json");
    let schema = write("schema.json", r#"{"uniform_temperature_K": 3400}"#);
    assert_refused(&["--scene", &schema], "", "schema");
    let range = write(
        "range.json",
        r#"{"schema": "splat.impact-scene/1", "uniform_temperature_K": 3400, "velocity_m_s": 1e6}"#,
    );
    assert_refused(&["--scene", &range], "", "velocity_m_s");
    let law = write(
        "law.json",
        r#"{"schema": "splat.impact-scene/1", "uniform_temperature_K": 3400, "mushy_viscosity": "stiff"}"#,
    );
    assert_refused(&["--scene", &law], "", "mushy_viscosity");
    assert_refused(&["--scene", &law], "", "krieger-dougherty");
    // a flag overriding the scene is checked too
    let good = write(
        "good.json",
        r#"{"schema": "splat.impact-scene/1", "uniform_temperature_K": 3400}"#,
    );
    assert_refused(
        &["--scene", &good, "--surface-tension-N-m", "-1"],
        "",
        "surface-tension-N-m",
    );
    std::fs::remove_dir_all(&dir).ok();
}
