//! Particle material and its enthalpy law.
//!
//! Specific enthalpy (J/kg, reference 0 K) with latent heat `q_L` released between the solidus
//! `T_S` and the liquidus `T_L` (linear in T in the mushy band, the same law whose derivative is
//! the paper's apparent capacity, eq. (27)):
//!
//! ```text
//! H(T) = c T                                   T <= T_S
//!      = c T + q_L (T - T_S) / (T_L - T_S)     T_S < T < T_L
//!      = c T + q_L                             T >= T_L
//! ```
//!
//! With `T_S = T_L = T_m` (a pure material) `H` jumps by `q_L` at `T_m`; its inverse `T(H)` is
//! still a function (flat at `T_m` for `c T_m <= H <= c T_m + q_L`), which is why the enthalpy
//! method works for any mushy width. Liquid fraction `f_l(H)` is the fraction of `q_L` taken up.

use crate::error::{check_range, Error, Result};
use serde::{Deserialize, Serialize};

/// Thermophysical data of the particle (SI units). Field names are the JSON keys.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    pub density_kg_m3: f64,
    pub specific_heat_J_kgK: f64,
    pub conductivity_W_mK: f64,
    pub latent_heat_J_kg: f64,
    pub solidus_K: f64,
    pub liquidus_K: f64,
    pub emissivity: f64,
    /// Boiling temperature; the surface is held at or below it by an evaporation sink.
    #[serde(default = "default_boiling_K")]
    pub boiling_K: f64,
    /// Latent heat of vaporisation; sets the mass lost by the evaporation sink.
    #[serde(default = "default_vaporisation_J_kg")]
    pub vaporisation_heat_J_kg: f64,
    /// The melt's flow data, for `impact` (flight does not use them, but carries them in the
    /// profile line so that `flight | impact` spreads the material that flew). None: impact's
    /// defaults, the paper's zirconia.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub melt: Option<Melt>,
}

/// The melt's flow data (the `melt` object of a material file). Field names are the JSON keys.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Melt {
    /// The melt's viscosity μ_L(T) = A exp(B/T) (the paper's eq. (37)): A (mPa s) …
    pub viscosity_A_mPa_s: f64,
    /// … and B (K).
    pub viscosity_B_K: f64,
    /// The stand-in viscosity of solid material (Pa s; the paper's 10³ for zirconia).
    pub solid_viscosity_Pa_s: f64,
    /// Surface tension σ (N/m) at `surface_tension_T_K` …
    pub surface_tension_N_m: f64,
    /// … (K) …
    pub surface_tension_T_K: f64,
    /// … and dσ/dT (N/(m K)); impact takes σ at the particle's initial mean temperature.
    #[serde(default)]
    pub surface_tension_dT_N_mK: f64,
    /// Density of the melt (kg/m³): impact's droplet. Flight keeps `density_kg_m3`; impact
    /// rescales a flight particle's diameter so that its mass is kept.
    pub density_kg_m3: f64,
}

impl Melt {
    /// Checks every field's range.
    pub fn validate(&self, source: &str) -> Result<()> {
        check_range(
            source,
            "melt.viscosity_A_mPa_s",
            self.viscosity_A_mPa_s,
            1e-6,
            1e6,
        )?;
        check_range(source, "melt.viscosity_B_K", self.viscosity_B_K, 0.0, 1e6)?;
        check_range(
            source,
            "melt.solid_viscosity_Pa_s",
            self.solid_viscosity_Pa_s,
            1e-3,
            1e9,
        )?;
        check_range(
            source,
            "melt.surface_tension_N_m",
            self.surface_tension_N_m,
            1e-3,
            10.0,
        )?;
        check_range(
            source,
            "melt.surface_tension_T_K",
            self.surface_tension_T_K,
            1.0,
            1e4,
        )?;
        check_range(
            source,
            "melt.surface_tension_dT_N_mK",
            self.surface_tension_dT_N_mK,
            -1e-2,
            1e-2,
        )?;
        check_range(source, "melt.density_kg_m3", self.density_kg_m3, 1.0, 1e5)?;
        Ok(())
    }

    /// Surface tension (N/m) at `t_k`, kept at or above a tenth of its reference value (a
    /// linear law extrapolated far from its data must not reach zero).
    pub fn surface_tension_at(&self, t_k: f64) -> f64 {
        (self.surface_tension_N_m + self.surface_tension_dT_N_mK * (t_k - self.surface_tension_T_K))
            .max(0.1 * self.surface_tension_N_m)
    }
}

