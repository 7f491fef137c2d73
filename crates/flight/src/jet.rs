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
//! dU/dt = (3/4) C_D ρ_g |u − U| (u − U) / (ρ_p d),   dx/dt = U
//! ```
//!
//! integrated by the Dormand–Prince 5(4) pair with step control ([`PATH_TOLERANCE`] per step,
//! relative to the stand-off for x and to the speed for U); the history is sampled every
//! [`RECORD_INTERVAL_S`] from the cubic Hermite interpolant of each step (x with slope U, U with
//! slope dU/dt), so its resolution does not depend on the integrator's steps.
//!
//! with C_D from [`crate::plasma::drag_coefficient`] (particle surface taken at the solidus for the
//! property correction). The heating path is parallel to the axis at the offset: the particle sees
//! T(x(t), offset) and the relative speed u(x(t), offset) − U(t). The run ends at the stand-off
//! distance, where U is the impact velocity. The free parameters (L_T, p, b_0, s, U_0, L_u) are
//! calibrated by `scripts/calibrate_jet.py`; see `data/jets/README.md`.

use crate::error::{check_range, Error, Result};
use crate::history::GasHistory;
use crate::plasma::{drag_coefficient_of, GasProperties, PlasmaTable};
use serde::{Deserialize, Serialize};

/// The jet shipped as the default (13,000 K nozzle temperature).
pub const DEFAULT_JET: &str = include_str!("../../../data/jets/ar-h2-13000K.json");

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

/// The particle's motion along the axis, sampled every [`RECORD_INTERVAL_S`] and at impact: it
/// does not depend on the path offset (the drag is the axis gas's), so particles of one size
/// share it and only the gas recorded along it ([`Jet::trajectory_on`]) differs.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisPath {
    pub t_s: Vec<f64>,
    pub x_m: Vec<f64>,
    pub particle_velocity_m_s: Vec<f64>,
    pub impact_velocity_m_s: f64,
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

/// Error allowed per step of the path integration, relative (x to the stand-off, U to its
/// size): the impact time and speed agree with a 0.1 µs fixed-step RK4 to 1.1e-6 relative on
/// the 150 mm path of the shipped jet (2.3e-7 on the earlier 75 mm one; `jet::tests`). At 1e-9 (0.38 ms a path against
/// 0.16 ms) the melted fractions of the paper's particles move by 2e-7; at 1e-7 the speed is
/// off by 5e-6 for no further gain. The kinks of the gas profiles at the core lengths cost
/// rejections; ending steps on them was tried and made the estimate less reliable.
pub const PATH_TOLERANCE: f64 = 1e-8;
/// Spacing of the recorded gas history (s).
pub const RECORD_INTERVAL_S: f64 = 2e-6;
const FIRST_PATH_STEP_S: f64 = 1e-7;
const MAX_PATH_STEPS: usize = 100_000;

/// Dormand–Prince 5(4) tableau (nodes, stages, fifth-order weights, error weights b5 − b4).
mod dopri {

    pub const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
        ],
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
        ],
    ];
    pub const E: [f64; 7] = [
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ];
}

