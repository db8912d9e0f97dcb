//! The crate's one error type.
//!
//! Every fallible operation in rotordyn returns [`Result<T>`](crate::Result), whose error is
//! [`Error`]. Variants are structured: they carry the offending field, its value and the reason,
//! so callers can match on them and users can read them.

use thiserror::Error as ThisError;

/// Errors of rotordyn. The enum is `#[non_exhaustive]`: later analyses add variants.
#[derive(Debug, Clone, PartialEq, ThisError)]
#[non_exhaustive]
pub enum Error {
    /// A scalar input is non-finite or outside its admissible range (for a physical parameter,
    /// its plausible range in [`limits`](crate::limits)). The message writes the value in
    /// [`Compact`] form (`1e-300`, not three hundred digits).
    #[error("invalid {field} = {}: {reason}", Compact(*.value))]
    InvalidParameter {
        /// Which input, e.g. `"shaft section 2: outer_diameter"`.
        field: String,
        /// The value given.
        value: f64,
        /// Why it is rejected, e.g. `"must be finite and > 0"`.
        reason: &'static str,
    },
    /// A hollow section whose bore is not smaller than its outer diameter.
    #[error(
        "{field}: inner diameter {} m must be smaller than outer diameter {} m",
        Compact(*.inner),
        Compact(*.outer)
    )]
    InnerDiameterTooLarge {
        /// Which section.
        field: String,
        /// Inner diameter \[m\].
        inner: f64,
        /// Outer diameter \[m\].
        outer: f64,
    },
    /// A tabulated input (temperature or frequency table) is malformed.
    #[error("invalid table {field}: {reason}")]
    InvalidTable {
        /// Which table.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A node index beyond the model's nodes.
    #[error("{what}: node {node} is out of range (the model has {n_nodes} nodes, 0..{n_nodes})")]
    NodeOutOfRange {
        /// What referred to the node.
        what: String,
        /// The index given.
        node: usize,
        /// Number of nodes of the model.
        n_nodes: usize,
    },
    /// An axial position that does not coincide with a node.
    #[error(
        "{what}: z = {} m is not a node (nearest node {nearest} at z = {} m)",
        Compact(*.position),
        Compact(*.nearest_position)
    )]
    NotANode {
        /// What was placed there.
        what: String,
        /// The position given \[m\].
        position: f64,
        /// Index of the nearest node.
        nearest: usize,
        /// Position of the nearest node \[m\].
        nearest_position: f64,
    },
    /// The same degree of freedom is constrained twice.
    #[error("degree of freedom {dof} of node {node} is constrained twice")]
    DuplicateConstraint {
        /// Node index.
        node: usize,
        /// Name of the DOF (`"x"`, `"y"`, `"z"`, `"theta_x"`, `"theta_y"`).
        dof: &'static str,
    },
    /// Two things that must agree in size do not: a load built for another rotor, a vector of
    /// the wrong length.
    #[error("size mismatch in {what}: {found} given, {expected} expected")]
    SizeMismatch {
        /// What is counted, e.g. `"harmonic response: DOFs of the unbalance load's rotor"`.
        what: String,
        /// The size expected: the model's (or the other operand's).
        expected: usize,
        /// The size given.
        found: usize,
    },
    /// A model without any shaft element.
    #[error("the model has no shaft section")]
    EmptyModel,
    /// A linear system that cannot be solved, e.g. a rotor without enough supports.
    #[error("{what} is singular (estimated condition number {condition:.3e}); {hint}")]
    Singular {
        /// Which system.
        what: &'static str,
        /// Estimated 1-norm condition number of the (diagonally scaled) matrix.
        condition: f64,
        /// What usually causes it.
        hint: &'static str,
    },
    /// An iteration did not converge.
    #[error(
        "{what} did not converge in {iterations} iterations (last relative change {change:.3e})"
    )]
    NotConverged {
        /// Which iteration.
        what: String,
        /// Iterations done.
        iterations: usize,
        /// Relative change of the last iteration.
        change: f64,
    },
    /// A numerical kernel failed.
    #[error("numerical failure in {what}: {reason}")]
    Numerical {
        /// Which computation.
        what: &'static str,
        /// The underlying reason.
        reason: String,
    },
    /// An analysis that would need more memory than its limit: refused before allocating.
    #[error(
        "{what}: a problem of {size} unknowns would need {:.3e} bytes, more than the limit of \
         {:.3e} bytes; {hint}", .bytes, .limit
    )]
    TooLarge {
        /// Which computation.
        what: &'static str,
        /// Number of unknowns (free DOFs) of the problem.
        size: usize,
        /// Estimated memory \[bytes\].
        bytes: f64,
        /// The limit it exceeds \[bytes\].
        limit: f64,
        /// What to do instead.
        hint: &'static str,
    },
    /// A model file (TOML, feature `serde`) that is not a valid model: a syntax error, an
    /// unknown key, a value of the wrong type, or a value the model rejects.
    #[error("model file line {line}, column {column}: {message}")]
    ModelFile {
        /// Line of the offending text, from 1; 0 only if the error has no place in a text
        /// (a model that cannot be written as TOML).
        line: usize,
        /// Column of the offending text, from 1, in characters; 0 as for `line`.
        column: usize,
        /// What is wrong, naming the entry, e.g. `"shaft[2]: invalid shaft segment 2: length
        /// = -0.1: must be finite and > 0"` (entry indices from 0).
        message: String,
    },
    /// A study file (TOML, feature `study`) that is not a valid study: a syntax error, an
    /// unknown key, a value of the wrong type, or a parameter or output the study rejects.
    #[error("{path} line {line}, column {column}: {message}")]
    StudyFile {
        /// The file's path as given (`"study file"` for text without a file).
        path: String,
        /// Line of the offending entry, from 1.
        line: usize,
        /// Column of the offending entry, from 1, in characters.
        column: usize,
        /// What is wrong, naming the entry (`parameter[1]: …`).
        message: String,
    },
    /// A time integration that diverged: a non-finite value or growth past the bound.
    #[error(
        "time integration diverged at t = {} s (step {step}): DOF {dof} reached {value:e}",
        Compact(*.time)
    )]
    Diverged {
        /// Time reached \[s\].
        time: f64,
        /// Step reached (0: the initial state).
        step: usize,
        /// The first offending DOF.
        dof: usize,
        /// Its value.
        value: f64,
    },
    /// A data file (CSV) with a missing column or a value that is not a finite number.
    #[error("{path}: line {line}: {message}")]
    DataFile {
        /// The path as given.
        path: String,
        /// Line of the offending record, from 1 (the header is line 1); 0 for the whole file.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A file that cannot be read, or (figures, feature `plot`) written.
    #[error("{}", io_display(.path, .message))]
    Io {
        /// The path as given.
        path: String,
        /// The operating system's error message; prefixed `write: ` when writing failed
        /// (then the error reads `cannot write {path}: …` instead of `cannot read {path}: …`).
        message: String,
    },
}

