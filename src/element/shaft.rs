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
//! errata E1. Shear deformation, rotary inertia and the gyroscopic matrix are switched on or
//! off independently ([`ElementEffects`], presets [`BeamTheory`]).

use super::{ElementMatrix, ElementVector};
use crate::error::{Result, positive};
use crate::limits::{COEFFICIENT, ELEMENT_LENGTH};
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

/// A preset of [`ElementEffects`]: which of shear deformation (Φ, Eq. 2), rotary inertia
/// (M_T, Eq. 5) and the gyroscopic matrix (G, Eq. 6) the shaft elements include.
///
/// | preset | shear deformation | rotary inertia | gyroscopic |
/// |---|---|---|---|
/// | `Timoshenko` | yes | yes | yes |
/// | `Rayleigh` | no (Φ = 0) | yes | yes |
/// | `EulerBernoulli` | no (Φ = 0) | no | no |
///
/// `EulerBernoulli` is the classical Hermite beam, without G: G is the spinning counterpart
/// of M_T (both come from the rotation of the cross-section), and the classical beam has
/// neither. ROSS's Euler–Bernoulli element, `ShaftElement(shear_effects=False,
/// rotary_inertia=False, gyroscopic=True)`, keeps G; here it is
/// `ElementEffects { gyroscopic: true, ..BeamTheory::EulerBernoulli.effects() }`.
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
    /// Neither shear deformation nor rotary inertia nor gyroscopic coupling (Φ = 0, no M_T,
    /// no G): the classical Hermite beam.
    EulerBernoulli,
}

impl BeamTheory {
    /// The switches of this preset (table in [`BeamTheory`]).
    pub const fn effects(self) -> ElementEffects {
        let (shear_deformation, rotary_inertia, gyroscopic) = match self {
            BeamTheory::Timoshenko => (true, true, true),
            BeamTheory::Rayleigh => (false, true, true),
            BeamTheory::EulerBernoulli => (false, false, false),
        };
        ElementEffects {
            shear_deformation,
            rotary_inertia,
            gyroscopic,
        }
    }
}

/// Which effects a shaft element includes, each switched on its own. The default is
/// [`BeamTheory::Timoshenko`], all three on; a [`BeamTheory`] converts into its switches.
///
/// ```
/// use rotordyn::{BeamTheory, ElementEffects};
/// // ROSS's Euler–Bernoulli element: no shear, no rotary inertia, but the gyroscopic matrix.
/// let ross_eb = ElementEffects { gyroscopic: true, ..BeamTheory::EulerBernoulli.effects() };
/// assert!(!ross_eb.shear_deformation && !ross_eb.rotary_inertia);
/// assert_eq!(ElementEffects::from(BeamTheory::Rayleigh),
///     ElementEffects { shear_deformation: false, ..ElementEffects::default() });
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ElementEffects {
    /// Shear deformation: Φ of Eq. 2 in K (Eq. 7), M_R (Eq. 4), M_T (Eq. 5) and G (Eq. 6);
    /// off, Φ = 0 and the matrices take their Hermite form.
    pub shear_deformation: bool,
    /// Rotary inertia of the cross-sections, M_T (Eq. 5); off, M_all = M_R.
    pub rotary_inertia: bool,
    /// Gyroscopic coupling, G_all (Eq. 6); off, the element adds nothing to G. On, G is built
    /// from the rotary-inertia plane matrix (with the element's Φ) whether or not M_T is
    /// included.
    pub gyroscopic: bool,
}

impl Default for ElementEffects {
    fn default() -> Self {
        BeamTheory::default().effects()
    }
}

impl From<BeamTheory> for ElementEffects {
    fn from(theory: BeamTheory) -> Self {
        theory.effects()
    }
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
    /// Shear coefficient κ \[-\] of Φ (Eq. 2): Cowper's (errata E1) unless set by
    /// [`ShaftElement::with_shear_coefficient`].
    pub shear_coefficient: f64,
    /// Which effects the matrices include.
    pub effects: ElementEffects,
}

