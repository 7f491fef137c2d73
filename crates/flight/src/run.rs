//! One particle case from its inputs to its profile: the gas it meets (a history, or a jet
//! path), the model `auto` picks, the run, and the profile line. Scene files and the command
//! line's overrides are read into cases by [`crate::scene`].

use crate::error::{check_range, Error, Result};
use crate::history::GasHistory;
use crate::jet::{AxisPath, Jet};
use crate::material::Material;
use crate::plasma::PlasmaTable;
use crate::profile::{Profile, Provenance, PROFILE_SCHEMA};
use crate::solver::{Method, Problem, Settings};
use crate::surface::{Convection, SurfaceCondition, SurfaceModel};

/// Where the gas history comes from.
#[derive(Debug, Clone)]
pub enum Gas {
    History(GasHistory),
    Jet { jet: Jet, offset_m: f64 },
}

pub use crate::choice::{FlightModel, ModelReason};

/// Everything one particle run needs.
#[derive(Debug, Clone)]
pub struct Case {
    pub material: Material,
    pub diameter_m: f64,
    pub initial_temperature_K: f64,
    pub ambient_temperature_K: f64,
    pub method: Method,
    pub settings: Settings,
    pub gas: Gas,
    pub model: FlightModel,
    /// Relative error the `auto` model choice may accept.
    pub model_tolerance: f64,
    /// Inverse flight ([`crate::inverse`]): find the jet path offset at which the particle
    /// arrives with this melted fraction (the jet's `offset_m` is then ignored).
    pub target_melted_fraction: Option<f64>,
}

impl Case {
    /// The paper's reference particle (Table I) in the given gas.
    pub fn reference(gas: Gas) -> Case {
        Case {
            material: Material::zirconia(),
            diameter_m: 40e-6,
            initial_temperature_K: 300.0,
            ambient_temperature_K: 300.0,
            method: Method::Enthalpy,
            settings: Settings::default(),
            gas,
            model: FlightModel::Auto,
            model_tolerance: 0.01,
            target_melted_fraction: None,
        }
    }

    pub fn validate(&self, source: &str) -> Result<()> {
        self.material.validate(source)?;
        check_range(source, "diameter_m", self.diameter_m, 1e-7, 1e-2)?;
        check_range(
            source,
            "initial_temperature_K",
            self.initial_temperature_K,
            crate::error::MIN_TEMPERATURE_K,
            self.material.boiling_K,
        )?;
        check_range(
            source,
            "ambient_temperature_K",
            self.ambient_temperature_K,
            crate::error::MIN_TEMPERATURE_K,
            crate::error::MAX_GAS_TEMPERATURE_K,
        )?;
        self.settings.validate(source)?;
        check_range(source, "model_tolerance", self.model_tolerance, 0.0, 1.0)?;
        self.method.check_material(&self.material, source)?;
        if let Gas::Jet { jet, offset_m } = &self.gas {
            jet.validate(source)?;
            check_range(source, "offset_m", *offset_m, 0.0, crate::jet::MAX_OFFSET_M)?;
        }
        if let Some(a) = self.target_melted_fraction {
            check_range(source, "target_melted_fraction", a, 0.0, 1.0)?;
            if !matches!(self.gas, Gas::Jet { .. }) {
                return Err(Error::field(
                    source,
                    "target_melted_fraction",
                    a,
                    "only with a jet (the search moves the path's offset), not with a history",
                ));
            }
        }
        Ok(())
    }
}

/// The profile of a particle of `diameter_m` (the reference case otherwise: zirconia from 300 K,
/// `Case::reference`) flown through the shipped 13,000 K jet `offset_m` off its axis: the
/// flight particles of the tests and studies.
pub fn shipped_jet_profile(diameter_m: f64, offset_m: f64) -> Result<Profile> {
    let jet = Jet::from_json(crate::jet::DEFAULT_JET, "data/jets/ar-h2-13000K.json")?;
    let case = Case {
        diameter_m,
        ..Case::reference(Gas::Jet { jet, offset_m })
    };
    run_case(&case, &PlasmaTable::ar_h2(), &[], serde_json::Value::Null)
}

