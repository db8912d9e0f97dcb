//! `rotordyn`: runs rotordyn's analyses on a model file and prints the results as JSON.
//!
//! ```text
//! rotordyn static   MODEL [--frozen-at W]
//! rotordyn modal    MODEL --speed W [--modes N] [--policy P] [--solver S]
//! rotordyn campbell MODEL --speeds START:STOP:N [--order S]... [--modes N] [--policy P] [--solver S]
//! rotordyn unbalance MODEL --speeds START:STOP:N [--node K]...
//! rotordyn transient MODEL --speed W --revolutions N [--node K]... [--dynamics D] [--samples] …
//! ```
//!
//! A thin layer over the library (feature `cli`): parse the arguments, read the model file
//! ([`ModelFile`]), run the analysis, map the result to the output structs below and write them
//! to stdout. The JSON schema, units and exit codes are documented in `docs/cli.md`.
//!
//! Exit codes (`Failure`): 0 on success; 2 when the input is rejected before any analysis
//! runs (clap's usage errors, and `rotordyn: <message>` for a model file that cannot be read
//! or is invalid and for options that do not fit the model); 1 when the analysis of a valid
//! input fails or its result is not finite (`rotordyn: <message>`). Nothing is written to
//! stdout unless the whole result is there and finite: the JSON is built, checked and
//! serialized before the first byte is written.

use clap::{Args, Parser, Subcommand, ValueEnum};
use num_complex::Complex64;
use rotordyn::analysis::Sensitivity;
use rotordyn::error::{Compact, compact_numbers};
use rotordyn::limits;
use rotordyn::post::{Ellipse, Orbit, Peak, Spectrum, Window};
use rotordyn::{
    Campbell, CampbellDiagram, Dof, EigenSolver, HarmonicResponse, Modal, ModalSolution, ModelFile,
    RayleighBasis, RayleighDamping, Rotor, StaticSolution, StaticSupportModel, Statics,
    SupportDynamics, SupportPolicy, TimeHistory, TimeResponse, TransientStart, UnbalanceLoad,
};
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The most speeds a `--speeds` range may ask for: a guard against a typo.
const MAX_SPEEDS: usize = 100_000;

/// The most modes (`modal`) or branches (`campbell`) `--modes` may ask for.
const MAX_MODES: usize = 100_000;

/// The fewest samples a `transient` must record: the Hann window of its spectra needs 3.
const MIN_SAMPLES: u64 = 3;

/// The most time steps a `transient` may ask for (revolutions × steps per revolution), and the
/// most numbers it may record (samples × 2 × nodes, 8 bytes each): guards against a typo.
const MAX_STEPS: f64 = 1e8;
const MAX_RECORDED: f64 = 1e8;

/// Rotordynamic analyses of a rotor model file (TOML, see docs/model-files.md), printed as
/// JSON to stdout. Units are SI: rad/s, m, N.
#[derive(Debug, Parser)]
#[command(name = "rotordyn", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Static deflection under gravity: displacements per node, support forces, constraint
    /// reactions.
    Static {
        /// The model file (TOML).
        model: PathBuf,
        /// Evaluate every support as its stiffness frozen at this frequency [rad/s] (the
        /// paper's treatment) instead of its own static behaviour (integral action holds
        /// position).
        #[arg(long, value_name = "W", value_parser = finite_number, allow_hyphen_values = true)]
        frozen_at: Option<f64>,
    },
    /// Damped, gyroscopic modal analysis at one spin speed.
    Modal {
        /// The model file (TOML).
        model: PathBuf,
        /// Spin speed [rad/s] (negative: about -z).
        #[arg(long, value_name = "W", value_parser = spin_speed, allow_hyphen_values = true)]
        speed: f64,
        /// Number of lowest oscillatory modes to report.
        #[arg(long, value_name = "N", default_value_t = 12, value_parser = mode_count)]
        modes: usize,
        /// How frequency-dependent supports are evaluated.
        #[arg(long, value_enum, default_value_t = Policy::Exact)]
        policy: Policy,
        /// The eigensolver.
        #[arg(long, value_enum, default_value_t = Solver::Auto)]
        solver: Solver,
    },
    /// Campbell diagram: modal analyses over a speed range, modes tracked across speeds,
    /// critical speeds and the stability threshold.
    Campbell {
        /// The model file (TOML).
        model: PathBuf,
        /// N equally spaced spin speeds from START to STOP [rad/s], both included (N = 1: START
        /// alone).
        #[arg(long, value_name = "START:STOP:N", value_parser = speed_range, allow_hyphen_values = true)]
        speeds: Speeds,
        /// Excitation order s of a line ω = s·Ω for critical speeds (repeat for several).
        #[arg(long = "order", value_name = "S", default_value = "1", value_parser = finite_number, allow_hyphen_values = true)]
        orders: Vec<f64>,
        /// Number of branches (modes) to track.
        #[arg(long, value_name = "N", default_value_t = 6, value_parser = mode_count)]
        modes: usize,
        /// How frequency-dependent supports are evaluated.
        #[arg(long, value_enum, default_value_t = Policy::Exact)]
        policy: Policy,
        /// The eigensolver of every speed.
        #[arg(long, value_enum, default_value_t = Solver::Auto)]
        solver: Solver,
    },
    /// Synchronous unbalance response: the steady state under the model's [[unbalance]] at
    /// each speed (Bode data and orbit ellipses), with its [rayleigh_damping] if any.
    Unbalance {
        /// The model file (TOML), with at least one [[unbalance]].
        model: PathBuf,
        /// N equally spaced spin speeds from START to STOP [rad/s], both included (N = 1: START
        /// alone).
        #[arg(long, value_name = "START:STOP:N", value_parser = speed_range, allow_hyphen_values = true)]
        speeds: Speeds,
        /// A node to report (repeat for several); default: the nodes of the unbalances, disks
        /// and supports (actuators and sensors), in increasing order.
        #[arg(long = "node", value_name = "K")]
        nodes: Vec<usize>,
    },
    /// ISO 14839-3 sensitivity functions of every AMB axis (loop broken there, all others
    /// closed) with their peaks, zones and margins, and the closed loop's stability, with the
    /// model's [rayleigh_damping] if any.
    Sensitivity {
        /// The model file (TOML), with at least one magnetic bearing.
        model: PathBuf,
        /// Spin speed [rad/s] (negative: about -z).
        #[arg(long, value_name = "W", value_parser = spin_speed, allow_hyphen_values = true)]
        speed: f64,
        /// N log-spaced frequencies from START to STOP [rad/s], both included, 0 < START <
        /// STOP.
        #[arg(long, value_name = "START:STOP:N", default_value = "10:100000:500", value_parser = frequency_range)]
        frequencies: Speeds,
    },
    /// Time response at constant speed under the model's gravity, [[unbalance]],
    /// [[thermal_moment]] and [rayleigh_damping]: static part, orbits and spectra per node.
    Transient(TransientArgs),
}

