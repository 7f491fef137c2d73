//! Ar–H2 plasma properties and the particle-in-plasma transfer laws.
//!
//! Heat flux from gas at `T_g` to a sphere of diameter d with surface temperature `T_s`, in the
//! Kirchhoff-potential form (exact for conduction through a stagnant boundary layer with
//! k = k(T)), enhanced by the Ranz–Marshall Nusselt number and reduced by the Knudsen
//! (temperature-jump) correction of Chen & Pfender:
//!
//! ```text
//! q = f_Kn · (Nu/d) · (S(T_g) − S(T_s)),        S(T) = ∫_{300 K}^{T} k(T') dT'
//! Nu = 2 + 0.6 Re^½ Pr^⅓,   Re = ρ_f |u_rel| d / μ_f,   Pr = μ_f c_p,f / k_f   (film T_f = (T_g+T_s)/2)
//! f_Kn = 1 / (1 + (2−a)/a · 2γ/(1+γ) · 4/Pr_f · Kn),   Kn = λ_mfp / d,   λ_mfp = μ_f √(π/(2 ρ_f p))
//! ```
//!
//! Only one boundary-layer correction is applied (the Kirchhoff integral), never a film-property
//! correction on top of it. Drag on the particle (Lee–Pfender property correction, same Knudsen
//! model):
//!
//! ```text
//! C_D = 24/Re (1 + 0.15 Re^0.687)  (Re ≤ 1000),  0.44 above;   Re with free-stream properties
//! C_D ← C_D · (ρ_∞ μ_∞ / (ρ_s μ_s))^−0.45 · (1 + (2−a)/a · γ/(1+γ) · 4 Kn/Pr)^−0.45
//! ```
//!
//! Accommodation a = 0.8 and γ = 1.67 (monatomic) are fixed literature values, not calibrated.

use crate::error::{Error, Result};

/// The property table shipped in `data/plasma/` (embedded at build time).
pub const AR_H2_TABLE: &str = include_str!("../../../data/plasma/ar-h2-25vol-1atm-properties.tsv");

/// Pressure of the table (Pa).
pub const PRESSURE_PA: f64 = 101_325.0;
const ACCOMMODATION: f64 = 0.8;
const GAMMA: f64 = 1.67;

/// Gas properties at one temperature.
#[derive(Debug, Clone, Copy)]
pub struct GasProperties {
    pub density_kg_m3: f64,
    pub cp_J_kgK: f64,
    pub viscosity_Pa_s: f64,
    pub conductivity_W_mK: f64,
}

/// Tabulated properties on a uniform temperature grid, linear interpolation.
#[derive(Debug, Clone)]
pub struct PlasmaTable {
    t0: f64,
    dt: f64,
    rows: Vec<[f64; 5]>,
    /// The table's own S column (W/m), kept to check it against ∫k dT.
    #[cfg_attr(not(test), allow(dead_code))]
    table_s: Vec<f64>,
}

impl PlasmaTable {
    /// The shipped Ar + 25 vol% H2 table.
    pub fn ar_h2() -> PlasmaTable {
        PlasmaTable::parse(AR_H2_TABLE, "data/plasma/ar-h2-25vol-1atm-properties.tsv")
            .expect("shipped plasma table parses")
    }

