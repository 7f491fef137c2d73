//! Ar–H2 plasma jet and the particle's path through it.
//!
//! Gas temperature and velocity (x along the axis from the nozzle exit, r from the axis):
//!
//! ```text
//! T(x, r) = T_a + (T_c(x) − T_a) exp(−(r/b(x))²),   u(x, r) = u_c(x) exp(−(r/b(x))²)
//! T_c(x) = T_a + (T_0 − T_a) · min(1, (L_T/x)^p),   u_c(x) = U_0 · min(1, L_u/x)
//! b(x)   = b_0 + s x
//! ```
//!
//! a potential core of length L_T followed by power-law decay, and a Gaussian radial profile that
//! spreads linearly. The particle moves along the axis under drag (free-stream gas on the axis,
//! the measured-on-axis velocity that the paper used for all paths), injected at x = 0 with
//! axial speed U_p0:
//!
//! ```text
//! dU/dt = (3/4) C_D ρ_g |u − U| (u − U) / (ρ_p d),   dx/dt = U       (RK4, fixed step)
//! ```
//!
//! with C_D from [`crate::plasma::drag_coefficient`] (particle surface taken at the solidus for the
//! property correction). The heating path is parallel to the axis at the offset: the particle sees
//! T(x(t), offset) and the relative speed u(x(t), offset) − U(t). The run ends at the stand-off
//! distance, where U is the impact velocity. The free parameters (L_T, p, b_0, s, U_0, L_u) are
//! calibrated by `scripts/calibrate_jet.py`; see `data/jets/README.md`.

use crate::error::{check_range, Error, Result};
use crate::history::GasHistory;
use crate::plasma::{drag_coefficient, PlasmaTable};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Jet {
    /// Jet-core temperature at the nozzle exit T_0 (K).
    pub nozzle_temperature_K: f64,
    /// Surrounding gas T_a (K).
    pub ambient_temperature_K: f64,
    /// Thermal core length L_T (m).
    pub core_length_m: f64,
    /// Decay exponent p of the axial temperature beyond the core.
    pub decay_exponent: f64,
    /// Gaussian radius b_0 of the profiles at the nozzle (m).
    pub nozzle_radius_m: f64,
    /// Spreading rate s = db/dx.
    pub spreading_rate: f64,
    /// Gas speed on the axis at the nozzle U_0 (m/s).
    pub nozzle_velocity_m_s: f64,
    /// Velocity core length L_u (m).
    pub velocity_core_length_m: f64,
    /// Stand-off distance nozzle → substrate (m).
    pub standoff_m: f64,
    /// Axial particle speed at injection U_p0 (m/s).
    pub injection_velocity_m_s: f64,
    /// Apply the Knudsen (temperature-jump) corrections to heat transfer and drag.
    #[serde(default = "yes")]
    pub knudsen_correction: bool,
}

fn yes() -> bool {
    true
}

/// The particle's path: time, position and speed, with the gas it sees at the offset.
#[derive(Debug, Clone)]
pub struct Trajectory {
    pub history: GasHistory,
    pub x_m: Vec<f64>,
    pub particle_velocity_m_s: Vec<f64>,
    pub impact_velocity_m_s: f64,
}

/// Largest path offset accepted (m).
pub const MAX_OFFSET_M: f64 = 0.1;

const RK4_STEP_S: f64 = 1e-6;
const RECORD_EVERY: usize = 2;

impl Jet {
    pub fn from_json(text: &str, source: &str) -> Result<Jet> {
        let j: Jet = serde_json::from_str(text).map_err(|e| Error::Parse {
            source: source.into(),
            message: format!("not a jet description: {e}"),
        })?;
        j.validate(source)?;
        Ok(j)
    }

    pub fn validate(&self, source: &str) -> Result<()> {
        check_range(
            source,
            "nozzle_temperature_K",
            self.nozzle_temperature_K,
            300.0,
            15_000.0,
        )?;
        check_range(
            source,
            "ambient_temperature_K",
            self.ambient_temperature_K,
            200.0,
            3000.0,
        )?;
        check_range(source, "core_length_m", self.core_length_m, 1e-4, 1.0)?;
        check_range(source, "decay_exponent", self.decay_exponent, 0.1, 10.0)?;
        check_range(source, "nozzle_radius_m", self.nozzle_radius_m, 1e-4, 0.1)?;
        check_range(source, "spreading_rate", self.spreading_rate, 0.0, 1.0)?;
        check_range(
            source,
            "nozzle_velocity_m_s",
            self.nozzle_velocity_m_s,
            1.0,
            1e4,
        )?;
        check_range(
            source,
            "velocity_core_length_m",
            self.velocity_core_length_m,
            1e-4,
            1.0,
        )?;
        check_range(source, "standoff_m", self.standoff_m, 1e-3, 2.0)?;
        check_range(
            source,
            "injection_velocity_m_s",
            self.injection_velocity_m_s,
            0.0,
            1e3,
        )?;
        Ok(())
    }

    /// Gaussian radius b(x) (m).
    pub fn width_m(&self, x: f64) -> f64 {
        self.nozzle_radius_m + self.spreading_rate * x
    }

