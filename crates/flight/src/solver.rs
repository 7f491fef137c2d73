//! Transient conduction with melting and solidification in a sphere: the time integrator.
//!
//! Discrete energy balance of node i (see [`crate::grid`] for `V_i`, `G`, and the fluxes `F_i`),
//! θ-scheme in time (the paper's eq. (28) with ζ = θ):
//!
//! ```text
//! ρ V_i (H_i^{n+1} − H_i^n)/τ = θ F_i(T^{n+1}, t^{n+1}) + (1 − θ) F_i(T^n, t^n)
//! ```
//!
//! Two methods close it:
//! - `Enthalpy` (default): H is the unknown, T = T(H) from the material's enthalpy law; Newton on
//!   H with the exact tridiagonal Jacobian `ρV/τ − θ ∂F/∂T · dT/dH`. An update that would carry a
//!   node across a kink of T(H) (solidus or liquidus) stops just past it, so Newton sees each
//!   branch's slope; this converges for any mushy width, including zero (pure material).
//! - `ApparentCapacity` (the paper's eq. (27), (30)-(32)): T is the unknown, the capacity matrix
//!   C holds c*(T) of the start of the step (`G^T = −C − ζτL`, eq. (32)), so a node that jumps
//!   over the mushy band within one step skips its latent heat (or, entering it, overshoots
//!   it). Kept to chart that failure; it refuses a pure material (c* is undefined there).
//!   Evaluating c* at the iterate instead oscillates between c and c* for a node at the band's
//!   edge and does not converge at all at fixed steps (measured with an earlier version).
//!
//! Both are converged until the residual, in kelvin (`|R_i| τ / (ρ V_i c)`), is below
//! `newton_tol_K`, so the energy balance (heat in through the surface = enthalpy gained) closes
//! to round-off for the enthalpy method.
//!
//! Step control: the local error of the θ-scheme is estimated from the change of the enthalpy
//! rate over the step, `e = (τ/2) max_i |Ḣ_i^{n+1} − Ḣ_i^n| / c` (kelvin; the leading term for
//! θ = 1, an upper bound for θ = ½); a step with `e > tolerance_K` is redone with a smaller τ,
//! and the next τ is `0.9 τ √(tol/e)` within [0.2 τ, 2 τ]. A failed iteration also cuts τ; below
//! `dt_min_s` the run stops with a numerical error naming the time and the state.

use crate::error::{Error, Result};
use crate::grid::SphereGrid;
use crate::material::Material;
use crate::surface::{SurfaceCondition, SurfaceFlux};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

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
}

/// Numerical settings. Defaults are chosen by the work-precision study (`flight study`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    /// Radial intervals.
    pub cells: usize,
    /// First interval / last interval (≥ 1; > 1 refines towards the surface).
    pub grading: f64,
    /// θ of the θ-scheme (1 = backward Euler, ½ = Crank–Nicolson).
    pub theta: f64,
    /// Local error per step (K).
    pub tolerance_K: f64,
    pub dt_initial_s: f64,
    pub dt_max_s: f64,
    pub dt_min_s: f64,
    /// A fixed step (no control) when set: for convergence studies.
    pub fixed_step_s: Option<f64>,
    /// Iteration residual (K).
    pub newton_tol_K: f64,
    pub max_iterations: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            cells: 40,
            grading: 3.0,
            theta: 1.0,
            tolerance_K: 2.0,
            dt_initial_s: 1e-7,
            dt_max_s: 2e-5,
            dt_min_s: 1e-12,
            fixed_step_s: None,
            newton_tol_K: 1e-9,
            max_iterations: 60,
        }
    }
}

impl Settings {
    pub fn validate(&self, source: &str) -> Result<()> {
        use crate::error::check_range;
        if !(2..=100_000).contains(&self.cells) {
            return Err(Error::field(
                source,
                "cells",
                self.cells,
                "an integer in [2, 100000]",
            ));
        }
        check_range(source, "grading", self.grading, 1.0, 1e7)?;
        check_range(source, "theta", self.theta, 0.5, 1.0)?;
        check_range(source, "tolerance_K", self.tolerance_K, 1e-9, 1e4)?;
        check_range(source, "dt_initial_s", self.dt_initial_s, 1e-15, 1.0)?;
        check_range(source, "dt_max_s", self.dt_max_s, 1e-15, 1.0)?;
        check_range(source, "dt_min_s", self.dt_min_s, 1e-18, 1.0)?;
        if let Some(dt) = self.fixed_step_s {
            check_range(source, "fixed_step_s", dt, 1e-15, 1.0)?;
        }
        check_range(source, "newton_tol_K", self.newton_tol_K, 1e-14, 1.0)?;
        if self.max_iterations < 2 {
            return Err(Error::field(
                source,
                "max_iterations",
                self.max_iterations,
                "at least 2",
            ));
        }
        Ok(())
    }
}

