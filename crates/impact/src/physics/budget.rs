//! The ledgers of a run: where the initial kinetic and surface energy went (`EnergyBudget`) and
//! where the heat of a thermal run went (`HeatBudget`).

use serde::{Deserialize, Serialize};

/// Energy budget (J): where the initial kinetic and surface energy went.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyBudget {
    pub initial_kinetic_J: f64,
    pub initial_surface_J: f64,
    pub kinetic_J: f64,
    pub surface_J: f64,
    /// Viscous dissipation, including the volumetric penalty part.
    pub dissipated_J: f64,
    pub friction_J: f64,
    /// Work of the contact penalty (normal).
    pub contact_J: f64,
    /// Dissipation of the time scheme itself, the inertia's work less the change of kinetic
    /// energy (backward Euler: ½|V^{n+1} − V^n|²_M per step; `crate::run::flow_scheme`).
    pub numerical_J: f64,
    /// Kinetic energy lost (positive) or gained in the field transfers of remeshing.
    pub remesh_J: f64,
    /// Kinetic and surface energy of the sheets cut off (`SheetAction::Detach`).
    pub splashed_J: f64,
}

impl EnergyBudget {
    /// Initial energy minus everything accounted for, relative to the initial kinetic energy.
    pub fn closure_rel_error(&self) -> f64 {
        let start = self.initial_kinetic_J + self.initial_surface_J;
        let end = self.kinetic_J
            + self.surface_J
            + self.dissipated_J
            + self.friction_J
            + self.contact_J
            + self.numerical_J
            + self.remesh_J
            + self.splashed_J;
        (start - end).abs() / self.initial_kinetic_J.max(f64::MIN_POSITIVE)
    }
}

/// Heat-budget closure (`HeatBudget::closure_rel_error`, relative to the heat out) above which
/// a run's result line warns. The heat step conserves energy exactly on the conserved nodal
/// masses (to the Newton tolerance) and every other change of the enthalpy is booked (remesh
/// transfers, sheets cut off), so a run that closes measures round-off: 1e-14 to 4e-13 over
/// the Table III n = 1 scene, zirconia and alumina, pure or mushy, from a uniform temperature or
/// a flight profile. 1e-6 sits six orders above that, clear of round-off growing with a longer
/// run, and six below the losses a bookkeeping error makes (issue 26: a pure material's latent
/// heat dropped each step left 0.82; a remesh term booked with the wrong sign, 1e-3).
pub const HEAT_CLOSURE_WARNING_REL: f64 = 1e-6;

/// Heat budget of a thermal run (J).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct HeatBudget {
    pub initial_enthalpy_J: f64,
    pub enthalpy_J: f64,
    pub to_substrate_J: f64,
    pub radiated_J: f64,
    pub dissipation_J: f64,
    /// Enthalpy change made by the remesh transfers.
    pub remesh_J: f64,
    /// Enthalpy of the sheets cut off.
    pub splashed_J: f64,
}

impl HeatBudget {
    /// |initial + dissipation − final − out − remesh − splashed| over the heat out.
    pub fn closure_rel_error(&self) -> f64 {
        let out = self.to_substrate_J + self.radiated_J;
        (self.initial_enthalpy_J + self.dissipation_J
            - self.enthalpy_J
            - out
            - self.remesh_J
            - self.splashed_J)
            .abs()
            / out.abs().max(f64::MIN_POSITIVE)
    }

    /// The result line's warning when the budget does not close to `HEAT_CLOSURE_WARNING_REL`
    /// (or its closure is not a number); None when it does.
    pub fn closure_warning(&self) -> Option<String> {
        let e = self.closure_rel_error();
        (e.is_nan() || e > HEAT_CLOSURE_WARNING_REL).then(|| {
            format!(
                "heat budget does not close: {e:.2e} of the heat out (accepted {HEAT_CLOSURE_WARNING_REL:.0e}) is unaccounted for (initial {:.4e} J + dissipation {:.4e} J against final {:.4e} J + out {:.4e} J + remesh {:.4e} J + splashed {:.4e} J): solidification times and the final state are not to be trusted",
                self.initial_enthalpy_J,
                self.dissipation_J,
                self.enthalpy_J,
                self.to_substrate_J + self.radiated_J,
                self.remesh_J,
                self.splashed_J
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A budget whose fluxes account for the enthalpy lost (to 1e-12 of the heat out) has no
    /// warning; one with 1e-3 of the heat out missing (a remesh term with the wrong sign), or
    /// with a non-finite entry, has one naming the closure. At the threshold: 2e-6 warns, 5e-7
    /// does not.
    #[test]
    fn closure_warning_fires_only_for_a_budget_that_does_not_close() {
        let closed = HeatBudget {
            initial_enthalpy_J: 5.0e-5,
            enthalpy_J: 2.9e-5,
            to_substrate_J: 2.0e-5,
            radiated_J: 8.0e-7,
            dissipation_J: 2.0e-7,
            remesh_J: 4.0e-7,
            splashed_J: 0.0,
        };
        assert!(
            closed.closure_rel_error() < 1e-12,
            "{}",
            closed.closure_rel_error()
        );
        assert_eq!(closed.closure_warning(), None);
        let out = closed.to_substrate_J + closed.radiated_J;
        for (missing, warns) in [(1e-3, true), (2e-6, true), (5e-7, false), (-2e-6, true)] {
            let b = HeatBudget {
                enthalpy_J: closed.enthalpy_J - missing * out,
                ..closed
            };
            let w = b.closure_warning();
            assert_eq!(w.is_some(), warns, "{missing}: {w:?}");
            if let Some(w) = w {
                assert!(w.contains("heat budget does not close"), "{w}");
                assert!(w.contains(&format!("{:.2e}", missing.abs())), "{w}");
            }
        }
        let broken = HeatBudget {
            radiated_J: f64::NAN,
            ..closed
        };
        assert!(broken.closure_warning().is_some());
    }
}
