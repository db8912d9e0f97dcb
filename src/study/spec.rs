//! A study described in a TOML file: the input of `rotordyn study SPEC.toml`
//! (`docs/studies.md` lists every key).
//!
//! ```toml
//! model = "../models/paper_rotor.toml"   # relative to this file; or a [paper] table
//!
//! [plan]
//! kind = "random"                        # "grid", "list" or "random"
//! samples = 200
//! seed = 2026
//!
//! [[parameter]]
//! name = "kp_factor"
//! path = "magnetic_bearing[*].controller.kp"
//! apply = "scale"                        # "set" (default) or "scale"
//! distribution = "normal"                # "normal", "uniform", "lognormal"
//! mean = 1.0
//! std = 0.05
//! low = 0.8                              # truncation, optional
//!
//! [[output]]
//! kind = "modal"
//! speeds = [0.0, 400.0, 838.0]
//! modes = 4
//! ```

use super::Study;
use super::design::{Base, Design, Distribution, Parameter, Plan, Values, linspace, logspace};
use super::model::{Apply, KeyPath, ModelTemplate};
use super::outputs::{ModelOutputs, Output, PaperInput, PaperOutputs};
use crate::analysis::{DEFAULT_MAX_DAMPING_RATIO, Probe};
use crate::error::{Error, Result};
use crate::paper::study::{StudySettings, Variant};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A study read from a TOML file (module docs), with what the file says beside the study.
#[derive(Debug)]
pub struct StudySpec {
    /// The file's `name`, if any.
    pub name: Option<String>,
    /// The file's `description`, if any.
    pub description: Option<String>,
    /// Columns the file asks histograms of (`[plot] histograms`).
    pub histograms: Vec<String>,
    /// The study.
    pub study: Study,
}

impl StudySpec {
    /// Reads a study file; `model` paths are relative to the file's folder.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read; else as [`StudySpec::from_toml_str`].
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = crate::error::read_text(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::from_toml_str(&text, dir).map_err(|e| match e {
            Error::StudyFile {
                line,
                column,
                message,
                ..
            } => Error::StudyFile {
                path: path.display().to_string(),
                line,
                column,
                message,
            },
            other => other,
        })
    }

