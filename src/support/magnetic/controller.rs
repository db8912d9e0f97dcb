//! The control loop of one AMB axis: sensor, PID controller, loop delay and power amplifier
//! (the transfer function inside Eq. 11, read as errata E4/E5), and its exact state-space
//! realization.

use super::state_space::StateSpace;
use crate::error::{Error, Result, non_negative, positive};
use crate::limits::{COEFFICIENT, GAIN, TIME_CONSTANT};
use nalgebra::{DMatrix, DVector, RowDVector};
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
/// Each time constant may be 0, which makes its factor exactly 1: b = 0 an ideal amplifier,
/// T0 = 0 an unfiltered derivative kd·s, a·Ts = 0 no delay. With kic = 0 as well the *ideal PD
/// loop* H(s) = P1·P2·P3·(kp + kd·s) is a pure stiffness and damping, the same at every
/// frequency.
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
                // not in Table 1: errata E7
                amplifier_time_constant: 1e-4,
                delay_time: 1e-4,
                delay_coefficient: 0.25,
            },
        }
    }

    /// **Not the paper's values**: Table 1 with the derivative gain lowered to kd = 5·10⁻⁴ s
    /// (from 2·10⁻³ s), everything else as [`Controller::paper_table1`] (E7 lags kept).
    ///
    /// With the printed kd the exact closed loop of the paper rotor is unstable at every
    /// studied operating point (a near-rigid cylindrical mode near 6·10³ rad/s: the printed
    /// derivative action, lagged by the filter, the amplifier and the delay, damps it
    /// negatively). This retuned loop is stable in all 16 cases of the paper study and keeps
    /// the sensitivity peaks in ISO 14839-3 zones A–C; the evidence (eigenvalues, mode classes,
    /// margins, |S| zones per case) is in docs/theory.md §6 (*A stable preset*). It changes the synchronous
    /// response: K_amb(838 rad/s) = 9.05·10⁶ N/m and C_amb = 5.46·10³ N·s/m at 3 A, against
    /// 1.43·10⁷ N/m and 3.01·10⁴ N·s/m as printed.
    pub fn paper_retuned() -> Self {
        let mut retuned = Self::paper_table1();
        retuned.p.kd = 5e-4;
        retuned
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

    /// True if the derivative path has a filter state: kd > 0 and T0 > 0.
    fn has_derivative_filter(&self) -> bool {
        self.p.kd > 0.0 && self.p.derivative_filter_time_constant > 0.0
    }

    /// The PID part kp + kic/s + kd·s/(1 + T0·s) \[-\]; the integral term is omitted when
    /// kic = 0, so that the value at s = 0 is finite then, and with T0 = 0 the derivative is
    /// kd·s exactly.
    fn pid(&self, s: Complex64) -> Complex64 {
        let p = &self.p;
        let mut g = p.kp + p.kd * first_order_lag(p.derivative_filter_time_constant, s) * s;
        if p.kic != 0.0 {
            g += p.kic / s;
        }
        g
    }

    /// The loop transfer function H(s) from sensor displacement to coil control current
    /// \[A/m\] (Eq. 11 as errata E4/E5):
    /// H(s) = P1·P2·P3·(kp + kic/s + kd·s/(1+T0·s))·1/(b·s+1)·((1 − a·Ts·s)/(1 + a·Ts·s))².
    ///
    /// A time constant b, T0 or a·Ts of 0 makes its factor exactly 1 (an ideal amplifier, an
    /// unfiltered derivative, no delay). At a pole of H (s = 0 when kic > 0, s = −1/T0, −1/b,
    /// −1/(a·Ts)) the value is not finite.
    pub fn transfer(&self, s: Complex64) -> Complex64 {
        let amplifier = first_order_lag(self.p.amplifier_time_constant, s);
        let tau = self.pade_time_constant();
        let pade = if tau == 0.0 {
            Complex64::new(1.0, 0.0)
        } else {
            (1.0 - tau * s) * first_order_lag(tau, s)
        };
        self.overall_gain() * self.pid(s) * amplifier * pade * pade
    }

    /// The static gain H(0) \[A/m\], `None` with integral action (H has a pole at 0). Without
    /// it H(0) = P1·P2·P3·kp.
    pub fn static_gain(&self) -> Option<f64> {
        (!self.has_integral_action()).then(|| self.transfer(Complex64::new(0.0, 0.0)).re)
    }

    /// The slope H′(0) = dH/ds at s = 0 \[A·s/m\], `None` with integral action. Without it,
    /// by the product rule over the factors of H, each equal to 1 at s = 0, with the slopes
    /// kd (PID: kp + kd·s/(1+T0·s)), −b (amplifier) and −2·a·Ts (each Padé stage):
    ///
    /// ```text
    /// H′(0) = P1·P2·P3·(kd − kp·(b + 4·a·Ts))
    /// ```
    ///
    /// As H is real-rational, Im H(jω) = H′(0)·ω + O(ω³): the limit of Im H(jω)/ω as ω → 0,
    /// which gives the damping C_amb(0) = k_i·H′(0) of Eq. 11.
    pub fn static_gain_slope(&self) -> Option<f64> {
        let p = &self.p;
        let lag = p.amplifier_time_constant + 4.0 * self.pade_time_constant();
        (!self.has_integral_action()).then(|| self.overall_gain() * (p.kd - p.kp * lag))
    }

    /// The PID of this loop as a digital controller sampled at the period `period` T \[s\],
    /// from the sensor displacement u_k \[m\] to the amplifier command v_k = P1·P3·PID_k \[V\]
    /// (the amplifier P2, b stays analog, and the Padé stages are left out: a sampled loop has
    /// a true delay instead, [`SupportDynamics::Sampled`](crate::analysis::SupportDynamics::Sampled)).
    /// Backward-Euler discretization of each term, with g = P1·P3:
    ///
    /// ```text
    /// I_k = I_{k−1} + kic·T·u_k,    D_k = α D_{k−1} + β (u_k − u_{k−1}),
    /// α = T0/(T0 + T),  β = kd/(T0 + T),    v_k = g (kp u_k + I_k + D_k),
    /// ```
    ///
    /// with the states `[I_{k−1}, D_{k−1}, u_{k−1}]` (each only where its term is present).
    /// It tends to the continuous PID as T → 0, with an error O(T).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `period` is finite and within
    /// [`TIME_CONSTANT`](crate::limits::TIME_CONSTANT) (and > 0).
    pub fn discrete(&self, period: f64) -> Result<crate::support::DiscreteController> {
        let t = TIME_CONSTANT.check(
            "sampled controller: period",
            positive("sampled controller: period", period)?,
        )?;
        let p = &self.p;
        let g = p.sensor_gain * p.controller_gain;
        let integral = p.kic > 0.0;
        let derivative = p.kd > 0.0;
        let (alpha, beta) = {
            let t0 = p.derivative_filter_time_constant;
            (t0 / (t0 + t), p.kd / (t0 + t))
        };
        // States: [I, D, u_prev] as present.
        let mut a = Vec::new();
        let mut b = Vec::new();
        let mut c = Vec::new();
        let mut d = g * p.kp;
        if integral {
            d += g * p.kic * t;
        }
        if derivative {
            d += g * beta;
        }
        let n = usize::from(integral) + 2 * usize::from(derivative);
        a.resize(n * n, 0.0);
        let mut k = 0;
        if integral {
            a[k * n + k] = 1.0;
            b.push(p.kic * t);
            c.push(g);
            k += 1;
        }
        if derivative {
            let (di, ui) = (k, k + 1);
            a[di * n + di] = alpha;
            a[di * n + ui] = -beta;
            b.push(beta);
            b.push(1.0);
            c.push(g * alpha);
            c.push(-g * beta);
        }
        Ok(crate::support::DiscreteController {
            a: DMatrix::from_row_slice(n, n, &a),
            b: DVector::from_vec(b),
            c: RowDVector::from_vec(c),
            d,
        })
    }

    /// An exact state-space realization of H(s) from sensor displacement u \[m\] to coil control
    /// current i_c \[A\]:
    ///
    /// ```text
    /// ẋ = A x + B u,     i_c = C x + D u + D_v u̇,     C (sI − A)⁻¹ B + D + D_v·s = H(s)
    /// ```
    ///
    /// It is the cascade of the factors of H, signal by signal, with g = P1·P3, τ_p = a·Ts and
    /// a state only where a factor needs one (named in [`StateSpace::states`], a subsequence of
    /// [`StateSpace::ALL_STATES`]):
    /// 0. `integrator`, only if kic > 0: x₀ = g·kic·∫u dt \[V\], ẋ₀ = g·kic·u;
    /// 1. `derivative_filter`, only if kd > 0 and T0 > 0: x₁ = (g·kd/T0)·u/(1 + T0 s) \[V\],
    ///    ẋ₁ = (g·(kd/T0)·u − x₁)/T0;
    ///
    ///    the PID output is then v = x₀ − x₁ + g·κ·u \[V\] with κ = kp + kd/T0, or, with
    ///    T0 = 0 (unfiltered derivative), v = x₀ + g·kp·u + g·kd·u̇;
    /// 2. `pade_1`, only if τ_p > 0: ẋ₂ = (v − x₂)/τ_p \[V\], output w₁ = 2x₂ − v (else w₁ = v);
    /// 3. `pade_2`, only if τ_p > 0: ẋ₃ = (w₁ − x₃)/τ_p \[V\], output w₂ = 2x₃ − w₁ (else
    ///    w₂ = w₁);
    /// 4. `amplifier_current`, only if b > 0: x₄ = i_c \[A\], ẋ₄ = (P2·w₂ − x₄)/b (else
    ///    i_c = P2·w₂).
    ///
    /// A dropped state would be identically zero, or (the integrator with kic = 0) an
    /// uncontrollable marginal mode at s = 0, which a closed loop would show as a spurious
    /// eigenvalue 0. With all five states A is lower triangular with diagonal
    /// (0, −1/T0, −1/τ_p, −1/τ_p, −1/b) and D = D_v = 0 (docs/theory.md §6 writes it out).
    ///
    /// With T0 = 0 and kd > 0 the cascade is driven by u and u̇: ẋ = A x + B u + B₁ u̇,
    /// i_c = C x + D₀ u + D₁ u̇. The shifted states ξ = x − B₁ u remove u̇ from the state
    /// equation, ξ̇ = A ξ + (B + A B₁) u, i_c = C ξ + (D₀ + C B₁) u + D₁ u̇: the Padé and
    /// amplifier states are then the voltages and the current less multiples of u, and H has
    /// the feedthrough D = P2·g·kd/b (b > 0) or, with b = 0 too, is improper with the velocity
    /// feedthrough D_v = P1·P2·P3·kd. The ideal PD loop (kic = b = T0 = a·Ts = 0) has no
    /// state at all: i_c = P1·P2·P3·(kp·u + kd·u̇).
    pub fn current_realization(&self) -> StateSpace {
        let p = &self.p;
        let g = p.sensor_gain * p.controller_gain;
        let t0 = p.derivative_filter_time_constant;
        let kd_t0 = p.kd / t0; // used only with the filter (T0 > 0)
        // The PID: y = g·(kp·u + kd·u̇) with T0 = 0, g·κ·u with the filter state.
        let mut chain = Cascade::feedthrough(if self.has_derivative_filter() {
            [g * (p.kp + kd_t0), 0.0]
        } else if t0 == 0.0 {
            [g * p.kp, g * p.kd]
        } else {
            [g * p.kp, 0.0] // kd = 0: no derivative path
        });
        if self.has_integral_action() {
            chain = chain.with_state(StateSpace::ALL_STATES[0], 0.0, g * p.kic, 1.0);
        }
        if self.has_derivative_filter() {
            chain = chain.with_state(StateSpace::ALL_STATES[1], -1.0 / t0, g * kd_t0 / t0, -1.0);
        }
        let tau = self.pade_time_constant();
        if tau > 0.0 {
            for &name in &StateSpace::ALL_STATES[2..4] {
                chain = chain.then_state(name, -1.0 / tau, 1.0 / tau, 2.0, -1.0);
            }
        }
        let b = p.amplifier_time_constant;
        let p2 = p.amplifier_gain;
        chain = if b > 0.0 {
            chain.then_state(StateSpace::ALL_STATES[4], -1.0 / b, p2 / b, 1.0, 0.0)
        } else {
            chain.then_gain(p2)
        };
        chain.without_input_rate()
    }
}

