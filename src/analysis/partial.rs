//! The lowest modes of large models: Krylov–Schur on the shift-inverted state operator.
//!
//! For `ẋ = A x`, `A = [0, I; −M⁻¹K, −M⁻¹D]` (`D = C − ΩG`), the inverse needs only a sparse
//! LU of `K` (shift σ = 0):
//!
//! ```text
//! A⁻¹ [x₁; x₂] = [ −K⁻¹ (M x₂ + D x₁) ;  x₁ ]
//! ```
//!
//! Its eigenvalues are μ = 1/λ, so the largest, which an Arnoldi iteration finds first, belong
//! to the eigenvalues λ of smallest magnitude: the low modes. The Arnoldi basis (twice
//! classical Gram–Schmidt) grows until the `count` largest Ritz values have residuals
//! `|h_{m+1,m} e_mᵀ y| ≤ 1e-10 |μ|`, doubling its size when they do not (an explicit restart).
//! Cost per speed: one sparse LU of K plus a few dozen sparse solves and `O(n m²)` of
//! orthogonalization: linear in the number of DOFs for a rotor's banded matrices. Supports enter
//! with their coefficients at a frequency; exact support dynamics need the dense solver.
//!
//! (faer's `matrix_free::eigen::partial_eigen` does the same job but, in faer 0.24, spends most
//! of its time in a norm over its whole basis at every step: ~10× slower here.)

use super::system::SupportTerms;
use crate::error::{Error, Result};
use crate::linalg::SparseLu;
use crate::model::{DofSelection, GlobalMatrix, Rotor};
use faer::Mat;
use faer::sparse::Triplet;
use num_complex::Complex64;

/// The free lateral system in sparse form.
#[derive(Debug)]
pub(crate) struct SparseLateralSystem {
    pub free: DofSelection,
    m: GlobalMatrix,
    k: GlobalMatrix,
    g: GlobalMatrix,
    c: Option<GlobalMatrix>,
}

impl SparseLateralSystem {
    pub fn new(rotor: &Rotor, damping: Option<&GlobalMatrix>) -> Result<Self> {
        let free = rotor.free_lateral_dofs();
        Ok(Self {
            m: free.restrict_matrix(&rotor.mass_matrix()?)?,
            k: free.restrict_matrix(&rotor.stiffness_matrix()?)?,
            g: free.restrict_matrix(&rotor.gyroscopic_matrix()?)?,
            c: damping.map(|c| free.restrict_matrix(c)).transpose()?,
            free,
        })
    }

    /// The `count` eigenvalues of smallest magnitude and the displacement part of their
    /// eigenvectors (free DOFs × count).
    pub fn lowest(
        &self,
        speed: f64,
        terms: &SupportTerms,
        count: usize,
    ) -> Result<(Vec<Complex64>, Mat<Complex64>)> {
        if !terms.dynamics.is_empty() {
            return Err(Error::Numerical {
                what: "shift-invert modal solver",
                reason: "exact support dynamics need the dense solver; use \
                         SupportPolicy::RunningSpeed or ModeFrequency with this solver"
                    .into(),
            });
        }
        let n = self.free.len();
        let with = |base: &GlobalMatrix, extra: &[(usize, usize, f64)], scale: f64| {
            let mut t: Vec<Triplet<usize, usize, f64>> = Vec::new();
            for j in 0..n {
                for (i, &v) in base.row_idx_of_col(j).zip(base.val_of_col(j)) {
                    t.push(Triplet::new(i, j, scale * v));
                }
            }
            t.extend(extra.iter().map(|&(r, c, v)| Triplet::new(r, c, v)));
            t
        };
        let k = crate::model::dof::sparse_from_triplets(n, &with(&self.k, &terms.stiffness, 1.0))?;
        let mut d = with(&self.g, &terms.damping, -speed);
        if let Some(c) = &self.c {
            d.extend(with(c, &[], 1.0));
        }
        let d = crate::model::dof::sparse_from_triplets(n, &d)?;
        let lu = SparseLu::new(
            &k,
            "stiffness matrix of the shift-invert modal solver",
            "the shift-invert solver needs a supported rotor (K nonsingular)",
        )?;
        let op = ShiftInvert {
            lu: &lu,
            m: &self.m,
            d: &d,
            n,
            omega: typical_frequency(&k, &self.m),
        };
        let (values, vectors) = arnoldi(&op, count)?;
        let lambda: Vec<Complex64> = values.iter().map(|mu| 1.0 / mu).collect();
        let shapes = Mat::from_fn(n, vectors.ncols(), |i, j| vectors[(i, j)]);
        Ok((lambda, shapes))
    }
}

/// The operator A⁻¹ of the module docs.
#[derive(Debug)]
struct ShiftInvert<'s> {
    lu: &'s SparseLu,
    m: &'s GlobalMatrix,
    d: &'s GlobalMatrix,
    n: usize,
    /// State scaling ω_s: the operator works on `[ω_s q, q̇]`, whose halves are of one size.
    omega: f64,
}

