//! Sparse matrices and their factorizations: the matrix type of the public API, sums of
//! matrices, and the glue to faer (crate-private) with a banded LU, refusing singular systems.
//!
//! **Public.** [`GlobalMatrix`] (faer's compressed-column `SparseColMat<usize, f64>`) is the
//! matrix type of every global and reduced matrix the crate returns or takes;
//! [`from_triplets`] and [`linear_combination`] build them without a direct dependency on faer,
//! whose types that appear in the public API are re-exported here ([`SparseColMat`],
//! [`Triplet`], [`Mat`]).
//!
//! **Factorizations.** `SparseLu` equilibrates the matrix symmetrically by its diagonal
//! (`D A D` with `D = diag(|a_ii|^{-1/2})`, which removes the disparity of translational and
//! rotational units), factors it with faer's sparse LU with partial pivoting, and estimates the
//! 1-norm condition number of the equilibrated matrix with Hager's method (Higham 2002, Alg.
//! 15.1). A system whose estimate exceeds [`SINGULAR_CONDITION`] is reported as singular
//! instead of being solved into noise. `Factorization` does the same with a banded LU when the
//! matrix is banded in its own order or after a reverse Cuthill–McKee reordering (rotor matrices
//! in node order are; first-order systems `[q, q̇, z]` are after it), and with `SparseLu`
//! otherwise.

mod band;

pub(crate) use band::{BandLu, band_suits, bandwidths};

use crate::error::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::lu::{LuRef, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::{ColMut, Conj, Par};

/// faer's dense matrix, as returned by `GlobalMatrix::to_dense`.
pub use faer::Mat;
/// faer's compressed sparse column matrix, of which [`GlobalMatrix`] is an instance.
pub use faer::sparse::SparseColMat;
/// An entry `(row, col, value)` of a sparse matrix, the input of [`from_triplets`].
pub use faer::sparse::Triplet;
use num_complex::Complex64;

/// The sparse matrix type of rotordyn: compressed sparse columns, `usize` indices, `f64`
/// values. Global matrices have order `5 × n_nodes` in the numbering of
/// [`dof`](crate::model::dof); reduced ones the order of their [`DofSelection`](crate::DofSelection).
pub type GlobalMatrix = SparseColMat<usize, f64>;

/// A square sparse matrix of order `n` from triplets; duplicate entries are summed.
///
/// # Errors
/// [`Error::Numerical`] for an entry outside the matrix or an allocation failure.
pub fn from_triplets(n: usize, triplets: &[Triplet<usize, usize, f64>]) -> Result<GlobalMatrix> {
    SparseColMat::try_new_from_triplets(n, n, triplets).map_err(|e| Error::Numerical {
        what: "sparse matrix assembly",
        reason: format!("{e:?}"),
    })
}

/// `Σ s_k A_k` of square sparse matrices of order `n` (the zero matrix for no terms), e.g. the
/// effective matrix `M + γΔt C + βΔt² K` of Newmark, or `C_s − Ω G`.
///
/// ```
/// use rotordyn::linalg::{Triplet, from_triplets, linear_combination};
/// let a = from_triplets(2, &[Triplet::new(0, 0, 1.0), Triplet::new(1, 0, 2.0)])?;
/// let b = from_triplets(2, &[Triplet::new(0, 0, 3.0)])?;
/// let c = linear_combination(2, &[(2.0, &a), (-1.0, &b)])?;
/// assert_eq!(c.to_dense()[(0, 0)], -1.0);
/// assert_eq!(c.to_dense()[(1, 0)], 4.0);
/// # Ok::<(), rotordyn::Error>(())
/// ```
///
/// # Errors
/// [`Error::SizeMismatch`] for a term that is not `n × n`; [`Error::Numerical`] for an
/// allocation failure.
pub fn linear_combination(n: usize, terms: &[(f64, &GlobalMatrix)]) -> Result<GlobalMatrix> {
    for (k, (_, a)) in terms.iter().enumerate() {
        for (side, size) in [("rows", a.nrows()), ("columns", a.ncols())] {
            if size != n {
                return Err(Error::SizeMismatch {
                    what: format!("linear combination: {side} of term {k}"),
                    expected: n,
                    found: size,
                });
            }
        }
    }
    let nnz = terms.iter().map(|(_, a)| a.compute_nnz()).sum();
    let mut t = Vec::with_capacity(nnz);
    for &(s, a) in terms {
        for j in 0..a.ncols() {
            for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
                t.push(Triplet::new(i, j, s * v));
            }
        }
    }
    from_triplets(n, &t)
}

/// Condition-number estimate of the equilibrated matrix above which a system is singular.
pub const SINGULAR_CONDITION: f64 = 1e14;

