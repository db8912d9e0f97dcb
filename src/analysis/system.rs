//! The free lateral system of a rotor, prepared once for repeated modal and response solves.
//!
//! Eq. 17 restricted to the free lateral DOFs `[x, y, θx, θy]` (axial motion is decoupled):
//!
//! ```text
//! M q̈ + (C + C_s(ω) − Ω G) q̇ + (K + K_s(ω)) q = Q
//! ```
//!
//! with structural `M`, `K`, `G`, an optional extra damping `C` (e.g. Rayleigh), and the support
//! matrices `K_s`, `C_s` evaluated at the frequency each support is given. The structural
//! products `M⁻¹K`, `M⁻¹G`, `M⁻¹C` are formed once; supports touch few DOFs, so their
//! contribution is added column by column at each evaluation.

use crate::error::{Error, Result};
use crate::model::{Dof, DofSelection, GlobalMatrix, Rotor, SupportAt};
use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, Side};

/// How one support enters an evaluation of the system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum SupportEvaluation {
    /// Coefficients K(ω), C(ω) at this frequency \[rad/s\].
    At(f64),
    /// Exact internal dynamics coupled as extra states (requires [`crate::Support::dynamics`]).
    Dynamic,
}

/// The dense free lateral system with the structural products precomputed.
#[derive(Debug)]
pub(crate) struct LateralSystem {
    pub free: DofSelection,
    /// M⁻¹.
    pub minv: Mat<f64>,
    /// M⁻¹ K (structural).
    pub minv_k: Mat<f64>,
    /// M⁻¹ G.
    pub minv_g: Mat<f64>,
    /// M⁻¹ C (extra damping; zero without).
    pub minv_c: Mat<f64>,
}

/// The support part of one evaluation: stiffness and damping entries on the free DOFs, and the
/// dynamic supports' extra states.
#[derive(Debug, Default)]
pub(crate) struct SupportTerms {
    /// `(row, col, value)` of K_s on free DOFs.
    pub stiffness: Vec<(usize, usize, f64)>,
    /// `(row, col, value)` of C_s on free DOFs.
    pub damping: Vec<(usize, usize, f64)>,
    /// Exact dynamics blocks, one per dynamic support axis.
    pub dynamics: Vec<DynamicAxis>,
}

/// One support axis with internal states, in free-DOF indices.
#[derive(Debug)]
pub(crate) struct DynamicAxis {
    /// Free index of the actuator DOF, if not constrained.
    pub actuator: Option<usize>,
    /// Free index of the sensor DOF, if not constrained.
    pub sensor: Option<usize>,
    pub dynamics: crate::support::AxisDynamics,
}

impl DynamicAxis {
    /// Number of internal states.
    pub fn n_states(&self) -> usize {
        self.dynamics.a.nrows()
    }
}

impl SupportTerms {
    /// Total number of internal support states.
    pub fn n_states(&self) -> usize {
        self.dynamics.iter().map(DynamicAxis::n_states).sum()
    }
}

impl LateralSystem {
    /// Prepares the system; `damping` is an optional extra global damping matrix.
    pub fn new(rotor: &Rotor, damping: Option<&GlobalMatrix>) -> Result<Self> {
        let free = rotor.free_lateral_dofs();
        if free.is_empty() {
            return Err(Error::Numerical {
                what: "lateral system",
                reason: "every lateral DOF is constrained".into(),
            });
        }
        let dense =
            |a: &GlobalMatrix| -> Result<Mat<f64>> { Ok(free.restrict_matrix(a)?.to_dense()) };
        let m = dense(&rotor.mass_matrix()?)?;
        let llt = m.llt(Side::Lower).map_err(|_| Error::Numerical {
            what: "mass matrix",
            reason: "not positive definite on the free lateral DOFs".into(),
        })?;
        let minv = llt.inverse();
        let minv_k = &minv * dense(&rotor.stiffness_matrix()?)?;
        let minv_g = &minv * dense(&rotor.gyroscopic_matrix()?)?;
        let minv_c = match damping {
            Some(c) => {
                rotor.check_global_matrix("damping matrix", c)?;
                &minv * dense(c)?
            }
            None => Mat::zeros(free.len(), free.len()),
        };
        Ok(Self {
            free,
            minv,
            minv_k,
            minv_g,
            minv_c,
        })
    }

    /// Number of free lateral DOFs.
    pub fn n(&self) -> usize {
        self.free.len()
    }