/// The options of `rotordyn transient`.
#[derive(Debug, Args)]
struct TransientArgs {
    /// The model file (TOML).
    model: PathBuf,
    /// Spin speed [rad/s] (negative: about -z), not 0.
    #[arg(long, value_name = "W", value_parser = spin_speed, allow_hyphen_values = true)]
    speed: f64,
    /// Duration in revolutions of the spin (> 0).
    #[arg(long, value_name = "N", value_parser = positive_number, allow_hyphen_values = true)]
    revolutions: f64,
    /// Time steps per revolution: Δt = 2π / (N |W|).
    #[arg(long, value_name = "N", default_value_t = 1024, value_parser = at_least_one)]
    steps_per_rev: usize,
    /// Revolutions of transient not reported (>= 0, less than --revolutions); default: half
    /// of --revolutions.
    #[arg(long, value_name = "R", value_parser = non_negative_number, allow_hyphen_values = true)]
    discard: Option<f64>,
    /// A node to report (repeat for several); default: the disks' nodes, or every node if the
    /// model has no disk.
    #[arg(long = "node", value_name = "K")]
    nodes: Vec<usize>,
    /// How supports enter the integration.
    #[arg(long, value_enum, default_value_t = Dynamics::Exact)]
    dynamics: Dynamics,
    /// How supports carry the static loads (gravity, stator-fixed thermal moments).
    #[arg(long = "static", value_name = "STATIC", value_enum, default_value_t = StaticModel::Consistent)]
    static_model: StaticModel,
    /// The initial state of the dynamic part.
    #[arg(long, value_enum, default_value_t = Start::Rest)]
    start: Start,
    /// Record every N-th step.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = at_least_one)]
    decimation: usize,
    /// Include the recorded histories (times, x and y per node) in the output.
    #[arg(long)]
    samples: bool,
}

/// [`SupportPolicy`] on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Policy {
    /// Exact state-space models of supports with internal dynamics (magnetic bearings); other
    /// frequency-dependent supports at each mode's frequency.
    Exact,
    /// Coefficients at the running speed for every mode.
    RunningSpeed,
    /// Coefficients at each mode's own frequency (fixed-point iteration per mode).
    ModeFrequency,
}

impl Policy {
    fn library(self) -> SupportPolicy {
        match self {
            Policy::Exact => SupportPolicy::Exact,
            Policy::RunningSpeed => SupportPolicy::RunningSpeed,
            Policy::ModeFrequency => SupportPolicy::ModeFrequency,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Policy::Exact => "exact",
            Policy::RunningSpeed => "running-speed",
            Policy::ModeFrequency => "mode-frequency",
        }
    }
}

/// [`EigenSolver`] on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Solver {
    /// Dense up to the crossover size (and for every mode), shift-invert above.
    Auto,
    /// Every eigenvalue (complete stability verdict); memory grows as the size squared.
    Dense,
    /// The lowest modes only, sparse (large models).
    ShiftInvert,
}

impl Solver {
    fn library(self) -> EigenSolver {
        match self {
            Solver::Auto => EigenSolver::Auto,
            Solver::Dense => EigenSolver::Dense,
            Solver::ShiftInvert => EigenSolver::ShiftInvert,
        }
    }
}

/// [`SupportDynamics`] on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Dynamics {
    /// Internal support dynamics (the exact AMB closed loop) as extra states, trapezoidal rule.
    Exact,
    /// Support coefficients K(Ω), C(Ω) frozen at the spin speed (the paper's), Newmark.
    Frozen,
}

/// [`StaticSupportModel`] on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum StaticModel {
    /// Every support by its own static behaviour (integral action holds AMB sensors at zero).
    Consistent,
    /// Every support as its stiffness K(|W|) frozen at the spin speed (the paper's).
    Frozen,
}

/// [`TransientStart`] on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Start {
    /// At rest on the static state: the loads switch on at t = 0.
    Rest,
    /// On the synchronous steady state under the unbalance and rotor-fixed bows.
    SteadyState,
}

/// The name of an option's value as on the command line (`steady-state`).
fn cli_name(value: impl ValueEnum) -> String {
    value
        .to_possible_value()
        .map(|v| v.get_name().to_owned())
        .unwrap_or_default()
}

// --- Argument parsers (their errors are clap usage errors: exit code 2) -----------------------

fn finite_number(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("`{text}` is not finite"))
    }
}

/// A spin speed [rad/s]: finite and 0 or of a magnitude within `limits::SPEED`, the range
/// every analysis of the library accepts.
fn spin_speed(text: &str) -> Result<f64, String> {
    let value = finite_number(text)?;
    if value == 0.0 || limits::SPEED.contains(value.abs()) {
        Ok(value)
    } else {
        Err(format!(
            "{} rad/s is outside the plausible spin speeds (0 or |W| in [1e-9, 1e8] rad/s)",
            Compact(value)
        ))
    }
}

/// A finite number for which `ok` holds, `what` describing the condition in the error.
fn number_where(text: &str, ok: fn(f64) -> bool, what: &str) -> Result<f64, String> {
    let value = finite_number(text)?;
    if ok(value) {
        Ok(value)
    } else {
        Err(format!("`{text}` is not {what}"))
    }
}

fn positive_number(text: &str) -> Result<f64, String> {
    number_where(text, |v| v > 0.0, "> 0")
}

fn non_negative_number(text: &str) -> Result<f64, String> {
    number_where(text, |v| v >= 0.0, ">= 0")
}

fn at_least_one(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("`{text}` is not an integer >= 1")),
    }
}

/// `--modes`: an integer from 1 to [`MAX_MODES`].
fn mode_count(text: &str) -> Result<usize, String> {
    let n = at_least_one(text)?;
    if n > MAX_MODES {
        return Err(format!("`{text}` is too many (at most {MAX_MODES})"));
    }
    Ok(n)
}

/// The speeds of a `--speeds` range [rad/s].
#[derive(Debug, Clone)]
struct Speeds(Vec<f64>);

/// `START:STOP:N` split and checked: START and STOP by `number`, N from 1 to [`MAX_SPEEDS`],
/// START < STOP when N > 1.
fn range_parts(
    text: &str,
    number: fn(&str) -> Result<f64, String>,
) -> Result<(f64, f64, usize), String> {
    let parts: Vec<&str> = text.split(':').collect();
    let [start, stop, n] = parts[..] else {
        return Err(format!(
            "`{text}` is not START:STOP:N (three fields separated by `:`, e.g. 0:1000:51)"
        ));
    };
    let field = |what: &str, field: &str| number(field).map_err(|e| format!("{what} {e}"));
    let (start, stop) = (field("START", start)?, field("STOP", stop)?);
    let n = match n.trim().parse::<usize>() {
        Ok(n) if n >= 1 => n,
        _ => return Err(format!("N `{n}` is not an integer >= 1")),
    };
    if n > MAX_SPEEDS {
        return Err(format!("N = {n} values is too many (at most {MAX_SPEEDS})"));
    }
    if n > 1 && start >= stop {
        return Err(format!(
            "START ({}) must be less than STOP ({}) when N > 1",
            Compact(start),
            Compact(stop)
        ));
    }
    Ok((start, stop, n))
}