/// 1/(1 + t·s), exactly 1 for t = 0.
fn first_order_lag(t: f64, s: Complex64) -> Complex64 {
    if t == 0.0 {
        Complex64::new(1.0, 0.0)
    } else {
        1.0 / (1.0 + t * s)
    }
}

/// A SISO realization driven by the input u and its rate u̇, built up block by block:
/// ẋ = A x + B₀ u + B₁ u̇, y = C x + D₀ u + D₁ u̇ (`b[k]`, `d[k]` for k = 0, 1).
#[derive(Debug)]
struct Cascade {
    a: DMatrix<f64>,
    b: [DVector<f64>; 2],
    c: RowDVector<f64>,
    d: [f64; 2],
    states: Vec<&'static str>,
}

impl Cascade {
    /// The static block y = D₀ u + D₁ u̇, without states.
    fn feedthrough(d: [f64; 2]) -> Self {
        Self {
            a: DMatrix::zeros(0, 0),
            b: [DVector::zeros(0), DVector::zeros(0)],
            c: RowDVector::zeros(0),
            d,
            states: Vec::new(),
        }
    }

    /// This realization in parallel with the one-state block ẋ' = α x' + β u, output γ x'
    /// (added to y).
    fn with_state(self, name: &'static str, alpha: f64, beta: f64, gamma: f64) -> Self {
        let (coupling, d) = (RowDVector::zeros(self.states.len()), self.d);
        self.bordered(name, alpha, coupling, [beta, 0.0], (1.0, gamma), d)
    }

