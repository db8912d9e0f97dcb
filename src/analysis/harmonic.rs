//! Steady-state harmonic response, exact for the linear model of Eq. 17.
//!
//! For a load `f(t) = Re(F e^{jωt})` at spin Ω the steady state `q(t) = Re(Q e^{jωt})` solves
//!
//! ```text
//! [ K + K_s(ω) − ω² M + jω (C + C_s(ω) − Ω G) ] Q = F
//! ```
//!
//! on the free lateral DOFs ([`HarmonicResponse::solve_at`]). The supports are evaluated at the
//! frequency ω of the motion (errata E6), which is exact: a magnetic bearing's impedance at jω
//! is exactly `K_amb(ω) + jω C_amb(ω)` (the actuator/sensor split keeps non-collocated sensors
//! exact). The synchronous response ([`HarmonicResponse::solve`], the unbalance response) is
//! the case ω = Ω; receptances over a list of ω at fixed Ω are
//! [`FrequencyResponse`](crate::FrequencyResponse). The steady state exists only if the system
//! is stable — check with [`Modal`](crate::Modal) under the exact policy.
//!
//! All frequencies share one sparsity pattern, prepared once: a banded one (rotor matrices in
//! node order) keeps K, M, G, C in the band layout and refills and refactors a complex banded
//! LU in place per frequency; any other reuses the symbolic sparse LU.

use crate::error::{Error, Result, finite};
use crate::linalg::{BandLu, band_suits, bandwidths};
use crate::load::UnbalanceLoad;
use crate::model::{DofSelection, GlobalMatrix, Rotor};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, c64};
use num_complex::Complex64;

/// Harmonic response analysis: synchronous ([`HarmonicResponse::solve`], unbalance responses)
/// or at any excitation frequency ([`HarmonicResponse::solve_at`]).
///
/// ```
/// # use rotordyn::*;
/// # let steel = Material::paper_steel();
/// let rotor = RotorBuilder::new()
///     .shaft(ShaftSegment::solid(0.6, 0.04, &steel).with_elements(6))
///     .disk(3, Disk::new(10.0, 0.05, 0.1))
///     .support(0, LinearBearing::isotropic(1e7, 500.0)?)
///     .support(6, LinearBearing::isotropic(1e7, 500.0)?)
///     .build()?;
/// let unbalance = UnbalanceLoad::new(&rotor, vec![Unbalance::disk(3, 10.0, 1e-5, 0.0)])?;
/// let q = HarmonicResponse::new(&rotor)?.unbalance(&unbalance, 300.0)?;
/// let x = q[Dof::X.global(3)];
/// assert!(x.norm() > 0.0);
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug)]
pub struct HarmonicResponse<'a> {
    rotor: &'a Rotor,
    free: DofSelection,
    /// Structural K, M, G, C restricted to the free DOFs, as triplets in one fixed order.
    k: GlobalMatrix,
    m: GlobalMatrix,
    g: GlobalMatrix,
    c: Option<GlobalMatrix>,
    solver: Option<Solver>,
}

/// The prepared solver of [`HarmonicResponse`].
#[derive(Debug)]
enum Solver {
    /// The complex banded LU, refilled per frequency.
    Band(Box<BandSolver>),
    /// faer's sparse LU; the symbolic part once computed.
    Sparse(Option<SymbolicLu<usize>>),
}

/// K, M, G, C in the storage layout of `lu`.
#[derive(Debug)]
struct BandSolver {
    k: Vec<f64>,
    m: Vec<f64>,
    g: Vec<f64>,
    c: Vec<f64>,
    lu: BandLu<c64>,
}