/// Keys of a material file that document it and are not data: `name`, `description` and
/// `source` (an object naming, per key, where its value comes from).
pub const DOCUMENTATION_KEYS: [&str; 3] = ["name", "description", "source"];

fn default_boiling_K() -> f64 {
    4573.0
}
fn default_vaporisation_J_kg() -> f64 {
    6.0e6
}

/// The paper's zirconia, Table I reference values (bracketed) and Table II emissivity.
pub const ZIRCONIA_JSON: &str = include_str!("../../../data/materials/zirconia.json");

/// The shipped materials (`data/materials/NAME.json`), embedded: `--material NAME` finds them
/// from any directory.
pub const SHIPPED: [(&str, &str); 2] = [
    ("zirconia", ZIRCONIA_JSON),
    (
        "alumina",
        include_str!("../../../data/materials/alumina.json"),
    ),
];

impl Material {
    /// Table I reference zirconia, as shipped in `data/materials/zirconia.json`.
    pub fn zirconia() -> Material {
        Material::from_json(ZIRCONIA_JSON, "data/materials/zirconia.json")
            .expect("shipped zirconia.json is valid")
    }

    /// The melt's flow data: the file's `melt`, or for the paper's zirconia without one (a
    /// profile written before materials carried it) the paper's. Any other material without a
    /// `melt` cannot be spread: the error says what to add.
    pub fn melt_or_paper(&self) -> std::result::Result<Melt, String> {
        if let Some(m) = self.melt {
            return Ok(m);
        }
        let paper = Material::zirconia();
        if (Material {
            melt: None,
            ..paper
        }) == *self
        {
            return Ok(paper.melt.expect("zirconia.json has a melt"));
        }
        Err("the material has no `melt` object (the melt's viscosity law, surface tension and density that impact needs; see data/materials/README.md): add one to the material file, or give impact --material FILE".into())
    }

    /// One line naming the material by its data (density, solidus, liquidus, latent heat), for
    /// messages that compare two.
    pub fn summary(&self) -> String {
        format!(
            "density {} kg/m3, solidus {} K, liquidus {} K, latent heat {} J/kg",
            self.density_kg_m3, self.solidus_K, self.liquidus_K, self.latent_heat_J_kg
        )
    }

