//! # Spherical conduction as an implicit operator
//!
//! The finite-volume balance of node i (see [`crate::grid`] for `V_i`, `G`), per steradian:
//!
//! ```text
//! C_i dX_i/dt = F_i(T(X), t)
//! F_i = G_{i-1/2} (T_{i-1} − T_i) + G_{i+1/2} (T_{i+1} − T_i) + [i = N] R² q_s(t, T_N)
//! ∂F_i/∂X_j = ∂F_i/∂T_j · dT_j/dX_j      (tridiagonal; ∂q_s/∂T_s from the surface model)
//! stage:  C (Z − Z*) − γτ F(Z, t) = 0,    Newton:  (C − γτ J) δ = −residual
//! ```
//!
//! X, T(X) and C come from the latent-heat law ([`crate::latent::Method`]). A Newton update that
//! would carry a node across a kink of T(H) stops just past it, so each iteration sees one branch's
//! slope; this converges for any mushy width, including zero. The iteration stops when the
//! residual, in kelvin (`|residual_i| · K-per-unit / C_i`), is below `newton_tol_K`, so the heat
//! booked from the stage fluxes matches the enthalpy gained to that residual.
//!
//! Only the surface row is nonlinear within a branch of T(H) (the flux q_s(T_N)); the interior
//! rows are linear. So after each Newton update the interior rows hold to round-off and the
//! surface row keeps the residual of the linearised flux. That residual is removed at once by a
//! scalar Newton iteration along the interior null direction w (rows 0..N−1 of (C − γτJ) w = 0,
//! w_N = 1: moving along w leaves every interior residual unchanged):
//!
//! ```text
//! φ(s) = C_N (Z_N + s − Z_N*) − γτ [G_{N−1/2} (T_{N−1}(Z_{N−1} + s w_{N−1}) − T_N(Z_N + s)) + R² q_s(t, T_N)] = 0
//! Z ← Z + s w
//! ```
//!
//! Each scalar iteration costs one surface flux, not a sweep over the nodes. When neither the
//! update nor the correction moved a node to another branch of T(H), the stage is then solved:
//! the interior rows hold to round-off (linear, with their exact Jacobian) and the surface row
//! within `newton_tol_K`. Its rate is read off the stage equation, K = C (Z − Z*)/(γτ) (F(Z) to
//! the residual, as stiff Runge–Kutta codes take it; Hairer & Wanner, *Solving ODEs II*, IV.8),
//! and its surface heat is the last flux's, so a stage typically costs one evaluation of F and
//! one linear solve. A node that changed branch falls back to the ordinary Newton iteration,
//! whose converged test is the full residual.
//!
//! A prescribed surface temperature (verification) replaces row N by `Z_N = X(T_s)`; the surface
//! heat is then what node N conducts inwards, `−F_N`, and node N takes no part in errors.

use crate::grid::SphereGrid;
use crate::latent::Method;
use crate::material::{EnthalpyLaw, Material};
use crate::operator::{ImplicitOperator, Stage, StageFailure, SurfaceHeat};
use crate::surface::{GasSide, SurfaceCondition, SurfaceFlux, SurfaceModel};
use std::f64::consts::PI;

/// Most scalar iterations of the surface correction per Newton update: from the linearised
/// flux's residual (~1e-3 K on the paper's paths) Newton reaches 1e-9 K in one or two; a
/// correction that has not converged by then is left to the next full iteration.
const SURFACE_ITERATIONS: usize = 4;

/// A tridiagonal matrix (row i: `lower[i]` at column i−1, `diag[i]`, `upper[i]` at i+1).
#[derive(Debug, Clone, Default)]
pub struct Tridiagonal {
    pub lower: Vec<f64>,
    pub diag: Vec<f64>,
    pub upper: Vec<f64>,
}

impl Tridiagonal {
    pub fn zeros(n: usize) -> Tridiagonal {
        Tridiagonal {
            lower: vec![0.0; n],
            diag: vec![0.0; n],
            upper: vec![0.0; n],
        }
    }

