//! # Every numerical parameter is settable: the scene's `numerics` object and `--numerics`
//!
//! Source: the settings contract (`impact::io::scene`, docs/user-guide.md "Numerical
//! parameters"): each field of `impact::numerics::Numerics` is a key of the impact scene's
//! `numerics` object and of `--numerics KEY=VALUE`; precedence defaults < scene < command line;
//! the four older flat keys (`mesh_size_over_d`, `remesh_bulge`, `max_steps`, `sheet`) stay.
//! Goal: a nested value reaches the run; a value out of its range, an unknown key and a key given
//! both flat and nested are each refused before any computation (exit code 2, nothing on stdout),
//! the message naming the key (both places for the last), the value and the accepted range.
//! Cases: the refusals and the precedence on the closed-form `energy-balance` model (its line
//! carries the settings, in a millisecond); the run on Table III n = 1 isothermal at d/8 (~2 s).
//! Tolerances: none (values as given, read back from the line).

mod common;
use common::impact_binary as impact;
use impact::numerics::{Numerics, Setting};

/// A scene file in this test's own directory.
fn scene(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("impact-numerics-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// Exit code 2, stdout empty, stderr naming each of `names`.
fn assert_refused(args: &[&str], names: &[&str]) {
    let (code, out, err) = impact(args);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert!(out.is_empty(), "{args:?}: {out}");
    for n in names {
        assert!(err.contains(n), "{args:?}: `{err}` does not name {n}");
    }
}

fn line(out: &str) -> serde_json::Value {
    serde_json::from_str(out.trim()).unwrap()
}

const QUICK: [&str; 4] = [
    "--uniform-temperature-K",
    "3400",
    "--model",
    "energy-balance",
];

#[test]
fn a_nested_value_reaches_the_run_and_the_command_line_beats_the_scene() {
    let s = scene(
        "nested.json",
        r#"{"schema": "splat.impact-scene/1", "uniform_temperature_K": 3400, "isothermal": true,
            "mesh_size_over_d": 0.125, "numerics": {"courant": 0.1, "max_contact_iterations": 3}}"#,
    );
    let (code, out, err) = impact(&["--scene", &s, "--numerics", "courant=0.3"]);
    assert_eq!(code, 0, "{err}");
    let l = line(&out);
    let used = &l["provenance"]["numerics"];
    assert_eq!(used["courant"], 0.3, "the command line's");
    assert_eq!(used["max_contact_iterations"], 3, "the scene's");
    assert_eq!(used["mesh_size_over_d"], 0.125, "the scene's flat key");
    assert_eq!(used["penalty_factor"], 1e7, "the default");
    assert!(l["xi"].as_f64().is_some(), "{l}");
}

#[test]
fn the_command_line_replaces_the_scene_s_value_flat_or_nested() {
    // a flat scene key, a nested flag: the flag's value, no conflict
    let flat = scene(
        "flat.json",
        r#"{"schema": "splat.impact-scene/1", "max_steps": 5, "sheet": "stop"}"#,
    );
    let (code, out, err) = impact(
        &[
            &QUICK[..],
            &["--scene", &flat, "--numerics", "max_steps=7"],
            &["--numerics", "sheet=continue"],
        ]
        .concat(),
    );
    assert_eq!(code, 0, "{err}");
    let settings = &line(&out)["provenance"]["settings"];
    assert_eq!(settings["numerics"]["max_steps"], 7);
    assert_eq!(settings["numerics"]["sheet"], "continue");
    assert!(settings["max_steps"].is_null(), "{settings}");
    // a nested scene key, a flat flag
    let nested = scene(
        "nested-max-steps.json",
        r#"{"schema": "splat.impact-scene/1", "numerics": {"max_steps": 5}}"#,
    );
    let (code, out, err) =
        impact(&[&QUICK[..], &["--scene", &nested, "--max-steps", "7"]].concat());
    assert_eq!(code, 0, "{err}");
    let settings = &line(&out)["provenance"]["settings"];
    assert_eq!(settings["max_steps"], 7);
    assert!(settings.get("numerics").is_none(), "{settings}");
    // the library's view of the same: `Settings::numerics` is what the run gets
    let mut s = impact::io::scene::Settings::default();
    s.numerics.insert("sheet".into(), "stop".into());
    s.numerics.insert("remesh_bulge".into(), 2.0.into());
    s.max_steps = Some(9);
    let num = s.numerics();
    assert_eq!(num.sheet, impact::numerics::SheetAction::Stop);
    assert_eq!((num.remesh_bulge, num.max_steps), (Some(2.0), 9));
}

#[test]
fn a_value_out_of_its_range_is_refused_naming_key_value_and_range() {
    let zero = scene(
        "zero-courant.json",
        r#"{"schema": "splat.impact-scene/1", "uniform_temperature_K": 3400, "numerics": {"courant": 0}}"#,
    );
    assert_refused(
        &["--scene", &zero],
        &[
            "zero-courant.json",
            "`numerics.courant`",
            "= 0",
            "[0.001, 1]",
        ],
    );
    for (flag, names) in [
        (
            "penalty_factor=-1e7",
            ["`numerics.penalty_factor`", "= -1e7", "[1, 1e15]"],
        ),
        (
            "max_contact_iterations=0",
            [
                "`numerics.max_contact_iterations`",
                "= 0",
                "integer in [1, 100]",
            ],
        ),
        (
            "courant=NaN",
            [
                "`numerics.courant`",
                "\"NaN\"",
                "a finite number in [0.001, 1]",
            ],
        ),
        (
            "max_steps=1.5",
            ["`numerics.max_steps`", "= 1.5", "integer in [1, 1e9]"],
        ),
        (
            "sheet=split",
            [
                "`numerics.sheet`",
                "\"split\"",
                "`stop`, `detach`, `continue`",
            ],
        ),
        (
            "dt_min_s=1e-8",
            [
                "`numerics.dt_min_s`",
                "`numerics.dt_max_s`",
                "dt_min_s ≤ dt_max_s",
            ],
        ),
    ] {
        assert_refused(&[&QUICK[..], &["--numerics", flag]].concat(), &names);
    }
    // a flag over a good scene is checked too
    let good = scene(
        "good.json",
        r#"{"schema": "splat.impact-scene/1", "uniform_temperature_K": 3400}"#,
    );
    assert_refused(
        &["--scene", &good, "--numerics", "heat_dT_K=0"],
        &["`numerics.heat_dT_K`", "[0.001, 10000]"],
    );
}

/// Every field has a range that refuses what cannot be a setting: every number ±1e300, every
/// integer 1e12, and NaN; every default is accepted.
#[test]
fn every_field_s_range_refuses_the_absurd_and_admits_its_default() {
    let default = Numerics::default();
    default.validate().unwrap();
    let keys = default.keys();
    // the keys are the fields (serde's names)
    let fields = serde_json::to_value(default).unwrap();
    let fields: Vec<&str> = fields
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    let mut names: Vec<&str> = keys.iter().map(|(k, _)| *k).collect();
    names.sort_unstable();
    assert_eq!(names, fields);
    let with = |key: &str, value: serde_json::Value| -> Numerics {
        serde_json::from_value(serde_json::json!({ key: value })).unwrap()
    };
    for (key, setting) in &keys {
        let absurd: Vec<serde_json::Value> = match setting {
            Setting::Real { .. } | Setting::RealOrOff { .. } => vec![1e300.into(), (-1e300).into()],
            Setting::Count { .. } => vec![1_000_000_000_000_u64.into()],
            Setting::Flag(_) | Setting::Word { .. } => vec![],
        };
        for v in absurd {
            let e = with(key, v.clone()).validate().unwrap_err();
            assert!(e.contains(&format!("`numerics.{key}`")), "{key} = {v}: {e}");
        }
        // the words are the enum's serde names
        if let Setting::Word { accepted, .. } = setting {
            for w in *accepted {
                with(key, (*w).into()).validate().unwrap();
            }
        }
    }
    for nan in [
        Numerics {
            courant: f64::NAN,
            ..default
        },
        Numerics {
            dt_max_s: f64::INFINITY,
            ..default
        },
        Numerics {
            remesh_bulge: Some(f64::NAN),
            ..default
        },
    ] {
        assert!(nan.validate().is_err(), "{nan:?}");
    }
}

#[test]
fn an_unknown_numerics_key_is_refused() {
    let typo = scene(
        "typo.json",
        r#"{"schema": "splat.impact-scene/1", "uniform_temperature_K": 3400, "numerics": {"courrant": 0.1}}"#,
    );
    assert_refused(
        &["--scene", &typo],
        &["typo.json", "`numerics.courrant`", "courant"],
    );
    assert_refused(
        &[&QUICK[..], &["--numerics", "courrant=0.1"]].concat(),
        &["`numerics.courrant`", "not a numerical parameter"],
    );
    assert_refused(
        &[&QUICK[..], &["--numerics", "courant"]].concat(),
        &["--numerics courant", "KEY=VALUE"],
    );
}

#[test]
fn a_key_given_flat_and_nested_is_refused_naming_both() {
    let both = |name: &str, text: &str| {
        let s = scene(name, text);
        assert_refused(
            &["--scene", &s],
            &[name, "`max_steps`", "`numerics.max_steps`", "both given"],
        );
    };
    both(
        "both.json",
        r#"{"schema": "splat.impact-scene/1", "uniform_temperature_K": 3400, "max_steps": 5, "numerics": {"max_steps": 5}}"#,
    );
    // a flat `sheet` equal to its default is given all the same
    let sheet = scene(
        "both-sheet.json",
        r#"{"schema": "splat.impact-scene/1", "uniform_temperature_K": 3400, "sheet": "detach", "numerics": {"sheet": "stop"}}"#,
    );
    assert_refused(
        &["--scene", &sheet],
        &["`sheet`", "`numerics.sheet`", "both given"],
    );
    // and on the command line
    assert_refused(
        &[
            &QUICK[..],
            &["--remesh-bulge", "2", "--numerics", "remesh_bulge=3"],
        ]
        .concat(),
        &["--remesh-bulge", "`numerics.remesh_bulge`", "both given"],
    );
}
