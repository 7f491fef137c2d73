//! # Latent-heat laws: what the nodal unknown is and what its capacity is
//!
//! The semi-discrete balance of node i is `C_i dX_i/dt = F_i(T(X), t)` (see [`crate::conduction`]),
//! and the law decides X, T(X) and the capacity C held over one step:
//!
//! ```text
//! Enthalpy:           X = H,  T = T(H) (piecewise linear, kinks at H(T_S), H(T_L)),  C_i = ρ V_i
//! ApparentCapacity:   X = T,  T = X,                          C_i = ρ V_i c*(T_i^n)   (eq. (27))
//!                     c* = c + q_L/(T_L − T_S) inside the mushy band, c outside
//! ```
//!
//! - `Enthalpy` (default) takes latent heat up exactly, for any mushy width including zero (a pure
//!   material); its Newton update stops just past a kink of T(H), so Newton sees each branch's
//!   slope ([`Material::kink_limited_enthalpy`]).
//! - `ApparentCapacity` is the paper's eq. (27), (30)-(32), with c* of the start of the step: a
//!   node that jumps over the mushy band within one step skips its latent heat (or, entering it,
//!   overshoots it). Kept to chart that failure; it refuses a pure material (c* is undefined).
//!   Evaluating c* at the iterate instead oscillates between c and c* for a node at the band's
//!   edge and does not converge at fixed steps (measured with an earlier version).

use crate::error::{Error, Result};
use crate::material::Material;
use serde::{Deserialize, Serialize};

/// Latent-heat treatment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    Enthalpy,
    ApparentCapacity,
}

impl Method {
    /// The apparent capacity needs a mushy band of non-zero width.
    pub fn check_material(self, material: &Material, source: &str) -> Result<()> {
        if self == Method::ApparentCapacity && material.mushy_width_K() <= 0.0 {
            return Err(Error::field(
                source,
                "liquidus_K",
                material.liquidus_K,
                format!(
                    "above solidus_K = {} for --method apparent-capacity (c* = c + q_L/(T_L − T_S) is undefined for a pure material; use --method enthalpy)",
                    material.solidus_K
                ),
            ));
        }
        Ok(())
    }

    pub fn name(self) -> &'static str {
        match self {
            Method::Enthalpy => "enthalpy",
            Method::ApparentCapacity => "apparent-capacity",
        }
    }

    /// The unknown X of a node at temperature `t_K`.
    pub fn unknown_of_temperature(self, m: &Material, t_K: f64) -> f64 {
        match self {
            Method::Enthalpy => m.enthalpy_J_kg(t_K),
            Method::ApparentCapacity => t_K,
        }
    }

    /// The unknown X of a node of enthalpy `h_J_kg`.
    pub fn unknown_of_enthalpy(self, m: &Material, h_J_kg: f64) -> f64 {
        match self {
            Method::Enthalpy => h_J_kg,
            Method::ApparentCapacity => m.temperature_of_enthalpy(h_J_kg).0,
        }
    }

    /// T(X) (K) and dT/dX.
    pub fn temperature(self, m: &Material, x: f64) -> (f64, f64) {
        match self {
            Method::Enthalpy => m.temperature_of_enthalpy(x),
            Method::ApparentCapacity => (x, 1.0),
        }
    }

    /// The enthalpy (J/kg) of a node whose unknown is `x`.
    pub fn enthalpy(self, m: &Material, x: f64) -> f64 {
        match self {
            Method::Enthalpy => x,
            Method::ApparentCapacity => m.enthalpy_J_kg(x),
        }
    }

    /// Capacity per unit volume for a step that starts at temperature `t_start_K`: ρ
    /// (enthalpy, J/(m³ · J/kg)) or ρ c*(T^n) (apparent capacity, J/(m³ K)).
    pub fn capacity_per_volume(self, m: &Material, t_start_K: f64) -> f64 {
        match self {
            Method::Enthalpy => m.density_kg_m3,
            Method::ApparentCapacity => m.density_kg_m3 * m.apparent_heat_capacity(t_start_K),
        }
    }

    /// Kelvin per unit of X of sensible heat: 1/c (enthalpy) or 1 (temperature). Residuals and
    /// error estimates are measured in kelvin with it.
    pub fn kelvin_per_unit(self, m: &Material) -> f64 {
        match self {
            Method::Enthalpy => 1.0 / m.specific_heat_J_kgK,
            Method::ApparentCapacity => 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknowns_round_trip_through_temperature_and_enthalpy() {
        let m = Material::zirconia();
        for method in [Method::Enthalpy, Method::ApparentCapacity] {
            for t in [
                300.0,
                m.solidus_K - 1.0,
                0.5 * (m.solidus_K + m.liquidus_K),
                4000.0,
            ] {
                let x = method.unknown_of_temperature(&m, t);
                assert!(
                    (method.temperature(&m, x).0 - t).abs() < 1e-9 * t,
                    "{method:?} {t}"
                );
                let h = method.enthalpy(&m, x);
                assert!((method.unknown_of_enthalpy(&m, h) - x).abs() < 1e-9 * x.abs());
            }
        }
    }
}