    /// Reads a study from TOML text; `model` paths are relative to `base_dir`.
    ///
    /// # Errors
    /// [`Error::StudyFile`] with the line and column of the offending entry for a syntax
    /// error, an unknown key, a value of the wrong type, a parameter or output the study
    /// rejects (its message then names the entry: `parameter[1]`, `output[0]`); the model
    /// file's own errors for the `model` it names.
    pub fn from_toml_str(text: &str, base_dir: impl AsRef<Path>) -> Result<Self> {
        let file: SpecFile = toml::from_str(text).map_err(|e| {
            match crate::model_file::source::parse_error(text, &e) {
                Error::ModelFile {
                    line,
                    column,
                    message,
                } => at_position(line, column, message),
                other => other,
            }
        })?;
        let at = |span: std::ops::Range<usize>, entry: String, e: Error| {
            let (line, column) = crate::model_file::source::line_column(text, span.start);
            at_position(line, column, format!("{entry}: {}", message(e)))
        };
        let top = |e: Error| at_position(1, 1, message(e));
        let plan = file
            .plan
            .get_ref()
            .plan()
            .map_err(|e| at(file.plan.span(), "plan".into(), e))?;
        let parameters = file
            .parameter
            .iter()
            .enumerate()
            .map(|(i, p)| {
                p.get_ref()
                    .parameter()
                    .map_err(|e| at(p.span(), format!("parameter[{i}]"), e))
            })
            .collect::<Result<Vec<_>>>()?;
        let design = Design::new(plan, parameters).map_err(top)?;
        let study = match (&file.model, &file.paper) {
            (Some(model), None) => {
                let path = base_dir.as_ref().join(model.get_ref());
                let mut template = ModelTemplate::from_path(&path).map_err(|e| match e {
                    Error::Io { .. } => at(model.span(), "model".into(), e),
                    e => at(model.span(), format!("model {}", path.display()), e),
                })?;
                for (i, p) in file.parameter.iter().enumerate() {
                    let entry = p.get_ref();
                    let paths = entry
                        .paths()
                        .iter()
                        .map(|path| KeyPath::parse(path))
                        .collect::<Result<Vec<_>>>();
                    template = paths
                        .and_then(|paths| template.target(paths, entry.apply()?))
                        .map_err(|e| at(p.span(), format!("parameter[{i}]"), e))?;
                }
                if file.output.is_empty() {
                    return Err(top(Error::InvalidTable {
                        field: "study".into(),
                        reason: "a study of a model needs at least one [[output]]".into(),
                    }));
                }
                let outputs = file
                    .output
                    .iter()
                    .enumerate()
                    .map(|(i, o)| {
                        o.get_ref()
                            .output()
                            .map_err(|e| at(o.span(), format!("output[{i}]"), e))
                    })
                    .collect::<Result<Vec<_>>>()?;
                let base = template.base().map_err(top)?;
                for (i, (output, entry)) in outputs.iter().zip(&file.output).enumerate() {
                    output
                        .check(&base)
                        .map_err(|e| at(entry.span(), format!("output[{i}]"), e))?;
                }
                Study::new(design, ModelOutputs::new(template, outputs).map_err(top)?)
            }
            (None, Some(paper)) => {
                if let Some(o) = file.output.first() {
                    return Err(at(
                        o.span(),
                        "output[0]".into(),
                        Error::InvalidTable {
                            field: "paper study".into(),
                            reason: "its columns are the case summary's: give no [[output]]".into(),
                        },
                    ));
                }
                let inputs = file
                    .parameter
                    .iter()
                    .enumerate()
                    .map(|(i, p)| {
                        let name = match p.get_ref().paths()[..] {
                            [name] => name,
                            _ => "",
                        };
                        PaperInput::from_name(name).ok_or_else(|| {
                            at(
                                p.span(),
                                format!("parameter[{i}]"),
                                Error::InvalidTable {
                                    field: "paper study parameter path".into(),
                                    reason: format!(
                                        "{name:?}: a paper case takes bias_current, speed or \
                                         ambient"
                                    ),
                                },
                            )
                        })
                    })
                    .collect::<Result<Vec<_>>>()?;
                let (variant, settings) = paper
                    .get_ref()
                    .settings()
                    .map_err(|e| at(paper.span(), "paper".into(), e))?;
                Study::new(design, PaperOutputs::new(variant, inputs, settings))
            }
            _ => Err(top(Error::InvalidTable {
                field: "study".into(),
                reason: "give exactly one of model = \"FILE\" and a [paper] table".into(),
            })),
        }
        .map_err(|e| match e {
            Error::StudyFile { .. } => e,
            e => top(e),
        })?;
        Ok(Self {
            name: file.name,
            description: file.description,
            histograms: file.plot.map(|p| p.histograms).unwrap_or_default(),
            study,
        })
    }
}

fn at_position(line: usize, column: usize, message: String) -> Error {
    Error::StudyFile {
        path: "study file".into(),
        line,
        column,
        message: crate::error::compact_numbers(&message),
    }
}

/// An error of a key of the file: `key: reason`, placed by the caller.
fn invalid(key: &str, reason: impl Into<String>) -> Error {
    at_position(0, 0, format!("{key}: {}", reason.into()))
}