/// A factored sparse square system `A x = b`.
///
/// Holds faer's low-level symbolic and numeric factors, so that a caller that solves many
/// times can keep one workspace ([`SparseLu::solve_scratch`],
/// [`SparseLu::solve_in_place_with`]) instead of allocating one per solve.
#[derive(Debug)]
pub(crate) struct SparseLu {
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    scale: Vec<f64>,
    condition: f64,
}

impl SparseLu {
    /// Factors `a`; `what` and `hint` describe the system in a [`Error::Singular`].
    pub(crate) fn new(a: &GlobalMatrix, what: &'static str, hint: &'static str) -> Result<Self> {
        let n = a.nrows();
        let mut scale = vec![1.0; n];
        for (j, s) in scale.iter_mut().enumerate() {
            let d = a
                .row_idx_of_col(j)
                .zip(a.val_of_col(j))
                .find(|(i, _)| *i == j)
                .map_or(0.0, |(_, v)| v.abs());
            if d.is_finite() && d > 0.0 {
                *s = 1.0 / d.sqrt();
            }
        }
        let mut triplets = Vec::with_capacity(a.compute_nnz());
        for j in 0..n {
            for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                if !v.is_finite() {
                    return Err(non_finite(what, i, j, v));
                }
                triplets.push(Triplet::new(i, j, scale[i] * v * scale[j]));
            }
        }
        let scaled =
            SparseColMat::try_new_from_triplets(n, n, &triplets).map_err(|e| Error::Numerical {
                what,
                reason: format!("{e:?}"),
            })?;
        let singular = |condition| Error::Singular {
            what,
            condition,
            hint,
        };
        let symbolic =
            factorize_symbolic_lu(scaled.symbolic(), Default::default()).map_err(|e| {
                Error::Numerical {
                    what,
                    reason: format!("{e:?}"),
                }
            })?;
        let mut numeric = NumericLu::new();
        let par = faer::get_global_parallelism();
        let mut buffer = MemBuffer::try_new(
            symbolic.factorize_numeric_lu_scratch::<f64>(par, Default::default()),
        )
        .map_err(|e| Error::Numerical {
            what,
            reason: format!("{e:?}"),
        })?;
        symbolic
            .factorize_numeric_lu(
                &mut numeric,
                scaled.as_ref(),
                par,
                MemStack::new(&mut buffer),
                Default::default(),
            )
            .map_err(|_| singular(f64::INFINITY))?;
        let mut this = Self {
            symbolic,
            numeric,
            scale,
            condition: 0.0,
        };
        let condition = norm_1(&scaled) * this.inverse_norm_1(n);
        if !(condition.is_finite() && condition < SINGULAR_CONDITION) {
            return Err(singular(condition));
        }
        this.condition = condition;
        Ok(this)
    }

    /// Estimated 1-norm condition number of the equilibrated matrix.
    pub(crate) fn condition(&self) -> f64 {
        self.condition
    }

    fn lu(&self) -> LuRef<'_, usize, f64> {
        LuRef::new_unchecked(&self.symbolic, &self.numeric)
    }

    /// Solves `A x = b` in place (`rhs` holds `b` on entry, `x` on return); allocates its
    /// workspace. Repeated solves use [`SparseLu::solve_in_place_with`].
    pub(crate) fn solve_in_place(&self, rhs: &mut [f64]) {
        let par = faer::get_global_parallelism();
        let mut buffer = MemBuffer::new(self.solve_scratch(par));
        self.solve_in_place_with(rhs, par, MemStack::new(&mut buffer));
    }

    /// Workspace of one [`SparseLu::solve_in_place_with`] with parallelism `par`.
    pub(crate) fn solve_scratch(&self, par: Par) -> StackReq {
        self.symbolic.solve_in_place_scratch::<f64>(1, par)
    }

    /// Solves `A x = b` in place in the workspace `stack` (at least
    /// [`SparseLu::solve_scratch`] of the same `par`); does not allocate.
    pub(crate) fn solve_in_place_with(&self, rhs: &mut [f64], par: Par, stack: &mut MemStack) {
        for (r, s) in rhs.iter_mut().zip(&self.scale) {
            *r *= s;
        }
        self.lu().solve_in_place_with_conj(
            Conj::No,
            ColMut::from_slice_mut(rhs).as_mat_mut(),
            par,
            stack,
        );
        for (r, s) in rhs.iter_mut().zip(&self.scale) {
            *r *= s;
        }
    }

    /// Hager's estimate of ‖A⁻¹‖₁ of the equilibrated matrix.
    fn inverse_norm_1(&self, n: usize) -> f64 {
        let par = faer::get_global_parallelism();
        let mut buffer = MemBuffer::new(StackReq::or(
            self.solve_scratch(par),
            self.symbolic
                .solve_transpose_in_place_scratch::<f64>(1, par),
        ));
        let stack = MemStack::new(&mut buffer);
        inverse_norm_1(n, |y, transpose| {
            let y = ColMut::from_slice_mut(y).as_mat_mut();
            if transpose {
                self.lu()
                    .solve_transpose_in_place_with_conj(Conj::No, y, par, stack);
            } else {
                self.lu().solve_in_place_with_conj(Conj::No, y, par, stack);
            }
        })
    }
}

