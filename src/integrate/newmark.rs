//! The Newmark-β integrator; the scheme is documented in [`crate::integrate`].

use super::{check_vector, harmonic_solve};
use crate::error::{Error, Result};
use crate::linalg::GlobalMatrix;
use crate::linalg::linear_combination;
use crate::linalg::{Factorization, Workspace, band_suits, bandwidths};
use num_complex::Complex64;

/// An external load `f(t)`.
///
/// Closures `FnMut(f64, &mut [f64])` are loads.
pub trait Load {
    /// Writes `f(t)` into `f`, which holds zeros on entry (one entry per DOF).
    fn load(&mut self, t: f64, f: &mut [f64]);
}

impl<F: FnMut(f64, &mut [f64])> Load for F {
    fn load(&mut self, t: f64, f: &mut [f64]) {
        self(t, f)
    }
}

/// The harmonic load `f(t) = cos(ωt) f_c + sin(ωt) f_s`, the load of
/// [`Newmark::steady_state`].
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicLoad {
    /// Angular frequency ω \[rad/s\].
    pub omega: f64,
    /// Cosine amplitudes `f_c`, one per DOF.
    pub cos: Vec<f64>,
    /// Sine amplitudes `f_s`, one per DOF.
    pub sin: Vec<f64>,
}

impl Load for HarmonicLoad {
    fn load(&mut self, t: f64, f: &mut [f64]) {
        let (s, c) = (self.omega * t).sin_cos();
        for ((fi, fc), fs) in f.iter_mut().zip(&self.cos).zip(&self.sin) {
            *fi = c * fc + s * fs;
        }
    }
}

/// A state-dependent force, added to the load (explicit, see [`crate::integrate`]).
///
/// Closures `FnMut(f64, &[f64], &[f64], &mut [f64])` (arguments `t, x, v, f`) are hooks.
pub trait Hook {
    /// Adds the force at time `t` and state `(x, v)` to `f`, which holds the load `f(t)`.
    fn force(&mut self, t: f64, x: &[f64], v: &[f64], f: &mut [f64]);
}

impl<F: FnMut(f64, &[f64], &[f64], &mut [f64])> Hook for F {
    fn force(&mut self, t: f64, x: &[f64], v: &[f64], f: &mut [f64]) {
        self(t, x, v, f)
    }
}

/// The absent [`Hook`]: adds nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoHook;

impl Hook for NoHook {
    fn force(&mut self, _t: f64, _x: &[f64], _v: &[f64], _f: &mut [f64]) {}
}

/// How the run starts.
#[derive(Debug, Clone, PartialEq)]
enum Start {
    /// Given `x0`, `v0` (zeros if empty).
    State { x: Vec<f64>, v: Vec<f64> },
    /// `K x0 = f(0)`, `v0 = 0`.
    Static,
    /// Steady state under a [`HarmonicLoad`].
    SteadyState {
        omega: f64,
        cos: Vec<f64>,
        sin: Vec<f64>,
        discrete: bool,
    },
}

/// Newmark-β integrator for `M a + C v + K x = f(t)` with constant sparse `M`, `C`, `K`;
/// the scheme, its constants and accuracy are in [`crate::integrate`].
///
/// ```
/// use rotordyn::Newmark;
/// use rotordyn::linalg::{SparseColMat, Triplet};
/// // one mass on a spring: m = 1 kg, k = 1 N/m, released from x = 1 m
/// let one = SparseColMat::<usize, f64>::try_new_from_triplets(1, 1, &[Triplet::new(0, 0, 1.0)])
///     .unwrap();
/// let zero = SparseColMat::<usize, f64>::try_new_from_triplets(1, 1, &[]).unwrap();
/// let r = Newmark::new(&one, &zero, &one)?
///     .time_step(1e-3)
///     .initial(vec![1.0], vec![0.0])
///     .run(1000, |_t: f64, _f: &mut [f64]| {})?;
/// assert!((r.displacements[0][1000] - 1f64.cos()).abs() < 1e-6);
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Newmark {
    m: GlobalMatrix,
    c: GlobalMatrix,
    k: GlobalMatrix,
    gamma: f64,
    beta: f64,
    dt: f64,
    output: Option<Vec<usize>>,
    /// Whether [`Response`] keeps velocities and accelerations.
    record: [bool; 2],
    decimation: usize,
    bound: f64,
    start: Start,
    a0: Option<Vec<f64>>,
}