impl<'a> HarmonicResponse<'a> {
    /// Prepares the structural matrices of `rotor`.
    ///
    /// # Errors
    /// Allocation failure of the sparse matrices.
    pub fn new(rotor: &'a Rotor) -> Result<Self> {
        let free = rotor.free_lateral_dofs();
        Ok(Self {
            k: free.restrict_matrix(&rotor.stiffness_matrix()?)?,
            m: free.restrict_matrix(&rotor.mass_matrix()?)?,
            g: free.restrict_matrix(&rotor.gyroscopic_matrix()?)?,
            c: None,
            solver: None,
            free,
            rotor,
        })
    }

    /// An extra global damping matrix C (e.g. Rayleigh damping).
    ///
    /// # Errors
    /// A matrix of the wrong size.
    pub fn damping(mut self, c: &GlobalMatrix) -> Result<Self> {
        self.rotor.check_global_matrix("damping matrix", c)?;
        self.c = Some(self.free.restrict_matrix(c)?);
        self.solver = None;
        Ok(self)
    }

    /// The complex amplitudes `Q` (global numbering, constrained and axial DOFs zero) of the
    /// steady response to the load amplitudes `load` (global numbering) at spin `speed` \[rad/s\]:
    /// the synchronous case of [`HarmonicResponse::solve_at`] (frequency = spin).
    ///
    /// # Errors
    /// A load of the wrong length or with non-finite entries, support errors at `speed` (a
    /// magnetic bearing with integral action needs Ω ≠ 0), or a singular dynamic stiffness (an
    /// undamped resonance).
    pub fn solve(&mut self, speed: f64, load: &[Complex64]) -> Result<Vec<Complex64>> {
        self.solve_at(speed, speed, load)
    }

    /// The complex amplitudes `Q` (global numbering, constrained and axial DOFs zero) of the
    /// steady response at spin `speed` Ω \[rad/s\] to the load `Re(F e^{jωt})` of amplitudes
    /// `load` (global numbering) at the excitation `frequency` ω \[rad/s\]:
    ///
    /// ```text
    /// [ K + K_s(ω) − ω² M + jω (C + C_s(ω) − Ω G) ] Q = F
    /// ```
    ///
    /// with the supports at the motion frequency |ω| (errata E6). A negative ω is the complex
    /// conjugate problem: the response to `conj(F)` at |ω|, conjugated. The prepared solver is
    /// shared with [`HarmonicResponse::solve`]: one refill and factorization per call.
    ///
    /// # Errors
    /// A non-finite speed or frequency, a load of the wrong length or with non-finite entries,
    /// support errors at |ω| (a magnetic bearing needs ω ≠ 0), or a singular dynamic
    /// stiffness (an undamped resonance).
    pub fn solve_at(
        &mut self,
        speed: f64,
        frequency: f64,
        load: &[Complex64],
    ) -> Result<Vec<Complex64>> {
        let n_dofs = self.rotor.n_dofs();
        if load.len() != n_dofs || load.iter().any(|f| !(f.re.is_finite() && f.im.is_finite())) {
            return Err(Error::InvalidParameter {
                field: "harmonic response: load".into(),
                value: load.len() as f64,
                reason: "must have one finite complex amplitude per DOF",
            });
        }
        let mut x = self.free.restrict_vector(load);
        self.solve_free(speed, frequency, &mut x)?;
        Ok(self.free.expand_vector(&x, n_dofs))
    }

    /// The free lateral DOFs on which [`HarmonicResponse::solve_free`] works.
    pub(super) fn free(&self) -> &DofSelection {
        &self.free
    }

