//! The thermal solver emulated over the population's own draws: ξ and t_es of `fem-thermal` on
//! a tensor grid in (ln d, path offset), interpolated bilinearly, each cell trusted only where a
//! solver run at its centre measured the interpolation's error.
//!
//! ```text
//! nodes      u_i = ln d_lo + i (ln d_hi − ln d_lo)/(n_d − 1),  x_j likewise on [x_lo, x_hi]
//!            [d_lo, d_hi]: the smallest and largest of QUANTILE_DRAWS of the population's
//!            own draws; [x_lo, x_hi]: the smallest and the OFFSET_QUANTILE quantile (the
//!            outermost paths, whose particles arrive solid and skip the impact, left out)
//! value      f(u, x) = Σ_corners w f_corner,  w the bilinear weights     (f = ξ, t_es)
//! cell error e = f_interp(centre)/ξ_fem(centre) − 1     (one solver run per cell)
//! bound      b = max(EMULATOR_BOUND_FACTOR |e|, EMULATOR_MIN_BOUND)   (2 and 4 %)
//! trusted    no corner and not the centre failed, and b ≤ the population's impact tolerance
//! ```
//! A grid point where the particle arrives solid counts as ξ = 1, t_es = 0: nothing spreads
//! and nothing is left to freeze, the limit the solver's values approach as the melted
//! fraction goes to 0 (ξ 1.01-1.03 at melted fractions 0.2-0.6 on the jet's outer paths), so
//! the cells along the edge of the melting region are interpolated and measured like the
//! others. A particle that itself arrives solid never reaches the emulator (`row`). The bound
//! is ξ's; t_es is interpolated alongside and carries none of its own.
//! The interpolation error of a bilinear interpolant is O(h²) (h the cell size): for f with
//! constant second derivatives it is largest at the centre, −(h_u² f_uu + h_x² f_xx)/8, hence a
//! centre run measures it; `EMULATOR_BOUND_FACTOR` covers cells where the curvature varies, and
//! the population's check (`check`) reruns emulated particles with the solver to show it does.
//! Particles outside the grid or in an untrusted cell take the usual `auto` path (`row`).
//!
//! Offered only when every particle flies with the jet's injection speed (the grid is 2D), the
//! impact model is `auto`, and `emulator` is not switched off in the file.

use super::file::Population;
use super::row::{Row, State};
use super::sample::Draw;
use crate::run::{io_failure, Failure};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Draws whose extremes the grid spans: a particle outside them (about 1 in 20,000) takes
/// `auto`, which is a solver run for most of the jet's particles.
const QUANTILE_DRAWS: u64 = 20_000;
/// The outermost path the grid spans, as a quantile of the drawn offsets: beyond it lies the
/// last 0.5 % of the paths, the coldest, whose particles mostly arrive solid (no impact run);
/// spanning them would spend a fifth of the grid on solid points (the shipped powder: 8.2 mm
/// against 10.5 mm for the largest draw).
pub const OFFSET_QUANTILE: f64 = 0.995;
/// The stated bound over the measured centre error: the centre is where a bilinear
/// interpolant's error is largest when the curvature is constant; twice covers a curvature
/// that varies by a factor two across the cell.
pub const EMULATOR_BOUND_FACTOR: f64 = 2.0;
/// Least stated bound: what a cell whose centre run agreed with its interpolant to within
/// 1 % may still miss elsewhere. The held-out study (`data/populations/zro2-20-60um-check40.json`:
/// 40 emulated particles of the shipped powder rerun with the solver,
/// `data/studies/population-check40.csv`) found errors of 2.6-3.9 % in three cells whose centre
/// had put the bound at the earlier least 2 % (the solver's own spread under a round-off change
/// of its input, `impact::physics::reduced::FEM_MAX_REYNOLDS`), and none beyond its bound
/// elsewhere (the largest 8.4 % against 18.5 %; error over bound: median 0.30, 90 % 0.83): 4 %
/// holds all 40.
pub const EMULATOR_MIN_BOUND: f64 = 0.04;

/// The stored grid's format, part of its identity: 2 since its samples record a splash (a
/// grid stored before is built again, not read with every point taken as unsplashed); 3 since
/// the flow step's default scheme is BDF2 (the identity holds the settings given, not the
/// solver's defaults, so a grid of the former backward-Euler solver would be read as this one's);
/// 4 since the heat solves factorise simplicial (`heat_factorization = auto`); 5 since a run
/// stops at its first free sheet (`sheet = stop-at-splash`), so a splashed point has no ξ.
pub const GRID_FORMAT: u32 = 5;

