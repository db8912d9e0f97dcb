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
    /// Number of global DOFs of the rotor the load was built for.
    n_dofs: usize,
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
        Ok(Self {
            unbalances,
            n_dofs: rotor.n_dofs(),
        })
    }

    /// The unbalances.
    pub fn unbalances(&self) -> &[Unbalance] {
        &self.unbalances
    }

    /// Number of global DOFs of the rotor the load was built for: the length of its vectors.
    pub fn n_dofs(&self) -> usize {
        self.n_dofs
    }

    /// Checks that the load was built for a rotor of `n_dofs` global DOFs; `what` names the
    /// caller.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] naming both sizes.
    pub fn check_rotor(&self, what: &str, n_dofs: usize) -> Result<()> {
        if n_dofs == self.n_dofs {
            Ok(())
        } else {
            Err(Error::SizeMismatch {
                what: format!("{what}: DOFs of the unbalance load's rotor"),
                expected: n_dofs,
                found: self.n_dofs,
            })
        }
    }

    /// Checks that a vector of `len` global DOFs, `what`, fits the load's rotor.
    fn check_size(&self, what: &str, len: usize) -> Result<()> {
        if len == self.n_dofs {
            Ok(())
        } else {
            Err(Error::SizeMismatch {
                what: format!("unbalance load: {what}"),
                expected: self.n_dofs,
                found: len,
            })
        }
    }

    /// Complex amplitudes of the forces at spin `speed` \[rad/s\], global numbering of
    /// `n_dofs` DOFs, which must be those of the rotor the load was built for.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] for another `n_dofs`; [`Error::InvalidParameter`] for a
    /// non-finite speed or forces that overflow.
    pub fn amplitudes(&self, n_dofs: usize, speed: f64) -> Result<Vec<Complex64>> {
        self.check_size("number of DOFs of the amplitudes", n_dofs)?;
        let speed = crate::limits::SPEED.check_magnitude("unbalance load: speed", speed)?;
        let mut f = vec![Complex64::new(0.0, 0.0); n_dofs];
        for u in &self.unbalances {
            let fx = Complex64::from_polar(force(u, speed)?, u.phase);
            f[Dof::X.global(u.node)] += fx;
            f[Dof::Y.global(u.node)] += Complex64::new(0.0, -1.0) * fx;
        }
        Ok(f)
    }

    /// Adds the forces at time `t` \[s\] and spin `speed` \[rad/s\] to `f`, in global
    /// numbering of the rotor the load was built for.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] for an `f` of another length; [`Error::InvalidParameter`] for a
    /// non-finite speed or time, or forces that overflow.
    pub fn add_at(&self, speed: f64, t: f64, f: &mut [f64]) -> Result<()> {
        self.check_size("length of the force vector", f.len())?;
        let speed = crate::limits::SPEED.check_magnitude("unbalance load: speed", speed)?;
        let t = finite("unbalance load: time", t)?;
        for u in &self.unbalances {
            let (s, c) = (speed * t + u.phase).sin_cos();
            let a = force(u, speed)?;
            f[Dof::X.global(u.node)] += a * c;
            f[Dof::Y.global(u.node)] += a * s;
        }
        Ok(())
    }
}

/// The force amplitude m e Ω² \[N\] of `u` at `speed`, unless it overflows.
fn force(u: &Unbalance, speed: f64) -> Result<f64> {
    finite(
        format!("unbalance at node {}: force m·e·Ω²", u.node),
        u.magnitude * speed * speed,
    )
}