/// Result of [`Newmark::run`]: time histories of the output DOFs, plain data.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Response {
    /// The output DOFs, in the order of the histories.
    pub dofs: Vec<usize>,
    /// Times of the kept samples \[s\], from 0 (the initial state) every `decimation` steps.
    pub times: Vec<f64>,
    /// `displacements[k][i]`: displacement of DOF `dofs[k]` at `times[i]`.
    pub displacements: Vec<Vec<f64>>,
    /// Velocities, indexed as `displacements`; empty unless asked for
    /// ([`Newmark::record_velocities`]).
    pub velocities: Vec<Vec<f64>>,
    /// Accelerations, indexed as `displacements`; empty unless asked for
    /// ([`Newmark::record_accelerations`]).
    pub accelerations: Vec<Vec<f64>>,
}

fn order_error(what: &str, value: usize) -> Error {
    Error::InvalidParameter {
        field: format!("Newmark: {what}"),
        value: value as f64,
        reason: "must equal the order of the mass matrix",
    }
}

impl Newmark {
    /// An integrator for the square matrices `m`, `c`, `k` of one order, with γ = 1/2,
    /// β = 1/4, all DOFs as output, no decimation, no divergence bound beyond finiteness and
    /// the start from rest. The time step must be set with [`Newmark::time_step`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if the matrices are not square of one order.
    pub fn new(m: &GlobalMatrix, c: &GlobalMatrix, k: &GlobalMatrix) -> Result<Self> {
        let n = m.nrows();
        if m.ncols() != n {
            return Err(order_error("columns of M", m.ncols()));
        }
        for (name, a) in [("C", c), ("K", k)] {
            if a.nrows() != n {
                return Err(order_error(&format!("rows of {name}"), a.nrows()));
            }
            if a.ncols() != n {
                return Err(order_error(&format!("columns of {name}"), a.ncols()));
            }
        }
        Ok(Self {
            m: m.clone(),
            c: c.clone(),
            k: k.clone(),
            gamma: 0.5,
            beta: 0.25,
            dt: f64::NAN,
            output: None,
            record: [false; 2],
            decimation: 1,
            bound: f64::INFINITY,
            start: Start::State {
                x: Vec::new(),
                v: Vec::new(),
            },
            a0: None,
        })
    }

    /// Number of DOFs.
    pub fn n_dofs(&self) -> usize {
        self.m.nrows()
    }

