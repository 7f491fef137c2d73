//! # Melting fronts under the default scheme: the kinks of T(H) at the solidus and liquidus
//!
//! Source: the paper's three paths (Section 4.3) through the shipped 13,000 K jet, 40 µm zirconia.
//! Each node's T(t) has a kink where it crosses the solidus or the liquidus (dT/dH drops 13×), so
//! the step crossing one has a first-order local error and may be rejected.
//! Goal: TR-BDF2 at its defaults rejects fewer steps than backward Euler at its former default
//! (2 K per step), on every path; a pure material (T_S = T_L, a melting plateau) still runs and
//! closes its energy balance.
//! Tolerances: measured rejections, TR-BDF2 / BE (both under today's controller, on the default
//! 20 cells): axis 2 / 75, 3.5 mm 0 / 32, 7 mm 0 / 12 (at 40 K: 5 / 1 / 0; on 40 cells with TR-BDF2 at 10 K:
//! 24 / 119, 4 / 56, 4 / 17; the former code's BE: 159 / 115 / 29); the assert asks for 3×
//! fewer, which a controller cycling at every kink (≥ 42 on the axis, two per node) would fail.
//! Balance < 1e-8 as in `energy_balance_and_lumped_limit`.

use flight::plasma::PlasmaTable;
use flight::run::{run_case, Case, FlightModel, Gas};
use flight::study::paper_history;
use flight::time_scheme::Scheme;
use flight::Settings;

fn case(offset_m: f64, settings: Settings) -> Case {
    let mut c = Case::reference(Gas::History(paper_history(offset_m).unwrap()));
    c.model = FlightModel::Conduction1d;
    c.settings = settings;
    c
}

#[test]
fn tr_bdf2_rejects_fewer_steps_at_the_melting_kinks_than_backward_euler() {
    let table = PlasmaTable::ar_h2();
    let backward_euler = Settings {
        scheme: Scheme::Theta,
        theta: 1.0,
        step_tolerance_K: 2.0,
        ..Settings::default()
    };
    for offset in [0.0, 0.0035, 0.007] {
        let run = |s: Settings| {
            run_case(&case(offset, s), &table, &[], serde_json::Value::Null)
                .unwrap()
                .stats
        };
        let (tr, be) = (run(Settings::default()), run(backward_euler));
        assert!(
            3 * tr.rejected_steps < be.rejected_steps,
            "offset {offset}: TR-BDF2 {tr:?}, BE {be:?}"
        );
    }
}

#[test]
fn a_pure_material_melts_on_its_plateau_under_the_defaults() {
    let table = PlasmaTable::ar_h2();
    let mut c = case(0.0035, Settings::default());
    c.material.liquidus_K = c.material.solidus_K;
    let p = run_case(&c, &table, &[], serde_json::Value::Null).unwrap();
    assert!(
        p.energy_balance_rel_error < 1e-8,
        "{}",
        p.energy_balance_rel_error
    );
    assert!((0.0..=1.0).contains(&p.melted_fraction));
    assert!(p.liquid_volume_fraction > 0.0, "it melts");
}