impl ShiftInvert<'_> {
    fn apply_column(&self, out: &mut [f64], x: &[f64]) {
        // In scaled states u = [ω_s q, q̇]: A_s⁻¹ u = [−ω_s K⁻¹ (M u₂ + D u₁/ω_s), u₁/ω_s].
        let (n, w) = (self.n, self.omega);
        let (x1, x2) = x.split_at(n);
        let (y1, y2) = out.split_at_mut(n);
        y1.fill(0.0);
        add_mat_vec(self.m, x2, y1, w);
        add_mat_vec(self.d, x1, y1, 1.0);
        self.lu.solve_in_place(y1);
        for v in y1.iter_mut() {
            *v = -*v;
        }
        for (y, x) in y2.iter_mut().zip(x1) {
            *y = x / w;
        }
    }
}

/// √(mean diag K / mean diag M): a frequency typical of the model \[rad/s\].
fn typical_frequency(k: &GlobalMatrix, m: &GlobalMatrix) -> f64 {
    let mean_diag = |a: &GlobalMatrix| {
        let n = a.ncols().max(1) as f64;
        (0..a.ncols())
            .map(|j| {
                a.row_idx_of_col(j)
                    .zip(a.val_of_col(j))
                    .find(|(i, _)| *i == j)
                    .map_or(0.0, |(_, v)| v.abs())
            })
            .sum::<f64>()
            / n
    };
    let w = (mean_diag(k) / mean_diag(m)).sqrt();
    if w.is_finite() && w > 0.0 { w } else { 1.0 }
}

/// `y += s A x` for a sparse column-major `A`.
fn add_mat_vec(a: &GlobalMatrix, x: &[f64], y: &mut [f64], s: f64) {
    for (j, &xj) in x.iter().enumerate() {
        if xj != 0.0 {
            for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                y[i] += s * v * xj;
            }
        }
    }
}

/// Residual tolerance of a converged Ritz pair, relative to |μ|.
const RITZ_TOLERANCE: f64 = 1e-10;

/// The `count` eigenvalues of largest magnitude of `op` and their eigenvectors.
fn arnoldi(op: &ShiftInvert<'_>, count: usize) -> Result<(Vec<Complex64>, Mat<Complex64>)> {
    let dim = 2 * op.n;
    let count = count.min(dim);
    let mut m = (2 * count + 20).min(dim);
    loop {
        // Basis V (dim × (m+1)) and Hessenberg H ((m+1) × m), from a start vector with every
        // component present.
        let mut v = vec![vec![0.0; dim]; m + 1];
        let mut h = Mat::<f64>::zeros(m + 1, m);
        for (i, x) in v[0].iter_mut().enumerate() {
            *x = 1.0 + ((i * 7919) % 101) as f64 / 101.0;
        }
        normalize(&mut v[0]);
        let mut size = m;
        for j in 0..m {
            let (done, rest) = v.split_at_mut(j + 1);
            let w = &mut rest[0];
            op.apply_column(w, &done[j]);
            for _ in 0..2 {
                for (i, vi) in done.iter().enumerate() {
                    let c: f64 = vi.iter().zip(w.iter()).map(|(a, b)| a * b).sum();
                    h[(i, j)] += c;
                    for (wk, vk) in w.iter_mut().zip(vi) {
                        *wk -= c * vk;
                    }
                }
            }
            let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
            h[(j + 1, j)] = norm;
            if norm <= f64::EPSILON * h[(j, j)].abs().max(1.0) {
                size = j + 1; // an invariant subspace: the Ritz values are exact
                break;
            }
            for x in w.iter_mut() {
                *x /= norm;
            }
        }
        let hm = Mat::from_fn(size, size, |i, j| h[(i, j)]);
        let eig = hm.eigen().map_err(|e| Error::Numerical {
            what: "Arnoldi Ritz values",
            reason: format!("{e:?}"),
        })?;
        let (s, y) = (eig.S().column_vector(), eig.U());
        let mut order: Vec<usize> = (0..size).collect();
        order.sort_by(|&a, &b| s[b].norm().total_cmp(&s[a].norm()));
        order.truncate(count);
        let beta = if size < m { 0.0 } else { h[(m, m - 1)] };
        let converged = order
            .iter()
            .all(|&k| beta * y[(size - 1, k)].norm() <= RITZ_TOLERANCE * s[k].norm());
        if converged || m == dim {
            let values: Vec<Complex64> = order.iter().map(|&k| s[k]).collect();
            let vectors = Mat::from_fn(dim, order.len(), |i, c| {
                (0..size)
                    .map(|l| y[(l, order[c])] * v[l][i])
                    .sum::<Complex64>()
            });
            return Ok((values, vectors));
        }
        m = (2 * m).min(dim);
    }
}

fn normalize(x: &mut [f64]) {
    let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    for v in x.iter_mut() {
        *v /= norm;
    }
}