/// Runs one case; `inputs` is recorded as provenance. With a target melted fraction, the path
/// offset is searched first ([`crate::inverse`]) and the profile at the offset found returned.
pub fn run_case(
    case: &Case,
    table: &PlasmaTable,
    command: &[String],
    inputs: serde_json::Value,
) -> Result<Profile> {
    run_case_on(case, table, command, inputs, None).map(|(p, _)| p)
}

/// [`run_case`], and the gas history the particle saw: on a jet, the one along its path (the
/// searched path of an inverse flight), so a chart of it needs no second integration.
pub fn run_case_recording(
    case: &Case,
    table: &PlasmaTable,
    command: &[String],
    inputs: serde_json::Value,
) -> Result<(Profile, GasHistory)> {
    run_case_on(case, table, command, inputs, None)
}

/// Runs several cases on all cores, in order; particles of one size, material and jet share
/// their axis path ([`crate::jet::AxisPath`]: the offset changes only the gas recorded along it),
/// so a sweep over offsets integrates each size's drag once. Each result is
/// [`run_case`]'s for that case, bit for bit.
pub fn run_cases(
    cases: &[Case],
    inputs: &[serde_json::Value],
    table: &PlasmaTable,
    command: &[String],
) -> Vec<Result<Profile>> {
    use rayon::prelude::*;
    // the distinct paths of the valid jet cases (an invalid case reports itself below)
    let keys: Vec<PathKey> = cases
        .iter()
        .filter(|c| c.validate("input").is_ok())
        .filter_map(PathKey::of)
        .fold(Vec::new(), |mut unique, k| {
            if !unique.contains(&k) {
                unique.push(k);
            }
            unique
        });
    let paths: Vec<Option<AxisPath>> = keys.par_iter().map(|k| k.path(table).ok()).collect();
    cases
        .par_iter()
        .enumerate()
        .map(|(i, c)| {
            let path = PathKey::of(c)
                .and_then(|k| keys.iter().position(|u| *u == k))
                .and_then(|j| paths[j].as_ref());
            let input = inputs.get(i).cloned().unwrap_or(serde_json::Value::Null);
            run_case_on(c, table, command, input, path).map(|(p, _)| p)
        })
        .collect()
}

/// What a jet particle's axis path depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PathKey {
    jet: Jet,
    diameter_m: f64,
    density_kg_m3: f64,
    solidus_K: f64,
}

impl PathKey {
    fn of(case: &Case) -> Option<PathKey> {
        match &case.gas {
            Gas::Jet { jet, .. } => Some(PathKey {
                jet: *jet,
                diameter_m: case.diameter_m,
                density_kg_m3: case.material.density_kg_m3,
                solidus_K: case.material.solidus_K,
            }),
            Gas::History(_) => None,
        }
    }

    fn path(&self, table: &PlasmaTable) -> Result<AxisPath> {
        self.jet
            .axis_path(table, self.diameter_m, self.density_kg_m3, self.solidus_K)
    }
}