/// Hager's estimate of ‖A⁻¹‖₁ (Higham 2002, Alg. 15.1) of an order-`n` matrix given by
/// `solve(y, transpose)`, which overwrites `y` with `A⁻¹ y` or `A⁻ᵀ y`.
fn inverse_norm_1(n: usize, mut solve: impl FnMut(&mut [f64], bool)) -> f64 {
    let mut x = vec![1.0 / n as f64; n];
    let mut y = vec![0.0; n];
    let mut z = vec![0.0; n];
    let mut estimate = 0.0;
    for _ in 0..5 {
        y.copy_from_slice(&x);
        solve(&mut y, false);
        estimate = y.iter().map(|v| v.abs()).sum::<f64>();
        if !estimate.is_finite() {
            return f64::INFINITY;
        }
        for (z, &y) in z.iter_mut().zip(&y) {
            *z = if y >= 0.0 { 1.0 } else { -1.0 };
        }
        solve(&mut z, true);
        let (j, zmax) = z
            .iter()
            .map(|v| v.abs())
            .enumerate()
            .fold((0, 0.0), |acc, (i, v)| if v > acc.1 { (i, v) } else { acc });
        let ztx: f64 = z.iter().zip(&x).map(|(a, b)| a * b).sum();
        if !zmax.is_finite() {
            return f64::INFINITY;
        }
        if zmax <= ztx {
            break;
        }
        x.fill(0.0);
        x[j] = 1.0;
    }
    estimate
}

/// A factored square system `A x = b`: banded LU when `A` is banded enough ([`band_suits`])
/// in its own order or after a reverse Cuthill–McKee reordering, [`SparseLu`] otherwise; both
/// equilibrate and refuse singular systems alike.
#[derive(Debug)]
pub(crate) enum Factorization {
    /// Banded LU with partial pivoting of `P A Pᵀ`, `order[k]` the row of `A` at row `k`
    /// (`None`: the identity).
    Banded {
        lu: BandLu<f64>,
        order: Option<Vec<usize>>,
    },
    /// faer's sparse LU.
    Sparse(Box<SparseLu>),
}

/// The workspace of [`Factorization::solve_in_place`].
pub(crate) struct Workspace {
    stack: MemBuffer,
    /// The permuted right-hand side of a reordered band.
    permuted: Vec<f64>,
}

impl Factorization {
    /// Factors `a`; `what` and `hint` describe the system in a [`Error::Singular`].
    ///
    /// # Errors
    /// As [`SparseLu::new`]: [`Error::Numerical`] for non-finite entries,
    /// [`Error::Singular`] for a zero pivot or a condition estimate ≥ [`SINGULAR_CONDITION`].
    pub(crate) fn new(a: &GlobalMatrix, what: &'static str, hint: &'static str) -> Result<Self> {
        let n = a.nrows();
        let nnz = a.compute_nnz();
        let entries = || {
            (0..n).flat_map(|j| {
                a.row_idx_of_col(j)
                    .zip(a.val_of_col(j))
                    .map(move |(i, v)| (i, j, *v))
            })
        };
        let (kl, ku) = bandwidths(entries().map(|(i, j, _)| (i, j)));
        let (order, position) = if band_suits(n, kl, ku, nnz) {
            (None, None)
        } else {
            let order = reverse_cuthill_mckee(a);
            let mut position = vec![0; n];
            for (k, &i) in order.iter().enumerate() {
                position[i] = k;
            }
            let (kl, ku) = bandwidths(entries().map(|(i, j, _)| (position[i], position[j])));
            if !band_suits(n, kl, ku, nnz) {
                return Ok(Self::Sparse(Box::new(SparseLu::new(a, what, hint)?)));
            }
            (Some(order), Some(position))
        };
        let at = |i: usize| position.as_ref().map_or(i, |p| p[i]);
        let (kl, ku) = bandwidths(entries().map(|(i, j, _)| (at(i), at(j))));
        let mut lu = BandLu::zeros(n, kl, ku);
        for (i, j, v) in entries() {
            if !v.is_finite() {
                return Err(non_finite(what, i, j, v));
            }
            lu.add(at(i), at(j), v);
        }
        lu.equilibrate();
        let norm = lu.norm_1();
        let singular = |condition| Error::Singular {
            what,
            condition,
            hint,
        };
        lu.factor().map_err(|_| singular(f64::INFINITY))?;
        let condition = norm
            * inverse_norm_1(n, |y, transpose| {
                if transpose {
                    lu.solve_factored_transpose(y);
                } else {
                    lu.solve_factored(y);
                }
            });
        if !(condition.is_finite() && condition < SINGULAR_CONDITION) {
            return Err(singular(condition));
        }
        Ok(Self::Banded { lu, order })
    }

