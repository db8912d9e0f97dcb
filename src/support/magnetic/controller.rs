//! The control loop of one AMB axis: sensor, PID controller, loop delay and power amplifier
//! (the transfer function inside Eq. 11, read as errata E4/E5), and its exact state-space
//! realization.

use super::state_space::StateSpace;
use crate::error::{Result, non_negative, positive};
use nalgebra::{RowSVector, SMatrix, SVector};
use num_complex::Complex64;

/// The control loop of one bearing axis, from sensor displacement \[m\] to coil control current
/// \[A\] (Eq. 11, read as errata E4 and E5):
///
/// ```text
/// H(s) = P1·P2·P3 · (kp + kic/s + kd·s/(1 + T0·s)) · 1/(b·s + 1) · ((1 − a·Ts·s)/(1 + a·Ts·s))²
/// ```
///
/// - P1: sensor gain \[V/m\]; P3: controller gain \[-\]; P2: power-amplifier gain \[A/V\];
/// - kp \[-\], kic \[1/s\], kd \[s\]: proportional, integral and derivative gains, the
///   derivative filtered with time constant T0 \[s\];
/// - b: power-amplifier time constant \[s\] (first-order amplifier, errata E4);
/// - a, Ts: two cascaded first-order Padé stages of time constant a·Ts each, approximating the
///   loop delay e^(−τ·s) with τ = 4·a·Ts \[s\].
///
/// The defaults for b, Ts and a, which Table 1 omits, are b = 1·10⁻⁴ s, Ts = 1·10⁻⁴ s,
/// a = 0.25 (so τ = 1·10⁻⁴ s; errata E7).
///
/// ```
/// use rotordyn::support::magnetic::Controller;
/// let c = Controller::builder()
///     .sensor_gain(1.6e4)
///     .controller_gain(4.0)
///     .kp(0.6)
///     .kic(30.0)
///     .kd(2e-3)
///     .derivative_filter_time_constant(1e-4)
///     .build()?;
/// assert_eq!(c, Controller::paper_table1());
/// # Ok::<(), rotordyn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller {
    p: ControllerBuilder,
}

impl Controller {
    /// A builder with P1 = P2 = P3 = 1, kp = kic = kd = 0, T0 = 1·10⁻⁴ s and the errata E7
    /// defaults b = 1·10⁻⁴ s, Ts = 1·10⁻⁴ s, a = 0.25.
    pub fn builder() -> ControllerBuilder {
        ControllerBuilder::default()
    }

    /// Table 1 of the paper: P1 = 1.6·10⁴ V/m, P2 = 1 A/V, P3 = 4, kp = 0.6, kic = 30 1/s,
    /// kd = 2·10⁻³ s, T0 = 1·10⁻⁴ s, with the errata E7 defaults b = Ts = 1·10⁻⁴ s, a = 0.25.
    pub fn paper_table1() -> Self {
        Self {
            p: ControllerBuilder {
                sensor_gain: 1.6e4,
                amplifier_gain: 1.0,
                controller_gain: 4.0,
                kp: 0.6,
                kic: 30.0,
                kd: 2e-3,
                derivative_filter_time_constant: 1e-4,
                ..ControllerBuilder::default()
            },
        }
    }

    /// A builder holding this controller's parameters, to change some of them.
    pub fn to_builder(&self) -> ControllerBuilder {
        self.p
    }

    /// Sensor gain P1 \[V/m\].
    pub fn sensor_gain(&self) -> f64 {
        self.p.sensor_gain
    }

    /// Power-amplifier gain P2 \[A/V\].
    pub fn amplifier_gain(&self) -> f64 {
        self.p.amplifier_gain
    }

    /// Power-amplifier time constant b \[s\].
    pub fn amplifier_time_constant(&self) -> f64 {
        self.p.amplifier_time_constant
    }

    /// Controller gain P3 \[-\].
    pub fn controller_gain(&self) -> f64 {
        self.p.controller_gain
    }

