//! Banded LU with partial pivoting (LAPACK `gbtf2`/`gbtrs`), real or complex.
//!
//! Storage follows LAPACK: an `n × n` matrix of lower and upper bandwidths `kl`, `ku` is kept
//! column by column in `ldab = 2 kl + ku + 1` slots per column, `A(i, j)` at
//! `j ldab + kl + ku + i − j`; the top `kl` slots of each column take the fill-in of the row
//! interchanges, so `U` has upper bandwidth at most `kl + ku`.

use num_complex::Complex64;
use std::ops::{Add, Mul, Sub};

/// A scalar of [`BandLu`]: `f64` or [`Complex64`].
pub(crate) trait Scalar:
    Copy + PartialEq + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self>
{
    /// Zero.
    const ZERO: Self;
    /// `|re| + |im|`, the pivot size (LAPACK's `cabs1`).
    fn abs1(self) -> f64;
    /// Modulus `|z|`.
    fn modulus(self) -> f64;
    /// `1 / self`.
    fn recip(self) -> Self;
    /// `self · s` for real `s`.
    fn scale(self, s: f64) -> Self;
}

impl Scalar for f64 {
    const ZERO: Self = 0.0;
    fn abs1(self) -> f64 {
        self.abs()
    }
    fn modulus(self) -> f64 {
        self.abs()
    }
    fn recip(self) -> Self {
        1.0 / self
    }
    fn scale(self, s: f64) -> Self {
        self * s
    }
}

impl Scalar for Complex64 {
    const ZERO: Self = Complex64::new(0.0, 0.0);
    fn abs1(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
    fn modulus(self) -> f64 {
        self.norm()
    }
    fn recip(self) -> Self {
        self.inv()
    }
    fn scale(self, s: f64) -> Self {
        self * s
    }
}

/// Lower and upper bandwidths `(kl, ku)` of the entries `(i, j)`.
pub(crate) fn bandwidths(entries: impl IntoIterator<Item = (usize, usize)>) -> (usize, usize) {
    entries.into_iter().fold((0, 0), |(kl, ku), (i, j)| {
        (kl.max(i.saturating_sub(j)), ku.max(j.saturating_sub(i)))
    })
}

/// Whether a band of widths `kl`, `ku` suits a matrix of order `n` with `nnz` entries: tiny
/// matrices always, otherwise when the band stores at most about four times the entries.
pub(crate) fn band_suits(n: usize, kl: usize, ku: usize, nnz: usize) -> bool {
    let stored = 2 * kl + ku + 1;
    n <= 32 || stored <= 4 * nnz.div_ceil(n.max(1)) + 8
}

/// A banded matrix `A`, equilibrated and factored in place.
///
/// The storage holds `B = Aᵀ` (of bandwidths `ku`, `kl`) and its factors `P B = L U` with
/// `U = Û diag(u_jj)`, `Û` unit upper triangular; the solve with `A = Uᵀ Lᵀ P` is then row
/// by row (dot products), whose critical path is one multiply–subtract per row.
#[derive(Debug, Clone)]
pub(crate) struct BandLu<T> {
    n: usize,
    /// Lower bandwidth of `B` (the upper one of `A`).
    kl: usize,
    /// Upper bandwidth of `B` (the lower one of `A`).
    ku: usize,
    ab: Vec<T>,
    pivots: Vec<usize>,
    /// `1 / u_jj`.
    inverse_diagonal: Vec<T>,
    /// `D`, the symmetric diagonal equilibration.
    scale: Vec<f64>,
    /// The actual upper bandwidth of `U` (≤ kl + ku).
    ku_factor: usize,
}

impl<T: Scalar> BandLu<T> {
    /// The zero matrix of order `n`, lower bandwidth `kl` and upper bandwidth `ku`.
    pub(crate) fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        Self {
            n,
            kl: ku,
            ku: kl,
            ab: vec![T::ZERO; n * (kl + 2 * ku + 1)],
            pivots: vec![0; n],
            inverse_diagonal: vec![T::ZERO; n],
            scale: vec![1.0; n],
            ku_factor: kl + ku,
        }
    }

    fn ldab(&self) -> usize {
        2 * self.kl + self.ku + 1
    }

    /// Offset of the diagonal in a column: `B(i, j)` is at `j ldab + diagonal + i − j`.
    fn diagonal(&self) -> usize {
        self.kl + self.ku
    }

