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
//! Exit codes: 0 on success, 1 for a model file or analysis error (`rotordyn: <message>` on
//! stderr), 2 for a usage error (clap's message on stderr). Nothing is written to stdout unless
//! the analysis succeeded.

use clap::{Args, Parser, Subcommand, ValueEnum};
use num_complex::Complex64;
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
        #[arg(long, value_name = "W", value_parser = finite_number, allow_hyphen_values = true)]
        speed: f64,
        /// Number of lowest oscillatory modes to report.
        #[arg(long, value_name = "N", default_value_t = 12, value_parser = at_least_one)]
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
        #[arg(long, value_name = "N", default_value_t = 6, value_parser = at_least_one)]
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
    #[arg(long, value_name = "W", value_parser = finite_number, allow_hyphen_values = true)]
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

/// The speeds of a `--speeds` range [rad/s].
#[derive(Debug, Clone)]
struct Speeds(Vec<f64>);

/// `START:STOP:N`: N equally spaced speeds from START to STOP, both included.
fn speed_range(text: &str) -> Result<Speeds, String> {
    let parts: Vec<&str> = text.split(':').collect();
    let [start, stop, n] = parts[..] else {
        return Err(format!(
            "`{text}` is not START:STOP:N (three fields separated by `:`, e.g. 0:1000:51)"
        ));
    };
    let number = |what: &str, field: &str| finite_number(field).map_err(|e| format!("{what} {e}"));
    let (start, stop) = (number("START", start)?, number("STOP", stop)?);
    let n = match n.trim().parse::<usize>() {
        Ok(n) if n >= 1 => n,
        _ => return Err(format!("N `{n}` is not an integer >= 1")),
    };
    if n > MAX_SPEEDS {
        return Err(format!("N = {n} speeds is too many (at most {MAX_SPEEDS})"));
    }
    if n == 1 {
        return Ok(Speeds(vec![start]));
    }
    if start >= stop {
        return Err(format!(
            "START ({start}) must be less than STOP ({stop}) when N > 1"
        ));
    }
    let step = (stop - start) / (n - 1) as f64;
    if !step.is_finite() {
        return Err(format!("the range {start} to {stop} is too wide"));
    }
    Ok(Speeds(
        (0..n)
            .map(|i| {
                if i + 1 == n {
                    stop
                } else {
                    start + step * i as f64
                }
            })
            .collect(),
    ))
}

// --- Output -----------------------------------------------------------------------------------

/// A number that JSON can hold: NaN and infinities become `null` (and −0 becomes 0).
fn json_number(value: f64) -> Option<f64> {
    value.is_finite().then_some(value + 0.0)
}

fn json_numbers(values: &[f64]) -> Vec<Option<f64>> {
    values.iter().copied().map(json_number).collect()
}

#[derive(Serialize)]
struct StaticOutput {
    /// `"consistent"` or `"frozen_at"`.
    support_model: &'static str,
    /// The frequency of `--frozen-at` [rad/s], else null.
    frozen_at: Option<f64>,
    total_mass: Option<f64>,
    gravity: [Option<f64>; 3],
    nodes: Vec<NodeOutput>,
    support_forces: Vec<SupportForceOutput>,
    constraint_reactions: Vec<ReactionOutput>,
    condition: Option<f64>,
}

#[derive(Serialize)]
struct NodeOutput {
    node: usize,
    z: Option<f64>,
    x: Option<f64>,
    y: Option<f64>,
    axial: Option<f64>,
    theta_x: Option<f64>,
    theta_y: Option<f64>,
}

#[derive(Serialize)]
struct SupportForceOutput {
    support: usize,
    node: usize,
    sensor_node: usize,
    fx: Option<f64>,
    fy: Option<f64>,
}

#[derive(Serialize)]
struct ReactionOutput {
    node: usize,
    dof: &'static str,
    value: Option<f64>,
}

#[derive(Serialize)]
struct ModalOutput {
    speed: Option<f64>,
    policy: &'static str,
    solver: &'static str,
    modes: Vec<ModeOutput>,
    heavily_damped: Vec<ModeOutput>,
    overdamped: Vec<Option<f64>>,
    stability: StabilityOutput,
}

