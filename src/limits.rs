//! The limits of the crate's inputs, in one place: plausible ranges of the physical parameters
//! and caps on the sizes of models and runs.
//!
//! Every physical parameter is checked against its range when the object that holds it is
//! built ([`RotorBuilder::build`](crate::RotorBuilder::build), the constructors of
//! [`LinearBearing`](crate::LinearBearing), [`CoefficientTable`](crate::CoefficientTable), the
//! magnetic-bearing builders, [`TemperatureTable`](crate::TemperatureTable) consumers): a value
//! outside it is an [`Error::InvalidParameter`] naming the field, with the value and the
//! accepted range in the message. The ranges are generous, many orders of magnitude beyond any
//! machine (a Young's modulus from 1 kPa, a gel, to 1 PPa, ten times diamond's stiffness). They
//! exist so that a typo or a hostile file (a modulus of 1e-300 Pa, a diameter of 1e9 m) is
//! refused up front, instead of overflowing inside an analysis or spinning inside an
//! eigensolver: matrices built from parameters within these ranges stay well inside the
//! floating-point range.
//!
//! Signs and zeros follow the parameter: a diameter must lie within [`LENGTH`]; a bore may also
//! be 0 (a solid section); a bearing's cross-coupled stiffness may be negative, so there the
//! magnitude must be 0 or within [`BEARING_STIFFNESS`].
//!
//! Each [`Range`] is inclusive: `min ≤ value ≤ max`, NaN and infinities excluded.

use crate::error::{Error, Result};

/// The most shaft elements a rotor may have, in all its segments (the builder and model files,
/// [`model_file::MAX_ELEMENTS`](crate::model_file::MAX_ELEMENTS), share it): a guard against a
/// typo or a hostile input asking for more memory than a machine has.
pub const MAX_ELEMENTS: usize = 100_000;

/// The most cells of the thermal grid of a
/// [`SteadyConduction`](crate::thermal::SteadyConduction) (radial × axial): a cell size typed
/// a thousand times too small is an error, not an allocation failure.
pub const MAX_THERMAL_CELLS: usize = 2_000_000;

/// The most iterations an iterative analysis may be asked for (the mode-frequency iteration
/// of [`Modal::iteration`](crate::Modal::iteration), the critical-speed refinement of
/// [`Campbell::refinement`](crate::Campbell::refinement)), each a full eigenvalue solve.
pub const MAX_ITERATIONS: usize = 10_000;

/// Checks an iteration count against [`MAX_ITERATIONS`].
pub(crate) fn check_iterations(field: &str, iterations: usize) -> Result<usize> {
    if iterations <= MAX_ITERATIONS {
        Ok(iterations)
    } else {
        Err(Error::InvalidParameter {
            field: field.into(),
            value: iterations as f64,
            reason: TOO_MANY_ITERATIONS,
        })
    }
}

/// The reason of [`check_iterations`] (tested to name [`MAX_ITERATIONS`]).
const TOO_MANY_ITERATIONS: &str = "must be at most 10000 (limits::MAX_ITERATIONS)";

/// A plausible range `[min, max]` of a physical parameter, in SI units (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Smallest accepted value (> 0).
    pub min: f64,
    /// Largest accepted value.
    pub max: f64,
    /// The SI unit, e.g. `"Pa"`; empty for a dimensionless quantity.
    pub unit: &'static str,
    /// The error reason of [`Range::check`], with the range written out.
    reason: &'static str,
    /// The error reason of [`Range::check_or_zero`].
    reason_or_zero: &'static str,
    /// The error reason of [`Range::check_magnitude`].
    reason_magnitude: &'static str,
}

/// A [`Range`] from literal bounds, with its error texts.
macro_rules! range {
    ($min:literal, $max:literal, $unit:literal) => {
        Range {
            min: $min,
            max: $max,
            unit: $unit,
            reason: concat!(
                "must lie in the plausible range [",
                $min,
                ", ",
                $max,
                "] ",
                $unit
            ),
            reason_or_zero: concat!(
                "must be 0 or lie in the plausible range [",
                $min,
                ", ",
                $max,
                "] ",
                $unit
            ),
            reason_magnitude: concat!(
                "must be 0 or of a magnitude in the plausible range [",
                $min,
                ", ",
                $max,
                "] ",
                $unit
            ),
        }
    };
}

