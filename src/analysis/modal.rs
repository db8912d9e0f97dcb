//! Damped, gyroscopic modal analysis at a spin speed Ω (Eq. 17 with Q = 0).
//!
//! The free lateral system `M q̈ + (C − Ω G) q̇ + K q = 0` (errata E3 for the sign of G) is
//! written in first order, `ẋ = A x` with `x = [q, q̇]` (plus the internal states of supports
//! treated exactly), and `A`'s eigenvalues λ = σ + jω_d give per mode:
//!
//! ```text
//! damped frequency ω_d = Im λ,  natural frequency |λ|,  damping ratio ζ = −Re λ / |λ|,
//! logarithmic decrement δ = −2π Re λ / Im λ
//! ```
//!
//! Complex-conjugate pairs are reported once (Im λ > 0); real eigenvalues (overdamped roots,
//! rigid-body zeros, fast controller poles; |Im λ| ≤ [`REAL_ROOT_TOLERANCE`]·|λ|) are listed
//! separately so that they never pass for low-frequency modes.
//!
//! The eigensolver works on the state matrix in scaled states `[W q, q̇, S z]` (`W` a frequency
//! per DOF, `S` a Parlett–Reinsch balancing of the support states), which keeps the low
//! eigenvalues of fine meshes accurate.
//!
//! **Whirl.** At node i, the orbit of a mode is `x = Re(X_i e^{λt})`, `y = Re(Y_i e^{λt})`, an
//! ellipse of forward (counter-clockwise) and backward circles of radii `R_f,b = |X_i ± jY_i|/2`;
//! its signed sense is `h_i = Im(X_i conj(Y_i)) = R_f² − R_b²` and its whirl ratio
//!
//! ```text
//! r_i = 2 h_i / (|X_i|² + |Y_i|²) = (R_f² − R_b²) / (R_f² + R_b²)   ∈ [−1, 1]
//! ```
//!
//! (+1: circular, counter-clockwise about +z; −1: circular, clockwise; 0: a straight line).
//! One small orbit near a nodal point may turn the other way than the rest of the shaft, so the
//! mode's label comes from the **kinetic-energy-weighted whirl ratio** of the whole shaft,
//!
//! ```text
//! W = ω L_z / (2 T) = 2 Im(Vᴴ M_t U) / (Uᴴ M_t U + Vᴴ M_t V)   ∈ [−1, 1],
//! ```
//!
//! with `L_z` the cycle-averaged angular momentum about z and `T` the cycle-averaged kinetic
//! energy of the translational motion, both of the interpolated displacement field: `U` are the
//! x–z plane coordinates `(x, θy)` of every node, `V` the y–z ones `(y, −θx)`, and `M_t` the
//! translational mass of one plane, i.e. per shaft element the plane block of ρA∫NᵀN dz (Eq. 4,
//! [`ShaftElement::translational_mass_matrix`](crate::ShaftElement::translational_mass_matrix),
//! the same in both planes) plus the masses of disks and point masses at their nodes (rotary
//! inertia is rotational energy and not counted). `M_t` is positive semi-definite, so
//! |W| ≤ 1 by Cauchy–Schwarz; with a lumped (diagonal) `M_t`, W is the average of the `r_i`
//! weighted by each node's share of the kinetic energy. Relative to the spin (multiplied by
//! sign Ω; at Ω = 0 the reference is +z), a mode is [`Whirl::Forward`] if W >
//! [`WHIRL_RATIO_TOLERANCE`], [`Whirl::Backward`] if W < −[`WHIRL_RATIO_TOLERANCE`], else
//! [`Whirl::Mixed`] (planar modes, or forward and backward motion in balance). [`Mode`] keeps W
//! and the per-node `r_i`.
//!
//! **Frequency-dependent supports** (errata E6) follow a [`SupportPolicy`].

use super::axisymmetric::Pairing;
use super::partial::SparseLateralSystem;
use super::system::{LateralSystem, SupportEvaluation, SupportTerms, support_terms};
use crate::error::{Error, Result, finite, positive};
use crate::model::{DOF_PER_NODE, Dof, DofSelection, GlobalMatrix, Rotor, SupportAt};
use faer::Mat;
use num_complex::Complex64;

