//! # Time schemes: singly diagonally implicit Runge–Kutta with an explicit first stage
//!
//! For `C dX/dt = F(X, t)` ([`crate::operator`]), stage i of a step from (tⁿ, Xⁿ) of size τ is
//!
//! ```text
//! K_1 = F(Xⁿ, tⁿ)                                              (the last stage of the previous step)
//! C (Z_i − Z_i*) = a_ii τ F(Z_i, tⁿ + c_i τ),   Z_i* = Xⁿ + τ Σ_{j<i} a_ij K_j / C,   K_i = F(Z_i)
//! Xⁿ⁺¹ = Z_s                                    (stiffly accurate: b = the last row of A)
//! e = τ Σ_j E_j K_j / C,  E = b − b̂              (embedded estimate; filtered by (C − a_ss τ J)⁻¹ C)
//! heat booked = τ Σ_j b_j P_j                    (P_j: surface heat at stage j)
//! ```
//!
//! Each scheme is a [`Tableau`], so switching schemes is one line. The two:
//! - **TR-BDF2** (Bank et al. 1985; as an ESDIRK, Hosea & Shampine 1996): γ = 2 − √2, a trapezoidal
//!   stage to tⁿ + γτ, then BDF2 to tⁿ⁺¹. Second order, L-stable, estimate from the embedded
//!   third-order b̂, filtered. The default.
//! - **θ-scheme** (the paper's eq. (28)): `C (Xⁿ⁺¹ − Xⁿ) = τ (θ F(Xⁿ⁺¹) + (1 − θ) F(Xⁿ))`; first
//!   order (θ = 1, backward Euler, L-stable) or second (θ = ½, Crank–Nicolson, not L-stable). Its
//!   estimate is `(τ/2)(K_2 − K_1)/C`, backward Euler's leading error term (an upper bound for
//!   θ = ½). Kept for the studies.
//!
//! Because the surface heat of every stage is booked with the weights that advance X, and the
//! conduction fluxes cancel between neighbours, `Σ_i C_i ΔX_i` (the enthalpy gained, for the
//! enthalpy law) equals the booked heat to the stage solves' residual.

use crate::error::{Error, Result};
use crate::operator::{ImplicitOperator, Stage, SurfaceHeat};
use crate::step_control::{StepController, StepLimits, Verdict};
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

/// The time scheme of a run (`--scheme`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    TrBdf2,
    Theta,
}

impl Scheme {
    pub fn name(self) -> &'static str {
        match self {
            Scheme::TrBdf2 => "tr-bdf2",
            Scheme::Theta => "theta",
        }
    }

    pub fn parse(s: &str) -> Option<Scheme> {
        match s {
            "tr-bdf2" => Some(Scheme::TrBdf2),
            "theta" => Some(Scheme::Theta),
            _ => None,
        }
    }

    /// The tableau of this scheme (`theta` is used by [`Scheme::Theta`] only).
    pub fn tableau(self, theta: f64) -> Tableau {
        match self {
            Scheme::TrBdf2 => Tableau::tr_bdf2(),
            Scheme::Theta => Tableau::theta(theta),
        }
    }
}

/// Butcher tableau of a stiffly accurate scheme with an explicit first stage.
#[derive(Debug, Clone, PartialEq)]
pub struct Tableau {
    pub name: &'static str,
    pub c: Vec<f64>,
    /// Row i holds a_i1 … a_ii (row 0, the explicit stage, is empty).
    pub a: Vec<Vec<f64>>,
    /// E = b − b̂ of the error estimate.
    pub error: Vec<f64>,
    /// Order q of the estimate e in τ (the controller's exponent is 1/q).
    pub error_order: f64,
    /// Filter the estimate by (C − a_ss τ J)⁻¹ C.
    pub filter: bool,
}

