//! Temperature fields linear over each cross-section: analytic forms, axial profiles and fields
//! fitted to imported points (e.g. node temperatures exported by ANSYS or COMSOL).
//!
//! [`SectionField`] is `T(x, y, z) = T_m(z) + g_x(z) x + g_y(z) y` with the mean `T_m` and the
//! transverse gradient `(g_x, g_y)` \[K/m\] given at stations `z_k` and interpolated linearly in
//! between (held beyond the ends). Only the mean (through E(T), α(T)) and the transverse
//! gradient (the bending moment) matter to the beam model: for a field linear over the section
//! the section quadrature is exact.
//!
//! **Imported points** ([`SectionField::fit_points`]): at each station, the points with
//! `|z − z_k| ≤ h` are fitted in the least-squares sense by `a + b x + c y + d (z − z_k)`
//! (the `d` term only if the points spread in z), giving `T_m = a`, `g = (b, c)`. In-section
//! variations beyond linear are projected out. A station with too few points (fewer than 3, or
//! all on one line) is an error naming it.

use super::TemperatureField;
use crate::error::{Error, Result, finite};
use nalgebra::{DMatrix, DVector};

/// Sweeps of the SVD of a point fit before it is reported as not converged.
const SVD_ITERATIONS: usize = 1000;

/// A temperature field linear over each cross-section (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct SectionField {
    stations: Vec<f64>,
    mean: Vec<f64>,
    gradient: Vec<[f64; 2]>,
}