/// Eigenvalues with |Im λ| ≤ this × |λ| are reported as real (overdamped) roots: ζ > 0.9999995,
/// a decay by more than e^6000 within one period. Besides true real roots this catches the
/// repeated real roots of isotropic rotors, which floating point or the gyroscopic coupling split
/// into pairs with a tiny imaginary part.
pub const REAL_ROOT_TOLERANCE: f64 = 1e-3;

/// Relative growth rate Re λ / |λ| below which an eigenvalue counts as neutral, not unstable:
/// the eigensolver's resolution on stiff models is about 1e-7 of |λ|.
pub const STABILITY_MARGIN: f64 = 1e-6;

/// A mode whose kinetic-energy-weighted whirl ratio satisfies |W| ≤ this is [`Whirl::Mixed`]
/// (module docs). Planar modes come out with |W| at the level of the eigenvectors' rounding,
/// which grows like ε·(ω_max/ω)² with the ratio of the model's highest frequency to the mode's:
/// measured 1e-7 for the bounce modes of a nearly rigid rotor (ω_max/ω ≈ 2·10⁴), below 1e-9
/// for ordinary meshes. 1e-4 stays far above that noise and is the whirl ratio of an ellipse with
/// semi-axes in the ratio 5·10⁻⁵, a straight line for any practical purpose. The ellipticity of
/// a spinning rotor on anisotropic or cross-coupled supports grows in proportion to Ω from 0
/// (measured: W ≈ 5·10⁻⁴ at 50 rad/s for a flexible rotor with k_xy = k_yx = 3e6 N/m), so only
/// the lowest speeds of such a rotor give mixed labels.
pub const WHIRL_RATIO_TOLERANCE: f64 = 1e-4;

/// How frequency-dependent supports are evaluated in a modal analysis (errata E6, E14).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SupportPolicy {
    /// Coefficients at the running speed |Ω| for every mode: what the paper and ROSS do.
    RunningSpeed,
    /// Coefficients at each mode's own damped frequency, found by fixed-point iteration per
    /// mode; non-convergence is an error.
    ModeFrequency,
    /// Supports with internal dynamics ([`Support::dynamics`](crate::Support::dynamics), e.g.
    /// magnetic bearings) enter as their exact state-space models, coupled to the rotor; other
    /// frequency-dependent supports are matched to each mode's frequency as in
    /// [`SupportPolicy::ModeFrequency`]. The reference for stability. The default.
    #[default]
    Exact,
}

/// Which eigensolver a modal analysis uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EigenSolver {
    /// Dense eigendecomposition of the whole (scaled) state matrix: every eigenvalue, any
    /// support policy. The default; right for models up to a few hundred DOFs.
    #[default]
    Dense,
    /// Krylov–Schur on the shift-inverted operator with a sparse LU of K: only the lowest
    /// `2 × modes + 8` eigenvalues, for large models. Supports are evaluated at frequencies
    /// ([`SupportPolicy::RunningSpeed`] or [`SupportPolicy::ModeFrequency`]); the stability
    /// summary covers the computed eigenvalues only.
    ShiftInvert,
}

/// Whirl direction of a mode relative to the spin, by the sign of its kinetic-energy-weighted
/// whirl ratio W ([`Mode::whirl_ratio`], module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Whirl {
    /// The motion turns with the spin: W > [`WHIRL_RATIO_TOLERANCE`].
    Forward,
    /// The motion turns against the spin: W < −[`WHIRL_RATIO_TOLERANCE`].
    Backward,
    /// Planar (straight-line orbits), or forward and backward whirl in balance:
    /// |W| ≤ [`WHIRL_RATIO_TOLERANCE`].
    Mixed,
}

impl Whirl {
    /// `"forward"`, `"backward"` or `"mixed"`.
    pub fn name(self) -> &'static str {
        match self {
            Whirl::Forward => "forward",
            Whirl::Backward => "backward",
            Whirl::Mixed => "mixed",
        }
    }
}

