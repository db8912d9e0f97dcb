//! The `[[shaft]]` section: shaft segments, left to right.

use super::source::{FileError, KeyPath};
use super::{Add, Context, Entry};
use crate::model::ShaftSegment;
use serde::{Deserialize, Serialize};

/// A `[[shaft]]` entry: a uniform [`ShaftSegment`], appended to the right end of the shaft.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftEntry {
    /// Segment length \[m\].
    pub length: f64,
    /// Outer diameter \[m\].
    pub outer_diameter: f64,
    /// Inner (bore) diameter \[m\]; default 0 (solid).
    #[serde(default)]
    pub inner_diameter: f64,
    /// Name of a `[[material]]` of the file.
    pub material: String,
    /// Number of equal shaft elements, ≥ 1; default 1 (at most
    /// [`MAX_ELEMENTS`](super::MAX_ELEMENTS) in all segments).
    #[serde(default = "one")]
    pub elements: usize,
}

fn one() -> usize {
    1
}

impl Default for ShaftEntry {
    /// A zero-length solid segment of one element, with no material named.
    fn default() -> Self {
        Self {
            length: 0.0,
            outer_diameter: 0.0,
            inner_diameter: 0.0,
            material: String::new(),
            elements: 1,
        }
    }
}

impl Entry for ShaftEntry {
    fn to_item(&self, context: &Context, path: &KeyPath) -> Result<Add, FileError> {
        let material = context
            .materials
            .get(&self.material, &path.key("material"))?;
        let segment = ShaftSegment::hollow(
            self.length,
            self.outer_diameter,
            self.inner_diameter,
            material,
        )
        .with_elements(self.elements);
        Ok(Box::new(move |b| b.shaft(segment.clone())))
    }
}