    /// This realization followed in series by the one-state block ẋ' = α x' + β y,
    /// y' = γ x' + δ y.
    fn then_state(self, name: &'static str, alpha: f64, beta: f64, gamma: f64, delta: f64) -> Self {
        let (coupling, d) = (&self.c * beta, self.d);
        let b = d.map(|d| beta * d);
        self.bordered(
            name,
            alpha,
            coupling,
            b,
            (delta, gamma),
            d.map(|d| delta * d),
        )
    }

    /// The realization with one more state x': ẋ' = α x' + (coupling)·x + b₀ u + b₁ u̇,
    /// output (scale·C, γ) on (x, x') and feedthrough `d`.
    fn bordered(
        self,
        name: &'static str,
        alpha: f64,
        coupling: RowDVector<f64>,
        b: [f64; 2],
        (scale, gamma): (f64, f64),
        d: [f64; 2],
    ) -> Self {
        let n = self.states.len();
        let a = DMatrix::from_fn(n + 1, n + 1, |i, j| match (i < n, j < n) {
            (true, true) => self.a[(i, j)],
            (true, false) => 0.0,
            (false, true) => coupling[j],
            (false, false) => alpha,
        });
        let c = RowDVector::from_fn(n + 1, |_, j| if j < n { scale * self.c[j] } else { gamma });
        let [b0, b1] = self.b;
        let mut states = self.states;
        states.push(name);
        Self {
            a,
            b: [b0.push(b[0]), b1.push(b[1])],
            c,
            d,
            states,
        }
    }