impl SectionField {
    /// A field from strictly increasing stations `z` \[m\], the mean temperature \[°C\] and the
    /// transverse gradient `[g_x, g_y]` \[K/m\] at each.
    ///
    /// # Errors
    /// [`Error::InvalidTable`] for empty or unequal lengths, stations not strictly increasing,
    /// or non-finite values.
    pub fn new(stations: Vec<f64>, mean: Vec<f64>, gradient: Vec<[f64; 2]>) -> Result<Self> {
        let bad = |reason: &str| Error::InvalidTable {
            field: "section temperature field".into(),
            reason: reason.into(),
        };
        if stations.is_empty() {
            return Err(bad("no stations"));
        }
        if mean.len() != stations.len() || gradient.len() != stations.len() {
            return Err(bad("stations, means and gradients differ in length"));
        }
        let values = stations
            .iter()
            .chain(&mean)
            .chain(gradient.iter().flatten());
        if values.into_iter().any(|v| !v.is_finite()) {
            return Err(bad("every value must be finite"));
        }
        if stations.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad("stations must be strictly increasing"));
        }
        Ok(Self {
            stations,
            mean,
            gradient,
        })
    }

    /// A uniform temperature \[°C\].
    ///
    /// # Errors
    /// A non-finite temperature.
    pub fn uniform(temperature: f64) -> Result<Self> {
        Self::new(vec![0.0], vec![temperature], vec![[0.0; 2]])
    }

    /// A linear transverse temperature difference `delta_t` \[K\] across the diameter
    /// `diameter` \[m\], hot side toward the angle `direction` \[rad\] from +x, about the mean
    /// `mean` \[°C\], the same at every z: `g = ΔT/D (cos φ, sin φ)`.
    ///
    /// # Errors
    /// A non-finite value or a non-positive diameter.
    pub fn transverse(mean: f64, delta_t: f64, diameter: f64, direction: f64) -> Result<Self> {
        let g = delta_t / crate::error::positive("transverse field: diameter", diameter)?;
        finite("transverse field: direction", direction)?;
        Self::new(
            vec![0.0],
            vec![mean],
            vec![[g * direction.cos(), g * direction.sin()]],
        )
    }

    /// The field fitted at `stations` \[m\] to `points` `[x, y, z, T]` \[m, °C\] within
    /// `half_width` \[m\] of each station (module docs).
    ///
    /// # Errors
    /// Non-finite points, a non-positive half width, invalid stations, or a station without
    /// enough points (fewer than 3 or all on one line) as [`Error::InvalidParameter`] naming it.
    pub fn fit_points(points: &[[f64; 4]], stations: &[f64], half_width: f64) -> Result<Self> {
        crate::error::positive("point fit: half width", half_width)?;
        if let Some((i, _)) = points
            .iter()
            .enumerate()
            .find(|(_, p)| p.iter().any(|v| !v.is_finite()))
        {
            return Err(Error::InvalidParameter {
                field: format!("temperature point {i}"),
                value: f64::NAN,
                reason: "must have finite coordinates and temperature",
            });
        }
        let mut mean = Vec::with_capacity(stations.len());
        let mut gradient = Vec::with_capacity(stations.len());
        for (k, &zk) in stations.iter().enumerate() {
            let near: Vec<&[f64; 4]> = points
                .iter()
                .filter(|p| (p[2] - zk).abs() <= half_width)
                .collect();
            let spread = near.iter().any(|p| (p[2] - zk).abs() > 1e-9 * half_width);
            let cols = if spread { 4 } else { 3 };
            let a = DMatrix::from_fn(near.len(), cols, |i, j| match j {
                0 => 1.0,
                1 => near[i][0],
                2 => near[i][1],
                _ => near[i][2] - zk,
            });
            let b = DVector::from_fn(near.len(), |i, _| near[i][3]);
            let too_few = || Error::InvalidParameter {
                field: format!("temperature points near station {k} (z = {zk} m)"),
                value: near.len() as f64,
                reason: "too few: need at least 3 points not on one line within the half width",
            };
            if near.len() < cols {
                return Err(too_few());
            }
            // Columns scaled to unit norm so that the rank test is unit-free.
            let norms: Vec<f64> = (0..cols).map(|j| a.column(j).norm()).collect();
            if norms.iter().any(|&n| !(n > 0.0 && n.is_finite())) {
                return Err(too_few());
            }
            let scaled = DMatrix::from_fn(a.nrows(), cols, |i, j| a[(i, j)] / norms[j]);
            // Bounded: an SVD that has not converged in that many sweeps is an error.
            let svd = scaled
                .try_svd(true, true, f64::EPSILON, SVD_ITERATIONS)
                .ok_or_else(|| Error::NotConverged {
                    what: format!("temperature point fit at station {k} (SVD)"),
                    iterations: SVD_ITERATIONS,
                    change: f64::NAN,
                })?;
            let (max, min) = (svd.singular_values.max(), svd.singular_values.min());
            if min.is_nan() || min <= 1e-9 * max {
                return Err(too_few());
            }
            let x = svd.solve(&b, 0.0).map_err(|e| Error::Numerical {
                what: "temperature point fit",
                reason: e.into(),
            })?;
            mean.push(x[0] / norms[0]);
            gradient.push([x[1] / norms[1], x[2] / norms[2]]);
        }
        Self::new(stations.to_vec(), mean, gradient)
    }

    /// The stations \[m\].
    pub fn stations(&self) -> &[f64] {
        &self.stations
    }

    /// Mean temperature T_m(z) \[°C\] at the axial position `z` \[m\].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite `z`.
    pub fn mean_at(&self, z: f64) -> Result<f64> {
        Ok(self.mean_value(finite("section temperature field: z", z)?))
    }

    /// Transverse gradient (g_x, g_y)(z) \[K/m\] at the axial position `z` \[m\].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite `z`.
    pub fn gradient_at(&self, z: f64) -> Result<[f64; 2]> {
        Ok(self.gradient_value(finite("section temperature field: z", z)?))
    }

    /// T_m(z); NaN for a NaN `z`.
    fn mean_value(&self, z: f64) -> f64 {
        let (i, j, t) = crate::interp::locate(&self.stations, z);
        self.mean[i] + t * (self.mean[j] - self.mean[i])
    }

    /// (g_x, g_y)(z); NaN for a NaN `z`.
    fn gradient_value(&self, z: f64) -> [f64; 2] {
        let (i, j, t) = crate::interp::locate(&self.stations, z);
        let (a, b) = (self.gradient[i], self.gradient[j]);
        [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
    }
}

impl TemperatureField for SectionField {
    /// T(r, θ, z); NaN at a NaN coordinate, which the consumers of a field reject.
    fn temperature(&self, r: f64, theta: f64, z: f64) -> f64 {
        let g = self.gradient_value(z);
        self.mean_value(z) + r * (g[0] * theta.cos() + g[1] * theta.sin())
    }
}
