//! Outputs that mutation testing found unpinned (docs/testing.md): the logarithmic decrement,
//! the mode-shape normalization, the loop delay, and the getters of the magnetic bearing's
//! parts, each against an independent reference.

use approx::assert_relative_eq;
use num_complex::Complex64;
use rotordyn::integrate::Newmark;
use rotordyn::support::magnetic::{Actuator, Axis, Controller};
use rotordyn::{
    Disk, Dof, GlobalMatrix, LinearBearing, MagneticBearing, Material, Modal, Rotor, RotorBuilder,
    ShaftSegment, ShearProperty,
};
use std::f64::consts::PI;

const DISK_MASS: f64 = 10.0;
const K_B: f64 = 1e5;
/// Bearing damping that gives the bounce mode ζ = 0.2 as a single-DOF oscillator:
/// c = 2ζ√(k m) with k = 2 k_b, c = 2 c_b.
const ZETA: f64 = 0.2;

fn c_b() -> f64 {
    ZETA * (2.0 * K_B * DISK_MASS).sqrt()
}

/// A 10 kg disk at the middle of a nearly rigid, nearly massless shaft (E = 2e14 Pa,
/// ρ = 1e-2 kg/m³: shaft mass 3e-5 kg, shaft stiffness 7e11 N/m against 2e5 N/m of bearings) on
/// two isotropic damped bearings: its bounce mode is the single-DOF oscillator
/// m ẍ + 2 c_b ẋ + 2 k_b x = 0 to about 1e-6.
fn single_dof_rotor() -> Rotor {
    let stiff = Material::new("stiff", 1e-2, 2e14, ShearProperty::PoissonRatio(0.3));
    let bearing = || LinearBearing::isotropic(K_B, c_b()).unwrap();
    RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.4, 0.1, &stiff).with_elements(4))
        .disk(2, Disk::new(DISK_MASS, 0.2, 0.1))
        .support(0, bearing())
        .support(4, bearing())
        .build()
        .unwrap()
}

/// The lowest mode of the single-DOF rotor at rest (bounce; tilt is at 2× its frequency).
fn bounce() -> rotordyn::Mode {
    let modes = Modal::new(&single_dof_rotor())
        .modes(2)
        .solve()
        .unwrap()
        .modes;
    modes[0].clone()
}

#[test]
fn log_dec_equals_the_single_dof_closed_form() {
    let mode = bounce();
    assert_relative_eq!(mode.damping_ratio, ZETA, max_relative = 1e-5);
    let delta = 2.0 * PI * ZETA / (1.0 - ZETA * ZETA).sqrt();
    assert_relative_eq!(mode.log_dec, delta, max_relative = 1e-5);
    // and the undamped natural frequency √(2 k_b / m)
    assert_relative_eq!(
        mode.natural_frequency,
        (2.0 * K_B / DISK_MASS).sqrt(),
        max_relative = 1e-5
    );
}

/// The sum of the free-DOF restrictions of global matrices.
fn free_sum(rotor: &Rotor, parts: &[&GlobalMatrix]) -> GlobalMatrix {
    let free = rotor.free_lateral_dofs();
    let mut sum = free.restrict_matrix(parts[0]).unwrap();
    for p in &parts[1..] {
        sum = &sum + &free.restrict_matrix(p).unwrap();
    }
    sum
}

/// Peak of a sampled signal near index `i` by a parabola through three samples.
fn parabolic_peak(x: &[f64], i: usize) -> f64 {
    let (a, b, c) = (x[i - 1], x[i], x[i + 1]);
    let denom = a - 2.0 * b + c;
    b - (a - c) * (a - c) / (8.0 * denom)
}

#[test]
fn log_dec_equals_the_ratio_of_successive_peaks_of_a_free_decay() {
    let rotor = single_dof_rotor();
    let mode = bounce();
    let (m, k) = (
        rotor.mass_matrix().unwrap(),
        rotor.stiffness_matrix().unwrap(),
    );
    let (ks, cs) = rotor.support_matrices(0.0).unwrap();
    let (m_f, k_f, c_f) = (
        free_sum(&rotor, &[&m]),
        free_sum(&rotor, &[&k, &ks]),
        free_sum(&rotor, &[&cs]),
    );
    let free = rotor.free_lateral_dofs();
    // A rigid translation along x: the bounce mode's shape, which the symmetric rotor does not
    // couple to tilt.
    let x0: Vec<f64> = free
        .global_indices()
        .iter()
        .map(|&g| if g % 5 == Dof::X as usize { 1e-5 } else { 0.0 })
        .collect();
    let disk_x = free.local_index(Dof::X.global(2)).unwrap();
    let period = 2.0 * PI / mode.damped_frequency;
    let dt = period / 4000.0;
    let response = Newmark::new(&m_f, &c_f, &k_f)
        .unwrap()
        .time_step(dt)
        .initial(x0, vec![0.0; free.len()])
        .output_dofs(vec![disk_x])
        .run(4 * 4000, |_: f64, _: &mut [f64]| {})
        .unwrap();
    let x = &response.displacements[0];
    let peaks: Vec<f64> = (1..x.len() - 1)
        .filter(|&i| x[i] > x[i - 1] && x[i] >= x[i + 1] && x[i] > 0.0)
        .map(|i| parabolic_peak(x, i))
        .collect();
    assert!(peaks.len() >= 3, "peaks {peaks:?}");
    for pair in peaks.windows(2) {
        let measured = (pair[0] / pair[1]).ln();
        assert_relative_eq!(measured, mode.log_dec, max_relative = 1e-4);
    }
}