    /// Storage index of `A(i, j)`, which must lie in the band.
    pub(crate) fn slot(&self, i: usize, j: usize) -> usize {
        debug_assert!(i < self.n && j < self.n && j <= i + self.kl && i <= j + self.ku);
        i * self.ldab() + self.diagonal() + j - i
    }

    /// Length of the storage.
    pub(crate) fn storage_len(&self) -> usize {
        self.ab.len()
    }

    /// The storage, [`BandLu::slot`] by slot, zero outside the band. Before
    /// [`BandLu::factor`] it holds the matrix.
    pub(crate) fn values_mut(&mut self) -> &mut [T] {
        &mut self.ab
    }

    /// `A(i, j) += v` for `(i, j)` in the band.
    pub(crate) fn add(&mut self, i: usize, j: usize, v: T) {
        let s = self.slot(i, j);
        self.ab[s] = self.ab[s] + v;
    }

    /// Storage indices of the band of column `j` of `B` (row `j` of `A`) with their rows.
    fn band(&self, j: usize) -> impl Iterator<Item = (usize, usize)> + use<T> {
        let at = j * self.ldab() + self.diagonal() - j;
        (j.saturating_sub(self.ku)..(j + self.kl + 1).min(self.n)).map(move |i| (i, at + i))
    }

    /// Scales the matrix to `D A D`, `D = diag(|a_ii|^{-1/2})` (1 for a zero or non-finite
    /// diagonal).
    pub(crate) fn equilibrate(&mut self) {
        let (ldab, kv) = (self.ldab(), self.diagonal());
        for (j, s) in self.scale.iter_mut().enumerate() {
            let d = self.ab[j * ldab + kv].modulus();
            *s = if d.is_finite() && d > 0.0 {
                1.0 / d.sqrt()
            } else {
                1.0
            };
        }
        for j in 0..self.n {
            for (i, at) in self.band(j) {
                self.ab[at] = self.ab[at].scale(self.scale[i] * self.scale[j]);
            }
        }
    }

    /// Maximum absolute column sum of the (equilibrated, unfactored) matrix `A`.
    pub(crate) fn norm_1(&self) -> f64 {
        let mut sums = vec![0.0; self.n];
        for j in 0..self.n {
            for (i, at) in self.band(j) {
                sums[i] += self.ab[at].modulus();
            }
        }
        sums.into_iter().fold(0.0, f64::max)
    }

