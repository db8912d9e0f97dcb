//! The electromagnetic actuator of a radial AMB and its linearization (Eq. 10).

use crate::error::{Error, Result, positive};
use crate::limits::{AIR_GAP, CURRENT, PERMEABILITY, POLE_AREA, Range, TURNS};

/// Permeability of free space μ0 = 4π·10⁻⁷ \[H/m\], the default of [`ActuatorBuilder`]
/// (errata E8).
pub const MU_0: f64 = 4.0e-7 * std::f64::consts::PI;

/// Table 1's printed μ0 = 1.3·10⁻⁶ \[H/m\], a rounding of 4π·10⁻⁷ (3.4 % high, errata E8),
/// used by [`Actuator::paper_table1`] so that the paper's numbers can be compared.
pub const MU_0_PAPER_TABLE1: f64 = 1.3e-6;

/// The electromagnetic part of an 8-pole radial active magnetic bearing in differential
/// (bias-current) drive, described by its physics.
///
/// Each of the two axes (x, y) is driven by two opposed pole pairs (horseshoe magnets). Each
/// pole pair has two poles at ±α from the axis, each with face area A_b, and one magnetic circuit
/// wound with N turns in total. One pole pair carries I_b + i_c, the opposite one I_b − i_c.
/// Linearizing the net force about the centred rotor gives Eq. 10 (see
/// [`displacement_stiffness`](Self::displacement_stiffness) and
/// [`current_stiffness`](Self::current_stiffness)).
///
/// Conventions (explicit, because they change k_x and k_i by factors of 2 and 4):
/// - `turns` N is the number of turns of **one pole-pair circuit** (if each of the two poles of
///   a pair carries its own coil of n turns in series, N = 2n);
/// - `pole_area` A_b is the face area of **one pole**;
/// - `half_pole_angle` α is the angle between a pole's axis and the bearing axis it acts along
///   (22.5° for 8 poles);
/// - iron reluctance, leakage and fringing are neglected.
///
/// ```
/// use rotordyn::support::magnetic::Actuator;
/// let actuator = Actuator::builder()
///     .pole_area(2.6e-4)
///     .turns(160.0)
///     .half_pole_angle_deg(22.5)
///     .air_gap(3e-4)
///     .build()?;
/// let k_i = actuator.current_stiffness(3.0)?; // [N/A], with μ0 = 4π·10⁻⁷
/// assert!((k_i - 257.6).abs() < 0.1);
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator {
    permeability: f64,
    pole_area: f64,
    turns: f64,
    half_pole_angle: f64,
    air_gap: f64,
}

impl Actuator {
    /// A builder with μ0 = 4π·10⁻⁷ \[H/m\] and no geometry set.
    pub fn builder() -> ActuatorBuilder {
        ActuatorBuilder::default()
    }

    /// Table 1 of the paper: μ0 = 1.3·10⁻⁶ \[H/m\] as printed (errata E8), A_b = 2.6·10⁻⁴ \[m²\],
    /// N = 160, α = 22.5°, δ0 = 3·10⁻⁴ \[m\].
    pub fn paper_table1() -> Self {
        Self {
            permeability: MU_0_PAPER_TABLE1,
            pole_area: 2.6e-4,
            turns: 160.0,
            half_pole_angle: 22.5_f64.to_radians(),
            air_gap: 3e-4,
        }
    }

    /// Permeability μ0 \[H/m\].
    pub fn permeability(&self) -> f64 {
        self.permeability
    }

    /// Face area A_b of one pole \[m²\].
    pub fn pole_area(&self) -> f64 {
        self.pole_area
    }

    /// Turns N of one pole-pair circuit \[-\].
    pub fn turns(&self) -> f64 {
        self.turns
    }

    /// Half pole angle α \[rad\].
    pub fn half_pole_angle(&self) -> f64 {
        self.half_pole_angle
    }

    /// Nominal air gap δ0 \[m\].
    pub fn air_gap(&self) -> f64 {
        self.air_gap
    }

    /// μ0 A_b N² cos α, the factor common to both gains of Eq. 10 \[H·m\].
    fn force_constant(&self) -> f64 {
        self.permeability * self.pole_area * self.turns * self.turns * self.half_pole_angle.cos()
    }

    /// Displacement (negative) stiffness of Eq. 10,
    /// k_x = −μ0 A_b N² I_b² cos α / δ0³ \[N/m\], at bias current `bias_current` I_b \[A\].
    ///
    /// The actuator force on the rotor is −k_x·u − k_i·i_c, so k_x < 0 pulls the rotor further
    /// off centre.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`"magnetic bearing: bias_current"`) unless I_b is finite,
    /// > 0 and within [`limits::CURRENT`](crate::limits::CURRENT).
    pub fn displacement_stiffness(&self, bias_current: f64) -> Result<f64> {
        let ib = bias(bias_current)?;
        Ok(-self.force_constant() * ib * ib / self.air_gap.powi(3))
    }

