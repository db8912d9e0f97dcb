//! Matrix Market coordinate files (NIST, Boisvert, Pozo & Remington, *The Matrix Market
//! Exchange Formats: Initial Design*, NISTIR 5935, 1996): the sparse text format that MATLAB
//! (`mmread.m`), SciPy (`scipy.io.mmread`), Julia (`MatrixMarket.jl`) and most sparse
//! libraries read.
//!
//! ```text
//! %%MatrixMarket matrix coordinate real symmetric
//! % comment lines
//! ROWS COLUMNS ENTRIES
//! i j a_ij            (1-based, one stored entry a line)
//! ```
//!
//! **Symmetry.** The writer chooses the header from the matrix ([`Symmetry::of`]): `symmetric`
//! if `|a_ij − a_ji| ≤ tol · max(|a_ij|, |a_ji|)` for every pair, `skew-symmetric` if
//! `|a_ij + a_ji| ≤ tol · max(|a_ij|, |a_ji|)` (so an exactly zero diagonal), else `general`,
//! entry by entry relative with `tol` = [`SYMMETRY_TOLERANCE`], so that an entry is never
//! judged against another of other units (a stiffness in N/m against one in N·m/rad), and an
//! entry whose mirror is missing is never symmetric; the zero matrix counts as symmetric. A
//! symmetric file stores the lower triangle `i ≥ j`, a skew-symmetric one the strict lower
//! triangle `i > j`; a reader mirrors them (`a_ji = a_ij`, resp. `−a_ij`).
//!
//! **Precision.** Values are written with 17 significant digits (`{:.16e}`, e.g.
//! `-1.2345678901234567e-3`), enough to identify every `f64`: a matrix read back is the one
//! written, bit for bit, when it is general or exactly (skew-)symmetric, as the assembled
//! M, K, G and supports are; one that is (skew-)symmetric only to the tolerance is read back
//! with its upper triangle mirrored from the lower, each entry within `tol` of its own value.
//! Exact zeros are not stored.

use crate::error::{Error, Result};
use crate::linalg::{SparseColMat, Triplet};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

/// The relative tolerance of [`Symmetry::of`], entry by entry: `|a_ij ∓ a_ji| ≤ tol ·
/// max(|a_ij|, |a_ji|)`. A few dozen roundings: far below any physical asymmetry (a
/// cross-coupled bearing's `k_xy ≠ k_yx`, a gyroscopic term), above the rounding of a product
/// or of sums taken in another order.
pub const SYMMETRY_TOLERANCE: f64 = 1e-14;

/// The largest number of rows or columns [`parse_matrix_market`] accepts: a guard against a
/// corrupt or hostile size line before anything of that size is allocated.
pub const MAX_ORDER: usize = 10_000_000;

/// The symmetry field of a Matrix Market header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Symmetry {
    /// Every entry stored.
    General,
    /// `a_ji = a_ij`; the lower triangle `i ≥ j` stored.
    Symmetric,
    /// `a_ji = −a_ij`, zero diagonal; the strict lower triangle `i > j` stored.
    SkewSymmetric,
}

impl Symmetry {
    /// The symmetry of `a` to [`SYMMETRY_TOLERANCE`] (module docs); `General` for a matrix
    /// that is not square.
    pub fn of(a: &SparseColMat<usize, f64>) -> Symmetry {
        Symmetry::to_tolerance(a, SYMMETRY_TOLERANCE)
    }

    /// The symmetry of `a` to the relative tolerance `tol`, entry by entry: `Symmetric` if
    /// `|a_ij − a_ji| ≤ tol · max(|a_ij|, |a_ji|)` for all i, j, else `SkewSymmetric` if
    /// `|a_ij + a_ji| ≤ tol · max(|a_ij|, |a_ji|)`, else `General`; `tol = 0` asks for exact
    /// equality.
    pub fn to_tolerance(a: &SparseColMat<usize, f64>, tol: f64) -> Symmetry {
        if a.nrows() != a.ncols() {
            return Symmetry::General;
        }
        let entries = stored_entries(a);
        let holds = |sign: f64| {
            entries.iter().all(|(&(i, j), &v)| {
                let mirror = entries.get(&(j, i)).copied().unwrap_or(0.0);
                (v - sign * mirror).abs() <= tol * v.abs().max(mirror.abs())
            })
        };
        if holds(1.0) {
            Symmetry::Symmetric
        } else if holds(-1.0) {
            Symmetry::SkewSymmetric
        } else {
            Symmetry::General
        }
    }

    /// The header word: `general`, `symmetric` or `skew-symmetric`.
    pub fn name(self) -> &'static str {
        match self {
            Symmetry::General => "general",
            Symmetry::Symmetric => "symmetric",
            Symmetry::SkewSymmetric => "skew-symmetric",
        }
    }

    /// Whether a file of this symmetry stores the entry at row `i`, column `j` (0-based).
    fn stores(self, i: usize, j: usize) -> bool {
        match self {
            Symmetry::General => true,
            Symmetry::Symmetric => i >= j,
            Symmetry::SkewSymmetric => i > j,
        }
    }

    /// The mirrored entry `a_ji` of a stored `a_ij`, `i ≠ j`, if the symmetry implies one.
    fn mirror(self, value: f64) -> Option<f64> {
        match self {
            Symmetry::General => None,
            Symmetry::Symmetric => Some(value),
            Symmetry::SkewSymmetric => Some(-value),
        }
    }
}