/// The message of an error for a study file's: a study file error's own message (without
/// its position), any other error's text.
fn message(e: Error) -> String {
    match e {
        Error::StudyFile { message, .. } => message,
        e => e.to_string(),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecFile {
    name: Option<String>,
    description: Option<String>,
    model: Option<Spanned<PathBuf>>,
    paper: Option<Spanned<PaperEntry>>,
    plan: Spanned<PlanEntry>,
    #[serde(default)]
    parameter: Vec<Spanned<ParameterEntry>>,
    #[serde(default)]
    output: Vec<Spanned<OutputEntry>>,
    plot: Option<PlotEntry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlotEntry {
    #[serde(default)]
    histograms: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PaperEntry {
    variant: String,
    revolutions: Option<f64>,
    discard: Option<f64>,
    steps_per_revolution: Option<usize>,
    damping_ratio: Option<f64>,
}

impl PaperEntry {
    fn settings(&self) -> Result<(Variant, StudySettings)> {
        let variant = Variant::ALL
            .into_iter()
            .find(|v| v.name() == self.variant)
            .ok_or_else(|| {
                invalid(
                    "paper.variant",
                    format!(
                        "{:?}: one of \"paper\", \"consistent\", \"exact\", \"nonlinear_thermal\"",
                        self.variant
                    ),
                )
            })?;
        let mut settings = StudySettings::default();
        settings.revolutions = self.revolutions.unwrap_or(settings.revolutions);
        settings.discard = self.discard.unwrap_or(settings.discard);
        settings.steps_per_revolution = self
            .steps_per_revolution
            .unwrap_or(settings.steps_per_revolution);
        settings.damping_ratio = self.damping_ratio.unwrap_or(settings.damping_ratio);
        Ok((variant, settings))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanEntry {
    kind: String,
    samples: Option<usize>,
    seed: Option<u64>,
}

impl PlanEntry {
    fn plan(&self) -> Result<Plan> {
        let none = |key: &str, v: bool| {
            if v {
                Err(invalid(key, format!("only a random plan takes {key}")))
            } else {
                Ok(())
            }
        };
        match self.kind.as_str() {
            "grid" | "list" => {
                none("samples", self.samples.is_some())?;
                none("seed", self.seed.is_some())?;
                Ok(if self.kind == "grid" {
                    Plan::Grid
                } else {
                    Plan::List
                })
            }
            "random" => Ok(Plan::Random {
                samples: self
                    .samples
                    .ok_or_else(|| invalid("samples", "a random plan needs samples"))?,
                seed: self
                    .seed
                    .ok_or_else(|| invalid("seed", "a random plan needs a seed"))?,
            }),
            other => Err(invalid(
                "kind",
                format!("{other:?}: one of \"grid\", \"list\", \"random\""),
            )),
        }
    }
}

/// Numbers listed, or a range `{ start, stop, n, spacing = "linear" | "log" }`.
#[derive(Deserialize)]
#[serde(untagged)]
enum Numbers {
    List(Vec<f64>),
    Range(RangeEntry),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RangeEntry {
    start: f64,
    stop: f64,
    n: usize,
    spacing: Option<String>,
}

impl Numbers {
    fn values(&self, field: &str) -> Result<Vec<f64>> {
        let values = match self {
            Numbers::List(v) => v.clone(),
            Numbers::Range(r) => {
                let log = match r.spacing.as_deref() {
                    None | Some("linear") => false,
                    Some("log") => true,
                    Some(other) => {
                        return Err(invalid(
                            &format!("{field}.spacing"),
                            format!("{other:?}: \"linear\" or \"log\""),
                        ));
                    }
                };
                if r.n == 0 || r.n > crate::study::design::MAX_CASES {
                    return Err(invalid(&format!("{field}.n"), "must be in 1..=1e8"));
                }
                if log {
                    crate::error::positive(format!("{field}.start"), r.start)?;
                    crate::error::positive(format!("{field}.stop"), r.stop)?;
                }
                if log {
                    logspace(r.start, r.stop, r.n)
                } else {
                    linspace(r.start, r.stop, r.n)
                }
            }
        };
        for (i, &v) in values.iter().enumerate() {
            crate::error::finite(format!("{field}[{i}]"), v)?;
        }
        if values.is_empty() {
            return Err(invalid(field, "needs at least one value"));
        }
        Ok(values)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ParameterEntry {
    name: String,
    path: Option<Paths>,
    apply: Option<String>,
    values: Option<Numbers>,
    distribution: Option<String>,
    mean: Option<f64>,
    std: Option<f64>,
    mu: Option<f64>,
    sigma: Option<f64>,
    low: Option<f64>,
    high: Option<f64>,
}

/// One key path or several.
#[derive(Deserialize)]
#[serde(untagged)]
enum Paths {
    One(String),
    Many(Vec<String>),
}

impl ParameterEntry {
    /// Its key paths: `path`, one or a list, or the name.
    fn paths(&self) -> Vec<&str> {
        match &self.path {
            None => vec![self.name.as_str()],
            Some(Paths::One(p)) => vec![p.as_str()],
            Some(Paths::Many(p)) => p.iter().map(String::as_str).collect(),
        }
    }

    fn apply(&self) -> Result<Apply> {
        match self.apply.as_deref() {
            None | Some("set") => Ok(Apply::Set),
            Some("scale") => Ok(Apply::Scale),
            Some(other) => Err(invalid("apply", format!("{other:?}: \"set\" or \"scale\""))),
        }
    }

    fn parameter(&self) -> Result<Parameter> {
        let values = match (&self.values, &self.distribution) {
            (Some(values), None) => Values::List(values.values("values")?),
            (None, Some(kind)) => Values::Random(self.distribution(kind)?),
            _ => {
                return Err(invalid(
                    "values",
                    "give exactly one of values (grid, list plans) and distribution (random \
                     plans)",
                ));
            }
        };
        Ok(Parameter {
            name: self.name.clone(),
            values,
        })
    }

    fn distribution(&self, kind: &str) -> Result<Distribution> {
        let need = |key: &str, v: Option<f64>| {
            v.ok_or_else(|| invalid(key, format!("a {kind} distribution needs {key}")))
        };
        let unused = |keys: &[(&str, Option<f64>)]| match keys.iter().find(|(_, v)| v.is_some()) {
            Some((key, _)) => Err(invalid(
                key,
                format!("a {kind} distribution takes no {key}"),
            )),
            None => Ok(()),
        };
        let truncated = |base: Base| match (self.low, self.high) {
            (None, None) => Ok(match base {
                Base::Normal { mean, std } => Distribution::Normal { mean, std },
                Base::LogNormal { mu, sigma } => Distribution::LogNormal { mu, sigma },
            }),
            (low, high) => Ok(Distribution::Truncated {
                base,
                low: low.unwrap_or(f64::NEG_INFINITY),
                high: high.unwrap_or(f64::INFINITY),
            }),
        };
        let distribution = match kind {
            "normal" => {
                unused(&[("mu", self.mu), ("sigma", self.sigma)])?;
                truncated(Base::Normal {
                    mean: need("mean", self.mean)?,
                    std: need("std", self.std)?,
                })?
            }
            "lognormal" => {
                unused(&[("mean", self.mean), ("std", self.std)])?;
                truncated(Base::LogNormal {
                    mu: need("mu", self.mu)?,
                    sigma: need("sigma", self.sigma)?,
                })?
            }
            "uniform" => {
                unused(&[
                    ("mean", self.mean),
                    ("std", self.std),
                    ("mu", self.mu),
                    ("sigma", self.sigma),
                ])?;
                Distribution::Uniform {
                    low: need("low", self.low)?,
                    high: need("high", self.high)?,
                }
            }
            other => {
                return Err(invalid(
                    "distribution",
                    format!("{other:?}: \"normal\", \"uniform\" or \"lognormal\""),
                ));
            }
        };
        distribution.validate(&self.name)?;
        Ok(distribution)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ProbeEntry {
    node: usize,
    angle_deg: f64,
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum OutputEntry {
    Modal {
        speeds: Numbers,
        modes: usize,
        max_damping_ratio: Option<f64>,
    },
    CriticalSpeeds {
        speeds: Numbers,
        modes: usize,
        count: usize,
        order: Option<f64>,
        forward_only: Option<bool>,
        max_damping_ratio: Option<f64>,
    },
    Unbalance {
        speeds: Numbers,
        probes: Vec<ProbeEntry>,
    },
    Sensitivity {
        speeds: Numbers,
        frequencies: Numbers,
    },
}

impl OutputEntry {
    fn output(&self) -> Result<Output> {
        let output = self.settings()?;
        output.validate()?;
        Ok(output)
    }

    fn settings(&self) -> Result<Output> {
        let zeta = |zeta: Option<f64>| zeta.unwrap_or(DEFAULT_MAX_DAMPING_RATIO);
        Ok(match self {
            OutputEntry::Modal {
                speeds,
                modes,
                max_damping_ratio,
            } => Output::Modal {
                speeds: speeds.values("speeds")?,
                modes: *modes,
                max_damping_ratio: zeta(*max_damping_ratio),
            },
            OutputEntry::CriticalSpeeds {
                speeds,
                modes,
                count,
                order,
                forward_only,
                max_damping_ratio,
            } => Output::CriticalSpeeds {
                speeds: speeds.values("speeds")?,
                modes: *modes,
                count: *count,
                order: order.unwrap_or(1.0),
                forward_only: forward_only.unwrap_or(true),
                max_damping_ratio: zeta(*max_damping_ratio),
            },
            OutputEntry::Unbalance { speeds, probes } => Output::Unbalance {
                speeds: speeds.values("speeds")?,
                probes: probes
                    .iter()
                    .map(|p| Probe::new(p.node, p.angle_deg.to_radians()))
                    .collect(),
            },
            OutputEntry::Sensitivity {
                speeds,
                frequencies,
            } => Output::Sensitivity {
                speeds: speeds.values("speeds")?,
                frequencies: frequencies.values("frequencies")?,
            },
        })
    }
}
