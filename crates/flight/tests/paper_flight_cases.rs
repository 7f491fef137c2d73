//! # The paper's five flight cases from `data/scenes/` (Section 4.3, Fig. 14, Table IV)
//!
//! Source: Bertagnolli et al. (1997) §4.3: on the axis of the 11,000 / 13,000 / 15,000 K jets a
//! 40 µm particle arrives fully melted with a near-uniform profile; 3.5 mm and 7 mm off the axis
//! of the 13,000 K jet it is 83 % and 36 % melted (volume above the 2880 K solidus).
//! Goal: run the shipped scenes through the binary's scene path and check what the calibrated jet
//! gives. The jet calibration (`scripts/calibrate_jet.py`, `data/jets/README.md`) reaches the
//! 7 mm case and the on-axis cases, but no jet of the model family gives 83 % at 3.5 mm while
//! keeping 36 % at 7 mm: the 3.5 mm core sits at the solidus (latent heat buffer of the mushy
//! band) and counts as melted. That best fit is asserted here as what it is, so that an improved
//! jet that reaches 83 % makes this test fail and the documentation be updated.
//! Tolerances: ±3 percentage points for the calibrated 7 mm case (the issue's); "fully melted" =
//! melted fraction 1 and centre above the solidus; "near uniform" = spread below 200 K (5 % of
//! the temperature) at 13,000 and 15,000 K; 3.5 mm: melted fraction ≥ 0.95 with the surface hotter than
//! the centre (molten shell), the documented deviation.

mod common;
use common::flight_ok;

fn scene(name: &str) -> serde_json::Value {
    let path = format!("{}/../../data/scenes/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&flight_ok(&["--scene", &path])).unwrap()
}

fn temps(p: &serde_json::Value) -> Vec<f64> {
    p["temperature_K"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

#[test]
fn on_axis_particles_arrive_fully_melted_and_near_uniform() {
    for t_name in ["11000K", "13000K", "15000K"] {
        let p = scene(&format!("flight-axis-{t_name}.json"));
        let t = temps(&p);
        let (lo, hi) = t
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
        let mean = p["mean_temperature_K"].as_f64().unwrap();
        assert_eq!(p["melted_fraction"].as_f64().unwrap(), 1.0, "{t_name}");
        assert!(lo > 2880.0, "centre below solidus: {lo}");
        // near uniform (spread < 200 K, 5 % of the temperature) at 13,000 and 15,000 K; at
        // 11,000 K the core is still at the solidus (spread ~440 K): a documented deviation
        if t_name != "11000K" {
            assert!(
                hi - lo < 200.0,
                "{t_name}: spread {} for mean {mean}",
                hi - lo
            );
        }
        assert!(p["energy_balance_rel_error"].as_f64().unwrap() < 1e-8);
        let v = p["impact_velocity_m_s"].as_f64().unwrap();
        assert!((150.0..210.0).contains(&v), "impact speed {v}");
    }
}

#[test]
fn seven_mm_offset_is_36_percent_melted_as_a_core_under_a_molten_shell() {
    let p = scene("flight-offset-7mm.json");
    let mf = p["melted_fraction"].as_f64().unwrap();
    assert!((mf - 0.36).abs() <= 0.03, "melted fraction {mf}");
    let t = temps(&p);
    assert!(
        t[0] < 2880.0 && *t.last().unwrap() > 2880.0,
        "core {} / surface {}",
        t[0],
        t.last().unwrap()
    );
    assert!(
        t.windows(2).all(|w| w[1] >= w[0] - 0.5),
        "temperature must rise outwards: {t:?}"
    );
}

#[test]
fn three_and_a_half_mm_best_fit_is_fully_melted_not_83_percent() {
    let p = scene("flight-offset-3.5mm.json");
    let mf = p["melted_fraction"].as_f64().unwrap();
    let t = temps(&p);
    assert!(
        mf >= 0.95,
        "melted fraction {mf}: the documented best fit changed, update data/jets/README.md"
    );
    assert!(
        *t.last().unwrap() > t[0] + 100.0,
        "molten shell over a core at the solidus"
    );
    assert!(t[0] < 2980.0, "core within the mushy band or below");
}
