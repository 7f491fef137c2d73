//! # The flow step's time scheme: backward Euler and variable-step BDF2
//!
//! The Lagrangian momentum balance and its kinematics, for the nodal velocities V and positions
//! X (M the consistent mass of the mesh's reference configuration, F the viscous, volumetric,
//! surface-tension and contact forces),
//!
//! ```text
//! M dV/dt = F(X, V),   dX/dt = V
//! ```
//!
//! advance from tⁿ by τ with one multistep formula for both (ω = τ/τ_{n−1}, the ratio to the
//! previous step):
//!
//! ```text
//! α₀ Vⁿ⁺¹ + α₁ Vⁿ + α₂ Vⁿ⁻¹ = τ M⁻¹ F(Xⁿ⁺¹, Vⁿ⁺¹),    α₀ Xⁿ⁺¹ + α₁ Xⁿ + α₂ Xⁿ⁻¹ = τ Vⁿ⁺¹
//! backward Euler   α = (1, −1, 0)
//! BDF2             α = ((1 + 2ω)/(1 + ω), −(1 + ω), ω²/(1 + ω))
//! ```
//!
//! so that Xⁿ⁺¹ = X̂ + τ_x Vⁿ⁺¹, with the history position X̂ = −(α₁Xⁿ + α₂Xⁿ⁻¹)/α₀ and
//! τ_x = τ/α₀. The step is linearly implicit: the viscous and volumetric operators D̄ are
//! assembled on a geometry known before the solve, X* (backward Euler: Xⁿ; BDF2: the
//! extrapolation (1 + ω)Xⁿ − ωXⁿ⁻¹, whose error O(τ²) keeps the formula second order), and the
//! semi-implicit surface tension is the weak form of the new positions X̂ + τ_x Vⁿ⁺¹ on X*'s
//! surface, F_σ(X*; X̂) − τ_x S_σ(X*) Vⁿ⁺¹ (`fe::surface::surface_tension_load_of`; backward
//! Euler: on Xⁿ with the positions Xⁿ). The momentum step (`crate::run::momentum`) solves
//!
//! ```text
//! (α₀ M/τ + D̄(X*) + τ_x S_σ(X*) + K) Vⁿ⁺¹ = M V̂/τ + F_σ(X*; X̂) + K V_target,   V̂ = −(α₁Vⁿ + α₂Vⁿ⁻¹)
//! ```
//!
//! The inertia's work over the step less the change of kinetic energy is the scheme's numerical
//! dissipation, `numerical_dissipation`: Vⁿ⁺¹ᵀM(α₀Vⁿ⁺¹ − V̂) − ½Vⁿ⁺¹ᵀMVⁿ⁺¹ + ½VⁿᵀMVⁿ, which for
//! backward Euler is ½ΔVᵀMΔV ≥ 0 and for BDF2 has no sign of its own.
//!
//! BDF2 needs the previous step on the same nodes (`Droplet::previous`). The first step, a step
//! on a new mesh (remeshing carries no history) and a step more than `BDF2_MAX_STEP_RATIO` times
//! the previous one are backward Euler: the restart. A node that was in contact at tⁿ keeps
//! z = 0 in X̂ and X* (the step it landed on is not extrapolated through the substrate).
//!
//! Nodes that land within a step keep their pre-landing velocity in the next step's history. A
//! restart after every landing was measured and is not taken: the contact set grows in most
//! steps of spreading, so the formula became mostly backward Euler (n = 1, d/24: ξ 3.2656 at
//! C = 0.3 against 3.2635-3.2640 without, +9e-4 at C = 0.5).

use crate::droplet::{quad_form, Droplet};
use crate::fe::flow::ElementMatrix;
use crate::numerics::FlowScheme;
use std::borrow::Cow;

/// Largest step ratio ω = τ/τ_{n−1} a BDF2 step takes; a larger one is a backward-Euler step.
/// Variable-step BDF2 is zero-stable for ω < 1 + √2 ≈ 2.41; the Courant step grows by at most
/// `STEP_GROWTH` = 1.25 after a cut, so only a jump of the smallest edge or of the fastest
/// speed comes near this.
pub const BDF2_MAX_STEP_RATIO: f64 = 2.0;

/// BDF2's coefficients (α₀, α₁, α₂) at the step ratio ω.
pub fn bdf2_coefficients(omega: f64) -> (f64, f64, f64) {
    (
        (1.0 + 2.0 * omega) / (1.0 + omega),
        -(1.0 + omega),
        omega * omega / (1.0 + omega),
    )
}

