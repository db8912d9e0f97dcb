//! `rotordyn.Model`: a rotor model read and validated by [`ModelFile`], built into a
//! [`Rotor`], with the analyses as methods (each in its own module: [`crate::statics`],
//! [`crate::modal`], [`crate::unbalance`], [`crate::transient`]).

use crate::convert::{self, array, compute, python_value, toml_table};
use crate::error::Failure;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rotordyn::{ModelFile, Rotor};
use std::path::PathBuf;

/// A rotor model: everything a model file holds (docs/model-files.md), validated and built.
///
/// Make one with `Model.from_file(path)`, `Model.from_toml(text)` or `Model.from_dict(d)`.
/// Models are immutable; to vary one, change its `to_dict()` and build a new one. They pickle
/// (as their TOML text), so they can be sent to other processes.
#[pyclass(module = "rotordyn", frozen)]
pub struct Model {
    /// The model as read.
    pub(crate) file: ModelFile,
    /// The rotor it builds.
    pub(crate) rotor: Rotor,
}

impl Model {
    /// The model `read` returns, built, with the GIL released.
    fn load<F>(py: Python<'_>, read: F) -> PyResult<Self>
    where
        F: FnOnce() -> rotordyn::Result<ModelFile> + Send,
    {
        let (file, rotor) = compute(py, || {
            let file = read()?;
            let rotor = file.build()?;
            Ok((file, rotor))
        })?
        .value;
        Ok(Model { file, rotor })
    }
}

#[pymethods]
impl Model {
    /// Reads a model file (TOML) and validates it completely.
    ///
    /// Raises RotordynError (kind "io") if the file cannot be read, or (kind "model_file",
    /// with `line` and `column`) if it is not a valid model.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        Model::load(py, || ModelFile::from_path(&path))
    }