/// One oscillatory mode (a complex-conjugate eigenvalue pair, reported with Im λ > 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Eigenvalue λ \[1/s\].
    pub eigenvalue: Complex64,
    /// Damped natural frequency Im λ \[rad/s\].
    pub damped_frequency: f64,
    /// Undamped natural frequency |λ| \[rad/s\].
    pub natural_frequency: f64,
    /// Damping ratio ζ = −Re λ / |λ| \[-\] (negative: unstable).
    pub damping_ratio: f64,
    /// Logarithmic decrement δ = −2π Re λ / Im λ \[-\].
    pub log_dec: f64,
    /// Whirl direction: the sign of [`Mode::whirl_ratio`], or mixed near zero.
    pub whirl: Whirl,
    /// Kinetic-energy-weighted whirl ratio W = ω L_z / (2T) of the translational motion,
    /// relative to the spin, in \[−1, 1\] \[-\]: +1 pure forward circular, −1 pure backward
    /// circular, 0 planar or balanced (module docs).
    pub whirl_ratio: f64,
    /// Whirl ratio of the orbit at each node, r_i = 2 Im(X_i conj(Y_i)) / (|X_i|² + |Y_i|²),
    /// relative to the spin, in \[−1, 1\] \[-\] (0 at a node that does not translate).
    pub node_whirl_ratios: Vec<f64>,
    /// Frequency at which the frequency-dependent supports were evaluated for this mode
    /// \[rad/s\] (`None` if no support depends on frequency outside an exact model).
    pub support_frequency: Option<f64>,
    /// Complex mode shape in global DOF order (5 per node, constrained DOFs zero), scaled so
    /// that its largest lateral translation is 1 (real).
    pub shape: Vec<Complex64>,
}

/// Stability of the system at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stability {
    /// Largest real part of all eigenvalues computed \[1/s\]: positive means unstable.
    pub max_real_part: f64,
    /// True if no eigenvalue grows faster than the numerical resolution:
    /// Re λ ≤ [`STABILITY_MARGIN`]·max(|λ|, 1 s⁻¹) for all. Undamped (neutral) modes and
    /// rigid-body zeros count as stable; [`Stability::max_real_part`] tells them apart.
    pub stable: bool,
    /// Index into [`ModalSolution::modes`] of the mode with the smallest damping ratio.
    pub least_damped: Option<usize>,
}

/// Result of a modal analysis at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalSolution {
    /// Spin speed Ω \[rad/s\].
    pub speed: f64,
    /// Oscillatory modes, sorted by damped frequency.
    pub modes: Vec<Mode>,
    /// Real eigenvalues \[1/s\], sorted from the least to the most negative.
    pub overdamped: Vec<f64>,
    /// Stability summary.
    pub stability: Stability,
}

/// Damped, gyroscopic modal analysis of a rotor.
///
/// ```
/// # use rotordyn::*;
/// # let steel = Material::paper_steel();
/// let rotor = RotorBuilder::new()
///     .shaft(ShaftSegment::solid(1.0, 0.05, &steel).with_elements(10))
///     .disk(5, Disk::new(20.0, 0.1, 0.2))
///     .support(0, LinearBearing::isotropic(1e7, 1e3)?)
///     .support(10, LinearBearing::isotropic(1e7, 1e3)?)
///     .build()?;
/// let sol = Modal::new(&rotor).speed(500.0).modes(4).solve()?;
/// assert_eq!(sol.modes[0].whirl, Whirl::Backward);
/// assert!(sol.stability.stable);
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Modal<'a> {
    rotor: &'a Rotor,
    speed: f64,
    modes: usize,
    policy: SupportPolicy,
    start_frequency: f64,
    tolerance: f64,
    max_iterations: usize,
    damping: Option<&'a GlobalMatrix>,
    solver: EigenSolver,
}

impl<'a> Modal<'a> {
    /// Ω = 0, the 12 lowest modes, [`SupportPolicy::Exact`].
    pub fn new(rotor: &'a Rotor) -> Self {
        Self {
            rotor,
            speed: 0.0,
            modes: 12,
            policy: SupportPolicy::default(),
            start_frequency: 100.0,
            tolerance: 1e-8,
            max_iterations: 100,
            damping: None,
            solver: EigenSolver::Dense,
        }
    }

    /// Spin speed Ω \[rad/s\] about +z (negative: about −z).
    pub fn speed(mut self, omega: f64) -> Self {
        self.speed = omega;
        self
    }

    /// Number of lowest oscillatory modes to report (`usize::MAX`: all).
    pub fn modes(mut self, n: usize) -> Self {
        self.modes = n;
        self
    }

    /// How frequency-dependent supports are evaluated.
    pub fn policy(mut self, policy: SupportPolicy) -> Self {
        self.policy = policy;
        self
    }