    /// γ (default 1/2); must be finite and ≥ 0.
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.gamma = gamma;
        self
    }

    /// β (default 1/4); must be finite and > 0.
    pub fn beta(mut self, beta: f64) -> Self {
        self.beta = beta;
        self
    }

    /// Time step Δt \[s\]; must be finite and > 0. Required.
    pub fn time_step(mut self, dt: f64) -> Self {
        self.dt = dt;
        self
    }

    /// The DOFs recorded in the [`Response`], in this order (default all).
    pub fn output_dofs(mut self, dofs: Vec<usize>) -> Self {
        self.output = Some(dofs);
        self
    }

    /// Also records the velocities of the output DOFs (default: displacements only).
    pub fn record_velocities(mut self, on: bool) -> Self {
        self.record[0] = on;
        self
    }

    /// Also records the accelerations of the output DOFs (default: displacements only).
    pub fn record_accelerations(mut self, on: bool) -> Self {
        self.record[1] = on;
        self
    }

    /// Records every `n`-th step (default 1: every step); the initial state is always
    /// recorded. `n` = 0 is rejected.
    pub fn decimation(mut self, n: usize) -> Self {
        self.decimation = n;
        self
    }

    /// Absolute bound on every displacement: a step after which some `|x_i| > x_max` stops
    /// the run with [`Error::Diverged`]. Non-finite displacements or velocities always stop
    /// it. Default ∞ (only non-finite values stop the run); must be > 0 and not NaN.
    pub fn divergence_bound(mut self, x_max: f64) -> Self {
        self.bound = x_max;
        self
    }

    /// Starts from displacements `x0` and velocities `v0` (default: rest, both zero); the
    /// initial acceleration solves the equation of motion at t = 0 (needs a regular `M`)
    /// unless given by [`Newmark::initial_acceleration`].
    pub fn initial(mut self, x0: Vec<f64>, v0: Vec<f64>) -> Self {
        self.start = Start::State { x: x0, v: v0 };
        self
    }

    /// Sets the initial acceleration instead of solving the equation of motion at t = 0,
    /// for a singular `M` or a deliberately inconsistent start.
    pub fn initial_acceleration(mut self, a0: Vec<f64>) -> Self {
        self.a0 = Some(a0);
        self
    }

    /// Starts from the static solution `K x0 = f(0)` (the load only; a hook enters through
    /// the initial acceleration), `v0 = 0`.
    pub fn static_start(mut self) -> Self {
        self.start = Start::Static;
        self
    }

    /// Starts on the steady state under the [`HarmonicLoad`] `load` (run with that load):
    /// `x(t) = Re(X e^{iωt})` with `(K + s_v C + s_a M) X = f_c − i f_s`.
    ///
    /// With `discrete = false`, `s_v = iω`, `s_a = −ω²`: the exact steady state, which the
    /// integrator follows only up to its discretization error. With `discrete = true`, the
    /// steady state of the discrete scheme itself: with `z = e^{iωΔt}`,
    /// `p = Δt((1−γ) + γz)/(z−1)`, `q = (Δt p + Δt²((1/2−β) + βz))/(z−1)`, `s_v = p/q`,
    /// `s_a = 1/q` (for γ = 1/2, β = 1/4: `s_v = iω_h`, `s_a = −ω_h²`,
    /// `ω_h = (2/Δt) tan(ωΔt/2)`); the run then stays on it to round-off. The initial
    /// acceleration is `Re(s_a X)`.
    pub fn steady_state(mut self, load: &HarmonicLoad, discrete: bool) -> Self {
        self.start = Start::SteadyState {
            omega: load.omega,
            cos: load.cos.clone(),
            sin: load.sin.clone(),
            discrete,
        };
        self
    }

    /// Runs `steps` steps under `load`.
    ///
    /// # Errors
    /// As [`Newmark::start_with_hook`] and [`NewmarkState::step`].
    pub fn run<L: Load>(&self, steps: usize, load: L) -> Result<Response> {
        self.run_with_hook(steps, load, NoHook)
    }

    /// Runs `steps` steps under `load` plus the state-dependent force `hook`.
    ///
    /// # Errors
    /// As [`Newmark::start_with_hook`] and [`NewmarkState::step`].
    pub fn run_with_hook<L: Load, H: Hook>(
        &self,
        steps: usize,
        load: L,
        hook: H,
    ) -> Result<Response> {
        let mut state = self.start_with_hook(load, hook)?;
        let dofs = match &self.output {
            Some(d) => d.clone(),
            None => (0..self.n_dofs()).collect(),
        };
        let samples = (steps / self.decimation).saturating_add(1);
        let series = |on: bool| super::histories(if on { dofs.len() } else { 0 }, samples);
        let [velocities, accelerations] = self.record;
        let mut r = Response {
            times: super::histories(1, samples)?.pop().unwrap_or_default(),
            displacements: series(true)?,
            velocities: series(velocities)?,
            accelerations: series(accelerations)?,
            dofs,
        };
        let record = |r: &mut Response, s: &NewmarkState<'_, L, H>| {
            r.times.push(s.time());
            for (h, &d) in r.displacements.iter_mut().zip(&r.dofs) {
                h.push(s.x[d]);
            }
            for (h, &d) in r.velocities.iter_mut().zip(&r.dofs) {
                h.push(s.v[d]);
            }
            for (h, &d) in r.accelerations.iter_mut().zip(&r.dofs) {
                h.push(s.a[d]);
            }
        };
        record(&mut r, &state);
        for i in 1..=steps {
            state.step()?;
            if i % self.decimation == 0 {
                record(&mut r, &state);
            }
        }
        Ok(r)
    }

    /// The initial state under `load`, for stepping with [`NewmarkState::step`].
    ///
    /// # Errors
    /// As [`Newmark::start_with_hook`].
    pub fn start<L: Load>(&self, load: L) -> Result<NewmarkState<'_, L, NoHook>> {
        self.start_with_hook(load, NoHook)
    }

    /// The initial state under `load` and `hook`, for stepping with [`NewmarkState::step`].
    ///
    /// # Errors
    /// - [`Error::InvalidParameter`]: Δt unset, ≤ 0 or non-finite; β ≤ 0 or γ < 0 or
    ///   non-finite; decimation 0; a NaN or non-positive divergence bound; an output DOF out
    ///   of range; initial vectors of the wrong length or with non-finite entries; a
    ///   steady-state frequency that is negative, non-finite or (discrete) with ωΔt a
    ///   multiple of 2π.
    /// - [`Error::Singular`]: the effective matrix `M + γΔt C + βΔt² K`; `M` when it gives
    ///   the initial acceleration; `K` for the static start; the harmonic system for the
    ///   steady-state start (undamped resonance).
    /// - [`Error::Numerical`]: non-finite matrix entries.
    /// - [`Error::Diverged`]: a non-finite initial acceleration.
    pub fn start_with_hook<L: Load, H: Hook>(
        &self,
        mut load: L,
        mut hook: H,
    ) -> Result<NewmarkState<'_, L, H>> {
        let n = self.n_dofs();
        let (dt, gamma, beta) = (self.dt, self.gamma, self.beta);
        crate::error::positive("Newmark time step", dt)?;
        crate::error::positive("Newmark beta", beta)?;
        crate::error::non_negative("Newmark gamma", gamma)?;
        super::check_recording("Newmark", self.decimation, self.bound)?;
        if let Some(&d) = self.output.iter().flatten().find(|&&d| d >= n) {
            return Err(Error::InvalidParameter {
                field: "Newmark output DOF".into(),
                value: d as f64,
                reason: "is out of range (must be < the number of DOFs)",
            });
        }
        let effective = linear_combination(
            n,
            &[
                (1.0, &self.m),
                (gamma * dt, &self.c),
                (beta * dt * dt, &self.k),
            ],
        )?;
        let lu = Factorization::new(
            &effective,
            "Newmark effective matrix M + γΔt C + βΔt² K",
            "some DOF has no mass, damping or stiffness, or the time step is extreme",
        )?;
        let workspace = lu.workspace("Newmark workspace")?;
        let mut f = vec![0.0; n];
        load.load(0.0, &mut f);
        let (x, v, a_harmonic) = match &self.start {
            Start::State { x, v } => {
                let x = if x.is_empty() {
                    vec![0.0; n]
                } else {
                    x.clone()
                };
                let v = if v.is_empty() {
                    vec![0.0; n]
                } else {
                    v.clone()
                };
                (x, v, None)
            }
            Start::Static => {
                let mut x = f.clone();
                solve(
                    &self.k,
                    "stiffness matrix K of the Newmark static start",
                    "the system has rigid-body modes; start from a given state instead",
                    &mut x,
                )?;
                (x, vec![0.0; n], None)
            }
            Start::SteadyState {
                omega,
                cos,
                sin,
                discrete,
            } => {
                let (x, v, a) =
                    self.harmonic_state(*omega, cos, sin, *discrete, dt, gamma, beta)?;
                (x, v, Some(a))
            }
        };
        check_vector("Newmark initial displacement", &x, n)?;
        check_vector("Newmark initial velocity", &v, n)?;
        let a = match (&self.a0, a_harmonic) {
            (Some(a), _) => {
                check_vector("Newmark initial acceleration", a, n)?;
                a.clone()
            }
            (None, Some(a)) => a,
            (None, None) => {
                hook.force(0.0, &x, &v, &mut f);
                let mut a = f.clone();
                mul_sub(&self.c, &v, &mut a);
                mul_sub(&self.k, &x, &mut a);
                solve(
                    &self.m,
                    "mass matrix M of the Newmark initial acceleration",
                    "some DOF has no mass; give the initial acceleration \
                     (Newmark::initial_acceleration)",
                    &mut a,
                )?;
                a
            }
        };
        if let Some((dof, &value)) = a.iter().enumerate().find(|(_, a)| !a.is_finite()) {
            return Err(Error::Diverged {
                time: 0.0,
                step: 0,
                dof,
                value,
            });
        }
        Ok(NewmarkState {
            newmark: self,
            products: Products::new(&self.c, &self.k),
            lu,
            workspace,
            load,
            hook,
            x,
            v,
            a,
            xp: vec![0.0; n],
            vp: vec![0.0; n],
            r: vec![0.0; n],
            step: 0,
        })
    }

    /// `(x0, v0, a0)` of the steady state under `cos ωt f_c + sin ωt f_s`.
    #[allow(clippy::too_many_arguments)]
    fn harmonic_state(
        &self,
        omega: f64,
        cos: &[f64],
        sin: &[f64],
        discrete: bool,
        dt: f64,
        gamma: f64,
        beta: f64,
    ) -> Result<(Vec<f64>, Vec<f64>, Vec<f64>)> {
        let n = self.n_dofs();
        crate::error::non_negative("Newmark steady-state frequency", omega)?;
        check_vector("Newmark steady-state cosine load", cos, n)?;
        check_vector("Newmark steady-state sine load", sin, n)?;
        let (sv, sa) = if discrete {
            let z = Complex64::from_polar(1.0, omega * dt);
            let zm1 = z - 1.0;
            if zm1.norm() < 1e-12 {
                return Err(Error::InvalidParameter {
                    field: "Newmark steady-state frequency".into(),
                    value: omega,
                    reason: "ω Δt must not be a multiple of 2π for the discrete steady state",
                });
            }
            let p = dt * ((1.0 - gamma) + gamma * z) / zm1;
            let q = (dt * p + dt * dt * ((0.5 - beta) + beta * z)) / zm1;
            (p / q, 1.0 / q)
        } else {
            (
                Complex64::new(0.0, omega),
                Complex64::new(-omega * omega, 0.0),
            )
        };
        let load = HarmonicLoad {
            omega,
            cos: cos.to_vec(),
            sin: sin.to_vec(),
        };
        let terms = [
            (Complex64::new(1.0, 0.0), &self.k),
            (sv, &self.c),
            (sa, &self.m),
        ];
        let (xr, xi) = harmonic_solve(
            &terms,
            &load,
            "harmonic system K + s C + s² M of the Newmark steady-state start",
        )?;
        let re = |s: Complex64| -> Vec<f64> {
            xr.iter()
                .zip(&xi)
                .map(|(&r, &i)| (s * Complex64::new(r, i)).re)
                .collect()
        };
        let (v, a) = (re(sv), re(sa));
        Ok((xr, v, a))
    }
}

