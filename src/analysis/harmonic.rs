//! Steady-state harmonic response, exact for the linear model of Eq. 17.
//!
//! For a load `f(t) = Re(F e^{jΩt})` at spin Ω the steady state `q(t) = Re(Q e^{jΩt})` solves
//!
//! ```text
//! [ K + K_s(Ω) − Ω² M + jΩ (C + C_s(Ω) − Ω G) ] Q = F
//! ```
//!
//! on the free lateral DOFs. The supports are evaluated at Ω, which is exact here: for
//! synchronous motion the motion frequency is the spin (errata E6), and a magnetic bearing's
//! impedance at jΩ is exactly `K_amb(Ω) + jΩ C_amb(Ω)` (the actuator/sensor split keeps
//! non-collocated sensors exact). The steady state exists only if the system is stable — check
//! with [`Modal`](crate::Modal) under the exact policy.
//!
//! All frequencies share one sparsity pattern, so the symbolic LU is computed once.

use crate::error::{Error, Result, finite};
use crate::load::UnbalanceLoad;
use crate::model::{DofSelection, GlobalMatrix, Rotor};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Col, c64};
use num_complex::Complex64;

/// Harmonic (synchronous) response analysis.
///
/// ```
/// # use rotordyn::*;
/// # let steel = Material::paper_steel();
/// let rotor = RotorBuilder::new()
///     .shaft(ShaftSegment::solid(0.6, 0.04, &steel).with_elements(6))
///     .disk(3, Disk::new(10.0, 0.05, 0.1))
///     .support(0, LinearBearing::isotropic(1e7, 500.0)?)
///     .support(6, LinearBearing::isotropic(1e7, 500.0)?)
///     .build()?;
/// let unbalance = UnbalanceLoad::new(&rotor, vec![Unbalance::disk(3, 10.0, 1e-5, 0.0)])?;
/// let q = HarmonicResponse::new(&rotor)?.unbalance(&unbalance, 300.0)?;
/// let x = q[Dof::X.global(3)];
/// assert!(x.norm() > 0.0);
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug)]
pub struct HarmonicResponse<'a> {
    rotor: &'a Rotor,
    free: DofSelection,
    /// Structural K, M, G, C restricted to the free DOFs, as triplets in one fixed order.
    k: GlobalMatrix,
    m: GlobalMatrix,
    g: GlobalMatrix,
    c: Option<GlobalMatrix>,
    symbolic: Option<SymbolicLu<usize>>,
}

impl<'a> HarmonicResponse<'a> {
    /// Prepares the structural matrices of `rotor`.
    ///
    /// # Errors
    /// Allocation failure of the sparse matrices.
    pub fn new(rotor: &'a Rotor) -> Result<Self> {
        let free = rotor.free_lateral_dofs();
        Ok(Self {
            k: free.restrict_matrix(&rotor.stiffness_matrix()?)?,
            m: free.restrict_matrix(&rotor.mass_matrix()?)?,
            g: free.restrict_matrix(&rotor.gyroscopic_matrix()?)?,
            c: None,
            symbolic: None,
            free,
            rotor,
        })
    }

    /// An extra global damping matrix C (e.g. Rayleigh damping).
    ///
    /// # Errors
    /// A matrix of the wrong size.
    pub fn damping(mut self, c: &GlobalMatrix) -> Result<Self> {
        self.rotor.check_global_matrix("damping matrix", c)?;
        self.c = Some(self.free.restrict_matrix(c)?);
        self.symbolic = None;
        Ok(self)
    }

