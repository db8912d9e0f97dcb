//! Parameter studies: sweeps and Monte Carlo over a model, run in parallel (feature `study`;
//! with feature `rayon` on every core).
//!
//! A [`Study`] is a [`Design`] — parameters and a [`Plan`] that makes cases of their values:
//! a grid, lists, or random samples from [`Distribution`]s with a seed — and an [`Evaluate`]r
//! that turns one case's values into its outputs:
//!
//! - [`ModelOutputs`]: a rotor model per case ([`StudyModel`]: a [`ModelTemplate`], the model
//!   file whose numbers the parameters set by [`KeyPath`], or any closure building a
//!   [`CaseModel`]) and the [`Output`]s collected of it: modal frequencies and log decs at
//!   speeds, critical speeds, unbalance amplitudes at probes, sensitivity peaks;
//! - [`PaperOutputs`]: cases of the paper's study ([`paper::run_case`](crate::paper::run_case))
//!   and their summaries;
//! - anything else implementing [`Evaluate`].
//!
//! [`Study::run`] evaluates every case and returns a [`StudyTable`], one row per case in case
//! order: the case index, its parameter values, its outputs, and the error of a case that
//! failed (a failing case is recorded and the study goes on). The table writes itself as CSV
//! ([`StudyTable::write_csv`]); [`StudyTable::column`] and [`percentile`] make the envelopes
//! and histograms of [`plot::study`](crate::plot) (feature `plot`). A [`StudySpec`] reads the
//! whole study from a TOML file: the format of the command-line runner's `rotordyn study
//! SPEC.toml` (`docs/studies.md`).
//!
//! # Deterministic
//!
//! Case i depends on the study and i alone ([`design`] docs): [`Study::run`] gives the same
//! table on one thread or many, and [`Study::run_cases`] over any split of the indices (threads,
//! processes, a cluster's job array, Dask workers through the Python bindings) gives the same
//! rows as the whole study.
//!
//! ```
//! use rotordyn::study::{Design, Distribution, ModelOutputs, Output, Parameter, Plan, Study};
//! use rotordyn::study::{Apply, KeyPath, ModelTemplate};
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/models/jeffcott_rotor.toml");
//! // The bearings' stiffness scaled by a factor ~ N(1, 0.05²), 20 samples, seed 7.
//! let stiffness = [KeyPath::parse("linear_bearing[*].kxx")?, KeyPath::parse("linear_bearing[*].kyy")?];
//! let model = ModelTemplate::from_path(path)?.target(stiffness, Apply::Scale)?;
//! let design = Design::new(
//!     Plan::Random { samples: 20, seed: 7 },
//!     vec![Parameter::random("k_factor", Distribution::Normal { mean: 1.0, std: 0.05 })],
//! )?;
//! let modal = Output::Modal { speeds: vec![0.0, 300.0], modes: 2, max_damping_ratio: 0.99 };
//! let outputs = vec![modal];
//! let study = Study::new(design, ModelOutputs::new(model, outputs)?)?;
//! let table = study.run();
//! assert_eq!(table.records().len(), 20);
//! assert!(table.failures().next().is_none());
//! let f1 = table.column("damped_frequency_1@0").expect("a column");
//! assert!(f1.iter().all(|f| f.is_some_and(|f| f > 0.0)));
//! # Ok::<(), rotordyn::Error>(())
//! ```

pub mod design;
mod model;
mod outputs;
mod spec;
mod table;

pub use design::{Base, Design, Distribution, Parameter, Plan, Values};
pub use model::{Apply, CaseModel, KeyPath, ModelTemplate, StudyModel};
pub use outputs::{Evaluate, ModelOutputs, Output, PaperInput, PaperOutputs, Row};
pub use spec::StudySpec;
pub use table::{CaseRecord, ColumnSummary, StudyTable, percentile};

use crate::error::{Error, Result};
use std::ops::Range;

/// A parameter study: a design and the evaluation of its cases (module docs).
pub struct Study {
    design: Design,
    evaluator: Box<dyn Evaluate>,
    output_names: Vec<String>,
}