/// `START:STOP:N`: N equally spaced speeds from START to STOP, both included.
fn speed_range(text: &str) -> Result<Speeds, String> {
    let (start, stop, n) = range_parts(text, spin_speed)?;
    if n > 1 && !((stop - start) / (n - 1) as f64).is_finite() {
        return Err(format!(
            "the range {} to {} is too wide",
            Compact(start),
            Compact(stop)
        ));
    }
    Ok(spaced(n, start, stop, |i| {
        start + (stop - start) / (n - 1) as f64 * i as f64
    }))
}

/// `START:STOP:N`: N log-spaced frequencies from START to STOP, both included, START > 0.
fn frequency_range(text: &str) -> Result<Speeds, String> {
    let (start, stop, n) = range_parts(text, positive_number)?;
    Ok(spaced(n, start, stop, |i| {
        start * (stop / start).powf(i as f64 / (n - 1) as f64)
    }))
}

/// N values: START alone if N = 1, else `at(i)` for i < N − 1 and STOP exactly last.
fn spaced(n: usize, start: f64, stop: f64, at: impl Fn(usize) -> f64) -> Speeds {
    if n == 1 {
        return Speeds(vec![start]);
    }
    Speeds(
        (0..n)
            .map(|i| if i + 1 == n { stop } else { at(i) })
            .collect(),
    )
}

// --- Failures ---------------------------------------------------------------------------------

/// Why a run failed; it decides the exit code (docs/cli.md, "Exit codes"). Usage errors that
/// clap finds exit with 2 before any of this.
#[derive(Debug)]
enum Failure {
    /// The input is rejected before any analysis runs: the model file cannot be read or is
    /// invalid, or an option does not fit the model. Exit code 2.
    Input(String),
    /// The analysis of a valid input fails, or its result is not finite. Exit code 1.
    Analysis(String),
}

impl Failure {
    fn exit_code(&self) -> u8 {
        match self {
            Failure::Input(_) => 2,
            Failure::Analysis(_) => 1,
        }
    }

    fn message(&self) -> &str {
        match self {
            Failure::Input(m) | Failure::Analysis(m) => m,
        }
    }
}

/// A number of the output that is not finite, and the key it would be written at.
#[derive(Debug)]
struct NonFinite {
    key: String,
    value: f64,
}

/// The output has a number that is not finite: the analysis `what` of `model` failed.
fn non_finite<'a>(what: &'static str, model: &'a Path) -> impl Fn(NonFinite) -> Failure + 'a {
    move |NonFinite { key, value }| {
        Failure::Analysis(format!(
            "{what} of {}: the result is not finite: {key} = {value} (nothing is written; check \
             the model's values and the options: a value far out of range gives no meaningful \
             result)",
            model.display()
        ))
    }
}

/// The analysis `what` of `model` failed with a library error.
fn analysis<'a>(what: &'static str, model: &'a Path) -> impl Fn(rotordyn::Error) -> Failure + 'a {
    move |e| Failure::Analysis(format!("{what} of {}: {e}", model.display()))
}

// --- Output -----------------------------------------------------------------------------------

/// A number of the output at `key`: finite (and −0 written as 0), else [`NonFinite`].
fn num(key: &str, value: f64) -> Result<f64, NonFinite> {
    if value.is_finite() {
        Ok(value + 0.0)
    } else {
        Err(NonFinite {
            key: key.to_owned(),
            value,
        })
    }
}

/// The numbers of the array at `key`, each as [`num`].
fn nums(key: &str, values: &[f64]) -> Result<Vec<f64>, NonFinite> {
    values
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            if v.is_finite() {
                Ok(v + 0.0)
            } else {
                Err(NonFinite {
                    key: format!("{key}[{i}]"),
                    value: v,
                })
            }
        })
        .collect()
}

/// An optional number at `key`: `None` is written as null, a number as [`num`].
fn opt(key: &str, value: Option<f64>) -> Result<Option<f64>, NonFinite> {
    value.map(|v| num(key, v)).transpose()
}

/// The largest real part of the eigenvalues at `key`: null if there are none (−∞), else as
/// [`num`].
fn max_real_part(key: &str, value: f64) -> Result<Option<f64>, NonFinite> {
    if value == f64::NEG_INFINITY {
        Ok(None)
    } else {
        num(key, value).map(Some)
    }
}

#[derive(Serialize)]
struct StaticOutput {
    /// `"consistent"` or `"frozen_at"`.
    support_model: &'static str,
    /// The frequency of `--frozen-at` [rad/s], else null.
    frozen_at: Option<f64>,
    total_mass: f64,
    gravity: [f64; 3],
    nodes: Vec<NodeOutput>,
    support_forces: Vec<SupportForceOutput>,
    constraint_reactions: Vec<ReactionOutput>,
    condition: f64,
}

#[derive(Serialize)]
struct NodeOutput {
    node: usize,
    z: f64,
    x: f64,
    y: f64,
    axial: f64,
    theta_x: f64,
    theta_y: f64,
}

#[derive(Serialize)]
struct SupportForceOutput {
    support: usize,
    node: usize,
    sensor_node: usize,
    fx: f64,
    fy: f64,
}

#[derive(Serialize)]
struct ReactionOutput {
    node: usize,
    dof: &'static str,
    value: f64,
}

#[derive(Serialize)]
struct ModalOutput {
    speed: f64,
    policy: &'static str,
    solver: &'static str,
    modes: Vec<ModeOutput>,
    heavily_damped: Vec<ModeOutput>,
    overdamped: Vec<f64>,
    stability: StabilityOutput,
}

#[derive(Serialize)]
struct ModeOutput {
    damped_frequency: f64,
    natural_frequency: f64,
    damping_ratio: f64,
    log_dec: f64,
    whirl: &'static str,
    whirl_ratio: f64,
    /// Null if no support depends on frequency outside an exact model.
    support_frequency: Option<f64>,
    residual: f64,
}

#[derive(Serialize)]
struct StabilityOutput {
    /// Null if no eigenvalue was computed.
    max_real_part: Option<f64>,
    stable: bool,
    least_damped: Option<usize>,
    complete: bool,
    reliable: bool,
    residual: f64,
}

#[derive(Serialize)]
struct CampbellOutput {
    speeds: Vec<f64>,
    orders: Vec<f64>,
    policy: &'static str,
    solver: &'static str,
    branches: Vec<BranchOutput>,
    critical_speeds: Vec<CriticalSpeedOutput>,
    stability_threshold: Option<f64>,
    stable: Vec<bool>,
    /// Null at a speed without any eigenvalue.
    max_real_part: Vec<Option<f64>>,
}

/// One tracked branch; null where the branch has no mode (its mode turned overdamped).
#[derive(Serialize)]
struct BranchOutput {
    whirl: &'static str,
    damped_frequency: Vec<Option<f64>>,
    log_dec: Vec<Option<f64>>,
    damping_ratio: Vec<Option<f64>>,
    whirl_per_speed: Vec<&'static str>,
    whirl_ratio: Vec<Option<f64>>,
}

#[derive(Serialize)]
struct CriticalSpeedOutput {
    branch: usize,
    order: f64,
    speed: f64,
    frequency: f64,
    whirl: &'static str,
    whirl_ratio: f64,
    refined: bool,
    accuracy: f64,
}

#[derive(Serialize)]
struct UnbalanceOutput {
    /// The model file, as given on the command line.
    model: String,
    speeds: Vec<f64>,
    unbalances: Vec<UnbalanceItemOutput>,
    damping: Option<DampingOutput>,
    nodes: Vec<ResponseNodeOutput>,
}