    /// The workspace of [`Factorization::solve_in_place`].
    ///
    /// # Errors
    /// [`Error::Numerical`] if it cannot be allocated; `what` names the caller.
    pub(crate) fn workspace(&self, what: &'static str) -> Result<Workspace> {
        let (req, permuted) = match self {
            Self::Banded { order, .. } => (StackReq::EMPTY, order.as_ref().map_or(0, Vec::len)),
            Self::Sparse(lu) => (lu.solve_scratch(Par::Seq), 0),
        };
        let stack = MemBuffer::try_new(req).map_err(|e| Error::Numerical {
            what,
            reason: format!("{e:?}"),
        })?;
        Ok(Workspace {
            stack,
            permuted: vec![0.0; permuted],
        })
    }

    /// Solves `A x = b` in place (`rhs` holds `b` on entry, `x` on return) in `workspace`
    /// (from [`Factorization::workspace`] of `self`); does not allocate.
    pub(crate) fn solve_in_place(&self, rhs: &mut [f64], workspace: &mut Workspace) {
        match self {
            Self::Banded { lu, order: None } => lu.solve_in_place(rhs),
            Self::Banded {
                lu,
                order: Some(order),
            } => {
                let p = &mut workspace.permuted;
                for (pk, &i) in p.iter_mut().zip(order) {
                    *pk = rhs[i];
                }
                lu.solve_in_place(p);
                for (&pk, &i) in p.iter().zip(order) {
                    rhs[i] = pk;
                }
            }
            Self::Sparse(lu) => {
                lu.solve_in_place_with(rhs, Par::Seq, MemStack::new(&mut workspace.stack))
            }
        }
    }
}

/// The reverse Cuthill–McKee order of the symmetrized pattern of `a` (George & Liu 1981):
/// breadth-first from a pseudo-peripheral vertex of each connected component, neighbours by
/// increasing degree, reversed. `order[k]` is the vertex placed at `k`. Reduces the bandwidth of
/// a first-order system `[q, q̇, z]` to about twice that of its blocks, the states of each node
/// (and a controller's states) side by side.
pub(crate) fn reverse_cuthill_mckee<T>(a: &SparseColMat<usize, T>) -> Vec<usize> {
    let n = a.nrows();
    let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); n];
    for j in 0..n {
        for &i in a.row_idx_of_col_raw(j) {
            if i != j {
                neighbours[i].push(j);
                neighbours[j].push(i);
            }
        }
    }
    for list in &mut neighbours {
        list.sort_unstable();
        list.dedup();
    }
    let degree = |v: usize| neighbours[v].len();
    let mut placed = vec![false; n];
    let mut order = Vec::with_capacity(n);
    // Breadth-first from `root` over the unplaced vertices: (visit order, last level, depth).
    let bfs = |root: usize, placed: &[bool]| -> (Vec<usize>, Vec<usize>, usize) {
        let mut seen = placed.to_vec();
        seen[root] = true;
        let (mut out, mut level, mut depth) = (vec![root], vec![root], 0);
        loop {
            let mut next = Vec::new();
            for &v in &level {
                let mut fresh: Vec<usize> = neighbours[v]
                    .iter()
                    .copied()
                    .filter(|&w| !seen[w])
                    .collect();
                fresh.sort_by_key(|&w| (degree(w), w));
                for w in fresh {
                    seen[w] = true;
                    next.push(w);
                }
            }
            if next.is_empty() {
                return (out, level, depth);
            }
            out.extend_from_slice(&next);
            level = next;
            depth += 1;
        }
    };
    while let Some(start) = (0..n)
        .filter(|&v| !placed[v])
        .min_by_key(|&v| (degree(v), v))
    {
        // A pseudo-peripheral root: move to a least-degree vertex of the last level while that
        // deepens the level structure (a few times at most).
        let mut best = bfs(start, &placed);
        for _ in 0..8 {
            let Some(&far) = best.1.iter().min_by_key(|&&v| (degree(v), v)) else {
                break;
            };
            let candidate = bfs(far, &placed);
            if candidate.2 <= best.2 {
                break;
            }
            best = candidate;
        }
        for &v in &best.0 {
            placed[v] = true;
        }
        order.extend(best.0);
    }
    order.reverse();
    order
}

/// The error of a non-finite matrix entry `(i, j) = v`.
fn non_finite(what: &'static str, i: usize, j: usize, v: f64) -> Error {
    Error::Numerical {
        what,
        reason: format!("non-finite matrix entry ({i}, {j}) = {v}"),
    }
}

