//! The model hierarchy of the impact stage: closed-form spreading models, the isothermal and
//! the thermal finite-element solver, and the choice `auto` between them (docs/design.md,
//! "Models no more than a scene needs").
//!
//! ```text
//! madejski        3ξ²/We + (ξ/1.2941)⁵/Re = 1                      eq. (1), Re > 100
//! energy-balance  ξ² (3(1 − cos θ_a) + 4 We/√Re + (3/2) We s*) = We + 12
//! fit             ξ = 0.925 Re^0.2                                  eq. (38)
//! decoupled       ξ = max(M Re^0.2 a^{2/5}, (2(1 − a))^{1/3})        eq. (39)-(40)
//! fem-isothermal  the finite-element solver at μ(T₀), no heat
//! fem-thermal     the finite-element solver with heat and solidification
//! ```
//!
//! Each reduced model carries the validity range it was derived or checked for and its error
//! against the thermal solver measured in this repository's studies (the bounds below, rounded
//! up; the study named in each). `auto` takes the cheapest model, in the order above, whose
//! range covers the particle and whose error bound is within the requested relative tolerance;
//! the result line says which model ran and why, with the numbers that decided. The solver's own
//! range is Re ≤ 1500 (below it runs finish and repeat to ≤ 2 % under a 1e-5 change of the
//! viscosity; at Re 3000-5300 they fail in some samples or move by up to 12 %: the model grid,
//! `impact-model-grid.csv`, and Table III n = 10); beyond it, it still runs but the line says so.

use serde::{Deserialize, Serialize};

/// A spreading model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    Madejski,
    EnergyBalance,
    Fit,
    Decoupled,
    FemIsothermal,
    FemThermal,
}

impl Model {
    /// Cheapest first.
    pub const ALL: [Model; 6] = [
        Model::Madejski,
        Model::EnergyBalance,
        Model::Fit,
        Model::Decoupled,
        Model::FemIsothermal,
        Model::FemThermal,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Model::Madejski => "madejski",
            Model::EnergyBalance => "energy-balance",
            Model::Fit => "fit",
            Model::Decoupled => "decoupled",
            Model::FemIsothermal => "fem-isothermal",
            Model::FemThermal => "fem-thermal",
        }
    }

    /// Whether the model is a finite-element run (the rest are closed forms, milliseconds).
    pub fn is_solver(self) -> bool {
        matches!(self, Model::FemIsothermal | Model::FemThermal)
    }

    /// Parses a model name or `auto` (None).
    pub fn parse(s: &str) -> Result<Option<Model>, String> {
        if s == "auto" {
            return Ok(None);
        }
        Model::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .map(Some)
            .ok_or_else(|| {
                format!(
                    "`{s}`: accepted auto, madejski, energy-balance, fit, decoupled, fem-isothermal, fem-thermal"
                )
            })
    }

    /// Relative error of ξ against the thermal solver, from the studies:
    /// - madejski: +39 … +49 % over Table III n = 1-10 (`impact-table3-thermal.csv`; eq. (1) is
    ///   an upper bound: it neglects the flow's shape) → 0.50;
    /// - energy-balance: −23 … −28.5 % over n = 1-10, −21 … −31 % over the fully molten
    ///   particles of the Re grid (`impact-model-grid.csv`; the boundary-layer dissipation
    ///   estimate 4 We/√Re is too large at these Re; it reproduces the α_c effect, n = 5 → 9:
    ///   −5.7 % against the solver's −6.5 %) → 0.32;
    /// - fit: −0.5 … +2.7 % for n = 1-8 and 10, +6.9 % for n = 9 (α_c = 5·10⁶) → 0.07;
    /// - decoupled: +0.1 / −2.2 / +9.7 % for the two-layer a = 1 / 0.83 / 0.36, −3.8 … +15.9 %
    ///   over their core, shell and μ_S variants (`impact-table4.csv`); over the Re grid
    ///   (`impact-model-grid.csv`) −2.0 … +20.9 %, +21.3 % in an earlier run (the solver's own
    ///   spread at a = 0.36 is ±2.6 %); over the particles flown through the jet
    ///   (`impact-flight-fed.csv`, 20-60 µm, both mushy laws) −18.0 … +19.6 % on the fully
    ///   melted ones with a mushy skin (50 µm at 3 mm, paper, d/24: +19.6 %; 40 µm at 2 mm,
    ///   paper, whose rim fragments: −18.0 % at d/24, +11.9 % at d/20) and −16.7 … +15.7 % on
    ///   the partly melted ones with a mushy melt in their range (20 µm at 7 mm, paper: −16.7 %)
    ///   → 0.22;
    /// - fem-isothermal: +0.5 … +1.1 % for n = 1-6, −2.8 % for n = 10
    ///   (`impact-table3-isothermal.csv`) → 0.03.
    pub fn error_bound(self) -> f64 {
        match self {
            Model::Madejski => 0.50,
            Model::EnergyBalance => ENERGY_BALANCE_ERROR_BOUND,
            Model::Fit => 0.07,
            Model::Decoupled => 0.22,
            Model::FemIsothermal => 0.03,
            Model::FemThermal => 0.0,
        }
    }
}

