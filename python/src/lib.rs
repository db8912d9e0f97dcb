//! `rotordyn._rotordyn`: the Python extension module of rotordyn (PyO3 and numpy), re-exported
//! by the pure-Python package `rotordyn` (python/rotordyn/).
//!
//! A thin layer over the crate: it reads and builds models through [`rotordyn::ModelFile`],
//! runs the crate's analyses with the GIL released, and hands the results to Python as numpy
//! arrays and plain dicts, keyed like the JSON of the command-line runner (docs/cli.md). No
//! physics is computed here. Errors of the crate become `rotordyn.RotordynError` with the
//! crate's message ([`error`]). The layout: [`model`] holds the `Model` class, one module per
//! analysis ([`statics`], [`modal`], [`unbalance`], [`transient`], [`paper`]) turns the crate's
//! results into Python objects, and [`convert`] holds the shared conversions.
//!
//! docs/python.md documents the Python API.

#![warn(missing_docs)]
#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod convert;
mod error;
mod modal;
mod model;
mod paper;
mod statics;
mod study;
mod transient;
mod unbalance;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _rotordyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("RotordynError", m.py().get_type::<error::RotordynError>())?;
    m.add_class::<model::Model>()?;
    m.add_class::<study::Study>()?;
    m.add_function(wrap_pyfunction!(study::study_cases, m)?)?;
    m.add_function(wrap_pyfunction!(paper::run_paper_case, m)?)?;
    Ok(())
}
