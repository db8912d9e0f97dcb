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
//! **Eigensolvers** ([`EigenSolver`]). Both work on the shift-inverted first-order pencil of
//! Eq. 17, `T = (Â − σE)⁻¹E` (eigenvalues 1/(λ − σ), `partial.rs`), applied through sparse
//! factors and never through M⁻¹. The dense solver forms `T`, balances it over all states
//! (Parlett–Reinsch, as LAPACK's `gebal`) and takes every eigenvalue, each accurate relative to
//! itself even on badly scaled models (cond(M) ~ 1e11) and fine meshes; the shift-invert solver
//! finds the eigenvalues nearest zero by an Arnoldi iteration. Exact support dynamics enter
//! both. [`EigenSolver::Auto`], the default, takes the dense solver up to [`AUTO_DENSE_LIMIT`]
//! states and the shift-invert one above.
//!
//! **Trust.** Every eigenpair carries its backward error ([`Mode::residual`]), measured on
//! Eq. 17 itself from the sparse matrices (not from the scaled or inverted operator the solver
//! used): `η = ‖Q(λ)φ‖ / ((|λ|²‖M‖ + |λ|‖D‖ + ‖K‖)‖φ‖)`. The stability verdict says whether
//! it covers every eigenvalue ([`Stability::complete`]) and whether the eigenpair that decides
//! it has a backward error below [`RESIDUAL_TOLERANCE`] ([`Stability::reliable`]).
//!
//! **Heavily damped pairs** (ζ above [`Modal::max_damping_ratio`], default
//! [`DEFAULT_MAX_DAMPING_RATIO`]) are listed apart ([`ModalSolution::heavily_damped`]): they are
//! no resonances and do not take the slots of the lowest modes.
//!
//! **Which modes.** [`Modal::modes`]`(n)` reports the `n` oscillatory modes of lowest
//! natural frequency |λ| (with ζ within the limit), listed by damped frequency: the
//! eigenvalues nearest zero, which the shift-invert solver computes first, so that both solvers
//! report the same modes. For lightly damped modes |λ| ≈ ω_d; a well-damped pair with a low
//! ω_d but a high |λ| (ζ = 0.96 at ω_d = 4770 rad/s, |λ| = 16 600 rad/s) ranks by its |λ|.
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

use super::system::{
    FreeMatrices, SupportEvaluation, SupportTerms, check_memory, dense_memory, support_terms,
};
use crate::error::{Error, Result, positive};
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

/// Backward error ([`Mode::residual`]) above which an eigenpair is not trusted: the stability
/// verdict is then flagged ([`Stability::reliable`] false). Well-posed models give 1e-13 or
/// less with either solver.
pub const RESIDUAL_TOLERANCE: f64 = 1e-8;

/// Default of [`Modal::max_damping_ratio`]: pairs with ζ > 0.99 have no resonance peak
/// (there is none above ζ = 1/√2) and decay within a sixth of a period; they are listed in
/// [`ModalSolution::heavily_damped`] instead of [`ModalSolution::modes`].
pub const DEFAULT_MAX_DAMPING_RATIO: f64 = 0.99;

/// Least MAC between a continued mode and its previous shape for a Campbell continuation to be
/// trusted ([`Campbell::continuation`](super::Campbell::continuation)).
pub const CONTINUATION_MAC: f64 = 0.9;

/// State-space dimension (2 × free lateral DOFs + support states) up to which
/// [`EigenSolver::Auto`] takes the dense solver. Measured (benches/modal.rs, `crossover`, on
/// shafts with two disks): the dense solve of every eigenvalue and the shift-invert solve of
/// the 12 lowest modes take the same time at about 150 states (≈ 5 ms); at 200 the dense one
/// costs about 1.5 × as much and still gives the complete stability verdict, so the limit
/// keeps models of the paper rotor's size (148 states with the exact AMB loop) dense.
pub const AUTO_DENSE_LIMIT: usize = 200;

/// Default memory limit of a modal analysis \[bytes\] (4 GiB): a dense solve or an Arnoldi
/// basis that would need more is refused with [`Error::TooLarge`] before anything is allocated.
pub const DEFAULT_MEMORY_LIMIT: f64 = 4.0 * 1024.0 * 1024.0 * 1024.0;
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
    /// [`EigenSolver::Dense`] up to [`AUTO_DENSE_LIMIT`] states (or whenever
    /// [`Modal::all_modes`] asks for every mode), [`EigenSolver::ShiftInvert`] above. The
    /// default.
    #[default]
    Auto,
    /// Dense eigendecomposition of the whole balanced state matrix: every eigenvalue, so the
    /// stability verdict is complete. Memory and time grow as the square and the cube of the
    /// size.
    Dense,
    /// Arnoldi on the shift-inverted operator with sparse factors (any support policy, exact
    /// support dynamics included): only the eigenvalues nearest zero, at least `2 × modes + 8`
    /// of them, for large models. The stability verdict covers the computed eigenvalues only
    /// ([`Stability::complete`] is false). Asked for at least as many eigenvalues as the system
    /// has, it leaves the job to the dense solver (within the memory limit), whose answer is
    /// complete ([`ModalSolution::solver`] says so).
    ShiftInvert,
}

