//! What a study collects of each case: the columns of its table after the parameters.

use super::model::{CaseModel, StudyModel};
use crate::analysis::{Probe, Sensitivity, UnbalanceResponse};
use crate::error::{Error, Result};
use crate::paper::study::{self as paper, Case, StudySettings, Variant};
use crate::{Campbell, CampbellDiagram, Whirl};

/// A case's outputs: one value per column, `None` where the case has none (a critical
/// speed beyond the speed range, fewer modes than asked): an empty cell of the CSV.
pub type Row = Vec<Option<f64>>;

/// Evaluates the cases of a study: the names of its output columns, and their values for
/// one case's parameter values.
pub trait Evaluate: Send + Sync {
    /// The output columns, in order.
    fn output_names(&self) -> Vec<String>;

    /// The outputs of the case with these parameter values, one per column.
    ///
    /// # Errors
    /// Any error of the case's model or analyses: the study records it and goes on.
    fn evaluate(&self, values: &[f64]) -> Result<Row>;

    /// The rotor-model outputs behind the columns, if the evaluator has such (they tell the
    /// figures which columns make a curve); none by default.
    fn outputs(&self) -> &[Output] {
        &[]
    }
}

/// An analysis whose results a study collects of a rotor model (SI units: speeds and
/// frequencies in rad/s, amplitudes in m). Column names end in `@SPEED` for results at one
/// spin speed (`@838`, as Rust writes the number); modes and critical speeds count from 1,
/// probes from 0.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// Damped modal analysis at each speed, modes tracked across the speeds ([`Campbell`],
    /// the model's damping): branch K is the K-th lowest mode with damping ratio ζ ≤
    /// `max_damping_ratio` at the first speed, followed to the others by the MAC of its shape;
    /// columns `damped_frequency_K@W` \[rad/s\] and `log_dec_K@W` \[-\] for K = 1..=modes at
    /// each speed W (none where the branch has no mode). (An AMB rotor's heavily damped
    /// rigid-body modes, ζ ≈ 0.9 on the paper rotor, come and go across cases as their ζ
    /// crosses the bound; a bound below theirs keeps the branches on the bending modes.)
    Modal {
        /// Spin speeds \[rad/s\], increasing.
        speeds: Vec<f64>,
        /// Modes (branches) tracked.
        modes: usize,
        /// Largest damping ratio of a mode counted
        /// ([`Campbell::max_damping_ratio`]; default
        /// [`DEFAULT_MAX_DAMPING_RATIO`](crate::analysis::DEFAULT_MAX_DAMPING_RATIO)).
        max_damping_ratio: f64,
    },
    /// Critical speeds: the crossings of the Campbell diagram ([`Campbell`], `modes` tracked
    /// over `speeds`) with the line ω = `order`·Ω, the `count` lowest (forward ones only if
    /// `forward_only`), columns `critical_speed_K` \[rad/s\].
    CriticalSpeeds {
        /// Speeds of the diagram \[rad/s\], increasing.
        speeds: Vec<f64>,
        /// Modes tracked.
        modes: usize,
        /// Excitation order (1: synchronous).
        order: f64,
        /// Critical speeds collected.
        count: usize,
        /// Forward-whirling crossings only.
        forward_only: bool,
        /// Largest damping ratio of a mode tracked ([`Campbell::max_damping_ratio`]).
        max_damping_ratio: f64,
    },
    /// Synchronous unbalance response ([`UnbalanceResponse`], the model's unbalance and
    /// damping) at each speed: columns `amplitude_pJ@W` \[m\] (|P| of probe J) and per probe
    /// the largest over the speeds, `peak_amplitude_pJ` \[m\], at `peak_speed_pJ` \[rad/s\].
    Unbalance {
        /// Spin speeds \[rad/s\], increasing.
        speeds: Vec<f64>,
        /// The probes.
        probes: Vec<Probe>,
    },
    /// ISO 14839-3 sensitivity at each speed ([`Sensitivity`], the model's damping): the
    /// largest peak over the AMB axes, columns `sensitivity_peak@W` \[-\] and
    /// `sensitivity_peak_frequency@W` \[rad/s\].
    Sensitivity {
        /// Spin speeds \[rad/s\].
        speeds: Vec<f64>,
        /// Frequencies of the sweep \[rad/s\].
        frequencies: Vec<f64>,
    },
}