    /// Frequency \[rad/s\] at which frequency-dependent supports are evaluated first when the
    /// mode-frequency iteration starts at Ω = 0 (default 100 rad/s).
    pub fn start_frequency(mut self, omega: f64) -> Self {
        self.start_frequency = omega;
        self
    }

    /// Relative tolerance and iteration limit of the mode-frequency iteration (default 1e-8,
    /// 100).
    pub fn iteration(mut self, tolerance: f64, max_iterations: usize) -> Self {
        self.tolerance = tolerance;
        self.max_iterations = max_iterations;
        self
    }

    /// An extra global damping matrix C of Eq. 17 (e.g. Rayleigh damping), 5 DOFs per node.
    pub fn damping(mut self, c: &'a GlobalMatrix) -> Self {
        self.damping = Some(c);
        self
    }

    /// The eigensolver (default [`EigenSolver::Dense`]).
    pub fn solver(mut self, solver: EigenSolver) -> Self {
        self.solver = solver;
        self
    }

    /// Prepares the structural matrices once, for solves at many speeds.
    ///
    /// # Errors
    /// Invalid settings, or a mass matrix that is not positive definite.
    pub fn prepare(&self) -> Result<PreparedModal<'a>> {
        finite("modal analysis: speed", self.speed)?;
        positive("modal analysis: start_frequency", self.start_frequency)?;
        positive("modal analysis: tolerance", self.tolerance)?;
        if self.modes == 0 || self.max_iterations == 0 {
            return Err(Error::InvalidParameter {
                field: "modal analysis: modes and max_iterations".into(),
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        let backend = match self.solver {
            EigenSolver::Dense => {
                Backend::Dense(Box::new(LateralSystem::new(self.rotor, self.damping)?))
            }
            EigenSolver::ShiftInvert => Backend::ShiftInvert(Box::new(SparseLateralSystem::new(
                self.rotor,
                self.damping,
            )?)),
        };
        Ok(PreparedModal {
            rotor: self.rotor,
            free: self.rotor.free_lateral_dofs(),
            backend,
            config: self.clone(),
        })
    }

    /// Solves the modal problem at the configured speed.
    ///
    /// # Errors
    /// As [`Modal::prepare`]; support errors at the evaluation frequency (e.g. a magnetic
    /// bearing at ω = 0 under [`SupportPolicy::RunningSpeed`]); [`Error::NotConverged`] if a
    /// mode-frequency iteration does not converge; [`Error::Numerical`] if the eigensolver
    /// fails.
    pub fn solve(&self) -> Result<ModalSolution> {
        self.prepare()?.solve_at(self.speed)
    }
}

/// A modal analysis with its structural matrices prepared; solve it at any speed.
#[derive(Debug)]
pub struct PreparedModal<'a> {
    rotor: &'a Rotor,
    free: DofSelection,
    backend: Backend,
    config: Modal<'a>,
}

/// The eigensolver behind a prepared analysis.
#[derive(Debug)]
enum Backend {
    Dense(Box<LateralSystem>),
    ShiftInvert(Box<SparseLateralSystem>),
}

/// Raw eigenpairs of one evaluation: eigenvalues and the displacement part of the
/// eigenvectors (free DOFs, one column per eigenvalue).
struct Eigenpairs {
    values: Vec<Complex64>,
    vectors: Mat<Complex64>,
}

impl PreparedModal<'_> {
    /// Solves at spin `speed` \[rad/s\].
    ///
    /// # Errors
    /// As [`Modal::solve`].
    pub fn solve_at(&self, speed: f64) -> Result<ModalSolution> {
        finite("modal analysis: speed", speed)?;
        let cfg = &self.config;
        let exact = cfg.policy == SupportPolicy::Exact;
        let dynamic = |s: &SupportAt| exact && s.support.dynamics().is_some();
        let matched = |s: &SupportAt| {
            cfg.policy != SupportPolicy::RunningSpeed
                && s.support.is_frequency_dependent()
                && !dynamic(s)
        };
        let iterate = self.rotor.supports().iter().any(matched);
        let start = if speed != 0.0 || cfg.policy == SupportPolicy::RunningSpeed {
            speed.abs()
        } else {
            cfg.start_frequency
        };
        let evaluate = |omega: f64| {
            move |s: &SupportAt| {
                if dynamic(s) {
                    SupportEvaluation::Dynamic
                } else if matched(s) {
                    SupportEvaluation::At(omega)
                } else {
                    SupportEvaluation::At(speed.abs())
                }
            }
        };
        let base = self.eigenpairs(
            speed,
            &support_terms(self.rotor, &self.free, evaluate(start))?,
        )?;
        let any_frequency_dependent = self
            .rotor
            .supports()
            .iter()
            .any(|s| s.support.is_frequency_dependent() && !dynamic(s));
        let base_frequency = any_frequency_dependent.then_some(start);
        let (mut modes, overdamped) = self.classify(speed, &base, base_frequency);
        modes.truncate(cfg.modes);
        if iterate {
            modes = modes
                .iter()
                .map(|m| self.match_mode_frequency(speed, m, &evaluate))
                .collect::<Result<Vec<_>>>()?;
            modes.sort_by(|a, b| a.damped_frequency.total_cmp(&b.damped_frequency));
        }
        let all: Vec<Complex64> = if iterate {
            let real = overdamped.iter().map(|&r| Complex64::new(r, 0.0));
            modes.iter().map(|m| m.eigenvalue).chain(real).collect()
        } else {
            base.values.clone()
        };
        let max_real_part = all.iter().map(|v| v.re).fold(f64::NEG_INFINITY, f64::max);
        let stable = all
            .iter()
            .all(|v| v.re <= STABILITY_MARGIN * v.norm().max(1.0));
        let least_damped = modes
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.damping_ratio.total_cmp(&b.1.damping_ratio))
            .map(|(i, _)| i);
        Ok(ModalSolution {
            speed,
            modes,
            overdamped,
            stability: Stability {
                max_real_part,
                stable,
                least_damped,
            },
        })
    }

    /// Finds the support frequency ω with Im λ(ω) = ω for one mode, following the mode by its
    /// shape (MAC): a fixed-point step, then secant steps on g(ω) = Im λ(ω) − ω (safeguarded
    /// to change ω by at most a factor of two per step).
    fn match_mode_frequency<F, E>(&self, speed: f64, start: &Mode, evaluate: &F) -> Result<Mode>
    where
        F: Fn(f64) -> E,
        E: Fn(&SupportAt) -> SupportEvaluation,
    {
        let cfg = &self.config;
        let follow = |omega: f64, previous: &Mode| -> Result<Mode> {
            let pairs = self.eigenpairs(
                speed,
                &support_terms(self.rotor, &self.free, evaluate(omega))?,
            )?;
            let (modes, _) = self.classify(speed, &pairs, Some(omega));
            modes
                .into_iter()
                .max_by(|a, b| {
                    mac(&a.shape, &previous.shape).total_cmp(&mac(&b.shape, &previous.shape))
                })
                .ok_or(Error::NotConverged {
                    what: "mode-frequency iteration (no oscillatory mode left)".into(),
                    iterations: 0,
                    change: f64::INFINITY,
                })
        };
        let mut previous: Option<(f64, f64)> = None; // (ω, g) of the last step
        let mut omega = start.damped_frequency;
        let mut current = start.clone();
        let mut change = f64::INFINITY;
        for _ in 0..cfg.max_iterations {
            current = follow(omega, &current)?;
            let g = current.damped_frequency - omega;
            change = g.abs() / omega.max(1.0);
            if change <= cfg.tolerance {
                return Ok(current);
            }
            let fixed_point = current.damped_frequency;
            let next = match previous {
                Some((w0, g0)) if g != g0 => omega - g * (omega - w0) / (g - g0),
                _ => fixed_point,
            };
            previous = Some((omega, g));
            omega = if next.is_finite() && next > 0.0 {
                next.clamp(omega / 2.0, 2.0 * omega)
            } else {
                fixed_point.clamp(omega / 2.0, 2.0 * omega)
            };
        }
        Err(Error::NotConverged {
            what: format!(
                "mode-frequency iteration of the mode near {:.4e} rad/s",
                start.damped_frequency
            ),
            iterations: cfg.max_iterations,
            change,
        })
    }

    fn eigenpairs(&self, speed: f64, terms: &SupportTerms) -> Result<Eigenpairs> {
        let system = match &self.backend {
            Backend::Dense(system) => system,
            Backend::ShiftInvert(sparse) => {
                let count = self.config.modes.saturating_mul(2).saturating_add(8);
                let (values, vectors) = sparse.lowest(speed, terms, count)?;
                return Ok(Eigenpairs { values, vectors });
            }
        };
        let (a, scale) = system.scaled_state_matrix(speed, terms);
        let n = self.free.len();
        // Axisymmetric rotors: the complex problem of half the size (axisymmetric.rs).
        if let Some((pairing, h)) =
            Pairing::new(&self.free, terms).and_then(|p| p.reduce(&a).map(|h| (p, h)))
        {
            let eig = h.eigen().map_err(|e| Error::Numerical {
                what: "complex state-space eigenproblem",
                reason: format!("{e:?}"),
            })?;
            let values: Vec<Complex64> = eig.S().column_vector().iter().copied().collect();
            let (values, mut vectors) = pairing.expand(&values, &eig.U().to_owned(), n);
            for j in 0..vectors.ncols() {
                for (i, d) in scale.iter().enumerate().take(n) {
                    vectors[(i, j)] *= d;
                }
            }
            return Ok(Eigenpairs { values, vectors });
        }
        let eig = a.eigen().map_err(|e| Error::Numerical {
            what: "state-space eigenproblem",
            reason: format!("{e:?}"),
        })?;
        let s = eig.S().column_vector();
        let values: Vec<Complex64> = s.iter().copied().collect();
        let u = eig.U();
        let vectors = Mat::from_fn(n, values.len(), |i, j| u[(i, j)] * scale[i]);
        Ok(Eigenpairs { values, vectors })
    }

    /// Splits eigenpairs into oscillatory modes (sorted by damped frequency) and real roots.
    fn classify(
        &self,
        speed: f64,
        pairs: &Eigenpairs,
        support_frequency: Option<f64>,
    ) -> (Vec<Mode>, Vec<f64>) {
        let rotor = self.rotor;
        let mass = PlaneMass::new(rotor);
        let mut modes = Vec::new();
        let mut overdamped = Vec::new();
        for (k, &lambda) in pairs.values.iter().enumerate() {
            if lambda.im.abs() <= REAL_ROOT_TOLERANCE * lambda.norm().max(f64::MIN_POSITIVE) {
                overdamped.push(lambda.re);
                continue;
            }
            if lambda.im < 0.0 {
                continue;
            }
            let local: Vec<Complex64> = (0..self.free.len())
                .map(|i| pairs.vectors[(i, k)])
                .collect();
            let shape = normalized_shape(&self.free.expand_vector(&local, rotor.n_dofs()));
            let (re, im) = (lambda.re, lambda.im);
            let (whirl, whirl_ratio, node_whirl_ratios) = mass.whirl(&shape, speed);
            modes.push(Mode {
                eigenvalue: lambda,
                damped_frequency: im,
                natural_frequency: lambda.norm(),
                damping_ratio: -re / lambda.norm(),
                log_dec: -2.0 * std::f64::consts::PI * re / im,
                whirl,
                whirl_ratio,
                node_whirl_ratios,
                support_frequency,
                shape,
            });
        }
        modes.sort_by(|a, b| a.damped_frequency.total_cmp(&b.damped_frequency));
        overdamped.sort_by(|a, b| b.total_cmp(a));
        (modes, overdamped)
    }
}

