//! The rotor model: DOF map, builder, the validated [`Rotor`] and the assembly of its global
//! matrices.

mod assembly;
mod builder;
pub mod dof;
mod rotor;

pub use assembly::GlobalMatrix;
pub use builder::{Location, RotorBuilder, STANDARD_GRAVITY, ShaftSegment};
pub use dof::{DOF_PER_NODE, Dof, DofSelection};
pub use rotor::{Attached, Rotor, SupportAt};
