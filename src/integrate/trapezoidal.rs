//! The trapezoidal rule for first-order descriptor systems `E ẏ = A y + f(t)`; the scheme is
//! documented in [`crate::integrate`].

use super::{HarmonicLoad, Load, check_vector, harmonic_solve};
use crate::error::{Error, Result};
use crate::linalg::GlobalMatrix;
use crate::linalg::linear_combination;
use crate::linalg::{Factorization, Workspace, ruiz_equilibrate, scale_rows};
use num_complex::Complex64;
use std::ops::Range;

/// How a [`Trapezoidal`] run starts.
#[derive(Debug, Clone, PartialEq)]
enum Start {
    /// Given `y0` (zeros if empty).
    State(Vec<f64>),
    /// Steady state under a [`HarmonicLoad`].
    SteadyState { load: HarmonicLoad, discrete: bool },
}

/// The trapezoidal rule (Crank–Nicolson) for `E ẏ = A y + f(t)` with constant sparse `E`, `A`:
///
/// ```text
/// (E − Δt/2 A) y_{n+1} = (E + Δt/2 A) y_n + Δt/2 (f_n + f_{n+1})
/// ```
///
/// Second order, A-stable, no numerical damping: the first-order counterpart of Newmark's
/// average acceleration, which it reproduces exactly on `[x; v]` with `E = diag(I, M)`,
/// `A = [0, I; −K, −C]`. `E` may be singular (algebraic states) as long as the pencil is regular.
/// Its steady state under `F cos ωt` is the exact response at `ω_h = (2/Δt) tan(ωΔt/2)`.
///
/// ```
/// use rotordyn::integrate::Trapezoidal;
/// use rotordyn::linalg::{SparseColMat, Triplet};
/// // ẏ = −y, y(0) = 1
/// let e = SparseColMat::<usize, f64>::try_new_from_triplets(1, 1, &[Triplet::new(0, 0, 1.0)])
///     .unwrap();
/// let a = SparseColMat::<usize, f64>::try_new_from_triplets(1, 1, &[Triplet::new(0, 0, -1.0)])
///     .unwrap();
/// let r = Trapezoidal::new(&e, &a)?
///     .time_step(1e-3)
///     .initial(vec![1.0])
///     .run(1000, |_t: f64, _f: &mut [f64]| {})?;
/// assert!((r.states[0][1000] - (-1f64).exp()).abs() < 1e-7);
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Trapezoidal {
    e: GlobalMatrix,
    a: GlobalMatrix,
    dt: f64,
    output: Option<Vec<usize>>,
    decimation: usize,
    bound: f64,
    bounded: Option<Range<usize>>,
    start: Start,
}

/// Result of [`Trapezoidal::run`]: time histories of the output states, plain data.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StateHistory {
    /// The output states, in the order of the histories.
    pub indices: Vec<usize>,
    /// Times of the kept samples \[s\], from 0 (the initial state) every `decimation` steps.
    pub times: Vec<f64>,
    /// `states[k][i]`: state `indices[k]` at `times[i]`.
    pub states: Vec<Vec<f64>>,
}

impl Trapezoidal {
    /// An integrator for the square matrices `e`, `a` of one order, all states as output, no
    /// decimation, no divergence bound beyond finiteness, starting from zero. The time step
    /// must be set with [`Trapezoidal::time_step`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if the matrices are not square of one order.
    pub fn new(e: &GlobalMatrix, a: &GlobalMatrix) -> Result<Self> {
        let n = e.nrows();
        for (name, rows, cols) in [
            ("columns of E", e.ncols(), n),
            ("rows of A", a.nrows(), n),
            ("columns of A", a.ncols(), n),
        ] {
            if rows != cols {
                return Err(Error::InvalidParameter {
                    field: format!("trapezoidal rule: {name}"),
                    value: rows as f64,
                    reason: "must equal the order of E",
                });
            }
        }
        Ok(Self {
            e: e.clone(),
            a: a.clone(),
            dt: f64::NAN,
            output: None,
            decimation: 1,
            bound: f64::INFINITY,
            bounded: None,
            start: Start::State(Vec::new()),
        })
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.e.nrows()
    }

    /// Time step Δt \[s\]; must be finite and > 0. Required.
    pub fn time_step(mut self, dt: f64) -> Self {
        self.dt = dt;
        self
    }

    /// The states recorded in the [`StateHistory`], in this order (default all).
    pub fn output_states(mut self, states: Vec<usize>) -> Self {
        self.output = Some(states);
        self
    }

    /// Records every `n`-th step (default 1); the initial state is always recorded. `n` = 0 is
    /// rejected.
    pub fn decimation(mut self, n: usize) -> Self {
        self.decimation = n;
        self
    }