/// Scales a shape so that its largest lateral translation is 1.
fn normalized_shape(shape: &[Complex64]) -> Vec<Complex64> {
    let pivot = shape
        .chunks(DOF_PER_NODE)
        .flat_map(|node| [node[0], node[1]])
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .filter(|p| p.norm() > 0.0)
        .unwrap_or(Complex64::new(1.0, 0.0));
    shape.iter().map(|v| v / pivot).collect()
}

/// The translational mass of one bending plane, for the whirl ratio (module docs): per shaft
/// element the plane block `(w_a, ψ_a, w_b, ψ_b)` of ρA∫NᵀN dz, per node the masses of disks and
/// point masses.
struct PlaneMass {
    elements: Vec<[[f64; 4]; 4]>,
    nodes: Vec<f64>,
}

/// The x–z plane coordinates `(x, θy)` of a node within an element's ten DOFs.
const PLANE: [usize; 2] = [Dof::X as usize, Dof::ThetaY as usize];

impl PlaneMass {
    fn new(rotor: &Rotor) -> Self {
        let elements = rotor
            .elements()
            .iter()
            .map(|e| {
                let m = e.translational_mass_matrix();
                let dof = |i: usize| (i / 2) * DOF_PER_NODE + PLANE[i % 2];
                std::array::from_fn(|i| std::array::from_fn(|j| m[(dof(i), dof(j))]))
            })
            .collect();
        let mut nodes = vec![0.0; rotor.n_nodes()];
        for d in rotor.disks() {
            nodes[d.node] += d.item.mass;
        }
        for p in rotor.point_masses() {
            nodes[p.node] += p.item.mass;
        }
        Self { elements, nodes }
    }

