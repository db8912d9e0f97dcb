#![doc = include_str!("../README.md")]
//!
//! # Limits and errors
//!
//! **The contract.** Every fallible call returns [`Result`] with the crate's one [`Error`]:
//! bad input is a typed error naming the offending field, never a panic (the library denies
//! `unwrap`, `expect` and `panic!`), never a hang, never an abort, and never a NaN or an
//! infinity in a result. Each analysis checks its results (static displacements and forces,
//! modal eigenvalues and shapes, harmonic amplitudes, time histories, orbit statistics,
//! Campbell data) and returns [`Error::Numerical`] (or [`Error::Diverged`] for a time
//! integration, [`Error::Singular`] for a system it cannot solve) instead of a non-finite
//! number. Three kinds of numbers are exempt, each documented where it occurs: pure formula
//! evaluators that return IEEE values for the arguments given (a transfer function at its pole,
//! [`RayleighDamping::ratio_at`] at ω = 0, an [`Ellipse`](post::Ellipse) of non-finite
//! amplitudes), and the NaN that marks a speed at which a Campbell
//! [`Branch`](analysis::Branch) has no mode.
//!
//! **Plausible ranges.** Physical parameters are checked when the object that holds them is
//! built, against the generous ranges of [`limits`] (many orders of magnitude beyond any
//! machine): a value outside is an [`Error::InvalidParameter`] with the field, the value (in
//! short form, `1e-300`) and the range, e.g. `invalid shaft segment 0: material:
//! youngs_modulus = 1e-300: must lie in the plausible range [1e3, 1e15] Pa`. In SI units:
//!
//! | constant | range | applies to |
//! |---|---|---|
//! | [`limits::DENSITY`] | 1e-6 … 1e6 kg/m³ | material density |
//! | [`limits::YOUNGS_MODULUS`] | 1e3 … 1e15 Pa | Young's modulus, entries of E(T) |
//! | [`limits::SHEAR_MODULUS`] | 1e2 … 1e16 Pa | shear modulus, given or E / (2 (1 + ν)) |
//! | — | −1 < ν < 0.5 | Poisson's ratio |
//! | [`limits::LENGTH`] | 1e-6 … 1e4 m | segment lengths, outer diameters, bores (or 0) |
//! | [`limits::ELEMENT_LENGTH`] | 1e-11 … 1e4 m | one shaft element |
//! | [`limits::MASS`] | 1e-9 … 1e9 kg | disks, point masses |
//! | [`limits::INERTIA`] | 0 or 1e-21 … 1e18 kg·m² | disk inertias |
//! | [`limits::COEFFICIENT`] | 1e-6 … 1e6 | shear coefficient κ, Padé coefficient a (or 0) |
//! | [`limits::BEARING_STIFFNESS`] | 0 or \|k\| in 1e-6 … 1e15 N/m | linear bearings |
//! | [`limits::BEARING_DAMPING`] | 0 or \|c\| in 1e-9 … 1e12 N·s/m | linear bearings |
//! | [`limits::AIR_GAP`] | 1e-7 … 1 m | magnetic bearing δ0 |
//! | [`limits::POLE_AREA`] | 1e-10 … 1e2 m² | magnetic bearing A_b |
//! | [`limits::TURNS`] | 1e-3 … 1e7 | magnetic bearing N |
//! | [`limits::PERMEABILITY`] | 1e-8 … 1 H/m | magnetic bearing μ0 |
//! | [`limits::CURRENT`] | 1e-6 … 1e5 A | bias current |
//! | [`limits::GAIN`] | 1e-12 … 1e12 (SI) | P1, P2, P3; kp, kic, kd (or 0) |
//! | [`limits::TIME_CONSTANT`] | 1e-12 … 1e3 s | b, T0, Ts, a·Ts (or 0) |
//! | [`limits::DAMPING_RATIO`] | 0 or \|ζ\| in 1e-12 … 1e3 | Rayleigh damping ratios |
//! | [`limits::SPEED`] | 0 or \|Ω\| in 1e-9 … 1e8 rad/s | spin speed of every analysis |
//!
//! **Sizes and runs.** A rotor has at most [`limits::MAX_ELEMENTS`] = 100 000 shaft elements
//! (builder and model files alike); an iterative analysis at most [`limits::MAX_ITERATIONS`]
//! iterations; a thermal grid at most [`limits::MAX_THERMAL_CELLS`] cells; a figure at most
//! `plot::MAX_SIZE` pixels a side; a time response at most 1e12 steps. Dense eigensolvers and
//! the Arnoldi basis check their memory against a limit before allocating
//! ([`DEFAULT_MEMORY_LIMIT`](analysis::DEFAULT_MEMORY_LIMIT) = 4 GiB, `memory_limit` setters;
//! [`Error::TooLarge`]); every other analysis works on sparse or banded storage; recorded
//! histories are reserved with `try_reserve`. Every iteration is capped
//! ([`Error::NotConverged`]), and every dense eigendecomposition is guarded: non-finite entries
//! are an error, and the matrix is scaled so that faer's QR algorithm cannot stall in the
//! subnormal range.
//!
//! **Indices** (nodes, DOFs, output selections) are validated at the API boundary: where they
//! enter (the builder, [`UnbalanceLoad::new`], [`Statics::load`], the outputs of
//! [`TimeResponse`] and [`FrequencyResponse`]) they are checked against the rotor
//! ([`Error::NodeOutOfRange`]), and vectors and loads built for a rotor are checked against
//! the rotor they are used with ([`Error::SizeMismatch`], with both sizes). Inside the
//! numerical kernels indices are correct by construction; `clippy::indexing_slicing` is not
//! enabled there.
#![warn(missing_docs)]
// No panics on user-reachable paths (issue 12): bad input is an `Error`, never an unwrap.
// Tests may unwrap; an `#[allow]` in the library needs a comment showing why the failure is
// impossible by construction.
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod analysis;
pub mod damping;
pub mod element;
pub mod error;
pub mod export;
pub mod integrate;
mod interp;
pub mod limits;
pub mod linalg;
pub mod load;
pub mod material;
pub mod model;
#[cfg(feature = "serde")]
pub mod model_file;
pub mod paper;
#[cfg(feature = "plot")]
pub mod plot;
pub mod post;
mod quadrature;
pub mod section;
#[cfg(feature = "study")]
pub mod study;
pub mod support;
pub mod thermal;
pub mod units;

