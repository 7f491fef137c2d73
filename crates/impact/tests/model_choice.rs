//! # `--model auto` picks the cheapest model whose range covers the scene within the tolerance
//! (`--model-tolerance`; the other cases use its old spelling `--tolerance`, an alias)
//!
//! Source: the model hierarchy (`impact::physics::reduced`; docs/design.md, "Models no more than a scene
//! needs") with the error bounds measured in the Table III/IV studies. Six scenes that must pick
//! six different models, each line saying which model ran and why (`model_reason` with the
//! numbers that decided), and a forced model outside its range that says so instead of passing
//! as valid.

use std::process::Command;

fn impact(args: &[&str]) -> serde_json::Value {
    let scenes = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/scenes/");
    let args: Vec<String> = args.iter().map(|a| a.replace("@", scenes)).collect();
    let out = Command::new(env!("CARGO_BIN_EXE_impact"))
        .args(&args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn auto_picks_six_models_for_six_scenes_and_says_why() {
    let n1 = "@impact-table3-n1.json";
    let layered = "@impact-table4-two-layer-0.36.json";
    let cases: [(&[&str], &str); 6] = [
        (&["--scene", n1, "--model-tolerance", "0.6"], "madejski"),
        // Re 250 (A = 20.5 mPa s): below the fit's range; the energy balance's 30 % covers it
        (
            &[
                "--scene",
                n1,
                "--viscosity-A",
                "20.5",
                "--tolerance",
                "0.35",
            ],
            "energy-balance",
        ),
        (&["--scene", n1, "--tolerance", "0.08"], "fit"),
        (&["--scene", layered, "--tolerance", "0.25"], "decoupled"),
        (
            &[
                "--scene",
                n1,
                "--tolerance",
                "0.03",
                "--mesh-size-over-d",
                "0.125",
            ],
            "fem-isothermal",
        ),
        // a mushy shell (2930 K, between solidus and liquidus) at Re 5.9 of the melt: beyond the
        // decoupled model's mushy-melt range (Re <= 1), so no closed form covers it
        (
            &[
                "--scene",
                layered,
                "--uniform-temperature-K",
                "2930",
                "--tolerance",
                "1",
                "--mesh-size-over-d",
                "0.125",
            ],
            "fem-thermal",
        ),
    ];
    // the runs at once (separate processes), checked in order
    let lines: Vec<serde_json::Value> = std::thread::scope(|s| {
        let handles: Vec<_> = cases
            .iter()
            .map(|(args, _)| s.spawn(|| impact(args)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for ((args, model), line) in cases.iter().zip(lines) {
        assert_eq!(line["model"], *model, "{args:?}");
        let why = &line["model_reason"];
        assert_eq!(why["valid"], true);
        assert!(
            why["reason"].as_str().unwrap().starts_with("auto:"),
            "{why}"
        );
        assert!(why["regime"]["reynolds"].as_f64().unwrap() > 0.0);
        assert!(
            line["xi"].as_f64().unwrap() > 1.0,
            "{args:?}: {}",
            line["xi"]
        );
    }
    // the default tolerance (1 %) keeps the thermal solver for the reference case
    let default = impact(&["--scene", n1, "--mesh-size-over-d", "0.125"]);
    assert_eq!(default["model"], "fem-thermal");
    // forced outside its range: run, but flagged
    let forced = impact(&["--scene", layered, "--model", "fit"]);
    assert_eq!(forced["model_reason"]["valid"], false);
    assert!(forced["model_reason"]["reason"]
        .as_str()
        .unwrap()
        .contains("OUTSIDE"));
}
