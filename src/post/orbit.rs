//! Orbits at a node: from sampled motion, and the ellipse of a harmonic orbit.

use super::check_samples;
use crate::analysis::Whirl;
use crate::error::{Error, Result};
use crate::model::DOF_PER_NODE;
use num_complex::Complex64;

/// Orbits with |R_f² − R_b²| ≤ this × (|X|² + |Y|²) count as straight lines
/// ([`OrbitWhirl::Straight`]), i.e. a whirl ratio |r| ≤ 2·10⁻⁶; modes use the energy-weighted
/// ratio of the whole shaft against
/// [`WHIRL_RATIO_TOLERANCE`](crate::analysis::modal::WHIRL_RATIO_TOLERANCE).
pub const STRAIGHT_TOLERANCE: f64 = 1e-6;

/// Summary of a sampled orbit (x(t), y(t)) at a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// Centre: the mean position (x̄, ȳ) of the samples \[m\].
    pub centre: [f64; 2],
    /// Peak-to-peak amplitude per direction, \[max x − min x, max y − min y\] \[m\].
    pub peak_to_peak: [f64; 2],
    /// Largest distance of a sample from the centre, max_n |(x_n − x̄, y_n − ȳ)| \[m\].
    pub max_radius: f64,
}

impl Orbit {
    /// Orbit of the samples `x[n]`, `y[n]` (e.g. the x and y DOFs of one node over time). For a
    /// periodic orbit sample whole periods, or the centre is biased towards the extra part.
    ///
    /// The samples are scaled by a power of two near their largest magnitude before they are
    /// summed and differenced, so that samples near the largest finite number do not overflow
    /// (scaling by a power of two is exact: the results are those of the unscaled formulas
    /// wherever these do not overflow).
    ///
    /// Errors ([`Error::InvalidParameter`]): no samples, a non-finite sample, `x` and `y` of
    /// different lengths; [`Error::Numerical`] if the peak-to-peak amplitude or the radius
    /// exceeds the largest finite number.
    pub fn from_samples(x: &[f64], y: &[f64]) -> Result<Orbit> {
        check_samples("orbit x", x)?;
        check_samples("orbit y", y)?;
        if x.len() != y.len() {
            return Err(Error::InvalidParameter {
                field: format!("orbit y: number of samples (x has {})", x.len()),
                value: y.len() as f64,
                reason: "must equal the number of x samples",
            });
        }
        let largest = x.iter().chain(y).map(|v| v.abs()).fold(0.0, f64::max);
        if largest == 0.0 {
            return Ok(Orbit {
                centre: [0.0; 2],
                peak_to_peak: [0.0; 2],
                max_radius: 0.0,
            });
        }
        // s = 2^⌊log2 max |v|⌋ (within 2^±1000, exact): v / s is exact and of magnitude < 2.
        let s = 2f64.powi((largest.log2().floor() as i32).clamp(-1000, 1000));
        let n = x.len() as f64;
        let mean = |v: &[f64]| v.iter().map(|a| a / s).sum::<f64>() / n;
        let (cx, cy) = (mean(x), mean(y));
        let range = |v: &[f64]| {
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &a| {
                    (lo.min(a / s), hi.max(a / s))
                });
            (hi - lo) * s
        };
        let max_radius = x
            .iter()
            .zip(y)
            .map(|(a, b)| (a / s - cx).hypot(b / s - cy))
            .fold(0.0, f64::max)
            * s;
        let orbit = Orbit {
            centre: [cx * s, cy * s],
            peak_to_peak: [range(x), range(y)],
            max_radius,
        };
        let values = orbit.centre.iter().chain(&orbit.peak_to_peak);
        if values.chain([&orbit.max_radius]).all(|v| v.is_finite()) {
            Ok(orbit)
        } else {
            Err(Error::Numerical {
                what: "orbit",
                reason: format!(
                    "the peak-to-peak amplitude or the radius of samples up to {largest:e} m \
                     exceeds the largest finite number"
                ),
            })
        }
    }
}

/// Sense in which a harmonic orbit is travelled, seen from +z (the spin axis; positive spin is
/// counter-clockwise).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OrbitWhirl {
    /// Counter-clockwise about +z: with a positive spin, forward whirl.
    Forward,
    /// Clockwise about +z: with a positive spin, backward whirl.
    Backward,
    /// A straight line (or a point), within [`STRAIGHT_TOLERANCE`].
    Straight,
}

impl OrbitWhirl {
    /// `"forward"`, `"backward"` or `"straight"`.
    pub fn name(self) -> &'static str {
        match self {
            OrbitWhirl::Forward => "forward",
            OrbitWhirl::Backward => "backward",
            OrbitWhirl::Straight => "straight",
        }
    }
}

impl From<OrbitWhirl> for Whirl {
    /// Forward and backward map to themselves; a straight line to [`Whirl::Mixed`], as the
    /// modal analysis classifies degenerate orbits. (For a negative spin, swap forward and
    /// backward: [`OrbitWhirl`] is relative to +z.)
    fn from(w: OrbitWhirl) -> Whirl {
        match w {
            OrbitWhirl::Forward => Whirl::Forward,
            OrbitWhirl::Backward => Whirl::Backward,
            OrbitWhirl::Straight => Whirl::Mixed,
        }
    }
}