/// [`run_case`] with the case's axis path given (`None`: integrated here when needed; the
/// offset search of an inverse flight integrates it once for all its runs).
fn run_case_on(
    case: &Case,
    table: &PlasmaTable,
    command: &[String],
    inputs: serde_json::Value,
    path: Option<&AxisPath>,
) -> Result<(Profile, GasHistory)> {
    case.validate("input")?;
    let (Some(target), Gas::Jet { jet, .. }) = (case.target_melted_fraction, &case.gas) else {
        return run_fixed(case, table, command, inputs, path);
    };
    let own;
    let path = match path {
        Some(p) => p,
        None => {
            own = PathKey::of(case).expect("a jet case").path(table)?;
            &own
        }
    };
    let at_offset = |r: f64| {
        let mut c = case.clone();
        c.gas = Gas::Jet {
            jet: *jet,
            offset_m: r,
        };
        c.target_melted_fraction = None;
        let (p, history) = run_fixed(&c, table, command, inputs.clone(), Some(path))?;
        Ok((p.melted_fraction, (p, history)))
    };
    let tolerance = crate::inverse::MELTED_FRACTION_TOLERANCE;
    match crate::inverse::find_offset(target, tolerance, jet.edge_offset_m(), at_offset)? {
        Ok(((mut profile, history), _, search)) => {
            profile.inverse = Some(search);
            Ok((profile, history))
        }
        Err(crate::inverse::InverseFailure::Unreachable { reachable }) => Err(Error::field(
            "input",
            "target_melted_fraction",
            target,
            format!(
                "a melted fraction this jet can give the particle: [{:.4}, {:.4}] (from its edge, offset {:.4} m, to its axis), within {tolerance}",
                reachable[0], reachable[1], jet.edge_offset_m()
            ),
        )),
        Err(crate::inverse::InverseFailure::Jump { at_m, melted }) => Err(Error::Numerics {
            message: format!(
                "inverse flight: the melted fraction jumps from {:.4} to {:.4} between offsets {:.9} and {:.9} m, over the target {target} (no path gives it within {tolerance})",
                melted[0], melted[1], at_m[0], at_m[1]
            ),
        }),
        Err(crate::inverse::InverseFailure::NoConvergence { bracket_m }) => Err(Error::Numerics {
            message: format!(
                "inverse flight: no offset within {tolerance} of the target {target} after {} runs (bracket [{:.9}, {:.9}] m)",
                crate::inverse::MAX_ITERATIONS, bracket_m[0], bracket_m[1]
            ),
        }),
    }
}

