//! CSV import (feature `csv`): temperature points `x,y,z,temperature` \[m, °C\] (e.g. node
//! temperatures exported by ANSYS or COMSOL) and sectional thermal moments `z,m_x,m_y`
//! \[m, N·m\].
//!
//! The first line is a header naming the columns (case and surrounding spaces ignored, other
//! columns allowed, any order); every record must hold a finite number in each named column.
//! Errors are [`Error::DataFile`] with the line, or [`Error::Io`].

use crate::error::{Error, Result};
use crate::load::ThermalMoment;
use std::path::Path;

/// Reads the columns `names` of every record of the CSV file at `path`.
fn read_columns<const N: usize>(path: &Path, names: [&str; N]) -> Result<Vec<[f64; N]>> {
    let shown = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|e| Error::Io {
        path: shown.clone(),
        message: e.to_string(),
    })?;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(file);
    let error = |line: usize, message: String| Error::DataFile {
        path: shown.clone(),
        line,
        message,
    };
    let header = reader
        .headers()
        .map_err(|e| error(1, e.to_string()))?
        .clone();
    let mut index = [0; N];
    for (slot, name) in index.iter_mut().zip(names) {
        *slot = header
            .iter()
            .position(|h| h.eq_ignore_ascii_case(name))
            .ok_or_else(|| error(1, format!("no column `{name}` (need {})", names.join(", "))))?;
    }
    let mut rows = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let line = k + 2;
        let record = record.map_err(|e| error(line, e.to_string()))?;
        let mut row = [0.0; N];
        for ((value, &i), name) in row.iter_mut().zip(&index).zip(names) {
            let text = record.get(i).unwrap_or("");
            *value = text
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    error(line, format!("`{name}` = `{text}` is not a finite number"))
                })?;
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(error(0, "no records".into()));
    }
    Ok(rows)
}

/// Temperature points `[x, y, z, T]` from a CSV file with columns `x,y,z,temperature`, for
/// [`SectionField::fit_points`](super::SectionField::fit_points).
///
/// # Errors
/// [`Error::Io`] if the file cannot be read; [`Error::DataFile`] for a missing column, a
/// malformed record, a value that is not a finite number, or no records.
pub fn read_temperature_points(path: impl AsRef<Path>) -> Result<Vec<[f64; 4]>> {
    read_columns(path.as_ref(), ["x", "y", "z", "temperature"])
}

/// Sectional thermal moments `(z, moment)` from a CSV file with columns `z,m_x,m_y`, for
/// [`moments_at_nodes`](super::moments_at_nodes).
///
/// # Errors
/// As [`read_temperature_points`].
pub fn read_thermal_moments(path: impl AsRef<Path>) -> Result<Vec<(f64, ThermalMoment)>> {
    Ok(read_columns(path.as_ref(), ["z", "m_x", "m_y"])?
        .into_iter()
        .map(|[z, m_x, m_y]| (z, ThermalMoment { m_x, m_y }))
        .collect())
}