/// The grid's size (`emulator` in the population file).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmulatorSettings {
    /// Nodes in ln d and in the path offset (each 2 to 40; 0 in either switches it off).
    pub nodes_diameter: usize,
    pub nodes_offset: usize,
}

impl Default for EmulatorSettings {
    /// 6 × 9 nodes and 40 centres: 94 solver runs (4-6 min on two cores for the shipped
    /// powder). On 5 × 7 over the same powder, 5 of its 24 cells measured errors beyond the
    /// default tolerance or a failed run (`pipeline population`, emulator.json), and their
    /// particles, a fifth of the powder, fell back to a solver run each.
    fn default() -> Self {
        EmulatorSettings {
            nodes_diameter: 6,
            nodes_offset: 9,
        }
    }
}

impl EmulatorSettings {
    pub fn is_on(&self) -> bool {
        self.nodes_diameter > 0 && self.nodes_offset > 0
    }

    /// Solver runs of the grid: its nodes and its cells' centres.
    pub fn solver_runs(&self) -> usize {
        self.nodes_diameter * self.nodes_offset
            + self.nodes_diameter.saturating_sub(1) * self.nodes_offset.saturating_sub(1)
    }

    pub fn validate(&self) -> Result<(), String> {
        for (k, v) in [
            ("emulator.nodes_diameter", self.nodes_diameter),
            ("emulator.nodes_offset", self.nodes_offset),
        ] {
            if v == 1 || v > 40 {
                return Err(format!(
                    "field `{k}` = {v}: accepted 2 to 40 (0 switches the emulator off)"
                ));
            }
        }
        Ok(())
    }
}

/// A solver run at one point of the grid: ξ and t_es (1 and 0 where the particle arrives
/// solid; none where a stage failed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub diameter_m: f64,
    pub offset_m: f64,
    pub solid: bool,
    pub xi: Option<f64>,
    pub t_es_s: Option<f64>,
    /// Whether the solver's lamella fragmented there (a splash): its ξ is round-off chaotic
    /// (the shipped powder's 43 µm grid point 0.54 mm off the axis: ξ 4.02 and 3.56 under two
    /// builds whose arithmetic differs in round-off), so a cell holding such a point is not
    /// trusted whatever its centre measured.
    #[serde(default)]
    pub splashed: bool,
    /// The diagnostic of a failed run.
    pub failed: Option<String>,
    /// The run's wall time (s: flight and impact), for the cost of the grid.
    #[serde(default)]
    pub wall_s: f64,
}

impl Sample {
    /// Why a cell holding this point cannot be emulated (a failed run, a splash), if so.
    fn unusable(&self) -> Option<String> {
        self.failed.clone().or_else(|| {
            self.splashed.then(|| {
                format!(
                    "the thermal solver's lamella fragments at the grid point d = {:.1} µm, {:.2} mm off the axis: a splash, whose ξ is round-off chaotic",
                    1e6 * self.diameter_m,
                    1e3 * self.offset_m
                )
            })
        })
    }
}

/// What the emulator says of a particle.
#[derive(Debug, Clone, PartialEq)]
pub enum Answer {
    /// ξ, t_es and the cell's stated bound.
    Emulated {
        xi: f64,
        t_es_s: Option<f64>,
        bound: f64,
    },
    /// The solver failed, or splashed, at a grid point of the particle's cell (why).
    SolverUnusableInCell(String),
    /// Outside the grid, or in a cell whose measured error is beyond the tolerance.
    NotCovered,
}

/// The grid, its solver runs and each cell's measured error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Emulator {
    pub ln_d: Vec<f64>,
    pub x: Vec<f64>,
    /// Node samples, index i_d · n_x + i_x.
    pub nodes: Vec<Sample>,
    /// Centre samples, index i_d · (n_x − 1) + i_x, and each cell's stated bound (None:
    /// not trusted).
    pub centres: Vec<Sample>,
    pub bounds: Vec<Option<f64>>,
}

