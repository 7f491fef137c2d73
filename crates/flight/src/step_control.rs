//! # Step-size control: the tolerance bounds each step's local error
//!
//! ```text
//! accept a step of size τ if   r = e / tol ≤ 1
//! next (or retried) step       τ' = τ · clamp(SAFETY · r^(−1/q), MIN_FACTOR, max_factor)
//! ```
//!
//! The controller knows no units: `e` and `tol` are in whatever the caller's estimate measures.
//! In flight `e` is the scheme's local error estimate (the largest over the free nodes, kelvin
//! of sensible heat: `StepLimits::tolerance_K`); in impact the flow step's position error over
//! the smallest edge. `q` is the estimate's order in τ (3 for TR-BDF2, 2 for the θ-scheme's estimate). Right
//! after a rejection the step may not grow (`max_factor` 1), which stops reject/accept cycling;
//! a second rejection of the same step shrinks by the order the two tries show (a node crossing
//! a kink of T(H) makes the estimate fall like τ, not τ³). A fixed step (`fixed_step_s`) turns
//! the control off, for convergence studies.
//!
//! What it bounds: the local error of every step, not the error at the end. For this
//! dissipative problem errors made early decay; at loose tolerances the error at the end is far
//! below the tolerance (at the default 80 K: convective sphere ≤ 3.2 K, mostly the 20-cell grid's; the paper's
//! paths ≤ 1.2 K, where the 20 µs step limit holds most steps), at
//! tight ones a few times above it (0.01 K: up to 0.07 K), and it falls like tol^(2/3),
//! 10^(2/3) ≈ 4.6× per decade, as local-error control of a second-order scheme gives (measured
//! 4.3-4.6, asserted in `tests/sphere_convective_carslaw_jaeger.rs`). An error-per-unit-step control
//! (e_K ≤ tol_K τ/T_run, which bounds the sum of the local errors by tol_K) was measured: on the
//! convective sphere it took 7× the steps of this control at equal global error, on the paper's
//! axis case 85×, because its estimate is dominated by surface-node and kink errors that the
//! conduction damps within a few steps.

/// What the controller is given (from [`crate::solver::Settings::step_limits`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepLimits {
    /// Local error each step may make (K).
    pub tolerance_K: f64,
    pub dt_initial_s: f64,
    pub dt_min_s: f64,
    pub dt_max_s: f64,
    /// A fixed step (no control) when set.
    pub fixed_step_s: Option<f64>,
}

/// Fraction of the step the estimate allows that is aimed at (the usual 0.9).
pub const SAFETY: f64 = 0.9;
/// Smallest step ratio from one try to the next.
pub const MIN_FACTOR: f64 = 0.2;
/// Largest growth per accepted step.
pub const MAX_FACTOR: f64 = 2.0;
/// Lowest order a retry assumes for the estimate after two rejections of one step (an estimate
/// that does not fall at all with τ is taken as first order).
pub const MIN_OBSERVED_ORDER: f64 = 1.0;
/// Step ratio after a failed stage solve.
pub const FAILED_SOLVE_FACTOR: f64 = 0.25;

/// The controller's answer for a step of error `e`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// Keep the step; the next one has this size.
    Accept { next_s: f64 },
    /// Redo it with this size.
    Retry { step_s: f64 },
    /// Too large an error at the smallest step allowed: the run cannot continue.
    GiveUp,
}

/// One controller, shared by every operator and scheme (and by impact's flow step).
#[derive(Debug, Clone)]
pub struct StepController {
    /// The local error a step may make, in the estimate's units.
    pub tolerance: f64,
    /// Order q of the estimate e in τ.
    pub order: f64,
    pub dt_min_s: f64,
    pub dt_max_s: f64,
    pub fixed_step_s: Option<f64>,
    pub dt_initial_s: f64,
    just_rejected: bool,
    /// (τ, e) of the last try when it was rejected by its estimate.
    rejected_try: Option<(f64, f64)>,
}

impl StepController {
    pub fn new(limits: &StepLimits, order: f64) -> StepController {
        StepController {
            fixed_step_s: limits.fixed_step_s,
            ..StepController::with_tolerance(
                limits.tolerance_K,
                order,
                limits.dt_initial_s,
                limits.dt_min_s,
                limits.dt_max_s,
            )
        }
    }

    /// A controller of local error `tolerance` (in the estimate's units) for an estimate of
    /// order `order`, steps between `dt_min_s` and `dt_max_s` starting at `dt_initial_s`.
    pub fn with_tolerance(
        tolerance: f64,
        order: f64,
        dt_initial_s: f64,
        dt_min_s: f64,
        dt_max_s: f64,
    ) -> StepController {
        StepController {
            tolerance,
            order,
            dt_min_s,
            dt_max_s,
            fixed_step_s: None,
            dt_initial_s,
            just_rejected: false,
            rejected_try: None,
        }
    }