impl ShaftElement {
    /// An element of `length` \[m\] with `section` of `material`, including `effects` (a
    /// [`BeamTheory`] preset or [`ElementEffects`]), with Cowper's shear coefficient (errata
    /// E1).
    ///
    /// # Errors
    /// If the length is not finite and positive or outside
    /// [`limits::ELEMENT_LENGTH`](crate::limits::ELEMENT_LENGTH), or the section or material
    /// is invalid.
    pub fn new(
        length: f64,
        section: CircularSection,
        material: &Material,
        effects: impl Into<ElementEffects>,
    ) -> Result<Self> {
        let field = "shaft element: length";
        ELEMENT_LENGTH.check(field, positive(field, length)?)?;
        section.validate("shaft element")?;
        material.validate("shaft element material")?;
        Ok(Self {
            length,
            section,
            density: material.density,
            youngs_modulus: material.youngs_modulus,
            shear_modulus: material.shear_modulus(),
            shear_coefficient: section.shear_coefficient(material.poisson_ratio()),
            effects: effects.into(),
        })
    }

    /// The element with shear coefficient κ = `kappa` \[-\] in Φ (Eq. 2) instead of
    /// Cowper's. It has no effect without [`ElementEffects::shear_deformation`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a `kappa` that is not
    /// finite and > 0, or outside [`limits::COEFFICIENT`](crate::limits::COEFFICIENT).
    pub fn with_shear_coefficient(mut self, kappa: f64) -> Result<Self> {
        let field = "shaft element: shear_coefficient";
        self.shear_coefficient = COEFFICIENT.check(field, positive(field, kappa)?)?;
        Ok(self)
    }

    /// Mass of the element ρ A L \[kg\].
    pub fn mass(&self) -> f64 {
        self.density * self.section.area() * self.length
    }

    /// Shear factor Φ = 12 E I / (κ G A L²) (Eq. 2 with errata E1); zero without
    /// [`ElementEffects::shear_deformation`].
    pub fn shear_factor(&self) -> f64 {
        if !self.effects.shear_deformation {
            return 0.0;
        }
        12.0 * self.youngs_modulus * self.section.second_moment()
            / (self.shear_coefficient
                * self.shear_modulus
                * self.section.area()
                * self.length.powi(2))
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

    /// Rotary (cross-section rotational inertia) mass matrix (Eq. 5, the paper's M_T); zero
    /// without [`ElementEffects::rotary_inertia`].
    pub fn rotary_mass_matrix(&self) -> ElementMatrix {
        if !self.effects.rotary_inertia {
            return ElementMatrix::zeros();
        }
        bending(&self.rotary_plane())
    }

    /// Total mass matrix M_all = M_R + M_T (Eq. 3).
    pub fn mass_matrix(&self) -> ElementMatrix {
        self.translational_mass_matrix() + self.rotary_mass_matrix()
    }

    /// Gyroscopic matrix G_all (Eq. 6), entering the equation of motion as `−Ω G q̇` (Eq. 17)
    /// for spin Ω about +z. Skew-symmetric; zero without [`ElementEffects::gyroscopic`].
    ///
    /// With the polar moment J = 2I, it couples the two planes through the rotary-inertia plane
    /// matrix R of Eq. 5 (with the element's Φ, whether or not M_T is included):
    /// `G[y-plane, x-plane] = (J/I) S R`, `G[x-plane, y-plane] = −(J/I) R S`, with S the θx
    /// sign flip. For a rigid disk this is Eq. 9 with the sign of errata E3.
    pub fn gyroscopic_matrix(&self) -> ElementMatrix {
        let mut g = ElementMatrix::zeros();
        if !self.effects.gyroscopic {
            return g;
        }
        let r = self.rotary_plane();
        let polar_over_diametral = 2.0;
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

    /// The rotary-inertia matrix of one bending plane (Eq. 5), the source of M_T and G.
    fn rotary_plane(&self) -> PlaneMatrix {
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