#[derive(Serialize)]
struct UnbalanceItemOutput {
    node: usize,
    magnitude: f64,
    phase: f64,
}

#[derive(Serialize)]
struct DampingOutput {
    eta: f64,
    beta: f64,
    /// `"structural"` or `"with_supports_at"`.
    basis: &'static str,
    /// The frequency of `"with_supports_at"` [rad/s], else null.
    basis_frequency: Option<f64>,
}

#[derive(Serialize)]
struct ResponseNodeOutput {
    node: usize,
    z: f64,
    x: BodeOutput,
    y: BodeOutput,
    orbit: OrbitOutput,
}

/// `q(t) = amplitude cos(Ωt + phase)` at each speed.
#[derive(Serialize)]
struct BodeOutput {
    amplitude: Vec<f64>,
    phase: Vec<f64>,
}

/// The orbit ellipse at each speed.
#[derive(Serialize)]
struct OrbitOutput {
    major: Vec<f64>,
    minor: Vec<f64>,
    orientation: Vec<f64>,
    forward_radius: Vec<f64>,
    backward_radius: Vec<f64>,
    whirl: Vec<&'static str>,
}

#[derive(Serialize)]
struct TransientOutput {
    /// The model file, as given on the command line.
    model: String,
    speed: f64,
    time_step: f64,
    /// Time step × decimation.
    sample_interval: f64,
    revolutions: f64,
    discarded_revolutions: f64,
    steps_per_revolution: usize,
    decimation: usize,
    dynamics: String,
    #[serde(rename = "static")]
    static_model: String,
    start: String,
    sample_count: usize,
    /// The bin spacing of the spectra [rad/s].
    frequency_resolution: f64,
    /// With `--samples`, else null.
    times: Option<Vec<f64>>,
    nodes: Vec<TransientNodeOutput>,
}

#[derive(Serialize)]
struct TransientNodeOutput {
    node: usize,
    z: f64,
    static_displacement: [f64; 2],
    orbit: TimeOrbitOutput,
    x: SpectrumOutput,
    y: SpectrumOutput,
    /// With `--samples`, else null.
    samples: Option<SamplesOutput>,
}

/// [`Orbit`]: the extent of the recorded motion.
#[derive(Serialize)]
struct TimeOrbitOutput {
    centre: [f64; 2],
    peak_to_peak: [f64; 2],
    max_radius: f64,
}

/// The Hann spectrum of one direction.
#[derive(Serialize)]
struct SpectrumOutput {
    /// Null without content above DC.
    dominant: Option<PeakOutput>,
    /// Null if |W| lies above the Nyquist frequency of the samples.
    amplitude_1x: Option<f64>,
    /// Null likewise.
    ratio_1x: Option<f64>,
}

#[derive(Serialize)]
struct PeakOutput {
    frequency: f64,
    interpolated_frequency: f64,
    amplitude: f64,
}

#[derive(Serialize)]
struct SamplesOutput {
    x: Vec<f64>,
    y: Vec<f64>,
}

/// Two numbers `[x, y]` at `key`.
fn pair(key: &str, [x, y]: [f64; 2]) -> Result<[f64; 2], NonFinite> {
    Ok([num(&format!("{key}[0]"), x)?, num(&format!("{key}[1]"), y)?])
}

fn static_output(
    rotor: &Rotor,
    frozen_at: Option<f64>,
    solution: &StaticSolution,
) -> Result<StaticOutput, NonFinite> {
    let nodes = solution
        .displacements
        .iter()
        .zip(rotor.node_positions())
        .enumerate()
        .map(|(node, (q, &z))| {
            let at = |field: &str| format!("nodes[{node}].{field}");
            Ok(NodeOutput {
                node,
                z: num(&at("z"), z)?,
                x: num(&at("x"), q[0])?,
                y: num(&at("y"), q[1])?,
                axial: num(&at("axial"), q[2])?,
                theta_x: num(&at("theta_x"), q[3])?,
                theta_y: num(&at("theta_y"), q[4])?,
            })
        })
        .collect::<Result<_, _>>()?;
    let support_forces = solution
        .support_forces
        .iter()
        .zip(rotor.supports())
        .enumerate()
        .map(|(support, (f, at))| {
            Ok(SupportForceOutput {
                support,
                node: at.node,
                sensor_node: at.sensor_node,
                fx: num(&format!("support_forces[{support}].fx"), f[0])?,
                fy: num(&format!("support_forces[{support}].fy"), f[1])?,
            })
        })
        .collect::<Result<_, _>>()?;
    let constraint_reactions = solution
        .constraint_reactions
        .iter()
        .enumerate()
        .map(|(i, r)| {
            Ok(ReactionOutput {
                node: r.node,
                dof: r.dof.name(),
                value: num(&format!("constraint_reactions[{i}].value"), r.value)?,
            })
        })
        .collect::<Result<_, _>>()?;
    let [gx, gy, gz] = rotor.gravity();
    Ok(StaticOutput {
        support_model: if frozen_at.is_some() {
            "frozen_at"
        } else {
            "consistent"
        },
        frozen_at: opt("frozen_at", frozen_at)?,
        total_mass: num("total_mass", rotor.total_mass())?,
        gravity: [
            num("gravity[0]", gx)?,
            num("gravity[1]", gy)?,
            num("gravity[2]", gz)?,
        ],
        nodes,
        support_forces,
        constraint_reactions,
        condition: num("condition", solution.condition)?,
    })
}

/// The modes at `key` (`modes`, `heavily_damped`).
fn mode_outputs(key: &str, modes: &[rotordyn::Mode]) -> Result<Vec<ModeOutput>, NonFinite> {
    modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let at = |field: &str| format!("{key}[{i}].{field}");
            Ok(ModeOutput {
                damped_frequency: num(&at("damped_frequency"), m.damped_frequency)?,
                natural_frequency: num(&at("natural_frequency"), m.natural_frequency)?,
                damping_ratio: num(&at("damping_ratio"), m.damping_ratio)?,
                log_dec: num(&at("log_dec"), m.log_dec)?,
                whirl: m.whirl.name(),
                whirl_ratio: num(&at("whirl_ratio"), m.whirl_ratio)?,
                support_frequency: opt(&at("support_frequency"), m.support_frequency)?,
                residual: num(&at("residual"), m.residual)?,
            })
        })
        .collect()
}

fn modal_output(policy: Policy, solution: &ModalSolution) -> Result<ModalOutput, NonFinite> {
    let stability = &solution.stability;
    Ok(ModalOutput {
        speed: num("speed", solution.speed)?,
        policy: policy.name(),
        solver: solution.solver.name(),
        modes: mode_outputs("modes", &solution.modes)?,
        heavily_damped: mode_outputs("heavily_damped", &solution.heavily_damped)?,
        overdamped: nums("overdamped", &solution.overdamped)?,
        stability: StabilityOutput {
            max_real_part: max_real_part("stability.max_real_part", stability.max_real_part)?,
            stable: stability.stable,
            least_damped: stability.least_damped,
            complete: stability.complete,
            reliable: stability.reliable,
            residual: num("stability.residual", stability.residual)?,
        },
    })
}

