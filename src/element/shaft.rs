//! The 5-DOF-per-node Timoshenko shaft element of the paper (Eqs. 2–8).
//!
//! The element is built from the classical 4×4 matrices of one bending plane, in the plane
//! coordinates `(w_a, ψ_a, w_b, ψ_b)` with slope ψ = dw/dz (Nelson 1980; Friswell et al. 2010),
//! scattered into the two planes:
//!
//! * x–z plane: `w = x`, `ψ = θy`, local DOFs `(0, 4, 5, 9)`;
//! * y–z plane: `w = y`, `ψ = −θx`, local DOFs `(1, 3, 6, 8)`, so rotation entries change sign.
//!
//! This reproduces the printed 10×10 Eqs. 4–7 entry by entry (tested), with Φ corrected per
//! errata E1.

use super::{ElementMatrix, ElementVector};
use crate::error::{Result, positive};
use crate::material::Material;
use crate::section::CircularSection;
use nalgebra::SMatrix;

type PlaneMatrix = SMatrix<f64, 4, 4>;

/// Local DOFs of the x–z bending plane, `(x_a, θy_a, x_b, θy_b)`.
const XZ: [usize; 4] = [0, 4, 5, 9];
/// Local DOFs of the y–z bending plane, `(y_a, θx_a, y_b, θx_b)`.
const YZ: [usize; 4] = [1, 3, 6, 8];
/// Sign of each y–z plane DOF relative to the plane coordinates (θx = −ψ).
const YZ_SIGN: [f64; 4] = [1.0, -1.0, 1.0, -1.0];
/// Local axial DOFs `(z_a, z_b)`.
const AXIAL: [usize; 2] = [2, 7];

/// Which effects the beam model includes.
///
/// With the feature `serde` it is written in snake case: `"timoshenko"`, `"rayleigh"`,
/// `"euler_bernoulli"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum BeamTheory {
    /// Shear deformation, rotary inertia and gyroscopic coupling (the paper's element).
    #[default]
    Timoshenko,
    /// Rotary inertia and gyroscopic coupling, no shear deformation (Φ = 0).
    Rayleigh,
    /// Neither shear deformation nor rotary inertia (Φ = 0, no M_T, no G): the classical
    /// Hermite beam.
    EulerBernoulli,
}

/// A uniform shaft element between two nodes, with the properties its matrices need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShaftElement {
    /// Length L \[m\].
    pub length: f64,
    /// Cross-section.
    pub section: CircularSection,
    /// Density ρ \[kg/m³\].
    pub density: f64,
    /// Young's modulus E \[Pa\].
    pub youngs_modulus: f64,
    /// Shear modulus G \[Pa\].
    pub shear_modulus: f64,
    /// Shear coefficient κ \[-\] (Cowper, errata E1).
    pub shear_coefficient: f64,
    /// Beam model.
    pub theory: BeamTheory,
}

impl ShaftElement {
    /// An element of `length` \[m\] with `section` of `material`.
    ///
    /// # Errors
    /// If the length is not finite and positive, or the section or material is invalid.
    pub fn new(
        length: f64,
        section: CircularSection,
        material: &Material,
        theory: BeamTheory,
    ) -> Result<Self> {
        positive("shaft element: length", length)?;
        section.validate("shaft element")?;
        material.validate("shaft element material")?;
        Ok(Self {
            length,
            section,
            density: material.density,
            youngs_modulus: material.youngs_modulus,
            shear_modulus: material.shear_modulus(),
            shear_coefficient: section.shear_coefficient(material.poisson_ratio()),
            theory,
        })
    }

    /// Mass of the element ρ A L \[kg\].
    pub fn mass(&self) -> f64 {
        self.density * self.section.area() * self.length
    }