#[derive(Serialize)]
struct ModeOutput {
    damped_frequency: Option<f64>,
    natural_frequency: Option<f64>,
    damping_ratio: Option<f64>,
    log_dec: Option<f64>,
    whirl: &'static str,
    whirl_ratio: Option<f64>,
    support_frequency: Option<f64>,
    residual: Option<f64>,
}

#[derive(Serialize)]
struct StabilityOutput {
    max_real_part: Option<f64>,
    stable: bool,
    least_damped: Option<usize>,
    complete: bool,
    reliable: bool,
    residual: Option<f64>,
}

#[derive(Serialize)]
struct CampbellOutput {
    speeds: Vec<Option<f64>>,
    orders: Vec<Option<f64>>,
    policy: &'static str,
    solver: &'static str,
    branches: Vec<BranchOutput>,
    critical_speeds: Vec<CriticalSpeedOutput>,
    stability_threshold: Option<f64>,
    stable: Vec<bool>,
    max_real_part: Vec<Option<f64>>,
}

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
    order: Option<f64>,
    speed: Option<f64>,
    frequency: Option<f64>,
    whirl: &'static str,
    whirl_ratio: Option<f64>,
    refined: bool,
    accuracy: Option<f64>,
}

#[derive(Serialize)]
struct UnbalanceOutput {
    /// The model file, as given on the command line.
    model: String,
    speeds: Vec<Option<f64>>,
    unbalances: Vec<UnbalanceItemOutput>,
    damping: Option<DampingOutput>,
    nodes: Vec<ResponseNodeOutput>,
}

#[derive(Serialize)]
struct UnbalanceItemOutput {
    node: usize,
    magnitude: Option<f64>,
    phase: Option<f64>,
}

#[derive(Serialize)]
struct DampingOutput {
    eta: Option<f64>,
    beta: Option<f64>,
    /// `"structural"` or `"with_supports_at"`.
    basis: &'static str,
    /// The frequency of `"with_supports_at"` [rad/s], else null.
    basis_frequency: Option<f64>,
}

#[derive(Serialize)]
struct ResponseNodeOutput {
    node: usize,
    z: Option<f64>,
    x: BodeOutput,
    y: BodeOutput,
    orbit: OrbitOutput,
}

/// `q(t) = amplitude cos(Ωt + phase)` at each speed.
#[derive(Serialize)]
struct BodeOutput {
    amplitude: Vec<Option<f64>>,
    phase: Vec<Option<f64>>,
}

/// The orbit ellipse at each speed.
#[derive(Serialize)]
struct OrbitOutput {
    major: Vec<Option<f64>>,
    minor: Vec<Option<f64>>,
    orientation: Vec<Option<f64>>,
    forward_radius: Vec<Option<f64>>,
    backward_radius: Vec<Option<f64>>,
    whirl: Vec<&'static str>,
}

#[derive(Serialize)]
struct TransientOutput {
    /// The model file, as given on the command line.
    model: String,
    speed: Option<f64>,
    time_step: Option<f64>,
    /// Time step × decimation.
    sample_interval: Option<f64>,
    revolutions: Option<f64>,
    discarded_revolutions: Option<f64>,
    steps_per_revolution: usize,
    decimation: usize,
    dynamics: String,
    #[serde(rename = "static")]
    static_model: String,
    start: String,
    sample_count: usize,
    /// The bin spacing of the spectra [rad/s].
    frequency_resolution: Option<f64>,
    /// With `--samples`, else null.
    times: Option<Vec<Option<f64>>>,
    nodes: Vec<TransientNodeOutput>,
}

#[derive(Serialize)]
struct TransientNodeOutput {
    node: usize,
    z: Option<f64>,
    static_displacement: [Option<f64>; 2],
    orbit: TimeOrbitOutput,
    x: SpectrumOutput,
    y: SpectrumOutput,
    /// With `--samples`, else null.
    samples: Option<SamplesOutput>,
}

/// [`Orbit`]: the extent of the recorded motion.
#[derive(Serialize)]
struct TimeOrbitOutput {
    centre: [Option<f64>; 2],
    peak_to_peak: [Option<f64>; 2],
    max_radius: Option<f64>,
}

/// The Hann spectrum of one direction.
#[derive(Serialize)]
struct SpectrumOutput {
    dominant: Option<PeakOutput>,
    amplitude_1x: Option<f64>,
    ratio_1x: Option<f64>,
}