    /// A material as a user names it: the file `dir/spec` when it exists, else a shipped
    /// material of that name, else the file's read error with the shipped names added (exit 1).
    pub fn load(spec: &str, dir: &std::path::Path) -> Result<Material> {
        let path = dir.join(spec);
        if !path.exists() {
            if let Some(m) = Material::shipped(spec) {
                return Ok(m);
            }
        }
        let text = std::fs::read_to_string(&path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: format!(
                "{e} (not a shipped material either: {})",
                SHIPPED.map(|(n, _)| n).join(", ")
            ),
        })?;
        Material::from_json(&text, &path.display().to_string())
    }

    /// A shipped material by name (`SHIPPED`), or None.
    pub fn shipped(name: &str) -> Option<Material> {
        SHIPPED.iter().find(|(n, _)| *n == name).map(|(n, text)| {
            Material::from_json(text, &format!("data/materials/{n}.json"))
                .expect("shipped materials are valid")
        })
    }

    /// A material file: the data keys, checked, and the documentation keys
    /// ([`DOCUMENTATION_KEYS`]) set aside.
    pub fn from_json(text: &str, source: &str) -> Result<Material> {
        let parse = |e: serde_json::Error| {
            Error::Parse {
            source: source.to_string(),
            message: format!("not a material (keys density_kg_m3, specific_heat_J_kgK, conductivity_W_mK, latent_heat_J_kg, solidus_K, liquidus_K, emissivity, boiling_K, vaporisation_heat_J_kg, melt; and name, description, source): {e}"),
        }
        };
        let mut value: serde_json::Value = serde_json::from_str(text).map_err(parse)?;
        if let Some(o) = value.as_object_mut() {
            for k in DOCUMENTATION_KEYS {
                o.remove(k);
            }
        }
        let m: Material = serde_json::from_value(value).map_err(parse)?;
        m.validate(source)?;
        Ok(m)
    }

    /// Checks every field's range and the consistency solidus <= liquidus < boiling.
    pub fn validate(&self, source: &str) -> Result<()> {
        check_range(source, "density_kg_m3", self.density_kg_m3, 1.0, 1e5)?;
        check_range(
            source,
            "specific_heat_J_kgK",
            self.specific_heat_J_kgK,
            1.0,
            1e5,
        )?;
        check_range(
            source,
            "conductivity_W_mK",
            self.conductivity_W_mK,
            1e-3,
            1e4,
        )?;
        check_range(source, "latent_heat_J_kg", self.latent_heat_J_kg, 0.0, 1e8)?;
        check_range(source, "solidus_K", self.solidus_K, 1.0, 1e4)?;
        check_range(source, "liquidus_K", self.liquidus_K, 1.0, 1e4)?;
        check_range(source, "emissivity", self.emissivity, 0.0, 1.0)?;
        check_range(source, "boiling_K", self.boiling_K, 1.0, 2e4)?;
        check_range(
            source,
            "vaporisation_heat_J_kg",
            self.vaporisation_heat_J_kg,
            1.0,
            1e9,
        )?;
        if self.solidus_K > self.liquidus_K {
            return Err(Error::field(
                source,
                "solidus_K",
                self.solidus_K,
                format!("at most liquidus_K = {}", self.liquidus_K),
            ));
        }
        if let Some(melt) = &self.melt {
            melt.validate(source)?;
        }
        if self.boiling_K <= self.liquidus_K {
            return Err(Error::field(
                source,
                "boiling_K",
                self.boiling_K,
                format!("above liquidus_K = {}", self.liquidus_K),
            ));
        }
        Ok(())
    }

    /// Mushy width `T_L - T_S` (K); zero for a pure material.
    pub fn mushy_width_K(&self) -> f64 {
        self.liquidus_K - self.solidus_K
    }

    /// Thermal diffusivity λ/(ρ c) (m²/s).
    pub fn diffusivity_m2_s(&self) -> f64 {
        self.conductivity_W_mK / (self.density_kg_m3 * self.specific_heat_J_kgK)
    }

    /// Specific enthalpy H(T) (J/kg).
    pub fn enthalpy_J_kg(&self, t_k: f64) -> f64 {
        let c = self.specific_heat_J_kgK;
        c * t_k + self.latent_heat_J_kg * self.liquid_fraction_of_temperature(t_k)
    }

    /// Liquid fraction as a function of temperature (a step at T_m for a pure material,
    /// where it takes 1 at and above T_m).
    pub fn liquid_fraction_of_temperature(&self, t_k: f64) -> f64 {
        let w = self.mushy_width_K();
        if t_k >= self.liquidus_K {
            1.0
        } else if t_k <= self.solidus_K || w <= 0.0 {
            0.0
        } else {
            (t_k - self.solidus_K) / w
        }
    }

    /// Enthalpy at the solidus and at the liquidus (J/kg).
    fn enthalpy_band(&self) -> (f64, f64) {
        let c = self.specific_heat_J_kgK;
        (
            c * self.solidus_K,
            c * self.liquidus_K + self.latent_heat_J_kg,
        )
    }

    /// Temperature T(H) (K) and its derivative dT/dH (K kg/J); inverse of [`Self::enthalpy_J_kg`].
    pub fn temperature_of_enthalpy(&self, h: f64) -> (f64, f64) {
        let c = self.specific_heat_J_kgK;
        let (h_s, h_l) = self.enthalpy_band();
        if h <= h_s {
            (h / c, 1.0 / c)
        } else if h >= h_l {
            ((h - self.latent_heat_J_kg) / c, 1.0 / c)
        } else {
            let w = self.mushy_width_K();
            if w <= 0.0 {
                (self.solidus_K, 0.0)
            } else {
                let c_star = self.apparent_heat_capacity(0.5 * (self.solidus_K + self.liquidus_K));
                (self.solidus_K + (h - h_s) / c_star, 1.0 / c_star)
            }
        }
    }

    /// Liquid fraction f_l(H): the fraction of the latent heat taken up.
    pub fn liquid_fraction_of_enthalpy(&self, h: f64) -> f64 {
        let (h_s, h_l) = self.enthalpy_band();
        if h <= h_s {
            0.0
        } else if h >= h_l {
            1.0
        } else {
            let t = self.temperature_of_enthalpy(h).0;
            let sensible = self.specific_heat_J_kgK * t;
            ((h - sensible) / self.latent_heat_J_kg.max(f64::MIN_POSITIVE)).clamp(0.0, 1.0)
        }
    }

    /// A Newton update of the specific enthalpy from `h` by `dh` (J/kg), stopped just past a
    /// kink of T(H) (the solidus or liquidus enthalpy) when it would cross one: the slope dT/dH
    /// changes there (13× for zirconia), so the next iterate restarts on the right branch.
    pub fn kink_limited_enthalpy(&self, h: f64, dh: f64) -> f64 {
        let target = h + dh;
        let (h_s, h_l) = self.enthalpy_band();
        for k in [h_s, h_l] {
            let nudge = 1e-9 * k.abs().max(1.0);
            if h < k && target > k + nudge {
                return k + nudge;
            }
            if h > k && target < k - nudge {
                return k - nudge;
            }
        }
        target
    }

    /// T(H) and the kink limiter with their constants worked out once, for inner loops.
    pub fn enthalpy_law(&self) -> EnthalpyLaw {
        let (h_s, h_l) = self.enthalpy_band();
        let w = self.mushy_width_K();
        EnthalpyLaw {
            h_s,
            h_l,
            inv_c: 1.0 / self.specific_heat_J_kgK,
            inv_c_star: if w > 0.0 {
                1.0 / self.apparent_heat_capacity(0.5 * (self.solidus_K + self.liquidus_K))
            } else {
                0.0
            },
            solidus_K: self.solidus_K,
            latent_J_kg: self.latent_heat_J_kg,
            nudge_s: 1e-9 * h_s.abs().max(1.0),
            nudge_l: 1e-9 * h_l.abs().max(1.0),
        }
    }

    /// Apparent heat capacity c*(T) of eq. (27): c + q_L/(T_L - T_S) inside the mushy band,
    /// c outside it (J/(kg K)). Undefined for a pure material (the band has zero width).
    pub fn apparent_heat_capacity(&self, t_k: f64) -> f64 {
        let c = self.specific_heat_J_kgK;
        let w = self.mushy_width_K();
        if w > 0.0 && t_k > self.solidus_K && t_k < self.liquidus_K {
            c + self.latent_heat_J_kg / w
        } else {
            c
        }
    }
}

