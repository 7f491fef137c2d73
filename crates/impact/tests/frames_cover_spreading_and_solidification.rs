//! # `impact --frames N` gives N frames over spreading and solidification, none twice
//!
//! A thermal run of Table III n = 1 at d/16: ⌈N/2⌉ frames from t = 0 to the end of spreading,
//! ⌊N/2⌋ after it up to the end of solidification, times strictly increasing (the final state
//! once); isothermal: all N over spreading. The line says how they are spaced.

mod common;
use common::impact_binary as impact;

fn frame_times(args: &[&str]) -> (Vec<f64>, serde_json::Value) {
    let (code, out, err) = impact(args);
    assert_eq!(code, 0, "{err}");
    let line: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    let t = line["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["t_s"].as_f64().unwrap())
        .collect();
    (t, line)
}

#[test]
fn a_thermal_run_has_n_frames_half_of_them_during_solidification() {
    let (t, line) = frame_times(&[
        "--scene",
        "data/scenes/impact-table3-n1.json",
        "--mesh-size-over-d",
        "0.0625",
        "--frames",
        "20",
    ]);
    assert_eq!(t.len(), 20, "{t:?}");
    assert!(
        t.windows(2).all(|w| w[0] < w[1]),
        "a time twice or out of order: {t:?}"
    );
    let t_s = line["t_spread_s"].as_f64().unwrap();
    let t_es = line["t_solid_end_s"].as_f64().unwrap();
    assert_eq!(t[0], 0.0);
    assert_eq!(
        t.iter().filter(|&&x| x <= t_s).count(),
        10,
        "{t:?} t_s {t_s}"
    );
    assert_eq!(*t.last().unwrap(), t_es);
    assert!(line["frames_spacing"]
        .as_str()
        .unwrap()
        .contains("solidification"));
}

#[test]
fn an_isothermal_run_has_all_n_frames_over_spreading() {
    let (t, line) = frame_times(&[
        "--scene",
        "data/scenes/impact-table3-n1.json",
        "--isothermal",
        "--mesh-size-over-d",
        "0.0625",
        "--frames",
        "12",
    ]);
    assert_eq!(t.len(), 12, "{t:?}");
    assert!(t.windows(2).all(|w| w[0] < w[1]), "{t:?}");
    assert_eq!(*t.last().unwrap(), line["t_spread_s"].as_f64().unwrap());
}