    /// Whirl label, weighted ratio W and per-node ratios r_i of `shape`, relative to the spin.
    fn whirl(&self, shape: &[Complex64], speed: f64) -> (Whirl, f64, Vec<f64>) {
        let spin = if speed < 0.0 { -1.0 } else { 1.0 };
        // Plane coordinates of each node: u = (x, θy), v = (y, −θx).
        let plane = |node: &[Complex64]| {
            (
                [node[Dof::X as usize], node[Dof::ThetaY as usize]],
                [node[Dof::Y as usize], -node[Dof::ThetaX as usize]],
            )
        };
        let nodes: Vec<_> = shape.chunks(DOF_PER_NODE).map(plane).collect();
        // Im(Vᴴ M U) = vrᵀ M ui − viᵀ M ur and Uᴴ M U + Vᴴ M V, in real arithmetic.
        let (mut cross, mut energy) = (0.0, 0.0);
        let dot = |a: &[f64; 4], b: &[f64; 4]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        for (e, m) in self.elements.iter().enumerate() {
            let (Some(a), Some(b)) = (nodes.get(e), nodes.get(e + 1)) else {
                continue;
            };
            let part = |f: fn(&Complex64) -> f64, w: [Complex64; 2], z: [Complex64; 2]| {
                [f(&w[0]), f(&w[1]), f(&z[0]), f(&z[1])]
            };
            let (ur, ui) = (part(|c| c.re, a.0, b.0), part(|c| c.im, a.0, b.0));
            let (vr, vi) = (part(|c| c.re, a.1, b.1), part(|c| c.im, a.1, b.1));
            let times = |x: &[f64; 4]| m.map(|row| dot(&row, x));
            let (mur, mui) = (times(&ur), times(&ui));
            cross += dot(&vr, &mui) - dot(&vi, &mur);
            energy +=
                dot(&ur, &mur) + dot(&ui, &mui) + dot(&vr, &times(&vr)) + dot(&vi, &times(&vi));
        }
        for ((u, v), &m) in nodes.iter().zip(&self.nodes) {
            cross += m * (v[0].conj() * u[0]).im;
            energy += m * (u[0].norm_sqr() + v[0].norm_sqr());
        }
        // |W| ≤ 1 by Cauchy–Schwarz; the clamp removes rounding beyond it.
        let ratio = if energy > 0.0 {
            (spin * 2.0 * cross / energy).clamp(-1.0, 1.0)
        } else {
            0.0
        };
        let node_ratios = nodes
            .iter()
            .map(|(u, v)| {
                let size = u[0].norm_sqr() + v[0].norm_sqr();
                if size > 0.0 {
                    (spin * 2.0 * (u[0] * v[0].conj()).im / size).clamp(-1.0, 1.0)
                } else {
                    0.0
                }
            })
            .collect();
        let whirl = if ratio > WHIRL_RATIO_TOLERANCE {
            Whirl::Forward
        } else if ratio < -WHIRL_RATIO_TOLERANCE {
            Whirl::Backward
        } else {
            Whirl::Mixed
        };
        (whirl, ratio, node_ratios)
    }
}

/// Modal assurance criterion |aᴴ b|² / ((aᴴ a)(bᴴ b)) of two complex shapes.
pub fn mac(a: &[Complex64], b: &[Complex64]) -> f64 {
    let dot: Complex64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    let na: f64 = a.iter().map(|x| x.norm_sqr()).sum();
    let nb: f64 = b.iter().map(|x| x.norm_sqr()).sum();
    if na == 0.0 || nb == 0.0 {
        0.0
    } else {
        dot.norm_sqr() / (na * nb)
    }
}