#[derive(Serialize)]
struct PeakOutput {
    frequency: Option<f64>,
    interpolated_frequency: Option<f64>,
    amplitude: Option<f64>,
}

#[derive(Serialize)]
struct SamplesOutput {
    x: Vec<Option<f64>>,
    y: Vec<Option<f64>>,
}

fn static_output(rotor: &Rotor, frozen_at: Option<f64>, solution: &StaticSolution) -> StaticOutput {
    let nodes = solution
        .displacements
        .iter()
        .zip(rotor.node_positions())
        .enumerate()
        .map(|(node, (q, &z))| NodeOutput {
            node,
            z: json_number(z),
            x: json_number(q[0]),
            y: json_number(q[1]),
            axial: json_number(q[2]),
            theta_x: json_number(q[3]),
            theta_y: json_number(q[4]),
        })
        .collect();
    let support_forces = solution
        .support_forces
        .iter()
        .zip(rotor.supports())
        .enumerate()
        .map(|(support, (f, at))| SupportForceOutput {
            support,
            node: at.node,
            sensor_node: at.sensor_node,
            fx: json_number(f[0]),
            fy: json_number(f[1]),
        })
        .collect();
    let constraint_reactions = solution
        .constraint_reactions
        .iter()
        .map(|r| ReactionOutput {
            node: r.node,
            dof: r.dof.name(),
            value: json_number(r.value),
        })
        .collect();
    StaticOutput {
        support_model: if frozen_at.is_some() {
            "frozen_at"
        } else {
            "consistent"
        },
        frozen_at,
        total_mass: json_number(rotor.total_mass()),
        gravity: rotor.gravity().map(json_number),
        nodes,
        support_forces,
        constraint_reactions,
        condition: json_number(solution.condition),
    }
}

fn modal_output(policy: Policy, solution: &ModalSolution) -> ModalOutput {
    let modes = |modes: &[rotordyn::Mode]| {
        modes
            .iter()
            .map(|m| ModeOutput {
                damped_frequency: json_number(m.damped_frequency),
                natural_frequency: json_number(m.natural_frequency),
                damping_ratio: json_number(m.damping_ratio),
                log_dec: json_number(m.log_dec),
                whirl: m.whirl.name(),
                whirl_ratio: json_number(m.whirl_ratio),
                support_frequency: m.support_frequency.and_then(json_number),
                residual: json_number(m.residual),
            })
            .collect()
    };
    let stability = &solution.stability;
    ModalOutput {
        speed: json_number(solution.speed),
        policy: policy.name(),
        solver: solution.solver.name(),
        modes: modes(&solution.modes),
        heavily_damped: modes(&solution.heavily_damped),
        overdamped: json_numbers(&solution.overdamped),
        stability: StabilityOutput {
            max_real_part: json_number(stability.max_real_part),
            stable: stability.stable,
            least_damped: stability.least_damped,
            complete: stability.complete,
            reliable: stability.reliable,
            residual: json_number(stability.residual),
        },
    }
}

fn campbell_output(orders: &[f64], policy: Policy, diagram: &CampbellDiagram) -> CampbellOutput {
    CampbellOutput {
        speeds: json_numbers(&diagram.speeds),
        orders: json_numbers(orders),
        policy: policy.name(),
        solver: diagram.solver.name(),
        branches: diagram
            .branches
            .iter()
            .map(|b| BranchOutput {
                whirl: b.whirl.name(),
                damped_frequency: json_numbers(&b.damped_frequency),
                log_dec: json_numbers(&b.log_dec),
                damping_ratio: json_numbers(&b.damping_ratio),
                whirl_per_speed: b.whirl_per_speed.iter().map(|w| w.name()).collect(),
                whirl_ratio: json_numbers(&b.whirl_ratio),
            })
            .collect(),
        critical_speeds: diagram
            .critical_speeds
            .iter()
            .map(|c| CriticalSpeedOutput {
                branch: c.branch,
                order: json_number(c.order),
                speed: json_number(c.speed),
                frequency: json_number(c.frequency),
                whirl: c.whirl.name(),
                whirl_ratio: json_number(c.whirl_ratio),
                refined: c.refined,
                accuracy: json_number(c.accuracy),
            })
            .collect(),
        stability_threshold: diagram.stability_threshold.and_then(json_number),
        stable: diagram.stable.clone(),
        max_real_part: json_numbers(&diagram.max_real_part),
    }
}

