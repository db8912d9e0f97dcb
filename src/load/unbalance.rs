//! Rotating unbalance forces (Eq. 13).

use crate::error::{Error, Result, finite};
use crate::model::{Dof, Rotor};
use num_complex::Complex64;

/// An unbalance at a node: magnitude m·e \[kg·m\] and phase φ \[rad\] (Eq. 13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unbalance {
    /// Node index.
    pub node: usize,
    /// Unbalance magnitude m·e \[kg·m\] (disk mass times eccentricity).
    pub magnitude: f64,
    /// Angular position φ of the heavy spot at t = 0 \[rad\], from +x toward +y.
    pub phase: f64,
}

impl Unbalance {
    /// The unbalance of a disk of `mass` \[kg\] whose centre of mass is `eccentricity` \[m\] off
    /// the axis, at angle `phase` \[rad\].
    pub fn disk(node: usize, mass: f64, eccentricity: f64, phase: f64) -> Self {
        Self {
            node,
            magnitude: mass * eccentricity,
            phase,
        }
    }
}

/// The unbalance forces of Eq. 13, rotating with the spin Ω about +z:
///
/// ```text
/// F_x = m e Ω² cos(Ωt + φ),   F_y = m e Ω² sin(Ωt + φ)
/// ```
///
/// i.e. complex amplitudes `F_x = m e Ω² e^{jφ}`, `F_y = −j F_x`.
#[derive(Debug, Clone, PartialEq)]
pub struct UnbalanceLoad {
    unbalances: Vec<Unbalance>,
}

impl UnbalanceLoad {
    /// Unbalances on `rotor`'s nodes.
    ///
    /// # Errors
    /// [`Error::NodeOutOfRange`], or a non-finite magnitude or phase.
    pub fn new(rotor: &Rotor, unbalances: Vec<Unbalance>) -> Result<Self> {
        for (i, u) in unbalances.iter().enumerate() {
            if u.node >= rotor.n_nodes() {
                return Err(Error::NodeOutOfRange {
                    what: format!("unbalance {i}"),
                    node: u.node,
                    n_nodes: rotor.n_nodes(),
                });
            }
            finite(format!("unbalance {i}: magnitude"), u.magnitude)?;
            finite(format!("unbalance {i}: phase"), u.phase)?;
        }
        Ok(Self { unbalances })
    }

    /// The unbalances.
    pub fn unbalances(&self) -> &[Unbalance] {
        &self.unbalances
    }

    /// Complex amplitudes of the forces at spin `speed` \[rad/s\], global numbering.
    pub fn amplitudes(&self, n_dofs: usize, speed: f64) -> Vec<Complex64> {
        let mut f = vec![Complex64::new(0.0, 0.0); n_dofs];
        for u in &self.unbalances {
            let fx = Complex64::from_polar(u.magnitude * speed * speed, u.phase);
            f[Dof::X.global(u.node)] += fx;
            f[Dof::Y.global(u.node)] += Complex64::new(0.0, -1.0) * fx;
        }
        f
    }

    /// Adds the forces at time `t` \[s\] and spin `speed` \[rad/s\] to `f` (global numbering).
    pub fn add_at(&self, speed: f64, t: f64, f: &mut [f64]) {
        for u in &self.unbalances {
            let (s, c) = (speed * t + u.phase).sin_cos();
            let a = u.magnitude * speed * speed;
            f[Dof::X.global(u.node)] += a * c;
            f[Dof::Y.global(u.node)] += a * s;
        }
    }
}
