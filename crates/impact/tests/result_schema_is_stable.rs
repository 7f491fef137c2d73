//! # The result line's schema is held to a snapshot, and the typed line reads back as itself
//!
//! The line (`impact::io::output::ImpactLine`, schema `splat.impact-result/1`) is what users' scripts
//! and the pipeline read. Its key paths and JSON types, of every kind of line, are compared with
//! `tests/snapshots/result-schema.txt`: a key added, removed, renamed or retyped fails here,
//! naming it, until the snapshot (and the README's "Result line") are updated on purpose
//! (`SPLAT_UPDATE_SNAPSHOTS=1 cargo test --release -p impact --test result_schema_is_stable`
//! rewrites it).
//!
//! Lines of every kind, cheap ones (d/8 mesh, ten times the reference viscosity: Re ≈ 48):
//! - closed-form models: `madejski`, `energy-balance`, `decoupled`;
//! - the thermal solver on a two-layer particle over a conducting steel substrate, with frames
//!   (unmelted core, heat budget, substrate ledger, surface temperatures);
//! - the isothermal solver on the heat-sink substrate, without frames (`frames: null`);
//! - the same line with a sheet and splash put in (status `lamella-sheet`, `xi` null): their
//!   keys, which no cheap run reaches;
//! - a run stopped by its step budget (failure, frames and the last good state).
//!
//! Each line also goes through its text and back: `serde_json` reads the printed line into an
//! `ImpactLine` equal to the one printed (floats to the last bit: `float_roundtrip`).

use impact::io::output::{Details, ImpactLine, ImpactOutcome, Status};
use impact::io::particle::{simulate, Particle};
use impact::io::scene::Settings;
use impact::remesh::sheet::{Sheet, Splash};
use std::collections::BTreeSet;

/// Ten times the reference viscosity and a d/8 mesh: a finite-element run of ~1-3 s.
fn quick(settings: Settings) -> Settings {
    Settings {
        viscosity_A_mPa_s: Some(97.0),
        mesh_size_over_d: Some(0.125),
        ..settings
    }
}

/// The lines, each with its name in the snapshot.
fn lines() -> Vec<(&'static str, ImpactLine)> {
    let uniform = Particle::uniform(20e-6, 180.0, 3400.0);
    let two_layer = Particle::two_layer(20e-6, 180.0, 3400.0, 0.5, 2800.0);
    let model = |name: &str| Settings {
        model: name.into(),
        ..Settings::default()
    };
    let run = |p: &Particle, s: &Settings, fails: bool| {
        let (line, failure) = simulate(p, &s.prepare().unwrap(), &[]);
        assert_eq!(failure.is_some(), fails, "{failure:?}");
        line
    };
    let thermal = run(
        &two_layer,
        &quick(Settings {
            substrate: "steel".into(),
            frames: 2,
            model: "fem-thermal".into(),
            ..Settings::default()
        }),
        false,
    );
    let isothermal = run(
        &uniform,
        &quick(Settings {
            isothermal: true,
            ..Settings::default()
        }),
        false,
    );
    let mut sheet = isothermal.clone();
    if let ImpactOutcome::Spread(r) = &mut sheet.outcome {
        r.status = Status::LamellaSheet;
        r.xi = None;
        if let Details::FiniteElement(f) = &mut r.details {
            f.stats.sheet = Some(Sheet {
                t_s: 1e-7,
                xi_root: 2.5,
                xi_tip: 2.7,
                length_m: 1e-6,
                tip_speed_m_s: 400.0,
                taylor_culick_m_s: 40.0,
            });
            f.stats.splash = Some(Splash::default());
        }
    }
    let failed = run(
        &uniform,
        &quick(Settings {
            max_steps: Some(20),
            frames: 2,
            ..Settings::default()
        }),
        true,
    );
    vec![
        ("madejski", run(&uniform, &model("madejski"), false)),
        (
            "energy-balance",
            run(&uniform, &model("energy-balance"), false),
        ),
        ("decoupled", run(&two_layer, &model("decoupled"), false)),
        ("fem-thermal, conducting substrate, frames", thermal),
        ("fem-isothermal, heat sink, no frames", isothermal),
        ("lamella sheet and splash", sheet),
        ("failure", failed),
    ]
}

/// "path: type" of every key under `v`, arrays by their first element (`path[]`).
fn schema(v: &serde_json::Value, path: &str, out: &mut BTreeSet<String>) {
    use serde_json::Value;
    let kind = match v {
        Value::Null => "null",
        Value::Bool(_) => "bool",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
    };
    if !path.is_empty() {
        out.insert(format!("{path}: {kind}"));
    }
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                schema(x, &format!("{path}.{k}"), out);
            }
        }
        Value::Array(a) => {
            if let Some(x) = a.first() {
                schema(x, &format!("{path}[]"), out);
            }
        }
        _ => {}
    }
}

/// The provenance's settings, physics and numerics are the scene keys' and the structs' own
/// (their tests cover them): the snapshot lists the provenance's top level only.
fn without_provenance_details(v: &mut serde_json::Value) {
    if let Some(p) = v.get_mut("provenance").and_then(|p| p.as_object_mut()) {
        for k in ["settings", "physics", "numerics", "input"] {
            if let Some(x) = p.get_mut(k) {
                *x = serde_json::Value::String("…".into());
            }
        }
    }
}

#[test]
fn result_schema_is_stable() {
    let mut text = String::from(
        "# splat.impact-result/1: line kind | key path: JSON type\n\
         # (crates/impact/tests/result_schema_is_stable.rs writes it under SPLAT_UPDATE_SNAPSHOTS=1)\n",
    );
    for (name, line) in lines() {
        // the printed line reads back as the same typed line
        let printed = line.to_string();
        let back: ImpactLine = serde_json::from_str(&printed)
            .unwrap_or_else(|e| panic!("{name}: the printed line does not read back: {e}"));
        assert_eq!(back, line, "{name}: the line read back differs");
        let mut v: serde_json::Value = serde_json::from_str(&printed).unwrap();
        without_provenance_details(&mut v);
        let mut keys = BTreeSet::new();
        schema(&v, "", &mut keys);
        for k in keys {
            text.push_str(&format!("{name} | {k}\n"));
        }
    }
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots/result-schema.txt");
    if std::env::var_os("SPLAT_UPDATE_SNAPSHOTS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &text).unwrap();
        return;
    }
    let stored = std::fs::read_to_string(&path).unwrap_or_default();
    if stored != text {
        let old: BTreeSet<&str> = stored.lines().collect();
        let new: BTreeSet<&str> = text.lines().collect();
        let gone: Vec<&&str> = old.difference(&new).collect();
        let added: Vec<&&str> = new.difference(&old).collect();
        panic!(
            "the result line's schema changed (snapshot {}):\n  no longer there: {gone:?}\n  new: {added:?}\n\
             a change on purpose: update the README's \"Result line\" and rerun with SPLAT_UPDATE_SNAPSHOTS=1",
            path.display()
        );
    }
}
