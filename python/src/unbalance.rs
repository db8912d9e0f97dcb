//! `Model.unbalance()`: the synchronous steady state under the model's unbalances over a speed
//! range ([`HarmonicResponse`]) and, with probes, the test report ([`UnbalanceResponse`]), as
//! `rotordyn unbalance`.

use crate::convert::{array, array_of, compute, dict, index_array, matrix, obj};
use crate::error::{Failure, argument};
use crate::model::Model;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rotordyn::analysis::{
    HalfPowerPoint, OperatingRange, Probe, ProbeResponse, ResponsePeak, UnbalanceReport,
    UnbalanceResponse,
};
use rotordyn::post::Ellipse;
use rotordyn::{Complex64, Dof, HarmonicResponse, RayleighBasis, RayleighDamping};

/// The arguments of `Model.unbalance()`.
pub(crate) struct Request {
    /// Spin speeds [rad/s].
    pub(crate) speeds: Vec<f64>,
    /// Nodes to report; `None`: every node.
    pub(crate) nodes: Option<Vec<usize>>,
    /// Probes (node, angle [deg]); none: no report.
    pub(crate) probes: Vec<(usize, f64)>,
    /// Operating speed range (min, max) [rad/s] of the report.
    pub(crate) operating: Option<(f64, f64)>,
}

/// What the Rust side computes.
struct Computed {
    /// The unbalances (node, magnitude [kg·m], phase [rad]).
    unbalances: Vec<(usize, f64, f64)>,
    damping: Option<(RayleighDamping, RayleighBasis)>,
    nodes: Vec<usize>,
    /// The response at each speed, every DOF.
    responses: Vec<Vec<Complex64>>,
    report: Option<UnbalanceReport>,
}

/// The unbalance response of `model` as `request` asks.
pub(crate) fn run<'py>(
    py: Python<'py>,
    model: &Model,
    request: Request,
) -> PyResult<Bound<'py, PyDict>> {
    let (file, rotor) = (&model.file, &model.rotor);
    let unbalance = file
        .unbalance_load(rotor)
        .map_err(Failure::from)?
        .ok_or_else(|| argument("the model has no [[unbalance]]: nothing to respond to"))?;
    let Request {
        speeds,
        nodes,
        probes,
        operating,
    } = request;
    if operating.is_some() && probes.is_empty() {
        return Err(argument(
            "operating: the separation margins are those of the probes' peaks: give probes too",
        ));
    }
    let computed = compute(py, || {
        let nodes = match nodes {
            Some(nodes) => nodes
                .iter()
                .map(|&k| rotor.node_at(k, "nodes"))
                .collect::<rotordyn::Result<Vec<_>>>()?,
            None => (0..rotor.n_nodes()).collect(),
        };
        let damping = file.rayleigh_damping(rotor)?;
        let c = damping
            .map(|(d, basis)| d.matrix(rotor, basis))
            .transpose()?;
        let mut response = HarmonicResponse::new(rotor)?;
        if let Some(c) = &c {
            response = response.damping(c)?;
        }
        let responses = response.unbalance_sweep(&unbalance, &speeds)?;
        let report = if probes.is_empty() {
            None
        } else {
            let mut analysis = UnbalanceResponse::new(rotor, &unbalance).probes(
                probes
                    .iter()
                    .map(|&(node, angle)| Probe::new(node, angle.to_radians())),
            );
            if let Some((min, max)) = operating {
                analysis = analysis.operating_range(OperatingRange::new(min, max)?);
            }
            if let Some(c) = &c {
                analysis = analysis.damping(c);
            }
            Some(analysis.sweep(&speeds)?)
        };
        Ok(Computed {
            unbalances: unbalance
                .unbalances()
                .iter()
                .map(|u| (u.node, u.magnitude, u.phase))
                .collect(),
            damping,
            nodes,
            responses,
            report,
        })
    })?;
    let seconds = computed.seconds;
    let Computed {
        unbalances,
        damping,
        nodes,
        responses,
        report,
    } = computed.value;
    let n = nodes.len();
    let at = |dof: Dof| -> Vec<Vec<Complex64>> {
        responses
            .iter()
            .map(|q| nodes.iter().map(|&k| q[dof.global(k)]).collect())
            .collect()
    };
    let (x, y) = (at(Dof::X), at(Dof::Y));
    let ellipses: Vec<Vec<Ellipse>> = x
        .iter()
        .zip(&y)
        .map(|(xs, ys)| {
            xs.iter()
                .zip(ys)
                .map(|(&x, &y)| Ellipse::from_amplitudes(x, y))
                .collect()
        })
        .collect();
    let orbit = |f: fn(&Ellipse) -> f64| {
        matrix(py, n, ellipses.iter().map(|row| row.iter().map(f))).map(Bound::into_any)
    };
    let whirl: Vec<Vec<&str>> = ellipses
        .iter()
        .map(|row| row.iter().map(|e| e.whirl.name()).collect())
        .collect();
    let z: Vec<f64> = nodes.iter().map(|&k| rotor.node_positions()[k]).collect();
    dict(
        py,
        [
            ("speeds", array(py, &speeds).into_any()),
            (
                "unbalances",
                dict(
                    py,
                    [
                        (
                            "node",
                            index_array(py, unbalances.iter().map(|u| u.0)).into_any(),
                        ),
                        (
                            "magnitude",
                            array_of(py, unbalances.iter().map(|u| u.1)).into_any(),
                        ),
                        (
                            "phase",
                            array_of(py, unbalances.iter().map(|u| u.2)).into_any(),
                        ),
                    ],
                )?
                .into_any(),
            ),
            ("damping", damping_dict(py, damping)?),
            ("nodes", index_array(py, &nodes).into_any()),
            ("z", array(py, &z).into_any()),
            ("x", matrix(py, n, x)?.into_any()),
            ("y", matrix(py, n, y)?.into_any()),
            (
                "orbit",
                dict(
                    py,
                    [
                        ("major", orbit(|e| e.major)?),
                        ("minor", orbit(|e| e.minor)?),
                        ("orientation", orbit(|e| e.orientation)?),
                        ("forward_radius", orbit(|e| e.forward_radius)?),
                        ("backward_radius", orbit(|e| e.backward_radius)?),
                        ("whirl", obj(py, whirl)?),
                    ],
                )?
                .into_any(),
            ),
            (
                "report",
                match &report {
                    Some(r) => report_dict(py, r)?.into_any(),
                    None => py.None().into_bound(py),
                },
            ),
            ("compute_time", obj(py, seconds)?),
        ],
    )
}

