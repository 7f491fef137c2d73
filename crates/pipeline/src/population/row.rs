//! One particle of a population through both stages: its draw, flight (`flight::run::run_case`
//! at the population's flight tolerance) and, unless it arrives solid, impact
//! (`impact::io::particle::predict` at the impact tolerance), kept as one typed [`Row`] of the
//! table. A row holds no wall time, so the same particle gives the same row on any run, shard
//! or machine.

use super::emulator::{Answer, Emulator};
use super::file::Population;
use super::sample::Draw;
use flight::run::{run_case, Case, FlightModel, Gas};
use impact::io::particle::{chosen_model, predict, Particle};
use impact::io::prediction::{mean_thickness_m, Ending, SolidificationSource};
use impact::io::scene::Prepared;

/// The impact model name of a row the emulator answered.
pub const EMULATOR: &str = "emulator";
use serde::{Deserialize, Serialize};

/// Largest melted fraction (volume above the solidus) of a particle counted as solid: within
/// 1 % of its volume of none melted. A solid particle is taken to rebound (nothing spreads,
/// the impact stage does not run for it).
pub const SOLID_BELOW_MELTED_FRACTION: f64 = 0.01;
/// Least melted fraction of a particle counted as melted: within 1 % of its volume of all.
pub const MELTED_FROM_MELTED_FRACTION: f64 = 0.99;

/// The state a particle arrives in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum State {
    Solid,
    PartlyMelted,
    Melted,
    /// Flight failed (the row says why).
    Failed,
}

impl State {
    pub fn of(melted_fraction: f64) -> State {
        if melted_fraction < SOLID_BELOW_MELTED_FRACTION {
            State::Solid
        } else if melted_fraction >= MELTED_FROM_MELTED_FRACTION {
            State::Melted
        } else {
            State::PartlyMelted
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            State::Solid => "solid",
            State::PartlyMelted => "partly-melted",
            State::Melted => "melted",
            State::Failed => "failed",
        }
    }

    pub const ALL: [State; 4] = [
        State::Melted,
        State::PartlyMelted,
        State::Solid,
        State::Failed,
    ];
}

/// One particle of the table (`particles.csv`); empty fields are quantities the particle does
/// not have (a solid particle's splat, a failed stage's results).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub index: u64,
    /// The draw.
    pub diameter_m: f64,
    pub offset_m: f64,
    pub injection_velocity_m_s: f64,
    /// Flight: the model that ran, the state at impact.
    pub flight_model: Option<String>,
    pub impact_velocity_m_s: Option<f64>,
    pub melted_fraction: Option<f64>,
    pub liquid_fraction: Option<f64>,
    pub surface_temperature_K: Option<f64>,
    pub state: State,
    /// Impact: the model (`emulator`: the thermal solver interpolated over the population),
    /// its stated bound and whether its range covers the particle.
    pub impact_model: Option<String>,
    pub error_bound: Option<f64>,
    pub model_valid: Option<bool>,
    pub reynolds: Option<f64>,
    pub weber: Option<f64>,
    pub ending: Option<Ending>,
    pub xi: Option<f64>,
    pub mean_thickness_m: Option<f64>,
    pub t_es_s: Option<f64>,
    pub t_es_source: Option<SolidificationSource>,
    /// Whether the thermal solver's lamella fragmented (a splash: its ξ is round-off chaotic);
    /// empty for other models.
    pub splashed: Option<bool>,
    /// Why a stage failed.
    pub failed: Option<String>,
}

impl Row {
    /// The particle's volume (m³).
    pub fn volume_m3(&self) -> f64 {
        std::f64::consts::PI / 6.0 * self.diameter_m.powi(3)
    }

    /// Whether it leaves a splat (spread or a lamella sheet; a solid particle rebounds).
    pub fn deposited(&self) -> bool {
        matches!(self.ending, Some(Ending::Spread | Ending::LamellaSheet))
    }
}

impl Population {
    /// The flight case of a draw: the base case with its diameter, path and injection speed,
    /// under `model`.
    pub fn case_of(&self, draw: &Draw, model: FlightModel) -> Case {
        let mut jet = self.jet;
        if let Some(v) = draw.injection_velocity_m_s {
            jet.injection_velocity_m_s = v;
        }
        Case {
            diameter_m: draw.diameter_m,
            gas: Gas::Jet {
                jet,
                offset_m: draw.offset_m,
            },
            model,
            ..self.flight.clone()
        }
    }

    /// The impact settings with the thermal solver forced: the full solver the check runs.
    pub fn full_impact(&self) -> Prepared {
        self.thermal_solver(|_| {})
    }

    /// The grid's solver (`emulator`): the full one, ended at its first free sheet
    /// (`sheet = stop-at-splash`) where the population cuts free sheets off (`detach`, the
    /// default). A grid point that splashes is unusable whatever it gives after (a cell
    /// holding it is not trusted, its ξ round-off chaotic), and a splashing run is among the
    /// grid's longest (the shipped powder's 39 µm axis particle: 124-131 s of the grid's 517 s
    /// of runs, to the end of its solidification).
    pub fn grid_impact(&self) -> Prepared {
        self.thermal_solver(|s| {
            if s.sheet == "detach" {
                s.sheet = "stop-at-splash".into();
            }
        })
    }

    /// The population's impact settings with the thermal solver forced and `adjust` applied.
    fn thermal_solver(&self, adjust: impl FnOnce(&mut impact::io::scene::Settings)) -> Prepared {
        let mut settings = self.impact.settings.clone();
        settings.model = impact::physics::reduced::Model::FemThermal.name().into();
        adjust(&mut settings);
        settings
            .prepare()
            .expect("the population's settings prepared, and a forced model changes no range")
    }