/// Solves `a x = b` once: `x` holds `b` on entry; `what`, `hint` as in [`Factorization::new`].
fn solve(a: &GlobalMatrix, what: &'static str, hint: &'static str, x: &mut [f64]) -> Result<()> {
    let lu = Factorization::new(a, what, hint)?;
    let mut workspace = lu.workspace(what)?;
    lu.solve_in_place(x, &mut workspace);
    Ok(())
}

/// `C` and `K` merged row by row with both values per entry, `[c_ij, k_ij]`, for
/// `r −= C ṽ + K x̃` in one pass over the interleaved `[ṽ_j, x̃_j]`: as dense band rows when
/// banded (no indices, vectorizable), else as compressed rows of the union pattern.
#[derive(Debug)]
struct Products {
    pattern: Pattern,
    values: Vec<[f64; 2]>,
    /// `[ṽ_j, x̃_j]`.
    vx: Vec<[f64; 2]>,
}

/// Where the entries of [`Products`] are.
#[derive(Debug)]
enum Pattern {
    /// Row `i` holds columns `i − kl ..= i + ku` at `i w + kl + j − i`, `w = kl + ku + 1`,
    /// zero outside the matrix.
    Band { kl: usize, ku: usize },
    /// Row `i` is `start[i]..start[i + 1]` of the values and `columns`.
    Rows {
        start: Vec<usize>,
        columns: Vec<usize>,
    },
}