    /// The first-order state matrix of Eq. 17 at spin `speed` with the given support terms,
    /// states `[q, q̇, z]`:
    ///
    /// ```text
    /// ⎡ 0                I               0        ⎤
    /// ⎢ −M⁻¹(K + K_s)   −M⁻¹(C + C_s − ΩG)   M⁻¹ L_a C_z ⎥
    /// ⎣ B_z L_sᵀ         0               A_z      ⎦
    /// ```
    ///
    /// For the eigensolver, [`LateralSystem::scaled_state_matrix`] is better conditioned.
    pub fn state_matrix(&self, speed: f64, terms: &SupportTerms) -> Mat<f64> {
        let n = self.n();
        let dim = 2 * n + terms.n_states();
        let mut a = Mat::<f64>::zeros(dim, dim);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
        }
        for j in 0..n {
            for i in 0..n {
                a[(n + i, j)] = -self.minv_k[(i, j)];
                a[(n + i, n + j)] = -self.minv_c[(i, j)] + speed * self.minv_g[(i, j)];
            }
        }
        for &(r, c, v) in &terms.stiffness {
            for i in 0..n {
                a[(n + i, c)] -= self.minv[(i, r)] * v;
            }
        }
        for &(r, c, v) in &terms.damping {
            for i in 0..n {
                a[(n + i, n + c)] -= self.minv[(i, r)] * v;
            }
        }
        let mut offset = 2 * n;
        for axis in &terms.dynamics {
            let d = &axis.dynamics;
            let ns = axis.n_states();
            for i in 0..ns {
                for j in 0..ns {
                    a[(offset + i, offset + j)] = d.a[(i, j)];
                }
                if let Some(s) = axis.sensor {
                    a[(offset + i, s)] += d.b[i];
                }
            }
            if let Some(act) = axis.actuator {
                for j in 0..ns {
                    for i in 0..n {
                        a[(n + i, offset + j)] += self.minv[(i, act)] * d.c[j];
                    }
                }
            }
            offset += ns;
        }
        a
    }

    /// The state matrix in scaled states `[W q, q̇, S z]`, returned with the scale `d` of each
    /// state (an eigenvector `y` of the scaled matrix is `x = d ∘ y` in `[q, q̇, z]`).
    ///
    /// `W = diag(w_i)`, `w_i = √|(M⁻¹K)_ii|` (a frequency per DOF), turns the undamped block
    /// `[0, I; −M⁻¹K, 0]` into `[0, W; −M⁻¹K W⁻¹, 0]`, whose entries are frequencies rather
    /// than their squares: the eigenvalues of a fine mesh keep their accuracy. The support
    /// states `z` are then balanced (Parlett–Reinsch) against the rest.
    pub fn scaled_state_matrix(&self, speed: f64, terms: &SupportTerms) -> (Mat<f64>, Vec<f64>) {
        let n = self.n();
        let mut a = self.state_matrix(speed, terms);
        let dim = a.nrows();
        let w: Vec<f64> = (0..n)
            .map(|i| {
                let v = (-a[(n + i, i)]).abs().sqrt();
                if v.is_finite() && v > 0.0 { v } else { 1.0 }
            })
            .collect();
        // D⁻¹ A D with D = diag(1/w, 1, 1): row i of the q block times w_i, column j over w_j.
        for j in 0..dim {
            for (i, wi) in w.iter().enumerate() {
                a[(i, j)] *= wi;
            }
        }
        for (j, wj) in w.iter().enumerate() {
            for i in 0..dim {
                a[(i, j)] /= wj;
            }
        }
        let balanced = crate::linalg::balance(&mut a, 2 * n);
        let mut d = balanced;
        for (di, wi) in d.iter_mut().zip(&w) {
            *di /= wi;
        }
        (a, d)
    }
}

/// Evaluates every support of `rotor` with `how(support)`, on the DOFs of `free`.
pub(crate) fn support_terms(
    rotor: &Rotor,
    free: &DofSelection,
    how: impl Fn(&SupportAt) -> SupportEvaluation,
) -> Result<SupportTerms> {
    let mut terms = SupportTerms::default();
    let on_free =
        |(r, c, v): (usize, usize, f64)| Some((free.local_index(r)?, free.local_index(c)?, v));
    for s in rotor.supports() {
        match how(s) {
            SupportEvaluation::At(omega) => {
                let coef = s.support.coefficients(omega)?;
                if !coef.is_finite() {
                    return Err(Error::Numerical {
                        what: "support coefficients",
                        reason: format!("not finite at node {} for ω = {omega}", s.node),
                    });
                }
                let k = s.stiffness_entries(&coef.stiffness, [false; 2]);
                terms.stiffness.extend(k.into_iter().filter_map(on_free));
                let c = s.damping_entries(&coef.damping);
                terms.damping.extend(c.into_iter().filter_map(on_free));
            }
            SupportEvaluation::Dynamic => {
                let axes = s.support.dynamics().ok_or(Error::Numerical {
                    what: "exact support model",
                    reason: format!("the support at node {} has no internal dynamics", s.node),
                })?;
                let k = s.stiffness_entries(&s.support.actuator_stiffness(), [true; 2]);
                terms.stiffness.extend(k.into_iter().filter_map(on_free));
                for (dof, dynamics) in [Dof::X, Dof::Y].into_iter().zip(axes) {
                    dynamics.validate()?;
                    let actuator = free.local_index(dof.global(s.node));
                    let sensor = free.local_index(dof.global(s.sensor_node));
                    if let (Some(a), Some(se)) = (actuator, sensor) {
                        // f = C z + D u_s + D_v u̇_s: the feedthroughs are a (negative)
                        // stiffness and damping.
                        terms.stiffness.push((a, se, -dynamics.d));
                        terms.damping.push((a, se, -dynamics.d_velocity));
                    }
                    terms.dynamics.push(DynamicAxis {
                        actuator,
                        sensor,
                        dynamics,
                    });
                }
            }
        }
    }
    Ok(terms)
}
