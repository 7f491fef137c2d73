//! One particle through the impact stage: its initial state (uniform, or a `flight` profile
//! line) and the result line (schema `splat.impact-result/1`) the `impact` binary prints and
//! the pipeline keeps.

use crate::droplet::{initial_droplet, spreading};
use crate::io::output::{
    ConductingSubstrate, Details, FemDetails, Frames, ImpactFailure, ImpactLine, ImpactOutcome,
    ImpactResult, ModelReason, MushyLaw, Provenance, ReducedDetails, Source, Status,
    SubstrateReport, TwoLayer, RESULT_SCHEMA,
};
use crate::io::prediction::Prediction;
use crate::io::record::Frame;
use crate::io::scene::{Prepared, Settings};
use crate::numerics::Numerics;
use crate::physics::model::Physics;
use crate::physics::reduced::{Model, Regime};
use flight::profile::{Profile, PROFILE_SCHEMA};

/// A particle to run: diameter, velocity, temperature as a function of distance from the centre.
#[derive(Debug, Clone)]
pub struct Particle {
    pub diameter: f64,
    pub velocity: f64,
    pub radius_m: Vec<f64>,
    pub temperature_k: Vec<f64>,
    /// Where it came from (recorded in the provenance).
    pub source: Source,
    /// What it is made of: a flight profile's material, `--material`, or the paper's zirconia.
    pub material: flight::Material,
}

impl Particle {
    pub fn uniform(diameter_m: f64, velocity_m_s: f64, temperature_K: f64) -> Particle {
        Particle {
            diameter: diameter_m,
            velocity: velocity_m_s,
            radius_m: vec![0.0],
            temperature_k: vec![temperature_K],
            source: Source::Uniform {
                uniform_temperature_K: temperature_K,
            },
            material: flight::Material::zirconia(),
        }
    }

    /// The paper's partially melted particle (Section 4.3, Fig. 15): a solid core at
    /// `core_temperature_K` (below the solidus) of volume fraction 1 − a, radius
    /// (1 − a)^{1/3} d/2, under a molten shell at `shell_temperature_K`; the step between them
    /// lies on the core's surface.
    pub fn two_layer(
        diameter_m: f64,
        velocity_m_s: f64,
        shell_temperature_K: f64,
        melted_fraction: f64,
        core_temperature_K: f64,
    ) -> Particle {
        let outer = 0.5 * diameter_m;
        let core = outer * (1.0 - melted_fraction).cbrt();
        let step = 1e-9 * outer;
        let (radius_m, temperature_k) = if core <= step {
            (vec![0.0], vec![shell_temperature_K])
        } else {
            (
                vec![0.0, core, core + step, outer.max(core + 2.0 * step)],
                vec![
                    core_temperature_K,
                    core_temperature_K,
                    shell_temperature_K,
                    shell_temperature_K,
                ],
            )
        };
        Particle {
            diameter: diameter_m,
            velocity: velocity_m_s,
            radius_m,
            temperature_k,
            source: Source::TwoLayer {
                two_layer: TwoLayer {
                    shell_temperature_K,
                    melted_fraction,
                    core_temperature_K,
                },
            },
            material: flight::Material::zirconia(),
        }
    }

