//! Where things are in a model file: key paths, their line and column in the text, and the
//! errors that carry them.

use crate::error::{Compact, Error, compact_numbers};
use crate::model::RIGHT_END;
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

    /// The deepest value along this path that the parsed file `root` has: its span (for
    /// `[[shaft]]` entries and `[table]`s, their header), the value, and whether it is the
    /// value at the whole path. `None` for the top level or a first step `root` lacks.
    fn resolve<'a, 'i>(
        &self,
        root: &'a DeValue<'i>,
    ) -> Option<(Range<usize>, &'a DeValue<'i>, bool)> {
        let mut value = root;
        let mut found = None;
        for (depth, step) in self.0.iter().enumerate() {
            let next = match (step, value) {
                (Step::Key(key), DeValue::Table(table)) => table.get(key.as_ref()),
                (Step::Index(index), DeValue::Array(array)) => array.get(*index),
                _ => None,
            };
            let Some(next) = next else { break };
            value = next.get_ref();
            found = Some((next.span(), value, depth + 1 == self.0.len()));
        }
        found
    }

    /// The number of steps.
    fn depth(&self) -> usize {
        self.0.len()
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("top level");
        }
        for (i, step) in self.0.iter().enumerate() {
            match step {
                Step::Key(key) => {
                    if i > 0 {
                        f.write_str(".")?;
                    }
                    let bare = !key.is_empty()
                        && key
                            .chars()
                            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
                    if bare {
                        f.write_str(key)?;
                    } else {
                        // As TOML quotes it: `""`, `"a b"`.
                        write!(f, "{key:?}")?;
                    }
                }
                Step::Index(index) => write!(f, "[{index}]")?,
            }
        }
        Ok(())
    }
}

/// The whole text as one value, with spans; `None` if it does not parse.
fn parse(text: &str) -> Option<DeValue<'_>> {
    DeTable::parse(text)
        .ok()
        .map(|table| DeValue::Table(table.into_inner()))
}

/// An error about the value at a [`KeyPath`], before it is given a line and column.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct FileError {
    /// The entry or key named in the message when none of `targets` is in the file.
    shown: KeyPath,
    /// The places the error may be about, most specific first (all inside `shown`): the first
    /// the file has is reported, and named in the message.
    targets: Vec<KeyPath>,
    /// Whether an error that finds no key of `targets` (only the entry) is reported at the
    /// entry's first non-finite number, if it has one: for errors of the model, which name
    /// their fields in the model's words.
    to_non_finite: bool,
    message: String,
}

impl FileError {
    /// `message` about the value at `path`.
    pub(super) fn at(path: KeyPath, message: impl Into<String>) -> Self {
        Self {
            shown: path.clone(),
            targets: vec![path],
            to_non_finite: false,
            message: message.into(),
        }
    }

    /// A crate `error` raised by the entry at `entry`. It is about the key the error names if
    /// the entry has it (model fields and file keys share their names), else about the
    /// entry's first non-finite number if it has one, else about the entry.
    pub(super) fn from_error(entry: &KeyPath, error: &Error) -> Self {
        let mut targets: Vec<KeyPath> = keys_named_by(error)
            .into_iter()
            .map(|key| entry.key(key.to_owned()))
            .collect();
        targets.push(entry.clone());
        let mut file_error = Self {
            shown: entry.clone(),
            targets,
            to_non_finite: true,
            message: error.to_string(),
        };
        // A relation of two keys: either may be at fault.
        if let Error::InnerDiameterTooLarge { field, .. } = error {
            let end = if field.ends_with(RIGHT_END) {
                "_right"
            } else {
                ""
            };
            file_error.note(format!(
                "{entry}.inner_diameter{end} and {entry}.outer_diameter{end}"
            ));
        }
        file_error
    }

    /// A crate `error` raised by the entry at `entry` because of its key `key` (found by the
    /// caller).
    pub(super) fn from_error_at(entry: &KeyPath, key: &'static str, error: &Error) -> Self {
        let mut file_error = Self::from_error(entry, error);
        file_error.targets.insert(0, entry.key(key));
        file_error
    }

    /// Points the error at key `to` instead of key `from` of the same table, for a value the
    /// file spells differently from the model (`half_pole_angle_deg`).
    pub(super) fn retarget(&mut self, from: &str, to: &'static str) {
        for target in &mut self.targets {
            if let Some(Step::Key(key)) = target.0.last_mut()
                && key == from
            {
                *key = to.into();
            }
        }
    }

