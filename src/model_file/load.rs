//! The load sections `[[unbalance]]`, `[[thermal_moment]]` and `[thermal]`: loads on the
//! built rotor, not part of it.

use super::source::{FileError, KeyPath};
use super::{both, first_failure, location, needs};
use crate::load::{
    ThermalFrame, ThermalLoad, ThermalLoadModel, ThermalMoment, Unbalance, UnbalanceLoad,
};
use crate::model::Rotor;
use serde::{Deserialize, Serialize};

/// An `[[unbalance]]` entry: an [`Unbalance`] at `node` or `position` (exactly one), given by
/// its `magnitude` m·e or by `mass` and `eccentricity` (exactly one of the two forms).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnbalanceEntry {
    /// Node index, from 0 at the left end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Axial position z \[m\] from the left end; must be a node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// Unbalance magnitude m·e \[kg·m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub magnitude: Option<f64>,
    /// Unbalanced mass m \[kg\] (with `eccentricity`, instead of `magnitude`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Eccentricity e \[m\] of `mass` from the axis (with `mass`, instead of `magnitude`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eccentricity: Option<f64>,
    /// Angle φ of the heavy spot at t = 0 \[rad\], from +x towards +y; default 0.
    #[serde(default)]
    pub phase: f64,
}

/// A `[[thermal_moment]]` entry: the restrained thermal moments of the cross-section at `node`
/// or `position` (exactly one); nodes without an entry have none.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThermalMomentEntry {
    /// Node index, from 0 at the left end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Axial position z \[m\] from the left end; must be a node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// m_x = ∫ E ε_T y dA \[N·m\] ([`ThermalMoment::m_x`]); default 0.
    #[serde(default)]
    pub m_x: f64,
    /// m_y = ∫ E ε_T x dA \[N·m\] ([`ThermalMoment::m_y`]); default 0.
    #[serde(default)]
    pub m_y: f64,
}

/// The `[thermal]` table: how the `[[thermal_moment]]` entries load the rotor.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThermalEntry {
    /// The load model; default [`ThermalLoadModel::Consistent`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<ThermalLoadModel>,
    /// The frame the bow is fixed to; default [`ThermalFrame::StatorFixed`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<ThermalFrame>,
}

/// An entry placed at a node of the rotor.
trait AtNode {
    /// `node` and `position`, of which the entry gives exactly one.
    fn place(&self) -> (Option<usize>, Option<f64>);

    /// The node of the entry at `path`; `what` names it in the error, as the model names the
    /// things it places (`"unbalance 2"`).
    fn node(&self, rotor: &Rotor, path: &KeyPath, what: String) -> Result<usize, FileError> {
        let (node, position) = self.place();
        let at = location(node, position, path)?;
        rotor
            .node_at(at, &what)
            .map_err(|e| FileError::from_error(path, &e))
    }

    /// The key of the place the entry gives.
    fn place_key(&self) -> &'static str {
        match self.place() {
            (Some(_), _) => "node",
            _ => "position",
        }
    }
}

impl AtNode for UnbalanceEntry {
    fn place(&self) -> (Option<usize>, Option<f64>) {
        (self.node, self.position)
    }
}

impl AtNode for ThermalMomentEntry {
    fn place(&self) -> (Option<usize>, Option<f64>) {
        (self.node, self.position)
    }
}

impl UnbalanceEntry {
    fn to_unbalance(&self, node: usize, path: &KeyPath) -> Result<Unbalance, FileError> {
        match (self.magnitude, self.mass, self.eccentricity) {
            (Some(magnitude), None, None) => Ok(Unbalance {
                node,
                magnitude,
                phase: self.phase,
            }),
            (None, Some(mass), Some(e)) => Ok(Unbalance::disk(node, mass, e, self.phase)),
            (Some(_), Some(_), _) => Err(both(path, "magnitude", "mass")),
            (Some(_), None, Some(_)) => Err(both(path, "magnitude", "eccentricity")),
            (None, Some(_), None) => Err(needs(path, "mass", "eccentricity")),
            (None, None, Some(_)) => Err(needs(path, "eccentricity", "mass")),
            (None, None, None) => Err(FileError::at(
                path.clone(),
                "needs `magnitude`, or `mass` and `eccentricity`",
            )),
        }
    }