impl Tableau {
    /// TR-BDF2 as a three-stage ESDIRK (Hosea & Shampine 1996, Table 1).
    pub fn tr_bdf2() -> Tableau {
        let gamma = 2.0 - std::f64::consts::SQRT_2;
        let d = 0.5 * gamma;
        let w = std::f64::consts::SQRT_2 / 4.0;
        let b = [w, w, d];
        let b_hat = [(1.0 - w) / 3.0, (3.0 * w + 1.0) / 3.0, d / 3.0];
        Tableau {
            name: "tr-bdf2",
            c: vec![0.0, gamma, 1.0],
            a: vec![vec![], vec![d, d], b.to_vec()],
            error: (0..3).map(|i| b[i] - b_hat[i]).collect(),
            error_order: 3.0,
            filter: true,
        }
    }

    /// The θ-scheme as a two-stage tableau (θ = 1: backward Euler; ½: Crank–Nicolson).
    pub fn theta(theta: f64) -> Tableau {
        Tableau {
            name: "theta",
            c: vec![0.0, 1.0],
            a: vec![vec![], vec![1.0 - theta, theta]],
            error: vec![-0.5, 0.5],
            error_order: 2.0,
            filter: true,
        }
    }

    pub fn stages(&self) -> usize {
        self.c.len()
    }

    /// The weights b (the last row).
    pub fn weights(&self) -> &[f64] {
        self.a.last().expect("at least two stages")
    }
}

/// Counters of the integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    pub steps: usize,
    pub rejected_steps: usize,
    /// Evaluations of F, the Newton iterations' included.
    pub iterations: usize,
}

/// Heat booked over a run (J, whole particle).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BookedHeat {
    pub convection_J: f64,
    pub radiation_J: f64,
    pub evaporation_J: f64,
    pub total_J: f64,
    /// ∫ |P| dt: the scale of the balance.
    pub gross_J: f64,
}

/// The end of an integration.
#[derive(Debug, Clone)]
pub struct Integration {
    pub time_s: f64,
    pub x: Vec<f64>,
    pub heat: BookedHeat,
    pub stats: Stats,
}

impl BookedHeat {
    /// Books an accepted step of size `step`: `τ Σ_j b_j P_j` over the stages' surface heat
    /// `heat`, with the weights `b` that advanced X.
    fn book_step(&mut self, step: f64, b: &[f64], heat: &[SurfaceHeat]) {
        for (j, p) in heat.iter().enumerate() {
            let w = step * b[j];
            self.convection_J += w * p.convection_W;
            self.radiation_J += w * p.radiation_W;
            self.evaporation_J += w * p.evaporation_W;
            self.total_J += w * p.total_W;
            self.gross_J += w * p.total_W.abs();
        }
    }
}

/// What one step works on: the stage rates K_j, stage states Z_j and stage surface heat P_j,
/// the capacity C held over the step and its inverse, Z*, and the error estimate e.
struct StepWork {
    k: Vec<Vec<f64>>,
    z: Vec<Vec<f64>>,
    heat: Vec<SurfaceHeat>,
    capacity: Vec<f64>,
    inv_capacity: Vec<f64>,
    z_star: Vec<f64>,
    e: Vec<f64>,
}

impl StepWork {
    fn new(x: &[f64], stages: usize) -> StepWork {
        let n = x.len();
        StepWork {
            k: vec![vec![0.0; n]; stages],
            z: vec![x.to_vec(); stages],
            heat: vec![SurfaceHeat::default(); stages],
            capacity: vec![0.0; n],
            inv_capacity: vec![0.0; n],
            z_star: vec![0.0; n],
            e: vec![0.0; n],
        }
    }

    /// C and 1/C of a step that starts at `x`.
    fn hold_capacity<O: ImplicitOperator>(&mut self, op: &O, x: &[f64]) {
        op.capacity(x, &mut self.capacity);
        for (inv, c) in self.inv_capacity.iter_mut().zip(&self.capacity) {
            *inv = 1.0 / c;
        }
    }