    /// Current stiffness (force–current factor) of Eq. 10,
    /// k_i = μ0 A_b N² I_b cos α / δ0² \[N/A\], at bias current `bias_current` I_b \[A\].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`"magnetic bearing: bias_current"`) unless I_b is finite,
    /// > 0 and within [`limits::CURRENT`](crate::limits::CURRENT).
    pub fn current_stiffness(&self, bias_current: f64) -> Result<f64> {
        let ib = bias(bias_current)?;
        Ok(self.force_constant() * ib / self.air_gap.powi(2))
    }
}

/// Validates a bias current I_b \[A\]: finite, > 0 and within
/// [`limits::CURRENT`](crate::limits::CURRENT).
pub(super) fn bias(bias_current: f64) -> Result<f64> {
    let field = "magnetic bearing: bias_current";
    CURRENT.check(field, positive(field, bias_current)?)
}

/// Builder of an [`Actuator`]; every setter takes SI units. `pole_area`, `turns` and `air_gap`
/// must be set, `half_pole_angle` defaults to 22.5° (8 poles) and `permeability` to
/// [`MU_0`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorBuilder {
    permeability: f64,
    pole_area: Option<f64>,
    turns: Option<f64>,
    half_pole_angle: f64,
    air_gap: Option<f64>,
}

impl Default for ActuatorBuilder {
    fn default() -> Self {
        Self {
            permeability: MU_0,
            pole_area: None,
            turns: None,
            half_pole_angle: 22.5_f64.to_radians(),
            air_gap: None,
        }
    }
}

impl ActuatorBuilder {
    /// Permeability μ0 \[H/m\] (default 4π·10⁻⁷, errata E8).
    pub fn permeability(mut self, mu0: f64) -> Self {
        self.permeability = mu0;
        self
    }

    /// Face area A_b of one pole \[m²\].
    pub fn pole_area(mut self, area: f64) -> Self {
        self.pole_area = Some(area);
        self
    }

    /// Turns N of one pole-pair circuit \[-\] (need not be an integer, e.g. an effective value).
    pub fn turns(mut self, turns: f64) -> Self {
        self.turns = Some(turns);
        self
    }

    /// Half pole angle α \[rad\], in \[0, π/2).
    pub fn half_pole_angle(mut self, alpha: f64) -> Self {
        self.half_pole_angle = alpha;
        self
    }

    /// Half pole angle α in degrees \[°\], in \[0, 90).
    pub fn half_pole_angle_deg(mut self, alpha_deg: f64) -> Self {
        self.half_pole_angle = alpha_deg.to_radians();
        self
    }

    /// Nominal air gap δ0 \[m\].
    pub fn air_gap(mut self, gap: f64) -> Self {
        self.air_gap = Some(gap);
        self
    }

    /// Validates and builds the actuator.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] with field `"magnetic bearing: <setter name>"` if
    /// `permeability`, `pole_area`, `turns` or `air_gap` is not set, not finite, not > 0 or
    /// outside its range ([`limits::PERMEABILITY`](crate::limits::PERMEABILITY),
    /// [`POLE_AREA`](crate::limits::POLE_AREA), [`TURNS`](crate::limits::TURNS),
    /// [`AIR_GAP`](crate::limits::AIR_GAP)), or if `half_pole_angle` is not finite or outside
    /// \[0, π/2).
    pub fn build(self) -> Result<Actuator> {
        let alpha = self.half_pole_angle;
        if !(alpha.is_finite() && (0.0..std::f64::consts::FRAC_PI_2).contains(&alpha)) {
            return Err(Error::InvalidParameter {
                field: "magnetic bearing: half_pole_angle".into(),
                value: alpha,
                reason: "must be finite, >= 0 and < π/2 rad (90°)",
            });
        }
        let mu = "magnetic bearing: permeability";
        Ok(Actuator {
            permeability: PERMEABILITY.check(mu, positive(mu, self.permeability)?)?,
            pole_area: required("magnetic bearing: pole_area", self.pole_area, POLE_AREA)?,
            turns: required("magnetic bearing: turns", self.turns, TURNS)?,
            half_pole_angle: alpha,
            air_gap: required("magnetic bearing: air_gap", self.air_gap, AIR_GAP)?,
        })
    }
}

/// A required, strictly positive builder input within `range`.
fn required(field: &str, value: Option<f64>, range: Range) -> Result<f64> {
    match value {
        Some(v) => range.check(field, positive(field, v)?),
        None => Err(Error::InvalidParameter {
            field: field.into(),
            value: f64::NAN,
            reason: "is not set; must be finite and > 0",
        }),
    }
}