impl EigenSolver {
    /// `"auto"`, `"dense"` or `"shift-invert"`.
    pub fn name(self) -> &'static str {
        match self {
            EigenSolver::Auto => "auto",
            EigenSolver::Dense => "dense",
            EigenSolver::ShiftInvert => "shift-invert",
        }
    }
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
    /// Backward error of the eigenpair on Eq. 17 (module docs) \[-\]: about 1e-15 … 1e-12 for
    /// an accurate pair; above [`RESIDUAL_TOLERANCE`] the pair is not to be trusted.
    pub residual: f64,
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
    /// rigid-body zeros count as stable; [`Stability::max_real_part`] tells them apart. Read it
    /// together with [`Stability::complete`] and [`Stability::reliable`].
    pub stable: bool,
    /// Index into [`ModalSolution::modes`] of the mode with the smallest damping ratio.
    pub least_damped: Option<usize>,
    /// True if every eigenvalue of the system was computed (dense solver); false if only the
    /// lowest were (shift-invert solver, or the mode-frequency iteration, which follows the
    /// reported modes only): an unstable mode above them would not be seen.
    pub complete: bool,
    /// Backward error ([`Mode::residual`]) of the eigenpair that decides the verdict, the one
    /// with the largest Re λ − [`STABILITY_MARGIN`]·max(|λ|, 1).
    pub residual: f64,
    /// True if that backward error is at most [`RESIDUAL_TOLERANCE`]. A verdict that is not
    /// reliable must not be read as stable or unstable: solve again with the other
    /// [`EigenSolver`], or check the model's scaling.
    pub reliable: bool,
}

/// Result of a modal analysis at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalSolution {
    /// Spin speed Ω \[rad/s\].
    pub speed: f64,
    /// The requested number of oscillatory modes of lowest natural frequency |λ| with
    /// ζ ≤ [`Modal::max_damping_ratio`], sorted by damped frequency.
    pub modes: Vec<Mode>,
    /// Oscillatory pairs with ζ above [`Modal::max_damping_ratio`] found among the computed
    /// eigenvalues, up to the natural frequency of the last reported mode, sorted by damped
    /// frequency.
    pub heavily_damped: Vec<Mode>,
    /// Real eigenvalues \[1/s\], sorted from the least to the most negative.
    pub overdamped: Vec<f64>,
    /// The eigensolver that was used ([`EigenSolver::Auto`] resolved).
    pub solver: EigenSolver,
    /// Stability summary.
    pub stability: Stability,
}

impl ModalSolution {
    /// Every number of the solution (the contract of [`crate::limits`]: all finite).
    fn numbers(&self) -> impl Iterator<Item = f64> + '_ {
        let mode = |m: &'_ Mode| {
            let complex = |c: &Complex64| [c.re, c.im];
            complex(&m.eigenvalue)
                .into_iter()
                .chain([
                    m.damped_frequency,
                    m.natural_frequency,
                    m.damping_ratio,
                    m.log_dec,
                    m.whirl_ratio,
                    m.residual,
                ])
                .chain(m.support_frequency)
                .chain(m.node_whirl_ratios.iter().copied())
                .chain(m.shape.iter().flat_map(complex))
                .collect::<Vec<f64>>()
        };
        let s = &self.stability;
        [self.speed, s.max_real_part, s.residual]
            .into_iter()
            .chain(self.overdamped.iter().copied())
            .chain(self.modes.iter().chain(&self.heavily_damped).flat_map(mode))
    }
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
/// assert!(sol.stability.stable && sol.stability.complete && sol.stability.reliable);
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Modal<'a> {
    rotor: &'a Rotor,
    speed: f64,
    /// Number of modes; `usize::MAX` for all.
    modes: usize,
    policy: SupportPolicy,
    start_frequency: f64,
    tolerance: f64,
    max_iterations: usize,
    damping: Option<&'a GlobalMatrix>,
    solver: EigenSolver,
    max_damping_ratio: f64,
    memory_limit: f64,
}

