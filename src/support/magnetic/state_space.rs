//! A single-input single-output linear state-space model with five states: the exact
//! controller dynamics of one AMB axis (errata E14).

use crate::error::{Error, Result};
use nalgebra::{RowSVector, SMatrix, SVector};
use num_complex::Complex64;

/// ẋ = A x + B u, y = C x + D u, five states, scalar input u and output y.
///
/// Used for one axis of a magnetic bearing, with the state order of [`StateSpace::STATES`]
/// (see [`Controller::current_realization`](super::Controller::current_realization)):
/// - the *current realization* maps sensor displacement u \[m\] to coil control current
///   y = i_c \[A\] and equals H(s);
/// - the *force realization* ([`MagneticBearing::force_realization`](super::MagneticBearing::force_realization))
///   has the same A and B and maps the (collocated) displacement u \[m\] to the force on the
///   rotor y \[N\], equal to −Z(s) = −k_x − k_i·H(s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateSpace {
    /// State matrix A \[1/s\] (5×5).
    pub a: SMatrix<f64, 5, 5>,
    /// Input matrix B (5×1), in state units per metre per second.
    pub b: SVector<f64, 5>,
    /// Output matrix C (1×5), in output units per state unit.
    pub c: RowSVector<f64, 5>,
    /// Feedthrough D, in output units per metre.
    pub d: f64,
}

impl StateSpace {
    /// Names of the five states, in order: integral-action voltage \[V\], derivative-filter
    /// voltage \[V\], first and second Padé delay states \[V\], amplifier (coil control)
    /// current \[A\].
    pub const STATES: [&'static str; 5] = [
        "integrator",
        "derivative_filter",
        "pade_1",
        "pade_2",
        "amplifier_current",
    ];

    /// The transfer function C (sI − A)⁻¹ B + D at the complex frequency `s` \[rad/s\].
    ///
    /// # Errors
    /// [`Error::Singular`] if sI − A is singular (s is an eigenvalue of A), [`Error::Numerical`]
    /// if the result is not finite.
    pub fn transfer(&self, s: Complex64) -> Result<Complex64> {
        let a = self.a.map(|v| Complex64::new(v, 0.0));
        let m = SMatrix::<Complex64, 5, 5>::identity() * s - a;
        let rhs = self.b.map(|v| Complex64::new(v, 0.0));
        let x = m.lu().solve(&rhs).ok_or(Error::Singular {
            what: "state-space resolvent sI − A",
            condition: f64::INFINITY,
            hint: "s is an eigenvalue of A (a pole of the realization)",
        })?;
        let y = self
            .c
            .iter()
            .zip(x.iter())
            .map(|(ci, xi)| *xi * *ci)
            .sum::<Complex64>()
            + self.d;
        if y.re.is_finite() && y.im.is_finite() {
            Ok(y)
        } else {
            Err(Error::Numerical {
                what: "state-space transfer function",
                reason: format!("not finite at s = {s}"),
            })
        }
    }
}
