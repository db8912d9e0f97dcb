//! Stability report: the least-damped modes of a modal analysis, each with its class
//! (docs/theory.md §6, *Mode classes*).
//!
//! [`Modal::stability_report`] solves the modal problem as configured (the same supports,
//! damping and speed as the response it accompanies: pass the response's damping matrix) and
//! lists the `count` oscillatory modes of smallest damping ratio, whatever their frequency,
//! with the verdict over every computed eigenvalue.
//!
//! Each mode gets a [`ModeClass`] from three shares, all dimensionless and independent of how
//! the states are scaled. Two are eigenvalue sensitivities, from the right and left
//! eigenvectors φ, ψ of the quadratic form of Eq. 17, `Q(λ) φ = 0`, `ψᵀ Q(λ) = 0`, with
//! `Q(λ) = λ²M + λD' + K' − Σ_a l_a z_a(λ) s_aᵀ` and the supports' internal transfers
//! `z_a(λ) = C (λI − A)⁻¹ B` (actuator entry a, sensor entry s of each support axis):
//!
//! - **inertia share** `ρ_M = −2 (∂λ/∂μ)/λ` for a scaling `M → (1 + μ)M`, `G → (1 + μ)G`
//!   of the rotor's inertia (its density and every disk and point mass),
//!   `ρ_M = 2 ψᵀ(λM − ΩG)φ / ψᵀQ′(λ)φ`: 1 for a mode whose frequency the rotor's inertia sets
//!   against any stiffness (an undamped, non-gyroscopic mass–spring mode, or a rigid mode on
//!   the AMBs' controller stiffness), near 0 for a mode the rotor's inertia does not influence
//!   (a controller pole). Damping and gyroscopics make it complex and move it from 1;
//! - **controller share** `p_c = ∂λ/∂ε` for a common shift `A_z → A_z + εI` of every
//!   support's internal state matrix: the sum of the participation factors (Pérez-Arriaga et
//!   al., 1982) of the internal (controller, delay, amplifier) states,
//!   `p_c = Σ_a ψ_a C (λI − A)⁻² B φ_s / ψᵀQ′(λ)φ`. Large also for rigid modes on AMBs, whose
//!   stiffness the controller makes: reported, not used for the class;
//! - **bending share** `b`: the share of the mode's kinetic-energy norm `φᴴMφ` outside the
//!   rigid-body motions (translation of the centre of mass and tilt about it, in both planes,
//!   M-orthogonal projection); the rigid part splits into translation and tilt.
//!
//! A mode is [`ModeClass::Controller`] if |ρ_M| < [`INERTIA_SHARE_LIMIT`], else
//! [`ModeClass::Flexible`] if b > [`FLEXIBLE_BENDING_SHARE`], else
//! [`ModeClass::RigidCylindrical`] if the translation holds more of the rigid part than the
//! tilt, [`ModeClass::RigidConical`] otherwise. The left eigenvector comes from two steps of
//! inverse iteration with one sparse LU of Q(λ)ᵀ per mode.

use super::modal::{Modal, Mode, Stability, Whirl};
use super::system::{FreeMatrices, SupportTerms};
use crate::error::{Error, Result};
use crate::model::{Dof, DofSelection, Rotor};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, c64};
use num_complex::Complex64;

/// An inertia share |ρ_M| below this makes a mode a controller mode.
pub const INERTIA_SHARE_LIMIT: f64 = 0.5;

/// A bending share above this makes a (non-controller) mode flexible.
pub const FLEXIBLE_BENDING_SHARE: f64 = 0.3;

/// What a mode mostly is ([module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModeClass {
    /// Near-rigid, mostly translation of the centre of mass (bounce).
    RigidCylindrical,
    /// Near-rigid, mostly tilt about the centre of mass (rocking).
    RigidConical,
    /// Bending of the shaft.
    Flexible,
    /// Dominated by the supports' internal (controller, delay, amplifier) states.
    Controller,
}

impl ModeClass {
    /// `"rigid cylindrical"`, `"rigid conical"`, `"flexible"` or `"controller"`.
    pub fn name(self) -> &'static str {
        match self {
            ModeClass::RigidCylindrical => "rigid cylindrical",
            ModeClass::RigidConical => "rigid conical",
            ModeClass::Flexible => "flexible",
            ModeClass::Controller => "controller",
        }
    }
}