    /// Parses the TSV format of the shipped table (`#` comment lines, one header line naming
    /// the columns, uniform temperature steps).
    pub fn parse(text: &str, source: &str) -> Result<PlasmaTable> {
        let mut lines = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
        let header: Vec<&str> = lines
            .next()
            .ok_or_else(|| parse_error(source, "no header line"))?
            .split('\t')
            .collect();
        let col = |name: &str| {
            header
                .iter()
                .position(|h| *h == name)
                .ok_or_else(|| parse_error(source, &format!("missing column `{name}`")))
        };
        let cols = [
            col("T_K")?,
            col("rho_kg_m3")?,
            col("cp_eq_J_kgK")?,
            col("mu_Pa_s")?,
            col("k_BB_W_mK")?,
            col("S_BB_W_m")?,
        ];
        let mut temps = Vec::new();
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            let fields: Vec<&str> = line.split('\t').collect();
            let get = |c: usize| -> Result<f64> {
                fields
                    .get(c)
                    .and_then(|f| f.trim().parse::<f64>().ok())
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| parse_error(source, &format!("row {}: bad number", k + 1)))
            };
            temps.push(get(cols[0])?);
            rows.push([
                get(cols[1])?,
                get(cols[2])?,
                get(cols[3])?,
                get(cols[4])?,
                get(cols[5])?,
            ]);
        }
        if temps.len() < 2 {
            return Err(parse_error(source, "fewer than two rows"));
        }
        let dt = temps[1] - temps[0];
        for w in temps.windows(2) {
            if ((w[1] - w[0]) - dt).abs() > 1e-9 * dt.abs() || dt <= 0.0 {
                return Err(parse_error(
                    source,
                    "temperatures must rise in uniform steps",
                ));
            }
        }
        // Rebuild S as the exact integral of the piecewise-linear k, so that S is continuous and
        // dS/dT = k holds everywhere; keep the table's own column for the consistency test.
        let mut table_s = Vec::with_capacity(rows.len());
        let mut s = rows[0][4];
        for i in 0..rows.len() {
            table_s.push(rows[i][4]);
            if i > 0 {
                s += 0.5 * dt * (rows[i - 1][3] + rows[i][3]);
            }
            rows[i][4] = s;
        }
        Ok(PlasmaTable {
            t0: temps[0],
            dt,
            rows,
            table_s,
        })
    }

    pub fn max_temperature_K(&self) -> f64 {
        self.t0 + self.dt * (self.rows.len() - 1) as f64
    }

    /// Properties at `t_k`, linearly interpolated; clamped to the table's range.
    pub fn at(&self, t_k: f64) -> GasProperties {
        let x = ((t_k - self.t0) / self.dt).clamp(0.0, (self.rows.len() - 1) as f64);
        // x ≥ 0 here, so truncation is the floor (and a cast, not a libm call)
        let i = (x as usize).min(self.rows.len() - 2);
        let w = x - i as f64;
        let (a, b) = (&self.rows[i], &self.rows[i + 1]);
        let lerp = |j: usize| a[j] + w * (b[j] - a[j]);
        GasProperties {
            density_kg_m3: lerp(0),
            cp_J_kgK: lerp(1),
            viscosity_Pa_s: lerp(2),
            conductivity_W_mK: lerp(3),
        }
    }

    /// Properties at `t_k` and their derivatives in T (per K): the slope of the table's segment
    /// (zero where the table is clamped).
    pub fn at_with_slope(&self, t_k: f64) -> (GasProperties, GasProperties) {
        let last = (self.rows.len() - 1) as f64;
        let x_free = (t_k - self.t0) / self.dt;
        let x = x_free.clamp(0.0, last);
        let i = (x as usize).min(self.rows.len() - 2);
        let w = x - i as f64;
        let (a, b) = (&self.rows[i], &self.rows[i + 1]);
        let inside = if x_free > 0.0 && x_free < last {
            1.0 / self.dt
        } else {
            0.0
        };
        let lerp = |j: usize| a[j] + w * (b[j] - a[j]);
        let slope = |j: usize| (b[j] - a[j]) * inside;
        (
            GasProperties {
                density_kg_m3: lerp(0),
                cp_J_kgK: lerp(1),
                viscosity_Pa_s: lerp(2),
                conductivity_W_mK: lerp(3),
            },
            GasProperties {
                density_kg_m3: slope(0),
                cp_J_kgK: slope(1),
                viscosity_Pa_s: slope(2),
                conductivity_W_mK: slope(3),
            },
        )
    }

    /// Kirchhoff potential S(T) (W/m), the exact integral of the piecewise-linear k(T) so that
    /// dS/dT = k(T) holds everywhere (the Newton derivative). Below the table S is extended
    /// with the first conductivity, above with the last.
    pub fn kirchhoff(&self, t_k: f64) -> f64 {
        self.kirchhoff_and_conductivity(t_k).0
    }

    /// dS/dT = k(T) (the table's k, clamped at its ends as [`PlasmaTable::at`] does).
    pub fn conductivity(&self, t_k: f64) -> f64 {
        self.kirchhoff_and_conductivity(t_k).1
    }

    /// S(T) and k(T) from one lookup: S at the row below plus the exact integral of the linear k
    /// over the partial step.
    pub fn kirchhoff_and_conductivity(&self, t_k: f64) -> (f64, f64) {
        let n = self.rows.len();
        let x = (t_k - self.t0) / self.dt;
        if x <= 0.0 {
            return (
                self.rows[0][4] + self.rows[0][3] * (t_k - self.t0),
                self.rows[0][3],
            );
        }
        if x >= (n - 1) as f64 {
            let last = self.rows[n - 1];
            return (
                last[4] + last[3] * (t_k - self.max_temperature_K()),
                last[3],
            );
        }
        let i = x as usize; // x > 0: truncation is the floor
        let w = x - i as f64;
        let (ka, kb) = (self.rows[i][3], self.rows[i + 1][3]);
        (
            self.rows[i][4] + self.dt * (ka * w + 0.5 * (kb - ka) * w * w),
            ka + w * (kb - ka),
        )
    }
}

