//! # `impact --help`: every flag is a scene key with underscores, and flight's names are aliases
//!
//! The help says a scene's keys are the flags with underscores; this holds for every flag
//! (`viscosity_A_mPa_s` once was `--viscosity-A`). The same quantity has the same name as in
//! `flight`: `--initial-temperature-K` and `--ambient-temperature-K` are accepted (flags and
//! keys), and give the same result line as `--uniform-temperature-K` / `--gas-temperature-K`.
//! `--numerics KEY=VALUE` is the scene's `numerics` object, and its help names every key of it
//! (every field of `impact::numerics::Numerics`) with its default and accepted values.

mod common;
use common::impact_binary as impact;

#[test]
fn every_flag_is_a_scene_key() {
    let (code, help, _) = impact(&["--help"]);
    assert_eq!(code, 0);
    // (the `numerics` object and `accuracy` are written only when given)
    let mut settings = impact::io::scene::Settings::default();
    settings.numerics.insert("courant".into(), 0.2.into());
    settings.accuracy = Some(1e-3);
    let keys = serde_json::to_value(settings).unwrap();
    let keys = keys.as_object().unwrap();
    let mut flags = 0;
    for line in help.lines().filter(|l| l.starts_with("      --")) {
        let flag = line
            .split_whitespace()
            .next()
            .unwrap()
            .trim_start_matches("--");
        // not settings: the file itself, and what is shown on the terminal
        if ["help", "version", "scene", "quiet"].contains(&flag) {
            continue;
        }
        let key = flag.replace('-', "_");
        assert!(keys.contains_key(&key), "--{flag}: no scene key `{key}`");
        flags += 1;
    }
    assert!(flags >= 20, "{flags} flags read from the help");
}

#[test]
fn flights_names_are_aliases_with_the_same_result() {
    let base = ["--model", "energy-balance"];
    let (c1, a, e1) = impact(
        &[
            &base[..],
            &[
                "--uniform-temperature-K",
                "3300",
                "--gas-temperature-K",
                "1500",
            ],
        ]
        .concat(),
    );
    let (c2, b, e2) = impact(
        &[
            &base[..],
            &[
                "--initial-temperature-K",
                "3300",
                "--ambient-temperature-K",
                "1500",
            ],
        ]
        .concat(),
    );
    assert_eq!((c1, c2), (0, 0), "{e1} {e2}");
    let strip = |s: &str| {
        let mut v: serde_json::Value = serde_json::from_str(s.trim()).unwrap();
        v.as_object_mut().unwrap().remove("provenance");
        v.as_object_mut().unwrap().remove("wall_s");
        v.as_object_mut().unwrap().remove("phase_wall_s");
        v
    };
    assert_eq!(strip(&a), strip(&b));
    // the old flag name of A stays accepted
    let (c3, _, e3) = impact(
        &[
            &base[..],
            &["--uniform-temperature-K", "3400", "--viscosity-A", "9.7"],
        ]
        .concat(),
    );
    assert_eq!(c3, 0, "{e3}");
    // and the keys: a scene with flight's names
    let dir = std::env::temp_dir().join(format!("impact-alias-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("alias.json");
    std::fs::write(
        &scene,
        r#"{"schema": "splat.impact-scene/1", "initial_temperature_K": 3300, "ambient_temperature_K": 1500, "model": "energy-balance"}"#,
    )
    .unwrap();
    let (c4, d, e4) = impact(&["--scene", scene.to_str().unwrap()]);
    assert_eq!(c4, 0, "{e4}");
    assert_eq!(strip(&d)["xi"], strip(&a)["xi"]);
}

/// Every flag has a description with its default or its meaning (`--help`'s long form).
#[test]
fn every_flag_is_described() {
    let (_, help, _) = impact(&["--help"]);
    let lines: Vec<&str> = help.lines().collect();
    for (k, line) in lines.iter().enumerate() {
        if line.starts_with("      --") {
            let next = lines.get(k + 1).copied().unwrap_or("");
            assert!(
                next.starts_with("          ") && next.trim().len() > 10,
                "`{line}` has no description"
            );
        }
    }
}

/// `--numerics`' help lists every key of the `numerics` object, each with its default and its
/// accepted values as `Numerics::validate` holds them.
#[test]
fn the_numerics_flag_names_every_numerics_key() {
    let (code, help, _) = impact(&["--help"]);
    assert_eq!(code, 0);
    let listed: Vec<&str> = help
        .lines()
        .map(str::trim)
        .filter(|l| l.contains(" = ") && l.ends_with(')'))
        .collect();
    let keys = impact::numerics::Numerics::default().keys();
    for (key, setting) in &keys {
        let line = format!(
            "{key} = {}  ({})",
            setting.value_text(),
            setting.range_text()
        );
        assert!(listed.contains(&line.as_str()), "no `{line}` in --help");
    }
    assert_eq!(listed.len(), keys.len(), "{listed:#?}");
}