impl Products {
    fn new(c: &GlobalMatrix, k: &GlobalMatrix) -> Self {
        let n = c.nrows();
        let mut entries: Vec<(usize, usize, [f64; 2])> = Vec::new();
        for (slot, a) in [c, k].into_iter().enumerate() {
            for j in 0..n {
                for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
                    let mut pair = [0.0; 2];
                    pair[slot] = v;
                    entries.push((i, j, pair));
                }
            }
        }
        let vx = vec![[0.0; 2]; n];
        let (kl, ku) = bandwidths(entries.iter().map(|&(i, j, _)| (i, j)));
        if band_suits(n, kl, ku, entries.len()) {
            let w = kl + ku + 1;
            let mut values = vec![[0.0; 2]; n * w];
            for (i, j, [cv, kv]) in entries {
                let at = &mut values[i * w + kl + j - i];
                at[0] += cv;
                at[1] += kv;
            }
            return Self {
                pattern: Pattern::Band { kl, ku },
                values,
                vx,
            };
        }
        entries.sort_by_key(|&(i, j, _)| (i, j));
        let mut start = vec![0; n + 1];
        let mut columns = Vec::with_capacity(entries.len());
        let mut values: Vec<[f64; 2]> = Vec::with_capacity(entries.len());
        let mut last = None;
        for (i, j, [cv, kv]) in entries {
            match values.last_mut() {
                Some(value) if last == Some((i, j)) => {
                    value[0] += cv;
                    value[1] += kv;
                }
                _ => {
                    columns.push(j);
                    values.push([cv, kv]);
                    start[i + 1] = columns.len();
                    last = Some((i, j));
                }
            }
        }
        for i in 0..n {
            start[i + 1] = start[i + 1].max(start[i]);
        }
        Self {
            pattern: Pattern::Rows { start, columns },
            values,
            vx,
        }
    }

    /// `r −= C v + K x`.
    fn mul_sub(&mut self, v: &[f64], x: &[f64], r: &mut [f64]) {
        for (vx, (&v, &x)) in self.vx.iter_mut().zip(v.iter().zip(x)) {
            *vx = [v, x];
        }
        let vx = &self.vx;
        match &self.pattern {
            Pattern::Band { kl, ku } => {
                let (n, w) = (r.len(), kl + ku + 1);
                for (i, (ri, row)) in r.iter_mut().zip(self.values.chunks_exact(w)).enumerate() {
                    let (lo, hi) = (i.saturating_sub(*kl), (i + ku + 1).min(n));
                    *ri -= dot(&row[lo + kl - i..hi + kl - i], &vx[lo..hi]);
                }
            }
            Pattern::Rows { start, columns } => {
                for (ri, range) in r.iter_mut().zip(start.windows(2)) {
                    let (columns, values) = (
                        &columns[range[0]..range[1]],
                        &self.values[range[0]..range[1]],
                    );
                    let mut s = [0.0; 2];
                    for (&j, &[c, k]) in columns.iter().zip(values) {
                        let [v, x] = vx[j];
                        s[0] += c * v;
                        s[1] += k * x;
                    }
                    *ri -= s[0] + s[1];
                }
            }
        }
    }
}