    /// An error about the magnitude points at the key it comes from.
    fn retarget(&self, error: &mut FileError) {
        match (self.mass, self.magnitude) {
            (Some(mass), None) if !mass.is_finite() => error.retarget("magnitude", "mass"),
            (Some(_), None) => error.retarget("magnitude", "eccentricity"),
            _ => {}
        }
    }
}

/// Builds `make(n)` of all `len` entries of the section at `section`; when that fails, the
/// error is that of the first entry, in file order, whose addition makes it fail (found by
/// bisection, as for the rotor's entries), adjusted by `retarget` of that entry's index.
fn checked<L>(
    section: &KeyPath,
    len: usize,
    make: impl Fn(usize) -> crate::Result<L>,
    retarget: impl Fn(usize, &mut FileError),
) -> Result<L, FileError> {
    make(len).map_err(|error| match first_failure(len, |n| make(n).err()) {
        Some((i, e)) => {
            let mut error = FileError::from_error(&section.index(i), &e);
            retarget(i, &mut error);
            error
        }
        None => FileError::from_error(section, &error),
    })
}

/// The `[[unbalance]]` entries as a load on `rotor`; `None` without entries.
pub(super) fn unbalance_load(
    entries: &[UnbalanceEntry],
    rotor: &Rotor,
) -> Result<Option<UnbalanceLoad>, FileError> {
    if entries.is_empty() {
        return Ok(None);
    }
    let section = KeyPath::root().key("unbalance");
    let unbalances = entries
        .iter()
        .enumerate()
        .map(|(i, entry)| {
            let path = section.index(i);
            let node = entry.node(rotor, &path, format!("unbalance {i}"))?;
            entry.to_unbalance(node, &path)
        })
        .collect::<Result<Vec<_>, FileError>>()?;
    checked(
        &section,
        unbalances.len(),
        |n| UnbalanceLoad::new(rotor, unbalances[..n].to_vec()),
        |i, error| entries[i].retarget(error),
    )
    .map(Some)
}

/// The `[[thermal_moment]]` entries, with the settings of `[thermal]`, as a load on `rotor`;
/// `None` without entries.
pub(super) fn thermal_load(
    entries: &[ThermalMomentEntry],
    settings: Option<&ThermalEntry>,
    rotor: &Rotor,
) -> Result<Option<ThermalLoad>, FileError> {
    if entries.is_empty() {
        return Ok(None);
    }
    let section = KeyPath::root().key("thermal_moment");
    // The entry that gave each node its moment.
    let mut given: Vec<Option<usize>> = vec![None; rotor.n_nodes()];
    let mut moments = Vec::with_capacity(entries.len());
    for (i, entry) in entries.iter().enumerate() {
        let path = section.index(i);
        let node = entry.node(rotor, &path, format!("thermal moment {i}"))?;
        if let Some(first) = given[node].replace(i) {
            return Err(FileError::at(
                path.key(entry.place_key()),
                format!("node {node} already has a thermal moment, from thermal_moment[{first}]"),
            ));
        }
        let moment = ThermalMoment {
            m_x: entry.m_x,
            m_y: entry.m_y,
        };
        moments.push((node, moment));
    }
    let at_nodes = |n: usize| {
        let mut all = vec![ThermalMoment::default(); rotor.n_nodes()];
        for &(node, moment) in &moments[..n] {
            all[node] = moment;
        }
        ThermalLoad::at_nodes(rotor, all)
    };
    let load = checked(&section, moments.len(), at_nodes, |_, _| {})?;
    let settings = settings.cloned().unwrap_or_default();
    Ok(Some(
        load.model(settings.model.unwrap_or_default())
            .frame(settings.frame.unwrap_or_default()),
    ))
}