    /// Proportional gain kp \[-\].
    pub fn kp(&self) -> f64 {
        self.p.kp
    }

    /// Integral gain kic \[1/s\].
    pub fn kic(&self) -> f64 {
        self.p.kic
    }

    /// Derivative gain kd \[s\].
    pub fn kd(&self) -> f64 {
        self.p.kd
    }

    /// Derivative filter time constant T0 \[s\].
    pub fn derivative_filter_time_constant(&self) -> f64 {
        self.p.derivative_filter_time_constant
    }

    /// Delay time Ts \[s\].
    pub fn delay_time(&self) -> f64 {
        self.p.delay_time
    }

    /// Delay coefficient a \[-\].
    pub fn delay_coefficient(&self) -> f64 {
        self.p.delay_coefficient
    }

    /// Time constant a·Ts of each Padé stage \[s\].
    pub fn pade_time_constant(&self) -> f64 {
        self.p.delay_coefficient * self.p.delay_time
    }

    /// Total loop delay τ = 4·a·Ts approximated by the two Padé stages \[s\].
    pub fn loop_delay(&self) -> f64 {
        4.0 * self.pade_time_constant()
    }

    /// Overall gain P1·P2·P3 \[A/m\].
    pub fn overall_gain(&self) -> f64 {
        self.p.sensor_gain * self.p.amplifier_gain * self.p.controller_gain
    }

    /// True if the controller has integral action (kic > 0): then the bearing holds its sensor
    /// at zero static displacement (errata E13).
    pub fn has_integral_action(&self) -> bool {
        self.p.kic > 0.0
    }

    /// The PID part kp + kic/s + kd·s/(1 + T0·s) \[-\]; the integral term is omitted when
    /// kic = 0, so that the value at s = 0 is finite then.
    fn pid(&self, s: Complex64) -> Complex64 {
        let p = &self.p;
        let mut g = p.kp + p.kd * s / (1.0 + p.derivative_filter_time_constant * s);
        if p.kic != 0.0 {
            g += p.kic / s;
        }
        g
    }

    /// The loop transfer function H(s) from sensor displacement to coil control current
    /// \[A/m\] (Eq. 11 as errata E4/E5):
    /// H(s) = P1·P2·P3·(kp + kic/s + kd·s/(1+T0·s))·1/(b·s+1)·((1 − a·Ts·s)/(1 + a·Ts·s))².
    ///
    /// At a pole of H (s = 0 when kic > 0, s = −1/T0, −1/b, −1/(a·Ts)) the value is not finite.
    pub fn transfer(&self, s: Complex64) -> Complex64 {
        let p = &self.p;
        let amplifier = 1.0 / (p.amplifier_time_constant * s + 1.0);
        let tau = self.pade_time_constant();
        let pade = (1.0 - tau * s) / (1.0 + tau * s);
        self.overall_gain() * self.pid(s) * amplifier * pade * pade
    }

    /// The static gain H(0) \[A/m\], `None` with integral action (H has a pole at 0). Without
    /// it H(0) = P1·P2·P3·kp.
    pub fn static_gain(&self) -> Option<f64> {
        (!self.has_integral_action()).then(|| self.transfer(Complex64::new(0.0, 0.0)).re)
    }