/// The ellipse of a harmonic orbit `x = Re(X e^{jΩt})`, `y = Re(Y e^{jΩt})`.
///
/// In the complex coordinate z = x + j y the orbit is the sum of a forward (counter-clockwise)
/// and a backward circle,
///
/// `z = F e^{jΩt} + B e^{−jΩt}`, `F = (X + jY)/2`, `B = conj(X − jY)/2`,
///
/// so with `R_f = |X + jY|/2` and `R_b = |X − jY|/2`:
///
/// - semi-major axis `a = R_f + R_b`, semi-minor axis `b = |R_f − R_b|`;
/// - the major axis, where the two circles align, at angle
///   `ψ = (arg(X + jY) − arg(X − jY))/2` from +x, reduced to (−π/2, π/2];
/// - sense: `R_f² − R_b² = Im(X conj(Y))`, counter-clockwise (forward for Ω > 0) if positive —
///   the sign the modal analysis uses for [`Whirl`].
///
/// ```
/// # use rotordyn::post::{Ellipse, OrbitWhirl};
/// # use num_complex::Complex64;
/// // x = cos Ωt, y = sin Ωt: a counter-clockwise unit circle.
/// let e = Ellipse::from_amplitudes(Complex64::new(1.0, 0.0), Complex64::new(0.0, -1.0));
/// assert_eq!((e.major, e.minor, e.whirl), (1.0, 1.0, OrbitWhirl::Forward));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    /// Semi-major axis a = R_f + R_b \[m\].
    pub major: f64,
    /// Semi-minor axis b = |R_f − R_b| \[m\] (0 for a straight line).
    pub minor: f64,
    /// Angle of the major axis from +x towards +y, in (−π/2, π/2] \[rad\]; 0 for a circle
    /// (R_f or R_b exactly zero), where it is undefined.
    pub orientation: f64,
    /// Radius R_f = |X + jY|/2 of the forward (counter-clockwise) circle \[m\].
    pub forward_radius: f64,
    /// Radius R_b = |X − jY|/2 of the backward (clockwise) circle \[m\].
    pub backward_radius: f64,
    /// Sense of travel about +z.
    pub whirl: OrbitWhirl,
}

impl Ellipse {
    /// Ellipse of the complex amplitudes `x_amp` = X and `y_amp` = Y (formulas on
    /// [`Ellipse`]). Non-finite amplitudes give non-finite axes.
    pub fn from_amplitudes(x_amp: Complex64, y_amp: Complex64) -> Ellipse {
        let j = Complex64::new(0.0, 1.0);
        let (plus, minus) = (x_amp + j * y_amp, x_amp - j * y_amp);
        let (rf, rb) = (0.5 * plus.norm(), 0.5 * minus.norm());
        let orientation = if rf == 0.0 || rb == 0.0 {
            0.0
        } else {
            reduce_half_turn(0.5 * (plus.arg() - minus.arg()))
        };
        let h = (x_amp * y_amp.conj()).im;
        let size = x_amp.norm_sqr() + y_amp.norm_sqr();
        let whirl = if h.abs() <= STRAIGHT_TOLERANCE * size || h.is_nan() {
            OrbitWhirl::Straight
        } else if h > 0.0 {
            OrbitWhirl::Forward
        } else {
            OrbitWhirl::Backward
        };
        Ellipse {
            major: rf + rb,
            minor: (rf - rb).abs(),
            orientation,
            forward_radius: rf,
            backward_radius: rb,
            whirl,
        }
    }

    /// The ellipse at every node of a complex response or mode shape in global DOF order (five
    /// DOFs per node, x and y first), e.g. [`Mode::shape`](crate::analysis::Mode::shape).
    ///
    /// Errors ([`Error::InvalidParameter`]): a length that is not a multiple of five, a
    /// non-finite x or y amplitude.
    pub fn per_node(shape: &[Complex64]) -> Result<Vec<Ellipse>> {
        if !shape.len().is_multiple_of(DOF_PER_NODE) {
            return Err(Error::InvalidParameter {
                field: "shape: number of DOFs".into(),
                value: shape.len() as f64,
                reason: "must be a multiple of 5 (DOFs per node)",
            });
        }
        shape
            .chunks(DOF_PER_NODE)
            .enumerate()
            .map(|(node, dofs)| {
                for (d, v) in dofs.iter().take(2).enumerate() {
                    if !(v.re.is_finite() && v.im.is_finite()) {
                        return Err(Error::InvalidParameter {
                            field: format!("shape: node {node}, {} amplitude", ["x", "y"][d]),
                            value: if v.re.is_finite() { v.im } else { v.re },
                            reason: "must be finite",
                        });
                    }
                }
                Ok(Ellipse::from_amplitudes(dofs[0], dofs[1]))
            })
            .collect()
    }
}

/// Reduces an angle to (−π/2, π/2] (an axis, not a direction).
fn reduce_half_turn(angle: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    let mut a = angle % PI; // (−π, π)
    if a > FRAC_PI_2 {
        a -= PI;
    } else if a <= -FRAC_PI_2 {
        a += PI;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_near_the_largest_float_do_not_overflow() {
        let big = 0.9 * f64::MAX;
        let orbit = Orbit::from_samples(&[big, big], &[-big, -big]).unwrap();
        assert_eq!(orbit.centre, [big, -big]);
        assert_eq!((orbit.peak_to_peak, orbit.max_radius), ([0.0; 2], 0.0));
        // A peak-to-peak of 1.8 f64::MAX is not a number.
        assert!(matches!(
            Orbit::from_samples(&[big, -big], &[0.0, 0.0]),
            Err(Error::Numerical { .. })
        ));
        let tiny = f64::MIN_POSITIVE * f64::EPSILON;
        let orbit = Orbit::from_samples(&[tiny, -tiny], &[0.0, 0.0]).unwrap();
        assert_eq!(
            (orbit.centre, orbit.peak_to_peak[0]),
            ([0.0; 2], 2.0 * tiny)
        );
        let orbit = Orbit::from_samples(&[1.0, 3.0], &[0.0, 0.0]).unwrap();
        assert_eq!((orbit.centre, orbit.max_radius), ([2.0, 0.0], 1.0));
    }
}