    /// `Z_i* = Xⁿ + τ Σ_{j<i} a_ij K_j / C` of stage `i`.
    fn form_z_star(&mut self, tableau: &Tableau, i: usize, step: f64, x: &[f64]) {
        let a = &tableau.a[i];
        for m in 0..x.len() {
            let mut sum = 0.0;
            for j in 0..i {
                sum += a[j] * self.k[j][m];
            }
            self.z_star[m] = x[m] + step * sum * self.inv_capacity[m];
        }
    }

    /// The initial guess of stage `i` into Z_i (an initial guess only; the converged stage does
    /// not depend on it): the start rate for the first implicit stage, then the line through Xⁿ
    /// and the previous stage (a parabola through the previous step's state was tried: no fewer
    /// iterations).
    fn predict_stage(&mut self, tableau: &Tableau, i: usize, step: f64, x: &[f64]) {
        let (lo, hi) = self.z.split_at_mut(i);
        let zi = &mut hi[0];
        if i == 1 {
            let h = tableau.c[1] * step;
            for m in 0..x.len() {
                zi[m] = x[m] + h * self.k[0][m] * self.inv_capacity[m];
            }
        } else {
            let ratio = tableau.c[i] / tableau.c[i - 1];
            for m in 0..x.len() {
                zi[m] = x[m] + ratio * (lo[i - 1][m] - x[m]);
            }
        }
    }

    /// Solves the implicit stages 1..s of a step of size `step` from (`t`, `x`), counting the
    /// iterations in `stats`; the first stage solve that gives up ends the step with its reason.
    fn solve_stages<O: ImplicitOperator>(
        &mut self,
        op: &mut O,
        tableau: &Tableau,
        t: f64,
        step: f64,
        x: &[f64],
        stats: &mut Stats,
    ) -> std::result::Result<(), String> {
        for i in 1..tableau.stages() {
            self.form_z_star(tableau, i, step, x);
            self.predict_stage(tableau, i, step, x);
            let stage = Stage {
                time_s: t + tableau.c[i] * step,
                gamma_tau_s: tableau.a[i][i] * step,
                capacity: &self.capacity,
                z_star: &self.z_star,
            };
            match op.solve_stage(stage, &mut self.z[i], &mut self.k[i]) {
                Ok((p, iterations)) => {
                    self.heat[i] = p;
                    stats.iterations += iterations;
                }
                Err(f) => {
                    stats.iterations += f.iterations;
                    return Err(f.reason);
                }
            }
        }
        Ok(())
    }

    /// The step's error estimate in kelvin: `e = τ Σ_j E_j K_j / C`, filtered by
    /// (C − a_ss τ J)⁻¹ C where the tableau asks it.
    fn error_estimate_K<O: ImplicitOperator>(
        &mut self,
        op: &mut O,
        tableau: &Tableau,
        step: f64,
    ) -> f64 {
        let s = tableau.stages();
        for m in 0..self.e.len() {
            let mut sum = 0.0;
            for j in 0..s {
                sum += tableau.error[j] * self.k[j][m];
            }
            self.e[m] = step * sum * self.inv_capacity[m];
        }
        if tableau.filter {
            op.filter_error(tableau.a[s - 1][s - 1] * step, &self.capacity, &mut self.e);
        }
        op.error_K(&self.e)
    }

    /// Advances to the accepted step's end: X takes Z_s, and the last stage's rate and heat
    /// become the next step's first (explicit) stage.
    fn advance(&mut self, x: &mut Vec<f64>) {
        let s = self.k.len();
        std::mem::swap(x, &mut self.z[s - 1]);
        self.k.swap(0, s - 1);
        self.heat[0] = self.heat[s - 1];
    }
}

