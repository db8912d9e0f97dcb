//! Undamped, non-rotating modal analysis: `K φ = ω² M φ` on the free lateral DOFs.
//!
//! The symmetric problem is reduced with the Cholesky factor `M = L Lᵀ` to the standard
//! symmetric eigenproblem `L⁻¹ K L⁻ᵀ v = ω² v`, `φ = L⁻ᵀ v`, so that the mode shapes come out
//! mass-normalized (`φᵀ M φ = 1`). Supports enter with their stiffness at a chosen frequency;
//! only the symmetric part of K is used (the skew part of cross-coupled or non-collocated
//! supports is circulatory: it does no work over a cycle of a real mode; use
//! [`Modal`](crate::Modal) for its effect). These frequencies feed the Rayleigh damping of
//! Section 2.4.

use crate::error::{Error, Result, non_negative};
use crate::model::Rotor;
use crate::model::dof::sparse_from_triplets;
use faer::sparse::Triplet;
use faer::{Mat, Side};

/// One undamped mode.
#[derive(Debug, Clone, PartialEq)]
pub struct UndampedMode {
    /// ω² \[rad²/s²\]; negative for a statically divergent mode (e.g. on negative stiffness).
    pub omega_squared: f64,
    /// Natural frequency √ω² \[rad/s\], with the sign of ω² (negative marks a divergent mode).
    pub natural_frequency: f64,
    /// Mass-normalized shape in global DOF order (5 per node; constrained and axial DOFs 0).
    pub shape: Vec<f64>,
}

/// Undamped modal analysis (`K φ = ω² M φ`).
///
/// ```
/// # use rotordyn::*;
/// # let steel = Material::paper_steel();
/// let rotor = RotorBuilder::new()
///     .beam_theory(BeamTheory::EulerBernoulli)
///     .shaft(ShaftSegment::solid(1.0, 0.05, &steel).with_elements(20))
///     .pinned(0)
///     .pinned(20)
///     .build()?;
/// let modes = UndampedModal::new(&rotor).solve()?;
/// let exact = std::f64::consts::PI.powi(2) * (200e9 * 0.05f64.powi(2) / 16.0 / 7850.0).sqrt();
/// assert!((modes[0].natural_frequency / exact - 1.0).abs() < 1e-6);
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct UndampedModal<'a> {
    rotor: &'a Rotor,
    support_frequency: f64,
}

impl<'a> UndampedModal<'a> {
    /// Supports evaluated at ω = 0.
    pub fn new(rotor: &'a Rotor) -> Self {
        Self {
            rotor,
            support_frequency: 0.0,
        }
    }

    /// Frequency \[rad/s\] at which the support stiffnesses are evaluated (a magnetic bearing
    /// with integral action needs ω > 0, e.g. the running speed, as in the paper).
    pub fn support_frequency(mut self, omega: f64) -> Self {
        self.support_frequency = omega;
        self
    }

    /// All modes, sorted by ω².
    ///
    /// # Errors
    /// A support error at the chosen frequency, a mass matrix that is not positive definite,
    /// or an eigensolver failure.
    pub fn solve(&self) -> Result<Vec<UndampedMode>> {
        let rotor = self.rotor;
        non_negative(
            "undamped modal analysis: support_frequency",
            self.support_frequency,
        )?;
        let free = rotor.free_lateral_dofs();
        let mut triplets = Vec::new();
        let k = rotor.stiffness_matrix()?;
        for j in 0..k.ncols() {
            for (i, &v) in k.row_idx_of_col(j).zip(k.val_of_col(j)) {
                triplets.push(Triplet::new(i, j, v));
            }
        }
        for s in rotor.supports() {
            let c = s.support.coefficients(self.support_frequency)?;
            for (r, col, v) in s.stiffness_entries(&c.stiffness, [false; 2]) {
                // Symmetric part: half to (r, c), half to (c, r).
                triplets.push(Triplet::new(r, col, 0.5 * v));
                triplets.push(Triplet::new(col, r, 0.5 * v));
            }
        }
        let k = free
            .restrict_matrix(&sparse_from_triplets(rotor.n_dofs(), &triplets)?)?
            .to_dense();
        let m = free.restrict_matrix(&rotor.mass_matrix()?)?.to_dense();
        // Jacobi scaling S = diag(M_ii^{-1/2}) first: translations and rotations differ by
        // orders of magnitude, and the reduction below would lose the low frequencies.
        let n = m.nrows();
        let scale: Vec<f64> = (0..n)
            .map(|i| 1.0 / m[(i, i)].abs().sqrt().max(f64::MIN_POSITIVE))
            .collect();
        let m = Mat::from_fn(n, n, |i, j| scale[i] * m[(i, j)] * scale[j]);
        let k = Mat::from_fn(n, n, |i, j| scale[i] * k[(i, j)] * scale[j]);
        let llt = m.llt(Side::Lower).map_err(|_| Error::Numerical {
            what: "mass matrix",
            reason: "not positive definite on the free lateral DOFs".into(),
        })?;
        // A = L⁻¹ K L⁻ᵀ, symmetric.
        let mut l_inv = Mat::<f64>::zeros(n, n);
        faer::linalg::triangular_inverse::invert_lower_triangular(
            l_inv.as_mut(),
            llt.L(),
            faer::Par::Seq,
        );
        let a = &l_inv * &k * l_inv.transpose();
        let a = Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
        // The general eigensolver, not `self_adjoint_eigen`: faer 0.24's symmetric solver loses
        // accuracy (~1e-11 ‖A‖) on the exactly degenerate x/y pairs of isotropic rotors.
        let eig = a.eigen().map_err(|e| Error::Numerical {
            what: "undamped eigenproblem",
            reason: format!("{e:?}"),
        })?;
        let s = eig.S().column_vector();
        let u = eig.U();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&x, &y| s[x].re.total_cmp(&s[y].re));
        Ok(order
            .into_iter()
            .map(|j| {
                let w2 = s[j].re;
                let v: Vec<f64> = (0..n).map(|i| u[(i, j)].re).collect();
                let norm = v
                    .iter()
                    .map(|x| x * x)
                    .sum::<f64>()
                    .sqrt()
                    .max(f64::MIN_POSITIVE);
                // φ = S L⁻ᵀ v / ‖v‖, so that φᵀ M φ = 1.
                let local: Vec<f64> = (0..n)
                    .map(|i| scale[i] * (i..n).map(|r| l_inv[(r, i)] * v[r]).sum::<f64>() / norm)
                    .collect();
                UndampedMode {
                    omega_squared: w2,
                    natural_frequency: w2.signum() * w2.abs().sqrt(),
                    shape: free.expand_vector(&local, rotor.n_dofs()),
                }
            })
            .collect())
    }
}
