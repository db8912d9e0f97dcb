//! Assembly of the global matrices and load vectors of Eq. 17 from the element matrices.
//!
//! All global matrices are square of order `5 × n_nodes` in the numbering of
//! [`dof`](crate::model::dof), stored sparse (`faer::sparse::SparseColMat`); call
//! `.to_dense()` on them for small models. Constraints are not applied here: analyses restrict
//! the matrices to the free DOFs with [`DofSelection`](crate::DofSelection).

use super::dof::DofSelection;
use super::dof::{DOF_PER_NODE, Dof};
use super::rotor::Rotor;
use crate::element::ElementMatrix;
use crate::error::{Error, Result};
use crate::linalg::{GlobalMatrix, Triplet, from_triplets, linear_combination};
use nalgebra::SMatrix;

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
        from_triplets(self.n, &self.triplets)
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

    /// The second-order system of Eq. 17 on the free lateral DOFs with every support frozen at
    /// its coefficients at the spin speed Ω \[rad/s\] (the paper's treatment, errata E6):
    ///
    /// ```text
    /// M q̈ + (C_s(Ω) − Ω G) q̇ + (K + K_s(Ω)) q = f(t)
    /// ```
    ///
    /// ready for [`Newmark`](crate::Newmark) or any other solver, in the crate's
    /// [`GlobalMatrix`] (combine them with [`linear_combination`](crate::linalg::linear_combination)).
    ///
    /// ```
    /// # use rotordyn::*;
    /// let steel = Material::paper_steel();
    /// let rotor = RotorBuilder::new()
    ///     .shaft(ShaftSegment::solid(0.6, 0.04, &steel).with_elements(6))
    ///     .support(0, LinearBearing::isotropic(1e7, 500.0)?)
    ///     .support(6, LinearBearing::isotropic(1e7, 500.0)?)
    ///     .build()?;
    /// let s = rotor.frozen_system(300.0)?;
    /// assert_eq!(s.m.nrows(), 28); // 7 nodes × [x, y, θx, θy]
    /// let r = Newmark::new(&s.m, &s.c, &s.k)?
    ///     .time_step(1e-5)
    ///     .initial(vec![1e-6; 28], vec![0.0; 28])
    ///     .run(100, |_t: f64, _f: &mut [f64]| {})?;
    /// assert!(r.displacements[0][100].abs() < 1e-5);
    /// # Ok::<(), rotordyn::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`Rotor::support_matrices`]; [`Error::InvalidParameter`] for a speed outside
    /// [`limits::SPEED`](crate::limits::SPEED).
    pub fn frozen_system(&self, speed: f64) -> Result<FrozenSystem> {
        let speed = crate::limits::SPEED.check_magnitude("frozen system: speed", speed)?;
        let n = self.n_dofs();
        let (ks, cs) = self.support_matrices(speed.abs())?;
        let g = self.gyroscopic_matrix()?;
        let dofs = self.free_lateral_dofs();
        let k = linear_combination(n, &[(1.0, &self.stiffness_matrix()?), (1.0, &ks)])?;
        let c = linear_combination(n, &[(1.0, &cs), (-speed, &g)])?;
        Ok(FrozenSystem {
            speed,
            m: dofs.restrict_matrix(&self.mass_matrix()?)?,
            c: dofs.restrict_matrix(&c)?,
            k: dofs.restrict_matrix(&k)?,
            g: dofs.restrict_matrix(&g)?,
            dofs,
        })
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

/// The frozen second-order system of [`Rotor::frozen_system`], on the free lateral DOFs.
#[derive(Debug, Clone)]
pub struct FrozenSystem {
    /// The spin speed Ω \[rad/s\] at which the supports are evaluated.
    pub speed: f64,
    /// The DOFs of the system (the rotor's free lateral DOFs, in global order): maps its
    /// vectors to and from global numbering.
    pub dofs: DofSelection,
    /// Mass matrix M.
    pub m: GlobalMatrix,
    /// The whole velocity matrix `C_s(Ω) − Ω G`: support damping and gyroscopic coupling.
    pub c: GlobalMatrix,
    /// Stiffness `K + K_s(Ω)`: shaft and supports.
    pub k: GlobalMatrix,
    /// The gyroscopic matrix G alone (skew-symmetric), for other speeds: `c + (Ω − Ω') G` is the
    /// velocity matrix at Ω' if the supports do not depend on the speed.
    pub g: GlobalMatrix,
}