/// [`Material::temperature_of_enthalpy`] and [`Material::kink_limited_enthalpy`] with the band's
/// constants precomputed (multiplications by 1/c and 1/c* instead of divisions): the same law to
/// the last bit or two.
#[derive(Debug, Clone, Copy)]
pub struct EnthalpyLaw {
    h_s: f64,
    h_l: f64,
    inv_c: f64,
    /// 1/c* in the mushy band; 0 for a pure material (T = T_S on the plateau).
    inv_c_star: f64,
    solidus_K: f64,
    latent_J_kg: f64,
    nudge_s: f64,
    nudge_l: f64,
}

impl EnthalpyLaw {
    /// T(H) (K) and dT/dH.
    #[inline]
    pub fn temperature(&self, h: f64) -> (f64, f64) {
        if h <= self.h_s {
            (h * self.inv_c, self.inv_c)
        } else if h >= self.h_l {
            ((h - self.latent_J_kg) * self.inv_c, self.inv_c)
        } else {
            (
                self.solidus_K + (h - self.h_s) * self.inv_c_star,
                self.inv_c_star,
            )
        }
    }

    /// Whether `a` and `b` lie on one branch of T(H) (solid, mushy or liquid, as
    /// [`EnthalpyLaw::temperature`] splits them): T is linear between them.
    #[inline]
    pub fn same_branch(&self, a: f64, b: f64) -> bool {
        let branch = |h: f64| {
            if h <= self.h_s {
                0
            } else if h >= self.h_l {
                2
            } else {
                1
            }
        };
        branch(a) == branch(b)
    }