fn parse_error(source: &str, message: &str) -> Error {
    Error::Parse {
        source: source.to_string(),
        message: message.to_string(),
    }
}

/// Reynolds number ρ |u| d / μ.
pub fn reynolds(g: &GasProperties, speed_m_s: f64, diameter_m: f64) -> f64 {
    g.density_kg_m3 * speed_m_s.abs() * diameter_m / g.viscosity_Pa_s
}

/// Prandtl number μ c_p / k.
pub fn prandtl(g: &GasProperties) -> f64 {
    g.viscosity_Pa_s * g.cp_J_kgK / g.conductivity_W_mK
}

/// Knudsen number λ_mfp / d with λ_mfp = μ √(π / (2 ρ p)) (hard-sphere gas).
pub fn knudsen(g: &GasProperties, diameter_m: f64) -> f64 {
    g.viscosity_Pa_s * (std::f64::consts::PI / (2.0 * g.density_kg_m3 * PRESSURE_PA)).sqrt()
        / diameter_m
}

/// Ranz–Marshall Nusselt number 2 + 0.6 Re^½ Pr^⅓.
pub fn nusselt_ranz_marshall(re: f64, pr: f64) -> f64 {
    // powf(1/3) rather than cbrt: the same value to ~1 ulp, ~3× faster here
    2.0 + 0.6 * re.sqrt() * pr.powf(1.0 / 3.0)
}

/// Chen–Pfender temperature-jump reduction of the heat flux.
pub fn knudsen_heat_factor(kn: f64, pr: f64) -> f64 {
    let jump = (2.0 - ACCOMMODATION) / ACCOMMODATION * (2.0 * GAMMA / (1.0 + GAMMA)) * 4.0 / pr;
    1.0 / (1.0 + jump * kn)
}

/// Nusselt number times Knudsen factor for the film at `(t_gas + t_surface)/2`: the multiplier
/// of `(S(T_g) − S(T_s))/d` in the heat flux.
pub fn heat_transfer_factor(
    table: &PlasmaTable,
    t_gas_k: f64,
    t_surface_k: f64,
    u_rel_m_s: f64,
    diameter_m: f64,
    knudsen_correction: bool,
) -> f64 {
    heat_transfer_factor_and_slope(
        table,
        t_gas_k,
        t_surface_k,
        u_rel_m_s,
        diameter_m,
        knudsen_correction,
    )
    .0
}

/// [`heat_transfer_factor`] and its derivative in T_s, exact for the piecewise-linear table
/// (the film temperature moves by ½ per kelvin of T_s). With logarithmic derivatives
/// (ρ̂ = ρ'/ρ, …) along the film temperature:
///
/// ```text
/// Nu = 2 + B,  B = 0.6 Re^½ Pr^⅓:        dB = B (½ (ρ̂ − μ̂) + ⅓ P̂r),   P̂r = μ̂ + ĉ_p − k̂
/// f_Kn = 1/(1 + x),  x = J Kn/Pr:        df_Kn = −f_Kn² x (μ̂ − ½ ρ̂ − P̂r)
/// ```
pub fn heat_transfer_factor_and_slope(
    table: &PlasmaTable,
    t_gas_k: f64,
    t_surface_k: f64,
    u_rel_m_s: f64,
    diameter_m: f64,
    knudsen_correction: bool,
) -> (f64, f64) {
    let (film, slope) = table.at_with_slope(0.5 * (t_gas_k + t_surface_k));
    let rho_hat = slope.density_kg_m3 / film.density_kg_m3;
    let mu_hat = slope.viscosity_Pa_s / film.viscosity_Pa_s;
    let pr_hat =
        mu_hat + slope.cp_J_kgK / film.cp_J_kgK - slope.conductivity_W_mK / film.conductivity_W_mK;
    let pr = prandtl(&film);
    let nu = nusselt_ranz_marshall(reynolds(&film, u_rel_m_s, diameter_m), pr);
    // per kelvin of film temperature
    let d_nu = (nu - 2.0) * (0.5 * (rho_hat - mu_hat) + pr_hat / 3.0);
    let (value, d_film) = if knudsen_correction {
        let f_kn = knudsen_heat_factor(knudsen(&film, diameter_m), pr);
        let x = 1.0 / f_kn - 1.0;
        let d_f_kn = -f_kn * f_kn * x * (mu_hat - 0.5 * rho_hat - pr_hat);
        (nu * f_kn, d_nu * f_kn + nu * d_f_kn)
    } else {
        (nu, d_nu)
    };
    (value, 0.5 * d_film)
}