    /// This realization followed by the static gain k: y' = k·y.
    fn then_gain(self, k: f64) -> Self {
        Self {
            c: self.c * k,
            d: self.d.map(|d| k * d),
            ..self
        }
    }

    /// The realization in the shifted states ξ = x − B₁ u, driven by u alone:
    /// ξ̇ = A ξ + (B₀ + A B₁) u, y = C ξ + (D₀ + C B₁) u + D₁ u̇.
    fn without_input_rate(self) -> StateSpace {
        let [b0, b1] = self.b;
        let b = &self.a * &b1 + b0;
        let d = self.d[0] + self.c.dot(&b1.transpose());
        StateSpace {
            a: self.a,
            b,
            c: self.c,
            d,
            d_velocity: self.d[1],
            states: self.states,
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

    /// Power-amplifier time constant b \[s\], ≥ 0 (default 1·10⁻⁴ s); 0: an ideal amplifier,
    /// factor 1/(b·s + 1) = 1 and no amplifier state.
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

    /// Derivative filter time constant T0 \[s\], ≥ 0 (default 1·10⁻⁴ s); 0: the unfiltered
    /// derivative kd·s, no filter state.
    pub fn derivative_filter_time_constant(mut self, t0: f64) -> Self {
        self.derivative_filter_time_constant = t0;
        self
    }

    /// Delay time Ts \[s\], ≥ 0 (default 1·10⁻⁴ s); 0: no delay (a·Ts = 0, no Padé states).
    pub fn delay_time(mut self, ts: f64) -> Self {
        self.delay_time = ts;
        self
    }

    /// Delay coefficient a \[-\], ≥ 0 (default 0.25); each Padé stage has time constant a·Ts,
    /// and a = 0 means no delay.
    pub fn delay_coefficient(mut self, a: f64) -> Self {
        self.delay_coefficient = a;
        self
    }

    /// Validates and builds the controller.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] with field `"magnetic bearing: <setter name>"` if a gain
    /// P1, P2, P3 is not finite and > 0, kp, kic, kd is not finite and ≥ 0, a time constant b,
    /// T0, Ts or the coefficient a is not finite and ≥ 0 or so small (subnormal) that its
    /// reciprocal overflows, or if the overall gain P1·P2·P3 underflows to 0 or overflows, or
    /// the Padé time constant a·Ts (field `"delay_coefficient * delay_time"`) overflows,
    /// underflows to 0 from a, Ts > 0, or is subnormal; or if a value is outside its plausible
    /// range: the gains P1, P2, P3 and (when not 0) kp, kic, kd within
    /// [`limits::GAIN`](crate::limits::GAIN), the time constants b, T0, Ts and a·Ts (when not 0)
    /// within [`limits::TIME_CONSTANT`](crate::limits::TIME_CONSTANT), a (when not 0) within
    /// [`limits::COEFFICIENT`](crate::limits::COEFFICIENT).
    pub fn build(self) -> Result<Controller> {
        const F: &str = "magnetic bearing: ";
        let f = |name: &str| format!("{F}{name}");
        let gain = |name: &str, value: f64| GAIN.check(f(name), positive(f(name), value)?);
        let optional_gain =
            |name: &str, value: f64| GAIN.check_or_zero(f(name), non_negative(f(name), value)?);
        let time = |name: &str, value: f64| {
            TIME_CONSTANT.check_or_zero(f(name), time_constant(f(name), value)?)
        };
        gain("sensor_gain", self.sensor_gain)?;
        gain("amplifier_gain", self.amplifier_gain)?;
        time("amplifier_time_constant", self.amplifier_time_constant)?;
        gain("controller_gain", self.controller_gain)?;
        optional_gain("kp", self.kp)?;
        optional_gain("kic", self.kic)?;
        optional_gain("kd", self.kd)?;
        time(
            "derivative_filter_time_constant",
            self.derivative_filter_time_constant,
        )?;
        time("delay_time", self.delay_time)?;
        COEFFICIENT.check_or_zero(
            f("delay_coefficient"),
            time_constant(f("delay_coefficient"), self.delay_coefficient)?,
        )?;
        positive(
            f("sensor_gain * amplifier_gain * controller_gain"),
            self.sensor_gain * self.amplifier_gain * self.controller_gain,
        )?;
        let tau = self.delay_coefficient * self.delay_time;
        let field = f("delay_coefficient * delay_time");
        if tau == 0.0 && self.delay_coefficient > 0.0 && self.delay_time > 0.0 {
            return Err(Error::InvalidParameter {
                field,
                value: tau,
                reason: "underflows to 0 although a and Ts are > 0",
            });
        }
        TIME_CONSTANT.check_or_zero(&*field, time_constant(field.clone(), tau)?)?;
        Ok(Controller { p: self })
    }
}

/// Checks a time constant \[s\] (or the delay coefficient): finite and ≥ 0, 0 meaning that its
/// factor of H is 1, and, if > 0, with a finite reciprocal (the realization divides by it).
fn time_constant(field: String, value: f64) -> Result<f64> {
    let value = non_negative(field.as_str(), value)?;
    if value > 0.0 && !value.recip().is_finite() {
        return Err(Error::InvalidParameter {
            field,
            value,
            reason: "must be 0 or large enough that its reciprocal is finite",
        });
    }
    Ok(value)
}
