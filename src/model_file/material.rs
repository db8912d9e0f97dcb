//! The `[[material]]` section: materials that `[[shaft]]` entries refer to by name.

use super::source::{FileError, KeyPath};
use super::{both, neither};
use crate::error::Error;
use crate::material::{Material, ShearProperty, TemperatureTable};
use serde::{Deserialize, Serialize};

/// A `[[material]]` entry: an isotropic linear-elastic [`Material`], with exactly one of
/// `poisson_ratio` and `shear_modulus`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialEntry {
    /// The name `[[shaft]]` entries use to refer to it; unique in the file.
    pub name: String,
    /// Density ρ \[kg/m³\].
    pub density: f64,
    /// Young's modulus E \[Pa\].
    pub youngs_modulus: f64,
    /// Poisson's ratio ν \[-\], in (−1, 0.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson_ratio: Option<f64>,
    /// Shear modulus G \[Pa\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_modulus: Option<f64>,
    /// Secant coefficient of thermal expansion α \[1/K\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thermal_expansion: Option<f64>,
    /// Young's modulus \[Pa\] against temperature \[°C\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_table: Option<TableEntry>,
    /// Instantaneous thermal expansion coefficient \[1/K\] against temperature \[°C\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thermal_expansion_table: Option<TableEntry>,
}

/// A property tabulated against temperature, `{ temperatures = [...], values = [...] }`
/// (a [`TemperatureTable`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableEntry {
    /// Strictly increasing temperatures \[°C\].
    pub temperatures: Vec<f64>,
    /// The property at each temperature, as many as `temperatures`.
    pub values: Vec<f64>,
}

impl TableEntry {
    /// The table, validated; `path` is its place. An error is reported at `temperatures` if
    /// they fail with any values, else at `values`.
    fn to_table(&self, path: &KeyPath) -> Result<TemperatureTable, FileError> {
        TemperatureTable::new(self.temperatures.clone(), self.values.clone()).map_err(|e| {
            let ones = vec![1.0; self.temperatures.len()];
            let key = match TemperatureTable::new(self.temperatures.clone(), ones) {
                Err(_) => "temperatures",
                Ok(_) => "values",
            };
            FileError::from_error_at(path, key, &e)
        })
    }
}

impl MaterialEntry {
    /// The material, validated ([`Material::validate`]); `path` is the entry's place.
    fn to_material(&self, path: &KeyPath) -> Result<Material, FileError> {
        let (nu, g) = ("poisson_ratio", "shear_modulus");
        let shear = match (self.poisson_ratio, self.shear_modulus) {
            (Some(v), None) => ShearProperty::PoissonRatio(v),
            (None, Some(v)) => ShearProperty::ShearModulus(v),
            (Some(_), Some(_)) => return Err(both(path, nu, g)),
            (None, None) => return Err(neither(path, nu, g)),
        };
        let mut material =
            Material::new(self.name.clone(), self.density, self.youngs_modulus, shear);
        material.thermal_expansion = self.thermal_expansion;
        if let Some(table) = &self.youngs_modulus_table {
            let table = table.to_table(&path.key("youngs_modulus_table"))?;
            material = material.with_youngs_modulus_table(table);
        }
        if let Some(table) = &self.thermal_expansion_table {
            let table = table.to_table(&path.key("thermal_expansion_table"))?;
            material = material.with_thermal_expansion_table(table);
        }
        material
            .validate(&format!("material \"{}\"", self.name))
            .map_err(|e| {
                let mut error = FileError::from_error(path, &e);
                // ν = E/(2G) − 1 of a material given by its shear modulus; the moduli of E(T).
                let poisson = matches!(
                    &e,
                    Error::InvalidParameter { field, .. } if field.ends_with("poisson_ratio")
                );
                if poisson && self.shear_modulus.is_some() {
                    error.retarget("poisson_ratio", "shear_modulus");
                    error.note(format!(
                        "ν = E/(2G) − 1 of {path}.youngs_modulus and {path}.shear_modulus"
                    ));
                }
                error.refine("youngs_modulus_table", "values");
                error
            })?;
        Ok(material)
    }
}

/// The file's materials by name, validated.
#[derive(Debug, Clone, Default)]
pub(super) struct Materials(Vec<Material>);

impl Materials {
    /// Validates the `[[material]]` entries; names must be unique.
    pub(super) fn new(entries: &[MaterialEntry]) -> Result<Self, FileError> {
        let section = KeyPath::root().key("material");
        let mut materials: Vec<Material> = Vec::with_capacity(entries.len());
        for (i, entry) in entries.iter().enumerate() {
            let path = section.index(i);
            if let Some(first) = materials.iter().position(|m| m.name == entry.name) {
                return Err(FileError::at(
                    path.key("name"),
                    format!(
                        "material \"{}\" is already defined by material[{first}]",
                        entry.name
                    ),
                ));
            }
            materials.push(entry.to_material(&path)?);
        }
        Ok(Self(materials))
    }

    /// The material called `name`, named at `path` (a `material` key).
    pub(super) fn get(&self, name: &str, path: &KeyPath) -> Result<&Material, FileError> {
        self.0.iter().find(|m| m.name == name).ok_or_else(|| {
            let known: Vec<String> = self.0.iter().map(|m| format!("\"{}\"", m.name)).collect();
            let defined = if known.is_empty() {
                "the file defines no [[material]]".to_string()
            } else {
                format!("the file defines {}", known.join(", "))
            };
            FileError::at(
                path.clone(),
                format!("unknown material \"{name}\"; {defined}"),
            )
        })
    }
}
