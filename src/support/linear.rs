//! Linear bearings: constant or frequency-tabulated 2×2 stiffness and damping.

use super::{Support, SupportCoefficients};
use crate::error::{Error, Result, finite};
use crate::limits::{BEARING_DAMPING, BEARING_STIFFNESS, Range};

/// Support coefficients tabulated against frequency, interpolated linearly.
///
/// Outside the tabulated range the nearest end value is held (constant extrapolation).
#[derive(Debug, Clone, PartialEq)]
pub struct CoefficientTable {
    frequencies: Vec<f64>,
    coefficients: Vec<SupportCoefficients>,
}

impl CoefficientTable {
    /// A table from strictly increasing, finite, non-negative `frequencies` \[rad/s\] and one
    /// set of finite coefficients per frequency, each 0 or of a magnitude within
    /// [`limits::BEARING_STIFFNESS`](crate::limits::BEARING_STIFFNESS) (stiffness) and
    /// [`limits::BEARING_DAMPING`](crate::limits::BEARING_DAMPING) (damping).
    ///
    /// # Errors
    /// [`Error::InvalidTable`] if the table is empty, the lengths differ, the frequencies are
    /// not strictly increasing, or any value is not finite or outside its range.
    pub fn new(frequencies: Vec<f64>, coefficients: Vec<SupportCoefficients>) -> Result<Self> {
        let bad = |reason: String| Error::InvalidTable {
            field: "bearing coefficients".into(),
            reason,
        };
        if frequencies.is_empty() {
            return Err(bad("no entries".into()));
        }
        if frequencies.len() != coefficients.len() {
            return Err(bad(format!(
                "{} frequencies but {} coefficient sets",
                frequencies.len(),
                coefficients.len()
            )));
        }
        if let Some(f) = frequencies.iter().find(|f| !(f.is_finite() && **f >= 0.0)) {
            return Err(bad(format!("frequency {f} is not finite and >= 0")));
        }
        if frequencies.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad("frequencies must be strictly increasing".into()));
        }
        if let Some(i) = coefficients.iter().position(|c| !c.is_finite()) {
            return Err(bad(format!("coefficients at entry {i} are not finite")));
        }
        for (i, c) in coefficients.iter().enumerate() {
            let sets = [
                ("k", &c.stiffness, BEARING_STIFFNESS),
                ("c", &c.damping, BEARING_DAMPING),
            ];
            for (name, values, range) in sets {
                if let Some(reason) = out_of_range(name, values, range) {
                    return Err(bad(format!("entry {i}: {reason}")));
                }
            }
        }
        Ok(Self {
            frequencies,
            coefficients,
        })
    }

    /// Tabulated frequencies \[rad/s\].
    pub fn frequencies(&self) -> &[f64] {
        &self.frequencies
    }

    /// Coefficients at `omega` \[rad/s\] by linear interpolation, held constant outside the
    /// table.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`"bearing coefficients: frequency"`) for a non-finite
    /// `omega`.
    pub fn at(&self, omega: f64) -> Result<SupportCoefficients> {
        let omega = finite("bearing coefficients: frequency", omega)?;
        Ok(self.value_at(omega))
    }

    /// [`CoefficientTable::at`] of a finite `omega`.
    fn value_at(&self, omega: f64) -> SupportCoefficients {
        let (i, j, t) = crate::interp::locate(&self.frequencies, omega);
        let (a, b) = (&self.coefficients[i], &self.coefficients[j]);
        let lerp = |p: &[[f64; 2]; 2], q: &[[f64; 2]; 2]| {
            std::array::from_fn(|r| std::array::from_fn(|s| p[r][s] + t * (q[r][s] - p[r][s])))
        };
        SupportCoefficients {
            stiffness: lerp(&a.stiffness, &b.stiffness),
            damping: lerp(&a.damping, &b.damping),
        }
    }
}

/// A linear bearing: 2×2 stiffness and damping, constant or tabulated against frequency.
///
/// ```
/// use rotordyn::LinearBearing;
/// let b = LinearBearing::isotropic(1e7, 500.0).unwrap();
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LinearBearing {
    table: CoefficientTable,
}

impl LinearBearing {
    /// Isotropic bearing: k_xx = k_yy = `stiffness` \[N/m\], c_xx = c_yy = `damping` \[N·s/m\].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if either value is not finite, negative, or not 0 and
    /// outside [`limits::BEARING_STIFFNESS`](crate::limits::BEARING_STIFFNESS) or
    /// [`limits::BEARING_DAMPING`](crate::limits::BEARING_DAMPING).
    pub fn isotropic(stiffness: f64, damping: f64) -> Result<Self> {
        let k = crate::error::non_negative("bearing stiffness", stiffness)?;
        BEARING_STIFFNESS.check_or_zero("bearing stiffness", k)?;
        let c = crate::error::non_negative("bearing damping", damping)?;
        BEARING_DAMPING.check_or_zero("bearing damping", c)?;
        Self::constant(SupportCoefficients::isotropic(stiffness, damping))
    }

    /// Constant, possibly anisotropic and cross-coupled coefficients.
    ///
    /// # Errors
    /// As [`CoefficientTable::new`]: a coefficient that is not finite, or not 0 and of a
    /// magnitude outside its range.
    pub fn constant(coefficients: SupportCoefficients) -> Result<Self> {
        Ok(Self {
            table: CoefficientTable::new(vec![0.0], vec![coefficients])?,
        })
    }

    /// Coefficients tabulated against frequency.
    pub fn tabulated(table: CoefficientTable) -> Self {
        Self { table }
    }

    /// The coefficient table (a single entry for a constant bearing).
    pub fn table(&self) -> &CoefficientTable {
        &self.table
    }
}

impl Support for LinearBearing {
    fn coefficients(&self, omega: f64) -> Result<SupportCoefficients> {
        let omega = crate::error::finite("bearing frequency", omega)?;
        Ok(self.table.value_at(omega.abs()))
    }

    fn is_frequency_dependent(&self) -> bool {
        self.table.frequencies.len() > 1
    }
}

/// Why a 2×2 coefficient block `values` (named `name`, e.g. `"k"`) is outside `range`: the
/// first entry that is neither 0 nor of a magnitude within it.
fn out_of_range(name: &str, values: &[[f64; 2]; 2], range: Range) -> Option<String> {
    const AXES: [&str; 2] = ["x", "y"];
    for (i, row) in values.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            if let Err(e) = range.check_magnitude(format!("{name}{}{}", AXES[i], AXES[j]), v) {
                return Some(e.to_string());
            }
        }
    }
    None
}