    /// Solves `self · x = rhs` in place (Thomas; `self.diag` is overwritten by the reciprocal
    /// pivots, one division per row); false on a zero pivot or a non-finite result. The
    /// reference the reused factors ([`Factorization`]) are tested against.
    #[cfg(test)]
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) -> bool {
        let n = self.diag.len();
        let d = &mut self.diag;
        d[0] = 1.0 / d[0];
        for i in 1..n {
            let w = self.lower[i] * d[i - 1];
            d[i] = 1.0 / (d[i] - w * self.upper[i - 1]);
            rhs[i] -= w * rhs[i - 1];
        }
        rhs[n - 1] *= d[n - 1];
        for i in (0..n - 1).rev() {
            rhs[i] = (rhs[i] - self.upper[i] * rhs[i + 1]) * d[i];
        }
        rhs.iter().all(|v| v.is_finite())
    }
}

/// LU factors of the tridiagonal Newton matrix `C − γτ J` (multipliers and reciprocal pivots)
/// with the inputs they were made from. Rows 0..N−1 depend on γτ, C and the nodes' dT/dX only,
/// so between the Newton iterations of a stage, and from one stage to the next with the same γτ
/// (TR-BDF2's two), they change only when a node crosses a kink of T(H); otherwise only the
/// surface row, whose ∂q_s/∂T_s follows T_s, is refactored. The factors are the numbers a full
/// factorization gives, with one division instead of N + 1 (the forward sweep was 30 % of a
/// particle's time).
#[derive(Debug, Clone, Default)]
struct Factorization {
    gamma_tau_s: f64,
    capacity: Vec<f64>,
    dtdx: Vec<f64>,
    multiplier: Vec<f64>,
    inv_pivot: Vec<f64>,
    upper: Vec<f64>,
    /// upper_i / pivot_i of rows 0..N−1 (the surface row has no upper entry).
    scaled_upper: Vec<f64>,
    /// The interior null direction w (module doc): `w_N = 1`, `w_i = −upper_i w_{i+1} / pivot_i`.
    surface_direction: Vec<f64>,
    valid: bool,
}

impl Factorization {
    /// Solves with the factors in place; false on a non-finite result. The back substitution
    /// uses `upper_i / pivot_i` (the numbers of the surface direction's recursion), so each
    /// row's dependency on the next is one multiply-subtract.
    fn solve(&self, rhs: &mut [f64]) -> bool {
        let n = rhs.len();
        for i in 1..n {
            rhs[i] -= self.multiplier[i] * rhs[i - 1];
        }
        rhs[n - 1] *= self.inv_pivot[n - 1];
        for i in (0..n - 1).rev() {
            rhs[i] = rhs[i] * self.inv_pivot[i] - self.scaled_upper[i] * rhs[i + 1];
        }
        rhs.iter().all(|v| v.is_finite())
    }
}

/// The conduction operator of one particle.
pub struct SphereConduction<'a> {
    pub material: &'a Material,
    pub grid: SphereGrid,
    pub surface: &'a SurfaceCondition,
    pub method: Method,
    /// Face conductances G_{i+1/2} = λ r_{i+1/2}² / (r_{i+1} − r_i) (W/(K sr)).
    conductance: Vec<f64>,
    newton_tol_K: f64,
    max_iterations: usize,
    kelvin_per_unit: f64,
    law: EnthalpyLaw,
    temp: Vec<f64>,
    dtdx: Vec<f64>,
    /// ∂(R² q_s)/∂T_N at the last evaluation (W/(K sr)).
    d_surface: f64,
    /// J = ∂F/∂X of the last Newton iteration, and the dT/dX it was made with.
    jacobian: Tridiagonal,
    jacobian_dtdx: Vec<f64>,
    factors: Factorization,
    rhs: Vec<f64>,
    /// The gas side of the surface flux at the last time evaluated (a stage's Newton
    /// iterations share their time).
    gas: Option<GasSide>,
    /// The last surface flux (time, T_s, flux): the surface correction's final iterate is the
    /// next evaluation's surface state.
    last_flux: Option<(f64, f64, SurfaceFlux)>,
}

