//! Analyses over a [`Rotor`](crate::Rotor): small structs configured by setters, solved by
//! `solve()`, returning plain-data results.

pub mod statics;

pub use statics::{ConstraintReaction, NodalLoad, StaticSolution, StaticSupportModel, Statics};
