//! The `[[constraint]]` section: fixed degrees of freedom.

use super::source::{FileError, KeyPath};
use super::{Add, Context, Entry, both, location, neither};
use crate::model::Dof;
use serde::{Deserialize, Serialize};

/// A `[[constraint]]` entry: DOFs of the node at `node` or `position` (exactly one) held
/// fixed, given as a list `dofs` or a `kind` (exactly one).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintEntry {
    /// Node index, from 0 at the left end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Axial position z \[m\] from the left end; must be a node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// The fixed DOFs, any of `"x"`, `"y"`, `"z"`, `"theta_x"`, `"theta_y"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dofs: Option<Vec<Dof>>,
    /// A usual set of fixed DOFs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<ConstraintKind>,
}

/// The usual constraints, written `"pinned"` and `"clamped"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstraintKind {
    /// x and y fixed, rotations free ([`RotorBuilder::pinned`](crate::RotorBuilder::pinned)).
    Pinned,
    /// x, y, θx and θy fixed ([`RotorBuilder::clamped`](crate::RotorBuilder::clamped)).
    Clamped,
}

impl Entry for ConstraintEntry {
    fn to_item(&self, _: &Context, path: &KeyPath) -> Result<Add, FileError> {
        let at = location(self.node, self.position, path)?;
        Ok(match (&self.dofs, self.kind) {
            (Some(dofs), None) => {
                let dofs = dofs.clone();
                Box::new(move |b| b.constrain(at, &dofs))
            }
            (None, Some(ConstraintKind::Pinned)) => Box::new(move |b| b.pinned(at)),
            (None, Some(ConstraintKind::Clamped)) => Box::new(move |b| b.clamped(at)),
            (Some(_), Some(_)) => return Err(both(path, "dofs", "kind")),
            (None, None) => return Err(neither(path, "dofs", "kind")),
        })
    }
}
