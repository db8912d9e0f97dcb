//! The `[[magnetic_bearing]]` section: active magnetic bearings (Eqs. 10–12), described by the
//! actuator's physics, the bias current and the control loop of each axis.

use super::source::{FileError, KeyPath};
use super::{Add, Context, Entry, both, location, needs, support_at};
use crate::support::MagneticBearing;
use crate::support::magnetic::{Actuator, Controller, ControllerBuilder};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A `[[magnetic_bearing]]` entry: a [`MagneticBearing`] at `node` or `position` (exactly
/// one), with an `actuator` table and either one `controller` for both axes or
/// `controller_x` and `controller_y`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MagneticBearingEntry {
    /// Node index of the actuator, from 0 at the left end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Axial position z \[m\] of the actuator from the left end; must be a node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// Node of the displacement sensor; default: the actuator's (collocated).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor_node: Option<usize>,
    /// Bias current I_b \[A\], > 0.
    pub bias_current: f64,
    /// The electromagnet.
    pub actuator: ActuatorEntry,
    /// The control loop of both axes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<ControllerEntry>,
    /// The control loop of the x axis (with `controller_y`, instead of `controller`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller_x: Option<ControllerEntry>,
    /// The control loop of the y axis (with `controller_x`, instead of `controller`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller_y: Option<ControllerEntry>,
}

/// The `actuator` table of a magnetic bearing: the keys of
/// [`ActuatorBuilder`](crate::support::magnetic::ActuatorBuilder), with the half pole angle
/// given in radians (`half_pole_angle`) or degrees (`half_pole_angle_deg`), not both.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorEntry {
    /// Permeability μ0 \[H/m\]; default 4π·10⁻⁷ ([`MU_0`](crate::support::magnetic::MU_0)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub permeability: Option<f64>,
    /// Face area A_b of one pole \[m²\].
    pub pole_area: f64,
    /// Turns N of one pole-pair circuit \[-\].
    pub turns: f64,
    /// Half pole angle α \[rad\], in \[0, π/2); default π/8 (22.5°, 8 poles).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_pole_angle: Option<f64>,
    /// Half pole angle α \[°\], in \[0, 90).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub half_pole_angle_deg: Option<f64>,
    /// Nominal air gap δ0 \[m\].
    pub air_gap: f64,
}

/// A `controller` table of a magnetic bearing: the setters of [`ControllerBuilder`], each
/// optional with the builder's default, or with the value of a named `preset`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerEntry {
    /// A named controller whose values the other keys change: `"paper_table1"`
    /// ([`Controller::paper_table1`], as printed) or `"paper_retuned"`
    /// ([`Controller::paper_retuned`], kd = 5·10⁻⁴ s); default none (the builder's defaults).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// Sensor gain P1 \[V/m\]; default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor_gain: Option<f64>,
    /// Power-amplifier gain P2 \[A/V\]; default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplifier_gain: Option<f64>,
    /// Power-amplifier time constant b \[s\], ≥ 0 (0: ideal amplifier); default 1·10⁻⁴.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplifier_time_constant: Option<f64>,
    /// Controller gain P3 \[-\]; default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller_gain: Option<f64>,
    /// Proportional gain kp \[-\]; default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp: Option<f64>,
    /// Integral gain kic \[1/s\]; default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kic: Option<f64>,
    /// Derivative gain kd \[s\]; default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kd: Option<f64>,
    /// Derivative filter time constant T0 \[s\], ≥ 0 (0: unfiltered derivative); default
    /// 1·10⁻⁴.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub derivative_filter_time_constant: Option<f64>,
    /// Delay time Ts \[s\], ≥ 0 (0: no delay); default 1·10⁻⁴.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delay_time: Option<f64>,
    /// Delay coefficient a \[-\], ≥ 0 (0: no delay); default 0.25.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delay_coefficient: Option<f64>,
}