/// The Bode data of one DOF: `amplitudes[s]` at each speed.
fn bode_output(amplitudes: impl Iterator<Item = Complex64> + Clone) -> BodeOutput {
    BodeOutput {
        amplitude: amplitudes.clone().map(|q| json_number(q.norm())).collect(),
        phase: amplitudes.map(|q| json_number(q.arg())).collect(),
    }
}

fn response_node_output(
    rotor: &Rotor,
    node: usize,
    responses: &[Vec<Complex64>],
) -> ResponseNodeOutput {
    let dof = |d: Dof| responses.iter().map(move |q| q[d.global(node)]);
    let ellipses: Vec<Ellipse> = dof(Dof::X)
        .zip(dof(Dof::Y))
        .map(|(x, y)| Ellipse::from_amplitudes(x, y))
        .collect();
    let field = |f: fn(&Ellipse) -> f64| ellipses.iter().map(|e| json_number(f(e))).collect();
    ResponseNodeOutput {
        node,
        z: json_number(rotor.node_positions()[node]),
        x: bode_output(dof(Dof::X)),
        y: bode_output(dof(Dof::Y)),
        orbit: OrbitOutput {
            major: field(|e| e.major),
            minor: field(|e| e.minor),
            orientation: field(|e| e.orientation),
            forward_radius: field(|e| e.forward_radius),
            backward_radius: field(|e| e.backward_radius),
            // The amplitudes are those of e^{jΩt}, Ω the signed spin: the ellipse's sense is
            // relative to the spin (forward: turning with it), for either sign of Ω.
            whirl: ellipses.iter().map(|e| e.whirl.name()).collect(),
        },
    }
}

fn damping_output((damping, basis): (RayleighDamping, RayleighBasis)) -> DampingOutput {
    let (name, frequency) = match basis {
        RayleighBasis::WithSupportsAt { frequency } => ("with_supports_at", Some(frequency)),
        _ => ("structural", None),
    };
    DampingOutput {
        eta: json_number(damping.eta),
        beta: json_number(damping.beta),
        basis: name,
        basis_frequency: frequency.and_then(json_number),
    }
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

/// Prefixes a model error with the file's name.
fn in_file(model: &Path) -> impl Fn(rotordyn::Error) -> String + Copy + '_ {
    move |e| format!("{}: {e}", model.display())
}

/// The `--node` options, checked against the rotor, or `default()` without any.
fn output_nodes(
    rotor: &Rotor,
    requested: &[usize],
    default: impl FnOnce() -> Vec<usize>,
) -> Result<Vec<usize>, String> {
    if requested.is_empty() {
        return Ok(default());
    }
    requested
        .iter()
        .map(|&k| rotor.node_at(k, "--node"))
        .collect::<rotordyn::Result<_>>()
        .map_err(|e| e.to_string())
}

fn unbalance_output(
    model: &Path,
    speeds: &[f64],
    requested: &[usize],
) -> Result<UnbalanceOutput, String> {
    let (file, rotor) = load(model)?;
    let in_file = in_file(model);
    let unbalance = file
        .unbalance_load(&rotor)
        .map_err(in_file)?
        .ok_or_else(|| {
            format!(
                "{}: the model has no [[unbalance]]: nothing to respond to",
                model.display()
            )
        })?;
    let damping = file.rayleigh_damping(&rotor).map_err(in_file)?;
    let nodes = output_nodes(&rotor, requested, || default_nodes(&rotor, &unbalance))?;
    let analysis_error =
        |e: rotordyn::Error| format!("unbalance response of {}: {e}", model.display());
    let mut response = HarmonicResponse::new(&rotor).map_err(analysis_error)?;
    if let Some((damping, basis)) = damping {
        let c = damping.matrix(&rotor, basis).map_err(analysis_error)?;
        response = response.damping(&c).map_err(analysis_error)?;
    }
    let responses = response
        .unbalance_sweep(&unbalance, speeds)
        .map_err(analysis_error)?;
    Ok(UnbalanceOutput {
        model: model.display().to_string(),
        speeds: json_numbers(speeds),
        unbalances: unbalance
            .unbalances()
            .iter()
            .map(|u| UnbalanceItemOutput {
                node: u.node,
                magnitude: json_number(u.magnitude),
                phase: json_number(u.phase),
            })
            .collect(),
        damping: damping.map(damping_output),
        nodes: nodes
            .into_iter()
            .map(|node| response_node_output(&rotor, node, &responses))
            .collect(),
    })
}

