//! `rotordyn`: runs rotordyn's analyses on a model file and prints the results as JSON.
//!
//! ```text
//! rotordyn static      MODEL [--frozen-at W]
//! rotordyn modal       MODEL --speed W [--modes N] [--policy P] [--solver S]
//! rotordyn modes       MODEL --speed W [--modes N] [--undamped] [--policy P] [--solver S] [--plot DIR]
//! rotordyn campbell    MODEL --speeds START:STOP:N [--order S]... [--modes N] [--policy P] [--solver S]
//! rotordyn unbalance   MODEL --speeds START:STOP:N [--node K]... [--probe NODE:ANGLE_DEG]...
//!                      [--operating MIN:MAX] [--plot DIR]
//! rotordyn sensitivity MODEL --speed W [--frequencies START:STOP:N]
//! rotordyn transient   MODEL --speed W --revolutions N [--node K]... [--dynamics D] [--samples] …
//! rotordyn matrices    MODEL --out DIR [--frequency W] [--speed W] [--format mtx|csv|both] [--dofs D]
//! rotordyn ucs         MODEL [--stiffness START:STOP:N] [--modes N] [--at-rest] [--plot DIR]
//! rotordyn stability   MODEL --speed W [--node K] [--q-max Q] [--power P --diameter D …]... [--plot DIR]
//! rotordyn study       SPEC --out FILE.csv [--cases START:STOP] [--threads N] [--quiet] [--plot DIR]
//! ```
//!
//! A thin layer over the library (feature `cli`): parse the arguments, read the model file
//! ([`rotordyn::ModelFile`]), run the analysis, map the result to the output structs and write
//! them to stdout. The JSON schema, units and exit codes are documented in `docs/cli.md`.
//!
//! The layout: this file holds the command line ([`Cli`], [`Command`]) and the dispatch;
//! `args` the value parsers shared by the subcommands; `output` the JSON plumbing (failures
//! and exit codes, finiteness checks, model loading, printing); and one module per subcommand
//! with its options, its output structs and its `run`.
//!
//! Exit codes (`Failure`): 0 on success; 2 when the input is rejected before any analysis
//! runs (clap's usage errors, and `rotordyn: <message>` for a model file that cannot be read
//! or is invalid and for options that do not fit the model); 1 when the analysis of a valid
//! input fails or its result is not finite (`rotordyn: <message>`). Nothing is written to
//! stdout unless the whole result is there and finite: the JSON is built, checked and
//! serialized before the first byte is written.

mod args;
mod campbell;
mod matrices;
mod modal;
mod modes;
mod output;
mod sensitivity;
mod stability;
mod statics;
mod study;
mod transient;
mod ucs;
mod unbalance;

use clap::{Parser, Subcommand};
use output::{Failure, print};
use rotordyn::error::compact_numbers;
use rotordyn::units::SpeedUnit;
use std::io::Write;
use std::process::ExitCode;

/// Rotordynamic analyses of a rotor model file (TOML, see docs/model-files.md), printed as
/// JSON to stdout. Units are SI: rad/s, m, N; speeds and frequencies may be typed with a unit
/// (8000rpm, 133Hz) and printed in one (--unit).
#[derive(Debug, Parser)]
#[command(name = "rotordyn", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Print every speed and frequency in this unit: rad/s, rpm or Hz; the JSON then begins
    /// with "units": {"speed": U, "frequency": U}. Default: rad/s, without "units". Typed
    /// values without a unit are rad/s whatever --unit says.
    #[arg(long, global = true, value_name = "UNIT", value_parser = args::output_unit)]
    unit: Option<SpeedUnit>,
}