    /// The rotor analysed.
    pub(super) fn rotor(&self) -> &'a Rotor {
        self.rotor
    }

    /// Solves `A(Ω, ω) Q = F` in place on the free DOFs, with one factorization for any number
    /// of right-hand sides: `x` holds the columns `F` one after the other (a multiple of the
    /// number of free DOFs long) on entry and `Q` on return. The banded path refills and
    /// refactors the prepared storage without allocating.
    ///
    /// # Errors
    /// As [`HarmonicResponse::solve_at`] (not the load checks).
    pub(super) fn solve_free(&mut self, speed: f64, frequency: f64, x: &mut [c64]) -> Result<()> {
        crate::limits::SPEED.check_magnitude("harmonic response: speed", speed)?;
        finite("harmonic response: frequency", frequency)?;
        let singular = || Error::Singular {
            what: "dynamic stiffness of the harmonic response",
            condition: f64::INFINITY,
            hint: "an undamped resonance, or a rotor without enough supports",
        };
        let w = frequency;
        let solver = self.solver.take().unwrap_or_else(|| self.prepare());
        let solver = self.solver.insert(solver);
        match solver {
            Solver::Band(band) => {
                let BandSolver { k, m, g, c, lu } = &mut **band;
                let values = k.iter().zip(m.iter()).zip(g.iter().zip(c.iter()));
                for (a, ((&k, &m), (&g, &c))) in lu.values_mut().iter_mut().zip(values) {
                    *a = c64::new(k - w * w * m, w * (c - speed * g));
                }
                support_entries(self.rotor, &self.free, w, |i, j, v| lu.add(i, j, v))?;
                lu.equilibrate();
                lu.factor().map_err(|_| singular())?;
                for column in x.chunks_exact_mut(self.free.len()) {
                    lu.solve_in_place(column);
                }
            }
            Solver::Sparse(symbolic) => {
                let a = dynamic_stiffness(
                    self.rotor,
                    &self.free,
                    [&self.k, &self.m, &self.g],
                    self.c.as_ref(),
                    speed,
                    w,
                )?;
                let symbolic = match symbolic {
                    Some(symbolic) => symbolic,
                    None => symbolic.insert(SymbolicLu::try_new(a.symbolic()).map_err(|e| {
                        Error::Numerical {
                            what: "harmonic response",
                            reason: format!("{e:?}"),
                        }
                    })?),
                };
                let lu = Lu::try_new_with_symbolic(symbolic.clone(), a.as_ref())
                    .map_err(|_| singular())?;
                let n = self.free.len();
                let mut cols = Mat::<c64>::from_fn(n, x.len() / n, |i, j| x[j * n + i]);
                lu.solve_in_place(cols.as_mut());
                for (j, column) in x.chunks_exact_mut(n).enumerate() {
                    for (i, x) in column.iter_mut().enumerate() {
                        *x = cols[(i, j)];
                    }
                }
            }
        }
        if x.iter().any(|v| !(v.re.is_finite() && v.im.is_finite())) {
            return Err(singular());
        }
        Ok(())
    }

    /// The steady response to an unbalance at spin `speed` \[rad/s\].
    ///
    /// # Errors
    /// [`Error::SizeMismatch`] for an unbalance load built for a rotor of another size; as
    /// [`HarmonicResponse::solve`].
    pub fn unbalance(&mut self, unbalance: &UnbalanceLoad, speed: f64) -> Result<Vec<Complex64>> {
        unbalance.check_rotor("harmonic response", self.rotor.n_dofs())?;
        let f = unbalance.amplitudes(self.rotor.n_dofs(), speed)?;
        self.solve(speed, &f)
    }

    /// The unbalance response at each of `speeds` \[rad/s\]: a Bode sweep.
    ///
    /// # Errors
    /// As [`HarmonicResponse::solve`] at any speed.
    pub fn unbalance_sweep(
        &mut self,
        unbalance: &UnbalanceLoad,
        speeds: &[f64],
    ) -> Result<Vec<Vec<Complex64>>> {
        speeds
            .iter()
            .map(|&w| self.unbalance(unbalance, w))
            .collect()
    }

    /// The solver for the common pattern of the structural and support entries: banded if
    /// that suits it ([`band_suits`]), sparse otherwise.
    fn prepare(&self) -> Solver {
        let n = self.free.len();
        let structural: Vec<&GlobalMatrix> = [&self.k, &self.m, &self.g]
            .into_iter()
            .chain(&self.c)
            .collect();
        let mut pattern = Vec::new();
        for a in &structural {
            for j in 0..n {
                pattern.extend(a.row_idx_of_col(j).map(|i| (i, j)));
            }
        }
        for s in self.rotor.supports() {
            let k = s.stiffness_entries(&[[0.0; 2]; 2], [false; 2]);
            let c = s.damping_entries(&[[0.0; 2]; 2]);
            pattern.extend(k.into_iter().chain(c).filter_map(|(r, col, _)| {
                Some((self.free.local_index(r)?, self.free.local_index(col)?))
            }));
        }
        let (kl, ku) = bandwidths(pattern.iter().copied());
        if !band_suits(n, kl, ku, pattern.len()) {
            return Solver::Sparse(None);
        }
        let lu = BandLu::zeros(n, kl, ku);
        let band = |a: Option<&GlobalMatrix>| {
            let mut values = vec![0.0; lu.storage_len()];
            if let Some(a) = a {
                for j in 0..n {
                    for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                        values[lu.slot(i, j)] += v;
                    }
                }
            }
            values
        };
        Solver::Band(Box::new(BandSolver {
            k: band(Some(&self.k)),
            m: band(Some(&self.m)),
            g: band(Some(&self.g)),
            c: band(self.c.as_ref()),
            lu,
        }))
    }
}

