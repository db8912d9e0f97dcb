//! A single-input single-output linear state-space model of any size, possibly improper: the
//! exact controller dynamics of one AMB axis (errata E14).

use crate::error::{Error, Result};
use crate::support::{AxisDynamics, size_mismatch};
use nalgebra::{DMatrix, DVector, RowDVector};
use num_complex::Complex64;

/// ẋ = A x + B u, y = C x + D u + D_v u̇: n ≥ 0 states, scalar input u and output y.
///
/// Its transfer function is `C (sI − A)⁻¹ B + D + D_v·s`; `D_v ≠ 0` (an improper model, a
/// velocity feedthrough) only for a loop with an unfiltered derivative and an ideal amplifier.
///
/// Used for one axis of a magnetic bearing, with the states named in
/// [`states`](Self::states), a subsequence of [`StateSpace::ALL_STATES`] (see
/// [`Controller::current_realization`](super::Controller::current_realization)):
/// - the *current realization* maps sensor displacement u \[m\] to coil control current
///   y = i_c \[A\] and equals H(s);
/// - the *force realization* ([`MagneticBearing::force_realization`](super::MagneticBearing::force_realization))
///   has the same A and B and maps the (collocated) displacement u \[m\] to the force on the
///   rotor y \[N\], equal to −Z(s) = −k_x − k_i·H(s).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix A \[1/s\] (n×n).
    pub a: DMatrix<f64>,
    /// Input matrix B (n×1), in state units per metre per second.
    pub b: DVector<f64>,
    /// Output matrix C (1×n), in output units per state unit.
    pub c: RowDVector<f64>,
    /// Feedthrough D, in output units per metre.
    pub d: f64,
    /// Velocity feedthrough D_v, in output units per metre per second: the output has the
    /// term D_v·u̇.
    pub d_velocity: f64,
    /// The name of each state, in order (entries of [`StateSpace::ALL_STATES`]).
    pub states: Vec<&'static str>,
}

impl StateSpace {
    /// Names of the states a magnetic-bearing realization can have, in their order:
    /// integral-action voltage \[V\], derivative-filter voltage \[V\], first and second Padé
    /// delay states \[V\], amplifier (coil control) current \[A\]. A realization has the subset
    /// that its controller needs ([`Controller::current_realization`](super::Controller::current_realization)).
    pub const ALL_STATES: [&'static str; 5] = [
        "integrator",
        "derivative_filter",
        "pade_1",
        "pade_2",
        "amplifier_current",
    ];

    /// Number of states n.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }

    /// The transfer function C (sI − A)⁻¹ B + D + D_v·s at the complex frequency `s` \[rad/s\].
    ///
    /// # Errors
    /// [`Error::Numerical`] if the matrices' sizes disagree or the result is not finite,
    /// [`Error::Singular`] if sI − A is singular (s is an eigenvalue of A).
    pub fn transfer(&self, s: Complex64) -> Result<Complex64> {
        if let Some(reason) = size_mismatch(&self.a, &self.b, &self.c) {
            return Err(Error::Numerical {
                what: "state-space transfer function",
                reason,
            });
        }
        let n = self.n_states();
        let mut y = s * self.d_velocity + self.d;
        if n > 0 {
            let m = DMatrix::<Complex64>::from_fn(n, n, |i, j| {
                let identity = if i == j { s } else { Complex64::new(0.0, 0.0) };
                identity - self.a[(i, j)]
            });
            let rhs = self.b.map(|v| Complex64::new(v, 0.0));
            let x = m.lu().solve(&rhs).ok_or(Error::Singular {
                what: "state-space resolvent sI − A",
                condition: f64::INFINITY,
                hint: "s is an eigenvalue of A (a pole of the realization)",
            })?;
            y += self
                .c
                .iter()
                .zip(x.iter())
                .map(|(ci, xi)| *xi * *ci)
                .sum::<Complex64>();
        }
        if y.re.is_finite() && y.im.is_finite() {
            Ok(y)
        } else {
            Err(Error::Numerical {
                what: "state-space transfer function",
                reason: format!("not finite at s = {s}"),
            })
        }
    }

    /// The same states with the output `gain·y + offset·u`: C, D_v times `gain`, D times
    /// `gain` plus `offset`.
    pub(super) fn with_output(self, gain: f64, offset: f64) -> Self {
        Self {
            c: self.c * gain,
            d: gain * self.d + offset,
            d_velocity: gain * self.d_velocity,
            ..self
        }
    }
}

impl From<StateSpace> for AxisDynamics {
    /// The support-axis form of a realization whose output is the force on the rotor \[N\]
    /// (state names dropped).
    fn from(ss: StateSpace) -> Self {
        Self {
            a: ss.a,
            b: ss.b,
            c: ss.c,
            d: ss.d,
            d_velocity: ss.d_velocity,
        }
    }
}
