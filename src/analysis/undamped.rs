//! Undamped, non-rotating modal analysis: `K φ = ω² M φ` on the free lateral DOFs.
//!
//! Both solvers work on the flexibility form `(K − σM)⁻¹ M φ = φ/(ω² − σ)` with sparse factors
//! (σ = 0 unless K is singular): small models take all its eigenvalues from the dense matrix,
//! large ones the lowest by the Arnoldi iteration (see [`EigenSolver`]).
//! Either way each ω² is accurate relative to itself, however wide the spectrum of a fine
//! mesh. Mode shapes are mass-normalized (`φᵀ M φ = 1`). Supports enter with their stiffness at a chosen frequency;
//! only the symmetric part of K is used (the skew part of cross-coupled or non-collocated
//! supports is circulatory: it does no work over a cycle of a real mode; use
//! [`Modal`](crate::Modal) for its effect). These frequencies feed the Rayleigh damping of
//! Section 2.4.

use super::modal::{AUTO_DENSE_LIMIT, DEFAULT_MEMORY_LIMIT, EigenSolver};
use super::system::{FreeMatrices, check_memory};
use crate::error::{Error, Result, non_negative, positive};
use crate::linalg::from_triplets;
use crate::model::{DofSelection, GlobalMatrix, Rotor};
use faer::sparse::Triplet;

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
    /// Number of modes; `usize::MAX` for all.
    modes: usize,
    solver: EigenSolver,
    memory_limit: f64,
}

impl<'a> UndampedModal<'a> {
    /// Supports evaluated at ω = 0, the 12 lowest modes, [`EigenSolver::Auto`].
    pub fn new(rotor: &'a Rotor) -> Self {
        Self {
            rotor,
            support_frequency: 0.0,
            modes: 12,
            solver: EigenSolver::Auto,
            memory_limit: DEFAULT_MEMORY_LIMIT,
        }
    }

    /// Frequency \[rad/s\] at which the support stiffnesses are evaluated (a magnetic bearing
    /// with integral action needs ω > 0, e.g. the running speed, as in the paper).
    pub fn support_frequency(mut self, omega: f64) -> Self {
        self.support_frequency = omega;
        self
    }

    /// Number of lowest modes to return (default 12).
    pub fn modes(mut self, n: usize) -> Self {
        self.modes = n;
        self
    }

    /// Return every mode (the dense solver, within the memory limit).
    pub fn all_modes(mut self) -> Self {
        self.modes = usize::MAX;
        self
    }

    /// The eigensolver (default [`EigenSolver::Auto`]: dense up to [`AUTO_DENSE_LIMIT`] free
    /// DOFs or for all modes, shift-invert above).
    pub fn solver(mut self, solver: EigenSolver) -> Self {
        self.solver = solver;
        self
    }

    /// Memory the analysis may use \[bytes\] (default [`DEFAULT_MEMORY_LIMIT`]).
    pub fn memory_limit(mut self, bytes: f64) -> Self {
        self.memory_limit = bytes;
        self
    }

    /// The lowest modes, sorted by ω².
    ///
    /// # Errors
    /// A support error at the chosen frequency, a mass matrix that is not positive definite,
    /// [`Error::TooLarge`] beyond the memory limit, or an eigensolver failure, including
    /// [`Error::Numerical`] for a frequency or shape that is not finite.
    pub fn solve(&self) -> Result<Vec<UndampedMode>> {
        let rotor = self.rotor;
        non_negative(
            "undamped modal analysis: support_frequency",
            self.support_frequency,
        )?;
        positive("undamped modal analysis: memory_limit", self.memory_limit)?;
        if self.modes == 0 {
            return Err(Error::InvalidParameter {
                field: "undamped modal analysis: modes".into(),
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        let matrices = FreeMatrices::new(rotor, None)?;
        let k = self.symmetric_stiffness(&matrices.free)?;
        let n = matrices.n();
        let dense = match self.solver {
            EigenSolver::Auto => self.modes == usize::MAX || n <= AUTO_DENSE_LIMIT,
            EigenSolver::Dense => true,
            EigenSolver::ShiftInvert => false,
        };
        let (values, vectors) = if dense {
            check_memory(
                "dense undamped modal solver",
                n,
                8.0 * 6.0 * (n as f64).powi(2) + 16.0 * (n as f64).powi(2),
                self.memory_limit,
                "use EigenSolver::Auto or ShiftInvert for the lowest modes",
            )?;
            matrices.undamped(&k, None, self.memory_limit)?
        } else {
            matrices.undamped(&k, Some(self.modes.min(n)), self.memory_limit)?
        };
        let mut order: Vec<usize> = (0..values.len()).collect();
        order.sort_by(|&x, &y| values[x].total_cmp(&values[y]));
        order.truncate(self.modes);
        let modes: Vec<UndampedMode> = order
            .into_iter()
            .map(|j| {
                let w2 = values[j];
                let v: Vec<f64> = (0..n).map(|i| vectors[(i, j)]).collect();
                // φ / √(φᵀ M φ), so that φᵀ M φ = 1.
                let mut mv = vec![0.0; n];
                for (c, &vc) in v.iter().enumerate() {
                    for (r, &m) in matrices.m.row_idx_of_col(c).zip(matrices.m.val_of_col(c)) {
                        mv[r] += m * vc;
                    }
                }
                let norm = v
                    .iter()
                    .zip(&mv)
                    .map(|(a, b)| a * b)
                    .sum::<f64>()
                    .sqrt()
                    .max(f64::MIN_POSITIVE);
                let local: Vec<f64> = v.iter().map(|x| x / norm).collect();
                UndampedMode {
                    omega_squared: w2,
                    natural_frequency: w2.signum() * w2.abs().sqrt(),
                    shape: matrices.free.expand_vector(&local, rotor.n_dofs()),
                }
            })
            .collect();
        let numbers = modes.iter().flat_map(|m| {
            [m.omega_squared, m.natural_frequency]
                .into_iter()
                .chain(m.shape.iter().copied())
        });
        crate::error::finite_results("undamped modal analysis", numbers)?;
        Ok(modes)
    }

    /// The symmetric part of K + K_s(ω) on the free lateral DOFs.
    fn symmetric_stiffness(&self, free: &DofSelection) -> Result<GlobalMatrix> {
        let rotor = self.rotor;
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
        free.restrict_matrix(&from_triplets(rotor.n_dofs(), &triplets)?)
    }
}