/// The subcommands, one module each.
#[derive(Debug, Subcommand)]
enum Command {
    /// Static deflection under gravity: displacements per node, support forces, constraint
    /// reactions.
    Static(statics::StaticArgs),
    /// Damped, gyroscopic modal analysis at one spin speed.
    Modal(modal::ModalArgs),
    /// Mode shapes of the damped modes at a spin speed (or the undamped ones): normalized x, y
    /// amplitudes and the orbit at every node, and with --plot their 2-D and 3-D figures.
    Modes(modes::ModesArgs),
    /// Campbell diagram: modal analyses over a speed range, modes tracked across speeds,
    /// critical speeds and the stability threshold.
    Campbell(campbell::CampbellArgs),
    /// Synchronous unbalance response: the steady state under the model's [[unbalance]] at
    /// each speed (Bode data and orbit ellipses), with its [rayleigh_damping] if any.
    Unbalance(unbalance::UnbalanceArgs),
    /// ISO 14839-3 sensitivity functions of every AMB axis (loop broken there, all others
    /// closed) with their peaks, zones and margins, and the closed loop's stability, with the
    /// model's [rayleigh_damping] if any.
    Sensitivity(sensitivity::SensitivityArgs),
    /// Time response at constant speed under the model's gravity, [[unbalance]],
    /// [[thermal_moment]] and [rayleigh_damping]: static part, orbits and spectra per node.
    Transient(transient::TransientArgs),
    /// Undamped critical speed map: the lowest synchronous forward critical speeds against
    /// the support stiffness, the supports' stiffness curves and their crossings.
    Ucs(ucs::UcsArgs),
    /// API 617 Level I stability: log decrement of the first forward mode against an applied
    /// cross-coupled stiffness, Q0, the stages' anticipated cross-coupling and the verdict,
    /// with the model's [rayleigh_damping] if any.
    Stability(stability::StabilityArgs),
    /// Matrix export: M, K, C (the model's damping), G and the supports' Ks(ω), Cs(ω) as
    /// Matrix Market (.mtx) and/or CSV files in a folder, with dofs.csv mapping rows to
    /// nodes and DOFs; the JSON lists the files.
    Matrices(matrices::MatricesArgs),
    /// Parameter study from a study file (TOML, docs/studies.md): grid, list or seeded Monte
    /// Carlo cases of a model file (or of the paper's study), run on every core with a
    /// progress bar on stderr; the table (one row per case) to --out as CSV, the columns'
    /// statistics as JSON, percentile bands and histograms with --plot. SI units.
    Study(study::StudyArgs),
}

/// Runs the command and prints its output, speeds and frequencies in `--unit`, or says what
/// went wrong.
fn run(cli: &Cli) -> Result<(), Failure> {
    let (printed, unit) = (cli.unit, cli.unit.unwrap_or_default());
    match &cli.command {
        Command::Static(args) => print(printed, &statics::run(args, unit)?),
        Command::Modal(args) => print(printed, &modal::run(args, unit)?),
        Command::Modes(args) => print(printed, &modes::run(args, unit)?),
        Command::Campbell(args) => print(printed, &campbell::run(args, unit)?),
        Command::Unbalance(args) => print(printed, &unbalance::run(args, unit)?),
        Command::Sensitivity(args) => print(printed, &sensitivity::run(args, unit)?),
        Command::Transient(args) => print(printed, &transient::run(args, unit)?),
        Command::Matrices(args) => print(printed, &matrices::run(args, unit)?),
        Command::Ucs(args) => print(printed, &ucs::run(args, unit)?),
        Command::Stability(args) => print(printed, &stability::run(args, unit)?),
        Command::Study(args) => match printed {
            Some(_) => Err(Failure::Input(
                "--unit does not apply to study: its table and statistics are SI (rad/s)".into(),
            )),
            None => print(None, &study::run(args)?),
        },
    }
}

fn main() -> ExitCode {
    // Usage errors, --help and --version: clap prints and exits (2 for errors).
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            // Nothing more to do if stderr is gone too.
            let message = compact_numbers(failure.message());
            let _ = writeln!(std::io::stderr(), "rotordyn: {message}");
            ExitCode::from(failure.exit_code())
        }
    }
}
