//! Glue to faer: a sparse LU that refuses singular systems.
//!
//! [`SparseLu`] equilibrates the matrix symmetrically by its diagonal (`D A D` with
//! `D = diag(|a_ii|^{-1/2})`, which removes the disparity of translational and rotational
//! units), factors it with faer's sparse LU with partial pivoting, and estimates the 1-norm
//! condition number of the equilibrated matrix with Hager's method (Higham 2002, Alg. 15.1). A
//! system whose estimate exceeds [`SINGULAR_CONDITION`] is reported as singular instead of
//! being solved into noise.

use crate::error::{Error, Result};
use crate::model::GlobalMatrix;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::lu::{LuRef, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Col, ColMut, Conj, Par};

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
                    return Err(Error::Numerical {
                        what,
                        reason: format!("non-finite matrix entry ({i}, {j}) = {v}"),
                    });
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
        let mut x = Col::<f64>::from_fn(n, |_| 1.0 / n as f64);
        let mut estimate = 0.0;
        for _ in 0..5 {
            let mut y = x.clone();
            self.lu()
                .solve_in_place_with_conj(Conj::No, y.as_mat_mut(), par, stack);
            estimate = y.iter().map(|v| v.abs()).sum::<f64>();
            if !estimate.is_finite() {
                return f64::INFINITY;
            }
            let mut z = Col::<f64>::from_fn(n, |i| if y[i] >= 0.0 { 1.0 } else { -1.0 });
            self.lu()
                .solve_transpose_in_place_with_conj(Conj::No, z.as_mat_mut(), par, stack);
            let (j, zmax) = z
                .iter()
                .map(|v| v.abs())
                .enumerate()
                .fold((0, 0.0), |acc, (i, v)| if v > acc.1 { (i, v) } else { acc });
            let ztx: f64 = z.iter().zip(x.iter()).map(|(a, b)| a * b).sum();
            if !zmax.is_finite() {
                return f64::INFINITY;
            }
            if zmax <= ztx {
                break;
            }
            x = Col::zeros(n);
            x[j] = 1.0;
        }
        estimate
    }
}

/// Maximum absolute column sum.
fn norm_1(a: &GlobalMatrix) -> f64 {
    (0..a.ncols())
        .map(|j| a.val_of_col(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Diagonal similarity balancing of the rows and columns `first..` of a dense square matrix
/// (Parlett & Reinsch 1969, the scaling step of LAPACK's `gebal`): finds `D = diag(2^k)`
/// (ones before `first`) so that `D⁻¹ A D` has rows and columns of comparable norm. Returns `D`;
/// an eigenvector `y` of the scaled matrix is the eigenvector `D y` of `A`.
pub(crate) fn balance(a: &mut faer::Mat<f64>, first: usize) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0; n];
    for _ in 0..100 {
        let mut converged = true;
        for i in first..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += a[(j, i)].abs();
                    r += a[(i, j)].abs();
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