pub use analysis::{
    Campbell, CampbellDiagram, EigenSolver, Excitation, FrequencyResponse, HarmonicResponse, Modal,
    ModalSolution, Mode, NodalLoad, Receptance, StaticSolution, StaticSupportModel, Statics,
    SupportDynamics, SupportPolicy, TimeHistory, TimeResponse, TransientStart, UndampedModal,
    UndampedMode, Whirl,
};
pub use damping::{RayleighBasis, RayleighDamping};
pub use element::{BeamTheory, Disk, ElementEffects, PointMass, ShaftElement};
pub use error::{Error, Result};
pub use integrate::{
    HarmonicLoad, Hook, Load, Newmark, NewmarkState, NoHook, Response, StateHistory, Trapezoidal,
};
pub use load::{
    ThermalFrame, ThermalLoad, ThermalLoadModel, ThermalMoment, Unbalance, UnbalanceLoad,
};
pub use material::{Material, ShearProperty, TemperatureTable};
pub use model::{
    Dof, DofSelection, FrozenSystem, GlobalMatrix, Location, Rotor, RotorBuilder, STANDARD_GRAVITY,
    ShaftSegment,
};
#[cfg(feature = "serde")]
pub use model_file::ModelFile;
/// Complex amplitudes (`num_complex::Complex64`): harmonic loads and responses, receptances.
pub use num_complex::Complex64;
pub use section::CircularSection;
pub use support::{
    AxisDynamics, CoefficientTable, LinearBearing, MagneticBearing, StaticBehaviour, Support,
    SupportCoefficients,
};