    /// From a flight profile; `velocity_m_s` and `diameter_m` override the profile's (the
    /// radii are scaled with the diameter). `what` names the input in errors.
    pub fn from_profile(
        p: &Profile,
        velocity_m_s: Option<f64>,
        diameter_m: Option<f64>,
        what: &str,
    ) -> Result<Particle, String> {
        if p.schema != PROFILE_SCHEMA {
            return Err(format!(
                "{what}: field `schema` = {}: accepted \"{PROFILE_SCHEMA}\"",
                p.schema
            ));
        }
        let outer = p.radius_m.last().copied().unwrap_or(0.0);
        if (outer - 0.5 * p.diameter_m).abs() > 1e-9 * p.diameter_m
            || p.radius_m.len() != p.temperature_K.len()
        {
            return Err(format!(
                "{what}: field `radius_m` must run to diameter_m/2 with one temperature per node"
            ));
        }
        // `!(w[1] > w[0])` refuses a NaN radius too
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        let not_increasing = p.radius_m.windows(2).any(|w| !(w[1] > w[0]));
        if p.radius_m.first() != Some(&0.0) || not_increasing {
            return Err(format!(
                "{what}: field `radius_m` must start at 0 and increase strictly"
            ));
        }
        if let Some((k, t)) = p
            .temperature_K
            .iter()
            .enumerate()
            .find(|(_, t)| !(t.is_finite() && **t >= 200.0 && **t <= 10000.0))
        {
            return Err(format!(
                "{what}: field `temperature_K`[{k}] = {t}: accepted a finite temperature in [200, 10000] K"
            ));
        }
        if !(p.diameter_m.is_finite() && p.diameter_m >= 1e-6 && p.diameter_m <= 1e-3) {
            return Err(format!(
                "{what}: field `diameter_m` = {}: accepted [1e-6, 1e-3] m",
                p.diameter_m
            ));
        }
        let velocity = velocity_m_s
            .or(p.impact_velocity_m_s)
            .ok_or_else(|| format!("{what}: no `impact_velocity_m_s`; give --velocity-m-s"))?;
        if !(velocity.is_finite() && (1.0..=2000.0).contains(&velocity)) {
            return Err(format!(
                "{what}: field `impact_velocity_m_s` = {velocity}: accepted [1, 2000] m/s"
            ));
        }
        // the droplet has the melt's density: flight's particle (its solid density) keeps its
        // mass, so the diameter scales by (ρ_flight/ρ_melt)^{1/3} (1 for the paper's zirconia)
        let melt = p
            .material
            .melt_or_paper()
            .map_err(|e| format!("{what}: {e}"))?;
        let mass_scale = (p.material.density_kg_m3 / melt.density_kg_m3).cbrt();
        let scale = diameter_m.map(|d| d / p.diameter_m).unwrap_or(mass_scale);
        Ok(Particle {
            diameter: p.diameter_m * scale,
            velocity,
            radius_m: p.radius_m.iter().map(|r| r * scale).collect(),
            temperature_k: p.temperature_K.clone(),
            source: Source::Profile {
                profile: what.into(),
                melted_fraction: p.melted_fraction,
                diameter_in_flight_m: p.diameter_m,
            },
            material: p.material,
        })
    }

    /// The same particle made of `m` (a uniform or two-layer particle under `--material`).
    pub fn with_material(self, m: flight::Material) -> Particle {
        Particle {
            material: m,
            ..self
        }
    }

    /// Refuses a `--material` (named `given_name`) that contradicts the particle's own (a
    /// flight profile's), naming both.
    pub fn check_material(
        &self,
        given: &flight::Material,
        given_name: &str,
        what: &str,
    ) -> Result<(), String> {
        if *given == self.material {
            return Ok(());
        }
        Err(format!(
            "{what}: field `material`: the profile's material ({}) is not --material {given_name} ({}); give the material to flight, or leave --material out",
            self.material.summary(),
            given.summary()
        ))
    }

    /// The volume average of g(T) over the sphere, by the midpoint rule over 4000 shells.
    fn volume_average(&self, g: impl Fn(f64) -> f64) -> f64 {
        const SHELLS: usize = 4000;
        let outer = 0.5 * self.diameter;
        (0..SHELLS)
            .map(|k| {
                let (a, b) = (k as f64 / SHELLS as f64, (k + 1) as f64 / SHELLS as f64);
                (b * b * b - a * a * a) * g(self.temperature_at(0.5 * (a + b) * outer))
            })
            .sum()
    }

    /// Volume-averaged temperature (K).
    pub fn mean_temperature_K(&self) -> f64 {
        self.volume_average(|t| t)
    }

    /// Volume fraction of the sphere at or above `t_k` (K).
    pub fn volume_fraction_at_or_above(&self, t_k: f64) -> f64 {
        self.volume_average(|t| if t >= t_k { 1.0 } else { 0.0 })
    }

    /// The numbers the model choice, the result line and the charts look at
    /// (`crate::physics::reduced::Regime`), once per run: Re with the viscosity at the
    /// volume-mean temperature of the material at or above the solidus, the melt's bulk (the
    /// surface temperature when nothing is melted).
    pub fn regime(&self, phys: &crate::physics::model::Physics) -> crate::physics::reduced::Regime {
        let melted = self.volume_fraction_at_or_above(phys.solidus_K);
        let t_melt = if melted > 0.0 {
            self.volume_average(|t| if t >= phys.solidus_K { t } else { 0.0 }) / melted
        } else {
            self.temperature_at(0.5 * self.diameter)
        };
        let mu = phys.viscosity_Pa_s(t_melt);
        crate::physics::reduced::Regime {
            reynolds: crate::physics::model::reynolds(
                phys.density_kg_m3,
                self.velocity,
                self.diameter,
                mu,
            ),
            viscosity_Pa_s: mu,
            viscosity_temperature_K: t_melt,
            weber: crate::physics::model::weber(
                phys.density_kg_m3,
                self.velocity,
                self.diameter,
                phys.surface_tension_N_m,
            ),
            melted_fraction: melted,
            liquid_fraction: self.volume_fraction_at_or_above(phys.liquidus_K),
        }
    }