impl<'a> Modal<'a> {
    /// Ω = 0, the 12 lowest modes, [`SupportPolicy::Exact`], [`EigenSolver::Auto`].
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
            solver: EigenSolver::default(),
            max_damping_ratio: DEFAULT_MAX_DAMPING_RATIO,
            memory_limit: DEFAULT_MEMORY_LIMIT,
        }
    }

    /// Spin speed Ω \[rad/s\] about +z (negative: about −z).
    pub fn speed(mut self, omega: f64) -> Self {
        self.speed = omega;
        self
    }

    /// Number of oscillatory modes of lowest natural frequency |λ| to report (default 12;
    /// module docs, *Which modes*).
    pub fn modes(mut self, n: usize) -> Self {
        self.modes = n;
        self
    }

    /// Report every oscillatory mode: needs the dense solver ([`EigenSolver::Auto`] takes it
    /// whatever the size, within the memory limit).
    pub fn all_modes(mut self) -> Self {
        self.modes = usize::MAX;
        self
    }

    /// Pairs with a damping ratio above `zeta` (default [`DEFAULT_MAX_DAMPING_RATIO`]) go to
    /// [`ModalSolution::heavily_damped`] instead of [`ModalSolution::modes`]; `1` keeps all.
    pub fn max_damping_ratio(mut self, zeta: f64) -> Self {
        self.max_damping_ratio = zeta;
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
    /// 100; at most [`MAX_ITERATIONS`](crate::limits::MAX_ITERATIONS)).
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

    /// The eigensolver (default [`EigenSolver::Auto`]).
    pub fn solver(mut self, solver: EigenSolver) -> Self {
        self.solver = solver;
        self
    }

    /// Memory the analysis may use \[bytes\] (default [`DEFAULT_MEMORY_LIMIT`]); beyond it the
    /// solve fails with [`Error::TooLarge`] before allocating.
    pub fn memory_limit(mut self, bytes: f64) -> Self {
        self.memory_limit = bytes;
        self
    }

    /// The number of modes asked for (`usize::MAX` for all).
    pub(super) fn mode_count(&self) -> usize {
        self.modes
    }

    /// Number of internal support states the analysis couples (exact policy).
    fn support_states(&self) -> usize {
        if self.policy != SupportPolicy::Exact {
            return 0;
        }
        self.rotor
            .supports()
            .iter()
            .filter_map(|s| s.support.dynamics())
            .map(|axes| axes.iter().map(|a| a.a.nrows()).sum::<usize>())
            .sum()
    }

    /// The solver [`EigenSolver::Auto`] resolves to for this rotor and settings.
    pub fn resolved_solver(&self) -> EigenSolver {
        match self.solver {
            EigenSolver::Auto => {
                let dim = 2 * self.rotor.free_lateral_dofs().len() + self.support_states();
                if self.modes == usize::MAX || dim <= AUTO_DENSE_LIMIT {
                    EigenSolver::Dense
                } else {
                    EigenSolver::ShiftInvert
                }
            }
            other => other,
        }
    }

    /// Prepares the structural matrices once, for solves at many speeds.
    ///
    /// # Errors
    /// Invalid settings (among them more than
    /// [`MAX_ITERATIONS`](crate::limits::MAX_ITERATIONS) iterations), [`Error::TooLarge`] for
    /// a dense solve beyond the memory limit, or a mass matrix that is not positive definite.
    pub fn prepare(&self) -> Result<PreparedModal<'a>> {
        crate::limits::SPEED.check_magnitude("modal analysis: speed", self.speed)?;
        positive("modal analysis: start_frequency", self.start_frequency)?;
        positive("modal analysis: tolerance", self.tolerance)?;
        crate::limits::check_iterations("modal analysis: max_iterations", self.max_iterations)?;
        positive("modal analysis: memory_limit", self.memory_limit)?;
        if !(self.max_damping_ratio > 0.0 && self.max_damping_ratio <= 1.0) {
            return Err(Error::InvalidParameter {
                field: "modal analysis: max_damping_ratio".into(),
                value: self.max_damping_ratio,
                reason: "must be in (0, 1]",
            });
        }
        if self.modes == 0 || self.max_iterations == 0 {
            return Err(Error::InvalidParameter {
                field: "modal analysis: modes and max_iterations".into(),
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        let matrices = FreeMatrices::new(self.rotor, self.damping)?;
        let solver = self.resolved_solver();
        if solver == EigenSolver::Dense {
            check_memory(
                "dense modal solver",
                matrices.n(),
                dense_memory(matrices.n(), self.support_states()),
                self.memory_limit,
                "use EigenSolver::Auto or ShiftInvert for the lowest modes",
            )?;
        }
        Ok(PreparedModal {
            rotor: self.rotor,
            free: self.rotor.free_lateral_dofs(),
            matrices,
            plane_mass: PlaneMass::new(self.rotor),
            solver,
            config: self.clone(),
        })
    }

    /// Solves the modal problem at the configured speed.
    ///
    /// # Errors
    /// As [`Modal::prepare`]; support errors at the evaluation frequency (e.g. a magnetic
    /// bearing at ω = 0 under [`SupportPolicy::RunningSpeed`]); [`Error::NotConverged`] if a
    /// mode-frequency iteration does not converge; [`Error::Numerical`] if the eigensolver
    /// fails; [`Error::Singular`] if the shift-invert solver's matrix is singular at both
    /// shifts.
    pub fn solve(&self) -> Result<ModalSolution> {
        self.prepare()?.solve_at(self.speed)
    }
}

/// A modal analysis with its structural matrices prepared; solve it at any speed.
#[derive(Debug)]
pub struct PreparedModal<'a> {
    rotor: &'a Rotor,
    free: DofSelection,
    matrices: FreeMatrices,
    /// Translational mass of the whirl measure.
    plane_mass: PlaneMass,
    /// [`EigenSolver::Dense`] or [`EigenSolver::ShiftInvert`].
    solver: EigenSolver,
    config: Modal<'a>,
}

/// Raw eigenpairs of one evaluation: eigenvalues and the displacement part of the
/// eigenvectors (free DOFs, one column per eigenvalue), with the support terms they solve.
struct Eigenpairs {
    values: Vec<Complex64>,
    vectors: Mat<Complex64>,
    /// Backward error of each pair.
    residuals: Vec<f64>,
    /// Whether `values` are all eigenvalues of the system.
    complete: bool,
    /// The solver that computed them.
    solver: EigenSolver,
}

/// An oscillatory eigenvalue (Im λ > 0, standing for its pair) before its mode is formed.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    /// Column of the pair in [`Eigenpairs::vectors`].
    index: usize,
    eigenvalue: Complex64,
    residual: f64,
}