/// Bilinear interpolation on the unit square of the four corner values (f00 at (0, 0), f10 at
/// (1, 0), ...).
pub fn bilinear(f00: f64, f10: f64, f01: f64, f11: f64, s: f64, t: f64) -> f64 {
    (1.0 - s) * ((1.0 - t) * f00 + t * f01) + s * ((1.0 - t) * f10 + t * f11)
}

/// The cell of `v` on the nodes `n` and its local coordinate in [0, 1], if inside.
fn locate(n: &[f64], v: f64) -> Option<(usize, f64)> {
    let (lo, hi) = (n[0], n[n.len() - 1]);
    if !(lo..=hi).contains(&v) {
        return None;
    }
    let h = (hi - lo) / (n.len() - 1) as f64;
    let i = (((v - lo) / h).floor() as usize).min(n.len() - 2);
    Some((i, ((v - n[i]) / h).clamp(0.0, 1.0)))
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// The solver's run at (d, x): a row of the population at that point under `fem-thermal`.
fn sample(pop: &Population, full: &impact::io::scene::Prepared, d: f64, x: f64) -> Sample {
    let draw = Draw {
        diameter_m: d,
        offset_m: x,
        injection_velocity_m_s: None,
    };
    let clock = std::time::Instant::now();
    let row: Row = pop.row_at(u64::MAX, &draw, pop.flight.model, full, None);
    let wall_s = clock.elapsed().as_secs_f64();
    let solid = row.state == State::Solid;
    let spread = row.deposited() && row.failed.is_none();
    Sample {
        diameter_m: d,
        offset_m: x,
        solid,
        xi: if solid {
            Some(1.0)
        } else {
            row.xi.filter(|_| spread)
        },
        t_es_s: if solid {
            Some(0.0)
        } else {
            row.t_es_s.filter(|_| spread)
        },
        splashed: row.splashed == Some(true),
        failed: row.failed,
        wall_s,
    }
}

impl Emulator {
    /// Builds the grid over the population's draws and runs the solver at its nodes and
    /// centres (on the current rayon pool).
    pub fn build(pop: &Population, s: EmulatorSettings) -> Emulator {
        let (mut d, mut x): (Vec<f64>, Vec<f64>) = (0..QUANTILE_DRAWS)
            .map(|k| pop.sampler.draw(k))
            .map(|p| (p.diameter_m.ln(), p.offset_m))
            .unzip();
        d.sort_by(f64::total_cmp);
        x.sort_by(f64::total_cmp);
        let q = |v: &[f64], p: f64| super::summary::percentile(v, 100.0 * p);
        let (d_lo, d_hi) = (q(&d, 0.0), q(&d, 1.0));
        let (x_lo, x_hi) = (q(&x, 0.0), q(&x, OFFSET_QUANTILE));
        // a degenerate axis (one size, one path) gets a sliver around its value
        let widen = |lo: f64, hi: f64, by: f64| {
            if hi - lo > by {
                (lo, hi)
            } else {
                ((lo - by).max(0.0), hi + by)
            }
        };
        let (d_lo, d_hi) = widen(d_lo, d_hi, 1e-3);
        let (x_lo, x_hi) = widen(x_lo, x_hi, 1e-5);
        let ln_d = linspace(d_lo, d_hi, s.nodes_diameter);
        let xs = linspace(x_lo, x_hi, s.nodes_offset);
        let full = pop.grid_impact();
        let points: Vec<(f64, f64)> = ln_d
            .iter()
            .flat_map(|u| xs.iter().map(move |x| (u.exp(), *x)))
            .collect();
        let centres: Vec<(f64, f64)> = ln_d
            .windows(2)
            .flat_map(|u| {
                xs.windows(2)
                    .map(move |x| ((0.5 * (u[0] + u[1])).exp(), 0.5 * (x[0] + x[1])))
            })
            .collect();
        let all: Vec<Sample> = points
            .iter()
            .chain(&centres)
            .collect::<Vec<_>>()
            .par_iter()
            // one run per task: the runs' costs differ by 100× (a splashing near-axis particle
            // 124 s, a 20 µm one 1.4 s), and rayon's default split hands each core half the
            // list, never split again unless stolen: the grid's 505 s of runs took 331 s on two
            // cores, the first half's sum, against 253 s for the best split
            .with_max_len(1)
            .map(|(d, x)| sample(pop, &full, *d, *x))
            .collect();
        let (nodes, centres) = all.split_at(points.len());
        let mut e = Emulator {
            ln_d,
            x: xs,
            nodes: nodes.to_vec(),
            centres: centres.to_vec(),
            bounds: vec![],
        };
        e.bounds = e.cell_bounds(pop.tolerance.impact);
        e
    }

    fn node(&self, i: usize, j: usize) -> &Sample {
        &self.nodes[i * self.x.len() + j]
    }

    /// The four corners of cell (i, j) interpolated at (s, t), for `f`.
    fn interpolate(
        &self,
        i: usize,
        j: usize,
        s: f64,
        t: f64,
        f: impl Fn(&Sample) -> Option<f64>,
    ) -> Option<f64> {
        Some(bilinear(
            f(self.node(i, j))?,
            f(self.node(i + 1, j))?,
            f(self.node(i, j + 1))?,
            f(self.node(i + 1, j + 1))?,
            s,
            t,
        ))
    }

    /// The solver runs of cell (i, j): its four corners and its centre.
    fn cell_points(&self, i: usize, j: usize) -> [&Sample; 5] {
        [
            self.node(i, j),
            self.node(i + 1, j),
            self.node(i, j + 1),
            self.node(i + 1, j + 1),
            &self.centres[i * (self.x.len() - 1) + j],
        ]
    }

    /// Each cell's stated bound, if it is trusted at `tolerance`.
    pub fn cell_bounds(&self, tolerance: f64) -> Vec<Option<f64>> {
        let nx = self.x.len() - 1;
        (0..self.ln_d.len() - 1)
            .flat_map(|i| (0..nx).map(move |j| (i, j)))
            .map(|(i, j)| {
                let c = &self.centres[i * nx + j];
                if self
                    .cell_points(i, j)
                    .iter()
                    .any(|p| p.unusable().is_some())
                {
                    return None;
                }
                let xi = self.interpolate(i, j, 0.5, 0.5, |s| s.xi)?;
                let e = xi / c.xi? - 1.0;
                let b = (EMULATOR_BOUND_FACTOR * e.abs()).max(EMULATOR_MIN_BOUND);
                (b <= tolerance).then_some(b)
            })
            .collect()
    }

    /// What the emulator gives at (d, x).
    pub fn at(&self, d: f64, x: f64) -> Answer {
        let (Some((i, s)), Some((j, t))) = (locate(&self.ln_d, d.ln()), locate(&self.x, x)) else {
            return Answer::NotCovered;
        };
        let nx = self.x.len() - 1;
        if let Some(why) = self.cell_points(i, j).iter().find_map(|p| p.unusable()) {
            return Answer::SolverUnusableInCell(why);
        }
        let (Some(bound), Some(xi)) = (
            self.bounds[i * nx + j],
            self.interpolate(i, j, s, t, |n| n.xi),
        ) else {
            return Answer::NotCovered;
        };
        Answer::Emulated {
            xi,
            t_es_s: self.interpolate(i, j, s, t, |n| n.t_es_s),
            bound,
        }
    }

    /// Cells trusted, of all.
    pub fn trusted(&self) -> (usize, usize) {
        (
            self.bounds.iter().filter(|b| b.is_some()).count(),
            self.bounds.len(),
        )
    }

    /// The emulator in `OUT/emulator.json` if it is this population's grid (`grid_identity`:
    /// another tolerance or N reuses it), its cells trusted at this population's tolerance.
    pub fn load(pop: &Population, out: &Path) -> Option<Emulator> {
        let text = std::fs::read_to_string(out.join(EMULATOR_FILE)).ok()?;
        let stored: Stored = serde_json::from_str(&text).ok()?;
        let mut e = (stored.identity == pop.grid_identity).then_some(stored.emulator)?;
        e.bounds = e.cell_bounds(pop.tolerance.impact);
        Some(e)
    }

    /// The stored emulator (`load`), else one built and written into `out`.
    pub fn load_or_build(
        pop: &Population,
        s: EmulatorSettings,
        out: &Path,
    ) -> Result<Emulator, Failure> {
        if let Some(e) = Emulator::load(pop, out) {
            return Ok(e);
        }
        let stored = Stored {
            schema: "splat.population-emulator/1".into(),
            identity: pop.grid_identity.clone(),
            emulator: Emulator::build(pop, s),
        };
        let path = out.join(EMULATOR_FILE);
        let _writing = crate::interrupt::writing();
        crate::run::write_json(&stored, &path).map_err(io_failure)?;
        Ok(stored.emulator)
    }
}

/// Where a population's emulator is kept in its output directory.
const EMULATOR_FILE: &str = "emulator.json";

/// `OUT/emulator.json`: the grid and the identity of what it depends on.
#[derive(Serialize, Deserialize)]
struct Stored {
    schema: String,
    identity: String,
    emulator: Emulator,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bilinear interpolation reproduces f = a + b s + c t + d s t exactly, and on
    /// f = sin(u) cos(x) over a grid of n × n cells its largest error at the cell centres
    /// falls as h²: the observed order between n = 8, 16, 32 is 2 within 0.1.
    #[test]
    fn bilinear_interpolation_is_exact_on_bilinear_functions_and_second_order() {
        let f = |s: f64, t: f64| 1.0 + 2.0 * s - 3.0 * t + 0.5 * s * t;
        for (s, t) in [(0.3, 0.7), (0.0, 1.0), (0.5, 0.5)] {
            let v = bilinear(f(0.0, 0.0), f(1.0, 0.0), f(0.0, 1.0), f(1.0, 1.0), s, t);
            assert!((v - f(s, t)).abs() < 1e-14);
        }
        let g = |u: f64, x: f64| u.sin() * x.cos();
        let err = |n: usize| {
            let nodes = linspace(0.0, 1.0, n + 1);
            let h = 1.0 / n as f64;
            let mut worst: f64 = 0.0;
            for i in 0..n {
                for j in 0..n {
                    let (u, x) = (nodes[i], nodes[j]);
                    let v = bilinear(g(u, x), g(u + h, x), g(u, x + h), g(u + h, x + h), 0.5, 0.5);
                    worst = worst.max((v - g(u + 0.5 * h, x + 0.5 * h)).abs());
                }
            }
            worst
        };
        let (e8, e16, e32) = (err(8), err(16), err(32));
        for (a, b) in [(e8, e16), (e16, e32)] {
            let order = (a / b).log2();
            assert!((order - 2.0).abs() < 0.1, "order {order}");
        }
    }

    /// A point is found in its cell with its local coordinate; outside the nodes it is not.
    #[test]
    fn a_point_is_located_in_its_cell() {
        let n = linspace(1.0, 3.0, 5);
        assert_eq!(locate(&n, 1.75), Some((1, 0.5)));
        assert_eq!(locate(&n, 3.0), Some((3, 1.0)));
        assert_eq!(locate(&n, 0.99), None);
    }

    /// A 2 × 3 grid of two cells, ξ = 2 everywhere (the centres agree exactly): both cells
    /// are trusted at the least bound, until one corner of the second cell splashed; then that
    /// cell is untrusted and its particles are told why, the first still answers.
    #[test]
    fn a_cell_with_a_splashed_grid_point_is_not_trusted() {
        let point = |d: f64, x: f64| Sample {
            diameter_m: d,
            offset_m: x,
            solid: false,
            xi: Some(2.0),
            t_es_s: Some(1e-5),
            splashed: false,
            failed: None,
            wall_s: 0.0,
        };
        let (ln_d, x) = (
            vec![(20e-6f64).ln(), (40e-6f64).ln()],
            vec![0.0, 1e-3, 2e-3],
        );
        let nodes = ln_d
            .iter()
            .flat_map(|u| x.iter().map(|x| point(u.exp(), *x)))
            .collect();
        let centres = vec![point(28e-6, 0.5e-3), point(28e-6, 1.5e-3)];
        let mut e = Emulator {
            ln_d,
            x,
            nodes,
            centres,
            bounds: vec![],
        };
        e.bounds = e.cell_bounds(0.25);
        assert_eq!(e.bounds, vec![Some(EMULATOR_MIN_BOUND); 2]);
        e.nodes[5].splashed = true; // (40 µm, 2 mm): a corner of the second cell only
        e.bounds = e.cell_bounds(0.25);
        assert_eq!(e.bounds, vec![Some(EMULATOR_MIN_BOUND), None]);
        assert!(matches!(e.at(30e-6, 0.5e-3), Answer::Emulated { .. }));
        match e.at(30e-6, 1.5e-3) {
            Answer::SolverUnusableInCell(why) => assert!(why.contains("a splash"), "{why}"),
            other => panic!("{other:?}"),
        }
    }
}
