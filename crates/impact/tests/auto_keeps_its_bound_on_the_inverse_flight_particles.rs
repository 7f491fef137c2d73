//! # `--model auto` does not hand the inverse-flight particles a bound their model misses
//!
//! Source: Table IV's 83 % and 36 % particles as this repository makes them: 40 µm zirconia from
//! 300 K in the shipped 13,000 K jet on the paths the inverse flight finds for melted fraction
//! 0.83 and 0.36 (`data/scenes/flight-table4-0.83.json`, `flight-table4-0.36.json`), built here
//! in-process with `flight::run`. Both arrive with a skin re-solidified below the solidus over
//! a mushy interior and no liquid; on the 83 % one the decoupled model's ξ misses the solver's
//! by −18 % (`paper`) and −31 % (`krieger-dougherty`), beyond its stated 22 %.
//! Goal: the choice of `auto` at the tolerances a population run uses (0.25, 0.3 and 0.5) is
//! either the thermal solver or a reduced model whose ξ lies within its stated error bound of the
//! solver's ξ on this particle; the 36 % particle, inside the decoupled model's mushy-melt range
//! (`impact::physics::reduced::DECOUPLED_MUSHY_MIN_MELTED_FRACTION`), must get that model at
//! 0.25, so that the check has a closed form to hold to.
//! Reference ξ (not recomputed: a thermal run costs seconds to minutes, and the test must not
//! depend on the solver it checks the choice against): `data/studies/impact-table4.csv`, rows
//! `flight-inverse 0.83,paper,d/24` (ξ 1.0549), `flight-inverse 0.83,krieger-dougherty,d/24`
//! (1.0184), `flight-inverse 0.36,paper,d/24` (1.0102) and
//! `flight-inverse 0.36,krieger-dougherty,d/24` (1.0029); the neighbouring paths at d/16 in
//! `impact-flight-fed.csv` agree (40 µm at 6.5 mm, a = 0.79: 1.044 and 1.016; at 7 mm,
//! a = 0.43: 1.012 and 1.003).
//! Tolerance: the stated bound itself; the reference's own mesh spread (d/20-d/28: ±0.1 %,
//! `impact-table4.csv`) is far below it.
//! The reduced model's ξ comes from the `impact` binary on the same profile line (the closed
//! forms cost microseconds), so the test checks the path a user runs.

mod common;
use impact::io::particle::Particle;
use impact::physics::model::{MushyViscosity, Physics};
use impact::physics::reduced::{choose, Model};

/// The 83 % particle's profile line (inverse flight in the shipped jet, as the scene does).
fn inverse_flight_line(target: f64) -> String {
    let jet = flight::jet::Jet::from_json(flight::jet::DEFAULT_JET, "data/jets/ar-h2-13000K.json")
        .unwrap();
    let case = flight::run::Case {
        target_melted_fraction: Some(target),
        ..flight::run::Case::reference(flight::run::Gas::Jet { jet, offset_m: 0.0 })
    };
    common::flight_line(&case)
}

fn impact_xi(line: &str, model: Model, law: &str) -> f64 {
    let (_, stdout, _) = common::impact_piped(
        None,
        &["--model", model.name(), "--mushy-viscosity", law],
        &format!("{line}\n"),
    );
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    v["xi"].as_f64().unwrap()
}

/// (target melted fraction, the solver's ξ under `paper` and `krieger-dougherty`: module doc)
const PARTICLES: [(f64, f64, f64); 2] = [(0.83, 1.0549, 1.0184), (0.36, 1.0102, 1.0029)];

#[test]
fn auto_gives_the_inverse_flight_particles_the_solver_or_a_bound_that_holds() {
    for (target, xi_paper, xi_kd) in PARTICLES {
        let line = inverse_flight_line(target);
        let profile: flight::profile::Profile = serde_json::from_str(&line).unwrap();
        assert!(
            (profile.melted_fraction - target).abs() <= 0.005,
            "{}",
            profile.melted_fraction
        );
        let p = Particle::from_profile(&profile, None, None, "inverse flight").unwrap();
        let laws = [
            ("paper", MushyViscosity::Paper, xi_paper),
            (
                "krieger-dougherty",
                MushyViscosity::parse("krieger-dougherty").unwrap(),
                xi_kd,
            ),
        ];
        for (name, law, xi_solver) in laws {
            let phys = Physics {
                mushy_viscosity: law,
                ..Physics::default()
            };
            let regime = p.regime(&phys);
            assert!(
                (regime.mushy_fraction() - target).abs() <= 0.01 && regime.liquid_fraction == 0.0,
                "the particle's melt is mushy: {regime:?}"
            );
            for tolerance in [0.25, 0.3, 0.5] {
                let (m, why) = choose(&regime, tolerance);
                if target == 0.36 && tolerance == 0.25 {
                    assert_eq!(m, Model::Decoupled, "{target}, {name}: {why}");
                }
                if m == Model::FemThermal {
                    continue;
                }
                assert!(m.error_bound() <= tolerance, "{why}");
                let xi = impact_xi(&line, m, name);
                let error = xi / xi_solver - 1.0;
                assert!(
                    error.abs() <= m.error_bound(),
                    "{target}, {name}, tolerance {tolerance}: {} gives ξ {xi:.3} against the solver's {xi_solver}: error {:.1} % beyond its bound {:.0} % ({why})",
                    m.name(),
                    100.0 * error,
                    100.0 * m.error_bound()
                );
            }
        }
    }
}
