//! The one exception of the package, `rotordyn.RotordynError`, and the conversion of the
//! crate's [`rotordyn::Error`] into it.
//!
//! `RotordynError` subclasses `ValueError` (as `numpy.linalg.LinAlgError` does): most failures
//! are bad input (a model file, a parameter out of range, a node beyond the model), and the
//! rest (a singular system, an iteration that does not converge, a diverging time integration)
//! are the analysis' verdict on that input. Its `str()` is the crate's message verbatim; its
//! attributes say more:
//!
//! - `kind`: the crate's error variant in snake case (`"model_file"`, `"study_file"`,
//!   `"invalid_parameter"`,
//!   `"node_out_of_range"`, `"singular"`, `"diverged"`, `"io"`, …), or `"argument"` for an
//!   argument the bindings reject themselves (an unknown `policy` name);
//! - `line`, `column`: for `"model_file"` and `"study_file"` (and `"data_file"`, line only) the
//!   1-based place of the offending text, else `None`;
//! - `detail`: for `"model_file"` and `"study_file"` the message after the place (starting with
//!   the key path, `shaft[0].length: …`), else the whole message.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pyo3::create_exception!(
    rotordyn,
    RotordynError,
    PyValueError,
    "An error of rotordyn: its message is the Rust crate's, verbatim. Attributes: `kind` (the \
     crate's error variant in snake case, or \"argument\"), `line` and `column` (the place in a \
     model file, else None) and `detail` (the message without the place)."
);

/// A [`rotordyn::Error`] on its way to Python: `?` turns it into a [`RotordynError`].
#[derive(Debug)]
pub(crate) struct Failure(rotordyn::Error);

impl From<rotordyn::Error> for Failure {
    fn from(e: rotordyn::Error) -> Self {
        Failure(e)
    }
}

impl From<Failure> for PyErr {
    fn from(Failure(e): Failure) -> PyErr {
        use rotordyn::Error as E;
        let (line, column, detail) = match &e {
            E::ModelFile {
                line,
                column,
                message,
            } => (Some(*line), Some(*column), message.clone()),
            E::StudyFile {
                line,
                column,
                message,
                ..
            } => (Some(*line), Some(*column), message.clone()),
            E::DataFile { line, .. } => (Some(*line), None, e.to_string()),
            _ => (None, None, e.to_string()),
        };
        exception(kind(&e), &e.to_string(), line, column, &detail)
    }
}

/// A [`RotordynError`] of kind `"argument"`: an argument the bindings reject before the crate
/// sees it.
pub(crate) fn argument(message: impl Into<String>) -> PyErr {
    let message = message.into();
    exception("argument", &message, None, None, &message)
}

/// A [`RotordynError`] with `message` and its attributes.
fn exception(
    kind: &str,
    message: &str,
    line: Option<usize>,
    column: Option<usize>,
    detail: &str,
) -> PyErr {
    let error = RotordynError::new_err(message.to_owned());
    Python::attach(|py| {
        let value = error.value(py);
        let set = || -> PyResult<()> {
            value.setattr("kind", kind)?;
            value.setattr("line", line)?;
            value.setattr("column", column)?;
            value.setattr("detail", detail)
        };
        match set() {
            Ok(()) => error,
            // Setting an attribute of a fresh exception fails only without memory: report that.
            Err(e) => e,
        }
    })
}

/// The variant of `e` in snake case.
fn kind(e: &rotordyn::Error) -> &'static str {
    use rotordyn::Error as E;
    match e {
        E::InvalidParameter { .. } => "invalid_parameter",
        E::InnerDiameterTooLarge { .. } => "inner_diameter_too_large",
        E::InvalidTable { .. } => "invalid_table",
        E::NodeOutOfRange { .. } => "node_out_of_range",
        E::NotANode { .. } => "not_a_node",
        E::DuplicateConstraint { .. } => "duplicate_constraint",
        E::SizeMismatch { .. } => "size_mismatch",
        E::EmptyModel => "empty_model",
        E::Singular { .. } => "singular",
        E::NotConverged { .. } => "not_converged",
        E::Numerical { .. } => "numerical",
        E::TooLarge { .. } => "too_large",
        E::ModelFile { .. } => "model_file",
        E::StudyFile { .. } => "study_file",
        E::Diverged { .. } => "diverged",
        E::DataFile { .. } => "data_file",
        E::Io { .. } => "io",
        // The enum is non-exhaustive: a variant added later.
        _ => "other",
    }
}