    /// Reads a model from TOML text and validates it completely.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        Model::load(py, || ModelFile::from_toml_str(text))
    }

    /// A model from a dict with the model file's schema (docs/model-files.md): top-level
    /// keys (`gravity`, `beam_theory`, …) and lists of dicts for the `[[section]]` arrays
    /// (`"shaft": [{"length": 0.5, …}, …]`). Keys whose value is None are left out.
    ///
    /// The dict is written as TOML and read by the crate's model-file reader, so validation
    /// and messages are the file's; the line and column of an error refer to `to_toml()` of
    /// the dict (its key path names the entry either way).
    #[staticmethod]
    fn from_dict(py: Python<'_>, model: &Bound<'_, PyAny>) -> PyResult<Self> {
        let table = toml_table(model, "")?;
        let text = toml::to_string(&table).map_err(|e| {
            crate::error::argument(format!("the dict cannot be written as TOML: {e}"))
        })?;
        Model::from_toml(py, &text)
    }

    /// The model as TOML text (a model file; comments of a file read are not kept).
    fn to_toml(&self) -> PyResult<String> {
        Ok(self.file.to_toml_string().map_err(Failure::from)?)
    }

    /// The model as a dict with the model file's schema: `Model.from_dict(m.to_dict())` is
    /// the same model.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.to_toml()?;
        let value: toml::Value = toml::from_str(&text).map_err(|e| {
            crate::error::argument(format!("cannot read back the model's TOML: {e}"))
        })?;
        python_value(py, &value)
    }

    /// The model's name (`name` of the file), or None.
    #[getter]
    fn name(&self) -> Option<String> {
        self.file.name.clone()
    }

    /// Number of nodes.
    #[getter]
    fn n_nodes(&self) -> usize {
        self.rotor.n_nodes()
    }

    /// Number of degrees of freedom: 5 per node, [x, y, z, θx, θy], node-major.
    #[getter]
    fn n_dofs(&self) -> usize {
        self.rotor.n_dofs()
    }

    /// Axial positions of the nodes from the left end [m] (float64, n_nodes).
    #[getter]
    fn node_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.rotor.node_positions())
    }

    /// Total mass of the rotor: shaft, disks, point masses [kg].
    #[getter]
    fn total_mass(&self) -> f64 {
        self.rotor.total_mass()
    }

    /// Gravitational acceleration [gx, gy, gz] [m/s²] (float64, 3).
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.rotor.gravity())
    }

    /// The nodes of the disks, in the model's order (int64).
    #[getter]
    fn disk_nodes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let nodes: Vec<usize> = self.rotor.disks().iter().map(|d| d.node).collect();
        convert::index_array(py, &nodes)
    }

    /// The nodes of the supports, in the model's order: the linear bearings, then the magnetic
    /// bearings (int64).
    #[getter]
    fn support_nodes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let nodes: Vec<usize> = self.rotor.supports().iter().map(|s| s.node).collect();
        convert::index_array(py, &nodes)
    }

    /// Static deflection under the model's gravity (`rotordyn static`).
    ///
    /// By default every support carries the load by its own static behaviour (a magnetic
    /// bearing with integral action holds its sensor at zero); `frozen_at` [rad/s] evaluates
    /// every support as its stiffness frozen at that frequency instead (the paper's).
    ///
    /// Returns a dict: `support_model`, `frozen_at`, `total_mass`, `gravity`, `z` (n_nodes),
    /// `displacements` (n_nodes × 5: x, y, z, θx, θy [m, rad]), `support_forces` (n_supports
    /// × 2: fx, fy [N]), `support_nodes`, `sensor_nodes`, `constraint_reactions` (dict of
    /// `node`, `dof`, `value`), `condition`, `compute_time` [s].
    #[pyo3(signature = (frozen_at = None))]
    fn statics<'py>(
        &self,
        py: Python<'py>,
        frozen_at: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        crate::statics::run(py, &self.rotor, frozen_at)
    }

    /// Damped gyroscopic modes at one spin speed [rad/s] (`rotordyn modal`; without the
    /// model's Rayleigh damping, as the CLI).
    ///
    /// `modes`: the lowest oscillatory modes to report; `policy`: "exact", "running-speed" or
    /// "mode-frequency"; `solver`: "auto", "dense" or "shift-invert".
    ///
    /// Returns a dict: `speed`, `policy`, `solver`, `modes` and `heavily_damped` (dicts of
    /// arrays, one entry per mode: `eigenvalue` complex128 [1/s], `damped_frequency`,
    /// `natural_frequency` [rad/s], `damping_ratio`, `log_dec`, `whirl` (list of str),
    /// `whirl_ratio`, `support_frequency` (NaN: none), `residual`, `shape` complex128
    /// n_modes × n_dofs), `overdamped` (real eigenvalues [1/s]), `stability` (dict),
    /// `compute_time` [s].
    #[pyo3(signature = (speed, modes = 12, policy = "exact", solver = "auto"))]
    fn modal<'py>(
        &self,
        py: Python<'py>,
        speed: f64,
        modes: usize,
        policy: &str,
        solver: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        crate::modal::modal(py, &self.rotor, speed, modes, policy, solver)
    }

    /// Campbell diagram over the spin speeds [rad/s] (`rotordyn campbell`): branches tracked
    /// across speeds, critical speeds of the excitation `orders` (ω = s·Ω) and the stability
    /// threshold.
    ///
    /// Returns a dict: `speeds`, `orders`, `policy`, `solver`, `branches` (dict: `whirl` per
    /// branch, and n_branches × n_speeds arrays `damped_frequency`, `log_dec`,
    /// `damping_ratio`, `whirl_ratio`, NaN where a branch has no mode; `whirl_per_speed`),
    /// `critical_speeds` (dict of arrays: `branch`, `order`, `speed`, `frequency`, `whirl`,
    /// `whirl_ratio`, `refined`, `accuracy`), `stability_threshold` (or None), `stable`,
    /// `max_real_part` (−inf: no eigenvalue), `compute_time` [s].
    #[pyo3(signature = (speeds, modes = 6, orders = vec![1.0], policy = "exact", solver = "auto"))]
    fn campbell<'py>(
        &self,
        py: Python<'py>,
        speeds: &Bound<'py, PyAny>,
        modes: usize,
        orders: Vec<f64>,
        policy: &str,
        solver: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let speeds = convert::floats(speeds)?;
        crate::modal::campbell(py, &self.rotor, speeds, modes, orders, policy, solver)
    }

    /// Synchronous unbalance response over the spin speeds [rad/s] under the model's
    /// [[unbalance]], with its [rayleigh_damping] if any (`rotordyn unbalance`).
    ///
    /// `nodes`: the nodes to report (default: all); `probes`: (node, angle_deg) pairs of
    /// proximity probes for a test report (peaks, amplification factors and, with
    /// `operating=(min, max)` [rad/s], API 617 separation margins).
    ///
    /// Returns a dict: `speeds`, `unbalances`, `damping`, `nodes`, `z`, `x` and `y` (complex
    /// amplitudes, n_speeds × n_nodes [m]: q(t) = Re(x e^{jΩt})), `orbit` (dict of n_speeds ×
    /// n_nodes arrays: `major`, `minor`, `orientation`, `forward_radius`, `backward_radius`,
    /// and `whirl`), `report` (with probes, else None), `compute_time` [s].
    #[pyo3(signature = (speeds, nodes = None, probes = None, operating = None))]
    fn unbalance<'py>(
        &self,
        py: Python<'py>,
        speeds: &Bound<'py, PyAny>,
        nodes: Option<&Bound<'py, PyAny>>,
        probes: Option<&Bound<'py, PyAny>>,
        operating: Option<(f64, f64)>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let request = crate::unbalance::Request {
            speeds: convert::floats(speeds)?,
            nodes: nodes.map(|n| convert::nodes(n, "nodes")).transpose()?,
            probes: probes.map(convert::probes).transpose()?.unwrap_or_default(),
            operating,
        };
        crate::unbalance::run(py, self, request)
    }

    /// Time response at a constant spin speed [rad/s] under the model's gravity,
    /// [[unbalance]], [[thermal_moment]] and [rayleigh_damping] (`rotordyn transient`).
    ///
    /// `revolutions` run (`discard` of them dropped, default half), `steps_per_rev`,
    /// `dynamics` "exact" (the AMB closed loop's states) or "frozen" (K(Ω), C(Ω)), `static`
    /// "consistent" or "frozen", `start` "rest" or "steady-state", every `decimation`-th step
    /// recorded at `nodes` (default: all).
    ///
    /// Returns a dict: the settings, `time_step`, `sample_interval`, `times` (n_samples),
    /// `nodes`, `z`, `x`, `y` (n_nodes × n_samples [m]), `static_displacement` (n_nodes × 2),
    /// `orbit` (dict: `centre`, `peak_to_peak` n_nodes × 2, `max_radius`), `spectrum` (dict
    /// per direction "x", "y" of arrays: `dominant_frequency`, `interpolated_frequency`,
    /// `dominant_amplitude`, `amplitude_1x`, `ratio_1x`; NaN where not resolved),
    /// `frequency_resolution`, `compute_time` [s].
    #[pyo3(signature = (
        speed, revolutions, nodes = None, steps_per_rev = 1024, discard = None,
        dynamics = "exact", r#static = "consistent", start = "rest", decimation = 1
    ))]
    #[allow(clippy::too_many_arguments)] // the keyword arguments of the Python method
    fn transient<'py>(
        &self,
        py: Python<'py>,
        speed: f64,
        revolutions: f64,
        nodes: Option<&Bound<'py, PyAny>>,
        steps_per_rev: usize,
        discard: Option<f64>,
        dynamics: &str,
        r#static: &str,
        start: &str,
        decimation: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let request = crate::transient::Request {
            speed,
            revolutions,
            nodes: nodes.map(|n| convert::nodes(n, "nodes")).transpose()?,
            steps_per_rev,
            discard: discard.unwrap_or(revolutions / 2.0),
            dynamics: crate::transient::dynamics(dynamics)?,
            static_model: crate::transient::static_model(r#static, speed)?,
            start: crate::transient::start(start)?,
            decimation,
        };
        crate::transient::run(py, self, request)
    }

    /// Pickles as the model's TOML text.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from_toml = py.get_type::<Model>().getattr("from_toml")?;
        let text = slf.get().to_toml()?;
        PyTuple::new(py, [from_toml, PyTuple::new(py, [text])?.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "Model({}{} nodes, {} supports)",
            self.file
                .name
                .as_ref()
                .map(|n| format!("{n:?}, "))
                .unwrap_or_default(),
            self.rotor.n_nodes(),
            self.rotor.supports().len()
        )
    }
}