/// One mode of a [`StabilityReport`].
#[derive(Debug, Clone, PartialEq)]
pub struct ClassifiedMode {
    /// The mode.
    pub mode: Mode,
    /// Its class.
    pub class: ModeClass,
    /// Inertia share ρ_M (complex; module docs) \[-\].
    pub inertia_share: Complex64,
    /// Controller share p_c (complex; module docs) \[-\].
    pub controller_share: Complex64,
    /// Bending share b in \[0, 1\] \[-\].
    pub bending_share: f64,
    /// Share of the rigid part in translation of the centre of mass, in \[0, 1\] \[-\]
    /// (the rest is tilt).
    pub translation_share: f64,
}

impl ClassifiedMode {
    /// Eigenvalue λ \[1/s\].
    pub fn eigenvalue(&self) -> Complex64 {
        self.mode.eigenvalue
    }

    /// Damping ratio ζ \[-\].
    pub fn damping_ratio(&self) -> f64 {
        self.mode.damping_ratio
    }

    /// Logarithmic decrement δ \[-\].
    pub fn log_dec(&self) -> f64 {
        self.mode.log_dec
    }

    /// Whirl direction.
    pub fn whirl(&self) -> Whirl {
        self.mode.whirl
    }
}

/// Result of [`Modal::stability_report`].
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityReport {
    /// Spin speed Ω \[rad/s\].
    pub speed: f64,
    /// The least-damped oscillatory modes, by damping ratio (smallest first).
    pub modes: Vec<ClassifiedMode>,
    /// Positive real eigenvalues \[1/s\] (static divergence), largest first.
    pub unstable_real_roots: Vec<f64>,
    /// The verdict over every computed eigenvalue.
    pub stability: Stability,
}

impl StabilityReport {
    /// The least-damped mode, if any.
    pub fn least_damped(&self) -> Option<&ClassifiedMode> {
        self.modes.first()
    }

    /// The modes with Re λ > 0, least damped first.
    pub fn unstable_modes(&self) -> impl Iterator<Item = &ClassifiedMode> {
        self.modes.iter().filter(|m| m.mode.eigenvalue.re > 0.0)
    }
}

