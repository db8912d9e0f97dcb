//! Time integration of linear second-order systems `M a + C v + K x = f(t)`, independent of
//! rotors: [`Newmark`] (the Newmark-β family, Newmark 1959; docs/theory.md §9).
//!
//! # Scheme
//!
//! With time step Δt, the state `(x_n, v_n, a_n)` at `t_n = n Δt` advances by the predictors
//!
//! ```text
//! x̃ = x_n + Δt v_n + Δt² (1/2 − β) a_n,      ṽ = v_n + Δt (1 − γ) a_n,
//! ```
//!
//! the equation of motion at `t_{n+1}` solved for the new acceleration,
//!
//! ```text
//! (M + γ Δt C + β Δt² K) a_{n+1} = f(t_{n+1}) − C ṽ − K x̃,
//! ```
//!
//! and the correctors `x_{n+1} = x̃ + β Δt² a_{n+1}`, `v_{n+1} = ṽ + γ Δt a_{n+1}`. This is
//! algebraically the classical displacement form with the effective stiffness
//! `K̂ = K + a1 C + a0 M` and the constants
//!
//! ```text
//! a0 = 1/(β Δt²),  a1 = γ/(β Δt),  a2 = 1/(β Δt),
//! a3 = 1/(2β) − 1,  a4 = γ/β − 1,   a5 = Δt (γ/(2β) − 1),
//! K̂ x_{n+1} = f_{n+1} + M (a0 x_n + a2 v_n + a3 a_n) + C (a1 x_n + a4 v_n + a5 a_n),
//! a_{n+1} = a0 (x_{n+1} − x_n) − a2 v_n − a3 a_n,
//! v_{n+1} = v_n + Δt ((1 − γ) a_n + γ a_{n+1}),
//! ```
//!
//! since `M + γΔt C + βΔt² K = βΔt² K̂`; the acceleration form used here avoids the
//! cancellation in `x_{n+1} − x_n`. The matrix is factored once (with a singularity check: a
//! banded LU when the matrices are banded, as rotor matrices in node order are, a sparse LU
//! otherwise); every step is one pass over `C` and `K` merged (`C ṽ + K x̃`), one triangular
//! solve pair and vector updates, in preallocated storage.
//!
//! # Accuracy and stability
//!
//! - γ = 1/2, β = 1/4 (average acceleration, trapezoidal rule; the default): unconditionally
//!   stable, second order, no numerical damping (the amplification matrix of an undamped
//!   oscillator has spectral radius exactly 1 and the discrete energy ½xᵀKx + ½vᵀMv is
//!   conserved), but period elongation `T_num/T = ωΔt / (2 arctan(ωΔt/2))`
//!   (≈ 1 + (ωΔt)²/12). Its steady state under `F cos ωt` is the exact response at the
//!   shifted frequency `ω_h = (2/Δt) tan(ωΔt/2)`.
//! - γ = 1/2, β = 1/6: linear acceleration, second order, stable for ωΔt < 2√3.
//! - γ > 1/2: numerical damping, first order only.
//! - Unconditional stability needs 2β ≥ γ ≥ 1/2.
//!
//! # State-dependent forces
//!
//! A [`Hook`] adds forces that depend on the state (nonlinear bearings, time-varying
//! coefficients moved to the right-hand side). It is *explicit*: in the step to `t_{n+1}` it is
//! evaluated at the predictors `(x̃, ṽ)`, not at the unknown new state, so the scheme stays
//! linear with one factorization; the coupling is then only first-order accurate and its
//! stability is conditional, governed by the stiffness the hook represents.

mod newmark;

pub use newmark::{HarmonicLoad, Hook, Load, Newmark, NewmarkState, NoHook, Response};
