//! Assembly of the global matrices and load vectors of Eq. 17 from the element matrices.
//!
//! All global matrices are square of order `5 × n_nodes` in the numbering of
//! [`dof`](crate::model::dof), stored sparse (`faer::sparse::SparseColMat`); call
//! `.to_dense()` on them for small models. Constraints are not applied here: analyses restrict
//! the matrices to the free DOFs with [`DofSelection`](crate::DofSelection).

use super::dof::{DOF_PER_NODE, Dof, sparse_from_triplets};
use super::rotor::Rotor;
use crate::element::ElementMatrix;
use crate::error::{Error, Result};
use faer::sparse::{SparseColMat, Triplet};
use nalgebra::SMatrix;

/// Global sparse matrix type of rotordyn.
pub type GlobalMatrix = SparseColMat<usize, f64>;

/// Collects triplets of a global matrix.
struct Assembler {
    n: usize,
    triplets: Vec<Triplet<usize, usize, f64>>,
}

impl Assembler {
    fn new(n: usize, capacity: usize) -> Self {
        Self {
            n,
            triplets: Vec::with_capacity(capacity),
        }
    }

    /// Adds a dense block whose rows and columns start at global DOF `first`.
    fn add_block<const N: usize>(&mut self, first: usize, block: &SMatrix<f64, N, N>) {
        for j in 0..N {
            for i in 0..N {
                let v = block[(i, j)];
                if v != 0.0 {
                    self.triplets.push(Triplet::new(first + i, first + j, v));
                }
            }
        }
    }

    fn add(&mut self, row: usize, col: usize, value: f64) {
        if value != 0.0 {
            self.triplets.push(Triplet::new(row, col, value));
        }
    }

    fn finish(self) -> Result<GlobalMatrix> {
        sparse_from_triplets(self.n, &self.triplets)
    }
}

impl Rotor {
    fn assemble_elements(
        &self,
        element: impl Fn(&crate::ShaftElement) -> ElementMatrix,
    ) -> Assembler {
        let mut a = Assembler::new(
            self.n_dofs(),
            40 * self.elements.len() + 10 * self.disks.len(),
        );
        for (e, el) in self.elements.iter().enumerate() {
            a.add_block(DOF_PER_NODE * e, &element(el));
        }
        a
    }

    /// Global mass matrix: shaft elements M_all (Eq. 3), disks M_disk (Eq. 9) and point masses.
    ///
    /// # Errors
    /// [`Error::Numerical`] only if the sparse matrix cannot be allocated.
    pub fn mass_matrix(&self) -> Result<GlobalMatrix> {
        let mut a = self.assemble_elements(crate::ShaftElement::mass_matrix);
        for d in &self.disks {
            a.add_block(DOF_PER_NODE * d.node, &d.item.mass_matrix());
        }
        for p in &self.point_masses {
            a.add_block(DOF_PER_NODE * p.node, &p.item.mass_matrix());
        }
        a.finish()
    }

    /// Global structural stiffness K_all (Eq. 7), without supports or constraints.
    ///
    /// # Errors
    /// [`Error::Numerical`] only if the sparse matrix cannot be allocated.
    pub fn stiffness_matrix(&self) -> Result<GlobalMatrix> {
        self.assemble_elements(crate::ShaftElement::stiffness_matrix)
            .finish()
    }

    /// Global gyroscopic matrix G_all + G_disk (Eqs. 6, 9 with errata E3), entering Eq. 17 as
    /// `−Ω G q̇`. Skew-symmetric.
    ///
    /// # Errors
    /// [`Error::Numerical`] only if the sparse matrix cannot be allocated.
    pub fn gyroscopic_matrix(&self) -> Result<GlobalMatrix> {
        let mut a = self.assemble_elements(crate::ShaftElement::gyroscopic_matrix);
        for d in &self.disks {
            a.add_block(DOF_PER_NODE * d.node, &d.item.gyroscopic_matrix());
        }
        a.finish()
    }

    /// Support stiffness and damping matrices at motion frequency `omega` \[rad/s\] (the
    /// generalization of Eq. 12): rows x, y of the actuator node; the actuator stiffness K_a
    /// ([`Support::actuator_stiffness`](crate::Support::actuator_stiffness)) in the actuator's
    /// columns, K(ω) − K_a and C(ω) in the sensor's. Collocated, this is K(ω) and C(ω) at the
    /// node, as Eq. 12.
    ///
    /// # Errors
    /// Whatever a support returns for `omega`, or a support with non-finite coefficients.
    pub fn support_matrices(&self, omega: f64) -> Result<(GlobalMatrix, GlobalMatrix)> {
        let n = self.n_dofs();
        let mut k = Assembler::new(n, 4 * self.supports.len());
        let mut c = Assembler::new(n, 4 * self.supports.len());
        for s in &self.supports {
            let coef = s.support.coefficients(omega)?;
            if !coef.is_finite() {
                return Err(Error::Numerical {
                    what: "support coefficients",
                    reason: format!(
                        "non-finite coefficients at node {} for omega = {omega}",
                        s.node
                    ),
                });
            }
            for (row, col, v) in s.stiffness_entries(&coef.stiffness, [false; 2]) {
                k.add(row, col, v);
            }
            for (row, col, v) in s.damping_entries(&coef.damping) {
                c.add(row, col, v);
            }
        }
        Ok((k.finish()?, c.finish()?))
    }

    /// Global gravity load Q_weight \[N, N·m\]: shaft self-weight (Eq. 8 corrected per errata
    /// E2) plus the weight of disks and point masses, for the model's gravity vector.
    pub fn gravity_load(&self) -> Vec<f64> {
        let g = self.gravity;
        let mut f = vec![0.0; self.n_dofs()];
        for (e, el) in self.elements.iter().enumerate() {
            let fe = el.self_weight_vector(g);
            for (i, v) in fe.iter().enumerate() {
                f[DOF_PER_NODE * e + i] += v;
            }
        }
        let lumped = self
            .disks
            .iter()
            .map(|d| (d.node, d.item.mass))
            .chain(self.point_masses.iter().map(|p| (p.node, p.item.mass)));
        for (node, m) in lumped {
            for (dof, gi) in [Dof::X, Dof::Y, Dof::Z].into_iter().zip(g) {
                f[dof.global(node)] += m * gi;
            }
        }
        f
    }
}
