//! # The semi-discrete heat balance as an operator that time schemes call
//!
//! ```text
//! C dX/dt = F(X, t)                 X: nodal unknowns (H or T), C: diagonal capacity held over a step
//! stage solve:  C (Z − Z*) = γτ F(Z, t)   for Z, by the operator's own Newton iteration
//! ```
//!
//! After MFEM's `TimeDependentOperator::ImplicitSolve`: a time scheme ([`crate::time_scheme`]) only
//! forms Z* from earlier stages and asks the operator to solve; the operator owns its Jacobian,
//! its nonlinearity (T(H), the surface flux) and the measure of errors in kelvin. Two operators
//! implement it: the spherical finite volumes ([`crate::conduction::SphereConduction`]) and the
//! one-node lumped particle ([`crate::lumped::LumpedParticle`]).

use crate::surface::SurfaceFlux;

/// Heat flowing into the particle through its surface at one state (W, whole particle;
/// positive into it). The heat budget books `τ Σ_j b_j` of these over the stages, the same
/// weights that advance X, so it closes to the stage solves' residual.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SurfaceHeat {
    pub convection_W: f64,
    pub radiation_W: f64,
    pub evaporation_W: f64,
    /// Sum of the above, or for a prescribed surface temperature the heat conducted inwards.
    pub total_W: f64,
}

impl SurfaceHeat {
    /// The heat of surface fluxes `flux` (W/m²) through `area_m2` (the whole particle's).
    pub fn of_flux(flux: &SurfaceFlux, area_m2: f64) -> SurfaceHeat {
        SurfaceHeat {
            convection_W: area_m2 * flux.convection,
            radiation_W: area_m2 * flux.radiation,
            evaporation_W: area_m2 * flux.evaporation,
            total_W: area_m2 * flux.total(),
        }
    }
}

/// One implicit stage: solve `C (Z − Z*) = γτ F(Z, t)`.
#[derive(Debug, Clone, Copy)]
pub struct Stage<'a> {
    pub time_s: f64,
    /// γτ (s).
    pub gamma_tau_s: f64,
    pub capacity: &'a [f64],
    pub z_star: &'a [f64],
}

/// Why a stage solve gave up (the scheme then cuts the step).
#[derive(Debug, Clone)]
pub struct StageFailure {
    pub iterations: usize,
    pub reason: String,
}

/// The semi-discrete problem `C dX/dt = F(X, t)`.
pub trait ImplicitOperator {
    /// Number of unknowns.
    fn size(&self) -> usize;

    /// The capacity C (diagonal) of a step that starts at `x`.
    fn capacity(&self, x: &[f64], capacity: &mut [f64]);

    /// F(X, t) into `rate` (W/sr per node), and the surface heat at that state.
    fn rate(&mut self, time_s: f64, x: &[f64], rate: &mut [f64]) -> SurfaceHeat;

    /// Solves the stage from the guess in `z`; on success `z` is the solution, `rate` is F(z, t),
    /// and the surface heat and the iterations are returned.
    fn solve_stage(
        &mut self,
        stage: Stage<'_>,
        z: &mut [f64],
        rate: &mut [f64],
    ) -> Result<(SurfaceHeat, usize), StageFailure>;

    /// Replaces the error estimate `e` by `(C − γτ J)⁻¹ C e` with the Jacobian J of the last
    /// solve (Hosea & Shampine's filter: it keeps the estimate of stiff components bounded as
    /// γτ J grows).
    fn filter_error(&mut self, gamma_tau_s: f64, capacity: &[f64], e: &mut [f64]);

    /// The size of an error `e` of X in kelvin (max over the free nodes).
    fn error_K(&self, e: &[f64]) -> f64;

    /// A short description of the state `x` for diagnostics (e.g. surface and centre temperature).
    fn describe(&self, x: &[f64]) -> String;
}