#[test]
fn mode_shapes_are_normalized_to_a_largest_lateral_translation_of_one() {
    // A flexible rotor at speed with cross-coupled bearings: complex, non-planar shapes.
    let steel = Material::paper_steel();
    let bearing = || {
        LinearBearing::constant(rotordyn::SupportCoefficients {
            stiffness: [[2e7, 3e6], [-3e6, 3e7]],
            damping: [[800.0, 0.0], [0.0, 1200.0]],
        })
        .unwrap()
    };
    let rotor = RotorBuilder::new()
        .shaft(ShaftSegment::solid(0.8, 0.04, &steel).with_elements(8))
        .disk(3, Disk::new(8.0, 0.06, 0.04))
        .support(0, bearing())
        .support(8, bearing())
        .build()
        .unwrap();
    let speed = 900.0;
    let solution = Modal::new(&rotor).speed(speed).modes(6).solve().unwrap();
    let (m, k, g) = (
        rotor.mass_matrix().unwrap(),
        rotor.stiffness_matrix().unwrap(),
        rotor.gyroscopic_matrix().unwrap(),
    );
    let (ks, cs) = rotor.support_matrices(speed).unwrap();
    let free = rotor.free_lateral_dofs();
    let dense = |a: &GlobalMatrix| free.restrict_matrix(a).unwrap().to_dense();
    let (m, k, g, ks, cs) = (dense(&m), dense(&k), dense(&g), dense(&ks), dense(&cs));
    for mode in &solution.modes {
        let lateral: Vec<Complex64> = (0..rotor.n_nodes())
            .flat_map(|n| [mode.shape[Dof::X.global(n)], mode.shape[Dof::Y.global(n)]])
            .collect();
        let largest = lateral.iter().map(|v| v.norm()).fold(0.0, f64::max);
        assert_relative_eq!(largest, 1.0, max_relative = 1e-14);
        let pivot = lateral
            .iter()
            .find(|v| (v.norm() - 1.0).abs() <= 1e-14)
            .unwrap();
        assert!(
            (pivot - Complex64::new(1.0, 0.0)).norm() <= 1e-14,
            "pivot {pivot}"
        );
        // The normalized shape is still an eigenvector of Eq. 17, checked with dense matrices.
        let lambda = mode.eigenvalue;
        let phi: Vec<Complex64> = free
            .global_indices()
            .iter()
            .map(|&i| mode.shape[i])
            .collect();
        let n = phi.len();
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for i in 0..n {
            let mut r = Complex64::new(0.0, 0.0);
            for j in 0..n {
                let q = lambda * lambda * m[(i, j)]
                    + lambda * (cs[(i, j)] - speed * g[(i, j)])
                    + k[(i, j)]
                    + ks[(i, j)];
                r += q * phi[j];
                scale = scale.max((k[(i, j)] + ks[(i, j)]).abs());
            }
            worst = worst.max(r.norm());
        }
        assert!(worst <= 1e-9 * scale, "residual {worst:e} of mode {lambda}");
    }
}

/// A controller with every parameter distinct, P1, P2, P3 ≠ 1 and no two each other's
/// inverse.
fn distinct_controller() -> Controller {
    Controller::builder()
        .sensor_gain(1.1e4)
        .amplifier_gain(0.55)
        .controller_gain(3.3)
        .kp(0.7)
        .kic(25.0)
        .kd(1.3e-3)
        .derivative_filter_time_constant(8e-5)
        .amplifier_time_constant(1.2e-4)
        .delay_time(9e-5)
        .delay_coefficient(0.3)
        .build()
        .unwrap()
}

#[test]
fn controller_getters_read_back_what_was_built() {
    let c = distinct_controller();
    assert_eq!(c.sensor_gain(), 1.1e4);
    assert_eq!(c.amplifier_gain(), 0.55);
    assert_eq!(c.controller_gain(), 3.3);
    assert_eq!(c.kp(), 0.7);
    assert_eq!(c.kic(), 25.0);
    assert_eq!(c.kd(), 1.3e-3);
    assert_eq!(c.derivative_filter_time_constant(), 8e-5);
    assert_eq!(c.amplifier_time_constant(), 1.2e-4);
    assert_eq!(c.delay_time(), 9e-5);
    assert_eq!(c.delay_coefficient(), 0.3);
    assert_relative_eq!(c.pade_time_constant(), 0.3 * 9e-5, max_relative = 1e-15);
    assert_relative_eq!(c.overall_gain(), 1.1e4 * 0.55 * 3.3, max_relative = 1e-15);
    // the builder starts from the documented defaults and round-trips
    assert_eq!(c.to_builder().build().unwrap(), c);
    let defaults = Controller::builder().build().unwrap();
    assert_eq!(
        (
            defaults.sensor_gain(),
            defaults.amplifier_gain(),
            defaults.controller_gain()
        ),
        (1.0, 1.0, 1.0)
    );
}

