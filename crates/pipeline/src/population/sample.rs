//! The population's distributions and its deterministic sampling: particle k's draw depends on
//! the seed and k alone (ChaCha8, stream k), so any shard draws any particle without the
//! others, and a resumed run redraws what it skipped bit for bit.
//!
//! ```text
//! log-normal   ln d ~ N(ln d50_n, σ²), d50_n = d50 (number basis) or d50 exp(−3σ²)
//!              (volume basis: the volume median of a log-normal number distribution,
//!              Hatch–Choate), cut to [min_m, max_m] by rejection
//! sieve        class i with number weight w_i ∝ m_i / ⟨d³⟩_i, d log-uniform within the class,
//!              ⟨d³⟩_i = (b³ − a³) / (3 ln(b/a)) on [a, b]
//! offset       the path's distance from the axis, |c + ε|, ε an isotropic 2D normal of
//!              standard deviation s per direction (a Rice distribution; c = 0: Rayleigh),
//!              E[offset²] = c² + 2s²; or uniform in [min_m, max_m]; or fixed
//! velocity     axial injection speed ~ N(mean, std²) cut to (0, ∞); or the jet's own
//! ```
//!
//! ChaCha8 (`rand_chacha`): a generator whose output is specified (the same numbers on every
//! platform and version), with 2⁶⁴ independent streams; the normal deviates are `rand_distr`'s.

use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// The particle size distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Size {
    LogNormal(LogNormalSize),
    /// Sieve classes with their mass fractions (normalised if they do not sum to 1).
    Sieve(Vec<SieveClass>),
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogNormalSize {
    /// Median diameter (m) on `basis`.
    pub d50_m: f64,
    /// Standard deviation of ln d (the geometric standard deviation is exp σ).
    pub sigma_ln: f64,
    /// `number` (d50 is the number median) or `volume` (the volume median, as a laser
    /// diffraction datasheet gives it).
    pub basis: Basis,
    /// The sieve cut: no particle outside [min_m, max_m].
    pub min_m: f64,
    pub max_m: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Basis {
    Number,
    Volume,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SieveClass {
    pub min_m: f64,
    pub max_m: f64,
    pub mass_fraction: f64,
}

/// The path offset distribution (distance from the jet axis, m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Offset {
    Fixed {
        offset_m: f64,
    },
    Uniform {
        min_m: f64,
        max_m: f64,
    },
    /// Paths spread as an isotropic 2D normal of `std_m` per direction about a point
    /// `centre_m` off the axis.
    #[serde(rename = "gaussian_2d")]
    Gaussian2d {
        centre_m: f64,
        std_m: f64,
    },
}

/// The axial injection speed distribution (m/s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Velocity {
    /// The jet's `injection_velocity_m_s` for every particle.
    Jet,
    Normal {
        mean_m_s: f64,
        std_m_s: f64,
    },
}

/// One particle's draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Draw {
    pub diameter_m: f64,
    pub offset_m: f64,
    /// None: the jet's.
    pub injection_velocity_m_s: Option<f64>,
}

/// Draws before a cut distribution is declared empty (the acceptance is checked at load time,
/// `MIN_ACCEPTANCE`, so that a valid file never reaches it).
const MAX_REJECTIONS: usize = 100_000;
/// Smallest share of a cut distribution's draws that lands inside its cut, checked on
/// `ACCEPTANCE_DRAWS` draws when the file is read: below it the cut holds too little of the
/// distribution to sample (1 in 100: at most ~100 draws a particle on average).
pub const MIN_ACCEPTANCE: f64 = 0.01;
const ACCEPTANCE_DRAWS: usize = 2000;

fn normal(rng: &mut rand_chacha::ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}

impl Size {
    fn draw(&self, rng: &mut rand_chacha::ChaCha8Rng) -> Option<f64> {
        match self {
            Size::LogNormal(l) => {
                let median = match l.basis {
                    Basis::Number => l.d50_m,
                    Basis::Volume => l.d50_m * (-3.0 * l.sigma_ln * l.sigma_ln).exp(),
                };
                (0..MAX_REJECTIONS)
                    .map(|_| median * (l.sigma_ln * normal(rng)).exp())
                    .find(|d| (l.min_m..=l.max_m).contains(d))
            }
            Size::Sieve(classes) => {
                let weights = sieve_number_weights(classes);
                let total: f64 = weights.iter().sum();
                let mut u = rng.random::<f64>() * total;
                let mut i = 0;
                while i + 1 < weights.len() && u >= weights[i] {
                    u -= weights[i];
                    i += 1;
                }
                let c = &classes[i];
                Some(c.min_m * (c.max_m / c.min_m).powf(rng.random::<f64>()))
            }
        }
    }
}