impl Output {
    /// Its column names.
    pub fn names(&self) -> Vec<String> {
        match self {
            Output::Modal { speeds, modes, .. } => speeds
                .iter()
                .flat_map(|w| {
                    (1..=*modes).flat_map(move |k| {
                        [
                            format!("damped_frequency_{k}@{w}"),
                            format!("log_dec_{k}@{w}"),
                        ]
                    })
                })
                .collect(),
            Output::CriticalSpeeds { count, .. } => (1..=*count)
                .map(|k| format!("critical_speed_{k}"))
                .collect(),
            Output::Unbalance { speeds, probes } => (0..probes.len())
                .flat_map(|j| {
                    speeds
                        .iter()
                        .map(move |w| format!("amplitude_p{j}@{w}"))
                        .chain([format!("peak_amplitude_p{j}"), format!("peak_speed_p{j}")])
                })
                .collect(),
            Output::Sensitivity { speeds, .. } => speeds
                .iter()
                .flat_map(|w| {
                    [
                        format!("sensitivity_peak@{w}"),
                        format!("sensitivity_peak_frequency@{w}"),
                    ]
                })
                .collect(),
        }
    }

    /// Checks the output's own settings: at least one speed, mode, count and probe; speeds
    /// finite and increasing where a sweep needs them so (modal, critical speeds, unbalance);
    /// damping bounds in (0, 1]; a positive order; finite frequencies.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the setting.
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &str, value: f64, reason: &'static str| {
            Err(Error::InvalidParameter {
                field: format!("study output: {field}"),
                value,
                reason,
            })
        };
        let at_least_one = |field: &str, n: usize| {
            if n == 0 {
                bad(field, 0.0, "must be at least 1")
            } else {
                Ok(())
            }
        };
        let increasing = |speeds: &[f64]| {
            at_least_one("speeds", speeds.len())?;
            for (i, w) in speeds.iter().enumerate() {
                crate::error::finite(format!("study output: speeds[{i}]"), *w)?;
                if i > 0 && *w <= speeds[i - 1] {
                    return bad(
                        &format!("speeds[{i}]"),
                        *w,
                        "must be greater than the one before",
                    );
                }
            }
            Ok(())
        };
        let zeta = |z: f64| {
            if z > 0.0 && z <= 1.0 {
                Ok(())
            } else {
                bad("max_damping_ratio", z, "must be in (0, 1]")
            }
        };
        match self {
            Output::Modal {
                speeds,
                modes,
                max_damping_ratio,
            } => {
                increasing(speeds)?;
                at_least_one("modes", *modes)?;
                zeta(*max_damping_ratio)
            }
            Output::CriticalSpeeds {
                speeds,
                modes,
                order,
                count,
                max_damping_ratio,
                ..
            } => {
                increasing(speeds)?;
                at_least_one("modes", *modes)?;
                at_least_one("count", *count)?;
                crate::error::positive("study output: order", *order)?;
                zeta(*max_damping_ratio)
            }
            Output::Unbalance { speeds, probes } => {
                increasing(speeds)?;
                at_least_one("probes", probes.len())?;
                for (j, p) in probes.iter().enumerate() {
                    crate::error::finite(format!("study output: probes[{j}].angle"), p.angle)?;
                }
                Ok(())
            }
            Output::Sensitivity {
                speeds,
                frequencies,
            } => {
                at_least_one("speeds", speeds.len())?;
                at_least_one("frequencies", frequencies.len())?;
                for (field, v) in [("speeds", speeds), ("frequencies", frequencies)] {
                    for (i, x) in v.iter().enumerate() {
                        crate::error::finite(format!("study output: {field}[{i}]"), *x)?;
                    }
                }
                Ok(())
            }
        }
    }

    /// Checks the output against a model (the study's base model, before any case runs):
    /// probes on nodes of the rotor, an unbalance for an unbalance output.
    ///
    /// # Errors
    /// [`Error::NodeOutOfRange`] for a probe beyond the nodes; [`Error::InvalidTable`] for an
    /// unbalance output of a model without unbalance.
    pub fn check(&self, case: &CaseModel) -> Result<()> {
        if let Output::Unbalance { probes, .. } = self {
            no_unbalance(case)?;
            for (j, probe) in probes.iter().enumerate() {
                case.rotor.node_at(probe.node, &format!("probe {j}"))?;
            }
        }
        Ok(())
    }

    /// Its values for one case's model, one per [`names`](Self::names).
    ///
    /// # Errors
    /// The analysis' errors; [`Error::InvalidTable`] for an unbalance output on a model
    /// without unbalance.
    pub fn evaluate(&self, case: &CaseModel) -> Result<Row> {
        let rotor = &case.rotor;
        match self {
            Output::Modal {
                speeds,
                modes,
                max_damping_ratio,
            } => {
                let diagram = campbell(case, speeds, *modes, *max_damping_ratio, &[])?;
                let branches = &diagram.branches;
                let value = |v: f64| v.is_finite().then_some(v);
                Ok((0..speeds.len())
                    .flat_map(|i| {
                        (0..*modes).flat_map(move |k| {
                            let branch = branches.get(k);
                            [
                                branch.and_then(|b| value(b.damped_frequency[i])),
                                branch.and_then(|b| value(b.log_dec[i])),
                            ]
                        })
                    })
                    .collect())
            }
            Output::CriticalSpeeds {
                speeds,
                modes,
                order,
                count,
                forward_only,
                max_damping_ratio,
            } => {
                let diagram = campbell(case, speeds, *modes, *max_damping_ratio, &[*order])?;
                let mut found = diagram
                    .critical_speeds
                    .iter()
                    .filter(|c| !forward_only || c.whirl == Whirl::Forward)
                    .map(|c| Some(c.speed));
                Ok((0..*count).map(|_| found.next().flatten()).collect())
            }
            Output::Unbalance { speeds, probes } => {
                let unbalance = no_unbalance(case)?;
                let mut response =
                    UnbalanceResponse::new(rotor, unbalance).probes(probes.iter().copied());
                if let Some(c) = &case.damping {
                    response = response.damping(c);
                }
                let report = response.sweep(speeds)?;
                let mut row = Vec::new();
                for probe in &report.probes {
                    let amplitude = probe.amplitude();
                    row.extend(amplitude.iter().map(|&a| Some(a)));
                    let peak = amplitude
                        .iter()
                        .zip(&report.speeds)
                        .max_by(|a, b| a.0.total_cmp(b.0));
                    row.push(peak.map(|p| *p.0));
                    row.push(peak.map(|p| *p.1));
                }
                Ok(row)
            }
            Output::Sensitivity {
                speeds,
                frequencies,
            } => {
                let mut row = Vec::with_capacity(2 * speeds.len());
                for &w in speeds {
                    let mut sensitivity = Sensitivity::new(rotor, w)?;
                    if let Some(c) = &case.damping {
                        sensitivity = sensitivity.damping(c)?;
                    }
                    let solution = sensitivity.solve(frequencies)?;
                    let worst = solution.worst();
                    row.push(worst.map(|a| a.peak));
                    row.push(worst.map(|a| a.peak_frequency));
                }
                Ok(row)
            }
        }
    }
}