#[test]
fn loop_delay_is_the_low_frequency_group_delay_of_the_pade_stages() {
    let c = distinct_controller();
    let without = c.to_builder().delay_time(0.0).build().unwrap();
    let tau = c.loop_delay();
    // Phase of ((1 − τ_p s)/(1 + τ_p s))² at s = jω is −4 atan(ω τ_p) ≈ −ω τ: a pure delay τ.
    let omega = 1e-3 / c.pade_time_constant();
    let s = Complex64::new(0.0, omega);
    let ratio = c.transfer(s) / without.transfer(s);
    assert_relative_eq!(ratio.norm(), 1.0, max_relative = 1e-12);
    assert_relative_eq!(-ratio.arg() / omega, tau, max_relative = 1e-6);
    assert_relative_eq!(tau, 4.0 * 0.3 * 9e-5, max_relative = 1e-15);
}

#[test]
fn transfer_function_scales_with_each_gain_separately() {
    // H is proportional to P1·P2·P3: doubling one of them doubles H, and the realization
    // follows (P2 sits in the amplifier stage, P1·P3 ahead of the PID).
    let base = distinct_controller();
    let s = Complex64::new(0.0, 3000.0);
    for scaled in [
        base.to_builder().sensor_gain(2.2e4),
        base.to_builder().amplifier_gain(1.1),
        base.to_builder().controller_gain(6.6),
    ] {
        let c = scaled.build().unwrap();
        let ratio = c.transfer(s) / base.transfer(s);
        assert!((ratio - 2.0).norm() < 1e-12, "ratio {ratio}");
        let realized = c.current_realization().transfer(s).unwrap();
        assert!((realized / c.transfer(s) - 1.0).norm() < 1e-10);
    }
}

#[test]
fn magnetic_bearing_getters_read_back_what_was_built() {
    let actuator = Actuator::builder()
        .permeability(1.1e-6)
        .pole_area(2.3e-4)
        .turns(150.0)
        .half_pole_angle_deg(20.0)
        .air_gap(4e-4)
        .build()
        .unwrap();
    assert_eq!(actuator.permeability(), 1.1e-6);
    assert_eq!(actuator.pole_area(), 2.3e-4);
    assert_eq!(actuator.turns(), 150.0);
    assert_relative_eq!(
        actuator.half_pole_angle(),
        20f64.to_radians(),
        max_relative = 1e-15
    );
    assert_eq!(actuator.air_gap(), 4e-4);
    let x = distinct_controller();
    let y = x.to_builder().kp(0.9).build().unwrap();
    let amb = MagneticBearing::with_axis_controllers(actuator, 2.7, x, y).unwrap();
    assert_eq!(amb.bias_current(), 2.7);
    assert_eq!(amb.actuator(), &actuator);
    assert_eq!(amb.controller(Axis::X), &x);
    assert_eq!(amb.controller(Axis::Y), &y);
    // Eq. 10 from the read-back values
    let k = actuator.permeability() * actuator.turns().powi(2) * actuator.pole_area() / 4.0
        * actuator.half_pole_angle().cos();
    assert_relative_eq!(
        amb.current_stiffness(),
        4.0 * k * 2.7 / actuator.air_gap().powi(2),
        max_relative = 1e-12
    );
}

#[test]
fn a_bias_current_whose_gains_underflow_is_refused() {
    // k_x ∝ I_b² and k_i ∝ I_b underflow for a subnormal bias current: a bearing without
    // control authority or negative stiffness must be an error, not a bearing with k = 0.
    let result = MagneticBearing::new(Actuator::paper_table1(), 1e-320, distinct_controller());
    assert!(result.is_err());
}

#[test]
fn an_unbalance_load_knows_the_size_of_its_rotor() {
    let rotor = single_dof_rotor();
    let load = rotordyn::UnbalanceLoad::new(
        &rotor,
        vec![rotordyn::Unbalance::disk(2, DISK_MASS, 1e-5, 0.0)],
    )
    .unwrap();
    assert_eq!(load.n_dofs(), rotor.n_dofs());
    assert_eq!(rotor.n_dofs(), 5 * 5);
}

#[test]
fn a_thermal_load_whose_vector_overflows_is_an_error() {
    // Finite moments of opposite signs at neighbouring nodes: their difference, the nodal
    // moment of Eq. 16, overflows to infinity; the load must say so, not return inf.
    let rotor = single_dof_rotor();
    let moments: Vec<rotordyn::ThermalMoment> = (0..rotor.n_nodes())
        .map(|i| rotordyn::ThermalMoment {
            m_x: if i % 2 == 0 { 1.5e308 } else { -1.5e308 },
            m_y: 0.0,
        })
        .collect();
    let load = rotordyn::ThermalLoad::at_nodes(&rotor, moments).unwrap();
    assert!(matches!(
        load.vector(&rotor),
        Err(rotordyn::Error::Numerical { .. })
    ));
}