    /// Points the error at `sub` inside key `key` where it points at `key` (the `values` of a
    /// table).
    pub(super) fn refine(&mut self, key: &str, sub: &'static str) {
        let deeper: Vec<(usize, KeyPath)> = self
            .targets
            .iter()
            .enumerate()
            .filter(|(_, t)| matches!(t.0.last(), Some(Step::Key(k)) if k == key))
            .map(|(i, t)| (i, t.key(sub)))
            .collect();
        for (shift, (i, target)) in deeper.into_iter().enumerate() {
            self.targets.insert(i + shift, target);
        }
    }

    /// Adds `note` to the message, in parentheses.
    pub(super) fn note(&mut self, note: String) {
        self.message = format!("{} ({note})", self.message);
    }

    /// The crate error, positioned in `text` (the file the paths refer to), its message
    /// prefixed by the key path of what it is about.
    pub(super) fn locate(&self, text: &str) -> Error {
        let root = parse(text);
        let found = root.as_ref().and_then(|root| {
            self.targets
                .iter()
                .find_map(|target| match target.resolve(root) {
                    Some((span, value, true)) => Some((target.clone(), span, value)),
                    _ => None,
                })
        });
        let (path, span) = match found {
            Some((path, span, value)) => {
                let non_finite = if self.to_non_finite && path.depth() <= self.shown.depth() {
                    first_non_finite(value, &path)
                } else {
                    None
                };
                non_finite.unwrap_or((path, span))
            }
            None => {
                // Not in the text: the deepest place along the first target that is.
                let span = root
                    .as_ref()
                    .zip(self.targets.first())
                    .and_then(|(root, target)| target.resolve(root))
                    .map(|(span, ..)| span);
                (self.shown.clone(), span.unwrap_or(0..0))
            }
        };
        let (line, column) = line_column(text, span.start);
        Error::ModelFile {
            line,
            column,
            message: format!("{path}: {}", compact_numbers(&self.message)),
        }
    }
}

/// The first number in `value` (at `path`), in file order, that is not finite, with its path
/// and span.
fn first_non_finite(value: &DeValue<'_>, path: &KeyPath) -> Option<(KeyPath, Range<usize>)> {
    let mut places = Vec::new();
    collect(value, path, &mut places);
    places
        .into_iter()
        .filter(|place| place.non_finite)
        .min_by_key(|place| place.span.start)
        .map(|place| (place.path, place.span))
}

/// The first number of the file `text` that is not finite, as an error at its key; `None` if
/// every number is finite (or the text does not parse).
pub(super) fn non_finite_number(text: &str) -> Option<Error> {
    let root = parse(text)?;
    let (path, span) = first_non_finite(&root, &KeyPath::root())?;
    let (line, column) = line_column(text, span.start);
    let value = &text[span.clone()];
    Some(Error::ModelFile {
        line,
        column,
        message: format!("{path}: `{value}` is not a finite number"),
    })
}

/// A syntax or type error of the toml crate, positioned in `text`, its message prefixed by
/// the key path it is about (the table or entry, and the key where the error has one).
pub(crate) fn parse_error(text: &str, error: &toml::de::Error) -> Error {
    let (line, column, path) = match error.span() {
        Some(span) => {
            let (line, column) = line_column(text, span.start);
            (line, column, path_at(text, span, error.message()))
        }
        None => (1, 1, KeyPath::root()),
    };
    Error::ModelFile {
        line,
        column,
        message: format!("{path}: {}", compact_numbers(&tidy(error.message()))),
    }
}

/// The key path of the text at `span` of an error with `message`: the deepest key or value
/// that contains it, else the table or array entry whose header last precedes it (with the
/// key of a `duplicate key`).
fn path_at(text: &str, span: Range<usize>, message: &str) -> KeyPath {
    let (table, _) = DeTable::parse_recoverable(text);
    let mut places = Vec::new();
    collect(
        &DeValue::Table(table.into_inner()),
        &KeyPath::root(),
        &mut places,
    );
    let offset = span.start;
    let contains = |s: &Range<usize>| {
        s.start <= offset && (offset < s.end || s.is_empty() && s.start == offset)
    };
    let inside = places
        .iter()
        .filter(|place| contains(&place.span))
        .max_by_key(|place| (place.path.depth(), std::cmp::Reverse(place.span.len())));
    if let Some(place) = inside {
        return place.path.clone();
    }
    // A header `[table]` or `[[array]]` starts with `[`; inline tables and implicit tables do not.
    let header = places
        .iter()
        .filter(|place| place.table && place.span.start <= offset)
        .filter(|place| {
            text.get(place.span.clone())
                .is_some_and(|s| s.starts_with('['))
        })
        .max_by_key(|place| (place.span.start, place.path.depth()));
    let section = header.map_or_else(KeyPath::root, |place| place.path.clone());
    let key = text.get(span).unwrap_or_default().trim();
    let bare = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if message.starts_with("duplicate key") && bare {
        section.key(key.to_owned())
    } else {
        section
    }
}