    /// Shear factor Φ = 12 E I / (κ G A L²) (Eq. 2 with errata E1); zero for the Rayleigh and
    /// Euler–Bernoulli models.
    pub fn shear_factor(&self) -> f64 {
        match self.theory {
            BeamTheory::Timoshenko => {
                12.0 * self.youngs_modulus * self.section.second_moment()
                    / (self.shear_coefficient
                        * self.shear_modulus
                        * self.section.area()
                        * self.length.powi(2))
            }
            BeamTheory::Rayleigh | BeamTheory::EulerBernoulli => 0.0,
        }
    }

    /// Stiffness matrix K_all (Eq. 7): bending in both planes and axial E A / L.
    pub fn stiffness_matrix(&self) -> ElementMatrix {
        let (l, phi) = (self.length, self.shear_factor());
        let s = self.youngs_modulus * self.section.second_moment() / ((1.0 + phi) * l.powi(3));
        let k2 = (4.0 + phi) * l * l;
        let k5 = (2.0 - phi) * l * l;
        let plane = s * PlaneMatrix::new(
            12.0,
            6.0 * l,
            -12.0,
            6.0 * l, //
            6.0 * l,
            k2,
            -6.0 * l,
            k5, //
            -12.0,
            -6.0 * l,
            12.0,
            -6.0 * l, //
            6.0 * l,
            k5,
            -6.0 * l,
            k2,
        );
        let axial = self.youngs_modulus * self.section.area() / l;
        let mut k = bending(&plane);
        scatter_axial(&mut k, axial, -axial);
        k
    }

    /// Translational mass matrix (Eq. 4, the paper's M_R), incl. the axial mass ρAL/3, ρAL/6.
    pub fn translational_mass_matrix(&self) -> ElementMatrix {
        let (l, phi) = (self.length, self.shear_factor());
        let rho_a_l = self.density * self.section.area() * l;
        let s = rho_a_l / (1.0 + phi).powi(2);
        let m1 = 13.0 / 35.0 + 7.0 / 10.0 * phi + phi * phi / 3.0;
        let m2 = (11.0 / 210.0 + 11.0 / 120.0 * phi + phi * phi / 24.0) * l;
        let m3 = 9.0 / 70.0 + 3.0 / 10.0 * phi + phi * phi / 6.0;
        let m4 = -(13.0 / 420.0 + 3.0 / 40.0 * phi + phi * phi / 24.0) * l;
        let m5 = (1.0 / 105.0 + phi / 60.0 + phi * phi / 120.0) * l * l;
        let m6 = -(1.0 / 140.0 + phi / 60.0 + phi * phi / 120.0) * l * l;
        let plane = s * PlaneMatrix::new(
            m1, m2, m3, m4, //
            m2, m5, -m4, m6, //
            m3, -m4, m1, -m2, //
            m4, m6, -m2, m5,
        );
        let mut m = bending(&plane);
        scatter_axial(&mut m, rho_a_l / 3.0, rho_a_l / 6.0);
        m
    }

    /// Rotary (cross-section rotational inertia) mass matrix (Eq. 5, the paper's M_T); zero for
    /// the Euler–Bernoulli model.
    pub fn rotary_mass_matrix(&self) -> ElementMatrix {
        bending(&self.rotary_plane())
    }

    /// Total mass matrix M_all = M_R + M_T (Eq. 3).
    pub fn mass_matrix(&self) -> ElementMatrix {
        self.translational_mass_matrix() + self.rotary_mass_matrix()
    }

    /// Gyroscopic matrix G_all (Eq. 6), entering the equation of motion as `−Ω G q̇` (Eq. 17)
    /// for spin Ω about +z. Skew-symmetric; zero for the Euler–Bernoulli model.
    ///
    /// With the polar moment J = 2I, it couples the two planes through the rotary-inertia plane
    /// matrix R: `G[y-plane, x-plane] = (J/I) S R`, `G[x-plane, y-plane] = −(J/I) R S`, with S
    /// the θx sign flip. For a rigid disk this is Eq. 9 with the sign of errata E3.
    pub fn gyroscopic_matrix(&self) -> ElementMatrix {
        let r = self.rotary_plane();
        let polar_over_diametral = 2.0;
        let mut g = ElementMatrix::zeros();
        for i in 0..4 {
            for j in 0..4 {
                let v = polar_over_diametral * r[(i, j)];
                g[(YZ[i], XZ[j])] += YZ_SIGN[i] * v;
                g[(XZ[i], YZ[j])] -= v * YZ_SIGN[j];
            }
        }
        g
    }