/// The message of a failed time response; a divergence names its node and direction and hints
/// at the likely cause.
fn transient_error(model: &Path, rotor: &Rotor, dynamics: Dynamics, e: rotordyn::Error) -> String {
    let message = format!("transient response of {}: {e}", model.display());
    let rotordyn::Error::Diverged { dof, .. } = e else {
        return message;
    };
    let place = if dof < rotor.n_dofs() {
        let (node, d) = Dof::of_global(dof);
        format!("node {node}, {}", d.name())
    } else {
        format!("internal support state {}", dof - rotor.n_dofs())
    };
    let hint = match dynamics {
        Dynamics::Exact => {
            "the exact closed loop is unstable at this speed (see `rotordyn modal`); try \
             `--dynamics frozen`, the paper's support coefficients frozen at the speed"
        }
        Dynamics::Frozen => {
            "the rotor on the frozen support coefficients is unstable at this speed (see \
             `rotordyn modal --policy running-speed`)"
        }
    };
    format!("{message} ({place}): {hint}")
}

/// The Hann spectrum of one recorded direction, its mean (the static part) removed.
fn spectrum_output(samples: &[f64], interval: f64, speed: f64) -> rotordyn::Result<SpectrumOutput> {
    let spectrum = Spectrum::of_zero_mean(samples, interval, Window::Hann)?;
    let peak = |p: Peak| PeakOutput {
        frequency: json_number(p.frequency),
        interpolated_frequency: json_number(p.interpolated_frequency),
        amplitude: json_number(p.amplitude),
    };
    // 1X above the Nyquist frequency of the samples: not resolved, null.
    Ok(SpectrumOutput {
        dominant: spectrum.dominant().map(peak),
        amplitude_1x: spectrum
            .amplitude_at(speed.abs())
            .ok()
            .and_then(json_number),
        ratio_1x: spectrum.ratio(speed.abs()).ok().and_then(json_number),
    })
}

fn transient_node_output(
    rotor: &Rotor,
    history: &TimeHistory,
    k: usize,
    samples: bool,
) -> rotordyn::Result<TransientNodeOutput> {
    let node = history.nodes[k];
    let (x, y) = (&history.x[k], &history.y[k]);
    let Orbit {
        centre,
        peak_to_peak,
        max_radius,
    } = Orbit::from_samples(x, y)?;
    let spectrum = |v| spectrum_output(v, history.sample_interval, history.speed);
    Ok(TransientNodeOutput {
        node,
        z: json_number(rotor.node_positions()[node]),
        static_displacement: history.static_displacement[k].map(json_number),
        orbit: TimeOrbitOutput {
            centre: centre.map(json_number),
            peak_to_peak: peak_to_peak.map(json_number),
            max_radius: json_number(max_radius),
        },
        x: spectrum(x)?,
        y: spectrum(y)?,
        samples: samples.then(|| SamplesOutput {
            x: json_numbers(x),
            y: json_numbers(y),
        }),
    })
}