/// Number weight of each sieve class: its mass fraction over its mean d³ (d log-uniform in
/// the class).
pub fn sieve_number_weights(classes: &[SieveClass]) -> Vec<f64> {
    classes
        .iter()
        .map(|c| c.mass_fraction / mean_cube_log_uniform(c.min_m, c.max_m))
        .collect()
}

/// ⟨d³⟩ of d log-uniform on [a, b]: (b³ − a³)/(3 ln(b/a)).
pub fn mean_cube_log_uniform(a: f64, b: f64) -> f64 {
    if (b / a - 1.0).abs() < 1e-12 {
        return a * a * a;
    }
    (b * b * b - a * a * a) / (3.0 * (b / a).ln())
}

impl Offset {
    fn draw(&self, rng: &mut rand_chacha::ChaCha8Rng) -> f64 {
        match *self {
            Offset::Fixed { offset_m } => offset_m,
            Offset::Uniform { min_m, max_m } => min_m + (max_m - min_m) * rng.random::<f64>(),
            Offset::Gaussian2d { centre_m, std_m } => {
                let (x, y) = (centre_m + std_m * normal(rng), std_m * normal(rng));
                // held inside flight's range (`validate` keeps the odds of a clip below 1e-5)
                x.hypot(y).min(flight::jet::MAX_OFFSET_M)
            }
        }
    }
}

impl Velocity {
    fn draw(&self, rng: &mut rand_chacha::ChaCha8Rng) -> Option<Option<f64>> {
        match *self {
            Velocity::Jet => Some(None),
            Velocity::Normal { mean_m_s, std_m_s } => (0..MAX_REJECTIONS)
                .map(|_| mean_m_s + std_m_s * normal(rng))
                .find(|v| *v > 0.0)
                .map(Some),
        }
    }
}

/// The sampling of a population: its distributions and seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampler {
    pub size: Size,
    pub offset: Offset,
    pub velocity: Velocity,
    pub seed: u64,
}

impl Sampler {
    /// Particle k's draw: size, then offset, then velocity, from stream k of the seed.
    pub fn draw(&self, k: u64) -> Draw {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(k);
        let diameter_m = self
            .size
            .draw(&mut rng)
            .expect("acceptance checked when the file was read");
        let offset_m = self.offset.draw(&mut rng);
        let injection_velocity_m_s = self
            .velocity
            .draw(&mut rng)
            .expect("acceptance checked when the file was read");
        Draw {
            diameter_m,
            offset_m,
            injection_velocity_m_s,
        }
    }

