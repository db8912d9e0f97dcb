//! Elastic materials, with optional temperature tables for the thermal analyses.

use crate::error::{Error, Result, finite, positive};
use crate::limits::{DENSITY, SHEAR_MODULUS, YOUNGS_MODULUS};

/// How the shear stiffness of a material is given: either is a common input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShearProperty {
    /// Poisson's ratio ν \[-\], so that G = E / (2 (1 + ν)).
    PoissonRatio(f64),
    /// Shear modulus G \[Pa\], so that ν = E / (2 G) − 1.
    ShearModulus(f64),
}

/// A property tabulated against temperature, interpolated linearly and held constant outside
/// the table.
#[derive(Debug, Clone, PartialEq)]
pub struct TemperatureTable {
    temperatures: Vec<f64>,
    values: Vec<f64>,
}

impl TemperatureTable {
    /// A table from strictly increasing temperatures \[°C\] and the property's values there.
    ///
    /// # Errors
    /// [`Error::InvalidTable`] if empty, of unequal lengths, not strictly increasing, or not finite.
    pub fn new(temperatures: Vec<f64>, values: Vec<f64>) -> Result<Self> {
        let bad = |reason: &str| Error::InvalidTable {
            field: "temperature table".into(),
            reason: reason.into(),
        };
        if temperatures.is_empty() {
            return Err(bad("no entries"));
        }
        if temperatures.len() != values.len() {
            return Err(bad("temperatures and values differ in length"));
        }
        if temperatures.iter().chain(&values).any(|v| !v.is_finite()) {
            return Err(bad("every entry must be finite"));
        }
        if temperatures.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad("temperatures must be strictly increasing"));
        }
        Ok(Self {
            temperatures,
            values,
        })
    }

    /// Tabulated temperatures \[°C\].
    pub fn temperatures(&self) -> &[f64] {
        &self.temperatures
    }

    /// Tabulated values.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The value at `temperature` \[°C\], linear between entries, constant beyond the ends.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`"temperature table: temperature"`) for a non-finite
    /// temperature.
    pub fn at(&self, temperature: f64) -> Result<f64> {
        let t = finite("temperature table: temperature", temperature)?;
        Ok(self.value_at(t))
    }

    /// [`TemperatureTable::at`] of a finite `temperature`.
    fn value_at(&self, temperature: f64) -> f64 {
        let (i, j, t) = crate::interp::locate(&self.temperatures, temperature);
        self.values[i] + t * (self.values[j] - self.values[i])
    }
}

/// An isotropic linear-elastic material.
///
/// ```
/// use rotordyn::{Material, ShearProperty};
/// let steel = Material::new("steel", 7850.0, 200e9, ShearProperty::PoissonRatio(0.3))
///     .with_thermal_expansion(1.2e-5);
/// assert!((steel.shear_modulus() - 200e9 / 2.6).abs() < 1.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// A name for reports.
    pub name: String,
    /// Density ρ \[kg/m³\].
    pub density: f64,
    /// Young's modulus E \[Pa\] at the reference temperature.
    pub youngs_modulus: f64,
    /// Poisson's ratio or shear modulus.
    pub shear: ShearProperty,
    /// Secant coefficient of thermal expansion α \[1/K\], if known.
    pub thermal_expansion: Option<f64>,
    /// Young's modulus \[Pa\] against temperature \[°C\], if known.
    pub youngs_modulus_table: Option<TemperatureTable>,
    /// Instantaneous thermal expansion coefficient \[1/K\] against temperature \[°C\], if known.
    pub thermal_expansion_table: Option<TemperatureTable>,
}

impl Material {
    /// A material from density ρ \[kg/m³\], Young's modulus E \[Pa\] and its shear property.
    /// Values are checked by [`Material::validate`] (called by the rotor builder).
    pub fn new(
        name: impl Into<String>,
        density: f64,
        youngs_modulus: f64,
        shear: ShearProperty,
    ) -> Self {
        Self {
            name: name.into(),
            density,
            youngs_modulus,
            shear,
            thermal_expansion: None,
            youngs_modulus_table: None,
            thermal_expansion_table: None,
        }
    }

    /// The paper's shaft steel (Table 1): ρ = 7850 kg/m³, E = 200 GPa, ν = 0.3.
    pub fn paper_steel() -> Self {
        Self::new(
            "steel (Tang et al., Table 1)",
            7850.0,
            200e9,
            ShearProperty::PoissonRatio(0.3),
        )
    }

    /// Sets the thermal expansion coefficient α \[1/K\].
    pub fn with_thermal_expansion(mut self, alpha: f64) -> Self {
        self.thermal_expansion = Some(alpha);
        self
    }

    /// Sets the table E(T) \[Pa\] over \[°C\].
    pub fn with_youngs_modulus_table(mut self, table: TemperatureTable) -> Self {
        self.youngs_modulus_table = Some(table);
        self
    }

    /// Sets the table α(T) \[1/K\] over \[°C\].
    pub fn with_thermal_expansion_table(mut self, table: TemperatureTable) -> Self {
        self.thermal_expansion_table = Some(table);
        self
    }

    /// Young's modulus E(T) \[Pa\] at `temperature` \[°C\]: the table if given, else the
    /// constant [`Material::youngs_modulus`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite temperature (with or without a table).
    pub fn youngs_modulus_at(&self, temperature: f64) -> Result<f64> {
        let t = finite(format!("material {}: temperature", self.name), temperature)?;
        Ok(self
            .youngs_modulus_table
            .as_ref()
            .map_or(self.youngs_modulus, |table| table.value_at(t)))
    }