/// Integrates `op` with `tableau` from `x` at `t_start_s` to `t_end_s` within `limits`;
/// `on_step(op, t, x, P)` sees every accepted state and its surface heat, and may end the run
/// there (`ControlFlow::Break`: the integration's `time_s` is then that step's).
pub fn integrate<O: ImplicitOperator>(
    op: &mut O,
    tableau: &Tableau,
    limits: &StepLimits,
    mut x: Vec<f64>,
    t_start_s: f64,
    t_end_s: f64,
    mut on_step: impl FnMut(&O, f64, &[f64], &SurfaceHeat) -> ControlFlow<()>,
) -> Result<Integration> {
    let mut control = StepController::new(limits, tableau.error_order);
    let mut work = StepWork::new(&x, tableau.stages());
    let mut booked = BookedHeat::default();
    let mut stats = Stats::default();
    let mut t = t_start_s;
    work.heat[0] = op.rate(t, &x, &mut work.k[0]);
    stats.iterations += 1;
    let mut tau = control.first_step_s();
    let eps_end = 1e-12 * (t_end_s - t_start_s).abs().max(1e-300);
    while t < t_end_s - eps_end {
        let step = tau.min(t_end_s - t);
        work.hold_capacity(op, &x);
        if let Err(reason) = work.solve_stages(op, tableau, t, step, &x, &mut stats) {
            stats.rejected_steps += 1;
            match control.after_failed_solve(step) {
                Some(retry) => {
                    tau = retry;
                    continue;
                }
                None => {
                    return Err(Error::Numerics {
                        message: format!(
                            "{} stage solve failed ({reason}) at t = {t:.6e} s with step {step:.3e} s ({}); last good state is t = {t:.6e} s",
                            tableau.name,
                            op.describe(&x)
                        ),
                    })
                }
            }
        }
        let error_K = work.error_estimate_K(op, tableau, step);
        match control.judge(step, error_K) {
            Verdict::Retry { step_s } => {
                stats.rejected_steps += 1;
                tau = step_s;
                continue;
            }
            Verdict::GiveUp => {
                return Err(Error::Numerics {
                    message: format!(
                        "{}: the local error estimate {error_K:.3e} K exceeds the step tolerance {} K at the smallest step allowed, {step:.3e} s (dt_min_s), at t = {t:.6e} s ({}); last good state is t = {t:.6e} s",
                        tableau.name,
                        control.tolerance,
                        op.describe(&x)
                    ),
                })
            }
            Verdict::Accept { next_s } => tau = next_s,
        }
        booked.book_step(step, tableau.weights(), &work.heat);
        work.advance(&mut x);
        t += step;
        stats.steps += 1;
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Error::Numerics {
                message: format!("non-finite state at t = {t:.6e} s"),
            });
        }
        if on_step(op, t, &x, &work.heat[0]).is_break() {
            break;
        }
    }
    Ok(Integration {
        time_s: t,
        x,
        heat: booked,
        stats,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tableaux_are_consistent_and_stiffly_accurate() {
        for tab in [Tableau::tr_bdf2(), Tableau::theta(1.0), Tableau::theta(0.5)] {
            for (i, row) in tab.a.iter().enumerate().skip(1) {
                let sum: f64 = row.iter().sum();
                assert!((sum - tab.c[i]).abs() < 1e-15, "{} row {i}", tab.name);
            }
            assert!((tab.weights().iter().sum::<f64>() - 1.0).abs() < 1e-15);
            assert!(tab.error.iter().sum::<f64>().abs() < 1e-15, "{}", tab.name);
            assert_eq!(*tab.c.last().unwrap(), 1.0);
        }
        // TR-BDF2: second order (Σ b c = ½) and the embedded b̂ third order (Σ b̂ c² = ⅓)
        let t = Tableau::tr_bdf2();
        let b = t.weights();
        let bc: f64 = (0..3).map(|i| b[i] * t.c[i]).sum();
        assert!((bc - 0.5).abs() < 1e-15);
        let b_hat: Vec<f64> = (0..3).map(|i| b[i] - t.error[i]).collect();
        let bhc2: f64 = (0..3).map(|i| b_hat[i] * t.c[i] * t.c[i]).sum();
        assert!((bhc2 - 1.0 / 3.0).abs() < 1e-15);
    }
}
