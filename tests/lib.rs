//! The test suite, one binary (fewer link steps on small machines).

mod amb;
mod amb_rotor;
mod builder;
mod common;
mod elements;
mod modal;
mod properties;
mod statics;