/// The Campbell diagram of `case` (its damping) over `speeds`: `modes` branches of modes with
/// ζ ≤ `zeta`, crossings with the lines of `orders`.
fn campbell(
    case: &CaseModel,
    speeds: &[f64],
    modes: usize,
    zeta: f64,
    orders: &[f64],
) -> Result<CampbellDiagram> {
    let mut campbell = Campbell::new(&case.rotor)
        .speeds(speeds.to_vec())
        .modes(modes)
        .orders(orders)
        .max_damping_ratio(zeta);
    if let Some(c) = &case.damping {
        campbell = campbell.damping(c);
    }
    campbell.solve()
}

/// The unbalance of `case`, or the error of an unbalance output without one.
fn no_unbalance(case: &CaseModel) -> Result<&crate::UnbalanceLoad> {
    case.unbalance.as_ref().ok_or_else(|| Error::InvalidTable {
        field: "unbalance output".into(),
        reason: "the model has no unbalance ([[unbalance]] in a model file)".into(),
    })
}

/// A rotor model and the outputs collected of it.
#[derive(Debug, Clone)]
pub struct ModelOutputs<M> {
    model: M,
    outputs: Vec<Output>,
}

impl<M: StudyModel> ModelOutputs<M> {
    /// The outputs of `model`'s cases.
    ///
    /// # Errors
    /// [`Error::InvalidTable`] without outputs, or with two of the same column;
    /// [`Output::validate`]'s errors.
    pub fn new(model: M, outputs: Vec<Output>) -> Result<Self> {
        for output in &outputs {
            output.validate()?;
        }
        let this = Self { model, outputs };
        unique_columns(&this.output_names())?;
        Ok(this)
    }
}

