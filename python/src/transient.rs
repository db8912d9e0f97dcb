//! `Model.transient()`: the time response at constant speed ([`TimeResponse`]) under the
//! model's loads and damping, with the orbit and Hann spectrum of every recorded node, as
//! `rotordyn transient`.

use crate::convert::{array, array_of, choice, compute, dict, index_array, matrix, obj, or_nan};
use crate::model::Model;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotordyn::post::{Orbit, Spectrum, Window};
use rotordyn::{
    Dof, StaticSupportModel, SupportDynamics, TimeHistory, TimeResponse, TransientStart,
};

/// The arguments of `Model.transient()`.
pub(crate) struct Request {
    /// Spin speed [rad/s].
    pub(crate) speed: f64,
    /// Revolutions run.
    pub(crate) revolutions: f64,
    /// Nodes recorded; `None`: every node.
    pub(crate) nodes: Option<Vec<usize>>,
    /// Time steps per revolution.
    pub(crate) steps_per_rev: usize,
    /// Revolutions discarded.
    pub(crate) discard: f64,
    /// How supports enter the integration.
    pub(crate) dynamics: (&'static str, SupportDynamics),
    /// How supports carry the static loads.
    pub(crate) static_model: (&'static str, StaticSupportModel),
    /// The initial state of the dynamic part.
    pub(crate) start: (&'static str, TransientStart),
    /// Record every n-th step.
    pub(crate) decimation: usize,
}

/// `dynamics`: "exact" (internal support states, trapezoidal rule) or "frozen" (K(Ω), C(Ω),
/// Newmark).
pub(crate) fn dynamics(name: &str) -> PyResult<(&'static str, SupportDynamics)> {
    match name {
        "exact" => Ok(("exact", SupportDynamics::Exact)),
        "frozen" => Ok(("frozen", SupportDynamics::Frozen)),
        _ => Err(choice("dynamics", name, &["exact", "frozen"])),
    }
}

/// `static`: "consistent" (each support's own static behaviour) or "frozen" (K(|Ω|)).
pub(crate) fn static_model(name: &str, speed: f64) -> PyResult<(&'static str, StaticSupportModel)> {
    match name {
        "consistent" => Ok(("consistent", StaticSupportModel::Consistent)),
        "frozen" => Ok((
            "frozen",
            StaticSupportModel::FrozenAt {
                frequency: speed.abs(),
            },
        )),
        _ => Err(choice("static", name, &["consistent", "frozen"])),
    }
}

/// `start`: "rest" or "steady-state".
pub(crate) fn start(name: &str) -> PyResult<(&'static str, TransientStart)> {
    match name {
        "rest" => Ok(("rest", TransientStart::Rest)),
        "steady-state" => Ok(("steady-state", TransientStart::SteadyState)),
        _ => Err(choice("start", name, &["rest", "steady-state"])),
    }
}

/// The Hann spectrum of one direction of one node, about its mean.
struct Line {
    /// Frequency and interpolated frequency of the dominant line [rad/s] and its amplitude
    /// [m]; NaN without content above DC.
    dominant: [f64; 3],
    /// Amplitude at |Ω| [m]; NaN above the Nyquist frequency.
    amplitude_1x: f64,
    /// Share of 1X; NaN likewise.
    ratio_1x: f64,
}

impl Line {
    fn of(history: &TimeHistory, node: usize, dof: Dof) -> rotordyn::Result<Self> {
        let spectrum: Spectrum = history.spectrum(node, dof, Window::Hann)?;
        let w = history.speed.abs();
        Ok(Line {
            dominant: spectrum.dominant().map_or([f64::NAN; 3], |p| {
                [p.frequency, p.interpolated_frequency, p.amplitude]
            }),
            amplitude_1x: or_nan(spectrum.amplitude_at(w).ok()),
            ratio_1x: or_nan(spectrum.ratio(w).ok()),
        })
    }
}

/// The time response of `model` as `request` asks.
pub(crate) fn run<'py>(
    py: Python<'py>,
    model: &Model,
    request: Request,
) -> PyResult<Bound<'py, PyDict>> {
    let (file, rotor) = (&model.file, &model.rotor);
    let Request {
        speed,
        revolutions,
        nodes,
        steps_per_rev,
        discard,
        dynamics,
        static_model,
        start,
        decimation,
    } = request;
    let computed = compute(py, || {
        let mut response = TimeResponse::new(rotor, speed)
            .support_dynamics(dynamics.1)
            .static_support_model(static_model.1)
            .start(start.1)
            .steps_per_revolution(steps_per_rev)
            .revolutions(revolutions)
            .discard_revolutions(discard)
            .decimation(decimation)
            .output_nodes(nodes.unwrap_or_else(|| (0..rotor.n_nodes()).collect()));
        if let Some(unbalance) = file.unbalance_load(rotor)? {
            response = response.unbalance(unbalance);
        }
        if let Some(thermal) = file.thermal_load(rotor)? {
            response = response.thermal(thermal);
        }
        if let Some(c) = file.damping_matrix(rotor)? {
            response = response.damping(c);
        }
        let time_step = response.step_size()?;
        let history = response.run()?;
        let mut orbits = Vec::with_capacity(history.nodes.len());
        let mut lines = Vec::with_capacity(history.nodes.len());
        for &node in &history.nodes {
            orbits.push(history.orbit(node)?);
            lines.push([
                Line::of(&history, node, Dof::X)?,
                Line::of(&history, node, Dof::Y)?,
            ]);
        }
        Ok((time_step, history, orbits, lines))
    })?;
    let seconds = computed.seconds;
    let (time_step, history, orbits, lines) = computed.value;
    let n_samples = history.times.len();
    let orbit = |f: fn(&Orbit) -> Vec<f64>, columns| {
        matrix(py, columns, orbits.iter().map(f)).map(Bound::into_any)
    };
    let spectrum = |k: usize| {
        let field = |f: fn(&Line) -> f64| array_of(py, lines.iter().map(|l| f(&l[k])));
        dict(
            py,
            [
                ("dominant_frequency", field(|l| l.dominant[0]).into_any()),
                (
                    "interpolated_frequency",
                    field(|l| l.dominant[1]).into_any(),
                ),
                ("dominant_amplitude", field(|l| l.dominant[2]).into_any()),
                ("amplitude_1x", field(|l| l.amplitude_1x).into_any()),
                ("ratio_1x", field(|l| l.ratio_1x).into_any()),
            ],
        )
        .map(Bound::into_any)
    };
    let z: Vec<f64> = history
        .nodes
        .iter()
        .map(|&k| rotor.node_positions()[k])
        .collect();
    dict(
        py,
        [
            ("speed", obj(py, speed)?),
            ("time_step", obj(py, time_step)?),
            ("sample_interval", obj(py, history.sample_interval)?),
            ("revolutions", obj(py, revolutions)?),
            ("discarded_revolutions", obj(py, discard)?),
            ("steps_per_revolution", obj(py, steps_per_rev)?),
            ("decimation", obj(py, decimation)?),
            ("dynamics", obj(py, dynamics.0)?),
            ("static", obj(py, static_model.0)?),
            ("start", obj(py, start.0)?),
            ("sample_count", obj(py, n_samples)?),
            (
                "frequency_resolution",
                obj(
                    py,
                    std::f64::consts::TAU / (n_samples as f64 * history.sample_interval),
                )?,
            ),
            ("times", array(py, &history.times).into_any()),
            ("nodes", index_array(py, &history.nodes).into_any()),
            ("z", array(py, &z).into_any()),
            (
                "x",
                matrix(py, n_samples, history.x.iter().cloned())?.into_any(),
            ),
            (
                "y",
                matrix(py, n_samples, history.y.iter().cloned())?.into_any(),
            ),
            (
                "static_displacement",
                matrix(py, 2, history.static_displacement.iter().copied())?.into_any(),
            ),
            (
                "orbit",
                dict(
                    py,
                    [
                        ("centre", orbit(|o| o.centre.to_vec(), 2)?),
                        ("peak_to_peak", orbit(|o| o.peak_to_peak.to_vec(), 2)?),
                        (
                            "max_radius",
                            array_of(py, orbits.iter().map(|o| o.max_radius)).into_any(),
                        ),
                    ],
                )?
                .into_any(),
            ),
            (
                "spectrum",
                dict(py, [("x", spectrum(0)?), ("y", spectrum(1)?)])?.into_any(),
            ),
            ("compute_time", obj(py, seconds)?),
        ],
    )
}
