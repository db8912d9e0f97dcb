//! `Model.modal()` and `Model.campbell()`: damped gyroscopic modes at one speed ([`Modal`]) and
//! over a speed range ([`Campbell`]), as `rotordyn modal` and `rotordyn campbell`.

use crate::convert::{self, array, array_of, compute, dict, index_array, matrix, obj, or_nan};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotordyn::{Campbell, Modal, Mode, Rotor};

/// The `modes` lowest damped modes of `rotor` at `speed` [rad/s].
pub(crate) fn modal<'py>(
    py: Python<'py>,
    rotor: &Rotor,
    speed: f64,
    modes: usize,
    policy: &str,
    solver: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let (policy_name, policy) = (policy, convert::policy(policy)?);
    let solver = convert::solver(solver)?;
    let solved = compute(py, || {
        Modal::new(rotor)
            .speed(speed)
            .modes(modes)
            .policy(policy)
            .solver(solver)
            .solve()
    })?;
    let solution = &solved.value;
    let stability = &solution.stability;
    dict(
        py,
        [
            ("speed", obj(py, solution.speed)?),
            ("policy", obj(py, policy_name)?),
            ("solver", obj(py, solution.solver.name())?),
            ("modes", modes_dict(py, rotor, &solution.modes)?.into_any()),
            (
                "heavily_damped",
                modes_dict(py, rotor, &solution.heavily_damped)?.into_any(),
            ),
            ("overdamped", array(py, &solution.overdamped).into_any()),
            (
                "stability",
                dict(
                    py,
                    [
                        ("max_real_part", obj(py, stability.max_real_part)?),
                        ("stable", obj(py, stability.stable)?),
                        ("least_damped", obj(py, stability.least_damped)?),
                        ("complete", obj(py, stability.complete)?),
                        ("reliable", obj(py, stability.reliable)?),
                        ("residual", obj(py, stability.residual)?),
                    ],
                )?
                .into_any(),
            ),
            ("compute_time", obj(py, solved.seconds)?),
        ],
    )
}

/// `modes` as a dict of arrays, one entry per mode.
fn modes_dict<'py>(py: Python<'py>, rotor: &Rotor, modes: &[Mode]) -> PyResult<Bound<'py, PyDict>> {
    let field = |f: fn(&Mode) -> f64| array_of(py, modes.iter().map(f)).into_any();
    dict(
        py,
        [
            (
                "eigenvalue",
                array_of(py, modes.iter().map(|m| m.eigenvalue)).into_any(),
            ),
            ("damped_frequency", field(|m| m.damped_frequency)),
            ("natural_frequency", field(|m| m.natural_frequency)),
            ("damping_ratio", field(|m| m.damping_ratio)),
            ("log_dec", field(|m| m.log_dec)),
            (
                "whirl",
                obj(py, modes.iter().map(|m| m.whirl.name()).collect::<Vec<_>>())?,
            ),
            ("whirl_ratio", field(|m| m.whirl_ratio)),
            ("support_frequency", field(|m| or_nan(m.support_frequency))),
            ("residual", field(|m| m.residual)),
            (
                "shape",
                matrix(
                    py,
                    rotor.n_dofs(),
                    modes.iter().map(|m| m.shape.iter().copied()),
                )?
                .into_any(),
            ),
        ],
    )
}

/// The Campbell diagram of `rotor` over `speeds` [rad/s].
#[allow(clippy::too_many_arguments)] // the keyword arguments of the Python method
pub(crate) fn campbell<'py>(
    py: Python<'py>,
    rotor: &Rotor,
    speeds: Vec<f64>,
    modes: usize,
    orders: Vec<f64>,
    policy: &str,
    solver: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let (policy_name, policy) = (policy, convert::policy(policy)?);
    let solver = convert::solver(solver)?;
    let solved = compute(py, || {
        Campbell::new(rotor)
            .speeds(speeds)
            .orders(&orders)
            .modes(modes)
            .policy(policy)
            .solver(solver)
            .solve()
    })?;
    let diagram = &solved.value;
    let n_speeds = diagram.speeds.len();
    let branches = &diagram.branches;
    let per_branch = |f: fn(&rotordyn::analysis::Branch) -> &Vec<f64>| {
        matrix(py, n_speeds, branches.iter().map(|b| f(b).iter().copied())).map(Bound::into_any)
    };
    let critical = &diagram.critical_speeds;
    let per_critical = |f: fn(&rotordyn::analysis::CriticalSpeed) -> f64| {
        array_of(py, critical.iter().map(f)).into_any()
    };
    dict(
        py,
        [
            ("speeds", array(py, &diagram.speeds).into_any()),
            ("orders", array(py, &orders).into_any()),
            ("policy", obj(py, policy_name)?),
            ("solver", obj(py, diagram.solver.name())?),
            (
                "branches",
                dict(
                    py,
                    [
                        (
                            "whirl",
                            obj(
                                py,
                                branches.iter().map(|b| b.whirl.name()).collect::<Vec<_>>(),
                            )?,
                        ),
                        ("damped_frequency", per_branch(|b| &b.damped_frequency)?),
                        ("log_dec", per_branch(|b| &b.log_dec)?),
                        ("damping_ratio", per_branch(|b| &b.damping_ratio)?),
                        ("whirl_ratio", per_branch(|b| &b.whirl_ratio)?),
                        (
                            "whirl_per_speed",
                            obj(
                                py,
                                branches
                                    .iter()
                                    .map(|b| b.whirl_per_speed.iter().map(|w| w.name()).collect())
                                    .collect::<Vec<Vec<_>>>(),
                            )?,
                        ),
                    ],
                )?
                .into_any(),
            ),
            (
                "critical_speeds",
                dict(
                    py,
                    [
                        (
                            "branch",
                            index_array(py, critical.iter().map(|c| c.branch)).into_any(),
                        ),
                        ("order", per_critical(|c| c.order)),
                        ("speed", per_critical(|c| c.speed)),
                        ("frequency", per_critical(|c| c.frequency)),
                        (
                            "whirl",
                            obj(
                                py,
                                critical.iter().map(|c| c.whirl.name()).collect::<Vec<_>>(),
                            )?,
                        ),
                        ("whirl_ratio", per_critical(|c| c.whirl_ratio)),
                        (
                            "refined",
                            array_of(py, critical.iter().map(|c| c.refined)).into_any(),
                        ),
                        ("accuracy", per_critical(|c| c.accuracy)),
                    ],
                )?
                .into_any(),
            ),
            ("stability_threshold", obj(py, diagram.stability_threshold)?),
            ("stable", array(py, &diagram.stable).into_any()),
            (
                "max_real_part",
                array(py, &diagram.max_real_part).into_any(),
            ),
            ("compute_time", obj(py, solved.seconds)?),
        ],
    )
}
