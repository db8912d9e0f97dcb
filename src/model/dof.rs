//! The degree-of-freedom map: the one place that fixes the global DOF numbering.
//!
//! Every node has five DOFs in the order `[x, y, z, θx, θy]` (Eq. 1): lateral translations x
//! and y, axial translation z along the shaft axis, and right-handed rotations θx, θy about the
//! x and y axes. Global numbering is node-major: DOF `d` of node `n` is `5 n + d`.
//!
//! Axial motion (z) is decoupled from bending in this linear model, so most analyses work on the
//! *lateral* DOFs `[x, y, θx, θy]` of every node; [`DofSelection`] maps such a subset to and
//! from the global numbering.

use crate::error::Result;
use faer::sparse::{SparseColMat, Triplet};

/// Number of DOFs per node.
pub const DOF_PER_NODE: usize = 5;

/// One of the five DOFs of a node.
///
/// With the feature `serde` it is written as its [`name`](Dof::name) (`"x"`, …, `"theta_y"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Dof {
    /// Lateral translation x \[m\].
    X = 0,
    /// Lateral translation y \[m\] (gravity acts along −y by default).
    Y = 1,
    /// Axial translation z \[m\].
    Z = 2,
    /// Rotation about x \[rad\]; in bending θx = −dy/dz.
    ThetaX = 3,
    /// Rotation about y \[rad\]; in bending θy = +dx/dz.
    ThetaY = 4,
}

impl Dof {
    /// All five, in numbering order.
    pub const ALL: [Dof; 5] = [Dof::X, Dof::Y, Dof::Z, Dof::ThetaX, Dof::ThetaY];
    /// The four lateral (bending) DOFs.
    pub const LATERAL: [Dof; 4] = [Dof::X, Dof::Y, Dof::ThetaX, Dof::ThetaY];

    /// Offset within a node, `0..5`.
    pub fn offset(self) -> usize {
        self as usize
    }

    /// Global index of this DOF at `node`.
    pub fn global(self, node: usize) -> usize {
        DOF_PER_NODE * node + self.offset()
    }

    /// Short name: `"x"`, `"y"`, `"z"`, `"theta_x"`, `"theta_y"`.
    pub fn name(self) -> &'static str {
        match self {
            Dof::X => "x",
            Dof::Y => "y",
            Dof::Z => "z",
            Dof::ThetaX => "theta_x",
            Dof::ThetaY => "theta_y",
        }
    }

    /// The node and DOF of a global index.
    pub fn of_global(index: usize) -> (usize, Dof) {
        (index / DOF_PER_NODE, Dof::ALL[index % DOF_PER_NODE])
    }
}

/// An ordered subset of the global DOFs, e.g. the free lateral DOFs of a supported rotor.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DofSelection {
    global: Vec<usize>,
    local: Vec<Option<usize>>,
}

impl DofSelection {
    /// The DOFs of `n_dofs` global DOFs for which `keep` is true, in increasing order.
    pub fn from_predicate(n_dofs: usize, keep: impl Fn(usize) -> bool) -> Self {
        let global: Vec<usize> = (0..n_dofs).filter(|&i| keep(i)).collect();
        let mut local = vec![None; n_dofs];
        for (l, &g) in global.iter().enumerate() {
            local[g] = Some(l);
        }
        Self { global, local }
    }

    /// Number of selected DOFs.
    pub fn len(&self) -> usize {
        self.global.len()
    }

    /// True if nothing is selected.
    pub fn is_empty(&self) -> bool {
        self.global.is_empty()
    }

    /// Global index of each selected DOF.
    pub fn global_indices(&self) -> &[usize] {
        &self.global
    }

    /// Position within the selection of global DOF `global`, if selected.
    pub fn local_index(&self, global: usize) -> Option<usize> {
        self.local.get(global).copied().flatten()
    }

    /// The sub-matrix of a global square matrix on the selected rows and columns.
    ///
    /// # Errors
    /// [`Error::Numerical`](crate::Error::Numerical) if the sparse matrix cannot be allocated.
    pub fn restrict_matrix(
        &self,
        matrix: &SparseColMat<usize, f64>,
    ) -> Result<SparseColMat<usize, f64>> {
        let mut triplets = Vec::with_capacity(matrix.compute_nnz());
        for (col, gcol) in self.global.iter().enumerate() {
            let rows = matrix.row_idx_of_col(*gcol);
            let vals = matrix.val_of_col(*gcol);
            for (grow, &v) in rows.zip(vals) {
                if let Some(row) = self.local_index(grow) {
                    triplets.push(Triplet::new(row, col, v));
                }
            }
        }
        crate::linalg::from_triplets(self.len(), &triplets)
    }

    /// The selected entries of a global vector.
    pub fn restrict_vector<T: Copy>(&self, global: &[T]) -> Vec<T> {
        self.global.iter().map(|&g| global[g]).collect()
    }

    /// A global vector of `n_dofs` entries with `local` at the selected DOFs and zeros elsewhere.
    pub fn expand_vector<T: Copy + Default>(&self, local: &[T], n_dofs: usize) -> Vec<T> {
        let mut out = vec![T::default(); n_dofs];
        for (&g, &v) in self.global.iter().zip(local) {
            out[g] = v;
        }
        out
    }
}
