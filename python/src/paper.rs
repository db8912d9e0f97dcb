//! `rotordyn.paper.run_case()`: one case of the paper's Section 4 study
//! ([`rotordyn::paper::study::run_case`]) as a dict of its [`CaseSummary`] and the disk-node
//! histories.

use crate::convert::{array, choice, compute, dict, obj};
use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyDict, PyList};
use rotordyn::TimeHistory;
use rotordyn::paper::study::{self, Case, CaseSummary, LoopMode, StudySettings, Variant};

/// Runs one case of the paper study: `variant` ("paper", "consistent", "exact",
/// "nonlinear_thermal") at `bias_current` [A], `speed` [rad/s] and `ambient` [°C], with the
/// time-response settings (defaults: the study's, 60 revolutions, 40 discarded, 1024 steps
/// per revolution, Rayleigh ξ = 0.01).
///
/// Returns a dict of the case summary (SI units; per direction `[x, y]` arrays:
/// `peak_to_peak`, `orbit_centre`, `dominant_frequency`, `amplitude_1x`, `ratio_1x`,
/// `harmonic_amplitude`, `static_displacement`; `exact_max_real_part`, `least_damped` and
/// `unstable_modes` (dicts: `eigenvalue` complex, `damping_ratio`, `class`, `whirl`),
/// `sensitivity_peak`, `sensitivity_peak_frequency`, `sensitivity_zone` (or None), the
/// `frozen_*`/`sampled_*` results of the "exact" variant (else None), `max_rotor_temperature`,
/// `mean_rotor_temperature`, `disk_thermal_moment`, `warnings`, `run_time`) with the case
/// (`variant`, `bias_current`, `speed`, `ambient`), and the disk-node histories `history`,
/// `frozen`, `sampled` (dicts of numpy arrays `times`, `x`, `y`, or None), `compute_time` [s].
#[pyfunction]
#[pyo3(signature = (
    variant, bias_current, speed, ambient, *, revolutions = 60.0, discard = 40.0,
    steps_per_revolution = 1024, damping_ratio = 0.01
))]
#[allow(clippy::too_many_arguments)] // the keyword arguments of the Python function
pub(crate) fn run_paper_case<'py>(
    py: Python<'py>,
    variant: &str,
    bias_current: f64,
    speed: f64,
    ambient: f64,
    revolutions: f64,
    discard: f64,
    steps_per_revolution: usize,
    damping_ratio: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let variant = Variant::ALL
        .into_iter()
        .find(|v| v.name() == variant)
        .ok_or_else(|| choice("variant", variant, &Variant::ALL.map(Variant::name)))?;
    let case = Case {
        variant,
        bias_current,
        speed,
        ambient,
    };
    let settings = StudySettings {
        revolutions,
        discard,
        steps_per_revolution,
        damping_ratio,
    };
    let computed = compute(py, || study::run_case(&case, &settings))?;
    let result = computed.value;
    let d = summary_dict(py, &result.summary)?;
    d.set_item("history", history_dict(py, Some(&result.history))?)?;
    d.set_item("frozen", history_dict(py, result.frozen.as_ref())?)?;
    d.set_item("sampled", history_dict(py, result.sampled.as_ref())?)?;
    d.set_item("compute_time", computed.seconds)?;
    Ok(d)
}

/// The summary of a case as a dict.
fn summary_dict<'py>(py: Python<'py>, s: &CaseSummary) -> PyResult<Bound<'py, PyDict>> {
    let pair = |v: [f64; 2]| array(py, &v).into_any();
    let opt_pair = |v: Option<[f64; 2]>| match v {
        Some(v) => pair(v),
        None => py.None().into_bound(py),
    };
    let unstable = s
        .unstable_modes
        .iter()
        .map(|m| mode_dict(py, m))
        .collect::<PyResult<Vec<_>>>()?;
    dict(
        py,
        [
            ("variant", obj(py, s.case.variant.name())?),
            ("bias_current", obj(py, s.case.bias_current)?),
            ("speed", obj(py, s.case.speed)?),
            ("ambient", obj(py, s.case.ambient)?),
            ("peak_to_peak", pair(s.peak_to_peak)),
            ("orbit_centre", pair(s.orbit_centre)),
            ("dominant_frequency", pair(s.dominant_frequency)),
            ("amplitude_1x", pair(s.amplitude_1x)),
            ("ratio_1x", pair(s.ratio_1x)),
            ("harmonic_amplitude", pair(s.harmonic_amplitude)),
            ("static_displacement", pair(s.static_displacement)),
            ("exact_max_real_part", obj(py, s.exact_max_real_part)?),
            ("least_damped", mode_dict(py, &s.least_damped)?.into_any()),
            ("unstable_modes", PyList::new(py, unstable)?.into_any()),
            ("sensitivity_peak", obj(py, s.sensitivity_peak)?),
            (
                "sensitivity_peak_frequency",
                obj(py, s.sensitivity_peak_frequency)?,
            ),
            (
                "sensitivity_zone",
                obj(py, s.sensitivity_zone.map(|z| z.name()))?,
            ),
            ("frozen_peak_to_peak", opt_pair(s.frozen_peak_to_peak)),
            ("frozen_orbit_centre", opt_pair(s.frozen_orbit_centre)),
            ("sampled_peak_to_peak", opt_pair(s.sampled_peak_to_peak)),
            ("sampled_growth", obj(py, s.sampled_growth)?),
            ("max_rotor_temperature", obj(py, s.max_rotor_temperature)?),
            ("mean_rotor_temperature", obj(py, s.mean_rotor_temperature)?),
            ("disk_thermal_moment", obj(py, s.disk_thermal_moment)?),
            ("warnings", obj(py, s.warnings.clone())?),
            ("run_time", obj(py, s.run_time)?),
        ],
    )
}

/// A mode of the exact closed loop as a dict.
fn mode_dict<'py>(py: Python<'py>, m: &LoopMode) -> PyResult<Bound<'py, PyDict>> {
    dict(
        py,
        [
            (
                "eigenvalue",
                PyComplex::from_doubles(py, m.eigenvalue.re, m.eigenvalue.im).into_any(),
            ),
            ("damping_ratio", obj(py, m.damping_ratio)?),
            ("class", obj(py, m.class.name())?),
            ("whirl", obj(py, m.whirl.name())?),
        ],
    )
}

/// The disk-node history (`times`, `x`, `y`), or None.
fn history_dict<'py>(py: Python<'py>, h: Option<&TimeHistory>) -> PyResult<Bound<'py, PyAny>> {
    let Some(h) = h else {
        return Ok(py.None().into_bound(py));
    };
    let first = |v: &[Vec<f64>]| array(py, v.first().map_or(&[][..], Vec::as_slice)).into_any();
    dict(
        py,
        [
            ("times", array(py, &h.times).into_any()),
            ("x", first(&h.x)),
            ("y", first(&h.y)),
        ],
    )
    .map(Bound::into_any)
}