/// The non-zero entries of `a` by (row, column).
fn stored_entries(a: &SparseColMat<usize, f64>) -> HashMap<(usize, usize), f64> {
    let mut entries = HashMap::with_capacity(a.compute_nnz());
    for j in 0..a.ncols() {
        for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
            if v != 0.0 {
                *entries.entry((i, j)).or_insert(0.0) += v;
            }
        }
    }
    entries
}

/// The number of non-zero entries of `a` (exact zeros that the sparse structure stores not
/// counted).
pub fn nonzeros(a: &SparseColMat<usize, f64>) -> usize {
    (0..a.ncols())
        .map(|j| a.val_of_col(j).iter().filter(|v| **v != 0.0).count())
        .sum()
}

/// A Matrix Market text of `a`, written as [`to_matrix_market`] does.
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixMarketText {
    /// The file's text.
    pub text: String,
    /// Its header's symmetry.
    pub symmetry: Symmetry,
    /// The entries stored (the size line's third number).
    pub entries: usize,
}

/// `a` as a Matrix Market coordinate real file: the banner with the symmetry of
/// [`Symmetry::of`], `comments` as `%` lines (one per line of each comment), the size line
/// and the stored entries column by column, 1-based, 17 significant digits.
///
/// # Errors
/// [`Error::Numerical`] for a non-finite entry (named by its 1-based row and column).
pub fn to_matrix_market(
    a: &SparseColMat<usize, f64>,
    comments: &[String],
) -> Result<MatrixMarketText> {
    let symmetry = Symmetry::of(a);
    let mut body = String::new();
    let mut entries = 0;
    for j in 0..a.ncols() {
        for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
            if !v.is_finite() {
                return Err(Error::Numerical {
                    what: "matrix market export",
                    reason: format!("entry ({}, {}) is {v}", i + 1, j + 1),
                });
            }
            if v != 0.0 && symmetry.stores(i, j) {
                // Writing to a String cannot fail.
                let _ = writeln!(body, "{} {} {v:.16e}", i + 1, j + 1);
                entries += 1;
            }
        }
    }
    let mut text = format!(
        "%%MatrixMarket matrix coordinate real {}\n",
        symmetry.name()
    );
    for line in comments.iter().flat_map(|c| c.lines()) {
        let _ = writeln!(text, "% {line}");
    }
    let _ = writeln!(text, "{} {} {entries}", a.nrows(), a.ncols());
    text.push_str(&body);
    Ok(MatrixMarketText {
        text,
        symmetry,
        entries,
    })
}

/// Writes `a` to `path` as [`to_matrix_market`].
///
/// # Errors
/// As [`to_matrix_market`]; [`Error::Io`] if the file cannot be written.
pub fn write_matrix_market(
    path: impl AsRef<Path>,
    a: &SparseColMat<usize, f64>,
    comments: &[String],
) -> Result<MatrixMarketText> {
    let written = to_matrix_market(a, comments)?;
    super::write_file(path.as_ref(), &written.text)?;
    Ok(written)
}

/// Reads a Matrix Market coordinate file of `real` or `integer` values, of any symmetry but
/// `hermitian` (module docs), into a sparse matrix; entries given twice are summed.
///
/// # Errors
/// [`Error::Io`] if the file cannot be read; as [`parse_matrix_market`] otherwise, with the
/// path in the error.
pub fn read_matrix_market(path: impl AsRef<Path>) -> Result<SparseColMat<usize, f64>> {
    let path = path.as_ref();
    let text = crate::error::read_text(path)?;
    parse(&text, &path.display().to_string())
}

/// Parses the text of a Matrix Market coordinate file as [`read_matrix_market`].
///
/// # Errors
/// [`Error::DataFile`] (path `"(text)"`) naming the line: a missing or other banner (`array`
/// format, `complex` or `pattern` values, `hermitian`), a size line that is not three integers
/// or has more than [`MAX_ORDER`] rows or columns, an entry that is not `i j value` with
/// 1 ≤ i ≤ rows, 1 ≤ j ≤ columns and a finite value, an entry outside the stored triangle of a
/// symmetric or skew-symmetric file, or a count of entries other than the size line's.
pub fn parse_matrix_market(text: &str) -> Result<SparseColMat<usize, f64>> {
    parse(text, "(text)")
}

