//! Inverse flight: the path offset at which a particle arrives with a given melted fraction.
//!
//! The paper chose its partly melted particles' paths: "proper flight paths out of the flame
//! axis were chosen to provide the required extent of the melted region" (Section 4.3). In a
//! jet whose gas temperature falls off the axis, the melted fraction at impact A(r) (volume
//! above the solidus, [`crate::solver::Solution::melted_fraction`]) falls with the offset r
//! from A(0) on the axis to A(r_edge) at the jet's edge ([`crate::jet::Jet::edge_offset_m`]).
//! For a target A* in [A(r_edge), A(0)] the offset solves
//!
//! ```text
//! g(r) = A(r) − A* = 0,    r ∈ [0, r_edge]
//! ```
//!
//! by the Illinois variant of regula falsi (Dowell & Jarratt 1971), which keeps a bracket
//! [r_lo, r_hi] with g(r_lo) ≥ 0 ≥ g(r_hi) and converges superlinearly where g is smooth. A(r)
//! is steep where the particle's centre crosses the solidus; after the first step, a step that
//! would keep more than [`MIN_BRACKET_SHRINK`] of the bracket is replaced by bisection, so the
//! bracket shrinks by at least that factor per run and the search ends within
//! 2 + ln(r_edge / [`MIN_BRACKET_M`]) / ln(1/[`MIN_BRACKET_SHRINK`]) runs (53 for the shipped
//! jet's 27 mm edge). The search stops at |g| ≤ `tolerance` (default
//! [`MELTED_FRACTION_TOLERANCE`]); a bracket narrower than [`MIN_BRACKET_M`] with |g| still
//! larger means A jumps over the target, and the search fails naming the jump.

use serde::{Deserialize, Serialize};

/// |A_found − A*| the search stops at (the required accuracy of the melted fraction).
pub const MELTED_FRACTION_TOLERANCE: f64 = 0.005;

/// A bracket narrower than this (m) with the target still not met means A(r) jumps over the
/// target (10 nm: far below any path a torch can choose, far above the offsets' round-off).
pub const MIN_BRACKET_M: f64 = 1e-8;

/// Bisection replaces a regula-falsi step that leaves more than this fraction of the bracket
/// (one step of bisection halves it; Illinois may crawl along a steep one-sided bracket).
pub const MIN_BRACKET_SHRINK: f64 = 0.75;

/// Runs before giving up: above the bound of the module doc for edges up to the largest
/// accepted offset, 0.1 m (2 + ln(1e7)/ln(4/3) = 58).
pub const MAX_ITERATIONS: usize = 60;

/// How the offset was found: the profile line's `inverse` object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InverseSearch {
    /// The melted fraction asked for.
    pub target_melted_fraction: f64,
    /// The melted fraction at the offset found.
    pub found_melted_fraction: f64,
    /// |found − target| the search stopped at.
    pub tolerance: f64,
    /// Particle runs (evaluations of A(r)), the two bracket ends included.
    pub iterations: usize,
    /// The final bracket [r_lo, r_hi] (m): A(r_lo) ≥ target ≥ A(r_hi).
    pub bracket_m: [f64; 2],
    /// A at the final bracket's ends.
    pub bracket_melted_fraction: [f64; 2],
    /// The range the jet can reach for this particle: [A(r_edge), A(0)].
    pub reachable: [f64; 2],
    /// The search's outer bracket [0, r_edge] (m).
    pub search_range_m: [f64; 2],
}

/// Why no offset was found.
#[derive(Debug, Clone, PartialEq)]
pub enum InverseFailure {
    /// The target lies outside [A(r_edge), A(0)] by more than the tolerance.
    Unreachable { reachable: [f64; 2] },
    /// A(r) jumps over the target between these offsets (m) and fractions.
    Jump { at_m: [f64; 2], melted: [f64; 2] },
    /// No convergence within [`MAX_ITERATIONS`].
    NoConvergence { bracket_m: [f64; 2] },
}