impl<'a> SphereConduction<'a> {
    pub fn new(
        material: &'a Material,
        grid: SphereGrid,
        surface: &'a SurfaceCondition,
        method: Method,
        newton_tol_K: f64,
        max_iterations: usize,
    ) -> SphereConduction<'a> {
        let n = grid.nodes();
        let conductance = grid
            .face_area
            .iter()
            .zip(&grid.spacing)
            .map(|(a, h)| material.conductivity_W_mK * a / h)
            .collect();
        SphereConduction {
            material,
            grid,
            surface,
            method,
            conductance,
            newton_tol_K,
            max_iterations,
            kelvin_per_unit: method.kelvin_per_unit(material),
            law: material.enthalpy_law(),
            temp: vec![0.0; n],
            dtdx: vec![0.0; n],
            d_surface: 0.0,
            jacobian: Tridiagonal::zeros(n),
            factors: Factorization::default(),
            jacobian_dtdx: vec![0.0; n],
            rhs: vec![0.0; n],
            gas: None,
            last_flux: None,
        }
    }

    /// The surface flux at (`time_s`, `ts`), reusing the last one when it was asked for the same.
    fn surface_flux(&mut self, model: &SurfaceModel, time_s: f64, ts: f64) -> SurfaceFlux {
        if let Some((t, s, f)) = self.last_flux {
            if t == time_s && s == ts {
                return f;
            }
        }
        let gas = model.gas_side_reusing(&mut self.gas, time_s);
        let f = model.flux_from(&gas, ts);
        self.last_flux = Some((time_s, ts, f));
        f
    }

    fn prescribed_surface(&self) -> Option<f64> {
        match self.surface {
            SurfaceCondition::Temperature(ts) => Some(*ts),
            SurfaceCondition::Flux(_) => None,
        }
    }

    /// Unknowns that the scheme integrates (the surface node is fixed under a prescribed
    /// temperature).
    fn free_nodes(&self) -> usize {
        self.grid.nodes() - usize::from(self.prescribed_surface().is_some())
    }

    /// T(X), dT/dX, F(X, t) and ∂q_s/∂T_s at `x`.
    fn evaluate(&mut self, time_s: f64, x: &[f64], rate: &mut [f64]) -> SurfaceHeat {
        match self.method {
            Method::Enthalpy => {
                for i in 0..x.len() {
                    (self.temp[i], self.dtdx[i]) = self.law.temperature(x[i]);
                }
            }
            Method::ApparentCapacity => {
                self.temp.copy_from_slice(x);
                self.dtdx.iter_mut().for_each(|d| *d = 1.0);
            }
        }
        rate.iter_mut().for_each(|f| *f = 0.0);
        for (j, g) in self.conductance.iter().enumerate() {
            let q = g * (self.temp[j + 1] - self.temp[j]);
            rate[j] += q; // conduction in from the outer neighbour
            rate[j + 1] -= q; // and out of it
        }
        let n = x.len() - 1;
        let area = self.grid.surface_area();
        match self.surface {
            SurfaceCondition::Flux(model) => {
                let s = self.surface_flux(model, time_s, self.temp[n]);
                rate[n] += area * s.total();
                self.d_surface = area * s.derivative;
                SurfaceHeat::of_flux(&s, 4.0 * PI * area)
            }
            SurfaceCondition::Temperature(_) => {
                self.d_surface = 0.0;
                SurfaceHeat {
                    total_W: -4.0 * PI * rate[n],
                    ..SurfaceHeat::default()
                }
            }
        }
    }

    /// J = ∂F/∂X at the last evaluation, into `self.jacobian`.
    fn assemble_jacobian(&mut self) {
        let n = self.temp.len() - 1;
        let (g, d) = (&self.conductance, &self.dtdx);
        let j = &mut self.jacobian;
        // row i: G_{i-1/2} T_{i-1} − (G_{i-1/2} + G_{i+1/2}) T_i + G_{i+1/2} T_{i+1}
        j.lower[0] = 0.0;
        j.diag[0] = -g[0] * d[0];
        j.upper[0] = g[0] * d[1];
        for i in 1..n {
            j.lower[i] = g[i - 1] * d[i - 1];
            j.diag[i] = -(g[i - 1] + g[i]) * d[i];
            j.upper[i] = g[i] * d[i + 1];
        }
        j.lower[n] = g[n - 1] * d[n - 1];
        j.diag[n] = (self.d_surface - g[n - 1]) * d[n];
        j.upper[n] = 0.0;
        self.jacobian_dtdx.copy_from_slice(d);
    }

    /// Factors `C − γτ J` (row N the identity under a prescribed temperature), refactoring
    /// only the surface row when the other rows' inputs are unchanged.
    fn factor(&mut self, gamma_tau_s: f64, capacity: &[f64]) {
        let n = capacity.len();
        let dirichlet = self.prescribed_surface().is_some();
        let f = &mut self.factors;
        let rows_unchanged = f.valid
            && f.gamma_tau_s == gamma_tau_s
            && f.capacity[..] == capacity[..]
            && f.dtdx[..] == self.jacobian_dtdx[..];
        if !rows_unchanged {
            f.gamma_tau_s = gamma_tau_s;
            f.capacity.clear();
            f.capacity.extend_from_slice(capacity);
            f.dtdx.clear();
            f.dtdx.extend_from_slice(&self.jacobian_dtdx);
            f.multiplier.resize(n, 0.0);
            f.inv_pivot.resize(n, 0.0);
            f.upper.resize(n, 0.0);
            f.scaled_upper.resize(n, 0.0);
            f.surface_direction.resize(n, 0.0);
        }
        let j = &self.jacobian;
        for i in if rows_unchanged { n - 1 } else { 0 }..n {
            let (mut lower, mut diag) = (
                -gamma_tau_s * j.lower[i],
                capacity[i] - gamma_tau_s * j.diag[i],
            );
            if dirichlet && i == n - 1 {
                (lower, diag) = (0.0, 1.0);
            }
            f.upper[i] = -gamma_tau_s * j.upper[i];
            if i == 0 {
                f.multiplier[0] = 0.0;
                f.inv_pivot[0] = 1.0 / diag;
            } else {
                let w = lower * f.inv_pivot[i - 1];
                f.multiplier[i] = w;
                f.inv_pivot[i] = 1.0 / (diag - w * f.upper[i - 1]);
            }
        }
        if !rows_unchanged {
            for i in 0..n - 1 {
                f.scaled_upper[i] = f.upper[i] * f.inv_pivot[i];
            }
            // rows 0..N−1 after elimination: pivot_i w_i + upper_i w_{i+1} = 0
            let w = &mut f.surface_direction;
            w[n - 1] = 1.0;
            for i in (0..n - 1).rev() {
                w[i] = -f.scaled_upper[i] * w[i + 1];
            }
        }
        f.valid = true;
    }

    /// T(X) and dT/dX of one unknown.
    #[inline]
    fn temperature_of(&self, x: f64) -> (f64, f64) {
        match self.method {
            Method::Enthalpy => self.law.temperature(x),
            Method::ApparentCapacity => (x, 1.0),
        }
    }

    /// Removes the surface row's residual after a Newton update by the scalar iteration along
    /// the interior null direction w of the factors (module doc); each iteration costs one
    /// surface flux. Returns the flux at the final surface temperature when the surface row
    /// converged and no node changed branch along w (the stage is then solved: every interior
    /// row holds to round-off); `None` otherwise, and always under a prescribed surface
    /// temperature (`z` unchanged).
    fn correct_surface(&mut self, stage: &Stage<'_>, z: &mut [f64]) -> Option<SurfaceFlux> {
        let SurfaceCondition::Flux(model) = self.surface else {
            return None;
        };
        let n = z.len() - 1;
        let w_m = self.factors.surface_direction[n - 1];
        let (g, area, gt) = (
            self.conductance[n - 1],
            self.grid.surface_area(),
            stage.gamma_tau_s,
        );
        let c_n = stage.capacity[n];
        let mut s = 0.0;
        let mut converged = None;
        for _ in 0..SURFACE_ITERATIONS {
            let (t_n, d_n) = self.temperature_of(z[n] + s);
            let (t_m, d_m) = self.temperature_of(z[n - 1] + s * w_m);
            let q = self.surface_flux(model, stage.time_s, t_n);
            let phi =
                c_n * (z[n] + s - stage.z_star[n]) - gt * (g * (t_m - t_n) + area * q.total());
            let phi_K = phi.abs() * self.kelvin_per_unit;
            if phi_K < self.newton_tol_K * c_n {
                converged = Some(q);
                break;
            }
            if phi_K.is_nan() {
                break; // left to the full residual to report
            }
            let slope = c_n - gt * (g * (d_m * w_m - d_n) + area * q.derivative * d_n);
            let step = -phi / slope;
            s = match self.method {
                Method::Enthalpy => self.law.limited(z[n] + s, step) - z[n],
                Method::ApparentCapacity => s + step,
            };
        }
        if s == 0.0 {
            return converged;
        }
        if !s.is_finite() {
            return None;
        }
        // along w no node may change branch (the interior would not stay linear, nor row N−1
        // in T_N): then the correction is left out and the next full iteration goes on
        let w = &self.factors.surface_direction;
        if self.method == Method::Enthalpy
            && (0..=n).any(|i| !self.law.same_branch(z[i], z[i] + s * w[i]))
        {
            return None;
        }
        for i in 0..=n {
            z[i] += s * w[i];
        }
        converged
    }

    /// The exact Jacobian ∂F/∂X at `x` (for the finite-difference check).
    pub fn jacobian_at(&mut self, time_s: f64, x: &[f64]) -> Tridiagonal {
        let mut rate = vec![0.0; x.len()];
        self.evaluate(time_s, x, &mut rate);
        self.assemble_jacobian();
        self.jacobian.clone()
    }
}