    /// The freezing inputs of the energy-balance model: the melt at the surface temperature.
    pub fn freezing(
        &self,
        phys: &crate::physics::model::Physics,
    ) -> crate::physics::reduced::Freezing {
        crate::physics::reduced::Freezing {
            diameter_m: self.diameter,
            velocity_m_s: self.velocity,
            melt_temperature_K: self.temperature_at(0.5 * self.diameter),
            material: phys.material(),
            alpha_c_W_m2K: phys.alpha_c_W_m2K,
            substrate_temperature_K: phys.substrate_temperature_K,
        }
    }

    /// The droplet of this particle on the initial mesh of `num` (the sphere resting on the
    /// substrate, moving down at its velocity, its temperature profile on the nodes).
    pub fn droplet(
        &self,
        phys: &Physics,
        num: &Numerics,
    ) -> Result<crate::droplet::Droplet, String> {
        initial_droplet(
            self.diameter,
            self.velocity,
            &|r, z| self.temperature_at(r.hypot(z)),
            &phys.material(),
            num,
        )
    }

    /// The finite-element run of this particle alone (no model choice, no result line):
    /// isothermal at its surface temperature, or thermal; `frames` as for `solver::run`. The
    /// one builder of the tests, benchmarks and studies; a failure is its message (the last
    /// good state is `solver::run`'s to give).
    pub fn solve(
        &self,
        phys: &Physics,
        num: &Numerics,
        isothermal: bool,
        frames: usize,
    ) -> Result<crate::run::outcome::Outcome, String> {
        let d = self
            .droplet(phys, num)
            .map_err(|e| format!("initial mesh failed: {e}"))?;
        let t0 = isothermal.then(|| self.temperature_at(0.5 * self.diameter));
        crate::run::solver::run(d, self.diameter, phys, num, t0, frames).map_err(|f| f.message)
    }

    /// Temperature (K) at distance `rho` (m) from the centre, linear between profile nodes.
    pub fn temperature_at(&self, rho: f64) -> f64 {
        let r = &self.radius_m;
        let t = &self.temperature_k;
        if r.len() == 1 {
            return t[0];
        }
        let x = rho.clamp(r[0], *r.last().unwrap());
        let i = r.partition_point(|v| *v <= x).clamp(1, r.len() - 1);
        let w = (x - r[i - 1]) / (r[i] - r[i - 1]);
        t[i - 1] + w * (t[i] - t[i - 1])
    }
}

/// What the settings make of a particle (here, not in `scene`, so that the settings do not
/// depend on the particle).
impl Prepared {
    /// The particle of a run without profile input: uniform, or two-layer when
    /// `melted_fraction` is given (None: the run reads flight profiles), of the `material`.
    pub fn particle(&self) -> Option<Particle> {
        let s = &self.settings;
        let t0 = s.uniform_temperature_K?;
        let (d, v) = (
            s.diameter_m.unwrap_or(20e-6),
            s.velocity_m_s.unwrap_or(180.0),
        );
        let p = match (s.melted_fraction, s.core_temperature_K) {
            (Some(a), Some(t_core)) => Particle::two_layer(d, v, t0, a, t_core),
            _ => Particle::uniform(d, v, t0),
        };
        Some(p.with_material(self.material))
    }