/// `Σ_j a_j[0] b_j[0] + a_j[1] b_j[1]` for slices of one length, in four partial sums.
#[inline]
fn dot(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let mut s = [[0.0; 2]; 2];
    for (a, b) in a.chunks_exact(2).zip(b.chunks_exact(2)) {
        for l in 0..2 {
            s[l][0] += a[l][0] * b[l][0];
            s[l][1] += a[l][1] * b[l][1];
        }
    }
    if let (Some(a), Some(b)) = (
        a.chunks_exact(2).remainder().first(),
        b.chunks_exact(2).remainder().first(),
    ) {
        s[0][0] += a[0] * b[0];
        s[0][1] += a[1] * b[1];
    }
    (s[0][0] + s[1][0]) + (s[0][1] + s[1][1])
}

/// `r −= A x`.
#[inline]
fn mul_sub(a: &GlobalMatrix, x: &[f64], r: &mut [f64]) {
    for (j, &xj) in x.iter().enumerate() {
        for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            r[i] -= v * xj;
        }
    }
}

/// A running Newmark integration: the state at the current step and its workspace.
pub struct NewmarkState<'a, L, H> {
    newmark: &'a Newmark,
    products: Products,
    lu: Factorization,
    workspace: Workspace,
    load: L,
    hook: H,
    x: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    xp: Vec<f64>,
    vp: Vec<f64>,
    r: Vec<f64>,
    step: usize,
}