    /// Consistent nodal loads of a uniform line load `q = [q_x, q_y, q_z]` \[N/m\] on the
    /// element: forces qL/2 at each node and moments ±qL²/12. These values are exact for the
    /// Timoshenko element, whatever Φ.
    pub fn uniform_load_vector(&self, q: [f64; 3]) -> ElementVector {
        let l = self.length;
        let plane = |w: f64| {
            [
                w * l / 2.0,
                w * l * l / 12.0,
                w * l / 2.0,
                -w * l * l / 12.0,
            ]
        };
        let mut f = ElementVector::zeros();
        for (i, v) in plane(q[0]).into_iter().enumerate() {
            f[XZ[i]] += v;
        }
        for (i, v) in plane(q[1]).into_iter().enumerate() {
            f[YZ[i]] += YZ_SIGN[i] * v;
        }
        f[AXIAL[0]] += q[2] * l / 2.0;
        f[AXIAL[1]] += q[2] * l / 2.0;
        f
    }

    /// Self-weight load vector under gravitational acceleration `g` \[m/s²\] (Eq. 8 corrected
    /// per errata E2: the ±L/12 moments act on θx, not z). For `g = [0, −g, 0]`:
    /// `ρ A g L [0, −1/2, 0, L/12, 0, 0, −1/2, 0, −L/12, 0]ᵀ`.
    pub fn self_weight_vector(&self, g: [f64; 3]) -> ElementVector {
        let rho_a = self.density * self.section.area();
        self.uniform_load_vector([rho_a * g[0], rho_a * g[1], rho_a * g[2]])
    }

    fn rotary_plane(&self) -> PlaneMatrix {
        if self.theory == BeamTheory::EulerBernoulli {
            return PlaneMatrix::zeros();
        }
        let (l, phi) = (self.length, self.shear_factor());
        let s = self.density * self.section.second_moment() / (l * (1.0 + phi).powi(2));
        let r1 = 6.0 / 5.0;
        let r2 = (1.0 / 10.0 - phi / 2.0) * l;
        let r3 = (2.0 / 15.0 + phi / 6.0 + phi * phi / 3.0) * l * l;
        let r4 = (-1.0 / 30.0 - phi / 6.0 + phi * phi / 6.0) * l * l;
        s * PlaneMatrix::new(
            r1, r2, -r1, r2, //
            r2, r3, -r2, r4, //
            -r1, -r2, r1, -r2, //
            r2, r4, -r2, r3,
        )
    }
}

/// Places one plane matrix into both bending planes of a 10×10 element matrix.
fn bending(plane: &PlaneMatrix) -> ElementMatrix {
    let mut m = ElementMatrix::zeros();
    for i in 0..4 {
        for j in 0..4 {
            m[(XZ[i], XZ[j])] = plane[(i, j)];
            m[(YZ[i], YZ[j])] = YZ_SIGN[i] * YZ_SIGN[j] * plane[(i, j)];
        }
    }
    m
}

/// Adds the symmetric 2×2 axial block `[[d, o], [o, d]]`.
fn scatter_axial(m: &mut ElementMatrix, diagonal: f64, off_diagonal: f64) {
    m[(AXIAL[0], AXIAL[0])] += diagonal;
    m[(AXIAL[1], AXIAL[1])] += diagonal;
    m[(AXIAL[0], AXIAL[1])] += off_diagonal;
    m[(AXIAL[1], AXIAL[0])] += off_diagonal;
}
