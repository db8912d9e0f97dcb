//! Where things are in a model file: key paths, their line and column in the text, and the
//! errors that carry them.

use crate::error::Error;
use std::borrow::Cow;
use std::fmt;
use std::ops::Range;
use toml::de::{DeTable, DeValue};

/// One step of a [`KeyPath`].
#[derive(Debug, Clone, PartialEq)]
enum Step {
    /// A key of a table.
    Key(Cow<'static, str>),
    /// An entry of an array, from 0.
    Index(usize),
}

/// The place of a value in the file, e.g. `shaft[2].length` (array indices from 0).
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct KeyPath(Vec<Step>);

impl KeyPath {
    /// The top level of the file.
    pub(super) fn root() -> Self {
        Self::default()
    }

    /// The value of `key` in the table at this path.
    pub(super) fn key(&self, key: impl Into<Cow<'static, str>>) -> Self {
        let mut steps = self.0.clone();
        steps.push(Step::Key(key.into()));
        Self(steps)
    }

    /// Entry `index` of the array at this path.
    pub(super) fn index(&self, index: usize) -> Self {
        let mut steps = self.0.clone();
        steps.push(Step::Index(index));
        Self(steps)
    }

    /// The span of the deepest value along this path that `text` has: the value itself if it
    /// is there, else its nearest enclosing table or array entry (for `[[shaft]]` entries and
    /// `[table]`s, their header). `None` for the top level or if `text` does not parse.
    fn span_in(&self, text: &str) -> Option<Range<usize>> {
        let root = DeValue::Table(DeTable::parse(text).ok()?.into_inner());
        let mut value = &root;
        let mut span = None;
        for step in &self.0 {
            let next = match (step, value) {
                (Step::Key(key), DeValue::Table(table)) => table.get(key.as_ref()),
                (Step::Index(index), DeValue::Array(array)) => array.get(*index),
                _ => None,
            };
            let Some(next) = next else { break };
            span = Some(next.span());
            value = next.get_ref();
        }
        span
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("top level");
        }
        for (i, step) in self.0.iter().enumerate() {
            match step {
                Step::Key(key) if i == 0 => write!(f, "{key}")?,
                Step::Key(key) => write!(f, ".{key}")?,
                Step::Index(index) => write!(f, "[{index}]")?,
            }
        }
        Ok(())
    }
}

/// An error about the value at a [`KeyPath`], before it is given a line and column.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct FileError {
    /// The entry or key named in the message.
    shown: KeyPath,
    /// The value whose position is reported (`shown` or a key inside it).
    target: KeyPath,
    message: String,
}

impl FileError {
    /// `message` about the value at `path`.
    pub(super) fn at(path: KeyPath, message: impl Into<String>) -> Self {
        Self {
            shown: path.clone(),
            target: path,
            message: message.into(),
        }
    }

    /// A crate `error` raised by the entry at `entry`. Its position is that of the key the
    /// error names if the entry has it (model fields and file keys share their names), else
    /// the entry's.
    pub(super) fn from_error(entry: &KeyPath, error: &Error) -> Self {
        Self {
            shown: entry.clone(),
            target: match key_named_by(error) {
                Some(key) => entry.key(key.to_string()),
                None => entry.clone(),
            },
            message: error.to_string(),
        }
    }

    /// Points the error at key `to` instead of key `from` of the same table, for a value the
    /// file spells differently from the model (`half_pole_angle_deg`).
    pub(super) fn retarget(&mut self, from: &str, to: &'static str) {
        if let Some(Step::Key(key)) = self.target.0.last_mut()
            && key == from
        {
            *key = to.into();
        }
    }

    /// The crate error, positioned in `text` (the file the paths refer to).
    pub(super) fn locate(&self, text: &str) -> Error {
        let (line, column) = self
            .target
            .span_in(text)
            .map_or((1, 1), |span| line_column(text, span.start));
        Error::ModelFile {
            line,
            column,
            message: format!("{}: {}", self.shown, self.message),
        }
    }
}

/// A syntax or type error of the toml crate, positioned in `text`.
pub(super) fn parse_error(text: &str, error: &toml::de::Error) -> Error {
    let (line, column) = error
        .span()
        .map_or((1, 1), |span| line_column(text, span.start));
    Error::ModelFile {
        line,
        column,
        message: error.message().to_string(),
    }
}

/// The file key an error of the model is about, from the field it names: the last part of
/// `"shaft segment 2: length"` or `"magnetic bearing: kp"`, `"gravity"` for `"gravity[1]"`.
fn key_named_by(error: &Error) -> Option<&str> {
    match error {
        Error::InvalidParameter { field, .. } => {
            let last = field.rsplit(": ").next().unwrap_or(field);
            Some(last.split('[').next().unwrap_or(last))
        }
        Error::InnerDiameterTooLarge { .. } => Some("inner_diameter"),
        Error::NodeOutOfRange { what, .. } if what.ends_with("sensor") => Some("sensor_node"),
        Error::NodeOutOfRange { .. } => Some("node"),
        Error::NotANode { .. } => Some("position"),
        _ => None,
    }
}

/// 1-based line and column (in characters) of byte `offset` of `text`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (
        before.matches('\n').count() + 1,
        before[line_start..].chars().count() + 1,
    )
}