    /// The first step (s).
    pub fn first_step_s(&self) -> f64 {
        self.fixed_step_s
            .unwrap_or(self.dt_initial_s)
            .min(self.dt_max_s)
    }

    /// Error ratio r of a step: ≤ 1 is within the tolerance.
    pub fn ratio(&self, error: f64) -> f64 {
        error / self.tolerance
    }

    /// Judges a completed step of size `step_s` with estimate `error` (a non-finite estimate
    /// counts as too large).
    pub fn judge(&mut self, step_s: f64, error: f64) -> Verdict {
        if let Some(dt) = self.fixed_step_s {
            return Verdict::Accept { next_s: dt };
        }
        let error = if error.is_nan() { f64::INFINITY } else { error };
        let r = self.ratio(error);
        if r > 1.0 && step_s <= self.dt_min_s {
            return Verdict::GiveUp;
        }
        if r > 1.0 {
            // a second rejection of the same step: shrink by the order the two tries show
            // (a node crossing a kink of T(H) within the step makes the estimate ~τ, not ~τ³)
            let order = match self.rejected_try {
                Some((tau_0, e_0)) if tau_0 > step_s && e_0 > 0.0 && error > 0.0 => {
                    ((e_0 / error).ln() / (tau_0 / step_s).ln())
                        .clamp(MIN_OBSERVED_ORDER, self.order)
                }
                _ => self.order,
            };
            self.just_rejected = true;
            self.rejected_try = Some((step_s, error));
            let f = (SAFETY * r.powf(-1.0 / order)).clamp(MIN_FACTOR, 1.0);
            return Verdict::Retry {
                step_s: (step_s * f).max(self.dt_min_s),
            };
        }
        let cap = if self.just_rejected { 1.0 } else { MAX_FACTOR };
        self.just_rejected = false;
        self.rejected_try = None;
        Verdict::Accept {
            next_s: (step_s * self.factor(r, cap)).clamp(self.dt_min_s, self.dt_max_s),
        }
    }

    /// The step after a failed stage solve, or `None` when the run cannot continue (a fixed
    /// step, or already at `dt_min_s`).
    pub fn after_failed_solve(&mut self, step_s: f64) -> Option<f64> {
        if self.fixed_step_s.is_some() || step_s <= self.dt_min_s {
            return None;
        }
        self.just_rejected = true;
        self.rejected_try = None;
        Some((FAILED_SOLVE_FACTOR * step_s).max(self.dt_min_s))
    }

    fn factor(&self, r: f64, max_factor: f64) -> f64 {
        if r <= 0.0 {
            return max_factor;
        }
        (SAFETY * r.powf(-1.0 / self.order)).clamp(MIN_FACTOR, max_factor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_within_the_tolerance_is_accepted_and_one_above_is_retried_smaller() {
        let limits = StepLimits {
            tolerance_K: 1.0,
            dt_initial_s: 1e-7,
            dt_min_s: 1e-12,
            dt_max_s: 2e-5,
            fixed_step_s: None,
        };
        let mut c = StepController::new(&limits, 3.0);
        // r = 1/8: grows by 0.9 · 8^(1/3) = 1.8
        match c.judge(1e-6, 0.125) {
            Verdict::Accept { next_s } => assert!((next_s - 1.8e-6).abs() < 1e-15),
            v => panic!("{v:?}"),
        }
        // r = 8: τ' = 0.9 τ / 2
        match c.judge(1e-6, 8.0) {
            Verdict::Retry { step_s } => assert!((step_s - 0.45e-6).abs() < 1e-15),
            v => panic!("{v:?}"),
        }
        // the retry still fails with an estimate that fell like τ (8 → 4 over a halving and
        // a bit, below first order): the next try assumes first order, τ'' = 0.9 τ' / 4
        match c.judge(0.45e-6, 4.0) {
            Verdict::Retry { step_s } => {
                let order = ((8.0f64 / 4.0).ln() / (1.0f64 / 0.45).ln()).max(MIN_OBSERVED_ORDER);
                let expected = 0.45e-6 * (0.9 * 4.0f64.powf(-1.0 / order)).max(MIN_FACTOR);
                assert!((step_s - expected).abs() < 1e-15, "{step_s} {expected}");
            }
            v => panic!("{v:?}"),
        }
        // no growth right after a rejection
        match c.judge(1e-7, 1e-9) {
            Verdict::Accept { next_s } => assert!((next_s - 1e-7).abs() < 1e-18),
            v => panic!("{v:?}"),
        }
        // at the smallest step a too-large or NaN estimate ends the run instead of passing
        assert_eq!(c.judge(1e-12, 2.0), Verdict::GiveUp);
        assert_eq!(c.judge(1e-12, f64::NAN), Verdict::GiveUp);
        assert!(matches!(c.judge(1e-6, f64::NAN), Verdict::Retry { .. }));
    }
}