/// Calls `emit(i, j, value)` for every support entry of the dynamic stiffness at the motion
/// frequency `frequency` ω on the free DOFs: `K_s(|ω|)` and `jω C_s(|ω|)`, zeros included (the
/// pattern is fixed).
fn support_entries(
    rotor: &Rotor,
    free: &DofSelection,
    frequency: f64,
    mut emit: impl FnMut(usize, usize, c64),
) -> Result<()> {
    let jw = c64::new(0.0, frequency);
    for s in rotor.supports() {
        let coef = s.support.coefficients(frequency.abs())?;
        let k = s.stiffness_entries(&coef.stiffness, [false; 2]);
        let c = s.damping_entries(&coef.damping);
        let scaled = k
            .into_iter()
            .map(|e| (e, c64::new(1.0, 0.0)))
            .chain(c.into_iter().map(|e| (e, jw)));
        for ((r, col, v), scale) in scaled {
            if let (Some(i), Some(j)) = (free.local_index(r), free.local_index(col)) {
                emit(i, j, scale * v);
            }
        }
    }
    Ok(())
}

/// K + K_s(ω) − ω²M + jω(C + C_s(ω) − ΩG) at spin `speed` Ω and `frequency` ω on the free DOFs
/// (`[k, m, g]` and `c` restricted to them), every structural entry present so that the
/// pattern does not depend on Ω or ω.
fn dynamic_stiffness(
    rotor: &Rotor,
    free: &DofSelection,
    [k, m, g]: [&GlobalMatrix; 3],
    c: Option<&GlobalMatrix>,
    speed: f64,
    frequency: f64,
) -> Result<SparseColMat<usize, c64>> {
    let n = free.len();
    let mut t: Vec<Triplet<usize, usize, c64>> = Vec::new();
    let mut add = |a: &GlobalMatrix, s: c64| {
        for j in 0..a.ncols() {
            for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                t.push(Triplet::new(i, j, s * v));
            }
        }
    };
    let jw = c64::new(0.0, frequency);
    add(k, c64::new(1.0, 0.0));
    add(m, c64::new(-frequency * frequency, 0.0));
    add(g, -jw * speed);
    if let Some(c) = c {
        add(c, jw);
    }
    support_entries(rotor, free, frequency, |i, j, v| {
        t.push(Triplet::new(i, j, v))
    })?;
    SparseColMat::try_new_from_triplets(n, n, &t).map_err(|e| Error::Numerical {
        what: "harmonic response",
        reason: format!("{e:?}"),
    })
}