    /// Particle k through both stages, under the population's settings (the emulator where
    /// it is trusted).
    pub fn row(&self, k: u64, emulator: Option<&Emulator>) -> Row {
        let draw = self.sampler.draw(k);
        self.row_at(k, &draw, self.flight.model, &self.impact, emulator)
    }

    /// A draw through both stages with the flight model `flight` and the impact settings
    /// `impact` (the check reruns a particle under the full solvers this way, the emulator
    /// runs its grid points); `k` is the row's index.
    pub fn row_at(
        &self,
        k: u64,
        draw: &Draw,
        flight: FlightModel,
        impact: &Prepared,
        emulator: Option<&Emulator>,
    ) -> Row {
        let case = self.case_of(draw, flight);
        let (diameter_m, offset_m) = (draw.diameter_m, draw.offset_m);
        let Gas::Jet { jet, .. } = &case.gas else {
            unreachable!("a population flies on its jet")
        };
        let v0 = jet.injection_velocity_m_s;
        let mut row = Row {
            index: k,
            diameter_m,
            offset_m,
            injection_velocity_m_s: v0,
            flight_model: None,
            impact_velocity_m_s: None,
            melted_fraction: None,
            liquid_fraction: None,
            surface_temperature_K: None,
            state: State::Failed,
            impact_model: None,
            error_bound: None,
            model_valid: None,
            reynolds: None,
            weber: None,
            ending: None,
            xi: None,
            mean_thickness_m: None,
            t_es_s: None,
            t_es_source: None,
            splashed: None,
            failed: None,
        };
        let profile = match run_case(&case, &self.plasma, &[], serde_json::Value::Null) {
            Ok(p) => p,
            Err(e) => {
                row.failed = Some(format!("flight: {e}"));
                return row;
            }
        };
        row.flight_model = Some(profile.model.clone());
        row.impact_velocity_m_s = profile.impact_velocity_m_s;
        row.melted_fraction = Some(profile.melted_fraction);
        row.liquid_fraction = Some(profile.volume_fraction_above_liquidus);
        row.surface_temperature_K = Some(profile.surface_temperature_K);
        row.state = State::of(profile.melted_fraction);
        if row.state == State::Solid {
            return row;
        }
        let particle = match Particle::from_profile(&profile, None, None, &format!("particle {k}"))
        {
            Ok(p) => p,
            Err(e) => {
                row.failed = Some(format!("impact: {e}"));
                return row;
            }
        };
        let answer = emulator.map_or(Answer::NotCovered, |e| e.at(diameter_m, offset_m));
        // where the solver failed or splashed at a grid point of the cell, a closed form whose
        // bound covers the particle still answers it; a solver run would cost a likely failing
        // or chaotic run
        if let Answer::SolverUnusableInCell(why) = &answer {
            if chosen_model(&particle, impact).is_solver() {
                row.failed = Some(format!(
                    "impact not run: at a grid point of this particle's emulator cell {why}; no closed form's bound covers it within the tolerance, and a run here would cost a likely failing or chaotic solver run"
                ));
                return row;
            }
        }
        if let Answer::Emulated { xi, t_es_s, bound } = answer {
            let regime = particle.regime(&impact.physics(&particle));
            row.impact_model = Some(EMULATOR.into());
            row.reynolds = Some(regime.reynolds);
            row.weber = Some(regime.weber);
            row.error_bound = Some(bound);
            row.model_valid = Some(true);
            row.ending = Some(Ending::Spread);
            row.xi = Some(xi);
            row.mean_thickness_m = Some(mean_thickness_m(diameter_m, xi));
            row.t_es_s = t_es_s;
            row.t_es_source = t_es_s.map(|_| SolidificationSource::FemThermal);
            return row;
        }
        let p = predict(&particle, impact);
        row.impact_model = Some(p.model.name().into());
        row.error_bound = Some(p.error_bound);
        row.model_valid = Some(p.model_valid);
        row.reynolds = Some(p.reynolds);
        row.weber = Some(p.weber);
        row.ending = Some(p.ending);
        row.xi = p.xi;
        row.mean_thickness_m = p.mean_thickness_m;
        row.t_es_s = p.t_es_s;
        row.t_es_source = p.t_es_source;
        row.splashed = p.model.is_solver().then_some(p.splashed);
        row.failed = p.failed.map(|f| format!("impact: {f}"));
        row
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn population(impact: serde_json::Value) -> Population {
        let file = serde_json::json!({
            "schema": "splat.population/1",
            "particles": 10,
            "seed": 1,
            "flight": {},
            "size": {"sieve": [{"min_m": 3e-5, "max_m": 4e-5, "mass_fraction": 1.0}]},
            "injection": {"offset_m": {"fixed": {"offset_m": 0.0}}, "velocity_m_s": "jet"},
            "impact": impact,
        });
        Population::from_value(file, std::path::Path::new("."), "test", "test").unwrap()
    }

    /// The grid stops its runs at the first free sheet where the population cuts free sheets
    /// off (the default), and keeps a policy the file chose; the check's solver keeps the
    /// population's policy, whatever it is.
    #[test]
    fn the_grid_stops_at_a_splash_only_where_the_population_detaches() {
        let default = population(serde_json::json!({}));
        assert_eq!(default.grid_impact().settings.sheet, "stop-at-splash");
        assert_eq!(default.full_impact().settings.sheet, "detach");
        for chosen in ["stop", "continue"] {
            let p = population(serde_json::json!({ "sheet": chosen }));
            assert_eq!(p.grid_impact().settings.sheet, chosen);
            assert_eq!(p.full_impact().settings.sheet, chosen);
        }
        assert_eq!(default.grid_impact().settings.model, "fem-thermal");
    }
}
