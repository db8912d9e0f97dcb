//! Static deflection under gravity and nodal loads: `K q = Q_weight + Q_user`.
//!
//! The stiffness is the structural K_all plus each support's static behaviour
//! ([`Support::static_behaviour`](crate::Support::static_behaviour)): a static stiffness, or,
//! for a feedback loop with integral action, a held zero displacement at its sensor (errata
//! E13). A held axis adds the support force λ as an unknown and the sensor condition as an
//! equation (a bordered system), which also covers non-collocated sensors:
//!
//! ```text
//! [ K    −B ] [ q ]   [ Q ]
//! [ Sᵀ    0 ] [ λ ] = [ 0 ]
//! ```
//!
//! with `B` selecting the actuator DOFs and `Sᵀ` the sensor DOFs; `K` keeps the held support's
//! actuator stiffness K_a ([`Support::actuator_stiffness`](crate::Support::actuator_stiffness)),
//! so its force on the rotor is `−K_a u_a + λ`. Constrained DOFs are removed;
//! their reactions are recovered from the full residual. Lateral DOFs are always solved; the
//! axial DOFs are solved too when an axial load or an axial constraint is present.

use crate::error::{Error, Result, finite};
use crate::linalg::SparseLu;
use crate::model::{DOF_PER_NODE, Dof, GlobalMatrix, Rotor};
use crate::support::StaticBehaviour;
use faer::sparse::Triplet;

/// How supports carry static loads.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum StaticSupportModel {
    /// Each support's own static behaviour: a magnetic bearing with integral action holds its
    /// sensor at zero and carries the load in its coil current (errata E13). The default.
    #[default]
    Consistent,
    /// Every support as the stiffness K(ω) frozen at `frequency` \[rad/s\]: the paper's
    /// treatment, which lets an integral-action bearing sag under static load.
    FrozenAt {
        /// Frequency at which the coefficients are evaluated \[rad/s\].
        frequency: f64,
    },
}

/// A static load at one node: forces \[N\] and moments \[N·m\] in the DOF order `[x, y, z, θx, θy]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodalLoad {
    /// Node index.
    pub node: usize,
    /// `[F_x, F_y, F_z, M_x, M_y]`.
    pub load: [f64; 5],
}

/// A reaction at a constrained DOF: the force or moment the constraint exerts on the rotor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstraintReaction {
    /// Node index.
    pub node: usize,
    /// Constrained DOF.
    pub dof: Dof,
    /// Reaction \[N\] or \[N·m\].
    pub value: f64,
}

/// Result of a static analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticSolution {
    /// Displacements and rotations per node, `[x, y, z, θx, θy]` \[m, rad\].
    pub displacements: Vec<[f64; 5]>,
    /// Force each support exerts on the rotor, `[F_x, F_y]` \[N\], in the order of
    /// [`Rotor::supports`].
    pub support_forces: Vec<[f64; 2]>,
    /// Reactions at constrained DOFs.
    pub constraint_reactions: Vec<ConstraintReaction>,
    /// The applied load vector (gravity and nodal loads), global numbering.
    pub load: Vec<f64>,
    /// Estimated condition number of the (equilibrated) system solved.
    pub condition: f64,
}

/// Static analysis of a rotor.
///
/// ```
/// # use rotordyn::*;
/// let steel = Material::paper_steel();
/// let rotor = RotorBuilder::new()
///     .shaft(ShaftSegment::solid(1.0, 0.05, &steel).with_elements(8))
///     .pinned(0)
///     .pinned(8)
///     .build()?;
/// let sol = Statics::new(&rotor).solve()?;
/// assert!(sol.displacements[4][1] < 0.0); // sags along −y
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Statics<'a> {
    rotor: &'a Rotor,
    loads: Vec<NodalLoad>,
    vectors: Vec<Vec<f64>>,
    support_model: StaticSupportModel,
    gravity: bool,
}

impl<'a> Statics<'a> {
    /// Gravity on, no extra loads, [`StaticSupportModel::Consistent`].
    pub fn new(rotor: &'a Rotor) -> Self {
        Self {
            rotor,
            loads: Vec::new(),
            vectors: Vec::new(),
            support_model: StaticSupportModel::Consistent,
            gravity: true,
        }
    }

