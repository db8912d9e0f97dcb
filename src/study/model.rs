//! The model of each case: a model file whose numbers the parameters set, or any function of
//! the parameter values.

use crate::error::{Error, Result};
use crate::model_file::ModelFile;
use crate::{GlobalMatrix, Rotor, UnbalanceLoad};
use std::path::Path;

/// One case's model: the rotor, and what acts on it beside its supports.
#[derive(Debug, Clone)]
pub struct CaseModel {
    /// The rotor.
    pub rotor: Rotor,
    /// Its unbalance, if any (needed by [`Output::Unbalance`](super::Output::Unbalance)).
    pub unbalance: Option<UnbalanceLoad>,
    /// Its damping matrix C, if any (used by every output).
    pub damping: Option<GlobalMatrix>,
}

impl CaseModel {
    /// The model of a model file: its rotor, `[[unbalance]]` and `[rayleigh_damping]`.
    ///
    /// # Errors
    /// The file's errors ([`ModelFile::build`], [`ModelFile::unbalance_load`],
    /// [`ModelFile::damping_matrix`]).
    pub fn from_file(file: &ModelFile) -> Result<Self> {
        let rotor = file.build()?;
        Ok(Self {
            unbalance: file.unbalance_load(&rotor)?,
            damping: file.damping_matrix(&rotor)?,
            rotor,
        })
    }
}

/// Makes the model of a case from its parameter values (in the study's parameter order).
///
/// Implemented by [`ModelTemplate`] and by every
/// `Fn(&[f64]) -> Result<CaseModel> + Send + Sync`, e.g. a closure around a
/// [`RotorBuilder`](crate::RotorBuilder).
pub trait StudyModel: Send + Sync {
    /// The model of the case with these parameter values.
    ///
    /// # Errors
    /// Whatever makes the case invalid; the study records it and goes on.
    fn model(&self, values: &[f64]) -> Result<CaseModel>;
}

impl<F> StudyModel for F
where
    F: Fn(&[f64]) -> Result<CaseModel> + Send + Sync,
{
    fn model(&self, values: &[f64]) -> Result<CaseModel> {
        self(values)
    }
}

/// How a parameter's value enters the number it targets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Apply {
    /// The number becomes the value.
    Set,
    /// The number is multiplied by the value (tolerance studies: a factor around 1).
    Scale,
}

/// One step of a [`KeyPath`].
#[derive(Debug, Clone, PartialEq, Eq)]
enum Step {
    Key(String),
    Index(usize),
    Every,
}

/// Where a number sits in a model file: keys separated by `.`, array entries by `[i]` (from
/// 0), every entry of an array by `[*]`: `magnetic_bearing[*].controller.kp`,
/// `shaft[2].outer_diameter`, `material[0].youngs_modulus`, `disk[0].mass`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KeyPath {
    text: String,
    steps: Vec<Step>,
}

impl KeyPath {
    /// Parses a key path.
    ///
    /// # Errors
    /// [`Error::InvalidTable`] for an empty key, an unclosed or non-numeric index.
    pub fn parse(text: &str) -> Result<Self> {
        let bad = |reason: &str| Error::InvalidTable {
            field: format!("key path {text:?}"),
            reason: reason.into(),
        };
        let mut steps = Vec::new();
        for part in text.split('.') {
            let (key, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
            if key.is_empty() {
                return Err(bad("every part needs a key before any [index]"));
            }
            steps.push(Step::Key(key.to_string()));
            while let Some(inner) = rest.strip_prefix('[') {
                let close = inner.find(']').ok_or_else(|| bad("an unclosed ["))?;
                let index = &inner[..close];
                steps.push(if index == "*" {
                    Step::Every
                } else {
                    Step::Index(
                        index
                            .parse()
                            .map_err(|_| bad("an index is a number from 0, or *"))?,
                    )
                });
                rest = &inner[close + 1..];
            }
            if !rest.is_empty() {
                return Err(bad("text after an index must start a new part with ."));
            }
        }
        Ok(Self {
            text: text.to_string(),
            steps,
        })
    }

    /// The path as written.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// Applies `f` to every number the path reaches in `table`; the number of them.
    fn visit(
        &self,
        table: &mut toml::Table,
        f: &mut dyn FnMut(&mut toml::Value) -> Result<()>,
    ) -> Result<usize> {
        let missing = |what: String| Error::InvalidTable {
            field: format!("key path {:?}", self.text),
            reason: what,
        };
        fn walk(
            value: &mut toml::Value,
            steps: &[Step],
            f: &mut dyn FnMut(&mut toml::Value) -> Result<()>,
            missing: &dyn Fn(String) -> Error,
        ) -> Result<usize> {
            let Some((step, rest)) = steps.split_first() else {
                return match value {
                    toml::Value::Integer(_) | toml::Value::Float(_) => f(value).map(|()| 1),
                    other => Err(missing(format!(
                        "it reaches a {}, not a number",
                        other.type_str()
                    ))),
                };
            };
            match (step, value) {
                (Step::Key(key), toml::Value::Table(t)) => match t.get_mut(key) {
                    Some(v) => walk(v, rest, f, missing),
                    None => Err(missing(format!("the model file has no key {key:?} there"))),
                },
                (Step::Index(i), toml::Value::Array(a)) => {
                    let n = a.len();
                    match a.get_mut(*i) {
                        Some(v) => walk(v, rest, f, missing),
                        None => Err(missing(format!("index {i} beyond the {n} entries"))),
                    }
                }
                (Step::Every, toml::Value::Array(a)) => {
                    let mut n = 0;
                    for v in a {
                        n += walk(v, rest, f, missing)?;
                    }
                    Ok(n)
                }
                (_, other) => Err(missing(format!(
                    "a step does not fit the {} it reaches",
                    other.type_str()
                ))),
            }
        }
        let mut root = toml::Value::Table(std::mem::take(table));
        let found = walk(&mut root, &self.steps, f, &missing);
        if let toml::Value::Table(t) = root {
            *table = t;
        }
        match found? {
            0 => Err(missing("it reaches no number (an empty array)".into())),
            n => Ok(n),
        }
    }
}

/// A model file whose numbers the study's parameters set: parameter j goes to every number
/// of `targets[j]` (its [`KeyPath`]s, each of which may reach several numbers through `[*]`)
/// as its [`Apply`] says. Each case edits a copy of the file's TOML and
/// reads it back with [`ModelFile::from_toml_str`], so every case is validated as a file is,
/// and an invalid one (a negative diameter drawn from a normal distribution) fails with the
/// file's message, naming the key.
///
/// An integer in the file (`turns = 160`, `elements = 4`) stays an integer if the new value
/// is integral; else the case fails as a file with a fractional number there would.
#[derive(Debug, Clone)]
pub struct ModelTemplate {
    base: toml::Table,
    targets: Vec<(Vec<KeyPath>, Apply)>,
}

impl ModelTemplate {
    /// The template of a model file's text, checked as a model file.
    ///
    /// # Errors
    /// [`ModelFile::from_toml_str`]'s.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        ModelFile::from_toml_str(text)?;
        let base = text.parse::<toml::Table>().map_err(|e| Error::ModelFile {
            line: 0,
            column: 0,
            message: e.to_string(),
        })?;
        Ok(Self {
            base,
            targets: Vec::new(),
        })
    }