    /// The jet's edge for path searches (m): twice the Gaussian radius at the stand-off,
    /// 2 b(L). Since b grows with x, a path this far out sees at most e^{-4} ≈ 1.8 % of the
    /// axis's excess temperature T_c(x) − T_a everywhere along the flight. Capped at the largest
    /// accepted offset, [`MAX_OFFSET_M`].
    pub fn edge_offset_m(&self) -> f64 {
        (2.0 * self.width_m(self.standoff_m)).min(MAX_OFFSET_M)
    }

    /// Axis temperature T_c(x) (K).
    pub fn axis_temperature_K(&self, x: f64) -> f64 {
        let decay = if x <= self.core_length_m {
            1.0
        } else {
            (self.core_length_m / x).powf(self.decay_exponent)
        };
        self.ambient_temperature_K
            + (self.nozzle_temperature_K - self.ambient_temperature_K) * decay
    }

    /// Gas temperature T(x, r) (K).
    pub fn temperature_K(&self, x: f64, r: f64) -> f64 {
        let shape = (-(r / self.width_m(x)).powi(2)).exp();
        self.ambient_temperature_K
            + (self.axis_temperature_K(x) - self.ambient_temperature_K) * shape
    }

    /// Gas speed u(x, r) (m/s).
    pub fn velocity_m_s(&self, x: f64, r: f64) -> f64 {
        let axis = self.nozzle_velocity_m_s * (self.velocity_core_length_m / x.max(1e-12)).min(1.0);
        axis * (-(r / self.width_m(x)).powi(2)).exp()
    }

    /// Axial acceleration of the particle on the axis (m/s²).
    fn acceleration(
        &self,
        table: &PlasmaTable,
        x: f64,
        u_p: f64,
        diameter_m: f64,
        particle_density: f64,
        surface_k: f64,
    ) -> f64 {
        let t_gas = self.temperature_K(x, 0.0);
        let rel = self.velocity_m_s(x, 0.0) - u_p;
        let cd = drag_coefficient(table, t_gas, surface_k, rel, diameter_m);
        let rho_g = table.at(t_gas).density_kg_m3;
        0.75 * cd * rho_g * rel.abs() * rel / (particle_density * diameter_m)
    }

    /// Integrates the path to the stand-off and returns the gas history seen at `offset_m`.
    pub fn trajectory(
        &self,
        table: &PlasmaTable,
        diameter_m: f64,
        particle_density: f64,
        surface_k: f64,
        offset_m: f64,
    ) -> Result<Trajectory> {
        let mut t = 0.0;
        let mut x = 0.0;
        let mut u = self.injection_velocity_m_s;
        let (mut ts, mut tg, mut ur, mut xs, mut us) = (vec![], vec![], vec![], vec![], vec![]);
        let record = |t: f64,
                      x: f64,
                      u: f64,
                      ts: &mut Vec<f64>,
                      tg: &mut Vec<f64>,
                      ur: &mut Vec<f64>,
                      xs: &mut Vec<f64>,
                      us: &mut Vec<f64>| {
            ts.push(t);
            tg.push(self.temperature_K(x, offset_m));
            ur.push(self.velocity_m_s(x, offset_m) - u);
            xs.push(x);
            us.push(u);
        };
        record(t, x, u, &mut ts, &mut tg, &mut ur, &mut xs, &mut us);
        let acc = |x: f64, u: f64| {
            self.acceleration(table, x, u, diameter_m, particle_density, surface_k)
        };
        let mut k = 0usize;
        let max_steps = 2_000_000usize;
        while x < self.standoff_m {
            let h = RK4_STEP_S;
            let (a1, v1) = (acc(x, u), u);
            let (a2, v2) = (acc(x + 0.5 * h * v1, u + 0.5 * h * a1), u + 0.5 * h * a1);
            let (a3, v3) = (acc(x + 0.5 * h * v2, u + 0.5 * h * a2), u + 0.5 * h * a2);
            let (a4, v4) = (acc(x + h * v3, u + h * a3), u + h * a3);
            let (x_new, u_new) = (
                x + h / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4),
                u + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
            );
            k += 1;
            if x_new >= self.standoff_m {
                // end exactly at the stand-off (linear in the last step)
                let w = (self.standoff_m - x) / (x_new - x);
                t += w * h;
                u += w * (u_new - u);
                x = self.standoff_m;
                record(t, x, u, &mut ts, &mut tg, &mut ur, &mut xs, &mut us);
                break;
            }
            t += h;
            x = x_new;
            u = u_new;
            if k % RECORD_EVERY == 0 {
                record(t, x, u, &mut ts, &mut tg, &mut ur, &mut xs, &mut us);
            }
            if k > max_steps || !u.is_finite() || u <= 0.0 {
                return Err(Error::Numerics {
                    message: format!("particle of {diameter_m:e} m does not reach the stand-off (x = {x:.4} m, U = {u:.3} m/s at t = {t:.3e} s)"),
                });
            }
        }
        Ok(Trajectory {
            history: GasHistory {
                t_s: ts,
                t_gas_k: tg,
                h_w_m2k: None,
                u_rel_m_s: Some(ur),
            },
            x_m: xs,
            particle_velocity_m_s: us,
            impact_velocity_m_s: u,
        })
    }
}