    /// Checks every parameter, naming its field and accepted range, and that the cuts keep at
    /// least `MIN_ACCEPTANCE` of their distributions.
    pub fn validate(&self) -> Result<(), String> {
        let range = |field: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(format!("field `{field}` = {v}: accepted [{lo}, {hi}]"))
            }
        };
        match &self.size {
            Size::LogNormal(l) => {
                range("size.log_normal.d50_m", l.d50_m, 1e-6, 1e-3)?;
                range("size.log_normal.sigma_ln", l.sigma_ln, 0.0, 2.0)?;
                range("size.log_normal.min_m", l.min_m, 1e-6, 1e-3)?;
                range("size.log_normal.max_m", l.max_m, l.min_m, 1e-3)?;
            }
            Size::Sieve(classes) => {
                if classes.is_empty() {
                    return Err("field `size.sieve`: accepted a non-empty list of classes".into());
                }
                for (i, c) in classes.iter().enumerate() {
                    range(&format!("size.sieve[{i}].min_m"), c.min_m, 1e-6, 1e-3)?;
                    range(&format!("size.sieve[{i}].max_m"), c.max_m, c.min_m, 1e-3)?;
                    range(
                        &format!("size.sieve[{i}].mass_fraction"),
                        c.mass_fraction,
                        0.0,
                        1.0,
                    )?;
                }
                if classes.iter().map(|c| c.mass_fraction).sum::<f64>() <= 0.0 {
                    return Err("field `size.sieve`: the mass fractions sum to 0".into());
                }
            }
        }
        let max = flight::jet::MAX_OFFSET_M;
        match self.offset {
            Offset::Fixed { offset_m } => {
                range("injection.offset_m.fixed.offset_m", offset_m, 0.0, max)?
            }
            Offset::Uniform { min_m, max_m } => {
                range("injection.offset_m.uniform.min_m", min_m, 0.0, max)?;
                range("injection.offset_m.uniform.max_m", max_m, min_m, max)?;
            }
            Offset::Gaussian2d { centre_m, std_m } => {
                range(
                    "injection.offset_m.gaussian_2d.centre_m",
                    centre_m,
                    0.0,
                    max,
                )?;
                // five standard deviations inside the largest offset flight accepts: a draw
                // beyond it has odds below 1e-5 (the 2D normal's tail e^{-25/2})
                range(
                    "injection.offset_m.gaussian_2d.std_m",
                    std_m,
                    0.0,
                    (max - centre_m) / 5.0,
                )?;
            }
        }
        if let Velocity::Normal { mean_m_s, std_m_s } = self.velocity {
            range(
                "injection.velocity_m_s.normal.mean_m_s",
                mean_m_s,
                0.1,
                500.0,
            )?;
            range("injection.velocity_m_s.normal.std_m_s", std_m_s, 0.0, 500.0)?;
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(u64::MAX);
        if let Size::LogNormal(l) = &self.size {
            let probe = Size::LogNormal(LogNormalSize {
                min_m: 0.0,
                max_m: f64::INFINITY,
                ..l.clone()
            });
            let inside = (0..ACCEPTANCE_DRAWS)
                .filter_map(|_| probe.draw(&mut rng))
                .filter(|d| (l.min_m..=l.max_m).contains(d))
                .count();
            if (inside as f64) < MIN_ACCEPTANCE * ACCEPTANCE_DRAWS as f64 {
                return Err(format!(
                    "field `size.log_normal`: the cut [{}, {}] m holds {inside} of {ACCEPTANCE_DRAWS} draws; accepted a cut that keeps at least {} % of the distribution",
                    l.min_m, l.max_m, 100.0 * MIN_ACCEPTANCE
                ));
            }
        }
        if let Velocity::Normal { mean_m_s, std_m_s } = self.velocity {
            if mean_m_s < -2.0 * std_m_s {
                return Err(format!("field `injection.velocity_m_s.normal`: mean {mean_m_s} m/s is more than 2 standard deviations below 0; accepted a distribution mostly above 0"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampler(size: Size, offset: Offset) -> Sampler {
        Sampler {
            size,
            offset,
            velocity: Velocity::Jet,
            seed: 42,
        }
    }

    fn log_normal(basis: Basis, cut: (f64, f64)) -> Size {
        Size::LogNormal(LogNormalSize {
            d50_m: 40e-6,
            sigma_ln: 0.3,
            basis,
            min_m: cut.0,
            max_m: cut.1,
        })
    }

    const N: u64 = 20_000;

    /// Mean and variance of a sample.
    fn moments(x: &[f64]) -> (f64, f64) {
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        (
            mean,
            x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0),
        )
    }

    /// The same seed and index give the same draw, whatever was drawn before; other indices
    /// and seeds differ.
    #[test]
    fn a_draw_depends_on_the_seed_and_its_index_alone() {
        let s = sampler(
            log_normal(Basis::Number, (1e-6, 1e-3)),
            Offset::Gaussian2d {
                centre_m: 0.001,
                std_m: 0.002,
            },
        );
        let forward: Vec<Draw> = (0..50).map(|k| s.draw(k)).collect();
        let backward: Vec<Draw> = (0..50).rev().map(|k| s.draw(k)).collect();
        assert!(forward.iter().eq(backward.iter().rev()));
        assert_ne!(s.draw(0), s.draw(1));
        assert_ne!(
            s.draw(0),
            Sampler {
                seed: 43,
                ..s.clone()
            }
            .draw(0)
        );
    }

    /// ln d of the uncut log-normal has mean ln d50 (number basis) or ln d50 − 3σ² (volume
    /// basis) and variance σ², each within 4 standard errors of N = 20,000 draws (σ/√N for the
    /// mean, σ²√(2/(N−1)) for the variance).
    #[test]
    fn log_normal_moments_match_within_the_sampling_error() {
        let sigma: f64 = 0.3;
        for (basis, shift) in [(Basis::Number, 0.0), (Basis::Volume, -3.0 * sigma * sigma)] {
            let s = sampler(
                log_normal(basis, (1e-6, 1e-3)),
                Offset::Fixed { offset_m: 0.0 },
            );
            let ln: Vec<f64> = (0..N).map(|k| s.draw(k).diameter_m.ln()).collect();
            let (mean, var) = moments(&ln);
            let want = (40e-6f64).ln() + shift;
            assert!(
                (mean - want).abs() < 4.0 * sigma / (N as f64).sqrt(),
                "{basis:?}: {mean} vs {want}"
            );
            let se_var = sigma * sigma * (2.0 / (N as f64 - 1.0)).sqrt();
            assert!(
                (var - sigma * sigma).abs() < 4.0 * se_var,
                "{basis:?}: {var}"
            );
        }
        // the cut holds: nothing outside 30-50 µm
        let cut = sampler(
            log_normal(Basis::Number, (30e-6, 50e-6)),
            Offset::Fixed { offset_m: 0.0 },
        );
        assert!((0..2000).all(|k| (30e-6..=50e-6).contains(&cut.draw(k).diameter_m)));
    }

    /// The sampled mass in each sieve class (Σ d³ there over Σ d³) is its mass fraction, within
    /// 4 standard errors estimated from the sample itself (the ratio estimator's delta method).
    #[test]
    fn sieve_classes_get_their_mass_fractions_within_the_sampling_error() {
        let classes = vec![
            SieveClass {
                min_m: 20e-6,
                max_m: 32e-6,
                mass_fraction: 0.2,
            },
            SieveClass {
                min_m: 32e-6,
                max_m: 45e-6,
                mass_fraction: 0.5,
            },
            SieveClass {
                min_m: 45e-6,
                max_m: 63e-6,
                mass_fraction: 0.3,
            },
        ];
        let s = sampler(
            Size::Sieve(classes.clone()),
            Offset::Fixed { offset_m: 0.0 },
        );
        let d: Vec<f64> = (0..N).map(|k| s.draw(k).diameter_m).collect();
        let v: Vec<f64> = d.iter().map(|d| d * d * d).collect();
        let total: f64 = v.iter().sum();
        for c in &classes {
            let inside: Vec<f64> = d
                .iter()
                .zip(&v)
                .map(|(d, v)| {
                    if (c.min_m..c.max_m).contains(d) {
                        *v
                    } else {
                        0.0
                    }
                })
                .collect();
            let share = inside.iter().sum::<f64>() / total;
            // delta method for the ratio Σ y / Σ v, y the class's volumes
            let n = N as f64;
            let mean_v = total / n;
            let resid: Vec<f64> = inside.iter().zip(&v).map(|(y, v)| y - share * v).collect();
            let se = (moments(&resid).1 / n).sqrt() / mean_v;
            assert!(
                (share - c.mass_fraction).abs() < 4.0 * se,
                "{c:?}: {share} ± {se}"
            );
        }
    }

    /// The 2D normal spread about a point c off the axis: E[offset²] = c² + 2s², and about the
    /// axis (Rayleigh) E[offset] = s √(π/2), each within 4 standard errors; a uniform band
    /// has mean (a + b)/2.
    #[test]
    fn offset_moments_match_the_rice_rayleigh_and_uniform_laws() {
        let size = log_normal(Basis::Number, (1e-6, 1e-3));
        let n = N as f64;
        for (c, s) in [(0.0, 0.002), (0.003, 0.001)] {
            let smp = sampler(
                size.clone(),
                Offset::Gaussian2d {
                    centre_m: c,
                    std_m: s,
                },
            );
            let r: Vec<f64> = (0..N).map(|k| smp.draw(k).offset_m).collect();
            let r2: Vec<f64> = r.iter().map(|r| r * r).collect();
            let (m2, v2) = moments(&r2);
            assert!(
                (m2 - (c * c + 2.0 * s * s)).abs() < 4.0 * (v2 / n).sqrt(),
                "{c} {s}: {m2}"
            );
            if c == 0.0 {
                let (m, v) = moments(&r);
                let want = s * (std::f64::consts::PI / 2.0).sqrt();
                assert!((m - want).abs() < 4.0 * (v / n).sqrt(), "{m} vs {want}");
            }
        }
        let band = sampler(
            size,
            Offset::Uniform {
                min_m: 0.001,
                max_m: 0.005,
            },
        );
        let (m, v) = moments(&(0..N).map(|k| band.draw(k).offset_m).collect::<Vec<_>>());
        assert!((m - 0.003).abs() < 4.0 * (v / n).sqrt());
    }

    /// A cut that keeps almost nothing of its distribution is refused when the file is read,
    /// naming the field.
    #[test]
    fn a_cut_outside_the_distribution_is_refused() {
        let s = sampler(
            log_normal(Basis::Number, (200e-6, 300e-6)),
            Offset::Fixed { offset_m: 0.0 },
        );
        let e = s.validate().unwrap_err();
        assert!(e.contains("size.log_normal"), "{e}");
        assert!(sampler(
            log_normal(Basis::Number, (20e-6, 60e-6)),
            Offset::Fixed { offset_m: 0.0 }
        )
        .validate()
        .is_ok());
    }
}
