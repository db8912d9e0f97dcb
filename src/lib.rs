#![doc = include_str!("../README.md")]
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
pub mod integrate;
mod interp;
pub mod limits;
mod linalg;
pub mod load;
pub mod material;
pub mod model;
#[cfg(feature = "serde")]
pub mod model_file;
pub mod paper;
#[cfg(feature = "plot")]
pub mod plot;
pub mod post;
pub mod section;
pub mod support;
pub mod thermal;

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
    Dof, DofSelection, GlobalMatrix, Location, Rotor, RotorBuilder, STANDARD_GRAVITY, ShaftSegment,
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