impl Candidate {
    fn damping_ratio(&self) -> f64 {
        -self.eigenvalue.re / self.eigenvalue.norm()
    }
}

/// A real eigenvalue and its backward error.
#[derive(Debug, Clone, Copy)]
struct RealRoot {
    value: f64,
    residual: f64,
}

/// The modes of one evaluation of the supports ([`PreparedModal::modes_of`]).
struct Evaluation {
    modes: Vec<Mode>,
    heavily_damped: Vec<Mode>,
    roots: Vec<RealRoot>,
    /// Whether every eigenvalue was computed.
    complete: bool,
    /// The solver that computed the eigenvalues.
    solver: EigenSolver,
    verdict: Verdict,
}

/// The stability verdict over a set of eigenvalues (each mode stands for its pair).
#[derive(Debug, Clone, Copy)]
struct Verdict {
    max_real_part: f64,
    stable: bool,
    /// Backward error of the deciding eigenpair, the one with the largest
    /// Re λ − [`STABILITY_MARGIN`]·max(|λ|, 1).
    residual: f64,
}

impl Verdict {
    /// The verdict over oscillatory eigenvalues with their backward errors and real roots.
    fn of(pairs: impl IntoIterator<Item = (Complex64, f64)>, roots: &[RealRoot]) -> Self {
        let excess = |v: Complex64| v.re - STABILITY_MARGIN * v.norm().max(1.0);
        let all = pairs.into_iter().chain(
            roots
                .iter()
                .map(|r| (Complex64::new(r.value, 0.0), r.residual)),
        );
        let mut verdict = Verdict {
            max_real_part: f64::NEG_INFINITY,
            stable: true,
            residual: 0.0,
        };
        let mut worst = f64::NEG_INFINITY;
        for (v, r) in all {
            verdict.max_real_part = verdict.max_real_part.max(v.re);
            if excess(v) > worst {
                worst = excess(v);
                verdict.residual = r;
            }
        }
        verdict.stable = worst <= 0.0;
        verdict
    }
}

impl<'a> PreparedModal<'a> {
    /// The configured speed Ω \[rad/s\].
    pub(super) fn speed(&self) -> f64 {
        self.config.speed
    }