impl Modal<'_> {
    /// The `count` least-damped oscillatory modes with their classes, and the stability
    /// verdict ([`stability`](super::stability) module docs). Every oscillatory mode is
    /// considered (all of them with the dense solver; with the shift-invert solver the
    /// `max(count, modes)` lowest, and [`Stability::complete`] is false), heavily damped ones
    /// included.
    ///
    /// # Errors
    /// `count` = 0; as [`Modal::solve`]; [`Error::Singular`] if a left eigenvector cannot be
    /// computed.
    pub fn stability_report(&self, count: usize) -> Result<StabilityReport> {
        if count == 0 {
            return Err(Error::InvalidParameter {
                field: "stability report: count".into(),
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        let dense = self.resolved_solver() == super::EigenSolver::Dense;
        let config = self.clone().max_damping_ratio(1.0);
        let config = if dense {
            config.all_modes()
        } else {
            config.modes(self.mode_count().max(count))
        };
        let prepared = config.prepare()?;
        let solution = prepared.solve_at(prepared.speed())?;
        let mut modes = solution.modes;
        modes.sort_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio));
        modes.truncate(count);
        let rigid = RigidBody::new(prepared.rotor(), prepared.free(), prepared.matrices());
        let classified = modes
            .into_iter()
            .map(|mode| {
                let terms = prepared.terms_of(&mode)?;
                let Shares {
                    inertia: inertia_share,
                    controller: controller_share,
                } = sensitivity_shares(prepared.matrices(), solution.speed, &terms, &mode)?;
                let free_shape = prepared.free().restrict_vector(&mode.shape);
                let (bending_share, translation_share) = rigid.shares(&free_shape);
                let class = if inertia_share.norm() < INERTIA_SHARE_LIMIT {
                    ModeClass::Controller
                } else if bending_share > FLEXIBLE_BENDING_SHARE {
                    ModeClass::Flexible
                } else if translation_share >= 0.5 {
                    ModeClass::RigidCylindrical
                } else {
                    ModeClass::RigidConical
                };
                Ok(ClassifiedMode {
                    mode,
                    class,
                    inertia_share,
                    controller_share,
                    bending_share,
                    translation_share,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let report = StabilityReport {
            speed: solution.speed,
            modes: classified,
            unstable_real_roots: solution
                .overdamped
                .iter()
                .copied()
                .filter(|&r| r > 0.0)
                .collect(),
            stability: solution.stability,
        };
        crate::error::finite_results(
            "stability report",
            report.modes.iter().flat_map(|m| {
                [
                    m.inertia_share.re,
                    m.inertia_share.im,
                    m.controller_share.re,
                    m.controller_share.im,
                    m.bending_share,
                    m.translation_share,
                ]
            }),
        )?;
        Ok(report)
    }
}

/// The rigid-body motions of the rotor on its free lateral DOFs, M-orthonormal per plane:
/// translation of the centre of mass and tilt about it.
struct RigidBody<'m> {
    m: &'m crate::model::GlobalMatrix,
    /// `[translation x, tilt x–z, translation y, tilt y–z]`, each M-normalized.
    basis: [Vec<f64>; 4],
}

impl<'m> RigidBody<'m> {
    fn new(rotor: &Rotor, free: &DofSelection, matrices: &'m FreeMatrices) -> Self {
        let z = rotor.node_positions();
        let m = &matrices.m;
        // Displacement of a rigid motion x = a + b z (θy = b) and y = a + b z (θx = −b).
        let motion = |plane: usize, a: f64, b: f64| -> Vec<f64> {
            let mut v = vec![0.0; rotor.n_dofs()];
            for (node, &zn) in z.iter().enumerate() {
                let (u, rotation, sign) = if plane == 0 {
                    (Dof::X, Dof::ThetaY, 1.0)
                } else {
                    (Dof::Y, Dof::ThetaX, -1.0)
                };
                v[u.global(node)] = a + b * zn;
                v[rotation.global(node)] = sign * b;
            }
            free.restrict_vector(&v)
        };
        let inner = |a: &[f64], b: &[f64]| quadratic(m, a, b);
        let basis = [0, 1].map(|plane| {
            let t = motion(plane, 1.0, 0.0);
            let r = motion(plane, 0.0, 1.0);
            let tt = inner(&t, &t);
            // Tilt about the centre of mass: the part of r M-orthogonal to the translation.
            let c = if tt > 0.0 { inner(&t, &r) / tt } else { 0.0 };
            let tilt: Vec<f64> = r.iter().zip(&t).map(|(r, t)| r - c * t).collect();
            [t, tilt].map(|v| {
                let norm = inner(&v, &v).sqrt();
                if norm > 0.0 {
                    v.iter().map(|x| x / norm).collect()
                } else {
                    v
                }
            })
        });
        let [[tx, rx], [ty, ry]] = basis;
        Self {
            m,
            basis: [tx, rx, ty, ry],
        }
    }

    /// `(bending share, translation share of the rigid part)` of a shape on the free DOFs.
    fn shares(&self, phi: &[Complex64]) -> (f64, f64) {
        let (re, im): (Vec<f64>, Vec<f64>) = phi.iter().map(|c| (c.re, c.im)).unzip();
        let total = quadratic(self.m, &re, &re) + quadratic(self.m, &im, &im);
        if total <= 0.0 {
            return (0.0, 0.0);
        }
        let energy = |v: &[f64]| {
            let a = quadratic(self.m, v, &re);
            let b = quadratic(self.m, v, &im);
            a * a + b * b
        };
        let [tx, rx, ty, ry] = self.basis.each_ref().map(|v| energy(v));
        let (translation, tilt) = (tx + ty, rx + ry);
        let rigid = translation + tilt;
        let bending = (1.0 - rigid / total).clamp(0.0, 1.0);
        let translation_share = if rigid > 0.0 {
            translation / rigid
        } else {
            0.0
        };
        (bending, translation_share)
    }
}

/// `aᵀ M b` for the sparse symmetric M.
fn quadratic(m: &crate::model::GlobalMatrix, a: &[f64], b: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (j, &bj) in b.iter().enumerate() {
        for (i, &v) in m.row_idx_of_col(j).zip(m.val_of_col(j)) {
            sum += a[i] * v * bj;
        }
    }
    sum
}

/// The eigenvalue sensitivities of one mode (module docs).
struct Shares {
    inertia: Complex64,
    controller: Complex64,
}

/// The inertia and controller shares of one mode (module docs), from the left eigenvector of
/// the quadratic eigenproblem by inverse iteration on Q(λ)ᵀ.
fn sensitivity_shares(
    matrices: &FreeMatrices,
    speed: f64,
    terms: &SupportTerms,
    mode: &Mode,
) -> Result<Shares> {
    let zero = Complex64::new(0.0, 0.0);
    let axes: Vec<_> = terms
        .dynamics
        .iter()
        .filter_map(|a| Some((a, a.actuator?, a.sensor?)))
        .collect();
    let n = matrices.n();
    let lambda = mode.eigenvalue;
    let (k, d) = matrices.pencil_matrices(speed, terms)?;
    let phi = matrices.free.restrict_vector(&mode.shape);
    let singular = || Error::Singular {
        what: "stability report: left eigenvector",
        condition: f64::INFINITY,
        hint: "the quadratic eigenproblem is singular near the eigenvalue",
    };
    // Q(λ)ᵀ (K' and D' are not symmetric with supports and gyroscopics). The eigenvalue itself
    // makes Q singular in exact arithmetic; a relative offset of 1e-10 keeps the factors
    // finite, and inverse iteration converges in two steps.
    let shift = lambda * (1.0 + 1e-10);
    let mut t: Vec<Triplet<usize, usize, c64>> = Vec::new();
    let mut add = |a: &crate::model::GlobalMatrix, s: Complex64| {
        for j in 0..a.ncols() {
            for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                t.push(Triplet::new(j, i, s * v));
            }
        }
    };
    add(&matrices.m, shift * shift);
    add(&d, shift);
    add(&k, Complex64::new(1.0, 0.0));
    for &(axis, a, s) in &axes {
        t.push(Triplet::new(s, a, -axis.transfer(shift)));
    }
    let qt = SparseColMat::<usize, c64>::try_new_from_triplets(n, n, &t).map_err(|e| {
        Error::Numerical {
            what: "stability report",
            reason: format!("{e:?}"),
        }
    })?;
    let symbolic = SymbolicLu::try_new(qt.symbolic()).map_err(|_| singular())?;
    let lu = Lu::try_new_with_symbolic(symbolic, qt.as_ref()).map_err(|_| singular())?;
    let mut psi = Mat::<c64>::from_fn(n, 1, |i, _| c64::new(1.0 + (i % 7) as f64 * 0.1, 0.3));
    for _ in 0..2 {
        lu.solve_in_place(psi.as_mut());
        let norm = psi.norm_l2();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(singular());
        }
        for i in 0..n {
            psi[(i, 0)] /= norm;
        }
    }
    let dot = |a: &crate::model::GlobalMatrix| -> Complex64 {
        let mut v = vec![zero; n];
        super::system::add_product(a, &phi, &mut v, Complex64::new(1.0, 0.0));
        (0..n).map(|i| psi[(i, 0)] * v[i]).sum()
    };
    let mass = dot(&matrices.m);
    let inertia = 2.0 * (lambda * mass - speed * dot(&matrices.g));
    let controller: Complex64 = axes
        .iter()
        .map(|&(axis, a, s)| psi[(a, 0)] * axis.squared_transfer(lambda) * phi[s])
        .sum();
    // ψᵀ Q′(λ) φ with Q′ = 2λM + D' + Σ l_a C (λI − A)⁻² B s_aᵀ (D' holds −ΩG).
    let total = 2.0 * lambda * mass + dot(&d) + controller;
    if total.norm() == 0.0 || !(total.re.is_finite() && total.im.is_finite()) {
        return Err(singular());
    }
    Ok(Shares {
        inertia: inertia / total,
        controller: controller / total,
    })
}