    /// The physics of a run on particle `p`: its material's melt (viscosity law, solid
    /// viscosity, density, and the surface tension at its mean initial temperature) unless a
    /// key sets one, and the other keys.
    pub fn physics(&self, p: &Particle) -> Physics {
        let (s, m) = (&self.settings, p.material);
        let melt = m
            .melt_or_paper()
            .expect("checked when the particle was made");
        Physics {
            wall: s.friction,
            density_kg_m3: melt.density_kg_m3,
            viscosity_A_mPa_s: s.viscosity_A_mPa_s.unwrap_or(melt.viscosity_A_mPa_s),
            viscosity_B_K: melt.viscosity_B_K,
            solidus_K: m.solidus_K,
            liquidus_K: m.liquidus_K,
            solid_viscosity_Pa_s: s.solid_viscosity_Pa_s.unwrap_or(melt.solid_viscosity_Pa_s),
            mushy_viscosity: self.mushy_viscosity,
            surface_tension_N_m: s
                .surface_tension_N_m
                .unwrap_or_else(|| melt.surface_tension_at(p.mean_temperature_K())),
            thermal: m,
            alpha_c_W_m2K: s.alpha_c_W_m2K,
            substrate_temperature_K: s.substrate_temperature_K,
            gas_temperature_K: s.gas_temperature_K,
            substrate: self.substrate,
            ..Physics::default()
        }
    }
}

/// Runs one particle with these settings; returns its result line and, for a numerical
/// failure, the diagnostic (the line then holds the failure, the last good state and the
/// frames before it).
pub fn simulate(
    p: &Particle,
    settings: &Prepared,
    command: &[String],
) -> (ImpactLine, Option<String>) {
    simulate_with_progress(p, settings, command, &|_| {})
}

/// `simulate`, telling `progress` where a finite-element run stands after every step: the
/// model choice, then the chosen model's run, then its line.
pub fn simulate_with_progress(
    p: &Particle,
    prepared: &Prepared,
    command: &[String],
    progress: &dyn Fn(&crate::run::outcome::Progress),
) -> (ImpactLine, Option<String>) {
    let (line, failed, _) = run(p, prepared, command, progress);
    (line, failed)
}

/// One particle's compact row ([`Prediction`]): the model choice, the run, and the numbers a
/// table of many particles keeps, from the same path as `simulate` (no I/O).
pub fn predict(p: &Particle, prepared: &Prepared) -> Prediction {
    let (line, failed, lines) = run(p, prepared, &[], &|_| {});
    Prediction::of(&line, failed, &lines.model, &p.freezing(&lines.phys))
}

/// The model `predict` would run for the particle under the settings (forced, or `auto`'s
/// choice), without running it.
pub fn chosen_model(p: &Particle, prepared: &Prepared) -> Model {
    model_choice(&p.regime(&prepared.physics(p)), prepared).name
}

/// The model choice and the chosen model's run: the line, the diagnostic of a failure, and
/// what the line was built from.
fn run<'a>(
    p: &'a Particle,
    prepared: &'a Prepared,
    command: &'a [String],
    progress: &dyn Fn(&crate::run::outcome::Progress),
) -> (ImpactLine, Option<String>, Lines<'a>) {
    let phys = prepared.physics(p);
    let regime = p.regime(&phys);
    let lines = Lines {
        p,
        settings: &prepared.settings,
        command,
        phys,
        model: model_choice(&regime, prepared),
        start: std::time::Instant::now(),
    };
    let (line, failed) = match lines.model.name {
        Model::FemIsothermal | Model::FemThermal => {
            lines.finite_element(&prepared.numerics, progress)
        }
        Model::Madejski | Model::EnergyBalance | Model::Fit | Model::Decoupled => {
            (lines.closed_form(), None)
        }
    };
    (line, failed, lines)
}

/// The model of a run: forced by `--isothermal` or `--model`, else the cheapest within the
/// tolerance (`reduced::choose`); with whether its stated range covers the particle.
fn model_choice(regime: &Regime, prepared: &Prepared) -> ModelReason {
    let (chosen, reason) = if prepared.settings.isothermal {
        (Model::FemIsothermal, "--isothermal".to_string())
    } else {
        match prepared.model {
            Some(m) => (m, format!("--model {}", m.name())),
            None => crate::physics::reduced::choose(regime, prepared.settings.tolerance),
        }
    };
    let (valid, range) = regime.covers(chosen);
    let reason = if valid {
        reason
    } else {
        format!("{reason}; OUTSIDE its stated range ({range}): the result is not to be trusted")
    };
    ModelReason {
        name: chosen,
        reason,
        valid,
        error_bound: chosen.error_bound(),
        regime: *regime,
    }
}

/// What every line of one particle's run shares (the particle, the settings and physics, the
/// model choice, the start time), and the lines each model's run makes of it.
struct Lines<'a> {
    p: &'a Particle,
    settings: &'a Settings,
    command: &'a [String],
    phys: Physics,
    model: ModelReason,
    start: std::time::Instant,
}