impl<M: StudyModel> Evaluate for ModelOutputs<M> {
    fn output_names(&self) -> Vec<String> {
        self.outputs.iter().flat_map(Output::names).collect()
    }

    fn outputs(&self) -> &[Output] {
        &self.outputs
    }

    fn evaluate(&self, values: &[f64]) -> Result<Row> {
        let case = self.model.model(values)?;
        let mut row = Vec::new();
        for output in &self.outputs {
            row.extend(output.evaluate(&case)?);
        }
        Ok(row)
    }
}

/// Checks that a study has output columns, none twice.
pub(super) fn unique_columns(names: &[String]) -> Result<()> {
    let bad = |reason: String| Error::InvalidTable {
        field: "study outputs".into(),
        reason,
    };
    if names.is_empty() {
        return Err(bad("a study needs at least one output column".into()));
    }
    for (i, name) in names.iter().enumerate() {
        if names[..i].contains(name) {
            return Err(bad(format!("column {name:?} is collected twice")));
        }
    }
    Ok(())
}

/// A field of [`paper::Case`] a parameter of a paper study sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PaperInput {
    /// [`Case::bias_current`] \[A\].
    BiasCurrent,
    /// [`Case::speed`] \[rad/s\].
    Speed,
    /// [`Case::ambient`] \[°C\].
    Ambient,
}

impl PaperInput {
    /// By its name: `bias_current`, `speed` or `ambient`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "bias_current" => Some(Self::BiasCurrent),
            "speed" => Some(Self::Speed),
            "ambient" => Some(Self::Ambient),
            _ => None,
        }
    }
}

/// The columns of a paper study, with their [`paper::CaseSummary`] fields (SI units).
const PAPER_COLUMNS: [&str; 17] = [
    "peak_to_peak_x",
    "peak_to_peak_y",
    "orbit_centre_x",
    "orbit_centre_y",
    "amplitude_1x_x",
    "amplitude_1x_y",
    "harmonic_amplitude_x",
    "harmonic_amplitude_y",
    "static_displacement_x",
    "static_displacement_y",
    "exact_max_real_part",
    "least_damped_ratio",
    "sensitivity_peak",
    "sensitivity_peak_frequency",
    "max_rotor_temperature",
    "mean_rotor_temperature",
    "disk_thermal_moment",
];

/// Cases of the paper's study ([`paper::run_case`]): parameter j sets field `inputs[j]` of
/// `base`; the columns are the case summary's numbers (`peak_to_peak_x` \[m\], …,
/// `disk_thermal_moment` \[N·m\]; see [`paper::CaseSummary`]).
#[derive(Debug, Clone)]
pub struct PaperOutputs {
    base: Case,
    inputs: Vec<PaperInput>,
    settings: StudySettings,
}

impl PaperOutputs {
    /// Cases of `variant` at the paper's operating point (3 A, 838 rad/s, 100 °C) but for the
    /// `inputs` the parameters set.
    pub fn new(variant: Variant, inputs: Vec<PaperInput>, settings: StudySettings) -> Self {
        Self {
            base: Case {
                variant,
                bias_current: 3.0,
                speed: 838.0,
                ambient: 100.0,
            },
            inputs,
            settings,
        }
    }
}

impl Evaluate for PaperOutputs {
    fn output_names(&self) -> Vec<String> {
        PAPER_COLUMNS.iter().map(|s| s.to_string()).collect()
    }

    fn evaluate(&self, values: &[f64]) -> Result<Row> {
        let mut case = self.base;
        for (input, &v) in self.inputs.iter().zip(values) {
            match input {
                PaperInput::BiasCurrent => case.bias_current = v,
                PaperInput::Speed => case.speed = v,
                PaperInput::Ambient => case.ambient = v,
            }
        }
        let s = paper::run_case(&case, &self.settings)?.summary;
        Ok([
            s.peak_to_peak[0],
            s.peak_to_peak[1],
            s.orbit_centre[0],
            s.orbit_centre[1],
            s.amplitude_1x[0],
            s.amplitude_1x[1],
            s.harmonic_amplitude[0],
            s.harmonic_amplitude[1],
            s.static_displacement[0],
            s.static_displacement[1],
            s.exact_max_real_part,
            s.least_damped.damping_ratio,
            s.sensitivity_peak,
            s.sensitivity_peak_frequency,
            s.max_rotor_temperature,
            s.mean_rotor_temperature,
            s.disk_thermal_moment,
        ]
        .into_iter()
        .map(Some)
        .collect())
    }
}
