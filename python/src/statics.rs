//! `Model.statics()`: the static deflection under gravity ([`Statics`]), as `rotordyn static`.

use crate::convert::{array, array_of, compute, dict, index_array, matrix, obj};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotordyn::{Rotor, StaticSupportModel, Statics};

/// The static solution of `rotor`, its supports frozen at `frozen_at` [rad/s] if given.
pub(crate) fn run<'py>(
    py: Python<'py>,
    rotor: &Rotor,
    frozen_at: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let support_model = match frozen_at {
        Some(frequency) => StaticSupportModel::FrozenAt { frequency },
        None => StaticSupportModel::Consistent,
    };
    let solved = compute(py, || {
        Statics::new(rotor).support_model(support_model).solve()
    })?;
    let solution = &solved.value;
    let supports = rotor.supports();
    let reactions = &solution.constraint_reactions;
    let reaction_nodes: Vec<usize> = reactions.iter().map(|r| r.node).collect();
    let reaction_dofs: Vec<&str> = reactions.iter().map(|r| r.dof.name()).collect();
    let reaction_values: Vec<f64> = reactions.iter().map(|r| r.value).collect();
    dict(
        py,
        [
            (
                "support_model",
                obj(
                    py,
                    if frozen_at.is_some() {
                        "frozen_at"
                    } else {
                        "consistent"
                    },
                )?,
            ),
            ("frozen_at", obj(py, frozen_at)?),
            ("total_mass", obj(py, rotor.total_mass())?),
            ("gravity", array_of(py, rotor.gravity()).into_any()),
            ("z", array(py, rotor.node_positions()).into_any()),
            (
                "displacements",
                matrix(py, 5, solution.displacements.iter().copied())?.into_any(),
            ),
            (
                "support_forces",
                matrix(py, 2, solution.support_forces.iter().copied())?.into_any(),
            ),
            (
                "support_nodes",
                index_array(py, supports.iter().map(|s| s.node)).into_any(),
            ),
            (
                "sensor_nodes",
                index_array(py, supports.iter().map(|s| s.sensor_node)).into_any(),
            ),
            (
                "constraint_reactions",
                dict(
                    py,
                    [
                        ("node", index_array(py, &reaction_nodes).into_any()),
                        ("dof", obj(py, reaction_dofs)?),
                        ("value", array(py, &reaction_values).into_any()),
                    ],
                )?
                .into_any(),
            ),
            ("condition", obj(py, solution.condition)?),
            ("compute_time", obj(py, solved.seconds)?),
        ],
    )
}