/// Maximum absolute column sum.
fn norm_1(a: &GlobalMatrix) -> f64 {
    (0..a.ncols())
        .map(|j| a.val_of_col(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Scales `a` in place to `R a S` with every row and column of largest magnitude ≈ 1 (Ruiz 2001:
/// repeated division by the square roots of the row and column maxima), returning `(R, S)`.
/// States of very different units (displacements, velocities, controller states) otherwise
/// make the factorization look singular.
pub(crate) fn ruiz_equilibrate(a: &mut GlobalMatrix) -> (Vec<f64>, Vec<f64>) {
    let n = a.nrows();
    let (mut rows, mut cols) = (vec![1.0; n], vec![1.0; n]);
    for _ in 0..20 {
        let mut row_max = vec![0.0f64; n];
        let mut col_max = vec![0.0f64; n];
        for (j, col) in col_max.iter_mut().enumerate() {
            for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
                row_max[i] = row_max[i].max(v.abs());
                *col = col.max(v.abs());
            }
        }
        let factor = |m: f64| {
            if m > 0.0 && m.is_finite() {
                1.0 / m.sqrt()
            } else {
                1.0
            }
        };
        let r: Vec<f64> = row_max.into_iter().map(factor).collect();
        let c: Vec<f64> = col_max.into_iter().map(factor).collect();
        if r.iter().chain(&c).all(|s| (s - 1.0).abs() < 1e-3) {
            break;
        }
        scale_rows(a, &r);
        for (j, &cj) in c.iter().enumerate() {
            a.val_of_col_mut(j).iter_mut().for_each(|v| *v *= cj);
        }
        rows.iter_mut().zip(&r).for_each(|(s, f)| *s *= f);
        cols.iter_mut().zip(&c).for_each(|(s, f)| *s *= f);
    }
    (rows, cols)
}

/// `a ← diag(r) a`.
pub(crate) fn scale_rows(a: &mut GlobalMatrix, r: &[f64]) {
    for j in 0..a.ncols() {
        let (symbolic, values) = a.parts_mut();
        let rows = symbolic.row_idx_of_col_raw(j);
        let range = symbolic.col_range(j);
        for (&i, v) in rows.iter().zip(&mut values[range]) {
            *v *= r[i];
        }
    }
}

/// Diagonal similarity balancing of a dense square matrix, real or complex (Parlett & Reinsch
/// 1969, the scaling step of LAPACK's `gebal`): finds `D = diag(2^k)` so that `D⁻¹ A D` has
/// rows and columns of comparable norm, and applies it in place. Powers of two keep the
/// scaling exact. Returns `D`; an eigenvector `y` of the scaled matrix is the eigenvector `D y`
/// of `A`, and the eigenvalues are unchanged.
///
/// Balancing is what keeps the small eigenvalues of a badly scaled model (a nearly massless
/// shaft under a heavy disk, cond(M) ~ 1e11) accurate: without it the QR iteration's backward
/// error, ε‖A‖, is dominated by the largest entries and swamps them.
pub(crate) fn balance<T>(a: &mut faer::Mat<T>) -> Vec<f64>
where
    T: Copy + std::ops::MulAssign<f64> + std::ops::DivAssign<f64> + Abs,
{
    let n = a.nrows();
    let mut d = vec![1.0; n];
    for _ in 0..100 {
        let mut converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += a[(j, i)].abs_value();
                    r += a[(i, j)].abs_value();
                }
            }
            if c == 0.0 || r == 0.0 || !(c.is_finite() && r.is_finite()) {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut cc = c;
            while cc < r / 2.0 {
                f *= 2.0;
                cc *= 4.0;
            }
            while cc >= 2.0 * r {
                f /= 2.0;
                cc /= 4.0;
            }
            if (cc + r) / f < 0.95 * s {
                converged = false;
                d[i] *= f;
                for j in 0..n {
                    a[(i, j)] /= f;
                    a[(j, i)] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    d
}

/// A magnitude for [`balance`]: |x| of a real, |re| + |im| of a complex entry (LAPACK's
/// cheap complex norm).
pub(crate) trait Abs {
    /// The magnitude.
    fn abs_value(&self) -> f64;
}

impl Abs for f64 {
    fn abs_value(&self) -> f64 {
        self.abs()
    }
}

impl Abs for Complex64 {
    fn abs_value(&self) -> f64 {
        self.re.abs() + self.im.abs()
    }
}

/// An entry type of [`dense_eigen`]: real or complex.
pub(crate) trait EigenScalar:
    Copy + std::ops::MulAssign<f64> + std::ops::DivAssign<f64> + Abs
{
    /// The zero entry.
    const ZERO: Self;
    /// True if every part is finite.
    fn is_finite_value(&self) -> bool;
    /// faer's eigendecomposition: eigenvalues and eigenvectors (columns), or faer's error.
    fn eigen_of(a: &Mat<Self>) -> std::result::Result<(Vec<Complex64>, Mat<Complex64>), String>;
}

impl EigenScalar for f64 {
    const ZERO: Self = 0.0;
    fn is_finite_value(&self) -> bool {
        self.is_finite()
    }
    fn eigen_of(a: &Mat<f64>) -> std::result::Result<(Vec<Complex64>, Mat<Complex64>), String> {
        let eig = a.eigen().map_err(|e| format!("{e:?}"))?;
        let values = eig.S().column_vector().iter().copied().collect();
        Ok((values, eig.U().to_owned()))
    }
}

impl EigenScalar for Complex64 {
    const ZERO: Self = Complex64::new(0.0, 0.0);
    fn is_finite_value(&self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
    fn eigen_of(
        a: &Mat<Complex64>,
    ) -> std::result::Result<(Vec<Complex64>, Mat<Complex64>), String> {
        let eig = a.eigen().map_err(|e| format!("{e:?}"))?;
        let values = eig.S().column_vector().iter().copied().collect();
        Ok((values, eig.U().to_owned()))
    }
}

/// Entries below this fraction of a dense matrix's largest entry are set to zero before
/// faer's eigensolver: a perturbation far below the solver's own backward error (ε‖A‖), which
/// keeps its QR iteration out of the subnormal range, where it was seen to spin (issue 12:
/// rows of 1e200 next to rows of 1e-200).
const FLUSH_BELOW: f64 = 1e-200;

/// Every eigenvalue and eigenvector (columns) of the dense square matrix `a`, by faer's QR
/// algorithm, guarded against what makes it fail or spin (issue 12): an entry that is not
/// finite is an [`Error::Numerical`]; the matrix is scaled by a power of two to a largest
/// entry of 1 (exact) and entries below [`FLUSH_BELOW`] of it are set to zero; with
/// `balanced`, Parlett–Reinsch balancing ([`balance`]) comes first, and the eigenvectors are
/// returned in the coordinates of `a`. Eigenvalues that are not finite once scaled back are
/// an [`Error::Numerical`] as well. `what` names the problem in errors.
pub(crate) fn dense_eigen<T: EigenScalar>(
    what: &'static str,
    mut a: Mat<T>,
    balanced: bool,
) -> Result<(Vec<Complex64>, Mat<Complex64>)> {
    let (rows, cols) = (a.nrows(), a.ncols());
    for j in 0..cols {
        for i in 0..rows {
            if !a[(i, j)].is_finite_value() {
                return Err(Error::Numerical {
                    what,
                    reason: format!("matrix entry ({i}, {j}) is not finite"),
                });
            }
        }
    }
    // Balancing first (on the matrix scaled, not flushed: it may raise small entries).
    let mut scale = 1.0;
    let d = if balanced {
        scale = normalize(&mut a, false);
        balance(&mut a)
    } else {
        vec![1.0; rows]
    };
    scale *= normalize(&mut a, true);
    let (values, vectors) = T::eigen_of(&a).map_err(|reason| Error::Numerical { what, reason })?;
    let values: Vec<Complex64> = values.into_iter().map(|v| v * scale).collect();
    if let Some(v) = values.iter().find(|v| !v.is_finite_value()) {
        return Err(Error::Numerical {
            what,
            reason: format!("eigenvalue {v} is not finite"),
        });
    }
    let vectors = Mat::from_fn(vectors.nrows(), vectors.ncols(), |i, j| {
        vectors[(i, j)] * d[i]
    });
    Ok((values, vectors))
}

/// Scales `a` (finite) by a power of two `1/s` to a largest entry in [1, 2) and, with `flush`,
/// sets the entries below [`FLUSH_BELOW`] to zero; returns `s` (1 for a zero matrix).
fn normalize<T: EigenScalar>(a: &mut Mat<T>, flush: bool) -> f64 {
    let mut largest = 0.0f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            largest = largest.max(a[(i, j)].abs_value());
        }
    }
    if largest == 0.0 || !largest.is_finite() {
        return 1.0;
    }
    let s = 2f64.powi((largest.log2().floor() as i32).clamp(-1000, 1000));
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            let v = &mut a[(i, j)];
            *v /= s;
            if flush && v.abs_value() < FLUSH_BELOW {
                *v = T::ZERO;
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn matrix(n: usize, entries: &[(usize, usize, f64)]) -> GlobalMatrix {
        let t: Vec<_> = entries
            .iter()
            .map(|&(i, j, v)| Triplet::new(i, j, v))
            .collect();
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    /// Solves with a fresh [`Factorization`] and checks against nalgebra's dense LU.
    fn solves_like_dense(a: &GlobalMatrix) -> std::result::Result<Factorization, TestCaseError> {
        let n = a.nrows();
        let f = Factorization::new(a, "test matrix", "test")
            .map_err(|e| TestCaseError::fail(format!("{e}")))?;
        let b: Vec<f64> = (0..n).map(|i| 1.0 + (i as f64 * 1.3).sin()).collect();
        let mut x = b.clone();
        f.solve_in_place(&mut x, &mut f.workspace("test").unwrap());
        let dense = a.to_dense();
        let d = nalgebra::DMatrix::from_fn(n, n, |i, j| dense[(i, j)]);
        let xr = d.lu().solve(&nalgebra::DVector::from_vec(b)).unwrap();
        let scale = xr.amax();
        for i in 0..n {
            prop_assert!(
                (x[i] - xr[i]).abs() <= 1e-9 * scale,
                "x[{}] {} vs {}",
                i,
                x[i],
                xr[i]
            );
        }
        Ok(f)
    }

    proptest! {
        /// Random banded matrices, diagonals of mixed magnitude (rotor units), pivoting
        /// wherever the diagonal is small.
        #[test]
        fn banded_matrices_take_the_band_and_solve_like_dense(
            n in 1usize..120, kl in 0usize..6, ku in 0usize..6,
            values in prop::collection::vec(-1.0f64..1.0, 1..50),
            diagonal in prop::collection::vec(-3.0f64..3.0, 1..50),
        ) {
            let mut entries = Vec::new();
            let mut next = values.iter().cycle();
            for j in 0..n {
                let unit = if j % 4 >= 2 { 1e-3 } else { 1.0 };
                for i in j.saturating_sub(ku)..(j + kl + 1).min(n) {
                    let v = if i == j { diagonal[j % diagonal.len()] } else { *next.next().unwrap() };
                    entries.push((i, j, unit * v));
                }
            }
            let a = matrix(n, &entries);
            let dense = a.to_dense();
            let d = nalgebra::DMatrix::from_fn(n, n, |i, j| dense[(i, j)]);
            let svd = d.svd(false, false).singular_values;
            prop_assume!(svd.min() > 1e-7 * svd.max());
            let f = solves_like_dense(&a)?;
            let natural = matches!(f, Factorization::Banded { order: None, .. });
            prop_assert!(natural);
        }

        /// The same band with its rows and columns shuffled by one permutation: no band in its
        /// own order, the reordering finds one, and the solve (through the permutation) is
        /// the dense one's.
        #[test]
        fn shuffled_bands_are_reordered_into_a_band(
            n in 40usize..120, b in 1usize..5, seed in 0u64..1000,
        ) {
            let mut shuffle: Vec<usize> = (0..n).collect();
            let mut state = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            for i in (1..n).rev() {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                shuffle.swap(i, (state >> 33) as usize % (i + 1));
            }
            let mut entries = Vec::new();
            for i in 0..n {
                entries.push((shuffle[i], shuffle[i], 4.0 + (i % 3) as f64));
                for k in 1..=b.min(n - 1 - i) {
                    entries.push((shuffle[i], shuffle[i + k], -1.0 / k as f64));
                    entries.push((shuffle[i + k], shuffle[i], -0.5 / k as f64));
                }
            }
            let a = matrix(n, &entries);
            let f = solves_like_dense(&a)?;
            let Factorization::Banded { lu, order: Some(_) } = &f else {
                return Err(TestCaseError::fail("expected a reordered band"));
            };
            prop_assert!(lu.storage_len() <= n * (6 * b + 1), "{} > {}", lu.storage_len(), n * (6 * b + 1));
        }
    }

    #[test]
    fn reverse_cuthill_mckee_orders_a_first_order_chain_node_by_node() {
        // [q, q̇] of a spring chain: q̇_i couples to q_i (distance n) and to q_{i±1}; in its own
        // order the bandwidth is n + 1, reordered it is a small constant.
        let n = 50;
        let mut e = Vec::new();
        for i in 0..n {
            e.push((i, i, 1.0));
            e.push((i, n + i, -0.5));
            e.push((n + i, n + i, 2.0));
            e.push((n + i, i, 1.0));
            if i + 1 < n {
                e.push((n + i, i + 1, -0.5));
                e.push((n + i + 1, i, -0.5));
            }
        }
        let a = matrix(2 * n, &e);
        let order = reverse_cuthill_mckee(&a);
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..2 * n).collect::<Vec<_>>(), "a permutation");
        let mut position = vec![0; 2 * n];
        for (k, &i) in order.iter().enumerate() {
            position[i] = k;
        }
        let (kl, ku) = bandwidths(e.iter().map(|&(i, j, _)| (position[i], position[j])));
        assert!(kl <= 3 && ku <= 3, "bandwidths {kl}, {ku}");
        let f = solves_like_dense(&a).unwrap();
        assert!(matches!(f, Factorization::Banded { order: Some(_), .. }));
    }

    #[test]
    fn a_zero_diagonal_needs_pivoting_and_is_solved() {
        // Tridiagonal with zero diagonal: rows (0, 1), (2, 3), (4, 5) swap.
        let n = 6;
        let mut e = Vec::new();
        for i in 0..n - 1 {
            e.push((i, i + 1, 1.0));
            e.push((i + 1, i, 2.0));
        }
        let f = solves_like_dense(&matrix(n, &e)).unwrap();
        let Factorization::Banded { lu, order: None } = &f else {
            panic!("expected the band");
        };
        assert_eq!(lu.pivots(), [1, 1, 3, 3, 5, 5]);
    }

    #[test]
    fn singular_banded_matrices_are_errors() {
        // The free–free chain Laplacian: the rigid mode makes it singular (round-off pivots,
        // caught by the condition estimate).
        let n = 40;
        let mut e = Vec::new();
        for i in 0..n - 1 {
            e.extend([
                (i, i, 1.0),
                (i + 1, i + 1, 1.0),
                (i, i + 1, -1.0),
                (i + 1, i, -1.0),
            ]);
        }
        for a in [
            matrix(n, &e),
            matrix(n, &[(0, 0, 1.0), (1, 1, 2.0), (1, 0, 1.0)]),
        ] {
            match Factorization::new(&a, "chain", "hint") {
                Err(Error::Singular {
                    what: "chain",
                    hint: "hint",
                    condition,
                }) => {
                    assert!(condition >= SINGULAR_CONDITION, "{condition}");
                }
                other => panic!("expected singular, got {other:?}"),
            }
        }
        let nan = matrix(2, &[(0, 0, 1.0), (1, 1, f64::NAN)]);
        assert!(matches!(
            Factorization::new(&nan, "nan", ""),
            Err(Error::Numerical { .. })
        ));
    }

    /// faer's QR algorithm spun for minutes on rows of 1e200 next to rows of 1e-200 (issue
    /// 12); guarded, it returns at once. Non-finite entries are errors, not spins.
    #[test]
    fn dense_eigen_returns_on_hostile_matrices() {
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let n = 120;
            let entry = |i: usize, j: usize| (1 + (i * 7 + j * 3) % 11) as f64;
            let mixed = Mat::from_fn(
                n,
                n,
                |i, j| if i < 3 { 1e200 } else { 1e-200 } * entry(i, j),
            );
            let results = [
                dense_eigen("mixed", mixed.clone(), false).map(|(v, _)| v.len()),
                dense_eigen("mixed", mixed, true).map(|(v, _)| v.len()),
                dense_eigen(
                    "nan",
                    Mat::from_fn(4, 4, |i, j| f64::NAN * (i + j) as f64),
                    true,
                )
                .map(|(v, _)| v.len()),
                dense_eigen("inf", Mat::from_fn(4, 4, |i, _| 1.0 / i as f64), false)
                    .map(|(v, _)| v.len()),
            ];
            let _ = tx.send(results);
        });
        let results = rx
            .recv_timeout(std::time::Duration::from_secs(20))
            .expect("dense_eigen did not return within 20 s");
        assert_eq!(results[0], Ok(120));
        assert_eq!(results[1], Ok(120));
        assert!(matches!(
            results[2],
            Err(Error::Numerical { what: "nan", .. })
        ));
        assert!(matches!(
            results[3],
            Err(Error::Numerical { what: "inf", .. })
        ));
    }

    /// Scaling and balancing keep the eigenvalues and give the eigenvectors of the input.
    #[test]
    fn dense_eigen_undoes_its_scaling() {
        // Upper triangular: eigenvalues on the diagonal, 1e150 times a graded matrix.
        let a = Mat::from_fn(3, 3, |i, j| {
            1e150
                * if i <= j {
                    [[1.0, 1e3, 1e-3], [0.0, 2.0, 5.0], [0.0, 0.0, 3.0]][i][j]
                } else {
                    0.0
                }
        });
        let (values, vectors) = dense_eigen("triangular", a.clone(), true).unwrap();
        let mut re: Vec<f64> = values.iter().map(|v| v.re / 1e150).collect();
        re.sort_by(f64::total_cmp);
        for (v, e) in re.iter().zip([1.0, 2.0, 3.0]) {
            assert!((v - e).abs() < 1e-12, "{v} vs {e}");
        }
        for (k, lambda) in values.iter().enumerate() {
            let x: Vec<Complex64> = (0..3).map(|i| vectors[(i, k)]).collect();
            let norm = x.iter().map(|v| v.norm()).fold(0.0, f64::max);
            for i in 0..3 {
                let ax: Complex64 = (0..3).map(|j| x[j] * a[(i, j)]).sum();
                assert!((ax - lambda * x[i]).norm() <= 1e-12 * 1e153 * norm);
            }
        }
    }

    #[test]
    fn a_wide_band_takes_the_sparse_lu() {
        // An arrow: tridiagonal plus a full last row and column.
        let n = 200;
        let mut e = vec![(n - 1, n - 1, 4.0 * n as f64)];
        for i in 0..n - 1 {
            e.extend([(i, i, 4.0), (i, n - 1, 1.0), (n - 1, i, 1.0)]);
            if i + 1 < n - 1 {
                e.extend([(i, i + 1, -1.0), (i + 1, i, -1.0)]);
            }
        }
        let f = solves_like_dense(&matrix(n, &e)).unwrap();
        assert!(matches!(f, Factorization::Sparse(_)));
    }
}