impl Range {
    /// True if `value` is finite and `min ≤ value ≤ max`.
    pub fn contains(&self, value: f64) -> bool {
        value.is_finite() && self.min <= value && value <= self.max
    }

    /// `value` if [`Range::contains`] it, else [`Error::InvalidParameter`] naming `field`.
    pub(crate) fn check(&self, field: impl Into<String>, value: f64) -> Result<f64> {
        self.checked(field, value, self.contains(value), self.reason)
    }

    /// `value` if it is 0 or in the range.
    pub(crate) fn check_or_zero(&self, field: impl Into<String>, value: f64) -> Result<f64> {
        let ok = value == 0.0 || self.contains(value);
        self.checked(field, value, ok, self.reason_or_zero)
    }

    /// `value` if it is 0 or its magnitude is in the range (a coefficient of either sign).
    pub(crate) fn check_magnitude(&self, field: impl Into<String>, value: f64) -> Result<f64> {
        let ok = value == 0.0 || self.contains(value.abs());
        self.checked(field, value, ok, self.reason_magnitude)
    }

    fn checked(
        &self,
        field: impl Into<String>,
        value: f64,
        ok: bool,
        reason: &'static str,
    ) -> Result<f64> {
        if ok {
            Ok(value)
        } else {
            Err(Error::InvalidParameter {
                field: field.into(),
                value,
                reason,
            })
        }
    }

    /// The error text of a value outside the range, e.g. for a table entry.
    pub(crate) fn describe(&self) -> &'static str {
        self.reason
    }
}

/// Density ρ \[kg/m³\]: from a thin gas (scaled models use densities down to 1e-6) to ten times
/// osmium.
pub const DENSITY: Range = range!(1e-6, 1e6, "kg/m³");

/// Young's modulus E \[Pa\] (also every entry of a table E(T)).
pub const YOUNGS_MODULUS: Range = range!(1e3, 1e15, "Pa");

/// Shear modulus G \[Pa\], given or derived from Poisson's ratio ν as E / (2 (1 + ν)): at least
/// E/3 for ν < 0.5, unbounded as ν → −1.
pub const SHEAR_MODULUS: Range = range!(1e2, 1e16, "Pa");

/// Lengths \[m\]: shaft segments, outer diameters and (when not 0) bores.
pub const LENGTH: Range = range!(1e-6, 1e4, "m");

/// Length of one shaft element \[m\]: a segment within [`LENGTH`] split into up to
/// [`MAX_ELEMENTS`] elements.
pub const ELEMENT_LENGTH: Range = range!(1e-11, 1e4, "m");

/// Masses of disks and point masses \[kg\].
pub const MASS: Range = range!(1e-9, 1e9, "kg");

/// Mass moments of inertia of disks \[kg·m²\] (when not 0).
pub const INERTIA: Range = range!(1e-21, 1e18, "kg·m²");

/// Dimensionless coefficients: the shear coefficient κ and the Padé delay coefficient a (when
/// not 0).
pub const COEFFICIENT: Range = range!(1e-6, 1e6, "");

/// Stiffness coefficients of linear bearings \[N/m\]: 0 or of a magnitude in this range.
pub const BEARING_STIFFNESS: Range = range!(1e-6, 1e15, "N/m");

/// Damping coefficients of linear bearings \[N·s/m\]: 0 or of a magnitude in this range.
pub const BEARING_DAMPING: Range = range!(1e-9, 1e12, "N·s/m");

/// Nominal air gap δ0 of a magnetic bearing \[m\].
pub const AIR_GAP: Range = range!(1e-7, 1.0, "m");

/// Face area A_b of one pole of a magnetic bearing \[m²\].
pub const POLE_AREA: Range = range!(1e-10, 1e2, "m²");

/// Turns N of one pole-pair circuit of a magnetic bearing \[-\] (an effective, not
/// necessarily integer, number).
pub const TURNS: Range = range!(1e-3, 1e7, "");

/// Permeability μ0 of a magnetic bearing's air gap \[H/m\].
pub const PERMEABILITY: Range = range!(1e-8, 1.0, "H/m");

/// Bias current I_b of a magnetic bearing \[A\].
pub const CURRENT: Range = range!(1e-6, 1e5, "A");

/// Gains of a magnetic bearing's control loop, each in its own SI unit: P1 \[V/m\], P2 \[A/V\],
/// P3 \[-\] and (when not 0) kp \[-\], kic \[1/s\], kd \[s\].
pub const GAIN: Range = range!(1e-12, 1e12, "(SI units)");