/// Heat exchanged through the surface over the run (J, whole particle; positive into it).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct HeatBudget {
    pub convection_J: f64,
    pub radiation_J: f64,
    pub evaporation_J: f64,
    /// Sum of the above (or, for a prescribed surface temperature, the conducted heat).
    pub surface_total_J: f64,
    /// ∫ |q_s| A dt: the scale against which the balance error is measured.
    pub surface_gross_J: f64,
    /// Σ ρ V (H_end − H_start) with H from the material's enthalpy law.
    pub enthalpy_change_J: f64,
    /// Σ ρ V |H_start|: the totals the change is the difference of; their round-off,
    /// ~1e-15 of this, is the resolution of the balance.
    #[serde(default)]
    pub enthalpy_scale_J: f64,
}

impl HeatBudget {
    /// |ΔE − Q| / max(|ΔE|, ∫|q| A dt, 1e-15 Σ ρ V |H|): relative error of the energy balance,
    /// measured against no less than the round-off of the enthalpy totals (a run so short that
    /// its heat is below that, e.g. a 1e-40 s history, balances to round-off, not to 100 %).
    pub fn relative_error(&self) -> f64 {
        let scale = self
            .enthalpy_change_J
            .abs()
            .max(self.surface_gross_J)
            .max(1e-15 * self.enthalpy_scale_J)
            .max(f64::MIN_POSITIVE);
        (self.enthalpy_change_J - self.surface_total_J).abs() / scale
    }
}

/// Counters of the integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    pub steps: usize,
    pub rejected_steps: usize,
    pub iterations: usize,
}

/// State at the end of a run.
#[derive(Debug, Clone)]
pub struct Solution {
    pub grid: SphereGrid,
    pub time_s: f64,
    pub temperature_K: Vec<f64>,
    pub enthalpy_J_kg: Vec<f64>,
    pub budget: HeatBudget,
    pub stats: Stats,
    pub max_surface_temperature_K: f64,
    /// Mass lost to evaporation (kg).
    pub evaporated_mass_kg: f64,
}

/// Initial state of a run, one value per node.
#[derive(Debug, Clone, Copy)]
pub enum Initial<'a> {
    Temperature(&'a [f64]),
    Enthalpy(&'a [f64]),
}

/// Tridiagonal Jacobian and residual of one iteration.
struct Linear {
    lower: Vec<f64>,
    diag: Vec<f64>,
    upper: Vec<f64>,
    rhs: Vec<f64>,
}

/// The conduction problem of one particle.
pub struct Problem<'a> {
    pub material: &'a Material,
    pub grid: SphereGrid,
    pub surface: &'a SurfaceCondition,
    pub method: Method,
    pub settings: Settings,
    /// Face conductances G_{i+1/2} = λ r_{i+1/2}² / (r_{i+1} − r_i) (W/(K sr)), computed once.
    conductance: Vec<f64>,
}