/// The model's `[rayleigh_damping]` as a dict (`eta` [1/s], `beta` [s], `basis`,
/// `basis_frequency` [rad/s] or None), or None without the table.
fn damping_dict<'py>(
    py: Python<'py>,
    damping: Option<(RayleighDamping, RayleighBasis)>,
) -> PyResult<Bound<'py, PyAny>> {
    let Some((damping, basis)) = damping else {
        return Ok(py.None().into_bound(py));
    };
    let (name, frequency) = match basis {
        RayleighBasis::WithSupportsAt { frequency } => ("with_supports_at", Some(frequency)),
        _ => ("structural", None),
    };
    dict(
        py,
        [
            ("eta", obj(py, damping.eta)?),
            ("beta", obj(py, damping.beta)?),
            ("basis", obj(py, name)?),
            ("basis_frequency", obj(py, frequency)?),
        ],
    )
    .map(Bound::into_any)
}

/// The test report at the probes as a dict: `operating_range` ((min, max) or None) and
/// `probes`, a list of dicts.
fn report_dict<'py>(py: Python<'py>, report: &UnbalanceReport) -> PyResult<Bound<'py, PyDict>> {
    let probes = report
        .probes
        .iter()
        .map(|p| probe_dict(py, p))
        .collect::<PyResult<Vec<_>>>()?;
    dict(
        py,
        [
            (
                "operating_range",
                obj(py, report.operating_range.map(|r| (r.min, r.max)))?,
            ),
            ("probes", PyList::new(py, probes)?.into_any()),
        ],
    )
}

/// One probe's 1X response: `node`, `angle` [rad], `reading` (complex 1X amplitude [m]),
/// `amplitude`, `peak_to_peak` [m], `phase_lag` (unwrapped [rad]) per speed, and `peaks`.
fn probe_dict<'py>(py: Python<'py>, p: &ProbeResponse) -> PyResult<Bound<'py, PyDict>> {
    let peaks = p
        .peaks
        .iter()
        .map(|peak| peak_dict(py, peak))
        .collect::<PyResult<Vec<_>>>()?;
    dict(
        py,
        [
            ("node", obj(py, p.probe.node)?),
            ("angle", obj(py, p.probe.angle)?),
            ("reading", array(py, &p.readings).into_any()),
            ("amplitude", array(py, &p.amplitude()).into_any()),
            ("peak_to_peak", array(py, &p.peak_to_peak()).into_any()),
            ("phase_lag", array(py, &p.phase_lag).into_any()),
            ("peaks", PyList::new(py, peaks)?.into_any()),
        ],
    )
}

/// One refined peak, with the keys of the CLI's report.
fn peak_dict<'py>(py: Python<'py>, p: &ResponsePeak) -> PyResult<Bound<'py, PyDict>> {
    let half_power = |point: HalfPowerPoint| {
        let status = match point {
            HalfPowerPoint::At(_) => "found",
            HalfPowerPoint::OutsideRange => "outside_range",
            HalfPowerPoint::Merged => "merged",
        };
        dict(
            py,
            [
                ("status", obj(py, status)?),
                ("speed", obj(py, point.speed())?),
            ],
        )
        .map(Bound::into_any)
    };
    let margin = match p.separation_margin {
        Some(m) => dict(
            py,
            [
                ("side", obj(py, m.side.name())?),
                ("reference_speed", obj(py, m.reference_speed)?),
                ("actual_percent", obj(py, m.actual_percent)?),
                ("required", obj(py, m.required.name())?),
                ("required_percent", obj(py, m.required.percent())?),
                ("pass", obj(py, m.pass)?),
            ],
        )?
        .into_any(),
        None => py.None().into_bound(py),
    };
    dict(
        py,
        [
            ("speed", obj(py, p.speed)?),
            ("amplitude", obj(py, p.amplitude)?),
            ("peak_to_peak", obj(py, p.peak_to_peak())?),
            ("phase_lag", obj(py, p.phase_lag)?),
            ("lower_half_power", half_power(p.lower)?),
            ("upper_half_power", half_power(p.upper)?),
            ("amplification_factor", obj(py, p.amplification_factor)?),
            ("separation_margin", margin),
        ],
    )
}
