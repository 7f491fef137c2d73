//! Heat flux through the particle surface (W/m², positive into the particle).
//!
//! ```text
//! q_s = q_conv + q_rad + q_evap
//! q_conv = h (T_g − T_s)                                  (h given by the history), or
//!        = f_Kn (Nu/d) (S(T_g) − S(T_s))                  (plasma correlation, see `plasma`)
//! q_rad  = −ε σ_SB (T_s⁴ − T_amb⁴)
//! q_evap = −k_v δ ln(1 + exp((T_s − T_b)/δ))             (evaporation sink, caps T_s near T_b)
//! ```
//!
//! The evaporation sink is a smooth stiff penalty (k_v = 1e8 W/m²K, δ = 2 K): it holds the surface
//! within a few kelvin of the boiling point T_b for any plasma flux; the heat it removes, divided
//! by the latent heat of vaporisation, is the mass lost. The film factor f_Kn Nu depends on T_s
//! through the film temperature (T_g + T_s)/2; the flux is a function of (t, T_s) alone, so a time
//! scheme sees one right-hand side, and its derivative includes the film factor's (a forward
//! difference over [`FILM_DERIVATIVE_STEP_K`], the tables being piecewise linear).

use crate::history::GasHistory;
use crate::plasma::{heat_transfer_factor, PlasmaTable};

/// Stefan–Boltzmann constant (W/m²K⁴).
pub const SIGMA_SB: f64 = 5.670_374_419e-8;
const EVAPORATION_STIFFNESS_W_M2K: f64 = 1e8;
const EVAPORATION_WIDTH_K: f64 = 2.0;
/// Step of the forward difference of the film factor in T_s (K): far below the plasma table's
/// spacing, far above round-off of T_s.
pub const FILM_DERIVATIVE_STEP_K: f64 = 1e-3;

/// How the gas transfers heat by convection.
#[derive(Debug, Clone)]
pub enum Convection {
    /// h from the history's `h_W_m2K` column (or a constant).
    Coefficient,
    /// Kirchhoff-potential Ranz–Marshall correlation with the plasma table.
    Plasma { table: PlasmaTable, knudsen: bool },
}

/// The surface condition of the conduction problem.
#[derive(Debug, Clone)]
pub enum SurfaceCondition {
    /// Convection, radiation and evaporation to the gas of a history.
    Flux(SurfaceModel),
    /// A prescribed surface temperature (K), for verification.
    Temperature(f64),
}

#[derive(Debug, Clone)]
pub struct SurfaceModel {
    pub history: GasHistory,
    pub convection: Convection,
    pub emissivity: f64,
    pub ambient_K: f64,
    pub boiling_K: f64,
    pub diameter_m: f64,
}

/// Flux terms at one surface temperature, and the derivative of their sum.
#[derive(Debug, Clone, Copy, Default)]
pub struct SurfaceFlux {
    pub convection: f64,
    pub radiation: f64,
    pub evaporation: f64,
    /// d(q_conv + q_rad + q_evap)/dT_s (W/m²K).
    pub derivative: f64,
}

impl SurfaceFlux {
    pub fn total(&self) -> f64 {
        self.convection + self.radiation + self.evaporation
    }
}

impl SurfaceModel {
    /// All terms at time `t`, surface temperature `ts`.
    pub fn flux(&self, t: f64, ts: f64) -> SurfaceFlux {
        let gas = self.history.at(t);
        let (convection, dconv) = self.convective_flux(gas.t_gas_k, gas.h_w_m2k, gas.u_rel_m_s, ts);
        let (radiation, drad) = radiative_flux(self.emissivity, ts, self.ambient_K);
        let (evaporation, devap) = evaporation_sink(ts, self.boiling_K);
        SurfaceFlux {
            convection,
            radiation,
            evaporation,
            derivative: dconv + drad + devap,
        }
    }

    /// Convective flux and its derivative in T_s.
    pub fn convective_flux(&self, t_gas: f64, h: Option<f64>, u_rel: f64, ts: f64) -> (f64, f64) {
        match (&self.convection, h) {
            (Convection::Coefficient, h) | (Convection::Plasma { .. }, h @ Some(_)) => {
                let h = h.unwrap_or(0.0);
                (h * (t_gas - ts), -h)
            }
            (Convection::Plasma { table, knudsen }, None) => {
                let factor = |ts: f64| {
                    heat_transfer_factor(table, t_gas, ts, u_rel, self.diameter_m, *knudsen)
                        / self.diameter_m
                };
                let f = factor(ts);
                let df = (factor(ts + FILM_DERIVATIVE_STEP_K) - f) / FILM_DERIVATIVE_STEP_K;
                let potential = table.kirchhoff(t_gas) - table.kirchhoff(ts);
                (f * potential, df * potential - f * table.conductivity(ts))
            }
        }
    }
}

/// Grey-body radiation exchange with surroundings at `ambient_k`.
pub fn radiative_flux(emissivity: f64, ts: f64, ambient_k: f64) -> (f64, f64) {
    (
        -emissivity * SIGMA_SB * (ts.powi(4) - ambient_k.powi(4)),
        -4.0 * emissivity * SIGMA_SB * ts.powi(3),
    )
}

/// Below this many widths under the boiling point the sink is taken as zero: its flux there,
/// k_v δ e^{−40} ≈ 8e-10 W/m², is 1e-17 of the plasma's.
const EVAPORATION_CUTOFF_WIDTHS: f64 = 40.0;

/// Smooth evaporation sink above the boiling temperature.
pub fn evaporation_sink(ts: f64, boiling_k: f64) -> (f64, f64) {
    let x = (ts - boiling_k) / EVAPORATION_WIDTH_K;
    if x < -EVAPORATION_CUTOFF_WIDTHS {
        return (0.0, 0.0);
    }
    let softplus = if x > 30.0 { x } else { x.exp().ln_1p() };
    let logistic = 1.0 / (1.0 + (-x).exp());
    (
        -EVAPORATION_STIFFNESS_W_M2K * EVAPORATION_WIDTH_K * softplus,
        -EVAPORATION_STIFFNESS_W_M2K * logistic,
    )
}