/// Runs one case at its given gas (history, or jet path at its offset, on `path` when given:
/// the case's own axis path).
fn run_fixed(
    case: &Case,
    table: &PlasmaTable,
    command: &[String],
    inputs: serde_json::Value,
    path: Option<&AxisPath>,
) -> Result<(Profile, GasHistory)> {
    let m = &case.material;
    let (history, impact_velocity, knudsen) = match &case.gas {
        Gas::History(h) => (h.clone(), None, true),
        Gas::Jet { jet, offset_m } => {
            let tr = match path {
                Some(p) => jet.trajectory_on(p, *offset_m),
                None => jet.trajectory(
                    table,
                    case.diameter_m,
                    m.density_kg_m3,
                    m.solidus_K,
                    *offset_m,
                )?,
            };
            (
                tr.history,
                Some(tr.impact_velocity_m_s),
                jet.knudsen_correction,
            )
        }
    };
    let convection = if history.h_w_m2k.is_some() {
        Convection::Coefficient
    } else {
        Convection::Plasma {
            table: table.clone(),
            knudsen,
        }
    };
    let (t0, t1) = (history.start_s(), history.end_s());
    let surface = SurfaceCondition::Flux(SurfaceModel {
        history,
        convection,
        emissivity: m.emissivity,
        ambient_K: case.ambient_temperature_K,
        boiling_K: m.boiling_K,
        diameter_m: case.diameter_m,
    });
    // under `auto`, one lumped run decides; its step tolerance means what the conduction
    // solver's does, so an accepted particle needs no second, finer pass; it stops where its
    // error bound first exceeds the model tolerance (the choice is then made)
    let lumped = match (&surface, case.model) {
        (SurfaceCondition::Flux(sm), FlightModel::Lumped | FlightModel::Auto) => {
            Some(crate::lumped::run(
                m,
                0.5 * case.diameter_m,
                sm,
                &case.settings,
                case.initial_temperature_K,
                t0,
                t1,
                (case.model == FlightModel::Auto).then_some(case.model_tolerance),
            )?)
        }
        _ => None,
    };
    let use_lumped =
        crate::choice::use_lumped(case.model, lumped.as_ref(), case.model_tolerance, m);
    let model_reason = lumped
        .as_ref()
        .map(|l| crate::choice::reason(case.model, use_lumped, l, case.model_tolerance, m));
    let sol = match (use_lumped, lumped) {
        (true, Some(l)) => l.solution,
        _ => {
            let problem = Problem::new(
                m,
                0.5 * case.diameter_m,
                &surface,
                case.method,
                case.settings,
            )?;
            let initial = vec![case.initial_temperature_K; problem.grid.nodes()];
            problem.run(&initial, t0, t1)?
        }
    };
    let mass = m.density_kg_m3 * std::f64::consts::PI / 6.0 * case.diameter_m.powi(3);
    let melted_fraction = sol.melted_fraction(m);
    let above_liquidus = sol.volume_fraction_above_liquidus(m);
    let latent_fraction = sol.liquid_volume_fraction(m);
    let profile = Profile {
        schema: PROFILE_SCHEMA.into(),
        diameter_m: case.diameter_m,
        offset_m: match &case.gas {
            Gas::Jet { offset_m, .. } => Some(*offset_m),
            Gas::History(_) => None,
        },
        inverse: None,
        time_s: sol.time_s,
        impact_velocity_m_s: impact_velocity,
        radius_m: sol.grid.r.clone(),
        liquid_fraction: sol.liquid_fraction(m),
        melted_fraction,
        volume_fraction_above_liquidus: above_liquidus,
        mushy_volume_fraction: (melted_fraction - above_liquidus).max(0.0),
        liquid_volume_fraction: latent_fraction,
        latent_heat_taken_up_J: latent_fraction * mass * m.latent_heat_J_kg,
        mean_temperature_K: sol.mean_temperature_K(),
        surface_temperature_K: sol.surface_temperature_K(),
        max_surface_temperature_K: sol.max_surface_temperature_K,
        evaporated_mass_fraction: sol.evaporated_mass_kg / mass,
        energy_balance_rel_error: sol.budget.relative_error(),
        heat_budget_J: sol.budget,
        method: if use_lumped {
            "lumped-enthalpy".into()
        } else {
            case.method.name().into()
        },
        model: if use_lumped {
            "lumped".into()
        } else {
            "conduction-1d".into()
        },
        model_reason,
        material: *m,
        stats: sol.stats,
        temperature_K: sol.temperature_K,
        provenance: Provenance {
            program: "flight".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            command: command.to_vec(),
            inputs,
        },
    };
    let SurfaceCondition::Flux(SurfaceModel { history, .. }) = surface else {
        unreachable!("a flight's surface is a flux")
    };
    Ok((profile, history))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Source: the path's drag is the axis gas's (module `jet`), so the axis path of a size is
    /// the same for every offset and sharing it cannot change a result.
    /// Goal: `run_cases` (paths shared by size) gives each case's `run_case` profile bit for bit,
    /// an inverse flight among them, and an invalid case still reports its own error.
    #[test]
    fn shared_axis_paths_give_each_particles_own_profile_bit_for_bit() {
        let table = PlasmaTable::ar_h2();
        let jet = Jet::from_json(crate::jet::DEFAULT_JET, "jet").unwrap();
        let mut cases = vec![];
        for d in [20e-6, 40e-6] {
            for offset_m in [0.0, 0.004] {
                cases.push(Case {
                    diameter_m: d,
                    ..Case::reference(Gas::Jet { jet, offset_m })
                });
            }
        }
        let mut inverse = Case::reference(Gas::Jet { jet, offset_m: 0.0 });
        inverse.target_melted_fraction = Some(0.83);
        cases.push(inverse);
        let mut bad = cases[0].clone();
        bad.diameter_m = -1.0;
        cases.push(bad);
        let inputs = vec![serde_json::Value::Null; cases.len()];
        let shared = run_cases(&cases, &inputs, &table, &[]);
        for (c, s) in cases.iter().zip(&shared) {
            match (run_case(c, &table, &[], serde_json::Value::Null), s) {
                (Ok(alone), Ok(s)) => {
                    assert_eq!(alone.temperature_K, s.temperature_K, "{}", c.diameter_m);
                    assert_eq!(alone.to_json_line(), s.to_json_line());
                }
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                (a, b) => panic!("{:?} vs {:?}", a.is_ok(), b.is_ok()),
            }
        }
        assert!(shared.last().unwrap().is_err());
    }
}