/// The values of a branch at `key` at each speed: null where the branch has no mode (`present`
/// false, the library's NaN), else finite.
fn branch_values(
    key: &str,
    values: &[f64],
    present: &[bool],
) -> Result<Vec<Option<f64>>, NonFinite> {
    values
        .iter()
        .zip(present)
        .enumerate()
        .map(|(s, (&v, &present))| present.then(|| num(&format!("{key}[{s}]"), v)).transpose())
        .collect()
}

fn campbell_output(
    orders: &[f64],
    policy: Policy,
    diagram: &CampbellDiagram,
) -> Result<CampbellOutput, NonFinite> {
    let branches = diagram
        .branches
        .iter()
        .enumerate()
        .map(|(i, b)| {
            // The library marks a speed where the branch has no mode by NaN.
            let present: Vec<bool> = b.damped_frequency.iter().map(|w| !w.is_nan()).collect();
            let at = |field: &str| format!("branches[{i}].{field}");
            Ok(BranchOutput {
                whirl: b.whirl.name(),
                damped_frequency: branch_values(
                    &at("damped_frequency"),
                    &b.damped_frequency,
                    &present,
                )?,
                log_dec: branch_values(&at("log_dec"), &b.log_dec, &present)?,
                damping_ratio: branch_values(&at("damping_ratio"), &b.damping_ratio, &present)?,
                whirl_per_speed: b.whirl_per_speed.iter().map(|w| w.name()).collect(),
                whirl_ratio: branch_values(&at("whirl_ratio"), &b.whirl_ratio, &present)?,
            })
        })
        .collect::<Result<_, _>>()?;
    let critical_speeds = diagram
        .critical_speeds
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let at = |field: &str| format!("critical_speeds[{i}].{field}");
            Ok(CriticalSpeedOutput {
                branch: c.branch,
                order: num(&at("order"), c.order)?,
                speed: num(&at("speed"), c.speed)?,
                frequency: num(&at("frequency"), c.frequency)?,
                whirl: c.whirl.name(),
                whirl_ratio: num(&at("whirl_ratio"), c.whirl_ratio)?,
                refined: c.refined,
                accuracy: num(&at("accuracy"), c.accuracy)?,
            })
        })
        .collect::<Result<_, _>>()?;
    Ok(CampbellOutput {
        speeds: nums("speeds", &diagram.speeds)?,
        orders: nums("orders", orders)?,
        policy: policy.name(),
        solver: diagram.solver.name(),
        branches,
        critical_speeds,
        stability_threshold: opt("stability_threshold", diagram.stability_threshold)?,
        stable: diagram.stable.clone(),
        max_real_part: diagram
            .max_real_part
            .iter()
            .enumerate()
            .map(|(s, &v)| max_real_part(&format!("max_real_part[{s}]"), v))
            .collect::<Result<_, _>>()?,
    })
}

/// The Bode data at `key` of one DOF: `amplitudes[s]` at each speed.
fn bode_output(key: &str, amplitudes: &[Complex64]) -> Result<BodeOutput, NonFinite> {
    let amplitude: Vec<f64> = amplitudes.iter().map(|q| q.norm()).collect();
    let phase: Vec<f64> = amplitudes.iter().map(|q| q.arg()).collect();
    Ok(BodeOutput {
        amplitude: nums(&format!("{key}.amplitude"), &amplitude)?,
        phase: nums(&format!("{key}.phase"), &phase)?,
    })
}

fn response_node_output(
    rotor: &Rotor,
    k: usize,
    node: usize,
    responses: &[Vec<Complex64>],
) -> Result<ResponseNodeOutput, NonFinite> {
    let dof = |d: Dof| -> Vec<Complex64> { responses.iter().map(|q| q[d.global(node)]).collect() };
    let (x, y) = (dof(Dof::X), dof(Dof::Y));
    let ellipses: Vec<Ellipse> = x
        .iter()
        .zip(&y)
        .map(|(&x, &y)| Ellipse::from_amplitudes(x, y))
        .collect();
    let at = |field: &str| format!("nodes[{k}].{field}");
    let field = |name: &str, f: fn(&Ellipse) -> f64| {
        let values: Vec<f64> = ellipses.iter().map(f).collect();
        nums(&at(&format!("orbit.{name}")), &values)
    };
    Ok(ResponseNodeOutput {
        node,
        z: num(&at("z"), rotor.node_positions()[node])?,
        x: bode_output(&at("x"), &x)?,
        y: bode_output(&at("y"), &y)?,
        orbit: OrbitOutput {
            major: field("major", |e| e.major)?,
            minor: field("minor", |e| e.minor)?,
            orientation: field("orientation", |e| e.orientation)?,
            forward_radius: field("forward_radius", |e| e.forward_radius)?,
            backward_radius: field("backward_radius", |e| e.backward_radius)?,
            // The amplitudes are those of e^{jΩt}, Ω the signed spin: the ellipse's sense is
            // relative to the spin (forward: turning with it), for either sign of Ω.
            whirl: ellipses.iter().map(|e| e.whirl.name()).collect(),
        },
    })
}

#[derive(Serialize)]
struct SensitivityOutput {
    /// The model file, as given on the command line.
    model: String,
    speed: f64,
    damping: Option<DampingOutput>,
    /// The closed loop's stability (modal analysis with the same damping; `complete` false if
    /// the model is large enough for the shift-invert solver, which sees the lowest modes only).
    closed_loop_stable: bool,
    closed_loop_complete: bool,
    closed_loop_max_real_part: Option<f64>,
    /// The worst zone over the axes, or null if the closed loop is unstable (ISO 14839-3 does
    /// not apply).
    zone: Option<&'static str>,
    frequencies: Vec<f64>,
    axes: Vec<SensitivityAxisOutput>,
}

#[derive(Serialize)]
struct SensitivityAxisOutput {
    support: usize,
    node: usize,
    sensor_node: usize,
    axis: &'static str,
    peak: f64,
    peak_db: f64,
    peak_frequency: f64,
    /// Null if the closed loop is unstable.
    zone: Option<&'static str>,
    phase_margins: Vec<MarginOutput>,
    gain_margins: Vec<MarginOutput>,
    /// |S| and arg S [deg] per frequency.
    magnitude: Vec<f64>,
    phase_deg: Vec<f64>,
}

/// A crossing of L: its frequency [rad/s] and margin (phase [deg] or gain factor).
#[derive(Serialize)]
struct MarginOutput {
    frequency: f64,
    margin: f64,
}