    /// Factors the stored matrix in place with partial pivoting (LAPACK `gbtf2`).
    ///
    /// # Errors
    /// The column of a zero or non-finite pivot.
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        let (n, kl, ku, ldab, kv) = (self.n, self.kl, self.ku, self.ldab(), self.diagonal());
        // Last column touched by the row interchanges so far.
        let mut ju = 0;
        for j in 0..n {
            let km = kl.min(n - 1 - j);
            let base = j * ldab + kv;
            let (p, big) =
                self.ab[base..=base + km]
                    .iter()
                    .enumerate()
                    .fold((0, -1.0), |(p, big), (k, v)| {
                        let a = v.abs1();
                        if a > big { (k, a) } else { (p, big) }
                    });
            if !(big > 0.0 && big.is_finite()) {
                return Err(j);
            }
            self.pivots[j] = j + p;
            ju = ju.max((j + ku + p).min(n - 1));
            if p != 0 {
                // Rows j and j + p, columns j..=ju; B(i, c) is at c ldab + kv + i − c.
                for c in j..=ju {
                    let at = c * ldab + kv + j - c;
                    self.ab.swap(at, at + p);
                }
            }
            let r = self.ab[base].recip();
            self.inverse_diagonal[j] = r;
            if km == 0 {
                continue;
            }
            for v in &mut self.ab[base + 1..=base + km] {
                *v = *v * r;
            }
            for c in j + 1..=ju {
                // B(j, c); B(j + i, c) follows at + i. Column c starts after column j's
                // multipliers, so the split separates them.
                let at = c * ldab + kv + j - c;
                let (left, right) = self.ab.split_at_mut(at);
                let t = right[0];
                if t == T::ZERO {
                    continue;
                }
                for (x, &l) in right[1..=km].iter_mut().zip(&left[base + 1..=base + km]) {
                    *x = *x - l * t;
                }
            }
        }
        // U ← Û = U diag(1/u_jj) above the diagonal, and its actual bandwidth.
        self.ku_factor = 0;
        for (j, &r) in self.inverse_diagonal.iter().enumerate() {
            let w = kv.min(j);
            let column = &mut self.ab[j * ldab + kv - w..j * ldab + kv];
            for u in column.iter_mut() {
                *u = *u * r;
            }
            if let Some(first) = column.iter().position(|&u| u != T::ZERO) {
                self.ku_factor = self.ku_factor.max(w - first);
            }
        }
        Ok(())
    }

    /// Solves `(D A D) y = b` in place with the factors (`D A D = Uᵀ Lᵀ P`; no equilibration
    /// of `b`).
    pub(crate) fn solve_factored(&self, b: &mut [T]) {
        let (n, kl, ldab, kv) = (self.n, self.kl, self.ldab(), self.diagonal());
        // Uᵀ z = b, forward, row j of Uᵀ is column j of U: z_j = (b_j − Σ u_ij z_i) / u_jj,
        // far terms first and the latest z (kept in a register) last.
        let mut last = T::ZERO;
        for j in 0..n {
            let w = self.ku_factor.min(j);
            let u = &self.ab[j * ldab + kv - w..j * ldab + kv];
            let r = self.inverse_diagonal[j];
            let far = b[j - w..j]
                .iter()
                .zip(u)
                .take(w.saturating_sub(1))
                .fold(b[j] * r, |s, (&z, &u)| s - u * z);
            last = match u.last() {
                Some(&u) => far - u * last,
                None => far,
            };
            b[j] = last;
        }
        // Lᵀ P y = z, backward: y_j = z_j − Σ l_ij y_i, then the interchange.
        if kl == 0 {
            return;
        }
        for j in (0..n.saturating_sub(1)).rev() {
            let km = kl.min(n - 1 - j);
            let l = &self.ab[j * ldab + kv + 1..=j * ldab + kv + km];
            let far = b[j + 2..=j + km]
                .iter()
                .zip(&l[1..])
                .rev()
                .fold(b[j], |s, (&y, &l)| s - l * y);
            let y = far - l[0] * last;
            let p = self.pivots[j];
            b[j] = y;
            last = if p == j {
                y
            } else {
                b.swap(p, j);
                b[j]
            };
        }
    }

    /// Solves `(D A D)ᵀ y = b` in place with the factors (`(D A D)ᵀ = Pᵀ L U`; no
    /// equilibration of `b`).
    pub(crate) fn solve_factored_transpose(&self, b: &mut [T]) {
        let (n, kl, ldab, kv) = (self.n, self.kl, self.ldab(), self.diagonal());
        if kl > 0 {
            for j in 0..n.saturating_sub(1) {
                let km = kl.min(n - 1 - j);
                let p = self.pivots[j];
                if p != j {
                    b.swap(p, j);
                }
                let (head, tail) = b.split_at_mut(j + 1);
                let t = head[j];
                let base = j * ldab + kv;
                for (x, &m) in tail[..km].iter_mut().zip(&self.ab[base + 1..=base + km]) {
                    *x = *x - m * t;
                }
            }
        }
        for j in (0..n).rev() {
            let (head, tail) = b.split_at_mut(j);
            let t = tail[0];
            tail[0] = t * self.inverse_diagonal[j];
            let w = self.ku_factor.min(j);
            let base = j * ldab + kv - w;
            for (x, &u) in head[j - w..].iter_mut().zip(&self.ab[base..base + w]) {
                *x = *x - u * t;
            }
        }
    }

    /// The row interchanges of the factorization of `B = Aᵀ`.
    #[cfg(test)]
    pub(crate) fn pivots(&self) -> &[usize] {
        &self.pivots
    }

    /// Solves `A x = b` in place (`b` on entry, `x` on return); does not allocate.
    pub(crate) fn solve_in_place(&self, b: &mut [T]) {
        for (x, &s) in b.iter_mut().zip(&self.scale) {
            *x = x.scale(s);
        }
        self.solve_factored(b);
        for (x, &s) in b.iter_mut().zip(&self.scale) {
            *x = x.scale(s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// An `n × n` band of widths `kl`, `ku` from `values` (cycled), with `shift` on the
    /// diagonal: the band and its dense copy.
    fn random_band<T: Scalar + nalgebra::Scalar>(
        n: usize,
        kl: usize,
        ku: usize,
        values: &[T],
        shift: T,
    ) -> (BandLu<T>, nalgebra::DMatrix<T>) {
        let mut lu = BandLu::zeros(n, kl, ku);
        let mut dense = nalgebra::DMatrix::from_element(n, n, T::ZERO);
        let mut next = values.iter().cycle();
        for j in 0..n {
            for i in j.saturating_sub(ku)..(j + kl + 1).min(n) {
                let mut v = *next.next().unwrap_or(&T::ZERO);
                if i == j {
                    v = v + shift;
                }
                lu.add(i, j, v);
                dense[(i, j)] = v;
            }
        }
        (lu, dense)
    }

    fn max_norm<T: Scalar + nalgebra::Scalar>(v: &[T]) -> f64 {
        v.iter().map(|x| x.modulus()).fold(0.0, f64::max)
    }

    proptest! {
        #[test]
        fn real_band_solves_and_transposed_solves_match_dense(
            n in 1usize..50, kl in 0usize..5, ku in 0usize..5,
            values in prop::collection::vec(-1.0f64..1.0, 1..40),
            shift in -2.0f64..2.0,
        ) {
            let (mut lu, a) = random_band(n, kl, ku, &values, shift);
            let svd = a.clone().svd(false, false).singular_values;
            prop_assume!(svd.min() > 1e-6 * svd.max());
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin() + 0.1).collect();
            lu.factor().unwrap();
            // Not equilibrated: D = I.
            let mut x = b.clone();
            lu.solve_factored(&mut x);
            let mut y = b.clone();
            lu.solve_factored_transpose(&mut y);
            let bv = nalgebra::DVector::from_vec(b.clone());
            let xr = a.clone().lu().solve(&bv).unwrap();
            let yr = a.transpose().lu().solve(&bv).unwrap();
            let tol = 1e-9 * max_norm(xr.as_slice()).max(max_norm(yr.as_slice()));
            for i in 0..n {
                prop_assert!((x[i] - xr[i]).abs() <= tol, "x[{i}] {} vs {}", x[i], xr[i]);
                prop_assert!((y[i] - yr[i]).abs() <= tol, "y[{i}] {} vs {}", y[i], yr[i]);
            }
        }

        #[test]
        fn complex_band_solve_matches_dense(
            n in 1usize..50, kl in 0usize..5, ku in 0usize..5,
            values in prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 1..40),
        ) {
            let values: Vec<Complex64> =
                values.into_iter().map(|(re, im)| Complex64::new(re, im)).collect();
            let (mut lu, a) = random_band(n, kl, ku, &values, Complex64::new(0.5, -0.3));
            let svd = a.clone().svd(false, false).singular_values;
            prop_assume!(svd.min() > 1e-6 * svd.max());
            let b: Vec<Complex64> =
                (0..n).map(|i| Complex64::new((i as f64).cos(), 0.2 * i as f64)).collect();
            lu.equilibrate();
            lu.factor().unwrap();
            let mut x = b.clone();
            lu.solve_in_place(&mut x);
            let xr = a.lu().solve(&nalgebra::DVector::from_vec(b)).unwrap();
            let tol = 1e-9 * max_norm(xr.as_slice());
            for i in 0..n {
                prop_assert!((x[i] - xr[i]).norm() <= tol, "x[{i}] {} vs {}", x[i], xr[i]);
            }
        }
    }

    #[test]
    fn a_zero_pivot_is_reported_with_its_column() {
        // Column 2 is zero.
        let mut lu = BandLu::<f64>::zeros(4, 1, 1);
        for (i, j, v) in [
            (0, 0, 2.0),
            (1, 0, 1.0),
            (0, 1, 1.0),
            (1, 1, 3.0),
            (3, 3, 1.0),
        ] {
            lu.add(i, j, v);
        }
        lu.equilibrate();
        assert_eq!(lu.factor(), Err(2));
    }

    #[test]
    fn bandwidths_and_the_choice_of_a_band() {
        assert_eq!(bandwidths([(0, 0), (3, 1), (1, 4)]), (2, 3));
        assert_eq!(bandwidths(std::iter::empty()), (0, 0));
        assert!(band_suits(1000, 7, 7, 15_000));
        assert!(!band_suits(1000, 999, 999, 5_000));
        assert!(band_suits(20, 19, 19, 60));
    }
}