    /// An exact state-space realization of H(s) (strictly proper: D = 0), from sensor
    /// displacement u \[m\] to coil control current i_c \[A\]:
    /// ẋ = A x + B u, i_c = C x, with C (sI − A)⁻¹ B = H(s).
    ///
    /// States, in this order (see [`StateSpace::STATES`]), with g = P1·P3,
    /// κ = kp + kd/T0 and τ_p = a·Ts:
    /// 0. integral-action voltage x₀ = g·kic·∫u dt \[V\]: ẋ₀ = g·kic·u;
    /// 1. derivative-filter voltage x₁ = (g·kd/T0)·u/(1 + T0 s) \[V\]:
    ///    ẋ₁ = (g·(kd/T0)·u − x₁)/T0;
    ///
    ///    the PID output is then v = x₀ − x₁ + g·κ·u \[V\];
    /// 2. first Padé state \[V\]: ẋ₂ = (v − x₂)/τ_p, output w₁ = 2x₂ − v;
    /// 3. second Padé state \[V\]: ẋ₃ = (w₁ − x₃)/τ_p, output w₂ = 2x₃ − w₁;
    /// 4. amplifier (coil control) current x₄ = i_c \[A\]: ẋ₄ = (P2·w₂ − x₄)/b.
    ///
    /// A is lower triangular with diagonal (0, −1/T0, −1/τ_p, −1/τ_p, −1/b): the integrator's
    /// eigenvalue 0 is the integral action. Without integral action (kic = 0) state 0 would be
    /// an uncontrollable marginal mode; it is then fully decoupled (B₀ = 0, column 0 of A zero
    /// below the diagonal, A₀₀ = −1/T0): a stable mode that is neither excited nor observed, so
    /// that the realization stays exact (same H) and a closed loop built from it shows no
    /// spurious eigenvalue at 0.
    pub fn current_realization(&self) -> StateSpace {
        let p = &self.p;
        let g = p.sensor_gain * p.controller_gain;
        let t0 = p.derivative_filter_time_constant;
        let kd_t0 = p.kd / t0;
        let kappa = p.kp + kd_t0;
        let tau = self.pade_time_constant();
        let b = p.amplifier_time_constant;
        let p2 = p.amplifier_gain;

        // Rows: v, w1, w2 in terms of (x, u) = ([x0..x4], u), then each derivative.
        // v  = x0 − x1 + gκ u
        // w1 = −x0 + x1 + 2 x2 − gκ u
        // w2 = x0 − x1 − 2 x2 + 2 x3 + gκ u
        // Integrator column: 1 with integral action; without it, state 0 is decoupled.
        let (i, a00) = if self.has_integral_action() {
            (1.0, 0.0)
        } else {
            (0.0, -1.0 / t0)
        };
        #[rustfmt::skip]
        let a = SMatrix::<f64, 5, 5>::from_row_slice(&[
            a00,             0.0,          0.0,               0.0,            0.0,
            0.0,             -1.0 / t0,    0.0,               0.0,            0.0,
            i / tau,         -1.0 / tau,   -1.0 / tau,        0.0,            0.0,
            -i / tau,        1.0 / tau,    2.0 / tau,         -1.0 / tau,     0.0,
            i * p2 / b,      -p2 / b,      -2.0 * p2 / b,     2.0 * p2 / b,   -1.0 / b,
        ]);
        let bv = SVector::<f64, 5>::from_column_slice(&[
            g * p.kic,
            g * kd_t0 / t0,
            g * kappa / tau,
            -g * kappa / tau,
            p2 * g * kappa / b,
        ]);
        let c = RowSVector::<f64, 5>::from_row_slice(&[0.0, 0.0, 0.0, 0.0, 1.0]);
        StateSpace {
            a,
            b: bv,
            c,
            d: 0.0,
        }
    }
}

/// Builder of a [`Controller`]: named setters, one validating [`build`](Self::build).
///
/// Defaults: P1 = P2 = P3 = 1, kp = kic = kd = 0, T0 = 1·10⁻⁴ s, and (errata E7)
/// b = 1·10⁻⁴ s, Ts = 1·10⁻⁴ s, a = 0.25.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerBuilder {
    sensor_gain: f64,
    amplifier_gain: f64,
    amplifier_time_constant: f64,
    controller_gain: f64,
    kp: f64,
    kic: f64,
    kd: f64,
    derivative_filter_time_constant: f64,
    delay_time: f64,
    delay_coefficient: f64,
}