impl<'a> Problem<'a> {
    pub fn new(
        material: &'a Material,
        radius_m: f64,
        surface: &'a SurfaceCondition,
        method: Method,
        settings: Settings,
    ) -> Result<Problem<'a>> {
        settings.validate("settings")?;
        method.check_material(material, "material")?;
        let grid = SphereGrid::new(radius_m, settings.cells, settings.grading);
        let conductance = grid
            .face_area
            .iter()
            .zip(&grid.spacing)
            .map(|(a, h)| material.conductivity_W_mK * a / h)
            .collect();
        Ok(Problem {
            material,
            grid,
            surface,
            method,
            settings,
            conductance,
        })
    }

    /// Net heat flow into each node (W/sr) at time `t` for temperatures `temp`, the
    /// surface flux terms, and the derivative of the surface node's flow in T_N.
    fn node_flows(
        &self,
        t: f64,
        temp: &[f64],
        ts_lag: f64,
        flows: &mut [f64],
    ) -> (SurfaceFlux, f64) {
        let g = &self.grid;
        flows.iter_mut().for_each(|f| *f = 0.0);
        for (j, conductance) in self.conductance.iter().enumerate() {
            let q = conductance * (temp[j + 1] - temp[j]);
            flows[j] += q; // conduction in from the outer neighbour
            flows[j + 1] -= q; // and out of it
        }
        let n = temp.len() - 1;
        match self.surface {
            SurfaceCondition::Flux(model) => {
                let s = model.flux(t, temp[n], ts_lag);
                flows[n] += g.surface_area() * s.total(); // surface load
                (s, g.surface_area() * s.derivative)
            }
            SurfaceCondition::Temperature(_) => (SurfaceFlux::default(), 0.0),
        }
    }

    /// Assembles `J δ = −R` for the current iterate. `x` is H (enthalpy) or T (apparent
    /// capacity); returns the residual norm in kelvin.
    #[allow(clippy::too_many_arguments)]
    fn assemble(
        &self,
        tau: f64,
        x_old: &[f64],
        x: &[f64],
        temp_old: &[f64],
        dtdx: &[f64],
        flows: &[f64],
        flows_old: &[f64],
        d_surface: f64,
        lin: &mut Linear,
    ) -> f64 {
        let g = &self.grid;
        let m = self.material;
        let theta = self.settings.theta;
        let n = x.len() - 1;
        let mut norm = 0.0f64;
        for i in 0..=n {
            // capacity of node i per unit of the unknown: ρ V (enthalpy) or ρ V c*(T) (eq. (27))
            let capacity = match self.method {
                Method::Enthalpy => m.density_kg_m3 * g.volume[i],
                Method::ApparentCapacity => {
                    m.density_kg_m3 * g.volume[i] * m.apparent_heat_capacity(temp_old[i])
                }
            };
            let r = capacity * (x[i] - x_old[i]) / tau
                - theta * flows[i]
                - (1.0 - theta) * flows_old[i];
            let scale = match self.method {
                Method::Enthalpy => m.density_kg_m3 * g.volume[i] * m.specific_heat_J_kgK / tau,
                Method::ApparentCapacity => capacity / tau,
            };
            norm = norm.max(r.abs() / scale);
            lin.rhs[i] = -r;
            let g_in = if i > 0 { self.conductance[i - 1] } else { 0.0 };
            let g_out = if i < n { self.conductance[i] } else { 0.0 };
            let mut d_flow = -g_in - g_out;
            if i == n {
                d_flow += d_surface;
            }
            lin.diag[i] = capacity / tau - theta * d_flow * dtdx[i];
            lin.lower[i] = if i > 0 {
                -theta * g_in * dtdx[i - 1]
            } else {
                0.0
            };
            lin.upper[i] = if i < n {
                -theta * g_out * dtdx[i + 1]
            } else {
                0.0
            };
        }
        if let SurfaceCondition::Temperature(ts) = self.surface {
            // Dirichlet row: x_N equals its prescribed value.
            let target = match self.method {
                Method::Enthalpy => m.enthalpy_J_kg(*ts),
                Method::ApparentCapacity => *ts,
            };
            lin.rhs[n] = target - x[n];
            lin.diag[n] = 1.0;
            lin.lower[n] = 0.0;
            norm = (0..n).fold(0.0, |a, i| {
                a.max(
                    lin.rhs[i].abs()
                        / (m.density_kg_m3 * g.volume[i] * m.specific_heat_J_kgK / tau),
                )
            });
        }
        norm
    }

    /// Temperatures (and dT/dx) of the unknowns.
    fn temperatures(&self, x: &[f64], temp: &mut [f64], dtdx: &mut [f64]) {
        for i in 0..x.len() {
            match self.method {
                Method::Enthalpy => {
                    let (t, d) = self.material.temperature_of_enthalpy(x[i]);
                    temp[i] = t;
                    dtdx[i] = d;
                }
                Method::ApparentCapacity => {
                    temp[i] = x[i];
                    dtdx[i] = 1.0;
                }
            }
        }
    }

    /// Integrates from `t_start_s` to `t_end_s`, starting from node temperatures `initial_K`.
    pub fn run(&self, initial_K: &[f64], t_start_s: f64, t_end_s: f64) -> Result<Solution> {
        self.run_from(Initial::Temperature(initial_K), t_start_s, t_end_s)
    }

    /// Integrates from `t_start_s` to `t_end_s` from a temperature or an enthalpy state (the
    /// latter restarts a pure material on its melting plateau without loss).
    pub fn run_from(&self, initial: Initial<'_>, t_start_s: f64, t_end_s: f64) -> Result<Solution> {
        let m = self.material;
        let g = &self.grid;
        let s = &self.settings;
        let nn = g.nodes();
        let values = match initial {
            Initial::Temperature(v) | Initial::Enthalpy(v) => v,
        };
        if values.len() != nn {
            return Err(Error::field(
                "initial condition",
                "temperature_K",
                values.len(),
                format!("{nn} node values"),
            ));
        }
        let to_x = |t: f64| match self.method {
            Method::Enthalpy => m.enthalpy_J_kg(t),
            Method::ApparentCapacity => t,
        };
        let mut x: Vec<f64> = match (initial, self.method) {
            (Initial::Temperature(v), _) => v.iter().map(|&t| to_x(t)).collect(),
            (Initial::Enthalpy(v), Method::Enthalpy) => v.to_vec(),
            (Initial::Enthalpy(v), Method::ApparentCapacity) => {
                v.iter().map(|&h| m.temperature_of_enthalpy(h).0).collect()
            }
        };
        if let SurfaceCondition::Temperature(ts) = self.surface {
            x[nn - 1] = to_x(*ts);
        }
        let mass_weights: Vec<f64> = g
            .volume
            .iter()
            .map(|v| 4.0 * PI * m.density_kg_m3 * v)
            .collect();
        let mut temp = vec![0.0; nn];
        let mut dtdx = vec![0.0; nn];
        self.temperatures(&x, &mut temp, &mut dtdx);
        // node enthalpies (J/kg); the balance sums node differences, never differences of totals
        let node_enthalpies = |x: &[f64], temp: &[f64]| -> Vec<f64> {
            match self.method {
                Method::Enthalpy => x.to_vec(),
                Method::ApparentCapacity => temp.iter().map(|t| m.enthalpy_J_kg(*t)).collect(),
            }
        };
        let start_enthalpy = node_enthalpies(&x, &temp);
        let mut flows_old = vec![0.0; nn];
        let mut flows = vec![0.0; nn];
        let mut t = t_start_s;
        let (mut surf_old, _) = self.node_flows(t, &temp, temp[nn - 1], &mut flows_old);
        let mut budget = HeatBudget::default();
        let mut stats = Stats::default();
        let mut evaporated = 0.0;
        let mut max_ts = temp[nn - 1];
        let mut tau = s.fixed_step_s.unwrap_or(s.dt_initial_s).min(s.dt_max_s);
        let mut lin = Linear {
            lower: vec![0.0; nn],
            diag: vec![0.0; nn],
            upper: vec![0.0; nn],
            rhs: vec![0.0; nn],
        };
        let mut x_new = x.clone();
        let mut temp_new = temp.clone();
        let mut dtdx_new = dtdx.clone();
        let capacity_c = m.specific_heat_J_kgK;
        let area_total = 4.0 * PI * g.surface_area();
        let mut just_rejected = false;
        let mut rate = vec![0.0; nn];
        let eps_end = 1e-12 * (t_end_s - t_start_s).abs().max(1e-300);
        while t < t_end_s - eps_end {
            let tau_step = tau.min(t_end_s - t);
            let t_new = t + tau_step;
            let ts_lag = temp[nn - 1];
            // --- iteration (eq. (18)/(30)): Newton on H, or the paper's lagged-capacity iteration
            // predictor: the previous step's rate carried over (an initial guess only; the
            // converged state does not depend on it)
            for i in 0..nn {
                x_new[i] = x[i] + tau_step * rate[i];
            }
            let mut converged = false;
            let mut surf_new = SurfaceFlux::default();
            for _ in 0..s.max_iterations {
                self.temperatures(&x_new, &mut temp_new, &mut dtdx_new);
                let (sf, d_surface) = self.node_flows(t_new, &temp_new, ts_lag, &mut flows);
                surf_new = sf;
                let norm = self.assemble(
                    tau_step, &x, &x_new, &temp, &dtdx_new, &flows, &flows_old, d_surface, &mut lin,
                );
                stats.iterations += 1;
                if norm < s.newton_tol_K {
                    converged = true;
                    break;
                }
                if !norm.is_finite() {
                    break;
                }
                if !solve_tridiagonal(&mut lin) {
                    break;
                }
                for i in 0..nn {
                    x_new[i] = self.limited_update(x_new[i], lin.rhs[i]);
                }
            }
            if !converged {
                stats.rejected_steps += 1;
                if s.fixed_step_s.is_some() || tau_step <= s.dt_min_s {
                    return Err(Error::Numerics {
                        message: format!(
                            "{} iteration did not converge at t = {t:.6e} s with step {tau_step:.3e} s (surface {:.1} K, centre {:.1} K); last good state is t = {t:.6e} s",
                            self.method.name(), temp[nn - 1], temp[0]
                        ),
                    });
                }
                tau = (0.25 * tau_step).max(s.dt_min_s);
                just_rejected = true;
                continue;
            }
            // --- local error estimate from the change of the enthalpy rate
            let mut err = 0.0f64;
            let last_free = if matches!(self.surface, SurfaceCondition::Temperature(_)) {
                nn - 1
            } else {
                nn
            };
            for i in 0..last_free {
                let w = m.density_kg_m3 * g.volume[i] * capacity_c;
                err = err.max((flows[i] - flows_old[i]).abs() / w);
            }
            err *= 0.5 * tau_step;
            if s.fixed_step_s.is_none() && err > s.tolerance_K && tau_step > s.dt_min_s {
                stats.rejected_steps += 1;
                just_rejected = true;
                tau = (tau_step * (0.9 * (s.tolerance_K / err).sqrt()).clamp(0.2, 1.0))
                    .max(s.dt_min_s);
                continue;
            }
            // --- accept: book the surface heat of this step (the same fluxes as in the residual)
            let theta = s.theta;
            let step_heat =
                |new: f64, old: f64| area_total * tau_step * (theta * new + (1.0 - theta) * old);
            budget.convection_J += step_heat(surf_new.convection, surf_old.convection);
            budget.radiation_J += step_heat(surf_new.radiation, surf_old.radiation);
            budget.evaporation_J += step_heat(surf_new.evaporation, surf_old.evaporation);
            budget.surface_gross_J += step_heat(surf_new.total().abs(), surf_old.total().abs());
            if let SurfaceCondition::Temperature(_) = self.surface {
                // heat in through the prescribed surface = storage of the surface node minus
                // what it conducted on to the interior (so the balance checks the interior)
                let node_h = |xv: &[f64], tv: &[f64]| match self.method {
                    Method::Enthalpy => xv[nn - 1],
                    Method::ApparentCapacity => m.enthalpy_J_kg(tv[nn - 1]),
                };
                let stored_n =
                    mass_weights[nn - 1] * (node_h(&x_new, &temp_new) - node_h(&x, &temp));
                let to_interior = -4.0
                    * PI
                    * tau_step
                    * (theta * flows[nn - 1] + (1.0 - theta) * flows_old[nn - 1]);
                budget.surface_total_J += stored_n + to_interior;
                budget.surface_gross_J += (stored_n + to_interior).abs();
            }
            evaporated +=
                -step_heat(surf_new.evaporation, surf_old.evaporation) / m.vaporisation_heat_J_kg;
            for i in 0..nn {
                rate[i] = (x_new[i] - x[i]) / tau_step;
            }
            std::mem::swap(&mut x, &mut x_new);
            std::mem::swap(&mut temp, &mut temp_new);
            std::mem::swap(&mut dtdx, &mut dtdx_new);
            std::mem::swap(&mut flows, &mut flows_old);
            surf_old = surf_new;
            t = t_new;
            max_ts = max_ts.max(temp[nn - 1]);
            stats.steps += 1;
            tau = match s.fixed_step_s {
                Some(dt) => dt,
                None => {
                    // no growth right after a rejection (avoids reject/accept cycling)
                    let cap = if just_rejected { 1.0 } else { 2.0 };
                    let grow = if err > 0.0 {
                        (0.9 * (s.tolerance_K / err).sqrt()).clamp(0.2, cap)
                    } else {
                        cap
                    };
                    just_rejected = false;
                    (tau_step * grow).clamp(s.dt_min_s, s.dt_max_s)
                }
            };
            if !temp.iter().all(|v| v.is_finite()) {
                return Err(Error::Numerics {
                    message: format!("non-finite temperature at t = {t:.6e} s"),
                });
            }
        }
        if !matches!(self.surface, SurfaceCondition::Temperature(_)) {
            budget.surface_total_J =
                budget.convection_J + budget.radiation_J + budget.evaporation_J;
        }
        budget.enthalpy_change_J = node_enthalpies(&x, &temp)
            .iter()
            .zip(&start_enthalpy)
            .zip(&mass_weights)
            .map(|((e, e0), w)| w * (e - e0))
            .sum();
        budget.enthalpy_scale_J = start_enthalpy
            .iter()
            .zip(&mass_weights)
            .map(|(e0, w)| w * e0.abs())
            .sum();
        let enthalpy_J_kg = temp
            .iter()
            .zip(&x)
            .map(|(tk, xv)| match self.method {
                Method::Enthalpy => *xv,
                Method::ApparentCapacity => m.enthalpy_J_kg(*tk),
            })
            .collect();
        Ok(Solution {
            grid: g.clone(),
            time_s: t,
            temperature_K: temp,
            enthalpy_J_kg,
            budget,
            stats,
            max_surface_temperature_K: max_ts,
            evaporated_mass_kg: evaporated,
        })
    }

    /// Newton update that stops just past a kink of T(H) (solidus or liquidus enthalpy).
    fn limited_update(&self, x: f64, dx: f64) -> f64 {
        if self.method != Method::Enthalpy {
            return x + dx;
        }
        self.material.kink_limited_enthalpy(x, dx)
    }
}

