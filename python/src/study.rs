//! `rotordyn.Study` and `rotordyn.study_cases()`: the crate's parameter studies
//! ([`rotordyn::study`]) read from a study file ([`StudySpec`]), their cases evaluated in Rust
//! (in parallel on a rayon pool) and handed over as columns of numpy arrays.

use crate::convert::{array_of, compute, dict, index_array, obj};
use crate::error::{Failure, argument};
use pyo3::exceptions::PyIndexError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rotordyn::study::{CaseRecord, StudySpec, StudyTable};
use std::path::{Path, PathBuf};

/// A parameter study read from a study file (a design of cases and the outputs of each).
///
/// Make one with `Study.from_file(path)` or `Study.from_toml(text, base_dir)`. Case i depends
/// only on the study and i (its seed for a Monte Carlo): `run(start, stop)` over any split of
/// the cases gives the rows of the whole study. A Study pickles as its text, and `study_cases`
/// evaluates a range of cases of a study file in one call, for process pools and Dask.
#[pyclass(module = "rotordyn")]
pub struct Study {
    spec: StudySpec,
    /// The study file's text and the folder its `model` paths are relative to (pickling).
    text: String,
    base_dir: PathBuf,
}

impl Study {
    /// The study of `text`, its model paths relative to `base_dir`; `path` names the file in
    /// errors.
    fn read(text: String, base_dir: PathBuf, path: Option<&Path>) -> PyResult<Self> {
        let spec = match path {
            Some(path) => StudySpec::from_path(path),
            None => StudySpec::from_toml_str(&text, &base_dir),
        }
        .map_err(Failure::from)?;
        Ok(Study {
            spec,
            text,
            base_dir,
        })
    }

    /// The cases `start..stop` (default: all), evaluated on `threads` threads (default: every
    /// core), as a table.
    fn table(
        &self,
        py: Python<'_>,
        start: Option<usize>,
        stop: Option<usize>,
        threads: Option<usize>,
    ) -> PyResult<StudyTable> {
        let study = &self.spec.study;
        let range = start.unwrap_or(0)..stop.unwrap_or(study.n_cases());
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.unwrap_or(0))
            .build()
            .map_err(|e| argument(format!("threads: {e}")))?;
        Ok(compute(py, || pool.install(|| study.run_cases(range, &|| {})))?.value)
    }
}

#[pymethods]
impl Study {
    /// Reads a study file (TOML, docs/studies.md); its `model` path is relative to the
    /// file's folder.
    ///
    /// Raises RotordynError (kind "study_file" with `line` and `column`, "model_file" for the
    /// model it names, "io" for a file that cannot be read).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let text = rotordyn::error::read_text(&path).map_err(Failure::from)?;
        let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Study::read(text, base_dir, Some(&path))
    }

    /// Reads a study from TOML text; its `model` path is relative to `base_dir`.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = PathBuf::from(".")))]
    fn from_toml(text: String, base_dir: PathBuf) -> PyResult<Self> {
        Study::read(text, base_dir, None)
    }

    /// The study file's `name`, or None.
    #[getter]
    fn name(&self) -> Option<String> {
        self.spec.name.clone()
    }

    /// The study file's `description`, or None.
    #[getter]
    fn description(&self) -> Option<String> {
        self.spec.description.clone()
    }

    /// Number of cases.
    #[getter]
    fn n_cases(&self) -> usize {
        self.spec.study.n_cases()
    }

    /// The parameters' names, in the table's order.
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        self.spec.study.parameter_names()
    }

    /// The output columns' names, in the table's order.
    #[getter]
    fn output_names(&self) -> Vec<String> {
        self.spec.study.output_names().to_vec()
    }

    /// Evaluates case `index`: a dict with `case`, `values` ({parameter: value}), `outputs`
    /// ({output: value}, None where the case has none), `error` (None, or the crate's
    /// message of a case that failed) and `compute_time` [s].
    ///
    /// Raises IndexError for an index beyond the cases.
    fn case<'py>(&self, py: Python<'py>, index: usize) -> PyResult<Bound<'py, PyDict>> {
        let study = &self.spec.study;
        if index >= study.n_cases() {
            return Err(PyIndexError::new_err(format!(
                "study case {index} out of range (cases are 0..{})",
                study.n_cases()
            )));
        }
        let computed = compute(py, || Ok(study.case(index)))?;
        let record: &CaseRecord = &computed.value;
        let values = PyDict::new(py);
        for (name, value) in study.parameter_names().iter().zip(&record.values) {
            values.set_item(name, value)?;
        }
        let outputs = PyDict::new(py);
        if let Ok(row) = &record.outputs {
            for (name, value) in study.output_names().iter().zip(row) {
                outputs.set_item(name, value)?;
            }
        }
        dict(
            py,
            [
                ("case", obj(py, record.index)?),
                ("values", values.into_any()),
                ("outputs", outputs.into_any()),
                (
                    "error",
                    obj(py, record.outputs.as_ref().err().map(|e| e.to_string()))?,
                ),
                ("compute_time", obj(py, computed.seconds)?),
            ],
        )
    }

    /// Evaluates the cases `start..stop` (default: every case) on `threads` threads (default:
    /// every core) and returns the table as columns: `case` (int64), each parameter and each
    /// output (float64, NaN where a case has no value) and `error` (a list of str, "" for a
    /// case that succeeded), in the order of the CLI's CSV; `pandas.DataFrame(study.run())`
    /// is the table.
    #[pyo3(signature = (start = None, stop = None, *, threads = None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        start: Option<usize>,
        stop: Option<usize>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let table = self.table(py, start, stop, threads)?;
        columns(py, &table)
    }

    /// Pickles as the study's text and base folder.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from_toml = py.get_type::<Study>().getattr("from_toml")?;
        let this = slf.borrow();
        let args = (this.text.clone(), this.base_dir.clone()).into_pyobject(py)?;
        PyTuple::new(py, [from_toml, args.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "Study({}{} cases, {} parameters, {} outputs)",
            self.spec
                .name
                .as_ref()
                .map(|n| format!("{n:?}, "))
                .unwrap_or_default(),
            self.n_cases(),
            self.spec.study.design().parameters().len(),
            self.spec.study.output_names().len()
        )
    }
}

/// The cases `start..stop` of the study file at `spec` as columns, as `Study.run`: one call
/// for a task of a process pool or a Dask cluster (a module-level function, picklable by
/// name), on `threads` threads (default 1: the pool or cluster spreads the work).
#[pyfunction]
#[pyo3(signature = (spec, start, stop, *, threads = 1))]
pub(crate) fn study_cases<'py>(
    py: Python<'py>,
    spec: PathBuf,
    start: usize,
    stop: usize,
    threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let study = Study::from_file(spec)?;
    study.run(py, Some(start), Some(stop), Some(threads))
}

/// The table as a dict of columns (module docs of `Study.run`).
fn columns<'py>(py: Python<'py>, table: &StudyTable) -> PyResult<Bound<'py, PyDict>> {
    let records = table.records();
    let d = PyDict::new(py);
    d.set_item("case", index_array(py, records.iter().map(|r| r.index)))?;
    for name in table.parameter_names().iter().chain(table.output_names()) {
        let column = table.column(name).unwrap_or_default();
        d.set_item(
            name,
            array_of(py, column.iter().map(|v| v.unwrap_or(f64::NAN))),
        )?;
    }
    let errors: Vec<String> = records
        .iter()
        .map(|r| {
            r.outputs
                .as_ref()
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default()
        })
        .collect();
    d.set_item("error", errors)?;
    Ok(d)
}