    /// The template of a model file.
    ///
    /// # Errors
    /// [`ModelFile::from_path`]'s.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = crate::error::read_text(path)?;
        Self::from_toml_str(&text)
    }

    /// The model of the file as it is, no parameter applied.
    ///
    /// # Errors
    /// None for a template made by [`from_toml_str`](Self::from_toml_str) or
    /// [`from_path`](Self::from_path) (its file was checked); the file's errors otherwise.
    pub fn base(&self) -> Result<CaseModel> {
        CaseModel::from_file(&ModelFile::from_toml_str(&self.base.to_string())?)
    }

    /// Adds the target of the next parameter: the numbers at `paths` (e.g. a bearing's
    /// `kxx` and `kyy`, scaled together).
    ///
    /// # Errors
    /// [`Error::InvalidTable`] if a path reaches no number of the file, or no path is given.
    pub fn target(
        mut self,
        paths: impl IntoIterator<Item = KeyPath>,
        apply: Apply,
    ) -> Result<Self> {
        let paths: Vec<KeyPath> = paths.into_iter().collect();
        if paths.is_empty() {
            return Err(Error::InvalidTable {
                field: "model template target".into(),
                reason: "a parameter needs at least one key path".into(),
            });
        }
        for path in &paths {
            path.visit(&mut self.base.clone(), &mut |_| Ok(()))?;
        }
        self.targets.push((paths, apply));
        Ok(self)
    }

    /// The targets, in parameter order.
    pub fn targets(&self) -> &[(Vec<KeyPath>, Apply)] {
        &self.targets
    }

    /// The model file of a case.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] if `values` does not have one value per target; the file's
    /// errors ([`ModelFile::from_toml_str`]) for the edited file.
    pub fn file(&self, values: &[f64]) -> Result<ModelFile> {
        if values.len() != self.targets.len() {
            return Err(Error::SizeMismatch {
                what: "parameter values of a model template".into(),
                found: values.len(),
                expected: self.targets.len(),
            });
        }
        let mut table = self.base.clone();
        let targets = self.targets.iter().zip(values);
        for (path, apply, &value) in
            targets.flat_map(|((paths, apply), v)| paths.iter().map(move |path| (path, apply, v)))
        {
            path.visit(&mut table, &mut |number| {
                let old = match *number {
                    toml::Value::Integer(i) => i as f64,
                    toml::Value::Float(x) => x,
                    _ => 0.0, // `visit` passes numbers only
                };
                let new = match apply {
                    Apply::Set => value,
                    Apply::Scale => old * value,
                };
                crate::error::finite(path.as_str(), new)?;
                let integral = new.fract() == 0.0 && new.abs() < 9.0e15;
                *number = match number {
                    toml::Value::Integer(_) if integral => toml::Value::Integer(new as i64),
                    _ => toml::Value::Float(new),
                };
                Ok(())
            })?;
        }
        ModelFile::from_toml_str(&table.to_string())
    }
}

impl StudyModel for ModelTemplate {
    fn model(&self, values: &[f64]) -> Result<CaseModel> {
        CaseModel::from_file(&self.file(values)?)
    }
}