    /// The rotor.
    pub(super) fn rotor(&self) -> &'a Rotor {
        self.rotor
    }

    /// The free lateral DOFs.
    pub(super) fn free(&self) -> &DofSelection {
        &self.free
    }

    /// The structural matrices on the free DOFs.
    pub(super) fn matrices(&self) -> &FreeMatrices {
        &self.matrices
    }

    /// The support terms a computed `mode` solves: exact dynamics where the policy couples
    /// them, every other support at the mode's support frequency (or the speed).
    pub(super) fn terms_of(&self, mode: &Mode) -> Result<SupportTerms> {
        let exact = self.config.policy == SupportPolicy::Exact;
        let omega = mode.support_frequency.unwrap_or(self.config.speed.abs());
        support_terms(self.rotor, &self.free, |s| {
            if exact && s.support.dynamics().is_some() {
                SupportEvaluation::Dynamic
            } else {
                SupportEvaluation::At(omega)
            }
        })
    }
}

impl PreparedModal<'_> {
    /// The eigensolver in use ([`EigenSolver::Auto`] resolved).
    pub fn solver(&self) -> EigenSolver {
        self.solver
    }

    /// Solves at spin `speed` \[rad/s\].
    ///
    /// # Errors
    /// As [`Modal::solve`].
    pub fn solve_at(&self, speed: f64) -> Result<ModalSolution> {
        crate::limits::SPEED.check_magnitude("modal analysis: speed", speed)?;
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
        let any_frequency_dependent = self
            .rotor
            .supports()
            .iter()
            .any(|s| s.support.is_frequency_dependent() && !dynamic(s));
        let base_frequency = any_frequency_dependent.then_some(start);
        let terms = support_terms(self.rotor, &self.free, evaluate(start))?;
        let Evaluation {
            mut modes,
            mut heavily_damped,
            roots,
            complete,
            solver,
            mut verdict,
        } = self.modes_of(speed, &terms, base_frequency, cfg.modes)?;
        if iterate {
            // Each mode at its own support frequency: the verdict covers these modes.
            modes = modes
                .iter()
                .map(|m| self.match_mode_frequency(speed, m, &evaluate))
                .collect::<Result<Vec<_>>>()?;
            let (kept, damped): (Vec<Mode>, Vec<Mode>) = modes
                .into_iter()
                .partition(|m| m.damping_ratio <= cfg.max_damping_ratio);
            modes = kept;
            heavily_damped.extend(damped);
            modes.sort_by(|a, b| a.damped_frequency.total_cmp(&b.damped_frequency));
            heavily_damped.sort_by(|a, b| a.damped_frequency.total_cmp(&b.damped_frequency));
            verdict = Verdict::of(
                modes
                    .iter()
                    .chain(&heavily_damped)
                    .map(|m| (m.eigenvalue, m.residual)),
                &roots,
            );
        }
        let least_damped = least_damped(&modes);
        let solution = ModalSolution {
            speed,
            modes,
            heavily_damped,
            overdamped: roots.iter().map(|r| r.value).collect(),
            solver,
            stability: Stability {
                max_real_part: verdict.max_real_part,
                stable: verdict.stable,
                least_damped,
                complete: complete && !iterate,
                residual: verdict.residual,
                reliable: verdict.residual <= RESIDUAL_TOLERANCE,
            },
        };
        crate::error::finite_results("modal analysis", solution.numbers())?;
        Ok(solution)
    }

    /// The modes of `previous` continued to spin `speed` (a neighbouring speed): each pair
    /// (nearly equal ones together) by inverse iteration on the pencil at the new speed,
    /// shifted to its previous eigenvalue and started from its previous shape
    /// ([`FreeMatrices::refine_cluster`]), instead of a full eigensolution. `None` where that
    /// cannot be trusted, for a full solve instead: supports evaluated at each mode's own
    /// frequency (the mode-frequency iteration), an iteration that fails, a continued pair
    /// whose shape has changed (MAC below [`CONTINUATION_MAC`]), whose backward error exceeds
    /// [`RESIDUAL_TOLERANCE`], that is no longer oscillatory, or two pairs that converge to
    /// one eigenvalue. The stability verdict covers the continued pairs only
    /// (`complete = false`; no real roots).
    pub(super) fn continue_from(
        &self,
        speed: f64,
        previous: &ModalSolution,
    ) -> Result<Option<ModalSolution>> {
        crate::limits::SPEED.check_magnitude("modal analysis: speed", speed)?;
        let cfg = &self.config;
        let exact = cfg.policy == SupportPolicy::Exact;
        let frequency_matched = self.rotor.supports().iter().any(|s| {
            s.support.is_frequency_dependent()
                && !(exact && s.support.dynamics().is_some())
                && cfg.policy != SupportPolicy::RunningSpeed
        });
        if frequency_matched || speed == 0.0 {
            return Ok(None);
        }
        let terms = support_terms(self.rotor, &self.free, |s| {
            if exact && s.support.dynamics().is_some() {
                SupportEvaluation::Dynamic
            } else {
                SupportEvaluation::At(speed.abs())
            }
        })?;
        let (k, d) = self.matrices.pencil_matrices(speed, &terms)?;
        let before: Vec<&Mode> = previous
            .modes
            .iter()
            .chain(&previous.heavily_damped)
            .collect();
        let mut done = vec![false; before.len()];
        let mut pairs: Vec<Option<(Complex64, Vec<Complex64>)>> = vec![None; before.len()];
        for j in 0..before.len() {
            if done[j] {
                continue;
            }
            let lambda = before[j].eigenvalue;
            let cluster: Vec<usize> = (j..before.len())
                .filter(|&i| {
                    !done[i] && (before[i].eigenvalue - lambda).norm() <= 1e-6 * lambda.norm()
                })
                .collect();
            let start: Vec<(Complex64, Vec<Complex64>)> = cluster
                .iter()
                .map(|&i| {
                    (
                        before[i].eigenvalue,
                        self.free.restrict_vector(&before[i].shape),
                    )
                })
                .collect();
            let Some(refined) = self.matrices.refine_cluster(&terms, &k, &d, &start) else {
                return Ok(None);
            };
            for (&i, pair) in cluster.iter().zip(refined) {
                done[i] = true;
                pairs[i] = Some(pair);
            }
        }
        let n = self.free.len();
        let (values, shapes): (Vec<Complex64>, Vec<Vec<Complex64>>) =
            pairs.into_iter().flatten().unzip();
        let residuals: Vec<f64> = values
            .iter()
            .zip(&shapes)
            .map(|(&l, q)| self.matrices.residual(speed, &terms, l, q))
            .collect();
        let distinct = values.iter().enumerate().all(|(a, x)| {
            values[a + 1..]
                .iter()
                .all(|y| (x - y).norm() > 1e-8 * x.norm())
        });
        let trusted = values.len() == before.len()
            && distinct
            && residuals.iter().all(|&r| r <= RESIDUAL_TOLERANCE)
            && values.iter().all(|l| l.im > REAL_ROOT_TOLERANCE * l.norm());
        if !trusted {
            return Ok(None);
        }
        let system = Eigenpairs {
            vectors: Mat::from_fn(n, shapes.len(), |i, j| shapes[j][i]),
            values,
            residuals,
            complete: false,
            solver: previous.solver,
        };
        let (candidates, _) = Self::classify(&system);
        let mut modes = Vec::with_capacity(candidates.len());
        for c in &candidates {
            let mode = self.mode(speed, &system, c, None);
            let prior = before[c.index];
            if mac(&mode.shape, &prior.shape) < CONTINUATION_MAC {
                return Ok(None);
            }
            modes.push(mode);
        }
        let verdict = Verdict::of(modes.iter().map(|m| (m.eigenvalue, m.residual)), &[]);
        let (modes, heavily_damped): (Vec<Mode>, Vec<Mode>) = modes
            .into_iter()
            .partition(|m| m.damping_ratio <= cfg.max_damping_ratio);
        let least_damped = least_damped(&modes);
        let solution = ModalSolution {
            speed,
            modes,
            heavily_damped,
            overdamped: Vec::new(),
            solver: previous.solver,
            stability: Stability {
                max_real_part: verdict.max_real_part,
                stable: verdict.stable,
                least_damped,
                complete: false,
                residual: verdict.residual,
                reliable: verdict.residual <= RESIDUAL_TOLERANCE,
            },
        };
        crate::error::finite_results("modal analysis", solution.numbers())?;
        Ok(Some(solution))
    }

    /// The `wanted` lowest modes with ζ ≤ the limit, the heavily damped pairs and the real
    /// roots at one evaluation of the supports, whether every eigenvalue was computed, and the
    /// stability verdict over all computed eigenvalues. The shift-invert solver asks for more
    /// eigenvalues until enough modes pass the filter.
    fn modes_of(
        &self,
        speed: f64,
        terms: &SupportTerms,
        support_frequency: Option<f64>,
        wanted: usize,
    ) -> Result<Evaluation> {
        let mut count = wanted.saturating_mul(2).saturating_add(8);
        loop {
            let pairs = self.eigenpairs(speed, terms, count)?;
            let (candidates, roots) = Self::classify(&pairs);
            let verdict = Verdict::of(
                candidates.iter().map(|c| (c.eigenvalue, c.residual)),
                &roots,
            );
            let (mut kept, mut damped): (Vec<Candidate>, Vec<Candidate>) = candidates
                .into_iter()
                .partition(|c| c.damping_ratio() <= self.config.max_damping_ratio);
            let enough = kept.len() >= wanted || pairs.complete || pairs.values.len() < count;
            if enough {
                if kept.len() >= wanted {
                    // The lowest by natural frequency |λ|: the eigenvalues nearest zero, which
                    // is what the shift-invert solver computes first, so that both solvers
                    // report the same modes. Heavily damped pairs above the last reported mode
                    // are of no interest.
                    kept.sort_by(|a, b| a.eigenvalue.norm().total_cmp(&b.eigenvalue.norm()));
                    let last = kept[wanted - 1].eigenvalue.norm();
                    kept.truncate(wanted);
                    kept.sort_by(|a, b| a.eigenvalue.im.total_cmp(&b.eigenvalue.im));
                    damped.retain(|c| c.eigenvalue.norm() <= last);
                }
                // Shapes and whirl only for the modes reported.
                let modes_of = |list: Vec<Candidate>| -> Vec<Mode> {
                    list.iter()
                        .map(|c| self.mode(speed, &pairs, c, support_frequency))
                        .collect()
                };
                return Ok(Evaluation {
                    modes: modes_of(kept),
                    heavily_damped: modes_of(damped),
                    roots,
                    complete: pairs.complete,
                    solver: pairs.solver,
                    verdict,
                });
            }
            count = count.saturating_mul(2);
        }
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
            let terms = support_terms(self.rotor, &self.free, evaluate(omega))?;
            let count = cfg.modes.saturating_mul(2).saturating_add(8);
            let pairs = self.eigenpairs(speed, &terms, count)?;
            let (candidates, _) = Self::classify(&pairs);
            candidates
                .iter()
                .map(|c| self.mode(speed, &pairs, c, Some(omega)))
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

    /// Eigenpairs at one evaluation: all of them (dense), or the `count` nearest zero
    /// (shift-invert).
    fn eigenpairs(&self, speed: f64, terms: &SupportTerms, count: usize) -> Result<Eigenpairs> {
        let matrices = &self.matrices;
        let dim = 2 * matrices.n() + terms.n_states();
        // Asked for every eigenvalue, the shift-invert solver would build a Krylov basis of the
        // whole space, whose far end it resolves poorly: the dense solver does that job, if it
        // fits in memory.
        let all_wanted = count >= dim
            && dense_memory(matrices.n(), terms.n_states()) <= self.config.memory_limit;
        if self.solver == EigenSolver::Dense || all_wanted {
            let system = matrices.all_eigenpairs(speed, terms)?;
            check_eigenvalues(&system.values)?;
            return Ok(Eigenpairs {
                values: system.values,
                vectors: system.shapes,
                residuals: system.residuals,
                complete: true,
                solver: EigenSolver::Dense,
            });
        }
        let system = matrices.lowest(speed, terms, count, self.config.memory_limit)?;
        check_eigenvalues(&system.values)?;
        let complete = system.values.len() == dim;
        Ok(Eigenpairs {
            values: system.values,
            vectors: system.shapes,
            residuals: system.residuals,
            complete,
            solver: EigenSolver::ShiftInvert,
        })
    }

    /// Splits eigenpairs into oscillatory candidates (one per conjugate pair, sorted by damped
    /// frequency) and real roots, each with its backward error.
    fn classify(pairs: &Eigenpairs) -> (Vec<Candidate>, Vec<RealRoot>) {
        let mut candidates = Vec::new();
        let mut roots = Vec::new();
        for (index, (&lambda, &residual)) in pairs.values.iter().zip(&pairs.residuals).enumerate() {
            let real =
                lambda.im.abs() <= REAL_ROOT_TOLERANCE * lambda.norm().max(f64::MIN_POSITIVE);
            if real {
                roots.push(RealRoot {
                    value: lambda.re,
                    residual,
                });
            } else if lambda.im > 0.0 {
                candidates.push(Candidate {
                    index,
                    eigenvalue: lambda,
                    residual,
                });
            }
        }
        candidates.sort_by(|a, b| a.eigenvalue.im.total_cmp(&b.eigenvalue.im));
        roots.sort_by(|a, b| b.value.total_cmp(&a.value));
        (candidates, roots)
    }

    /// The mode of one candidate: its shape (normalized), whirl and derived quantities.
    fn mode(
        &self,
        speed: f64,
        pairs: &Eigenpairs,
        candidate: &Candidate,
        support_frequency: Option<f64>,
    ) -> Mode {
        let local: Vec<Complex64> = (0..self.free.len())
            .map(|i| pairs.vectors[(i, candidate.index)])
            .collect();
        let shape = normalized_shape(&self.free.expand_vector(&local, self.rotor.n_dofs()));
        let lambda = candidate.eigenvalue;
        let (re, im) = (lambda.re, lambda.im);
        let (whirl, whirl_ratio, node_whirl_ratios) = self.plane_mass.whirl(&shape, speed);
        Mode {
            eigenvalue: lambda,
            damped_frequency: im,
            natural_frequency: lambda.norm(),
            damping_ratio: candidate.damping_ratio(),
            log_dec: -2.0 * std::f64::consts::PI * re / im,
            whirl,
            whirl_ratio,
            node_whirl_ratios,
            support_frequency,
            residual: candidate.residual,
            shape,
        }
    }
}