fn sensitivity_output(
    model: &Path,
    speed: f64,
    frequencies: &[f64],
) -> Result<SensitivityOutput, Failure> {
    let (file, rotor) = load(model)?;
    if !rotor
        .supports()
        .iter()
        .any(|s| s.support.dynamics().is_some())
    {
        return Err(Failure::Input(format!(
            "{}: the model has no [[magnetic_bearing]]: no control loop to analyse",
            model.display()
        )));
    }
    let what = "sensitivity analysis";
    let analysis_error = analysis(what, model);
    let damping = file.rayleigh_damping(&rotor).map_err(&analysis_error)?;
    let c = damping
        .map(|(d, basis)| d.matrix(&rotor, basis))
        .transpose()
        .map_err(&analysis_error)?;
    let mut sensitivity = Sensitivity::new(&rotor, speed).map_err(&analysis_error)?;
    let mut modal = Modal::new(&rotor).speed(speed);
    if let Some(c) = &c {
        sensitivity = sensitivity.damping(c).map_err(&analysis_error)?;
        modal = modal.damping(c);
    }
    let solution = sensitivity.solve(frequencies).map_err(&analysis_error)?;
    let stability = modal.solve().map_err(&analysis_error)?.stability;
    let zone = |z: rotordyn::analysis::Zone| stability.stable.then_some(z.name());
    let margins = |key: &str, list: &[rotordyn::analysis::Crossing]| {
        list.iter()
            .enumerate()
            .map(|(i, c)| {
                Ok(MarginOutput {
                    frequency: num(&format!("{key}[{i}].frequency"), c.frequency)?,
                    margin: num(&format!("{key}[{i}].margin"), c.margin)?,
                })
            })
            .collect::<Result<Vec<_>, NonFinite>>()
    };
    let output = || -> Result<SensitivityOutput, NonFinite> {
        Ok(SensitivityOutput {
            model: model.display().to_string(),
            speed,
            damping: damping.map(damping_output).transpose()?,
            closed_loop_stable: stability.stable,
            closed_loop_complete: stability.complete,
            closed_loop_max_real_part: max_real_part(
                "closed_loop_max_real_part",
                stability.max_real_part,
            )?,
            zone: zone(solution.zone()),
            frequencies: nums("frequencies", frequencies)?,
            axes: solution
                .axes
                .iter()
                .enumerate()
                .map(|(k, a)| {
                    let key = format!("axes[{k}]");
                    Ok(SensitivityAxisOutput {
                        support: a.support,
                        node: a.node,
                        sensor_node: a.sensor_node,
                        axis: a.axis.name(),
                        peak: num(&format!("{key}.peak"), a.peak)?,
                        peak_db: num(&format!("{key}.peak_db"), a.peak_db())?,
                        peak_frequency: a.peak_frequency,
                        zone: zone(a.zone),
                        phase_margins: margins(&format!("{key}.phase_margins"), &a.phase_margins)?,
                        gain_margins: margins(&format!("{key}.gain_margins"), &a.gain_margins)?,
                        magnitude: a.sensitivity.iter().map(|s| s.norm()).collect(),
                        phase_deg: a.sensitivity.iter().map(|s| s.arg().to_degrees()).collect(),
                    })
                })
                .collect::<Result<_, _>>()?,
        })
    };
    output().map_err(non_finite(what, model))
}

fn damping_output(
    (damping, basis): (RayleighDamping, RayleighBasis),
) -> Result<DampingOutput, NonFinite> {
    let (name, frequency) = match basis {
        RayleighBasis::WithSupportsAt { frequency } => ("with_supports_at", Some(frequency)),
        _ => ("structural", None),
    };
    Ok(DampingOutput {
        eta: num("damping.eta", damping.eta)?,
        beta: num("damping.beta", damping.beta)?,
        basis: name,
        basis_frequency: opt("damping.basis_frequency", frequency)?,
    })
}

/// The nodes reported by default: those of the unbalances, disks and supports (actuators and
/// sensors), in increasing order.
fn default_nodes(rotor: &Rotor, unbalance: &UnbalanceLoad) -> Vec<usize> {
    let mut nodes: Vec<usize> = unbalance
        .unbalances()
        .iter()
        .map(|u| u.node)
        .chain(rotor.disks().iter().map(|d| d.node))
        .chain(
            rotor
                .supports()
                .iter()
                .flat_map(|s| [s.node, s.sensor_node]),
        )
        .collect();
    nodes.sort_unstable();
    nodes.dedup();
    nodes
}

/// A model file error, prefixed with the file's name: an input error.
fn in_file(model: &Path) -> impl Fn(rotordyn::Error) -> Failure + Copy + '_ {
    move |e| Failure::Input(format!("{}: {e}", model.display()))
}

/// The `--node` options, checked against the rotor, or `default()` without any.
fn output_nodes(
    rotor: &Rotor,
    requested: &[usize],
    default: impl FnOnce() -> Vec<usize>,
) -> Result<Vec<usize>, Failure> {
    if requested.is_empty() {
        return Ok(default());
    }
    requested
        .iter()
        .map(|&k| rotor.node_at(k, "--node"))
        .collect::<rotordyn::Result<_>>()
        .map_err(|e| Failure::Input(e.to_string()))
}

fn unbalance_output(
    model: &Path,
    speeds: &[f64],
    requested: &[usize],
) -> Result<UnbalanceOutput, Failure> {
    let (file, rotor) = load(model)?;
    let in_file = in_file(model);
    let unbalance = file
        .unbalance_load(&rotor)
        .map_err(in_file)?
        .ok_or_else(|| {
            Failure::Input(format!(
                "{}: the model has no [[unbalance]]: nothing to respond to",
                model.display()
            ))
        })?;
    let nodes = output_nodes(&rotor, requested, || default_nodes(&rotor, &unbalance))?;
    let what = "unbalance response";
    let analysis_error = analysis(what, model);
    // The damping ratios' modal analysis runs here: an analysis, not the file's validity.
    let damping = file.rayleigh_damping(&rotor).map_err(&analysis_error)?;
    let mut response = HarmonicResponse::new(&rotor).map_err(&analysis_error)?;
    if let Some((damping, basis)) = damping {
        let c = damping.matrix(&rotor, basis).map_err(&analysis_error)?;
        response = response.damping(&c).map_err(&analysis_error)?;
    }
    let responses = response
        .unbalance_sweep(&unbalance, speeds)
        .map_err(&analysis_error)?;
    let output = || -> Result<UnbalanceOutput, NonFinite> {
        Ok(UnbalanceOutput {
            model: model.display().to_string(),
            speeds: nums("speeds", speeds)?,
            unbalances: unbalance
                .unbalances()
                .iter()
                .enumerate()
                .map(|(i, u)| {
                    Ok(UnbalanceItemOutput {
                        node: u.node,
                        magnitude: num(&format!("unbalances[{i}].magnitude"), u.magnitude)?,
                        phase: num(&format!("unbalances[{i}].phase"), u.phase)?,
                    })
                })
                .collect::<Result<_, _>>()?,
            damping: damping.map(damping_output).transpose()?,
            nodes: nodes
                .iter()
                .enumerate()
                .map(|(k, &node)| response_node_output(&rotor, k, node, &responses))
                .collect::<Result<_, _>>()?,
        })
    };
    output().map_err(non_finite(what, model))
}