/// Drag coefficient with the Lee–Pfender property correction and the Knudsen correction.
/// `t_surface_k` is the particle surface temperature.
pub fn drag_coefficient(
    table: &PlasmaTable,
    t_gas_k: f64,
    t_surface_k: f64,
    u_rel_m_s: f64,
    diameter_m: f64,
) -> f64 {
    drag_coefficient_of(
        &table.at(t_gas_k),
        &table.at(t_surface_k),
        &table.at(0.5 * (t_gas_k + t_surface_k)),
        u_rel_m_s,
        diameter_m,
    )
}

/// [`drag_coefficient`] from the free-stream, surface and film properties (a path at a fixed
/// surface temperature looks the surface up once). The two −0.45 powers are taken as one.
pub fn drag_coefficient_of(
    free: &GasProperties,
    surf: &GasProperties,
    film: &GasProperties,
    u_rel_m_s: f64,
    diameter_m: f64,
) -> f64 {
    let re = reynolds(free, u_rel_m_s, diameter_m).max(1e-12);
    let standard = if re <= 1000.0 {
        24.0 / re * (1.0 + 0.15 * re.powf(0.687))
    } else {
        0.44
    };
    let property =
        free.density_kg_m3 * free.viscosity_Pa_s / (surf.density_kg_m3 * surf.viscosity_Pa_s);
    let kn = knudsen(film, diameter_m);
    let jump =
        (2.0 - ACCOMMODATION) / ACCOMMODATION * (GAMMA / (1.0 + GAMMA)) * 4.0 * kn / prandtl(film);
    standard * (property * (1.0 + jump)).powf(-0.45)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kirchhoff_potential_matches_the_tabulated_column_and_its_derivative_is_k() {
        let t = PlasmaTable::ar_h2();
        // The shipped S column is ∫k dT computed by the table's producer; our trapezoid
        // integral of the k column must agree with it to the table's 5 printed digits and the
        // 50 K quadrature (0.5 % leaves room for both; a wrong column or unit would be far off).
        for tk in [1000.0f64, 5000.0, 10000.0, 14950.0] {
            let row = ((tk - 300.0) / 50.0).round() as usize;
            let s_col = t.table_s[row];
            assert!(
                (t.kirchhoff(tk) - s_col).abs() < 5e-3 * s_col,
                "{tk}: {} vs {s_col}",
                t.kirchhoff(tk)
            );
        }
        for tk in [777.0, 6123.0, 11111.0] {
            let eps = 1e-3;
            let fd = (t.kirchhoff(tk + eps) - t.kirchhoff(tk - eps)) / (2.0 * eps);
            assert!((fd - t.conductivity(tk)).abs() < 1e-6 * fd, "{tk}");
        }
    }

    #[test]
    fn stagnant_sphere_without_knudsen_is_nusselt_two() {
        let t = PlasmaTable::ar_h2();
        let f = heat_transfer_factor(&t, 10000.0, 3000.0, 0.0, 40e-6, false);
        assert!((f - 2.0).abs() < 1e-12);
    }

    /// The film properties at 6500 K: a row of the shipped table (6500 = 300 + 124 · 50 K), so
    /// `at` returns it without interpolation; (ρ, c_p, μ, k) as printed in the TSV.
    const FILM_6500_K: (f64, f64, f64, f64) = (4.5699e-02, 8.7664e+02, 1.8823e-04, 5.4027e-01);

    /// Source: the module's Knudsen (temperature-jump) factor,
    /// f_Kn = 1/(1 + (2−a)/a · 2γ/(1+γ) · 4/Pr · Kn), a = 0.8, γ = 1.67 (module doc, citing
    /// Chen & Pfender 1983). Note: the form usually quoted from Chen & Pfender, and the
    /// module's own drag bracket, have γ/(1+γ) where this has 2γ/(1+γ); these tests pin the
    /// module's documented formula, not the cited one.
    /// Goal: the continuum limit. f_Kn(0) = 1 exactly, and f_Kn = 1 − c Kn + O(Kn²) with
    /// c = 1.5 · (3.34/2.67) · 4/0.6 = 12.509363 at Pr = 0.6 (hand).
    /// Tolerance: 1e-6 relative on the slope at Kn = 1e-8: the neglected c Kn = 1.3e-7 and the
    /// round-off of 1 − f (1e-16 / 1.3e-7 ≈ 1e-9) both lie below it.
    #[test]
    fn knudsen_heat_factor_tends_to_one_in_the_continuum_limit_chen_pfender() {
        assert_eq!(knudsen_heat_factor(0.0, 0.6), 1.0);
        let c_hand = 12.509_363_295_880_15;
        let kn = 1e-8;
        let slope = (1.0 - knudsen_heat_factor(kn, 0.6)) / kn;
        assert!((slope - c_hand).abs() < 1e-6 * c_hand, "slope {slope}");
        // and through the film factor: a 1 cm sphere at rest in the 300 K gas (Kn = 7.81e-6,
        // Pr = 0.4142, c = 18.12 by hand) keeps Nu = 2 but for c Kn = 1.41e-4
        let t = PlasmaTable::ar_h2();
        let with = heat_transfer_factor(&t, 300.0, 300.0, 0.0, 1e-2, true);
        let reduction = 1.0 - with / 2.0;
        assert!((1.3e-4..1.5e-4).contains(&reduction), "Nu f_Kn = {with}");
    }

    /// Source: as above, at the paper's conditions: gas 10 000 K, surface 3000 K (film 6500 K),
    /// a 20 µm particle, u_rel = 100 m/s.
    /// Hand computation (documented formulas, film row of the table):
    ///   λ = μ √(π/(2 ρ p)) = 1.8823e-4 · √(π/(2 · 0.045699 · 101325)) = 3.4669e-6 m
    ///   Kn = λ/d = 0.173343,  Pr = μ c_p/k = 1.8823e-4 · 876.64/0.54027 = 0.305421
    ///   f_Kn = 1/(1 + 1.5 · 1.250936 · 4/0.305421 · 0.173343) = 0.1901195
    /// Goal: the magnitude of the reduction in the transition range Kn ~ 0.1–1: the film factor
    /// with the correction over the one without is f_Kn.
    /// Tolerance 1e-12 relative: the same few operations in another order (round-off 1e-15);
    /// against the hand-rounded 7-digit value, 1e-6.
    #[test]
    fn knudsen_heat_factor_at_kn_0_17_chen_pfender() {
        let t = PlasmaTable::ar_h2();
        let (rho, cp, mu, k) = FILM_6500_K;
        let film = t.at(6500.0);
        assert_eq!(
            (
                film.density_kg_m3,
                film.cp_J_kgK,
                film.viscosity_Pa_s,
                film.conductivity_W_mK
            ),
            FILM_6500_K
        );
        let d = 20e-6;
        let mfp = mu * (std::f64::consts::PI / (2.0 * rho * 101_325.0)).sqrt();
        let kn = mfp / d;
        let pr = mu * cp / k;
        assert!((0.1..1.0).contains(&kn), "Kn = {kn}");
        let (a, gamma) = (0.8, 1.67);
        let f_hand = 1.0 / (1.0 + (2.0 - a) / a * (2.0 * gamma / (1.0 + gamma)) * 4.0 / pr * kn);
        assert!((f_hand - 0.190_119_5).abs() < 1e-6, "f by hand {f_hand}");
        assert!((knudsen(&film, d) - kn).abs() < 1e-12 * kn);
        let ratio = heat_transfer_factor(&t, 10000.0, 3000.0, 100.0, d, true)
            / heat_transfer_factor(&t, 10000.0, 3000.0, 100.0, d, false);
        assert!(
            (ratio - f_hand).abs() < 1e-12 * f_hand,
            "{ratio} vs {f_hand}"
        );
    }

    /// Source: the module's drag law at one state: Schiller–Naumann C_D = 24/Re (1 + 0.15
    /// Re^0.687) with free-stream Re, times the Lee–Pfender property factor
    /// (ρ_∞μ_∞/(ρ_sμ_s))^−0.45 and the Knudsen factor (1 + (2−a)/a · γ/(1+γ) · 4 Kn/Pr)^−0.45
    /// (film properties). State: gas 10 000 K, surface 3000 K, u_rel = 200 m/s, d = 40 µm.
    /// Hand computation (table rows at 10 000, 3000 and 6500 K):
    ///   Re = 0.029093 · 200 · 40e-6 / 2.5142e-4 = 0.925718,  24/Re (1 + 0.15 Re^0.687) = 29.61386
    ///   property (0.029093 · 2.5142e-4 / (0.11915 · 1.0978e-4))^−0.45 = 1.298952
    ///   Kn = 0.0866717, Pr = 0.305421, (1 + 1.5 · 0.625468 · 4 Kn/Pr)^−0.45 = 0.721588
    ///   C_D = 27.75732
    /// Goal: C_D's magnitude with both corrections (the Stokes-limit path test in `jet::tests`
    /// has them equal to 1 or constant). Tolerance 1e-12 relative against the in-test
    /// arithmetic (round-off), 1e-6 against the 7-digit hand value.
    #[test]
    fn drag_coefficient_schiller_naumann_lee_pfender_at_one_state() {
        let t = PlasmaTable::ar_h2();
        let (free, surf) = (t.at(10000.0), t.at(3000.0));
        let (rho_f, cp_f, mu_f, k_f) = FILM_6500_K;
        let d = 40e-6;
        let re = free.density_kg_m3 * 200.0 * d / free.viscosity_Pa_s;
        let standard = 24.0 / re * (1.0 + 0.15 * re.powf(0.687));
        let property = ((free.density_kg_m3 * free.viscosity_Pa_s)
            / (surf.density_kg_m3 * surf.viscosity_Pa_s))
            .powf(-0.45);
        let kn = mu_f * (std::f64::consts::PI / (2.0 * rho_f * 101_325.0)).sqrt() / d;
        let pr = mu_f * cp_f / k_f;
        let rarefied = (1.0 + 1.5 * (1.67 / 2.67) * 4.0 * kn / pr).powf(-0.45);
        let cd_hand = standard * property * rarefied;
        assert!(
            (cd_hand - 27.757_32).abs() < 1e-6 * 27.757_32,
            "C_D by hand {cd_hand}"
        );
        let cd = drag_coefficient(&t, 10000.0, 3000.0, 200.0, d);
        assert!((cd - cd_hand).abs() < 1e-12 * cd_hand, "{cd} vs {cd_hand}");
    }
    /// Source: calculus on the piecewise-linear table: within one segment of the film
    /// temperature the factor is a smooth function of T_s, so its central difference over
    /// ±1e-3 K equals the slope to O(1e-6 K² · f''), far below 1e-7 relative.
    /// Goal: `heat_transfer_factor_and_slope`'s derivative, with and without the Knudsen
    /// factor, at rest and at 200 m/s, hot and cool films (film temperatures kept 1 K away from
    /// the table's 50 K rows, where the slope jumps). Tolerance 1e-7 relative: measured ≤ 5.9e-9;
    /// without the Knudsen factor's derivative (tried) the mismatch reaches 1.0.
    #[test]
    fn film_factor_slope_matches_central_differences_of_the_factor() {
        let t = PlasmaTable::ar_h2();
        let eps = 1e-3;
        for (t_gas, t_s) in [(10000.0f64, 3010.0f64), (4000.0, 1510.0), (13000.0, 2950.0)] {
            let film = 0.5 * (t_gas + t_s);
            assert!((film - 50.0 * (film / 50.0).round()).abs() > 1.0, "{film}");
            for u in [0.0, 200.0] {
                for kn in [false, true] {
                    let f = |ts: f64| heat_transfer_factor(&t, t_gas, ts, u, 40e-6, kn);
                    let (value, slope) =
                        heat_transfer_factor_and_slope(&t, t_gas, t_s, u, 40e-6, kn);
                    assert_eq!(value, f(t_s));
                    let fd = (f(t_s + eps) - f(t_s - eps)) / (2.0 * eps);
                    let rel = (slope - fd).abs() / fd.abs().max(1e-300);
                    assert!(
                        rel < 1e-7,
                        "T_g {t_gas}, T_s {t_s}, u {u}, Kn {kn}: {slope:e} vs {fd:e} ({rel:e})"
                    );
                }
            }
        }
    }
}