/// The index of the mode with the smallest damping ratio.
fn least_damped(modes: &[Mode]) -> Option<usize> {
    modes
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.damping_ratio.total_cmp(&b.1.damping_ratio))
        .map(|(i, _)| i)
}

/// [`Error::Numerical`] unless every eigenvalue is finite (an eigenvalue of the shift-inverted
/// operator that is 0 to working precision is an infinite λ: a model out of range).
fn check_eigenvalues(values: &[Complex64]) -> Result<()> {
    crate::error::finite_results(
        "modal eigenvalues",
        values.iter().flat_map(|v| [v.re, v.im]),
    )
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
#[derive(Debug)]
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shape_without_lateral_translation_stays_finite() {
        // A mode of the support states only (φ = 0 on the rotor), or one of pure rotations:
        // no pivot, so the shape is returned unscaled instead of divided by zero.
        let mut shape = vec![Complex64::new(0.0, 0.0); 2 * DOF_PER_NODE];
        assert_eq!(normalized_shape(&shape), shape);
        shape[Dof::ThetaX as usize] = Complex64::new(0.5, -0.25);
        assert_eq!(normalized_shape(&shape), shape);
        // with a translation, the largest becomes exactly 1
        shape[DOF_PER_NODE + Dof::Y as usize] = Complex64::new(0.0, 2.0);
        let normalized = normalized_shape(&shape);
        assert_eq!(
            normalized[DOF_PER_NODE + Dof::Y as usize],
            Complex64::new(1.0, 0.0)
        );
        assert_eq!(
            normalized[Dof::ThetaX as usize],
            Complex64::new(-0.125, -0.25)
        );
    }

    /// A step of the continuation is taken (not refused) on a smooth sweep, its modes are the
    /// full solve's, and it is refused where the modes change too much (or at rest, always
    /// solved in full).
    #[test]
    fn continuation_steps_give_the_full_solves_modes() {
        let rotor = crate::paper::rotor(3.0).unwrap();
        let prepared = Modal::new(&rotor).modes(8).prepare().unwrap();
        let before = prepared.solve_at(800.0).unwrap();
        let continued = prepared
            .continue_from(840.0, &before)
            .unwrap()
            .expect("continued");
        let full = prepared.solve_at(840.0).unwrap();
        assert!(!continued.stability.complete && full.stability.complete);
        for mode in &continued.modes {
            let nearest = full
                .modes
                .iter()
                .chain(&full.heavily_damped)
                .map(|m| (m.eigenvalue - mode.eigenvalue).norm() / mode.eigenvalue.norm())
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-9, "{} off by {nearest:e}", mode.eigenvalue);
            assert!(mode.residual <= RESIDUAL_TOLERANCE);
        }
        let steel = crate::Material::paper_steel();
        let plain = crate::RotorBuilder::new()
            .shaft(crate::ShaftSegment::solid(0.6, 0.04, &steel).with_elements(6))
            .support(0, crate::LinearBearing::isotropic(1e7, 100.0).unwrap())
            .support(6, crate::LinearBearing::isotropic(1e7, 100.0).unwrap())
            .build()
            .unwrap();
        let prepared = Modal::new(&plain).modes(4).prepare().unwrap();
        let rest = prepared.solve_at(0.0).unwrap();
        assert!(prepared.continue_from(0.0, &rest).unwrap().is_none());
        // A jump from rest to 2e5 rad/s: gyroscopic stiffening has changed the modes past
        // recognition, and the continuation says so.
        assert!(prepared.continue_from(50.0, &rest).unwrap().is_some());
        assert!(prepared.continue_from(2e5, &rest).unwrap().is_none());
    }
}