/// The message of a failed time response; a divergence names its node and direction and hints
/// at the likely cause, for the model at hand.
fn transient_error(model: &Path, rotor: &Rotor, dynamics: Dynamics, e: rotordyn::Error) -> Failure {
    let message = format!("transient response of {}: {e}", model.display());
    let rotordyn::Error::Diverged { dof, .. } = e else {
        return Failure::Analysis(message);
    };
    let place = if dof < rotor.n_dofs() {
        let (node, d) = Dof::of_global(dof);
        format!("node {node}, {}", d.name())
    } else {
        format!("internal support state {}", dof - rotor.n_dofs())
    };
    let magnetic = rotor
        .supports()
        .iter()
        .any(|s| s.support.dynamics().is_some());
    let hint = match (magnetic, dynamics) {
        (true, Dynamics::Exact) => {
            "the exact closed loop is unstable at this speed (see `rotordyn modal`); try \
             `--dynamics frozen`, the paper's support coefficients frozen at the speed"
        }
        (true, Dynamics::Frozen) => {
            "the rotor on the frozen support coefficients is unstable at this speed (see \
             `rotordyn modal --policy running-speed`)"
        }
        (false, _) => {
            "the rotor is unstable at this speed, or its response exceeds 1 m: see `rotordyn \
             modal` for a mode with a negative damping ratio, and check the bearings' damping \
             and cross-coupled stiffness, the [rayleigh_damping] and the unbalances; if the \
             rotor is stable there, try a smaller time step (more --steps-per-rev)"
        }
    };
    Failure::Analysis(format!("{message} ({place}): {hint}"))
}

/// The Hann spectrum at `key` of one recorded direction, its mean (the static part) removed.
fn spectrum_output(
    key: &str,
    samples: &[f64],
    interval: f64,
    speed: f64,
) -> rotordyn::Result<Result<SpectrumOutput, NonFinite>> {
    let spectrum = Spectrum::of_zero_mean(samples, interval, Window::Hann)?;
    let output = || {
        let peak = |p: Peak| -> Result<PeakOutput, NonFinite> {
            let at = |field: &str| format!("{key}.dominant.{field}");
            Ok(PeakOutput {
                frequency: num(&at("frequency"), p.frequency)?,
                interpolated_frequency: num(
                    &at("interpolated_frequency"),
                    p.interpolated_frequency,
                )?,
                amplitude: num(&at("amplitude"), p.amplitude)?,
            })
        };
        // 1X above the Nyquist frequency of the samples: not resolved, null.
        Ok(SpectrumOutput {
            dominant: spectrum.dominant().map(peak).transpose()?,
            amplitude_1x: opt(
                &format!("{key}.amplitude_1x"),
                spectrum.amplitude_at(speed.abs()).ok(),
            )?,
            ratio_1x: opt(&format!("{key}.ratio_1x"), spectrum.ratio(speed.abs()).ok())?,
        })
    };
    Ok(output())
}

fn transient_node_output(
    rotor: &Rotor,
    history: &TimeHistory,
    k: usize,
    samples: bool,
) -> rotordyn::Result<Result<TransientNodeOutput, NonFinite>> {
    let node = history.nodes[k];
    let (x, y) = (&history.x[k], &history.y[k]);
    let Orbit {
        centre,
        peak_to_peak,
        max_radius,
    } = Orbit::from_samples(x, y)?;
    let at = |field: &str| format!("nodes[{k}].{field}");
    let spectrum = |key: &str, v| spectrum_output(key, v, history.sample_interval, history.speed);
    let (x_spectrum, y_spectrum) = (spectrum(&at("x"), x)?, spectrum(&at("y"), y)?);
    let output = || {
        Ok(TransientNodeOutput {
            node,
            z: num(&at("z"), rotor.node_positions()[node])?,
            static_displacement: pair(&at("static_displacement"), history.static_displacement[k])?,
            orbit: TimeOrbitOutput {
                centre: pair(&at("orbit.centre"), centre)?,
                peak_to_peak: pair(&at("orbit.peak_to_peak"), peak_to_peak)?,
                max_radius: num(&at("orbit.max_radius"), max_radius)?,
            },
            x: x_spectrum?,
            y: y_spectrum?,
            samples: samples
                .then(|| -> Result<SamplesOutput, NonFinite> {
                    Ok(SamplesOutput {
                        x: nums(&at("samples.x"), x)?,
                        y: nums(&at("samples.y"), y)?,
                    })
                })
                .transpose()?,
        })
    };
    Ok(output())
}

/// The number of samples per history a `transient` records, as the library counts them: the
/// steps from the first at or after the discarded revolutions to the last, every `decimation`-th
/// (steps and discarded steps rounded to whole steps).
fn recorded_samples(
    revolutions: f64,
    discard: f64,
    steps_per_rev: usize,
    decimation: usize,
) -> u64 {
    // Both at most MAX_STEPS (checked before): exact in f64 and u64.
    let steps = (revolutions * steps_per_rev as f64).round().max(1.0) as u64;
    let discarded = (discard * steps_per_rev as f64).round() as u64;
    let decimation = decimation as u64;
    let first = discarded.div_ceil(decimation);
    let last = steps / decimation;
    (last + 1).saturating_sub(first)
}

/// The checks of the `transient` options that need no model, with the documented messages.
fn check_transient_options(args: &TransientArgs, discard: f64) -> Result<(), Failure> {
    if args.speed == 0.0 {
        return Err(Failure::Input(
            "--speed 0: a transient needs a spin speed other than 0 (its time step is one \
             revolution over --steps-per-rev)"
                .into(),
        ));
    }
    if discard >= args.revolutions {
        return Err(Failure::Input(format!(
            "--discard {}: discarded revolutions = {}: must be less than the revolutions run \
             (--revolutions {})",
            Compact(discard),
            Compact(discard),
            Compact(args.revolutions)
        )));
    }
    let steps = args.revolutions * args.steps_per_rev as f64;
    if steps > MAX_STEPS {
        return Err(Failure::Input(format!(
            "--revolutions {}: {steps:e} time steps is too many (at most {MAX_STEPS:e}: fewer \
             revolutions or steps per revolution)",
            Compact(args.revolutions)
        )));
    }
    let samples = recorded_samples(
        args.revolutions,
        discard,
        args.steps_per_rev,
        args.decimation,
    );
    if samples < MIN_SAMPLES {
        return Err(Failure::Input(format!(
            "--revolutions {} --discard {} --steps-per-rev {} --decimation {}: {samples} \
             recorded samples per history; a transient needs at least {MIN_SAMPLES} recorded \
             samples (the Hann window's minimum): more revolutions or steps per revolution, \
             fewer discarded revolutions or a smaller --decimation",
            Compact(args.revolutions),
            Compact(discard),
            args.steps_per_rev,
            args.decimation
        )));
    }
    Ok(())
}