    /// Adds a nodal load.
    pub fn load(mut self, load: NodalLoad) -> Self {
        self.loads.push(load);
        self
    }

    /// Adds a load vector in global numbering, e.g. a thermal load
    /// ([`ThermalLoad::vector`](crate::ThermalLoad::vector)).
    pub fn load_vector_term(mut self, f: Vec<f64>) -> Self {
        self.vectors.push(f);
        self
    }

    /// Includes (default) or omits the model's gravity.
    pub fn gravity(mut self, on: bool) -> Self {
        self.gravity = on;
        self
    }

    /// How supports carry the static load.
    pub fn support_model(mut self, model: StaticSupportModel) -> Self {
        self.support_model = model;
        self
    }

    /// The load vector Q_weight + Q_user, global numbering.
    ///
    /// # Errors
    /// [`Error::NodeOutOfRange`] or [`Error::InvalidParameter`] for a bad nodal load, a load
    /// vector of the wrong length or with a non-finite entry; [`Error::Numerical`] if the sum
    /// overflows.
    pub fn load_vector(&self) -> Result<Vec<f64>> {
        let rotor = self.rotor;
        let mut f = if self.gravity {
            rotor.gravity_load()
        } else {
            vec![0.0; rotor.n_dofs()]
        };
        for (i, l) in self.loads.iter().enumerate() {
            if l.node >= rotor.n_nodes() {
                return Err(Error::NodeOutOfRange {
                    what: format!("static load {i}"),
                    node: l.node,
                    n_nodes: rotor.n_nodes(),
                });
            }
            for (d, v) in l.load.iter().enumerate() {
                f[DOF_PER_NODE * l.node + d] += finite(format!("static load {i}[{d}]"), *v)?;
            }
        }
        for (k, v) in self.vectors.iter().enumerate() {
            if v.len() != f.len() {
                return Err(Error::InvalidParameter {
                    field: format!("static load vector {k}: length"),
                    value: v.len() as f64,
                    reason: "must equal the number of DOFs",
                });
            }
            for (i, (fi, vi)) in f.iter_mut().zip(v).enumerate() {
                *fi += finite(format!("static load vector {k}[{i}]"), *vi)?;
            }
        }
        crate::error::finite_results("static load vector", f.iter().copied())?;
        Ok(f)
    }