    /// Absolute bound on the states in `states` (e.g. the displacements of a mechanical
    /// system): a step after which one of them exceeds `y_max` in magnitude stops the run with
    /// [`Error::Diverged`]. Non-finite states always stop it. Default ∞; `y_max` must be > 0
    /// and not NaN.
    pub fn divergence_bound(mut self, y_max: f64, states: Range<usize>) -> Self {
        self.bound = y_max;
        self.bounded = Some(states);
        self
    }

    /// Starts from `y0` (default: zero).
    pub fn initial(mut self, y0: Vec<f64>) -> Self {
        self.start = Start::State(y0);
        self
    }

    /// Starts on the steady state `y(t) = Re(Y e^{iωt})` under the [`HarmonicLoad`] `load`
    /// (run with that load): `(s E − A) Y = f_c − i f_s` with `s = iω` (`discrete = false`, the
    /// exact steady state) or `s = i (2/Δt) tan(ωΔt/2)` (`discrete = true`, the steady state of
    /// the scheme itself, which the run keeps to round-off).
    pub fn steady_state(mut self, load: &HarmonicLoad, discrete: bool) -> Self {
        self.start = Start::SteadyState {
            load: load.clone(),
            discrete,
        };
        self
    }

    /// Runs `steps` steps under `load`.
    ///
    /// # Errors
    /// As [`Trapezoidal::start`] and [`TrapezoidalState::step`].
    pub fn run<L: Load>(&self, steps: usize, load: L) -> Result<StateHistory> {
        let mut state = self.start(load)?;
        let indices = match &self.output {
            Some(d) => d.clone(),
            None => (0..self.n_states()).collect(),
        };
        let samples = (steps / self.decimation).saturating_add(1);
        let mut h = StateHistory {
            times: super::histories(1, samples)?.pop().unwrap_or_default(),
            states: super::histories(indices.len(), samples)?,
            indices,
        };
        let record = |h: &mut StateHistory, s: &TrapezoidalState<'_, L>| {
            h.times.push(s.time());
            for (k, &i) in h.indices.iter().enumerate() {
                h.states[k].push(s.y[i]);
            }
        };
        record(&mut h, &state);
        for i in 1..=steps {
            state.step()?;
            if i % self.decimation == 0 {
                record(&mut h, &state);
            }
        }
        Ok(h)
    }

    /// The initial state under `load`, for stepping with [`TrapezoidalState::step`].
    ///
    /// # Errors
    /// - [`Error::InvalidParameter`]: Δt unset, ≤ 0 or non-finite; decimation 0; a NaN or
    ///   non-positive divergence bound or a bounded range past the states; an output state out
    ///   of range; an initial vector of the wrong length or with non-finite entries; a
    ///   steady-state load of the wrong length, with a negative or non-finite frequency or
    ///   (discrete) with ωΔt an odd multiple of π.
    /// - [`Error::Singular`]: the matrix `E − Δt/2 A`, or `s E − A` of the steady-state start.
    /// - [`Error::Numerical`]: non-finite matrix entries.
    pub fn start<L: Load>(&self, mut load: L) -> Result<TrapezoidalState<'_, L>> {
        let n = self.n_states();
        let dt = self.dt;
        crate::error::positive("trapezoidal rule: time step", dt)?;
        super::check_recording("trapezoidal rule", self.decimation, self.bound)?;
        let bounded = self.bounded.clone().unwrap_or(0..n);
        if bounded.end > n {
            return Err(Error::InvalidParameter {
                field: "trapezoidal rule: bounded states (end)".into(),
                value: bounded.end as f64,
                reason: "must not exceed the number of states",
            });
        }
        if let Some(&d) = self.output.iter().flatten().find(|&&d| d >= n) {
            return Err(Error::InvalidParameter {
                field: "trapezoidal rule: output state".into(),
                value: d as f64,
                reason: "is out of range (must be < the number of states)",
            });
        }
        let mut lhs = linear_combination(n, &[(1.0, &self.e), (-0.5 * dt, &self.a)])?;
        let (row_scale, col_scale) = ruiz_equilibrate(&mut lhs);
        let mut rhs = linear_combination(n, &[(1.0, &self.e), (0.5 * dt, &self.a)])?;
        scale_rows(&mut rhs, &row_scale);
        let lu = Factorization::new(
            &lhs,
            "trapezoidal matrix E − Δt/2 A",
            "the pencil (E, A) is singular: some state has neither dynamics nor a constraint",
        )?;
        let workspace = lu.workspace("trapezoidal rule workspace")?;
        let y = match &self.start {
            Start::State(y) if y.is_empty() => vec![0.0; n],
            Start::State(y) => {
                check_vector("trapezoidal rule: initial state", y, n)?;
                y.clone()
            }
            Start::SteadyState { load, discrete } => {
                crate::error::non_negative("trapezoidal steady-state frequency", load.omega)?;
                let s = if *discrete {
                    let half = 0.5 * load.omega * dt;
                    if half.cos().abs() < 1e-12 {
                        return Err(Error::InvalidParameter {
                            field: "trapezoidal steady-state frequency".into(),
                            value: load.omega,
                            reason: "ω Δt must not be an odd multiple of π",
                        });
                    }
                    2.0 / dt * half.tan()
                } else {
                    load.omega
                };
                let a = (Complex64::new(-1.0, 0.0), &self.a);
                let e = (Complex64::new(0.0, s), &self.e);
                harmonic_solve(&[a, e], load, "trapezoidal steady state s E − A")?.0
            }
        };
        let mut f = vec![0.0; n];
        load.load(0.0, &mut f);
        Ok(TrapezoidalState {
            trapezoidal: self,
            lu,
            rhs,
            workspace,
            load,
            bounded,
            row_scale,
            col_scale,
            y,
            f,
            f_next: vec![0.0; n],
            r: vec![0.0; n],
            step: 0,
        })
    }
}