impl<L, H> std::fmt::Debug for NewmarkState<'_, L, H> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NewmarkState")
            .field("step", &self.step)
            .field("x", &self.x)
            .field("v", &self.v)
            .field("a", &self.a)
            .finish_non_exhaustive()
    }
}

impl<L: Load, H: Hook> NewmarkState<'_, L, H> {
    /// Advances one step. Does not allocate.
    ///
    /// # Errors
    /// [`Error::Diverged`] if a displacement of the new state exceeds the
    /// [divergence bound](Newmark::divergence_bound) or a displacement or velocity is
    /// non-finite: the time and step reached and the first offending DOF and its value. The state is then left at that step.
    pub fn step(&mut self) -> Result<()> {
        let nm = self.newmark;
        let (dt, gamma, beta) = (nm.dt, nm.gamma, nm.beta);
        let (cx, cv) = (dt * dt * (0.5 - beta), dt * (1.0 - gamma));
        for (((xp, vp), &x), (&v, &a)) in self
            .xp
            .iter_mut()
            .zip(&mut self.vp)
            .zip(&self.x)
            .zip(self.v.iter().zip(&self.a))
        {
            *xp = x + dt * v + cx * a;
            *vp = v + cv * a;
        }
        let step = self.step + 1;
        let t = step as f64 * dt;
        self.r.fill(0.0);
        self.load.load(t, &mut self.r);
        self.hook.force(t, &self.xp, &self.vp, &mut self.r);
        self.products.mul_sub(&self.vp, &self.xp, &mut self.r);
        self.lu.solve_in_place(&mut self.r, &mut self.workspace);
        let (bx, bv) = (beta * dt * dt, gamma * dt);
        let bound = nm.bound.min(f64::MAX);
        let mut ok = true;
        for (((x, v), a), ((&xp, &vp), &r)) in self
            .x
            .iter_mut()
            .zip(&mut self.v)
            .zip(&mut self.a)
            .zip(self.xp.iter().zip(&self.vp).zip(&self.r))
        {
            *a = r;
            *x = xp + bx * r;
            *v = vp + bv * r;
            ok &= x.abs() <= bound && v.abs() <= f64::MAX;
        }
        self.step = step;
        if !ok {
            for (dof, (&x, &v)) in self.x.iter().zip(&self.v).enumerate() {
                let value = if x.is_nan() || x.abs() > bound {
                    x
                } else if !v.is_finite() {
                    v
                } else {
                    continue;
                };
                return Err(Error::Diverged {
                    time: t,
                    step,
                    dof,
                    value,
                });
            }
        }
        Ok(())
    }

    /// Steps done.
    pub fn step_count(&self) -> usize {
        self.step
    }

    /// Current time `step_count · Δt` \[s\].
    pub fn time(&self) -> f64 {
        self.step as f64 * self.newmark.dt
    }

    /// Current displacements.
    pub fn displacement(&self) -> &[f64] {
        &self.x
    }

    /// Current velocities.
    pub fn velocity(&self) -> &[f64] {
        &self.v
    }

    /// Current accelerations.
    pub fn acceleration(&self) -> &[f64] {
        &self.a
    }
}
