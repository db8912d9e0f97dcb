//! Load vectors of Eq. 17 as separate components: gravity
//! ([`Rotor::gravity_load`](crate::Rotor::gravity_load)), disk unbalance (Eq. 13) and thermal
//! bending moments (Eqs. 14–16 with errata E9–E11).
//!
//! Loads are global vectors in the DOF numbering of [`dof`](crate::model::dof): forces \[N\] on
//! translations, moments \[N·m\] on rotations. Harmonic loads are given by complex amplitudes
//! `F` with `f(t) = Re(F e^{jΩt})`.

mod thermal;
mod unbalance;

pub use thermal::{ThermalFrame, ThermalLoad, ThermalLoadModel, ThermalMoment};
pub use unbalance::{Unbalance, UnbalanceLoad};