fn transient_output(args: &TransientArgs) -> Result<TransientOutput, String> {
    let model = &args.model;
    let (file, rotor) = load(model)?;
    let in_file = in_file(model);
    let unbalance = file.unbalance_load(&rotor).map_err(in_file)?;
    let thermal = file.thermal_load(&rotor).map_err(in_file)?;
    let damping = file.damping_matrix(&rotor).map_err(in_file)?;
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
    let discard = args.discard.unwrap_or(args.revolutions / 2.0);
    let steps = args.revolutions * args.steps_per_rev as f64;
    let recorded = ((args.revolutions - discard).max(0.0) * args.steps_per_rev as f64
        / args.decimation as f64
        + 1.0)
        * 2.0
        * nodes.len() as f64;
    if steps > MAX_STEPS || recorded > MAX_RECORDED {
        return Err(format!(
            "--revolutions {}: {steps:e} time steps recording {recorded:e} numbers is too much \
             (at most {MAX_STEPS:e} steps and {MAX_RECORDED:e} numbers: fewer revolutions, \
             steps per revolution or nodes, more discarded revolutions or --decimation)",
            args.revolutions
        ));
    }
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
    let analysis_error = |e| transient_error(model, &rotor, args.dynamics, e);
    let time_step = response.step_size().map_err(analysis_error)?;
    let history = response.run().map_err(analysis_error)?;
    let sample_count = history.times.len();
    Ok(TransientOutput {
        model: model.display().to_string(),
        speed: json_number(args.speed),
        time_step: json_number(time_step),
        sample_interval: json_number(history.sample_interval),
        revolutions: json_number(args.revolutions),
        discarded_revolutions: json_number(discard),
        steps_per_revolution: args.steps_per_rev,
        decimation: args.decimation,
        dynamics: cli_name(args.dynamics),
        static_model: cli_name(args.static_model),
        start: cli_name(args.start),
        sample_count,
        frequency_resolution: json_number(
            std::f64::consts::TAU / (sample_count as f64 * history.sample_interval),
        ),
        times: args.samples.then(|| json_numbers(&history.times)),
        nodes: (0..history.nodes.len())
            .map(|k| transient_node_output(&rotor, &history, k, args.samples))
            .collect::<rotordyn::Result<_>>()
            .map_err(analysis_error)?,
    })
}

// --- Running ----------------------------------------------------------------------------------

/// Reads and builds the model; the message names the file.
fn load(path: &Path) -> Result<(ModelFile, Rotor), String> {
    let describe = |e: rotordyn::Error| match e {
        // Already names the path.
        rotordyn::Error::Io { .. } => e.to_string(),
        _ => format!("{}: {e}", path.display()),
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
}

/// Runs the command: its output, or the message of what went wrong.
fn run(command: &Command) -> Result<Output, String> {
    Ok(match command {
        Command::Static { model, frozen_at } => {
            let (_, rotor) = load(model)?;
            let support_model = match frozen_at {
                Some(frequency) => StaticSupportModel::FrozenAt {
                    frequency: *frequency,
                },
                None => StaticSupportModel::Consistent,
            };
            let solution = Statics::new(&rotor)
                .support_model(support_model)
                .solve()
                .map_err(|e| format!("static analysis of {}: {e}", model.display()))?;
            Output::Static(static_output(&rotor, *frozen_at, &solution))
        }
        Command::Modal {
            model,
            speed,
            modes,
            policy,
            solver,
        } => {
            let (_, rotor) = load(model)?;
            let solution = Modal::new(&rotor)
                .speed(*speed)
                .modes(*modes)
                .policy(policy.library())
                .solver(solver.library())
                .solve()
                .map_err(|e| format!("modal analysis of {}: {e}", model.display()))?;
            Output::Modal(modal_output(*policy, &solution))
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
            let diagram = Campbell::new(&rotor)
                .speeds(speeds.0.clone())
                .orders(orders)
                .modes(*modes)
                .policy(policy.library())
                .solver(solver.library())
                .solve()
                .map_err(|e| format!("campbell analysis of {}: {e}", model.display()))?;
            Output::Campbell(campbell_output(orders, *policy, &diagram))
        }
        Command::Unbalance {
            model,
            speeds,
            nodes,
        } => Output::Unbalance(unbalance_output(model, &speeds.0, nodes)?),
        Command::Transient(args) => Output::Transient(transient_output(args)?),
    })
}

/// Writes the output as pretty JSON and a newline to stdout.
fn print(output: &Output) -> Result<(), String> {
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    serde_json::to_writer_pretty(&mut out, output)
        .map_err(|e| format!("cannot write the results: {e}"))?;
    writeln!(out)
        .and_then(|()| out.flush())
        .map_err(|e| format!("cannot write the results: {e}"))
}

fn main() -> ExitCode {
    // Usage errors, --help and --version: clap prints and exits (2 for errors).
    let cli = Cli::parse();
    match run(&cli.command).and_then(|output| print(&output)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            // Nothing more to do if stderr is gone too.
            let _ = writeln!(std::io::stderr(), "rotordyn: {message}");
            ExitCode::FAILURE
        }
    }
}