/// What decides the choice: the particle's dimensionless numbers and state. The volume fractions
/// split the sphere three ways: liquid (T ≥ T_L), mushy (T_S ≤ T < T_L, `mushy_fraction`) and
/// solid (T < T_S); melted = liquid + mushy. The result line carries all three
/// (`RegimeRecord`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(into = "RegimeRecord", from = "RegimeRecord")]
pub struct Regime {
    /// ρ V d / μ with μ at the volume-mean temperature of the material at or above the solidus:
    /// the melt's bulk, also for a partly melted particle, whose solid does not spread (the
    /// surface temperature when nothing is melted). The same as at the surface for a uniform or
    /// two-layer particle; for one flown through the jet with a mushy skin it is not: Table IV's
    /// 3.5 mm particle (`impact-table4.csv`, `default-study.csv`) has Re 6.3 at its surface and
    /// 213 in its melt under `paper`, and eq. (40) gives 1.33 with the first, 2.70 with the
    /// second, against the solver's 2.70. Over the jet's fully melted particles with a mushy
    /// skin (`impact-flight-fed.csv`) eq. (40) with this Re is within −18.0 … +19.6 %; with μ at
    /// the surface temperature −78 … −3.5 %, with μ at the mean temperature of the liquid alone
    /// −18 … +54 %.
    pub reynolds: f64,
    /// The μ of `reynolds` (Pa s) …
    pub viscosity_Pa_s: f64,
    /// … at this temperature (K): the melt's volume mean (the surface's when nothing is melted).
    pub viscosity_temperature_K: f64,
    /// ρ V² d / σ.
    pub weber: f64,
    /// Volume fraction above the solidus (the paper's "melted").
    pub melted_fraction: f64,
    /// Volume fraction at or above the liquidus (fully liquid material).
    pub liquid_fraction: f64,
}

/// `Regime` as the result line writes it: its fields and the mushy fraction (read back, the
/// mushy fraction is melted − liquid again; lines without it are accepted).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RegimeRecord {
    pub reynolds: f64,
    pub viscosity_Pa_s: f64,
    pub viscosity_temperature_K: f64,
    pub weber: f64,
    pub melted_fraction: f64,
    pub liquid_fraction: f64,
    #[serde(default)]
    pub mushy_fraction: Option<f64>,
}

impl From<Regime> for RegimeRecord {
    fn from(r: Regime) -> Self {
        RegimeRecord {
            reynolds: r.reynolds,
            viscosity_Pa_s: r.viscosity_Pa_s,
            viscosity_temperature_K: r.viscosity_temperature_K,
            weber: r.weber,
            melted_fraction: r.melted_fraction,
            liquid_fraction: r.liquid_fraction,
            mushy_fraction: Some(r.mushy_fraction()),
        }
    }
}

impl From<RegimeRecord> for Regime {
    fn from(r: RegimeRecord) -> Self {
        Regime {
            reynolds: r.reynolds,
            viscosity_Pa_s: r.viscosity_Pa_s,
            viscosity_temperature_K: r.viscosity_temperature_K,
            weber: r.weber,
            melted_fraction: r.melted_fraction,
            liquid_fraction: r.liquid_fraction,
        }
    }
}

impl Regime {
    /// Volume fraction in the mushy band, T_S ≤ T < T_L: melted − liquid (≥ 0).
    pub fn mushy_fraction(&self) -> f64 {
        (self.melted_fraction - self.liquid_fraction).max(0.0)
    }

