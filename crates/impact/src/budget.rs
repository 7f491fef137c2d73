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
    /// Dissipation of backward Euler itself, ½|V^{n+1} − V^n|²_M per step.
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
}