/// A running trapezoidal integration: the state at the current step and its workspace.
pub struct TrapezoidalState<'a, L> {
    trapezoidal: &'a Trapezoidal,
    lu: Factorization,
    rhs: GlobalMatrix,
    workspace: Workspace,
    load: L,
    bounded: Range<usize>,
    /// Row scale `R` of the equilibrated `R (E − Δt/2 A) S`.
    row_scale: Vec<f64>,
    /// Column scale `S`.
    col_scale: Vec<f64>,
    y: Vec<f64>,
    f: Vec<f64>,
    f_next: Vec<f64>,
    r: Vec<f64>,
    step: usize,
}

impl<L> std::fmt::Debug for TrapezoidalState<'_, L> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TrapezoidalState")
            .field("step", &self.step)
            .field("y", &self.y)
            .finish_non_exhaustive()
    }
}

impl<L: Load> TrapezoidalState<'_, L> {
    /// Advances one step. Does not allocate.
    ///
    /// # Errors
    /// [`Error::Diverged`] if a bounded state exceeds the bound or any state is non-finite:
    /// the time and step reached and the first offending state (its index as `dof`) and
    /// value. The state is then left at that step.
    pub fn step(&mut self) -> Result<()> {
        let dt = self.trapezoidal.dt;
        let step = self.step + 1;
        let t = step as f64 * dt;
        self.f_next.fill(0.0);
        self.load.load(t, &mut self.f_next);
        for ((r, s), (f0, f1)) in self
            .r
            .iter_mut()
            .zip(&self.row_scale)
            .zip(self.f.iter().zip(&self.f_next))
        {
            *r = 0.5 * dt * s * (f0 + f1);
        }
        let rhs = &self.rhs;
        for (j, &yj) in self.y.iter().enumerate() {
            for (&i, &v) in rhs.row_idx_of_col_raw(j).iter().zip(rhs.val_of_col(j)) {
                self.r[i] += v * yj;
            }
        }
        self.lu.solve_in_place(&mut self.r, &mut self.workspace);
        for (r, s) in self.r.iter_mut().zip(&self.col_scale) {
            *r *= s;
        }
        std::mem::swap(&mut self.y, &mut self.r);
        std::mem::swap(&mut self.f, &mut self.f_next);
        self.step = step;
        let bound = self.trapezoidal.bound;
        let bad = |(i, y): (usize, &f64)| {
            (!y.is_finite() || (self.bounded.contains(&i) && y.abs() > bound)).then_some((i, *y))
        };
        match self.y.iter().enumerate().find_map(bad) {
            Some((dof, value)) => Err(Error::Diverged {
                time: t,
                step,
                dof,
                value,
            }),
            None => Ok(()),
        }
    }

    /// Steps done.
    pub fn step_count(&self) -> usize {
        self.step
    }

    /// Current time `step_count · Δt` \[s\].
    pub fn time(&self) -> f64 {
        self.step as f64 * self.trapezoidal.dt
    }

    /// Current state.
    pub fn state(&self) -> &[f64] {
        &self.y
    }

    /// The load, e.g. to change a held input between steps; call
    /// [`TrapezoidalState::refresh_load`] after a change.
    pub fn load_mut(&mut self) -> &mut L {
        &mut self.load
    }

    /// Evaluates the load again at the current time, after a change of its own state (a
    /// sample-and-hold input that switches at this step): the next step then uses the new
    /// value at both of its ends. Does not allocate.
    pub fn refresh_load(&mut self) {
        self.f.fill(0.0);
        let t = self.time();
        self.load.load(t, &mut self.f);
    }
}