impl ActuatorEntry {
    fn to_actuator(&self, path: &KeyPath) -> Result<Actuator, FileError> {
        let mut builder = Actuator::builder()
            .pole_area(self.pole_area)
            .turns(self.turns)
            .air_gap(self.air_gap);
        if let Some(mu0) = self.permeability {
            builder = builder.permeability(mu0);
        }
        builder = match (self.half_pole_angle, self.half_pole_angle_deg) {
            (Some(_), Some(_)) => {
                return Err(both(path, "half_pole_angle", "half_pole_angle_deg"));
            }
            (Some(rad), None) => builder.half_pole_angle(rad),
            (None, Some(deg)) => builder.half_pole_angle_deg(deg),
            (None, None) => builder,
        };
        builder.build().map_err(|e| {
            let mut error = FileError::from_error(path, &e);
            if self.half_pole_angle_deg.is_some() {
                error.retarget("half_pole_angle", "half_pole_angle_deg");
            }
            error
        })
    }
}

impl ControllerEntry {
    fn to_controller(&self, path: &KeyPath) -> Result<Controller, FileError> {
        type Setter = fn(ControllerBuilder, f64) -> ControllerBuilder;
        let setters: [(Option<f64>, Setter); 10] = [
            (self.sensor_gain, ControllerBuilder::sensor_gain),
            (self.amplifier_gain, ControllerBuilder::amplifier_gain),
            (
                self.amplifier_time_constant,
                ControllerBuilder::amplifier_time_constant,
            ),
            (self.controller_gain, ControllerBuilder::controller_gain),
            (self.kp, ControllerBuilder::kp),
            (self.kic, ControllerBuilder::kic),
            (self.kd, ControllerBuilder::kd),
            (
                self.derivative_filter_time_constant,
                ControllerBuilder::derivative_filter_time_constant,
            ),
            (self.delay_time, ControllerBuilder::delay_time),
            (self.delay_coefficient, ControllerBuilder::delay_coefficient),
        ];
        let start = match self.preset.as_deref() {
            None => Controller::builder(),
            Some("paper_table1") => Controller::paper_table1().to_builder(),
            Some("paper_retuned") => Controller::paper_retuned().to_builder(),
            Some(other) => {
                return Err(FileError::at(
                    path.key("preset"),
                    format!(
                        "unknown controller preset `{other}` (known: `paper_table1`, \
                         `paper_retuned`)"
                    ),
                ));
            }
        };
        setters
            .into_iter()
            .fold(start, |b, (value, set)| match value {
                Some(v) => set(b, v),
                None => b,
            })
            .build()
            .map_err(|e| FileError::from_error(path, &e))
    }
}

impl MagneticBearingEntry {
    /// The bearing, validated.
    fn to_bearing(&self, path: &KeyPath) -> Result<MagneticBearing, FileError> {
        let actuator = self.actuator.to_actuator(&path.key("actuator"))?;
        let controller = |entry: &ControllerEntry, key| entry.to_controller(&path.key(key));
        let (x, y) = match (&self.controller, &self.controller_x, &self.controller_y) {
            (Some(c), None, None) => {
                let c = controller(c, "controller")?;
                (c, c)
            }
            (None, Some(x), Some(y)) => (
                controller(x, "controller_x")?,
                controller(y, "controller_y")?,
            ),
            (Some(_), Some(_), _) => return Err(both(path, "controller", "controller_x")),
            (Some(_), None, Some(_)) => return Err(both(path, "controller", "controller_y")),
            (None, Some(_), None) => return Err(needs(path, "controller_x", "controller_y")),
            (None, None, Some(_)) => return Err(needs(path, "controller_y", "controller_x")),
            (None, None, None) => {
                return Err(FileError::at(
                    path.clone(),
                    "needs `controller`, or `controller_x` and `controller_y`",
                ));
            }
        };
        MagneticBearing::with_axis_controllers(actuator, self.bias_current, x, y)
            .map_err(|e| FileError::from_error(path, &e))
    }
}

impl Entry for MagneticBearingEntry {
    fn to_item(&self, _: &Context, path: &KeyPath) -> Result<Add, FileError> {
        let at = location(self.node, self.position, path)?;
        let bearing = self.to_bearing(path)?;
        Ok(support_at(at, self.sensor_node, Arc::new(bearing)))
    }
}