fn transient_output(args: &TransientArgs) -> Result<TransientOutput, Failure> {
    let model = &args.model;
    let discard = args.discard.unwrap_or(args.revolutions / 2.0);
    check_transient_options(args, discard)?;
    let (file, rotor) = load(model)?;
    let in_file = in_file(model);
    let unbalance = file.unbalance_load(&rotor).map_err(in_file)?;
    let thermal = file.thermal_load(&rotor).map_err(in_file)?;
    let nodes = output_nodes(&rotor, &args.nodes, || {
        let mut disks: Vec<usize> = rotor.disks().iter().map(|d| d.node).collect();
        disks.sort_unstable();
        disks.dedup();
        if disks.is_empty() {
            (0..rotor.n_nodes()).collect()
        } else {
            disks
        }
    })?;
    let samples = recorded_samples(
        args.revolutions,
        discard,
        args.steps_per_rev,
        args.decimation,
    );
    let recorded = samples as f64 * 2.0 * nodes.len() as f64;
    if recorded > MAX_RECORDED {
        return Err(Failure::Input(format!(
            "--revolutions {}: recording {recorded:e} numbers ({samples} samples of x and y at \
             {} nodes) is too many (at most {MAX_RECORDED:e}: fewer revolutions, steps per \
             revolution or nodes, more discarded revolutions or --decimation)",
            Compact(args.revolutions),
            nodes.len()
        )));
    }
    let analysis_error = |e| transient_error(model, &rotor, args.dynamics, e);
    // The damping ratios' modal analysis runs here: an analysis, not the file's validity.
    let damping = file.damping_matrix(&rotor).map_err(analysis_error)?;
    let mut response = TimeResponse::new(&rotor, args.speed)
        .support_dynamics(match args.dynamics {
            Dynamics::Exact => SupportDynamics::Exact,
            Dynamics::Frozen => SupportDynamics::Frozen,
        })
        .static_support_model(match args.static_model {
            StaticModel::Consistent => StaticSupportModel::Consistent,
            StaticModel::Frozen => StaticSupportModel::FrozenAt {
                frequency: args.speed.abs(),
            },
        })
        .start(match args.start {
            Start::Rest => TransientStart::Rest,
            Start::SteadyState => TransientStart::SteadyState,
        })
        .steps_per_revolution(args.steps_per_rev)
        .revolutions(args.revolutions)
        .discard_revolutions(discard)
        .decimation(args.decimation)
        .output_nodes(nodes);
    if let Some(unbalance) = unbalance {
        response = response.unbalance(unbalance);
    }
    if let Some(thermal) = thermal {
        response = response.thermal(thermal);
    }
    if let Some(c) = damping {
        response = response.damping(c);
    }
    let time_step = response.step_size().map_err(analysis_error)?;
    let history = response.run().map_err(analysis_error)?;
    let sample_count = history.times.len();
    let nodes = (0..history.nodes.len())
        .map(|k| transient_node_output(&rotor, &history, k, args.samples))
        .collect::<rotordyn::Result<Vec<_>>>()
        .map_err(analysis_error)?;
    let output = || -> Result<TransientOutput, NonFinite> {
        Ok(TransientOutput {
            model: model.display().to_string(),
            speed: num("speed", args.speed)?,
            time_step: num("time_step", time_step)?,
            sample_interval: num("sample_interval", history.sample_interval)?,
            revolutions: num("revolutions", args.revolutions)?,
            discarded_revolutions: num("discarded_revolutions", discard)?,
            steps_per_revolution: args.steps_per_rev,
            decimation: args.decimation,
            dynamics: cli_name(args.dynamics),
            static_model: cli_name(args.static_model),
            start: cli_name(args.start),
            sample_count,
            frequency_resolution: num(
                "frequency_resolution",
                std::f64::consts::TAU / (sample_count as f64 * history.sample_interval),
            )?,
            times: args
                .samples
                .then(|| nums("times", &history.times))
                .transpose()?,
            nodes: nodes.into_iter().collect::<Result<_, _>>()?,
        })
    };
    output().map_err(non_finite("transient response", model))
}

// --- Running ----------------------------------------------------------------------------------

/// Reads and builds the model; the message names the file. Its errors are input errors.
fn load(path: &Path) -> Result<(ModelFile, Rotor), Failure> {
    let describe = |e: rotordyn::Error| {
        Failure::Input(match e {
            // Already names the path.
            rotordyn::Error::Io { .. } => e.to_string(),
            _ => format!("{}: {e}", path.display()),
        })
    };
    let file = ModelFile::from_path(path).map_err(describe)?;
    let rotor = file.build().map_err(describe)?;
    Ok((file, rotor))
}

/// The result of one subcommand, as written to stdout.
#[derive(Serialize)]
#[serde(untagged)]
enum Output {
    Static(StaticOutput),
    Modal(ModalOutput),
    Campbell(CampbellOutput),
    Unbalance(UnbalanceOutput),
    Transient(TransientOutput),
    Sensitivity(SensitivityOutput),
}

/// Runs the command: its output, or what went wrong.
fn run(command: &Command) -> Result<Output, Failure> {
    Ok(match command {
        Command::Static { model, frozen_at } => {
            let (_, rotor) = load(model)?;
            let support_model = match frozen_at {
                Some(frequency) => StaticSupportModel::FrozenAt {
                    frequency: *frequency,
                },
                None => StaticSupportModel::Consistent,
            };
            let what = "static analysis";
            let solution = Statics::new(&rotor)
                .support_model(support_model)
                .solve()
                .map_err(analysis(what, model))?;
            Output::Static(
                static_output(&rotor, *frozen_at, &solution).map_err(non_finite(what, model))?,
            )
        }
        Command::Modal {
            model,
            speed,
            modes,
            policy,
            solver,
        } => {
            let (_, rotor) = load(model)?;
            let what = "modal analysis";
            let solution = Modal::new(&rotor)
                .speed(*speed)
                .modes(*modes)
                .policy(policy.library())
                .solver(solver.library())
                .solve()
                .map_err(analysis(what, model))?;
            Output::Modal(modal_output(*policy, &solution).map_err(non_finite(what, model))?)
        }
        Command::Campbell {
            model,
            speeds,
            orders,
            modes,
            policy,
            solver,
        } => {
            let (_, rotor) = load(model)?;
            let what = "campbell analysis";
            let diagram = Campbell::new(&rotor)
                .speeds(speeds.0.clone())
                .orders(orders)
                .modes(*modes)
                .policy(policy.library())
                .solver(solver.library())
                .solve()
                .map_err(analysis(what, model))?;
            Output::Campbell(
                campbell_output(orders, *policy, &diagram).map_err(non_finite(what, model))?,
            )
        }
        Command::Unbalance {
            model,
            speeds,
            nodes,
        } => Output::Unbalance(unbalance_output(model, &speeds.0, nodes)?),
        Command::Transient(args) => Output::Transient(transient_output(args)?),
        Command::Sensitivity {
            model,
            speed,
            frequencies,
        } => Output::Sensitivity(sensitivity_output(model, *speed, &frequencies.0)?),
    })
}

/// Writes the output as pretty JSON and a newline to stdout, all at once: serialized first,
/// so that a failure leaves stdout empty.
fn print(output: &Output) -> Result<(), Failure> {
    let mut json = serde_json::to_vec_pretty(output)
        .map_err(|e| Failure::Analysis(format!("cannot write the results: {e}")))?;
    json.push(b'\n');
    let mut out = std::io::stdout().lock();
    out.write_all(&json)
        .and_then(|()| out.flush())
        .map_err(|e| Failure::Analysis(format!("cannot write the results: {e}")))
}

fn main() -> ExitCode {
    // Usage errors, --help and --version: clap prints and exits (2 for errors).
    let cli = Cli::parse();
    match run(&cli.command).and_then(|output| print(&output)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            // Nothing more to do if stderr is gone too.
            let message = compact_numbers(failure.message());
            let _ = writeln!(std::io::stderr(), "rotordyn: {message}");
            ExitCode::from(failure.exit_code())
        }
    }
}