    /// Whether `model`'s stated range covers this particle, and the range.
    pub fn covers(&self, model: Model) -> (bool, &'static str) {
        let fully_liquid = self.liquid_fraction >= 1.0 - 1e-9;
        match model {
            Model::Madejski => (
                fully_liquid && self.reynolds > 100.0,
                "fully liquid, Re > 100 (Madejski)",
            ),
            Model::EnergyBalance => (
                fully_liquid && self.reynolds > 100.0 && self.weber > 100.0,
                "fully liquid, Re > 100, We > 100 (Pasandideh-Fard's balance; Table III)",
            ),
            Model::Fit => (
                fully_liquid && (300.0..=5500.0).contains(&self.reynolds),
                "fully liquid, 300 <= Re <= 5500 (Table III, n = 1-10)",
            ),
            Model::Decoupled => {
                let partly = self.melted_fraction < 1.0 - 1e-9;
                let liquid_shell = partly
                    && self.melted_fraction >= 0.3
                    && self.mushy_fraction() <= DECOUPLED_MAX_SHELL_MUSHY_FRACTION;
                let mushy_skin = !partly
                    && !fully_liquid
                    && self.liquid_fraction >= DECOUPLED_MIN_LIQUID_FRACTION;
                let mushy_melt = partly
                    && self.liquid_fraction < DECOUPLED_MIN_LIQUID_FRACTION
                    && self.reynolds <= DECOUPLED_MUSHY_MAX_REYNOLDS
                    && (DECOUPLED_MUSHY_MIN_MELTED_FRACTION..=DECOUPLED_MUSHY_MAX_MELTED_FRACTION)
                        .contains(&self.melted_fraction);
                (
                    (self.reynolds > 100.0 && (liquid_shell || mushy_skin)) || mushy_melt,
                    "Re of the melt > 100 and a liquid shell over a solid core (0.3 <= a < 1, mushy fraction <= 0.01) or a fully melted particle with a mushy skin (liquid fraction 0.01 to 1); or a melt all mushy that does not spread (no liquid, Re <= 1, 0.2 <= a <= 0.7) (Table IV, the model grid, the flight-fed particles)",
                )
            }
            Model::FemIsothermal => (
                fully_liquid && self.reynolds <= FEM_MAX_REYNOLDS,
                "fully liquid (no solidification during spreading), Re <= 1500",
            ),
            Model::FemThermal => (
                self.reynolds <= FEM_MAX_REYNOLDS,
                "Re <= 1500 (Table III n = 1-9, Table IV, the model grid to Re 1000: runs finish and repeat to 2 % under a 1e-5 change of A; at Re 3000-5300 runs fail in some samples or move by up to 12 %, A = 0.2, Re 26,000, crawls)",
            ),
        }
    }
}

/// Least liquid fraction (at or above the liquidus) of a fully melted particle the decoupled
/// model covers (eq. (40) at a = 1, the fit with Re of the melt): with no liquid at all the melt
/// is mushy throughout, spreads by the mushy law alone and eq. (40) misses it by −49.7 …
/// +99.1 % on the rows with Re > 100, all under `krieger-dougherty` (40 µm at 5 mm: the
/// solver's ξ 5.61, Re 264; 50 µm at 5 mm: ξ 1.18, Re 107); with a liquid skin every row is within −18.0 … +19.6 %, the thinnest measured 0.011
/// of the volume (50 µm at 4 mm: −1.6 % under `paper`, +12.9 % under `krieger-dougherty`)
/// (`impact-flight-fed.csv`). Below it a partly melted particle's melt counts as all mushy
/// (`DECOUPLED_MUSHY_MAX_REYNOLDS`).
pub const DECOUPLED_MIN_LIQUID_FRACTION: f64 = 0.01;

/// Largest mushy fraction of a partly melted particle the decoupled model covers as a liquid
/// shell over a solid core: the two-layer particles it was measured on (Table IV, the model
/// grid) have a sharp front, mushy fraction 0. None of the partly melted particles flown through
/// the jet has a liquid shell (`impact-flight-fed.csv`: liquid fraction 0 on every one), so a
/// shell with a mushy band is not measured and not covered.
pub const DECOUPLED_MAX_SHELL_MUSHY_FRACTION: f64 = 0.01;