/// One step's formula: its coefficient α₀, its order, and the states it combines.
pub(crate) struct StepFormula<'a> {
    /// α₀ of Vⁿ⁺¹ (1 for backward Euler).
    pub(crate) alpha0: f64,
    /// Order of the formula taken: 1 (backward Euler, or BDF2 restarting) or 2.
    pub(crate) order: u8,
    /// τ_x = τ/α₀ (s): Xⁿ⁺¹ = X̂ + τ_x Vⁿ⁺¹.
    pub(crate) tau_x: f64,
    /// X̂ (m), the end position at zero velocity.
    pub(crate) history_x: Cow<'a, [[f64; 2]]>,
    /// V̂ = −(α₁Vⁿ + α₂Vⁿ⁻¹) (m/s), the inertia's history.
    pub(crate) history_v: Cow<'a, [[f64; 2]]>,
    /// X* (m), where the viscous and volumetric operators are assembled.
    pub(crate) geometry: Cow<'a, [[f64; 2]]>,
}

impl<'a> StepFormula<'a> {
    /// The formula `scheme` takes for a step of `tau` (s) from `d`.
    pub(crate) fn of(scheme: FlowScheme, d: &'a Droplet, tau: f64) -> StepFormula<'a> {
        let backward_euler = || StepFormula {
            alpha0: 1.0,
            order: 1,
            tau_x: tau,
            history_x: Cow::Borrowed(&d.mesh.x),
            history_v: Cow::Borrowed(&d.v),
            geometry: Cow::Borrowed(&d.mesh.x),
        };
        let (FlowScheme::Bdf2, Some(previous)) = (scheme, d.previous.as_deref()) else {
            return backward_euler();
        };
        let omega = tau / previous.tau_s;
        let within = omega.is_finite() && omega <= BDF2_MAX_STEP_RATIO;
        if !within || previous.x.len() != d.mesh.x.len() {
            return backward_euler();
        }
        let (a0, a1, a2) = bdf2_coefficients(omega);
        let n = d.mesh.x.len();
        let (mut history_x, mut history_v, mut geometry) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        for i in 0..n {
            let (x, xp, v, vp) = (d.mesh.x[i], previous.x[i], d.v[i], previous.v[i]);
            let mut hx = [0.0; 2];
            let mut g = [0.0; 2];
            let mut hv = [0.0; 2];
            for c in 0..2 {
                hx[c] = -(a1 * x[c] + a2 * xp[c]) / a0;
                g[c] = (1.0 + omega) * x[c] - omega * xp[c];
                hv[c] = -(a1 * v[c] + a2 * vp[c]);
            }
            if d.in_contact[i] {
                hx[1] = 0.0;
                g[1] = 0.0;
            }
            history_x.push(hx);
            geometry.push(g);
            history_v.push(hv);
        }
        StepFormula {
            alpha0: a0,
            order: 2,
            tau_x: tau / a0,
            history_x: Cow::Owned(history_x),
            history_v: Cow::Owned(history_v),
            geometry: Cow::Owned(geometry),
        }
    }

    /// The numerical dissipation (J) of element mass `m` over the step: the inertia's work less
    /// the change of kinetic energy, for the element's new, current and history velocities.
    pub(crate) fn numerical_dissipation(
        &self,
        m: &ElementMatrix,
        v_new: &[f64; 12],
        v_now: &[f64; 12],
        v_history: &[f64; 12],
    ) -> f64 {
        if self.order == 1 {
            let dv: [f64; 12] = std::array::from_fn(|i| v_new[i] - v_now[i]);
            return 0.5 * quad_form(m, &dv, &dv);
        }
        let inertia: [f64; 12] = std::array::from_fn(|i| self.alpha0 * v_new[i] - v_history[i]);
        quad_form(m, v_new, &inertia) - 0.5 * quad_form(m, v_new, v_new)
            + 0.5 * quad_form(m, v_now, v_now)
    }
}

/// The local error indicator of a BDF2 step from Xⁿ to Xⁿ⁺¹ of size τ, over the smallest edge
/// of the mesh: the largest distance of a free node's new position from the second-order
/// extrapolation of its motion, X_p = Xⁿ + τVⁿ + ½τ² (Vⁿ − Vⁿ⁻¹)/τ_{n−1}. Both are second order,
/// so |Xⁿ⁺¹ − X_p| ~ τ³ X‴ (order 3 in τ; its constant is the study's business, which chose
/// the tolerance). Nodes in contact at the end of the step (placed on the substrate) are left
/// out; None without a history (the first step of a mesh, backward Euler).
pub fn step_error_over_edge(old: &Droplet, new: &Droplet, tau_s: f64) -> Option<f64> {
    let previous = old.previous.as_ref()?;
    let (x, v) = (&old.mesh.x, &old.v);
    let mut worst = 0.0f64;
    for i in 0..x.len() {
        if new.in_contact[i] {
            continue;
        }
        let mut gap_sq = 0.0;
        for c in 0..2 {
            let a = (v[i][c] - previous.v[i][c]) / previous.tau_s;
            let predicted = x[i][c] + tau_s * v[i][c] + 0.5 * tau_s * tau_s * a;
            gap_sq += (new.mesh.x[i][c] - predicted).powi(2);
        }
        worst = worst.max(gap_sq);
    }
    Some(worst.sqrt() / old.mesh.min_edge())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// BDF2 is exact for quadratics in t: Σ α_j y(t_{n+1−j}) = τ y'(t_{n+1}) for y = 1, t, t²
    /// at any step ratio (the order conditions of a second-order formula).
    #[test]
    fn bdf2_coefficients_are_exact_for_quadratics_at_any_step_ratio() {
        for omega in [0.3, 0.5, 1.0, 1.25, 2.0] {
            let (a0, a1, a2) = bdf2_coefficients(omega);
            let tau = 1.0;
            let (t1, t0, tm) = (tau, 0.0, -tau / omega);
            for (y, dy) in [
                (
                    &(|_: f64| 1.0) as &dyn Fn(f64) -> f64,
                    &(|_: f64| 0.0) as &dyn Fn(f64) -> f64,
                ),
                (&|t| t, &|_| 1.0),
                (&|t| t * t, &|t| 2.0 * t),
            ] {
                let lhs = a0 * y(t1) + a1 * y(t0) + a2 * y(tm);
                assert!((lhs - tau * dy(t1)).abs() < 1e-13, "ω = {omega}: {lhs}");
            }
        }
    }

    /// The indicator is the extrapolation's miss: zero for a motion of constant acceleration
    /// (the extrapolation is exact), and for a constant jerk j at equal steps the closed form
    /// |X(t+τ) − X_p| = (1/6 + 1/4) |j| τ³ = (5/12) |j| τ³ (the motion's jτ³/6, and the
    /// backward-difference acceleration's miss −jτ/2 times τ²/2), so of order 3.
    #[test]
    fn the_step_error_indicator_is_the_extrapolation_miss_of_order_three() {
        use crate::droplet::{initial_droplet, PreviousStep};
        let num = crate::numerics::Numerics::default();
        let d0 = initial_droplet(
            20e-6,
            0.0,
            &|_, _| 3400.0,
            &flight::Material::zirconia(),
            &num,
        )
        .unwrap();
        let h = d0.mesh.min_edge();
        // every node moves along r with x(t) = x₀ + a t²/2 + j t³/6, sampled at −τ, 0, τ
        let state = |a: f64, j: f64, t: f64| -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
            let x = d0
                .mesh
                .x
                .iter()
                .map(|p| [p[0] + 0.5 * a * t * t + j * t.powi(3) / 6.0, p[1]]);
            let v = d0.mesh.x.iter().map(|_| [a * t + 0.5 * j * t * t, 0.0]);
            (x.collect(), v.collect())
        };
        let indicator = |a: f64, j: f64, tau: f64| {
            let (xm, vm) = state(a, j, -tau);
            let (x0, v0) = state(a, j, 0.0);
            let (x1, v1) = state(a, j, tau);
            let mut old = d0.clone();
            old.mesh.x = x0;
            old.v = v0;
            old.previous = Some(std::sync::Arc::new(PreviousStep {
                x: xm,
                v: vm,
                tau_s: tau,
            }));
            let mut new = old.clone();
            new.mesh.x = x1;
            new.v = v1;
            new.in_contact = vec![false; new.v.len()];
            step_error_over_edge(&old, &new, tau).unwrap()
        };
        let tau = 1e-9;
        // the rigid motion moves no edge: h is the mesh's
        assert!(
            indicator(1e9, 0.0, tau) < 1e-12,
            "{:e}",
            indicator(1e9, 0.0, tau)
        );
        let j = 1e18;
        let closed = 5.0 / 12.0 * j * tau.powi(3) / h;
        let e = indicator(0.0, j, tau);
        // round-off of positions ~1e-5 m against a miss of ~4e-10 m: 1e-6 relative
        assert!((e / closed - 1.0).abs() < 1e-5, "{e:e} against {closed:e}");
        assert!((indicator(0.0, j, 2.0 * tau) / e / 8.0 - 1.0).abs() < 1e-5);
    }
}