/// Time constants of a magnetic bearing's control loop \[s\] (when not 0): the amplifier's b,
/// the derivative filter's T0, the delay time Ts and each Padé stage's a·Ts.
pub const TIME_CONSTANT: Range = range!(1e-12, 1e3, "s");

/// Damping ratios ζ of Rayleigh damping \[-\] (when not 0, either sign): a ratio of 1 is
/// critical damping, so 1e3 is far beyond any structure.
pub const DAMPING_RATIO: Range = range!(1e-12, 1e3, "");

/// Spin speed Ω of an analysis \[rad/s\] (when not 0, either sign): up to 1e8 rad/s, some
/// 1e9 rpm, beyond which the gyroscopic terms of any rotor leave the range where its other
/// matrices still count.
pub const SPEED: Range = range!(1e-9, 1e8, "rad/s");

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: [Range; 17] = [
        DENSITY,
        YOUNGS_MODULUS,
        SHEAR_MODULUS,
        LENGTH,
        ELEMENT_LENGTH,
        MASS,
        INERTIA,
        COEFFICIENT,
        BEARING_STIFFNESS,
        BEARING_DAMPING,
        AIR_GAP,
        POLE_AREA,
        TURNS,
        PERMEABILITY,
        CURRENT,
        GAIN,
        TIME_CONSTANT,
    ];

    /// The bounds written in an error text.
    fn bounds(text: &str) -> (f64, f64) {
        let inside = &text[text.find('[').unwrap() + 1..text.find(']').unwrap()];
        let (a, b) = inside.split_once(", ").unwrap();
        (a.parse().unwrap(), b.parse().unwrap())
    }

    /// The error texts write the bounds the checks use.
    #[test]
    fn reasons_state_the_bounds() {
        for r in ALL {
            for text in [r.reason, r.reason_or_zero, r.reason_magnitude] {
                assert_eq!(bounds(text), (r.min, r.max), "{text}");
                assert!(text.trim_end().ends_with(r.unit), "{text}");
            }
            assert!(r.min > 0.0 && r.min < r.max && r.max.is_finite());
        }
        assert_eq!(ELEMENT_LENGTH.min, LENGTH.min / MAX_ELEMENTS as f64);
        // Every E in range has a G = E / (2 (1 + ν)) in range for ν from 0.5 down to −0.5.
        const {
            assert!(SHEAR_MODULUS.min <= YOUNGS_MODULUS.min / 3.0);
            assert!(SHEAR_MODULUS.max >= YOUNGS_MODULUS.max);
        }
        assert!(TOO_MANY_ITERATIONS.contains(&MAX_ITERATIONS.to_string()));
        assert!(
            crate::thermal::conduction::TOO_MANY_CELLS.contains(&MAX_THERMAL_CELLS.to_string())
        );
        assert!(check_iterations("n", MAX_ITERATIONS).is_ok());
        assert!(check_iterations("n", MAX_ITERATIONS + 1).is_err());
        assert_eq!(ELEMENT_LENGTH.max, LENGTH.max);
    }

    #[test]
    fn checks_accept_the_range_and_refuse_the_rest() {
        assert_eq!(LENGTH.check("l", 1e-6), Ok(1e-6));
        assert_eq!(LENGTH.check("l", 1e4), Ok(1e4));
        for bad in [1e9, 1e-300, 0.0, -1.0, f64::NAN, f64::INFINITY] {
            let Err(Error::InvalidParameter { field, value, .. }) = LENGTH.check("l", bad) else {
                panic!("{bad} accepted");
            };
            assert_eq!(field, "l");
            assert!(value == bad || value.is_nan());
        }
        assert_eq!(LENGTH.check_or_zero("l", 0.0), Ok(0.0));
        assert!(LENGTH.check_or_zero("l", -1e-3).is_err());
        assert_eq!(BEARING_STIFFNESS.check_magnitude("k", -1e6), Ok(-1e6));
        assert!(BEARING_STIFFNESS.check_magnitude("k", -1e16).is_err());
        let e = YOUNGS_MODULUS.check("E", 1e-300).unwrap_err().to_string();
        assert_eq!(
            e,
            "invalid E = 1e-300: must lie in the plausible range [1e3, 1e15] Pa"
        );
    }
}