impl Lines<'_> {
    /// The provenance: with the settings and physics used (a result), or without (a failure).
    fn provenance(&self, used: bool, numerics: Option<&Numerics>) -> Provenance {
        Provenance {
            program: "impact".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            command: self.command.to_vec(),
            input: self.p.source.clone(),
            settings: used.then(|| self.settings.clone()),
            physics: used.then_some(self.phys),
            numerics: numerics.copied(),
        }
    }

    /// What every model reports; `details`, `xi`, the melted fraction and the status are its
    /// own.
    fn result(
        &self,
        details: Details,
        xi: Option<f64>,
        melted: Option<f64>,
        status: Status,
        numerics: Option<&Numerics>,
    ) -> ImpactResult {
        ImpactResult {
            schema: RESULT_SCHEMA.into(),
            status,
            model: self.model.name,
            model_reason: self.model.clone(),
            xi,
            diameter_m: self.p.diameter,
            velocity_m_s: self.p.velocity,
            reynolds: self.model.regime.reynolds,
            melted_fraction_initial: melted,
            mushy_viscosity: MushyLaw::of(self.phys.mushy_viscosity),
            wall_s: self.start.elapsed().as_secs_f64(),
            provenance: self.provenance(true, numerics),
            reference: self.settings.reference.clone(),
            details,
        }
    }

    /// The failure of a run: why, and where it stopped (the last good time and ξ).
    fn failure(&self, why: String, last_good: Option<&crate::droplet::Droplet>) -> ImpactFailure {
        ImpactFailure {
            schema: RESULT_SCHEMA.into(),
            failed: why,
            last_good_t_s: last_good.map(|d| d.t),
            xi_at_failure: last_good.map(|d| spreading(d, self.p.diameter).0),
            provenance: self.provenance(false, None),
            reference: self.settings.reference.clone(),
        }
    }

    /// A closed-form model's line: ξ from the regime (the energy balance also from the freezing
    /// inputs), no frames.
    fn closed_form(&self) -> ImpactLine {
        let regime = &self.model.regime;
        let balance = (self.model.name == Model::EnergyBalance).then(|| {
            crate::physics::reduced::energy_balance_xi(regime, &self.p.freezing(&self.phys))
        });
        let xi = match self.model.name {
            Model::Madejski => crate::physics::reduced::madejski_xi(regime.reynolds, regime.weber),
            Model::EnergyBalance => balance.expect("computed for this model").xi,
            Model::Fit => crate::physics::reduced::fit_xi(regime.reynolds),
            _ => {
                crate::physics::model::decoupled_xi(
                    regime.reynolds,
                    regime.melted_fraction,
                    crate::physics::model::PAPER_M,
                )
                .xi
            }
        };
        let details = Details::Reduced(ReducedDetails {
            weber: regime.weber,
            energy_balance: balance,
        });
        let r = self.result(
            details,
            Some(xi),
            Some(regime.melted_fraction),
            Status::Spread,
            None,
        );
        ImpactLine {
            outcome: ImpactOutcome::Spread(Box::new(r)),
            frames: Frames::Absent,
            last_good_state: None,
        }
    }

    /// The finite-element run's line (isothermal at the surface temperature, or thermal), or
    /// its failure with the diagnostic, the last good state and the frames before it.
    fn finite_element(
        &self,
        num: &Numerics,
        progress: &dyn Fn(&crate::run::outcome::Progress),
    ) -> (ImpactLine, Option<String>) {
        let (p, phys) = (self.p, &self.phys);
        let drop = match p.droplet(phys, num) {
            Ok(d) => d,
            Err(e) => {
                let why = format!("initial mesh failed: {e}");
                let line = ImpactLine {
                    outcome: ImpactOutcome::Failed(self.failure(why.clone(), None)),
                    frames: Frames::Absent,
                    last_good_state: None,
                };
                return (line, Some(why));
            }
        };
        let isothermal =
            (self.model.name == Model::FemIsothermal).then(|| p.temperature_at(0.5 * p.diameter));
        let initial_elements = drop.mesh.tri.len();
        let frames = |list: &[crate::droplet::Droplet]| {
            if self.settings.frames > 0 {
                Frames::List(
                    list.iter()
                        .map(|d| Frame::of(d, phys, isothermal))
                        .collect(),
                )
            } else {
                Frames::NotAsked
            }
        };
        let run = crate::run::solver::run_with_progress(
            drop,
            p.diameter,
            phys,
            num,
            isothermal,
            self.settings.frames,
            progress,
        );
        match run {
            Ok(o) => {
                let clock = std::time::Instant::now();
                let frames = frames(&o.frames);
                let mut details = self.fem_details(&o, initial_elements);
                let times = &mut details.stats.phase_wall_s;
                let line_s = clock.elapsed().as_secs_f64();
                times.output_s += line_s;
                *times = times.close(times.total_s + line_s);
                // a run stopped by the sheet criterion has not finished spreading: no ξ
                let status = if o.stopped_by_sheet {
                    Status::LamellaSheet
                } else {
                    Status::Spread
                };
                let r = self.result(
                    Details::FiniteElement(Box::new(details)),
                    (!o.stopped_by_sheet).then_some(o.xi),
                    o.solidification
                        .as_ref()
                        .map(|s| 1.0 - s.initial_solid_fraction),
                    status,
                    Some(num),
                );
                let line = ImpactLine {
                    outcome: ImpactOutcome::Spread(Box::new(r)),
                    frames,
                    last_good_state: None,
                };
                (line, None)
            }
            Err(f) => {
                let why = format!(
                    "numerical failure: {} (last good state at t = {:.4e} s)",
                    f.message, f.last_good.t
                );
                let line = ImpactLine {
                    outcome: ImpactOutcome::Failed(
                        self.failure(f.message.clone(), Some(&f.last_good)),
                    ),
                    frames: frames(&f.frames),
                    last_good_state: Some(Frame::of(&f.last_good, phys, isothermal)),
                };
                (line, Some(why))
            }
        }
    }

    /// The finite-element details of a run that ended: the splat's measures (none when a sheet
    /// stopped spreading), the substrate's ledger, the solidification times, the run's stats.
    fn fem_details(&self, o: &crate::run::outcome::Outcome, initial_elements: usize) -> FemDetails {
        let spread = |v: f64| (!o.stopped_by_sheet).then_some(v);
        let substrate = SubstrateReport {
            model: self.settings.substrate.clone(),
            conducting: o.droplet.substrate.as_ref().map(|s| ConductingSubstrate {
                material: s.material,
                received_J: s.received_J,
                content_J: s.excess_enthalpy_J(),
                lost_through_bottom_J: s.lost_bottom_J,
            }),
        };
        let s = o.solidification.as_ref();
        FemDetails {
            xi_contact: spread(o.xi_contact),
            xi_bulk: spread(o.xi_bulk),
            t_spread_s: spread(o.t_spread_s),
            xi_history: at_most_200(&o.xi_history, false),
            decoupled_model: s.map(|s| {
                crate::physics::model::decoupled_xi(
                    self.model.regime.reynolds,
                    1.0 - s.initial_solid_fraction,
                    crate::physics::model::PAPER_M,
                )
            }),
            substrate,
            surface_temperature_history: s
                .map(|s| at_most_200(&s.surface_temperature_history, true)),
            unmelted_core: crate::remesh::shape::core_shape(&o.droplet),
            fragmentation: crate::remesh::shape::fragmentation(o.stats.sheet.as_ref()),
            t_solid_start_s: s.and_then(|s| s.t_solid_start_s),
            t_first_node_solid_s: s.and_then(|s| s.t_first_node_solid_s),
            t_solid_end_s: s.and_then(|s| s.t_solid_end_s),
            solidification_unfinished: s.and_then(|s| s.unfinished.clone()),
            heat_only_steps: s.map(|s| s.heat_only_steps),
            elements: o.droplet.mesh.tri.len(),
            initial_elements,
            frames_spacing: (self.settings.frames > 0)
                .then(|| crate::run::frames::SPACING.to_string()),
            stats: o.stats.clone(),
        }
    }
}

/// Every k-th point of a history, k chosen for at most ~200 points; with `keep_last`, the
/// last point always.
fn at_most_200(h: &[[f64; 2]], keep_last: bool) -> Vec<[f64; 2]> {
    let mut v: Vec<[f64; 2]> = h.iter().step_by((h.len() / 200).max(1)).copied().collect();
    if keep_last {
        if let Some(last) = h.last().filter(|l| v.last() != Some(l)) {
            v.push(*last);
        }
    }
    v
}