    /// The free thermal strain from `reference` to `temperature` \[°C\],
    /// `ε_T = ∫_{T_ref}^{T} α(τ) dτ`: exact for the piecewise-linear instantaneous table
    /// α(T) (held constant beyond its ends), else `α (T − T_ref)` with the secant coefficient.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if the material has no thermal expansion data or a
    /// temperature is not finite.
    pub fn thermal_strain(&self, temperature: f64, reference: f64) -> Result<f64> {
        finite("thermal strain: temperature", temperature)?;
        finite("thermal strain: reference temperature", reference)?;
        if let Some(table) = &self.thermal_expansion_table {
            return Ok(integral(table, temperature) - integral(table, reference));
        }
        match self.thermal_expansion {
            Some(alpha) => Ok(alpha * (temperature - reference)),
            None => Err(Error::InvalidParameter {
                field: format!("material {}: thermal_expansion", self.name),
                value: f64::NAN,
                reason: "is needed for thermal strains (set a coefficient or a table)",
            }),
        }
    }

    /// Shear modulus G \[Pa\].
    pub fn shear_modulus(&self) -> f64 {
        match self.shear {
            ShearProperty::PoissonRatio(nu) => self.youngs_modulus / (2.0 * (1.0 + nu)),
            ShearProperty::ShearModulus(g) => g,
        }
    }

    /// Poisson's ratio ν \[-\].
    pub fn poisson_ratio(&self) -> f64 {
        match self.shear {
            ShearProperty::PoissonRatio(nu) => nu,
            ShearProperty::ShearModulus(g) => self.youngs_modulus / (2.0 * g) - 1.0,
        }
    }

    /// Checks every property; `context` names the material's use in error messages.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite or non-positive density, modulus or shear
    /// modulus, a density outside [`limits::DENSITY`](crate::limits::DENSITY), a Young's
    /// modulus or table modulus outside
    /// [`limits::YOUNGS_MODULUS`](crate::limits::YOUNGS_MODULUS), a shear modulus (given, or
    /// derived from Poisson's ratio) outside
    /// [`limits::SHEAR_MODULUS`](crate::limits::SHEAR_MODULUS), a Poisson's ratio outside
    /// (−1, 0.5), or a non-finite expansion coefficient.
    pub fn validate(&self, context: &str) -> Result<()> {
        let density = format!("{context}: density");
        DENSITY.check(&*density, positive(&*density, self.density)?)?;
        let modulus = format!("{context}: youngs_modulus");
        YOUNGS_MODULUS.check(&*modulus, positive(&*modulus, self.youngs_modulus)?)?;
        match self.shear {
            ShearProperty::ShearModulus(g) => {
                let field = format!("{context}: shear_modulus");
                SHEAR_MODULUS.check(&*field, positive(&*field, g)?)?;
            }
            ShearProperty::PoissonRatio(_) => {}
        }
        let nu = self.poisson_ratio();
        if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
            return Err(Error::InvalidParameter {
                field: format!("{context}: poisson_ratio"),
                value: nu,
                reason: "must lie in (-1, 0.5)",
            });
        }
        if let ShearProperty::PoissonRatio(_) = self.shear
            && !SHEAR_MODULUS.contains(self.shear_modulus())
        {
            // G = E / (2 (1 + ν)) grows without bound as ν → −1.
            return Err(Error::InvalidParameter {
                field: format!("{context}: poisson_ratio"),
                value: nu,
                reason: DERIVED_SHEAR_MODULUS,
            });
        }
        if let Some(alpha) = self.thermal_expansion {
            finite(format!("{context}: thermal_expansion"), alpha)?;
        }
        let bad_modulus = self
            .youngs_modulus_table
            .iter()
            .flat_map(|t| t.values())
            .find(|&&e| !YOUNGS_MODULUS.contains(e));
        if let Some(&e) = bad_modulus {
            return Err(Error::InvalidParameter {
                field: format!("{context}: youngs_modulus_table"),
                value: e,
                reason: YOUNGS_MODULUS.describe(),
            });
        }
        Ok(())
    }
}

/// The error reason of a Poisson's ratio whose shear modulus leaves
/// [`limits::SHEAR_MODULUS`](crate::limits::SHEAR_MODULUS) (tested to match it).
const DERIVED_SHEAR_MODULUS: &str =
    "gives a shear modulus E / (2 (1 + ν)) outside the plausible range [1e2, 1e16] Pa";

/// `∫_{T_0}^{t} v(τ) dτ` of the piecewise-linear table `v` held constant beyond its ends, from
/// its first temperature `T_0` (negative below it).
fn integral(table: &TemperatureTable, t: f64) -> f64 {
    let (ts, vs) = (table.temperatures(), table.values());
    let mut sum = 0.0;
    if t <= ts[0] {
        return vs[0] * (t - ts[0]);
    }
    for k in 1..ts.len() {
        let (a, b) = (ts[k - 1], ts[k]);
        if t <= b {
            let vt = table.value_at(t);
            return sum + 0.5 * (vs[k - 1] + vt) * (t - a);
        }
        sum += 0.5 * (vs[k - 1] + vs[k]) * (b - a);
    }
    sum + vs[ts.len() - 1] * (t - ts[ts.len() - 1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_derived_shear_modulus_reason_states_the_modulus_range() {
        let range = crate::limits::SHEAR_MODULUS;
        let bounds = format!("[{:e}, {:e}] {}", range.min, range.max, range.unit);
        assert!(DERIVED_SHEAR_MODULUS.ends_with(&bounds), "{bounds}");
        let m = Material::new("m", 1.0, 1e14, ShearProperty::PoissonRatio(-1.0 + 1e-12));
        let e = m.validate("m").unwrap_err();
        assert!(e.to_string().contains("poisson_ratio"), "{e}");
    }
}
