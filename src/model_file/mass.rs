//! The `[[disk]]` and `[[point_mass]]` sections: rigid masses attached to nodes.

use super::source::{FileError, KeyPath};
use super::{Add, Context, Entry, location};
use crate::element::{Disk, PointMass};
use serde::{Deserialize, Serialize};

/// A `[[disk]]` entry: a rigid [`Disk`] at `node` or `position` (exactly one).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiskEntry {
    /// Node index, from 0 at the left end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Axial position z \[m\] from the left end; must be a node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// Mass \[kg\].
    pub mass: f64,
    /// Diametral (transverse) mass moment of inertia \[kg·m²\].
    pub diametral_inertia: f64,
    /// Polar mass moment of inertia \[kg·m²\].
    pub polar_inertia: f64,
}

impl Entry for DiskEntry {
    fn to_item(&self, _: &Context, path: &KeyPath) -> Result<Add, FileError> {
        let at = location(self.node, self.position, path)?;
        let disk = Disk::new(self.mass, self.diametral_inertia, self.polar_inertia);
        Ok(Box::new(move |b| b.disk(at, disk)))
    }
}

/// A `[[point_mass]]` entry: a [`PointMass`] at `node` or `position` (exactly one).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointMassEntry {
    /// Node index, from 0 at the left end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Axial position z \[m\] from the left end; must be a node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// Mass \[kg\].
    pub mass: f64,
}

impl Entry for PointMassEntry {
    fn to_item(&self, _: &Context, path: &KeyPath) -> Result<Add, FileError> {
        let at = location(self.node, self.position, path)?;
        let mass = PointMass::new(self.mass);
        Ok(Box::new(move |b| b.point_mass(at, mass)))
    }
}
