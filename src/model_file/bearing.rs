//! The `[[linear_bearing]]` section: constant or frequency-tabulated 2×2 stiffness and
//! damping.

use super::source::{FileError, KeyPath};
use super::{Add, Context, Entry, location, support_at};
use crate::support::{CoefficientTable, LinearBearing, SupportCoefficients};
use serde::de::{self, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};
use std::fmt;
use std::sync::Arc;

/// A `[[linear_bearing]]` entry: a [`LinearBearing`] at `node` or `position` (exactly one).
///
/// Coefficient `kij` (`cij`) is the force along `i` per displacement (velocity) along `j`.
/// Without `frequencies` each coefficient is a number; with `frequencies` each is an array of
/// as many values (or a number, the same at every frequency), interpolated linearly and held
/// constant outside the table. Absent coefficients are 0.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearBearingEntry {
    /// Node index, from 0 at the left end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Axial position z \[m\] from the left end; must be a node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// Node whose motion the bearing responds to; default: where it acts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor_node: Option<usize>,
    /// Strictly increasing, non-negative frequencies of motion \[rad/s\] of a tabulated
    /// bearing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequencies: Option<Vec<f64>>,
    /// k_xx \[N/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kxx: Option<Coefficient>,
    /// k_xy \[N/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kxy: Option<Coefficient>,
    /// k_yx \[N/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kyx: Option<Coefficient>,
    /// k_yy \[N/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kyy: Option<Coefficient>,
    /// c_xx \[N·s/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cxx: Option<Coefficient>,
    /// c_xy \[N·s/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cxy: Option<Coefficient>,
    /// c_yx \[N·s/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cyx: Option<Coefficient>,
    /// c_yy \[N·s/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cyy: Option<Coefficient>,
}

/// One bearing coefficient: a number, or one number per tabulated frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Coefficient {
    /// The same value at every frequency.
    Constant(f64),
    /// One value per entry of `frequencies`.
    Table(Vec<f64>),
}

impl<'de> Deserialize<'de> for Coefficient {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct CoefficientVisitor;

        impl<'de> Visitor<'de> for CoefficientVisitor {
            type Value = Coefficient;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or an array of numbers")
            }

            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Coefficient, E> {
                Ok(Coefficient::Constant(v))
            }

            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Coefficient, E> {
                Ok(Coefficient::Constant(v as f64))
            }

            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Coefficient, E> {
                Ok(Coefficient::Constant(v as f64))
            }

            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Coefficient, A::Error> {
                let mut values = Vec::with_capacity(seq.size_hint().unwrap_or(0));
                while let Some(v) = seq.next_element::<f64>()? {
                    values.push(v);
                }
                Ok(Coefficient::Table(values))
            }
        }

        deserializer.deserialize_any(CoefficientVisitor)
    }
}

/// Where a coefficient goes in [`SupportCoefficients`].
type Slot = fn(&mut SupportCoefficients) -> &mut f64;

impl LinearBearingEntry {
    /// The eight coefficients with their keys and places.
    fn coefficients(&self) -> [(&'static str, &Option<Coefficient>, Slot); 8] {
        [
            ("kxx", &self.kxx, |c| &mut c.stiffness[0][0]),
            ("kxy", &self.kxy, |c| &mut c.stiffness[0][1]),
            ("kyx", &self.kyx, |c| &mut c.stiffness[1][0]),
            ("kyy", &self.kyy, |c| &mut c.stiffness[1][1]),
            ("cxx", &self.cxx, |c| &mut c.damping[0][0]),
            ("cxy", &self.cxy, |c| &mut c.damping[0][1]),
            ("cyx", &self.cyx, |c| &mut c.damping[1][0]),
            ("cyy", &self.cyy, |c| &mut c.damping[1][1]),
        ]
    }

    /// The coefficient sets, one per frequency (one for a constant bearing); with `only`, of
    /// that key alone, the others 0.
    fn table(
        &self,
        path: &KeyPath,
        only: Option<&str>,
    ) -> Result<Vec<SupportCoefficients>, FileError> {
        let n = self.frequencies.as_ref().map_or(1, Vec::len);
        let mut table = vec![SupportCoefficients::isotropic(0.0, 0.0); n];
        for (key, value, slot) in self.coefficients() {
            if only.is_some_and(|only| only != key) {
                continue;
            }
            let values = match (value, &self.frequencies) {
                (None, _) => continue,
                (Some(Coefficient::Constant(v)), _) => vec![*v; n],
                (Some(Coefficient::Table(v)), Some(_)) if v.len() == n => v.clone(),
                (Some(Coefficient::Table(v)), Some(_)) => {
                    return Err(FileError::at(
                        path.key(key),
                        format!("needs {n} values, one per frequency; has {}", v.len()),
                    ));
                }
                (Some(Coefficient::Table(_)), None) => {
                    return Err(FileError::at(
                        path.key(key),
                        "an array of values needs `frequencies`",
                    ));
                }
            };
            for (coefficients, v) in table.iter_mut().zip(values) {
                *slot(coefficients) = v;
            }
        }
        Ok(table)
    }

    /// The bearing of the coefficient sets `table`, by the model's checks.
    fn make(&self, table: Vec<SupportCoefficients>) -> crate::Result<LinearBearing> {
        match (&self.frequencies, table.as_slice()) {
            (None, [constant]) => LinearBearing::constant(*constant),
            (frequencies, _) => {
                CoefficientTable::new(frequencies.clone().unwrap_or_default(), table)
                    .map(LinearBearing::tabulated)
            }
        }
    }

    /// The bearing, validated.
    fn to_bearing(&self, path: &KeyPath) -> Result<LinearBearing, FileError> {
        let table = self.table(path, None)?;
        self.make(table).map_err(|e| self.blame(path, &e))
    }

    /// The key that makes the model reject the bearing with `error`, which names the
    /// coefficients together: `frequencies` if the table fails without any coefficient, else
    /// the first coefficient that fails alone.
    fn blame(&self, path: &KeyPath, error: &crate::Error) -> FileError {
        let n = self.frequencies.as_ref().map_or(1, Vec::len);
        let zeros = vec![SupportCoefficients::isotropic(0.0, 0.0); n];
        if self.frequencies.is_some() && self.make(zeros).is_err() {
            return FileError::from_error_at(path, "frequencies", error);
        }
        let fails_alone = |key: &str| {
            self.table(path, Some(key))
                .is_ok_and(|table| self.make(table).is_err())
        };
        self.coefficients()
            .into_iter()
            .find(|(key, value, _)| value.is_some() && fails_alone(key))
            .map_or_else(
                || FileError::from_error(path, error),
                |(key, ..)| FileError::from_error_at(path, key, error),
            )
    }
}

impl Entry for LinearBearingEntry {
    fn to_item(&self, _: &Context, path: &KeyPath) -> Result<Add, FileError> {
        let at = location(self.node, self.position, path)?;
        let bearing = self.to_bearing(path)?;
        Ok(support_at(at, self.sensor_node, Arc::new(bearing)))
    }
}