impl Default for ControllerBuilder {
    fn default() -> Self {
        Self {
            sensor_gain: 1.0,
            amplifier_gain: 1.0,
            amplifier_time_constant: 1e-4,
            controller_gain: 1.0,
            kp: 0.0,
            kic: 0.0,
            kd: 0.0,
            derivative_filter_time_constant: 1e-4,
            delay_time: 1e-4,
            delay_coefficient: 0.25,
        }
    }
}

impl ControllerBuilder {
    /// Sensor gain P1 \[V/m\], > 0.
    pub fn sensor_gain(mut self, p1: f64) -> Self {
        self.sensor_gain = p1;
        self
    }

    /// Power-amplifier gain P2 \[A/V\], > 0.
    pub fn amplifier_gain(mut self, p2: f64) -> Self {
        self.amplifier_gain = p2;
        self
    }

    /// Power-amplifier time constant b \[s\], > 0 (default 1·10⁻⁴ s).
    pub fn amplifier_time_constant(mut self, b: f64) -> Self {
        self.amplifier_time_constant = b;
        self
    }

    /// Controller gain P3 \[-\], > 0.
    pub fn controller_gain(mut self, p3: f64) -> Self {
        self.controller_gain = p3;
        self
    }

    /// Proportional gain kp \[-\], ≥ 0.
    pub fn kp(mut self, kp: f64) -> Self {
        self.kp = kp;
        self
    }

    /// Integral gain kic \[1/s\], ≥ 0 (errata E5: this, not k_i, divides s in Eq. 11).
    pub fn kic(mut self, kic: f64) -> Self {
        self.kic = kic;
        self
    }

    /// Derivative gain kd \[s\], ≥ 0.
    pub fn kd(mut self, kd: f64) -> Self {
        self.kd = kd;
        self
    }

    /// Derivative filter time constant T0 \[s\], > 0.
    pub fn derivative_filter_time_constant(mut self, t0: f64) -> Self {
        self.derivative_filter_time_constant = t0;
        self
    }

    /// Delay time Ts \[s\], > 0 (default 1·10⁻⁴ s).
    pub fn delay_time(mut self, ts: f64) -> Self {
        self.delay_time = ts;
        self
    }

    /// Delay coefficient a \[-\], > 0 (default 0.25); each Padé stage has time constant a·Ts.
    pub fn delay_coefficient(mut self, a: f64) -> Self {
        self.delay_coefficient = a;
        self
    }

    /// Validates and builds the controller.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) with field
    /// `"magnetic bearing: <setter name>"` if a gain P1, P2, P3 or a time constant b, T0, Ts or
    /// the coefficient a is not finite and > 0, or kp, kic, kd is not finite and ≥ 0, or the
    /// overall gain P1·P2·P3 or the Padé time constant a·Ts underflows to 0 or overflows.
    pub fn build(self) -> Result<Controller> {
        const F: &str = "magnetic bearing: ";
        let f = |name: &str| format!("{F}{name}");
        positive(f("sensor_gain"), self.sensor_gain)?;
        positive(f("amplifier_gain"), self.amplifier_gain)?;
        positive(f("amplifier_time_constant"), self.amplifier_time_constant)?;
        positive(f("controller_gain"), self.controller_gain)?;
        non_negative(f("kp"), self.kp)?;
        non_negative(f("kic"), self.kic)?;
        non_negative(f("kd"), self.kd)?;
        positive(
            f("derivative_filter_time_constant"),
            self.derivative_filter_time_constant,
        )?;
        positive(f("delay_time"), self.delay_time)?;
        positive(f("delay_coefficient"), self.delay_coefficient)?;
        positive(
            f("sensor_gain * amplifier_gain * controller_gain"),
            self.sensor_gain * self.amplifier_gain * self.controller_gain,
        )?;
        positive(
            f("delay_coefficient * delay_time"),
            self.delay_coefficient * self.delay_time,
        )?;
        Ok(Controller { p: self })
    }
}