/// Largest Re of the melt at which the decoupled model covers a partly melted particle whose
/// melt is all mushy: the jet's partly melted particles arrive with a skin re-solidified below
/// the solidus over a mushy interior (`impact-flight-fed.csv`: surface 2705-2876 K, below the 2880 K solidus, no liquid,
/// Re of the melt 0.03-2.7) and do not spread (the solver's ξ 1.002-1.14); within
/// `DECOUPLED_MUSHY_MIN_MELTED_FRACTION`-`DECOUPLED_MUSHY_MAX_MELTED_FRACTION` the largest
/// measured Re is 0.85 (30 µm at 7.25 mm, paper). At Re ≤ 1 and a ≤ 0.7 the melt term of
/// eq. (40) stays below the core term, so the model's ξ is (2(1 − a))^{1/3}, eq. (39), whatever
/// the law; at Re 1-100 no such particle was measured.
pub const DECOUPLED_MUSHY_MAX_REYNOLDS: f64 = 1.0;

/// Least melted fraction at which the decoupled model covers a partly melted particle whose
/// melt is all mushy: eq. (39)'s (2(1 − a))^{1/3} over a particle that does not spread (ξ ≈ 1)
/// grows to +21.8 … +25.0 % at a = 0.02-0.09 and is +13.0 … +15.7 % at a = 0.22-0.27 (40 µm at
/// 7.25 mm: +15.7 %, the largest covered) (`impact-flight-fed.csv`, both laws).
pub const DECOUPLED_MUSHY_MIN_MELTED_FRACTION: f64 = 0.2;

/// Largest melted fraction at which the decoupled model covers a partly melted particle whose
/// melt is all mushy: eq. (39) falls below 1 with a while the particle does not spread, −14.9 …
/// −16.7 % at a = 0.69 (20 µm at 7 mm, paper: −16.7 %, the largest covered), −17.2 … −19.3 % at
/// 0.73, −20.8 … −25.9 % at 0.79 and to −51 % at 0.94 (`impact-flight-fed.csv`, both laws).
pub const DECOUPLED_MUSHY_MAX_MELTED_FRACTION: f64 = 0.7;

/// Largest Reynolds number the finite-element solver is trusted at: every run up to Re 1228
/// (Table IV on axis) finished, and up to 1059 repeated to ≤ 2 % under a 1e-5 change of A; at
/// Re 3000 and 5000 the model grid's runs failed in some samples (remeshed outline crossing
/// itself, inverted elements) or moved by up to 12 % (n = 10: 5.16 against 4.81 under
/// round-off), so the bound sits between.
pub const FEM_MAX_REYNOLDS: f64 = 1500.0;

/// Model `auto` picks for `tolerance` (relative error of ξ), with the reason; when no model's
/// range covers the particle, the thermal solver, said to run outside its range.
pub fn choose(regime: &Regime, tolerance: f64) -> (Model, String) {
    for m in Model::ALL {
        let (covered, range) = regime.covers(m);
        if covered && m.error_bound() <= tolerance {
            return (
                m,
                format!(
                    "auto: the cheapest model covering Re = {:.0}, We = {:.0}, melted fraction {:.2}, liquid fraction {:.2} ({range}) with an error bound {:.0} % within the tolerance {:.1} %",
                    regime.reynolds,
                    regime.weber,
                    regime.melted_fraction,
                    regime.liquid_fraction,
                    100.0 * m.error_bound(),
                    100.0 * tolerance
                ),
            );
        }
    }
    (
        Model::FemThermal,
        format!(
            "auto: no model's range covers Re = {:.0}, melted fraction {:.2} within the tolerance {:.1} %; the thermal solver runs outside its verified range",
            regime.reynolds,
            regime.melted_fraction,
            100.0 * tolerance
        ),
    )
}

/// Madejski's asymptote: ξ → 1.2941 Re^0.2 as We → ∞ (eq. (1)).
pub const MADEJSKI_ASYMPTOTE: f64 = 1.2941;