/// Cubic Hermite interpolation on [0, h] of a value with slopes: at fraction `s` of the step.
fn hermite(y0: f64, d0: f64, y1: f64, d1: f64, h: f64, s: f64) -> f64 {
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * y0
        + (s3 - 2.0 * s2 + s) * h * d0
        + (-2.0 * s3 + 3.0 * s2) * y1
        + (s3 - s2) * h * d1
}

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
    /// `surface` is the gas at the particle's surface temperature.
    fn acceleration(
        &self,
        table: &PlasmaTable,
        x: f64,
        u_p: f64,
        diameter_m: f64,
        particle_density: f64,
        surface: &GasProperties,
    ) -> f64 {
        let t_gas = self.temperature_K(x, 0.0);
        let rel = self.velocity_m_s(x, 0.0) - u_p;
        let free = table.at(t_gas);
        let cd = drag_coefficient_of(&free, surface, rel, diameter_m);
        0.75 * cd * free.density_kg_m3 * rel.abs() * rel / (particle_density * diameter_m)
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
        let path = self.axis_path(table, diameter_m, particle_density, surface_k)?;
        Ok(self.trajectory_on(&path, offset_m))
    }

    /// The gas history a particle moving along `path` sees at `offset_m` (the numbers
    /// [`Jet::trajectory`] gives).
    pub fn trajectory_on(&self, path: &AxisPath, offset_m: f64) -> Trajectory {
        let (xs, us) = (&path.x_m, &path.particle_velocity_m_s);
        Trajectory {
            history: GasHistory {
                t_s: path.t_s.clone(),
                t_gas_k: xs
                    .iter()
                    .map(|&x| self.temperature_K(x, offset_m))
                    .collect(),
                h_w_m2k: None,
                u_rel_m_s: Some(
                    xs.iter()
                        .zip(us)
                        .map(|(&x, &u)| self.velocity_m_s(x, offset_m) - u)
                        .collect(),
                ),
            },
            x_m: xs.clone(),
            particle_velocity_m_s: us.clone(),
            impact_velocity_m_s: path.impact_velocity_m_s,
        }
    }

    /// Integrates the particle's axial motion to the stand-off ([`AxisPath`]).
    pub fn axis_path(
        &self,
        table: &PlasmaTable,
        diameter_m: f64,
        particle_density: f64,
        surface_k: f64,
    ) -> Result<AxisPath> {
        let (mut ts, mut xs, mut us) = (vec![], vec![], vec![]);
        let mut record = |t: f64, x: f64, u: f64| {
            ts.push(t);
            xs.push(x);
            us.push(u);
        };
        let surface = table.at(surface_k);
        let acc =
            |x: f64, u: f64| self.acceleration(table, x, u, diameter_m, particle_density, &surface);
        let (mut t, mut x, mut u) = (0.0, 0.0, self.injection_velocity_m_s);
        let mut a = acc(x, u);
        record(t, x, u);
        let mut next_record = RECORD_INTERVAL_S;
        let mut h = FIRST_PATH_STEP_S;
        let (mut kx, mut ku) = ([0.0; 7], [0.0; 7]);
        for _ in 0..MAX_PATH_STEPS {
            // one Dormand–Prince step; stage 0 is the last stage of the previous step (FSAL)
            kx[0] = u;
            ku[0] = a;
            for i in 1..7 {
                let (mut sx, mut su) = (0.0, 0.0);
                for j in 0..i {
                    sx += dopri::A[i][j] * kx[j];
                    su += dopri::A[i][j] * ku[j];
                }
                let (xi, ui) = (x + h * sx, u + h * su);
                kx[i] = ui;
                ku[i] = acc(xi, ui);
            }
            let (x_new, u_new) = (
                x + h * (0..6).map(|j| dopri::A[6][j] * kx[j]).sum::<f64>(),
                u + h * (0..6).map(|j| dopri::A[6][j] * ku[j]).sum::<f64>(),
            );
            let ex = h * (0..7).map(|j| dopri::E[j] * kx[j]).sum::<f64>() / self.standoff_m;
            let eu = h * (0..7).map(|j| dopri::E[j] * ku[j]).sum::<f64>() / (u.abs() + 1.0);
            let err = ex.abs().max(eu.abs()) / PATH_TOLERANCE;
            if !err.is_finite() || !u_new.is_finite() {
                break;
            }
            if err > 1.0 {
                h *= (0.9 * err.powf(-0.2)).max(0.2);
                continue;
            }
            let a_new = ku[6];
            let at = |s: f64| {
                (
                    hermite(x, u, x_new, u_new, h, s),
                    hermite(u, a, u_new, a_new, h, s),
                )
            };
            if x_new >= self.standoff_m {
                // the stand-off crossing within the step, by bisection on the interpolant
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if at(mid).0 < self.standoff_m {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let t_hit = t + hi * h;
                while next_record < t_hit {
                    let (xr, ur_) = at((next_record - t) / h);
                    record(next_record, xr, ur_);
                    next_record += RECORD_INTERVAL_S;
                }
                let (_, u_hit) = at(hi);
                record(t_hit, self.standoff_m, u_hit);
                t = t_hit;
                u = u_hit;
                x = self.standoff_m;
                break;
            }
            while next_record < t + h {
                let (xr, ur_) = at((next_record - t) / h);
                record(next_record, xr, ur_);
                next_record += RECORD_INTERVAL_S;
            }
            t += h;
            x = x_new;
            u = u_new;
            a = a_new;
            if u <= 0.0 {
                break;
            }
            h *= (0.9 * err.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
        }
        if x < self.standoff_m {
            return Err(Error::Numerics {
                message: format!("particle of {diameter_m:e} m does not reach the stand-off (x = {x:.4} m, U = {u:.3} m/s at t = {t:.3e} s)"),
            });
        }
        Ok(AxisPath {
            t_s: ts,
            x_m: xs,
            particle_velocity_m_s: us,
            impact_velocity_m_s: u,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The path by fixed-step RK4 at 0.1 µs (the pre-adaptive integrator's scheme, 10× finer):
    /// (time at the stand-off, impact speed).
    fn rk4_reference(jet: &Jet, table: &PlasmaTable, d: f64, rho: f64, ts: f64) -> (f64, f64) {
        let surface = table.at(ts);
        let acc = |x: f64, u: f64| jet.acceleration(table, x, u, d, rho, &surface);
        let (mut t, mut x, mut u, h) = (0.0, 0.0, jet.injection_velocity_m_s, 1e-7);
        loop {
            let (a1, v1) = (acc(x, u), u);
            let (a2, v2) = (acc(x + 0.5 * h * v1, u + 0.5 * h * a1), u + 0.5 * h * a1);
            let (a3, v3) = (acc(x + 0.5 * h * v2, u + 0.5 * h * a2), u + 0.5 * h * a2);
            let (a4, v4) = (acc(x + h * v3, u + h * a3), u + h * a3);
            let x_new = x + h / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
            let u_new = u + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
            if x_new >= jet.standoff_m {
                let w = (jet.standoff_m - x) / (x_new - x);
                return (t + w * h, u + w * (u_new - u));
            }
            (t, x, u) = (t + h, x_new, u_new);
        }
    }

    #[test]
    fn adaptive_path_matches_fine_fixed_step_rk4() {
        let jet = Jet::from_json(DEFAULT_JET, "jet").unwrap();
        let table = PlasmaTable::ar_h2();
        for d in [20e-6, 40e-6, 80e-6] {
            let tr = jet.trajectory(&table, d, 5550.0, 2880.0, 0.0035).unwrap();
            let (t_ref, u_ref) = rk4_reference(&jet, &table, d, 5550.0, 2880.0);
            // RK4's own error at 0.1 µs (its linear last step included) is ~1e-9 relative;
            // measured 1.09e-6 at most (20 µm, the speed, on the 150 mm path of the jet
            // calibrated with Table II's substrate gas: twice the old path's length; at
            // PATH_TOLERANCE 1e-9 it falls below 1e-6, so it is the adaptive path's error).
            // 2e-6 of 180 m/s is 0.4 mm/s, and the melted fractions move by 2e-7 between
            // path tolerances 1e-8 and 1e-9
            let dt = (tr.history.end_s() - t_ref).abs() / t_ref;
            let du = (tr.impact_velocity_m_s - u_ref).abs() / u_ref;
            assert!(dt < 2e-6 && du < 2e-6, "d {d}: time {dt:e}, speed {du:e}");
            // the history is sampled at the record interval, the last point at impact
            let n = tr.history.t_s.len();
            for w in tr.history.t_s[..n - 1].windows(2) {
                assert!((w[1] - w[0] - RECORD_INTERVAL_S).abs() < 1e-12);
            }
            assert_eq!(*tr.x_m.last().unwrap(), jet.standoff_m);
        }
    }

    /// Source: Stokes drag on a sphere, C_D → 24/Re for Re → 0 (the Re ≪ 1 limit of the
    /// module's Schiller–Naumann law): in a uniform gas of constant speed u_g the particle
    /// relaxes as u_g − U(t) = (u_g − U_0) e^{−t/τ}, τ = ρ_p d²/(18 μ) (e.g. Clift, Grace &
    /// Weber, "Bubbles, Drops and Particles", 1978, ch. 3), here divided by the module's
    /// Knudsen factor (1 + (2−a)/a · γ/(1+γ) · 4 Kn/Pr)^−0.45 (constant: uniform gas at the
    /// surface temperature, so the Lee–Pfender property factor is exactly 1). With the
    /// Schiller–Naumann term, y = (u_g − U)/(u_g − U_0) obeys dy/dt = −(y/τ)(1 + ε y^0.687),
    /// ε = 0.15 Re_0^0.687, a Bernoulli equation: y = ((1 + ε) e^{0.687 t/τ} − ε)^{−1/0.687},
    /// which is e^{−t/τ} to within ε/0.687 for all t.
    /// Setup: the 300 K gas (both cores 1 m long, T_0 = T_a = 300 K) at u_g = 1 m/s, a 10 µm
    /// zirconia particle (ρ_p = 5550 kg/m³) injected at 0.999 m/s, flown 8.5 mm (~6 τ).
    /// Hand values (table row at 300 K: ρ = 1.2375 kg/m³, μ = 2.2053e-5 Pa s, Pr = 0.41419):
    ///   τ_Stokes = 5550 · (1e-5)² / (18 · 2.2053e-5) = 1.398147e-3 s
    ///   Kn = 7.8054e-3, Knudsen factor (1 + J)^−0.45 = 0.970381 (γ = 11/7), τ = 1.440823e-3 s
    ///   Re_0 = 1.2375 · 1e-3 · 1e-5 / 2.2053e-5 = 5.6115e-4,  ε/0.687 = 1.28e-3
    /// Tolerances: the acceleration at injection is (u_g − U_0)/τ · (1 + ε) to 1e-12
    /// (round-off). Along the path (compared up to 5 τ) u_g − U follows the Bernoulli solution
    /// to 1e-7 m/s: the integrator holds each step's error to 1e-8 (|U| + 1) = 2e-8 m/s, and
    /// the accumulated error was measured at most 5.3e-8 m/s (near t = τ/2); it follows the
    /// Stokes exponential to ε/0.687 plus that. A τ off by 1 % is off by 3.7e-6 m/s at t = τ
    /// and fails both.
    #[test]
    fn stokes_drag_relaxes_exponentially_with_tau_rho_d2_over_18_mu() {
        let jet = Jet {
            nozzle_temperature_K: 300.0,
            ambient_temperature_K: 300.0,
            core_length_m: 1.0,
            decay_exponent: 1.0,
            nozzle_radius_m: 0.01,
            spreading_rate: 0.0,
            nozzle_velocity_m_s: 1.0,
            velocity_core_length_m: 1.0,
            standoff_m: 8.5e-3,
            injection_velocity_m_s: 0.999,
            knudsen_correction: true,
        };
        jet.validate("stokes jet").unwrap();
        let table = PlasmaTable::ar_h2();
        let (d, rho_p) = (10e-6, 5550.0);
        let gas = table.at(300.0);
        let (rho, mu) = (gas.density_kg_m3, gas.viscosity_Pa_s);
        let pr = mu * gas.cp_J_kgK / gas.conductivity_W_mK;
        let kn = mu * (std::f64::consts::PI / (2.0 * rho * 101_325.0)).sqrt() / d;
        let knudsen_factor = (1.0 + (2.0 - 0.8) / 0.8 * (11.0 / 18.0) * 4.0 * kn / pr).powf(-0.45);
        let tau_stokes = rho_p * d * d / (18.0 * mu);
        assert!(
            (tau_stokes - 1.398_147e-3).abs() < 1e-6 * tau_stokes,
            "{tau_stokes}"
        );
        let tau = tau_stokes / knudsen_factor;
        assert!((tau - 1.440_823e-3).abs() < 1e-6 * tau, "{tau}");

        // the drag at injection: Stokes times the Schiller–Naumann factor
        let du0 = 1.0 - 0.999;
        let re0 = rho * du0 * d / mu;
        let eps = 0.15 * re0.powf(0.687);
        let a0 = jet.acceleration(&table, 0.0, 1.0 - du0, d, rho_p, &table.at(300.0));
        let a0_hand = du0 / tau * (1.0 + eps);
        assert!((a0 - a0_hand).abs() < 1e-12 * a0_hand, "{a0} vs {a0_hand}");

        // the relaxation along the path
        let tr = jet.trajectory(&table, d, rho_p, 300.0, 0.0).unwrap();
        assert!(eps / 0.687 < 1.5e-3, "Re_0 = {re0}: not the Stokes regime");
        let mut compared = 0;
        for (&t, &u) in tr.history.t_s.iter().zip(&tr.particle_velocity_m_s) {
            if t > 5.0 * tau {
                break;
            }
            let lag = 1.0 - u;
            let bernoulli = du0 * ((1.0 + eps) * (0.687 * t / tau).exp() - eps).powf(-1.0 / 0.687);
            assert!(
                (lag - bernoulli).abs() < 1e-7,
                "t = {t:e} s: u_g − U = {lag:e}, Schiller–Naumann {bernoulli:e}"
            );
            let stokes = du0 * (-t / tau).exp();
            assert!(
                (lag - stokes).abs() < eps / 0.687 * stokes + 1e-7,
                "t = {t:e} s: u_g − U = {lag:e}, Stokes {stokes:e}"
            );
            compared += 1;
        }
        assert!(compared > 3000, "{compared} samples");
    }
}