/// Whether `value` is a number that is not finite (`nan`, `inf`, `-inf`).
fn is_non_finite(value: &DeValue<'_>) -> bool {
    match value {
        DeValue::Float(float) => float.as_str().parse::<f64>().is_ok_and(|v| !v.is_finite()),
        _ => false,
    }
}

/// A key or value of the file: its path and span.
struct Place {
    path: KeyPath,
    span: Range<usize>,
    /// Whether the value is a table.
    table: bool,
    /// Whether the value is a number that is not finite.
    non_finite: bool,
}

/// Every key and value inside `value` (at `path`), into `places`.
fn collect(value: &DeValue<'_>, path: &KeyPath, places: &mut Vec<Place>) {
    match value {
        DeValue::Table(table) => {
            for (key, v) in table.iter() {
                let path = path.key(key.get_ref().to_string());
                let table = matches!(v.get_ref(), DeValue::Table(_));
                places.push(Place {
                    path: path.clone(),
                    span: key.span(),
                    table: false,
                    non_finite: false,
                });
                places.push(Place {
                    path: path.clone(),
                    span: v.span(),
                    table,
                    non_finite: is_non_finite(v.get_ref()),
                });
                collect(v.get_ref(), &path, places);
            }
        }
        DeValue::Array(array) => {
            for (i, v) in array.iter().enumerate() {
                let path = path.index(i);
                places.push(Place {
                    path: path.clone(),
                    span: v.span(),
                    table: matches!(v.get_ref(), DeValue::Table(_)),
                    non_finite: is_non_finite(v.get_ref()),
                });
                collect(v.get_ref(), &path, places);
            }
        }
        _ => {}
    }
}

/// A message of the toml crate or serde in the file's words: tables and arrays rather than
/// maps and sequences, numbers rather than Rust types, and numbers written compactly (serde
/// writes `1e300` with all its 301 digits).
fn tidy(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    // `floating point `1000…0.0``: the number again, compactly.
    const FLOAT: &str = "floating point `";
    while let Some(start) = rest.find(FLOAT) {
        let after = &rest[start + FLOAT.len()..];
        let Some(end) = after.find('`') else { break };
        out.push_str(&rest[..start + FLOAT.len()]);
        match after[..end].parse::<f64>() {
            Ok(v) => out.push_str(&Compact(v).to_string()),
            Err(_) => out.push_str(&after[..end]),
        }
        rest = &after[end..];
    }
    out.push_str(rest);
    // `expected struct ShaftEntry`: a table.
    while let Some(start) = out.find("expected struct ") {
        let name_start = start + "expected struct ".len();
        let name_len = out[name_start..]
            .find(|c: char| !c.is_ascii_alphanumeric() && c != '_')
            .unwrap_or(out.len() - name_start);
        out.replace_range(start..name_start + name_len, "expected a table");
    }
    [
        ("invalid type: map", "invalid type: table"),
        ("invalid type: sequence", "invalid type: array"),
        ("expected a sequence", "expected an array"),
        ("expected a map", "expected a table"),
        ("expected usize", "expected an integer >= 0"),
        ("expected f64", "expected a number"),
    ]
    .iter()
    .fold(out, |s, (from, to)| s.replace(from, to))
}

/// The file keys an error of the model may be about, most likely first, from the field it
/// names: the last part of `"shaft segment 2: length"` or `"magnetic bearing: kp"`, `"gravity"`
/// for `"gravity[1]"`.
fn keys_named_by(error: &Error) -> Vec<&str> {
    match error {
        Error::InvalidParameter { field, .. } => {
            let last = field.rsplit(": ").next().unwrap_or(field);
            vec![last.split('[').next().unwrap_or(last)]
        }
        Error::InnerDiameterTooLarge { field, .. } if field.ends_with(RIGHT_END) => {
            vec!["inner_diameter_right"]
        }
        Error::InnerDiameterTooLarge { .. } => vec!["inner_diameter"],
        Error::NodeOutOfRange { what, .. } if what.ends_with("sensor") => vec!["sensor_node"],
        Error::NodeOutOfRange { .. } => vec!["node"],
        Error::NotANode { .. } => vec!["position"],
        // The entry's place, whichever the entry gives, and then its DOFs.
        Error::DuplicateConstraint { .. } => vec!["node", "position", "dofs", "kind"],
        _ => Vec::new(),
    }
}

/// 1-based line and column (in characters) of byte `offset` of `text`.
pub(crate) fn line_column(text: &str, offset: usize) -> (usize, usize) {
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
