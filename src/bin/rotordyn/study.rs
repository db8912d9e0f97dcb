//! `rotordyn study`: a parameter study from a study file ([`StudySpec`]), run on every core
//! with a progress bar; the table as CSV, its column statistics as JSON, figures on request.

use crate::output::{Failure, NonFinite, non_finite, num};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rotordyn::study::{ColumnSummary, StudySpec, StudyTable};
use serde::Serialize;
use std::ops::Range;
use std::path::PathBuf;

/// The options of `rotordyn study`.
#[derive(Debug, Args)]
pub(crate) struct StudyArgs {
    /// The study file (TOML, docs/studies.md).
    spec: PathBuf,
    /// Write the table (one row per case) to this CSV file.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Run only the cases START..STOP (0-based, STOP excluded), e.g. one task of a job
    /// array; the rows are those of the whole study.
    #[arg(long, value_name = "START:STOP", value_parser = case_range)]
    cases: Option<Range<usize>>,
    /// Worker threads (default: every core).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// No progress bar on stderr.
    #[arg(long)]
    quiet: bool,
    /// Also draw the percentile bands of the modal and unbalance outputs and the histograms
    /// of the file's [plot] histograms as DIR/STEM.svg and .png (DIR created).
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
}

/// `START:STOP`, two case indices.
fn case_range(text: &str) -> Result<Range<usize>, String> {
    let (start, stop) = text
        .split_once(':')
        .ok_or_else(|| format!("{text:?}: expected START:STOP"))?;
    let index = |s: &str| {
        s.trim()
            .parse::<usize>()
            .map_err(|_| format!("{s:?}: a case index is a whole number from 0"))
    };
    let (start, stop) = (index(start)?, index(stop)?);
    if start >= stop {
        return Err(format!("{text:?}: START must be below STOP"));
    }
    Ok(start..stop)
}

/// The JSON of `rotordyn study`.
#[derive(Serialize)]
pub(crate) struct StudyOutput {
    name: Option<String>,
    spec: String,
    csv: String,
    cases: usize,
    range: [usize; 2],
    failed: usize,
    failures: Vec<FailureOutput>,
    columns: Vec<ColumnOutput>,
    figures: Vec<String>,
}

#[derive(Serialize)]
struct FailureOutput {
    case: usize,
    error: String,
}

#[derive(Serialize)]
struct ColumnOutput {
    name: String,
    count: usize,
    mean: f64,
    std: f64,
    min: f64,
    p05: f64,
    p50: f64,
    p95: f64,
    max: f64,
}

/// Failed cases listed in the JSON (all are in the CSV).
const LISTED_FAILURES: usize = 20;

/// Runs `rotordyn study`.
pub(crate) fn run(args: &StudyArgs) -> Result<StudyOutput, Failure> {
    let spec = StudySpec::from_path(&args.spec).map_err(|e| Failure::Input(e.to_string()))?;
    let study = &spec.study;
    let range = args.cases.clone().unwrap_or(0..study.n_cases());
    let threads = args.threads.unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Failure::Input(format!("--threads {threads}: {e}")))?;
    let bar = ProgressBar::with_draw_target(
        Some(range.len() as u64),
        if args.quiet {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        },
    );
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {per_sec}, ETA {eta}")
    {
        bar.set_style(style);
    }
    let table = pool
        .install(|| study.run_cases(range.clone(), &|| bar.inc(1)))
        .map_err(|e| Failure::Input(format!("--cases: {e}")))?;
    bar.finish_and_clear();
    table
        .save_csv(&args.out)
        .map_err(|e| Failure::Analysis(e.to_string()))?;
    let figures = match &args.plot {
        Some(dir) => plot(dir, &spec, &table)?,
        None => Vec::new(),
    };
    let output = || -> Result<StudyOutput, NonFinite> {
        Ok(StudyOutput {
            name: spec.name.clone(),
            spec: args.spec.display().to_string(),
            csv: args.out.display().to_string(),
            cases: table.records().len(),
            range: [range.start, range.end],
            failed: table.failures().count(),
            failures: table
                .failures()
                .take(LISTED_FAILURES)
                .map(|r| FailureOutput {
                    case: r.index,
                    error: r
                        .outputs
                        .as_ref()
                        .err()
                        .map(|e| e.to_string())
                        .unwrap_or_default(),
                })
                .collect(),
            columns: columns(&table)?,
            figures,
        })
    };
    output().map_err(non_finite("study", &args.spec))
}

/// The statistics of every column with values.
fn columns(table: &StudyTable) -> Result<Vec<ColumnOutput>, NonFinite> {
    let names = table.parameter_names().iter().chain(table.output_names());
    names
        .filter_map(|name| table.summary(name).map(|s| (name, s)))
        .map(|(name, s): (&String, ColumnSummary)| {
            let at = |stat: &str| format!("columns.{name}.{stat}");
            Ok(ColumnOutput {
                name: name.clone(),
                count: s.count,
                mean: num(&at("mean"), s.mean)?,
                std: num(&at("std"), s.std)?,
                min: num(&at("min"), s.min)?,
                p05: num(&at("p05"), s.p05)?,
                p50: num(&at("p50"), s.p50)?,
                p95: num(&at("p95"), s.p95)?,
                max: num(&at("max"), s.max)?,
            })
        })
        .collect()
}

/// `--plot DIR`: the study's figures.
#[cfg(feature = "plot")]
fn plot(
    dir: &std::path::Path,
    spec: &StudySpec,
    table: &StudyTable,
) -> Result<Vec<String>, Failure> {
    crate::output::plot_into(dir, |dir| {
        let figures = table.figures(spec.study.outputs(), &spec.histograms)?;
        figures
            .iter()
            .map(|(stem, figure)| {
                let path = dir.join(stem);
                figure.save(&path).map(|()| path)
            })
            .collect()
    })
}

/// `--plot` without the feature `plot`.
#[cfg(not(feature = "plot"))]
fn plot(_: &std::path::Path, _: &StudySpec, _: &StudyTable) -> Result<Vec<String>, Failure> {
    Err(Failure::Input(
        "--plot: this rotordyn was built without the feature plot".into(),
    ))
}
