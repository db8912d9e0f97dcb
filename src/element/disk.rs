//! Rigid disk (Eq. 9) and point mass, attached to one node.

use super::NodeMatrix;
use crate::error::{Result, non_negative, positive};
use crate::limits::{INERTIA, MASS};
use std::f64::consts::PI;

/// A rigid disk whose centre of mass lies on the shaft axis (Eq. 9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disk {
    /// Mass m_d \[kg\].
    pub mass: f64,
    /// Diametral (transverse) mass moment of inertia J_d \[kg·m²\].
    pub diametral_inertia: f64,
    /// Polar mass moment of inertia J_p \[kg·m²\].
    pub polar_inertia: f64,
}

impl Disk {
    /// A disk from its mass \[kg\], diametral and polar inertia \[kg·m²\].
    pub fn new(mass: f64, diametral_inertia: f64, polar_inertia: f64) -> Self {
        Self {
            mass,
            diametral_inertia,
            polar_inertia,
        }
    }

    /// The paper's disk (Table 1): m_d = 4.8 kg, J_d = 1.25e-2 kg·m², J_p = 2.5e-2 kg·m².
    pub fn paper() -> Self {
        Self::new(4.8, 1.25e-2, 2.5e-2)
    }

    /// A uniform annular disk of `density` \[kg/m³\], outer and bore diameters \[m\] and axial
    /// `width` \[m\]: m = ρ π (D² − d²) w / 4, J_p = m (D² + d²)/8, J_d = J_p/2 + m w²/12.
    pub fn from_geometry(
        density: f64,
        outer_diameter: f64,
        inner_diameter: f64,
        width: f64,
    ) -> Self {
        let mass = density * PI * (outer_diameter.powi(2) - inner_diameter.powi(2)) * width / 4.0;
        let polar = mass * (outer_diameter.powi(2) + inner_diameter.powi(2)) / 8.0;
        Self::new(mass, polar / 2.0 + mass * width.powi(2) / 12.0, polar)
    }

    /// Checks the properties; `context` names the disk in error messages.
    ///
    /// # Errors
    /// A non-finite or non-positive mass, non-finite or negative inertias, a mass outside
    /// [`limits::MASS`](crate::limits::MASS) or a non-zero inertia outside
    /// [`limits::INERTIA`](crate::limits::INERTIA).
    pub fn validate(&self, context: &str) -> Result<()> {
        let mass = format!("{context}: mass");
        MASS.check(&*mass, positive(&*mass, self.mass)?)?;
        for (name, value) in [
            ("diametral_inertia", self.diametral_inertia),
            ("polar_inertia", self.polar_inertia),
        ] {
            let field = format!("{context}: {name}");
            INERTIA.check_or_zero(&*field, non_negative(&*field, value)?)?;
        }
        Ok(())
    }

    /// Mass matrix M_disk = diag(m, m, m, J_d, J_d) (Eq. 9).
    pub fn mass_matrix(&self) -> NodeMatrix {
        let (m, jd) = (self.mass, self.diametral_inertia);
        NodeMatrix::from_diagonal(&nalgebra::SVector::<f64, 5>::new(m, m, m, jd, jd))
    }

    /// Gyroscopic matrix G_disk, entering as `−Ω G q̇` (Eq. 17): `G[θx][θy] = −J_p`,
    /// `G[θy][θx] = +J_p`.
    ///
    /// This is Eq. 9 with the sign fixed per errata E3: it follows from the angular momentum
    /// of a disk spinning at Ω about +z, and matches the shaft's Eq. 6, so that forward whirl
    /// stiffens with speed.
    pub fn gyroscopic_matrix(&self) -> NodeMatrix {
        let mut g = NodeMatrix::zeros();
        g[(3, 4)] = -self.polar_inertia;
        g[(4, 3)] = self.polar_inertia;
        g
    }
}

/// A point mass on the three translations of a node (a sleeve, a housing, a sensor target).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMass {
    /// Mass \[kg\].
    pub mass: f64,
}

impl PointMass {
    /// A point mass \[kg\].
    pub fn new(mass: f64) -> Self {
        Self { mass }
    }

    /// Checks the mass; `context` names it in error messages.
    ///
    /// # Errors
    /// A non-finite or non-positive mass, or one outside
    /// [`limits::MASS`](crate::limits::MASS).
    pub fn validate(&self, context: &str) -> Result<()> {
        let mass = format!("{context}: mass");
        MASS.check(&*mass, positive(&*mass, self.mass)?).map(|_| ())
    }

    /// Mass matrix diag(m, m, m, 0, 0).
    pub fn mass_matrix(&self) -> NodeMatrix {
        let m = self.mass;
        NodeMatrix::from_diagonal(&nalgebra::SVector::<f64, 5>::new(m, m, m, 0.0, 0.0))
    }
}
