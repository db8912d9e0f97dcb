//! Supports controlled digitally: a controller that samples the sensor at a period T, with a
//! zero-order hold and a true delay of whole samples, driving an analog remainder (docs/theory.md
//! §6, *Sampled control*).

use super::AxisDynamics;
use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector, RowDVector};

/// A discrete-time single-input single-output controller, run at the sampling instants
/// t_k = k·T:
///
/// ```text
/// x_{k+1} = A x_k + B u_k,     v_k = C x_k + D u_k
/// ```
///
/// with u_k the sensor displacement at t_k \[m\] and v_k its output (for a magnetic bearing the
/// voltage command to the power amplifier \[V\]). Any number of states, 0 included.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteController {
    /// State matrix A (n×n).
    pub a: DMatrix<f64>,
    /// Input matrix B (n×1).
    pub b: DVector<f64>,
    /// Output matrix C (1×n).
    pub c: RowDVector<f64>,
    /// Feedthrough D.
    pub d: f64,
}

impl DiscreteController {
    /// Number of states n.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }

    /// Checks that the sizes agree and every entry is finite.
    ///
    /// # Errors
    /// [`Error::Numerical`] naming what is wrong.
    pub fn validate(&self) -> Result<()> {
        let reason = if let Some(sizes) = super::size_mismatch(&self.a, &self.b, &self.c) {
            sizes
        } else if !(self.a.iter().chain(&self.b).chain(&self.c))
            .chain([&self.d])
            .all(|v| v.is_finite())
        {
            "an entry is not finite".into()
        } else {
            return Ok(());
        };
        Err(Error::Numerical {
            what: "discrete controller",
            reason,
        })
    }
}

/// One axis of a digitally controlled support: the discrete controller and the analog part
/// its held output drives. The force on the rotor along the axis is
///
/// ```text
/// f = −K_a u_a + C z + F·v(t),      ż = A z + E·v(t),      v(t) = v_{k−m} on [t_k, t_{k+1})
/// ```
///
/// with `K_a` the support's [`actuator_stiffness`](super::Support::actuator_stiffness), `z` the
/// analog states ([`SampledAxis::analog`]: its `B` is zero, the sensor does not drive them), `E`
/// their input vector ([`SampledAxis::input`]), `F` a direct force per unit output
/// ([`SampledAxis::feedthrough`], for an analog part without states) and `m` the delay in
/// samples.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledAxis {
    /// The discrete controller, from the sensor displacement to its output v.
    pub controller: DiscreteController,
    /// The analog states (A, C; B = 0, D = D_v = 0).
    pub analog: AxisDynamics,
    /// E: the input of the analog states per unit of v.
    pub input: DVector<f64>,
    /// F: force on the rotor per unit of v, directly \[N\].
    pub feedthrough: f64,
}

impl SampledAxis {
    /// Checks the sizes and that every entry is finite.
    ///
    /// # Errors
    /// [`Error::Numerical`] naming what is wrong.
    pub fn validate(&self) -> Result<()> {
        self.controller.validate()?;
        self.analog.validate()?;
        if self.input.len() != self.analog.n_states() || !self.feedthrough.is_finite() {
            return Err(Error::Numerical {
                what: "sampled support axis",
                reason: format!(
                    "{} analog states but an input vector of {}, or a non-finite feedthrough",
                    self.analog.n_states(),
                    self.input.len()
                ),
            });
        }
        if self.input.iter().any(|v| !v.is_finite()) {
            return Err(Error::Numerical {
                what: "sampled support axis",
                reason: "an input entry is not finite".into(),
            });
        }
        Ok(())
    }
}