    /// `h + dh`, stopped just past a kink it would cross.
    #[inline]
    pub fn limited(&self, h: f64, dh: f64) -> f64 {
        let target = h + dh;
        for (k, nudge) in [(self.h_s, self.nudge_s), (self.h_l, self.nudge_l)] {
            if h < k && target > k + nudge {
                return k + nudge;
            }
            if h > k && target < k - nudge {
                return k - nudge;
            }
        }
        target
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_precomputed_law_is_the_materials_to_round_off() {
        for m in [
            Material::zirconia(),
            Material {
                liquidus_K: Material::zirconia().solidus_K,
                ..Material::zirconia()
            },
        ] {
            let law = m.enthalpy_law();
            for i in 0..4000 {
                let h = 1e3 * i as f64;
                let (a, da) = m.temperature_of_enthalpy(h);
                let (b, db) = law.temperature(h);
                assert!(
                    (a - b).abs() <= 4.0 * f64::EPSILON * a.abs(),
                    "h {h}: {a} {b}"
                );
                assert!((da - db).abs() <= 4.0 * f64::EPSILON * da.abs());
                for dh in [-3e5, -1e3, 1e3, 3e5] {
                    assert_eq!(m.kink_limited_enthalpy(h, dh), law.limited(h, dh));
                }
            }
        }
    }

    #[test]
    fn enthalpy_and_its_inverse_agree_across_the_band() {
        for m in [
            Material::zirconia(),
            Material {
                liquidus_K: 2880.0,
                ..Material::zirconia()
            },
        ] {
            for i in 0..200 {
                let t = 2000.0 + 10.0 * i as f64;
                let h = m.enthalpy_J_kg(t);
                let (t2, _) = m.temperature_of_enthalpy(h);
                if m.mushy_width_K() > 0.0 || (t - m.solidus_K).abs() > 1e-9 {
                    assert!((t - t2).abs() < 1e-9, "T={t} -> {t2}");
                }
            }
        }
    }

    #[test]
    fn pure_material_plateau_holds_the_melting_temperature() {
        let m = Material {
            liquidus_K: 2880.0,
            ..Material::zirconia()
        };
        let h_mid = m.specific_heat_J_kgK * 2880.0 + 0.3 * m.latent_heat_J_kg;
        let (t, dtdh) = m.temperature_of_enthalpy(h_mid);
        assert_eq!(t, 2880.0);
        assert_eq!(dtdh, 0.0);
        assert!((m.liquid_fraction_of_enthalpy(h_mid) - 0.3).abs() < 1e-12);
    }

    #[test]
    fn solidus_above_liquidus_is_refused_naming_the_field() {
        let text = ZIRCONIA_JSON.replace("\"solidus_K\": 2880", "\"solidus_K\": 3000");
        let e = Material::from_json(&text, "m.json").unwrap_err();
        assert!(e.to_string().contains("solidus_K"), "{e}");
        assert_eq!(e.exit_code(), 2);
    }

    #[test]
    fn shipped_materials_round_trip_and_zirconia_is_the_papers() {
        for (name, text) in SHIPPED {
            let m = Material::from_json(text, name).unwrap();
            assert!(m.melt.is_some(), "{name} has melt data");
            let back = Material::from_json(&serde_json::to_string(&m).unwrap(), name).unwrap();
            assert_eq!(back, m, "{name}");
            assert_eq!(Material::shipped(name), Some(m));
        }
        // the paper's values (Table I, eq. (37)) that impact used before materials carried them
        let z = Material::zirconia().melt.unwrap();
        assert_eq!(
            (z.viscosity_A_mPa_s, z.viscosity_B_K, z.solid_viscosity_Pa_s),
            (9.70, 4620.0, 1e3)
        );
        assert_eq!(
            (z.surface_tension_at(3400.0), z.density_kg_m3),
            (0.5, 5550.0)
        );
        assert_eq!(Material::shipped("unobtainium"), None);
    }

    #[test]
    fn bad_melt_values_and_keys_are_refused_naming_the_key() {
        let mut v: serde_json::Value = serde_json::from_str(ZIRCONIA_JSON).unwrap();
        v["melt"]["viscosity_A_mPa_s"] = (-1.0).into();
        let e = Material::from_json(&v.to_string(), "m.json").unwrap_err();
        assert!(e.to_string().contains("melt.viscosity_A_mPa_s"), "{e}");
        assert_eq!(e.exit_code(), 2);
        let mut v: serde_json::Value = serde_json::from_str(ZIRCONIA_JSON).unwrap();
        v["melt"]["viscosity"] = 1.0.into();
        let e = Material::from_json(&v.to_string(), "m.json").unwrap_err();
        assert!(e.to_string().contains("viscosity"), "{e}");
        // documentation keys are not data; other unknown keys are refused
        let mut v: serde_json::Value = serde_json::from_str(ZIRCONIA_JSON).unwrap();
        v["colour"] = "white".into();
        assert!(Material::from_json(&v.to_string(), "m.json").is_err());
    }

    #[test]
    fn melt_data_of_a_material_without_it() {
        // the paper's zirconia without its melt object (an older profile) gets the paper's
        let bare = Material {
            melt: None,
            ..Material::zirconia()
        };
        assert_eq!(bare.melt_or_paper(), Ok(Material::zirconia().melt.unwrap()));
        // any other material without one cannot be spread
        let other = Material {
            latent_heat_J_kg: 7e5,
            ..bare
        };
        assert!(other
            .melt_or_paper()
            .unwrap_err()
            .contains("no `melt` object"));
    }

    #[test]
    fn surface_tension_follows_its_slope_and_stays_positive() {
        let m = Melt {
            surface_tension_N_m: 0.7,
            surface_tension_T_K: 2500.0,
            surface_tension_dT_N_mK: -1e-4,
            ..Material::zirconia().melt.unwrap()
        };
        assert!((m.surface_tension_at(2600.0) - 0.69).abs() < 1e-12);
        assert!((m.surface_tension_at(1e5) - 0.07).abs() < 1e-15);
    }
}