impl ImplicitOperator for SphereConduction<'_> {
    fn size(&self) -> usize {
        self.grid.nodes()
    }

    fn capacity(&self, x: &[f64], capacity: &mut [f64]) {
        for i in 0..x.len() {
            let t = self.method.temperature(self.material, x[i]).0;
            capacity[i] = self.method.capacity_per_volume(self.material, t) * self.grid.volume[i];
        }
    }

    fn rate(&mut self, time_s: f64, x: &[f64], rate: &mut [f64]) -> SurfaceHeat {
        let heat = self.evaluate(time_s, x, rate);
        if self.prescribed_surface().is_some() {
            let n = rate.len() - 1;
            rate[n] = 0.0;
        }
        heat
    }

    fn solve_stage(
        &mut self,
        stage: Stage<'_>,
        z: &mut [f64],
        rate: &mut [f64],
    ) -> Result<(SurfaceHeat, usize), StageFailure> {
        let free = self.free_nodes();
        let n = z.len();
        let target = self
            .prescribed_surface()
            .map(|ts| self.method.unknown_of_temperature(self.material, ts));
        let gt = stage.gamma_tau_s;
        for iteration in 1..=self.max_iterations {
            let heat = self.evaluate(stage.time_s, z, rate);
            // converged when every |r_i| · K-per-unit / C_i < newton_tol_K, compared without a
            // division per node; a NaN fails both tests
            let (mut converged, mut finite) = (true, true);
            let (kpu, tol) = (self.kelvin_per_unit, self.newton_tol_K);
            for ((((rhs, c), zi), zs), f) in self.rhs[..free]
                .iter_mut()
                .zip(&stage.capacity[..free])
                .zip(&z[..free])
                .zip(&stage.z_star[..free])
                .zip(&rate[..free])
            {
                let r = c * (zi - zs) - gt * f;
                let r_K = r.abs() * kpu;
                converged &= r_K < tol * c;
                finite &= r_K.is_finite();
                *rhs = -r;
            }
            if let Some(x_n) = target {
                self.rhs[n - 1] = x_n - z[n - 1];
                rate[n - 1] = 0.0;
            }
            if !finite {
                return Err(StageFailure {
                    iterations: iteration,
                    reason: "non-finite residual".into(),
                });
            }
            if converged {
                return Ok((heat, iteration));
            }
            self.assemble_jacobian();
            self.factor(gt, stage.capacity);
            if !self.factors.solve(&mut self.rhs) {
                return Err(StageFailure {
                    iterations: iteration,
                    reason: "singular Newton matrix".into(),
                });
            }
            // a node that changes branch (stopped past a kink, or landing just past one) makes
            // the interior nonlinear over the update: the surface correction then waits for
            // the next iteration
            let mut same_branches = true;
            match self.method {
                Method::Enthalpy => {
                    for i in 0..n {
                        let old = z[i];
                        z[i] = self.law.limited(old, self.rhs[i]);
                        same_branches &= self.law.same_branch(old, z[i]);
                    }
                }
                Method::ApparentCapacity => {
                    for i in 0..n {
                        z[i] += self.rhs[i];
                    }
                }
            }
            if !same_branches {
                continue;
            }
            if let Some(flux) = self.correct_surface(&stage, z) {
                // solved: the interior rows hold to round-off (linear, exact Jacobian, no
                // branch changed) and the surface row within newton_tol_K. The stage rate is
                // read off the stage equation, K = C (Z − Z*)/(γτ) (F(Z) to the residual), and
                // the surface heat is the last flux's, so no further evaluation is needed
                for i in 0..n {
                    rate[i] = stage.capacity[i] * (z[i] - stage.z_star[i]) / gt;
                }
                let area = self.grid.surface_area();
                return Ok((SurfaceHeat::of_flux(&flux, 4.0 * PI * area), iteration));
            }
        }
        Err(StageFailure {
            iterations: self.max_iterations,
            reason: format!("no convergence in {} iterations", self.max_iterations),
        })
    }

    fn filter_error(&mut self, gamma_tau_s: f64, capacity: &[f64], e: &mut [f64]) {
        self.factor(gamma_tau_s, capacity);
        for i in 0..e.len() {
            e[i] *= capacity[i];
        }
        if self.prescribed_surface().is_some() {
            let n = e.len();
            e[n - 1] = 0.0;
        }
        if !self.factors.solve(e) {
            e.iter_mut().for_each(|v| *v = f64::INFINITY);
        }
    }

    fn error_K(&self, e: &[f64]) -> f64 {
        e[..self.free_nodes()]
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()))
            * self.kelvin_per_unit
    }

    fn describe(&self, x: &[f64]) -> String {
        let t = |v: f64| self.method.temperature(self.material, v).0;
        format!(
            "surface {:.1} K, centre {:.1} K",
            t(x[x.len() - 1]),
            t(x[0])
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::history::GasHistory;
    use crate::surface::{Convection, SurfaceModel};

    /// A 40 µm zirconia sphere on 40 cells in gas at `t_gas_K` with a given h (W/m²K),
    /// radiating with the material's emissivity.
    fn sphere_in_gas(t_gas_K: f64, h: f64) -> (Material, SurfaceCondition, SphereGrid) {
        let m = Material::zirconia();
        let surface = SurfaceCondition::Flux(SurfaceModel {
            history: GasHistory::constant(t_gas_K, Some(h), 1e-3),
            convection: Convection::Coefficient,
            emissivity: m.emissivity,
            ambient_K: 300.0,
            boiling_K: m.boiling_K,
            diameter_m: 40e-6,
        });
        (m, surface, SphereGrid::new(20e-6, 40, 3.0))
    }

    #[test]
    fn refactoring_the_surface_row_only_gives_the_full_factorization_bit_for_bit() {
        let (m, surface, grid) = sphere_in_gas(9000.0, 3e5);
        let n = grid.nodes();
        let capacity: Vec<f64> = grid.volume.iter().map(|v| m.density_kg_m3 * v).collect();
        let x0: Vec<f64> = (0..n)
            .map(|i| m.enthalpy_J_kg(1500.0 + 20.0 * i as f64))
            .collect();
        // the same node branches, another surface temperature: only row N changes
        let mut x1 = x0.clone();
        x1[n - 1] += 500.0 * m.specific_heat_J_kgK;
        let solve = |op: &mut SphereConduction, x: &[f64]| {
            let mut rate = vec![0.0; n];
            op.evaluate(1e-4, x, &mut rate);
            op.assemble_jacobian();
            op.factor(1e-7, &capacity);
            let mut rhs: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
            assert!(op.factors.solve(&mut rhs));
            rhs
        };
        let mut reused =
            SphereConduction::new(&m, grid.clone(), &surface, Method::Enthalpy, 1e-9, 60);
        solve(&mut reused, &x0);
        let a = solve(&mut reused, &x1);
        let mut fresh = SphereConduction::new(&m, grid, &surface, Method::Enthalpy, 1e-9, 60);
        let b = solve(&mut fresh, &x1);
        assert_eq!(a, b);
        // and a full Thomas solve of the same matrix agrees to round-off
        let mut t = Tridiagonal::zeros(n);
        for i in 0..n {
            t.lower[i] = -1e-7 * fresh.jacobian.lower[i];
            t.diag[i] = capacity[i] - 1e-7 * fresh.jacobian.diag[i];
            t.upper[i] = -1e-7 * fresh.jacobian.upper[i];
        }
        let mut c: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        assert!(t.solve_in_place(&mut c));
        // (the back substitution multiplies by upper/pivot instead of dividing after the
        // subtraction: the last bit or two differ)
        for (x, y) in b.iter().zip(&c) {
            assert!((x - y).abs() <= 1e-14 * y.abs(), "{x} vs {y}");
        }
    }

    /// Source: the stage equation's structure (module doc): with no node changing branch the
    /// interior rows are linear, so one Newton update leaves only the surface row's residual,
    /// which the scalar iteration along w removes without touching the interior rows.
    /// Goal: a stage from a poor guess (every node 5-45 K off, radiation and the plasma-free
    /// convection h (T_g − T_s) making the surface row nonlinear) is solved by one evaluation
    /// and one linear solve, for both latent-heat laws; the full residual at the returned state,
    /// evaluated afresh, is below newton_tol_K (1e-9 K), and the returned stage rate (read off
    /// the stage equation) equals F there to that residual (1e-9 K · C/γτ; measured 3.4e-11 K
    /// for both). Without the correction (tried) the stage takes two evaluations; with w from
    /// the wrong pivots (tried) the fresh residual is 1.4e-9 K at node 8.
    #[test]
    fn a_stage_is_solved_by_one_evaluation_and_one_solve_when_no_node_changes_branch() {
        let (m, surface, grid) = sphere_in_gas(6000.0, 2e4);
        let n = grid.nodes();
        for method in [Method::Enthalpy, Method::ApparentCapacity] {
            let mut op = SphereConduction::new(&m, grid.clone(), &surface, method, 1e-9, 60);
            let start: Vec<f64> = (0..n)
                .map(|i| method.unknown_of_temperature(&m, 1500.0 + 20.0 * i as f64))
                .collect();
            let mut capacity = vec![0.0; n];
            op.capacity(&start, &mut capacity);
            // the guess: the start state shifted by 5-45 K of sensible heat, same branches
            let kpu = method.kelvin_per_unit(&m);
            let mut z: Vec<f64> = (0..n).map(|i| start[i] + (5.0 + i as f64) / kpu).collect();
            let mut rate = vec![0.0; n];
            let stage = Stage {
                time_s: 1e-4,
                gamma_tau_s: 2e-6,
                capacity: &capacity,
                z_star: &start,
            };
            let (_, evaluations) = op.solve_stage(stage, &mut z, &mut rate).unwrap();
            assert_eq!(evaluations, 1, "{method:?}");
            let mut f = vec![0.0; n];
            op.evaluate(stage.time_s, &z, &mut f);
            for i in 0..n {
                let residual_K =
                    (capacity[i] * (z[i] - start[i]) - 2e-6 * f[i]).abs() * kpu / capacity[i];
                assert!(residual_K < 1e-9, "{method:?} node {i}: {residual_K:e} K");
                let rate_K = (rate[i] - f[i]).abs() * 2e-6 * kpu / capacity[i];
                assert!(
                    rate_K < 1e-9,
                    "{method:?} node {i}: rate off by {rate_K:e} K"
                );
            }
        }
    }
}
