//! The test suite, one binary (fewer link steps on small machines).

mod builder;
mod common;
mod elements;
mod properties;
mod statics;