impl std::fmt::Debug for Study {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Study")
            .field("design", &self.design)
            .field("output_names", &self.output_names)
            .finish_non_exhaustive()
    }
}

impl Study {
    /// The study of `design`'s cases, evaluated by `evaluator`.
    ///
    /// # Errors
    /// [`Error::InvalidTable`] if the evaluator has no output columns, a column twice, or a
    /// column named like a parameter (or `case`, `error`).
    pub fn new(design: Design, evaluator: impl Evaluate + 'static) -> Result<Self> {
        let output_names = evaluator.output_names();
        outputs::unique_columns(&output_names)?;
        let taken = design
            .parameters()
            .iter()
            .map(|p| p.name.as_str())
            .chain(["case", "error"]);
        for name in taken {
            if output_names.iter().any(|o| o == name) {
                return Err(Error::InvalidTable {
                    field: "study columns".into(),
                    reason: format!("{name:?} is both a parameter (or reserved) and an output"),
                });
            }
        }
        Ok(Self {
            design,
            evaluator: Box::new(evaluator),
            output_names,
        })
    }

    /// The design.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// Number of cases.
    pub fn n_cases(&self) -> usize {
        self.design.n_cases()
    }

    /// The parameters' names: the table's first columns after `case`.
    pub fn parameter_names(&self) -> Vec<String> {
        self.design
            .parameters()
            .iter()
            .map(|p| p.name.clone())
            .collect()
    }

    /// The outputs' names: the table's columns after the parameters.
    pub fn output_names(&self) -> &[String] {
        &self.output_names
    }

    /// The rotor-model outputs behind the columns ([`Evaluate::outputs`]).
    pub fn outputs(&self) -> &[Output] {
        self.evaluator.outputs()
    }

    /// Evaluates case `index`: its parameter values and its outputs, or the error that stopped
    /// it (an index beyond the cases included). Outputs that are not finite are an
    /// [`Error::Numerical`] of the case.
    pub fn case(&self, index: usize) -> CaseRecord {
        let values = self.design.case(index);
        let outputs = values.as_ref().map_err(Clone::clone).and_then(|v| {
            let row = self.evaluator.evaluate(v)?;
            if row.len() != self.output_names.len() {
                return Err(Error::SizeMismatch {
                    what: "outputs of a study case".into(),
                    found: row.len(),
                    expected: self.output_names.len(),
                });
            }
            crate::error::finite_results("study case outputs", row.iter().flatten().copied())?;
            Ok(row)
        });
        CaseRecord {
            index,
            values: values.unwrap_or_default(),
            outputs,
        }
    }

    /// Evaluates every case (in parallel with feature `rayon`, in the current rayon pool).
    pub fn run(&self) -> StudyTable {
        self.table(self.records(0..self.n_cases(), &|| {}))
    }

    /// Evaluates the cases `range` (in parallel with feature `rayon`), calling `progress`
    /// after each one (from the thread that ran it); the table holds them in index order.
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] if the range reaches beyond the cases.
    pub fn run_cases(
        &self,
        range: Range<usize>,
        progress: &(dyn Fn() + Sync),
    ) -> Result<StudyTable> {
        if range.end > self.n_cases() || range.start > range.end {
            return Err(Error::SizeMismatch {
                what: format!(
                    "study case range {}..{} (its end given; cases are 0..{})",
                    range.start,
                    range.end,
                    self.n_cases()
                ),
                found: range.end,
                expected: self.n_cases(),
            });
        }
        Ok(self.table(self.records(range, progress)))
    }

    fn records(&self, range: Range<usize>, progress: &(dyn Fn() + Sync)) -> Vec<CaseRecord> {
        let one = |i: usize| {
            let record = self.case(i);
            progress();
            record
        };
        #[cfg(feature = "rayon")]
        {
            use rayon::prelude::*;
            range.into_par_iter().map(one).collect()
        }
        #[cfg(not(feature = "rayon"))]
        range.map(one).collect()
    }

    fn table(&self, records: Vec<CaseRecord>) -> StudyTable {
        StudyTable::new(self.parameter_names(), self.output_names.clone(), records)
    }
}