/// The text of [`Error::Io`]: reading unless the message says `write: `.
fn io_display(path: &str, message: &str) -> String {
    match message.strip_prefix("write: ") {
        Some(reason) => format!("cannot write {path}: {reason}"),
        None => format!("cannot read {path}: {message}"),
    }
}

/// A number as error messages show it: as Rust writes it (`0.3`, `-5`, `200.0000001`) when
/// that is short, 1e-4 ≤ |v| < 1e6 (and 0, NaN, ±inf), else in exponent form (`2e11`,
/// `1e300`, `-1.7e308`, `1e-300`): never hundreds of digits.
///
/// ```
/// use rotordyn::error::Compact;
/// assert_eq!(Compact(1e300).to_string(), "1e300");
/// assert_eq!(Compact(7850.0).to_string(), "7850");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compact(pub f64);

impl std::fmt::Display for Compact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&v.abs()) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// `message` with every number written with more than 20 digits (a huge or tiny `f64` that a
/// message wrote as Rust's `{}` does: 1e300 with 301 digits) written as [`Compact`] instead.
///
/// ```
/// use rotordyn::error::compact_numbers;
/// let huge = format!("poisson_ratio = {}", 1e300);
/// assert_eq!(compact_numbers(&huge), "poisson_ratio = 1e300");
/// assert_eq!(compact_numbers("node 12 at 0.25 m"), "node 12 at 0.25 m");
/// ```
pub fn compact_numbers(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        out.push_str(&rest[..start]);
        let number = &rest[start..];
        let len = number
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(number.len());
        let (number, after) = number.split_at(len);
        let digits = number.chars().filter(char::is_ascii_digit).count();
        match number.parse::<f64>() {
            Ok(v) if digits > 20 => out.push_str(&Compact(v).to_string()),
            _ => out.push_str(number),
        }
        rest = after;
    }
    out.push_str(rest);
    out
}

/// Result alias with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: impl Into<String>, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            field: field.into(),
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// Checks that `value` is finite and non-negative.
pub(crate) fn non_negative(field: impl Into<String>, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            field: field.into(),
            value,
            reason: "must be finite and >= 0",
        })
    }
}

/// Checks that every number of a result is finite (the crate's contract: a result holds finite
/// numbers or the call is an error): [`Error::Numerical`] naming `what` and the first offending
/// entry (its index in `values`) otherwise.
pub(crate) fn finite_results(
    what: &'static str,
    values: impl IntoIterator<Item = f64>,
) -> Result<()> {
    match values.into_iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((i, v)) => Err(Error::Numerical {
            what,
            reason: format!(
                "result entry {i} is {v}: the model or its loads are out of floating-point range"
            ),
        }),
        None => Ok(()),
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: impl Into<String>, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            field: field.into(),
            value,
            reason: "must be finite",
        })
    }
}

/// Reads the UTF-8 text file at `path` (a model, study or matrix file).
///
/// # Errors
/// [`Error::Io`] naming the path if the file cannot be read or is not UTF-8.
pub fn read_text(path: &std::path::Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_written_in_compact_form() {
        for (v, text) in [
            (0.1, "0.1"),
            (-0.1, "-0.1"),
            (7850.0, "7850"),
            (1e9, "1e9"),
            (1e-300, "1e-300"),
            (2.5e-7, "2.5e-7"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(Compact(v).to_string(), text);
        }
        let e = positive("shaft segment 2: length", -0.1).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid shaft segment 2: length = -0.1: must be finite and > 0"
        );
    }

    #[test]
    fn non_finite_results_are_numerical_errors() {
        assert_eq!(finite_results("x", [1.0, 2.0]), Ok(()));
        let Err(Error::Numerical { what, reason }) = finite_results("x", [1.0, f64::INFINITY])
        else {
            panic!("accepted");
        };
        assert_eq!(what, "x");
        assert!(reason.contains("entry 1 is inf"), "{reason}");
    }
}