    /// Solves for the static deflection.
    ///
    /// # Errors
    /// [`Error::Singular`] if supports and constraints do not restrain the rotor; errors of
    /// the loads ([`Statics::load_vector`]) or of the supports' coefficients;
    /// [`Error::Numerical`] if a displacement, support force or reaction is not finite (a
    /// model far too soft for its loads).
    pub fn solve(&self) -> Result<StaticSolution> {
        let rotor = self.rotor;
        let n = rotor.n_dofs();
        let f = self.load_vector()?;

        let axial = rotor.constraints().iter().any(|c| c.1 == Dof::Z)
            || (0..rotor.n_nodes()).any(|node| f[Dof::Z.global(node)] != 0.0);
        let free = if axial {
            rotor.free_dofs()
        } else {
            rotor.free_lateral_dofs()
        };

        // K_all plus the static stiffness of the supports; held axes become multipliers.
        let behaviours = rotor
            .supports()
            .iter()
            .map(|s| match self.support_model {
                StaticSupportModel::Consistent => s.support.static_behaviour(),
                StaticSupportModel::FrozenAt { frequency } => Ok(StaticBehaviour::stiffness(
                    s.support.coefficients(frequency)?.stiffness,
                )),
            })
            .collect::<Result<Vec<_>>>()?;
        let mut triplets = Vec::new();
        push_triplets(&rotor.stiffness_matrix()?, &mut triplets);
        // Each support's stiffness entries; a held axis keeps only its actuator stiffness and
        // becomes a multiplier: (support, axis, actuator dof, sensor dof).
        let mut entries = Vec::with_capacity(behaviours.len());
        let mut held = Vec::new();
        for (s, (at, b)) in rotor.supports().iter().zip(&behaviours).enumerate() {
            let e = at.stiffness_entries(&b.stiffness, b.holds_position);
            for &(row, col, k) in &e {
                let k = finite(format!("support {s} static stiffness"), k)?;
                triplets.push(Triplet::new(row, col, k));
            }
            entries.push(e);
            for (axis, dof) in [Dof::X, Dof::Y].into_iter().enumerate() {
                if b.holds_position[axis] {
                    held.push((s, axis, dof.global(at.node), dof.global(at.sensor_node)));
                }
            }
        }
        let k_total = crate::linalg::from_triplets(n, &triplets)?;

        // The reduced, bordered system on the free DOFs and the multipliers.
        let nf = free.len();
        let mut reduced = Vec::new();
        push_triplets(&free.restrict_matrix(&k_total)?, &mut reduced);
        let diag_mean = mean_abs_diagonal(&k_total).max(f64::MIN_POSITIVE);
        for (m, &(_, _, act, sen)) in held.iter().enumerate() {
            // Coupling scaled by a typical stiffness so the system stays well balanced:
            // unknown μ = λ / c.
            if let Some(i) = free.local_index(act) {
                reduced.push(Triplet::new(i, nf + m, -diag_mean));
            }
            if let Some(j) = free.local_index(sen) {
                reduced.push(Triplet::new(nf + m, j, diag_mean));
            }
        }
        let system = crate::linalg::from_triplets(nf + held.len(), &reduced)?;
        let lu = SparseLu::new(
            &system,
            "static stiffness matrix",
            "check that supports and constraints restrain both lateral translations and both \
             tilts (and axial motion if there are axial loads)",
        )?;
        let mut x = free.restrict_vector(&f);
        x.resize(nf + held.len(), 0.0);
        lu.solve_in_place(&mut x);

        let q = free.expand_vector(&x[..nf], n);
        let mut support_forces = vec![[0.0; 2]; rotor.supports().len()];
        for ((at, e), force) in rotor
            .supports()
            .iter()
            .zip(&entries)
            .zip(&mut support_forces)
        {
            for &(row, col, k) in e {
                let axis = usize::from(row == Dof::Y.global(at.node));
                force[axis] -= k * q[col];
            }
        }
        for (m, &(s, axis, _, _)) in held.iter().enumerate() {
            support_forces[s][axis] += diag_mean * x[nf + m];
        }
        let kq = mat_vec(&k_total, &q);
        let constraint_reactions: Vec<ConstraintReaction> = rotor
            .constraints()
            .iter()
            .map(|&(node, dof)| {
                let i = dof.global(node);
                ConstraintReaction {
                    node,
                    dof,
                    value: kq[i] - f[i],
                }
            })
            .collect();
        let reactions = constraint_reactions.iter().map(|r| r.value);
        crate::error::finite_results(
            "static analysis",
            q.iter()
                .copied()
                .chain(support_forces.iter().flatten().copied())
                .chain(reactions),
        )?;
        Ok(StaticSolution {
            displacements: nodal(&q),
            support_forces,
            constraint_reactions,
            load: f,
            condition: lu.condition(),
        })
    }
}

fn push_triplets(a: &GlobalMatrix, out: &mut Vec<Triplet<usize, usize, f64>>) {
    for j in 0..a.ncols() {
        for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
            out.push(Triplet::new(i, j, v));
        }
    }
}

fn mean_abs_diagonal(a: &GlobalMatrix) -> f64 {
    let mut sum = 0.0;
    let mut count = 0usize;
    for j in 0..a.ncols() {
        for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
            if i == j && v != 0.0 {
                sum += v.abs();
                count += 1;
            }
        }
    }
    if count == 0 { 0.0 } else { sum / count as f64 }
}

/// `A x` for a sparse column-major `A`.
pub(crate) fn mat_vec(a: &GlobalMatrix, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    for (j, &xj) in x.iter().enumerate().take(a.ncols()) {
        for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
            y[i] += v * xj;
        }
    }
    y
}

/// Splits a global vector into per-node `[x, y, z, θx, θy]`.
fn nodal(q: &[f64]) -> Vec<[f64; 5]> {
    q.chunks_exact(DOF_PER_NODE)
        .map(|c| [c[0], c[1], c[2], c[3], c[4]])
        .collect()
}