/// Thomas algorithm on `lin` (solution returned in `lin.rhs`); false on a zero pivot or NaN.
fn solve_tridiagonal(lin: &mut Linear) -> bool {
    let n = lin.diag.len();
    for i in 1..n {
        let w = lin.lower[i] / lin.diag[i - 1];
        lin.diag[i] -= w * lin.upper[i - 1];
        lin.rhs[i] -= w * lin.rhs[i - 1];
    }
    lin.rhs[n - 1] /= lin.diag[n - 1];
    for i in (0..n - 1).rev() {
        lin.rhs[i] = (lin.rhs[i] - lin.upper[i] * lin.rhs[i + 1]) / lin.diag[i];
    }
    lin.rhs.iter().all(|v| v.is_finite())
}

impl Solution {
    /// Liquid fraction at each node.
    pub fn liquid_fraction(&self, m: &Material) -> Vec<f64> {
        self.enthalpy_J_kg
            .iter()
            .map(|h| m.liquid_fraction_of_enthalpy(*h))
            .collect()
    }

    /// The paper's "melted" fraction: volume above the solidus (piecewise-linear T(r)).
    pub fn melted_fraction(&self, m: &Material) -> f64 {
        self.grid
            .volume_fraction_above(&self.temperature_K, m.solidus_K)
    }

    /// Volume fraction above the liquidus: fully liquid (piecewise-linear T(r); 0 for a pure
    /// material, whose melt sits at T_S = T_L until it is all liquid: its state is then in
    /// [`Solution::liquid_volume_fraction`]).
    pub fn volume_fraction_above_liquidus(&self, m: &Material) -> f64 {
        self.grid
            .volume_fraction_above(&self.temperature_K, m.liquidus_K)
    }

    /// Liquid-fraction-weighted volume fraction (latent heat taken up / total latent heat).
    pub fn liquid_volume_fraction(&self, m: &Material) -> f64 {
        let f = self.liquid_fraction(m);
        f.iter()
            .zip(&self.grid.volume)
            .map(|(a, v)| a * v)
            .sum::<f64>()
            / self.grid.total_volume()
    }

    /// Volume-mean temperature (K).
    pub fn mean_temperature_K(&self) -> f64 {
        self.temperature_K
            .iter()
            .zip(&self.grid.volume)
            .map(|(t, v)| t * v)
            .sum::<f64>()
            / self.grid.total_volume()
    }

    pub fn surface_temperature_K(&self) -> f64 {
        *self.temperature_K.last().unwrap()
    }
}