/// ξ of eq. (1): 3ξ²/We + (ξ/1.2941)⁵/Re = 1, by bisection (the left side increases with ξ).
pub fn madejski_xi(reynolds: f64, weber: f64) -> f64 {
    let f = |x: f64| 3.0 * x * x / weber + (x / MADEJSKI_ASYMPTOTE).powi(5) / reynolds - 1.0;
    let (mut lo, mut hi) = (0.0, MADEJSKI_ASYMPTOTE * reynolds.powf(0.2) * 1.0001);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// ξ of eq. (38).
pub fn fit_xi(reynolds: f64) -> f64 {
    crate::physics::model::PAPER_M * reynolds.powf(0.2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. (1) tends to 1.2941 Re^0.2 as We → ∞ and the root satisfies the equation; the paper's
    /// Table III lists ξ_M = 4.44 for n = 1 (Re 476 in its units, We from Table I: 7193).
    #[test]
    fn madejski_root_satisfies_eq_1_and_its_limit() {
        let x = madejski_xi(476.0, 7193.0);
        assert!((3.0 * x * x / 7193.0 + (x / 1.2941).powi(5) / 476.0 - 1.0).abs() < 1e-12);
        assert!((x - 4.44).abs() < 0.02, "{x}");
        let inf = madejski_xi(1000.0, 1e15);
        assert!((inf / (1.2941 * 1000f64.powf(0.2)) - 1.0).abs() < 1e-6);
    }

    fn regime(reynolds: f64, weber: f64, melted_fraction: f64, liquid_fraction: f64) -> Regime {
        Regime {
            reynolds,
            viscosity_Pa_s: f64::NAN, // not looked at by the choice
            viscosity_temperature_K: f64::NAN,
            weber,
            melted_fraction,
            liquid_fraction,
        }
    }

    /// Every edge of every stated range, with one particle either side of it (a relative step
    /// of 1e-6 in the number that crosses it): inside is covered, outside is not. The edges are
    /// the README's table: Re 100 (madejski, energy-balance, decoupled), We 100
    /// (energy-balance), Re 300 and 5500 (fit), for decoupled a 0.3 and 1 and the shell's mushy
    /// fraction 0.01 (a liquid shell), the liquid fraction 0.01 (a fully melted particle with a
    /// mushy skin), Re 1, a 0.2 and 0.7 and the liquid fraction 0.01 (a mushy melt), Re 1500
    /// (both solvers), and full melting for the fully-liquid models.
    #[test]
    fn every_range_edge_has_a_covered_case_inside_and_an_uncovered_case_outside() {
        let (lo, hi) = (1.0 - 1e-6, 1.0 + 1e-6);
        let liquid = |re: f64, we: f64| regime(re, we, 1.0, 1.0);
        // a liquid shell over a solid core (the two-layer particles)
        let shell = |re: f64, a: f64| regime(re, 1e4, a, a);
        // a fully melted particle whose skin is mushy
        let skin = |re: f64, liquid: f64| regime(re, 1e4, 1.0, liquid);
        // a partly melted particle whose melt is all mushy (the jet's off-axis particles)
        let mushy = |re: f64, a: f64| regime(re, 1e4, a, 0.0);
        // (model, inside, outside)
        let edges: [(Model, Regime, Regime); 23] = [
            (Model::Madejski, liquid(100.0 * hi, 1e4), liquid(100.0, 1e4)),
            (Model::Madejski, liquid(1e3, 1e4), regime(1e3, 1e4, 1.0, lo)),
            (
                Model::EnergyBalance,
                liquid(100.0 * hi, 1e4),
                liquid(100.0, 1e4),
            ),
            (
                Model::EnergyBalance,
                liquid(1e3, 100.0 * hi),
                liquid(1e3, 100.0),
            ),
            (
                Model::EnergyBalance,
                liquid(1e3, 1e4),
                regime(1e3, 1e4, 1.0, lo),
            ),
            (Model::Fit, liquid(300.0, 1e4), liquid(300.0 * lo, 1e4)),
            (Model::Fit, liquid(5500.0, 1e4), liquid(5500.0 * hi, 1e4)),
            (Model::Fit, liquid(1e3, 1e4), regime(1e3, 1e4, 1.0, lo)),
            (Model::Decoupled, shell(1e3, 0.3), shell(1e3, 0.3 * lo)),
            (Model::Decoupled, shell(1e3, lo), shell(1e3, 1.0)),
            (Model::Decoupled, shell(100.0 * hi, 0.5), shell(100.0, 0.5)),
            (
                Model::Decoupled,
                regime(1e3, 1e4, 0.5, 0.5 - 0.01 * lo),
                regime(1e3, 1e4, 0.5, 0.5 - 0.01 * hi),
            ),
            (Model::Decoupled, skin(1e3, 0.01), skin(1e3, 0.01 * lo)),
            (Model::Decoupled, skin(1e3, lo), skin(1e3, 1.0)),
            (Model::Decoupled, skin(100.0 * hi, 0.5), skin(100.0, 0.5)),
            (Model::Decoupled, mushy(1.0, 0.5), mushy(hi, 0.5)),
            (Model::Decoupled, mushy(0.5, 0.2), mushy(0.5, 0.2 * lo)),
            (Model::Decoupled, mushy(0.5, 0.7), mushy(0.5, 0.7 * hi)),
            (
                Model::Decoupled,
                regime(0.5, 1e4, 0.5, 0.01 * lo),
                regime(0.5, 1e4, 0.5, 0.01),
            ),
            (
                Model::FemIsothermal,
                liquid(1500.0, 1e4),
                liquid(1500.0 * hi, 1e4),
            ),
            (
                Model::FemIsothermal,
                liquid(1e3, 1e4),
                regime(1e3, 1e4, 1.0, lo),
            ),
            (
                Model::FemThermal,
                shell(1500.0, 0.5),
                shell(1500.0 * hi, 0.5),
            ),
            (Model::FemThermal, skin(1500.0, 0.5), skin(1500.0 * hi, 0.5)),
        ];
        for (m, inside, outside) in edges {
            assert!(inside.covers(m).0, "{} should cover {inside:?}", m.name());
            assert!(
                !outside.covers(m).0,
                "{} should not cover {outside:?}",
                m.name()
            );
        }
    }

    /// The choice: a loose tolerance takes the cheapest covering model, a tight one the solver;
    /// a partly melted particle never gets a fully-liquid model. The flight-fed states
    /// (`impact-flight-fed.csv`): a fully melted particle with a mushy skin (50 µm at 3 mm,
    /// paper) and a partly melted one with a mushy melt in the covered band (50 µm at 6.5 mm)
    /// get the decoupled model at 0.25 and the solver at 0.1; the 83 % particle's mushy melt is
    /// beyond the band (a > 0.7), and one at Re 6.7 beyond Re 1, so they keep the solver.
    #[test]
    fn auto_takes_the_cheapest_covering_model_within_tolerance() {
        let liquid = regime(529.0, 7193.0, 1.0, 1.0);
        assert_eq!(choose(&liquid, 0.6).0, Model::Madejski);
        assert_eq!(choose(&liquid, 0.08).0, Model::Fit);
        assert_eq!(choose(&liquid, 0.03).0, Model::FemIsothermal);
        assert_eq!(choose(&liquid, 0.01).0, Model::FemThermal);
        let partly = regime(1058.0, 14386.0, 0.36, 0.36);
        assert_eq!(choose(&partly, 0.6).0, Model::Decoupled);
        assert_eq!(choose(&partly, 0.05).0, Model::FemThermal);
        let skin = regime(746.0, 17240.0, 1.0, 0.49);
        assert_eq!(choose(&skin, 0.25).0, Model::Decoupled);
        assert_eq!(choose(&skin, 0.1).0, Model::FemThermal);
        let band = regime(0.23, 17240.0, 0.485, 0.0);
        assert_eq!(choose(&band, 0.25).0, Model::Decoupled);
        assert_eq!(choose(&band, 0.1).0, Model::FemThermal);
        let eighty_three = regime(1.06, 14679.0, 0.825, 0.0);
        assert_eq!(choose(&eighty_three, 1.0).0, Model::FemThermal);
        let mushy = regime(6.7, 14386.0, 0.36, 0.0);
        assert_eq!(choose(&mushy, 1.0).0, Model::FemThermal);
        assert!(choose(&partly, 0.6).1.contains("Re = 1058"));
        // beyond the solver's verified Re only Madejski's loose bound covers a liquid particle;
        // a tight tolerance runs the solver, said to be outside its range
        let fast = regime(26000.0, 7193.0, 1.0, 1.0);
        assert_eq!(choose(&fast, 0.6).0, Model::Madejski);
        let (m, why) = choose(&fast, 0.08);
        assert_eq!(m, Model::FemThermal);
        assert!(why.contains("outside") && !fast.covers(m).0, "{why}");
    }
}

/// Error bound of the energy-balance model against the thermal solver (Table III n = 1-10,
/// `impact-table3-thermal.csv` through `energy_balance_xi`; see `Model::error_bound`).
pub const ENERGY_BALANCE_ERROR_BOUND: f64 = 0.32;

/// The freezing inputs of the energy-balance model.
#[derive(Debug, Clone, Copy)]
pub struct Freezing {
    pub diameter_m: f64,
    pub velocity_m_s: f64,
    /// Temperature of the melt (K).
    pub melt_temperature_K: f64,
    pub material: flight::Material,
    /// Contact heat-transfer coefficient α_c (W/m²K) and substrate temperature T_∞ (K).
    pub alpha_c_W_m2K: f64,
    pub substrate_temperature_K: f64,
}

/// The energy-balance result: ξ, the frozen layer s* = s/d at the end of spreading, and the
/// spreading time t_c = 8d/(3V) it is taken at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EnergyBalance {
    pub xi: f64,
    pub frozen_layer_over_d: f64,
    pub spreading_time_s: f64,
}

/// Energy balance between impact and the end of spreading (Pasandideh-Fard et al.'s form):
///
/// ```text
/// ½ρV² (π/6)d³ + πd²σ = (π/4)D²σ(1 − cos θ_a) + W_visc + ΔE_frozen
/// W_visc     = (π/3) ρ V² d D² / √Re          (dissipation in the boundary layer over t_c)
/// ΔE_frozen  = (π/4) D² s · ½ρV²               (kinetic energy of the layer frozen by t_c)
/// ⇒ ξ² (3(1 − cos θ_a) + 4 We/√Re + (3/2) We s*) = We + 12,   ξ = D/d, s* = s/d
/// ```
///
/// θ_a = 90° (the surface terms are ≲ 1 % of We at We > 1000). The frozen layer grows behind
/// the contact resistance 1/α_c and its own conduction, quasi-steadily, releasing the latent
/// heat and the superheat of the melt:
///
/// ```text
/// ρ q_eff ds/dt = (T_L − T_∞) / (1/α_c + s/k),   q_eff = q_L + c (T_0 − T_L)
/// ⇒ s = (k/α_c) (√(1 + 2 α_c² (T_L − T_∞) t_c / (k ρ q_eff)) − 1),   t_c = 8d/(3V)
/// ```
///
/// (front at the liquidus: below it the melt's viscosity has already risen by orders).
pub fn energy_balance_xi(regime: &Regime, f: &Freezing) -> EnergyBalance {
    let m = &f.material;
    let t_c = 8.0 * f.diameter_m / (3.0 * f.velocity_m_s);
    let q_eff =
        m.latent_heat_J_kg + m.specific_heat_J_kgK * (f.melt_temperature_K - m.liquidus_K).max(0.0);
    let drive = (m.liquidus_K - f.substrate_temperature_K).max(0.0);
    let k = m.conductivity_W_mK;
    let a = f.alpha_c_W_m2K;
    let s =
        (k / a) * ((1.0 + 2.0 * a * a * drive * t_c / (k * m.density_kg_m3 * q_eff)).sqrt() - 1.0);
    let s_star = s / f.diameter_m;
    let we = regime.weber;
    let one_minus_cos = 1.0; // θ_a = 90°
    let xi = ((we + 12.0)
        / (3.0 * one_minus_cos + 4.0 * we / regime.reynolds.sqrt() + 1.5 * we * s_star))
        .sqrt();
    EnergyBalance {
        xi,
        frozen_layer_over_d: s_star,
        spreading_time_s: t_c,
    }
}

/// Time (s) for the quasi-steady front of [`energy_balance_xi`] to freeze a layer of
/// `thickness_m`: the front law ρ q_eff ds/dt = (T_L − T_∞)/(1/α_c + s/k) integrated from s = 0,
///
/// ```text
/// t_es = ρ q_eff / (T_L − T_∞) · (h/α_c + h²/(2k))
/// ```
///
/// the reduced models' solidification time of a splat of mean thickness h (the superheat and
/// the latent heat leave through the contact resistance and the frozen layer; the sensible heat
/// of the frozen layer is left out, small at the Stefan numbers c (T_L − T_∞)/q_L ≲ 1.5 of
/// ceramics on hot substrates). Infinite when the substrate is not below the liquidus.
pub fn freeze_through_s(thickness_m: f64, f: &Freezing) -> f64 {
    let m = &f.material;
    let q_eff =
        m.latent_heat_J_kg + m.specific_heat_J_kgK * (f.melt_temperature_K - m.liquidus_K).max(0.0);
    let drive = m.liquidus_K - f.substrate_temperature_K;
    if drive <= 0.0 {
        return f64::INFINITY;
    }
    let h = thickness_m;
    m.density_kg_m3 * q_eff / drive * (h / f.alpha_c_W_m2K + h * h / (2.0 * m.conductivity_W_mK))
}

#[cfg(test)]
mod energy_balance_tests {
    use super::*;

    /// The front law's time to freeze h has the limits of its two resistances: the contact
    /// alone (α_c h/k ≪ 1), ρ q_eff h/(α_c ΔT), Newton's cooling of a lumped layer; the layer
    /// alone (α_c → ∞), ρ q_eff h²/(2kΔT), the quasi-steady Stefan front; and it inverts the
    /// balance's frozen layer: the time to freeze s(t_c) is t_c.
    #[test]
    fn freeze_through_is_the_lumped_and_the_stefan_limit_and_inverts_the_frozen_layer() {
        let f = freezing(1e6);
        let m = f.material;
        let q_eff = m.latent_heat_J_kg + m.specific_heat_J_kgK * (3400.0 - m.liquidus_K);
        let drive = m.liquidus_K - 1200.0;
        let thin = 1e-9;
        let lumped = m.density_kg_m3 * q_eff * thin / (1e6 * drive);
        assert!((freeze_through_s(thin, &f) / lumped - 1.0).abs() < 1e-3);
        let stiff = freezing(1e15);
        let h = 2e-6;
        let stefan = m.density_kg_m3 * q_eff * h * h / (2.0 * m.conductivity_W_mK * drive);
        assert!((freeze_through_s(h, &stiff) / stefan - 1.0).abs() < 1e-6);
        let regime = Regime {
            reynolds: 529.0,
            viscosity_Pa_s: f64::NAN,
            viscosity_temperature_K: f64::NAN,
            weber: 7193.0,
            melted_fraction: 1.0,
            liquid_fraction: 1.0,
        };
        let eb = energy_balance_xi(&regime, &f);
        let s = eb.frozen_layer_over_d * f.diameter_m;
        assert!((freeze_through_s(s, &f) / eb.spreading_time_s - 1.0).abs() < 1e-9);
        let hot = Freezing {
            substrate_temperature_K: 3000.0,
            ..f
        };
        assert!(freeze_through_s(h, &hot).is_infinite());
    }

    fn freezing(alpha_c: f64) -> Freezing {
        Freezing {
            diameter_m: 20e-6,
            velocity_m_s: 180.0,
            melt_temperature_K: 3400.0,
            material: flight::Material::zirconia(),
            alpha_c_W_m2K: alpha_c,
            substrate_temperature_K: 1200.0,
        }
    }

    /// Limits of the balance: without freezing (α_c → 0) and at We → ∞ it is the boundary-layer
    /// law ξ = Re^¼/2; the frozen layer of a resistance-limited contact (α_c s/k ≪ 1) is
    /// α_c ΔT t_c/(ρ q_eff); freezing faster (larger α_c) spreads less.
    #[test]
    fn energy_balance_limits_and_the_resistance_limited_layer() {
        let regime = Regime {
            reynolds: 529.0,
            viscosity_Pa_s: f64::NAN, // not looked at by the balance
            viscosity_temperature_K: f64::NAN,
            weber: 1e12,
            melted_fraction: 1.0,
            liquid_fraction: 1.0,
        };
        let none = energy_balance_xi(&regime, &freezing(1e-6));
        assert!(
            (none.xi / (0.5 * 529f64.powf(0.25)) - 1.0).abs() < 1e-6,
            "{none:?}"
        );
        let f = freezing(1e3);
        let m = f.material;
        let q_eff = m.latent_heat_J_kg + m.specific_heat_J_kgK * (3400.0 - m.liquidus_K);
        let t_c = 8.0 * 20e-6 / (3.0 * 180.0);
        let linear = 1e3 * (m.liquidus_K - 1200.0) * t_c / (m.density_kg_m3 * q_eff) / 20e-6;
        let eb = energy_balance_xi(&regime, &f);
        assert!(
            (eb.frozen_layer_over_d / linear - 1.0).abs() < 1e-3,
            "{eb:?} vs {linear}"
        );
        let real = Regime {
            weber: 7193.0,
            ..regime
        };
        let slow = energy_balance_xi(&real, &freezing(1e6)).xi;
        let fast = energy_balance_xi(&real, &freezing(5e6)).xi;
        assert!(fast < slow, "{fast} !< {slow}");
    }
}