fn parse(text: &str, path: &str) -> Result<SparseColMat<usize, f64>> {
    let error = |line: usize, message: String| Error::DataFile {
        path: path.to_owned(),
        line,
        message,
    };
    let mut lines = text.lines().enumerate().map(|(k, l)| (k + 1, l.trim()));
    let (_, banner) = lines
        .next()
        .ok_or_else(|| error(0, "empty file: no %%MatrixMarket banner".into()))?;
    let symmetry = banner_symmetry(banner).map_err(|m| error(1, m))?;
    // Comments and blank lines up to the size line.
    let mut data = lines.filter(|(_, l)| !l.is_empty() && !l.starts_with('%'));
    let (size_line, size) = data
        .next()
        .ok_or_else(|| error(0, "no size line `ROWS COLUMNS ENTRIES`".into()))?;
    let [rows, columns, count] = size_fields(size).map_err(|m| error(size_line, m))?;
    if symmetry != Symmetry::General && rows != columns {
        return Err(error(
            size_line,
            format!(
                "a {} matrix must be square, not {rows} x {columns}",
                symmetry.name()
            ),
        ));
    }
    let mut triplets = Vec::with_capacity(count.min(1 << 20));
    let mut entries = 0;
    for (line, entry) in data {
        let (i, j, v) = entry_fields(entry, rows, columns, symmetry).map_err(|m| error(line, m))?;
        entries += 1;
        if entries > count {
            return Err(error(
                line,
                format!("more entries than the {count} of the size line"),
            ));
        }
        triplets.push(Triplet::new(i, j, v));
        if let (true, Some(mirror)) = (i != j, symmetry.mirror(v)) {
            triplets.push(Triplet::new(j, i, mirror));
        }
    }
    if entries < count {
        return Err(error(
            0,
            format!("{entries} entries, the size line announces {count}"),
        ));
    }
    SparseColMat::try_new_from_triplets(rows, columns, &triplets).map_err(|e| Error::Numerical {
        what: "matrix market import",
        reason: format!("{e:?}"),
    })
}

/// The symmetry of a `%%MatrixMarket matrix coordinate real|integer SYMMETRY` banner
/// (case-insensitive, as the format allows).
fn banner_symmetry(banner: &str) -> std::result::Result<Symmetry, String> {
    let words: Vec<String> = banner
        .split_whitespace()
        .map(str::to_ascii_lowercase)
        .collect();
    let words: Vec<&str> = words.iter().map(String::as_str).collect();
    match words[..] {
        [
            "%%matrixmarket",
            "matrix",
            "coordinate",
            "real" | "integer",
            symmetry,
        ] => match symmetry {
            "general" => Ok(Symmetry::General),
            "symmetric" => Ok(Symmetry::Symmetric),
            "skew-symmetric" => Ok(Symmetry::SkewSymmetric),
            other => Err(format!(
                "symmetry `{other}` is not general, symmetric or skew-symmetric"
            )),
        },
        ["%%matrixmarket", ..] => Err(format!(
            "`{banner}`: only `%%MatrixMarket matrix coordinate real|integer \
             general|symmetric|skew-symmetric` files are read"
        )),
        _ => Err(format!("`{banner}` is not a %%MatrixMarket banner")),
    }
}

/// `ROWS COLUMNS ENTRIES`, each an integer, rows and columns from 0 to [`MAX_ORDER`], entries
/// at most rows × columns.
fn size_fields(line: &str) -> std::result::Result<[usize; 3], String> {
    let fields: Vec<Option<usize>> = line.split_whitespace().map(|f| f.parse().ok()).collect();
    let [Some(rows), Some(columns), Some(count)] = fields[..] else {
        return Err(format!(
            "`{line}` is not the size line `ROWS COLUMNS ENTRIES` (three integers >= 0)"
        ));
    };
    if rows > MAX_ORDER || columns > MAX_ORDER {
        return Err(format!(
            "{rows} x {columns} is too large (at most {MAX_ORDER} rows and columns)"
        ));
    }
    if count as f64 > rows as f64 * columns as f64 {
        return Err(format!(
            "{count} entries do not fit a {rows} x {columns} matrix"
        ));
    }
    Ok([rows, columns, count])
}

/// `i j value` of one entry, 0-based, checked against the size and the stored triangle.
fn entry_fields(
    line: &str,
    rows: usize,
    columns: usize,
    symmetry: Symmetry,
) -> std::result::Result<(usize, usize, f64), String> {
    let fields: Vec<&str> = line.split_whitespace().collect();
    let [i, j, v] = fields[..] else {
        return Err(format!("`{line}` is not an entry `ROW COLUMN VALUE`"));
    };
    let index = |text: &str, size: usize, what: &str| match text.parse::<usize>() {
        Ok(k) if (1..=size).contains(&k) => Ok(k - 1),
        _ => Err(format!(
            "{what} `{text}` is not an integer from 1 to {size}"
        )),
    };
    let (i, j) = (index(i, rows, "row")?, index(j, columns, "column")?);
    let value = match v.parse::<f64>() {
        Ok(value) if value.is_finite() => value,
        _ => return Err(format!("value `{v}` is not a finite number")),
    };
    if !symmetry.stores(i, j) {
        return Err(format!(
            "entry ({}, {}) is outside the stored triangle of a {} file (row {} column)",
            i + 1,
            j + 1,
            symmetry.name(),
            if symmetry == Symmetry::Symmetric {
                ">="
            } else {
                ">"
            }
        ));
    }
    Ok((i, j, value))
}