/// Finds r in [0, r_edge] with |A(r) − target| ≤ tolerance for a decreasing A.
///
/// `melted` evaluates A at an offset (one particle run) and hands back whatever the caller keeps
/// of that run (`T`, e.g. its profile); the run at the offset found is returned with the search.
pub fn find_offset<T, E>(
    target: f64,
    tolerance: f64,
    edge_m: f64,
    mut melted: impl FnMut(f64) -> std::result::Result<(f64, T), E>,
) -> std::result::Result<std::result::Result<(T, f64, InverseSearch), InverseFailure>, E> {
    let (a_axis, axis) = melted(0.0)?;
    let (a_edge, edge) = melted(edge_m)?;
    let reachable = [a_edge, a_axis];
    let search = |found: f64, n: usize, lo: (f64, f64), hi: (f64, f64)| InverseSearch {
        target_melted_fraction: target,
        found_melted_fraction: found,
        tolerance,
        iterations: n,
        bracket_m: [lo.0, hi.0],
        bracket_melted_fraction: [lo.1, hi.1],
        reachable,
        search_range_m: [0.0, edge_m],
    };
    let ends = ((0.0, a_axis), (edge_m, a_edge));
    if (a_axis - target).abs() <= tolerance {
        return Ok(Ok((axis, 0.0, search(a_axis, 2, ends.0, ends.1))));
    }
    if (a_edge - target).abs() <= tolerance {
        return Ok(Ok((edge, edge_m, search(a_edge, 2, ends.0, ends.1))));
    }
    if target > a_axis || target < a_edge {
        return Ok(Err(InverseFailure::Unreachable { reachable }));
    }
    // bracket ends (r, A) with A_lo > target > A_hi; g_lo, g_hi are A − target as regula falsi
    // weighs them (Illinois halves the g of an end kept twice in a row)
    let (mut lo, mut hi) = ((0.0, a_axis), (edge_m, a_edge));
    let (mut g_lo, mut g_hi) = (a_axis - target, a_edge - target);
    let mut kept = 0i8; // +1: the low end moved last, −1: the high end
    let mut n = 2;
    while n < MAX_ITERATIONS {
        let width = hi.0 - lo.0;
        if width < MIN_BRACKET_M {
            return Ok(Err(InverseFailure::Jump {
                at_m: [lo.0, hi.0],
                melted: [lo.1, hi.1],
            }));
        }
        let falsi = lo.0 + g_lo / (g_lo - g_hi) * width;
        let shrink = ((falsi - lo.0) / width).max((hi.0 - falsi) / width);
        let r = if shrink > MIN_BRACKET_SHRINK && kept != 0 {
            0.5 * (lo.0 + hi.0)
        } else {
            falsi
        };
        let (a, run) = melted(r)?;
        n += 1;
        let g = a - target;
        if g.abs() <= tolerance {
            return Ok(Ok((run, r, search(a, n, lo, hi))));
        }
        if g > 0.0 {
            lo = (r, a);
            g_lo = g;
            if kept == 1 {
                g_hi *= 0.5;
            }
            kept = 1;
        } else {
            hi = (r, a);
            g_hi = g;
            if kept == -1 {
                g_lo *= 0.5;
            }
            kept = -1;
        }
    }
    Ok(Err(InverseFailure::NoConvergence {
        bracket_m: [lo.0, hi.0],
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    type Found = (f64, f64, InverseSearch);

    fn solve(target: f64, a: impl Fn(f64) -> f64) -> std::result::Result<Found, InverseFailure> {
        find_offset::<f64, ()>(target, MELTED_FRACTION_TOLERANCE, 0.01, |r| Ok((a(r), r))).unwrap()
    }

    /// A smooth decreasing A(r) (a Gaussian-like fall-off): the root to the tolerance, in fewer
    /// runs than bisection's 21.
    #[test]
    fn smooth_fall_off_is_found_faster_than_bisection() {
        let a = |r: f64| (-(r / 0.006f64).powi(2)).exp();
        for target in [0.1, 0.36, 0.83, 0.95] {
            let (run, r, s) = solve(target, a).unwrap();
            assert_eq!(run, r);
            assert!((a(r) - target).abs() <= MELTED_FRACTION_TOLERANCE);
            assert!(s.iterations <= 12, "{target}: {} runs", s.iterations);
            assert!(
                s.bracket_melted_fraction[0] >= target && s.bracket_melted_fraction[1] <= target
            );
        }
    }

    /// A steep step (the centre crossing the solidus over 1 µm): still found, within the bound
    /// the bisection guard gives (module doc: 2 + ln(0.01 m / 10 nm)/ln(4/3) = 50 runs for this
    /// 1 cm edge). Observed 19; Illinois without the guard also takes 19 here: the guard bounds
    /// the worst case, it does not speed this one up.
    #[test]
    fn steep_step_is_found_within_the_bisection_bound() {
        let a = |r: f64| 0.5 * (1.0 - ((r - 0.007) / 1e-6).tanh());
        let (_, r, s) = solve(0.36, a).unwrap();
        assert!((a(r) - 0.36).abs() <= MELTED_FRACTION_TOLERANCE);
        let bound = 2.0 + (0.01f64 / MIN_BRACKET_M).ln() / (1.0 / MIN_BRACKET_SHRINK).ln();
        eprintln!("steep step: {} runs (bound {bound:.0})", s.iterations);
        assert!(s.iterations as f64 <= bound, "{} runs", s.iterations);
    }

    /// A jump over the target is reported as a jump, with the offsets around it.
    #[test]
    fn a_jump_over_the_target_is_named() {
        let a = |r: f64| if r < 0.007 { 0.6 } else { 0.1 };
        match solve(0.36, a) {
            Err(InverseFailure::Jump { at_m, melted }) => {
                assert!(at_m[0] < 0.007 && at_m[1] >= 0.007 && at_m[1] - at_m[0] < MIN_BRACKET_M);
                assert_eq!(melted, [0.6, 0.1]);
            }
            other => panic!("{other:?}"),
        }
    }

    /// Targets above the axis value or below the edge value are unreachable; within the
    /// tolerance of an end, that end is the answer.
    #[test]
    fn targets_outside_the_reachable_range_are_refused() {
        let a = |r: f64| 0.9 - 50.0 * r; // 0.9 on the axis, 0.4 at the edge
        assert_eq!(
            solve(0.95, a).unwrap_err(),
            InverseFailure::Unreachable {
                reachable: [0.4, 0.9]
            }
        );
        assert_eq!(
            solve(0.3, a).unwrap_err(),
            InverseFailure::Unreachable {
                reachable: [0.4, 0.9]
            }
        );
        assert_eq!(solve(0.903, a).unwrap().1, 0.0);
        assert_eq!(solve(0.398, a).unwrap().1, 0.01);
    }
}
