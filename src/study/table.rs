//! The result of a study: one row per case, and the statistics of its columns.

use super::outputs::Row;
use crate::error::{Error, Result};
use std::io::Write;
use std::path::Path;

/// One case of a study: its index, parameter values and outputs, or the error that stopped it.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseRecord {
    /// Index of the case, from 0.
    pub index: usize,
    /// Its parameter values, in parameter order (empty if they could not be drawn).
    pub values: Vec<f64>,
    /// Its outputs, one per output column, or its error.
    pub outputs: Result<Row>,
}

/// A study's table: one [`CaseRecord`] per case, in index order.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyTable {
    parameter_names: Vec<String>,
    output_names: Vec<String>,
    records: Vec<CaseRecord>,
}

impl StudyTable {
    /// A table of these records (e.g. the parts of a study run apart, concatenated).
    pub fn new(
        parameter_names: Vec<String>,
        output_names: Vec<String>,
        records: Vec<CaseRecord>,
    ) -> Self {
        Self {
            parameter_names,
            output_names,
            records,
        }
    }

    /// The parameter columns' names.
    pub fn parameter_names(&self) -> &[String] {
        &self.parameter_names
    }

    /// The output columns' names.
    pub fn output_names(&self) -> &[String] {
        &self.output_names
    }

    /// The cases, in index order.
    pub fn records(&self) -> &[CaseRecord] {
        &self.records
    }

    /// The cases that failed.
    pub fn failures(&self) -> impl Iterator<Item = &CaseRecord> {
        self.records.iter().filter(|r| r.outputs.is_err())
    }

    /// The values of a column, parameter or output, one per case: `None` where the case has
    /// none (it failed, or its output does not exist). `None` for an unknown name.
    pub fn column(&self, name: &str) -> Option<Vec<Option<f64>>> {
        if let Some(j) = self.parameter_names.iter().position(|n| n == name) {
            return Some(
                self.records
                    .iter()
                    .map(|r| r.values.get(j).copied())
                    .collect(),
            );
        }
        let j = self.output_names.iter().position(|n| n == name)?;
        Some(
            self.records
                .iter()
                .map(|r| r.outputs.as_ref().ok().and_then(|row| row[j]))
                .collect(),
        )
    }

    /// The statistics of a column over the cases that have a value; `None` for an unknown
    /// name or a column without values.
    pub fn summary(&self, name: &str) -> Option<ColumnSummary> {
        let values: Vec<f64> = self.column(name)?.into_iter().flatten().collect();
        ColumnSummary::of(&values)
    }

    /// Writes the table as CSV: a header `case, <parameters>, <outputs>, error`, then one
    /// line per case; numbers as Rust writes them (the shortest text that reads back to the
    /// same f64), an empty cell where a case has no value, the error's message in the last
    /// column (empty for a case that succeeded).
    ///
    /// # Errors
    /// [`Error::Io`] (path `"CSV output"`) if the writer fails.
    pub fn write_csv(&self, writer: impl Write) -> Result<()> {
        let io = |e: csv::Error| Error::Io {
            path: "CSV output".into(),
            message: format!("write: {e}"),
        };
        let mut csv = csv::Writer::from_writer(writer);
        let header = std::iter::once("case")
            .chain(self.parameter_names.iter().map(String::as_str))
            .chain(self.output_names.iter().map(String::as_str))
            .chain(["error"]);
        csv.write_record(header).map_err(io)?;
        let cell = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
        for r in &self.records {
            let mut line = vec![r.index.to_string()];
            line.extend((0..self.parameter_names.len()).map(|j| cell(r.values.get(j).copied())));
            match &r.outputs {
                Ok(row) => {
                    line.extend(row.iter().map(|&v| cell(v)));
                    line.push(String::new());
                }
                Err(e) => {
                    line.extend(self.output_names.iter().map(|_| String::new()));
                    line.push(e.to_string());
                }
            }
            csv.write_record(&line).map_err(io)?;
        }
        csv.flush().map_err(|e| io(e.into()))
    }

    /// Writes the table as a CSV file ([`write_csv`](Self::write_csv)).
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be written.
    pub fn save_csv(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let io = |e: &dyn std::fmt::Display| Error::Io {
            path: path.display().to_string(),
            message: format!("write: {e}"),
        };
        let file = std::fs::File::create(path).map_err(|e| io(&e))?;
        self.write_csv(std::io::BufWriter::new(file))
            .map_err(|e| io(&e))
    }
}

/// Statistics of a column's values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnSummary {
    /// Number of values.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1 in the denominator; 0 for one value).
    pub std: f64,
    /// Smallest value.
    pub min: f64,
    /// 5th percentile ([`percentile`]).
    pub p05: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest value.
    pub max: f64,
}

impl ColumnSummary {
    /// The statistics of `values`; `None` if empty.
    pub fn of(values: &[f64]) -> Option<Self> {
        let n = values.len();
        if n == 0 {
            return None;
        }
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let mean = values.iter().sum::<f64>() / n as f64;
        let ss: f64 = values.iter().map(|v| (v - mean).powi(2)).sum();
        let at = |p: f64| percentile(&sorted, p).unwrap_or(mean);
        Some(Self {
            count: n,
            mean,
            std: if n > 1 {
                (ss / (n - 1) as f64).sqrt()
            } else {
                0.0
            },
            min: sorted[0],
            p05: at(5.0),
            p50: at(50.0),
            p95: at(95.0),
            max: sorted[n - 1],
        })
    }
}

/// The `p`-th percentile (0 ≤ p ≤ 100) of `sorted` (increasing), by linear interpolation
/// between the closest ranks (numpy's default: rank p/100·(n − 1)); `None` if empty or p is
/// outside [0, 100].
pub fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() || !(0.0..=100.0).contains(&p) {
        return None;
    }
    let rank = p / 100.0 * (sorted.len() - 1) as f64;
    let (lo, frac) = (rank.floor() as usize, rank.fract());
    let hi = (lo + 1).min(sorted.len() - 1);
    Some(sorted[lo] + frac * (sorted[hi] - sorted[lo]))
}