    /// The complex amplitudes `Q` (global numbering, constrained and axial DOFs zero) of the
    /// steady response to the load amplitudes `load` (global numbering) at spin `speed` \[rad/s\].
    ///
    /// # Errors
    /// A load of the wrong length or with non-finite entries, support errors at `speed` (a
    /// magnetic bearing needs Ω > 0), or a singular dynamic stiffness (an undamped resonance).
    pub fn solve(&mut self, speed: f64, load: &[Complex64]) -> Result<Vec<Complex64>> {
        finite("harmonic response: speed", speed)?;
        let n_dofs = self.rotor.n_dofs();
        if load.len() != n_dofs || load.iter().any(|f| !(f.re.is_finite() && f.im.is_finite())) {
            return Err(Error::InvalidParameter {
                field: "harmonic response: load".into(),
                value: load.len() as f64,
                reason: "must have one finite complex amplitude per DOF",
            });
        }
        let a = self.dynamic_stiffness(speed)?;
        if self.symbolic.is_none() {
            self.symbolic =
                Some(
                    SymbolicLu::try_new(a.symbolic()).map_err(|e| Error::Numerical {
                        what: "harmonic response",
                        reason: format!("{e:?}"),
                    })?,
                );
        }
        let symbolic = self.symbolic.clone().ok_or(Error::Numerical {
            what: "harmonic response",
            reason: "no symbolic factorization".into(),
        })?;
        let singular = || Error::Singular {
            what: "dynamic stiffness of the harmonic response",
            condition: f64::INFINITY,
            hint: "an undamped resonance, or a rotor without enough supports",
        };
        let lu = Lu::try_new_with_symbolic(symbolic, a.as_ref()).map_err(|_| singular())?;
        let local = self.free.restrict_vector(load);
        let mut x = Col::<c64>::from_fn(local.len(), |i| local[i]);
        lu.solve_in_place(x.as_mat_mut());
        if x.iter().any(|v| !(v.re.is_finite() && v.im.is_finite())) {
            return Err(singular());
        }
        let solved: Vec<Complex64> = x.iter().copied().collect();
        Ok(self.free.expand_vector(&solved, n_dofs))
    }

    /// The steady response to an unbalance at spin `speed` \[rad/s\].
    ///
    /// # Errors
    /// As [`HarmonicResponse::solve`].
    pub fn unbalance(&mut self, unbalance: &UnbalanceLoad, speed: f64) -> Result<Vec<Complex64>> {
        let f = unbalance.amplitudes(self.rotor.n_dofs(), speed);
        self.solve(speed, &f)
    }

    /// The unbalance response at each of `speeds` \[rad/s\]: a Bode sweep.
    ///
    /// # Errors
    /// As [`HarmonicResponse::solve`] at any speed.
    pub fn unbalance_sweep(
        &mut self,
        unbalance: &UnbalanceLoad,
        speeds: &[f64],
    ) -> Result<Vec<Vec<Complex64>>> {
        speeds
            .iter()
            .map(|&w| self.unbalance(unbalance, w))
            .collect()
    }

    /// K + K_s − Ω²M + jΩ(C + C_s − ΩG) on the free DOFs, every structural entry present so that
    /// the pattern does not depend on Ω.
    fn dynamic_stiffness(&self, speed: f64) -> Result<SparseColMat<usize, c64>> {
        let n = self.free.len();
        let mut t: Vec<Triplet<usize, usize, c64>> = Vec::new();
        let mut add = |a: &GlobalMatrix, s: c64| {
            for j in 0..a.ncols() {
                for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                    t.push(Triplet::new(i, j, s * v));
                }
            }
        };
        let jw = c64::new(0.0, speed);
        add(&self.k, c64::new(1.0, 0.0));
        add(&self.m, c64::new(-speed * speed, 0.0));
        add(&self.g, -jw * speed);
        if let Some(c) = &self.c {
            add(c, jw);
        }
        // Support entries are pushed even when zero, to keep the pattern fixed.
        for s in self.rotor.supports() {
            let coef = s.support.coefficients(speed.abs())?;
            let k = s.stiffness_entries(&coef.stiffness, [false; 2]);
            let c = s.damping_entries(&coef.damping);
            let on_free = |(r, col, v): (usize, usize, f64), scale: c64| {
                Some(Triplet::new(
                    self.free.local_index(r)?,
                    self.free.local_index(col)?,
                    scale * v,
                ))
            };
            t.extend(k.into_iter().filter_map(|e| on_free(e, c64::new(1.0, 0.0))));
            t.extend(c.into_iter().filter_map(|e| on_free(e, jw)));
        }
        SparseColMat::try_new_from_triplets(n, n, &t).map_err(|e| Error::Numerical {
            what: "harmonic response",
            reason: format!("{e:?}"),
        })
    }
}
